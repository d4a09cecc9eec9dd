//! RADAU5: the implicit Runge–Kutta method Radau IIA of order 5 (3 stages)
//! for stiff problems, after Hairer & Wanner's code RADAU5, specialised to a
//! fixed-size state `[f64; N]` (no allocation per step).
//!
//! - Simplified Newton iteration on the stage increments `Z = (z1, z2, z3)`,
//!   decoupled by the eigen-decomposition of the Radau IIA matrix into one real
//!   `N x N` system `(gamma/h I - J)` and one complex one
//!   (`((alpha + i beta)/h I - J)`), both factored by a small partial-pivoting
//!   LU (written here, no allocation).
//! - Jacobian `J` from [`OdeRhs::jacobian`] when the problem has one in
//!   closed form, else by forward differences of the right-hand side; reused
//!   over steps while the Newton iteration contracts fast (`theta <= 0.001`),
//!   as RADAU5 does.
//! - Error estimate of the embedded order-3 formula filtered by
//!   `(I - h gamma0 J)^-1` (a second filter with a fresh evaluation after a
//!   rejection), Gustafsson's predictive step-size controller.
//! - Continuous output: the collocation polynomial through the stage values
//!   (order 3 uniformly, order 5 at the step ends).
//!
//! As in RADAU5, the user tolerance is transformed to the one the order-3
//! estimator controls: `rtol' = 0.1 rtol^(2/3)`, `atol' = rtol' atol / rtol`.
//!
//! Same domain semantics as [`super::dop853::Dop853`]: the right-hand side may
//! refuse a state (a Newton iterate of a stage, the new solution or a
//! perturbed Jacobian state); the step is then rejected and shortened by
//! `0.25`. A diverging Newton iteration halves the step. No NaN is ever
//! accepted: non-finite derivatives count as a refusal.
//!
//! ## Reference
//! E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd
//! ed., section IV.8 (implementation of implicit Runge–Kutta methods; the code
//! RADAU5, its constants `T`, `T^-1`, the error estimate (8.19)–(8.20) and the
//! step-size strategy (8.25)).

#![allow(clippy::needless_range_loop)] // index loops read like the formulas

use super::dop853::{Counters, OdeRhs};
use crate::error::{Error, Result};
use std::ops::{Add, Div, Mul, Neg, Sub};

// ---------------------------------------------------------------------------
// Constants of Radau IIA order 5 (RADAU5, subroutine RADCOR).

/// Nodes `c1 = (4 - sqrt 6)/10`, `c2 = (4 + sqrt 6)/10`, `c3 = 1`.
const C1: f64 = 0.155_051_025_721_682_22;
const C2: f64 = 0.644_948_974_278_317_8;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
/// Error-estimate weights `dd = -(13 + 7 sqrt 6)/3, (-13 + 7 sqrt 6)/3, -1/3`.
const DD1: f64 = -10.048_809_399_827_414;
const DD2: f64 = 1.382_142_733_160_748;
const DD3: f64 = -1.0 / 3.0;
/// Real eigenvalue `gamma = 1/gamma0` of the inverse Radau matrix `A^-1`.
const U1: f64 = 3.637_834_252_744_496;
/// Complex pair `alpha +- i beta` of `A^-1`.
const ALPH: f64 = 2.681_082_873_627_752_3;
const BETA: f64 = 3.050_430_199_247_410_5;
/// `T` (eigenvectors of `A^-1`, RADAU5 normalisation; `T32 = 1`, `T33 = 0`).
const T11: f64 = 0.09123239487089295;
const T12: f64 = -0.1412552950209542;
const T13: f64 = -0.030029194105147424;
const T21: f64 = 0.241717932707107;
const T22: f64 = 0.20412935229379994;
const T23: f64 = 0.3829421127572619;
const T31: f64 = 0.966048182615093;
/// `T^-1`.
const TI11: f64 = 4.325579890063155;
const TI12: f64 = 0.33919925181580984;
const TI13: f64 = 0.5417705399358749;
const TI21: f64 = -4.178718591551905;
const TI22: f64 = -0.32768282076106237;
const TI23: f64 = 0.47662355450055044;
const TI31: f64 = -0.5028726349457868;
const TI32: f64 = 2.571926949855605;
const TI33: f64 = -0.5960392048282249;

/// Maximum Newton iterations per step (RADAU5 default `NIT = 7`).
const NIT: usize = 7;
/// Recompute the Jacobian after a step whose Newton contraction exceeded this.
const THET: f64 = 0.001;
const SAFE: f64 = 0.9;
/// Step-size ratio bounds: `h_new / h` in `[1/FACL, 1/FACR]`.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// Keep `h` (and the LU factors) when `h_new / h` lies in `[QUOT1, QUOT2]`.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;
/// Step shrink factor when a state is refused by the right-hand side.
const DOMAIN_FACTOR: f64 = 0.25;
/// Step shrink factor on Newton divergence or a singular iteration matrix.
const DIVERGENCE_FACTOR: f64 = 0.5;
const UROUND: f64 = f64::EPSILON;

// ---------------------------------------------------------------------------
// Small dense LU with partial pivoting, real and complex.

/// A field the LU works in (`f64` or [`Cx`]).
trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const ZERO: Self;
    /// A magnitude for pivoting (`|x|`, or `|re| + |im|` for complex).
    fn magnitude(self) -> f64;
}

impl Scalar for f64 {
    const ZERO: Self = 0.0;
    fn magnitude(self) -> f64 {
        self.abs()
    }
}

/// A complex number (only what the LU needs).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cx {
    re: f64,
    im: f64,
}

