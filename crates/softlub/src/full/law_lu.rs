//! Dense LU for the two-field system of the non-local layer law.
//!
//! The layer's law rows `w_i (d_i - kappa K_i[P]) = 0` are dense in the
//! pressures but hold a single deflection, `d_i`, with the coefficient
//! `w_i`. The factorisation first eliminates each `d_i` with its law row
//! (no pivoting needed: the pivot is the cell width, and the eliminated rows
//! are the few that hold `d_i`: the fluid-volume rows of the node and its two
//! neighbours and the dense border rows), which leaves a dense system in the
//! pressures and the border unknowns (`nodes + K` or `nodes` unknowns),
//! factored by Gaussian elimination with partial pivoting. Cost per
//! factorisation: `O(nodes^2 K)` for the elimination and `(nodes + K)^3 / 3`
//! multiply-adds for the LU; per solve `O((nodes + K)^2)`.

use super::thin_film::{Jac, K};

/// Factors of `diag(mass) shift - J` for the layer law's Jacobian.
#[derive(Debug, Clone)]
pub(crate) struct LawLu {
    nodes: usize,
    /// Border size (`K`, or 0 for the field block alone).
    kb: usize,
    /// The assembled matrix, `m x m` row-major (the law rows stay original).
    a: Vec<f64>,
    /// Eliminations `(row, node, multiplier)`: `row -= multiplier * law row of node`.
    mult: Vec<(usize, usize, f64)>,
    /// LU of the reduced matrix (rows: volume rows then border; columns:
    /// pressures then border), row-major, with its row permutation.
    red: Vec<f64>,
    perm: Vec<usize>,
}

impl LawLu {
    /// Work space for `nodes` nodes and a border of `kb` unknowns (`K` or 0).
    pub fn new(nodes: usize, kb: usize) -> Self {
        let m = 2 * nodes + kb;
        let r = nodes + kb;
        Self {
            nodes,
            kb,
            a: vec![0.0; m * m],
            mult: Vec::new(),
            red: vec![0.0; r * r],
            perm: vec![0; r],
        }
    }

    fn m(&self) -> usize {
        2 * self.nodes + self.kb
    }

    /// Index of reduced unknown `k` in the full vector (`P_k`, then border).
    fn col(&self, k: usize) -> usize {
        if k < self.nodes {
            2 * k
        } else {
            self.nodes + k
        }
    }

    /// Index of reduced equation `k` in the full system (volume rows, then border).
    fn row(&self, k: usize) -> usize {
        if k < self.nodes {
            2 * k + 1
        } else {
            self.nodes + k
        }
    }

    /// Factor `diag(mass) shift - J` (`mass` has `m` entries). `false` if singular.
    pub fn factor(&mut self, jac: &Jac, mass: &[f64], shift: f64) -> bool {
        let (nodes, kb) = (self.nodes, self.kb);
        let n = 2 * nodes;
        let m = self.m();
        let a = &mut self.a;
        a.iter_mut().for_each(|v| *v = 0.0);
        for node in 0..nodes {
            for r in 0..2 {
                for c in 0..2 {
                    let q = 4 * node + 2 * r + c;
                    let (row, col) = (2 * node + r, 2 * node + c);
                    a[row * m + col] -= jac.di[q];
                    if node > 0 {
                        a[row * m + col - 2] -= jac.lo[q];
                    }
                    if node + 1 < nodes {
                        a[row * m + col + 2] -= jac.up[q];
                    }
                }
            }
        }
        for i in 0..nodes {
            let row = &mut a[2 * i * m..2 * i * m + m];
            for j in 0..nodes {
                row[2 * j] -= jac.law_p[i * nodes + j];
            }
        }
        if kb > 0 {
            for i in 0..n {
                for k in 0..K {
                    a[i * m + n + k] = -jac.b[k * n + i];
                    a[(n + k) * m + i] = -jac.c[k * n + i];
                }
            }
            for r in 0..K {
                for k in 0..K {
                    a[(n + r) * m + n + k] = -jac.d[r * K + k];
                }
            }
        }
        for i in 0..m {
            a[i * m + i] += mass[i] * shift;
        }
        // eliminate d_i with the law row of node i
        self.mult.clear();
        for i in 0..nodes {
            let (pr, pc) = (2 * i, 2 * i + 1);
            let piv = a[pr * m + pc];
            if !(piv.abs() > 1e-300) || !piv.is_finite() {
                return false;
            }
            for q in (1..m).filter(|&q| q % 2 == 1 || q >= n) {
                let v = a[q * m + pc];
                if v == 0.0 {
                    continue;
                }
                let l = v / piv;
                let (lo, hi) = a.split_at_mut(pr.max(q) * m);
                let (src, dst) = if pr < q {
                    (&lo[pr * m..pr * m + m], &mut hi[..m])
                } else {
                    (&hi[..m], &mut lo[q * m..q * m + m])
                };
                for (d, s) in dst.iter_mut().zip(src) {
                    *d -= l * s;
                }
                dst[pc] = 0.0;
                self.mult.push((q, i, l));
            }
        }
        // the reduced matrix and its LU with partial pivoting
        let r = nodes + kb;
        for i in 0..r {
            let ri = self.row(i);
            for j in 0..r {
                self.red[i * r + j] = self.a[ri * m + self.col(j)];
            }
        }
        lu_partial(&mut self.red, &mut self.perm, r)
    }

