//! Drag integrals of the full model, Eqs. (dragp) and (drags), with the
//! analytic far-field tails beyond `|s| = L`.
//!
//! On the grid: `int P ds` and `int s P ds` by the trapezoid rule at the
//! nodes; `int U_Z|cylinder ds` with `U_Z = P_s H / 2 + (X_G' + Theta') / H`
//! by the midpoint rule on the faces. Beyond `|s| = L` the pressure is the
//! rigid quasi-static one (tiltpres) (the wall deflection `kappa P / H` is
//! `O(kappa L^-5)` there) and its integrals are added in closed form.

use serde::Serialize;
use std::f64::consts::PI;

use super::grid::Grid;

/// The three drag components of Eq. (3drag), scaled as in the paper:
/// `D_perp = int P ds` (dragp), `D_p_par = -sqrt(2 eps) int s P ds` (dragp),
/// `D_sigma_par = -sqrt(eps/2) int U_Z|cylinder ds` (drags).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Forces {
    /// Normal pressure drag `D_perp` (Eq. (dragp), e_z part).
    pub d_perp: f64,
    /// Tangential pressure drag `D_p_par` (Eq. (dragp), e_x part).
    pub d_p_par: f64,
    /// Tangential shear drag `D_sigma_par` (Eq. (drags)).
    pub d_sigma_par: f64,
}

impl Forces {
    /// The first-order asymptotic drags, Eq. (3drag), for a given motion.
    /// `accel = [Delta'', X_G'', Theta'']`.
    ///
    /// ## Reference
    /// Eq. (3drag) (zeroth order: (zeroperp), (zeropara), (zerosig)).
    pub fn asymptotic(
        delta: f64,
        vel: [f64; 3],
        accel: [f64; 3],
        kappa: f64,
        epsilon: f64,
    ) -> Self {
        let [dd, xd, td] = vel;
        let [ddd, xdd, tdd] = accel;
        let w = td - xd;
        let s2e = (2.0 * epsilon).sqrt();
        let se2 = (epsilon / 2.0).sqrt();
        let d32 = delta.powf(1.5);
        let d52 = delta.powf(2.5);
        let d72 = delta.powf(3.5);
        let d92 = delta.powf(4.5);
        let d_perp = -1.5 * PI * dd / d32
            + kappa
                * (45.0 * PI * ddd / (16.0 * d72) - 63.0 * PI * dd * dd / (8.0 * d92)
                    + 3.0 * PI * w * w / (8.0 * d72));
        let d_p_par = PI * s2e * w / delta.sqrt()
            + kappa * se2 * (23.0 * PI * dd * w / (8.0 * d72) + PI * (xdd - tdd) / (2.0 * d52));
        let d_sigma_par = -PI * s2e * td / delta.sqrt()
            + kappa
                * se2
                * (PI * (tdd - xdd) / (4.0 * d52) + PI * dd * xd / (2.0 * d72)
                    - 19.0 * PI * dd * td / (8.0 * d72));
        Self {
            d_perp,
            d_p_par,
            d_sigma_par,
        }
    }

    /// Forces from the three raw integrals.
    pub(crate) fn from_integrals(i: &Integrals, epsilon: f64) -> Self {
        Self {
            d_perp: i.p,
            d_p_par: -(2.0 * epsilon).sqrt() * i.sp,
            d_sigma_par: -(epsilon / 2.0).sqrt() * i.uz,
        }
    }
}

/// Rigid quasi-static pressure, Eq. (tiltpres), in the moving coordinate `s`:
/// `P0 = -(3 Delta' + 2 (Theta' - X_G') s) / (Delta + s^2)^2`.
pub fn rigid_pressure(s: f64, delta: f64, delta_dot: f64, x_dot: f64, theta_dot: f64) -> f64 {
    let h = delta + s * s;
    -(3.0 * delta_dot + 2.0 * (theta_dot - x_dot) * s) / (h * h)
}

/// `int P ds`, `int s P ds`, `int U_Z|cylinder ds` over the whole line.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Integrals {
    pub p: f64,
    pub sp: f64,
    pub uz: f64,
}

