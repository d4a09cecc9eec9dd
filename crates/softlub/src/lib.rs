//! # softlub
//!
//! Soft-lubrication dynamics of a heavy cylinder immersed in a viscous fluid
//! near a thin compressible elastic (or poroelastic) wall on an incline, after
//! Salez & Mahadevan, J. Fluid Mech. 779, 181–196 (2015).
#![warn(missing_docs)]

pub mod closed_form;
pub mod error;
pub mod model;
pub mod params;
pub mod pressure;

pub use error::{Error, Result};
pub use params::{Case, InitialState, Params, Preset, State};
pub mod full;
pub mod solve;
pub mod sweep;
pub mod units;
