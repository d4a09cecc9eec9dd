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
