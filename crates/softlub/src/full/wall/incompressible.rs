//! The thin bonded incompressible layer: `d = -kappa P_XX`.
//!
//! A layer of thickness `h_s` and shear modulus `mu`, bonded to a rigid
//! substrate, with Poisson ratio 1/2 and `h_s` small against the contact
//! length, moves its surface towards the cylinder by `(h_s^3 / (3 mu)) p_xx`
//! (lubrication theory in the layer, zero shear stress at the fluid side). In
//! the paper's scaling this is `d = -kappa P_XX` with the incompressible
//! compliance `kappa = h_s^3 eta c / (3 sqrt(2) mu r^4 eps^(7/2))`, that is
//! `(2 mu + lambda) / (3 mu) (h_s / l)^2` times the compressible one, with
//! `l = r sqrt(2 eps)` the contact length (`docs/wall-laws.md`).

use super::{LocalLaw, RowInput};

/// `d = -kappa P_XX` (algebraic law row `w d + kappa w P_ss = 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Incompressible {
    /// The incompressible compliance.
    pub kappa: f64,
}

impl LocalLaw for Incompressible {
    fn mass(&self) -> f64 {
        0.0
    }
    fn row(&self, x: &RowInput) -> f64 {
        x.w * x.d + self.kappa * x.w_pss
    }
    fn static_deflection(&self, _p: f64, p_ss: f64) -> f64 {
        -self.kappa * p_ss
    }
}
