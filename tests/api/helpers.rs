//! `spawn_app()`: the real server on port 0 with its own temporary database, on its own runtime
//! thread (as in a process of its own), and a reqwest client for it.
//!
//! The backend: with `ROTORFLUTTER_TEST_DATABASE_URL` set (a PostgreSQL URL whose user may
//! create databases; `.ci/run` sets it to a throwaway cluster), every test gets a fresh
//! PostgreSQL database of its own ([`test_database`]); without it, a SQLite file in its
//! temporary directory, so that a plain `cargo test` needs nothing installed.

use std::net::SocketAddr;
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use rotorflutter::service::Server;
use rotorflutter::service::config::{Config, Database};
use rotorflutter::service::db;
use rotorflutter::service::engine::Engine;
use serde_json::Value;
use tokio::sync::oneshot;

pub struct TestApp {
    pub address: String,
    pub client: reqwest::Client,
    /// The server's database, for a test that reaches under the API (locks a table).
    pub database: Database,
    stop: Option<oneshot::Sender<()>>,
    thread: Option<JoinHandle<()>>,
    _dir: tempfile::TempDir,
}

/// The server with the given engine; `tweak` adjusts the configuration (workers, capacity).
pub fn spawn_app_with(engine: Arc<dyn Engine>, tweak: impl FnOnce(&mut Config)) -> TestApp {
    let dir = tempfile::tempdir().expect("temp dir");
    let database = test_database(dir.path().join("nested").join("test.db"));
    let mut config = Config::new(SocketAddr::from(([127, 0, 0, 1], 0)), database.clone());
    config.poll_interval = Duration::from_millis(200);
    config.progress_interval = Duration::from_millis(50);
    tweak(&mut config);
    let (addr_tx, addr_rx) = std::sync::mpsc::channel();
    let (stop_tx, stop_rx) = oneshot::channel::<()>();
    let thread = std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .build()
            .expect("runtime");
        runtime.block_on(async move {
            let server = Server::start(config, engine).await.expect("server starts");
            addr_tx
                .send(server.local_addr().expect("address"))
                .expect("send address");
            server
                .run_until(async move {
                    let _ = stop_rx.await;
                })
                .await
                .expect("server stops cleanly");
        });
    });
    let addr = addr_rx
        .recv_timeout(Duration::from_secs(20))
        .expect("server started");
    TestApp {
        address: format!("http://{addr}"),
        client: reqwest::Client::builder()
            .timeout(Duration::from_secs(60))
            // below the server's idle keep-alive close (its header timeout, 10 s), so that a pooled
            // connection is never reused at the moment the server closes it
            .pool_idle_timeout(Duration::from_secs(3))
            .build()
            .expect("client"),
        database,
        stop: Some(stop_tx),
        thread: Some(thread),
        _dir: dir,
    }
}

impl TestApp {
    pub fn url(&self, path: &str) -> String {
        format!("{}{path}", self.address)
    }

    pub async fn post_json(&self, path: &str, body: &Value) -> reqwest::Response {
        self.client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .expect("request sent")
    }

    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.client
            .get(self.url(path))
            .send()
            .await
            .expect("request sent")
    }

    /// Submits an analysis; asserts 202 and a Location; answers the analysis.
    pub async fn submit(&self, document: &Value) -> Value {
        let response = self.post_json("/v1/analyses", document).await;
        assert_eq!(response.status(), 202, "submission accepted");
        let location = response
            .headers()
            .get("location")
            .expect("Location header")
            .to_str()
            .expect("ascii")
            .to_string();
        let body: Value = response.json().await.expect("json");
        assert_eq!(
            location,
            format!("/v1/analyses/{}", body["id"].as_str().expect("id"))
        );
        body
    }

    /// Long-polls until the analysis is terminal (or `limit` passes).
    pub async fn wait_terminal(&self, id: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let body: Value = self
                .get(&format!("/v1/analyses/{id}?wait=5"))
                .await
                .json()
                .await
                .expect("json");
            let status = body["status"].as_str().unwrap_or("").to_string();
            if matches!(status.as_str(), "succeeded" | "failed" | "cancelled") {
                return body;
            }
            assert!(start.elapsed() < limit, "analysis {id} still {status}");
        }
    }

    /// Polls until the analysis has the given status.
    pub async fn wait_status(&self, id: &str, status: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let body: Value = self
                .get(&format!("/v1/analyses/{id}"))
                .await
                .json()
                .await
                .expect("json");
            if body["status"] == status {
                return body;
            }
            assert!(
                start.elapsed() < limit,
                "analysis {id} is {} not {status}",
                body["status"]
            );
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    }
}

