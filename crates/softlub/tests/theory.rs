//! Claims of `docs/theory.md` that no other test states with the numbers the
//! document quotes: the local law near a crash (§5) and the rate of
//! the Fig. 7 saddle (§7). Each section of that document names the
//! test that shows each of its claims.

use softlub::closed_form::{delta_inf, singular_heights, u_inf};
use softlub::model::{Asymptotic, Model};
use softlub::solve::{run, Output, SolveOptions, StopReason};
use softlub::{InitialState, Preset, State};

/// docs/theory.md Eq. (5.3): near `Delta_c1` the normal equation reduces to
/// `Delta'' = -(4/5) Delta'^2 / (Delta - Delta_c1)`. Evaluated on the model
/// itself at a state close to `Delta_c1` with a large velocity, the ratio
/// `Delta'' (Delta - Delta_c1) / Delta'^2` is -4/5, on either side of
/// `Delta_c1` (from above: Fig. 4; from below, with m_z < 0: Fig. 3).
#[test]
fn normal_equation_reduces_to_the_local_law_near_delta_c1() {
    for preset in [Preset::Fig4, Preset::Fig3] {
        let p = preset.case().params;
        let m = Asymptotic::new(p);
        let dc1 = singular_heights(&p)[0].height;
        for (x, v) in [(1e-6, -1e4), (-1e-6, 1e4), (1e-8, -1e5)] {
            let d = dc1 + x;
            let y = [d, 0.0, 0.0, v, 0.0, 0.0];
            let ratio = m.accelerations(&y)[0] * x / (v * v);
            assert!(
                (ratio + 0.8).abs() < 2e-3,
                "{preset:?} x = {x}: ratio {ratio}"
            );
        }
    }
}

/// docs/theory.md Eq. (5.4): along the Fig. 4 crash, `|Delta'|` grows like
/// `(Delta - Delta_c1)^(-4/5)`. The local exponent
/// `d ln|Delta'| / d ln(Delta - Delta_c1)` measured on the integrated
/// trajectory over the last decade before the stop is -0.80 (to 0.02: the
/// law is approached as `Delta - Delta_c1 -> 0`).
#[test]
fn fig4_crash_velocity_follows_the_four_fifths_law() {
    let c = Preset::Fig4.case();
    let m = Asymptotic::new(c.params);
    let dc1 = singular_heights(&c.params)[0].height;
    let opts = |output| SolveOptions {
        t_end: c.t_end,
        output,
        rtol: 1e-12,
        atol: 1e-14,
        ..SolveOptions::default()
    };
    let first = run(&m, c.initial, &opts(Output::Uniform(11))).unwrap();
    assert!(matches!(
        first.trajectory.stop.reason,
        StopReason::Singularity { .. }
    ));
    let tc = first.trajectory.stop.t;
    // Times before the stop at which Delta - Delta_c1 spans about 1e-2 .. 1e-4
    // (Delta - Delta_c1 ~ (T_c - T)^(5/9)).
    let times: Vec<f64> = (0..=12)
        .map(|k| tc - 10f64.powf(-3.0 - 0.5 * k as f64))
        .collect();
    let r = run(&m, c.initial, &opts(Output::Times(times))).unwrap();
    let pts: Vec<(f64, f64)> = r
        .trajectory
        .samples
        .iter()
        .filter(|s| s.t < tc && s.state.delta - dc1 > 1e-6 && s.state.delta - dc1 < 2e-2)
        .map(|s| ((s.state.delta - dc1).ln(), s.state.delta_dot.abs().ln()))
        .collect();
    assert!(pts.len() >= 6, "{} usable samples", pts.len());
    // Least-squares slope over the last few samples (closest to Delta_c1).
    let tail = &pts[pts.len() - 6..];
    let n = tail.len() as f64;
    let (mx, my) = (
        tail.iter().map(|p| p.0).sum::<f64>() / n,
        tail.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = tail.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / tail.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    assert!((slope + 0.8).abs() < 0.02, "exponent {slope}");
}

/// docs/theory.md Eqs. (7.2)-(7.4): at the Fig. 7 terminal state the normal mode is
/// a saddle with growth rate 4.59 (restoring force included), not the
/// damping-only estimate `xi / (|m_z| Delta^(3/2))` = 3.30; a perturbation of
/// 1e-10 grows at the former rate in the integrated (tdirect).
#[test]
fn fig7_saddle_grows_at_the_rate_with_the_restoring_force() {
    let p = Preset::Fig7.case().params;
    let (d, u) = (delta_inf(&p).unwrap(), u_inf(&p).unwrap());
    let m = Asymptotic::new(p);
    let mz = m.m_z(d);
    let c = p.xi() / d.powf(1.5);
    let k = 3.5 * p.alpha().cos() / d;
    let lplus = (c + (c * c + 4.0 * mz.abs() * k).sqrt()) / (2.0 * mz.abs());
    let naive = c / mz.abs();
    assert!((lplus - 4.59).abs() < 0.005, "{lplus}");
    assert!((naive - 3.30).abs() < 0.005, "{naive}");
    let init = InitialState::new(State {
        delta: d * (1.0 + 1e-10),
        x_g_dot: u,
        ..State::default()
    })
    .unwrap();
    let o = SolveOptions {
        t_end: 8.0,
        output: Output::Uniform(8001),
        rtol: 1e-12,
        atol: 1e-15,
        ..SolveOptions::default()
    };
    let r = run(&m, init, &o).unwrap();
    let dev = |s: &&softlub::solve::Sample| (s.state.delta - d).abs() / d;
    let s = &r.trajectory.samples;
    let t1 = s.iter().find(|x| dev(x) > 1e-8).unwrap().t;
    let t2 = s.iter().find(|x| dev(x) > 1e-5).unwrap().t;
    let rate = 1e3f64.ln() / (t2 - t1);
    assert!((rate - 4.59).abs() < 0.15, "measured growth rate {rate}");
    assert!((rate - naive).abs() > 1.0, "measured growth rate {rate}");
}