impl Add for Cx {
    type Output = Cx;
    fn add(self, o: Cx) -> Cx {
        Cx {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
}
impl Sub for Cx {
    type Output = Cx;
    fn sub(self, o: Cx) -> Cx {
        Cx {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
}
impl Mul for Cx {
    type Output = Cx;
    fn mul(self, o: Cx) -> Cx {
        Cx {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}
impl Div for Cx {
    type Output = Cx;
    /// Smith's algorithm (no overflow for large operands).
    fn div(self, o: Cx) -> Cx {
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            Cx {
                re: (self.re + self.im * r) / d,
                im: (self.im - self.re * r) / d,
            }
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            Cx {
                re: (self.re * r + self.im) / d,
                im: (self.im * r - self.re) / d,
            }
        }
    }
}
impl Neg for Cx {
    type Output = Cx;
    fn neg(self) -> Cx {
        Cx {
            re: -self.re,
            im: -self.im,
        }
    }
}
impl Scalar for Cx {
    const ZERO: Self = Cx { re: 0.0, im: 0.0 };
    fn magnitude(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// LU factors `P A = L U` of an `N x N` matrix (unit lower `L` and `U` stored
/// in place), with the row permutation.
#[derive(Debug, Clone, Copy)]
struct Lu<T, const N: usize> {
    a: [[T; N]; N],
    piv: [usize; N],
}

impl<T: Scalar, const N: usize> Lu<T, N> {
    /// Factor `a`; `None` if it is singular to working precision (a zero or
    /// non-finite pivot).
    #[cfg(test)]
    fn factor(a: [[T; N]; N]) -> Option<Self> {
        let mut lu = Self { a, piv: [0; N] };
        lu.factor_in_place(N).then_some(lu)
    }

    /// Factor the leading `n x n` block of the matrix held in `self.a`
    /// (`n <= N`; the rest is ignored) in place; `false` if it is singular to
    /// working precision.
    ///
    /// Inlined, as is [`Lu::solve_leading`]: `n` is then a constant (the
    /// Schur complement's `N / 2`, or `N`) and the loops unroll, 5-11 % of
    /// a RADAU5 run's instructions (BENCHMARKS.md, "Where the capture's
    /// evaluations go").
    #[inline(always)]
    fn factor_in_place(&mut self, n: usize) -> bool {
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k][k].magnitude();
            for (i, row) in a.iter().enumerate().take(n).skip(k + 1) {
                let m = row[k].magnitude();
                if m > best {
                    best = m;
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            self.piv[k] = p;
            a.swap(k, p);
            let pivot = a[k][k];
            for i in k + 1..n {
                let l = a[i][k] / pivot;
                a[i][k] = l;
                if l.magnitude() != 0.0 {
                    for j in k + 1..n {
                        let u = a[k][j];
                        a[i][j] = a[i][j] - l * u;
                    }
                }
            }
        }
        true
    }

    /// Solve `A x = b` in place for the leading `n` components.
    #[inline(always)]
    fn solve_leading(&self, b: &mut [T; N], n: usize) {
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s = s - self.a[i][j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s = s - self.a[i][j] * b[j];
            }
            b[i] = s / self.a[i][i];
        }
    }

    /// Solve `A x = b` in place.
    #[cfg(test)]
    fn solve(&self, b: &mut [T; N]) {
        self.solve_leading(b, N)
    }
}

/// Factors of an iteration matrix `E = c I - J` (`c = gamma/h`, or
/// `(alpha + i beta)/h` for the complex system).
///
/// When the Jacobian has the structure of a second-order system written in
/// first-order form, `y = (q, v)` with `q' = v` (`J = [[0, I], [J_q, J_v]]`,
/// halves of size `m = N/2`), eliminating the first half leaves the Schur
/// complement `S = c I - J_v - J_q / c` of size `m`: `S x_v = b_v + (J_q/c)
/// b_q`, `x_q = (b_q + x_v)/c`. Its LU costs an eighth of the full one. The
/// pivot block `c I` is the matrix's own diagonal, so no growth beyond `|S|`.
#[derive(Debug, Clone, Copy)]
struct IterLu<T, const N: usize> {
    /// LU of `E`, or of `S` in the leading `m x m` block.
    lu: Lu<T, N>,
    /// `J_q / c` (second-order structure only).
    jq_c: [[T; N]; N],
    /// `1 / c`.
    inv_c: T,
    /// Factored through the Schur complement.
    second_order: bool,
}

impl<T: Scalar, const N: usize> IterLu<T, N> {
    /// Zero factors, to be overwritten by [`IterLu::refactor`].
    fn empty() -> Self {
        Self {
            lu: Lu {
                a: [[T::ZERO; N]; N],
                piv: [0; N],
            },
            jq_c: [[T::ZERO; N]; N],
            inv_c: T::ZERO,
            second_order: false,
        }
    }

    /// New factors of `c I - jac` (see [`IterLu::refactor`]).
    #[cfg(test)]
    fn factor(
        jac: &[[f64; N]; N],
        c: T,
        one: impl Fn(f64) -> T,
        second_order: bool,
    ) -> Option<Self> {
        let mut f = Self::empty();
        f.refactor(jac, c, one, second_order).then_some(f)
    }

    /// Factor `c I - jac` in place, by the Schur complement when
    /// `second_order`; `false` if singular to working precision.
    fn refactor(
        &mut self,
        jac: &[[f64; N]; N],
        c: T,
        one: impl Fn(f64) -> T,
        second_order: bool,
    ) -> bool {
        self.second_order = second_order;
        self.inv_c = one(1.0) / c;
        let a = &mut self.lu.a;
        if second_order {
            let m = N / 2;
            for i in 0..m {
                for j in 0..m {
                    self.jq_c[i][j] = one(jac[m + i][j]) * self.inv_c;
                    a[i][j] = -one(jac[m + i][m + j]) - self.jq_c[i][j];
                }
                a[i][i] = a[i][i] + c;
            }
            self.lu.factor_in_place(m)
        } else {
            for i in 0..N {
                for j in 0..N {
                    a[i][j] = -one(jac[i][j]);
                }
                a[i][i] = a[i][i] + c;
            }
            self.lu.factor_in_place(N)
        }
    }

    /// Solve `E x = b` in place.
    fn solve(&self, b: &mut [T; N]) {
        if !self.second_order {
            self.lu.solve_leading(b, N);
            return;
        }
        let m = N / 2;
        let mut r = [T::ZERO; N];
        for i in 0..m {
            let mut acc = b[m + i];
            for j in 0..m {
                acc = acc + self.jq_c[i][j] * b[j];
            }
            r[i] = acc;
        }
        self.lu.solve_leading(&mut r, m);
        for i in 0..m {
            b[i] = (b[i] + r[i]) * self.inv_c;
            b[m + i] = r[i];
        }
    }
}

/// Whether `jac` is exactly `[[0, I], [*, *]]` (a second-order system in
/// first-order form; finite differences of `q' = v` give it exactly too).
fn is_second_order<const N: usize>(jac: &[[f64; N]; N]) -> bool {
    let m = N / 2;
    N.is_multiple_of(2)
        && N > 0
        && (0..m).all(|i| (0..N).all(|j| jac[i][j] == if j == m + i { 1.0 } else { 0.0 }))
}

// ---------------------------------------------------------------------------

/// Outcome of the simplified Newton iteration of one step.
enum Newton<const N: usize> {
    /// Converged: the stage increments `z_i = Y_i - y` and the iterations used.
    Converged([[f64; N]; 3], usize),
    /// A stage iterate was refused by the right-hand side.
    Refused,
    /// Diverging (contraction `theta >= 0.99`) or too many iterations.
    Diverged,
    /// Converging too slowly: retry with `h * factor`.
    TooSlow(f64),
}

/// The moving state of a RADAU5 integration (the problem is the [`OdeRhs`]).
#[derive(Debug, Clone)]
pub struct Radau5<const N: usize> {
    /// Internal (transformed) tolerances.
    rtol: f64,
    atol: f64,
    /// Newton stopping tolerance (RADAU5's `FNEWT`).
    fnewt: f64,
    t: f64,
    y: [f64; N],
    f: [f64; N],
    /// Proposed next step.
    h: f64,
    t_old: f64,
    y_old: [f64; N],
    /// Length of the last accepted step.
    h_old: f64,
    /// Collocation polynomial of the last accepted step (RADAU5's `CONT`).
    cont: [[f64; N]; 3],
    jac: [[f64; N]; N],
    /// The Jacobian was evaluated at the current `(t, y)`.
    jac_current: bool,
    /// A new Jacobian is wanted before the next attempt.
    need_jac: bool,
    lu_real: IterLu<f64, N>,
    lu_cplx: IterLu<Cx, N>,
    /// Both factors are valid (for the step size `lu_h`).
    lu_ok: bool,
    /// The Jacobian has the second-order structure (see [`IterLu`]).
    second_order: bool,
    /// Step size the LU factors were built for (`None`: invalid).
    lu_h: Option<f64>,
    /// Newton contraction of the last iteration.
    theta: f64,
    faccon: f64,
    first: bool,
    /// Gustafsson controller memory: last accepted step and its error.
    h_acc: f64,
    err_acc: f64,
    /// Counters so far (`jac_evals` counts Jacobian evaluations).
    pub counters: Counters,
}

impl<const N: usize> Radau5<N> {
    /// Start at `(t0, y0)` with tolerances `rtol`, `atol` (as for DOP853; they
    /// are transformed internally as in RADAU5).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when `y0` is outside the model's domain or a
    /// tolerance is not positive.
    pub fn new(
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t0: f64,
        y0: [f64; N],
        rtol: f64,
        atol: f64,
    ) -> Result<Self> {
        if rtol.is_nan() || rtol <= 0.0 || rtol.is_infinite() {
            return Err(Error::InvalidParameter {
                field: "rtol",
                value: rtol,
                allowed: "(0, inf)",
            });
        }
        if atol.is_nan() || atol <= 0.0 || atol.is_infinite() {
            return Err(Error::InvalidParameter {
                field: "atol",
                value: atol,
                allowed: "(0, inf)",
            });
        }
        let mut f = [0.0; N];
        if !rhs.eval(t0, &y0, &mut f) || f.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidParameter {
                field: "initial state",
                value: y0[0],
                allowed: "inside the model's domain (finite forces, det M != 0)",
            });
        }
        let rtol_i = 0.1 * rtol.powf(2.0 / 3.0);
        let atol_i = rtol_i * atol / rtol;
        let fnewt = (10.0 * UROUND / rtol_i).max(0.03f64.min(rtol_i.sqrt()));
        let mut s = Self {
            rtol: rtol_i,
            atol: atol_i,
            fnewt,
            t: t0,
            y: y0,
            f,
            h: 0.0,
            t_old: t0,
            y_old: y0,
            h_old: 0.0,
            cont: [[0.0; N]; 3],
            jac: [[0.0; N]; N],
            jac_current: false,
            need_jac: true,
            lu_real: IterLu::empty(),
            lu_cplx: IterLu::empty(),
            lu_ok: false,
            second_order: false,
            lu_h: None,
            theta: THET,
            faccon: 1.0,
            first: true,
            h_acc: 0.0,
            err_acc: 1e-2,
            counters: Counters {
                rhs_evals: 1,
                ..Counters::default()
            },
        };
        s.h = s.initial_step(rhs);
        Ok(s)
    }

    /// Replace the proposed first step (e.g. by the step an explicit method
    /// was taking when the problem turned stiff). Ignored unless positive.
    pub fn with_initial_step(mut self, h: f64) -> Self {
        if h > 0.0 && h.is_finite() {
            self.h = h;
        }
        self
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

    fn scal(&self) -> [f64; N] {
        std::array::from_fn(|i| self.atol + self.rtol * self.y[i].abs())
    }

    /// Hairer's starting step for an error estimator of order 3.
    fn initial_step(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized)) -> f64 {
        let sc = self.scal();
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..N {
            d0 += (self.y[i] / sc[i]).powi(2);
            d1 += (self.f[i] / sc[i]).powi(2);
        }
        let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        loop {
            let y1: [f64; N] = std::array::from_fn(|i| self.y[i] + h0 * self.f[i]);
            let mut f1 = [0.0; N];
            self.counters.rhs_evals += 1;
            if rhs.eval(self.t + h0, &y1, &mut f1) && f1.iter().all(|v| v.is_finite()) {
                let mut d2 = 0.0;
                for i in 0..N {
                    d2 += ((f1[i] - self.f[i]) / sc[i]).powi(2);
                }
                let d2 = (d2 / N as f64).sqrt() / h0;
                let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
                    (h0 * 1e-3).max(1e-6)
                } else {
                    (0.01 / d1.max(d2)).powf(1.0 / 4.0)
                };
                return (100.0 * h0).min(h1);
            }
            h0 *= DOMAIN_FACTOR;
            if h0 < 1e-300 {
                return 1e-12;
            }
        }
    }

    /// Jacobian at `(t, y)`: the problem's own ([`OdeRhs::jacobian`]) if it
    /// has one, else forward differences; a perturbation refused by the
    /// right-hand side is tried in the opposite direction, then smaller.
    fn compute_jac(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized)) {
        self.counters.jac_evals += 1;
        self.jac_current = true;
        self.need_jac = false;
        self.lu_h = None;
        if rhs.jacobian(self.t, &self.y, &mut self.jac)
            && self.jac.iter().flatten().all(|v| v.is_finite())
        {
            self.second_order = is_second_order(&self.jac);
            return;
        }
        let mut yp = self.y;
        let mut fp = [0.0; N];
        for j in 0..N {
            let ysafe = self.y[j];
            let mut delt = (UROUND * 1e-5f64.max(ysafe.abs())).sqrt();
            let mut ok = false;
            for attempt in 0..8 {
                let d = if attempt % 2 == 0 { delt } else { -delt };
                yp[j] = ysafe + d;
                self.counters.rhs_evals += 1;
                if rhs.eval(self.t, &yp, &mut fp) && fp.iter().all(|v| v.is_finite()) {
                    let dj = yp[j] - ysafe;
                    for i in 0..N {
                        self.jac[i][j] = (fp[i] - self.f[i]) / dj;
                    }
                    ok = true;
                    break;
                }
                if attempt % 2 == 1 {
                    delt *= 1e-2;
                }
            }
            if !ok {
                // No admissible perturbation: leave this column out (the
                // simplified Newton iteration still converges, more slowly).
                for row in self.jac.iter_mut() {
                    row[j] = 0.0;
                }
            }
            yp[j] = ysafe;
        }
        self.second_order = is_second_order(&self.jac);
        self.jac_current = true;
        self.need_jac = false;
        self.lu_h = None;
    }

    /// Factor `E1 = gamma/h I - J` and `E2 = (alpha + i beta)/h I - J`.
    fn decompose(&mut self, h: f64) -> bool {
        let so = self.second_order;
        let c = Cx {
            re: ALPH / h,
            im: BETA / h,
        };
        self.lu_ok = self.lu_real.refactor(&self.jac, U1 / h, |x| x, so)
            && self
                .lu_cplx
                .refactor(&self.jac, c, |x| Cx { re: x, im: 0.0 }, so);
        self.lu_h = self.lu_ok.then_some(h);
        self.lu_ok
    }

    /// Simplified Newton iteration for the stage increments of a step `h`.
    fn newton(&mut self, rhs: &mut (impl OdeRhs<N> + ?Sized), h: f64) -> Newton<N> {
        if !self.lu_ok {
            return Newton::Diverged;
        }
        let (lu1, lu2) = (&self.lu_real, &self.lu_cplx);
        let fac1 = U1 / h;
        let (alphn, betan) = (ALPH / h, BETA / h);
        let scal = self.scal();
        // z: stage increments Y_i - y; w = T^-1 z (RADAU5's F1..F3).
        let mut z = [[0.0; N]; 3];
        let mut w = [[0.0; N]; 3];
        if !self.first {
            // Extrapolate the collocation polynomial of the last step.
            let c3q = h / self.h_old;
            let (c1q, c2q) = (C1 * c3q, C2 * c3q);
            for i in 0..N {
                let (ak1, ak2, ak3) = (self.cont[0][i], self.cont[1][i], self.cont[2][i]);
                let p = |c: f64| c * (ak1 + (c - C2M1) * (ak2 + (c - C1M1) * ak3));
                let (z1, z2, z3) = (p(c1q), p(c2q), p(c3q));
                z[0][i] = z1;
                z[1][i] = z2;
                z[2][i] = z3;
                w[0][i] = TI11 * z1 + TI12 * z2 + TI13 * z3;
                w[1][i] = TI21 * z1 + TI22 * z2 + TI23 * z3;
                w[2][i] = TI31 * z1 + TI32 * z2 + TI33 * z3;
            }
        }
        self.faccon = self.faccon.max(UROUND).powf(0.8);
        self.theta = THET;
        let (mut dynold, mut thqold) = (0.0, 0.0);
        let cs = [C1, C2, 1.0];
        for newt in 1..=NIT {
            let mut fz = [[0.0; N]; 3];
            for s in 0..3 {
                let ys: [f64; N] = std::array::from_fn(|i| self.y[i] + z[s][i]);
                self.counters.rhs_evals += 1;
                if !rhs.eval(self.t + cs[s] * h, &ys, &mut fz[s])
                    || fz[s].iter().any(|v| !v.is_finite())
                {
                    return Newton::Refused;
                }
            }
            // Transformed residuals and the two linear systems.
            let mut r1 = [0.0; N];
            let mut r2 = [Cx::ZERO; N];
            for i in 0..N {
                let (a1, a2, a3) = (fz[0][i], fz[1][i], fz[2][i]);
                let b1 = TI11 * a1 + TI12 * a2 + TI13 * a3;
                let b2 = TI21 * a1 + TI22 * a2 + TI23 * a3;
                let b3 = TI31 * a1 + TI32 * a2 + TI33 * a3;
                r1[i] = b1 - w[0][i] * fac1;
                r2[i] = Cx {
                    re: b2 - w[1][i] * alphn + w[2][i] * betan,
                    im: b3 - w[2][i] * alphn - w[1][i] * betan,
                };
            }
            lu1.solve(&mut r1);
            lu2.solve(&mut r2);
            let mut dyno = 0.0;
            for i in 0..N {
                dyno += (r1[i] / scal[i]).powi(2)
                    + (r2[i].re / scal[i]).powi(2)
                    + (r2[i].im / scal[i]).powi(2);
            }
            let dyno = (dyno / (3 * N) as f64).sqrt();
            if !dyno.is_finite() {
                return Newton::Diverged;
            }
            if newt > 1 && newt < NIT {
                let thq = dyno / dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let dyth =
                        self.faccon * dyno * self.theta.powi((NIT - 1 - newt) as i32) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        let hhfac = 0.8 * qnewt.powf(-1.0 / (4.0 + (NIT - 1 - newt) as f64));
                        return Newton::TooSlow(hhfac);
                    }
                } else {
                    return Newton::Diverged;
                }
            }
            dynold = dyno.max(UROUND);
            for i in 0..N {
                let f1 = w[0][i] + r1[i];
                let f2 = w[1][i] + r2[i].re;
                let f3 = w[2][i] + r2[i].im;
                w[0][i] = f1;
                w[1][i] = f2;
                w[2][i] = f3;
                z[0][i] = T11 * f1 + T12 * f2 + T13 * f3;
                z[1][i] = T21 * f1 + T22 * f2 + T23 * f3;
                z[2][i] = T31 * f1 + f2;
            }
            if self.faccon * dyno <= self.fnewt {
                return Newton::Converged(z, newt);
            }
        }
        Newton::Diverged
    }

