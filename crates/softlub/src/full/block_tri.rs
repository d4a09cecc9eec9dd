//! Block-tridiagonal LU with 2 x 2 blocks (block Thomas, the 2 x 2 pivots
//! inverted exactly), for the two-field discretisations of the wall laws
//! (pressure and deflection at each node).

/// Factors of `T = diag(mass) shift - J` for a block-tridiagonal `J`
/// stored as `lo`, `di`, `up` (4 entries per node, row-major 2 x 2 blocks:
/// `lo[i]` couples node `i` to node `i - 1`, `up[i]` to node `i + 1`).
#[derive(Debug, Clone)]
pub(crate) struct BlockTri {
    nodes: usize,
    lo: Vec<f64>,  // -J_lo
    inv: Vec<f64>, // inverse pivots
    cp: Vec<f64>,  // inv(pivot_i) * (-J_up_i)
}

fn inv2(a: [f64; 4]) -> Option<[f64; 4]> {
    let det = a[0] * a[3] - a[1] * a[2];
    let scale = a.iter().map(|v| v.abs()).fold(0.0, f64::max);
    if !(det.abs() > 1e-300 * scale.max(1e-300)) || !det.is_finite() {
        return None;
    }
    Some([a[3] / det, -a[1] / det, -a[2] / det, a[0] / det])
}

fn mul2(a: &[f64], b: &[f64]) -> [f64; 4] {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
    ]
}

impl BlockTri {
    pub fn new(nodes: usize) -> Self {
        Self {
            nodes,
            lo: vec![0.0; 4 * nodes],
            inv: vec![0.0; 4 * nodes],
            cp: vec![0.0; 4 * nodes],
        }
    }

    /// Factor. `false` if a pivot block is singular.
    pub fn factor(&mut self, lo: &[f64], di: &[f64], up: &[f64], mass: &[f64], shift: f64) -> bool {
        for i in 0..self.nodes {
            let q = 4 * i;
            for k in 0..4 {
                self.lo[q + k] = -lo[q + k];
            }
            let mut a = [-di[q], -di[q + 1], -di[q + 2], -di[q + 3]];
            a[0] += mass[2 * i] * shift;
            a[3] += mass[2 * i + 1] * shift;
            if i > 0 {
                let lc = mul2(&self.lo[q..q + 4], &self.cp[q - 4..q]);
                for k in 0..4 {
                    a[k] -= lc[k];
                }
            }
            let Some(ai) = inv2(a) else {
                return false;
            };
            self.inv[q..q + 4].copy_from_slice(&ai);
            let mu = [-up[q], -up[q + 1], -up[q + 2], -up[q + 3]];
            let c = mul2(&ai, &mu);
            self.cp[q..q + 4].copy_from_slice(&c);
        }
        true
    }

    /// Solve `T x = r` in place (`r` has `2 nodes` entries).
    pub fn solve(&self, r: &mut [f64]) {
        let n = self.nodes;
        for i in 0..n {
            let q = 4 * i;
            let (mut a, mut b) = (r[2 * i], r[2 * i + 1]);
            if i > 0 {
                let (pa, pb) = (r[2 * i - 2], r[2 * i - 1]);
                a -= self.lo[q] * pa + self.lo[q + 1] * pb;
                b -= self.lo[q + 2] * pa + self.lo[q + 3] * pb;
            }
            let m = &self.inv[q..q + 4];
            r[2 * i] = m[0] * a + m[1] * b;
            r[2 * i + 1] = m[2] * a + m[3] * b;
        }
        for i in (0..n.saturating_sub(1)).rev() {
            let q = 4 * i;
            let (na, nb) = (r[2 * i + 2], r[2 * i + 3]);
            let c = &self.cp[q..q + 4];
            r[2 * i] -= c[0] * na + c[1] * nb;
            r[2 * i + 1] -= c[2] * na + c[3] * nb;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The block Thomas solve inverts a random block-tridiagonal matrix.
    #[test]
    fn block_thomas_matches_dense_product() {
        let nodes = 7;
        let f = |i: usize, k: usize, s: f64| ((i * 13 + k * 7) as f64 * s).sin();
        let (mut lo, mut di, mut up) = (vec![0.0; 28], vec![0.0; 28], vec![0.0; 28]);
        for i in 0..nodes {
            for k in 0..4 {
                lo[4 * i + k] = if i > 0 { 0.3 * f(i, k, 0.7) } else { 0.0 };
                up[4 * i + k] = if i + 1 < nodes {
                    0.3 * f(i, k, 1.3)
                } else {
                    0.0
                };
                di[4 * i + k] = f(i, k, 0.4) - if k == 0 || k == 3 { 3.0 } else { 0.0 };
            }
        }
        // the first row of each block has zero mass (algebraic), the second unit mass
        let mass: Vec<f64> = (0..2 * nodes).map(|j| (j % 2) as f64).collect();
        let shift = 1.7;
        let mut bt = BlockTri::new(nodes);
        assert!(bt.factor(&lo, &di, &up, &mass, shift));
        let x: Vec<f64> = (0..2 * nodes).map(|j| (j as f64 * 0.61).cos()).collect();
        let mut r = vec![0.0; 2 * nodes];
        for i in 0..nodes {
            for a in 0..2 {
                let row = 2 * i + a;
                let mut acc = mass[row] * shift * x[row];
                for b in 0..2 {
                    acc -= di[4 * i + 2 * a + b] * x[2 * i + b];
                    if i > 0 {
                        acc -= lo[4 * i + 2 * a + b] * x[2 * i - 2 + b];
                    }
                    if i + 1 < nodes {
                        acc -= up[4 * i + 2 * a + b] * x[2 * i + 2 + b];
                    }
                }
                r[row] = acc;
            }
        }
        bt.solve(&mut r);
        for j in 0..2 * nodes {
            assert!((r[j] - x[j]).abs() < 1e-12, "{j}: {} vs {}", r[j], x[j]);
        }
    }
}
