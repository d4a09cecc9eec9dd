//! The equations of motion, each a value built from validated [`Params`].
//!
//! Every model writes Newton–Euler for the three degrees of freedom as
//! `M(Delta) * [Delta'', X_G'', Theta''] = f(state)` and returns the
//! accelerations with the mass matrix solved in closed form.
//!
//! - [`Asymptotic`]: the paper's first-order-in-kappa equations, Eq. (tdirect).
//! - [`Rigid`]: the rigid-wall (kappa = 0) equations of Appendix A.
//! - [`OrderReduced`]: (tdirect) with the accelerations inside the O(kappa)
//!   brackets replaced by their zeroth-order values (docs/theory.md §9): the
//!   same order of accuracy, no mass matrix, no m_z = 0 singularity.

mod asymptotic;
mod order_reduced;
mod rigid;

pub use asymptotic::Asymptotic;
pub(crate) use asymptotic::{a_coef as asymptotic_a, m_z as asymptotic_m_z};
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
