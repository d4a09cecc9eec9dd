//! `softlub sweep`, `merge` and `threshold` from the outside.

mod common;
use common::*;
use std::path::Path;

/// Run the sweep `toml` in a fresh folder under `dir`; its results.csv as
/// (header, rows).
fn sweep_table(dir: &Path, toml: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let cfg = write(dir, "sweep.toml", toml);
    let out = dir.join("out");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
    let header = lines.next().unwrap();
    (header, lines.collect())
}

#[test]
fn results_have_the_documented_columns_and_classes() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("out");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "alpha_deg,x_dot0,outcome,singular_block,singular_height,t_stop,delta,x_g,theta,\
         delta_dot,x_g_dot,theta_dot,delta_extrema,reversed,reversal_t,warnings,steps,rhs_evals,error"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 84);
    // Last axis fastest.
    assert_eq!((rows[0][0], rows[0][1]), ("15", "0"));
    assert_eq!((rows[1][0], rows[1][1]), ("15", "0.25"));
    assert_eq!((rows[21][0], rows[21][1]), ("30", "0"));
    // At 45 degrees (Fig. 5), 2.0 crashes onto Delta_c1 ~ 0.6198 and 2.5 slides
    // first (captured while sliding).
    let at = |a: &str, u: &str| {
        rows.iter()
            .find(|r| r[0] == a && r[1] == u)
            .unwrap()
            .clone()
    };
    let slow = at("45", "2");
    assert_eq!(&slow[2..4], ["singular_crash", "normal"]);
    assert!((slow[4].parse::<f64>().unwrap() - 0.619849246682808).abs() < 1e-12);
    assert_eq!(at("45", "2.5")[2], "singular_while_sliding");
    for r in &rows {
        assert!(!text.contains("NaN") && !text.contains("inf"));
        assert_ne!(r[2], "solver_failure", "{r:?}");
    }
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["rows"], 84);
    assert_eq!(m["hash"].as_str().unwrap().len(), 16);
}

#[test]
fn same_bytes_with_one_and_two_threads() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&a),
        "--threads",
        "1",
        "--quiet",
    ]);
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&b),
        "--threads",
        "2",
        "--chunk-size",
        "7",
        "--quiet",
    ]);
    assert_eq!(
        std::fs::read(a.join("results.csv")).unwrap(),
        std::fs::read(b.join("results.csv")).unwrap()
    );
}

#[test]
fn shards_merge_into_the_same_bytes_and_bad_sets_are_refused() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let whole = d.path().join("whole");
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&whole),
        "--chunk-size",
        "10",
        "--quiet",
    ]);
    let shard = |k: usize| {
        let p = d.path().join(format!("shard{k}"));
        let spec = format!("{k}/3");
        ok(&[
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(&p),
            "--chunk-size",
            "10",
            "--shard",
            &spec,
            "--quiet",
        ]);
        assert!(!p.join("results.csv").exists());
        p
    };
    let (s1, s2, s3) = (shard(1), shard(2), shard(3));
    let merged = d.path().join("merged");
    ok(&["merge", "--out", s(&merged), s(&s1), s(&s2), s(&s3)]);
    assert_eq!(
        std::fs::read(whole.join("results.csv")).unwrap(),
        std::fs::read(merged.join("results.csv")).unwrap()
    );
    // Missing shard 3: chunks 2, 5, 8 (of 9, 10 rows each) are nowhere.
    let e = fails(&["merge", "--out", s(&d.path().join("m2")), s(&s1), s(&s2)]);
    assert!(
        e.contains("incomplete shards: chunk 2 (rows 20..29) and 2 more (5, 8)"),
        "{e}"
    );
    // Overlap: shard 1 given with the whole run.
    let e = fails(&["merge", "--out", s(&d.path().join("m3")), s(&whole), s(&s1)]);
    assert!(
        e.contains("overlapping shards: chunk 0 (rows 0..9) is in both"),
        "{e}"
    );
    // A shard of another sweep.
    let other = write(d.path(), "o.toml", &SMALL.replace("21]", "22]"));
    let o = d.path().join("other");
    ok(&[
        "sweep",
        "--config",
        s(&other),
        "--out",
        s(&o),
        "--chunk-size",
        "10",
        "--shard",
        "3/3",
        "--quiet",
    ]);
    let e = fails(&[
        "merge",
        "--out",
        s(&d.path().join("m4")),
        s(&s1),
        s(&s2),
        s(&o),
    ]);
    assert!(e.contains("holds a different sweep"), "{e}");
}

