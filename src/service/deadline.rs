//! The time limits of a request, split by who was slow (docs/OPERATIONS.md, "Time limits").
//!
//! - **The client's part**: the request body must arrive within `body` of the handler being
//!   reached (the headers have their own limit in the listener). Past it the answer is `408`:
//!   the client did not send its request in time.
//! - **The service's part**: once the body is in, the handler has `handler` to answer. Past it
//!   (a stalled database, a lock held too long) the answer is `503 server-timeout` with
//!   `Retry-After`: the service was slow, and the request may succeed later.
//!
//! Bodies are bounded by the body limit (outside this layer), so reading one whole before the
//! handler costs no more memory than the handler's own `Json` extraction would.

use std::time::Duration;

use axum::body::Body;
use axum::extract::{Request, State};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::problem::{Kind, Problem};

/// `Retry-After` of a request the service did not answer in time, in seconds.
pub const STALL_RETRY_AFTER_S: u64 = 5;

/// The two time limits of one group of routes.
#[derive(Debug, Clone, Copy)]
pub struct Deadlines {
    /// Time allowed for the client to send the request body.
    pub body: Duration,
    /// Time allowed for the service to answer once the body is in.
    pub handler: Duration,
    /// The body limit, stated in the `413` of a body over it.
    pub body_limit_bytes: usize,
}

/// Whether reading the body failed because it exceeds the body limit.
fn is_length_limit(error: &axum::Error) -> bool {
    let mut source: Option<&(dyn std::error::Error + 'static)> = Some(error);
    while let Some(e) = source {
        if e.is::<http_body_util::LengthLimitError>() {
            return true;
        }
        source = e.source();
    }
    false
}

/// Middleware: reads the body within `deadlines.body` (else `408`), then runs the handler
/// within `deadlines.handler` (else `503` with `Retry-After`).
pub async fn limit(State(deadlines): State<Deadlines>, request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    let bytes =
        match tokio::time::timeout(deadlines.body, axum::body::to_bytes(body, usize::MAX)).await {
            Ok(Ok(bytes)) => bytes,
            Ok(Err(error)) if is_length_limit(&error) => {
                return Problem::body_too_large(deadlines.body_limit_bytes).into_response();
            }
            Ok(Err(error)) => {
                return Problem::new(
                    Kind::BadRequest,
                    format!("the request body could not be read: {error}"),
                )
                .into_response();
            }
            Err(_) => {
                return Problem::new(
                    Kind::Timeout,
                    format!(
                        "the request body did not arrive within {} s",
                        deadlines.body.as_secs_f64()
                    ),
                )
                .into_response();
            }
        };
    let request = Request::from_parts(parts, Body::from(bytes));
    match tokio::time::timeout(deadlines.handler, next.run(request)).await {
        Ok(response) => response,
        Err(_) => {
            tracing::warn!(
                limit_ms = u64::try_from(deadlines.handler.as_millis()).unwrap_or(u64::MAX),
                "the service did not answer a request within its time limit"
            );
            Problem::new(
                Kind::ServerTimeout,
                format!(
                    "the service did not answer within {} s (its storage or its work was slow); \
                     retry later",
                    deadlines.handler.as_secs_f64()
                ),
            )
            .retry_after(STALL_RETRY_AFTER_S)
            .into_response()
        }
    }
}
