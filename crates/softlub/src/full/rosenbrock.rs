//! A Rodas4 Rosenbrock integrator for `M z' = F(z)` (diagonal `M`, possibly
//! singular), with an O(N) bordered-tridiagonal ("arrowhead") LU.
//!
//! Why our own and not a general BDF code (diffsol's, for instance): the
//! arrowhead structure (tridiagonal pressure block plus a 7-wide dense
//! border) is solved exactly by a Schur complement in `O(N K^2)`, which no
//! general sparse LU beats; and Rodas4 is L-stable, stiffly accurate
//! and handles the `kappa = 0` index-1 DAE with the same code. Coefficients:
//! Hairer & Wanner, *Solving ODEs II* (1996), `rodas.f` (METH = 1), in the
//! transformed form `(M / (h gamma) - J) u_i = F(z + sum a_ij u_j) + M sum (c_ij / h) u_j`,
//! `z_new = z + sum m_i u_i`, error estimate `u_6`.

use super::block_tri::BlockTri;
use super::law_lu::LawLu;
use super::thin_film::{Jac, K};

const GAMMA: f64 = 0.25;
const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [
        0.946_678_528_081_582_6,
        0.255_701_169_898_328_4,
        0.0,
        0.0,
        0.0,
    ],
    [
        3.314_825_187_068_521,
        2.896_124_015_972_201,
        0.998_641_913_997_781_7,
        0.0,
        0.0,
    ],
    [
        1.221_224_509_226_641,
        6.019_134_481_288_629,
        12.537_083_329_320_87,
        -0.687_886_036_105_895,
        0.0,
    ],
    [
        1.221_224_509_226_641,
        6.019_134_481_288_629,
        12.537_083_329_320_87,
        -0.687_886_036_105_895,
        1.0,
    ],
];
const C: [[f64; 5]; 6] = [
    [0.0; 5],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [
        -2.430_093_356_833_875,
        -0.206_359_915_709_191_5,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.107_352_905_815_137_5,
        -9.594_562_251_023_355,
        -20.470_286_148_096_16,
        0.0,
        0.0,
    ],
    [
        7.496_443_313_967_647,
        -10.246_804_314_643_52,
        -33.999_903_528_199_05,
        11.708_908_932_061_6,
        0.0,
    ],
    [
        8.083_246_795_921_522,
        -7.981_132_988_064_893,
        -31.521_594_328_743_71,
        16.319_305_431_231_36,
        -6.058_818_238_834_054,
    ],
];

/// LU factors of `A = diag(m) / (h gamma) - J` for an arrowhead `J`.
///
/// The border is restricted to its nonzero rows and columns (of the 7, the
/// pressure rows depend on 4 state columns and 4 border rows depend on the
/// pressures), and both `T^{-1} B` and `C^T` are stored node-major (`n x K`,
/// stride `K`), so that the border columns are solved in one interleaved
/// sweep and the border-row dot products ride along the back substitution.
#[derive(Debug, Clone)]
pub(crate) struct ArrowLu {
    n: usize,
    lo: Vec<f64>,    // L's sub-diagonal lo_i / m_{i-1} (0 at i = 0)
    piv: Vec<f64>,   // inverse pivots 1 / m_i
    cp: Vec<f64>,    // U's scaled super-diagonal up_i / m_i (0 at i = n - 1)
    ll: Vec<f64>,    // lo_i lo_{i-1} (two-node forward steps)
    cc: Vec<f64>,    // cp_i cp_{i+1} (two-node backward steps)
    x: Vec<f64>,     // T^{-1} B, n x K node-major: entry j of node i is column cols[j]
    ct: Vec<f64>,    // C transposed, n x K node-major: entry j of node i is row rows[j]
    s: [f64; K * K], // LU of the Schur complement D - C X
    perm: [usize; K],
    rows: Vec<usize>,      // border rows with a nonzero C row
    cols: Vec<usize>,      // border columns with a nonzero B column
    col: Vec<f64>,         // one column (two-field laws' border solves)
    narrow: bool,          // at most 4 nonzero border rows and columns
    blk: Option<BlockTri>, // two-field wall laws: 2 x 2 blocks instead of Thomas
    dense: Option<LawLu>,  // the non-local layer law: dense LU (used when set)
}

