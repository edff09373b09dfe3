//! Stored bytes counted where they are created (docs/OPERATIONS.md, "Slow clients, disks,
//! integrity and retention"): every path that creates rows checks the size quota with what it is
//! about to write, and a queued analysis stores its references to stored definitions, not a
//! copy of each, resolving them when it is claimed. On both backends.

use std::time::Duration;

use serde_json::{Value, json};
use sqlx::Row;

use crate::definitions::{self, blade_of_stations};
use crate::helpers::{TestApp, connect, expect_problem, spawn_app_configured};

/// The three-point sweep of a four-bladed rotor of `blade` (inline or an id) of
/// `tests/api/definitions.rs`, ending at `to` per cent of nominal (distinct inputs).
fn sweep(blade: Value, to: f64) -> Value {
    let mut document = definitions::sweep(definitions::rotor(blade));
    document["sweep"]["to"] = json!(to);
    document
}

/// The bytes of the analyses' stored documents.
async fn document_bytes(app: &TestApp) -> i64 {
    let pool = connect(&app.database).await;
    let n: i64 =
        sqlx::query("SELECT CAST(COALESCE(SUM(LENGTH(document)), 0) AS BIGINT) AS n FROM analyses")
            .fetch_one(&pool)
            .await
            .unwrap()
            .try_get("n")
            .unwrap();
    pool.close().await;
    n
}

#[tokio::test]
async fn a_write_larger_than_the_room_left_in_the_quota_is_507_on_every_path() {
    let quota_bytes = 512 * 1024;
    let app = spawn_app_configured(|c| {
        c.workers = 1;
        c.quota_bytes = quota_bytes;
    });
    // a 577 kB definition: the database held less than the quota before it, more after
    let big = blade_of_stations(2000);
    let problem = expect_problem(app.post_json("/v1/blades", &big).await, 507).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:storage-full");

    // a 270 kB request whose three members would write 810 kB
    let blade = blade_of_stations(1000);
    let study = json!({
        "base": sweep(blade.clone(), 110.0),
        "variants": [{}, { "sweep": { "to": 111 } }, { "sweep": { "to": 112 } }]
    });
    let problem = expect_problem(app.post_json("/v1/studies", &study).await, 507).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:storage-full");
    assert!(
        problem["detail"].as_str().unwrap().contains("quota"),
        "{problem}"
    );
    let studies: Value = app.get("/v1/studies").await.json().await.unwrap();
    assert_eq!(
        studies["items"],
        json!([]),
        "nothing of the study is stored"
    );
    assert_eq!(document_bytes(&app).await, 0);
    // those were the requests' own refusals: the instance stays ready for every other client
    let ready = app.get("/readyz").await;
    assert_eq!(ready.status(), 200, "{}", ready.text().await.unwrap());

    // what fits is accepted
    let response = app.post_json("/v1/blades", &blade).await;
    assert_eq!(response.status(), 201);
}

#[tokio::test]
async fn queued_analyses_of_one_stored_blade_store_the_reference_and_run_it() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let blade = blade_of_stations(2000);
    let response = app.post_json("/v1/blades", &blade).await;
    assert_eq!(response.status(), 201);
    let stored: Value = response.json().await.unwrap();
    let definition = stored["definition"].to_string().len() as i64;
    let blade_id = stored["id"].clone();

    let submissions = 5;
    let mut ids = Vec::new();
    for k in 0..submissions {
        let queued = app
            .submit(&sweep(blade_id.clone(), 110.0 + f64::from(k)))
            .await;
        assert_eq!(queued["reused_result"], false);
        ids.push(queued["id"].as_str().unwrap().to_string());
    }
    let bytes = document_bytes(&app).await;
    eprintln!(
        "{submissions} queued analyses of one {definition}-byte stored blade: {bytes} bytes of \
         documents, {} a row",
        bytes / i64::from(submissions)
    );
    assert!(
        bytes < definition / 10,
        "{bytes} bytes of documents for one {definition}-byte definition"
    );

    // the first runs on the blade it references, resolved when claimed; the rest are cancelled
    for id in &ids[1..] {
        app.client
            .delete(app.url(&format!("/v1/analyses/{id}")))
            .send()
            .await
            .unwrap();
    }
    let done = app.wait_terminal(&ids[0], Duration::from_secs(120)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    // its input is the resolved document: the same sweep with the blade inline reuses its result
    let inline = app.submit(&sweep(blade, 110.0)).await;
    assert_eq!(inline["reused_result"], true, "{inline}");
    let by_reference: Value = app
        .get(&format!("/v1/analyses/{}/results", ids[0]))
        .await
        .json()
        .await
        .unwrap();
    let inline_id = inline["id"].as_str().unwrap();
    let reused: Value = app
        .get(&format!("/v1/analyses/{inline_id}/results"))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(by_reference, reused);
}

