//! A large stored result is sent from the database in chunks (src/service/result_stream.rs):
//! its JSON, CSV and SVG arrive byte for byte as stored, with the headers a whole body had.

use std::sync::Arc;
use std::time::Duration;

use serde_json::json;
use sqlx::Row;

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
