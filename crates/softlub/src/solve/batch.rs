//! Many runs of the asymptotic model at once: [`run_batch`] advances `L`
//! of them in lock-step in the SIMD lanes of `lanes::Dop853Lanes`, each lane
//! with its own step control and its own run driver (events, stops, shape,
//! warnings), and gives the same runs as [`super::run`] does one by one.
//!
//! A lane is refilled with the next run as soon as its run ends. A run leaves
//! the lanes for the scalar path ([`AutoStepper`] and the driver's own loop)
//! from its present state, with the stages of its last step, whenever the
//! batch cannot take its next step the same way:
//!
//! - it turned stiff ([`Method::Auto`] switches to RADAU5),
//! - its last step needs the dense output (a sample due, a reversal of
//!   `X_G'` to locate, the gap leaving the lubricated range),
//! - it asks for another method than DOP853 or [`Method::Auto`].
//!
//! Every lane does the arithmetic of the scalar DOP853 in the same order, so
//! the runs are the same bit for bit, whatever the lane count and the order
//! in which the lanes are filled.

use super::auto::{AutoStepper, Stiffness};
use super::lanes::{Dop853Lanes, Round};
use super::options::{Method, SolveOptions};
use super::run::{Driver, Run, Start};
use crate::error::{Error, Result};
use crate::model::{Asymptotic, AsymptoticLanes};
use crate::params::InitialState;

/// Lanes [`run_batch_default`] uses: measured fastest on AVX2 and AVX-512
/// hardware (BENCHMARKS.md, the Fig. 5 asymptotic sweep).
pub const DEFAULT_LANES: usize = 8;

/// One run of a batch: the model, where it starts and how to integrate it.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// The model (its parameters and wall).
    pub model: Asymptotic,
    /// Initial state.
    pub initial: InitialState,
    /// Options, as for [`super::run`].
    pub opts: SolveOptions,
}

/// A run in a lane: its index in the batch, its driver and the stiffness
/// count of [`AutoStepper`].
struct Lane<'a> {
    job: usize,
    driver: Box<Driver<'a, Asymptotic>>,
    method: Method,
    stiffness: Stiffness,
    /// A step is begun and not yet accepted.
    in_step: bool,
}

/// [`run_batch`] with [`DEFAULT_LANES`] lanes.
pub fn run_batch_default(jobs: &[Job]) -> Vec<Result<Run>> {
    run_batch::<DEFAULT_LANES>(jobs)
}

