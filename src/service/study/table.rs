//! A study's results table: one row per member and onset (per onset target for a calibration
//! member), keyed by its columns, as JSON rows or CSV (docs/SERVICE.md, "Design studies").

use serde_json::{Map, Value, json};

use super::VariantForm;
use crate::aeroelastic::sweep::phases::phase_name;

/// One member as its results table sees it.
#[derive(Debug, Clone)]
pub struct MemberResult {
    pub index: i64,
    pub variant: Value,
    pub analysis_id: String,
    pub status: String,
    /// The member's onsets (`/v1/analyses/{id}/onsets`), when it succeeded with a sweep.
    pub onsets: Option<Vec<Value>>,
    /// The member's fit, when it succeeded as a calibration.
    pub calibration: Option<CalibrationSummary>,
}

/// What a calibration member (crate::analysis::calibration) puts in its study's table: whether
/// the fit converged, its cost, the fitted values, and each onset target's fitted onset.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSummary {
    pub converged: bool,
    pub cost: Value,
    /// `(name, value)` in the order of the document's `design_variables`.
    pub fitted: Vec<(String, Value)>,
    /// The onset targets' rows: the onset columns and `onset_target_percent_nominal`,
    /// `coupled_with`.
    pub onsets: Vec<Map<String, Value>>,
}

/// The parts of a stored answer that [`CalibrationSummary::of`] reads; serde skips every other
/// field without building it, so that the summary of a member whose answer is megabytes (its
/// iterations, its calibrated documents) holds the stored text and these few values, never the
/// answer's whole tree (several times the text).
#[derive(Debug, serde::Deserialize, serde::Serialize)]
struct SummaryFields {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    converged: Option<Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cost: Option<Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    variables: Option<Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    onset_targets: Option<Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    calibrated_flutter_sweep: Option<SweepFields>,
}

#[derive(Debug, serde::Deserialize, serde::Serialize)]
struct SweepFields {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rotor: Option<RotorFields>,
}

#[derive(Debug, serde::Deserialize, serde::Serialize)]
struct RotorFields {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    blade_count: Option<Value>,
}

/// An answer's `analysis`, and nothing else of it.
#[derive(Debug, serde::Deserialize)]
struct KindField {
    #[serde(default)]
    analysis: Option<Value>,
}

impl CalibrationSummary {
    /// From a calibration's stored answer, building only the fields the summary reads (the
    /// same summary as [`Self::of`] of the whole answer); `None` for any other analysis.
    pub fn of_text(text: &str) -> Result<Option<Self>, serde_json::Error> {
        let kind: KindField = serde_json::from_str(text)?;
        if kind.analysis.as_ref().and_then(Value::as_str) != Some("calibration") {
            return Ok(None);
        }
        let fields: SummaryFields = serde_json::from_str(text)?;
        let mut answer = serde_json::to_value(fields)?;
        answer["analysis"] = json!("calibration");
        Ok(Self::of(&answer))
    }

    /// From a calibration's answer; `None` for any other analysis.
    pub fn of(answer: &Value) -> Option<Self> {
        if answer.get("analysis").and_then(Value::as_str) != Some("calibration") {
            return None;
        }
        let list = |k: &str| answer.get(k).and_then(Value::as_array).cloned();
        let fitted = list("variables")
            .unwrap_or_default()
            .iter()
            .filter_map(|v| {
                let name = v.get("name")?.as_str()?.to_string();
                Some((name, v.get("value").cloned().unwrap_or(Value::Null)))
            })
            .collect();
        // the phase's name as a sweep's onsets carry it needs the rotor's blade count
        let blade_count = answer
            .pointer("/calibrated_flutter_sweep/rotor/blade_count")
            .and_then(Value::as_u64)
            .and_then(|n| u32::try_from(n).ok());
        let onsets = list("onset_targets")
            .unwrap_or_default()
            .iter()
            .map(|t| {
                let field = |k: &str| t.get(k).cloned().unwrap_or(Value::Null);
                let phase = t
                    .get("inter_blade_phase_index")
                    .and_then(Value::as_u64)
                    .and_then(|n| u32::try_from(n).ok());
                let mut row = Map::new();
                row.insert("aero_model".into(), field("aero_model"));
                row.insert(
                    "blade_phase".into(),
                    match (phase, blade_count) {
                        (Some(n), Some(count)) => json!(phase_name(n, count)),
                        _ => Value::Null,
                    },
                );
                row.insert("kind".into(), field("kind"));
                row.insert("mode".into(), field("mode"));
                row.insert("parameter".into(), json!("rotor_speed"));
                // the target is in per cent of nominal whatever the sweep's unit
                row.insert("onset_value".into(), Value::Null);
                row.insert("percent_nominal".into(), field("fitted"));
                row.insert("frequency_hz".into(), field("frequency_hz"));
                row.insert("onset_target_percent_nominal".into(), field("target"));
                row.insert("coupled_with".into(), field("coupled_with"));
                row
            })
            .collect();
        Some(Self {
            converged: answer
                .get("converged")
                .and_then(Value::as_bool)
                .unwrap_or(false),
            cost: answer.get("cost").cloned().unwrap_or(Value::Null),
            fitted,
            onsets,
        })
    }
}

