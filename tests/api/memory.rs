//! A run whose result's texts outgrow the memory it may give them (its share of
//! `--max-memory-mib`, docs/OPERATIONS.md "Peak memory") fails alone, naming the text, and the
//! service keeps answering and running other analyses. The budget is set below HP-1's result
//! here, so that the refusal's path runs.

use std::path::PathBuf;
use std::time::Duration;

use serde_json::{Value, json};

use crate::helpers::spawn_app_configured;

fn example(name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[tokio::test]
async fn a_result_beyond_its_runs_text_budget_fails_that_analysis_alone() {
    // HP-1's JSON is 96 kB; a 20-frequency response's texts together some 30 kB
    let app = spawn_app_configured(|c| {
        c.workers = 1;
        c.run_text_limit_bytes = Some(60_000);
    });
    let big = app.submit(&example("typical-section-hp1.json")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let small = app
        .submit(&json!({
            "analysis": "frequency_response",
            "section": {"semichord_m": 0.5, "elastic_axis_a_h": -0.5},
            "airspeed_m_s": 50.0, "motion": "pitch", "aero_models": ["wagner"],
            "frequencies": {"axis": "reduced_frequency", "from": 0.01, "to": 1.0, "count": 20}
        }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let failed = app.wait_terminal(&big, Duration::from_secs(60)).await;
    assert_eq!(failed["status"], "failed", "{failed}");
    let reason = failed.to_string();
    assert!(
        reason.contains("the result's JSON could not get its memory after")
            && reason.contains("beyond the run's 60000 bytes for its texts"),
        "{failed}"
    );
    // the process, and the next run, go on
    assert_eq!(app.get("/healthz").await.status(), 200);
    let done = app.wait_terminal(&small, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(
        app.get(&format!("/v1/analyses/{small}/results"))
            .await
            .status(),
        200
    );
    assert_eq!(app.get("/v1/analyses").await.status(), 200);
}
