//! Configuration of `rotorflutter serve`: command-line flags with environment fallbacks.

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

use clap::Args;

use crate::analysis::cost::{CostLimits, MemoryLimit};

/// The flags of `rotorflutter serve`.
#[derive(Debug, Clone, Args)]
pub struct ServeArgs {
    /// Address to listen on (port 0 picks a free port).
    #[arg(long, env = "ROTORFLUTTER_BIND", default_value = "127.0.0.1:8080")]
    pub bind: SocketAddr,

    /// The database: a SQLite file (it and its parent directory are created on first start),
    /// or a PostgreSQL URL `postgres://user:password@host:port/dbname` that several instances
    /// may share.
    #[arg(
        long,
        env = "ROTORFLUTTER_DATABASE",
        default_value = "./data/rotorflutter.db"
    )]
    pub database: String,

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

    // --- slow clients, disks, integrity and retention (docs/OPERATIONS.md, "Slow clients, disks, integrity and retention") ---
    /// Open connections at most; capped at the open-file limit less a reserve.
    #[arg(long, env = "ROTORFLUTTER_MAX_CONNECTIONS", default_value_t = 1024,
          value_parser = clap::value_parser!(u32).range(1..))]
    pub max_connections: u32,

    /// Seconds a connection may take to send a request's headers, counted from its opening or
    /// the end of its previous response (so also the idle keep-alive timeout).
    #[arg(long, env = "ROTORFLUTTER_HEADER_TIMEOUT", default_value_t = 10,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub header_timeout_s: u64,

    /// Seconds a response may wait on a client that does not read it (its socket accepts no
    /// bytes): then the connection is closed and the response's memory freed.
    #[arg(long, env = "ROTORFLUTTER_WRITE_TIMEOUT", default_value_t = 30,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub write_timeout_s: u64,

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

    // --- admission, scheduling, cancellation and leases (docs/OPERATIONS.md, the section of that name) ---
    /// Refuse (422) an analysis whose estimated computing time exceeds this, in seconds.
    #[arg(long, env = "ROTORFLUTTER_MAX_ESTIMATED_S", default_value_t = 600.0,
          value_parser = positive_f64)]
    pub max_estimated_s: f64,

    /// Refuse (422) an analysis one of whose dense eigen-solves is estimated above this, in
    /// seconds: a run cannot be cancelled inside one solve.
    #[arg(long, env = "ROTORFLUTTER_MAX_SOLVE_S", default_value_t = 1.0,
          value_parser = positive_f64)]
    pub max_solve_s: f64,

    /// Refuse (422) an analysis whose stored result is estimated above this, in MiB.
    #[arg(long, env = "ROTORFLUTTER_MAX_RESULT_MIB", default_value_t = 64.0,
          value_parser = positive_f64)]
    pub max_result_mib: f64,

    /// Memory, in MiB, that the analyses running at once may hold together at their estimated
    /// peaks: each worker's run gets an equal share, and an analysis estimated above its share
    /// is refused (422).
    #[arg(long, env = "ROTORFLUTTER_MAX_MEMORY_MIB", default_value_t = 1024.0,
          value_parser = positive_f64)]
    pub max_memory_mib: f64,

    /// An analysis still running after this many seconds fails with a time-limit error.
    #[arg(long, env = "ROTORFLUTTER_TIME_LIMIT", default_value_t = 1800,
          value_parser = clap::value_parser!(u64).range(1..))]
    pub time_limit_s: u64,

    /// Analyses estimated at most this many seconds are small: with two workers, one of them
    /// runs only small analyses, so that they never wait behind big ones.
    #[arg(long, env = "ROTORFLUTTER_SMALL_ESTIMATE_S", default_value_t = 10.0,
          value_parser = positive_f64)]
    pub small_estimate_s: f64,

    /// On SIGTERM, how long running analyses and open requests get to stop, in seconds;
    /// whatever is still running then goes back to the queue and the process exits.
    #[arg(long, env = "ROTORFLUTTER_SHUTDOWN_GRACE", default_value_t = 10.0,
          value_parser = non_negative_f64)]
    pub shutdown_grace_s: f64,

    /// How long a worker's claim on an analysis holds without a heartbeat, in seconds (the
    /// heartbeat renews it every third of that).
    #[arg(long, env = "ROTORFLUTTER_LEASE_TTL", default_value_t = 30.0,
          value_parser = positive_f64)]
    pub lease_ttl_s: f64,
}

