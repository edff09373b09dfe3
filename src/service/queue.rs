//! The analyses table is the durable queue: a submission is committed before `202` is sent, and
//! workers claim rows with a lease.
//!
//! **Leases.** A claim sets `status = 'running'`, `lease_owner` (the process's instance id) and
//! `lease_expires_at` (epoch ms); the owner's heartbeat ([`renew`]) pushes the expiry forward.
//! A claimable row is `queued`, or `running` with an expired lease (its owner died). Every
//! write that ends a run is guarded by `lease_owner`, so a process that lost its lease cannot
//! overwrite the work of the one that took it over. A row whose run was interrupted
//! [`MAX_ATTEMPTS`] times by a dead owner is given up (an input that takes the process down must
//! not crash it forever).
//!
//! **Order.** Candidates are taken by `created_at + estimated_ms`: shortest estimate first,
//! aged by waiting time (a row waits at most its estimate longer than one submitted at the same
//! time; FIFO among equal estimates). A worker may be restricted to estimates up to a threshold
//! (the service reserves one for small analyses).
//!
//! **Several instances** (PostgreSQL). Every statement is plain SQL with `$n` parameters that
//! both engines run; on PostgreSQL the claim's candidate select adds `FOR UPDATE SKIP LOCKED`
//! (two instances never wait on, nor both take, one row) and the guarded UPDATE stays as is. A
//! live instance's lease is never taken over (its heartbeat keeps `lease_expires_at` ahead of
//! every clock that compares it, up to the clock skew between hosts, which must stay well below
//! the lease's lifetime); a dead one's is claimable once it expires. Results are shared through
//! `results.input_hash` (`ON CONFLICT DO NOTHING`: the first stored wins, and both are the same
//! bytes), and an idempotency key is the primary key of `idempotency_keys`, checked and inserted
//! under the submission lock of [`super::db::begin_serialised`].

use sqlx::Row;

use super::db::{Backend, Conn, DbRow, Pool};

/// An analysis's lifecycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Queued,
    Running,
    Succeeded,
    Failed,
    Cancelled,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Queued => "queued",
            Self::Running => "running",
            Self::Succeeded => "succeeded",
            Self::Failed => "failed",
            Self::Cancelled => "cancelled",
        }
    }

    fn parse(s: &str) -> Result<Self, sqlx::Error> {
        Ok(match s {
            "queued" => Self::Queued,
            "running" => Self::Running,
            "succeeded" => Self::Succeeded,
            "failed" => Self::Failed,
            "cancelled" => Self::Cancelled,
            other => {
                return Err(sqlx::Error::Decode(
                    format!("unknown analysis status {other:?}").into(),
                ));
            }
        })
    }

    pub fn is_terminal(self) -> bool {
        matches!(self, Self::Succeeded | Self::Failed | Self::Cancelled)
    }
}

/// One analysis as stored (without its document).
#[derive(Debug, Clone)]
pub struct AnalysisRow {
    pub id: String,
    pub kind: String,
    pub status: Status,
    pub input_hash: String,
    pub points_total: i64,
    pub points_done: i64,
    pub attempts: i64,
    pub cancel_requested: bool,
    pub reused_result: bool,
    pub error: Option<String>,
    pub created_at: i64,
    pub started_at: Option<i64>,
    pub finished_at: Option<i64>,
    /// A stored result with flutter onsets exists for this input.
    pub has_onsets: bool,
}

const ROW_COLUMNS: &str = "id, kind, status, input_hash, points_total, points_done, attempts, \
     cancel_requested, reused_result, error, created_at, started_at, finished_at, \
     (SELECT COUNT(*) FROM results r \
      WHERE r.input_hash = analyses.input_hash AND r.onsets_json IS NOT NULL) AS has_onsets";

