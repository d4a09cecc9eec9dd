//! Outcome classes of a run, for sweeps and phase diagrams.
//!
//! [`classify`] is a pure function of the stop, the shape summary and the
//! parameters. Precedence (decided here, documented in `docs/sweeps.md`): the
//! class says how the run **ended**; a reversal of `X_G'` on the way is kept in
//! the separate `reversed` flag (and its time), so a reversal that later
//! crashes is `singular_crash` with `reversed = 1` (Fig. 6). The class
//! `reversal` is given only when the run reversed and then reached the end
//! time without a terminal event and without converging to steady sliding
//! (it replaces `still_running` there).

use crate::error::Error;
use crate::full::WallLaw;
use crate::params::{Params, State};
use crate::solve::{Block, ModelKind, Run, Shape, SingularKind, Stop, StopReason};
use serde::{Deserialize, Serialize};

/// How a trajectory ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Fell onto a singular height with the velocity diverging (docs/theory.md §4).
    SingularCrash,
    /// Reached a singular height gently, slaved to the sliding branch (docs/theory.md §4).
    SingularWhileSliding,
    /// At the end time, within tolerance of the terminal state
    /// `(U_inf, Delta_inf)` of Eqs. (ssv), (ssh), with `|Delta'|` small.
    SteadySliding,
    /// `Delta > 1/epsilon`: lubrication lost.
    LiftOff,
    /// `Delta` reached the contact floor.
    Contact,
    /// The velocities ran away far from every singular height and from the
    /// floor (a run-away of the model's own nonlinear terms, e.g. the
    /// order-reduced model's `-21 Delta'^2` term): [`StopReason::BlowUp`].
    BlowUp,
    /// The wall deflection steepened into a front the grid does not
    /// resolve (full model on the incompressible layer):
    /// [`StopReason::DeflectionFront`].
    DeflectionFront,
    /// `X_G'` changed sign and the run reached the end time without another class.
    Reversal,
    /// Reached the end time, not at the terminal state.
    StillRunning,
    /// The integrator gave up (step-size collapse away from every singular
    /// height, or too many steps); `t_stop` is where it was.
    SolverFailure,
}

impl Outcome {
    /// Every class, in legend order.
    pub const ALL: [Outcome; 10] = [
        Outcome::SingularCrash,
        Outcome::SingularWhileSliding,
        Outcome::SteadySliding,
        Outcome::LiftOff,
        Outcome::Contact,
        Outcome::BlowUp,
        Outcome::DeflectionFront,
        Outcome::Reversal,
        Outcome::StillRunning,
        Outcome::SolverFailure,
    ];

    /// Name in CSV and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::SingularCrash => "singular_crash",
            Outcome::SingularWhileSliding => "singular_while_sliding",
            Outcome::SteadySliding => "steady_sliding",
            Outcome::LiftOff => "lift_off",
            Outcome::Contact => "contact",
            Outcome::BlowUp => "blow_up",
            Outcome::DeflectionFront => "deflection_front",
            Outcome::Reversal => "reversal",
            Outcome::StillRunning => "still_running",
            Outcome::SolverFailure => "solver_failure",
        }
    }

    /// Parse a name written by [`Outcome::name`].
    pub fn from_name(s: &str) -> Option<Outcome> {
        Outcome::ALL.into_iter().find(|o| o.name() == s)
    }
}

/// Tolerances of [`classify`]. Defaults: relative `1e-3` on `X_G'` vs `U_inf`
/// and on `Delta` vs `Delta_inf`, and `|Delta'| <= 1e-3 Delta_inf`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClassifyOptions {
    /// Relative tolerance on the speed and the height. Default `1e-3`.
    pub steady_rtol: f64,
    /// Bound on `|Delta'| / Delta_inf`. Default `1e-3`.
    pub steady_delta_dot: f64,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        Self {
            steady_rtol: 1e-3,
            steady_delta_dot: 1e-3,
        }
    }
}

