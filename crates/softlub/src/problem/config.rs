//! The run-config keys: what a TOML file, a JSON request body, Python keyword
//! arguments and command-line flags all set.
//!
//! Every key is optional: a preset (or the default, Fig. 7) gives the rest.
//! [`RunConfig::resolve`] validates them into a [`Problem`]; a [`Problem`]
//! written back ([`Problem::to_config`]) names every key explicitly, so that
//! a run config file *is* a serialized problem.

use super::Problem;
use crate::error::{Error, Result};
use crate::full::{FullOptions, InitialPressure, WallLaw};
use crate::params::{InitialState, Params, Preset, State};
use crate::solve::{Method, ModelKind, Output, SolveOptions};
use crate::units::{Conversion, PhysicalInput};
use serde::{Deserialize, Serialize};

/// Default case when no preset is given: the Fig. 7 parameters.
pub const DEFAULT_PRESET: Preset = Preset::Fig7;

/// Default number of equally spaced output samples.
pub const DEFAULT_SAMPLES: usize = 1001;

/// The keys of a run config (TOML file, JSON body, Python keywords); unknown
/// keys are an error. Angles: `alpha` in radians or `alpha_deg` in degrees,
/// not both.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Preset name (`fig2`, `fig3`, `fig3-nospin`, `fig4`, `fig4-rigid`,
    /// `fig5-slow`, `fig5-fast`, `fig6`, `fig7`); default `fig7`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Incline angle in radians, `[0, pi/2]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Incline angle in degrees, `[0, 90]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha_deg: Option<f64>,
    /// Damping ratio `xi > 0` (section II).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xi: Option<f64>,
    /// Wall compliance `kappa >= 0` (section II).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kappa: Option<f64>,
    /// Lubrication parameter `epsilon = delta_0 / r`, `(0, 1)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub epsilon: Option<f64>,
    /// Initial gap `Delta(0) > 0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta0: Option<f64>,
    /// Initial normal velocity `Delta'(0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta_dot0: Option<f64>,
    /// Initial tangential position `X_G(0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_g0: Option<f64>,
    /// Initial tangential velocity `X_G'(0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x_dot0: Option<f64>,
    /// Initial angle `Theta(0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta0: Option<f64>,
    /// Initial spin `Theta'(0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta_dot0: Option<f64>,
    /// End time `T_end > 0`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_end: Option<f64>,
    /// Relative tolerance, `[1e-14, 1)`; default 1e-10.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Absolute tolerance `> 0`; default 1e-12.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Contact floor for `Delta`, `>= 0`; default 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_floor: Option<f64>,
    /// Number of equally spaced output samples, `>= 2`; default 1001.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Output times instead of equally spaced samples (increasing, within
    /// `[0, t_end]`); not together with `samples`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub times: Option<Vec<f64>>,
    /// Model: `asymptotic` (default), `rigid`, `order-reduced`, `full`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelKind>,
    /// Integrator of the ODE models: `auto` (default), `dop853`, `radau5`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub method: Option<Method>,
    /// Full model: grid nodes; default [`crate::full::DEFAULT_N_GRID`] (201).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n_grid: Option<usize>,
    /// Full model: domain half-width `L` in `s = X - X_G`; default
    /// [`crate::full::DEFAULT_HALF_WIDTH`] (20).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub half_width: Option<f64>,
    /// Full model: initial pressure, `zero` (default) or `quasi-static`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_pressure: Option<InitialPressure>,
    /// Full model: relative tolerance of its integrator, `[1e-13, 1e-2]`;
    /// default `max(rtol, 1e-4)` ([`crate::full::DEFAULT_RTOL_FLOOR`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub full_rtol: Option<f64>,
    /// Full model: wall law, `winkler` (default), `incompressible`,
    /// `kelvin-voigt`, `poroelastic`, `layer` (see `docs/wall-laws.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<String>,
    /// Kelvin–Voigt wall: relaxation time `tau` (paper's time unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau: Option<f64>,
    /// Poroelastic wall: relaxation time `tau_p` (paper's time unit).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau_p: Option<f64>,
    /// Poroelastic wall: fluid volume fraction `phi`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub phi: Option<f64>,
    /// Poroelastic wall: `beta_m = beta (2 mu + lambda)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beta_m: Option<f64>,
    /// Bonded layer: thickness `T` in contact lengths `sqrt(2 r delta_0)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    /// Bonded layer: Poisson ratio `nu`, `[0, 0.5)`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub poisson: Option<f64>,
    /// SI inputs: replace the dimensionless parameters and initial state
    /// (see `docs/units.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physical: Option<PhysicalInput>,
}

