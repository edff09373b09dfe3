//! A stored result's JSON, CSV, SVG or onsets sent from the database in bounded chunks, so that
//! a connection holds one chunk of a large result, not the whole of it.
//!
//! Each chunk is read by its own query (no connection is held between chunks), in chunks of
//! [`chunk_bytes`] bytes (64 KiB, or a sixteenth of the form when that is more, at most
//! [`MAX_CHUNK_BYTES`] and at most the chunks' budget), counted in bytes on both engines:
//!
//! - **SQLite**: `substr(CAST(column AS BLOB), offset, size)`. On a BLOB `substr` counts bytes,
//!   and the bytes are those the text was stored as, so damage that leaves text which is not
//!   UTF-8 is still read (and refused by its checksum).
//! - **PostgreSQL**: `substring(convert_to(column, 'UTF8') FROM offset FOR size)`, a range of
//!   the text's UTF-8 bytes (counting characters would let a chunk of multi-byte text be up to
//!   four times its size).
//!
//! So a chunk is bounded by construction: the database answers at most the bytes asked for, its
//! size was fixed when the stream was opened from the stored length, and a chunk that is
//! longer all the same is refused as a changed result before it is kept. The chunks are
//! consecutive, non-overlapping byte ranges that together cover the column, so their bytes
//! concatenated are the stored text's bytes. A chunk shorter than asked is the last.
//!
//! A result is verified before any status is sent, so that damage is still a 500 naming the
//! analysis: its length in bytes and SHA-256 are computed by one pass over its chunks (SQLite)
//! or by the server in one query (PostgreSQL), and compared with the stored checksum. The
//! sending pass hashes again. A result row is never updated once stored (its insert is `ON
//! CONFLICT DO NOTHING`), but it may be deleted (`DELETE`, retention) between or during the
//! passes: a chunk that is then missing, or bytes that do not match the verified length and
//! checksum, end the stream with an error.
//!
//! The onsets listing is sent the same way. A form stored before checksums has nothing to be
//! verified against: it is measured the same way and, when it is at most one chunk
//! ([`MIN_CHUNK`]), read whole so that its JSON is checked to be JSON
//! ([`integrity::read_result`]); a larger one is streamed like the others (the second pass
//! holds it to the first pass's length and SHA-256), never held whole.

use axum::body::{Body, Bytes};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use futures_util::TryStreamExt;
use sha2::{Digest, Sha256};
use sqlx::Row;

use super::db::{Backend, Pool};
use super::integrity::{self, ReadFailure};
use super::queue::ResultForm;

/// The fewest units (SQLite: bytes; PostgreSQL: characters) of a chunk.
pub const MIN_CHUNK: i64 = 64 * 1024;

/// The most chunks a form is read in (one more when the length is not a multiple).
///
/// Neither engine can start a read in the middle of a stored value: SQLite loads the whole
/// value for `substr`, PostgreSQL decompresses and counts the characters before the offset.
/// Each chunk's query therefore costs time that grows with the length of the whole, and a
/// fixed chunk would make a pass cost time growing with the square of the length (on
/// PostgreSQL about 8 s for a 10 MB CSV in 64 KiB chunks). A bounded number of chunks keeps a
/// pass linear in the length, at most about this many reads of the whole.
pub const MAX_CHUNKS: u64 = 16;

/// The most bytes of a chunk, whatever the form's length: a sixteenth of a 64 MiB form (the
/// default `--max-result-mib`). A longer form is read in more chunks (slower: see
/// [`MAX_CHUNKS`]), never in larger ones.
pub const MAX_CHUNK_BYTES: i64 = 4 << 20;

/// The bytes of each chunk of a form of `len` bytes: at least [`MIN_CHUNK`], few enough chunks
/// ([`MAX_CHUNKS`]) up to [`MAX_CHUNK_BYTES`] each.
pub fn chunk_bytes(len: u64) -> i64 {
    i64::try_from(len.div_ceil(MAX_CHUNKS))
        .unwrap_or(i64::MAX)
        .clamp(MIN_CHUNK, MAX_CHUNK_BYTES)
}

