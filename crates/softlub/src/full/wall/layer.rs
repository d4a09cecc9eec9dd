//! The exact Fourier kernel of a bonded linear-elastic layer of any
//! thickness and Poisson ratio under plane strain (the response a non-local
//! `layer` wall law convolves the pressure with).
//!
//! A layer `0 < z < h_s` (shear modulus `mu`, Poisson ratio `nu`, Lamé `lambda`)
//! bonded to a rigid substrate at `z = 0`, loaded at `z = h_s` by a normal
//! pressure `p = p_k cos(k x)` and no shear. With `u_x = U(z) sin(k x)`,
//! `u_z = W(z) cos(k x)` the Navier equations become the constant-coefficient
//! system (`'` = d/dz)
//!
//! ```text
//! mu U''           = (lambda + 2 mu) k^2 U - (lambda + mu) k W'
//! (lambda + 2 mu) W'' = mu k^2 W + (lambda + mu) k U'
//! ```
//!
//! with `U = W = 0` at `z = 0`, and at `z = h_s` no shear `U' + k W = 0` and
//! `lambda (W' - k U) + 2 mu W' = -p_k`. Its solution is `Y(h_s) = exp(A h_s) Y(0)`,
//! `Y = (U, W, U', W')`, `Y(0) = (0, 0, a, b)`: two linear conditions for
//! `(a, b)`. The surface moves away from the cylinder by `-W(h_s) = C(k) p_k`.
//! In units of the thin compressible compliance `h_s / (lambda + 2 mu)`,
//! `G(t, nu) = (lambda + 2 mu) C(k) / h_s` with `t = k h_s`, and in the paper's
//! scaling the deflection is `d_k = kappa G(k T, nu) P_k` (`T = h_s / l`,
//! `kappa` the Winkler compliance).
//!
//! The system solved in closed form (its exponentials are `e^(+-kz)`, `z e^(+-kz)`)
//! gives the classical bonded-layer compliance, with `t = k h_s`,
//!
//! ```text
//! mu C / h_s = ((1 - nu) / t) ((3 - 4 nu) sinh 2t - 2t) / ((3 - 4 nu) cosh 2t + 2 t^2 + 5 - 12 nu + 8 nu^2),
//! ```
//!
//! which [`layer_kernel_mu`] evaluates; the matrix exponential of the
//! system agrees with it to 1e-10 for `nu <= 0.49` (tested) but loses its
//! digits as `nu -> 1/2` (entries of order `lambda / mu`), where the closed
//! form stays exact. Limits (tested):
//!
//! - thin layer, `t -> 0`: `G -> 1` (the Winkler law `d = kappa P`);
//! - thin layer, `nu -> 1/2`: `mu C -> h_s t^2 / 3`, i.e. `d = -kappa_inc P_XX`
//!   with `kappa_inc = kappa (lambda + 2 mu) T^2 / (3 mu)` (the incompressible law);
//! - thick layer, `t -> inf`: `C -> (1 - nu) / (mu k)`, the half-space
//!   `2 (1 - nu^2) / (E k)`.

/// `exp(M)` of a 4 x 4 matrix by scaling and squaring with a Taylor series.
#[cfg(test)]
fn expm4(m: [[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let norm = m
        .iter()
        .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut sq = 0;
    let mut scale = 1.0;
    while norm * scale > 0.25 {
        scale *= 0.5;
        sq += 1;
    }
    let a: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] * scale));
    let mul = |x: &[[f64; 4]; 4], y: &[[f64; 4]; 4]| -> [[f64; 4]; 4] {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..4).map(|k| x[i][k] * y[k][j]).sum()))
    };
    let mut term: [[f64; 4]; 4] =
        std::array::from_fn(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))));
    let mut sum = term;
    for n in 1..20 {
        term = mul(&term, &a);
        for i in 0..4 {
            for j in 0..4 {
                term[i][j] /= n as f64;
                sum[i][j] += term[i][j];
            }
        }
    }
    for _ in 0..sq {
        sum = mul(&sum, &sum);
    }
    sum
}

/// Half-space value of [`layer_kernel`], `2 (1 - nu)^2 / ((1 - 2 nu) t)`.
pub fn half_space_kernel(t: f64, nu: f64) -> f64 {
    2.0 * (1.0 - nu) * (1.0 - nu) / ((1.0 - 2.0 * nu) * t)
}

/// Compliance kernel `mu C(k) / h_s` of the bonded layer at `t = k h_s`
/// (shear-modulus units, finite as `nu -> 1/2`), by the closed form of the
/// module documentation.
pub fn layer_kernel_mu(t: f64, nu: f64) -> f64 {
    let t = t.abs();
    if t > 18.0 {
        // half-space to relative 1e-13 (the layer's correction is O(t^2 e^(-2t)))
        return (1.0 - nu) / t;
    }
    let x = 2.0 * t;
    // sinh(x) - x without cancellation at small x
    // (sinh(x) - x) / t without cancellation (or division by zero) at small x
    let sh_minus_over_t = if x < 0.5 {
        let x2 = x * x;
        x2 / 3.0 * (1.0 + x2 / 20.0 * (1.0 + x2 / 42.0 * (1.0 + x2 / 72.0 * (1.0 + x2 / 110.0))))
    } else {
        (x.sinh() - x) / t
    };
    let a = 3.0 - 4.0 * nu;
    // ((3 - 4 nu) sinh 2t - 2t) / t
    let num_over_t = a * sh_minus_over_t + 4.0 * (1.0 - 2.0 * nu);
    let den = a * x.cosh() + 2.0 * t * t + 5.0 - 12.0 * nu + 8.0 * nu * nu;
    (1.0 - nu) * num_over_t / den
}

