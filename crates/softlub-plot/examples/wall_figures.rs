//! Figs. 4, 5 and 7 of Salez & Mahadevan (2015) on other wall laws: the full
//! thin-film model on the paper's Winkler wall, on the incompressible layer
//! with the same small-compliance lift at Delta = 1 (kappa_inc = 2 kappa / 15)
//! and on Kelvin–Voigt walls (tau = 0.1 and 1), beside the rigid wall.
//!
//! ```text
//! cargo run --release -p softlub-plot --example wall_figures -- figures [DIR] [--csv]
//! cargo run --release -p softlub-plot --example wall_figures -- convergence
//! ```
//!
//! `figures` writes `DIR/walls-fig4.png`, `walls-fig5.png`, `walls-fig7.png`
//! (default `DIR` = `docs/img`; with `--csv` also the tidy data of each, as
//! `softlub figures` writes it) and prints, for every run, how it ended and
//! its final state, then each wall's terminal sliding state (steady force
//! balance, `softlub::full::terminal_sliding_on`) beside the closed forms of
//! `docs/wall-laws.md`. `convergence` prints the final Delta and X_G' of the
//! Fig. 7 and Fig. 4 runs of every wall against the grid size N and the
//! integrator's tolerance, with the largest node-to-node oscillation of the
//! deflection at the end (`walls::odd_even`).
//!
//! Every run is `softlub run --preset P --model full --wall W --kappa K
//! [--tau T]` with the defaults (undeformed start, N = 201, L = 20, rtol
//! floor 1e-4), except on the incompressible layer: N = 801, and its sliding
//! runs (Figs. 5 and 7) sampled to T = 3 only. On that wall the deflection
//! of a sliding run forms a front at about T = 2, where the run stops
//! (`deflection_front`, `docs/wall-laws.md`).
use softlub::closed_form::{delta_c1, delta_inf, u_c, u_inf};
use softlub::full::{terminal_sliding_on, GridOptions, WallLaw};
use softlub::{Params, Preset};
use softlub_plot::data;
use softlub_plot::panels::{fmt, params_line, stop_sentence};
use softlub_plot::render::{render_at, Format};
use softlub_plot::walls::{self, Quantity, WallCase, WallRun};
use std::path::{Path, PathBuf};

/// Resolution of the PNGs (modest files; the layout is resolution-free).
const DPI: f64 = 110.0;
/// Compliance of the paper's figures.
const KAPPA: f64 = 0.1;
/// Kelvin–Voigt relaxation times.
const TAUS: [f64; 2] = [0.1, 1.0];
/// Grid of the incompressible layer's runs.
const N_INC: usize = 801;
/// End of the incompressible layer's sliding runs (they stop at the
/// deflection front before it; the samples are spread over this span).
const T_INC: f64 = 3.0;

/// `preset` on every wall of `cases` to `t_end` (the incompressible layer on
/// `N_INC` nodes, and, when `sliding`, only to `T_INC`).
fn run_walls(
    preset: Preset,
    cases: &[WallCase],
    t_end: f64,
    samples: usize,
    sliding: bool,
) -> Result<Vec<WallRun>, Box<dyn std::error::Error>> {
    let mut v = Vec::new();
    for c in cases {
        let inc = c.wall == WallLaw::Incompressible;
        let t = if inc && sliding { T_INC } else { t_end };
        let n = if inc && sliding {
            ((samples - 1) as f64 * T_INC / t_end).ceil() as usize + 1
        } else {
            samples
        };
        let mut pb = c.problem(preset, t, n.max(2))?;
        if inc {
            pb.full.n_grid = N_INC;
        }
        let run = pb.integrate()?.0;
        v.push(WallRun {
            case: c.clone(),
            run,
        });
    }
    Ok(v)
}

fn walls_of(rigid: bool) -> Vec<WallCase> {
    let mut v = Vec::new();
    if rigid {
        v.push(WallCase::rigid());
    }
    v.push(WallCase::winkler(KAPPA));
    v.push(WallCase::incompressible_matched(KAPPA));
    for t in TAUS {
        v.push(WallCase::kelvin_voigt(KAPPA, t));
    }
    v
}

