//! The problem API against the model-by-model calls it replaces, and its
//! serialized forms.

use super::*;
use crate::full;
use crate::solve::{run, Output, StopReason};
use proptest::prelude::*;

/// Short end time for the full model so that the test stays quick.
fn short(p: Problem) -> Problem {
    if p.model == ModelKind::Full {
        let mut p = p;
        p.opts.t_end = p.opts.t_end.min(3.0);
        p.opts.output = Output::Uniform(31);
        return p;
    }
    p
}

fn every_problem() -> Vec<Problem> {
    Preset::ALL
        .iter()
        .flat_map(|&pr| {
            ModelKind::ALL
                .iter()
                .map(move |&m| short(Problem::from_preset(pr).with_model(m)))
        })
        .collect()
}

/// Every preset x every model: `Problem::solve` gives the result of the
/// direct call of each model's integrator (same stop, same final state).
#[test]
fn solve_equals_the_direct_model_calls() {
    for p in every_problem() {
        let (pa, i, o) = (p.params, p.initial, &p.opts);
        let direct = match p.model {
            ModelKind::Asymptotic => run(&Asymptotic::new(pa), i, o).unwrap().trajectory,
            ModelKind::Rigid => run(&Rigid::new(pa), i, o).unwrap().trajectory,
            ModelKind::OrderReduced => run(&OrderReduced::new(pa), i, o).unwrap().trajectory,
            ModelKind::Full => full::run(&pa, i, o, &p.full).unwrap().trajectory,
        };
        let s = p.solve().unwrap();
        let what = format!("{:?} {:?}", p.preset, p.model);
        assert_eq!(s.stop.reason, direct.stop.reason, "{what}");
        let (a, b) = (s.stop.state.to_array(), direct.stop.state.to_array());
        for k in 0..6 {
            assert!(
                (a[k] - b[k]).abs() <= 1e-12 * b[k].abs().max(1.0),
                "{what} {k}"
            );
        }
        assert!((s.stop.t - direct.stop.t).abs() <= 1e-12 * direct.stop.t.max(1.0));
        assert_eq!(s.len(), direct.samples.len(), "{what}");
        assert_eq!(s.t.last(), Some(&s.stop.t), "{what}");
    }
}

/// Problem -> TOML -> Problem and Problem -> JSON -> Problem for every
/// preset and model.
#[test]
fn every_preset_and_model_round_trips() {
    for p in every_problem() {
        let toml = p.to_toml();
        assert_eq!(Problem::from_toml(&toml).unwrap(), p, "{toml}");
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<Problem>(&json).unwrap(), p, "{json}");
    }
}

/// Today's config keys keep their meaning; unknown keys stay errors and
/// name line, column and key.
#[test]
fn run_config_keys_resolve_as_before() {
    let p = Problem::from_toml(
        "preset = \"fig5-fast\"\nalpha_deg = 30.0\nmodel = \"order-reduced\"\nmethod = \"radau5\"\nsamples = 11\n",
    )
    .unwrap();
    assert_eq!(p.model, ModelKind::OrderReduced);
    assert_eq!(p.opts.method, crate::solve::Method::Radau5);
    assert!((p.params.alpha() - 30f64.to_radians()).abs() < 1e-15);
    assert_eq!(p.initial.state().x_g_dot, 2.5);
    assert_eq!(p.opts.output, Output::Uniform(11));
    assert_eq!(
        Problem::from_toml("preset = \"fig4-rigid\"").unwrap().model,
        ModelKind::Rigid
    );
    match Problem::from_toml("xi = 1.0\nkapa = 0.1\n") {
        Err(Error::Parse {
            line, column, key, ..
        }) => {
            assert_eq!((line, column), (2, 1));
            assert_eq!(key, "kapa");
        }
        other => panic!("{other:?}"),
    }
    match Problem::from_toml("xi = -1.0") {
        Err(e @ Error::InvalidParameter { .. }) => {
            assert_eq!(e.field(), Some("xi"));
            assert_eq!(e.to_string(), "invalid xi = -1: allowed range is (0, inf)");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Problem::from_toml("samples = 5\ntimes = [0.0, 1.0]"),
        Err(Error::Inconsistent(_))
    ));
    assert!(matches!(
        Problem::from_toml("preset = \"fig9\""),
        Err(Error::UnknownChoice {
            field: "preset",
            ..
        })
    ));
}

/// The full model reports its own diagnostics and no asymptotic quantity:
/// a Fig. 2 trajectory (where Delta < 0, the wall indented below its rest
/// level) has no value above 1e6 in magnitude in its CSV.
#[test]
fn full_model_csv_holds_only_its_own_diagnostics() {
    let mut p = Problem::from_preset(Preset::Fig2).with_model(ModelKind::Full);
    p.opts.output = Output::Uniform(201);
    let s = p.solve().unwrap();
    assert!(s.delta.iter().any(|&d| d < 0.0), "Fig. 2 indents the wall");
    let csv = s.trajectory_csv(None).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(
        header,
        "t,delta,x_g,theta,delta_dot,x_g_dot,theta_dot,h_min,deflection_to_gap,volume_defect"
    );
    for line in csv.lines().skip(1) {
        for f in line.split(',') {
            let v: f64 = f.parse().unwrap();
            assert!(v.is_finite() && v.abs() < 1e6, "{line}");
        }
    }
    // H_min is the real gap: positive throughout.
    assert!(s.diagnostic("h_min").unwrap().iter().all(|&h| h > 0.0));
    // Fluid volume is conserved: its change equals the far-field inflow.
    let v = s.diagnostic("volume_defect").unwrap();
    assert!(v.iter().all(|&d| d < 1e-12), "{v:?}");
}

