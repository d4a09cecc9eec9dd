//! Every figure renders to PNG, SVG and PDF; the PNG is anti-aliased; the
//! PDF has the figure's page size; no legend or label covers another label
//! or a curve's data; the data CSV holds the runs' samples.

use softlub::model::Asymptotic;
use softlub::solve::{run, Output, SolveOptions};
use softlub::sweep::{Axis, Outcome};
use softlub::{Params, Preset};
use softlub_plot::chart::{Figure, Rgb};
use softlub_plot::figures::{build, full_model_extra};
use softlub_plot::layout::{layout, Kind, Laid};
use softlub_plot::render::{svg_bytes, Format};
use softlub_plot::sweep_map::{outcome_map, threshold_figure, ThresholdPoint};
use softlub_plot::{data, panels};
use std::sync::OnceLock;

/// Every figure softlub draws: the paper's six (with the full model), the
/// run panels of a singular and a diverging run, the comparison, a map and
/// a threshold plot.
fn all() -> &'static Vec<(String, Figure)> {
    static F: OnceLock<Vec<(String, Figure)>> = OnceLock::new();
    F.get_or_init(|| {
        let extra = full_model_extra().unwrap();
        let mut v: Vec<(String, Figure)> = build(&[extra])
            .unwrap()
            .into_iter()
            .map(|f| (format!("fig{}", f.number), f.figure))
            .collect();
        for p in [Preset::Fig4, Preset::Fig6, Preset::Fig2] {
            let c = p.case();
            let o = SolveOptions {
                t_end: c.t_end,
                ..SolveOptions::default()
            };
            let r = run(&Asymptotic::new(c.params), c.initial, &o).unwrap();
            v.push((
                format!("run-{}", p.name()),
                panels::standard_figure("softlub run", &r),
            ));
        }
        let c = Preset::Fig5Slow.case();
        let o = SolveOptions {
            t_end: 20.0,
            ..SolveOptions::default()
        };
        let runs: Vec<_> = [
            run(&Asymptotic::new(c.params), c.initial, &o).unwrap(),
            run(&softlub::model::OrderReduced::new(c.params), c.initial, &o).unwrap(),
        ]
        .into();
        v.push((
            "compare".into(),
            panels::compare_figure(Some(Preset::Fig5Slow), &c.params, &runs),
        ));
        let base = Params::new(0.6, 1.0, 0.1, 0.1).unwrap();
        let mut pts = Vec::new();
        for i in 0..12 {
            for j in 0..10 {
                let (x, a) = (0.5 + 0.25 * i as f64, 5.0 + 8.0 * j as f64);
                let u = softlub::closed_form::u_c_at_angle(a.to_radians());
                let o = if x < u {
                    Outcome::SingularCrash
                } else {
                    Outcome::SingularWhileSliding
                };
                pts.push((x, a, o));
            }
        }
        let axes = ("x_dot0".to_string(), "alpha_deg".to_string());
        v.push((
            "map".into(),
            outcome_map(&axes, pts, &base, &[Axis::XDot0, Axis::AlphaDeg]).unwrap(),
        ));
        let tp: Vec<ThresholdPoint> = [15.0, 30.0, 45.0, 60.0, 75.0, 88.0]
            .iter()
            .map(|&a: &f64| ThresholdPoint {
                value: a,
                u_threshold: (a < 80.0)
                    .then(|| 1.02 * softlub::closed_form::u_c_at_angle(a.to_radians())),
                u_c: softlub::closed_form::u_c_at_angle(a.to_radians()),
            })
            .collect();
        v.push(("threshold".into(), threshold_figure(Axis::AlphaDeg, &tp)));
        v
    })
}

fn laid() -> &'static Vec<(String, Laid)> {
    static L: OnceLock<Vec<(String, Laid)>> = OnceLock::new();
    L.get_or_init(|| all().iter().map(|(n, f)| (n.clone(), layout(f))).collect())
}

fn is_label(k: &Kind) -> bool {
    matches!(
        k,
        Kind::Title
            | Kind::PanelTitle
            | Kind::AxisLabel
            | Kind::TickLabel
            | Kind::RefLabel
            | Kind::Legend
    )
}

