//! `softlub run`: one trajectory, its stop, diagnostics and predictions.

use crate::io::write_output;
use crate::setup::{ParamArgs, Setup};
use anyhow::Result;
use clap::Args;
use serde_json::{json, Value};
use softlub::format::{Fixed, Num};
use softlub::solve::{ModelKind, Run};
use softlub::Solution;
use softlub_plot::render::{check_dpi, render_at, Format};
use std::path::PathBuf;

/// Arguments of `softlub run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Write the sampled trajectory to this CSV file (`-`: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    /// Draw the standard panels (Delta, X_G', Theta', m_z and deflection
    /// diagnostics) to this .png, .svg or .pdf file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Resolution of PNG plots (`--plot`, `--snapshots-plot`), dots per inch.
    #[arg(long, default_value_t = softlub_plot::render::DEFAULT_DPI)]
    pub dpi: f64,
    /// Units of the `--out` trajectory: `dimensionless` (default) or `si`
    /// (seconds, metres, m/s, rad/s; needs a `[physical]` table in the config).
    #[arg(long, value_enum, default_value = "dimensionless")]
    pub units: Units,
    /// Write the rigid-wall pressure P0(X) (Eq. tiltpres), the wall deflection
    /// -kappa P0 and the gap H = Delta + (X - X_G)^2 + kappa P0 to this CSV file,
    /// at the sample times nearest to `--pressure-times`.
    #[arg(long)]
    pub pressure_out: Option<PathBuf>,
    /// Times for `--pressure-out` (comma separated; default: 5 times spread over the run).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub pressure_times: Option<Vec<f64>>,
    /// Full model: times of pressure/gap snapshots P(s), H(s) (comma separated).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub snapshots: Option<Vec<f64>>,
    /// Full model: CSV file for the snapshots (columns t, s, p, h; `-`:
    /// standard output).
    #[arg(long, default_value = "snapshots.csv")]
    pub snapshots_out: PathBuf,
    /// Full model: draw the snapshots P(s) and H(s) to this PNG, SVG or PDF file.
    #[arg(long)]
    pub snapshots_plot: Option<PathBuf>,
}

/// Units of the written trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Units {
    /// The paper's scaled variables.
    Dimensionless,
    /// SI units, from the `[physical]` table.
    Si,
}

/// Integrate the model chosen in `setup` (the full model without snapshots).
pub fn integrate(setup: &Setup) -> Result<Run> {
    Ok(setup.integrate()?.0)
}

/// Integrate, with full-model pressure snapshots at `snapshots` (ignored by
/// the ODE models, which have no pressure field).
pub fn integrate_with_snapshots(
    setup: &Setup,
    snapshots: &[f64],
) -> Result<(Run, Vec<softlub::full::Snapshot>)> {
    let mut p = setup.clone();
    p.full.snapshot_times = snapshots.to_vec();
    Ok(p.integrate()?)
}

/// A finite number as JSON, or `null`.
pub fn jnum(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// Human-readable one-screen summary.
pub fn human(setup: &Setup, r: &Run) -> String {
    let t = &r.trajectory;
    let p = &t.params;
    let f = &t.stop.state;
    let mut s =
        format!(
        "softlub run: model {}{}\n  alpha = {} rad ({} deg), xi = {}, kappa = {}, epsilon = {}\n",
        t.model.flag_name(),
        setup.preset.map(|p| format!(" (preset {})", p.name())).unwrap_or_default(),
        Fixed(p.alpha(), 6),
        Fixed(p.alpha().to_degrees(), 3),
        Num(p.xi()),
        Num(p.kappa()),
        Num(p.epsilon())
    );
    let why = t.stop.reason.describe();
    s += &format!("  stopped at T = {}: {why}\n", Fixed(t.stop.t, 10));
    s += &format!(
        "  final: Delta = {}, X_G = {}, Theta = {}, Delta' = {:.6e}, X_G' = {}, Theta' = {}\n",
        Fixed(f.delta, 8),
        Fixed(f.x_g, 6),
        Fixed(f.theta, 6),
        f.delta_dot,
        Fixed(f.x_g_dot, 6),
        Fixed(f.theta_dot, 6)
    );
    s += &format!(
        "  steps {} (rejected {}), rhs evaluations {}\n",
        t.stats.steps, t.stats.rejected, t.stats.rhs_evals
    );
    for w in &t.warnings {
        s += &format!("  warning: {}\n", w.message);
    }
    s
}

/// Entry point of `softlub run`.
pub fn run(a: &RunArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        Format::from_path(p)?;
        check_dpi(a.dpi)?;
    }
    let setup = a.params.setup()?;
    if let Some(p) = &a.snapshots_plot {
        Format::from_path(p)?;
        if a.snapshots.is_none() {
            anyhow::bail!("--snapshots-plot needs --snapshots T1,T2,...");
        }
    }
    if a.snapshots.is_some() && setup.model != ModelKind::Full {
        anyhow::bail!("--snapshots needs --model full (the ODE models have no pressure field)");
    }
    let (r, snaps) = integrate_with_snapshots(&setup, a.snapshots.as_deref().unwrap_or(&[]))?;
    if a.snapshots.is_some() {
        if a.snapshots_out.as_os_str() == "-" {
            let mut b = Vec::new();
            softlub::full::write_snapshots_to(&mut b, &snaps);
            write_output(&a.snapshots_out, &b)?;
        } else {
            softlub::full::write_snapshots_csv(&a.snapshots_out, &snaps)?;
        }
        if let Some(p) = &a.snapshots_plot {
            let fig = softlub_plot::panels::snapshots_figure(&setup.params, &setup.full, &snaps);
            write_output(p, &render_at(&fig, Format::from_path(p)?, a.dpi)?)?;
        }
    }
    let si = match a.units {
        Units::Si => Some(setup.conversion.as_ref().ok_or_else(|| {
            anyhow::anyhow!("--units si needs a config with a [physical] table (see examples/)")
        })?),
        Units::Dimensionless => None,
    };
    let sol = Solution::new(r.clone(), Vec::new());
    if let Some(path) = &a.out {
        write_output(path, sol.trajectory_csv(si)?.as_bytes())?;
    }
    if let Some(path) = &a.pressure_out {
        let csv = sol.pressure_csv(a.pressure_times.as_deref())?;
        write_output(path, csv.as_bytes())?;
    }
    if let Some(path) = &a.plot {
        let title = match setup.preset {
            Some(p) => format!("softlub run --preset {}", p.name()),
            None => "softlub run".to_string(),
        };
        let fig = softlub_plot::panels::standard_figure(&title, &r);
        write_output(path, &render_at(&fig, Format::from_path(path)?, a.dpi)?)?;
    }
    if a.json {
        let summary = serde_json::to_value(sol.summary(&setup))?;
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{}", human(&setup, &r));
    }
    Ok(())
}
