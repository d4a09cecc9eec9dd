//! The bounds that keep a server up: work per request, body size,
//! concurrency, time.
//!
//! Every limit is a flag of `softlub serve` ([`Limits::FLAGS`]); a request
//! over a limit gets a 4xx whose message names the limit and its flag.

use crate::error::ApiError;
use std::time::Duration;

/// Limits of one server. [`Limits::default`] gives the documented defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Limits {
    /// Largest end time `t_end` of a run or sweep point (`--max-t-end`). Default 1000.
    pub max_t_end: f64,
    /// Largest number of output samples of a run (`--max-samples`). Default 10001.
    pub max_samples: usize,
    /// Largest full-model grid `n_grid` (`--max-n-grid`). Default 801.
    pub max_n_grid: usize,
    /// Largest number of full-model pressure snapshots of a run (`--max-snapshots`). Default 201.
    pub max_snapshots: usize,
    /// Largest number of points of a sweep (`--max-sweep-points`). Default 2500.
    pub max_sweep_points: u64,
    /// Largest number of accepted integrator steps of one run (`--max-steps`). Default 200000.
    pub max_steps: usize,
    /// Largest request body in bytes (`--max-body-bytes`). Default 65536.
    pub max_body_bytes: usize,
    /// Solves running at once (`--max-concurrent`). Default: the number of cores.
    pub max_concurrent: usize,
    /// Requests waiting for a solve slot before new ones get 503 (`--max-queue`). Default 256.
    pub max_queue: usize,
    /// Time limit of one run or prediction, queueing included (`--time-limit`, seconds). Default 30 s.
    pub time_limit: Duration,
    /// Time limit of one sweep (`--sweep-time-limit`, seconds). Default 600 s.
    pub sweep_time_limit: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_t_end: 1000.0,
            max_samples: 10_001,
            max_n_grid: 801,
            max_snapshots: 201,
            max_sweep_points: 2500,
            max_steps: 200_000,
            max_body_bytes: 64 * 1024,
            max_concurrent: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(2),
            max_queue: 256,
            time_limit: Duration::from_secs(30),
            sweep_time_limit: Duration::from_secs(600),
        }
    }
}

/// A limit: its JSON name (also the `field` of its error) and its flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limit {
    /// Name in `/api/health` and in error bodies (`max_t_end`, ...).
    pub name: &'static str,
    /// The `softlub serve` flag that sets it (`--max-t-end`, ...).
    pub flag: &'static str,
}

/// Each limit by name.
pub mod limit {
    use super::Limit;
    /// [`super::Limits::max_t_end`].
    pub const MAX_T_END: Limit = Limit {
        name: "max_t_end",
        flag: "--max-t-end",
    };
    /// [`super::Limits::max_samples`].
    pub const MAX_SAMPLES: Limit = Limit {
        name: "max_samples",
        flag: "--max-samples",
    };
    /// [`super::Limits::max_n_grid`].
    pub const MAX_N_GRID: Limit = Limit {
        name: "max_n_grid",
        flag: "--max-n-grid",
    };
    /// [`super::Limits::max_snapshots`].
    pub const MAX_SNAPSHOTS: Limit = Limit {
        name: "max_snapshots",
        flag: "--max-snapshots",
    };
    /// [`super::Limits::max_sweep_points`].
    pub const MAX_SWEEP_POINTS: Limit = Limit {
        name: "max_sweep_points",
        flag: "--max-sweep-points",
    };
    /// [`super::Limits::max_steps`].
    pub const MAX_STEPS: Limit = Limit {
        name: "max_steps",
        flag: "--max-steps",
    };
    /// [`super::Limits::max_body_bytes`].
    pub const MAX_BODY_BYTES: Limit = Limit {
        name: "max_body_bytes",
        flag: "--max-body-bytes",
    };
    /// [`super::Limits::max_concurrent`].
    pub const MAX_CONCURRENT: Limit = Limit {
        name: "max_concurrent",
        flag: "--max-concurrent",
    };
    /// [`super::Limits::max_queue`].
    pub const MAX_QUEUE: Limit = Limit {
        name: "max_queue",
        flag: "--max-queue",
    };
    /// [`super::Limits::time_limit`].
    pub const TIME_LIMIT: Limit = Limit {
        name: "time_limit",
        flag: "--time-limit",
    };
    /// [`super::Limits::sweep_time_limit`].
    pub const SWEEP_TIME_LIMIT: Limit = Limit {
        name: "sweep_time_limit",
        flag: "--sweep-time-limit",
    };
}

