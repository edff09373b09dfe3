//! The router and its tower-http layers.

use std::sync::Arc;

use axum::Router;
use axum::extract::DefaultBodyLimit;
use axum::http::{HeaderName, Method, Request, StatusCode, header};
use axum::middleware::{from_fn_with_state, map_response};
use axum::routing::get;
use tower::ServiceBuilder;
use tower_http::compression::CompressionLayer;
use tower_http::cors::{Any, CorsLayer};
use tower_http::limit::RequestBodyLimitLayer;
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::timeout::TimeoutLayer;
use tower_http::trace::{DefaultOnResponse, TraceLayer};
use tracing::Level;

use super::auth;
use super::problem::{StorageFailed, ensure_problem_json};
use super::routes::{analyses, blades, health, openapi, rotors, studies};
use super::state::Shared;

/// The API's router; `openapi/openapi.yaml` describes every route (a test checks both ways).
pub fn router(shared: Arc<Shared>) -> Router {
    let config = &shared.config;
    // the long-poll may take up to `max_wait`; its time limit starts after that
    let long_poll = Router::new()
        .route(
            "/v1/analyses/{id}",
            get(analyses::get).delete(analyses::cancel),
        )
        .layer(TimeoutLayer::with_status_code(
            StatusCode::REQUEST_TIMEOUT,
            config.max_wait + config.request_timeout,
        ));
    let api = Router::new()
        .route("/healthz", get(health::healthz))
        .route("/readyz", get(health::readyz))
        .route("/openapi.yaml", get(openapi::openapi_yaml))
        .route("/v1/blades", get(blades::list).post(blades::create))
        .route("/v1/blades/{id}", get(blades::get))
        .route("/v1/rotors", get(rotors::list).post(rotors::create))
        .route("/v1/rotors/{id}", get(rotors::get))
        .route("/v1/analyses", get(analyses::list).post(analyses::submit))
        .route("/v1/analyses/{id}/results", get(analyses::results))
        .route("/v1/analyses/{id}/results.csv", get(analyses::results_csv))
        .route("/v1/analyses/{id}/onsets", get(analyses::onsets))
        .route("/v1/analyses/{id}/plot.svg", get(analyses::plot_svg))
        // design studies (issue 14, item 3)
        .route("/v1/studies", get(studies::list).post(studies::submit))
        .route(
            "/v1/studies/{id}",
            get(studies::get).delete(studies::cancel),
        )
        .route("/v1/studies/{id}/results", get(studies::results))
        .route("/v1/studies/{id}/results.csv", get(studies::results_csv))
        .layer(TimeoutLayer::with_status_code(
            StatusCode::REQUEST_TIMEOUT,
            config.request_timeout,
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
        // outside the routes, so that an unauthenticated request learns nothing of them
        .layer(from_fn_with_state(Arc::clone(&shared), auth::require_token))
        .with_state(shared)
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(RequestBodyLimitLayer::new(body_limit))
        // outside the limit and timeout layers, so that their bare 413 and 408 become problems
        .layer(map_response(ensure_problem_json))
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
                .layer(CompressionLayer::new()),
        )
}
