//! Configuration of `rotorflutter serve`: command-line flags with environment fallbacks.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;

/// The flags of `rotorflutter serve`.
#[derive(Debug, Clone, Args)]
pub struct ServeArgs {
    /// Address to listen on (port 0 picks a free port).
    #[arg(long, env = "ROTORFLUTTER_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,

    /// SQLite database file; it and its parent directory are created on first start.
    #[arg(
        long,
        env = "ROTORFLUTTER_DATABASE",
        default_value = "./data/rotorflutter.db"
    )]
    pub database: PathBuf,

    /// Worker threads that run analyses: 1 or 2.
    #[arg(long, env = "ROTORFLUTTER_WORKERS", default_value_t = 2,
          value_parser = clap::value_parser!(u8).range(1..=2))]
    pub workers: u8,

    /// Unfinished (queued or running) analyses accepted before submissions get 503.
    #[arg(long, env = "ROTORFLUTTER_QUEUE_CAPACITY", default_value_t = 1000,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub queue_capacity: u32,

    /// Largest accepted request body, in bytes.
    #[arg(long, env = "ROTORFLUTTER_BODY_LIMIT", default_value_t = 1 << 20)]
    pub body_limit_bytes: usize,

    /// Longest `?wait=` a long-poll may ask for, in seconds.
    #[arg(long, env = "ROTORFLUTTER_MAX_WAIT", default_value_t = 60)]
    pub max_wait_s: u64,

    /// Time limit of every request other than a long-poll, in seconds.
    #[arg(long, env = "ROTORFLUTTER_REQUEST_TIMEOUT", default_value_t = 30)]
    pub request_timeout_s: u64,

    /// Require `Authorization: Bearer TOKEN` on every route but `/healthz` and `/readyz`.
    #[arg(
        long,
        env = "ROTORFLUTTER_AUTH_TOKEN",
        hide_env_values = true,
        conflicts_with = "auth_token_file"
    )]
    pub auth_token: Option<String>,

    /// Read the bearer token from this file (a container secret); surrounding whitespace is
    /// ignored.
    #[arg(long, env = "ROTORFLUTTER_AUTH_TOKEN_FILE")]
    pub auth_token_file: Option<PathBuf>,

    // --- slow clients, disks, integrity and retention (README, "Slow clients, disks, ...") ---
    /// Open connections at most; capped at the open-file limit less a reserve.
    #[arg(long, env = "ROTORFLUTTER_MAX_CONNECTIONS", default_value_t = 1024,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub max_connections: u32,

    /// Seconds a connection may take to send a request's headers, counted from its opening or
    /// the end of its previous response (so also the idle keep-alive timeout).
    #[arg(long, env = "ROTORFLUTTER_HEADER_TIMEOUT", default_value_t = 10,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub header_timeout_s: u64,

    /// Free space, in MiB, the database's file system must keep: below it new work is refused
    /// (507) and `/readyz` is not ready.
    #[arg(long, env = "ROTORFLUTTER_MIN_FREE_DISK_MB", default_value_t = 64)]
    pub min_free_disk_mb: u64,

    /// Seconds after it finished that an analysis and its stored results are deleted.
    #[arg(long, env = "ROTORFLUTTER_RETENTION", default_value_t = 30 * 24 * 3600,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub retention_s: u64,

    /// Size quota of the database's content, in MiB: above it the oldest finished analyses and
    /// their results are evicted; when nothing finished is left, new work gets 507.
    #[arg(long, env = "ROTORFLUTTER_DATABASE_QUOTA_MB", default_value_t = 1024,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub database_quota_mb: u64,
}

/// A bearer token; its `Debug` does not show it.
#[derive(Clone, PartialEq, Eq)]
pub struct AuthToken(String);

impl AuthToken {
    /// A token of at least one visible ASCII character and no whitespace (what a client can send
    /// in an `Authorization` header).
    pub fn new(token: &str) -> Result<Self, ConfigError> {
        let token = token.trim();
        if token.is_empty() || !token.bytes().all(|b| b.is_ascii_graphic()) {
            return Err(ConfigError::BadToken);
        }
        Ok(Self(token.to_string()))
    }

    pub fn as_bytes(&self) -> &[u8] {
        self.0.as_bytes()
    }
}

impl std::fmt::Debug for AuthToken {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("AuthToken(<redacted>)")
    }
}

