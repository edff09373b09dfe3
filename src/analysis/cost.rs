//! The cost of an analysis document before it runs: estimated computing time, the longest single
//! dense solve (which cannot be interrupted), and the size of the stored result. The service
//! refuses a document above its limits ([`CostLimits::check`]) with the fields that drive the
//! cost, and schedules small estimates ahead of big ones.
//!
//! # The model
//!
//! Dense eigen-solves dominate every long analysis, and a dense solve of size n costs c·n³:
//!
//! - the rotating beam (`structure::solve`): a symmetric generalised problem of
//!   n_beam = 5·element_count degrees of freedom, [`BEAM_SOLVE_S_PER_N3`]·n_beam³ (plus
//!   [`BEAM_MODEL_S_PER_ELEMENT`] per element for the rest of the model), once per sweep point
//!   (and per rotor speed of a `modes` analysis, per bisection of an onset);
//! - the aeroelastic system (`aeroelastic::eigen`): a real non-symmetric problem with
//!   eigenvectors of size N = 2·modes + strips·(aerodynamic states per strip: 0 quasi-steady,
//!   2 Wagner, 3 with rotor inflow), [`SYSTEM_SOLVE_S_PER_STRIP`]·strips +
//!   [`SYSTEM_SOLVE_S_PER_N3`]·N³, once per point and model,
//!   but modes·s·max_iterations + 1 times for Wagner++ (each mode's periodicity factor
//!   iterated to convergence, at most `max_iterations`; s = [`PERIODICITY_ITERATION_SHARE`]
//!   under `fast`, [`DENSE_PERIODICITY_ITERATION_SHARE`] under `dense`,
//!   see the calibration below; under `fast` without the + 1 when Wagner and Wagner+ are
//!   solved too, whose systems its P = 1 system is, crate::aeroelastic::problem::solution_cache), and
//!   1 + 8 more at the first point (the mode identification's continuation steps). The beam
//!   is solved once per point for every inter-blade phase index
//!   (crate::aeroelastic::problem::trim::PreparedBladeProblem::at_phase).
//!   Inter-blade phases: each analysed index n is a sweep of its own, of the models solved
//!   there (crate::aeroelastic::sweep::phases: at n ≠ 0 the three Wagner models are one
//!   system without inflow states, solved under Wagner, and a model without inflow state or
//!   returning wake has the same system at every index, solved once and reused; Loewy's
//!   model carries the returning wake and is solved at every index), so the sum runs over the models newly solved at
//!   each index: a rotor's default models (the paper's three and Loewy's, which Wagner++ brings)
//!   cost 3 + N_b model-sweeps.
//! - onset refinement: [`ASSUMED_CROSSINGS_PER_MODEL`] crossings per model, each
//!   log₂(10⁴/(points − 1)) bisections (the bracket shrinks from one point spacing to 10⁻⁴ of
//!   the range), a point's cost each. A sweep with more crossings runs longer than estimated:
//!   the service's per-analysis time limit is the hard bound.
//! - the discretisation check (unless `discretisation_check` is off): each of
//!   [`ASSUMED_CHECKED_ONSETS_PER_MODEL`] onsets per model has its bracket solved again in two
//!   variants of the blade, twice the strips (N' = 2·modes + 2·strips·states) and, for a
//!   finite-element blade, [`EXTRA_MODES`] more modes (N' = 2·(modes + 4) + strips·states),
//!   and the refinement's first further step of [`EXTRA_MODES`] modes, counted as if every
//!   onset needed it (of its two steps (crate::analysis::flutter_sweep::MAX_MODE_REFINEMENTS), the second is not counted: no
//!   shipped example needs it; the service's per-analysis time limit is the hard bound).
//!   Each variant costs an identification ([`IDENTIFICATION_SOLVES`] solves of N'), then
//!   [`ASSUMED_CHECK_MARCH_STEPS`] march steps and the same bisections as the refinement, a
//!   point of the variant each (its beam, and its system solved as often as a point of that
//!   model needs).
//!
//! # Calibration
//!
//! The solve constants below were fitted on the dev profile of a loaded machine; they set the
//! longest single solve (what a cancel may wait for under load) as they are. The sweep's work
//! is calibrated on the CPU time (user + sys) of the release binary running the shipped sweep
//! examples with and without the check, and the example rotor one model at a time
//! (`tests/product/cost_estimate.rs`, `MEASURED_RELEASE_CPU_S`), with two factors:
//!
//! - Wagner++: a point iterates each mode's periodicity factor until it converges, at most
//!   `max_iterations` times. Counting the maximum for every mode of every point and every
//!   check variant put a 10-mode rotor (examples/erato-like.json, 25 s of CPU) at 1268.7 s,
//!   twice the default limit. The examples' results count 2.6 to 4.0 iterations per mode of
//!   the 25 allowed (0.10 to 0.16). Under `solver: dense` each is a dense re-solve
//!   ([`DENSE_PERIODICITY_ITERATION_SHARE`] of `max_iterations` per mode, at least one); under
//!   the default `fast` each is a Newton solve on the reduced problem, at the collective and,
//!   with the returning wake, at every other index (crate::aeroelastic::periodicity::returning_wake), far
//!   cheaper than a dense solve: [`PERIODICITY_ITERATION_SHARE`] of `max_iterations` dense
//!   solves per mode, fitted to the measured times, so the estimate still grows in proportion
//!   to `max_iterations`.
//! - [`RELEASE_CPU_S_PER_MODEL_S`] converts the solve model's seconds into release CPU
//!   seconds (the sweeps without periodicity ran in 0.14 to 0.28 of the model's time; 0.3
//!   keeps the estimate above all of them).
//!
//! On every measured case the estimate is then 1.24 to 3.84 times the measured CPU time
//! (the test holds it within [1, 5]; the mean of two runs on 2026-12-22 of the release binary
//! with the shared solves and setups and Wagner++'s own-periodicity roots by Newton, which
//! differed by up to 40 % on the shortest; the widest margin is erato-like's discretisation
//! check, whose onsets march and bisect less than assumed). A document whose periodicity converges more slowly than
//! the examples' can run longer than its estimate (by at most 1 /
//! [`PERIODICITY_ITERATION_SHARE`]); so can a run on a machine shared with other work (wall
//! time above CPU time). The per-analysis time limit bounds both.
//!
//! - design variables (crate::analysis::sweep_sensitivities): per variable, every point of
//!   every index that solves a model sets its point up twice more (value ± step), and
//!   each solved model's point pays one more system solve for its modes' eigenvector LUs (one
//!   complex LU of size N per mode, about a dense solve's work for all of them; a model
//!   reused or copied at another index carries its source's sensitivities); a setup is
//!   counted as the beam plus a solve's per-strip part (the trim and the strips); each assumed
//!   crossing adds 2·variables + 3 setups (its point, Ω ± h and the variables' ± steps) and
//!   one solve.
//!
//! Cheap kinds: a frequency response costs [`RESPONSE_S_PER_EVALUATION`] per frequency and
//! model (a strip's closed-form harmonic response), a pitch step a time-marching of at most
//! [`PITCH_STEP_MAX_S`] (the most its step count allows; the estimate does not refine it).
//!
//! Output: the stored JSON, CSV, SVG and onsets listing, from per-record sizes measured on the
//! examples (a mode record with its CSV row and plot segments, a point's own fields, a root, an
//! onset with its participation lists and work pairs, a mode shape's station point, a design
//! variable's sensitivity), plus every user-supplied string each record copies, counted at its
//! escaped length: a modal blade's mode names ([`MAX_MODE_NAME_CHARS`] at most) in every mode
//! record, CSV row, least-damped root and onset, and the design variables' names (64 characters
//! at most) in every sensitivity. The other strings the output carries are the service's own.
//! Onsets are counted at [`ASSUMED_CROSSINGS_PER_MODEL`] per model and index, as for the work.
//! `tests/product/cost_estimate.rs` holds the estimate between the stored size and four times
//! it across random documents of every kind.
//!
//! The solve constants are seconds on the reference machine (the service's 2-core host, one
//! thread per solve); docs/PERFORMANCE.md lists estimate against measured time on the examples.

