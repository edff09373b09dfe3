//! The one helper that runs the compiled binary for the tests (tests/api and tests/product/load.rs):
//! `rotorflutter serve` on port 0, its address read from its JSON log, killed when dropped.
//!
//! `ROTORFLUTTER_TEST_BIN` names another build to run the same tests against (an older main, a
//! release build, another backend); by default the binary Cargo built for this test run.
// tests/product/load.rs includes this file too and uses only part of it
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStderr, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// The binary under test: `ROTORFLUTTER_TEST_BIN` if set, else Cargo's build of this tree.
pub fn bin() -> PathBuf {
    std::env::var_os("ROTORFLUTTER_TEST_BIN")
        .filter(|p| !p.is_empty())
        .map_or_else(
            || PathBuf::from(env!("CARGO_BIN_EXE_rotorflutter")),
            PathBuf::from,
        )
}

/// Reads the JSON log on `stderr` until the "serving" line and returns `http://ADDR`; the rest
/// of the log is drained on a thread so that the pipe never fills (or closes) under the server
/// (and echoed to the test's stderr when `ROTORFLUTTER_TEST_LOG` is set, for debugging).
pub fn serving_address(stderr: ChildStderr) -> String {
    let echo = std::env::var_os("ROTORFLUTTER_TEST_LOG").is_some();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut sent = false;
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if echo {
                eprintln!("server: {line}");
            }
            if !sent
                && let Ok(entry) = serde_json::from_str::<Value>(&line)
                && entry["fields"]["message"] == "serving"
                && let Some(addr) = entry["fields"]["addr"].as_str()
            {
                let _ = tx.send(addr.to_string());
                sent = true;
            }
        }
    });
    let addr = rx
        .recv_timeout(Duration::from_secs(30))
        .expect("the service reports its address");
    format!("http://{addr}")
}

/// The `serve` command for `database` with `args` (JSON log at info, no auth token from the
/// environment); with `open_files`, under `ulimit -n` (the shell sets the limit, then `exec`s
/// the binary in its place). Callers may add or override environment variables.
pub fn command(database: &Path, args: &[&str], open_files: Option<u32>) -> Command {
    let mut command = match open_files {
        Some(n) => {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!("ulimit -n {n} && exec \"$0\" \"$@\""))
                .arg(bin());
            c
        }
        None => Command::new(bin()),
    };
    command
        .args(["serve", "--bind", "127.0.0.1:0", "--database"])
        .arg(database)
        .args(args)
        .env("ROTORFLUTTER_LOG", "json")
        .env("RUST_LOG", "info")
        .env_remove("ROTORFLUTTER_AUTH_TOKEN")
        .env_remove("ROTORFLUTTER_AUTH_TOKEN_FILE")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    command
}

/// A running `rotorflutter serve`.
pub struct Binary {
    pub child: Child,
    pub address: String,
    pub client: reqwest::Client,
}

impl Binary {
    pub fn start(database: &Path, args: &[&str], open_files: Option<u32>) -> Self {
        Self::spawn(command(database, args, open_files))
    }

    /// Starts `command` (from [`command`], perhaps with more environment) and waits for its
    /// address.
    pub fn spawn(mut command: Command) -> Self {
        let mut child = command.spawn().expect("the binary starts");
        let address = serving_address(child.stderr.take().expect("stderr"));
        Self::attach(child, address)
    }

    /// A process whose address the caller read itself.
    pub fn attach(child: Child, address: String) -> Self {
        Self {
            child,
            address,
            client: reqwest::Client::builder()
                .timeout(Duration::from_secs(60))
                // below the server's idle keep-alive close (its header timeout, 10 s), so that a pooled
                // connection is never reused at the moment the server closes it
                .pool_idle_timeout(Duration::from_secs(3))
                .build()
                .expect("client"),
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("{}{path}", self.address)
    }

    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.client.get(self.url(path)).send().await.expect("GET")
    }

    pub async fn post(&self, path: &str, body: &Value) -> reqwest::Response {
        self.client
            .post(self.url(path))
            .json(body)
            .send()
            .await
            .expect("POST")
    }

    /// POST /v1/analyses: the status and the JSON body.
    pub async fn post_analysis(&self, document: &Value) -> (u16, Value) {
        let response = self.post("/v1/analyses", document).await;
        let status = response.status().as_u16();
        (status, response.json().await.expect("json"))
    }

