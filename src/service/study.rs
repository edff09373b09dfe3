//! Design studies (docs/SERVICE.md, "Design studies"): one request submits a set of variants of a base
//! analysis document, each queued as an ordinary analysis.
//!
//! A request is `{"base": DOCUMENT, "variants": [PATCH, ...]}` or
//! `{"base": DOCUMENT, "grid": [AXIS, ...]}`:
//!
//! - **variants**: member `i` is `base` with the JSON Merge Patch `variants[i]` applied
//!   (RFC 7396: an object merges key by key, `null` removes a key, anything else replaces).
//! - **grid**: each axis names a design variable (the `design_variables` of a `flutter_sweep`,
//!   crate::analysis) and its values; the members are the cartesian product of the axes, the
//!   last axis varying fastest. A member is `base` with each named variable's `value` set; an
//!   axis naming a variable the base does not define gives its `property` (and optionally
//!   `operation`, `span_range`), and the variable is appended to the member's
//!   `design_variables`.
//!
//! Every member passes the validation and the per-analysis cost limit of `POST /v1/analyses`;
//! the study as a whole may cost at most [`STUDY_WORK_MULTIPLE`] times the per-analysis limit on
//! computing time and may have at most [`MAX_MEMBERS`] members (and no more than the queue
//! holds). An offending field is named by JSON pointer into the study request:
//! `/variants/3/sweep/count` for a patch that makes member 3 invalid, `/base/...` (with the grid
//! member's values in the message) for a grid member.
//!
//! A base that is a `calibration` makes each member a fit of its variant's targets: the table
//! carries each member's fitted values and its onset targets' fitted onsets
//! ([`CalibrationSummary`]), so that a scatter of measurements becomes a scatter of fits.
//!
//! This module is the study's model without HTTP: the request types, the expansion into member
//! documents, and the rows of the study's results table. Storage is [`super::study_store`].

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value, json};

use crate::validation::{FieldError, ValidationErrors, located};

/// The most members one study may have.
pub const MAX_MEMBERS: usize = 100;

/// The most bytes of documents a study's members may hold together (compact JSON, before
/// stored definitions are resolved): each member is a copy of the base, built whole in memory
/// (about seven times its JSON as a value tree) and stored as its own row, so that a base near
/// the body limit times 100 members would take gigabytes for one request. A large blade is
/// stored once (`POST /v1/blades`) and referred to by id, which every member then shares.
pub const MAX_MEMBER_DOCUMENT_BYTES: usize = 8 << 20;

/// The most axes of a grid.
pub const MAX_AXES: usize = 8;

/// A study's estimated computing time may be at most this many times the per-analysis limit.
pub const STUDY_WORK_MULTIPLE: f64 = 10.0;

/// `POST /v1/studies`: a base document and its variants (exactly one of `variants`, `grid`).
#[derive(Debug, Clone, Deserialize, Serialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StudyRequest {
    /// The analysis document every member starts from (as `POST /v1/analyses` takes it; a
    /// patch may supply what it leaves out, so it is validated per member).
    #[schema(value_type = Object)]
    pub base: Value,
    /// JSON Merge Patches (RFC 7396), one member each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Vec<Object>>, min_items = 1, max_items = 100)]
    pub variants: Option<Vec<Value>>,
    /// A cartesian grid over design variables.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, max_items = 8)]
    pub grid: Option<Vec<GridAxis>>,
}

/// One axis of a grid: a design variable and the values it takes.
#[derive(Debug, Clone, Deserialize, Serialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GridAxis {
    /// The design variable's `name` (the base's, or a new one with `property`).
    pub name: String,
    /// The values of its `value`, in order.
    pub values: Vec<f64>,
    /// For a variable the base does not define: its `property`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub property: Option<String>,
    /// For a variable the base does not define: `scale` or `offset`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub operation: Option<String>,
    /// For a variable the base does not define: `[r_start, r_end]`, fractions of the span.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_range: Option<[f64; 2]>,
}