/// A stored form of a result, ready to be sent.
#[derive(Debug)]
pub enum Payload {
    /// Read whole (a result stored before checksums).
    Whole(String),
    /// Verified, to be read again chunk by chunk as it is sent.
    Streamed(Chunks),
}

impl Payload {
    /// No text (a form that is `NOT NULL` and so never absent, answered as an empty one).
    pub fn empty() -> Self {
        Self::Whole(String::new())
    }

    /// The payload with each chunk's query given at most `limit` (the service's request
    /// timeout), after which the stream ends.
    pub fn with_read_limit(self, limit: std::time::Duration) -> Self {
        match self {
            Self::Streamed(chunks) => Self::Streamed(Chunks {
                read_limit: limit,
                ..chunks
            }),
            whole @ Self::Whole(_) => whole,
        }
    }
}

impl IntoResponse for Payload {
    fn into_response(self) -> Response {
        match self {
            Self::Whole(text) => text.into_response(),
            Self::Streamed(chunks) => {
                let len = chunks.len;
                let mut response = Body::from_stream(chunks.into_stream()).into_response();
                // the verified length, so that the response is framed as a whole one was; a
                // stream that then ends short is an incomplete body to the client, never a
                // shorter complete one
                response
                    .headers_mut()
                    .insert(header::CONTENT_LENGTH, HeaderValue::from(len));
                response
            }
        }
    }
}

/// The chunks of one verified form of a result.
#[derive(Debug)]
pub struct Chunks {
    pool: Pool,
    budget: Budget,
    input_hash: String,
    form: ResultForm,
    /// Bytes of each chunk ([`chunk_bytes`], at most the budget).
    size: i64,
    /// Bytes, as verified.
    len: u64,
    sha256: String,
    /// The longest a chunk's query may take (the database's wait, a lock or a pool that has no
    /// connection to give) before the stream ends: the response has begun, so the service's
    /// stall can no longer be a `503`, and a transfer that never ends would hold its
    /// connection for as long as the database stalls.
    read_limit: std::time::Duration,
}

/// A chunk's time limit unless the service sets its own (its request timeout's default).
pub const CHUNK_READ_LIMIT: std::time::Duration = std::time::Duration::from_secs(30);

/// Why a stream ended before its last byte.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    #[error("reading a chunk of the result failed: {0}")]
    Sql(#[from] sqlx::Error),
    #[error("the result was deleted while it was sent")]
    Gone,
    #[error("the result's bytes changed while they were sent")]
    Changed,
    #[error("the database did not answer a chunk of the result within {limit_s} s")]
    Stalled { limit_s: f64 },
}

fn columns(form: ResultForm) -> (&'static str, &'static str) {
    match form {
        ResultForm::Json => ("output_json", "output_json_sha256"),
        ResultForm::Csv => ("output_csv", "output_csv_sha256"),
        ResultForm::Onsets => ("onsets_json", "onsets_json_sha256"),
        ResultForm::Svg => ("output_svg", "output_svg_sha256"),
    }
}

/// SQLite reads a stored value whole to answer `substr` of it (it has no partial read of a
/// column in SQL), so each chunk's query holds the whole form in this process while it runs.
/// One such query at a time: the memory that every reader together holds is then one whole
/// form (at most `--max-result-mib`) plus one chunk per connection, instead of a whole form per
/// pooled connection (measured with 30 stalled readers of a 43 MB JSON, scripts/stalled_readers.sh:
/// 268 MB above the idle server without it). PostgreSQL's copies are in its own processes.
/// The length queries hold it too: `length(CAST(column AS BLOB))` of a `TEXT` column converts,
/// and so reads, the whole value.
static SQLITE_CHUNK_READS: tokio::sync::Semaphore = tokio::sync::Semaphore::const_new(1);

