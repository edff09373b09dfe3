//! `calibration`: tunes a first-guess distributed blade until its in-vacuo frequencies match
//! measured ones (shake-test frequencies of named modes at given rotor speeds), by bounded
//! least squares on the analytic frequency sensitivities (docs/MODEL.md §5.10).
//!
//! The variables are `design_variables` (crate::analysis::design_variables: which property,
//! scale or offset, span range) with bounds; the targets are frequencies of modes named as the
//! `modes` analysis names them (F1, L1, T1, …) at rotor speeds in rad/s, rpm or per cent of a
//! nominal speed. [`evaluate`] gives the frequencies and their derivatives, [`fit`] the
//! Levenberg-Marquardt iteration with its equations. The answer holds the fitted values (flagged
//! at a bound), every target's residual, the iterations, the Jacobian's singular values with the
//! variable combinations the targets cannot identify, and the calibrated blade as a `modes`
//! document ready to run.
//!
//! Onset targets ([`onsets`]) add required flutter or divergence onsets of a flutter sweep the
//! document describes: each evaluation runs it, and the onsets' analytic sensitivities are
//! their Jacobian rows.
//!
//! **Identifiability.** At the solution, the Jacobian of the weighted relative residuals with
//! each column multiplied by its variable's bound width (the effect of moving the variable
//! across its whole allowed range) is decomposed, J̃ = U Σ Vᵀ. A right singular vector whose
//! singular value is below [`IDENTIFIABILITY_THRESHOLD`] times the largest is a combination of
//! the variables that changes no target to first order: the targets cannot tell its
//! components apart (a flap-stiffness and a mass scale seen only through flap frequencies of a
//! blade with its CG on the elastic axis: ω² = (EI/m)·a + Ω²·b at any rotor speed). With fewer
//! targets than variables the missing singular values are zero and their vectors are reported
//! too.

pub mod aero_targets;
mod estimate;
pub mod evaluate;
pub mod fit;
pub mod onsets;
pub mod output;
mod residuals;

use std::f64::consts::PI;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use serde_json::json;

use self::aero_targets::{DampingTarget, unit_name};
use self::evaluate::{EvaluationError, blade_at};
use self::fit::Stop;
use self::onsets::{OnsetSweep, OnsetTarget};
pub use self::output::*;
use self::residuals::{Problem, evaluate_all};
use super::design_variables::{
    DesignOperation, DesignVariable, Property, apply_to_blade, validate_for,
};
use super::modes::{COLLECTIVE_DEG, Modes, RotorSpeedUnit, RotorSpeeds};
use super::{Analysis, RunControl, with_silent_control};
use crate::aero::AeroModel;
use crate::error::AnalysisError;
use crate::structure::BladeDefinition;
use crate::validation::{ValidationErrors, Validator};

/// Largest number of targets of one document.
pub const MAX_TARGETS: usize = 200;
/// Largest number of variables of one document.
pub const MAX_VARIABLES: usize = 20;
/// Bound of `max_iterations` (trial steps of the fit).
pub const MAX_ITERATIONS: usize = 200;
pub const DEFAULT_MAX_ITERATIONS: usize = 50;
/// Singular values of the scaled Jacobian below this fraction of the largest name an
/// unidentifiable combination: the analytic derivatives are accurate to about 1e-8 relative
/// (crate::analysis::design_variables's step), so a smaller ratio is indistinguishable from a
/// combination that the targets do not see at all.
pub const IDENTIFIABILITY_THRESHOLD: f64 = 1e-6;
/// A fitted value within this fraction of its bound width from a bound is flagged as at it.
pub const AT_BOUND_FRACTION: f64 = 1e-9;

/// Unit of a target frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyUnit {
    Hz,
    RadS,
    /// Multiples of the target's rotor speed (not at Ω = 0).
    PerRev,
}

