//! The listener: HTTP/1 connections with a header-read timeout and a connection limit below the
//! process's open-file limit, so that slow or half-sent requests cannot use up the descriptors
//! that `/healthz`, the database and new clients need.
//!
//! - **Header timeout.** A connection must deliver a request's complete headers within
//!   `header_timeout` of its opening or of the end of its previous response (hyper's
//!   `header_read_timeout`, whose clock also runs while a keep-alive connection waits for its
//!   next request): a half-sent request and an idle keep-alive connection are both closed then.
//!   The time a request's body and its handler may take is the router's request timeout.
//! - **Connection limit.** At most `max_connections` connections are open, and never more than
//!   the soft `RLIMIT_NOFILE` less [`RESERVED_FDS`] (the database, its WAL, the log pipe and the
//!   runtime need descriptors too). A connection accepted at the limit closes the connection that
//!   has been idle longest (one that has no request in progress: half-sent headers or a
//!   keep-alive wait), so that a new client (a health probe) is served while slow clients hold
//!   the rest.
//!   When every connection has a request in progress, the one that has waited longest on its
//!   client is closed instead: a request body still arriving (a POST whose body trickles) or a
//!   response its client is not reading (a write blocked); the service's own waits (a
//!   long-poll, at most half the limit, or a handler at work) are kept. When none waits on its
//!   client either, the new connection is answered `503` with `Retry-After` and closed (at most
//!   [`CLOSING_SLACK`] such answers at once; beyond them it is closed unanswered), so that a
//!   submission or a health probe is always answered while the descriptors stay bounded.
//!   A connection told to close keeps its descriptor until its task has dropped the socket; while
//!   [`CLOSING_SLACK`] of them are pending the accept loop waits, so that the descriptors in use
//!   stay below the limit plus the slack.
//! - **Write timeout.** A response whose client stops reading it (the socket accepts no byte
//!   for `write_timeout`) has its connection closed: the response's buffered bytes are freed
//!   instead of being held for as long as the client keeps the socket open.
//! - **Accept errors** (`EMFILE`, `ENFILE`) back off for [`ACCEPT_BACKOFF`] instead of a second:
//!   the connection stays in the kernel's backlog and is accepted once a descriptor frees.
//!
//! Only HTTP/1.1 is served (as before, with axum's `serve`): HTTP/2's prior-knowledge sniffing
//! waits for the preface without a time limit.

use std::collections::HashMap;
use std::convert::Infallible;
use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::Router;
use axum::body::Body;
use axum::http::{HeaderName, HeaderValue, Request, Response};
use axum::response::IntoResponse;
use http_body_util::BodyExt;
use hyper::body::Incoming;
use hyper_util::rt::{TokioIo, TokioTimer};
use tokio::net::TcpListener;
use tokio::sync::{Notify, watch};
use tokio::task::JoinSet;
use tower::ServiceExt;

use super::problem::{Kind, Problem};

/// Descriptors kept out of the connection limit: the database pool (8 connections, each with
/// the database, its WAL and shared-memory files), the listener, stdio, the runtime's epoll and
/// event descriptors, and the one connection accepted at the limit before the one it replaces
/// has closed.
pub const RESERVED_FDS: u64 = 64;

/// Connections closed for the limit whose sockets are not dropped yet, at most, before the
/// accept loop waits for them (their descriptors are still open); within [`RESERVED_FDS`].
pub const CLOSING_SLACK: usize = 16;

/// How long a connection must have waited on its client (a body arriving, a write blocked)
/// before a new connection at the limit may replace it: a transfer in progress pauses for
/// moments, a slow client for seconds.
pub const CLIENT_WAIT_MS: u64 = 250;

/// How long the accept loop waits after a failed accept (out of descriptors) before trying again.
pub const ACCEPT_BACKOFF: Duration = Duration::from_millis(20);

/// How long shutdown lets requests in progress finish (long-polls answer at once on shutdown).
pub const DRAIN: Duration = Duration::from_secs(10);