/// The turn of a query that reads a whole stored form (SQLite; none needed on PostgreSQL).
async fn whole_form_read(pool: &Pool) -> Option<tokio::sync::SemaphorePermit<'static>> {
    match Backend::of(pool) {
        // the semaphore is never closed, so `acquire` cannot fail
        Backend::Sqlite => SQLITE_CHUNK_READS.acquire().await.ok(),
        Backend::Postgres => None,
    }
}

/// Chunk `index` (from 0) of `form`, at most `bytes_per_chunk` bytes: `Ok(None)` when the
/// result is not there, `Ok(Some(None))` when it lacks the form.
async fn chunk(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
    index: i64,
    bytes_per_chunk: i64,
) -> Result<Option<Option<Vec<u8>>>, ChunkError> {
    let (column, _) = columns(form);
    let part = match Backend::of(pool) {
        Backend::Sqlite => {
            format!("substr(CAST({column} AS BLOB), CAST($2 AS INTEGER), CAST($3 AS INTEGER))")
        }
        Backend::Postgres => format!(
            "substring(convert_to({column}, 'UTF8') FROM CAST($2 AS INTEGER) \
             FOR CAST($3 AS INTEGER))"
        ),
    };
    // whether the form is there is asked apart from the chunk: SQLite answers an empty BLOB as
    // NULL, which must not read as a missing form
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT {part} AS chunk, CAST(CASE WHEN {column} IS NULL THEN 1 ELSE 0 END AS BIGINT) \
         AS absent FROM results WHERE input_hash = $1"
    ));
    let _one_at_a_time = whole_form_read(pool).await;
    // not a cached statement: SQLite keeps the values a statement computed (the whole stored
    // value `substr` read) until it is run again, so a cached one would hold a whole form on
    // every pooled connection that read a chunk, outside the budget
    let row = sqlx::query(sql)
        .persistent(false)
        .bind(input_hash)
        .bind(index * bytes_per_chunk + 1)
        .bind(bytes_per_chunk)
        .fetch_optional(pool)
        .await?;
    let Some(row) = row else {
        return Ok(None);
    };
    if row.try_get::<i64, _>("absent")? != 0 {
        return Ok(Some(None));
    }
    let bytes = row
        .try_get_unchecked::<Option<Vec<u8>>, _>("chunk")?
        .unwrap_or_default();
    if bytes.len() as u64 > bytes_per_chunk.unsigned_abs() {
        return Err(ChunkError::Oversized {
            bytes: bytes.len(),
            asked: bytes_per_chunk,
        });
    }
    Ok(Some(Some(bytes)))
}

/// Why a chunk could not be read.
#[derive(Debug, thiserror::Error)]
enum ChunkError {
    #[error(transparent)]
    Sql(#[from] sqlx::Error),
    #[error("the database answered a chunk of {bytes} bytes for {asked} asked")]
    Oversized { bytes: usize, asked: i64 },
}

impl From<ChunkError> for StreamError {
    fn from(e: ChunkError) -> Self {
        match e {
            ChunkError::Sql(e) => Self::Sql(e),
            ChunkError::Oversized { .. } => Self::Changed,
        }
    }
}

impl From<ChunkError> for ReadFailure {
    fn from(e: ChunkError) -> Self {
        match e {
            ChunkError::Sql(e) => e.into(),
            oversized => Self::Damaged(oversized.to_string()),
        }
    }
}

/// The stored checksum of `form`: `Ok(None)` when there is no result.
async fn checksum(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<String>>, ReadFailure> {
    let (_, checksum) = columns(form);
    let bytes = match Backend::of(pool) {
        Backend::Sqlite => format!("CAST({checksum} AS BLOB)"),
        Backend::Postgres => format!("convert_to({checksum}, 'UTF8')"),
    };
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT {bytes} AS checksum FROM results WHERE input_hash = $1"
    ));
    let Some(row) = sqlx::query(sql)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
    else {
        return Ok(None);
    };
    let value = row
        .try_get_unchecked::<Option<Vec<u8>>, _>("checksum")
        .map_err(|e| ReadFailure::Damaged(format!("the {checksum} column cannot be read: {e}")))?;
    Ok(Some(
        value.map(|b| String::from_utf8_lossy(&b).into_owned()),
    ))
}