/// How a study's variants were given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VariantForm {
    Patches,
    Grid,
}

impl VariantForm {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Patches => "patches",
            Self::Grid => "grid",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "patches" => Some(Self::Patches),
            "grid" => Some(Self::Grid),
            _ => None,
        }
    }
}

/// One member before validation: its document and what distinguishes it.
#[derive(Debug, Clone, PartialEq)]
pub struct MemberDraft {
    pub index: usize,
    pub document: Value,
    /// The merge patch, or the grid values as `{name: value}`.
    pub variant: Value,
    /// For a grid member, the index of its value in each axis's `values` (empty for a patch).
    pub value_indices: Vec<usize>,
}

/// The members of a study, in variant order.
#[derive(Debug, Clone, PartialEq)]
pub struct Expanded {
    pub form: VariantForm,
    /// The grid's design-variable names in axis order (empty for patches).
    pub axes: Vec<String>,
    /// Per axis, whether it adds its design variable (gives its `property`) rather than set
    /// the base's (empty for patches).
    pub axis_adds_variable: Vec<bool>,
    pub members: Vec<MemberDraft>,
}

/// Parses a study request, naming the offending field on failure.
pub fn parse(body: Value) -> Result<StudyRequest, ValidationErrors> {
    // `null` is no list (serde would read it as absent)
    for field in ["variants", "grid"] {
        if body.get(field).is_some_and(Value::is_null) {
            return Err(ValidationErrors::single(
                format!("/{field}"),
                "must be a list (leave the field out instead of null)",
            ));
        }
    }
    serde_path_to_error::deserialize(body).map_err(|e| {
        let (pointer, message) = located(e.path(), e.inner().to_string());
        ValidationErrors::single(pointer, message)
    })
}

fn valid_name(name: &str) -> bool {
    (1..=64).contains(&name.len())
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || matches!(b, b'_' | b'.' | b'-'))
}

/// The members of a request, or every problem with its variants (the members' documents are
/// validated afterwards, by the engine).
pub fn expand(request: &StudyRequest) -> Result<Expanded, ValidationErrors> {
    // else every member's document would be refused, at a pointer under each variant
    if !request.base.is_object() {
        return Err(ValidationErrors::single(
            "/base",
            "must be an analysis document (a JSON object with its `analysis`)",
        ));
    }
    match (&request.variants, &request.grid) {
        (Some(patches), None) => expand_patches(&request.base, patches),
        (None, Some(axes)) => expand_grid(&request.base, axes),
        (Some(_), Some(_)) => Err(ValidationErrors::single(
            "/grid",
            "give either variants (merge patches) or grid, not both",
        )),
        (None, None) => Err(ValidationErrors::single(
            "",
            "a study needs variants (a list of JSON Merge Patches) or grid (axes over design \
             variables)",
        )),
    }
}

fn json_bytes(value: &Value) -> usize {
    serde_json::to_string(value).map_or(0, |text| text.len())
}

/// Refuses, at `pointer`, a study whose `count` members (copies of `base`, with `extra_bytes`
/// of patches among them) would hold more than [`MAX_MEMBER_DOCUMENT_BYTES`], before any is
/// built.
fn within_member_bytes(
    base: &Value,
    count: usize,
    extra_bytes: usize,
    pointer: &str,
) -> Result<(), ValidationErrors> {
    let bytes = count
        .saturating_mul(json_bytes(base))
        .saturating_add(extra_bytes);
    if bytes <= MAX_MEMBER_DOCUMENT_BYTES {
        return Ok(());
    }
    Err(ValidationErrors::single(
        pointer,
        format!(
            "the study's {count} members would hold {:.1} MiB of documents together, above \
             {} MiB: store a large blade or rotor once (POST /v1/blades, /v1/rotors) and refer \
             to it by id in the base, or make fewer members",
            bytes as f64 / (1u64 << 20) as f64,
            MAX_MEMBER_DOCUMENT_BYTES >> 20
        ),
    ))
}