/// Parse TOML text into `T`, with line, column and key path in the error
/// ([`crate::input::from_toml`]).
pub fn parse_toml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T> {
    crate::input::from_toml(text)
}

impl RunConfig {
    /// Parse TOML text (unknown keys are errors).
    ///
    /// # Errors
    /// [`Error::Parse`] with the line, column and key of the problem.
    pub fn from_toml(text: &str) -> Result<RunConfig> {
        parse_toml(text)
    }

    /// This config as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Overlay `o` on `self` (values in `o` win). An angle given in `o` (in
    /// either unit) replaces both angle keys of `self`.
    pub fn overlay(self, o: RunConfig) -> RunConfig {
        let angle_given = o.alpha.is_some() || o.alpha_deg.is_some();
        let output_given = o.samples.is_some() || o.times.is_some();
        RunConfig {
            preset: o.preset.or(self.preset),
            alpha: if angle_given { o.alpha } else { self.alpha },
            alpha_deg: if angle_given {
                o.alpha_deg
            } else {
                self.alpha_deg
            },
            xi: o.xi.or(self.xi),
            kappa: o.kappa.or(self.kappa),
            epsilon: o.epsilon.or(self.epsilon),
            delta0: o.delta0.or(self.delta0),
            delta_dot0: o.delta_dot0.or(self.delta_dot0),
            x_g0: o.x_g0.or(self.x_g0),
            x_dot0: o.x_dot0.or(self.x_dot0),
            theta0: o.theta0.or(self.theta0),
            theta_dot0: o.theta_dot0.or(self.theta_dot0),
            t_end: o.t_end.or(self.t_end),
            rtol: o.rtol.or(self.rtol),
            atol: o.atol.or(self.atol),
            contact_floor: o.contact_floor.or(self.contact_floor),
            samples: if output_given {
                o.samples
            } else {
                self.samples
            },
            times: if output_given { o.times } else { self.times },
            model: o.model.or(self.model),
            method: o.method.or(self.method),
            n_grid: o.n_grid.or(self.n_grid),
            half_width: o.half_width.or(self.half_width),
            initial_pressure: o.initial_pressure.or(self.initial_pressure),
            full_rtol: o.full_rtol.or(self.full_rtol),
            wall: o.wall.or(self.wall),
            tau: o.tau.or(self.tau),
            tau_p: o.tau_p.or(self.tau_p),
            phi: o.phi.or(self.phi),
            beta_m: o.beta_m.or(self.beta_m),
            thickness: o.thickness.or(self.thickness),
            poisson: o.poisson.or(self.poisson),
            physical: match (self.physical, o.physical) {
                (Some(a), Some(b)) => Some(a.overlay(b)),
                (a, b) => b.or(a),
            },
        }
    }

    /// The preset named by `preset`, if any.
    ///
    /// # Errors
    /// [`Error::UnknownChoice`] for a name that is not a preset.
    pub fn preset(&self) -> Result<Option<Preset>> {
        self.preset
            .as_deref()
            .map(|name| {
                Preset::from_name(name).ok_or_else(|| Error::UnknownChoice {
                    field: "preset",
                    value: name.to_string(),
                    allowed: Preset::ALL.map(|p| p.name()).join(", "),
                })
            })
            .transpose()
    }

