//! The full thin-film model: the pressure as a field, no expansion in the
//! wall compliance kappa (docs/theory.md §10).
//!
//! The paper expands the thin-film equation (eqgen3) to first order in kappa;
//! that expansion creates the acceleration-dependent drags of Eq. (3drag),
//! the mass matrix of (tdirect) and its singular heights (crit). This module
//! keeps the term `kappa P_T` exactly: the pressure `P(s, T)` on a stretched
//! grid in `s = X - X_G` is integrated together with the three rigid-body
//! degrees of freedom,
//!
//! ```text
//! Delta''  = (2 xi / (3 pi)) D_perp - cos(alpha)
//! X_G''    = (sqrt(2 eps) xi / (3 pi)) (D_p_par + D_sigma_par) + sqrt(eps/2) sin(alpha)
//! Theta''  = (2 sqrt(2 eps) xi / (3 pi)) D_sigma_par
//! ```
//!
//! with the drags (dragp), (drags) computed from the actual pressure (and
//! analytic far-field tails). At `kappa = 0` these are exactly the paper's
//! zeroth-order equations (Appendix A).
//!
//! - [`run`]: a trajectory ([`FullRun`]), same [`Trajectory`](crate::solve::Trajectory)
//!   type as the asymptotic model, plus pressure/gap snapshots.
//! - [`steady_forces`]: the drags for steady prescribed motion at any kappa.
//!
//! # Example
//! ```
//! use softlub::full::{self, FullOptions, InitialPressure};
//! use softlub::solve::{Output, SolveOptions};
//! let case = softlub::Preset::Fig2.case();
//! let opts = SolveOptions { t_end: 1.0, output: Output::Uniform(11), ..SolveOptions::default() };
//! let fo = FullOptions { n_grid: 101, initial_pressure: InitialPressure::QuasiStatic,
//!                        ..FullOptions::default() };
//! let r = full::run(&case.params, case.initial, &opts, &fo)?;
//! assert_eq!(r.trajectory.stop.reason.name(), "end_time");
//! assert!(r.trajectory.samples.last().unwrap().state.delta < 1.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

// Index loops mirror the stencil formulas; `!(x > 0.0)` deliberately rejects NaN.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

mod block_tri;
mod dynamics;
mod forces;
mod grid;
mod law_lu;
mod rosenbrock;
mod solver;
pub(crate) mod steady;
mod steady_problem;
mod thin_film;
mod torque_free;
mod two_field;
pub mod wall;

pub use dynamics::FullModel;
pub use forces::{rigid_pressure, Forces};
pub use grid::{Grid, GridOptions, DEFAULT_HALF_WIDTH, DEFAULT_N_GRID};
pub use solver::{run, write_snapshots_csv, write_snapshots_to, Breakdown, FullRun, Snapshot};
pub use steady::{
    steady_forces, steady_forces_on, terminal_sliding, terminal_sliding_on, SteadyForces,
    TerminalSliding,
};
pub use steady_problem::{ForcesReport, SteadyProblem};
pub use torque_free::{torque_free, torque_free_small_compliance, TorqueFree};
pub use two_field::FRONT_RATIO;
pub use wall::WallLaw;

use crate::error::{check, Result};

/// The loosest relative tolerance the full model integrates with by default
/// (see [`FullOptions::rtol`]).
pub const DEFAULT_RTOL_FLOOR: f64 = 1e-4;

/// Initial pressure field of a full-model run (`zero`, `quasi-static` in configs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialPressure {
    /// `P(s, 0) = 0`: an undeformed wall (default). With tangential motion or
    /// spin this adds an O(kappa) initial layer compared with (tdirect).
    #[default]
    Zero,
    /// The rigid quasi-static pressure (tiltpres) of the initial velocities
    /// (its discrete counterpart on the grid): the start that (tdirect)
    /// implicitly assumes, needed to see the O(kappa^2) agreement.
    QuasiStatic,
}