/// One-sided far-field integrals `(int_L^inf ds/h, int_L^inf ds/h^2,
/// int_L^inf s^2 ds/h^2)` with `h = Delta + s^2`. Valid for any
/// `Delta > -L^2` (the full model allows `Delta < 0`: the cylinder may sink
/// below the undeformed wall while the gap `H` stays positive): a series in
/// `Delta / L^2` when it is small, the closed forms otherwise.
pub(crate) fn tail_moments(l: f64, delta: f64) -> (f64, f64, f64) {
    let x = -delta / (l * l);
    if x.abs() < 0.25 {
        let (mut i0, mut i2, mut is2) = (0.0, 0.0, 0.0);
        let mut xp = 1.0;
        for k in 0..60 {
            let kf = k as f64;
            i0 += xp / (2.0 * kf + 1.0);
            is2 += (kf + 1.0) * xp / (2.0 * kf + 1.0);
            i2 += (kf + 1.0) * xp / (2.0 * kf + 3.0);
            xp *= x;
            if xp.abs() < 1e-18 {
                break;
            }
        }
        (i0 / l, i2 / (l * l * l), is2 / l)
    } else {
        // delta > L^2 / 4 > 0 here
        let sd = delta.sqrt();
        let hl = delta + l * l;
        let i0 = (sd / l).atan() / sd;
        let i2 = (sd / l).atan() / (2.0 * delta * sd) - l / (2.0 * delta * hl);
        (i0, i2, i0 - delta * i2)
    }
}

/// Contributions of `|s| > L` (both sides) with the rigid pressure (tiltpres).
pub(crate) fn tails(l: f64, delta: f64, delta_dot: f64, x_dot: f64, theta_dot: f64) -> Integrals {
    let hl = delta + l * l;
    let (i0, i2, is2) = tail_moments(l, delta);
    let w = theta_dot - x_dot;
    let v = x_dot + theta_dot;
    Integrals {
        p: -6.0 * delta_dot * i2,
        sp: -4.0 * w * is2,
        uz: 2.0 * w * l / hl + 4.0 * w * is2 + 2.0 * v * i0,
    }
}

/// The running sums of the grid integrals: the tails, then the trapezoid
/// rule over the nodes for `int P` and `int s P`, the midpoint rule over
/// the faces for `int U_Z|cylinder` ([`uz_face`]). Shared by
/// [`integrals_with`] and the right-hand side's fused pass over the faces,
/// so that both add the same terms in the same order.
pub(crate) struct IntegralSums {
    out: Integrals,
    v: f64,
}

impl IntegralSums {
    /// The tails of `y = [Delta, X_G, Theta, Delta', X_G', Theta']` on `grid`.
    pub(crate) fn new(grid: &Grid, y: &[f64]) -> Self {
        Self {
            out: tails(grid.half_width(), y[0], y[3], y[4], y[5]),
            v: y[4] + y[5],
        }
    }

    /// Node `i` with pressure `p`.
    #[inline]
    pub(crate) fn node(&mut self, grid: &Grid, i: usize, p: f64) {
        self.out.p += grid.w[i] * p;
        self.out.sp += grid.w[i] * grid.s[i] * p;
    }

    /// Face `f` with pressure jump `dp` and gap `hf`.
    #[inline]
    pub(crate) fn face(&mut self, grid: &Grid, f: usize, dp: f64, hf: f64) {
        self.out.uz += uz_face(dp, hf, self.v, grid.d[f]);
    }

    /// The integrals.
    pub(crate) fn finish(self) -> Integrals {
        self.out
    }
}

/// The integrals on the grid (with tails), for the full nodal pressure `p`
/// (boundary nodes included) and `y = [Delta, X_G, Theta, Delta', X_G', Theta']`.
/// `None` if the gap is not positive somewhere.
pub(crate) fn integrals(grid: &Grid, p: &[f64], kappa: f64, y: &[f64]) -> Option<Integrals> {
    let delta = y[0];
    integrals_with(grid, p, y, |f| {
        delta + grid.sf2[f] + 0.5 * kappa * (p[f] + p[f + 1])
    })
}

/// The integrals on the grid (with tails) for any wall law: `face_gap(f)`
/// is the gap `H_f` on face `f`.
pub(crate) fn integrals_with(
    grid: &Grid,
    p: &[f64],
    y: &[f64],
    face_gap: impl Fn(usize) -> f64,
) -> Option<Integrals> {
    let mut sums = IntegralSums::new(grid, y);
    for (i, &pi) in p[..grid.len()].iter().enumerate() {
        sums.node(grid, i, pi);
    }
    let mut ok = true;
    for f in 0..grid.d.len() {
        let hf = face_gap(f);
        ok &= hf > 0.0;
        sums.face(grid, f, p[f + 1] - p[f], hf);
    }
    ok.then(|| sums.finish())
}

