use super::{Asymptotic, Model, SingularHeight};
use crate::params::Params;
use crate::solve::ModelKind;

/// The paper's equations of motion on a Kelvin–Voigt wall,
/// `d + tau d_T = kappa P`, to first order in `kappa` and in `tau`
/// (docs/wall-laws.md, "Asymptotic equations of motion on a Kelvin–Voigt
/// wall").
///
/// With `d = kappa (P0 - tau P0_T) + ...` (the rate at a fixed point of the
/// wall) the first-order flux balance of the paper's Appendix B gives the
/// Winkler drags of Eq. (3drag) plus `kappa tau` terms that hold the jerk
/// `Delta'''` and `W'' = Theta''' - X_G'''`. Those derivatives, and the
/// accelerations inside the `kappa tau` terms, are taken from the Winkler
/// model (its accelerations and its Jacobian applied to the state
/// derivative): an error `O(kappa^2 tau)`, and at a steady state of the
/// Winkler model the terms are exactly the steady Kelvin–Voigt drags. The
/// mass matrix is the paper's, so the singular heights are the paper's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KelvinVoigtAsymptotic {
    inner: Asymptotic,
    tau: f64,
    /// `kappa tau (2 xi, eps xi, 2 eps xi) / (3 pi)`: the drags' factors in
    /// (tdirect), `Delta'' = (2 xi/(3 pi)) D_perp + ...`,
    /// `X_G'' = (eps xi/(3 pi)) (D_p_par + D_sigma_par)/sqrt(eps/2) + ...`,
    /// `Theta'' = (2 eps xi/(3 pi)) D_sigma_par/sqrt(eps/2) + ...`.
    lag: [f64; 3],
}

impl KelvinVoigtAsymptotic {
    /// The model for these parameters and relaxation time `tau` (the
    /// paper's time unit; small compared with the time scales of the motion).
    pub fn new(params: Params, tau: f64) -> Self {
        let (k, xi, eps) = (params.kappa(), params.xi(), params.epsilon());
        let kt = k * tau / (3.0 * std::f64::consts::PI);
        Self {
            inner: Asymptotic::new(params),
            tau,
            lag: [kt * 2.0 * xi, kt * eps * xi, kt * 2.0 * eps * xi],
        }
    }

    /// The relaxation time `tau`.
    pub fn tau(&self) -> f64 {
        self.tau
    }

    /// The `kappa tau` part of the forcing, `[g_z, g_x, g_theta]`, given the
    /// Winkler model's forcing `f` at `y`.
    fn lag_forcing(&self, y: &[f64; 6], f: [f64; 3]) -> [f64; 3] {
        let a = self.inner.solve_mass(y[0], f);
        let j = self.inner.jacobian(y);
        let dy = [y[3], y[4], y[5], a[0], a[1], a[2]];
        let jerk: [f64; 3] =
            std::array::from_fn(|r| (0..6).map(|c| j[r + 3][c] * dy[c]).sum::<f64>());
        let [perp, par, sig] = lag_drags(&LagState {
            d: y[0],
            dd: y[3],
            ddd: a[0],
            dddd: jerk[0],
            xd: y[4],
            xdd: a[1],
            w: y[5] - y[4],
            wd: a[2] - a[1],
            wdd: jerk[2] - jerk[1],
            v: y[5] + y[4],
        });
        [
            self.lag[0] * perp,
            self.lag[1] * (par + sig),
            self.lag[2] * sig,
        ]
    }