impl Drop for TestApp {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// Asserts a problem+json response with `status` and answers its body.
pub async fn expect_problem(response: reqwest::Response, status: u16) -> Value {
    assert_eq!(response.status(), status);
    let content_type = response
        .headers()
        .get("content-type")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("")
        .to_string();
    assert_eq!(content_type, "application/problem+json");
    let body: Value = response.json().await.expect("problem body is json");
    assert_eq!(body["status"], status);
    assert!(
        body["type"]
            .as_str()
            .is_some_and(|t| t.starts_with("urn:rotorflutter:problem:"))
    );
    assert!(body["title"].is_string() && body["detail"].is_string());
    body
}

/// Milliseconds since the epoch of an RFC 3339 timestamp written by the service
/// (`YYYY-MM-DDTHH:MM:SS.mmmZ`).
pub fn epoch_ms(ts: &Value) -> i64 {
    let s = ts.as_str().expect("timestamp string");
    let n = |a: usize, b: usize| s[a..b].parse::<i64>().expect("digits");
    let (y, m, d) = (n(0, 4), n(5, 7), n(8, 10));
    // days from civil (H. Hinnant)
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    days * 86_400_000 + n(11, 13) * 3_600_000 + n(14, 16) * 60_000 + n(17, 19) * 1000 + n(20, 23)
}

/// The server with the numerical core and the default configuration.
pub fn spawn_app() -> TestApp {
    spawn_app_configured(|_| {})
}

/// The server with the numerical core; `tweak` adjusts the configuration.
pub fn spawn_app_configured(tweak: impl FnOnce(&mut Config)) -> TestApp {
    spawn_app_with(
        Arc::new(rotorflutter::service::core_engine::CoreEngine),
        tweak,
    )
}

/// The PostgreSQL server the tests run on, if any (`ROTORFLUTTER_TEST_DATABASE_URL`).
pub fn postgres_url() -> Option<String> {
    std::env::var("ROTORFLUTTER_TEST_DATABASE_URL")
        .ok()
        .filter(|url| !url.is_empty())
}

/// A test's database: a new, empty PostgreSQL database on the server of
/// [`postgres_url`] when there is one, else the SQLite file `sqlite_path`.
pub fn test_database(sqlite_path: std::path::PathBuf) -> Database {
    match postgres_url() {
        Some(url) => Database::Postgres(create_postgres_database(&url)),
        None => Database::Sqlite(sqlite_path),
    }
}

/// Creates a database with a fresh name on the server at `admin_url` and answers its URL.
/// On a thread of its own, so that it works inside and outside an async runtime.
pub fn create_postgres_database(admin_url: &str) -> String {
    let name = format!("rf_test_{}", uuid::Uuid::new_v4().simple());
    let (scheme, rest) = admin_url.split_once("://").expect("a postgres:// URL");
    let (authority, query) = match rest.find('/') {
        Some(slash) => {
            let (authority, path) = rest.split_at(slash);
            (authority, path.split_once('?').map(|(_, q)| q))
        }
        None => (rest, None),
    };
    let url = match query {
        Some(q) => format!("{scheme}://{authority}/{name}?{q}"),
        None => format!("{scheme}://{authority}/{name}"),
    };
    let admin = admin_url.to_string();
    std::thread::spawn(move || {
        use sqlx::{Connection, Executor};
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime");
        runtime.block_on(async {
            let mut conn = sqlx::postgres::PgConnection::connect(&admin)
                .await
                .expect("the test PostgreSQL server answers");
            let create = format!("CREATE DATABASE {name}");
            conn.execute(sqlx::AssertSqlSafe(create))
                .await
                .expect("create the test database");
            conn.close().await.expect("close");
        });
    })
    .join()
    .expect("database creation thread");
    url
}

/// A pool on a test's database (migrated, as the service would open it).
pub async fn connect(database: &Database) -> db::Pool {
    db::open_database(database).await.expect("database opens")
}

/// The `--database` argument of the compiled binary for `database` (a path, or the URL).
pub fn database_arg(database: &Database) -> std::path::PathBuf {
    match database {
        Database::Sqlite(path) => path.clone(),
        Database::Postgres(url) => std::path::PathBuf::from(url),
    }
}

/// For a test that only applies to SQLite (it damages, deletes, fills or locks the database
/// file): true, after saying so on stderr, when the suite runs on PostgreSQL; the SQLite pass
/// of `.ci/run` runs it.
pub fn sqlite_only(why: &str) -> bool {
    let on_postgres = postgres_url().is_some();
    if on_postgres {
        eprintln!("skipped on PostgreSQL (SQLite only: {why}); the SQLite pass runs it");
    }
    on_postgres
}

/// For a test that only applies to PostgreSQL: true, after saying so on stderr, when the suite
/// runs on SQLite; the PostgreSQL pass of `.ci/run` runs it.
pub fn postgres_only(why: &str) -> bool {
    let on_sqlite = postgres_url().is_none();
    if on_sqlite {
        eprintln!("skipped on SQLite (PostgreSQL only: {why}); the PostgreSQL pass runs it");
    }
    on_sqlite
}
