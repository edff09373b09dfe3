//! What a sweep is run with ([`SweepSettings`]) and what it gives: each point's tracked modes
//! and roots, each model's sweep and the refined crossings.

use super::neutral::NeutralSearch;
use num_complex::Complex64;

use crate::aero::AeroModel;
use crate::aeroelastic::classification::{CountedRoots, InstabilityKind, Root, UnstableCounts};
use crate::aeroelastic::problem::setup::SweepParameter;
use crate::aeroelastic::problem::solution::SolveCounts;
pub use crate::aeroelastic::problem::solve::Solver;
use crate::aeroelastic::tracking::TrackedMode;
use crate::structure::ModeContent;

/// How a sweep is run.
#[derive(Debug, Clone)]
pub struct SweepSettings {
    /// Parameter values, increasing.
    pub values: Vec<f64>,
    pub models: Vec<AeroModel>,
    /// A mode is unstable below this damping ratio (0: neutral stability).
    pub damping_threshold: f64,
    /// Width below which a bisection bracket is accepted [parameter units].
    pub refine_tolerance: f64,
    /// Relative frequency change that ends the Wagner++ periodicity iteration.
    pub periodicity_tolerance: f64,
    pub max_periodicity_iterations: usize,
    /// Continuation steps of the first point's mode identification.
    pub identification_steps: usize,
    pub solver: Solver,
    /// Whether every point solves for its aerodynamic roots, or only where they are reported
    /// (with the others certified, [`RootCoverage::Certified`]).
    pub aerodynamic_roots: AerodynamicRoots,
}

/// Where a sweep's points solve for their aerodynamic lag roots (the roots no structural mode
/// is joined to).
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Default,
    serde::Serialize,
    serde::Deserialize,
    utoipa::ToSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum AerodynamicRoots {
    /// Solved and reported at the sweep's first and last points, at both ends of every onset's
    /// grid bracket and wherever a point could not be certified. Elsewhere, under the fast
    /// solver, the structural roots are followed by Newton on T(s) and an argument-principle
    /// count proves that no other root is unstable, neutral or less damped than they
    /// (crate::aeroelastic::periodicity::continuation).
    #[default]
    Onsets,
    /// Solved and reported at every point (one dense eigen-solve per point and system).
    All,
}

impl AerodynamicRoots {
    pub fn name(self) -> &'static str {
        match self {
            Self::Onsets => "onsets",
            Self::All => "all",
        }
    }
}

/// What a point's `roots` hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RootCoverage {
    /// Every root of the system, from a dense solve.
    Complete,
    /// The tracked modes' roots only; an argument-principle count proved that the system has
    /// no other root that is unstable, neutral or less damped than they (to 1e-3 of the least
    /// damping ratio: crate::aeroelastic::periodicity::continuation).
    Certified,
    /// Every root, from the dense solve done because the certificate failed or could not tell.
    Uncertified,
}

/// All tracked modes and every root at one sweep point, for one aerodynamic model.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub value: f64,
    pub rotor_speed_rad_s: Option<f64>,
    pub modes: Vec<TrackedMode>,
    /// Every root of the system (for Wagner++ at P = 1), marked whether it is tracked; under
    /// [`RootCoverage::Certified`] the tracked ones only.
    pub roots: Vec<Root>,
    pub coverage: RootCoverage,
    /// Whether the output lists this point's aerodynamic roots: at every point under
    /// [`AerodynamicRoots::All`]; under [`AerodynamicRoots::Onsets`] at the first and last
    /// points, at both ends of every crossing's grid bracket and where the point could not be
    /// certified.
    pub roots_reported: bool,
    /// The neutral bound σ_0 of this point [1/s].
    pub neutral_bound: f64,
    /// What solving this point cost (identification included at a sweep's first point).
    pub solves: SolveCounts,
}

impl PointResult {
    /// The roots no structural mode is joined to: the aerodynamic lag roots.
    pub fn aero_roots(&self) -> impl Iterator<Item = &Root> {
        self.roots.iter().filter(|r| !r.tracked)
    }

    pub fn counts(&self) -> UnstableCounts {
        UnstableCounts::of(&self.roots, self.neutral_bound)
    }
}