/// What a study's table has columns for beyond its fixed ones: the design variables that the
/// onsets carry sensitivities for, and with calibration members the fitted variables.
#[derive(Debug, Clone, Default)]
pub struct TableColumns {
    pub sensitivities: Vec<String>,
    /// The fitted variables' names, in first-seen order; `None` when no member is a
    /// calibration.
    pub fitted: Option<Vec<String>>,
}

impl TableColumns {
    /// The columns of `members`, all held at once.
    pub fn of(axes: &[String], members: &[MemberResult]) -> Self {
        let mut fitted = None;
        for member in members {
            add_fitted(&mut fitted, member);
        }
        Self {
            sensitivities: sensitivity_names(axes, members),
            fitted,
        }
    }
}

/// Adds a calibration member's fitted variables to `fitted`, in first-seen order (gathered one
/// member at a time where the table is streamed).
pub fn add_fitted(fitted: &mut Option<Vec<String>>, member: &MemberResult) {
    let Some(c) = member.calibration.as_ref() else {
        return;
    };
    let names = fitted.get_or_insert_with(Vec::new);
    for (name, _) in &c.fitted {
        if !names.contains(name) {
            names.push(name.clone());
        }
    }
}

/// The design variables named in the onsets' sensitivities, gathered one member at a time
/// (a study's results read its members' onsets one after the other, never all at once).
#[derive(Debug, Clone, Default)]
pub struct SensitivityNames {
    /// Every name an onset's sensitivities carry, in first-seen order.
    seen: Vec<String>,
}

impl SensitivityNames {
    /// Adds the names of one member's onsets.
    pub fn add(&mut self, onsets: &[Value]) {
        for onset in onsets {
            for s in onset
                .get("sensitivities")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                if let Some(name) = s.get("design_variable").and_then(Value::as_str)
                    && !self.seen.iter().any(|n| n == name)
                {
                    self.seen.push(name.to_string());
                }
            }
        }
    }

    /// The names in column order: the grid's axes first (an axis that no onset reports a
    /// sensitivity for has no column), then the others in first-seen order.
    pub fn finish(self, axes: &[String]) -> Vec<String> {
        let mut names: Vec<String> = axes
            .iter()
            .filter(|a| self.seen.contains(a))
            .cloned()
            .collect();
        names.extend(self.seen.into_iter().filter(|n| !axes.contains(n)));
        names
    }
}

/// The design variables named in the onsets' sensitivities, in first-seen order (the grid's
/// axes first).
pub fn sensitivity_names(axes: &[String], members: &[MemberResult]) -> Vec<String> {
    let mut names = SensitivityNames::default();
    for member in members {
        names.add(member.onsets.as_deref().unwrap_or(&[]));
    }
    names.finish(axes)
}

/// The rows of a study's results: one per member and onset (one with empty onset columns for a
/// member without onsets; one per onset target for a calibration member), as JSON objects keyed
/// by [`columns`].
pub fn rows(
    form: VariantForm,
    axes: &[String],
    members: &[MemberResult],
) -> Vec<Map<String, Value>> {
    let table = TableColumns::of(axes, members);
    members
        .iter()
        .flat_map(|member| member_rows(form, axes, &table, member))
        .collect()
}

