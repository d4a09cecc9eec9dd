//! Behaviour of the driver on the paper's cases.
//! Each reference number cites the paper, a closed form or a documented
//! independent computation.

use super::*;
use crate::closed_form::{delta_inf, paper_critical_heights, singular_heights, u_inf};
use crate::model::{Asymptotic, Model, Rigid};
use crate::params::{InitialState, Params, Preset, State};

fn opts(t_end: f64) -> SolveOptions {
    SolveOptions {
        t_end,
        ..SolveOptions::default()
    }
}

fn run_preset(p: Preset) -> Run {
    let c = p.case();
    let o = opts(c.t_end);
    if p == Preset::Fig4Rigid {
        run(&Rigid::new(c.params), c.initial, &o).unwrap()
    } else {
        run(&Asymptotic::new(c.params), c.initial, &o).unwrap()
    }
}

/// The asymptotic model on preset `p` to `t_end` at `rtol` (atol = 1e-2 rtol),
/// the ends only.
fn run_at(p: Preset, t_end: f64, rtol: f64) -> Run {
    let c = p.case();
    let o = SolveOptions {
        t_end,
        rtol,
        atol: rtol * 1e-2,
        output: Output::EndsOnly,
        ..SolveOptions::default()
    };
    run(&Asymptotic::new(c.params), c.initial, &o).unwrap()
}

fn singular(r: &Run) -> (Block, f64, SingularKind) {
    match r.trajectory.stop.reason {
        StopReason::Singularity {
            block,
            height,
            kind,
        } => (block, height, kind),
        other => panic!("expected a singular stop, got {other:?}"),
    }
}

/// (Delta_inf, U_inf) of Eqs. (ssh), (ssv) with Delta' = Theta' = 0 is an
/// exact fixed point of (tdirect): all accelerations vanish to rounding.
#[test]
fn terminal_state_is_a_fixed_point() {
    for (alpha, xi, kappa, eps) in [
        (0.785, 1.0, 0.1, 0.1),
        (0.3, 0.2, 0.01, 0.05),
        (1.2, 5.0, 0.3, 0.2),
    ] {
        let p = Params::new(alpha, xi, kappa, eps).unwrap();
        let (d, u) = (delta_inf(&p).unwrap(), u_inf(&p).unwrap());
        let acc = Asymptotic::new(p).accelerations(&[d, 3.0, 1.0, 0.0, u, 0.0]);
        for a in acc {
            assert!(a.abs() < 1e-14, "{alpha} {xi}: {acc:?}");
        }
    }
}

/// Fig. 5 slow (X_G'(0) = 2.1 < U_c): falls onto Delta_c1 with the velocity
/// diverging — a crash. Fig. 5 fast (2.5 > U_c) slides first and reaches
/// Delta_c1 later, gently, while sliding (docs/theory.md §4).
#[test]
fn fig5_slow_crashes_and_fast_is_captured_while_sliding() {
    let p = Preset::Fig5Slow.case().params;
    let dc1 = paper_critical_heights(&p).delta_c1;
    let slow = run_preset(Preset::Fig5Slow);
    let (b, h, k) = singular(&slow);
    assert_eq!((b, k), (Block::Normal, SingularKind::Crash));
    assert!((h - dc1).abs() < 1e-15);
    let st = slow.trajectory.stop.state;
    // The stop is declared when the predicted arrival is within arrival_tol.
    assert!(
        (st.delta - dc1).abs() / dc1 < 1e-5,
        "{}",
        (st.delta - dc1) / dc1
    );
    // Velocity diverging: far beyond the free-fall scale (|Delta'| ~ 1).
    assert!(st.delta_dot < -1e3, "{}", st.delta_dot);
    assert!(slow.trajectory.stop.t > 1.0 && slow.trajectory.stop.t < 1.5);

    let fast = run_preset(Preset::Fig5Fast);
    let (b, _, k) = singular(&fast);
    assert_eq!((b, k), (Block::Normal, SingularKind::WhileSliding));
    let st = fast.trajectory.stop.state;
    // Arrives gently: |Delta'| small, sliding speed just below U_c.
    assert!(st.delta_dot.abs() < 0.05, "{}", st.delta_dot);
    let uc = crate::closed_form::u_c(&p);
    assert!(st.x_g_dot < uc && st.x_g_dot > 0.95 * uc, "{}", st.x_g_dot);
    // It slid for much longer than the slow one fell.
    assert!(fast.trajectory.stop.t > 4.0 * slow.trajectory.stop.t);
}

