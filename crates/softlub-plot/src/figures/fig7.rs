//! Fig. 7 — Long-term steady sliding.

use super::runs::prelude::*;

/// Fig. 7: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let preset = Preset::Fig7;
    let c = preset.case();
    let p = c.params;
    let show = 50.0;
    let or_until = 20.0;
    let r = asym(preset, c.t_end, show, 0.005)?;
    let (or, or_note) = tolerant(ModelKind::OrderReduced, preset, or_until, 0.01);
    let (di, ui) = (
        delta_inf(&p).unwrap_or(f64::NAN),
        u_inf(&p).unwrap_or(f64::NAN),
    );
    let dc1 = normal_height(&p);
    let fin = r.trajectory.stop.state;
    let roots = normal_mode(&p, di).real_roots();

    let mut gap = Panel::new("(a) gap", "$T$", r"$\Delta$");
    gap.curves.push(
        Curve::new(
            r"$\Delta$ (asymptotic)",
            series(&r, |s| s.state.delta),
            Rgb::GREEN,
        )
        .ending(end_mark(&r)),
    );
    gap.curves.extend(or_curve(
        &or,
        r"$\Delta$, order-reduced (run to $T$ = 20)",
        Rgb::GREEN,
        |s| s.state.delta,
    ));
    gap.lines.push(RefLine::h(
        format!(r"$\Delta_\infty$ (ssh) {}", number(di)),
        di,
    ));
    gap.lines
        .push(RefLine::h(format!(r"$\Delta_{{c1}}$ {}", number(dc1)), dc1));
    // No fixed range: the axis runs to the end of the longest run drawn (the
    // full model's steady state is quoted at its end time, T = 200); the
    // asymptotic run, which stops at T = 6.4, gets a zoom row (crate::zoom).
    let mut xv = Panel::new("(b) tangential velocity", "$T$", "$X_G'$");
    xv.curves.push(
        Curve::new(
            "$X_G'$ (asymptotic)",
            series(&r, |s| s.state.x_g_dot),
            Rgb::GREEN,
        )
        .ending(end_mark(&r)),
    );
    xv.curves.extend(or_curve(
        &or,
        "$X_G'$, order-reduced (run to $T$ = 20)",
        Rgb::GREEN,
        |s| s.state.x_g_dot,
    ));
    xv.lines
        .push(RefLine::h(format!(r"$U_\infty$ (ssv) {}", number(ui)), ui));

    let or_end = or.as_ref().map(|o| o.trajectory.stop);
    let mz_inf = m_z(&p, di);
    let mut sec = Section {
        rows: vec![
            Row::num("fig7_delta_inf", "Δ∞, Eq. (ssh)", 0.524, di),
            Row::num("fig7_u_inf", "U∞, Eq. (ssv)", 1.72, ui),
            Row::text(
                "fig7_behaviour",
                "what the trajectory does",
                "converges to (Δ∞, U∞)",
                stop_sentence(&r),
            ),
            Row::num(
                "fig7_delta_end",
                "Δ at the end of the asymptotic run vs the paper's Δ∞",
                0.524,
                fin.delta,
            ),
            Row::num(
                "fig7_x_dot_end",
                "X_G′ at the end of the asymptotic run vs the paper's U∞",
                1.72,
                fin.x_g_dot,
            ),
            Row::ours("fig7_stop_t", "time of the stop", "(no stop)", stop_t(&r)),
            Row::ours(
                "fig7_delta_c1",
                "Δc1, Eq. (crit) (> Δ∞)",
                "formula only",
                dc1,
            ),
            Row::ours(
                "fig7_m_z_at_delta_inf",
                "m_z at Δ∞ (negative: steady sliding there has negative mass)",
                "not discussed",
                mz_inf,
            ),
            Row::ours(
                "fig7_unstable_rate",
                "growth rate λ+ of the normal mode linearised at (Δ∞, U∞) (saddle)",
                "—",
                roots.map(|r| r.1).unwrap_or(f64::NAN),
            ),
            Row::ours(
                "fig7_or_delta_20",
                "order-reduced model: Δ at the end of its run",
                "—",
                or_end.map(|s| s.state.delta).unwrap_or(f64::NAN),
            ),
            Row::ours(
                "fig7_or_t_end",
                "order-reduced model: end time of its run",
                "—",
                or_end.map(|s| s.t).unwrap_or(f64::NAN),
            ),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    collect(&mut sec, "fig7 (asymptotic)", &r);
    collect_tolerant(&mut sec, "fig7 (order-reduced)", &or, &or_note);
    let msg = format!(
        "Not what the paper's figure shows. The paper shows convergence to Δ∞ = 0.524, U∞ = 1.72. Integrating Eq. (tdirect) to rtol 1e-10, the cylinder slides on the quasi-equilibrium branch and is captured by the m_z = 0 singularity at Δc1 = {} at T = {} (X_G′ = {}), and never reaches Δ∞: Δ∞ lies below Δc1, where m_z = {} < 0 and steady sliding is a saddle (unstable rate λ+ = {}). \
         The order-reduced model (no mass matrix, dashed) passes Δc1 but does not settle either: Δ = {} at T = {}.",
        fmt(dc1),
        fmt(stop_t(&r)),
        fmt(fin.x_g_dot),
        fmt(mz_inf),
        roots.map(|r| fmt(r.1)).unwrap_or_else(|| "n/a".into()),
        or_end.map(|s| fmt(s.state.delta)).unwrap_or_else(|| "n/a".into()),
        or_end.map(|s| fmt(s.t)).unwrap_or_else(|| "n/a".into()),
    );
    sec.remarks.push(msg.clone());
    Ok(PaperFigure {
        number: 7,
        name: "Long-term steady sliding",
        figure: Figure {
            title: "Fig. 7 — Long-term steady sliding? What Eq. (tdirect) gives".into(),
            subtitle: format!("{}; {}", params_line(&p), initial_line(preset)),
            panels: vec![gap, xv],
            columns: 2,
            notes: vec![msg],
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: None,
    })
}