/// Clearance every label keeps from the page's and its panel cell's left
/// and right edges, in points (a label that "fits only just" fails).
const CLEAR: f64 = 4.0;

/// Golden layout check, computed from the layout: no legend or label box
/// intersects another label box, no legend or reference label intersects a
/// curve's (or marker set's) data bounding box, and every label keeps
/// [`CLEAR`] from the page's edges and from its panel cell's sides.
#[test]
fn no_label_or_legend_covers_another_label_or_data() {
    for (name, l) in laid() {
        let labels: Vec<_> = l.boxes.iter().filter(|b| is_label(&b.kind)).collect();
        let data: Vec<_> = l
            .boxes
            .iter()
            .filter(|b| matches!(b.kind, Kind::Data(..)))
            .collect();
        assert!(!data.is_empty(), "{name}: no data boxes");
        let cells: Vec<_> = l
            .boxes
            .iter()
            .filter(|b| matches!(b.kind, Kind::Cell(_)))
            .map(|b| b.bbox)
            .collect();
        assert!(!cells.is_empty(), "{name}: no panel cells");
        for (i, a) in labels.iter().enumerate() {
            for b in &labels[i + 1..] {
                assert!(
                    !a.bbox.intersects(&b.bbox),
                    "{name}: {:?} {:?} {:?} overlaps {:?} {:?} {:?}",
                    a.kind,
                    a.text,
                    a.bbox,
                    b.kind,
                    b.text,
                    b.bbox
                );
            }
            for d in &data {
                assert!(
                    !a.bbox.intersects(&d.bbox),
                    "{name}: {:?} {:?} {:?} covers data {:?} {:?}",
                    a.kind,
                    a.text,
                    a.bbox,
                    d.kind,
                    d.bbox
                );
            }
            // Every label lies on the page, clear of its edges.
            assert!(
                a.bbox.x0 >= CLEAR
                    && a.bbox.y0 >= 1.0
                    && a.bbox.x1 <= l.width - CLEAR
                    && a.bbox.y1 <= l.height - 1.0,
                "{name}: {:?} {:?} {:?} not inside the page {} x {} with {CLEAR} pt to spare",
                a.kind,
                a.text,
                a.bbox,
                l.width,
                l.height
            );
            // A panel's labels and legend stay inside its cell, clear of
            // its left and right edges (nothing runs into the next panel).
            if a.kind == Kind::Title {
                continue;
            }
            let (cx, cy) = (0.5 * (a.bbox.x0 + a.bbox.x1), 0.5 * (a.bbox.y0 + a.bbox.y1));
            let cell = cells
                .iter()
                .find(|c| c.x0 <= cx && cx <= c.x1 && c.y0 <= cy && cy <= c.y1)
                .unwrap_or_else(|| panic!("{name}: {:?} {:?} in no cell", a.kind, a.text));
            assert!(
                a.bbox.x0 >= cell.x0 + CLEAR && a.bbox.x1 <= cell.x1 - CLEAR,
                "{name}: {:?} {:?} {:?} within {CLEAR} pt of its cell's edge {:?}",
                a.kind,
                a.text,
                a.bbox,
                cell
            );
        }
    }
}

