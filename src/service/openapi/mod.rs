//! The OpenAPI 3.1 contract, generated from the code: `openapi/openapi.yaml` is what
//! [`yaml`] returns for the service's router (`rotorflutter openapi > openapi/openapi.yaml`
//! writes it; the test `tests/product/openapi_drift.rs` fails when the committed file differs).
//!
//! Where it comes from:
//!
//! - the paths: every handler's `#[utoipa::path]` (src/service/routes), collected by the router
//!   itself (`api_routes` in src/service/app.rs, utoipa-axum's `OpenApiRouter`), which hands
//!   them to [`document`]: a route cannot be served without its documentation;
//! - the schemas: `#[derive(ToSchema)]` on the types the documents deserialize into and the
//!   outputs serialize from (src/analysis, src/structure, src/aero, src/aeroelastic), and on
//!   the service's own answers ([`schemas`]);
//! - the reusable problem answers: [`responses`];
//! - the bounds the validators enforce: [`bounds`], from the same constants the validators use;
//! - the passes of [`finish`], which state what serde's attributes say but utoipa's schemas do
//!   not: an internally tagged enum's tag inside its variants (which deny unknown fields), a
//!   blade or rotor given by the id of a stored definition, the optional `name` of a stored
//!   definition, and the cross-field rules JSON Schema can state (exactly one nominal rotor
//!   speed; a rotor or a blade).

pub mod bounds;
mod examples;
pub mod responses;
pub mod schemas;

use serde_json::{Map, Value, json};
use utoipa::OpenApi;

/// The parts of the contract that are not a handler's: the prose, the components that the
/// handlers' annotations name.
#[derive(OpenApi)]
#[openapi(components(
    schemas(
        schemas::Problem,
        crate::validation::FieldError,
        schemas::NamedBlade,
        schemas::RotorDefinition,
        crate::structure::BladeDefinition,
        crate::analysis::definitions::Rotor,
    ),
    responses(
        responses::Unauthorized,
        responses::BadRequest,
        responses::NotFound,
        responses::NotAcceptable,
        responses::Conflict,
        responses::PayloadTooLarge,
        responses::RequestTimeout,
        responses::ServerTimeout,
        responses::UnsupportedMediaType,
        responses::ValidationFailed,
        responses::QueueFull,
        responses::Unavailable,
        responses::StorageUnavailable,
        responses::StorageFull,
        responses::DamagedResult,
        responses::Internal,
    )
))]
pub struct ApiDoc;

/// The description of the API as a whole (`info.description`).
const DESCRIPTION: &str = "\
Submit analysis documents (the same JSON that `rotorflutter run` takes), poll or long-poll
their status, and fetch results as JSON or CSV. Analyses run on a pool of at most two worker
threads; the queue lives in SQLite, so a `202 Accepted` submission survives a crash.

Every error is `application/problem+json` (RFC 9457) with a stable `type`
(`urn:rotorflutter:problem:<slug>`), a `title`, the `status`, a human `detail` and, for
validation failures, `errors`: every offending field by JSON pointer (RFC 6901).

Units are SI and named in every field (`chord_m`, `rotor_speed_rad_s`); angles are degrees
where the name says so (`pitch_step_deg`).

Every response carries an `x-request-id` header (the client's own, or a generated UUID).

Authentication is optional: when the server is started with a token (`--auth-token`,
`ROTORFLUTTER_AUTH_TOKEN` or `ROTORFLUTTER_AUTH_TOKEN_FILE`), every operation but `/healthz`
and `/readyz` requires `Authorization: Bearer <token>` and answers `401` (`unauthorized`,
with `WWW-Authenticate: Bearer`) without it. Without a configured token nothing is required.

Storage: a write refused because the database's file system is full (or has less than the
configured free space, or the database is above its size quota with nothing finished left
to evict) answers `507` (`storage-full`); one refused because the database cannot be written
(read-only, failing, locked, or its file was deleted or replaced under the server) answers
`503` (`storage-unavailable`); both carry `Retry-After`, and `/readyz` is not ready meanwhile.
Each stored result carries a checksum verified on every read: a damaged one is a `500`
(`damaged-result`) naming the analysis, never served. Finished analyses and their results
are deleted after the configured retention (30 days by default); above the size quota the
oldest finished analyses are evicted first. A body whose objects repeat a key is a `400`
(`duplicate-key`); a validation answer lists the first 100 problems and counts them all.

