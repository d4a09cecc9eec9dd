//! The page and its assets, embedded in the binary (nothing is fetched at
//! run time, the page works offline).

use crate::error::ApiError;
use axum::extract::Path;
use axum::http::{header, StatusCode};
use axum::response::{Html, IntoResponse, Response};

/// The page.
pub const INDEX_HTML: &str = include_str!("../assets/index.html");

/// Every asset under `/assets/`: name, content type, bytes.
pub const ASSETS: [(&str, &str, &str); 5] = [
    (
        "app.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/app.js"),
    ),
    (
        "app.css",
        "text/css; charset=utf-8",
        include_str!("../assets/app.css"),
    ),
    (
        "uPlot.iife.min.js",
        "text/javascript; charset=utf-8",
        include_str!("../assets/vendor/uplot-1.6.32/uPlot.iife.min.js"),
    ),
    (
        "uPlot.min.css",
        "text/css; charset=utf-8",
        include_str!("../assets/vendor/uplot-1.6.32/uPlot.min.css"),
    ),
    (
        "uPlot-LICENSE.txt",
        "text/plain; charset=utf-8",
        include_str!("../assets/vendor/uplot-1.6.32/LICENSE"),
    ),
];

/// `GET /`.
pub async fn index() -> Html<&'static str> {
    Html(INDEX_HTML)
}

/// `GET /assets/{name}`.
pub async fn asset(Path(name): Path<String>) -> Result<Response, ApiError> {
    match ASSETS.iter().find(|(n, _, _)| *n == name) {
        Some((_, ty, body)) => Ok((
            [
                (header::CONTENT_TYPE, *ty),
                (header::CACHE_CONTROL, "no-cache"),
            ],
            *body,
        )
            .into_response()),
        None => Err(ApiError {
            status: StatusCode::NOT_FOUND,
            field: None,
            message: format!("no asset named {name:?}"),
            limit: None,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_references_only_embedded_assets() {
        // Every src= / href= of the page is one of ASSETS (no CDN, no external URL).
        for attr in ["src=\"", "href=\""] {
            for part in INDEX_HTML.split(attr).skip(1) {
                let url = part.split('"').next().unwrap();
                if url.starts_with('#') {
                    continue;
                }
                let name = url.strip_prefix("/assets/").unwrap_or_else(|| {
                    panic!("page references {url:?}, which is not an embedded asset")
                });
                assert!(
                    ASSETS.iter().any(|(n, _, _)| *n == name),
                    "page references missing asset {name}"
                );
            }
        }
        for (name, _, body) in ASSETS {
            assert!(!body.is_empty(), "{name} is empty");
            assert!(!body.contains("http://cdn"), "{name} loads from a CDN");
        }
    }
}
