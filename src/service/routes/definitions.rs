//! Blades and rotors: stored definitions, validated on the way in. One implementation for
//! both kinds; [`definition_routes`] makes a kind's three documented handlers from it
//! (src/service/routes/blades.rs and rotors.rs give the paths and the prose).

use std::sync::Arc;

use axum::Json;
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde_json::{Value, json};

use super::{PageParams, parse_id};
use crate::service::engine::Definition;
use crate::service::problem::Problem;
use crate::service::retention;
use crate::service::state::Shared;
use crate::service::store::{self, DefinitionRow, DefinitionSummary, MAX_NAME_CHARS};
use crate::service::time::{now_ms, rfc3339};
use crate::validation::ValidationErrors;

fn base(kind: Definition) -> &'static str {
    match kind {
        Definition::Blade => "/v1/blades",
        Definition::Rotor => "/v1/rotors",
    }
}

fn view(kind: Definition, row: &DefinitionRow) -> Value {
    let definition: Value = serde_json::from_str(&row.definition).unwrap_or(Value::Null);
    json!({
        "id": row.id,
        "name": row.name,
        "created_at": rfc3339(row.created_at),
        "definition": definition,
        "links": { "self": format!("{}/{}", base(kind), row.id) },
    })
}

/// What a list shows of one definition (docs/SERVICE.md, "Bounds": lists show summaries).
fn summary(kind: Definition, row: &DefinitionSummary) -> Value {
    json!({
        "id": row.id,
        "name": row.name,
        "size_bytes": row.size_bytes,
        "created_at": rfc3339(row.created_at),
        "links": { "self": format!("{}/{}", base(kind), row.id) },
    })
}

/// Takes the service's own `name` (a string, optional, at most [`MAX_NAME_CHARS`]
/// characters) out of a submitted definition.
fn split_name(mut body: Value) -> Result<(Option<String>, Value), Problem> {
    let name = match body.as_object_mut().and_then(|o| o.remove("name")) {
        None => None,
        // at most MAX_NAME_CHARS, and no control characters (a NUL, an escape, a newline
        // or a bidirectional override would be copied into every listing)
        Some(Value::String(name)) => {
            let mut v = crate::validation::Validator::new();
            v.short_name("name", &name, MAX_NAME_CHARS);
            v.finish().map_err(Problem::validation)?;
            Some(name)
        }
        Some(_) => {
            return Err(Problem::validation(ValidationErrors::single(
                "/name",
                "must be a string",
            )));
        }
    };
    Ok((name, body))
}

/// A rotor's `"blade": "<id>"` replaced by the stored blade, for validation.
async fn with_blade_resolved(shared: &Shared, rotor: &Value) -> Result<Value, Problem> {
    let Some(Value::String(id)) = rotor.get("blade") else {
        return Ok(rotor.clone());
    };
    let blade = store::get(&shared.pool, Definition::Blade, id)
        .await?
        .and_then(|row| serde_json::from_str::<Value>(&row.definition).ok())
        .ok_or_else(|| {
            Problem::validation(ValidationErrors::single(
                "/blade",
                format!("no stored blade with id '{id}'"),
            ))
        })?;
    let mut resolved = rotor.clone();
    resolved["blade"] = blade;
    Ok(resolved)
}

/// Stores a definition once the core's validator accepts it. The definition is kept as
/// submitted (a rotor's blade reference stays a reference; stored blades never change).
pub async fn create(
    shared: Arc<Shared>,
    kind: Definition,
    body: Value,
) -> Result<Response, Problem> {
    let (name, body) = split_name(body)?;
    let resolved = match kind {
        Definition::Rotor => with_blade_resolved(&shared, &body).await?,
        Definition::Blade => body.clone(),
    };
    let engine = Arc::clone(&shared.engine);
    tokio::task::spawn_blocking(move || engine.validate_definition(kind, &resolved))
        .await
        .map_err(Problem::internal)?
        .map_err(Problem::validation)?;
    let row = DefinitionRow {
        id: uuid::Uuid::now_v7().to_string(),
        name,
        definition: body.to_string(),
        created_at: now_ms(),
    };
    let incoming = retention::incoming_bytes([row.definition.as_str()]);
    retention::ensure_room(&shared, incoming).await?;
    store::insert(&shared.pool, kind, &row).await?;
    let location = format!("{}/{}", base(kind), row.id);
    let mut response = (StatusCode::CREATED, Json(view(kind, &row))).into_response();
    if let Ok(v) = HeaderValue::from_str(&location) {
        response.headers_mut().insert(header::LOCATION, v);
    }
    Ok(response)
}

