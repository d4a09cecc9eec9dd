//! Regression tests for the input/output defects found by hardening: each
//! test is named after the defect it guards against.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// stderr of a refused command (exit status 2), which must be one line.
fn refused(args: &[&str]) -> String {
    let o = run(args);
    let e = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(2), "softlub {args:?}: {e}");
    e
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Temporary files anywhere under `dir`.
fn temporaries(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for n in names(dir) {
        let p = dir.join(&n);
        if n.starts_with('.') && n.contains(".tmp") {
            out.push(p.display().to_string());
        } else if p.is_dir() {
            out.extend(temporaries(&p));
        }
    }
    out
}

/// 6000 trajectories in 120 chunks of 50: a few seconds.
const LONG: &str = r#"
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10
[axes]
alpha_deg = { linspace = [20.0, 60.0, 6] }
x_dot0 = { linspace = [0.0, 5.0, 1000] }
"#;

fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let t0 = std::time::Instant::now();
    while !cond() {
        assert!(t0.elapsed().as_secs() < 60, "timed out waiting for {what}");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

fn chunk_count(out: &Path) -> usize {
    names(&out.join("chunks"))
        .iter()
        .filter(|n| n.starts_with("chunk-"))
        .count()
}

#[test]
fn two_sweeps_into_the_same_folder_mix_their_results() {
    let d = tempfile::tempdir().unwrap();
    let a = write(d.path(), "a.toml", LONG);
    let b = write(
        d.path(),
        "b.toml",
        &LONG.replace("t_end = 50.0", "t_end = 40.0"),
    );
    let out = d.path().join("out");
    let mut first = bin()
        .args(["sweep", "--config", s(&a), "--out", s(&out)])
        .args(["--chunk-size", "50", "--threads", "1", "--quiet"])
        .spawn()
        .unwrap();
    wait_for("the first sweep's lock", || {
        std::fs::read_to_string(out.join(".lock")).is_ok_and(|t| !t.trim().is_empty())
    });
    for force in [false, true] {
        let mut args = vec!["sweep", "--config", s(&b), "--out", s(&out), "--quiet"];
        if force {
            args.push("--force");
        }
        let e = refused(&args);
        assert!(
            e.contains(&format!(
                "{} is in use by process {}",
                out.display(),
                first.id()
            )),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    assert!(first.wait().unwrap().success());
    // The first sweep's results only: its hash, all its rows.
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["definition"]["base"]["t_end"], 50.0);
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(text.lines().count(), 6001);
    // Once it is done, the second may take over the folder with --force.
    ok(&[
        "sweep",
        "--config",
        s(&b),
        "--out",
        s(&out),
        "--quiet",
        "--force",
    ]);
}

#[test]
fn corrupt_chunks_pass_through() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let sweep = |out: &Path, shard: &str| {
        run(&[
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(out),
            "--chunk-size",
            "10",
            "--shard",
            shard,
            "--quiet",
        ])
    };
    let (s1, s2) = (d.path().join("s1"), d.path().join("s2"));
    assert!(sweep(&s1, "1/2").status.success());
    assert!(sweep(&s2, "2/2").status.success());
    let merged = d.path().join("merged");
    ok(&["merge", "--out", s(&merged), s(&s1), s(&s2)]);
    let good = std::fs::read(merged.join("results.csv")).unwrap();
    // Chunk 2 of shard 1: a garbage line with the right row count, and an
    // extra NaN field on another line.
    let chunk = s1.join("chunks").join("chunk-000002.csv");
    let text = std::fs::read_to_string(&chunk).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[3] = "garbage".into();
    lines[5].push_str(",NaN");
    std::fs::write(&chunk, lines.join("\n") + "\n").unwrap();
    let m2 = d.path().join("m2");
    let e = refused(&["merge", "--out", s(&m2), s(&s1), s(&s2)]);
    assert!(e.contains(&chunk.display().to_string()), "{e}");
    assert!(!m2.join("results.csv").exists() && !m2.join("manifest.json").exists());
    // A resume recomputes it, saying so, and the merge then gives the same bytes.
    let o = sweep(&s1, "1/2");
    assert!(o.status.success());
    let note = String::from_utf8(o.stderr).unwrap();
    assert!(
        note.contains("chunk-000002.csv") && note.contains("recomputing"),
        "{note}"
    );
    ok(&["merge", "--out", s(&m2), s(&s1), s(&s2)]);
    assert_eq!(std::fs::read(m2.join("results.csv")).unwrap(), good);
}

#[cfg(unix)]
#[test]
fn atomic_writes_replace_what_is_not_a_regular_file() {
    let d = tempfile::tempdir().unwrap();
    let real = write(d.path(), "real.csv", "old\n");
    let link = d.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    ok(&["run", "--preset", "fig7", "--out", s(&link)]);
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&real).unwrap().starts_with("t,"));
    // A device is written in place, never replaced.
    use std::os::unix::fs::FileTypeExt;
    ok(&["run", "--preset", "fig7", "--out", "/dev/null"]);
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    if Path::new("/dev/full").exists() {
        let e = refused(&["run", "--preset", "fig7", "--out", "/dev/full"]);
        assert!(e.contains("/dev/full") && e.contains("space"), "{e}");
        assert!(std::fs::metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device());
    }
    assert!(temporaries(d.path()).is_empty());
}

