//! Physical units: from an experiment in SI units to the paper's
//! dimensionless problem and back, with the poroelastic limits of section V
//! and a validity report.
//!
//! The flow is: a [`PhysicalInput`] (the `[physical]` table of a run config, or
//! the flags of `softlub units`) is validated into a [`Physical`], which
//! [`Conversion::new`] turns into the dimensionless [`Params`] and
//! [`InitialState`], the [`Scales`] to go back to SI, the wall regime
//! ([`WallReport`]) and the named [`Check`]s.
//!
//! # Example
//! ```
//! use softlub::units::{Conversion, PhysicalInput};
//! // A 1 cm steel rod in glycerol, 100 um above a 100 um soft coating.
//! let input = PhysicalInput {
//!     r: Some(0.01), rho: Some(7850.0), rho_fluid: Some(1260.0), eta: Some(1.41),
//!     h_s: Some(1e-4), young: Some(1e6), poisson: Some(0.3), delta0: Some(1e-4),
//!     alpha_deg: Some(45.0), x_dot0_si: Some(0.5),
//!     ..Default::default()
//! };
//! let conv = Conversion::new(&input)?;
//! let (params, initial) = (conv.params(), conv.initial());
//! assert!((initial.state().delta - 1.0).abs() < 1e-15);
//! // ... run the dimensionless model, then write each sample in SI:
//! let si = conv.state_to_si(2.0, &initial.state());
//! assert!((si.x_g_dot_m_per_s - 0.5).abs() < 1e-12);
//! assert!(params.xi() > 1.0 && conv.regime().name() == "elastic");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Reference
//! Salez & Mahadevan (2015), sections II (scales, xi, kappa), III (inertia
//! estimates), IV (threshold (tresh), steady sliding (ssv), (ssh)) and V
//! (poroelasticity).

mod physical;
mod poroelastic;
mod report;
mod scales;
mod validity;
mod wall_law;

pub use physical::{
    Elasticity, Physical, PhysicalInput, PoroChoice, Poroelastic, NEARLY_INCOMPRESSIBLE_POISSON,
    STANDARD_GRAVITY,
};
pub use poroelastic::{Limit, Regime, WallReport, AMBIGUITY_FACTOR};
pub use scales::{Scales, SiState, DIMENSIONLESS_COLUMNS, SI_COLUMNS};
pub use validity::{Check, Status, SMALL};
pub use wall_law::{WallLaws, COMPRESSIBLE_R, THIN_LAYER};

use crate::error::{Error, Result};
use crate::params::{InitialState, Params, State};
use serde::Serialize;
use std::f64::consts::SQRT_2;

/// An SI problem converted to the paper's dimensionless form, with everything
/// needed to interpret the result: scales, wall regime, validity checks.
///
/// Immutable; built and validated by [`Conversion::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Conversion {
    physical: Physical,
    params: Params,
    initial: InitialState,
    scales: Scales,
    wall: WallReport,
    wall_laws: Option<WallLaws>,
    checks: Vec<Check>,
    warnings: Vec<String>,
}

/// The sedimentation–sliding threshold (tresh) in both units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    /// `U_c = sqrt(15/2) sqrt(cos alpha)`, Eq. (tresh).
    pub u_c: f64,
    /// `U_c c`, m/s: the initial sliding speed above which the cylinder slides
    /// instead of sedimenting. Equal to `sqrt(15 g r cos(alpha) rho* / rho)`.
    pub u_c_si: f64,
    /// `Delta_c1 = (15 kappa xi / 8)^(2/7)`, Eq. (crit).
    pub delta_c1: f64,
    /// `Delta_c1 delta_0`, m.
    pub delta_c1_si: f64,
    /// Whether the paper's argument applies, `Delta_c1 < 1`.
    pub applies: bool,
}

/// Long-term steady sliding, Eqs. (ssv) and (ssh), in both units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadySliding {
    /// `U_inf`, Eq. (ssv).
    pub u_inf: f64,
    /// `U_inf c`, m/s.
    pub u_inf_si: f64,
    /// `Delta_inf`, Eq. (ssh).
    pub delta_inf: f64,
    /// `Delta_inf delta_0`, m.
    pub delta_inf_si: f64,
}