impl Limits {
    /// Every limit, in the order of the struct.
    pub const FLAGS: [Limit; 11] = [
        limit::MAX_T_END,
        limit::MAX_SAMPLES,
        limit::MAX_N_GRID,
        limit::MAX_SNAPSHOTS,
        limit::MAX_SWEEP_POINTS,
        limit::MAX_STEPS,
        limit::MAX_BODY_BYTES,
        limit::MAX_CONCURRENT,
        limit::MAX_QUEUE,
        limit::TIME_LIMIT,
        limit::SWEEP_TIME_LIMIT,
    ];

    /// Check that every limit is usable (positive, finite).
    ///
    /// # Errors
    /// The name of the first bad limit and its value.
    pub fn validate(&self) -> Result<(), String> {
        let bad = |l: Limit, v: String| Err(format!("{} = {v}: must be positive", l.flag));
        if !(self.max_t_end.is_finite() && self.max_t_end > 0.0) {
            return bad(limit::MAX_T_END, self.max_t_end.to_string());
        }
        for (l, v) in [
            (limit::MAX_SAMPLES, self.max_samples),
            (limit::MAX_N_GRID, self.max_n_grid),
            (limit::MAX_SNAPSHOTS, self.max_snapshots),
            (limit::MAX_STEPS, self.max_steps),
            (limit::MAX_BODY_BYTES, self.max_body_bytes),
            (limit::MAX_CONCURRENT, self.max_concurrent),
        ] {
            if v == 0 {
                return bad(l, v.to_string());
            }
        }
        if self.max_sweep_points == 0 {
            return bad(limit::MAX_SWEEP_POINTS, "0".into());
        }
        for (l, d) in [
            (limit::TIME_LIMIT, self.time_limit),
            (limit::SWEEP_TIME_LIMIT, self.sweep_time_limit),
        ] {
            if d.is_zero() {
                return bad(l, format!("{} s", d.as_secs_f64()));
            }
        }
        Ok(())
    }

    /// The limits as JSON (`/api/health`), times in seconds.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "max_t_end": self.max_t_end,
            "max_samples": self.max_samples,
            "max_n_grid": self.max_n_grid,
            "max_snapshots": self.max_snapshots,
            "max_sweep_points": self.max_sweep_points,
            "max_steps": self.max_steps,
            "max_body_bytes": self.max_body_bytes,
            "max_concurrent": self.max_concurrent,
            "max_queue": self.max_queue,
            "time_limit": self.time_limit.as_secs_f64(),
            "sweep_time_limit": self.sweep_time_limit.as_secs_f64(),
        })
    }

    /// `value` of request key `field` must not exceed `max` (limit `l`).
    pub(crate) fn at_most<T: PartialOrd + std::fmt::Display>(
        field: &'static str,
        value: T,
        max: T,
        l: Limit,
    ) -> Result<(), ApiError> {
        if value > max {
            Err(ApiError::over_limit(
                field,
                l,
                format!(
                    "{field} = {value} is over this server's limit of {max} \
                     (the {} limit, set by `softlub serve {}`)",
                    l.name, l.flag
                ),
            ))
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_zero_limits_are_refused() {
        assert_eq!(Limits::default().validate(), Ok(()));
        let l = Limits {
            max_samples: 0,
            ..Limits::default()
        };
        assert_eq!(
            l.validate(),
            Err("--max-samples = 0: must be positive".into())
        );
        let l = Limits {
            max_t_end: f64::NAN,
            ..Limits::default()
        };
        assert!(l.validate().unwrap_err().starts_with("--max-t-end"));
    }

    #[test]
    fn every_limit_is_in_the_health_document() {
        let j = Limits::default().to_json();
        for l in Limits::FLAGS {
            assert!(j.get(l.name).is_some(), "{} missing", l.name);
            assert_eq!(l.flag, format!("--{}", l.name.replace('_', "-")));
        }
    }
}
