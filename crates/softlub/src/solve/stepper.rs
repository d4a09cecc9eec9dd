//! The contract every one-step integrator of softlub fulfils, so that the run
//! driver can use an explicit method (DOP853) or a stiff one interchangeably.

use super::dop853::{Counters, OdeRhs};
use crate::error::Result;

/// A one-step integrator with dense output on a fixed-size state.
pub trait Stepper<const N: usize> {
    /// Current time.
    fn t(&self) -> f64;
    /// Current state.
    fn y(&self) -> &[f64; N];
    /// Derivative `f(t, y)` at the current state.
    fn f(&self) -> &[f64; N];
    /// Start of the last accepted step.
    fn t_old(&self) -> f64;
    /// Take one accepted step, never beyond `t_bound` nor longer than `h_max`.
    ///
    /// # Errors
    /// [`crate::Error::StepSizeTooSmall`] when the step falls below round-off.
    fn step(&mut self, rhs: &mut dyn OdeRhs<N>, t_bound: f64, h_max: f64) -> Result<()>;
    /// Make the dense output of the last accepted step available.
    fn prepare_dense(&mut self, rhs: &mut dyn OdeRhs<N>) -> bool;
    /// Dense output at `t` in `[t_old, t]` (after [`Stepper::prepare_dense`]).
    fn interpolate(&self, t: f64) -> [f64; N];
    /// Counters so far.
    fn counters(&self) -> Counters;
}

/// Implement [`Stepper`] by forwarding to the integrator's inherent methods
/// of the same names (its `counters` field holds the counters).
macro_rules! forward_stepper {
    ($ty:ty) => {
        impl<const N: usize> Stepper<N> for $ty {
            fn t(&self) -> f64 {
                Self::t(self)
            }
            fn y(&self) -> &[f64; N] {
                Self::y(self)
            }
            fn f(&self) -> &[f64; N] {
                Self::f(self)
            }
            fn t_old(&self) -> f64 {
                Self::t_old(self)
            }
            fn step(&mut self, rhs: &mut dyn OdeRhs<N>, t_bound: f64, h_max: f64) -> Result<()> {
                Self::step(self, rhs, t_bound, h_max)
            }
            fn prepare_dense(&mut self, rhs: &mut dyn OdeRhs<N>) -> bool {
                Self::prepare_dense(self, rhs)
            }
            fn interpolate(&self, t: f64) -> [f64; N] {
                Self::interpolate(self, t)
            }
            fn counters(&self) -> Counters {
                self.counters
            }
        }
    };
}

forward_stepper!(super::dop853::Dop853<N>);
forward_stepper!(super::radau5::Radau5<N>);
