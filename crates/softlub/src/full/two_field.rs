//! The two-field discretisation of the local wall laws other than Winkler:
//! the pressure `P_i` and the deflection `d_i` at every interior node.
//!
//! Unknowns `z = [P_1, d_1, .., P_n, d_n, Delta, X_G, Theta, Delta', X_G', Theta', Q]`.
//! Per node two rows: the fluid-volume balance of the cell,
//! `w_i d_i' = R_i = -Delta' w_i - (G_{i+1/2} - G_{i-1/2})`, with the face
//! flux `G_f` of [`crate::full`] and the face gap
//! `H_f = Delta + s_f^2 + (d_i + d_{i+1}) / 2`, and the law row
//! `m w_i P_i' = L_i` of the [`LocalLaw`]. The boundary nodes carry the
//! rigid pressure (tiltpres) and the law's steady deflection of it. The
//! Jacobian keeps the arrowhead structure with 2 x 2 blocks: the field block
//! by colored forward differences (6 right-hand sides: every node couples
//! only to its neighbours), the rigid-body columns by forward differences
//! (6 more), the dense drag and flux rows analytically; about 13 right-hand
//! sides per Jacobian against 2 for the one-field Winkler discretisation.
//!
//! The non-local layer law ([`super::wall::layer_grid`]) has the algebraic
//! law row `w_i (d_i - kappa (P_i + (B p)_i)) = 0`, dense in the pressures:
//! its pressure derivatives are exact and constant (`Jac::law_p`), the
//! colored differences serve only the volume rows, and the system is
//! factored by [`super::law_lu`]. Its boundary nodes carry the rigid
//! pressure and the layer's deflection under the rigid pressure everywhere.

use super::block_tri::BlockTri;
use super::forces::{integrals_with, rigid_pressure, Forces, Integrals};
use super::law_lu::LawLu;
use super::thin_film::{Film, Jac, K};
use super::wall::{LocalLaw, RowInput};

/// Node-to-node oscillation of the deflection, as a fraction of the local
/// face gap, at which a full-model run on a two-field wall law stops with
/// [`crate::solve::StopReason::DeflectionFront`]. Smooth deflections stay
/// far below it (0 in the Kelvin–Voigt and poroelastic runs of
/// docs/wall-laws.md, at most 0.05 before the front on the incompressible
/// layer at N = 101). At the compliance of the paper's figures an unresolved
/// front crosses it about 0.1 after the front forms, on every grid; a weak
/// front (a small compliance) later, once the oscillation behind it has
/// grown.
pub const FRONT_RATIO: f64 = 0.1;

/// Second derivative in `s` of the rigid pressure (tiltpres).
pub(crate) fn rigid_pressure_ss(
    s: f64,
    delta: f64,
    delta_dot: f64,
    x_dot: f64,
    theta_dot: f64,
) -> f64 {
    let h = delta + s * s;
    let w = theta_dot - x_dot;
    let a = 3.0 * delta_dot + 2.0 * w * s;
    (16.0 * w * s + 4.0 * a) / (h * h * h) - 24.0 * a * s * s / (h * h * h * h)
}

/// Work space of the two-field Jacobian.
#[derive(Debug, Clone)]
pub(crate) struct TwoWork {
    f0: Vec<f64>,
    f1: Vec<f64>,
    zz: Vec<f64>,
    buf: Vec<f64>,
}

impl TwoWork {
    pub fn new(dim: usize) -> Self {
        Self {
            f0: vec![0.0; dim],
            f1: vec![0.0; dim],
            zz: vec![0.0; dim],
            buf: Vec::new(),
        }
    }
}

impl Film {
    /// The layer law's deflection per unit kappa at grid node `i` for the
    /// nodal pressures `p` (extended by the rigid pressure of `y`).
    fn layer_deflection(&self, i: usize, p: &[f64], p_ext: &[f64]) -> f64 {
        let lg = self.layer.as_ref().expect("layer law");
        p[i] + lg.apply_row(i, p_ext)
    }

