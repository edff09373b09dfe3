//! A study member's document errors, named in the study request (docs/SERVICE.md, "Design
//! studies").

use serde_json::Value;

use super::{Expanded, MemberDraft, VariantForm, base_variable};
use crate::validation::{FieldError, ValidationErrors};

/// The member's document errors, named in the study request: `/variants/i/...` for a patch;
/// for a grid member, what its axes set at the axis (`/grid/i/values/j` for the value it took,
/// `/grid/i/property` and the like for a variable the axis adds), the rest at `/base/...`
/// with the grid values in the message. The same error of several members is named once
/// ([`dedup_errors`]).
pub fn locate(
    expanded: &Expanded,
    member: &MemberDraft,
    errors: ValidationErrors,
) -> Vec<FieldError> {
    errors
        .0
        .into_iter()
        .map(|e| match expanded.form {
            VariantForm::Patches => FieldError {
                pointer: format!("/variants/{}{}", member.index, e.pointer),
                message: e.message,
            },
            VariantForm::Grid => {
                let in_member = || {
                    format!(
                        "grid member {} ({}): {}",
                        member.index,
                        grid_values(&member.variant),
                        e.message
                    )
                };
                match at_axis(expanded, member, &e.pointer) {
                    // the grid's values together: which member says which combination
                    Some(pointer) if pointer == "/grid" => FieldError {
                        message: in_member(),
                        pointer,
                    },
                    Some(pointer) => FieldError {
                        pointer,
                        message: e.message,
                    },
                    None => FieldError {
                        pointer: format!("/base{}", e.pointer),
                        message: in_member(),
                    },
                }
            }
        })
        .collect()
}

/// The grid pointer of an error at `pointer` in a grid member's document, when one of the
/// grid's axes set what it names (module documentation of [`locate`]).
fn at_axis(expanded: &Expanded, member: &MemberDraft, pointer: &str) -> Option<String> {
    let rest = pointer.strip_prefix("/design_variables")?;
    if rest.is_empty() {
        // the list itself: the grid's own when every variable in it is an axis's
        let base_defines_none = member
            .document
            .get("design_variables")
            .and_then(Value::as_array)
            .is_some_and(|list| list.len() == expanded.axes.len())
            && expanded.axis_adds_variable.iter().all(|&adds| adds);
        return base_defines_none.then(|| "/grid".to_string());
    }
    let (k, field) = rest
        .strip_prefix('/')?
        .split_once('/')
        .map_or((rest.trim_start_matches('/'), ""), |(k, f)| (k, f));
    let k: usize = k.parse().ok()?;
    let axis = expanded
        .axes
        .iter()
        .position(|name| base_variable(&member.document, name) == Some(k))?;
    let field_name = field.split('/').next().unwrap_or("");
    if field_name == "value" {
        let j = member.value_indices.get(axis)?;
        return Some(format!("/grid/{axis}/values/{j}"));
    }
    let adds = expanded
        .axis_adds_variable
        .get(axis)
        .copied()
        .unwrap_or(false);
    match (adds, field_name) {
        (true, "") => Some(format!("/grid/{axis}")),
        (true, _) => Some(format!("/grid/{axis}/{field}")),
        (false, _) => None,
    }
}

/// `errors` with each (pointer, message) once, in the order they first came.
pub fn dedup_errors(errors: Vec<FieldError>) -> Vec<FieldError> {
    let mut seen = std::collections::HashSet::new();
    errors
        .into_iter()
        .filter(|e| seen.insert((e.pointer.clone(), e.message.clone())))
        .collect()
}

fn grid_values(variant: &Value) -> String {
    variant
        .as_object()
        .map(|m| {
            m.iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use serde_json::json;

    use super::*;
    use crate::service::study::{GridAxis, StudyRequest, expand};

    /// A grid member's errors in what an axis set are named at the axis, once however many
    /// members share them; the rest under `/base` with the member's values.
    #[test]
    fn grid_errors_are_located_at_their_axis_once() {
        let request = StudyRequest {
            base: json!({
                "analysis": "flutter_sweep",
                "design_variables": [{"name": "cg", "property": "cg_position", "value": 0.0}]
            }),
            variants: None,
            grid: Some(vec![
                GridAxis {
                    name: "gj".into(),
                    values: vec![1.0, 2.0],
                    property: Some("torsion_stiffness".into()),
                    operation: Some("scale".into()),
                    span_range: Some([0.9, 0.1]),
                },
                GridAxis {
                    name: "cg".into(),
                    values: vec![0.0, 0.01, 0.02],
                    property: None,
                    operation: None,
                    span_range: None,
                },
            ]),
        };
        let expanded = expand(&request).unwrap();
        let mut located = Vec::new();
        for member in &expanded.members {
            // gj is appended after the base's cg
            let errors = ValidationErrors(
                [
                    ("/design_variables/1/span_range", "bad range"),
                    ("/design_variables/1/value", "bad gj"),
                    ("/design_variables/0/value", "bad cg"),
                    ("/design_variables/0/property", "bad property"),
                    ("/design_variables", "the blade is not valid"),
                    ("/sweep/count", "bad count"),
                ]
                .iter()
                .map(|(pointer, message)| FieldError {
                    pointer: (*pointer).into(),
                    message: (*message).into(),
                })
                .collect(),
            );
            located.extend(locate(&expanded, member, errors));
        }
        let located = dedup_errors(located);
        let at = |pointer: &str| located.iter().filter(|e| e.pointer == pointer).count();
        assert_eq!(at("/grid/0/span_range"), 1, "{located:?}");
        assert_eq!(at("/grid/0/values/0"), 1);
        assert_eq!(at("/grid/0/values/1"), 1);
        for j in 0..3 {
            assert_eq!(at(&format!("/grid/1/values/{j}")), 1, "{located:?}");
        }
        // the base's own fields, and what belongs to the member as a whole, per member
        assert_eq!(at("/base/design_variables/0/property"), 6);
        assert_eq!(at("/base/design_variables"), 6);
        assert_eq!(at("/base/sweep/count"), 6);
        assert!(
            located
                .iter()
                .find(|e| e.pointer == "/base/sweep/count")
                .unwrap()
                .message
                .starts_with("grid member 0 (")
        );
        assert_eq!(located.len(), 1 + 2 + 3 + 18);
    }

    #[test]
    fn patch_errors_are_located_under_their_variant() {
        let member = MemberDraft {
            index: 3,
            document: json!({}),
            variant: json!({"sweep": {"count": 1}}),
            value_indices: Vec::new(),
        };
        let expanded = Expanded {
            form: VariantForm::Patches,
            axes: Vec::new(),
            axis_adds_variable: Vec::new(),
            members: Vec::new(),
        };
        let located = locate(
            &expanded,
            &member,
            ValidationErrors::single("/sweep/count", "must lie in [2, 2001]"),
        );
        assert_eq!(located[0].pointer, "/variants/3/sweep/count");
    }
}
