//! The discretised thin-film equation (eqgen3) in the frame moving with the
//! cylinder, coupled to the three rigid-body equations.
//!
//! Unknowns `z = [P_1 .. P_{N-2}, Delta, X_G, Theta, Delta', X_G', Theta', Q]`:
//! the interior nodal pressures, the rigid-body state, and `Q`, the fluid
//! volume that has entered the domain through `s = +-L` (it makes the mass
//! balance checkable to solver tolerance).
//!
//! In the moving frame the thin-film equation is the conservation law
//! `dH/dT|_s + dG/ds = 0` with `H = Delta + s^2 + kappa P` and
//! `G = q - X_G' H = -H^3 P_s / 12 + (Theta' - X_G') H / 2`, which is
//! `kappa P_T = kappa X_G' P_s - Delta' + 2 s X_G' - dq/ds` of the physics
//! notes, §4. Finite volumes around each node:
//! `kappa w_i dP_i/dT = -Delta' w_i - (G_{i+1/2} - G_{i-1/2})`, with the face
//! flux `G_f = -H_f^3 (P_{i+1} - P_i) / (12 d_f) + (Theta' - X_G') H_f / 2`
//! and `H_f = Delta + s_f^2 + kappa (P_i + P_{i+1}) / 2`. The sum of the cell
//! masses changes only by the two boundary fluxes, exactly. The boundary
//! values `P(+-L)` are the rigid quasi-static pressure (tiltpres) of the
//! current velocities (its odd part decays only like `s^-3`, so `P = 0` would
//! not do).
//!
//! The system is `M z' = F(z)` with `M = diag(kappa w_i, 1, ..., 1)`; no
//! acceleration appears in `F`, so for `kappa > 0` it is an ODE, and for
//! `kappa = 0` an index-1 DAE (the rigid model on the grid).

use std::f64::consts::PI;
use std::sync::Arc;

use super::forces::{
    integral_gradients, integrals, rigid_pressure, tails, Forces, IntegralSums, Integrals,
};
use super::grid::Grid;
use super::two_field::TwoWork;
use super::wall::layer_grid::LayerGrid;
use super::wall::WallLaw;
use crate::params::Params;

/// Size of the dense border: 6 rigid-body unknowns and `Q`.
pub(crate) const K: usize = 7;

/// The discretised problem (immutable).
#[derive(Debug, Clone)]
pub(crate) struct Film {
    pub grid: Grid,
    pub kappa: f64,
    pub xi: f64,
    pub epsilon: f64,
    pub alpha: f64,
    /// The wall law; Winkler keeps the one-field discretisation of this
    /// module, the others use [`super::two_field`].
    pub wall: WallLaw,
    /// The influence matrix of the non-local layer law (built once per film).
    pub layer: Option<Arc<LayerGrid>>,
}

/// A Jacobian with arrowhead structure: tridiagonal pressure block
/// (`lo`, `di`, `up`), dense border columns `b` (`n x K`, column-major),
/// dense border rows `c` (`K x n`, row-major) and corner `d` (`K x K`, row-major).
///
/// With two fields per node (`bs = 2`) the pressure block is block
/// tridiagonal: `lo`, `di`, `up` hold row-major 2 x 2 blocks, 4 entries per node.
/// The non-local layer law adds `law_p` (`nodes x nodes`, row-major): the
/// derivatives of its law rows with respect to every nodal pressure (the
/// blocks then hold no pressure derivative of a law row).
#[derive(Debug, Clone)]
pub(crate) struct Jac {
    pub bs: usize,
    pub law_p: Vec<f64>,
    pub lo: Vec<f64>,
    pub di: Vec<f64>,
    pub up: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    pub d: Vec<f64>,
}