#[test]
fn a_killed_sweep_resumes_to_the_same_bytes() {
    let d = tempfile::tempdir().unwrap();
    // 6000 trajectories in 120 chunks: a few seconds on one thread.
    let cfg = write(
        d.path(),
        "s.toml",
        r#"
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10
[axes]
alpha_deg = { linspace = [20.0, 60.0, 6] }
x_dot0 = { linspace = [0.0, 5.0, 1000] }
"#,
    );
    let (killed, clean) = (d.path().join("killed"), d.path().join("clean"));
    let args = |out: &Path, threads: &str| -> Vec<String> {
        [
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(out),
            "--chunk-size",
            "50",
            "--threads",
            threads,
            "--quiet",
        ]
        .map(String::from)
        .to_vec()
    };
    let mut child = bin().args(args(&killed, "1")).spawn().unwrap();
    let chunks = killed.join("chunks");
    let t0 = std::time::Instant::now();
    loop {
        let n = std::fs::read_dir(&chunks)
            .map(|r| {
                r.filter(|e| {
                    e.as_ref()
                        .is_ok_and(|e| e.file_name().to_string_lossy().starts_with("chunk-"))
                })
                .count()
            })
            .unwrap_or(0);
        if n >= 1 {
            break;
        }
        assert!(t0.elapsed().as_secs() < 60, "no chunk appeared");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!killed.join("results.csv").exists(), "killed too late");
    let done = std::fs::read_dir(&chunks).unwrap().count();
    assert!(done < 120, "the sweep finished before the kill");
    // Resume, with another thread count, and compare with a clean run.
    let st = bin().args(args(&killed, "2")).status().unwrap();
    assert!(st.success());
    let st = bin().args(args(&clean, "2")).status().unwrap();
    assert!(st.success());
    let (a, b) = (
        std::fs::read(killed.join("results.csv")).unwrap(),
        std::fs::read(clean.join("results.csv")).unwrap(),
    );
    assert_eq!(a.iter().filter(|&&c| c == b'\n').count(), 6001);
    assert!(a == b, "resumed results differ from an uninterrupted run");
}

#[test]
fn bad_sweep_files_are_refused_before_any_work() {
    let d = tempfile::tempdir().unwrap();
    let cases = [
        (
            "[base]\npreset = \"fig5-fast\"\ngamma = 1.0\n[axes]\nxi = [1.0]\n",
            "unknown field `gamma`",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\ngamma = [1.0, 2.0]\n",
            "unknown sweep axis \"gamma\"",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\nxi = []\n",
            "sweep axis xi: empty list of values",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\nx_dot0 = { linspace = [5.0, 0.0, 11] }\n",
            "sweep axis x_dot0: reversed or empty range: linspace = [5, 0, 11] needs start < stop",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\nx_dot0 = { linspace = [0.0, 5.0, 0] }\n",
            "empty axis",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\nepsilon = { logspace = [0.01, 2.0, 3] }\n",
            "invalid epsilon = 2: allowed range is (0, 1)",
        ),
        (
            "[base]\npreset = \"fig5-fast\"\n[axes]\nxi = [1.0]\n[extra]\nx = 1\n",
            "unknown field `extra`",
        ),
    ];
    for (k, (text, msg)) in cases.iter().enumerate() {
        let cfg = write(d.path(), &format!("bad{k}.toml"), text);
        let out = d.path().join(format!("out{k}"));
        let e = fails(&["sweep", "--config", s(&cfg), "--out", s(&out)]);
        assert!(e.contains(msg), "case {k}: {e}");
        assert_eq!(e.lines().count(), 1, "one-line message: {e}");
        assert!(!out.exists(), "case {k}: files were written");
    }
}

