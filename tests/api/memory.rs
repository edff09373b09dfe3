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

/// The sizes of HP-1's stored texts [bytes]: JSON, onsets, CSV, SVG, as served.
async fn hp1_text_bytes() -> [usize; 4] {
    let app = spawn_app_configured(|c| c.workers = 1);
    let id = app.submit(&example("typical-section-hp1.json")).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let mut sizes = [0; 4];
    for (size, form) in sizes
        .iter_mut()
        .zip(["results", "onsets", "results.csv", "plot.svg"])
    {
        let response = app.get(&format!("/v1/analyses/{id}/{form}")).await;
        assert_eq!(response.status(), 200, "{form}");
        *size = response.bytes().await.unwrap().len();
    }
    sizes
}

/// A run whose CSV or SVG would outgrow what its JSON and onsets left of the budget fails
/// alone, and its writer stopped within the budget: the refusal states the capacity it held,
/// which is at most what was left (a writer that builds the whole text first and is counted
/// after would state the text's whole size).
#[tokio::test]
async fn a_csv_or_svg_beyond_the_budget_fails_before_its_memory_is_taken() {
    let [json, onsets, csv, svg] = hp1_text_bytes().await;
    for (what, budget, beyond) in [
        ("CSV", json + onsets + csv / 4, csv),
        ("SVG", json + onsets + csv + svg / 4, svg),
    ] {
        let app = spawn_app_configured(|c| {
            c.workers = 1;
            c.run_text_limit_bytes = Some(budget);
        });
        let id = app.submit(&example("typical-section-hp1.json")).await["id"]
            .as_str()
            .unwrap()
            .to_string();
        let failed = app.wait_terminal(&id, Duration::from_secs(60)).await;
        assert_eq!(failed["status"], "failed", "{what}: {failed}");
        let reason = failed["error"].to_string();
        let prefix = format!("the result's {what} could not get its memory");
        assert!(reason.contains(&prefix), "{what}: {failed}");
        let number_before = |marker: &str| -> usize {
            reason
                .split(marker)
                .next()
                .and_then(|s| s.rsplit(' ').next())
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("{what}: no '{marker}' in {reason}"))
        };
        let (held, left) = (number_before(" bytes held"), number_before(" bytes ("));
        assert!(
            held <= left && left < beyond,
            "{what}: held {held} of the {left} bytes left, a text of {beyond} bytes: {reason}"
        );
        assert!(
            reason.contains(&format!("of the run's {budget} bytes")),
            "{reason}"
        );
        // the service goes on
        assert_eq!(app.get("/healthz").await.status(), 200);
    }
}