/// A capture stops once its predicted arrival time has settled
/// (`run::prediction_settled`), decades of the approach before the gap is
/// within `singular_rtol` of Delta_c1, without losing accuracy: the stop time
/// of Fig. 5 fast agrees with the independent reference arrival, T =
/// 6.36629596333 (SciPy DOP853 at rtol 1e-13, which softlub and CVODE match
/// to 5e-13 and 1.6e-12; BENCHMARKS.md, "Reference solutions"), to 0.05 rtol
/// relative (measured 0.005-0.016 rtol), and the stop state is extrapolated
/// to the stop time: it agrees with that of a run at rtol 1e-12 to rtol
/// (relative to max(|y|, 1); measured at most 0.09 rtol; without the
/// extrapolation X_G would be off by X_G' times the 3e-5 still to go at
/// rtol 1e-8, 5e-6 relative). Without the test the rtol-1e-8 run takes 1569
/// evaluations; with it 1339.
#[test]
fn capture_stops_when_the_predicted_arrival_has_settled() {
    let at = |rtol: f64| run_at(Preset::Fig5Fast, Preset::Fig5Fast.case().t_end, rtol);
    let reference = 6.36629596333;
    let tight = at(1e-12).trajectory;
    for rtol in [1e-6, 1e-8, 1e-10] {
        let r = at(rtol);
        assert_eq!(singular(&r).2, SingularKind::WhileSliding);
        let tr = r.trajectory;
        let err = (tr.stop.t - reference).abs() / reference;
        assert!(err < 0.05 * rtol, "rtol {rtol:e}: stop-time error {err:e}");
        let (a, b) = (tr.stop.state.to_array(), tight.stop.state.to_array());
        for i in 1..6 {
            let d = (a[i] - b[i]).abs() / b[i].abs().max(1.0);
            assert!(d < rtol, "rtol {rtol:e}, component {i}: {d:e}");
        }
        if rtol == 1e-8 {
            assert!(tr.stats.rhs_evals < 1400, "{:?}", tr.stats);
        }
    }
}

/// Fig. 7: the paper's figure shows convergence to Delta_inf ≈ 0.524, but
/// Delta_inf < Delta_c1 ≈ 0.620, where m_z < 0 and the steady state is a
/// saddle. What the equations really do: the cylinder is captured by the
/// sliding branch, which drifts down with the slowing speed and meets
/// Delta_c1 at T ≈ 6.37 (stop while sliding, X_G' ≈ 2.28 ≈ U_c, never near
/// U_inf ≈ 1.72). Delta never goes below Delta_c1.
#[test]
fn fig7_reaches_the_singular_height_not_the_terminal_state() {
    let c = Preset::Fig7.case();
    let r = run_preset(Preset::Fig7);
    let (b, h, k) = singular(&r);
    assert_eq!((b, k), (Block::Normal, SingularKind::WhileSliding));
    let di = delta_inf(&c.params).unwrap();
    assert!(di < h, "Delta_inf {di} must lie below Delta_c1 {h}");
    assert!(r.shape.delta_min >= h * (1.0 - 1e-9));
    let st = r.trajectory.stop.state;
    assert!(
        (r.trajectory.stop.t - 6.366).abs() < 0.01,
        "{}",
        r.trajectory.stop.t
    );
    assert!((st.x_g_dot - u_inf(&c.params).unwrap()).abs() > 0.4);
    assert!(r.trajectory.stop.t < c.t_end);
}

