//! Fig. 2 — Oscillations about the sliding height.

use super::runs::prelude::*;

/// Fig. 2: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let preset = Preset::Fig2;
    let c = preset.case();
    let p = c.params;
    let r = asym(preset, c.t_end, c.t_end, 0.0125)?;
    let u0 = c.initial.state().x_g_dot;
    let de = delta_eq(&p, u0).unwrap_or(f64::NAN);
    let tau = decay_time(&p, de);
    let per = oscillation_period(&p, de);
    let ext = delta_extrema(&r);
    let maxima: Vec<f64> = ext.iter().filter(|e| e.is_max).map(|e| e.t).collect();
    // "The observed average value" of Fig. 2a: the time average of Δ over
    // the first three full oscillations (first to fourth maximum).
    let (mean3, win) = if maxima.len() >= 4 {
        (mean_delta(&r, maxima[0], maxima[3]), (maxima[0], maxima[3]))
    } else {
        (f64::NAN, (f64::NAN, f64::NAN))
    };
    let mean_all = mean_delta(&r, 0.0, stop_t(&r));
    // Envelope fitted over the first 40 time units (the drift of the sliding
    // speed changes Δ_eq, hence the decay time, over longer windows).
    let fit_until = 40.0;
    let ext_fit: Vec<_> = ext.iter().copied().filter(|e| e.t <= fit_until).collect();
    let env = softlub::analysis::envelope_decay(&ext_fit);
    let period = softlub::analysis::mean_period(&ext, fit_until).unwrap_or(f64::NAN);
    // The amplitude decay time of the linearised normal mode at the mean height.
    let decay_linear = normal_mode(&p, mean3).amplitude_decay_time();
    let fin = r.trajectory.stop.state;

    let mut gap = Panel::new("(a) gap", "$T$", r"$\Delta$");
    gap.curves.push(
        Curve::new(
            r"$\Delta$ (asymptotic)",
            series(&r, |s| s.state.delta),
            Rgb::BLUE,
        )
        .ending(end_mark(&r)),
    );
    gap.curves.push(
        Curve::new(
            r"$\Delta_{\mathrm{eq}}(X_G'(T))$, Eq. (splan)",
            series(&r, move |s| {
                delta_eq(&p, s.state.x_g_dot).unwrap_or(f64::NAN)
            }),
            Rgb::GREY,
        )
        .model(Model::ClosedForm)
        .series("Delta_eq(X_G'(T)) (splan)"),
    );
    gap.lines.push(RefLine::h(
        format!(r"$\Delta_{{\mathrm{{eq}}}}$(10) {}", number(de)),
        de,
    ));
    gap.lines.push(RefLine::h("paper's mean 0.79", 0.79));
    gap.lines.push(RefLine::h(
        format!("mean, 3 periods {}", number(mean3)),
        mean3,
    ));
    // The full model indents the wall far below Δ = 0 here: it gets its own
    // panel so that (a) stays the paper's comparison.
    let mut extra = Panel::new("(c) gap, other models beside", "$T$", r"$\Delta$");
    extra.curves.push(
        Curve::new(
            r"$\Delta$ (asymptotic)",
            series(&r, |s| s.state.delta),
            Rgb::BLUE,
        )
        .ending(end_mark(&r)),
    );
    extra
        .lines
        .push(RefLine::h(r"$\Delta$ = 0, rest level", 0.0));
    let mut xv = Panel::new("(b) tangential motion", "$T$", "$X_G'$");
    xv.curves.push(
        Curve::new(
            "$X_G'$ (asymptotic)",
            series(&r, |s| s.state.x_g_dot),
            Rgb::BLUE,
        )
        .ending(end_mark(&r)),
    );

    let mut sec = Section {
        rows: vec![
            Row::num("fig2_delta_eq", "Δ_eq, Eq. (splan), X_G′ = 10", 0.74, de),
            Row::num(
                "fig2_mean_delta",
                format!(
                    "mean Δ over the first 3 oscillations (T = {} to {}, trapezoid)",
                    fmt(win.0),
                    fmt(win.1)
                ),
                0.79,
                mean3,
            ),
            Row::ours("fig2_mean_delta_all", "mean Δ over T = 0 to 100", "—", mean_all),
            Row::num("fig2_decay_time", "decay time Δ_eq^(3/2)/ξ (section IV A)", 6.4, tau),
            Row::num(
                "fig2_decay_measured",
                format!(
                    "envelope decay time from the extrema of Δ(T) (least-squares fit of ln(half peak-to-peak) vs T, {} amplitudes, T ≤ {}, r² = {})",
                    env.map(|e| e.n).unwrap_or(0),
                    fmt(fit_until),
                    env.map(|e| fmt(e.r2)).unwrap_or_else(|| "n/a".into())
                ),
                6.4,
                env.map(|e| e.tau).unwrap_or(f64::NAN),
            ),
            Row::ours(
                "fig2_decay_linear",
                "amplitude decay time of the linearised normal mode, 2 m_z Δ^(3/2)/ξ at the mean Δ of the first 3 oscillations",
                "—",
                decay_linear,
            ),
            Row::ours(
                "fig2_period_measured",
                format!("oscillation period (mean spacing of maxima, T ≤ {})", fmt(fit_until)),
                "—",
                period,
            ),
            Row::ours(
                "fig2_period_scaling",
                "period, scaling estimate 2π(Δ_eq/cos α)^(1/2)",
                "—",
                per.scaling,
            ),
            Row::ours(
                "fig2_extrema",
                "number of extrema of Δ up to T = 100",
                "damped oscillations",
                ext.len() as f64,
            ),
            Row::ours(
                "fig2_final_speed",
                "X_G′ at T = 100 (the incline keeps accelerating the slide)",
                "“slides uniformly”",
                fin.x_g_dot,
            ),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    if let Some(l) = per.linear {
        sec.rows.insert(
            7,
            Row::ours(
                "fig2_period_linear",
                "period, linearised normal equation at Δ_eq",
                "—",
                l,
            ),
        );
    }
    collect(&mut sec, "fig2 (asymptotic)", &r);
    sec.remarks.push(format!(
        "Δ oscillates about the sliding height and the oscillations decay, as in the paper. \
         The mean over the first three oscillations is {} (paper's read-off ≈ 0.79, Eq. splan 0.74). \
         The sliding speed is not constant: X_G′ grows from 10 to {} by T = 100, so the centre of \
         the oscillations drifts up with Δ_eq(X_G′(T)) (grey dashed curve).",
        fmt(mean3),
        fmt(fin.x_g_dot)
    ));
    sec.remarks.push(format!(
        "The measured envelope decays over {} time units, about twice the paper's Δ_eq^(3/2)/ξ = {}: the linearised normal equation m_z δ'' + (ξ/Δ^(3/2)) δ' + (7 cos α/(2Δ)) δ = 0 has amplitude decay time 2 m_z Δ^(3/2)/ξ = {} at the mean height {} — the paper's estimate is the right scaling without the factor 2 m_z.",
        env.map(|e| fmt(e.tau)).unwrap_or_else(|| "n/a".into()),
        fmt(tau),
        fmt(decay_linear),
        fmt(mean3)
    ));
    let notes = vec![
        format!(
            "softlub: Δ_eq (splan) = {} for X_G′ = 10 (paper 0.74); mean of Δ over the first 3 oscillations = {} (paper reads ≈ 0.79 off its Fig. 2a).",
            fmt(de),
            fmt(mean3)
        ),
        format!(
            "Decay time Δ_eq^(3/2)/ξ = {} (paper 6.4); envelope fit of the extrema (T ≤ {}) gives {}; period ≈ {}.",
            fmt(tau),
            fmt(fit_until),
            env.map(|e| fmt(e.tau)).unwrap_or_else(|| "n/a".into()),
            fmt(period)
        ),
        format!("Stop: {}. Warnings: {}.", stop_sentence(&r), warn_codes(&r)),
    ];
    Ok(PaperFigure {
        number: 2,
        name: "Oscillations",
        figure: Figure {
            title: "Fig. 2 — Oscillations about the sliding height".into(),
            subtitle: format!("{}; {}", params_line(&p), initial_line(preset)),
            panels: vec![gap, xv],
            columns: 2,
            notes,
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: Some(extra),
    })
}
