//! Parameter flags and config files shared by `run`, `predict` and the other
//! subcommands: a preset, then the config file, then the flags, each
//! overriding the one before.

use anyhow::{bail, Context, Result};
use clap::builder::TypedValueParser as _;
use clap::Args;
use softlub::full::InitialPressure;
use softlub::solve::{Method, ModelKind};
use softlub::RunConfig;
use std::path::PathBuf;

/// Everything a run needs, validated: the library's [`softlub::Problem`].
pub type Setup = softlub::Problem;

/// A clap parser for a library enum parsed from its config name.
fn choice<T>(names: &'static [&'static str]) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr<Err = softlub::Error> + Clone + Send + Sync + 'static,
{
    clap::builder::PossibleValuesParser::new(names).try_map(|s| s.parse::<T>())
}

/// A clap value parser for a count flag: negative values are parsed as
/// values and refused with the range, as other out-of-range values are.
pub fn count_arg(
    name: &'static str,
    allowed: &'static str,
) -> impl Fn(&str) -> std::result::Result<usize, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        let bad = || format!("invalid {name} = {s}: allowed range is {allowed}");
        match s.trim().parse::<i128>() {
            Ok(v) if v >= 0 => usize::try_from(v).map_err(|_| bad()),
            Ok(_) => Err(bad()),
            Err(_) => Err(format!(
                "invalid {name} = {s}: expected a whole number, allowed range is {allowed}"
            )),
        }
    }
}

/// Flags that set the parameters, initial state and solver options.
#[derive(Debug, Clone, Default, Args)]
pub struct ParamArgs {
    /// Start from one of the paper's cases: fig2, fig3, fig3-nospin, fig4,
    /// fig4-rigid, fig5-slow, fig5-fast, fig6, fig7.
    #[arg(long)]
    pub preset: Option<String>,
    /// TOML file with the same keys as these flags, written with underscores.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Incline angle in radians, in [0, pi/2].
    #[arg(long, allow_hyphen_values = true)]
    pub alpha: Option<f64>,
    /// Incline angle in degrees, in [0, 90].
    #[arg(long, allow_hyphen_values = true)]
    pub alpha_deg: Option<f64>,
    /// Damping ratio xi > 0.
    #[arg(long, allow_hyphen_values = true)]
    pub xi: Option<f64>,
    /// Wall compliance kappa >= 0.
    #[arg(long, allow_hyphen_values = true)]
    pub kappa: Option<f64>,
    /// Lubrication parameter epsilon in (0, 1).
    #[arg(long, allow_hyphen_values = true)]
    pub epsilon: Option<f64>,
    /// Initial gap Delta(0) > 0 (default 1).
    #[arg(long, allow_hyphen_values = true)]
    pub delta0: Option<f64>,
    /// Initial normal velocity Delta'(0).
    #[arg(long, allow_hyphen_values = true)]
    pub delta_dot0: Option<f64>,
    /// Initial tangential position X_G(0).
    #[arg(long, allow_hyphen_values = true)]
    pub x_g0: Option<f64>,
    /// Initial tangential velocity X_G'(0).
    #[arg(long, allow_hyphen_values = true)]
    pub x_dot0: Option<f64>,
    /// Initial angle Theta(0).
    #[arg(long, allow_hyphen_values = true)]
    pub theta0: Option<f64>,
    /// Initial spin Theta'(0).
    #[arg(long, allow_hyphen_values = true)]
    pub theta_dot0: Option<f64>,
    /// End time T_end > 0.
    #[arg(long, allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// Relative tolerance (default 1e-10).
    #[arg(long, allow_negative_numbers = true)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-12).
    #[arg(long, allow_negative_numbers = true)]
    pub atol: Option<f64>,
    /// Contact floor for Delta (default 0).
    #[arg(long, allow_negative_numbers = true)]
    pub contact_floor: Option<f64>,
    /// Number of equally spaced output samples (default 1001).
    #[arg(long, allow_negative_numbers = true, value_parser = count_arg("samples", "[2, inf)"))]
    pub samples: Option<usize>,
    /// Output times instead of equally spaced samples, comma separated
    /// (increasing, within [0, t_end]).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub times: Option<Vec<f64>>,
    /// Model: asymptotic (default), rigid, order-reduced, full.
    #[arg(long, value_parser = choice::<ModelKind>(&["asymptotic", "rigid", "order-reduced", "full"]))]
    pub model: Option<ModelKind>,
    /// Integrator: auto (default), dop853, radau5.
    #[arg(long, value_parser = choice::<Method>(&["auto", "dop853", "radau5"]))]
    pub method: Option<Method>,
    /// Full model: grid nodes (default 201).
    #[arg(long, allow_negative_numbers = true, value_parser = count_arg("n_grid", "[11, 1e6]"))]
    pub n_grid: Option<usize>,
    /// Full model: domain half-width L in s = X - X_G (default 20).
    #[arg(long, allow_negative_numbers = true)]
    pub half_width: Option<f64>,
    /// Full model: initial pressure, zero (default) or quasi-static.
    #[arg(long, value_parser = choice::<InitialPressure>(&["zero", "quasi-static"]))]
    pub initial_pressure: Option<InitialPressure>,
    /// Full model: relative tolerance, in [1e-13, 1e-2] (default: --rtol, at
    /// least 1e-4; docs/full-model.md).
    #[arg(long, allow_negative_numbers = true)]
    pub full_rtol: Option<f64>,
    #[command(flatten)]
    pub wall: crate::wall_args::WallArgs,
}

/// Read and parse a run config file; errors name the file, line, column and key.
pub fn load_config(path: &std::path::Path) -> Result<RunConfig> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    RunConfig::from_toml(&text).with_context(|| path.display().to_string())
}

