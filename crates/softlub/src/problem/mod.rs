//! A run as a value: [`Problem`] (model, parameters, initial state, solver
//! options, sampling) and its one result type, [`Solution`].
//!
//! ```
//! use softlub::{Preset, Problem};
//! use softlub::solve::StopReason;
//!
//! // A preset is a problem; a run config file is a serialized problem.
//! let p = Problem::from_preset(Preset::Fig5Slow);
//! let same = Problem::from_toml(&p.to_toml())?;
//! assert_eq!(p, same);
//!
//! // One dispatch for every model; one result type.
//! let s = p.solve()?;
//! assert!(matches!(s.stop.reason, StopReason::Singularity { .. }));
//! assert_eq!(s.t.len(), s.delta.len());
//! assert_eq!(s.diagnostics[0].name, "m_z");
//!
//! let full = Problem::from_toml("preset = \"fig5-slow\"\nmodel = \"full\"\nt_end = 5.0")?;
//! let f = full.solve()?;
//! assert_eq!(f.diagnostics[0].name, "h_min");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod config;
mod predict;
mod solution;

pub use config::parse_toml;
pub use config::{alpha_from_degrees, RunConfig, DEFAULT_PRESET, DEFAULT_SAMPLES};
pub use predict::{PredictParams, PredictSummary};
pub use solution::{
    Column, FinalState, PredictionsSummary, Solution, StopSummary, Summary, WarningSummary,
};

use crate::closed_form::Predictions;
use crate::error::{Error, Result};
use crate::full::{FullModel, FullOptions, WallLaw};
use crate::geometry::{Coefficients, CYLINDER};
use crate::model::{Asymptotic, Dynamics, KelvinVoigtAsymptotic, OrderReduced, Rigid};
use crate::params::{InitialState, Params, Preset};
use crate::solve::{ModelKind, Run, SolveOptions};
use crate::units::{Conversion, PhysicalInput};
use serde::{Deserialize, Serialize};

/// One fully specified run: which model, its parameters, the initial state,
/// the solver options and the output sampling.
///
/// Build it from a preset ([`Problem::from_preset`]), from run-config keys
/// ([`RunConfig::resolve`], [`Problem::from_toml`]), or field by field. It
/// serializes as a [`RunConfig`] with every key explicit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(into = "RunConfig", try_from = "RunConfig")]
pub struct Problem {
    /// The preset it started from (provenance; reported in summaries).
    pub preset: Option<Preset>,
    /// Which model to integrate.
    pub model: ModelKind,
    /// Control parameters.
    pub params: Params,
    /// Initial state.
    pub initial: InitialState,
    /// Solver options and output sampling.
    pub opts: SolveOptions,
    /// Options of the full thin-film model (used when `model` is `Full`).
    /// Its `wall` is the wall of every model: any law for the full model, the
    /// Winkler, incompressible or Kelvin–Voigt law for the asymptotic one,
    /// Winkler only for the others.
    pub full: FullOptions,
    /// The SI inputs, when the problem came from a `[physical]` table.
    pub physical: Option<PhysicalInput>,
    /// Their conversion to the dimensionless parameters.
    pub conversion: Option<Conversion>,
}

impl Problem {
    /// The paper's case `preset`, with the model of its figure (the rigid wall
    /// for `fig4-rigid`, Eq. (tdirect) otherwise) and default options.
    pub fn from_preset(preset: Preset) -> Problem {
        let c = preset.case();
        Problem {
            preset: Some(preset),
            model: if preset == Preset::Fig4Rigid {
                ModelKind::Rigid
            } else {
                ModelKind::Asymptotic
            },
            params: c.params,
            initial: c.initial,
            opts: SolveOptions {
                t_end: c.t_end,
                ..SolveOptions::default()
            },
            full: FullOptions::default(),
            physical: None,
            conversion: None,
        }
    }

    /// A problem without provenance: `model` with `params` from `initial`,
    /// solver options `opts` and default full-model options.
    pub fn new(
        model: ModelKind,
        params: Params,
        initial: InitialState,
        opts: SolveOptions,
    ) -> Problem {
        Problem {
            preset: None,
            model,
            params,
            initial,
            opts,
            full: FullOptions::default(),
            physical: None,
            conversion: None,
        }
    }

    /// Parse run-config TOML (today's keys; unknown keys are errors).
    ///
    /// # Errors
    /// [`Error::Parse`] with line, column and key; then as [`RunConfig::resolve`].
    pub fn from_toml(text: &str) -> Result<Problem> {
        RunConfig::from_toml(text)?.resolve()
    }

