//! The seam between the service and the numerical core: everything the service asks of
//! [`crate::analysis`] goes through [`Engine`], whose production implementation is
//! [`CoreEngine`]. Tests substitute engines that misbehave on purpose (a panic inside a run).

use std::sync::atomic::AtomicBool;

use serde_json::Value;

use crate::analysis::cost::{CostEstimate, MemoryEstimate};
use crate::error::AnalysisError;
use crate::validation::ValidationErrors;

/// A stored definition an analysis may reference by id.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Definition {
    Blade,
    Rotor,
}

impl Definition {
    pub fn noun(self) -> &'static str {
        match self {
            Self::Blade => "blade",
            Self::Rotor => "rotor",
        }
    }
}

/// What the service needs to know of an accepted document, all from its one parse.
#[derive(Debug, Clone, PartialEq)]
pub struct Accepted {
    pub kind: String,
    pub point_count: u64,
    /// What it will cost (crate::analysis::cost), for admission limits and scheduling; `None`
    /// when the engine cannot tell (no cost limit applies, and it is scheduled as small).
    pub estimate: Option<CostEstimate>,
    /// Its run's peak memory (crate::analysis::cost::memory), bounded by its share of
    /// `--max-memory-mib`; `None` when the engine cannot tell (no memory limit applies).
    pub memory: Option<MemoryEstimate>,
}

/// A finished run, serialised once so that it is served without recomputing.
#[derive(Debug, Clone)]
pub struct Finished {
    pub json: String,
    pub csv: String,
    pub onsets: Option<String>,
    /// The SVG picture of the result (crate::plot).
    pub svg: String,
}

/// The memory one run may give its result's texts (JSON, CSV, SVG, onsets) [bytes], together:
/// its share of `--max-memory-mib` (crate::service::config::Config::run_text_bytes). A run whose
/// texts would take more fails alone, naming what it could not write, instead of growing the
/// process beyond the memory bound every other run counts on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextBudget {
    pub bytes: usize,
}

/// Progress callback of a run: `(points done, points total)`.
pub type Progress<'a> = &'a (dyn Fn(u64, u64) + Sync);

/// The numerical core as the service sees it. Every method is synchronous; `run` is CPU-bound and
/// is only ever called on a worker thread.
pub trait Engine: Send + Sync + 'static {
    /// Replaces references to stored definitions by the definitions (`lookup` returns `None` for
    /// an unknown id). A reference whose lookup gave `None` stays as it was, so that the
    /// service can read the ids a first call asked for and call it again with them known (a
    /// stored rotor's own blade reference is only seen once the rotor is in place).
    fn resolve(
        &self,
        document: &mut Value,
        lookup: &dyn Fn(Definition, &str) -> Option<Value>,
    ) -> Result<(), ValidationErrors>;

    /// Parses and validates an analysis document (references already resolved) and estimates
    /// its cost from that one parse. CPU-bound: called on the blocking pool.
    fn accept(&self, document: &Value) -> Result<Accepted, ValidationErrors>;

    /// Validates a blade or rotor definition before it is stored.
    fn validate_definition(
        &self,
        kind: Definition,
        definition: &Value,
    ) -> Result<(), ValidationErrors>;

    /// Runs an accepted document to completion, cancellation or failure.
    fn run(
        &self,
        document: &Value,
        progress: Progress<'_>,
        cancel: &AtomicBool,
        texts: TextBudget,
    ) -> Result<Finished, AnalysisError>;
}
