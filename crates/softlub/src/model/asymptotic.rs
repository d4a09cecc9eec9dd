use super::{Model, SingularHeight};
use crate::geometry::{self, CYLINDER};
use crate::params::Params;
use crate::solve::ModelKind;

/// The paper's equations of motion to first order in kappa, Eq. (tdirect),
/// with the mass matrix (docs/theory.md §2)
///
/// ```text
/// M = | m_z   0      0      |     m_z = 1 - (15/8) kappa xi / Delta^(7/2)
///     | 0     1 - a  a      |     a   = kappa eps xi / (12 Delta^(5/2))
///     | 0     2a     1 - 2a |     det M = m_z (1 - 3a)
/// ```
///
/// solved in closed form. The forcing is
///
/// ```text
/// f_z     = -xi D'/D^(3/2) - (kappa xi/4) [21 D'^2/D^(9/2) - (Th' - X')^2/D^(7/2)] - cos(alpha)
/// f_x     = -(2 eps xi/3) X'/sqrt(D) - (kappa eps xi/6) [(19/4) D' X' - D' Th']/D^(7/2) + sqrt(eps/2) sin(alpha)
/// f_theta = -(4 eps xi/3) Th'/sqrt(D) - (kappa eps xi/3) [(19/4) D' Th' - D' X']/D^(7/2)
/// ```
///
/// [`Asymptotic::on`] takes another wall's coefficients
/// ([`geometry::CYLINDER_INCOMPRESSIBLE`]: every O(kappa) term one power of
/// `Delta` steeper, docs/wall-laws.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Asymptotic {
    params: Params,
    g: &'static geometry::Coefficients,
    c: Coefficients,
}

/// Constant factors of (tdirect) for these parameters, from the
/// geometric coefficients of [`CYLINDER`], computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coefficients {
    xi: f64,
    cos_a: f64,
    /// `sqrt(eps/2) sin(alpha)`.
    drive_x: f64,
    /// `2 eps xi / 3`.
    damp_x: f64,
    /// `4 eps xi / 3`.
    damp_t: f64,
    /// `kappa xi / 4`.
    kz: f64,
    /// `kappa eps xi / 6`.
    kx: f64,
    /// `kappa eps xi / 3`.
    kt: f64,
    /// `(15/8) kappa xi`.
    mz: f64,
    /// `kappa eps xi / 12`.
    a: f64,
    /// `21`, the squeeze term of the normal bracket.
    squeeze: f64,
    /// `19/4`, the cross term of the tangential brackets.
    cross: f64,
    /// `q = 7/2 + p`, the power of `1/Delta` of `m_z` (the wall's `p`,
    /// [`geometry::Coefficients::wall_power`]).
    q: f64,
    /// Whether `p = 1` (`p` is 0 or 1): the O(kappa) terms take one more `1/Delta`.
    steeper: bool,
}

impl Asymptotic {
    /// The asymptotic model for these parameters (the paper's wall).
    pub fn new(params: Params) -> Self {
        Self::on(params, &CYLINDER)
    }

    /// The asymptotic model on the wall whose coefficients are `g`
    /// ([`geometry::Coefficients::on_wall`]).
    pub fn on(params: Params, g: &'static geometry::Coefficients) -> Self {
        let (k, xi, eps) = (params.kappa(), params.xi(), params.epsilon());
        let (sin_a, cos_a) = params.alpha().sin_cos();
        Self {
            params,
            g,
            c: Coefficients {
                xi,
                cos_a,
                drive_x: (eps / 2.0).sqrt() * sin_a,
                damp_x: g.sliding_drag * eps * xi,
                damp_t: g.spin_drag * eps * xi,
                kz: g.normal_lift * k * xi,
                kx: g.sliding_coupling * k * eps * xi,
                kt: g.spin_coupling * k * eps * xi,
                mz: g.normal_mass * k * xi,
                a: g.tangential_mass * k * eps * xi,
                squeeze: g.squeeze,
                cross: g.cross,
                q: g.q(),
                steeper: g.wall_power != 0.0,
            },
        }
    }

