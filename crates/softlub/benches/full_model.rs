//! Full thin-film model benchmark (issues 6 and 7): `cargo bench -p softlub --bench full_model`.
//!
//! Fig. 2 (alpha = pi/4, xi = 0.1, kappa = epsilon = 0.1, X_G'(0) = 10) from
//! an undeformed wall to T = 10, at three grid sizes. Each iteration checks
//! Delta(10) against the grid-convergence study of docs/full-model.md
//! (N = 101: 0.60087498, 401: 0.60059861, 1601: 0.60058383; second order in
//! the spacing), so a fast wrong answer fails.
use divan::{black_box, Bencher};
use softlub::full::{self, FullOptions};
use softlub::solve::{Output, SolveOptions, StopReason};
use softlub::Preset;

fn main() {
    divan::main();
}

/// Reference Delta(T = 10) per grid size, from the convergence study.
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
