//! `/v1/studies`: submit a design study (a base document and its variants), poll its status,
//! cancel its members, list studies, and fetch the table of every variant's onsets and
//! sensitivities (crate::service::study).

use std::sync::Arc;

use axum::Json;
use axum::body::{Body, Bytes};
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::{StreamExt, TryStreamExt};
use serde::Serialize;
use serde_json::Value;

use super::{PageParams, idempotency, parse_id};
use crate::service::admission::{self, Definitions};
use crate::service::digest::canonical;
use crate::service::extract::{JsonBody, QueryParams};
use crate::service::integrity::{self, ReadFailure};
use crate::service::problem::{Kind, Problem};
use crate::service::queue::{self, CancelOutcome, ResultForm};
use crate::service::result_stream;
use crate::service::retention;
use crate::service::state::Shared;
use crate::service::study::{self, MemberResult};
use crate::service::study_store::{self, MemberRow, NewMember, NewStudy, StudyOutcome, StudyRow};
use crate::service::time::{now_ms, rfc3339};
use crate::validation::{FieldError, ValidationErrors};

fn location(id: &str) -> String {
    format!("/v1/studies/{id}")
}

/// The members' states, counted.
#[derive(Debug, Default, Serialize, utoipa::ToSchema)]
pub struct StudyCounts {
    pub queued: usize,
    pub running: usize,
    pub succeeded: usize,
    pub failed: usize,
    pub cancelled: usize,
    /// Members whose analysis was deleted (DELETE of the analysis, or retention).
    pub deleted: usize,
}

impl StudyCounts {
    fn of(members: &[MemberRow]) -> Self {
        let mut c = Self::default();
        for m in members {
            match m.status {
                Some(queue::Status::Queued) => c.queued += 1,
                Some(queue::Status::Running) => c.running += 1,
                Some(queue::Status::Succeeded) => c.succeeded += 1,
                Some(queue::Status::Failed) => c.failed += 1,
                Some(queue::Status::Cancelled) => c.cancelled += 1,
                None => c.deleted += 1,
            }
        }
        c
    }

    /// `queued` (no member started), `running`, or `done` (every member finished).
    fn status(&self) -> &'static str {
        let unfinished = self.queued + self.running;
        let total = unfinished + self.succeeded + self.failed + self.cancelled + self.deleted;
        match unfinished {
            0 => "done",
            n if n == total && self.running == 0 => "queued",
            _ => "running",
        }
    }
}

fn status_name(m: &MemberRow) -> &'static str {
    m.status.map_or("deleted", queue::Status::as_str)
}

/// A member as the study shows it.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct StudyMemberView {
    pub variant_index: i64,
    /// The merge patch, or the grid values by design-variable name.
    #[schema(value_type = Object)]
    pub variant: Value,
    pub analysis_id: String,
    /// The analysis's status, or `deleted`.
    pub status: &'static str,
    pub links: MemberLinks,
}

#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct MemberLinks {
    pub analysis: String,
}

#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct StudyLinks {
    #[serde(rename = "self")]
    pub self_: String,
    pub results: String,
    pub results_csv: String,
}

/// The representation of a study (`GET /v1/studies/{id}`, and the list's items without
/// `members`).
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct StudyView {
    pub id: String,
    /// `patches` or `grid`.
    pub variant_form: &'static str,
    /// The grid's design variables in axis order (empty for patches).
    pub axes: Vec<String>,
    pub member_count: i64,
    /// `queued` (no member started), `running`, or `done` (every member finished).
    pub status: &'static str,
    pub done: bool,
    pub counts: StudyCounts,
    /// RFC 3339.
    pub created_at: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub members: Option<Vec<StudyMemberView>>,
    pub links: StudyLinks,
}

/// `GET /v1/studies`: one page, newest first.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct StudyPage {
    pub items: Vec<StudyView>,
    /// The next page, when this one was full.
    pub next: Option<String>,
}

/// `GET /v1/studies/{id}/results`: the table, one row per variant and onset.
#[derive(Debug, Serialize, utoipa::ToSchema)]
pub struct StudyResults {
    pub id: String,
    pub done: bool,
    pub columns: Vec<String>,
    /// One object per row, keyed by `columns` (null when empty).
    #[schema(value_type = Vec<Object>)]
    pub rows: Vec<serde_json::Map<String, Value>>,
}