impl AnalysisRow {
    fn from_row(row: &DbRow) -> Result<Self, sqlx::Error> {
        Ok(Self {
            id: row.try_get("id")?,
            kind: row.try_get("kind")?,
            status: Status::parse(row.try_get("status")?)?,
            input_hash: row.try_get("input_hash")?,
            points_total: row.try_get("points_total")?,
            points_done: row.try_get("points_done")?,
            attempts: row.try_get("attempts")?,
            cancel_requested: row.try_get::<i64, _>("cancel_requested")? != 0,
            reused_result: row.try_get::<i64, _>("reused_result")? != 0,
            error: row.try_get("error")?,
            created_at: row.try_get("created_at")?,
            started_at: row.try_get("started_at")?,
            finished_at: row.try_get("finished_at")?,
            has_onsets: row.try_get::<i64, _>("has_onsets")? > 0,
        })
    }
}

/// A validated submission.
#[derive(Debug, Clone)]
pub struct NewAnalysis {
    pub id: String,
    pub kind: String,
    /// The resolved document, canonical JSON: what the worker runs (not stored for a row that
    /// reuses a result: [`stored_document`]).
    pub document: String,
    pub input_hash: String,
    pub points_total: i64,
    pub created_at: i64,
    /// The admission estimate of its computing time [ms] (0 when the engine gives none).
    pub estimated_ms: i64,
}

/// An `Idempotency-Key` and the hash of the request it came with.
#[derive(Debug, Clone)]
pub struct IdempotencyKey {
    pub key: String,
    pub request_hash: String,
}

#[derive(Debug)]
pub enum SubmitOutcome {
    /// A new analysis: queued, or already succeeded by reusing a stored result.
    Created(AnalysisRow),
    /// The idempotency key was seen with the same request: its analysis.
    Replayed(AnalysisRow),
    /// The idempotency key was seen with a different request.
    KeyReused,
    /// The queue holds `capacity` unfinished analyses.
    QueueFull,
}

async fn row_by_id(conn: &mut Conn, id: &str) -> Result<Option<AnalysisRow>, sqlx::Error> {
    let sql = sqlx::AssertSqlSafe(format!("SELECT {ROW_COLUMNS} FROM analyses WHERE id = $1"));
    sqlx::query(sql)
        .bind(id)
        .fetch_optional(&mut *conn)
        .await?
        .as_ref()
        .map(AnalysisRow::from_row)
        .transpose()
}

/// The analysis a key was first used for, and whether the request matches.
pub async fn lookup_key(
    pool: &Pool,
    key: &IdempotencyKey,
) -> Result<Option<SubmitOutcome>, sqlx::Error> {
    let mut conn = pool.acquire().await?;
    lookup_key_on(&mut conn, key).await
}

async fn lookup_key_on(
    conn: &mut Conn,
    key: &IdempotencyKey,
) -> Result<Option<SubmitOutcome>, sqlx::Error> {
    let found = sqlx::query(
        "SELECT analysis_id, request_hash FROM idempotency_keys WHERE idempotency_key = $1",
    )
    .bind(&key.key)
    .fetch_optional(&mut *conn)
    .await?;
    let Some(found) = found else {
        return Ok(None);
    };
    let request_hash: String = found.try_get("request_hash")?;
    if request_hash != key.request_hash {
        return Ok(Some(SubmitOutcome::KeyReused));
    }
    let id: String = found.try_get("analysis_id")?;
    Ok(row_by_id(conn, &id).await?.map(SubmitOutcome::Replayed))
}

/// The document a new row stores: none for a row that reuses a stored result. Such a row never
/// runs, and its result (keyed by the input's hash) already holds what the document computes;
/// storing the resolved document again would let a small request that references a large
/// stored definition grow the database by the definition's size each time it is repeated.
pub fn stored_document(new: &NewAnalysis, reused: bool) -> &str {
    if reused { "" } else { &new.document }
}

/// Whether an input's result is stored already (a new row with that input reuses it).
async fn is_reusable(conn: &mut Conn, input_hash: &str) -> Result<bool, sqlx::Error> {
    Ok(
        sqlx::query("SELECT 1 AS present FROM results WHERE input_hash = $1")
            .bind(input_hash)
            .fetch_optional(&mut *conn)
            .await?
            .is_some(),
    )
}

