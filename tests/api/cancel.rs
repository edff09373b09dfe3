//! `DELETE /v1/analyses/{id}`: a queued analysis is cancelled at once, a running one stops
//! between points, a finished one cannot be cancelled.

use std::time::Duration;

use serde_json::Value;

use crate::docs;
use crate::helpers::{expect_problem, spawn_app_configured};

#[tokio::test]
async fn cancel_queued_and_running_analyses() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let running = app.submit(&docs::slow(20)).await;
    let queued = app.submit(&docs::slow(21)).await;
    let (running_id, queued_id) = (
        running["id"].as_str().unwrap(),
        queued["id"].as_str().unwrap(),
    );
    let limit = Duration::from_secs(20);
    app.wait_status(running_id, "running", limit).await;

    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{queued_id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 200);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "cancelled");
    assert!(body["started_at"].is_null());
    // the same reason as a running one's
    assert_eq!(body["error"], "cancelled by a client", "{body}");

    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{running_id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 202);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["cancel_requested"], true);

    let done = app.wait_terminal(running_id, limit).await;
    assert_eq!(done["status"], "cancelled", "{done}");
    assert_eq!(done["error"], "cancelled by a client", "{done}");
    let (points, total) = (
        done["progress"]["points_done"].as_u64().unwrap(),
        done["progress"]["points_total"].as_u64().unwrap(),
    );
    assert!(points < total, "stopped early: {points} of {total}");
    // the queued one never ran
    let never: Value = app
        .get(&format!("/v1/analyses/{queued_id}"))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(never["status"], "cancelled");

    // again: still cancelled
    let again = app
        .client
        .delete(app.url(&format!("/v1/analyses/{running_id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(again.status(), 200);
    expect_problem(
        app.get(&format!("/v1/analyses/{running_id}/results")).await,
        409,
    )
    .await;

    // the worker carries on with new work, and DELETE of a succeeded analysis removes it
    let quick = app.submit(&docs::quick()).await;
    let quick_id = quick["id"].as_str().unwrap();
    assert_eq!(
        app.wait_terminal(quick_id, limit).await["status"],
        "succeeded"
    );
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{quick_id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 204);
}

/// A cancelled run keeps the progress a poll last showed (read from its worker while it ran)
/// instead of stepping back to the row's last periodic write, here never made.
#[tokio::test]
async fn a_cancelled_run_keeps_the_progress_it_had_shown() {
    let app = spawn_app_configured(|c| {
        c.workers = 1;
        c.progress_interval = Duration::from_secs(3600);
    });
    let running = app.submit(&docs::slow(22)).await;
    let id = running["id"].as_str().unwrap();
    let limit = Duration::from_secs(20);
    app.wait_status(id, "running", limit).await;
    let started = std::time::Instant::now();
    let shown = loop {
        let view: Value = app
            .get(&format!("/v1/analyses/{id}"))
            .await
            .json()
            .await
            .unwrap();
        let done = view["progress"]["points_done"].as_u64().unwrap();
        if done > 0 {
            break done;
        }
        assert!(started.elapsed() < limit, "no progress shown: {view}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 202);
    let done = app.wait_terminal(id, limit).await;
    assert_eq!(done["status"], "cancelled", "{done}");
    let points = done["progress"]["points_done"].as_u64().unwrap();
    assert!(
        points >= shown,
        "{points} points after cancel, {shown} shown before"
    );
}