/// One measured frequency: in vacuo, or under an aerodynamic model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// The mode's name as the `modes` analysis gives it at this rotor speed (F1, L1, T1, …),
    /// or under `aero_model` the tracked mode's name at this point of the section's rotor.
    pub mode: String,
    pub rotor_speed: f64,
    pub rotor_speed_unit: RotorSpeedUnit,
    /// The measured frequency (in vacuo, or the damped frequency under `aero_model`), in
    /// `frequency_unit`.
    pub frequency: f64,
    pub frequency_unit: FrequencyUnit,
    /// Weight of the relative residual (default 1).
    #[serde(default = "one")]
    pub weight: f64,
    /// Absent: in vacuo. A model the `flutter_sweep` section runs: the frequency is read on
    /// the section's rotor at this speed under it (docs/MODEL.md §5.10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero_model: Option<AeroModel>,
    /// With `aero_model`: 0 … N_b − 1 (default 0, the collective).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inter_blade_phase_index: Option<u32>,
}

fn one() -> f64 {
    1.0
}

impl Target {
    /// E.g. "F1 at 0.5 rad_s", "F1 at 100 percent_nominal under wagner, n = 0".
    pub fn label(&self) -> String {
        let unit = unit_name(self.rotor_speed_unit);
        let under = self.aero_model.map_or(String::new(), |m| {
            format!(" under {}, n = {}", m.name(), self.phase_index())
        });
        format!("{} at {} {unit}{under}", self.mode, self.rotor_speed)
    }
}

// A type of its own rather than a DesignVariable flattened in: serde's `flatten` cannot be
// combined with `deny_unknown_fields`, and a misspelt field must be refused.
/// A design variable with the bounds the fit keeps it within.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CalibrationVariable {
    /// `[A-Za-z0-9_.-]{1,64}`, unique.
    #[schema(pattern = "^[A-Za-z0-9_.-]{1,64}$")]
    pub name: String,
    pub property: Property,
    pub operation: DesignOperation,
    /// The start value (default 1 for a scale, 0 for an offset): the first-guess blade.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_range: Option<[f64; 2]>,
    /// [lower, upper], lower < upper, the start value inside.
    pub bounds: [f64; 2],
}

impl CalibrationVariable {
    pub fn design_variable(&self) -> DesignVariable {
        DesignVariable {
            name: self.name.clone(),
            property: self.property,
            operation: self.operation,
            value: self.value,
            span_range: self.span_range,
        }
    }
}

fn default_max_iterations() -> usize {
    DEFAULT_MAX_ITERATIONS
}

/// The `calibration` document.
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// The first-guess blade: a distributed blade (the derivatives are the beam's).
    pub blade: BladeDefinition,
    /// Collective pitch of the test, degrees (turns the principal axes).
    #[serde(default)]
    pub collective_deg: f64,
    /// Nominal rotor speed of targets given in per cent of it.
    #[serde(default)]
    pub nominal_rad_s: Option<f64>,
    #[serde(default)]
    pub nominal_rpm: Option<f64>,
    /// Measured frequencies, in vacuo or under a model (none when the other targets are all).
    #[serde(default)]
    pub targets: Vec<Target>,
    /// Measured damping ratios under a model, read on `flutter_sweep`'s rotor.
    #[serde(default)]
    pub damping_targets: Vec<DampingTarget>,
    /// Required onsets of `flutter_sweep` (docs/MODEL.md §5.10).
    #[serde(default)]
    pub onset_targets: Vec<OnsetTarget>,
    /// The flutter sweep the onset targets are found in, and the rotor the targets under a
    /// model are read on (required with either).
    #[serde(default)]
    pub flutter_sweep: Option<OnsetSweep>,
    pub design_variables: Vec<CalibrationVariable>,
    /// Trial steps of the fit, at most (1 to 200, default 50).
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
}

impl Calibration {
    pub fn design_variables(&self) -> Vec<DesignVariable> {
        self.design_variables
            .iter()
            .map(CalibrationVariable::design_variable)
            .collect()
    }

    pub fn nominal_rad_s(&self) -> Option<f64> {
        self.nominal_rad_s
            .or(self.nominal_rpm.map(|n| n * 2.0 * PI / 60.0))
    }

