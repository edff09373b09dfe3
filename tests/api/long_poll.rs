//! `?wait=SECONDS`: answers when the analysis turns terminal, or when the wait ends.

use std::time::{Duration, Instant};

use serde_json::Value;

use crate::docs;
use crate::helpers::{epoch_ms, spawn_app_configured};

#[tokio::test]
async fn a_long_poll_answers_at_completion_not_at_the_end_of_the_wait() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let id = app.submit(&docs::long(4, 10)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let asked = Instant::now();
    let body: Value = app
        .get(&format!("/v1/analyses/{id}?wait=30"))
        .await
        .json()
        .await
        .unwrap();
    let waited = asked.elapsed();
    assert_eq!(body["status"], "succeeded", "{body}");
    assert!(
        waited < Duration::from_secs(20),
        "answered after {waited:?}"
    );
    // it did wait for the run: the answer came after the analysis finished
    let now = rotorflutter::service::time::now_ms();
    assert!(epoch_ms(&body["finished_at"]) <= now);
    assert!(epoch_ms(&body["started_at"]) >= epoch_ms(&body["created_at"]));
}

#[tokio::test]
async fn a_long_poll_on_an_unfinished_analysis_ends_with_its_wait() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let running = app.submit(&docs::long(8, 11)).await;
    let queued = app.submit(&docs::long(8, 12)).await;
    let id = queued["id"].as_str().unwrap();
    let asked = Instant::now();
    let body: Value = app
        .get(&format!("/v1/analyses/{id}?wait=0.3"))
        .await
        .json()
        .await
        .unwrap();
    let waited = asked.elapsed();
    assert!(
        waited >= Duration::from_millis(300),
        "answered early, after {waited:?}"
    );
    assert!(waited < Duration::from_secs(5), "answered after {waited:?}");
    assert!(
        matches!(body["status"].as_str(), Some("queued" | "running")),
        "{body}"
    );
    for a in [&queued, &running] {
        app.client
            .delete(app.url(&format!("/v1/analyses/{}", a["id"].as_str().unwrap())))
            .send()
            .await
            .unwrap();
    }
}

/// Long-polls have half the connection limit (docs/OPERATIONS.md, "Slow clients, disks,
/// integrity and retention"): beyond it a long-poll is `503` with `Retry-After`, and a
/// submission is still answered.
#[tokio::test]
async fn long_polls_beyond_their_share_of_the_connections_are_503_and_a_submission_is_answered() {
    let app = crate::helpers::spawn_app_with(std::sync::Arc::new(crate::fake::FakeEngine), |c| {
        c.workers = 1;
        c.max_connections = 8;
    });
    let slow = app
        .submit(&serde_json::json!({ "analysis": "fake", "points": 200, "point_ms": 50 }))
        .await;
    let id = slow["id"].as_str().unwrap().to_string();
    let path = format!("/v1/analyses/{id}?wait=20");
    // the four long-polls that half of 8 connections allow, each on a connection of its own
    let waiting: Vec<_> = (0..4)
        .map(|_| {
            let client = reqwest::Client::new();
            let url = app.url(&path);
            tokio::spawn(async move { client.get(url).send().await.unwrap().status() })
        })
        .collect();
    // once the four wait (loopback connections open within milliseconds), a fifth is
    // refused at once, with Retry-After
    tokio::time::sleep(Duration::from_millis(500)).await;
    let asked = Instant::now();
    let refused = reqwest::Client::new()
        .get(app.url(&path))
        .send()
        .await
        .unwrap();
    assert!(asked.elapsed() < Duration::from_secs(2));
    assert!(refused.headers().contains_key("retry-after"));
    let problem = crate::helpers::expect_problem(refused, 503).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:unavailable");
    // a submission and a plain read are answered meanwhile
    app.submit(&serde_json::json!({ "analysis": "fake", "points": 1 }))
        .await;
    assert_eq!(app.get(&format!("/v1/analyses/{id}")).await.status(), 200);
    // the long-polls answer when the analysis ends
    app.client
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    for w in waiting {
        assert_eq!(w.await.unwrap(), 200);
    }
}
