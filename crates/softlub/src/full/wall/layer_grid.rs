//! The `layer` wall law on the stretched grid: the influence matrix of the
//! bonded layer, computed once per run from its Fourier kernel by one FFT.
//!
//! The pressure is the piecewise-linear interpolant of its nodal values on
//! an *extended* grid: the model's nodes plus nodes beyond `+-L` (spacing
//! growing like `|s|`, as the sinh grid's), where the pressure is the rigid
//! quasi-static pressure (tiltpres), the same far field the model uses for
//! its boundary values and force tails. Beyond the extension, whose width is
//! `min(max(10 T, 2 d_L), 4 L)` (`d_L` the last grid spacing), the pressure is
//! taken as zero; the kernel decays there on the scale `T`.
//!
//! The deflection of node `i` is `d_i = kappa (P_i + (B p)_i)`: the Winkler
//! part `kappa P_i` collocated as in the one-field scheme, and the rest of the
//! kernel, `u(k) = G(k T, nu) - 1`, averaged over the node's cell (the cell of
//! the fluid-volume balance; the boundary nodes get a symmetric cell of the
//! adjacent spacing). With `u = 0` the law is exactly the Winkler scheme;
//! with `u = R k^2` (the thin-layer limit as `nu -> 1/2`) `B p` is exactly the
//! incompressible law's `-R [(P_{i+1} - P_i)/d_i - (P_i - P_{i-1})/d_{i-1}] / w_i`.
//!
//! The matrix: for a hat function `phi_j` of the extended grid,
//! `phi_j'' = sum_m c_jm delta(s - s_m)` (second divided differences), so the
//! cell average of `(g_u * phi_j)` over `[a, b]` is
//! `sum_m c_jm (S(b - s_m) - S(a - s_m)) / (b - a)`, with `S''' = g_u` the
//! third antiderivative of the real-space kernel of `u`:
//!
//! ```text
//! S(x) = -(1/pi) int_0^inf u(k) sin(k x) / k^3 dk
//! ```
//!
//! (odd; the linear part of the antiderivative is dropped, second divided
//! differences annihilate it). `S` is tabulated on a uniform grid by the
//! trapezoid rule in `k` summed with one FFT (`rustfft`), period four times
//! the largest distance needed (`S` tends to a constant on the scale `T`, so
//! the periodic images only add constants, which the differences remove),
//! and interpolated by four-point Lagrange polynomials.

use std::f64::consts::PI;

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::layer::layer_kernel;
use crate::full::forces::rigid_pressure;
use crate::full::grid::Grid;

/// Largest FFT length of the kernel table (`2^22`, 64 MB of complex numbers).
const MAX_FFT: usize = 1 << 22;

/// Tabulated `S(x)` for `x >= 0` (odd continuation).
#[derive(Debug, Clone)]
struct KernelTable {
    dx: f64,
    s: Vec<f64>,
}

impl KernelTable {
    /// Tabulate `S` on `[0, x_max]` with spacing at most `dx_max`.
    fn new(thickness: f64, nu: f64, x_max: f64, dx_max: f64) -> Self {
        let period = 4.0 * x_max;
        let m = ((period / dx_max).ceil() as usize)
            .next_power_of_two()
            .clamp(1024, MAX_FFT);
        let dx = period / m as f64;
        let dk = 2.0 * PI / period;
        let mut buf: Vec<Complex<f64>> = (0..m)
            .map(|j| {
                if j == 0 {
                    // the k = 0 end contributes a linear function of x: dropped
                    return Complex::new(0.0, 0.0);
                }
                let k = j as f64 * dk;
                let u = layer_kernel(k * thickness, nu) - 1.0;
                Complex::new(u / (k * k * k), 0.0)
            })
            .collect();
        FftPlanner::new().plan_fft_forward(m).process(&mut buf);
        let n_tab = ((x_max / dx).ceil() as usize + 4).min(m / 2);
        // X_n = sum v_m e^{-2 pi i m n / M}: Im X_n = -sum v_m sin(k_m x_n)
        let s = buf[..n_tab].iter().map(|c| dk / PI * c.im).collect();
        Self { dx, s }
    }

    /// `S(x)` by four-point Lagrange interpolation (odd in `x`).
    fn eval(&self, x: f64) -> f64 {
        let (sign, r) = if x < 0.0 {
            (-1.0, -x / self.dx)
        } else {
            (1.0, x / self.dx)
        };
        let n = self.s.len();
        let i0 = r.floor() as usize;
        if i0 + 2 >= n {
            return sign * self.s[n - 1];
        }
        let at = |i: isize| -> f64 {
            if i < 0 {
                -self.s[(-i) as usize]
            } else {
                self.s[i as usize]
            }
        };
        let t = r - i0 as f64;
        let i = i0 as isize;
        let (f0, f1, f2, f3) = (at(i - 1), at(i), at(i + 1), at(i + 2));
        // nodes at t = -1, 0, 1, 2
        let v = -f0 * t * (t - 1.0) * (t - 2.0) / 6.0
            + f1 * (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0
            - f2 * (t + 1.0) * t * (t - 2.0) / 2.0
            + f3 * (t + 1.0) * t * (t - 1.0) / 6.0;
        sign * v
    }
}

/// The discretised layer law of one grid (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LayerGrid {
    /// Nodes of the extended grid: `n_left` nodes below `-L`, the grid's
    /// nodes, then as many above `L`.
    pub nodes: Vec<f64>,
    /// Extension nodes on each side.
    pub n_left: usize,
    /// `B`, row-major: one row per grid node, one column per extended node.
    pub b: Vec<f64>,
}

