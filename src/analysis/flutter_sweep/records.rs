//! The `flutter_sweep` output: the records of every point, mode, root and onset.

use serde::Serialize;

use crate::aero::AeroModel;
use crate::aeroelastic::classification::InstabilityKind;
use crate::aeroelastic::sweep::phases::BladePhase;
use crate::aeroelastic::sweep::{AerodynamicRoots, Solver, SystemSource};
use crate::analysis::design_variables::variable::DesignVariable;
use crate::analysis::sweep_sensitivities::{ModeSensitivity, OnsetSensitivity};
use crate::structure::ModeContent;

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
    /// The roots no structural mode is joined to. Under `aerodynamic_roots: "onsets"` listed
    /// only at the first and last points, at both ends of every onset's grid bracket and where
    /// a point could not be certified (empty elsewhere: `all_stable` and `least_damped_root`
    /// are certified there).
    pub aerodynamic_roots: Vec<RootRecord>,
    /// Whether `aerodynamic_roots` lists this point's roots (always under `"all"`); false: the
    /// list is empty because the point was certified, not because it has none.
    pub aerodynamic_roots_listed: bool,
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
    /// Points solved without a dense eigen-solve, their other roots certified by an
    /// argument-principle count (`aerodynamic_roots: "onsets"` under the fast solver;
    /// docs/MODEL.md §5.9).
    pub certified_points: usize,
    /// Points where the continuation or the certificate failed or could not tell, solved
    /// densely instead (their aerodynamic roots are listed).
    pub certificate_fallbacks: usize,
    /// The model and index whose sweep this result repeats (the same system: e.g. Wagner at
    /// every index n ≠ 0, or Wagner+ off the collective, where it is Wagner's); null for a
    /// sweep solved for this result. Under `aerodynamic_roots: "onsets"` a repeat's points are
    /// written once, in its source: its `points` is empty (docs/SERVICE.md).
    pub same_system_as: Option<SystemSource>,
    /// Every sweep point; empty for a repeat under `aerodynamic_roots: "onsets"`, whose points
    /// are those of the result `same_system_as` names.
    #[schema(value_type = Vec<PointRecord>)]
    pub points: Points,
    /// The rotor's inter-blade phase index of these points (null off a rotor): a rotor has one
    /// result per model and index, in the order of `blade_phases`.
    pub blade_phase: Option<BladePhase>,
}

/// A result's points. The library keeps them for every result (the CSV, the picture and the
/// sensitivities read a repeat's own); the JSON writes a repeat's (`written` false) as `[]`, so
/// that the stored document carries each system's points once: on 7ad-like at the defaults
/// nine of sixteen results repeat Wagner's sweep, 42 % of the document's bytes.
#[derive(Debug, Clone, Default)]
pub struct Points {
    pub records: Vec<PointRecord>,
    pub written: bool,
}

impl std::ops::Deref for Points {
    type Target = Vec<PointRecord>;
    fn deref(&self) -> &Vec<PointRecord> {
        &self.records
    }
}

impl std::ops::DerefMut for Points {
    fn deref_mut(&mut self) -> &mut Vec<PointRecord> {
        &mut self.records
    }
}

impl<'a> IntoIterator for &'a Points {
    type Item = &'a PointRecord;
    type IntoIter = std::slice::Iter<'a, PointRecord>;
    fn into_iter(self) -> Self::IntoIter {
        self.records.iter()
    }
}

impl Serialize for Points {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let written: &[PointRecord] = if self.written { &self.records } else { &[] };
        written.serialize(serializer)
    }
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
    /// The check or its refinement lost the event, or the refinement stopped at its finest
    /// discretisation with a difference still above `warning_limit`.
    pub warning: bool,
    /// Where the check moved the onset by more than `warning_limit`: the finer
    /// discretisations solved, in order (strips doubled again, modes raised by 4 again, then
    /// both at their converged counts), each with the onset it gave; empty otherwise.
    pub refinement: Vec<RefinementLevel>,
    /// Set when the refinement converged and its value replaced the onset's: the onset at
    /// the sweep's own discretisation, kept as a diagnostic.
    pub unrefined_value: Option<f64>,
}

