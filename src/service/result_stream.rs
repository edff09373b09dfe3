//! A stored result's JSON, CSV or SVG sent from the database in bounded chunks, so that a
//! connection holds one chunk of a large result, not the whole of it.
//!
//! Each chunk is read by its own query (no connection is held between chunks):
//!
//! - **SQLite**: `substr(CAST(column AS BLOB), offset, CHUNK)`, counted in bytes. On a BLOB
//!   `substr` counts bytes, and the bytes are those the text was stored as, so damage that
//!   leaves text which is not UTF-8 is still read (and refused by its checksum).
//! - **PostgreSQL**: `convert_to(substr(column, offset, CHUNK), 'UTF8')`, counted in characters
//!   of the `TEXT` column (PostgreSQL's text is valid UTF-8, and `substr` never splits a
//!   character). Each chunk is at most `4 × CHUNK` bytes.
//!
//! Either way the chunks are consecutive, non-overlapping ranges in one unit that together
//! cover the column, so their bytes concatenated are the stored text's bytes. A chunk of fewer
//! than [`CHUNK`] units is the last.
//!
//! A result is verified before any status is sent: one pass over its chunks computes its
//! SHA-256 and length, so that damage is still a 500 naming the analysis; the second pass
//! sends it, hashing again. A result row is never updated once stored (its insert is `ON
//! CONFLICT DO NOTHING`), but it may be deleted (`DELETE`, retention) between or during the
//! passes: a chunk that is then missing, or bytes that do not match the verified length and
//! checksum, end the stream with an error.
//!
//! Results stored before checksums are read whole as before ([`integrity::read_result`]): their
//! JSON is checked to be JSON, which needs all of it.

use axum::body::{Body, Bytes};
use axum::http::{HeaderValue, header};
use axum::response::{IntoResponse, Response};
use sha2::{Digest, Sha256};
use sqlx::Row;

use super::db::{Backend, Pool};
use super::integrity::{self, ReadFailure};
use super::queue::ResultForm;

/// Units (SQLite: bytes; PostgreSQL: characters) of one chunk.
pub const CHUNK: i64 = 64 * 1024;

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
    input_hash: String,
    form: ResultForm,
    /// Bytes, as verified.
    len: u64,
    sha256: String,
}

/// Why a stream ended before its last byte.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    #[error("reading a chunk of the result failed: {0}")]
    Sql(#[from] sqlx::Error),
    #[error("the result was deleted while it was sent")]
    Gone,
    #[error("the result's bytes changed while they were sent")]
    Changed,
}

fn columns(form: ResultForm) -> (&'static str, &'static str) {
    match form {
        ResultForm::Json => ("output_json", "output_json_sha256"),
        ResultForm::Csv => ("output_csv", "output_csv_sha256"),
        ResultForm::Onsets => ("onsets_json", "onsets_json_sha256"),
        ResultForm::Svg => ("output_svg", "output_svg_sha256"),
    }
}

/// The units `bytes` of one chunk count (see the module's documentation).
fn units(backend: Backend, bytes: &[u8]) -> usize {
    match backend {
        Backend::Sqlite => bytes.len(),
        // UTF-8: every byte but a continuation byte starts a character
        Backend::Postgres => bytes.iter().filter(|b| **b & 0xC0 != 0x80).count(),
    }
}

/// Chunk `index` (from 0) of `form`: `Ok(None)` when the result is not there, `Ok(Some(None))`
/// when it lacks the form.
async fn chunk(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
    index: i64,
) -> Result<Option<Option<Vec<u8>>>, sqlx::Error> {
    let (column, _) = columns(form);
    let part = match Backend::of(pool) {
        Backend::Sqlite => {
            format!("substr(CAST({column} AS BLOB), CAST($2 AS INTEGER), CAST($3 AS INTEGER))")
        }
        Backend::Postgres => format!(
            "convert_to(substr({column}, CAST($2 AS INTEGER), CAST($3 AS INTEGER)), 'UTF8')"
        ),
    };
    // whether the form is there is asked apart from the chunk: SQLite answers an empty BLOB as
    // NULL, which must not read as a missing form
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT {part} AS chunk, CAST(CASE WHEN {column} IS NULL THEN 1 ELSE 0 END AS BIGINT) \
         AS absent FROM results WHERE input_hash = $1"
    ));
    let row = sqlx::query(sql)
        .bind(input_hash)
        .bind(index * CHUNK + 1)
        .bind(CHUNK)
        .fetch_optional(pool)
        .await?;
    let Some(row) = row else {
        return Ok(None);
    };
    if row.try_get::<i64, _>("absent")? != 0 {
        return Ok(Some(None));
    }
    let bytes = row.try_get_unchecked::<Option<Vec<u8>>, _>("chunk")?;
    Ok(Some(Some(bytes.unwrap_or_default())))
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