/// Integrate every job, `L` at a time in lock-step; element `i` of the
/// result is what [`super::run`] gives for `jobs[i]` (the same run, bit for
/// bit, and the same errors).
pub fn run_batch<const L: usize>(jobs: &[Job]) -> Vec<Result<Run>> {
    let mut out: Vec<Option<Result<Run>>> = (0..jobs.len()).map(|_| None).collect();
    let mut queue = 0..jobs.len();
    let mut lanes: [Option<Lane<'_>>; L] = std::array::from_fn(|_| None);
    // Built on the first run that enters the lanes.
    let mut ints: Option<Dop853Lanes<L>> = None;
    let mut rhs: Option<AsymptoticLanes<L>> = None;
    let (mut lo, mut hi, mut t_bound) = ([0.0; L], [f64::INFINITY; L], [0.0; L]);
    loop {
        for l in 0..L {
            loop {
                let Some(lane) = lanes[l].as_mut() else {
                    // Refill from the queue; runs that end at once or need
                    // the scalar path are done here.
                    let Some(j) = queue.next() else { break };
                    let job = &jobs[j];
                    match Driver::start(&job.model, job.initial, &job.opts) {
                        Err(e) => out[j] = Some(Err(e)),
                        Ok(Start::Done(r)) => out[j] = Some(Ok(r)),
                        Ok(Start::Running(driver, ode)) => match ode.as_dop853() {
                            Some((d, stiffness)) => {
                                let ints = ints.get_or_insert_with(|| Dop853Lanes::new(d));
                                ints.load(l, d);
                                rhs.get_or_insert_with(|| AsymptoticLanes::splat(&job.model))
                                    .set(l, &job.model);
                                (lo[l], hi[l], t_bound[l]) = (driver.lo, driver.hi, job.opts.t_end);
                                lanes[l] = Some(Lane {
                                    job: j,
                                    driver,
                                    method: job.opts.method,
                                    stiffness,
                                    in_step: false,
                                });
                            }
                            None => out[j] = Some((*driver).run_from(ode)),
                        },
                    }
                    continue;
                };
                if lane.in_step {
                    break;
                }
                let ints = ints.as_mut().expect("a lane is filled");
                if lane.stiffness.pending() {
                    // RADAU5 takes over, for good or on trial: the step on
                    // the scalar path, and back into the lane if DOP853
                    // takes the next one.
                    let Some(lane) = lanes[l].take() else { break };
                    lanes[l] = scalar_step(lane, ints, l, &mut out);
                    continue;
                }
                let c = ints.counters[l];
                match lane
                    .driver
                    .before_step(ints.t[l], &ints.y(l), &ints.f(l), c, false)
                {
                    Ok(h_max) => {
                        ints.begin(l, h_max);
                        lane.in_step = true;
                        break;
                    }
                    Err(e) => {
                        out[lane.job] = Some(Err(e));
                        lanes[l] = None;
                    }
                }
            }
        }
        let active: [bool; L] = std::array::from_fn(|l| lanes[l].is_some());
        if !active.iter().any(|&a| a) {
            break;
        }
        let (Some(ints), Some(rhs)) = (ints.as_mut(), rhs.as_ref()) else {
            break;
        };
        let rounds = ints.round(rhs, &lo, &hi, &active, &t_bound);
        for (l, round) in rounds.into_iter().enumerate() {
            let Some(lane) = lanes[l].as_mut() else {
                continue;
            };
            match round {
                Round::Idle | Round::Rejected => {}
                Round::TooSmall { t, h } => {
                    let (y, c) = (ints.y(l), ints.counters[l]);
                    let r = lane
                        .driver
                        .step_failed(Error::StepSizeTooSmall { t, h }, t, &y, c);
                    out[lane.job] = Some(r);
                    lanes[l] = None;
                }
                Round::Accepted => {
                    lane.in_step = false;
                    if lane.method == Method::Auto {
                        lane.stiffness.observe(ints.h_lambda(l));
                    }
                    let (t, y) = (ints.t[l], ints.y(l));
                    if lane.driver.needs_dense(t, &y) {
                        let Some(lane) = lanes[l].take() else {
                            continue;
                        };
                        let job = lane.job;
                        let (method, stiffness) = (lane.method, lane.stiffness);
                        let mut driver = lane.driver;
                        let mut ode =
                            AutoStepper::from_dop853(method, ints.to_dop853(l), stiffness);
                        out[job] = Some(match driver.after_step(&mut ode) {
                            Some(r) => r,
                            None => (*driver).run_from(ode),
                        });
                    } else if let Some(r) =
                        lane.driver
                            .after_step_plain(t, &y, &ints.f(l), ints.counters[l])
                    {
                        out[lane.job] = Some(r);
                        lanes[l] = None;
                    }
                }
            }
        }
    }
    out.into_iter()
        .map(|r| {
            r.unwrap_or_else(|| {
                Err(Error::Inconsistent(
                    "a batch run was not finished (internal error)".into(),
                ))
            })
        })
        .collect()
}

/// One step of lane `l` on the scalar path ([`Driver::advance`]: the switch
/// to RADAU5 or the trial of it that is due); the lane back, reloaded, if
/// DOP853 takes the next step, or else the run finished on the scalar path
/// into `out`.
fn scalar_step<'a, const L: usize>(
    lane: Lane<'a>,
    ints: &mut Dop853Lanes<L>,
    l: usize,
    out: &mut [Option<Result<Run>>],
) -> Option<Lane<'a>> {
    let Lane {
        job,
        mut driver,
        method,
        stiffness,
        ..
    } = lane;
    let mut ode = AutoStepper::from_dop853(method, ints.to_dop853(l), stiffness);
    if let Some(r) = driver.advance(&mut ode, &mut driver.rhs()) {
        out[job] = Some(r);
        return None;
    }
    let Some((d, stiffness)) = ode.next_dop853() else {
        out[job] = Some((*driver).run_from(ode));
        return None;
    };
    ints.load(l, &d);
    Some(Lane {
        job,
        driver,
        method,
        stiffness,
        in_step: false,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{run, Output, StopReason};
    use crate::Preset;

    /// Fig. 5 rows (fast-release parameters, `X_G'(0)` across the crash
    /// threshold: crashes, captures, runs to the end time), some ending
    /// early (`t_end` 2), one sampled uniformly (dense output), one with
    /// DOP853 alone, one with RADAU5 and one that cannot start.
    fn jobs() -> Vec<Job> {
        let c = Preset::Fig5Fast.case();
        let model = Asymptotic::new(c.params);
        let opts = SolveOptions {
            t_end: 50.0,
            rtol: 1e-8,
            atol: 1e-10,
            output: Output::EndsOnly,
            ..Default::default()
        };
        let mut jobs: Vec<Job> = (0..=40)
            .map(|i| {
                let mut s = c.initial.state();
                s.x_g_dot = 5.0 * i as f64 / 40.0;
                Job {
                    model,
                    initial: InitialState::new(s).unwrap(),
                    opts: SolveOptions {
                        t_end: if i % 7 == 3 { 2.0 } else { 50.0 },
                        ..opts.clone()
                    },
                }
            })
            .collect();
        let first = jobs[20].clone();
        jobs.push(Job {
            opts: SolveOptions {
                output: Output::Uniform(11),
                ..first.opts.clone()
            },
            ..first.clone()
        });
        for method in [Method::Dop853, Method::Radau5] {
            jobs.push(Job {
                opts: SolveOptions {
                    method,
                    ..first.opts.clone()
                },
                ..first.clone()
            });
        }
        jobs.push(Job {
            opts: SolveOptions {
                contact_floor: 10.0,
                ..first.opts.clone()
            },
            ..first
        });
        jobs
    }

    fn scalar(jobs: &[Job]) -> Vec<Result<Run>> {
        jobs.iter()
            .map(|j| run(&j.model, j.initial, &j.opts))
            .collect()
    }

    /// Among the jobs are runs whose trial of RADAU5 fails and that go on in
    /// their lane (15 such returns at the default rtol 1e-10).
    #[test]
    fn batch_runs_are_the_scalar_runs_bit_for_bit() {
        let jobs = jobs();
        let want = scalar(&jobs);
        // The set covers every kind of end the sweep sees: crashes,
        // captures, runs to the end time.
        let reasons: Vec<String> = want
            .iter()
            .filter_map(|r| r.as_ref().ok())
            .map(|r| format!("{:?}", r.trajectory.stop.reason))
            .collect();
        for kind in ["Crash", "WhileSliding", "EndTime"] {
            assert!(
                reasons.iter().any(|r| r.contains(kind)),
                "{kind}: {reasons:?}"
            );
        }
        assert!(want.iter().any(|r| r.is_err()));
        assert!(want
            .iter()
            .any(|r| r
                .as_ref()
                .is_ok_and(|r| r.trajectory.stop.reason == StopReason::EndTime
                    && r.trajectory.stop.t == 2.0)));
        for (l, got) in [
            run_batch::<1>(&jobs),
            run_batch::<4>(&jobs),
            run_batch::<8>(&jobs),
        ]
        .into_iter()
        .enumerate()
        {
            assert_eq!(got.len(), want.len());
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                assert_eq!(g, w, "job {i}, lane variant {l}");
            }
        }
    }

    #[test]
    fn the_order_in_which_lanes_are_filled_changes_no_run() {
        let jobs = jobs();
        let want = run_batch::<4>(&jobs);
        let mut rev = jobs.clone();
        rev.reverse();
        let mut got = run_batch::<4>(&rev);
        got.reverse();
        assert_eq!(got, want);
        // interleaved: odd jobs first
        let order: Vec<usize> = (1..jobs.len())
            .step_by(2)
            .chain((0..jobs.len()).step_by(2))
            .collect();
        let shuffled: Vec<Job> = order.iter().map(|&i| jobs[i].clone()).collect();
        let got = run_batch::<8>(&shuffled);
        for (k, &i) in order.iter().enumerate() {
            assert_eq!(got[k], want[i], "job {i}");
        }
    }

    #[test]
    fn an_empty_batch_is_empty() {
        assert!(run_batch::<4>(&[]).is_empty());
    }
}
