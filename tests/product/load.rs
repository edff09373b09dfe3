//! Load and fault tests of the compiled binary over 127.0.0.1.
//!
//! N concurrent clients (`ROTORFLUTTER_LOAD_SUBMISSIONS`, 40 by default, 200 in the full
//! configuration of docs/OPERATIONS.md) each submit one small distinct analysis (a pitch step of its own
//! size) with an `Idempotency-Key`, retry a `503` after its `Retry-After`, and poll the status
//! endpoint until the analysis is terminal. The queue capacity is a quarter of N, so a burst is
//! partly refused and retried. The report gives accepted, 503-rejected, completed, lost (accepted
//! but not succeeded: must be 0), the status-endpoint latency percentiles and the server's peak
//! resident memory (`VmHWM`).
//!
//! The fault test runs the same load, SIGKILLs the server half-way through the submissions,
//! restarts it on the same database and checks that every accepted submission succeeds and that
//! the database holds exactly one analysis per client (the retries of a submission whose `202`
//! was lost in the crash are answered from its Idempotency-Key).
//!
//! `ROTORFLUTTER_LOAD_SUBMISSIONS=200 cargo test --test product load -- --test-threads 1` prints the
//! full reports.

use std::io::Write;
use std::path::Path;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::spawn::{self, Binary};
use tokio::sync::watch;

/// The whole run of one test, submissions and polling, must end within this.
const DEADLINE: Duration = Duration::from_secs(300);
/// Submission attempts per client (503s and connection errors while the server restarts).
const MAX_ATTEMPTS: u32 = 200;
/// Pause between two status polls of one client.
const POLL_PAUSE: Duration = Duration::from_millis(100);

/// The two tests share two cores: one at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn submissions() -> usize {
    std::env::var("ROTORFLUTTER_LOAD_SUBMISSIONS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(40)
        .clamp(1, 1000)
}

/// A `rotorflutter serve` process on port 0 with `workers` and a queue of `capacity`, logging
/// only the service's own lines (the load would otherwise be mostly log writing).
fn start(database: &Path, workers: u8, capacity: usize) -> Binary {
    let mut command = spawn::command(
        database,
        &[
            "--workers",
            &workers.to_string(),
            "--queue-capacity",
            &capacity.to_string(),
        ],
        None,
    );
    command.env("RUST_LOG", "warn,rotorflutter::service=info,tower_http=off");
    Binary::spawn(command)
}

/// The analysis of client `i`: a wing-section pitch step (about 10 ms of work), distinct by its
/// step size so that no two share a result.
fn document(i: usize) -> Value {
    json!({
        "analysis": "pitch_step",
        "section": { "semichord_m": 0.05, "elastic_axis_a_h": -0.5 },
        "rotor_strip": { "blade_count": 2, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 62.83 },
        "aero_model": "wagner_inflow",
        "pitch_step_deg": 1.0 + 0.01 * i as f64,
        "duration_s": 5.0
    })
}

/// What one client saw.
#[derive(Debug, Default)]
struct ClientReport {
    id: Option<String>,
    rejected_503: u32,
    transport_errors: u32,
    final_status: Option<String>,
    status_latencies: Vec<Duration>,
}

