//! A Rodas4 Rosenbrock integrator for `M z' = F(z)` (diagonal `M`, possibly
//! singular), with an O(N) bordered-tridiagonal ("arrowhead") LU.
//!
//! Why our own and not diffsol's BDF: the session that built this had about
//! two hours; the arrowhead structure (tridiagonal pressure block plus a
//! 7-wide dense border) is solved exactly by a Schur complement in `O(N K^2)`,
//! which no general sparse LU beats; and Rodas4 is L-stable, stiffly accurate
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
#[derive(Debug, Clone)]
pub(crate) struct ArrowLu {
    n: usize,
    lo: Vec<f64>,    // sub-diagonal of A's tridiagonal block
    piv: Vec<f64>,   // Thomas pivots
    cp: Vec<f64>,    // Thomas modified super-diagonal
    x: Vec<f64>,     // T^{-1} B, n x K column-major
    ct: Vec<f64>,    // C of A transposed, n x K row-major (one pass serves all rows)
    s: [f64; K * K], // LU of the Schur complement D - C X
    perm: [usize; K],
    rows: Vec<usize>,      // border rows with a nonzero C row
    cols: Vec<usize>,      // border columns with a nonzero B column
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
            x: vec![0.0; n * K],
            ct: vec![0.0; K * n],
            s: [0.0; K * K],
            perm: [0; K],
            rows: Vec::with_capacity(K),
            cols: Vec::with_capacity(K),
            blk: None,
            dense: None,
        }
    }

    /// Factors for `nodes` nodes of `bs` fields each (`bs` = 1 or 2).
    pub fn new_blocks(nodes: usize, bs: usize) -> Self {
        let mut lu = Self::new(nodes * bs);
        if bs == 2 {
            lu.blk = Some(BlockTri::new(nodes));
        }
        lu
    }

    /// Solve with the factored field block `T` in place.
    fn tri_solve(&self, r: &mut [f64]) {
        match &self.blk {
            Some(b) => b.solve(r),
            None => thomas_solve(&self.lo, &self.piv, &self.cp, r),
        }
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

    /// Thomas factors of the scalar tridiagonal block (one field per node).
    /// `false` at a zero pivot.
    fn factor_thomas(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        let n = self.n;
        for i in 0..n {
            self.lo[i] = -jac.lo[i];
            let di = mass[i] * shift - jac.di[i];
            let m = if i == 0 {
                di
            } else {
                di - self.lo[i] * self.cp[i - 1]
            };
            if !(m.abs() > 1e-300) || !m.is_finite() {
                return false;
            }
            self.piv[i] = 1.0 / m;
            self.cp[i] = -jac.up[i] / m;
        }
        true
    }

    /// The border: `X = T^{-1} B` and the LU of the Schur complement.
    fn factor_border(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        let n = self.n;
        // X = T^{-1} B with B = -J_Pb (zero columns skipped)
        self.cols.clear();
        self.rows.clear();
        for k in 0..K {
            let bk = &jac.b[k * n..(k + 1) * n];
            if bk.iter().any(|v| *v != 0.0) {
                self.cols.push(k);
                let col = &mut self.x[k * n..(k + 1) * n];
                for i in 0..n {
                    col[i] = -bk[i];
                }
            }
            let ck = &jac.c[k * n..(k + 1) * n];
            let nonzero = ck.iter().any(|v| *v != 0.0);
            if nonzero {
                self.rows.push(k);
            }
            for (ct, c) in self.ct.chunks_exact_mut(K).zip(ck) {
                ct[k] = if nonzero { -c } else { 0.0 };
            }
        }
        for ci in 0..self.cols.len() {
            let k = self.cols[ci];
            let mut col = std::mem::take(&mut self.x);
            self.tri_solve(&mut col[k * n..(k + 1) * n]);
            self.x = col;
        }
        // Schur complement S = D - C X with D = shift I - J_bb
        for r in 0..K {
            for k in 0..K {
                self.s[r * K + k] =
                    -jac.d[r * K + k] + if r == k { mass[n + r] * shift } else { 0.0 };
            }
        }
        for &k in &self.cols {
            let cx = border_dots(&self.ct, &self.x[k * n..(k + 1) * n]);
            for &r in &self.rows {
                self.s[r * K + k] -= cx[r];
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
        self.tri_solve(rp);
        let cr = border_dots(&self.ct, rp);
        for &k in &self.rows {
            rb[k] -= cr[k];
        }
        lu_solve(&self.s, &self.perm, rb);
        for &k in &self.cols {
            let xcol = &self.x[k * n..(k + 1) * n];
            let uk = rb[k];
            for (r, x) in rp.iter_mut().zip(xcol) {
                *r -= x * uk;
            }
        }
    }
}

/// The K border-row dot products `C v` in one pass over `ct` (`C` transposed,
/// `n x K` row-major): K independent sums instead of K sequential passes.
#[inline]
fn border_dots(ct: &[f64], v: &[f64]) -> [f64; K] {
    let mut acc = [0.0; K];
    for (row, vi) in ct.chunks_exact(K).zip(v) {
        for r in 0..K {
            acc[r] += row[r] * vi;
        }
    }
    acc
}

/// `y += a x` (same length).
#[inline]
fn axpy(a: f64, x: &[f64], y: &mut [f64]) {
    for (yv, xv) in y.iter_mut().zip(x) {
        *yv += a * xv;
    }
}

/// Tridiagonal solve with the Thomas factors (`inv_piv` = inverse pivots).
fn thomas_solve(lo: &[f64], inv_piv: &[f64], cp: &[f64], r: &mut [f64]) {
    let n = r.len();
    let (lo, inv_piv, cp) = (&lo[..n], &inv_piv[..n], &cp[..n]);
    let mut prev = r[0] * inv_piv[0];
    r[0] = prev;
    for i in 1..n {
        prev = (r[i] - lo[i] * prev) * inv_piv[i];
        r[i] = prev;
    }
    for i in (0..n - 1).rev() {
        prev = r[i] - cp[i] * prev;
        r[i] = prev;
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

/// Work space and statistics of the Rodas4 steps.
#[derive(Debug, Clone)]
pub(crate) struct Rodas {
    pub lu: ArrowLu,
    u: [Vec<f64>; 6],
    zs: Vec<f64>,
    fs: Vec<f64>,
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
            fs: vec![0.0; m],
            rhs_evals: 0,
        }
    }

    /// One Rodas4 step of size `h` from `z` (with `f0 = F(z)` and the
    /// Jacobian `jac` at `z`). Writes `z_new` and returns the scaled RMS error
    /// norm (absolute tolerance `atol_field` for the field unknowns, the first
    /// `n` components, `atol` for the border), or `None` if the matrix was
    /// singular or a stage left the domain.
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
        for i in 0..6 {
            if i == 0 {
                self.fs.copy_from_slice(f0);
            } else {
                // stage point z + sum_j a_ij u_j (one pass per earlier stage)
                self.zs.copy_from_slice(z);
                for (j, uj) in self.u[..i].iter().enumerate() {
                    axpy(A[i][j], uj, &mut self.zs);
                }
                self.rhs_evals += 1;
                if !rhs(&self.zs, &mut self.fs) {
                    return None;
                }
                // + M sum_j (c_ij / h) u_j, accumulated in z_new (written last)
                z_new.fill(0.0);
                for (j, uj) in self.u[..i].iter().enumerate() {
                    axpy(C[i][j], uj, z_new);
                }
                for ((f, mv), acc) in self.fs.iter_mut().zip(mass).zip(z_new.iter()) {
                    *f += mv * acc / h;
                }
            }
            let mut ui = std::mem::take(&mut self.u[i]);
            ui.copy_from_slice(&self.fs);
            self.lu.solve(&mut ui);
            self.u[i] = ui;
        }
        let mut err = 0.0;
        let u5 = &self.u[5][..m];
        let nf = self.lu.n;
        for v in 0..m {
            z_new[v] = self.zs[v] + u5[v];
            let a = if v < nf { atol_field } else { atol };
            let sc = a + rtol * z[v].abs().max(z_new[v].abs());
            let e = u5[v] / sc;
            err += e * e;
        }
        let err = (err / m as f64).sqrt();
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
