//! softlub's side of the peer comparison (`bench/peers/run`).
//!
//! ```text
//! cargo run --release --example peer_timing -- \
//!     --problems fig2,fig5-fast:rigid --rtols 1e-6,1e-8 [--atol-factor 1e-2] \
//!     [--methods auto,dop853,radau5] [--min-time 0.05] [--rhs-cost]
//! ```
//!
//! A problem is a preset name (asymptotic model, Eq. (tdirect)) or
//! `preset:rigid` (the rigid-wall model of Appendix A). For each problem,
//! rtol and method (`SolveOptions::method`, default `auto`) it prints one JSON line: the stop (reason, time, state), the solver
//! statistics and the mean wall time per trajectory over repeated runs lasting
//! at least `--min-time` seconds (`Output::EndsOnly`, atol = rtol x
//! atol-factor). With `--rhs-cost` each line also carries `rhs_ns`, the cost of
//! one evaluation of the model's state derivative alone, timed in a tight loop
//! of independent calls, and `rhs_latency_ns`, the same with each call
//! depending on the previous one (as Runge–Kutta stages do).
use softlub::model::{Asymptotic, Model, Rigid};
use softlub::solve::{run, Block, Method, Output, SolveOptions, StopReason};
use softlub::Preset;
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut problems = String::from("fig2");
    let mut rtols = String::from("1e-8");
    let mut atol_factor = 1e-2;
    let mut min_time = 0.05;
    let mut rhs_cost = false;
    let mut methods = String::from("auto");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--problems" => problems = val()?,
            "--rtols" => rtols = val()?,
            "--atol-factor" => atol_factor = val()?.parse()?,
            "--min-time" => min_time = val()?.parse()?,
            "--methods" => methods = val()?,
            "--rhs-cost" => rhs_cost = true,
            _ => return Err(format!("unknown argument {a}").into()),
        }
    }
    let methods: Vec<(&'static str, Method)> = methods
        .split(',')
        .map(|m| match m {
            "auto" => Ok(("auto", Method::Auto)),
            "dop853" => Ok(("dop853", Method::Dop853)),
            "radau5" => Ok(("radau5", Method::Radau5)),
            _ => Err(format!("unknown method {m} (auto, dop853, radau5)")),
        })
        .collect::<Result<_, _>>()?;
    let rtols: Vec<f64> = rtols.split(',').map(str::parse).collect::<Result<_, _>>()?;
    let cfg = Config {
        rtols,
        methods,
        atol_factor,
        min_time,
        rhs_cost,
    };
    for name in problems.split(',') {
        let (preset, rigid) = match name.strip_suffix(":rigid") {
            Some(p) => (p, true),
            None => (name, false),
        };
        let preset = Preset::from_name(preset).ok_or(format!("unknown preset {preset}"))?;
        let case = preset.case();
        // Concrete model types (static dispatch), as a user would call `run`.
        if rigid {
            problem(name, &Rigid::new(case.params), &case, &cfg)?;
        } else {
            let m = Asymptotic::new(case.params);
            problem(name, &m, &case, &cfg)?;
        }
    }
    Ok(())
}

