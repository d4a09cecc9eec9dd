//! Automatic choice of the integrator: DOP853 while the problem is not stiff,
//! RADAU5 from the moment it becomes stiff or RADAU5 is measured to be cheaper.
//!
//! Stiffness is detected with Hairer's test for DOP853: the quotient
//! `h |lambda| ~ h ||f(y_new) - k_12|| / ||y_new - Y_12||` of the two last
//! stages (both at `c = 1`) estimates how far the step sits along the
//! dominant eigenvalue. DOP853's stability boundary on the negative real axis
//! is near 6.1 (Hairer's threshold); here the switch threshold is
//! [`STIFF_H_LAMBDA`] = 4: on softlub's stiff runs the estimate, rough for a
//! nonlinear 6-d system, plateaus at 5-6.4 for thousands of stability-limited
//! steps before crossing 6.1 often enough, and wherever it stays above 4
//! RADAU5 is measured to be the cheaper method at the default tolerances (on
//! the presets and on a 300-case random sweep of all three models, 4 instead
//! of 6.1 saves 47 % of the right-hand-side evaluations on the rigid model,
//! 42 % on the order-reduced one, 9 % on the asymptotic one, with the same
//! stops). After 15 such accepted steps (a run of 6 steps below resets the
//! count) the problem is declared stiff and the integration goes on with
//! RADAU5 from the current state; it does not switch back.
//!
//! **Trials of RADAU5.** Well inside DOP853's stability region the error
//! estimate of a *mildly* stiff run can be dominated by its stiff component:
//! on the rigid-wall sedimentation (Fig. 5 fast, rigid model, rtol 1e-10)
//! DOP853's steps shrink from 0.05 to 0.012 between T = 4 and T = 16 while
//! `h |lambda|` only climbs from 0.7 to 3.9, and RADAU5 takes steps of 0.06
//! to 0.25 there. So after 15 accepted steps above [`PROBE_H_LAMBDA`] = 1
//! (counted like the stiff steps) RADAU5 is tried for one step, started at
//! [`PROBE_GAIN`] times DOP853's proposed step. It is kept if the step it
//! then proposes is at least that long (a RADAU5 step costs about two DOP853
//! steps, [`RADAU5_STEP_COST`], and the margin is 1.25); otherwise DOP853
//! resumes from the state reached, with the step it proposed, and the next
//! trial needs twice as many steps. No trial is made when the step limit of
//! the driver (the approach to a singular height or the floor) is below
//! the step RADAU5 would need. A trial is one attempt: rejected, it is
//! discarded and DOP853 goes on from where it was. The batch integrator
//! takes a run whose trial failed back into its lane.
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

/// Stiffness indicator `h |lambda|` above which a DOP853 step counts as
/// stability-limited (Hairer uses 6.1, DOP853's stability boundary; see the
/// module doc for why 4).
pub const STIFF_H_LAMBDA: f64 = 4.0;
/// Number of stiff-looking accepted steps that triggers the switch.
pub const STIFF_STEPS: usize = 15;
/// Consecutive non-stiff steps that reset the stiff count.
pub(super) const NONSTIFF_RESET: usize = 6;

/// Stiffness indicator `h |lambda|` above which a DOP853 step counts towards
/// a trial of RADAU5 (see [`AutoStepper`]): well inside DOP853's stability
/// region, where its error estimate may already be dominated by a stiff
/// component and its steps shrink while the solution grows smoother.
pub const PROBE_H_LAMBDA: f64 = 1.0;
/// Cost of a RADAU5 step in DOP853 steps on the 6-d models (measured with
/// callgrind on the Fig. 5 capture: about 5.9 k instructions per RADAU5 step
/// with two Newton iterations, 2.9 k per DOP853 step).
pub const RADAU5_STEP_COST: f64 = 2.0;
/// A trial attempts RADAU5 at this many times DOP853's proposed step and
/// keeps it if the step it then proposes is at least as long (the cost
/// ratio with a margin of 1.25).
pub const PROBE_GAIN: f64 = 1.25 * RADAU5_STEP_COST;

