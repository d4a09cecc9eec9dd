//! `softlub forces`: drag integrals for steady prescribed motion from the full
//! steady thin-film equation (no expansion in kappa), beside Eq. (3drag).

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;
use softlub::full::{steady_forces, GridOptions};

use crate::cmd_run::jnum;

/// Arguments of `softlub forces`.
#[derive(Debug, Clone, Args)]
pub struct ForcesArgs {
    /// Gap Delta (> 0).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub delta: f64,
    /// Sliding speed X_G'.
    #[arg(long = "x-dot", default_value_t = 1.0, allow_negative_numbers = true)]
    pub x_dot: f64,
    /// Spin Theta'.
    #[arg(
        long = "theta-dot",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub theta_dot: f64,
    /// Wall compliance kappa (>= 0).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub kappa: f64,
    /// Lubrication parameter epsilon, in (0, 1).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    pub epsilon: f64,
    /// Grid nodes.
    #[arg(long = "n-grid", default_value_t = GridOptions::default().n_grid)]
    pub n_grid: usize,
    /// Domain half-width L in s = X - X_G.
    #[arg(long = "half-width", default_value_t = GridOptions::default().half_width)]
    pub half_width: f64,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Entry point of `softlub forces`.
pub fn run(a: &ForcesArgs) -> Result<()> {
    let grid = GridOptions {
        n_grid: a.n_grid,
        half_width: a.half_width,
        ..GridOptions::default()
    };
    let f = steady_forces(a.delta, a.x_dot, a.theta_dot, a.kappa, a.epsilon, &grid)
        .context("steady forces")?;
    if a.json {
        let v = json!({
            "d_perp": jnum(f.full.d_perp),
            "d_p_par": jnum(f.full.d_p_par),
            "d_sigma_par": jnum(f.full.d_sigma_par),
            "asymptotic": {
                "d_perp": jnum(f.asymptotic.d_perp),
                "d_p_par": jnum(f.asymptotic.d_p_par),
                "d_sigma_par": jnum(f.asymptotic.d_sigma_par),
            },
            "deflection_ratio": jnum(f.deflection_ratio),
            "input": {
                "delta": a.delta, "x_dot": a.x_dot, "theta_dot": a.theta_dot,
                "kappa": a.kappa, "epsilon": a.epsilon,
                "n_grid": a.n_grid, "half_width": a.half_width,
            },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "steady motion: Delta = {}, X_G' = {}, Theta' = {}, kappa = {}, epsilon = {} (N = {}, L = {})",
            a.delta, a.x_dot, a.theta_dot, a.kappa, a.epsilon, a.n_grid, a.half_width
        );
        println!("{:<14} {:>16} {:>16}", "", "full", "asymptotic (3drag)");
        for (name, x, y) in [
            ("D_perp", f.full.d_perp, f.asymptotic.d_perp),
            ("D_p_par", f.full.d_p_par, f.asymptotic.d_p_par),
            ("D_sigma_par", f.full.d_sigma_par, f.asymptotic.d_sigma_par),
        ] {
            println!("{name:<14} {x:>16.8e} {y:>16.8e}");
        }
        println!(
            "wall deflection kappa max|P| / Delta = {:.4}{}",
            f.deflection_ratio,
            if f.deflection_ratio > 0.1 {
                "  (large: the first-order theory is not reliable)"
            } else {
                ""
            }
        );
    }
    Ok(())
}
