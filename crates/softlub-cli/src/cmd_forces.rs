//! `softlub forces`: drag integrals for steady prescribed motion from the full
//! steady thin-film equation (no expansion in kappa), beside Eq. (3drag).

use anyhow::{Context, Result};
use clap::Args;
use softlub::full::{GridOptions, SteadyProblem, WallLaw};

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

impl ForcesArgs {
    /// The question these flags ask.
    pub fn problem(&self) -> Result<SteadyProblem> {
        Ok(SteadyProblem {
            delta: self.delta,
            x_dot: self.x_dot,
            theta_dot: self.theta_dot,
            kappa: self.kappa,
            epsilon: self.epsilon,
            n_grid: self.n_grid,
            half_width: self.half_width,
            wall: self.wall.law()?,
            torque_free: self.torque_free,
        })
    }
}

/// The laws drawn by `--plot-lift` (Kelvin–Voigt and poroelastic with the
/// given `--tau` / `--tau-p`, defaults 0.1 and 1; the layer with the given
/// `--thickness` / `--poisson`, defaults 0.1 and 0.3).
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
        WallLaw::Layer {
            thickness: a.wall.thickness.unwrap_or(d.thickness),
            poisson: a.wall.poisson.unwrap_or(d.poisson),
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
    let q = a.problem()?;
    let r = q.solve().context(if q.torque_free {
        "torque-free spin"
    } else {
        "steady forces"
    })?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        let law = q.wall;
        println!(
            "steady motion: Delta = {}, X_G' = {}, Theta' = {}{}, kappa = {}, epsilon = {}, wall {} (N = {}, L = {})",
            a.delta,
            a.x_dot,
            r.theta_dot.unwrap_or(a.theta_dot),
            if q.torque_free { " (torque-free)" } else { "" },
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
            ("D_perp", r.full.d_perp, r.asymptotic.d_perp),
            ("D_p_par", r.full.d_p_par, r.asymptotic.d_p_par),
            ("D_sigma_par", r.full.d_sigma_par, r.asymptotic.d_sigma_par),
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
            r.deflection_ratio,
            if r.deflection_ratio > 0.1 {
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

    /// The flags ask the library's question: the drags equal
    /// `steady_forces` on the same grid.
    #[test]
    fn flags_make_the_steady_problem() {
        let cli = Cli::parse_from([
            "forces", "--delta", "0.8", "--x-dot", "1.5", "--kappa", "0.01", "--n-grid", "101",
        ]);
        let q = cli.a.problem().unwrap();
        let r = q.solve().unwrap();
        let g = GridOptions {
            n_grid: 101,
            ..GridOptions::default()
        };
        let f = softlub::full::steady_forces(0.8, 1.5, 0.0, 0.01, 0.1, &g).unwrap();
        assert_eq!(r.full, f.full);
        assert_eq!(q.wall, WallLaw::Winkler);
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