fn write(
    fig: &softlub_plot::Figure,
    dir: &Path,
    id: &str,
    csv: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let png = dir.join(format!("{id}.png"));
    std::fs::write(&png, render_at(fig, Format::Png, DPI)?)?;
    eprintln!("wrote {}", png.display());
    if csv {
        let c = dir.join(format!("{id}.csv"));
        std::fs::write(&c, data::csv(id, fig)?)?;
        eprintln!("wrote {}", c.display());
    }
    Ok(())
}

fn table(name: &str, runs: &[WallRun]) {
    println!("\n{name}\n");
    println!("| wall | stop | T | Delta | min H | X_G' | Theta' | steps |");
    println!("|---|---|---|---|---|---|---|---|");
    for w in runs {
        let t = &w.run.trajectory;
        let last = t.samples.last().expect("samples");
        println!(
            "| {} | {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {} |",
            softlub_plot::text::plain(&w.case.label),
            t.stop.reason.name(),
            fmt(t.stop.t),
            t.stop.state.delta,
            Quantity::HMin.value(last),
            t.stop.state.x_g_dot,
            t.stop.state.theta_dot,
            t.stats.steps
        );
    }
    for w in runs {
        println!(
            "- {}: {}",
            softlub_plot::text::plain(&w.case.label),
            stop_sentence(&w.run)
        );
    }
}

/// The incompressible layer's closed forms (`docs/wall-laws.md`): Delta_inf,
/// U_inf, U_c, Delta_c1.
fn incompressible_closed_forms(p: &Params) -> (f64, f64, f64, f64) {
    let (a, xi, k, e) = (p.alpha(), p.xi(), p.kappa(), p.epsilon());
    let d = (135.0 * k * a.sin().powi(2) / (64.0 * e * xi * a.cos())).powf(2.0 / 7.0);
    let u = 3.0 * a.sin() * d.sqrt() / (2.0 * xi * (2.0 * e).sqrt());
    let uc = (7.0 * a.cos() / 5.0).sqrt();
    let dc1 = (21.0 / 8.0 * k * xi).powf(2.0 / 9.0);
    (d, u, uc, dc1)
}

fn terminal_table() -> Result<(), Box<dyn std::error::Error>> {
    println!("\nTerminal sliding state (Fig. 7 parameters), N = 801, L = 20\n");
    println!("| wall | Delta_inf | U_inf | Theta'_inf | kappa max P / Delta | closed form Delta_inf | closed form U_inf | U_c | Delta_c1 |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let grid = GridOptions {
        n_grid: 801,
        ..GridOptions::default()
    };
    for c in walls_of(false) {
        let p = Preset::Fig7.case().params.with_kappa(c.kappa)?;
        let t = terminal_sliding_on(&c.wall, &p, &grid);
        let (cd, cu, uc, dc1) = match c.wall {
            WallLaw::Incompressible => incompressible_closed_forms(&p),
            WallLaw::Winkler => (
                delta_inf(&p).unwrap_or(f64::NAN),
                u_inf(&p).unwrap_or(f64::NAN),
                u_c(&p),
                delta_c1(&p),
            ),
            _ => (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        };
        let cell = |x: f64| {
            if x.is_finite() {
                format!("{x:.4}")
            } else {
                "—".into()
            }
        };
        match t {
            Ok(t) => println!(
                "| {} | {:.4} | {:.4} | {:.4} | {:.3} | {} | {} | {} | {} |",
                softlub_plot::text::plain(&c.label),
                t.delta,
                t.x_dot,
                t.theta_dot,
                t.deflection_ratio,
                cell(cd),
                cell(cu),
                cell(uc),
                cell(dc1)
            ),
            Err(e) => println!(
                "| {} | no steady state: {e} | | | | | | | |",
                softlub_plot::text::plain(&c.label)
            ),
        }
    }
    Ok(())
}

fn figures(dir: &Path, csv: bool) -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all(dir)?;
    let sub = |p: Preset| {
        format!(
            "{}; full thin-film model, undeformed start",
            params_line(&p.case().params)
        )
    };
    // Fig. 4: normal sedimentation, T = 2.
    let f4 = run_walls(Preset::Fig4, &walls_of(true), 2.0, 401, false)?;
    let fig = walls::figure(
        "Fig. 4 on four walls: normal sedimentation",
        &sub(Preset::Fig4),
        &f4,
        &[Quantity::Delta, Quantity::HMin, Quantity::DeltaDot],
    );
    write(&fig, dir, "walls-fig4", csv)?;
    table("Fig. 4 (T = 2)", &f4);

    // Fig. 5: X_G'(0) = 2.1 and 2.5, T = 50, drawn to T = 10.
    let slow = run_walls(Preset::Fig5Slow, &walls_of(false), 50.0, 501, true)?;
    let fast = run_walls(Preset::Fig5Fast, &walls_of(false), 50.0, 501, true)?;
    let mut fig = walls::figure_rows(
        "Fig. 5 on four walls: sedimentation or sliding",
        &sub(Preset::Fig5Fast),
        &[("$X_G'(0)$ = 2.1", &slow), ("$X_G'(0)$ = 2.5", &fast)],
        &[Quantity::Delta, Quantity::XDot],
    );
    for p in &mut fig.panels {
        p.x_range = Some((0.0, 10.0));
    }
    write(&fig, dir, "walls-fig5", csv)?;
    table("Fig. 5, X_G'(0) = 2.1 (T = 50)", &slow);
    table("Fig. 5, X_G'(0) = 2.5 (T = 50)", &fast);

    // Fig. 7: long-term sliding, T = 200.
    let f7 = run_walls(Preset::Fig7, &walls_of(false), 200.0, 2001, true)?;
    let mut fig = walls::figure(
        "Fig. 7 on four walls: long-term sliding",
        &sub(Preset::Fig7),
        &f7,
        &[Quantity::Delta, Quantity::XDot, Quantity::ThetaDot],
    );
    walls::add_early_row(&mut fig, 5.0);
    write(&fig, dir, "walls-fig7", csv)?;
    table("Fig. 7 (T = 200)", &f7);
    terminal_table()
}