/// A validated (finite, non-negative) number of seconds; an absurdly large one is "for ever".
fn seconds(x: f64) -> Duration {
    Duration::try_from_secs_f64(x).unwrap_or(Duration::MAX)
}

fn positive_f64(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("'{text}' is not a positive number")),
    }
}

fn non_negative_f64(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("'{text}' is not a non-negative number")),
    }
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

/// Where the service keeps its tables.
#[derive(Clone, PartialEq, Eq)]
pub enum Database {
    /// An embedded SQLite file, owned by one process (a file lock enforces it).
    Sqlite(PathBuf),
    /// A PostgreSQL server (the connection URL), shared by any number of instances.
    Postgres(String),
}

impl Database {
    /// `postgres://…` or `postgresql://…` is PostgreSQL; anything else is a SQLite file path.
    pub fn parse(text: &str) -> Self {
        if text.starts_with("postgres://") || text.starts_with("postgresql://") {
            Self::Postgres(text.to_string())
        } else {
            Self::Sqlite(PathBuf::from(text))
        }
    }

    /// For logs and errors: the file, or the URL without its password.
    pub fn display(&self) -> String {
        match self {
            Self::Sqlite(path) => path.display().to_string(),
            Self::Postgres(url) => redact_password(url),
        }
    }
}

impl From<PathBuf> for Database {
    fn from(path: PathBuf) -> Self {
        Self::Sqlite(path)
    }
}

impl From<&str> for Database {
    /// As [`Database::parse`].
    fn from(text: &str) -> Self {
        Self::parse(text)
    }
}

impl std::fmt::Debug for Database {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Sqlite(path) => f.debug_tuple("Sqlite").field(path).finish(),
            Self::Postgres(_) => f.debug_tuple("Postgres").field(&self.display()).finish(),
        }
    }
}

/// `scheme://user:secret@host/…` shown as `scheme://user:***@host/…`.
fn redact_password(url: &str) -> String {
    let Some((scheme, rest)) = url.split_once("://") else {
        return url.to_string();
    };
    let authority_end = rest.find('/').unwrap_or(rest.len());
    let (authority, path) = rest.split_at(authority_end);
    match authority.rsplit_once('@') {
        Some((userinfo, host)) => match userinfo.split_once(':') {
            Some((user, _)) => format!("{scheme}://{user}:***@{host}{path}"),
            None => url.to_string(),
        },
        None => url.to_string(),
    }
}

/// The validated configuration the service runs with.
#[derive(Debug, Clone)]
pub struct Config {
    pub bind: SocketAddr,
    pub database: Database,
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
    /// Admission limits on an analysis's estimated cost (crate::analysis::cost).
    pub limits: CostLimits,
    /// `--max-memory-mib` in bytes: the estimated peaks of the runs at once, together, at most.
    pub max_memory_bytes: f64,
    /// The memory of stored results being sent or read whole, for every connection together
    /// (crate::service::result_stream::CHUNK_BUDGET_BYTES; no flag: a test sets it smaller).
    pub chunk_budget_bytes: usize,
    /// What one run's result texts may take together [bytes]; `None`: its share of
    /// `--max-memory-mib` (no flag: a test sets it smaller than a result it runs).
    pub run_text_limit_bytes: Option<usize>,
    /// Longest run of one analysis before it fails.
    pub time_limit: Duration,
    /// Estimates up to this are small (the reserved worker's threshold).
    pub small_estimate: Duration,
    /// Time given to runs and requests to stop at shutdown.
    pub shutdown_grace: Duration,
    /// A lease's validity without renewal; the heartbeat renews at a third of it.
    pub lease_ttl: Duration,
    // --- slow clients, disks, integrity and retention ---
    /// Open connections at most (the listener caps it below the open-file limit).
    pub max_connections: usize,
    /// Time for a request's headers, and the idle keep-alive timeout.
    pub header_timeout: Duration,
    /// Time a response may wait on a client that does not read it before its connection closes.
    pub write_timeout: Duration,
    /// Free space the database's file system must keep for new work to be accepted.
    pub min_free_bytes: u64,
    /// Finished analyses older than this are deleted with their results.
    pub retention: Duration,
    /// The database's content above this evicts the oldest finished analyses.
    pub quota_bytes: u64,
    /// How often retention runs (and the quota is checked) in the background.
    pub retention_interval: Duration,
}

