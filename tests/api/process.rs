//! The compiled binary: `kill -9` while analyses are queued and running loses nothing (a restart
//! finishes every one); SIGTERM returns running analyses to the queue and exits promptly; the
//! command line rejects what it must. The kill and the SIGTERM run on both backends (with
//! `ROTORFLUTTER_TEST_DATABASE_URL`, a fresh PostgreSQL database each).

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

use serde_json::Value;
use sqlx::Row;

use crate::docs;
use crate::helpers::{connect, database_arg, test_database};
use rotorflutter::service::config::Database;

use crate::spawn::{self, Binary};

fn start(database: &Database, workers: u8) -> Binary {
    let workers = workers.to_string();
    let mut args = vec!["--workers", &workers];
    // a restart on SQLite knows the killed process dead (it holds the file lock); on a shared
    // PostgreSQL the killed instance's runs are claimable only once their leases expire
    if matches!(database, Database::Postgres(_)) {
        args.extend(["--lease-ttl-s", "2"]);
    }
    Binary::start(&database_arg(database), &args, None)
}

/// Status of every analysis, straight from the database.
async fn statuses(database: &Database) -> Vec<(String, String)> {
    let pool = connect(database).await;
    let rows = sqlx::query("SELECT id, status FROM analyses ORDER BY id")
        .fetch_all(&pool)
        .await
        .unwrap();
    pool.close().await;
    rows.iter()
        .map(|r| (r.get::<String, _>("id"), r.get::<String, _>("status")))
        .collect()
}

#[tokio::test]
async fn sigkill_with_analyses_queued_and_running_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let database = test_database(dir.path().join("data").join("service.db"));
    let mut first = start(&database, 1);
    let mut ids = Vec::new();
    for tag in 0..4 {
        ids.push(first.submit(&docs::long(8, 100 + tag)).await);
    }
    // the first is running
    let deadline = Instant::now() + Duration::from_secs(20);
    while first.analysis(&ids[0], 0.0).await["status"] != "running" {
        assert!(Instant::now() < deadline, "never ran");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    first.child.kill().expect("SIGKILL");
    first.child.wait().unwrap();

    // what the crash left: one running, the others queued, all four present
    let left = statuses(&database).await;
    assert_eq!(left.len(), 4, "{left:?}");
    assert!(left.iter().any(|(_, s)| s == "running"), "{left:?}");
    assert!(left.iter().any(|(_, s)| s == "queued"), "{left:?}");

    let second = start(&database, 2);
    for id in &ids {
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let a = second.analysis(id, 10.0).await;
            if a["status"] == "succeeded" {
                break;
            }
            assert!(
                a["status"] == "queued" || a["status"] == "running",
                "after restart: {a}"
            );
            assert!(Instant::now() < deadline, "not finished after restart: {a}");
        }
        let response = second
            .client
            .get(format!("{}/v1/analyses/{id}/results.csv", second.address))
            .send()
            .await
            .unwrap();
        assert_eq!(response.status(), 200);
    }
    let list: Value = second
        .client
        .get(format!("{}/v1/analyses", second.address))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    assert_eq!(list["items"].as_array().unwrap().len(), 4);
}

/// The binary with one worker and, on PostgreSQL, a 1 s lease (a killed instance's run is
/// claimable once its lease expires).
fn start_quick_lease(database: &Database) -> Binary {
    let mut args = vec!["--workers", "1"];
    if matches!(database, Database::Postgres(_)) {
        args.extend(["--lease-ttl-s", "1"]);
    }
    Binary::start(&database_arg(database), &args, None)
}

/// How many times the analysis `id` was claimed, straight from the database.
async fn attempts(database: &Database, id: &str) -> i64 {
    let pool = connect(database).await;
    let attempts = sqlx::query("SELECT attempts FROM analyses WHERE id = $1")
        .bind(id)
        .fetch_one(&pool)
        .await
        .unwrap()
        .get("attempts");
    pool.close().await;
    attempts
}

