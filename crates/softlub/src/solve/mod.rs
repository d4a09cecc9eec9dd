//! Integrators and the run driver.
//!
//! A problem ([`crate::model`]) is a value; the integrator ([`dop853`]) is a
//! separate thing; the driver ([`run`]) runs the loop, samples the output,
//! watches the events and returns a [`Trajectory`] whose [`Stop`] says why it
//! ended.

pub mod options;
pub mod outcome;

pub use options::{Method, Output, SolveOptions};
pub use outcome::{
    Block, Diagnostics, ModelKind, Sample, SingularKind, Stats, Stop, StopReason, Trajectory,
    Warning,
};

pub mod auto;
pub mod batch;
pub mod cancel;
pub mod dop853;
mod dop853_stages;
mod dop853_tableau;
mod lanes;
pub mod radau5;
mod run;
pub mod stepper;

pub use run::{run, Run, Shape, DEFLECTION_WARN, LAG_WARN};

#[cfg(test)]
mod test_models;
#[cfg(test)]
mod tests;
