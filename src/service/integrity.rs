//! Integrity of stored results: each form (JSON, CSV, onsets, SVG) is stored with the SHA-256 of
//! its text and verified when read, so that bytes damaged on disk are a 500 naming the analysis
//! instead of invalid (or different, valid) JSON served as 200. The structure of the file is
//! checked at start-up by [`db::quick_check`](super::db::quick_check) on SQLite (PostgreSQL
//! checks its own pages when it reads them).

use sqlx::Row;

use super::db::{Backend, Pool};
use super::digest::sha256_hex;
use super::queue::ResultForm;

/// Why a stored result cannot be served.
#[derive(Debug, thiserror::Error)]
pub enum ReadFailure {
    /// The database did not answer (storage, locks): the usual mapping of a database error.
    #[error(transparent)]
    Sql(#[from] sqlx::Error),
    /// The stored bytes are not what was written.
    #[error("{0}")]
    Damaged(String),
}

fn columns(form: ResultForm) -> (&'static str, &'static str) {
    match form {
        ResultForm::Json => ("output_json", "output_json_sha256"),
        ResultForm::Csv => ("output_csv", "output_csv_sha256"),
        ResultForm::Onsets => ("onsets_json", "onsets_json_sha256"),
        ResultForm::Svg => ("output_svg", "output_svg_sha256"),
    }
}

/// One stored form of the result for `input_hash`, verified against its checksum: `Ok(None)`
/// when there is no result, `Ok(Some(None))` when the result lacks this form (no onsets).
pub async fn read_result(
    pool: &Pool,
    input_hash: &str,
    form: ResultForm,
) -> Result<Option<Option<String>>, ReadFailure> {
    let (body, checksum) = columns(form);
    // read as bytes, not text: on SQLite damage may leave text that is not UTF-8, which the
    // driver would refuse to decode at all (PostgreSQL's text is valid UTF-8 by construction;
    // the same bytes are read there so that one path verifies both)
    let bytes_of = |column: &str| match Backend::of(pool) {
        Backend::Sqlite => format!("CAST({column} AS BLOB)"),
        Backend::Postgres => format!("convert_to({column}, 'UTF8')"),
    };
    let sql = sqlx::AssertSqlSafe(format!(
        "SELECT {} AS body, {} AS checksum FROM results WHERE input_hash = $1",
        bytes_of(body),
        bytes_of(checksum)
    ));
    // not a cached statement, which would keep the form it read (SQLite) on its connection
    let Some(row) = sqlx::query(sql)
        .persistent(false)
        .bind(input_hash)
        .fetch_optional(pool)
        .await?
    else {
        return Ok(None);
    };
    // as bytes: damage may leave text that is not UTF-8, which must be reported, not decoded
    let bytes: Option<Vec<u8>> = row
        .try_get_unchecked("body")
        .map_err(|e| ReadFailure::Damaged(format!("the {body} column cannot be read: {e}")))?;
    let expected: Option<String> = row
        .try_get_unchecked::<Option<Vec<u8>>, _>("checksum")
        .map_err(|e| ReadFailure::Damaged(format!("the {checksum} column cannot be read: {e}")))?
        .map(|b| String::from_utf8_lossy(&b).into_owned());
    let Some(bytes) = bytes else {
        return match expected {
            // a checksum of a form that is not there: the row's columns were damaged
            Some(_) => Err(ReadFailure::Damaged(format!(
                "{body} is missing but has a checksum"
            ))),
            None => Ok(Some(None)),
        };
    };
    if let Some(expected) = expected
        && sha256_hex(&bytes) != expected
    {
        return Err(ReadFailure::Damaged(format!(
            "{body} does not match its SHA-256"
        )));
    }
    let text = String::from_utf8(bytes)
        .map_err(|_| ReadFailure::Damaged(format!("{body} is not UTF-8 text")))?;
    // a result stored before checksums: at least its JSON must be JSON
    if matches!(form, ResultForm::Json | ResultForm::Onsets)
        && serde_json::from_str::<serde::de::IgnoredAny>(&text).is_err()
    {
        return Err(ReadFailure::Damaged(format!("{body} is not valid JSON")));
    }
    Ok(Some(Some(text)))
}
