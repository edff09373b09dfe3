//! Content negotiation is decided before anything runs (crate::service::negotiate,
//! crate::service::content_coding): a request whose `Accept` admits none of the types its
//! operation answers, or whose `Accept-Encoding` admits neither gzip nor identity, is a `406`
//! problem, and nothing is stored, queued or cancelled for a client that is told it was
//! refused. Before, both 406s were made of the handler's finished answer: a submission was
//! committed, a DELETE cancelled, and tower-http's compression sent the success body (or a 404
//! problem) under its 406.

use std::sync::Arc;
use std::time::Duration;

use serde_json::{Value, json};

use crate::fake::FakeEngine;
use crate::helpers::{TestApp, expect_problem, spawn_app_with};

/// The ids of the analyses stored.
async fn analyses(app: &TestApp) -> Vec<Value> {
    let list: Value = app.get("/v1/analyses").await.json().await.unwrap();
    list["items"].as_array().unwrap().clone()
}

/// Each write path with each refusing header is a 406 problem, and leaves nothing behind.
#[tokio::test]
async fn a_refusing_accept_or_accept_encoding_is_406_before_anything_is_stored_or_cancelled() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    let refusals = [
        ("accept", "text/html"),
        ("accept-encoding", "identity;q=0"),
        ("accept-encoding", "gzip;q=0, identity;q=0"),
        ("accept-encoding", "*;q=0"),
    ];
    for (name, value) in refusals {
        for (path, body) in [
            ("/v1/analyses", json!({ "analysis": "fake", "points": 1 })),
            (
                "/v1/studies",
                json!({ "base": { "analysis": "fake", "points": 1 }, "variants": [{}] }),
            ),
            ("/v1/blades", crate::definitions::blade_of_stations(3)),
        ] {
            let response = app
                .client
                .post(app.url(path))
                .header(name, value)
                .json(&body)
                .send()
                .await
                .unwrap();
            assert!(response.headers().get("location").is_none(), "{path}");
            let problem = expect_problem(response, 406).await;
            assert_eq!(problem["type"], "urn:rotorflutter:problem:not-acceptable");
        }
    }
    assert!(analyses(&app).await.is_empty());
    for list in ["/v1/studies", "/v1/blades"] {
        let listed: Value = app.get(list).await.json().await.unwrap();
        assert_eq!(listed["items"], json!([]), "{list}");
    }

    // a DELETE refused so cancels nothing
    let slow = app
        .submit(&json!({ "analysis": "fake", "points": 100, "point_ms": 50 }))
        .await;
    let id = slow["id"].as_str().unwrap().to_string();
    for (name, value) in refusals {
        let response = app
            .client
            .delete(app.url(&format!("/v1/analyses/{id}")))
            .header(name, value)
            .send()
            .await
            .unwrap();
        expect_problem(response, 406).await;
    }
    let row: Value = app
        .get(&format!("/v1/analyses/{id}"))
        .await
        .json()
        .await
        .unwrap();
    assert!(
        matches!(row["status"].as_str(), Some("queued" | "running")),
        "{row}"
    );
    app.client
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    app.wait_terminal(&id, Duration::from_secs(10)).await;
}

/// A read refused by `Accept-Encoding` is a 406 problem, never a success body or another
/// status's body under a 406; what admits a coding is answered in it.
#[tokio::test]
async fn reads_are_answered_in_an_admitted_coding_or_406_as_a_problem() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 1, "pad": 10_000 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    app.wait_terminal(&id, Duration::from_secs(10)).await;
    let get = |path: String, coding: &'static str| {
        app.client
            .get(app.url(&path))
            .header("accept-encoding", coding)
            .send()
    };
    for path in [
        "/healthz".to_string(),
        format!("/v1/analyses/{id}/results"),
        "/v1/analyses/6f1c0a5e-2b7d-4c1e-9a3f-0d2b4e6a8c10".to_string(),
    ] {
        let refused = get(path.clone(), "identity;q=0").await.unwrap();
        let problem = expect_problem(refused, 406).await;
        assert!(
            problem["detail"]
                .as_str()
                .unwrap()
                .contains("Accept-Encoding"),
            "{path}: {problem}"
        );
    }
    // identity refused, gzip admitted: gzip
    let gzipped = get(format!("/v1/analyses/{id}/results"), "identity;q=0, gzip")
        .await
        .unwrap();
    assert_eq!(gzipped.status(), 200);
    assert_eq!(
        gzipped
            .headers()
            .get("content-encoding")
            .map(|v| v.as_bytes()),
        Some(&b"gzip"[..]),
        "{:?}",
        gzipped.headers()
    );
    // gzip refused, identity admitted by default: no coding
    let plain = get(format!("/v1/analyses/{id}/results"), "gzip;q=0")
        .await
        .unwrap();
    assert_eq!(plain.status(), 200);
    assert!(plain.headers().get("content-encoding").is_none());
    let body: Value = plain.json().await.unwrap();
    assert!(body.is_object());
}