The request schemas carry the bounds the service enforces (generated from the validators'
own constants). Rules between fields that JSON Schema cannot state (stations in increasing
radius, a hinge inside the blade root, `from` below `to`, an inter-blade phase below the
blade count, the admission bound on an analysis's estimated cost, a reference to a stored
definition that exists) are checked by the service, which answers `422` naming the fields.
";

/// Why the contract could not be generated (a pass that did not find what it names: a type or
/// field was renamed without its entry in this module).
#[derive(Debug, thiserror::Error)]
#[error("generating the OpenAPI document: {0}")]
pub struct GenerateError(pub String);

/// The contract as JSON: `api`, the router's paths over [`ApiDoc`], completed by [`finish`].
pub fn document(api: &utoipa::openapi::OpenApi) -> Result<Value, GenerateError> {
    let mut value = serde_json::to_value(api).map_err(|e| GenerateError(e.to_string()))?;
    finish(&mut value)?;
    Ok(value)
}

/// The contract as YAML: for the service's router, the text of `openapi/openapi.yaml`.
pub fn yaml(api: &utoipa::openapi::OpenApi) -> Result<String, GenerateError> {
    let value = document(api)?;
    let text = serde_norway::to_string(&value).map_err(|e| GenerateError(e.to_string()))?;
    Ok(format!(
        "# Generated from the code by `rotorflutter openapi` (src/service/openapi): do not edit.\n\
         # Regenerate: cargo run --bin rotorflutter -- openapi > openapi/openapi.yaml\n{text}"
    ))
}

fn missing(what: impl std::fmt::Display) -> GenerateError {
    GenerateError(format!("{what} is not in the generated document"))
}

fn schema_mut<'a>(
    doc: &'a mut Value,
    name: &str,
) -> Result<&'a mut Map<String, Value>, GenerateError> {
    doc.pointer_mut(&format!("/components/schemas/{name}"))
        .and_then(Value::as_object_mut)
        .ok_or_else(|| missing(format!("schema {name}")))
}

fn schema_ref(name: &str) -> Value {
    json!({ "$ref": format!("#/components/schemas/{name}") })
}

/// Completes the document that utoipa generated (see the module doc).
pub fn finish(doc: &mut Value) -> Result<(), GenerateError> {
    top_level(doc);
    inline_tags(doc)?;
    references(doc)?;
    // before the copies of stored_definitions, which then carry the bounds too
    bounds::apply(doc)?;
    stored_definitions(doc)?;
    cross_field(doc)?;
    outputs(doc)?;
    not_acceptable(doc);
    layer_answers(doc);
    examples::apply(doc)?;
    Ok(())
}

/// Runs `f` on the `responses` of every operation of `doc`.
fn each_operations_responses(doc: &mut Value, mut f: impl FnMut(&mut Map<String, Value>)) {
    let Some(paths) = doc.get_mut("paths").and_then(Value::as_object_mut) else {
        return;
    };
    for operation in paths.values_mut().filter_map(Value::as_object_mut) {
        for op in operation.values_mut() {
            if let Some(responses) = op.get_mut("responses").and_then(Value::as_object_mut) {
                f(responses);
            }
        }
    }
}

/// `status` answered as `#/components/responses/{component}`, unless `responses` states it.
fn stated(responses: &mut Map<String, Value>, status: &str, component: &str) {
    if !responses.contains_key(status) {
        responses.insert(
            status.into(),
            json!({ "$ref": format!("#/components/responses/{component}") }),
        );
    }
}

