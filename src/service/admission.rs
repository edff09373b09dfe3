//! The way in of an analysis document (`POST /v1/analyses`, and every member of a study), in two
//! steps:
//!
//! 1. [`resolve`], on the async runtime: its references to stored blades and rotors replaced by
//!    the definitions, read from the database.
//! 2. [`admit`], on the blocking pool: the document parsed and validated once by the engine,
//!    which estimates its cost from that same parse; the estimate bounded by the per-analysis
//!    limits; and its queue row. The input hash is the SHA-256 of the resolved document's
//!    canonical text; the row stores the canonical text of the document as submitted, its
//!    references to stored definitions kept, so that N analyses of one large stored blade store
//!    the blade once (in `blades`), not N times.
//!
//! The worker that runs it (this instance or another one on a shared PostgreSQL) reads the
//! stored text and resolves its references again at claim time ([`resolve`]): stored
//! definitions are never changed nor deleted, so it runs the document that was admitted.

use std::cell::RefCell;
use std::collections::HashMap;

use serde_json::Value;

use super::digest::{canonical, sha256_hex};
use super::engine::Definition;
use super::queue::NewAnalysis;
use super::state::Shared;
use super::store;
use crate::validation::ValidationErrors;

/// One document admitted to the queue: its row, and its estimated work [s].
pub struct Admitted {
    pub analysis: NewAnalysis,
    pub work_s: f64,
}

/// Stored definitions read so far, by kind and id (`None`: there is none with that id), so
/// that the members of a study that reference one definition read it once.
#[derive(Debug, Default)]
pub struct Definitions(HashMap<(Definition, String), Option<Value>>);

/// Replaces the document's references to stored definitions by the definitions. A database
/// failure is the outer error, the document's own problems (an unknown id) the inner one.
///
/// The engine's resolution is synchronous; it is called with the definitions read so far, and
/// the ids it asked for that were not among them are read here and it is called again, until
/// it asks for nothing new: at most one round for a rotor and one for the blade a stored rotor
/// references. A reference it could not resolve is left as it was (see
/// [`Engine::resolve`](super::engine::Engine::resolve)), so each round takes up where the
/// last stopped.
pub async fn resolve(
    shared: &Shared,
    known: &mut Definitions,
    document: &mut Value,
) -> Result<Result<(), ValidationErrors>, sqlx::Error> {
    loop {
        // in a block of its own: the lookup's `RefCell` must not live across the reads below
        let (resolved, asked) = {
            let asked = RefCell::new(Vec::new());
            let lookup = |kind: Definition, id: &str| match known.0.get(&(kind, id.to_string())) {
                Some(found) => found.clone(),
                None => {
                    asked.borrow_mut().push((kind, id.to_string()));
                    None
                }
            };
            let resolved = shared.engine.resolve(document, &lookup);
            (resolved, asked.into_inner())
        };
        if asked.is_empty() {
            return Ok(resolved);
        }
        for (kind, id) in asked {
            if known.0.contains_key(&(kind, id.clone())) {
                continue; // asked for twice in this round
            }
            let definition = store::get(&shared.pool, kind, &id)
                .await?
                .and_then(|row| serde_json::from_str(&row.definition).ok());
            known.0.insert((kind, id), definition);
        }
    }
}

/// Accepts a resolved document: parsed and validated once, its cost estimated from that parse
/// and bounded by the per-analysis limits, and its queue row, which stores `submitted` (the
/// canonical text of the document before [`resolve`]) when that is the shorter: a reference
/// instead of a copy of the definition. CPU-bound: call it on the blocking pool.
pub fn admit(
    shared: &Shared,
    document: &Value,
    submitted: String,
    created_at: i64,
) -> Result<Admitted, ValidationErrors> {
    let accepted = shared.engine.accept(document)?;
    // cost-bounded admission (docs/OPERATIONS.md, "Admission, scheduling, cancellation and leases")
    if let Some(estimate) = &accepted.estimate {
        shared.config.limits.check(estimate)?;
    }
    // the run's peak memory within its share of --max-memory-mib (docs/OPERATIONS.md, "Peak
    // memory"): the workers' runs together stay within the setting
    if let Some(memory) = &accepted.memory {
        shared.config.memory_limit().check(memory)?;
    }
    let text = canonical(document);
    let input_hash = sha256_hex(text.as_bytes());
    let stored = if submitted.len() < text.len() {
        submitted
    } else {
        text
    };
    let work_s = accepted.estimate.as_ref().map_or(0.0, |e| e.work_s);
    Ok(Admitted {
        analysis: NewAnalysis {
            id: uuid::Uuid::now_v7().to_string(),
            kind: accepted.kind,
            input_hash,
            document: stored,
            points_total: i64::try_from(accepted.point_count).unwrap_or(i64::MAX),
            created_at,
            estimated_ms: (work_s * 1e3).ceil() as i64,
        },
        work_s,
    })
}
