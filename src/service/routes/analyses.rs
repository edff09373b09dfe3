//! `/v1/analyses`: submit, poll (and long-poll), cancel, list, and fetch results.

use std::sync::Arc;
use std::time::Duration;

use axum::Json;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Deserialize;
use serde_json::{Value, json};
use tokio::time::Instant;

use super::{PageParams, idempotency, parse_id};
use crate::service::admission::{self, Definitions};
use crate::service::digest::canonical;
use crate::service::extract::{JsonBody, QueryParams};
use crate::service::integrity::ReadFailure;
use crate::service::problem::{Kind, Problem};
use crate::service::queue::{
    self, AnalysisRow, CancelOutcome, NewAnalysis, ResultForm, Status, SubmitOutcome,
};
use crate::service::result_stream::{self, Payload};
use crate::service::retention;
use crate::service::state::Shared;
use crate::service::time::{now_ms, rfc3339};

fn location(id: &str) -> String {
    format!("/v1/analyses/{id}")
}

/// The representation of an analysis. Progress of a run in this process is read from its worker
/// (fresher than the row, which is written every `progress_interval`).
fn view(shared: &Shared, row: &AnalysisRow) -> Value {
    let (done, total) = match (row.status, shared.runs.progress(&row.id)) {
        (Status::Running, Some((d, t))) => (
            i64::try_from(d).unwrap_or(i64::MAX),
            i64::try_from(t).unwrap_or(i64::MAX),
        ),
        _ => (row.points_done, row.points_total),
    };
    let base = location(&row.id);
    let mut links = json!({ "self": base });
    if row.status == Status::Succeeded {
        links["results"] = json!(format!("{base}/results"));
        links["results_csv"] = json!(format!("{base}/results.csv"));
        links["plot_svg"] = json!(format!("{base}/plot.svg"));
        if row.has_onsets {
            links["onsets"] = json!(format!("{base}/onsets"));
        }
    }
    json!({
        "id": row.id,
        "kind": row.kind,
        "status": row.status.as_str(),
        "progress": { "points_done": done, "points_total": total },
        "created_at": rfc3339(row.created_at),
        "started_at": row.started_at.map(rfc3339),
        "finished_at": row.finished_at.map(rfc3339),
        "error": row.error,
        "cancel_requested": row.cancel_requested,
        "reused_result": row.reused_result,
        "links": links,
    })
}

/// The document resolved on the runtime, then admitted on the blocking pool (its one parse);
/// its problems answered as a validation failure.
async fn prepare(shared: &Arc<Shared>, mut document: Value) -> Result<NewAnalysis, Problem> {
    let submitted = canonical(&document);
    admission::resolve(shared, &mut Definitions::default(), &mut document)
        .await?
        .map_err(Problem::validation)?;
    let shared = Arc::clone(shared);
    let admitted = tokio::task::spawn_blocking(move || {
        admission::admit(&shared, &document, submitted, now_ms())
    })
    .await
    .map_err(Problem::internal)?;
    admitted.map(|a| a.analysis).map_err(Problem::validation)
}

fn respond(shared: &Shared, outcome: SubmitOutcome) -> Result<Response, Problem> {
    let accepted = |row: &AnalysisRow, replayed| {
        idempotency::accepted(&location(&row.id), view(shared, row), replayed)
    };
    match outcome {
        SubmitOutcome::Created(row) => {
            if row.status == Status::Queued {
                shared.work.notify();
            }
            Ok(accepted(&row, false))
        }
        SubmitOutcome::Replayed(row) => Ok(accepted(&row, true)),
        SubmitOutcome::KeyReused => Err(idempotency::key_reused()),
        SubmitOutcome::QueueFull => Err(idempotency::queue_full(format!(
            "{} analyses are queued or running; retry later",
            shared.config.queue_capacity
        ))),
    }
}

