//! Fig. 6 — Spin-induced reversal.

use super::runs::prelude::*;

/// Fig. 6: its runs, plot and report section.
pub(super) fn build() -> Result<PaperFigure> {
    let preset = Preset::Fig6;
    let c = preset.case();
    let p = c.params;
    let r = asym(preset, c.t_end, c.t_end, 0.001)?;
    let (or, or_note) = tolerant(ModelKind::OrderReduced, preset, c.t_end, 0.005);
    let range = Some((0.0, 1.08 * stop_t(&r)));
    let rev = r.shape.reversal_t;
    let or_rev = or.as_ref().and_then(|o| o.shape.reversal_t);

    let mut xg = Panel::new("(a) tangential position", "$T$", "$X_G$");
    xg.curves.push(
        Curve::new("$X_G$ (asymptotic)", series(&r, |s| s.state.x_g), Rgb::BLUE)
            .ending(end_mark(&r)),
    );
    xg.curves
        .extend(or_curve(&or, "$X_G$, order-reduced", Rgb::BLUE, |s| {
            s.state.x_g
        }));
    let mut xv = Panel::new("(b) tangential velocity", "$T$", "$X_G'$");
    xv.curves.push(
        Curve::new(
            "$X_G'$ (asymptotic)",
            series(&r, |s| s.state.x_g_dot),
            Rgb::BLUE,
        )
        .ending(end_mark(&r)),
    );
    xv.curves
        .extend(or_curve(&or, "$X_G'$, order-reduced", Rgb::BLUE, |s| {
            s.state.x_g_dot
        }));
    xv.lines.push(RefLine::h("$X_G'$ = 0", 0.0));
    for pnl in [&mut xg, &mut xv] {
        pnl.x_range = range;
        if let Some(t) = rev {
            pnl.lines
                .push(RefLine::v(format!("reversal, $T$ = {}", number(t)), t));
        }
    }
    let xmax = r
        .trajectory
        .samples
        .iter()
        .map(|s| s.state.x_g)
        .fold(f64::NEG_INFINITY, f64::max);
    let mz0 = m_z(&p, 1.0);
    let mut sec = Section {
        rows: vec![
            Row::ours(
                "fig6_reversal_t",
                "reversal time (X_G′ changes sign)",
                "returns backwards (no number)",
                rev.unwrap_or(f64::NAN),
            ),
            Row::ours("fig6_x_g_max", "largest X_G before the reversal", "—", xmax),
            Row::text(
                "fig6_stop",
                "how the run ends",
                "keeps moving backwards",
                stop_sentence(&r),
            ),
            Row::ours("fig6_stop_t", "time of the singular stop", "—", stop_t(&r)),
            Row::ours(
                "fig6_m_z0",
                "effective mass m_z at T = 0",
                "not discussed",
                mz0,
            ),
            Row::text(
                "fig6_or_reversal",
                "order-reduced model: reversal",
                "—",
                match or_rev {
                    Some(t) => format!("at T = {}", fmt(t)),
                    None => format!(
                        "none up to T = {}",
                        or.as_ref()
                            .map(|o| fmt(stop_t(o)))
                            .unwrap_or_else(|| "n/a".into())
                    ),
                },
            ),
        ],
        stops: vec![],
        warnings: vec![],
        remarks: vec![],
    };
    collect(&mut sec, "fig6 (asymptotic)", &r);
    collect_tolerant(&mut sec, "fig6 (order-reduced)", &or, &or_note);
    let msg = format!(
        "The reversal is there (X_G′ = 0 at T = {}), but with m_z = {} < 0 from T = 0 (Δc1 = {} > 1) the asymptotic model is outside its validity all along; \
         the run ends soon after, at the tangential singular height, with X_G′ and Θ′ diverging ({}). The order-reduced model (positive mass) does not reverse.",
        rev.map(fmt).unwrap_or_else(|| "n/a".into()),
        fmt(mz0),
        fmt(normal_height(&p)),
        stop_sentence(&r)
    );
    sec.remarks.push(msg.clone());
    Ok(PaperFigure {
        number: 6,
        name: "Spin-induced reversal",
        figure: Figure {
            title: "Fig. 6 — Spin-induced reversal".into(),
            subtitle: format!("{}; {}", params_line(&p), initial_line(preset)),
            panels: vec![xg, xv],
            columns: 2,
            notes: vec![msg],
            panel_size: PANEL,
        },
        section: sec,
        extra_panel: None,
    })
}