/// The length in bytes and the SHA-256 of `form`, from one pass over its chunks (SQLite has no
/// SHA-256 of its own): `Ok(None)` when there is no result, `Ok(Some(None))` when it lacks the
/// form.
async fn measure_by_chunks(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
    max_chunk_bytes: i64,
) -> Result<Option<Option<(u64, String)>>, ChunkError> {
    let (column, _) = columns(form);
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT CAST(length(CAST({column} AS BLOB)) AS BIGINT) AS len FROM results \
         WHERE input_hash = $1"
    ));
    let one_at_a_time = whole_form_read(pool).await;
    let Some(row) = sqlx::query(sql)
        .persistent(false)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
    else {
        return Ok(None);
    };
    drop(one_at_a_time);
    let Some(stored_len) = row.try_get::<Option<i64>, _>("len")? else {
        return Ok(Some(None));
    };
    let size = chunk_bytes(u64::try_from(stored_len).unwrap_or_default()).min(max_chunk_bytes);
    let mut hasher = Sha256::new();
    let mut len = 0u64;
    for index in 0.. {
        let bytes = match chunk(pool, input_hash, form, index, size).await? {
            Some(Some(bytes)) => bytes,
            other => return Ok(other.map(|_| None)),
        };
        hasher.update(&bytes);
        len += bytes.len() as u64;
        if bytes.len() < size as usize {
            break;
        }
    }
    Ok(Some(Some((len, format!("{:x}", hasher.finalize())))))
}

/// The same, computed by PostgreSQL in one query: a chunk there is found by counting
/// characters from the start of the text, so a pass over the chunks costs the server time that
/// grows with the square of the length; one pass (the sending) is enough.
async fn measure_on_server(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<(u64, String)>>, sqlx::Error> {
    let (column, _) = columns(form);
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT CAST(octet_length({column}) AS BIGINT) AS len, \
         encode(sha256(convert_to({column}, 'UTF8')), 'hex') AS sha256 \
         FROM results WHERE input_hash = $1"
    ));
    let Some(row) = sqlx::query(sql)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
    else {
        return Ok(None);
    };
    let len: Option<i64> = row.try_get("len")?;
    let sha256: Option<String> = row.try_get("sha256")?;
    Ok(Some(len.zip(sha256).map(|(len, sha256)| {
        (u64::try_from(len).unwrap_or_default(), sha256)
    })))
}

