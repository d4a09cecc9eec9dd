//! DOP853 on `L` independent runs of the asymptotic model at once, one run
//! per lane of `[f64; L]` arrays (component-major: `y[i][l]` is component
//! `i` of lane `l`), so that the stage combinations and the right-hand side
//! compile to vector instructions across the lanes.
//!
//! Every lane has its own step size, error norm, accept/reject decision and
//! counters; a lane outside the model's domain at a stage is masked (its
//! step is rejected and shortened, as [`super::dop853::Dop853`] does). The
//! arithmetic of each lane is that of [`super::dop853::Dop853::step`] with
//! the operations in the same order, so a lane takes the same steps, bit for
//! bit, as the scalar integrator from the same state; a lane is loaded from
//! and returned to a scalar [`Dop853`] ([`Dop853Lanes::load`],
//! [`Dop853Lanes::to_dop853`]).

#![allow(clippy::needless_range_loop)] // index loops over lanes are what vectorises

use super::dop853::{
    accepted_factor, inv_eighth_root, Counters, Dop853, DOMAIN_FACTOR, MIN_FACTOR, SAFETY,
};
use super::dop853_tableau::{A, E3, E5};
use crate::model::AsymptoticLanes;

/// State dimension (the ODE models' `[Delta, X_G, Theta, Delta', X_G', Theta']`).
const N: usize = 6;

/// Nonzero columns of `A[s]` for the stages 1..=12, in the order the scalar
/// stage combinations sum them (`dop853_stages`).
const NONZERO: [&[usize]; 13] = [
    &[],
    &[0],
    &[0, 1],
    &[0, 2],
    &[0, 2, 3],
    &[0, 3, 4],
    &[0, 3, 4, 5],
    &[0, 3, 4, 5, 6],
    &[0, 3, 4, 5, 6, 7],
    &[0, 3, 4, 5, 6, 7, 8],
    &[0, 3, 4, 5, 6, 7, 8, 9],
    &[0, 3, 4, 5, 6, 7, 8, 9, 10],
    &[0, 5, 6, 7, 8, 9, 10, 11],
];

/// Nonzero entries of the error estimators `E5`, `E3`.
const ERROR_COLUMNS: [usize; 8] = [0, 5, 6, 7, 8, 9, 10, 11];

type Lanes<const L: usize> = [[f64; L]; N];

/// What one round did to a lane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Round {
    /// Not in a step (empty lane).
    Idle,
    /// The trial step was rejected; the lane tries again, shorter.
    Rejected,
    /// The step was accepted: the lane is at its new state.
    Accepted,
    /// The step size fell below round-off at `(t, h)` (the scalar
    /// integrator's [`crate::Error::StepSizeTooSmall`]).
    TooSmall {
        /// Time of the lane.
        t: f64,
        /// The step size tried.
        h: f64,
    },
}

/// The moving state of `L` DOP853 integrations (see the module doc).
#[derive(Debug, Clone)]
pub(super) struct Dop853Lanes<const L: usize> {
    rtol: [f64; L],
    atol: [f64; L],
    /// Current time of each lane.
    pub(super) t: [f64; L],
    y: Lanes<L>,
    f: Lanes<L>,
    /// Proposed next step.
    h: [f64; L],
    t_old: [f64; L],
    y_old: Lanes<L>,
    f_old: Lanes<L>,
    /// Stages 0..=12 of the last trial (of the last accepted step right after it).
    k: [Lanes<L>; 13],
    y_stage12: Lanes<L>,
    h_lambda: [f64; L],
    /// Counters of each lane.
    pub(super) counters: [Counters; L],
    /// The step size of the trial in progress and whether the step was
    /// rejected before (the locals of the scalar step loop).
    h_trial: [f64; L],
    rejected: [bool; L],
}