    /// Scaled RMS norm.
    fn norm(v: &[f64; N], scal: &[f64; N]) -> f64 {
        let s: f64 = (0..N).map(|i| (v[i] / scal[i]).powi(2)).sum();
        (s / N as f64).sqrt()
    }

    /// Error estimate (8.19)-(8.20): `(I - h gamma0 J)^-1` applied to the
    /// difference with the embedded order-3 solution; after a rejection a
    /// second filter with a fresh evaluation (8.20') tames stiff components.
    fn error_estimate(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        h: f64,
        z: &[[f64; N]; 3],
        reject: bool,
    ) -> f64 {
        if !self.lu_ok {
            return f64::INFINITY;
        }
        let lu1 = &self.lu_real;
        let scal = self.scal();
        let (hee1, hee2, hee3) = (DD1 / h, DD2 / h, DD3 / h);
        let f2: [f64; N] =
            std::array::from_fn(|i| hee1 * z[0][i] + hee2 * z[1][i] + hee3 * z[2][i]);
        let mut e: [f64; N] = std::array::from_fn(|i| f2[i] + self.f[i]);
        lu1.solve(&mut e);
        let mut err = Self::norm(&e, &scal).max(1e-10);
        if err >= 1.0 && (self.first || reject) {
            let ye: [f64; N] = std::array::from_fn(|i| self.y[i] + e[i]);
            let mut fe = [0.0; N];
            self.counters.rhs_evals += 1;
            if rhs.eval(self.t, &ye, &mut fe) && fe.iter().all(|v| v.is_finite()) {
                let mut e2: [f64; N] = std::array::from_fn(|i| fe[i] + f2[i]);
                lu1.solve(&mut e2);
                err = Self::norm(&e2, &scal).max(1e-10);
            }
        }
        if err.is_finite() {
            err
        } else {
            f64::INFINITY
        }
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
        let mut reject = false;
        loop {
            match self.attempt_at(rhs, t_bound, h, reject)? {
                None => return Ok(()),
                Some(h_next) => {
                    self.note_rejection(&mut reject);
                    h = h_next;
                }
            }
        }
    }

