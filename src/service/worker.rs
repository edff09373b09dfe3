//! The worker pool: at most [`MAX_WORKERS`](super::config::MAX_WORKERS) OS threads
//! (`std::thread`, never tokio tasks) claim analyses from the queue table and run them. Database
//! calls from a worker go through the runtime's `Handle::block_on`; the computation itself runs
//! on the worker thread only.
//!
//! **Scheduling.** Claims take the shortest estimate first, aged by waiting time
//! ([`queue::claim`]). With two workers the second is reserved for small analyses (estimate at
//! most `small_estimate`), so a small analysis never waits behind big ones for longer than the
//! small one ahead of it.
//!
//! **Leases and limits.** [`watchdog`] is the heartbeat: it renews this process's leases every
//! third of their lifetime, stops a run whose lease another process took over (recording
//! nothing), forwards a cancel recorded by another instance, and stops a run past the
//! per-analysis time limit (which then fails with that reason).
//!
//! **Storing a result.** A result that cannot be stored is never left behind a `running` row:
//! a result too big for the database fails the analysis with that reason; any other failure
//! (full disk, read-only file, a lock held too long) is retried with backoff (doubling from
//! 50 ms to 5 s) while the lease is kept alive, with [`Shared::storage_degraded`] set, until it
//! is stored. At shutdown the retries stop; the lease then expires and the next start runs the
//! analysis again (nothing acknowledged is lost).

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use serde_json::Value;
use tokio::runtime::Handle;

use super::admission::{self, Definitions};
use super::config::MAX_WORKERS;
use super::engine::Finished;
use super::queue::{self, Claimed, Lease, Status, StoredResult};
use super::state::{RunHandle, Shared};
use super::time::now_ms;
use crate::error::AnalysisError;

/// The running worker threads.
pub struct Workers {
    threads: Vec<JoinHandle<()>>,
}

impl Workers {
    /// Starts `min(n, MAX_WORKERS)` workers (at least one). Must be called inside the runtime.
    pub fn start(shared: Arc<Shared>, n: usize) -> std::io::Result<Self> {
        let rt = Handle::current();
        let threads = (0..n.clamp(1, MAX_WORKERS))
            .map(|i| {
                let thread_shared = Arc::clone(&shared);
                let rt = rt.clone();
                // counted from its start, so that readiness never sees a worker not yet running
                shared.live_workers.fetch_add(1, Ordering::SeqCst);
                std::thread::Builder::new()
                    .name(format!("analysis-worker-{i}"))
                    .spawn(move || worker_loop(&thread_shared, &rt, i))
                    .inspect_err(|_| {
                        shared.live_workers.fetch_sub(1, Ordering::SeqCst);
                    })
            })
            .collect::<std::io::Result<Vec<_>>>()?;
        Ok(Self { threads })
    }

    pub fn len(&self) -> usize {
        self.threads.len()
    }

    pub fn is_empty(&self) -> bool {
        self.threads.is_empty()
    }

    /// Whether every worker thread is still alive.
    pub fn all_alive(&self) -> bool {
        self.threads.iter().all(|t| !t.is_finished())
    }

    /// Waits for the threads to end (after [`Shared::begin_stop`]). Blocking: call it off the
    /// async runtime.
    pub fn join(self) {
        for t in self.threads {
            if t.join().is_err() {
                tracing::error!("a worker thread ended with a panic");
            }
        }
    }
}

/// Milliseconds of a duration, saturating.
fn millis(d: Duration) -> i64 {
    i64::try_from(d.as_millis()).unwrap_or(i64::MAX)
}

fn worker_loop(shared: &Shared, rt: &Handle, index: usize) {
    let name = format!("{}/{index}", shared.instance);
    let _alive = LiveGuard(shared);
    // the second of two workers keeps small analyses moving while the first runs big ones
    let max_estimated_ms =
        (index == 1 && shared.config.workers > 1).then(|| millis(shared.config.small_estimate));
    tracing::info!(worker = %name, reserved_for_estimates_up_to_ms = ?max_estimated_ms, "worker started");
    let lease = Lease {
        instance: &shared.instance,
        worker: &name,
        ttl_ms: millis(shared.config.lease_ttl),
    };
    while !shared.is_stopping() {
        let seen = shared.work.generation();
        match rt.block_on(queue::claim(&shared.pool, lease, max_estimated_ms)) {
            Ok(Some(job)) => {
                shared.announce();
                run_one(shared, rt, job);
            }
            Ok(None) => shared.work.wait_past(seen, shared.config.poll_interval),
            Err(error) => {
                tracing::error!(worker = %name, %error, "cannot claim work");
                shared.work.wait_past(seen, shared.config.poll_interval);
            }
        }
    }
    tracing::info!(worker = %name, "worker stopped");
}

