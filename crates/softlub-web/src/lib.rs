//! # softlub-web
//!
//! `softlub serve`: a local web explorer of the soft-lubrication zoology. One
//! page (HTML, JavaScript, CSS and the vendored uPlot plotting library, all
//! embedded in the binary) and a JSON API over the `softlub` library:
//!
//! | route | what |
//! |---|---|
//! | `GET /` | the page |
//! | `GET /api/health` | status, limits, live counters |
//! | `GET /api/presets` | the paper's figure cases |
//! | `POST /api/run` | one run: the `softlub run --json` summary plus `samples` (`?format=csv`: the trajectory CSV) |
//! | `POST /api/predict` | the closed forms: `softlub predict --json` |
//! | `POST /api/sweep` | a sweep over one or two axes, streamed as server-sent events |
//!
//! Invalid input is a 422 `{"error": {"field": ..., "message": ...}}` with the
//! library's message (field, value, allowed range). Every request is bounded
//! by the [`Limits`]. The front end only translates: every number comes from
//! the library.
#![warn(missing_docs)]

pub mod api;
pub mod assets;
pub mod engine;
pub mod error;
pub mod limits;
pub mod pool;
pub mod sweep;

pub use api::{router, AppState};
pub use error::ApiError;
pub use limits::Limits;

use std::net::SocketAddr;

/// Bind `addr` and serve until ctrl-c. `on_bound` gets the bound address
/// (with the real port when `addr` had port 0) before the first request.
///
/// # Errors
/// Invalid limits, or the address cannot be bound.
pub async fn serve(
    addr: SocketAddr,
    limits: Limits,
    on_bound: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    limits
        .validate()
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    let listener = tokio::net::TcpListener::bind(addr).await?;
    on_bound(listener.local_addr()?);
    let app = router(AppState::new(limits));
    axum::serve(listener, app)
        .with_graceful_shutdown(async {
            tokio::signal::ctrl_c().await.ok();
        })
        .await
}

/// [`serve`] on a fresh multi-threaded tokio runtime (for the command line).
///
/// # Errors
/// As [`serve`].
pub fn serve_blocking(
    addr: SocketAddr,
    limits: Limits,
    on_bound: impl FnOnce(SocketAddr),
) -> std::io::Result<()> {
    tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?
        .block_on(serve(addr, limits, on_bound))
}
