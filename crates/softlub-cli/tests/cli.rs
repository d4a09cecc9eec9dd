//! The command-line contract of `softlub run` and `softlub predict`.

mod common;
use common::{fails, json, softlub};
use serde_json::Value;
use std::process::Command;

#[test]
fn run_json_summary_has_the_contract_keys() {
    let v = json(&["run", "--preset", "fig5-slow", "--json"]);
    assert_eq!(v["model"], "asymptotic");
    assert_eq!(v["stop"]["reason"], "singularity");
    assert_eq!(v["stop"]["block"], "normal");
    assert_eq!(v["stop"]["kind"], "crash");
    let h = v["stop"]["height"].as_f64().unwrap();
    assert!((h - (15.0f64 * 0.1 / 8.0).powf(2.0 / 7.0)).abs() < 1e-12);
    for k in [
        "t",
        "delta",
        "x_g",
        "theta",
        "delta_dot",
        "x_g_dot",
        "theta_dot",
    ] {
        assert!(v["final"][k].is_number(), "final.{k}");
    }
    for k in ["u_c", "u_inf", "delta_inf"] {
        assert!(v["predictions"][k].is_number(), "predictions.{k}");
    }
    assert!(v["stats"]["steps"].as_u64().unwrap() > 10);
    assert!(v["stats"]["rhs_evals"].as_u64().unwrap() > 100);
    assert!(v["warnings"].is_array());
    assert!(v["singular_heights"].as_array().unwrap().len() == 2);
    assert_eq!(v["params"]["xi"], 1.0);
    assert_eq!(v["initial"]["x_g_dot"], 2.1);

    let fast = json(&["run", "--preset", "fig5-fast", "--json"]);
    assert_eq!(fast["stop"]["kind"], "while_sliding");
    let rigid = json(&["run", "--preset", "fig4-rigid", "--json"]);
    assert_eq!(rigid["model"], "rigid");
    assert_eq!(rigid["stop"]["reason"], "end_time");
}

#[test]
fn flags_override_config_which_overrides_preset() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(
        &cfg,
        "preset = \"fig5-slow\"\nx_dot0 = 2.5\nalpha_deg = 30.0\nt_end = 3.0\n",
    )
    .unwrap();
    let c = cfg.to_str().unwrap();
    let v = json(&["run", "--config", c, "--json"]);
    assert_eq!(v["initial"]["x_g_dot"], 2.5);
    assert!((v["params"]["alpha_deg"].as_f64().unwrap() - 30.0).abs() < 1e-12);
    assert_eq!(v["options"]["t_end"], 3.0);
    let v = json(&[
        "run", "--config", c, "--x-dot0", "1.0", "--alpha", "0.5", "--json",
    ]);
    assert_eq!(v["initial"]["x_g_dot"], 1.0);
    // A flag angle in radians replaces the file's angle in degrees.
    assert_eq!(v["params"]["alpha"], 0.5);
    // alpha and alpha_deg together: the flag pair conflicts even if the file set one.
    let (code, _, _) = softlub(&["run", "--alpha", "0.5", "--alpha-deg", "10"]);
    assert_eq!(code, 2);
}