/// One aerodynamic model across the sweep.
#[derive(Debug, Clone)]
pub struct ModelSweep {
    pub model: AeroModel,
    pub points: Vec<PointResult>,
    /// Solves spent on this model (tracking, Wagner++ iterations and onset refinement).
    pub solves: SolveCounts,
    /// Dimension of the first-order system.
    pub system_dimension: usize,
    /// A copy of another model's or index's sweep of the same system (crate::aeroelastic::sweep::phases),
    /// and which; `None` for a sweep solved here.
    pub same_system_as: Option<SystemSource>,
}

/// The model and inter-blade phase index (none off a rotor) whose sweep a copy repeats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, utoipa::ToSchema)]
pub struct SystemSource {
    pub aero_model: AeroModel,
    pub blade_phase: Option<u32>,
}

/// Whether the crossing destabilises or re-stabilises the mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossingKind {
    Onset,
    Offset,
}

/// What a crossing follows, so that it can be found again in another discretisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// Tracked mode k's damping margin.
    Tracked(usize),
    /// The count of unstable roots of this group.
    Counted(CountedRoots),
}

/// A refined crossing.
#[derive(Debug, Clone)]
pub struct Crossing {
    pub model: AeroModel,
    pub kind: CrossingKind,
    pub instability: InstabilityKind,
    pub event: Event,
    /// The in-vacuo mode that carries most of the crossing eigenvector's modal energy
    /// (`participation`'s first): what the root is made of where it crosses.
    pub mode: String,
    /// The tracked mode whose damping crossed (named at nominal speed, docs/MODEL.md §5.4);
    /// `None` for a counted root, which no track follows.
    pub tracked_mode: Option<String>,
    /// Modes by their share of the unstable eigenvector's modal energy, largest first.
    pub participation: Vec<(String, f64)>,
    /// Modes by their share of mass-normalised modal amplitude, largest first.
    pub amplitude_participation: Vec<(String, f64)>,
    /// The aerodynamic work per cycle by pairs of modes, largest destabilising first.
    pub work_pairs: Vec<NamedPairWork>,
    /// The pair doing most destabilising work (see [`crate::aeroelastic::work::coupling_name`]).
    pub coupled_with: String,
    pub content: ModeContent,
    pub tip_pitch_deg_per_tip_flap_percent_r: Option<f64>,
    /// Structural participation of the crossing root.
    pub structural_participation: f64,
    pub value: f64,
    pub rotor_speed_rad_s: Option<f64>,
    pub eigenvalue: Complex64,
    /// The bracket's end on the side where the event has not happened, with the tracked modes
    /// there; its other end.
    pub before_value: f64,
    pub before_modes: Vec<TrackedMode>,
    pub after_value: f64,
    /// A counted event's count of unstable roots on the `before_value` side (0 for a tracked
    /// mode's crossing).
    pub before_count: usize,
    /// Final bracket width and bisection steps taken.
    pub bracket_width: f64,
    pub bisections: usize,
    /// The first sweep point is already unstable: the onset lies at or before it.
    pub from_sweep_start: bool,
    /// Whether Wagner++'s periodicity iteration converged at the refined point.
    pub periodicity_converged: Option<bool>,
    /// The tracked mode's damping jumps across the threshold inside the final bracket
    /// ([`super::refine::damping_jump`]); false for a counted event and an onset at the sweep's start.
    pub damping_jump: bool,
    /// Loewy's model at the neutral threshold: the flutter equation's neutral point found
    /// from this crossing, or why there is none (super::neutral). When found, `value`,
    /// `rotor_speed_rad_s` and `eigenvalue` are the neutral point's.
    pub neutral: Option<NeutralSearch>,
    /// The damping ratio the crossing is of: the sweep's threshold, or 0 for a tracked mode
    /// growing beyond the neutral bound under a negative threshold.
    pub damping_threshold: f64,
}

/// A row of the work table with the modes named.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPairWork {
    pub modes: (String, String),
    pub work: f64,
    pub share: f64,
}

/// The sweep's result.
#[derive(Debug, Clone)]
pub struct SweepResult {
    pub parameter: SweepParameter,
    pub models: Vec<ModelSweep>,
    pub crossings: Vec<Crossing>,
}