impl ArrowLu {
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lo: vec![0.0; n],
            piv: vec![0.0; n],
            cp: vec![0.0; n],
            ll: vec![0.0; n],
            cc: vec![0.0; n],
            x: vec![0.0; n * K],
            ct: vec![0.0; K * n],
            s: [0.0; K * K],
            perm: [0; K],
            rows: Vec::with_capacity(K),
            cols: Vec::with_capacity(K),
            col: Vec::new(),
            narrow: false,
            blk: None,
            dense: None,
        }
    }

    /// Factors for `nodes` nodes of `bs` fields each (`bs` = 1 or 2).
    pub fn new_blocks(nodes: usize, bs: usize) -> Self {
        let mut lu = Self::new(nodes * bs);
        if bs == 2 {
            lu.blk = Some(BlockTri::new(nodes));
            lu.col = vec![0.0; nodes * bs];
        }
        lu
    }

    /// Factor `diag(mass) * shift - J`. `false` if singular.
    pub fn factor(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        debug_assert_eq!(jac.bs == 2, self.blk.is_some());
        if !jac.law_p.is_empty() {
            let nodes = self.n / 2;
            let lu = self.dense.get_or_insert_with(|| LawLu::new(nodes, K));
            return lu.factor(jac, mass, shift);
        }
        if let Some(b) = &mut self.blk {
            if !b.factor(&jac.lo, &jac.di, &jac.up, mass, shift) {
                return false;
            }
        } else {
            // tridiagonal block T = diag(m) shift - J_PP, Thomas without pivoting
            if !self.factor_thomas(jac, mass, shift) {
                return false;
            }
        }
        self.factor_border(jac, mass, shift)
    }

    /// Thomas factors `T = L U` of the scalar tridiagonal block (one field
    /// per node), `L` unit lower, `U = diag(m) (I + cp)`. `false` at a zero
    /// pivot.
    fn factor_thomas(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        let n = self.n;
        let (jlo, jdi, jup) = (&jac.lo[..n], &jac.di[..n], &jac.up[..n]);
        let (lo, piv, cp, mass) = (
            &mut self.lo[..n],
            &mut self.piv[..n],
            &mut self.cp[..n],
            &mass[..n],
        );
        let (mut prev_cp, mut prev_inv) = (0.0, 0.0);
        for i in 0..n {
            let a_lo = if i == 0 { 0.0 } else { -jlo[i] };
            let m = mass[i] * shift - jdi[i] - a_lo * prev_cp;
            if !(m.abs() > 1e-300) || !m.is_finite() {
                return false;
            }
            let inv = 1.0 / m;
            lo[i] = a_lo * prev_inv;
            piv[i] = inv;
            prev_cp = if i + 1 == n { 0.0 } else { -jup[i] * inv };
            cp[i] = prev_cp;
            prev_inv = inv;
        }
        let (ll, cc) = (&mut self.ll[..n], &mut self.cc[..n]);
        for i in 0..n {
            ll[i] = if i == 0 { 0.0 } else { lo[i] * lo[i - 1] };
            cc[i] = if i + 1 == n { 0.0 } else { cp[i] * cp[i + 1] };
        }
        true
    }

    /// The border: `X = T^{-1} B` and the LU of the Schur complement.
    fn factor_border(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        let n = self.n;
        // B = -J_Pb and C = -J_bP, restricted to their nonzero columns / rows
        // (the entries past them stay zero, so the sweeps may run over W >= nc)
        self.cols.clear();
        self.rows.clear();
        for k in 0..K {
            let bk = &jac.b[k * n..(k + 1) * n];
            if bk.iter().any(|v| *v != 0.0) {
                let j = self.cols.len();
                self.cols.push(k);
                for (xi, b) in self.x.chunks_exact_mut(K).zip(bk) {
                    xi[j] = -b;
                }
            }
            let ck = &jac.c[k * n..(k + 1) * n];
            if ck.iter().any(|v| *v != 0.0) {
                let j = self.rows.len();
                self.rows.push(k);
                for (ct, c) in self.ct.chunks_exact_mut(K).zip(ck) {
                    ct[j] = -c;
                }
            }
        }
        let (nc, nr) = (self.cols.len(), self.rows.len());
        self.narrow = nc <= 4 && nr <= 4;
        let w = if self.narrow { 4 } else { K };
        for (xi, ci) in self.x.chunks_exact_mut(K).zip(self.ct.chunks_exact_mut(K)) {
            xi[nc.min(w)..w].fill(0.0);
            ci[nr.min(w)..w].fill(0.0);
        }
        if let Some(b) = &self.blk {
            for j in 0..nc {
                for (c, xi) in self.col.iter_mut().zip(self.x.chunks_exact(K)) {
                    *c = xi[j];
                }
                b.solve(&mut self.col);
                for (c, xi) in self.col.iter().zip(self.x.chunks_exact_mut(K)) {
                    xi[j] = *c;
                }
            }
        } else if self.narrow {
            thomas_solve_cols::<4>(&self.lo, &self.piv, &self.cp, &mut self.x);
        } else {
            thomas_solve_cols::<K>(&self.lo, &self.piv, &self.cp, &mut self.x);
        }
        // Schur complement S = D - C X with D = shift I - J_bb
        for r in 0..K {
            for k in 0..K {
                self.s[r * K + k] =
                    -jac.d[r * K + k] + if r == k { mass[n + r] * shift } else { 0.0 };
            }
        }
        let cx = if self.narrow {
            border_products::<4>(&self.ct, &self.x)
        } else {
            border_products::<K>(&self.ct, &self.x)
        };
        for (jr, &r) in self.rows.iter().enumerate() {
            for (jc, &k) in self.cols.iter().enumerate() {
                self.s[r * K + k] -= cx[jr][jc];
            }
        }
        lu_dense(&mut self.s, &mut self.perm)
    }

    /// Solve `A u = r` in place.
    pub fn solve(&mut self, r: &mut [f64]) {
        if let Some(lu) = &self.dense {
            lu.solve(r);
            return;
        }
        let n = self.n;
        let (rp, rb) = r.split_at_mut(n);
        // rp <- T^{-1} rp, with the border-row products C T^{-1} rp
        let cr = match (&self.blk, self.narrow) {
            (Some(b), _) => {
                b.solve(rp);
                row_dots::<K>(&self.ct, rp)
            }
            (None, true) => thomas_solve_dots::<4>(self, rp),
            (None, false) => thomas_solve_dots::<K>(self, rp),
        };
        for (jr, &k) in self.rows.iter().enumerate() {
            rb[k] -= cr[jr];
        }
        lu_solve(&self.s, &self.perm, rb);
        let mut ub = [0.0; K];
        for (u, &k) in ub.iter_mut().zip(&self.cols) {
            *u = rb[k];
        }
        if self.narrow {
            sub_columns::<4>(&self.x, &ub, rp);
        } else {
            sub_columns::<K>(&self.x, &ub, rp);
        }
    }
}