    /// Solve `A x = rhs` in place (`rhs` has `m` entries).
    pub fn solve(&self, x: &mut [f64]) {
        let (nodes, m) = (self.nodes, self.m());
        let r = nodes + self.kb;
        for &(q, i, l) in &self.mult {
            x[q] -= l * x[2 * i];
        }
        let mut y: Vec<f64> = (0..r).map(|k| x[self.row(k)]).collect();
        lu_apply(&self.red, &self.perm, r, &mut y);
        let law: Vec<f64> = (0..nodes).map(|i| x[2 * i]).collect();
        for k in 0..r {
            x[self.col(k)] = y[k];
        }
        for i in 0..nodes {
            let row = &self.a[2 * i * m..2 * i * m + m];
            let mut acc = law[i];
            for k in 0..r {
                let c = self.col(k);
                acc -= row[c] * y[k];
            }
            x[2 * i + 1] = acc / row[2 * i + 1];
        }
    }
}

/// In-place LU with partial pivoting of an `r x r` row-major matrix.
fn lu_partial(a: &mut [f64], perm: &mut [usize], r: usize) -> bool {
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    let scale = a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for k in 0..r {
        let (mut best, mut piv) = (k, a[k * r + k].abs());
        for i in k + 1..r {
            let v = a[i * r + k].abs();
            if v > piv {
                best = i;
                piv = v;
            }
        }
        if !(piv > 1e-300 * scale.max(1e-300)) || !piv.is_finite() {
            return false;
        }
        if best != k {
            for j in 0..r {
                a.swap(k * r + j, best * r + j);
            }
            perm.swap(k, best);
        }
        let d = a[k * r + k];
        let (top, bottom) = a.split_at_mut((k + 1) * r);
        let pivot_row = &top[k * r..];
        for row in bottom.chunks_exact_mut(r) {
            let l = row[k] / d;
            row[k] = l;
            if l != 0.0 {
                for (x, p) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                    *x -= l * p;
                }
            }
        }
    }
    true
}

/// Solve with the factors of [`lu_partial`] in place.
fn lu_apply(a: &[f64], perm: &[usize], r: usize, b: &mut [f64]) {
    let pb: Vec<f64> = perm.iter().map(|&p| b[p]).collect();
    b.copy_from_slice(&pb);
    for i in 0..r {
        let mut acc = b[i];
        for j in 0..i {
            acc -= a[i * r + j] * b[j];
        }
        b[i] = acc;
    }
    for i in (0..r).rev() {
        let mut acc = b[i];
        for j in i + 1..r {
            acc -= a[i * r + j] * b[j];
        }
        b[i] = acc / a[i * r + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The elimination and LU solve a random layer-structured bordered system.
    #[test]
    fn law_lu_matches_dense_product() {
        let nodes = 6;
        let n = 2 * nodes;
        let f = |a: usize, b: usize| ((a * 17 + b * 5) as f64 * 0.37).sin();
        let mut jac = Jac::zeros_blocks(nodes, 2);
        jac.law_p = (0..nodes * nodes)
            .map(|q| f(q, 1) + if q % (nodes + 1) == 0 { -3.0 } else { 0.0 })
            .collect();
        for i in 0..nodes {
            let q = 4 * i;
            jac.di[q + 1] = 1.0 + 0.1 * i as f64; // law row: d_i only
            for k in 2..4 {
                jac.di[q + k] = f(i, k) - if k == 3 { 2.0 } else { 0.0 };
                if i > 0 {
                    jac.lo[q + k] = 0.3 * f(i, k + 7);
                }
                if i + 1 < nodes {
                    jac.up[q + k] = 0.3 * f(i, k + 11);
                }
            }
            for k in 0..K {
                jac.b[k * n + 2 * i] = 0.1 * f(i, k + 20);
                jac.b[k * n + 2 * i + 1] = 0.1 * f(i, k + 30);
                jac.c[k * n + 2 * i] = 0.1 * f(i, k + 40);
                jac.c[k * n + 2 * i + 1] = 0.1 * f(i, k + 50);
            }
        }
        for r in 0..K {
            for k in 0..K {
                jac.d[r * K + k] = 0.2 * f(r, k + 60) - if r == k { 4.0 } else { 0.0 };
            }
        }
        let m = n + K;
        let mass: Vec<f64> = (0..m)
            .map(|i| if i < n && i % 2 == 0 { 0.0 } else { 0.5 })
            .collect();
        let shift = 1.3;
        let mut lu = LawLu::new(nodes, K);
        assert!(lu.factor(&jac, &mass, shift));
        let a = jac.dense();
        let x: Vec<f64> = (0..m).map(|j| (j as f64 * 0.61).cos()).collect();
        let mut r: Vec<f64> = (0..m)
            .map(|i| mass[i] * shift * x[i] - (0..m).map(|k| a[i][k] * x[k]).sum::<f64>())
            .collect();
        lu.solve(&mut r);
        for j in 0..m {
            assert!((r[j] - x[j]).abs() < 1e-11, "{j}: {} vs {}", r[j], x[j]);
        }
    }
}
