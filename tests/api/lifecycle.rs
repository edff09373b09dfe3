//! The whole lifecycle: submit, poll, results equal to a direct run, listing, reuse of an
//! identical input.

use std::time::Duration;

use rotorflutter::analysis::{AnalysisDocument, with_silent_control};
use serde_json::Value;

use crate::docs;
use crate::helpers::{epoch_ms, spawn_app};

/// The JSON text of the same analysis run directly.
fn direct_output(document: &Value) -> String {
    let parsed = AnalysisDocument::from_value(document.clone()).expect("valid document");
    let output = with_silent_control(|c| parsed.run(c)).expect("runs");
    serde_json::to_string(&output).expect("serialises")
}

#[tokio::test]
async fn submit_poll_and_fetch_results_equal_to_a_direct_run() {
    let app = spawn_app();
    let document = docs::quick();
    let submitted = app.submit(&document).await;
    assert_eq!(submitted["kind"], "frequency_response");
    assert!(matches!(
        submitted["status"].as_str(),
        Some("queued" | "running" | "succeeded")
    ));
    assert_eq!(submitted["progress"]["points_total"], 100);
    assert_eq!(submitted["reused_result"], false);
    let id = submitted["id"].as_str().unwrap().to_string();

    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["progress"]["points_done"], 100);
    assert!(done["error"].is_null());
    let (created, started, finished) = (
        epoch_ms(&done["created_at"]),
        epoch_ms(&done["started_at"]),
        epoch_ms(&done["finished_at"]),
    );
    assert!(created <= started && started <= finished, "{done}");
    assert_eq!(
        done["links"]["results"],
        format!("/v1/analyses/{id}/results")
    );

    let response = app.get(&format!("/v1/analyses/{id}/results")).await;
    assert_eq!(response.status(), 200);
    assert_eq!(response.headers()["content-type"], "application/json");
    // byte for byte what the core writes (parsing would round the last digit of some floats)
    let results = response.text().await.unwrap();
    assert!(
        results == direct_output(&document),
        "results differ from a direct run"
    );

    // a kind without onsets says so
    let response = app.get(&format!("/v1/analyses/{id}/onsets")).await;
    let body = crate::helpers::expect_problem(response, 404).await;
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .contains("no flutter onsets")
    );
}

#[tokio::test]
async fn an_identical_input_reuses_the_stored_result() {
    let app = spawn_app();
    let first = app.submit(&docs::quick()).await;
    let first_id = first["id"].as_str().unwrap();
    app.wait_terminal(first_id, Duration::from_secs(30)).await;

    // the same document with its keys in another order is the same canonical input
    let text = r#"{"frequencies":{"count":100,"to":1.0,"from":0.01,"axis":"reduced_frequency"},
        "motion":"pitch","aero_models":["quasi_steady","wagner"],"airspeed_m_s":50.0,
        "section":{"elastic_axis_a_h":-0.5,"semichord_m":0.5},"analysis":"frequency_response"}"#;
    let again = app.submit(&serde_json::from_str(text).unwrap()).await;
    assert_ne!(again["id"], first["id"]);
    assert_eq!(again["status"], "succeeded", "answered at once: {again}");
    assert_eq!(again["reused_result"], true);
    let a: Value = app
        .get(&format!("/v1/analyses/{first_id}/results"))
        .await
        .json()
        .await
        .unwrap();
    let b: Value = app
        .get(&format!(
            "/v1/analyses/{}/results",
            again["id"].as_str().unwrap()
        ))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(a, b);
}

#[tokio::test]
async fn the_list_is_newest_first_and_paginated() {
    let app = spawn_app();
    let mut ids = Vec::new();
    for tag in 0..5 {
        let mut document = docs::quick();
        document["airspeed_m_s"] = Value::from(40.0 + f64::from(tag));
        ids.push(
            app.submit(&document).await["id"]
                .as_str()
                .unwrap()
                .to_string(),
        );
    }
    ids.reverse();
    let mut seen = Vec::new();
    let mut next = Some("/v1/analyses?limit=2".to_string());
    while let Some(path) = next {
        let page: Value = app.get(&path).await.json().await.unwrap();
        let items = page["items"].as_array().unwrap();
        assert!(items.len() <= 2);
        seen.extend(items.iter().map(|a| a["id"].as_str().unwrap().to_string()));
        next = page["next"].as_str().map(str::to_string);
    }
    assert_eq!(seen, ids);
    // A cursor that is not an item's id is refused on every list, not answered as the first
    // page; the same id in upper case is the same cursor.
    for list in ["/v1/analyses", "/v1/blades", "/v1/rotors", "/v1/studies"] {
        let response = app
            .get(&format!("{list}?limit=2&before=not-a-cursor"))
            .await;
        assert_eq!(response.status(), 400, "{list}");
    }
    let upper = app
        .get(&format!(
            "/v1/analyses?limit=2&before={}",
            ids[1].to_uppercase()
        ))
        .await;
    let page: Value = upper.json().await.unwrap();
    assert_eq!(page["items"][0]["id"], ids[2].as_str());
}
