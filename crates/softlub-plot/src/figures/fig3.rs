//! Fig. 3 — Magnus-like effect.

use super::runs::prelude::*;

/// Fig. 3: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let (ps, pn) = (Preset::Fig3, Preset::Fig3Nospin);
    let c = ps.case();
    let p = c.params;
    let rs = asym(ps, c.t_end, c.t_end, 0.001)?;
    let rn = asym(pn, c.t_end, c.t_end, 0.001)?;
    let (os, os_note) = tolerant(ModelKind::OrderReduced, ps, c.t_end, 0.005);
    let (on, on_note) = tolerant(ModelKind::OrderReduced, pn, c.t_end, 0.005);
    let dc1 = normal_height(&p);
    let dt = tangential_height(&p);
    let zoom = 1.08 * stop_t(&rs).max(stop_t(&rn));

    let mk = |title: &str, range: Option<(f64, f64)>| {
        let mut g = Panel::new(title, "$T$", r"$\Delta$");
        g.curves.push(
            Curve::new(
                r"spin $\Theta'(0)$ = 10",
                series(&rs, |s| s.state.delta),
                Rgb::BLUE,
            )
            .ending(end_mark(&rs)),
        );
        g.curves.push(
            Curve::new("no spin", series(&rn, |s| s.state.delta), Rgb::RED).ending(end_mark(&rn)),
        );
        g.curves
            .extend(or_curve(&os, "spin, order-reduced", Rgb::BLUE, |s| {
                s.state.delta
            }));
        g.curves
            .extend(or_curve(&on, "no spin, order-reduced", Rgb::RED, |s| {
                s.state.delta
            }));
        g.lines
            .push(RefLine::h(format!(r"$\Delta_{{c1}}$ {}", number(dc1)), dc1));
        g.lines
            .push(RefLine::h(format!("1 − 3$a$ = 0: {}", number(dt)), dt));
        g.x_range = range;
        g
    };
    let a = mk("(a) up to the singular stops", Some((0.0, zoom)));
    let b = mk("(b) to $T$ = 10", Some((0.0, c.t_end)));

    let rs_max = r_max(&rs);
    let os_max = os.as_ref().map(r_max).unwrap_or(f64::NAN);
    let os_fin = os
        .as_ref()
        .map(|r| r.trajectory.stop.state.delta)
        .unwrap_or(f64::NAN);
    let on_fin = on
        .as_ref()
        .map(|r| r.trajectory.stop.state.delta)
        .unwrap_or(f64::NAN);
    let on_max = on.as_ref().map(r_max).unwrap_or(f64::NAN);
    let mz0 = m_z(&p, 1.0);
    let mut sec = Section {
        rows: vec![
            Row::text(
                "fig3_spin_behaviour",
                "with spin",
                "lifts off (Magnus-like)",
                format!("Δ rises from 1 to Δc1 and stops: {}", stop_sentence(&rs)),
            ),
            Row::ours(
                "fig3_spin_stop_t",
                "with spin: time of the singular stop",
                "—",
                stop_t(&rs),
            ),
            Row::ours("fig3_spin_delta_max", "with spin: largest Δ", "> 1", rs_max),
            Row::text(
                "fig3_nospin_behaviour",
                "without spin",
                "Δ diminishes",
                format!("Δ falls and stops: {}", stop_sentence(&rn)),
            ),
            Row::ours(
                "fig3_nospin_stop_t",
                "without spin: time of the singular stop",
                "—",
                stop_t(&rn),
            ),
            Row::ours(
                "fig3_delta_c1",
                "Δc1 = (15κξ/8)^(2/7), Eq. (crit)",
                "formula only",
                dc1,
            ),
            Row::ours(
                "fig3_m_z0",
                "effective mass m_z at T = 0 (det M = m_z (1 − 3a))",
                "not discussed",
                mz0,
            ),
            Row::ours(
                "fig3_or_spin_delta_max",
                "order-reduced, with spin: largest Δ",
                "—",
                os_max,
            ),
            Row::ours(
                "fig3_or_spin_delta_end",
                "order-reduced, with spin: Δ(10)",
                "—",
                os_fin,
            ),
            Row::ours(
                "fig3_or_nospin_delta_max",
                "order-reduced, without spin: largest Δ",
                "—",
                on_max,
            ),
            Row::ours(
                "fig3_or_nospin_delta_end",
                "order-reduced, without spin: Δ(10)",
                "—",
                on_fin,
            ),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    collect(&mut sec, "fig3 (asymptotic)", &rs);
    collect(&mut sec, "fig3-nospin (asymptotic)", &rn);
    collect_tolerant(&mut sec, "fig3 (order-reduced)", &os, &os_note);
    collect_tolerant(&mut sec, "fig3-nospin (order-reduced)", &on, &on_note);
    let msg = format!(
        "Not what the paper's figure shows: with ξ = 10, κ = 0.1 the singular height Δc1 = {} lies above Δ(0) = 1, so the effective mass m_z = {} is negative from T = 0. \
         With spin (X_G′ = Θ′ = 10, no slip) the net normal force is downward, and a negative mass accelerates upwards: that is the 'lift-off', and it ends at Δc1 at T = {} (crash). \
         Without spin the slip lift is upward and the negative mass moves downwards, to the tangential singular height {} at T = {}. \
         The order-reduced model (positive mass, dashed) gives the opposite: the spinning, non-slipping cylinder sinks (largest Δ {}, Δ(10) = {}) and the non-spinning one, whose slip Θ′ − X_G′ = −10 drives the elastohydrodynamic lift, lifts off to Δ = {} before sinking (Δ(10) = {}).",
        fmt(dc1),
        fmt(mz0),
        fmt(stop_t(&rs)),
        fmt(dt),
        fmt(stop_t(&rn)),
        fmt(os_max),
        fmt(os_fin),
        fmt(on_max),
        fmt(on_fin)
    );
    sec.remarks.push(msg.clone());
    let notes = vec![
        format!(
            "softlub: with spin, {}; without spin, {}.",
            stop_sentence(&rs),
            stop_sentence(&rn)
        ),
        msg,
    ];
    Ok(PaperFigure {
        number: 3,
        name: "Magnus-like effect",
        figure: Figure {
            title: "Fig. 3 — Magnus-like effect: the gap with and without spin".into(),
            subtitle: format!(
                "{}; {} (Θ′(0) = 0 without spin)",
                params_line(&p),
                initial_line(ps)
            ),
            panels: vec![a, b],
            columns: 2,
            notes,
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: None,
    })
}
