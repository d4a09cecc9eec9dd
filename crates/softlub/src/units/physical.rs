//! SI inputs: the `[physical]` table of a run config, and its validated form.
//!
//! ## Reference
//! Salez & Mahadevan (2015), section II (cylinder, fluid, thin compressible
//! wall, Eq. (locel)) and section V (poroelastic wall).

use crate::error::{check, Error, Result};
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s^2: the default of [`PhysicalInput::g`].
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Poisson ratio above which the wall is flagged as nearly incompressible.
///
/// The thin *compressible* layer model (locel) needs `2 mu + lambda` to stay
/// finite; at `nu = 0.45` it is already 11 times the shear modulus, and the
/// incompressible thin-layer response (non-local, `~ h_s^3 p_xx / mu`) starts
/// to compete.
pub const NEARLY_INCOMPRESSIBLE_POISSON: f64 = 0.45;

/// How to choose the poroelastic limit (section V).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoroChoice {
    /// Pick from the ratio `tau / tau_p` (default).
    #[default]
    Auto,
    /// Force the drained limit, `kappa -> (1 - phi) kappa`.
    Drained,
    /// Force the undrained limit, `kappa -> beta (2 mu + lambda) kappa / phi`.
    Undrained,
}

/// SI description of an experiment, as typed by a user: the `[physical]`
/// table of a run config, or the flags of `softlub units`.
///
/// Every field is optional at this stage so that missing and conflicting
/// inputs can be reported by name; [`PhysicalInput::validate`] (or
/// [`crate::units::Conversion::new`]) checks them. Unknown keys are rejected
/// when deserializing.
///
/// # Example
/// ```
/// use softlub::units::{Conversion, PhysicalInput};
/// let input: PhysicalInput = toml::from_str(r#"
///     r = 0.01            # m
///     rho = 7850.0        # kg/m^3, steel
///     rho_fluid = 1260.0  # kg/m^3, glycerol
///     eta = 1.41          # Pa s
///     h_s = 1e-4          # m
///     young = 1e6         # Pa
///     poisson = 0.3
///     delta0 = 1e-4       # m
///     alpha_deg = 45.0
/// "#)?;
/// let conv = Conversion::new(&input)?;
/// assert!((conv.params().epsilon() - 0.01).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicalInput {
    /// Cylinder radius `r`, m. Required, `> 0`.
    pub r: Option<f64>,
    /// Cylinder density `rho`, kg/m^3. Required, `> rho_fluid`.
    pub rho: Option<f64>,
    /// Fluid density `rho_fluid`, kg/m^3. Required, `>= 0`.
    pub rho_fluid: Option<f64>,
    /// Fluid dynamic viscosity `eta`, Pa s. Required, `> 0`.
    pub eta: Option<f64>,
    /// Gravity `g`, m/s^2. Default [`STANDARD_GRAVITY`].
    pub g: Option<f64>,
    /// Soft layer thickness `h_s`, m. Required, `>= 0` (0 is a rigid wall).
    pub h_s: Option<f64>,
    /// Shear modulus `mu` (Lamé), Pa. Give with `lambda`, or give `young` and `poisson`.
    pub mu: Option<f64>,
    /// First Lamé coefficient `lambda`, Pa. Give with `mu`.
    pub lambda: Option<f64>,
    /// Young's modulus `E`, Pa. Give with `poisson`.
    pub young: Option<f64>,
    /// Poisson ratio `nu`, in `(-1, 0.5)`. Give with `young`.
    pub poisson: Option<f64>,
    /// Initial gap `delta_0`, m. Required, in `(0, r)`.
    pub delta0: Option<f64>,
    /// Incline angle, radians, in `[0, pi/2]`. Default 0; not with `alpha_deg`.
    pub alpha: Option<f64>,
    /// Incline angle, degrees, in `[0, 90]`. Not with `alpha`.
    pub alpha_deg: Option<f64>,
    /// Initial normal velocity `d delta / dt`, m/s (negative: approaching). Default 0.
    pub delta_dot0_si: Option<f64>,
    /// Initial tangential velocity `d x_G / dt`, m/s. Default 0.
    pub x_dot0_si: Option<f64>,
    /// Initial angular velocity `d theta / dt`, rad/s. Default 0.
    pub theta_dot0_si: Option<f64>,
    /// Poroelastic wall: fluid volume fraction `phi`, in `(0, 1)`.
    pub phi: Option<f64>,
    /// Poroelastic wall: compressibility `beta` of the solid matrix, 1/Pa (its
    /// bulk modulus is `1/beta`, assumed `>> mu`).
    pub beta: Option<f64>,
    /// Poroelastic wall: Darcy permeability `k`, m^2.
    pub permeability: Option<f64>,
    /// Poroelastic wall: which limit to use; default `auto` (from `tau / tau_p`).
    pub poro_regime: Option<PoroChoice>,
    /// Viscoelastic coating: relaxation time of the Kelvin–Voigt law, s (`> 0`).
    pub relaxation_time: Option<f64>,
}

