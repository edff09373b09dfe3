//! Every error is problem+json: malformed JSON 400, wrong media type 415, unknown id and route
//! 404, wrong method 405, body over the limit 413, and a panic or numerical failure inside a run
//! fails that analysis only.

use std::sync::Arc;
use std::time::Duration;

use serde_json::{Value, json};
use tokio::io::{AsyncReadExt, AsyncWriteExt};

use crate::fake::FakeEngine;
use crate::helpers::{expect_problem, spawn_app_with};

#[tokio::test]
async fn malformed_json_is_a_400_problem_with_the_position() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let response = app
        .client
        .post(app.url("/v1/analyses"))
        .header("content-type", "application/json")
        .body("{\"analysis\": \"fake\",\n \"points\": }")
        .send()
        .await
        .unwrap();
    let body = expect_problem(response, 400).await;
    assert_eq!(body["type"], "urn:rotorflutter:problem:malformed-json");
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .starts_with("line 2, column"),
        "{body}"
    );
}

#[tokio::test]
async fn a_non_json_media_type_is_a_415_problem() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let response = app
        .client
        .post(app.url("/v1/blades"))
        .header("content-type", "text/plain")
        .body("{}")
        .send()
        .await
        .unwrap();
    expect_problem(response, 415).await;
}

#[tokio::test]
async fn unknown_ids_routes_and_methods_are_problems() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let unknown = "0190d5f0-0000-7000-8000-000000000000";
    for path in [
        format!("/v1/analyses/{unknown}"),
        format!("/v1/analyses/{unknown}/results"),
        format!("/v1/analyses/{unknown}/results.csv"),
        format!("/v1/analyses/{unknown}/onsets"),
        format!("/v1/blades/{unknown}"),
        format!("/v1/rotors/{unknown}"),
        "/v1/analyses/not-a-uuid".to_string(),
        "/v1/nothing-here".to_string(),
    ] {
        let body = expect_problem(app.get(&path).await, 404).await;
        assert_eq!(body["type"], "urn:rotorflutter:problem:not-found", "{path}");
    }
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{unknown}")))
        .send()
        .await
        .unwrap();
    expect_problem(response, 404).await;
    let response = app
        .client
        .put(app.url("/v1/analyses"))
        .send()
        .await
        .unwrap();
    expect_problem(response, 405).await;
}

#[tokio::test]
async fn a_body_over_the_limit_is_a_413_problem() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.body_limit_bytes = 1024);
    let big = json!({ "analysis": "fake", "points": 1, "padding": "x".repeat(4096) });
    // with a Content-Length (rejected before the handler), stating the limit ...
    let problem = expect_problem(app.post_json("/v1/analyses", &big).await, 413).await;
    assert!(
        problem["detail"].as_str().unwrap().contains("1024 bytes"),
        "{problem}"
    );
    // ... and streamed in chunks without a Content-Length (rejected while reading)
    let text = big.to_string();
    let (head, tail) = text.split_at(600);
    let request = format!(
        "POST /v1/analyses HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n\
         Transfer-Encoding: chunked\r\nConnection: close\r\n\r\n\
         {:x}\r\n{head}\r\n{:x}\r\n{tail}\r\n0\r\n\r\n",
        head.len(),
        tail.len()
    );
    let mut stream = tokio::net::TcpStream::connect(app.address.trim_start_matches("http://"))
        .await
        .unwrap();
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut answer = String::new();
    stream.read_to_string(&mut answer).await.unwrap();
    assert!(answer.starts_with("HTTP/1.1 413"), "{answer}");
    assert!(
        answer
            .to_ascii_lowercase()
            .contains("content-type: application/problem+json")
    );
    assert!(answer.contains("1024 bytes"), "{answer}");
}

#[tokio::test]
async fn bad_query_parameters_are_400_problems() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let a = app
        .submit(&json!({ "analysis": "fake", "points": 1 }))
        .await;
    let id = a["id"].as_str().unwrap();
    for query in ["wait=soon", "wait=-1", "colour=red"] {
        expect_problem(app.get(&format!("/v1/analyses/{id}?{query}")).await, 400).await;
    }
    expect_problem(app.get("/v1/analyses?limit=0").await, 400).await;
    expect_problem(app.get("/v1/analyses?limit=101").await, 400).await;
}

