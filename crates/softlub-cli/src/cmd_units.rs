//! `softlub units`: SI inputs to the paper's dimensionless groups, scales,
//! wall regime and validity checks.

use anyhow::Context;
use softlub::units::{Conversion, PhysicalInput, PoroChoice, Status};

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
        table(&conv)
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

/// A number with 5 significant digits, plain in [1e-3, 1e5), else
/// scientific; trailing zeros trimmed.
fn num(x: f64) -> String {
    fn trim(m: &str) -> &str {
        if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        }
    }
    if x == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&x.abs()) {
        let digits = (4 - x.abs().log10().floor() as i32).max(0) as usize;
        trim(&format!("{x:.digits$}")).to_string()
    } else {
        let s = format!("{x:.4e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim(m))
    }
}

/// The human-readable report.
pub fn table(conv: &Conversion) -> String {
    use std::fmt::Write;
    let p = conv.params();
    let s = conv.scales();
    let w = conv.wall();
    let i = conv.initial().state();
    let mut o = String::new();
    let _ = writeln!(o, "dimensionless parameters (section II)");
    let _ = writeln!(o, "  epsilon   {:>12}   delta0 / r", num(p.epsilon()));
    let _ = writeln!(o, "  xi        {:>12}   damping ratio", num(p.xi()));
    let _ = writeln!(
        o,
        "  kappa     {:>12}   compliance (elastic {}, factor {})",
        num(p.kappa()),
        num(w.kappa_elastic),
        num(w.kappa_factor)
    );
    let _ = writeln!(
        o,
        "  alpha     {:>12}   rad ({} deg)",
        num(p.alpha()),
        num(p.alpha().to_degrees())
    );
    if let Some(wl) = conv.wall_laws() {
        let _ = writeln!(o, "wall laws (docs/wall-laws.md)");
        let _ = writeln!(
            o,
            "  thickness {:>12}   T = h_s / sqrt(2 r delta0); Poisson ratio {}",
            num(wl.thickness),
            num(wl.poisson)
        );
        let _ = writeln!(
            o,
            "  R         {:>12}   compressibility (lambda + 2 mu) T^2 / (3 mu)",
            num(wl.compressibility)
        );
        let _ = writeln!(
            o,
            "  kappa     {:>12}   winkler, kelvin-voigt",
            num(wl.kappa_winkler)
        );
        let _ = writeln!(
            o,
            "  kappa     {:>12}   incompressible",
            num(wl.kappa_incompressible)
        );
        if let Some(tau) = wl.tau {
            let _ = writeln!(
                o,
                "  tau       {:>12}   kelvin-voigt relaxation time",
                num(tau)
            );
        }
        let _ = writeln!(o, "  applies   {:>12}   {}", wl.recommended, wl.reason);
    }
    let _ = writeln!(o, "scales");
    let _ = writeln!(
        o,
        "  c         {:>12}   m/s  sqrt(2 g r rho*/rho)",
        num(s.c)
    );
    let _ = writeln!(
        o,
        "  t_scale   {:>12}   s    r sqrt(2 eps) / c",
        num(s.t_scale)
    );
    let _ = writeln!(
        o,
        "  p_scale   {:>12}   Pa   eta c sqrt(2) / (r eps^1.5)",
        num(s.p_scale)
    );
    let _ = writeln!(
        o,
        "  lengths   gap {} m, tangential {} m, angle {} rad",
        num(s.gap),
        num(s.tangential),
        num(s.angle)
    );
    let _ = writeln!(
        o,
        "  speeds    gap {} m/s, tangential {} m/s, angular {} rad/s",
        num(s.gap_velocity),
        num(s.tangential_velocity),
        num(s.angular_velocity)
    );
    let _ = writeln!(
        o,
        "initial state   Delta = 1, Delta' = {}, X_G' = {}, Theta' = {}",
        num(i.delta_dot),
        num(i.x_g_dot),
        num(i.theta_dot)
    );
    let _ = writeln!(o, "wall regime     {}: {}", w.regime.name(), w.reason);
    if let Some(th) = conv.threshold() {
        let _ = writeln!(
            o,
            "threshold       U_c = {} -> u_c = {} m/s (tresh); Delta_c1 = {} ({} m){}",
            num(th.u_c),
            num(th.u_c_si),
            num(th.delta_c1),
            num(th.delta_c1_si),
            if th.applies {
                ""
            } else {
                ", > 1: the threshold argument does not apply"
            }
        );
    }
    if let Some(th) = conv.threshold() {
        let v = conv.physical().x_dot0;
        if v != 0.0 && th.u_c_si > 0.0 {
            let f = v.abs() / th.u_c_si;
            let _ = writeln!(
                o,
                "                initial speed {} m/s = {} u_c: {} the threshold",
                num(v),
                num(f),
                if f > 1.0 { "above" } else { "below" }
            );
        }
    }
    if let Some(ss) = conv.steady_sliding() {
        let _ = writeln!(
            o,
            "steady sliding  U_inf = {} -> {} m/s (ssv); Delta_inf = {} -> {} m (ssh)",
            num(ss.u_inf),
            num(ss.u_inf_si),
            num(ss.delta_inf),
            num(ss.delta_inf_si)
        );
    }
    let _ = writeln!(o, "validity checks (pass when value <= threshold)");
    for c in conv.checks() {
        let status = match c.status {
            Status::Pass => "pass",
            Status::Warn => "WARN",
        };
        let _ = writeln!(
            o,
            "  {:<26} {:>11} <= {:<6} {status}  {}",
            c.name,
            num(c.value),
            num(c.threshold),
            c.description
        );
    }
    if conv.warnings().is_empty() {
        let _ = writeln!(o, "warnings: none");
    } else {
        let _ = writeln!(o, "warnings:");
        for wmsg in conv.warnings() {
            let _ = writeln!(o, "  - {wmsg}");
        }
    }
    o
}
