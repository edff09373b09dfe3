//! The hardening of docs/OPERATIONS.md on the compiled binary: bounded work (cost-bounded admission, the output estimate,
//! a small analysis behind fifty big ones), prompt cancellation and shutdown, results that
//! cannot wedge a row, and one process per database file.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::helpers::{database_arg, sqlite_only, test_database};
use crate::spawn::{self, Binary};

/// The `--database` of a test that runs on both backends: a fresh PostgreSQL database with
/// `ROTORFLUTTER_TEST_DATABASE_URL`, else the SQLite file `sqlite`.
fn both(sqlite: PathBuf) -> PathBuf {
    database_arg(&test_database(sqlite))
}

fn serve(database: &Path, extra: &[&str]) -> Binary {
    Binary::start(database, extra, None)
}

fn example(name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The example hingeless rotor (24 elements, 6 modes, 20 strips, Wagner, Wagner+, Wagner++) over
/// `count` points; `tag` makes the input distinct.
fn rotor_sweep(count: u32, tag: u32) -> Value {
    let mut d = example("hingeless-rotor-flutter.json");
    d["sweep"] = json!({
        "unit": "percent_nominal", "from": 40.0, "to": 200.0 + f64::from(tag) * 1e-6,
        "count": count
    });
    // 20 strips and no discretisation check: the admission tests need a sweep that is big in
    // points but admitted (the document's default is 40 strips with the check on)
    d["strip_count"] = json!(20);
    d["discretisation_check"] = json!(false);
    d
}

/// A `modes` analysis of the uniform rotating beam with `elements` beam elements.
fn beam_modes(elements: u32, modes: u32, speeds: u32, shapes: bool) -> Value {
    let mut d = example("uniform-rotating-beam.json");
    d["blade"]["element_count"] = json!(elements);
    d["blade"]["mode_count"] = json!(modes);
    d["rotor_speeds"] = json!({ "unit": "rad_s", "from": 0.0, "to": 12.0, "count": speeds });
    d["mode_shapes"] = json!(shapes);
    d
}

fn pointers(problem: &Value) -> Vec<String> {
    problem["errors"]
        .as_array()
        .unwrap_or(&Vec::new())
        .iter()
        .filter_map(|e| e["pointer"].as_str().map(str::to_string))
        .collect()
}

#[tokio::test]
async fn a_sweep_at_every_single_field_maximum_is_refused_naming_the_fields_and_the_limit() {
    let dir = tempfile::tempdir().unwrap();
    let server = serve(&both(dir.path().join("s.db")), &[]);
    let mut document = rotor_sweep(2001, 0);
    document["rotor"]["blade"]["element_count"] = json!(400);
    document["rotor"]["blade"]["mode_count"] = json!(2000);
    document["strip_count"] = json!(200);
    document["periodicity"] = json!({ "tolerance": 1e-12, "max_iterations": 200 });
    document["aero_models"] = json!(["wagner", "wagner_inflow", "wagner_inflow_periodic"]);
    let size = document.to_string().len();
    assert!(size < 4096, "a {size}-byte document");
    let sent = Instant::now();
    let (status, problem) = server.post_analysis(&document).await;
    let took = sent.elapsed();
    assert_eq!(status, 422, "{problem}");
    assert!(took < Duration::from_secs(2), "refused in {took:?}");
    let fields = pointers(&problem);
    for field in [
        "/sweep/count",
        "/aero_models",
        "/rotor/blade/mode_count",
        "/strip_count",
        "/rotor/blade/element_count",
        "/periodicity/max_iterations",
    ] {
        assert!(
            fields.iter().any(|f| f == field),
            "{field} not named: {fields:?}"
        );
    }
    let detail = problem.to_string();
    assert!(
        detail.contains("estimated computing time")
            && detail.contains("exceeds the limit of 600 s"),
        "{detail}"
    );
    assert!(detail.contains("above the limit of 1 s"), "{detail}");
    eprintln!("maximal sweep: {size} bytes refused in {took:?}");

    // the limits are the service's: a lower one refuses what the default admits
    let ordinary = rotor_sweep(33, 1);
    assert_eq!(server.post_analysis(&ordinary).await.0, 202);
    drop(server);
    let strict = serve(
        &both(dir.path().join("t.db")),
        &["--max-estimated-s", "0.5"],
    );
    let (status, problem) = strict.post_analysis(&rotor_sweep(33, 2)).await;
    assert_eq!(status, 422, "{problem}");
    assert!(
        problem.to_string().contains("limit of 0.500 s"),
        "{problem}"
    );
}

#[tokio::test]
async fn an_804_byte_modes_document_is_refused_by_its_output_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let server = serve(&both(dir.path().join("s.db")), &[]);
    // 100 elements, 500 modes, 200 speeds with mode shapes: about 1.2 GB of result
    let document = beam_modes(100, 500, 200, true);
    let sent = Instant::now();
    let (status, problem) = server.post_analysis(&document).await;
    let took = sent.elapsed();
    assert_eq!(status, 422, "{problem}");
    eprintln!(
        "modes document of {} bytes refused in {took:?}: {}",
        document.to_string().len(),
        problem["errors"][0]["message"]
    );
    let fields = pointers(&problem);
    for field in [
        "/rotor_speeds/count",
        "/blade/mode_count",
        "/mode_shapes",
        "/blade/element_count",
    ] {
        assert!(
            fields.iter().any(|f| f == field),
            "{field} not named: {fields:?}"
        );
    }
    assert!(
        problem.to_string().contains("the estimated result of"),
        "{problem}"
    );
    // without the shapes the same model is admitted, and runs
    let id = server.submit(&beam_modes(100, 20, 4, false)).await;
    let done = server.wait_terminal(&id, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
}

#[tokio::test]
async fn a_run_estimated_above_its_share_of_max_memory_is_refused_and_two_workers_share_it() {
    let dir = tempfile::tempdir().unwrap();
    // 100 elements, 100 modes, 40 speeds with shapes: a 48 MiB result, the run's peak estimated
    // at 263 MiB (measured: 194.5 MiB, tests/product/cost_estimate.rs)
    let document = beam_modes(100, 100, 40, true);
    let two = serve(
        &both(dir.path().join("two.db")),
        &["--max-memory-mib", "400", "--workers", "2"],
    );
    let (status, problem) = two.post_analysis(&document).await;
    assert_eq!(status, 422, "{problem}");
    let fields = pointers(&problem);
    for field in ["/rotor_speeds/count", "/blade/mode_count", "/mode_shapes"] {
        assert!(
            fields.iter().any(|f| f == field),
            "{field} not named: {fields:?}"
        );
    }
    let text = problem.to_string();
    assert!(
        text.contains("--max-memory-mib (400 MiB for 2 worker(s): 200 MiB each)"),
        "{problem}"
    );
    // a smaller run of the same beam fits the share
    let (status, body) = two.post_analysis(&beam_modes(100, 20, 4, false)).await;
    assert_eq!(status, 202, "{body}");
    drop(two);
    // one worker has the whole of it
    let one = serve(
        &both(dir.path().join("one.db")),
        &["--max-memory-mib", "400", "--workers", "1"],
    );
    let (status, body) = one.post_analysis(&document).await;
    assert_eq!(status, 202, "{body}");
}

#[tokio::test]
async fn a_small_hp1_analysis_finishes_promptly_behind_fifty_big_ones() {
    let dir = tempfile::tempdir().unwrap();
    // Small is an estimate of at most 1 s here: each big sweep is estimated at about 7 s and
    // HP-1 at 0.02 s, so the premise does not hang on the default's 10 s (the big sweeps'
    // estimate fell below it when the shared solves were calibrated in).
    let server = serve(&both(dir.path().join("s.db")), &["--small-estimate-s", "1"]);
    let submitted = Instant::now();
    let mut big = Vec::new();
    for tag in 0..50 {
        big.push(server.submit(&rotor_sweep(300, tag)).await);
    }
    eprintln!("50 big sweeps accepted in {:?}", submitted.elapsed());
    // both workers are busy with big ones before the small one arrives
    server
        .wait_status(&big[0], "running", Duration::from_secs(20))
        .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    let small = Instant::now();
    let id = server.submit(&example("typical-section-hp1.json")).await;
    let done = server.wait_terminal(&id, Duration::from_secs(10)).await;
    let took = small.elapsed();
    assert_eq!(done["status"], "succeeded", "{done}");
    eprintln!("HP-1 behind 50 big sweeps: done in {took:?}");
    assert!(took < Duration::from_secs(5), "HP-1 took {took:?}");
    // and the big ones are still waiting or running, not skipped
    let last = server.analysis(&big[49], 0.0).await;
    assert_eq!(last["status"], "queued", "{last}");
}

#[tokio::test]
async fn delete_stops_a_running_analysis_within_a_second_and_one_solve_is_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let server = serve(&both(dir.path().join("s.db")), &["--workers", "1"]);
    // a beam of 400 elements (one eigen-solve ≈ 6 s here) is refused: it could not be stopped
    let (status, problem) = server.post_analysis(&beam_modes(400, 8, 50, false)).await;
    assert_eq!(status, 422, "{problem}");
    assert!(
        pointers(&problem)
            .iter()
            .any(|p| p == "/blade/element_count"),
        "{problem}"
    );
    // a run of a 100-element beam (one solve ≈ 0.12 s on the idle machine) stops within
    // about one solve, also on a loaded machine
    let id = server.submit(&beam_modes(100, 8, 400, false)).await;
    server
        .wait_status(&id, "running", Duration::from_secs(20))
        .await;
    tokio::time::sleep(Duration::from_millis(1500)).await;
    let asked = Instant::now();
    let response = server
        .client
        .delete(format!("{}/v1/analyses/{id}", server.address))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 202);
    let done = server.wait_terminal(&id, Duration::from_secs(10)).await;
    let took = asked.elapsed();
    assert_eq!(done["status"], "cancelled", "{done}");
    eprintln!("DELETE of a 100-element modes run: cancelled in {took:?}");
    assert!(took < Duration::from_secs(1), "cancelled in {took:?}");
}

