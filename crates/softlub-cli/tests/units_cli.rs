//! `softlub units` through the built binary.

mod common;
use common::STEEL;
use std::process::Command;

fn softlub(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_softlub"))
        .arg("units")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn with(extra: &[&str]) -> Vec<String> {
    STEEL.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn run_with(extra: &[&str]) -> (i32, String, String) {
    let v = with(extra);
    let refs: Vec<&str> = v.iter().map(String::as_str).collect();
    softlub(&refs)
}

#[track_caller]
fn close(a: f64, b: f64, tol: f64) {
    assert!(((a - b) / b).abs() < tol, "{a} vs {b}");
}

#[test]
fn json_has_the_documented_keys_and_hand_values() {
    let (code, out, err) = run_with(&["--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // Hand values: see section_ii_formulas_hand_case in crates/softlub/src/units/tests.rs.
    close(v["epsilon"].as_f64().unwrap(), 0.02, 1e-12);
    close(v["xi"].as_f64().unwrap(), 13.277408897, 1e-7);
    close(v["kappa"].as_f64().unwrap(), 0.010627272223, 1e-7);
    close(v["c"].as_f64().unwrap(), 0.4058423653, 1e-7);
    close(v["t_scale"].as_f64().unwrap(), 4.928021742e-3, 1e-7);
    close(v["p_scale"].as_f64().unwrap(), 28611.886754, 1e-7);
    close(v["u_c_si"].as_f64().unwrap(), 0.9346101931, 1e-7);
    assert_eq!(v["regime"], "elastic");
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0]
        .as_str()
        .unwrap()
        .starts_with("steady_sliding_mass: "));
    let checks = v["checks"].as_array().unwrap();
    let names: Vec<&str> = checks.iter().map(|c| c["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "epsilon",
            "kappa",
            "thin_layer",
            "fluid_inertia",
            "particle_vs_fluid_inertia",
            "effective_mass",
            "steady_sliding_mass",
            "lubrication_loss",
            "compressible_wall"
        ]
    );
    for c in checks {
        assert!(c["value"].is_number() && c["threshold"].is_number(), "{c}");
    }
}

#[test]
fn table_output() {
    let (code, out, err) = run_with(&[]);
    assert_eq!(code, 0, "{err}");
    let head: Vec<&str> = out.lines().take(9).collect();
    assert_eq!(
        head,
        [
            "dimensionless parameters (section II)",
            "  epsilon           0.02   delta0 / r",
            "  xi              13.277   damping ratio",
            "  kappa         0.010627   compliance (elastic 0.010627, factor 1)",
            "  alpha           0.7854   rad (45 deg)",
            "scales",
            "  c              0.40584   m/s  sqrt(2 g r rho*/rho)",
            "  t_scale       0.004928   s    r sqrt(2 eps) / c",
            "  p_scale          28612   Pa   eta c sqrt(2) / (r eps^1.5)",
        ]
    );
    assert!(out.contains("wall regime     elastic: "));
    assert!(out.contains("threshold       U_c = 2.3029 -> u_c = 0.93461 m/s (tresh)"));
    assert!(out.contains("  steady_sliding_mass "));
}

#[test]
fn poroelastic_flags() {
    // The cartilage-like case: undrained.
    let (code, out, err) = softlub(&[
        "--r",
        "0.05",
        "--rho",
        "1900",
        "--rho-fluid",
        "1010",
        "--eta",
        "1",
        "--h-s",
        "5e-4",
        "--young",
        "5e5",
        "--poisson",
        "0.1",
        "--delta0",
        "5e-4",
        "--delta-dot0-si",
        "-0.01",
        "--phi",
        "0.8",
        "--beta",
        "5e-10",
        "--permeability",
        "1e-18",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["regime"], "undrained");
    close(v["tau_p"].as_f64().unwrap(), 1.1e6, 1e-9);
    close(
        v["kappa"].as_f64().unwrap() / v["kappa_elastic"].as_f64().unwrap(),
        3.196023e-4,
        1e-6,
    );
    // Ambiguous: tau / tau_p within a factor 10 warns.
    let (code, out, err) = run_with(&[
        "--phi",
        "0.9",
        "--beta",
        "1e-9",
        "--permeability",
        "3e-12",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["regime"], "ambiguous");
    assert!(v["warnings"].as_array().unwrap().iter().any(|w| w
        .as_str()
        .unwrap()
        .starts_with("poroelastic times within a factor 10")));
}

#[test]
fn bad_inputs_fail_with_one_line() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["--r", "-0.01"],
            "error: softlub units: invalid r = -0.01: allowed range is (0, inf) m\n",
        ),
        (
            &["--mu", "1e5"],
            "error: softlub units: inconsistent input: both mu (Lamé) and young and poisson \
             (engineering) given: give the wall's elasticity as mu and lambda, or as young and \
             poisson, not both\n",
        ),
        (
            &["--rho-fluid", "9000"],
            "error: softlub units: inconsistent input: rho_fluid = 9000 kg/m^3 >= rho = 7850 \
             kg/m^3: the cylinder must be heavier than the fluid (buoyant density rho - \
             rho_fluid > 0)\n",
        ),
        (
            &["--poisson", "0.5"],
            "error: softlub units: invalid poisson = 0.5: allowed range is (-1, 0.5): the thin \
             compressible layer model needs a compressible wall\n",
        ),
        (
            &["--phi", "0.5", "--beta", "1e-9"],
            "error: softlub units: inconsistent input: poroelastic wall incomplete: phi, beta \
             given but permeability missing (a poroelastic wall needs phi, beta and \
             permeability)\n",
        ),
    ];
    for (extra, msg) in cases {
        // Later flags override: build the steel case with one field replaced.
        let mut v: Vec<&str> = Vec::new();
        let mut i = 0;
        while i < STEEL.len() {
            if !extra.contains(&STEEL[i]) {
                v.extend(&STEEL[i..i + 2]);
            }
            i += 2;
        }
        v.extend(extra);
        let (code, out, err) = softlub(&v);
        assert_ne!(code, 0, "{extra:?}");
        assert!(out.is_empty());
        assert_eq!(err, msg);
    }
    // Missing elasticity.
    let v: Vec<&str> = STEEL
        .chunks(2)
        .filter(|c| c[0] != "--young" && c[0] != "--poisson")
        .flatten()
        .copied()
        .collect();
    let (code, _, err) = softlub(&v);
    assert_ne!(code, 0);
    assert_eq!(
        err,
        "error: softlub units: missing input elasticity: the wall's elastic constants, give mu \
         and lambda, or young and poisson, in Pa (or h_s = 0 for a rigid wall)\n"
    );
}

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn config_file_then_flags() {
    let path = example("metre-body-threshold.toml");
    let (code, out, err) = softlub(&["--config", &path, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // u_c = sqrt(15 g r cos(pi/4) rho*/rho) = 0.9470952 m/s, see the example.
    close(v["u_c_si"].as_f64().unwrap(), 0.9470952, 1e-7);
    close(v["epsilon"].as_f64().unwrap(), 2e-4, 1e-12);
    // A flag overrides the file; an angle flag replaces the file's angle.
    let (code, out, err) = softlub(&["--config", &path, "--alpha-deg", "0", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    close(
        v["u_c_si"].as_f64().unwrap(),
        0.9470952 * 2f64.powf(0.25),
        1e-7,
    );
    // Errors name the file.
    let dir = std::env::temp_dir().join(format!("softlub-units-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "t_end = 1.0\n[physical]\nradius = 1.0\n").unwrap();
    let (code, _, err) = softlub(&["--config", bad.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert!(
        err.starts_with(&format!(
            "error: {}: [physical]: unknown field `radius`",
            bad.display()
        )),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    let none = dir.join("none.toml");
    std::fs::write(&none, "t_end = 1.0\n").unwrap();
    let (code, _, err) = softlub(&["--config", none.to_str().unwrap()]);
    assert_ne!(code, 0);
    assert_eq!(
        err,
        format!("error: {}: no [physical] table\n", none.display())
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
