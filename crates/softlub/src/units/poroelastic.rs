//! Poroelastic walls: which limit of section V applies, and the compliance
//! it gives.
//!
//! ## Reference
//! Salez & Mahadevan (2015), section V: poroelastic relaxation time
//! `tau_p ~ eta h_s^2 / (k mu)`, lubrication time `tau ~ r sqrt(eps) / c`;
//! drained (`tau >> tau_p`): `kappa -> (1 - phi) kappa`; undrained
//! (`tau << tau_p`): `(2 mu + lambda) -> phi / beta`, i.e.
//! `kappa -> beta (2 mu + lambda) kappa / phi`.

use super::physical::{Elasticity, PoroChoice, Poroelastic};
use serde::{Serialize, Serializer};

/// Factor by which `tau` and `tau_p` must differ for one limit to hold.
pub const AMBIGUITY_FACTOR: f64 = 10.0;

/// One of the two local limits of a poroelastic wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// `tau >> tau_p`: pore fluid in equilibrium, `kappa -> (1 - phi) kappa`.
    Drained,
    /// `tau << tau_p`: pore fluid trapped, `kappa -> beta (2 mu + lambda) kappa / phi`.
    Undrained,
}

/// The wall regime.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Regime {
    /// Purely elastic wall (no poroelastic inputs), Eq. (locel).
    Elastic,
    /// Drained poroelastic wall.
    Drained,
    /// Undrained poroelastic wall.
    Undrained,
    /// `tau` and `tau_p` within [`AMBIGUITY_FACTOR`] of each other: neither limit
    /// holds; `used` is the nearer one, whose kappa is used.
    Ambiguous {
        /// The limit whose compliance is used.
        used: Limit,
    },
}

impl Regime {
    /// Short name: `elastic`, `drained`, `undrained` or `ambiguous`.
    pub fn name(&self) -> &'static str {
        match self {
            Regime::Elastic => "elastic",
            Regime::Drained => "drained",
            Regime::Undrained => "undrained",
            Regime::Ambiguous { .. } => "ambiguous",
        }
    }
}

impl Serialize for Regime {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Which regime the wall is in, why, and the compliance it gives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WallReport {
    /// The regime.
    pub regime: Regime,
    /// One sentence with the numbers that decided it.
    pub reason: String,
    /// Lubrication time `tau = r sqrt(eps) / c`, s (section V).
    pub tau: f64,
    /// Poroelastic relaxation time `tau_p = eta h_s^2 / (k mu)`, s; `None` for
    /// an elastic wall.
    pub tau_p: Option<f64>,
    /// Compliance of the purely elastic wall (section II).
    pub kappa_elastic: f64,
    /// Factor applied: 1, `1 - phi` or `beta (2 mu + lambda) / phi`.
    pub kappa_factor: f64,
    /// Warnings about the regime (ambiguous times, forced limit disagreeing
    /// with the times, undrained wall softer than the elastic one).
    pub warnings: Vec<String>,
}

impl WallReport {
    /// The compliance to use: `kappa_elastic * kappa_factor`.
    pub fn kappa(&self) -> f64 {
        self.kappa_elastic * self.kappa_factor
    }

    /// A purely elastic wall.
    pub fn elastic(tau: f64, kappa_elastic: f64) -> Self {
        Self {
            regime: Regime::Elastic,
            reason: "no poroelastic inputs: purely elastic wall, Eq. (locel)".into(),
            tau,
            tau_p: None,
            kappa_elastic,
            kappa_factor: 1.0,
            warnings: Vec::new(),
        }
    }

    /// Classify a poroelastic wall of viscosity `eta` (Pa s) and thickness `h_s` (m),
    /// given the lubrication time `tau` (s) and the elastic compliance.
    pub fn poroelastic(
        poro: &Poroelastic,
        elasticity: &Elasticity,
        eta: f64,
        h_s: f64,
        tau: f64,
        kappa_elastic: f64,
    ) -> Self {
        let tau_p = eta * h_s * h_s / (poro.permeability * elasticity.mu);
        let ratio = tau / tau_p;
        let drained_factor = 1.0 - poro.phi;
        let undrained_factor = poro.beta * elasticity.oedometric() / poro.phi;
        let nearer = if ratio >= 1.0 {
            Limit::Drained
        } else {
            Limit::Undrained
        };
        let mut warnings = Vec::new();
        let times = format!("tau = {tau:.3e} s, tau_p = {tau_p:.3e} s, tau/tau_p = {ratio:.3e}");
        let (regime, used, reason) = match poro.choice {
            PoroChoice::Auto if ratio >= AMBIGUITY_FACTOR => (
                Regime::Drained,
                Limit::Drained,
                format!("{times} >= {AMBIGUITY_FACTOR}: drained, kappa -> (1 - phi) kappa"),
            ),
            PoroChoice::Auto if ratio <= 1.0 / AMBIGUITY_FACTOR => (
                Regime::Undrained,
                Limit::Undrained,
                format!(
                    "{times} <= {}: undrained, kappa -> beta (2 mu + lambda) kappa / phi",
                    1.0 / AMBIGUITY_FACTOR
                ),
            ),
            PoroChoice::Auto => {
                warnings.push(format!(
                    "poroelastic times within a factor {AMBIGUITY_FACTOR} ({times}): neither the \
                     drained nor the undrained limit holds; using the nearer ({}) one",
                    limit_name(nearer)
                ));
                (
                    Regime::Ambiguous { used: nearer },
                    nearer,
                    format!(
                        "{times}: ambiguous, using the nearer {} limit",
                        limit_name(nearer)
                    ),
                )
            }
            PoroChoice::Drained | PoroChoice::Undrained => {
                let forced = if poro.choice == PoroChoice::Drained {
                    Limit::Drained
                } else {
                    Limit::Undrained
                };
                let holds = match forced {
                    Limit::Drained => ratio >= AMBIGUITY_FACTOR,
                    Limit::Undrained => ratio <= 1.0 / AMBIGUITY_FACTOR,
                };
                if !holds {
                    warnings.push(format!(
                        "poro_regime = {} forced, but {times} does not satisfy it",
                        limit_name(forced)
                    ));
                }
                let regime = match forced {
                    Limit::Drained => Regime::Drained,
                    Limit::Undrained => Regime::Undrained,
                };
                (regime, forced, format!("{}: forced by poro_regime", times))
            }
        };
        let kappa_factor = match used {
            Limit::Drained => drained_factor,
            Limit::Undrained => undrained_factor,
        };
        if used == Limit::Undrained && undrained_factor > 1.0 {
            warnings.push(format!(
                "undrained factor beta (2 mu + lambda) / phi = {undrained_factor:.3e} > 1: the \
                 undrained wall comes out softer than the elastic one; section V assumes \
                 1/beta >> mu"
            ));
        }
        Self {
            regime,
            reason,
            tau,
            tau_p: Some(tau_p),
            kappa_elastic,
            kappa_factor,
            warnings,
        }
    }
}

fn limit_name(l: Limit) -> &'static str {
    match l {
        Limit::Drained => "drained",
        Limit::Undrained => "undrained",
    }
}
