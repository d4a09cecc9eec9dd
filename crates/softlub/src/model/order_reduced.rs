use super::{rigid_forcing, Model};
use crate::params::Params;
use crate::solve::ModelKind;

/// Eq. (tdirect) in "order-reduced" (Landau–Lifshitz) form (physics notes §4):
/// the accelerations inside the O(kappa) brackets are replaced by their
/// zeroth-order (rigid-wall) values. Consistent with (tdirect) to O(kappa),
/// with no mass matrix and therefore no `m_z = 0` singularity; it keeps the
/// other nonlinear terms (e.g. `-21 Delta'^2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderReduced {
    params: Params,
    trig: (f64, f64),
}

impl OrderReduced {
    /// The order-reduced model for these parameters.
    pub fn new(params: Params) -> Self {
        Self {
            params,
            trig: params.alpha().sin_cos(),
        }
    }
}

impl Model for OrderReduced {
    fn kind(&self) -> ModelKind {
        ModelKind::OrderReduced
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3] {
        self.accelerations(y)
    }
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3] {
        let p = &self.params;
        let a0 = rigid_forcing(p, self.trig, y);
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let d25 = d * d * d.sqrt();
        let d35 = d25 * d;
        let (k, xi, eps) = (p.kappa(), p.xi(), p.epsilon());
        let slip = td - xd;
        [
            a0[0]
                - (k * xi / 4.0)
                    * (21.0 * dd * dd / (d35 * d) - slip * slip / d35 - 7.5 * a0[0] / d35),
            a0[1]
                - (k * eps * xi / 6.0)
                    * ((4.75 * dd * xd - dd * td) / d35 + 0.5 * (a0[2] - a0[1]) / d25),
            a0[2]
                - (k * eps * xi / 3.0)
                    * ((4.75 * dd * td - dd * xd) / d35 + 0.5 * (a0[1] - a0[2]) / d25),
        ]
    }
}
