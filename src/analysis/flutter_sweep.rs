//! `flutter_sweep`: the product's main analysis. The linear aeroelastic system of a rotor blade
//! (or a typical section or wing) is solved at every point of a rotor-speed (or airspeed)
//! sweep for each requested aerodynamic model; modes are tracked; every root is classified and
//! onsets and offsets of every kind (flutter, divergence, aerodynamic) are refined by
//! bisection (crate::aeroelastic::sweep, crate::aeroelastic::classification).
//!
//! Each onset carries the work table of its eigenvector, which names `coupled_with`
//! (crate::aeroelastic::work), and, unless `discretisation_check` is off, its discretisation
//! check: the bracket solved again with twice the strips and with [`EXTRA_MODES`] more modes
//! (crate::aeroelastic::convergence), differences in points of nominal speed (rotor) or m/s
//! (airstream), and a warning when either exceeds [`DISCRETISATION_WARNING`] points (rotor) or
//! [`DISCRETISATION_WARNING_AIRSPEED_FRACTION`] of the onset airspeed (airstream); an onset from
//! the sweep's start is not checked (status `skipped`), and an event a variant loses is a
//! `lost` check with its reason and a warning.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use super::csv::{CsvTable, number};
use super::definitions::Rotor;
use super::section_input::SEA_LEVEL_DENSITY_KG_M3;
use super::{Analysis, RunControl};
use crate::aero::{AeroModel, LoadComponents};
use crate::aeroelastic::blade_phase::{self, BladePhase};
use crate::aeroelastic::classification::{
    CountedRoots, InstabilityKind, is_real, is_unstable, kind_of, verdict_damping_ratio,
};
use crate::aeroelastic::convergence::{Relocation, relocate};
use crate::aeroelastic::setup::{PeriodicityFrequency, RotorContext, SweepParameter, SweepProblem};
use crate::aeroelastic::sweep::{
    Crossing, CrossingKind, ModelSweep, PointResult, Solver, SweepResult, SweepSettings, run_sweep,
};
use crate::aeroelastic::tracking::LOW_CONFIDENCE;
use crate::aeroelastic::trim::{BladeProblem, Operation, PreparedBladeProblem};
use crate::error::AnalysisError;
use crate::structure::{BladeDefinition, ModeContent};
use crate::validation::Validator;

use super::design_variables::{self, DesignVariable};
use super::sweep_sensitivities::{
    ModeSensitivity, OnsetSensitivity, RunSensitivities, Variables, run_sensitivities,
};

/// Unit of the sweep range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum SweepUnit {
    /// Per cent of the rotor's nominal speed.
    PercentNominal,
    RadS,
    Rpm,
    /// Airspeed of a section or wing [m/s].
    MS,
}

/// `count` evenly spaced values from `from` to `to` in `unit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepRange {
    pub unit: SweepUnit,
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

/// Wagner++ periodicity-factor iteration (MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PeriodicitySettings {
    /// Relative change of the mode's frequency that ends the iteration.
    pub tolerance: f64,
    pub max_iterations: usize,
    /// `mode` (default): P_n at each mode's own damped frequency, iterated; `trim`: P_n at
    /// ω = 0, cos(2πn/N_b), one factor for every mode (issue 10 item 3).
    pub frequency: PeriodicityFrequency,
}

impl Default for PeriodicitySettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 25,
            frequency: PeriodicityFrequency::Mode,
        }
    }
}

fn default_threshold() -> f64 {
    0.0
}

fn default_true() -> bool {
    true
}

/// Default number of aerodynamic strips of a blade (a typical section has 1), measured on
/// the shipped rotor examples (issue 9): erato-like's Wagner onset is 111.98 / 113.33 /
/// 113.12 / 113.41 % of nominal with 20 / 30 / 40 / 80 strips (the same offsets, within
/// 0.01, under Wagner+ and Wagner++), so 20 strips leave it 1.4 points short, and the
/// convergence is not monotonic (a strip centre falling on either side of a change of
/// section); 40 strips keep every shipped rotor example's onsets within 0.3 points of the
/// 80-strip onsets, which the discretisation check confirms at every run.
pub const DEFAULT_STRIP_COUNT: usize = 40;

/// Rotor onsets that move by more than this with twice the strips or 4 more modes carry a
/// warning [points of nominal speed].
pub const DISCRETISATION_WARNING: f64 = 0.5;

/// Airstream onsets warn when they move by more than this fraction of the onset airspeed: an
/// absolute 0.5 m/s would be 23 % of HP-1's U_F = 2.17 m/s, while 0.5 % matches the rotor's
/// 0.5 points of nominal near a nominal-speed onset.
pub const DISCRETISATION_WARNING_AIRSPEED_FRACTION: f64 = 0.005;

/// Modes added by the mode-count check.
pub const EXTRA_MODES: usize = 4;

// The bounds the validator enforces; the OpenAPI schema states the same constants
// (src/service/openapi/bounds.rs).
/// Angle of attack of an airstream sweep [deg].
pub const AIRSTREAM_PITCH_DEG: RangeInclusive<f64> = -20.0..=20.0;
/// Points of a sweep.
pub const SWEEP_COUNT: RangeInclusive<usize> = 2..=2001;
/// Aerodynamic strips along the span.
pub const STRIP_COUNT: RangeInclusive<usize> = 1..=200;
/// The damping ratio below which a mode is unstable.
pub const DAMPING_THRESHOLD: RangeInclusive<f64> = -0.5..=0.5;
/// Tolerance of Wagner++'s periodicity iteration.
pub const PERIODICITY_TOLERANCE: RangeInclusive<f64> = 1e-12..=1e-2;
/// Iterations of Wagner++'s periodicity iteration.
pub const PERIODICITY_ITERATIONS: RangeInclusive<usize> = 1..=200;

/// The `flutter_sweep` document: a `rotor` (rotor-speed sweep) or a `blade` in an airstream
/// (a typical section or a clamped wing: airspeed sweep).
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FlutterSweep {
    pub rotor: Option<Rotor>,
    pub blade: Option<BladeDefinition>,
    /// Air density of an airstream sweep [kg/m³] (a rotor has its own).
    pub density_kg_m3: Option<f64>,
    /// Angle of attack of an airstream sweep at the blade's zero-twist reference [deg].
    pub pitch_deg: Option<f64>,
    pub sweep: SweepRange,
    /// Default: wagner, wagner_inflow and wagner_inflow_periodic for a rotor; wagner otherwise.
    pub aero_models: Option<Vec<AeroModel>>,
    /// Number of aerodynamic strips along the span; default [`DEFAULT_STRIP_COUNT`] (1 for a
    /// typical section).
    pub strip_count: Option<usize>,
    /// Solve every onset's bracket again with twice the strips and with 4 more modes
    /// (default on).
    #[serde(default = "default_true")]
    pub discretisation_check: bool,
    /// Flutter is where a mode's damping ratio falls below this (default 0).
    #[serde(default = "default_threshold")]
    pub damping_threshold: f64,
    #[serde(default)]
    pub loads: LoadComponents,
    #[serde(default)]
    pub periodicity: PeriodicitySettings,
    /// `"fast"` (default): one dense eigen-solve per point and distinct system (Wagner++'s
    /// system at P = 1 is Wagner+'s on the collective and Wagner's off it, solved once),
    /// Wagner++'s periodicity iteration by checked Newton on the reduced problem T(s; P);
    /// `"dense"`: every iteration re-solves the whole eigenproblem (the reference path). See
    /// [`Solver`].
    #[serde(default)]
    pub solver: Solver,
    /// Inter-blade phase indices n a rotor sweep analyses (default all, 0 … N_b−1;
    /// crate::aeroelastic::blade_phase). Not for an airstream.
    pub blade_phases: Option<Vec<u32>>,
    /// Scale factors and offsets of blade and rotor properties: the document is analysed at
    /// their values and the output gives every mode's and onset's derivatives with respect
    /// to them (crate::analysis::design_variables). Absent: no sensitivities, the output
    /// unchanged.
    #[serde(default)]
    pub design_variables: Option<Vec<DesignVariable>>,
}

