//! What the HTTP handlers and the worker threads share.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

use super::db::Pool;
use tokio::sync::watch;

use super::config::Config;
use super::engine::Engine;

/// The shared state behind every handler (`State<Arc<Shared>>`) and every worker.
pub struct Shared {
    pub config: Config,
    pub pool: Pool,
    pub engine: Arc<dyn Engine>,
    /// Wakes idle workers when work arrives or the service stops.
    pub work: WorkSignal,
    /// The analyses running in this process: their cancel flags and progress.
    pub runs: Runs,
    /// Bumped whenever an analysis changes status; long-polls wait on it.
    pub events: watch::Sender<u64>,
    /// Set once shutdown began: no new work is taken or accepted.
    pub stopping: AtomicBool,
    /// Names this process's workers in the `worker` column.
    pub instance: String,
    /// Worker threads currently in their loop.
    pub live_workers: AtomicUsize,
    /// Set while a finished result cannot be stored (full disk, read-only file) and its worker
    /// retries; cleared by the next successful store (the worker also notes each failure in
    /// `storage`, which keeps `/readyz` not ready meanwhile).
    pub storage_degraded: AtomicBool,
    /// The database file's identity, free space and recent write failures (readiness, 503/507).
    pub storage: super::storage::Storage,
    /// Long-polls that may wait at once: their share of the connection limit
    /// ([`long_poll_slots`]), so that waiting clients never hold every descriptor.
    pub long_polls: tokio::sync::Semaphore,
    /// The memory of stored results being sent or read whole, shared by every connection
    /// (crate::service::result_stream::Budget).
    pub chunk_budget: super::result_stream::Budget,
}

/// The long-polls that may wait at once for a connection limit of `connections`: half of it
/// (at least one). Beyond it a long-poll is `503` with `Retry-After`, and the other half of the
/// connections stays for submissions, reads and probes.
pub fn long_poll_slots(connections: usize) -> usize {
    (connections / 2).max(1)
}

impl Shared {
    /// Tells long-polls that some analysis changed status.
    pub fn announce(&self) {
        self.events.send_modify(|g| *g = g.wrapping_add(1));
    }

    pub fn is_stopping(&self) -> bool {
        self.stopping.load(Ordering::SeqCst)
    }

    /// Starts shutdown: workers take no more work and interrupt their runs (which go back to the
    /// queue), long-polls answer at once.
    pub fn begin_stop(&self) {
        self.stopping.store(true, Ordering::SeqCst);
        self.runs.interrupt_all();
        self.work.notify();
        self.announce();
    }
}

/// A generation counter with a condition variable: a worker notes the generation before looking
/// at the queue and sleeps only if nothing was signalled since (no lost wake-ups).
#[derive(Default)]
pub struct WorkSignal {
    generation: Mutex<u64>,
    cv: Condvar,
}

impl WorkSignal {
    pub fn generation(&self) -> u64 {
        *self
            .generation
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
    }

    pub fn notify(&self) {
        let mut g = self
            .generation
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        *g = g.wrapping_add(1);
        self.cv.notify_all();
    }

    /// Sleeps until the generation moves past `seen` or `timeout` passes.
    pub fn wait_past(&self, seen: u64, timeout: Duration) {
        let g = self
            .generation
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        let _ = self
            .cv
            .wait_timeout_while(g, timeout, |g| *g == seen)
            .unwrap_or_else(PoisonError::into_inner);
    }
}

/// One running analysis as its worker and the handlers see it.
#[derive(Default)]
pub struct RunHandle {
    /// Checked by the core between points.
    pub cancel: AtomicBool,
    /// The cancel came from a client (`DELETE`), not from shutdown.
    pub cancelled_by_client: AtomicBool,
    pub done: AtomicU64,
    pub total: AtomicU64,
    /// The run passed the per-analysis time limit (set by the heartbeat, with `cancel`).
    pub timed_out: AtomicBool,
    /// Another process took the lease over: stop, and record nothing (set with `cancel`).
    pub lease_lost: AtomicBool,
    /// When the run started [epoch ms].
    pub started_ms: AtomicU64,
}

#[derive(Default)]
pub struct Runs(Mutex<HashMap<String, Arc<RunHandle>>>);

impl Runs {
    fn map(&self) -> std::sync::MutexGuard<'_, HashMap<String, Arc<RunHandle>>> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner)
    }

    pub fn insert(&self, id: &str, handle: Arc<RunHandle>) {
        self.map().insert(id.to_string(), handle);
    }

    pub fn remove(&self, id: &str) {
        self.map().remove(id);
    }

    /// (done, total) of a run in this process.
    pub fn progress(&self, id: &str) -> Option<(u64, u64)> {
        self.map().get(id).map(|h| {
            (
                h.done.load(Ordering::Relaxed),
                h.total.load(Ordering::Relaxed),
            )
        })
    }

    /// A client cancels a run; answers whether it runs here.
    pub fn cancel_by_client(&self, id: &str) -> bool {
        match self.map().get(id) {
            Some(h) => {
                h.cancelled_by_client.store(true, Ordering::SeqCst);
                h.cancel.store(true, Ordering::SeqCst);
                true
            }
            None => false,
        }
    }

    /// Every run in this process.
    pub fn snapshot(&self) -> Vec<(String, Arc<RunHandle>)> {
        self.map()
            .iter()
            .map(|(id, h)| (id.clone(), Arc::clone(h)))
            .collect()
    }

    /// Shutdown interrupts every run.
    pub fn interrupt_all(&self) {
        for h in self.map().values() {
            h.cancel.store(true, Ordering::SeqCst);
        }
    }
}