#[test]
fn temporary_files_are_left_behind() {
    let d = tempfile::tempdir().unwrap();
    // --out naming a folder: refused, naming it, nothing left beside it.
    let dir = d.path().join("existing");
    std::fs::create_dir(&dir).unwrap();
    let e = refused(&["run", "--preset", "fig7", "--out", s(&dir)]);
    assert!(e.contains(s(&dir)), "{e}");
    assert!(!e.replace(s(&dir), "").contains(".tmp"), "{e}");
    assert_eq!(names(d.path()), ["existing"]);
    // Stale temporary files of killed runs are removed by the next run.
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("out");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    write(&out, ".results.csv.tmp99999", "partial");
    write(
        &out.join("chunks"),
        ".chunk-000000.csv.Ab12Cd.tmp",
        "partial",
    );
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
}

#[cfg(unix)]
#[test]
fn sigint_and_sigterm_leave_temporary_files_and_lose_work() {
    for sig in ["INT", "TERM"] {
        let d = tempfile::tempdir().unwrap();
        let cfg = write(d.path(), "s.toml", LONG);
        let out = d.path().join("out");
        let args = [
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(&out),
            "--chunk-size",
            "50",
            "--threads",
            "1",
            "--quiet",
        ];
        let child = bin().args(args).stderr(Stdio::piped()).spawn().unwrap();
        wait_for("a chunk", || chunk_count(&out) >= 2);
        let st = Command::new("kill")
            .args([&format!("-{sig}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(st.success());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "SIG{sig}");
        let e = String::from_utf8(o.stderr).unwrap();
        assert!(e.contains("interrupted") && e.contains("resume"), "{e}");
        assert!(temporaries(&out).is_empty(), "{:?}", temporaries(&out));
        let kept = chunk_count(&out);
        assert!((2..120).contains(&kept), "{kept}");
        // The finished chunks are recorded and kept by the resume.
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap())
                .unwrap();
        assert_eq!(m["checks"].as_object().unwrap().len(), kept);
    }
}

#[test]
fn closed_or_full_stdout_panics() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("out");
    let cases: Vec<Vec<String>> = [
        vec!["predict", "--preset", "fig7", "--json"],
        vec!["run", "--preset", "fig7", "--json"],
        vec!["compare", "--preset", "fig4"],
        vec!["forces", "--json"],
        vec!["sweep", "--config", s(&cfg), "--out", s(&out)],
        vec!["threshold", "--alphas-deg", "45", "--tol", "0.01", "--json"],
        ["units"].into_iter().chain(STEEL).collect(),
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    for args in &cases {
        // A pipe whose reader has gone: quiet, no panic.
        let mut child = bin()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let e = String::from_utf8(o.stderr).unwrap();
        assert_ne!(o.status.code(), Some(101), "{args:?}: {e}");
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        // A full device: one line, non-zero.
        #[cfg(unix)]
        if Path::new("/dev/full").exists() {
            let full = std::fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .unwrap();
            let o = bin().args(args).stdout(full).output().unwrap();
            let e = String::from_utf8(o.stderr).unwrap();
            assert!(!o.status.success(), "{args:?}");
            assert_ne!(o.status.code(), Some(101), "{args:?}: {e}");
            assert!(
                !e.contains("panicked") && e.lines().count() == 1,
                "{args:?}: {e}"
            );
        }
    }
}

#[test]
fn out_dash_creates_a_file_named_dash() {
    let d = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["run", "--preset", "fig7", "--samples", "11", "--out", "-"])
        .current_dir(d.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.starts_with("t,"), "{text}");
    assert!(names(d.path()).is_empty(), "{:?}", names(d.path()));
}

#[test]
fn compare_writes_a_file_when_not_asked() {
    let d = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["compare", "--preset", "fig4", "--json"])
        .current_dir(d.path())
        .output()
        .unwrap();
    assert!(o.status.success());
    assert!(names(d.path()).is_empty(), "{:?}", names(d.path()));
}

