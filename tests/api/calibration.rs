//! A `calibration` through the service: submitted, polled, its JSON and CSV fetched as the
//! library computes them; a document the validator refuses is a 422 naming the field.

use std::path::Path;
use std::time::Duration;

use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::{Value, json};

use crate::helpers::{expect_problem, spawn_app};

fn synthetic() -> Value {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/calibration-hingeless-synthetic.json");
    let mut document: Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    // coarse: the round trip, not the physics, is under test here
    document["blade"]["element_count"] = json!(12);
    document
}

#[tokio::test]
async fn a_calibration_is_queued_run_and_read_back_as_json_and_csv() {
    let app = spawn_app();
    let document = synthetic();
    let id = app.submit(&document).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let finished = app.wait_terminal(&id, Duration::from_secs(60)).await;
    assert_eq!(finished["status"], "succeeded", "{finished}");

    let parsed = AnalysisDocument::from_value(document).unwrap();
    let output = with_silent_control(|c| parsed.run(c)).unwrap();
    let AnalysisOutput::Calibration(expected) = &output else {
        panic!("not a calibration");
    };
    let response = app.get(&format!("/v1/analyses/{id}/results")).await;
    assert_eq!(response.status(), 200);
    let stored: Value = response.json().await.unwrap();
    assert_eq!(stored["analysis"], "calibration");
    assert_eq!(stored["converged"], true);
    assert_eq!(stored["iteration_count"], expected.iteration_count);
    // the service's result differs from this thread's run in the last bits (measured: an ulp)
    let variables = stored["variables"].as_array().unwrap();
    assert_eq!(variables.len(), expected.variables.len());
    for (s, e) in variables.iter().zip(&expected.variables) {
        assert_eq!(s["name"], e.name.as_str());
        let value = s["value"].as_f64().unwrap();
        assert!(
            (value - e.value).abs() < 1e-9 * e.value.abs(),
            "{value} vs {}",
            e.value
        );
    }
    assert_eq!(
        stored["targets"].as_array().unwrap().len(),
        expected.targets.len()
    );
    assert_eq!(stored["calibrated_document"]["analysis"], "modes");

    let csv = app.get(&format!("/v1/analyses/{id}/results.csv")).await;
    assert_eq!(csv.status(), 200);
    let text = csv.text().await.unwrap();
    let expected_csv = output.to_csv();
    assert_eq!(text.lines().next(), expected_csv.lines().next());
    assert!(text.starts_with(
        "iteration,accepted,cost,step_norm_scaled,damping,gain_ratio,value_flap_stiffness_scale,"
    ));
    assert_eq!(
        text.lines().count(),
        stored["iterations"].as_array().unwrap().len() + 1
    );
}

/// The fields a 422 problem names.
fn pointers_of(problem: &Value) -> Vec<&str> {
    problem["errors"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|e| e["pointer"].as_str())
        .collect()
}

#[tokio::test]
async fn a_calibration_with_crossed_bounds_is_refused_naming_the_field() {
    let app = spawn_app();
    let mut document = synthetic();
    document["design_variables"][1]["bounds"] = json!([1.5, 0.5]);
    let response = app.post_json("/v1/analyses", &document).await;
    let problem = expect_problem(response, 422).await;
    let pointers = pointers_of(&problem);
    assert_eq!(pointers, ["/design_variables/1/bounds"], "{problem}");
}

#[tokio::test]
async fn an_onset_target_outside_its_sweeps_range_is_refused_naming_the_field() {
    let app = spawn_app();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/calibration-7ad-class.json");
    let mut document: Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    document["onset_targets"][0]["percent_nominal"] = json!(250.0);
    let response = app.post_json("/v1/analyses", &document).await;
    let problem = expect_problem(response, 422).await;
    let pointers = pointers_of(&problem);
    assert_eq!(pointers, ["/onset_targets/0/percent_nominal"], "{problem}");
}

