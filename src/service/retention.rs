//! Retention and the size quota: the database stays bounded however many analyses are
//! submitted.
//!
//! - **Age.** A finished analysis (succeeded, failed or cancelled) is deleted `retention` after it
//!   finished, with its idempotency keys and its stored result (unless another analysis with the
//!   same input still refers to it). A background task runs every `retention_interval`.
//! - **Quota.** On SQLite the database's content is `(page_count - freelist_count) x page_size`
//!   (pages in use; SQLite reuses freed pages, so the file stops growing at about the quota). On
//!   PostgreSQL it is the stored size (`pg_column_size`, after compression) of what grows with
//!   use: the results' four forms, the analyses' documents, the stored blades' and rotors'
//!   definitions and the studies' variants and axes. Not `pg_database_size`: a
//!   DELETE there leaves dead tuples whose space is reused but never returned, so the size would
//!   not fall after an eviction and every finished analysis would be evicted; measured by live
//!   rows, eviction stops at the target and (with autovacuum reusing the space) the database
//!   stops growing at about the quota plus PostgreSQL's own overhead. When it
//!   exceeds `quota_bytes` the oldest finished analyses are evicted, as above, in batches of
//!   [`EVICTION_BATCH`], until it is below [`QUOTA_TARGET`] of the quota; when nothing finished is
//!   left to evict, new work is answered `507 storage-full` with `Retry-After` (the queue's own
//!   analyses then finish and become evictable). The check runs before every write of new work,
//!   counting what that write adds ([`ensure_room`]), and in the background task.
//! - **DELETE** of a succeeded or failed analysis removes it the same way at once.
//!
//! Unfinished analyses (queued, running) and stored blades and rotors are never deleted.

use std::sync::Arc;

use sqlx::Row;

use super::db::{self, Backend, Conn, Pool};

use super::problem::{Kind, Problem};
use super::state::Shared;
use super::storage::STORAGE_RETRY_AFTER_S;
use super::time::now_ms;

/// Analyses deleted in one transaction (short enough not to hold the write lock for long).
pub const EVICTION_BATCH: i64 = 200;

/// Eviction stops below this fraction of the quota, so that it does not run on every
/// submission once the quota is reached.
pub const QUOTA_TARGET: f64 = 0.9;

/// The quota's measure of the database's content, in bytes (SQLite: its pages in use;
/// PostgreSQL: the stored size of results and documents, see the module's doc).
///
/// One statement, so that the numbers come from one snapshot, read with `fetch_all`: a
/// statement left unfinished (as `fetch_one` leaves it) keeps its read transaction open, and
/// the pooled connection would go on seeing that old snapshot.
pub async fn used_bytes(pool: &Pool) -> Result<u64, sqlx::Error> {
    let sql = match Backend::of(pool) {
        Backend::Sqlite => {
            "SELECT (p.page_count - f.freelist_count) * s.page_size AS used \
             FROM pragma_page_count() AS p, pragma_freelist_count() AS f, pragma_page_size() AS s"
        }
        // pg_column_size of a TOASTed value is its stored (compressed) size, read from the
        // pointer without fetching the value; SUM of integers is a BIGINT
        Backend::Postgres => {
            "SELECT \
             (SELECT COALESCE(SUM(pg_column_size(output_json) + pg_column_size(output_csv) \
                 + COALESCE(pg_column_size(onsets_json), 0) \
                 + COALESCE(pg_column_size(output_svg), 0)), 0) FROM results) \
             + (SELECT COALESCE(SUM(pg_column_size(document)), 0) FROM analyses) \
             + (SELECT COALESCE(SUM(pg_column_size(definition)), 0) FROM blades) \
             + (SELECT COALESCE(SUM(pg_column_size(definition)), 0) FROM rotors) \
             + (SELECT COALESCE(SUM(pg_column_size(variant)), 0) FROM study_members) \
             + (SELECT COALESCE(SUM(pg_column_size(axes)), 0) FROM studies) AS used"
        }
    };
    let rows = sqlx::query(sql).fetch_all(pool).await?;
    let used: i64 = rows
        .first()
        .ok_or(sqlx::Error::RowNotFound)?
        .try_get("used")?;
    Ok(u64::try_from(used).unwrap_or(0))
}

/// Deletes the analyses `ids` with their idempotency keys and the results no other analysis
/// refers to. Runs inside the caller's transaction.
async fn delete_ids(tx: &mut Conn, ids: &[(String, String)]) -> Result<(), sqlx::Error> {
    for (id, input_hash) in ids {
        sqlx::query("DELETE FROM idempotency_keys WHERE analysis_id = $1")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        sqlx::query("DELETE FROM analyses WHERE id = $1")
            .bind(id)
            .execute(&mut *tx)
            .await?;
        sqlx::query(
            "DELETE FROM results WHERE input_hash = $1 \
             AND NOT EXISTS (SELECT 1 FROM analyses WHERE input_hash = $1)",
        )
        .bind(input_hash)
        .execute(&mut *tx)
        .await?;
    }
    Ok(())
}

/// Deletes up to [`EVICTION_BATCH`] of the oldest finished analyses (finished before
/// `finished_before_ms`, when given); answers how many.
async fn delete_oldest(pool: &Pool, finished_before_ms: Option<i64>) -> Result<usize, sqlx::Error> {
    let mut tx = db::begin_immediate(pool).await?;
    let rows = sqlx::query(
        "SELECT id, input_hash FROM analyses \
         WHERE status IN ('succeeded', 'failed', 'cancelled') AND finished_at < $1 \
         ORDER BY finished_at, id LIMIT $2",
    )
    .bind(finished_before_ms.unwrap_or(i64::MAX))
    .bind(EVICTION_BATCH)
    .fetch_all(&mut *tx)
    .await?;
    let ids = rows
        .iter()
        .map(|r| Ok((r.try_get("id")?, r.try_get("input_hash")?)))
        .collect::<Result<Vec<(String, String)>, sqlx::Error>>()?;
    delete_ids(&mut tx, &ids).await?;
    tx.commit().await?;
    Ok(ids.len())
}