/// Tridiagonal solve `T v = r` in place with the Thomas factors of
/// [`ArrowLu::factor_thomas`], returning the first `W` border-row products
/// `sum_i ct[i K + j] v_i`, accumulated during the back substitution.
///
/// Both substitutions advance two nodes per step from the value two nodes
/// back (`y_{i+1} = r_{i+1} - l_{i+1} r_i + l_{i+1} l_i y_{i-1}`, the
/// products `ll`, `cc` precomputed), so that the carried dependency is one
/// multiply-add per two nodes: the recurrence's latency, not its
/// arithmetic, bounds this solve.
fn thomas_solve_dots<const W: usize>(lu: &ArrowLu, r: &mut [f64]) -> [f64; K] {
    let n = r.len();
    let (lo, inv_piv, cp) = (&lu.lo[..n], &lu.piv[..n], &lu.cp[..n]);
    let (ll, cc, ct) = (&lu.ll[..n], &lu.cc[..n], &lu.ct[..n * K]);
    let mut y = 0.0; // y_{i-1}
    for q in 0..n / 2 {
        let i = 2 * q;
        let (r0, r1) = (r[i], r[i + 1]);
        let a = r0 - lo[i] * y;
        let b = (r1 - lo[i + 1] * r0) + ll[i + 1] * y;
        r[i] = a * inv_piv[i];
        r[i + 1] = b * inv_piv[i + 1];
        y = b;
    }
    if n % 2 == 1 {
        r[n - 1] = (r[n - 1] - lo[n - 1] * y) * inv_piv[n - 1];
    }
    let (mut acc, mut acc2) = ([0.0; K], [0.0; K]);
    let mut x = 0.0; // x_{i}
    let mut i = n;
    if n % 2 == 1 {
        x = r[n - 1];
        for j in 0..W {
            acc[j] += ct[(n - 1) * K + j] * x;
        }
        i = n - 1;
    }
    while i >= 2 {
        let (r1, r0) = (r[i - 1], r[i - 2]);
        let a = r1 - cp[i - 1] * x;
        let b = (r0 - cp[i - 2] * r1) + cc[i - 2] * x;
        r[i - 1] = a;
        r[i - 2] = b;
        let (ca, cb) = (
            &ct[(i - 1) * K..(i - 1) * K + W],
            &ct[(i - 2) * K..(i - 2) * K + W],
        );
        for j in 0..W {
            acc[j] += ca[j] * a;
            acc2[j] += cb[j] * b;
        }
        x = b;
        i -= 2;
    }
    for j in 0..W {
        acc[j] += acc2[j];
    }
    acc
}