/// Each figure renders to the three formats; the PNG has the figure's size
/// at the chosen resolution and is anti-aliased: along the curves there are
/// many colours strictly between a curve colour and the background it is
/// drawn over (white, or the outcome map's cells).
#[test]
fn every_figure_renders_to_png_svg_and_pdf() {
    for (name, l) in laid() {
        let svg = String::from_utf8(svg_bytes(&l.svg, Format::Svg, 100.0).unwrap()).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{name}"
        );
        assert!(!svg.contains("NaN"), "{name}");
        let png = svg_bytes(&l.svg, Format::Png, 150.0).unwrap();
        let pm = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        let (w, h) = (
            (l.width * 150.0 / 72.0).round() as u32,
            (l.height * 150.0 / 72.0).round() as u32,
        );
        assert_eq!((pm.width(), pm.height()), (w, h), "{name}");
        // A curve colour c drawn over a background b with coverage a gives
        // b + a (c - b) per channel, 0 < a < 1 (anti-aliased edges). The
        // curves are drawn over white; the map's black U_c curve is drawn
        // over its flat outcome cells.
        let mut pairs: Vec<(Rgb, Rgb)> = [Rgb::BLUE, Rgb::RED, Rgb::GREEN, Rgb::ORANGE]
            .into_iter()
            .map(|c| (c, Rgb(255, 255, 255)))
            .collect();
        if name == "map" {
            let (_, fig) = all().iter().find(|(n, _)| n == name).unwrap();
            let cells: Vec<Rgb> = fig.panels[0].swatches.iter().map(|s| s.1).collect();
            assert!(cells.len() >= 2, "{name}: {cells:?}");
            pairs.extend(cells.into_iter().map(|b| (Rgb::BLACK, b)));
        }
        let mut shades = std::collections::HashSet::new();
        for p in pm.pixels() {
            let px = [p.red() as f64, p.green() as f64, p.blue() as f64];
            for (c, b) in &pairs {
                let c = [c.0 as f64, c.1 as f64, c.2 as f64];
                let b = [b.0 as f64, b.1 as f64, b.2 as f64];
                // Coverage from the channel where c and b differ most.
                let k = (0..3)
                    .max_by(|&i, &j| (c[i] - b[i]).abs().total_cmp(&(c[j] - b[j]).abs()))
                    .unwrap();
                let a = (px[k] - b[k]) / (c[k] - b[k]);
                if a > 0.1
                    && a < 0.9
                    && (0..3).all(|i| (px[i] - (b[i] + a * (c[i] - b[i]))).abs() < 5.0)
                {
                    shades.insert((p.red(), p.green(), p.blue()));
                }
            }
        }
        // Without anti-aliasing there are none. The map has a single thin
        // curve (black over two cell colours: 40 shades at 150 dpi), the
        // other figures several curves over white (well over 40 each).
        let need = if name == "map" { 20 } else { 40 };
        assert!(
            shades.len() > need,
            "{name}: {} intermediate shades",
            shades.len()
        );
        // (The number of distinct colours in the whole image is no test of
        // anti-aliasing: it counts how many colours a figure uses; the
        // anti-aliased threshold plot has 118 at 150 dpi, figures with four
        // curve colours well over 200.)
        let pdf = svg_bytes(&l.svg, Format::Pdf, 150.0).unwrap();
        assert!(pdf.starts_with(b"%PDF-"), "{name}");
        let (pw, ph) = pdf_page_size(&pdf).unwrap_or_else(|| panic!("{name}: no MediaBox"));
        assert!(
            (pw - l.width).abs() < 0.05 && (ph - l.height).abs() < 0.05,
            "{name}: {pw} x {ph} vs {} x {}",
            l.width,
            l.height
        );
    }
}

/// The `/MediaBox [0 0 w h]` of a one-page PDF.
fn pdf_page_size(pdf: &[u8]) -> Option<(f64, f64)> {
    let s = String::from_utf8_lossy(pdf);
    let i = s.find("/MediaBox")?;
    let rest = &s[i + 9..];
    let open = rest.find('[')?;
    let close = rest.find(']')?;
    let v: Vec<f64> = rest[open + 1..close]
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    (v.len() == 4).then(|| (v[2] - v[0], v[3] - v[1]))
}

