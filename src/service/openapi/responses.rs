//! The reusable problem answers (`#/components/responses/...`): each is a type that a
//! handler's `#[utoipa::path]` names in `responses(...)`, so a handler lists every status it
//! can answer next to its code.

use utoipa::openapi::content::ContentBuilder;
use utoipa::openapi::response::{Response, ResponseBuilder};
use utoipa::openapi::{Ref, RefOr};

use crate::service::problem::PROBLEM_JSON;

/// An `application/problem+json` answer; `headers` are names of `#/components/headers/...`.
fn problem(
    description: &str,
    headers: &[(&str, &str)],
    example: Option<serde_json::Value>,
) -> Response {
    let mut builder = ResponseBuilder::new().description(description).content(
        PROBLEM_JSON,
        ContentBuilder::new()
            .schema(Some(Ref::from_schema_name("Problem")))
            .example(example)
            .build(),
    );
    for (name, component) in headers {
        builder = builder.header_ref(*name, Ref::new(format!("#/components/headers/{component}")));
    }
    builder.build()
}

macro_rules! problem_response {
    ($(#[$doc:meta])* $name:ident, $description:expr $(, headers = [$(($header:expr, $component:expr)),*])? $(, example = $example:expr)?) => {
        $(#[$doc])*
        pub struct $name;

        impl<'r> utoipa::ToResponse<'r> for $name {
            fn response() -> (&'r str, RefOr<Response>) {
                #[allow(unused_mut, unused_assignments)]
                let mut example = None;
                $(example = Some($example);)?
                (
                    stringify!($name),
                    RefOr::T(problem($description, &[$($(($header, $component)),*)?], example)),
                )
            }
        }
    };
}

problem_response!(
    Unauthorized,
    "A token is configured and the request did not carry it (`unauthorized`).",
    headers = [("WWW-Authenticate", "WwwAuthenticate")]
);
problem_response!(
    BadRequest,
    "Malformed JSON (`malformed-json`, with line and column), an object with a key twice \
     (`duplicate-key`, naming it by JSON pointer, with line and column), bad parameters \
     (`bad-request`), or a query parameter the operation does not take (`bad-request`, naming \
     it and those the operation takes)."
);
problem_response!(NotFound, "No resource with this id (`not-found`).");
problem_response!(
    NotAcceptable,
    "The request's `Accept` admits none of the media types this operation answers, or its \
     `Accept-Encoding` admits neither gzip nor identity (`not-acceptable`). Decided before \
     the operation runs: nothing is stored, queued or cancelled."
);
problem_response!(
    Conflict,
    "The analysis is not in a state that allows this (`conflict`): no results before it has \
     succeeded (a failed analysis's detail gives the reason)."
);
problem_response!(
    PayloadTooLarge,
    "The body exceeds the configured limit (`payload-too-large`; 1 MiB by default)."
);
problem_response!(
    RequestTimeout,
    "The request's body did not arrive within the request timeout (`timeout`; 30 s by \
     default): a client that declared a length and sent less, or sent it too slowly."
);
problem_response!(
    ServerTimeout,
    "The service did not answer within its time limit (`server-timeout`): its storage or its \
     work was slow; or every connection is busy with the service's own work (`unavailable`). \
     Retry after `Retry-After`.",
    headers = [("Retry-After", "RetryAfter")]
);
problem_response!(
    UnsupportedMediaType,
    "The body was sent with a media type other than JSON, or with a content coding \
     (`Content-Encoding`: bodies are read uncompressed) (`unsupported-media-type`)."
);
problem_response!(
    ValidationFailed,
    "The document is not acceptable (`validation`): `errors` lists the offending fields by \
     JSON pointer (the first 100) and `error_count` counts them all. Also an Idempotency-Key \
     reused with a different body (`idempotency-key-reused`).",
    example = serde_json::json!({
        "type": "urn:rotorflutter:problem:validation",
        "title": "The document is not acceptable",
        "status": 422,
        "detail": "2 fields of the document are not acceptable: /section/semichord_m: must be \
                   greater than zero (got -0.05); /airspeed_m_s: must be a finite number",
        "errors": [
            {"pointer": "/section/semichord_m", "message": "must be greater than zero (got -0.05)"},
            {"pointer": "/airspeed_m_s", "message": "must be a finite number"}
        ],
        "error_count": 2
    })
);
problem_response!(
    QueueFull,
    "The queue is full (`queue-full`), the service is shutting down (`unavailable`) or the \
     database cannot be written now (`storage-unavailable`).",
    headers = [("Retry-After", "RetryAfter")]
);
problem_response!(
    Unavailable,
    "Not ready (`unavailable`); the detail says why.",
    headers = [("Retry-After", "RetryAfter")]
);
problem_response!(
    StorageUnavailable,
    "The database cannot be written now (`storage-unavailable`): its file system is read-only \
     or failing, it is locked for too long, or its file was deleted or replaced under the \
     running server.",
    headers = [("Retry-After", "RetryAfter")]
);
problem_response!(
    StorageFull,
    "No room for new work (`storage-full`): the database's file system is full or has less \
     than the configured free space, or the database is above its size quota with nothing \
     finished left to evict.",
    headers = [("Retry-After", "RetryAfter")]
);
problem_response!(
    DamagedResult,
    "The stored result failed its checksum or cannot be read (`damaged-result`); the detail \
     names the analysis. Submitting the analysis again computes it anew."
);
problem_response!(
    Internal,
    "An error of the service itself (`internal`); the detail and the log say what failed."
);
