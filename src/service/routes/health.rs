//! `/healthz` (liveness: the process answers) and `/readyz` (readiness: the database answers
//! and can be written, its file is the one the service opened and has room, the workers run, and
//! the service is not shutting down). Not ready is a 503 problem with `Retry-After` whose
//! detail says why.

use std::sync::Arc;
use std::sync::atomic::Ordering;

use axum::Json;
use axum::extract::State;
use serde_json::{Value, json};

use crate::service::problem::{Kind, Problem};
use crate::service::queue;
use crate::service::state::Shared;
use crate::service::storage::STORAGE_RETRY_AFTER_S;
use crate::service::time::now_ms;

#[utoipa::path(
    get,
    path = "/healthz",
    tag = "operation",
    operation_id = "healthz",
    summary = "Liveness",
    description = "Answers while the process serves HTTP.",
    security(()),
    responses((status = 200, description = "The process is alive.", body = crate::service::openapi::schemas::Health))
)]
pub async fn healthz() -> Json<Value> {
    Json(json!({ "status": "ok" }))
}

#[utoipa::path(
    get,
    path = "/readyz",
    tag = "operation",
    operation_id = "readyz",
    summary = "Readiness",
    description = "Ready when the database answers and can be written, its file is still the one the service opened, its file system keeps the configured free space, no write failed in the last few seconds, every worker thread runs and the service is not shutting down. Otherwise `503` (`unavailable`) whose detail says why, with `Retry-After`.",
    security(()),
    responses(
        (status = 200, description = "Ready to take work.", body = crate::service::openapi::schemas::Readiness),
        (status = 503, response = crate::service::openapi::responses::Unavailable)
    )
)]
pub async fn readyz(State(shared): State<Arc<Shared>>) -> Result<Json<Value>, Problem> {
    if shared.is_stopping() {
        return Err(Problem::new(
            Kind::Unavailable,
            "the service is shutting down",
        ));
    }
    let counts = queue::counts(&shared.pool).await.map_err(|e| {
        Problem::new(
            Kind::Unavailable,
            format!("the database does not answer: {e}"),
        )
        .retry_after(STORAGE_RETRY_AFTER_S)
    })?;
    if let Err(reason) = shared.storage.readiness(&shared.pool, now_ms()).await {
        return Err(
            Problem::new(Kind::Unavailable, format!("storage: {reason}"))
                .retry_after(STORAGE_RETRY_AFTER_S),
        );
    }
    let live = shared.live_workers.load(Ordering::SeqCst);
    if live < shared.config.workers {
        return Err(Problem::new(
            Kind::Unavailable,
            format!("{live} of {} workers are running", shared.config.workers),
        ));
    }
    let count = |s: &str| counts.iter().find(|(k, _)| k == s).map_or(0, |(_, n)| *n);
    Ok(Json(json!({
        "status": "ready",
        "workers": live,
        "storage": {
            "free_bytes": shared.storage.free_bytes(),
            "min_free_bytes": shared.config.min_free_bytes,
            "quota_bytes": shared.config.quota_bytes,
        },
        "queue": {
            "queued": count("queued"),
            "running": count("running"),
            "capacity": shared.config.queue_capacity,
        },
    })))
}
