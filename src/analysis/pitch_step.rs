//! `pitch_step`: a pitch step of a wing section or a rotor blade strip (paper §3.1: Figure 11
//! and Table 3).
//!
//! The result holds the time histories and the steady lift deficiency. Two deficiencies are
//! reported because they answer different questions (MODEL.md §3):
//! - `lift_deficiency`: the secant ratio Δα_eff/Δθ between the steady states before and after
//!   the step. After a step from zero lift this is the paper's Table 3 quantity, equal to
//!   Miller's C at the resulting mean thrust.
//! - `incremental_lift_deficiency`: the slope dα_eff/dθ of a small perturbation about the final
//!   trim, from the linearised inflow; what an aeroelastic perturbation sees.

use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

use super::csv::{CsvTable, number};
use super::section_input::{Flow, RotorStrip, Section, default_density_kg_m3};
use super::{Analysis, RunControl};
use crate::aero::loewy::miller;
use crate::aero::steady::{StripRotor, incremental_lift_deficiency};
use crate::aero::transient::{PitchStepCase, TimeGridError};
use crate::aero::{AeroModel, LoadComponents};
use crate::error::AnalysisError;
use crate::validation::Validator;

fn default_samples() -> usize {
    401
}

// The bounds the validator enforces; the OpenAPI schema states the same constants
// (src/service/openapi/bounds.rs).
/// Pitch before the step and size of the step [deg].
pub const PITCH_DEG: RangeInclusive<f64> = -30.0..=30.0;
/// Longest simulated time [s].
pub const MAX_DURATION_S: f64 = 600.0;
/// Samples of the time histories.
pub const OUTPUT_SAMPLES: RangeInclusive<usize> = 2..=100_000;

/// The `pitch_step` document.
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PitchStep {
    pub section: Section,
    /// Onset speed of a wing section [m/s] (give this or `rotor_strip`).
    pub airspeed_m_s: Option<f64>,
    /// The strip's rotor (give this or `airspeed_m_s`).
    pub rotor_strip: Option<RotorStrip>,
    #[serde(default = "default_density_kg_m3")]
    pub density_kg_m3: f64,
    /// Default: `wagner_inflow` on a rotor, `wagner` on a wing.
    pub aero_model: Option<AeroModel>,
    #[serde(default)]
    pub loads: LoadComponents,
    /// Pitch before the step [deg]; default: the airfoil's zero-lift angle (a step from zero lift).
    pub initial_pitch_deg: Option<f64>,
    /// Size of the step Δθ [deg].
    pub pitch_step_deg: f64,
    /// Duration of a smooth (cosine) ramp; 0 is an ideal step [s].
    #[serde(default)]
    pub ramp_time_s: f64,
    /// Simulated time; default: long enough for both the Wagner and the inflow transient [s].
    pub duration_s: Option<f64>,
    /// Number of evenly spaced samples in the time histories.
    #[serde(default = "default_samples")]
    pub output_samples: usize,
}

/// Steady results.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct PitchStepSteady {
    /// Secant ratio Δα_eff/Δθ between the steady states before and after the step.
    pub lift_deficiency: f64,
    /// dα_eff/dθ about the final steady state (linearised inflow); null on a wing.
    pub incremental_lift_deficiency: Option<f64>,
    /// Miller's C = 1/(1 + N_b·b/(R·√(2C_T,0))) at `thrust_coefficient_mean` (hover only).
    pub miller_lift_deficiency: Option<f64>,
    /// Local (annulus) thrust coefficient C_T,0 after the step; null on a wing.
    pub thrust_coefficient_mean: Option<f64>,
    pub inflow_ratio: Option<f64>,
    pub effective_angle_of_attack_deg: f64,
    pub pitch_deg: f64,
    /// Whether the end of the time history lies within 0.1 % of the steady state.
    pub history_settled: bool,
}

