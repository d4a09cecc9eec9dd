//! Where solves run: a capped number at once on blocking threads, a bounded
//! queue in front, a time limit, and panics caught.

use crate::error::ApiError;
use crate::limits::{limit, Limits};
use axum::http::StatusCode;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// Counters shown by `/api/health`.
#[derive(Debug, Default)]
pub struct Counters {
    /// Solves running now (runs, predictions, sweeps).
    pub running: AtomicUsize,
    /// Requests waiting for a solve slot.
    pub queued: AtomicUsize,
    /// Sweeps running now.
    pub sweeps_running: AtomicUsize,
    /// Sweep points evaluated since the server started.
    pub sweep_points: AtomicU64,
    /// Requests answered with a result since the server started.
    pub completed: AtomicU64,
    /// Most solves ever running at once (never above `max_concurrent`).
    pub peak_running: AtomicUsize,
    /// Runs and predictions stopped part way because their client went away
    /// or their time limit passed.
    pub cancelled: AtomicU64,
}

/// The solve slots of one server.
#[derive(Debug)]
pub struct Pool {
    slots: Arc<Semaphore>,
    max_queue: usize,
    /// Live counters.
    pub counters: Arc<Counters>,
}

/// Decrements a counter when dropped (also on cancellation and panics).
pub(crate) struct Gauge(Arc<Counters>, fn(&Counters) -> &AtomicUsize);

impl Gauge {
    pub(crate) fn new(c: &Arc<Counters>, f: fn(&Counters) -> &AtomicUsize) -> Gauge {
        f(c).fetch_add(1, Ordering::SeqCst);
        Gauge(c.clone(), f)
    }

    /// A gauge of running solves, which also records the peak.
    pub(crate) fn running(c: &Arc<Counters>) -> Gauge {
        let now = c.running.fetch_add(1, Ordering::SeqCst) + 1;
        c.peak_running.fetch_max(now, Ordering::SeqCst);
        Gauge(c.clone(), |c| &c.running)
    }
}

impl Drop for Gauge {
    fn drop(&mut self) {
        (self.1)(&self.0).fetch_sub(1, Ordering::SeqCst);
    }
}

/// A panic payload in words.
pub(crate) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

impl Pool {
    /// Slots and queue from the limits.
    pub fn new(limits: &Limits) -> Pool {
        Pool {
            slots: Arc::new(Semaphore::new(limits.max_concurrent)),
            max_queue: limits.max_queue,
            counters: Arc::new(Counters::default()),
        }
    }

    /// Wait for a slot (at most `max_queue` waiting), or 503.
    pub(crate) async fn slot(&self) -> Result<OwnedSemaphorePermit, ApiError> {
        if self.counters.queued.load(Ordering::SeqCst) >= self.max_queue {
            return Err(busy(self.max_queue));
        }
        let _waiting = Gauge::new(&self.counters, |c| &c.queued);
        self.slots
            .clone()
            .acquire_owned()
            .await
            .map_err(|_| ApiError::internal("the server is shutting down"))
    }

    /// Run `f` on a blocking thread once a slot is free, within `time_limit`
    /// (queueing included). A panic in `f` becomes a 500. When the time
    /// limit passes or the client goes away (the request's future is
    /// dropped), the solve's cancellation flag is set
    /// ([`softlub::solve::cancel`]): the run stops at its next integrator
    /// step and gives its slot back. The slot is held until `f` returns, so
    /// the cap on concurrent solves holds.
    pub async fn solve<T: Send + 'static>(
        &self,
        time_limit: Duration,
        f: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
    ) -> Result<T, ApiError> {
        let counters = self.counters.clone();
        let cancel = CancelOnDrop(Arc::new(AtomicBool::new(false)));
        let flag = cancel.0.clone();
        let work = async {
            let permit = self.slot().await?;
            let handle = tokio::task::spawn_blocking(move || {
                let _permit = permit;
                let _running = Gauge::running(&counters);
                if flag.load(Ordering::SeqCst) {
                    // Cancelled while waiting for the thread.
                    return Err(ApiError::internal("cancelled before it started"));
                }
                let r = softlub::solve::cancel::with_flag(flag, || {
                    let r = catch_unwind(AssertUnwindSafe(f));
                    if softlub::solve::cancel::requested() && !matches!(r, Ok(Ok(_))) {
                        counters.cancelled.fetch_add(1, Ordering::SeqCst);
                    }
                    r
                });
                r.unwrap_or_else(|p| {
                    Err(ApiError::internal(format!(
                        "internal error (a bug in softlub, please report it): {}",
                        panic_message(&*p)
                    )))
                })
            });
            match handle.await {
                Ok(r) => r,
                Err(e) => Err(ApiError::internal(format!("internal error: {e}"))),
            }
        };
        let out = match tokio::time::timeout(time_limit, work).await {
            Ok(r) => r,
            Err(_) => Err(over_time(time_limit)),
        };
        drop(cancel);
        if out.is_ok() {
            self.counters.completed.fetch_add(1, Ordering::SeqCst);
        }
        out
    }
}