/// One client: submit (retrying 503s after `Retry-After` and connection errors while the server
/// is down), then poll the status until terminal; everything bounded by `deadline`.
async fn client(
    http: reqwest::Client,
    address: watch::Receiver<String>,
    i: usize,
    accepted: Arc<AtomicUsize>,
    deadline: Instant,
) -> ClientReport {
    let mut report = ClientReport::default();
    let body = document(i);
    for _ in 0..MAX_ATTEMPTS {
        if Instant::now() > deadline {
            return report;
        }
        let base = address.borrow().clone();
        let sent = http
            .post(format!("{base}/v1/analyses"))
            .header("idempotency-key", format!("load-{i}"))
            .json(&body)
            .send()
            .await;
        let response = match sent {
            Ok(r) => r,
            Err(_) => {
                report.transport_errors += 1;
                tokio::time::sleep(Duration::from_millis(100)).await;
                continue;
            }
        };
        match response.status().as_u16() {
            202 => {
                if let Ok(v) = response.json::<Value>().await {
                    report.id = v["id"].as_str().map(str::to_string);
                }
                accepted.fetch_add(1, Ordering::SeqCst);
                break;
            }
            503 => {
                report.rejected_503 += 1;
                let retry_after = response
                    .headers()
                    .get("retry-after")
                    .and_then(|v| v.to_str().ok())
                    .and_then(|v| v.parse::<u64>().ok())
                    .expect("a 503 carries Retry-After in seconds");
                tokio::time::sleep(Duration::from_secs(retry_after.min(10))).await;
            }
            status => {
                let text = response.text().await.unwrap_or_default();
                panic!("client {i}: submission answered {status}: {text}");
            }
        }
    }
    let Some(id) = report.id.clone() else {
        return report;
    };
    while Instant::now() < deadline {
        let base = address.borrow().clone();
        let started = Instant::now();
        let sent = http.get(format!("{base}/v1/analyses/{id}")).send().await;
        let polled = match sent {
            Ok(r) if r.status() == 200 => r.json::<Value>().await.ok(),
            // an accepted analysis that the server does not know: lost
            Ok(r) if r.status() == 404 => {
                report.final_status = Some("missing".to_string());
                return report;
            }
            Ok(r) => panic!("client {i}: status of {id} answered {}", r.status()),
            Err(_) => None,
        };
        match polled {
            Some(v) => {
                report.status_latencies.push(started.elapsed());
                let status = v["status"].as_str().unwrap_or("").to_string();
                if matches!(status.as_str(), "succeeded" | "failed" | "cancelled") {
                    report.final_status = Some(status);
                    return report;
                }
            }
            None => report.transport_errors += 1,
        }
        tokio::time::sleep(POLL_PAUSE).await;
    }
    report
}

/// The totals of a run.
struct Totals {
    submissions: usize,
    accepted: usize,
    rejected_503: u32,
    completed: usize,
    lost: usize,
    transport_errors: u32,
    latencies: Vec<Duration>,
}

impl Totals {
    fn of(reports: &[ClientReport]) -> Self {
        let mut latencies: Vec<Duration> = reports
            .iter()
            .flat_map(|r| r.status_latencies.iter().copied())
            .collect();
        latencies.sort();
        let accepted = reports.iter().filter(|r| r.id.is_some()).count();
        let completed = reports
            .iter()
            .filter(|r| r.final_status.as_deref() == Some("succeeded"))
            .count();
        Self {
            submissions: reports.len(),
            accepted,
            rejected_503: reports.iter().map(|r| r.rejected_503).sum(),
            completed,
            lost: accepted - completed,
            transport_errors: reports.iter().map(|r| r.transport_errors).sum(),
            latencies,
        }
    }

    fn percentile_ms(&self, q: f64) -> f64 {
        if self.latencies.is_empty() {
            return f64::NAN;
        }
        let rank = (q * self.latencies.len() as f64).ceil() as usize;
        let index = rank.clamp(1, self.latencies.len()) - 1;
        self.latencies[index].as_secs_f64() * 1e3
    }

    /// Prints the report past the test harness's capture, so that `cargo test` shows it.
    fn print(&self, title: &str, wall: Duration, peak_rss_kib: &[u64], extra: &str) {
        let rss: Vec<String> = peak_rss_kib
            .iter()
            .map(|k| format!("{:.1} MiB", *k as f64 / 1024.0))
            .collect();
        let text = format!(
            "\n{title}: {} submissions in {:.1} s\n  accepted {}, 503-rejected {} (retried after \
             Retry-After), completed {}, lost {}, transport errors {}{extra}\n  status endpoint: \
             {} polls, p50 {:.2} ms, p95 {:.2} ms, p99 {:.2} ms\n  server peak RSS (VmHWM): {}\n",
            self.submissions,
            wall.as_secs_f64(),
            self.accepted,
            self.rejected_503,
            self.completed,
            self.lost,
            self.transport_errors,
            self.latencies.len(),
            self.percentile_ms(0.50),
            self.percentile_ms(0.95),
            self.percentile_ms(0.99),
            rss.join(" then "),
        );
        let _ = std::io::stderr().lock().write_all(text.as_bytes());
    }
}

/// Rows of the analyses table by status, straight from the database file.
async fn statuses(database: &Path) -> Vec<(String, i64)> {
    let options = sqlx::sqlite::SqliteConnectOptions::new().filename(database);
    let pool = sqlx::SqlitePool::connect_with(options)
        .await
        .expect("database opens");
    let rows: Vec<(String, i64)> =
        sqlx::query_as("SELECT status, COUNT(*) FROM analyses GROUP BY status ORDER BY status")
            .fetch_all(&pool)
            .await
            .expect("counts");
    pool.close().await;
    rows
}

fn count(rows: &[(String, i64)], status: &str) -> i64 {
    rows.iter()
        .find(|(s, _)| s == status)
        .map_or(0, |(_, n)| *n)
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("runtime")
}