    /// This problem as run-config TOML, every key explicit.
    pub fn to_toml(&self) -> String {
        self.to_config().to_toml()
    }

    /// The same problem with another model.
    pub fn with_model(&self, model: ModelKind) -> Problem {
        Problem {
            model,
            ..self.clone()
        }
    }

    /// Validate the options against each other and the initial state.
    ///
    /// # Errors
    /// As [`SolveOptions::validate`] and [`FullOptions::validate`];
    /// [`Error::InvalidParameter`] for `delta0` at or below the contact floor.
    pub fn validate(&self) -> Result<()> {
        self.opts.validate()?;
        if self.model == ModelKind::Full {
            self.full.validate(self.opts.t_end)?;
        }
        let wall = self.full.wall;
        let asymptotic = matches!(
            wall,
            WallLaw::Winkler | WallLaw::Incompressible | WallLaw::KelvinVoigt { .. }
        );
        let ok = match self.model {
            ModelKind::Full => true,
            ModelKind::Asymptotic => asymptotic,
            _ => wall == WallLaw::Winkler,
        };
        if !ok {
            let takes = if self.model == ModelKind::Asymptotic {
                "the Winkler, incompressible and Kelvin-Voigt walls"
            } else {
                "the Winkler wall only"
            };
            return Err(Error::Inconsistent(format!(
                "wall = {} needs model = full{} (the {} model has {takes})",
                wall.name(),
                if asymptotic { " or asymptotic" } else { "" },
                self.model.name()
            )));
        }
        let d0 = self.initial.state().delta;
        if d0 <= self.opts.contact_floor {
            return Err(Error::InvalidParameter {
                field: "delta0",
                value: d0,
                allowed: "above the contact floor",
            });
        }
        Ok(())
    }

    /// Every closed form of the paper at these parameters, Eq. (splan) at the
    /// initial sliding speed.
    ///
    /// On the incompressible layer they are that wall's analogues; on the
    /// Kelvin–Voigt wall the paper's, with the terminal state of
    /// [`KelvinVoigtAsymptotic::terminal_sliding`]; on the poroelastic wall
    /// the paper's.
    pub fn predictions(&self) -> Predictions {
        let mut pr = Predictions::on(
            self.wall_coefficients(),
            &self.params,
            self.initial.state().x_g_dot,
        );
        if let WallLaw::KelvinVoigt { tau } = self.full.wall {
            // the lag moves the terminal state at first order in tau
            let t = KelvinVoigtAsymptotic::new(self.params, tau).terminal_sliding();
            pr.u_inf = t.map(|t| t.0);
            pr.delta_inf = t.map(|t| t.1);
        }
        pr
    }

    /// The wall's coefficients of the asymptotic theory
    /// ([`Coefficients::on_wall`]), the paper's for a wall without one.
    pub fn wall_coefficients(&self) -> &'static Coefficients {
        Coefficients::on_wall(&self.full.wall).unwrap_or(&CYLINDER)
    }

    /// Integrate: the one dispatch for every model.
    ///
    /// # Errors
    /// Invalid options; an integrator failure away from every singular height.
    pub fn solve(&self) -> Result<Solution> {
        let (run, snapshots) = self.integrate()?;
        Ok(Solution::new(run, snapshots))
    }

    /// Integrate, returning the trajectory with its shape summary and (full
    /// model only) the pressure snapshots at `self.full.snapshot_times`.
    ///
    /// # Errors
    /// As [`Problem::solve`].
    pub fn integrate(&self) -> Result<(Run, Vec<crate::full::Snapshot>)> {
        self.validate()?;
        let done = self.dynamics().integrate(self.initial, &self.opts)?;
        Ok((done.run, done.snapshots))
    }

    /// The model of this problem as the driver's one trait: the ODE models
    /// and the full model (with this problem's grid, wall and tolerance
    /// options) alike.
    pub fn dynamics(&self) -> Box<dyn Dynamics> {
        let p = self.params;
        match self.model {
            ModelKind::Asymptotic => match self.full.wall {
                WallLaw::KelvinVoigt { tau } => Box::new(KelvinVoigtAsymptotic::new(p, tau)),
                _ => Box::new(Asymptotic::on(p, self.wall_coefficients())),
            },
            ModelKind::Rigid => Box::new(Rigid::new(p)),
            ModelKind::OrderReduced => Box::new(OrderReduced::new(p)),
            ModelKind::Full => Box::new(FullModel {
                params: p,
                options: self.full.clone(),
            }),
        }
    }
}

#[cfg(test)]
mod tests;
