//! The studies' tables (`migrations/*_studies.sql`): a study, its members (each an ordinary row
//! of `analyses`, which the queue's workers claim as any other), and its idempotency keys.
//!
//! A study is committed in one transaction under the submission lock of
//! [`super::db::begin_serialised`]: the key check, each member's result reuse, the queue's
//! capacity (every member counts, as every submission does) and every insert, so that a study is
//! queued whole or not at all. The member rows are written by [`super::queue::insert_rows`], the
//! one way an analysis row is created.

use sqlx::Row;

use super::db::{Conn, Pool};
use super::queue::{IdempotencyKey, NewAnalysis, Status};
use super::study::VariantForm;

/// A validated member, ready to insert.
#[derive(Debug, Clone)]
pub struct NewMember {
    pub index: i64,
    /// The variant as JSON text (patch, or grid values).
    pub variant: String,
    pub analysis: NewAnalysis,
}

/// A validated study.
#[derive(Debug, Clone)]
pub struct NewStudy {
    pub id: String,
    pub form: VariantForm,
    /// The grid's axes as a JSON array.
    pub axes: String,
    pub created_at: i64,
    pub members: Vec<NewMember>,
}

/// A study as stored (without its members).
#[derive(Debug, Clone)]
pub struct StudyRow {
    pub id: String,
    pub form: VariantForm,
    pub axes: Vec<String>,
    pub member_count: i64,
    pub created_at: i64,
}

/// A member with its analysis's status (`None`: the analysis was deleted).
#[derive(Debug, Clone)]
pub struct MemberRow {
    pub index: i64,
    pub variant: String,
    pub analysis_id: String,
    pub status: Option<Status>,
    pub input_hash: Option<String>,
}

#[derive(Debug)]
pub enum StudyOutcome {
    /// A new study; `queued` of its members are waiting for a worker.
    Created { study: StudyRow, queued: usize },
    /// The idempotency key was seen with the same request: its study.
    Replayed(StudyRow),
    /// The idempotency key was seen with a different request.
    KeyReused,
    /// The queue cannot take the members that would be queued.
    QueueFull,
}

fn study_from(row: &super::db::DbRow) -> Result<StudyRow, sqlx::Error> {
    let form: String = row.try_get("variant_form")?;
    let axes: String = row.try_get("axes")?;
    Ok(StudyRow {
        id: row.try_get("id")?,
        form: VariantForm::parse(&form).ok_or_else(|| {
            sqlx::Error::Decode(format!("unknown study variant form {form:?}").into())
        })?,
        axes: serde_json::from_str(&axes).map_err(|e| sqlx::Error::Decode(e.into()))?,
        member_count: row.try_get("member_count")?,
        created_at: row.try_get("created_at")?,
    })
}

async fn study_on(conn: &mut Conn, id: &str) -> Result<Option<StudyRow>, sqlx::Error> {
    sqlx::query(
        "SELECT id, variant_form, axes, member_count, created_at FROM studies WHERE id = $1",
    )
    .bind(id)
    .fetch_optional(&mut *conn)
    .await?
    .as_ref()
    .map(study_from)
    .transpose()
}

async fn lookup_key_on(
    conn: &mut Conn,
    key: &IdempotencyKey,
) -> Result<Option<StudyOutcome>, sqlx::Error> {
    let found = sqlx::query(
        "SELECT study_id, request_hash FROM study_idempotency_keys WHERE idempotency_key = $1",
    )
    .bind(&key.key)
    .fetch_optional(&mut *conn)
    .await?;
    let Some(found) = found else {
        return Ok(None);
    };
    let request_hash: String = found.try_get("request_hash")?;
    if request_hash != key.request_hash {
        return Ok(Some(StudyOutcome::KeyReused));
    }
    let id: String = found.try_get("study_id")?;
    Ok(study_on(conn, &id).await?.map(StudyOutcome::Replayed))
}

/// The study a key was first used for, and whether the request matches.
pub async fn lookup_key(
    pool: &Pool,
    key: &IdempotencyKey,
) -> Result<Option<StudyOutcome>, sqlx::Error> {
    let mut conn = pool.acquire().await?;
    lookup_key_on(&mut conn, key).await
}