    /// The wall's coefficients of this model.
    pub fn coefficients(&self) -> &'static geometry::Coefficients {
        self.g
    }

    /// Effective normal mass `m_z(Delta) = 1 - (15/8) kappa xi / Delta^(7/2)`
    /// (on another wall `1 - Mz kappa xi / Delta^q`).
    pub fn m_z(&self, delta: f64) -> f64 {
        1.0 - self.c.mz * self.wall_factor(delta) / (delta.powi(3) * delta.sqrt())
    }

    /// `a(Delta) = kappa eps xi / (12 Delta^(5/2))` of the tangential block
    /// (on another wall `Ma kappa eps xi / Delta^(q-1)`).
    pub fn a(&self, delta: f64) -> f64 {
        self.c.a * self.wall_factor(delta) / (delta * delta * delta.sqrt())
    }

    /// The accelerations `M^-1 f` for a forcing `f` at height `delta` (the
    /// mass matrix solved in closed form).
    pub fn solve_mass(&self, delta: f64, f: [f64; 3]) -> [f64; 3] {
        let (mz, a) = (self.m_z(delta), self.a(delta));
        let inv_det_t = 1.0 / (1.0 - 3.0 * a);
        [
            f[0] / mz,
            ((1.0 - 2.0 * a) * f[1] - a * f[2]) * inv_det_t,
            ((1.0 - a) * f[2] - 2.0 * a * f[1]) * inv_det_t,
        ]
    }

    /// The wall's extra `1/Delta^p` on the O(kappa) terms (exactly 1 for
    /// the Winkler wall).
    #[inline(always)]
    fn wall_factor(&self, delta: f64) -> f64 {
        if self.c.steeper {
            1.0 / delta
        } else {
            1.0
        }
    }

    /// Forcing `[f_z, f_x, f_theta]`, `m_z` and `a` at one state, sharing the
    /// powers of Delta (one square root, two divisions).
    #[inline(always)]
    fn terms(&self, y: &[f64; 6]) -> ([f64; 3], f64, f64) {
        let c = &self.c;
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let sq = d.sqrt();
        let inv_d = 1.0 / d;
        let inv_sq = inv_d * sq; // 1/sqrt(D)
        let d_m15 = inv_d * inv_sq; // D^(-3/2)
        let d_m25 = d_m15 * inv_d;
        let d_m35 = d_m25 * inv_d;
        let w = self.wall_factor(d);
        let (d_m25, d_m35) = (d_m25 * w, d_m35 * w);
        let slip = td - xd;
        let f = [
            -c.xi * dd * d_m15
                - c.kz * (c.squeeze * dd * dd * inv_d - slip * slip) * d_m35
                - c.cos_a,
            -c.damp_x * xd * inv_sq - c.kx * dd * (c.cross * xd - td) * d_m35 + c.drive_x,
            -c.damp_t * td * inv_sq - c.kt * dd * (c.cross * td - xd) * d_m35,
        ];
        (f, 1.0 - c.mz * d_m35, c.a * d_m25)
    }
}

/// [`Asymptotic`] for `L` runs at once, lane `l` holding the coefficients of
/// one model (possibly with different parameters and walls): the state
/// derivative of every lane in one pass, with the same operations in the same
/// order as [`Model::derivative`] of each model (so the same bits), written as
/// loops over the lanes that the compiler turns into vector instructions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsymptoticLanes<const L: usize> {
    xi: [f64; L],
    cos_a: [f64; L],
    drive_x: [f64; L],
    damp_x: [f64; L],
    damp_t: [f64; L],
    kz: [f64; L],
    kx: [f64; L],
    kt: [f64; L],
    mz: [f64; L],
    a: [f64; L],
    squeeze: [f64; L],
    cross: [f64; L],
    /// 1 where the wall is steeper (`p = 1`), else 0.
    steeper: [f64; L],
}

impl<const L: usize> AsymptoticLanes<L> {
    /// Every lane holding `m`.
    pub fn splat(m: &Asymptotic) -> Self {
        let c = &m.c;
        Self {
            xi: [c.xi; L],
            cos_a: [c.cos_a; L],
            drive_x: [c.drive_x; L],
            damp_x: [c.damp_x; L],
            damp_t: [c.damp_t; L],
            kz: [c.kz; L],
            kx: [c.kx; L],
            kt: [c.kt; L],
            mz: [c.mz; L],
            a: [c.a; L],
            squeeze: [c.squeeze; L],
            cross: [c.cross; L],
            steeper: [if c.steeper { 1.0 } else { 0.0 }; L],
        }
    }