/// One structural mode at one sweep point.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct ModeRecord {
    pub name: String,
    pub frequency_hz: f64,
    pub frequency_per_rev: Option<f64>,
    pub damping_ratio: f64,
    pub eigenvalue_real: f64,
    pub eigenvalue_imag: f64,
    /// Confidence of the join to the previous point, in [0, 1] (1 at the first point).
    pub tracking_confidence: f64,
    /// The join is below the confidence threshold: inspect this mode here.
    pub low_confidence: bool,
    /// Wagner++ only: the self-consistent periodicity factor and whether it converged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_factor: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_converged: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_iterations: Option<usize>,
    /// With `design_variables`: dζ and df per variable (crate::analysis::sweep_sensitivities).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivities: Option<Vec<ModeSensitivity>>,
}

/// An aerodynamic lag root (not a structural mode).
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct RootRecord {
    pub eigenvalue_real: f64,
    pub eigenvalue_imag: f64,
    /// Share of the root's participation factors in the structural states, in [0, 1].
    pub structural_participation: f64,
    /// Re s above the neutral bound (crate::aeroelastic::classification).
    pub unstable: bool,
}

/// Whether a root is a structural mode or an aerodynamic lag root.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RootKind {
    Structural,
    Aerodynamic,
}

/// The root with the lowest damping ratio ζ = -Re s/|s| at a point (ties: the larger real
/// part), among the tracked modes and the untracked roots. Tracked modes are structural; an
/// untracked root is structural only when it is a real root with the structural
/// participation of divergence, otherwise aerodynamic.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct LeastDampedRoot {
    pub eigenvalue_real: f64,
    pub eigenvalue_imag: f64,
    pub damping_ratio: f64,
    pub kind: RootKind,
    /// The tracked mode, for a structural root.
    pub mode: Option<String>,
}

/// One sweep point for one aerodynamic model.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct PointRecord {
    /// Sweep value: rotor speed [rad/s] or airspeed [m/s].
    pub value: f64,
    pub percent_nominal: Option<f64>,
    pub rotor_speed_rpm: Option<f64>,
    pub modes: Vec<ModeRecord>,
    pub aerodynamic_roots: Vec<RootRecord>,
    /// No tracked mode below the damping threshold and no root with Re s above the neutral
    /// bound.
    pub all_stable: bool,
    pub least_damped_root: Option<LeastDampedRoot>,
    /// The rotor's inter-blade phase index of this point (null off a rotor).
    pub blade_phase: Option<BladePhase>,
}

/// All points of one aerodynamic model.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct ModelResult {
    pub aero_model: AeroModel,
    pub label: &'static str,
    /// Size of the first-order system and the dense eigen-solves this model cost.
    pub system_dimension: usize,
    pub eigen_solves: usize,
    /// The fast solver's complex LU factorisations and its modes re-done densely because a
    /// check failed (both 0 under `"dense"`).
    pub lu_factorisations: usize,
    pub periodicity_fallbacks: usize,
    pub points: Vec<PointRecord>,
    /// The rotor's inter-blade phase index of these points (null off a rotor): a rotor has one
    /// result per model and index, in the order of `blade_phases`.
    pub blade_phase: Option<BladePhase>,
}

/// A mode's share in the unstable eigenvector.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct Participation {
    pub mode: String,
    pub share: f64,
}

/// The aerodynamic work per cycle of one pair of modes in the unstable eigenvector
/// (crate::aeroelastic::work): destabilising positive; `share` of the sum of the positive
/// (destabilising) pair works, 0 for a stabilising pair. The same mode twice is that mode's
/// own aerodynamic damping.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct WorkPair {
    pub modes: [String; 2],
    pub work: f64,
    pub share: f64,
}

/// Unit of a discretisation check's differences.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum CheckUnit {
    PercentNominal,
    MS,
}

/// Whether a discretisation check was done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum CheckStatus {
    /// Both variants found the onset (the values and differences are set).
    Checked,
    /// A variant lost the event or found it as another kind (`reason` says which and why);
    /// `warning` is set.
    Lost,
    /// Not attempted: the onset lies at or below the sweep's first point, so there is no
    /// bracket to solve again (`reason` says so).
    Skipped,
}

/// The onset solved again with twice the strips and with more modes (differences are
/// variant minus nominal).
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct DiscretisationCheck {
    pub status: CheckStatus,
    /// Why the check is lost or skipped.
    pub reason: Option<String>,
    pub strip_count: usize,
    pub doubled_strip_count: usize,
    /// The onset with twice the strips, in the onset's `value` unit (rad/s or m/s).
    pub doubled_strips_value: Option<f64>,
    /// In `unit`: points of nominal speed for a rotor, m/s for an airstream.
    pub strip_difference: Option<f64>,
    pub mode_count: usize,
    /// A typical section or a user's modal blade has all its modes: then this equals
    /// `mode_count`, `more_modes_value` the onset and the difference 0.
    pub more_modes_count: usize,
    pub more_modes_value: Option<f64>,
    pub mode_difference: Option<f64>,
    pub unit: CheckUnit,
    /// The difference above which the check warns, in `unit`: 0.5 points of nominal for a
    /// rotor; 0.5 % of the onset airspeed for an airstream.
    pub warning_limit: f64,
    /// Either difference exceeds `warning_limit`, or the check lost the event.
    pub warning: bool,
}

/// A refined onset (or offset: re-stabilisation) of any kind.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct OnsetRecord {
    pub aero_model: AeroModel,
    /// `flutter`, `divergence` or `aerodynamic` (crate::aeroelastic::classification).
    pub kind: InstabilityKind,
    pub mode: String,
    pub coupled_with: String,
    /// `rotor_speed` or `airspeed`.
    pub parameter: &'static str,
    /// Rotor speed [rad/s] or airspeed [m/s].
    pub value: f64,
    pub frequency_hz: f64,
    pub frequency_per_rev: Option<f64>,
    pub rotor_speed_rpm: Option<f64>,
    pub percent_nominal: Option<f64>,
    /// The damping ratio this onset crosses: the document's threshold, or 0 for a mode that
    /// grows (Re s beyond the neutral bound) under a negative threshold, which is reported
    /// whatever the threshold.
    pub damping_threshold: f64,
    /// By share of modal energy (kinetic plus strain).
    pub participation: Vec<Participation>,
    /// By mass-normalised modal amplitude |q_i|·√M_ii.
    pub participation_modal_amplitude: Vec<Participation>,
    /// The aerodynamic work per cycle by pairs of modes, largest destabilising first; the
    /// first pair is `coupled_with`.
    pub work_pairs: Vec<WorkPair>,
    /// Flap, lag and torsion shares of the eigenvector's kinetic energy (sum 1).
    pub content: ModeContent,
    /// Rotor blades: tip pitch [deg] per tip flap displacement [% R]; null for sections.
    pub tip_pitch_deg_per_tip_flap_percent_r: Option<f64>,
    /// Structural participation of the crossing root.
    pub structural_participation: f64,
    pub eigenvalue_real: f64,
    /// Width of the final bisection bracket and the bisections taken.
    pub bracket_width: f64,
    pub bisections: usize,
    /// The first sweep point is already unstable: the onset lies at or below it.
    pub from_sweep_start: bool,
    pub discretisation_check: Option<DiscretisationCheck>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_converged: Option<bool>,
    /// The mode's damping jumps across the threshold inside the final bracket instead of
    /// crossing it smoothly (its branch ends there: crate::aeroelastic::sweep::damping_jump);
    /// `value` is then where the jump was found, which depends on the refinement's path, and
    /// a warning says so.
    pub damping_jump: bool,
    /// The rotor's inter-blade phase index that has this onset (null off a rotor).
    pub blade_phase: Option<BladePhase>,
    /// With `design_variables`: d(value), d(percent_nominal) and d(frequency) per variable
    /// (crate::analysis::sweep_sensitivities).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sensitivities: Option<Vec<OnsetSensitivity>>,
    /// In `first_onsets`: the other indices with the same onset (kind, mode, value and
    /// frequency equal to 1e-12 relative: the same system, e.g. n = 1 … N_b−1 under Wagner);
    /// empty elsewhere.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub tied_blade_phases: Vec<BladePhase>,
}

