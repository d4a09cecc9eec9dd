//! The run driver: integrates a [`Model`] with the integrator chosen by
//! [`SolveOptions::method`] (see [`super::auto`]), samples the
//! output, watches the terminal events and classifies the stop.

use super::auto::AutoStepper;
use super::options::{Output, SolveOptions};
use super::outcome::{
    Block, Diagnostics, Sample, SingularKind, Stats, Stop, StopReason, Trajectory, Warning,
};
use crate::error::{Error, Result};
use crate::model::{Model, SingularHeight};
use crate::params::{InitialState, State};
use serde::Serialize;

/// Deflection-to-gap ratio above which the asymptotic expansion is doubtful.
pub const DEFLECTION_WARN: f64 = 0.1;

/// Lag number ([`Model::lag_number`]) above which the small-lag expansion
/// of a viscoelastic wall is doubtful.
pub const LAG_WARN: f64 = 0.2;

/// A step-size collapse within this relative distance of a singular height is
/// reported as reaching it (the velocities blow up on the way in).
pub const SINGULAR_COLLAPSE_RTOL: f64 = 0.05;

/// Shape of the trajectory, gathered step by step (cheap; used by sweeps and
/// figures).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Shape {
    /// Number of local extrema of `Delta` (sign changes of `Delta'`).
    pub delta_extrema: usize,
    /// Smallest `Delta` seen at a step.
    pub delta_min: f64,
    /// Largest `Delta` seen at a step.
    pub delta_max: f64,
    /// First time `X_G'` changed sign (a reversal), if it did.
    pub reversal_t: Option<f64>,
}

impl Shape {
    /// The shape seen through the samples of a trajectory only (for solvers
    /// that do not track it step by step, e.g. the full model); the reversal
    /// time is interpolated linearly between samples.
    pub fn from_samples(samples: &[Sample]) -> Self {
        let mut sh = Shape {
            delta_min: f64::INFINITY,
            delta_max: f64::NEG_INFINITY,
            ..Shape::default()
        };
        let mut prev_sign = 0.0;
        let x0 = samples.first().map(|s| s.state.x_g_dot).unwrap_or(0.0);
        for (i, s) in samples.iter().enumerate() {
            sh.delta_min = sh.delta_min.min(s.state.delta);
            sh.delta_max = sh.delta_max.max(s.state.delta);
            let sg = s.state.delta_dot.signum();
            if s.state.delta_dot != 0.0 {
                if prev_sign != 0.0 && sg != prev_sign {
                    sh.delta_extrema += 1;
                }
                prev_sign = sg;
            }
            if sh.reversal_t.is_none() && i > 0 && x0 != 0.0 && s.state.x_g_dot * x0 < 0.0 {
                let a = &samples[i - 1];
                let (va, vb) = (a.state.x_g_dot, s.state.x_g_dot);
                sh.reversal_t = Some(a.t + (s.t - a.t) * va / (va - vb));
            }
        }
        sh
    }
}

/// A trajectory together with its shape summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    /// The trajectory.
    #[serde(flatten)]
    pub trajectory: Trajectory,
    /// Shape summary.
    pub shape: Shape,
}

/// Integrate `model` from `initial` with `opts`.
///
/// Stops at the end time, at a singular height (det M = 0, classified as a
/// crash or a capture while sliding), at contact (`Delta` reaching the floor)
/// or when lubrication is lost (`Delta > 1/epsilon`). Never steps across a
/// singularity; every number returned is finite.
///
/// # Errors
/// Invalid options; an integrator failure away from every singular height
/// (step-size collapse, too many steps).
///
/// # Example
/// ```
/// use softlub::{model::Asymptotic, solve::{run, SolveOptions, StopReason}, Preset};
/// let case = Preset::Fig5Slow.case();
/// let opts = SolveOptions { t_end: case.t_end, ..Default::default() };
/// let r = run(&Asymptotic::new(case.params), case.initial, &opts)?;
/// assert_eq!(r.trajectory.stop.reason.name(), "singularity");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run<M: Model + ?Sized>(
    model: &M,
    initial: InitialState,
    opts: &SolveOptions,
) -> Result<Run> {
    match Driver::start(model, initial, opts)? {
        Start::Done(r) => Ok(r),
        Start::Running(d, ode) => (*d).run_from(ode),
    }
}

/// How [`Driver::start`] began: a run that is already over (it starts on a
/// singular height), or a driver with its integrator at the initial state.
// The running variant is the common one and is taken apart at once.
#[allow(clippy::large_enum_variant)]
pub(super) enum Start<'a, M: ?Sized> {
    Done(Run),
    Running(Box<Driver<'a, M>>, AutoStepper<6>),
}