    /// Nodal `P` and `d` including the boundary nodes, written to
    /// `buf = [P_0 .. P_{N-1}, d_0 .. d_{N-1}]`.
    pub(crate) fn fields2(&self, zf: &[f64], y: &[f64], buf: &mut Vec<f64>) {
        let nn = self.grid.len();
        let law = self.wall.local(self.kappa);
        let l = self.grid.half_width();
        buf.clear();
        buf.resize(2 * nn, 0.0);
        let (p, d) = buf.split_at_mut(nn);
        let mut ext = Vec::new();
        for (k, s) in [(0, -l), (nn - 1, l)] {
            let p0 = rigid_pressure(s, y[0], y[3], y[4], y[5]);
            p[k] = p0;
            d[k] = match (&self.layer, law) {
                (Some(lg), _) => self.kappa * lg.rigid_deflection(k, y, &mut ext),
                (None, Some(law)) => {
                    law.static_deflection(p0, rigid_pressure_ss(s, y[0], y[3], y[4], y[5]))
                }
                (None, None) => unreachable!("two-field law"),
            };
        }
        for i in 1..nn - 1 {
            p[i] = zf[2 * (i - 1)];
            d[i] = zf[2 * (i - 1) + 1];
        }
    }

    /// Set the deflections of the field unknowns `zf` to the law's steady
    /// response to their pressures (the layer law: exactly its law rows).
    pub(crate) fn static_deflections(&self, zf: &mut [f64], y: &[f64]) {
        let nn = self.grid.len();
        let g = &self.grid;
        let mut buf = Vec::new();
        self.fields2(zf, y, &mut buf);
        let pp = &buf[..nn];
        let mut p_ext = Vec::new();
        if let Some(lg) = &self.layer {
            lg.extended(pp, y, &mut p_ext);
        }
        for i in 1..nn - 1 {
            zf[2 * (i - 1) + 1] = match self.wall.local(self.kappa) {
                Some(law) => {
                    let p_ss =
                        ((pp[i + 1] - pp[i]) / g.d[i] - (pp[i] - pp[i - 1]) / g.d[i - 1]) / g.w[i];
                    law.static_deflection(pp[i], p_ss)
                }
                None => self.kappa * self.layer_deflection(i, pp, &p_ext),
            };
        }
    }

    /// Where the nodal deflection has a front the grid does not resolve:
    /// the node `s_i` with the largest node-to-node oscillation
    /// `e_i = d_i - (d_(i-1) + d_(i+1)) / 2` relative to the smaller
    /// adjacent face gap, if that ratio exceeds [`FRONT_RATIO`] and `e`
    /// alternates in sign at `i - 1`, `i`, `i + 1` (a smooth deflection has
    /// `e = O(1 / N^2)` without alternation). The face gaps, which the
    /// fluxes and forces use, do not see such a mode; the nodal gaps do.
    pub(crate) fn deflection_front(&self, z: &[f64], pbuf: &mut Vec<f64>) -> Option<f64> {
        let n = self.n();
        let nn = self.grid.len();
        let y = &z[n..n + 6];
        self.fields2(&z[..n], y, pbuf);
        let d = &pbuf[nn..];
        let e = |i: usize| d[i] - 0.5 * (d[i - 1] + d[i + 1]);
        let mut worst: Option<(f64, f64)> = None;
        for i in 2..nn - 2 {
            let (em, ei, ep) = (e(i - 1), e(i), e(i + 1));
            if !(ei * em < 0.0 && ei * ep < 0.0) {
                continue;
            }
            let hf = self
                .face_gap2(i - 1, d, y[0])
                .min(self.face_gap2(i, d, y[0]));
            let ratio = ei.abs() / hf;
            if ratio > FRONT_RATIO && worst.is_none_or(|(r, _)| ratio > r) {
                worst = Some((ratio, self.grid.s[i]));
            }
        }
        worst.map(|(_, s)| s)
    }

    /// Face gap `H_f` from nodal deflections.
    #[inline]
    fn face_gap2(&self, f: usize, d: &[f64], delta: f64) -> f64 {
        let sf = self.grid.sf[f];
        delta + sf * sf + 0.5 * (d[f] + d[f + 1])
    }

