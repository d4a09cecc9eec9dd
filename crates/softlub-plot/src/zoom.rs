//! Zoom panels: a run that stops early on a long time axis gets an axis of
//! its own.
//!
//! A curve that ends in a stop (it carries an [`EndMark`](crate::chart::EndMark))
//! and reaches less than [`ZOOM_BELOW`] of its panel's horizontal axis is
//! squeezed against the left edge, its stop marker on top of the start.
//! [`add_zoom_row`] appends to the figure a copy of every such panel whose
//! axis ends just after the earliest of these stops, so that the run and its
//! marker are seen; the long panels stay as they are (a steady state quoted
//! at T is still drawn to T) and their legends explain the zoomed copies. Panels with a fixed horizontal range keep the
//! axis their figure chose and get no zoom.

use crate::chart::{prepare, ref_values, Figure, LegendPlace, Panel};
use crate::panels::restrict_lines;
use crate::text::number;

/// A stopped curve drawn on less than this fraction of its panel's
/// horizontal axis gets a zoom panel.
pub const ZOOM_BELOW: f64 = 0.25;
/// The zoom panel's axis runs this fraction past the stop (then up to two
/// significant digits), so the marker sits inside the frame.
pub const ZOOM_PAST: f64 = 0.08;

/// The horizontal extent of the finite points of a panel's curves.
fn x_extent(panel: &Panel) -> Option<(f64, f64)> {
    let xs = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|p| p.0);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    (lo < hi).then_some((lo, hi))
}

/// The earliest stop in a panel without a fixed range that lies within
/// [`ZOOM_BELOW`] of the start of its axis: (axis start, stop).
pub fn early_stop(panel: &Panel) -> Option<(f64, f64)> {
    if panel.x_range.is_some() {
        return None;
    }
    let (x0, x1) = x_extent(panel)?;
    let refs = ref_values(panel);
    panel
        .curves
        .iter()
        .filter(|c| c.end.is_some())
        .filter_map(|c| prepare(c, None, &refs).marker.map(|m| m.0))
        .filter(|&s| s > x0 && s - x0 < ZOOM_BELOW * (x1 - x0))
        .min_by(f64::total_cmp)
        .map(|s| (x0, s))
}

/// Round `x > 0` up to two significant digits (6.875 → 6.9).
fn ceil2(x: f64) -> f64 {
    let mag = 10f64.powf(x.log10().floor() - 1.0);
    ((x / mag - 1e-9).ceil() * mag).max(x)
}