/// The wall's elastic constants, resolved to Lamé form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Elasticity {
    /// Shear modulus `mu`, Pa.
    pub mu: f64,
    /// First Lamé coefficient `lambda`, Pa.
    pub lambda: f64,
}

impl Elasticity {
    /// From Lamé coefficients. Requires `mu > 0` and a positive bulk modulus
    /// `lambda + 2 mu / 3 > 0`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `mu` or `lambda`.
    pub fn from_lame(mu: f64, lambda: f64) -> Result<Self> {
        let mu = check("mu", mu, "(0, inf) Pa", |m| m > 0.0)?;
        let lambda = check(
            "lambda",
            lambda,
            "(-2 mu / 3, inf) Pa (positive bulk modulus)",
            |l| l + 2.0 * mu / 3.0 > 0.0,
        )?;
        Ok(Self { mu, lambda })
    }

    /// From Young's modulus and Poisson ratio:
    /// `mu = E / (2 (1 + nu))`, `lambda = E nu / ((1 + nu)(1 - 2 nu))`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for `young <= 0`, or `poisson` outside
    /// `(-1, 0.5)`: at `nu = 0.5` the oedometric modulus `2 mu + lambda` is
    /// infinite and the thin compressible wall (locel) does not deform at all.
    pub fn from_young_poisson(young: f64, poisson: f64) -> Result<Self> {
        let e = check("young", young, "(0, inf) Pa", |e| e > 0.0)?;
        let nu = check(
            "poisson",
            poisson,
            "(-1, 0.5): the thin compressible layer model needs a compressible wall",
            |n| n > -1.0 && n < 0.5,
        )?;
        let mu = e / (2.0 * (1.0 + nu));
        let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
        Self::from_lame(mu, lambda)
    }

    /// Oedometric (P-wave) modulus `2 mu + lambda`, Pa: the stiffness of a thin
    /// layer compressed without lateral strain, Eq. (locel).
    pub fn oedometric(&self) -> f64 {
        2.0 * self.mu + self.lambda
    }

    /// Poisson ratio `nu = lambda / (2 (lambda + mu))`.
    pub fn poisson(&self) -> f64 {
        self.lambda / (2.0 * (self.lambda + self.mu))
    }

    /// Young's modulus `E = mu (3 lambda + 2 mu) / (lambda + mu)`.
    pub fn young(&self) -> f64 {
        self.mu * (3.0 * self.lambda + 2.0 * self.mu) / (self.lambda + self.mu)
    }
}

/// Validated poroelastic wall parameters (section V).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Poroelastic {
    /// Fluid volume fraction `phi`, in `(0, 1)`.
    pub phi: f64,
    /// Matrix compressibility `beta`, 1/Pa.
    pub beta: f64,
    /// Darcy permeability `k`, m^2.
    pub permeability: f64,
    /// Requested limit.
    pub choice: PoroChoice,
}

