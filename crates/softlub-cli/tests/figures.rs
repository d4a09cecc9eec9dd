//! `softlub figures` and `softlub run --plot` end to end.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_softlub");

/// Width and height from a PNG's IHDR chunk, after checking the signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 33, "too short for a PNG");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

fn check_svg(path: &Path) {
    let s = std::fs::read_to_string(path).unwrap();
    let head = s.trim_start();
    assert!(
        head.starts_with("<svg") || head.starts_with("<?xml"),
        "{}",
        path.display()
    );
    assert!(s.trim_end().ends_with("</svg>"), "{}", path.display());
    // The gap, velocity and spin panels each draw a curve: a path of many
    // segments (the validity panel is empty for the rigid wall).
    let curves = s
        .split("<path")
        .filter(|p| p.split_once('>').map_or(0, |(d, _)| d.matches('L').count()) >= 20)
        .count();
    assert!(
        curves >= 3,
        "{}: {curves} curves of 20+ segments",
        path.display()
    );
    assert!(!s.contains("NaN"), "{}", path.display());
    // Text is real text with the paper's symbols.
    assert!(s.contains("<text") && s.contains("T"), "{}", path.display());
}

/// The softlub column of the report row tagged `key`, as a number.
fn value(report: &str, key: &str) -> f64 {
    let tag = format!("`{key}`");
    let row = report
        .lines()
        .find(|l| l.starts_with('|') && l.contains(&tag))
        .unwrap_or_else(|| panic!("no row {key}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    // ["", quantity, paper, softlub, rel, ""]
    cells[3]
        .parse()
        .unwrap_or_else(|_| panic!("{key}: {:?} is not a number", cells[3]))
}

fn text(report: &str, key: &str) -> String {
    let tag = format!("`{key}`");
    let row = report.lines().find(|l| l.contains(&tag)).unwrap();
    row.split('|').map(str::trim).nth(3).unwrap().to_string()
}

/// The section of the report for figure `n`.
fn section(report: &str, n: u8) -> &str {
    let start = report.find(&format!("## Fig. {n} ")).unwrap();
    let rest = &report[start + 3..];
    let end = rest
        .find("\n## Fig. ")
        .map(|e| e + start + 3)
        .unwrap_or(report.len());
    &report[start..end]
}

#[test]
fn figures_writes_twelve_images_their_data_and_a_report_with_the_paper_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("figs");
    let st = Command::new(BIN)
        .args(["figures", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    for n in 2..=7 {
        let png = std::fs::read(out.join(format!("fig{n}.png"))).unwrap();
        let (w, h) = png_size(&png);
        assert!(
            (1000..=3000).contains(&w) && (500..=2000).contains(&h),
            "fig{n}: {w}x{h}"
        );
        assert!(png.len() > 20_000, "fig{n}.png is {} bytes", png.len());
        check_svg(&out.join(format!("fig{n}.svg")));
    }
    // No temporary files are left behind by the atomic writes: per figure
    // the PNG, the SVG, the data CSV and the JSON caption, and the report.
    let names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 6 * 4 + 1, "{names:?}");

    let r = std::fs::read_to_string(out.join("report.md")).unwrap();
    // Closed forms against the paper's printed values, with the tolerances of
    // the core tests (printed digits), and against independent evaluations.
    let pi4 = std::f64::consts::FRAC_PI_4;
    let de = value(&r, "fig2_delta_eq");
    assert!((de - 0.74).abs() < 0.005, "{de}");
    let de_hand = 2f64.powf(-4.0 / 7.0) * (0.1 * 0.1 * 100.0 / pi4.cos()).powf(2.0 / 7.0);
    assert!((de - de_hand).abs() < 1e-5, "{de} vs {de_hand}");
    let tau = value(&r, "fig2_decay_time");
    assert!((tau - 6.4).abs() < 0.05, "{tau}");
    assert!((tau - de_hand.powf(1.5) / 0.1).abs() < 1e-4);
    let uc = value(&r, "fig5_u_c");
    assert!((uc - 2.30).abs() < 0.005, "{uc}");
    assert!((uc - (7.5 * pi4.cos()).sqrt()).abs() < 1e-5);
    let di = value(&r, "fig7_delta_inf");
    assert!((di - 0.524).abs() < 0.0005, "{di}");
    let ui = value(&r, "fig7_u_inf");
    assert!((ui - 1.72).abs() < 0.005, "{ui}");

    // Fig. 2: the mean of Δ over the first oscillations is what the paper
    // reads off its Fig. 2a (≈ 0.79, two digits), not the (splan) 0.74.
    let mean = value(&r, "fig2_mean_delta");
    assert!((mean - 0.79).abs() < 0.01, "{mean}");
    let env = value(&r, "fig2_decay_measured");
    assert!(env > 0.0 && env.is_finite());

    // Fig. 4: the soft wall stops at the det M height Δc1 = (15κξ/8)^(2/7).
    let h = value(&r, "fig4_singular_height");
    assert!(
        (h - (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0)).abs() < 1e-5,
        "{h}"
    );
    let ts = value(&r, "fig4_singular_time");
    assert!(ts > 0.5 && ts < 1.0, "{ts}");
    assert!(value(&r, "fig4_rigid_delta_at_stop") > h);
    assert_eq!(value(&r, "fig4_x_g_max"), 0.0);

    // Fig. 5: slow crashes, fast is captured while sliding, later.
    assert_eq!(text(&r, "fig5_slow_kind"), "normal block, crash");
    assert_eq!(
        text(&r, "fig5_fast_kind"),
        "normal block, capture while sliding"
    );
    assert!(value(&r, "fig5_fast_t") > value(&r, "fig5_slow_t"));

    // Fig. 6: reverses before its singular stop.
    let rev = value(&r, "fig6_reversal_t");
    assert!(rev > 0.0 && rev < value(&r, "fig6_stop_t"));

    // Fig. 7: what the equations really do — captured at Δc1, not Δ∞.
    assert!(text(&r, "fig7_behaviour").contains("capture while sliding"));
    let dend = value(&r, "fig7_delta_end");
    assert!((dend - (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0)).abs() < 1e-5);
    assert!(value(&r, "fig7_m_z_at_delta_inf") < 0.0);
    assert!(section(&r, 7).contains("Not what the paper's figure shows"));

    // Every warning is listed: negative effective mass in Figs. 3 and 6.
    for n in [3, 6] {
        assert!(
            section(&r, n).contains("effective normal mass m_z = -0.8750"),
            "fig{n}"
        );
    }
    assert!(!section(&r, 4).contains("effective normal mass"));
    assert!(r.contains(&format!("softlub {}", env!("CARGO_PKG_VERSION"))));
    assert!(r.contains("softlub figures --out"));
    assert!(!r.contains("NaN") && !r.contains("inf ") && !r.contains("n/a |"));

    // The full thin-film model is drawn beside (hook `ExtraModel`), with its
    // own rows; in Fig. 2 it gets a third panel.
    assert!(value(&r, "fig7_full_fig7_x_dot_end") > 0.0);
    assert!(section(&r, 7).contains("full thin-film model: reaches steady sliding"));
    let (w2, _) = png_size(&std::fs::read(out.join("fig2.png")).unwrap());
    assert_eq!(w2, 1800);
}

#[test]
fn figures_no_full_leaves_the_full_model_out() {
    let dir = tempfile::tempdir().unwrap();
    let st = Command::new(BIN)
        .args(["figures", "--no-full", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let r = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(!r.contains("full thin-film model:"));
    assert!(r.contains("softlub figures --no-full --out"));
    let (w2, _) = png_size(&std::fs::read(dir.path().join("fig2.png")).unwrap());
    assert_eq!(w2, 1440);
}

#[test]
fn run_plot_writes_png_and_svg_for_singular_and_normal_runs() {
    let dir = tempfile::tempdir().unwrap();
    for (preset, file) in [
        ("fig4", "soft.png"),
        ("fig4-rigid", "rigid.svg"),
        ("fig6", "f6.svg"),
    ] {
        let path = dir.path().join(file);
        let st = Command::new(BIN)
            .args(["run", "--preset", preset, "--plot"])
            .arg(&path)
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
        if file.ends_with(".png") {
            let b = std::fs::read(&path).unwrap();
            let (w, h) = png_size(&b);
            assert_eq!((w, h).0, 1400);
            assert!(h > 900);
        } else {
            check_svg(&path);
        }
    }
    let svg = std::fs::read_to_string(dir.path().join("f6.svg")).unwrap();
    assert!(svg.contains("singularity (tangential, crash)"));
    assert!(svg.contains("off scale"));
}

#[test]
fn run_plot_rejects_unknown_extension_before_running() {
    let st = Command::new(BIN)
        .args(["run", "--preset", "fig4", "--plot", "x.bmp"])
        .output()
        .unwrap();
    assert!(!st.status.success());
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(err.contains("must end in .png, .svg or .pdf"), "{err}");
    assert_eq!(err.lines().count(), 1);
}

/// `--format png,svg,pdf --dpi 300`: the PNG is 300/200 times the default
/// size, the PDF is a vector page of the figure's size in points, each
/// figure has a JSON caption and a tidy CSV.
#[test]
fn figures_formats_and_resolution() {
    let dir = tempfile::tempdir().unwrap();
    let st = Command::new(BIN)
        .args([
            "figures",
            "--no-full",
            "--format",
            "png,svg,pdf",
            "--dpi",
            "300",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let (w2, _) = png_size(&std::fs::read(dir.path().join("fig2.png")).unwrap());
    assert_eq!(w2, 1440 * 3 / 2);
    for n in 2..=7 {
        let pdf = std::fs::read(dir.path().join(format!("fig{n}.pdf"))).unwrap();
        assert!(pdf.starts_with(b"%PDF-"), "fig{n}");
        let side: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(format!("fig{n}.json"))).unwrap(),
        )
        .unwrap();
        let cap = side["caption"].as_str().unwrap();
        assert!(cap.len() > 80 && !cap.contains('$'), "fig{n}: {cap}");
        assert_eq!(side["images"].as_array().unwrap().len(), 3);
        let csv = std::fs::read_to_string(dir.path().join(format!("fig{n}.csv"))).unwrap();
        assert!(
            csv.starts_with("figure,panel,series,model,t,value\n"),
            "fig{n}"
        );
        assert!(csv.lines().count() > 100);
    }
    // 2 panels of 259.2 pt: the page is 518.4 pt wide.
    let pdf =
        String::from_utf8_lossy(&std::fs::read(dir.path().join("fig5.pdf")).unwrap()).into_owned();
    let i = pdf.find("/MediaBox [").expect("a MediaBox");
    let rest = &pdf[i + 11..];
    let v: Vec<f64> = rest[..rest.find(']').unwrap()]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((v[2] - v[0] - 518.4).abs() < 0.01, "{v:?}");
    let r = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(r.contains("How to read the figures") && r.contains("![Fig. 5](fig5.png)"));
    let bad = Command::new(BIN)
        .args(["figures", "--dpi", "5", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("invalid dpi = 5"));
}

/// examples/replot_fig5.py re-plots Fig. 5 from its CSV with matplotlib.
/// Needs python3 with matplotlib: installed (python3-matplotlib) when
/// SOFTLUB_REQUIRE_ALL=1, else skipped with a message.
#[test]
fn replot_fig5_example_runs_on_the_csv() {
    // The python3 on PATH, or the system's (where apt installs matplotlib).
    let python = || {
        ["python3", "/usr/bin/python3"].into_iter().find(|p| {
            Command::new(p)
                .args(["-c", "import matplotlib"])
                .output()
                .map(|o| o.status.success())
                .unwrap_or(false)
        })
    };
    let have = || python().is_some();
    if !have() {
        if std::env::var("SOFTLUB_REQUIRE_ALL").as_deref() == Ok("1") {
            let ok = Command::new("sh")
                .args(["-c", "apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-matplotlib"])
                .status()
                .map(|s| s.success())
                .unwrap_or(false);
            assert!(ok && have(), "could not install python3-matplotlib");
        } else {
            eprintln!("skipping examples/replot_fig5.py: install matplotlib (apt-get install python3-matplotlib) or set SOFTLUB_REQUIRE_ALL=1");
            return;
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let st = Command::new(BIN)
        .args(["figures", "--no-full", "--format", "svg", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(st.status.success());
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/replot_fig5.py");
    let png = dir.path().join("replot.png");
    let out = Command::new(python().unwrap())
        .arg(&script)
        .arg(dir.path().join("fig5.csv"))
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(dir.path().join("fig5.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let msg = String::from_utf8_lossy(&out.stdout);
    assert!(msg.contains(&format!("({rows} points")), "{msg} vs {rows}");
    assert!(png_size(&std::fs::read(&png).unwrap()).0 > 500);
}

/// The order-reduced model is named as its flag, `order-reduced`, in the
/// figures people read (`order_reduced` is the JSON and table name).
#[test]
fn plots_name_the_order_reduced_model_as_its_flag() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("or.svg");
    let st = Command::new(BIN)
        .args([
            "run",
            "--preset",
            "fig5-slow",
            "--model",
            "order-reduced",
            "--t-end",
            "5",
            "--plot",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("order-reduced"), "no model name in the legend");
    assert!(!svg.contains("order_reduced"));
}