    /// The field rows (`2 n` entries) and the boundary fluxes `(G_{1/2}, G_{N-3/2})`
    /// for nodal fields `p`, `d`. `None` if a face gap is not positive.
    fn field_rows(&self, p: &[f64], d: &[f64], y: &[f64], out: &mut [f64]) -> Option<(f64, f64)> {
        let g = &self.grid;
        let nn = g.len();
        let law = self.wall.local(self.kappa);
        let mut p_ext = Vec::new();
        if let Some(lg) = &self.layer {
            lg.extended(p, y, &mut p_ext);
        }
        let (delta, dd, xd) = (y[0], y[3], y[4]);
        let w = y[5] - y[4];
        let flux = |f: usize| -> Option<f64> {
            let hf = self.face_gap2(f, d, delta);
            if !(hf > 0.0) {
                return None;
            }
            Some(-hf * hf * hf * (p[f + 1] - p[f]) / (12.0 * g.d[f]) + 0.5 * w * hf)
        };
        let mut prev = flux(0)?;
        let first = prev;
        for i in 1..nn - 1 {
            let cur = flux(i)?;
            let r = -dd * g.w[i] - (cur - prev);
            out[2 * (i - 1) + 1] = r;
            let x = RowInput {
                w: g.w[i],
                p: p[i],
                d: d[i],
                w_ps: 0.5 * (p[i + 1] - p[i - 1]),
                w_ds: 0.5 * (d[i + 1] - d[i - 1]),
                w_pss: (p[i + 1] - p[i]) / g.d[i] - (p[i] - p[i - 1]) / g.d[i - 1],
                r,
                x_dot: xd,
            };
            out[2 * (i - 1)] = match law {
                Some(law) => law.row(&x),
                None => g.w[i] * (d[i] - self.kappa * self.layer_deflection(i, p, &p_ext)),
            };
            prev = cur;
        }
        Some((first, prev))
    }

    /// The drag integrals for nodal fields `p`, `d`.
    fn integrals2(&self, p: &[f64], d: &[f64], y: &[f64]) -> Option<Integrals> {
        integrals_with(&self.grid, p, y, |f| self.face_gap2(f, d, y[0]))
    }

    /// Right-hand side `F(z)` of the two-field system.
    pub(crate) fn rhs2(&self, z: &[f64], f: &mut [f64], buf: &mut Vec<f64>) -> bool {
        let n = self.n();
        let nn = self.grid.len();
        let y = &z[n..n + 6];
        self.fields2(&z[..n], y, buf);
        let (p, d) = buf.split_at(nn);
        let Some((g0, g1)) = self.field_rows(p, d, y, &mut f[..n]) else {
            return false;
        };
        let Some(ints) = self.integrals2(p, d, y) else {
            return false;
        };
        let a = self.accelerations(&ints);
        f[n..n + 3].copy_from_slice(&y[3..6]);
        f[n + 3..n + 6].copy_from_slice(&a);
        f[n + 6] = g0 - g1;
        f.iter().all(|v| v.is_finite())
    }

    /// Mass diagonal of the two-field system.
    pub(crate) fn mass2(&self) -> Vec<f64> {
        let nb = self.grid.len() - 2;
        let m = self.wall.local(self.kappa).map_or(0.0, |l| l.mass());
        let mut out = vec![1.0; 2 * nb + K];
        for i in 0..nb {
            let w = self.grid.w[i + 1];
            out[2 * i] = m * w;
            out[2 * i + 1] = w;
        }
        out
    }

    /// Forces of the two-field state `z`.
    pub(crate) fn forces2(&self, z: &[f64]) -> Option<Forces> {
        let n = self.n();
        let nn = self.grid.len();
        let y = &z[n..n + 6];
        let mut buf = Vec::new();
        self.fields2(&z[..n], y, &mut buf);
        let (p, d) = buf.split_at(nn);
        self.integrals2(p, d, y)
            .map(|i| Forces::from_integrals(&i, self.epsilon))
    }

    /// Colored forward differences of the field rows with respect to the
    /// field unknowns: the 2 x 2 blocks `lo`, `di`, `up` of `jac`.
    /// `f0` holds the rows at `z`; `steady` keeps only the field rows.
    fn field_block_fd(&self, z: &[f64], f0: &[f64], jac: &mut Jac, w: &mut TwoWork) -> bool {
        let nb = self.grid.len() - 2;
        let n = 2 * nb;
        let m = z.len();
        // the layer's law rows are dense in P: exact, not by colored differences
        let r0 = usize::from(self.layer.is_some());
        if let Some(lg) = &self.layer {
            let g = &self.grid;
            for i in 0..nb {
                let q = 4 * i;
                for blk in [&mut jac.lo, &mut jac.di, &mut jac.up] {
                    blk[q] = 0.0;
                    blk[q + 1] = 0.0;
                }
                jac.di[q + 1] = g.w[i + 1];
                let wk = g.w[i + 1] * self.kappa;
                for j in 0..nb {
                    let e = lg.grid_entry(i + 1, j + 1) + if i == j { 1.0 } else { 0.0 };
                    jac.law_p[i * nb + j] = -wk * e;
                }
            }
        }
        for color in 0..3 {
            for comp in 0..2 {
                w.zz[..m].copy_from_slice(z);
                for j in (color..nb).step_by(3) {
                    let v = z[2 * j + comp];
                    w.zz[2 * j + comp] = v + 1e-7 * (1.0 + v.abs());
                }
                if !self.rhs2(&w.zz[..m], &mut w.f1[..m], &mut w.buf) {
                    return false;
                }
                for j in (color..nb).step_by(3) {
                    let e = w.zz[2 * j + comp] - z[2 * j + comp];
                    for i in j.saturating_sub(1)..(j + 2).min(nb) {
                        for r in r0..2 {
                            let v = (w.f1[2 * i + r] - f0[2 * i + r]) / e;
                            let q = 4 * i + 2 * r + comp;
                            if i + 1 == j {
                                jac.up[q] = v;
                            } else if i == j {
                                jac.di[q] = v;
                            } else {
                                jac.lo[q] = v;
                            }
                        }
                    }
                }
            }
        }
        let _ = n;
        true
    }