/// The first `W` border-row products `sum_i ct[i K + j] v_i`.
fn row_dots<const W: usize>(ct: &[f64], v: &[f64]) -> [f64; K] {
    let mut acc = [0.0; K];
    for (ci, x) in ct.chunks_exact(K).zip(v) {
        for j in 0..W {
            acc[j] += ci[j] * x;
        }
    }
    acc
}

/// `C X` on the first `W` border rows and columns (node-major `ct`, `x`).
fn border_products<const W: usize>(ct: &[f64], x: &[f64]) -> [[f64; K]; K] {
    let mut cx = [[0.0; K]; K];
    for (ci, xi) in ct.chunks_exact(K).zip(x.chunks_exact(K)) {
        for r in 0..W {
            for k in 0..W {
                cx[r][k] += ci[r] * xi[k];
            }
        }
    }
    cx
}

/// `r -= X u` over the first `W` columns of the node-major `x`.
fn sub_columns<const W: usize>(x: &[f64], u: &[f64; K], r: &mut [f64]) {
    for (rv, xi) in r.iter_mut().zip(x.chunks_exact(K)) {
        let mut acc = 0.0;
        for j in 0..W {
            acc += xi[j] * u[j];
        }
        *rv -= acc;
    }
}

/// The tridiagonal solve of [`thomas_solve_dots`] for the first `W` columns
/// of the node-major `x` (stride `K`) at once: the recurrences of the
/// columns are independent and run interleaved.
fn thomas_solve_cols<const W: usize>(lo: &[f64], inv_piv: &[f64], cp: &[f64], x: &mut [f64]) {
    let n = x.len() / K;
    let (lo, inv_piv, cp) = (&lo[..n], &inv_piv[..n], &cp[..n]);
    let mut y = [0.0; W];
    for (i, xi) in x.chunks_exact_mut(K).enumerate() {
        for j in 0..W {
            y[j] = xi[j] - lo[i] * y[j];
            xi[j] = y[j] * inv_piv[i];
        }
    }
    let mut v = [0.0; W];
    for (i, xi) in x.chunks_exact_mut(K).enumerate().rev() {
        for j in 0..W {
            v[j] = xi[j] - cp[i] * v[j];
            xi[j] = v[j];
        }
    }
}