    /// Attempt one step (with the proposed step, never beyond `t_bound` nor
    /// longer than `h_max`): `true` if it was accepted, `false` if it was
    /// rejected (the state is then unchanged; the attempt's work is counted).
    ///
    /// # Errors
    /// [`Error::StepSizeTooSmall`] when the step falls below round-off.
    pub(super) fn attempt(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t_bound: f64,
        h_max: f64,
    ) -> Result<bool> {
        let h = self.h.min(h_max);
        if self.attempt_at(rhs, t_bound, h, false)?.is_none() {
            return Ok(true);
        }
        self.note_rejection(&mut false);
        Ok(false)
    }

    /// One attempt at the step `h`: `None` if accepted, or else the step to
    /// try next (the caller counts the rejection, [`Radau5::note_rejection`]);
    /// `reject` says whether an attempt of this step was rejected before.
    #[inline(always)]
    fn attempt_at(
        &mut self,
        rhs: &mut (impl OdeRhs<N> + ?Sized),
        t_bound: f64,
        h: f64,
        reject: bool,
    ) -> Result<Option<f64>> {
        let min_step = 10.0 * (self.t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
        if h.is_nan() || h < min_step {
            return Err(Error::StepSizeTooSmall { t: self.t, h });
        }
        let t_new = if self.t + h >= t_bound {
            t_bound
        } else {
            self.t + h
        };
        let h_try = t_new - self.t;
        if self.need_jac && !self.jac_current {
            self.compute_jac(rhs);
        }
        if self.lu_h != Some(h_try) && !self.decompose(h_try) {
            // Singular iteration matrix: shorten the step.
            return Ok(Some(h_try * DIVERGENCE_FACTOR));
        }
        let (z, newt) = match self.newton(rhs, h_try) {
            Newton::Converged(z, newt) => (z, newt),
            Newton::Refused => return Ok(Some(h_try * DOMAIN_FACTOR)),
            Newton::Diverged => return Ok(Some(h_try * DIVERGENCE_FACTOR)),
            Newton::TooSlow(fac) => return Ok(Some(h_try * fac)),
        };
        let err = self.error_estimate(rhs, h_try, &z, reject);
        // Step-size proposal (8.25), with the Newton iteration count.
        let nit = NIT as f64;
        let fac = SAFE.min(SAFE * (1.0 + 2.0 * nit) / (newt as f64 + 2.0 * nit));
        let mut quot = FACR.max(FACL.min(err.sqrt().sqrt() / fac));
        let mut h_new = h_try / quot;
        if err < 1.0 {
            let y_new: [f64; N] = std::array::from_fn(|i| self.y[i] + z[2][i]);
            let mut f_new = [0.0; N];
            self.counters.rhs_evals += 1;
            if !rhs.eval(t_new, &y_new, &mut f_new) || f_new.iter().any(|v| !v.is_finite()) {
                return Ok(Some(h_try * DOMAIN_FACTOR));
            }
            // Gustafsson's predictive controller.
            if !self.first {
                let facgus = (self.h_acc / h_try) * (err * err / self.err_acc).sqrt().sqrt() / SAFE;
                let facgus = FACR.max(FACL.min(facgus));
                quot = quot.max(facgus);
                h_new = h_try / quot;
            }
            self.h_acc = h_try;
            self.err_acc = err.max(1e-2);
            // Collocation polynomial of this step.
            for i in 0..N {
                let (z1, z2, z3) = (z[0][i], z[1][i], z[2][i]);
                self.cont[0][i] = (z2 - z3) / C2M1;
                let ak = (z1 - z2) / C1MC2;
                let acont3 = (ak - z1 / C1) / C2;
                self.cont[1][i] = (ak - self.cont[0][i]) / C1M1;
                self.cont[2][i] = self.cont[1][i] - acont3;
            }
            self.t_old = self.t;
            self.y_old = self.y;
            self.h_old = h_try;
            self.t = t_new;
            self.y = y_new;
            self.f = f_new;
            self.first = false;
            self.counters.steps += 1;
            self.jac_current = false;
            self.need_jac = self.theta > THET;
            if reject {
                h_new = h_new.min(h_try);
            }
            let qt = h_new / h_try;
            if !self.need_jac && (QUOT1..=QUOT2).contains(&qt) {
                // Keep h and reuse the LU factors.
                h_new = h_try;
            }
            // Keep the proposal based on the nominal step, not the one
            // clipped at t_bound.
            self.h = if t_new == t_bound && h_try < h {
                h_new.max(h)
            } else {
                h_new
            };
            return Ok(None);
        }
        let h = if self.first { h_try * 0.1 } else { h_new };
        Ok(Some(h))
    }

    fn note_rejection(&mut self, reject: &mut bool) {
        self.counters.rejected += 1;
        *reject = true;
        if !self.jac_current {
            self.need_jac = true;
        }
    }

    /// Dense output needs no extra work for RADAU5: always `true`.
    pub fn prepare_dense(&mut self, _rhs: &mut (impl OdeRhs<N> + ?Sized)) -> bool {
        true
    }

    /// Evaluate the collocation polynomial of the last step at `t` in
    /// `[t_old, t]` (order 3 inside the step).
    pub fn interpolate(&self, t: f64) -> [f64; N] {
        if self.h_old == 0.0 {
            return self.y;
        }
        let s = (t - self.t) / self.h_old;
        std::array::from_fn(|i| {
            self.y[i]
                + s * (self.cont[0][i]
                    + (s - C2M1) * (self.cont[1][i] + (s - C1M1) * self.cont[2][i]))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::dop853::Dop853;
    use crate::solve::test_models::{
        sedimentation, sedimentation_corrected, sedimentation_overdamped,
    };

    /// Integrate to `t_end` and return the stepper.
    fn integrate<const N: usize>(
        rhs: &mut impl OdeRhs<N>,
        y0: [f64; N],
        t_end: f64,
        rtol: f64,
        atol: f64,
    ) -> Radau5<N> {
        let mut s = Radau5::new(rhs, 0.0, y0, rtol, atol).unwrap();
        while s.t() < t_end {
            s.step(rhs, t_end, f64::INFINITY).unwrap();
            assert!(s.y().iter().all(|v| v.is_finite()));
        }
        s
    }

    /// The constants: `T T^-1 = I` and `A T = T Lambda^-1`, with the Radau IIA
    /// matrix `A` in closed form (Hairer & Wanner II, Table IV.5.6) and
    /// `Lambda = diag(gamma, [[alpha, -beta], [beta, alpha]])` the
    /// block-diagonal form of `A^-1`.
    #[test]
    fn transformation_constants_diagonalise_the_radau_matrix() {
        let s6 = 6f64.sqrt();
        let a = [
            [
                (88.0 - 7.0 * s6) / 360.0,
                (296.0 - 169.0 * s6) / 1800.0,
                (-2.0 + 3.0 * s6) / 225.0,
            ],
            [
                (296.0 + 169.0 * s6) / 1800.0,
                (88.0 + 7.0 * s6) / 360.0,
                (-2.0 - 3.0 * s6) / 225.0,
            ],
            [(16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0],
        ];
        let t = [[T11, T12, T13], [T21, T22, T23], [T31, 1.0, 0.0]];
        let ti = [[TI11, TI12, TI13], [TI21, TI22, TI23], [TI31, TI32, TI33]];
        let lam = [[U1, 0.0, 0.0], [0.0, ALPH, -BETA], [0.0, BETA, ALPH]];
        let mul = |x: &[[f64; 3]; 3], y: &[[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|i| {
                std::array::from_fn(|j| (0..3).map(|k| x[i][k] * y[k][j]).sum())
            })
        };
        let id = mul(&t, &ti);
        let atl = mul(&mul(&a, &t), &lam);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (id[i][j] - e).abs() < 1e-14,
                    "T T^-1 [{i}][{j}] = {}",
                    id[i][j]
                );
                assert!((atl[i][j] - t[i][j]).abs() < 1e-14, "A T Lambda [{i}][{j}]");
            }
        }
        assert!((C1 - (4.0 - s6) / 10.0).abs() < 1e-16 && (C2 - (4.0 + s6) / 10.0).abs() < 1e-16);
        assert!((DD1 + (13.0 + 7.0 * s6) / 3.0).abs() < 1e-14);
        assert!((DD2 - (-13.0 + 7.0 * s6) / 3.0).abs() < 1e-14);
    }

    /// The LU solves real and complex systems (residual to round-off), pivots
    /// past a zero leading entry, and reports a singular matrix.
    #[test]
    fn lu_solves_real_and_complex_systems() {
        let a = [[0.0, 2.0, 1.0], [1.0, -1.0, 4.0], [3.0, 1.0, -2.0]];
        let lu = Lu::factor(a).unwrap();
        let x = [1.0, -2.0, 0.5];
        let mut b: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| a[i][j] * x[j]).sum());
        lu.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
        let c = |re, im| Cx { re, im };
        let ac = [[c(0.0, 1.0), c(2.0, 0.0)], [c(1.0, -1.0), c(0.5, 3.0)]];
        let xc = [c(1.0, 2.0), c(-3.0, 0.25)];
        let mut bc: [Cx; 2] = std::array::from_fn(|i| ac[i][0] * xc[0] + ac[i][1] * xc[1]);
        Lu::factor(ac).unwrap().solve(&mut bc);
        for i in 0..2 {
            assert!((bc[i] - xc[i]).magnitude() < 1e-14, "{bc:?}");
        }
        assert!(Lu::factor([[1.0, 2.0], [2.0, 4.0]]).is_none());
    }