/// Everything the run loop keeps besides the integrator: the barriers, the
/// output times and samples, the recorder. The loop is split into
/// [`Driver::before_step`], the integrator's step and [`Driver::after_step`]
/// so that a batch integrator ([`super::batch`]) can take the steps of several
/// runs and leave each run's bookkeeping to its own driver, with the same
/// decisions as [`run`] makes.
pub(super) struct Driver<'a, M: ?Sized> {
    model: &'a M,
    p: crate::params::Params,
    initial: InitialState,
    opts: &'a SolveOptions,
    sides: Vec<(SingularHeight, f64)>,
    /// The admissible interval of the gap (see [`ModelRhs`]).
    pub(super) lo: f64,
    pub(super) hi: f64,
    lub: f64,
    floor: f64,
    times: Vec<f64>,
    next: usize,
    samples: Vec<Sample>,
    rec: Recorder,
    contact_tol: f64,
    approach_fraction: f64,
    /// The arrival predicted after the last accepted step: the barrier's
    /// index in `sides`, the predicted time of arrival and the time still
    /// needed then ([`prediction_settled`]).
    last_arrival: Option<(usize, f64, f64)>,
}

impl<'a, M: Model + ?Sized> Driver<'a, M> {
    /// Validate, set up the barriers and the output, and start the integrator.
    pub(super) fn start(
        model: &'a M,
        initial: InitialState,
        opts: &'a SolveOptions,
    ) -> Result<Start<'a, M>> {
        opts.validate()?;
        let p = *model.params();
        let y0 = initial.state().to_array();
        let lub = 1.0 / p.epsilon();
        let floor = opts.contact_floor;
        if y0[0] <= floor {
            return Err(Error::InvalidParameter {
                field: "delta0",
                value: y0[0],
                allowed: "above the contact floor",
            });
        }
        // The admissible side of each singular height is the side we start on.
        let sides: Vec<(SingularHeight, f64)> = model
            .singular_heights()
            .into_iter()
            .filter(|s| s.height > 0.0)
            .map(|s| (s, (y0[0] - s.height).signum()))
            .collect();

        let times: Vec<f64> = match &opts.output {
            Output::Uniform(n) => (0..*n)
                .map(|i| opts.t_end * i as f64 / (*n - 1) as f64)
                .collect(),
            Output::Times(ts) => ts.clone(),
            Output::EndsOnly => vec![0.0],
        };
        let kind = model.kind();
        let rec = Recorder::new(
            &p,
            kind == crate::solve::ModelKind::Asymptotic,
            !kind.diagnostic_names().is_empty(),
        );
        // The admissible gaps form one open interval (lo, hi): above the floor
        // and every singular height we start above, below those we start under.
        let lo = sides
            .iter()
            .filter(|(_, side)| *side > 0.0)
            .map(|(s, _)| s.height)
            .fold(floor, f64::max);
        let hi = sides
            .iter()
            .filter(|(_, side)| *side < 0.0)
            .map(|(s, _)| s.height)
            .fold(f64::INFINITY, f64::min);
        let mut d = Driver {
            model,
            p,
            initial,
            opts,
            sides,
            lo,
            hi,
            lub,
            floor,
            samples: Vec::with_capacity(times.len() + 1),
            times,
            next: 0,
            rec,
            contact_tol: (floor * opts.singular_rtol).max(1e-12),
            approach_fraction: (2.0 * opts.rtol.powf(0.125)).clamp(0.05, 0.3),
            last_arrival: None,
        };
        while d.next < d.times.len() && d.times[d.next] <= 0.0 {
            let s = d.sample(d.times[d.next], &y0);
            d.samples.push(s);
            d.next += 1;
        }

        // Singular from the start?
        if let Some((s, _)) = d.sides.iter().find(|(_, side)| *side == 0.0) {
            let stop = singular_stop(model, 0.0, &y0, s);
            return d.finish(stop, Default::default()).map(Start::Done);
        }

