//! From softlub runs to plot curves: the standard panels of one run
//! (`softlub run --plot`), the model comparison (`softlub compare`), the
//! full model's pressure snapshots, and the helpers the paper's figures share.

use crate::chart::{Curve, EndMark, Figure, Model, Panel, RefLine, Rgb};
use crate::text::number;
use softlub::closed_form::Predictions;
use softlub::solve::{Block, Run, Sample, SingularKind, StopReason};
use softlub::{Params, Preset};

/// `(T, f(sample))` for every sample of a run (the last sample is the stop).
pub fn series(run: &Run, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    run.trajectory.samples.iter().map(|s| (s.t, f(s))).collect()
}

/// "normal block, crash" and the like.
pub fn singular_words(block: Block, kind: SingularKind) -> String {
    format!(
        "{} block, {}",
        match block {
            Block::Normal => "normal",
            Block::Tangential => "tangential",
        },
        match kind {
            SingularKind::Crash => "crash",
            SingularKind::WhileSliding => "capture while sliding",
        }
    )
}

/// One sentence on why a run stopped, with the numbers.
pub fn stop_sentence(run: &Run) -> String {
    let st = &run.trajectory.stop;
    match st.reason {
        StopReason::EndTime => format!("end time T = {} reached", fmt(st.t)),
        StopReason::Singularity {
            block,
            height,
            kind,
        } => format!(
            "singularity ({}) at T = {}, Δ = {} (det M = 0)",
            singular_words(block, kind),
            fmt(st.t),
            fmt(height)
        ),
        StopReason::Contact { floor } => {
            format!("contact (Δ = {}) at T = {}", fmt(floor), fmt(st.t))
        }
        StopReason::LubricationLost { threshold } => format!(
            "lubrication lost (Δ > 1/ε = {}) at T = {}",
            fmt(threshold),
            fmt(st.t)
        ),
        StopReason::BlowUp { speed } => format!(
            "blow-up (velocities diverging in finite time, |velocity| = {}) at T = {}, Δ = {}",
            fmt(speed),
            fmt(st.t),
            fmt(st.state.delta)
        ),
        StopReason::DeflectionFront { position } => format!(
            "deflection front (narrower than the grid) at T = {}, s = {}",
            fmt(st.t),
            fmt(position)
        ),
    }
}

/// The end marker of a run that did not simply reach its end time, with a
/// short label ("singularity (normal, crash) at T = 0.8185", markup).
pub fn end_mark(run: &Run) -> Option<EndMark> {
    let st = &run.trajectory.stop;
    let label = match st.reason {
        StopReason::EndTime => return None,
        StopReason::Singularity { block, kind, .. } => format!(
            "singularity ({}) at $T$ = {}",
            singular_words(block, kind).replace(" block", ""),
            number(st.t)
        ),
        StopReason::Contact { .. } => format!("contact at $T$ = {}", number(st.t)),
        StopReason::LubricationLost { .. } => {
            format!("lubrication lost at $T$ = {}", number(st.t))
        }
        StopReason::BlowUp { .. } => format!("blow-up at $T$ = {}", number(st.t)),
        StopReason::DeflectionFront { .. } => {
            format!("deflection front at $T$ = {}", number(st.t))
        }
    };
    Some(EndMark { label })
}