#[tokio::test]
async fn a_panic_or_numerical_failure_fails_that_analysis_and_the_workers_carry_on() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    let panics = app
        .submit(&json!({ "analysis": "fake", "points": 3, "panic_at": 1 }))
        .await;
    let fails = app
        .submit(&json!({ "analysis": "fake", "points": 3, "fail_at": 2 }))
        .await;
    let fine = app
        .submit(&json!({ "analysis": "fake", "points": 2 }))
        .await;
    let limit = Duration::from_secs(20);
    let panics = app
        .wait_terminal(panics["id"].as_str().unwrap(), limit)
        .await;
    assert_eq!(panics["status"], "failed");
    assert!(
        panics["error"]
            .as_str()
            .unwrap()
            .contains("fake engine panics at point 1"),
        "{panics}"
    );
    let fails = app
        .wait_terminal(fails["id"].as_str().unwrap(), limit)
        .await;
    assert_eq!(fails["status"], "failed");
    assert_eq!(
        fails["error"],
        "numerical failure: singular matrix at point 2"
    );
    let fine = app.wait_terminal(fine["id"].as_str().unwrap(), limit).await;
    assert_eq!(fine["status"], "succeeded");
    // the one worker is alive and the service ready
    let ready: Value = app.get("/readyz").await.json().await.unwrap();
    assert_eq!(ready["workers"], 1);
    // results of a failed analysis are a conflict, with the reason
    let id = fails["id"].as_str().unwrap();
    let body = expect_problem(app.get(&format!("/v1/analyses/{id}/results")).await, 409).await;
    assert!(body["detail"].as_str().unwrap().contains("singular matrix"));
}

/// A failure's message is stored within 4 KiB (crate::service::queue::MAX_ERROR_BYTES): it is
/// answered with every poll of the analysis and in the 409 of its results, and a message may
/// quote what it failed on. A 2 MB message is cut, saying how long it was; the status and the
/// 409 stay small.
#[tokio::test]
async fn a_failures_message_is_stored_within_4_kib() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    let fails = app
        .submit(&json!({
            "analysis": "fake", "points": 2, "fail_at": 0, "fail_message_bytes": 2_000_000
        }))
        .await;
    let id = fails["id"].as_str().unwrap();
    let fails = app.wait_terminal(id, Duration::from_secs(20)).await;
    assert_eq!(fails["status"], "failed");
    let error = fails["error"].as_str().unwrap();
    assert!(
        error.len() <= 4096,
        "a stored error of {} bytes",
        error.len()
    );
    assert!(
        error.starts_with("numerical failure: singular matrix at point 0qqq")
            && error.ends_with("(cut: 2000045 bytes in all)"),
        "{}…{}",
        &error[..80],
        &error[error.len() - 60..]
    );
    let status = app
        .get(&format!("/v1/analyses/{id}"))
        .await
        .bytes()
        .await
        .unwrap();
    assert!(status.len() < 5000, "a status of {} bytes", status.len());
    let conflict = app
        .get(&format!("/v1/analyses/{id}/results"))
        .await
        .bytes()
        .await
        .unwrap();
    assert!(conflict.len() < 5000, "a 409 of {} bytes", conflict.len());
}

/// Every operation of the contract refuses a query parameter it does not take (400 naming it
/// and those it takes, crate::service::query_params), before its handler runs: a stray
/// parameter is a client's mistake, not something to ignore. The parameters an operation
/// does take are still accepted.
#[tokio::test]
async fn every_operation_refuses_a_query_parameter_it_does_not_take() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let contract = rotorflutter::service::openapi::document(
        &rotorflutter::service::app::api_routes().into_openapi(),
    )
    .unwrap();
    let id = "6f1c0a5e-2b7d-4c1e-9a3f-0d2b4e6a8c10";
    let mut operations = 0;
    for (path, item) in contract["paths"].as_object().unwrap() {
        for (method, operation) in item.as_object().unwrap() {
            let takes: Vec<&str> = operation["parameters"]
                .as_array()
                .into_iter()
                .flatten()
                .filter(|p| p["in"] == "query")
                .map(|p| p["name"].as_str().unwrap())
                .collect();
            let url = app.url(&format!("{}?format=csv", path.replace("{id}", id)));
            let method = reqwest::Method::from_bytes(method.to_uppercase().as_bytes()).unwrap();
            let response = app
                .client
                .request(method.clone(), url)
                .send()
                .await
                .unwrap();
            let problem = expect_problem(response, 400).await;
            let detail = problem["detail"].as_str().unwrap();
            assert!(detail.contains("\"format\""), "{method} {path}: {problem}");
            let named = if takes.is_empty() {
                "takes none".to_string()
            } else {
                format!("takes {}", takes.join(", "))
            };
            assert!(detail.contains(&named), "{method} {path}: {problem}");
            operations += 1;
        }
    }
    assert!(operations >= 20, "{operations} operations in the contract");
    // what an operation takes passes the layer
    assert_eq!(app.get("/v1/analyses?limit=1").await.status(), 200);
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 1 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    assert_eq!(
        app.get(&format!("/v1/analyses/{id}?wait=0")).await.status(),
        200
    );
}