    /// A target's rotor speed [rad/s].
    pub fn rotor_speed_rad_s(&self, t: &Target) -> f64 {
        self.speed_rad_s(t.rotor_speed, t.rotor_speed_unit)
    }

    /// A rotor speed in `unit` [rad/s].
    pub fn speed_rad_s(&self, speed: f64, unit: RotorSpeedUnit) -> f64 {
        match unit {
            RotorSpeedUnit::RadS => speed,
            RotorSpeedUnit::Rpm => speed * 2.0 * PI / 60.0,
            RotorSpeedUnit::PercentNominal => {
                0.01 * speed * self.nominal_rad_s().unwrap_or(f64::NAN)
            }
        }
    }

    /// The in-vacuo targets' indices in `targets`.
    pub fn in_vacuo_targets(&self) -> Vec<usize> {
        (0..self.targets.len())
            .filter(|&i| self.targets[i].aero_model.is_none())
            .collect()
    }

    /// The distinct rotor speeds of the in-vacuo targets, increasing [rad/s].
    pub fn speeds_rad_s(&self) -> Vec<f64> {
        let mut speeds: Vec<f64> = self
            .targets
            .iter()
            .filter(|t| t.aero_model.is_none())
            .map(|t| self.rotor_speed_rad_s(t))
            .collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        speeds
    }

    /// Index of `t`'s rotor speed in [`Self::speeds_rad_s`].
    pub fn speed_index(&self, t: &Target) -> usize {
        let omega = self.rotor_speed_rad_s(t);
        self.speeds_rad_s()
            .iter()
            .position(|&s| s == omega)
            .unwrap_or(0)
    }

    /// A target's frequency [rad/s].
    pub fn target_rad_s(&self, t: &Target) -> f64 {
        from_rad_s_factor(t.frequency_unit, self.rotor_speed_rad_s(t)).recip() * t.frequency
    }
}

/// The factor that turns rad/s into `unit` at rotor speed `omega`.
fn from_rad_s_factor(unit: FrequencyUnit, omega: f64) -> f64 {
    match unit {
        FrequencyUnit::RadS => 1.0,
        FrequencyUnit::Hz => 1.0 / (2.0 * PI),
        FrequencyUnit::PerRev => 1.0 / omega,
    }
}

impl Analysis for Calibration {
    type Output = CalibrationOutput;

    fn validate(&self, v: &mut Validator) {
        v.at("blade", |v| self.blade.validate(v));
        if !matches!(self.blade, BladeDefinition::Distributed(_)) {
            v.error(
                "blade",
                "a calibration tunes a distributed blade (its frequencies' derivatives are the \
                 finite-element beam's)",
            );
        }
        v.in_range(
            "collective_deg",
            self.collective_deg,
            *COLLECTIVE_DEG.start(),
            *COLLECTIVE_DEG.end(),
        );
        match (self.nominal_rad_s, self.nominal_rpm) {
            (Some(_), Some(_)) => {
                v.error("nominal_rpm", "give nominal_rad_s or nominal_rpm, not both")
            }
            (Some(n), None) => v.positive("nominal_rad_s", n),
            (None, Some(n)) => v.positive("nominal_rpm", n),
            (None, None) => {}
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_iterations) {
            v.error(
                "max_iterations",
                format!("must lie in [1, {MAX_ITERATIONS}]"),
            );
        }
        v.at("targets", |v| {
            let total = self.targets.len() + self.damping_targets.len() + self.onset_targets.len();
            if total == 0 || total > MAX_TARGETS {
                v.error(
                    "",
                    format!(
                        "needs 1 to {MAX_TARGETS} targets (with the damping and onset targets)"
                    ),
                );
            }
            for (i, t) in self.targets.iter().enumerate() {
                v.at(i, |v| self.validate_target(t, v));
            }
        });
        let variables = self.design_variables();
        if self.design_variables.len() > MAX_VARIABLES {
            v.error(
                "design_variables",
                format!("at most {MAX_VARIABLES} variables"),
            );
        }
        self.validate_onsets(v);
        self.validate_aero_targets(v);
        validate_for(Some(&self.blade), false, &variables, v);
        v.at("design_variables", |v| {
            for (k, cv) in self.design_variables.iter().enumerate() {
                v.at(k, |v| self.validate_bounds(k, cv, v));
            }
        });
    }