use crate::aero::AeroModel;
use crate::aeroelastic::sweep::{AerodynamicRoots, Solver};
use crate::analysis::AnalysisDocument;
use crate::analysis::flutter_sweep::{EXTRA_MODES, FlutterSweep};
use crate::analysis::modes::Modes;
use crate::structure::BladeDefinition;
use crate::validation::{FieldError, ValidationErrors};

pub use crate::validation::MAX_MODE_NAME_CHARS;

mod memory;
pub use memory::*;

/// Seconds per n³ of the beam's symmetric generalised eigen-solve (Cholesky, reduction, full
/// self-adjoint EVD with vectors); measured 0.12 s at n = 500, 0.85 s at n = 1000, 6.0 s at
/// n = 2000.
pub const BEAM_SOLVE_S_PER_N3: f64 = 9.0e-10;
/// Seconds per N³ of the aeroelastic system's non-symmetric eigen-solve with eigenvectors
/// (fitted: 0.12 s per solve at N = 300, 1.36 s at N = 600).
pub const SYSTEM_SOLVE_S_PER_N3: f64 = 6.0e-9;
/// Seconds per aerodynamic strip of each aeroelastic solve besides the dense part: assembling
/// the strips, the eigenvector shapes and the joins (fitted: 8 ms per solve at N = 52 with 20
/// strips).
pub const SYSTEM_SOLVE_S_PER_STRIP: f64 = 2.5e-4;
/// Seconds per beam element of each structural model besides its solve: assembly, the shapes
/// and the mode naming (fitted: 7 ms per rotor speed with 24 elements).
pub const BEAM_MODEL_S_PER_ELEMENT: f64 = 2.5e-4;
/// Seconds per frequency and model of a frequency response (measured: 10 000 frequencies of
/// the Wagner++ rotor strip in 60 ms).
pub const RESPONSE_S_PER_EVALUATION: f64 = 6.0e-6;
/// A pitch step's time-marching, at most: the core refuses more than 2·10⁷ RK4 steps, measured
/// at 3.8 s (the march asks for cancellation every 65 536 steps, so it is no single solve).
pub const PITCH_STEP_MAX_S: f64 = 4.0;
/// Onset (or offset) crossings assumed per aerodynamic model for the refinement's cost.
pub const ASSUMED_CROSSINGS_PER_MODEL: f64 = 2.0;
/// Onsets assumed per aerodynamic model for the discretisation check's cost, each checked in two
/// variants (the rotor examples have 1 to 1.33 onsets per model, HP-1 2).
pub const ASSUMED_CHECKED_ONSETS_PER_MODEL: f64 = 1.5;
/// Steps of the sweep's spacing a variant marches before its event is bracketed (the variant's
/// onset is normally within one step of the nominal one; the march allows
/// [`crate::aeroelastic::sweep::relocate::MAX_STEPS`]).
pub const ASSUMED_CHECK_MARCH_STEPS: f64 = 2.0;
/// The share of `max_iterations` a Wagner++ point's periodicity iteration is counted at, per
/// mode, in dense solves, under the default `solver: fast`: fitted so that the examples'
/// measured release CPU times lie within the calibration band (every index's iteration is by
/// Newton steps on the reduced problem, far cheaper than a dense solve; see the module
/// documentation).
pub const PERIODICITY_ITERATION_SHARE: f64 = 0.012;
/// The share of `max_iterations` a Wagner++ point's periodicity iteration takes under
/// `solver: dense`, per mode, in dense solves: the examples' 2.6 to 4.0 iterations per mode
/// of the 25 allowed, at the upper end.
pub const DENSE_PERIODICITY_ITERATION_SHARE: f64 = 0.16;
/// Release-binary CPU seconds per second of the solve model, for a sweep's work (the solve
/// constants were fitted on the dev profile of a loaded machine; see the module documentation).
pub const RELEASE_CPU_S_PER_MODEL_S: f64 = 0.3;
/// Degrees of freedom per beam element (6 per node, less the inextensible axial one).
const BEAM_DOF_PER_ELEMENT: f64 = 5.0;
/// Continuation steps of the first point's mode identification, plus its in-vacuo solve.
const IDENTIFICATION_SOLVES: f64 = 9.0;