/// One discretisation the refinement solved an onset in.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct RefinementLevel {
    pub strip_count: usize,
    pub mode_count: usize,
    /// The onset there, in the onset's `value` unit; null where the event was lost.
    pub value: Option<f64>,
}

/// A refined onset (or offset: re-stabilisation) of any kind.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct OnsetRecord {
    pub aero_model: AeroModel,
    /// `flutter`, `divergence` or `aerodynamic` (crate::aeroelastic::classification).
    pub kind: InstabilityKind,
    /// The mode that carries most of the onset eigenvector's modal energy (`participation`'s
    /// first): what the root is made of where it goes unstable (docs/MODEL.md §5.5).
    pub mode: String,
    /// The tracked mode whose damping crossed, where it is not `mode`: a track keeps the name
    /// of the mode that dominates it at nominal speed (docs/MODEL.md §5.4), and may be made of
    /// another where it crosses. Null where the two agree, and for a root no track follows.
    pub tracked_mode: Option<String>,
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
    /// Loewy's model at the neutral threshold: the flutter equation T(iω_F; Ω_F)·q = 0 solved
    /// from this crossing (docs/MODEL.md §3.6b); `value` and `frequency_hz` are then its
    /// solution. Absent for the other models.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flutter_equation: Option<FlutterEquationRecord>,
    /// Wagner++ only: the same mode's onset at the same index under Loewy's exact returning
    /// wake, the error of the paper's approximation.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_wake: Option<ExactWakeOnset>,
}

impl OnsetRecord {
    /// The name of the tracked mode this onset is of (`tracked_mode` where it differs from
    /// `mode`), as the points' mode records carry it.
    pub fn track_name(&self) -> &str {
        self.tracked_mode.as_deref().unwrap_or(&self.mode)
    }

    /// The overlap of two onsets' eigenvector contents, Σ min(e_a, e_b) over the modes' shares
    /// of modal energy: 1 for the same content, 0 for roots made of different modes.
    pub fn content_overlap(&self, other: &OnsetRecord) -> f64 {
        self.participation
            .iter()
            .filter_map(|a| {
                other
                    .participation
                    .iter()
                    .find(|b| b.mode == a.mode)
                    .map(|b| a.share.min(b.share))
            })
            .sum()
    }
}

/// The flutter equation solved from a crossing of Loewy's model.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct FlutterEquationRecord {
    /// Whether a neutral point was found in (or within half a grid step of) the bracket.
    pub solved: bool,
    /// ‖T(iω_F; Ω_F)·q‖ / (‖T‖_F·‖q‖) at the neutral point; null when not solved.
    pub residual: Option<f64>,
    /// Newton iterations; null when not solved.
    pub iterations: Option<usize>,
    /// Why there is no neutral point (the onset is then the refined crossing of the mode's
    /// frequency iteration); null when solved.
    pub reason: Option<String>,
}

/// The least content overlap at which a Loewy onset is the same root as a Wagner++ onset: more
/// than half of their modal energy in the same modes.
pub const SAME_ROOT_CONTENT: f64 = 0.5;

/// A Wagner++ onset's counterpart under Loewy's model.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ExactWakeOnset {
    /// Rotor speed [rad/s] of the Loewy onset of the same root at the same index: of the same
    /// kind, with at least [`SAME_ROOT_CONTENT`] of its modal energy in common
    /// (`OnsetRecord::content_overlap`), nearest to this one; null when Loewy's model has no
    /// such onset there.
    pub value: Option<f64>,
    pub percent_nominal: Option<f64>,
    pub frequency_hz: Option<f64>,
    /// This onset minus Loewy's, in points of nominal rotor speed.
    pub difference_percent_nominal: Option<f64>,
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
    /// Where the points list their aerodynamic roots (the document's `aerodynamic_roots`).
    pub aerodynamic_roots: AerodynamicRoots,
    /// The document's design variables with their defaults filled in (absent without them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design_variables: Option<Vec<DesignVariable>>,
}