/// The representation of a study; `with_members` lists every member (the list endpoint does
/// not).
fn view(row: &StudyRow, members: &[MemberRow], with_members: bool) -> StudyView {
    let counts = StudyCounts::of(members);
    let base = location(&row.id);
    let status = counts.status();
    StudyView {
        id: row.id.clone(),
        variant_form: row.form.as_str(),
        axes: row.axes.clone(),
        member_count: row.member_count,
        status,
        done: status == "done",
        counts,
        created_at: rfc3339(row.created_at),
        members: with_members.then(|| {
            members
                .iter()
                .map(|m| StudyMemberView {
                    variant_index: m.index,
                    variant: serde_json::from_str(&m.variant).unwrap_or(Value::Null),
                    analysis_id: m.analysis_id.clone(),
                    status: status_name(m),
                    links: MemberLinks {
                        analysis: format!("/v1/analyses/{}", m.analysis_id),
                    },
                })
                .collect()
        }),
        links: StudyLinks {
            results: format!("{base}/results"),
            results_csv: format!("{base}/results.csv"),
            self_: base,
        },
    }
}

async fn study_or_404(shared: &Shared, id: &str) -> Result<(StudyRow, Vec<MemberRow>), Problem> {
    let id = parse_id("study", id)?;
    let row = study_store::get(&shared.pool, &id)
        .await?
        .ok_or_else(|| Problem::not_found("study", &id))?;
    let members = study_store::members(&shared.pool, &id).await?;
    Ok((row, members))
}

/// Expands the request and validates every member as `POST /v1/analyses` would (references
/// resolved, the document accepted, its cost within the per-analysis limit); then the study's
/// own bounds. The expansion and the members' admission run on the blocking pool, the reads of
/// the stored definitions they reference on the runtime between them. Every problem is named
/// in the study request.
async fn prepare(shared: &Arc<Shared>, body: Value) -> Result<NewStudy, Problem> {
    let capacity = usize::try_from(shared.config.queue_capacity).unwrap_or(usize::MAX);
    let expanded = tokio::task::spawn_blocking(move || {
        let request = study::parse(body).map_err(Problem::validation)?;
        let expanded = study::expand(&request).map_err(Problem::validation)?;
        if expanded.members.len() > capacity {
            return Err(Problem::validation(ValidationErrors::single(
                pointer_of(expanded.form),
                format!(
                    "the study has {} members; the queue holds at most {capacity}",
                    expanded.members.len()
                ),
            )));
        }
        Ok(expanded)
    })
    .await
    .map_err(Problem::internal)??;
    // one read of each stored definition, however many members reference it; each member
    // resolved and admitted in turn, its resolved copy dropped before the next is built, so
    // that a definition 100 members refer to is held once, not 100 times
    let mut known = Definitions::default();
    let at = pointer_of(expanded.form);
    let created_at = now_ms();
    let mut errors: Vec<FieldError> = Vec::new();
    let mut members = Vec::with_capacity(expanded.members.len());
    let mut total_work_s = 0.0;
    for draft in &expanded.members {
        let submitted = canonical(&draft.document);
        let mut document = draft.document.clone();
        let admitted = match admission::resolve(shared, &mut known, &mut document).await? {
            Ok(()) => {
                let shared = Arc::clone(shared);
                tokio::task::spawn_blocking(move || {
                    admission::admit(&shared, &document, submitted, created_at)
                })
                .await
                .map_err(Problem::internal)?
            }
            Err(e) => Err(e),
        };
        match admitted {
            Ok(admitted) => {
                total_work_s += admitted.work_s;
                members.push(NewMember {
                    index: i64::try_from(draft.index).unwrap_or(i64::MAX),
                    variant: draft.variant.to_string(),
                    analysis: admitted.analysis,
                });
            }
            Err(e) => errors.extend(study::locate(&expanded, draft, e)),
        }
    }
    let mut errors = study::dedup_errors(errors);
    let limit_s = shared.config.limits.max_work_s * study::STUDY_WORK_MULTIPLE;
    if errors.is_empty() && total_work_s > limit_s {
        errors.push(FieldError {
            pointer: at.to_string(),
            message: format!(
                "the study's estimated computing time {total_work_s:.0} s exceeds the \
                     limit of {limit_s:.0} s ({} times the limit of one analysis)",
                study::STUDY_WORK_MULTIPLE
            ),
        });
    }
    if !errors.is_empty() {
        return Err(Problem::validation(ValidationErrors(errors)));
    }
    Ok(NewStudy {
        id: uuid::Uuid::now_v7().to_string(),
        form: expanded.form,
        axes: serde_json::to_string(&expanded.axes).map_err(Problem::internal)?,
        created_at,
        members,
    })
}