/// The rows one submission creates, as [`insert_rows`] decided them.
pub struct Inserted {
    /// Whether each row reused a stored result (in the order given).
    pub reused: Vec<bool>,
}

/// The one way an analysis row is created, for `POST /v1/analyses` and every member of a
/// study alike: the queue's capacity is checked for all the rows of the submission at once, then
/// each is inserted (queued, or succeeded at once when its result is stored). Every row counts:
/// one that reuses a stored result too, so that a flood of repeats is held by the same cap as a
/// flood of new work, not only by the size quota. Runs in the caller's transaction, under
/// the submission lock of [`super::db::begin_serialised`]; `None` when the queue has no room
/// (nothing is written).
pub async fn insert_rows(
    tx: &mut Conn,
    rows: &[&NewAnalysis],
    capacity: u32,
) -> Result<Option<Inserted>, sqlx::Error> {
    let unfinished: i64 =
        sqlx::query("SELECT COUNT(*) AS n FROM analyses WHERE status IN ('queued', 'running')")
            .fetch_one(&mut *tx)
            .await?
            .try_get("n")?;
    let wanted = unfinished.saturating_add(i64::try_from(rows.len()).unwrap_or(i64::MAX));
    if wanted > i64::from(capacity) {
        return Ok(None);
    }
    let mut reused = Vec::with_capacity(rows.len());
    for new in rows {
        let reusable = is_reusable(tx, &new.input_hash).await?;
        let (status, at) = if reusable {
            (Status::Succeeded, Some(new.created_at))
        } else {
            (Status::Queued, None)
        };
        sqlx::query(
            "INSERT INTO analyses (id, kind, status, document, input_hash, points_total, \
             points_done, reused_result, created_at, started_at, finished_at, estimated_ms) \
             VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12)",
        )
        .bind(&new.id)
        .bind(&new.kind)
        .bind(status.as_str())
        .bind(stored_document(new, reusable))
        .bind(&new.input_hash)
        .bind(new.points_total)
        .bind(if reusable { new.points_total } else { 0 })
        .bind(i64::from(reusable))
        .bind(new.created_at)
        .bind(at)
        .bind(at)
        .bind(new.estimated_ms.max(0))
        .execute(&mut *tx)
        .await?;
        reused.push(reusable);
    }
    Ok(Some(Inserted { reused }))
}

/// Commits a submission: the idempotency key check and the row ([`insert_rows`]: the
/// capacity check, result reuse and the insert) happen in one write transaction.
pub async fn submit(
    pool: &Pool,
    new: NewAnalysis,
    key: Option<&IdempotencyKey>,
    capacity: u32,
) -> Result<SubmitOutcome, sqlx::Error> {
    // one submission at a time, on every instance (see `begin_serialised`)
    let mut tx = super::db::begin_serialised(pool).await?;
    if let Some(key) = key
        && let Some(outcome) = lookup_key_on(&mut tx, key).await?
    {
        tx.rollback().await?;
        return Ok(outcome);
    }
    if insert_rows(&mut tx, &[&new], capacity).await?.is_none() {
        tx.rollback().await?;
        return Ok(SubmitOutcome::QueueFull);
    }
    if let Some(key) = key {
        sqlx::query(
            "INSERT INTO idempotency_keys (idempotency_key, request_hash, analysis_id, created_at) \
             VALUES ($1, $2, $3, $4)",
        )
        .bind(&key.key)
        .bind(&key.request_hash)
        .bind(&new.id)
        .bind(new.created_at)
        .execute(&mut *tx)
        .await?;
    }
    let row = row_by_id(&mut tx, &new.id)
        .await?
        .ok_or(sqlx::Error::RowNotFound)?;
    tx.commit().await?;
    Ok(SubmitOutcome::Created(row))
}

/// One analysis by id.
pub async fn get(pool: &Pool, id: &str) -> Result<Option<AnalysisRow>, sqlx::Error> {
    let mut conn = pool.acquire().await?;
    row_by_id(&mut conn, id).await
}

