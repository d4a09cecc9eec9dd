//! Full thin-film model: cost and convergence against grid size on Fig. 2,
//! and every paper preset run with the full model beside the asymptotic one.
//!
//! `cargo run --release -p softlub --example full_grid_study`

use softlub::full::{self, FullOptions, InitialPressure};
use softlub::model::{Asymptotic, OrderReduced};
use softlub::solve::{self, Output, SolveOptions};
use softlub::Preset;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let presets = std::env::args().any(|a| a == "--presets");
    let case = Preset::Fig2.case();
    println!(
        "Fig. 2 (T = 0..{}), initial pressure 0, 1001 samples",
        case.t_end
    );
    println!(
        "{:>6} {:>6} {:>6} {:>8} {:>8} {:>9} {:>10} {:>13} {:>13}",
        "N", "L", "rtol", "steps", "rejected", "jac_evals", "time [s]", "Delta(10)", "X_G'(100)"
    );
    for (n, l, rtol) in [
        (101, 40.0, 1e-6),
        (201, 40.0, 1e-6),
        (401, 40.0, 1e-6),
        (801, 40.0, 1e-6),
        (1601, 40.0, 1e-6),
        (401, 80.0, 1e-6),
        (401, 40.0, 1e-8),
    ] {
        let opts = SolveOptions {
            t_end: case.t_end,
            output: Output::Uniform(1001),
            ..SolveOptions::default()
        };
        let fo = FullOptions {
            n_grid: n,
            half_width: l,
            rtol: Some(rtol),
            ..FullOptions::default()
        };
        // best of 3 (the machine is shared)
        let mut dt = f64::INFINITY;
        let mut r = None;
        for _ in 0..3 {
            let t0 = Instant::now();
            r = Some(full::run(&case.params, case.initial, &opts, &fo)?);
            dt = dt.min(t0.elapsed().as_secs_f64());
        }
        let r = r.expect("ran");
        let tr = &r.trajectory;
        let d10 = tr
            .samples
            .iter()
            .find(|s| (s.t - 10.0).abs() < 1e-9)
            .map(|s| s.state.delta);
        let xd = tr.stop.state.x_g_dot;
        // the benchmark checks its own answer: finite, ran to the end, conserved volume
        assert_eq!(tr.stop.reason.name(), "end_time");
        assert!(r.mass_defect < 1e-10);
        let d10 = d10.unwrap_or(f64::NAN);
        println!(
            "{n:>6} {l:>6} {rtol:>6.0e} {:>8} {:>8} {:>9} {dt:>10.4} {d10:>13.8} {xd:>13.8}",
            tr.stats.steps, tr.stats.rejected, tr.stats.jac_evals
        );
    }

    if !presets {
        return Ok(());
    }
    println!();
    println!("Presets: asymptotic (tdirect) vs full (N = 401, L = 40), initial pressure 0 / quasi-static");
    for p in Preset::ALL {
        let c = p.case();
        let opts = SolveOptions {
            t_end: c.t_end,
            output: Output::Uniform(2001),
            ..SolveOptions::default()
        };
        let a = solve::run(&Asymptotic::new(c.params), c.initial, &opts)?;
        let at = &a.trajectory;
        println!(
            "{:<12} asymptotic: stop {:<16} T = {:>8.4} Delta = {:>9.5} X_G' = {:>8.4} Theta' = {:>8.4}",
            p.name(),
            at.stop.reason.name(),
            at.stop.t,
            at.stop.state.delta,
            at.stop.state.x_g_dot,
            at.stop.state.theta_dot
        );
        match solve::run(&OrderReduced::new(c.params), c.initial, &opts) {
            Ok(o) => {
                let ot = &o.trajectory;
                println!(
                    "{:<12} order-red.: stop {:<16} T = {:>8.4} Delta = {:>9.5} X_G' = {:>8.4} Theta' = {:>8.4}",
                    p.name(),
                    ot.stop.reason.name(),
                    ot.stop.t,
                    ot.stop.state.delta,
                    ot.stop.state.x_g_dot,
                    ot.stop.state.theta_dot
                );
            }
            Err(e) => println!("{:<12} order-red.: error: {e}", p.name()),
        }
        for ip in [InitialPressure::Zero, InitialPressure::QuasiStatic] {
            let fo = FullOptions {
                n_grid: 401,
                half_width: 40.0,
                initial_pressure: ip,
                snapshot_times: vec![c.t_end],
                ..FullOptions::default()
            };
            let t0 = Instant::now();
            let r = full::run(&c.params, c.initial, &opts, &fo)?;
            let tr = &r.trajectory;
            let dmin = tr
                .samples
                .iter()
                .map(|s| s.state.delta)
                .fold(f64::INFINITY, f64::min);
            let dmax = tr
                .samples
                .iter()
                .map(|s| s.state.delta)
                .fold(f64::NEG_INFINITY, f64::max);
            let late: Vec<f64> = tr
                .samples
                .iter()
                .filter(|s| s.t >= 0.8 * tr.stop.t)
                .map(|s| s.state.delta)
                .collect();
            let late_mean = late.iter().sum::<f64>() / late.len().max(1) as f64;
            let hmin = tr
                .samples
                .iter()
                .map(|s| s.diag.values()[1])
                .fold(0.0, f64::max);
            let xmin = tr
                .samples
                .iter()
                .map(|s| s.state.x_g_dot)
                .fold(f64::INFINITY, f64::min);
            let hend = r
                .snapshots
                .last()
                .map(|sn| sn.h.iter().cloned().fold(f64::INFINITY, f64::min))
                .unwrap_or(f64::NAN);
            println!("{:<12}   min X_G' {xmin:.4}, min H at T_end {hend:.4}", "");
            println!(
                "{:<12} full {:<5}: stop {:<16} T = {:>8.4} Delta = {:>9.5} X_G' = {:>8.4} Theta' = {:>8.4} \
                 Delta in [{dmin:.4}, {dmax:.4}], mean(last 20%) {late_mean:.4}, max defl {hmin:.3}, {} steps, {:.3} s",
                p.name(),
                if ip == InitialPressure::Zero { "P0=0" } else { "qs" },
                tr.stop.reason.name(),
                tr.stop.t,
                tr.stop.state.delta,
                tr.stop.state.x_g_dot,
                tr.stop.state.theta_dot,
                tr.stats.steps,
                t0.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}
