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
