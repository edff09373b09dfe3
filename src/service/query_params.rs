//! Query parameters an operation does not define are refused on every route: `400
//! bad-request` naming the parameter and the ones the operation takes. Without this layer, a
//! parameter the handler does not read is ignored silently, so a client's mistake looks like a
//! success: `GET /v1/analyses/{id}/results?format=csv` answered JSON, and
//! `GET /v1/studies/{id}?wait=30` (the analyses' long-poll) answered at once, which a client
//! polling in a loop would turn into a busy loop.
//!
//! What each operation takes is read from the OpenAPI contract (its `in: query` parameters),
//! so the layer and the document cannot disagree. The handlers' own extractors
//! (crate::service::extract::QueryParams, `deny_unknown_fields`) still judge the values.

use axum::extract::{MatchedPath, Query, Request, State};
use axum::http::Method;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::operations::Operations;
use super::problem::{Kind, Problem};

/// The first parameter of `query` that `method` on `path` does not take (as `operations`, the
/// contract's, state it), as a problem.
fn refuse(operations: &Operations, method: &Method, path: &str, query: &str) -> Option<Problem> {
    let takes = &operations.of(method, path)?.query;
    // an undecodable query is left to the handler's extractor, which names the fault
    let Query(pairs) =
        Query::<Vec<(String, String)>>::try_from_uri(&format!("/?{query}").parse().ok()?).ok()?;
    let (unknown, _) = pairs
        .iter()
        .find(|(name, _)| !takes.iter().any(|t| t == name))?;
    let shown: String = unknown.chars().take(64).collect();
    let detail = if takes.is_empty() {
        format!("unknown query parameter {shown:?}: {method} {path} takes none")
    } else {
        format!(
            "unknown query parameter {shown:?}: {method} {path} takes {}",
            takes.join(", ")
        )
    };
    Some(Problem::new(Kind::BadRequest, detail))
}

/// The layer (on the router, where the matched route is known): a request with a query
/// parameter its operation does not take is answered `400` before its handler runs.
pub async fn enforce(
    State(operations): State<Operations>,
    request: Request,
    next: Next,
) -> Response {
    let refused = match (
        request.uri().query(),
        request.extensions().get::<MatchedPath>(),
    ) {
        (Some(query), Some(path)) if !query.is_empty() => {
            refuse(&operations, request.method(), path.as_str(), query)
        }
        _ => None,
    };
    match refused {
        Some(problem) => problem.into_response(),
        None => next.run(request).await,
    }
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;

    fn declared() -> Operations {
        Operations::from_contract(&json!({
            "paths": {
                "/v1/analyses": {
                    "get": { "parameters": [
                        { "name": "limit", "in": "query" },
                        { "name": "before", "in": "query" },
                    ]},
                    "post": {},
                },
                "/v1/analyses/{id}": {
                    "get": { "parameters": [
                        { "name": "id", "in": "path" },
                        { "name": "wait", "in": "query" },
                    ]},
                },
            }
        }))
    }

    #[test]
    fn a_parameter_the_operation_does_not_take_is_named_with_those_it_takes() {
        let d = declared();
        let problem = refuse(&d, &Method::GET, "/v1/analyses", "limit=5&limt=5")
            .expect("limt is not a parameter of the list");
        assert!(
            problem.detail().contains("\"limt\""),
            "{}",
            problem.detail()
        );
        assert!(problem.detail().contains("takes limit, before"));
        let problem = refuse(&d, &Method::POST, "/v1/analyses", "wait=3")
            .expect("a submission takes no query");
        assert!(
            problem.detail().contains("takes none"),
            "{}",
            problem.detail()
        );
        // a path parameter is not a query parameter
        assert!(refuse(&d, &Method::GET, "/v1/analyses/{id}", "id=1").is_some());
    }

    #[test]
    fn declared_parameters_and_operations_the_contract_does_not_have_pass() {
        let d = declared();
        assert!(refuse(&d, &Method::GET, "/v1/analyses", "limit=5&before=x").is_none());
        assert!(refuse(&d, &Method::HEAD, "/v1/analyses/{id}", "wait=1").is_none());
        assert!(refuse(&d, &Method::PUT, "/v1/analyses", "x=1").is_none());
        assert!(refuse(&d, &Method::GET, "/v2/other", "x=1").is_none());
    }
}