/// A validated SI problem: every required input present, in range and
/// consistent. Build it with [`PhysicalInput::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Physical {
    /// Cylinder radius, m.
    pub r: f64,
    /// Cylinder density, kg/m^3.
    pub rho: f64,
    /// Fluid density, kg/m^3.
    pub rho_fluid: f64,
    /// Fluid viscosity, Pa s.
    pub eta: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// Soft layer thickness, m (0: rigid wall).
    pub h_s: f64,
    /// Wall elasticity; `None` only for a rigid wall (`h_s = 0`).
    pub elasticity: Option<Elasticity>,
    /// Initial gap, m.
    pub delta0: f64,
    /// Incline angle, rad.
    pub alpha: f64,
    /// Initial `d delta/dt`, m/s.
    pub delta_dot0: f64,
    /// Initial `d x_G/dt`, m/s.
    pub x_dot0: f64,
    /// Initial `d theta/dt`, rad/s.
    pub theta_dot0: f64,
    /// Poroelastic wall, if given.
    pub poro: Option<Poroelastic>,
    /// Relaxation time of a viscoelastic coating, s, if given.
    pub relaxation_time: Option<f64>,
}

impl Physical {
    /// Buoyant density `rho* = rho - rho_fluid > 0`, kg/m^3.
    pub fn rho_star(&self) -> f64 {
        self.rho - self.rho_fluid
    }
}

fn required(v: Option<f64>, field: &'static str, what: &'static str) -> Result<f64> {
    v.ok_or(Error::Missing { field, what })
}