#[test]
fn negative_values_are_taken_as_unknown_flags() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("o");
    for (args, want) in [
        (vec!["run", "--samples", "-1"], "invalid samples = -1"),
        (vec!["run", "--atol", "-1"], "invalid atol = -1"),
        (vec!["run", "--rtol", "-1"], "invalid rtol = -1"),
        (vec!["run", "--contact-floor", "-1"], "contact_floor"),
        (vec!["threshold", "--tol", "-1"], "invalid tol = -1"),
        (
            vec!["run", "--model", "full", "--half-width", "-1"],
            "half_width",
        ),
        (
            vec!["run", "--model", "full", "--n-grid", "-3"],
            "invalid n_grid = -3",
        ),
        (
            vec![
                "sweep",
                "--config",
                s(&cfg),
                "--out",
                s(&out),
                "--chunk-size",
                "-5",
            ],
            "invalid chunk_size = -5",
        ),
        (
            vec![
                "sweep",
                "--config",
                s(&cfg),
                "--out",
                s(&out),
                "--threads",
                "-2",
            ],
            "invalid threads = -2",
        ),
    ] {
        let o = run(&args);
        let e = String::from_utf8(o.stderr).unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(e.contains(want) && e.contains("allowed"), "{args:?}: {e}");
        assert!(!e.contains("unexpected argument"), "{args:?}: {e}");
    }
    assert!(!out.exists());
}

#[test]
fn toml_errors_name_no_line_column_or_key() {
    let d = tempfile::tempdir().unwrap();
    let run_cfg = write(d.path(), "r.toml", "preset = \"fig7\"\n\nxi = \"one\"\n");
    let e = refused(&["run", "--config", s(&run_cfg)]);
    assert!(
        e.contains(&format!(
            "{}: line 3, column 6: xi: invalid type",
            run_cfg.display()
        )),
        "{e}"
    );
    let sweep_cfg = write(
        d.path(),
        "s.toml",
        "[base]\npreset = \"fig7\"\nkappa = true\n[axes]\nxi = [1.0]\n",
    );
    let e = refused(&[
        "sweep",
        "--config",
        s(&sweep_cfg),
        "--out",
        s(&d.path().join("o")),
    ]);
    assert!(
        e.contains(&format!(
            "{}: line 3, column 9: base.kappa: invalid type",
            sweep_cfg.display()
        )),
        "{e}"
    );
    let e = refused(&[
        "sweep",
        "--config",
        s(&write(d.path(), "a.toml", "[axes]\nxi = \"wide\"\n")),
        "--out",
        s(&d.path().join("o")),
    ]);
    assert!(e.contains("axes.xi: expected a list of numbers"), "{e}");
}

#[test]
fn huge_and_tiny_numbers_are_printed_in_full() {
    let e = refused(&["run", "--delta0", "-1e300"]);
    assert!(e.contains("invalid delta0 = -1e300"), "{e}");
    assert!(e.len() < 200, "{e}");
    let d = tempfile::tempdir().unwrap();
    let cfg = write(
        d.path(),
        "s.toml",
        "[base]\npreset = \"fig5-fast\"\nt_end = 1.0\n[axes]\natol = [1e-300, 1e-12]\n",
    );
    let out = d.path().join("o");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    let text = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(
        text.lines().nth(1).unwrap().starts_with("1e-300,"),
        "{text}"
    );
    assert!(text.lines().nth(2).unwrap().starts_with("1e-12,"), "{text}");
    assert!(!text.contains("0000000000"), "{text}");
}

#[test]
fn human_run_text_prints_huge_and_tiny_numbers_in_full() {
    // Delta0 = 1e300 stops at once (lubrication lost); the summary had a
    // 301-digit Delta. A tiny kappa was printed as 300 zeros.
    let text = ok(&["run", "--delta0", "1e300"]);
    assert!(text.contains("final: Delta = 1e300,"), "{text}");
    let text = ok(&["run", "--preset", "fig7", "--kappa", "1e-300"]);
    assert!(text.contains("kappa = 1e-300,"), "{text}");
    for t in [
        ok(&["run", "--delta0", "1e300"]),
        ok(&["run", "--preset", "fig7", "--kappa", "1e-300"]),
    ] {
        assert!(t.lines().all(|l| l.len() < 200), "{t}");
        // (T = 200.0000000000 has ten zeros by design; 1e-300 had 299.)
        assert!(!t.contains(&"0".repeat(20)), "{t}");
    }
}

