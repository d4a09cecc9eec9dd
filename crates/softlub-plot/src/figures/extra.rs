//! Other models drawn beside the asymptotic curves (the full thin-film
//! model by default), with their rows in the report.

use super::runs::prelude::*;
use super::{case_color, figure_presets, Cell, PaperFigure, Row, Section};

/// Runs of another model, drawn beside softlub's curves (the hook for the
/// full thin-film model, or any other model producing [`Run`]s).
#[derive(Debug, Clone)]
pub struct ExtraModel {
    /// Legend name, e.g. "full thin-film model".
    pub label: String,
    /// Short key used in the report's row keys, e.g. `full`.
    pub key: String,
    /// Line style (the colour is that of the case).
    pub model: Model,
    /// Its runs, one per preset it covers.
    pub runs: Vec<(Preset, Run)>,
    /// Notes on its runs (failures, options), printed in the report.
    pub notes: Vec<String>,
}

/// Sampling times: every `fine` up to `until`, then every `coarse` to `t_end`.
fn times2(until: f64, fine: f64, t_end: f64, coarse: f64) -> Vec<f64> {
    let until = until.min(t_end);
    let n = (until / fine).round().max(1.0) as usize;
    let mut v: Vec<f64> = (0..=n).map(|i| until * i as f64 / n as f64).collect();
    let m = ((t_end - until) / coarse).round() as usize;
    for i in 1..=m {
        v.push(until + (t_end - until) * i as f64 / m as f64);
    }
    v.dedup();
    v
}

/// The full thin-film model (`softlub::full`) on every
/// preset the figures use, started from the quasi-static pressure (the start
/// Eq. (tdirect) implicitly assumes), on the default grid and tolerance.
///
/// # Errors
/// None in practice: a failing preset is left out and noted.
pub fn full_model_extra() -> Result<ExtraModel> {
    use softlub::full::{FullOptions, InitialPressure};
    // (preset, t_end, fine sampling until, fine step, coarse step)
    let plan = [
        (Preset::Fig2, 100.0, 100.0, 0.1, 1.0),
        (Preset::Fig3, 10.0, 0.5, 0.005, 0.05),
        (Preset::Fig3Nospin, 10.0, 0.5, 0.005, 0.05),
        (Preset::Fig4, 2.0, 2.0, 0.005, 0.1),
        (Preset::Fig5Slow, 50.0, 8.0, 0.02, 0.5),
        (Preset::Fig5Fast, 50.0, 8.0, 0.02, 0.5),
        (Preset::Fig6, 10.0, 0.6, 0.002, 0.05),
        (Preset::Fig7, 200.0, 50.0, 0.05, 1.0),
    ];
    let fo = FullOptions {
        initial_pressure: InitialPressure::QuasiStatic,
        ..FullOptions::default()
    };
    let mut runs = Vec::new();
    let mut notes = vec![format!(
        "full thin-film model: softlub::full, N = {} grid nodes, half-width L = {}, initial pressure quasi-static (tiltpres), Rodas4 at rtol {}",
        fo.n_grid, fo.half_width, softlub::full::DEFAULT_RTOL_FLOOR
    )];
    for (p, t_end, until, fine, coarse) in plan {
        let mut pb = softlub::Problem::from_preset(p).with_model(ModelKind::Full);
        pb.opts = SolveOptions {
            t_end,
            output: Output::Times(times2(until, fine, t_end, coarse)),
            ..SolveOptions::default()
        };
        pb.full = fo.clone();
        match pb.integrate() {
            Ok((r, _)) => runs.push((p, r)),
            Err(e) => notes.push(format!("full model on {}: {e}", p.name())),
        }
    }
    Ok(ExtraModel {
        label: "full thin-film model".into(),
        key: "full".into(),
        model: Model::Full,
        runs,
        notes,
    })
}

/// Append the extra panel if other models drew into it (three columns).
pub(super) fn place_extra_panel(f: &mut PaperFigure, extras: &[ExtraModel]) {
    let presets = figure_presets(f.number);
    let drawn = extras
        .iter()
        .any(|e| e.runs.iter().any(|(p, _)| presets.contains(p)));
    if let Some(p) = f.extra_panel.take() {
        if drawn {
            f.figure.panels.push(p);
            f.figure.columns = 3;
            f.figure.panel_size = (600, 480);
        }
    }
}

/// What each panel plots, by its y label.
fn quantity_of(y_label: &str) -> Option<fn(&softlub::solve::Sample) -> f64> {
    match y_label {
        r"$\Delta$" => Some(|s| s.state.delta),
        r"$\Delta'$" => Some(|s| s.state.delta_dot),
        "$X_G$" => Some(|s| s.state.x_g),
        "$X_G'$" => Some(|s| s.state.x_g_dot),
        r"$\Theta'$" => Some(|s| s.state.theta_dot),
        _ => None,
    }
}

