use super::{rigid_forcing, Model};
use crate::geometry::CYLINDER;
use crate::params::Params;
use crate::solve::ModelKind;

/// Eq. (tdirect) in "order-reduced" (Landau–Lifshitz) form (docs/theory.md §9):
/// the accelerations inside the O(kappa) brackets are replaced by their
/// zeroth-order (rigid-wall) values. Consistent with (tdirect) to O(kappa),
/// with no mass matrix and therefore no `m_z = 0` singularity; it keeps the
/// other nonlinear terms (e.g. `-21 Delta'^2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrderReduced {
    params: Params,
    trig: (f64, f64),
}

impl OrderReduced {
    /// The order-reduced model for these parameters.
    pub fn new(params: Params) -> Self {
        Self {
            params,
            trig: params.alpha().sin_cos(),
        }
    }
}

impl Model for OrderReduced {
    fn diagnostics(&self, state: &crate::State) -> crate::solve::Diagnostics {
        crate::pressure::diagnostics(self.params(), state)
    }
    fn kind(&self) -> ModelKind {
        ModelKind::OrderReduced
    }
    fn params(&self) -> &Params {
        &self.params
    }
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3] {
        self.accelerations(y)
    }
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3] {
        let p = &self.params;
        let a0 = rigid_forcing(p, self.trig, y);
        let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
        let d25 = d * d * d.sqrt();
        let d35 = d25 * d;
        let (k, xi, eps) = (p.kappa(), p.xi(), p.epsilon());
        let g = &CYLINDER;
        // The accelerations' parts of the brackets, the added masses of
        // (tdirect) over the brackets' prefactors.
        let (mz, ma_x, ma_t) = (
            g.normal_mass / g.normal_lift,
            g.tangential_mass / g.sliding_coupling,
            2.0 * g.tangential_mass / g.spin_coupling,
        );
        let slip = td - xd;
        [
            a0[0]
                - (g.normal_lift * k * xi)
                    * (g.squeeze * dd * dd / (d35 * d) - slip * slip / d35 - mz * a0[0] / d35),
            a0[1]
                - (g.sliding_coupling * k * eps * xi)
                    * ((g.cross * dd * xd - dd * td) / d35 + ma_x * (a0[2] - a0[1]) / d25),
            a0[2]
                - (g.spin_coupling * k * eps * xi)
                    * ((g.cross * dd * td - dd * xd) / d35 + ma_t * (a0[1] - a0[2]) / d25),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Asymptotic;
    use crate::params::{InitialState, State};
    use crate::solve::{run, Output, SolveOptions};

    /// Order reduction changes (tdirect) only at O(kappa^2): halving kappa
    /// divides the difference between the two trajectories by about 4.
    #[test]
    fn agrees_with_tdirect_to_second_order_in_kappa() {
        let diff = |kappa: f64| {
            let p = Params::new(0.5, 1.0, kappa, 0.1).unwrap();
            let init = InitialState::new(State {
                // Delta ~ 2 keeps kappa xi / Delta^(7/2), the true expansion
                // parameter, small.
                delta: 2.0,
                delta_dot: -0.2,
                x_g_dot: 3.0,
                theta_dot: 1.0,
                ..State::default()
            })
            .unwrap();
            let o = SolveOptions {
                // Up to T = 1.5, Delta >= 1: later the cylinder approaches
                // Delta_c1 and both models leave the regime kappa/Delta^(7/2) << 1.
                t_end: 1.5,
                output: Output::Uniform(16),
                ..SolveOptions::default()
            };
            let a = run(&Asymptotic::new(p), init, &o).unwrap();
            let b = run(&OrderReduced::new(p), init, &o).unwrap();
            a.trajectory
                .samples
                .iter()
                .zip(&b.trajectory.samples)
                .map(|(x, y)| (x.state.delta - y.state.delta).abs())
                .fold(0.0, f64::max)
        };
        let (d1, d2) = (diff(0.02), diff(0.01));
        let ratio = d1 / d2;
        assert!(
            d1 > 0.0 && (ratio - 4.0).abs() < 0.4,
            "{d1} {d2} ratio {ratio}"
        );
    }

    /// No mass matrix: no singular heights.
    #[test]
    fn has_no_singular_heights() {
        let p = crate::Preset::Fig4.case().params;
        assert!(OrderReduced::new(p).singular_heights().is_empty());
    }
}
