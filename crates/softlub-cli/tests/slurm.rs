//! `softlub sweep --slurm N` and `--status DIR` from the outside, without a
//! Slurm: the generated scripts are run with bash, as Slurm would run them
//! (`SLURM_ARRAY_TASK_ID` set). The live test on a real Slurm is
//! `scripts/test-slurm`.

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_softlub"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "softlub {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn fails(args: &[&str]) -> String {
    let o = run(args);
    assert!(!o.status.success(), "softlub {args:?} should fail");
    String::from_utf8(o.stderr).unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// 3 x 9 = 27 rows of the Fig. 5 setup.
const SWEEP: &str = r#"
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10
[axes]
alpha_deg = [30.0, 45.0, 60.0]
x_dot0 = { linspace = [0.0, 4.0, 9] }
"#;

/// Run a generated script with bash as Slurm would for array task `task`
/// (or a plain job): environment set, output appended to `log`. Its output.
fn task(script: &Path, task: Option<u64>, log: &Path) -> (Option<i32>, String) {
    let f = || {
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(log)
            .unwrap()
    };
    let mut c = Command::new("bash");
    c.arg(script)
        .env("SLURM_CPUS_PER_TASK", "1")
        .stdout(f())
        .stderr(f());
    if let Some(k) = task {
        c.env("SLURM_ARRAY_TASK_ID", k.to_string());
    }
    let code = c.status().unwrap().code();
    (code, std::fs::read_to_string(log).unwrap())
}

#[test]
fn scripts_run_by_hand_merge_into_the_one_process_bytes_and_status_follows() {
    let d = tempfile::tempdir().unwrap();
    let cfg = d.path().join("s.toml");
    std::fs::write(&cfg, SWEEP).unwrap();
    let one = d.path().join("one");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&one), "--quiet"]);
    let dir = d.path().join("phase");
    let out = ok(&[
        "sweep",
        "--config",
        s(&cfg),
        "--out",
        s(&dir),
        "--slurm",
        "4",
        "--slurm-opt",
        "cpus-per-task=2",
        "--slurm-opt",
        "time=00:10:00",
    ]);
    // 27 rows in 4 shards: chunk size floor(27 / 16) = 1, every shard has work.
    assert!(
        out.contains("27 rows in 4 shards of 1-row chunks (2 CPUs per task)"),
        "{out}"
    );
    let array = std::fs::read_to_string(dir.join("slurm/array.sbatch")).unwrap();
    let exe = std::fs::canonicalize(env!("CARGO_BIN_EXE_softlub")).unwrap();
    assert!(
        array.contains(&format!("'{}' sweep", exe.display())),
        "{array}"
    );
    assert!(array.contains("#SBATCH --time=00:10:00\n"));
    assert!(array.contains("#SBATCH --cpus-per-task=2\n"));
    // The tasks read a copy of the sweep file.
    std::fs::write(&cfg, "garbage").unwrap();
    assert_eq!(
        std::fs::read_to_string(dir.join("slurm/sweep.toml")).unwrap(),
        SWEEP
    );

    let st = ok(&["sweep", "--status", s(&dir)]);
    assert_eq!(st.matches(" pending ").count(), 4, "{st}");
    assert!(st.contains("total: 0/27 rows (0.0 %); merged: no"), "{st}");

    // Tasks 1, 2 and 4 succeed; task 3 fails (a file stands where its
    // folder should be) and is then rerun.
    let array = dir.join("slurm/array.sbatch");
    let log = |k: u64| dir.join(format!("slurm/logs/shard-{k}.log"));
    for k in [1, 2, 4] {
        let (code, out) = task(&array, Some(k), &log(k));
        assert_eq!(code, Some(0), "{out}");
    }
    std::fs::create_dir_all(dir.join("shards")).unwrap();
    std::fs::write(dir.join("shards/3"), "not a folder").unwrap();
    let (code, out) = task(&array, Some(3), &log(3));
    assert_eq!(code, Some(2), "{out}");
    let st = ok(&["sweep", "--status", s(&dir)]);
    assert_eq!(st.matches(" done ").count(), 3, "{st}");
    let line3 = st
        .lines()
        .find(|l| l.trim_start().starts_with("3 "))
        .unwrap();
    assert!(
        line3.contains("failed (2)") && line3.contains("0/7") && line3.contains("error: "),
        "{line3}"
    );
    assert!(st.contains("sbatch --parsable --array=3 "), "{st}");
    // The merge refuses an incomplete set.
    let merge = dir.join("slurm/merge.sbatch");
    let mlog = dir.join("slurm/logs/merge.log");
    let (code, out) = task(&merge, None, &mlog);
    assert_ne!(code, Some(0), "{out}");
    assert!(out.contains("error: "), "{out}");
    std::fs::remove_file(dir.join("shards/3")).unwrap();
    let (code, out) = task(&array, Some(3), &log(3));
    assert_eq!(code, Some(0), "{out}");
    let (code, out) = task(&merge, None, &mlog);
    assert_eq!(code, Some(0), "{out}");
    assert_eq!(
        std::fs::read(one.join("results.csv")).unwrap(),
        std::fs::read(dir.join("results.csv")).unwrap()
    );
    let st = ok(&["sweep", "--status", s(&dir)]);
    assert_eq!(st.matches(" done ").count(), 4, "{st}");
    assert!(
        st.contains("total: 27/27 rows (100.0 %); merged: yes"),
        "{st}"
    );
    let log = std::fs::read_to_string(dir.join("slurm/logs/shard-3.log")).unwrap();
    assert_eq!(
        log.matches("softlub shard 3/4: started").count(),
        2,
        "{log}"
    );
}