/// Newest first; `before` is the id of the last analysis of the previous page.
pub async fn list(
    pool: &Pool,
    before: Option<&str>,
    limit: i64,
) -> Result<Vec<AnalysisRow>, sqlx::Error> {
    let rows = match before {
        Some(before) => {
            let sql = sqlx::AssertSqlSafe(format!(
                "SELECT {ROW_COLUMNS} FROM analyses WHERE id < $1 ORDER BY id DESC LIMIT $2"
            ));
            sqlx::query(sql)
                .bind(before)
                .bind(limit)
                .fetch_all(pool)
                .await?
        }
        None => {
            let sql = sqlx::AssertSqlSafe(format!(
                "SELECT {ROW_COLUMNS} FROM analyses ORDER BY id DESC LIMIT $1"
            ));
            sqlx::query(sql).bind(limit).fetch_all(pool).await?
        }
    };
    rows.iter().map(AnalysisRow::from_row).collect()
}

/// A claimed analysis, now `running` on this worker.
#[derive(Debug, Clone)]
pub struct Claimed {
    pub id: String,
    pub document: String,
    pub input_hash: String,
    pub kind: String,
    pub points_total: i64,
    pub estimated_ms: i64,
}

/// Who claims, for how long, and what it may take.
#[derive(Debug, Clone, Copy)]
pub struct Lease<'a> {
    /// The claiming process (`lease_owner`).
    pub instance: &'a str,
    /// The worker within it (the `worker` column, for operators).
    pub worker: &'a str,
    /// How long a claim or renewal holds without a heartbeat [ms].
    pub ttl_ms: i64,
}

/// The condition of a claimable row, with `$1` = now [ms].
const CLAIMABLE: &str =
    "(status = 'queued' OR (status = 'running' AND COALESCE(lease_expires_at, 0) < $1))";

/// Claims the claimable analysis first in order (see the module documentation) whose estimate
/// is at most `max_estimated_ms` (`None`: any), for `lease`.
///
/// Rows of dead owners that have used up their attempts fail first. The start time is read
/// after the row was seen committed, so it never precedes the row's `created_at` (nor, on the
/// same worker, the end of its previous run). Two workers that pick the same row race on the
/// guarded UPDATE; the loser looks again.
pub async fn claim(
    pool: &Pool,
    lease: Lease<'_>,
    max_estimated_ms: Option<i64>,
) -> Result<Option<Claimed>, sqlx::Error> {
    abandon_exhausted(pool, super::time::now_ms()).await?;
    let backend = Backend::of(pool);
    loop {
        // PostgreSQL: the candidate is locked until the claim commits, and a row another
        // instance's claim has locked is skipped rather than waited for
        let lock = match backend {
            Backend::Postgres => " FOR UPDATE SKIP LOCKED",
            Backend::Sqlite => "",
        };
        let select = sqlx::AssertSqlSafe(format!(
            "SELECT id FROM analyses WHERE {CLAIMABLE} AND estimated_ms <= $2 \
             ORDER BY created_at + estimated_ms, id LIMIT 1{lock}"
        ));
        // SQLite: the write lock up front, as the claim writes what it read
        let mut tx = super::db::begin_immediate(pool).await?;
        let candidate = sqlx::query(select)
            .bind(super::time::now_ms())
            .bind(max_estimated_ms.unwrap_or(i64::MAX))
            .fetch_optional(&mut *tx)
            .await?;
        let Some(candidate) = candidate else {
            tx.rollback().await?;
            return Ok(None);
        };
        let id: String = candidate.try_get("id")?;
        let now = super::time::now_ms();
        let update = sqlx::AssertSqlSafe(format!(
            "UPDATE analyses SET status = 'running', started_at = $1, worker = $3, \
             lease_owner = $4, lease_expires_at = $5, points_done = 0, attempts = attempts + 1 \
             WHERE id = $2 AND {CLAIMABLE} \
             RETURNING id, document, input_hash, kind, points_total, estimated_ms"
        ));
        let row = sqlx::query(update)
            .bind(now)
            .bind(&id)
            .bind(lease.worker)
            .bind(lease.instance)
            .bind(now.saturating_add(lease.ttl_ms))
            .fetch_optional(&mut *tx)
            .await?;
        tx.commit().await?;
        if let Some(r) = row {
            return Ok(Some(Claimed {
                id: r.try_get("id")?,
                document: r.try_get("document")?,
                input_hash: r.try_get("input_hash")?,
                kind: r.try_get("kind")?,
                points_total: r.try_get("points_total")?,
                estimated_ms: r.try_get("estimated_ms")?,
            }));
        }
    }
}