/// What `softlub units --json` prints, and what a run summary can embed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Lubrication parameter `delta_0 / r`.
    pub epsilon: f64,
    /// Damping ratio, section II.
    pub xi: f64,
    /// Compliance used (after the poroelastic factor).
    pub kappa: f64,
    /// Compliance of the purely elastic wall.
    pub kappa_elastic: f64,
    /// Incline angle, rad.
    pub alpha: f64,
    /// `c`, m/s.
    pub c: f64,
    /// Time scale, s.
    pub t_scale: f64,
    /// Pressure scale, Pa.
    pub p_scale: f64,
    /// `elastic`, `drained`, `undrained` or `ambiguous`.
    pub regime: Regime,
    /// Why.
    pub regime_reason: String,
    /// Lubrication time `tau`, s.
    pub tau: f64,
    /// Poroelastic time `tau_p`, s (null for an elastic wall).
    pub tau_p: Option<f64>,
    /// `U_c c`, m/s (null for a rigid wall).
    pub u_c_si: Option<f64>,
    /// The threshold in full (null for a rigid wall).
    pub threshold: Option<Threshold>,
    /// Steady sliding (null unless `0 < alpha < pi/2` and `kappa > 0`).
    pub steady_sliding: Option<SteadySliding>,
    /// `Delta` below which the thin-layer condition fails.
    pub thin_layer_min_delta: f64,
    /// All scales.
    pub scales: Scales,
    /// The dimensionless initial state.
    pub initial: State,
    /// Every check.
    pub checks: Vec<Check>,
    /// Failed checks and regime warnings, one line each.
    pub warnings: Vec<String>,
    /// The wall laws' numbers and the law that applies (`null` for a rigid wall).
    pub wall_laws: Option<WallLaws>,
}

fn finite_positive(name: &'static str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(Error::Inconsistent(format!(
            "derived {name} = {v} is not a positive finite number: inputs are out of \
             floating-point range"
        )))
    }
}

impl Conversion {
    /// Validate the input and convert it.
    ///
    /// # Errors
    /// As [`PhysicalInput::validate`]; also [`Error::Inconsistent`] when a
    /// derived quantity overflows, and [`Error::InvalidParameter`] from
    /// [`Params::new`] if the dimensionless values are out of range.
    pub fn new(input: &PhysicalInput) -> Result<Self> {
        Self::from_physical(input.validate()?)
    }