/// The result of a `flutter_sweep` analysis.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct FlutterSweepOutput {
    pub analysis: &'static str,
    pub parameter: &'static str,
    pub parameter_unit: &'static str,
    pub nominal_rotor_speed_rad_s: Option<f64>,
    pub aero_models: Vec<AeroModel>,
    /// The inter-blade phase indices analysed (empty off a rotor).
    pub blade_phases: Vec<BladePhase>,
    /// Every onset of every kind, model and inter-blade phase index, in increasing parameter
    /// order: a mode's damping falls below the threshold, a real root crosses zero, an
    /// aerodynamic root goes unstable.
    pub onsets: Vec<OnsetRecord>,
    /// Each model's first onset of any kind over every inter-blade phase index (the rotor's
    /// flutter boundary is the lowest over all indices), in the order of `aero_models`
    /// (models without an onset are left out).
    pub first_onsets: Vec<OnsetRecord>,
    /// Where it rises above it again.
    pub offsets: Vec<OnsetRecord>,
    pub results: Vec<ModelResult>,
    pub warnings: Vec<String>,
    /// The solver the points were solved with.
    pub solver: Solver,
    /// The document's design variables with their defaults filled in (absent without them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_variables: Option<Vec<DesignVariable>>,
}

impl FlutterSweep {
    fn is_typical_section(&self) -> bool {
        matches!(self.blade, Some(BladeDefinition::TypicalSection(_)))
    }

    pub fn models(&self) -> Vec<AeroModel> {
        self.aero_models
            .clone()
            .unwrap_or_else(|| AeroModel::defaults(self.rotor.is_some()))
    }

    /// The inter-blade phase indices analysed: the document's, or all 0 … N_b−1 of a rotor;
    /// none off a rotor.
    pub fn blade_phases(&self) -> Vec<u32> {
        match &self.rotor {
            Some(rotor) => self
                .blade_phases
                .clone()
                .unwrap_or_else(|| blade_phase::all_phases(rotor.blade_count)),
            None => Vec::new(),
        }
    }

    /// The models newly solved at each analysed index; one entry off a rotor. Off the
    /// collective the three Wagner models are one system (crate::aeroelastic::blade_phase),
    /// and a model without inflow state (quasi-steady, Wagner) has the same system at every
    /// index, so it is solved at the first index that needs it and reused at the others.
    pub fn solved_models_per_phase(&self) -> Vec<Vec<AeroModel>> {
        let models = self.models();
        let phases = self.blade_phases();
        if phases.is_empty() {
            return vec![models];
        }
        let mut done: Vec<AeroModel> = Vec::new();
        phases
            .iter()
            .map(|&n| {
                let new: Vec<AeroModel> = blade_phase::solved_models(&models, n == 0)
                    .into_iter()
                    .filter(|m| !done.contains(m))
                    .collect();
                done.extend(new.iter().filter(|m| !m.has_inflow()));
                new
            })
            .collect()
    }

    /// Aerodynamic strips along the span (the default when the document names none).
    pub fn strip_count(&self) -> usize {
        self.strip_count.unwrap_or(if self.is_typical_section() {
            1
        } else {
            DEFAULT_STRIP_COUNT
        })
    }

    /// Sweep values in the parameter's SI unit (rad/s or m/s).
    pub fn values(&self) -> Vec<f64> {
        let r = &self.sweep;
        let nominal = self
            .rotor
            .as_ref()
            .map_or(f64::NAN, Rotor::nominal_rotor_speed);
        let to_si = |x: f64| match r.unit {
            SweepUnit::PercentNominal => x / 100.0 * nominal,
            SweepUnit::RadS | SweepUnit::MS => x,
            SweepUnit::Rpm => x * PI / 30.0,
        };
        if r.count == 1 {
            return vec![to_si(r.from)];
        }
        (0..r.count)
            .map(|i| to_si(r.from + (r.to - r.from) * i as f64 / (r.count - 1) as f64))
            .collect()
    }

    /// The blade problem the document describes, at the collective index (the phase loop of
    /// [`Analysis::run`] sets each index); tests and benches build their systems from it.
    pub fn problem(&self) -> Result<BladeProblem, AnalysisError> {
        let (blade, operation) = match (&self.rotor, &self.blade) {
            (Some(rotor), None) => (
                rotor.blade.clone(),
                Operation::Rotor {
                    blade_count: rotor.blade_count,
                    nominal_rotor_speed_rad_s: rotor.nominal_rotor_speed(),
                    collective_rad: rotor.collective_deg.to_radians(),
                    density_kg_m3: rotor.density_kg_m3,
                    climb_speed_m_s: rotor.climb_speed_m_s,
                },
            ),
            (None, Some(blade)) => (
                blade.clone(),
                Operation::Airstream {
                    density_kg_m3: self.density_kg_m3.unwrap_or(SEA_LEVEL_DENSITY_KG_M3),
                    pitch_rad: self.pitch_deg.unwrap_or(0.0).to_radians(),
                },
            ),
            _ => {
                return Err(AnalysisError::numerical(
                    "give exactly one of rotor and blade",
                ));
            }
        };
        Ok(BladeProblem {
            blade,
            operation,
            strip_count: self.strip_count(),
            loads: self.loads,
            blade_phase: 0,
            periodicity_frequency: self.periodicity.frequency,
        })
    }
}

impl Analysis for FlutterSweep {
    type Output = FlutterSweepOutput;