/// Every operation that answers a body may answer `406` (crate::service::negotiate, a layer
/// on every route): stated on each, as the `/results` operations state it already.
fn not_acceptable(doc: &mut Value) {
    each_operations_responses(doc, |responses| {
        let answers_a_body = responses
            .iter()
            .any(|(status, r)| status.starts_with('2') && r.get("content").is_some());
        if answers_a_body {
            stated(responses, "406", "NotAcceptable");
        }
    });
}

/// What the layers on every route answer, stated on each operation that does not state it
/// already: `400` (a query parameter the operation does not take, crate::service::query_params;
/// a body that cannot be read), `408` and `503` (crate::service::deadline's body and handler
/// limits; the listener's `503` at its connection limit) and `413` (the body limit, which a
/// request without a documented body meets too).
fn layer_answers(doc: &mut Value) {
    each_operations_responses(doc, |responses| {
        for (status, component) in [
            ("400", "BadRequest"),
            ("408", "RequestTimeout"),
            ("413", "PayloadTooLarge"),
            ("503", "ServerTimeout"),
        ] {
            stated(responses, status, component);
        }
    });
}

/// Info, servers, security, tags and the shared headers and security scheme.
fn top_level(doc: &mut Value) {
    doc["openapi"] = json!("3.1.0");
    doc["info"] = json!({
        "title": "rotorflutter",
        "version": env!("CARGO_PKG_VERSION"),
        "summary": "Rotor-blade flutter assessment with indicial aerodynamics, as a web service.",
        "description": DESCRIPTION,
        "license": { "name": "MIT OR Apache-2.0", "identifier": "MIT OR Apache-2.0" },
    });
    doc["servers"] = json!([
        { "url": "http://127.0.0.1:8080", "description": "the default of `rotorflutter serve`" }
    ]);
    doc["security"] = json!([{}, { "bearerAuth": [] }]);
    doc["tags"] = json!([{ "name": "analyses" }, { "name": "definitions" }, { "name": "studies" }, { "name": "operation" }]);
    // an operation open to everyone (`security(())` of its annotation, `[{}]`) is written as
    // OpenAPI's plain "no security": `[]`
    if let Some(paths) = doc["paths"].as_object_mut() {
        for operation in paths
            .values_mut()
            .filter_map(Value::as_object_mut)
            .flat_map(|i| i.values_mut())
        {
            if operation.get("security") == Some(&json!([{}])) {
                operation["security"] = json!([]);
            }
        }
    }
    let components = &mut doc["components"];
    components["headers"] = json!({
        "RetryAfter": {
            "description": "Seconds to wait before retrying.",
            "schema": { "type": "integer", "minimum": 0 },
        },
        "WwwAuthenticate": {
            "description": "`Bearer realm=\"rotorflutter\"`",
            "schema": { "type": "string" },
        },
    });
    components["securitySchemes"] = json!({
        "bearerAuth": {
            "type": "http",
            "scheme": "bearer",
            "description": "The token the server was started with; required only when one is configured.",
        }
    });
}

