use super::{rigid_forcing, Model};
use crate::params::Params;
use crate::solve::ModelKind;

/// The rigid-wall equations of Appendix A (kappa = 0):
///
/// `Delta'' + xi Delta' / Delta^(3/2) + cos(alpha) = 0`,
/// `X_G'' + (2 eps xi / 3) X_G' / sqrt(Delta) - sqrt(eps/2) sin(alpha) = 0`,
/// `Theta'' + (4 eps xi / 3) Theta' / sqrt(Delta) = 0`.
///
/// The `kappa` of the parameters is ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rigid {
    params: Params,
    trig: (f64, f64),
}

impl Rigid {
    /// The rigid-wall model for these parameters (kappa ignored).
    pub fn new(params: Params) -> Self {
        Self {
            params,
            trig: params.alpha().sin_cos(),
        }
    }

    /// The terminal velocities `[Delta', X_G', Theta']` at the gap
    /// `delta > 0`: where the rigid lubrication drag of each equation (see
    /// [`Rigid`]) balances gravity, `Delta' = -cos(alpha) Delta^(3/2) / xi`,
    /// `X_G' = sqrt(eps/2) sin(alpha) sqrt(Delta) / ((2/3) eps xi)`,
    /// `Theta' = 0`. Each equation is linear in its own velocity, so each is
    /// `-f(0) / (df/dv)` of the forcing itself.
    pub fn terminal_velocities(&self, delta: f64) -> [f64; 3] {
        let rest = self.accelerations_at_rest(delta);
        let unit = self.forcing(&[delta, 0.0, 0.0, 1.0, 1.0, 1.0]);
        std::array::from_fn(|i| -rest[i] / (unit[i] - rest[i]))
    }

    /// The gravitational accelerations `[Delta'', X_G'', Theta'']` at rest
    /// at the gap `delta > 0`.
    pub fn accelerations_at_rest(&self, delta: f64) -> [f64; 3] {
        self.forcing(&[delta, 0.0, 0.0, 0.0, 0.0, 0.0])
    }
}

impl Model for Rigid {
    fn kind(&self) -> ModelKind {
        ModelKind::Rigid
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3] {
        rigid_forcing(&self.params, self.trig, y)
    }
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3] {
        self.forcing(y)
    }
    fn has_jacobian(&self) -> bool {
        true
    }
    /// The derivatives of the three equations of Appendix A (see [`Rigid`])
    /// with respect to `Delta` and the velocities, term by term.
    fn jacobian(&self, y: &[f64; 6]) -> [[f64; 6]; 6] {
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let (xi, eps) = (self.params.xi(), self.params.epsilon());
        let g = &crate::geometry::CYLINDER;
        let (cx, ct) = (g.sliding_drag * eps * xi, g.spin_drag * eps * xi);
        let inv_d = 1.0 / d;
        let inv_sq = inv_d * d.sqrt(); // D^(-1/2)
        let d_m15 = inv_d * inv_sq;
        [
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [
                1.5 * xi * dd * d_m15 * inv_d,
                0.0,
                0.0,
                -xi * d_m15,
                0.0,
                0.0,
            ],
            [0.5 * cx * xd * d_m15, 0.0, 0.0, 0.0, -cx * inv_sq, 0.0],
            [0.5 * ct * td * d_m15, 0.0, 0.0, 0.0, 0.0, -ct * inv_sq],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The terminal velocities are the closed forms of the doc comment, and
    /// the forcing vanishes there (to rounding).
    #[test]
    fn terminal_velocities_balance_gravity() {
        for (alpha, xi, eps, delta) in [
            (0.3, 2.0, 0.2, 0.7),
            (1.2, 0.1, 0.05, 3.0),
            (0.0, 5.0, 0.1, 1e-2),
        ] {
            let m = Rigid::new(Params::new(alpha, xi, 0.1, eps).unwrap());
            let v = m.terminal_velocities(delta);
            let dd = -alpha.cos() * delta.powf(1.5) / xi;
            let xd = (eps / 2.0).sqrt() * alpha.sin() * delta.sqrt() / (2.0 / 3.0 * eps * xi);
            assert!((v[0] - dd).abs() <= 1e-14 * dd.abs(), "{v:?} vs {dd}");
            assert!(
                (v[1] - xd).abs() <= 1e-14 * xd.abs().max(1e-300),
                "{v:?} vs {xd}"
            );
            assert_eq!(v[2], 0.0);
            let f = m.forcing(&[delta, 0.0, 0.0, v[0], v[1], v[2]]);
            for (fi, gi) in f.iter().zip(m.accelerations_at_rest(delta)) {
                assert!(fi.abs() <= 1e-14 * gi.abs().max(1.0), "{f:?}");
            }
        }
    }

    /// The closed-form Jacobian agrees with central differences of the
    /// accelerations to 1e-6 relative over a grid of states and parameters.
    #[test]
    fn jacobian_matches_central_differences() {
        for (alpha, xi, eps) in [(0.3, 2.0, 0.2), (1.2, 0.1, 0.05), (0.0, 5.0, 0.1)] {
            let m = Rigid::new(Params::new(alpha, xi, 0.1, eps).unwrap());
            for y in [
                [0.9, 0.0, 0.0, -0.3, 1.7, 0.4],
                [1e-3, 2.0, -1.0, -1e-4, 0.2, -3.0],
                [4.0, 0.0, 0.0, 2.0, -1.0, 0.0],
            ] {
                crate::model::assert_jacobian_matches_central_differences(&m, &y);
            }
        }
    }
}