#[test]
fn the_times_error_names_a_field_that_is_not_the_toml_key() {
    // The key of a config file and the flag are both `times`; the error
    // said "output time".
    let e = refused(&["run", "--preset", "fig2", "--times", "0,2,1"]);
    assert!(
        e.contains("invalid times = 1: allowed range is [0, t_end], increasing"),
        "{e}"
    );
    let d = tempfile::tempdir().unwrap();
    let cfg = write(
        d.path(),
        "r.toml",
        "preset = \"fig2\"\ntimes = [0.0, 2.0, 1.0]\n",
    );
    let e = refused(&["run", "--config", s(&cfg)]);
    assert!(e.contains("times") && !e.contains("output time"), "{e}");
}

#[test]
fn a_full_model_setup_failure_is_reported_as_a_blow_up_at_t_0() {
    // Issue 13: `--n-grid 30001 --t-end 0.001` gave outcome blow_up at T = 0
    // with 0 steps. Either the run takes steps and says what stopped it, or
    // the setup failure is its own error; never a physical stop at T = 0.
    let o = run(&[
        "run", "--model", "full", "--n-grid", "30001", "--t-end", "0.001", "--json",
    ]);
    let out = String::from_utf8(o.stdout).unwrap();
    let err = String::from_utf8(o.stderr).unwrap();
    if o.status.success() {
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_ne!(v["stop"]["reason"], "blow_up", "{out}");
        assert!(v["stats"]["steps"].as_u64().unwrap() > 0, "{out}");
        assert!(v["stop"]["t"].as_f64().unwrap() > 0.0, "{out}");
    } else {
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("could not take a first step") && err.contains("n_grid = 30001"),
            "{err}"
        );
        assert!(!err.contains("blow"), "{err}");
    }
}

#[test]
fn flags_that_do_nothing_are_accepted_silently() {
    for (args, want) in [
        (vec!["predict", "--rtol", "1e-6"], "does not use --rtol"),
        (vec!["compare", "--model", "full"], "does not use --model"),
        (
            vec!["run", "--method", "radau5", "--model", "full"],
            "method has no effect with model = full",
        ),
        (
            vec!["run", "--model", "rigid", "--kappa", "0.5"],
            "kappa has no effect with model = rigid",
        ),
        (vec!["run", "--times", "0,1", "--samples", "5"], "not both"),
        (
            vec!["run", "--n-grid", "101"],
            "n_grid applies to model = full only",
        ),
    ] {
        let e = refused(&args);
        assert!(e.contains(want), "{args:?}: {e}");
    }
}

#[test]
fn threads_have_no_upper_bound_and_zero_differs_between_commands() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", SMALL);
    let out = d.path().join("o");
    for t in ["0", "20000"] {
        let want = format!("invalid threads = {t}: allowed range is [1, 256]");
        let e = refused(&[
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(&out),
            "--threads",
            t,
        ]);
        assert!(e.contains(&want), "{e}");
        let e = refused(&["threshold", "--alphas-deg", "45", "--threads", t]);
        assert!(e.contains(&want), "{e}");
    }
}

#[test]
fn solver_failure_rows_report_zero_steps_and_an_empty_state() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(
        d.path(),
        "s.toml",
        "[base]\npreset = \"fig5-fast\"\nt_end = 50.0\n[solver]\nmax_steps = 30\n[axes]\nx_dot0 = [0.0, 2.5]\n",
    );
    let out = d.path().join("o");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"]);
    let data = std::fs::read(out.join("results.csv")).unwrap();
    let mut r = csv::Reader::from_reader(&data[..]);
    let head = r.headers().unwrap().clone();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    for rec in r.records() {
        let rec = rec.unwrap();
        assert_eq!(&rec[col("outcome")], "solver_failure");
        assert_eq!(&rec[col("steps")], "30");
        let delta: f64 = rec[col("delta")].parse().unwrap();
        assert!(delta > 0.0 && delta < 1.0, "{delta}");
        assert!(rec[col("rhs_evals")].parse::<u64>().unwrap() > 30 * 10);
        assert!(rec[col("error")].contains("maximum number of steps (30)"));
    }
}

/// 2000 trajectories in 80 chunks of 25.
const MEDIUM: &str = r#"
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10
[axes]
alpha_deg = [30.0, 45.0]
x_dot0 = { linspace = [0.0, 5.0, 1000] }
"#;

