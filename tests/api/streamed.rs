//! A large stored result is sent from the database in chunks (src/service/result_stream.rs):
//! its JSON, CSV and SVG arrive byte for byte as stored, with the headers a whole body had.

use std::sync::Arc;
use std::time::Duration;

use serde_json::json;
use sqlx::Row;
use tokio::io::{AsyncReadExt, AsyncWriteExt};

use crate::fake::FakeEngine;
use crate::helpers::{connect, spawn_app_with};

#[tokio::test]
async fn a_large_result_streamed_in_chunks_arrives_as_stored() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    // several chunks of every form in bytes and (PostgreSQL) characters, with characters of
    // one to four bytes across the chunk boundaries
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 100_000, "pad": 60_000 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");

    let pool = connect(&app.database).await;
    let row = sqlx::query("SELECT output_json, output_csv, output_svg FROM results")
        .fetch_one(&pool)
        .await
        .unwrap();
    let stored = |column: &str| row.try_get::<String, _>(column).unwrap();
    let csv_type = "text/csv; charset=utf-8; header=present";
    let cases = [
        ("results", None, "application/json", stored("output_json")),
        ("results", Some("text/csv"), csv_type, stored("output_csv")),
        ("results.csv", None, csv_type, stored("output_csv")),
        ("plot.svg", None, "image/svg+xml", stored("output_svg")),
    ];
    for (path, accept, content_type, text) in cases {
        assert!(text.len() > 4 * 65_536, "{path}: {} bytes", text.len());
        let mut request = app
            .client
            .get(app.url(&format!("/v1/analyses/{id}/{path}")));
        if let Some(accept) = accept {
            request = request.header("accept", accept);
        }
        let response = request.send().await.unwrap();
        assert_eq!(response.status(), 200, "{path}");
        let headers = response.headers().clone();
        assert_eq!(headers["content-type"], content_type, "{path}");
        assert_eq!(
            headers["content-length"],
            text.len().to_string().as_str(),
            "{path}: the length in bytes"
        );
        assert!(headers.get("transfer-encoding").is_none(), "{path}");
        let body = response.bytes().await.unwrap();
        assert!(
            body == text.as_bytes(),
            "{path}: the body differs from the stored text"
        );
    }
}

/// The body is read from the database as it is sent, and a failure to read the rest cannot
/// change the status any more: a result deleted while it is sent ends the transfer short of
/// its Content-Length, which the client sees as truncated, never as a shorter complete body.
#[tokio::test]
async fn a_result_deleted_while_it_is_sent_is_a_truncated_transfer() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    // a CSV of about 10 MB: more than the kernel's buffers on both ends hold
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 1_500_000 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");

    assert_truncated_when_deleted(&app, &id, "results.csv").await;
}

/// Requests `path` of analysis `id` over a small receive window, deletes the analysis once the
/// headers arrived, and requires the body to end short of its Content-Length: a body read
/// whole before it was sent would arrive complete.
async fn assert_truncated_when_deleted(app: &crate::helpers::TestApp, id: &str, path: &str) {
    let socket = tokio::net::TcpSocket::new_v4().unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    let address = app.address.trim_start_matches("http://").parse().unwrap();
    let mut stream = socket.connect(address).await.unwrap();
    stream
        .write_all(
            format!(
                "GET /v1/analyses/{id}/{path} HTTP/1.1\r\nHost: test\r\n\
                 Connection: close\r\n\r\n"
            )
            .as_bytes(),
        )
        .await
        .unwrap();
    let mut received = Vec::new();
    let mut buf = vec![0u8; 1 << 16];
    let head_end = loop {
        let n = stream.read(&mut buf).await.unwrap();
        assert!(n > 0, "closed before the headers");
        received.extend_from_slice(&buf[..n]);
        if let Some(at) = received.windows(4).position(|w| w == b"\r\n\r\n") {
            break at + 4;
        }
    };
    let head = String::from_utf8_lossy(&received[..head_end]).to_ascii_lowercase();
    assert!(head.starts_with("http/1.1 200"), "{head}");
    let length: usize = head
        .lines()
        .find_map(|l| l.strip_prefix("content-length:"))
        .expect("a Content-Length")
        .trim()
        .parse()
        .unwrap();

    let deleted = app
        .client
        .delete(app.url(&format!("/v1/analyses/{id}")))
        .send()
        .await
        .unwrap();
    assert_eq!(deleted.status(), 204);

    let ended = tokio::time::timeout(Duration::from_secs(20), async {
        loop {
            match stream.read(&mut buf).await {
                Ok(0) | Err(_) => break,
                Ok(n) => received.extend_from_slice(&buf[..n]),
            }
        }
    })
    .await;
    assert!(ended.is_ok(), "the connection stayed open");
    let body = received.len() - head_end;
    assert!(
        body < length,
        "the whole body ({body} of {length} bytes) was sent after its result was deleted"
    );
}

