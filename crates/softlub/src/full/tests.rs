//! Correctness tests of the full model against the paper's closed forms
//! (Appendix A, Eq. (3drag)), an independent integration of (tdirect), and
//! grid refinement.

use std::f64::consts::{FRAC_PI_4, PI};

use super::steady::newton_pressure;
use super::thin_film::Film;
use super::*;
use crate::params::{InitialState, Params, State};
use crate::solve::{Output, SolveOptions};

fn grid(n: usize, l: f64) -> GridOptions {
    GridOptions {
        n_grid: n,
        half_width: l,
        core_width: 1.0,
    }
}

/// Reference integration of the paper's Eq. (tdirect) (classical RK4 with
/// the 2x2 tangential mass block solved in closed form); `kappa = 0` gives
/// the rigid equations of Appendix A.
fn tdirect(p: &Params, y0: [f64; 6], t_end: f64, steps: usize) -> [f64; 6] {
    let (k, xi, eps, al) = (p.kappa(), p.xi(), p.epsilon(), p.alpha());
    let f = |y: &[f64; 6]| -> [f64; 6] {
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let w = td - xd;
        let mz = 1.0 - 15.0 / 8.0 * k * xi / d.powf(3.5);
        let fz = -xi * dd / d.powf(1.5)
            - k * xi / 4.0 * (21.0 * dd * dd / d.powf(4.5) - w * w / d.powf(3.5))
            - al.cos();
        let a = k * eps * xi / (12.0 * d.powf(2.5));
        let fx = -2.0 * eps * xi / 3.0 * xd / d.sqrt()
            - k * eps * xi / 6.0 * (19.0 / 4.0 * dd * xd - dd * td) / d.powf(3.5)
            + (eps / 2.0).sqrt() * al.sin();
        let ft = -4.0 * eps * xi / 3.0 * td / d.sqrt()
            - k * eps * xi / 3.0 * (19.0 / 4.0 * dd * td - dd * xd) / d.powf(3.5);
        // (1-a) X'' + a T'' = fx ; 2a X'' + (1-2a) T'' = ft
        let det = (1.0 - a) * (1.0 - 2.0 * a) - 2.0 * a * a;
        let xdd = (fx * (1.0 - 2.0 * a) - a * ft) / det;
        let tdd = ((1.0 - a) * ft - 2.0 * a * fx) / det;
        [dd, xd, td, fz / mz, xdd, tdd]
    };
    let h = t_end / steps as f64;
    let mut y = y0;
    let add = |y: &[f64; 6], k: &[f64; 6], c: f64| -> [f64; 6] {
        std::array::from_fn(|i| y[i] + c * k[i])
    };
    for _ in 0..steps {
        let k1 = f(&y);
        let k2 = f(&add(&y, &k1, h / 2.0));
        let k3 = f(&add(&y, &k2, h / 2.0));
        let k4 = f(&add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    y
}

fn full_end(p: &Params, s: State, t_end: f64, n: usize, ip: InitialPressure) -> FullRun {
    full_end_on(WallLaw::Winkler, p, s, t_end, n, ip)
}

/// [`full_end`] on the wall `wall`.
fn full_end_on(
    wall: WallLaw,
    p: &Params,
    s: State,
    t_end: f64,
    n: usize,
    ip: InitialPressure,
) -> FullRun {
    let opts = SolveOptions {
        t_end,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: n,
        // the domain these tests were written for (the steady solves they
        // compare with use it too), independent of the default
        half_width: 40.0,
        initial_pressure: ip,
        rtol: Some(1e-10),
        atol: Some(1e-12),
        wall,
        ..FullOptions::default()
    };
    run(p, InitialState::new(s).unwrap(), &opts, &fo).unwrap()
}

/// An ODE model from `s` to `t_end` at rtol 1e-12, which must reach it.
fn ode_end(m: &dyn crate::model::Model, s: State, t_end: f64) -> [f64; 6] {
    let opts = SolveOptions {
        t_end,
        rtol: 1e-12,
        atol: 1e-14,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let r = crate::solve::run(m, InitialState::new(s).unwrap(), &opts).unwrap();
    assert_eq!(r.trajectory.stop.reason.name(), "end_time");
    r.trajectory.stop.state.to_array()
}

/// kappa = 0: the rigid values (zeropara), (zerosig) and, with Delta' != 0,
/// (zeroperp), to discretisation accuracy (second order in 1/N, measured).
#[test]
fn rigid_drags_converge_at_second_order() {
    let (delta, xd, td) = (0.8, 2.0, 0.5);
    let exact = Forces::asymptotic(delta, [0.0, xd, td], [0.0; 3], 0.0, 0.1);
    let mut errs = Vec::new();
    for n in [101, 201, 401] {
        let f = steady_forces(delta, xd, td, 0.0, 0.1, &grid(n, 40.0)).unwrap();
        assert!(
            f.full.d_perp.abs() < 1e-12,
            "steady normal drag {}",
            f.full.d_perp
        );
        errs.push((
            (f.full.d_p_par - exact.d_p_par).abs() / exact.d_p_par.abs(),
            (f.full.d_sigma_par - exact.d_sigma_par).abs() / exact.d_sigma_par.abs(),
        ));
    }
    assert!(errs[2].0 < 3e-4 && errs[2].1 < 1e-4, "{errs:?}");
    for w in errs.windows(2) {
        let o1 = (w[0].0 / w[1].0).log2();
        let o2 = (w[0].1 / w[1].1).log2();
        assert!(
            (o1 - 2.0).abs() < 0.25 && (o2 - 2.0).abs() < 0.25,
            "orders {o1} {o2}"
        );
    }
    // normal approach: quasi-static pressure with Delta' = -0.5, (zeroperp)
    let params = Params::new(0.0, 1.0, 0.0, 0.1).unwrap();
    let film = Film::new(Grid::new(&grid(401, 40.0)).unwrap(), &params);
    let n = film.n();
    let mut z = vec![0.0; film.dim()];
    z[n..n + 6].copy_from_slice(&[delta, 0.0, 0.0, -0.5, xd, td]);
    let y = z[n..n + 6].to_vec();
    newton_pressure(&film, &y, &mut z[..n]).unwrap();
    let f = film.forces(&z).unwrap();
    let exact = -1.5 * PI * (-0.5) / delta.powf(1.5);
    assert!(
        (f.d_perp - exact).abs() < 2e-4 * exact,
        "{} vs {exact}",
        f.d_perp
    );
}

/// Steady sliding at small kappa: D_perp / kappa -> 3 pi / 8 (Delta =
/// X_G' = 1, Theta' = 0; Eq. (3drag), Skotheim & Mahadevan), and the
/// tangential drags have no O(kappa) correction: their change from kappa = 0
/// scales like kappa^2 (ratio 4 when kappa halves).
#[test]
fn steady_small_kappa_limit() {
    let g = grid(1601, 40.0);
    let f0 = steady_forces(1.0, 1.0, 0.0, 0.0, 0.1, &g).unwrap();
    let f1 = steady_forces(1.0, 1.0, 0.0, 0.01, 0.1, &g).unwrap();
    let f2 = steady_forces(1.0, 1.0, 0.0, 0.005, 0.1, &g).unwrap();
    let f3 = steady_forces(1.0, 1.0, 0.0, 0.0025, 0.1, &g).unwrap();
    let lift = 3.0 * PI / 8.0;
    // D/kappa = 3pi/8 + c1 kappa + c2 kappa^2: two Richardson steps to kappa = 0
    let e1 = 2.0 * f2.full.d_perp / 0.005 - f1.full.d_perp / 0.01;
    let e2 = 2.0 * f3.full.d_perp / 0.0025 - f2.full.d_perp / 0.005;
    let extrap = e2 - (e1 - e2) / 3.0;
    assert!((extrap - lift).abs() < 1e-4 * lift, "{extrap} vs {lift}");
    assert!((f1.full.d_perp / 0.01 - lift).abs() < 2e-3 * lift);
    for (a, b, c, name) in [
        (
            f0.full.d_sigma_par,
            f1.full.d_sigma_par,
            f2.full.d_sigma_par,
            "sigma",
        ),
        (f0.full.d_p_par, f1.full.d_p_par, f2.full.d_p_par, "p_par"),
    ] {
        let ratio = (b - a) / (c - a);
        assert!((ratio - 4.0).abs() < 0.2, "{name}: ratio {ratio}");
        // and the O(kappa^2) change is small: no O(kappa) term
        assert!((b - a).abs() < 0.05 * 0.01, "{name}: change {}", b - a);
    }
}

/// Widening the domain does not change the drags (the far-field tails are
/// added analytically): L = 20 and L = 80 agree to 5e-5 at N = 1601.
#[test]
fn drags_independent_of_domain_width() {
    let a = steady_forces(0.9, 1.5, 0.3, 0.02, 0.1, &grid(1601, 20.0)).unwrap();
    let b = steady_forces(0.9, 1.5, 0.3, 0.02, 0.1, &grid(1601, 80.0)).unwrap();
    for (x, y) in [
        (a.full.d_perp, b.full.d_perp),
        (a.full.d_p_par, b.full.d_p_par),
        (a.full.d_sigma_par, b.full.d_sigma_par),
    ] {
        assert!((x - y).abs() < 5e-5 * y.abs().max(0.01), "{x} vs {y}");
    }
}

/// kappa = 0 (the index-1 DAE) reproduces the rigid equations of Appendix A
/// (integrated independently), Fig. 4's dashed line.
#[test]
fn rigid_dynamics_match_appendix_a() {
    let case = crate::Preset::Fig4Rigid.case();
    let s = State {
        x_g_dot: 1.0,
        theta_dot: 0.5,
        ..case.initial.state()
    };
    let r = full_end(&case.params, s, 2.0, 401, InitialPressure::Zero);
    let y = r.trajectory.stop.state.to_array();
    let e = tdirect(&case.params, s.to_array(), 2.0, 4000);
    for i in [0, 3, 4, 5] {
        assert!(
            (y[i] - e[i]).abs() < 2e-4 * (e[i].abs() + 0.01),
            "{i}: {} vs {}",
            y[i],
            e[i]
        );
    }
}

/// For small kappa, starting from the quasi-static pressure, the full model
/// and (tdirect) agree to O(kappa^2): the difference of their kappa-induced
/// changes falls by about 4 when kappa halves. (Subtracting the kappa = 0
/// runs of each model removes the spatial discretisation error.)
#[test]
fn dynamics_agree_with_tdirect_to_second_order() {
    let s = State {
        delta: 1.0,
        x_g_dot: 1.0,
        theta_dot: 0.5,
        ..State::default()
    };
    let t_end = 1.0;
    let p0 = Params::new(FRAC_PI_4, 1.0, 0.0, 0.1).unwrap();
    let full0 = full_end(&p0, s, t_end, 201, InitialPressure::QuasiStatic)
        .trajectory
        .stop
        .state
        .to_array();
    let rig = tdirect(&p0, s.to_array(), t_end, 2000);
    // per component: the normal block (Delta, Delta') and the tangential one
    // (X_G', Theta'), whose O(kappa) terms carry a factor eps and are much smaller
    let mut errs = [[0.0; 6]; 2];
    let mut changes = [[0.0; 6]; 2];
    for (j, kappa) in [0.01, 0.005].into_iter().enumerate() {
        let p = p0.with_kappa(kappa).unwrap();
        let fk = full_end(&p, s, t_end, 201, InitialPressure::QuasiStatic)
            .trajectory
            .stop
            .state
            .to_array();
        let ak = tdirect(&p, s.to_array(), t_end, 2000);
        for i in [0, 3, 4, 5] {
            errs[j][i] = ((fk[i] - full0[i]) - (ak[i] - rig[i])).abs();
            changes[j][i] = (ak[i] - rig[i]).abs();
        }
    }
    for i in [0, 3, 4, 5] {
        let ratio = errs[0][i] / errs[1][i];
        eprintln!(
            "tdirect comparison, component {i}: O(kappa) change {:.3e}, errors {:.3e} {:.3e}, ratio {ratio:.3}",
            changes[0][i], errs[0][i], errs[1][i]
        );
        // the O(kappa) effect itself is resolved: much larger than the error
        assert!(errs[0][i] < 0.15 * changes[0][i], "component {i}");
        assert!(
            (ratio - 4.0).abs() < 0.8,
            "component {i}: error ratio {ratio}"
        );
    }
}

/// The same on the thin incompressible layer: the full model with
/// `wall = incompressible` and the asymptotic model on that wall
/// ([`crate::geometry::CYLINDER_INCOMPRESSIBLE`], docs/wall-laws.md) agree to
/// O(kappa^2), for a cylinder sliding without spin. The layer's O(kappa)
/// terms are larger than Winkler's (its lift at `Delta = 1` is 7.5 times
/// larger) and so are its O(kappa^2) ones: at kappa = 1e-3 the difference is
/// 11 % of the O(kappa) change in `Delta` and 14 % in `Delta'` (ratios 3.7,
/// 3.7, 4.0, 4.5 for `Delta`, `Delta'`, `X_G'`, `Theta'`). The grid is finer
/// than Winkler's test: the discrete `P_XX` leaves an O(kappa / N^2) error
/// that at N = 201 lowers the ratios to 3.3-4.0.
#[test]
fn incompressible_dynamics_agree_with_its_asymptotic_model_to_second_order() {
    use crate::model::Asymptotic;
    let s = State {
        delta: 1.0,
        x_g_dot: 1.0,
        ..State::default()
    };
    let t_end = 1.0;
    let full = |p: &Params| {
        full_end_on(
            WallLaw::Incompressible,
            p,
            s,
            t_end,
            401,
            InitialPressure::QuasiStatic,
        )
        .trajectory
        .stop
        .state
        .to_array()
    };
    let asymptotic = |p: &Params| {
        ode_end(
            &Asymptotic::on(*p, &crate::geometry::CYLINDER_INCOMPRESSIBLE),
            s,
            t_end,
        )
    };
    let p0 = Params::new(FRAC_PI_4, 1.0, 0.0, 0.1).unwrap();
    let (full0, rig) = (full(&p0), asymptotic(&p0));
    let mut errs = [[0.0; 6]; 2];
    let mut changes = [[0.0; 6]; 2];
    for (j, kappa) in [0.001, 0.0005].into_iter().enumerate() {
        let p = p0.with_kappa(kappa).unwrap();
        let (fk, ak) = (full(&p), asymptotic(&p));
        for i in [0, 3, 4, 5] {
            errs[j][i] = ((fk[i] - full0[i]) - (ak[i] - rig[i])).abs();
            changes[j][i] = (ak[i] - rig[i]).abs();
        }
    }
    for i in [0, 3, 4, 5] {
        let ratio = errs[0][i] / errs[1][i];
        eprintln!(
            "incompressible comparison, component {i}: O(kappa) change {:.3e}, errors {:.3e} {:.3e}, ratio {ratio:.3}",
            changes[0][i], errs[0][i], errs[1][i]
        );
        assert!(errs[0][i] < 0.15 * changes[0][i], "component {i}");
        assert!(
            (ratio - 4.0).abs() < 0.8,
            "component {i}: error ratio {ratio}"
        );
    }
}

/// On a Kelvin–Voigt wall: the full model against the small-`tau`
/// asymptotic model ([`crate::model::KelvinVoigtAsymptotic`]).
///
/// The full model starts with the wall's static deflection `kappa P0`,
/// not on the lagged slow manifold `kappa (P0 - tau P0_T)` the asymptotic
/// model describes; the deflection relaxes to it in a time `tau`, and that
/// initial layer shifts the trajectory at O(kappa tau). The comparison
/// therefore starts the asymptotic models from the full model's state at
/// `T1 = 0.5` (twelve relaxation times and more) and compares at `T2 = 1.5`.
/// There, the change the lag makes over `[T1, T2]` (Kelvin–Voigt minus
/// Winkler asymptotic, from the same state) is O(kappa tau); the models'
/// difference, less the same difference on the Winkler wall, is
/// O(kappa^2 tau, kappa tau^2). Halving kappa and tau together three
/// times (from 0.01, 0.04) divides the change by 4 each time, and the
/// difference's share of it falls from 50 % to 31 % to 18 % for `Delta` and
/// `Delta'`, from 17 % to 3 % for `X_G'`, from 43 % to 16 % for `Theta'`:
/// it is of higher order, with large coefficients (the lag acts through
/// `tau Delta' / Delta` and `tau X_G' / sqrt(Delta)`).
#[test]
fn kelvin_voigt_lag_agrees_with_its_asymptotic_model() {
    use crate::model::{Asymptotic, KelvinVoigtAsymptotic, Model};
    let s = State {
        delta: 1.0,
        x_g_dot: 1.0,
        theta_dot: 0.5,
        ..State::default()
    };
    let (t1, t2) = (0.5, 1.5);
    let full = |p: &Params, wall: WallLaw, t_end: f64| {
        full_end_on(wall, p, s, t_end, 201, InitialPressure::QuasiStatic)
            .trajectory
            .stop
            .state
    };
    let ode = |m: &dyn Model, from: State| ode_end(m, from, t2 - t1);
    let p0 = Params::new(FRAC_PI_4, 1.0, 0.0, 0.1).unwrap();
    let mut errs = [[0.0; 6]; 3];
    let mut changes = [[0.0; 6]; 3];
    for (j, (kappa, tau)) in [(0.01, 0.04), (0.005, 0.02), (0.0025, 0.01)]
        .into_iter()
        .enumerate()
    {
        let p = p0.with_kappa(kappa).unwrap();
        let (kv, w) = (WallLaw::KelvinVoigt { tau }, WallLaw::Winkler);
        let (kv_model, w_model) = (KelvinVoigtAsymptotic::new(p, tau), Asymptotic::new(p));
        let (kv1, w1) = (full(&p, kv, t1), full(&p, w, t1));
        let (kv2, w2) = (full(&p, kv, t2).to_array(), full(&p, w, t2).to_array());
        let (akv, aw) = (ode(&kv_model, kv1), ode(&w_model, w1));
        let aw_kv = ode(&w_model, kv1);
        for i in [0, 3, 4, 5] {
            errs[j][i] = ((kv2[i] - akv[i]) - (w2[i] - aw[i])).abs();
            changes[j][i] = (akv[i] - aw_kv[i]).abs();
        }
    }
    for i in [0, 3, 4, 5] {
        let rel: Vec<f64> = (0..3).map(|j| errs[j][i] / changes[j][i]).collect();
        eprintln!(
            "Kelvin-Voigt lag, component {i}: changes {:.3e} {:.3e} {:.3e}, relative differences {:.3} {:.3} {:.3}",
            changes[0][i], changes[1][i], changes[2][i], rel[0], rel[1], rel[2]
        );
        // the lag's effect is first order in kappa tau
        for j in 0..2 {
            let rc = changes[j][i] / changes[j + 1][i];
            assert!((rc - 4.0).abs() < 0.9, "component {i}: change ratio {rc}");
        }
        // and the models' difference is of higher order: its share of the
        // effect falls at each halving
        assert!(
            rel[1] < 0.8 * rel[0] && rel[2] < 0.8 * rel[1],
            "component {i}: {rel:?}"
        );
        assert!(rel[2] < 0.25, "component {i}: {rel:?}");
    }
}

/// A short Fig. 2 trajectory converges at second order under grid refinement.
#[test]
fn fig2_trajectory_converges_at_second_order() {
    let case = crate::Preset::Fig2.case();
    let s = case.initial.state();
    let d: Vec<[f64; 6]> = [101, 201, 401]
        .iter()
        .map(|&n| {
            full_end(&case.params, s, 1.0, n, InitialPressure::Zero)
                .trajectory
                .stop
                .state
                .to_array()
        })
        .collect();
    for i in [0, 3, 4] {
        let order = ((d[1][i] - d[0][i]) / (d[2][i] - d[1][i])).abs().log2();
        assert!((order - 2.0).abs() < 0.35, "component {i}: order {order}");
    }
}

/// The fluid volume in the domain changes only by the boundary fluxes.
#[test]
fn fluid_volume_is_conserved() {
    let case = crate::Preset::Fig2.case();
    let r = full_end(
        &case.params,
        case.initial.state(),
        5.0,
        201,
        InitialPressure::Zero,
    );
    assert!(r.mass_defect < 1e-11, "mass defect {}", r.mass_defect);
    assert_eq!(r.trajectory.stop.reason.name(), "end_time");
}

/// Snapshots are written as CSV (t,s,p,h) and H = Delta + s^2 + kappa P.
#[test]
fn snapshots_are_consistent_and_written() {
    let case = crate::Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 0.5,
        output: Output::Uniform(3),
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: 51,
        // 0.1 + 0.2 != 0.3 in floating point: must still be one output time
        snapshot_times: vec![0.0, 0.1 + 0.2, 0.5],
        ..FullOptions::default()
    };
    let opts = SolveOptions {
        output: Output::Times(vec![0.0, 0.3, 0.5]),
        ..opts
    };
    let r = run(&case.params, case.initial, &opts, &fo).unwrap();
    assert_eq!(r.snapshots.len(), 3);
    assert_eq!(r.trajectory.samples.len(), 3);
    assert!(r.trajectory.stats.steps < 200, "{:?}", r.trajectory.stats);
    let sn = &r.snapshots[1];
    assert!((sn.t - 0.3).abs() < 1e-15);
    for i in 0..sn.s.len() {
        let expect = r.trajectory.samples[1].state.delta + sn.s[i] * sn.s[i] + 0.1 * sn.p[i];
        assert!((sn.h[i] - expect).abs() < 1e-12);
    }
    assert!(sn.p.iter().all(|p| p.is_finite()));
    let dir = std::env::temp_dir().join(format!("softlub-full-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("snap.csv");
    write_snapshots_csv(&path, &r.snapshots).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t,s,p,h\n"));
    assert_eq!(text.lines().count(), 1 + 3 * 51);
    std::fs::remove_dir_all(&dir).unwrap();
    let e = FullOptions {
        snapshot_times: vec![1.0],
        ..FullOptions::default()
    }
    .validate(0.5)
    .unwrap_err();
    assert!(e.to_string().contains("snapshot time"), "{e}");
}

/// Issue 6, Fig. 4: without the expansion there is no enhanced-sedimentation
/// singularity. The full model passes the asymptotic singular height
/// Delta_c1 = (15 kappa xi / 8)^(2/7) = 0.620 smoothly and runs to T = 2;
/// `Delta` falls below the rigid-wall value (the wall is indented) but the
/// actual minimum gap stays above the rigid-wall gap.
#[test]
fn issue6_fig4_has_no_singularity_in_the_full_model() {
    let case = crate::Preset::Fig4.case();
    let opts = SolveOptions {
        t_end: case.t_end,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: 201,
        snapshot_times: vec![case.t_end],
        ..FullOptions::default()
    };
    let r = run(&case.params, case.initial, &opts, &fo).unwrap();
    assert_eq!(r.trajectory.stop.reason.name(), "end_time");
    assert!(r.breakdown.is_none());
    let d_c1 = (15.0 * 0.1 * 1.0 / 8.0f64).powf(2.0 / 7.0);
    let rigid = tdirect(
        &crate::Preset::Fig4Rigid.case().params,
        case.initial.state().to_array(),
        2.0,
        4000,
    );
    let delta = r.trajectory.stop.state.delta;
    assert!(
        delta < d_c1 && delta < rigid[0],
        "Delta(2) = {delta}, rigid {}",
        rigid[0]
    );
    let hmin = r.snapshots[0]
        .h
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    assert!(
        hmin > rigid[0],
        "min H(2) = {hmin} vs rigid gap {}",
        rigid[0]
    );
}

/// The terminal sliding state of Fig. 7 in the full dynamics is a steady
/// solution of the (independent) steady solver: the steady drags at that
/// state balance gravity, `(2 xi/(3 pi)) D_perp = cos(alpha)`,
/// `D_p_par + D_sigma_par = -(3 pi/(2 xi)) sin(alpha)`, `D_sigma_par = 0`.
#[test]
fn fig7_terminal_state_is_a_steady_solution() {
    let case = crate::Preset::Fig7.case();
    let r = full_end(
        &case.params,
        case.initial.state(),
        case.t_end,
        201,
        InitialPressure::Zero,
    );
    let s = r.trajectory.stop.state;
    assert!(
        s.delta_dot.abs() < 1e-6,
        "not steady: Delta' = {}",
        s.delta_dot
    );
    let f = steady_forces(s.delta, s.x_g_dot, s.theta_dot, 0.1, 0.1, &grid(201, 40.0)).unwrap();
    let (xi, al) = (case.params.xi(), case.params.alpha());
    let fz = 2.0 * xi / (3.0 * PI) * f.full.d_perp;
    assert!((fz - al.cos()).abs() < 1e-5, "{fz} vs {}", al.cos());
    let fx = f.full.d_p_par + f.full.d_sigma_par;
    assert!((fx + 1.5 * PI / xi * al.sin()).abs() < 1e-4, "{fx}");
    assert!(f.full.d_sigma_par.abs() < 1e-5, "{}", f.full.d_sigma_par);
    // and it is not the paper's Delta_inf = 0.524 (Eq. (ssh)): the full model slides lower
    assert!((s.delta - 0.2433).abs() < 2e-3, "Delta_inf = {}", s.delta);
}

/// docs/theory.md §10: the far-field treatment matters. With `P(+-L) = 0`
/// instead of the rigid asymptotics, and without the analytic tails, the
/// tangential drag at L = 40 is off by about 1-3 %; with both it is exact to
/// discretisation accuracy.
#[test]
fn far_field_treatment_matters_at_l40() {
    let (delta, xd, td) = (1.0, 1.0, 0.0);
    let params = Params::new(0.0, 1.0, 0.0, 0.1).unwrap();
    let film = Film::new(Grid::new(&grid(1601, 40.0)).unwrap(), &params);
    let n = film.n();
    let y = [delta, 0.0, 0.0, 0.0, xd, td];
    // solve the (linear, kappa = 0) pressure equation with P(+-L) = 0
    let mut full = vec![0.0; n + 2];
    let mut r = vec![0.0; n];
    let (mut lo, mut di, mut up) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    film.residual(&full, &y, &mut r, (&mut lo, &mut di, &mut up))
        .unwrap();
    let mut x: Vec<f64> = r.iter().map(|v| -v).collect();
    let mut cp = vec![0.0; n];
    let mut piv = vec![0.0; n];
    for i in 0..n {
        piv[i] = if i == 0 {
            di[0]
        } else {
            di[i] - lo[i] * cp[i - 1]
        };
        cp[i] = up[i] / piv[i];
    }
    x[0] /= piv[0];
    for i in 1..n {
        x[i] = (x[i] - lo[i] * x[i - 1]) / piv[i];
    }
    for i in (0..n - 1).rev() {
        x[i] -= cp[i] * x[i + 1];
    }
    full[1..n + 1].copy_from_slice(&x);
    let sp_dirichlet0: f64 = (0..n + 2)
        .map(|i| film.grid.w[i] * film.grid.s[i] * full[i])
        .sum();
    let exact_sp = -(td - xd) * PI / delta.sqrt(); // from (zeropara)
    let good = steady_forces(delta, xd, td, 0.0, 0.1, &grid(1601, 40.0)).unwrap();
    let good_sp = good.full.d_p_par / -(0.2f64).sqrt();
    let rel_good = (good_sp - exact_sp).abs() / exact_sp.abs();
    let rel_zero_bc_no_tail = (sp_dirichlet0 - exact_sp).abs() / exact_sp.abs();
    let tail = super::forces::tails(40.0, delta, 0.0, xd, td).sp;
    let rel_zero_bc = (sp_dirichlet0 + tail - exact_sp).abs() / exact_sp.abs();
    eprintln!(
        "int s P ds: exact {exact_sp}, full treatment {good_sp} ({rel_good:.1e}), \
         P(L)=0 with tails ({rel_zero_bc:.2e}), P(L)=0 without tails ({rel_zero_bc_no_tail:.2e})"
    );
    assert!(rel_good < 2e-5);
    assert!(rel_zero_bc > 0.005 && rel_zero_bc < 0.03, "{rel_zero_bc}");
    assert!(
        rel_zero_bc_no_tail > 0.03 && rel_zero_bc_no_tail < 0.1,
        "{rel_zero_bc_no_tail}"
    );
}

/// The Rodas4/arrowhead integrator agrees with an independent explicit
/// integrator (the crate's DOP853) on the same semi-discrete system
/// `z' = M^{-1} F(z)` (small grid and domain so that the explicit method
/// copes with the stiffness).
#[test]
fn rodas_matches_dop853_on_the_semi_discrete_system() {
    use crate::solve::dop853::Dop853;
    const DIM: usize = 29 + 7;
    let case = crate::Preset::Fig2.case();
    let fo = FullOptions {
        n_grid: 31,
        half_width: 5.0,
        rtol: Some(1e-11),
        atol: Some(1e-13),
        ..FullOptions::default()
    };
    let opts = SolveOptions {
        t_end: 0.5,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let r = run(&case.params, case.initial, &opts, &fo).unwrap();
    let film = Film::new(Grid::new(&fo.grid()).unwrap(), &case.params);
    assert_eq!(film.dim(), DIM);
    let mass = film.mass();
    let mut pb = Vec::new();
    let mut rhs = |_t: f64, z: &[f64; DIM], dz: &mut [f64; DIM]| -> bool {
        let ok = film.rhs(z, dz, &mut pb);
        for i in 0..DIM {
            dz[i] /= mass[i];
        }
        ok
    };
    let mut z0 = [0.0; DIM];
    z0[29..35].copy_from_slice(&case.initial.state().to_array());
    let mut d = Dop853::new(&mut rhs, 0.0, z0, 1e-12, 1e-14).unwrap();
    while d.t() < 0.5 {
        d.step(&mut rhs, 0.5, f64::INFINITY).unwrap();
    }
    let a = r.trajectory.stop.state.to_array();
    for i in [0, 3, 4, 5] {
        assert!(
            (a[i] - d.y()[29 + i]).abs() < 1e-8,
            "{i}: {} vs {}",
            a[i],
            d.y()[29 + i]
        );
    }
}

/// Events are located on the event surface: contact at `min H = floor`
/// (rigid wall, heavy cylinder) and lubrication lost at `Delta = 1/eps`
/// (fast slider thrown off by the elastohydrodynamic lift).
#[test]
fn events_are_located() {
    let opts = SolveOptions {
        t_end: 20.0,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        n_grid: 201,
        snapshot_times: vec![],
        ..FullOptions::default()
    };
    let heavy = Params::new(0.0, 0.01, 0.0, 0.1).unwrap();
    let r = run(&heavy, InitialState::default(), &opts, &fo).unwrap();
    let st = r.trajectory.stop;
    assert_eq!(st.reason.name(), "contact");
    // kappa = 0: min H = Delta
    assert!((st.state.delta - 1e-3).abs() < 1e-10, "{}", st.state.delta);
    assert!(st.t > 1.0 && st.t < 2.0, "{}", st.t);
    // a gap of 1e-3 has a contact width of 0.03, below 5 spacings of this grid
    assert!(r
        .trajectory
        .warnings
        .iter()
        .any(|w| w.code == "under_resolved"));

    let fast = Params::new(0.0, 10.0, 0.1, 0.1).unwrap();
    let s = State {
        delta: 1.0,
        x_g_dot: 100.0,
        ..State::default()
    };
    let r = run(&fast, InitialState::new(s).unwrap(), &opts, &fo).unwrap();
    let st = r.trajectory.stop;
    assert_eq!(st.reason.name(), "lubrication_lost");
    assert!((st.state.delta - 10.0).abs() < 1e-8, "{}", st.state.delta);
    assert_eq!(r.trajectory.samples.last().unwrap().t, st.t);
    assert!(r
        .trajectory
        .warnings
        .iter()
        .any(|w| w.code == "large_deflection"));
}

/// docs/theory.md §10: starting from an undeformed wall (`P = 0`) instead of the
/// quasi-static pressure adds an O(kappa) initial layer (the pressure builds up
/// over a time O(kappa), and the missing drag impulse is O(kappa)): the
/// difference between the two starts halves when kappa halves.
#[test]
fn zero_initial_pressure_adds_an_order_kappa_layer() {
    let s = State {
        delta: 1.0,
        x_g_dot: 1.0,
        theta_dot: 0.5,
        delta_dot: -0.3,
        ..State::default()
    };
    let p0 = Params::new(FRAC_PI_4, 1.0, 0.0, 0.1).unwrap();
    let mut diffs = Vec::new();
    for kappa in [0.01, 0.005] {
        let p = p0.with_kappa(kappa).unwrap();
        let a = full_end(&p, s, 1.0, 201, InitialPressure::Zero)
            .trajectory
            .stop
            .state;
        let b = full_end(&p, s, 1.0, 201, InitialPressure::QuasiStatic)
            .trajectory
            .stop
            .state;
        diffs.push([(a.delta - b.delta).abs(), (a.theta_dot - b.theta_dot).abs()]);
    }
    for i in 0..2 {
        let ratio = diffs[0][i] / diffs[1][i];
        eprintln!(
            "zero vs quasi-static start, component {i}: {:.3e} {:.3e}, ratio {ratio:.3}",
            diffs[0][i], diffs[1][i]
        );
        assert!((ratio - 2.0).abs() < 0.2, "ratio {ratio}");
    }
}

/// Exact similarity of the steady problem (and of its discretisation): with
/// `Theta' = 0` the pressure is `P = W p(s; kappa W)` with `W = -X_G'`, so
/// the drags at `(U, kappa)` are `U / U'` times those at `(U', kappa U / U')`.
/// Checks the kappa-dependence of the nonlinear solve far from the
/// perturbative regime (deflection ratio 6).
#[test]
fn steady_similarity_in_kappa_times_speed() {
    let g = grid(401, 40.0);
    let a = steady_forces(0.7, 1000.0, 0.0, 0.1, 0.1, &g).unwrap();
    let b = steady_forces(0.7, 10.0, 0.0, 10.0, 0.1, &g).unwrap();
    assert!(a.deflection_ratio > 1.0);
    for (x, y) in [
        (a.full.d_perp, b.full.d_perp),
        (a.full.d_p_par, b.full.d_p_par),
        (a.full.d_sigma_par, b.full.d_sigma_par),
    ] {
        assert!((x - 100.0 * y).abs() < 1e-9 * x.abs(), "{x} vs 100 x {y}");
    }
    // rolling without sliding (W = 0): no pressure, pure Couette shear (zerosig)
    let c = steady_forces(0.7, 3.0, 3.0, 0.5, 0.1, &g).unwrap();
    assert_eq!(c.full.d_perp, 0.0);
    let exact = -PI * (0.2f64).sqrt() * 3.0 / 0.7f64.sqrt();
    assert!((c.full.d_sigma_par - exact).abs() < 1e-4 * exact.abs());
}

/// Widening the domain at the same centre spacing (N - 1 proportional to
/// asinh(L)) changes a Fig. 2 trajectory by far less than halving the
/// spacing does: the far-field treatment makes L = 40 wide enough.
#[test]
fn fig2_trajectory_independent_of_domain_width() {
    let case = crate::Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 1.0,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    let end = |n: usize, l: f64| {
        let fo = FullOptions {
            n_grid: n,
            half_width: l,
            rtol: Some(1e-10),
            atol: Some(1e-12),
            ..FullOptions::default()
        };
        run(&case.params, case.initial, &opts, &fo)
            .unwrap()
            .trajectory
            .stop
            .state
    };
    let (a, b, fine) = (end(201, 40.0), end(233, 80.0), end(401, 40.0));
    for (x, y, z, name) in [
        (a.delta, b.delta, fine.delta, "Delta"),
        (a.delta_dot, b.delta_dot, fine.delta_dot, "Delta'"),
        (a.x_g_dot, b.x_g_dot, fine.x_g_dot, "X_G'"),
    ] {
        assert!(
            (x - y).abs() < 0.1 * (x - z).abs(),
            "{name}: L change {}, N change {}",
            x - y,
            x - z
        );
    }
}

/// Invalid options are rejected with the field named.
#[test]
fn invalid_options_name_the_field() {
    let cases: Vec<(FullOptions, &str)> = vec![
        (
            FullOptions {
                n_grid: 5,
                ..FullOptions::default()
            },
            "n_grid",
        ),
        (
            FullOptions {
                half_width: 1.0,
                ..FullOptions::default()
            },
            "half_width",
        ),
        (
            FullOptions {
                core_width: 0.0,
                ..FullOptions::default()
            },
            "core_width",
        ),
        (
            FullOptions {
                contact_gap: 0.0,
                ..FullOptions::default()
            },
            "contact_gap",
        ),
        (
            FullOptions {
                rtol: Some(1.0),
                ..FullOptions::default()
            },
            "rtol",
        ),
        (
            FullOptions {
                atol: Some(-1.0),
                ..FullOptions::default()
            },
            "atol",
        ),
        (
            FullOptions {
                snapshot_times: vec![2.0, 1.0],
                ..FullOptions::default()
            },
            "snapshot time",
        ),
    ];
    let case = crate::Preset::Fig2.case();
    let opts = SolveOptions {
        t_end: 5.0,
        ..SolveOptions::default()
    };
    for (fo, field) in cases {
        let e = run(&case.params, case.initial, &opts, &fo).unwrap_err();
        assert!(
            e.to_string().starts_with(&format!("invalid {field} = ")),
            "{e}"
        );
    }
    let e = steady_forces(1.0, f64::NAN, 0.0, 0.1, 0.1, &GridOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("invalid x_dot = "), "{e}");
    let e = steady_forces(1.0, 1.0, 0.0, -0.1, 0.1, &GridOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("invalid kappa = "), "{e}");
}

/// The terminal sliding state: at small kappa it tends to Eqs. (ssh), (ssv);
/// at Fig. 7's kappa = 0.1 it is the end state of the full dynamics.
#[test]
fn terminal_sliding_state() {
    let g = grid(401, 40.0);
    let fig7 = crate::Preset::Fig7.case().params;
    let mut rel = Vec::new();
    for k in [1e-4, 1e-3] {
        let t = terminal_sliding(&fig7.with_kappa(k).unwrap(), &g).unwrap();
        eprintln!("kappa {k}: {t:?}");
        rel.push((t.delta / t.asymptotic_delta - 1.0).abs());
        assert!((t.x_dot / t.asymptotic_x_dot - 1.0).abs() < 0.05, "{t:?}");
    }
    assert!(rel[0] < 0.05 && rel[0] < rel[1], "{rel:?}");
    let t = terminal_sliding(&fig7, &g).unwrap();
    eprintln!("kappa 0.1: {t:?}");
    assert!((t.delta - 0.2433).abs() < 1e-3, "{t:?}");
    assert!((t.x_dot - 1.6432).abs() < 1e-3, "{t:?}");
    assert!((t.theta_dot + 0.0810).abs() < 1e-3, "{t:?}");
}

/// Samples are interpolated (cubic Hermite) between steps when kappa > 0;
/// they agree with runs that stop exactly at those times.
#[test]
fn interpolated_samples_match_exact_stops() {
    let case = crate::Preset::Fig2.case();
    let fo = FullOptions {
        n_grid: 101,
        rtol: Some(1e-9),
        atol: Some(1e-11),
        ..FullOptions::default()
    };
    let opts = SolveOptions {
        t_end: 3.0,
        output: Output::Uniform(31),
        ..SolveOptions::default()
    };
    let r = run(&case.params, case.initial, &opts, &fo).unwrap();
    assert_eq!(r.trajectory.samples.len(), 31);
    for k in [3usize, 17, 29] {
        let sample = &r.trajectory.samples[k];
        let exact = run(
            &case.params,
            case.initial,
            &SolveOptions {
                t_end: sample.t,
                output: Output::EndsOnly,
                ..SolveOptions::default()
            },
            &fo,
        )
        .unwrap()
        .trajectory
        .stop;
        let (a, b) = (sample.state.to_array(), exact.state.to_array());
        for i in 0..6 {
            assert!(
                (a[i] - b[i]).abs() < 1e-6 * (1.0 + b[i].abs()),
                "T = {}, {i}: {} vs {}",
                sample.t,
                a[i],
                b[i]
            );
        }
    }
}

/// A quasi-static start whose suction lifts the wall into the cylinder
/// (min H <= 0 at T = 0) is rejected with the field named.
#[test]
fn impossible_initial_pressure_is_rejected() {
    let p = Params::new(0.0, 1.0, 1.0, 0.1).unwrap();
    let s = State {
        delta: 1.0,
        x_g_dot: 10.0,
        ..State::default()
    };
    let opts = SolveOptions {
        t_end: 1.0,
        ..SolveOptions::default()
    };
    let fo = FullOptions {
        initial_pressure: InitialPressure::QuasiStatic,
        ..FullOptions::default()
    };
    let e = run(&p, InitialState::new(s).unwrap(), &opts, &fo).unwrap_err();
    assert!(
        e.to_string().starts_with("invalid initial_pressure = -"),
        "{e}"
    );
    // the undeformed start is fine
    let fo = FullOptions::default();
    assert!(run(&p, InitialState::new(s).unwrap(), &opts, &fo).is_ok());
}

/// The first steps of a run are not resolved from zero: the field's
/// tolerance has a floor (the rigid pressure of the initial velocities, or of
/// the terminal velocities for a start from rest), and `Q`, which starts at
/// zero, is not in the error norm. Fig. 5 (an undeformed start, sliding) and
/// Fig. 4 (a start from rest) to T = 0.1 at the defaults agree with rtol-1e-10
/// runs on the same grid to 1e-7 (measured: 1.8e-8, 1.6e-8), in at most
/// 25 and 12 steps (measured: 19 and 9; 49 and 19 with neither, the steps
/// growing about 1.5x each from 1e-5).
#[test]
fn first_steps_are_not_resolved_from_zero() {
    for (preset, max_steps) in [(crate::Preset::Fig5Fast, 25), (crate::Preset::Fig4, 12)] {
        let case = preset.case();
        let opts = SolveOptions {
            t_end: 0.1,
            output: Output::EndsOnly,
            ..SolveOptions::default()
        };
        let default = run(&case.params, case.initial, &opts, &FullOptions::default()).unwrap();
        let tight = FullOptions {
            rtol: Some(1e-10),
            atol: Some(1e-12),
            ..FullOptions::default()
        };
        let reference = run(&case.params, case.initial, &opts, &tight).unwrap();
        let (a, b) = (
            default.trajectory.stop.state,
            reference.trajectory.stop.state,
        );
        let mut worst = 0.0f64;
        for (x, y) in a.to_array().iter().zip(b.to_array()) {
            worst = worst.max((x - y).abs() / y.abs().max(1.0));
        }
        assert!(worst <= 1e-7, "{preset:?}: {a:?} vs {b:?}");
        assert!(
            default.trajectory.stats.steps <= max_steps,
            "{preset:?}: {:?}",
            default.trajectory.stats
        );
    }
}
