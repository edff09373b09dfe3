//! A run's peak memory, estimated at admission from its cost estimate, and the share of
//! `--max-memory-mib` it is admitted under (docs/OPERATIONS.md, "Peak memory").

use super::{CostEstimate, Driver, blade_size, others, shown, strip_states};
use crate::analysis::AnalysisDocument;
use crate::analysis::flutter_sweep::EXTRA_MODES;
use crate::structure::BladeDefinition;
use crate::validation::{FieldError, ValidationErrors};

/// Resident bytes of a run besides its output, its dense matrices and its model-sweeps: the
/// parsed document, the allocator's slack (measured: HP-1's sweep adds 2.1 MiB to an idle
/// server's peak, a 9-point Wagner sweep of the hingeless rotor 19.7 MiB).
pub const RUN_BASE_BYTES: f64 = 20.0 * 1024.0 * 1024.0;
/// Resident bytes of each model-sweep a rotor sweep solves (a model at an inter-blade phase
/// index where it is newly solved: [`FlutterSweep::solved_models_per_phase`]) beyond the first,
/// whatever its points: its tracked solutions, the refinement's and the check's setups
/// (measured: 8.8 and 9.5 MiB a model-sweep on erato-like and the hingeless rotor, seven each,
/// systems of 52 to 140 states; 9 points or 33 of the hingeless rotor differ by 9 MiB in all,
/// and 40 strips instead of 20 (checked systems of 252 states) by 3 MiB).
pub const MODEL_SWEEP_BYTES: f64 = 12.0 * 1024.0 * 1024.0;
/// Bytes of a run's peak per byte of its estimated stored output: the output records, then
/// their JSON, CSV, SVG and onsets texts held together, and the copies the database driver
/// binds to store them (measured with scripts/peak_memory.sh: 4.04 times the stored forms of
/// 10 000 frequencies under eight models, a 63.5 MiB result; see docs/OPERATIONS.md, "Peak
/// memory").
pub const PEAK_BYTES_PER_OUTPUT_BYTE: f64 = 4.5;
/// Bytes per n² of the largest dense problem of a run (n its dimension): the matrix, its
/// Hessenberg and Schur forms and their vectors, the complex eigenvectors (16 bytes an entry),
/// and for the beam its mass and stiffness, their Cholesky factor and the solver's workspace
/// (measured: a 1000-DOF beam's `modes` run, with an output of 26 kB, adds 102.9 MiB to the
/// idle server's peak, 108 bytes per n²).
pub const DENSE_BYTES_PER_N2: f64 = 112.0;

/// A run's peak memory, estimated at admission (docs/OPERATIONS.md, "Peak memory"):
/// [`RUN_BASE_BYTES`] + [`PEAK_BYTES_PER_OUTPUT_BYTE`]·output + [`DENSE_BYTES_PER_N2`]·n² +
/// [`MODEL_SWEEP_BYTES`]·(model-sweeps − 1), with n the largest dense problem's dimension.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MemoryEstimate {
    /// Estimated peak resident bytes of the run, beyond the idle service.
    pub peak_bytes: f64,
    /// The dimension of the largest dense problem the run solves.
    pub largest_dense_dimension: f64,
    /// The fields that drive it: the output's and the largest solve's.
    pub drivers: Vec<Driver>,
}