/// Stored bytes of one sweep mode record: compact JSON (≈ 330), its CSV row (≈ 150), its share
/// of the plot's lines (≈ 40).
const SWEEP_MODE_BYTES: f64 = 520.0;
/// The JSON's share of [`SWEEP_MODE_BYTES`]: what a repeat of another result's sweep does not
/// write under `aerodynamic_roots: "onsets"` (its points are its source's).
const SWEEP_MODE_JSON_BYTES: f64 = 330.0;
/// The share of a certified model's points assumed to list their roots because the
/// certificate failed (docs/MODEL.md §5.9; measured: 17 of 65 on 7ad-like's Wagner
/// collective, beyond its divergence, 25 of 123 on HP-1).
const CERTIFICATE_FALLBACK_SHARE: f64 = 0.3;
/// One aerodynamic root in the sweep's compact JSON (measured 127 B on
/// hingeless-rotor-flutter, 2026-12-22).
const SWEEP_ROOT_BYTES: f64 = 125.0;
/// One mode at one rotor speed of a `modes` result (JSON, CSV row, plot).
const MODES_MODE_BYTES: f64 = 450.0;
/// One station point of a reported mode shape (measured: 342 MB for 60 speeds × 500 modes ×
/// 101 stations, 113 B; 120 keeps the estimate above the examples' shorter numbers' variations).
const SHAPE_POINT_BYTES: f64 = 120.0;
/// One sweep point's own fields besides its modes and roots (value, speeds, stability, the
/// least-damped root, the blade phase) in the JSON.
const SWEEP_POINT_BYTES: f64 = 330.0;
/// One onset record's own fields (speeds, frequency, threshold, content, the discretisation
/// check) besides its names, participation lists and work pairs.
const ONSET_BYTES: f64 = 2600.0;
/// Copies of each onset: the result's `onsets` and `first_onsets`, and the onsets listing.
const ONSET_COPIES: f64 = 3.0;
/// One mode's share in one of an onset's two participation lists, besides its name.
const PARTICIPATION_BYTES: f64 = 32.0;
/// One pair of modes in an onset's work pairs, besides the two names.
const WORK_PAIR_BYTES: f64 = 64.0;
/// One design variable's sensitivities in one mode record, besides its name.
const SENSITIVITY_BYTES: f64 = 90.0;
/// A generated mode name (`F1`, `T12`, `1st flap`) as a JSON string and a CSV field.
const GENERATED_NAME_BYTES: f64 = 12.0;
/// What every result holds whatever its size: the JSON's header fields, the CSV's header and
/// the picture's axes, labels and legend.
const RESULT_FIXED_BYTES: f64 = 16_000.0;
/// One frequency of one response curve (JSON, CSV, plot; measured 557 to 565 B on the
/// Figure 5 example and its variants, besides the fixed part).
const RESPONSE_POINT_BYTES: f64 = 620.0;
/// One output sample of a pitch step (eight series: JSON, CSV and plot).
const PITCH_STEP_SAMPLE_BYTES: f64 = 300.0;

