//! Errors as `application/problem+json` (RFC 9457): a stable `type`, a `title`, the `status`, a
//! human `detail` and, for validation, every offending field by JSON pointer.

use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;

use super::storage::{Failure, STORAGE_RETRY_AFTER_S, Unfit, storage_failure};
use crate::validation::{FieldError, MAX_LISTED_ERRORS, ValidationErrors};

pub const PROBLEM_JSON: &str = "application/problem+json";

/// The stable problem types of the API; each is `urn:rotorflutter:problem:<slug>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    MalformedJson,
    BadRequest,
    Unauthorized,
    UnsupportedMediaType,
    NotAcceptable,
    Validation,
    NotFound,
    MethodNotAllowed,
    Conflict,
    IdempotencyKeyReused,
    PayloadTooLarge,
    /// The client did not send its request in time (408).
    Timeout,
    /// The service did not answer in time: its storage or its work was slow (503).
    ServerTimeout,
    QueueFull,
    Unavailable,
    Internal,
    /// The database's file system is full (507).
    StorageFull,
    /// The database cannot be written now: read-only, failing, locked, or its file is gone (503).
    StorageUnavailable,
    /// A stored result failed its checksum or cannot be read (500, naming the analysis).
    DamagedResult,
    /// An object in the body has the same key twice (400).
    DuplicateKey,
}

impl Kind {
    pub fn slug(self) -> &'static str {
        match self {
            Self::MalformedJson => "malformed-json",
            Self::BadRequest => "bad-request",
            Self::Unauthorized => "unauthorized",
            Self::UnsupportedMediaType => "unsupported-media-type",
            Self::NotAcceptable => "not-acceptable",
            Self::Validation => "validation",
            Self::NotFound => "not-found",
            Self::MethodNotAllowed => "method-not-allowed",
            Self::Conflict => "conflict",
            Self::IdempotencyKeyReused => "idempotency-key-reused",
            Self::PayloadTooLarge => "payload-too-large",
            Self::Timeout => "timeout",
            Self::ServerTimeout => "server-timeout",
            Self::QueueFull => "queue-full",
            Self::Unavailable => "unavailable",
            Self::Internal => "internal",
            Self::StorageFull => "storage-full",
            Self::StorageUnavailable => "storage-unavailable",
            Self::DamagedResult => "damaged-result",
            Self::DuplicateKey => "duplicate-key",
        }
    }

    pub fn status(self) -> StatusCode {
        match self {
            Self::MalformedJson | Self::BadRequest | Self::DuplicateKey => StatusCode::BAD_REQUEST,
            Self::Unauthorized => StatusCode::UNAUTHORIZED,
            Self::UnsupportedMediaType => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Self::NotAcceptable => StatusCode::NOT_ACCEPTABLE,
            Self::Validation | Self::IdempotencyKeyReused => StatusCode::UNPROCESSABLE_ENTITY,
            Self::NotFound => StatusCode::NOT_FOUND,
            Self::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            Self::Conflict => StatusCode::CONFLICT,
            Self::PayloadTooLarge => StatusCode::PAYLOAD_TOO_LARGE,
            Self::Timeout => StatusCode::REQUEST_TIMEOUT,
            Self::QueueFull
            | Self::Unavailable
            | Self::StorageUnavailable
            | Self::ServerTimeout => StatusCode::SERVICE_UNAVAILABLE,
            Self::StorageFull => StatusCode::INSUFFICIENT_STORAGE,
            Self::Internal | Self::DamagedResult => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            Self::MalformedJson => "The request body is not valid JSON",
            Self::BadRequest => "The request is malformed",
            Self::Unauthorized => "Authentication required",
            Self::UnsupportedMediaType => "The request body must be application/json",
            Self::NotAcceptable => "No acceptable representation",
            Self::Validation => "The document is not acceptable",
            Self::NotFound => "Not found",
            Self::MethodNotAllowed => "Method not allowed",
            Self::Conflict => "The resource is not in a state that allows this",
            Self::IdempotencyKeyReused => "The Idempotency-Key was used for a different request",
            Self::PayloadTooLarge => "The request body is too large",
            Self::Timeout => "The request was not sent in time",
            Self::ServerTimeout => "The service did not answer in time",
            Self::QueueFull => "The analysis queue is full",
            Self::Unavailable => "The service is not available",
            Self::Internal => "Internal error",
            Self::StorageFull => "The service's storage is full",
            Self::StorageUnavailable => "The service's storage cannot be written now",
            Self::DamagedResult => "A stored result is damaged",
            Self::DuplicateKey => "An object of the request body has a key twice",
        }
    }

    /// The problem kind a bare error status stands for (responses that did not come from a
    /// handler of this service: the router, the body limit, the timeout).
    pub fn for_status(status: StatusCode) -> Self {
        match status {
            StatusCode::UNAUTHORIZED => Self::Unauthorized,
            StatusCode::NOT_FOUND => Self::NotFound,
            StatusCode::METHOD_NOT_ALLOWED => Self::MethodNotAllowed,
            StatusCode::PAYLOAD_TOO_LARGE => Self::PayloadTooLarge,
            StatusCode::REQUEST_TIMEOUT => Self::Timeout,
            StatusCode::UNSUPPORTED_MEDIA_TYPE => Self::UnsupportedMediaType,
            StatusCode::NOT_ACCEPTABLE => Self::NotAcceptable,
            StatusCode::UNPROCESSABLE_ENTITY => Self::Validation,
            StatusCode::CONFLICT => Self::Conflict,
            StatusCode::SERVICE_UNAVAILABLE => Self::Unavailable,
            StatusCode::INSUFFICIENT_STORAGE => Self::StorageFull,
            s if s.is_server_error() => Self::Internal,
            _ => Self::BadRequest,
        }
    }
}