impl Jac {
    #[cfg(test)]
    pub fn zeros(n: usize) -> Self {
        Self::zeros_blocks(n, 1)
    }
    /// Zeros for `nodes` nodes of `bs` fields each.
    pub fn zeros_blocks(nodes: usize, bs: usize) -> Self {
        let n = nodes * bs;
        let nb = nodes * bs * bs;
        Self {
            bs,
            law_p: Vec::new(),
            lo: vec![0.0; nb],
            di: vec![0.0; nb],
            up: vec![0.0; nb],
            b: vec![0.0; n * K],
            c: vec![0.0; K * n],
            d: vec![0.0; K * K],
        }
    }
    /// Dense copy (tests only).
    #[cfg(test)]
    pub fn dense(&self) -> Vec<Vec<f64>> {
        let bs = self.bs;
        let n = self.di.len() / bs;
        let nodes = n / bs;
        let m = n + K;
        let mut a = vec![vec![0.0; m]; m];
        for node in 0..nodes {
            for r in 0..bs {
                for c in 0..bs {
                    let q = node * bs * bs + r * bs + c;
                    let (row, col) = (node * bs + r, node * bs + c);
                    a[row][col] = self.di[q];
                    if node > 0 {
                        a[row][col - bs] = self.lo[q];
                    }
                    if node + 1 < nodes {
                        a[row][col + bs] = self.up[q];
                    }
                }
            }
        }
        for (q, v) in self.law_p.iter().enumerate() {
            let (i, j) = (q / nodes, q % nodes);
            a[2 * i][2 * j] += v;
        }
        for i in 0..n {
            for k in 0..K {
                a[i][n + k] = self.b[k * n + i];
                a[n + k][i] = self.c[k * n + i];
            }
        }
        for r in 0..K {
            for k in 0..K {
                a[n + r][n + k] = self.d[r * K + k];
            }
        }
        a
    }
}

impl Film {
    pub fn new(grid: Grid, params: &Params) -> Self {
        Self::with_wall(grid, params, WallLaw::Winkler)
    }

    /// The film on a wall with law `wall` (at `kappa = 0` every law is the
    /// rigid wall, discretised with the one-field Winkler scheme).
    pub fn with_wall(grid: Grid, params: &Params, wall: WallLaw) -> Self {
        let wall = if params.kappa() == 0.0 {
            WallLaw::Winkler
        } else {
            wall
        };
        let layer = match wall {
            WallLaw::Layer { thickness, poisson } => {
                Some(Arc::new(LayerGrid::new(&grid, thickness, poisson)))
            }
            _ => None,
        };
        Self {
            grid,
            kappa: params.kappa(),
            xi: params.xi(),
            epsilon: params.epsilon(),
            alpha: params.alpha(),
            wall,
            layer,
        }
    }

    /// Nodal fields of the discretisation (1 or 2).
    pub fn fields(&self) -> usize {
        self.wall.fields()
    }

    /// Number of field unknowns: `fields * (N - 2)`.
    pub fn n(&self) -> usize {
        self.fields() * (self.grid.len() - 2)
    }

    /// An empty Jacobian of the right block structure.
    pub fn jac_zeros(&self) -> Jac {
        let nodes = self.grid.len() - 2;
        let mut jac = Jac::zeros_blocks(nodes, self.fields());
        if self.layer.is_some() {
            jac.law_p = vec![0.0; nodes * nodes];
        }
        jac
    }

    /// Nodal pressure and gap `H` at every grid node (boundary included) of
    /// the state `z`, for any wall law.
    pub fn profiles(&self, z: &[f64], p: &mut Vec<f64>, h: &mut Vec<f64>) {
        let n = self.n();
        let y = &z[n..n + 6];
        let nn = self.grid.len();
        if self.fields() == 2 {
            let mut buf = Vec::new();
            self.fields2(&z[..n], y, &mut buf);
            p.clear();
            p.extend_from_slice(&buf[..nn]);
            h.clear();
            h.extend((0..nn).map(|i| y[0] + self.grid.s[i] * self.grid.s[i] + buf[nn + i]));
        } else {
            self.full_pressure(&z[..n], y, p);
            h.clear();
            h.extend(
                self.grid
                    .s
                    .iter()
                    .zip(p.iter())
                    .map(|(s, p)| y[0] + s * s + self.kappa * p),
            );
        }
    }