/// Four significant digits, never NaN/inf text.
pub fn fmt(x: f64) -> String {
    if !x.is_finite() {
        return "n/a".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// The caption-style parameter line.
pub fn params_line(p: &Params) -> String {
    let alpha = p.alpha();
    let a = if alpha == 0.0 {
        "0".to_string()
    } else if (alpha - std::f64::consts::FRAC_PI_4).abs() < 1e-12 {
        "π/4".to_string()
    } else if (alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-12 {
        "π/2".to_string()
    } else {
        format!("{} rad", fmt(alpha))
    };
    format!(
        "α = {a}, ξ = {}, κ = {}, ε = {}",
        fmt(p.xi()),
        fmt(p.kappa()),
        fmt(p.epsilon())
    )
}

/// The standard panels of one run: Δ(T), X_G′(T), Θ′(T), and the validity
/// diagnostics m_z and κ·max|P0|/Δ (see `softlub::pressure`).
pub fn standard_figure(title: &str, run: &Run) -> Figure {
    let t = &run.trajectory;
    let p = &t.params;
    let i = t.initial.state();
    let end = end_mark(run);
    let pred = Predictions::new(p, i.x_g_dot);
    let color = Rgb::BLUE;
    let model = t.model.flag_name();

    let style = Model::of(t.model);
    let mut gap = Panel::new("(a) gap", "$T$", r"$\Delta$");
    gap.curves.push(
        Curve::new(
            format!(r"$\Delta$ ({model})"),
            series(run, |s| s.state.delta),
            color,
        )
        .model(style)
        .ending(end.clone()),
    );
    for s in &pred.singular_heights {
        let name = match s.block {
            Block::Normal => r"$\Delta_{c1}$ ($m_z$ = 0)",
            Block::Tangential => "1 − 3$a$ = 0",
        };
        gap.lines.push(RefLine::h(
            format!("{name}: {}", number(s.height)),
            s.height,
        ));
    }
    if let Some(d) = pred.delta_inf {
        gap.lines.push(RefLine::h(
            format!(r"$\Delta_\infty$ (ssh) {}", number(d)),
            d,
        ));
    }
    restrict_lines(&mut gap);

    let mut xv = Panel::new("(b) tangential velocity", "$T$", "$X_G'$");
    xv.curves.push(
        Curve::new("$X_G'$", series(run, |s| s.state.x_g_dot), color)
            .model(style)
            .ending(end.clone()),
    );
    if let Some(u) = pred.u_inf {
        xv.lines
            .push(RefLine::h(format!(r"$U_\infty$ (ssv) {}", number(u)), u));
    }
    restrict_lines(&mut xv);

    let mut tv = Panel::new("(c) spin", "$T$", r"$\Theta'$");
    tv.curves.push(
        Curve::new(r"$\Theta'$", series(run, |s| s.state.theta_dot), color)
            .model(style)
            .ending(end.clone()),
    );

    // The model's own diagnostics (none for the rigid wall), a colour per
    // quantity; the fluid volume of the full model is conserved and not drawn.
    let names = run.trajectory.model.diagnostic_names();
    let mut dg = Panel::new("(d) validity diagnostics", "$T$", "diagnostic");
    let colors = [Rgb::RED, Rgb::PURPLE, Rgb::GREEN];
    for (k, &name) in names.iter().enumerate() {
        if name == "volume_defect" || name == "one_minus_3a" {
            continue;
        }
        dg.curves.push(
            Curve::new(
                diagnostic_label(name),
                series(run, move |s| s.diag.values()[k]),
                colors[k],
            )
            .model(style)
            .series(name)
            .ending(end.clone()),
        );
    }
    dg.lines.push(RefLine::h("0", 0.0));

    let mut notes = vec![format!("Stop: {}.", stop_sentence(run))];
    for w in &t.warnings {
        notes.push(format!("Warning: {}", w.message));
    }
    notes.push(format!(
        "softlub {} — model {model}; a marked curve end is the stop, never extrapolated.",
        env!("CARGO_PKG_VERSION")
    ));
    Figure {
        title: title.to_string(),
        subtitle: format!(
            "{}; Δ(0) = {}, Δ′(0) = {}, X_G′(0) = {}, Θ′(0) = {}",
            params_line(p),
            fmt(i.delta),
            fmt(i.delta_dot),
            fmt(i.x_g_dot),
            fmt(i.theta_dot)
        ),
        panels: vec![gap, xv, tv, dg],
        columns: 2,
        notes,
        panel_size: (700, 460),
    }
}

/// Legend text of a diagnostic column.
fn diagnostic_label(name: &str) -> String {
    match name {
        "m_z" => r"$m_z = 1 - 15\kappa\xi/(8\Delta^{7/2})$".into(),
        "deflection_ratio" => r"$\kappa \max|P_0|/\Delta$ (deflection / gap)".into(),
        "h_min" => r"$H_{\min}$ (minimum gap)".into(),
        "deflection_to_gap" => r"$\kappa \max|P|/H_{\min}$ (deflection / gap)".into(),
        other => other.replace('_', " "),
    }
}

/// Keep only reference lines within a factor 2 of the curves' range, so a
/// far-away closed form does not squash the data.
pub fn restrict_lines(panel: &mut Panel) {
    let ys: Vec<f64> = panel
        .curves
        .iter()
        .flat_map(|c| crate::chart::prepare(c, panel.x_range, &[]).drawn)
        .map(|p| p.1)
        .collect();
    if ys.is_empty() {
        return;
    }
    let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = (hi - lo).max(0.05 * hi.abs().max(lo.abs())).max(1e-9);
    panel.lines.retain(|l| {
        l.orient == crate::chart::Orient::Vertical || (l.value >= lo - span && l.value <= hi + span)
    });
}

/// One figure with the three models' Delta(T), X_G'(T) and Theta'(T).
pub fn compare_figure(preset: Option<Preset>, params: &Params, runs: &[Run]) -> Figure {
    // One colour per model as well as its line style: three models on one
    // axis stay apart in grey-scale print too.
    let colors = [Rgb::BLUE, Rgb::ORANGE, Rgb::GREEN, Rgb::PURPLE];
    let mut panels = vec![
        Panel::new("(a) gap", "$T$", r"$\Delta$"),
        Panel::new("(b) tangential velocity", "$T$", "$X_G'$"),
        Panel::new("(c) spin", "$T$", r"$\Theta'$"),
    ];
    for (r, color) in runs.iter().zip(colors) {
        let name = r.trajectory.model.flag_name();
        let end = end_mark(r);
        let values: [fn(&Sample) -> f64; 3] = [
            |s| s.state.delta,
            |s| s.state.x_g_dot,
            |s| s.state.theta_dot,
        ];
        for (panel, f) in panels.iter_mut().zip(values) {
            panel.curves.push(
                Curve::new(name, series(r, f), color)
                    .model(Model::of(r.trajectory.model))
                    .ending(end.clone()),
            );
        }
    }
    for s in softlub::closed_form::singular_heights(params) {
        if s.block == softlub::solve::Block::Normal {
            panels[0].lines.push(RefLine::h(
                format!(r"$\Delta_{{c1}}$: {}", number(s.height)),
                s.height,
            ));
        }
    }
    for p in &mut panels {
        restrict_lines(p);
    }
    let mut fig = Figure {
        title: format!(
            "softlub compare{}: asymptotic, order-reduced and full thin-film models",
            preset
                .map(|p| format!(" --preset {}", p.name()))
                .unwrap_or_default()
        ),
        subtitle: params_line(params),
        panels,
        columns: 3,
        notes: runs
            .iter()
            .map(|r| format!("{}: {}", r.trajectory.model.flag_name(), stop_sentence(r)))
            .collect(),
        panel_size: (560, 420),
    };
    // A run that stops early would be squeezed against the axis of the
    // longest: a second row zooms onto it.
    crate::zoom::add_zoom_row(&mut fig);
    fig
}

/// Pressure and gap profiles of full-model snapshots, one curve per time,
/// on the central part |s| <= 3 of the domain.
pub fn snapshots_figure(
    params: &Params,
    full: &softlub::full::FullOptions,
    snaps: &[softlub::full::Snapshot],
) -> Figure {
    let palette = [
        Rgb::BLUE,
        Rgb::ORANGE,
        Rgb::GREEN,
        Rgb::RED,
        Rgb::PURPLE,
        Rgb::BLACK,
        Rgb::SKY,
    ];
    let mut p = Panel::new("(a) pressure", "$s = X - X_G$", "$P$");
    let gap = if full.wall == softlub::full::WallLaw::Winkler {
        r"$H = \Delta + s^2 + \kappa P$"
    } else {
        r"$H = \Delta + s^2 + d$"
    };
    let mut h = Panel::new("(b) gap", "$s = X - X_G$", gap);
    for (i, sn) in snaps.iter().enumerate() {
        let color = palette[i % palette.len()];
        // Past the palette, the same colours again, dashed.
        let style = if i < palette.len() {
            Model::Full
        } else {
            Model::OrderReduced
        };
        let pick = |v: &[f64]| -> Vec<(f64, f64)> {
            sn.s.iter()
                .zip(v)
                .filter(|(s, _)| s.abs() <= 3.0)
                .map(|(s, y)| (*s, *y))
                .collect()
        };
        let label = format!("$T$ = {}", number(sn.t));
        p.curves
            .push(Curve::new(label.clone(), pick(&sn.p), color).model(style));
        h.curves
            .push(Curve::new(label, pick(&sn.h), color).model(style));
    }
    Figure {
        title: "Full thin-film model: pressure and gap snapshots".to_string(),
        subtitle: params_line(params),
        panels: vec![p, h],
        columns: 2,
        notes: vec![format!(
            "softlub::full, N = {} grid nodes, half-width L = {}, wall law {} (docs/wall-laws.md).",
            full.n_grid,
            full.half_width,
            full.wall.name()
        )],
        panel_size: (640, 440),
    }
}

/// The lift over compliance, `D_perp / kappa` against `kappa`, one curve
/// per wall law (full steady solutions) with its small-compliance limit as
/// a reference line (`softlub forces --plot-lift`).
pub fn lift_figure(
    curves: &[softlub::full::wall::LiftCurve],
    motion: softlub::full::wall::SteadyMotion,
    epsilon: f64,
    grid: &softlub::full::GridOptions,
) -> Figure {
    use softlub::full::WallLaw;
    let colors = [Rgb::BLUE, Rgb::ORANGE, Rgb::GREEN, Rgb::RED, Rgb::PURPLE];
    let mut panel = Panel::new(
        "lift over compliance",
        r"compliance $\kappa$",
        r"$D_\perp / \kappa$",
    );
    let mut notes = Vec::new();
    for (c, color) in curves.iter().zip(colors.iter().cycle()) {
        let label = match c.law {
            WallLaw::KelvinVoigt { tau } => format!(r"kelvin-voigt, $\tau$ = {}", number(tau)),
            WallLaw::Poroelastic { tau_p, .. } => {
                format!(r"poroelastic, $\tau_p$ = {}", number(tau_p))
            }
            WallLaw::Layer { thickness, poisson } => format!(
                r"layer, $T$ = {}, $\nu$ = {}",
                number(thickness),
                number(poisson)
            ),
            l => l.name().to_string(),
        };
        if let Some(why) = &c.stopped {
            notes.push(format!("{}: {why}", c.law.name()));
        }
        panel
            .curves
            .push(Curve::new(label.clone(), c.points.clone(), *color));
        panel.lines.push(RefLine::h(
            format!("{label}: small-κ limit"),
            c.small_kappa_limit,
        ));
    }
    notes.push(
        "curves: full steady thin-film solutions; reference lines: the small-compliance closed forms \
         (docs/wall-laws.md); the Kelvin-Voigt and poroelastic limits are the expansions in τ X_G′, \
         the layer's a quadrature of its kernel"
            .to_string(),
    );
    Figure {
        title: "Steady lift against wall compliance, by wall law".to_string(),
        subtitle: format!(
            "Δ = {}, X_G′ = {}, Θ′ = {}, ε = {} (N = {}, L = {})",
            number(motion.delta),
            number(motion.x_dot),
            number(motion.theta_dot),
            number(epsilon),
            grid.n_grid,
            number(grid.half_width)
        ),
        panels: vec![panel],
        columns: 1,
        notes,
        panel_size: (900, 560),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{panel_ranges, prepare, ref_values};
    use crate::render::{render, Format};
    use softlub::model::{Asymptotic, Rigid};
    use softlub::solve::{run, SolveOptions};
    use softlub::Preset;

    fn preset_run(p: Preset, rigid: bool) -> Run {
        let c = p.case();
        let o = SolveOptions {
            t_end: c.t_end,
            ..SolveOptions::default()
        };
        if rigid {
            run(&Rigid::new(c.params), c.initial, &o).unwrap()
        } else {
            run(&Asymptotic::new(c.params), c.initial, &o).unwrap()
        }
    }

    /// Fig. 4 (soft wall) ends in a crash at Δc1: the Δ curve ends at the stop
    /// with the marker there; the y-range is finite and bounded by the data.
    #[test]
    fn singular_run_ends_with_marker_at_the_stop() {
        let r = preset_run(Preset::Fig4, false);
        assert_eq!(r.trajectory.stop.reason.name(), "singularity");
        let fig = standard_figure("t", &r);
        let gap = &fig.panels[0];
        let p = prepare(&gap.curves[0], gap.x_range, &ref_values(gap));
        let stop = (r.trajectory.stop.t, r.trajectory.stop.state.delta);
        assert_eq!(p.drawn.last().copied(), Some(stop));
        assert_eq!(p.marker, Some(stop));
        assert!(p.diverged.is_none());
        let (_, (ylo, yhi)) = panel_ranges(gap, std::slice::from_ref(&p));
        // Δ runs from 1 down to Δc1 = 0.6198; the padded range stays close.
        assert!(
            ylo > 0.55 && ylo < 0.62 && yhi > 1.0 && yhi < 1.06,
            "{ylo} {yhi}"
        );
        let png = render(&fig, Format::Png).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    }

    /// Fig. 6 ends at the tangential singular height with X_G′ diverging
    /// (~1e11 at the stop): the curve leaves the band before, the value is
    /// reported as off scale, and the panel's range stays O(1).
    #[test]
    fn diverging_velocity_is_cut_not_spiked() {
        let r = preset_run(Preset::Fig6, false);
        let last = r.trajectory.stop.state.x_g_dot;
        assert!(last.abs() > 1e6, "{last}");
        let fig = standard_figure("t", &r);
        let xv = &fig.panels[1];
        let p = prepare(&xv.curves[0], xv.x_range, &ref_values(xv));
        assert_eq!(p.diverged.map(|d| d.1), Some(last));
        assert!(p.marker.is_some());
        let (_, (ylo, yhi)) = panel_ranges(xv, std::slice::from_ref(&p));
        assert!(ylo > -20.0 && yhi < 5.0, "{ylo} {yhi}");
    }

    /// The rigid wall decays smoothly to the end time: no marker, every
    /// sample drawn, and the SVG renders.
    #[test]
    fn normal_run_is_drawn_whole() {
        let r = preset_run(Preset::Fig4Rigid, true);
        assert_eq!(r.trajectory.stop.reason.name(), "end_time");
        let fig = standard_figure("t", &r);
        let gap = &fig.panels[0];
        let p = prepare(&gap.curves[0], gap.x_range, &ref_values(gap));
        assert_eq!(p.drawn.len(), r.trajectory.samples.len());
        assert!(p.marker.is_none() && p.diverged.is_none());
        let svg = String::from_utf8(render(&fig, Format::Svg).unwrap()).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"));
        assert!(svg.contains("Δ"));
    }

    #[test]
    fn fmt_is_four_significant_digits() {
        assert_eq!(fmt(0.61984924), "0.6198");
        assert_eq!(fmt(6.366296), "6.366");
        assert_eq!(fmt(-1.0e11), "-1.000e11");
        assert_eq!(fmt(f64::INFINITY), "n/a");
    }
}