/// Fig. 4: the soft wall ends in a crash at the det M height Delta_c1 =
/// (15 kappa xi/8)^(2/7) ≈ 0.620 (enhanced sedimentation); the rigid wall
/// decays smoothly to the end time. X_G does not move in either.
#[test]
fn fig4_soft_crashes_rigid_decays() {
    let soft = run_preset(Preset::Fig4);
    let (b, h, k) = singular(&soft);
    assert_eq!((b, k), (Block::Normal, SingularKind::Crash));
    let dc1 = singular_heights(&Preset::Fig4.case().params)[0].height;
    assert_eq!(h, dc1);
    assert!((dc1 - 0.6198).abs() < 1e-4);
    let rigid = run_preset(Preset::Fig4Rigid);
    assert_eq!(rigid.trajectory.stop.reason, StopReason::EndTime);
    let s = &rigid.trajectory.samples;
    assert!(s
        .windows(2)
        .all(|w| w[1].state.delta < w[0].state.delta || w[0].t == 0.0));
    // Enhanced: the soft wall reaches Delta_c1 before the rigid one does.
    let t_rigid = s.iter().find(|x| x.state.delta <= dc1).unwrap().t;
    assert!(
        soft.trajectory.stop.t < t_rigid,
        "{} vs {t_rigid}",
        soft.trajectory.stop.t
    );
    for r in [&soft, &rigid] {
        assert!(r.trajectory.samples.iter().all(|x| x.state.x_g == 0.0));
    }
}

/// Fig. 3: with spin the cylinder lifts off (Delta rises from 1; with
/// m_z < 0 from T = 0, the rise ends at Delta_c1 ≈ 1.197 from below); without
/// spin Delta diminishes. Both raise the negative-mass warning.
#[test]
fn fig3_lifts_off_with_spin_and_sinks_without() {
    let up = run_preset(Preset::Fig3);
    assert!(up.shape.delta_max > 1.19, "{}", up.shape.delta_max);
    assert!(up.shape.delta_min >= 1.0 - 1e-12);
    let (b, h, _) = singular(&up);
    assert_eq!(b, Block::Normal);
    assert!((h - 1.875f64.powf(2.0 / 7.0)).abs() < 1e-14);
    let down = run_preset(Preset::Fig3Nospin);
    assert!(down.shape.delta_max <= 1.0 + 1e-12);
    assert!(down.trajectory.stop.state.delta < 0.5);
    for r in [&up, &down] {
        let w = &r.trajectory.warnings;
        assert!(
            w.iter().any(|w| w.code == "negative_mass" && w.t == 0.0),
            "{w:?}"
        );
    }
}

/// Fig. 6: X_G' changes sign (spin-induced reversal).
#[test]
fn fig6_reverses() {
    let r = run_preset(Preset::Fig6);
    let tr = r.shape.reversal_t.expect("a reversal");
    assert!(tr > 0.0 && tr < r.trajectory.stop.t);
    let s = &r.trajectory.samples;
    assert!(s[0].state.x_g_dot > 0.0);
    assert!(s.iter().any(|x| x.state.x_g_dot < 0.0));
}

/// Rigid wall, normal approach, overdamped limit (docs/theory.md Eq. 8.7):
/// Delta(T) = (1 + cos(alpha) T / (2 xi))^(-2) for large xi. The inertial
/// correction is relatively O(1/xi^2 * T-independent factor); at xi = 200 the
/// solutions agree to 1e-4 relative.
#[test]
fn rigid_overdamped_limit() {
    let xi = 200.0;
    let alpha: f64 = 0.5;
    let p = Params::new(alpha, xi, 0.0, 0.1).unwrap();
    // Start on the overdamped branch: Delta'(0) = -cos(alpha)/xi.
    let init = InitialState::new(State {
        delta: 1.0,
        delta_dot: -alpha.cos() / xi,
        ..State::default()
    })
    .unwrap();
    let r = run(&Rigid::new(p), init, &opts(400.0)).unwrap();
    assert_eq!(r.trajectory.stop.reason, StopReason::EndTime);
    for s in &r.trajectory.samples {
        let exact = (1.0 + alpha.cos() * s.t / (2.0 * xi)).powi(-2);
        assert!(
            (s.state.delta - exact).abs() / exact < 1e-4,
            "T={} {} vs {exact}",
            s.t,
            s.state.delta
        );
    }
}