/// The midpoint-rule contribution of one face (width `d`, gap `hf`,
/// pressure jump `dp`) to `int U_Z|cylinder ds`, `U_Z = P_s H / 2 + V / H`.
#[inline]
fn uz_face(dp: f64, hf: f64, v: f64, d: f64) -> f64 {
    0.5 * dp * hf + v * d / hf
}

/// Gradients of the three grid integrals with respect to the interior nodal
/// pressures `p[1..N-1]` (written to `gp`, `gsp`, `guz`, each of length `N - 2`).
pub(crate) fn integral_gradients(
    grid: &Grid,
    p: &[f64],
    kappa: f64,
    y: &[f64],
    gp: &mut [f64],
    gsp: &mut [f64],
    guz: &mut [f64],
) {
    let delta = y[0];
    let v = y[4] + y[5];
    let n = grid.len();
    for i in 1..n - 1 {
        gp[i - 1] = grid.w[i];
        gsp[i - 1] = grid.w[i] * grid.s[i];
        guz[i - 1] = 0.0;
    }
    for f in 0..n - 1 {
        let (pa, pb) = (p[f], p[f + 1]);
        let hf = delta + grid.sf[f] * grid.sf[f] + 0.5 * kappa * (pa + pb);
        let common = 0.25 * kappa * (pb - pa) - 0.5 * kappa * v * grid.d[f] / (hf * hf);
        if f >= 1 {
            guz[f - 1] += -0.5 * hf + common; // node f is the left node of face f
        }
        if f < n - 2 {
            guz[f] += 0.5 * hf + common; // node f+1 is the right node
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tails plus the exact finite integrals reproduce Appendix A's totals.
    #[test]
    fn tail_series_matches_closed_form() {
        for &(l, d) in &[(3.0f64, 2.0f64), (5.0, 0.7), (2.5, 1.2)] {
            let sd: f64 = d.sqrt();
            let hl = d + l * l;
            let i0 = (sd / l).atan() / sd;
            let i2 = (sd / l).atan() / (2.0 * d * sd) - l / (2.0 * d * hl);
            let (a, b, c) = tail_moments(l, d);
            assert!((a - i0).abs() < 1e-14 * i0, "{a} {i0}");
            assert!((b - i2).abs() < 1e-12 * i2, "{b} {i2}");
            assert!((c - (i0 - d * i2)).abs() < 1e-13 * c);
        }
        // Delta < 0: int_L^inf ds / (s^2 - a^2) = ln((L + a) / (L - a)) / (2 a)
        let (l, a) = (4.0f64, 1.0f64);
        let exact = ((l + a) / (l - a)).ln() / (2.0 * a);
        assert!((tail_moments(l, -a * a).0 - exact).abs() < 1e-14);
    }

    #[test]
    fn tails_complete_the_rigid_integrals() {
        let (delta, dd, xd, td) = (0.7, -0.3, 2.0, 0.5);
        // int_{-L}^{L} by a fine composite Simpson rule
        let l = 5.0;
        let m = 200_000;
        let h = 2.0 * l / m as f64;
        let mut acc = Integrals::default();
        for k in 0..=m {
            let s = -l + k as f64 * h;
            let wk = if k == 0 || k == m {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            } * h
                / 3.0;
            let p = rigid_pressure(s, delta, dd, xd, td);
            let hh = delta + s * s;
            let ps = {
                let e = 1e-6;
                (rigid_pressure(s + e, delta, dd, xd, td)
                    - rigid_pressure(s - e, delta, dd, xd, td))
                    / (2.0 * e)
            };
            acc.p += wk * p;
            acc.sp += wk * s * p;
            acc.uz += wk * (0.5 * ps * hh + (xd + td) / hh);
        }
        let t = tails(l, delta, dd, xd, td);
        let f = Forces::from_integrals(
            &Integrals {
                p: acc.p + t.p,
                sp: acc.sp + t.sp,
                uz: acc.uz + t.uz,
            },
            0.1,
        );
        let a = Forces::asymptotic(delta, [dd, xd, td], [0.0; 3], 0.0, 0.1);
        assert!(
            (f.d_perp - a.d_perp).abs() < 1e-8 * a.d_perp.abs(),
            "{f:?} {a:?}"
        );
        assert!(
            (f.d_p_par - a.d_p_par).abs() < 1e-8 * a.d_p_par.abs(),
            "{f:?} {a:?}"
        );
        assert!(
            (f.d_sigma_par - a.d_sigma_par).abs() < 1e-7 * a.d_sigma_par.abs(),
            "{f:?} {a:?}"
        );
    }
}