/// The flags as config keys (unset flags are unset keys).
pub fn flags_config(a: &ParamArgs) -> RunConfig {
    {
        RunConfig {
            preset: a.preset.clone(),
            alpha: a.alpha,
            alpha_deg: a.alpha_deg,
            xi: a.xi,
            kappa: a.kappa,
            epsilon: a.epsilon,
            delta0: a.delta0,
            delta_dot0: a.delta_dot0,
            x_g0: a.x_g0,
            x_dot0: a.x_dot0,
            theta0: a.theta0,
            theta_dot0: a.theta_dot0,
            t_end: a.t_end,
            rtol: a.rtol,
            atol: a.atol,
            contact_floor: a.contact_floor,
            samples: a.samples,
            times: a.times.clone(),
            model: a.model,
            method: a.method,
            n_grid: a.n_grid,
            half_width: a.half_width,
            initial_pressure: a.initial_pressure,
            full_rtol: a.full_rtol,
            wall: a.wall.wall.clone(),
            tau: a.wall.tau,
            tau_p: a.wall.tau_p,
            phi: a.wall.phi,
            beta_m: a.wall.beta_m,
            thickness: a.wall.thickness,
            poisson: a.wall.poisson,
            physical: None,
        }
    }
}

/// The keys a config sets (config names, with underscores).
pub fn given(c: &RunConfig) -> Vec<&'static str> {
    [
        ("preset", c.preset.is_some()),
        ("alpha", c.alpha.is_some()),
        ("alpha_deg", c.alpha_deg.is_some()),
        ("xi", c.xi.is_some()),
        ("kappa", c.kappa.is_some()),
        ("epsilon", c.epsilon.is_some()),
        ("delta0", c.delta0.is_some()),
        ("delta_dot0", c.delta_dot0.is_some()),
        ("x_g0", c.x_g0.is_some()),
        ("x_dot0", c.x_dot0.is_some()),
        ("theta0", c.theta0.is_some()),
        ("theta_dot0", c.theta_dot0.is_some()),
        ("t_end", c.t_end.is_some()),
        ("rtol", c.rtol.is_some()),
        ("atol", c.atol.is_some()),
        ("contact_floor", c.contact_floor.is_some()),
        ("samples", c.samples.is_some()),
        ("times", c.times.is_some()),
        ("model", c.model.is_some()),
        ("method", c.method.is_some()),
        ("n_grid", c.n_grid.is_some()),
        ("half_width", c.half_width.is_some()),
        ("initial_pressure", c.initial_pressure.is_some()),
        ("full_rtol", c.full_rtol.is_some()),
        ("wall", c.wall.is_some()),
        ("tau", c.tau.is_some()),
        ("tau_p", c.tau_p.is_some()),
        ("phi", c.phi.is_some()),
        ("beta_m", c.beta_m.is_some()),
        ("thickness", c.thickness.is_some()),
        ("poisson", c.poisson.is_some()),
        ("physical", c.physical.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, set)| set.then_some(k))
    .collect()
}

/// Refuse contradicting flags, and flags without effect for `model` (the
/// model finally chosen). Checked on the command-line flags only: a config
/// file may hold keys for several models.
fn check_effective(flags: &RunConfig, model: ModelKind) -> Result<()> {
    let given = given(flags);
    if flags.times.is_some() && flags.samples.is_some() {
        bail!("give either times (output times) or samples (equally spaced outputs), not both");
    }
    if model == ModelKind::Full && flags.method.is_some() {
        bail!(
            "method has no effect with model = full (the full model has its own \
             Rosenbrock integrator); drop method"
        );
    }
    if model != ModelKind::Full {
        if let Some(k) = [
            "n_grid",
            "half_width",
            "initial_pressure",
            "full_rtol",
            "tau_p",
            "phi",
            "beta_m",
            "thickness",
            "poisson",
        ]
        .into_iter()
        .find(|k| given.contains(k))
        {
            bail!("{k} applies to model = full only; drop it or add model = full");
        }
        // the asymptotic model also takes the incompressible wall (the
        // library names the laws each model takes)
        if model != ModelKind::Asymptotic {
            if let Some(k) = ["wall", "tau"].into_iter().find(|k| given.contains(k)) {
                bail!(
                    "{k} applies to model = full or asymptotic only; drop it or choose one of them"
                );
            }
        }
    }
    if model == ModelKind::Rigid && flags.kappa.is_some() {
        bail!(
            "kappa has no effect with model = rigid (the rigid wall is kappa = 0); \
             drop kappa or choose a compliant-wall model"
        );
    }
    Ok(())
}

impl ParamArgs {
    /// Preset, then config file, then flags.
    pub fn setup(&self) -> Result<Setup> {
        let c = self.config()?;
        let setup = match &self.config {
            Some(p) => c.resolve().with_context(|| p.display().to_string())?,
            None => c.resolve()?,
        };
        check_effective(&flags_config(self), setup.model)?;
        Ok(setup)
    }

    /// Refuse the flags `command` does not use: a flag without effect is an
    /// error, not ignored (a config file may hold keys for other commands).
    pub fn refuse(&self, command: &str, unused: &[&str], why: &str) -> Result<()> {
        let given = given(&flags_config(self));
        if let Some(k) = unused.iter().find(|k| given.contains(k)) {
            bail!(
                "`softlub {command}` does not use --{} ({why}); drop it",
                k.replace('_', "-")
            );
        }
        Ok(())
    }

    /// The merged config (file overlaid by flags), unresolved.
    pub fn config(&self) -> Result<RunConfig> {
        let file = match &self.config {
            Some(p) => load_config(p)?,
            None => RunConfig::default(),
        };
        Ok(file.overlay(flags_config(self)))
    }
}