impl LayerGrid {
    /// The influence matrix of a layer of thickness `thickness` (contact
    /// lengths) and Poisson ratio `nu` on `grid`.
    pub fn new(grid: &Grid, thickness: f64, nu: f64) -> Self {
        let nn = grid.len();
        let l = grid.half_width();
        let d_last = grid.d[nn - 2];
        let ext = (10.0 * thickness).max(2.0 * d_last).min(4.0 * l);
        let mut right = Vec::new();
        let mut s = l;
        while s < l + ext {
            s += d_last * s / l;
            right.push(s);
        }
        let n_left = right.len();
        let mut nodes: Vec<f64> = right.iter().rev().map(|v| -v).collect();
        nodes.extend_from_slice(&grid.s);
        nodes.extend_from_slice(&right);
        let m = nodes.len();
        let x_max = 2.0 * (nodes[m - 1] - nodes[m - 2]) + nodes[m - 1] + l + d_last;
        let h_min = grid.d.iter().cloned().fold(f64::INFINITY, f64::min);
        let table = KernelTable::new(thickness, nu, x_max, h_min / 64.0);
        // cells of the grid nodes
        let cells: Vec<(f64, f64)> = (0..nn)
            .map(|i| {
                if i == 0 {
                    (grid.s[0] - 0.5 * grid.d[0], grid.s[0] + 0.5 * grid.d[0])
                } else if i == nn - 1 {
                    let h = grid.d[nn - 2];
                    (grid.s[i] - 0.5 * h, grid.s[i] + 0.5 * h)
                } else {
                    (grid.sf[i - 1], grid.sf[i])
                }
            })
            .collect();
        // hat functions of the extended grid, with a phantom node of equal
        // spacing beyond each end (where the pressure is zero)
        let pos = |j: isize| -> f64 {
            if j < 0 {
                2.0 * nodes[0] - nodes[1]
            } else if j as usize >= m {
                2.0 * nodes[m - 1] - nodes[m - 2]
            } else {
                nodes[j as usize]
            }
        };
        let mut b = vec![0.0; nn * m];
        let mut e = vec![0.0; m + 2]; // E_i at phantom-left, nodes, phantom-right
        for (i, &(a, bb)) in cells.iter().enumerate() {
            let w = bb - a;
            for (q, ev) in e.iter_mut().enumerate() {
                let x = pos(q as isize - 1);
                *ev = (table.eval(bb - x) - table.eval(a - x)) / w;
            }
            let row = &mut b[i * m..(i + 1) * m];
            for (j, r) in row.iter_mut().enumerate() {
                let ji = j as isize;
                let (xl, xc, xr) = (pos(ji - 1), pos(ji), pos(ji + 1));
                let (hl, hr) = (xc - xl, xr - xc);
                *r = e[j] / hl - (1.0 / hl + 1.0 / hr) * e[j + 1] + e[j + 2] / hr;
            }
        }
        Self { nodes, n_left, b }
    }

    /// Number of extended nodes (columns of `B`).
    pub fn cols(&self) -> usize {
        self.nodes.len()
    }

    /// The extended pressure: the rigid pressure of the rigid-body state `y`
    /// at the extension nodes, `p` (all grid nodes) in between.
    pub fn extended(&self, p: &[f64], y: &[f64], out: &mut Vec<f64>) {
        let nn = p.len();
        out.clear();
        let rigid = |s: f64| rigid_pressure(s, y[0], y[3], y[4], y[5]);
        out.extend(self.nodes[..self.n_left].iter().map(|&s| rigid(s)));
        out.extend_from_slice(p);
        out.extend(self.nodes[self.n_left + nn..].iter().map(|&s| rigid(s)));
    }

    /// `(B p)_i` for grid node `i` and extended pressure `p_ext`.
    pub fn apply_row(&self, i: usize, p_ext: &[f64]) -> f64 {
        let m = self.cols();
        self.b[i * m..(i + 1) * m]
            .iter()
            .zip(p_ext)
            .map(|(b, p)| b * p)
            .sum()
    }

    /// `B` entry of grid node `i` and grid node `j` (as columns).
    pub fn grid_entry(&self, i: usize, j: usize) -> f64 {
        self.b[i * self.cols() + self.n_left + j]
    }

    /// The deflection per unit kappa of grid node `i` under the rigid
    /// pressure of `y` everywhere (the boundary nodes' deflection).
    pub fn rigid_deflection(&self, i: usize, y: &[f64], buf: &mut Vec<f64>) -> f64 {
        buf.clear();
        buf.extend(
            self.nodes
                .iter()
                .map(|&s| rigid_pressure(s, y[0], y[3], y[4], y[5])),
        );
        buf[self.n_left + i] + self.apply_row(i, buf)
    }
}