    fn point_count(&self) -> u64 {
        self.max_iterations as u64 + 1
    }

    fn run(&self, control: &RunControl) -> Result<CalibrationOutput, AnalysisError> {
        let variables = self.design_variables();
        let start: Vec<f64> = variables.iter().map(DesignVariable::value).collect();
        let lower: Vec<f64> = self.design_variables.iter().map(|c| c.bounds[0]).collect();
        let upper: Vec<f64> = self.design_variables.iter().map(|c| c.bounds[1]).collect();
        let targets_rad_s: Vec<f64> = self.targets.iter().map(|t| self.target_rad_s(t)).collect();
        let mut problem = Problem {
            document: self,
            control,
            targets_rad_s: &targets_rad_s,
            failure: None,
            trials: 0,
        };
        let at = |x: &[f64]| {
            evaluate_all(self, x, false, control)
                .and_then(|e| Ok((e.rows(self, &targets_rad_s)?, e)))
                .map_err(|e| failure(e, self))
        };
        let (start_rows, start_evaluated) = evaluate_all(self, &start, false, control)
            .and_then(|e| Ok((e.rows(self, &targets_rad_s)?, e)))
            .map_err(|e| start_failure(e, self))?;
        let start_onsets = start_evaluated.onsets;
        let result = fit::fit(&mut problem, &start, &lower, &upper, self.max_iterations).map_err(
            |Stop(message)| match problem.failure.take() {
                Some(EvaluationError::Cancelled) => AnalysisError::Cancelled,
                Some(e) => failure(e, self),
                None => AnalysisError::numerical(message),
            },
        )?;
        let (fitted_rows, fitted_evaluated) = at(&result.values)?;
        let fitted_onsets = fitted_evaluated.onsets;

        let mut warnings = Vec::new();
        let fitted_variables: Vec<FittedVariable> = self
            .design_variables
            .iter()
            .enumerate()
            .map(|(k, cv)| {
                let x = result.values[k];
                let width = upper[k] - lower[k];
                let at_bound = if x <= lower[k] + AT_BOUND_FRACTION * width {
                    Some(BoundSide::Lower)
                } else if x >= upper[k] - AT_BOUND_FRACTION * width {
                    Some(BoundSide::Upper)
                } else {
                    None
                };
                if let Some(side) = at_bound {
                    warnings.push(format!(
                        "design variable '{}' ended at its {} bound ({x}): the bound, not the \
                         targets, decided its value",
                        cv.name,
                        if side == BoundSide::Lower {
                            "lower"
                        } else {
                            "upper"
                        }
                    ));
                }
                FittedVariable {
                    name: cv.name.clone(),
                    property: cv.property,
                    operation: cv.operation,
                    start_value: start[k],
                    value: x,
                    lower: lower[k],
                    upper: upper[k],
                    at_bound,
                }
            })
            .collect();
        let targets: Vec<TargetResult> = self
            .targets
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let omega = self.rotor_speed_rad_s(t);
                let factor = from_rad_s_factor(t.frequency_unit, omega);
                let f = fitted_rows[i].value;
                TargetResult {
                    mode: t.mode.clone(),
                    rotor_speed_rad_s: omega,
                    frequency_unit: t.frequency_unit,
                    weight: t.weight,
                    target: t.frequency,
                    start: start_rows[i].value * factor,
                    fitted: f * factor,
                    residual: f * factor - t.frequency,
                    relative_residual: (f - targets_rad_s[i]) / targets_rad_s[i],
                    aero_model: t.aero_model,
                    inter_blade_phase_index: t.aero_model.map(|_| t.phase_index()),
                }
            })
            .collect();
        let n = self.targets.len();
        let damping_targets: Vec<DampingTargetResult> = self
            .damping_targets
            .iter()
            .enumerate()
            .map(|(j, t)| {
                let (start, fitted) = (start_rows[n + j].value, fitted_rows[n + j].value);
                DampingTargetResult {
                    mode: t.mode.clone(),
                    rotor_speed_rad_s: self.speed_rad_s(t.rotor_speed, t.rotor_speed_unit),
                    aero_model: t.aero_model,
                    inter_blade_phase_index: t.inter_blade_phase_index,
                    weight: t.weight,
                    target: t.damping_ratio,
                    start,
                    fitted,
                    residual: fitted - t.damping_ratio,
                    relative_residual: (fitted - t.damping_ratio) / t.damping_ratio.abs(),
                }
            })
            .collect();
        let onset_targets: Vec<OnsetTargetResult> = self
            .onset_targets
            .iter()
            .zip(start_onsets.onsets.iter().zip(&fitted_onsets.onsets))
            .map(|(t, (start, fitted))| OnsetTargetResult {
                aero_model: t.aero_model,
                inter_blade_phase_index: t.inter_blade_phase_index,
                kind: t.kind,
                coupling: t.coupling.clone(),
                weight: t.weight,
                target: t.percent_nominal,
                start: start.percent_nominal,
                fitted: fitted.percent_nominal,
                residual: fitted.percent_nominal - t.percent_nominal,
                relative_residual: (fitted.percent_nominal - t.percent_nominal) / t.percent_nominal,
                coupled_with: fitted.coupled_with.clone(),
                mode: fitted.mode.clone(),
                frequency_hz: fitted.frequency_hz,
            })
            .collect();
        let jacobian = result
            .point
            .jacobian
            .clone()
            .unwrap_or_else(|| DMatrix::zeros(self.residual_count(), variables.len()));
        let widths: Vec<f64> = (0..variables.len()).map(|k| upper[k] - lower[k]).collect();
        let identifiability = identifiability(&jacobian, &widths, &variables);
        for c in &identifiability.unidentifiable {
            let parts: Vec<String> = c
                .components
                .iter()
                .filter(|p| p.coefficient.abs() >= 1e-3)
                .map(|p| format!("{:+.3}·{}", p.coefficient, p.design_variable))
                .collect();
            warnings.push(format!(
                "the targets cannot identify the combination {} (relative singular value {:.1e}): \
                 its components are not determined separately",
                parts.join(" "),
                c.relative_singular_value
            ));
        }
        if !result.outcome.converged() {
            warnings.push(format!(
                "the fit did not converge ({}); the values are where it stopped",
                result.outcome.describe()
            ));
        }

        let speeds = self.report_speeds_rad_s();
        let blade =
            blade_at(&self.blade, &variables, &result.values).map_err(AnalysisError::numerical)?;
        let modes = Modes {
            blade: blade.clone(),
            rotor_speeds: RotorSpeeds {
                unit: RotorSpeedUnit::RadS,
                nominal_rad_s: self.nominal_rad_s(),
                nominal_rpm: None,
                from: None,
                to: None,
                count: None,
                values: Some(speeds.clone()),
            },
            collective_deg: self.collective_deg,
            air_density_kg_m3: None,
            mode_shapes: false,
        };
        control.checkpoint()?;
        let calibrated_modes = with_silent_control(|c| modes.run(c))?;
        let mut calibrated_document = json!({
            "analysis": "modes",
            "blade": blade,
            "rotor_speeds": { "unit": "rad_s", "values": speeds },
            "collective_deg": self.collective_deg,
        });
        if let Some(n) = self.nominal_rad_s() {
            calibrated_document["rotor_speeds"]["nominal_rad_s"] = json!(n);
        }
        let calibrated_flutter_sweep = self
            .flutter_sweep
            .as_ref()
            .map(|section| self.onset_sweep_document(&calibrated_document["blade"], section));
        control.progress(self.point_count(), self.point_count());
        Ok(CalibrationOutput {
            analysis: "calibration",
            converged: result.outcome.converged(),
            stop_reason: result.outcome.describe().to_string(),
            iteration_count: result.trials.len() - 1,
            cost: result
                .trials
                .iter()
                .rev()
                .find(|t| t.accepted)
                .map_or(f64::NAN, |t| t.cost),
            variables: fitted_variables,
            targets,
            damping_targets,
            onset_targets,
            iterations: result
                .trials
                .iter()
                .enumerate()
                .map(|(i, t)| IterationRecord {
                    iteration: i,
                    cost: t.cost.is_finite().then_some(t.cost),
                    step_norm_scaled: t.step_norm_scaled,
                    damping: t.damping,
                    gain_ratio: t.gain_ratio,
                    accepted: t.accepted,
                    values: t.values.clone(),
                    onsets_percent_nominal: self.trial_onsets(t.residuals.as_deref()),
                    damping_ratios: self.trial_damping(t.residuals.as_deref()),
                })
                .collect(),
            identifiability,
            calibrated_document,
            calibrated_modes,
            calibrated_flutter_sweep,
            warnings,
        })
    }
}

