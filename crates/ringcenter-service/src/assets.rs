//! The operator's page, compiled into the binary: neither building nor running needs anything
//! from outside. Every file under `assets/` is listed in [`ASSETS`] with its content type;
//! the page of issue 15 replaces `assets/index.html` and adds its files here.

use crate::error::ApiError;
use axum::extract::Path;
use axum::http::header;
use axum::response::{IntoResponse, Response};

/// (path under /assets/, content type, bytes).
pub const ASSETS: &[(&str, &str, &[u8])] = &[("index.html", "text/html; charset=utf-8", include_bytes!("../assets/index.html"))];

fn serve(path: &str) -> Response {
    match ASSETS.iter().find(|(p, _, _)| *p == path) {
        Some((_, kind, bytes)) => ([(header::CONTENT_TYPE, *kind), (header::CACHE_CONTROL, "no-cache")], *bytes).into_response(),
        None => ApiError::not_found(format!("no asset {path}")).into_response(),
    }
}

pub async fn index() -> Response {
    serve("index.html")
}

pub async fn asset(Path(path): Path<String>) -> Response {
    serve(&path)
}