fn expand_patches(base: &Value, patches: &[Value]) -> Result<Expanded, ValidationErrors> {
    if patches.is_empty() || patches.len() > MAX_MEMBERS {
        return Err(ValidationErrors::single(
            "/variants",
            format!(
                "a study has 1 to {MAX_MEMBERS} variants (got {})",
                patches.len()
            ),
        ));
    }
    let patch_bytes = patches.iter().map(json_bytes).sum();
    within_member_bytes(base, patches.len(), patch_bytes, "/variants")?;
    let members = patches
        .iter()
        .enumerate()
        .map(|(index, patch)| {
            let mut document = base.clone();
            // RFC 7396 JSON Merge Patch
            json_patch::merge(&mut document, patch);
            MemberDraft {
                index,
                document,
                variant: patch.clone(),
                value_indices: Vec::new(),
            }
        })
        .collect();
    Ok(Expanded {
        form: VariantForm::Patches,
        axes: Vec::new(),
        axis_adds_variable: Vec::new(),
        members,
    })
}

/// The base's design variable named `name`: its index in `design_variables`.
fn base_variable(base: &Value, name: &str) -> Option<usize> {
    base.get("design_variables")?
        .as_array()?
        .iter()
        .position(|v| v.get("name").and_then(Value::as_str) == Some(name))
}

fn check_axes(base: &Value, axes: &[GridAxis]) -> Result<usize, ValidationErrors> {
    let mut errors = Vec::new();
    let mut error = |pointer: String, message: String| errors.push(FieldError { pointer, message });
    if axes.is_empty() || axes.len() > MAX_AXES {
        error(
            "/grid".into(),
            format!("a grid has 1 to {MAX_AXES} axes (got {})", axes.len()),
        );
    }
    if base
        .get("design_variables")
        .is_some_and(|v| !v.is_array() && !v.is_null())
    {
        error(
            "/base/design_variables".into(),
            "must be a list of design variables for a grid to set".into(),
        );
    }
    let mut product: usize = 1;
    for (i, axis) in axes.iter().enumerate() {
        let at = |field: &str| format!("/grid/{i}/{field}");
        if !valid_name(&axis.name) {
            error(
                at("name"),
                "a design variable's name is 1 to 64 of A-Z a-z 0-9 _ . -".into(),
            );
        }
        if axes[..i].iter().any(|a| a.name == axis.name) {
            error(
                at("name"),
                format!("design variable {:?} has two axes", axis.name),
            );
        }
        if axis.values.is_empty() {
            error(at("values"), "an axis needs at least one value".into());
        }
        // a design variable's value and span range are dimensionless: its physical range
        // (crate::validation::physical_range), at the axis's own field
        let (_, largest) = crate::validation::physical_range("value");
        let mut bounded = |pointer: String, v: f64| {
            if !v.is_finite() {
                error(pointer, "must be finite".into());
            } else if v.abs() > largest {
                error(
                    pointer,
                    format!(
                        "must lie in [-{largest:e}, {largest:e}], its physical range (got {v:e})"
                    ),
                );
            }
        };
        for (j, v) in axis.values.iter().enumerate() {
            bounded(format!("/grid/{i}/values/{j}"), *v);
        }
        for (j, v) in axis.span_range.iter().flatten().enumerate() {
            bounded(format!("/grid/{i}/span_range/{j}"), *v);
        }
        let defined = base_variable(base, &axis.name);
        // the base's own value, which the axis replaces in every member, is in range too
        if let Some(k) = defined
            && let Some(v) = base["design_variables"][k]
                .get("value")
                .and_then(Value::as_f64)
        {
            bounded(format!("/base/design_variables/{k}/value"), v);
        }
        let defined = defined.is_some();
        let restated = axis.property.is_some() || axis.operation.is_some();
        if defined && (restated || axis.span_range.is_some()) {
            error(
                at("property"),
                format!(
                    "the base document defines design variable {:?}; its axis gives only name \
                     and values",
                    axis.name
                ),
            );
        }
        if !defined && axis.property.is_none() {
            error(
                at("property"),
                format!(
                    "the base document defines no design variable {:?}; give its property \
                     (and operation, span_range) here",
                    axis.name
                ),
            );
        }
        product = product.saturating_mul(axis.values.len().max(1));
    }
    if product > MAX_MEMBERS {
        error(
            "/grid".into(),
            format!("the grid has {product} points; a study has at most {MAX_MEMBERS} members"),
        );
    }
    if errors.is_empty() {
        Ok(product)
    } else {
        Err(ValidationErrors(errors))
    }
}