/// Is `s` within tolerance of the terminal steady sliding state? Only models
/// with a compliant wall have one (the rigid wall has no Eq. (ssv)). For the
/// asymptotic models it is `(U_inf, Delta_inf)` of Eqs. (ssv), (ssh) (their
/// analogue on the incompressible layer, [`crate::closed_form::steady_sliding_on`],
/// and the fixed point of [`crate::model::KelvinVoigtAsymptotic`] on a Kelvin–Voigt wall); for the
/// full model, its own terminal state on its wall `wall`
/// ([`crate::full::terminal_sliding_on`] on the default grid), which differs
/// from (ssh) by tens of per cent at kappa = 0.1 on the Winkler wall.
pub fn is_steady(
    s: &State,
    p: &Params,
    model: ModelKind,
    wall: &WallLaw,
    o: &ClassifyOptions,
) -> bool {
    let target = match model {
        ModelKind::Rigid => None,
        ModelKind::Full => full_terminal(p, wall),
        _ => match wall {
            WallLaw::KelvinVoigt { tau } => crate::model::KelvinVoigtAsymptotic::new(*p, *tau)
                .terminal_sliding()
                .map(|(u, d, _)| (u, d)),
            _ => crate::closed_form::steady_sliding_on(
                crate::geometry::Coefficients::on_wall(wall).unwrap_or(&crate::geometry::CYLINDER),
                p,
            ),
        },
    };
    let Some((u, d)) = target else {
        return false;
    };
    ((s.x_g_dot - u) / u).abs() <= o.steady_rtol
        && ((s.delta - d) / d).abs() <= o.steady_rtol
        && s.delta_dot.abs() <= o.steady_delta_dot * d
}

/// The full model's terminal state `(U_inf, Delta_inf)` on the default grid,
/// remembered per thread for the last parameters asked (a sweep classifies
/// many runs with the same parameters; one solve costs as much as several
/// trajectories).
fn full_terminal(p: &Params, wall: &WallLaw) -> Option<(f64, f64)> {
    use std::cell::RefCell;
    type Memo = Option<((Params, WallLaw), Option<(f64, f64)>)>;
    thread_local! {
        static LAST: RefCell<Memo> = const { RefCell::new(None) };
    }
    LAST.with(|m| {
        if let Some((q, t)) = *m.borrow() {
            if q == (*p, *wall) {
                return t;
            }
        }
        let t = crate::full::terminal_sliding_on(wall, p, &crate::full::GridOptions::default())
            .ok()
            .map(|t| (t.x_dot, t.delta));
        *m.borrow_mut() = Some(((*p, *wall), t));
        t
    })
}

/// Classify a finished run (pure function; see the module docs for the
/// precedence of a reversal).
pub fn classify(
    stop: &Stop,
    shape: &Shape,
    p: &Params,
    model: ModelKind,
    wall: &WallLaw,
    o: &ClassifyOptions,
) -> Outcome {
    match stop.reason {
        StopReason::Singularity { kind, .. } => match kind {
            SingularKind::Crash => Outcome::SingularCrash,
            SingularKind::WhileSliding => Outcome::SingularWhileSliding,
        },
        StopReason::Contact { .. } => Outcome::Contact,
        StopReason::LubricationLost { .. } => Outcome::LiftOff,
        StopReason::BlowUp { .. } => Outcome::BlowUp,
        StopReason::DeflectionFront { .. } => Outcome::DeflectionFront,
        StopReason::EndTime => {
            if is_steady(&stop.state, p, model, wall, o) {
                Outcome::SteadySliding
            } else if shape.reversal_t.is_some() {
                Outcome::Reversal
            } else {
                Outcome::StillRunning
            }
        }
    }
}

