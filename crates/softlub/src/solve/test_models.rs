//! Reference problems shared by the integrators' tests.

/// Rigid-wall sedimentation (Appendix A, kappa = 0, alpha = 0) as a 2-state
/// system `[Delta, Delta']`: `Delta'' = -xi Delta' / Delta^(3/2) - 1`; states
/// with `Delta <= 0` are refused. Stiff for large xi (`xi / Delta^(3/2)`).
pub fn sedimentation(xi: f64) -> impl FnMut(f64, &[f64; 2], &mut [f64; 2]) -> bool {
    move |_t, y, dy| {
        dy[0] = y[1];
        dy[1] = -xi * y[1] / (y[0] * y[0].sqrt()) - 1.0;
        y[0] > 0.0
    }
}

/// The overdamped solution from `Delta = 1`, `Delta' = -1/xi`:
/// `Delta = u^-2`, `u = 1 + T/(2 xi)` (docs/theory.md Eq. 8.7).
pub fn sedimentation_overdamped(xi: f64, t: f64) -> f64 {
    (1.0 + t / (2.0 * xi)).powi(-2)
}

/// The same with its first inertial correction, `u += (1 - u^-3)/(2 xi^2)`
/// (from `u' = 1/(2xi) + (2xi)^-1 (6u'^2/u^4 - 2u''/u^3)`); remainder O(xi^-4).
pub fn sedimentation_corrected(xi: f64, t: f64) -> f64 {
    let u = 1.0 + t / (2.0 * xi);
    (u + (1.0 - u.powi(-3)) / (2.0 * xi * xi)).powi(-2)
}