impl std::str::FromStr for InitialPressure {
    type Err = crate::Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "zero" => Ok(InitialPressure::Zero),
            "quasi-static" | "quasi_static" => Ok(InitialPressure::QuasiStatic),
            _ => Err(crate::Error::UnknownChoice {
                field: "initial_pressure",
                value: s.to_string(),
                allowed: "zero, quasi-static".into(),
            }),
        }
    }
}

/// Options of the full model. Every field has a default ([`FullOptions::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FullOptions {
    /// Grid nodes `N` (boundary nodes included). Default 201.
    pub n_grid: usize,
    /// Domain half-width `L` in `s = X - X_G`. Default 20.
    pub half_width: f64,
    /// Core width of the sinh-stretched grid. Default 1.
    pub core_width: f64,
    /// Initial pressure. Default [`InitialPressure::Zero`]; ignored at
    /// `kappa = 0`, where the pressure is algebraic and always quasi-static.
    pub initial_pressure: InitialPressure,
    /// Times at which to store `P(s)` and `H(s)` snapshots (increasing,
    /// within `[0, t_end]`). Default none.
    pub snapshot_times: Vec<f64>,
    /// Contact is reported when the minimum gap `min_s H` falls to
    /// `max(contact_gap, SolveOptions::contact_floor)`. Default 1e-3.
    pub contact_gap: f64,
    /// Relative tolerance of the time integration. Default `None`:
    /// `max(SolveOptions::rtol, 1e-4)` ([`DEFAULT_RTOL_FLOOR`]). Rodas4's
    /// embedded estimate is conservative: on the Fig. 5 runs rtol 1e-2 and
    /// 1e-4 agree to 4e-5 at T = 50; on Fig. 2 rtol 1e-4 leaves a time error
    /// of about 6e-4 in `Delta(100)` (docs/full-model.md).
    pub rtol: Option<f64>,
    /// Absolute tolerance. Default `None`: `max(SolveOptions::atol, 1e-9)`.
    pub atol: Option<f64>,
    /// The wall's response to the pressure. Default [`WallLaw::Winkler`]
    /// (Eq. (gap)); see [`wall`].
    pub wall: WallLaw,
}

impl Default for FullOptions {
    fn default() -> Self {
        let g = GridOptions::default();
        Self {
            n_grid: g.n_grid,
            half_width: g.half_width,
            core_width: g.core_width,
            initial_pressure: InitialPressure::Zero,
            snapshot_times: Vec::new(),
            contact_gap: 1e-3,
            rtol: None,
            atol: None,
            wall: WallLaw::Winkler,
        }
    }
}

impl FullOptions {
    /// The grid part of the options.
    pub fn grid(&self) -> GridOptions {
        GridOptions {
            n_grid: self.n_grid,
            half_width: self.half_width,
            core_width: self.core_width,
        }
    }

    /// Validate every field (`t_end` bounds the snapshot times).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field: `n_grid`, `half_width`,
    /// `core_width` (see [`GridOptions::validate`]), `snapshot time` (outside
    /// `[0, t_end]` or not increasing), `contact_gap` (outside `(0, 1)`),
    /// `rtol` (outside `[1e-13, 1e-2]`), `atol` (<= 0), `n_grid` above 2001
    /// with the layer law.
    pub fn validate(&self, t_end: f64) -> Result<()> {
        self.grid().validate()?;
        let mut prev = f64::NEG_INFINITY;
        for &t in &self.snapshot_times {
            check("snapshot time", t, "[0, t_end], increasing", |t| {
                t >= 0.0 && t <= t_end && t > prev
            })?;
            prev = t;
        }
        check("contact_gap", self.contact_gap, "(0, 1)", |g| {
            g > 0.0 && g < 1.0
        })?;
        if let Some(r) = self.rtol {
            check("rtol", r, "[1e-13, 1e-2]", |r| (1e-13..=1e-2).contains(&r))?;
        }
        if let Some(a) = self.atol {
            check("atol", a, "(0, inf)", |a| a > 0.0)?;
        }
        self.wall.validate()?;
        self.wall.check_grid(self.n_grid)
    }
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod wall_tests;
