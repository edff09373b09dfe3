//! Schemas of the service's own JSON: the answers that the handlers build (`Analysis`, pages,
//! stored definitions, readiness, problems) and the request shapes that differ from the core's
//! types (a blade or rotor may be the id of a stored definition; a stored definition may carry
//! a `name`). These types describe the wire format only; the handlers build the same fields
//! (schemathesis' `response_schema_conformance` check holds them to it).

#![allow(dead_code)]

use serde::Serialize;
use utoipa::ToSchema;

/// RFC 9457 problem details.
#[derive(Serialize, ToSchema)]
pub struct Problem {
    /// `urn:rotorflutter:problem:` followed by one of malformed-json, bad-request, unauthorized,
    /// unsupported-media-type, not-acceptable, validation, not-found, method-not-allowed,
    /// conflict, idempotency-key-reused, payload-too-large, timeout, server-timeout, queue-full, unavailable,
    /// internal, storage-full, storage-unavailable, damaged-result, duplicate-key.
    #[serde(rename = "type")]
    pub type_: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// For `validation`, the offending fields (the first 100).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(max_items = 100)]
    pub errors: Option<Vec<crate::validation::FieldError>>,
    /// For `validation`, how many fields are offending in all.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(minimum = 1)]
    pub error_count: Option<u64>,
}

/// `/healthz`: the process serves HTTP.
#[derive(Serialize, ToSchema)]
pub struct Health {
    #[schema(pattern = "^ok$")]
    pub status: String,
}

/// Where an analysis is in its life.
#[derive(Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum AnalysisStatus {
    Queued,
    Running,
    Succeeded,
    Failed,
    Cancelled,
}

#[derive(Serialize, ToSchema)]
pub struct Progress {
    pub points_done: u64,
    pub points_total: u64,
}

/// Links of an analysis; the result links appear once it has succeeded (`onsets` only for
/// kinds that have flutter onsets).
#[derive(Serialize, ToSchema)]
pub struct AnalysisLinks {
    #[serde(rename = "self")]
    pub self_: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub results: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub results_csv: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plot_svg: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub onsets: Option<String>,
}

/// An analysis: its status, progress, timestamps and error.
#[derive(Serialize, ToSchema)]
pub struct Analysis {
    #[schema(format = Uuid)]
    pub id: String,
    /// The document's `analysis` field.
    #[schema(examples("pitch_step"))]
    pub kind: String,
    pub status: AnalysisStatus,
    pub progress: Progress,
    #[schema(format = DateTime)]
    pub created_at: String,
    #[schema(format = DateTime)]
    pub started_at: Option<String>,
    #[schema(format = DateTime)]
    pub finished_at: Option<String>,
    /// Why a `failed` analysis failed (a numerical failure names its cause).
    pub error: Option<String>,
    pub cancel_requested: bool,
    /// The result is one stored for an identical earlier submission.
    pub reused_result: bool,
    pub links: AnalysisLinks,
}

#[derive(Serialize, ToSchema)]
pub struct AnalysisPage {
    pub items: Vec<Analysis>,
    /// The next page, when this one was full (by count, or by size: 256 KiB of items).
    pub next: Option<String>,
}

#[derive(Serialize, ToSchema)]
pub struct DefinitionLinks {
    #[serde(rename = "self")]
    pub self_: String,
}

/// A stored blade or rotor, its definition as submitted (a rotor's blade reference stays a
/// reference).
#[derive(Serialize, ToSchema)]
pub struct StoredDefinition {
    #[schema(format = Uuid)]
    pub id: String,
    pub name: Option<String>,
    #[schema(format = DateTime)]
    pub created_at: String,
    #[schema(value_type = Object)]
    pub definition: serde_json::Value,
    pub links: DefinitionLinks,
}

/// What a list shows of a stored blade or rotor: never the definition (`links.self` reads it).
#[derive(Serialize, ToSchema)]
pub struct DefinitionSummary {
    #[schema(format = Uuid)]
    pub id: String,
    /// At most 200 characters.
    pub name: Option<String>,
    /// The size of the stored definition, in bytes.
    pub size_bytes: u64,
    #[schema(format = DateTime)]
    pub created_at: String,
    pub links: DefinitionLinks,
}

/// One page: at most `limit` items and 256 KiB of them.
#[derive(Serialize, ToSchema)]
pub struct DefinitionPage {
    pub items: Vec<DefinitionSummary>,
    /// The next page, when this one was full (by count or by size).
    pub next: Option<String>,
}

#[derive(Serialize, ToSchema)]
pub struct StorageReadiness {
    /// Free space on the database's file system (null when it cannot be read).
    pub free_bytes: Option<u64>,
    /// Below this free space new work is refused.
    pub min_free_bytes: u64,
    /// The size quota of the database's content.
    pub quota_bytes: u64,
}

#[derive(Serialize, ToSchema)]
pub struct QueueReadiness {
    pub queued: u64,
    pub running: u64,
    pub capacity: u64,
}

/// `/readyz`: ready to take work.
#[derive(Serialize, ToSchema)]
pub struct Readiness {
    #[schema(pattern = "^ready$")]
    pub status: String,
    #[schema(minimum = 1, maximum = 2)]
    pub workers: u32,
    pub storage: StorageReadiness,
    pub queue: QueueReadiness,
}

/// The flutter onsets of a sweep (`onsets` of its output), in increasing parameter order.
#[derive(Serialize, ToSchema)]
#[schema(as = Onsets)]
pub struct Onsets(pub Vec<crate::analysis::flutter_sweep::OnsetRecord>);

// NamedBlade and RotorDefinition name the request bodies of POST /v1/blades and /v1/rotors;
// their schemas are the blade kinds' and Rotor's with `name` added (super::stored_definitions).

/// A blade definition to store (`POST /v1/blades`): one of the blade kinds of
/// `BladeDefinition` with an optional `name` shown in listings.
#[derive(Serialize, ToSchema)]
pub struct NamedBlade {
    pub name: Option<String>,
}

/// A rotor definition to store (`POST /v1/rotors`): a `Rotor` (its blade inline or by id)
/// with an optional `name` shown in listings. The nominal rotor speed is given once, in rad/s
/// or in rpm; the radius is the blade's tip radius.
#[derive(Serialize, ToSchema)]
pub struct RotorDefinition {
    pub name: Option<String>,
}

/// `/openapi.yaml`: this document (as YAML).
#[derive(Serialize, ToSchema)]
pub struct OpenApiDocument {
    pub openapi: String,
    #[schema(value_type = Object)]
    pub info: serde_json::Value,
    #[schema(value_type = Object)]
    pub paths: serde_json::Value,
}
