//! Blades and rotors: validated by the core's validators, stored, listed, fetched, and
//! referenced by id from rotors and analyses (resolving to the same canonical input as inline).

use std::time::Duration;

use serde_json::{Value, json};
use sqlx::Row;

use crate::helpers::{TestApp, expect_problem, spawn_app};

/// The articulated blade of `examples/articulated-blade.json`.
fn blade() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/articulated-blade.json"
    ))
    .unwrap();
    serde_json::from_str::<Value>(&text).unwrap()["blade"].clone()
}

pub(crate) fn rotor(blade: Value) -> Value {
    json!({
        "blade": blade,
        "blade_count": 4,
        "nominal_rotor_speed_rad_s": 40.0,
        "collective_deg": 8.0
    })
}

pub(crate) fn sweep(rotor: Value) -> Value {
    json!({
        "analysis": "flutter_sweep",
        "rotor": rotor,
        "sweep": { "unit": "percent_nominal", "from": 80, "to": 110, "count": 3 },
        "strip_count": 4
    })
}

async fn create(app: &TestApp, path: &str, body: &Value) -> (String, Value) {
    let response = app.post_json(path, body).await;
    assert_eq!(response.status(), 201, "{path}");
    let location = response.headers()["location"].to_str().unwrap().to_string();
    let stored: Value = response.json().await.unwrap();
    assert_eq!(
        location,
        format!("{path}/{}", stored["id"].as_str().unwrap())
    );
    (location, stored)
}

#[tokio::test]
async fn blades_and_rotors_are_stored_listed_and_referenced() {
    let app = spawn_app();
    let mut named = blade();
    named["name"] = json!("articulated");
    let (location, stored) = create(&app, "/v1/blades", &named).await;
    let blade_id = stored["id"].as_str().unwrap().to_string();
    assert_eq!(stored["name"], "articulated");
    // the name is the service's, not part of the definition
    assert_eq!(stored["definition"], blade());
    let fetched: Value = app.get(&location).await.json().await.unwrap();
    assert_eq!(fetched, stored);
    let list: Value = app.get("/v1/blades").await.json().await.unwrap();
    assert_eq!(list["items"][0]["id"], blade_id.as_str());
    assert!(list["next"].is_null());

    // a rotor naming its blade by id
    let by_reference = rotor(json!(blade_id));
    let (_, stored) = create(&app, "/v1/rotors", &by_reference).await;
    let rotor_id = stored["id"].as_str().unwrap().to_string();
    let fetched: Value = app
        .get(&format!("/v1/rotors/{rotor_id}"))
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(fetched["definition"], by_reference);
    let list: Value = app.get("/v1/rotors?limit=1").await.json().await.unwrap();
    assert_eq!(list["items"].as_array().unwrap().len(), 1);
    assert_eq!(
        list["next"],
        format!("/v1/rotors?limit=1&before={rotor_id}").as_str()
    );

    // a reference in any form a UUID is read in finds it, as the same id in a URL does
    let braced = rotor(json!(format!("{{{}}}", blade_id.to_uppercase())));
    let (_, stored) = create(&app, "/v1/rotors", &braced).await;
    assert_eq!(stored["definition"], braced);

    // a sweep of the stored rotor (whose blade is stored too) ...
    let submitted = app.submit(&sweep(json!(rotor_id))).await;
    let done = app
        .wait_terminal(submitted["id"].as_str().unwrap(), Duration::from_secs(60))
        .await;
    assert_eq!(done["status"], "succeeded", "{done}");
    assert_eq!(done["kind"], "flutter_sweep");
    // ... is the same canonical input as the sweep with everything inline: its result is reused
    let inline = app.submit(&sweep(rotor(blade()))).await;
    assert_eq!(inline["status"], "succeeded", "{inline}");
    assert_eq!(inline["reused_result"], true);
    let upper = app
        .submit(&sweep(json!(format!(
            "urn:uuid:{}",
            rotor_id.to_uppercase()
        ))))
        .await;
    assert_eq!(upper["reused_result"], true, "{upper}");
}