    fn validate(&self, v: &mut Validator) {
        match (&self.rotor, &self.blade) {
            (Some(rotor), None) => {
                v.at("rotor", |v| rotor.validate(v));
                if self.density_kg_m3.is_some() {
                    v.error("density_kg_m3", "a rotor carries its own density_kg_m3");
                }
                if self.pitch_deg.is_some() {
                    v.error("pitch_deg", "a rotor's pitch is its collective_deg");
                }
            }
            (None, Some(blade)) => {
                v.at("blade", |v| blade.validate(v));
                if let Some(d) = self.density_kg_m3 {
                    v.positive("density_kg_m3", d);
                }
                if let Some(p) = self.pitch_deg {
                    v.in_range(
                        "pitch_deg",
                        p,
                        *AIRSTREAM_PITCH_DEG.start(),
                        *AIRSTREAM_PITCH_DEG.end(),
                    );
                }
            }
            (Some(_), Some(_)) => v.error(
                "blade",
                "give either rotor (rotor-speed sweep) or blade (airspeed sweep), not both",
            ),
            (None, None) => v.error(
                "rotor",
                "give rotor (rotor-speed sweep) or blade (airspeed sweep)",
            ),
        }
        let is_rotor = self.rotor.is_some();
        v.at("sweep", |v| {
            let r = &self.sweep;
            let rotor_unit = !matches!(r.unit, SweepUnit::MS);
            if is_rotor != rotor_unit {
                v.error(
                    "unit",
                    if is_rotor {
                        "a rotor sweeps rotor speed: percent_nominal, rad_s or rpm"
                    } else {
                        "an airstream sweep is in m_s"
                    },
                );
            }
            v.positive("from", r.from);
            v.positive("to", r.to);
            if r.from.is_finite() && r.to.is_finite() && r.to <= r.from && r.count > 1 {
                v.error("to", "must be greater than from");
            }
            if !SWEEP_COUNT.contains(&r.count) {
                v.error(
                    "count",
                    format!(
                        "must lie in [{}, {}]",
                        SWEEP_COUNT.start(),
                        SWEEP_COUNT.end()
                    ),
                );
            }
        });
        if let Some(models) = &self.aero_models {
            v.at("aero_models", |v| {
                if models.is_empty() {
                    v.error("", "needs at least one model");
                }
                for (i, m) in models.iter().enumerate() {
                    if m.has_inflow() && !is_rotor {
                        v.error(
                            &i.to_string(),
                            format!(
                                "'{}' needs a rotor: an airstream has no rotor inflow",
                                m.name()
                            ),
                        );
                    }
                    if models[..i].contains(m) {
                        v.error(&i.to_string(), "is listed twice");
                    }
                }
            });
        }
        if let Some(n) = self.strip_count
            && !STRIP_COUNT.contains(&n)
        {
            v.error(
                "strip_count",
                format!(
                    "must lie in [{}, {}]",
                    STRIP_COUNT.start(),
                    STRIP_COUNT.end()
                ),
            );
        }
        if let Some(phases) = &self.blade_phases {
            v.at("blade_phases", |v| match &self.rotor {
                None => v.error(
                    "",
                    "an airstream has no inter-blade phase: give it for a rotor",
                ),
                Some(rotor) => {
                    if phases.is_empty() {
                        v.error("", "needs at least one index");
                    }
                    for (i, &n) in phases.iter().enumerate() {
                        if n >= rotor.blade_count {
                            v.error(
                                &i.to_string(),
                                format!(
                                    "index {n} is not one of 0 … N_b−1 = {}",
                                    rotor.blade_count.saturating_sub(1)
                                ),
                            );
                        }
                        if phases[..i].contains(&n) {
                            v.error(&i.to_string(), "is listed twice");
                        }
                    }
                }
            });
        }
        v.in_range(
            "damping_threshold",
            self.damping_threshold,
            *DAMPING_THRESHOLD.start(),
            *DAMPING_THRESHOLD.end(),
        );
        if let Some(variables) = &self.design_variables {
            design_variables::validate(self, variables, v);
        }
        v.at("periodicity", |v| {
            v.in_range(
                "tolerance",
                self.periodicity.tolerance,
                *PERIODICITY_TOLERANCE.start(),
                *PERIODICITY_TOLERANCE.end(),
            );
            if !PERIODICITY_ITERATIONS.contains(&self.periodicity.max_iterations) {
                v.error(
                    "max_iterations",
                    format!(
                        "must lie in [{}, {}]",
                        PERIODICITY_ITERATIONS.start(),
                        PERIODICITY_ITERATIONS.end()
                    ),
                );
            }
        });
    }

    fn point_count(&self) -> u64 {
        let solved: usize = self.solved_models_per_phase().iter().map(Vec::len).sum();
        self.sweep.count.saturating_mul(solved) as u64
    }

    fn run(&self, control: &RunControl) -> Result<FlutterSweepOutput, AnalysisError> {
        match &self.design_variables {
            None => self.run_with(control, None),
            Some(variables) => {
                let vars = Variables::new(self, variables);
                let mut out = vars.applied()?.run_with(control, Some(&vars))?;
                let blade = self
                    .rotor
                    .as_ref()
                    .map(|r| &r.blade)
                    .or(self.blade.as_ref());
                out.design_variables =
                    Some(variables.iter().map(|dv| dv.with_defaults(blade)).collect());
                Ok(out)
            }
        }
    }
}