/// Counts a worker out when its loop ends, however it ends.
struct LiveGuard<'a>(&'a Shared);

impl Drop for LiveGuard<'_> {
    fn drop(&mut self) {
        self.0.live_workers.fetch_sub(1, Ordering::SeqCst);
    }
}

/// How a run ended, as the queue records it.
enum Ending {
    Succeeded(Finished),
    Failed(String),
    Cancelled,
    /// Shutdown: back to the queue.
    Interrupted,
    /// Another process holds the lease now: nothing to record.
    LeaseLost,
}

/// Whether a failed write can never succeed as it is (the value exceeds SQLite's length limit):
/// retrying would wedge the worker, so the analysis fails instead.
fn is_too_big(error: &sqlx::Error) -> bool {
    const SQLITE_TOOBIG: i64 = 18;
    match error {
        sqlx::Error::Database(e) => {
            e.code()
                .and_then(|c| c.parse::<i64>().ok())
                .is_some_and(|c| c & 0xff == SQLITE_TOOBIG)
                || e.message().contains("too big")
        }
        _ => false,
    }
}

fn run_one(shared: &Shared, rt: &Handle, job: Claimed) {
    let span = tracing::info_span!("analysis", id = %job.id, kind = %job.kind);
    let _entered = span.enter();
    let started = Instant::now();
    let handle = Arc::new(RunHandle::default());
    handle.total.store(
        u64::try_from(job.points_total).unwrap_or(0),
        Ordering::Relaxed,
    );
    handle
        .started_ms
        .store(u64::try_from(now_ms()).unwrap_or(0), Ordering::Relaxed);
    shared.runs.insert(&job.id, Arc::clone(&handle));
    // a shutdown that began between the claim and the insert above must still interrupt
    if shared.is_stopping() {
        handle.cancel.store(true, Ordering::SeqCst);
    }

    let ending = match serde_json::from_str::<Value>(&job.document) {
        Err(e) => Ending::Failed(format!("the stored document cannot be read: {e}")),
        Ok(mut document) => match resolve_stored(shared, rt, &mut document) {
            Err(reason) => Ending::Failed(reason),
            Ok(()) => execute(shared, rt, &job, &handle, &document),
        },
    };
    // What a poll showed last (the worker's counters, fresher than the row): a failed or
    // cancelled analysis keeps it instead of stepping back to the row's last write. The run
    // stays in `shared.runs` until its ending is stored, so that a poll while a finished result
    // waits for storage shows the points it computed, not the row's last progress write.
    let points = (
        i64::try_from(handle.done.load(Ordering::Relaxed)).unwrap_or(i64::MAX),
        i64::try_from(handle.total.load(Ordering::Relaxed)).unwrap_or(i64::MAX),
    );

    let instance = shared.instance.as_str();
    let mut ending = ending;
    let mut pause = Duration::from_millis(50);
    let stored = loop {
        let now = now_ms();
        let attempt = match &ending {
            Ending::Succeeded(out) => {
                let result = StoredResult {
                    kind: &job.kind,
                    json: &out.json,
                    csv: &out.csv,
                    onsets: out.onsets.as_deref(),
                    svg: &out.svg,
                };
                rt.block_on(queue::succeed(
                    &shared.pool,
                    &job.id,
                    instance,
                    &job.input_hash,
                    result,
                    now,
                ))
            }
            Ending::Failed(reason) => rt.block_on(queue::finish_unsuccessfully(
                &shared.pool,
                &job.id,
                instance,
                Status::Failed,
                Some(reason),
                now,
                points,
            )),
            Ending::Cancelled => rt.block_on(queue::finish_unsuccessfully(
                &shared.pool,
                &job.id,
                instance,
                Status::Cancelled,
                Some(queue::CANCELLED_BY_CLIENT),
                now,
                points,
            )),
            Ending::Interrupted => rt.block_on(queue::requeue(&shared.pool, &job.id, instance)),
            Ending::LeaseLost => Ok(()),
        };
        match attempt {
            Ok(()) => {
                if shared.storage_degraded.swap(false, Ordering::SeqCst) {
                    tracing::info!("storage works again");
                }
                break Ok(());
            }
            Err(error) if is_too_big(&error) => {
                let bytes = match &ending {
                    Ending::Succeeded(out) => out.json.len() + out.csv.len() + out.svg.len(),
                    _ => 0,
                };
                tracing::error!(%error, bytes, "the result is too big to store");
                ending = Ending::Failed(format!(
                    "the result ({bytes} bytes) is too big to store; ask for fewer points, \
                     modes or mode shapes"
                ));
            }
            // at shutdown a few quick retries (a lock held a moment), then the lease expires
            Err(error) if shared.is_stopping() && pause >= Duration::from_millis(800) => {
                break Err(error);
            }
            Err(error) => {
                // keeps `/readyz` not ready while the result waits for storage
                shared
                    .storage
                    .note_failure(&format!("a finished result cannot be stored: {error}"));
                if !shared.storage_degraded.swap(true, Ordering::SeqCst) {
                    tracing::error!(%error, "cannot store; retrying until storage works again");
                }
                std::thread::sleep(pause);
                pause = (pause * 2).min(Duration::from_secs(5));
            }
        }
    };
    shared.runs.remove(&job.id);
    let outcome = match &ending {
        Ending::Succeeded(_) => "succeeded",
        Ending::Failed(_) => "failed",
        Ending::Cancelled => "cancelled",
        Ending::Interrupted => "requeued",
        Ending::LeaseLost => "lease lost",
    };
    match stored {
        Ok(()) => tracing::info!(
            outcome,
            elapsed_ms = started.elapsed().as_millis() as u64,
            "analysis ended"
        ),
        // shutdown during the retries: the lease expires and the next start runs it again
        Err(error) => tracing::error!(outcome, %error, "cannot record the end of an analysis"),
    }
    shared.announce();
}