/// One row of a sweep's results: the class and what is needed to read it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// Outcome class.
    pub outcome: Outcome,
    /// The singular block and height for singular stops.
    pub singular: Option<(Block, f64)>,
    /// Stop time (or where the integrator gave up).
    pub t_stop: f64,
    /// Final state (for a solver failure, the last state reached; absent
    /// when the run could not start).
    pub state: Option<State>,
    /// Local extrema of `Delta` (oscillations).
    pub delta_extrema: usize,
    /// First sign change of `X_G'`, if any.
    pub reversal_t: Option<f64>,
    /// Number of validity warnings.
    pub warnings: usize,
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub rhs_evals: usize,
}

/// CSV columns written after the axis columns, in order.
pub const RECORD_COLUMNS: [&str; 17] = [
    "outcome",
    "singular_block",
    "singular_height",
    "t_stop",
    "delta",
    "x_g",
    "theta",
    "delta_dot",
    "x_g_dot",
    "theta_dot",
    "delta_extrema",
    "reversed",
    "reversal_t",
    "warnings",
    "steps",
    "rhs_evals",
    "error",
];

/// The number format of CSV fields: [`crate::format::num`] (kept under this
/// name for existing callers).
pub fn csv_num(x: f64) -> String {
    crate::format::num(x)
}

impl Record {
    /// The record of a finished run.
    pub fn from_run(r: &Run, model: ModelKind, wall: &WallLaw, o: &ClassifyOptions) -> Record {
        let t = &r.trajectory;
        let singular = match t.stop.reason {
            StopReason::Singularity { block, height, .. } => Some((block, height)),
            _ => None,
        };
        Record {
            outcome: classify(&t.stop, &r.shape, &t.params, model, wall, o),
            singular,
            t_stop: t.stop.t,
            state: Some(t.stop.state),
            delta_extrema: r.shape.delta_extrema,
            reversal_t: r.shape.reversal_t,
            warnings: t.warnings.len(),
            steps: t.stats.steps,
            rhs_evals: t.stats.rhs_evals,
        }
    }

    /// The record of a run whose integrator failed.
    pub fn from_error(e: &Error) -> Record {
        if let Error::SolverFailed {
            t,
            steps,
            rhs_evals,
            state,
            ..
        } = *e
        {
            return Record {
                outcome: Outcome::SolverFailure,
                singular: None,
                t_stop: t,
                state: Some(state),
                delta_extrema: 0,
                reversal_t: None,
                warnings: 0,
                steps,
                rhs_evals,
            };
        }
        let t_stop = match *e {
            Error::StepSizeTooSmall { t, .. } | Error::TooManySteps { t, .. } => t,
            _ => f64::NAN,
        };
        Record {
            outcome: Outcome::SolverFailure,
            singular: None,
            t_stop,
            state: None,
            delta_extrema: 0,
            reversal_t: None,
            warnings: 0,
            steps: 0,
            rhs_evals: 0,
        }
    }

    /// The fields of [`RECORD_COLUMNS`] as CSV text (no newline), as
    /// [`super::table::ResultFields::to_csv`] writes them. `error` is the
    /// solver's message for a failure (quoted when it holds a comma or a
    /// quote), else empty.
    pub fn csv_fields(&self, error: Option<&Error>) -> String {
        super::table::ResultFields::new(self, error).to_csv()
    }
}

/// Run one point and give its record and CSV fields (never an error: solver
/// failures become [`Outcome::SolverFailure`]).
pub fn evaluate(base: &super::Base, o: &ClassifyOptions) -> (Record, String) {
    let (rec, e) = evaluate_record(base, o);
    let f = rec.csv_fields(e.as_ref());
    (rec, f)
}

/// Run one point: its record, and the solver's error for a failure (never
/// an error itself: solver failures become [`Outcome::SolverFailure`]).
pub fn evaluate_record(base: &super::Base, o: &ClassifyOptions) -> (Record, Option<Error>) {
    match base.run() {
        Ok(r) => (Record::from_run(&r, base.model, &base.full.wall, o), None),
        Err(e) => (Record::from_error(&e), Some(e)),
    }
}