const MIB: f64 = 1024.0 * 1024.0;

/// The most worker threads the service ever runs.
pub const MAX_WORKERS: usize = 2;

impl Config {
    /// One analysis's share of `--max-memory-mib`: the workers' runs together stay within it.
    pub fn memory_limit(&self) -> MemoryLimit {
        MemoryLimit {
            max_memory_bytes: self.max_memory_bytes,
            workers: self.workers,
        }
    }

    /// What one run's result texts may take together [bytes] (crate::service::engine::TextBudget).
    pub fn run_text_bytes(&self) -> usize {
        self.run_text_limit_bytes
            .unwrap_or(self.memory_limit().share_bytes() as usize)
    }

    /// A configuration with the defaults of `rotorflutter serve` for `database` on `bind`.
    pub fn new(bind: SocketAddr, database: Database) -> Self {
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
            limits: CostLimits {
                max_work_s: 600.0,
                max_solve_s: 1.0,
                max_output_bytes: 64.0 * MIB,
            },
            max_memory_bytes: 1024.0 * MIB,
            chunk_budget_bytes: crate::service::result_stream::CHUNK_BUDGET_BYTES,
            run_text_limit_bytes: None,
            time_limit: Duration::from_secs(1800),
            small_estimate: Duration::from_secs(10),
            shutdown_grace: Duration::from_secs(10),
            lease_ttl: Duration::from_secs(30),
            max_connections: 1024,
            header_timeout: Duration::from_secs(10),
            write_timeout: Duration::from_secs(30),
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
            limits: CostLimits {
                max_work_s: args.max_estimated_s,
                max_solve_s: args.max_solve_s,
                max_output_bytes: args.max_result_mib * MIB,
            },
            max_memory_bytes: args.max_memory_mib * MIB,
            time_limit: Duration::from_secs(args.time_limit_s),
            small_estimate: seconds(args.small_estimate_s),
            shutdown_grace: seconds(args.shutdown_grace_s),
            lease_ttl: seconds(args.lease_ttl_s),
            max_connections: usize::try_from(args.max_connections).unwrap_or(usize::MAX),
            header_timeout: Duration::from_secs(args.header_timeout_s),
            write_timeout: Duration::from_secs(args.write_timeout_s),
            min_free_bytes: args.min_free_disk_mb.saturating_mul(1 << 20),
            retention: Duration::from_secs(args.retention_s),
            quota_bytes: args.database_quota_mb.saturating_mul(1 << 20),
            // often enough that a short retention (a test's) is kept to within a second
            retention_interval: Duration::from_secs((args.retention_s / 10).clamp(1, 60)),
            ..Self::new(args.bind, Database::parse(&args.database))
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

    #[test]
    fn a_postgres_url_is_postgres_and_its_password_is_not_shown() {
        let db = Database::parse("postgres://rf:s3cret@db:5432/rotorflutter");
        assert!(matches!(db, Database::Postgres(_)));
        assert_eq!(db.display(), "postgres://rf:***@db:5432/rotorflutter");
        assert!(!format!("{db:?}").contains("s3cret"));
        assert!(matches!(
            Database::parse("postgresql://db/x"),
            Database::Postgres(_)
        ));
        assert_eq!(
            Database::parse("./data/rotorflutter.db"),
            Database::Sqlite(PathBuf::from("./data/rotorflutter.db"))
        );
    }
}