/// Fails the rows whose lease expired after [`MAX_ATTEMPTS`] claims: each claim's owner died
/// while running it. Answers how many.
async fn abandon_exhausted(pool: &Pool, now: i64) -> Result<u64, sqlx::Error> {
    let abandoned = sqlx::query(
        "UPDATE analyses SET status = 'failed', finished_at = $1, error = $2, lease_owner = NULL, \
         lease_expires_at = NULL \
         WHERE status = 'running' AND COALESCE(lease_expires_at, 0) < $1 AND attempts >= $3",
    )
    .bind(now)
    .bind(format!(
        "quarantined: the process running this analysis ended {MAX_ATTEMPTS} times while it \
         ran (killed, or out of memory), so it is not run again; ask for fewer points, modes \
         or strips"
    ))
    .bind(MAX_ATTEMPTS)
    .execute(pool)
    .await?
    .rows_affected();
    if abandoned > 0 {
        tracing::warn!(
            quarantined = abandoned,
            "quarantined analyses whose runs ended their process twice"
        );
    }
    Ok(abandoned)
}

/// One of this instance's running analyses as the heartbeat sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Held {
    pub id: String,
    /// A client asked (perhaps through another instance) to cancel it.
    pub cancel_requested: bool,
}

/// The heartbeat: extends every lease `instance` holds to `now + ttl_ms` and answers the rows it
/// still holds (a row missing from the answer was lost, or finished).
pub async fn renew(
    pool: &Pool,
    instance: &str,
    now: i64,
    ttl_ms: i64,
) -> Result<Vec<Held>, sqlx::Error> {
    let rows = sqlx::query(
        "UPDATE analyses SET lease_expires_at = $2 \
         WHERE lease_owner = $1 AND status = 'running' RETURNING id, cancel_requested",
    )
    .bind(instance)
    .bind(now.saturating_add(ttl_ms))
    .fetch_all(pool)
    .await?;
    rows.iter()
        .map(|r| {
            Ok(Held {
                id: r.try_get("id")?,
                cancel_requested: r.try_get::<i64, _>("cancel_requested")? != 0,
            })
        })
        .collect()
}

/// At start-up of the process that holds the database's file lock ([`super::db::open`]): no
/// other process can be alive, so every `running` row's owner is dead and its lease is expired
/// now instead of at its expiry (the ordinary claim then takes it, counting the attempt).
/// Answers how many. Not for a shared database server, where only expiry frees a lease.
pub async fn expire_orphaned_leases(pool: &Pool) -> Result<u64, sqlx::Error> {
    Ok(sqlx::query(
        "UPDATE analyses SET lease_expires_at = 0, lease_owner = NULL WHERE status = 'running'",
    )
    .execute(pool)
    .await?
    .rows_affected())
}

/// Writes the progress of a running analysis; answers whether a cancel was requested (by this
/// or another instance).
pub async fn set_progress(
    pool: &Pool,
    id: &str,
    done: i64,
    total: i64,
) -> Result<bool, sqlx::Error> {
    let row = sqlx::query(
        "UPDATE analyses SET points_done = $2, points_total = $3 \
         WHERE id = $1 AND status = 'running' RETURNING cancel_requested",
    )
    .bind(id)
    .bind(done)
    .bind(total)
    .fetch_optional(pool)
    .await?;
    Ok(match row {
        Some(r) => r.try_get::<i64, _>("cancel_requested")? != 0,
        None => false,
    })
}