/// Deletes every finished analysis that finished before `before_ms`; answers how many.
pub async fn delete_expired(pool: &Pool, before_ms: i64) -> Result<usize, sqlx::Error> {
    let mut total = 0;
    loop {
        let n = delete_oldest(pool, Some(before_ms)).await?;
        total += n;
        if n < usize::try_from(EVICTION_BATCH).unwrap_or(usize::MAX) {
            return Ok(total);
        }
    }
}

/// Evicts the oldest finished analyses while the content exceeds the quota; answers the bytes
/// in use after and how many were evicted.
pub async fn enforce_quota(pool: &Pool, quota_bytes: u64) -> Result<(u64, usize), sqlx::Error> {
    let mut used = used_bytes(pool).await?;
    if used <= quota_bytes {
        return Ok((used, 0));
    }
    let target = (quota_bytes as f64 * QUOTA_TARGET) as u64;
    let mut evicted = 0;
    while used > target {
        let n = delete_oldest(pool, None).await?;
        evicted += n;
        // measured anew also when nothing was left: a concurrent request may have evicted
        used = used_bytes(pool).await?;
        if n == 0 {
            break;
        }
    }
    if evicted > 0 {
        tracing::info!(
            evicted,
            used_bytes = used,
            quota_bytes,
            "quota: evicted the oldest finished analyses"
        );
    }
    Ok((used, evicted))
}

/// The bytes a row is counted at besides its text: its id, hash, timestamps and the index
/// entries (about 200 bytes on both engines), so that rows with no document (a reused result)
/// count too.
pub const ROW_OVERHEAD_BYTES: u64 = 256;

/// A typical submission's writes: a quota with less room than this left is full for every
/// client, and readiness says so.
pub const SMALL_SUBMISSION_BYTES: u64 = 64 * 1024;

/// What a submission writes, as the quota counts it: the texts of its rows and
/// [`ROW_OVERHEAD_BYTES`] per row.
pub fn incoming_bytes<'a>(texts: impl IntoIterator<Item = &'a str>) -> u64 {
    texts.into_iter().fold(0u64, |sum, text| {
        sum.saturating_add(text.len() as u64)
            .saturating_add(ROW_OVERHEAD_BYTES)
    })
}

/// Before new work is written: room on the file system, the same database file, and room within
/// the quota for the `incoming` bytes it writes (evicting the oldest finished analyses if need
/// be). Every path that creates rows (an analysis, a study and its members, a stored
/// definition) calls it with what it is about to write, so that the quota holds after the
/// write, not only before it.
pub async fn ensure_room(shared: &Shared, incoming: u64) -> Result<(), Problem> {
    shared.storage.check_writable()?;
    let quota = shared.config.quota_bytes;
    // Readiness is told only when the database cannot take a small submission either: a
    // request too large for what is left is that request's refusal, and must not take the
    // instance out of its load balancer for every other client.
    let storage_full = |detail: String, for_everyone: bool| {
        if for_everyone {
            shared.storage.note_failure(&detail);
        }
        Problem::new(Kind::StorageFull, detail).retry_after(STORAGE_RETRY_AFTER_S)
    };
    if incoming > quota {
        return Err(storage_full(
            format!(
                "this request writes about {incoming} bytes, more than the database's quota of \
                 {quota}"
            ),
            false,
        ));
    }
    let (used, _) = enforce_quota(&shared.pool, quota - incoming).await?;
    if used + incoming > quota {
        let for_everyone = used.saturating_add(SMALL_SUBMISSION_BYTES) > quota;
        return Err(storage_full(
            format!(
                "the database holds {used} bytes and this request writes about {incoming} more, \
             above its quota of {quota}, and nothing finished is left to evict; retry when \
             queued analyses have finished"
            ),
            for_everyone,
        ));
    }
    Ok(())
}

/// `DELETE` of a finished analysis: removes a succeeded or failed analysis with its keys and its
/// result (unless shared). Answers whether it removed one.
pub async fn delete_finished(pool: &Pool, id: &str) -> Result<bool, sqlx::Error> {
    let mut tx = db::begin_immediate(pool).await?;
    let row = sqlx::query(
        "SELECT input_hash FROM analyses WHERE id = $1 AND status IN ('succeeded', 'failed')",
    )
    .bind(id)
    .fetch_optional(&mut *tx)
    .await?;
    let Some(row) = row else {
        tx.rollback().await?;
        return Ok(false);
    };
    delete_ids(&mut tx, &[(id.to_string(), row.try_get("input_hash")?)]).await?;
    tx.commit().await?;
    Ok(true)
}

/// The background task: expired analyses and the quota, every `retention_interval`, until the
/// service stops.
pub async fn run(shared: Arc<Shared>) {
    let retention_ms = i64::try_from(shared.config.retention.as_millis()).unwrap_or(i64::MAX);
    while !shared.is_stopping() {
        match delete_expired(&shared.pool, now_ms().saturating_sub(retention_ms)).await {
            Ok(0) => {}
            Ok(n) => tracing::info!(deleted = n, "retention: deleted expired analyses"),
            Err(error) => tracing::warn!(%error, "retention could not run"),
        }
        if let Err(error) = enforce_quota(&shared.pool, shared.config.quota_bytes).await {
            tracing::warn!(%error, "the quota could not be enforced");
        }
        tokio::time::sleep(shared.config.retention_interval).await;
    }
}
