//! The equations of motion, each a value built from validated [`Params`].
//!
//! Every model writes Newton–Euler for the three degrees of freedom as
//! `M(Delta) * [Delta'', X_G'', Theta''] = f(state)` and returns the
//! accelerations with the mass matrix solved in closed form.
//!
//! - [`Asymptotic`]: the paper's first-order-in-kappa equations, Eq. (tdirect)
//!   (also on a thin incompressible layer, [`Asymptotic::on`]).
//! - [`KelvinVoigtAsymptotic`]: the same on a Kelvin–Voigt wall, to first
//!   order in its relaxation time.
//! - [`Rigid`]: the rigid-wall (kappa = 0) equations of Appendix A.
//! - [`OrderReduced`]: (tdirect) with the accelerations inside the O(kappa)
//!   brackets replaced by their zeroth-order values (docs/theory.md §9): the
//!   same order of accuracy, no mass matrix, no m_z = 0 singularity.

mod asymptotic;
mod kelvin_voigt;
mod order_reduced;
mod rigid;

pub(crate) use asymptotic::{a_coef as asymptotic_a, m_z as asymptotic_m_z};
pub use asymptotic::{Asymptotic, AsymptoticLanes};
pub use kelvin_voigt::KelvinVoigtAsymptotic;
pub use order_reduced::OrderReduced;
pub use rigid::Rigid;

use crate::error::Result;
use crate::params::{InitialState, Params, State};
use crate::solve::{Block, Diagnostics, ModelKind, Run, SolveOptions};

/// A zero of det M: where a block of the mass matrix is singular.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SingularHeight {
    /// Which block.
    pub block: Block,
    /// The height `Delta` at which it is singular.
    pub height: f64,
}

/// Equations of motion of the cylinder for the integrators.
///
/// State layout: `[delta, x_g, theta, delta_dot, x_g_dot, theta_dot]`.
pub trait Model: Send + Sync {
    /// Which model this is.
    fn kind(&self) -> ModelKind;
    /// Its parameters.
    fn params(&self) -> &Params;
    /// The right-hand side `f` of `M a = f` (forces, excluding the
    /// acceleration-dependent terms that make up `M`), at `Delta > 0`.
    fn forcing(&self, y: &[f64; 6]) -> [f64; 3];
    /// The accelerations `[Delta'', X_G'', Theta'']` at `Delta > 0` away from
    /// the singular heights.
    fn accelerations(&self, y: &[f64; 6]) -> [f64; 3];
    /// Zeros of det M (empty if the model has no mass matrix).
    fn singular_heights(&self) -> Vec<SingularHeight> {
        Vec::new()
    }
    /// The model's own validity diagnostics at `state` (none by default).
    fn diagnostics(&self, state: &State) -> Diagnostics {
        let _ = state;
        Diagnostics::None
    }
    /// The lag number of a viscoelastic wall at `y`, `tau max(|X_G'| /
    /// sqrt(Delta), |Delta'| / Delta)`: the relaxation time against the
    /// times the cylinder takes to cross the contact zone and to change the
    /// gap. A model expanded in small lag is valid only where it is small
    /// (run warning `large_lag` above [`crate::solve::LAG_WARN`]);
    /// `None` for models without a lag (default).
    fn lag_number(&self, y: &[f64; 6]) -> Option<f64> {
        let _ = y;
        None
    }
    /// Whether [`Model::jacobian`] is in closed form. When it is not, the
    /// stiff integrator differences the right-hand side itself, with the
    /// domain checks of the run driver (default `false`).
    fn has_jacobian(&self) -> bool {
        false
    }
    /// Jacobian `d(dy/dT)/dy` of [`Model::derivative`] at `y`, row `i`
    /// holding the derivatives of component `i`. The default is forward
    /// differences of [`Model::derivative`] (no domain checks); models that
    /// override it in closed form also return `true` from
    /// [`Model::has_jacobian`].
    fn jacobian(&self, y: &[f64; 6]) -> [[f64; 6]; 6] {
        finite_difference_jacobian(|y, dy| self.derivative(y, dy), y)
    }
    /// Full state derivative `dy/dT`.
    fn derivative(&self, y: &[f64; 6], dy: &mut [f64; 6]) {
        let a = self.accelerations(y);
        dy[0] = y[3];
        dy[1] = y[4];
        dy[2] = y[5];
        dy[3] = a[0];
        dy[4] = a[1];
        dy[5] = a[2];
    }
}