    /// The terminal sliding state `(U_inf, Delta_inf, Theta'_inf)`: the fixed
    /// point of these equations with `Delta' = 0`, found by Newton's method
    /// from the Winkler wall's Eqs. (ssv), (ssh) and no spin. `None` where
    /// the Winkler wall has none, or Newton fails.
    pub fn terminal_sliding(&self) -> Option<(f64, f64, f64)> {
        let p = self.params();
        let (mut u, mut d) = (
            crate::closed_form::u_inf(p)?,
            crate::closed_form::delta_inf(p)?,
        );
        let mut spin = 0.0;
        let f = |x: &[f64; 3]| self.accelerations(&[x[0], 0.0, 0.0, 0.0, x[1], x[2]]);
        for _ in 0..30 {
            let x = [d, u, spin];
            let r = f(&x);
            if r.iter().all(|v| v.abs() < 1e-13) {
                return Some((u, d, spin));
            }
            let mut jac = [[0.0; 3]; 3];
            for c in 0..3 {
                let h = 1e-7 * x[c].abs().max(1e-3);
                let mut xp = x;
                xp[c] += h;
                let rp = f(&xp);
                for row in 0..3 {
                    jac[row][c] = (rp[row] - r[row]) / h;
                }
            }
            let step = crate::full::steady::solve3(&jac, &r)?;
            d -= step[0];
            u -= step[1];
            spin -= step[2];
            if !(d > 0.0 && d.is_finite() && u.is_finite() && spin.is_finite()) {
                return None;
            }
        }
        None
    }
}

/// The derivatives the `kappa tau` drags depend on.
struct LagState {
    d: f64,
    dd: f64,
    ddd: f64,
    dddd: f64,
    xd: f64,
    xdd: f64,
    w: f64,
    wd: f64,
    wdd: f64,
    v: f64,
}

/// The `tau` parts of the first-order drags on a Kelvin–Voigt wall,
/// `[D_perp, D_p_par/sqrt(eps/2), D_sigma_par/sqrt(eps/2)] / (kappa tau)`
/// (docs/wall-laws.md; computed from the first-order flux balance with
/// `delta0 = P0 - tau P0_T` in exact arithmetic).
fn lag_drags(s: &LagState) -> [f64; 3] {
    let LagState {
        d,
        dd,
        ddd,
        dddd,
        xd,
        xdd,
        w,
        wd,
        wdd,
        v,
    } = *s;
    let sq = d.sqrt();
    let d25 = 1.0 / (d * d * sq);
    let d35 = d25 / d;
    let d45 = d35 / d;
    let d55 = d45 / d;
    let perp = (-45.0 / 16.0 * dddd - 15.0 / 32.0 * v * wd
        + 3.0 / 32.0 * w * wd
        + 15.0 / 16.0 * w * xdd
        + 15.0 / 8.0 * wd * xd)
        * d35
        + (567.0 / 32.0 * dd * ddd + 21.0 / 32.0 * dd * v * w
            - 63.0 / 32.0 * dd * v * xd
            - 21.0 / 8.0 * dd * w * xd
            + 63.0 / 16.0 * dd * xd * xd)
            * d45
        - 567.0 / 32.0 * dd * dd * dd * d55;
    let par = 0.5 * wdd * d25
        + (-23.0 / 16.0 * dd * wd + 15.0 / 8.0 * dd * xdd
            - 15.0 / 16.0 * ddd * v
            - 7.0 / 4.0 * ddd * w
            + 15.0 / 4.0 * ddd * xd
            + 0.75 * v * w * xd
            + 3.0 / 8.0 * w * w * xd
            - 1.5 * w * xd * xd)
            * d35
        + (63.0 / 32.0 * v + 105.0 / 32.0 * w - 63.0 / 8.0 * xd) * dd * dd * d45;
    let sig = -0.25 * wdd * d25
        + (0.25 * dd * wd - 15.0 / 16.0 * dd * xdd + 45.0 / 32.0 * ddd * v + 43.0 / 32.0 * ddd * w
            - 15.0 / 8.0 * ddd * xd
            - 11.0 / 16.0 * v * w * xd
            - 9.0 / 16.0 * w * w * xd
            + 0.75 * w * xd * xd)
            * d35
        + (-21.0 / 8.0 * v - 63.0 / 32.0 * w + 63.0 / 32.0 * xd) * dd * dd * d45;
    let pi = std::f64::consts::PI;
    [pi * perp, pi * par, pi * sig]
}