impl FlutterSweep {
    /// The sweep of this (plain) document, with the sensitivities of `variables` when given.
    fn run_with(
        &self,
        control: &RunControl,
        variables: Option<&Variables>,
    ) -> Result<FlutterSweepOutput, AnalysisError> {
        let problem = self.problem()?;
        let values = self.values();
        let range = values.last().copied().unwrap_or(0.0) - values.first().copied().unwrap_or(0.0);
        let settings = SweepSettings {
            values,
            models: self.models(),
            damping_threshold: self.damping_threshold,
            refine_tolerance: 1e-4 * range.abs(),
            periodicity_tolerance: self.periodicity.tolerance,
            max_periodicity_iterations: self.periodicity.max_iterations,
            identification_steps: 8,
            solver: self.solver,
        };
        let models = settings.models.clone();
        let phases = self.blade_phases();
        let solved_per_phase = self.solved_models_per_phase();
        let total =
            (settings.values.len() * solved_per_phase.iter().map(Vec::len).sum::<usize>()) as u64;
        let step = match settings.values.as_slice() {
            [a, b, ..] => b - a,
            _ => range.abs(),
        };
        let mut warnings = Vec::new();
        let mut runs = Vec::with_capacity(solved_per_phase.len());
        let mut done = 0;
        // The index-independent models' sweeps (no inflow state), kept for reuse.
        let mut reusable: Vec<ModelPiece> = Vec::new();
        // Prepared once for every index (the structure and trim do not depend on it); the fast
        // solver shares each point's dense solutions between identical systems, the dense
        // solver (the reference) solves every one.
        let prepared = problem.prepared()?;
        let prepared = match settings.solver {
            Solver::Fast => prepared.with_shared_solutions(Default::default()),
            Solver::Dense => prepared,
        };
        let mut variants = CheckVariants::new(&problem, settings.solver);
        for (k, solved) in solved_per_phase.into_iter().enumerate() {
            let phase = phases.get(k).copied();
            let problem = BladeProblem {
                blade_phase: phase.unwrap_or(0),
                ..problem.clone()
            };
            let settings = SweepSettings {
                models: solved.clone(),
                ..settings.clone()
            };
            let mut pieces: Vec<ModelPiece> = Vec::new();
            if !solved.is_empty() {
                let offset = done;
                let progress = move |d: u64, _: u64| control.progress(offset + d, total);
                let sub = control.with_progress(&progress);
                let result = run_sweep(&prepared.at_phase(problem.blade_phase), &settings, &sub)?;
                done += (settings.values.len() * solved.len()) as u64;
                let mut checks = Vec::with_capacity(result.crossings.len());
                for c in &result.crossings {
                    checks.push(
                        if self.discretisation_check && c.kind == CrossingKind::Onset {
                            discretisation_check(
                                &problem,
                                &mut variants,
                                &settings,
                                c,
                                step,
                                result.parameter,
                                control,
                                &mut warnings,
                            )?
                        } else {
                            None
                        },
                    );
                }
                // The sensitivities of the models solved here; a reused or copied model
                // carries its source's (the same system).
                let sensitivities = match variables {
                    Some(vars) => Some(run_sensitivities(
                        vars,
                        &problem,
                        &result,
                        control,
                        &mut warnings,
                    )?),
                    None => None,
                };
                for (s, sweep) in result.models.into_iter().enumerate() {
                    let crossings = result
                        .crossings
                        .iter()
                        .zip(&checks)
                        .enumerate()
                        .filter(|(_, (c, _))| c.model == sweep.model)
                        .map(|(i, (c, check))| {
                            let onset = sensitivities
                                .as_ref()
                                .and_then(|r| r.crossings.get(i).cloned());
                            (c.clone(), (check.clone(), onset))
                        })
                        .collect();
                    let modes = sensitivities.as_ref().and_then(|r| r.modes.get(s).cloned());
                    pieces.push((sweep, crossings, modes));
                }
            }
            let representatives = match phase {
                Some(n) => blade_phase::solved_models(&models, n == 0),
                None => models.clone(),
            };
            let mut model_sweeps = Vec::with_capacity(representatives.len());
            let mut model_sensitivities = Vec::with_capacity(representatives.len());
            let mut crossings: Vec<(Crossing, CrossingItem)> = Vec::new();
            for m in representatives {
                let piece = pieces
                    .iter()
                    .find(|(s, _, _)| s.model == m)
                    .or_else(|| reusable.iter().find(|(s, _, _)| s.model == m))
                    .cloned()
                    .ok_or_else(|| {
                        AnalysisError::numerical(format!("no sweep of {} was run", m.name()))
                    })?;
                if !m.has_inflow() && !reusable.iter().any(|(s, _, _)| s.model == m) {
                    // Counted once: a reused copy cost no eigen-solves.
                    let mut kept = piece.clone();
                    kept.0.solves = crate::aeroelastic::tracking::SolveCounts::default();
                    reusable.push(kept);
                }
                model_sensitivities.push((piece.0.model, piece.2));
                model_sweeps.push(piece.0);
                crossings.extend(piece.1);
            }
            crossings.sort_by(|x, y| x.0.value.total_cmp(&y.0.value));
            let (crossings, items): (Vec<Crossing>, Vec<CrossingItem>) =
                crossings.into_iter().unzip();
            let result = SweepResult {
                parameter: problem.parameter(),
                models: model_sweeps,
                crossings,
            };
            // The index as the sweep saw it (each point has its own rotor speed).
            let rotor = self.rotor.as_ref().map(|r| RotorContext {
                blade_count: r.blade_count,
                rotor_speed_rad_s: r.nominal_rotor_speed(),
                blade_phase: problem.blade_phase,
                periodicity_frequency: problem.periodicity_frequency,
            });
            let (result, items, phase) = match (phase, rotor) {
                (Some(n), Some(rotor)) => {
                    let (r, c) = blade_phase::expand(result, items, &models, rotor);
                    (r, c, Some(BladePhase::new(n, rotor.blade_count)))
                }
                _ => (result, items, None),
            };
            let drives_inflow = rotor.is_none_or(|r| r.drives_uniform_inflow());
            let (checks, onsets): (Vec<_>, Vec<_>) = items.into_iter().unzip();
            let sensitivities = variables.map(|_| RunSensitivities {
                // Each reported model has its representative's points (blade_phase::expand).
                modes: result
                    .models
                    .iter()
                    .map(|m| {
                        let source = blade_phase::representative(m.model, drives_inflow);
                        model_sensitivities
                            .iter()
                            .find(|(s, _)| *s == source)
                            .and_then(|(_, modes)| modes.clone())
                            .unwrap_or_default()
                    })
                    .collect(),
                crossings: onsets.into_iter().map(Option::unwrap_or_default).collect(),
            });
            runs.push(PhaseRun {
                phase,
                result,
                checks,
                sensitivities,
            });
        }
        output(&runs, self.damping_threshold, warnings, self.solver)
    }
}

/// What travels with a crossing: its discretisation check and its sensitivities.
type CrossingItem = (Option<DiscretisationCheck>, Option<Vec<OnsetSensitivity>>);

/// Per point and mode, one entry per design variable.
type ModeSensitivities = Vec<Vec<Vec<ModeSensitivity>>>;

/// One model's sweep with its crossings (their checks and sensitivities) and its modes'
/// sensitivities.
type ModelPiece = (
    ModelSweep,
    Vec<(Crossing, CrossingItem)>,
    Option<ModeSensitivities>,
);

/// One inter-blade phase index's sweep (or the whole airstream sweep) with its checks.
struct PhaseRun {
    phase: Option<BladePhase>,
    result: SweepResult,
    checks: Vec<Option<DiscretisationCheck>>,
    /// With design variables, per model, point and mode, and per crossing.
    sensitivities: Option<RunSensitivities>,
}

/// The blade of `problem` with `extra` more modes, where the definition has a mode count.
fn with_more_modes(problem: &BladeProblem, extra: usize) -> Option<BladeProblem> {
    match &problem.blade {
        BladeDefinition::Distributed(d) => {
            let mut d = d.clone();
            d.mode_count += extra;
            Some(BladeProblem {
                blade: BladeDefinition::Distributed(d),
                ..problem.clone()
            })
        }
        BladeDefinition::Modal(_) | BladeDefinition::TypicalSection(_) => None,
    }
}

/// Crossing `c` found again with twice the strips and with [`EXTRA_MODES`] more modes
/// (crate::aeroelastic::convergence). An onset from the sweep's start is skipped (no bracket);
/// a variant that fails to build or loses the event gives a `lost` check with its reason and a
/// warning.
/// The discretisation check's two variants of the blade (twice the strips; more modes),
/// prepared on first use and shared by every onset's check, at every inter-blade phase index
/// (crate::aeroelastic::trim::PreparedBladeProblem::at_phase), as the nominal sweep's problem
/// is.
struct CheckVariants<'a> {
    problem: &'a BladeProblem,
    solver: Solver,
    doubled: Option<PreparedBladeProblem>,
    /// `Some(None)`: the blade has no mode count to raise.
    more: Option<Option<PreparedBladeProblem>>,
}

impl<'a> CheckVariants<'a> {
    fn new(problem: &'a BladeProblem, solver: Solver) -> Self {
        Self {
            problem,
            solver,
            doubled: None,
            more: None,
        }
    }

    fn prepare(&self, variant: &BladeProblem) -> Result<PreparedBladeProblem, AnalysisError> {
        let prepared = variant.prepared()?;
        Ok(match self.solver {
            Solver::Fast => prepared.with_shared_solutions(Default::default()),
            Solver::Dense => prepared,
        })
    }

    /// Twice the strips, at `blade_phase`.
    fn doubled(&mut self, blade_phase: u32) -> Result<PreparedBladeProblem, AnalysisError> {
        let prepared = match self.doubled.take() {
            Some(prepared) => prepared,
            None => self.prepare(&BladeProblem {
                strip_count: self.problem.strip_count * 2,
                ..self.problem.clone()
            })?,
        };
        let at_phase = prepared.at_phase(blade_phase);
        self.doubled = Some(prepared);
        Ok(at_phase)
    }