#[tokio::test]
async fn targets_under_a_model_the_section_does_not_run_are_refused_naming_the_fields() {
    let app = spawn_app();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/calibration-7ad-class.json");
    let mut document: Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    document["targets"][0]["aero_model"] = json!("wagner_inflow");
    document["damping_targets"] = json!([
        { "mode": "T1", "rotor_speed": 100.0, "rotor_speed_unit": "percent_nominal",
          "aero_model": "wagner", "inter_blade_phase_index": 4, "damping_ratio": 0.05 },
        { "mode": "F1", "rotor_speed": 30.0, "rotor_speed_unit": "percent_nominal",
          "aero_model": "wagner", "damping_ratio": 0.05 },
    ]);
    let response = app.post_json("/v1/analyses", &document).await;
    let problem = expect_problem(response, 422).await;
    let mut pointers = pointers_of(&problem);
    pointers.sort_unstable();
    assert_eq!(
        pointers,
        [
            "/damping_targets/0/inter_blade_phase_index",
            "/damping_targets/1/rotor_speed",
            "/targets/0/aero_model",
        ],
        "{problem}"
    );
}

/// A study whose base is a calibration: each member fits its own scatter of measured
/// frequencies, and the study's table carries each member's fitted values as the library fits
/// them.
#[tokio::test]
async fn a_study_of_calibrations_tabulates_each_members_fitted_values() {
    let app = spawn_app();
    let base = synthetic();
    // a second shake test reading every frequency 1 % high
    let shifted: Vec<Value> = base["targets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            let mut t = t.clone();
            t["frequency"] = json!(t["frequency"].as_f64().unwrap() * 1.01);
            t
        })
        .collect();
    let patches = [json!({}), json!({ "targets": shifted })];
    let response = app
        .post_json("/v1/studies", &json!({"base": base, "variants": patches}))
        .await;
    assert_eq!(response.status(), 202);
    let study: Value = response.json().await.unwrap();
    let id = study["id"].as_str().unwrap().to_string();
    let start = std::time::Instant::now();
    loop {
        let body: Value = app
            .get(&format!("/v1/studies/{id}"))
            .await
            .json()
            .await
            .unwrap();
        if body["done"] == true {
            assert_eq!(body["counts"]["succeeded"], 2, "{body}");
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "{body}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }

    let table: Value = app
        .get(&format!("/v1/studies/{id}/results"))
        .await
        .json()
        .await
        .unwrap();
    let columns: Vec<&str> = table["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2, "one row per member without onset targets");
    let mut fitted_mass = Vec::new();
    for (i, patch) in patches.iter().enumerate() {
        let mut document = synthetic();
        json_patch::merge(&mut document, patch);
        let parsed = AnalysisDocument::from_value(document).unwrap();
        let output = with_silent_control(|c| parsed.run(c)).unwrap();
        let AnalysisOutput::Calibration(expected) = output else {
            panic!("not a calibration");
        };
        let row = rows.iter().find(|r| r["variant_index"] == i).unwrap();
        assert_eq!(row["converged"], expected.converged);
        for v in &expected.variables {
            let column = format!("fitted[{}]", v.name);
            assert!(columns.contains(&column.as_str()), "{columns:?}");
            let value = row[&column].as_f64().unwrap();
            // the service's run differs from this thread's in the last bits
            assert!(
                (value - v.value).abs() < 1e-9 * v.value.abs(),
                "{value} vs {}",
                v.value
            );
        }
        assert!(row["percent_nominal"].is_null(), "no onset targets");
        fitted_mass.push(row["fitted[mass_scale]"].as_f64().unwrap());
    }
    // the lag stiffness is no variable: a lag frequency 1 % higher needs a lighter blade
    assert!(fitted_mass[1] < fitted_mass[0], "{fitted_mass:?}");

    let csv = app
        .get(&format!("/v1/studies/{id}/results.csv"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(csv.lines().next().unwrap(), columns.join(","));
    assert_eq!(csv.lines().count(), 3);
}