/// Why the flags do not make a configuration.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read the auth token file {path}: {source}")]
    TokenFile {
        path: String,
        source: std::io::Error,
    },
    #[error("the auth token must be non-empty visible ASCII without spaces")]
    BadToken,
}

/// The validated configuration the service runs with.
#[derive(Debug, Clone)]
pub struct Config {
    pub bind: SocketAddr,
    pub database: PathBuf,
    pub workers: usize,
    pub queue_capacity: u32,
    pub body_limit_bytes: usize,
    pub max_wait: Duration,
    pub request_timeout: Duration,
    /// How often an idle worker looks at the queue table even without a wake-up (other
    /// processes may share the queue).
    pub poll_interval: Duration,
    /// How often a running analysis writes its progress to the database.
    pub progress_interval: Duration,
    /// When set, every route but `/healthz` and `/readyz` requires this bearer token.
    pub auth_token: Option<AuthToken>,
    // --- slow clients, disks, integrity and retention ---
    /// Open connections at most (the listener caps it below the open-file limit).
    pub max_connections: usize,
    /// Time for a request's headers, and the idle keep-alive timeout.
    pub header_timeout: Duration,
    /// Free space the database's file system must keep for new work to be accepted.
    pub min_free_bytes: u64,
    /// Finished analyses older than this are deleted with their results.
    pub retention: Duration,
    /// The database's content above this evicts the oldest finished analyses.
    pub quota_bytes: u64,
    /// How often retention runs (and the quota is checked) in the background.
    pub retention_interval: Duration,
}

/// The most worker threads the service ever runs.
pub const MAX_WORKERS: usize = 2;

impl Config {
    /// A configuration with the defaults of `rotorflutter serve` for `database` on `bind`.
    pub fn new(bind: SocketAddr, database: PathBuf) -> Self {
        Self {
            bind,
            database,
            workers: MAX_WORKERS,
            queue_capacity: 1000,
            body_limit_bytes: 1 << 20,
            max_wait: Duration::from_secs(60),
            request_timeout: Duration::from_secs(30),
            poll_interval: Duration::from_secs(1),
            progress_interval: Duration::from_millis(500),
            auth_token: None,
            max_connections: 1024,
            header_timeout: Duration::from_secs(10),
            min_free_bytes: 64 << 20,
            retention: Duration::from_secs(30 * 24 * 3600),
            quota_bytes: 1 << 30,
            retention_interval: Duration::from_secs(10),
        }
    }
}

impl TryFrom<ServeArgs> for Config {
    type Error = ConfigError;

    fn try_from(args: ServeArgs) -> Result<Self, ConfigError> {
        let auth_token = match (&args.auth_token, &args.auth_token_file) {
            (Some(token), _) => Some(AuthToken::new(token)?),
            (None, Some(path)) => {
                let text =
                    std::fs::read_to_string(path).map_err(|source| ConfigError::TokenFile {
                        path: path.display().to_string(),
                        source,
                    })?;
                Some(AuthToken::new(&text)?)
            }
            (None, None) => None,
        };
        Ok(Self {
            workers: usize::from(args.workers).clamp(1, MAX_WORKERS),
            queue_capacity: args.queue_capacity,
            body_limit_bytes: args.body_limit_bytes,
            max_wait: Duration::from_secs(args.max_wait_s),
            request_timeout: Duration::from_secs(args.request_timeout_s),
            auth_token,
            max_connections: usize::try_from(args.max_connections).unwrap_or(usize::MAX),
            header_timeout: Duration::from_secs(args.header_timeout_s),
            min_free_bytes: args.min_free_disk_mb.saturating_mul(1 << 20),
            retention: Duration::from_secs(args.retention_s),
            quota_bytes: args.database_quota_mb.saturating_mul(1 << 20),
            // often enough that a short retention (a test's) is kept to within a second
            retention_interval: Duration::from_secs((args.retention_s / 10).clamp(1, 60)),
            ..Self::new(args.bind, args.database)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_are_trimmed_checked_and_not_shown() {
        let token = AuthToken::new("  s3cret\n").unwrap();
        assert_eq!(token.as_bytes(), b"s3cret");
        assert!(!format!("{token:?}").contains("s3cret"));
        assert!(AuthToken::new(" \n").is_err());
        assert!(AuthToken::new("two words").is_err());
    }
}