/// A `modes` analysis of a two-mode modal blade whose first mode is called `name`.
fn named_modes(name: &str) -> Value {
    json!({
        "analysis": "modes",
        "blade": {
            "type": "modal",
            "stations": [
                {"radius_m": 0.1, "chord_m": 0.1, "elastic_axis_chord_fraction": 0.25},
                {"radius_m": 1.0, "chord_m": 0.1, "elastic_axis_chord_fraction": 0.25}
            ],
            "modes": [
                {"name": name, "nonrotating_frequency_rad_s": 5.0, "southwell_coefficient": 1.0,
                 "generalized_mass_kg": 1.0, "flap_m": [0.0, 1.0], "pitch_rad": [0.0, 0.0]},
                {"nonrotating_frequency_rad_s": 20.0, "generalized_mass_kg": 1.0,
                 "flap_m": [0.0, 0.0], "pitch_rad": [0.0, 1.0]}
            ]
        },
        "rotor_speeds": {"unit": "rad_s", "from": 0.0, "to": 10.0, "count": 3}
    })
}

/// A mode's name is copied into every record of that mode: the contract bounds it (32
/// characters, no control character) and the estimate counts it (tests/product/cost_estimate.rs).
#[tokio::test]
async fn a_mode_name_the_output_would_copy_is_bounded_at_its_field() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let longest = "ψ".repeat(rotorflutter::validation::MAX_MODE_NAME_CHARS);
    let accepted = app.submit(&named_modes(&longest)).await;
    let done = app
        .wait_terminal(accepted["id"].as_str().unwrap(), Duration::from_secs(30))
        .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let result: Value = app
        .get(&format!(
            "/v1/analyses/{}/results",
            accepted["id"].as_str().unwrap()
        ))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(result["points"][0]["modes"][0]["name"], longest.as_str());

    for name in [format!("{longest}x"), "flap\n1".to_string()] {
        let response = app.post_json("/v1/analyses", &named_modes(&name)).await;
        let problem = expect_problem(response, 422).await;
        assert_eq!(
            problem["errors"][0]["pointer"], "/blade/modes/0/name",
            "{problem}"
        );
    }
}

/// A study whose members would be copies of a large inline blade is refused before any member
/// is built, naming the variants and the way out (store the blade, refer to it): 40 copies of a
/// 270 kB blade would have been 11 MB of documents, built whole in memory and stored 40 times.
/// The same study over the stored blade is admitted, each member holding the reference.
#[tokio::test]
async fn a_study_of_copies_of_a_large_inline_blade_is_refused_before_its_members_are_built() {
    let app = spawn_app_configured(|c| c.workers = 1);
    let blade = blade_of_stations(1000);
    let variants: Vec<Value> = (0..40)
        .map(|k| json!({ "sweep": { "to": 110 + k } }))
        .collect();
    let study = json!({ "base": sweep(blade.clone(), 110.0), "variants": variants });
    let problem = expect_problem(app.post_json("/v1/studies", &study).await, 422).await;
    assert_eq!(problem["errors"][0]["pointer"], "/variants", "{problem}");
    let message = problem["errors"][0]["message"].as_str().unwrap();
    assert!(
        message.contains("/v1/blades") && message.contains("MiB"),
        "{message}"
    );
    assert_eq!(document_bytes(&app).await, 0);

    let stored: Value = app
        .post_json("/v1/blades", &blade)
        .await
        .json()
        .await
        .unwrap();
    let referenced = json!({ "base": sweep(stored["id"].clone(), 110.0), "variants": variants });
    let response = app.post_json("/v1/studies", &referenced).await;
    assert_eq!(response.status(), 202, "{}", response.text().await.unwrap());
    let definition = stored["definition"].to_string().len() as i64;
    assert!(
        document_bytes(&app).await < definition,
        "the members hold the reference"
    );
}
