//! The `flutter_sweep` document: what it asks for (rotor or airstream, range, models,
//! indices, settings), its defaults and bounds, and the blade problem it describes.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use crate::aero::{AeroModel, LoadComponents};
use crate::aeroelastic::problem::setup::PeriodicityFrequency;
use crate::aeroelastic::problem::trim::{BladeProblem, Operation};
use crate::aeroelastic::sweep::phases;
use crate::aeroelastic::sweep::{AerodynamicRoots, Solver};
use crate::analysis::definitions::Rotor;
use crate::analysis::design_variables::variable::DesignVariable;
use crate::analysis::section_input::SEA_LEVEL_DENSITY_KG_M3;
use crate::error::AnalysisError;
use crate::structure::BladeDefinition;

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
    /// ω = 0, cos(2πn/N_b), one factor for every mode (docs/MODEL.md §3.6a).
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
/// the shipped rotor examples: erato-like's Wagner onset is 111.98 / 113.33 /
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

/// Modes added by the mode-count check, and by each further step of its refinement.
pub const EXTRA_MODES: usize = 4;

/// How many times the refinement raises the modes again beyond the check's [`EXTRA_MODES`]
/// while an onset still moves by more than the warning limit
/// (crate::analysis::flutter_sweep::discretisation). Modes are cheap (the system grows by 2
/// states per mode); a doubling of the strips would cost the whole sweep's work several times
/// over in its march alone (the system of 4× the strips is about 50 times as costly to solve
/// at 40 strips and 8 modes), so the strips are not refined beyond the check: an onset that
/// twice the strips move by more than the limit keeps its warning (the default 40 strips hold
/// the shipped examples within 0.3 points).
pub const MAX_MODE_REFINEMENTS: usize = 2;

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
    /// On a rotor `loewy` (the exact returning wake) is added wherever
    /// wagner_inflow_periodic is swept, as its reference.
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
    /// `"fast"` (default): at most one dense eigen-solve per point and distinct system
    /// (Wagner++'s system at P = 1 is Wagner+'s on the collective and Wagner's off it, solved
    /// once; none at a point certified under `aerodynamic_roots: "onsets"`), Wagner++'s
    /// periodicity iteration by checked Newton on the reduced problem T(s; P);
    /// `"dense"`: every iteration re-solves the whole eigenproblem (the reference path). See
    /// [`Solver`].
    #[serde(default)]
    pub solver: Solver,
    /// `"onsets"` (default): the aerodynamic lag roots are solved and listed at the sweep's
    /// first and last points, at both ends of every onset's grid bracket and wherever a point
    /// could not be certified; elsewhere the fast solver follows the structural roots by
    /// Newton on T(s) and proves, by an argument-principle count, that no other root is
    /// unstable, neutral or less damped than they (docs/MODEL.md §5.9). `"all"`: solved and
    /// listed at every point. Every point has `all_stable` and `least_damped_root` under both.
    #[serde(default)]
    pub aerodynamic_roots: AerodynamicRoots,
    /// Inter-blade phase indices n a rotor sweep analyses (default all, 0 … N_b−1;
    /// crate::aeroelastic::sweep::phases). Not for an airstream.
    pub blade_phases: Option<Vec<u32>>,
    /// Scale factors and offsets of blade and rotor properties: the document is analysed at
    /// their values and the output gives every mode's and onset's derivatives with respect
    /// to them (crate::analysis::design_variables). Absent: no sensitivities, the output
    /// unchanged.
    #[serde(default)]
    pub design_variables: Option<Vec<DesignVariable>>,
}

impl FlutterSweep {
    fn is_typical_section(&self) -> bool {
        matches!(self.blade, Some(BladeDefinition::TypicalSection(_)))
    }

    /// The models swept: the document's (default: the paper's three on a rotor, Wagner
    /// otherwise), with Loewy's exact returning wake added on a rotor wherever Wagner++ is
    /// asked for, as the reference that each Wagner++ onset is stated against (docs/MODEL.md
    /// §3.6b).
    pub fn models(&self) -> Vec<AeroModel> {
        let mut models = self
            .aero_models
            .clone()
            .unwrap_or_else(|| AeroModel::defaults(self.rotor.is_some()));
        if self.rotor.is_some()
            && models.contains(&AeroModel::WagnerInflowPeriodic)
            && !models.contains(&AeroModel::Loewy)
        {
            models.push(AeroModel::Loewy);
        }
        models
    }

    /// The inter-blade phase indices analysed: the document's, or all 0 … N_b−1 of a rotor;
    /// none off a rotor.
    pub fn blade_phases(&self) -> Vec<u32> {
        match &self.rotor {
            Some(rotor) => self
                .blade_phases
                .clone()
                .unwrap_or_else(|| phases::all_phases(rotor.blade_count)),
            None => Vec::new(),
        }
    }

    /// The models newly solved at each analysed index; one entry off a rotor. Off the
    /// collective the three Wagner models are one system (crate::aeroelastic::sweep::phases),
    /// and a model without inflow state (quasi-steady, Wagner) has the same system at every
    /// index, so it is solved at the first index that needs it and reused at the others.
    pub fn solved_models_per_phase(&self) -> Vec<Vec<AeroModel>> {
        phases::solved_per_phase(&self.models(), &self.blade_phases())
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
    /// [`crate::analysis::Analysis::run`] sets each index); tests and benches build their systems from it.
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