/// Time histories, one array per quantity.
#[derive(Debug, Clone, Serialize, Default, utoipa::ToSchema)]
pub struct PitchStepHistory {
    pub time_s: Vec<f64>,
    pub pitch_deg: Vec<f64>,
    pub effective_angle_of_attack_deg: Vec<f64>,
    pub circulatory_lift_n_m: Vec<f64>,
    pub total_lift_n_m: Vec<f64>,
    pub moment_n: Vec<f64>,
    pub inflow_ratio: Vec<f64>,
    pub thrust_coefficient: Vec<f64>,
}

/// The result of a `pitch_step` analysis.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct PitchStepOutput {
    pub analysis: &'static str,
    pub aero_model: AeroModel,
    pub onset_speed_m_s: f64,
    pub time_step_s: f64,
    pub duration_s: f64,
    pub steady: PitchStepSteady,
    pub history: PitchStepHistory,
}

impl PitchStep {
    pub fn flow(&self) -> Flow {
        Flow {
            airspeed_m_s: self.airspeed_m_s,
            rotor: self.rotor_strip.clone(),
            density_kg_m3: self.density_kg_m3,
        }
    }

    pub fn model(&self) -> AeroModel {
        self.aero_model.unwrap_or(if self.rotor_strip.is_some() {
            AeroModel::WagnerInflow
        } else {
            AeroModel::Wagner
        })
    }

    fn strip_rotor(&self) -> Option<StripRotor> {
        self.rotor_strip.as_ref().map(|r| StripRotor {
            blade_count: r.blade_count,
            rotor_radius_m: r.rotor_radius_m,
            rotor_speed_rad_s: r.rotor_speed_rad_s,
            radius_m: r.radius_m(),
            climb_ratio: r.climb_ratio(),
        })
    }

    fn case(&self) -> PitchStepCase {
        PitchStepCase {
            semichord_m: self.section.semichord_m,
            elastic_axis_a_h: self.section.elastic_axis_a_h,
            airfoil: self.section.airfoil.clone(),
            onset_speed_m_s: self.flow().onset_speed_m_s(),
            density_kg_m3: self.density_kg_m3,
            rotor: self.strip_rotor(),
            model: self.model(),
            loads: self.loads,
            initial_pitch_rad: self
                .initial_pitch_deg
                .map(f64::to_radians)
                .unwrap_or_else(|| self.section.airfoil.zero_lift_angle_rad()),
            pitch_step_rad: self.pitch_step_deg.to_radians(),
            ramp_time_s: self.ramp_time_s,
            duration_s: self.duration_s,
            output_samples: self.output_samples,
        }
    }
}

impl Analysis for PitchStep {
    type Output = PitchStepOutput;

    fn validate(&self, v: &mut Validator) {
        let errors_before = v.error_count();
        v.at("section", |v| self.section.validate(v));
        let flow = self.flow();
        flow.validate(v);
        if let Some(m) = self.aero_model {
            flow.validate_model(v, "aero_model", m);
        }
        if let Some(p) = self.initial_pitch_deg {
            v.in_range("initial_pitch_deg", p, *PITCH_DEG.start(), *PITCH_DEG.end());
        }
        v.in_range(
            "pitch_step_deg",
            self.pitch_step_deg,
            *PITCH_DEG.start(),
            *PITCH_DEG.end(),
        );
        if self.pitch_step_deg == 0.0 {
            v.error("pitch_step_deg", "must not be zero");
        }
        v.non_negative("ramp_time_s", self.ramp_time_s);
        if let Some(d) = self.duration_s {
            v.positive("duration_s", d);
            if d.is_finite() && d > MAX_DURATION_S {
                v.error("duration_s", format!("must be at most {MAX_DURATION_S} s"));
            }
        }
        if !OUTPUT_SAMPLES.contains(&self.output_samples) {
            v.error(
                "output_samples",
                format!(
                    "must lie in [{}, {}]",
                    OUTPUT_SAMPLES.start(),
                    OUTPUT_SAMPLES.end()
                ),
            );
        }
        // The march's length is known before it runs (two steady solves): a duration that
        // needs more steps than one simulation may take is refused here, not when it runs.
        if v.error_count() == errors_before
            && let Err(e @ TimeGridError::TooManySteps { .. }) = self.case().time_grid()
        {
            v.error("duration_s", e.to_string());
        }
    }