    /// Jacobian of the two-field system (see the module documentation).
    pub(crate) fn jacobian2(&self, z: &[f64], jac: &mut Jac, w: &mut TwoWork) -> bool {
        let nb = self.grid.len() - 2;
        let n = 2 * nb;
        let m = n + K;
        let mut f0 = std::mem::take(&mut w.f0);
        let ok = self.rhs2(z, &mut f0[..m], &mut w.buf) && self.field_block_fd(z, &f0, jac, w);
        if !ok {
            w.f0 = f0;
            return false;
        }
        // rigid-body columns by forward differences
        for col in 0..6 {
            w.zz[..m].copy_from_slice(z);
            let v = z[n + col];
            let e = 1e-7 * (1.0 + v.abs());
            w.zz[n + col] = v + e;
            let e = w.zz[n + col] - v;
            if !self.rhs2(&w.zz[..m], &mut w.f1[..m], &mut w.buf) {
                w.f0 = f0;
                return false;
            }
            for i in 0..n {
                jac.b[col * n + i] = (w.f1[i] - f0[i]) / e;
            }
            for r in 0..K {
                jac.d[r * K + col] = if r < 3 {
                    if col == r + 3 {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    (w.f1[n + r] - f0[n + r]) / e
                };
            }
        }
        for i in 0..n {
            jac.b[6 * n + i] = 0.0;
        }
        for r in 0..K {
            jac.d[r * K + 6] = 0.0;
        }
        w.f0 = f0;
        self.border_rows2(z, jac, &mut w.buf);
        true
    }

    /// The dense rows (accelerations and `Q'`) with respect to the field
    /// unknowns, analytically.
    fn border_rows2(&self, z: &[f64], jac: &mut Jac, buf: &mut Vec<f64>) {
        let g = &self.grid;
        let nn = g.len();
        let n = 2 * (nn - 2);
        let y = &z[n..n + 6];
        self.fields2(&z[..n], y, buf);
        let (p, d) = buf.split_at(nn);
        let delta = y[0];
        let w = y[5] - y[4];
        let v = y[4] + y[5];
        // gradients of int P, int s P, int U_Z with respect to (P_i, d_i)
        let mut gp = vec![0.0; n];
        let mut gsp = vec![0.0; n];
        let mut guz = vec![0.0; n];
        for i in 1..nn - 1 {
            gp[2 * (i - 1)] = g.w[i];
            gsp[2 * (i - 1)] = g.w[i] * g.s[i];
        }
        for f in 0..nn - 1 {
            let hf = self.face_gap2(f, d, delta);
            let dp = p[f + 1] - p[f];
            let dh = 0.5 * (0.5 * dp - v * g.d[f] / (hf * hf));
            if f >= 1 {
                guz[2 * (f - 1)] -= 0.5 * hf;
                guz[2 * (f - 1) + 1] += dh;
            }
            if f + 1 < nn - 1 {
                guz[2 * f] += 0.5 * hf;
                guz[2 * f + 1] += dh;
            }
        }
        let s2e = (2.0 * self.epsilon).sqrt();
        let se2 = (self.epsilon / 2.0).sqrt();
        let pi = std::f64::consts::PI;
        let cz = 2.0 * self.xi / (3.0 * pi);
        let cx = s2e * self.xi / (3.0 * pi);
        let ct = 2.0 * s2e * self.xi / (3.0 * pi);
        jac.c.iter_mut().for_each(|x| *x = 0.0);
        for j in 0..n {
            jac.c[3 * n + j] = cz * gp[j];
            jac.c[4 * n + j] = cx * (-s2e * gsp[j] - se2 * guz[j]);
            jac.c[5 * n + j] = ct * (-se2 * guz[j]);
        }
        // Q' = G_{1/2} - G_{N-3/2}
        let dg = |f: usize| -> (f64, f64, f64) {
            let hf = self.face_gap2(f, d, delta);
            let dp = p[f + 1] - p[f];
            let h3 = hf * hf * hf / (12.0 * g.d[f]);
            let gh = -0.25 * hf * hf * dp / g.d[f] + 0.5 * w;
            (h3, -h3, 0.5 * gh) // d/dp_a, d/dp_b, d/dd (either node)
        };
        let (_, b0, h0) = dg(0);
        let (a1, _, h1) = dg(nn - 2);
        jac.c[6 * n] += b0;
        jac.c[6 * n + 1] += h0;
        jac.c[6 * n + n - 2] -= a1;
        jac.c[6 * n + n - 1] -= h1;
    }

    /// Newton's method on the field rows at fixed rigid-body state
    /// (`zf`: the `2 n` field unknowns, initial guess and solution). With
    /// `only_algebraic`, only the pressures of algebraic law rows are
    /// solved for (consistent initial values of the DAE; the deflections are
    /// kept). Returns the iterations, or `None` if Newton failed.
    pub(crate) fn newton_fields(
        &self,
        y: &[f64],
        zf: &mut [f64],
        only_algebraic: bool,
    ) -> Option<usize> {
        let nb = self.grid.len() - 2;
        let n = 2 * nb;
        let m = n + K;
        let mut z = vec![0.0; m];
        z[..n].copy_from_slice(zf);
        z[n..n + 6].copy_from_slice(&y[..6]);
        let mut jac = self.jac_zeros();
        let mut work = TwoWork::new(m);
        let mut f0 = vec![0.0; m];
        let mut bt = BlockTri::new(nb);
        let mut dense = self.layer.as_ref().map(|_| LawLu::new(nb, 0));
        let mut mass = vec![0.0; n];
        if only_algebraic {
            // freeze the deflections: an identity row for every d_i
            for i in 0..nb {
                mass[2 * i + 1] = 1.0;
            }
        }
        let scale: f64 = 1.0 + y[3].abs() + (y[4] - y[5]).abs();
        let mut buf = Vec::new();
        for it in 0..60 {
            if !self.rhs2(&z, &mut f0, &mut buf)
                || !self.field_block_fd(&z, &f0, &mut jac, &mut work)
            {
                return None;
            }
            let mut dz: Vec<f64> = f0[..n].to_vec();
            if only_algebraic {
                // rows of d: d_i' = 0 (identity), columns of d dropped
                for i in 0..nb {
                    dz[2 * i + 1] = 0.0;
                    for blk in [&mut jac.lo, &mut jac.di, &mut jac.up] {
                        let q = 4 * i;
                        blk[q + 1] = 0.0;
                        blk[q + 2] = 0.0;
                        blk[q + 3] = 0.0;
                    }
                }
            }
            // (mass - J) dz = F with shift 1 on the frozen rows only: dz = -J^-1 F
            if let Some(lu) = dense.as_mut() {
                if only_algebraic || !lu.factor(&jac, &mass, 1.0) {
                    return None;
                }
                lu.solve(&mut dz);
            } else {
                if !bt.factor(&jac.lo, &jac.di, &jac.up, &mass, 1.0) {
                    return None;
                }
                bt.solve(&mut dz);
            }
            let step = dz.iter().map(|v| v.abs()).fold(0.0, f64::max);
            let zmax = z[..n].iter().map(|v| v.abs()).fold(0.0, f64::max);
            let mut lam = 1.0;
            let mut zt = z.clone();
            loop {
                for k in 0..n {
                    zt[k] = z[k] + lam * dz[k];
                }
                if self.rhs2(&zt, &mut work.f1[..m], &mut buf) {
                    z.copy_from_slice(&zt);
                    break;
                }
                lam *= 0.5;
                if lam < 1e-4 {
                    return None;
                }
            }
            if lam == 1.0 && step <= 1e-13 * (scale + zmax) {
                zf.copy_from_slice(&z[..n]);
                return Some(it + 1);
            }
        }
        None
    }
}
