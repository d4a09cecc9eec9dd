//! The figure model: a [`Figure`] is a grid of [`Panel`]s, each with named
//! [`Curve`]s, reference lines ([`RefLine`]), and for maps coloured cells
//! and markers. Nothing here draws: [`crate::layout`] places it and writes
//! SVG, [`mod@crate::render`] turns that into PNG or PDF.
//!
//! A curve that ends in a singularity carries an [`EndMark`]: it is drawn up to
//! its stop and the stop gets a marker. If the last point (the singular state)
//! lies far outside the range of the rest of the curve — a velocity that
//! diverges there — the curve ends at the last regular point instead, the
//! marker sits there and the legend says where the value went. The y-range is
//! always taken from the drawn data, so a divergence never becomes a vertical
//! spike that flattens everything else.
//!
//! Labels are markup (see [`crate::text`]): `$X_G'$`, `$\Delta_{c1}$`.

pub use crate::style::{Model, Rgb};

/// Marker drawn at the end of a curve that stopped (singularity, contact,
/// blow-up): the legend explains it.
#[derive(Debug, Clone, PartialEq)]
pub struct EndMark {
    /// Legend text, e.g. "singularity (normal, crash) at T = 0.8185".
    pub label: String,
}

/// A named curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text, markup (`None`: not in the legend).
    pub label: Option<String>,
    /// Name of the series in the data CSV (default: the label without markup).
    pub series: String,
    /// Points `(x, y)`; non-finite points are never drawn.
    pub points: Vec<(f64, f64)>,
    /// Colour (the case or quantity).
    pub color: Rgb,
    /// Model (the line style).
    pub model: Model,
    /// End marker for a stop.
    pub end: Option<EndMark>,
}

impl Curve {
    /// A curve of the asymptotic model (solid).
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: Rgb) -> Self {
        let label = label.into();
        Self {
            series: crate::text::plain(&label),
            label: Some(label),
            points,
            color,
            model: Model::Asymptotic,
            end: None,
        }
    }
    /// Same curve drawn in the style of another model.
    pub fn model(mut self, model: Model) -> Self {
        self.model = model;
        self
    }
    /// Same curve ending with a stop marker.
    pub fn ending(mut self, end: Option<EndMark>) -> Self {
        self.end = end;
        self
    }
    /// Same curve with another series name in the data CSV.
    pub fn series(mut self, name: impl Into<String>) -> Self {
        self.series = name.into();
        self
    }
}

/// Orientation of a reference line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orient {
    /// `y = value`.
    Horizontal,
    /// `x = value`.
    Vertical,
}

/// A labelled reference line across the panel (a closed-form value), drawn
/// in the one reference style and labelled in the margin.
#[derive(Debug, Clone, PartialEq)]
pub struct RefLine {
    /// Label (markup), e.g. `$\Delta_{c1}$ = 0.6198`.
    pub label: String,
    /// Position.
    pub value: f64,
    /// Orientation.
    pub orient: Orient,
}

impl RefLine {
    /// A horizontal line `y = value`.
    pub fn h(label: impl Into<String>, value: f64) -> Self {
        Self {
            label: label.into(),
            value,
            orient: Orient::Horizontal,
        }
    }
    /// A vertical line `x = value`.
    pub fn v(label: impl Into<String>, value: f64) -> Self {
        Self {
            label: label.into(),
            value,
            orient: Orient::Vertical,
        }
    }
}

/// A filled cell of a map, in data coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Lower-left corner.
    pub lo: (f64, f64),
    /// Upper-right corner.
    pub hi: (f64, f64),
    /// Fill.
    pub color: Rgb,
}

/// Shape of a marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// Filled circle.
    Dot,
    /// A cross (x).
    Cross,
}

/// A set of markers (points without a line).
#[derive(Debug, Clone, PartialEq)]
pub struct Markers {
    /// Legend text (markup).
    pub label: Option<String>,
    /// Series name in the data CSV.
    pub series: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: Rgb,
    /// Shape.
    pub shape: Shape,
    /// Radius in points.
    pub size: f64,
}

