//! The full thin-film model as a value the driver integrates
//! ([`crate::model::Dynamics`]).

use super::{run, FullOptions};
use crate::error::Result;
use crate::model::{Dynamics, Integrated};
use crate::params::{InitialState, Params};
use crate::solve::{Run, Shape, SolveOptions};

/// The full model: the parameters and its own options (grid, wall law,
/// initial pressure, tolerances, snapshot times).
#[derive(Debug, Clone, PartialEq)]
pub struct FullModel {
    /// Control parameters.
    pub params: Params,
    /// Grid, wall and solver options.
    pub options: FullOptions,
}

impl Dynamics for FullModel {
    /// [`run`], with the trajectory's shape summary.
    fn integrate(&self, initial: InitialState, opts: &SolveOptions) -> Result<Integrated> {
        let fr = run(&self.params, initial, opts, &self.options)?;
        let shape = Shape::from_samples(&fr.trajectory.samples);
        Ok(Integrated {
            run: Run {
                trajectory: fr.trajectory,
                shape,
            },
            snapshots: fr.snapshots,
        })
    }
}