    /// Put model `m` in lane `l` (`l < L`).
    pub fn set(&mut self, l: usize, m: &Asymptotic) {
        let c = &m.c;
        self.xi[l] = c.xi;
        self.cos_a[l] = c.cos_a;
        self.drive_x[l] = c.drive_x;
        self.damp_x[l] = c.damp_x;
        self.damp_t[l] = c.damp_t;
        self.kz[l] = c.kz;
        self.kx[l] = c.kx;
        self.kt[l] = c.kt;
        self.mz[l] = c.mz;
        self.a[l] = c.a;
        self.squeeze[l] = c.squeeze;
        self.cross[l] = c.cross;
        self.steeper[l] = if c.steeper { 1.0 } else { 0.0 };
    }

    /// `dy = f(y)` in every lane (`y[i][l]`: component `i` of lane `l`), no
    /// domain checks: a lane outside `Delta > 0` or on a singular height
    /// gets non-finite values, which the caller masks.
    #[inline(always)]
    pub fn derivative(&self, y: &[[f64; L]; 6], dy: &mut [[f64; L]; 6]) {
        for l in 0..L {
            let (d, dd, xd, td) = (y[0][l], y[3][l], y[4][l], y[5][l]);
            let sq = d.sqrt();
            let inv_d = 1.0 / d;
            let inv_sq = inv_d * sq;
            let d_m15 = inv_d * inv_sq;
            let d_m25 = d_m15 * inv_d;
            let d_m35 = d_m25 * inv_d;
            // wall_factor: 1/Delta (the same quotient as inv_d) or exactly 1
            let w = if self.steeper[l] != 0.0 { inv_d } else { 1.0 };
            let (d_m25, d_m35) = (d_m25 * w, d_m35 * w);
            let slip = td - xd;
            let f_z = -self.xi[l] * dd * d_m15
                - self.kz[l] * (self.squeeze[l] * dd * dd * inv_d - slip * slip) * d_m35
                - self.cos_a[l];
            let f_x = -self.damp_x[l] * xd * inv_sq
                - self.kx[l] * dd * (self.cross[l] * xd - td) * d_m35
                + self.drive_x[l];
            let f_t =
                -self.damp_t[l] * td * inv_sq - self.kt[l] * dd * (self.cross[l] * td - xd) * d_m35;
            let mz = 1.0 - self.mz[l] * d_m35;
            let a = self.a[l] * d_m25;
            let inv_det_t = 1.0 / (1.0 - 3.0 * a);
            dy[0][l] = y[3][l];
            dy[1][l] = y[4][l];
            dy[2][l] = y[5][l];
            dy[3][l] = f_z / mz;
            dy[4][l] = ((1.0 - 2.0 * a) * f_x - a * f_t) * inv_det_t;
            dy[5][l] = ((1.0 - a) * f_t - 2.0 * a * f_x) * inv_det_t;
        }
    }
}

/// `m_z = 1 - (15/8) kappa xi / Delta^(7/2)` (docs/theory.md Eq. 2.3).
pub(crate) fn m_z(p: &Params, delta: f64) -> f64 {
    1.0 - CYLINDER.normal_mass * p.kappa() * p.xi() / (delta.powi(3) * delta.sqrt())
}

/// `a = kappa eps xi / (12 Delta^(5/2))` (docs/theory.md Eq. 2.4).
pub(crate) fn a_coef(p: &Params, delta: f64) -> f64 {
    CYLINDER.tangential_mass * p.kappa() * p.epsilon() * p.xi() / (delta * delta * delta.sqrt())
}

