//! `softlub compare`: the asymptotic model (tdirect), its order-reduced form
//! and the full thin-film model side by side on the same case.

use crate::cmd_run::{integrate, jnum};
use crate::io::write_atomic;
use crate::setup::{ParamArgs, Setup};
use anyhow::Result;
use clap::Args;
use serde_json::{json, Value};
use softlub::analysis::max_difference;
use softlub::solve::ModelKind;
use softlub::solve::Run;
use softlub::Solution;
use softlub_plot::panels::compare_figure;
use softlub_plot::render::{check_dpi, render_at, Format};
use std::path::PathBuf;

/// Arguments of `softlub compare`.
#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Draw Delta(T), X_G'(T) and Theta'(T) of every model on one figure
    /// (`.png`, `.svg` or `.pdf`). Without it no file is written.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Do not draw the figure (the default; kept so that older scripts work).
    #[arg(long, conflicts_with = "plot")]
    pub no_plot: bool,
    /// Resolution of a PNG plot, dots per inch.
    #[arg(long, default_value_t = softlub_plot::render::DEFAULT_DPI)]
    pub dpi: f64,
}

/// The models compared, in order.
pub const MODELS: [ModelKind; 3] = [
    ModelKind::Asymptotic,
    ModelKind::OrderReduced,
    ModelKind::Full,
];

/// Run every model of [`MODELS`] on `setup`.
pub fn run_all(setup: &Setup) -> Result<Vec<Run>> {
    MODELS
        .iter()
        .map(|&m| integrate(&setup.with_model(m)))
        .collect()
}

fn describe(r: &Run) -> Value {
    let t = &r.trajectory;
    let f = &t.stop.state;
    json!({
        "model": t.model.name(),
        "stop": { "reason": t.stop.reason.name(), "t": jnum(t.stop.t), "detail": t.stop.reason },
        "final": { "delta": jnum(f.delta), "x_g_dot": jnum(f.x_g_dot), "theta_dot": jnum(f.theta_dot) },
        "warnings": t.warnings.iter().map(|w| w.code).collect::<Vec<_>>(),
        "stats": t.stats,
    })
}

/// Entry point of `softlub compare`.
pub fn run(a: &CompareArgs) -> Result<()> {
    a.params
        .refuse("compare", &["model"], "it runs every model")?;
    let setup = a.params.setup()?;
    let plot = if a.no_plot { None } else { a.plot.clone() };
    if let Some(p) = &plot {
        Format::from_path(p)?;
        check_dpi(a.dpi)?;
    }
    let runs = run_all(&setup)?;
    if let Some(p) = &plot {
        let fig = compare_figure(setup.preset, &setup.params, &runs);
        write_atomic(p, &render_at(&fig, Format::from_path(p)?, a.dpi)?)?;
        eprintln!("wrote {}", p.display());
    }
    // The runs' columns, as the library's Solution holds them.
    let sols: Vec<Solution> = runs
        .iter()
        .map(|r| Solution::new(r.clone(), Vec::new()))
        .collect();
    fn cols(s: &Solution) -> [&[f64]; 3] {
        [&s.t, &s.delta, &s.x_g_dot]
    }
    let full = cols(sols.last().expect("three models"));
    let mut diffs = Vec::new();
    for (r, s) in runs.iter().zip(&sols[..sols.len() - 1]) {
        let d = max_difference(cols(s), full);
        diffs.push(json!({
            "model": r.trajectory.model.name(),
            "versus": "full",
            "until_t": jnum(d.until_t),
            "max_abs_delta_difference": jnum(d.max_abs_delta_difference),
            "max_abs_x_g_dot_difference": jnum(d.max_abs_x_g_dot_difference),
        }));
    }
    if a.json {
        let v = json!({
            "preset": setup.preset.map(|p| p.name()),
            "params": setup.params,
            "runs": runs.iter().map(describe).collect::<Vec<_>>(),
            "differences": diffs,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "softlub compare{}: alpha = {:.4}, xi = {}, kappa = {}, epsilon = {}",
        setup
            .preset
            .map(|p| format!(" --preset {}", p.name()))
            .unwrap_or_default(),
        setup.params.alpha(),
        setup.params.xi(),
        setup.params.kappa(),
        setup.params.epsilon()
    );
    println!(
        "  {:14} {:18} {:>12} {:>12} {:>12} {:>8}",
        "model", "stop", "T_stop", "Delta", "X_G'", "steps"
    );
    for r in &runs {
        let t = &r.trajectory;
        println!(
            "  {:14} {:18} {:12.6} {:12.6} {:12.6} {:8}",
            t.model.flag_name(),
            t.stop.reason.name(),
            t.stop.t,
            t.stop.state.delta,
            t.stop.state.x_g_dot,
            t.stats.steps
        );
    }
    for (r, d) in runs.iter().zip(&diffs) {
        println!(
            "  {} vs full up to T = {:.4}: max |dDelta| = {:.3e}, max |dX_G'| = {:.3e}",
            r.trajectory.model.flag_name(),
            d["until_t"].as_f64().unwrap_or(0.0),
            d["max_abs_delta_difference"].as_f64().unwrap_or(0.0),
            d["max_abs_x_g_dot_difference"].as_f64().unwrap_or(0.0)
        );
    }
    Ok(())
}
