//! DOP853: the explicit Runge–Kutta pair of order 8(5,3) of Dormand & Prince
//! with Hairer's error estimator and 7th-order dense output, specialised to a
//! fixed-size state `[f64; N]` (no allocation per step).
//!
//! The right-hand side may refuse a stage state (return `false`): the step is
//! then rejected and shortened. This is how the driver keeps every stage on the
//! admissible side of a singular height (det M = 0) or of `Delta = 0`, so that
//! the solution never steps across a singularity and no NaN is ever formed.
//!
//! ## Reference
//! E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., section II.10 (code DOP853).

#![allow(clippy::needless_range_loop)] // index loops over small fixed arrays read like the formulas

use super::dop853_stages::{error_terms, stage_state};
use super::dop853_tableau::{C, D};
use crate::error::{Error, Result};

/// A right-hand side `dy/dt = f(t, y)` on `[f64; N]`.
pub trait OdeRhs<const N: usize> {
    /// Evaluate `dy = f(t, y)`. Return `false` if `y` lies outside the domain
    /// of the model (the step is then rejected and shortened).
    fn eval(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> bool;
    /// Write the Jacobian `df/dy` at `(t, y)` (row `i`: derivatives of
    /// `f_i`) into `jac` and return `true`, or return `false` (the default)
    /// to let a stiff integrator difference [`OdeRhs::eval`] itself.
    fn jacobian(&mut self, t: f64, y: &[f64; N], jac: &mut [[f64; N]; N]) -> bool {
        let _ = (t, y, jac);
        false
    }
}

impl<const N: usize, F: FnMut(f64, &[f64; N], &mut [f64; N]) -> bool> OdeRhs<N> for F {
    fn eval(&mut self, t: f64, y: &[f64; N], dy: &mut [f64; N]) -> bool {
        self(t, y, dy)
    }
}

pub(super) const SAFETY: f64 = 0.9;

/// `x^(-1/8)` with three square roots (cheaper than `powf`).
#[inline]
pub(super) fn inv_eighth_root(x: f64) -> f64 {
    1.0 / x.sqrt().sqrt().sqrt()
}
pub(super) const MIN_FACTOR: f64 = 0.2;
pub(super) const MAX_FACTOR: f64 = 10.0;
/// Factor from an accepted step (error norm `err < 1`) to the next:
/// Hairer's `0.9 err^(-1/8)` within [`MAX_FACTOR`], and no growth right
/// after a rejection.
#[inline]
pub(super) fn accepted_factor(err: f64, rejected: bool) -> f64 {
    let factor = if err == 0.0 {
        MAX_FACTOR
    } else {
        (SAFETY * inv_eighth_root(err)).min(MAX_FACTOR)
    };
    if rejected {
        factor.min(1.0)
    } else {
        factor
    }
}
/// Step shrink factor when a stage leaves the domain.
pub(super) const DOMAIN_FACTOR: f64 = 0.25;

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counters {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations (including those for Jacobians).
    pub rhs_evals: usize,
    /// Jacobian evaluations (always 0 for the explicit DOP853).
    pub jac_evals: usize,
}

impl std::ops::Add for Counters {
    type Output = Counters;
    fn add(self, o: Counters) -> Counters {
        Counters {
            steps: self.steps + o.steps,
            rejected: self.rejected + o.rejected,
            rhs_evals: self.rhs_evals + o.rhs_evals,
            jac_evals: self.jac_evals + o.jac_evals,
        }
    }
}

/// The moving state of a DOP853 integration (the problem is the [`OdeRhs`]).
#[derive(Debug, Clone)]
pub struct Dop853<const N: usize> {
    pub(super) rtol: f64,
    pub(super) atol: f64,
    pub(super) t: f64,
    pub(super) y: [f64; N],
    pub(super) f: [f64; N],
    pub(super) h: f64,
    pub(super) t_old: f64,
    pub(super) y_old: [f64; N],
    pub(super) f_old: [f64; N],
    pub(super) k: [[f64; N]; 16],
    pub(super) dense: [[f64; N]; 7],
    pub(super) dense_ready: bool,
    /// State of the last stage (c = 1) of the last attempted step.
    pub(super) y_stage12: [f64; N],
    /// Stiffness indicator `h |lambda|` of the last accepted step.
    pub(super) h_lambda: f64,
    /// Counters so far.
    pub counters: Counters,
}

impl<const N: usize> Dop853<N> {
    /// Start at `(t0, y0)` with tolerances `rtol`, `atol`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `y0` is outside the model's domain.
    pub fn new(
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t0: f64,
        y0: [f64; N],
        rtol: f64,
        atol: f64,
    ) -> Result<Self> {
        let mut f = [0.0; N];
        if !rhs.eval(t0, &y0, &mut f) || f.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: "initial state",
                value: y0[0],
                allowed: "inside the model's domain (finite forces, det M != 0)",
            });
        }
        let mut s = Self::resume(t0, y0, f, rtol, atol, 0.0);
        s.counters.rhs_evals = 1;
        s.h = s.initial_step(rhs);
        Ok(s)
    }

    /// Go on from `(t, y)` with the derivative `f` there (already evaluated,
    /// so no right-hand side is counted) and the first step `h`: the explicit
    /// method taking over from another integrator at a state it reached.
    pub(super) fn resume(t: f64, y: [f64; N], f: [f64; N], rtol: f64, atol: f64, h: f64) -> Self {
        Self {
            rtol,
            atol,
            t,
            y,
            f,
            h,
            t_old: t,
            y_old: y,
            f_old: f,
            k: [[0.0; N]; 16],
            dense: [[0.0; N]; 7],
            dense_ready: false,
            y_stage12: y,
            h_lambda: 0.0,
            counters: Counters::default(),
        }
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state.
    pub fn y(&self) -> &[f64; N] {
        &self.y
    }
    /// Derivative at the current state.
    pub fn f(&self) -> &[f64; N] {
        &self.f
    }
    /// Start of the last accepted step.
    pub fn t_old(&self) -> f64 {
        self.t_old
    }
    /// State at the start of the last accepted step.
    pub fn y_old(&self) -> &[f64; N] {
        &self.y_old
    }
    /// Step size proposed for the next step.
    pub fn h(&self) -> f64 {
        self.h
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    /// Hairer's starting step (as in SciPy's `select_initial_step`).
    fn initial_step(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized)) -> f64 {
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..N {
            let sc = self.atol + self.rtol * self.y[i].abs();
            d0 += (self.y[i] / sc).powi(2);
            d1 += (self.f[i] / sc).powi(2);
        }
        let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        loop {
            let mut y1 = self.y;
            for i in 0..N {
                y1[i] += h0 * self.f[i];
            }
            let mut f1 = [0.0; N];
            self.counters.rhs_evals += 1;
            if rhs.eval(self.t + h0, &y1, &mut f1) && f1.iter().all(|v| v.is_finite()) {
                let mut d2 = 0.0;
                for i in 0..N {
                    let sc = self.atol + self.rtol * self.y[i].abs();
                    d2 += ((f1[i] - self.f[i]) / sc).powi(2);
                }
                let d2 = (d2 / N as f64).sqrt() / h0;
                let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
                    (h0 * 1e-3).max(1e-6)
                } else {
                    (0.01 / d1.max(d2)).powf(1.0 / 8.0)
                };
                return (100.0 * h0).min(h1);
            }
            h0 *= DOMAIN_FACTOR;
            if h0 < 1e-300 {
                return 1e-12;
            }
        }
    }

    /// Evaluate the 12 stages and the new solution for step `h`; `None` if a
    /// stage left the domain. Returns `(y_new, f_new)` and leaves stages in `k`.
    fn try_step(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        h: f64,
    ) -> Option<([f64; N], [f64; N])> {
        self.k[0] = self.f;
        for s in 1..12 {
            let ys = stage_state(s, &self.y, &self.k, h);
            let mut ks = [0.0; N];
            self.counters.rhs_evals += 1;
            // Non-finite stage values need no check here: they make the error
            // norm NaN, which rejects the step.
            if !rhs.eval(self.t + C[s] * h, &ys, &mut ks) {
                return None;
            }
            self.k[s] = ks;
            if s == 11 {
                self.y_stage12 = ys;
            }
        }
        let y_new = stage_state(12, &self.y, &self.k, h);
        let mut f_new = [0.0; N];
        self.counters.rhs_evals += 1;
        if !rhs.eval(self.t + h, &y_new, &mut f_new)
            || f_new.iter().chain(&y_new).any(|v| !v.is_finite())
        {
            return None;
        }
        self.k[12] = f_new;
        Some((y_new, f_new))
    }

    /// Hairer's error norm of the last trial step (NaN if a stage was not finite).
    fn error_norm(&self, h: f64, y_new: &[f64; N]) -> f64 {
        let (mut e5, mut e3) = (0.0, 0.0);
        for i in 0..N {
            let sc = self.scale(self.y[i], y_new[i]);
            let (a5, a3) = error_terms(&self.k, i);
            e5 += (a5 / sc).powi(2);
            e3 += (a3 / sc).powi(2);
        }
        let denom = e5 + 0.01 * e3;
        if denom == 0.0 {
            0.0
        } else {
            h.abs() * e5 / (denom * N as f64).sqrt()
        }
    }

    /// Hairer's stiffness indicator `h |lambda|`, estimated from the last two
    /// stages at `c = 1` (stage 12 and the new solution):
    /// `h ||f(y_new) - k_12|| / ||y_new - Y_12||` (DOP853, section IV.2 of
    /// Hairer & Wanner II). The stability boundary of DOP853 is near 6.1.
    fn stiffness_indicator(&self, h: f64, y_new: &[f64; N], f_new: &[f64; N]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..N {
            num += (f_new[i] - self.k[11][i]).powi(2);
            den += (y_new[i] - self.y_stage12[i]).powi(2);
        }
        if den > 0.0 {
            h.abs() * (num / den).sqrt()
        } else {
            0.0
        }
    }

    /// Stiffness indicator `h |lambda|` of the last accepted step (0 before
    /// the first): values above about 6.1 mean the step size is limited by
    /// stability, not accuracy.
    pub fn h_lambda(&self) -> f64 {
        self.h_lambda
    }

    /// Take one accepted step, never beyond `t_bound` and never longer than `h_max`.
    ///
    /// # Errors
    /// [`Error::StepSizeTooSmall`] when the step falls below round-off.
    pub fn step(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t_bound: f64,
        h_max: f64,
    ) -> Result<()> {
        let mut h = self.h.min(h_max);
        let mut rejected = false;
        loop {
            let min_step = 10.0 * (self.t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            if h < min_step {
                return Err(Error::StepSizeTooSmall { t: self.t, h });
            }
            let mut t_new = self.t + h;
            if t_new >= t_bound {
                t_new = t_bound;
            }
            let h_try = t_new - self.t;
            match self.try_step(rhs, h_try) {
                None => {
                    self.counters.rejected += 1;
                    rejected = true;
                    h = h_try * DOMAIN_FACTOR;
                }
                Some((y_new, f_new)) => {
                    let err = self.error_norm(h_try, &y_new);
                    if err < 1.0 {
                        let factor = accepted_factor(err, rejected);
                        self.h_lambda = self.stiffness_indicator(h_try, &y_new, &f_new);
                        self.t_old = self.t;
                        self.y_old = self.y;
                        self.f_old = self.f;
                        self.t = t_new;
                        self.y = y_new;
                        self.f = f_new;
                        // Keep the proposal based on the nominal step, not the
                        // one clipped at t_bound.
                        self.h = (h_try * factor).max(if t_new == t_bound { h } else { 0.0 });
                        self.dense_ready = false;
                        self.counters.steps += 1;
                        return Ok(());
                    }
                    self.counters.rejected += 1;
                    rejected = true;
                    h = h_try * (SAFETY * inv_eighth_root(err)).max(MIN_FACTOR);
                }
            }
        }
    }

    /// Prepare the dense output of the last accepted step (three extra stages).
    /// Returns `false` if an extra stage left the domain; the interpolant then
    /// falls back to cubic Hermite interpolation.
    pub fn prepare_dense(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized)) -> bool {
        if self.dense_ready {
            return true;
        }
        let h = self.t - self.t_old;
        let dy: [f64; N] = std::array::from_fn(|i| self.y[i] - self.y_old[i]);
        // Stages 0..12 of the last accepted step are in k (k[12] = f_new).
        let mut ok = true;
        for s in 13..16 {
            let ys = stage_state(s, &self.y_old, &self.k, h);
            let mut ks = [0.0; N];
            self.counters.rhs_evals += 1;
            if !rhs.eval(self.t_old + C[s] * h, &ys, &mut ks) || ks.iter().any(|v| !v.is_finite()) {
                ok = false;
                break;
            }
            self.k[s] = ks;
        }
        for i in 0..N {
            self.dense[0][i] = dy[i];
            self.dense[1][i] = h * self.f_old[i] - dy[i];
            self.dense[2][i] = 2.0 * dy[i] - h * (self.f[i] + self.f_old[i]);
            for r in 0..4 {
                self.dense[3 + r][i] = if ok {
                    let mut acc = 0.0;
                    for (j, kj) in self.k.iter().enumerate() {
                        acc += D[r][j] * kj[i];
                    }
                    h * acc
                } else {
                    0.0
                };
            }
        }
        self.dense_ready = true;
        ok
    }

    /// Evaluate the dense output of the last step at `t` in `[t_old, t]`.
    /// Call [`Dop853::prepare_dense`] first.
    pub fn interpolate(&self, t: f64) -> [f64; N] {
        debug_assert!(self.dense_ready);
        let h = self.t - self.t_old;
        if h == 0.0 {
            return self.y;
        }
        let x = (t - self.t_old) / h;
        let x1 = 1.0 - x;
        std::array::from_fn(|i| {
            let d = &self.dense;
            let v = d[0][i]
                + x1 * (d[1][i]
                    + x * (d[2][i]
                        + x1 * (d[3][i] + x * (d[4][i] + x1 * (d[5][i] + x * d[6][i])))));
            self.y_old[i] + x * v
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator y'' = -y: exact solution (cos t, -sin t).
    #[test]
    fn harmonic_oscillator_is_accurate_and_dense_output_is_7th_order() {
        let mut rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            true
        };
        let mut s = Dop853::new(&mut rhs, 0.0, [1.0, 0.0], 1e-12, 1e-14).unwrap();
        let mut max_dense_err: f64 = 0.0;
        while s.t() < 20.0 {
            s.step(&mut rhs, 20.0, f64::INFINITY).unwrap();
            s.prepare_dense(&mut rhs);
            let tm = 0.5 * (s.t_old() + s.t());
            let y = s.interpolate(tm);
            max_dense_err = max_dense_err.max((y[0] - tm.cos()).abs());
        }
        assert!((s.y()[0] - 20f64.cos()).abs() < 1e-10, "{}", s.y()[0]);
        assert!((s.y()[1] + 20f64.sin()).abs() < 1e-10);
        assert!(max_dense_err < 1e-10, "dense error {max_dense_err}");
        // An 8th-order method needs few steps for this.
        assert!(s.counters.steps < 200, "{:?}", s.counters);
    }

    /// Convergence order: global error of y' = -y^2 (y = 1/(1+t)) scales ~ rtol.
    #[test]
    fn global_error_tracks_tolerance() {
        let mut rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            dy[0] = -y[0] * y[0];
            true
        };
        let mut errs = vec![];
        for rtol in [1e-6, 1e-9] {
            let mut s = Dop853::new(&mut rhs, 0.0, [1.0], rtol, rtol * 1e-3).unwrap();
            while s.t() < 10.0 {
                s.step(&mut rhs, 10.0, f64::INFINITY).unwrap();
            }
            errs.push((s.y()[0] - 1.0 / 11.0).abs());
        }
        assert!(errs[0] < 1e-6 && errs[1] < 1e-9, "{errs:?}");
        assert!(errs[1] < errs[0], "{errs:?}");
    }

    /// A refused stage shortens the step instead of producing NaN.
    #[test]
    fn domain_refusal_shrinks_step() {
        // y' = -1 from y = 1, domain y > 0: reaching t = 1 exactly is impossible,
        // the integrator must crawl towards it and finally report a tiny step.
        let mut rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            dy[0] = -1.0;
            y[0] > 0.0
        };
        let mut s = Dop853::new(&mut rhs, 0.0, [1.0], 1e-8, 1e-10).unwrap();
        let mut err = None;
        for _ in 0..10_000 {
            if let Err(e) = s.step(&mut rhs, 2.0, f64::INFINITY) {
                err = Some(e);
                break;
            }
            assert!(s.y()[0] > 0.0);
        }
        assert!(matches!(err, Some(Error::StepSizeTooSmall { .. })));
        assert!((s.t() - 1.0).abs() < 1e-12);
    }
}