/// One problem response.
#[derive(Debug)]
pub struct Problem {
    kind: Kind,
    status: StatusCode,
    detail: String,
    errors: Vec<FieldError>,
    error_count: Option<usize>,
    retry_after_s: Option<u64>,
    /// Set when the request failed on storage (see [`StorageFailed`]).
    storage_failure: Option<String>,
}

#[derive(Serialize)]
struct Body<'a> {
    #[serde(rename = "type")]
    type_: String,
    title: &'a str,
    status: u16,
    detail: &'a str,
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    errors: &'a [FieldError],
    /// How many problems there were in all (`errors` lists the first
    /// [`MAX_LISTED_ERRORS`](crate::validation::MAX_LISTED_ERRORS)).
    #[serde(skip_serializing_if = "Option::is_none")]
    error_count: Option<usize>,
}

impl Problem {
    pub fn new(kind: Kind, detail: impl Into<String>) -> Self {
        Self {
            kind,
            status: kind.status(),
            detail: detail.into(),
            errors: Vec::new(),
            error_count: None,
            retry_after_s: None,
            storage_failure: None,
        }
    }

    /// A 422 listing the offending fields: the first
    /// [`MAX_LISTED_ERRORS`](crate::validation::MAX_LISTED_ERRORS) in `errors`, how many there
    /// were in `error_count`, the first few in `detail` (a megabyte of bad entries must not
    /// make a ten-megabyte answer).
    pub fn validation(errors: ValidationErrors) -> Self {
        let n = errors.0.len();
        // a pointer and a message repeat what the client sent (an unknown key, a value), so
        // each is bounded: a 200 kB key must not come back four times over
        let errors = ValidationErrors(
            errors
                .0
                .into_iter()
                .map(|e| crate::validation::FieldError {
                    pointer: bounded(e.pointer, MAX_ECHOED_POINTER_CHARS),
                    message: bounded(e.message, MAX_ECHOED_MESSAGE_CHARS),
                })
                .collect(),
        );
        let mut p = Self::new(
            Kind::Validation,
            format!(
                "{n} field{} of the document {} not acceptable: {errors}",
                if n == 1 { "" } else { "s" },
                if n == 1 { "is" } else { "are" }
            ),
        );
        let mut listed = errors.0;
        listed.truncate(MAX_LISTED_ERRORS);
        p.errors = listed;
        p.error_count = Some(n);
        p
    }

    /// A `413` for a body over `limit_bytes`, stating the limit.
    pub fn body_too_large(limit_bytes: usize) -> Self {
        Self::new(
            Kind::PayloadTooLarge,
            format!(
                "the request body exceeds the limit of {limit_bytes} bytes ({:.2} MiB, \
                 --body-limit-bytes); store a large blade or rotor once (POST /v1/blades, \
                 /v1/rotors) and refer to it by id",
                limit_bytes as f64 / f64::from(1u32 << 20)
            ),
        )
    }

    /// A stored result of `analysis` that cannot be served as stored: logged, answered 500
    /// naming the analysis (never its damaged bytes).
    pub fn damaged(analysis: &str, what: impl std::fmt::Display) -> Self {
        tracing::error!(analysis, %what, "damaged stored result");
        Self::new(
            Kind::DamagedResult,
            format!(
                "the stored result of analysis {analysis} is damaged ({what}); it is not served. \
                 Submit the analysis again to compute it anew"
            ),
        )
    }

    pub fn not_found(what: &str, id: &str) -> Self {
        Self::new(Kind::NotFound, format!("there is no {what} with id {id:?}"))
    }

    /// An internal failure: logged in full, answered with a generic detail.
    pub fn internal(error: impl std::fmt::Display) -> Self {
        tracing::error!(%error, "internal error");
        Self::new(
            Kind::Internal,
            "the service hit an internal error; the request can be retried",
        )
    }