/// A row stores its document as submitted, with references to stored definitions
/// (crate::service::admission): they are resolved here, at claim time, into the document that
/// was admitted (stored definitions never change).
fn resolve_stored(shared: &Shared, rt: &Handle, document: &mut Value) -> Result<(), String> {
    let mut known = Definitions::default();
    match rt.block_on(admission::resolve(shared, &mut known, document)) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(errors)) => Err(format!(
            "a stored definition the document references cannot be resolved: {}",
            errors
        )),
        Err(e) => Err(format!(
            "the stored definitions the document references cannot be read: {e}"
        )),
    }
}

fn execute(
    shared: &Shared,
    rt: &Handle,
    job: &Claimed,
    handle: &RunHandle,
    document: &Value,
) -> Ending {
    let interval = shared.config.progress_interval;
    let last_write = Mutex::new(Instant::now());
    let progress = |done: u64, total: u64| {
        handle.done.store(done, Ordering::Relaxed);
        handle.total.store(total, Ordering::Relaxed);
        let mut last = last_write.lock().unwrap_or_else(PoisonError::into_inner);
        if last.elapsed() < interval {
            return;
        }
        *last = Instant::now();
        let write = queue::set_progress(
            &shared.pool,
            &job.id,
            i64::try_from(done).unwrap_or(i64::MAX),
            i64::try_from(total).unwrap_or(i64::MAX),
        );
        match rt.block_on(write) {
            // a cancel recorded by another instance sharing the queue
            Ok(true) => {
                handle.cancelled_by_client.store(true, Ordering::SeqCst);
                handle.cancel.store(true, Ordering::SeqCst);
            }
            Ok(false) => {}
            Err(error) => tracing::warn!(%error, "cannot record progress"),
        }
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        shared.engine.run(
            document,
            &progress,
            &handle.cancel,
            super::engine::TextBudget {
                bytes: shared.config.run_text_bytes(),
            },
        )
    }));
    match result {
        Ok(Ok(finished)) => Ending::Succeeded(finished),
        Ok(Err(AnalysisError::Cancelled)) => {
            if handle.lease_lost.load(Ordering::SeqCst) {
                Ending::LeaseLost
            } else if handle.cancelled_by_client.load(Ordering::SeqCst) {
                Ending::Cancelled
            } else if handle.timed_out.load(Ordering::SeqCst) {
                Ending::Failed(format!(
                    "time limit: the analysis ran longer than {} s (the service's \
                     per-analysis time limit); ask for fewer points, modes or iterations",
                    shared.config.time_limit.as_secs()
                ))
            } else {
                Ending::Interrupted
            }
        }
        Ok(Err(AnalysisError::Numerical(reason))) => {
            Ending::Failed(format!("numerical failure: {reason}"))
        }
        Ok(Err(AnalysisError::Invalid(errors))) => {
            Ending::Failed(format!("invalid input: {errors}"))
        }
        Err(panic) => {
            let message = panic
                .downcast_ref::<&str>()
                .map(|s| (*s).to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "no message".to_string());
            tracing::error!(%message, "an analysis panicked");
            Ending::Failed(format!(
                "internal error: the analysis stopped unexpectedly ({message}); this is a bug"
            ))
        }
    }
}

