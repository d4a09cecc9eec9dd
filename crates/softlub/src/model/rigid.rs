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
}