#[test]
fn a_different_sweep_in_the_same_folder_is_refused_unless_forced() {
    let d = tempfile::tempdir().unwrap();
    let a = write(d.path(), "a.toml", SMALL);
    let b = write(d.path(), "b.toml", &SMALL.replace("60.0]", "75.0]"));
    let out = d.path().join("out");
    ok(&["sweep", "--config", s(&a), "--out", s(&out), "--quiet"]);
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let e = fails(&["sweep", "--config", s(&b), "--out", s(&out), "--quiet"]);
    assert!(e.contains("already holds a different sweep"), "{e}");
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);
    ok(&[
        "sweep",
        "--config",
        s(&b),
        "--out",
        s(&out),
        "--quiet",
        "--force",
    ]);
    let after = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(after.lines().any(|l| l.starts_with("75,")));
}

#[test]
fn random_and_latin_hypercube_sweeps_are_reproducible() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(
        d.path(),
        "r.toml",
        r#"
[base]
preset = "fig5-fast"
rtol = 1e-8
[axes]
theta_dot0 = { random = { low = -1.0, high = 1.0, n = 2, seed = 3 } }
[sample]
method = "latin_hypercube"
n = 10
seed = 11
[sample.axes]
x_dot0 = [0.0, 5.0]
alpha_deg = [20.0, 70.0]
"#,
    );
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&a),
        "--quiet",
        "--threads",
        "1",
    ]);
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&b),
        "--quiet",
        "--threads",
        "2",
    ]);
    let ta = std::fs::read_to_string(a.join("results.csv")).unwrap();
    assert_eq!(ta, std::fs::read_to_string(b.join("results.csv")).unwrap());
    assert!(ta.starts_with("theta_dot0,x_dot0,alpha_deg,outcome,"));
    assert_eq!(ta.lines().count(), 21);
    // Each of the 10 strata of x_dot0 in [0, 5) holds one point per theta_dot0 value.
    let mut strata: Vec<usize> = ta
        .lines()
        .skip(1)
        .take(10)
        .map(|l| (l.split(',').nth(1).unwrap().parse::<f64>().unwrap() / 0.5) as usize)
        .collect();
    strata.sort_unstable();
    assert_eq!(strata, (0..10).collect::<Vec<_>>());
}

#[test]
fn threshold_json_near_eq_tresh_and_plots() {
    let d = tempfile::tempdir().unwrap();
    let png = d.path().join("t.png");
    let out = ok(&[
        "threshold",
        "--preset",
        "fig5-fast",
        "--rtol",
        "1e-8",
        "--alphas-deg",
        "30,45",
        "--tol",
        "1e-4",
        "--json",
        "--plot",
        s(&png),
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let v = v.as_array().unwrap();
    assert_eq!(v.len(), 2);
    for (o, deg) in v.iter().zip([30.0f64, 45.0]) {
        let alpha = o["alpha"].as_f64().unwrap();
        assert!((alpha - deg.to_radians()).abs() < 1e-12);
        // Eq. (tresh): U_c = sqrt(15/2) sqrt(cos alpha).
        let uc = (7.5 * alpha.cos()).sqrt();
        assert!((o["u_c"].as_f64().unwrap() - uc).abs() < 1e-12);
        let u = o["u_threshold"].as_f64().unwrap();
        // The numerical threshold is within 10 % of the formula (it is an
        // order-of-magnitude balance of Delta_eq and Delta_c1).
        assert!((u / uc - 1.0).abs() < 0.1, "{o}");
        assert!(o["bisection_steps"].as_u64().unwrap() > 10);
        assert!(o["relative_difference"].is_number());
    }
    // Fig. 5 (45 degrees): between the two figure speeds 2.1 and 2.5.
    let u45 = v[1]["u_threshold"].as_f64().unwrap();
    assert!(u45 > 2.1 && u45 < 2.5);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
}

#[test]
fn outcome_map_png_and_svg() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("out");
    let (png, svg) = (d.path().join("m.png"), d.path().join("m.svg"));
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&out),
        "--quiet",
        "--plot",
        s(&png),
        "--plot-axes",
        "alpha_deg,x_dot0",
    ]);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&out),
        "--quiet",
        "--plot",
        s(&svg),
    ]);
    let t = std::fs::read_to_string(&svg).unwrap();
    // The legend names each class in words with its count, and the U_c line
    // of Eq. (tresh) (U with a real subscript c).
    assert!(t.contains("<svg") && t.contains("singular crash ("), "{t}");
    assert!(t.contains("(tresh)") && t.contains(r#"font-style="italic">c</tspan>"#));
    let e = fails(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&out),
        "--plot",
        s(&png),
        "--plot-axes",
        "alpha_deg,nope",
    ]);
    assert!(e.contains("\"nope\" is not a numeric column"), "{e}");
}

