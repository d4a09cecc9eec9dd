//! The routes: reading requests, bounding them, answering in JSON.

use crate::engine;
use crate::error::{parse_object, ApiError};
use crate::limits::{limit, Limits};
use crate::pool::Pool;
use axum::body::{Body, Bytes};
use axum::extract::{Query, State};
use axum::http::{header, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde_json::{json, Value};
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// Shared state of the server: its limits and its solve pool.
#[derive(Debug, Clone)]
pub struct AppState {
    /// The limits.
    pub limits: Arc<Limits>,
    /// The solve slots and counters.
    pub pool: Arc<Pool>,
}

impl AppState {
    /// A fresh state with these limits.
    pub fn new(limits: Limits) -> AppState {
        AppState {
            pool: Arc::new(Pool::new(&limits)),
            limits: Arc::new(limits),
        }
    }
}

/// The router: the page, its assets and the API.
pub fn router(state: AppState) -> Router {
    Router::new()
        .route("/", get(crate::assets::index))
        .route("/assets/{name}", get(crate::assets::asset))
        .route("/api/health", get(health))
        .route("/api/presets", get(presets))
        .route("/api/run", post(run))
        .route("/api/predict", post(predict))
        .route("/api/sweep", post(crate::sweep::sweep))
        .fallback(not_found)
        .with_state(state)
}

async fn not_found() -> ApiError {
    ApiError {
        status: StatusCode::NOT_FOUND,
        field: None,
        message: "no such route: see GET /api/health and docs/web.md".into(),
        limit: None,
    }
}

/// Read the whole body, at most `max_body_bytes`, else 413 naming the flag.
pub(crate) async fn read_body(body: Body, limits: &Limits) -> Result<Bytes, ApiError> {
    let max = limits.max_body_bytes;
    axum::body::to_bytes(body, max).await.map_err(|_| {
        ApiError::limit(
            StatusCode::PAYLOAD_TOO_LARGE,
            limit::MAX_BODY_BYTES,
            format!(
                "the request body is larger than this server's limit of {max} bytes \
                 (the max_body_bytes limit, set by `softlub serve {}`)",
                limit::MAX_BODY_BYTES.flag
            ),
        )
    })
}

async fn health(State(s): State<AppState>) -> Json<Value> {
    let c = &s.pool.counters;
    Json(json!({
        "status": "ok",
        "softlub_version": env!("CARGO_PKG_VERSION"),
        "limits": s.limits.to_json(),
        "solves_running": c.running.load(Ordering::SeqCst),
        "solves_running_peak": c.peak_running.load(Ordering::SeqCst),
        "solves_queued": c.queued.load(Ordering::SeqCst),
        "sweeps_running": c.sweeps_running.load(Ordering::SeqCst),
        "sweep_points_evaluated": c.sweep_points.load(Ordering::SeqCst),
        "requests_completed": c.completed.load(Ordering::SeqCst),
        "solves_cancelled": c.cancelled.load(Ordering::SeqCst),
    }))
}

async fn presets() -> Json<Value> {
    Json(engine::presets())
}

/// `?format=csv` on `/api/run`.
#[derive(Debug, serde::Deserialize)]
pub(crate) struct RunQuery {
    format: Option<String>,
}

async fn run(
    State(s): State<AppState>,
    Query(q): Query<RunQuery>,
    body: Body,
) -> Result<Response, ApiError> {
    let csv = match q.format.as_deref() {
        None | Some("json") => false,
        Some("csv") => true,
        Some(other) => {
            return Err(ApiError::invalid(
                Some("format".into()),
                format!("invalid format = {other:?}: allowed values are json, csv"),
            ))
        }
    };
    let bytes = read_body(body, &s.limits).await?;
    let req = engine::RunRequest::parse(parse_object(&bytes)?, &s.limits)?;
    let limits = s.limits.clone();
    if csv {
        let text = s
            .pool
            .solve(limits.time_limit, move || engine::trajectory_csv(&req))
            .await?;
        Ok((
            [
                (header::CONTENT_TYPE, "text/csv; charset=utf-8"),
                (
                    header::CONTENT_DISPOSITION,
                    "attachment; filename=\"trajectory.csv\"",
                ),
            ],
            text,
        )
            .into_response())
    } else {
        let v = s
            .pool
            .solve(limits.time_limit, move || engine::run(&req))
            .await?;
        Ok(json_text(v))
    }
}

async fn predict(State(s): State<AppState>, body: Body) -> Result<Response, ApiError> {
    let bytes = read_body(body, &s.limits).await?;
    let req = engine::RunRequest::parse(parse_object(&bytes)?, &s.limits)?;
    let v = s
        .pool
        .solve(s.limits.time_limit, move || engine::predict(&req))
        .await?;
    Ok(json_text(v))
}

/// A JSON answer (serialised on the caller's thread: large sample arrays).
fn json_text(v: Value) -> Response {
    Json(v).into_response()
}