impl Model for Asymptotic {
    /// On the Winkler wall [`crate::pressure::diagnostics`]; on a steeper
    /// wall the same quantities with this wall's `m_z`, `a` and deflection
    /// (`kappa max|P0_XX| / Delta` for the incompressible layer).
    fn diagnostics(&self, state: &crate::State) -> crate::solve::Diagnostics {
        if !self.c.steeper {
            return crate::pressure::diagnostics(self.params(), state);
        }
        let d = state.delta;
        crate::solve::Diagnostics::Asymptotic {
            m_z: self.m_z(d),
            one_minus_3a: 1.0 - 3.0 * self.a(d),
            deflection_ratio: self.params.kappa() * crate::pressure::max_abs_p0_xx(state) / d,
        }
    }
    fn kind(&self) -> ModelKind {
        ModelKind::Asymptotic
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3] {
        self.terms(y).0
    }
    #[inline]
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3] {
        let ([f_z, f_x, f_t], mz, a) = self.terms(y);
        let inv_det_t = 1.0 / (1.0 - 3.0 * a);
        [
            f_z / mz,
            ((1.0 - 2.0 * a) * f_x - a * f_t) * inv_det_t,
            ((1.0 - a) * f_t - 2.0 * a * f_x) * inv_det_t,
        ]
    }
    fn singular_heights(&self) -> Vec<SingularHeight> {
        crate::closed_form::singular_heights_on(self.g, &self.params)
    }
    fn has_jacobian(&self) -> bool {
        true
    }
    /// The derivatives of the closed-form accelerations of Eq. (tdirect)
    /// (see [`Asymptotic`]) with respect to `Delta`, `Delta'`, `X_G'` and
    /// `Theta'`, term by term; the accelerations do not depend on `X_G` and
    /// `Theta`.
    fn jacobian(&self, y: &[f64; 6]) -> [[f64; 6]; 6] {
        let c = &self.c;
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let sq = d.sqrt();
        let inv_d = 1.0 / d;
        let inv_sq = inv_d * sq; // D^(-1/2)
        let d_m15 = inv_d * inv_sq;
        let d_m25 = d_m15 * inv_d;
        let d_m35 = d_m25 * inv_d;
        let d_m45 = d_m35 * inv_d;
        // the wall's extra 1/Delta on the O(kappa) terms, and their powers
        // q = 7/2 + p and q + 1
        let w = self.wall_factor(d);
        let (q0, q1) = (c.q, c.q + 1.0);
        let (d_m35k, d_m45k) = (d_m35 * w, d_m45 * w);
        let slip = td - xd;
        let ([f_z, f_x, f_t], mz, a) = self.terms(y);
        // d f / d(Delta, Delta', X_G', Theta').
        let bx = c.cross * xd - td;
        let bt = c.cross * td - xd;
        let fz = [
            1.5 * c.xi * dd * d_m25
                + c.kz * (q1 * c.squeeze * dd * dd * inv_d - q0 * slip * slip) * d_m45k,
            -c.xi * d_m15 - 2.0 * c.kz * c.squeeze * dd * inv_d * d_m35k,
            -2.0 * c.kz * slip * d_m35k,
            2.0 * c.kz * slip * d_m35k,
        ];
        let fx = [
            0.5 * c.damp_x * xd * d_m15 + q0 * c.kx * dd * bx * d_m45k,
            -c.kx * bx * d_m35k,
            -c.damp_x * inv_sq - c.kx * dd * c.cross * d_m35k,
            c.kx * dd * d_m35k,
        ];
        let ft = [
            0.5 * c.damp_t * td * d_m15 + q0 * c.kt * dd * bt * d_m45k,
            -c.kt * bt * d_m35k,
            c.kt * dd * d_m35k,
            -c.damp_t * inv_sq - c.kt * dd * c.cross * d_m35k,
        ];
        // m_z' = q (1 - m_z)/D, a' = -(q - 1) a/D.
        let inv_mz = 1.0 / mz;
        let az = f_z * inv_mz;
        let dmz = q0 * (1.0 - mz) * inv_d;
        let da = -(q0 - 1.0) * a * inv_d;
        let q = 1.0 / (1.0 - 3.0 * a);
        let ax = ((1.0 - 2.0 * a) * f_x - a * f_t) * q;
        let at = ((1.0 - a) * f_t - 2.0 * a * f_x) * q;
        let mut jz = [0.0; 4];
        let mut jx = [0.0; 4];
        let mut jt = [0.0; 4];
        for k in 0..4 {
            jz[k] = fz[k] * inv_mz;
            jx[k] = ((1.0 - 2.0 * a) * fx[k] - a * ft[k]) * q;
            jt[k] = ((1.0 - a) * ft[k] - 2.0 * a * fx[k]) * q;
        }
        jz[0] -= az * dmz * inv_mz;
        jx[0] += (da * (-2.0 * f_x - f_t) + 3.0 * da * ax) * q;
        jt[0] += (da * (-f_t - 2.0 * f_x) + 3.0 * da * at) * q;
        let row = |j: [f64; 4]| [j[0], 0.0, 0.0, j[1], j[2], j[3]];
        [
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            row(jz),
            row(jx),
            row(jt),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form inverse agrees with M a = f for the full 3x3 matrix.
    #[test]
    fn closed_form_inverse_solves_mass_matrix_system() {
        let p = Params::new(0.3, 2.0, 0.07, 0.2).unwrap();
        let m = Asymptotic::new(p);
        let y = [0.9, 0.0, 0.0, -0.3, 1.7, 0.4];
        let acc = m.accelerations(&y);
        let f = m.forcing(&y);
        let (mz, a) = (m.m_z(y[0]), m.a(y[0]));
        assert!((mz * acc[0] - f[0]).abs() < 1e-13);
        assert!(((1.0 - a) * acc[1] + a * acc[2] - f[1]).abs() < 1e-13);
        assert!((2.0 * a * acc[1] + (1.0 - 2.0 * a) * acc[2] - f[2]).abs() < 1e-13);
    }

    /// The closed-form Jacobian agrees with central differences of the
    /// state derivative to 1e-6 relative, entry by entry, over random states
    /// and parameters (away from det M = 0), on both walls.
    #[test]
    fn jacobian_matches_central_differences_on_random_states() {
        // A small deterministic generator (xorshift), uniform in [0, 1).
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut u = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut checked = 0;
        for i in 0..400 {
            let p = Params::new(1.5 * u(), 0.1 + 3.0 * u(), 0.3 * u(), 0.05 + 0.2 * u()).unwrap();
            // both walls: the paper's and the incompressible layer
            let g = [&CYLINDER, &geometry::CYLINDER_INCOMPRESSIBLE][i % 2];
            let m = Asymptotic::on(p, g);
            let y = [
                0.3 + 2.0 * u(),
                u(),
                u(),
                4.0 * u() - 2.0,
                4.0 * u() - 2.0,
                4.0 * u() - 2.0,
            ];
            // Stay away from det M = 0, where the entries diverge.
            if m.m_z(y[0]).abs() < 0.05 || (1.0 - 3.0 * m.a(y[0])).abs() < 0.05 {
                continue;
            }
            assert!(m.has_jacobian());
            crate::model::assert_jacobian_matches_central_differences(&m, &y);
            checked += 1;
        }
        assert!(checked > 200, "{checked} states checked");
    }

    /// The default (forward-difference) Jacobian of the trait agrees with the
    /// closed form to the accuracy of forward differences (~1e-7 relative).
    #[test]
    fn default_finite_difference_jacobian_agrees_with_closed_form() {
        let p = Params::new(0.3, 2.0, 0.07, 0.2).unwrap();
        let m = Asymptotic::new(p);
        let y = [0.9, 0.0, 0.0, -0.3, 1.7, 0.4];
        let fd = crate::model::finite_difference_jacobian(|y, dy| m.derivative(y, dy), &y);
        let jac = m.jacobian(&y);
        for i in 0..6 {
            for j in 0..6 {
                assert!(
                    (jac[i][j] - fd[i][j]).abs() <= 1e-6 * jac[i][j].abs().max(1.0),
                    "J[{i}][{j}] = {} vs {}",
                    jac[i][j],
                    fd[i][j]
                );
            }
        }
    }

    /// Term by term against the paper's (tdirect) written with accelerations on
    /// both sides: substituting the computed accelerations gives zero residual.
    #[test]
    fn residual_of_tdirect_vanishes() {
        let p = Params::new(std::f64::consts::FRAC_PI_4, 1.0, 0.1, 0.1).unwrap();
        let m = Asymptotic::new(p);
        let (d, dd, xd, td) = (0.8, -0.2, 2.2, 0.3);
        let y = [d, 1.0, 2.0, dd, xd, td];
        let [ddd, xdd, tdd] = m.accelerations(&y);
        let (k, xi, eps, al) = (0.1, 1.0, 0.1, std::f64::consts::FRAC_PI_4);
        let r1 = ddd
            + xi * dd / d.powf(1.5)
            + k * xi / 4.0
                * (21.0 * dd * dd / d.powf(4.5)
                    - (td - xd).powi(2) / d.powf(3.5)
                    - 7.5 * ddd / d.powf(3.5))
            + al.cos();
        let r2 = xdd
            + 2.0 * eps * xi / 3.0 * xd / d.sqrt()
            + k * eps * xi / 6.0
                * (4.75 * dd * xd / d.powf(3.5) - dd * td / d.powf(3.5)
                    + 0.5 * (tdd - xdd) / d.powf(2.5))
            - (eps / 2.0).sqrt() * al.sin();
        let r3 = tdd
            + 4.0 * eps * xi / 3.0 * td / d.sqrt()
            + k * eps * xi / 3.0
                * (4.75 * dd * td / d.powf(3.5) - dd * xd / d.powf(3.5)
                    + 0.5 * (xdd - tdd) / d.powf(2.5));
        for r in [r1, r2, r3] {
            assert!(r.abs() < 1e-12, "residual {r}");
        }
    }

    /// The incompressible-layer model against its equations written out from
    /// the drags of docs/wall-laws.md (the mass matrix with
    /// `m_z = 1 - (21/8) kappa xi/D^(9/2)`, `b = kappa eps xi/(4 D^(7/2))`,
    /// the forcing with its coefficients `135/32`, `15/8`, `9/4`, `39/8`,
    /// `3/2`, `13/4`): substituting the accelerations leaves no residual.
    #[test]
    fn incompressible_layer_residual_vanishes() {
        let (k, xi, eps, al) = (0.05, 1.3, 0.1, 0.4);
        let p = Params::new(al, xi, k, eps).unwrap();
        let m = Asymptotic::on(p, &geometry::CYLINDER_INCOMPRESSIBLE);
        let (d, dd, xd, td) = (0.8, -0.2, 2.2, 0.3);
        let y = [d, 1.0, 2.0, dd, xd, td];
        let [ddd, xdd, tdd] = m.accelerations(&y);
        let w = td - xd;
        let b = k * eps * xi / (4.0 * d.powf(3.5));
        let mz = 1.0 - 21.0 / 8.0 * k * xi / d.powf(4.5);
        let fz = -xi * dd / d.powf(1.5)
            - k * xi * (135.0 / 32.0 * dd * dd / d.powf(5.5) - 15.0 / 8.0 * w * w / d.powf(4.5))
            - al.cos();
        let fx = -2.0 * eps * xi / 3.0 * xd / d.sqrt()
            + k * eps * xi / 3.0 * (9.0 / 4.0 * dd * td - 39.0 / 8.0 * dd * xd) / d.powf(4.5)
            + (eps / 2.0).sqrt() * al.sin();
        let ft = -4.0 * eps * xi / 3.0 * td / d.sqrt()
            + k * eps * xi * (1.5 * dd * xd - 13.0 / 4.0 * dd * td) / d.powf(4.5);
        let r = [
            mz * ddd - fz,
            (1.0 - b) * xdd + b * tdd - fx,
            2.0 * b * xdd + (1.0 - 2.0 * b) * tdd - ft,
        ];
        for r in r {
            assert!(r.abs() < 1e-12, "residual {r}");
        }
        assert!((m.m_z(d) - mz).abs() < 1e-15 && (m.a(d) - b).abs() < 1e-15);
        // and the Winkler model differs (the wall is really switched)
        let acc_w = Asymptotic::new(p).accelerations(&y);
        assert!((acc_w[0] - ddd).abs() > 1e-3);
    }

    /// On the incompressible layer the singular heights are the zeros of
    /// this model's `m_z` and `1 - 3b`, and the terminal sliding state of
    /// docs/wall-laws.md (`Delta_inf^(7/2) = 135 kappa sin^2(alpha) / (64 eps xi cos(alpha))`,
    /// `U_inf = 3 sin(alpha) sqrt(Delta_inf) / (2 xi sqrt(2 eps))`) is a
    /// fixed point of its equations; `U_c = sqrt(7 cos(alpha) / 5)`.
    #[test]
    fn incompressible_layer_closed_forms_are_its_fixed_points_and_zeros() {
        use crate::closed_form as cf;
        let g = &geometry::CYLINDER_INCOMPRESSIBLE;
        let (k, xi, eps, al) = (0.02, 0.7, 0.1, 0.3);
        let p = Params::new(al, xi, k, eps).unwrap();
        let m = Asymptotic::on(p, g);
        for h in m.singular_heights() {
            let z = match h.block {
                crate::solve::Block::Normal => m.m_z(h.height),
                crate::solve::Block::Tangential => 1.0 - 3.0 * m.a(h.height),
            };
            assert!(z.abs() < 1e-13, "{:?}: {z}", h.block);
        }
        let (u, d) = cf::steady_sliding_on(g, &p).unwrap();
        let d_doc = (135.0 * k * al.sin().powi(2) / (64.0 * eps * xi * al.cos())).powf(1.0 / 3.5);
        let u_doc = 3.0 * al.sin() * d_doc.sqrt() / (2.0 * xi * (2.0 * eps).sqrt());
        assert!((d - d_doc).abs() < 1e-14 * d && (u - u_doc).abs() < 1e-14 * u);
        let acc = m.accelerations(&[d, 0.0, 0.0, 0.0, u, 0.0]);
        assert!(acc.iter().all(|a| a.abs() < 1e-12), "{acc:?}");
        assert!((cf::u_c_on(g, al) - (7.0 * al.cos() / 5.0).sqrt()).abs() < 1e-15);
        // Delta_eq at U_c is Delta_c1: the threshold's definition
        let de = cf::delta_eq_on(g, &p, cf::u_c_on(g, al)).unwrap();
        assert!((de - cf::delta_c1_on(g, &p)).abs() < 1e-14);
        let pr = cf::Predictions::on(g, &p, 1.0);
        assert!(pr
            .entries()
            .iter()
            .any(|e| e.key == "u_inf" && e.what.ends_with("(on this wall)")));
    }

    /// A run's `large_deflection` warning on the incompressible layer uses
    /// that wall's deflection ratio `kappa max|P0_XX| / Delta` (the samples'
    /// diagnostics), not the Winkler wall's `kappa max|P0| / Delta`, which
    /// is still below 0.1 there.
    #[test]
    fn run_warnings_use_the_wall_diagnostics() {
        use crate::params::{InitialState, State};
        use crate::solve::{run, Diagnostics, Output, SolveOptions, DEFLECTION_WARN};
        let p = Params::new(std::f64::consts::FRAC_PI_4, 1.0, 2.0 * 0.1 / 15.0, 0.1).unwrap();
        let m = Asymptotic::on(p, &geometry::CYLINDER_INCOMPRESSIBLE);
        let s0 = State {
            delta: 1.0,
            x_g: 0.0,
            theta: 0.0,
            delta_dot: 0.0,
            x_g_dot: 0.0,
            theta_dot: 0.0,
        };
        let opts = SolveOptions {
            t_end: 1.2,
            output: Output::Uniform(1201),
            ..SolveOptions::default()
        };
        let r = run(&m, InitialState::new(s0).unwrap(), &opts).unwrap();
        let ratio = |d: &Diagnostics| match *d {
            Diagnostics::Asymptotic {
                deflection_ratio, ..
            } => deflection_ratio,
            _ => unreachable!(),
        };
        let first = r
            .trajectory
            .samples
            .iter()
            .find(|x| ratio(&x.diag) > DEFLECTION_WARN)
            .expect("the ratio crosses 0.1")
            .t;
        let w = r
            .trajectory
            .warnings
            .iter()
            .find(|w| w.code == "large_deflection")
            .expect("large_deflection warning");
        // the recorder looks at accepted steps: the first one past the crossing
        assert!(w.t >= first && w.t - first < 0.05, "{} vs {first}", w.t);
        let at = r
            .trajectory
            .samples
            .iter()
            .find(|x| x.t >= w.t)
            .unwrap()
            .state;
        let winkler = ratio(&crate::pressure::diagnostics(&p, &at));
        assert!(winkler < DEFLECTION_WARN, "{winkler}");
    }
}
