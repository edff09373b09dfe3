//! `openapi/openapi.yaml` and the served API agree: every documented operation is served (and
//! answers a status the document lists), every undocumented method on a documented path is a
//! 405, the served file is the file, and every request body example is accepted.

use std::collections::BTreeMap;

use serde_json::Value;

use crate::helpers::spawn_app;

const METHODS: [&str; 5] = ["get", "post", "put", "patch", "delete"];

fn spec() -> Value {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.yaml"))
            .expect("openapi/openapi.yaml");
    serde_norway::from_str(&text).expect("valid YAML")
}

/// Every request body example, by (path, method, example name).
fn request_examples(spec: &Value) -> Vec<(String, String, String, Value)> {
    let mut out = Vec::new();
    for (path, item) in spec["paths"].as_object().unwrap() {
        for method in METHODS {
            let examples = &item[method]["requestBody"]["content"]["application/json"]["examples"];
            if let Some(examples) = examples.as_object() {
                for (name, example) in examples {
                    out.push((
                        path.clone(),
                        method.to_string(),
                        name.clone(),
                        example["value"].clone(),
                    ));
                }
            }
        }
    }
    out
}

#[tokio::test]
async fn the_document_is_openapi_3_1_and_served_as_is() {
    let spec = spec();
    assert_eq!(spec["openapi"], "3.1.0");
    let app = spawn_app();
    let response = app.get("/openapi.yaml").await;
    assert_eq!(response.status(), 200);
    assert_eq!(response.headers()["content-type"], "application/yaml");
    let served = response.text().await.unwrap();
    let file =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.yaml"))
            .unwrap();
    assert_eq!(served, file);
    // every $ref resolves
    let text = serde_json::to_string(&spec).unwrap();
    for piece in text.split("\"$ref\":\"#/").skip(1) {
        let target = piece.split('"').next().unwrap();
        let mut node = &spec;
        for token in target.split('/') {
            node = &node[token];
        }
        assert!(!node.is_null(), "dangling $ref #/{target}");
    }
}

#[tokio::test]
async fn every_request_body_example_is_accepted() {
    let spec = spec();
    let app = spawn_app();
    let examples = request_examples(&spec);
    assert!(examples.len() >= 7, "{} examples", examples.len());
    for (path, method, name, value) in examples {
        assert_eq!(method, "post", "{path} {name}");
        let response = app.post_json(&path, &value).await;
        let status = response.status().as_u16();
        let body = response.text().await.unwrap();
        assert!(
            status == 201 || status == 202,
            "{path} example {name}: {status} {body}"
        );
        let documented =
            &spec["paths"][path.as_str()][method.as_str()]["responses"][status.to_string()];
        assert!(
            !documented.is_null(),
            "{path} answers {status}, not documented"
        );
        // and every example analysis runs to success
        if path == "/v1/analyses" {
            let id = serde_json::from_str::<Value>(&body).unwrap()["id"]
                .as_str()
                .unwrap()
                .to_string();
            let done = app
                .wait_terminal(&id, std::time::Duration::from_secs(60))
                .await;
            assert_eq!(done["status"], "succeeded", "example {name}: {done}");
        }
    }
}

#[tokio::test]
async fn every_documented_operation_is_served_and_nothing_else_on_its_path() {
    let spec = spec();
    let app = spawn_app();
    // real ids for the path parameters: a stored blade, rotor and a finished analysis
    let example = |path: &str| {
        request_examples(&spec)
            .into_iter()
            .find(|(p, ..)| p == path)
            .map(|(.., value)| value)
            .expect("an example")
    };
    let blade: Value = app
        .post_json("/v1/blades", &example("/v1/blades"))
        .await
        .json()
        .await
        .unwrap();
    let rotor: Value = app
        .post_json("/v1/rotors", &example("/v1/rotors"))
        .await
        .json()
        .await
        .unwrap();
    let analysis = app.submit(&crate::docs::quick()).await;
    let analysis_id = analysis["id"].as_str().unwrap();
    app.wait_terminal(analysis_id, std::time::Duration::from_secs(30))
        .await;
    let ids: BTreeMap<&str, &str> = [
        ("/v1/blades/", blade["id"].as_str().unwrap()),
        ("/v1/rotors/", rotor["id"].as_str().unwrap()),
        ("/v1/analyses/", analysis_id),
    ]
    .into();

    let paths = spec["paths"].as_object().unwrap();
    assert_eq!(paths.len(), 17, "{:?}", paths.keys().collect::<Vec<_>>());
    for (path, item) in paths {
        let concrete = ids
            .iter()
            .find(|(prefix, _)| path.starts_with(*prefix) && path.contains("{id}"))
            .map_or(path.clone(), |(_, id)| path.replace("{id}", id));
        for method in METHODS {
            let request = app.client.request(
                reqwest::Method::from_bytes(method.to_uppercase().as_bytes()).unwrap(),
                app.url(&concrete),
            );
            let request = if method == "post" {
                request.json(&serde_json::json!({}))
            } else {
                request
            };
            let status = request.send().await.unwrap().status().as_u16();
            match item.get(method) {
                Some(operation) => {
                    assert!(
                        operation["responses"].get(status.to_string()).is_some(),
                        "{method} {path} answered {status}, which the document does not list"
                    );
                }
                None => assert_eq!(status, 405, "{method} {path} is served but not documented"),
            }
        }
    }
}