/// [`evaluate_record`] for many points, in order: the points of the
/// asymptotic model (not on a Kelvin–Voigt wall, with DOP853 or the
/// automatic method) are integrated together by the batch integrator
/// ([`crate::solve::batch`]), which gives the same runs bit for bit; the
/// others one by one.
pub fn evaluate_records(
    bases: &[super::Base],
    o: &ClassifyOptions,
) -> Vec<(Record, Option<Error>)> {
    use crate::solve::batch::{run_batch_default, Job};
    let mut out: Vec<Option<(Record, Option<Error>)>> = vec![None; bases.len()];
    let mut jobs = Vec::new();
    let mut at = Vec::new();
    for (i, b) in bases.iter().enumerate() {
        if !batchable(b) {
            out[i] = Some(evaluate_record(b, o));
            continue;
        }
        match b.validate() {
            Err(e) => out[i] = Some((Record::from_error(&e), Some(e))),
            Ok(()) => {
                jobs.push(Job {
                    model: crate::model::Asymptotic::on(b.params, b.wall_coefficients()),
                    initial: b.initial,
                    opts: b.opts.clone(),
                });
                at.push(i);
            }
        }
    }
    for (r, i) in run_batch_default(&jobs).into_iter().zip(at) {
        let b = &bases[i];
        out[i] = Some(match r {
            Ok(r) => (Record::from_run(&r, b.model, &b.full.wall, o), None),
            Err(e) => (Record::from_error(&e), Some(e)),
        });
    }
    out.into_iter()
        .zip(bases)
        .map(|(r, b)| r.unwrap_or_else(|| evaluate_record(b, o)))
        .collect()
}

