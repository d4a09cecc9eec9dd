//! Steady prescribed motion as a value: the question `softlub forces` and
//! Python's `softlub.forces()` ask, and the one document they answer with.

use serde::Serialize;

use super::{steady_forces_on, torque_free, Forces, GridOptions, SteadyForces, WallLaw};
use crate::error::Result;

/// Steady motion at a given gap, sliding speed and spin (or the torque-free
/// spin) near a wall of compliance `kappa` and law `wall`, on a grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SteadyProblem {
    /// Gap `Delta > 0`.
    pub delta: f64,
    /// Sliding speed `X_G'`.
    pub x_dot: f64,
    /// Spin `Theta'` (not used when `torque_free`).
    pub theta_dot: f64,
    /// Wall compliance `kappa >= 0`.
    pub kappa: f64,
    /// Lubrication parameter `epsilon` in `(0, 1)`.
    pub epsilon: f64,
    /// Grid nodes.
    pub n_grid: usize,
    /// Domain half-width `L` in `s = X - X_G`.
    pub half_width: f64,
    /// The wall law: its name under `wall` and its parameters beside it.
    #[serde(flatten)]
    pub wall: WallLaw,
    /// Solve for the spin at which the torque vanishes.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub torque_free: bool,
}

/// The drags of a [`SteadyProblem`]: the `softlub forces --json` document.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForcesReport {
    /// Drags of the full steady thin-film equation (`d_perp`, `d_p_par`,
    /// `d_sigma_par`).
    #[serde(flatten)]
    pub full: Forces,
    /// The first-order drags at the same motion (Eq. (3drag) for Winkler,
    /// the law's own first order otherwise).
    pub asymptotic: Forces,
    /// Largest wall deflection over the gap.
    pub deflection_ratio: f64,
    /// The torque-free spin, when it was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta_dot: Option<f64>,
    /// The question.
    pub input: SteadyProblem,
}

impl SteadyProblem {
    /// The grid of this problem.
    pub fn grid(&self) -> GridOptions {
        GridOptions {
            n_grid: self.n_grid,
            half_width: self.half_width,
            ..GridOptions::default()
        }
    }

    /// Solve: the drags at the given spin, or at the torque-free spin.
    ///
    /// # Errors
    /// As [`steady_forces_on`] and [`torque_free`] (invalid inputs name the
    /// field; no steady solution).
    pub fn solve(&self) -> Result<ForcesReport> {
        let grid = self.grid();
        let (f, spin): (SteadyForces, Option<f64>) = if self.torque_free {
            let t = torque_free(
                &self.wall,
                self.delta,
                self.x_dot,
                self.kappa,
                self.epsilon,
                &grid,
            )?;
            (t.forces, Some(t.theta_dot))
        } else {
            let f = steady_forces_on(
                &self.wall,
                self.delta,
                self.x_dot,
                self.theta_dot,
                self.kappa,
                self.epsilon,
                &grid,
            )?;
            (f, None)
        };
        Ok(ForcesReport {
            full: f.full,
            asymptotic: f.asymptotic,
            deflection_ratio: f.deflection_ratio,
            theta_dot: spin,
            input: *self,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The document has the keys of `softlub forces --json`, the law under
    /// `input.wall` with its parameters beside it, and the Winkler lift of a
    /// slow slider is 3 pi kappa / 8 (Eq. (3drag)) to O(kappa^2).
    #[test]
    fn document_keys_and_the_winkler_lift() {
        let q = SteadyProblem {
            delta: 1.0,
            x_dot: 1.0,
            theta_dot: 0.0,
            kappa: 1e-3,
            epsilon: 0.1,
            n_grid: 801,
            half_width: crate::full::DEFAULT_HALF_WIDTH,
            wall: WallLaw::KelvinVoigt { tau: 0.0 },
            torque_free: false,
        };
        let v = serde_json::to_value(q.solve().unwrap()).unwrap();
        for k in ["d_perp", "d_p_par", "d_sigma_par", "deflection_ratio"] {
            assert!(v[k].is_f64(), "{k}");
        }
        assert!(v["asymptotic"]["d_perp"].is_f64());
        assert_eq!(v["input"]["wall"], "kelvin-voigt");
        assert_eq!(v["input"]["tau"], 0.0);
        assert!(v.get("theta_dot").is_none() && v["input"].get("torque_free").is_none());
        let lift = 3.0 * std::f64::consts::PI / 8.0 * 1e-3;
        assert!((v["d_perp"].as_f64().unwrap() - lift).abs() < 1e-3 * lift + 1e-6);
        let t = SteadyProblem {
            torque_free: true,
            wall: WallLaw::Winkler,
            kappa: 0.05,
            ..q
        };
        let v = serde_json::to_value(t.solve().unwrap()).unwrap();
        assert!(v["theta_dot"].is_f64() && v["input"]["torque_free"] == true);
        assert!(v["d_sigma_par"].as_f64().unwrap().abs() < 1e-6);
    }
}
