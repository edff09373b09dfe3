//! A client that stops reading a large response (docs/OPERATIONS.md, "Slow clients, disks,
//! integrity and retention"): once the socket has accepted no byte for the write timeout, the
//! connection is closed and the response's memory freed; other clients are answered meanwhile.

use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::json;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

use crate::fake::FakeEngine;
use crate::helpers::spawn_app_with;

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