impl Calibration {
    /// Frequency targets first, then damping targets, then onset targets: the fit's
    /// residuals.
    fn residual_count(&self) -> usize {
        self.targets.len() + self.damping_targets.len() + self.onset_targets.len()
    }

    /// The damping targets' ratios from a trial's residuals rⱼ = wⱼ(ζⱼ − tⱼ)/|tⱼ|.
    fn trial_damping(&self, residuals: Option<&[f64]>) -> Vec<Option<f64>> {
        let n = self.targets.len();
        self.damping_targets
            .iter()
            .enumerate()
            .map(|(j, t)| {
                residuals
                    .and_then(|r| r.get(n + j))
                    .map(|r| t.damping_ratio + r * t.damping_ratio.abs() / t.weight)
            })
            .collect()
    }

    /// The onset targets' onsets [% of nominal] from a trial's residuals rᵢ = wᵢ(Ωᵢ − tᵢ)/|tᵢ|.
    fn trial_onsets(&self, residuals: Option<&[f64]>) -> Vec<Option<f64>> {
        let n = self.targets.len() + self.damping_targets.len();
        self.onset_targets
            .iter()
            .enumerate()
            .map(|(j, t)| {
                residuals
                    .and_then(|r| r.get(n + j))
                    .map(|r| t.percent_nominal + r * t.percent_nominal.abs() / t.weight)
            })
            .collect()
    }