    /// [`EXTRA_MODES`] more modes at `blade_phase`, if the blade has a mode count.
    fn more_modes(
        &mut self,
        blade_phase: u32,
    ) -> Result<Option<PreparedBladeProblem>, AnalysisError> {
        if self.more.is_none() {
            let more = match with_more_modes(self.problem, EXTRA_MODES) {
                Some(more) => Some(self.prepare(&more)?),
                None => None,
            };
            self.more = Some(more);
        }
        let prepared = self.more.as_ref().and_then(Option::as_ref);
        Ok(prepared.map(|p| p.at_phase(blade_phase)))
    }
}

#[allow(clippy::too_many_arguments)]
fn discretisation_check(
    problem: &BladeProblem,
    variants: &mut CheckVariants,
    settings: &SweepSettings,
    c: &Crossing,
    step: f64,
    parameter: SweepParameter,
    control: &RunControl,
    warnings: &mut Vec<String>,
) -> Result<Option<DiscretisationCheck>, AnalysisError> {
    let (unit, difference, warning_limit) = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => (
            CheckUnit::PercentNominal,
            100.0 / nominal_rad_s,
            DISCRETISATION_WARNING,
        ),
        SweepParameter::Airspeed => (
            CheckUnit::MS,
            1.0,
            DISCRETISATION_WARNING_AIRSPEED_FRACTION * c.value.abs(),
        ),
    };
    let unit_name = match unit {
        CheckUnit::PercentNominal => "points of nominal",
        CheckUnit::MS => "m/s",
    };
    let at = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => {
            format!("{:.3} % of nominal", 100.0 * c.value / nominal_rad_s)
        }
        SweepParameter::Airspeed => format!("{:.4} m/s", c.value),
    };
    // The index is named where the model's result is the index's own: Wagner's (and the
    // quasi-steady) system is the same at every index, and its check stands for all of them.
    let index_dependent = c.model.has_inflow() || c.model.has_periodicity();
    let phase = match &problem.operation {
        Operation::Rotor { blade_count, .. } if index_dependent => {
            let phase = BladePhase::new(problem.blade_phase, *blade_count);
            format!(" (blade phase {}, {})", phase.index, phase.name)
        }
        _ => String::new(),
    };
    let what = format!(
        "{}{phase}: {} onset of {} at {at}",
        c.model.name(),
        c.instability.name(),
        c.mode
    );
    let mode_count = c.before_modes.len();
    let more_modes_count = mode_count
        + if with_more_modes(problem, EXTRA_MODES).is_some() {
            EXTRA_MODES
        } else {
            0
        };
    let mut check = DiscretisationCheck {
        status: CheckStatus::Checked,
        reason: None,
        strip_count: problem.strip_count,
        doubled_strip_count: 2 * problem.strip_count,
        doubled_strips_value: None,
        strip_difference: None,
        mode_count,
        more_modes_count,
        more_modes_value: None,
        mode_difference: None,
        unit,
        warning_limit,
        warning: false,
    };
    if c.from_sweep_start {
        // The event lies at or below the first point: there is no bracket whose event the
        // variant could be asked for (a tracked mode's search would find its re-stabilisation,
        // a count's an onset below the start).
        check.status = CheckStatus::Skipped;
        check.reason = Some(
            "the onset lies at or below the sweep's first point: no bracket to solve again".into(),
        );
        return Ok(Some(check));
    }
    let attempt = |variant: &PreparedBladeProblem,
                   label: &str|
     -> Result<Result<f64, String>, AnalysisError> {
        match relocate(variant, settings, c, step, control) {
            Ok(Relocation::Found(v)) => Ok(Ok(v)),
            Ok(Relocation::Lost(why)) => Ok(Err(format!("with {label}: {why}"))),
            Err(AnalysisError::Cancelled) => Err(AnalysisError::Cancelled),
            Err(e) => Ok(Err(format!("{label} failed ({e})"))),
        }
    };
    let lost = |check: &mut DiscretisationCheck, warnings: &mut Vec<String>, why: String| {
        warnings.push(format!("{what}: discretisation check lost the event {why}"));
        check.status = CheckStatus::Lost;
        check.reason = Some(why);
        check.warning = true;
    };
    let phase = problem.blade_phase;
    match attempt(&variants.doubled(phase)?, "twice the strips")? {
        Ok(v) => {
            check.doubled_strips_value = Some(v);
            check.strip_difference = Some((v - c.value) * difference);
        }
        Err(why) => {
            lost(&mut check, warnings, why);
            return Ok(Some(check));
        }
    }
    match variants.more_modes(phase)? {
        Some(more) => match attempt(&more, &format!("{EXTRA_MODES} more modes"))? {
            Ok(v) => {
                check.more_modes_value = Some(v);
                check.mode_difference = Some((v - c.value) * difference);
            }
            Err(why) => {
                lost(&mut check, warnings, why);
                return Ok(Some(check));
            }
        },
        None => {
            check.more_modes_value = Some(c.value);
            check.mode_difference = Some(0.0);
        }
    }
    let strip_difference = check.strip_difference.unwrap_or(0.0);
    let mode_difference = check.mode_difference.unwrap_or(0.0);
    check.warning = strip_difference.abs() > warning_limit || mode_difference.abs() > warning_limit;
    if check.warning {
        warnings.push(format!(
            "{what}: not converged in the discretisation, twice the strips move it by \
             {strip_difference:+.2} and {EXTRA_MODES} more modes by {mode_difference:+.2} \
             {unit_name} (limit {warning_limit:.3})"
        ));
    }
    Ok(Some(check))
}

/// The counted group of an untracked root.
fn which_of(real: bool) -> CountedRoots {
    if real {
        CountedRoots::Real
    } else {
        CountedRoots::UntrackedOscillatory
    }
}

/// Whether a point is stable throughout, and its least-damped root. The neutral bound is read
/// as the sweep reads it (crate::aeroelastic::classification): a root with |Re s| ≤ σ_0 has
/// ζ = 0 (for the threshold test and the ranking alike), a real root (tracked or not) is
/// unstable only when Re s > σ_0, never by its damping ratio, and any root beyond the bound is
/// unstable whatever the threshold.
fn verdict(p: &PointResult, damping_threshold: f64) -> (bool, Option<LeastDampedRoot>) {
    let bound = p.neutral_bound;
    let mut stable = true;
    let mut least: Option<LeastDampedRoot> = None;
    let mut consider = |candidate: LeastDampedRoot| {
        let better = least.as_ref().is_none_or(|l| {
            candidate.damping_ratio < l.damping_ratio
                || (candidate.damping_ratio == l.damping_ratio
                    && candidate.eigenvalue_real > l.eigenvalue_real)
        });
        if better {
            least = Some(candidate);
        }
    };
    for m in &p.modes {
        let zeta = verdict_damping_ratio(m.eigenvalue, bound);
        let real = is_real(m.eigenvalue, bound);
        if (!real && zeta - damping_threshold < -1e-9) || is_unstable(m.eigenvalue, bound) {
            stable = false;
        }
        consider(LeastDampedRoot {
            eigenvalue_real: m.eigenvalue.re,
            eigenvalue_imag: m.eigenvalue.im,
            damping_ratio: zeta,
            kind: RootKind::Structural,
            mode: Some(m.name.clone()),
        });
    }
    for r in &p.roots {
        // Real roots count whether tracked or not (for Wagner++ the tracked oscillatory
        // roots of this P = 1 system are not the modes' own: those are in `modes`).
        let real = is_real(r.value, bound);
        if !real && r.tracked {
            continue;
        }
        if is_unstable(r.value, bound) {
            stable = false;
        }
        if !r.tracked {
            consider(LeastDampedRoot {
                eigenvalue_real: r.value.re,
                eigenvalue_imag: r.value.im,
                damping_ratio: verdict_damping_ratio(r.value, bound),
                // An untracked root is structural by its structural participation, real
                // (divergence) or oscillatory (flutter): crate::aeroelastic::classification.
                kind: if kind_of(r, which_of(real)) != InstabilityKind::Aerodynamic {
                    RootKind::Structural
                } else {
                    RootKind::Aerodynamic
                },
                mode: None,
            });
        }
    }
    (stable, least)
}