    /// Resolve into a validated [`Problem`]: the preset (or Fig. 7), then the
    /// `[physical]` table, then the keys.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the key for a value out of range,
    /// [`Error::UnknownChoice`] for an unknown preset, [`Error::Inconsistent`]
    /// for keys that contradict each other (`alpha` with `alpha_deg`,
    /// `samples` with `times`, a dimensionless key beside `[physical]`), and
    /// the errors of [`Conversion::new`].
    pub fn resolve(&self) -> Result<Problem> {
        let preset = self.preset()?;
        let conversion = match &self.physical {
            Some(ph) => {
                let dimensionless = [
                    ("alpha", self.alpha.is_some()),
                    ("alpha_deg", self.alpha_deg.is_some()),
                    ("xi", self.xi.is_some()),
                    ("kappa", self.kappa.is_some()),
                    ("epsilon", self.epsilon.is_some()),
                    ("delta0", self.delta0.is_some()),
                    ("delta_dot0", self.delta_dot0.is_some()),
                    ("x_dot0", self.x_dot0.is_some()),
                    ("theta_dot0", self.theta_dot0.is_some()),
                ];
                if let Some((k, _)) = dimensionless.iter().find(|(_, set)| *set) {
                    return Err(Error::Inconsistent(format!(
                        "{k} is given both by the [physical] table and directly: \
                         set it in SI units inside [physical], or drop the [physical] table"
                    )));
                }
                Some(Conversion::new(ph)?)
            }
            None => None,
        };
        let base = preset.unwrap_or(DEFAULT_PRESET).case();
        let bp = base.params;
        let alpha = match (self.alpha, self.alpha_deg) {
            (Some(_), Some(_)) => {
                return Err(Error::Inconsistent(
                    "give either alpha (radians) or alpha_deg (degrees), not both".into(),
                ))
            }
            (Some(a), None) => a,
            (None, Some(d)) => alpha_from_degrees(d)?,
            (None, None) => bp.alpha(),
        };
        let model = match (self.model, preset) {
            (Some(m), _) => m,
            (None, Some(Preset::Fig4Rigid)) => ModelKind::Rigid,
            (None, _) => ModelKind::Asymptotic,
        };
        let mut params = match &conversion {
            Some(c) => c.params(),
            None => Params::new(
                alpha,
                self.xi.unwrap_or(bp.xi()),
                self.kappa.unwrap_or(bp.kappa()),
                self.epsilon.unwrap_or(bp.epsilon()),
            )?,
        };
        let s0 = match &conversion {
            Some(c) => c.initial().state(),
            None => base.initial.state(),
        };
        let initial = InitialState::new(State {
            delta: self.delta0.unwrap_or(s0.delta),
            x_g: self.x_g0.unwrap_or(s0.x_g),
            theta: self.theta0.unwrap_or(s0.theta),
            delta_dot: self.delta_dot0.unwrap_or(s0.delta_dot),
            x_g_dot: self.x_dot0.unwrap_or(s0.x_g_dot),
            theta_dot: self.theta_dot0.unwrap_or(s0.theta_dot),
        })?;
        let d = SolveOptions::default();
        let output = match (&self.times, self.samples) {
            (Some(_), Some(_)) => {
                return Err(Error::Inconsistent(
                    "give either samples (equally spaced) or times (a list), not both".into(),
                ))
            }
            (Some(ts), None) => Output::Times(ts.clone()),
            (None, n) => Output::Uniform(n.unwrap_or(DEFAULT_SAMPLES)),
        };
        let opts = SolveOptions {
            t_end: self.t_end.unwrap_or(base.t_end),
            rtol: self.rtol.unwrap_or(d.rtol),
            atol: self.atol.unwrap_or(d.atol),
            contact_floor: self.contact_floor.unwrap_or(d.contact_floor),
            method: self.method.unwrap_or_default(),
            output,
            ..d
        };
        let mut wall = WallLaw::from_keys(
            self.wall.as_deref(),
            self.tau,
            self.tau_p,
            self.phi,
            self.beta_m,
            self.thickness,
            self.poisson,
        )?;
        if let Some(wl) = conversion.as_ref().and_then(|c| c.wall_laws()) {
            // the coating's own compliance for the chosen law and its relaxation time
            if wall == WallLaw::Incompressible {
                params = params.with_kappa(wl.kappa_incompressible)?;
            }
            if let (WallLaw::KelvinVoigt { .. }, Some(tau), None) = (wall, wl.tau, self.tau) {
                wall = WallLaw::KelvinVoigt { tau };
            }
            if let WallLaw::Layer { thickness, poisson } = wall {
                // the coating's own thickness and Poisson ratio, unless given
                wall = WallLaw::Layer {
                    thickness: self.thickness.map_or(wl.thickness, |_| thickness),
                    poisson: self.poisson.map_or(wl.poisson, |_| poisson),
                };
                wall.validate()?;
            }
        }
        if let Some(r) = self.full_rtol {
            // named by its config key (FullOptions calls it rtol)
            crate::error::check("full_rtol", r, "[1e-13, 1e-2]", |r| {
                (1e-13..=1e-2).contains(&r)
            })?;
        }
        let fd = FullOptions::default();
        let full = FullOptions {
            n_grid: self.n_grid.unwrap_or(fd.n_grid),
            half_width: self.half_width.unwrap_or(fd.half_width),
            initial_pressure: self.initial_pressure.unwrap_or_default(),
            rtol: self.full_rtol.or(fd.rtol),
            wall,
            ..fd
        };
        let problem = Problem {
            preset,
            model,
            params,
            initial,
            opts,
            full,
            physical: self.physical.clone(),
            conversion,
        };
        problem.validate()?;
        Ok(problem)
    }
}

