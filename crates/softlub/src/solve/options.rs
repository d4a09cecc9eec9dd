//! Solver options.

use crate::error::{check, Error, Result};

/// Which times to sample the trajectory at.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// `n` equally spaced times from 0 to `t_end` inclusive (default `n = 1001`).
    Uniform(usize),
    /// These times (increasing, within `[0, t_end]`).
    Times(Vec<f64>),
    /// Only the initial state and the stop (fastest; used by sweeps).
    EndsOnly,
}

/// Which integrator a run uses (`auto`, `dop853`, `radau5` in configs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The explicit DOP853 throughout (efficient while the problem is not stiff).
    Dop853,
    /// The implicit RADAU5 throughout (for stiff problems).
    Radau5,
    /// DOP853, switching once to RADAU5 when Hairer's stiffness test fires
    /// (`h |lambda| > 4` in 15 recent accepted steps), or earlier when a
    /// one-step trial of RADAU5 (after 15 steps with `h |lambda| > 1`) shows
    /// it the cheaper method (see [`crate::solve::auto`]). The default.
    #[default]
    Auto,
}

impl std::str::FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "auto" => Ok(Method::Auto),
            "dop853" => Ok(Method::Dop853),
            "radau5" => Ok(Method::Radau5),
            _ => Err(Error::UnknownChoice {
                field: "method",
                value: s.to_string(),
                allowed: "auto, dop853, radau5".into(),
            }),
        }
    }
}

/// Options of a run. Every field has a documented default ([`SolveOptions::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SolveOptions {
    /// End time. Default 50.
    pub t_end: f64,
    /// Relative tolerance. Default 1e-10.
    pub rtol: f64,
    /// Absolute tolerance. Default 1e-12.
    pub atol: f64,
    /// Output sampling. Default `Uniform(1001)`.
    pub output: Output,
    /// Contact is reported when `Delta` falls to this floor. Default 0.
    pub contact_floor: f64,
    /// A singular height (or the contact floor) counts as reached when the
    /// predicted time to reach it, from the gap, its velocity and acceleration,
    /// falls below this; the stop time is that prediction added to the time
    /// reached. Default 1e-10. (A singular height also counts as reached once
    /// the predicted arrival time has settled to `1e-3 rtol max(t, 1)`,
    /// docs/theory.md §3.)
    pub arrival_tol: f64,
    /// ... or when `|Delta - Delta_c| / Delta_c` falls below this (for slow
    /// arrivals, e.g. capture while sliding). Default 1e-11.
    pub singular_rtol: f64,
    /// Maximum number of accepted steps. Default 2 x 10^6.
    pub max_steps: usize,
    /// Integrator. Default [`Method::Auto`].
    pub method: Method,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            t_end: 50.0,
            rtol: 1e-10,
            atol: 1e-12,
            output: Output::Uniform(1001),
            contact_floor: 0.0,
            arrival_tol: 1e-10,
            singular_rtol: 1e-11,
            max_steps: 2_000_000,
            method: Method::Auto,
        }
    }
}

impl SolveOptions {
    /// Validate every field.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field: `t_end <= 0`, `rtol` outside
    /// `[1e-14, 1)`, `atol <= 0`, `contact_floor < 0`, sampling times outside
    /// `[0, t_end]` or not increasing.
    pub fn validate(&self) -> Result<()> {
        check("t_end", self.t_end, "(0, inf)", |t| t > 0.0)?;
        check("rtol", self.rtol, "[1e-14, 1)", |r| {
            (1e-14..1.0).contains(&r)
        })?;
        check("atol", self.atol, "(0, inf)", |a| a > 0.0)?;
        check("contact_floor", self.contact_floor, "[0, inf)", |f| {
            f >= 0.0
        })?;
        check("arrival_tol", self.arrival_tol, "(0, 1e-3]", |s| {
            s > 0.0 && s <= 1e-3
        })?;
        check("singular_rtol", self.singular_rtol, "(0, 1e-3]", |s| {
            s > 0.0 && s <= 1e-3
        })?;
        match &self.output {
            Output::Uniform(n) if *n < 2 => {
                return Err(Error::InvalidParameter {
                    field: "samples",
                    value: *n as f64,
                    allowed: "[2, inf)",
                })
            }
            Output::Times(ts) => {
                let mut prev = f64::NEG_INFINITY;
                for &t in ts {
                    check("times", t, "[0, t_end], increasing", |t| {
                        t >= 0.0 && t <= self.t_end && t > prev
                    })?;
                    prev = t;
                }
            }
            _ => {}
        }
        Ok(())
    }
}