fn spawn_clients(
    n: usize,
    address: &watch::Receiver<String>,
    accepted: &Arc<AtomicUsize>,
    deadline: Instant,
) -> Vec<tokio::task::JoinHandle<ClientReport>> {
    let http = reqwest::Client::builder()
        .timeout(Duration::from_secs(30))
        .pool_max_idle_per_host(n)
        // below the server's idle keep-alive close (its header timeout, 10 s), so that a pooled
        // connection is never reused at the moment the server closes it
        .pool_idle_timeout(Duration::from_secs(3))
        .build()
        .expect("client");
    (0..n)
        .map(|i| {
            tokio::spawn(client(
                http.clone(),
                address.clone(),
                i,
                Arc::clone(accepted),
                deadline,
            ))
        })
        .collect()
}

async fn join_all(tasks: Vec<tokio::task::JoinHandle<ClientReport>>) -> Vec<ClientReport> {
    let mut reports = Vec::with_capacity(tasks.len());
    for task in tasks {
        reports.push(task.await.expect("a client panicked"));
    }
    reports
}

#[test]
fn concurrent_submissions_and_polling_lose_nothing() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let n = submissions();
    let dir = tempfile::tempdir().expect("temp dir");
    let database = dir.path().join("load.db");
    let server = start(&database, 2, (n / 4).max(1));
    let started = Instant::now();
    let (reports, rss) = runtime().block_on(async {
        let (_tx, address) = watch::channel(server.address.clone());
        let accepted = Arc::new(AtomicUsize::new(0));
        let tasks = spawn_clients(n, &address, &accepted, started + DEADLINE);
        let reports = join_all(tasks).await;
        (reports, server.peak_rss_kib())
    });
    let wall = started.elapsed();
    server.stop();
    let totals = Totals::of(&reports);
    totals.print("load test", wall, &[rss], "");
    assert_eq!(
        totals.accepted, n,
        "every submission is accepted in the end"
    );
    assert_eq!(totals.lost, 0, "accepted but not succeeded");
    assert_eq!(totals.completed, n);
    assert_eq!(totals.transport_errors, 0);
    let rows = runtime().block_on(statuses(&database));
    assert_eq!(rows, vec![("succeeded".to_string(), n as i64)]);
}

#[test]
fn sigkill_under_load_and_a_restart_lose_nothing() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let n = submissions();
    let dir = tempfile::tempdir().expect("temp dir");
    let database = dir.path().join("fault.db");
    let capacity = (n / 4).max(1);
    // one worker, so that a backlog is queued when the kill comes
    let mut first = start(&database, 1, capacity);
    let started = Instant::now();
    let rt = runtime();
    let (reports, left, rss) = rt.block_on(async {
        let (tx, address) = watch::channel(first.address.clone());
        let accepted = Arc::new(AtomicUsize::new(0));
        let tasks = spawn_clients(n, &address, &accepted, started + DEADLINE);
        let half = (n / 2).max(1);
        while accepted.load(Ordering::SeqCst) < half {
            assert!(started.elapsed() < DEADLINE, "never got {half} accepted");
            tokio::time::sleep(Duration::from_millis(2)).await;
        }
        let rss_first = first.peak_rss_kib();
        first.sigkill();
        let left = statuses(&database).await;
        let second = start(&database, 2, capacity);
        tx.send_replace(second.address.clone());
        let reports = join_all(tasks).await;
        let rss_second = second.peak_rss_kib();
        (reports, left, (second, [rss_first, rss_second]))
    });
    let wall = started.elapsed();
    let (second, rss) = rss;
    second.stop();
    let totals = Totals::of(&reports);
    let unfinished = count(&left, "queued") + count(&left, "running");
    totals.print(
        "fault test (SIGKILL, restart)",
        wall,
        &rss,
        &format!(
            "\n  at the kill: {} analyses in the database, {unfinished} of them queued or running",
            left.iter().map(|(_, c)| c).sum::<i64>()
        ),
    );
    assert!(
        unfinished > 0,
        "the kill came with nothing queued or running: {left:?}"
    );
    assert_eq!(
        totals.accepted, n,
        "every submission is accepted in the end"
    );
    assert_eq!(totals.lost, 0, "accepted but not succeeded");
    assert_eq!(totals.completed, n);
    // one analysis per client: retries after the crash were answered from their keys
    let rows = rt.block_on(statuses(&database));
    assert_eq!(rows, vec![("succeeded".to_string(), n as i64)]);
}