/// serde's internally tagged enums (`#[serde(tag = ...)]`): utoipa writes each variant as
/// `allOf: [variant, {tag}]`, which no document satisfies when the variant denies unknown
/// fields (the tag is unknown to it). The tag goes into the variant's own schema instead, and
/// the enum becomes a `oneOf` with a discriminator.
fn inline_tags(doc: &mut Value) -> Result<(), GenerateError> {
    let names: Vec<String> = doc["components"]["schemas"]
        .as_object()
        .map(|s| s.keys().cloned().collect())
        .unwrap_or_default();
    for name in names {
        let Some(branches) = doc["components"]["schemas"][&name]["oneOf"]
            .as_array()
            .cloned()
        else {
            continue;
        };
        let mut tag_name = None;
        let mut mapping = Map::new();
        let mut refs = Vec::new();
        for branch in &branches {
            let Some([variant, tag]) = branch["allOf"]
                .as_array()
                .map(Vec::as_slice)
                .and_then(|a| <&[Value; 2]>::try_from(a).ok())
            else {
                continue;
            };
            let (Some(target), Some(tag_props)) =
                (variant["$ref"].as_str(), tag["properties"].as_object())
            else {
                continue;
            };
            let Some((tag_key, tag_schema)) = tag_props.iter().next() else {
                continue;
            };
            let Some(value) = tag_schema["enum"][0].as_str() else {
                continue;
            };
            let variant_name = target
                .trim_start_matches("#/components/schemas/")
                .to_string();
            tag_name = Some(tag_key.clone());
            let description = branch["description"].clone();
            let schema = schema_mut(doc, &variant_name)?;
            let mut properties = Map::new();
            properties.insert(tag_key.clone(), json!({ "type": "string", "const": value }));
            if let Some(old) = schema.get("properties").and_then(Value::as_object) {
                properties.extend(old.clone());
            }
            schema.insert("properties".into(), Value::Object(properties));
            let mut required = vec![json!(tag_key)];
            if let Some(old) = schema.get("required").and_then(Value::as_array) {
                required.extend(old.iter().cloned());
            }
            schema.insert("required".into(), Value::Array(required));
            if !schema.contains_key("description") && description.is_string() {
                schema.insert("description".into(), description);
            }
            mapping.insert(value.to_string(), json!(target));
            refs.push(json!({ "$ref": target }));
        }
        if let Some(tag) = tag_name {
            let schema = schema_mut(doc, &name)?;
            schema.insert("oneOf".into(), Value::Array(refs));
            schema.insert(
                "discriminator".into(),
                json!({ "propertyName": tag, "mapping": mapping }),
            );
        }
    }
    Ok(())
}

/// A document's `blade` and `rotor` may be the id of a stored definition instead of the
/// definition (the service resolves it before the core parses the document).
fn references(doc: &mut Value) -> Result<(), GenerateError> {
    let schemas = &mut doc["components"]["schemas"];
    schemas["BladeOrId"] = json!({
        "description": "A blade definition inline, or the id of a stored blade.",
        "oneOf": [
            { "type": "string", "format": "uuid" },
            schema_ref("BladeDefinition"),
        ],
    });
    schemas["RotorOrId"] = json!({
        "description": "A rotor definition inline, or the id of a stored rotor.",
        "oneOf": [
            { "type": "string", "format": "uuid" },
            schema_ref("Rotor"),
        ],
    });
    for (schema, field, target) in [
        ("FlutterSweep", "rotor", "RotorOrId"),
        ("FlutterSweep", "blade", "BladeOrId"),
        ("Modes", "blade", "BladeOrId"),
        ("Calibration", "blade", "BladeOrId"),
        ("Rotor", "blade", "BladeOrId"),
    ] {
        let property = schema_mut(doc, schema)?
            .get_mut("properties")
            .and_then(|p| p.get_mut(field))
            .ok_or_else(|| missing(format!("{schema}.{field}")))?;
        *property = schema_ref(target);
    }
    Ok(())
}