/// Where a problem of the study's members as a whole is named.
fn pointer_of(form: study::VariantForm) -> &'static str {
    match form {
        study::VariantForm::Patches => "/variants",
        study::VariantForm::Grid => "/grid",
    }
}

/// `202 Accepted`, `Location`, and the study.
async fn accepted(shared: &Shared, row: &StudyRow, replayed: bool) -> Result<Response, Problem> {
    let members = study_store::members(&shared.pool, &row.id).await?;
    let response = budgeted_view(shared, StatusCode::ACCEPTED, row, &members).await;
    Ok(idempotency::with_location(
        response,
        &location(&row.id),
        replayed,
    ))
}

async fn respond(shared: &Shared, outcome: StudyOutcome) -> Result<Response, Problem> {
    match outcome {
        StudyOutcome::Created { study, queued } => {
            if queued > 0 {
                shared.work.notify();
            }
            accepted(shared, &study, false).await
        }
        StudyOutcome::Replayed(study) => accepted(shared, &study, true).await,
        StudyOutcome::KeyReused => Err(idempotency::key_reused()),
        StudyOutcome::QueueFull => Err(idempotency::queue_full(format!(
            "the queue (capacity {}) cannot take the study's members now; retry later",
            shared.config.queue_capacity
        ))),
    }
}

/// `POST /v1/studies`
#[utoipa::path(
    post,
    path = "/v1/studies",
    tag = "studies",
    operation_id = "submitStudy",
    summary = "Submit a design study (a base document and its variants)",
    description = "One request queues a set of variants of a base analysis document, each as an ordinary analysis: `variants`, a list of JSON Merge Patches (RFC 7396) applied to `base` one member each, or `grid`, axes over the base's `design_variables` (a `flutter_sweep`'s), whose cartesian product (last axis fastest) gives the members. An axis naming a design variable the base does not define gives its `property` (and `operation`, `span_range`).\n\nEvery member is validated, cost-bounded and reused exactly as a `POST /v1/analyses` submission; at most 100 members, no more than the queue holds, and an estimated computing time of at most ten times the per-analysis limit. The study is committed whole or not at all (`503` when the queue cannot take its members now). A problem is named by JSON pointer into the study request: `/variants/3/sweep/count` for a patch that makes member 3 invalid; `/base/...`, with the grid member's values in the message, for a grid member. `Idempotency-Key` works as for analyses.",
    params(("Idempotency-Key" = Option<String>, Header, description = "A client-chosen key (1-255 visible ASCII characters) that makes retries safe.")),
    request_body(content = crate::service::study::StudyRequest, content_type = "application/json"),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 202, description = "Accepted (every member committed); poll the `Location`.", body = StudyView, headers(
            ("Location" = String, description = "The path of the created resource."),
            ("Idempotent-Replayed" = String, description = "Present (`true`) when this answers a retry with a known Idempotency-Key.")
        )),
        (status = 400, response = crate::service::openapi::responses::BadRequest),
        (status = 413, response = crate::service::openapi::responses::PayloadTooLarge),
        (status = 415, response = crate::service::openapi::responses::UnsupportedMediaType),
        (status = 422, response = crate::service::openapi::responses::ValidationFailed),
        (status = 503, response = crate::service::openapi::responses::QueueFull),
        (status = 507, response = crate::service::openapi::responses::StorageFull)
    )
)]
pub async fn submit(
    State(shared): State<Arc<Shared>>,
    headers: HeaderMap,
    JsonBody(body): JsonBody,
) -> Result<Response, Problem> {
    idempotency::refuse_when_stopping(shared.is_stopping())?;
    let key = idempotency::request_key(&headers, &body)?;
    if let Some(key) = &key
        && let Some(outcome) = study_store::lookup_key(&shared.pool, key).await?
    {
        return respond(&shared, outcome).await;
    }
    let new = prepare(&shared, body).await?;
    let texts = new
        .members
        .iter()
        .flat_map(|m| [m.analysis.document.as_str(), &m.variant]);
    retention::ensure_room(
        &shared,
        retention::incoming_bytes(texts.chain([new.axes.as_str()])),
    )
    .await?;
    let outcome = study_store::submit(
        &shared.pool,
        new,
        key.as_ref(),
        shared.config.queue_capacity,
    )
    .await?;
    respond(&shared, outcome).await
}

