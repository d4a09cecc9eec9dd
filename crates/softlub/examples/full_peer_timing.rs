//! softlub's side of the method-of-lines peer comparison of the full
//! thin-film model (`bench/peers/full_mol.py`).
//!
//! ```text
//! cargo run --release -p softlub --example full_peer_timing -- \
//!     [--problems fig2,fig4,fig7] [--n-grid 201] [--half-width 20] \
//!     [--rtol default|1e-10] [--atol 1e-12] [--reps 5] [--times 1,10,50] [--grid]
//! ```
//!
//! For each preset it runs the full model (`softlub::full::run`, undeformed
//! start, Winkler wall) `--reps` times from the preset's initial state to its
//! end time and prints one JSON line: the stop (reason, time, rigid-body
//! state), the solver statistics and the CPU time of every repetition (this
//! thread's, `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`; NaN off 64-bit Linux)
//! and their median. `--rtol default` (the default) leaves `FullOptions::rtol` and
//! `atol` unset, i.e. softlub's defaults; a number sets both (`--atol`,
//! default `rtol / 100`). `--times` adds the rigid-body state at those times
//! (`samples`, the run's Hermite interpolation between steps); `--grid` adds
//! the grid nodes (`s`), so that a peer can check it discretises on the same
//! grid. The output is `Output::EndsOnly` unless `--times` is given.
use softlub::full::{self, FullOptions, Grid};
use softlub::solve::{Output, SolveOptions};
use softlub::Preset;

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::thread_seconds as thread_cpu;

/// Median of a non-empty slice (mean of the middle two for even lengths).
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = s.len();
    if k % 2 == 1 {
        s[k / 2]
    } else {
        0.5 * (s[k / 2 - 1] + s[k / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut problems = String::from("fig2,fig4,fig7");
    let mut fo = FullOptions::default();
    let mut rtol: Option<f64> = None;
    let mut atol: Option<f64> = None;
    let mut reps = 5usize;
    let mut times: Vec<f64> = Vec::new();
    let mut print_grid = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--problems" => problems = val()?,
            "--n-grid" => fo.n_grid = val()?.parse()?,
            "--half-width" => fo.half_width = val()?.parse()?,
            "--rtol" => {
                let v = val()?;
                rtol = if v == "default" {
                    None
                } else {
                    Some(v.parse()?)
                };
            }
            "--atol" => atol = Some(val()?.parse()?),
            "--reps" => reps = val()?.parse::<usize>()?.max(1),
            "--times" => {
                times = val()?
                    .split(',')
                    .map(str::parse)
                    .collect::<Result<_, _>>()?
            }
            "--grid" => print_grid = true,
            _ => return Err(format!("unknown argument {a}").into()),
        }
    }
    fo.rtol = rtol;
    fo.atol = rtol.map(|r| atol.unwrap_or(r * 1e-2));
    for name in problems.split(',') {
        let preset = Preset::from_name(name).ok_or(format!("unknown preset {name}"))?;
        let case = preset.case();
        let output = if times.is_empty() {
            Output::EndsOnly
        } else {
            Output::Times(times.clone())
        };
        let opts = SolveOptions {
            t_end: case.t_end,
            output,
            ..SolveOptions::default()
        };
        let mut cpu = Vec::with_capacity(reps);
        let mut last = None;
        for _ in 0..reps {
            let t0 = thread_cpu();
            let r = full::run(&case.params, case.initial, &opts, &fo)?;
            cpu.push(thread_cpu() - t0);
            last = Some(r);
        }
        let r = last.ok_or("no run")?;
        let t = &r.trajectory;
        let p = &case.params;
        let mut line = serde_json::json!({
            "tool": "softlub", "method": "rodas4", "problem": name,
            "n_grid": fo.n_grid, "half_width": fo.half_width, "core_width": fo.core_width,
            "rtol": fo.rtol, "atol": fo.atol,
            "params": [p.alpha(), p.xi(), p.kappa(), p.epsilon(), case.t_end],
            "y0": case.initial.state().to_array().to_vec(),
            "stop": t.stop.reason.name(), "t": t.stop.t,
            "y": t.stop.state.to_array().to_vec(),
            "steps": t.stats.steps, "rejected": t.stats.rejected,
            "rhs_evals": t.stats.rhs_evals, "jac_evals": t.stats.jac_evals,
            "mass_defect": r.mass_defect,
            "cpu_s": cpu.clone(), "cpu_median_s": median(&cpu), "repeats": reps,
        });
        if !times.is_empty() {
            let s: Vec<serde_json::Value> = t
                .samples
                .iter()
                .map(|s| serde_json::json!({"t": s.t, "y": s.state.to_array().to_vec()}))
                .collect();
            line["samples"] = s.into();
        }
        if print_grid {
            line["s"] = Grid::new(&fo.grid())?.s.into();
        }
        println!("{line}");
    }
    Ok(())
}
