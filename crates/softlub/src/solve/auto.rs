//! Automatic choice of the integrator: DOP853 while the problem is not stiff,
//! RADAU5 from the moment it becomes stiff.
//!
//! Stiffness is detected with Hairer's test for DOP853: the quotient
//! `h |lambda| ~ h ||f(y_new) - k_12|| / ||y_new - Y_12||` of the two last
//! stages (both at `c = 1`) estimates how far the step sits along the
//! dominant eigenvalue; above 6.1 the step is limited by the stability region,
//! not by accuracy. After 15 such accepted steps (a run of 6 non-stiff steps
//! resets the count) the problem is declared stiff and the integration goes on
//! with RADAU5 from the current state.
//!
//! The switch is made at the *start* of the next step, so that the dense
//! output of the step just taken (used by the driver for samples and events)
//! is still the one of the method that took it: sampling and event location
//! stay exact across the switch.
//!
//! ## Reference
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd
//! ed., section IV.2 (automatic stiffness detection) and the code DOP853.

use super::dop853::{Counters, Dop853, OdeRhs};
use super::options::Method;
use super::radau5::Radau5;
use super::stepper::Stepper;
use crate::error::Result;

/// Stability boundary of DOP853 along the negative real axis (Hairer).
pub const STIFF_H_LAMBDA: f64 = 6.1;
/// Number of stiff-looking accepted steps that triggers the switch.
pub const STIFF_STEPS: usize = 15;
/// Consecutive non-stiff steps that reset the stiff count.
const NONSTIFF_RESET: usize = 6;

#[derive(Debug, Clone)]
enum Inner<const N: usize> {
    Dop(Dop853<N>),
    Radau(Box<Radau5<N>>),
}

/// An integrator chosen by [`Method`], switching from DOP853 to RADAU5 under
/// [`Method::Auto`] when the problem turns stiff.
#[derive(Debug, Clone)]
pub struct AutoStepper<const N: usize> {
    method: Method,
    inner: Inner<N>,
    rtol: f64,
    atol: f64,
    /// Counters of the retired DOP853 after a switch.
    retired: Counters,
    stiff: usize,
    nonstiff: usize,
    switch_pending: bool,
    switched_at: Option<f64>,
}

impl<const N: usize> AutoStepper<N> {
    /// Start at `(t0, y0)` with `method` and tolerances `rtol`, `atol`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] when `y0` is outside the model's domain.
    pub fn new(
        method: Method,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t0: f64,
        y0: [f64; N],
        rtol: f64,
        atol: f64,
    ) -> Result<Self> {
        let inner = match method {
            Method::Radau5 => Inner::Radau(Box::new(Radau5::new(rhs, t0, y0, rtol, atol)?)),
            Method::Dop853 | Method::Auto => Inner::Dop(Dop853::new(rhs, t0, y0, rtol, atol)?),
        };
        Ok(Self {
            method,
            inner,
            rtol,
            atol,
            retired: Counters::default(),
            stiff: 0,
            nonstiff: 0,
            switch_pending: false,
            switched_at: None,
        })
    }

    /// Time at which [`Method::Auto`] switched to RADAU5, if it did.
    pub fn switched_at(&self) -> Option<f64> {
        self.switched_at
    }

    /// Whether RADAU5 is the current integrator.
    pub fn is_implicit(&self) -> bool {
        matches!(self.inner, Inner::Radau(_))
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        match &self.inner {
            Inner::Dop(d) => d.t(),
            Inner::Radau(r) => r.t(),
        }
    }
    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        match &self.inner {
            Inner::Dop(d) => d.y(),
            Inner::Radau(r) => r.y(),
        }
    }
    /// Start of the last accepted step.
    pub fn t_old(&self) -> f64 {
        match &self.inner {
            Inner::Dop(d) => d.t_old(),
            Inner::Radau(r) => r.t_old(),
        }
    }
    /// Counters of both integrators together.
    pub fn counters(&self) -> Counters {
        self.retired
            + match &self.inner {
                Inner::Dop(d) => d.counters,
                Inner::Radau(r) => r.counters,
            }
    }

    /// Take one accepted step, never beyond `t_bound` nor longer than `h_max`.
    ///
    /// # Errors
    /// [`crate::Error::StepSizeTooSmall`] when the step falls below round-off.
    pub fn step(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t_bound: f64,
        h_max: f64,
    ) -> Result<()> {
        if self.switch_pending {
            self.switch_pending = false;
            if let Inner::Dop(d) = &self.inner {
                let r =
                    Radau5::new(rhs, d.t(), *d.y(), self.rtol, self.atol)?.with_initial_step(d.h());
                self.retired = d.counters;
                self.switched_at = Some(d.t());
                self.inner = Inner::Radau(Box::new(r));
            }
        }
        match &mut self.inner {
            Inner::Dop(d) => {
                d.step(rhs, t_bound, h_max)?;
                if self.method == Method::Auto {
                    if d.h_lambda() > STIFF_H_LAMBDA {
                        self.nonstiff = 0;
                        self.stiff += 1;
                        if self.stiff >= STIFF_STEPS {
                            self.switch_pending = true;
                        }
                    } else {
                        self.nonstiff += 1;
                        if self.nonstiff >= NONSTIFF_RESET {
                            self.stiff = 0;
                        }
                    }
                }
                Ok(())
            }
            Inner::Radau(r) => r.step(rhs, t_bound, h_max),
        }
    }

    /// Make the dense output of the last accepted step available.
    pub fn prepare_dense(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized)) -> bool {
        match &mut self.inner {
            Inner::Dop(d) => d.prepare_dense(rhs),
            Inner::Radau(r) => r.prepare_dense(rhs),
        }
    }

    /// Dense output at `t` in `[t_old, t]` of the last accepted step.
    pub fn interpolate(&self, t: f64) -> [f64; N] {
        match &self.inner {
            Inner::Dop(d) => d.interpolate(t),
            Inner::Radau(r) => r.interpolate(t),
        }
    }
}

impl<const N: usize> Stepper<N> for AutoStepper<N> {
    fn t(&self) -> f64 {
        Self::t(self)
    }
    fn y(&self) -> &[f64; N] {
        Self::y(self)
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
        Self::counters(self)
    }
}
