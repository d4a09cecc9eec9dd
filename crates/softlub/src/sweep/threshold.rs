//! The sedimentation–sliding threshold, found by bisection on `X_G'(0)` and
//! compared with Eq. (tresh), `U_c = sqrt(15/2) sqrt(cos(alpha))`.

use super::classify::{evaluate, ClassifyOptions, Outcome};
use super::plan::Base;
use super::Axis;
use crate::closed_form::u_c;
use crate::error::{Error, Result};
use serde::Serialize;

/// Options of [`threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThresholdOptions {
    /// Lower end of the initial bracket; must crash. Default 0.
    pub lo: f64,
    /// Upper end of the initial bracket; doubled (up to `max_hi`) until it
    /// does not crash. Default `None`: `max(2 U_c, 1)`.
    pub hi: Option<f64>,
    /// Largest upper end tried. Default 1000.
    pub max_hi: f64,
    /// Absolute tolerance on the threshold speed: the bracket is narrowed
    /// until `hi - lo <= tol`, and its midpoint reported. Default `1e-6`.
    pub tol: f64,
}

impl Default for ThresholdOptions {
    fn default() -> Self {
        Self {
            lo: 0.0,
            hi: None,
            max_hi: 1000.0,
            tol: 1e-6,
        }
    }
}

/// The result of [`threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Threshold {
    /// The critical `X_G'(0)` (midpoint of the final bracket), if the bracket
    /// `[crash, not crash]` could be formed.
    pub u_threshold: Option<f64>,
    /// Eq. (tresh) for these parameters.
    pub u_c: f64,
    /// Final bracket: largest speed seen to crash ...
    pub lo: f64,
    /// ... and smallest seen not to.
    pub hi: f64,
    /// Outcome just above the threshold (at `hi`).
    pub hi_outcome: Outcome,
    /// Outcome at `lo`.
    pub lo_outcome: Outcome,
    /// Number of trajectories integrated (bracketing and bisection).
    pub bisection_steps: usize,
}

/// One scanned value and its threshold (a line of `softlub threshold`).
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdLine {
    /// The axis scanned.
    pub axis: Axis,
    /// Its value.
    pub value: f64,
    /// The base run with the value applied.
    pub base: Base,
    /// The bisection result.
    pub t: Threshold,
}

/// The JSON form of a [`ThresholdLine`] (`softlub threshold --json`); keys
/// in alphabetical order, absent numbers `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ThresholdSummary {
    /// Incline angle (radians).
    pub alpha: f64,
    /// Incline angle (degrees).
    pub alpha_deg: f64,
    /// Axis name.
    pub axis: &'static str,
    /// Trajectories integrated.
    pub bisection_steps: usize,
    /// Final bracket `[lo, hi]`.
    pub bracket: [f64; 2],
    /// Outcome at `hi`.
    pub outcome_above: &'static str,
    /// Outcome at `lo`.
    pub outcome_below: &'static str,
    /// `(u_threshold - u_c) / u_c`.
    pub relative_difference: Option<f64>,
    /// Requested tolerance.
    pub tolerance: f64,
    /// Eq. (tresh).
    pub u_c: f64,
    /// The numerical threshold.
    pub u_threshold: Option<f64>,
    /// The scanned value.
    pub value: f64,
}

impl ThresholdLine {
    /// The JSON summary; `tol` is the requested tolerance.
    pub fn summary(&self, tol: f64) -> ThresholdSummary {
        let alpha = self.base.params.alpha();
        let t = &self.t;
        ThresholdSummary {
            alpha,
            alpha_deg: alpha.to_degrees(),
            axis: self.axis.name(),
            bisection_steps: t.bisection_steps,
            bracket: [t.lo, t.hi],
            outcome_above: t.hi_outcome.name(),
            outcome_below: t.lo_outcome.name(),
            relative_difference: t.u_threshold.map(|u| (u - t.u_c) / t.u_c),
            tolerance: tol,
            u_c: t.u_c,
            u_threshold: t.u_threshold,
            value: self.value,
        }
    }
}

