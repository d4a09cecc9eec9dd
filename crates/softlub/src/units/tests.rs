use super::*;
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_4, PI, SQRT_2};

/// The `[physical]` table of `examples/<name>`.
fn example(name: &str) -> PhysicalInput {
    let path = format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let table: toml::Table = toml::from_str(&text).unwrap();
    table["physical"].clone().try_into().unwrap()
}

const EXAMPLES: [&str; 4] = [
    "steel-glycerol-coating.toml",
    "metre-body-threshold.toml",
    "cartilage-poroelastic.toml",
    "foam-drained.toml",
];

/// serde_json writes a non-finite f64 as null: every null in a summary must
/// be one of the documented optional fields.
fn all_finite(summary: &Summary) -> bool {
    fn walk(v: &serde_json::Value, key: &str) -> bool {
        match v {
            serde_json::Value::Null => {
                ["tau_p", "u_c_si", "threshold", "steady_sliding"].contains(&key)
            }
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(|x| walk(x, key)),
            serde_json::Value::Object(o) => o.iter().all(|(k, x)| walk(x, k)),
            _ => true,
        }
    }
    walk(&serde_json::to_value(summary).unwrap(), "")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[track_caller]
fn close(a: f64, b: f64, tol: f64) {
    assert!(rel(a, b) < tol, "{a} vs {b} (rel {:.2e})", rel(a, b));
}

/// The documented case of examples/steel-glycerol-coating.toml.
fn steel() -> PhysicalInput {
    PhysicalInput {
        r: Some(0.01),
        rho: Some(7850.0),
        rho_fluid: Some(1260.0),
        eta: Some(1.41),
        h_s: Some(1e-4),
        young: Some(1e6),
        poisson: Some(0.3),
        delta0: Some(2e-4),
        alpha_deg: Some(45.0),
        x_dot0_si: Some(1.0),
        delta_dot0_si: Some(-0.02),
        theta_dot0_si: Some(30.0),
        ..Default::default()
    }
}

#[test]
fn examples_parse_and_convert() {
    for n in EXAMPLES {
        let c = Conversion::new(&example(n)).unwrap_or_else(|e| panic!("{n}: {e}"));
        // Delta(0) = 1 by construction of the scaling.
        assert_eq!(c.initial().state().delta, 1.0, "{n}");
        assert!(all_finite(&c.summary()), "{n}: {:?}", c.summary());
    }
    // The steel example is the documented hand case below.
    let mut ex = example("steel-glycerol-coating.toml");
    ex.delta_dot0_si = Some(-0.02);
    ex.theta_dot0_si = Some(30.0);
    assert_eq!(ex, steel());
}

/// Section II formulas against a hand calculation for the steel rod in
/// glycerol (r = 1 cm, rho = 7850, rho_fluid = 1260, eta = 1.41 Pa s,
/// h_s = 100 um, E = 1 MPa, nu = 0.3, delta_0 = 200 um, alpha = 45 deg,
/// g = 9.81). Hand numbers:
/// - rho* = 7850 - 1260 = 6590; eps = 2e-4 / 1e-2 = 0.02.
/// - mu = 1e6 / 2.6 = 384615.38; lambda = 0.3e6 / (1.3 * 0.4) = 576923.08;
///   2 mu + lambda = 1346153.85 Pa.
/// - c = sqrt(2 * 9.81 * 0.01 * 6590 / 7850) = sqrt(0.1647080) = 0.4058424 m/s.
/// - t_scale = r sqrt(2 eps) / c = 0.01 * 0.2 / 0.4058424 = 4.928022e-3 s.
/// - p_scale = eta c sqrt(2) / (r eps^1.5) = 1.41 * 0.4058424 * 1.4142136 /
///   (0.01 * 2.828427e-3) = 28611.887 Pa.
/// - xi = 3 sqrt(2) eta / (r^1.5 eps sqrt(rho rho* g)) = 5.981564 /
///   (1e-3 * 0.02 * 22527.450) = 13.277409.
/// - kappa = 2 h_s eta sqrt(g rho*) / (r^1.5 eps^2.5 (2 mu + lambda) sqrt(rho))
///   = 2 * 1e-4 * 1.41 * 254.25951 / (1e-3 * 5.656854e-5 * 1346153.85 * 88.600226)
///   = 0.010627272.
/// - tau = r sqrt(eps) / c = 3.484638e-3 s.
/// - l = sqrt(r delta_0) = 1.4142136e-3 m; Re = 1260 * l * c / 1.41 = 0.5128895;
///   Re eps = 0.01025779; h_s / l = 0.07071068.
/// - U_c = sqrt(7.5 cos(pi/4)) = 2.302890; u_c = U_c c = 0.9346102 m/s.
/// - Delta_c1 = (15 kappa xi / 8)^(2/7) = 0.6839280.
/// - velocity scales: c sqrt(eps/2) = 0.04058424 m/s, c = 0.4058424 m/s,
///   c / r = 40.58424 rad/s; lengths r eps = 2e-4 m, r sqrt(2 eps) = 2e-3 m,
///   angle sqrt(2 eps) = 0.2 rad.
#[test]
fn section_ii_formulas_hand_case() {
    let conv = Conversion::new(&steel()).unwrap();
    let p = conv.params();
    let s = conv.scales();
    let el = conv.physical().elasticity.unwrap();
    let tol = 1e-7;
    close(el.mu, 384615.38461538, tol);
    close(el.lambda, 576923.07692308, tol);
    close(el.oedometric(), 1346153.8461538, tol);
    close(p.epsilon(), 0.02, 1e-14);
    close(p.alpha(), FRAC_PI_4, 1e-14);
    close(s.c, 0.4058423653, tol);
    close(s.t_scale, 4.928021742e-3, tol);
    close(s.p_scale, 28611.886754, tol);
    close(p.xi(), 13.277408897, tol);
    close(p.kappa(), 0.010627272223, tol);
    close(conv.wall().tau, 3.484637592e-3, tol);
    close(
        conv.check("fluid_inertia").unwrap().value,
        0.01025779006,
        tol,
    );
    close(conv.check("thin_layer").unwrap().value, 0.07071067812, tol);
    let th = conv.threshold().unwrap();
    close(th.u_c, 2.302890, 1e-6);
    close(th.u_c_si, 0.9346101931, tol);
    close(th.delta_c1, 0.6839280285, tol);
    assert!(th.applies);
    close(s.gap, 2e-4, 1e-14);
    close(s.tangential, 2e-3, 1e-14);
    close(s.angle, 0.2, 1e-14);
    close(s.gap_velocity, 0.04058423653, tol);
    close(s.tangential_velocity, 0.4058423653, tol);
    close(s.angular_velocity, 40.58423653, tol);
    // Initial velocities: -0.02 m/s -> Delta' = -0.02 / 0.04058424 = -0.4928022,
    // 1 m/s -> X_G' = 1 / 0.4058424 = 2.464011, 30 rad/s -> Theta' = 30 / 40.58424 = 0.7392033.
    let i = conv.initial().state();
    close(i.delta_dot, -0.4928021742, tol);
    close(i.x_g_dot, 2.464011, 1e-6);
    close(i.theta_dot, 0.7392032613, tol);
    assert_eq!((i.delta, i.x_g, i.theta), (1.0, 0.0, 0.0));
    // Every check passes here except the steady state below Delta_c1:
    // Delta_inf (ssh) = 0.1446580 < Delta_c1 = 0.6839280.
    let warned: Vec<_> = conv
        .checks()
        .iter()
        .filter(|c| c.status == Status::Warn)
        .map(|c| c.name)
        .collect();
    assert_eq!(warned, ["steady_sliding_mass"]);
    close(conv.steady_sliding().unwrap().delta_inf, 0.14465798, 1e-6);
}

/// The velocity scales are the length scales over the time scale: a uniform
/// dimensionless motion, mapped to SI at two times, has the SI velocity that
/// `state_to_si` reports.
#[test]
fn velocity_scales_follow_from_lengths_and_time() {
    let conv = Conversion::new(&steel()).unwrap();
    let v = [0.3, -1.7, 2.9];
    let at = |t: f64| State {
        delta: 1.0 + v[0] * t,
        x_g: v[1] * t,
        theta: v[2] * t,
        delta_dot: v[0],
        x_g_dot: v[1],
        theta_dot: v[2],
    };
    let (a, b) = (
        conv.state_to_si(0.5, &at(0.5)),
        conv.state_to_si(2.0, &at(2.0)),
    );
    let dt = b.t_s - a.t_s;
    close((b.delta_m - a.delta_m) / dt, a.delta_dot_m_per_s, 1e-12);
    close((b.x_g_m - a.x_g_m) / dt, a.x_g_dot_m_per_s, 1e-12);
    close(
        (b.theta_rad - a.theta_rad) / dt,
        a.theta_dot_rad_per_s,
        1e-12,
    );
}

/// xi, c and the time scale against an independent dimensional computation:
/// the rigid-wall lubrication force per unit length on a cylinder approaching a
/// plane at speed V, F = 12 eta V int x^2/h^3 dx = 3 sqrt(2) pi eta V (r/delta)^(3/2)
/// (Reynolds equation with h = delta + x^2/(2r), int u^2/(1+u^2)^3 du = pi/8),
/// and Newton's law m d2delta/dt2 = F - m* g cos(alpha), m = pi r^2 rho, must
/// give the first line of (tdirect) at kappa = 0:
/// Delta'' = -xi Delta' / Delta^(3/2) - cos(alpha).
#[test]
fn xi_matches_dimensional_rigid_wall_drag() {
    let conv = Conversion::new(&steel()).unwrap();
    let ph = conv.physical();
    let (delta, delta_dot) = (1.3 * ph.delta0, -0.03);
    let f = 3.0 * SQRT_2 * PI * ph.eta * (-delta_dot) * (ph.r / delta).powf(1.5);
    let m = PI * ph.r * ph.r * ph.rho;
    let acc_si = (f - PI * ph.r * ph.r * ph.rho_star() * ph.g * ph.alpha.cos()) / m;
    let s = conv.scales();
    let acc = acc_si * s.t_scale * s.t_scale / s.gap;
    let (cap_delta, cap_dot) = (delta / s.gap, delta_dot / s.gap_velocity);
    let p = conv.params();
    let expected = -p.xi() * cap_dot / cap_delta.powf(1.5) - p.alpha().cos();
    close(acc, expected, 1e-12);
}

/// kappa against its definition through Eq. (locel): the wall deflection
/// h_s p / (2 mu + lambda), in units of delta_0, equals kappa P for p = P p_scale.
#[test]
fn kappa_matches_local_elastic_response() {
    for input in [steel(), example("metre-body-threshold.toml")] {
        let conv = Conversion::new(&input).unwrap();
        let ph = conv.physical();
        let m = ph.elasticity.unwrap().oedometric();
        let deflection_per_unit_p = ph.h_s * conv.scales().p_scale / m / ph.delta0;
        close(conv.params().kappa(), deflection_per_unit_p, 1e-12);
    }
}

/// The paper's remark (section IV A): a metre-sized body gives a threshold of
/// about 1 m/s. examples/metre-body-threshold.toml: r = 1 m, rho = 1160,
/// rho_fluid = 1150, alpha = pi/4: u_c = sqrt(15 g r cos(alpha) rho*/rho)
/// = sqrt(15 * 9.81 * 0.7071068 * 10/1160) = 0.9470952 m/s.
#[test]
fn metre_sized_body_threshold_is_about_one_metre_per_second() {
    let conv = Conversion::new(&example("metre-body-threshold.toml")).unwrap();
    assert_eq!(conv.physical().r, 1.0);
    let th = conv.threshold().unwrap();
    assert!(
        th.u_c_si > 0.3 && th.u_c_si < 3.0,
        "u_c = {} m/s",
        th.u_c_si
    );
    close(th.u_c_si, 0.9470952, 1e-7);
    // U_c c = sqrt(15 g r cos(alpha) rho*/rho), an equivalent closed form.
    let ph = conv.physical();
    close(
        th.u_c_si,
        (15.0 * ph.g * ph.r * ph.alpha.cos() * ph.rho_star() / ph.rho).sqrt(),
        1e-12,
    );
    // The paper's argument needs Delta_c1 < 1.
    assert!(th.applies, "Delta_c1 = {}", th.delta_c1);
}

#[test]
fn drained_branch() {
    // examples/foam-drained.toml: tau_p = 0.1 * (1e-4)^2 / (2.5e-11 * 384615.38)
    // = 1.04e-4 s; tau = 0.01 * 0.1 / 0.414676 = 2.41152e-3 s; ratio 23.19 > 10.
    let conv = Conversion::new(&example("foam-drained.toml")).unwrap();
    let w = conv.wall();
    assert_eq!(w.regime, Regime::Drained);
    close(w.tau_p.unwrap(), 1.04e-4, 1e-9);
    close(w.tau, 2.411521e-3, 1e-6);
    close(w.kappa_factor, 0.1, 1e-12);
    close(conv.params().kappa(), 0.1 * w.kappa_elastic, 1e-12);
    assert!(w.warnings.is_empty(), "{:?}", w.warnings);
    assert_eq!(
        conv.check("poro_time_separation").unwrap().status,
        Status::Pass
    );
    close(conv.check("no_flow_in_wall").unwrap().value, 2.5e-3, 1e-9);
}

#[test]
fn undrained_branch() {
    // examples/cartilage-poroelastic.toml: E = 5e5, nu = 0.1: mu = 227272.7,
    // lambda = 5e4 / (1.1 * 0.8) = 56818.18, 2 mu + lambda = 511363.6;
    // tau_p = 1.0 * (5e-4)^2 / (1e-18 * 227272.7) = 1.1e6 s.
    // Factor beta (2 mu + lambda) / phi = 5e-10 * 511363.6 / 0.8 = 3.196023e-4.
    let conv = Conversion::new(&example("cartilage-poroelastic.toml")).unwrap();
    let w = conv.wall();
    assert_eq!(w.regime, Regime::Undrained);
    close(w.tau_p.unwrap(), 1.1e6, 1e-9);
    assert!(w.tau / w.tau_p.unwrap() < 1e-6);
    close(w.kappa_factor, 3.196023e-4, 1e-6);
    close(
        conv.params().kappa(),
        w.kappa_factor * w.kappa_elastic,
        1e-12,
    );
    assert_eq!(conv.regime().name(), "undrained");
}

#[test]
fn ambiguous_regime_warns() {
    // Permeability 10x smaller than the drained foam: tau / tau_p = 2.319,
    // within a factor 10; the nearer limit (drained) is used, with a warning.
    let mut input = example("foam-drained.toml");
    input.permeability = Some(2.5e-12);
    let conv = Conversion::new(&input).unwrap();
    assert_eq!(
        conv.regime(),
        Regime::Ambiguous {
            used: Limit::Drained
        }
    );
    close(
        conv.params().kappa(),
        0.1 * conv.wall().kappa_elastic,
        1e-12,
    );
    let sep = conv.check("poro_time_separation").unwrap();
    assert_eq!(sep.status, Status::Warn);
    close(sep.value, 1.0 / 2.319, 1e-3);
    assert!(
        conv.warnings().iter().any(|w| w.starts_with(
            "poroelastic times within a factor 10 (tau = 2.412e-3 s, tau_p = 1.040e-3 s, \
             tau/tau_p = 2.319e0): neither the drained nor the undrained limit holds; using the \
             nearer (drained) one"
        )),
        "{:?}",
        conv.warnings()
    );
    // Below 1 the nearer limit is undrained.
    input.permeability = Some(2.5e-13);
    let conv = Conversion::new(&input).unwrap();
    assert_eq!(
        conv.regime(),
        Regime::Ambiguous {
            used: Limit::Undrained
        }
    );
    // A forced limit that the times do not support also warns.
    input.permeability = Some(2.5e-11);
    input.poro_regime = Some(PoroChoice::Undrained);
    let conv = Conversion::new(&input).unwrap();
    assert_eq!(conv.regime(), Regime::Undrained);
    assert!(conv
        .warnings()
        .iter()
        .any(|w| w.starts_with("poro_regime = undrained forced, but tau = ")));
}

#[test]
fn undrained_softer_than_elastic_warns() {
    let mut input = example("cartilage-poroelastic.toml");
    input.beta = Some(1e-5); // 1/beta = 100 kPa < mu: violates 1/beta >> mu
    let conv = Conversion::new(&input).unwrap();
    assert!(conv.wall().kappa_factor > 1.0);
    assert_eq!(
        conv.check("matrix_bulk_modulus").unwrap().status,
        Status::Warn
    );
    assert!(conv
        .warnings()
        .iter()
        .any(|w| w.starts_with("undrained factor beta (2 mu + lambda) / phi = 6.392e0 > 1")));
}

#[test]
fn lame_from_young_poisson() {
    let el = Elasticity::from_young_poisson(2.0e6, 0.25).unwrap();
    // mu = 2e6 / 2.5 = 8e5; lambda = 2e6 * 0.25 / (1.25 * 0.5) = 8e5; 2 mu + lambda = 2.4e6.
    close(el.mu, 8e5, 1e-14);
    close(el.lambda, 8e5, 1e-14);
    close(el.oedometric(), 2.4e6, 1e-14);
    close(el.young(), 2.0e6, 1e-14);
    close(el.poisson(), 0.25, 1e-14);
    // Nearly incompressible: 2 mu + lambda grows like 1/(1 - 2 nu).
    let soft = Elasticity::from_young_poisson(1e6, 0.499).unwrap();
    assert!(soft.oedometric() / soft.mu > 300.0);
}

#[test]
fn nearly_incompressible_wall_warns() {
    let mut input = steel();
    input.poisson = Some(0.49);
    let conv = Conversion::new(&input).unwrap();
    let ch = conv.check("compressible_wall").unwrap();
    assert_eq!(ch.status, Status::Warn);
    close(ch.value, 0.49, 1e-12);
}

#[test]
fn rigid_wall_needs_no_elasticity() {
    let mut input = steel();
    input.h_s = Some(0.0);
    input.young = None;
    input.poisson = None;
    let conv = Conversion::new(&input).unwrap();
    assert_eq!(conv.params().kappa(), 0.0);
    assert!(conv.threshold().is_none());
    assert!(conv.steady_sliding().is_none());
    assert!(conv.check("effective_mass").is_none());
}

#[test]
fn thin_layer_min_delta_is_where_the_check_fails() {
    let conv = Conversion::new(&steel()).unwrap();
    let ph = conv.physical();
    let d = conv.thin_layer_min_delta() * ph.delta0;
    close(ph.h_s / (ph.r * d).sqrt(), SMALL, 1e-12);
}

fn err(input: PhysicalInput) -> String {
    Conversion::new(&input).unwrap_err().to_string()
}

#[test]
fn invalid_inputs_are_named() {
    let s = steel;
    assert_eq!(
        err(PhysicalInput {
            r: Some(-0.01),
            ..s()
        }),
        "invalid r = -0.01: allowed range is (0, inf) m"
    );
    assert_eq!(
        err(PhysicalInput { r: None, ..s() }),
        "missing input r: cylinder radius, m"
    );
    assert_eq!(
        err(PhysicalInput {
            mu: Some(1e5),
            ..s()
        }),
        "inconsistent input: both mu (Lamé) and young and poisson (engineering) given: give \
         the wall's elasticity as mu and lambda, or as young and poisson, not both"
    );
    assert_eq!(
        err(PhysicalInput {
            mu: Some(1e5),
            lambda: Some(1e5),
            poisson: None,
            ..s()
        }),
        "inconsistent input: both mu and lambda (Lamé) and young (engineering) given: give \
         the wall's elasticity as mu and lambda, or as young and poisson, not both"
    );
    assert_eq!(
        err(PhysicalInput {
            rho_fluid: Some(8000.0),
            ..s()
        }),
        "inconsistent input: rho_fluid = 8000 kg/m^3 >= rho = 7850 kg/m^3: the cylinder must \
         be heavier than the fluid (buoyant density rho - rho_fluid > 0)"
    );
    assert_eq!(
        err(PhysicalInput {
            rho_fluid: Some(7850.0),
            ..s()
        }),
        "inconsistent input: rho_fluid = 7850 kg/m^3 >= rho = 7850 kg/m^3: the cylinder must \
         be heavier than the fluid (buoyant density rho - rho_fluid > 0)"
    );
    assert_eq!(
        err(PhysicalInput {
            young: None,
            poisson: None,
            ..s()
        }),
        "missing input elasticity: the wall's elastic constants, give mu and lambda, or young \
         and poisson, in Pa (or h_s = 0 for a rigid wall)"
    );
    assert_eq!(
        err(PhysicalInput {
            poisson: Some(0.5),
            ..s()
        }),
        "invalid poisson = 0.5: allowed range is (-1, 0.5): the thin compressible layer model \
         needs a compressible wall"
    );
    assert_eq!(
        err(PhysicalInput {
            poisson: None,
            ..s()
        }),
        "inconsistent input: young given without poisson: the wall's elasticity needs both"
    );
    assert_eq!(
        err(PhysicalInput {
            young: None,
            poisson: None,
            mu: Some(1e5),
            ..s()
        }),
        "inconsistent input: mu given without lambda: the wall's elasticity needs both Lamé \
         coefficients"
    );
    assert_eq!(
        err(PhysicalInput {
            young: None,
            poisson: None,
            mu: Some(1e5),
            lambda: Some(-1e5),
            ..s()
        }),
        "invalid lambda = -100000: allowed range is (-2 mu / 3, inf) Pa (positive bulk modulus)"
    );
    assert_eq!(
        err(PhysicalInput {
            delta0: Some(0.02),
            ..s()
        }),
        "inconsistent input: delta0 = 0.02 m >= r = 0.01 m: the initial gap must be smaller \
         than the radius (epsilon = delta0 / r < 1)"
    );
    assert_eq!(
        err(PhysicalInput {
            alpha: Some(0.5),
            ..s()
        }),
        "inconsistent input: both alpha and alpha_deg given: give the incline angle once"
    );
    assert_eq!(
        err(PhysicalInput {
            alpha_deg: Some(100.0),
            ..s()
        }),
        "invalid alpha_deg = 100: allowed range is [0, 90] degrees"
    );
    assert_eq!(
        err(PhysicalInput {
            eta: Some(f64::NAN),
            ..s()
        }),
        "invalid eta = NaN: allowed range is (0, inf) Pa s"
    );
    assert_eq!(
        err(PhysicalInput {
            g: Some(0.0),
            ..s()
        }),
        "invalid g = 0: allowed range is (0, inf) m/s^2"
    );
    assert_eq!(
        err(PhysicalInput {
            phi: Some(0.5),
            ..s()
        }),
        "inconsistent input: poroelastic wall incomplete: phi given but beta, permeability \
         missing (a poroelastic wall needs phi, beta and permeability)"
    );
    assert_eq!(
        err(PhysicalInput {
            phi: Some(1.5),
            beta: Some(1e-9),
            permeability: Some(1e-15),
            ..s()
        }),
        "invalid phi = 1.5: allowed range is (0, 1)"
    );
    assert_eq!(
        err(PhysicalInput {
            x_dot0_si: Some(f64::INFINITY),
            ..s()
        }),
        "invalid x_dot0_si = inf: allowed range is finite, m/s"
    );
}

#[test]
fn unknown_config_keys_are_rejected() {
    let e = toml::from_str::<PhysicalInput>("radius = 0.01").unwrap_err();
    assert!(e.to_string().contains("unknown field `radius`"), "{e}");
}

/// Log-uniform in [lo, hi].
fn log_range(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

prop_compose! {
    fn physical_input()(
        r in log_range(1e-4, 10.0),
        rho in 100.0..2e4f64,
        fluid_fraction in 0.0..0.99f64,
        eta in log_range(1e-4, 1e3),
        h_s_over_r in log_range(1e-6, 1e-1),
        young in log_range(1e3, 1e10),
        poisson in -0.5..0.49f64,
        eps in log_range(1e-5, 0.5),
        alpha in 0.0..std::f64::consts::FRAC_PI_2,
        v in prop::array::uniform3(-10.0..10.0f64),
        poro in prop::option::of((0.01..0.99f64, log_range(1e-12, 1e-6), log_range(1e-20, 1e-8))),
    ) -> PhysicalInput {
        PhysicalInput {
            r: Some(r),
            rho: Some(rho),
            rho_fluid: Some(rho * fluid_fraction),
            eta: Some(eta),
            h_s: Some(h_s_over_r * r),
            young: Some(young),
            poisson: Some(poisson),
            delta0: Some(eps * r),
            alpha: Some(alpha),
            delta_dot0_si: Some(v[0]),
            x_dot0_si: Some(v[1]),
            theta_dot0_si: Some(v[2]),
            phi: poro.map(|p| p.0),
            beta: poro.map(|p| p.1),
            permeability: poro.map(|p| p.2),
            ..Default::default()
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// SI -> dimensionless -> SI is the identity: for the initial state, and
    /// for any SI state.
    #[test]
    fn si_round_trip(input in physical_input(), si in prop::array::uniform7(-1e3..1e3f64)) {
        let conv = Conversion::new(&input).unwrap();
        let ph = *conv.physical();
        let back = conv.state_to_si(0.0, &conv.initial().state());
        prop_assert_eq!(back.t_s, 0.0);
        prop_assert!(rel(back.delta_m, ph.delta0) < 1e-13);
        prop_assert!((back.x_g_m, back.theta_rad) == (0.0, 0.0));
        for (got, want) in [
            (back.delta_dot_m_per_s, ph.delta_dot0),
            (back.x_g_dot_m_per_s, ph.x_dot0),
            (back.theta_dot_rad_per_s, ph.theta_dot0),
        ] {
            prop_assert!((got - want).abs() <= 1e-13 * want.abs(), "{} vs {}", got, want);
        }
        let state = SiState {
            t_s: si[0], delta_m: si[1], x_g_m: si[2], theta_rad: si[3],
            delta_dot_m_per_s: si[4], x_g_dot_m_per_s: si[5], theta_dot_rad_per_s: si[6],
        };
        let (t, s) = conv.state_from_si(&state);
        let again = conv.state_to_si(t, &s);
        for (a, b) in again.to_array().into_iter().zip(state.to_array()) {
            prop_assert!((a - b).abs() <= 1e-13 * b.abs(), "{} vs {}", a, b);
        }
    }

    /// The dimensionless groups invert back to the SI inputs they came from
    /// (section II solved for delta_0, eta and 2 mu + lambda), and every
    /// reported number is finite.
    #[test]
    fn groups_invert(input in physical_input()) {
        let conv = Conversion::new(&input).unwrap();
        let ph = *conv.physical();
        let p = conv.params();
        let rs = ph.rho_star();
        prop_assert!(rel(p.epsilon() * ph.r, ph.delta0) < 1e-13);
        let eta = p.xi() * ph.r.powf(1.5) * p.epsilon() * (ph.rho * rs * ph.g).sqrt() / (3.0 * SQRT_2);
        prop_assert!(rel(eta, ph.eta) < 1e-12);
        let k_el = conv.wall().kappa_elastic;
        if k_el > 0.0 {
            let m = 2.0 * ph.h_s * ph.eta * (ph.g * rs).sqrt()
                / (ph.r.powf(1.5) * p.epsilon().powf(2.5) * k_el * ph.rho.sqrt());
            prop_assert!(rel(m, ph.elasticity.unwrap().oedometric()) < 1e-12);
        }
        // Fluid inertia against damping: xi Re eps = 6 (rho_fluid / rho) sqrt(eps),
        // independent of size and viscosity (docs/units.md).
        let re_eps = conv.check("fluid_inertia").unwrap().value;
        let want = 6.0 * ph.rho_fluid / ph.rho * p.epsilon().sqrt();
        prop_assert!((p.xi() * re_eps - want).abs() <= 1e-12 * want);
        prop_assert!(all_finite(&conv.summary()), "{:?}", conv.summary());
    }

    /// Drained window identity (docs/units.md):
    /// (tau_p / tau) (k h_s / delta_0^3) = kappa_el (2 mu + lambda) / (sqrt(2) mu) h_s^2 / (r delta_0).
    #[test]
    fn poroelastic_window_identity(input in physical_input()) {
        let conv = Conversion::new(&input).unwrap();
        if let (Some(tau_p), Some(poro)) = (conv.wall().tau_p, conv.physical().poro) {
            let ph = *conv.physical();
            let el = ph.elasticity.unwrap();
            let lhs = tau_p / conv.wall().tau * poro.permeability * ph.h_s / ph.delta0.powi(3);
            let rhs = conv.wall().kappa_elastic * el.oedometric() / (SQRT_2 * el.mu)
                * ph.h_s * ph.h_s / (ph.r * ph.delta0);
            prop_assert!(rel(lhs, rhs) < 1e-10, "{} vs {}", lhs, rhs);
        }
    }
}

#[test]
fn overlay_replaces_alternatives_as_groups() {
    let file = steel(); // young + poisson, alpha_deg
    let flags = PhysicalInput {
        mu: Some(4e5),
        lambda: Some(6e5),
        alpha: Some(0.2),
        r: Some(0.02),
        ..Default::default()
    };
    let m = file.clone().overlay(flags);
    assert_eq!((m.young, m.poisson, m.alpha_deg), (None, None, None));
    assert_eq!(
        (m.mu, m.lambda, m.alpha, m.r),
        (Some(4e5), Some(6e5), Some(0.2), Some(0.02))
    );
    assert_eq!(m.eta, file.eta);
    Conversion::new(&m).unwrap();
    // One key of a pair combines with the file's other key.
    let m = file.clone().overlay(PhysicalInput {
        poisson: Some(0.4),
        ..Default::default()
    });
    assert_eq!((m.young, m.poisson), (Some(1e6), Some(0.4)));
    assert!(PhysicalInput::default().is_empty() && !file.is_empty());
    assert_eq!(file.clone().overlay(PhysicalInput::default()), file);
}

/// docs/units.md: Delta_c1 / Delta_inf scales as
/// kappa^(-4/35) xi^(24/35) eps^(2/5) cos^(2/5)(alpha) / sin^(4/5)(alpha).
#[test]
fn steady_state_below_critical_height_scaling() {
    let ratio = |a: f64, xi: f64, k: f64, e: f64| {
        let p = Params::new(a, xi, k, e).unwrap();
        validity::delta_c1(&p) / crate::closed_form::delta_inf(&p).unwrap()
    };
    let law = |a: f64, xi: f64, k: f64, e: f64| {
        k.powf(-4.0 / 35.0) * xi.powf(24.0 / 35.0) * e.powf(0.4) * a.cos().powf(0.4)
            / a.sin().powf(0.8)
    };
    let base = (FRAC_PI_4, 1.0, 0.1, 0.1);
    // Fig. 7: Delta_inf = 0.524 < Delta_c1 = 0.620 (docs/theory.md section 7).
    close(ratio(base.0, base.1, base.2, base.3), 0.6203 / 0.5241, 1e-3);
    for (a, xi, k, e) in [(0.3, 5.0, 0.02, 0.01), (1.2, 0.1, 0.5, 0.3)] {
        close(
            ratio(a, xi, k, e) / ratio(base.0, base.1, base.2, base.3),
            law(a, xi, k, e) / law(base.0, base.1, base.2, base.3),
            1e-12,
        );
    }
}

/// End to end in SI: the metre-sized example integrated with (tdirect).
/// Bisection (20 halvings of [0.5, 1.5] u_c, done once) put the crash/slide
/// transition at 0.943853 m/s = 0.99658 u_c (u_c = 0.947095 m/s): the paper's
/// estimate (tresh) is within 0.4 % here. Below it the cylinder crashes at
/// Delta_c1 after 0.064 s; above it, it slides to T = 200 (9.7 s).
#[test]
fn metre_sized_body_slides_above_the_si_threshold() {
    use crate::model::Asymptotic;
    use crate::solve::{run, SingularKind, SolveOptions, StopReason};
    let base = example("metre-body-threshold.toml");
    let uc = Conversion::new(&base).unwrap().threshold().unwrap().u_c_si;
    let outcome = |v: f64| {
        let input = PhysicalInput {
            x_dot0_si: Some(v),
            ..base.clone()
        };
        let conv = Conversion::new(&input).unwrap();
        let opts = SolveOptions {
            t_end: 200.0,
            ..SolveOptions::default()
        };
        let r = run(&Asymptotic::new(conv.params()), conv.initial(), &opts).unwrap();
        r.trajectory.stop.reason
    };
    assert!(matches!(
        outcome(0.98 * uc),
        StopReason::Singularity {
            kind: SingularKind::Crash,
            ..
        }
    ));
    assert_eq!(outcome(1.02 * uc), StopReason::EndTime);
}

#[test]
fn vertical_and_horizontal_walls_stay_finite() {
    for deg in [0.0, 90.0] {
        let conv = Conversion::new(&PhysicalInput {
            alpha_deg: Some(deg),
            ..steel()
        })
        .unwrap();
        assert!(all_finite(&conv.summary()), "{deg}: {:?}", conv.summary());
        // No steady sliding on a horizontal or vertical wall (ssv needs 0 < alpha < pi/2).
        assert!(conv.steady_sliding().is_none());
        assert!(conv.check("lubrication_loss").is_none());
    }
    let vertical = Conversion::new(&PhysicalInput {
        alpha_deg: Some(90.0),
        ..steel()
    })
    .unwrap();
    assert_eq!(vertical.params().alpha(), std::f64::consts::FRAC_PI_2);
    assert!(vertical.threshold().unwrap().u_c_si < 1e-7);
}

/// The elastohydrodynamic lift term of (tdirect), kappa xi X_G'^2 / (4 Delta^(7/2))
/// in units of the buoyant weight m* g, is in SI
/// L = (3 sqrt(2) pi / 4) eta^2 V^2 h_s r^(3/2) / ((2 mu + lambda) delta^(7/2))
/// per unit length: the paper's scaling (section II) with its prefactor
/// (docs/units.md). Checked on the steel case at delta = 0.8 delta_0, V = 0.7 m/s.
#[test]
fn lift_in_si() {
    let conv = Conversion::new(&steel()).unwrap();
    let ph = conv.physical();
    let m = ph.elasticity.unwrap().oedometric();
    let (delta, v) = (0.8 * ph.delta0, 0.7);
    let lift_si = 3.0 * SQRT_2 * PI / 4.0 * ph.eta.powi(2) * v * v * ph.h_s * ph.r.powf(1.5)
        / (m * delta.powf(3.5));
    let p = conv.params();
    let (cap_delta, u) = (
        delta / conv.scales().gap,
        v / conv.scales().tangential_velocity,
    );
    let weight = PI * ph.r * ph.r * ph.rho_star() * ph.g;
    let lift = p.kappa() * p.xi() * u * u / (4.0 * cap_delta.powf(3.5)) * weight;
    close(lift_si, lift, 1e-12);
}