/// The onsets listing is streamed as the other forms are: never read whole.
#[tokio::test]
async fn a_large_onsets_listing_is_streamed_in_chunks() {
    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 10 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    // about 10 MB of onsets, as a sweep with many long onset records would store
    let record = json!({ "aero_model": "wagner", "mode": "F1", "coupled_with": "F1-T1" });
    let onsets = serde_json::to_string(&vec![record; 150_000]).unwrap();
    let pool = connect(&app.database).await;
    sqlx::query("UPDATE results SET onsets_json = $1, onsets_json_sha256 = $2")
        .bind(&onsets)
        .bind(rotorflutter::service::digest::sha256_hex(onsets.as_bytes()))
        .execute(&pool)
        .await
        .unwrap();
    pool.close().await;
    let whole = app
        .get(&format!("/v1/analyses/{id}/onsets"))
        .await
        .text()
        .await
        .unwrap();
    assert_eq!(whole, onsets);
    assert_truncated_when_deleted(&app, &id, "onsets").await;
}

/// Every chunk of a stored result is bounded by construction: at most the chunks' budget,
/// whatever the form's length, and in bytes on both engines (a chunk counted in characters
/// would be up to four times its size in multi-byte text). Read with a budget of one 64 KiB
/// unit, a 2 MB form of one- to four-byte characters arrives in chunks of at most 64 KiB,
/// which together are the stored bytes.
#[tokio::test]
async fn every_chunk_of_a_stored_result_is_at_most_the_chunks_budget() {
    use futures_util::TryStreamExt;
    use rotorflutter::service::queue::ResultForm;
    use rotorflutter::service::result_stream::{self, Budget, Payload};

    let app = spawn_app_with(Arc::new(FakeEngine), |c| c.workers = 1);
    let id = app
        .submit(&json!({ "analysis": "fake", "points": 10, "pad": 200_000 }))
        .await["id"]
        .as_str()
        .unwrap()
        .to_string();
    let done = app.wait_terminal(&id, Duration::from_secs(30)).await;
    assert_eq!(done["status"], "succeeded", "{done}");
    let pool = connect(&app.database).await;
    let row = sqlx::query("SELECT input_hash, output_json, output_svg FROM results")
        .fetch_one(&pool)
        .await
        .unwrap();
    let hash: String = row.try_get("input_hash").unwrap();
    let budget_bytes = 64 << 10;
    for (form, column) in [
        (ResultForm::Json, "output_json"),
        (ResultForm::Svg, "output_svg"),
    ] {
        let stored: String = row.try_get(column).unwrap();
        assert!(
            stored.len() > 16 * budget_bytes,
            "{column}: {}",
            stored.len()
        );
        let Some(Some(Payload::Streamed(chunks))) =
            result_stream::open(&pool, &Budget::new(budget_bytes), &hash, form)
                .await
                .unwrap()
        else {
            panic!("{column}: a result with a checksum is streamed");
        };
        // each chunk is dropped before the next is read: it holds the whole budget until then
        let mut stream = std::pin::pin!(chunks.into_stream());
        let (mut received, mut largest) = (Vec::new(), 0);
        while let Some(part) = stream.try_next().await.unwrap() {
            largest = largest.max(part.len());
            received.extend_from_slice(&part);
        }
        assert!(
            largest <= budget_bytes,
            "{column}: a chunk of {largest} bytes under a budget of {budget_bytes}"
        );
        assert_eq!(received, stored.as_bytes(), "{column}");
    }
}