/// The peak memory of a parsed, valid document, from its cost estimate.
pub fn memory(document: &AnalysisDocument, cost: &CostEstimate) -> MemoryEstimate {
    let dimension = largest_dense_dimension(document);
    let model_sweeps = match document {
        AnalysisDocument::FlutterSweep(a) => a
            .solved_models_per_phase()
            .iter()
            .map(Vec::len)
            .sum::<usize>() as f64,
        _ => 0.0,
    };
    let mut drivers = cost.output_drivers.clone();
    let sweeps = cost.work_drivers.iter().filter(|d| {
        model_sweeps > 1.0 && matches!(d.pointer.as_str(), "/aero_models" | "/blade_phases")
    });
    for d in cost.solve_drivers.iter().chain(sweeps) {
        if !drivers.iter().any(|e| e.pointer == d.pointer) {
            drivers.push(d.clone());
        }
    }
    MemoryEstimate {
        peak_bytes: RUN_BASE_BYTES
            + PEAK_BYTES_PER_OUTPUT_BYTE * cost.output_bytes
            + DENSE_BYTES_PER_N2 * dimension * dimension
            + MODEL_SWEEP_BYTES * (model_sweeps - 1.0).max(0.0),
        largest_dense_dimension: dimension,
        drivers,
    }
}

/// The dimension of the largest dense matrix a run factors: the beam's degrees of freedom, or
/// a sweep's largest aeroelastic system (its discretisation check's variants included).
fn largest_dense_dimension(document: &AnalysisDocument) -> f64 {
    let beam = |blade: &BladeDefinition| blade_size(blade, "").beam_dof;
    match document {
        AnalysisDocument::FlutterSweep(a) => {
            let Some(blade) = a.rotor.as_ref().map(|r| &r.blade).or(a.blade.as_ref()) else {
                return 0.0;
            };
            let size = blade_size(blade, "");
            let on_rotor = a.rotor.is_some();
            let strips = a.strip_count() as f64;
            let (more_strips, more_modes) = match (a.discretisation_check, blade) {
                (false, _) => (1.0, 0.0),
                (true, BladeDefinition::Distributed(_)) => (2.0, (2 * EXTRA_MODES) as f64),
                (true, _) => (2.0, 0.0),
            };
            let system = a
                .models()
                .into_iter()
                .map(|m| {
                    let states = strip_states(m, on_rotor);
                    (2.0 * size.modes + more_strips * strips * states)
                        .max(2.0 * (size.modes + more_modes) + strips * states)
                })
                .fold(0.0, f64::max);
            system.max(size.beam_dof)
        }
        AnalysisDocument::Modes(a) => beam(&a.blade),
        AnalysisDocument::Calibration(a) => beam(&a.blade),
        AnalysisDocument::FrequencyResponse(_) | AnalysisDocument::PitchStep(_) => 0.0,
    }
}

/// The memory a service admits one analysis under: its share of `--max-memory-mib`, which the
/// workers that may run at once divide between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemoryLimit {
    /// `--max-memory-mib` in bytes: what every run at once may hold together.
    pub max_memory_bytes: f64,
    /// Analyses that may run at once (the workers).
    pub workers: usize,
}

impl MemoryLimit {
    /// One analysis's share [bytes].
    pub fn share_bytes(&self) -> f64 {
        self.max_memory_bytes / self.workers.max(1) as f64
    }

    /// The estimate above its share as field errors at the fields that drive it, each naming
    /// the estimate, the share and the setting.
    pub fn check(&self, estimate: &MemoryEstimate) -> Result<(), ValidationErrors> {
        if estimate.peak_bytes <= self.share_bytes() {
            return Ok(());
        }
        let fields: Vec<&str> = estimate
            .drivers
            .iter()
            .map(|d| d.pointer.as_str())
            .collect();
        let errors = estimate
            .drivers
            .iter()
            .map(|d| FieldError {
                pointer: d.pointer.clone(),
                message: format!(
                    "the estimated peak memory of this run, {} MiB, exceeds its share of \
                     --max-memory-mib ({} MiB for {} worker(s): {} MiB each); this field ({}) \
                     drives it together with {}",
                    shown(estimate.peak_bytes / MIB),
                    shown(self.max_memory_bytes / MIB),
                    self.workers.max(1),
                    shown(self.share_bytes() / MIB),
                    shown(d.value),
                    others(&fields, &d.pointer)
                ),
            })
            .collect();
        Err(ValidationErrors(errors))
    }
}

const MIB: f64 = 1024.0 * 1024.0;