/// A stored definition, answered within the chunks' budget (it may be about the body limit,
/// and a client may stop reading it).
pub async fn get(
    shared: &Shared,
    kind: Definition,
    id: &str,
) -> Result<axum::response::Response, Problem> {
    let id = parse_id(kind.noun(), id)?;
    let row = store::get(&shared.pool, kind, &id)
        .await?
        .ok_or_else(|| Problem::not_found(kind.noun(), &id))?;
    let len = row.definition.len();
    Ok(
        crate::service::result_stream::budgeted_json(&shared.chunk_budget, len, || {
            view(kind, &row)
        })
        .await,
    )
}

pub async fn list(
    shared: &Shared,
    kind: Definition,
    page: PageParams,
) -> Result<Json<Value>, Problem> {
    let limit = page.limit()?;
    let rows = store::list(&shared.pool, kind, page.before()?.as_deref(), limit).await?;
    let items = rows.iter().map(|r| (r.id.as_str(), summary(kind, r)));
    Ok(Json(page.page(base(kind), limit, items)))
}

/// The handlers of one kind of stored definition: `create` (`POST` on the collection), `get`
/// (`GET` of one) and `list` (`GET` of the collection), each with its `#[utoipa::path]`, in
/// the module that invokes it. The strings are the contract's (openapi/openapi.yaml).
macro_rules! definition_routes {
    (
        kind: $kind:ident,
        collection: $collection:tt,
        item: $item:tt,
        create: {
            operation_id: $create_id:tt,
            summary: $create_summary:tt,
            description: $create_description:tt,
            body: $create_body:ident $(,)?
        },
        get: { operation_id: $get_id:tt, summary: $get_summary:tt, found: $found:tt $(,)? },
        list: { operation_id: $list_id:tt, summary: $list_summary:tt $(,)? } $(,)?
    ) => {
        #[utoipa::path(
            post,
            path = $collection,
            tag = "definitions",
            operation_id = $create_id,
            summary = $create_summary,
            description = $create_description,
            request_body(content = crate::service::openapi::schemas::$create_body, content_type = "application/json"),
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
            axum::extract::State(shared): axum::extract::State<
                std::sync::Arc<crate::service::state::Shared>,
            >,
            crate::service::extract::JsonBody(body): crate::service::extract::JsonBody,
        ) -> Result<axum::response::Response, crate::service::problem::Problem> {
            super::definitions::create(shared, crate::service::engine::Definition::$kind, body)
                .await
        }

        #[utoipa::path(
            get,
            path = $item,
            tag = "definitions",
            operation_id = $get_id,
            summary = $get_summary,
            params(("id" = uuid::Uuid, Path, description = "A UUID as the service issued it.")),
            responses(
                (status = 401, response = crate::service::openapi::responses::Unauthorized),
                (status = 200, description = $found, body = crate::service::openapi::schemas::StoredDefinition),
                (status = 404, response = crate::service::openapi::responses::NotFound)
            )
        )]
        pub async fn get(
            axum::extract::State(shared): axum::extract::State<
                std::sync::Arc<crate::service::state::Shared>,
            >,
            axum::extract::Path(id): axum::extract::Path<String>,
        ) -> Result<axum::response::Response, crate::service::problem::Problem> {
            super::definitions::get(&shared, crate::service::engine::Definition::$kind, &id).await
        }

        #[utoipa::path(
            get,
            path = $collection,
            tag = "definitions",
            operation_id = $list_id,
            summary = $list_summary,
            params(("limit" = Option<i64>, Query, description = "Items per page (default 20)."), ("before" = Option<uuid::Uuid>, Query, description = "The id of the last item of the previous page (see `next`); anything that is not an id is a 400.")),
            responses(
                (status = 401, response = crate::service::openapi::responses::Unauthorized),
                (status = 200, description = "One page.", body = crate::service::openapi::schemas::DefinitionPage),
                (status = 400, response = crate::service::openapi::responses::BadRequest)
            )
        )]
        pub async fn list(
            axum::extract::State(shared): axum::extract::State<
                std::sync::Arc<crate::service::state::Shared>,
            >,
            crate::service::extract::QueryParams(page): crate::service::extract::QueryParams<
                super::PageParams,
            >,
        ) -> Result<axum::Json<serde_json::Value>, crate::service::problem::Problem> {
            super::definitions::list(&shared, crate::service::engine::Definition::$kind, page)
                .await
        }
    };
}
pub(super) use definition_routes;