/// splitmix64: reproducible "random" kill times.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Run `args` 20 times, each killed with SIGKILL after a random delay in
/// `[0, span)`, checking after each kill that `results` is absent or
/// complete; then once to the end.
fn kill_twenty_times(args: &[&str], span: std::time::Duration, results: &Path, want: &[u8]) {
    let mut seed = 42;
    for _ in 0..20 {
        let delay = span.mul_f64((next(&mut seed) % 1000) as f64 / 1000.0);
        let mut child = bin()
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = child.kill();
        let _ = child.wait();
        if let Ok(got) = std::fs::read(results) {
            assert!(
                got == want,
                "a killed run left a partial {}",
                results.display()
            );
        }
    }
    let o = bin().args(args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::read(results).unwrap() == want,
        "bytes differ after 20 kills"
    );
}

#[test]
fn kill_9_at_random_points_of_a_sweep_and_a_merge_changes_the_results() {
    let d = tempfile::tempdir().unwrap();
    let cfg = write(d.path(), "s.toml", MEDIUM);
    let sweep = |out: &Path, shard: Option<&str>| -> Vec<String> {
        let mut v: Vec<String> = [
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(out),
            "--chunk-size",
            "25",
            "--threads",
            "1",
            "--quiet",
        ]
        .map(String::from)
        .to_vec();
        if let Some(k) = shard {
            v.extend(["--shard".to_string(), k.to_string()]);
        }
        v
    };
    let clean = d.path().join("clean");
    let t0 = std::time::Instant::now();
    let a = sweep(&clean, None);
    ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let span = t0.elapsed();
    let want = std::fs::read(clean.join("results.csv")).unwrap();
    let killed = d.path().join("killed");
    let a = sweep(&killed, None);
    kill_twenty_times(
        &a.iter().map(String::as_str).collect::<Vec<_>>(),
        span,
        &killed.join("results.csv"),
        &want,
    );
    assert!(
        temporaries(&killed).is_empty(),
        "{:?}",
        temporaries(&killed)
    );
    // Shards, then a merge killed 20 times.
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.path().join(format!("s{k}"))).collect();
    for (k, p) in shards.iter().enumerate() {
        let a = sweep(p, Some(&format!("{}/3", k + 1)));
        ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    }
    let merged = d.path().join("merged");
    let mut m = vec!["merge".to_string(), "--out".into(), s(&merged).into()];
    m.extend(shards.iter().map(|p| s(p).to_string()));
    let m: Vec<&str> = m.iter().map(String::as_str).collect();
    let t0 = std::time::Instant::now();
    ok(&m);
    let span = t0.elapsed();
    std::fs::remove_dir_all(&merged).unwrap();
    kill_twenty_times(&m, span, &merged.join("results.csv"), &want);
    assert!(
        temporaries(&merged).is_empty(),
        "{:?}",
        temporaries(&merged)
    );
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[test]
fn a_full_disk_leaves_temporary_files_and_breaks_the_resume() {
    if !is_root() {
        eprintln!("skipped: mounting a small tmpfs needs root");
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let mnt = d.path().join("small");
    std::fs::create_dir(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=24k", "tmpfs", s(&mnt)])
        .status()
        .is_ok_and(|st| st.success());
    if !mounted {
        eprintln!("skipped: this system does not let us mount a tmpfs");
        return;
    }
    struct Unmount(PathBuf);
    impl Drop for Unmount {
        fn drop(&mut self) {
            let _ = Command::new("umount").arg(&self.0).status();
        }
    }
    let _guard = Unmount(mnt.clone());
    let cfg = write(d.path(), "s.toml", SMALL);
    let clean = d.path().join("clean");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&clean), "--quiet"]);
    let out = mnt.join("out");
    let args = ["sweep", "--config", s(&cfg), "--out", s(&out), "--quiet"];
    let o = run(&args);
    let e = String::from_utf8(o.stderr).unwrap();
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("No space left") && e.contains(s(&out)), "{e}");
    assert!(!e.replace(s(&out), "").contains(".tmp"), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(temporaries(&mnt).is_empty(), "{:?}", temporaries(&mnt));
    // Free space (a bigger tmpfs), and the resume completes identically.
    let st = Command::new("mount")
        .args(["-o", "remount,size=4m", s(&mnt)])
        .status()
        .unwrap();
    assert!(st.success());
    ok(&args);
    assert_eq!(
        std::fs::read(out.join("results.csv")).unwrap(),
        std::fs::read(clean.join("results.csv")).unwrap()
    );
}
