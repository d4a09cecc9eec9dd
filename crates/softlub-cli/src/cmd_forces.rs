//! `softlub forces`: drag integrals for steady prescribed motion from the full
//! steady thin-film equation (no expansion in kappa), beside Eq. (3drag).

use anyhow::{Context, Result};
use clap::Args;
use serde_json::{json, Value};
use softlub::full::{steady_forces_on, torque_free, GridOptions, SteadyForces, WallLaw};

use crate::cmd_run::jnum;
use crate::wall_args::WallArgs;

/// Arguments of `softlub forces`.
#[derive(Debug, Clone, Args)]
pub struct ForcesArgs {
    /// Gap Delta (> 0). Also `--delta0`, the name `run` uses.
    #[arg(
        long,
        visible_alias = "delta0",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub delta: f64,
    /// Sliding speed X_G'. Also `--x-dot0`, the name `run` uses.
    #[arg(
        long = "x-dot",
        visible_alias = "x-dot0",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub x_dot: f64,
    /// Spin Theta'. Also `--theta-dot0`, the name `run` uses.
    #[arg(
        long = "theta-dot",
        visible_alias = "theta-dot0",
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
    #[arg(long = "n-grid", default_value_t = GridOptions::default().n_grid, allow_negative_numbers = true, value_parser = crate::setup::count_arg("n_grid", "[11, 1e6]"))]
    pub n_grid: usize,
    /// Domain half-width L in s = X - X_G.
    #[arg(long = "half-width", default_value_t = GridOptions::default().half_width, allow_negative_numbers = true)]
    pub half_width: f64,
    /// Print JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Solve for the spin Theta' at which the torque vanishes (given Delta
    /// and X_G'; --theta-dot is then not used) and report the drags there.
    #[arg(long)]
    pub torque_free: bool,
    #[command(flatten)]
    pub wall: WallArgs,
    /// Draw the lift over compliance, D_perp / kappa, against kappa in
    /// (0, --kappa] for every local wall law (full steady solutions and the
    /// small-compliance closed forms) to this PNG or SVG file.
    #[arg(long)]
    pub plot_lift: Option<std::path::PathBuf>,
}

