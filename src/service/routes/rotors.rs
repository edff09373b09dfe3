//! `/v1/rotors`: stored rotor definitions.

use std::sync::Arc;

use axum::Json;
use axum::extract::{Path, State};
use axum::response::Response;
use serde_json::Value;

use super::{PageParams, definitions};
use crate::service::engine::Definition;
use crate::service::extract::{JsonBody, QueryParams};
use crate::service::problem::Problem;
use crate::service::state::Shared;

#[utoipa::path(
    post,
    path = "/v1/rotors",
    tag = "definitions",
    operation_id = "createRotor",
    summary = "Store a rotor definition",
    description = "A blade (inline or `\"blade\": \"<id>\"`) with blade count, radius, nominal rotor speed, collective, density and climb speed. Analyses reference it by id (`\"rotor\": \"<id>\"`).",
    request_body(content = crate::service::openapi::schemas::RotorDefinition, content_type = "application/json"),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 201, description = "Stored.", body = crate::service::openapi::schemas::StoredDefinition, headers(("Location" = String, description = "The path of the created resource."))),
        (status = 400, response = crate::service::openapi::responses::BadRequest),
        (status = 413, response = crate::service::openapi::responses::PayloadTooLarge),
        (status = 415, response = crate::service::openapi::responses::UnsupportedMediaType),
        (status = 422, response = crate::service::openapi::responses::ValidationFailed),
        (status = 503, response = crate::service::openapi::responses::StorageUnavailable),
        (status = 507, response = crate::service::openapi::responses::StorageFull)
    )
)]
pub async fn create(
    State(shared): State<Arc<Shared>>,
    JsonBody(body): JsonBody,
) -> Result<Response, Problem> {
    definitions::create(shared, Definition::Rotor, body).await
}

#[utoipa::path(
    get,
    path = "/v1/rotors/{id}",
    tag = "definitions",
    operation_id = "getRotor",
    summary = "A stored rotor",
    params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "The rotor.", body = crate::service::openapi::schemas::StoredDefinition),
        (status = 404, response = crate::service::openapi::responses::NotFound)
    )
)]
pub async fn get(
    State(shared): State<Arc<Shared>>,
    Path(id): Path<String>,
) -> Result<Json<Value>, Problem> {
    definitions::get(&shared, Definition::Rotor, &id).await
}

#[utoipa::path(
    get,
    path = "/v1/rotors",
    tag = "definitions",
    operation_id = "listRotors",
    summary = "List stored rotors, newest first",
    params(("limit" = Option<i64>, Query, description = "Items per page (default 20)."), ("before" = Option<String>, Query, description = "The id of the last item of the previous page (see `next`).")),
    responses(
        (status = 401, response = crate::service::openapi::responses::Unauthorized),
        (status = 200, description = "One page.", body = crate::service::openapi::schemas::DefinitionPage),
        (status = 400, response = crate::service::openapi::responses::BadRequest)
    )
)]
pub async fn list(
    State(shared): State<Arc<Shared>>,
    QueryParams(page): QueryParams<PageParams>,
) -> Result<Json<Value>, Problem> {
    definitions::list(&shared, Definition::Rotor, page).await
}
