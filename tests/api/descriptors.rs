//! Descriptors have a budget (docs/OPERATIONS.md, "Slow clients, disks, integrity and
//! retention"): whatever holds a connection (an idle keep-alive, half-sent headers, a body that
//! trickles, a long-poll, a response not read), a new submission and `/healthz` are answered at
//! the connection limit: the longest-idle connection gives way, else the one that has waited
//! longest on its client, and when every connection is busy with the service's own work the
//! new one is `503` with `Retry-After`.

use std::sync::Arc;
use std::time::{Duration, Instant};

use rotorflutter::service::config::Database;
use serde_json::{Value, json};
use tokio::io::AsyncWriteExt;
use tokio::net::TcpStream;

use crate::fake::FakeEngine;
use crate::helpers::{TestApp, connect, expect_problem, spawn_app_configured, spawn_app_with};

/// A client of its own, one connection per request, answering within `limit`.
fn fresh_client(limit: Duration) -> reqwest::Client {
    reqwest::Client::builder()
        .pool_max_idle_per_host(0)
        .timeout(limit)
        .build()
        .unwrap()
}

/// A POST whose headers promise 100 bytes of body and whose body stops after one.
async fn trickling_body(app: &TestApp) -> TcpStream {
    let mut stream = TcpStream::connect(app.address.trim_start_matches("http://"))
        .await
        .unwrap();
    stream
        .write_all(
            b"POST /v1/analyses HTTP/1.1\r\nHost: test\r\nContent-Type: application/json\r\n\
              Content-Length: 100\r\n\r\n{",
        )
        .await
        .unwrap();
    stream
}

/// `request`'s answer, which must come within `limit`.
async fn answered_within<T>(limit: Duration, request: impl std::future::Future<Output = T>) -> T {
    let asked = Instant::now();
    let answer = request.await;
    assert!(
        asked.elapsed() < limit,
        "answered after {:?}",
        asked.elapsed()
    );
    answer
}

/// A submission and `/healthz` on `client` are answered, `202` and `200`, within `within`.
async fn submission_and_healthz_answered(
    app: &TestApp,
    client: &reqwest::Client,
    document: &Value,
    within: Duration,
) {
    let asked = Instant::now();
    let submitted = client
        .post(app.url("/v1/analyses"))
        .json(document)
        .send()
        .await
        .expect("a submission at the limit is answered");
    assert_eq!(submitted.status(), 202);
    let health = client
        .get(app.url("/healthz"))
        .send()
        .await
        .expect("healthz at the limit is answered");
    assert_eq!(health.status(), 200);
    assert!(asked.elapsed() < within, "{:?}", asked.elapsed());
}

#[tokio::test]
async fn trickling_bodies_at_the_connection_limit_give_way_to_a_submission_and_healthz() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.max_connections = 4;
        c.request_timeout = Duration::from_secs(20);
    });
    let mut held = Vec::new();
    for _ in 0..4 {
        held.push(trickling_body(&app).await);
    }
    // longer than a transfer's pause (listen::CLIENT_WAIT_MS)
    tokio::time::sleep(Duration::from_millis(500)).await;
    submission_and_healthz_answered(
        &app,
        &fresh_client(Duration::from_secs(3)),
        &json!({ "analysis": "fake", "points": 1 }),
        Duration::from_secs(2),
    )
    .await;
    drop(held);
}