fn expand_grid(base: &Value, axes: &[GridAxis]) -> Result<Expanded, ValidationErrors> {
    let count = check_axes(base, axes)?;
    within_member_bytes(base, count, 0, "/grid")?;
    let mut members = Vec::with_capacity(count);
    for index in 0..count {
        // mixed radix, the last axis fastest
        let mut rest = index;
        let mut picks = vec![0.0; axes.len()];
        let mut value_indices = vec![0; axes.len()];
        for (k, axis) in axes.iter().enumerate().rev() {
            let n = axis.values.len();
            value_indices[k] = rest % n;
            picks[k] = axis.values[rest % n];
            rest /= n;
        }
        let mut document = base.clone();
        let mut variant = Map::new();
        for (axis, value) in axes.iter().zip(&picks) {
            set_variable(&mut document, axis, *value);
            variant.insert(axis.name.clone(), json!(value));
        }
        members.push(MemberDraft {
            index,
            document,
            variant: Value::Object(variant),
            value_indices,
        });
    }
    Ok(Expanded {
        form: VariantForm::Grid,
        axes: axes.iter().map(|a| a.name.clone()).collect(),
        axis_adds_variable: axes.iter().map(|a| a.property.is_some()).collect(),
        members,
    })
}

/// Sets the `value` of the design variable of `axis` in `document` (appending it if absent).
fn set_variable(document: &mut Value, axis: &GridAxis, value: f64) {
    let index = base_variable(document, &axis.name);
    let Some(map) = document.as_object_mut() else {
        return;
    };
    let list = map
        .entry("design_variables")
        .or_insert_with(|| Value::Array(Vec::new()));
    if list.is_null() {
        *list = Value::Array(Vec::new());
    }
    let Some(list) = list.as_array_mut() else {
        return;
    };
    match index.and_then(|i| list.get_mut(i)) {
        Some(Value::Object(variable)) => {
            variable.insert("value".into(), json!(value));
        }
        _ => {
            let mut variable = Map::new();
            variable.insert("name".into(), json!(axis.name));
            if let Some(p) = &axis.property {
                variable.insert("property".into(), json!(p));
            }
            if let Some(o) = &axis.operation {
                variable.insert("operation".into(), json!(o));
            }
            if let Some(r) = &axis.span_range {
                variable.insert("span_range".into(), json!(r));
            }
            variable.insert("value".into(), json!(value));
            list.push(Value::Object(variable));
        }
    }
}

mod locate;
pub use locate::*;
mod table;
pub use table::*;

#[cfg(test)]
mod tests {
    use super::*;

    /// RFC 7396 section 3's example, as the variants are patched (json_patch::merge).
    #[test]
    fn merge_patch_follows_rfc_7396_section_3() {
        let mut target = json!({
            "title": "Goodbye!",
            "author": {"givenName": "John", "familyName": "Doe"},
            "tags": ["example", "sample"],
            "content": "This will be unchanged"
        });
        let patch = json!({
            "title": "Hello!",
            "phoneNumber": "+01-123-456-7890",
            "author": {"familyName": null},
            "tags": ["example"]
        });
        json_patch::merge(&mut target, &patch);
        assert_eq!(
            target,
            json!({
                "title": "Hello!",
                "author": {"givenName": "John"},
                "tags": ["example"],
                "content": "This will be unchanged",
                "phoneNumber": "+01-123-456-7890"
            })
        );
    }