        let mut rhs = d.rhs();
        let ode = AutoStepper::new(opts.method, &mut rhs, 0.0, y0, opts.rtol, opts.atol)
            .map_err(|e| match e {
                // Name the inputs that make the forces non-finite at the start.
                Error::InvalidParameter {
                    field: "initial state",
                    ..
                } => {
                    use crate::format::Num;
                    Error::Inconsistent(format!(
                        "the forces at the initial state (delta0 = {}, x_dot0 = {}, theta_dot0 = {}) \
                         are not finite with alpha = {}, xi = {}, kappa = {}, epsilon = {}: \
                         one of these inputs is too large or too small",
                        Num(y0[0]),
                        Num(y0[4]),
                        Num(y0[5]),
                        Num(p.alpha()),
                        Num(p.xi()),
                        Num(p.kappa()),
                        Num(p.epsilon())
                    ))
                }
                e => e,
            })?;
        d.rec.observe(model, 0.0, &y0);
        Ok(Start::Running(Box::new(d), ode))
    }

    /// The model's derivative as the integrators see it (domain-checked).
    pub(super) fn rhs(&self) -> ModelRhs<'a, M> {
        ModelRhs {
            model: self.model,
            lo: self.lo,
            hi: self.hi,
        }
    }

    fn sample(&self, t: f64, y: &[f64; 6]) -> Sample {
        let state = State::from_array(y);
        Sample {
            t,
            state,
            diag: self.model.diagnostics(&state),
        }
    }

    /// The run loop from the integrator's present state to the stop.
    pub(super) fn run_from(mut self, mut ode: AutoStepper<6>) -> Result<Run> {
        let mut rhs = self.rhs();
        loop {
            if let Some(r) = self.advance(&mut ode, &mut rhs) {
                return r;
            }
        }
    }

    /// One step of `ode` with the barriers, budget and stops of the run:
    /// the finished run if it ended (or failed), `None` if it goes on.
    #[inline]
    pub(super) fn advance(
        &mut self,
        ode: &mut AutoStepper<6>,
        rhs: &mut ModelRhs<'a, M>,
    ) -> Option<Result<Run>> {
        let c = ode.counters();
        let h_max = match self.before_step(ode.t(), ode.y(), ode.f(), c, ode.is_implicit()) {
            Ok(h) => h,
            Err(e) => return Some(Err(e)),
        };
        if let Err(e) = ode.step(rhs, self.opts.t_end, h_max) {
            return Some(self.step_failed(e, ode.t(), ode.y(), ode.counters()));
        }
        self.after_step(ode)
    }

    /// Before a step from `(t, y)` (derivative `f`): the cancellation flag,
    /// the step budget, and the longest step allowed towards the barriers.
    ///
    /// # Errors
    /// [`Error::Cancelled`]; [`Error::SolverFailed`] after `max_steps`.
    pub(super) fn before_step(
        &self,
        t: f64,
        y: &[f64; 6],
        f: &[f64; 6],
        c: super::dop853::Counters,
        implicit: bool,
    ) -> Result<f64> {
        super::cancel::check()?;
        if c.steps >= self.opts.max_steps {
            return Err(Error::solver_failed(
                Error::TooManySteps {
                    t,
                    max_steps: self.opts.max_steps,
                },
                t,
                c.steps,
                c.rhs_evals,
                State::from_array(y),
            ));
        }
        // RADAU5's simplified Newton iteration tolerates a longer approach
        // step than DOP853's error control does at tight tolerances.
        let fraction = if implicit {
            self.approach_fraction.max(IMPLICIT_APPROACH_FRACTION)
        } else {
            self.approach_fraction
        };
        Ok(approach_limit(&self.sides, self.floor, y, f, fraction))
    }

    /// A failed step at `(t, y)`.
    ///
    /// A step-size collapse next to a singular height or the floor is that
    /// event: either reached to round-off, or a finite-time blow-up of the
    /// velocities on the way into it (the tangential block drives |X_G'|,
    /// |Theta'| to infinity before Delta_t).
    pub(super) fn step_failed(
        &mut self,
        e: Error,
        t: f64,
        y: &[f64; 6],
        c: super::dop853::Counters,
    ) -> Result<Run> {
        let y = *y;
        if let Some((s, _)) = self
            .sides
            .iter()
            .find(|(s, _)| ((y[0] - s.height) / s.height).abs() < SINGULAR_COLLAPSE_RTOL)
        {
            let stop = singular_stop(self.model, t, &y, s);
            return self.finish(stop, c);
        }
        if y[0] - self.floor < 1e-6 * self.floor.max(1e-3) {
            let stop = Stop {
                t,
                reason: StopReason::Contact { floor: self.floor },
                state: State::from_array(&y),
            };
            return self.finish(stop, c);
        }
        if matches!(e, Error::StepSizeTooSmall { .. }) {
            return self.finish(blow_up_stop(t, &y), c);
        }
        Err(Error::solver_failed(
            e,
            t,
            c.steps,
            c.rhs_evals,
            State::from_array(&y),
        ))
    }

    /// Whether the step just taken to `(t, y)` needs the dense output: the
    /// gap left the lubricated range, a sample is due or `X_G'` reversed.
    pub(super) fn needs_dense(&self, t: f64, y: &[f64; 6]) -> bool {
        y[0] > self.lub
            || (self.next < self.times.len() && self.times[self.next] <= t)
            || self.rec.reversal_pending(y)
    }

    /// After an accepted step: events on the dense output, samples, the
    /// recorder, the barriers and the end time; the run when it stops here.
    pub(super) fn after_step(&mut self, ode: &mut AutoStepper<6>) -> Option<Result<Run>> {
        let (t, y) = (ode.t(), *ode.y());
        let mut rhs = self.rhs();

        // Lubrication lost: locate Delta = 1/eps on the dense output.
        if y[0] > self.lub {
            ode.prepare_dense(&mut rhs);
            let lub = self.lub;
            let tc = bisect(ode.t_old(), t, |s| ode.interpolate(s)[0] - lub);
            let yc = ode.interpolate(tc);
            self.emit(tc, |s| ode.interpolate(s));
            let stop = Stop {
                t: tc,
                reason: StopReason::LubricationLost { threshold: lub },
                state: State::from_array(&yc),
            };
            return Some(self.finish(stop, ode.counters()));
        }
        let needs_dense = (self.next < self.times.len() && self.times[self.next] <= t)
            || self.rec.reversal_pending(&y);
        if needs_dense {
            ode.prepare_dense(&mut rhs);
            self.emit(t, |s| ode.interpolate(s));
            if self.rec.reversal_pending(&y) {
                let sign = self.rec.x_dot_sign;
                let tr = bisect(ode.t_old(), t, |s| ode.interpolate(s)[4] * sign);
                self.rec.shape.reversal_t = Some(tr);
            }
        }
        self.after_step_plain(t, &y, ode.f(), ode.counters())
    }

    /// [`Driver::after_step`] without the dense output (valid when
    /// [`Driver::needs_dense`] is false): the recorder, the barriers and the
    /// end time at the new `(t, y)` with derivative `f`.
    pub(super) fn after_step_plain(
        &mut self,
        t: f64,
        y: &[f64; 6],
        f: &[f64; 6],
        c: super::dop853::Counters,
    ) -> Option<Result<Run>> {
        let y = *y;
        self.rec.observe(self.model, t, &y);

        // Arrival at a singular height: predicted remaining time below
        // arrival_tol, relative distance below singular_rtol, or a predicted
        // arrival time that has settled.
        let opts = self.opts;
        let last = self.last_arrival.take();
        for (i, (s, side)) in self.sides.iter().enumerate() {
            let dist = side * (y[0] - s.height);
            let dt = time_to_barrier(dist, -side * y[3], -side * f[3]);
            if dt < ARRIVAL_MAX && self.last_arrival.is_none_or(|(_, _, d)| dt < d) {
                self.last_arrival = Some((i, t + dt, dt));
            }
            let settled = last.is_some_and(|(j, pred_prev, dt_prev)| {
                j == i && prediction_settled(t, dt, pred_prev, dt_prev, opts.rtol)
            });
            if dt < opts.arrival_tol || dist / s.height < opts.singular_rtol || settled {
                return Some(self.arrive(i, t, dt, &y, f, c));
            }
        }
        let dist = y[0] - self.floor;
        let dt = time_to_barrier(dist, -y[3], -f[3]);
        if dt < opts.arrival_tol && dist > BLOW_UP_MIN_GAP {
            // "Arriving" at the floor within arrival_tol from a finite
            // distance means a diverging velocity, not a contact.
            return Some(self.finish(blow_up_stop(t, &y), c));
        }
        if dt < opts.arrival_tol || dist < self.contact_tol {
            let stop = Stop {
                t: arrival_time(t, dt),
                reason: StopReason::Contact { floor: self.floor },
                state: State::from_array(&y),
            };
            return Some(self.finish(stop, c));
        }
        if t >= opts.t_end {
            let stop = Stop {
                t,
                reason: StopReason::EndTime,
                state: State::from_array(&y),
            };
            return Some(self.finish(stop, c));
        }
        None
    }

    /// The stop on arrival at the singular height `sides[i]`, predicted at
    /// `t + dt` from the state `y` (derivative `f`) of the last step.
    #[cold]
    #[inline(never)]
    fn arrive(
        &mut self,
        i: usize,
        t: f64,
        dt: f64,
        y: &[f64; 6],
        f: &[f64; 6],
        c: super::dop853::Counters,
    ) -> Result<Run> {
        let (s, side) = &self.sides[i];
        let mut stop = singular_stop(self.model, arrival_time(t, dt), y, s);
        if let StopReason::Singularity {
            kind: SingularKind::WhileSliding,
            ..
        } = stop.reason
        {
            let y_stop = arrival_state(y, f, dt, (s.height, *side), self.opts.singular_rtol);
            stop.state = State::from_array(&y_stop);
        }
        self.finish(stop, c)
    }

    /// Push the samples due up to `t_max`, from the dense output `at`.
    fn emit(&mut self, t_max: f64, at: impl Fn(f64) -> [f64; 6]) {
        while self.next < self.times.len() && self.times[self.next] <= t_max {
            let t = self.times[self.next];
            let s = self.sample(t, &at(t));
            self.samples.push(s);
            self.next += 1;
        }
    }

    /// The finished run (the samples so far, a last sample at the stop).
    fn finish(&mut self, stop: Stop, counters: super::dop853::Counters) -> Result<Run> {
        let mut samples = std::mem::take(&mut self.samples);
        if samples.last().is_none_or(|s| s.t < stop.t) {
            let y = stop.state.to_array();
            samples.push(self.sample(stop.t, &y));
        }
        Ok(Run {
            trajectory: Trajectory {
                model: self.model.kind(),
                params: self.p,
                initial: self.initial,
                samples,
                stop,
                warnings: self.rec.warnings(),
                stats: Stats {
                    steps: counters.steps,
                    rejected: counters.rejected,
                    rhs_evals: counters.rhs_evals,
                    jac_evals: counters.jac_evals,
                },
            },
            shape: self.rec.shape,
        })
    }
}