/// For kappa = 0 the mechanical energy
/// E = 1/2 (Delta'^2 + X_G'^2 + Theta'^2) + Delta cos(alpha) - sqrt(eps/2) sin(alpha) X_G
/// never increases (all drag terms dissipate).
#[test]
fn rigid_energy_never_increases() {
    let p = Params::new(0.6, 0.3, 0.0, 0.1).unwrap();
    let init = InitialState::new(State {
        delta: 1.0,
        delta_dot: 0.8,
        x_g_dot: 3.0,
        theta_dot: -2.0,
        ..State::default()
    })
    .unwrap();
    let r = run(&Rigid::new(p), init, &opts(30.0)).unwrap();
    let e = |s: &State| {
        0.5 * (s.delta_dot.powi(2) + s.x_g_dot.powi(2) + s.theta_dot.powi(2))
            + s.delta * p.alpha().cos()
            - (p.epsilon() / 2.0).sqrt() * p.alpha().sin() * s.x_g
    };
    let es: Vec<f64> = r.trajectory.samples.iter().map(|s| e(&s.state)).collect();
    for w in es.windows(2) {
        assert!(w[1] <= w[0] + 1e-10, "{} > {}", w[1], w[0]);
    }
    assert!(
        es.last().unwrap() < &(es[0] - 1.0),
        "energy must be dissipated"
    );
}

/// Horizontal wall: flipping X_G'(0) and Theta'(0) mirrors X_G and Theta and
/// leaves Delta unchanged (asymptotic model, Fig. 6 parameters).
#[test]
fn mirror_symmetry_on_horizontal_wall() {
    let c = Preset::Fig6.case();
    let s0 = c.initial.state();
    let mirrored = InitialState::new(State {
        x_g_dot: -s0.x_g_dot,
        theta_dot: -s0.theta_dot,
        ..s0
    })
    .unwrap();
    let m = Asymptotic::new(c.params);
    let o = opts(0.4);
    let a = run(&m, c.initial, &o).unwrap();
    let b = run(&m, mirrored, &o).unwrap();
    assert_eq!(a.trajectory.samples.len(), b.trajectory.samples.len());
    for (x, y) in a.trajectory.samples.iter().zip(&b.trajectory.samples) {
        assert_eq!(x.state.delta, y.state.delta);
        assert_eq!(x.state.x_g, -y.state.x_g);
        assert_eq!(x.state.theta, -y.state.theta);
        assert_eq!(x.state.x_g_dot, -y.state.x_g_dot);
    }
}

/// Tightening the tolerance: crash times stable to 1e-8 at rtol 1e-10; the
/// capture time (ill-conditioned: the branch drifts slowly through Delta_c1)
/// stable to 1e-5; a smooth end-time state moves by less than the tolerance
/// and monotonically less as the tolerance tightens.
#[test]
fn tolerance_convergence() {
    let stop_t = |p: Preset, rtol: f64| run_at(p, p.case().t_end, rtol).trajectory.stop;
    for p in [Preset::Fig4, Preset::Fig5Slow] {
        let (a, b) = (stop_t(p, 1e-10).t, stop_t(p, 1e-12).t);
        assert!((a - b).abs() < 1e-8, "{p:?}: {a} vs {b}");
    }
    let (a, b) = (
        stop_t(Preset::Fig5Fast, 1e-10).t,
        stop_t(Preset::Fig5Fast, 1e-12).t,
    );
    assert!((a - b).abs() < 1e-5, "capture: {a} vs {b}");
    // Fig. 2 at T = 20 (smooth): errors shrink with the tolerance.
    let fig2 = |rtol: f64| run_at(Preset::Fig2, 20.0, rtol).trajectory.stop.state.delta;
    let (d6, d8, d10, d13) = (fig2(1e-6), fig2(1e-8), fig2(1e-10), fig2(1e-13));
    let (e6, e8, e10) = ((d6 - d13).abs(), (d8 - d13).abs(), (d10 - d13).abs());
    assert!(e8 < e6 && e10 < e8, "{e6} {e8} {e10}");
    assert!(e10 < 1e-8, "{e10}");
}

/// Every number in a trajectory is finite, whatever the stop.
#[test]
fn no_nan_anywhere() {
    for p in Preset::ALL {
        let r = run_preset(p);
        let t = &r.trajectory;
        for s in t.samples.iter().chain(std::iter::once(&Sample {
            t: t.stop.t,
            state: t.stop.state,
            diag: Default::default(),
        })) {
            let a = s.state.to_array();
            assert!(
                s.t.is_finite() && a.iter().all(|v| v.is_finite()),
                "{p:?}: {s:?}"
            );
            assert!(s.diag.values().iter().all(|v| v.is_finite()));
        }
        assert!(t.samples.windows(2).all(|w| w[0].t < w[1].t), "{p:?}");
        assert_eq!(t.samples.last().unwrap().t, t.stop.t);
    }
}