/// A field that drives an estimate: its pointer in the document and the value it has there
/// (or would have by default).
#[derive(Debug, Clone, PartialEq)]
pub struct Driver {
    pub pointer: String,
    pub value: f64,
}

impl Driver {
    fn new(pointer: impl Into<String>, value: f64) -> Self {
        Self {
            pointer: pointer.into(),
            value,
        }
    }
}

/// What an accepted document will cost.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CostEstimate {
    /// Estimated computing time [s] on the reference machine.
    pub work_s: f64,
    pub work_drivers: Vec<Driver>,
    /// The longest single dense solve [s]: a run cannot be cancelled inside it.
    pub largest_solve_s: f64,
    pub solve_drivers: Vec<Driver>,
    /// Stored result, JSON + CSV + SVG [bytes].
    pub output_bytes: f64,
    pub output_drivers: Vec<Driver>,
}

/// The limits a service admits documents under.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostLimits {
    pub max_work_s: f64,
    pub max_solve_s: f64,
    pub max_output_bytes: f64,
}

impl CostLimits {
    /// Every exceeded limit as field errors at the fields that drive it, each stating the
    /// estimate and the limit.
    pub fn check(&self, estimate: &CostEstimate) -> Result<(), ValidationErrors> {
        let mut errors = Vec::new();
        let mut exceed = |drivers: &[Driver], what: String| {
            let fields: Vec<&str> = drivers.iter().map(|d| d.pointer.as_str()).collect();
            for d in drivers {
                errors.push(FieldError {
                    pointer: d.pointer.clone(),
                    message: format!(
                        "{what}; this field ({}) drives it together with {}",
                        shown(d.value),
                        others(&fields, &d.pointer)
                    ),
                });
            }
        };
        if estimate.work_s > self.max_work_s {
            exceed(
                &estimate.work_drivers,
                format!(
                    "estimated computing time {} s exceeds the limit of {} s",
                    shown(estimate.work_s),
                    shown(self.max_work_s)
                ),
            );
        }
        if estimate.largest_solve_s > self.max_solve_s {
            exceed(
                &estimate.solve_drivers,
                format!(
                    "one dense eigen-solve of this model is estimated at {} s, above the limit \
                     of {} s (a run cannot be cancelled inside one solve)",
                    shown(estimate.largest_solve_s),
                    shown(self.max_solve_s)
                ),
            );
        }
        if estimate.output_bytes > self.max_output_bytes {
            exceed(
                &estimate.output_drivers,
                format!(
                    "the estimated result of {} bytes exceeds the limit of {} bytes",
                    shown(estimate.output_bytes),
                    shown(self.max_output_bytes)
                ),
            );
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(ValidationErrors(errors))
        }
    }
}

/// A number as people read it: integers plainly, others to three significant digits.
fn shown(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.0}")
    } else if x.abs() >= 1e5 || x.abs() < 1e-2 {
        format!("{x:.2e}")
    } else {
        format!("{x:.3}")
    }
}

