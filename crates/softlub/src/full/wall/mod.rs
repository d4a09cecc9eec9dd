//! The wall's response to the film pressure: one [`WallLaw`] per coating.
//!
//! Every law is written in the paper's scaling, with `d(X, T)` the wall
//! deflection (positive away from the cylinder) and the gap
//! `H = Delta + (X - X_G)^2 + d` (Eq. (gap) has `d = kappa P`). The
//! derivations of each law, of its compliance in terms of the coating's
//! material constants and of its limits are in `docs/wall-laws.md`.
//!
//! - [`WallLaw::Winkler`]: `d = kappa P`, the paper's thin compressible layer
//!   (locel).
//! - [`WallLaw::Incompressible`]: `d = -kappa P_XX`, a thin bonded
//!   incompressible layer (kappa is then the incompressible compliance).
//! - [`WallLaw::KelvinVoigt`]: `d + tau d_T = kappa P`, `d_T` at a fixed
//!   material point of the wall.
//! - [`WallLaw::Poroelastic`]: one relaxation time `tau_p` between the
//!   undrained (`kappa beta_m / phi`) and drained (`(1 - phi) kappa`)
//!   compliances of section V (role of poroelasticity):
//!   `d + tau_p d_T = (1 - phi) kappa P + tau_p (beta_m kappa / phi) P_T`.
//! - [`WallLaw::Layer`]: a bonded elastic layer of any thickness `T` and
//!   Poisson ratio `nu`, `d_k = kappa G(k T, nu) P_k` with the exact plane-strain
//!   kernel of [`layer`] (non-local).
//!
//! How a law enters the discretisation: the Winkler law keeps the pressure
//! as the only field (the model of [`crate::full`]); every other local law
//! adds the deflection as a second nodal field and contributes one *law row*
//! per node, `m_i P_i' = L_i(P, d, ...)` ([`LocalLaw`]), next to the fluid
//! volume balance `w_i d_i' = R_i`. Adding a local law means adding a file
//! with a [`LocalLaw`] implementation and one variant here.

mod incompressible;
pub mod layer;
pub(crate) mod layer_grid;
mod lift_curve;
mod small_compliance;
mod standard_solid;

pub use incompressible::Incompressible;
pub use lift_curve::{lift_curve, LiftCurve, SteadyMotion};
pub use small_compliance::first_order_drags;
pub use standard_solid::StandardSolid;

use serde::{Deserialize, Serialize};

use crate::error::{check, Error, Result};

/// The wall law of the full model (default [`WallLaw::Winkler`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "wall", rename_all = "kebab-case")]
pub enum WallLaw {
    /// `d = kappa P`: thin compressible layer, Eq. (gap) (locel).
    #[default]
    Winkler,
    /// `d = -kappa P_XX`: thin bonded incompressible layer.
    Incompressible,
    /// `d + tau d_T|_X = kappa P`: local viscoelastic (Kelvin–Voigt) wall.
    KelvinVoigt {
        /// Relaxation time `tau` in the paper's time unit (>= 0).
        tau: f64,
    },
    /// Standard-linear-solid relaxation between the drained and undrained
    /// limits of section V: `d + tau_p d_T = kappa_d P + tau_p kappa_u P_T`
    /// with `kappa_d = (1 - phi) kappa`, `kappa_u = beta_m kappa / phi`.
    Poroelastic {
        /// Poroelastic relaxation time `tau_p` in the paper's time unit (>= 0).
        tau_p: f64,
        /// Fluid volume fraction `phi` of the porous wall, in (0, 1).
        phi: f64,
        /// `beta_m = beta (2 mu + lambda)`: compressibility of the solid matrix times the
        /// drained P-wave modulus, in (0, inf) (small for a soft matrix).
        beta_m: f64,
    },
    /// Bonded linear-elastic layer under plane strain, of any thickness:
    /// `d_k = kappa G(k T, nu) P_k` in Fourier space ([`layer::layer_kernel`]);
    /// `kappa` is the layer's Winkler compliance, so a thin compressible layer
    /// is [`WallLaw::Winkler`].
    Layer {
        /// Thickness `T = h_s / sqrt(2 r delta_0)` in contact lengths, in (0, 1e3].
        thickness: f64,
        /// Poisson ratio `nu` of the layer, in [0, 0.5).
        poisson: f64,
    },
}