/// First-order (small-compliance) steady lift of the layer law per unit
/// kappa, `D_perp / kappa = int (3 s delta0 P0_s / h - 6 W s delta0 / h^3) ds`
/// with `delta0 = K[P0]`, by Parseval in Fourier space:
/// `(W^2 / pi) int_0^inf G(k T, nu) k^2 F1 (4 Delta F3 - 3 F2) dk`, `F_n` the
/// transform of `h^-n`, `h = Delta + s^2` (`a = sqrt(Delta)`):
/// `F1 = (pi/a) e^(-ak)`, `F2 = (pi/(2a^3)) (1 + ak) e^(-ak)`,
/// `F3 = (pi/(8a^5)) (3 + 3ak + a^2 k^2) e^(-ak)`. Simpson's rule to
/// `k = 60 / a` (the integrand decays like `e^(-3ak)`).
pub fn layer_first_order_lift(delta: f64, w: f64, kernel: impl Fn(f64) -> f64) -> f64 {
    let a = delta.sqrt();
    let n = 6000;
    let k_max = 60.0 / a;
    let hk = k_max / n as f64;
    let f = |k: f64| -> f64 {
        let e = (-a * k).exp();
        let f1 = PI / a * e;
        let f2 = PI / (2.0 * a.powi(3)) * (1.0 + a * k) * e;
        let f3 = PI / (8.0 * a.powi(5)) * (3.0 + 3.0 * a * k + a * a * k * k) * e;
        kernel(k) * k * k * f1 * (4.0 * delta * f3 - 3.0 * f2)
    };
    let mut sum = f(0.0) + f(k_max);
    for j in 1..n {
        sum += if j % 2 == 1 { 4.0 } else { 2.0 } * f(j as f64 * hk);
    }
    w * w / PI * sum * hk / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::full::grid::GridOptions;

    /// With `G = 1` the Parseval quadrature is Eq. (3drag)'s `3 pi W^2 / (8 Delta^(7/2))`;
    /// with `G = 1 + R k^2` it adds `R 45 pi W^2 / (16 Delta^(9/2))`, the incompressible
    /// lift (docs/wall-laws.md, exact rational arithmetic).
    #[test]
    fn first_order_lift_reproduces_the_local_laws() {
        for (delta, w) in [(1.0, 1.0), (0.5, -2.0)] {
            let win = 3.0 * PI * w * w / (8.0 * f64::powf(delta, 3.5));
            let inc = 45.0 * PI * w * w / (16.0 * f64::powf(delta, 4.5));
            let a = layer_first_order_lift(delta, w, |_| 1.0);
            assert!((a / win - 1.0).abs() < 1e-10, "{a} vs {win}");
            let r = 0.3;
            let b = layer_first_order_lift(delta, w, |k| 1.0 + r * k * k);
            assert!((b / (win + r * inc) - 1.0).abs() < 1e-10, "{b}");
        }
    }

    fn grid(n: usize) -> Grid {
        Grid::new(&GridOptions {
            n_grid: n,
            ..GridOptions::default()
        })
        .unwrap()
    }

    /// A thin compressible layer has a vanishing non-Winkler part (`B -> 0`
    /// like `T^2`); a thin layer near `nu = 1/2` has `B p` equal to the
    /// incompressible stencil times `R = (lambda + 2 mu) T^2 / (3 mu)` up to
    /// the kernel's `O((kT)^2)` and `O(1/R)` remainders.
    #[test]
    fn influence_matrix_limits() {
        let g = grid(41);
        let p: Vec<f64> = g.s.iter().map(|s| 1.0 / (1.0 + s * s)).collect();
        let y = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]; // zero rigid pressure beyond L
        let mut pe = Vec::new();
        let mut norm = |t: f64, nu: f64| {
            let lg = LayerGrid::new(&g, t, nu);
            lg.extended(&p, &y, &mut pe);
            (1..g.len() - 1)
                .map(|i| lg.apply_row(i, &pe).abs())
                .fold(0.0, f64::max)
        };
        let (b1, b2) = (norm(0.02, 0.3), norm(0.01, 0.3));
        assert!(b1 < 1e-3, "{b1}");
        assert!((b1 / b2 - 4.0).abs() < 0.1, "O(T^2): {}", b1 / b2);
        let (t, nu) = (0.02, 0.5 - 1e-6);
        let r = 2.0 * (1.0 - nu) / (1.0 - 2.0 * nu) * t * t / 3.0;
        let lg = LayerGrid::new(&g, t, nu);
        lg.extended(&p, &y, &mut pe);
        for i in [10, 20, 30] {
            let pss = ((p[i + 1] - p[i]) / g.d[i] - (p[i] - p[i - 1]) / g.d[i - 1]) / g.w[i];
            let want = -r * pss;
            let got = lg.apply_row(i, &pe);
            assert!((got / want - 1.0).abs() < 2e-2, "node {i}: {got} vs {want}");
        }
    }
}