/// `POST /v1/analyses`
#[utoipa::path(
    post,
    path = "/v1/analyses",
    tag = "analyses",
    operation_id = "submitAnalysis",
    summary = "Submit an analysis",
    description = "The body is an analysis document, the same that `rotorflutter run` takes; a blade or rotor may be inline or referenced by the id of a stored definition. The document is validated before it is queued (every offending field is reported at once).\n\n`202` means the submission is committed to the database. A submission whose canonical input (keys sorted, references resolved) equals that of an analysis that already succeeded reuses the stored result: it is answered `succeeded` at once with `reused_result: true`. With an `Idempotency-Key`, a retry of the same request answers the analysis of the first (header `Idempotent-Replayed: true`); the same key with a different body is a `422`.",
    params(("Idempotency-Key" = Option<String>, Header, description = "A client-chosen key (1-255 visible ASCII characters) that makes retries safe.")),
    request_body(content = crate::analysis::AnalysisDocument, content_type = "application/json"),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 202, description = "Accepted (committed); poll the `Location`.", body = crate::service::openapi::schemas::Analysis, headers(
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
        && let Some(outcome) = queue::lookup_key(&shared.pool, key).await?
    {
        return respond(&shared, outcome);
    }
    let new = prepare(&shared, body).await?;
    // the file, the free space and the quota, just before the write
    retention::ensure_room(&shared, retention::incoming_bytes([new.document.as_str()])).await?;
    let outcome = queue::submit(
        &shared.pool,
        new,
        key.as_ref(),
        shared.config.queue_capacity,
    )
    .await?;
    respond(&shared, outcome)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaitParams {
    /// Long-poll: seconds to wait for a terminal status.
    wait: Option<f64>,
}

async fn row_or_404(shared: &Shared, id: &str) -> Result<AnalysisRow, Problem> {
    match queue::get(&shared.pool, id).await {
        Ok(Some(row)) => Ok(row),
        Ok(None) => Err(Problem::not_found("analysis", id)),
        // a column that does not decode (an unknown status, text that is not UTF-8): damage
        Err(e @ (sqlx::Error::Decode(_) | sqlx::Error::ColumnDecode { .. })) => {
            Err(Problem::damaged(id, format!("its row cannot be read: {e}")))
        }
        Err(e) => Err(Problem::from(e)),
    }
}

/// `Retry-After` of a long-poll refused for want of a slot, in seconds.
const LONG_POLL_RETRY_AFTER_S: u64 = 1;

/// One of the long-polls that may wait at once (crate::service::state::long_poll_slots).
fn long_poll_slot(shared: &Shared) -> Result<tokio::sync::SemaphorePermit<'_>, Problem> {
    shared.long_polls.try_acquire().map_err(|_| {
        Problem::new(
            Kind::Unavailable,
            "as many long-polls are waiting as the service allows (half its connection \
             limit); retry later, or ask without wait",
        )
        .retry_after(LONG_POLL_RETRY_AFTER_S)
    })
}

/// `GET /v1/analyses/{id}[?wait=SECONDS]`
#[utoipa::path(
    get,
    path = "/v1/analyses/{id}",
    tag = "analyses",
    operation_id = "getAnalysis",
    summary = "Status, progress, timestamps and error of an analysis",
    description = "With `wait`, a long-poll: answers as soon as the analysis reaches a terminal status (`succeeded`, `failed`, `cancelled`), or when `wait` seconds have passed, with its status then. `wait` is capped by the server's configured maximum (60 s by default). At most half the connection limit of long-polls wait at once; beyond that a long-poll is `503` with `Retry-After`.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it."), ("wait" = Option<f64>, Query, description = "Seconds to wait for a terminal status (a non-negative number).")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The analysis.", body = crate::service::openapi::schemas::Analysis),
        (status = 400, response = crate::service::openapi::responses::BadRequest),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 500, response = crate::service::openapi::responses::DamagedResult),
        (status = 503, response = crate::service::openapi::responses::Unavailable)
    )
)]
pub async fn get(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
    QueryParams(params): QueryParams<WaitParams>,
) -> Result<Json<Value>, Problem> {
    let id = parse_id("analysis", &id)?;
    let wait = match params.wait {
        None => Duration::ZERO,
        Some(w) if w.is_finite() && w >= 0.0 => {
            Duration::from_secs_f64(w.min(shared.config.max_wait.as_secs_f64()))
        }
        Some(w) => {
            return Err(Problem::new(
                Kind::BadRequest,
                format!("wait must be a non-negative number of seconds (got {w})"),
            ));
        }
    };
    let deadline = Instant::now() + wait;
    // subscribe before reading, so that a change between the read and the wait is not missed
    let mut events = shared.events.subscribe();
    let mut slot = None;
    loop {
        let row = row_or_404(&shared, &id).await?;
        if row.status.is_terminal() || shared.is_stopping() || Instant::now() >= deadline {
            return Ok(Json(view(&shared, &row)));
        }
        if slot.is_none() {
            slot = Some(long_poll_slot(&shared)?);
        }
        // this process announces its own runs' changes; another instance sharing the database
        // cannot, so the row is read again at least every poll interval (bounded polling)
        let wake = deadline.min(Instant::now() + shared.config.poll_interval);
        match tokio::time::timeout_at(wake, events.changed()).await {
            Ok(Ok(())) | Err(_) => {}
            Ok(Err(_)) => {
                return Ok(Json(view(&shared, &row_or_404(&shared, &id).await?)));
            }
        }
    }
}

