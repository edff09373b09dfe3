//! What `POST /v1/analyses` and `POST /v1/studies` answer alike: the `Idempotency-Key` and the
//! hash of the request it came with, the `202` of a new or replayed submission, a key reused
//! with another body, a full queue and a service that is stopping.

use axum::Json;
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use serde_json::Value;

use crate::service::digest::{canonical, sha256_hex};
use crate::service::problem::{Kind, Problem};
use crate::service::queue::IdempotencyKey;

/// Seconds a client is asked to wait before retrying when the queue is full or the service is
/// stopping.
pub const RETRY_AFTER_S: u64 = 5;

/// Length of an `Idempotency-Key` (visible ASCII characters); the OpenAPI schema states the
/// same constant (src/service/openapi/bounds.rs).
pub const IDEMPOTENCY_KEY_LEN: std::ops::RangeInclusive<usize> = 1..=255;

/// The `Idempotency-Key` header, if any (1 to 255 visible ASCII characters), with the hash of
/// the request's canonical body: a retry with the same key and an equal body is a replay.
pub fn request_key(headers: &HeaderMap, body: &Value) -> Result<Option<IdempotencyKey>, Problem> {
    let Some(raw) = headers.get("idempotency-key") else {
        return Ok(None);
    };
    // two keys: which retry this is would be a guess
    if headers.get_all("idempotency-key").iter().nth(1).is_some() {
        return Err(Problem::new(
            Kind::BadRequest,
            "Idempotency-Key is given more than once; give one key",
        ));
    }
    match raw.to_str() {
        Ok(key)
            if IDEMPOTENCY_KEY_LEN.contains(&key.len())
                && key.bytes().all(|b| b.is_ascii_graphic()) =>
        {
            Ok(Some(IdempotencyKey {
                key: key.to_string(),
                request_hash: sha256_hex(canonical(body).as_bytes()),
            }))
        }
        _ => Err(Problem::new(
            Kind::BadRequest,
            format!(
                "Idempotency-Key must be {} to {} visible ASCII characters",
                IDEMPOTENCY_KEY_LEN.start(),
                IDEMPOTENCY_KEY_LEN.end()
            ),
        )),
    }
}

/// Refuses new submissions once the service is stopping.
pub fn refuse_when_stopping(stopping: bool) -> Result<(), Problem> {
    if stopping {
        Err(
            Problem::new(Kind::Unavailable, "the service is shutting down")
                .retry_after(RETRY_AFTER_S),
        )
    } else {
        Ok(())
    }
}

/// `202 Accepted` with the resource at `location`; `replayed` when it answers a retry with a
/// known key (`Idempotent-Replayed: true`).
pub fn accepted(location: &str, body: impl Serialize, replayed: bool) -> Response {
    with_location(
        (StatusCode::ACCEPTED, Json(body)).into_response(),
        location,
        replayed,
    )
}

/// `response` with the `Location` of what it accepted, and whether it is a replay.
pub fn with_location(mut response: Response, location: &str, replayed: bool) -> Response {
    let headers = response.headers_mut();
    if let Ok(v) = HeaderValue::from_str(location) {
        headers.insert(header::LOCATION, v);
    }
    if replayed {
        headers.insert("idempotent-replayed", HeaderValue::from_static("true"));
    }
    response
}

/// The key was first sent with a different body.
pub fn key_reused() -> Problem {
    Problem::new(
        Kind::IdempotencyKeyReused,
        "this Idempotency-Key was first sent with a different body; use a new key for a new \
         request",
    )
}

/// The queue cannot take the submission now; `detail` says what it holds.
pub fn queue_full(detail: String) -> Problem {
    Problem::new(Kind::QueueFull, detail).retry_after(RETRY_AFTER_S)
}