/// The listener's limits.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Open connections at most (already capped by the open-file limit, see [`connection_cap`]).
    pub max_connections: usize,
    /// Time allowed for a request's headers (and for the wait between keep-alive requests).
    pub header_timeout: Duration,
    /// Time a write may stay blocked on a client that does not read before the connection is
    /// closed.
    pub write_timeout: Duration,
    /// How long shutdown waits for requests in progress before closing their connections.
    pub drain: Duration,
}

/// The connection limit the service runs with: `configured`, capped at the soft open-file limit
/// less [`RESERVED_FDS`]; also answers that soft limit (None when unlimited).
pub fn connection_cap(configured: usize) -> (usize, Option<u64>) {
    let soft = rustix::process::getrlimit(rustix::process::Resource::Nofile).current;
    let cap = soft.map_or(configured, |soft| {
        let usable = soft.saturating_sub(RESERVED_FDS).max(1);
        configured.min(usize::try_from(usable).unwrap_or(usize::MAX))
    });
    (cap.max(1), soft)
}

/// One open connection as the limit sees it.
struct Conn {
    /// Requests whose response has not been sent in full yet.
    busy: AtomicUsize,
    /// Milliseconds since the tracker's epoch at which `busy` last dropped to zero (or the
    /// connection opened).
    idle_since_ms: AtomicU64,
    /// Closes the connection (it is dropped without a response).
    close: Notify,
    /// Told to close; its socket is open until its task ends.
    closing: std::sync::atomic::AtomicBool,
    /// Milliseconds since the tracker's epoch since which a request's body has been arriving
    /// (its headers are in, its last byte is not); 0 when none is.
    receiving_since_ms: AtomicU64,
    /// Milliseconds since the tracker's epoch at which the pending write began (the client's
    /// receive window and the kernel's send buffer are full: the client is not reading); 0
    /// when no write is pending.
    blocked_since_ms: AtomicU64,
}

impl Conn {
    /// Since when the connection has been waiting on its client (a body arriving, a write
    /// blocked), the earlier of the two; None when it is not.
    fn waiting_on_client_since_ms(&self) -> Option<u64> {
        [
            self.receiving_since_ms.load(Ordering::SeqCst),
            self.blocked_since_ms.load(Ordering::SeqCst),
        ]
        .into_iter()
        .filter(|&ms| ms != 0)
        .min()
    }
}

/// Every connection whose socket is open, those told to close included.
#[derive(Default)]
struct Table {
    next_id: u64,
    open: HashMap<u64, Arc<Conn>>,
    closing: usize,
}

/// The open connections, for the limit.
struct Tracker {
    table: Mutex<Table>,
    epoch: Instant,
    shed_total: AtomicU64,
    last_warning_ms: AtomicU64,
    /// Told when a connection's task ends (its socket is closed).
    ended: Notify,
    /// Connections beyond the limit being answered `503` (their sockets are open too).
    refusing: AtomicUsize,
}

impl Tracker {
    fn new() -> Self {
        Self {
            table: Mutex::new(Table::default()),
            epoch: Instant::now(),
            shed_total: AtomicU64::new(0),
            last_warning_ms: AtomicU64::new(0),
            ended: Notify::new(),
            refusing: AtomicUsize::new(0),
        }
    }

