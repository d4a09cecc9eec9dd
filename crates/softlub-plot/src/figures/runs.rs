//! Integrating the figures' cases, and small accessors on their runs.

/// What every figure file uses.
pub(super) mod prelude {
    pub(in crate::figures) use super::super::{PaperFigure, Row, Section};
    pub(in crate::figures) use super::*;
    pub(crate) use crate::chart::{Curve, Figure, Model, Panel, RefLine, Rgb};
    pub(crate) use crate::error::Result;
    pub(crate) use crate::panels::{
        end_mark, fmt, params_line, series, singular_words, stop_sentence,
    };
    pub(crate) use crate::text::number;
    pub(crate) use softlub::closed_form::{
        decay_time, delta_eq, delta_inf, m_z, normal_mode, oscillation_period, u_c, u_inf,
    };
    pub(crate) use softlub::solve::{Block, ModelKind, Output, Run, SolveOptions, StopReason};
    pub(crate) use softlub::Preset;
}

use super::Section;
use crate::chart::{Curve, Rgb};
use crate::error::Result;
use crate::panels::{end_mark, fmt, series, stop_sentence};
use crate::style::Model as Line;
use softlub::analysis::{self, Extremum};
use softlub::closed_form::singular_heights;
use softlub::solve::{
    Block, ModelKind, Output, Run, Sample, SingularKind, SolveOptions, StopReason,
};
use softlub::{Params, Preset, Problem};

pub(in crate::figures) const PANEL: (u32, u32) = (720, 480);

/// Sample every `dt` up to `until` (<= `t_end`).
pub(in crate::figures) fn opts(t_end: f64, until: f64, dt: f64) -> SolveOptions {
    let until = until.min(t_end);
    let n = (until / dt).round() as usize;
    let mut times: Vec<f64> = (0..=n).map(|i| until * i as f64 / n as f64).collect();
    times.dedup();
    SolveOptions {
        t_end,
        output: Output::Times(times),
        ..SolveOptions::default()
    }
}

/// The case `preset` with `model` and options `opts`, through the one
/// dispatch of the library ([`Problem::integrate`], what `Problem::solve`
/// wraps), keeping the run's samples.
pub(in crate::figures) fn solve(
    preset: Preset,
    model: ModelKind,
    opts: SolveOptions,
) -> softlub::Result<Run> {
    let mut pb = Problem::from_preset(preset).with_model(model);
    pb.opts = opts;
    Ok(pb.integrate()?.0)
}

/// Eq. (tdirect) on `preset`, sampled every `dt` up to `until`.
pub(in crate::figures) fn asym(preset: Preset, t_end: f64, until: f64, dt: f64) -> Result<Run> {
    Ok(solve(
        preset,
        ModelKind::Asymptotic,
        opts(t_end, until, dt),
    )?)
}

/// A run that may fail (the order-reduced model is stiff or runs away in some
/// cases): on an integrator failure at time t, integrate again to just before
/// t and return a note on the failure with the run.
pub(in crate::figures) fn tolerant(
    model: ModelKind,
    preset: Preset,
    t_end: f64,
    dt: f64,
) -> (Option<Run>, Option<String>) {
    let mut o = opts(t_end, t_end, dt);
    o.max_steps = 200_000;
    match solve(preset, model, o) {
        Ok(r) => (Some(r), None),
        Err(e) => {
            let (t, what) = match e {
                softlub::Error::StepSizeTooSmall { t, .. } => {
                    (t, "step size collapsed".to_string())
                }
                softlub::Error::TooManySteps { t, max_steps } => {
                    (t, format!("more than {max_steps} steps (stiff)"))
                }
                other => (0.0, other.to_string()),
            };
            let note = format!(
                "the {} integration of {} fails at T = {} ({what}); its curve is drawn up to there",
                model.flag_name(),
                preset.name(),
                fmt(t)
            );
            if t > 0.0 {
                let mut o = opts(t * (1.0 - 1e-3), t * (1.0 - 1e-3), dt);
                o.max_steps = 200_000;
                (solve(preset, model, o).ok(), Some(note))
            } else {
                (None, Some(note))
            }
        }
    }
}