/// `DELETE /v1/analyses/{id}`: a queued analysis is cancelled at once (200); a running one stops
/// at its next point (202); a succeeded or failed one is deleted with its stored results (204;
/// a result another analysis of the same input refers to stays for that one); a cancelled one
/// stays cancelled (200).
#[utoipa::path(
    delete,
    path = "/v1/analyses/{id}",
    tag = "analyses",
    operation_id = "cancelAnalysis",
    summary = "Cancel an analysis",
    description = "A queued analysis is cancelled at once (`200`, status `cancelled`). A running one stops at its next point (`202`, `cancel_requested: true`; poll until `cancelled`). Cancelling a cancelled analysis again answers `200`. A succeeded or failed analysis is deleted with its stored results (`204`; afterwards the analysis is `404`; a result that another analysis of the same input refers to stays for that analysis).",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "Cancelled.", body = crate::service::openapi::schemas::Analysis),
        (status = 202, description = "Cancellation requested; the worker stops at its next point.", body = crate::service::openapi::schemas::Analysis),
        (status = 204, description = "The finished analysis and its stored results were deleted."),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 503, response = crate::service::openapi::responses::StorageUnavailable),
        (status = 507, response = crate::service::openapi::responses::StorageFull)
    )
)]
pub async fn cancel(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let id = parse_id("analysis", &id)?;
    match queue::cancel(&shared.pool, &id, now_ms()).await? {
        CancelOutcome::Cancelled(row) => {
            shared.announce();
            Ok((StatusCode::OK, Json(view(&shared, &row))).into_response())
        }
        CancelOutcome::Requested(row) => {
            shared.runs.cancel_by_client(&id);
            Ok((StatusCode::ACCEPTED, Json(view(&shared, &row))).into_response())
        }
        CancelOutcome::AlreadyFinished(row) if row.status == Status::Cancelled => {
            Ok((StatusCode::OK, Json(view(&shared, &row))).into_response())
        }
        CancelOutcome::AlreadyFinished(_) => {
            if retention::delete_finished(&shared.pool, &id).await? {
                shared.announce();
                Ok(StatusCode::NO_CONTENT.into_response())
            } else {
                // deleted meanwhile by another request (or by retention)
                Err(Problem::not_found("analysis", &id))
            }
        }
        CancelOutcome::NotFound => Err(Problem::not_found("analysis", &id)),
    }
}

/// `GET /v1/analyses?limit=&before=`: newest first.
#[utoipa::path(
    get,
    path = "/v1/analyses",
    tag = "analyses",
    operation_id = "listAnalyses",
    summary = "List analyses, newest first",
    params(("limit" = Option<i64>, Query, description = "Items per page (default 20)."), ("before" = Option<uuid::Uuid>, Query, description = "The id of the last item of the previous page (see `next`); anything that is not an id is a 400.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "One page.", body = crate::service::openapi::schemas::AnalysisPage),
        (status = 400, response = crate::service::openapi::responses::BadRequest)
    )
)]
pub async fn list(
    State(shared): State<Arc<Shared>>,
    QueryParams(page): QueryParams<PageParams>,
) -> Result<Json<Value>, Problem> {
    let limit = page.limit()?;
    let rows = queue::list(&shared.pool, page.before()?.as_deref(), limit).await?;
    let items = rows.iter().map(|r| (r.id.as_str(), view(&shared, r)));
    Ok(Json(page.page("/v1/analyses", limit, items)))
}