/// The heartbeat of this process (see the module documentation); runs until the process ends.
pub async fn watchdog(shared: Arc<Shared>) {
    let tick = Duration::from_millis(100);
    let renew_every = (shared.config.lease_ttl / 3).max(tick);
    let ttl_ms = millis(shared.config.lease_ttl);
    let limit_ms = u64::try_from(shared.config.time_limit.as_millis()).unwrap_or(u64::MAX);
    let mut last_renewal = tokio::time::Instant::now();
    let mut interval = tokio::time::interval(tick);
    interval.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    loop {
        interval.tick().await;
        let now = now_ms();
        for (id, run) in shared.runs.snapshot() {
            let started = run.started_ms.load(Ordering::Relaxed);
            let elapsed = u64::try_from(now).unwrap_or(0).saturating_sub(started);
            if elapsed > limit_ms && !run.timed_out.swap(true, Ordering::SeqCst) {
                tracing::warn!(%id, elapsed_ms = elapsed, "time limit: stopping the analysis");
                run.cancel.store(true, Ordering::SeqCst);
            }
        }
        if last_renewal.elapsed() < renew_every {
            continue;
        }
        last_renewal = tokio::time::Instant::now();
        // the runs are read before the renewal: one that starts in between is not yet in the
        // snapshot, and so is never taken for lost
        let runs = shared.runs.snapshot();
        match queue::renew(&shared.pool, &shared.instance, now_ms(), ttl_ms).await {
            Ok(held) => {
                for (id, run) in runs {
                    match held.iter().find(|h| h.id == id) {
                        None => {
                            tracing::error!(%id, "lease lost to another process: stopping");
                            run.lease_lost.store(true, Ordering::SeqCst);
                            run.cancel.store(true, Ordering::SeqCst);
                        }
                        Some(h) if h.cancel_requested => {
                            run.cancelled_by_client.store(true, Ordering::SeqCst);
                            run.cancel.store(true, Ordering::SeqCst);
                        }
                        Some(_) => {}
                    }
                }
            }
            Err(error) => tracing::warn!(%error, "cannot renew the leases"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::is_too_big;

    #[tokio::test]
    async fn sqlite_s_too_big_is_told_from_a_write_that_may_succeed_later() {
        let pool = sqlx::SqlitePool::connect("sqlite::memory:").await.unwrap();
        // above SQLITE_MAX_LENGTH (10⁹ bytes by default): SQLITE_TOOBIG, as a huge result gets
        let too_big = sqlx::query("SELECT zeroblob(2000000000)")
            .fetch_one(&pool)
            .await
            .unwrap_err();
        assert!(is_too_big(&too_big), "{too_big}");
        // a failure that goes away (here a trigger's abort, as a full disk's) is retried
        let aborted = sqlx::query("SELECT RAISE(ABORT, 'database or disk is full')")
            .fetch_one(&pool)
            .await
            .unwrap_err();
        assert!(!is_too_big(&aborted), "{aborted}");
    }
}