fn others(fields: &[&str], this: &str) -> String {
    let rest: Vec<&str> = fields.iter().copied().filter(|f| *f != this).collect();
    if rest.is_empty() {
        "nothing else".to_string()
    } else {
        rest.join(", ")
    }
}

/// The structural side of a blade: its beam size (0 when no beam is solved), retained modes and
/// the stations a mode shape is reported at, with the pointers of the fields that set them.
struct BladeSize {
    beam_dof: f64,
    elements: f64,
    modes: f64,
    shape_stations: f64,
    beam_drivers: Vec<Driver>,
    mode_driver: Driver,
}

fn blade_size(blade: &BladeDefinition, at: &str) -> BladeSize {
    match blade {
        BladeDefinition::Distributed(b) => BladeSize {
            beam_dof: BEAM_DOF_PER_ELEMENT * b.element_count as f64,
            elements: b.element_count as f64,
            modes: b.mode_count as f64,
            shape_stations: b.element_count as f64 + 1.0,
            beam_drivers: vec![Driver::new(
                format!("{at}/element_count"),
                b.element_count as f64,
            )],
            mode_driver: Driver::new(format!("{at}/mode_count"), b.mode_count as f64),
        },
        BladeDefinition::Modal(b) => BladeSize {
            beam_dof: 0.0,
            elements: 0.0,
            modes: b.modes.len() as f64,
            shape_stations: b.stations.len() as f64,
            beam_drivers: Vec::new(),
            mode_driver: Driver::new(format!("{at}/modes"), b.modes.len() as f64),
        },
        BladeDefinition::TypicalSection(_) => BladeSize {
            beam_dof: 0.0,
            elements: 0.0,
            modes: 2.0,
            shape_stations: 1.0,
            beam_drivers: Vec::new(),
            mode_driver: Driver::new(at.to_string(), 2.0),
        },
    }
}

/// A string's bytes as a JSON string (quotes and escapes) and as a CSV field (quoted, quotes
/// doubled), the two forms every record stores it in.
fn copied_bytes(text: &str) -> f64 {
    let quotes = text.chars().filter(|&c| c == '"').count();
    let backslashes = text.chars().filter(|&c| c == '\\').count();
    let json = text.len() + 2 + quotes + backslashes;
    let csv = text.len() + 2 + quotes;
    (json + csv) as f64
}

/// The mean bytes of one copy of a mode's name in a record (its JSON string and CSV field): the
/// user's names of a modal blade, counted as given; generated names otherwise.
fn mode_name_bytes(blade: &BladeDefinition) -> f64 {
    match blade {
        BladeDefinition::Modal(b) if !b.modes.is_empty() => {
            let total: f64 = b
                .modes
                .iter()
                .map(|m| m.name.as_deref().map_or(GENERATED_NAME_BYTES, copied_bytes))
                .sum();
            total / b.modes.len() as f64
        }
        _ => GENERATED_NAME_BYTES,
    }
}

fn beam_solve_s(dof: f64) -> f64 {
    BEAM_SOLVE_S_PER_N3 * dof.powi(3)
}

fn system_solve_s(dimension: f64, strips: f64) -> f64 {
    SYSTEM_SOLVE_S_PER_STRIP * strips + SYSTEM_SOLVE_S_PER_N3 * dimension.powi(3)
}

/// Whether a rotor point of `model` iterates each mode on its own (Wagner++'s periodicity
/// factor, Loewy's frequency) rather than solving once.
fn iterates_per_mode(model: AeroModel) -> bool {
    model.has_periodicity() || model.has_returning_wake()
}

/// Aerodynamic states of one strip under `model`.
fn strip_states(model: AeroModel, on_rotor: bool) -> f64 {
    let wagner = match model {
        AeroModel::QuasiSteady => 0.0,
        _ => 2.0,
    };
    wagner
        + if on_rotor && model.has_inflow() {
            1.0
        } else {
            0.0
        }
}

/// The size of the first-order aeroelastic system of each of a sweep's models, as the estimate
/// counts it: 2·modes + strips·(states per strip).
pub fn sweep_system_dimensions(a: &FlutterSweep) -> Vec<(AeroModel, usize)> {
    let on_rotor = a.rotor.is_some();
    let Some(blade) = a.rotor.as_ref().map(|r| &r.blade).or(a.blade.as_ref()) else {
        return Vec::new();
    };
    let size = blade_size(blade, "");
    a.models()
        .into_iter()
        .map(|m| {
            let n = 2.0 * size.modes + a.strip_count() as f64 * strip_states(m, on_rotor);
            (m, n as usize)
        })
        .collect()
}

