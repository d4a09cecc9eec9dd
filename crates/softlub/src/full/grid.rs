//! The stretched grid in the moving coordinate `s = X - X_G` on `[-L, L]`.
//!
//! Nodes are `s_i = c sinh(a xi_i)` with `xi_i` uniform in `[-1, 1]`,
//! `c` the core width (the contact half-width `sqrt(Delta)` is about 1) and
//! `a = asinh(L / c)`, so that the spacing is about `2 c a / (N - 1)` in the
//! contact zone and grows like `|s|` in the far field, where the pressure
//! varies on the scale `|s|` itself. The mapping is smooth, so the centred
//! finite-volume scheme stays second-order accurate in `1/N`.

use crate::error::{check, Error, Result};

/// Default number of grid nodes. With [`DEFAULT_HALF_WIDTH`] the terminal
/// `Delta` and `X_G'` of the Fig. 5 runs (t_end 50) are within 4e-4 of the
/// grid-converged values, Fig. 2's `Delta(100)` within 1.7e-3
/// (docs/full-model.md, convergence against cost).
pub const DEFAULT_N_GRID: usize = 201;
/// Default domain half-width: the far field beyond it is the rigid
/// quasi-static pressure with analytic force tails; `L = 20` instead of 40
/// changes the Fig. 5 terminal state by 3e-5 (docs/full-model.md) and puts
/// the nodes where the error is made.
pub const DEFAULT_HALF_WIDTH: f64 = 20.0;

/// Grid size and domain of the full thin-film model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridOptions {
    /// Number of grid nodes `N`, boundary nodes included. Default 201.
    pub n_grid: usize,
    /// Domain half-width `L` in `s`. Default 20.
    pub half_width: f64,
    /// Core width `c` of the sinh stretching. Default 1.
    pub core_width: f64,
}

impl Default for GridOptions {
    fn default() -> Self {
        Self {
            n_grid: DEFAULT_N_GRID,
            half_width: DEFAULT_HALF_WIDTH,
            core_width: 1.0,
        }
    }
}

impl GridOptions {
    /// Validate the fields.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `n_grid` (< 11 or > 10^6),
    /// `half_width` (<= 2) or `core_width` (outside `(0, half_width]`).
    pub fn validate(&self) -> Result<()> {
        if !(11..=1_000_000).contains(&self.n_grid) {
            return Err(Error::InvalidParameter {
                field: "n_grid",
                value: self.n_grid as f64,
                allowed: "[11, 1e6]",
            });
        }
        check("half_width", self.half_width, "(2, inf)", |l| l > 2.0)?;
        let l = self.half_width;
        check("core_width", self.core_width, "(0, half_width]", |c| {
            c > 0.0 && c <= l
        })?;
        Ok(())
    }
}

/// Nodes, faces and quadrature weights of a stretched grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Node positions `s_0 = -L < ... < s_{N-1} = L` (mirror-symmetric).
    pub s: Vec<f64>,
    /// Face positions `(s_i + s_{i+1}) / 2`, `N - 1` of them.
    pub sf: Vec<f64>,
    /// Face spacings `s_{i+1} - s_i`, `N - 1` of them.
    pub d: Vec<f64>,
    /// Trapezoid weights at the nodes (cell volumes `(s_{i+1} - s_{i-1})/2`
    /// at interior nodes).
    pub w: Vec<f64>,
    /// `s_f^2` at the faces (the rigid gap without `Delta`).
    pub(crate) sf2: Vec<f64>,
    /// `1 / (12 d_f)`: the face conductance factor of the flux.
    pub(crate) r12d: Vec<f64>,
}

impl Grid {
    /// Build the grid.
    ///
    /// # Errors
    /// As [`GridOptions::validate`].
    pub fn new(opts: &GridOptions) -> Result<Self> {
        opts.validate()?;
        let n = opts.n_grid;
        let (l, c) = (opts.half_width, opts.core_width);
        let a = (l / c).asinh();
        let mut s = vec![0.0; n];
        for i in 0..n {
            let j = n - 1 - i;
            if i > j {
                s[i] = -s[j];
                continue;
            }
            let xi = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            s[i] = if i == j { 0.0 } else { c * (a * xi).sinh() };
        }
        s[0] = -l;
        s[n - 1] = l;
        let sf: Vec<f64> = s.windows(2).map(|p| 0.5 * (p[0] + p[1])).collect();
        let d: Vec<f64> = s.windows(2).map(|p| p[1] - p[0]).collect();
        let mut w = vec![0.0; n];
        for (i, di) in d.iter().enumerate() {
            w[i] += 0.5 * di;
            w[i + 1] += 0.5 * di;
        }
        let sf2 = sf.iter().map(|x| x * x).collect();
        let r12d = d.iter().map(|x| 1.0 / (12.0 * x)).collect();
        Ok(Self {
            s,
            sf,
            d,
            w,
            sf2,
            r12d,
        })
    }

    /// Number of nodes `N`.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Never empty (at least 11 nodes); present for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Domain half-width `L`.
    pub fn half_width(&self) -> f64 {
        self.s[self.s.len() - 1]
    }

    /// Smallest spacing (at the centre).
    pub fn min_spacing(&self) -> f64 {
        self.d.iter().cloned().fold(f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_symmetric_and_spans_domain() {
        let g = Grid::new(&GridOptions {
            n_grid: 101,
            half_width: 40.0,
            core_width: 1.0,
        })
        .unwrap();
        assert_eq!(g.s[0], -40.0);
        assert_eq!(g.s[100], 40.0);
        assert_eq!(g.s[50], 0.0);
        for i in 0..101 {
            assert_eq!(g.s[i], -g.s[100 - i]);
        }
        let total: f64 = g.w.iter().sum();
        assert!((total - 80.0).abs() < 1e-12);
        // centre spacing 2 a / (N - 1) with a = asinh(40)
        let expect = 2.0 * 40f64.asinh() / 100.0;
        assert!((g.min_spacing() - expect).abs() / expect < 2e-3);
    }

    #[test]
    fn bad_grid_options_name_the_field() {
        let e = GridOptions {
            n_grid: 3,
            ..GridOptions::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("n_grid"));
        let e = GridOptions {
            half_width: 1.0,
            ..GridOptions::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("half_width"));
    }
}