/// The stop time of an arrival: the time reached plus the predicted time
/// still needed (it is small: below `arrival_tol`, the remaining distance
/// below `singular_rtol`, or the prediction settled); `t` itself if no
/// arrival within [`ARRIVAL_MAX`] is predicted.
fn arrival_time(t: f64, dt: f64) -> f64 {
    if dt.is_finite() && dt < ARRIVAL_MAX {
        t + dt
    } else {
        t
    }
}

/// A predicted arrival at the floor from farther than this is a blow-up.
const BLOW_UP_MIN_GAP: f64 = 1e-6;

/// The longest predicted time still needed that a stop adds to the time
/// reached ([`arrival_time`]) and extrapolates the state over
/// ([`arrival_state`]); predictions of the arrival at a singular height are
/// compared from step to step below it ([`prediction_settled`]).
const ARRIVAL_MAX: f64 = 1e-3;

/// Share of the run's tolerance `rtol max(t, 1)` that the settled prediction
/// of an arrival time may still be wrong by (the integration error of the
/// arrival time itself is about `1e-2 rtol max(t, 1)` on the captures of
/// Figs. 5 and 7).
const ARRIVAL_SETTLE_SHARE: f64 = 1e-3;

/// Whether the predicted arrival time `t + dt` at a singular height has
/// settled: the previous step predicted `pred_prev` with `dt_prev` still to
/// go, and the error left in the new prediction, estimated as if it shrank
/// only in proportion to the time still needed (`e = |t + dt - pred_prev| dt /
/// (dt_prev - dt)`; on the captures it shrinks like `dt^2`, so this
/// overestimates it), is within [`ARRIVAL_SETTLE_SHARE`] `rtol max(t, 1)`.
///
/// The approach to a singular height is integrated with steps of a fixed
/// fraction of the time still needed ([`approach_limit`]), so without this
/// test the last decades of that time, in which the prediction no longer
/// changes, cost as many steps as the first ones.
fn prediction_settled(t: f64, dt: f64, pred_prev: f64, dt_prev: f64, rtol: f64) -> bool {
    dt < ARRIVAL_MAX
        && dt < dt_prev
        && (t + dt - pred_prev).abs() * dt
            <= ARRIVAL_SETTLE_SHARE * rtol * t.max(1.0) * (dt_prev - dt)
}