/// `GET /v1/studies/{id}`
#[utoipa::path(
    get,
    path = "/v1/studies/{id}",
    tag = "studies",
    operation_id = "getStudy",
    summary = "A study's status, counts per state and members",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The study; `done` when every member is finished.", body = StudyView),
        (status = 404, response = crate::service::openapi::responses::NotFound)
    )
)]
pub async fn get(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, members) = study_or_404(&shared, &id).await?;
    Ok(budgeted_view(&shared, StatusCode::OK, &row, &members).await)
}

/// Bytes of a member's entry in a study's representation besides its variant: its index,
/// analysis id, status and link (about 200).
const MEMBER_VIEW_BYTES: usize = 256;

/// A study with its members, answered within the chunks' budget of crate::service::result_stream:
/// its members' variants together may be about the body limit, and a client may stop reading
/// it, so its room is taken before it is built and held until it has been written.
async fn budgeted_view(
    shared: &Shared,
    status: StatusCode,
    row: &StudyRow,
    members: &[MemberRow],
) -> Response {
    let len = members
        .iter()
        .map(|m| m.variant.len() + MEMBER_VIEW_BYTES)
        .sum::<usize>()
        + row.axes.iter().map(|a| a.len() + 4).sum::<usize>()
        + 1024;
    let mut response = result_stream::budgeted_json(&shared.chunk_budget, len, || {
        // a view of strings and numbers always serialises
        serde_json::to_value(view(row, members, true)).unwrap_or_default()
    })
    .await;
    *response.status_mut() = status;
    response
}

/// `DELETE /v1/studies/{id}`: cancels every unfinished member (queued ones at once, running ones
/// at their next point); finished members and their results stay. `202` when a running member
/// was asked to stop, else `200`.
#[utoipa::path(
    delete,
    path = "/v1/studies/{id}",
    tag = "studies",
    operation_id = "cancelStudy",
    summary = "Cancel every unfinished member",
    description = "Queued members are cancelled at once, running ones stop at their next point; finished members and their results stay. `202` when a running member was asked to stop.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "Every unfinished member is cancelled.", body = StudyView),
        (status = 202, description = "Running members were asked to stop.", body = StudyView),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 503, response = crate::service::openapi::responses::StorageUnavailable),
        (status = 507, response = crate::service::openapi::responses::StorageFull)
    )
)]
pub async fn cancel(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, members) = study_or_404(&shared, &id).await?;
    let mut stopping = false;
    let mut cancelled = false;
    for m in members
        .iter()
        .filter(|m| m.status.is_some_and(|s| !s.is_terminal()))
    {
        match queue::cancel(&shared.pool, &m.analysis_id, now_ms()).await? {
            CancelOutcome::Cancelled(_) => cancelled = true,
            CancelOutcome::Requested(_) => {
                shared.runs.cancel_by_client(&m.analysis_id);
                stopping = true;
            }
            CancelOutcome::AlreadyFinished(_) | CancelOutcome::NotFound => {}
        }
    }
    if cancelled {
        shared.announce();
    }
    let members = study_store::members(&shared.pool, &row.id).await?;
    let status = if stopping {
        StatusCode::ACCEPTED
    } else {
        StatusCode::OK
    };
    Ok(budgeted_view(&shared, status, &row, &members).await)
}

/// `GET /v1/studies?limit=&before=`: newest first, without their member lists.
#[utoipa::path(
    get,
    path = "/v1/studies",
    tag = "studies",
    operation_id = "listStudies",
    summary = "List studies, newest first (without their member lists)",
    params(("limit" = Option<i64>, Query, description = "Items per page (default 20)."), ("before" = Option<uuid::Uuid>, Query, description = "The id of the last item of the previous page (see `next`); anything that is not an id is a 400.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "One page.", body = StudyPage),
        (status = 400, response = crate::service::openapi::responses::BadRequest)
    )
)]
pub async fn list(
    State(shared): State<Arc<Shared>>,
    QueryParams(page): QueryParams<PageParams>,
) -> Result<Json<StudyPage>, Problem> {
    let limit = page.limit()?;
    let rows = study_store::list(&shared.pool, page.before()?.as_deref(), limit).await?;
    let mut items = Vec::with_capacity(rows.len());
    for row in &rows {
        let members = study_store::members(&shared.pool, &row.id).await?;
        items.push(view(row, &members, false));
    }
    let next = page.next(
        "/v1/studies",
        limit,
        rows.len(),
        rows.last().map(|r| r.id.as_str()),
    );
    Ok(Json(StudyPage { items, next }))
}