#[tokio::test]
async fn definitions_are_validated_with_pointers() {
    let app = spawn_app();
    let mut bad_blade = blade();
    bad_blade["stations"][0]["chord_m"] = json!(-0.1);
    let problem = expect_problem(app.post_json("/v1/blades", &bad_blade).await, 422).await;
    assert!(
        problem["errors"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["pointer"] == "/stations/0/chord_m"),
        "{problem}"
    );

    let mut bad_rotor = rotor(blade());
    bad_rotor["blade_count"] = json!(0);
    bad_rotor["density_kg_m3"] = json!(-1.0);
    let problem = expect_problem(app.post_json("/v1/rotors", &bad_rotor).await, 422).await;
    let pointers: Vec<&str> = problem["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect();
    assert!(
        pointers.contains(&"/blade_count") && pointers.contains(&"/density_kg_m3"),
        "{pointers:?}"
    );

    let unknown = "0190d5f0-0000-7000-8000-000000000002";
    let problem = expect_problem(
        app.post_json("/v1/rotors", &rotor(json!(unknown))).await,
        422,
    )
    .await;
    assert_eq!(problem["errors"][0]["pointer"], "/blade");

    let problem = expect_problem(app.post_json("/v1/blades", &json!([1, 2])).await, 422).await;
    assert!(problem["errors"].as_array().is_some_and(|e| !e.is_empty()));
    let mut named = blade();
    named["name"] = json!(7);
    let problem = expect_problem(app.post_json("/v1/blades", &named).await, 422).await;
    assert_eq!(problem["errors"][0]["pointer"], "/name");
}

#[tokio::test]
async fn an_unknown_reference_is_a_422_at_its_pointer() {
    let app = spawn_app();
    let unknown = "0190d5f0-0000-7000-8000-000000000001";
    let document = json!({ "analysis": "modes", "blade": unknown });
    let problem = expect_problem(app.post_json("/v1/analyses", &document).await, 422).await;
    let errors = problem["errors"].as_array().unwrap();
    assert!(
        errors
            .iter()
            .any(|e| e["pointer"] == "/blade" && e["message"].as_str().unwrap().contains(unknown)),
        "{problem}"
    );
}

#[tokio::test]
async fn a_mass_that_would_overflow_the_core_is_refused_at_its_field() {
    let app = spawn_app();
    // an absurd mass per length (1e306 kg/m) would overflow the beam's matrices: it is outside
    // the physical range of its unit, so refused before it is run (a numerical failure inside
    // a run fails that analysis alone: tests/api/errors.rs)
    let mut heavy = blade();
    for station in heavy["stations"].as_array_mut().unwrap() {
        station["mass_per_length_kg_m"] = json!(1e306);
    }
    let problem = expect_problem(
        app.post_json("/v1/analyses", &sweep(rotor(heavy))).await,
        422,
    )
    .await;
    assert!(
        problem["errors"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e["pointer"] == "/rotor/blade/stations/0/mass_per_length_kg_m"),
        "{problem}"
    );
    // and the service carries on
    let quick = app.submit(&crate::docs::quick()).await;
    let quick = app
        .wait_terminal(quick["id"].as_str().unwrap(), Duration::from_secs(30))
        .await;
    assert_eq!(quick["status"], "succeeded");
}

/// The members of a study resolve their references as a single submission does: a stored
/// rotor whose blade is stored too (two reads, the rotor's blade only known once the rotor is
/// read), and an unknown id named at each member's pointer.
#[tokio::test]
async fn a_study_resolves_the_stored_definitions_of_every_member() {
    let app = spawn_app();
    let (_, blade) = create(&app, "/v1/blades", &blade()).await;
    let (_, rotor) = create(&app, "/v1/rotors", &rotor(blade["id"].clone())).await;
    let variants = json!([{ "strip_count": 4 }, { "strip_count": 5 }]);
    let response = app
        .post_json(
            "/v1/studies",
            &json!({ "base": sweep(rotor["id"].clone()), "variants": variants }),
        )
        .await;
    assert_eq!(response.status(), 202);
    let study: Value = response.json().await.unwrap();
    assert_eq!(study["member_count"], 2, "{study}");

    let unknown = "0190d5f0-0000-7000-8000-000000000003";
    let problem = expect_problem(
        app.post_json(
            "/v1/studies",
            &json!({ "base": sweep(json!(unknown)), "variants": variants }),
        )
        .await,
        422,
    )
    .await;
    let pointers: Vec<&str> = problem["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["pointer"].as_str().unwrap())
        .collect();
    assert_eq!(
        pointers,
        ["/variants/0/rotor", "/variants/1/rotor"],
        "{problem}"
    );
}

/// [`blade`] with `n` stations (the first station's properties from root to tip): a definition
/// of about 270 bytes a station.
pub(crate) fn blade_of_stations(n: usize) -> Value {
    let mut b = blade();
    let first = b["stations"][0].clone();
    let (root, tip) = (0.25, 5.0);
    let stations: Vec<Value> = (0..n)
        .map(|i| {
            let mut s = first.clone();
            s["radius_m"] = json!(root + (tip - root) * i as f64 / (n - 1) as f64);
            s
        })
        .collect();
    b["stations"] = json!(stations);
    b
}

#[tokio::test]
async fn a_list_shows_summaries_and_each_definition_is_read_on_its_own() {
    let app = spawn_app();
    let mut big = blade_of_stations(2000);
    big["name"] = json!("two thousand stations");
    let mut ids = Vec::new();
    for _ in 0..3 {
        let (_, stored) = create(&app, "/v1/blades", &big).await;
        ids.push(stored["id"].as_str().unwrap().to_string());
    }
    let response = app.get("/v1/blades").await;
    let text = response.text().await.unwrap();
    // three summaries, not three half-megabyte definitions
    assert!(text.len() < 2048, "a {}-byte page", text.len());
    let list: Value = serde_json::from_str(&text).unwrap();
    let items = list["items"].as_array().unwrap();
    assert_eq!(items.len(), 3);
    let fetched: Value = app
        .get(&format!("/v1/blades/{}", ids[2]))
        .await
        .json()
        .await
        .unwrap();
    let stored_bytes = fetched["definition"].to_string().len();
    assert!(stored_bytes > 500_000, "{stored_bytes}");
    for item in items {
        assert!(item.get("definition").is_none(), "{item}");
        assert_eq!(item["name"], "two thousand stations");
        assert_eq!(item["size_bytes"], stored_bytes);
        assert!(item["created_at"].is_string());
        let id = item["id"].as_str().unwrap();
        assert_eq!(item["links"]["self"], format!("/v1/blades/{id}"));
    }
    // a name is bounded, so that no summary can be large
    let mut long = blade();
    long["name"] = json!("n".repeat(201));
    let problem = expect_problem(app.post_json("/v1/blades", &long).await, 422).await;
    assert_eq!(problem["errors"][0]["pointer"], "/name");
}

/// Stored bytes are counted where they are created (docs/OPERATIONS.md, "Slow clients, disks,
/// integrity and retention"): a small submission that references a large stored blade and
/// reuses a stored result does not store the resolved blade again.
#[tokio::test]
async fn resubmissions_that_reuse_a_result_do_not_copy_a_referenced_definition() {
    let app = spawn_app();
    let (_, stored) = create(&app, "/v1/blades", &blade_of_stations(2000)).await;
    let document = sweep(rotor(stored["id"].clone()));
    let first = app.submit(&document).await;
    let first = app
        .wait_terminal(first["id"].as_str().unwrap(), Duration::from_secs(60))
        .await;
    assert_eq!(first["status"], "succeeded", "{first}");
    for _ in 0..10 {
        let again = app.submit(&document).await;
        assert_eq!(again["reused_result"], true);
    }
    let pool = crate::helpers::connect(&app.database).await;
    let documents: i64 =
        sqlx::query("SELECT CAST(COALESCE(SUM(LENGTH(document)), 0) AS BIGINT) AS n FROM analyses")
            .fetch_one(&pool)
            .await
            .unwrap()
            .try_get("n")
            .unwrap();
    pool.close().await;
    let definition = stored["definition"].to_string().len() as i64;
    // the first run's document holds the resolved blade once; the ten reuses add nothing
    assert!(
        documents < 2 * definition,
        "{documents} bytes of documents for one {definition}-byte definition"
    );
}
