//! Time limits say who was slow (docs/OPERATIONS.md, "Time limits"): a stalled database is the
//! service's fault, `503` with `Retry-After`; `408` only for a client that did not send its
//! request in time.

use std::sync::Arc;
use std::time::{Duration, Instant};

use rotorflutter::service::config::Database;
use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

use crate::fake::FakeEngine;
use crate::helpers::{connect, expect_problem, spawn_app_with};

#[tokio::test]
async fn a_stalled_database_is_503_with_retry_after_not_408() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.request_timeout = Duration::from_secs(1);
    });
    let document = json!({ "analysis": "fake", "points": 1 });
    // another client of the database holds the lock a submission needs
    let pool = connect(&app.database).await;
    let mut holder = pool.acquire().await.unwrap();
    let locks: &[&str] = match app.database {
        Database::Sqlite(_) => &["BEGIN IMMEDIATE"],
        Database::Postgres(_) => &["BEGIN", "LOCK TABLE analyses IN ACCESS EXCLUSIVE MODE"],
    };
    for sql in locks {
        sqlx::query(*sql).execute(&mut *holder).await.unwrap();
    }
    let start = Instant::now();
    let response = app.post_json("/v1/analyses", &document).await;
    let waited = start.elapsed();
    let retry_after = response
        .headers()
        .get("retry-after")
        .map(|v| v.to_str().unwrap().to_string());
    let problem = expect_problem(response, 503).await;
    assert_eq!(problem["type"], "urn:rotorflutter:problem:server-timeout");
    assert!(retry_after.is_some_and(|s| s.parse::<u64>().unwrap() > 0));
    // the request's time limit, not the database's own lock timeout (10 s)
    assert!(waited < Duration::from_secs(5), "{waited:?}");
    sqlx::query("ROLLBACK").execute(&mut *holder).await.unwrap();
    drop(holder);
    // once the lock is gone the same submission is accepted
    app.submit(&document).await;
}

#[tokio::test]
async fn a_client_that_does_not_send_its_body_in_time_is_408() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.request_timeout = Duration::from_secs(1);
    });
    let mut stream = tokio::net::TcpStream::connect(app.address.trim_start_matches("http://"))
        .await
        .unwrap();
    // the headers promise 100 bytes; one is sent
    stream
        .write_all(
            b"POST /v1/analyses HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n\
              Content-Length: 100\r\nConnection: close\r\n\r\n{",
        )
        .await
        .unwrap();
    let mut answer = String::new();
    tokio::time::timeout(Duration::from_secs(10), stream.read_to_string(&mut answer))
        .await
        .expect("answered")
        .unwrap();
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(
        answer.contains("urn:rotorflutter:problem:timeout"),
        "{answer}"
    );
}