impl<const L: usize> Dop853Lanes<L> {
    /// Every lane a copy of `d` (lanes are loaded before use; an unused lane
    /// keeps a valid state so that its masked arithmetic stays finite).
    pub(super) fn new(d: &Dop853<N>) -> Self {
        let col = |v: &[f64; N]| -> Lanes<L> { std::array::from_fn(|i| [v[i]; L]) };
        Self {
            rtol: [d.rtol; L],
            atol: [d.atol; L],
            t: [d.t; L],
            y: col(&d.y),
            f: col(&d.f),
            h: [d.h; L],
            t_old: [d.t_old; L],
            y_old: col(&d.y_old),
            f_old: col(&d.f_old),
            k: std::array::from_fn(|s| col(&d.k[s])),
            y_stage12: col(&d.y_stage12),
            h_lambda: [d.h_lambda; L],
            counters: [d.counters; L],
            h_trial: [0.0; L],
            rejected: [false; L],
        }
    }

    /// Put the integration `d` into lane `l`.
    pub(super) fn load(&mut self, l: usize, d: &Dop853<N>) {
        self.rtol[l] = d.rtol;
        self.atol[l] = d.atol;
        self.t[l] = d.t;
        self.h[l] = d.h;
        self.t_old[l] = d.t_old;
        self.h_lambda[l] = d.h_lambda;
        self.counters[l] = d.counters;
        for i in 0..N {
            self.y[i][l] = d.y[i];
            self.f[i][l] = d.f[i];
            self.y_old[i][l] = d.y_old[i];
            self.f_old[i][l] = d.f_old[i];
            self.y_stage12[i][l] = d.y_stage12[i];
            for s in 0..13 {
                self.k[s][i][l] = d.k[s][i];
            }
        }
    }

    /// Lane `l` as a scalar integration, with the stages of its last step (so
    /// that its dense output can be prepared).
    pub(super) fn to_dop853(&self, l: usize) -> Dop853<N> {
        let col = |v: &Lanes<L>| -> [f64; N] { std::array::from_fn(|i| v[i][l]) };
        let mut k = [[0.0; N]; 16];
        for (s, ks) in k.iter_mut().enumerate().take(13) {
            *ks = col(&self.k[s]);
        }
        Dop853 {
            rtol: self.rtol[l],
            atol: self.atol[l],
            t: self.t[l],
            y: col(&self.y),
            f: col(&self.f),
            h: self.h[l],
            t_old: self.t_old[l],
            y_old: col(&self.y_old),
            f_old: col(&self.f_old),
            k,
            dense: [[0.0; N]; 7],
            dense_ready: false,
            y_stage12: col(&self.y_stage12),
            h_lambda: self.h_lambda[l],
            counters: self.counters[l],
        }
    }

    /// State of lane `l`.
    pub(super) fn y(&self, l: usize) -> [f64; N] {
        std::array::from_fn(|i| self.y[i][l])
    }
    /// Derivative at the state of lane `l`.
    pub(super) fn f(&self, l: usize) -> [f64; N] {
        std::array::from_fn(|i| self.f[i][l])
    }
    /// Stiffness indicator `h |lambda|` of the last accepted step of lane `l`.
    pub(super) fn h_lambda(&self, l: usize) -> f64 {
        self.h_lambda[l]
    }

    /// Begin a step of lane `l` no longer than `h_max`.
    pub(super) fn begin(&mut self, l: usize, h_max: f64) {
        self.h_trial[l] = self.h[l].min(h_max);
        self.rejected[l] = false;
    }

    /// One trial step in every lane of `active` (each begun with
    /// [`Dop853Lanes::begin`]), never beyond `t_bound`; a stage whose gap is
    /// outside `(lo, hi)` rejects its lane's step.
    ///
    /// On x86-64 the same code compiled for AVX-512F or AVX2 runs when the
    /// processor has them (detected at run time): wider vectors, the same
    /// operations (no fused multiply-adds are formed), the same bits.
    pub(super) fn round(
        &mut self,
        rhs: &AsymptoticLanes<L>,
        lo: &[f64; L],
        hi: &[f64; L],
        active: &[bool; L],
        t_bound: &[f64; L],
    ) -> [Round; L] {
        #[cfg(target_arch = "x86_64")]
        {
            if L >= 8 && std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has AVX-512F (checked just above).
                return unsafe { self.round_avx512(rhs, lo, hi, active, t_bound) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the processor has AVX2 (checked just above).
                return unsafe { self.round_avx2(rhs, lo, hi, active, t_bound) };
            }
        }
        self.round_generic(rhs, lo, hi, active, t_bound)
    }