#[tokio::test]
async fn sigterm_during_a_big_sweep_requeues_it_and_exits_within_the_grace_period() {
    let dir = tempfile::tempdir().unwrap();
    let database = both(dir.path().join("s.db"));
    let mut server = serve(&database, &["--shutdown-grace-s", "3"]);
    let id = server.submit(&rotor_sweep(300, 7)).await;
    server
        .wait_status(&id, "running", Duration::from_secs(20))
        .await;
    tokio::time::sleep(Duration::from_millis(500)).await;
    server.signal("TERM");
    // within the grace period: the run stops at its next point (one point of this sweep is
    // about 30 small eigen-solves)
    let took = server.exit_within(Duration::from_secs(3)).await;
    eprintln!("SIGTERM during a big sweep: exited in {took:?}");
    drop(server);
    // requeued, not lost, and a new process takes it up at once
    let next = serve(&database, &[]);
    let a = next
        .wait_status(&id, "running", Duration::from_secs(10))
        .await;
    assert_eq!(a["error"], Value::Null);
}

#[tokio::test]
async fn a_second_server_on_the_same_database_refuses_to_start() {
    // several instances on one PostgreSQL are the point there (tests/api/instances.rs)
    if sqlite_only("one process per database file, by the file lock") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("s.db");
    let first = serve(&database, &[]);
    let id = first.submit(&rotor_sweep(300, 9)).await;
    first
        .wait_status(&id, "running", Duration::from_secs(20))
        .await;
    let started = Instant::now();
    let line = spawn::refused(&database, &[]);
    assert!(
        line.contains("in use by another rotorflutter process"),
        "{line}"
    );
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "refused after {:?}",
        started.elapsed()
    );
    // the first still owns its run
    let a = first.analysis(&id, 0.0).await;
    assert_eq!(a["status"], "running", "{a}");
    assert_eq!(a["error"], Value::Null);
}