/// The state at the arrival time `t + dt` of a stop while sliding at a
/// singular height, extrapolated from the state `y` (derivative `f`) of the
/// last step: the positions to second order, the velocities to first. The
/// gap keeps its distance from the height (`barrier`: the height and the side
/// it is approached from), but no more than `singular_rtol` of it, where the
/// forces stay finite. (In a crash the velocities diverge and the stop keeps
/// the last step's state.)
///
/// The singular block's acceleration may grow without bound on such an
/// arrival too: if a velocity approaches its limit like `v* + B s^n` in the
/// time `s` still to go, the first-order extrapolation leaves `(1 - n) B
/// dt^n` of the last step's `B dt^n`: less for `0 < n < 2`, and it is
/// second-order accurate where the velocity is smooth.
fn arrival_state(
    y: &[f64; 6],
    f: &[f64; 6],
    dt: f64,
    (height, side): (f64, f64),
    singular_rtol: f64,
) -> [f64; 6] {
    if !(dt.is_finite() && dt < ARRIVAL_MAX) {
        return *y;
    }
    let dist = side * (y[0] - height);
    let mut out = *y;
    out[0] = height + side * dist.min(singular_rtol * height);
    for i in 1..3 {
        out[i] = y[i] + dt * (f[i] + 0.5 * dt * f[i + 3]);
    }
    for i in 3..6 {
        out[i] = y[i] + dt * f[i];
    }
    if out.iter().all(|v| v.is_finite()) {
        out
    } else {
        *y
    }
}

fn blow_up_stop(t: f64, y: &[f64; 6]) -> Stop {
    Stop {
        t,
        reason: StopReason::BlowUp {
            speed: y[3].abs().max(y[4].abs()).max(y[5].abs()),
        },
        state: State::from_array(y),
    }
}

