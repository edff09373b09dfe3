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
    // an answer of the layers on every route: every operation states it, with their 400, 413
    // and 503
    let contract = rotorflutter::service::openapi::document(
        &rotorflutter::service::app::api_routes().into_openapi(),
    )
    .unwrap();
    for (path, item) in contract["paths"].as_object().unwrap() {
        for (method, operation) in item.as_object().unwrap() {
            for status in ["400", "408", "413", "503"] {
                assert!(
                    operation["responses"].get(status).is_some(),
                    "{method} {path} does not state {status}"
                );
            }
        }
    }
}

/// A stored result whose database stalls in the middle of its transfer (a lock on the results
/// table, taken once the response has begun): the stream ends within the request timeout, short
/// of its Content-Length, instead of holding the connection for as long as the lock is held.
/// PostgreSQL only: on SQLite a reader is never blocked by another connection's lock (WAL).
#[tokio::test]
async fn a_database_stalled_in_the_middle_of_a_streamed_result_ends_the_transfer() {
    if crate::helpers::postgres_only("its readers are never blocked by a lock") {
        return;
    }
    let app = crate::helpers::spawn_app_configured(|c| {
        c.request_timeout = Duration::from_secs(1);
        // one 64 KiB chunk at a time, so that the transfer has many chunks still to read
        c.chunk_budget_bytes = 64 << 10;
    });
    let id = app.submit(&crate::docs::long(1, 41)).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(60)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let mut response = reqwest::Client::new()
        .get(app.url(&format!("/v1/analyses/{id}/results")))
        .send()
        .await
        .unwrap();
    assert_eq!(response.status(), 200);
    let len = response.content_length().expect("a Content-Length");
    let first = response.chunk().await.unwrap().expect("a first chunk");
    let pool = connect(&app.database).await;
    let mut holder = pool.acquire().await.unwrap();
    for sql in ["BEGIN", "LOCK TABLE results IN ACCESS EXCLUSIVE MODE"] {
        sqlx::query(sql).execute(&mut *holder).await.unwrap();
    }
    let asked = Instant::now();
    let read = tokio::time::timeout(Duration::from_secs(15), async {
        let mut got = first.len() as u64;
        loop {
            match response.chunk().await {
                Ok(Some(c)) => got += c.len() as u64,
                Ok(None) => return Ok(got),
                Err(_) => return Err(got),
            }
        }
    })
    .await;
    let waited = asked.elapsed();
    sqlx::query("ROLLBACK").execute(&mut *holder).await.unwrap();
    match read {
        Ok(Err(got)) => assert!(got < len, "{got} of {len} bytes"),
        Ok(Ok(got)) => panic!("the whole result arrived ({got} of {len} bytes) past the lock"),
        Err(_) => panic!("the transfer still waited on the lock after {waited:?}"),
    }
    assert!(waited < Duration::from_secs(10), "{waited:?}");
    // the result is served whole once the lock is gone
    let whole = app
        .get(&format!("/v1/analyses/{id}/results"))
        .await
        .bytes()
        .await
        .unwrap();
    assert_eq!(whole.len() as u64, len);
}

