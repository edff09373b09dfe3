//! The eigen-sweep and its instabilities (MODEL.md §5, issue 9): at each value of the sweep
//! parameter the point is set up once (structure, trim) and solved for every aerodynamic
//! model; modes are tracked from point to point, and every root of every point is classified
//! ([`super::classification`]). Three kinds of event are found between neighbouring points
//! and refined on the parameter until the bracket is narrower than the tolerance (by bisection
//! under [`Solver::Dense`]; a tracked mode's crossing by safeguarded Illinois steps on its
//! damping under [`Solver::Fast`], [`Illinois`]):
//!
//! - a tracked structural mode's damping ratio crosses the threshold (0 by default) at a
//!   non-zero frequency: **flutter** (bisection on the mode's damping margin, tracking from
//!   the bracket's stable end);
//! - the number of real roots with Re s > σ_0 changes (tracked or not): **divergence** when
//!   the crossing root has structural participation, otherwise **aerodynamic**;
//! - the number of unstable oscillatory roots that no structural mode is joined to changes:
//!   **aerodynamic**.
//!
//! A tracked mode's crossing that ends on a real root is the same event as the real-root
//! count's and is reported once, by the count. A point that is already unstable at the start
//! of the sweep gives an onset there, flagged `from_sweep_start`. Each onset is described by
//! its eigenvector ([`super::work`]): the work table that names `coupled_with`, the modal
//! participation and the physical content. Cancellation is checked before every eigen-solve.
//!
//! Each point's solve ([`solve_point`]: one model, one system) is a function of the point
//! alone, so that it can be called once per system variant; it returns what it cost
//! ([`SolveCounts`]), summed per model into [`ModelSweep::solves`]. [`Solver`] says how the
//! structural modes are solved; both solvers account for every root of the same dense solve.
//! Wagner++'s untracked structural roots, judged at their own periodicity factor, follow
//! that factor by dense re-solves under [`Solver::Dense`] and by Newton on T(s; P) under
//! [`Solver::Fast`] (dense again where a Newton check fails).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::classification::{
    CountedRoots, DIVERGENCE_PARTICIPATION, InstabilityKind, Root, UnstableCounts, is_real,
    kind_of, neutral_bound, verdict_damping_ratio,
};
use super::periodicity::{JUMP_BOUND, counted_newton_value, track_fast};
use super::reduced::{NewtonOptions, ReducedSystem, Start, newton_root, system_norm_frobenius};
use super::setup::{PointSetup, RotorContext, SweepParameter, SweepProblem};
use super::tracking::{self, SolveCounts, TrackedMode, identify, track};
use super::work::{self, PairWork};
use crate::aero::AeroModel;
use crate::analysis::RunControl;
use crate::error::AnalysisError;
use crate::structure::{ModalModel, ModeContent};

/// Damping-ratio margins smaller than this are neutral, neither stable nor unstable.
const NEUTRAL_MARGIN: f64 = 1e-9;

/// Bisection steps after which a bracket is accepted whatever its width.
const MAX_BISECTIONS: usize = 60;

/// How each point's structural modes are solved (issue 11).
///
/// - `Dense`: every Wagner++ periodicity iteration of every mode re-solves the whole
///   eigenproblem of A(P) (Hessenberg, Schur QR, vectors): the reference path.
/// - `Fast`: one dense solve per point and distinct system (crate::aeroelastic::solution_cache:
///   Wagner++'s system at P = 1 is Wagner+'s on the collective and Wagner's off it, found
///   solved when those models are in the sweep; the system at P = 1 gives every root
///   and each mode's start vector); each mode's periodicity iteration by Newton on the
///   reduced problem T(s; P)·q = 0 (n × n, crate::aeroelastic::reduced) from the previous
///   point's root, checked by a jump bound, the full system's residual, join and uniqueness,
///   with a counted dense fallback ([`super::periodicity`]). Models without periodicity
///   are solved identically on both paths (one dense solve is their floor).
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
pub enum Solver {
    Dense,
    #[default]
    Fast,
}

impl Solver {
    pub fn name(self) -> &'static str {
        match self {
            Solver::Dense => "dense",
            Solver::Fast => "fast",
        }
    }
}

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
}

/// All tracked modes and every root at one sweep point, for one aerodynamic model.
#[derive(Debug, Clone)]
pub struct PointResult {
    pub value: f64,
    pub rotor_speed_rad_s: Option<f64>,
    pub modes: Vec<TrackedMode>,
    /// Every root of the system (for Wagner++ at P = 1), marked whether it is tracked.
    pub roots: Vec<Root>,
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
    /// The tracked mode, or for a counted root the in-vacuo mode with the largest modal
    /// amplitude in it.
    pub mode: String,
    /// Modes by their share of the unstable eigenvector's modal energy, largest first.
    pub participation: Vec<(String, f64)>,
    /// Modes by their share of mass-normalised modal amplitude, largest first.
    pub amplitude_participation: Vec<(String, f64)>,
    /// The aerodynamic work per cycle by pairs of modes, largest destabilising first.
    pub work_pairs: Vec<NamedPairWork>,
    /// The pair doing most destabilising work (see [`work::coupling_name`]).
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
    /// ([`damping_jump`]); false for a counted event and an onset at the sweep's start.
    pub damping_jump: bool,
    /// The damping ratio the crossing is of: the sweep's threshold, or 0 for a tracked mode
    /// growing beyond the neutral bound under a negative threshold.
    pub damping_threshold: f64,
}

/// Smallest distance of a refined bracket's end from the threshold (in damping ratio) that can
/// mark a jump ([`damping_jump`]): below it an end is at the threshold whatever the slope.
pub const JUMP_DAMPING_RATIO: f64 = 0.005;

/// How many times the sweep grid's own slope may carry an end of the refined bracket away
/// from the threshold before the crossing is a jump ([`damping_jump`]).
pub const JUMP_SLOPE_FACTOR: f64 = 10.0;