/// One member's rows of the results (see [`rows`]), with the columns of `table` (gathered over
/// every member).
pub fn member_rows(
    form: VariantForm,
    axes: &[String],
    table: &TableColumns,
    member: &MemberResult,
) -> Vec<Map<String, Value>> {
    let names = &table.sensitivities;
    let mut out = Vec::new();
    let mut head = Map::new();
    head.insert("variant_index".into(), json!(member.index));
    match form {
        VariantForm::Patches => {
            head.insert("patch".into(), member.variant.clone());
        }
        VariantForm::Grid => {
            for axis in axes {
                head.insert(
                    format!("value[{axis}]"),
                    member.variant.get(axis).cloned().unwrap_or(Value::Null),
                );
            }
        }
    }
    head.insert("analysis_id".into(), json!(member.analysis_id));
    head.insert("status".into(), json!(member.status));
    if let Some(fitted) = &table.fitted {
        let c = member.calibration.as_ref();
        head.insert(
            "converged".into(),
            c.map_or(Value::Null, |c| json!(c.converged)),
        );
        head.insert("cost".into(), c.map_or(Value::Null, |c| c.cost.clone()));
        for n in fitted {
            let value = c
                .and_then(|c| c.fitted.iter().find(|(name, _)| name == n))
                .map_or(Value::Null, |(_, v)| v.clone());
            head.insert(format!("fitted[{n}]"), value);
        }
        for k in CALIBRATION_ONSET_COLUMNS {
            head.insert((*k).into(), Value::Null);
        }
    }
    let no_sensitivities = |row: &mut Map<String, Value>| {
        for n in names {
            row.insert(format!("d_value[{n}]"), Value::Null);
            row.insert(format!("d_percent_nominal[{n}]"), Value::Null);
        }
    };
    if let Some(c) = member.calibration.as_ref().filter(|c| !c.onsets.is_empty()) {
        for onset in &c.onsets {
            let mut row = head.clone();
            row.extend(onset.clone());
            no_sensitivities(&mut row);
            out.push(row);
        }
        return out;
    }
    let onsets = member.onsets.as_deref().unwrap_or(&[]);
    if onsets.is_empty() {
        let mut row = head.clone();
        for c in ONSET_COLUMNS {
            row.insert((*c).into(), Value::Null);
        }
        no_sensitivities(&mut row);
        out.push(row);
        return out;
    }
    for onset in onsets {
        let mut row = head.clone();
        let field = |k: &str| onset.get(k).cloned().unwrap_or(Value::Null);
        row.insert("aero_model".into(), field("aero_model"));
        row.insert(
            "blade_phase".into(),
            onset
                .get("blade_phase")
                .and_then(|p| p.get("name"))
                .cloned()
                .unwrap_or(Value::Null),
        );
        row.insert("kind".into(), field("kind"));
        row.insert("mode".into(), field("mode"));
        row.insert("parameter".into(), field("parameter"));
        row.insert("onset_value".into(), field("value"));
        row.insert("percent_nominal".into(), field("percent_nominal"));
        row.insert("frequency_hz".into(), field("frequency_hz"));
        let sensitivities = onset.get("sensitivities").and_then(Value::as_array);
        for n in names {
            let s = sensitivities.and_then(|list| {
                list.iter()
                    .find(|s| s.get("design_variable").and_then(Value::as_str) == Some(n))
            });
            let d = |k: &str| s.and_then(|s| s.get(k)).cloned().unwrap_or(Value::Null);
            row.insert(format!("d_value[{n}]"), d("d_value"));
            row.insert(format!("d_percent_nominal[{n}]"), d("d_percent_nominal"));
        }
        out.push(row);
    }
    out
}

/// The onset columns, after the member's.
const ONSET_COLUMNS: &[&str] = &[
    "aero_model",
    "blade_phase",
    "kind",
    "mode",
    "parameter",
    "onset_value",
    "percent_nominal",
    "frequency_hz",
];

/// A calibration member's onset-target columns, after the onset columns.
const CALIBRATION_ONSET_COLUMNS: &[&str] = &["onset_target_percent_nominal", "coupled_with"];

/// The header of a study's results table: with calibration members, `converged`, `cost` and
/// `fitted[<name>]` after `status`, and the onset targets' columns after the onset columns.
pub fn columns(form: VariantForm, axes: &[String], members: &[MemberResult]) -> Vec<String> {
    columns_named(form, axes, &TableColumns::of(axes, members))
}

/// The header of a study's results table with the columns of `table`.
pub fn columns_named(form: VariantForm, axes: &[String], table: &TableColumns) -> Vec<String> {
    let mut columns = vec!["variant_index".to_string()];
    match form {
        VariantForm::Patches => columns.push("patch".into()),
        VariantForm::Grid => columns.extend(axes.iter().map(|a| format!("value[{a}]"))),
    }
    columns.push("analysis_id".into());
    columns.push("status".into());
    if let Some(fitted) = &table.fitted {
        columns.push("converged".into());
        columns.push("cost".into());
        columns.extend(fitted.iter().map(|n| format!("fitted[{n}]")));
    }
    columns.extend(ONSET_COLUMNS.iter().map(|c| (*c).to_string()));
    if table.fitted.is_some() {
        columns.extend(CALIBRATION_ONSET_COLUMNS.iter().map(|c| (*c).to_string()));
    }
    for n in &table.sensitivities {
        columns.push(format!("d_value[{n}]"));
        columns.push(format!("d_percent_nominal[{n}]"));
    }
    columns
}

/// One CSV field of `value` (crate::analysis::csv::field: RFC 4180 quoting, formulas
/// neutralised).
fn csv_field(value: &Value) -> String {
    let text = match value {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    crate::analysis::csv::field(&text).into_owned()
}

/// The results table as CSV (header first, `\n` line ends).
pub fn to_csv(columns: &[String], rows: &[Map<String, Value>]) -> String {
    let mut out = csv_header(columns);
    for row in rows {
        out.push_str(&csv_line(columns, row));
    }
    out
}

/// The CSV's header line, with its line end.
pub fn csv_header(columns: &[String]) -> String {
    let mut out = columns
        .iter()
        .map(|c| csv_field(&Value::String(c.clone())))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    out
}

/// One row as a CSV line, with its line end.
pub fn csv_line(columns: &[String], row: &Map<String, Value>) -> String {
    let mut line = columns
        .iter()
        .map(|c| csv_field(row.get(c).unwrap_or(&Value::Null)))
        .collect::<Vec<_>>()
        .join(",");
    line.push('\n');
    line
}