    pub fn retry_after(mut self, seconds: u64) -> Self {
        self.retry_after_s = Some(seconds);
        self
    }

    pub fn kind(&self) -> Kind {
        self.kind
    }

    /// What went wrong, as the answer's `detail` says it.
    pub fn detail(&self) -> &str {
        &self.detail
    }

    /// The `type` URI of a problem kind.
    pub fn type_uri(kind: Kind) -> String {
        format!("urn:rotorflutter:problem:{}", kind.slug())
    }
}

/// The longest pointer a validation problem repeats, in characters (the rest is elided).
pub const MAX_ECHOED_POINTER_CHARS: usize = 256;
/// The longest message of one field a validation problem repeats, in characters.
pub const MAX_ECHOED_MESSAGE_CHARS: usize = 512;

/// `text` cut to `max` characters, saying how many were left out.
fn bounded(text: String, max: usize) -> String {
    match text.char_indices().nth(max) {
        None => text,
        Some((cut, _)) => {
            let left_out = text[cut..].chars().count();
            format!("{}… ({left_out} more characters)", &text[..cut])
        }
    }
}

/// Marks a response whose request failed on storage, so that readiness learns of it (the
/// `note_storage_failures` layer of the router).
#[derive(Debug, Clone)]
pub struct StorageFailed(pub String);

impl From<sqlx::Error> for Problem {
    /// A storage failure (full, read-only, failing, locked) is a 507 or 503 with `Retry-After`;
    /// any other database error is internal.
    fn from(error: sqlx::Error) -> Self {
        match storage_failure(&error) {
            Some(failure) => {
                tracing::error!(%error, "storage failure");
                let (kind, detail) = match failure {
                    Failure::Full => (
                        Kind::StorageFull,
                        "the database's storage is full; retry later",
                    ),
                    Failure::Unavailable => (
                        Kind::StorageUnavailable,
                        "the database cannot be written now; retry later",
                    ),
                };
                let mut p = Self::new(kind, format!("{detail} ({error})"))
                    .retry_after(STORAGE_RETRY_AFTER_S);
                p.storage_failure = Some(error.to_string());
                p
            }
            None => Self::internal(format!("database: {error}")),
        }
    }
}

impl From<Unfit> for Problem {
    /// A database file that is gone is a 503, too little free space a 507, both with
    /// `Retry-After`.
    fn from(unfit: Unfit) -> Self {
        let kind = match unfit {
            Unfit::FileGone(_) => Kind::StorageUnavailable,
            Unfit::Full(_) => Kind::StorageFull,
        };
        Self::new(kind, unfit.detail()).retry_after(STORAGE_RETRY_AFTER_S)
    }
}

impl IntoResponse for Problem {
    fn into_response(self) -> Response {
        let body = Body {
            type_: Self::type_uri(self.kind),
            title: self.kind.title(),
            status: self.status.as_u16(),
            detail: &self.detail,
            errors: &self.errors,
            error_count: self.error_count,
        };
        let bytes = serde_json::to_vec(&body).unwrap_or_else(|_| b"{}".to_vec());
        let mut response = (self.status, bytes).into_response();
        let headers = response.headers_mut();
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        if let Some(s) = self.retry_after_s {
            headers.insert(header::RETRY_AFTER, HeaderValue::from(s));
        }
        if let Some(reason) = self.storage_failure {
            response.extensions_mut().insert(StorageFailed(reason));
        }
        response
    }
}

/// Middleware: an error response that is not problem+json yet (the router's 404 and 405, the
/// body limit's 413, the timeout's 408) is replaced by the problem for its status.
pub async fn ensure_problem_json(response: Response, body_limit_bytes: usize) -> Response {
    let status = response.status();
    if !(status.is_client_error() || status.is_server_error()) {
        return response;
    }
    let is_problem = response
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if is_problem {
        return response;
    }
    let kind = Kind::for_status(status);
    let detail = match kind {
        Kind::NotFound => "no such resource; the API is described at /openapi.yaml",
        Kind::MethodNotAllowed => "this resource does not support the method",
        Kind::PayloadTooLarge => return Problem::body_too_large(body_limit_bytes).into_response(),
        Kind::Timeout => "the request was not sent within the time limit",
        _ => kind.title(),
    };
    let retry = response.headers().get(header::RETRY_AFTER).cloned();
    let allow = response.headers().get(header::ALLOW).cloned();
    let mut p = Problem::new(kind, detail);
    p.status = status;
    let mut out = p.into_response();
    if let Some(v) = retry {
        out.headers_mut().insert(header::RETRY_AFTER, v);
    }
    if let Some(v) = allow {
        out.headers_mut().insert(header::ALLOW, v);
    }
    out
}
