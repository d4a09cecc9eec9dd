//! First-order (small-compliance) steady drags of each local law, in closed
//! form (`docs/wall-laws.md`, "Small-compliance forces").
//!
//! Steady motion at gap `Delta`, `W = Theta' - X_G'`, `V = X_G' + Theta'`,
//! `Delta' = 0`. With `P = P0 + kappa P1` (P0 the rigid pressure (tiltpres))
//! and `kappa delta0` the law's steady deflection under `P0`, the steady
//! flux balance gives the lift
//! `D_perp / kappa = int (3 s delta0 P0_s / h - 6 W s delta0 / h^3) ds`, `h = Delta + s^2`,
//! which is `3 pi W^2 / (8 Delta^(7/2))` for Winkler (Eq. (3drag)) and
//! `45 pi W^2 / (16 Delta^(9/2))` for the incompressible layer. A
//! Kelvin–Voigt wall deflects by `delta0 = P0 + a P0_s + a^2 P0_ss + ...`,
//! `a = tau X_G'` (the steady form `D - tau X_G' D_s = P` of the law): the odd
//! terms give tangential drags at first order in `tau`, the even ones correct
//! the lift at `O(tau^2)`.

use std::f64::consts::PI;

use super::WallLaw;
use crate::full::Forces;

/// Rigid drags (Appendix A) plus the law's first-order steady correction.
/// For the Kelvin–Voigt and poroelastic laws the correction is the expansion
/// in `a = tau X_G'` to `O(a^2)` (valid for `a^2 << Delta`); for the bonded
/// layer the lift is a quadrature of the kernel (no tangential drag at first
/// order).
pub fn first_order_drags(
    wall: &WallLaw,
    delta: f64,
    x_dot: f64,
    theta_dot: f64,
    kappa: f64,
    epsilon: f64,
) -> Forces {
    let rigid = Forces::asymptotic(delta, [0.0, x_dot, theta_dot], [0.0; 3], 0.0, epsilon);
    let c = match *wall {
        WallLaw::Winkler => winkler(delta, x_dot, theta_dot, epsilon),
        WallLaw::Incompressible => incompressible(delta, x_dot, theta_dot),
        WallLaw::KelvinVoigt { tau } => kelvin_voigt(delta, x_dot, theta_dot, tau, epsilon),
        WallLaw::Layer { thickness, poisson } => Forces {
            // an even kernel keeps the parity of Winkler's: no tangential drag
            d_perp: super::layer_grid::layer_first_order_lift(delta, theta_dot - x_dot, |k| {
                super::layer::layer_kernel(k * thickness, poisson)
            }),
            d_p_par: 0.0,
            d_sigma_par: 0.0,
        },
        WallLaw::Poroelastic { tau_p, phi, beta_m } => {
            let (kd, ku) = (1.0 - phi, beta_m / phi);
            let a = winkler(delta, x_dot, theta_dot, epsilon);
            let b = kelvin_voigt(delta, x_dot, theta_dot, tau_p, epsilon);
            Forces {
                d_perp: ku * a.d_perp + (kd - ku) * b.d_perp,
                d_p_par: ku * a.d_p_par + (kd - ku) * b.d_p_par,
                d_sigma_par: ku * a.d_sigma_par + (kd - ku) * b.d_sigma_par,
            }
        }
    };
    Forces {
        d_perp: rigid.d_perp + kappa * c.d_perp,
        d_p_par: rigid.d_p_par + kappa * c.d_p_par,
        d_sigma_par: rigid.d_sigma_par + kappa * c.d_sigma_par,
    }
}

/// Winkler: Eq. (3drag) at steady motion, per unit kappa.
fn winkler(delta: f64, x_dot: f64, theta_dot: f64, epsilon: f64) -> Forces {
    let a = Forces::asymptotic(delta, [0.0, x_dot, theta_dot], [0.0; 3], 1.0, epsilon);
    let r = Forces::asymptotic(delta, [0.0, x_dot, theta_dot], [0.0; 3], 0.0, epsilon);
    Forces {
        d_perp: a.d_perp - r.d_perp,
        d_p_par: a.d_p_par - r.d_p_par,
        d_sigma_par: a.d_sigma_par - r.d_sigma_par,
    }
}

/// Incompressible layer, per unit kappa: lift `45 pi W^2 / (16 Delta^(9/2))`,
/// no first-order tangential drag (parity).
fn incompressible(delta: f64, x_dot: f64, theta_dot: f64) -> Forces {
    let w = theta_dot - x_dot;
    Forces {
        d_perp: 45.0 * PI * w * w / (16.0 * delta.powf(4.5)),
        d_p_par: 0.0,
        d_sigma_par: 0.0,
    }
}

/// Kelvin–Voigt, per unit kappa, to `O(a^2)` in `a = tau X_G'`:
/// lift `3 pi W^2 / (8 Delta^(7/2)) - a^2 45 pi W^2 / (16 Delta^(9/2))`,
/// `D_p_par = sqrt(2 eps) a 9 pi W^2 / (16 Delta^(7/2))`,
/// `D_sigma_par = -sqrt(eps/2) a pi (15 W^2 + 5 V W) / (16 Delta^(7/2))`.
fn kelvin_voigt(delta: f64, x_dot: f64, theta_dot: f64, tau: f64, epsilon: f64) -> Forces {
    let w = theta_dot - x_dot;
    let v = theta_dot + x_dot;
    let a = tau * x_dot;
    let d72 = delta.powf(3.5);
    let inc = incompressible(delta, x_dot, theta_dot);
    Forces {
        d_perp: 3.0 * PI * w * w / (8.0 * d72) - a * a * inc.d_perp,
        d_p_par: (2.0 * epsilon).sqrt() * a * 9.0 * PI * w * w / (16.0 * d72),
        d_sigma_par: -(epsilon / 2.0).sqrt() * a * PI * (15.0 * w * w + 5.0 * v * w) / (16.0 * d72),
    }
}