fn lu_dense(a: &mut [f64; K * K], perm: &mut [usize; K]) -> bool {
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for col in 0..K {
        let mut best = col;
        for r in col + 1..K {
            if a[r * K + col].abs() > a[best * K + col].abs() {
                best = r;
            }
        }
        if !(a[best * K + col].abs() > 1e-300) || !a[best * K + col].is_finite() {
            return false;
        }
        if best != col {
            for k in 0..K {
                a.swap(col * K + k, best * K + k);
            }
            perm.swap(col, best);
        }
        for r in col + 1..K {
            let f = a[r * K + col] / a[col * K + col];
            a[r * K + col] = f;
            for k in col + 1..K {
                a[r * K + k] -= f * a[col * K + k];
            }
        }
    }
    true
}

fn lu_solve(a: &[f64; K * K], perm: &[usize; K], b: &mut [f64]) {
    let mut x = [0.0; K];
    for i in 0..K {
        x[i] = b[perm[i]];
    }
    for i in 0..K {
        for k in 0..i {
            x[i] -= a[i * K + k] * x[k];
        }
    }
    for i in (0..K).rev() {
        for k in i + 1..K {
            x[i] -= a[i * K + k] * x[k];
        }
        x[i] /= a[i * K + i];
    }
    b[..K].copy_from_slice(&x);
}

/// Stage `i`'s point `zs = z + sum_j a_ij u_j` and `acc = M sum_j (c_ij / h)
/// u_j` over its `S = i` earlier stages `u`, in one pass.
fn stage_point<const S: usize>(
    i: usize,
    u: &[Vec<f64>],
    z: &[f64],
    mass: &[f64],
    inv_h: f64,
    zs: &mut [f64],
    acc: &mut [f64],
) {
    let m = z.len();
    let us: [&[f64]; S] = std::array::from_fn(|j| &u[j][..m]);
    let (a, c) = (&A[i], &C[i]);
    let (mass, zs, acc) = (&mass[..m], &mut zs[..m], &mut acc[..m]);
    for v in 0..m {
        let (mut zv, mut cv) = (z[v], 0.0);
        for j in 0..S {
            zv += a[j] * us[j][v];
            cv += c[j] * us[j][v];
        }
        zs[v] = zv;
        acc[v] = mass[v] * inv_h * cv;
    }
}

/// Work space and statistics of the Rodas4 steps.
#[derive(Debug, Clone)]
pub(crate) struct Rodas {
    pub lu: ArrowLu,
    u: [Vec<f64>; 6],
    zs: Vec<f64>,
    pub rhs_evals: usize,
}

impl Rodas {
    #[cfg(test)]
    pub fn new(n: usize) -> Self {
        Self::new_blocks(n, 1)
    }

    /// Work space for `nodes` nodes of `bs` fields each.
    pub fn new_blocks(nodes: usize, bs: usize) -> Self {
        let n = nodes * bs;
        let m = n + K;
        Self {
            lu: ArrowLu::new_blocks(nodes, bs),
            u: std::array::from_fn(|_| vec![0.0; m]),
            zs: vec![0.0; m],
            rhs_evals: 0,
        }
    }

