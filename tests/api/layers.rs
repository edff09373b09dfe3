//! The tower-http layers (request ids generated or propagated, CORS, readiness) and the
//! listener's keep-alive hint.

use std::sync::Arc;

use serde_json::Value;

use crate::fake::FakeEngine;
use crate::helpers::spawn_app_with;

#[tokio::test]
async fn request_ids_are_generated_or_propagated() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let response = app.get("/healthz").await;
    let generated = response.headers()["x-request-id"]
        .to_str()
        .unwrap()
        .to_string();
    assert!(uuid::Uuid::parse_str(&generated).is_ok(), "{generated}");
    let response = app
        .client
        .get(app.url("/v1/analyses/not-an-id"))
        .header("x-request-id", "client-chosen-42")
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 404);
    assert_eq!(response.headers()["x-request-id"], "client-chosen-42");
}

#[tokio::test]
async fn cors_preflight_allows_the_api_from_a_browser() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let response = app
        .client
        .request(reqwest::Method::OPTIONS, app.url("/v1/analyses"))
        .header("origin", "https://review.example")
        .header("access-control-request-method", "POST")
        .header(
            "access-control-request-headers",
            "content-type,idempotency-key",
        )
        .send()
        .await
        .unwrap();
    assert!(response.status().is_success());
    assert_eq!(response.headers()["access-control-allow-origin"], "*");
    let methods = response.headers()["access-control-allow-methods"]
        .to_str()
        .unwrap();
    assert!(
        methods.contains("POST") && methods.contains("DELETE"),
        "{methods}"
    );
    let response = app
        .client
        .get(app.url("/healthz"))
        .header("origin", "https://review.example")
        .send()
        .await
        .unwrap();
    let exposed = response.headers()["access-control-expose-headers"]
        .to_str()
        .unwrap();
    assert!(exposed.contains("location"), "{exposed}");
}

#[tokio::test]
async fn readiness_reports_workers_and_queue() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.queue_capacity = 7;
    });
    let ready: Value = app.get("/readyz").await.json().await.unwrap();
    assert_eq!(ready["status"], "ready");
    assert_eq!(ready["workers"], 1);
    assert_eq!(ready["queue"]["capacity"], 7);
    assert_eq!(ready["queue"]["queued"], 0);
}

/// An idle keep-alive connection is closed by the header timeout; every response says after how
/// long, so that a client's pool can retire the connection first (see `service::listen`).
#[tokio::test]
async fn every_response_states_the_idle_keep_alive_timeout() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.header_timeout = std::time::Duration::from_secs(7);
    });
    for path in ["/healthz", "/v1/analyses/not-an-id", "/v1/analyses"] {
        let response = app.get(path).await;
        assert_eq!(response.headers()["keep-alive"], "timeout=7", "{path}");
    }
}