    fn now_ms(&self) -> u64 {
        u64::try_from(self.epoch.elapsed().as_millis()).unwrap_or(u64::MAX)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Table> {
        self.table.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Registers a new connection, first closing the longest-idle one when `limit` are open,
    /// or, when every one has a request in progress, the one that has waited longest on its
    /// client. None: every open connection is busy with the service's own work; the new one is
    /// refused.
    fn admit(&self, limit: usize) -> Option<(u64, Arc<Conn>)> {
        let now = self.now_ms();
        let mut table = self.lock();
        if table.open.len() - table.closing >= limit {
            let open = || {
                table
                    .open
                    .values()
                    .filter(|c| !c.closing.load(Ordering::SeqCst))
            };
            let idle = open()
                .filter(|c| c.busy.load(Ordering::SeqCst) == 0)
                .min_by_key(|c| c.idle_since_ms.load(Ordering::SeqCst));
            let waited_since_ms = now.saturating_sub(CLIENT_WAIT_MS);
            let slow_client = || {
                open()
                    .filter_map(|c| c.waiting_on_client_since_ms().map(|since| (since, c)))
                    .filter(|(since, _)| *since <= waited_since_ms)
                    .min_by_key(|(since, _)| *since)
                    .map(|(_, c)| c)
            };
            let victim = idle.or_else(slow_client).cloned();
            let shed = self.shed_total.fetch_add(1, Ordering::Relaxed) + 1;
            // at most one warning a second, however fast connections arrive
            let last = self.last_warning_ms.load(Ordering::Relaxed);
            if now >= last + 1000 || last == 0 {
                self.last_warning_ms.store(now.max(1), Ordering::Relaxed);
                tracing::warn!(
                    limit,
                    shed_total = shed,
                    "connection limit reached: closing the longest-idle connection"
                );
            }
            match victim {
                Some(conn) => {
                    conn.closing.store(true, Ordering::SeqCst);
                    table.closing += 1;
                    conn.close.notify_one();
                }
                None => return None,
            }
        }
        let id = table.next_id;
        table.next_id += 1;
        let conn = Arc::new(Conn {
            busy: AtomicUsize::new(0),
            idle_since_ms: AtomicU64::new(now),
            close: Notify::new(),
            closing: std::sync::atomic::AtomicBool::new(false),
            receiving_since_ms: AtomicU64::new(0),
            blocked_since_ms: AtomicU64::new(0),
        });
        table.open.insert(id, Arc::clone(&conn));
        Some((id, conn))
    }

    fn remove(&self, id: u64) {
        let mut table = self.lock();
        if let Some(conn) = table.open.remove(&id)
            && conn.closing.load(Ordering::SeqCst)
        {
            table.closing -= 1;
        }
        drop(table);
        self.ended.notify_one();
    }

    /// Sockets open (the limit's connections and those still closing).
    fn sockets(&self) -> usize {
        self.lock().open.len()
    }
}

/// The connection's socket, noting when a write has been blocked since (the client's receive
/// window and the kernel's send buffer are full: the client is not reading).
struct WatchedStream {
    inner: tokio::net::TcpStream,
    /// Its `blocked_since_ms` notes the pending write.
    conn: Arc<Conn>,
    tracker: Arc<Tracker>,
}

impl WatchedStream {
    fn note<T>(&self, polled: &Poll<std::io::Result<T>>) {
        match polled {
            Poll::Pending => {
                let now = self.tracker.now_ms().max(1);
                let _ = self.conn.blocked_since_ms.compare_exchange(
                    0,
                    now,
                    Ordering::SeqCst,
                    Ordering::SeqCst,
                );
            }
            Poll::Ready(_) => self.conn.blocked_since_ms.store(0, Ordering::SeqCst),
        }
    }
}

impl tokio::io::AsyncRead for WatchedStream {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut tokio::io::ReadBuf<'_>,
    ) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_read(cx, buf)
    }
}

impl tokio::io::AsyncWrite for WatchedStream {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<std::io::Result<usize>> {
        let polled = Pin::new(&mut self.inner).poll_write(cx, buf);
        self.note(&polled);
        polled
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[std::io::IoSlice<'_>],
    ) -> Poll<std::io::Result<usize>> {
        let polled = Pin::new(&mut self.inner).poll_write_vectored(cx, bufs);
        self.note(&polled);
        polled
    }