    /// The Schur-complement factors of a second-order Jacobian solve `(c I -
    /// J) x = b` to round-off, for a real and a complex `c` and steps from
    /// stiff (`|c|` small against `J`) to non-stiff (`|c|` large); the
    /// structure is detected, and not on a matrix that lacks it.
    #[test]
    fn second_order_schur_complement_solves_the_iteration_systems() {
        let jac = [
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            [-3.0e4, 0.0, 0.5, -2.0e3, 1.5, -0.7],
            [12.0, 0.0, 0.0, 0.3, -40.0, 2.0],
            [-5.0, 0.0, 0.0, -0.1, 4.0, -80.0],
        ];
        assert!(is_second_order(&jac));
        let mut broken = jac;
        broken[1][4] = 1.0 + 1e-15;
        assert!(!is_second_order(&broken));
        let x: [f64; 6] = [1.0, -2.0, 0.5, 3.0, -0.25, 7.0];
        for h in [1e-6, 1e-3, 1.0, 100.0] {
            let c = U1 / h;
            let lu = IterLu::factor(&jac, c, |v| v, true).unwrap();
            assert!(lu.second_order);
            let mut b: [f64; 6] =
                std::array::from_fn(|i| c * x[i] - (0..6).map(|j| jac[i][j] * x[j]).sum::<f64>());
            let b_norm = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            lu.solve(&mut b);
            for i in 0..6 {
                assert!(
                    (b[i] - x[i]).abs() < 1e-12 * b_norm.max(1.0),
                    "h {h}: {b:?}"
                );
            }
            let cc = Cx {
                re: ALPH / h,
                im: BETA / h,
            };
            let one = |v| Cx { re: v, im: 0.0 };
            let xc: [Cx; 6] = std::array::from_fn(|i| Cx {
                re: x[i],
                im: 0.5 - x[i],
            });
            let mut bc: [Cx; 6] =
                std::array::from_fn(|i| (0..6).fold(cc * xc[i], |s, j| s - one(jac[i][j]) * xc[j]));
            let bc_norm = bc.iter().fold(0.0f64, |s, v| s.max(v.magnitude()));
            let full = IterLu::factor(&jac, cc, one, false).unwrap();
            let mut bf = bc;
            IterLu::factor(&jac, cc, one, true).unwrap().solve(&mut bc);
            full.solve(&mut bf);
            for i in 0..6 {
                assert!(
                    (bc[i] - xc[i]).magnitude() < 1e-12 * bc_norm.max(1.0),
                    "h {h}: {bc:?}"
                );
                assert!(
                    (bf[i] - xc[i]).magnitude() < 1e-12 * bc_norm.max(1.0),
                    "h {h}: {bf:?}"
                );
            }
        }
    }