/// The stiffness count of [`Method::Auto`]: how many stiff-looking DOP853
/// steps have been accepted, how many non-stiff ones since, and whether the
/// switch to RADAU5 (or a trial of it) is due (shared by [`AutoStepper`] and
/// the batch integrator, so that both switch at the same step).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct Stiffness {
    /// Steps above [`STIFF_H_LAMBDA`].
    stiff: StepCount,
    /// The switch is due at the start of the next step.
    pub(super) switch_pending: bool,
    /// Steps above [`PROBE_H_LAMBDA`].
    probe: StepCount,
    /// Trials of RADAU5 that gave the step back to DOP853: each doubles
    /// the count the next trial needs.
    probes_failed: u32,
    /// A trial of RADAU5 is due at the start of the next step.
    pub(super) probe_pending: bool,
}

/// Accepted steps above a threshold of `h |lambda|`, and those below since:
/// [`NONSTIFF_RESET`] in a row below reset the count.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct StepCount {
    above: usize,
    below: usize,
}

impl StepCount {
    /// Count a step; the steps above so far if this one is above.
    fn observe(&mut self, above: bool) -> Option<usize> {
        if above {
            self.below = 0;
            self.above += 1;
            Some(self.above)
        } else {
            self.below += 1;
            if self.below >= NONSTIFF_RESET {
                self.above = 0;
            }
            None
        }
    }
}

impl Stiffness {
    /// Count an accepted DOP853 step whose stiffness indicator is `h_lambda`.
    pub(super) fn observe(&mut self, h_lambda: f64) {
        if self
            .stiff
            .observe(h_lambda > STIFF_H_LAMBDA)
            .is_some_and(|n| n >= STIFF_STEPS)
        {
            self.switch_pending = true;
        }
        let needed = STIFF_STEPS << self.probes_failed.min(16);
        if self
            .probe
            .observe(h_lambda > PROBE_H_LAMBDA)
            .is_some_and(|n| n >= needed)
        {
            self.probe_pending = true;
        }
    }

    /// Whether DOP853 hands over at the start of the next step.
    pub(super) fn pending(&self) -> bool {
        self.switch_pending || self.probe_pending
    }

