//! `/openapi.yaml`: the API contract, generated from the code (crate::service::openapi; the
//! committed `openapi/openapi.yaml` is the same text, a test checks it).

use std::sync::OnceLock;

use axum::http::header;
use axum::response::{IntoResponse, Response};

use crate::service::problem::{Kind, Problem};

/// The generated document, once per process (it does not change while the process runs).
fn text() -> &'static Result<String, String> {
    static TEXT: OnceLock<Result<String, String>> = OnceLock::new();
    TEXT.get_or_init(|| crate::service::openapi::yaml().map_err(|e| e.to_string()))
}

#[utoipa::path(
    get,
    path = "/openapi.yaml",
    tag = "operation",
    operation_id = "openapi",
    summary = "This document",
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The OpenAPI description of the API (this file, as YAML).", content_type = "application/yaml", body = crate::service::openapi::schemas::OpenApiDocument),
        (status = 500, response = crate::service::openapi::responses::Internal)
    )
)]
pub async fn openapi_yaml() -> Response {
    match text() {
        Ok(text) => ([(header::CONTENT_TYPE, "application/yaml")], text.as_str()).into_response(),
        Err(e) => Problem::new(Kind::Internal, e.clone()).into_response(),
    }
}