/// A document whose run ended the process twice (docs/OPERATIONS.md, "Several instances on
/// PostgreSQL") is quarantined: failed with the reason, never claimed a third time, and the
/// service carries on.
#[tokio::test]
async fn a_document_whose_run_ended_the_process_twice_is_quarantined() {
    let dir = tempfile::tempdir().unwrap();
    let database = test_database(dir.path().join("service.db"));
    let mut process = start_quick_lease(&database);
    let id = process.submit(&docs::slow(400)).await;
    for round in 0..2 {
        if round > 0 {
            process = start_quick_lease(&database);
        }
        // claimed by this process (on PostgreSQL the row still shows the killed owner's run
        // until its lease expires): its claim is counted
        let deadline = Instant::now() + Duration::from_secs(20);
        while attempts(&database, &id).await != round + 1 {
            assert!(Instant::now() < deadline, "not claimed again");
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        process.child.kill().expect("SIGKILL");
        process.child.wait().unwrap();
    }
    let third = start_quick_lease(&database);
    let ended = third.wait_terminal(&id, Duration::from_secs(20)).await;
    assert_eq!(ended["status"], "failed", "{ended}");
    let error = ended["error"].as_str().unwrap();
    assert!(error.starts_with("quarantined: "), "{error}");
    assert_eq!(attempts(&database, &id).await, 2);
    let quick = third.submit(&docs::quick()).await;
    let quick = third.wait_terminal(&quick, Duration::from_secs(20)).await;
    assert_eq!(quick["status"], "succeeded");
}

#[tokio::test]
async fn sigterm_puts_running_analyses_back_in_the_queue_and_exits() {
    let dir = tempfile::tempdir().unwrap();
    let database = test_database(dir.path().join("service.db"));
    let mut process = start(&database, 1);
    let running = process.submit(&docs::slow(200)).await;
    let queued = process.submit(&docs::slow(201)).await;
    let deadline = Instant::now() + Duration::from_secs(20);
    while process.analysis(&running, 0.0).await["status"] != "running" {
        assert!(Instant::now() < deadline, "never ran");
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    let signalled = Instant::now();
    process.signal("TERM");
    let status = loop {
        if let Some(status) = process.child.try_wait().unwrap() {
            break status;
        }
        assert!(
            signalled.elapsed() < Duration::from_secs(10),
            "did not exit after SIGTERM"
        );
        tokio::time::sleep(Duration::from_millis(10)).await;
    };
    assert!(status.success(), "exit status {status:?}");
    // the running analysis was interrupted (a full run takes far longer than the exit did)
    let left = statuses(&database).await;
    assert_eq!(left, {
        let mut v = vec![
            (running.clone(), "queued".to_string()),
            (queued, "queued".to_string()),
        ];
        v.sort();
        v
    });

    // and a restart runs it again at once (a full run takes minutes)
    let again = start(&database, 2);
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        let a = again.analysis(&running, 0.0).await;
        if a["status"] == "running" {
            assert_eq!(a["error"], Value::Null, "{a}");
            break;
        }
        assert_eq!(a["status"], "queued", "{a}");
        assert!(Instant::now() < deadline, "not running again: {a}");
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
}

#[test]
fn the_command_line_rejects_a_third_worker_and_prints_help_without_a_subcommand() {
    let out = Command::new(spawn::bin())
        .args(["serve", "--workers", "3"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--workers"));
    let out = Command::new(spawn::bin()).output().unwrap();
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(help.contains("serve"), "{help}");
}

/// The database directory cannot be created. Tests may run as root, for whom a `chmod` does not
/// make a directory unwritable; a path through a regular file, and a path in `/proc` (where no
/// one creates directories), cannot be created by anyone.
#[test]
fn a_database_directory_that_cannot_be_created_is_a_one_line_start_up_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, "not a directory").unwrap();
    let database = file.join("data").join("service.db");
    let line = spawn::refused(&database, &[]);
    assert!(
        line.contains("cannot create the database directory")
            && line.contains(&*file.join("data").to_string_lossy()),
        "{line}"
    );

    let database = Path::new("/proc/rotorflutter-no-such-dir/service.db");
    let line = spawn::refused(database, &[]);
    assert!(line.contains("/proc/rotorflutter-no-such-dir"), "{line}");
}

/// The directory exists but cannot be written: a read-only mode bit for an ordinary user; for
/// root (who writes through mode bits) `/proc` itself, which is a read-only place for everyone.
#[test]
fn a_database_in_a_read_only_directory_is_a_one_line_start_up_error() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let read_only = dir.path().join("read-only");
    std::fs::create_dir(&read_only).unwrap();
    std::fs::set_permissions(&read_only, std::fs::Permissions::from_mode(0o555)).unwrap();
    let mode_bits_bind = std::fs::write(read_only.join("probe"), "").is_err();
    let database = if mode_bits_bind {
        read_only.join("service.db")
    } else {
        Path::new("/proc/service.db").to_path_buf()
    };
    let line = spawn::refused(&database, &[]);
    assert!(
        line.contains("cannot open the database") && line.contains(&*database.to_string_lossy()),
        "{line}"
    );
    std::fs::set_permissions(&read_only, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn a_missing_token_file_is_a_one_line_start_up_error() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-token");
    let database = dir.path().join("service.db");
    let line = spawn::refused(
        &database,
        &["--auth-token-file", missing.to_str().expect("a UTF-8 path")],
    );
    assert!(
        line.contains("auth token file") && line.contains(&*missing.to_string_lossy()),
        "{line}"
    );
    assert!(
        !database.exists(),
        "nothing is created before the configuration is valid"
    );
}

#[tokio::test]
async fn a_token_from_a_file_guards_the_api() {
    let dir = tempfile::tempdir().unwrap();
    let token_file = dir.path().join("token");
    std::fs::write(&token_file, "file-token\n").unwrap();
    let mut command = spawn::command(&dir.path().join("service.db"), &[], None);
    command.env("ROTORFLUTTER_AUTH_TOKEN_FILE", &token_file);
    let process = Binary::spawn(command);
    let url = format!("{}/v1/analyses", process.address);
    let bare = process.client.get(&url).send().await.unwrap();
    assert_eq!(bare.status(), 401);
    let authed = process
        .client
        .get(&url)
        .bearer_auth("file-token")
        .send()
        .await
        .unwrap();
    assert_eq!(authed.status(), 200);
}

/// Logs go to stderr; when whoever reads them goes away (a closed pipe), the service keeps
/// answering instead of failing every request on the write of its log line.
#[tokio::test]
async fn a_closed_log_pipe_does_not_stop_the_service() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = spawn::command(&dir.path().join("service.db"), &[], None)
        .spawn()
        .expect("the binary starts");
    let mut lines = BufReader::new(child.stderr.take().expect("stderr")).lines();
    let addr = lines
        .by_ref()
        .take(50)
        .map_while(Result::ok)
        .filter_map(|line| serde_json::from_str::<Value>(&line).ok())
        .find_map(|e| e["fields"]["addr"].as_str().map(str::to_string))
        .expect("the service reports its address");
    drop(lines);
    let process = Binary::attach(child, format!("http://{addr}"));
    for _ in 0..3 {
        let response = process
            .client
            .get(format!("{}/v1/analyses", process.address))
            .send()
            .await
            .expect("the service answers with its log pipe closed");
        assert_eq!(response.status(), 200);
    }
    let id = process.submit(&docs::quick()).await;
    assert_eq!(process.analysis(&id, 30.0).await["status"], "succeeded");
}

/// `rotorflutter serve` with no `--database` (and no `ROTORFLUTTER_DATABASE`) creates and uses
/// the SQLite file `./data/rotorflutter.db`, whatever backend the suite runs on (README.md,
/// "Several instances on PostgreSQL": the embedded default needs nothing installed).
#[tokio::test]
async fn serve_without_a_database_argument_creates_and_uses_its_sqlite_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut command = Command::new(spawn::bin());
    command
        .args(["serve", "--bind", "127.0.0.1:0"])
        .current_dir(dir.path())
        .env("ROTORFLUTTER_LOG", "json")
        .env("RUST_LOG", "info")
        .env_remove("ROTORFLUTTER_DATABASE")
        .env_remove("ROTORFLUTTER_AUTH_TOKEN")
        .env_remove("ROTORFLUTTER_AUTH_TOKEN_FILE")
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped());
    let mut child = command.spawn().expect("the binary starts");
    let address = spawn::serving_address(child.stderr.take().expect("stderr"));
    let server = Binary::attach(child, address);
    let file = dir.path().join("data").join("rotorflutter.db");
    assert!(file.is_file(), "{} was created", file.display());
    let id = server.submit(&docs::quick()).await;
    let done = server.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    server.stop();
    // the analysis is in that file
    let stored = statuses(&Database::Sqlite(file)).await;
    assert_eq!(stored, vec![(id, "succeeded".to_string())]);
}