#[test]
fn bad_slurm_requests_are_refused_before_anything_is_written() {
    let d = tempfile::tempdir().unwrap();
    let cfg = d.path().join("s.toml");
    std::fs::write(&cfg, SWEEP).unwrap();
    let dir = d.path().join("x");
    let base = ["sweep", "--config", s(&cfg), "--out", s(&dir), "--slurm"];
    let with = |extra: &[&str]| -> Vec<String> {
        base.iter().chain(extra).map(|x| x.to_string()).collect()
    };
    let e = |extra: &[&str]| {
        let v = with(extra);
        fails(&v.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let m = e(&["4", "--slurm-opt", "nodes=2"]);
    assert!(m.contains("unknown Slurm option \"nodes\""), "{m}");
    assert!(
        m.contains("partition, time, account, cpus-per-task, mem, qos"),
        "{m}"
    );
    let m = e(&["4", "--slurm-opt", "mem=lots"]);
    assert!(m.contains("invalid Slurm option mem = \"lots\""), "{m}");
    let m = e(&["4", "--slurm-opt", "qos=a", "--slurm-opt", "qos=b"]);
    assert!(m.contains("qos given twice"), "{m}");
    let m = e(&["28"]);
    assert!(
        m.contains("--slurm 28: allowed is 1 to 27 (the sweep has 27 rows)"),
        "{m}"
    );
    assert!(e(&["0"]).contains("--slurm"));
    assert!(e(&["2", "--shard", "1/2"]).contains("cannot be used with"));
    assert!(
        !dir.exists(),
        "nothing may be written for a refused request"
    );
    let m = fails(&["sweep", "--config", s(&cfg), "--out", s(&dir), "--submit"]);
    assert!(m.contains("--slurm"), "{m}");

    // Another split of the same folder is refused unless --force.
    ok(&with(&["3"]).iter().map(String::as_str).collect::<Vec<_>>());
    let m = e(&["2"]);
    assert!(
        m.contains("already holds a Slurm split of the same sweep"),
        "{m}"
    );
    assert!(m.contains("--force"), "{m}");
    // --submit without sbatch on PATH: a clear error (the scripts are written).
    let o = Command::new(env!("CARGO_BIN_EXE_softlub"))
        .args(with(&["3", "--submit"]))
        .env("PATH", d.path())
        .output()
        .unwrap();
    let m = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && m.contains("sbatch not found on PATH"),
        "{m}"
    );
    assert!(dir.join("slurm/array.sbatch").is_file());
    let m = fails(&["sweep", "--status", s(d.path())]);
    assert!(m.contains("has no slurm/plan.json"), "{m}");
}

#[test]
fn shards_without_a_chunk_size_all_get_work_and_merge_to_the_one_process_bytes() {
    // 27 rows in 8 shards: with 4096-row chunks, one shard would hold
    // everything. The balanced chunk size, floor(27 / 32) -> 1, gives every
    // shard 3 or 4 chunks; the merge is the same bytes as one 4096-row chunk.
    let d = tempfile::tempdir().unwrap();
    let cfg = d.path().join("s.toml");
    std::fs::write(&cfg, SWEEP).unwrap();
    let one = d.path().join("one");
    ok(&["sweep", "--config", s(&cfg), "--out", s(&one), "--quiet"]);
    let mut dirs = Vec::new();
    for k in 1..=8 {
        let p = d.path().join(format!("shard{k}"));
        let spec = format!("{k}/8");
        ok(&[
            "sweep",
            "--config",
            s(&cfg),
            "--out",
            s(&p),
            "--shard",
            &spec,
            "--quiet",
        ]);
        let n = std::fs::read_dir(p.join("chunks")).unwrap().count();
        assert!((3..=4).contains(&n), "shard {k} has {n} chunks");
        let m: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p.join("manifest.json")).unwrap())
                .unwrap();
        assert_eq!(m["chunk_size"], 1);
        dirs.push(p);
    }
    let merged = d.path().join("merged");
    let mut args = vec!["merge", "--out", s(&merged)];
    args.extend(dirs.iter().map(|p| s(p)));
    ok(&args);
    assert_eq!(
        std::fs::read(one.join("results.csv")).unwrap(),
        std::fs::read(merged.join("results.csv")).unwrap()
    );
}
