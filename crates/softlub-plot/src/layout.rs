//! Placing a [`Figure`] on the page and writing it as SVG.
//!
//! Units are points (1/72 in). Each panel is a plot area with ticks and
//! axis labels; its legend sits under it (or, for maps, right of it),
//! reference-line labels sit in the margin beside the plot area (right of
//! it for horizontal lines, above it for vertical ones), so that no label
//! covers data. [`layout`] returns the SVG text and every box it placed
//! ([`Placed`]), which the tests check for overlaps.

use crate::chart::{
    content_ranges, prepare, ref_values, Curve, Figure, LegendPlace, Orient, Panel, Prepared, Shape,
};
use crate::style::{Model, Rgb, REF_COLOR, REF_DASH, REF_WIDTH};
use crate::text::{self, Shift, FAMILY, SCRIPT_SCALE, SUB_SHIFT, SUP_SHIFT};
use std::fmt::Write;

/// Points per pixel at the default resolution (the nominal panel sizes are
/// given in pixels at [`crate::render::DEFAULT_DPI`]).
pub const PT_PER_PX: f64 = 72.0 / crate::render::DEFAULT_DPI;

const TITLE: f64 = 10.5;
const PANEL_TITLE: f64 = 9.0;
const AXIS: f64 = 9.0;
const TICK: f64 = 7.5;
const LEGEND: f64 = 7.5;
const REF: f64 = 7.0;
const TICK_LEN: f64 = 3.0;
/// Clearance between a label or legend and the left or right edge of its
/// panel's cell (for the outer columns, the page edge), in points.
pub const EDGE: f64 = 6.0;
/// Gap between a horizontal reference line's end and its label, in points.
const REF_GAP: f64 = 5.0;

/// A rectangle on the page (points, y downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BBox {
    /// Left.
    pub x0: f64,
    /// Top.
    pub y0: f64,
    /// Right.
    pub x1: f64,
    /// Bottom.
    pub y1: f64,
}

impl BBox {
    /// Whether the interiors overlap.
    pub fn intersects(&self, o: &BBox) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    fn of_points(pts: impl Iterator<Item = (f64, f64)>) -> Option<BBox> {
        let mut b: Option<BBox> = None;
        for (x, y) in pts {
            let e = b.get_or_insert(BBox {
                x0: x,
                y0: y,
                x1: x,
                y1: y,
            });
            e.x0 = e.x0.min(x);
            e.x1 = e.x1.max(x);
            e.y0 = e.y0.min(y);
            e.y1 = e.y1.max(y);
        }
        b
    }
}

/// What a placed box holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// The figure title.
    Title,
    /// A panel title.
    PanelTitle,
    /// An axis label.
    AxisLabel,
    /// A tick label.
    TickLabel,
    /// A reference line's label.
    RefLabel,
    /// A panel's legend box.
    Legend,
    /// The drawn data of one curve or marker set (`panel`, `series`).
    Data(usize, String),
    /// A panel's plot area.
    PlotArea(usize),
    /// A panel's cell: the part of the page that holds its plot area,
    /// labels and legend.
    Cell(usize),
}

/// One placed box.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    /// What it is.
    pub kind: Kind,
    /// Where.
    pub bbox: BBox,
    /// Its text, for labels (markup).
    pub text: String,
}

/// A laid-out figure.
#[derive(Debug, Clone)]
pub struct Laid {
    /// Page width in points.
    pub width: f64,
    /// Page height in points.
    pub height: f64,
    /// The SVG document.
    pub svg: String,
    /// Every box placed.
    pub boxes: Vec<Placed>,
}

/// Nice tick positions covering `[lo, hi]`, about `n` of them.
pub fn ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, f64) {
    let span = (hi - lo).abs().max(1e-300);
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    let v = (first..=last).map(|k| k as f64 * step).collect();
    (v, step)
}

