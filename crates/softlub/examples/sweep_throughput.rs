//! Sweep throughput on the Fig. 5 setup (issue 5 benchmark): trajectories per
//! second with 1 and 2 threads, and per-trajectory statistics.
//!
//! `cargo run --release -p softlub --example sweep_throughput [N]`
//! runs `N` (default 20000) trajectories with `X_G'(0)` in `[0, 5]`,
//! `T_end = 50`, `rtol = 1e-8` (`atol = 1e-10`), asymptotic model, Fig. 5
//! parameters (alpha = pi/4, xi = 1, kappa = 0.1, epsilon = 0.1). The rows
//! are checked to be identical between thread counts, and the outcome counts
//! are checked against the threshold (crash below ~2.19, none above), so a
//! fast wrong answer does not pass.
use softlub::solve::{ModelKind, SolveOptions};
use softlub::sweep::{evaluate, Axis, Base, GridAxis, Outcome, Sweep, Values};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// (row index, CSV fields, steps, rhs evaluations, outcome).
type Row = (u64, String, usize, usize, Outcome);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20_000);
    let c = softlub::Preset::Fig5Fast.case();
    let base = Base {
        model: ModelKind::Asymptotic,
        params: c.params,
        initial: c.initial,
        opts: SolveOptions {
            t_end: 50.0,
            rtol: 1e-8,
            atol: 1e-10,
            ..Default::default()
        },
    };
    let axis = GridAxis {
        axis: Axis::XDot0,
        values: Values::Linspace {
            start: 0.0,
            stop: 5.0,
            n,
        },
    };
    let sweep = Sweep::new(base, vec![axis], None)?;
    println!("Fig. 5 setup, x_dot0 in [0, 5], {n} trajectories, T_end = 50, rtol = 1e-8");
    let mut reference: Option<Vec<String>> = None;
    for threads in [1usize, 2] {
        let next = AtomicU64::new(0);
        let t0 = Instant::now();
        let mut parts: Vec<Vec<Row>> = Vec::new();
        std::thread::scope(|s| {
            let hs: Vec<_> = (0..threads)
                .map(|_| {
                    s.spawn(|| {
                        let mut out = Vec::new();
                        loop {
                            let i = next.fetch_add(64, Ordering::Relaxed);
                            if i >= sweep.len() {
                                break;
                            }
                            for j in i..(i + 64).min(sweep.len()) {
                                let b = sweep.setup(j).expect("validated");
                                let (r, row) = evaluate(&b, &Default::default());
                                out.push((j, row, r.steps, r.rhs_evals, r.outcome));
                            }
                        }
                        out
                    })
                })
                .collect();
            parts = hs.into_iter().map(|h| h.join().unwrap()).collect();
        });
        let dt = t0.elapsed().as_secs_f64();
        let mut rows: Vec<_> = parts.into_iter().flatten().collect();
        rows.sort_by_key(|r| r.0);
        let steps: usize = rows.iter().map(|r| r.2).sum();
        let rhs: usize = rows.iter().map(|r| r.3).sum();
        let crash = rows
            .iter()
            .filter(|r| r.4 == Outcome::SingularCrash)
            .count();
        let u_crash = crash as f64 / n as f64 * 5.0;
        assert!(
            (u_crash - 2.19).abs() < 0.02,
            "crash fraction wrong: threshold ~ {u_crash}"
        );
        let texts: Vec<String> = rows.into_iter().map(|r| r.1).collect();
        match &reference {
            None => reference = Some(texts),
            Some(r) => assert!(r == &texts, "rows differ between thread counts"),
        }
        println!(
            "threads {threads}: {:.0} trajectories/s ({:.3e} per minute), {:.1} us/trajectory/thread; mean steps {:.1}, mean rhs evals {:.1}; crashes {crash} (threshold ~ {u_crash:.4})",
            n as f64 / dt,
            n as f64 / dt * 60.0,
            dt * 1e6 * threads as f64 / n as f64,
            steps as f64 / n as f64,
            rhs as f64 / n as f64,
        );
    }
    Ok(())
}