/// Which media type of the results a request asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Representation {
    Json,
    Csv,
}

/// Content negotiation between JSON (the default) and CSV by `Accept`, as the 406 layer reads
/// it (crate::service::negotiate::choose: the higher `q` of each type's most specific range,
/// then the more specific range, then the one listed first).
fn negotiate(headers: &HeaderMap) -> Result<Representation, Problem> {
    let Some(accept) = headers.get(header::ACCEPT).and_then(|v| v.to_str().ok()) else {
        return Ok(Representation::Json);
    };
    match crate::service::negotiate::choose(accept, &["application/json", "text/csv"]) {
        Some("text/csv") => Ok(Representation::Csv),
        Some(_) => Ok(Representation::Json),
        None => Err(Problem::new(
            Kind::NotAcceptable,
            "results are served as application/json or text/csv",
        )),
    }
}

/// The row of a succeeded analysis (a 409 naming its status otherwise).
async fn succeeded(shared: &Shared, id: &str) -> Result<AnalysisRow, Problem> {
    let id = parse_id("analysis", id)?;
    let row = row_or_404(shared, &id).await?;
    if row.status != Status::Succeeded {
        let detail = match (&row.status, &row.error) {
            (Status::Failed, Some(e)) => format!("the analysis failed and has no results: {e}"),
            (status, _) => format!("the analysis is {} and has no results", status.as_str()),
        };
        return Err(Problem::new(Kind::Conflict, detail));
    }
    Ok(row)
}

/// What a read of a succeeded analysis's result answers: the form (`None` when the result
/// lacks it), or the problem of a result that is missing, damaged or unreadable.
fn found<T>(id: &str, read: Result<Option<Option<T>>, ReadFailure>) -> Result<Option<T>, Problem> {
    match read {
        Ok(Some(body)) => Ok(body),
        Ok(None) => Err(Problem::damaged(
            id,
            "the analysis succeeded but its result is missing",
        )),
        Err(ReadFailure::Damaged(what)) => Err(Problem::damaged(id, what)),
        Err(ReadFailure::Sql(e)) => Err(Problem::from(e)),
    }
}

/// One form of the result, verified and then streamed from the database in chunks.
async fn streamed(
    shared: &Shared,
    id: &str,
    form: ResultForm,
) -> Result<(AnalysisRow, Option<Payload>), Problem> {
    let row = succeeded(shared, id).await?;
    let read = result_stream::open(&shared.pool, &shared.chunk_budget, &row.input_hash, form).await;
    let body = found(&row.id, read)?.map(|p| p.with_read_limit(shared.config.request_timeout));
    Ok((row, body))
}

fn json_text(body: impl IntoResponse) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], body).into_response()
}

fn csv_text(id: &str, body: Payload) -> Response {
    let mut response = (
        [(
            header::CONTENT_TYPE,
            "text/csv; charset=utf-8; header=present",
        )],
        body,
    )
        .into_response();
    if let Ok(v) = HeaderValue::from_str(&format!("inline; filename=\"analysis-{id}.csv\"")) {
        response
            .headers_mut()
            .insert(header::CONTENT_DISPOSITION, v);
    }
    response
}

/// `GET /v1/analyses/{id}/results`: JSON, or CSV with `Accept: text/csv`.
#[utoipa::path(
    get,
    path = "/v1/analyses/{id}/results",
    tag = "analyses",
    operation_id = "getResults",
    summary = "The results, as JSON or (with Accept: text/csv) CSV",
    description = "Content negotiation by `Accept` (q-values honoured; JSON when absent). The CSV is the table of the output contract, header line first, stored at completion.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The results.", content(
            (crate::analysis::AnalysisOutput = "application/json"),
            (String = "text/csv")
        ), headers(("Vary" = String, description = "`accept`: the representation depends on it."))),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 406, response = crate::service::openapi::responses::NotAcceptable),
        (status = 409, response = crate::service::openapi::responses::Conflict),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn results(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
    headers: HeaderMap,
) -> Result<Response, Problem> {
    let representation = negotiate(&headers)?;
    let form = match representation {
        Representation::Json => ResultForm::Json,
        Representation::Csv => ResultForm::Csv,
    };
    let (row, body) = streamed(&shared, &id, form).await?;
    let body = body.unwrap_or_else(Payload::empty);
    let mut response = match representation {
        Representation::Json => json_text(body),
        Representation::Csv => csv_text(&row.id, body),
    };
    response
        .headers_mut()
        .insert(header::VARY, HeaderValue::from_static("accept"));
    Ok(response)
}

