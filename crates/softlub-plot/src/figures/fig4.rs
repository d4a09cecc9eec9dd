//! Fig. 4 — Enhanced sedimentation.

use super::runs::prelude::*;

/// Fig. 4: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let (pa, pr) = (Preset::Fig4, Preset::Fig4Rigid);
    let c = pa.case();
    let p = c.params;
    let rs = asym(pa, c.t_end, c.t_end, 0.002)?;
    let cr = pr.case();
    let rr = solve(pr, ModelKind::Rigid, opts(cr.t_end, cr.t_end, 0.002))?;
    let (or, or_note) = tolerant(ModelKind::OrderReduced, pa, c.t_end, 0.002);
    let dc1 = normal_height(&p);
    let ts = stop_t(&rs);

    let mut gap = Panel::new("(a) gap", "$T$", r"$\Delta$");
    gap.curves.push(
        Curve::new(
            r"soft wall $\kappa$ = 0.1 (asymptotic)",
            series(&rs, |s| s.state.delta),
            Rgb::BLUE,
        )
        .ending(end_mark(&rs)),
    );
    gap.curves.push(
        Curve::new(
            r"rigid wall $\kappa$ = 0",
            series(&rr, |s| s.state.delta),
            Rgb::BLACK,
        )
        .model(Model::Rigid),
    );
    gap.curves
        .extend(or_curve(&or, "soft wall, order-reduced", Rgb::BLUE, |s| {
            s.state.delta
        }));
    gap.lines
        .push(RefLine::h(format!(r"$\Delta_{{c1}}$ {}", number(dc1)), dc1));
    // X_G stays 0 (a normal motion): a fact for the caption. The second
    // panel shows the sinking speed, which diverges at the crash.
    let mut xg = Panel::new("(b) sinking speed", "$T$", r"$\Delta'$");
    xg.curves.push(
        Curve::new(
            "soft wall (asymptotic)",
            series(&rs, |s| s.state.delta_dot),
            Rgb::BLUE,
        )
        .ending(end_mark(&rs)),
    );
    xg.curves.push(
        Curve::new("rigid wall", series(&rr, |s| s.state.delta_dot), Rgb::BLACK)
            .model(Model::Rigid),
    );
    xg.curves
        .extend(or_curve(&or, "soft wall, order-reduced", Rgb::BLUE, |s| {
            s.state.delta_dot
        }));

    let (h, kind) = match singular(&rs) {
        Some((_, h, k)) => (h, Some(k)),
        None => (f64::NAN, None),
    };
    let rig_at = delta_at(&rr, ts);
    let xmax = rs
        .trajectory
        .samples
        .iter()
        .chain(&rr.trajectory.samples)
        .map(|s| s.state.x_g.abs())
        .fold(0.0, f64::max);
    let mut sec = Section {
        rows: vec![
            Row::num(
                "fig4_singular_height",
                "singular height reached (det M = 0) vs Δc1 of Eq. (crit)",
                dc1,
                h,
            ),
            Row::ours(
                "fig4_singular_time",
                "time of the singular stop",
                "abrupt crash (no number)",
                ts,
            ),
            Row::text(
                "fig4_stop_kind",
                "kind of stop",
                "crashes downwards",
                kind.map(|k| singular_words(Block::Normal, k))
                    .unwrap_or_else(|| stop_sentence(&rs)),
            ),
            Row::ours(
                "fig4_rigid_delta_at_stop",
                "rigid wall: Δ at the soft-wall stop time",
                "larger (slower)",
                rig_at,
            ),
            Row::ours(
                "fig4_rigid_delta_end",
                "rigid wall: Δ(2)",
                "decreases gradually",
                rr.trajectory.stop.state.delta,
            ),
            Row::ours("fig4_x_g_max", "max |X_G| (both walls)", "0", xmax),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    collect(&mut sec, "fig4 (asymptotic)", &rs);
    collect(&mut sec, "fig4-rigid (rigid)", &rr);
    collect_tolerant(&mut sec, "fig4 (order-reduced)", &or, &or_note);
    sec.remarks.push(format!(
        "As in the paper: the soft-wall cylinder sediments faster than the rigid-wall one (at T = {} the rigid gap is {} against {}) and crashes at Δc1 = {} with Δ′ diverging; the rigid one decays smoothly to Δ(2) = {}. X_G stays 0.",
        fmt(ts),
        fmt(rig_at),
        fmt(h),
        fmt(dc1),
        fmt(rr.trajectory.stop.state.delta)
    ));
    let mut notes = vec![
        format!(
            "softlub: {} — the soft-wall curve ends there (marker); Δ′ diverges at the stop.",
            stop_sentence(&rs)
        ),
        format!(
            "Rigid wall: {}, Δ(2) = {}.",
            stop_sentence(&rr),
            fmt(rr.trajectory.stop.state.delta)
        ),
        "X_G stays 0 on both walls (a purely normal motion), so no panel shows it.".into(),
    ];
    if let (Some(o), None) = (&or, &or_note) {
        notes.push(format!(
            "Order-reduced model (dashed): {}.",
            stop_sentence(o)
        ));
    }
    if let Some(n) = or_note {
        notes.push(format!("Order-reduced model (dashed): {n}."));
        sec.remarks.push(format!("Order-reduced model: {n}."));
    }
    Ok(PaperFigure {
        number: 4,
        name: "Enhanced sedimentation",
        figure: Figure {
            title: "Fig. 4 — Enhanced sedimentation: soft and rigid wall".into(),
            subtitle: format!(
                "α = 0, ξ = 1, κ = 0.1 (soft) / 0 (rigid), ε = 0.1; {}",
                initial_line(pa)
            ),
            panels: vec![gap, xg],
            columns: 2,
            notes,
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: None,
    })
}
