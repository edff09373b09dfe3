//! What a calibration answers (crate::analysis::calibration): the fitted values, every
//! target's residual, the iterations (also as CSV), and the identifiability of the variables
//! from the scaled Jacobian's singular values (the module documentation of the parent).

use nalgebra::DMatrix;
use serde::Serialize;
use serde_json::Value;

use super::onsets::OnsetKind;
use super::{FrequencyUnit, IDENTIFIABILITY_THRESHOLD};
use crate::aero::AeroModel;
use crate::analysis::csv::{CsvTable, number};
use crate::analysis::design_variables::{DesignOperation, DesignVariable, Property};
use crate::analysis::modes::ModesOutput;

/// Which bound a fitted value sits at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum BoundSide {
    Lower,
    Upper,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct FittedVariable {
    pub name: String,
    pub property: Property,
    pub operation: DesignOperation,
    pub start_value: f64,
    pub value: f64,
    pub lower: f64,
    pub upper: f64,
    /// Set when the fitted value is at a bound: the bound, not the targets, decided it.
    pub at_bound: Option<BoundSide>,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct TargetResult {
    pub mode: String,
    pub rotor_speed_rad_s: f64,
    pub frequency_unit: FrequencyUnit,
    pub weight: f64,
    /// In `frequency_unit`: the measured value, the first-guess blade's and the fitted blade's.
    pub target: f64,
    pub start: f64,
    pub fitted: f64,
    /// fitted − target, in `frequency_unit`.
    pub residual: f64,
    /// (fitted − target)/target.
    pub relative_residual: f64,
    /// Under a model: the model and index the frequency is read at (absent in vacuo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aero_model: Option<AeroModel>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub inter_blade_phase_index: Option<u32>,
}

/// A damping target's result: damping ratios ζ = −Re s/|s| (fractions of critical).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct DampingTargetResult {
    pub mode: String,
    pub rotor_speed_rad_s: f64,
    pub aero_model: AeroModel,
    pub inter_blade_phase_index: u32,
    pub weight: f64,
    /// The measured ratio, the first-guess blade's and the fitted blade's.
    pub target: f64,
    pub start: f64,
    pub fitted: f64,
    /// fitted − target.
    pub residual: f64,
    /// (fitted − target)/|target|.
    pub relative_residual: f64,
}

/// An onset target's result, in per cent of the sweep rotor's nominal speed.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct OnsetTargetResult {
    pub aero_model: AeroModel,
    pub inter_blade_phase_index: u32,
    pub kind: OnsetKind,
    /// The coupling the target asks for (absent: any).
    pub coupling: Option<String>,
    pub weight: f64,
    /// The required onset, the first-guess blade's and the fitted blade's.
    pub target: f64,
    pub start: f64,
    pub fitted: f64,
    /// fitted − target, points of nominal.
    pub residual: f64,
    /// (fitted − target)/target.
    pub relative_residual: f64,
    /// The fitted blade's onset: the work table's coupling there, the tracked mode and the
    /// onset frequency [Hz].
    pub coupled_with: String,
    pub mode: String,
    pub frequency_hz: f64,
}

/// One trial step of the fit (iteration 0 is the start point).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct IterationRecord {
    pub iteration: usize,
    /// ½ Σ (weighted relative residual)² at the trial point (null when it could not be
    /// evaluated).
    pub cost: Option<f64>,
    /// ‖D·s‖ of the step (docs/MODEL.md §5.10).
    pub step_norm_scaled: f64,
    /// The Levenberg-Marquardt damping μ after this trial.
    pub damping: f64,
    pub gain_ratio: Option<f64>,
    pub accepted: bool,
    /// The trial point's values, in the order of `design_variables`.
    pub values: Vec<f64>,
    /// With onset targets: each one's onset at the trial point [% of nominal], in the order of
    /// `onset_targets` (null where the point could not be evaluated).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub onsets_percent_nominal: Vec<Option<f64>>,
    /// With damping targets: each one's damping ratio at the trial point, in the order of
    /// `damping_targets` (null where the point could not be evaluated).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub damping_ratios: Vec<Option<f64>>,
}