/// Stops and warnings of a run that may have failed.
pub(in crate::figures) fn collect_tolerant(
    sec: &mut Section,
    label: &str,
    r: &Option<Run>,
    note: &Option<String>,
) {
    if let Some(r) = r {
        collect(sec, label, r);
        if let (Some(n), Some(last)) = (note, sec.stops.last_mut()) {
            last.1 = n.clone();
        }
    } else if let Some(n) = note {
        sec.stops.push((label.to_string(), n.clone()));
    }
}

pub(in crate::figures) fn or_curve(
    r: &Option<Run>,
    label: &str,
    color: Rgb,
    q: fn(&softlub::solve::Sample) -> f64,
) -> Option<Curve> {
    r.as_ref().map(|r| {
        Curve::new(label, series(r, q), color)
            .model(Line::OrderReduced)
            .ending(end_mark(r))
    })
}

pub(in crate::figures) fn collect(sec: &mut Section, label: &str, r: &Run) {
    sec.stops.push((label.to_string(), stop_sentence(r)));
    for w in &r.trajectory.warnings {
        sec.warnings.push((label.to_string(), w.message.clone()));
    }
}

pub(in crate::figures) fn initial_line(preset: Preset) -> String {
    let s = preset.case().initial.state();
    format!(
        "Δ(0) = {}, X_G(0) = {}, Δ′(0) = {}, X_G′(0) = {}, Θ′(0) = {}",
        fmt(s.delta),
        fmt(s.x_g),
        fmt(s.delta_dot),
        fmt(s.x_g_dot),
        fmt(s.theta_dot)
    )
}

pub(in crate::figures) fn stop_t(r: &Run) -> f64 {
    r.trajectory.stop.t
}

pub(in crate::figures) fn singular(r: &Run) -> Option<(Block, f64, SingularKind)> {
    match r.trajectory.stop.reason {
        StopReason::Singularity {
            block,
            height,
            kind,
        } => Some((block, height, kind)),
        _ => None,
    }
}

pub(in crate::figures) fn normal_height(p: &Params) -> f64 {
    singular_heights(p)
        .iter()
        .find(|s| s.block == Block::Normal)
        .map(|s| s.height)
        .unwrap_or(f64::NAN)
}

pub(in crate::figures) fn tangential_height(p: &Params) -> f64 {
    singular_heights(p)
        .iter()
        .find(|s| s.block == Block::Tangential)
        .map(|s| s.height)
        .unwrap_or(f64::NAN)
}

/// Largest Δ of the samples.
pub(in crate::figures) fn r_max(r: &Run) -> f64 {
    analysis::max(&column(r, |s| s.state.delta)).unwrap_or(f64::NAN)
}

/// Δ at time `t`, interpolated between the samples.
pub(in crate::figures) fn delta_at(r: &Run, t: f64) -> f64 {
    let (ts, d) = (times(r), column(r, |s| s.state.delta));
    analysis::value_at(&ts, &d, t).unwrap_or(f64::NAN)
}

/// The local extrema of Δ (sign changes of Δ′).
pub(in crate::figures) fn delta_extrema(r: &Run) -> Vec<Extremum> {
    analysis::extrema(
        &times(r),
        &column(r, |s| s.state.delta),
        &column(r, |s| s.state.delta_dot),
    )
}

/// Time mean of Δ over `[t0, t1]` (NaN if the samples do not cover it).
pub(in crate::figures) fn mean_delta(r: &Run, t0: f64, t1: f64) -> f64 {
    analysis::time_mean(&times(r), &column(r, |s| s.state.delta), t0, t1).unwrap_or(f64::NAN)
}

/// First sign change of X_G′ in the samples.
pub(in crate::figures) fn sampled_reversal(r: &Run) -> Option<f64> {
    analysis::first_sign_change(&times(r), &column(r, |s| s.state.x_g_dot))
}

/// The sample times of a run.
pub(in crate::figures) fn times(r: &Run) -> Vec<f64> {
    r.trajectory.samples.iter().map(|s| s.t).collect()
}

/// One quantity of every sample.
pub(in crate::figures) fn column(r: &Run, f: impl Fn(&Sample) -> f64) -> Vec<f64> {
    r.trajectory.samples.iter().map(f).collect()
}

pub(in crate::figures) fn warn_codes(r: &Run) -> String {
    if r.trajectory.warnings.is_empty() {
        return "none".into();
    }
    r.trajectory
        .warnings
        .iter()
        .map(|w| format!("{} from T = {}", w.code, fmt(w.t)))
        .collect::<Vec<_>>()
        .join(", ")
}
