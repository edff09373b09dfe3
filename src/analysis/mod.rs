//! Analysis documents: the JSON that `rotorflutter run FILE.json` and `POST /v1/analyses` take.
//!
//! A document names its kind in the `analysis` field; the rest is the kind's own schema, with SI
//! units in every field name. Parsing and validation report every offending field by JSON
//! pointer. Running is synchronous and deterministic; progress and cancellation go through
//! [`RunControl`], so the same call serves the command line and the service's worker threads.
//!
//! Blades and rotors may be given inline or, in the service, by the id of a stored definition:
//! [`resolve_references`] replaces such ids before parsing.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::AnalysisError;
use crate::validation::{ValidationErrors, Validator};

pub mod calibration;
pub mod cost;
pub mod csv;
pub mod definitions;
pub mod design_variables;
pub mod flutter_sweep;
pub mod frequency_response;
pub mod modes;
pub mod pitch_step;
pub mod section_input;
pub mod sweep_sensitivities;

// The run control lives below the core (crate::control) so that the core does not depend on
// this module; it is re-exported here, where the documents' runs take it.
pub use crate::control::{RunControl, with_silent_control};

/// What every analysis kind provides.
pub trait Analysis {
    type Output: Serialize;
    /// Checks the physics of the parsed document; pointers are relative to the document root.
    fn validate(&self, v: &mut Validator);
    /// Number of progress units (sweep points, frequencies) that [`Analysis::run`] reports.
    fn point_count(&self) -> u64;
    fn run(&self, control: &RunControl) -> Result<Self::Output, AnalysisError>;
}

/// Every analysis kind, tagged by the document's `analysis` field.
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(tag = "analysis", rename_all = "snake_case")]
pub enum AnalysisDocument {
    /// Pitch step of a wing section or rotor blade strip (paper §3.1, Figure 11, Table 3).
    PitchStep(pitch_step::PitchStep),
    /// Harmonic pitch or plunge oscillation, exact from the linear state space (Figures 5, 12).
    FrequencyResponse(frequency_response::FrequencyResponse),
    /// Natural modes over a rotor-speed range: the fan (Campbell) diagram.
    Modes(modes::Modes),
    /// The eigen-sweep over rotor speed (or airspeed) with flutter onsets (paper §3.3).
    FlutterSweep(Box<flutter_sweep::FlutterSweep>),
    /// Tunes a blade's properties to measured in-vacuo frequencies (docs/MODEL.md §5.10).
    Calibration(Box<calibration::Calibration>),
}

/// The result of any analysis kind.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
#[serde(untagged)]
pub enum AnalysisOutput {
    PitchStep(pitch_step::PitchStepOutput),
    FrequencyResponse(frequency_response::FrequencyResponseOutput),
    Modes(modes::ModesOutput),
    FlutterSweep(Box<flutter_sweep::FlutterSweepOutput>),
    Calibration(Box<calibration::CalibrationOutput>),
}

impl AnalysisDocument {
    /// Parses and validates a document; all problems are reported at once where possible
    /// (a document that does not parse reports the first field serde stumbled on).
    pub fn from_value(value: Value) -> Result<Self, ValidationErrors> {
        if !value.is_object() {
            return Err(ValidationErrors::single(
                "",
                "an analysis document must be a JSON object",
            ));
        }
        let kind = match value.get("analysis") {
            Some(Value::String(kind)) => kind.clone(),
            Some(_) => return Err(ValidationErrors::single("/analysis", "must be a string")),
            None => {
                return Err(ValidationErrors::single(
                    "/analysis",
                    format!("is required; one of {}", Self::KINDS.join(", ")),
                ));
            }
        };
        // Each kind's body is parsed as its own type rather than through the tagged enum:
        // serde buffers an internally tagged enum's content, and the path of an error inside
        // it (and so its JSON pointer) would be lost.
        let mut body = value;
        if let Some(map) = body.as_object_mut() {
            map.remove("analysis");
        }
        let document = match kind.as_str() {
            "pitch_step" => Self::PitchStep(parse_body(body)?),
            "frequency_response" => Self::FrequencyResponse(parse_body(body)?),
            "modes" => Self::Modes(parse_body(body)?),
            "flutter_sweep" => Self::FlutterSweep(parse_body(body)?),
            "calibration" => Self::Calibration(parse_body(body)?),
            other => {
                return Err(ValidationErrors::single(
                    "/analysis",
                    format!("unknown kind '{other}'; one of {}", Self::KINDS.join(", ")),
                ));
            }
        };
        document.validate()?;
        Ok(document)
    }

    /// Parses a document from JSON text; a syntax error names line and column.
    pub fn from_json(text: &str) -> Result<Self, ValidationErrors> {
        let value: Value = serde_json::from_str(text)
            .map_err(|e| ValidationErrors::single("", format!("malformed JSON: {e}")))?;
        Self::from_value(value)
    }