/// A tick label with as many decimals as the step needs; true minus sign;
/// a power of ten for very large or small values.
pub fn tick_label(v: f64, step: f64) -> String {
    let v = if v.abs() < 1e-9 * step { 0.0 } else { v };
    let a = step.abs();
    if !(1e-4..1e5).contains(&a) {
        return text::number(v);
    }
    let dec = if a >= 1.0 {
        if (step - step.round()).abs() < 1e-9 {
            0
        } else {
            1
        }
    } else {
        let d = (-a.log10()).ceil() as usize;
        // 0.25 needs 2 decimals, 0.2 needs 1.
        if ((step * 10f64.powi(d as i32)) - (step * 10f64.powi(d as i32)).round()).abs() > 1e-6 {
            d + 1
        } else {
            d
        }
    };
    let s = format!("{:.dec$}", v.abs());
    if v < 0.0 {
        format!("−{s}")
    } else {
        s
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Write markup as an SVG `<text>` with tspans (italic, sub/superscripts
/// by `dy`). `anchor` is `start`, `middle` or `end`.
fn svg_text(out: &mut String, markup: &str, x: f64, y: f64, size: f64, anchor: &str, extra: &str) {
    let spans = text::parse(markup);
    let _ = write!(
        out,
        r#"<text x="{x:.2}" y="{y:.2}" font-size="{size}" text-anchor="{anchor}"{extra}>"#
    );
    let mut cur = 0.0;
    for sp in &spans {
        let target = match sp.shift {
            Shift::Base => 0.0,
            Shift::Sub => SUB_SHIFT * size,
            Shift::Sup => -SUP_SHIFT * size,
        };
        let mut attrs = String::new();
        if (target - cur).abs() > 1e-9 {
            let _ = write!(attrs, r#" dy="{:.2}""#, target - cur);
            cur = target;
        }
        if sp.shift != Shift::Base {
            let _ = write!(attrs, r#" font-size="{:.2}""#, size * SCRIPT_SCALE);
        }
        if sp.italic {
            attrs.push_str(r#" font-style="italic""#);
        }
        let _ = write!(out, "<tspan{attrs}>{}</tspan>", esc(&sp.text));
    }
    out.push_str("</text>\n");
}

/// The box of a text placed at `(x, y)` (baseline) with `anchor`.
fn text_box(markup: &str, x: f64, y: f64, size: f64, anchor: &str) -> BBox {
    let w = text::width(markup, size);
    let (asc, desc) = text::extent(markup, size);
    let x0 = match anchor {
        "middle" => x - w / 2.0,
        "end" => x - w,
        _ => x,
    };
    BBox {
        x0,
        y0: y - asc,
        x1: x0 + w,
        y1: y + desc,
    }
}

fn stroke_attrs(color: Rgb, model: Model) -> String {
    let mut s = format!(
        r#" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round""#,
        color.hex(),
        model.width()
    );
    if model == Model::ClosedForm {
        s = format!(
            r#" fill="none" stroke="{}" stroke-width="{REF_WIDTH}" stroke-linejoin="round""#,
            REF_COLOR.hex()
        );
    }
    if let Some(d) = model.dash() {
        let _ = write!(s, r#" stroke-dasharray="{d}""#);
    }
    if model == Model::Rigid {
        s.push_str(r#" stroke-linecap="round""#);
    }
    s
}

/// One legend entry: its sample and text.
enum Sample {
    Line(Rgb, Model),
    Ref,
    Stop(Rgb),
    Swatch(Rgb),
    Marker(Rgb, Shape),
}

struct Entry {
    sample: Sample,
    /// One or more lines (a long entry is wrapped).
    lines: Vec<String>,
}

impl Entry {
    fn new(sample: Sample, text: String) -> Self {
        Entry {
            sample,
            lines: vec![text],
        }
    }
    fn width(&self) -> f64 {
        SAMPLE_W
            + 3.0
            + self
                .lines
                .iter()
                .map(|l| text::width(l, LEGEND))
                .fold(0.0, f64::max)
    }
}

/// A relation sign between a label and its value ("=", "≈", "<" ...).
fn is_relation(word: &str) -> bool {
    matches!(
        word.trim_matches('$'),
        "=" | "≈" | "<" | ">" | "≤" | "≥" | r"\approx" | r"\le" | r"\ge"
    )
}

/// A word that is a number ("0.79", "−2.5", "6.366,", "$10^3$").
fn is_number(word: &str) -> bool {
    let w = word.trim_start_matches('$');
    let w = w
        .strip_prefix('−')
        .or_else(|| w.strip_prefix('-'))
        .unwrap_or(w);
    w.starts_with(|c: char| c.is_ascii_digit())
}

/// The unbreakable pieces of markup: words split at spaces outside
/// `$...$`, with a number or a relation sign kept on the word before it
/// ("paper ≈ 0.79", "$T$ = 6.366" never break), and "Eq." on the name after
/// it ("Eq. (tresh)").
fn chunks(markup: &str) -> Vec<String> {
    let mut words: Vec<String> = Vec::new();
    let mut cur = String::new();
    let mut in_math = false;
    for c in markup.chars() {
        if c == '$' {
            in_math = !in_math;
        }
        if c == ' ' && !in_math {
            words.push(std::mem::take(&mut cur));
        } else {
            cur.push(c);
        }
    }
    words.push(cur);
    let mut out: Vec<String> = Vec::new();
    let mut glue_next = false;
    for word in words {
        let glue = glue_next || is_relation(&word) || is_number(&word);
        // "Eq. (tresh)": an equation's name stays with its label too.
        glue_next = is_relation(&word) || word == "Eq." || word == "Eqs.";
        match out.last_mut() {
            Some(last) if glue => {
                last.push(' ');
                last.push_str(&word);
            }
            _ => out.push(word),
        }
    }
    out
}

/// Split markup into lines no wider than `w`, breaking only between
/// [`chunks`] (a single chunk wider than `w` stays whole).
fn wrap_markup(markup: &str, size: f64, w: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for chunk in chunks(markup) {
        match lines.last_mut() {
            Some(l) if text::width(&format!("{l} {chunk}"), size) <= w => {
                l.push(' ');
                l.push_str(&chunk);
            }
            _ => lines.push(chunk),
        }
    }
    lines
}

const SAMPLE_W: f64 = 18.0;
const ENTRY_GAP: f64 = 9.0;
const LEGEND_ROW: f64 = LEGEND * 1.45;

fn entries(panel: &Panel, prepared: &[Prepared]) -> Vec<Entry> {
    let mut v = Vec::new();
    for (c, p) in panel.curves.iter().zip(prepared) {
        if let Some(l) = &c.label {
            let sample = if c.model == Model::ClosedForm {
                Sample::Ref
            } else {
                Sample::Line(c.color, c.model)
            };
            v.push(Entry::new(sample, l.clone()));
        }
        if let (Some(end), Some(_)) = (&c.end, p.marker) {
            let mut lines = vec![end.label.clone()];
            if let Some((_, y)) = p.diverged {
                lines.push(format!("value at the stop {} (off scale)", text::number(y)));
            }
            if !v.iter().any(|e: &Entry| e.lines == lines) {
                v.push(Entry {
                    sample: Sample::Stop(c.color),
                    lines,
                });
            }
        }
    }
    for m in &panel.markers {
        if let Some(l) = &m.label {
            v.push(Entry::new(Sample::Marker(m.color, m.shape), l.clone()));
        }
    }
    for (l, c) in &panel.swatches {
        v.push(Entry::new(Sample::Swatch(*c), l.clone()));
    }
    v
}

/// Wrap every entry to the width available.
fn fit(entries: &mut [Entry], w: f64) {
    for e in entries {
        let lines: Vec<String> = e
            .lines
            .iter()
            .flat_map(|l| wrap_markup(l, LEGEND, w - SAMPLE_W - 3.0))
            .collect();
        e.lines = lines;
    }
}

/// Flow the entries into rows no wider than `w`: (row, x offset) per entry,
/// and the number of rows. An entry of several lines takes as many rows.
fn flow(entries: &[Entry], w: f64) -> (Vec<(usize, f64)>, usize) {
    let mut pos = Vec::new();
    let (mut row, mut x) = (0, 0.0);
    for e in entries {
        let ew = e.width();
        if x > 0.0 && (x + ew > w || e.lines.len() > 1) {
            row += 1;
            x = 0.0;
        }
        pos.push((row, x));
        if e.lines.len() > 1 {
            row += e.lines.len();
            x = 0.0;
        } else {
            x += ew + ENTRY_GAP;
        }
    }
    let rows = if x > 0.0 { row + 1 } else { row };
    (pos, rows)
}

/// Left offset of a legend under the axes, within its cell.
fn legend_x0(left: f64) -> f64 {
    left.min(30.0)
}

/// Width available to a legend under the axes of a panel with left margin
/// `left`: to the clearance [`EDGE`] before the cell's right edge.
fn legend_width(cell_w: f64, left: f64) -> f64 {
    cell_w - legend_x0(left) - EDGE
}

/// Margins of one panel.
struct Margins {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    legend_w: f64,
}

struct PanelPlan {
    prepared: Vec<Prepared>,
    xr: (f64, f64),
    yr: (f64, f64),
    xt: (Vec<f64>, f64),
    yt: (Vec<f64>, f64),
    entries: Vec<Entry>,
    m: Margins,
}

fn plan(panel: &Panel, cell_w: f64) -> PanelPlan {
    let refs = ref_values(panel);
    let prepared: Vec<Prepared> = panel
        .curves
        .iter()
        .map(|c| prepare(c, panel.x_range, &refs))
        .collect();
    let (xr, yr) = content_ranges(panel, &prepared);
    let yt = ticks(yr.0, yr.1, 5);
    let ylabels: Vec<String> = yt.0.iter().map(|v| tick_label(*v, yt.1)).collect();
    let yw = ylabels
        .iter()
        .map(|l| text::width(l, TICK))
        .fold(0.0, f64::max);
    let left = 3.0 + AXIS * 1.25 + 3.0 + yw + TICK_LEN + 2.0;
    let hrefs: Vec<&str> = panel
        .lines
        .iter()
        .filter(|l| l.orient == Orient::Horizontal && l.value >= yr.0 && l.value <= yr.1)
        .map(|l| l.label.as_str())
        .collect();
    let right_labels = hrefs
        .iter()
        .map(|l| text::width(l, REF))
        .fold(0.0, f64::max);
    let mut entries = if panel.legend == LegendPlace::Hidden {
        Vec::new()
    } else {
        entries(panel, &prepared)
    };
    let legend_right = panel.legend == LegendPlace::Right;
    if legend_right {
        fit(&mut entries, 0.4 * cell_w);
    } else {
        fit(&mut entries, legend_width(cell_w, left));
    }
    let legend_w = if legend_right {
        entries.iter().map(Entry::width).fold(0.0, f64::max) + 8.0
    } else {
        0.0
    };
    let mut right = if right_labels > 0.0 {
        REF_GAP + right_labels + EDGE
    } else {
        EDGE
    } + legend_w;
    let has_v = panel
        .lines
        .iter()
        .any(|l| l.orient == Orient::Vertical && l.value >= xr.0 && l.value <= xr.1);
    let top = PANEL_TITLE * 1.6 + if has_v { REF * 1.5 } else { 0.0 };
    // The x ticks must not collide: fewer if their labels are wide.
    let plot_w = (cell_w - left - right).max(40.0);
    let mut n = 6;
    let mut xt = ticks(xr.0, xr.1, n);
    loop {
        let widest =
            xt.0.iter()
                .map(|v| text::width(&tick_label(*v, xt.1), TICK))
                .fold(0.0, f64::max);
        let spacing = plot_w * xt.1 / (xr.1 - xr.0).max(1e-300);
        if widest + 4.0 <= spacing || n <= 2 {
            break;
        }
        n -= 1;
        xt = ticks(xr.0, xr.1, n);
    }
    // The last x tick label is centred on its tick: when that tick is near
    // the right edge of the plot area, half the label hangs into the right
    // margin, which must hold it (with the clearance EDGE) so that it stays
    // in the cell and on the page.
    if let Some(&last) = xt.0.last() {
        let half = text::width(&tick_label(last, xt.1), TICK) / 2.0;
        let inside = plot_w * (xr.1 - last) / (xr.1 - xr.0).max(1e-300);
        right = right.max(legend_w + half - inside + EDGE);
    }
    let legend_rows = if legend_right {
        0
    } else {
        flow(&entries, legend_width(cell_w, left)).1
    };
    let bottom = TICK_LEN + TICK * 1.4 + AXIS * 1.5 + legend_rows as f64 * LEGEND_ROW + 4.0;
    PanelPlan {
        prepared,
        xr,
        yr,
        xt,
        yt,
        entries,
        m: Margins {
            left,
            right,
            top,
            bottom,
            legend_w,
        },
    }
}

/// Lay out a figure: the SVG and every box placed.
pub fn layout(fig: &Figure) -> Laid {
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let cell_w = fig.panel_size.0 as f64 * PT_PER_PX;
    let nominal_h = fig.panel_size.1 as f64 * PT_PER_PX;
    let width = cell_w * cols as f64;
    let header = if fig.title.is_empty() {
        4.0
    } else {
        TITLE * 2.0
    };
    let plans: Vec<PanelPlan> = fig.panels.iter().map(|p| plan(p, cell_w)).collect();
    // Plot areas of one figure share a height: the nominal cell less the
    // largest fixed margins (legend rows excluded, they add below).
    let base_top = plans.iter().map(|p| p.m.top).fold(0.0, f64::max);
    let base_bottom = TICK_LEN + TICK * 1.4 + AXIS * 1.5 + 4.0;
    let plot_h = (nominal_h - base_top - base_bottom).max(60.0);
    let row_h: Vec<f64> = (0..rows)
        .map(|r| {
            plans
                .iter()
                .skip(r * cols)
                .take(cols)
                .map(|p| base_top + plot_h + p.m.bottom)
                .fold(nominal_h, f64::max)
        })
        .collect();
    let height = header + row_h.iter().sum::<f64>() + 4.0;
    let mut svg = String::new();
    let _ = write!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.2}pt" height="{height:.2}pt" viewBox="0 0 {width:.2} {height:.2}" font-family="{FAMILY}, sans-serif">
<rect x="0" y="0" width="{width:.2}" height="{height:.2}" fill="white"/>
"#
    );
    let mut boxes = Vec::new();
    if !fig.title.is_empty() {
        let (x, y) = (10.0, TITLE * 1.35);
        // A title wider than the page (a narrow map with a long parameter
        // list) is set smaller so that it ends 10 pt inside the page.
        let w = text::width(&fig.title, TITLE);
        let size = if w > width - 2.0 * x {
            TITLE * (width - 2.0 * x) / w
        } else {
            TITLE
        };
        svg_text(
            &mut svg,
            &fig.title,
            x,
            y,
            size,
            "start",
            r#" font-weight="bold""#,
        );
        boxes.push(Placed {
            kind: Kind::Title,
            bbox: text_box(&fig.title, x, y, size, "start"),
            text: fig.title.clone(),
        });
    }
    let mut y_row = header;
    for (i, (panel, pl)) in fig.panels.iter().zip(&plans).enumerate() {
        let (r, c) = (i / cols, i % cols);
        if c == 0 && r > 0 {
            y_row += row_h[r - 1];
        }
        let cx = c as f64 * cell_w;
        let area = BBox {
            x0: cx + pl.m.left,
            y0: y_row + base_top,
            x1: cx + cell_w - pl.m.right,
            y1: y_row + base_top + plot_h,
        };
        boxes.push(Placed {
            kind: Kind::Cell(i),
            bbox: BBox {
                x0: cx,
                y0: y_row,
                x1: cx + cell_w,
                y1: y_row + row_h[r],
            },
            text: String::new(),
        });
        draw_panel(&mut svg, &mut boxes, i, panel, pl, area, cx, cell_w);
    }
    svg.push_str("</svg>\n");
    Laid {
        width,
        height,
        svg,
        boxes,
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_panel(
    svg: &mut String,
    boxes: &mut Vec<Placed>,
    index: usize,
    panel: &Panel,
    pl: &PanelPlan,
    a: BBox,
    cx: f64,
    cell_w: f64,
) {
    let (xr, yr) = (pl.xr, pl.yr);
    let sx = |x: f64| a.x0 + (x - xr.0) / (xr.1 - xr.0) * (a.x1 - a.x0);
    let sy = |y: f64| a.y1 - (y - yr.0) / (yr.1 - yr.0) * (a.y1 - a.y0);
    boxes.push(Placed {
        kind: Kind::PlotArea(index),
        bbox: a,
        text: String::new(),
    });
    let clip = format!("clip{index}");
    let _ = writeln!(
        svg,
        r#"<clipPath id="{clip}"><rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}"/></clipPath>"#,
        a.x0,
        a.y0,
        a.x1 - a.x0,
        a.y1 - a.y0
    );
    // Panel title.
    if !panel.title.is_empty() {
        let (tx, ty) = (
            a.x0,
            a.y0 - if pl.m.top > PANEL_TITLE * 1.7 {
                REF * 1.5
            } else {
                0.0
            } - PANEL_TITLE * 0.55,
        );
        svg_text(svg, &panel.title, tx, ty, PANEL_TITLE, "start", "");
        boxes.push(Placed {
            kind: Kind::PanelTitle,
            bbox: text_box(&panel.title, tx, ty, PANEL_TITLE, "start"),
            text: panel.title.clone(),
        });
    }

    // Cells, reference lines, curves, markers (clipped to the plot area).
    let _ = writeln!(svg, r#"<g clip-path="url(#{clip})">"#);
    // Flat cells are drawn without anti-aliasing: the blended edges of two
    // neighbours (coverage a and 1 - a) let the white background through as
    // faint seams across the map.
    if !panel.cells.is_empty() {
        svg.push_str("<g shape-rendering=\"crispEdges\">\n");
    }
    for cell in &panel.cells {
        let (x0, x1) = (sx(cell.lo.0), sx(cell.hi.0));
        let (y0, y1) = (sy(cell.hi.1), sy(cell.lo.1));
        // A hair wider than the cell: no white seams between neighbours.
        let _ = writeln!(
            svg,
            r#"<rect x="{:.3}" y="{:.3}" width="{:.3}" height="{:.3}" fill="{}"/>"#,
            x0.min(x1) - 0.05,
            y0.min(y1) - 0.05,
            (x1 - x0).abs() + 0.1,
            (y1 - y0).abs() + 0.1,
            cell.color.hex()
        );
    }
    if !panel.cells.is_empty() {
        svg.push_str("</g>\n");
    }
    for l in &panel.lines {
        if !l.value.is_finite() {
            continue;
        }
        let (p, q) = match l.orient {
            Orient::Horizontal if l.value >= yr.0 && l.value <= yr.1 => {
                ((a.x0, sy(l.value)), (a.x1, sy(l.value)))
            }
            Orient::Vertical if l.value >= xr.0 && l.value <= xr.1 => {
                ((sx(l.value), a.y0), (sx(l.value), a.y1))
            }
            _ => continue,
        };
        let _ = writeln!(
            svg,
            r#"<path d="M{:.2} {:.2}L{:.2} {:.2}" fill="none" stroke="{}" stroke-width="{REF_WIDTH}" stroke-dasharray="{REF_DASH}"/>"#,
            p.0,
            p.1,
            q.0,
            q.1,
            REF_COLOR.hex()
        );
    }
    for (c, p) in panel.curves.iter().zip(&pl.prepared) {
        curve_path(svg, c, &p.drawn, &sx, &sy);
        let pts = p
            .drawn
            .iter()
            .map(|q| (sx(q.0), sy(q.1)))
            .filter(|q| q.0 >= a.x0 - 0.5 && q.0 <= a.x1 + 0.5);
        if let Some(mut b) = BBox::of_points(pts) {
            b.x0 = b.x0.max(a.x0);
            b.x1 = b.x1.min(a.x1);
            b.y0 = b.y0.max(a.y0);
            b.y1 = b.y1.min(a.y1);
            boxes.push(Placed {
                kind: Kind::Data(index, c.series.clone()),
                bbox: b,
                text: String::new(),
            });
        }
    }
    for m in &panel.markers {
        // Size 0: data only (the centres of map cells), not drawn.
        if m.size > 0.0 {
            for &(x, y) in &m.points {
                marker(svg, (sx(x), sy(y)), m.color, m.shape, m.size);
            }
        }
        if let Some(b) = BBox::of_points(m.points.iter().map(|&(x, y)| (sx(x), sy(y)))) {
            let r = m.size;
            boxes.push(Placed {
                kind: Kind::Data(index, m.series.clone()),
                bbox: BBox {
                    x0: (b.x0 - r).max(a.x0),
                    y0: (b.y0 - r).max(a.y0),
                    x1: (b.x1 + r).min(a.x1),
                    y1: (b.y1 + r).min(a.y1),
                },
                text: String::new(),
            });
        }
    }
    svg.push_str("</g>\n");
    // Stop markers on top, unclipped (a stop on the frame stays visible).
    for (c, p) in panel.curves.iter().zip(&pl.prepared) {
        if let (Some(_), Some(m)) = (&c.end, p.marker) {
            stop_marker(svg, (sx(m.0), sy(m.1)), c.color);
        }
    }

    // Frame and ticks.
    let _ = writeln!(
        svg,
        r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="black" stroke-width="0.7"/>"#,
        a.x0,
        a.y0,
        a.x1 - a.x0,
        a.y1 - a.y0
    );
    let mut tick_path = String::new();
    for &v in &pl.xt.0 {
        let x = sx(v);
        let _ = write!(tick_path, "M{x:.2} {:.2}v{TICK_LEN}", a.y1);
        let label = tick_label(v, pl.xt.1);
        let y = a.y1 + TICK_LEN + TICK * 1.05;
        svg_text(svg, &label, x, y, TICK, "middle", "");
        boxes.push(Placed {
            kind: Kind::TickLabel,
            bbox: text_box(&label, x, y, TICK, "middle"),
            text: label,
        });
    }
    for &v in &pl.yt.0 {
        let y = sy(v);
        let _ = write!(tick_path, "M{:.2} {y:.2}h-{TICK_LEN}", a.x0);
        let label = tick_label(v, pl.yt.1);
        let (x, yb) = (a.x0 - TICK_LEN - 2.0, y + TICK * 0.36);
        svg_text(svg, &label, x, yb, TICK, "end", "");
        boxes.push(Placed {
            kind: Kind::TickLabel,
            bbox: text_box(&label, x, yb, TICK, "end"),
            text: label,
        });
    }
    let _ = writeln!(
        svg,
        r#"<path d="{tick_path}" stroke="black" stroke-width="0.7"/>"#
    );
    // Axis labels.
    let (xx, xy) = (
        (a.x0 + a.x1) / 2.0,
        a.y1 + TICK_LEN + TICK * 1.4 + AXIS * 1.05,
    );
    svg_text(svg, &panel.x_label, xx, xy, AXIS, "middle", "");
    boxes.push(Placed {
        kind: Kind::AxisLabel,
        bbox: text_box(&panel.x_label, xx, xy, AXIS, "middle"),
        text: panel.x_label.clone(),
    });
    let ywidest = pl
        .yt
        .0
        .iter()
        .map(|v| text::width(&tick_label(*v, pl.yt.1), TICK))
        .fold(0.0, f64::max);
    let lx = a.x0 - TICK_LEN - 2.0 - ywidest - 3.0 - AXIS * 0.25;
    let ly = (a.y0 + a.y1) / 2.0;
    svg_text(
        svg,
        &panel.y_label,
        lx,
        ly,
        AXIS,
        "middle",
        &format!(r#" transform="rotate(-90 {lx:.2} {ly:.2})""#),
    );
    {
        let w = text::width(&panel.y_label, AXIS);
        let (asc, desc) = text::extent(&panel.y_label, AXIS);
        boxes.push(Placed {
            kind: Kind::AxisLabel,
            bbox: BBox {
                x0: lx - asc,
                y0: ly - w / 2.0,
                x1: lx + desc,
                y1: ly + w / 2.0,
            },
            text: panel.y_label.clone(),
        });
    }
    ref_labels(svg, boxes, panel, pl, a, &sx, &sy);
    legend(svg, boxes, pl, a, cx, cell_w);
}

fn curve_path(
    svg: &mut String,
    c: &Curve,
    pts: &[(f64, f64)],
    sx: &dyn Fn(f64) -> f64,
    sy: &dyn Fn(f64) -> f64,
) {
    if pts.len() < 2 {
        return;
    }
    let mut d = String::with_capacity(pts.len() * 14);
    for (k, &(x, y)) in pts.iter().enumerate() {
        let _ = write!(
            d,
            "{}{:.2} {:.2}",
            if k == 0 { "M" } else { "L" },
            sx(x),
            sy(y)
        );
    }
    let _ = writeln!(svg, r#"<path d="{d}"{}/>"#, stroke_attrs(c.color, c.model));
}

fn stop_marker(svg: &mut String, (x, y): (f64, f64), color: Rgb) {
    let _ = writeln!(
        svg,
        r#"<circle cx="{x:.2}" cy="{y:.2}" r="2.8" fill="{}" stroke="black" stroke-width="0.7"/>"#,
        color.hex()
    );
}

fn marker(svg: &mut String, (x, y): (f64, f64), color: Rgb, shape: Shape, r: f64) {
    match shape {
        Shape::Dot => {
            let _ = writeln!(
                svg,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{r}" fill="{}"/>"#,
                color.hex()
            );
        }
        Shape::Cross => {
            let _ = writeln!(
                svg,
                r#"<path d="M{:.2} {:.2}l{:.2} {:.2}M{:.2} {:.2}l{:.2} {:.2}" stroke="{}" stroke-width="1.3"/>"#,
                x - r,
                y - r,
                2.0 * r,
                2.0 * r,
                x - r,
                y + r,
                2.0 * r,
                -2.0 * r,
                color.hex()
            );
        }
    }
}

/// Reference labels in the margins: horizontal lines right of the plot
/// area at their height (pushed apart when close, with a short leader),
/// vertical lines above it.
#[allow(clippy::too_many_arguments)]
fn ref_labels(
    svg: &mut String,
    boxes: &mut Vec<Placed>,
    panel: &Panel,
    pl: &PanelPlan,
    a: BBox,
    sx: &dyn Fn(f64) -> f64,
    sy: &dyn Fn(f64) -> f64,
) {
    let (xr, yr) = (pl.xr, pl.yr);
    let mut hs: Vec<(f64, &str)> = panel
        .lines
        .iter()
        .filter(|l| {
            l.orient == Orient::Horizontal
                && l.value.is_finite()
                && l.value >= yr.0
                && l.value <= yr.1
        })
        .map(|l| (sy(l.value), l.label.as_str()))
        .collect();
    hs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let gap = REF * 1.25;
    let mut ys: Vec<f64> = hs.iter().map(|h| h.0).collect();
    for k in 1..ys.len() {
        if ys[k] < ys[k - 1] + gap {
            ys[k] = ys[k - 1] + gap;
        }
    }
    // Pushed past the bottom: shift the stack up (clear of the x tick labels).
    if let Some(&last) = ys.last() {
        let over = last - (a.y1 - REF * 0.35);
        if over > 0.0 {
            for y in &mut ys {
                *y -= over;
            }
        }
    }
    for ((y0, label), y) in hs.iter().zip(&ys) {
        let x = a.x1 + REF_GAP;
        let yb = y + REF * 0.35;
        let _ = writeln!(
            svg,
            r#"<path d="M{:.2} {y0:.2}L{:.2} {y:.2}" stroke="{}" stroke-width="{REF_WIDTH}"/>"#,
            a.x1,
            x - 1.0,
            REF_COLOR.hex()
        );
        svg_text(svg, label, x, yb, REF, "start", r##" fill="#333333""##);
        boxes.push(Placed {
            kind: Kind::RefLabel,
            bbox: text_box(label, x, yb, REF, "start"),
            text: label.to_string(),
        });
    }
    let mut vs: Vec<(f64, &str)> = panel
        .lines
        .iter()
        .filter(|l| {
            l.orient == Orient::Vertical
                && l.value.is_finite()
                && l.value >= xr.0
                && l.value <= xr.1
        })
        .map(|l| (sx(l.value), l.label.as_str()))
        .collect();
    vs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut right_edge = f64::NEG_INFINITY;
    for (x, label) in vs {
        let w = text::width(label, REF);
        let mut x0 = (x - w / 2.0).max(a.x0).min(a.x1 - w);
        x0 = x0.max(right_edge + 4.0);
        right_edge = x0 + w;
        let yb = a.y0 - REF * 0.5;
        svg_text(svg, label, x0, yb, REF, "start", r##" fill="#333333""##);
        boxes.push(Placed {
            kind: Kind::RefLabel,
            bbox: text_box(label, x0, yb, REF, "start"),
            text: label.to_string(),
        });
    }
}

fn legend(
    svg: &mut String,
    boxes: &mut Vec<Placed>,
    pl: &PanelPlan,
    a: BBox,
    cx: f64,
    cell_w: f64,
) {
    if pl.entries.is_empty() {
        return;
    }
    let (origin, pos): ((f64, f64), Vec<(usize, f64)>) = if pl.m.legend_w > 0.0 {
        let x = cell_w + cx - pl.m.legend_w + 2.0;
        // One entry per row (or more for wrapped entries).
        let mut row = 0;
        let pos = pl
            .entries
            .iter()
            .map(|e| {
                let p = (row, 0.0);
                row += e.lines.len();
                p
            })
            .collect();
        ((x, a.y0), pos)
    } else {
        let y = a.y1 + TICK_LEN + TICK * 1.4 + AXIS * 1.5 + 2.0;
        let x0 = legend_x0(pl.m.left);
        (
            (cx + x0, y),
            flow(&pl.entries, legend_width(cell_w, pl.m.left)).0,
        )
    };
    let mut bbox: Option<BBox> = None;
    for (e, (row, dx)) in pl.entries.iter().zip(&pos) {
        let x = origin.0 + dx;
        let ymid = origin.1 + (*row as f64 + 0.5) * LEGEND_ROW;
        match e.sample {
            Sample::Line(c, m) => {
                let _ = writeln!(
                    svg,
                    r#"<path d="M{x:.2} {ymid:.2}h{SAMPLE_W}"{}/>"#,
                    stroke_attrs(c, m)
                );
            }
            Sample::Ref => {
                let _ = writeln!(
                    svg,
                    r#"<path d="M{x:.2} {ymid:.2}h{SAMPLE_W}"{}/>"#,
                    stroke_attrs(REF_COLOR, Model::ClosedForm)
                );
            }
            Sample::Stop(c) => stop_marker(svg, (x + SAMPLE_W / 2.0, ymid), c),
            Sample::Swatch(c) => {
                let _ = writeln!(
                    svg,
                    r#"<rect x="{:.2}" y="{:.2}" width="{SAMPLE_W}" height="{:.2}" fill="{}"/>"#,
                    x,
                    ymid - LEGEND * 0.45,
                    LEGEND * 0.9,
                    c.hex()
                );
            }
            Sample::Marker(c, s) => marker(svg, (x + SAMPLE_W / 2.0, ymid), c, s, 2.4),
        }
        let tx = x + SAMPLE_W + 3.0;
        let mut x1 = tx;
        for (k, line) in e.lines.iter().enumerate() {
            let ty = ymid + LEGEND * 0.35 + k as f64 * LEGEND_ROW;
            svg_text(svg, line, tx, ty, LEGEND, "start", "");
            x1 = x1.max(text_box(line, tx, ty, LEGEND, "start").x1);
        }
        let eb = BBox {
            x0: x,
            y0: ymid - LEGEND_ROW / 2.0,
            x1,
            y1: ymid + (e.lines.len() as f64 - 0.5) * LEGEND_ROW,
        };
        let b = bbox.get_or_insert(eb);
        b.x0 = b.x0.min(eb.x0);
        b.y0 = b.y0.min(eb.y0);
        b.x1 = b.x1.max(eb.x1);
        b.y1 = b.y1.max(eb.y1);
    }
    if let Some(b) = bbox {
        boxes.push(Placed {
            kind: Kind::Legend,
            bbox: b,
            text: String::new(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        let (t, s) = ticks(0.0, 100.0, 5);
        assert_eq!(s, 20.0);
        assert_eq!(t, vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]);
        let (t, s) = ticks(0.583, 1.037, 5);
        assert_eq!(s, 0.1);
        assert!((t[0] - 0.6).abs() < 1e-12 && (t[t.len() - 1] - 1.0).abs() < 1e-12);
        assert_eq!(tick_label(0.6000000001, 0.1), "0.6");
        assert_eq!(tick_label(-2.5, 2.5), "−2.5");
        assert_eq!(tick_label(0.25, 0.25), "0.25");
        assert_eq!(tick_label(40.0, 20.0), "40");
    }

    /// A legend entry breaks between words, never between a label and its
    /// number: "at $T$ = 6.366" keeps "$T$ = 6.366" on one line, "paper ≈
    /// 0.79" stays whole.
    #[test]
    fn wrapping_keeps_a_label_with_its_number() {
        let e = "singularity (normal, capture while sliding) at $T$ = 6.366";
        let full = text::width(e, LEGEND);
        // Every width that forces a break: the number never stands alone.
        let mut w = full - 1.0;
        while w > 20.0 {
            let lines = wrap_markup(e, LEGEND, w);
            assert!(lines.len() > 1, "{w}: {lines:?}");
            assert_eq!(lines.join(" "), e);
            for l in &lines {
                assert!(!is_number(l) && !is_relation(l), "{w}: {lines:?}");
                assert!(!l.starts_with("= ") && !l.ends_with(" ="), "{w}: {lines:?}");
            }
            assert!(
                lines.iter().any(|l| l.ends_with("$T$ = 6.366")),
                "{lines:?}"
            );
            w -= 7.0;
        }
        assert_eq!(chunks("paper ≈ 0.79"), vec!["paper ≈ 0.79"]);
        assert_eq!(chunks("$U_c$, Eq. (tresh)"), vec!["$U_c$,", "Eq. (tresh)"]);
        assert_eq!(
            chunks(r"$\Delta_{c1}$ 0.6198 and −2.5"),
            vec![r"$\Delta_{c1}$ 0.6198", "and −2.5"]
        );
        let narrow = wrap_markup("paper ≈ 0.79", LEGEND, 5.0);
        assert_eq!(narrow, vec!["paper ≈ 0.79"]);
    }

    /// Subscripts go down by dy and come back; italics are marked.
    #[test]
    fn svg_text_writes_tspans() {
        let mut s = String::new();
        svg_text(&mut s, "$X_G'$", 0.0, 0.0, 10.0, "start", "");
        assert!(s.contains(r#"<tspan font-style="italic">X</tspan>"#), "{s}");
        assert!(
            s.contains(r#"<tspan dy="2.20" font-size="7.00" font-style="italic">G</tspan>"#),
            "{s}"
        );
        assert!(s.contains(r#"<tspan dy="-2.20">′</tspan>"#), "{s}");
    }
}