/// A value of two significant digits as written: 6.9, 69, 0.013.
fn two_digits(x: f64) -> String {
    if !(1e-3..1e5).contains(&x.abs()) {
        return number(x);
    }
    let decimals = (1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The horizontal range of the zoom row of `fig`, if one of its panels has
/// an early stop: from the axis start to [`ZOOM_PAST`] past the earliest
/// stop, rounded up.
pub fn zoom_range(fig: &Figure) -> Option<(f64, f64)> {
    let (x0, s) = fig
        .panels
        .iter()
        .filter_map(early_stop)
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let end = x0 + ceil2((1.0 + ZOOM_PAST) * (s - x0));
    Some((x0, end))
}

/// Panel title with a new letter and the zoom's end: "(a) gap" becomes
/// "(c) gap, to $T$ = 6.9".
fn zoom_title(title: &str, letter: char, x_label: &str, end: f64) -> String {
    let rest = match title.strip_prefix('(').and_then(|t| t.split_once(") ")) {
        Some((_, r)) => r,
        None => title,
    };
    format!("({letter}) {rest}, to {x_label} = {}", two_digits(end))
}

/// Append to `fig` a zoomed copy of each panel with an early stop (see the
/// module documentation), all on the range [`zoom_range`]. Returns the
/// number of panels added.
pub fn add_zoom_row(fig: &mut Figure) -> usize {
    let Some(range) = zoom_range(fig) else {
        return 0;
    };
    let zoomed: Vec<Panel> = fig
        .panels
        .iter()
        .filter(|p| early_stop(p).is_some())
        .cloned()
        .collect();
    let n = zoomed.len();
    for mut p in zoomed {
        let letter = char::from(b'a' + (fig.panels.len() % 26) as u8);
        p.title = zoom_title(&p.title, letter, &p.x_label, range.1);
        p.x_range = Some(range);
        // The same curves as the long panel, whose legend explains them.
        p.legend = LegendPlace::Hidden;
        restrict_lines(&mut p);
        fig.panels.push(p);
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::{Curve, EndMark, Rgb};

    fn fig(stop: f64, long: f64) -> Figure {
        let mut p = Panel::new("(a) gap", "$T$", r"$\Delta$");
        let n = 400;
        let run = |t_end: f64| -> Vec<(f64, f64)> {
            (0..=n)
                .map(|i| {
                    let t = t_end * i as f64 / n as f64;
                    (t, 1.0 / (1.0 + t))
                })
                .collect()
        };
        p.curves.push(
            Curve::new("stops", run(stop), Rgb::BLUE).ending(Some(EndMark {
                label: "singularity".into(),
            })),
        );
        p.curves.push(Curve::new("long", run(long), Rgb::RED));
        Figure {
            title: "t".into(),
            subtitle: String::new(),
            panels: vec![p],
            columns: 1,
            notes: vec![],
            panel_size: (600, 400),
        }
    }

    /// A run stopping at 3 % of the axis (Fig. 7: T = 6.366 of 200) gets a
    /// zoom to 6.9; the stop lies inside it, past 90 % of it.
    #[test]
    fn an_early_stop_gets_a_zoom_panel_that_holds_it() {
        let mut f = fig(6.366, 200.0);
        assert_eq!(add_zoom_row(&mut f), 1);
        assert_eq!(f.panels.len(), 2);
        let z = &f.panels[1];
        let (a, b) = z.x_range.unwrap();
        assert_eq!(a, 0.0);
        assert!((b - 6.9).abs() < 1e-9, "{b}");
        assert!(6.366 < b && 6.366 / b > 0.9);
        assert_eq!(z.title, "(b) gap, to $T$ = 6.9");
        // The marker is drawn in the zoom (the stop is inside its range).
        let p = prepare(&z.curves[0], z.x_range, &[]);
        assert_eq!(p.marker, z.curves[0].points.last().copied());
        // The long panel is unchanged.
        assert_eq!(f.panels[0], fig(6.366, 200.0).panels[0]);
    }

    /// A stop at 40 % of the axis is visible as it is; a fixed range is the
    /// figure's choice; neither gets a zoom.
    #[test]
    fn a_late_stop_or_a_fixed_range_gets_none() {
        let mut f = fig(80.0, 200.0);
        assert_eq!(add_zoom_row(&mut f), 0);
        let mut f = fig(6.0, 200.0);
        f.panels[0].x_range = Some((0.0, 10.0));
        assert_eq!(add_zoom_row(&mut f), 0);
        assert_eq!(f.panels.len(), 1);
    }

    /// Two panels with the early stop: their zooms are (c) and (d), after
    /// the long (a) and (b), without legends of their own.
    #[test]
    fn zoom_panels_are_lettered_in_order() {
        let mut f = fig(6.366, 200.0);
        let mut b = f.panels[0].clone();
        b.title = "(b) tangential velocity".into();
        f.panels.push(b);
        assert_eq!(add_zoom_row(&mut f), 2);
        let titles: Vec<&str> = f.panels.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(
            titles,
            [
                "(a) gap",
                "(b) tangential velocity",
                "(c) gap, to $T$ = 6.9",
                "(d) tangential velocity, to $T$ = 6.9"
            ]
        );
        assert!(f.panels[2..]
            .iter()
            .all(|p| p.legend == LegendPlace::Hidden));
    }

    #[test]
    fn ceil2_rounds_up_to_two_digits() {
        assert!((ceil2(6.875) - 6.9).abs() < 1e-12);
        assert!((ceil2(1.3694) - 1.4).abs() < 1e-12);
        assert!((ceil2(0.0123) - 0.013).abs() < 1e-15);
        assert!(ceil2(7.0) >= 7.0 && ceil2(7.0) < 7.0 + 1e-9);
        assert_eq!(two_digits(ceil2(6.875)), "6.9");
        assert_eq!(two_digits(ceil2(68.75)), "69");
        assert_eq!(two_digits(ceil2(0.01234)), "0.013");
    }
}