#[tokio::test]
async fn long_polls_and_trickling_bodies_at_the_limit_leave_room_and_a_study_answers_at_once() {
    let app = spawn_app_configured(|c| {
        c.workers = 1;
        c.max_connections = 6;
        c.request_timeout = Duration::from_secs(20);
    });
    // no connection of the setup stays open (an idle one would give way first)
    let setup = fresh_client(Duration::from_secs(10));
    let slow: Value = setup
        .post(app.url("/v1/analyses"))
        .json(&crate::docs::slow(90))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = slow["id"].as_str().expect("an analysis").to_string();
    let study: Value = setup
        .post(app.url("/v1/studies"))
        .json(&json!({"base": crate::docs::quick(), "variants": [{}, {"airspeed_m_s": 60.0}]}))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let study_id = study["id"].as_str().expect("a study").to_string();
    // the three long-polls that half of 6 connections allow, and three trickling bodies
    let path = format!("/v1/analyses/{id}?wait=30");
    let waiting: Vec<_> = (0..3)
        .map(|_| {
            let client = reqwest::Client::new();
            let url = app.url(&path);
            tokio::spawn(async move { client.get(url).send().await.unwrap().status() })
        })
        .collect();
    let mut held = Vec::new();
    for _ in 0..3 {
        held.push(trickling_body(&app).await);
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let client = fresh_client(Duration::from_secs(3));
    let asked = Instant::now();
    // a fourth long-poll is refused at once; the slot it would take is the long-polls' own
    let refused = client.get(app.url(&path)).send().await.expect("answered");
    assert!(refused.headers().contains_key("retry-after"));
    assert_eq!(
        expect_problem(refused, 503).await["type"],
        "urn:rotorflutter:problem:unavailable"
    );
    // a study has no long-poll: `wait` is refused at once (crate::service::query_params),
    // it does not hold a connection, and the study answers at once
    let refused = client
        .get(app.url(&format!("/v1/studies/{study_id}?wait=30")))
        .send()
        .await
        .expect("answered");
    let problem = expect_problem(refused, 400).await;
    assert!(
        problem["detail"].as_str().unwrap().contains("\"wait\""),
        "{problem}"
    );
    let got = client
        .get(app.url(&format!("/v1/studies/{study_id}")))
        .send()
        .await
        .expect("answered");
    assert_eq!(got.status(), 200);
    submission_and_healthz_answered(
        &app,
        &client,
        &crate::docs::quick_tagged(91),
        Duration::from_secs(3),
    )
    .await;
    assert!(
        asked.elapsed() < Duration::from_secs(3),
        "{:?}",
        asked.elapsed()
    );
    drop(held);
    setup
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    for w in waiting {
        assert_eq!(w.await.unwrap(), 200);
    }
}

#[tokio::test]
async fn when_every_connection_waits_on_the_service_a_new_one_is_503_with_retry_after() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.max_connections = 2;
        c.request_timeout = Duration::from_secs(4);
    });
    let slow = app
        .submit(&json!({ "analysis": "fake", "points": 200, "point_ms": 50 }))
        .await;
    let id = slow["id"].as_str().unwrap().to_string();
    // the one long-poll that half of 2 connections allow
    let poll = {
        let client = fresh_client(Duration::from_secs(30));
        let url = app.url(&format!("/v1/analyses/{id}?wait=20"));
        tokio::spawn(async move { client.get(url).send().await.map(|r| r.status()) })
    };
    tokio::time::sleep(Duration::from_millis(300)).await;
    // a submission stalled on a lock another client of the database holds
    let pool = connect(&app.database).await;
    let mut holder = pool.acquire().await.unwrap();
    let locks: &[&str] = match app.database {
        Database::Sqlite(_) => &["BEGIN IMMEDIATE"],
        Database::Postgres(_) => &["BEGIN", "LOCK TABLE analyses IN EXCLUSIVE MODE"],
    };
    for sql in locks {
        sqlx::query(*sql).execute(&mut *holder).await.unwrap();
    }
    let stalled = {
        let client = fresh_client(Duration::from_secs(30));
        let url = app.url("/v1/analyses");
        tokio::spawn(async move {
            client
                .post(url)
                .json(&json!({ "analysis": "fake", "points": 2 }))
                .send()
                .await
                .map(|r| r.status())
        })
    };
    tokio::time::sleep(Duration::from_millis(500)).await;
    let refused = answered_within(
        Duration::from_secs(2),
        fresh_client(Duration::from_secs(3))
            .get(app.url("/healthz"))
            .send(),
    )
    .await
    .expect("a connection beyond the limit is answered");
    assert!(refused.headers().contains_key("retry-after"));
    assert_eq!(
        expect_problem(refused, 503).await["type"],
        "urn:rotorflutter:problem:unavailable"
    );
    sqlx::query("ROLLBACK").execute(&mut *holder).await.unwrap();
    drop(holder);
    // the stalled submission was the service's wait: 503 (its time limit) or 202 once the lock went
    let status = stalled.await.unwrap().expect("answered");
    assert!(matches!(status.as_u16(), 202 | 503), "{status}");
    app.client
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(poll.await.unwrap().expect("answered"), 200);
    assert_eq!(app.get("/healthz").await.status(), 200);
}

#[tokio::test]
async fn readers_that_stopped_reading_at_the_connection_limit_give_way_to_a_submission() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.max_connections = 3;
        c.write_timeout = Duration::from_secs(30);
    });
    // a CSV of about 10 MB: more than the kernel's buffers on both ends hold
    let setup = fresh_client(Duration::from_secs(30));
    let submitted: Value = setup
        .post(app.url("/v1/analyses"))
        .json(&json!({ "analysis": "fake", "points": 1_500_000 }))
        .send()
        .await
        .unwrap()
        .json()
        .await
        .unwrap();
    let id = submitted["id"].as_str().expect("an analysis").to_string();
    let started = Instant::now();
    loop {
        let body: Value = setup
            .get(app.url(&format!("/v1/analyses/{id}")))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        if body["status"] == "succeeded" {
            break;
        }
        assert!(started.elapsed() < Duration::from_secs(30), "{body}");
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    // three readers over a 4 KiB receive window that never read
    let mut readers = Vec::new();
    for _ in 0..3 {
        let socket = tokio::net::TcpSocket::new_v4().unwrap();
        socket.set_recv_buffer_size(4096).unwrap();
        let address = app.address.trim_start_matches("http://").parse().unwrap();
        let mut stream = socket.connect(address).await.unwrap();
        stream
            .write_all(
                format!("GET /v1/analyses/{id}/results.csv HTTP/1.1\r\nHost: test\r\n\r\n")
                    .as_bytes(),
            )
            .await
            .unwrap();
        readers.push(stream);
    }
    // Their writes block once the kernel's buffers are full, which takes the service a moment
    // longer than a transfer's pause (listen::CLIENT_WAIT_MS) on a loaded machine; until then
    // they are the service's own work, and a new connection is 503 with Retry-After. Every
    // submission is answered at once either way, and one is accepted well before the write
    // timeout (30 s) would have closed the readers.
    let client = fresh_client(Duration::from_secs(3));
    let started = Instant::now();
    loop {
        let submitted = answered_within(
            Duration::from_secs(2),
            client
                .post(app.url("/v1/analyses"))
                .json(&json!({ "analysis": "fake", "points": 1 }))
                .send(),
        )
        .await
        .expect("a submission at the limit is answered");
        if submitted.status() == 202 {
            break;
        }
        assert!(submitted.headers().contains_key("retry-after"));
        expect_problem(submitted, 503).await;
        assert!(
            started.elapsed() < Duration::from_secs(15),
            "the readers did not give way to a submission in 15 s"
        );
        tokio::time::sleep(Duration::from_millis(200)).await;
    }
    let health = client
        .get(app.url("/healthz"))
        .send()
        .await
        .expect("healthz at the limit is answered");
    assert_eq!(health.status(), 200);
    drop(readers);
}