    /// The calibrated modes' rotor speeds: the frequency targets', or without them 0 and the
    /// onset sweep's nominal speed.
    fn report_speeds_rad_s(&self) -> Vec<f64> {
        let speeds = self.speeds_rad_s();
        if !speeds.is_empty() {
            return speeds;
        }
        let nominal = self.flutter_sweep.as_ref().map(|s| {
            s.rotor
                .nominal_rotor_speed_rad_s
                .or(s.rotor.nominal_rotor_speed_rpm.map(|n| n * 2.0 * PI / 60.0))
                .unwrap_or(0.0)
        });
        match nominal {
            Some(n) if n > 0.0 => vec![0.0, n],
            _ => vec![0.0],
        }
    }

    fn validate_target(&self, t: &Target, v: &mut Validator) {
        self.validate_mode_name(&t.mode, v);
        v.non_negative("rotor_speed", t.rotor_speed);
        if t.rotor_speed_unit == RotorSpeedUnit::PercentNominal && self.nominal_rad_s().is_none() {
            v.error(
                "rotor_speed_unit",
                "per-cent rotor speeds need nominal_rpm or nominal_rad_s",
            );
        }
        v.positive("frequency", t.frequency);
        if t.frequency_unit == FrequencyUnit::PerRev && t.rotor_speed == 0.0 {
            v.error(
                "frequency_unit",
                "a frequency per rev needs a rotor speed above zero",
            );
        }
        v.positive("weight", t.weight);
        if self
            .targets
            .iter()
            .take_while(|o| !std::ptr::eq(*o, t))
            .any(|o| {
                o.mode == t.mode
                    && o.aero_model == t.aero_model
                    && o.phase_index() == t.phase_index()
                    && self.rotor_speed_rad_s(o) == self.rotor_speed_rad_s(t)
            })
        {
            v.error("mode", "this mode at this rotor speed is a target twice");
        }
    }