#[test]
fn csv_has_named_columns_and_one_row_per_sample() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.csv");
    let (code, _, err) = softlub(&[
        "run",
        "--preset",
        "fig4",
        "--samples",
        "11",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,delta,x_g,theta,delta_dot,x_g_dot,theta_dot,m_z,one_minus_3a,deflection_ratio"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // Fig. 4 crashes at T ≈ 0.82 < 2: samples 0, 0.2, ..., 0.8, then the stop.
    assert_eq!(rows.len(), 6);
    assert!(rows
        .iter()
        .all(|r| r.len() == 10 && r.iter().all(|x| x.is_finite())));
    assert!((rows[5][0] - 0.8185).abs() < 1e-3);
    assert!(!text.contains("NaN") && !text.contains("inf"));
}

#[test]
fn predict_json_names_every_closed_form() {
    let v = json(&["predict", "--preset", "fig2", "--json"]);
    assert!((v["delta_eq"].as_f64().unwrap() - 0.74).abs() < 0.005);
    assert!((v["decay_time"].as_f64().unwrap() - 6.4).abs() < 0.05);
    let v = json(&["predict", "--preset", "fig7", "--json"]);
    assert!((v["u_c"].as_f64().unwrap() - 2.30).abs() < 0.005);
    assert!((v["u_inf"].as_f64().unwrap() - 1.72).abs() < 0.005);
    assert!((v["delta_inf"].as_f64().unwrap() - 0.524).abs() < 0.0005);
    for k in [
        "delta_c1",
        "delta_c2",
        "delta_c3",
        "singular_height_normal",
        "singular_height_tangential",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    // Horizontal wall: no terminal state, reported as null, never NaN.
    let v = json(&["predict", "--preset", "fig3", "--json"]);
    assert!(v["u_inf"].is_null() && v["delta_inf"].is_null());
}

/// Snapshot of the one-line messages for bad input (exit code 2, nothing on stdout).
#[test]
fn bad_input_messages() {
    let cases: &[(&[&str], &str)] = &[
        (&["run", "--xi", "0"], "error: invalid xi = 0: allowed range is (0, inf)\n"),
        (&["run", "--kappa", "-0.1"], "error: invalid kappa = -0.1: allowed range is [0, inf)\n"),
        (&["run", "--epsilon", "1.5"], "error: invalid epsilon = 1.5: allowed range is (0, 1)\n"),
        (&["run", "--alpha", "2"], "error: invalid alpha = 2: allowed range is [0, pi/2] radians\n"),
        (&["run", "--alpha-deg", "95"], "error: invalid alpha_deg = 95: allowed range is [0, 90] degrees\n"),
        (&["run", "--delta0", "0"], "error: invalid delta0 = 0: allowed range is (0, inf)\n"),
        (&["run", "--xi", "NaN"], "error: invalid xi = NaN: allowed range is (0, inf)\n"),
        (&["run", "--t-end", "-1"], "error: invalid t_end = -1: allowed range is (0, inf)\n"),
        (&["run", "--rtol", "0"], "error: invalid rtol = 0: allowed range is [1e-14, 1)\n"),
        (&["run", "--x-dot0", "inf"], "error: invalid x_dot0 = inf: allowed range is finite\n"),
        (
            &["run", "--preset", "fig9"],
            "error: unknown preset \"fig9\": expected one of fig2, fig3, fig3-nospin, fig4, fig4-rigid, fig5-slow, fig5-fast, fig6, fig7\n",
        ),
    ];
    for (args, msg) in cases {
        let (code, out, err) = softlub(args);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(out, "", "{args:?}");
        assert_eq!(&err, msg, "{args:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    std::fs::write(&cfg, "xi = 1.0\nx_dot = 2.0\n").unwrap();
    let (code, _, err) = softlub(&["run", "--config", cfg.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: ") && err.contains("unknown field `x_dot`"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1);
}

/// A `[physical]` config runs in dimensionless form and writes SI columns;
/// the JSON summary gives both, consistent through the time scale.
#[test]
fn physical_config_runs_and_writes_si() {
    let root = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/steel-glycerol-coating.toml"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("si.csv");
    let v = json(&[
        "run",
        "--config",
        root,
        "--units",
        "si",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let t = v["stop"]["t"].as_f64().unwrap();
    let t_s = v["si"]["stop_t_s"].as_f64().unwrap();
    let t_scale = v["si"]["conversion"]["t_scale"].as_f64().unwrap();
    assert!((t_s - t * t_scale).abs() < 1e-15 * t_s.max(1.0));
    // epsilon = delta0 / r = 2e-4 / 0.01.
    assert!((v["params"]["epsilon"].as_f64().unwrap() - 0.02).abs() < 1e-15);
    let text = std::fs::read_to_string(&out).unwrap();
    let header = text.lines().next().unwrap();
    assert!(header.starts_with(
        "t_s,delta_m,x_g_m,theta_rad,delta_dot_m_per_s,x_g_dot_m_per_s,theta_dot_rad_per_s,"
    ));
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(first[1], 2e-4); // the initial gap delta0, metres
    assert_eq!(first[5], 1.0); // x_dot0_si, m/s
    let (code, _, err) = softlub(&["run", "--config", root, "--xi", "2"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("xi is given both by the [physical] table and directly"),
        "{err}"
    );
}

/// Full model: `--snapshots` writes P(s), H(s) at each requested time, with
/// H = Delta + s^2 + kappa P, and `--snapshots-plot` draws them.
#[test]
fn full_model_snapshots_csv_and_plot() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("snap.csv");
    let png = dir.path().join("snap.png");
    let v = json(&[
        "run",
        "--preset",
        "fig4",
        "--model",
        "full",
        "--t-end",
        "0.5",
        "--snapshots",
        "0,0.25,0.5",
        "--snapshots-out",
        csv.to_str().unwrap(),
        "--snapshots-plot",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["model"], "full");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().next().unwrap(), "t,s,p,h");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let mut times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    times.dedup();
    assert_eq!(times, vec![0.0, 0.25, 0.5]);
    // At T = 0 the wall is undeformed (zero initial pressure by default).
    assert!(rows.iter().filter(|r| r[0] == 0.0).all(|r| r[2] == 0.0));
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[..8], b"\x89PNG\r\n\x1a\n");
    let (code, _, err) = softlub(&["run", "--preset", "fig4", "--snapshots", "0.1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--snapshots needs --model full"), "{err}");
}

/// `compare` runs the three models on one case and draws them; Fig. 4: the
/// asymptotic model stops at Delta_c1, the full model reaches the end time.
#[test]
fn compare_runs_three_models_and_draws_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_softlub"))
        .args([
            "compare",
            "--preset",
            "fig4",
            "--json",
            "--plot",
            "compare-fig4.png",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let models: Vec<&str> = v["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["model"].as_str().unwrap())
        .collect();
    assert_eq!(models, ["asymptotic", "order_reduced", "full"]);
    assert_eq!(v["runs"][0]["stop"]["reason"], "singularity");
    assert_eq!(v["runs"][2]["stop"]["reason"], "end_time");
    let d = v["differences"][0]["max_abs_delta_difference"]
        .as_f64()
        .unwrap();
    assert!(d > 0.0 && d < 0.5, "{d}");
    let png = std::fs::read(dir.path().join("compare-fig4.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// `forces --plot-lift` draws one curve per wall law with its small-kappa
/// limit; the SVG names each law, and a non-positive --kappa is refused.
#[test]
fn forces_plot_lift_draws_every_law() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lift.svg");
    let (code, _, err) = softlub(&[
        "forces",
        "--kappa",
        "0.01",
        "--n-grid",
        "101",
        "--plot-lift",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    for law in [
        "winkler",
        "incompressible",
        "kelvin-voigt",
        "poroelastic",
        "layer",
    ] {
        assert!(svg.contains(law), "{law} missing from the lift figure");
    }
    assert!(svg.contains("small-κ limit"));
    let (code, _, err) = softlub(&[
        "forces",
        "--kappa",
        "0",
        "--plot-lift",
        out.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("--kappa > 0"), "{err}");
}

/// `forces --wall LAW` for every law, and `--torque-free` reports the spin
/// (`theta_dot`) at which the torque vanishes, against the closed form
/// -(21/256) kappa^2 X_G'^3 / Delta^5 on a Winkler wall at small kappa
/// (docs/wall-laws.md).
#[test]
fn forces_wall_laws_and_torque_free_spin() {
    for wall in [
        "winkler",
        "incompressible",
        "kelvin-voigt",
        "poroelastic",
        "layer",
    ] {
        let v = json(&["forces", "--wall", wall, "--kappa", "0.05", "--json"]);
        assert_eq!(v["input"]["wall"], wall);
        let lift = v["d_perp"].as_f64().unwrap();
        assert!(lift > 0.0 && lift < 1.0, "{wall}: lift {lift}");
    }
    let spin = |kappa: &str| {
        let v = json(&[
            "forces",
            "--kappa",
            kappa,
            "--torque-free",
            "--n-grid",
            "801",
            "--json",
        ]);
        assert!(v["d_sigma_par"].as_f64().unwrap().abs() < 1e-12);
        v["theta_dot"].as_f64().unwrap()
    };
    let (s0, s1) = (spin("0"), spin("0.004"));
    let exact = -21.0 / 256.0 * 0.004f64.powi(2);
    assert!(
        ((s1 - s0) - exact).abs() < 2e-2 * exact.abs(),
        "{s0} {s1} {exact}"
    );
    let (code, _, err) = softlub(&["forces", "--tau", "1"]);
    assert_ne!(code, 0);
    assert!(err.contains("tau applies to wall = kelvin-voigt"), "{err}");
    // the poroelastic wall has no asymptotic model, the rigid model no wall
    for (m, wall) in [("asymptotic", "poroelastic"), ("rigid", "kelvin-voigt")] {
        let (code, _, err) = softlub(&["run", "--model", m, "--wall", wall]);
        assert_ne!(code, 0);
        assert!(err.contains("model = full"), "{m}: {err}");
    }
}

/// `run --model full --wall layer` integrates on a bonded layer (a thin
/// compressible one is close to the Winkler wall), `forces --wall layer`
/// takes `--thickness` and `--poisson`, and a Poisson ratio outside
/// `[0, 0.5)` is refused with the flag, its value and the range.
#[test]
fn layer_wall_runs_and_refuses_a_bad_poisson_ratio() {
    let delta = |extra: &[&str]| {
        let v = fig2_full_to_t2(extra);
        assert_eq!(v["stop"]["reason"], "end_time", "{extra:?}");
        v["final"]["delta"].as_f64().unwrap()
    };
    let winkler = delta(&[]);
    let thin = delta(&["--wall", "layer", "--thickness", "0.01", "--poisson", "0.3"]);
    let thick = delta(&["--wall", "layer", "--thickness", "1", "--poisson", "0.3"]);
    assert!(
        (thin - winkler).abs() < 1e-3 * winkler.abs(),
        "{thin} {winkler}"
    );
    assert!((thick - winkler).abs() > 1e-3, "{thick} {winkler}");
    let v = json(&[
        "forces",
        "--wall",
        "layer",
        "--thickness",
        "0.5",
        "--poisson",
        "0.45",
        "--kappa",
        "0.01",
        "--json",
    ]);
    assert_eq!(v["input"]["wall"], "layer");
    assert_eq!(v["input"]["thickness"], 0.5);
    let (full, first) = (
        v["d_perp"].as_f64().unwrap(),
        v["asymptotic"]["d_perp"].as_f64().unwrap(),
    );
    assert!((full / first - 1.0).abs() < 0.05, "{full} {first}");
    for cmd in ["run", "forces"] {
        let mut args = vec![cmd, "--wall", "layer", "--poisson", "0.7"];
        if cmd == "run" {
            args.extend(["--model", "full"]);
        }
        let (code, _, err) = softlub(&args);
        assert_ne!(code, 0);
        assert!(
            err.contains("poisson = 0.7") && err.contains("[0, 0.5)"),
            "{cmd}: {err}"
        );
    }
    let (code, _, err) = softlub(&["forces", "--thickness", "0.5"]);
    assert_ne!(code, 0);
    assert!(err.contains("thickness applies to wall = layer"), "{err}");
}

/// `run --json` of Fig. 2 on the full model (N = 101) to T = 2, with `extra` flags.
fn fig2_full_to_t2(extra: &[&str]) -> Value {
    let mut args = vec![
        "run",
        "--preset",
        "fig2",
        "--model",
        "full",
        "--n-grid",
        "101",
        "--t-end",
        "2",
        "--samples",
        "3",
        "--json",
    ];
    args.extend_from_slice(extra);
    json(&args)
}

/// `run --model full --wall LAW` integrates on that wall and says so.
#[test]
fn run_full_model_on_a_kelvin_voigt_wall() {
    // Fig. 2 on a Kelvin-Voigt wall: tau -> 0 is the Winkler wall, and the
    // change is first order in tau (Delta(2) differs by tau * dDelta/dtau:
    // doubling tau doubles the difference, to O(tau^2)). At tau = 0.05 the
    // lag is no longer small (Delta(2) = -0.246 against -0.131).
    let delta_at_2 = |wall: &[&str]| {
        let mut extra = vec!["--full-rtol", "1e-7"];
        extra.extend_from_slice(wall);
        let v = fig2_full_to_t2(&extra);
        assert_eq!(v["stop"]["reason"], "end_time", "{wall:?}");
        v["final"]["delta"].as_f64().unwrap()
    };
    let winkler = delta_at_2(&[]);
    let kv = |tau: &str| delta_at_2(&["--wall", "kelvin-voigt", "--tau", tau]);
    let (d1, d2) = (kv("1e-4") - winkler, kv("2e-4") - winkler);
    assert!(d1.abs() > 1e-6, "tau = 1e-4 changes Delta(2): {d1}");
    assert!(
        (d2 / d1 - 2.0).abs() < 0.05,
        "first order in tau: {d1} {d2}"
    );
    assert!(
        (kv("0") - winkler).abs() < 1e-5 * winkler.abs(),
        "tau = 0 is winkler"
    );
}

/// `--full-rtol` reaches the full model's integrator (a tighter tolerance
/// takes more steps), and `run --help` states the full model's real
/// defaults.
#[test]
fn full_rtol_is_the_full_models_tolerance() {
    let steps = |extra: &[&str]| fig2_full_to_t2(extra)["stats"]["steps"].as_u64().unwrap();
    assert!(steps(&["--full-rtol", "1e-8"]) > 2 * steps(&[]));
    let (_, text, _) = softlub(&["run", "--help"]);
    let n = format!("grid nodes (default {})", softlub::full::DEFAULT_N_GRID);
    assert!(text.contains(&n), "{n}");
    let l = format!("X - X_G (default {})", softlub::full::DEFAULT_HALF_WIDTH);
    assert!(text.contains(&l), "{l}");
    let e = fails(&[
        "run",
        "--preset",
        "fig2",
        "--model",
        "full",
        "--full-rtol",
        "1",
    ]);
    assert!(e.contains("invalid full_rtol = 1"), "{e}");
}

/// `run --model asymptotic --wall incompressible` integrates the layer's
/// asymptotic model and reports that wall's closed forms
/// (docs/wall-laws.md: `U_c = sqrt(7 cos(alpha) / 5)`,
/// `Delta_c1 = ((21/8) kappa xi)^(2/9)`); the other ODE models refuse it.
#[test]
fn asymptotic_model_on_an_incompressible_wall() {
    let run = |extra: &[&str]| {
        let mut args = vec![
            "run",
            "--preset",
            "fig2",
            "--model",
            "asymptotic",
            "--t-end",
            "5",
            "--json",
        ];
        args.extend_from_slice(extra);
        json(&args)
    };
    let w = run(&[]);
    let v = run(&["--wall", "incompressible"]);
    assert_eq!(v["wall"], "incompressible");
    assert!(w.get("wall").is_none(), "no wall key for the paper's wall");
    let alpha = v["params"]["alpha"].as_f64().unwrap();
    let (kappa, xi) = (
        v["params"]["kappa"].as_f64().unwrap(),
        v["params"]["xi"].as_f64().unwrap(),
    );
    let u_c = v["predictions"]["u_c"].as_f64().unwrap();
    assert!(
        (u_c - (7.0 * alpha.cos() / 5.0).sqrt()).abs() < 1e-12,
        "{u_c}"
    );
    let normal = v["singular_heights"]
        .as_array()
        .unwrap()
        .iter()
        .find(|h| h["block"] == "normal")
        .unwrap()["height"]
        .as_f64()
        .unwrap();
    assert!((normal - (21.0 / 8.0 * kappa * xi).powf(2.0 / 9.0)).abs() < 1e-12);
    // a different trajectory from the Winkler wall's
    let (dw, dv) = (
        w["final"]["delta"].as_f64().unwrap(),
        v["final"]["delta"].as_f64().unwrap(),
    );
    assert!((dw - dv).abs() > 1e-3, "{dw} {dv}");
    let err = fails(&[
        "run",
        "--preset",
        "fig2",
        "--model",
        "order-reduced",
        "--wall",
        "incompressible",
    ]);
    assert!(err.contains("needs model = full or asymptotic"), "{err}");
}

/// A full-model run whose deflection forms a front (Fig. 2 on the thin
/// incompressible layer, docs/wall-laws.md) reports it as a typed stop with
/// its position, in the JSON and in the text, and never as a contact.
#[test]
fn a_deflection_front_is_a_typed_stop() {
    let v = json(&[
        "run",
        "--preset",
        "fig2",
        "--model",
        "full",
        "--wall",
        "incompressible",
        "--kappa",
        "0.013333333333333334",
        "--t-end",
        "0.3",
        "--json",
    ]);
    let stop = &v["stop"];
    assert_eq!(stop["reason"], "deflection_front", "{stop}");
    let t = stop["t"].as_f64().unwrap();
    assert!((0.13..0.18).contains(&t), "{t}");
    let s = stop["position"].as_f64().unwrap();
    assert!((-1.1..-0.95).contains(&s), "{s}");
}
