//! Steady forces at prescribed motion: the full steady thin-film equation
//! (Delta' = 0, no time dependence in the moving frame) at any kappa.
//!
//! With `Delta' = 0` and `P_T = 0` the finite-volume equations of
//! [`crate::full`] become `G_{i+1/2} = G_{i-1/2}`: a nonlinear two-point
//! boundary-value problem in `P`, solved by Newton's method with the
//! tridiagonal Jacobian, and by continuation in kappa from the rigid
//! solution when the direct Newton iteration fails.

use serde::Serialize;
use std::f64::consts::PI;

use super::forces::{integrals, Forces};
use super::grid::{Grid, GridOptions};
use super::thin_film::Film;
use super::wall::WallLaw;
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
        film.residual(&full, y, &mut r, (&mut lo, &mut di, &mut up))?;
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
    steady_forces_on(
        &WallLaw::Winkler,
        delta,
        x_dot,
        theta_dot,
        kappa,
        epsilon,
        grid,
    )
}

/// [`steady_forces`] on a wall with any [`WallLaw`]. The `asymptotic` drags
/// are Eq. (3drag) for Winkler, and the law's first-order small-compliance
/// drags ([`super::wall::first_order_drags`]) for the others.
///
/// # Errors
/// As [`steady_forces`], and an invalid law parameter.
pub fn steady_forces_on(
    wall: &WallLaw,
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
    wall.validate()?;
    wall.check_grid(grid.n_grid)?;
    let params = Params::new(0.0, 1.0, kappa, epsilon)?;
    let grid = Grid::new(grid)?;
    let y = [delta, 0.0, 0.0, 0.0, x_dot, theta_dot];
    if wall.fields() == 2 && kappa > 0.0 {
        return steady_two_field(wall, &grid, &params, &y);
    }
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

/// Steady forces of a two-field wall law: the rigid pressure, then Newton
/// on the field rows with continuation in kappa.
fn steady_two_field(
    wall: &WallLaw,
    grid: &Grid,
    params: &Params,
    y: &[f64; 6],
) -> Result<SteadyForces> {
    let kappa = params.kappa();
    let epsilon = params.epsilon();
    let mut rigid = Film::new(grid.clone(), &params.with_kappa(0.0)?);
    rigid.kappa = 0.0;
    let nb = grid.len() - 2;
    let mut p = vec![0.0; nb];
    let mut iters = newton_pressure(&rigid, y, &mut p).ok_or(Error::NoConvergence {
        what: "steady pressure (kappa = 0)",
        iterations: 60,
        parameter: 0.0,
    })?;
    let mut film = Film::with_wall(grid.clone(), params, *wall);
    let mut zf = vec![0.0; 2 * nb];
    for i in 0..nb {
        zf[2 * i] = p[i];
    }
    let mut done = 0.0;
    let mut dk = kappa.min(1e-3);
    while done < kappa {
        let target = (done + dk).min(kappa);
        film.kappa = target;
        // guess: keep P, scale the deflection to the new compliance
        let mut trial = zf.clone();
        if done == 0.0 {
            film.static_deflections(&mut trial, y);
        } else {
            for i in 0..nb {
                trial[2 * i + 1] *= target / done;
            }
        }
        match film.newton_fields(y, &mut trial, false) {
            Some(it) => {
                iters += it;
                zf = trial;
                done = target;
                dk *= 2.0;
            }
            None => {
                dk *= 0.25;
                if dk < 1e-6 * kappa {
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
    let mut z = zf.clone();
    z.extend_from_slice(y);
    z.push(0.0);
    let forces = film.forces(&z).ok_or(Error::NoConvergence {
        what: "steady pressure (gap not positive)",
        iterations: iters,
        parameter: kappa,
    })?;
    let dmax = (0..nb).map(|i| zf[2 * i + 1].abs()).fold(0.0, f64::max);
    Ok(SteadyForces {
        full: forces,
        asymptotic: super::wall::first_order_drags(wall, y[0], y[4], y[5], kappa, epsilon),
        deflection_ratio: dmax / y[0],
        newton_iterations: iters,
    })
}

/// A steady sliding state of the full model on an incline: `Delta' = 0`,
/// constant `X_G'` and `Theta'`, all forces balanced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TerminalSliding {
    /// Terminal gap `Delta_inf` (full model).
    pub delta: f64,
    /// Terminal sliding speed `U_inf` (full model).
    pub x_dot: f64,
    /// Terminal spin (zero in the asymptotic theory; O(kappa^2) here).
    pub theta_dot: f64,
    /// The drags at that state.
    pub forces: Forces,
    /// `kappa max|P| / Delta` at that state.
    pub deflection_ratio: f64,
    /// Eq. (ssh) for comparison.
    pub asymptotic_delta: f64,
    /// Eq. (ssv) for comparison.
    pub asymptotic_x_dot: f64,
}

/// The terminal sliding state of the full model: solves
/// `(2 xi/(3 pi)) D_perp = cos(alpha)`,
/// `(sqrt(2 eps) xi/(3 pi)) (D_p_par + D_sigma_par) = -sqrt(eps/2) sin(alpha)` and
/// `D_sigma_par = 0` for `(Delta, X_G', Theta')` with the full steady drags
/// ([`steady_forces`]), by Newton's method with continuation in kappa from
/// the asymptotic state (ssh), (ssv) at small kappa.
///
/// # Errors
/// [`Error::InvalidParameter`] for `alpha` not in `(0, pi/2)` or `kappa = 0`
/// (no terminal sliding state); [`Error::NoConvergence`] if Newton fails.
pub fn terminal_sliding(params: &Params, grid: &GridOptions) -> Result<TerminalSliding> {
    terminal_sliding_on(&WallLaw::Winkler, params, grid)
}

/// [`terminal_sliding`] on a wall of law `wall` ([`steady_forces_on`]). The
/// continuation starts from Winkler's (ssh), (ssv) at small kappa, a good
/// start for the local laws with a small relaxation time; a law far from
/// Winkler's may end in [`Error::NoConvergence`].
///
/// # Errors
/// As [`terminal_sliding`].
pub fn terminal_sliding_on(
    wall: &WallLaw,
    params: &Params,
    grid: &GridOptions,
) -> Result<TerminalSliding> {
    let (sa, ca) = params.alpha().sin_cos();
    if !(sa > 0.0 && ca > 1e-12) {
        return Err(Error::InvalidParameter {
            field: "alpha",
            value: params.alpha(),
            allowed: "(0, pi/2) for a terminal sliding state",
        });
    }
    if !(params.kappa() > 0.0) {
        return Err(Error::InvalidParameter {
            field: "kappa",
            value: params.kappa(),
            allowed: "(0, inf) for a terminal sliding state",
        });
    }
    let (xi, eps) = (params.xi(), params.epsilon());
    let target = params.kappa();
    let asym = |k: f64| {
        let p = params.with_kappa(k).expect("kappa > 0 is valid");
        (
            crate::closed_form::delta_inf(&p).expect("alpha in (0, pi/2), kappa > 0"),
            crate::closed_form::u_inf(&p).expect("alpha in (0, pi/2), kappa > 0"),
        )
    };
    let resid = |x: &[f64; 3], k: f64| -> Result<([f64; 3], SteadyForces)> {
        let (d, u, om) = (x[0].exp(), x[1].exp(), x[2]);
        let f = steady_forces_on(wall, d, u, om, k, eps, grid)?;
        let scale = PI * (2.0 * eps).sqrt() * u / d.sqrt();
        Ok((
            [
                2.0 * xi / (3.0 * PI) * f.full.d_perp / ca - 1.0,
                ((2.0 * eps).sqrt() * xi / (3.0 * PI) * (f.full.d_p_par + f.full.d_sigma_par)
                    + (eps / 2.0).sqrt() * sa)
                    / ((eps / 2.0).sqrt() * sa),
                f.full.d_sigma_par / scale,
            ],
            f,
        ))
    };
    let norm = |r: &[f64; 3]| r.iter().map(|v| v * v).sum::<f64>().sqrt();
    // continuation: kappa_0 = min(kappa, 1e-3), doubling
    let mut k = target.min(1e-3);
    let (d0, u0) = asym(k);
    let mut x = [d0.ln(), u0.ln(), 0.0];
    let mut iterations = 0;
    loop {
        let mut converged = false;
        for _ in 0..40 {
            iterations += 1;
            let (r, _) = resid(&x, k)?;
            if norm(&r) < 1e-10 {
                converged = true;
                break;
            }
            // finite-difference Jacobian
            let mut jm = [[0.0; 3]; 3];
            for c in 0..3 {
                let mut xp = x;
                let e = 1e-6;
                xp[c] += e;
                let (rp, _) = resid(&xp, k)?;
                for row in 0..3 {
                    jm[row][c] = (rp[row] - r[row]) / e;
                }
            }
            let dx = solve3(&jm, &[-r[0], -r[1], -r[2]]).ok_or(Error::NoConvergence {
                what: "terminal sliding state (singular Jacobian)",
                iterations,
                parameter: k,
            })?;
            let mut lam = 1.0;
            loop {
                let xt = [x[0] + lam * dx[0], x[1] + lam * dx[1], x[2] + lam * dx[2]];
                if let Ok((rt, _)) = resid(&xt, k) {
                    if norm(&rt) < norm(&r) || lam < 1e-3 {
                        x = xt;
                        break;
                    }
                }
                lam *= 0.5;
                if lam < 1e-3 {
                    return Err(Error::NoConvergence {
                        what: "terminal sliding state (line search)",
                        iterations,
                        parameter: k,
                    });
                }
            }
        }
        if !converged {
            return Err(Error::NoConvergence {
                what: "terminal sliding state",
                iterations,
                parameter: k,
            });
        }
        if k >= target {
            break;
        }
        let next = (2.0 * k).min(target);
        // scale the guess with the asymptotic laws Delta ~ kappa^(2/5), U ~ kappa^(1/5)
        x[0] += 0.4 * (next / k).ln();
        x[1] += 0.2 * (next / k).ln();
        k = next;
    }
    let (_, f) = resid(&x, target)?;
    let (da, ua) = asym(target);
    Ok(TerminalSliding {
        delta: x[0].exp(),
        x_dot: x[1].exp(),
        theta_dot: x[2],
        forces: f.full,
        deflection_ratio: f.deflection_ratio,
        asymptotic_delta: da,
        asymptotic_x_dot: ua,
    })
}

/// `a x = b` by Cramer's rule; `None` for a singular `a`.
pub(crate) fn solve3(a: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if !(d.abs() > 1e-300) {
        return None;
    }
    let mut x = [0.0; 3];
    for c in 0..3 {
        let mut m = *a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        x[c] = det(&m) / d;
    }
    Some(x)
}