fn sweep_cost(a: &FlutterSweep) -> CostEstimate {
    let on_rotor = a.rotor.is_some();
    let (blade, at) = match (&a.rotor, &a.blade) {
        (Some(r), _) => (&r.blade, "/rotor/blade"),
        (None, Some(b)) => (b, "/blade"),
        (None, None) => return CostEstimate::default(),
    };
    let size = blade_size(blade, at);
    let points = a.sweep.count as f64;
    let strips = a.strip_count() as f64;
    let models = a.models();
    let iterations = a.periodicity.max_iterations as f64;
    let bisections = (1e4 / (points - 1.0).max(1.0)).log2().max(1.0);
    let beam_solve = beam_solve_s(size.beam_dof);
    let beam = beam_solve + BEAM_MODEL_S_PER_ELEMENT * size.elements;

    // A point of `model` with `modes` modes and `strips` strips: (one system solve, the point's
    // system solves in all).
    // Dense solves per mode of a Wagner++ point: under `dense` each iteration is one; under
    // `fast` (Newton on the reduced problem) they cost a small fraction of one.
    let periodicity_iterations = match a.solver {
        Solver::Dense => (DENSE_PERIODICITY_ITERATION_SHARE * iterations).max(1.0),
        Solver::Fast => PERIODICITY_ITERATION_SHARE * iterations,
    };
    // Under `fast` Wagner++'s system at P = 1 is found already solved when Wagner and Wagner+
    // are solved too (Wagner+'s on the collective, Wagner's off it:
    // crate::aeroelastic::problem::solution_cache); otherwise it is a solve of its own.
    // Loewy's system at ω = 0 is Wagner's, found solved in the same way.
    let shares_at_one = |model: AeroModel| {
        a.solver == Solver::Fast
            && models.contains(&AeroModel::Wagner)
            && (model.has_returning_wake() || models.contains(&AeroModel::WagnerInflow))
    };
    let point_of = |model: AeroModel, modes: f64, strips: f64| {
        let dimension = 2.0 * modes + strips * strip_states(model, on_rotor);
        let solve = system_solve_s(dimension, strips);
        let per_point = if on_rotor && iterates_per_mode(model) {
            modes * periodicity_iterations + if shares_at_one(model) { 0.0 } else { 1.0 }
        } else {
            1.0
        };
        (solve, per_point * solve)
    };
    // the discretisation check's variants: (modes, strips) of each
    let mut variants = Vec::new();
    if a.discretisation_check {
        variants.push((size.modes, 2.0 * strips));
        if matches!(blade, BladeDefinition::Distributed(_)) {
            // the check's 4 more modes and the refinement's first further step of 4
            // (crate::analysis::flutter_sweep::discretisation), counted as if every onset
            // needed it; its second step, which no shipped example needs, is not counted
            for step in 1..=2 {
                variants.push((size.modes + (step * EXTRA_MODES) as f64, strips));
            }
        }
    }

    let mut work_s = 0.0;
    let mut largest_system = 0.0f64;
    // whether the largest system is a check variant's (twice the strips, more modes)
    let mut largest_in_check = false;
    // Inter-blade phase indices: each is a sweep of its own of the models newly solved there.
    let per_phase = a.solved_models_per_phase();
    let solved: Vec<AeroModel> = per_phase.iter().flatten().copied().collect();
    for &model in &solved {
        let (solve, point_s) = point_of(model, size.modes, strips);
        if solve > largest_system {
            largest_system = solve;
            largest_in_check = false;
        }
        let refinement = ASSUMED_CROSSINGS_PER_MODEL * bisections * (beam + point_s);
        // the track naming re-evaluates the reference point's structure once per model
        work_s += points * point_s + IDENTIFICATION_SOLVES * solve + refinement + beam;
        for &(modes, strips) in &variants {
            let (solve, point_s) = point_of(model, modes, strips);
            if solve > largest_system {
                largest_system = solve;
                largest_in_check = true;
            }
            let marched = ASSUMED_CHECK_MARCH_STEPS + bisections;
            work_s += ASSUMED_CHECKED_ONSETS_PER_MODEL
                * (IDENTIFICATION_SOLVES * solve + beam + marched * (beam + point_s));
        }
    }
    // the points are set up once for every index (PreparedBladeProblem::at_phase shares the
    // modal model at each rotor speed)
    let solving_phases = per_phase.iter().filter(|m| !m.is_empty()).count() as f64;
    work_s += points * beam;
    let variables = a.design_variables.as_ref().map_or(0, Vec::len) as f64;
    if variables > 0.0 {
        // a setup: the beam, and the trim and strips (counted as a solve's per-strip part)
        let setup = beam + SYSTEM_SOLVE_S_PER_STRIP * strips;
        work_s += solving_phases * points * 2.0 * variables * setup;
        // only the models solved at an index are differentiated there (a reused or copied
        // model carries its source's sensitivities)
        for &model in &solved {
            let (solve, _) = point_of(model, size.modes, strips);
            work_s += points * solve
                + ASSUMED_CROSSINGS_PER_MODEL * ((2.0 * variables + 3.0) * setup + solve);
        }
    }
    work_s *= RELEASE_CPU_S_PER_MODEL_S;

    let model_count = models.len() as f64;
    // the stored points: every requested model at every index
    let reported_count = model_count * per_phase.len() as f64;
    // The listed aerodynamic roots, one per aerodynamic state (an index n != 0 has no inflow
    // state). Under "all" every stored point lists them, a result that reuses another's
    // solves included. Under "onsets" only the results solved at their index do (a repeat of
    // the same system lists none, docs/MODEL.md §5.9), at the first and last points, both
    // ends of each assumed crossing's bracket and, for a model the fast solver certifies,
    // the share of points whose certificate is assumed to fail.
    let phases = a.blade_phases();
    let index_of = |k: usize| phases.get(k).copied();
    let roots: f64 = match a.aerodynamic_roots {
        AerodynamicRoots::All => {
            let inflow_at: Vec<bool> = if phases.is_empty() {
                vec![on_rotor]
            } else {
                phases.iter().map(|&n| on_rotor && n == 0).collect()
            };
            points
                * inflow_at
                    .iter()
                    .flat_map(|&inflow| {
                        models
                            .iter()
                            .map(move |&m| strips * strip_states(m, inflow))
                    })
                    .sum::<f64>()
        }
        AerodynamicRoots::Onsets => per_phase
            .iter()
            .enumerate()
            .flat_map(|(k, solved)| {
                let inflow = on_rotor && index_of(k).is_none_or(|n| n == 0);
                solved.iter().map(move |&m| {
                    let certified = a.solver == Solver::Fast && !(on_rotor && iterates_per_mode(m));
                    let share = if certified {
                        CERTIFICATE_FALLBACK_SHARE
                    } else {
                        0.0
                    };
                    let listed =
                        (2.0 + 2.0 * ASSUMED_CROSSINGS_PER_MODEL + share * points).min(points);
                    listed * strips * strip_states(m, inflow)
                })
            })
            .sum(),
    };
    let models_driver = Driver::new("/aero_models", model_count);
    let points_driver = Driver::new("/sweep/count", points);
    let strips_driver = Driver::new("/strip_count", strips);
    let iterations_driver = Driver::new("/periodicity/max_iterations", iterations);
    let periodic = on_rotor && models.iter().any(|&m| iterates_per_mode(m));

    let mut work_drivers = vec![points_driver.clone(), models_driver.clone()];
    if a.blade_phases().len() > 1 {
        work_drivers.push(Driver::new("/blade_phases", a.blade_phases().len() as f64));
    }
    work_drivers.push(size.mode_driver.clone());
    work_drivers.push(strips_driver.clone());
    work_drivers.extend(size.beam_drivers.iter().cloned());
    if periodic {
        work_drivers.push(iterations_driver);
    }
    if !variants.is_empty() {
        work_drivers.push(Driver::new("/discretisation_check", 1.0));
    }
    if variables > 0.0 {
        work_drivers.push(Driver::new("/design_variables", variables));
    }
    let (largest_solve_s, solve_drivers) = if beam_solve >= largest_system {
        (beam_solve, size.beam_drivers.clone())
    } else {
        let mut drivers = vec![size.mode_driver.clone(), strips_driver];
        if largest_in_check {
            drivers.push(Driver::new("/discretisation_check", 1.0));
        }
        (largest_system, drivers)
    };
    // every copy of a user's string: the mode names in each mode record and CSV row, the
    // least-damped root and each onset, and the design variables' names in each sensitivity
    let name = mode_name_bytes(blade);
    let variable_names: f64 = a
        .design_variables
        .iter()
        .flatten()
        .map(|v| SENSITIVITY_BYTES + copied_bytes(&v.name))
        .sum();
    let mode_record = SWEEP_MODE_BYTES + name + variable_names;
    let point = SWEEP_POINT_BYTES + name + size.modes * mode_record;
    // A repeat's point under "onsets": its CSV rows and plot lines (the sensitivities counted
    // as in a record), no JSON record.
    let repeated_point =
        size.modes * (SWEEP_MODE_BYTES - SWEEP_MODE_JSON_BYTES + name + variable_names);
    let solved_count = per_phase.iter().map(Vec::len).sum::<usize>() as f64;
    let point_bytes = match a.aerodynamic_roots {
        AerodynamicRoots::All => reported_count * point,
        AerodynamicRoots::Onsets => {
            solved_count * point + (reported_count - solved_count).max(0.0) * repeated_point
        }
    };
    let pairs = size.modes * (size.modes + 1.0) / 2.0;
    // mode, tracked_mode and coupled_with
    let onset = ONSET_BYTES
        + 3.0 * name
        + 2.0 * size.modes * (PARTICIPATION_BYTES + name)
        + pairs * (WORK_PAIR_BYTES + 2.0 * name);
    let onsets = ASSUMED_CROSSINGS_PER_MODEL * reported_count;
    let output_bytes = RESULT_FIXED_BYTES
        + points * point_bytes
        + roots * SWEEP_ROOT_BYTES
        + onsets * ONSET_COPIES * onset;
    CostEstimate {
        work_s,
        work_drivers,
        largest_solve_s,
        solve_drivers,
        output_bytes,
        output_drivers: vec![points_driver, models_driver, size.mode_driver],
    }
}