    /// RFC 7396 appendix A, a few of its cases.
    #[test]
    fn merge_patch_follows_rfc_7396_appendix_a() {
        let cases = [
            (json!({"a": "b"}), json!({"a": "c"}), json!({"a": "c"})),
            (json!({"a": "b"}), json!({"a": null}), json!({})),
            (json!({"a": ["b"]}), json!({"a": "c"}), json!({"a": "c"})),
            (
                json!({"a": {"b": "c"}}),
                json!({"a": {"b": "d", "c": null}}),
                json!({"a": {"b": "d"}}),
            ),
            (json!(["a", "b"]), json!({"a": "b"}), json!({"a": "b"})),
            (
                json!({"e": null}),
                json!({"a": 1}),
                json!({"e": null, "a": 1}),
            ),
            (json!({"a": "foo"}), json!(null), json!(null)),
            (
                json!({}),
                json!({"a": {"bb": {"ccc": null}}}),
                json!({"a": {"bb": {}}}),
            ),
        ];
        for (mut target, patch, expected) in cases {
            json_patch::merge(&mut target, &patch);
            assert_eq!(target, expected, "patch {patch}");
        }
    }

    fn base() -> Value {
        json!({
            "analysis": "flutter_sweep",
            "design_variables": [{"name": "gj", "property": "torsion_stiffness", "value": 1.0}]
        })
    }

    #[test]
    fn grid_is_the_cartesian_product_last_axis_fastest() {
        let request = StudyRequest {
            base: base(),
            variants: None,
            grid: Some(vec![
                GridAxis {
                    name: "gj".into(),
                    values: vec![0.9, 1.1],
                    property: None,
                    operation: None,
                    span_range: None,
                },
                GridAxis {
                    name: "cg".into(),
                    values: vec![-0.01, 0.0, 0.01],
                    property: Some("cg_position".into()),
                    operation: Some("offset".into()),
                    span_range: None,
                },
            ]),
        };
        let expanded = expand(&request).unwrap();
        assert_eq!(expanded.members.len(), 6);
        assert_eq!(expanded.axes, ["gj", "cg"]);
        let m4 = &expanded.members[4];
        assert_eq!(m4.variant, json!({"gj": 1.1, "cg": 0.0}));
        assert_eq!(
            m4.document["design_variables"],
            json!([
                {"name": "gj", "property": "torsion_stiffness", "value": 1.1},
                {"name": "cg", "property": "cg_position", "operation": "offset", "value": 0.0}
            ])
        );
        // the base is untouched
        assert_eq!(request.base["design_variables"][0]["value"], 1.0);
    }

    #[test]
    fn grid_errors_name_the_axis_field() {
        let axis = |name: &str, n: usize| GridAxis {
            name: name.into(),
            values: (0..n).map(|i| i as f64).collect(),
            property: None,
            operation: None,
            span_range: None,
        };
        let request = StudyRequest {
            base: base(),
            variants: None,
            grid: Some(vec![axis("gj", 11), axis("kp", 10)]),
        };
        let errors = expand(&request).unwrap_err();
        let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(pointers, ["/grid/1/property", "/grid"], "{errors}");
        assert!(errors.0[1].message.contains("110 points"), "{errors}");
    }

    #[test]
    fn a_base_that_is_not_an_object_is_named_at_base() {
        let request = StudyRequest {
            base: json!(null),
            variants: Some(vec![json!({})]),
            grid: None,
        };
        let errors = expand(&request).unwrap_err();
        assert_eq!(errors.0[0].pointer, "/base", "{errors}");
    }