/// Names accepted by [`WallLaw::from_name`] (the `--wall` values).
pub const WALL_NAMES: &str = "winkler, incompressible, kelvin-voigt, poroelastic, layer";

/// Parameters a law may take besides kappa, for [`WallLaw::from_name`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallParams {
    /// Kelvin–Voigt relaxation time `tau`. Default 0.
    pub tau: f64,
    /// Poroelastic time `tau_p`. Default 1.
    pub tau_p: f64,
    /// Poroelastic fluid fraction `phi`. Default 0.3.
    pub phi: f64,
    /// Poroelastic `beta_m = beta (2 mu + lambda)`. Default 0.1.
    pub beta_m: f64,
    /// Layer thickness `T` in contact lengths. Default 0.1.
    pub thickness: f64,
    /// Layer Poisson ratio `nu`. Default 0.3.
    pub poisson: f64,
}

impl Default for WallParams {
    fn default() -> Self {
        Self {
            tau: 0.0,
            tau_p: 1.0,
            phi: 0.3,
            beta_m: 0.1,
            thickness: 0.1,
            poisson: 0.3,
        }
    }
}

impl WallLaw {
    /// The law called `name` (see [`WALL_NAMES`]) with parameters from `p`.
    ///
    /// # Errors
    /// [`Error::Inconsistent`] for an unknown name; as [`WallLaw::validate`].
    pub fn from_name(name: &str, p: &WallParams) -> Result<Self> {
        let law = match name {
            "winkler" => WallLaw::Winkler,
            "incompressible" => WallLaw::Incompressible,
            "kelvin-voigt" => WallLaw::KelvinVoigt { tau: p.tau },
            "poroelastic" => WallLaw::Poroelastic {
                tau_p: p.tau_p,
                phi: p.phi,
                beta_m: p.beta_m,
            },
            "layer" => WallLaw::Layer {
                thickness: p.thickness,
                poisson: p.poisson,
            },
            other => {
                return Err(Error::Inconsistent(format!(
                    "unknown wall law {other:?}: allowed are {WALL_NAMES}"
                )))
            }
        };
        law.validate()?;
        Ok(law)
    }

    /// The law from config keys (`name` default `winkler`; parameters of
    /// another law are an error, missing ones take [`WallParams::default`]).
    ///
    /// # Errors
    /// [`Error::Inconsistent`] for a parameter of another law or an unknown
    /// name; as [`WallLaw::validate`].
    pub fn from_keys(
        name: Option<&str>,
        tau: Option<f64>,
        tau_p: Option<f64>,
        phi: Option<f64>,
        beta_m: Option<f64>,
        thickness: Option<f64>,
        poisson: Option<f64>,
    ) -> Result<Self> {
        let name = name.unwrap_or("winkler");
        for (key, given, owner) in [
            ("tau", tau.is_some(), "kelvin-voigt"),
            ("tau_p", tau_p.is_some(), "poroelastic"),
            ("phi", phi.is_some(), "poroelastic"),
            ("beta_m", beta_m.is_some(), "poroelastic"),
            ("thickness", thickness.is_some(), "layer"),
            ("poisson", poisson.is_some(), "layer"),
        ] {
            if given && name != owner {
                return Err(Error::Inconsistent(format!(
                    "{key} applies to wall = {owner}, not to wall = {name}"
                )));
            }
        }
        let d = WallParams::default();
        Self::from_name(
            name,
            &WallParams {
                tau: tau.unwrap_or(d.tau),
                tau_p: tau_p.unwrap_or(d.tau_p),
                phi: phi.unwrap_or(d.phi),
                beta_m: beta_m.unwrap_or(d.beta_m),
                thickness: thickness.unwrap_or(d.thickness),
                poisson: poisson.unwrap_or(d.poisson),
            },
        )
    }

