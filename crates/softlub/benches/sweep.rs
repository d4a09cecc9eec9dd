//! Sweep benchmarks: `cargo bench -p softlub --bench sweep`.
//!
//! The Fig. 5 setup (alpha = pi/4, xi = 1, kappa = epsilon = 0.1), T_end = 50,
//! rtol = 1e-8, atol = 1e-10: one crash (X_G'(0) = 2.1), one capture while
//! sliding (2.5), and a block of 256 rows of the sweep X_G'(0) in [0, 5]
//! (one thread; the throughput example `sweep_throughput` runs the threads).
//! Every iteration checks its classes, so a fast wrong answer fails: Fig. 5
//! slow crashes onto Delta_c1, Fig. 5 fast is captured while sliding, and the
//! block has its crashes exactly below the bisected threshold ~2.1876.
use divan::{black_box, Bencher};
use softlub::solve::{ModelKind, SolveOptions};
use softlub::sweep::{evaluate, Axis, Base, GridAxis, Outcome, Sweep, Values};

fn main() {
    divan::main();
}

fn base() -> Base {
    let c = softlub::Preset::Fig5Fast.case();
    Base::new(
        ModelKind::Asymptotic,
        c.params,
        c.initial,
        SolveOptions {
            t_end: 50.0,
            rtol: 1e-8,
            atol: 1e-10,
            ..Default::default()
        },
    )
}

#[divan::bench(args = [2.1, 2.5])]
fn one_trajectory(b: Bencher, x_dot0: f64) {
    let run = base().with(&[(Axis::XDot0, x_dot0)]).unwrap();
    let want = if x_dot0 < 2.18 {
        Outcome::SingularCrash
    } else {
        Outcome::SingularWhileSliding
    };
    b.bench(|| {
        let (r, _) = evaluate(black_box(&run), &Default::default());
        assert_eq!(r.outcome, want);
        r
    });
}

#[divan::bench(sample_count = 10)]
fn block_of_256_rows(b: Bencher) {
    let s = Sweep::new(
        base(),
        vec![GridAxis {
            axis: Axis::XDot0,
            values: Values::Linspace {
                start: 0.0,
                stop: 5.0,
                n: 256,
            },
        }],
        None,
    )
    .unwrap();
    b.bench(|| {
        let mut crashes = 0;
        for i in 0..s.len() {
            let (r, _) = evaluate(&s.setup(i).unwrap(), &Default::default());
            assert_ne!(r.outcome, Outcome::SolverFailure);
            crashes += usize::from(r.outcome == Outcome::SingularCrash);
        }
        // Rows i with 5 i / 255 < 2.1876: i = 0..=111.
        assert_eq!(crashes, 112);
        crashes
    });
}