/// The approach fraction (see [`approach_limit`]) once RADAU5 integrates:
/// at least 0.3. Into a capture (Fig. 5 fast, Fig. 7, the stiffness growing
/// like `1/m_z`) the simplified Newton iteration, whose Jacobian is that of
/// the step's start, starts to diverge or to converge too slowly above 0.3-0.35;
/// below it the explicit method's fractions (0.2 at rtol 1e-8, 0.1 at
/// 1e-10) cost 17 % and 12 % more right-hand sides on Fig. 5 fast.
const IMPLICIT_APPROACH_FRACTION: f64 = 0.3;

/// A model's state derivative as the integrators see it: states whose gap
/// lies outside the admissible interval `(lo, hi)` are refused, and the
/// model's closed-form Jacobian is offered when it has one.
pub(super) struct ModelRhs<'a, M: ?Sized> {
    model: &'a M,
    lo: f64,
    hi: f64,
}

impl<M: Model + ?Sized> ModelRhs<'_, M> {
    #[inline]
    fn admissible(&self, y: &[f64; 6]) -> bool {
        // Written so that NaN is refused too.
        y[0] > self.lo && y[0] < self.hi
    }
}

impl<M: Model + ?Sized> super::dop853::OdeRhs<6> for ModelRhs<'_, M> {
    #[inline]
    fn eval(&mut self, _t: f64, y: &[f64; 6], dy: &mut [f64; 6]) -> bool {
        if !self.admissible(y) {
            return false;
        }
        self.model.derivative(y, dy);
        true
    }
    fn jacobian(&mut self, _t: f64, y: &[f64; 6], jac: &mut [[f64; 6]; 6]) -> bool {
        if !self.model.has_jacobian() || !self.admissible(y) {
            return false;
        }
        *jac = self.model.jacobian(y);
        true
    }
}

/// Largest step that keeps the next step short of the nearest barrier
/// (singular height or floor): a fifth of the predicted time to reach it from the
/// current gap, velocity and acceleration. Approaching a barrier, steps then
/// shrink geometrically instead of being refused stage by stage.
///
/// The fraction, `2 rtol^(1/8)` clamped to [0.05, 0.3], is about the step
/// fraction DOP853's error control itself accepts on the way into a
/// singular height (the velocity's derivatives grow like inverse powers of
/// the remaining time); measured best at rtol 1e-8 (0.2) and 1e-10 (0.1).
fn approach_limit(
    sides: &[(SingularHeight, f64)],
    floor: f64,
    y: &[f64; 6],
    f: &[f64; 6],
    fraction: f64,
) -> f64 {
    let mut t = time_to_barrier(y[0] - floor, -y[3], -f[3]);
    for (s, side) in sides {
        t = t.min(time_to_barrier(
            side * (y[0] - s.height),
            -side * y[3],
            -side * f[3],
        ));
    }
    fraction * t
}

/// Predicted time to cover `dist > 0` at speed `v` and acceleration `a`
/// towards the barrier (infinite if not approaching).
fn time_to_barrier(dist: f64, v: f64, a: f64) -> f64 {
    if a > 0.0 {
        (2.0 * dist) / (v + (v * v + 2.0 * a * dist).sqrt()).max(f64::MIN_POSITIVE)
    } else if v > 0.0 {
        dist / v
    } else {
        f64::INFINITY
    }
}

