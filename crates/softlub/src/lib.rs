//! # softlub
//!
//! Soft-lubrication dynamics of a heavy cylinder immersed in a viscous fluid
//! near a thin compressible elastic (or poroelastic) wall on an incline, after
//! Salez & Mahadevan, J. Fluid Mech. 779, 181–196 (2015). Equation labels in
//! these docs are the paper's `\label{}` names.
//!
//! ## A tour: from `Problem` to `Solution`
//!
//! A problem is a value, a solver is a separate thing, and why a run stopped
//! is data. Every front end (the `softlub` command, the Python package, the
//! web explorer) builds a [`Problem`], calls [`Problem::solve`] and reads the
//! [`Solution`]:
//!
//! ```
//! use softlub::{Problem, RunConfig};
//! use softlub::solve::{ModelKind, SingularKind, StopReason};
//!
//! // 1. The run-config keys (a TOML file, a JSON body, Python keywords, or
//! //    flags) resolve into a validated problem: preset, then keys.
//! let cfg = RunConfig::from_toml("preset = \"fig5-slow\"\nsamples = 101")?;
//! let problem = cfg.resolve()?;
//! assert_eq!(problem.model, ModelKind::Asymptotic);
//!
//! // 2. One dispatch for every model; one result type, stored as columns.
//! let s = problem.solve()?;
//! assert!(matches!(
//!     s.stop.reason,
//!     StopReason::Singularity { kind: SingularKind::Crash, .. }
//! ));
//! assert_eq!(s.t.len(), s.delta.len());
//!
//! // 3. Each model reports its own validity diagnostics and warnings as data.
//! assert_eq!(s.diagnostics.iter().map(|c| c.name).collect::<Vec<_>>(),
//!            ["m_z", "one_minus_3a", "deflection_ratio"]);
//! let w = &s.warnings[0];
//! assert!(w.worst >= 0.1 && w.worst_t >= w.t);
//!
//! // 4. The same problem on the full thin-film model (no expansion in kappa).
//! let mut full = problem.with_model(ModelKind::Full);
//! full.opts.t_end = 2.0;
//! let f = full.solve()?;
//! assert!(f.diagnostic("h_min").unwrap().iter().all(|&h| h > 0.0));
//!
//! // 5. What `softlub run --json` prints, and what `--out` writes.
//! let summary = serde_json::to_value(s.summary(&problem))?;
//! assert_eq!(summary["stop"]["reason"], "singularity");
//! let csv = s.trajectory_csv(None)?;
//! assert!(csv.starts_with("t,delta,x_g,theta,delta_dot,x_g_dot,theta_dot,m_z"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! [`Problem::solve`] dispatches once: [`Problem::dynamics`] gives the model
//! as a [`model::Dynamics`], the one trait the driver integrates. Every ODE
//! model (a [`model::Model`]: forcing, mass matrix solved in closed form,
//! singular heights, diagnostics) is integrated by [`solve::run`]; the full
//! thin-film model, [`full::FullModel`], by its Rosenbrock solver, with its
//! wall law ([`full::WallLaw`], one file per law under `full/wall/`) in its
//! options. Steady prescribed motion is a value too: [`full::SteadyProblem`]
//! (what `softlub forces` asks) solves to a [`full::ForcesReport`].
//!
//! Underneath, the models and the integrator driver can be called directly:
//!
//! ```
//! use softlub::model::{Asymptotic, Rigid};
//! use softlub::solve::{run, Output, SolveOptions, StopReason, SingularKind};
//! use softlub::{closed_form, InitialState, Params, State};
//!
//! // 1. Validated dimensionless parameters (alpha, xi, kappa, epsilon) and an
//! //    initial state: the Fig. 5 case with X_G'(0) = 2.1.
//! let p = Params::new(std::f64::consts::FRAC_PI_4, 1.0, 0.1, 0.1)?;
//! let init = InitialState::new(State { delta: 1.0, x_g_dot: 2.1, ..State::default() })?;
//!
//! // 2. The paper's closed forms: U_c (tresh) ≈ 2.30, the zeros of det M.
//! assert!((closed_form::u_c(&p) - 2.30).abs() < 0.005);
//! let dc1 = closed_form::singular_heights(&p)[0].height; // (15 kappa xi / 8)^(2/7)
//!
//! // 3. Integrate Eq. (tdirect): below U_c the cylinder crashes onto Delta_c1.
//! let opts = SolveOptions { t_end: 50.0, output: Output::Uniform(501), ..Default::default() };
//! let r = run(&Asymptotic::new(p), init, &opts)?;
//! match r.trajectory.stop.reason {
//!     StopReason::Singularity { height, kind, .. } => {
//!         assert_eq!(height, dc1);
//!         assert_eq!(kind, SingularKind::Crash);
//!     }
//!     other => panic!("unexpected stop {other:?}"),
//! }
//! // Samples up to the stop, then the stop itself; every number finite.
//! let last = r.trajectory.samples.last().unwrap();
//! assert_eq!(last.t, r.trajectory.stop.t);
//!
//! // 4. The rigid wall (Appendix A) as its own model: no singularity.
//! let rigid = run(&Rigid::new(p), init, &opts)?;
//! assert_eq!(rigid.trajectory.stop.reason, StopReason::EndTime);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modules: [`problem`] (the run as a value, its config keys, its solution
//! and JSON summary), [`analysis`] (extrema, means, envelope decay of sampled
//! trajectories), [`params`] (parameters, states, the paper's presets), [`model`]
//! (Eq. tdirect, the rigid wall, the order-reduced form), [`closed_form`]
//! (splan, tresh, ssv, ssh, crit), [`pressure`] (P0 of Eq. tiltpres and the
//! validity diagnostics), [`solve`] (DOP853, RADAU5, the driver and its
//! outcomes), [`full`] (the thin-film model without expansion in kappa),
//! [`units`] (SI inputs, poroelastic walls, validity checks), [`sweep`]
//! (parameter sweeps and outcome classes).
#![warn(missing_docs)]

pub mod analysis;
pub mod closed_form;
pub mod error;
pub mod format;
pub mod full;
pub mod geometry;
pub mod input;
pub mod io;
pub mod model;
pub mod params;
pub mod pressure;
pub mod problem;
pub mod solve;
pub mod sweep;
pub mod units;

pub use error::{Error, Result};
pub use params::{Case, InitialState, Params, Preset, State};
pub use problem::{Problem, RunConfig, Solution};