    /// Convert an already validated problem.
    ///
    /// ## Reference
    /// Section II: `epsilon = delta_0 / r`, `c = sqrt(2 g r rho* / rho)`,
    /// `xi = 3 sqrt(2) eta / (r^(3/2) eps sqrt(rho rho* g))`,
    /// `kappa = 2 h_s eta sqrt(g rho*) / (r^(3/2) eps^(5/2) (2 mu + lambda) sqrt(rho))`.
    ///
    /// # Errors
    /// As [`Conversion::new`].
    pub fn from_physical(p: Physical) -> Result<Self> {
        let rho_star = p.rho_star();
        let eps = p.delta0 / p.r;
        let c = finite_positive("c", (2.0 * p.g * p.r * rho_star / p.rho).sqrt())?;
        let xi = 3.0 * SQRT_2 * p.eta / (p.r.powf(1.5) * eps * (p.rho * rho_star * p.g).sqrt());
        let kappa_el = match p.elasticity {
            Some(el) if p.h_s > 0.0 => {
                2.0 * p.h_s * p.eta * (p.g * rho_star).sqrt()
                    / (p.r.powf(1.5) * eps.powf(2.5) * el.oedometric() * p.rho.sqrt())
            }
            _ => 0.0,
        };
        let scales = Scales::new(p.r, eps, c, p.eta);
        for (n, v) in [
            ("t_scale", scales.t_scale),
            ("p_scale", scales.p_scale),
            ("gap_velocity", scales.gap_velocity),
            ("angular_velocity", scales.angular_velocity),
            ("force_per_length", scales.force_per_length),
        ] {
            finite_positive(n, v)?;
        }
        let tau = p.r * eps.sqrt() / c;
        let wall = match (p.poro, p.elasticity) {
            (Some(poro), Some(el)) => {
                WallReport::poroelastic(&poro, &el, p.eta, p.h_s, tau, kappa_el)
            }
            _ => WallReport::elastic(tau, kappa_el),
        };
        let from = |e: Error, inputs: &[(&str, f64)]| -> Error {
            let given: Vec<String> = inputs
                .iter()
                .map(|(k, v)| format!("{k} = {}", crate::format::Num(*v)))
                .collect();
            Error::Inconsistent(format!(
                "{e}; it is derived from the SI inputs {}",
                given.join(", ")
            ))
        };
        let params = Params::new(p.alpha, xi, wall.kappa(), eps).map_err(|e| {
            let mut inputs = vec![("delta0", p.delta0), ("r", p.r)];
            match &e {
                Error::InvalidParameter { field: "xi", .. } => inputs.extend([
                    ("eta", p.eta),
                    ("rho", p.rho),
                    ("rho_fluid", p.rho_fluid),
                    ("g", p.g),
                ]),
                Error::InvalidParameter { field: "kappa", .. } => inputs.extend([
                    ("h_s", p.h_s),
                    ("eta", p.eta),
                    ("rho", p.rho),
                    ("rho_fluid", p.rho_fluid),
                    ("g", p.g),
                ]),
                Error::InvalidParameter { field: "alpha", .. } => {
                    inputs = vec![("alpha", p.alpha)];
                }
                _ => {}
            }
            from(e, &inputs)
        })?;
        let initial = InitialState::new(State {
            delta: 1.0,
            x_g: 0.0,
            theta: 0.0,
            delta_dot: p.delta_dot0 / scales.gap_velocity,
            x_g_dot: p.x_dot0 / scales.tangential_velocity,
            theta_dot: p.theta_dot0 / scales.angular_velocity,
        })
        .map_err(|e| {
            from(
                e,
                &[
                    ("delta_dot0", p.delta_dot0),
                    ("x_dot0", p.x_dot0),
                    ("theta_dot0", p.theta_dot0),
                    ("r", p.r),
                    ("delta0", p.delta0),
                ],
            )
        })?;

        let poro_inputs = match (p.poro, p.elasticity, wall.tau_p) {
            (Some(poro), Some(el), Some(tau_p)) => Some((
                poro.permeability * p.h_s / p.delta0.powi(3),
                poro.permeability.sqrt() / p.h_s,
                poro.beta * el.mu,
                tau / tau_p,
            )),
            _ => None,
        };
        let l = (p.r * p.delta0).sqrt();
        let checks = validity::checks(&validity::CheckInputs {
            params,
            thin_layer: p.h_s / l,
            re_eps: p.rho_fluid * l * c / p.eta * eps,
            density_ratio: p.rho_fluid / p.rho,
            poisson: p.elasticity.map(|e| e.poisson()),
            poro: poro_inputs,
        });
        for ch in &checks {
            if !ch.value.is_finite() {
                return Err(Error::Inconsistent(format!(
                    "check {} = {} is not finite: inputs are out of floating-point range",
                    ch.name, ch.value
                )));
            }
        }
        let mut warnings: Vec<String> = checks.iter().filter_map(Check::warning).collect();
        warnings.extend(wall.warnings.iter().cloned());
        if p.h_s > 0.0 && kappa_el == 0.0 {
            warnings.push("kappa underflows to 0: the wall behaves as rigid".into());
        }
        let wall_laws = match p.elasticity {
            Some(el) if p.h_s > 0.0 => Some(WallLaws::new(
                &el,
                p.h_s,
                p.r,
                p.delta0,
                kappa_el,
                scales.t_scale,
                p.relaxation_time,
            )),
            _ => None,
        };
        Ok(Self {
            wall_laws,
            physical: p,
            params,
            initial,
            scales,
            wall,
            checks,
            warnings,
        })
    }