/// `mu C / h_s` from the matrix exponential of the Navier system (the
/// derivation; a check of the closed form away from `nu = 1/2`).
#[cfg(test)]
fn layer_kernel_mu_expm(t: f64, nu: f64) -> f64 {
    let t = t.abs();
    let lam = 2.0 * nu / (1.0 - 2.0 * nu); // lambda / mu
    if t < 1e-12 {
        return 1.0 / (lam + 2.0);
    }
    let a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [t * t * (lam + 2.0), 0.0, 0.0, -(lam + 1.0) * t],
        [0.0, t * t / (lam + 2.0), (lam + 1.0) * t / (lam + 2.0), 0.0],
    ];
    let e = expm4(a);
    // Y(1) = E (0, 0, a, b): rows U, W, U', W'
    let row = |r: usize| (e[r][2], e[r][3]);
    let (u, w, up, wp) = (row(0), row(1), row(2), row(3));
    // shear: U' + t W = 0 ; normal: lam (W' - t U) + 2 W' = -1
    let m11 = up.0 + t * w.0;
    let m12 = up.1 + t * w.1;
    let m21 = (lam + 2.0) * wp.0 - lam * t * u.0;
    let m22 = (lam + 2.0) * wp.1 - lam * t * u.1;
    let det = m11 * m22 - m12 * m21;
    let (ca, cb) = (m12 / det, -m11 / det); // solution of [m11 m12; m21 m22] (a, b) = (0, -1)
    -(w.0 * ca + w.1 * cb)
}

/// The layer kernel `G(t, nu)` in units of the thin compressible compliance
/// (`G(0, nu) = 1`), `nu` in `(-1, 1/2)`.
pub fn layer_kernel(t: f64, nu: f64) -> f64 {
    let lam = 2.0 * nu / (1.0 - 2.0 * nu);
    (lam + 2.0) * layer_kernel_mu(t, nu)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A thin compressible layer is the Winkler wall: G -> 1 as t -> 0, with
    /// an O(t^2) correction (which vanishes at nu = 0: there G - 1 = O(t^4)).
    #[test]
    fn thin_compressible_layer_is_winkler() {
        let g0 = layer_kernel(1e-2, 0.0);
        assert!((g0 - 1.0).abs() < 1e-6, "nu = 0: {g0}");
        for nu in [0.3, 0.45] {
            let (g1, g2) = (layer_kernel(1e-2, nu), layer_kernel(2e-2, nu));
            assert!((g1 - 1.0).abs() < 1e-2, "nu {nu}: {g1}");
            let ratio = (g2 - 1.0) / (g1 - 1.0);
            assert!((ratio - 4.0).abs() < 0.05, "nu {nu}: O(t^2) ratio {ratio}");
        }
    }

    /// A thin layer tends to the incompressible law as nu -> 1/2:
    /// mu C / h_s -> t^2 / 3.
    #[test]
    fn thin_layer_tends_to_incompressible() {
        let t = 1e-2;
        // the compressible part (1 - 2 nu) / (2 (1 - nu)) of mu C / h_s is what is left
        for (nu, tol) in [(0.5 - 1e-7, 1e-2), (0.5 - 1e-8, 2e-3)] {
            let k = layer_kernel_mu(t, nu);
            let rel = k / (t * t / 3.0) - 1.0;
            assert!(rel.abs() < tol, "nu {nu}: {rel}");
        }
    }

    /// A thick layer is the half-space, C = 2 (1 - nu^2) / (E k), with an
    /// exponentially small correction; the switch to the half-space formula
    /// at t = 18 is continuous.
    #[test]
    fn closed_form_is_the_matrix_exponential() {
        for nu in [0.0, 0.3, 0.45, 0.49] {
            for t in [1e-3, 0.05, 0.3, 1.0, 3.0, 10.0, 17.9] {
                let (a, b) = (layer_kernel_mu(t, nu), layer_kernel_mu_expm(t, nu));
                assert!((a / b - 1.0).abs() < 1e-10, "nu {nu} t {t}: {a} vs {b}");
            }
        }
    }

    /// Near `nu = 1/2` the closed form keeps the incompressible limit at
    /// every `t`: `mu C / h_s -> t^2/3` for `t -> 0`, smooth in `nu` at `t = 3`.
    #[test]
    fn closed_form_is_smooth_near_incompressibility() {
        let (a, b) = (
            layer_kernel_mu(3.0, 0.5 - 1e-6),
            layer_kernel_mu(3.0, 0.5 - 1e-9),
        );
        assert!((a / b - 1.0).abs() < 1e-5, "{a} {b}");
        let k = layer_kernel_mu(1e-3, 0.5 - 1e-12);
        assert!((k / (1e-6 / 3.0) - 1.0).abs() < 1e-4, "{k}");
    }

    #[test]
    fn thick_layer_is_the_half_space() {
        for nu in [0.2, 0.49] {
            for t in [8.0, 12.0, 17.9] {
                let rel = layer_kernel(t, nu) / half_space_kernel(t, nu) - 1.0;
                assert!(
                    rel.abs() < (50.0 * t * t * (-2.0 * t).exp()).max(1e-9),
                    "nu {nu} t {t}: {rel}"
                );
            }
            let rel = layer_kernel(17.99, nu) / half_space_kernel(17.99, nu) - 1.0;
            assert!(rel.abs() < 1e-9, "continuity at the switch: {rel}");
        }
    }
}
