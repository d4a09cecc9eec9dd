//! A local standard linear solid, `d + tau d_T = kappa_d P + tau kappa_u P_T`,
//! with `d_T` and `P_T` at a fixed material point of the wall (fixed `X`).
//!
//! Kelvin–Voigt is `kappa_u = 0`, `kappa_d = kappa`; the poroelastic wall of
//! section V relaxes from the undrained compliance `kappa_u = beta_m kappa / phi`
//! (fast loading, `tau_p -> inf`) to the drained one `kappa_d = (1 - phi) kappa`
//! (slow loading, `tau_p -> 0`). In the frame of the cylinder,
//! `f_T|_X = f_T|_s - X_G' f_s`; with `w_i d_T|_s = R_i` (the fluid volume
//! balance of the node) the law becomes the row
//! `tau kappa_u w_i P_T|_s = w_i (d - kappa_d P) + tau (R_i - X_G' w_i (d_s - kappa_u P_s))`,
//! divided by `1 + tau` so that both `tau = 0` (algebraic, `d = kappa_d P`,
//! Winkler with `kappa_d`) and large `tau` stay well scaled.

use super::{LocalLaw, RowInput};

/// Standard linear solid (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StandardSolid {
    /// Relaxed (long-time) compliance `kappa_d`.
    pub kappa_d: f64,
    /// Instantaneous (short-time) compliance `kappa_u`.
    pub kappa_u: f64,
    /// Relaxation time.
    pub tau: f64,
}

impl StandardSolid {
    /// Kelvin–Voigt: `d + tau d_T = kappa P`.
    pub fn kelvin_voigt(kappa: f64, tau: f64) -> Self {
        Self {
            kappa_d: kappa,
            kappa_u: 0.0,
            tau,
        }
    }

    /// Poroelastic relaxation between the limits of section V.
    pub fn poroelastic(kappa: f64, tau_p: f64, phi: f64, beta_m: f64) -> Self {
        Self {
            kappa_d: (1.0 - phi) * kappa,
            kappa_u: beta_m * kappa / phi,
            tau: tau_p,
        }
    }
}

impl LocalLaw for StandardSolid {
    fn mass(&self) -> f64 {
        self.tau * self.kappa_u / (1.0 + self.tau)
    }
    fn row(&self, x: &RowInput) -> f64 {
        let adv = x.x_dot * (x.w_ds - self.kappa_u * x.w_ps);
        (x.w * (x.d - self.kappa_d * x.p) + self.tau * (x.r - adv)) / (1.0 + self.tau)
    }
    fn static_deflection(&self, p: f64, _p_ss: f64) -> f64 {
        self.kappa_d * p
    }
}
