//! The router and its tower-http layers.

use std::sync::{Arc, OnceLock};

use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderName, Method, Request, header};
use axum::middleware::{from_fn_with_state, map_response};
use axum::{Extension, Router};
use tower::ServiceBuilder;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{Any, CorsLayer};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use tracing::Level;
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use super::auth;
use super::deadline::{self, Deadlines};
use super::operations::Operations;
use super::problem::{StorageFailed, ensure_problem_json};
use super::routes::{analyses, blades, health, openapi, rotors, studies};
use super::state::Shared;

/// The operations whose time limit starts after the long-poll's `max_wait`: the long-poll
/// alone (a `DELETE` on the same path waits on nothing but the database, and has the time
/// limit of every other operation).
fn long_poll_routes() -> OpenApiRouter<Arc<Shared>> {
    OpenApiRouter::new().routes(routes!(analyses::get))
}

/// Every other operation.
fn other_routes() -> OpenApiRouter<Arc<Shared>> {
    OpenApiRouter::new()
        .routes(routes!(health::healthz))
        .routes(routes!(health::readyz))
        .routes(routes!(openapi::openapi_yaml))
        .routes(routes!(blades::list, blades::create))
        .routes(routes!(blades::get))
        .routes(routes!(rotors::list, rotors::create))
        .routes(routes!(rotors::get))
        .routes(routes!(analyses::list, analyses::submit))
        .routes(routes!(analyses::cancel))
        .routes(routes!(analyses::results))
        .routes(routes!(analyses::results_csv))
        .routes(routes!(analyses::onsets))
        .routes(routes!(analyses::plot_svg))
        // design studies (docs/SERVICE.md, "Design studies")
        .routes(routes!(studies::list, studies::submit))
        .routes(routes!(studies::get, studies::cancel))
        .routes(routes!(studies::results))
        .routes(routes!(studies::results_csv))
}

/// Every operation with its documentation (each handler's `#[utoipa::path]`, collected by
/// utoipa-axum as the route is added: a route cannot be served undocumented). The OpenAPI
/// document is this router's (crate::service::openapi).
pub fn api_routes() -> OpenApiRouter<Arc<Shared>> {
    OpenApiRouter::with_openapi(crate::service::openapi::ApiDoc::openapi())
        .merge(other_routes())
        .merge(long_poll_routes())
}

/// The OpenAPI contract of [`api_routes`] as YAML: the text of `openapi/openapi.yaml`.
pub fn openapi_yaml() -> Result<String, crate::service::openapi::GenerateError> {
    crate::service::openapi::yaml(&api_routes().into_openapi())
}

/// [`openapi_yaml`], generated once per process (it does not change while the process runs).
fn contract() -> openapi::Contract {
    static CONTRACT: OnceLock<openapi::Contract> = OnceLock::new();
    CONTRACT
        .get_or_init(|| openapi::Contract::new(openapi_yaml().map_err(|e| e.to_string())))
        .clone()
}

/// What each operation of [`api_routes`] takes and answers, read once per process from its
/// contract (crate::service::operations).
fn operations() -> Operations {
    static OPERATIONS: OnceLock<Operations> = OnceLock::new();
    OPERATIONS
        .get_or_init(|| {
            crate::service::openapi::document(&api_routes().into_openapi())
                .map(|contract| Operations::from_contract(&contract))
                .unwrap_or_default()
        })
        .clone()
}

/// The API's router: the routes of [`api_routes`] with their time limits and the layers.
pub fn router(shared: Arc<Shared>) -> Router {
    let config = &shared.config;
    // the long-poll may take up to `max_wait`; its time limit starts after that
    let (long_poll, _) = long_poll_routes().split_for_parts();
    // the client's part (its body) answers 408, the service's part 503 (super::deadline)
    let long_poll = long_poll.layer(from_fn_with_state(
        Deadlines {
            body: config.request_timeout,
            handler: config.max_wait + config.request_timeout,
            body_limit_bytes: config.body_limit_bytes,
        },
        deadline::limit,
    ));
    let (api, _) = other_routes().split_for_parts();
    let api = api.layer(from_fn_with_state(
        Deadlines {
            body: config.request_timeout,
            handler: config.request_timeout,
            body_limit_bytes: config.body_limit_bytes,
        },
        deadline::limit,
    ));
    let cors = CorsLayer::new()
        .allow_origin(Any)
        .allow_methods([Method::GET, Method::POST, Method::DELETE])
        .allow_headers([
            header::CONTENT_TYPE,
            header::ACCEPT,
            header::AUTHORIZATION,
            HeaderName::from_static("idempotency-key"),
        ])
        .expose_headers([
            header::LOCATION,
            header::RETRY_AFTER,
            HeaderName::from_static("x-request-id"),
            HeaderName::from_static("idempotent-replayed"),
        ]);
    let body_limit = config.body_limit_bytes;
    let noted = Arc::clone(&shared);
    api.merge(long_poll)
        .layer(Extension(contract()))
        // a request that failed on storage keeps `/readyz` not ready for a while
        .layer(map_response(move |response: axum::response::Response| {
            let noted = Arc::clone(&noted);
            async move {
                if let Some(StorageFailed(reason)) = response.extensions().get::<StorageFailed>() {
                    noted.storage.note_failure(reason);
                }
                response
            }
        }))
        // every success in a media type the request's Accept admits, else 406 (before the
        // handler runs when the contract shows it)
        .layer(from_fn_with_state(operations(), super::negotiate::enforce))
        // a query parameter the operation does not take is a 400, not ignored
        .layer(from_fn_with_state(
            operations(),
            super::query_params::enforce,
        ))
        // outside the routes, so that an unauthenticated request learns nothing of them
        .layer(from_fn_with_state(Arc::clone(&shared), auth::require_token))
        .with_state(shared)
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(RequestBodyLimitLayer::new(body_limit))
        // outside the limit layers, so that their bare 413 becomes a problem
        .layer(map_response(move |response| {
            ensure_problem_json(response, body_limit)
        }))
        .layer(
            ServiceBuilder::new()
                .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
                .layer(
                    TraceLayer::new_for_http()
                        .make_span_with(|request: &Request<_>| {
                            let request_id = request
                                .headers()
                                .get("x-request-id")
                                .and_then(|v| v.to_str().ok())
                                .unwrap_or("-");
                            tracing::info_span!(
                                "request",
                                method = %request.method(),
                                uri = %request.uri(),
                                request_id,
                            )
                        })
                        .on_response(DefaultOnResponse::new().level(Level::INFO)),
                )
                .layer(PropagateRequestIdLayer::x_request_id())
                .layer(cors)
                // before the compression, which would answer its own 406 after the handler
                .layer(axum::middleware::from_fn(super::content_coding::decide))
                .layer(CompressionLayer::new()),
        )
}