/// One stored form of the result for `input_hash`, verified against its checksum without
/// holding more than one chunk: `Ok(None)` when there is no result, `Ok(Some(None))` when the
/// result lacks this form.
pub async fn open(
    pool: &Pool,
    budget: &Budget,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<Payload>>, ReadFailure> {
    let Some(expected) = checksum(pool, input_hash, form).await? else {
        return Ok(None);
    };
    let (column, _) = columns(form);
    let measured = match Backend::of(pool) {
        Backend::Sqlite => measure_by_chunks(pool, input_hash, form, budget.chunk_bytes()).await?,
        Backend::Postgres => measure_on_server(pool, input_hash, form).await?,
    };
    let (len, sha256) = match measured {
        // deleted meanwhile
        None => return Ok(None),
        // a form the result does not have (the onsets of another kind)
        Some(None) if expected.is_none() => return Ok(Some(None)),
        Some(None) => {
            return Err(ReadFailure::Damaged(format!(
                "{column} is missing but has a checksum"
            )));
        }
        Some(Some(measured)) => measured,
    };
    match expected {
        Some(expected) if sha256 != expected => {
            return Err(ReadFailure::Damaged(format!(
                "{column} does not match its SHA-256"
            )));
        }
        Some(_) => {}
        // stored before checksums: nothing to verify against but that its JSON is JSON, which
        // needs the whole, so only a form of at most one chunk is read whole for that
        None if len <= MIN_CHUNK as u64 => {
            let whole = integrity::read_result(pool, input_hash, form).await?;
            return Ok(whole.map(|form| form.map(Payload::Whole)));
        }
        None => {}
    }
    Ok(Some(Some(Payload::Streamed(Chunks {
        pool: pool.clone(),
        budget: budget.clone(),
        input_hash: input_hash.to_string(),
        form,
        size: chunk_bytes(len).min(budget.chunk_bytes()),
        len,
        sha256,
        read_limit: CHUNK_READ_LIMIT,
    }))))
}

/// The bytes of chunks read and not yet written to their sockets, in all streams together, at
/// most: a chunk is read only once its size is free in this budget and frees it when its last
/// byte has been handed to the socket. hyper holds a chunk being written and may hold the next
/// one, so without a budget every connection that stops reading holds up to two chunks (30
/// stalled readers of a 43 MB JSON: 157 MB); with it, stalled readers together hold at most this
/// much, and a further stream waits for room until the write timeout closes a stalled one.
pub const CHUNK_BUDGET_BYTES: usize = 64 << 20;

/// The budget's unit (a permit): 64 KiB, the smallest chunk.
const BUDGET_UNIT: usize = 64 << 10;

/// The chunks' budget of one service ([`CHUNK_BUDGET_BYTES`] unless configured otherwise):
/// clones share it.
#[derive(Debug, Clone)]
pub struct Budget {
    permits: std::sync::Arc<tokio::sync::Semaphore>,
    whole: usize,
}

impl Budget {
    /// A budget of `bytes`, at least one unit.
    pub fn new(bytes: usize) -> Self {
        let whole = (bytes / BUDGET_UNIT).clamp(1, tokio::sync::Semaphore::MAX_PERMITS);
        Self {
            permits: std::sync::Arc::new(tokio::sync::Semaphore::new(whole)),
            whole,
        }
    }

    /// The most bytes a chunk may have: the whole budget, whose room a chunk takes before it
    /// is read.
    fn chunk_bytes(&self) -> i64 {
        i64::try_from(self.whole * BUDGET_UNIT).unwrap_or(i64::MAX)
    }

    /// Bytes of chunks read and not yet written, and of forms being read whole, right now.
    pub fn held_bytes(&self) -> usize {
        (self.whole - self.permits.available_permits()) * BUDGET_UNIT
    }

    /// Room for a chunk of `units` units (bytes, or on PostgreSQL characters), at most the
    /// whole budget; `None` only if the budget were closed, which it never is.
    async fn take(&self, units: i64) -> Option<tokio::sync::OwnedSemaphorePermit> {
        let wanted = usize::try_from(units)
            .unwrap_or(usize::MAX)
            .div_ceil(BUDGET_UNIT);
        let permits = u32::try_from(wanted.clamp(1, self.whole)).unwrap_or(u32::MAX);
        std::sync::Arc::clone(&self.permits)
            .acquire_many_owned(permits)
            .await
            .ok()
    }
}

impl Default for Budget {
    fn default() -> Self {
        Self::new(CHUNK_BUDGET_BYTES)
    }
}

/// A share of the chunks' budget held while a stored form is read whole (a study's table reads
/// each member's onsets whole, one member at a time): the readers of whole forms and the
/// streams' chunks together hold at most [`CHUNK_BUDGET_BYTES`] beyond one form each.
#[derive(Debug)]
pub struct Held(#[allow(dead_code)] Option<tokio::sync::OwnedSemaphorePermit>);

/// Waits for room in the chunks' budget for `form` of the result for `input_hash` (its stored
/// length, at most the whole budget), and holds it until the [`Held`] is dropped.
pub async fn hold(
    pool: &Pool,
    budget: &Budget,
    input_hash: &str,
    form: ResultForm,
) -> Result<Held, sqlx::Error> {
    let (column, _) = columns(form);
    let length = match Backend::of(pool) {
        Backend::Sqlite => format!("length(CAST({column} AS BLOB))"),
        Backend::Postgres => format!("octet_length({column})"),
    };
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT CAST({length} AS BIGINT) AS len FROM results WHERE input_hash = $1"
    ));
    let one_at_a_time = whole_form_read(pool).await;
    let len: Option<i64> = sqlx::query(sql)
        .persistent(false)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
        .map(|row| row.try_get::<Option<i64>, _>("len"))
        .transpose()?
        .flatten();
    // not held while waiting for room: the streams that would free it read under it
    drop(one_at_a_time);
    Ok(Held(budget.take(len.unwrap_or(0)).await))
}

