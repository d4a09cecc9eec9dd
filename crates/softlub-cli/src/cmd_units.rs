//! `softlub units`: SI inputs to the paper's dimensionless groups, scales,
//! wall regime and validity checks.

use anyhow::Context;
use softlub::units::{Conversion, PhysicalInput, PoroChoice};

/// The SI flags of a physical problem; the same keys as the `[physical]`
/// table of a run config. Reusable by other subcommands (`#[command(flatten)]`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct PhysicalArgs {
    /// Cylinder radius r, m.
    #[arg(long = "r", allow_negative_numbers = true)]
    pub r: Option<f64>,
    /// Cylinder density rho, kg/m^3.
    #[arg(long, allow_negative_numbers = true)]
    pub rho: Option<f64>,
    /// Fluid density rho_fluid, kg/m^3 (must be below rho).
    #[arg(long, allow_negative_numbers = true)]
    pub rho_fluid: Option<f64>,
    /// Fluid viscosity eta, Pa s.
    #[arg(long, allow_negative_numbers = true)]
    pub eta: Option<f64>,
    /// Gravity g, m/s^2 [default: 9.81].
    #[arg(long, allow_negative_numbers = true)]
    pub g: Option<f64>,
    /// Soft layer thickness h_s, m (0: rigid wall).
    #[arg(long, allow_negative_numbers = true)]
    pub h_s: Option<f64>,
    /// Shear modulus mu, Pa (with --lambda).
    #[arg(long, allow_negative_numbers = true)]
    pub mu: Option<f64>,
    /// First Lamé coefficient lambda, Pa (with --mu).
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: Option<f64>,
    /// Young's modulus, Pa (with --poisson).
    #[arg(long, allow_negative_numbers = true)]
    pub young: Option<f64>,
    /// Poisson ratio, in (-1, 0.5) (with --young).
    #[arg(long, allow_negative_numbers = true)]
    pub poisson: Option<f64>,
    /// Initial gap delta_0, m.
    #[arg(long, allow_negative_numbers = true)]
    pub delta0: Option<f64>,
    /// Incline angle, degrees [default: 0].
    #[arg(long, allow_negative_numbers = true)]
    pub alpha_deg: Option<f64>,
    /// Incline angle, radians.
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Initial normal velocity d(delta)/dt, m/s (negative: approaching).
    #[arg(long, allow_negative_numbers = true)]
    pub delta_dot0_si: Option<f64>,
    /// Initial tangential velocity d(x_G)/dt, m/s.
    #[arg(long, allow_negative_numbers = true)]
    pub x_dot0_si: Option<f64>,
    /// Initial angular velocity d(theta)/dt, rad/s.
    #[arg(long, allow_negative_numbers = true)]
    pub theta_dot0_si: Option<f64>,
    /// Poroelastic wall: fluid volume fraction phi, in (0, 1).
    #[arg(long, allow_negative_numbers = true)]
    pub phi: Option<f64>,
    /// Poroelastic wall: matrix compressibility beta, 1/Pa.
    #[arg(long, allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// Poroelastic wall: Darcy permeability k, m^2.
    #[arg(long, allow_negative_numbers = true)]
    pub permeability: Option<f64>,
    /// Poroelastic wall: force a limit instead of choosing from tau / tau_p.
    #[arg(long, value_enum)]
    pub poro_regime: Option<PoroRegimeArg>,
    /// Viscoelastic coating: relaxation time, s (selects the Kelvin–Voigt law).
    #[arg(long, allow_negative_numbers = true)]
    pub relaxation_time: Option<f64>,
}

/// `--poro-regime` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PoroRegimeArg {
    /// From tau / tau_p (default).
    Auto,
    /// kappa -> (1 - phi) kappa.
    Drained,
    /// kappa -> beta (2 mu + lambda) kappa / phi.
    Undrained,
}

impl PhysicalArgs {
    /// The library input with the same fields.
    pub fn to_input(&self) -> PhysicalInput {
        PhysicalInput {
            r: self.r,
            rho: self.rho,
            rho_fluid: self.rho_fluid,
            eta: self.eta,
            g: self.g,
            h_s: self.h_s,
            mu: self.mu,
            lambda: self.lambda,
            young: self.young,
            poisson: self.poisson,
            delta0: self.delta0,
            alpha: self.alpha,
            alpha_deg: self.alpha_deg,
            delta_dot0_si: self.delta_dot0_si,
            x_dot0_si: self.x_dot0_si,
            theta_dot0_si: self.theta_dot0_si,
            phi: self.phi,
            beta: self.beta,
            permeability: self.permeability,
            poro_regime: self.poro_regime.map(|p| match p {
                PoroRegimeArg::Auto => PoroChoice::Auto,
                PoroRegimeArg::Drained => PoroChoice::Drained,
                PoroRegimeArg::Undrained => PoroChoice::Undrained,
            }),
            relaxation_time: self.relaxation_time,
        }
    }
}

/// Arguments of `softlub units`.
#[derive(Debug, Clone, clap::Args)]
pub struct UnitsArgs {
    /// Run config (TOML) whose `[physical]` table gives the experiment; the
    /// flags below override its keys.
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// The experiment in SI units.
    #[command(flatten)]
    pub physical: PhysicalArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Run `softlub units`.
///
/// # Errors
/// Invalid or inconsistent inputs (the library's message, naming the field).
pub fn run(args: &UnitsArgs) -> anyhow::Result<()> {
    let file = match &args.config {
        Some(path) => load_physical(path)?,
        None => PhysicalInput::default(),
    };
    let input = file.overlay(args.physical.to_input());
    let conv = Conversion::new(&input).context("softlub units")?;
    let out = if args.json {
        serde_json::to_string_pretty(&conv.summary())? + "\n"
    } else {
        conv.table()
    };
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    stdout.write_all(out.as_bytes())?;
    Ok(())
}

/// The `[physical]` table of a TOML run config; other tables and keys are
/// left to their owners.
///
/// # Errors
/// Unreadable file, invalid TOML, no `[physical]` table, or an unknown or
/// mistyped key in it (the message names the file).
pub fn load_physical(path: &std::path::Path) -> anyhow::Result<PhysicalInput> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let one_line = |e: toml::de::Error| e.message().replace('\n', " ");
    let table: toml::Table = toml::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}: {}", path.display(), one_line(e)))?;
    let physical = table
        .get("physical")
        .with_context(|| format!("{}: no [physical] table", path.display()))?;
    physical
        .clone()
        .try_into()
        .map_err(|e| anyhow::anyhow!("{}: [physical]: {}", path.display(), one_line(e)))
}