/// Command-line settings shared by every problem.
struct Config {
    rtols: Vec<f64>,
    methods: Vec<(&'static str, Method)>,
    atol_factor: f64,
    min_time: f64,
    rhs_cost: bool,
}

/// Time one problem at each rtol and method and print its JSON lines.
fn problem<M: Model>(
    name: &str,
    model: &M,
    case: &softlub::Case,
    cfg: &Config,
) -> Result<(), Box<dyn std::error::Error>> {
    let Config {
        rtols,
        methods,
        atol_factor,
        min_time,
        rhs_cost,
    } = cfg;
    let (atol_factor, min_time) = (*atol_factor, *min_time);
    let rhs_ns = rhs_cost.then(|| rhs_cost_ns(model, case.initial.state().to_array()));
    {
        for (&rtol, &(method_name, method)) in rtols
            .iter()
            .flat_map(|r| methods.iter().map(move |m| (r, m)))
        {
            let opts = SolveOptions {
                method,
                t_end: case.t_end,
                rtol,
                atol: rtol * atol_factor,
                output: Output::EndsOnly,
                ..Default::default()
            };
            let mut line = serde_json::json!({
                "tool": "softlub", "method": method_name, "problem": name,
                "rtol": rtol, "atol": opts.atol,
                "params": [case.params.alpha(), case.params.xi(), case.params.kappa(),
                           case.params.epsilon(), case.t_end],
            });
            if let Some((thr, lat)) = rhs_ns {
                line["rhs_ns"] = thr.into();
                line["rhs_latency_ns"] = lat.into();
            }
            let start = Instant::now();
            let mut reps = 0u32;
            let first = run(model, case.initial, &opts);
            reps += 1;
            match first {
                Err(e) => {
                    line["ok"] = false.into();
                    line["error"] = e.to_string().into();
                    line["time_s"] = start.elapsed().as_secs_f64().into();
                }
                Ok(r) => {
                    while start.elapsed().as_secs_f64() < min_time {
                        black_box(run(model, black_box(case.initial), &opts)?);
                        reps += 1;
                    }
                    let t = &r.trajectory;
                    let stop = match t.stop.reason {
                        StopReason::EndTime => "end_time",
                        StopReason::Singularity {
                            block: Block::Normal,
                            ..
                        } => "singularity",
                        StopReason::Singularity {
                            block: Block::Tangential,
                            ..
                        } => "singularity_tangential",
                        StopReason::Contact { .. } => "contact",
                        StopReason::LubricationLost { .. } => "lubrication_lost",
                        other => other.name(),
                    };
                    line["ok"] = true.into();
                    line["stop"] = stop.into();
                    line["reason"] = serde_json::to_value(t.stop.reason)?;
                    line["t"] = t.stop.t.into();
                    line["y"] = t.stop.state.to_array().to_vec().into();
                    line["steps"] = t.stats.steps.into();
                    line["rejected"] = t.stats.rejected.into();
                    line["rhs_evals"] = t.stats.rhs_evals.into();
                    line["time_s"] = (start.elapsed().as_secs_f64() / f64::from(reps)).into();
                }
            }
            line["repeats"] = reps.into();
            println!("{line}");
        }
    }
    Ok(())
}

/// Nanoseconds per call of `Model::derivative` alone: `(throughput, latency)`.
///
/// Throughput: independent calls over slightly varied states, which the CPU
/// overlaps. Latency: each call's input depends on the previous call's output
/// (through a multiply by an opaque zero), as the stages of a Runge–Kutta step
/// do; this is the cost the integrator actually pays per evaluation.
fn rhs_cost_ns<M: Model>(model: &M, y0: [f64; 6]) -> (f64, f64) {
    let mut y = y0;
    let mut dy = [0.0; 6];
    let n = 2_000_000u32;
    let (mut thr, mut lat) = (f64::INFINITY, f64::INFINITY);
    let zero = black_box(0.0);
    for _ in 0..5 {
        let start = Instant::now();
        for i in 0..n {
            y[0] = y0[0] * (1.0 + 1e-9 * f64::from(i & 1023));
            model.derivative(black_box(&y), &mut dy);
            black_box(&dy);
        }
        thr = thr.min(start.elapsed().as_secs_f64() * 1e9 / f64::from(n));
        y = y0;
        let start = Instant::now();
        for _ in 0..n {
            model.derivative(&y, &mut dy);
            y[0] = y0[0] + zero * dy[3];
            y[3] = y0[3] + zero * dy[5];
        }
        black_box(&y);
        lat = lat.min(start.elapsed().as_secs_f64() * 1e9 / f64::from(n));
    }
    (thr, lat)
}