/// Where a panel's legend goes: always outside the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPlace {
    /// Under the axes.
    Below,
    /// Right of the axes (maps).
    Right,
    /// No legend: the panel repeats the curves of another panel whose legend
    /// explains them (a zoom, [`crate::zoom`]).
    Hidden,
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Caption above the axes, e.g. "(a) gap".
    pub title: String,
    /// Horizontal axis label (markup).
    pub x_label: String,
    /// Vertical axis label (markup).
    pub y_label: String,
    /// Curves.
    pub curves: Vec<Curve>,
    /// Reference lines.
    pub lines: Vec<RefLine>,
    /// Map cells.
    pub cells: Vec<Cell>,
    /// Legend entries of the cells' colours: (label, colour).
    pub swatches: Vec<(String, Rgb)>,
    /// Markers.
    pub markers: Vec<Markers>,
    /// Fixed horizontal range (default: the data range). Points outside are
    /// not drawn.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range (default: the drawn data and reference lines).
    pub y_range: Option<(f64, f64)>,
    /// Legend position.
    pub legend: LegendPlace,
}

impl Panel {
    /// An empty panel with axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            curves: Vec::new(),
            lines: Vec::new(),
            cells: Vec::new(),
            swatches: Vec::new(),
            markers: Vec::new(),
            x_range: None,
            y_range: None,
            legend: LegendPlace::Below,
        }
    }
}

/// A figure: title, panels in a grid; the prose belongs to its caption.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title line (the only text above the panels).
    pub title: String,
    /// Parameter line: first sentence of the caption (not drawn).
    pub subtitle: String,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Number of panel columns.
    pub columns: usize,
    /// Further caption sentences (not drawn).
    pub notes: Vec<String>,
    /// Nominal size of one panel at the default resolution
    /// ([`crate::render::DEFAULT_DPI`]) in pixels: the figure is
    /// `columns * width` wide; a panel grows downwards to fit its legend.
    pub panel_size: (u32, u32),
}

impl Figure {
    /// The caption: parameters and notes, plain prose for the report and
    /// the JSON sidecar.
    pub fn caption(&self) -> String {
        let mut s = crate::text::plain(&self.subtitle);
        for n in &self.notes {
            if !s.is_empty() {
                s.push(' ');
            }
            s.push_str(&crate::text::plain(n));
        }
        s
    }
}

/// A curve as it will be drawn: finite points inside the x-range, the marker
/// position, and (if the singular end point was left out because it diverges)
/// that point.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// Points drawn, in order.
    pub drawn: Vec<(f64, f64)>,
    /// Where the end marker goes (the last drawn point) if the curve has one.
    pub marker: Option<(f64, f64)>,
    /// The singular end point, when it was left out as diverging.
    pub diverged: Option<(f64, f64)>,
}

/// The tail of a curve with an end mark: the last `TAIL_FRAC` of its
/// horizontal extent, where a quantity that diverges at the stop blows up.
pub const TAIL_FRAC: f64 = 0.03;
/// In the tail, the curve is drawn while it stays within the range of the rest
/// of the curve (and the panel's reference lines) widened by this fraction of
/// that range on each side.
pub const DIVERGENCE_PAD: f64 = 0.5;