    /// A mode's name at its field `mode`.
    fn validate_mode_name(&self, mode: &str, v: &mut Validator) {
        // A distributed blade's modes are F, L or T with their number in the family
        // (crate::structure::naming); a number beyond the retained modes is never found.
        // Digits only: `usize`'s parser also takes a sign (F+1), a name no mode has.
        let number = mode
            .strip_prefix(['F', 'L', 'T'])
            .filter(|n| {
                !n.starts_with('0') && !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())
            })
            .and_then(|n| n.parse::<usize>().ok());
        match (number, &self.blade) {
            (None, _) => v.error(
                "mode",
                "must name a mode as the modes analysis does: F, L or T and its number (F1, L2, T1)",
            ),
            (Some(n), BladeDefinition::Distributed(b)) if n > b.mode_count => v.error(
                "mode",
                format!(
                    "the blade retains {} modes (mode_count), so it has no '{mode}'",
                    b.mode_count
                ),
            ),
            _ => {}
        }
    }

    fn validate_bounds(&self, k: usize, cv: &CalibrationVariable, v: &mut Validator) {
        if cv.property == Property::Collective {
            v.error(
                "property",
                "the collective is a condition of the test: give collective_deg",
            );
            return;
        }
        let [lower, upper] = cv.bounds;
        if !(v.finite("bounds", lower) && v.finite("bounds", upper)) {
            return;
        }
        if lower >= upper {
            v.error("bounds", "must be [lower, upper] with lower < upper");
            return;
        }
        let start = cv.design_variable().value();
        if !(lower..=upper).contains(&start) {
            v.error(
                "value",
                format!("the start value {start} lies outside the bounds [{lower}, {upper}]"),
            );
        }
        // The blade must be valid with this variable anywhere in its bounds (a scale of 0 on a
        // stiffness, a CG moved off the chord): checked at both ends, the others at their
        // start values.
        let variables = self.design_variables();
        for end in [lower, upper] {
            let mut blade = self.blade.clone();
            let applied = variables.iter().enumerate().all(|(o, dv)| {
                let x = if o == k { end } else { dv.value() };
                apply_to_blade(&mut blade, dv, x).is_ok()
            });
            if !applied {
                return;
            }
            let mut inner = Validator::new();
            blade.validate(&mut inner);
            if let Err(errors) = inner.finish() {
                v.error(
                    "bounds",
                    format!("at the bound {end} the blade is not valid: {errors}"),
                );
            }
        }
    }
}

/// A target that the document's own start values cannot meet (its mode not retained or not
/// tracked at its speed, its onset not found): an input error at that target's field, since
/// the fit never began, with the same message as [`failure`].
fn start_failure(e: EvaluationError, document: &Calibration) -> AnalysisError {
    let pointer = match &e {
        EvaluationError::Target { index, .. } => format!("/targets/{index}/mode"),
        EvaluationError::Damping { index, .. } => format!("/damping_targets/{index}/mode"),
        EvaluationError::Onset { index, .. } => format!("/onset_targets/{index}"),
        EvaluationError::Model(_) | EvaluationError::Cancelled => return failure(e, document),
    };
    AnalysisError::Invalid(ValidationErrors::single(pointer, e.message(document)))
}

/// The failure of an evaluation outside the fit's trials, as the analysis's answer.
fn failure(e: EvaluationError, document: &Calibration) -> AnalysisError {
    match e {
        EvaluationError::Cancelled => AnalysisError::Cancelled,
        other => AnalysisError::numerical(other.message(document)),
    }
}
