//! Physical bounds on numbers (docs/SERVICE.md, "Bounds"): every number of a document lies in
//! the range of its unit, so that an extreme but finite input (an airspeed or a semichord of
//! 1e150) is a `422` naming the field, never an analysis that succeeds with null numbers.

use serde_json::{Value, json};

use crate::docs;
use crate::helpers::{expect_problem, spawn_app};

fn example(name: &str) -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).expect("example")).expect("json")
}

/// The JSON pointers of every real-valued number of `value` (counts and indices excluded:
/// they are integers with bounds of their own).
fn real_numbers(value: &Value, pointer: &str, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                let integer = key.ends_with("count")
                    || key == "max_iterations"
                    || key == "output_samples"
                    || key == "blade_phases";
                if !integer {
                    real_numbers(v, &format!("{pointer}/{key}"), out);
                }
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                real_numbers(v, &format!("{pointer}/{i}"), out);
            }
        }
        Value::Number(_) => out.push(pointer.to_string()),
        _ => {}
    }
}

async fn refused_at(app: &crate::helpers::TestApp, document: &Value, pointer: &str, x: f64) {
    let mut changed = document.clone();
    *changed.pointer_mut(pointer).expect("pointer") = json!(x);
    let response = app.post_json("/v1/analyses", &changed).await;
    let status = response.status();
    assert_eq!(status, 422, "{pointer} = {x:e} is accepted");
    let problem = expect_problem(response, 422).await;
    let named = problem["errors"]
        .as_array()
        .expect("errors")
        .iter()
        .any(|e| e["pointer"] == pointer);
    assert!(named, "{pointer} = {x:e} not named: {problem}");
}

#[tokio::test]
async fn an_airspeed_or_a_semichord_of_1e150_is_refused_naming_the_field() {
    let app = spawn_app();
    let document = docs::quick();
    refused_at(&app, &document, "/airspeed_m_s", 1e150).await;
    refused_at(&app, &document, "/section/semichord_m", 1e150).await;
    refused_at(&app, &document, "/section/semichord_m", 1e-200).await;
}

#[tokio::test]
async fn every_real_number_of_the_examples_is_bounded() {
    let app = spawn_app();
    for document in [
        docs::quick(),
        example("typical-section-hp1.json"),
        example("7ad-like.json"),
    ] {
        let mut pointers = Vec::new();
        real_numbers(&document, "", &mut pointers);
        assert!(!pointers.is_empty());
        for pointer in &pointers {
            refused_at(&app, &document, pointer, 1e150).await;
            refused_at(&app, &document, pointer, -1e150).await;
        }
    }
}

#[tokio::test]
async fn a_stored_definition_s_numbers_are_bounded_too() {
    let app = spawn_app();
    let rotor = example("7ad-like.json")["rotor"].clone();
    let mut blade = rotor["blade"].clone();
    blade["stations"][1]["chord_m"] = json!(1e150);
    let problem = expect_problem(app.post_json("/v1/blades", &blade).await, 422).await;
    let named = problem["errors"]
        .as_array()
        .expect("errors")
        .iter()
        .any(|e| {
            e["pointer"]
                .as_str()
                .is_some_and(|p| p.ends_with("/stations/1/chord_m"))
        });
    assert!(named, "{problem}");
}

/// Whether a problem's `named` pointer names the field at `pointer`: itself, the pair or list
/// it is an item of (`/bounds` for `/bounds/0`), or for a study's base the same field of a
/// member (`/variants/3/...` for `/base/...`).
fn names(named: &str, pointer: &str) -> bool {
    let item_of = |list: &str| {
        pointer
            .strip_prefix(list)
            .and_then(|rest| rest.strip_prefix('/'))
            .is_some_and(|index| index.parse::<usize>().is_ok())
    };
    if named == pointer || item_of(named) {
        return true;
    }
    let Some(field) = pointer.strip_prefix("/base") else {
        return false;
    };
    named
        .strip_prefix("/variants/")
        .and_then(|rest| rest.split_once('/'))
        .is_some_and(|(index, rest)| index.parse::<usize>().is_ok() && format!("/{rest}") == field)
}