/// A tiny epsilon makes 1/epsilon small enough to be crossed: lift-off is
/// reported at the crossing time, located on the dense output.
#[test]
fn lubrication_lost_is_located() {
    // Rigid wall, launched upward: Delta'' = -xi D'/D^1.5 - cos(alpha).
    let p = Params::new(0.0, 0.01, 0.0, 0.5).unwrap();
    let init = InitialState::new(State {
        delta: 1.0,
        delta_dot: 5.0,
        ..State::default()
    })
    .unwrap();
    let r = run(&Rigid::new(p), init, &opts(10.0)).unwrap();
    assert_eq!(
        r.trajectory.stop.reason,
        StopReason::LubricationLost { threshold: 2.0 }
    );
    assert!((r.trajectory.stop.state.delta - 2.0).abs() < 1e-9);
}

/// A run-away of the model itself (not a det M zero, not contact) is a stop
/// of its own: Fig. 4 with the order-reduced model, whose
/// -21 kappa xi Delta'^2 / (4 Delta^(9/2)) term makes |Delta'| diverge at
/// T ≈ 1.0703 with Delta ≈ 0.24 (DOP853 and RADAU5 agree on the time).
#[test]
fn order_reduced_runaway_is_a_blow_up_stop() {
    let c = Preset::Fig4.case();
    let r = run(
        &crate::model::OrderReduced::new(c.params),
        c.initial,
        &opts(c.t_end),
    )
    .unwrap();
    let StopReason::BlowUp { speed } = r.trajectory.stop.reason else {
        panic!("{:?}", r.trajectory.stop)
    };
    assert!(speed > 1e6 && speed.is_finite());
    assert!(
        (r.trajectory.stop.t - 1.0703).abs() < 1e-3,
        "{}",
        r.trajectory.stop.t
    );
    assert!(r.trajectory.stop.state.delta > 0.2);
}

/// Robustness over the parameter space: every run of every ODE model ends
/// in a reported stop (never an error) with finite numbers. Parameters drawn
/// with a fixed-seed generator (reproducible), over alpha in [0, pi/2],
/// xi in [0.01, 100], kappa in [0, 1], epsilon in [1e-3, 0.5], initial
/// velocities in [-10, 10].
#[test]
fn random_parameters_always_give_a_classified_stop() {
    let mut state: u64 = 0x5EED_0F50_F71B;
    let mut uniform = || {
        // splitmix64
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let o = SolveOptions {
        t_end: 20.0,
        rtol: 1e-8,
        atol: 1e-10,
        output: Output::Uniform(11),
        max_steps: 200_000,
        ..SolveOptions::default()
    };
    for case in 0..1000 {
        let p = Params::new(
            uniform() * std::f64::consts::FRAC_PI_2,
            10f64.powf(-2.0 + 4.0 * uniform()),
            if case % 10 == 0 { 0.0 } else { uniform() },
            10f64.powf(-3.0 + 2.7 * uniform()),
        )
        .unwrap();
        let init = InitialState::new(State {
            delta: 0.5 + uniform(),
            delta_dot: 20.0 * uniform() - 10.0,
            x_g_dot: 20.0 * uniform() - 10.0,
            theta_dot: 20.0 * uniform() - 10.0,
            ..State::default()
        })
        .unwrap();
        let models: [&dyn Model; 3] = [
            &Asymptotic::new(p),
            &Rigid::new(p),
            &crate::model::OrderReduced::new(p),
        ];
        for m in models {
            let r = run(m, init, &o)
                .unwrap_or_else(|e| panic!("case {case} {:?} {p:?} {init:?}: {e}", m.kind()));
            let t = &r.trajectory;
            assert!(t.stop.t.is_finite() && t.stop.t <= o.t_end);
            for s in &t.samples {
                assert!(
                    s.state.to_array().iter().all(|v| v.is_finite()),
                    "case {case}"
                );
            }
        }
    }
}