    fn is_write_vectored(&self) -> bool {
        self.inner.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        let polled = Pin::new(&mut self.inner).poll_flush(cx);
        self.note(&polled);
        polled
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

/// Resolves once a write on the connection has been blocked for longer than `limit`.
async fn write_stalled(blocked_since_ms: &AtomicU64, tracker: &Tracker, limit: Duration) {
    let limit_ms = u64::try_from(limit.as_millis()).unwrap_or(u64::MAX);
    let tick = (limit / 4).clamp(Duration::from_millis(10), Duration::from_secs(1));
    loop {
        tokio::time::sleep(tick).await;
        let since = blocked_since_ms.load(Ordering::SeqCst);
        if since != 0 && tracker.now_ms().saturating_sub(since) > limit_ms {
            return;
        }
    }
}

/// Marks a connection busy from a request's headers until its response body is dropped (sent
/// in full, or abandoned).
struct Busy {
    conn: Arc<Conn>,
    tracker: Arc<Tracker>,
}

impl Busy {
    fn new(conn: &Arc<Conn>, tracker: &Arc<Tracker>) -> Self {
        conn.busy.fetch_add(1, Ordering::SeqCst);
        Self {
            conn: Arc::clone(conn),
            tracker: Arc::clone(tracker),
        }
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        self.conn
            .idle_since_ms
            .store(self.tracker.now_ms(), Ordering::SeqCst);
        self.conn.busy.fetch_sub(1, Ordering::SeqCst);
    }
}

/// A request's body as the connection limit sees it: from its headers until its last byte has
/// arrived (or the body is dropped unread), the connection waits on its client.
struct Receiving {
    inner: Incoming,
    conn: Arc<Conn>,
}

impl Receiving {
    fn new(inner: Incoming, conn: &Arc<Conn>, tracker: &Tracker) -> Self {
        if !axum::body::HttpBody::is_end_stream(&inner) {
            conn.receiving_since_ms
                .store(tracker.now_ms().max(1), Ordering::SeqCst);
        }
        Self {
            inner,
            conn: Arc::clone(conn),
        }
    }

    fn arrived(&self) {
        self.conn.receiving_since_ms.store(0, Ordering::SeqCst);
    }
}

impl axum::body::HttpBody for Receiving {
    type Data = axum::body::Bytes;
    type Error = hyper::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<hyper::body::Frame<Self::Data>, Self::Error>>> {
        let polled = Pin::new(&mut self.inner).poll_frame(cx);
        let ended = match &polled {
            Poll::Ready(None | Some(Err(_))) => true,
            Poll::Ready(Some(Ok(_))) => self.inner.is_end_stream(),
            Poll::Pending => false,
        };
        if ended {
            self.arrived();
        }
        polled
    }

    fn is_end_stream(&self) -> bool {
        self.inner.is_end_stream()
    }

    fn size_hint(&self) -> hyper::body::SizeHint {
        self.inner.size_hint()
    }
}

impl Drop for Receiving {
    fn drop(&mut self) {
        self.arrived();
    }
}

/// `Retry-After` of a connection refused at the limit, in seconds.
pub const REFUSED_RETRY_AFTER_S: u64 = 1;

/// How long a connection refused at the limit may take to send its request before its `503`
/// (read and discarded, so that closing the socket does not reset the answer away).
const REFUSED_READ: Duration = Duration::from_secs(1);

/// Answers `stream`'s request `503` with `Retry-After` and closes it: a connection beyond the
/// limit while every open one is busy with the service's own work.
async fn refuse(stream: tokio::net::TcpStream, header_timeout: Duration) {
    let mut http = hyper::server::conn::http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(header_timeout.min(REFUSED_READ))
        .keep_alive(false);
    let service = hyper::service::service_fn(|request: Request<Incoming>| async move {
        let mut body = request.into_body();
        let _ = tokio::time::timeout(REFUSED_READ, async {
            while let Some(Ok(_)) = body.frame().await {}
        })
        .await;
        let response = Problem::new(
            Kind::Unavailable,
            "every connection the service allows is busy; retry later",
        )
        .retry_after(REFUSED_RETRY_AFTER_S)
        .into_response();
        Ok::<_, Infallible>(response)
    });
    let served = http.serve_connection(TokioIo::new(stream), service);
    let _ = tokio::time::timeout(REFUSED_READ * 2, served).await;
}

/// `Keep-Alive` (RFC 2068 §19.7.1.1) is not among the `http` crate's names: HTTP/1.1 dropped
/// it, but clients such as Node's undici still read its `timeout`.
const KEEP_ALIVE: HeaderName = HeaderName::from_static("keep-alive");

/// The `Keep-Alive: timeout=N` hint: an idle keep-alive connection is closed by the header
/// timeout, and a client that reuses it at that moment sees its request fail unanswered. A client
/// that reads the hint (or keeps its pool's idle time below N) never sends on a closing socket.
fn keep_alive_hint(header_timeout: Duration) -> HeaderValue {
    HeaderValue::from_str(&format!("timeout={}", header_timeout.as_secs()))
        .unwrap_or_else(|_| HeaderValue::from_static("timeout=0"))
}

/// Serves `app` on `listener` until `stop` resolves; then stops accepting, lets requests in
/// progress finish for up to `limits.drain`, and closes what is left.
pub async fn serve(
    listener: TcpListener,
    app: Router,
    limits: Limits,
    stop: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let tracker = Arc::new(Tracker::new());
    let mut http = hyper::server::conn::http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(limits.header_timeout)
        .keep_alive(true);
    let (drain_tx, drain_rx) = watch::channel(false);
    let mut tasks = JoinSet::new();
    let mut last_accept_error = None::<Instant>;
    tokio::pin!(stop);
    loop {
        // the sockets of connections told to close are still open: wait for them rather than
        // take more descriptors than the limit and the slack
        if tracker.sockets() >= limits.max_connections + CLOSING_SLACK {
            tokio::select! {
                () = &mut stop => break,
                () = tracker.ended.notified() => {}
                () = tokio::time::sleep(ACCEPT_BACKOFF) => {}
            }
            continue;
        }
        let accepted = tokio::select! {
            () = &mut stop => break,
            Some(_) = tasks.join_next(), if !tasks.is_empty() => continue,
            accepted = listener.accept() => accepted,
        };
        let stream = match accepted {
            Ok((stream, _peer)) => stream,
            Err(error) => {
                if last_accept_error.is_none_or(|t| t.elapsed() > Duration::from_secs(1)) {
                    tracing::warn!(%error, "cannot accept a connection; retrying");
                    last_accept_error = Some(Instant::now());
                }
                tokio::time::sleep(ACCEPT_BACKOFF).await;
                continue;
            }
        };
        let Some((id, conn)) = tracker.admit(limits.max_connections) else {
            // every connection is busy with the service's own work: this one is answered 503,
            // within the slack of descriptors, or closed unanswered beyond it
            if tracker.refusing.fetch_add(1, Ordering::SeqCst) < CLOSING_SLACK {
                let tracker = Arc::clone(&tracker);
                tasks.spawn(async move {
                    refuse(stream, limits.header_timeout).await;
                    tracker.refusing.fetch_sub(1, Ordering::SeqCst);
                });
            } else {
                tracker.refusing.fetch_sub(1, Ordering::SeqCst);
                drop(stream);
            }
            continue;
        };
        let _ = stream.set_nodelay(true);
        let app = app.clone();
        let tracker = Arc::clone(&tracker);
        let mut drain = drain_rx.clone();
        let http = http.clone();
        tasks.spawn(async move {
            let service = {
                let conn = Arc::clone(&conn);
                let tracker = Arc::clone(&tracker);
                let keep_alive = keep_alive_hint(limits.header_timeout);
                hyper::service::service_fn(move |request: Request<Incoming>| {
                    let busy = Busy::new(&conn, &tracker);
                    let request =
                        request.map(|body| Body::new(Receiving::new(body, &conn, &tracker)));
                    let response = app.clone().oneshot(request);
                    let keep_alive = keep_alive.clone();
                    async move {
                        let mut response: Response<Body> = match response.await {
                            Ok(r) => r,
                            Err(never) => match never {},
                        };
                        response.headers_mut().insert(KEEP_ALIVE, keep_alive);
                        // the connection stays busy until the body has been sent
                        Ok::<_, Infallible>(response.map(move |body| {
                            Body::new(body.map_frame(move |frame| {
                                let _busy = &busy;
                                frame
                            }))
                        }))
                    }
                })
            };
            let stream = WatchedStream {
                inner: stream,
                conn: Arc::clone(&conn),
                tracker: Arc::clone(&tracker),
            };
            let connection = http.serve_connection(TokioIo::new(stream), service);
            tokio::pin!(connection);
            tokio::select! {
                served = connection.as_mut() => {
                    if let Err(error) = served {
                        tracing::debug!(%error, "connection ended with an error");
                    }
                }
                () = conn.close.notified() => {}
                () = write_stalled(&conn.blocked_since_ms, &tracker, limits.write_timeout) => {
                    tracing::info!(
                        write_timeout_ms = u64::try_from(limits.write_timeout.as_millis())
                            .unwrap_or(u64::MAX),
                        "closing a connection whose client stopped reading its response"
                    );
                }
                _ = drain.changed() => {
                    connection.as_mut().graceful_shutdown();
                    let _ = connection.as_mut().await;
                }
            }
            tracker.remove(id);
        });
    }
    drop(listener);
    let _ = drain_tx.send(true);
    let drained = tokio::time::timeout(limits.drain, async {
        while tasks.join_next().await.is_some() {}
    })
    .await;
    if drained.is_err() {
        tracing::warn!(
            open = tasks.len(),
            "closing connections whose requests did not finish"
        );
        tasks.shutdown().await;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_the_limit_the_longest_idle_connection_is_closed_and_busy_ones_are_kept() {
        let tracker = Arc::new(Tracker::new());
        let (a, conn_a) = tracker.admit(2).unwrap();
        let (_b, conn_b) = tracker.admit(2).unwrap();
        conn_a.idle_since_ms.store(5, Ordering::SeqCst);
        conn_b.idle_since_ms.store(9, Ordering::SeqCst);
        // the third replaces a, the longest idle
        let (_c, conn_c) = tracker.admit(2).unwrap();
        assert!(tracker.lock().open[&a].closing.load(Ordering::SeqCst));
        // a's socket counts until its task ends
        assert_eq!(tracker.sockets(), 3);
        tracker.remove(a);
        assert_eq!(tracker.sockets(), 2);
        // with both busy, a fourth is refused
        let _busy_b = Busy::new(&conn_b, &tracker);
        let _busy_c = Busy::new(&conn_c, &tracker);
        assert!(tracker.admit(2).is_none());
        assert_eq!(tracker.sockets(), 2);
        assert_eq!(tracker.lock().closing, 0);
    }

    #[test]
    fn when_all_are_busy_the_one_longest_waiting_on_its_client_is_closed() {
        // a tracker opened 10 s ago, so that waits of seconds can be stated
        let tracker = Arc::new(Tracker {
            epoch: Instant::now() - Duration::from_secs(10),
            ..Tracker::new()
        });
        let (long_poll, conn_a) = tracker.admit(3).unwrap();
        let (body, conn_b) = tracker.admit(3).unwrap();
        let (reader, conn_c) = tracker.admit(3).unwrap();
        let _busy = [&conn_a, &conn_b, &conn_c].map(|c| Busy::new(c, &tracker));
        let now = tracker.now_ms();
        // a body arriving for 2 s, a response unread for 1 s; the long-poll waits on the service
        conn_b
            .receiving_since_ms
            .store(now - 2000, Ordering::SeqCst);
        conn_c.blocked_since_ms.store(now - 1000, Ordering::SeqCst);
        let closing = |id: u64| tracker.lock().open[&id].closing.load(Ordering::SeqCst);
        let (_d, conn_d) = tracker.admit(3).unwrap();
        assert!(closing(body) && !closing(reader) && !closing(long_poll));
        let _busy_d = Busy::new(&conn_d, &tracker);
        let (_e, conn_e) = tracker.admit(3).unwrap();
        assert!(closing(reader) && !closing(long_poll));
        // a write blocked for less than CLIENT_WAIT_MS is a transfer's pause, not a slow client
        let _busy_e = Busy::new(&conn_e, &tracker);
        conn_d
            .blocked_since_ms
            .store(tracker.now_ms(), Ordering::SeqCst);
        assert!(tracker.admit(3).is_none());
        assert!(!closing(long_poll));
    }

    #[test]
    fn the_cap_stays_below_the_open_file_limit() {
        let (cap, soft) = connection_cap(usize::MAX);
        if let Some(soft) = soft {
            assert!((cap as u64) < soft, "{cap} of {soft}");
        }
        assert_eq!(connection_cap(3).0, 3.min(cap));
    }
}
