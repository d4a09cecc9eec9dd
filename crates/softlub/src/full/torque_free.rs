//! The torque-free spin: for a given gap and sliding speed, the spin
//! `Theta'` at which the steady shear torque `D_sigma_par` vanishes
//! (a free cylinder sliding steadily near a soft wall rotates at this rate).
//!
//! At small compliance (`docs/wall-laws.md`, "Torque-free spin"):
//! Winkler `Theta' = -(21/256) kappa^2 X_G'^3 / Delta^5` (second order in
//! kappa: the first-order torque vanishes by symmetry), the cube of the
//! speed as found by Rallabandi et al. (Phys. Rev. Fluids 2, 074102, 2017);
//! Kelvin–Voigt `Theta' = -(5/16) kappa tau X_G'^3 / Delta^3` (first order).

use serde::Serialize;

use super::grid::GridOptions;
use super::steady::{steady_forces_on, SteadyForces};
use super::wall::WallLaw;
use crate::error::{Error, Result};

/// The torque-free steady state at a prescribed gap and speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TorqueFree {
    /// The spin `Theta'` at which `D_sigma_par = 0`.
    pub theta_dot: f64,
    /// The steady drags at that spin.
    pub forces: SteadyForces,
    /// Secant iterations used.
    pub iterations: usize,
}

/// Small-compliance torque-free spin of a law, where it is known in closed
/// form (Winkler at `O(kappa^2)`, Kelvin–Voigt at `O(kappa tau)`); `None`
/// for the other laws.
pub fn torque_free_small_compliance(
    wall: &WallLaw,
    delta: f64,
    x_dot: f64,
    kappa: f64,
) -> Option<f64> {
    match *wall {
        WallLaw::Winkler => Some(-21.0 / 256.0 * kappa * kappa * x_dot.powi(3) / delta.powi(5)),
        WallLaw::KelvinVoigt { tau } => {
            Some(-5.0 / 16.0 * kappa * tau * x_dot.powi(3) / delta.powi(3))
        }
        _ => None,
    }
}

/// Find the torque-free spin by the secant method on the full steady drags
/// ([`steady_forces_on`]), starting from the rigid slope
/// `dD_sigma_par / dTheta' = -pi sqrt(2 eps) / sqrt(Delta)`.
///
/// # Errors
/// As [`steady_forces_on`]; [`Error::NoConvergence`] if the secant
/// iteration does not converge in 30 steps.
pub fn torque_free(
    wall: &WallLaw,
    delta: f64,
    x_dot: f64,
    kappa: f64,
    epsilon: f64,
    grid: &GridOptions,
) -> Result<TorqueFree> {
    let f = |om: f64| steady_forces_on(wall, delta, x_dot, om, kappa, epsilon, grid);
    let slope0 = -std::f64::consts::PI * (2.0 * epsilon).sqrt() / delta.max(1e-300).sqrt();
    let mut a = 0.0;
    let mut fa = f(a)?;
    let scale = slope0.abs() * (1.0 + x_dot.abs());
    let mut b = -fa.full.d_sigma_par / slope0;
    if fa.full.d_sigma_par.abs() <= 1e-15 * scale {
        return Ok(TorqueFree {
            theta_dot: a,
            forces: fa,
            iterations: 0,
        });
    }
    for it in 1..=30 {
        let fb = f(b)?;
        let (ga, gb) = (fa.full.d_sigma_par, fb.full.d_sigma_par);
        if gb.abs() <= 1e-14 * scale || (b - a).abs() <= 1e-15 * (1.0 + b.abs()) {
            return Ok(TorqueFree {
                theta_dot: b,
                forces: fb,
                iterations: it,
            });
        }
        let slope = if gb != ga {
            (gb - ga) / (b - a)
        } else {
            slope0
        };
        let next = b - gb / slope;
        a = b;
        fa = fb;
        b = next;
        if !b.is_finite() {
            break;
        }
    }
    Err(Error::NoConvergence {
        what: "torque-free spin (secant on D_sigma_par)",
        iterations: 30,
        parameter: kappa,
    })
}