    /// Submits `document`, which must be accepted; answers its id.
    pub async fn submit(&self, document: &Value) -> String {
        let (status, body) = self.post_analysis(document).await;
        assert_eq!(status, 202, "{body}");
        body["id"].as_str().expect("an id").to_string()
    }

    /// GET /v1/analyses/{id}, long-polling up to `wait_s`.
    pub async fn analysis(&self, id: &str, wait_s: f64) -> Value {
        self.get(&format!("/v1/analyses/{id}?wait={wait_s}"))
            .await
            .json()
            .await
            .expect("json")
    }

    /// Polls until the analysis has `status`; answers it.
    pub async fn wait_status(&self, id: &str, status: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let a = self.analysis(id, 0.0).await;
            if a["status"] == status {
                return a;
            }
            assert!(start.elapsed() < limit, "not {status} after {limit:?}: {a}");
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    }

    /// Waits until the analysis is terminal; answers it.
    pub async fn wait_terminal(&self, id: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let a = self.analysis(id, 1.0).await;
            if matches!(
                a["status"].as_str(),
                Some("succeeded" | "failed" | "cancelled")
            ) {
                return a;
            }
            assert!(start.elapsed() < limit, "not finished after {limit:?}: {a}");
        }
    }

    /// Sends signal `name` (`TERM`, `KILL`, ...).
    pub fn signal(&self, name: &str) {
        let status = Command::new("kill")
            .arg(format!("-{name}"))
            .arg(self.child.id().to_string())
            .status()
            .expect("kill runs");
        assert!(status.success());
    }

    /// SIGKILL, and reaps the process.
    pub fn sigkill(&mut self) {
        self.child.kill().expect("SIGKILL");
        self.child.wait().expect("reaped");
    }

    /// Waits for the process to exit successfully; answers how long it took.
    pub async fn exit_within(&mut self, limit: Duration) -> Duration {
        let start = Instant::now();
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                assert!(status.success(), "exit status {status:?}");
                return start.elapsed();
            }
            assert!(
                start.elapsed() < limit,
                "still running {limit:?} after a signal"
            );
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    }

    /// SIGTERM, and waits (at most 20 s, blocking) for the exit.
    pub fn stop(mut self) {
        self.signal("TERM");
        let deadline = Instant::now() + Duration::from_secs(20);
        while self.child.try_wait().expect("wait").is_none() {
            assert!(Instant::now() < deadline, "no exit after SIGTERM");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Peak resident set size of the process so far, in KiB (`VmHWM` of `/proc/<pid>/status`).
    pub fn peak_rss_kib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id()))
            .expect("/proc/<pid>/status");
        status
            .lines()
            .find_map(|l| l.strip_prefix("VmHWM:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .expect("VmHWM in kB")
    }
}

impl Drop for Binary {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Runs `serve` expecting a refusal: exit 1 within 20 s and one `error: ` line on stderr, no
/// panic; answers the line.
pub fn refused(database: &Path, args: &[&str]) -> String {
    let mut command = command(database, args, None);
    command
        .env_remove("RUST_LOG")
        .env_remove("ROTORFLUTTER_LOG");
    refused_command(command)
}

/// [`refused`] for a prepared command.
pub fn refused_command(mut command: Command) -> String {
    let mut child = command
        .env_remove("RUST_BACKTRACE")
        .spawn()
        .expect("the binary starts");
    let deadline = Instant::now() + Duration::from_secs(20);
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the service started instead of refusing");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().expect("stderr"), &mut stderr)
        .expect("stderr is text");
    assert_eq!(status.code(), Some(1), "{status:?} {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    lines[0].to_string()
}

/// A quick analysis (the Figure 5 frequency response with `count` points) made distinct by
/// `tag`, so that identical-input reuse does not merge two of them.
pub fn small(tag: u32, count: u32) -> Value {
    serde_json::json!({
        "analysis": "frequency_response",
        "section": { "semichord_m": 0.5, "elastic_axis_a_h": -0.5 },
        "airspeed_m_s": 50.0 + f64::from(tag) * 1e-3,
        "motion": "pitch",
        "aero_models": ["wagner"],
        "frequencies": { "axis": "reduced_frequency", "from": 0.01, "to": 1.0, "count": count }
    })
}