/// Prepare one curve for drawing (see [`Prepared`]). `ref_y` are the panel's
/// horizontal reference values (a singular height the curve runs into counts
/// as within range).
pub fn prepare(curve: &Curve, x_range: Option<(f64, f64)>, ref_y: &[f64]) -> Prepared {
    let inside = |x: f64| x_range.is_none_or(|(a, b)| x >= a && x <= b);
    let pts: Vec<(f64, f64)> = curve
        .points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && inside(*x))
        .collect();
    let last = curve.points.last().copied();
    let ends_here = curve.end.is_some() && last.is_some_and(|(x, _)| x.is_finite() && inside(x));
    if !ends_here || pts.len() < 3 {
        let marker = if ends_here { pts.last().copied() } else { None };
        let diverged = last.filter(|(_, y)| ends_here && !y.is_finite());
        return Prepared {
            drawn: pts,
            marker,
            diverged,
        };
    }
    // The body of the curve (before the tail) sets the band.
    let (x0, x1) = (pts[0].0, pts[pts.len() - 1].0);
    let x_tail = x1 - TAIL_FRAC * (x1 - x0);
    let body_end = pts.iter().rposition(|p| p.0 <= x_tail).unwrap_or(0).max(1);
    let (lo, hi) = y_extent(
        pts[..=body_end]
            .iter()
            .map(|p| p.1)
            .chain(ref_y.iter().copied().filter(|y| y.is_finite())),
    );
    let span = (hi - lo).max(1e-12 * hi.abs().max(lo.abs())).max(1e-300);
    let (blo, bhi) = (lo - DIVERGENCE_PAD * span, hi + DIVERGENCE_PAD * span);
    let mut drawn: Vec<(f64, f64)> = pts[..=body_end].to_vec();
    let mut diverged = None;
    for &(x, y) in &pts[body_end + 1..] {
        if y < blo || y > bhi {
            // Leave at the band edge, interpolated, and stop there.
            let (px, py) = *drawn.last().expect("body is not empty");
            let edge = if y < blo { blo } else { bhi };
            let u = ((edge - py) / (y - py)).clamp(0.0, 1.0);
            drawn.push((px + u * (x - px), edge));
            diverged = last;
            break;
        }
        drawn.push((x, y));
    }
    if diverged.is_none() && last.is_some_and(|(_, y)| !y.is_finite()) {
        diverged = last;
    }
    let marker = drawn.last().copied();
    Prepared {
        drawn,
        marker,
        diverged,
    }
}

/// The horizontal reference values of a panel.
pub fn ref_values(panel: &Panel) -> Vec<f64> {
    panel
        .lines
        .iter()
        .filter(|l| l.orient == Orient::Horizontal)
        .map(|l| l.value)
        .collect()
}

fn y_extent(ys: impl Iterator<Item = f64>) -> (f64, f64) {
    ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
        (a.min(y), b.max(y))
    })
}

/// The axis ranges of a panel: x from the fixed range or the drawn data;
/// y from the fixed range or the drawn data and the horizontal reference
/// lines, padded by 6 %. Always finite and non-empty.
pub fn panel_ranges(panel: &Panel, prepared: &[Prepared]) -> ((f64, f64), (f64, f64)) {
    let xs = prepared.iter().flat_map(|p| p.drawn.iter().map(|q| q.0));
    let ys = prepared.iter().flat_map(|p| p.drawn.iter().map(|q| q.1));
    let (xlo, xhi) = panel.x_range.unwrap_or_else(|| y_extent(xs));
    let hl = panel
        .lines
        .iter()
        .filter(|l| l.orient == Orient::Horizontal && l.value.is_finite())
        .map(|l| l.value);
    let (ylo, yhi) = panel
        .y_range
        .unwrap_or_else(|| pad(y_extent(ys.chain(hl)), 0.06));
    (sane((xlo, xhi)), sane((ylo, yhi)))
}

fn pad((a, b): (f64, f64), f: f64) -> (f64, f64) {
    let s = b - a;
    (a - f * s, b + f * s)
}

/// A finite, non-degenerate interval.
fn sane((a, b): (f64, f64)) -> (f64, f64) {
    if !a.is_finite() || !b.is_finite() || a > b {
        return (0.0, 1.0);
    }
    // Degenerate also when the values are round-off around 0 (e.g. X_G of a
    // purely normal motion, ~1e-18).
    let m = a.abs().max(b.abs());
    if b - a <= 1e-12 * m || b - a < 1e-14 {
        let mid = 0.5 * (a + b);
        let h = if m < 1e-9 { 1.0 } else { 0.1 * m };
        return (mid - h, mid + h);
    }
    (a, b)
}