    /// [`Dop853Lanes::round`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn round_avx2(
        &mut self,
        rhs: &AsymptoticLanes<L>,
        lo: &[f64; L],
        hi: &[f64; L],
        active: &[bool; L],
        t_bound: &[f64; L],
    ) -> [Round; L] {
        self.round_generic(rhs, lo, hi, active, t_bound)
    }

    /// [`Dop853Lanes::round`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn round_avx512(
        &mut self,
        rhs: &AsymptoticLanes<L>,
        lo: &[f64; L],
        hi: &[f64; L],
        active: &[bool; L],
        t_bound: &[f64; L],
    ) -> [Round; L] {
        self.round_generic(rhs, lo, hi, active, t_bound)
    }

    /// The body of [`Dop853Lanes::round`], for every instruction set.
    #[inline(always)]
    fn round_generic(
        &mut self,
        rhs: &AsymptoticLanes<L>,
        lo: &[f64; L],
        hi: &[f64; L],
        active: &[bool; L],
        t_bound: &[f64; L],
    ) -> [Round; L] {
        let mut out = [Round::Idle; L];
        let mut live = [false; L];
        let mut h_try = [0.0; L];
        let mut t_new = [0.0; L];
        for l in 0..L {
            if !active[l] {
                continue;
            }
            let (t, h) = (self.t[l], self.h_trial[l]);
            let min_step = 10.0 * (t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            if h < min_step {
                out[l] = Round::TooSmall { t, h };
                continue;
            }
            let mut tn = t + h;
            if tn >= t_bound[l] {
                tn = t_bound[l];
            }
            t_new[l] = tn;
            h_try[l] = tn - t;
            live[l] = true;
        }
        let (y_new, ok) = self.stages(rhs, lo, hi, &mut live, &h_try);
        let err = self.error_norm(&h_try, &y_new);
        let stiff = self.stiffness_indicator(&h_try, &y_new);
        let mut accept = [false; L];
        for l in 0..L {
            if !active[l] || out[l] != Round::Idle {
                continue;
            }
            if !ok[l] {
                // a stage left the domain
                self.counters[l].rejected += 1;
                self.rejected[l] = true;
                self.h_trial[l] = h_try[l] * DOMAIN_FACTOR;
                out[l] = Round::Rejected;
                continue;
            }
            let e = err[l];
            if e < 1.0 {
                let factor = accepted_factor(e, self.rejected[l]);
                self.h_lambda[l] = stiff[l];
                self.t_old[l] = self.t[l];
                self.t[l] = t_new[l];
                let h = self.h_trial[l];
                self.h[l] = (h_try[l] * factor).max(if t_new[l] == t_bound[l] { h } else { 0.0 });
                self.counters[l].steps += 1;
                accept[l] = true;
                out[l] = Round::Accepted;
            } else {
                self.counters[l].rejected += 1;
                self.rejected[l] = true;
                self.h_trial[l] = h_try[l] * (SAFETY * inv_eighth_root(e)).max(MIN_FACTOR);
                out[l] = Round::Rejected;
            }
        }
        for i in 0..N {
            for l in 0..L {
                if accept[l] {
                    self.y_old[i][l] = self.y[i][l];
                    self.f_old[i][l] = self.f[i][l];
                    self.y[i][l] = y_new[i][l];
                    self.f[i][l] = self.k[12][i][l];
                }
            }
        }
        out
    }

    /// The 12 stages and the new solution of the lanes in `live`; a lane
    /// refused at a stage (or with a non-finite result) leaves `live` and
    /// its `ok` is false. Counts each lane's evaluations as the scalar
    /// integrator does (up to and including a refused stage).
    #[inline(always)]
    fn stages(
        &mut self,
        rhs: &AsymptoticLanes<L>,
        lo: &[f64; L],
        hi: &[f64; L],
        live: &mut [bool; L],
        h: &[f64; L],
    ) -> (Lanes<L>, [bool; L]) {
        self.k[0] = self.f;
        let mut ys = [[0.0; L]; N];
        for s in 1..13 {
            stage_state(s, &self.y, &self.k, h, &mut ys);
            for l in 0..L {
                if live[l] {
                    self.counters[l].rhs_evals += 1;
                    // Written so that NaN is refused too.
                    live[l] = ys[0][l] > lo[l] && ys[0][l] < hi[l];
                }
            }
            let mut ks = [[0.0; L]; N];
            rhs.derivative(&ys, &mut ks);
            self.k[s] = ks;
            if s == 11 {
                self.y_stage12 = ys;
            }
        }
        let mut ok = *live;
        for l in 0..L {
            for i in 0..N {
                ok[l] &= ys[i][l].is_finite() && self.k[12][i][l].is_finite();
            }
        }
        *live = ok;
        (ys, ok)
    }

    /// Hairer's error norm of the last trial in every lane (as
    /// `Dop853::error_norm`).
    #[inline(always)]
    fn error_norm(&self, h: &[f64; L], y_new: &Lanes<L>) -> [f64; L] {
        let (mut e5, mut e3) = ([0.0; L], [0.0; L]);
        for i in 0..N {
            let k = &self.k;
            for l in 0..L {
                let sc = self.atol[l] + self.rtol[l] * self.y[i][l].abs().max(y_new[i][l].abs());
                let c = ERROR_COLUMNS;
                let mut a5 = E5[c[0]] * k[c[0]][i][l];
                let mut a3 = E3[c[0]] * k[c[0]][i][l];
                for &j in &c[1..] {
                    a5 += E5[j] * k[j][i][l];
                    a3 += E3[j] * k[j][i][l];
                }
                let (q5, q3) = (a5 / sc, a3 / sc);
                e5[l] += q5 * q5;
                e3[l] += q3 * q3;
            }
        }
        std::array::from_fn(|l| {
            let denom = e5[l] + 0.01 * e3[l];
            if denom == 0.0 {
                0.0
            } else {
                h[l].abs() * e5[l] / (denom * N as f64).sqrt()
            }
        })
    }

    /// Hairer's stiffness indicator of the last trial in every lane (as
    /// `Dop853::stiffness_indicator`).
    #[inline(always)]
    fn stiffness_indicator(&self, h: &[f64; L], y_new: &Lanes<L>) -> [f64; L] {
        let (mut num, mut den) = ([0.0; L], [0.0; L]);
        for i in 0..N {
            for l in 0..L {
                let a = self.k[12][i][l] - self.k[11][i][l];
                let b = y_new[i][l] - self.y_stage12[i][l];
                num[l] += a * a;
                den[l] += b * b;
            }
        }
        std::array::from_fn(|l| {
            if den[l] > 0.0 {
                h[l].abs() * (num[l] / den[l]).sqrt()
            } else {
                0.0
            }
        })
    }
}

/// `out = y + h * sum_j A[s][j] k[j]` in every lane, summed in the order of
/// the scalar stage combinations.
#[inline(always)]
fn stage_state<const L: usize>(
    s: usize,
    y: &Lanes<L>,
    k: &[Lanes<L>; 13],
    h: &[f64; L],
    out: &mut Lanes<L>,
) {
    let nz = NONZERO[s];
    let a = &A[s];
    for i in 0..N {
        let mut acc = [0.0; L];
        let j0 = nz[0];
        for l in 0..L {
            acc[l] = a[j0] * k[j0][i][l];
        }
        for &j in &nz[1..] {
            for l in 0..L {
                acc[l] += a[j] * k[j][i][l];
            }
        }
        for l in 0..L {
            out[i][l] = y[i][l] + h[l] * acc[l];
        }
    }
}
