//! The steady lift against compliance for one wall law: full steady
//! solutions beside the law's small-compliance closed form
//! ([`super::first_order_drags`]), the data of `softlub forces --plot-lift`.

use super::WallLaw;
use crate::full::{steady_forces_on, GridOptions};

/// Steady motion at which the lift is computed: gap, sliding speed, spin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyMotion {
    /// Gap `Delta > 0`.
    pub delta: f64,
    /// Sliding speed `X_G'`.
    pub x_dot: f64,
    /// Spin `Theta'`.
    pub theta_dot: f64,
}

/// `D_perp / kappa` against `kappa` for one law.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftCurve {
    /// The law.
    pub law: WallLaw,
    /// `(kappa, D_perp / kappa)` of the full steady solutions, increasing kappa.
    pub points: Vec<(f64, f64)>,
    /// The small-compliance limit of `D_perp / kappa` (closed form).
    pub small_kappa_limit: f64,
    /// Why the curve ends before `kappa_max`, if it does (no steady
    /// solution from that compliance on).
    pub stopped: Option<String>,
}

/// The lift over compliance of `law` at `points` equally spaced compliances
/// in `(0, kappa_max]`, from the full steady thin-film solution on `grid`.
/// A compliance without a steady solution ends the curve (`stopped`).
pub fn lift_curve(
    law: &WallLaw,
    motion: SteadyMotion,
    kappa_max: f64,
    epsilon: f64,
    grid: &GridOptions,
    points: usize,
) -> LiftCurve {
    let SteadyMotion {
        delta,
        x_dot,
        theta_dot,
    } = motion;
    let lift = |k: f64| super::first_order_drags(law, delta, x_dot, theta_dot, k, epsilon).d_perp;
    // first_order_drags is affine in kappa: its slope is the limit
    let small_kappa_limit = lift(1.0) - lift(0.0);
    let mut pts = Vec::with_capacity(points);
    let mut stopped = None;
    for j in 1..=points {
        let k = kappa_max * j as f64 / points as f64;
        match steady_forces_on(law, delta, x_dot, theta_dot, k, epsilon, grid) {
            Ok(f) => pts.push((k, f.full.d_perp / k)),
            Err(e) => {
                stopped = Some(format!("no steady solution from kappa = {k}: {e}"));
                break;
            }
        }
    }
    LiftCurve {
        law: *law,
        points: pts,
        small_kappa_limit,
        stopped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Winkler at Delta = X_G' = 1, Theta' = 0: the limit is 3 pi / 8
    /// (Eq. (3drag)), and the full curve tends to it as kappa -> 0 (its first
    /// point at kappa = 1e-3 within 1 %).
    #[test]
    fn winkler_curve_tends_to_three_pi_over_eight() {
        let m = SteadyMotion {
            delta: 1.0,
            x_dot: 1.0,
            theta_dot: 0.0,
        };
        let c = lift_curve(&WallLaw::Winkler, m, 4e-3, 0.1, &GridOptions::default(), 4);
        let limit = 3.0 * std::f64::consts::PI / 8.0;
        assert!((c.small_kappa_limit - limit).abs() < 1e-12);
        assert_eq!(c.points.len(), 4);
        assert!(c.stopped.is_none());
        let (k0, l0) = c.points[0];
        assert!((k0 - 1e-3).abs() < 1e-15);
        assert!((l0 / limit - 1.0).abs() < 1e-2, "{l0} {limit}");
    }
}