/// One stored form of a member's result: `None` when the result has no such form.
async fn member_form(
    shared: &Shared,
    member: &MemberRow,
    hash: &str,
    form: ResultForm,
) -> Result<Option<String>, Problem> {
    match integrity::read_result(&shared.pool, hash, form).await {
        Ok(Some(text)) => Ok(text),
        Ok(None) => Err(Problem::damaged(
            &member.analysis_id,
            "the analysis succeeded but its result is missing",
        )),
        Err(ReadFailure::Damaged(what)) => Err(Problem::damaged(&member.analysis_id, what)),
        Err(ReadFailure::Sql(e)) => Err(Problem::from(e)),
    }
}

/// One member with its onsets, or for a calibration its fitted values and onset targets, when
/// it succeeded: read whole and verified, within the chunks' budget of
/// crate::service::result_stream while it is held.
async fn member_result(shared: &Shared, m: &MemberRow) -> Result<MemberResult, Problem> {
    let (mut onsets, mut calibration) = (None, None);
    if let (Some(queue::Status::Succeeded), Some(hash)) = (m.status, &m.input_hash) {
        let _held =
            result_stream::hold(&shared.pool, &shared.chunk_budget, hash, ResultForm::Onsets)
                .await
                .map_err(Problem::from)?;
        match member_form(shared, m, hash, ResultForm::Onsets).await? {
            Some(text) => {
                onsets = Some(
                    serde_json::from_str::<Vec<Value>>(&text)
                        .map_err(|e| Problem::damaged(&m.analysis_id, e))?,
                );
            }
            // only a sweep has onsets; a calibration's row is read from its answer
            None => {
                let _held =
                    result_stream::hold(&shared.pool, &shared.chunk_budget, hash, ResultForm::Json)
                        .await
                        .map_err(Problem::from)?;
                if let Some(text) = member_form(shared, m, hash, ResultForm::Json).await? {
                    calibration = study::CalibrationSummary::of_text(&text)
                        .map_err(|e| Problem::damaged(&m.analysis_id, e))?;
                }
            }
        }
    }
    Ok(MemberResult {
        index: m.index,
        variant: serde_json::from_str(&m.variant).unwrap_or(Value::Null),
        analysis_id: m.analysis_id.clone(),
        status: status_name(m).to_string(),
        onsets,
        calibration,
    })
}

/// The table's columns beyond its fixed ones, from every member: a first pass that reads the
/// members one at a time, each dropped before the next is read, so that damage is still a 500
/// naming the member before anything is sent.
async fn table_columns(
    shared: &Shared,
    axes: &[String],
    members: &[MemberRow],
) -> Result<study::TableColumns, Problem> {
    let mut names = study::SensitivityNames::default();
    let mut fitted = None;
    for m in members {
        let member = member_result(shared, m).await?;
        names.add(member.onsets.as_deref().unwrap_or(&[]));
        study::add_fitted(&mut fitted, &member);
    }
    Ok(study::TableColumns {
        sensitivities: names.finish(axes),
        fitted,
    })
}

/// How one member's rows are written: `(columns, rows, whether rows were written before)`.
type RowsText = fn(&[String], &[serde_json::Map<String, Value>], bool) -> String;

/// A study's table, sent member by member: a second pass reads each member's onsets again,
/// one at a time, and sends its rows, so that a connection holds one member's onsets, not the
/// study's. A member that cannot be read now (deleted meanwhile, or not within the request
/// timeout) ends the stream, which the client sees as an incomplete chunked transfer.
fn member_rows_stream(
    shared: Arc<Shared>,
    members: Vec<MemberRow>,
    row: StudyRow,
    names: study::TableColumns,
    line: RowsText,
) -> impl futures_util::Stream<Item = Result<Bytes, Problem>> + Send + 'static {
    let columns = study::columns_named(row.form, &row.axes, &names);
    futures_util::stream::try_unfold((0usize, false), move |(next, mut any)| {
        let shared = Arc::clone(&shared);
        let m = members.get(next).cloned();
        let row_form = row.form;
        let axes = row.axes.clone();
        let names = names.clone();
        let columns = columns.clone();
        async move {
            let Some(m) = m else {
                return Ok(None);
            };
            // the response has begun, so a stalled database can no longer be a 503: each
            // member's read has the request timeout, as a streamed result's chunks do
            // (crate::service::result_stream), after which the transfer ends
            let limit = shared.config.request_timeout;
            let member = tokio::time::timeout(limit, member_result(&shared, &m))
                .await
                .map_err(|_| {
                    Problem::new(
                        Kind::ServerTimeout,
                        format!(
                            "the database did not answer member {} within {} s",
                            m.index,
                            limit.as_secs_f64()
                        ),
                    )
                })??;
            let rows = study::member_rows(row_form, &axes, &names, &member);
            let text = line(&columns, &rows, any);
            any = any || !rows.is_empty();
            Ok(Some((Bytes::from(text), (next + 1, any))))
        }
    })
}

