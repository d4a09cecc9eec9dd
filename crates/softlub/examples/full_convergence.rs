//! Full thin-film model: convergence against cost (grid, domain, tolerance).
//!
//! `cargo run --release -p softlub --example full_convergence [fig5|fig2] [N L c rtol]...`
//!
//! Without configurations it runs the study table of docs/full-model.md:
//! the Fig. 5 trajectories X_G'(0) = 2.1 and 2.5 (t_end 50, undeformed start)
//! or Fig. 2 (T = 100), at several grids and tolerances, against the
//! grid-converged answer (Richardson extrapolation of N = 1601 and 3201 on the
//! default sinh grid, rtol 1e-9). Cost is this thread's CPU time
//! (`clock_gettime`; the machine is shared, wall time is not meaningful),
//! best of 3.
use softlub::full::{self, FullOptions};
use softlub::solve::{Output, SolveOptions};
use softlub::{InitialState, Params, Preset};

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::thread_seconds as thread_cpu;

struct Case {
    name: String,
    params: Params,
    initial: InitialState,
    t_end: f64,
}

fn cases(which: &str) -> Vec<Case> {
    match which {
        "fig2" => {
            let c = Preset::Fig2.case();
            vec![Case {
                name: "fig2".into(),
                params: c.params,
                initial: c.initial,
                t_end: 100.0,
            }]
        }
        _ => [2.1, 2.5]
            .iter()
            .map(|&x| {
                let c = Preset::Fig5Fast.case();
                let mut s = c.initial.state();
                s.x_g_dot = x;
                Case {
                    name: format!("fig5 X'(0)={x}"),
                    params: c.params,
                    initial: InitialState::new(s).expect("valid"),
                    t_end: 50.0,
                }
            })
            .collect(),
    }
}

/// Terminal (Delta, X_G'), steps, CPU seconds (best of `reps`).
fn one(c: &Case, fo: &FullOptions, reps: usize) -> (f64, f64, usize, usize, f64) {
    let opts = SolveOptions {
        t_end: c.t_end,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..reps {
        let t0 = thread_cpu();
        let r = full::run(&c.params, c.initial, &opts, fo).expect("full run");
        best = best.min(thread_cpu() - t0);
        assert_eq!(r.trajectory.stop.reason.name(), "end_time", "{}", c.name);
        out = Some(r);
    }
    let r = out.expect("ran");
    let s = r.trajectory.stop.state;
    (
        s.delta,
        s.x_g_dot,
        r.trajectory.stats.steps,
        r.trajectory.stats.jac_evals,
        best,
    )
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    // `--no-ref`: skip the reference runs and time each configuration once
    // (for instruction counts under `valgrind --tool=callgrind`).
    let no_ref = args.iter().any(|a| a == "--no-ref");
    args.retain(|a| a != "--no-ref");
    let which = args.first().cloned().unwrap_or_else(|| "fig5".into());
    let mut configs: Vec<(usize, f64, f64, f64)> = Vec::new();
    for ch in args[1.min(args.len())..].chunks(4) {
        if ch.len() == 4 {
            configs.push((
                ch[0].parse().unwrap(),
                ch[1].parse().unwrap(),
                ch[2].parse().unwrap(),
                ch[3].parse().unwrap(),
            ));
        }
    }
    if configs.is_empty() {
        configs = vec![
            (401, 40.0, 1.0, 1e-8),
            (401, 40.0, 1.0, 1e-6),
            (201, 40.0, 1.0, 1e-6),
            (101, 40.0, 1.0, 1e-6),
            (101, 40.0, 1.0, 1e-5),
            (101, 40.0, 1.0, 1e-4),
        ];
    }
    for c in cases(&which) {
        let fo = |n, l, cw, rtol| FullOptions {
            n_grid: n,
            half_width: l,
            core_width: cw,
            rtol: Some(rtol),
            ..FullOptions::default()
        };
        let (dr, xr) = if no_ref {
            println!("{}: no reference", c.name);
            (f64::NAN, f64::NAN)
        } else {
            let (d1, x1, ..) = one(&c, &fo(1601, 40.0, 1.0, 1e-9), 1);
            let (d2, x2, ..) = one(&c, &fo(3201, 40.0, 1.0, 1e-9), 1);
            let (dr, xr) = ((4.0 * d2 - d1) / 3.0, (4.0 * x2 - x1) / 3.0);
            println!("{}: reference Delta = {dr:.9}, X_G' = {xr:.9} (N 1601: {d1:.9} {x1:.9}; 3201: {d2:.9} {x2:.9})", c.name);
            (dr, xr)
        };
        println!(
            "{:>6} {:>6} {:>5} {:>7} {:>6} {:>6} {:>12} {:>12} {:>9} {:>9} {:>9}",
            "N", "L", "c", "rtol", "steps", "jacs", "Delta", "X_G'", "err D", "err X'", "CPU ms"
        );
        for &(n, l, cw, rtol) in &configs {
            let (d, x, st, jc, cpu) = one(&c, &fo(n, l, cw, rtol), if no_ref { 1 } else { 3 });
            println!("{n:>6} {l:>6} {cw:>5} {rtol:>7.0e} {st:>6} {jc:>6} {d:>12.8} {x:>12.8} {:>9.2e} {:>9.2e} {:>9.2}",
                ((d - dr) / dr).abs(), ((x - xr) / xr).abs(), cpu * 1e3);
        }
    }
}