    /// A trial of RADAU5 gave the step back: count again, for longer.
    fn probe_failed(&mut self) {
        self.probes_failed += 1;
        self.probe = StepCount::default();
        self.probe_pending = false;
    }
}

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
    stiffness: Stiffness,
    switched_at: Option<f64>,
    /// The trial failed: DOP853 resumes at the start of the next step with
    /// this step.
    resume_dop: Option<f64>,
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
            stiffness: Stiffness::default(),
            switched_at: None,
            resume_dop: None,
        })
    }

    /// The stepper that a run integrated with `method` by DOP853 alone would
    /// be after the steps `d` has taken, with the stiffness count they left
    /// (used by the batch integrator to hand a run back to the scalar path).
    pub(super) fn from_dop853(method: Method, d: Dop853<N>, stiffness: Stiffness) -> Self {
        Self {
            method,
            rtol: d.rtol,
            atol: d.atol,
            inner: Inner::Dop(d),
            retired: Counters::default(),
            stiffness,
            switched_at: None,
            resume_dop: None,
        }
    }

    /// The DOP853 integrating now, with the stiffness count, if RADAU5 has
    /// not taken over and no switch is pending.
    pub(super) fn as_dop853(&self) -> Option<(&Dop853<N>, Stiffness)> {
        match &self.inner {
            Inner::Dop(d) if !self.stiffness.pending() => Some((d, self.stiffness)),
            _ => None,
        }
    }

    /// Time at which [`Method::Auto`] switched to RADAU5, if it did.
    pub fn switched_at(&self) -> Option<f64> {
        self.switched_at
    }

    /// Trials of RADAU5 that gave the step back to DOP853.
    pub fn trials_failed(&self) -> u32 {
        self.stiffness.probes_failed
    }

    /// Whether RADAU5 takes the next step (after a failed trial of RADAU5
    /// it is DOP853 again, though RADAU5 took the last step).
    pub fn is_implicit(&self) -> bool {
        matches!(self.inner, Inner::Radau(_)) && self.resume_dop.is_none()
    }

    /// The DOP853 that takes the next step, carrying the counters of the
    /// whole run, and the stiffness count; `None` if RADAU5 takes it or a
    /// switch or trial is due (the batch integrator takes a run back into
    /// its lanes after a failed trial).
    pub(super) fn next_dop853(&self) -> Option<(Dop853<N>, Stiffness)> {
        if self.stiffness.pending() {
            return None;
        }
        let mut d = match (&self.inner, self.resume_dop) {
            (Inner::Dop(d), _) => d.clone(),
            (Inner::Radau(r), Some(h)) => self.resumed_dop(r, h),
            (Inner::Radau(_), None) => return None,
        };
        d.counters = self.counters();
        Some((d, self.stiffness))
    }

    /// DOP853 resumed with the step `h` where RADAU5 `r` stands (after a
    /// failed trial).
    fn resumed_dop(&self, r: &Radau5<N>, h: f64) -> Dop853<N> {
        Dop853::resume(r.t(), *r.y(), *r.f(), self.rtol, self.atol, h)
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
    /// Derivative at the current state.
    pub fn f(&self) -> &[f64; N] {
        match &self.inner {
            Inner::Dop(d) => d.f(),
            Inner::Radau(r) => r.f(),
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
        if (self.stiffness.pending() || self.resume_dop.is_some())
            && self.hand_over(rhs, t_bound, h_max)?
        {
            return Ok(());
        }
        match &mut self.inner {
            Inner::Dop(d) => {
                d.step(rhs, t_bound, h_max)?;
                if self.method == Method::Auto {
                    self.stiffness.observe(d.h_lambda());
                }
            }
            Inner::Radau(r) => {
                r.step(rhs, t_bound, h_max)?;
            }
        }
        Ok(())
    }

    /// Change the integrator at the start of a step: to RADAU5 for good
    /// (the stiffness count said so), to RADAU5 on trial, or back to DOP853
    /// after a failed trial. `true` if the trial took the step. Out of line:
    /// the step loop stays small.
    ///
    /// A trial is one attempt of RADAU5 at [`PROBE_GAIN`] times DOP853's
    /// proposed step `h_dop`. Rejected, it is discarded and DOP853 goes on
    /// from where it was (the attempt's work is counted). Accepted, it is the
    /// step; RADAU5 is kept if the step it then proposes is at least as long
    /// (both capped by `h_max`), or else DOP853 resumes from the state
    /// reached, with `h_dop`, at the start of the next step.
    #[cold]
    #[inline(never)]
    fn hand_over(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t_bound: f64,
        h_max: f64,
    ) -> Result<bool> {
        let trial = !self.stiffness.switch_pending;
        self.stiffness.switch_pending = false;
        self.stiffness.probe_pending = false;
        match &self.inner {
            // A trial cannot pay if h_max caps RADAU5 below the step it needs.
            Inner::Dop(d) if trial && PROBE_GAIN * d.h() > h_max => self.stiffness.probe_failed(),
            Inner::Dop(d) if trial => {
                let (t0, h_dop) = (d.t(), d.h());
                let mut r = Radau5::new(rhs, t0, *d.y(), self.rtol, self.atol)?
                    .with_initial_step(PROBE_GAIN * h_dop);
                if !r.attempt(rhs, t_bound, h_max)? {
                    self.retired = self.retired + r.counters;
                    self.stiffness.probe_failed();
                    return Ok(false);
                }
                self.retired = self.retired + d.counters;
                if r.h().min(h_max) >= PROBE_GAIN * h_dop.min(h_max) {
                    self.switched_at = Some(t0);
                } else {
                    self.stiffness.probe_failed();
                    self.resume_dop = Some(h_dop);
                }
                self.inner = Inner::Radau(Box::new(r));
                return Ok(true);
            }
            Inner::Dop(d) => {
                let r =
                    Radau5::new(rhs, d.t(), *d.y(), self.rtol, self.atol)?.with_initial_step(d.h());
                self.retired = self.retired + d.counters;
                self.switched_at = Some(d.t());
                self.inner = Inner::Radau(Box::new(r));
            }
            Inner::Radau(r) => {
                if let Some(h) = self.resume_dop.take() {
                    let d = self.resumed_dop(r, h);
                    self.retired = self.retired + r.counters;
                    self.inner = Inner::Dop(d);
                }
            }
        }
        Ok(false)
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
        Self::counters(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Asymptotic, Rigid};
    use crate::solve::test_models::{sedimentation, sedimentation_corrected};
    use crate::solve::{run, Output, SolveOptions, StopReason};
    use crate::Preset;

    /// A non-stiff problem never switches, and `Auto` is DOP853 bit for bit.
    #[test]
    fn non_stiff_problem_stays_with_dop853_bit_for_bit() {
        let mut rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            true
        };
        let mut a =
            AutoStepper::new(Method::Auto, &mut rhs, 0.0, [1.0, 0.0], 1e-10, 1e-12).unwrap();
        let mut d = Dop853::new(&mut rhs, 0.0, [1.0, 0.0], 1e-10, 1e-12).unwrap();
        while a.t() < 50.0 {
            a.step(&mut rhs, 50.0, f64::INFINITY).unwrap();
            d.step(&mut rhs, 50.0, f64::INFINITY).unwrap();
            assert_eq!(a.y(), d.y());
        }
        assert_eq!(a.switched_at(), None);
        assert!(!a.is_implicit());
        assert_eq!(a.counters(), d.counters);
    }

    /// Overdamped sedimentation on a rigid wall (`Delta'' = -xi Delta' /
    /// Delta^(3/2) - 1`, xi = 100): `Auto` detects the stiffness, switches to
    /// RADAU5, reaches T = 1e4 in a few thousand steps and follows the
    /// corrected overdamped law (see the RADAU5 tests) through the switch;
    /// the dense output is continuous across it. Driven through `dyn Stepper`.
    #[test]
    fn stiff_problem_switches_to_radau5_and_keeps_the_dense_output_continuous() {
        let xi = 100.0;
        let mut rhs = sedimentation(xi);
        let exact = |t: f64| sedimentation_corrected(xi, t);
        let mut auto =
            AutoStepper::new(Method::Auto, &mut rhs, 0.0, [1.0, -1.0 / xi], 1e-10, 1e-14).unwrap();
        let s: &mut dyn Stepper<2> = &mut auto;
        let mut prev_y = [1.0, -1.0 / xi];
        let mut max_err: f64 = 0.0;
        while s.t() < 1e4 {
            s.step(&mut rhs, 1e4, f64::INFINITY).unwrap();
            assert!(s.prepare_dense(&mut rhs));
            let y_start = s.interpolate(s.t_old());
            assert!(
                (y_start[0] / prev_y[0] - 1.0).abs() < 1e-12,
                "dense output jumps at t = {}",
                s.t_old()
            );
            prev_y = *s.y();
            max_err = max_err.max((s.y()[0] / exact(s.t()) - 1.0).abs());
        }
        let c = s.counters();
        let t_switch = auto.switched_at().expect("stiffness detected");
        assert!(auto.is_implicit());
        assert!(t_switch > 0.0 && t_switch < 100.0, "switched at {t_switch}");
        assert!(c.steps < 5000 && c.jac_evals > 0, "{c:?}");
        assert!(max_err < 1e-6, "relative error {max_err:e}");
    }

    /// An oscillator `y'' = -omega^2 y` at a loose tolerance: DOP853 steps at
    /// `h omega` above 1, so RADAU5 is tried, but the step it proposes is 40
    /// times shorter (measured), so each trial hands the step back. The
    /// solution stays on `cos(omega t)` as closely as with DOP853 alone, the
    /// dense output is continuous across the hand-backs, the counters add up,
    /// and the trials cost a few dozen right-hand sides each.
    #[test]
    fn trial_of_radau5_hands_back_when_it_does_not_pay() {
        let omega = 10.0;
        let mut rhs = move |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -omega * omega * y[0];
            true
        };
        let (rtol, atol, t_end) = (1e-5, 1e-7, 100.0);
        let mut auto =
            AutoStepper::new(Method::Auto, &mut rhs, 0.0, [1.0, 0.0], rtol, atol).unwrap();
        let mut steps = 0;
        let mut max_err: f64 = 0.0;
        let mut prev_y = [1.0, 0.0];
        let mut implicit_steps = 0;
        while auto.t() < t_end {
            auto.step(&mut rhs, t_end, f64::INFINITY).unwrap();
            steps += 1;
            implicit_steps += usize::from(auto.is_implicit());
            assert!(auto.prepare_dense(&mut rhs));
            let y_start = auto.interpolate(auto.t_old());
            assert!(
                (y_start[0] - prev_y[0]).abs() < 1e-12,
                "dense output jumps at t = {}",
                auto.t_old()
            );
            prev_y = *auto.y();
            max_err = max_err.max((auto.y()[0] - (omega * auto.t()).cos()).abs());
        }
        let c = auto.counters();
        let mut d = Dop853::new(&mut rhs, 0.0, [1.0, 0.0], rtol, atol).unwrap();
        let mut dop_err: f64 = 0.0;
        while d.t() < t_end {
            d.step(&mut rhs, t_end, f64::INFINITY).unwrap();
            assert!(d.prepare_dense(&mut rhs));
            dop_err = dop_err.max((d.y()[0] - (omega * d.t()).cos()).abs());
        }
        let trials = auto.trials_failed();
        assert!(trials >= 2, "{trials} failed trials");
        assert!(implicit_steps <= trials as usize);
        assert_eq!(auto.switched_at(), None);
        assert!(!auto.is_implicit());
        assert_eq!(c.steps, steps);
        // A trial costs a few dozen right-hand sides at most.
        assert!(
            c.rhs_evals <= d.counters.rhs_evals + 30 * trials as usize,
            "{c:?} against DOP853 alone {:?}",
            d.counters
        );
        assert!(
            max_err <= 1.5 * dop_err,
            "error {max_err:e}, DOP853 alone {dop_err:e}"
        );
    }

    /// Driver level: the rigid-wall Fig. 5 fast run at rtol 1e-10 is mildly
    /// stiff long before Hairer's test fires (DOP853 alone took 9647
    /// right-hand sides, 8918 of them up to T = 16, before the stiffness test
    /// switched); the trial of RADAU5 keeps it from T = 7.4, and the run needs
    /// fewer than 4000 evaluations. Its final state at T = 50 agrees with an
    /// rtol-1e-13 run to 1e-9 (relative to `max(|y|, 1)`; measured 4e-12).
    #[test]
    fn trial_keeps_radau5_on_the_mildly_stiff_rigid_sedimentation() {
        let case = Preset::Fig5Fast.case();
        let model = Rigid::new(case.params);
        let at = |rtol: f64| {
            let opts = SolveOptions {
                t_end: case.t_end,
                rtol,
                atol: rtol * 1e-2,
                output: Output::EndsOnly,
                ..Default::default()
            };
            run(&model, case.initial, &opts).unwrap().trajectory
        };
        let (tr, reference) = (at(1e-10), at(1e-13));
        assert!(
            matches!(tr.stop.reason, StopReason::EndTime),
            "{:?}",
            tr.stop
        );
        assert!(
            tr.stats.jac_evals > 0 && tr.stats.rhs_evals < 4000,
            "{:?}",
            tr.stats
        );
        let (y, y_ref) = (tr.stop.state.to_array(), reference.stop.state.to_array());
        for (a, b) in y.iter().zip(&y_ref) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{y:?} vs {y_ref:?}"
            );
        }
    }

    /// Driver level: the rigid-wall Fig. 2 case (xi = 0.1, alpha = pi/4), which
    /// DOP853 alone cannot finish in 2e6 steps, ends at T = 100 with `Auto`, and
    /// its late-time sedimentation follows the overdamped law of Appendix A,
    /// `d(Delta^(-1/2))/dT = cos(alpha) / (2 xi)`, sampled through the RADAU5
    /// dense output at T = 90 and 100.
    #[test]
    fn rigid_fig2_finishes_and_follows_the_overdamped_law() {
        let case = Preset::Fig2.case();
        let opts = SolveOptions {
            t_end: case.t_end,
            output: Output::Times(vec![90.0, 95.0, 100.0]),
            ..Default::default()
        };
        let r = run(&Rigid::new(case.params), case.initial, &opts).unwrap();
        let tr = &r.trajectory;
        assert!(
            matches!(tr.stop.reason, StopReason::EndTime),
            "{:?}",
            tr.stop
        );
        assert!(
            tr.stats.steps < 20_000 && tr.stats.jac_evals > 0,
            "{:?}",
            tr.stats
        );
        let inv_sqrt = |i: usize| tr.samples[i].state.delta.powf(-0.5);
        let slope = (inv_sqrt(2) - inv_sqrt(0)) / 10.0;
        let expected = case.params.alpha().cos() / (2.0 * case.params.xi());
        assert!(
            (slope / expected - 1.0).abs() < 1e-6,
            "slope {slope} vs {expected}"
        );
    }

    /// Driver level: the non-stiff presets (asymptotic model: Fig. 4 and
    /// Fig. 5 slow, crash at the singular height; Fig. 2, oscillations) give
    /// the same trajectory with `Auto` as with DOP853 alone, bit for bit.
    #[test]
    fn non_stiff_presets_are_unchanged_by_auto() {
        for preset in [Preset::Fig4, Preset::Fig5Slow, Preset::Fig2] {
            let case = preset.case();
            let model = Asymptotic::new(case.params);
            let opts = |method| SolveOptions {
                t_end: case.t_end,
                output: Output::Uniform(101),
                method,
                ..Default::default()
            };
            let a = run(&model, case.initial, &opts(Method::Auto)).unwrap();
            let d = run(&model, case.initial, &opts(Method::Dop853)).unwrap();
            assert_eq!(a.trajectory, d.trajectory, "{}", preset.name());
            assert_eq!(a.trajectory.stats.jac_evals, 0);
        }
    }

    /// Driver level with RADAU5 throughout: the Fig. 4 crash at the normal
    /// singular height is found at the same time as with DOP853 (to 1e-10),
    /// and the uniformly sampled rigid-wall Fig. 5 trajectory (stiff late
    /// sedimentation) agrees with DOP853's samples to the accuracy of the
    /// RADAU5 dense output (`0.1 rtol^(2/3)` ~ 2e-8 at rtol = 1e-10).
    #[test]
    fn radau5_in_the_driver_finds_the_same_events_and_samples() {
        let case = Preset::Fig4.case();
        let model = Asymptotic::new(case.params);
        let opts = |method, output| SolveOptions {
            t_end: case.t_end,
            output,
            method,
            ..Default::default()
        };
        let r = run(
            &model,
            case.initial,
            &opts(Method::Radau5, Output::EndsOnly),
        )
        .unwrap();
        let d = run(
            &model,
            case.initial,
            &opts(Method::Dop853, Output::EndsOnly),
        )
        .unwrap();
        assert_eq!(r.trajectory.stop.reason.name(), "singularity");
        assert_eq!(r.trajectory.stop.reason, d.trajectory.stop.reason);
        assert!((r.trajectory.stop.t - d.trajectory.stop.t).abs() < 1e-10);

        let case = Preset::Fig5Slow.case();
        let model = Rigid::new(case.params);
        let opts = |method| SolveOptions {
            t_end: case.t_end,
            output: Output::Uniform(51),
            method,
            ..Default::default()
        };
        let r = run(&model, case.initial, &opts(Method::Radau5)).unwrap();
        let d = run(&model, case.initial, &opts(Method::Dop853)).unwrap();
        assert_eq!(r.trajectory.samples.len(), d.trajectory.samples.len());
        let mut max_rel: f64 = 0.0;
        for (a, b) in r.trajectory.samples.iter().zip(&d.trajectory.samples) {
            assert_eq!(a.t, b.t);
            max_rel = max_rel.max((a.state.delta / b.state.delta - 1.0).abs());
            max_rel = max_rel.max((a.state.x_g - b.state.x_g).abs() / b.state.x_g.abs().max(1.0));
        }
        assert!(max_rel < 1e-7, "max relative sample difference {max_rel:e}");
        assert!(
            r.trajectory.stats.steps * 20 < d.trajectory.stats.steps,
            "{:?} vs {:?}",
            r.trajectory.stats,
            d.trajectory.stats
        );
    }
}