#[tokio::test]
async fn a_result_that_cannot_be_stored_is_retried_until_it_is_never_left_running() {
    if sqlite_only("the full disk is a trigger written into the SQLite file") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("s.db");
    let server = serve(&database, &[]);
    // every store of a result fails, as on a full disk, until the trigger goes
    let options = sqlx::sqlite::SqliteConnectOptions::new().filename(&database);
    let pool = sqlx::SqlitePool::connect_with(options).await.unwrap();
    sqlx::query(
        "CREATE TRIGGER full_disk BEFORE INSERT ON results \
         BEGIN SELECT RAISE(ABORT, 'database or disk is full'); END",
    )
    .execute(&pool)
    .await
    .unwrap();
    let id = server.submit(&example("typical-section-hp1.json")).await;
    // it finished computing (all points done) but cannot be stored: still running, retrying
    tokio::time::sleep(Duration::from_secs(3)).await;
    let a = server.analysis(&id, 0.0).await;
    assert_eq!(a["status"], "running", "{a}");
    // space returns: the waiting result is stored
    sqlx::query("DROP TRIGGER full_disk")
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
    let done = server.wait_terminal(&id, Duration::from_secs(15)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let response = server
        .client
        .get(format!("{}/v1/analyses/{id}/results", server.address))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 200);
}