    /// Van der Pol with mu = 1000 in Liénard-scaled time (Hairer & Wanner II,
    /// eq. (IV.1.5'), eps = 1/mu^2 = 1e-6), y(0) = (2, 0), at t = 2. Reference
    /// from the Test Set for IVP Solvers (Mazzia & Magherini, Univ. Bari),
    /// problem VDPOL (mu = 1000, unscaled t = 2000):
    /// y1 = 1.706167732170469, y2 = mu * (-0.8928097010248125e-3).
    #[test]
    fn van_der_pol_mu_1000_matches_the_test_set_reference() {
        let eps = 1e-6;
        let mut rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / eps;
            true
        };
        let (y1_ref, y2_ref) = (1.706167732170469, -0.8928097010248125);
        let tight = integrate(&mut rhs, [2.0, 0.0], 2.0, 1e-12, 1e-12);
        assert!((tight.y()[0] - y1_ref).abs() < 1e-9, "{:?}", tight.y());
        assert!((tight.y()[1] - y2_ref).abs() < 1e-8, "{:?}", tight.y());
        let loose = integrate(&mut rhs, [2.0, 0.0], 2.0, 1e-6, 1e-6);
        assert!((loose.y()[0] - y1_ref).abs() < 1e-5, "{:?}", loose.y());
        assert!((loose.y()[1] - y2_ref).abs() < 1e-4, "{:?}", loose.y());
        // A stiff problem: a few hundred steps, not the ~1e6 an explicit method needs.
        assert!(loose.counters.steps < 500, "{:?}", loose.counters);
        assert!(
            loose.counters.jac_evals >= 1
                && loose.counters.jac_evals <= loose.counters.steps + loose.counters.rejected
        );
    }

    /// Robertson's chemical kinetics (Hairer & Wanner II, eq. (IV.1.4)) up to
    /// t = 1e11. Reference: Test Set for IVP Solvers, problem ROBER:
    /// y = (0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050).
    /// The mass y1 + y2 + y3 = 1 is conserved by the method (linear invariant).
    #[test]
    fn robertson_matches_the_test_set_reference_and_conserves_mass() {
        let mut rhs = |_t: f64, y: &[f64; 3], dy: &mut [f64; 3]| {
            dy[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
            dy[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1];
            dy[2] = 3e7 * y[1] * y[1];
            true
        };
        let t_end = 1e11;
        let mut s = Radau5::new(&mut rhs, 0.0, [1.0, 0.0, 0.0], 1e-8, 1e-20).unwrap();
        let mut max_mass_err: f64 = 0.0;
        while s.t() < t_end {
            s.step(&mut rhs, t_end, f64::INFINITY).unwrap();
            let y = s.y();
            max_mass_err = max_mass_err.max((y[0] + y[1] + y[2] - 1.0).abs());
        }
        let y = s.y();
        let yref = [
            0.2083340149701255e-7,
            0.8333360770334713e-13,
            0.999_999_979_166_505,
        ];
        for i in 0..3 {
            assert!(
                ((y[i] - yref[i]) / yref[i]).abs() < 1e-5,
                "y[{i}] = {:e} vs {:e}",
                y[i],
                yref[i]
            );
        }
        assert!(max_mass_err < 1e-13, "mass error {max_mass_err:e}");
        assert!(s.counters.steps < 1000, "{:?}", s.counters);
    }

    /// Rigid-wall sedimentation in the overdamped limit (Appendix A, kappa = 0,
    /// alpha = 0): `Delta'' = -xi Delta'/Delta^(3/2) - 1`, xi = 100, from the
    /// overdamped slope `Delta'(0) = -1/xi` at `Delta = 1`. The overdamped
    /// solution is `Delta = u^-2`, `u = 1 + T/(2 xi)`; the inertial correction
    /// (from `u' = 1/(2xi) + (2xi)^-1 (6u'^2/u^4 - 2u''/u^3)`) is
    /// `u += (1 - u^-3)/(2 xi^2)`, relative size 1/xi^2 = 1e-4, with a remainder
    /// O(xi^-4). The stiffness `xi/Delta^(3/2)` grows to 1.3e7 at T = 1e4.
    #[test]
    fn rigid_wall_sedimentation_follows_the_overdamped_law_in_few_steps() {
        let xi = 100.0;
        let mut rhs = sedimentation(xi);
        let y0 = [1.0, -1.0 / xi];
        let mut s = Radau5::new(&mut rhs, 0.0, y0, 1e-10, 1e-14).unwrap();
        let (mut max_lead, mut max_corr): (f64, f64) = (0.0, 0.0);
        for t_out in [1.0, 10.0, 100.0, 1e3, 1e4] {
            while s.t() < t_out {
                s.step(&mut rhs, t_out, f64::INFINITY).unwrap();
            }
            let lead = sedimentation_overdamped(xi, t_out);
            let corr = sedimentation_corrected(xi, t_out);
            max_lead = max_lead.max((s.y()[0] / lead - 1.0).abs());
            max_corr = max_corr.max((s.y()[0] / corr - 1.0).abs());
        }
        assert!(
            max_lead < 1.5e-4 && max_lead > 1e-5,
            "leading-order rel. error {max_lead:e}"
        );
        assert!(max_corr < 2e-7, "corrected rel. error {max_corr:e}");
        let radau_steps = s.counters.steps;
        assert!(radau_steps < 500, "{:?}", s.counters);
        // DOP853 is limited by stability (h < 6.1 Delta^(3/2)/xi, about 5e9
        // steps to T = 1e4): 20 times the RADAU5 step count (359 when written)
        // takes it to T ~ 150, 1.5 % of the way.
        let mut d = Dop853::new(&mut rhs, 0.0, y0, 1e-10, 1e-14).unwrap();
        for _ in 0..20 * radau_steps {
            d.step(&mut rhs, 1e4, f64::INFINITY).unwrap();
        }
        assert!(d.t() < 300.0, "DOP853 reached t = {}", d.t());
    }

    /// Dense output at step midpoints stays within the tolerance that the
    /// error estimator controls (`0.1 rtol^(2/3)`, see the module doc): on the
    /// harmonic oscillator (exact `cos t`) and on the overdamped sedimentation
    /// (corrected closed form, accurate to ~1e-8, see the test above). It also
    /// reproduces the step ends.
    #[test]
    fn dense_output_is_accurate_at_midpoints() {
        let mut ho = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            true
        };
        let xi = 100.0;
        let mut sed = sedimentation(xi);
        let sed_exact = |t: f64| sedimentation_corrected(xi, t);
        for rtol in [1e-6f64, 1e-8] {
            let controlled = 0.1 * rtol.powf(2.0 / 3.0);
            let mut s = Radau5::new(&mut ho, 0.0, [1.0, 0.0], rtol, rtol).unwrap();
            let mut max_mid: f64 = 0.0;
            while s.t() < 10.0 {
                s.step(&mut ho, 10.0, f64::INFINITY).unwrap();
                assert!(s.prepare_dense(&mut ho));
                let (a, b) = (s.t_old(), s.t());
                assert_eq!(s.interpolate(b), *s.y());
                assert!((s.interpolate(a)[0] - s.y_old()[0]).abs() < 1e-14);
                let tm = 0.5 * (a + b);
                max_mid = max_mid.max((s.interpolate(tm)[0] - tm.cos()).abs());
            }
            assert!(
                (s.y()[0] - 10f64.cos()).abs() < 10.0 * rtol,
                "end error at rtol {rtol}"
            );
            assert!(
                max_mid < controlled,
                "oscillator midpoint error {max_mid:e} at rtol {rtol}"
            );

            let mut s = Radau5::new(&mut sed, 0.0, [1.0, -1.0 / xi], rtol, rtol * 1e-4).unwrap();
            let mut max_mid: f64 = 0.0;
            while s.t() < 1e4 {
                s.step(&mut sed, 1e4, f64::INFINITY).unwrap();
                let tm = 0.5 * (s.t_old() + s.t());
                max_mid = max_mid.max((s.interpolate(tm)[0] / sed_exact(tm) - 1.0).abs());
            }
            assert!(
                max_mid < controlled,
                "sedimentation midpoint error {max_mid:e} at rtol {rtol}"
            );
        }
    }

    /// On a stiff problem whose every component is slaved to a smooth
    /// solution (Prothero–Robinson `y' = -lambda (y - cos t) - sin t`,
    /// lambda = 1e4) the filtered estimate allows steps of order 1: the step
    /// ends stay within a few times the controlled tolerance
    /// `atol' + rtol' |y|`, `rtol' = atol' = 0.1 rtol^(2/3)` (3.5x measured at
    /// rtol = 1e-9: the filtered estimate is not sharp under the order
    /// reduction of this problem, Hairer & Wanner II, section IV.15), and the
    /// midpoints of the cubic
    /// collocation polynomial do not (documented limitation of RADAU5's dense
    /// output; softlub's slow variables are not slaved this way, see above).
    #[test]
    fn stiff_prothero_robinson_keeps_the_tolerance_at_step_ends() {
        let lambda = 1e4;
        let mut rhs = |t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            dy[0] = -lambda * (y[0] - t.cos()) - t.sin();
            true
        };
        for rtol in [1e-6f64, 1e-9] {
            let controlled = 0.1 * rtol.powf(2.0 / 3.0);
            let mut s = Radau5::new(&mut rhs, 0.0, [1.0], rtol, rtol).unwrap();
            let mut max_end: f64 = 0.0;
            while s.t() < 10.0 {
                s.step(&mut rhs, 10.0, f64::INFINITY).unwrap();
                max_end = max_end.max((s.y()[0] - s.t().cos()).abs());
            }
            assert!(
                max_end < 5.0 * controlled,
                "end error {max_end:e} at rtol {rtol}"
            );
            assert!(s.counters.steps < 200, "{:?}", s.counters);
        }
    }

    /// Dense output order on a non-stiff problem with fixed steps: halving h
    /// divides the midpoint error by ~2^4 (local order 3 + 1).
    #[test]
    fn dense_output_has_order_three() {
        let mut rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = y[1];
            dy[1] = -y[0];
            true
        };
        let mid_err = |h: f64, rhs: &mut dyn OdeRhs<2>| {
            let mut s = Radau5::new(rhs, 0.0, [1.0, 0.0], 0.5, 0.5).unwrap();
            // One step of exactly h (the step is clipped at t_bound = h).
            s.h = h;
            s.step(rhs, h, h).unwrap();
            assert_eq!(s.t(), h);
            // Compare with the collocation solution itself, not with the
            // exact solution: use the exact one, as the step is accurate to O(h^6).
            (s.interpolate(0.5 * h)[0] - (0.5 * h).cos()).abs()
        };
        let (e1, e2) = (mid_err(0.2, &mut rhs), mid_err(0.1, &mut rhs));
        let order = (e1 / e2).log2();
        assert!(
            (3.5..4.6).contains(&order),
            "observed local order {order} ({e1:e}, {e2:e})"
        );
    }

    /// A refused state shortens the step instead of producing NaN (as for
    /// DOP853): y' = -1 from y = 1 with domain y > 0.
    #[test]
    fn domain_refusal_shrinks_step() {
        let mut rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            dy[0] = -1.0;
            y[0] > 0.0
        };
        let mut s = Radau5::new(&mut rhs, 0.0, [1.0], 1e-8, 1e-10).unwrap();
        let mut err = None;
        for _ in 0..10_000 {
            if let Err(e) = s.step(&mut rhs, 2.0, f64::INFINITY) {
                err = Some(e);
                break;
            }
            assert!(s.y()[0] > 0.0);
        }
        assert!(
            matches!(err, Some(Error::StepSizeTooSmall { .. })),
            "{err:?}"
        );
        assert!((s.t() - 1.0).abs() < 1e-12, "t = {}", s.t());
        assert!(s.counters.rejected > 0);
    }

    /// The Jacobian is reused while Newton converges fast: on a linear problem
    /// (exact Jacobian, one-iteration convergence) it is evaluated once or twice.
    #[test]
    fn jacobian_is_reused_on_a_linear_problem() {
        let mut rhs = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
            dy[0] = -1000.0 * y[0] + y[1];
            dy[1] = -y[1];
            true
        };
        let s = integrate(&mut rhs, [1.0, 1.0], 10.0, 1e-8, 1e-10);
        assert!((s.y()[1] - (-10f64).exp()).abs() < 1e-9);
        assert!(s.counters.jac_evals <= 3, "{:?}", s.counters);
        assert!(s.counters.steps > 10);
    }

    /// An initial state refused by the right-hand side is an error.
    #[test]
    fn refused_initial_state_is_an_error() {
        let mut rhs = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| {
            dy[0] = 1.0;
            y[0] > 0.0
        };
        assert!(matches!(
            Radau5::new(&mut rhs, 0.0, [-1.0], 1e-8, 1e-10),
            Err(Error::InvalidParameter { .. })
        ));
    }
}