/// Commits a study whole: see the module documentation.
pub async fn submit(
    pool: &Pool,
    study: NewStudy,
    key: Option<&IdempotencyKey>,
    capacity: u32,
) -> Result<StudyOutcome, sqlx::Error> {
    let mut tx = super::db::begin_serialised(pool).await?;
    if let Some(key) = key
        && let Some(outcome) = lookup_key_on(&mut tx, key).await?
    {
        tx.rollback().await?;
        return Ok(outcome);
    }
    let rows: Vec<&NewAnalysis> = study.members.iter().map(|m| &m.analysis).collect();
    let Some(inserted) = super::queue::insert_rows(&mut tx, &rows, capacity).await? else {
        tx.rollback().await?;
        return Ok(StudyOutcome::QueueFull);
    };
    let queued = inserted.reused.iter().filter(|r| !**r).count();
    let member_count = i64::try_from(study.members.len()).unwrap_or(i64::MAX);
    sqlx::query(
        "INSERT INTO studies (id, variant_form, axes, member_count, created_at) \
         VALUES ($1, $2, $3, $4, $5)",
    )
    .bind(&study.id)
    .bind(study.form.as_str())
    .bind(&study.axes)
    .bind(member_count)
    .bind(study.created_at)
    .execute(&mut *tx)
    .await?;
    for member in &study.members {
        sqlx::query(
            "INSERT INTO study_members (study_id, variant_index, analysis_id, variant) \
             VALUES ($1, $2, $3, $4)",
        )
        .bind(&study.id)
        .bind(member.index)
        .bind(&member.analysis.id)
        .bind(&member.variant)
        .execute(&mut *tx)
        .await?;
    }
    if let Some(key) = key {
        sqlx::query(
            "INSERT INTO study_idempotency_keys (idempotency_key, request_hash, study_id, \
             created_at) VALUES ($1, $2, $3, $4)",
        )
        .bind(&key.key)
        .bind(&key.request_hash)
        .bind(&study.id)
        .bind(study.created_at)
        .execute(&mut *tx)
        .await?;
    }
    let row = study_on(&mut tx, &study.id)
        .await?
        .ok_or(sqlx::Error::RowNotFound)?;
    tx.commit().await?;
    Ok(StudyOutcome::Created { study: row, queued })
}

/// An analysis's status column (queue::Status's own parser is private to the queue).
fn parse_status(text: &str) -> Result<Status, sqlx::Error> {
    [
        Status::Queued,
        Status::Running,
        Status::Succeeded,
        Status::Failed,
        Status::Cancelled,
    ]
    .into_iter()
    .find(|s| s.as_str() == text)
    .ok_or_else(|| sqlx::Error::Decode(format!("unknown analysis status {text:?}").into()))
}

pub async fn get(pool: &Pool, id: &str) -> Result<Option<StudyRow>, sqlx::Error> {
    let mut conn = pool.acquire().await?;
    study_on(&mut conn, id).await
}

/// Newest first; `before` is the id of the last study of the previous page.
pub async fn list(
    pool: &Pool,
    before: Option<&str>,
    limit: i64,
) -> Result<Vec<StudyRow>, sqlx::Error> {
    let rows = match before {
        Some(before) => {
            sqlx::query(
                "SELECT id, variant_form, axes, member_count, created_at FROM studies \
                 WHERE id < $1 ORDER BY id DESC LIMIT $2",
            )
            .bind(before)
            .bind(limit)
            .fetch_all(pool)
            .await?
        }
        None => {
            sqlx::query(
                "SELECT id, variant_form, axes, member_count, created_at FROM studies \
                 ORDER BY id DESC LIMIT $1",
            )
            .bind(limit)
            .fetch_all(pool)
            .await?
        }
    };
    rows.iter().map(study_from).collect()
}

/// The members of a study in variant order, each with its analysis's status.
pub async fn members(pool: &Pool, study_id: &str) -> Result<Vec<MemberRow>, sqlx::Error> {
    let rows = sqlx::query(
        "SELECT m.variant_index, m.variant, m.analysis_id, a.status, a.input_hash \
         FROM study_members m LEFT JOIN analyses a ON a.id = m.analysis_id \
         WHERE m.study_id = $1 ORDER BY m.variant_index",
    )
    .bind(study_id)
    .fetch_all(pool)
    .await?;
    rows.iter()
        .map(|r| {
            let status: Option<String> = r.try_get("status")?;
            Ok(MemberRow {
                index: r.try_get("variant_index")?,
                variant: r.try_get("variant")?,
                analysis_id: r.try_get("analysis_id")?,
                status: status.as_deref().map(parse_status).transpose()?,
                input_hash: r.try_get("input_hash")?,
            })
        })
        .collect()
}