/// The JSON document printed by `softlub forces --json`: keys `d_perp`,
/// `d_p_par`, `d_sigma_par`, `asymptotic.{d_perp, d_p_par, d_sigma_par}`,
/// `deflection_ratio`, `input`.
pub fn forces_json(a: &ForcesArgs, f: &SteadyForces) -> Value {
    let mut v = json!({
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
    if let Ok(Ok(Value::Object(law))) = a.wall.law().map(serde_json::to_value) {
        // the law's name under "wall" and its parameters beside it
        for (k, x) in law {
            v["input"][k] = x;
        }
    }
    v
}

/// The drags of `a`: at the given spin, or at the torque-free spin (then
/// also returned).
pub fn compute(a: &ForcesArgs) -> Result<(SteadyForces, Option<f64>, WallLaw)> {
    let grid = GridOptions {
        n_grid: a.n_grid,
        half_width: a.half_width,
        ..GridOptions::default()
    };
    let law = a.wall.law()?;
    if a.torque_free {
        let t = torque_free(&law, a.delta, a.x_dot, a.kappa, a.epsilon, &grid)
            .context("torque-free spin")?;
        return Ok((t.forces, Some(t.theta_dot), law));
    }
    let f = steady_forces_on(
        &law,
        a.delta,
        a.x_dot,
        a.theta_dot,
        a.kappa,
        a.epsilon,
        &grid,
    )
    .context("steady forces")?;
    Ok((f, None, law))
}

/// The laws drawn by `--plot-lift` (Kelvin–Voigt and poroelastic with the
/// given `--tau` / `--tau-p`, defaults 0.1 and 1).
fn plotted_laws(a: &ForcesArgs) -> Vec<WallLaw> {
    let d = softlub::full::wall::WallParams::default();
    vec![
        WallLaw::Winkler,
        WallLaw::Incompressible,
        WallLaw::KelvinVoigt {
            tau: a.wall.tau.unwrap_or(0.1),
        },
        WallLaw::Poroelastic {
            tau_p: a.wall.tau_p.unwrap_or(d.tau_p),
            phi: a.wall.phi.unwrap_or(d.phi),
            beta_m: a.wall.beta_m.unwrap_or(d.beta_m),
        },
    ]
}

/// The lift-over-compliance figure of `--plot-lift`.
fn lift_figure(a: &ForcesArgs) -> Result<softlub_plot::Figure> {
    use softlub::full::wall::{lift_curve, SteadyMotion};
    if a.kappa.is_nan() || a.kappa <= 0.0 {
        anyhow::bail!("--plot-lift needs --kappa > 0 (the largest compliance drawn)");
    }
    let grid = GridOptions {
        n_grid: a.n_grid,
        half_width: a.half_width,
        ..GridOptions::default()
    };
    let motion = SteadyMotion {
        delta: a.delta,
        x_dot: a.x_dot,
        theta_dot: a.theta_dot,
    };
    let curves: Vec<_> = plotted_laws(a)
        .iter()
        .map(|law| lift_curve(law, motion, a.kappa, a.epsilon, &grid, 16))
        .collect();
    Ok(softlub_plot::panels::lift_figure(
        &curves, motion, a.epsilon, &grid,
    ))
}

/// Entry point of `softlub forces`.
pub fn run(a: &ForcesArgs) -> Result<()> {
    if let Some(path) = &a.plot_lift {
        let format = softlub_plot::render::Format::from_path(path)?;
        let bytes = softlub_plot::render::render_at(
            &lift_figure(a)?,
            format,
            softlub_plot::render::DEFAULT_DPI,
        )?;
        crate::io::write_atomic(path, &bytes)?;
        println!("wrote {}", path.display());
        return Ok(());
    }
    let (f, spin, law) = compute(a)?;
    if a.json {
        let mut v = forces_json(a, &f);
        if let Some(om) = spin {
            v["theta_dot"] = jnum(om);
            v["input"]["torque_free"] = Value::Bool(true);
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        let om = spin.unwrap_or(a.theta_dot);
        println!(
            "steady motion: Delta = {}, X_G' = {}, Theta' = {om}{}, kappa = {}, epsilon = {}, wall {} (N = {}, L = {})",
            a.delta,
            a.x_dot,
            if spin.is_some() { " (torque-free)" } else { "" },
            a.kappa,
            a.epsilon,
            law.name(),
            a.n_grid,
            a.half_width
        );
        let asym = if law == WallLaw::Winkler {
            "asymptotic (3drag)"
        } else {
            "first order"
        };
        println!("{:<14} {:>16} {:>16}", "", "full", asym);
        for (name, x, y) in [
            ("D_perp", f.full.d_perp, f.asymptotic.d_perp),
            ("D_p_par", f.full.d_p_par, f.asymptotic.d_p_par),
            ("D_sigma_par", f.full.d_sigma_par, f.asymptotic.d_sigma_par),
        ] {
            println!("{name:<14} {x:>16.8e} {y:>16.8e}");
        }
        println!(
            "wall deflection {} / Delta = {:.4}{}",
            if law == WallLaw::Winkler {
                "kappa max|P|"
            } else {
                "max|d|"
            },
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        a: ForcesArgs,
    }

    /// `--json` has the keys of issue 6 and the lift of a slow slider is
    /// 3 pi kappa / 8 (Eq. (3drag)) to within O(kappa).
    #[test]
    fn json_keys_and_values() {
        let cli = Cli::parse_from([
            "forces",
            "--delta",
            "1",
            "--x-dot",
            "1",
            "--theta-dot",
            "0",
            "--kappa",
            "0.001",
            "--epsilon",
            "0.1",
            "--n-grid",
            "801",
            "--json",
        ]);
        let a = cli.a;
        let g = GridOptions {
            n_grid: a.n_grid,
            half_width: a.half_width,
            ..GridOptions::default()
        };
        let f = softlub::full::steady_forces(a.delta, a.x_dot, a.theta_dot, a.kappa, a.epsilon, &g)
            .unwrap();
        let v = forces_json(&a, &f);
        for k in ["d_perp", "d_p_par", "d_sigma_par"] {
            assert!(v[k].is_f64(), "{k}");
            assert!(v["asymptotic"][k].is_f64(), "asymptotic.{k}");
        }
        let lift = 3.0 * std::f64::consts::PI / 8.0 * 1e-3;
        assert!((v["d_perp"].as_f64().unwrap() - lift).abs() < 1e-3 * lift + 1e-6);
        assert_eq!(v["asymptotic"]["d_sigma_par"].as_f64().unwrap(), 0.0);
    }

    #[test]
    fn bad_delta_is_named() {
        let cli = Cli::parse_from(["forces", "--delta", "-1"]);
        let e = run(&cli.a).unwrap_err();
        assert!(format!("{e:#}").contains("invalid delta = -1"), "{e:#}");
    }

    /// `--delta0`, `--x-dot0`, `--theta-dot0` (the names of `run`) set the
    /// same fields as `--delta`, `--x-dot`, `--theta-dot`.
    #[test]
    fn run_names_are_aliases() {
        let parse = |args: &[&str]| {
            let a = Cli::parse_from(std::iter::once("forces").chain(args.iter().copied())).a;
            (a.delta, a.x_dot, a.theta_dot)
        };
        let old = parse(&["--delta", "0.8", "--x-dot", "-2", "--theta-dot", "0.5"]);
        let new = parse(&["--delta0", "0.8", "--x-dot0", "-2", "--theta-dot0", "0.5"]);
        assert_eq!(old, (0.8, -2.0, 0.5));
        assert_eq!(new, old);
        assert!(Cli::try_parse_from(["forces", "--delta", "1", "--delta0", "2"]).is_err());
    }
}