/// Warnings are data: the Fig. 2 deflection warning reports its first
/// crossing and a worst value at least as large as every sample's ratio.
#[test]
fn warnings_carry_first_crossing_and_worst_value() {
    let s = Problem::from_preset(Preset::Fig2).solve().unwrap();
    let w = s
        .warnings
        .iter()
        .find(|w| w.code == "large_deflection")
        .unwrap();
    let ratio = s.diagnostic("deflection_ratio").unwrap();
    let sample_max = ratio.iter().copied().fold(0.0, f64::max);
    assert!(
        w.worst >= sample_max * (1.0 - 1e-12),
        "{} < {sample_max}",
        w.worst
    );
    // The first crossing is at T = 0 (ratio 0.65), the worst far later and larger.
    assert_eq!(w.t, 0.0);
    assert!(w.worst > 2.0 && w.worst_t > 0.0, "{w:?}");
    assert!(w.message.contains("largest"), "{}", w.message);
    // The rigid wall has no validity diagnostics, hence no warnings.
    let r = Problem::from_preset(Preset::Fig2)
        .with_model(ModelKind::Rigid)
        .solve()
        .unwrap();
    assert!(r.diagnostics.is_empty() && r.warnings.is_empty());
}

/// The summary has the stop's own fields only.
#[test]
fn summary_stop_fields_follow_the_reason() {
    let p = Problem::from_preset(Preset::Fig7);
    let s = p.solve().unwrap();
    let v = serde_json::to_value(s.summary(&p)).unwrap();
    assert_eq!(v["stop"]["reason"], "singularity");
    assert_eq!(v["stop"]["kind"], "while_sliding");
    assert!(v["stop"].get("floor").is_none());
    assert_eq!(v["model"], "asymptotic");
    assert_eq!(v["preset"], "fig7");
    assert!(matches!(s.stop.reason, StopReason::Singularity { .. }));
}

fn model_strategy() -> impl Strategy<Value = ModelKind> {
    prop_oneof![
        Just(ModelKind::Asymptotic),
        Just(ModelKind::Rigid),
        Just(ModelKind::OrderReduced),
        Just(ModelKind::Full),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Random valid problems survive TOML and JSON unchanged.
    #[test]
    fn random_problems_round_trip(
        model in model_strategy(),
        alpha in 0.0..std::f64::consts::FRAC_PI_2,
        xi in 1e-3..1e3f64,
        kappa in 0.0..2.0f64,
        epsilon in 1e-4..0.99f64,
        delta in 0.05..20.0f64,
        v in prop::array::uniform4(-50.0..50.0f64),
        t_end in 0.01..500.0f64,
        rtol in 1e-13..1e-3f64,
        samples in 2usize..5000,
        use_times in any::<bool>(),
        n_grid in 11usize..3001,
        quasi in any::<bool>(),
    ) {
        let params = Params::new(alpha, xi, kappa, epsilon).unwrap();
        let initial = InitialState::new(crate::State {
            delta, delta_dot: v[0], x_g: v[1], x_g_dot: v[2], theta_dot: v[3], theta: 0.5,
        }).unwrap();
        let output = if use_times {
            Output::Times(vec![0.0, t_end / 3.0, t_end])
        } else {
            Output::Uniform(samples)
        };
        let mut p = Problem::new(model, params, initial, SolveOptions {
            t_end, rtol, output, ..SolveOptions::default()
        });
        p.full.n_grid = n_grid;
        if quasi {
            p.full.initial_pressure = crate::full::InitialPressure::QuasiStatic;
        }
        let toml = p.to_toml();
        prop_assert_eq!(&Problem::from_toml(&toml).unwrap(), &p);
        let json = serde_json::to_string(&p).unwrap();
        prop_assert_eq!(&serde_json::from_str::<Problem>(&json).unwrap(), &p);
    }
}

/// The layer's config keys `thickness` and `poisson` beside `wall = "layer"`:
/// they round-trip through TOML, a key of another law is refused, and a bad
/// Poisson ratio names the key, its value and the allowed range.
#[test]
fn layer_wall_keys() {
    let p = Problem::from_toml(
        "preset = \"fig2\"\nmodel = \"full\"\nwall = \"layer\"\nthickness = 0.5\npoisson = 0.4\n",
    )
    .unwrap();
    assert_eq!(
        p.full.wall,
        full::WallLaw::Layer {
            thickness: 0.5,
            poisson: 0.4
        }
    );
    let back = Problem::from_toml(&p.to_toml()).unwrap();
    assert_eq!(back.full.wall, p.full.wall);
    let e = Problem::from_toml(
        "preset = \"fig2\"\nmodel = \"full\"\nwall = \"kelvin-voigt\"\npoisson = 0.4\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("poisson applies to wall = layer"), "{e}");
    let e = Problem::from_toml(
        "preset = \"fig2\"\nmodel = \"full\"\nwall = \"layer\"\npoisson = 0.7\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("poisson") && e.contains("0.7") && e.contains("[0, 0.5)"),
        "{e}"
    );
    let e = Problem::from_toml("preset = \"fig2\"\nwall = \"layer\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("needs model = full"), "{e}");
}