fn modes_cost(a: &Modes) -> CostEstimate {
    let size = blade_size(&a.blade, "/blade");
    let speeds = a.rotor_speeds.raw().len() as f64;
    let speeds_driver = Driver::new(
        if a.rotor_speeds.values.is_some() {
            "/rotor_speeds/values"
        } else {
            "/rotor_speeds/count"
        },
        speeds,
    );
    let beam_solve = beam_solve_s(size.beam_dof);
    let beam = beam_solve + BEAM_MODEL_S_PER_ELEMENT * size.elements;
    // a modal blade's or a section's model is assembled, not solved: microseconds per mode²
    let assembly = 1e-7 * size.modes * size.modes;
    let shape = if a.mode_shapes {
        size.shape_stations * SHAPE_POINT_BYTES
    } else {
        0.0
    };
    let mut output_drivers = vec![speeds_driver.clone(), size.mode_driver.clone()];
    if a.mode_shapes {
        output_drivers.push(Driver::new("/mode_shapes", 1.0));
        output_drivers.extend(size.beam_drivers.iter().cloned());
    }
    let mut work_drivers = vec![speeds_driver];
    work_drivers.extend(size.beam_drivers.iter().cloned());
    CostEstimate {
        work_s: speeds * (beam + assembly),
        work_drivers,
        largest_solve_s: beam_solve,
        solve_drivers: size.beam_drivers.clone(),
        output_bytes: RESULT_FIXED_BYTES
            + speeds * size.modes * (MODES_MODE_BYTES + mode_name_bytes(&a.blade) + shape),
        output_drivers,
    }
}