    /// The validated SI problem.
    pub fn physical(&self) -> &Physical {
        &self.physical
    }
    /// Dimensionless parameters `(alpha, xi, kappa, epsilon)`; `kappa` includes
    /// the poroelastic factor.
    pub fn params(&self) -> Params {
        self.params
    }
    /// Dimensionless initial state: `Delta = 1`, `X_G = Theta = 0`, velocities scaled.
    pub fn initial(&self) -> InitialState {
        self.initial
    }
    /// The scales.
    pub fn scales(&self) -> &Scales {
        &self.scales
    }
    /// The wall regime and its compliance.
    pub fn wall(&self) -> &WallReport {
        &self.wall
    }
    /// The wall laws' dimensionless numbers and the law that applies (`None`
    /// for a rigid wall).
    pub fn wall_laws(&self) -> Option<&WallLaws> {
        self.wall_laws.as_ref()
    }
    /// Shorthand for `self.wall().regime`.
    pub fn regime(&self) -> Regime {
        self.wall.regime
    }
    /// Every validity check.
    pub fn checks(&self) -> &[Check] {
        &self.checks
    }
    /// Failed checks and regime warnings, one line each.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// The check named `name`, if computed.
    pub fn check(&self, name: &str) -> Option<&Check> {
        self.checks.iter().find(|c| c.name == name)
    }

    /// A dimensionless state at dimensionless time `t` in SI units.
    pub fn state_to_si(&self, t: f64, s: &State) -> SiState {
        self.scales.state_to_si(t, s)
    }

    /// An SI state as `(T, State)`.
    pub fn state_from_si(&self, si: &SiState) -> (f64, State) {
        self.scales.state_from_si(si)
    }

    /// The sedimentation–sliding threshold, Eq. (tresh), with `U_c c` in m/s;
    /// `None` for a rigid wall (`kappa = 0`: no transition).
    pub fn threshold(&self) -> Option<Threshold> {
        let k = self.params.kappa();
        if k <= 0.0 {
            return None;
        }
        let u_c = crate::closed_form::u_c(&self.params);
        let delta_c1 = validity::delta_c1(&self.params);
        Some(Threshold {
            u_c,
            u_c_si: u_c * self.scales.c,
            delta_c1,
            delta_c1_si: delta_c1 * self.scales.gap,
            applies: delta_c1 < 1.0,
        })
    }

    /// Long-term steady sliding, Eqs. (ssv) and (ssh), in both units; `None`
    /// unless `0 < alpha < pi/2` and `kappa > 0`.
    pub fn steady_sliding(&self) -> Option<SteadySliding> {
        validity::steady_sliding(&self.params).map(|(u, d)| SteadySliding {
            u_inf: u,
            u_inf_si: u * self.scales.c,
            delta_inf: d,
            delta_inf_si: d * self.scales.gap,
        })
    }

    /// The dimensionless gap `Delta` below which the thin-layer condition
    /// `h_s / sqrt(r delta) <= SMALL` fails (footnote to Eq. (locel)): a run
    /// diagnostic. 0 for a rigid wall.
    pub fn thin_layer_min_delta(&self) -> f64 {
        let p = &self.physical;
        (p.h_s / SMALL).powi(2) / (p.r * p.delta0)
    }

    /// Everything above as one serializable value (the JSON of `softlub units`).
    pub fn summary(&self) -> Summary {
        let threshold = self.threshold();
        Summary {
            epsilon: self.params.epsilon(),
            xi: self.params.xi(),
            kappa: self.params.kappa(),
            kappa_elastic: self.wall.kappa_elastic,
            alpha: self.params.alpha(),
            c: self.scales.c,
            t_scale: self.scales.t_scale,
            p_scale: self.scales.p_scale,
            regime: self.wall.regime,
            regime_reason: self.wall.reason.clone(),
            tau: self.wall.tau,
            tau_p: self.wall.tau_p,
            u_c_si: threshold.map(|t| t.u_c_si),
            threshold,
            steady_sliding: self.steady_sliding(),
            thin_layer_min_delta: self.thin_layer_min_delta(),
            scales: self.scales,
            initial: self.initial.state(),
            checks: self.checks.clone(),
            warnings: self.warnings.clone(),
            wall_laws: self.wall_laws.clone(),
        }
    }
}

#[cfg(test)]
mod tests;