/// `pdfinfo` and `pdftoppm` (poppler) read the PDF: page size and a
/// rasterised page. Needs poppler-utils: installed when
/// SOFTLUB_REQUIRE_ALL=1 (CI), else the check is skipped with a message.
#[test]
fn pdf_opens_in_poppler_with_the_page_size() {
    let have = |c: &str| std::process::Command::new(c).arg("-v").output().is_ok();
    if !have("pdfinfo") {
        if std::env::var("SOFTLUB_REQUIRE_ALL").as_deref() == Ok("1") {
            let ok = std::process::Command::new("sh")
                .args(["-c", "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq poppler-utils"])
                .status()
                .map(|s| s.success())
                .unwrap_or(false);
            assert!(ok && have("pdfinfo"), "could not install poppler-utils");
        } else {
            eprintln!("skipping the poppler check: install poppler-utils (apt-get install poppler-utils) or set SOFTLUB_REQUIRE_ALL=1");
            return;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    for (name, l) in laid()
        .iter()
        .filter(|(n, _)| n == "fig5" || n == "map" || n == "compare")
    {
        let path = dir.path().join(format!("{name}.pdf"));
        std::fs::write(&path, svg_bytes(&l.svg, Format::Pdf, 150.0).unwrap()).unwrap();
        let out = std::process::Command::new("pdfinfo")
            .arg(&path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let info = String::from_utf8_lossy(&out.stdout);
        let line = info.lines().find(|l| l.starts_with("Page size:")).unwrap();
        let nums: Vec<f64> = line
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        assert!(
            (nums[0] - l.width).abs() < 0.5 && (nums[1] - l.height).abs() < 0.5,
            "{name}: {line}"
        );
        // "Pages:" and its value are aligned with a run of spaces whose
        // length depends on the poppler version: compare the fields.
        let pages = info
            .lines()
            .find_map(|l| l.strip_prefix("Pages:"))
            .map(str::trim);
        assert_eq!(pages, Some("1"), "{name}: {info}");
        let ppm = std::process::Command::new("pdftoppm")
            .args(["-png", "-r", "50", "-singlefile"])
            .arg(&path)
            .arg(dir.path().join(name))
            .status()
            .unwrap();
        assert!(ppm.success());
        assert!(
            std::fs::metadata(dir.path().join(format!("{name}.png")))
                .unwrap()
                .len()
                > 1000
        );
    }
}

/// The data CSV of Fig. 4 holds the samples of the soft-wall run exactly
/// (integrated again here, independently of the figure code, with the same
/// sampling), and round-trips through the csv crate.
#[test]
fn figure_csv_equals_the_runs_samples() {
    let (_, fig4) = all().iter().find(|(n, _)| n == "fig4").unwrap();
    let text = data::csv("fig4", fig4).unwrap();
    assert!(text.starts_with("figure,panel,series,model,t,value\n"));
    let rows = data::parse_csv(&text).unwrap();
    assert_eq!(rows, data::rows("fig4", fig4));
    let c = Preset::Fig4.case();
    let n = (c.t_end / 0.002).round() as usize;
    let times: Vec<f64> = (0..=n).map(|i| c.t_end * i as f64 / n as f64).collect();
    let o = SolveOptions {
        t_end: c.t_end,
        output: Output::Times(times),
        ..SolveOptions::default()
    };
    let r = run(&Asymptotic::new(c.params), c.initial, &o).unwrap();
    let mine: Vec<(f64, f64)> = rows
        .iter()
        .filter(|w| w.panel == "a" && w.model == "asymptotic" && w.series.starts_with("soft wall"))
        .map(|w| (w.t, w.value))
        .collect();
    let samples: Vec<(f64, f64)> = r
        .trajectory
        .samples
        .iter()
        .map(|s| (s.t, s.state.delta))
        .collect();
    assert_eq!(mine, samples);
    // Every curve of every figure is in its CSV, point for point, in the
    // order drawn: a curve's finite points inside its panel's range (a
    // stopped curve whose value diverges at the stop: its points up to the
    // cut, then the point where it leaves the plot, on its last segment);
    // a marker set's points as they are.
    for (name, f) in all() {
        let rows = data::rows(name, f);
        assert_eq!(
            data::parse_csv(&data::csv(name, f).unwrap()).unwrap(),
            rows,
            "{name}: CSV round trip"
        );
        let mut at = 0;
        for (i, p) in f.panels.iter().enumerate() {
            let letter = data::panel_letter(i);
            let inside = |x: f64| p.x_range.is_none_or(|(a, b)| x >= a && x <= b);
            for c in &p.curves {
                let want: Vec<(f64, f64)> = c
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && inside(*x))
                    .collect();
                let mine: Vec<(f64, f64)> = rows[at..]
                    .iter()
                    .take(want.len())
                    .take_while(|r| {
                        r.panel == letter && r.series == c.series && r.model == c.model.name()
                    })
                    .map(|r| (r.t, r.value))
                    .collect();
                at += mine.len();
                if c.end.is_none() || mine.len() == want.len() && mine == want {
                    assert_eq!(mine, want, "{name} ({letter}) {}", c.series);
                    continue;
                }
                // Cut at a diverging stop: a prefix, then one point on the
                // next segment.
                let n = mine.len();
                assert!(n >= 2 && n <= want.len(), "{name} ({letter}) {}", c.series);
                assert_eq!(
                    mine[..n - 1],
                    want[..n - 1],
                    "{name} ({letter}) {}",
                    c.series
                );
                let ((x0, _), (x1, _), (x, _)) = (want[n - 2], want[n - 1], mine[n - 1]);
                assert!(x >= x0 && x <= x1, "{name} ({letter}) {}: {x}", c.series);
            }
            for m in &p.markers {
                let mine: Vec<(f64, f64)> = rows[at..at + m.points.len()]
                    .iter()
                    .map(|r| (r.t, r.value))
                    .collect();
                assert_eq!(mine, m.points, "{name} ({letter}) {}", m.series);
                at += m.points.len();
            }
        }
        assert_eq!(at, rows.len(), "{name}: rows that are no curve's");
        assert!(
            rows.iter().all(|r| r.t.is_finite() && r.value.is_finite()),
            "{name}"
        );
    }
}

/// A run that stops early gets an axis that shows it. `compare` on the Fig. 5
/// slow case: the asymptotic run crashes at T = 1.27 on the order-reduced
/// run's T = 20 axis, so a second row zooms to just past the crash, with the
/// stop marker inside. Fig. 7: the asymptotic run stops at T = 6.37 while
/// the full model is drawn to T = 200, where its steady state is quoted;
/// both axes are there.
#[test]
fn a_run_that_stops_early_gets_a_zoom_row() {
    let get = |n: &str| &all().iter().find(|(m, _)| m == n).unwrap().1;
    let stop_of = |p: &softlub_plot::chart::Panel| {
        p.curves
            .iter()
            .filter(|c| c.end.is_some())
            .map(|c| c.points.last().unwrap().0)
            .fold(f64::INFINITY, f64::min)
    };
    for (name, long_end, rows) in [("compare", 20.0, 3), ("fig7", 200.0, 2)] {
        let f = get(name);
        assert_eq!(f.panels.len(), 2 * rows, "{name}");
        let l = &laid().iter().find(|(m, _)| m == name).unwrap().1;
        for k in 0..rows {
            let (long, zoom) = (&f.panels[k], &f.panels[rows + k]);
            let t_stop = stop_of(long);
            assert!(t_stop < 0.1 * long_end, "{name}: stop {t_stop}");
            // The long panel still runs to the end of the longest run.
            let t_max = long
                .curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.0))
                .fold(0.0, f64::max);
            assert!(long.x_range.is_none() && (t_max - long_end).abs() < 1e-9);
            // The zoom ends 8-20 % past the stop: the stop is visible.
            let (a, b) = zoom.x_range.unwrap();
            assert_eq!(a, 0.0);
            assert!(
                b > 1.08 * t_stop && b < 1.2 * t_stop,
                "{name}: {b} {t_stop}"
            );
            assert!(zoom.title.contains("to $T$ ="), "{}", zoom.title);
            // In the layout, the stopped curve spans most of the zoom's plot
            // area, and a few per cent of the long panel's.
            let stopped = &zoom.curves.iter().find(|c| c.end.is_some()).unwrap().series;
            let share = |i: usize| {
                let area = l
                    .boxes
                    .iter()
                    .find(|x| x.kind == Kind::PlotArea(i))
                    .unwrap()
                    .bbox;
                let d = l
                    .boxes
                    .iter()
                    .find(|x| x.kind == Kind::Data(i, stopped.clone()))
                    .unwrap()
                    .bbox;
                (d.x1 - d.x0) / (area.x1 - area.x0)
            };
            assert!(share(rows + k) > 0.8, "{name}: {}", share(rows + k));
            assert!(share(k) < 0.1, "{name}: {}", share(k));
        }
    }
    // Figures whose axes are fixed (Fig. 3's own zoom, Figs. 5 and 6) or
    // whose stops are visible (Fig. 4) get no second row.
    for (name, n) in [("fig3", 2), ("fig4", 2), ("fig5", 2), ("fig6", 2)] {
        assert_eq!(get(name).panels.len(), n, "{name}");
    }
}