/// `POST /v1/blades` and `/v1/rotors` take a definition with an optional `name` (the service
/// takes it out before the core validates the rest): each variant of the blade, and the
/// rotor, with one more property.
fn stored_definitions(doc: &mut Value) -> Result<(), GenerateError> {
    let name = json!({ "type": "string", "description": "Shown in listings." });
    let mut named_variants = Vec::new();
    let variants: Vec<String> = doc["components"]["schemas"]["BladeDefinition"]["oneOf"]
        .as_array()
        .ok_or_else(|| missing("BladeDefinition.oneOf"))?
        .iter()
        .filter_map(|b| b["$ref"].as_str().map(str::to_string))
        .collect();
    for target in variants {
        let variant = target.trim_start_matches("#/components/schemas/");
        let mut schema = Value::Object(schema_mut(doc, variant)?.clone());
        schema["properties"]["name"] = name.clone();
        named_variants.push(schema);
    }
    let named_blade = schema_mut(doc, "NamedBlade")?;
    let description = named_blade
        .get("description")
        .cloned()
        .unwrap_or(Value::Null);
    *named_blade = Map::new();
    named_blade.insert("description".into(), description);
    named_blade.insert("oneOf".into(), Value::Array(named_variants));
    named_blade.insert("discriminator".into(), json!({ "propertyName": "type" }));

    let mut rotor = Value::Object(schema_mut(doc, "Rotor")?.clone());
    rotor["properties"]["name"] = name;
    let definition = schema_mut(doc, "RotorDefinition")?;
    let description = definition
        .get("description")
        .cloned()
        .unwrap_or(Value::Null);
    if let Value::Object(mut rotor) = rotor {
        rotor.insert("description".into(), description);
        *definition = rotor;
    }
    Ok(())
}

/// The rules between fields that JSON Schema states: a rotor's nominal speed given exactly once
/// (rad/s or rpm; a `null` counts as absent), a flutter sweep of a rotor or of a blade.
fn cross_field(doc: &mut Value) -> Result<(), GenerateError> {
    let nominal = json!([
        {
            "required": ["nominal_rotor_speed_rad_s"],
            "properties": {
                "nominal_rotor_speed_rad_s": { "type": "number" },
                "nominal_rotor_speed_rpm": { "type": "null" },
            },
        },
        {
            "required": ["nominal_rotor_speed_rpm"],
            "properties": {
                "nominal_rotor_speed_rpm": { "type": "number" },
                "nominal_rotor_speed_rad_s": { "type": "null" },
            },
        },
    ]);
    for schema in ["Rotor", "RotorDefinition"] {
        schema_mut(doc, schema)?.insert("oneOf".into(), nominal.clone());
    }
    // a rotor sweeps rotor speed (its own density and collective), a blade sweeps airspeed
    // (no inflow models, no inter-blade phases)
    let sweep = json!([
        {
            "required": ["rotor"],
            "properties": {
                "blade": false,
                "density_kg_m3": false,
                "pitch_deg": false,
                "sweep": { "properties": { "unit": { "enum": ["percent_nominal", "rad_s", "rpm"] } } },
            },
        },
        {
            "required": ["blade"],
            "properties": {
                "rotor": false,
                "blade_phases": false,
                "sweep": { "properties": { "unit": { "const": "m_s" } } },
                "aero_models": { "items": { "enum": ["quasi_steady", "wagner"] } },
            },
        },
    ]);
    schema_mut(doc, "FlutterSweep")?.insert("oneOf".into(), sweep);
    Ok(())
}

/// The output of a kind names the kind in `analysis` (the fan plot's has no such field), so
/// that exactly one branch of `AnalysisOutput`'s `oneOf` matches a result.
fn outputs(doc: &mut Value) -> Result<(), GenerateError> {
    for (schema, kind) in [
        ("PitchStepOutput", "pitch_step"),
        ("FrequencyResponseOutput", "frequency_response"),
        ("FlutterSweepOutput", "flutter_sweep"),
        ("CalibrationOutput", "calibration"),
    ] {
        let output = schema_mut(doc, schema)?;
        let analysis = output
            .get_mut("properties")
            .and_then(|p| p.get_mut("analysis"))
            .ok_or_else(|| missing(format!("{schema}.analysis")))?;
        *analysis = json!({ "type": "string", "const": kind });
        let required = output
            .entry("required")
            .or_insert_with(|| json!([]))
            .as_array_mut()
            .ok_or_else(|| missing(format!("{schema}.required")))?;
        if !required.iter().any(|r| r == "analysis") {
            required.push(json!("analysis"));
        }
    }
    schema_mut(doc, "ModesOutput")?.insert("not".into(), json!({ "required": ["analysis"] }));
    Ok(())
}