/// Bisect the initial tangential speed `X_G'(0)` that separates
/// [`Outcome::SingularCrash`] (below) from the other outcomes (above), for
/// the run `base` (whose own `X_G'(0)` is ignored).
///
/// # Errors
/// [`Error::InvalidParameter`] for `tol <= 0` or `lo < 0`, `hi <= lo`.
pub fn threshold(base: &Base, o: &ThresholdOptions, c: &ClassifyOptions) -> Result<Threshold> {
    if !(o.tol > 0.0 && o.tol.is_finite()) {
        return Err(Error::InvalidParameter {
            field: "tol",
            value: o.tol,
            allowed: "(0, inf)",
        });
    }
    if !(o.lo >= 0.0 && o.lo.is_finite()) {
        return Err(Error::InvalidParameter {
            field: "lo",
            value: o.lo,
            allowed: "[0, inf)",
        });
    }
    let uc = u_c(&base.params);
    let mut steps = 0;
    let mut outcome_at = |u: f64| -> Result<Outcome> {
        steps += 1;
        Ok(evaluate(&base.with(&[(Axis::XDot0, u)])?, c).0.outcome)
    };
    let mut lo = o.lo;
    let mut hi = o.hi.unwrap_or((2.0 * uc).max(1.0));
    if !(hi > lo && hi.is_finite()) {
        return Err(Error::InvalidParameter {
            field: "hi",
            value: hi,
            allowed: "above lo",
        });
    }
    let lo_outcome = outcome_at(lo)?;
    let mut hi_outcome = outcome_at(hi)?;
    if lo_outcome != Outcome::SingularCrash {
        return Ok(Threshold {
            u_threshold: None,
            u_c: uc,
            lo,
            hi,
            hi_outcome,
            lo_outcome,
            bisection_steps: steps,
        });
    }
    while hi_outcome == Outcome::SingularCrash && hi < o.max_hi {
        lo = hi;
        hi = (2.0 * hi).min(o.max_hi);
        hi_outcome = outcome_at(hi)?;
    }
    if hi_outcome == Outcome::SingularCrash {
        return Ok(Threshold {
            u_threshold: None,
            u_c: uc,
            lo,
            hi,
            hi_outcome,
            lo_outcome,
            bisection_steps: steps,
        });
    }
    while hi - lo > o.tol {
        let m = 0.5 * (lo + hi);
        if m <= lo || m >= hi {
            break;
        }
        let om = outcome_at(m)?;
        if om == Outcome::SingularCrash {
            lo = m;
        } else {
            hi = m;
            hi_outcome = om;
        }
    }
    Ok(Threshold {
        u_threshold: Some(0.5 * (lo + hi)),
        u_c: uc,
        lo,
        hi,
        hi_outcome,
        lo_outcome: Outcome::SingularCrash,
        bisection_steps: steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::{ModelKind, Output, SolveOptions};
    use crate::Preset;

    fn fig5() -> Base {
        let c = Preset::Fig5Fast.case();
        Base::new(
            ModelKind::Asymptotic,
            c.params,
            c.initial,
            SolveOptions {
                t_end: c.t_end,
                output: Output::EndsOnly,
                rtol: 1e-8,
                atol: 1e-10,
                ..Default::default()
            },
        )
    }

    #[test]
    fn fig5_threshold_lies_between_the_two_figure_speeds() {
        let b = fig5();
        let o = ThresholdOptions {
            tol: 1e-4,
            ..Default::default()
        };
        let t = threshold(&b, &o, &ClassifyOptions::default()).unwrap();
        let u = t.u_threshold.unwrap();
        // Fig. 5: 2.1 crashes, 2.5 slides; U_c = sqrt(7.5 cos(pi/4)) ~ 2.303.
        assert!(u > 2.1 && u < 2.5, "{u}");
        assert!((t.u_c - 2.3029).abs() < 1e-3);
        assert!(t.hi - t.lo <= 1e-4);
        assert_eq!(t.hi_outcome, Outcome::SingularWhileSliding);
    }

    #[test]
    fn every_speed_near_the_threshold_gets_a_class() {
        let b = fig5();
        let o = ThresholdOptions {
            tol: 1e-3,
            ..Default::default()
        };
        let t = threshold(&b, &o, &ClassifyOptions::default()).unwrap();
        let u = t.u_threshold.unwrap();
        let mut crash = 0;
        for k in 0..=40 {
            let v = u * (0.95 + 0.1 * k as f64 / 40.0);
            let (rec, _) = evaluate(&b.with(&[(Axis::XDot0, v)]).unwrap(), &Default::default());
            assert_ne!(rec.outcome, Outcome::SolverFailure, "at {v}");
            assert!(rec.state.is_some_and(|s| s.delta.is_finite()));
            // Monotone: crashes below the bracket, none above it.
            if v <= t.lo || v >= t.hi {
                assert_eq!(rec.outcome == Outcome::SingularCrash, v < u, "at {v}");
            }
            crash += usize::from(rec.outcome == Outcome::SingularCrash);
        }
        assert!(crash > 10 && crash < 30);
    }
}
