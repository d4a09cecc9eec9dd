//! Translation between requests and the library: a JSON body of run-config
//! keys becomes a [`Problem`], a [`softlub::Solution`] becomes the
//! `softlub run --json` document. Nothing here computes physics.

use crate::error::{parse_json, ApiError};
use crate::limits::{limit, Limits};
use serde_json::{json, Map, Value};
use softlub::solve::ModelKind;
use softlub::{Preset, Problem, RunConfig};

/// A validated `/api/run` or `/api/predict` request, within the limits.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// The run.
    pub problem: Problem,
    /// Number of full-model pressure snapshots, equally spaced in `[0, t_end]`.
    pub snapshots: usize,
}

/// The request key that is not a run-config key: full-model snapshots.
pub const SNAPSHOTS_KEY: &str = "snapshots";

impl RunRequest {
    /// Read run-config keys (plus `snapshots`) and check them and the limits.
    ///
    /// # Errors
    /// 422 naming the key: unknown key, wrong type, value out of its range
    /// (the library's message), value over a server limit (naming the limit
    /// and its `serve` flag).
    pub fn parse(mut body: Map<String, Value>, limits: &Limits) -> Result<RunRequest, ApiError> {
        let snapshots = match body.remove(SNAPSHOTS_KEY) {
            None | Some(Value::Null) => 0,
            Some(v) => v
                .as_u64()
                .and_then(|n| usize::try_from(n).ok())
                .ok_or_else(|| {
                    ApiError::invalid(
                        Some(SNAPSHOTS_KEY.into()),
                        format!(
                            "invalid snapshots = {v}: allowed values are whole numbers 0, 2, 3, ... \
                             (the number of P(s), H(s) profiles of a full-model run)"
                        ),
                    )
                })?,
        };
        let config: RunConfig = parse_json(Value::Object(body))?;
        let problem = resolve(config, limits)?;
        if snapshots > 0 {
            Limits::at_most(
                SNAPSHOTS_KEY,
                snapshots,
                limits.max_snapshots,
                limit::MAX_SNAPSHOTS,
            )?;
            if problem.model != ModelKind::Full {
                return Err(ApiError::invalid(
                    Some(SNAPSHOTS_KEY.into()),
                    "snapshots needs model = full (the ODE models have no pressure field)",
                ));
            }
            if snapshots < 2 {
                return Err(ApiError::invalid(
                    Some(SNAPSHOTS_KEY.into()),
                    format!("invalid snapshots = {snapshots}: allowed range is 0 or [2, inf)"),
                ));
            }
        }
        let mut problem = problem;
        let t_end = problem.opts.t_end;
        problem.full.snapshot_times = (0..snapshots)
            .map(|i| t_end * i as f64 / (snapshots - 1) as f64)
            .collect();
        Ok(RunRequest { problem, snapshots })
    }
}

/// Resolve a config into a problem within the limits (the integrator's step
/// budget capped at `max_steps`).
///
/// # Errors
/// As [`RunConfig::resolve`]; a key over a limit.
pub fn resolve(config: RunConfig, limits: &Limits) -> Result<Problem, ApiError> {
    if let Some(n) = config.samples {
        Limits::at_most("samples", n, limits.max_samples, limit::MAX_SAMPLES)?;
    }
    if let Some(ts) = &config.times {
        Limits::at_most("times", ts.len(), limits.max_samples, limit::MAX_SAMPLES)?;
    }
    if let Some(n) = config.n_grid {
        Limits::at_most("n_grid", n, limits.max_n_grid, limit::MAX_N_GRID)?;
    }
    let mut problem = config.resolve()?;
    check_problem(&mut problem, limits)?;
    Ok(problem)
}

/// The limits that apply to a resolved problem (whatever set the value: a
/// preset, a key, a `[physical]` table).
pub(crate) fn check_problem(problem: &mut Problem, limits: &Limits) -> Result<(), ApiError> {
    Limits::at_most(
        "t_end",
        problem.opts.t_end,
        limits.max_t_end,
        limit::MAX_T_END,
    )?;
    Limits::at_most(
        "n_grid",
        problem.full.n_grid,
        limits.max_n_grid,
        limit::MAX_N_GRID,
    )?;
    problem.opts.max_steps = problem.opts.max_steps.min(limits.max_steps);
    Ok(())
}

/// A solver error as an answer: running out of the step budget names the
/// `max_steps` limit; other failures are 422 with the library's message.
fn solve_error(e: softlub::Error, limits_max_steps: usize) -> ApiError {
    let cause = match &e {
        softlub::Error::SolverFailed { cause, .. } => cause.as_ref(),
        other => other,
    };
    match cause {
        softlub::Error::TooManySteps { max_steps, .. } if *max_steps == limits_max_steps => {
            ApiError::over_limit(
                "max_steps",
                limit::MAX_STEPS,
                format!(
                    "{e}: the run needs more integrator steps than this server allows \
                     (the max_steps limit, set by `softlub serve {}`); \
                     shorten t_end or loosen rtol",
                    limit::MAX_STEPS.flag
                ),
            )
        }
        _ => ApiError::from(e),
    }
}

/// `/api/run`: the `softlub run --json` summary plus `samples` (column name
/// to array, the trajectory CSV's columns) and, for full-model runs with
/// snapshots, `snapshots` (`t`, `s`, `p`, `h`).
///
/// # Errors
/// A solver failure (as `solve_error` words it).
pub fn run(req: &RunRequest) -> Result<Value, ApiError> {
    let p = &req.problem;
    let sol = p.solve().map_err(|e| solve_error(e, p.opts.max_steps))?;
    let mut v = serde_json::to_value(sol.summary(p))
        .map_err(|e| ApiError::internal(format!("summary: {e}")))?;
    let mut samples = Map::new();
    for (name, values) in sol.columns() {
        samples.insert(name.to_string(), json!(values));
    }
    v["samples"] = Value::Object(samples);
    if req.snapshots > 0 {
        v["snapshots"] = json!(sol.snapshots);
    }
    Ok(v)
}

/// `/api/run?format=csv`: the trajectory CSV of `softlub run --out`
/// (dimensionless).
///
/// # Errors
/// A solver failure.
pub fn trajectory_csv(req: &RunRequest) -> Result<String, ApiError> {
    let p = &req.problem;
    let sol = p.solve().map_err(|e| solve_error(e, p.opts.max_steps))?;
    sol.trajectory_csv(None).map_err(ApiError::from)
}

/// `/api/predict`: the `softlub predict --json` document.
///
/// # Errors
/// None today (kept for symmetry with the other routes).
pub fn predict(req: &RunRequest) -> Result<Value, ApiError> {
    serde_json::to_value(req.problem.predict_summary())
        .map_err(|e| ApiError::internal(format!("predictions: {e}")))
}

/// `/api/presets`: every preset with its parameters, initial state, end
/// time and default model, as run-config keys.
pub fn presets() -> Value {
    let list: Vec<Value> = Preset::ALL
        .iter()
        .map(|p| {
            let problem = Problem::from_preset(*p);
            json!({
                "name": p.name(),
                "title": p.title(),
                "config": problem.to_config(),
            })
        })
        .collect();
    json!({ "presets": list })
}
