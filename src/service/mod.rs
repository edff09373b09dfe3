//! The HTTP service: axum routes over a queue table (SQLite, or PostgreSQL shared by several
//! instances), worker threads that run the analyses.
//!
//! - [`config`]: `rotorflutter serve`'s flags and the validated [`Config`](config::Config).
//! - [`db`]: the database: SQLite (WAL, migrations from `migrations/`) or PostgreSQL
//!   (`migrations/postgres/`), shared by several instances.
//! - [`queue`]: the analyses table as a durable queue; [`store`]: blades and rotors;
//!   [`study`] and [`study_store`]: design studies and their members.
//! - [`admission`]: the way in of a document (references resolved, accepted once, its cost
//!   bounded, its queue row); [`digest`]: canonical JSON and the SHA-256 that names it.
//! - [`worker`]: at most two OS threads that claim and run analyses; [`state`]: what the
//!   handlers and workers share (the runs in progress, the wake-ups).
//! - [`engine`]: the seam to [`crate::analysis`], and [`core_engine`] its implementation.
//! - [`app`], [`routes`], [`extract`], [`problem`]: HTTP, errors as RFC 9457 problem+json;
//!   [`negotiate`]: `Accept` on every route;
//!   [`openapi`]: the contract, generated from the routes.
//! - [`auth`]: the optional bearer token.
//! - [`listen`]: the listener (header timeout, connection limit below the open-file limit).
//! - [`storage`], [`integrity`], [`retention`]: a full, failing, deleted or damaged database,
//!   result checksums, and the age and size limits of what is stored.
//! - [`shutdown`]: SIGTERM and Ctrl-C; [`time`]: timestamps as stored and as shown.
//!
//! The async runtime only serves HTTP and the database; every computation runs on a worker
//! thread (analyses) or the blocking pool (validation of a submission).

pub mod admission;
pub mod app;
pub mod auth;
pub mod config;
pub mod content_coding;
pub mod core_engine;
pub mod db;
pub mod deadline;
pub mod digest;
pub mod engine;
pub mod extract;
pub mod integrity;
pub mod listen;
pub mod migrations;
pub mod negotiate;
pub mod openapi;
pub mod operations;
pub mod problem;
pub mod query_params;
pub mod queue;
pub mod result_stream;
pub mod retention;
pub mod routes;
pub mod shutdown;
pub mod state;
pub mod storage;
pub mod store;
pub mod study;
pub mod study_store;
pub mod time;
pub mod worker;

use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use tokio::net::TcpListener;
use tokio::sync::watch;

use config::{Config, Database};
use engine::Engine;
use state::{Runs, Shared, WorkSignal};
use worker::Workers;

