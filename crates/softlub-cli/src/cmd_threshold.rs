//! `softlub threshold`: bisect the critical initial speed of the
//! sedimentation–sliding transition for each value of one axis and compare it
//! with Eq. (tresh), `U_c = sqrt(15/2) sqrt(cos(alpha))`.
//!
//! Lists: `ParamArgs::alpha_deg` is a single number, so the lists have their
//! own flags: `--alphas-deg 15,30,45,60` (degrees), `--alphas 0.2,0.4`
//! (radians), or any axis with `--axis xi --values 0.5,1,2`.

use crate::setup::ParamArgs;
use anyhow::{bail, Result};
use clap::Args;
use softlub::solve::Output;
use softlub::sweep::exec::{threshold_lines, MAX_THREADS};
use softlub::sweep::{Axis, ClassifyOptions, ThresholdLine, ThresholdOptions};
use std::path::PathBuf;

/// Arguments of `softlub threshold`.
#[derive(Debug, Clone, Args)]
pub struct ThresholdArgs {
    #[command(flatten)]
    pub params: ParamArgs,
    /// Incline angles in degrees, comma-separated (e.g. 15,30,45,60).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub alphas_deg: Vec<f64>,
    /// Incline angles in radians, comma-separated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub alphas: Vec<f64>,
    /// Another axis to scan (xi, kappa, epsilon, delta_dot0, theta_dot0, ...), with --values.
    #[arg(long)]
    pub axis: Option<String>,
    /// Values of --axis, comma-separated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub values: Vec<f64>,
    /// Absolute tolerance on the threshold speed (final bracket width).
    #[arg(long, default_value_t = 1e-6, allow_negative_numbers = true)]
    pub tol: f64,
    /// Lower end of the speed bracket (must crash).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub lo: f64,
    /// Upper end of the speed bracket (default max(2 U_c, 1), doubled until it does not crash).
    #[arg(long, allow_negative_numbers = true)]
    pub hi: Option<f64>,
    /// Worker threads, 1 to 256 (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<i64>,
    /// Print a JSON list on stdout.
    #[arg(long)]
    pub json: bool,
    /// Draw the numerical threshold against Eq. (tresh) to this .png, .svg or .pdf.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Entry point of `softlub threshold`.
pub fn run(a: &ThresholdArgs) -> Result<()> {
    let setup = a.params.setup()?;
    let mut base = setup;
    base.opts.output = Output::EndsOnly;
    let lists = [
        !a.alphas_deg.is_empty(),
        !a.alphas.is_empty(),
        a.axis.is_some(),
    ];
    if lists.iter().filter(|&&b| b).count() > 1 {
        bail!("give one of --alphas-deg, --alphas, --axis/--values");
    }
    let (axis, values) = if !a.alphas_deg.is_empty() {
        (Axis::AlphaDeg, a.alphas_deg.clone())
    } else if !a.alphas.is_empty() {
        (Axis::Alpha, a.alphas.clone())
    } else if let Some(name) = &a.axis {
        if a.values.is_empty() {
            bail!("--axis {name} needs --values v1,v2,...");
        }
        let axis = Axis::from_name(name)?;
        if axis == Axis::XDot0 {
            bail!("--axis x_dot0: the threshold is a value of x_dot0; scan another axis");
        }
        (axis, a.values.clone())
    } else {
        if !a.values.is_empty() {
            bail!("--values needs --axis NAME");
        }
        (Axis::AlphaDeg, vec![base.params.alpha().to_degrees()])
    };
    if let Some(p) = &a.plot {
        crate::plot_sweep::check_format(p)?;
    }
    let o = ThresholdOptions {
        lo: a.lo,
        hi: a.hi,
        tol: a.tol,
        ..Default::default()
    };
    let threads =
        crate::cmd_sweep::count_flag("threads", a.threads, MAX_THREADS as i64, "[1, 256]")?;
    // Every value is validated before any work.
    let lines: Vec<ThresholdLine> = threshold_lines(
        &base,
        axis,
        &values,
        &o,
        &ClassifyOptions::default(),
        threads.map(|t| t as usize),
        &|_, _| {},
        crate::signals::cancel_flag(),
    )?;
    if a.json {
        let v: Vec<_> = lines.iter().map(|l| l.summary(a.tol)).collect();
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "sedimentation-sliding threshold (bisection on x_dot0, tolerance {}) vs U_c = sqrt(15/2) sqrt(cos alpha), Eq. (tresh)",
            a.tol
        );
        println!(
            "{:>12} {:>10} {:>14} {:>12} {:>10}  above threshold",
            axis.name(),
            if axis == Axis::AlphaDeg {
                "alpha"
            } else {
                "alpha_deg"
            },
            "u_threshold",
            "u_c",
            "rel.diff"
        );
        for l in &lines {
            let u =
                l.t.u_threshold
                    .map(|u| format!("{u:.7}"))
                    .unwrap_or_else(|| "none".into());
            let rd =
                l.t.u_threshold
                    .map(|u| format!("{:+.4}", (u - l.t.u_c) / l.t.u_c))
                    .unwrap_or_default();
            println!(
                "{:>12} {:>10.4} {:>14} {:>12.7} {:>10}  {}",
                l.value,
                if axis == Axis::AlphaDeg {
                    l.base.params.alpha()
                } else {
                    l.base.params.alpha().to_degrees()
                },
                u,
                l.t.u_c,
                rd,
                if l.t.u_threshold.is_some() {
                    l.t.hi_outcome.name().to_string()
                } else {
                    format!(
                        "no crash/slide bracket: {} at {}, {} at {}",
                        l.t.lo_outcome.name(),
                        l.t.lo,
                        l.t.hi_outcome.name(),
                        l.t.hi
                    )
                }
            );
        }
    }
    if let Some(p) = &a.plot {
        crate::plot_sweep::threshold_plot(&lines, p)?;
        if !a.json {
            println!("plot -> {}", p.display());
        }
    }
    Ok(())
}