/// Whether a tracked mode's refined crossing is a jump of its damping rather than a smooth
/// zero. A smooth crossing refined to a bracket of `width` ends within about |dζ/dΩ|·width of
/// the threshold on both sides; the grid bracket's secant slope
/// |m_b − m_a|/(b − a) stands for |dζ/dΩ| (it includes a soft mode's steep but smooth
/// change). The crossing is a jump when either end's margin exceeds both
/// [`JUMP_SLOPE_FACTOR`] times that slope times the width and [`JUMP_DAMPING_RATIO`]: the
/// mode's branch ends inside the bracket (measured: Wagner++ at n ≠ 0 near Loewy's wake
/// resonance ν = n, where the wake iteration has no fixed point and the frequency jumps), and
/// where in the bracket the jump is found depends on how the bracket was narrowed. A
/// refinement stopped by [`MAX_BISECTIONS`] has a wide bracket and is not flagged by this.
/// `grid` is the grid bracket ((a, m_a), (b, m_b)), `ends` the final one.
pub fn damping_jump(grid: ((f64, f64), (f64, f64)), ends: ((f64, f64), (f64, f64))) -> bool {
    let ((a, m_a), (b, m_b)) = grid;
    let ((lo, m_lo), (hi, m_hi)) = ends;
    let slope = (m_b - m_a).abs() / (b - a).abs().max(f64::MIN_POSITIVE);
    let smooth = (JUMP_SLOPE_FACTOR * slope * (hi - lo).abs()).max(JUMP_DAMPING_RATIO);
    m_lo.abs().max(m_hi.abs()) > smooth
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

pub(crate) struct Evaluated {
    pub(crate) setup: PointSetup,
    pub(crate) basis: DMatrix<f64>,
}

pub(crate) fn evaluate(problem: &dyn SweepProblem, value: f64) -> Result<Evaluated, AnalysisError> {
    let setup = problem.setup_at(value)?;
    let basis = setup.shape_basis();
    Ok(Evaluated { setup, basis })
}

/// The neutral bound of a point setup.
pub(crate) fn bound_of(setup: &PointSetup) -> f64 {
    neutral_bound(
        &setup.structure,
        setup.rotor.map_or(0.0, |r| r.rotor_speed_rad_s),
    )
}

/// Tracks `previous` into `point` (identifying first when there is no previous).
pub(crate) fn solve_point(
    point: &Evaluated,
    model: AeroModel,
    previous: Option<&[TrackedMode]>,
    settings: &SweepSettings,
    control: &RunControl,
) -> Result<PointResult, AnalysisError> {
    let identified;
    let mut solves = SolveCounts::default();
    let previous = match previous {
        Some(p) => p,
        None => {
            let (modes, _, counts) = identify(
                &point.setup,
                &point.basis,
                model,
                settings.identification_steps,
                control,
            )?;
            solves += counts;
            identified = modes;
            &identified
        }
    };
    let tracker = match settings.solver {
        Solver::Dense => track,
        Solver::Fast => track_fast,
    };
    let (modes, roots, counts) = tracker(
        &point.setup,
        &point.basis,
        model,
        previous,
        settings.periodicity_tolerance,
        settings.max_periodicity_iterations,
        control,
    )?;
    solves += counts;
    let roots = roots
        .into_iter()
        .map(|r| {
            own_periodicity(point, model, r, settings, control, false).map(|(r, _, n)| {
                solves += n;
                r
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PointResult {
        value: point.setup.value,
        rotor_speed_rad_s: point.setup.rotor.map(|r| r.rotor_speed_rad_s),
        modes,
        roots,
        neutral_bound: bound_of(&point.setup),
        solves,
    })
}

/// The solution a root judged at its own periodicity factor is in, with that factor.
type OwnSolution = (tracking::Solution, f64);

/// Whether Wagner++ judges `r` at its own periodicity factor: an oscillatory root that no
/// mode is joined to but that has a structural part (π ≥ [`DIVERGENCE_PARTICIPATION`]) is the
/// blade moving at its own frequency ω, so its wake sees P(ω) = cos(2πω/(N_bΩ)) as a tracked
/// mode's does. Real roots keep P(0) = 1, their own; so do oscillatory roots with (almost) no
/// structural part: those are the inflow and lift-deficiency states themselves, and at a
/// negative P the inflow state's own feedback turns positive and would show a spurious
/// unstable root (see [`tracking::track`]).
fn needs_own_periodicity(point: &Evaluated, model: AeroModel, r: &Root) -> bool {
    model.has_periodicity()
        && point.setup.rotor.is_some()
        && !r.tracked
        && !is_real(r.value, bound_of(&point.setup))
        && r.structural_participation >= DIVERGENCE_PARTICIPATION
}

/// Root `r` of the P = 1 system of `point` moved to its own periodicity factor (when
/// [`needs_own_periodicity`]): P iterated at the root's damped frequency, following the
/// nearest eigenvalue, until the frequency changes by less than the sweep's periodicity
/// tolerance. Returns the root, when it moved the solution it is in with its P, and the
/// solves spent. Under [`Solver::Fast`] on the collective, when the solution is not wanted
/// (`with_solution` false: the sweep's points), the iteration runs by Newton on the reduced
/// problem T(s; P) ([`own_periodicity_newton`]); a failed check falls back to the dense
/// iteration and is counted in [`SolveCounts::fallbacks`].
fn own_periodicity(
    point: &Evaluated,
    model: AeroModel,
    r: Root,
    settings: &SweepSettings,
    control: &RunControl,
    with_solution: bool,
) -> Result<(Root, Option<OwnSolution>, SolveCounts), AnalysisError> {
    let mut counts = SolveCounts::default();
    let Some(rotor) = point
        .setup
        .rotor
        .filter(|_| needs_own_periodicity(point, model, &r))
    else {
        return Ok((r, None, counts));
    };
    let s_ref = tracking::reference_scale(&point.setup);
    // The fast solver on the collective: the same iteration by Newton on T(s; P), each
    // factor's root from the last (the dense iteration below when a check fails). The
    // solution the root is in is then not formed: the sweep's points do not need it.
    if settings.solver == Solver::Fast && rotor.drives_uniform_inflow() && !with_solution {
        if let Some(root) = own_periodicity_newton(point, model, &r, rotor, settings, &mut counts)?
        {
            return Ok((root, None, counts));
        }
        counts.fallbacks += 1;
    }
    let mut root = r;
    let mut found = None;
    for _ in 0..settings.max_periodicity_iterations.max(1) {
        control.checkpoint()?;
        let omega = root.value.im;
        let p = rotor.periodicity_factor(omega);
        // The fast solver shares identical systems: off the collective P does not act (no
        // inflow state), so every factor's system is the P = 1 one already solved.
        let solution = match settings.solver {
            Solver::Fast => {
                let (solution, cost) =
                    tracking::solve_shared(&point.setup, &point.basis, model, p)?;
                counts += cost;
                solution
            }
            Solver::Dense => {
                counts.dense += 1;
                tracking::solve(&point.setup, &point.basis, model, p, 1.0)?
            }
        };
        let Some(j) = (0..solution.pairs.len()).min_by(|&x, &y| {
            let d = |k: usize| (solution.pairs[k].value - root.value).norm();
            d(x).total_cmp(&d(y))
        }) else {
            break;
        };
        let pair = &solution.pairs[j];
        root = Root {
            value: pair.value,
            structural_participation: pair.leading_participation,
            tracked: false,
        };
        let converged = (pair.value.im - omega).abs()
            <= settings.periodicity_tolerance * pair.value.im.abs().max(s_ref);
        found = Some((solution, p));
        if converged {
            break;
        }
    }
    Ok((root, found, counts))
}

/// [`own_periodicity`]'s iteration by Newton on the reduced problem T(s; P) (the fast solver,
/// on the collective, where P enters the strips' inflow alone: crate::aeroelastic::periodicity):
/// the same sequence P_i = factor(ω_i), each root of A(P_i) by Newton from the last one
/// (within [`JUMP_BOUND`] of it) where the dense iteration takes the nearest eigenvalue of a
/// dense solve, ended by the same test; the last root's full vectors, participation and
/// full-system residual by [`newton_root`]. `None` when a Newton solve fails a check: the
/// caller iterates densely and counts a fallback.
fn own_periodicity_newton(
    point: &Evaluated,
    model: AeroModel,
    r: &Root,
    rotor: RotorContext,
    settings: &SweepSettings,
    counts: &mut SolveCounts,
) -> Result<Option<Root>, AnalysisError> {
    let setup = &point.setup;
    let s_ref = tracking::reference_scale(setup);
    let reduced = |p: f64| ReducedSystem::new(&setup.structure, &setup.strips_for(model, p), 1.0);
    let options = NewtonOptions {
        max_distance: Some(JUMP_BOUND * r.value.norm().max(s_ref)),
        ..NewtonOptions::default()
    };
    // The root's modal vector at P = 1 (where the dense solve found it): one step of inverse
    // iteration on T next to the root.
    let Some(mut q) = null_vector(&reduced(1.0)?, r.value, s_ref) else {
        return Ok(None);
    };
    let mut s = r.value;
    let mut last = None;
    for _ in 0..settings.max_periodicity_iterations.max(1) {
        let omega = s.im;
        let sys = reduced(rotor.periodicity_factor(omega))?;
        let Some((value, modal)) = counted_newton_value(&sys, s, &q, &options, counts) else {
            return Ok(None);
        };
        (s, q) = (value, modal);
        let converged =
            (s.im - omega).abs() <= settings.periodicity_tolerance * s.im.abs().max(s_ref);
        last = Some(sys);
        if converged {
            break;
        }
    }
    let Some(sys) = last else {
        return Ok(None);
    };
    let Ok(norm) = system_norm_frobenius(&sys) else {
        return Ok(None);
    };
    let start = Start {
        value: s,
        vector: q,
    };
    Ok(match newton_root(&sys, &start, None, &options, norm) {
        Ok(root) => {
            counts.lu += root.steps;
            Some(Root {
                value: root.value,
                structural_participation: root.structural_participation,
                tracked: false,
            })
        }
        Err(failure) => {
            counts.lu += failure.steps;
            None
        }
    })
}

/// An approximate null vector of T(s) at (or next to) a root s: one inverse-iteration step
/// from a vector of ones, T shifted by a relative 1e-10 so that its LU exists; `None` if it
/// breaks down.
fn null_vector(sys: &ReducedSystem, s: Complex64, s_ref: f64) -> Option<Vec<Complex64>> {
    use faer::linalg::solvers::Solve;
    let n = sys.mode_count;
    let ones = vec![Complex64::new(1.0, 0.0); n];
    let shifted = s + Complex64::new(1e-10 * s.norm().max(s_ref), 0.0);
    let (t, _) = sys.t_and_slope_times(shifted, &ones).ok()?;
    let column = faer::Mat::from_fn(n, 1, |i, _| ones[i]);
    let z = t.partial_piv_lu().solve(&column);
    let norm = z.norm_l2();
    (norm.is_finite() && norm > 0.0).then(|| (0..n).map(|i| z[(i, 0)] / norm).collect())
}

/// Runs the sweep; progress counts points × models.
pub fn run_sweep(
    problem: &dyn SweepProblem,
    settings: &SweepSettings,
    control: &RunControl,
) -> Result<SweepResult, AnalysisError> {
    let values = &settings.values;
    let total = (values.len() * settings.models.len()) as u64;
    let mut sweeps: Vec<ModelSweep> = settings
        .models
        .iter()
        .map(|&model| ModelSweep {
            model,
            points: Vec::with_capacity(values.len()),
            solves: SolveCounts::default(),
            system_dimension: 0,
        })
        .collect();
    let mut done = 0;
    for &value in values {
        control.checkpoint()?;
        let point = evaluate(problem, value)?;
        for sweep in &mut sweeps {
            sweep.system_dimension = 2 * point.setup.structure.mode_count()
                + point
                    .setup
                    .strips_for(sweep.model, 1.0)
                    .iter()
                    .map(|s| s.model.state_space().n_states)
                    .sum::<usize>();
            let previous = sweep.points.last().map(|p| p.modes.as_slice());
            let result = solve_point(&point, sweep.model, previous, settings, control)?;
            sweep.solves += result.solves;
            sweep.points.push(result);
            done += 1;
            control.progress(done, total);
        }
    }
    let reference = reference_point(problem.parameter(), values);
    for sweep in &mut sweeps {
        name_by_content(sweep, reference, problem)?;
    }
    let mut crossings = Vec::new();
    for sweep in &mut sweeps {
        let mut counts = SolveCounts::default();
        crossings.extend(find_crossings(
            problem,
            settings,
            sweep,
            control,
            &mut counts,
        )?);
        sweep.solves += counts;
    }
    crossings.sort_by(|x, y| x.value.total_cmp(&y.value));
    Ok(SweepResult {
        parameter: problem.parameter(),
        models: sweeps,
        crossings,
    })
}

/// Every crossing of one model's sweep, refined.
fn find_crossings(
    problem: &dyn SweepProblem,
    settings: &SweepSettings,
    sweep: &ModelSweep,
    control: &RunControl,
    counts: &mut SolveCounts,
) -> Result<Vec<Crossing>, AnalysisError> {
    let mut crossings = Vec::new();
    let model = sweep.model;
    let Some(first) = sweep.points.first() else {
        return Ok(crossings);
    };
    // The damping ratios a tracked mode's crossing is looked for at: the user's threshold
    // and, when that is negative, 0 as well, so that a mode growing beyond the neutral bound
    // is an instability whatever the threshold (a threshold of -0.02 would otherwise hide
    // HP-1's flutter from 2.1704 to 2.208).
    let mut thresholds = vec![settings.damping_threshold];
    if settings.damping_threshold < 0.0 {
        thresholds.push(0.0);
    }
    // Unstable from the start: the onset lies at or before the first point (reported once,
    // at the first threshold that flags it).
    for (k, m) in first.modes.iter().enumerate() {
        let flagged = thresholds
            .iter()
            .copied()
            .find(|&t| verdict_margin(m, first.neutral_bound, t) < -NEUTRAL_MARGIN);
        if let Some(t) = flagged
            && !is_real(m.eigenvalue, first.neutral_bound)
        {
            crossings.push(at_sweep_start_tracked(problem, model, first, k, t)?);
        }
    }
    for which in [CountedRoots::Real, CountedRoots::UntrackedOscillatory] {
        if first.counts().get(which) > 0 {
            crossings.push(at_sweep_start_counted(
                problem, settings, model, first, which, control, counts,
            )?);
        }
    }
    for &threshold in &thresholds {
        let margin =
            |p: &PointResult, k: usize| verdict_margin(&p.modes[k], p.neutral_bound, threshold);
        for k in 0..first.modes.len() {
            // A neutral margin (a rigid lag mode on a hinge at the axis sits at ζ = ±0, or a
            // grid point lands on the threshold) has no sign: the crossing is between the
            // last point with a clearly non-zero margin and the next one of the other sign,
            // so that a grid point exactly at the onset cannot hide it.
            let mut last: Option<usize> = None;
            for i in 0..sweep.points.len() {
                let z = margin(&sweep.points[i], k);
                if z.abs() < NEUTRAL_MARGIN {
                    continue;
                }
                if let Some(j) = last
                    && margin(&sweep.points[j], k).signum() != z.signum()
                {
                    let (a, b) = (&sweep.points[j], &sweep.points[i]);
                    control.checkpoint()?;
                    let crossing = refine_tracked(
                        problem, settings, model, a, b, k, threshold, control, counts,
                    )?;
                    // Unstable on a real root, it is the real-root count's event (reported
                    // there).
                    if !is_real(crossing.eigenvalue, b.neutral_bound.max(a.neutral_bound)) {
                        crossings.push(crossing);
                    }
                }
                last = Some(i);
            }
        }
    }
    for which in [CountedRoots::Real, CountedRoots::UntrackedOscillatory] {
        for i in 1..sweep.points.len() {
            let (a, b) = (&sweep.points[i - 1], &sweep.points[i]);
            if a.counts().get(which) != b.counts().get(which) {
                control.checkpoint()?;
                crossings.push(refine_counted(
                    problem, settings, model, a, b, which, control, counts,
                )?);
            }
        }
    }
    Ok(crossings)
}

/// A tracked mode's damping margin over `threshold`, with the damping ratio read as the
/// verdict reads it (0 within the neutral bound, [`verdict_damping_ratio`]).
pub(crate) fn verdict_margin(m: &TrackedMode, bound: f64, threshold: f64) -> f64 {
    verdict_damping_ratio(m.eigenvalue, bound) - threshold
}

/// Index of the sweep point at which tracks are named: the one nearest the nominal rotor
/// speed, or the first point of an airspeed sweep.
fn reference_point(parameter: SweepParameter, values: &[f64]) -> usize {
    match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => (0..values.len())
            .min_by(|&a, &b| {
                (values[a] - nominal_rad_s)
                    .abs()
                    .total_cmp(&(values[b] - nominal_rad_s).abs())
            })
            .unwrap_or(0),
        SweepParameter::Airspeed => 0,
    }
}

/// Names every track after the in-vacuo mode that carries most of its modal energy at the
/// reference point (one-to-one), so that "F2" is the mode an engineer calls F2 on the fan plot
/// at nominal speed, whatever it veers into elsewhere.
fn name_by_content(
    sweep: &mut ModelSweep,
    reference: usize,
    problem: &dyn SweepProblem,
) -> Result<(), AnalysisError> {
    let Some(point) = sweep.points.get(reference) else {
        return Ok(());
    };
    let structure = problem.setup_at(point.value)?.structure;
    let cost: Vec<Vec<f64>> = point
        .modes
        .iter()
        .map(|m| {
            let shares = modal_energy_shares(m.eigenvalue, &m.modal, &structure);
            shares.iter().map(|s| 1.0 - s).collect()
        })
        .collect();
    if cost.is_empty() || cost[0].len() < cost.len() {
        return Ok(());
    }
    let names: Vec<String> = super::assignment::assign(&cost)
        .into_iter()
        .map(|i| structure.modes[i].name.clone())
        .collect();
    for p in &mut sweep.points {
        for (m, name) in p.modes.iter_mut().zip(&names) {
            m.name.clone_from(name);
        }
    }
    Ok(())
}

/// Modal energy of each in-vacuo mode in an eigenvector, as shares: kinetic plus strain,
/// ½(|s|² + ω_i²)·|q_i|²·M_ii. The diagonal is exact for mass-normalised modes (every beam and
/// modal blade); for the typical section's physical coordinates (h, α), whose mass matrix
/// couples them, the cross terms are not attributed to either. Kinetic energy alone would hide
/// a stiff torsion mode, whose small modal amplitude still carries much of the section's pitch.
fn modal_energy_shares(s: Complex64, modal: &[Complex64], structure: &ModalModel) -> Vec<f64> {
    let s2 = s.norm_sqr();
    let energy: Vec<f64> = (0..structure.mode_count())
        .map(|i| {
            let w2 = structure.modes[i].frequency_rad_s.powi(2);
            0.5 * (s2 + w2) * modal[i].norm_sqr() * structure.mass[(i, i)].abs()
        })
        .collect();
    let sum: f64 = energy.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    energy.into_iter().map(|e| e / sum).collect()
}

/// Named, sorted shares.
fn named(structure: &ModalModel, shares: &[f64]) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = structure
        .modes
        .iter()
        .zip(shares)
        .map(|(info, e)| (info.name.clone(), *e))
        .collect();
    v.sort_by(|x, y| y.1.total_cmp(&x.1));
    v
}

/// The parts of a crossing that its eigenvector gives.
struct Described {
    mode_by_amplitude: String,
    participation: Vec<(String, f64)>,
    amplitude_participation: Vec<(String, f64)>,
    work_pairs: Vec<NamedPairWork>,
    coupled_with: String,
    content: ModeContent,
    tip_pitch: Option<f64>,
}

fn described(
    setup: &PointSetup,
    model: AeroModel,
    periodicity: f64,
    s: Complex64,
    modal: &[Complex64],
) -> Result<Described, AnalysisError> {
    let structure = &setup.structure;
    let d = work::describe(
        structure,
        &setup.strips_for(model, periodicity),
        s,
        modal,
        setup.rotor.is_some(),
    )?;
    let name = |i: usize| structure.modes[i].name.clone();
    let work_pairs = d
        .work_pairs
        .iter()
        .map(|p: &PairWork| NamedPairWork {
            modes: (name(p.modes.0), name(p.modes.1)),
            work: p.work,
            share: p.share,
        })
        .collect();
    let amplitude_participation = named(structure, &d.amplitude_shares);
    Ok(Described {
        mode_by_amplitude: amplitude_participation
            .first()
            .map(|(n, _)| n.clone())
            .unwrap_or_default(),
        participation: named(structure, &modal_energy_shares(s, modal, structure)),
        amplitude_participation,
        coupled_with: work::coupling_name(structure, &d.work_pairs),
        work_pairs,
        content: d.content,
        tip_pitch: d.tip_pitch_deg_per_tip_flap_percent_r,
    })
}

/// The crossing of tracked mode `m` at the point `setup`.
#[allow(clippy::too_many_arguments)]
fn tracked_crossing(
    setup: &PointSetup,
    model: AeroModel,
    kind: CrossingKind,
    k: usize,
    m: &TrackedMode,
    structural_participation: f64,
    before: (f64, &[TrackedMode]),
    after_value: f64,
    bisections: usize,
    damping_threshold: f64,
) -> Result<Crossing, AnalysisError> {
    let periodicity = m.periodicity.map_or(1.0, |p| p.factor);
    let d = described(setup, model, periodicity, m.eigenvalue, &m.modal)?;
    Ok(Crossing {
        model,
        kind,
        instability: InstabilityKind::Flutter,
        event: Event::Tracked(k),
        mode: m.name.clone(),
        participation: d.participation,
        amplitude_participation: d.amplitude_participation,
        work_pairs: d.work_pairs,
        coupled_with: d.coupled_with,
        content: d.content,
        tip_pitch_deg_per_tip_flap_percent_r: d.tip_pitch,
        structural_participation,
        value: setup.value,
        rotor_speed_rad_s: setup.rotor.map(|r| r.rotor_speed_rad_s),
        eigenvalue: m.eigenvalue,
        before_value: before.0,
        before_modes: before.1.to_vec(),
        after_value,
        before_count: 0,
        bracket_width: (after_value - before.0).abs(),
        bisections,
        from_sweep_start: false,
        periodicity_converged: m.periodicity.map(|p| p.converged),
        damping_jump: false,
        damping_threshold,
    })
}

/// The structural participation of the root a tracked mode sits on, read from the roots of
/// its point (the P = 1 system for Wagner++, where it is the nearest root).
fn participation_of(m: &TrackedMode, roots: &[Root]) -> f64 {
    roots
        .iter()
        .filter(|r| r.tracked)
        .min_by(|a, b| {
            (a.value - m.eigenvalue)
                .norm()
                .total_cmp(&(b.value - m.eigenvalue).norm())
        })
        .map_or(1.0, |r| r.structural_participation)
}

fn at_sweep_start_tracked(
    problem: &dyn SweepProblem,
    model: AeroModel,
    first: &PointResult,
    k: usize,
    damping_threshold: f64,
) -> Result<Crossing, AnalysisError> {
    let point = evaluate(problem, first.value)?;
    let m = &first.modes[k];
    let mut c = tracked_crossing(
        &point.setup,
        model,
        CrossingKind::Onset,
        k,
        m,
        participation_of(m, &first.roots),
        (first.value, &first.modes),
        first.value,
        0,
        damping_threshold,
    )?;
    c.from_sweep_start = true;
    Ok(c)
}

/// Bisection of the damping crossing of mode `k` between points `a` and `b`.
#[allow(clippy::too_many_arguments)]
fn refine_tracked(
    problem: &dyn SweepProblem,
    settings: &SweepSettings,
    model: AeroModel,
    a: &PointResult,
    b: &PointResult,
    k: usize,
    damping_threshold: f64,
    control: &RunControl,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let margin = |m: &TrackedMode, bound: f64| verdict_margin(m, bound, damping_threshold);
    let lo_sign = margin(&a.modes[k], a.neutral_bound).signum();
    let kind = if lo_sign > 0.0 {
        CrossingKind::Onset
    } else {
        CrossingKind::Offset
    };
    let (mut lo, mut hi) = (a.value, b.value);
    let mut lo_modes = a.modes.clone();
    // The last solution on either side; the crossing is described on its unstable side (after
    // an onset, before an offset), so that whether it ends on a real root is read where the
    // mode has gone unstable, not wherever the last midpoint fell.
    let mut lo_result: Option<(PointResult, Evaluated)> = None;
    let mut hi_result: Option<(PointResult, Evaluated)> = None;
    let mut hi_modes: Option<Vec<TrackedMode>> = None;
    let mut bisections = 0;
    // Inside the bracket the raw damping ratio is refined: the crossing is where Re s changes
    // sign, not where it leaves the neutral band (σ_0 / (dσ/dU) away, 5e-5 m/s on the
    // quasi-steady HP-1 section). The dense solver bisects; the fast one takes Illinois
    // steps on the same function (bisection where they do not shrink the bracket).
    let raw = |m: &TrackedMode| m.damping_ratio() - damping_threshold;
    let mut secant = match settings.solver {
        Solver::Fast => Illinois::new(a.value, raw(&a.modes[k]), b.value, raw(&b.modes[k])),
        Solver::Dense => None,
    };
    while hi - lo > settings.refine_tolerance && bisections < MAX_BISECTIONS {
        let x = match &secant {
            Some(s) => s.next(settings.refine_tolerance),
            None => 0.5 * (lo + hi),
        };
        let point = evaluate(problem, x)?;
        let result = solve_point(&point, model, Some(&lo_modes), settings, control)?;
        *counts += result.solves;
        bisections += 1;
        let f = raw(&result.modes[k]);
        let lo_side = f.signum() == lo_sign;
        if let Some(s) = &mut secant {
            s.update(x, f, lo_side);
        }
        if lo_side {
            lo = x;
            lo_modes = result.modes.clone();
            lo_result = Some((result, point));
        } else {
            hi = x;
            hi_modes = Some(result.modes.clone());
            hi_result = Some((result, point));
        }
    }
    let (side, end) = match kind {
        CrossingKind::Onset => (hi_result, b),
        CrossingKind::Offset => (lo_result, a),
    };
    let (result, point) = match side {
        Some(found) => found,
        None => (end.clone(), evaluate(problem, end.value)?),
    };
    let m = &result.modes[k];
    let hi_margin = match kind {
        CrossingKind::Onset => raw(m),
        // The unstable side of an offset is its lo end: the hi end is the bracket's last
        // point there, or the grid point.
        CrossingKind::Offset => raw(hi_modes.as_ref().map_or(&b.modes[k], |h| &h[k])),
    };
    let jump = damping_jump(
        ((a.value, raw(&a.modes[k])), (b.value, raw(&b.modes[k]))),
        ((lo, raw(&lo_modes[k])), (hi, hi_margin)),
    );
    let mut crossing = tracked_crossing(
        &point.setup,
        model,
        kind,
        k,
        m,
        participation_of(m, &result.roots),
        (lo, &lo_modes),
        hi,
        bisections,
        damping_threshold,
    )?;
    crossing.damping_jump = jump;
    Ok(crossing)
}

/// Illinois false position (Dowell & Jarratt 1971) on a bracketed sign change of f:
///
/// ```text
///     x = hi - f_hi·(hi - lo)/(f_hi - f_lo)
/// ```
///
/// with the value at the end that is kept twice in a row halved (which turns the regula
/// falsi's linear convergence superlinear, order ≈ 1.44), safeguarded so that the bracket
/// still closes to a width below the tolerance: a step that lands within half a tolerance of
/// an end is moved 0.99 tolerance inside it (so that when the root is there the next bracket
/// is narrower than the tolerance), and a bisection is taken whenever two steps have not
/// halved the bracket. Each step is one solve of the crossing mode's point; near a smooth
/// crossing 3-5 replace bisection's log2(width/tolerance).
#[derive(Debug, Clone)]
pub(crate) struct Illinois {
    lo: f64,
    f_lo: f64,
    hi: f64,
    f_hi: f64,
    /// Which end the last step moved (true: lo).
    last_lo: Option<bool>,
    /// Bracket widths one and two steps ago.
    widths: [f64; 2],
}

impl Illinois {
    /// `None` unless f has strictly opposite, finite signs at the two ends (a zero or a
    /// non-finite end leaves the refinement to bisection).
    pub(crate) fn new(lo: f64, f_lo: f64, hi: f64, f_hi: f64) -> Option<Self> {
        (lo < hi && f_lo.is_finite() && f_hi.is_finite() && f_lo * f_hi < 0.0).then_some(Self {
            lo,
            f_lo,
            hi,
            f_hi,
            last_lo: None,
            widths: [f64::INFINITY; 2],
        })
    }

    /// The next point to solve, strictly inside the bracket.
    pub(crate) fn next(&self, tolerance: f64) -> f64 {
        let width = self.hi - self.lo;
        let mid = 0.5 * (self.lo + self.hi);
        if width > 0.5 * self.widths[1] {
            return mid;
        }
        let x = self.hi - self.f_hi * width / (self.f_hi - self.f_lo);
        if !(x.is_finite() && x > self.lo && x < self.hi) {
            return mid;
        }
        let probe = (0.99 * tolerance).min(0.5 * width);
        if x - self.lo < 0.5 * probe {
            self.lo + probe
        } else if self.hi - x < 0.5 * probe {
            self.hi - probe
        } else {
            x
        }
    }

    /// Records f(x) = `f`, on the lo end's side when `lo_side`.
    pub(crate) fn update(&mut self, x: f64, f: f64, lo_side: bool) {
        self.widths = [self.hi - self.lo, self.widths[0]];
        if lo_side {
            self.lo = x;
            self.f_lo = f;
            if self.last_lo == Some(true) {
                self.f_hi *= 0.5;
            }
        } else {
            self.hi = x;
            self.f_hi = f;
            if self.last_lo == Some(false) {
                self.f_lo *= 0.5;
            }
        }
        self.last_lo = Some(lo_side);
    }
}

/// The roots of the system at `point` (P = 1) joined to `previous`; cheaper than
/// [`solve_point`] for Wagner++, which is all a count needs.
pub(crate) fn roots_at(
    point: &Evaluated,
    model: AeroModel,
    previous: &[TrackedMode],
    settings: &SweepSettings,
    control: &RunControl,
    counts: &mut SolveCounts,
) -> Result<(Vec<Root>, tracking::Solution), AnalysisError> {
    control.checkpoint()?;
    let solution = tracking::solve(&point.setup, &point.basis, model, 1.0, 1.0)?;
    counts.dense += 1;
    let joins = tracking::join(previous, &solution, tracking::reference_scale(&point.setup));
    let roots = tracking::all_roots(&solution, &joins)
        .into_iter()
        .map(|r| {
            own_periodicity(point, model, r, settings, control, false).map(|(r, _, n)| {
                *counts += n;
                r
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((roots, solution))
}

/// The crossing of the counted root group `which` at `point`: the unstable member nearest
/// the imaginary axis (the one that has just crossed).
#[allow(clippy::too_many_arguments)]
fn counted_crossing(
    point: &Evaluated,
    model: AeroModel,
    settings: &SweepSettings,
    control: &RunControl,
    kind: CrossingKind,
    which: CountedRoots,
    roots: &[Root],
    solution: &tracking::Solution,
    value: f64,
    before: (f64, &[TrackedMode], usize),
    after_value: f64,
    bisections: usize,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let bound = bound_of(&point.setup);
    let candidates = UnstableCounts::members(roots, bound, which);
    let root = candidates
        .iter()
        .min_by(|x, y| x.value.re.total_cmp(&y.value.re))
        .copied()
        .ok_or_else(|| AnalysisError::numerical("no unstable root at a refined count change"))?;
    // A root judged at its own periodicity factor is in that factor's solution: solving
    // again from it (one iteration, it is converged) gives its eigenvector.
    let (_, own, n) = own_periodicity(point, model, root, settings, control, true)?;
    *counts += n;
    let (solution, periodicity) = match &own {
        Some((own_solution, p)) => (own_solution, *p),
        None => (solution, 1.0),
    };
    let index = (0..solution.pairs.len())
        .min_by(|&x, &y| {
            let d = |k: usize| (solution.pairs[k].value - root.value).norm();
            d(x).total_cmp(&d(y))
        })
        .ok_or_else(|| AnalysisError::numerical("the crossing root is not in its solution"))?;
    let modal = &solution.modal[index];
    let d = described(&point.setup, model, periodicity, root.value, modal)?;
    let instability = kind_of(&root, which);
    Ok(Crossing {
        model,
        kind,
        instability,
        event: Event::Counted(which),
        // A static root is named by the mode its sensitivity table puts first when that is a
        // mode's own term (HP-1's divergence: alpha), not by amplitude (h there).
        mode: match d.work_pairs.first() {
            Some(top) if is_real(root.value, bound) && top.modes.0 == top.modes.1 => {
                top.modes.0.clone()
            }
            _ => d.mode_by_amplitude,
        },
        participation: d.participation,
        amplitude_participation: d.amplitude_participation,
        work_pairs: d.work_pairs,
        coupled_with: d.coupled_with,
        content: d.content,
        tip_pitch_deg_per_tip_flap_percent_r: d.tip_pitch,
        structural_participation: root.structural_participation,
        value,
        rotor_speed_rad_s: point.setup.rotor.map(|r| r.rotor_speed_rad_s),
        // A real root's frequency is zero by definition (within the bound).
        eigenvalue: if is_real(root.value, bound) {
            Complex64::new(root.value.re, 0.0)
        } else {
            root.value
        },
        before_value: before.0,
        before_modes: before.1.to_vec(),
        after_value,
        before_count: before.2,
        bracket_width: (after_value - before.0).abs(),
        bisections,
        from_sweep_start: false,
        periodicity_converged: None,
        damping_jump: false,
        damping_threshold: settings.damping_threshold,
    })
}

fn at_sweep_start_counted(
    problem: &dyn SweepProblem,
    settings: &SweepSettings,
    model: AeroModel,
    first: &PointResult,
    which: CountedRoots,
    control: &RunControl,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let point = evaluate(problem, first.value)?;
    let (roots, solution) = roots_at(&point, model, &first.modes, settings, control, counts)?;
    let mut c = counted_crossing(
        &point,
        model,
        settings,
        control,
        CrossingKind::Onset,
        which,
        &roots,
        &solution,
        first.value,
        (first.value, &first.modes, 0),
        first.value,
        0,
        counts,
    )?;
    c.from_sweep_start = true;
    Ok(c)
}

/// Bisection of a change of the count `which` between points `a` and `b`.
#[allow(clippy::too_many_arguments)]
fn refine_counted(
    problem: &dyn SweepProblem,
    settings: &SweepSettings,
    model: AeroModel,
    a: &PointResult,
    b: &PointResult,
    which: CountedRoots,
    control: &RunControl,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let before = a.counts().get(which);
    let kind = if b.counts().get(which) > before {
        CrossingKind::Onset
    } else {
        CrossingKind::Offset
    };
    let (mut lo, mut hi) = (a.value, b.value);
    let (mut lo_modes, mut hi_modes) = (a.modes.clone(), b.modes.clone());
    let mut bisections = 0;
    while hi - lo > settings.refine_tolerance && bisections < MAX_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let point = evaluate(problem, mid)?;
        let result = solve_point(&point, model, Some(&lo_modes), settings, control)?;
        *counts += result.solves;
        bisections += 1;
        if result.counts().get(which) == before {
            lo = mid;
            lo_modes = result.modes;
        } else {
            hi = mid;
            hi_modes = result.modes;
        }
    }
    // The unstable side: after an onset, before an offset.
    let (value, modes) = match kind {
        CrossingKind::Onset => (hi, &hi_modes),
        CrossingKind::Offset => (lo, &lo_modes),
    };
    let point = evaluate(problem, value)?;
    let (roots, solution) = roots_at(&point, model, modes, settings, control, counts)?;
    counted_crossing(
        &point,
        model,
        settings,
        control,
        kind,
        which,
        &roots,
        &solution,
        value,
        (lo, &lo_modes, before),
        hi,
        bisections,
        counts,
    )
}

#[cfg(test)]
mod tests {
    use super::super::system::tests::Hp1Problem;
    use super::*;
    use crate::aero::Circulation;
    use crate::analysis::with_silent_control;

    fn settings(models: Vec<AeroModel>) -> SweepSettings {
        SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models,
            damping_threshold: 0.0,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 30,
            identification_steps: 4,
            solver: Solver::default(),
        }
    }

    /// A smooth crossing refined to 1e-4 of a grid step ends within its slope times the width
    /// (not a jump, however steep: a soft mode's ζ falling by 0.5 over the step); a mode whose
    /// ζ is +0.14 and −0.06 at the ends of a bracket of that width is one (7ad-like's n = 2
    /// onset); so is a mode whose ζ went smoothly to 0.01 on the grid and jumps inside the
    /// last bracket.
    #[test]
    fn damping_jump_tells_a_jump_from_a_smooth_crossing() {
        let grid = |m_a: f64, m_b: f64| ((100.0, m_a), (102.5, m_b));
        let width = 2.5e-4;
        assert!(!damping_jump(
            grid(0.02, -0.03),
            ((101.0, 2e-6), (101.0 + width, -3e-6))
        ));
        assert!(!damping_jump(
            grid(0.3, -0.2),
            ((101.0, 1e-5), (101.0 + width, -4e-5))
        ));
        assert!(damping_jump(
            grid(0.14, -0.06),
            ((101.0, 0.14), (101.0 + width, -0.06))
        ));
        assert!(damping_jump(
            grid(0.01, -0.011),
            ((101.0, 0.009), (101.0 + width, -0.01))
        ));
        // A bracket left wide (the bisection cap) is judged by the slope over its width.
        assert!(!damping_jump(
            grid(0.02, -0.03),
            ((100.5, 0.016), (102.0, -0.014))
        ));
    }

    /// Hodges & Pierce problem 5.5 (MODEL.md §6) with the Jones/Wagner state space: flutter at
    /// U/(bω_α) = 2.1704 and ω/ω_α = 0.6443, within 0.3 %, and the static divergence at the
    /// closed form U_D/(bω_α) = √(μ r_α² / (1 + 2a_h)) = √8 within 0.1 %, a real root that
    /// Wagner's lift-deficiency states share with the structure.
    #[test]
    fn hodges_pierce_problem_5_5_wagner_flutter_onset() {
        let result = with_silent_control(|c| {
            run_sweep(
                &Hp1Problem(Circulation::Wagner),
                &settings(vec![AeroModel::Wagner]),
                c,
            )
        })
        .unwrap();
        let onsets: Vec<&Crossing> = result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
            .collect();
        assert_eq!(onsets.len(), 2, "{:?}", result.crossings);
        let o = onsets[0];
        assert_eq!(o.instability, InstabilityKind::Flutter);
        assert!((o.value / 2.1704 - 1.0).abs() < 0.003, "U_F = {}", o.value);
        assert!(
            (o.eigenvalue.im / 0.6443 - 1.0).abs() < 0.003,
            "ω_F = {}",
            o.eigenvalue.im
        );
        assert_eq!(o.mode, "alpha");
        assert_eq!(o.coupled_with, "h-alpha");
        assert_eq!(o.work_pairs[0].modes, ("h".into(), "alpha".into()));
        // Review finding 8: at the refined onset (Re s = 0, no structural damping) the pairs'
        // works balance: the total is a small fraction of the feeding pair's (0.0003 against
        // 0.33 measured).
        let total: f64 = o.work_pairs.iter().map(|w| w.work).sum();
        assert!(
            total.abs() < 0.01 * o.work_pairs[0].work,
            "total {total}, pair {}",
            o.work_pairs[0].work
        );
        let d = onsets[1];
        assert_eq!(d.instability, InstabilityKind::Divergence);
        // Review finding 7: named by the left-eigenvector sensitivity, pitch's own term.
        assert_eq!(
            (d.mode.as_str(), d.coupled_with.as_str()),
            ("alpha", "alpha")
        );
        assert!(
            (d.value / 8f64.sqrt() - 1.0).abs() < 1e-3,
            "U_D = {}",
            d.value
        );
        assert_eq!(d.eigenvalue.im, 0.0);
    }
}

#[cfg(test)]
mod neutral_grid_points {
    use super::super::system::tests::Hp1Problem;
    use super::*;
    use crate::aero::Circulation;
    use crate::analysis::with_silent_control;

    fn settings(threshold: f64) -> SweepSettings {
        SweepSettings {
            values: (0..=50).map(|i| 0.5 + 0.05 * i as f64).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: threshold,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
        }
    }

    /// Review finding 5: a grid point whose margin is exactly zero (the threshold set to HP-1's
    /// pitch-mode damping ratio at the point U = 2.0) used to make both neighbouring intervals
    /// neutral and drop the crossing; the sign carried across it finds the onset at that point.
    #[test]
    fn a_grid_point_exactly_on_the_threshold_keeps_its_crossing() {
        let problem = Hp1Problem(Circulation::Wagner);
        let plain = with_silent_control(|c| run_sweep(&problem, &settings(0.0), c)).unwrap();
        let points = &plain.models[0].points;
        let at = points
            .iter()
            .min_by(|a, b| (a.value - 2.0).abs().total_cmp(&(b.value - 2.0).abs()))
            .unwrap();
        let alpha = at.modes.iter().find(|m| m.name == "alpha").unwrap();
        let threshold = verdict_damping_ratio(alpha.eigenvalue, at.neutral_bound);
        // The pitch mode's damping falls through this value at U = 2.0 (0.094 measured).
        assert!(threshold > 0.0 && threshold < 0.2, "{threshold}");
        let result = with_silent_control(|c| run_sweep(&problem, &settings(threshold), c)).unwrap();
        let onset = result
            .crossings
            .iter()
            .find(|c| c.kind == CrossingKind::Onset && (c.value - at.value).abs() < 0.05)
            .unwrap_or_else(|| panic!("{:?}", result.crossings));
        assert!((onset.value - at.value).abs() < 1e-5, "{}", onset.value);
        assert!(!onset.from_sweep_start);
    }
}

#[cfg(test)]
mod every_root_counts {
    use super::super::setup::{PointSetup, SweepParameter, SweepProblem};
    use super::super::system::tests::{hp1, point_setup};
    use super::*;
    use crate::aero::Circulation;
    use crate::analysis::with_silent_control;

    /// The airspeed at which the injected strip's onset flow reverses.
    const REVERSAL: f64 = 1.501;

    /// HP-1 with a second strip of zero width whose onset flow is REVERSAL - U: it loads
    /// nothing, so its two Wagner states are pure aerodynamic roots at -b_i·(REVERSAL - U)/b,
    /// which turn unstable when the flow reverses. The real section diverges at √8 and
    /// flutters at 2.1704 as before.
    struct Injected;

    impl SweepProblem for Injected {
        fn parameter(&self) -> SweepParameter {
            SweepParameter::Airspeed
        }
        fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError> {
            let (structure, mut strips) = hp1(value, Circulation::Wagner);
            let mut reversed = strips[0].clone();
            reversed.width_m = 0.0;
            reversed.model.section.airspeed_m_s = REVERSAL - value;
            strips.push(reversed);
            Ok(point_setup(structure, strips, value))
        }
    }

    /// A sweep with one unstable aerodynamic root and one divergence root reports both, each
    /// with its kind, besides the flutter onset; and no point with a root beyond the neutral
    /// bound comes before the first onset. Dropping any root group from the verdict fails it.
    #[test]
    fn unstable_aerodynamic_and_divergence_roots_are_both_reported() {
        let settings = SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: 0.0,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
        };
        let result = with_silent_control(|c| run_sweep(&Injected, &settings, c)).unwrap();
        let onsets: Vec<&Crossing> = result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
            .collect();
        let kinds: Vec<(InstabilityKind, f64)> =
            onsets.iter().map(|c| (c.instability, c.value)).collect();
        assert_eq!(onsets.len(), 3, "{kinds:?}");
        let aero = onsets[0];
        assert_eq!(aero.instability, InstabilityKind::Aerodynamic, "{kinds:?}");
        assert!((aero.value - REVERSAL).abs() < 1e-5, "{kinds:?}");
        assert!(aero.structural_participation < 1e-9);
        assert_eq!(onsets[1].instability, InstabilityKind::Flutter);
        assert!((onsets[1].value / 2.1704 - 1.0).abs() < 0.003);
        assert_eq!(onsets[2].instability, InstabilityKind::Divergence);
        assert!((onsets[2].value / 8f64.sqrt() - 1.0).abs() < 1e-3);
        for p in &result.models[0].points {
            let unstable = p
                .roots
                .iter()
                .any(|r| super::super::classification::is_unstable(r.value, p.neutral_bound));
            assert_eq!(unstable, p.value > REVERSAL, "at U = {}", p.value);
        }
    }
}

#[cfg(test)]
mod pk_cross_checks {
    use num_complex::Complex64;

    use super::super::pk::pk_eigenvalues;
    use super::super::system::tests::hp1;
    use crate::aero::Circulation;
    use crate::aero::theodorsen::theodorsen;
    use crate::aero::wagner::jones_lift_deficiency;

    /// The p-k flutter point: where the damping of the pitch-branch root crosses zero, by
    /// bisection on U after a march from U = 0.5.
    fn pk_flutter(deficiency: &dyn Fn(f64) -> Complex64) -> (f64, f64) {
        let roots = |u: f64, start: Option<&[Complex64]>| {
            let (structure, strips) = hp1(u, Circulation::Wagner);
            pk_eigenvalues(&structure, &strips, deficiency, start).unwrap()
        };
        let unstable = |r: &[Complex64]| r.iter().any(|s| s.re > 0.0);
        let mut u = 0.5;
        let mut prev = roots(u, None);
        while !unstable(&prev) {
            let next = roots(u + 0.02, Some(&prev));
            if unstable(&next) {
                break;
            }
            prev = next;
            u += 0.02;
        }
        let (mut lo, mut hi, mut at_lo) = (u, u + 0.02, prev);
        while hi - lo > 1e-9 {
            let mid = 0.5 * (lo + hi);
            let r = roots(mid, Some(&at_lo));
            if unstable(&r) {
                hi = mid;
            } else {
                lo = mid;
                at_lo = r;
            }
        }
        let omega = at_lo
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap()
            .im;
        (lo, omega)
    }

    /// Hodges & Pierce problem 5.5 (MODEL.md §6), exact Theodorsen: U/(bω_α) = 2.1839,
    /// ω/ω_α = 0.6490 by the p-k method, within 0.3 %.
    #[test]
    fn hodges_pierce_problem_5_5_theodorsen_pk_flutter() {
        let (u, w) = pk_flutter(&theodorsen);
        eprintln!("Theodorsen p-k flutter: U/(bω_α) = {u:.5}, ω/ω_α = {w:.5}");
        assert!((u / 2.1839 - 1.0).abs() < 0.003, "U_F = {u}");
        assert!((w / 0.6490 - 1.0).abs() < 0.003, "ω_F = {w}");
    }

    /// At zero damping p-k is exact: with Jones's C_J(k) it reproduces the state-space Wagner
    /// onset (2.1704, 0.6443), and with F = 1 the state-space quasi-steady one.
    #[test]
    fn pk_with_jones_function_equals_state_space_wagner_onset() {
        let (u, w) = pk_flutter(&jones_lift_deficiency);
        assert!((u / 2.1704 - 1.0).abs() < 1e-3, "U_F = {u}");
        assert!((w / 0.6443 - 1.0).abs() < 1e-3, "ω_F = {w}");
    }

    #[test]
    fn pk_quasi_steady_equals_state_space_quasi_steady_onset() {
        use super::super::system::tests::Hp1Problem;
        use super::*;
        use crate::analysis::with_silent_control;
        let settings = SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models: vec![AeroModel::QuasiSteady],
            damping_threshold: 0.0,
            refine_tolerance: 1e-7,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
        };
        let result =
            with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::QuasiSteady), &settings, c))
                .unwrap();
        let onset = result
            .crossings
            .iter()
            .find(|c| c.kind == CrossingKind::Onset)
            .unwrap();
        let (u, w) = pk_flutter(&|_| Complex64::new(1.0, 0.0));
        eprintln!(
            "quasi-steady onset: state space {} {}, p-k {u} {w}",
            onset.value, onset.eigenvalue.im
        );
        assert!((onset.value / u - 1.0).abs() < 1e-5);
        assert!((onset.eigenvalue.im / w - 1.0).abs() < 1e-5);
        assert!(
            u < 2.1704,
            "quasi-steady flutter comes earlier than Wagner's"
        );
    }
}