/// What another model's runs say about the paper's claim of figure `n`.
fn extra_summary(n: u8, label: &str, runs: &[&(Preset, Run)], sec: &Section) -> Option<String> {
    let get = |p: Preset| runs.iter().find(|(q, _)| *q == p).map(|(_, r)| r);
    let fin = |r: &Run| r.trajectory.stop.state;
    match n {
        3 => {
            let (s, ns) = (get(Preset::Fig3)?, get(Preset::Fig3Nospin)?);
            Some(format!(
                "{label}: with spin the largest Δ is {} (Δ(10) = {}); without spin it is {} (Δ(10) = {}) — {}.",
                fmt(r_max(s)),
                fmt(fin(s).delta),
                fmt(r_max(ns)),
                fmt(fin(ns).delta),
                if r_max(ns) > r_max(s) {
                    "the lift-off comes from the slip, not the spin, as in the order-reduced model"
                } else {
                    "the spinning cylinder lifts more, as in the paper"
                }
            ))
        }
        4 => {
            let r = get(Preset::Fig4)?;
            let ends = r.trajectory.stop.reason == StopReason::EndTime;
            let rigid = sec
                .rows
                .iter()
                .find(|w| w.key == "fig4_rigid_delta_end")
                .and_then(|w| match w.softlub {
                    Cell::Num(x) => Some(x),
                    Cell::Text(_) => None,
                })?;
            Some(format!(
                "{label}: {} — Δ({}) = {}, below the rigid wall's {}: sedimentation is enhanced, {}.",
                stop_sentence(r),
                fmt(r.trajectory.stop.t),
                fmt(fin(r).delta),
                fmt(rigid),
                if ends { "smoothly, without the m_z = 0 crash" } else { "and the run stops early" }
            ))
        }
        5 => {
            let (sl, fa) = (get(Preset::Fig5Slow)?, get(Preset::Fig5Fast)?);
            let both_slide = [sl, fa]
                .iter()
                .all(|r| r.trajectory.stop.reason == StopReason::EndTime && fin(r).x_g_dot > 1.0);
            Some(format!(
                "{label}: X_G′(0) = 2.1 ends at Δ = {}, X_G′ = {}; X_G′(0) = 2.5 at Δ = {}, X_G′ = {} (T = {}){}.",
                fmt(fin(sl).delta),
                fmt(fin(sl).x_g_dot),
                fmt(fin(fa).delta),
                fmt(fin(fa).x_g_dot),
                fmt(sl.trajectory.stop.t),
                if both_slide {
                    " — both slide on: no sedimentation–sliding transition between these speeds"
                } else {
                    ""
                }
            ))
        }
        7 => {
            let r = get(Preset::Fig7)?;
            let st = fin(r);
            let (p, t) = (r.trajectory.params, r.trajectory.stop.t);
            let (di, ui) = (delta_inf(&p)?, u_inf(&p)?);
            Some(format!(
                "{label}: reaches steady sliding at Δ = {} ({:+.0} % from Δ∞ = {} of Eq. ssh), X_G′ = {} ({:+.1} % from U∞ = {} of Eq. ssv) at T = {}.",
                fmt(st.delta),
                100.0 * (st.delta - di) / di,
                fmt(di),
                fmt(st.x_g_dot),
                100.0 * (st.x_g_dot - ui) / ui,
                fmt(ui),
                fmt(t)
            ))
        }
        _ => None,
    }
}

pub(super) fn add_extras(f: &mut PaperFigure, extras: &[ExtraModel]) {
    let presets = figure_presets(f.number);
    let n = f.number;
    for e in extras {
        let mine: Vec<&(Preset, Run)> =
            e.runs.iter().filter(|(p, _)| presets.contains(p)).collect();
        for (preset, r) in &mine {
            let label = if presets.len() > 1 {
                format!("{}, {}", e.label, preset.name())
            } else {
                e.label.clone()
            };
            let diverted = f.extra_panel.as_ref().map(|p| p.y_label.clone());
            let targets = f
                .figure
                .panels
                .iter_mut()
                .filter(|p| Some(&p.y_label) != diverted.as_ref())
                .chain(f.extra_panel.as_mut());
            for panel in targets {
                if let Some(q) = quantity_of(&panel.y_label) {
                    panel.curves.push(
                        Curve::new(label.clone(), series(r, q), case_color(*preset))
                            .model(e.model)
                            .ending(end_mark(r)),
                    );
                }
            }
            let st = r.trajectory.stop;
            f.section.stops.push((label.clone(), stop_sentence(r)));
            for w in &r.trajectory.warnings {
                f.section.warnings.push((label.clone(), w.message.clone()));
            }
            let key = |q: &str| format!("fig{n}_{}_{}_{q}", e.key, preset.name().replace('-', "_"));
            let (pd, pu) = if n == 7 {
                (Cell::Num(0.524), Cell::Num(1.72))
            } else {
                (Cell::Text("—".into()), Cell::Text("—".into()))
            };
            f.section.rows.push(Row {
                key: key("delta_end"),
                quantity: format!("{label}: Δ at T = {}", fmt(st.t)),
                paper: pd,
                softlub: Cell::Num(st.state.delta),
            });
            f.section.rows.push(Row {
                key: key("x_dot_end"),
                quantity: format!("{label}: X_G′ at T = {}", fmt(st.t)),
                paper: pu,
                softlub: Cell::Num(st.state.x_g_dot),
            });
            if n == 6 {
                f.section.rows.push(Row {
                    key: key("reversal_t"),
                    quantity: format!("{label}: reversal time (from the samples)"),
                    paper: Cell::Text("returns backwards".into()),
                    softlub: match sampled_reversal(r) {
                        Some(t) => Cell::Num(t),
                        None => Cell::Text(format!("no reversal up to T = {}", fmt(st.t))),
                    },
                });
            }
            let line = format!(
                "{label}: {}; at T = {}: Δ = {}, X_G′ = {}, Θ′ = {}.",
                stop_sentence(r),
                fmt(st.t),
                fmt(st.state.delta),
                fmt(st.state.x_g_dot),
                fmt(st.state.theta_dot)
            );
            f.section.remarks.push(line.clone());
            f.figure.notes.push(line);
        }
        if let Some(m) = extra_summary(n, &e.label, &mine, &f.section) {
            f.section.remarks.push(m.clone());
            f.figure.notes.push(m);
        }
        if !mine.is_empty() {
            f.section.remarks.extend(e.notes.iter().cloned());
        }
    }
}