/// Why the service could not start or stopped with an error.
#[derive(Debug, thiserror::Error)]
pub enum ServiceError {
    #[error(transparent)]
    Db(#[from] db::DbError),
    #[error("database: {0}")]
    Sql(#[from] sqlx::Error),
    #[error("cannot listen on {addr}: {source}")]
    Bind {
        addr: SocketAddr,
        source: std::io::Error,
    },
    #[error("i/o: {0}")]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Config(#[from] config::ConfigError),
    #[error("cannot build the async runtime: {0}")]
    Runtime(std::io::Error),
    #[error(transparent)]
    Damaged(#[from] db::Damaged),
}

/// A started service: database locked, open and recovered, listener bound, workers running.
pub struct Server {
    shared: Arc<Shared>,
    listener: TcpListener,
    workers: Workers,
    /// SQLite: held for the life of the server, so that no other process serves this file
    /// meanwhile (PostgreSQL is meant to be shared: no lock).
    lock: Option<db::DatabaseLock>,
}

impl Server {
    /// Locks and opens the database, expires the leases of analyses left running by a dead
    /// process (the lock proves it dead; the ordinary claim then takes them), binds the
    /// listener and starts the workers and their heartbeat. Must run inside a multi-threaded
    /// tokio runtime.
    pub async fn start(config: Config, engine: Arc<dyn Engine>) -> Result<Self, ServiceError> {
        let lock = match &config.database {
            Database::Sqlite(path) => Some(db::lock(path)?),
            Database::Postgres(_) => None,
        };
        let pool = db::open_database(&config.database).await?;
        let storage = match &config.database {
            Database::Sqlite(path) => {
                // a damaged file is refused before anything is served from it (PostgreSQL
                // checks its own pages; a damaged one fails the reads, which answer 500)
                if let Err(damaged) = db::quick_check(&pool, path).await {
                    pool.close().await;
                    return Err(damaged.into());
                }
                storage::Storage::file(path, config.min_free_bytes)
            }
            Database::Postgres(_) => storage::Storage::server(),
        };
        // the file lock proves every other process on this SQLite file dead; on a shared
        // PostgreSQL only a lease's expiry frees it (another instance may be alive)
        if lock.is_some() {
            let orphaned = queue::expire_orphaned_leases(&pool).await?;
            if orphaned > 0 {
                tracing::warn!(
                    orphaned,
                    "analyses left running by a stopped process are claimable again"
                );
            }
        }
        let listener =
            TcpListener::bind(config.bind)
                .await
                .map_err(|source| ServiceError::Bind {
                    addr: config.bind,
                    source,
                })?;
        let workers = config.workers;
        let config_connections = config.max_connections;
        let chunk_budget_bytes = config.chunk_budget_bytes;
        let shared = Arc::new(Shared {
            config,
            pool,
            engine,
            work: WorkSignal::default(),
            runs: Runs::default(),
            events: watch::channel(0).0,
            stopping: AtomicBool::new(false),
            instance: uuid::Uuid::new_v4().simple().to_string()[..12].to_string(),
            live_workers: AtomicUsize::new(0),
            storage_degraded: AtomicBool::new(false),
            storage,
            long_polls: tokio::sync::Semaphore::new(state::long_poll_slots(
                listen::connection_cap(config_connections).0,
            )),
            chunk_budget: result_stream::Budget::new(chunk_budget_bytes),
        });
        let workers = Workers::start(Arc::clone(&shared), workers)?;
        Ok(Self {
            shared,
            listener,
            workers,
            lock,
        })
    }

    /// The address the listener is bound to (the real port when started on port 0).
    pub fn local_addr(&self) -> std::io::Result<SocketAddr> {
        self.listener.local_addr()
    }

    /// Serves until `stop` resolves; then stops taking work, interrupts running analyses (they
    /// go back to the queue) and gives them and the open requests the shutdown grace period to
    /// end. Whatever still runs after it is put back in the queue here, and the server returns
    /// without waiting for it (the process then exits; a run cannot be killed, only abandoned).
    pub async fn run_until(
        self,
        stop: impl Future<Output = ()> + Send + 'static,
    ) -> Result<(), ServiceError> {
        let Self {
            shared,
            listener,
            workers,
            lock,
        } = self;
        let addr = listener.local_addr()?;
        let (max_connections, open_files) = listen::connection_cap(shared.config.max_connections);
        tracing::info!(
            %addr,
            workers = workers.len(),
            database = %shared.config.database.display(),
            max_connections,
            open_files,
            "serving"
        );
        let heartbeat = tokio::spawn(worker::watchdog(Arc::clone(&shared)));
        let retention = tokio::spawn(retention::run(Arc::clone(&shared)));
        let app = app::router(Arc::clone(&shared));
        let on_stop = Arc::clone(&shared);
        let stopped_at = Arc::new(std::sync::OnceLock::new());
        let signalled_at = Arc::clone(&stopped_at);
        let grace = shared.config.shutdown_grace;
        // one grace period from the signal for everything: the listener drains requests in
        // progress for the same time the workers get to stop
        let limits = listen::Limits {
            max_connections,
            header_timeout: shared.config.header_timeout,
            write_timeout: shared.config.write_timeout,
            drain: grace,
        };
        let served = listen::serve(listener, app, limits, async move {
            stop.await;
            let _ = signalled_at.set(tokio::time::Instant::now());
            on_stop.begin_stop();
        })
        .await;
        retention.abort();
        // also when serving failed: the workers must stop and give their work back
        shared.begin_stop();
        // one grace period from the signal for everything: requests and runs stop together
        let deadline = *stopped_at.get_or_init(tokio::time::Instant::now) + grace;
        // joined on a thread of its own, not the runtime's blocking pool: a runtime being dropped
        // waits for its blocking tasks, and a run that outlives the grace period must not hold
        // the process
        let (joined_tx, joined_rx) = tokio::sync::oneshot::channel();
        std::thread::Builder::new()
            .name("worker-join".into())
            .spawn(move || {
                workers.join();
                let _ = joined_tx.send(());
            })?;
        match tokio::time::timeout_at(deadline, joined_rx).await {
            Ok(_) => {}
            Err(_) => {
                let requeued = queue::requeue_all(&shared.pool, &shared.instance).await?;
                tracing::warn!(
                    requeued,
                    grace_s = grace.as_secs_f64(),
                    "analyses still running after the shutdown grace period went back to the queue"
                );
            }
        }
        heartbeat.abort();
        // a worker abandoned above may hold a connection: do not wait for it
        if tokio::time::timeout(std::time::Duration::from_secs(1), shared.pool.close())
            .await
            .is_err()
        {
            tracing::warn!("closed the database with a connection still in use");
        }
        drop(lock);
        tracing::info!("stopped");
        served.map_err(ServiceError::Io)
    }
}

/// `rotorflutter serve`: runs the service with the numerical core until SIGTERM or Ctrl-C.
pub fn serve(args: config::ServeArgs) -> Result<(), ServiceError> {
    serve_with(args, Arc::new(core_engine::CoreEngine))
}

/// Runs the service with `engine` until SIGTERM or Ctrl-C.
pub fn serve_with(args: config::ServeArgs, engine: Arc<dyn Engine>) -> Result<(), ServiceError> {
    init_tracing();
    let config = Config::try_from(args)?;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .map_err(ServiceError::Runtime)?;
    let result = runtime.block_on(async {
        let server = Server::start(config, engine).await?;
        server.run_until(shutdown::signal()).await
    });
    // a worker still inside a computation after the grace period is not waited for
    runtime.shutdown_timeout(std::time::Duration::from_millis(200));
    result
}

/// Structured logs on stderr; `RUST_LOG` filters by target (`info`, `rotorflutter=debug,info`;
/// default `info`; an unreadable value is ignored), `ROTORFLUTTER_LOG=json` switches to JSON
/// lines. The filter is tracing-subscriber's `Targets`, which needs no regular-expression engine.
fn init_tracing() {
    use tracing_subscriber::filter::{LevelFilter, Targets};
    use tracing_subscriber::prelude::*;
    let filter = std::env::var("RUST_LOG")
        .ok()
        .and_then(|v| v.parse::<Targets>().ok())
        .unwrap_or_else(|| Targets::new().with_default(LevelFilter::INFO));
    let builder = tracing_subscriber::fmt()
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_writer(std::io::stderr)
        // a failed write of a log line is reported with `eprintln!`, which panics when stderr
        // is a closed pipe: every request would then fail on its trace line
        .log_internal_errors(false);
    let result = if std::env::var("ROTORFLUTTER_LOG").is_ok_and(|v| v == "json") {
        builder.json().finish().with(filter).try_init()
    } else {
        builder.finish().with(filter).try_init()
    };
    if let Err(error) = result {
        eprintln!("logging is not available: {error}");
    }
}