/// Whether the batch integrator takes this point (see [`evaluate_records`]).
fn batchable(b: &super::Base) -> bool {
    b.model == ModelKind::Asymptotic
        && !matches!(b.full.wall, WallLaw::KelvinVoigt { .. })
        && b.opts.method != crate::solve::Method::Radau5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_form::{delta_inf, u_inf};
    use crate::solve::{Output, SolveOptions};
    use crate::sweep::Base;
    use crate::Preset;

    fn stop(reason: StopReason, state: State) -> Stop {
        Stop {
            t: 1.0,
            reason,
            state,
        }
    }

    fn fig7() -> Params {
        Preset::Fig7.case().params
    }

    #[test]
    fn classes_from_stop_reasons() {
        let p = fig7();
        let o = ClassifyOptions::default();
        let sh = Shape::default();
        let s = State {
            delta: 0.62,
            ..Default::default()
        };
        let sing = |kind| StopReason::Singularity {
            block: Block::Normal,
            height: 0.62,
            kind,
        };
        let c = |r| {
            classify(
                &stop(r, s),
                &sh,
                &p,
                ModelKind::Asymptotic,
                &WallLaw::Winkler,
                &o,
            )
        };
        assert_eq!(c(sing(SingularKind::Crash)), Outcome::SingularCrash);
        assert_eq!(
            c(sing(SingularKind::WhileSliding)),
            Outcome::SingularWhileSliding
        );
        assert_eq!(c(StopReason::Contact { floor: 0.0 }), Outcome::Contact);
        assert_eq!(
            c(StopReason::LubricationLost { threshold: 10.0 }),
            Outcome::LiftOff
        );
        assert_eq!(c(StopReason::BlowUp { speed: 1e9 }), Outcome::BlowUp);
        assert_eq!(c(StopReason::EndTime), Outcome::StillRunning);
        // A reversal does not override a terminal event ...
        let rev = Shape {
            reversal_t: Some(0.4),
            ..Shape::default()
        };
        assert_eq!(
            classify(
                &stop(sing(SingularKind::Crash), s),
                &rev,
                &p,
                ModelKind::Asymptotic,
                &WallLaw::Winkler,
                &o
            ),
            Outcome::SingularCrash
        );
        // ... but replaces still_running at the end time.
        assert_eq!(
            classify(
                &stop(StopReason::EndTime, s),
                &rev,
                &p,
                ModelKind::Asymptotic,
                &WallLaw::Winkler,
                &o
            ),
            Outcome::Reversal
        );
    }

    #[test]
    fn steady_sliding_tolerance() {
        // Fig. 7: U_inf ~ 1.72, Delta_inf ~ 0.524 (Eqs. (ssv), (ssh)).
        let p = fig7();
        let (u, d) = (u_inf(&p).unwrap(), delta_inf(&p).unwrap());
        assert!((u - 1.72).abs() < 0.01 && (d - 0.524).abs() < 1e-3);
        let o = ClassifyOptions::default();
        let at = |du: f64, dd: f64, ddot: f64| {
            let s = State {
                delta: d * (1.0 + dd),
                x_g_dot: u * (1.0 + du),
                delta_dot: ddot,
                ..Default::default()
            };
            classify(
                &stop(StopReason::EndTime, s),
                &Shape::default(),
                &p,
                ModelKind::OrderReduced,
                &WallLaw::Winkler,
                &o,
            )
        };
        assert_eq!(at(0.0, 0.0, 0.0), Outcome::SteadySliding);
        assert_eq!(at(9e-4, -9e-4, 4e-4), Outcome::SteadySliding);
        assert_eq!(at(2e-3, 0.0, 0.0), Outcome::StillRunning);
        assert_eq!(at(0.0, -2e-3, 0.0), Outcome::StillRunning);
        assert_eq!(at(0.0, 0.0, 1e-3), Outcome::StillRunning);
        // The rigid wall has no terminal sliding state.
        let s = State {
            delta: d,
            x_g_dot: u,
            ..Default::default()
        };
        assert_eq!(
            classify(
                &stop(StopReason::EndTime, s),
                &Shape::default(),
                &p,
                ModelKind::Rigid,
                &WallLaw::Winkler,
                &o
            ),
            Outcome::StillRunning
        );
    }

    fn preset_record(p: Preset) -> Record {
        let c = p.case();
        let base = Base::new(
            ModelKind::Asymptotic,
            c.params,
            c.initial,
            SolveOptions {
                t_end: c.t_end,
                output: Output::EndsOnly,
                ..Default::default()
            },
        );
        evaluate(&base, &ClassifyOptions::default()).0
    }

    #[test]
    fn steep_incline_settles_at_the_closed_form_terminal_state() {
        // At alpha = 60 deg (Fig. 5 otherwise), Delta_inf ~ 0.708 lies above
        // Delta_c1 ~ 0.620, so steady sliding is reachable; Eqs. (ssv), (ssh)
        // are exact fixed points of (tdirect).
        let c = Preset::Fig5Fast.case();
        let base = Base::new(
            ModelKind::Asymptotic,
            c.params,
            c.initial,
            SolveOptions {
                t_end: 200.0,
                output: Output::EndsOnly,
                rtol: 1e-8,
                atol: 1e-10,
                ..Default::default()
            },
        )
        .with(&[(crate::sweep::Axis::AlphaDeg, 60.0)])
        .unwrap();
        let rec = evaluate(&base, &ClassifyOptions::default()).0;
        assert_eq!(rec.outcome, Outcome::SteadySliding);
        let s = rec.state.unwrap();
        let p = base.params;
        assert!((s.x_g_dot / u_inf(&p).unwrap() - 1.0).abs() < 1e-4, "{s:?}");
        assert!(
            (s.delta / delta_inf(&p).unwrap() - 1.0).abs() < 1e-4,
            "{s:?}"
        );
        assert!(delta_inf(&p).unwrap() > 0.70);
    }

    #[test]
    fn figure_presets_are_classified_as_the_paper_describes() {
        // Fig. 5 slow (X_G'(0) = 2.1 < U_c ~ 2.30): sedimentation, a crash
        // onto Delta_c1 = (15 kappa xi / 8)^(2/7) ~ 0.6198 at T ~ 1.268.
        let slow = preset_record(Preset::Fig5Slow);
        assert_eq!(slow.outcome, Outcome::SingularCrash);
        let (block, h) = slow.singular.unwrap();
        assert_eq!(block, Block::Normal);
        assert!((h - (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0)).abs() < 1e-12);
        assert!((slow.t_stop - 1.268).abs() < 1e-3, "{}", slow.t_stop);
        // Fig. 5 fast (2.5 > U_c): slides first; not a crash.
        let fast = preset_record(Preset::Fig5Fast);
        assert_ne!(fast.outcome, Outcome::SingularCrash);
        assert_eq!(fast.outcome, Outcome::SingularWhileSliding);
        assert!(fast.t_stop > 5.0);
        // Fig. 6: X_G' changes sign (reversal), then the tangential block
        // blows up.
        let f6 = preset_record(Preset::Fig6);
        assert!(f6.reversal_t.is_some_and(|t| t > 0.3 && t < 0.45));
        assert_eq!(f6.outcome, Outcome::SingularCrash);
        assert_eq!(f6.singular.unwrap().0, Block::Tangential);
        let row = f6.csv_fields(None);
        assert!(
            row.starts_with("singular_crash,tangential,0.228652525963"),
            "{row}"
        );
        assert_eq!(row.split(',').count(), RECORD_COLUMNS.len());
    }

    /// The batch path of a sweep gives the records of the scalar one, row
    /// for row (same classes, stop times, states, counts): Fig. 5 rows
    /// across the crash threshold (crashes, captures, runs to the end), and
    /// rows the batch does not take (rigid model, Kelvin-Voigt wall, RADAU5)
    /// or that cannot run, mixed in.
    #[test]
    fn batch_records_equal_the_scalar_records() {
        let base = crate::sweep::plan::tests::fig5_base();
        let mut bases: Vec<Base> = (0..=24)
            .map(|i| {
                let mut b = base
                    .with(&[(crate::sweep::Axis::XDot0, 5.0 * i as f64 / 24.0)])
                    .unwrap();
                b.opts.t_end = 50.0;
                b.opts.rtol = 1e-8;
                b.opts.atol = 1e-10;
                b
            })
            .collect();
        let mut rigid = bases[3].clone();
        rigid.model = ModelKind::Rigid;
        let mut kv = bases[12].clone();
        kv.full.wall = WallLaw::KelvinVoigt { tau: 0.1 };
        let mut radau = bases[13].clone();
        radau.opts.method = crate::solve::Method::Radau5;
        let mut bad = bases[14].clone();
        bad.opts.contact_floor = 10.0;
        for (at, b) in [(2, rigid), (7, kv), (11, radau), (20, bad)] {
            bases.insert(at, b);
        }
        let o = ClassifyOptions::default();
        let got = evaluate_records(&bases, &o);
        let want: Vec<_> = bases.iter().map(|b| evaluate_record(b, &o)).collect();
        assert_eq!(got.len(), want.len());
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            // (a run that cannot start has no stop time: NaN, never equal)
            if w.0.t_stop.is_nan() {
                assert!(g.0.t_stop.is_nan() && g.0.outcome == w.0.outcome && g.1 == w.1);
            } else {
                assert_eq!(g, w, "row {i}");
            }
            assert_eq!(g.0.csv_fields(g.1.as_ref()), w.0.csv_fields(w.1.as_ref()));
        }
        let classes: std::collections::BTreeSet<Outcome> =
            want.iter().map(|r| r.0.outcome).collect();
        for c in [
            Outcome::SingularCrash,
            Outcome::SingularWhileSliding,
            Outcome::SolverFailure,
        ] {
            assert!(classes.contains(&c), "{c:?} missing: {classes:?}");
        }
    }
}