/// Every write path, and readiness, while another client of the database holds every table:
/// each answers within the request timeout, `503` with `Retry-After` (the service's wait),
/// never `408` and never past the time limit.
#[tokio::test]
async fn every_write_path_under_a_held_lock_is_503_with_retry_after_within_the_time_limit() {
    let app = crate::helpers::spawn_app_configured(|c| {
        c.request_timeout = Duration::from_secs(1);
    });
    // a finished analysis to delete, before the lock
    let finished = app.submit(&crate::docs::quick_tagged(51)).await;
    let finished = finished["id"].as_str().unwrap().to_string();
    assert_eq!(
        app.wait_terminal(&finished, Duration::from_secs(30)).await["status"],
        "succeeded"
    );
    let blade = json!({"name": "held", "type": "typical_section", "semichord_m": 1.0,
        "elastic_axis_a_h": -0.2, "static_unbalance_x_alpha": 0.1,
        "radius_of_gyration_squared": 0.24, "mass_ratio": 20.0,
        "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0});
    let study = json!({"base": crate::docs::quick(), "variants": [{}, {"airspeed_m_s": 61.0}]});
    let pool = connect(&app.database).await;
    let mut holder = pool.acquire().await.unwrap();
    let locks: &[&str] = match app.database {
        Database::Sqlite(_) => &["BEGIN IMMEDIATE"],
        Database::Postgres(_) => &[
            "BEGIN",
            "LOCK TABLE analyses, results, studies, study_members, blades, rotors, \
             idempotency_keys, study_idempotency_keys, storage_probe IN EXCLUSIVE MODE",
        ],
    };
    for sql in locks {
        sqlx::query(*sql).execute(&mut *holder).await.unwrap();
    }
    let client = reqwest::Client::builder()
        .timeout(Duration::from_secs(20))
        .build()
        .unwrap();
    let requests = [
        (
            "POST /v1/studies",
            client.post(app.url("/v1/studies")).json(&study),
        ),
        (
            "POST /v1/blades",
            client.post(app.url("/v1/blades")).json(&blade),
        ),
        (
            "DELETE /v1/analyses/{id}",
            client.delete(app.url(&format!("/v1/analyses/{finished}"))),
        ),
        (
            "POST /v1/analyses with an Idempotency-Key",
            client
                .post(app.url("/v1/analyses"))
                .header("idempotency-key", "held-lock-1")
                .json(&crate::docs::quick_tagged(52)),
        ),
        (
            "POST /v1/studies with an Idempotency-Key",
            client
                .post(app.url("/v1/studies"))
                .header("idempotency-key", "held-lock-2")
                .json(&study),
        ),
    ];
    for (what, request) in requests {
        let asked = Instant::now();
        let response = request.send().await.unwrap();
        let waited = asked.elapsed();
        let status = response.status().as_u16();
        assert_eq!(status, 503, "{what}: {status}");
        assert!(response.headers().contains_key("retry-after"), "{what}");
        // the request's time limit (1 s), not the database's lock timeout (10 s)
        assert!(waited < Duration::from_secs(5), "{what}: {waited:?}");
    }
    // readiness reads and writes its probe: ready or 503 with Retry-After, within the limit
    let asked = Instant::now();
    let ready = client.get(app.url("/readyz")).send().await.unwrap();
    assert!(
        asked.elapsed() < Duration::from_secs(5),
        "{:?}",
        asked.elapsed()
    );
    match ready.status().as_u16() {
        200 => {}
        503 => assert!(ready.headers().contains_key("retry-after")),
        other => panic!("/readyz: {other}"),
    }
    sqlx::query("ROLLBACK").execute(&mut *holder).await.unwrap();
    drop(holder);
    assert_eq!(
        app.post_json("/v1/blades", &blade).await.status(),
        201,
        "the same write once the lock is gone"
    );
}

/// A study's table whose database stalls once it has begun to be sent (its second pass reads
/// each member again as it sends its rows): the stream ends within the request timeout,
/// without its last chunk, instead of holding the connection for as long as the lock is held.
/// The reader's 4 KiB window keeps the sender in the middle of the 8 MB table while the lock
/// is taken: about twice what the sender's socket buffer (at most 4 MiB) and hyper's write
/// buffer can take ahead, and within the 8 MiB a study's member documents may hold.
/// PostgreSQL only, as above.
#[tokio::test]
async fn a_database_stalled_in_the_middle_of_a_study_table_ends_the_transfer() {
    if crate::helpers::postgres_only("its readers are never blocked by a lock") {
        return;
    }
    // each member's row carries its 80 kB patch
    let request = crate::fake::padded_study(100, 80_000);
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.body_limit_bytes = 16 << 20;
        c.request_timeout = Duration::from_secs(2);
    });
    let response = app.post_json("/v1/studies", &request).await;
    assert_eq!(response.status(), 202);
    let id = response.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let started = Instant::now();
    while app
        .get(&format!("/v1/studies/{id}"))
        .await
        .json::<serde_json::Value>()
        .await
        .unwrap()["done"]
        != true
    {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the study is not done"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let path = format!("/v1/studies/{id}/results");
    let whole = app.get(&path).await.bytes().await.unwrap();
    assert!(whole.len() > 8_000_000, "{}", whole.len());
    let mut reader = crate::stalled_readers::stalled_reader(&app, &path).await;
    // the headers come after the first pass; the second is then sending, held by the window
    let mut received = Vec::new();
    let mut buf = vec![0u8; 64 << 10];
    while !received.windows(4).any(|w| w == b"\r\n\r\n") {
        let n = reader.read(&mut buf).await.unwrap();
        assert!(n > 0, "closed before the headers");
        received.extend_from_slice(&buf[..n]);
    }
    let pool = connect(&app.database).await;
    let mut holder = pool.acquire().await.unwrap();
    for sql in ["BEGIN", "LOCK TABLE results IN ACCESS EXCLUSIVE MODE"] {
        sqlx::query(sql).execute(&mut *holder).await.unwrap();
    }
    let asked = Instant::now();
    let read = tokio::time::timeout(Duration::from_secs(15), async {
        loop {
            match reader.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(n) => received.extend_from_slice(&buf[..n]),
            }
        }
    })
    .await;
    let waited = asked.elapsed();
    sqlx::query("ROLLBACK").execute(&mut *holder).await.unwrap();
    assert!(
        read.is_ok(),
        "the table still waited on the lock after {waited:?} ({} bytes)",
        received.len()
    );
    assert!(waited < Duration::from_secs(10), "{waited:?}");
    assert!(
        received.starts_with(b"HTTP/1.1 200") && !received.ends_with(b"0\r\n\r\n"),
        "{} bytes, ending {:?}",
        received.len(),
        String::from_utf8_lossy(&received[received.len().saturating_sub(40)..])
    );
    // the whole table once the lock is gone
    assert_eq!(app.get(&path).await.bytes().await.unwrap(), whole);
}