    /// Minimum gap `min_s H` and largest wall deflection `max_s |d|` of the state `z`.
    pub fn gap_and_deflection(&self, z: &[f64], pbuf: &mut Vec<f64>) -> (f64, f64) {
        let n = self.n();
        let y = &z[n..n + 6];
        if self.fields() == 2 {
            let nn = self.grid.len();
            self.fields2(&z[..n], y, pbuf);
            let d = &pbuf[nn..];
            let g = (0..nn)
                .map(|i| y[0] + self.grid.s[i] * self.grid.s[i] + d[i])
                .fold(f64::INFINITY, f64::min);
            (g, d.iter().map(|v| v.abs()).fold(0.0, f64::max))
        } else {
            self.full_pressure(&z[..n], y, pbuf);
            let pmax = pbuf.iter().map(|v| v.abs()).fold(0.0, f64::max);
            (self.min_gap(pbuf, y[0]), self.kappa * pmax)
        }
    }

    /// Length of `z`.
    pub fn dim(&self) -> usize {
        self.n() + K
    }

    /// Diagonal of the mass matrix.
    pub fn mass(&self) -> Vec<f64> {
        if self.fields() == 2 {
            return self.mass2();
        }
        let n = self.n();
        let mut m = vec![1.0; n + K];
        for i in 0..n {
            m[i] = self.kappa * self.grid.w[i + 1];
        }
        m
    }

    /// Nodal pressure including the boundary values (tiltpres at `+-L`).
    pub fn full_pressure(&self, p_int: &[f64], y: &[f64], out: &mut Vec<f64>) {
        let n = self.n();
        out.clear();
        let l = self.grid.half_width();
        out.push(rigid_pressure(-l, y[0], y[3], y[4], y[5]));
        out.extend_from_slice(&p_int[..n]);
        out.push(rigid_pressure(l, y[0], y[3], y[4], y[5]));
    }

    /// Face flux `G_f` and its derivatives with respect to the left and right
    /// nodal pressures. `None` if `H_f <= 0`.
    #[inline]
    fn flux(&self, f: usize, pa: f64, pb: f64, delta: f64, w: f64) -> Option<(f64, f64, f64)> {
        let k = self.kappa;
        let r12d = self.grid.r12d[f];
        let hf = delta + self.grid.sf2[f] + 0.5 * k * (pa + pb);
        if !(hf > 0.0) {
            return None;
        }
        let h3 = hf * hf * hf;
        let dp = pb - pa;
        let g = -h3 * dp * r12d + 0.5 * w * hf;
        let common = -1.5 * k * hf * hf * dp * r12d + 0.25 * w * k;
        Some((g, common + h3 * r12d, common - h3 * r12d))
    }

    /// The face flux `G_f` alone (the first component of [`Self::flux`]),
    /// with `H_f`; the caller checks `H_f > 0`.
    #[inline]
    fn flux_value(&self, f: usize, pa: f64, pb: f64, delta: f64, w: f64) -> (f64, f64) {
        let hf = delta + self.grid.sf2[f] + 0.5 * self.kappa * (pa + pb);
        let h3 = hf * hf * hf;
        (-h3 * (pb - pa) * self.grid.r12d[f] + 0.5 * w * hf, hf)
    }

