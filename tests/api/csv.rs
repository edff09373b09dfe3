//! CSV results: header and rows as the output contract writes them, by `Accept` and by
//! `.csv` path, compressed on request; stored, not recomputed.

use std::time::Duration;

use rotorflutter::analysis::{AnalysisDocument, with_silent_control};

use crate::docs;
use crate::helpers::{expect_problem, spawn_app};

#[tokio::test]
async fn csv_by_accept_and_by_path_has_the_header_and_every_row() {
    let app = spawn_app();
    let document = docs::quick();
    let id = app.submit(&document).await["id"]
        .as_str()
        .unwrap()
        .to_string();
    app.wait_terminal(&id, Duration::from_secs(30)).await;

    let parsed = AnalysisDocument::from_value(document).unwrap();
    let expected = with_silent_control(|c| parsed.run(c)).unwrap().to_csv();
    let header = expected.lines().next().unwrap();
    assert!(header.starts_with("curve,reduced_frequency,"), "{header}");

    let by_accept = app
        .client
        .get(app.url(&format!("/v1/analyses/{id}/results")))
        .header("accept", "text/csv")
        .send()
        .await
        .unwrap();
    assert_eq!(by_accept.status(), 200);
    assert!(
        by_accept.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("text/csv")
    );
    assert_eq!(by_accept.headers()["vary"], "accept");
    let text = by_accept.text().await.unwrap();
    assert_eq!(text, expected);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header));
    let columns = header.split(',').count();
    let rows: Vec<&str> = lines.collect();
    // one row per curve and frequency (100 frequencies, at least the two requested models)
    assert_eq!(rows.len(), expected.lines().count() - 1);
    assert!(
        rows.len() >= 200 && rows.len().is_multiple_of(100),
        "{} rows",
        rows.len()
    );
    assert!(rows.iter().all(|r| r.split(',').count() == columns));

    let by_path = app.get(&format!("/v1/analyses/{id}/results.csv")).await;
    assert_eq!(by_path.status(), 200);
    assert!(
        by_path.headers()["content-disposition"]
            .to_str()
            .unwrap()
            .contains(".csv")
    );
    assert_eq!(by_path.text().await.unwrap(), expected);

    // neither JSON nor CSV acceptable
    let response = app
        .client
        .get(app.url(&format!("/v1/analyses/{id}/results")))
        .header("accept", "image/png")
        .send()
        .await
        .unwrap();
    expect_problem(response, 406).await;
    // every route answers only what Accept admits (crate::service::negotiate)
    let accepting = |path: String, accept: &'static str| {
        app.client
            .get(app.url(&path))
            .header("accept", accept)
            .send()
    };
    for (path, accept, status) in [
        (
            format!("/v1/analyses/{id}/results.csv"),
            "application/json",
            406,
        ),
        (
            format!("/v1/analyses/{id}/plot.svg"),
            "application/xml, text/html",
            406,
        ),
        (
            format!("/v1/analyses/{id}/plot.svg"),
            "image/*;q=0, */*",
            406,
        ),
        (format!("/v1/analyses/{id}/plot.svg"), "image/svg+xml", 200),
        ("/v1/analyses".to_string(), "*/*;q=0", 406),
        ("/v1/analyses".to_string(), "application/json", 200),
        (
            format!("/v1/analyses/{id}"),
            "text/*, application/*;q=0.1",
            200,
        ),
    ] {
        let response = accepting(path.clone(), accept).await.unwrap();
        if status == 406 {
            let problem = expect_problem(response, 406).await;
            assert!(
                problem["detail"].as_str().unwrap().contains("Accept"),
                "{path}: {problem}"
            );
        } else {
            assert_eq!(response.status(), status, "{path} with {accept}");
        }
    }
    // /results chooses as the 406 layer reads Accept: JSON refused, the rest admitted, is CSV
    for (accept, media) in [
        ("application/json;q=0, */*", "text/csv"),
        ("text/csv, application/json", "text/csv"),
        ("*/*", "application/json"),
    ] {
        let response = accepting(format!("/v1/analyses/{id}/results"), accept)
            .await
            .unwrap();
        assert_eq!(response.status(), 200, "{accept}");
        assert!(
            response.headers()["content-type"]
                .to_str()
                .unwrap()
                .starts_with(media),
            "{accept}: {:?}",
            response.headers()["content-type"]
        );
    }

    // compression on request
    let gzipped = app
        .client
        .get(app.url(&format!("/v1/analyses/{id}/results.csv")))
        .header("accept-encoding", "gzip")
        .send()
        .await
        .unwrap();
    assert_eq!(gzipped.headers()["content-encoding"], "gzip");
    let compressed = gzipped.bytes().await.unwrap();
    assert!(compressed.len() < expected.len() / 2);
}

#[tokio::test]
async fn results_before_success_are_a_conflict() {
    let app = spawn_app_one_worker();
    let first = app.submit(&docs::long(4, 1)).await;
    let second = app.submit(&docs::long(4, 2)).await;
    let id = second["id"].as_str().unwrap();
    let body = expect_problem(
        app.get(&format!("/v1/analyses/{id}/results.csv")).await,
        409,
    )
    .await;
    assert!(
        body["detail"].as_str().unwrap().contains("queued"),
        "{body}"
    );
    for a in [&first, &second] {
        app.client
            .delete(app.url(&format!("/v1/analyses/{}", a["id"].as_str().unwrap())))
            .send()
            .await
            .unwrap();
    }
}

fn spawn_app_one_worker() -> crate::helpers::TestApp {
    crate::helpers::spawn_app_configured(|c| c.workers = 1)
}