/// What a body may carry beside its JSON: a byte order mark is ignored (RFC 8259 §8.1); a
/// content coding is refused naming it (415), where a gzip body was refused as malformed JSON
/// and a plain one under `Content-Encoding: gzip` read as if the header were absent.
#[tokio::test]
async fn a_bom_is_ignored_and_a_content_coding_is_a_415_naming_it() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let document = json!({ "analysis": "fake", "points": 1 }).to_string();
    let post = |body: Vec<u8>, coding: Option<&'static str>| {
        let mut request = app
            .client
            .post(app.url("/v1/analyses"))
            .header("content-type", "application/json")
            .body(body);
        if let Some(coding) = coding {
            request = request.header("content-encoding", coding);
        }
        request.send()
    };
    let mut with_bom = b"\xEF\xBB\xBF".to_vec();
    with_bom.extend_from_slice(document.as_bytes());
    assert_eq!(post(with_bom, None).await.unwrap().status(), 202);
    for coding in ["gzip", "br"] {
        let problem = expect_problem(
            post(document.clone().into_bytes(), Some(coding))
                .await
                .unwrap(),
            415,
        )
        .await;
        assert!(
            problem["detail"].as_str().unwrap().contains(coding),
            "{problem}"
        );
    }
    assert_eq!(
        post(document.into_bytes(), Some("identity"))
            .await
            .unwrap()
            .status(),
        202
    );
}

/// A number beyond the double-precision range is valid JSON: it is a 422 at its field, like
/// 1e308 beyond a field's physical range, not a 400 at a line and column.
#[tokio::test]
async fn a_number_beyond_the_double_range_is_a_422_at_its_field() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let response = app
        .client
        .post(app.url("/v1/analyses"))
        .header("content-type", "application/json")
        .body(r#"{"analysis": "fake", "points": 1, "nested": {"list": [1, -1e400]}}"#)
        .send()
        .await
        .unwrap();
    let problem = expect_problem(response, 422).await;
    assert_eq!(
        problem["errors"][0]["pointer"], "/nested/list/1",
        "{problem}"
    );
}

/// An answer repeats at most a bounded part of what the client sent: a 200 kB unknown key
/// comes back elided, not four times over; two Idempotency-Keys are a 400, not one of them
/// chosen silently; a definition's name takes no control characters.
#[tokio::test]
async fn what_a_problem_repeats_is_bounded_and_ambiguous_or_hidden_text_is_refused() {
    let app = spawn_app_with(Arc::new(FakeEngine), |_| {});
    let mut document = crate::docs::quick();
    document["k".repeat(200_000)] = json!(1);
    let response = app.post_json("/v1/analyses", &document).await;
    assert_eq!(response.status(), 422);
    let body = response.bytes().await.unwrap();
    assert!(body.len() < 8 * 1024, "{} bytes", body.len());
    let twice = app
        .client
        .post(app.url("/v1/analyses"))
        .header("idempotency-key", "a")
        .header("idempotency-key", "b")
        .json(&json!({ "analysis": "fake", "points": 1 }))
        .send()
        .await
        .unwrap();
    let problem = expect_problem(twice, 400).await;
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("more than once"),
        "{problem}"
    );
    for name in ["a\u{0}b", "line\nbreak", "evil\u{202E}txt.exe"] {
        let mut blade = crate::definitions::blade_of_stations(3);
        blade["name"] = json!(name);
        let problem = expect_problem(app.post_json("/v1/blades", &blade).await, 422).await;
        assert_eq!(problem["errors"][0]["pointer"], "/name", "{problem}");
    }
}
