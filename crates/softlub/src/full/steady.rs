//! Steady forces at prescribed motion: the full steady thin-film equation
//! (Delta' = 0, no time dependence in the moving frame) at any kappa.
//!
//! With `Delta' = 0` and `P_T = 0` the finite-volume equations of
//! [`crate::full`] become `G_{i+1/2} = G_{i-1/2}`: a nonlinear two-point
//! boundary-value problem in `P`, solved by Newton's method with the
//! tridiagonal Jacobian, and by continuation in kappa from the rigid
//! solution when the direct Newton iteration fails.

use serde::Serialize;

use super::forces::{integrals, Forces};
use super::grid::{Grid, GridOptions};
use super::thin_film::Film;
use crate::error::{check, finite, Error, Result};
use crate::params::Params;

/// Full and first-order asymptotic steady drags, side by side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyForces {
    /// Drags from the full steady thin-film equation.
    #[serde(flatten)]
    pub full: Forces,
    /// Eq. (3drag) at the same motion (accelerations and Delta' zero).
    pub asymptotic: Forces,
    /// Largest wall deflection over the gap, `kappa max|P| / Delta`.
    pub deflection_ratio: f64,
    /// Newton iterations used (all continuation steps).
    pub newton_iterations: usize,
}

/// Solve `R(P; y) = 0` for the interior pressures by Newton's method
/// (used for steady motion, and for consistent quasi-static pressures).
/// `p` holds the initial guess and receives the solution. Returns the number
/// of iterations, or `None` if Newton failed.
pub(crate) fn newton_pressure(film: &Film, y: &[f64], p: &mut [f64]) -> Option<usize> {
    let n = film.n();
    let mut full = Vec::with_capacity(n + 2);
    let mut r = vec![0.0; n];
    let (mut lo, mut di, mut up) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let scale: f64 = 1.0 + y[3].abs() + (y[4] - y[5]).abs();
    for it in 0..60 {
        film.full_pressure(p, y, &mut full);
        film.residual(&full, y, &mut r, Some((&mut lo, &mut di, &mut up)))?;
        // Newton: J dp = -r, Thomas
        let mut cp = vec![0.0; n];
        let mut piv = vec![0.0; n];
        for i in 0..n {
            let m = if i == 0 {
                di[0]
            } else {
                di[i] - lo[i] * cp[i - 1]
            };
            if !(m.abs() > 1e-300) {
                return None;
            }
            piv[i] = m;
            cp[i] = up[i] / m;
        }
        let mut dp: Vec<f64> = r.iter().map(|v| -v).collect();
        dp[0] /= piv[0];
        for i in 1..n {
            dp[i] = (dp[i] - lo[i] * dp[i - 1]) / piv[i];
        }
        for i in (0..n - 1).rev() {
            dp[i] -= cp[i] * dp[i + 1];
        }
        let step = dp.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let pmax = p.iter().map(|v| v.abs()).fold(0.0, f64::max);
        // damped update: keep the gap positive
        let mut lam = 1.0;
        loop {
            let trial: Vec<f64> = p.iter().zip(&dp).map(|(a, b)| a + lam * b).collect();
            film.full_pressure(&trial, y, &mut full);
            if film.min_gap(&full, y[0]) > 0.0 && trial.iter().all(|v| v.is_finite()) {
                p.copy_from_slice(&trial);
                break;
            }
            lam *= 0.5;
            if lam < 1e-4 {
                return None;
            }
        }
        if lam == 1.0 && step <= 1e-13 * (scale + pmax) {
            return Some(it + 1);
        }
    }
    None
}

/// The drags for steady prescribed motion (`Delta' = 0`, constant `X_G'`
/// and `Theta'`) from the full steady thin-film equation, with Eq. (3drag)
/// beside them.
///
/// # Errors
/// [`Error::InvalidParameter`] naming `delta` (<= 0), `x_dot`/`theta_dot`
/// (non-finite), `kappa` (< 0), `epsilon` (outside (0, 1)) or a grid field;
/// [`Error::NoConvergence`] if Newton fails even with continuation in kappa
/// (no steady solution with a positive gap, or too coarse a grid).
///
/// # Example
/// ```
/// use softlub::full::{steady_forces, GridOptions};
/// let f = steady_forces(1.0, 1.0, 0.0, 1e-3, 0.1, &GridOptions::default())?;
/// // normal lift of a sliding cylinder, 3 pi kappa / 8 at small kappa (3drag)
/// assert!((f.full.d_perp / 1e-3 - 3.0 * std::f64::consts::PI / 8.0).abs() < 2e-3);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn steady_forces(
    delta: f64,
    x_dot: f64,
    theta_dot: f64,
    kappa: f64,
    epsilon: f64,
    grid: &GridOptions,
) -> Result<SteadyForces> {
    check("delta", delta, "(0, inf)", |d| d > 0.0)?;
    finite("x_dot", x_dot, "finite")?;
    finite("theta_dot", theta_dot, "finite")?;
    let params = Params::new(0.0, 1.0, kappa, epsilon)?;
    let grid = Grid::new(grid)?;
    let y = [delta, 0.0, 0.0, 0.0, x_dot, theta_dot];
    let mut film = Film::new(grid, &params);
    let n = film.n();
    // rigid solution first (linear: one Newton step)
    film.kappa = 0.0;
    let mut p = vec![0.0; n];
    let mut iters = newton_pressure(&film, &y, &mut p).ok_or(Error::NoConvergence {
        what: "steady pressure (kappa = 0)",
        iterations: 60,
        parameter: 0.0,
    })?;
    // continuation in kappa
    let mut done = 0.0;
    let mut dk = kappa;
    while done < kappa {
        let target = (done + dk).min(kappa);
        film.kappa = target;
        let mut trial = p.clone();
        match newton_pressure(&film, &y, &mut trial) {
            Some(it) => {
                iters += it;
                p = trial;
                done = target;
                dk *= 2.0;
            }
            None => {
                dk *= 0.25;
                if dk < 1e-6 * kappa.max(1e-300) {
                    return Err(Error::NoConvergence {
                        what: "steady pressure (continuation in kappa)",
                        iterations: iters,
                        parameter: target,
                    });
                }
            }
        }
    }
    film.kappa = kappa;
    let mut full = Vec::with_capacity(n + 2);
    film.full_pressure(&p, &y, &mut full);
    let ints = integrals(&film.grid, &full, kappa, &y).ok_or(Error::NoConvergence {
        what: "steady pressure (gap not positive)",
        iterations: iters,
        parameter: kappa,
    })?;
    let pmax = full.iter().map(|v| v.abs()).fold(0.0, f64::max);
    Ok(SteadyForces {
        full: Forces::from_integrals(&ints, epsilon),
        asymptotic: Forces::asymptotic(delta, [0.0, x_dot, theta_dot], [0.0; 3], kappa, epsilon),
        deflection_ratio: kappa * pmax / delta,
        newton_iterations: iters,
    })
}
