//! The compiled binary with extra flags, for the hardening tests (slow clients, storage,
//! integrity, retention): started on port 0, its address read from its JSON log, killed when
//! dropped.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

pub const BIN: &str = env!("CARGO_BIN_EXE_rotorflutter");

pub struct Binary {
    pub child: Child,
    pub address: String,
    pub client: reqwest::Client,
}

/// The `serve` command for `database` with `args`; with `open_files`, under `ulimit -n` (the
/// shell sets the limit, then `exec`s the binary in its place).
pub fn command(database: &Path, args: &[&str], open_files: Option<u32>) -> Command {
    let mut command = match open_files {
        Some(n) => {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!("ulimit -n {n} && exec \"$0\" \"$@\""))
                .arg(BIN);
            c
        }
        None => Command::new(BIN),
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

impl Binary {
    pub fn start(database: &Path, args: &[&str], open_files: Option<u32>) -> Self {
        let mut child = command(database, args, open_files)
            .spawn()
            .expect("the binary starts");
        let address = crate::serving::serving_address(child.stderr.take().expect("stderr"));
        Self {
            child,
            address,
            client: reqwest::Client::builder()
                .timeout(Duration::from_secs(30))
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

    /// Waits until the analysis is terminal; answers it.
    pub async fn wait_terminal(&self, id: &str, limit: Duration) -> Value {
        let start = Instant::now();
        loop {
            let body: Value = self
                .get(&format!("/v1/analyses/{id}?wait=5"))
                .await
                .json()
                .await
                .expect("json");
            if matches!(
                body["status"].as_str(),
                Some("succeeded" | "failed" | "cancelled")
            ) {
                return body;
            }
            assert!(start.elapsed() < limit, "analysis {id}: {body}");
        }
    }

    /// SIGTERM, and waits (at most 20 s) for the exit.
    pub fn stop(mut self) {
        let _ = Command::new("kill")
            .arg("-TERM")
            .arg(self.child.id().to_string())
            .status();
        let deadline = Instant::now() + Duration::from_secs(20);
        while self.child.try_wait().ok().flatten().is_none() {
            assert!(Instant::now() < deadline, "no exit after SIGTERM");
            std::thread::sleep(Duration::from_millis(20));
        }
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
    let mut child = command(database, args, None)
        .env_remove("RUST_LOG")
        .env_remove("ROTORFLUTTER_LOG")
        .spawn()
        .expect("the binary starts");
    let deadline = Instant::now() + Duration::from_secs(20);
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if Instant::now() > deadline {
            let _ = child.kill();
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