    fn point_count(&self) -> u64 {
        1
    }

    fn run(&self, control: &RunControl) -> Result<PitchStepOutput, AnalysisError> {
        control.checkpoint()?;
        let case = self.case();
        let response = case
            .simulate_until(&|| control.is_cancelled())
            .map_err(|e| {
                if control.is_cancelled() {
                    AnalysisError::Cancelled
                } else {
                    AnalysisError::Numerical(e)
                }
            })?;
        let (initial, fin) = (&response.initial, &response.final_steady);
        let rotor = case.rotor.filter(|_| case.model.has_inflow());
        let lift_deficiency =
            (fin.effective_angle_rad - initial.effective_angle_rad) / case.pitch_step_rad;
        let last = response.samples.last().copied();
        let history_settled = last.is_some_and(|s| {
            let scale = fin.effective_angle_rad.abs().max(1e-12);
            (s.effective_angle_rad - fin.effective_angle_rad).abs() < 1e-3 * scale
        });
        let steady = PitchStepSteady {
            lift_deficiency,
            incremental_lift_deficiency: rotor.as_ref().map(|r| {
                incremental_lift_deficiency(
                    fin,
                    case.onset_speed_m_s,
                    case.semichord_m,
                    &case.airfoil,
                    case.density_kg_m3,
                    r,
                )
            }),
            miller_lift_deficiency: rotor.as_ref().filter(|r| r.climb_ratio == 0.0).map(|r| {
                miller(
                    r.blade_count,
                    case.semichord_m,
                    r.rotor_radius_m,
                    fin.thrust_coefficient,
                )
            }),
            thrust_coefficient_mean: rotor.map(|_| fin.thrust_coefficient),
            inflow_ratio: rotor.map(|_| fin.inflow_ratio),
            effective_angle_of_attack_deg: fin.effective_angle_rad.to_degrees(),
            pitch_deg: (case.initial_pitch_rad + case.pitch_step_rad).to_degrees(),
            history_settled,
        };
        let mut history = PitchStepHistory::default();
        for s in &response.samples {
            history.time_s.push(s.time_s);
            history.pitch_deg.push(s.pitch_rad.to_degrees());
            history
                .effective_angle_of_attack_deg
                .push(s.effective_angle_rad.to_degrees());
            history.circulatory_lift_n_m.push(s.circulatory_lift_n_m);
            history.total_lift_n_m.push(s.total_lift_n_m);
            history.moment_n.push(s.moment_n);
            history.inflow_ratio.push(s.inflow_ratio);
            history.thrust_coefficient.push(s.thrust_coefficient);
        }
        control.progress(1, 1);
        Ok(PitchStepOutput {
            analysis: "pitch_step",
            aero_model: case.model,
            onset_speed_m_s: case.onset_speed_m_s,
            time_step_s: response.time_step_s,
            duration_s: response.duration_s,
            steady,
            history,
        })
    }
}

impl PitchStepOutput {
    pub fn to_csv(&self) -> String {
        let h = &self.history;
        let mut t = CsvTable::with_header(&[
            "time_s",
            "pitch_deg",
            "effective_angle_of_attack_deg",
            "circulatory_lift_n_m",
            "total_lift_n_m",
            "moment_n",
            "inflow_ratio",
            "thrust_coefficient",
        ]);
        for i in 0..h.time_s.len() {
            t.push_row(
                [
                    h.time_s[i],
                    h.pitch_deg[i],
                    h.effective_angle_of_attack_deg[i],
                    h.circulatory_lift_n_m[i],
                    h.total_lift_n_m[i],
                    h.moment_n[i],
                    h.inflow_ratio[i],
                    h.thrust_coefficient[i],
                ]
                .map(|v| number(Some(v))),
            );
        }
        t.finish()
    }
}
