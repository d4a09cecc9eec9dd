//! Fig. 5 — Sedimentation–sliding transition.

use super::runs::prelude::*;

/// Fig. 5: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let (psl, pf) = (Preset::Fig5Slow, Preset::Fig5Fast);
    let c = psl.case();
    let p = c.params;
    let rs = asym(psl, c.t_end, 8.0, 0.002)?;
    let rf = asym(pf, c.t_end, 8.0, 0.002)?;
    let uc = u_c(&p);
    let dc1 = normal_height(&p);
    let range = Some((0.0, 1.1 * stop_t(&rs).max(stop_t(&rf)).min(8.0)));

    let (slow_color, fast_color) = (Rgb::RED, Rgb::GREEN);
    let mut gap = Panel::new("(a) gap", "$T$", r"$\Delta$");
    gap.curves.push(
        Curve::new(
            "$X_G'(0)$ = 2.1 < $U_c$",
            series(&rs, |s| s.state.delta),
            slow_color,
        )
        .ending(end_mark(&rs)),
    );
    gap.curves.push(
        Curve::new(
            "$X_G'(0)$ = 2.5 > $U_c$",
            series(&rf, |s| s.state.delta),
            fast_color,
        )
        .ending(end_mark(&rf)),
    );
    gap.lines
        .push(RefLine::h(format!(r"$\Delta_{{c1}}$ {}", number(dc1)), dc1));
    gap.x_range = range;
    let mut xv = Panel::new("(b) tangential velocity", "$T$", "$X_G'$");
    xv.curves.push(
        Curve::new(
            "$X_G'(0)$ = 2.1",
            series(&rs, |s| s.state.x_g_dot),
            slow_color,
        )
        .ending(end_mark(&rs)),
    );
    xv.curves.push(
        Curve::new(
            "$X_G'(0)$ = 2.5",
            series(&rf, |s| s.state.x_g_dot),
            fast_color,
        )
        .ending(end_mark(&rf)),
    );
    xv.lines
        .push(RefLine::h(format!("$U_c$ (tresh) {}", number(uc)), uc));
    xv.x_range = range;

    let kind = |r: &Run| match singular(r) {
        Some((b, _, k)) => singular_words(b, k),
        None => stop_sentence(r),
    };
    let des = delta_eq(&p, 2.1).unwrap_or(f64::NAN);
    let def = delta_eq(&p, 2.5).unwrap_or(f64::NAN);
    let mut sec = Section {
        rows: vec![
            Row::num(
                "fig5_u_c",
                "U_c = (15/2)^(1/2) (cos α)^(1/2), Eq. (tresh)",
                2.30,
                uc,
            ),
            Row::text(
                "fig5_slow_kind",
                "X_G′(0) = 2.1: stop kind",
                "sedimentation",
                kind(&rs),
            ),
            Row::ours("fig5_slow_t", "X_G′(0) = 2.1: stop time", "—", stop_t(&rs)),
            Row::text(
                "fig5_fast_kind",
                "X_G′(0) = 2.5: stop kind",
                "sliding",
                kind(&rf),
            ),
            Row::ours(
                "fig5_fast_t",
                "X_G′(0) = 2.5: stop time",
                "(keeps sliding)",
                stop_t(&rf),
            ),
            Row::ours(
                "fig5_fast_x_dot_stop",
                "X_G′(0) = 2.5: X_G′ at the stop",
                "—",
                rf.trajectory.stop.state.x_g_dot,
            ),
            Row::ours(
                "fig5_delta_eq_slow",
                "Δ_eq(2.1), Eq. (splan) (< Δc1: sedimentation expected)",
                "—",
                des,
            ),
            Row::ours(
                "fig5_delta_eq_fast",
                "Δ_eq(2.5), Eq. (splan) (> Δc1: sliding expected)",
                "—",
                def,
            ),
            Row::ours("fig5_delta_c1", "Δc1, Eq. (crit)", "formula only", dc1),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    collect(&mut sec, "fig5-slow (asymptotic)", &rs);
    collect(&mut sec, "fig5-fast (asymptotic)", &rf);
    sec.remarks.push(format!(
        "The transition is there: below U_c the cylinder crashes onto Δc1 at T = {} with Δ′ diverging; above U_c it is captured on the sliding branch (Δ ≈ Δ_eq of its speed), slides, and reaches Δc1 gently at T = {} when its decelerating speed drops towards U_c — a capture while sliding, not a crash. The asymptotic equations cannot continue past that point.",
        fmt(stop_t(&rs)),
        fmt(stop_t(&rf))
    ));
    let notes = vec![
        format!("X_G′(0) = 2.1: {}.", stop_sentence(&rs)),
        format!("X_G′(0) = 2.5: {} (X_G′ = {} there, close to U_c = {}).", stop_sentence(&rf), fmt(rf.trajectory.stop.state.x_g_dot), fmt(uc)),
        "The paper's figure shows the fast cylinder sliding on; the asymptotic equations end at the m_z = 0 singularity (see Fig. 7).".into(),
    ];
    Ok(PaperFigure {
        number: 5,
        name: "Sedimentation–sliding transition",
        figure: Figure {
            title: "Fig. 5 — Sedimentation–sliding transition around $U_c$".into(),
            subtitle: format!(
                "{}; Δ(0) = 1, X_G(0) = Δ′(0) = Θ′(0) = 0, X_G′(0) = 2.1 ({}) and 2.5 ({})",
                params_line(&p),
                slow_color.name(),
                fast_color.name()
            ),
            panels: vec![gap, xv],
            columns: 2,
            notes,
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: None,
    })
}