/// What the driver integrates: every model, ODE or not, behind one call.
///
/// The ODE models (every [`Model`]) are integrated by [`crate::solve::run`]
/// (DOP853, switching to RADAU5 when stiff); the full thin-film model
/// ([`crate::full::FullModel`]) by its own Rosenbrock solver on a grid.
/// [`crate::Problem::dynamics`] builds one from the problem's
/// [`ModelKind`] and [`crate::Problem::solve`] calls it: a new model is a new
/// implementation of this trait and one more variant of `ModelKind`.
pub trait Dynamics: Send + Sync {
    /// Integrate from `initial` with `opts`.
    ///
    /// # Errors
    /// Invalid options, or a failure of the solver (see each model).
    fn integrate(&self, initial: InitialState, opts: &SolveOptions) -> Result<Integrated>;
}

/// A finished integration: the run, and the pressure and gap snapshots a
/// model with a film field takes (empty for the ODE models).
#[derive(Debug, Clone)]
pub struct Integrated {
    /// The trajectory and its shape summary.
    pub run: Run,
    /// Snapshots `P(s)`, `H(s)` at the requested times (full model only).
    pub snapshots: Vec<crate::full::Snapshot>,
}

impl<M: Model> Dynamics for M {
    fn integrate(&self, initial: InitialState, opts: &SolveOptions) -> Result<Integrated> {
        Ok(Integrated {
            run: crate::solve::run(self, initial, opts)?,
            snapshots: Vec::new(),
        })
    }
}

/// Coefficients shared by the models: the zeroth-order (rigid-wall) forces of
/// Appendix A, `[f_z, f_x, f_theta]` with no kappa terms.
#[inline]
pub(crate) fn rigid_forcing(p: &Params, trig: (f64, f64), y: &[f64; 6]) -> [f64; 3] {
    let (sin_a, cos_a) = trig;
    let (d, dd, xd, td) = (y[0], y[3], y[4], y[5]);
    let sqrt_d = d.sqrt();
    let (xi, eps) = (p.xi(), p.epsilon());
    let g = &crate::geometry::CYLINDER;
    [
        -xi * dd / (d * sqrt_d) - cos_a,
        -(g.sliding_drag * eps * xi) * xd / sqrt_d + (eps / 2.0).sqrt() * sin_a,
        -(g.spin_drag * eps * xi) * td / sqrt_d,
    ]
}

/// Forward-difference Jacobian of `f` at `y` (steps `sqrt(eps max(1e-5, |y_j|))`,
/// as RADAU5 takes them), row `i` holding the derivatives of component `i`.
pub fn finite_difference_jacobian(
    f: impl Fn(&[f64; 6], &mut [f64; 6]),
    y: &[f64; 6],
) -> [[f64; 6]; 6] {
    let mut f0 = [0.0; 6];
    f(y, &mut f0);
    let mut jac = [[0.0; 6]; 6];
    let mut yp = *y;
    let mut fp = [0.0; 6];
    for j in 0..6 {
        let d = (f64::EPSILON * 1e-5f64.max(y[j].abs())).sqrt();
        yp[j] = y[j] + d;
        f(&yp, &mut fp);
        let dj = yp[j] - y[j];
        for (i, row) in jac.iter_mut().enumerate() {
            row[j] = (fp[i] - f0[i]) / dj;
        }
        yp[j] = y[j];
    }
    jac
}

/// Test helper: `m.jacobian(y)` against central differences of
/// `m.derivative` to 1e-6 relative, entry by entry. Steps `1e-5 max(|y_j|,
/// 1e-3)`: truncation ~1e-10 relative (none for the velocities, on which the
/// accelerations depend at most quadratically); an entry that cancels to near
/// zero is allowed a hundred times the differences' round-off,
/// `100 eps max|f| / h`.
#[cfg(test)]
pub(crate) fn assert_jacobian_matches_central_differences(m: &dyn Model, y: &[f64; 6]) {
    assert!(m.has_jacobian());
    let jac = m.jacobian(y);
    let mut fd = [[0.0; 6]; 6];
    for j in 0..6 {
        let h = 1e-5 * y[j].abs().max(1e-3);
        let (mut yp, mut ym) = (*y, *y);
        yp[j] += h;
        ym[j] -= h;
        let (mut fp, mut fm) = ([0.0; 6], [0.0; 6]);
        m.derivative(&yp, &mut fp);
        m.derivative(&ym, &mut fm);
        for (i, row) in fd.iter_mut().enumerate() {
            row[j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut f = [0.0; 6];
    m.derivative(y, &mut f);
    let f_max = f.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for i in 0..6 {
        for j in 0..6 {
            let h = 1e-5 * y[j].abs().max(1e-3);
            let tol = 1e-6 * fd[i][j].abs() + 100.0 * f64::EPSILON * f_max / h;
            assert!(
                (jac[i][j] - fd[i][j]).abs() <= tol,
                "J[{i}][{j}] = {} vs {} at {y:?}, {:?}",
                jac[i][j],
                fd[i][j],
                m.params()
            );
        }
    }
}