#[cfg(test)]
mod dynamics_checks {
    use std::f64::consts::PI;

    use nalgebra::DMatrix;

    use super::super::eigen::eigen_upper_half;
    use super::super::setup::{PointSetup, SweepParameter, SweepProblem};
    use super::super::system::assemble;
    use super::super::system::tests::{Hp1Problem, hp1, point_setup};
    use super::*;
    use crate::aero::Circulation;
    use crate::analysis::with_silent_control;

    /// A time-domain integration of ẋ = A·x (RK4) started from the real part of a mode's
    /// eigenvector decays at the eigenvalue's rate: the ratio of successive maxima of q_α gives
    /// σ within 1 %.
    #[test]
    fn time_domain_decay_from_modal_perturbation_matches_eigenvalue() {
        let (structure, strips) = hp1(1.5, Circulation::Wagner);
        let system = assemble(&structure, &strips, 1.0).unwrap();
        let pairs = eigen_upper_half(system.a.as_ref(), 2 * system.mode_count).unwrap();
        let mode = pairs
            .iter()
            .filter(|p| p.value.im > 0.1)
            .max_by(|a, b| a.value.re.total_cmp(&b.value.re))
            .unwrap();
        let n = system.dimension();
        let a = DMatrix::from_fn(n, n, |i, j| system.a[(i, j)]);
        let mut x = nalgebra::DVector::from_fn(n, |i, _| mode.vector[i].re);
        let period = 2.0 * PI / mode.value.im;
        let dt = period / 4000.0;
        let (mut t, mut prev, mut rising) = (0.0, x[1], false);
        let mut peaks: Vec<(f64, f64)> = Vec::new();
        while peaks.len() < 6 {
            let k1 = &a * &x;
            let k2 = &a * (&x + &k1 * (0.5 * dt));
            let k3 = &a * (&x + &k2 * (0.5 * dt));
            let k4 = &a * (&x + &k3 * dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            t += dt;
            let q = x[1];
            if rising && q < prev {
                peaks.push((t - dt, prev));
            }
            rising = q > prev;
            prev = q;
        }
        let (t0, p0) = peaks[1];
        let (t1, p1) = peaks[5];
        let sigma = (p1.abs() / p0.abs()).ln() / (t1 - t0);
        assert!(
            (sigma / mode.value.re - 1.0).abs() < 0.01,
            "σ from time history {sigma}, eigenvalue {}",
            mode.value.re
        );
    }

    /// Two modes whose frequencies cross as the parameter varies (heave frequency swept through
    /// the pitch frequency, no inertial coupling): tracking by shape keeps each name on its own
    /// branch where sorting by frequency would swap them.
    #[test]
    fn tracking_follows_modes_through_a_frequency_crossing() {
        struct Crossing;
        impl SweepProblem for Crossing {
            fn parameter(&self) -> SweepParameter {
                SweepParameter::Airspeed
            }
            fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError> {
                // value = ω_h/ω_α from 0.5 to 1.5 at an airspeed of 0.01 bω_α, so that the aerodynamic
                // coupling (which would turn the crossing into a veering) is negligible.
                let (mut structure, mut strips) = hp1(0.01, Circulation::Wagner);
                // Elastic axis at mid-chord: no apparent-mass coupling of ḧ and α̈ either.
                strips[0].model.section.elastic_axis_a_h = 0.0;
                structure.mass[(0, 1)] = 0.0;
                structure.mass[(1, 0)] = 0.0;
                structure.stiffness[(0, 0)] = structure.mass[(0, 0)] * value * value;
                structure.modes[0].frequency_rad_s = value;
                Ok(point_setup(structure, strips, value))
            }
        }
        let settings = SweepSettings {
            values: (0..=38).map(|i| 0.5 + i as f64 / 38.0).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: -1.0,
            refine_tolerance: 1e-4,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
        };
        let result = with_silent_control(|c| run_sweep(&Crossing, &settings, c)).unwrap();
        let points = &result.models[0].points;
        for p in points {
            let h = p.modes.iter().find(|m| m.name == "h").unwrap();
            let alpha = p.modes.iter().find(|m| m.name == "alpha").unwrap();
            assert!(
                (h.frequency_rad_s() / p.value - 1.0).abs() < 0.08,
                "h follows ω_h at {}",
                p.value
            );
            assert!(
                (alpha.frequency_rad_s() - 1.0).abs() < 0.08,
                "alpha stays near ω_α at {}",
                p.value
            );
            // At the crossing itself the weak aerodynamic coupling mixes the two; away from it
            // each branch keeps its own shape.
            if (p.value - 1.0).abs() > 0.05 {
                assert!(
                    h.modal[0].norm() > 3.0 * h.modal[1].norm(),
                    "h stays heave-dominated at {}",
                    p.value
                );
                assert!(
                    alpha.modal[1].norm() > 3.0 * alpha.modal[0].norm(),
                    "alpha stays pitch at {}",
                    p.value
                );
            }
            assert!(h.confidence > 0.5 && alpha.confidence > 0.5);
        }
        let before = &points[9];
        let after = &points[29];
        let freq = |p: &PointResult, name: &str| {
            p.modes
                .iter()
                .find(|m| m.name == name)
                .unwrap()
                .frequency_rad_s()
        };
        assert!(
            freq(before, "h") < freq(before, "alpha") && freq(after, "h") > freq(after, "alpha"),
            "they do cross"
        );
    }

    /// Onset refinement converges: halving the tolerance down to 1e-7 moves the HP-1 onset by
    /// less than the coarser tolerance, with the expected number of bisections.
    #[test]
    fn onset_refinement_converges() {
        let range = 2.5;
        let run = |tolerance: f64| {
            let settings = SweepSettings {
                values: (0..=25).map(|i| 0.5 + range * i as f64 / 25.0).collect(),
                models: vec![AeroModel::Wagner],
                damping_threshold: 0.0,
                refine_tolerance: tolerance,
                periodicity_tolerance: 1e-9,
                max_periodicity_iterations: 1,
                identification_steps: 4,
                // The bisection's step count is pinned below.
                solver: Solver::Dense,
            };
            let r =
                with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::Wagner), &settings, c))
                    .unwrap();
            r.crossings
                .into_iter()
                .find(|c| c.kind == CrossingKind::Onset)
                .unwrap()
        };
        let coarse = run(1e-4 * range);
        let fine = run(1e-7 * range);
        assert!(
            (coarse.value - fine.value).abs() < 1e-4 * range,
            "{} vs {}",
            coarse.value,
            fine.value
        );
        assert!(coarse.bracket_width <= 1e-4 * range);
        // Bracket 0.1 halved to 2.5e-4: ceil(log2(400)) = 9 bisections.
        assert_eq!(coarse.bisections, 9);
        assert!((fine.value / 2.1704 - 1.0).abs() < 2e-4);
    }

    /// Issue 11 item 3: the fast solver's Illinois refinement of HP-1's Wagner onset
    /// (Hodges & Pierce problem 5.5, U_F ≈ 2.1704 m/s) lands within the refinement tolerance
    /// of the dense solver's bisection, with a bracket narrower than the tolerance, in fewer
    /// steps than bisection's 9.
    #[test]
    fn illinois_refinement_matches_bisection_in_fewer_steps_hp1() {
        let range = 2.5;
        let run = |solver: Solver| {
            let settings = SweepSettings {
                values: (0..=25).map(|i| 0.5 + range * i as f64 / 25.0).collect(),
                models: vec![AeroModel::Wagner],
                damping_threshold: 0.0,
                refine_tolerance: 1e-4 * range,
                periodicity_tolerance: 1e-9,
                max_periodicity_iterations: 1,
                identification_steps: 4,
                solver,
            };
            let r =
                with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::Wagner), &settings, c))
                    .unwrap();
            r.crossings
                .into_iter()
                .find(|c| c.kind == CrossingKind::Onset)
                .unwrap()
        };
        let (dense, fast) = (run(Solver::Dense), run(Solver::Fast));
        assert!(
            (dense.value - fast.value).abs() <= 1e-4 * range,
            "{} vs {}",
            dense.value,
            fast.value
        );
        assert!(fast.bracket_width <= 1e-4 * range, "{}", fast.bracket_width);
        assert!(fast.bisections < dense.bisections, "{}", fast.bisections);
        assert!(fast.before_value < fast.value);
    }

    /// Illinois on cos x - x (root 0.739085133215160...) from [0, 1]: a bracket below the
    /// tolerance that holds the root, in fewer steps than bisection's ceil(log2(1/1e-6)) = 20.
    #[test]
    fn illinois_closes_its_bracket_around_the_root_of_cos_x_minus_x() {
        let f = |x: f64| x.cos() - x;
        let root = 0.739_085_133_215_160_6;
        let tolerance = 1e-6;
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut s = Illinois::new(lo, f(lo), hi, f(hi)).unwrap();
        let mut steps = 0;
        while hi - lo > tolerance {
            let x = s.next(tolerance);
            assert!(x > lo && x < hi);
            let fx = f(x);
            let lo_side = fx > 0.0;
            s.update(x, fx, lo_side);
            if lo_side {
                lo = x;
            } else {
                hi = x;
            }
            steps += 1;
            assert!(steps < 20, "{lo} {hi}");
        }
        assert!(lo <= root && root <= hi, "[{lo}, {hi}]");
        assert!(steps <= 8, "{steps}");
        // No bracket without a sign change.
        assert!(Illinois::new(0.0, 1.0, 1.0, 2.0).is_none());
    }
}
