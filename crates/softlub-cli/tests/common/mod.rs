//! Helpers shared by the integration tests: run the binary, write inputs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `softlub` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_softlub"))
}

/// Run it with `args`.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

/// Run it, assert success, give stdout.
pub fn ok(args: &[&str]) -> String {
    let o = run(args);
    assert!(
        o.status.success(),
        "softlub {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Run it: exit code (-1 when killed by a signal), stdout, stderr.
pub fn softlub(args: &[&str]) -> (i32, String, String) {
    let o = run(args);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

/// Run it, assert success, parse stdout as JSON.
pub fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&ok(args)).unwrap()
}

/// Run it, assert failure, give stderr.
pub fn fails(args: &[&str]) -> String {
    let o = run(args);
    assert!(!o.status.success(), "softlub {args:?} should fail");
    String::from_utf8(o.stderr).unwrap()
}

/// Write `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A path as a `&str` argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Fig. 5 parameters over (alpha_deg, x_dot0): 4 x 21 = 84 rows.
pub const SMALL: &str = r#"
[base]
preset = "fig5-fast"
t_end = 50.0
rtol = 1e-8
atol = 1e-10
[axes]
alpha_deg = [15.0, 30.0, 45.0, 60.0]
x_dot0 = { linspace = [0.0, 5.0, 21] }
"#;

/// `softlub units` flags of the steel rod in glycerol of
/// examples/steel-glycerol-coating.toml (SI).
pub const STEEL: [&str; 20] = [
    "--r",
    "0.01",
    "--rho",
    "7850",
    "--rho-fluid",
    "1260",
    "--eta",
    "1.41",
    "--h-s",
    "1e-4",
    "--young",
    "1e6",
    "--poisson",
    "0.3",
    "--delta0",
    "2e-4",
    "--alpha-deg",
    "45",
    "--x-dot0-si",
    "1.0",
];