/// A finished run's serialised output.
#[derive(Debug, Clone)]
pub struct StoredResult<'a> {
    pub kind: &'a str,
    pub json: &'a str,
    pub csv: &'a str,
    pub onsets: Option<&'a str>,
    pub svg: &'a str,
}

/// Stores the result (shared by every analysis with the same input) and marks the analysis
/// succeeded, in one transaction.
pub async fn succeed(
    pool: &Pool,
    id: &str,
    instance: &str,
    input_hash: &str,
    result: StoredResult<'_>,
    now: i64,
) -> Result<(), sqlx::Error> {
    let mut tx = super::db::begin_immediate(pool).await?;
    sqlx::query(
        "INSERT INTO results (input_hash, kind, output_json, output_csv, onsets_json, output_svg, \
         created_at, output_json_sha256, output_csv_sha256, onsets_json_sha256, \
         output_svg_sha256) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11) \
         ON CONFLICT (input_hash) DO NOTHING",
    )
    .bind(input_hash)
    .bind(result.kind)
    .bind(result.json)
    .bind(result.csv)
    .bind(result.onsets)
    .bind(result.svg)
    .bind(now)
    // checksums verified on every read (integrity.rs)
    .bind(super::digest::sha256_hex(result.json.as_bytes()))
    .bind(super::digest::sha256_hex(result.csv.as_bytes()))
    .bind(
        result
            .onsets
            .map(|o| super::digest::sha256_hex(o.as_bytes())),
    )
    .bind(super::digest::sha256_hex(result.svg.as_bytes()))
    .execute(&mut *tx)
    .await?;
    sqlx::query(
        "UPDATE analyses SET status = 'succeeded', finished_at = $2, points_done = points_total, \
         lease_owner = NULL, lease_expires_at = NULL \
         WHERE id = $1 AND status = 'running' AND lease_owner = $3",
    )
    .bind(id)
    .bind(now)
    .bind(instance)
    .execute(&mut *tx)
    .await?;
    tx.commit().await
}

/// Marks a running analysis `failed` or `cancelled`, with the progress it had reached
/// (`points`: done, total), which the row's periodic progress may trail.
/// The most bytes of an analysis's stored error. It is answered with every read of the
/// analysis (each poll, each long-poll), and a failure's message may quote what it failed on.
pub const MAX_ERROR_BYTES: usize = 4096;

/// `error` within [`MAX_ERROR_BYTES`]: cut at a character boundary, saying how long it was.
pub fn bounded_error(error: &str) -> std::borrow::Cow<'_, str> {
    if error.len() <= MAX_ERROR_BYTES {
        return error.into();
    }
    let note = format!(" … (cut: {} bytes in all)", error.len());
    let mut end = MAX_ERROR_BYTES - note.len();
    while !error.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}{note}", &error[..end]).into()
}

pub async fn finish_unsuccessfully(
    pool: &Pool,
    id: &str,
    instance: &str,
    status: Status,
    error: Option<&str>,
    now: i64,
    points: (i64, i64),
) -> Result<(), sqlx::Error> {
    sqlx::query(
        "UPDATE analyses SET status = $2, error = $3, finished_at = $4, lease_owner = NULL, \
         lease_expires_at = NULL, points_done = $6, points_total = $7 \
         WHERE id = $1 AND status = 'running' AND lease_owner = $5",
    )
    .bind(id)
    .bind(status.as_str())
    .bind(error.map(|e| bounded_error(e).into_owned()))
    .bind(now)
    .bind(instance)
    .bind(points.0)
    .bind(points.1)
    .execute(pool)
    .await?;
    Ok(())
}

/// Puts a running analysis interrupted by shutdown back in the queue and releases its lease
/// (the attempt does not count: it was not the analysis's fault).
pub async fn requeue(pool: &Pool, id: &str, instance: &str) -> Result<(), sqlx::Error> {
    sqlx::query(
        "UPDATE analyses SET status = 'queued', started_at = NULL, points_done = 0, worker = NULL, \
         lease_owner = NULL, lease_expires_at = NULL, attempts = attempts - 1 \
         WHERE id = $1 AND status = 'running' AND lease_owner = $2",
    )
    .bind(id)
    .bind(instance)
    .execute(pool)
    .await?;
    Ok(())
}