/// The ranges of a map panel (cells and markers as well as curves).
pub fn content_ranges(panel: &Panel, prepared: &[Prepared]) -> ((f64, f64), (f64, f64)) {
    if panel.cells.is_empty() && panel.markers.is_empty() {
        return panel_ranges(panel, prepared);
    }
    let xs = prepared
        .iter()
        .flat_map(|p| p.drawn.iter().map(|q| q.0))
        .chain(panel.cells.iter().flat_map(|c| [c.lo.0, c.hi.0]))
        .chain(
            panel
                .markers
                .iter()
                .flat_map(|m| m.points.iter().map(|p| p.0)),
        );
    let ys = prepared
        .iter()
        .flat_map(|p| p.drawn.iter().map(|q| q.1))
        .chain(panel.cells.iter().flat_map(|c| [c.lo.1, c.hi.1]))
        .chain(
            panel
                .markers
                .iter()
                .flat_map(|m| m.points.iter().map(|p| p.1)),
        );
    let padding = if panel.cells.is_empty() { 0.04 } else { 0.0 };
    let x = panel.x_range.unwrap_or_else(|| pad(y_extent(xs), padding));
    let y = panel.y_range.unwrap_or_else(|| pad(y_extent(ys), padding));
    (sane(x), sane(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn synthetic_singular() -> Curve {
        // A velocity that diverges at the stop T = 1 like -1/(1.001 - t): the
        // samples, then the singular state itself with y = -1e11.
        let mut pts: Vec<(f64, f64)> = (0..1000)
            .map(|i| {
                let t = i as f64 / 1000.0;
                (t, -1.0 / (1.001 - t))
            })
            .collect();
        pts.push((1.0, -1e11));
        Curve::new("velocity", pts, Rgb::BLUE).ending(Some(EndMark {
            label: "singularity".into(),
        }))
    }

    /// A diverging quantity is drawn until it leaves the band of the rest of
    /// the curve; the marker sits at the exit, the y-range is bounded by the
    /// data range of the body, and the singular value is reported, not drawn.
    #[test]
    fn diverging_end_is_not_a_spike() {
        let c = synthetic_singular();
        let p = prepare(&c, None, &[]);
        assert_eq!(p.diverged, Some((1.0, -1e11)));
        assert_eq!(p.marker, p.drawn.last().copied());
        // Body: t <= 0.97, y in [-1/0.031, -1/1.001]; band widened by 50 %.
        let (blo, bhi) = (-1.0 / 0.031, -1.0 / 1.001);
        let band_lo = blo - 0.5 * (bhi - blo);
        let m = p.marker.unwrap();
        assert!((m.1 - band_lo).abs() < 1e-9 * band_lo.abs(), "{m:?}");
        assert!(m.0 > 0.97 && m.0 < 1.0);
        let mut panel = Panel::new("t", "T", "y");
        panel.curves.push(c);
        let (_, (ylo, yhi)) = panel_ranges(&panel, std::slice::from_ref(&p));
        let (lo, hi) = y_extent(p.drawn.iter().map(|q| q.1));
        assert!(ylo.is_finite() && yhi.is_finite());
        assert!(ylo >= lo - 0.07 * (hi - lo) && yhi <= hi + 0.07 * (hi - lo));
        assert!(ylo > -100.0, "{ylo}");
    }

    /// A bounded singular end (the gap reaching the singular height, which is
    /// a reference line of the panel) is drawn: the last point is the stop.
    #[test]
    fn bounded_singular_end_is_drawn_to_the_stop() {
        // Steep at the end, like Δ near Δc1 in Fig. 3.
        let pts: Vec<(f64, f64)> = (0..=100)
            .map(|i| {
                let t = i as f64 * 0.01;
                (t, 1.0 + 0.1 * t + 0.097 * t.powi(40))
            })
            .collect();
        let c =
            Curve::new("gap", pts.clone(), Rgb::BLUE).ending(Some(EndMark { label: "s".into() }));
        let p = prepare(&c, None, &[1.197]);
        assert_eq!(p.drawn, pts);
        assert_eq!(p.marker, pts.last().copied());
        assert!(p.diverged.is_none());
    }

    /// Without an end mark nothing is removed, non-finite points are skipped.
    #[test]
    fn normal_end_keeps_every_finite_point() {
        let mut pts: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, i as f64)).collect();
        pts.push((10.0, 1e9));
        pts.insert(3, (2.5, f64::NAN));
        let c = Curve::new("c", pts, Rgb::RED);
        let p = prepare(&c, None, &[]);
        assert_eq!(p.drawn.len(), 11);
        assert!(p.marker.is_none() && p.diverged.is_none());
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(sane((0.0, 0.0)), (-1.0, 1.0));
        let (a, b) = sane((-3e-19, 5e-19));
        assert!(a < -0.5 && b > 0.5, "{a} {b}");
        assert_eq!(sane((f64::NAN, 1.0)), (0.0, 1.0));
        let (a, b) = sane((2.0, 2.0));
        assert!(a < 2.0 && b > 2.0);
    }
}