/// A combination Σ cₖ·xₖ/(bound widthₖ) of the variables (unit vector c).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct Combination {
    /// Its singular value over the largest.
    pub relative_singular_value: f64,
    pub components: Vec<CombinationComponent>,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct CombinationComponent {
    pub design_variable: String,
    pub coefficient: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct Identifiability {
    /// Singular values below this fraction of the largest name an unidentifiable combination.
    pub relative_threshold: f64,
    /// Singular values of the Jacobian of the weighted relative residuals with each column
    /// times its variable's bound width, decreasing, one per variable.
    pub singular_values: Vec<f64>,
    /// The combinations whose singular value is below the threshold.
    pub unidentifiable: Vec<Combination>,
}

/// The `calibration` result.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct CalibrationOutput {
    pub analysis: &'static str,
    pub converged: bool,
    /// Why the fit stopped.
    pub stop_reason: String,
    /// Trial steps taken (accepted and rejected).
    pub iteration_count: usize,
    pub cost: f64,
    pub variables: Vec<FittedVariable>,
    pub targets: Vec<TargetResult>,
    /// The damping targets' results (absent without damping targets).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub damping_targets: Vec<DampingTargetResult>,
    /// The onset targets' results (absent without onset targets).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub onset_targets: Vec<OnsetTargetResult>,
    pub iterations: Vec<IterationRecord>,
    pub identifiability: Identifiability,
    /// A `modes` document of the calibrated blade at the targets' rotor speeds: the variables
    /// written into its stations and root, ready for `rotorflutter run`.
    #[schema(value_type = Object)]
    pub calibrated_document: Value,
    /// That document's result: the calibrated blade's modes at the targets' speeds.
    pub calibrated_modes: ModesOutput,
    /// With onset targets or targets under a model: the `flutter_sweep` document of the
    /// calibrated blade on the section's rotor, ready for `rotorflutter run`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Object>)]
    pub calibrated_flutter_sweep: Option<Value>,
    pub warnings: Vec<String>,
}

/// The scaled Jacobian's singular values and its unidentifiable combinations (module doc).
pub fn identifiability(
    jacobian: &DMatrix<f64>,
    widths: &[f64],
    variables: &[DesignVariable],
) -> Identifiability {
    let n = variables.len();
    let rows = jacobian.nrows().max(n);
    // padded with zero rows to at least n, so that V is square: with fewer targets than
    // variables the missing singular values are zeros
    let scaled = DMatrix::from_fn(rows, n, |i, k| {
        if i < jacobian.nrows() {
            jacobian[(i, k)] * widths[k]
        } else {
            0.0
        }
    });
    let svd = scaled.svd(false, true);
    let v_t = svd.v_t.unwrap_or_else(|| DMatrix::identity(n, n));
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let singular_values: Vec<f64> = order.iter().map(|&i| svd.singular_values[i]).collect();
    let largest = singular_values.first().copied().unwrap_or(0.0);
    let unidentifiable = order
        .iter()
        .filter(|&&i| {
            svd.singular_values[i] < IDENTIFIABILITY_THRESHOLD * largest || largest == 0.0
        })
        .map(|&i| {
            let row = v_t.row(i);
            // sign: the largest component positive
            let sign = if row
                .iter()
                .fold(0.0f64, |a, &c| if c.abs() > a.abs() { c } else { a })
                < 0.0
            {
                -1.0
            } else {
                1.0
            };
            Combination {
                relative_singular_value: if largest > 0.0 {
                    svd.singular_values[i] / largest
                } else {
                    0.0
                },
                components: variables
                    .iter()
                    .enumerate()
                    .map(|(k, dv)| CombinationComponent {
                        design_variable: dv.name.clone(),
                        coefficient: sign * row[k],
                    })
                    .collect(),
            }
        })
        .collect();
    Identifiability {
        relative_threshold: IDENTIFIABILITY_THRESHOLD,
        singular_values,
        unidentifiable,
    }
}

impl CalibrationOutput {
    /// The iterations: one row per trial step, the variables' values in columns
    /// `value_<name>`, then each onset target's onset and each damping target's ratio.
    pub fn to_csv(&self) -> String {
        let mut header: Vec<String> = [
            "iteration",
            "accepted",
            "cost",
            "step_norm_scaled",
            "damping",
            "gain_ratio",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        header.extend(self.variables.iter().map(|v| format!("value_{}", v.name)));
        header.extend((0..self.onset_targets.len()).map(|j| format!("onset_{j}_percent_nominal")));
        header.extend((0..self.damping_targets.len()).map(|j| format!("damping_{j}_ratio")));
        let columns: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut t = CsvTable::with_header(&columns);
        for r in &self.iterations {
            let mut row = vec![
                r.iteration.to_string(),
                r.accepted.to_string(),
                number(r.cost),
                number(Some(r.step_norm_scaled)),
                number(Some(r.damping)),
                number(r.gain_ratio),
            ];
            row.extend(r.values.iter().map(|x| number(Some(*x))));
            row.extend(r.onsets_percent_nominal.iter().map(|x| number(*x)));
            row.extend(r.damping_ratios.iter().map(|x| number(*x)));
            t.push_row(row);
        }
        t.finish()
    }
}