fn given(pairs: &[(&'static str, bool)]) -> Vec<&'static str> {
    pairs.iter().filter(|(_, g)| *g).map(|(n, _)| *n).collect()
}

impl PhysicalInput {
    /// Overlay `other` on `self`, field by field, values in `other` winning
    /// (config file, then flags). Alternatives are replaced as a group: an
    /// angle in `other` (either unit) replaces both angle keys of `self`; an
    /// elasticity form in `other` (`mu`/`lambda` or `young`/`poisson`) drops
    /// the other form from `self`, so `--mu 1e5 --lambda 2e5` over a config with
    /// `young`/`poisson` is not an inconsistency.
    ///
    /// # Example
    /// ```
    /// use softlub::units::PhysicalInput;
    /// let file = PhysicalInput { young: Some(1e6), poisson: Some(0.3), alpha_deg: Some(30.0), ..Default::default() };
    /// let flags = PhysicalInput { mu: Some(4e5), lambda: Some(6e5), alpha: Some(0.1), ..Default::default() };
    /// let m = file.overlay(flags);
    /// assert_eq!((m.young, m.poisson, m.mu, m.alpha_deg, m.alpha), (None, None, Some(4e5), None, Some(0.1)));
    /// ```
    pub fn overlay(self, o: PhysicalInput) -> PhysicalInput {
        let angle = o.alpha.is_some() || o.alpha_deg.is_some();
        let lame = o.mu.is_some() || o.lambda.is_some();
        let eng = o.young.is_some() || o.poisson.is_some();
        let pick = |mine: Option<f64>, theirs: Option<f64>, drop: bool| {
            if drop {
                theirs
            } else {
                theirs.or(mine)
            }
        };
        PhysicalInput {
            r: o.r.or(self.r),
            rho: o.rho.or(self.rho),
            rho_fluid: o.rho_fluid.or(self.rho_fluid),
            eta: o.eta.or(self.eta),
            g: o.g.or(self.g),
            h_s: o.h_s.or(self.h_s),
            mu: pick(self.mu, o.mu, eng),
            lambda: pick(self.lambda, o.lambda, eng),
            young: pick(self.young, o.young, lame),
            poisson: pick(self.poisson, o.poisson, lame),
            delta0: o.delta0.or(self.delta0),
            alpha: pick(self.alpha, o.alpha, angle),
            alpha_deg: pick(self.alpha_deg, o.alpha_deg, angle),
            delta_dot0_si: o.delta_dot0_si.or(self.delta_dot0_si),
            x_dot0_si: o.x_dot0_si.or(self.x_dot0_si),
            theta_dot0_si: o.theta_dot0_si.or(self.theta_dot0_si),
            phi: o.phi.or(self.phi),
            beta: o.beta.or(self.beta),
            permeability: o.permeability.or(self.permeability),
            poro_regime: o.poro_regime.or(self.poro_regime),
            relaxation_time: o.relaxation_time.or(self.relaxation_time),
        }
    }

    /// Whether no field is set (e.g. no SI flag given on the command line).
    pub fn is_empty(&self) -> bool {
        *self == PhysicalInput::default()
    }

    /// Check every input and resolve defaults and alternatives.
    ///
    /// # Errors
    /// - [`Error::Missing`] for a required field not given (`r`, `rho`,
    ///   `rho_fluid`, `eta`, `h_s`, `delta0`, and the elasticity when `h_s > 0`);
    /// - [`Error::InvalidParameter`] naming the field, its value and the allowed
    ///   range (e.g. `r <= 0`, `poisson >= 0.5`);
    /// - [`Error::Inconsistent`] when the cylinder is not heavier than the
    ///   fluid, `delta0 >= r`, both elasticity forms or both angles are given,
    ///   an elasticity pair is incomplete, or the poroelastic inputs are
    ///   incomplete.
    pub fn validate(&self) -> Result<Physical> {
        let r = check(
            "r",
            required(self.r, "r", "cylinder radius, m")?,
            "(0, inf) m",
            |v| v > 0.0,
        )?;
        let rho = check(
            "rho",
            required(self.rho, "rho", "cylinder density, kg/m^3")?,
            "(0, inf) kg/m^3",
            |v| v > 0.0,
        )?;
        let rho_fluid = check(
            "rho_fluid",
            required(self.rho_fluid, "rho_fluid", "fluid density, kg/m^3")?,
            "[0, inf) kg/m^3",
            |v| v >= 0.0,
        )?;
        if rho_fluid >= rho {
            return Err(Error::Inconsistent(format!(
                "rho_fluid = {rho_fluid} kg/m^3 >= rho = {rho} kg/m^3: the cylinder must be \
                 heavier than the fluid (buoyant density rho - rho_fluid > 0)"
            )));
        }
        let eta = check(
            "eta",
            required(self.eta, "eta", "fluid viscosity, Pa s")?,
            "(0, inf) Pa s",
            |v| v > 0.0,
        )?;
        let g = check(
            "g",
            self.g.unwrap_or(STANDARD_GRAVITY),
            "(0, inf) m/s^2",
            |v| v > 0.0,
        )?;
        let h_s = check(
            "h_s",
            required(
                self.h_s,
                "h_s",
                "soft layer thickness, m (0 for a rigid wall)",
            )?,
            "[0, inf) m",
            |v| v >= 0.0,
        )?;
        let delta0 = check(
            "delta0",
            required(self.delta0, "delta0", "initial gap, m")?,
            "(0, r) m",
            |v| v > 0.0,
        )?;
        if delta0 >= r {
            return Err(Error::Inconsistent(format!(
                "delta0 = {delta0} m >= r = {r} m: the initial gap must be smaller than the \
                 radius (epsilon = delta0 / r < 1)"
            )));
        }

        let elasticity = self.elasticity(h_s)?;

        let alpha = match (self.alpha, self.alpha_deg) {
            (Some(_), Some(_)) => {
                return Err(Error::Inconsistent(
                    "both alpha and alpha_deg given: give the incline angle once".into(),
                ))
            }
            (Some(a), None) => check("alpha", a, "[0, pi/2] rad", |a| {
                (0.0..=std::f64::consts::FRAC_PI_2).contains(&a)
            })?,
            (None, Some(d)) => check("alpha_deg", d, "[0, 90] degrees", |d| {
                (0.0..=90.0).contains(&d)
            })?
            .to_radians()
            .min(std::f64::consts::FRAC_PI_2),
            (None, None) => 0.0,
        };

        let vel = |v: Option<f64>, field: &'static str, unit: &'static str| {
            check(field, v.unwrap_or(0.0), unit, |_| true)
        };
        let delta_dot0 = vel(self.delta_dot0_si, "delta_dot0_si", "finite, m/s")?;
        let x_dot0 = vel(self.x_dot0_si, "x_dot0_si", "finite, m/s")?;
        let theta_dot0 = vel(self.theta_dot0_si, "theta_dot0_si", "finite, rad/s")?;

        let poro = self.poroelastic(h_s)?;

        Ok(Physical {
            r,
            rho,
            rho_fluid,
            eta,
            g,
            h_s,
            elasticity,
            delta0,
            alpha,
            delta_dot0,
            x_dot0,
            theta_dot0,
            poro,
            relaxation_time: match self.relaxation_time {
                Some(t) => Some(check("relaxation_time", t, "(0, inf) s", |t| t > 0.0)?),
                None => None,
            },
        })
    }

    fn elasticity(&self, h_s: f64) -> Result<Option<Elasticity>> {
        let lame = given(&[("mu", self.mu.is_some()), ("lambda", self.lambda.is_some())]);
        let eng = given(&[
            ("young", self.young.is_some()),
            ("poisson", self.poisson.is_some()),
        ]);
        if !lame.is_empty() && !eng.is_empty() {
            return Err(Error::Inconsistent(format!(
                "both {} (Lamé) and {} (engineering) given: give the wall's elasticity as mu \
                 and lambda, or as young and poisson, not both",
                lame.join(" and "),
                eng.join(" and ")
            )));
        }
        match (self.mu, self.lambda, self.young, self.poisson) {
            (Some(mu), Some(lambda), None, None) => Elasticity::from_lame(mu, lambda).map(Some),
            (None, None, Some(e), Some(nu)) => Elasticity::from_young_poisson(e, nu).map(Some),
            (Some(_), None, _, _) => Err(Error::Inconsistent(
                "mu given without lambda: the wall's elasticity needs both Lamé coefficients"
                    .into(),
            )),
            (None, Some(_), _, _) => Err(Error::Inconsistent(
                "lambda given without mu: the wall's elasticity needs both Lamé coefficients"
                    .into(),
            )),
            (_, _, Some(_), None) => Err(Error::Inconsistent(
                "young given without poisson: the wall's elasticity needs both".into(),
            )),
            (_, _, None, Some(_)) => Err(Error::Inconsistent(
                "poisson given without young: the wall's elasticity needs both".into(),
            )),
            _ if h_s == 0.0 => Ok(None),
            _ => Err(Error::Missing {
                field: "elasticity",
                what: "the wall's elastic constants, give mu and lambda, or young and poisson, \
                       in Pa (or h_s = 0 for a rigid wall)",
            }),
        }
    }

    fn poroelastic(&self, h_s: f64) -> Result<Option<Poroelastic>> {
        let fields = [
            ("phi", self.phi.is_some()),
            ("beta", self.beta.is_some()),
            ("permeability", self.permeability.is_some()),
        ];
        let present = given(&fields);
        if present.is_empty() {
            if let Some(choice) = self.poro_regime {
                if choice != PoroChoice::Auto {
                    return Err(Error::Inconsistent(
                        "poro_regime given without a poroelastic wall (phi, beta, permeability)"
                            .into(),
                    ));
                }
            }
            return Ok(None);
        }
        let missing: Vec<&str> = fields.iter().filter(|(_, g)| !g).map(|(n, _)| *n).collect();
        if !missing.is_empty() {
            return Err(Error::Inconsistent(format!(
                "poroelastic wall incomplete: {} given but {} missing (a poroelastic wall needs \
                 phi, beta and permeability)",
                present.join(", "),
                missing.join(", ")
            )));
        }
        if h_s == 0.0 {
            return Err(Error::Inconsistent(
                "poroelastic wall with h_s = 0: a rigid wall cannot be poroelastic".into(),
            ));
        }
        let phi = check("phi", self.phi.unwrap_or_default(), "(0, 1)", |p| {
            p > 0.0 && p < 1.0
        })?;
        let beta = check(
            "beta",
            self.beta.unwrap_or_default(),
            "(0, inf) 1/Pa",
            |b| b > 0.0,
        )?;
        let permeability = check(
            "permeability",
            self.permeability.unwrap_or_default(),
            "(0, inf) m^2",
            |k| k > 0.0,
        )?;
        Ok(Some(Poroelastic {
            phi,
            beta,
            permeability,
            choice: self.poro_regime.unwrap_or_default(),
        }))
    }
}
