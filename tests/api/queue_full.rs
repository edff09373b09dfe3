//! A bounded queue: when `queue_capacity` analyses are queued or running, a submission gets 503
//! with Retry-After, and is accepted again once there is room.

use std::time::Duration;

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

    // a stored result needs no room: an input identical to a succeeded one is still accepted
    let reused = app.submit(&docs::quick()).await;
    assert_eq!(reused["status"], "succeeded");
    assert_eq!(reused["reused_result"], true);

    // cancelling makes room
    let b_id = b["id"].as_str().unwrap();
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{b_id}")))
        .send()
        .await
        .unwrap();
    assert!(response.status().is_success());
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