    pub const KINDS: &'static [&'static str] = &[
        "pitch_step",
        "frequency_response",
        "modes",
        "flutter_sweep",
        "calibration",
    ];

    /// The document's `analysis` tag.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::PitchStep(_) => "pitch_step",
            Self::FrequencyResponse(_) => "frequency_response",
            Self::Modes(_) => "modes",
            Self::FlutterSweep(_) => "flutter_sweep",
            Self::Calibration(_) => "calibration",
        }
    }

    pub fn validate(&self) -> Result<(), ValidationErrors> {
        let mut v = Validator::new();
        match self {
            Self::PitchStep(a) => a.validate(&mut v),
            Self::FrequencyResponse(a) => a.validate(&mut v),
            Self::Modes(a) => a.validate(&mut v),
            Self::FlutterSweep(a) => a.validate(&mut v),
            Self::Calibration(a) => a.validate(&mut v),
        }
        v.finish()
    }

    pub fn point_count(&self) -> u64 {
        match self {
            Self::PitchStep(a) => a.point_count(),
            Self::FrequencyResponse(a) => a.point_count(),
            Self::Modes(a) => a.point_count(),
            Self::FlutterSweep(a) => a.point_count(),
            Self::Calibration(a) => a.point_count(),
        }
    }

    pub fn run(&self, control: &RunControl) -> Result<AnalysisOutput, AnalysisError> {
        Ok(match self {
            Self::PitchStep(a) => AnalysisOutput::PitchStep(a.run(control)?),
            Self::FrequencyResponse(a) => AnalysisOutput::FrequencyResponse(a.run(control)?),
            Self::Modes(a) => AnalysisOutput::Modes(a.run(control)?),
            Self::FlutterSweep(a) => AnalysisOutput::FlutterSweep(Box::new(a.run(control)?)),
            Self::Calibration(a) => AnalysisOutput::Calibration(Box::new(a.run(control)?)),
        })
    }
}

impl AnalysisOutput {
    /// The result as CSV text (header line first), the table each kind is read as.
    pub fn to_csv(&self) -> String {
        match self {
            Self::PitchStep(o) => o.to_csv(),
            Self::FrequencyResponse(o) => o.to_csv(),
            Self::Modes(o) => o.to_csv(),
            Self::FlutterSweep(o) => o.to_csv(),
            Self::Calibration(o) => o.to_csv(),
        }
    }

    /// Flutter onsets, for the kinds that have them.
    pub fn onsets(&self) -> Option<Value> {
        match self {
            Self::PitchStep(_)
            | Self::FrequencyResponse(_)
            | Self::Modes(_)
            | Self::Calibration(_) => None,
            Self::FlutterSweep(o) => serde_json::to_value(&o.onsets).ok(),
        }
    }
}

/// Kinds of stored definitions that a document may reference by id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceKind {
    Blade,
    Rotor,
}

impl ReferenceKind {
    pub fn name(self) -> &'static str {
        match self {
            Self::Blade => "blade",
            Self::Rotor => "rotor",
        }
    }
}

/// Replaces stored-definition ids by their documents: `"blade": "<id>"` and `"rotor": "<id>"` at
/// the document root, and `"blade": "<id>"` inside an inline rotor. An unknown id is a field
/// error at that pointer.
pub fn resolve_references(
    document: &mut Value,
    lookup: &dyn Fn(ReferenceKind, &str) -> Option<Value>,
) -> Result<(), ValidationErrors> {
    let mut errors = Vec::new();
    let mut resolve = |slot: Option<&mut Value>, kind: ReferenceKind, pointer: &str| {
        if let Some(slot) = slot
            && let Value::String(id) = slot
        {
            match lookup(kind, id) {
                Some(found) => *slot = found,
                None => errors.push(crate::validation::FieldError {
                    pointer: pointer.to_string(),
                    message: format!("no stored {} with id '{id}'", kind.name()),
                }),
            }
        }
    };
    resolve(document.get_mut("rotor"), ReferenceKind::Rotor, "/rotor");
    resolve(document.get_mut("blade"), ReferenceKind::Blade, "/blade");
    resolve(
        document.get_mut("rotor").and_then(|r| r.get_mut("blade")),
        ReferenceKind::Blade,
        "/rotor/blade",
    );
    if errors.is_empty() {
        Ok(())
    } else {
        Err(ValidationErrors(errors))
    }
}

/// Deserialises `value` as `T`; an error names its field by JSON pointer.
pub(crate) fn parse_body<T: serde::de::DeserializeOwned>(
    value: Value,
) -> Result<T, ValidationErrors> {
    // serde takes an internally tagged enum's tag as a variant index too (`"type": 0` is the
    // first kind): the documents' tags (`type` of a blade and of its root) are names only.
    if let Some(pointer) = non_string_tag(&value, "") {
        return Err(ValidationErrors::single(
            pointer,
            "must be a string: the kind's name",
        ));
    }
    serde_path_to_error::deserialize(value).map_err(|e| {
        let (pointer, message) = crate::validation::located(e.path(), e.inner().to_string());
        ValidationErrors::single(pointer, message)
    })
}

/// Where a tag of an internally tagged enum (a `type` field) is not a string.
fn non_string_tag(value: &Value, at: &str) -> Option<String> {
    match value {
        Value::Object(map) => map.iter().find_map(|(key, v)| {
            let pointer = format!("{at}/{}", crate::validation::escape_token(key));
            if key == "type" && !v.is_string() {
                Some(pointer)
            } else {
                non_string_tag(v, &pointer)
            }
        }),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| non_string_tag(v, &format!("{at}/{i}"))),
        _ => None,
    }
}
