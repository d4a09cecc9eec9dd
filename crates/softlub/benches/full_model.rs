//! Full thin-film model benchmarks:
//! `cargo bench -p softlub --bench full_model`.
//!
//! - `fig2_to_t10`: Fig. 2 (alpha = pi/4, xi = 0.1, kappa = epsilon = 0.1,
//!   X_G'(0) = 10) from an undeformed wall to T = 10 at three grid sizes on
//!   the L = 40 domain. Each iteration checks Delta(10) against the
//!   grid-convergence study of docs/full-model.md (N = 101: 0.60087498,
//!   401: 0.60059861, 1601: 0.60058383; second order in the spacing).
//! - `fig2_to_t100_default`: the whole Fig. 2 run (T = 100) with the default
//!   options, checked against the grid-converged Delta(100), X_G'(100)
//!   (Richardson extrapolation of N = 1601 and 3201, docs/full-model.md).
//! - `fig5_trajectory_default`: one Fig. 5 sweep trajectory (t_end 50,
//!   X_G'(0) = 2.1 and 2.5) with the default options, checked to be within
//!   1e-3 of the grid-converged Delta(50) and X_G'(50).
//! - `fig2_to_t10_wall`: Fig. 2 to T = 10 with the default grid on a Winkler
//!   wall and on bonded layers (`layer`: T = 0.5, nu = 0.45; `layer-thin`:
//!   T = 0.01, nu = 0.3, checked to end within 1e-3 of the Winkler Delta(10)),
//!   the cost of the non-local law side by side (docs/wall-laws.md).
//!
//! So a fast wrong answer fails.
use divan::{black_box, Bencher};
use softlub::full::{self, FullOptions};
use softlub::solve::{Output, SolveOptions, StopReason};
use softlub::{InitialState, Preset};

fn main() {
    divan::main();
}

/// Reference Delta(T = 10) per grid size (L = 40), from the convergence study.
fn reference(n_grid: usize) -> f64 {
    match n_grid {
        101 => 0.60087498,
        401 => 0.60059861,
        1601 => 0.60058383,
        _ => unreachable!("no reference for N = {n_grid}"),
    }
}

#[divan::bench(args = [101, 401, 1601], sample_count = 10)]
fn fig2_to_t10(b: Bencher, n_grid: usize) {
    let c = Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 10.0,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid,
        half_width: 40.0,
        rtol: Some(1e-6),
        ..FullOptions::default()
    };
    b.bench(|| {
        let r = full::run(black_box(&c.params), c.initial, &opts, &fo).unwrap();
        let stop = &r.trajectory.stop;
        assert_eq!(stop.reason, StopReason::EndTime);
        let d = stop.state.delta;
        assert!(
            (d - reference(n_grid)).abs() < 2e-6,
            "N = {n_grid}: Delta(10) = {d}"
        );
        r.trajectory.stats
    });
}

/// Relative difference.
fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[divan::bench(sample_count = 10)]
fn fig2_to_t100_default(b: Bencher) {
    let c = Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 100.0,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions::default();
    b.bench(|| {
        let r = full::run(black_box(&c.params), c.initial, &opts, &fo).unwrap();
        let s = r.trajectory.stop.state;
        assert_eq!(r.trajectory.stop.reason, StopReason::EndTime);
        // grid-converged: Delta(100) = -0.764376571, X_G'(100) = 15.564755403
        assert!(
            rel(s.delta, -0.764376571) < 2e-3,
            "Delta(100) = {}",
            s.delta
        );
        assert!(
            rel(s.x_g_dot, 15.564755403) < 1e-4,
            "X_G'(100) = {}",
            s.x_g_dot
        );
        r.trajectory.stats
    });
}

#[divan::bench(args = [2.1, 2.5], sample_count = 20)]
fn fig5_trajectory_default(b: Bencher, x_dot0: f64) {
    let c = Preset::Fig5Fast.case();
    let mut s0 = c.initial.state();
    s0.x_g_dot = x_dot0;
    let initial = InitialState::new(s0).unwrap();
    // grid-converged (Delta(50), X_G'(50)), docs/full-model.md
    let (d_ref, x_ref) = if x_dot0 < 2.3 {
        (0.247882009, 1.663447216)
    } else {
        (0.251585024, 1.680186920)
    };
    let opts = SolveOptions {
        t_end: 50.0,
        rtol: 1e-8,
        atol: 1e-10,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions::default();
    b.bench(|| {
        let r = full::run(black_box(&c.params), initial, &opts, &fo).unwrap();
        let s = r.trajectory.stop.state;
        assert_eq!(r.trajectory.stop.reason, StopReason::EndTime);
        assert!(rel(s.delta, d_ref) < 1e-3, "Delta(50) = {}", s.delta);
        assert!(rel(s.x_g_dot, x_ref) < 1e-3, "X_G'(50) = {}", s.x_g_dot);
        r.trajectory.stats
    });
}

#[divan::bench(args = ["winkler", "layer-thin", "layer"], sample_count = 5)]
fn fig2_to_t10_wall(b: Bencher, wall: &str) {
    use softlub::full::WallLaw;
    let c = Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 10.0,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let law = match wall {
        "winkler" => WallLaw::Winkler,
        "layer-thin" => WallLaw::Layer {
            thickness: 0.01,
            poisson: 0.3,
        },
        _ => WallLaw::Layer {
            thickness: 0.5,
            poisson: 0.45,
        },
    };
    let fo = FullOptions {
        wall: law,
        ..FullOptions::default()
    };
    let winkler = FullOptions::default();
    let d_w = full::run(&c.params, c.initial, &opts, &winkler)
        .unwrap()
        .trajectory
        .stop
        .state
        .delta;
    b.bench(|| {
        let r = full::run(black_box(&c.params), c.initial, &opts, &fo).unwrap();
        assert_eq!(r.trajectory.stop.reason, StopReason::EndTime);
        if wall == "layer-thin" {
            let d = r.trajectory.stop.state.delta;
            assert!((d - d_w).abs() < 1e-3, "Delta(10) = {d} vs Winkler {d_w}");
        }
        r.trajectory.stats
    });
}