    /// The `--wall` name of the law.
    pub fn name(&self) -> &'static str {
        match self {
            WallLaw::Winkler => "winkler",
            WallLaw::Incompressible => "incompressible",
            WallLaw::KelvinVoigt { .. } => "kelvin-voigt",
            WallLaw::Poroelastic { .. } => "poroelastic",
            WallLaw::Layer { .. } => "layer",
        }
    }

    /// Validate the law's parameters.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `tau`, `tau_p` (outside `[0, 1e12]`),
    /// `phi` (outside `(0, 1)`), `beta_m` (outside `(0, 1e6]`), `thickness`
    /// (outside `(0, 1e3]`) or `poisson` (outside `[0, 0.5)`).
    pub fn validate(&self) -> Result<()> {
        match *self {
            WallLaw::Winkler | WallLaw::Incompressible => Ok(()),
            WallLaw::KelvinVoigt { tau } => {
                check("tau", tau, "[0, 1e12]", |t| (0.0..=1e12).contains(&t)).map(|_| ())
            }
            WallLaw::Poroelastic { tau_p, phi, beta_m } => {
                check("tau_p", tau_p, "[0, 1e12]", |t| (0.0..=1e12).contains(&t))?;
                check("phi", phi, "(0, 1)", |v| v > 0.0 && v < 1.0)?;
                check("beta_m", beta_m, "(0, 1e6]", |v| v > 0.0 && v <= 1e6)?;
                Ok(())
            }
            WallLaw::Layer { thickness, poisson } => {
                check("thickness", thickness, "(0, 1e3]", |t| t > 0.0 && t <= 1e3)?;
                check("poisson", poisson, "[0, 0.5)", |v| (0.0..0.5).contains(&v))?;
                Ok(())
            }
        }
    }

    /// Number of nodal fields of the discretisation: 1 (the pressure) for
    /// Winkler, 2 (pressure and deflection) for every other law.
    pub fn fields(&self) -> usize {
        match self {
            WallLaw::Winkler => 1,
            _ => 2,
        }
    }

    /// The local law of a two-field discretisation at compliance `kappa`
    /// (`None` for Winkler, which has its own one-field discretisation, and
    /// for the non-local layer, see [`layer_grid`]).
    pub(crate) fn local(&self, kappa: f64) -> Option<Local> {
        match *self {
            WallLaw::Winkler | WallLaw::Layer { .. } => None,
            WallLaw::Incompressible => Some(Local::Incompressible(Incompressible { kappa })),
            WallLaw::KelvinVoigt { tau } => {
                Some(Local::Solid(StandardSolid::kelvin_voigt(kappa, tau)))
            }
            WallLaw::Poroelastic { tau_p, phi, beta_m } => Some(Local::Solid(
                StandardSolid::poroelastic(kappa, tau_p, phi, beta_m),
            )),
        }
    }

    /// Steady compliance: the deflection per unit pressure of a uniform
    /// steady load (`kappa` for Winkler and Kelvin–Voigt, `(1 - phi) kappa`
    /// for the drained poroelastic wall, 0 for the incompressible layer,
    /// which does not deflect under a uniform load; `kappa G(0) = kappa` for
    /// the bonded layer).
    pub fn static_compliance(&self, kappa: f64) -> f64 {
        match self.local(kappa) {
            None => kappa,
            Some(l) => l.static_deflection(1.0, 0.0),
        }
    }

    /// Largest grid of the non-local layer law, whose influence matrix and
    /// LU are dense (`N^2` numbers, `N^3 / 3` operations a step).
    pub const LAYER_MAX_GRID: usize = 2001;

    /// Check that a grid of `n_grid` nodes suits the law.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `n_grid` above
    /// [`Self::LAYER_MAX_GRID`] for the layer law.
    pub fn check_grid(&self, n_grid: usize) -> Result<()> {
        if self.is_nonlocal() && n_grid > Self::LAYER_MAX_GRID {
            return Err(Error::InvalidParameter {
                field: "n_grid",
                value: n_grid as f64,
                allowed: "[11, 2001] with wall = layer (dense influence matrix)",
            });
        }
        Ok(())
    }

    /// Whether the law is non-local (the bonded layer): its deflection at a
    /// node depends on the pressure everywhere.
    pub fn is_nonlocal(&self) -> bool {
        matches!(self, WallLaw::Layer { .. })
    }
}

/// What a law row sees at interior node `i` (finite-volume form, `w_i` the
/// cell width).
#[derive(Debug, Clone, Copy)]
pub struct RowInput {
    /// Cell width `w_i`.
    pub w: f64,
    /// Nodal pressure `P_i`.
    pub p: f64,
    /// Nodal deflection `d_i`.
    pub d: f64,
    /// `w_i P_s` at node `i` (central difference: `(P_{i+1} - P_{i-1}) / 2`).
    pub w_ps: f64,
    /// `w_i d_s` at node `i`: `(d_{i+1} - d_{i-1}) / 2`.
    pub w_ds: f64,
    /// `w_i P_ss`: `(P_{i+1} - P_i) / (s_{i+1} - s_i) - (P_i - P_{i-1}) / (s_i - s_{i-1})`.
    pub w_pss: f64,
    /// The fluid-volume residual `R_i = w_i d_T|_s` of the node.
    pub r: f64,
    /// Sliding speed `X_G'` (the wall material moves at `-X_G'` in `s`).
    pub x_dot: f64,
}

