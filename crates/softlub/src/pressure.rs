//! The rigid-wall lubrication pressure P0(X, T), Eq. (tiltpres), the wall
//! deflection it causes, and the running validity diagnostics (docs/theory.md §11).

use crate::params::{Params, State};
use crate::solve::Diagnostics;

/// Rigid-wall pressure, Eq. (tiltpres):
/// `P0 = -(3 Delta' + 2 (Theta' - X_G') (X - X_G)) / (Delta + (X - X_G)^2)^2`.
pub fn p0(state: &State, x: f64) -> f64 {
    let s = x - state.x_g;
    let h = state.delta + s * s;
    -(3.0 * state.delta_dot + 2.0 * (state.theta_dot - state.x_g_dot) * s) / (h * h)
}

/// Wall deflection `delta_s / (r eps) = -kappa P0` at `X` (Eq. locel, scaled):
/// negative is an indentation.
pub fn deflection(params: &Params, state: &State, x: f64) -> f64 {
    -params.kappa() * p0(state, x)
}

/// `max_X |P0(X)|` in closed form: with `A = 3 Delta'`, `B = 2 (Theta' - X_G')`,
/// the extrema of `(A + B s)/(Delta + s^2)^2` satisfy `3 B s^2 + 4 A s - B Delta = 0`.
pub fn max_abs_p0(state: &State) -> f64 {
    let a = 3.0 * state.delta_dot;
    let b = 2.0 * (state.theta_dot - state.x_g_dot);
    let d = state.delta;
    let f = |s: f64| ((a + b * s) / (d + s * s).powi(2)).abs();
    if b == 0.0 {
        return f(0.0);
    }
    let disc = (16.0 * a * a + 12.0 * b * b * d).sqrt();
    let s1 = (-4.0 * a + disc) / (6.0 * b);
    let s2 = (-4.0 * a - disc) / (6.0 * b);
    f(s1).max(f(s2))
}

/// `P0_XX`, the curvature of the rigid-wall pressure (the deflection of a
/// thin incompressible layer is `-kappa P0_XX`): with `A = 3 Delta'`,
/// `B = 2 (Theta' - X_G')`, `P0_ss = (A + B s)(4/h^3 - 24 s^2/h^4) + 8 B s/h^3`.
pub fn p0_xx(state: &State, x: f64) -> f64 {
    let s = x - state.x_g;
    let h = state.delta + s * s;
    let (a, b) = (
        3.0 * state.delta_dot,
        2.0 * (state.theta_dot - state.x_g_dot),
    );
    let h3 = h * h * h;
    (a + b * s) * (4.0 / h3 - 24.0 * s * s / (h3 * h)) + 8.0 * b * s / h3
}

/// `max_X |P0_XX(X)|`, sampled at 801 points over `|X - X_G| <= 4 sqrt(Delta)`
/// (the extrema lie within `2 sqrt(Delta)`; the sample spacing
/// `sqrt(Delta)/100` gives the maximum to about 1e-4 relative).
pub fn max_abs_p0_xx(state: &State) -> f64 {
    let w = 4.0 * state.delta.sqrt();
    (0..=800)
        .map(|i| p0_xx(state, state.x_g + w * (i as f64 / 400.0 - 1.0)).abs())
        .fold(0.0, f64::max)
}

/// Validity diagnostics at one state (docs/theory.md §11).
pub fn diagnostics(params: &Params, state: &State) -> Diagnostics {
    let d = state.delta;
    Diagnostics::Asymptotic {
        m_z: crate::model::asymptotic_m_z(params, d),
        one_minus_3a: 1.0 - 3.0 * crate::model::asymptotic_a(params, d),
        deflection_ratio: params.kappa() * max_abs_p0(state) / d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form curvature equals central differences of `p0`, and its
    /// sampled maximum a fine scan.
    #[test]
    fn p0_xx_is_the_curvature_of_p0() {
        let st = State {
            delta: 0.7,
            x_g: 0.3,
            delta_dot: -0.3,
            x_g_dot: 1.2,
            theta_dot: 0.4,
            ..State::default()
        };
        let h = 1e-4;
        for x in [-1.0, 0.1, 0.3, 0.55, 2.0] {
            let fd = (p0(&st, x + h) - 2.0 * p0(&st, x) + p0(&st, x - h)) / (h * h);
            let ex = p0_xx(&st, x);
            assert!(
                (fd - ex).abs() < 1e-6 * ex.abs().max(1.0),
                "{x}: {fd} vs {ex}"
            );
        }
        let fine = (-400_000..=400_000)
            .map(|i| p0_xx(&st, 0.3 + i as f64 * 1e-5).abs())
            .fold(0.0, f64::max);
        assert!((max_abs_p0_xx(&st) - fine).abs() < 1e-4 * fine);
    }

    /// The closed-form maximum equals a brute-force scan.
    #[test]
    fn max_abs_p0_matches_scan() {
        for (dd, xd, td, d) in [
            (-0.3, 2.0, 0.5, 0.7),
            (0.0, 1.0, 0.0, 1.0),
            (0.4, -3.0, 1.0, 2.0),
        ] {
            let st = State {
                delta: d,
                x_g: 0.3,
                delta_dot: dd,
                x_g_dot: xd,
                theta_dot: td,
                ..State::default()
            };
            let scan = (-200_000..=200_000)
                .map(|i| p0(&st, 0.3 + i as f64 * 1e-4).abs())
                .fold(0.0, f64::max);
            let m = max_abs_p0(&st);
            assert!((m - scan).abs() / m < 1e-6, "{m} vs {scan}");
        }
    }

    /// The integrals of P0 give the drags of Eqs. (zeroperp) and (zeropara).
    #[test]
    fn p0_integrates_to_appendix_a_drags() {
        let st = State {
            delta: 0.8,
            delta_dot: -0.4,
            x_g_dot: 1.3,
            theta_dot: 0.2,
            ..State::default()
        };
        // Substitution s = sqrt(Delta) tan(u) makes the integrands smooth on (-pi/2, pi/2).
        let n = 20_000;
        let (mut i0, mut i1) = (0.0, 0.0);
        for k in 0..n {
            let u =
                -std::f64::consts::FRAC_PI_2 + (k as f64 + 0.5) * std::f64::consts::PI / n as f64;
            let s = st.delta.sqrt() * u.tan();
            let ds = st.delta.sqrt() / u.cos().powi(2) * std::f64::consts::PI / n as f64;
            let p = p0(&st, s);
            i0 += p * ds;
            i1 += s * p * ds;
        }
        let pi = std::f64::consts::PI;
        let d_perp = -1.5 * pi * st.delta_dot / st.delta.powf(1.5);
        // -sqrt(2 eps) * i1 = pi sqrt(2 eps) (Theta' - X') / sqrt(Delta)  =>  i1 = -pi (Th' - X')/sqrt(D)
        let i1_ref = -pi * (st.theta_dot - st.x_g_dot) / st.delta.sqrt();
        assert!((i0 - d_perp).abs() < 1e-6, "{i0} vs {d_perp}");
        assert!((i1 - i1_ref).abs() < 1e-6, "{i1} vs {i1_ref}");
    }
}