fn output(
    runs: &[PhaseRun],
    damping_threshold: f64,
    mut warnings: Vec<String>,
    solver: Solver,
) -> Result<FlutterSweepOutput, AnalysisError> {
    let Some(first_run) = runs.first() else {
        return Err(AnalysisError::numerical("the sweep ran no index"));
    };
    let parameter = first_run.result.parameter;
    let nominal = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => Some(nominal_rad_s),
        SweepParameter::Airspeed => None,
    };
    let rpm = |w: f64| w * 30.0 / PI;
    let percent = |w: f64| nominal.map(|n| 100.0 * w / n);
    // A sweep value in a warning, with its unit (and per cent of nominal on a rotor).
    let stated = |v: f64| match percent(v) {
        Some(p) => format!("{v:.4} rad/s ({p:.2} % of nominal)"),
        None => format!("{v:.4} m/s"),
    };
    // Warnings name the index a model's points belong to.
    let label = |model: AeroModel, phase: &Option<BladePhase>| match phase {
        Some(ph) => format!("{} (blade phase {}, {})", model.name(), ph.index, ph.name),
        None => model.name().to_string(),
    };
    let results: Vec<ModelResult> = runs
        .iter()
        .flat_map(|run| {
            run.result
                .models
                .iter()
                .enumerate()
                .map(move |(s, sweep)| (run, s, sweep))
        })
        .map(|(run, s, sweep)| {
            let mut low = 0;
            let mut unconverged = 0;
            let points = sweep
                .points
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let (all_stable, least_damped_root) = verdict(p, damping_threshold);
                    PointRecord {
                    value: p.value,
                    percent_nominal: percent(p.value).filter(|_| p.rotor_speed_rad_s.is_some()),
                    rotor_speed_rpm: p.rotor_speed_rad_s.map(rpm),
                    modes: p
                        .modes
                        .iter()
                        .enumerate()
                        .map(|(j, m)| {
                            let low_confidence = m.confidence < LOW_CONFIDENCE;
                            low += usize::from(low_confidence);
                            unconverged += usize::from(m.periodicity.is_some_and(|it| !it.converged));
                            ModeRecord {
                                name: m.name.clone(),
                                frequency_hz: m.frequency_rad_s() / (2.0 * PI),
                                frequency_per_rev: p.rotor_speed_rad_s.map(|w| m.frequency_rad_s() / w),
                                damping_ratio: m.damping_ratio(),
                                eigenvalue_real: m.eigenvalue.re,
                                eigenvalue_imag: m.eigenvalue.im,
                                tracking_confidence: m.confidence,
                                low_confidence,
                                periodicity_factor: m.periodicity.map(|it| it.factor),
                                periodicity_converged: m.periodicity.map(|it| it.converged),
                                periodicity_iterations: m.periodicity.map(|it| it.iterations),
                                sensitivities: run.sensitivities.as_ref().and_then(|r| {
                                    r.modes.get(s)?.get(i)?.get(j).cloned()
                                }),
                            }
                        })
                        .collect(),
                    aerodynamic_roots: p
                        .aero_roots()
                        .map(|r| RootRecord {
                            eigenvalue_real: r.value.re,
                            eigenvalue_imag: r.value.im,
                            structural_participation: r.structural_participation,
                            unstable: is_unstable(r.value, p.neutral_bound),
                        })
                        .collect(),
                    all_stable,
                    least_damped_root,
                    blade_phase: run.phase.clone(),
                }})
                .collect();
            if low > 0 {
                warnings.push(format!(
                    "{}: {low} mode joins below tracking confidence {LOW_CONFIDENCE} (flagged low_confidence)",
                    label(sweep.model, &run.phase)
                ));
            }
            if unconverged > 0 {
                warnings.push(format!(
                    "{}: the periodicity factor did not converge for {unconverged} mode-points",
                    label(sweep.model, &run.phase)
                ));
            }
            ModelResult {
                aero_model: sweep.model,
                label: sweep.model.paper_label(),
                system_dimension: sweep.system_dimension,
                eigen_solves: sweep.solves.dense,
                lu_factorisations: sweep.solves.lu,
                periodicity_fallbacks: sweep.solves.fallbacks,
                points,
                blade_phase: run.phase.clone(),
            }
        })
        .collect();
    let shares = |v: &[(String, f64)]| {
        v.iter()
            .map(|(mode, share)| Participation {
                mode: mode.clone(),
                share: *share,
            })
            .collect::<Vec<_>>()
    };
    let record = |c: &Crossing,
                  check: &Option<DiscretisationCheck>,
                  phase: &Option<BladePhase>,
                  sensitivities: &Option<Vec<OnsetSensitivity>>| {
        OnsetRecord {
            aero_model: c.model,
            kind: c.instability,
            mode: c.mode.clone(),
            coupled_with: c.coupled_with.clone(),
            parameter: parameter.name(),
            value: c.value,
            frequency_hz: c.eigenvalue.im / (2.0 * PI),
            frequency_per_rev: c.rotor_speed_rad_s.map(|w| c.eigenvalue.im / w),
            rotor_speed_rpm: c.rotor_speed_rad_s.map(rpm),
            percent_nominal: c.rotor_speed_rad_s.and_then(percent),
            damping_threshold: c.damping_threshold,
            participation: shares(&c.participation),
            participation_modal_amplitude: shares(&c.amplitude_participation),
            work_pairs: c
                .work_pairs
                .iter()
                .map(|w| WorkPair {
                    modes: [w.modes.0.clone(), w.modes.1.clone()],
                    work: w.work,
                    share: w.share,
                })
                .collect(),
            content: c.content,
            tip_pitch_deg_per_tip_flap_percent_r: c.tip_pitch_deg_per_tip_flap_percent_r,
            structural_participation: c.structural_participation,
            eigenvalue_real: c.eigenvalue.re,
            bracket_width: c.bracket_width,
            bisections: c.bisections,
            from_sweep_start: c.from_sweep_start,
            discretisation_check: check.clone(),
            periodicity_converged: c.periodicity_converged,
            damping_jump: c.damping_jump,
            blade_phase: phase.clone(),
            sensitivities: sensitivities.clone(),
            tied_blade_phases: Vec::new(),
        }
    };
    // Every crossing of every index with its check, in increasing parameter order (a stable
    // sort: at equal values the indices keep their order).
    type Row<'r> = (
        &'r Crossing,
        &'r Option<DiscretisationCheck>,
        &'r Option<BladePhase>,
        Option<Vec<OnsetSensitivity>>,
    );
    let mut all: Vec<Row> = runs
        .iter()
        .flat_map(|run| {
            run.result
                .crossings
                .iter()
                .zip(&run.checks)
                .enumerate()
                .map(move |(k, (c, check))| {
                    let sens = run
                        .sensitivities
                        .as_ref()
                        .and_then(|r| r.crossings.get(k).cloned());
                    (c, check, &run.phase, sens)
                })
        })
        .collect();
    all.sort_by(|x, y| x.0.value.total_cmp(&y.0.value));
    for (c, _, phase, _) in all.iter().filter(|(c, _, _, _)| c.from_sweep_start) {
        warnings.push(format!(
            "{}: {} is already unstable ({}) at the first sweep point {}; the onset lies at or below it",
            label(c.model, phase),
            c.mode,
            c.instability.name(),
            stated(c.value)
        ));
    }
    for (c, _, phase, _) in all.iter().filter(|(c, _, _, _)| c.damping_jump) {
        let wake = c.model.has_periodicity() && phase.as_ref().is_some_and(|p| p.index != 0);
        warnings.push(format!(
            "{}: {}'s damping ratio jumps across {} between {} and {} (to {:.4} at {:.3} Hz) \
             instead of crossing it smoothly: the mode's branch ends there{}, so this {} is \
             where the jump was found, not a converged crossing (flagged damping_jump)",
            label(c.model, phase),
            c.mode,
            c.damping_threshold,
            stated(c.before_value),
            stated(c.after_value),
            -c.eigenvalue.re / c.eigenvalue.norm(),
            c.eigenvalue.im / (2.0 * PI),
            if wake {
                " (the returning wake's iteration, as near Loewy's wake resonance)"
            } else {
                ""
            },
            match c.kind {
                CrossingKind::Onset => "onset",
                CrossingKind::Offset => "offset",
            }
        ));
    }
    let onsets: Vec<OnsetRecord> = all
        .iter()
        .filter(|(c, _, _, _)| c.kind == CrossingKind::Onset)
        .map(|(c, check, phase, sens)| record(c, check, phase, sens))
        .collect();
    let aero_models: Vec<AeroModel> = first_run.result.models.iter().map(|m| m.model).collect();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let first_onsets = aero_models
        .iter()
        .filter_map(|m| {
            let mut first = onsets.iter().find(|o| o.aero_model == *m).cloned()?;
            first.tied_blade_phases = onsets
                .iter()
                .filter(|o| {
                    o.aero_model == *m
                        && o.blade_phase != first.blade_phase
                        && o.kind == first.kind
                        && o.mode == first.mode
                        && same(o.value, first.value)
                        && same(o.frequency_hz, first.frequency_hz)
                })
                .filter_map(|o| o.blade_phase.clone())
                .collect();
            Some(first)
        })
        .collect();
    for model in &results {
        let stability: Vec<(f64, bool)> = model
            .points
            .iter()
            .map(|p| (p.value, p.all_stable))
            .collect();
        let starts: Vec<f64> = all
            .iter()
            .filter(|(c, _, phase, _)| {
                c.kind == CrossingKind::Onset
                    && c.model == model.aero_model
                    && **phase == model.blade_phase
            })
            .map(|(c, _, _, _)| c.before_value.min(c.value))
            .collect();
        if let Some(value) = first_unexplained(&stability, &starts) {
            warnings.push(format!(
                "{}: the point at {value} has a root beyond the stability bound that no onset at \
                 or below it explains; the sweep may have missed its crossing (see its \
                 least_damped_root)",
                label(model.aero_model, &model.blade_phase)
            ));
        }
    }
    Ok(FlutterSweepOutput {
        analysis: "flutter_sweep",
        parameter: parameter.name(),
        parameter_unit: match parameter {
            SweepParameter::RotorSpeed { .. } => "rad/s",
            SweepParameter::Airspeed => "m/s",
        },
        nominal_rotor_speed_rad_s: nominal,
        aero_models,
        blade_phases: runs.iter().filter_map(|r| r.phase.clone()).collect(),
        onsets,
        first_onsets,
        offsets: all
            .iter()
            .filter(|(c, _, _, _)| c.kind == CrossingKind::Offset)
            .map(|(c, check, phase, sens)| record(c, check, phase, sens))
            .collect(),
        results,
        warnings,
        solver,
        design_variables: None,
    })
}

