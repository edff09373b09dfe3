//! A client that stops reading a large response (docs/OPERATIONS.md, "Slow clients, disks,
//! integrity and retention"): once the socket has accepted no byte for the write timeout, the
//! connection is closed and the response's memory freed; other clients are answered meanwhile.

use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

use crate::fake::FakeEngine;
use crate::helpers::{TestApp, spawn_app_with};

#[tokio::test]
async fn a_client_that_stops_reading_a_large_result_is_closed_after_the_write_timeout() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.write_timeout = Duration::from_millis(500);
    });
    // a CSV of about 10 MB: more than the kernel's buffers on both ends hold
    let points = 1_500_000u64;
    let id = app
        .submit(&json!({ "analysis": "fake", "points": points }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded");
    let full = app
        .get(&format!("/v1/analyses/{id}/results.csv"))
        .await
        .bytes()
        .await
        .unwrap()
        .len();
    assert!(full > 8_000_000, "{full}");

    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let address = app.address.trim_start_matches("http://").parse().unwrap();
    let mut stream = socket.connect(address).await.unwrap();
    stream
        .write_all(
            format!(
                "GET /v1/analyses/{id}/results.csv HTTP/1.1\r\nHost: test\r\n\
                 Connection: close\r\n\r\n"
            )
            .as_bytes(),
        )
        .await
        .unwrap();
    // not reading: the server's write blocks, and the write timeout runs out
    tokio::time::sleep(Duration::from_millis(1500)).await;
    assert_eq!(app.get("/healthz").await.status(), 200);
    // what is left to read ends early: the server closed the connection
    let started = Instant::now();
    let mut received = 0usize;
    let mut buf = vec![0u8; 1 << 16];
    let ended = tokio::time::timeout(Duration::from_secs(10), async {
        loop {
            match stream.read(&mut buf).await {
                Ok(0) | Err(_) => break,
                Ok(n) => received += n,
            }
        }
    })
    .await;
    assert!(ended.is_ok(), "still open after {:?}", started.elapsed());
    assert!(
        received < full,
        "the whole response ({received} of {full} bytes) was kept for a client that did not read"
    );
}

/// A client that asks for `path` over a 4 KiB receive window and never reads it.
pub(crate) async fn stalled_reader(app: &TestApp, path: &str) -> tokio::net::TcpStream {
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let address = app.address.trim_start_matches("http://").parse().unwrap();
    let mut stream = socket.connect(address).await.unwrap();
    stream
        .write_all(format!("GET {path} HTTP/1.1\r\nHost: test\r\n\r\n").as_bytes())
        .await
        .unwrap();
    stream
}

/// With a stalled reader of `path` holding the chunks' budget: a second reader of it gets its
/// first body byte only once the write timeout has closed the stalled one, and its body is
/// `whole`; meanwhile `others` (which need no room in the budget) are answered at once.
async fn second_reader_waits_for_the_budget(
    app: &TestApp,
    path: &str,
    whole: &[u8],
    others: &[&str],
) {
    let stalled = stalled_reader(app, path).await;
    // the stalled reader's buffers fill and what it is sent holds the budget
    tokio::time::sleep(Duration::from_millis(400)).await;
    let started = Instant::now();
    let second = {
        let client = app.client.clone();
        let url = app.url(path);
        tokio::spawn(async move {
            let mut response = client.get(url).send().await.unwrap();
            let mut first_byte = None;
            let mut body = Vec::new();
            while let Some(part) = response.chunk().await.unwrap() {
                first_byte.get_or_insert_with(|| started.elapsed());
                body.extend_from_slice(&part);
            }
            (first_byte, body)
        })
    };
    for k in 0..3 {
        let asked = Instant::now();
        for other in others {
            let response = match *other {
                "POST /v1/analyses" => {
                    app.post_json(
                        "/v1/analyses",
                        &json!({ "analysis": "fake", "points": 1, "point_ms": k }),
                    )
                    .await
                }
                route => app.get(route).await,
            };
            assert!(
                response.status().is_success(),
                "{other}: {}",
                response.status()
            );
        }
        assert!(
            asked.elapsed() < Duration::from_secs(2),
            "{:?}",
            asked.elapsed()
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    }
    let (first_byte, body) = tokio::time::timeout(Duration::from_secs(30), second)
        .await
        .expect("the second reader is answered once the stalled one is closed")
        .unwrap();
    let first_byte = first_byte.unwrap();
    // without the budget the second reader's first byte comes at once
    assert!(
        first_byte > Duration::from_millis(500),
        "the second reader's first byte after {first_byte:?}, while the stalled reader held \
         the budget"
    );
    assert_eq!(body, whole);
    drop(stalled);
}

/// Readers that stop reading hold at most the chunks' budget (crate::service::result_stream):
/// with a budget of one chunk, a stalled reader's chunk fills it, and a second reader of the
/// same result gets its first chunk only once the write timeout has closed the stalled one;
/// meanwhile the health check and a submission, which need no chunk, are answered at once.
#[tokio::test]
async fn stalled_readers_hold_at_most_the_chunk_budget_and_other_clients_are_answered() {
    // a 10 MB JSON: chunks of a sixteenth (625 kB), more than the sockets' buffers hold
    let pad = 1_000_000u64;
    let chunk = (10 * pad + 20).div_ceil(16) as usize;
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.write_timeout = Duration::from_millis(1500);
        c.chunk_budget_bytes = chunk;
    });
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 1, "pad": pad }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded");
    let path = format!("/v1/analyses/{id}/results");
    let whole = app.get(&path).await.bytes().await.unwrap();
    assert!(whole.len() > 10_000_000, "{}", whole.len());
    second_reader_waits_for_the_budget(&app, &path, &whole, &["/healthz", "POST /v1/analyses"])
        .await;
}

