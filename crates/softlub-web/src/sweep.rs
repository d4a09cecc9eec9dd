//! `POST /api/sweep`: an outcome map over one or two axes, streamed as
//! server-sent events while it runs; it stops when the client goes away.
//!
//! Events (each `data:` is JSON):
//! - `start`: `{"total", "axes": [{"axis", "values"}]}`;
//! - `row`: `{"i", "ix", "iy", "point": {axis: value}, "record", "done", "total"}`
//!   (`record` is the library's sweep record: `outcome`, `singular`, `t_stop`,
//!   `state`, `delta_extrema`, `reversal_t`, `warnings`, `steps`, `rhs_evals`);
//! - `end`: `{"done", "total", "cancelled", "elapsed_s"}`;
//! - `error`: `{"error": {"field", "message", "limit"?}}` (then the stream ends).

use crate::api::{read_body, AppState};
use crate::error::{parse_json, parse_object, ApiError};
use crate::limits::{limit, Limits};
use crate::pool::{panic_message, Counters, Gauge};
use axum::body::Body;
use axum::extract::State;
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use serde_json::{json, Map, Value};
use softlub::sweep::{evaluate, Axis, ClassifyOptions, GridAxis, Sweep, Values};
use std::convert::Infallible;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;
use tokio_stream::Stream;

/// Spacing of an axis' values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Equally spaced (default).
    #[default]
    Linear,
    /// Equally spaced in the logarithm (`0 < start < stop`).
    Log,
}

/// One axis of a sweep request.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisRequest {
    /// Run-config key to vary (`x_dot0`, `kappa`, `alpha_deg`, ...).
    pub axis: String,
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (>= 2).
    pub n: u64,
    /// Spacing.
    #[serde(default)]
    pub scale: Scale,
}

/// The body of `/api/sweep`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRequest {
    /// Run-config keys of the base run (as `/api/run`).
    #[serde(default)]
    pub base: Map<String, Value>,
    /// One or two axes: the first is horizontal (fastest), the second vertical.
    pub axes: Vec<AxisRequest>,
}

/// A validated sweep: the plan and the axes in request order.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The library's sweep (grid axes in the order vertical, horizontal).
    pub sweep: Sweep,
    /// The request's axes (horizontal first) and their values.
    pub axes: Vec<(Axis, Vec<f64>)>,
}

impl SweepPlan {
    /// Check a request against the library and the limits.
    ///
    /// # Errors
    /// 422 naming the key: unknown axis, bad range, a point out of its
    /// allowed range, too many points (`max_sweep_points`), `t_end` over
    /// `max_t_end`.
    pub fn new(req: SweepRequest, limits: &Limits) -> Result<SweepPlan, ApiError> {
        let config: softlub::RunConfig =
            parse_json(Value::Object(req.base)).map_err(|e| ApiError {
                field: e.field.map(|f| format!("base.{f}")),
                ..e
            })?;
        let problem = crate::engine::resolve(config, limits).map_err(|e| ApiError {
            field: e.field.map(|f| format!("base.{f}")),
            ..e
        })?;
        if req.axes.is_empty() || req.axes.len() > 2 {
            return Err(ApiError::invalid(
                Some("axes".into()),
                format!("a sweep here has one or two axes, not {}", req.axes.len()),
            ));
        }
        let mut grid = Vec::new();
        let mut total: u64 = 1;
        for (k, a) in req.axes.iter().enumerate() {
            let field = || Some(format!("axes[{k}]"));
            let axis = Axis::from_name(&a.axis)
                .map_err(|e| ApiError::invalid(Some(format!("axes[{k}].axis")), e.to_string()))?;
            let values = match a.scale {
                Scale::Linear => Values::Linspace {
                    start: a.start,
                    stop: a.stop,
                    n: a.n,
                },
                Scale::Log => Values::Logspace {
                    start: a.start,
                    stop: a.stop,
                    n: a.n,
                },
            };
            values
                .validate(axis)
                .map_err(|e| ApiError::invalid(field(), e.to_string()))?;
            if axis == Axis::TEnd {
                Limits::at_most("t_end", a.stop, limits.max_t_end, limit::MAX_T_END)?;
            }
            total = total.saturating_mul(a.n);
            grid.push(GridAxis { axis, values });
        }
        Limits::at_most(
            "axes",
            total,
            limits.max_sweep_points,
            limit::MAX_SWEEP_POINTS,
        )
        .map_err(|e| ApiError {
            message: format!("the sweep has {total} points: {}", e.message),
            ..e
        })?;
        let axes: Vec<(Axis, Vec<f64>)> = grid
            .iter()
            .map(|g| {
                (
                    g.axis,
                    (0..g.values.len()).map(|i| g.values.get(i)).collect(),
                )
            })
            .collect();
        grid.reverse();
        let sweep = Sweep::new(problem, grid, None)
            .map_err(|e| ApiError::invalid(Some("axes".into()), e.to_string()))?;
        Ok(SweepPlan { sweep, axes })
    }

    /// Horizontal and vertical index of row `i`.
    pub fn cell(&self, i: u64) -> (u64, u64) {
        let nx = self.axes[0].1.len() as u64;
        (i % nx, i / nx)
    }
}

/// Sets the cancel flag when the response stream is dropped (the client
/// went away, or the server is shutting down).
struct CancelOnDrop<S> {
    inner: S,
    cancel: Arc<AtomicBool>,
}