#[cfg(feature = "parquet")]
#[test]
fn parquet_has_the_rows_of_the_csv() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("out");
    ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&out),
        "--chunk-size",
        "30",
        "--quiet",
    ]);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let r = SerializedFileReader::new(std::fs::File::open(out.join("results.parquet")).unwrap())
        .unwrap();
    let meta = r.metadata();
    assert_eq!(meta.file_metadata().num_rows(), 84);
    assert_eq!(meta.num_row_groups(), 3);
    for (row, line) in r.get_row_iter(None).unwrap().zip(csv.lines().skip(1)) {
        let row = row.unwrap();
        let cells: Vec<&str> = line.split(',').collect();
        let cols: Vec<(String, Field)> = row
            .get_column_iter()
            .map(|(n, f)| (n.clone(), f.clone()))
            .collect();
        assert_eq!(
            cols[0],
            (
                "alpha_deg".to_string(),
                Field::Double(cells[0].parse().unwrap())
            )
        );
        assert_eq!(cols[2].1, Field::Str(cells[2].to_string()));
        // t_stop, and a null reversal_t when there is none.
        assert_eq!(cols[5].1, Field::Double(cells[5].parse().unwrap()));
        if cells[14].is_empty() {
            assert_eq!(cols[14].1, Field::Null);
        }
        assert_eq!(cols[16].1, Field::Long(cells[16].parse().unwrap()));
    }
}

#[test]
fn fig6_reversal_is_flagged_beside_its_stop_class() {
    // Fig. 6 (alpha = 0, xi = 10, X_G'(0) = 1, Theta'(0) = 10) reverses at
    // T ~ 0.41 and then blows up at the tangential singular height
    // (kappa eps xi / 4)^(2/5) ~ 0.2287: class singular_crash, reversed = 1.
    // Without spin there is no reversal.
    let d = tempfile::tempdir().unwrap();
    let (_, rows) = sweep_table(
        d.path(),
        "[base]\npreset = \"fig6\"\n[axes]\ntheta_dot0 = [0.0, 10.0]\n",
    );
    // Columns: theta_dot0, outcome, singular_block, singular_height, t_stop, 6 state,
    // delta_extrema, reversed, reversal_t, ...
    let spin = &rows[1];
    assert_eq!(&spin[1..3], ["singular_crash", "tangential"]);
    assert!(
        (spin[3].parse::<f64>().unwrap() - (0.1f64 * 0.1 * 10.0 / 4.0).powf(0.4)).abs() < 1e-12
    );
    assert_eq!(spin[12], "1");
    let tr: f64 = spin[13].parse().unwrap();
    assert!(tr > 0.35 && tr < 0.45, "{tr}");
    assert_eq!(rows[0][12], "0");
    assert_eq!(rows[0][13], "");
}

/// Sweeps take the full thin-film model too (`--model full`, as `softlub
/// run` does). Without the expansion in kappa both Fig. 5
/// speeds, on either side of U_c, slide to the full model's own terminal
/// state (Delta ≈ 0.2433, X_G' ≈ 1.6432, docs/full-model.md): no transition.
#[test]
fn full_model_sweep_has_no_sedimentation_sliding_transition() {
    let dir = tempfile::tempdir().unwrap();
    let (header, rows) = sweep_table(
        dir.path(),
        "[base]\npreset = \"fig7\"\nmodel = \"full\"\nt_end = 200.0\n[axes]\nx_dot0 = [2.1, 2.5]\n",
    );
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    let out = dir.path().join("out");
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[col("outcome")], "steady_sliding", "{r:?}");
        let d: f64 = r[col("delta")].parse().unwrap();
        let u: f64 = r[col("x_g_dot")].parse().unwrap();
        assert!(
            (d - 0.2433).abs() < 1e-3 && (u - 1.6432).abs() < 1e-3,
            "{d} {u}"
        );
    }
    let manifest = std::fs::read_to_string(out.join("manifest.json")).unwrap();
    assert!(
        manifest.contains("\"n_grid\""),
        "the grid is part of the sweep definition"
    );
}