/// Root of `g` in `[a, b]` where `g(a)` and `g(b)` differ in sign (or `b`).
fn bisect(mut a: f64, mut b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let ga = g(a);
    if ga.signum() == g(b).signum() {
        return b;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if g(m).signum() == ga.signum() {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Build the stop at a singular height and classify it (docs/theory.md §4).
///
/// Normal block: on arrival `m_z -> 0` and `Delta'' = f_z / m_z`. The cylinder
/// falls *into* the singular height when `Delta''` points at it, which on
/// either side of `Delta_c1` means `f_z < 0`: a crash, with `|Delta'|`
/// diverging. When `f_z >= 0` the diverging acceleration brakes the approach
/// and slaves the cylinder to the quasi-equilibrium branch `f_z = 0`: it
/// arrives while sliding. Because on that branch `f_z` is only approximately
/// zero, the comparison is made against the size of the forces involved.
///
/// Tangential block: `[X_G'', Theta'']` diverges along the null vector
/// `(1, -2)` with amplitude `(f_x - f_theta)/3 / (1 - 3a)`; it is a crash
/// unless that amplitude vanishes.
fn singular_stop<M: Model + ?Sized>(model: &M, t: f64, y: &[f64; 6], s: &SingularHeight) -> Stop {
    let f = model.forcing(y);
    let p = model.params();
    let kind = match s.block {
        Block::Normal => {
            let scale = p.alpha().cos().max(1e-3);
            if f[0] < -1e-3 * scale {
                SingularKind::Crash
            } else {
                SingularKind::WhileSliding
            }
        }
        Block::Tangential => {
            let scale = (p.epsilon() / 2.0).sqrt() * p.alpha().sin().max(1e-3);
            if (f[1] - f[2]).abs() > 1e-3 * scale {
                SingularKind::Crash
            } else {
                SingularKind::WhileSliding
            }
        }
    };
    Stop {
        t,
        reason: StopReason::Singularity {
            block: s.block,
            height: s.height,
            kind,
        },
        state: State::from_array(y),
    }
}

/// One validity quantity watched along the run: its first crossing of the
/// threshold, and its worst value and when.
#[derive(Debug, Clone, Copy)]
struct Watch {
    /// Time, value and gap at the first crossing.
    first: Option<(f64, f64, f64)>,
    worst: f64,
    worst_t: f64,
}

impl Watch {
    const NEW: Watch = Watch {
        first: None,
        worst: 0.0,
        worst_t: 0.0,
    };

    /// Observe `v` at `t`; `bad` says whether it is past the threshold and
    /// `worse(a, b)` whether `a` is worse than `b`.
    fn observe(&mut self, t: f64, v: f64, delta: f64, bad: bool, worse: fn(f64, f64) -> bool) {
        match self.first {
            None if bad => {
                self.first = Some((t, v, delta));
                self.worst = v;
                self.worst_t = t;
            }
            Some(_) if worse(v, self.worst) => {
                self.worst = v;
                self.worst_t = t;
            }
            _ => {}
        }
    }
}

/// `v` with `digits` decimals, or in full when the rounded text would not
/// show that `v` is beyond `threshold` (never "0.100 > 0.1").
fn beyond(v: f64, digits: usize, threshold: f64) -> String {
    let short = format!("{v:.digits$}");
    match short.parse::<f64>() {
        Ok(r) if r != threshold && (r - threshold).signum() == (v - threshold).signum() => short,
        _ => crate::format::num(v),
    }
}

/// Tracks warnings and the shape summary along accepted steps.
struct Recorder {
    params: crate::params::Params,
    shape: Shape,
    prev_dd_sign: f64,
    x_dot_sign: f64,
    negative_mass: Watch,
    tangential: Watch,
    deflection: Watch,
    lag: Watch,
    has_mass_matrix: bool,
    has_diagnostics: bool,
}

impl Recorder {
    fn new(p: &crate::params::Params, has_mass_matrix: bool, has_diagnostics: bool) -> Self {
        Self {
            has_mass_matrix,
            has_diagnostics,
            params: *p,
            shape: Shape {
                delta_min: f64::INFINITY,
                delta_max: f64::NEG_INFINITY,
                ..Shape::default()
            },
            prev_dd_sign: 0.0,
            x_dot_sign: 0.0,
            negative_mass: Watch::NEW,
            tangential: Watch::NEW,
            deflection: Watch::NEW,
            lag: Watch::NEW,
        }
    }

    fn reversal_pending(&self, y: &[f64; 6]) -> bool {
        self.shape.reversal_t.is_none() && self.x_dot_sign != 0.0 && y[4] * self.x_dot_sign < 0.0
    }

    fn observe<M: Model + ?Sized>(&mut self, model: &M, t: f64, y: &[f64; 6]) {
        let sh = &mut self.shape;
        sh.delta_min = sh.delta_min.min(y[0]);
        sh.delta_max = sh.delta_max.max(y[0]);
        let s = if y[3] > 0.0 {
            1.0
        } else if y[3] < 0.0 {
            -1.0
        } else {
            0.0
        };
        if s != 0.0 {
            if self.prev_dd_sign != 0.0 && s != self.prev_dd_sign {
                sh.delta_extrema += 1;
            }
            self.prev_dd_sign = s;
        }
        if self.x_dot_sign == 0.0 && y[4] != 0.0 {
            self.x_dot_sign = y[4].signum();
        }
        if self.params.kappa() == 0.0 || !self.has_diagnostics {
            return;
        }
        let less = |a: f64, b: f64| a < b;
        let more = |a: f64, b: f64| a > b;
        if let Some(lag) = model.lag_number(y) {
            self.lag.observe(t, lag, y[0], lag > LAG_WARN, more);
        }
        let Diagnostics::Asymptotic {
            m_z,
            one_minus_3a,
            deflection_ratio,
        } = model.diagnostics(&State::from_array(y))
        else {
            return;
        };
        if self.has_mass_matrix {
            self.negative_mass.observe(t, m_z, y[0], m_z < 0.0, less);
            self.tangential
                .observe(t, one_minus_3a, y[0], one_minus_3a < 0.0, less);
        }
        self.deflection.observe(
            t,
            deflection_ratio,
            y[0],
            deflection_ratio > DEFLECTION_WARN,
            more,
        );
    }

    /// The warnings, in the order they first happened.
    fn warnings(&self) -> Vec<Warning> {
        let mut out = Vec::new();
        if let Some((t, v, d)) = self.negative_mass.first {
            let w = &self.negative_mass;
            out.push(Warning {
                code: "negative_mass",
                t,
                message: format!(
                    "effective normal mass m_z = {} < 0 at T = {t:.4} (Delta = {d:.4} < Delta_c1): \
                     the asymptotic model is outside its validity (see docs/theory.md §6); \
                     lowest m_z = {} at T = {:.4}",
                    beyond(v, 4, 0.0),
                    beyond(w.worst, 4, 0.0),
                    w.worst_t
                ),
                worst: w.worst,
                worst_t: w.worst_t,
            });
        }
        if let Some((t, v, _)) = self.tangential.first {
            let w = &self.tangential;
            out.push(Warning {
                code: "negative_tangential_det",
                t,
                message: format!(
                    "1 - 3a = {} < 0 at T = {t:.4}; lowest {} at T = {:.4}",
                    beyond(v, 4, 0.0),
                    beyond(w.worst, 4, 0.0),
                    w.worst_t
                ),
                worst: w.worst,
                worst_t: w.worst_t,
            });
        }
        if let Some((t, v, _)) = self.deflection.first {
            let w = &self.deflection;
            out.push(Warning {
                code: "large_deflection",
                t,
                message: format!(
                    "deflection-to-gap ratio max|d|/Delta (kappa*max|P0|/Delta on the Winkler wall) = {} > {DEFLECTION_WARN} at T = {t:.4} \
                     (largest {} at T = {:.4}): the first-order expansion in kappa is doubtful",
                    beyond(v, 3, DEFLECTION_WARN),
                    beyond(w.worst, 3, DEFLECTION_WARN),
                    w.worst_t
                ),
                worst: w.worst,
                worst_t: w.worst_t,
            });
        }
        if let Some((t, v, _)) = self.lag.first {
            let w = &self.lag;
            out.push(Warning {
                code: "large_lag",
                t,
                message: format!(
                    "lag number tau max(|X_G'| / sqrt(Delta), |Delta'| / Delta) = {} > {LAG_WARN} at T = {t:.4} \
                     (largest {} at T = {:.4}): the wall's lag is not small and the expansion in tau \
                     is doubtful (docs/wall-laws.md)",
                    beyond(v, 3, LAG_WARN),
                    beyond(w.worst, 3, LAG_WARN),
                    w.worst_t
                ),
                worst: w.worst,
                worst_t: w.worst_t,
            });
        }
        out.sort_by(|a, b| a.t.total_cmp(&b.t));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A prediction whose error shrinks like `dt^2` (the captures) or like
    /// `dt`, the time still needed shrinking by 0.7 per step (the implicit
    /// approach fraction): the test says "settled" only once the error left
    /// is within the share of the tolerance, and at most a step later than
    /// an oracle that knew the error would.
    #[test]
    fn prediction_settles_only_within_its_share_of_the_tolerance() {
        let (t_arrive, rtol) = (6.4, 1e-8);
        let bound = ARRIVAL_SETTLE_SHARE * rtol * t_arrive;
        for power in [1, 2] {
            let err = |dt: f64| 0.03 * dt.powi(power);
            let (mut dt_prev, mut dt) = (5e-4, 3.5e-4);
            let mut oracle = None;
            let mut k = 0;
            let settled_at = loop {
                let (t, t_prev) = (t_arrive - dt, t_arrive - dt_prev);
                let (pred, pred_prev) = (t_arrive + err(dt), t_arrive + err(dt_prev));
                if oracle.is_none() && err(dt) <= bound {
                    oracle = Some(k);
                }
                if prediction_settled(t, pred - t, pred_prev, pred_prev - t_prev, rtol) {
                    break k;
                }
                (dt_prev, dt) = (dt, 0.7 * dt);
                k += 1;
                assert!(k < 200, "never settled (power {power})");
            };
            assert!(err(dt) <= bound, "power {power}: error {:e}", err(dt));
            let oracle = oracle.expect("the oracle settles first");
            assert!(
                settled_at <= oracle + 1,
                "power {power}: {settled_at} vs {oracle}"
            );
        }
        // Not settled while the time still needed is long or not shrinking.
        assert!(!prediction_settled(1.0, 2e-3, 1.0, 3e-3, 1e-8));
        assert!(!prediction_settled(1.0, 1e-5, 1.0 - 1e-5, 1e-5, 1e-8));
    }
}