fn convergence() -> Result<(), Box<dyn std::error::Error>> {
    let grids: [(usize, Option<f64>); 7] = [
        (101, None),
        (201, None),
        (401, None),
        (801, None),
        (1601, None),
        (201, Some(1e-6)),
        (1601, Some(1e-7)),
    ];
    let studies = [
        (Preset::Fig7, 200.0, false),
        (Preset::Fig4, 2.0, true),
        (Preset::Fig7, 1.0, true),
        (Preset::Fig7, 2.0, true),
        (Preset::Fig7, T_INC, true),
    ];
    for (preset, t_end, inc_only) in studies {
        let cases: Vec<WallCase> = walls_of(false)
            .into_iter()
            .filter(|c| (c.wall == WallLaw::Incompressible) == inc_only || preset == Preset::Fig4)
            .collect();
        println!("\n{} to T = {}\n", preset.name(), fmt(t_end));
        println!("| wall | N | rtol | steps | Delta(T) | X_G'(T) | Delta - ref | X_G' - ref | odd-even |");
        println!("|---|---|---|---|---|---|---|---|---|");
        for c in cases {
            let mut rows = Vec::new();
            for &(n, rtol) in &grids {
                let mut pb = c.problem(preset, t_end, 2)?;
                pb.full.n_grid = n;
                pb.full.rtol = rtol;
                pb.full.snapshot_times = vec![t_end];
                let (r, snaps) = pb.integrate()?;
                let s = r.trajectory.stop;
                let oe = snaps.last().map_or(f64::NAN, walls::odd_even);
                rows.push((
                    n,
                    rtol,
                    r.trajectory.stats.steps,
                    s.state.delta,
                    s.state.x_g_dot,
                    oe,
                ));
            }
            let (_, _, _, dref, uref, _) = *rows.last().expect("rows");
            for (n, rtol, steps, d, u, oe) in rows {
                println!(
                    "| {} | {} | {} | {} | {:.6} | {:.6} | {:.1e} | {:.1e} | {:.1e} |",
                    softlub_plot::text::plain(&c.label),
                    n,
                    rtol.map_or("1e-4 (default)".into(), |r| format!("{r:e}")),
                    steps,
                    d,
                    u,
                    d - dref,
                    u - uref,
                    oe
                );
            }
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let csv = args.iter().any(|a| a == "--csv");
    let pos: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    match pos.first().map(|s| s.as_str()) {
        None | Some("figures") => {
            let dir = pos
                .get(1)
                .map_or_else(|| PathBuf::from("docs/img"), PathBuf::from);
            figures(&dir, csv)
        }
        Some("convergence") => convergence(),
        Some(other) => {
            Err(format!("unknown mode {other}: figures [DIR] [--csv] | convergence").into())
        }
    }
}