/// Shutdown after the grace period: every run `instance` still holds goes back to the queue
/// (as [`requeue`] does for one). Answers how many.
pub async fn requeue_all(pool: &Pool, instance: &str) -> Result<u64, sqlx::Error> {
    Ok(sqlx::query(
        "UPDATE analyses SET status = 'queued', started_at = NULL, points_done = 0, worker = NULL, \
         lease_owner = NULL, lease_expires_at = NULL, attempts = attempts - 1 \
         WHERE status = 'running' AND lease_owner = $1",
    )
    .bind(instance)
    .execute(pool)
    .await?
    .rows_affected())
}

/// How many claims may end in the death of their owner before the analysis is quarantined
/// (failed, never claimed again): once may be a host's failure (its run goes to another
/// instance, or to the restart); twice, the document itself is the likely cause, and running
/// it a third time would take a third process down.
pub const MAX_ATTEMPTS: i64 = 2;

#[derive(Debug)]
pub enum CancelOutcome {
    /// It was queued and is now cancelled.
    Cancelled(AnalysisRow),
    /// It is running; the worker stops at the next point.
    Requested(AnalysisRow),
    /// It had already finished.
    AlreadyFinished(AnalysisRow),
    NotFound,
}

/// The `error` of an analysis a client cancelled, queued or running alike.
pub const CANCELLED_BY_CLIENT: &str = "cancelled by a client";

pub async fn cancel(pool: &Pool, id: &str, now: i64) -> Result<CancelOutcome, sqlx::Error> {
    let mut tx = super::db::begin_immediate(pool).await?;
    let queued = sqlx::query(
        "UPDATE analyses SET status = 'cancelled', cancel_requested = 1, finished_at = $2, \
         error = $3 WHERE id = $1 AND status = 'queued'",
    )
    .bind(id)
    .bind(now)
    .bind(CANCELLED_BY_CLIENT)
    .execute(&mut *tx)
    .await?
    .rows_affected();
    let running = if queued == 0 {
        sqlx::query("UPDATE analyses SET cancel_requested = 1 WHERE id = $1 AND status = 'running'")
            .bind(id)
            .execute(&mut *tx)
            .await?
            .rows_affected()
    } else {
        0
    };
    let row = row_by_id(&mut tx, id).await?;
    tx.commit().await?;
    Ok(match row {
        None => CancelOutcome::NotFound,
        Some(row) if queued > 0 => CancelOutcome::Cancelled(row),
        Some(row) if running > 0 => CancelOutcome::Requested(row),
        Some(row) => CancelOutcome::AlreadyFinished(row),
    })
}

/// Which stored form of a result to read.
#[derive(Debug, Clone, Copy)]
pub enum ResultForm {
    Json,
    Csv,
    Onsets,
    Svg,
}

/// One stored form of the result for `input_hash`; `Some(None)` when the result exists but has
/// no onsets.
pub async fn result(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<String>>, sqlx::Error> {
    let sql = match form {
        ResultForm::Json => "SELECT output_json AS body FROM results WHERE input_hash = $1",
        ResultForm::Csv => "SELECT output_csv AS body FROM results WHERE input_hash = $1",
        ResultForm::Onsets => "SELECT onsets_json AS body FROM results WHERE input_hash = $1",
        ResultForm::Svg => "SELECT output_svg AS body FROM results WHERE input_hash = $1",
    };
    sqlx::query(sql)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
        .map(|r| r.try_get::<Option<String>, _>("body"))
        .transpose()
}

/// Counts by status, for readiness and metrics.
pub async fn counts(pool: &Pool) -> Result<Vec<(String, i64)>, sqlx::Error> {
    let rows = sqlx::query("SELECT status, COUNT(*) AS n FROM analyses GROUP BY status")
        .fetch_all(pool)
        .await?;
    rows.iter()
        .map(|r| Ok((r.try_get("status")?, r.try_get("n")?)))
        .collect()
}
