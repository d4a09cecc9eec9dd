//! Sweep throughput on the Fig. 5 setup (benchmark): trajectories per
//! second with 1 and 2 threads, and per-trajectory statistics.
//!
//! `cargo run --release -p softlub --example sweep_throughput [N]`
//! (`... sweep_throughput full [N]`: the full thin-film model instead, see
//! [`full_model`]; `... sweep_throughput batch [N] [ROUNDS]`: the scalar
//! driver against the batch integrator, alternating, see [`side_by_side`];
//! `... sweep_throughput lanes [N] [ROUNDS]`: the integration alone with 1 to
//! 8 lanes, see [`lanes`]; `... sweep_throughput rhs`: the right-hand side
//! alone, see [`rhs_cost`])
//! runs `N` (default 20000) trajectories with `X_G'(0)` in `[0, 5]`,
//! `T_end = 50`, `rtol = 1e-8` (`atol = 1e-10`), asymptotic model, Fig. 5
//! parameters (alpha = pi/4, xi = 1, kappa = 0.1, epsilon = 0.1), once with
//! the default singular-height tolerance (`singular_rtol = 1e-11`) and once
//! with the looser `1e-6` a sweep can choose (`[solver] singular_rtol`).
//!
//! Besides the wall-clock rate it prints the process CPU time per trajectory
//! (`clock_gettime(CLOCK_PROCESS_CPUTIME_ID)`, all threads), which is what
//! the rate on an idle machine would be: the development machine is shared,
//! and wall-clock rates there are lower. The rows are checked to be
//! identical between thread counts, the crash count against the threshold
//! (~2.188), and the two tolerances against each other (same classes, stop
//! times close), so a fast wrong answer does not pass.
use softlub::solve::{ModelKind, SolveOptions};
use softlub::sweep::{
    evaluate, evaluate_records, Axis, Base, ClassifyOptions, GridAxis, Outcome, Record, Sweep,
    Values,
};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::process_seconds as cpu_seconds;

fn sweep(n: u64, singular_rtol: f64) -> Sweep {
    let c = softlub::Preset::Fig5Fast.case();
    let base = Base::new(
        ModelKind::Asymptotic,
        c.params,
        c.initial,
        SolveOptions {
            t_end: 50.0,
            rtol: 1e-8,
            atol: 1e-10,
            singular_rtol,
            ..Default::default()
        },
    );
    let axis = GridAxis {
        axis: Axis::XDot0,
        values: Values::Linspace {
            start: 0.0,
            stop: 5.0,
            n,
        },
    };
    Sweep::new(base, vec![axis], None).expect("valid sweep")
}

/// Every row of `s` on `threads` threads, in blocks of `block` rows; `batch`:
/// each block through the batch integrator ([`evaluate_records`]), else row
/// by row through the scalar driver ([`evaluate`]).
fn run_all_with(s: &Sweep, threads: usize, batch: bool, block: u64) -> Vec<(Record, String)> {
    let next = AtomicU64::new(0);
    let mut parts: Vec<Vec<(u64, Record, String)>> = Vec::new();
    let o = ClassifyOptions::default();
    std::thread::scope(|sc| {
        let hs: Vec<_> = (0..threads)
            .map(|_| {
                sc.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(block, Ordering::Relaxed);
                        if i >= s.len() {
                            break;
                        }
                        let rows = i..(i + block).min(s.len());
                        if batch {
                            let bases: Vec<_> = rows
                                .clone()
                                .map(|j| s.setup(j).expect("validated"))
                                .collect();
                            for (j, (r, e)) in rows.zip(evaluate_records(&bases, &o)) {
                                let row = r.csv_fields(e.as_ref());
                                out.push((j, r, row));
                            }
                        } else {
                            for j in rows {
                                let (r, row) = evaluate(&s.setup(j).expect("validated"), &o);
                                out.push((j, r, row));
                            }
                        }
                    }
                    out
                })
            })
            .collect();
        parts = hs.into_iter().map(|h| h.join().unwrap()).collect();
    });
    let mut rows: Vec<_> = parts.into_iter().flatten().collect();
    rows.sort_by_key(|r| r.0);
    rows.into_iter().map(|r| (r.1, r.2)).collect()
}

fn run_all(s: &Sweep, threads: usize) -> Vec<(Record, String)> {
    run_all_with(s, threads, false, 64)
}

