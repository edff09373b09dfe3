//! `/v1/studies` (README.md, "Design studies"): a base document and its variants as one study whose
//! members are ordinary analyses: validation named by study pointer, the cost and size bounds,
//! idempotency, status counts, cancellation, keyset pages, and the results table checked against
//! the library's onsets of each variant.

use std::time::{Duration, Instant};

use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use rotorflutter::service::engine::Engine;
use serde_json::{Value, json};

use crate::docs;
use crate::helpers::{TestApp, expect_problem, spawn_app, spawn_app_configured};

/// The HP-1 typical section (examples/typical-section-hp1.json) on a short airspeed sweep with
/// one model: a flutter onset in range, milliseconds of computing.
pub fn section() -> Value {
    json!({
        "analysis": "flutter_sweep",
        "blade": {"type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": -0.2,
                  "static_unbalance_x_alpha": 0.1, "radius_of_gyration_squared": 0.24,
                  "mass_ratio": 20.0, "plunge_frequency_rad_s": 0.4,
                  "pitch_frequency_rad_s": 1.0},
        "density_kg_m3": 1.225,
        "sweep": {"unit": "m_s", "from": 0.5, "to": 3.0, "count": 11},
        "aero_models": ["wagner"]
    })
}

/// Polls the study until it is done.
async fn wait_done(app: &TestApp, id: &str, limit: Duration) -> Value {
    let start = Instant::now();
    loop {
        let body: Value = app
            .get(&format!("/v1/studies/{id}"))
            .await
            .json()
            .await
            .unwrap();
        if body["done"] == true {
            return body;
        }
        assert!(start.elapsed() < limit, "study {id} not done: {body}");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn submit_study(app: &TestApp, request: &Value) -> Value {
    let response = app.post_json("/v1/studies", request).await;
    assert_eq!(response.status(), 202);
    let location = response.headers()["location"].to_str().unwrap().to_string();
    let body: Value = response.json().await.unwrap();
    assert_eq!(
        location,
        format!("/v1/studies/{}", body["id"].as_str().unwrap())
    );
    body
}

fn library_onsets(document: &Value) -> Vec<Value> {
    let output = with_silent_control(|c| {
        AnalysisDocument::from_value(document.clone())
            .unwrap()
            .run(c)
    })
    .unwrap();
    let AnalysisOutput::FlutterSweep(sweep) = output else {
        panic!("a sweep");
    };
    sweep
        .onsets
        .iter()
        .map(|o| serde_json::to_value(o).unwrap())
        .collect()
}

#[tokio::test]
async fn a_patch_study_queues_every_variant_and_tabulates_their_onsets() {
    let app = spawn_app();
    let patches = [
        json!({"blade": {"mass_ratio": 10.0}}),
        json!({}),
        json!({"blade": {"mass_ratio": 40.0}}),
    ];
    let study = submit_study(&app, &json!({"base": section(), "variants": patches})).await;
    assert_eq!(study["member_count"], 3);
    assert_eq!(study["variant_form"], "patches");
    assert_eq!(study["members"].as_array().unwrap().len(), 3);
    let id = study["id"].as_str().unwrap();
    let done = wait_done(&app, id, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "done");
    assert_eq!(done["counts"]["succeeded"], 3, "{done}");

    // each member is an ordinary analysis of base + patch
    let mut expected_rows = 0;
    let mut expected_values = Vec::new();
    for (i, patch) in patches.iter().enumerate() {
        let member = &done["members"][i];
        assert_eq!(member["variant_index"], i);
        assert_eq!(&member["variant"], patch);
        let analysis: Value = app
            .get(&format!(
                "/v1/analyses/{}",
                member["analysis_id"].as_str().unwrap()
            ))
            .await
            .json()
            .await
            .unwrap();
        assert_eq!(analysis["status"], "succeeded");
        let mut document = section();
        json_patch::merge(&mut document, patch);
        let onsets = library_onsets(&document);
        assert!(!onsets.is_empty(), "variant {i} flutters in range");
        expected_rows += onsets.len();
        expected_values.push(onsets[0]["value"].as_f64().unwrap());
    }
    // the heavier section flutters at a higher airspeed (mass ratio 10 < 20 < 40)
    assert!(
        expected_values[0] < expected_values[1] && expected_values[1] < expected_values[2],
        "{expected_values:?}"
    );

    let table: Value = app
        .get(&format!("/v1/studies/{id}/results"))
        .await
        .json()
        .await
        .unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), expected_rows);
    let columns: Vec<&str> = table["columns"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_str().unwrap())
        .collect();
    assert_eq!(
        columns,
        [
            "variant_index",
            "patch",
            "analysis_id",
            "status",
            "aero_model",
            "blade_phase",
            "kind",
            "mode",
            "parameter",
            "onset_value",
            "percent_nominal",
            "frequency_hz"
        ]
    );
    for (i, value) in expected_values.iter().enumerate() {
        let first = rows.iter().find(|r| r["variant_index"] == i).unwrap();
        assert_eq!(first["onset_value"].as_f64().unwrap(), *value);
        assert_eq!(first["aero_model"], "wagner");
        assert!(first["percent_nominal"].is_null(), "no rotor: no % nominal");
    }

    let response = app.get(&format!("/v1/studies/{id}/results.csv")).await;
    assert_eq!(response.status(), 200);
    assert!(
        response.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    let csv = response.text().await.unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], columns.join(","));
    assert_eq!(lines.len(), 1 + expected_rows);
    // the patch is one quoted field
    assert!(
        lines[1].starts_with("0,\"{\"\"blade\"\":{\"\"mass_ratio\"\":10.0}}\","),
        "{}",
        lines[1]
    );

    // the list shows it, without members
    let page: Value = app.get("/v1/studies").await.json().await.unwrap();
    assert_eq!(page["items"][0]["id"], id);
    assert!(page["items"][0].get("members").is_none());

    // a member whose analysis is deleted shows as deleted; the rest of the table stays
    let gone = done["members"][0]["analysis_id"].as_str().unwrap();
    let response = app
        .client
        .delete(app.url(&format!("/v1/analyses/{gone}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 204);
    let after: Value = app
        .get(&format!("/v1/studies/{id}"))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(after["counts"]["deleted"], 1, "{after}");
    assert_eq!(after["counts"]["succeeded"], 2);
    assert_eq!(after["members"][0]["status"], "deleted");
    let table: Value = app
        .get(&format!("/v1/studies/{id}/results"))
        .await
        .json()
        .await
        .unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows[0]["status"], "deleted");
    assert!(rows[0]["onset_value"].is_null());
}

#[tokio::test]
async fn a_patch_that_makes_an_invalid_document_is_named_and_nothing_is_queued() {
    let app = spawn_app();
    let request = json!({
        "base": section(),
        "variants": [{}, {"sweep": {"count": 1}}, {"blade": {"mass_ratio": -1.0}}]
    });
    let body = expect_problem(app.post_json("/v1/studies", &request).await, 422).await;
    let pointers: Vec<&str> = body["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e.get("pointer").and_then(Value::as_str).unwrap())
        .collect();
    assert!(pointers.contains(&"/variants/1/sweep/count"), "{body}");
    assert!(pointers.contains(&"/variants/2/blade/mass_ratio"), "{body}");
    assert!(
        pointers.iter().all(|p| !p.starts_with("/variants/0")),
        "{body}"
    );
    // the study is all or nothing: no member of it was queued
    let analyses: Value = app.get("/v1/analyses").await.json().await.unwrap();
    assert_eq!(analyses["items"].as_array().unwrap().len(), 0);
    let studies: Value = app.get("/v1/studies").await.json().await.unwrap();
    assert_eq!(studies["items"].as_array().unwrap().len(), 0);

    // the request itself: neither or both of variants and grid, an unknown field, too many
    for (request, pointer) in [
        (json!({"base": section()}), ""),
        (
            json!({"base": section(), "variants": [{}], "grid": [{"name": "a", "values": [1.0]}]}),
            "/grid",
        ),
        (json!({"base": section(), "variants": [], }), "/variants"),
        (
            json!({"base": section(), "variants": [{}], "grid": null}),
            "/grid",
        ),
        (
            json!({"base": section(), "variants": vec![json!({}); 101]}),
            "/variants",
        ),
        (
            json!({"base": section(), "grid": [{"name": "gj", "values": [1.0]}]}),
            "/grid/0/property",
        ),
        (
            json!({"base": section(), "grid": [{"name": "g j", "property": "mass", "values": [1.0]}]}),
            "/grid/0/name",
        ),
    ] {
        let body = expect_problem(app.post_json("/v1/studies", &request).await, 422).await;
        assert_eq!(body["errors"][0]["pointer"], pointer, "{body}");
    }
    let body = expect_problem(
        app.post_json("/v1/studies", &json!({"base": section(), "variant": []}))
            .await,
        422,
    )
    .await;
    assert!(
        body["detail"].as_str().unwrap().contains("variant"),
        "{body}"
    );
}

#[tokio::test]
async fn a_study_is_bounded_by_the_queue_and_its_total_cost() {
    let estimate = rotorflutter::service::core_engine::CoreEngine
        .accept(&section())
        .unwrap()
        .estimate
        .unwrap()
        .work_s;
    // each member within the per-analysis limit, twelve of them above ten times it
    let app = spawn_app_configured(|c| c.limits.max_work_s = estimate * 1.1);
    let variants: Vec<Value> = (0..12)
        .map(|i| json!({"density_kg_m3": 1.2 + f64::from(i) * 1e-3}))
        .collect();
    let body = expect_problem(
        app.post_json(
            "/v1/studies",
            &json!({"base": section(), "variants": variants}),
        )
        .await,
        422,
    )
    .await;
    assert_eq!(body["errors"][0]["pointer"], "/variants", "{body}");
    assert!(
        body["errors"][0]["message"]
            .as_str()
            .unwrap()
            .contains("(10 times the limit of one analysis)"),
        "{body}"
    );
    // ten of them fit
    submit_study(
        &app,
        &json!({"base": section(), "variants": variants[..10].to_vec()}),
    )
    .await;

    // more members than the queue holds
    let app = spawn_app_configured(|c| c.queue_capacity = 2);
    let body = expect_problem(
        app.post_json(
            "/v1/studies",
            &json!({"base": section(), "variants": [{}, {"density_kg_m3": 1.0}, {"density_kg_m3": 1.1}]}),
        )
        .await,
        422,
    )
    .await;
    assert_eq!(body["errors"][0]["pointer"], "/variants", "{body}");
}

#[tokio::test]
async fn a_retried_study_is_replayed_and_a_reused_key_refused() {
    let app = spawn_app();
    let request = json!({"base": section(), "variants": [{}, {"blade": {"mass_ratio": 30.0}}]});
    let send = |body: Value| {
        let app = &app;
        async move {
            app.client
                .post(app.url("/v1/studies"))
                .header("idempotency-key", "study-retry-1")
                .json(&body)
                .send()
                .await
                .unwrap()
        }
    };
    let first = send(request.clone()).await;
    assert_eq!(first.status(), 202);
    assert!(first.headers().get("idempotent-replayed").is_none());
    let first: Value = first.json().await.unwrap();
    let again = send(request.clone()).await;
    assert_eq!(again.status(), 202);
    assert_eq!(again.headers()["idempotent-replayed"], "true");
    let again: Value = again.json().await.unwrap();
    assert_eq!(again["id"], first["id"]);
    assert_eq!(
        again["members"][1]["analysis_id"],
        first["members"][1]["analysis_id"]
    );
    let other = json!({"base": section(), "variants": [{}]});
    let body = expect_problem(send(other).await, 422).await;
    assert!(
        body["type"]
            .as_str()
            .unwrap()
            .ends_with("idempotency-key-reused")
    );
    // two members only, not four
    let analyses: Value = app.get("/v1/analyses").await.json().await.unwrap();
    assert_eq!(analyses["items"].as_array().unwrap().len(), 2);

    // a second study of the same variants reuses the stored results
    wait_done(&app, first["id"].as_str().unwrap(), Duration::from_secs(60)).await;
    let reused = submit_study(&app, &request).await;
    assert_eq!(reused["done"], true, "{reused}");
    assert_eq!(reused["counts"]["succeeded"], 2);
}

#[tokio::test]
async fn delete_cancels_the_members_of_a_study() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let variants: Vec<Value> = (0..3)
        .map(|i| json!({"sweep": {"to": 200.0 + f64::from(i) * 1e-6}}))
        .collect();
    let study = submit_study(&app, &json!({"base": docs::slow(40), "variants": variants})).await;
    let id = study["id"].as_str().unwrap();
    let running = study["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["analysis_id"].as_str().unwrap().to_string())
        .collect::<Vec<_>>();
    // one of them runs (the claim order is by estimate, then age)
    let start = Instant::now();
    loop {
        let body: Value = app
            .get(&format!("/v1/studies/{id}"))
            .await
            .json()
            .await
            .unwrap();
        if body["counts"]["running"] == 1 {
            assert_eq!(body["status"], "running");
            assert_eq!(body["counts"]["queued"], 2);
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(20), "{body}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    let response = app
        .client
        .delete(app.url(&format!("/v1/studies/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 202);
    let done = wait_done(&app, id, Duration::from_secs(30)).await;
    assert_eq!(done["counts"]["cancelled"], 3, "{done}");
    for analysis in &running {
        let a: Value = app
            .get(&format!("/v1/analyses/{analysis}"))
            .await
            .json()
            .await
            .unwrap();
        assert_eq!(a["status"], "cancelled");
    }
    // DELETE of a done study changes nothing
    let response = app
        .client
        .delete(app.url(&format!("/v1/studies/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 200);
    let table: Value = app
        .get(&format!("/v1/studies/{id}/results"))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(table["rows"].as_array().unwrap().len(), 3);
    assert!(
        table["rows"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| r["status"] == "cancelled")
    );
}

#[tokio::test]
async fn studies_are_listed_newest_first_in_keyset_pages() {
    let app = spawn_app();
    let mut ids = Vec::new();
    for i in 0..3 {
        let request = json!({
            "base": docs::quick(),
            "variants": [{"airspeed_m_s": 60.0 + f64::from(i)}]
        });
        ids.push(
            submit_study(&app, &request).await["id"]
                .as_str()
                .unwrap()
                .to_string(),
        );
    }
    let page: Value = app.get("/v1/studies?limit=2").await.json().await.unwrap();
    let items = page["items"].as_array().unwrap();
    assert_eq!(items.len(), 2);
    assert_eq!(items[0]["id"], ids[2]);
    assert_eq!(items[1]["id"], ids[1]);
    let next = page["next"].as_str().unwrap();
    assert_eq!(next, format!("/v1/studies?limit=2&before={}", ids[1]));
    let page: Value = app.get(next).await.json().await.unwrap();
    assert_eq!(page["items"].as_array().unwrap().len(), 1);
    assert_eq!(page["items"][0]["id"], ids[0]);
    assert!(page["next"].is_null());
    expect_problem(app.get("/v1/studies?limit=0").await, 400).await;
    expect_problem(app.get("/v1/studies/not-a-uuid").await, 404).await;
    expect_problem(
        app.get(&format!("/v1/studies/{}", uuid::Uuid::now_v7()))
            .await,
        404,
    )
    .await;
}

/// A grid over design variables: the cartesian product, each member analysed at its values
/// with the sensitivities in the table; the table's d(onset)/d(value) at the middle of an axis
/// agrees with the central difference of its neighbours' onsets (whole sweeps, 1 % apart).
#[tokio::test]
async fn a_grid_study_tabulates_each_members_onsets_and_sensitivities() {
    let app = spawn_app();
    let mut base = section();
    base["design_variables"] = json!([
        {"name": "ka", "property": "torsion_stiffness", "operation": "scale", "value": 1.0}
    ]);
    base["sweep"] = json!({"unit": "m_s", "from": 0.5, "to": 3.0, "count": 26});
    let request = json!({
        "base": base,
        "grid": [
            {"name": "ka", "values": [0.99, 1.0, 1.01]},
            {"name": "xa", "property": "cg_position", "operation": "offset", "values": [0.0, 0.01]}
        ]
    });
    let study = submit_study(&app, &request).await;
    assert_eq!(study["member_count"], 6);
    assert_eq!(study["axes"], json!(["ka", "xa"]));
    assert_eq!(
        study["members"][3]["variant"],
        json!({"ka": 1.0, "xa": 0.01})
    );
    let id = study["id"].as_str().unwrap();
    let done = wait_done(&app, id, Duration::from_secs(60)).await;
    assert_eq!(done["counts"]["succeeded"], 6, "{done}");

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
    assert_eq!(
        &columns[..5],
        [
            "variant_index",
            "value[ka]",
            "value[xa]",
            "analysis_id",
            "status"
        ]
    );
    assert_eq!(
        &columns[columns.len() - 4..],
        [
            "d_value[ka]",
            "d_percent_nominal[ka]",
            "d_value[xa]",
            "d_percent_nominal[xa]"
        ]
    );
    let rows = table["rows"].as_array().unwrap();
    // the first onset of the member at (ka, xa = 0)
    let onset = |ka: f64| {
        rows.iter()
            .find(|r| r["value[ka]"] == ka && r["value[xa]"] == 0.0)
            .unwrap()
    };
    let (below, at, above) = (onset(0.99), onset(1.0), onset(1.01));
    assert_eq!(below["mode"], at["mode"]);
    assert_eq!(above["mode"], at["mode"]);
    let central =
        (above["onset_value"].as_f64().unwrap() - below["onset_value"].as_f64().unwrap()) / 0.02;
    let analytic = at["d_value[ka]"].as_f64().unwrap();
    assert!(
        (analytic / central - 1.0).abs() < 0.01,
        "d(onset)/d(ka): sensitivity {analytic}, central difference {central}"
    );
    assert!(
        at["d_percent_nominal[ka]"].is_null(),
        "no rotor: no % nominal"
    );
    // the member's own onsets are the table's
    let member = &done["members"][1];
    let onsets: Value = app
        .get(&format!(
            "/v1/analyses/{}/onsets",
            member["analysis_id"].as_str().unwrap()
        ))
        .await
        .json()
        .await
        .unwrap();
    let mut document = section();
    document["sweep"] = json!({"unit": "m_s", "from": 0.5, "to": 3.0, "count": 26});
    document["design_variables"] = json!([
        {"name": "ka", "property": "torsion_stiffness", "operation": "scale", "value": 0.99},
        {"name": "xa", "property": "cg_position", "operation": "offset", "value": 0.01}
    ]);
    let library = library_onsets(&document);
    assert_eq!(onsets.as_array().unwrap().len(), library.len());
    assert_eq!(onsets[0]["value"], library[0]["value"]);

    // the table and its CSV are sent member by member (the service holds one member's onsets
    // at a time, not the study's): no Content-Length, and the CSV has the JSON's rows
    for route in ["results", "results.csv"] {
        let response = app.get(&format!("/v1/studies/{id}/{route}")).await;
        assert_eq!(response.status(), 200);
        assert!(
            response.headers().get("content-length").is_none(),
            "{route}: {:?}",
            response.headers()
        );
        let text = response.text().await.unwrap();
        if route == "results.csv" {
            assert_eq!(text.lines().count(), rows.len() + 1, "{text}");
            assert!(text.starts_with("variant_index,value[ka],value[xa],analysis_id,status,"));
        } else {
            assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), table);
            assert!(text.starts_with(&format!("{{\"id\":\"{id}\",\"done\":true,\"columns\":[")));
        }
    }
}