    /// Finite-volume residuals `R_i` (right-hand side of the pressure rows) for
    /// the full nodal pressure `p` and state `y`, and their tridiagonal
    /// derivatives `tri = (lo, di, up)` with respect to the interior
    /// pressures. Returns the two boundary face fluxes `(G_{1/2}, G_{N-3/2})`
    /// and their derivatives with respect to the adjacent interior pressures,
    /// or `None` if `H <= 0`.
    pub fn residual(
        &self,
        p: &[f64],
        y: &[f64],
        r: &mut [f64],
        tri: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Option<[f64; 4]> {
        let nn = self.grid.len();
        let (delta, dd) = (y[0], y[3]);
        let w = y[5] - y[4];
        let (lo, di, up) = tri;
        let mut prev = self.flux(0, p[0], p[1], delta, w)?;
        let first = prev;
        for i in 1..nn - 1 {
            let cur = self.flux(i, p[i], p[i + 1], delta, w)?;
            r[i - 1] = -dd * self.grid.w[i] - (cur.0 - prev.0);
            lo[i - 1] = prev.1;
            di[i - 1] = -cur.1 + prev.2;
            up[i - 1] = -cur.2;
            prev = cur;
        }
        Some([first.0, prev.0, first.2, prev.1])
    }

    /// [`Self::residual`] without the derivatives (one flux value per face,
    /// the gap checked once for all faces) and, in the same pass, the drag
    /// integrals of [`integrals`] (the same sums in the same order): the
    /// right-hand-side path.
    fn residual_and_integrals(
        &self,
        p: &[f64],
        y: &[f64],
        r: &mut [f64],
    ) -> Option<([f64; 4], Integrals)> {
        let g = &self.grid;
        let nn = g.len();
        let (delta, dd) = (y[0], y[3]);
        let w = y[5] - y[4];
        let (p, wts, r) = (&p[..nn], &g.w[..nn], &mut r[..nn - 2]);
        let mut ints = IntegralSums::new(g, y);
        ints.node(g, 0, p[0]);
        let (mut prev, h0) = self.flux_value(0, p[0], p[1], delta, w);
        ints.face(g, 0, p[1] - p[0], h0);
        let mut ok = h0 > 0.0;
        for i in 1..nn - 1 {
            let (cur, hf) = self.flux_value(i, p[i], p[i + 1], delta, w);
            ok &= hf > 0.0;
            r[i - 1] = -dd * wts[i] - (cur - prev);
            ints.node(g, i, p[i]);
            ints.face(g, i, p[i + 1] - p[i], hf);
            prev = cur;
        }
        ints.node(g, nn - 1, p[nn - 1]);
        if !ok {
            return None;
        }
        // the boundary faces again, with their derivatives
        let first = self.flux(0, p[0], p[1], delta, w)?;
        let last = self.flux(nn - 2, p[nn - 2], p[nn - 1], delta, w)?;
        Some(([first.0, last.0, first.2, last.1], ints.finish()))
    }

    /// Accelerations `[Delta'', X_G'', Theta'']` from the drag integrals
    /// (Newton–Euler, docs/theory.md Eq. 10.5).
    pub fn accelerations(&self, i: &Integrals) -> [f64; 3] {
        let f = Forces::from_integrals(i, self.epsilon);
        let s2e = (2.0 * self.epsilon).sqrt();
        [
            2.0 * self.xi / (3.0 * PI) * f.d_perp - self.alpha.cos(),
            s2e * self.xi / (3.0 * PI) * (f.d_p_par + f.d_sigma_par)
                + (self.epsilon / 2.0).sqrt() * self.alpha.sin(),
            2.0 * s2e * self.xi / (3.0 * PI) * f.d_sigma_par,
        ]
    }

    /// Right-hand side `F(z)`; `false` if the gap is not positive or a value
    /// is not finite (the step is then rejected).
    pub fn rhs(&self, z: &[f64], f: &mut [f64], pbuf: &mut Vec<f64>) -> bool {
        if self.fields() == 2 {
            return self.rhs2(z, f, pbuf);
        }
        let n = self.n();
        let y = &z[n..n + 6];
        self.full_pressure(&z[..n], y, pbuf);
        let Some((gb, ints)) = self.residual_and_integrals(pbuf, y, &mut f[..n]) else {
            return false;
        };
        self.border_rhs(y, &ints, &gb, f)
    }

    /// The border rows of `F` (kinematics, accelerations, `Q' = G_{1/2} -
    /// G_{N-3/2}`) from the integrals and the boundary fluxes `gb` of
    /// [`Self::residual`], the pressure rows already in `f`; `false` if a
    /// value of `f` is not finite.
    fn border_rhs(&self, y: &[f64], ints: &Integrals, gb: &[f64; 4], f: &mut [f64]) -> bool {
        let n = self.n();
        let a = self.accelerations(ints);
        f[n] = y[3];
        f[n + 1] = y[4];
        f[n + 2] = y[5];
        f[n + 3] = a[0];
        f[n + 4] = a[1];
        f[n + 5] = a[2];
        f[n + 6] = gb[0] - gb[1];
        f.iter().all(|v| v.is_finite())
    }

    /// [`Self::jacobian`] and the right-hand side `F(z)` of [`Self::rhs`]
    /// together (one-field: the pressure rows come from the Jacobian's
    /// residual pass, the same numbers). `false` if either failed.
    pub fn jacobian_and_rhs(
        &self,
        z: &[f64],
        jac: &mut Jac,
        work: &mut JacWork,
        f: &mut [f64],
        pbuf: &mut Vec<f64>,
    ) -> bool {
        if work.two.is_some() {
            return self.rhs(z, f, pbuf) && self.jacobian(z, jac, work);
        }
        if !self.jacobian(z, jac, work) {
            return false;
        }
        let n = self.n();
        let y = &z[n..n + 6];
        let Some(ints) = integrals(&self.grid, &work.p, self.kappa, y) else {
            return false;
        };
        f[..n].copy_from_slice(&work.f1[..n]);
        self.border_rhs(y, &ints, &work.gb, f)
    }

    /// Jacobian of `F` at `z`, analytic (the O(1) far-field tails by central
    /// differences). `false` if an evaluation failed. Costs about two
    /// right-hand sides.
    pub fn jacobian(&self, z: &[f64], jac: &mut Jac, work: &mut JacWork) -> bool {
        if let Some(two) = work.two.as_mut() {
            return self.jacobian2(z, jac, two);
        }
        let n = self.n();
        let y = &z[n..n + 6];
        self.full_pressure(&z[..n], y, &mut work.p);
        let Some(gb) = self.residual(
            &work.p,
            y,
            &mut work.f1[..n],
            (&mut jac.lo, &mut jac.di, &mut jac.up),
        ) else {
            return false;
        };
        work.gb = gb;
        // dense rows: accelerations and Q
        integral_gradients(
            &self.grid,
            &work.p,
            self.kappa,
            y,
            &mut work.gp,
            &mut work.gsp,
            &mut work.guz,
        );
        let s2e = (2.0 * self.epsilon).sqrt();
        let se2 = (self.epsilon / 2.0).sqrt();
        let cz = 2.0 * self.xi / (3.0 * PI);
        let cx = s2e * self.xi / (3.0 * PI);
        let ct = 2.0 * s2e * self.xi / (3.0 * PI);
        jac.c.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..n {
            jac.c[3 * n + j] = cz * work.gp[j];
            jac.c[4 * n + j] = cx * (-s2e * work.gsp[j] - se2 * work.guz[j]);
            jac.c[5 * n + j] = ct * (-se2 * work.guz[j]);
        }
        jac.c[6 * n] = gb[2];
        jac.c[6 * n + n - 1] = -gb[3];
        self.state_columns(&work.p, y, jac, &mut work.prim_b);
        for i in 0..n {
            jac.b[6 * n + i] = 0.0;
        }
        for r in 0..K {
            jac.d[r * K + 6] = 0.0;
        }
        true
    }

    /// The 6 rigid-body columns of the Jacobian (`b` and `d`), analytic: the
    /// pressure rows depend on `Delta` (through `H`), `Delta'`, and
    /// `W = Theta' - X_G'`; the boundary pressures (tiltpres) on `Delta`,
    /// `Delta'`, `W`; the drag integrals also on `V = X_G' + Theta'`.
    fn state_columns(&self, p: &[f64], y: &[f64], jac: &mut Jac, prim_b: &mut Vec<[f64; 4]>) {
        let n = self.n();
        let nn = n + 2;
        let g = &self.grid;
        let k = self.kappa;
        let (delta, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let w = td - xd;
        let v = xd + td;
        // primitive directions: 0 = Delta, 1 = Delta', 2 = W, 3 = V
        let l = g.half_width();
        let bnd = |s: f64| -> [f64; 4] {
            let h = delta + s * s;
            let pb = -(3.0 * dd + 2.0 * w * s) / (h * h);
            [-2.0 * pb / h, -3.0 / (h * h), -2.0 * s / (h * h), 0.0]
        };
        let (b0, b1) = (bnd(-l), bnd(l));
        // face quantities
        let face = |f: usize| {
            let r12d = g.r12d[f]; // 1 / (12 d)
            let (pa, pb) = (p[f], p[f + 1]);
            let hf = delta + g.sf2[f] + 0.5 * k * (pa + pb);
            let dp = pb - pa;
            let h2dp = hf * hf * dp * r12d;
            let gd = -3.0 * h2dp + 0.5 * w; // dG/dDelta
            let gw = 0.5 * hf; // dG/dW
            let common = -1.5 * k * h2dp + 0.25 * w * k;
            let h3 = hf * hf * hf * r12d;
            (hf, dp, gd, gw, common + h3, common - h3)
        };
        // residual rows
        prim_b.clear();
        prim_b.resize(n, [0.0; 4]);
        let mut prev = face(0);
        let first = prev;
        let mut uz_d = 0.0; // d uz / d Delta at fixed P
        let mut uz_v = 0.0; // d uz / d V
        {
            let (hf, dp, ..) = first;
            uz_d += 0.5 * dp - v * g.d[0] / (hf * hf);
            uz_v += g.d[0] / hf;
        }
        for i in 1..nn - 1 {
            let cur = face(i);
            let (hf, dp, ..) = cur;
            uz_d += 0.5 * dp - v * g.d[i] / (hf * hf);
            uz_v += g.d[i] / hf;
            let r = &mut prim_b[i - 1];
            r[0] = -(cur.2 - prev.2);
            r[1] = -g.w[i];
            r[2] = -(cur.3 - prev.3);
            prev = cur;
        }
        let last = prev; // face N-2
        for q in 0..4 {
            prim_b[0][q] += first.4 * b0[q];
            prim_b[n - 1][q] -= last.5 * b1[q];
        }
        // integrals: direct + boundary nodes + tails
        let common = |f: usize, hf: f64, dp: f64| 0.25 * k * dp - 0.5 * k * v * g.d[f] / (hf * hf);
        let duz_p0 = -0.5 * first.0 + common(0, first.0, first.1);
        let duz_pn = 0.5 * last.0 + common(nn - 2, last.0, last.1);
        let mut ip = [0.0; 4];
        let mut isp = [0.0; 4];
        let mut iuz = [0.0; 4];
        for q in 0..4 {
            ip[q] = g.w[0] * b0[q] + g.w[nn - 1] * b1[q];
            isp[q] = g.w[0] * g.s[0] * b0[q] + g.w[nn - 1] * g.s[nn - 1] * b1[q];
            iuz[q] = duz_p0 * b0[q] + duz_pn * b1[q];
        }
        iuz[0] += uz_d;
        iuz[3] += uz_v;
        // tails: central differences in (Delta, Delta', W, V)
        let tail = |q: usize, e: f64| {
            let mut a = [delta, dd, w, v];
            a[q] += e;
            let (x, t) = (0.5 * (a[3] - a[2]), 0.5 * (a[3] + a[2]));
            tails(l, a[0], a[1], x, t)
        };
        for q in 0..4 {
            let base = [delta, dd, w, v][q];
            let e = 1e-5 * (1.0 + base.abs());
            let (tp, tm) = (tail(q, e), tail(q, -e));
            ip[q] += (tp.p - tm.p) / (2.0 * e);
            isp[q] += (tp.sp - tm.sp) / (2.0 * e);
            iuz[q] += (tp.uz - tm.uz) / (2.0 * e);
        }
        // Q = G_{1/2} - G_{N-3/2}
        let mut iq = [0.0; 4];
        iq[0] = first.2 - last.2;
        iq[2] = first.3 - last.3;
        for q in 0..4 {
            iq[q] += first.4 * b0[q] - last.5 * b1[q];
        }
        let s2e = (2.0 * self.epsilon).sqrt();
        let se2 = (self.epsilon / 2.0).sqrt();
        let cz = 2.0 * self.xi / (3.0 * PI);
        let cx = s2e * self.xi / (3.0 * PI);
        let ct = 2.0 * s2e * self.xi / (3.0 * PI);
        let acc = |q: usize| -> [f64; 3] {
            [
                cz * ip[q],
                cx * (-s2e * isp[q] - se2 * iuz[q]),
                ct * (-se2 * iuz[q]),
            ]
        };
        // map primitive directions to y columns: Delta, -, -, Delta', X_G' = -W + V, Theta' = W + V
        let combos: [[f64; 4]; 6] = [
            [1.0, 0.0, 0.0, 0.0],
            [0.0; 4],
            [0.0; 4],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0, 1.0],
            [0.0, 0.0, 1.0, 1.0],
        ];
        let a4: Vec<[f64; 3]> = (0..4).map(acc).collect();
        jac.d.iter_mut().for_each(|x| *x = 0.0);
        jac.d[3] = 1.0;
        jac.d[K + 4] = 1.0;
        jac.d[2 * K + 5] = 1.0;
        // the pressure rows have no V component: b = (Delta, 0, 0, Delta', -W, W)
        let (b0, rest) = jac.b.split_at_mut(n);
        let (b12, rest) = rest.split_at_mut(2 * n);
        let (b3, rest) = rest.split_at_mut(n);
        let (b4, b5) = rest.split_at_mut(n);
        b12.fill(0.0);
        for (i, pr) in prim_b.iter().enumerate() {
            debug_assert_eq!(pr[3], 0.0);
            b0[i] = pr[0];
            b3[i] = pr[1];
            b4[i] = -pr[2];
            b5[i] = pr[2];
        }
        for (col, c) in combos.iter().enumerate() {
            for r in 0..3 {
                jac.d[(3 + r) * K + col] = (0..4).map(|q| c[q] * a4[q][r]).sum();
            }
            jac.d[6 * K + col] = (0..4).map(|q| c[q] * iq[q]).sum();
        }
    }

    /// Minimum gap `min_i (Delta + s_i^2 + kappa P_i)` for a full nodal pressure.
    pub fn min_gap(&self, p: &[f64], delta: f64) -> f64 {
        self.grid
            .s
            .iter()
            .zip(p)
            .map(|(s, p)| delta + s * s + self.kappa * p)
            .fold(f64::INFINITY, f64::min)
    }

    /// Fluid volume in the domain, up to a constant: `sum_i w_i (Delta + kappa P_i)`
    /// over the interior cells.
    pub fn volume(&self, z: &[f64]) -> f64 {
        let n = self.n();
        if self.fields() == 2 {
            return (0..n / 2)
                .map(|i| self.grid.w[i + 1] * (z[n] + z[2 * i + 1]))
                .sum();
        }
        (0..n)
            .map(|i| self.grid.w[i + 1] * (z[n] + self.kappa * z[i]))
            .sum()
    }

    /// Forces at a state.
    #[allow(dead_code)]
    pub fn forces(&self, z: &[f64]) -> Option<Forces> {
        if self.fields() == 2 {
            return self.forces2(z);
        }
        let n = self.n();
        let y = &z[n..n + 6];
        let mut p = Vec::with_capacity(n + 2);
        self.full_pressure(&z[..n], y, &mut p);
        integrals(&self.grid, &p, self.kappa, y).map(|i| Forces::from_integrals(&i, self.epsilon))
    }
}

/// Work space of [`Film::jacobian`].
#[derive(Debug, Clone)]
pub(crate) struct JacWork {
    p: Vec<f64>,
    gb: [f64; 4],
    prim_b: Vec<[f64; 4]>,
    f1: Vec<f64>,
    gp: Vec<f64>,
    gsp: Vec<f64>,
    guz: Vec<f64>,
    two: Option<TwoWork>,
}

impl JacWork {
    pub fn new(film: &Film) -> Self {
        let n = film.n();
        Self {
            two: (film.fields() == 2).then(|| TwoWork::new(film.dim())),
            p: Vec::with_capacity(n + 2),
            gb: [0.0; 4],
            prim_b: Vec::with_capacity(n),
            f1: vec![0.0; n + K],
            gp: vec![0.0; n],
            gsp: vec![0.0; n],
            guz: vec![0.0; n],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::full::grid::GridOptions;

    /// Largest relative difference between the assembled arrowhead Jacobian
    /// and a dense central-difference Jacobian of the whole right-hand side.
    fn jacobian_error(kappa: f64, y: [f64; 6], amp: f64, bump: f64) -> f64 {
        let grid = Grid::new(&GridOptions {
            n_grid: 21,
            half_width: 10.0,
            core_width: 1.0,
        })
        .unwrap();
        let params = Params::new(0.5, 0.7, kappa, 0.1).unwrap();
        let film = Film::new(grid, &params);
        let n = film.n();
        let mut z = vec![0.0; n + K];
        for i in 0..n {
            let s = film.grid.s[i + 1];
            z[i] = amp * (0.8 * s / (1.0 + s * s).powi(2) + 0.1 / (1.0 + s * s))
                + bump / (1.0 + s * s).powi(2);
        }
        z[n..n + 6].copy_from_slice(&y);
        let mut jac = Jac::zeros(n);
        let mut work = JacWork::new(&film);
        assert!(film.jacobian(&z, &mut jac, &mut work));
        let a = jac.dense();
        let m = n + K;
        let mut pb = Vec::new();
        let (mut f1, mut f2) = (vec![0.0; m], vec![0.0; m]);
        let mut zz = z.clone();
        let mut worst: f64 = 0.0;
        for k in 0..m {
            let e = 1e-6 * (1.0 + z[k].abs());
            zz[k] = z[k] + e;
            assert!(film.rhs(&zz, &mut f1, &mut pb));
            zz[k] = z[k] - e;
            assert!(film.rhs(&zz, &mut f2, &mut pb));
            zz[k] = z[k];
            for i in 0..m {
                let fd = (f1[i] - f2[i]) / (2.0 * e);
                worst = worst.max((fd - a[i][k]).abs() / (1.0 + fd.abs()));
            }
        }
        worst
    }

    /// The assembled arrowhead Jacobian equals a dense central-difference
    /// Jacobian of the whole right-hand side (so the sparsity pattern is right).
    #[test]
    fn jacobian_matches_finite_differences() {
        let worst = jacobian_error(0.3, [0.8, 0.3, 0.1, -0.4, 1.5, 0.7], 1.0, 0.0);
        assert!(worst < 1e-6, "worst relative Jacobian error {worst}");
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
        /// Same, over random states, including Delta < 0 (indented wall).
        #[test]
        fn jacobian_matches_finite_differences_everywhere(
            kappa in 0.1f64..1.0,
            delta in -0.5f64..3.0,
            dd in -3.0f64..3.0,
            xd in -5.0f64..5.0,
            td in -5.0f64..5.0,
            amp in 0.0f64..1.0,
        ) {
            // an even pressure bump keeps the gap positive when Delta <= 0
            // (kappa bump = 1 - Delta lifts H(0) to about 1)
            let bump = if delta < 0.5 { (1.0 - delta) / kappa } else { 0.0 };
            let worst = jacobian_error(kappa, [delta, 0.0, 0.0, dd, xd, td], amp, bump);
            proptest::prop_assert!(worst < 1e-5, "worst relative Jacobian error {}", worst);
        }
    }
}