/// A JSON answer built whole from a stored text of about `stored_len` bytes (a stored blade or
/// rotor, at most about the body limit): room for it is taken in the chunks' budget before it
/// is built and held until hyper has written its last byte, so that readers that stop reading
/// such answers hold at most the budget too, as those of results do.
pub async fn budgeted_json(
    budget: &Budget,
    stored_len: usize,
    build: impl FnOnce() -> serde_json::Value,
) -> Response {
    let permit = budget
        .take(i64::try_from(stored_len).unwrap_or(i64::MAX))
        .await;
    // a JSON value always serialises
    let bytes = serde_json::to_vec(&build()).unwrap_or_default();
    let mut response = Body::from(Bytes::from_owner(Budgeted {
        bytes,
        _permit: permit,
    }))
    .into_response();
    response.headers_mut().insert(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    );
    response
}

/// A chunk with its share of the budget, freed when hyper drops the bytes.
struct Budgeted {
    bytes: Vec<u8>,
    _permit: Option<tokio::sync::OwnedSemaphorePermit>,
}

impl AsRef<[u8]> for Budgeted {
    fn as_ref(&self) -> &[u8] {
        &self.bytes
    }
}

/// Where the second pass is.
struct Sending {
    chunks: Chunks,
    next: i64,
    sent: u64,
    hasher: Sha256,
    done: bool,
}