/// The safety net under the crossing search: the first point, of `(value, all_stable)` points,
/// that is not stable throughout although no onset starts at or below it (`onset_starts`, the
/// stable ends of the onsets' brackets).
fn first_unexplained(points: &[(f64, bool)], onset_starts: &[f64]) -> Option<f64> {
    points
        .iter()
        .find(|(value, stable)| !stable && !onset_starts.iter().any(|s| s <= value))
        .map(|(value, _)| *value)
}

/// The CSV header of the output contract (issue 4).
pub const CSV_HEADER: [&str; 11] = [
    "aero_model",
    "parameter",
    "value",
    "percent_nominal",
    "mode",
    "frequency_hz",
    "frequency_per_rev",
    "damping_ratio",
    "eigenvalue_real",
    "eigenvalue_imag",
    "tracking_confidence",
];

impl FlutterSweepOutput {
    /// The results a picture draws, one per model: a rotor's model at the inter-blade phase
    /// index that goes unstable first (the model's first onset over every index; the first
    /// index analysed, the collective by default, when it has none).
    pub fn plotted_results(&self) -> Vec<&ModelResult> {
        self.aero_models
            .iter()
            .filter_map(|&model| {
                let first = self.first_onsets.iter().find(|o| o.aero_model == model);
                let of_model = || self.results.iter().filter(move |r| r.aero_model == model);
                first
                    .and_then(|o| of_model().find(|r| r.blade_phase == o.blade_phase))
                    .or_else(|| of_model().next())
            })
            .collect()
    }
}

/// The column a rotor sweep's CSV appends to [`CSV_HEADER`]: the inter-blade phase index.
pub const CSV_BLADE_PHASE_COLUMN: &str = "blade_phase";

impl FlutterSweepOutput {
    /// One row per model, point and mode. A rotor's rows end with the extra column
    /// [`CSV_BLADE_PHASE_COLUMN`] (the index n); an airstream's table is the contract's.
    pub fn to_csv(&self) -> String {
        let rotor = !self.blade_phases.is_empty();
        let mut header: Vec<&str> = CSV_HEADER.to_vec();
        if rotor {
            header.push(CSV_BLADE_PHASE_COLUMN);
        }
        let mut t = CsvTable::with_header(&header);
        for model in &self.results {
            for p in &model.points {
                for m in &p.modes {
                    let mut row = vec![
                        model.aero_model.name().to_string(),
                        self.parameter.to_string(),
                        number(Some(p.value)),
                        number(p.percent_nominal),
                        m.name.clone(),
                        number(Some(m.frequency_hz)),
                        number(m.frequency_per_rev),
                        number(Some(m.damping_ratio)),
                        number(Some(m.eigenvalue_real)),
                        number(Some(m.eigenvalue_imag)),
                        number(Some(m.tracking_confidence)),
                    ];
                    if rotor {
                        row.push(
                            p.blade_phase
                                .as_ref()
                                .map_or(String::new(), |b| b.index.to_string()),
                        );
                    }
                    t.push_row(row);
                }
            }
        }
        t.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::first_unexplained;

    /// Review finding 5's safety net: an unstable point with no onset at or below it is
    /// found; one above an onset is explained.
    #[test]
    fn an_unstable_point_without_an_onset_below_it_is_found() {
        let points = [(1.0, true), (2.0, false), (3.0, false)];
        assert_eq!(first_unexplained(&points, &[]), Some(2.0));
        assert_eq!(first_unexplained(&points, &[2.5]), Some(2.0));
        assert_eq!(first_unexplained(&points, &[1.5]), None);
        assert_eq!(first_unexplained(&[(1.0, true)], &[]), None);
    }
}