/// The problem `route` answers for `document` with `x` at `pointer`: a `422`, naming that field
/// when `named` (None when it was accepted). Never a `500` nor any other status.
async fn answer_at(
    app: &crate::helpers::TestApp,
    route: &str,
    document: &Value,
    pointer: &str,
    x: f64,
    named: bool,
) -> Option<Value> {
    let mut changed = document.clone();
    *changed.pointer_mut(pointer).expect("pointer") = json!(x);
    let response = app.post_json(route, &changed).await;
    let status = response.status().as_u16();
    if status == 202 {
        return None;
    }
    assert_eq!(status, 422, "{route} {pointer} = {x:e} answered {status}");
    let problem = expect_problem(response, 422).await;
    let is_named = problem["errors"]
        .as_array()
        .expect("errors")
        .iter()
        .any(|e| e["pointer"].as_str().is_some_and(|p| names(p, pointer)));
    assert!(
        is_named || !named,
        "{route} {pointer} = {x:e} not named: {problem}"
    );
    Some(problem)
}

/// Walks every real number of `document`: ±1e150 is refused naming its field, and 1e-300 is
/// refused (a tiny value may make another field invalid) or accepted, never a `500`.
async fn every_number_bounded(app: &crate::helpers::TestApp, route: &str, document: &Value) {
    let mut pointers = Vec::new();
    real_numbers(document, "", &mut pointers);
    assert!(!pointers.is_empty());
    for pointer in &pointers {
        for x in [1e150, -1e150] {
            assert!(
                answer_at(app, route, document, pointer, x, true)
                    .await
                    .is_some(),
                "{route} {pointer} = {x:e} is accepted"
            );
        }
        let _ = answer_at(app, route, document, pointer, 1e-300, false).await;
    }
}

#[tokio::test]
async fn every_number_of_a_calibration_is_bounded_targets_and_variables_included() {
    let app = crate::helpers::spawn_app_configured(|c| c.workers = 1);
    for name in [
        "calibration-7ad-damping-synthetic.json",
        "calibration-hingeless-synthetic.json",
    ] {
        every_number_bounded(&app, "/v1/analyses", &example(name)).await;
    }
}

#[tokio::test]
async fn every_number_of_a_study_is_bounded_patches_grid_values_and_ranges_included() {
    let app = crate::helpers::spawn_app_configured(|c| c.workers = 1);
    let patches = json!({
        "base": crate::studies::section(),
        "variants": [{"blade": {"mass_ratio": 10.0}}, {"sweep": {"to": 2.5}}]
    });
    every_number_bounded(&app, "/v1/studies", &patches).await;
    let mut base = crate::studies::section();
    base["design_variables"] = json!([
        {"name": "ka", "property": "torsion_stiffness", "operation": "scale", "value": 1.0}
    ]);
    let grid = json!({
        "base": base,
        "grid": [
            {"name": "ka", "values": [0.99, 1.01]},
            {"name": "xa", "property": "cg_position", "operation": "offset",
             "values": [0.0, 0.01]}
        ]
    });
    every_number_bounded(&app, "/v1/studies", &grid).await;
    // a new variable's span range, on a distributed blade
    let ranged = json!({
        "base": example("7ad-like.json"),
        "grid": [{"name": "gj", "property": "torsion_stiffness", "operation": "scale",
                  "span_range": [0.5, 1.0], "values": [0.9, 1.1]}]
    });
    for pointer in [
        "/grid/0/span_range/0",
        "/grid/0/span_range/1",
        "/grid/0/values/1",
    ] {
        for x in [1e150, -1e150] {
            assert!(
                answer_at(&app, "/v1/studies", &ranged, pointer, x, true)
                    .await
                    .is_some()
            );
        }
        let _ = answer_at(&app, "/v1/studies", &ranged, pointer, 1e-300, false).await;
    }
}