    #[test]
    fn csv_quotes_patches_and_keeps_one_column_per_sensitivity() {
        let members = vec![
            MemberResult {
                index: 0,
                variant: json!({"sweep": {"count": 3}}),
                analysis_id: "a".into(),
                status: "succeeded".into(),
                calibration: None,
                onsets: Some(vec![json!({
                    "aero_model": "wagner", "kind": "flutter", "mode": "F2",
                    "parameter": "rotor_speed", "value": 54.0, "percent_nominal": 135.0,
                    "frequency_hz": 16.5, "blade_phase": null,
                    "sensitivities": [{"design_variable": "gj", "d_value": 2.0,
                                       "d_percent_nominal": 5.0, "d_frequency_hz": 0.1}]
                })]),
            },
            MemberResult {
                index: 1,
                variant: json!({}),
                analysis_id: "b".into(),
                status: "queued".into(),
                onsets: None,
                calibration: None,
            },
        ];
        let columns = columns(VariantForm::Patches, &[], &members);
        let rows = rows(VariantForm::Patches, &[], &members);
        let csv = to_csv(&columns, &rows);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "variant_index,patch,analysis_id,status,aero_model,blade_phase,kind,mode,parameter,\
             onset_value,percent_nominal,frequency_hz,d_value[gj],d_percent_nominal[gj]"
        );
        assert_eq!(
            lines[1],
            "0,\"{\"\"sweep\"\":{\"\"count\"\":3}}\",a,succeeded,wagner,,flutter,F2,rotor_speed,\
             54.0,135.0,16.5,2.0,5.0"
        );
        assert_eq!(lines[2], "1,{},b,queued,,,,,,,,,,");
    }

    #[test]
    fn a_calibration_member_has_its_fitted_values_and_one_row_per_onset_target() {
        let answer = json!({
            "analysis": "calibration", "converged": false, "cost": 0.5,
            "variables": [{"name": "gj", "value": 0.8}, {"name": "cg", "value": 0.003}],
            "onset_targets": [{
                "aero_model": "wagner", "inter_blade_phase_index": 2, "kind": "flutter",
                "target": 110.0, "fitted": 112.5, "coupled_with": "F1-F3", "mode": "F1",
                "frequency_hz": 53.2
            }],
            "calibrated_flutter_sweep": {"rotor": {"blade_count": 4}}
        });
        assert_eq!(CalibrationSummary::of(&json!({"analysis": "modes"})), None);
        // from the stored text, the same summary, with the rest of the answer skipped unbuilt:
        // a number no tree of values can hold, where the answer's iterations would be
        let text = answer.to_string();
        let stored = format!(
            "{}, \"iterations\": [{}]}}",
            text.trim_end_matches('}'),
            vec!["{\"cost\": 1e400}"; 1000].join(",")
        );
        assert!(serde_json::from_str::<serde_json::Value>(&stored).is_err());
        assert_eq!(
            CalibrationSummary::of_text(&stored).unwrap(),
            CalibrationSummary::of(&answer)
        );
        assert_eq!(
            CalibrationSummary::of_text(r#"{"analysis": "modes", "x": 1e400}"#).unwrap(),
            None
        );
        let members = [
            MemberResult {
                index: 0,
                variant: json!({}),
                analysis_id: "a".into(),
                status: "succeeded".into(),
                onsets: None,
                calibration: CalibrationSummary::of(&answer),
            },
            MemberResult {
                index: 1,
                variant: json!({}),
                analysis_id: "b".into(),
                status: "running".into(),
                onsets: None,
                calibration: None,
            },
        ];
        let columns = columns(VariantForm::Patches, &[], &members);
        let csv = to_csv(&columns, &rows(VariantForm::Patches, &[], &members));
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "variant_index,patch,analysis_id,status,converged,cost,fitted[gj],fitted[cg],\
             aero_model,blade_phase,kind,mode,parameter,onset_value,percent_nominal,\
             frequency_hz,onset_target_percent_nominal,coupled_with"
        );
        assert_eq!(
            lines[1],
            "0,{},a,succeeded,false,0.5,0.8,0.003,wagner,differential,flutter,F1,rotor_speed,,\
             112.5,53.2,110.0,F1-F3"
        );
        assert_eq!(lines[2], "1,{},b,running,,,,,,,,,,,,,,");
    }
}