impl<S: Stream + Unpin> Stream for CancelOnDrop<S> {
    type Item = S::Item;
    fn poll_next(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<Option<S::Item>> {
        Pin::new(&mut self.inner).poll_next(cx)
    }
}

impl<S> Drop for CancelOnDrop<S> {
    fn drop(&mut self) {
        self.cancel.store(true, Ordering::SeqCst);
    }
}

fn event(name: &str, data: &Value) -> Event {
    Event::default().event(name).data(data.to_string())
}

/// Evaluate the rows in order until done, cancelled or the channel closes.
fn work(
    plan: &SweepPlan,
    tx: &mpsc::Sender<Event>,
    cancel: &AtomicBool,
    counters: &Counters,
) -> u64 {
    let total = plan.sweep.len();
    let classify = ClassifyOptions::default();
    let mut done = 0;
    for i in 0..total {
        if cancel.load(Ordering::SeqCst) || tx.is_closed() {
            break;
        }
        let row = match plan.sweep.setup(i) {
            Ok(base) => evaluate(&base, &classify).0,
            Err(e) => softlub::sweep::Record::from_error(&e),
        };
        if cancel.load(Ordering::SeqCst) {
            // The point in flight was stopped part way: not a result.
            break;
        }
        counters.sweep_points.fetch_add(1, Ordering::SeqCst);
        done += 1;
        let (ix, iy) = plan.cell(i);
        let point: Map<String, Value> = plan
            .sweep
            .point(i)
            .into_iter()
            .map(|(a, v)| (a.name().to_string(), json!(v)))
            .collect();
        let data = json!({
            "i": i, "ix": ix, "iy": iy, "point": point, "record": row,
            "done": done, "total": total,
        });
        if tx.blocking_send(event("row", &data)).is_err() {
            break;
        }
    }
    done
}

/// `POST /api/sweep`.
pub async fn sweep(State(s): State<AppState>, body: Body) -> Result<Response, ApiError> {
    let bytes = read_body(body, &s.limits).await?;
    let req: SweepRequest = parse_json(Value::Object(parse_object(&bytes)?))?;
    let plan = SweepPlan::new(req, &s.limits)?;
    let total = plan.sweep.len();
    let (tx, rx) = mpsc::channel::<Event>(64);
    let cancel = Arc::new(AtomicBool::new(false));
    let start = json!({
        "total": total,
        "axes": plan.axes.iter().map(|(a, v)| json!({"axis": a.name(), "values": v})).collect::<Vec<_>>(),
    });
    tx.send(event("start", &start)).await.ok();
    let pool = s.pool.clone();
    let time_limit = s.limits.sweep_time_limit;
    let flag = cancel.clone();
    tokio::spawn(async move {
        let t0 = Instant::now();
        // The time limit counts from the request, waiting for a slot included.
        let deadline = tokio::time::sleep(time_limit);
        tokio::pin!(deadline);
        let over_time = || event("error", &sweep_over_time(time_limit).body());
        let permit = tokio::select! {
            p = pool.slot() => match p {
                Ok(p) => p,
                Err(e) => {
                    tx.send(event("error", &e.body())).await.ok();
                    return;
                }
            },
            _ = &mut deadline => {
                tx.send(over_time()).await.ok();
                return;
            }
        };
        // The worker sends rows here; this task forwards them to the client,
        // so that nothing follows an error event.
        let (row_tx, mut row_rx) = mpsc::channel::<Event>(64);
        let counters = pool.counters.clone();
        let worker_flag = flag.clone();
        let job = tokio::task::spawn_blocking(move || {
            let _permit = permit;
            let _sweeping = Gauge::new(&counters, |c| &c.sweeps_running);
            let _running = Gauge::running(&counters);
            // The flag also stops the point in flight (softlub::solve::cancel).
            softlub::solve::cancel::with_flag(worker_flag.clone(), || {
                catch_unwind(AssertUnwindSafe(|| {
                    work(&plan, &row_tx, &worker_flag, &counters)
                }))
            })
        });
        loop {
            tokio::select! {
                row = row_rx.recv() => match row {
                    Some(ev) => {
                        if tx.send(ev).await.is_err() {
                            // The client went away: stop at the next point.
                            flag.store(true, Ordering::SeqCst);
                            return;
                        }
                    }
                    None => break,
                },
                _ = &mut deadline => {
                    flag.store(true, Ordering::SeqCst);
                    tx.send(over_time()).await.ok();
                    return;
                }
            }
        }
        let last = match job.await {
            Ok(Ok(done)) => event(
                "end",
                &json!({
                    "done": done, "total": total, "cancelled": done < total,
                    "elapsed_s": t0.elapsed().as_secs_f64(),
                }),
            ),
            Ok(Err(p)) => event(
                "error",
                &ApiError::internal(format!(
                    "internal error (a bug in softlub, please report it): {}",
                    panic_message(&*p)
                ))
                .body(),
            ),
            Err(e) => event(
                "error",
                &ApiError::internal(format!("internal error: {e}")).body(),
            ),
        };
        tx.send(last).await.ok();
    });
    let stream = CancelOnDrop {
        inner: tokio_stream::StreamExt::map(
            tokio_stream::wrappers::ReceiverStream::new(rx),
            Ok::<Event, Infallible>,
        ),
        cancel,
    };
    Ok(Sse::new(stream)
        .keep_alive(KeepAlive::new().interval(Duration::from_secs(1)))
        .into_response())
}

fn sweep_over_time(d: Duration) -> ApiError {
    ApiError::limit(
        axum::http::StatusCode::SERVICE_UNAVAILABLE,
        limit::SWEEP_TIME_LIMIT,
        format!(
            "the sweep took longer than this server's limit of {} s \
             (the sweep_time_limit limit, set by `softlub serve {}`); \
             use fewer points or a shorter t_end",
            d.as_secs_f64(),
            limit::SWEEP_TIME_LIMIT.flag
        ),
    )
}