/// One stored form of the result for `input_hash`, verified against its checksum without
/// holding more than one chunk: `Ok(None)` when there is no result, `Ok(Some(None))` when the
/// result lacks this form.
pub async fn open(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<Payload>>, ReadFailure> {
    let Some(expected) = checksum(pool, input_hash, form).await? else {
        return Ok(None);
    };
    let Some(expected) = expected else {
        let whole = integrity::read_result(pool, input_hash, form).await?;
        return Ok(whole.map(|form| form.map(Payload::Whole)));
    };
    let (column, _) = columns(form);
    let backend = Backend::of(pool);
    let mut hasher = Sha256::new();
    let mut len = 0u64;
    for index in 0.. {
        let bytes = match chunk(pool, input_hash, form, index).await? {
            // deleted meanwhile
            None => return Ok(None),
            Some(None) => {
                return Err(ReadFailure::Damaged(format!(
                    "{column} is missing but has a checksum"
                )));
            }
            Some(Some(bytes)) => bytes,
        };
        hasher.update(&bytes);
        len += bytes.len() as u64;
        if units(backend, &bytes) < CHUNK as usize {
            break;
        }
    }
    if format!("{:x}", hasher.finalize()) != expected {
        return Err(ReadFailure::Damaged(format!(
            "{column} does not match its SHA-256"
        )));
    }
    Ok(Some(Some(Payload::Streamed(Chunks {
        pool: pool.clone(),
        input_hash: input_hash.to_string(),
        form,
        len,
        sha256: expected,
    }))))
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
            let bytes = chunk(&c.pool, &c.input_hash, c.form, s.next)
                .await?
                .flatten()
                .ok_or(StreamError::Gone)?;
            s.next += 1;
            s.sent += bytes.len() as u64;
            s.hasher.update(&bytes);
            if units(Backend::of(&c.pool), &bytes) < CHUNK as usize {
                s.done = true;
                let sha256 = format!("{:x}", std::mem::take(&mut s.hasher).finalize());
                if s.sent != c.len || sha256 != c.sha256 {
                    return Err(StreamError::Changed);
                }
            } else if s.sent > c.len {
                return Err(StreamError::Changed);
            }
            Ok(Some((Bytes::from(bytes), s)))
        })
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
    use futures_util::TryStreamExt;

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
            open(&pool, "h", ResultForm::Json).await.unwrap()
        else {
            panic!("a result with a checksum is streamed");
        };
        assert_eq!(chunks.len(), text.len() as u64);
        let parts: Vec<Bytes> = chunks.into_stream().try_collect().await.unwrap();
        assert!(parts.len() > 4, "{} chunks", parts.len());
        assert!(parts.iter().all(|p| p.len() <= CHUNK as usize));
        assert_eq!(parts.concat(), text.as_bytes());
        // an empty form is one empty chunk
        let Some(Some(Payload::Streamed(empty))) = open(&pool, "h", ResultForm::Csv).await.unwrap()
        else {
            panic!("streamed");
        };
        assert!(empty.is_empty());
        let parts: Vec<Bytes> = empty.into_stream().try_collect().await.unwrap();
        assert_eq!(parts.concat(), b"");
    }

    #[tokio::test]
    async fn a_result_deleted_while_it_is_sent_ends_the_stream_with_an_error() {
        let (_dir, pool) = pool().await;
        let text = "x".repeat(3 * CHUNK as usize);
        store(&pool, &text).await;
        let Some(Some(Payload::Streamed(chunks))) =
            open(&pool, "h", ResultForm::Json).await.unwrap()
        else {
            panic!("streamed");
        };
        let mut stream = std::pin::pin!(chunks.into_stream());
        assert_eq!(
            stream.try_next().await.unwrap().unwrap().len(),
            CHUNK as usize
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
        let text = "y".repeat(2 * CHUNK as usize + 5);
        store(&pool, &text).await;
        sqlx::query("UPDATE results SET output_json = substr(output_json, 1, 70000) || 'z' || substr(output_json, 70002)")
            .execute(&pool)
            .await
            .unwrap();
        assert!(matches!(
            open(&pool, "h", ResultForm::Json).await,
            Err(ReadFailure::Damaged(d)) if d.contains("SHA-256")
        ));
    }
}