/// Scalar driver against the batch integrator on the same sweep, alternating
/// (`rounds` rounds of scalar then batch, 2 threads): the rows must be
/// identical; prints the median CPU time per trajectory of each.
fn side_by_side(n: u64, rounds: usize) {
    let s = sweep(n, 1e-11);
    println!(
        "scalar vs batch ({} lanes), {n} trajectories, singular_rtol 1e-11, 2 threads, \
         {rounds} alternating rounds",
        softlub::solve::batch::DEFAULT_LANES
    );
    // scalar, then the batch with blocks of 64 and 256 rows
    let variants = [
        ("scalar", false, 64),
        ("batch 64", true, 64),
        ("batch 256", true, 256),
    ];
    let mut cpu: Vec<Vec<f64>> = vec![Vec::new(); variants.len()];
    let mut first: Option<Vec<String>> = None;
    let mut evals = [0.0; 3];
    for _ in 0..rounds {
        for (m, &(_, batch, block)) in variants.iter().enumerate() {
            let c0 = cpu_seconds();
            let rows = run_all_with(&s, 2, batch, block);
            cpu[m].push((cpu_seconds() - c0) * 1e6 / n as f64);
            evals[m] = rows.iter().map(|r| r.0.rhs_evals).sum::<usize>() as f64 / n as f64;
            let texts: Vec<String> = rows.into_iter().map(|r| r.1).collect();
            match &first {
                None => first = Some(texts),
                Some(r) => assert!(r == &texts, "batch rows differ from the scalar rows"),
            }
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let base = median(&mut cpu[0].clone());
    for (m, &(name, _, _)) in variants.iter().enumerate() {
        let med = median(&mut cpu[m]);
        println!(
            "{name:>9}: CPU {med:.1} us/traj (rounds {:.1?}) -> {:.2e}/min on 2 cores; \
             rhs evals {:.1}/traj; {:.3} of scalar",
            cpu[m],
            2.0 * 60.0 * 1e6 / med,
            evals[m],
            med / base
        );
    }
    println!("rows identical");
}

/// The integration alone (no classification, no CSV): the scalar driver
/// against the batch integrator with 1, 2, 4 and 8 lanes on the jobs of the
/// sweep, one thread, alternating for `rounds` rounds; every batch run must
/// equal its scalar run.
fn lanes(n: u64, rounds: usize) {
    use softlub::solve::batch::{run_batch, Job};
    let s = sweep(n, 1e-11);
    let jobs: Vec<Job> = (0..s.len())
        .map(|i| {
            let b = s.setup(i).expect("validated");
            Job {
                model: softlub::model::Asymptotic::new(b.params),
                initial: b.initial,
                opts: b.opts.clone(),
            }
        })
        .collect();
    let want: Vec<_> = jobs
        .iter()
        .map(|j| softlub::solve::run(&j.model, j.initial, &j.opts))
        .collect();
    let evals: usize = want
        .iter()
        .map(|r| r.as_ref().map_or(0, |r| r.trajectory.stats.rhs_evals))
        .sum();
    println!(
        "integration only, {n} trajectories, 1 thread, {rounds} alternating rounds, \
         {:.1} rhs evals/traj",
        evals as f64 / n as f64
    );
    let names = ["scalar", "1 lane", "2 lanes", "4 lanes", "8 lanes"];
    let mut cpu: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    // SWEEP_VARIANTS=0,4: only the scalar driver and 8 lanes (for profiling)
    let only: Option<Vec<usize>> = std::env::var("SWEEP_VARIANTS")
        .ok()
        .map(|v| v.split(',').filter_map(|x| x.trim().parse().ok()).collect());
    for _ in 0..rounds {
        for (m, times) in cpu.iter_mut().enumerate() {
            if only.as_ref().is_some_and(|o| !o.contains(&m)) {
                continue;
            }
            let c0 = cpu_seconds();
            let got = match m {
                0 => jobs
                    .iter()
                    .map(|j| softlub::solve::run(&j.model, j.initial, &j.opts))
                    .collect(),
                1 => run_batch::<1>(&jobs),
                2 => run_batch::<2>(&jobs),
                3 => run_batch::<4>(&jobs),
                _ => run_batch::<8>(&jobs),
            };
            times.push((cpu_seconds() - c0) * 1e6 / n as f64);
            assert!(got == want, "{} differs from the scalar runs", names[m]);
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    };
    let base = median(&mut cpu[0].clone());
    for (name, v) in names.iter().zip(&mut cpu) {
        let Some(m) = median(v) else {
            println!("{name:>8}: skipped (SWEEP_VARIANTS)");
            continue;
        };
        let of_scalar = base.map_or("-".to_string(), |b| format!("{:.3}", m / b));
        println!(
            "{name:>8}: {m:6.1} us/traj CPU ({:.2e}/min on 2 cores), {of_scalar} of scalar; \
             {:.1} ns per rhs eval all-in",
            2.0 * 60.0 * 1e6 / m,
            m * 1e3 * n as f64 / evals as f64
        );
    }
}

/// The right-hand side alone: `Model::derivative` of the Fig. 5 model on
/// independent states (the calls overlap), and `AsymptoticLanes::<8>` on 8
/// states at once (baseline x86-64 and, where the processor has it,
/// AVX-512F); nanoseconds per evaluation (per lane), best of 5.
fn rhs_cost() {
    use softlub::model::{Asymptotic, AsymptoticLanes, Model};
    let m = Asymptotic::new(softlub::Preset::Fig5Fast.case().params);
    let y0 = [0.8, 0.1, 0.2, -0.3, 1.5, 0.4];
    let n = 4_000_000usize;
    let time = |f: &mut dyn FnMut() -> f64| {
        let mut best = f64::INFINITY;
        let mut sink = 0.0;
        for _ in 0..5 {
            let t0 = Instant::now();
            sink += f();
            best = best.min(t0.elapsed().as_secs_f64());
        }
        (best, sink)
    };
    let (ts, s1) = time(&mut || {
        // four independent states per iteration, four accumulators
        let mut acc = [0.0; 4];
        let mut dy = [0.0; 6];
        let mut y = [y0; 4];
        for _ in 0..n / 4 {
            for (a, y) in acc.iter_mut().zip(&mut y) {
                y[0] += 1e-9;
                m.derivative(y, &mut dy);
                *a += dy[3] + dy[4] + dy[5];
            }
        }
        acc.iter().sum()
    });
    let lanes = AsymptoticLanes::<8>::splat(&m);
    #[inline(always)]
    fn batch(lanes: &AsymptoticLanes<8>, y0: &[f64; 6], n: usize) -> f64 {
        let mut acc = [0.0; 8];
        let mut dy = [[0.0; 8]; 6];
        let mut y: [[f64; 8]; 6] = std::array::from_fn(|k| [y0[k]; 8]);
        for _ in 0..n / 8 {
            for d in &mut y[0] {
                *d += 1e-9;
            }
            lanes.derivative(&y, &mut dy);
            for l in 0..8 {
                acc[l] += dy[3][l] + dy[4][l] + dy[5][l];
            }
        }
        acc.iter().sum()
    }
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn batch_avx512(lanes: &AsymptoticLanes<8>, y0: &[f64; 6], n: usize) -> f64 {
        batch(lanes, y0, n)
    }
    let (tb, s2) = time(&mut || batch(&lanes, &y0, n));
    println!(
        "rhs alone: scalar {:.2} ns/eval; 8 lanes (x86-64 baseline) {:.2} ns/eval (sums {:.3e} {:.3e})",
        ts * 1e9 / n as f64,
        tb * 1e9 / n as f64,
        s1,
        s2
    );
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the processor has AVX-512F (checked just above).
        let (t5, s5) = time(&mut || unsafe { batch_avx512(&lanes, &y0, n) });
        println!(
            "rhs alone: 8 lanes (AVX-512F) {:.2} ns/eval (sum {:.3e})",
            t5 * 1e9 / n as f64,
            s5
        );
    }
}

/// The full thin-film model on the same sweep (`sweep_throughput full [N]`,
/// default 600 trajectories, default full-model options). The rows must be
/// identical between thread counts, and the rows at X_G'(0) = 2.1 and 2.5
/// must end within 1e-3 of the grid-converged Delta(50), X_G'(50) of
/// docs/full-model.md (the axis is chosen to contain both values).
fn full_model(n: u64) {
    let c = softlub::Preset::Fig5Fast.case();
    let base = Base::new(
        ModelKind::Full,
        c.params,
        c.initial,
        SolveOptions {
            t_end: 50.0,
            rtol: 1e-8,
            atol: 1e-10,
            ..Default::default()
        },
    );
    // 0, 0.1, ..: the values 2.1 and 2.5 are grid points when n - 1 is a multiple of 50
    let n = n.div_ceil(50) * 50 + 1;
    let axis = GridAxis {
        axis: Axis::XDot0,
        values: Values::Linspace {
            start: 0.0,
            stop: 5.0,
            n,
        },
    };
    let s = Sweep::new(base, vec![axis], None).expect("valid sweep");
    println!(
        "Full model, Fig. 5 setup, x_dot0 in [0, 5], {n} trajectories, T_end = 50, default \
         full-model options"
    );
    let reference = [
        (2.1, 0.247882009, 1.663447216),
        (2.5, 0.251585024, 1.680186920),
    ];
    let mut first: Option<Vec<String>> = None;
    for threads in [1usize, 2] {
        let (t0, c0) = (Instant::now(), cpu_seconds());
        let rows = run_all(&s, threads);
        let (dt, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
        for &(x0, d_ref, x_ref) in &reference {
            let i = (x0 / 5.0 * (n - 1) as f64).round() as usize;
            let st = rows[i].0.state.expect("a state");
            let (ed, ex) = (
                (st.delta / d_ref - 1.0).abs(),
                (st.x_g_dot / x_ref - 1.0).abs(),
            );
            assert!(
                ed < 1e-3 && ex < 1e-3,
                "X_G'(0) = {x0}: errors {ed:e}, {ex:e}"
            );
        }
        assert!(rows.iter().all(|r| r.0.outcome != Outcome::SolverFailure));
        let texts: Vec<String> = rows.iter().map(|r| r.1.clone()).collect();
        match &first {
            None => first = Some(texts),
            Some(r) => assert!(r == &texts, "rows differ between thread counts"),
        }
        let steps: usize = rows.iter().map(|r| r.0.steps).sum();
        println!(
            "threads {threads}: wall {:.1} traj/s ({:.2e}/min); CPU {:.2} ms/traj -> {:.2e}/min \
             on 2 idle cores; mean steps {:.1}",
            n as f64 / dt,
            n as f64 / dt * 60.0,
            cpu * 1e3 / n as f64,
            2.0 * 60.0 * n as f64 / cpu,
            steps as f64 / n as f64
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    if std::env::args().nth(1).as_deref() == Some("rhs") {
        rhs_cost();
        return Ok(());
    }
    if std::env::args().nth(1).as_deref() == Some("lanes") {
        let n = std::env::args()
            .nth(2)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(5_000);
        let rounds = std::env::args()
            .nth(3)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(3);
        lanes(n, rounds);
        return Ok(());
    }
    if std::env::args().nth(1).as_deref() == Some("batch") {
        let n = std::env::args()
            .nth(2)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(20_000);
        let rounds = std::env::args()
            .nth(3)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(5);
        side_by_side(n, rounds);
        return Ok(());
    }
    if std::env::args().nth(1).as_deref() == Some("full") {
        let n = std::env::args()
            .nth(2)
            .map(|s| s.parse())
            .transpose()?
            .unwrap_or(600);
        full_model(n);
        return Ok(());
    }
    let n: u64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(20_000);
    println!(
        "Fig. 5 setup (alpha = pi/4, xi = 1, kappa = epsilon = 0.1), x_dot0 in [0, 5], \
         {n} trajectories, T_end = 50, rtol = 1e-8, atol = 1e-10"
    );
    let mut per_tol: Vec<Vec<Record>> = Vec::new();
    for singular_rtol in [1e-11, 1e-6] {
        let s = sweep(n, singular_rtol);
        let mut reference: Option<Vec<String>> = None;
        for threads in [1usize, 2] {
            let (t0, c0) = (Instant::now(), cpu_seconds());
            let rows = run_all(&s, threads);
            let (dt, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
            let steps: usize = rows.iter().map(|r| r.0.steps).sum();
            let rhs: usize = rows.iter().map(|r| r.0.rhs_evals).sum();
            let crash = rows
                .iter()
                .filter(|r| r.0.outcome == Outcome::SingularCrash)
                .count();
            let u_crash = crash as f64 / n as f64 * 5.0;
            assert!(
                (u_crash - 2.19).abs() < 0.02,
                "crash fraction wrong: {u_crash}"
            );
            let texts: Vec<String> = rows.iter().map(|r| r.1.clone()).collect();
            match &reference {
                None => reference = Some(texts),
                Some(r) => assert!(r == &texts, "rows differ between thread counts"),
            }
            println!(
                "singular_rtol {singular_rtol:e}, threads {threads}: wall {:.0} traj/s ({:.2e}/min); \
                 CPU {:.1} us/traj -> {:.2e}/min on 2 idle cores; mean steps {:.1}, rhs evals {:.1}",
                n as f64 / dt,
                n as f64 / dt * 60.0,
                cpu * 1e6 / n as f64,
                2.0 * 60.0 * n as f64 / cpu,
                steps as f64 / n as f64,
                rhs as f64 / n as f64,
            );
            if threads == 2 {
                per_tol.push(rows.into_iter().map(|r| r.0).collect());
            }
        }
    }
    // The looser singular tolerance changes no class, and the stop times little.
    let (a, b) = (&per_tol[0], &per_tol[1]);
    let mut dmax: f64 = 0.0;
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x.outcome, y.outcome);
        dmax = dmax.max((x.t_stop - y.t_stop).abs());
    }
    println!(
        "singular_rtol 1e-6 vs 1e-11: identical classes, max |t_stop difference| = {dmax:.2e}"
    );
    Ok(())
}