/// Sets a solve's cancellation flag when dropped: when the answer is ready
/// (the solve has returned, so nothing is left to stop), when the time limit
/// passes, or when the client goes away and the server drops the request.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::SeqCst);
    }
}

/// 503: the queue is full.
pub(crate) fn busy(max_queue: usize) -> ApiError {
    ApiError::limit(
        StatusCode::SERVICE_UNAVAILABLE,
        limit::MAX_QUEUE,
        format!(
            "the server is busy: {max_queue} requests are already waiting for a solve slot \
             (the max_queue limit, set by `softlub serve {}`); try again shortly",
            limit::MAX_QUEUE.flag
        ),
    )
}

/// 503: the per-request time limit passed.
pub(crate) fn over_time(d: Duration) -> ApiError {
    ApiError::limit(
        StatusCode::SERVICE_UNAVAILABLE,
        limit::TIME_LIMIT,
        format!(
            "the request took longer than this server's time limit of {} s \
             (the time_limit limit, set by `softlub serve {}`); \
             shorten t_end, coarsen the grid or loosen rtol",
            d.as_secs_f64(),
            limit::TIME_LIMIT.flag
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool(max_concurrent: usize, max_queue: usize) -> Pool {
        Pool::new(&Limits {
            max_concurrent,
            max_queue,
            ..Limits::default()
        })
    }

    #[tokio::test]
    async fn a_panic_is_a_500_and_the_slot_comes_back() {
        let p = pool(1, 4);
        let e = p
            .solve(Duration::from_secs(5), || -> Result<(), ApiError> {
                panic!("boom")
            })
            .await
            .unwrap_err();
        assert_eq!(e.status, StatusCode::INTERNAL_SERVER_ERROR);
        assert!(e.message.contains("boom"), "{}", e.message);
        let ok = p.solve(Duration::from_secs(5), || Ok(7)).await;
        assert_eq!(ok, Ok(7));
        assert_eq!(p.counters.running.load(Ordering::SeqCst), 0);
    }

    #[tokio::test]
    async fn over_the_time_limit_is_a_503_naming_the_flag() {
        let p = pool(1, 4);
        let e = p
            .solve(Duration::from_millis(20), || {
                std::thread::sleep(Duration::from_millis(300));
                Ok(())
            })
            .await
            .unwrap_err();
        assert_eq!(e.status, StatusCode::SERVICE_UNAVAILABLE);
        assert_eq!(e.limit, Some("time_limit"));
        assert!(e.message.contains("--time-limit"), "{}", e.message);
    }

    #[tokio::test]
    async fn a_full_queue_is_a_503_naming_the_flag() {
        let p = Arc::new(pool(1, 1));
        // One solve holds the slot, one waits: the third is refused.
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        let p1 = p.clone();
        let hold = tokio::spawn(async move {
            p1.solve(Duration::from_secs(10), move || {
                rx.recv().ok();
                Ok(())
            })
            .await
        });
        while p.counters.running.load(Ordering::SeqCst) == 0 {
            tokio::time::sleep(Duration::from_millis(2)).await;
        }
        let p2 = p.clone();
        let wait = tokio::spawn(async move { p2.solve(Duration::from_secs(10), || Ok(())).await });
        while p.counters.queued.load(Ordering::SeqCst) == 0 {
            tokio::time::sleep(Duration::from_millis(2)).await;
        }
        let e = p
            .solve(Duration::from_secs(10), || Ok(()))
            .await
            .unwrap_err();
        assert_eq!(e.limit, Some("max_queue"));
        tx.send(()).unwrap();
        assert_eq!(hold.await.unwrap(), Ok(()));
        assert_eq!(wait.await.unwrap(), Ok(()));
    }
}