/// A local wall law in a two-field discretisation: one row per node,
/// `mass(w_i) P_i' = row(...)`, that closes the fluid-volume balance
/// `w_i d_i' = R_i`. A row with zero mass is algebraic (index-1 DAE).
pub trait LocalLaw {
    /// Mass coefficient of the row, per unit cell width (>= 0).
    fn mass(&self) -> f64;
    /// The row's right-hand side.
    fn row(&self, x: &RowInput) -> f64;
    /// Steady deflection under a pressure `p` with second derivative `p_ss`
    /// (used at the domain ends and for quasi-static starts).
    fn static_deflection(&self, p: f64, p_ss: f64) -> f64;
}

/// The local laws, dispatched without allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Local {
    Incompressible(Incompressible),
    Solid(StandardSolid),
}

impl LocalLaw for Local {
    fn mass(&self) -> f64 {
        match self {
            Local::Incompressible(l) => l.mass(),
            Local::Solid(l) => l.mass(),
        }
    }
    fn row(&self, x: &RowInput) -> f64 {
        match self {
            Local::Incompressible(l) => l.row(x),
            Local::Solid(l) => l.row(x),
        }
    }
    fn static_deflection(&self, p: f64, p_ss: f64) -> f64 {
        match self {
            Local::Incompressible(l) => l.static_deflection(p, p_ss),
            Local::Solid(l) => l.static_deflection(p, p_ss),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_bad_values_name_the_field() {
        for name in [
            "winkler",
            "incompressible",
            "kelvin-voigt",
            "poroelastic",
            "layer",
        ] {
            let law = WallLaw::from_name(name, &WallParams::default()).unwrap();
            assert_eq!(law.name(), name);
        }
        let e = WallLaw::from_name("rubber", &WallParams::default()).unwrap_err();
        assert!(e.to_string().contains("rubber"), "{e}");
        let e = WallLaw::from_name(
            "kelvin-voigt",
            &WallParams {
                tau: -1.0,
                ..WallParams::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("tau = -1"), "{e}");
        let e = WallLaw::from_name(
            "poroelastic",
            &WallParams {
                phi: 1.5,
                ..WallParams::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("phi = 1.5"), "{e}");
        for (p, what) in [
            (
                WallParams {
                    poisson: 0.7,
                    ..WallParams::default()
                },
                "poisson = 0.7",
            ),
            (
                WallParams {
                    thickness: 0.0,
                    ..WallParams::default()
                },
                "thickness = 0",
            ),
        ] {
            let e = WallLaw::from_name("layer", &p).unwrap_err().to_string();
            assert!(e.contains(what), "{e}");
        }
        let e = WallLaw::from_name(
            "layer",
            &WallParams {
                poisson: 0.5,
                ..WallParams::default()
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("[0, 0.5)"), "{e}");
        let e = WallLaw::from_keys(Some("winkler"), None, None, None, None, Some(0.1), None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("thickness applies to wall = layer"), "{e}");
        let law = WallLaw::from_name("layer", &WallParams::default()).unwrap();
        assert!(law.check_grid(2001).is_ok() && WallLaw::Winkler.check_grid(5001).is_ok());
        let e = law.check_grid(2003).unwrap_err().to_string();
        assert!(
            e.contains("n_grid = 2003") && e.contains("wall = layer"),
            "{e}"
        );
    }

    /// The two poroelastic ends are the two mappings of kappa of section V.
    #[test]
    fn poroelastic_static_compliance_is_the_drained_one() {
        let law = WallLaw::Poroelastic {
            tau_p: 2.0,
            phi: 0.25,
            beta_m: 0.1,
        };
        assert!((law.static_compliance(0.4) - 0.75 * 0.4).abs() < 1e-15);
        assert_eq!(WallLaw::Incompressible.static_compliance(0.4), 0.0);
        assert_eq!(
            WallLaw::KelvinVoigt { tau: 3.0 }.static_compliance(0.4),
            0.4
        );
    }
}
