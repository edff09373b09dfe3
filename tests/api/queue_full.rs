//! A bounded queue: when `queue_capacity` analyses are queued or running, a submission gets 503
//! with Retry-After (every submission: one that would reuse a stored result and a study's
//! members too), and is accepted again once there is room.

use std::time::Duration;

use serde_json::json;

use crate::docs;
use crate::helpers::{expect_problem, spawn_app_configured};

#[tokio::test]
async fn a_full_queue_answers_503_with_retry_after() {
    let app = spawn_app_configured(|c| {
        c.workers = 1;
        c.queue_capacity = 2;
    });
    let quick = app.submit(&docs::quick()).await;
    let quick_id = quick["id"].as_str().unwrap();
    app.wait_terminal(quick_id, Duration::from_secs(20)).await;
    let a = app.submit(&docs::slow(30)).await;
    let b = app.submit(&docs::slow(31)).await;
    let response = app.post_json("/v1/analyses", &docs::slow(32)).await;
    let retry_after = response
        .headers()
        .get("retry-after")
        .expect("Retry-After")
        .to_str()
        .unwrap()
        .parse::<u64>()
        .unwrap();
    assert!(retry_after > 0);
    let problem = expect_problem(response, 503).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:queue-full");

    // every submission counts against the cap, one that would reuse a stored result too (it
    // creates a row all the same), alone or as a study's member
    let problem = expect_problem(app.post_json("/v1/analyses", &docs::quick()).await, 503).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:queue-full");
    let study = json!({ "base": docs::quick(), "variants": [{}] });
    let problem = expect_problem(app.post_json("/v1/studies", &study).await, 503).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:queue-full");

    // cancelling makes room
    let b_id = b["id"].as_str().unwrap();
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{b_id}")))
        .send()
        .await
        .unwrap();
    assert!(response.status().is_success());
    // with room, the same resubmission reuses the stored result
    let reused = app.submit(&docs::quick()).await;
    assert_eq!(reused["status"], "succeeded");
    assert_eq!(reused["reused_result"], true);
    let c = app.submit(&docs::slow(32)).await;
    for x in [&a, &c] {
        let id = x["id"].as_str().unwrap();
        app.client
            .delete(app.url(&format!("/v1/analyses/{id}")))
            .send()
            .await
            .unwrap();
        let done = app.wait_terminal(id, Duration::from_secs(20)).await;
        assert_eq!(done["status"], "cancelled");
    }
}