/// `GET /v1/studies/{id}/results`: `{"columns": [...], "rows": [{column: value}]}`, one row
/// per variant and onset (as far as the members have finished; `status` tells).
#[utoipa::path(
    get,
    path = "/v1/studies/{id}/results",
    tag = "studies",
    operation_id = "getStudyResults",
    summary = "Every variant's onsets and sensitivities, as JSON rows",
    description = "One row per variant and onset (one row with empty onset fields for a member without onsets, or not finished yet: `status` tells), keyed by `columns`: `variant_index`, the variant (`patch`, or `value[<name>]` per grid axis), `analysis_id`, `status`, `aero_model`, `blade_phase`, `kind`, `mode`, `parameter`, `onset_value`, `percent_nominal`, `frequency_hz`, then `d_value[<name>]` and `d_percent_nominal[<name>]` for every design variable with sensitivities. With calibration members, `converged`, `cost` and `fitted[<name>]` follow `status`, each onset target is a row (its fitted onset in the onset columns), and `onset_target_percent_nominal` and `coupled_with` follow the onset columns.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The table.", body = StudyResults),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn results(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, members) = study_or_404(&shared, &id).await?;
    let names = table_columns(&shared, &row.axes, &members).await?;
    // the object's fields as serde writes them, the rows (its last field) sent member by member
    let head = serde_json::to_string(&StudyResults {
        columns: study::columns_named(row.form, &row.axes, &names),
        rows: Vec::new(),
        done: StudyCounts::of(&members).status() == "done",
        id: row.id.clone(),
    })
    .map_err(Problem::internal)?;
    let open = head
        .strip_suffix("]}")
        .ok_or_else(|| Problem::internal("the table's rows are not its last field"))?
        .to_string();
    let rows = member_rows_stream(shared, members, row, names, |_, rows, any| {
        let mut text = String::new();
        for (k, row) in rows.iter().enumerate() {
            if any || k > 0 {
                text.push(',');
            }
            // a map of JSON values always serialises
            text.push_str(&serde_json::to_string(row).unwrap_or_default());
        }
        text
    });
    let body = futures_util::stream::once(async move { Ok::<_, Problem>(Bytes::from(open)) })
        .chain(rows)
        .chain(futures_util::stream::once(async {
            Ok::<_, Problem>(Bytes::from_static(b"]}"))
        }))
        .map_err(|p| std::io::Error::other(format!("{p:?}")));
    Ok((
        [(header::CONTENT_TYPE, "application/json")],
        Body::from_stream(body),
    )
        .into_response())
}

/// `GET /v1/studies/{id}/results.csv`: the same table as CSV.
#[utoipa::path(
    get,
    path = "/v1/studies/{id}/results.csv",
    tag = "studies",
    operation_id = "getStudyResultsCsv",
    summary = "Every variant's onsets and sensitivities, as CSV",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The table of `/v1/studies/{id}/results`, header line first.", body = String, content_type = "text/csv"),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn results_csv(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, members) = study_or_404(&shared, &id).await?;
    let names = table_columns(&shared, &row.axes, &members).await?;
    let header_line = study::csv_header(&study::columns_named(row.form, &row.axes, &names));
    let study_id = row.id.clone();
    let rows = member_rows_stream(shared, members, row, names, |columns, rows, _| {
        rows.iter().map(|r| study::csv_line(columns, r)).collect()
    });
    let body =
        futures_util::stream::once(async move { Ok::<_, Problem>(Bytes::from(header_line)) })
            .chain(rows)
            .map_err(|p| std::io::Error::other(format!("{p:?}")));
    let mut response = (
        [(
            header::CONTENT_TYPE,
            "text/csv; charset=utf-8; header=present",
        )],
        Body::from_stream(body),
    )
        .into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("inline; filename=\"study-{study_id}.csv\"")) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, v);
    }
    Ok(response)
}