/// A stored definition is answered within the same budget: readers that stop reading a large
/// blade hold at most the budget, and a further reader waits for room (here until the write
/// timeout closes the stalled one); other clients are answered meanwhile.
#[tokio::test]
async fn stalled_readers_of_a_stored_blade_hold_at_most_the_chunk_budget() {
    // a 5.8 MB blade (20 000 stations), more than the sockets' buffers hold, under a budget
    // just above it
    let blade = crate::definitions::blade_of_stations(20_000);
    let stored = blade.to_string().len();
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.body_limit_bytes = 8 << 20;
        c.write_timeout = Duration::from_millis(1500);
        c.chunk_budget_bytes = stored + (64 << 10);
    });
    let response = app.post_json("/v1/blades", &blade).await;
    assert_eq!(response.status(), 201);
    let id = response.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let path = format!("/v1/blades/{id}");
    let whole = app.get(&path).await.bytes().await.unwrap();
    assert!(whole.len() > 5_000_000, "{}", whole.len());
    second_reader_waits_for_the_budget(&app, &path, &whole, &["/healthz", "/v1/blades"]).await;
}

/// A study with its members is answered within the same budget: its variants together may be
/// about the body limit (here 100 members of 50 kB each, a 5 MB answer), readers that stop
/// reading it hold at most the budget, and a further reader waits for room; other clients are
/// answered meanwhile.
#[tokio::test]
async fn stalled_readers_of_a_large_study_hold_at_most_the_chunk_budget() {
    let request = crate::fake::padded_study(100, 50_000);
    let app = spawn_app_with(Arc::new(FakeEngine), |c| {
        c.workers = 1;
        c.body_limit_bytes = 8 << 20;
        c.write_timeout = Duration::from_millis(1500);
        c.chunk_budget_bytes = 5_300_000;
    });
    let response = app.post_json("/v1/studies", &request).await;
    assert_eq!(response.status(), 202);
    let id = response.json::<serde_json::Value>().await.unwrap()["id"]
        .as_str()
        .unwrap()
        .to_string();
    let path = format!("/v1/studies/{id}");
    // once every member has finished, the answer no longer changes
    let started = Instant::now();
    let whole = loop {
        let whole = app.get(&path).await.bytes().await.unwrap();
        let view: serde_json::Value = serde_json::from_slice(&whole).unwrap();
        if view["done"] == true {
            break whole;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "the study is not done"
        );
        tokio::time::sleep(Duration::from_millis(100)).await;
    };
    assert!(
        (5_000_000..5_300_000).contains(&whole.len()),
        "{}",
        whole.len()
    );
    second_reader_waits_for_the_budget(&app, &path, &whole, &["/healthz", "/v1/studies"]).await;
}