    /// One Rodas4 step of size `h` from `z` (with `f0 = F(z)` and the
    /// Jacobian `jac` at `z`). Writes `z_new` and returns the scaled RMS error
    /// norm (absolute tolerance `atol_field` for the field unknowns, the first
    /// `n` components, `atol` for the border), or `None` if the matrix was
    /// singular or a stage left the domain.
    ///
    /// The last unknown, the integrated boundary inflow `Q`, is not in the
    /// norm. It is a diagnostic (nothing depends on it), and the step keeps
    /// the volume balance `V(z) - V(0) - Q = 0`, a linear invariant that a
    /// Rosenbrock method with the exact Jacobian conserves to round-off. So
    /// its error is a weighted sum of the errors of the field and of `Delta`,
    /// which the norm already holds. Judged against its own size instead, a
    /// `Q` that starts at zero had a tolerance that shrank with it, and it set
    /// the step size over the first dozen steps of a run: the step could only
    /// grow with the time elapsed.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        rhs: &mut dyn FnMut(&[f64], &mut [f64]) -> bool,
        z: &[f64],
        f0: &[f64],
        jac: &Jac,
        mass: &[f64],
        h: f64,
        rtol: f64,
        atol: f64,
        atol_field: f64,
        z_new: &mut [f64],
    ) -> Option<f64> {
        let m = z.len();
        if !self.lu.factor(jac, mass, 1.0 / (h * GAMMA)) {
            return None;
        }
        let (z, f0, mass, z_new) = (&z[..m], &f0[..m], &mass[..m], &mut z_new[..m]);
        let inv_h = 1.0 / h;
        for i in 0..6 {
            let (done, rest) = self.u.split_at_mut(i);
            let ui = &mut rest[0][..m];
            if i == 0 {
                ui.copy_from_slice(f0);
            } else {
                // stage point z + sum_j a_ij u_j, and M sum_j (c_ij / h) u_j
                // (in z_new, written last), in one pass over the earlier stages
                let (zs, zn) = (&mut self.zs[..m], &mut z_new[..m]);
                match i {
                    1 => stage_point::<1>(i, done, z, mass, inv_h, zs, zn),
                    2 => stage_point::<2>(i, done, z, mass, inv_h, zs, zn),
                    3 => stage_point::<3>(i, done, z, mass, inv_h, zs, zn),
                    4 => stage_point::<4>(i, done, z, mass, inv_h, zs, zn),
                    _ => stage_point::<5>(i, done, z, mass, inv_h, zs, zn),
                }
                self.rhs_evals += 1;
                if !rhs(&self.zs, ui) {
                    return None;
                }
                for (u, acc) in ui.iter_mut().zip(z_new.iter()) {
                    *u += acc;
                }
            }
            self.lu.solve(ui);
        }
        let mut err = 0.0;
        let u5 = &self.u[5][..m];
        let nf = self.lu.n;
        for v in 0..m {
            z_new[v] = self.zs[v] + u5[v];
        }
        // every unknown but Q, the last
        for v in 0..m - 1 {
            let a = if v < nf { atol_field } else { atol };
            let sc = a + rtol * z[v].abs().max(z_new[v].abs());
            let e = u5[v] / sc;
            err += e * e;
        }
        let err = (err / (m - 1) as f64).sqrt();
        if err.is_finite() && z_new.iter().all(|v| v.is_finite()) {
            Some(err)
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arrowhead LU solves a random-ish bordered system exactly.
    #[test]
    fn arrowhead_solve_matches_dense() {
        let n = 9;
        let mut jac = Jac::zeros(n);
        for i in 0..n {
            jac.lo[i] = 0.3 + 0.01 * i as f64;
            jac.di[i] = -3.0 - 0.1 * i as f64;
            jac.up[i] = 0.5 - 0.02 * i as f64;
            for k in 0..K {
                jac.b[k * n + i] = ((i * 7 + k * 3) % 5) as f64 * 0.1 - 0.2;
                jac.c[k * n + i] = ((i * 3 + k * 5) % 7) as f64 * 0.05 - 0.1;
            }
        }
        for r in 0..K {
            for k in 0..K {
                jac.d[r * K + k] = if r == k {
                    -1.0
                } else {
                    0.1 * ((r + 2 * k) % 3) as f64
                };
            }
        }
        let mass: Vec<f64> = (0..n + K).map(|i| if i < n { 0.5 } else { 1.0 }).collect();
        let shift = 2.0;
        let mut lu = ArrowLu::new(n);
        assert!(lu.factor(&jac, &mass, shift));
        let a = jac.dense();
        let x: Vec<f64> = (0..n + K).map(|i| (i as f64 * 0.37).sin()).collect();
        // r = (diag(m) shift - J) x
        let mut r: Vec<f64> = (0..n + K)
            .map(|i| mass[i] * shift * x[i] - (0..n + K).map(|k| a[i][k] * x[k]).sum::<f64>())
            .collect();
        lu.solve(&mut r);
        for i in 0..n + K {
            assert!((r[i] - x[i]).abs() < 1e-12, "{i}: {} vs {}", r[i], x[i]);
        }
    }
}

#[cfg(test)]
mod order_tests {
    use super::*;

    /// The error norm of a step leaves out the last unknown (`Q`): on an
    /// uncoupled system, making that component 1e3 times faster changes the
    /// state but not the norm, while the same change to another border
    /// unknown or to a field unknown raises it more than tenfold.
    #[test]
    fn q_is_not_in_the_error_norm() {
        let n = 3;
        let m = n + K;
        // one step of z' = -c z^2, optionally with one rate raised 1e3-fold
        let step = |fast: Option<usize>| -> (f64, Vec<f64>) {
            let mut c: Vec<f64> = (0..m).map(|i| 0.5 + 0.3 * i as f64).collect();
            if let Some(k) = fast {
                c[k] *= 1e3;
            }
            let z = vec![1.0; m];
            let cc = c.clone();
            let mut rhs = move |z: &[f64], f: &mut [f64]| {
                for i in 0..z.len() {
                    f[i] = -cc[i] * z[i] * z[i];
                }
                true
            };
            let mut f0 = vec![0.0; m];
            rhs(&z, &mut f0);
            let mut jac = Jac::zeros(n);
            for i in 0..n {
                jac.di[i] = -2.0 * c[i];
            }
            for r in 0..K {
                jac.d[r * K + r] = -2.0 * c[n + r];
            }
            let mut zn = vec![0.0; m];
            let mass = vec![1.0; m];
            let err = Rodas::new(n)
                .step(
                    &mut rhs, &z, &f0, &jac, &mass, 0.1, 1e-6, 1e-6, 1e-6, &mut zn,
                )
                .unwrap();
            (err, zn)
        };
        let (err, z) = step(None);
        let (err_q, z_q) = step(Some(m - 1));
        assert_eq!(err_q, err);
        assert!(
            (z_q[m - 1] - z[m - 1]).abs() > 1e-3,
            "Q is still integrated"
        );
        for k in [0, m - 2] {
            let (err_k, _) = step(Some(k));
            assert!(err_k > 10.0 * err, "unknown {k}: {err_k} vs {err}");
        }
    }

    /// Fixed-step Rodas4 on `z_i' = -c_i z_i^2` (nonlinear, exact solution
    /// `z_i = z_i0 / (1 + c_i z_i0 t)`) converges at fourth order.
    #[test]
    fn rodas4_is_fourth_order() {
        let n = 3;
        let m = n + K;
        let c: Vec<f64> = (0..m).map(|i| 0.5 + 0.3 * i as f64).collect();
        let mass = vec![1.0; m];
        let run = |steps: usize| -> f64 {
            let h = 1.0 / steps as f64;
            let mut z = vec![1.0; m];
            let mut zn = vec![0.0; m];
            let mut f0 = vec![0.0; m];
            let mut rod = Rodas::new(n);
            let cc = c.clone();
            let mut rhs = move |z: &[f64], f: &mut [f64]| {
                for i in 0..z.len() {
                    f[i] = -cc[i] * z[i] * z[i];
                }
                true
            };
            for _ in 0..steps {
                rhs(&z, &mut f0);
                let mut jac = Jac::zeros(n);
                for i in 0..n {
                    jac.di[i] = -2.0 * c[i] * z[i];
                }
                for r in 0..K {
                    jac.d[r * K + r] = -2.0 * c[n + r] * z[n + r];
                }
                rod.step(&mut rhs, &z, &f0, &jac, &mass, h, 1.0, 1.0, 1.0, &mut zn)
                    .unwrap();
                z.copy_from_slice(&zn);
            }
            (0..m)
                .map(|i| (z[i] - 1.0 / (1.0 + c[i])).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (run(20), run(40));
        let order = (e1 / e2).log2();
        assert!(
            (order - 4.0).abs() < 0.3,
            "observed order {order} ({e1}, {e2})"
        );
    }
}