/// `alpha_deg` in degrees to radians, validated.
///
/// # Errors
/// [`Error::InvalidParameter`] for `alpha_deg` outside `[0, 90]`.
pub fn alpha_from_degrees(d: f64) -> Result<f64> {
    crate::error::check("alpha_deg", d, "[0, 90] degrees", |d| {
        (0.0..=90.0).contains(&d)
    })?;
    Ok(d.to_radians().min(std::f64::consts::FRAC_PI_2))
}

impl Problem {
    /// Every key explicit (alpha in radians, exact), so that
    /// `RunConfig::resolve(&p.to_config()) == p`. A problem made from a
    /// `[physical]` table keeps its table and its non-dimensional options.
    pub fn to_config(&self) -> RunConfig {
        let s = self.initial.state();
        let (samples, times) = match &self.opts.output {
            Output::Uniform(n) => (Some(*n), None),
            Output::Times(ts) => (None, Some(ts.clone())),
            Output::EndsOnly => (None, None),
        };
        let dimensionless = self.physical.is_none();
        let some = |x: f64| dimensionless.then_some(x);
        RunConfig {
            preset: self.preset.map(|p| p.name().to_string()),
            alpha: some(self.params.alpha()),
            alpha_deg: None,
            xi: some(self.params.xi()),
            kappa: some(self.params.kappa()),
            epsilon: some(self.params.epsilon()),
            delta0: some(s.delta),
            delta_dot0: some(s.delta_dot),
            x_g0: Some(s.x_g),
            x_dot0: some(s.x_g_dot),
            theta0: Some(s.theta),
            theta_dot0: some(s.theta_dot),
            t_end: Some(self.opts.t_end),
            rtol: Some(self.opts.rtol),
            atol: Some(self.opts.atol),
            contact_floor: Some(self.opts.contact_floor),
            samples,
            times,
            model: Some(self.model),
            method: Some(self.opts.method),
            n_grid: Some(self.full.n_grid),
            half_width: Some(self.full.half_width),
            initial_pressure: Some(self.full.initial_pressure),
            full_rtol: self.full.rtol,
            wall: (self.full.wall != WallLaw::Winkler).then(|| self.full.wall.name().to_string()),
            tau: match self.full.wall {
                WallLaw::KelvinVoigt { tau } => Some(tau),
                _ => None,
            },
            tau_p: match self.full.wall {
                WallLaw::Poroelastic { tau_p, .. } => Some(tau_p),
                _ => None,
            },
            phi: match self.full.wall {
                WallLaw::Poroelastic { phi, .. } => Some(phi),
                _ => None,
            },
            beta_m: match self.full.wall {
                WallLaw::Poroelastic { beta_m, .. } => Some(beta_m),
                _ => None,
            },
            thickness: match self.full.wall {
                WallLaw::Layer { thickness, .. } => Some(thickness),
                _ => None,
            },
            poisson: match self.full.wall {
                WallLaw::Layer { poisson, .. } => Some(poisson),
                _ => None,
            },
            physical: self.physical.clone(),
        }
    }
}

impl TryFrom<RunConfig> for Problem {
    type Error = Error;
    fn try_from(c: RunConfig) -> Result<Problem> {
        c.resolve()
    }
}

impl From<Problem> for RunConfig {
    fn from(p: Problem) -> RunConfig {
        p.to_config()
    }
}