/// The cost of a parsed, valid document.
pub fn estimate(document: &AnalysisDocument) -> CostEstimate {
    match document {
        AnalysisDocument::FlutterSweep(a) => sweep_cost(a),
        AnalysisDocument::Modes(a) => modes_cost(a),
        AnalysisDocument::Calibration(a) => a.cost_estimate(),
        AnalysisDocument::FrequencyResponse(a) => {
            let points = document.point_count() as f64;
            let models = a.models().len() as f64;
            // the curves: one per model, Theodorsen's, and Loewy's on a rotor strip
            let curves = models + 1.0 + if a.rotor_strip.is_some() { 1.0 } else { 0.0 };
            let drivers = vec![
                Driver::new("/frequencies", points),
                Driver::new("/aero_models", models),
            ];
            CostEstimate {
                work_s: points * models * RESPONSE_S_PER_EVALUATION,
                work_drivers: drivers.clone(),
                largest_solve_s: 0.0,
                solve_drivers: Vec::new(),
                output_bytes: RESULT_FIXED_BYTES + points * curves * RESPONSE_POINT_BYTES,
                output_drivers: drivers,
            }
        }
        AnalysisDocument::PitchStep(a) => CostEstimate {
            work_s: PITCH_STEP_MAX_S,
            work_drivers: vec![Driver::new("/duration_s", a.duration_s.unwrap_or(0.0))],
            largest_solve_s: 0.0,
            solve_drivers: Vec::new(),
            output_bytes: RESULT_FIXED_BYTES + a.output_samples as f64 * PITCH_STEP_SAMPLE_BYTES,
            output_drivers: vec![Driver::new("/output_samples", a.output_samples as f64)],
        },
    }
}