impl Chunks {
    /// The chunks as they are read. An error cannot change the status any more (it was sent
    /// with the headers): it ends the stream, and hyper then closes the connection before the
    /// announced Content-Length, so the client sees a truncated transfer rather than a short
    /// body it would take as complete.
    pub fn into_stream(
        self,
    ) -> impl futures_util::Stream<Item = Result<Bytes, StreamError>> + Send + 'static {
        let state = Sending {
            chunks: self,
            next: 0,
            sent: 0,
            hasher: Sha256::new(),
            done: false,
        };
        futures_util::stream::try_unfold(state, |mut s| async move {
            if s.done {
                return Ok(None);
            }
            let c = &s.chunks;
            // the chunk's share of the memory budget, held until the chunk has been written
            let permit = c.budget.take(c.size).await;
            let read = chunk(&c.pool, &c.input_hash, c.form, s.next, c.size);
            let bytes = tokio::time::timeout(c.read_limit, read)
                .await
                .map_err(|_| StreamError::Stalled {
                    limit_s: c.read_limit.as_secs_f64(),
                })??
                .flatten()
                .ok_or(StreamError::Gone)?;
            s.next += 1;
            s.sent += bytes.len() as u64;
            s.hasher.update(&bytes);
            if bytes.len() < c.size as usize {
                s.done = true;
                let sha256 = format!("{:x}", std::mem::take(&mut s.hasher).finalize());
                if s.sent != c.len || sha256 != c.sha256 {
                    return Err(StreamError::Changed);
                }
            } else if s.sent > c.len {
                return Err(StreamError::Changed);
            }
            Ok(Some((
                Bytes::from_owner(Budgeted {
                    bytes,
                    _permit: permit,
                }),
                s,
            )))
        })
        .inspect_err(|error| tracing::warn!(%error, "a stored result was sent incomplete"))
    }

    /// Bytes the stream sends.
    pub fn len(&self) -> u64 {
        self.len
    }

    /// Whether the stream sends nothing.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::service::digest::sha256_hex;

    async fn store(pool: &Pool, json: &str) {
        sqlx::query(
            "INSERT INTO results (input_hash, kind, output_json, output_csv, created_at, \
             output_json_sha256, output_csv_sha256) VALUES ('h', 'flutter_sweep', $1, '', 0, \
             $2, $3)",
        )
        .bind(json)
        .bind(sha256_hex(json.as_bytes()))
        .bind(sha256_hex(b""))
        .execute(pool)
        .await
        .unwrap();
    }

    async fn pool() -> (tempfile::TempDir, Pool) {
        let dir = tempfile::tempdir().unwrap();
        let pool = crate::service::db::open(&dir.path().join("db"))
            .await
            .unwrap();
        (dir, pool)
    }

    #[tokio::test]
    async fn a_large_result_arrives_in_bounded_chunks_equal_to_the_stored_text() {
        let (_dir, pool) = pool().await;
        // multi-byte characters across chunk boundaries, and a last partial chunk
        let text = format!("[\"{}\"]", "aé€𝄞".repeat(30_000));
        store(&pool, &text).await;
        let Some(Some(Payload::Streamed(chunks))) =
            open(&pool, &Budget::default(), "h", ResultForm::Json)
                .await
                .unwrap()
        else {
            panic!("a result with a checksum is streamed");
        };
        assert_eq!(chunks.len(), text.len() as u64);
        let parts: Vec<Bytes> = chunks.into_stream().try_collect().await.unwrap();
        assert!(parts.len() > 4, "{} chunks", parts.len());
        assert_eq!(chunk_bytes(text.len() as u64), MIN_CHUNK);
        assert!(parts.iter().all(|p| p.len() <= MIN_CHUNK as usize));
        assert_eq!(parts.concat(), text.as_bytes());
        // an empty form is one empty chunk
        let Some(Some(Payload::Streamed(empty))) =
            open(&pool, &Budget::default(), "h", ResultForm::Csv)
                .await
                .unwrap()
        else {
            panic!("streamed");
        };
        assert!(empty.is_empty());
        let parts: Vec<Bytes> = empty.into_stream().try_collect().await.unwrap();
        assert_eq!(parts.concat(), b"");
    }

    #[test]
    fn a_form_is_read_in_about_sixteen_chunks_of_64_kib_to_4_mib() {
        assert_eq!(chunk_bytes(0), MIN_CHUNK);
        assert_eq!(chunk_bytes(16 * 65_536), MIN_CHUNK);
        assert_eq!(chunk_bytes(64 << 20), 4 << 20);
        // a longer form (a larger --max-result-mib) is read in more chunks, not larger ones
        assert_eq!(chunk_bytes((64 << 20) + 1), MAX_CHUNK_BYTES);
        assert_eq!(chunk_bytes(1 << 40), MAX_CHUNK_BYTES);
    }

    #[tokio::test]
    async fn a_result_deleted_while_it_is_sent_ends_the_stream_with_an_error() {
        let (_dir, pool) = pool().await;
        let text = "x".repeat(3 * MIN_CHUNK as usize);
        store(&pool, &text).await;
        let Some(Some(Payload::Streamed(chunks))) =
            open(&pool, &Budget::default(), "h", ResultForm::Json)
                .await
                .unwrap()
        else {
            panic!("streamed");
        };
        let mut stream = std::pin::pin!(chunks.into_stream());
        assert_eq!(
            stream.try_next().await.unwrap().unwrap().len(),
            MIN_CHUNK as usize
        );
        sqlx::query("DELETE FROM results")
            .execute(&pool)
            .await
            .unwrap();
        assert!(matches!(stream.try_next().await, Err(StreamError::Gone)));
    }

    #[tokio::test]
    async fn a_damaged_chunk_is_refused_before_anything_is_sent() {
        let (_dir, pool) = pool().await;
        let text = "y".repeat(2 * MIN_CHUNK as usize + 5);
        store(&pool, &text).await;
        sqlx::query("UPDATE results SET output_json = substr(output_json, 1, 70000) || 'z' || substr(output_json, 70002)")
            .execute(&pool)
            .await
            .unwrap();
        assert!(matches!(
            open(&pool, &Budget::default(), "h", ResultForm::Json).await,
            Err(ReadFailure::Damaged(d)) if d.contains("SHA-256")
        ));
    }
}