impl Model for KelvinVoigtAsymptotic {
    fn kind(&self) -> ModelKind {
        ModelKind::Asymptotic
    }
    fn params(&self) -> &Params {
        self.inner.params()
    }
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3] {
        let f = self.inner.forcing(y);
        let g = self.lag_forcing(y, f);
        [f[0] + g[0], f[1] + g[1], f[2] + g[2]]
    }
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3] {
        self.inner.solve_mass(y[0], self.forcing(y))
    }
    fn singular_heights(&self) -> Vec<SingularHeight> {
        self.inner.singular_heights()
    }
    fn diagnostics(&self, state: &crate::State) -> crate::solve::Diagnostics {
        self.inner.diagnostics(state)
    }
    fn lag_number(&self, y: &[f64; 6]) -> Option<f64> {
        let d = y[0].max(f64::MIN_POSITIVE);
        Some(self.tau * (y[4].abs() / d.sqrt()).max(y[3].abs() / d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The drags as coded against the derived expressions evaluated in exact
    /// arithmetic (sympy, 20 digits) at one point, and the squeeze part
    /// against an independent quadrature of the first-order flux balance
    /// with `delta0 = P0 - tau P0_T` for pure approach (`W = X_G' = 0`):
    /// `-51.35209116` per unit `tau` at `Delta = 0.7`, `Delta' = -0.3`,
    /// `Delta'' = 0.45`, `Delta''' = 0.8` (mpmath, 30 digits; the quadrature's
    /// finite-difference step in `tau` leaves 5e-8 relative).
    #[test]
    fn lag_drags_are_the_derived_expressions() {
        let s = LagState {
            d: 0.7,
            dd: -0.3,
            ddd: 0.45,
            dddd: 0.8,
            w: -1.3,
            wd: -0.6,
            wdd: 0.3,
            xd: 1.7,
            xdd: 0.2,
            v: -0.5,
        };
        let [perp, par, sig] = lag_drags(&s);
        for (got, want) in [
            (perp, -166.154_979_535_147_25),
            (par, 98.334_741_468_726_95),
            (sig, -73.932_541_689_417_4),
        ] {
            assert!((got - want).abs() < 1e-12 * want.abs(), "{got} vs {want}");
        }
        let squeeze = LagState {
            w: 0.0,
            wd: 0.0,
            wdd: 0.0,
            xd: 0.0,
            xdd: 0.0,
            v: 0.0,
            ..s
        };
        let perp = lag_drags(&squeeze)[0];
        assert!((perp - -51.352_091_16).abs() < 1e-6 * 51.35, "{perp}");
    }

    /// `tau = 0` is the paper's model, and at the Winkler model's steady
    /// sliding state the lag terms are the steady Kelvin–Voigt drags of
    /// docs/wall-laws.md: `D_p_par = sqrt(2 eps) kappa a 9 pi W^2 / (16 Delta^(7/2))`,
    /// `D_sigma_par = -sqrt(eps/2) kappa a pi (15 W^2 + 5 V W) / (16 Delta^(7/2))`,
    /// `a = tau X_G'`, and no lift.
    #[test]
    fn zero_tau_is_winkler_and_steady_lag_is_the_steady_drag() {
        let p = Params::new(0.4, 0.8, 0.05, 0.1).unwrap();
        let y = [0.8, 0.0, 0.0, -0.2, 1.5, 0.3];
        let (w, kv0) = (Asymptotic::new(p), KelvinVoigtAsymptotic::new(p, 0.0));
        let (aw, a0) = (w.accelerations(&y), kv0.accelerations(&y));
        assert!(
            (0..3).all(|i| (aw[i] - a0[i]).abs() <= 1e-14 * aw[i].abs()),
            "{aw:?} {a0:?}"
        );
        let (u, d) = (
            crate::closed_form::u_inf(&p).unwrap(),
            crate::closed_form::delta_inf(&p).unwrap(),
        );
        let y = [d, 0.0, 0.0, 0.0, u, 0.0];
        assert!(w.accelerations(&y).iter().all(|a| a.abs() < 1e-10));
        let tau = 0.01;
        let g = KelvinVoigtAsymptotic::new(p, tau).lag_forcing(&y, Asymptotic::new(p).forcing(&y));
        let (k, xi, eps) = (p.kappa(), p.xi(), p.epsilon());
        let (ww, vv, a) = (-u, u, tau * u);
        let pi = std::f64::consts::PI;
        let dp = (2.0 * eps).sqrt() * k * a * 9.0 * pi * ww * ww / (16.0 * d.powf(3.5));
        let ds = -(eps / 2.0).sqrt() * k * a * pi * (15.0 * ww * ww + 5.0 * vv * ww)
            / (16.0 * d.powf(3.5));
        let c = (2.0 * eps).sqrt() * xi / (3.0 * pi);
        let want = [0.0, c * (dp + ds), 2.0 * c * ds];
        for i in 0..3 {
            assert!(
                (g[i] - want[i]).abs() < 1e-12 * want[1].abs(),
                "{i}: {} vs {}",
                g[i],
                want[i]
            );
        }
    }

    /// The terminal state is a fixed point; its spin is the torque-free spin
    /// of a Kelvin–Voigt wall (docs/wall-laws.md), `-(5/16) kappa tau U^3 / Delta^3`,
    /// to first order in `tau`, and `tau -> 0` gives Eqs. (ssv), (ssh).
    #[test]
    fn terminal_sliding_is_a_fixed_point_with_the_torque_free_spin() {
        let p = Params::new(0.4, 0.8, 0.05, 0.1).unwrap();
        let (u0, d0) = (
            crate::closed_form::u_inf(&p).unwrap(),
            crate::closed_form::delta_inf(&p).unwrap(),
        );
        for tau in [1e-3, 2e-3] {
            let m = KelvinVoigtAsymptotic::new(p, tau);
            let (u, d, spin) = m.terminal_sliding().unwrap();
            let acc = m.accelerations(&[d, 0.0, 0.0, 0.0, u, spin]);
            assert!(acc.iter().all(|a| a.abs() < 1e-12), "{acc:?}");
            let free = -5.0 / 16.0 * p.kappa() * tau * u.powi(3) / d.powi(3);
            assert!((spin - free).abs() < 0.02 * free.abs(), "{spin} vs {free}");
            assert!((u - u0).abs() < 0.05 * u0 && (d - d0).abs() < 0.05 * d0);
        }
        assert_eq!(
            KelvinVoigtAsymptotic::new(p, 0.0)
                .terminal_sliding()
                .map(|t| t.2),
            Some(0.0)
        );
    }

    /// The run warns `large_lag` when `tau max(|X_G'| / sqrt(Delta),
    /// |Delta'| / Delta)` first exceeds `LAG_WARN`, at the time and value it
    /// has there (recomputed from the trajectory), and not at all for a lag
    /// that stays small.
    #[test]
    fn a_large_lag_is_a_run_warning() {
        use crate::params::{InitialState, State};
        use crate::solve::{run, Output, SolveOptions, LAG_WARN};
        let p = Params::new(std::f64::consts::FRAC_PI_4, 1.0, 0.1, 0.1).unwrap();
        let s0 = State {
            delta: 1.0,
            x_g: 0.0,
            theta: 0.0,
            delta_dot: 0.0,
            x_g_dot: 2.5,
            theta_dot: 0.0,
        };
        let go = |tau: f64| {
            let m = KelvinVoigtAsymptotic::new(p, tau);
            let opts = SolveOptions {
                t_end: 1.0,
                output: Output::Uniform(201),
                ..SolveOptions::default()
            };
            let r = run(&m, InitialState::new(s0).unwrap(), &opts).unwrap();
            let lag: Vec<(f64, f64)> = r
                .trajectory
                .samples
                .iter()
                .map(|x| (x.t, m.lag_number(&x.state.to_array()).unwrap()))
                .collect();
            let w = r
                .trajectory
                .warnings
                .iter()
                .find(|w| w.code == "large_lag")
                .cloned();
            (lag, w)
        };
        // tau = 0.01: lag 0.025 at the start, far below LAG_WARN.
        let (lag, w) = go(0.01);
        assert!(lag.iter().all(|&(_, l)| l < LAG_WARN), "{lag:?}");
        assert!(w.is_none(), "{w:?}");
        // tau = 0.1: 0.25 at T = 0 already.
        let (lag, w) = go(0.1);
        let w = w.expect("large_lag warning");
        assert_eq!(w.t, 0.0);
        assert!((lag[0].1 - 0.25).abs() < 1e-12, "{:?}", lag[0]);
        let worst = lag.iter().map(|&(_, l)| l).fold(0.0, f64::max);
        assert!(w.worst >= worst - 1e-12, "{} vs {worst}", w.worst);
    }
}