/// `GET /v1/analyses/{id}/results.csv`
#[utoipa::path(
    get,
    path = "/v1/analyses/{id}/results.csv",
    tag = "analyses",
    operation_id = "getResultsCsv",
    summary = "The results as CSV",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The CSV table, header line first.", content_type = "text/csv", body = String),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 409, response = crate::service::openapi::responses::Conflict),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn results_csv(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, body) = streamed(&shared, &id, ResultForm::Csv).await?;
    Ok(csv_text(&row.id, body.unwrap_or_else(Payload::empty)))
}

/// `GET /v1/analyses/{id}/onsets`: the flutter onsets of a sweep.
#[utoipa::path(
    get,
    path = "/v1/analyses/{id}/onsets",
    tag = "analyses",
    operation_id = "getOnsets",
    summary = "The flutter onsets of a sweep",
    description = "For the kinds that find flutter onsets (`flutter_sweep`; an empty list when no mode crosses the threshold). Other kinds answer `404` with a detail that says so.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The onsets.", body = crate::service::openapi::schemas::Onsets),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 409, response = crate::service::openapi::responses::Conflict),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn onsets(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, body) = streamed(&shared, &id, ResultForm::Onsets).await?;
    body.map(json_text).ok_or_else(|| {
        Problem::new(
            Kind::NotFound,
            format!("a {} analysis has no flutter onsets", row.kind),
        )
    })
}

/// `GET /v1/analyses/{id}/plot.svg`: frequency and damping against the sweep parameter with
/// the onsets marked (a sweep), the Campbell diagram (a fan plot), or the section response.
#[utoipa::path(
    get,
    path = "/v1/analyses/{id}/plot.svg",
    tag = "analyses",
    operation_id = "getPlotSvg",
    summary = "The result as an SVG picture",
    description = "A flutter sweep: frequency and damping ratio against the sweep parameter, one line per tracked mode, one panel pair per aerodynamic model, flutter onsets marked, the zero damping line and (rotors) the nominal speed and n/rev lines. A fan plot: the Campbell diagram. A section response: amplitude and phase, or the pitch-step history. Rendered once when the analysis succeeds.",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The picture.", content_type = "image/svg+xml", body = String),
        (status = 404, response = crate::service::openapi::responses::NotFound),
        (status = 409, response = crate::service::openapi::responses::Conflict),
        (status = 500, response = crate::service::openapi::responses::DamagedResult)
    )
)]
pub async fn plot_svg(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Response, Problem> {
    let (row, body) = streamed(&shared, &id, ResultForm::Svg).await?;
    let svg = body.ok_or_else(|| {
        Problem::new(
            Kind::NotFound,
            format!(
                "analysis {} was stored before plots were kept; submit it again",
                row.id
            ),
        )
    })?;
    Ok(([(header::CONTENT_TYPE, "image/svg+xml")], svg).into_response())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn accept(v: &str) -> Result<Representation, Problem> {
        let mut h = HeaderMap::new();
        h.insert(header::ACCEPT, HeaderValue::from_str(v).unwrap());
        negotiate(&h)
    }

    #[test]
    fn negotiation_prefers_the_highest_q() {
        assert_eq!(negotiate(&HeaderMap::new()).unwrap(), Representation::Json);
        assert_eq!(accept("text/csv").unwrap(), Representation::Csv);
        assert_eq!(accept("*/*").unwrap(), Representation::Json);
        assert_eq!(
            accept("application/json;q=0.5, text/csv").unwrap(),
            Representation::Csv
        );
        assert_eq!(
            accept("text/csv;q=0.2, application/json;q=0.9").unwrap(),
            Representation::Json
        );
        assert_eq!(accept("image/png").unwrap_err().kind(), Kind::NotAcceptable);
        assert_eq!(
            accept("text/csv;q=0").unwrap_err().kind(),
            Kind::NotAcceptable
        );
    }
}
