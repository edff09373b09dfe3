//! The eigen-sweep and its instabilities (docs/MODEL.md §5): at each value of the sweep
//! parameter the point is set up once (structure, trim) and solved for every aerodynamic
//! model; modes are tracked from point to point, and every root of every point is classified
//! ([`super::classification`]). Three kinds of event are found between neighbouring points
//! and refined on the parameter until the bracket is narrower than the tolerance (by bisection
//! under [`Solver::Dense`]; a tracked mode's crossing by safeguarded Illinois steps on its
//! damping under [`Solver::Fast`], `Illinois`):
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
//! its eigenvector (crate::aeroelastic::work, `describe`): the work table that names `coupled_with`, the modal
//! participation and the physical content. Cancellation is checked before every eigen-solve.
//!
//! Each point's solve (`solve_point`: one model, one system) is a function of the point
//! alone, so that it can be called once per system variant; it returns what it cost
//! ([`SolveCounts`]), summed per model into [`ModelSweep::solves`]. [`Solver`] says how the
//! structural modes are solved; both solvers account for every root of the same dense solve.
//! Wagner++'s untracked structural roots, judged at their own periodicity factor, follow
//! that factor by dense re-solves under [`Solver::Dense`] and by Newton on T(s; P) under
//! [`Solver::Fast`] (dense again where a Newton check fails).
//!
//! Layout: [`settings`] holds the settings and results, `point` a point's solve, `refine`
//! the refinement of a bracket (with `Illinois`), `crossing` a refined crossing's
//! record, `describe` the naming of tracks and crossings, [`relocate`] an onset found again
//! in another discretisation and [`phases`] the inter-blade phase indices of a rotor.

mod crossing;
mod describe;
pub mod neutral;
pub mod phases;
mod point;
mod refine;
pub mod relocate;
pub mod settings;
#[cfg(test)]
mod tests;

use self::crossing::{at_sweep_start_counted, at_sweep_start_tracked};
use self::describe::{name_by_content, reference_point};
use self::point::{SweepContext, evaluate, solve_point, verdict_margin};
pub use self::refine::{JUMP_DAMPING_RATIO, JUMP_SLOPE_FACTOR, damping_jump};
use self::refine::{refine_counted, refine_tracked};
pub use self::settings::{
    AerodynamicRoots, Crossing, CrossingKind, Event, ModelSweep, NamedPairWork, PointResult,
    RootCoverage, Solver, SweepResult, SweepSettings, SystemSource,
};
use num_complex::Complex64;

use crate::aeroelastic::classification::{CountedRoots, is_real};
use crate::aeroelastic::problem::setup::SweepProblem;
use crate::aeroelastic::problem::solution::SolveCounts;
use crate::aeroelastic::problem::solve::solve_shared;
use crate::aeroelastic::tracking::{all_roots, join};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Damping-ratio margins smaller than this are neutral, neither stable nor unstable.
const NEUTRAL_MARGIN: f64 = 1e-9;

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
            same_system_as: None,
        })
        .collect();
    let mut done = 0;
    let last = values.len().saturating_sub(1);
    for (i, &value) in values.iter().enumerate() {
        control.checkpoint()?;
        let point = evaluate(problem, value)?;
        // The last point's roots are reported: solved densely, as every AUDIT_INTERVAL-th.
        let audit = i % AUDIT_INTERVAL == 0 || i == last;
        for sweep in &mut sweeps {
            sweep.system_dimension = point.setup.system_dimension(sweep.model);
            let previous = sweep.points.last().map(|p| p.modes.as_slice());
            let dense = audit || !certificate_worth_trying(&sweep.points);
            let result = solve_point(&point, sweep.model, previous, settings, control, dense)?;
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
        let context = SweepContext {
            problem,
            settings,
            model: sweep.model,
            control,
        };
        let found = find_crossings(&context, sweep, &mut counts)?;
        complete_reported_roots(&context, sweep, &found, &mut counts)?;
        crossings.extend(found);
        sweep.solves += counts;
    }
    crossings.sort_by(|x, y| x.value.total_cmp(&y.value));
    Ok(SweepResult {
        parameter: problem.parameter(),
        models: sweeps,
        crossings,
    })
}

/// Points a model's sweep solves densely after a failed certificate before it tries one
/// again: a certificate fails where a root of the system lies in its wedge (a lag root less
/// damped than the modes, say), which holds over a stretch of the sweep, and each failed try
/// costs about what the dense solve it falls back to costs.
const RETRY_AFTER_FAILED_CERTIFICATE: usize = 4;

/// Whether the next point of a sweep with `points` so far tries the certificate (and so skips
/// its dense solve where it holds): unless the last point that tried one failed it, fewer than
/// [`RETRY_AFTER_FAILED_CERTIFICATE`] points ago.
fn certificate_worth_trying(points: &[PointResult]) -> bool {
    match points
        .iter()
        .rposition(|p| p.coverage != RootCoverage::Complete)
    {
        None => true,
        Some(k) => {
            points[k].coverage == RootCoverage::Certified
                || points.len() - k > RETRY_AFTER_FAILED_CERTIFICATE
        }
    }
}

/// Points between the dense solves of a certified sweep
/// (crate::aeroelastic::periodicity::continuation): there every root is solved and the modes
/// are joined among all of them by the tracker, so that no stretch of the sweep rests on
/// continuation and certificates alone.
pub const AUDIT_INTERVAL: usize = 16;

/// Marks the points whose aerodynamic roots the output reports ([`PointResult::roots_reported`]):
/// the first and last, both ends of each crossing's grid bracket, and those already so marked;
/// a certified one among them is solved densely for its roots (its modes stay as tracked).
fn complete_reported_roots(
    context: &SweepContext,
    sweep: &mut ModelSweep,
    crossings: &[Crossing],
    counts: &mut SolveCounts,
) -> Result<(), AnalysisError> {
    let Some(last) = sweep.points.len().checked_sub(1) else {
        return Ok(());
    };
    let mut wanted = vec![false; sweep.points.len()];
    wanted[0] = true;
    wanted[last] = true;
    for c in crossings {
        let i = sweep
            .points
            .partition_point(|p| p.value < c.value)
            .min(last);
        wanted[i] = true;
        if i > 0 && !c.from_sweep_start {
            wanted[i - 1] = true;
        }
    }
    for (p, wanted) in sweep.points.iter_mut().zip(wanted) {
        if !wanted {
            continue;
        }
        if p.coverage == RootCoverage::Certified {
            context.control.checkpoint()?;
            let point = context.evaluate(p.value)?;
            let (solution, cost) = solve_shared(&point.setup, &point.basis, sweep.model, 1.0)?;
            *counts += cost;
            let s_ref = point
                .track_context(sweep.model, context.settings, context.control)
                .s_ref();
            p.roots = all_roots(&solution, &join(&p.modes, &solution, s_ref));
            p.coverage = RootCoverage::Complete;
        }
        p.roots_reported = true;
    }
    Ok(())
}

/// Every crossing of one model's sweep, refined.
fn find_crossings(
    context: &SweepContext,
    sweep: &ModelSweep,
    counts: &mut SolveCounts,
) -> Result<Vec<Crossing>, AnalysisError> {
    let SweepContext {
        settings, control, ..
    } = *context;
    let mut crossings = Vec::new();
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
            crossings.push(at_sweep_start_tracked(context, first, k, t)?);
        }
    }
    for which in [CountedRoots::Real, CountedRoots::UntrackedOscillatory] {
        if first.counts().get(which) > 0 {
            crossings.push(at_sweep_start_counted(context, first, which, counts)?);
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
                    let mut crossing = refine_tracked(context, (a, b), k, threshold, counts)?;
                    if context.model.has_returning_wake() && threshold == 0.0 {
                        let range = (
                            sweep.points[0].value,
                            sweep.points[sweep.points.len() - 1].value,
                        );
                        solve_flutter_equation(context, (a.value, b.value), range, &mut crossing)?;
                    }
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
                crossings.push(refine_counted(context, (a, b), which, counts)?);
            }
        }
    }
    Ok(crossings)
}

/// Replaces a Loewy crossing's refined value by the flutter equation's neutral point near it
/// ([`neutral`]: within half a grid step of the bracket `grid`, or anywhere in the sweep's
/// `range` from a jump), or records why there is none.
fn solve_flutter_equation(
    context: &SweepContext,
    grid: (f64, f64),
    range: (f64, f64),
    crossing: &mut Crossing,
) -> Result<(), AnalysisError> {
    let (a, b) = (grid.0.min(grid.1), grid.0.max(grid.1));
    let window = if crossing.damping_jump {
        (range.0.min(range.1), range.0.max(range.1))
    } else {
        (a - 0.5 * (b - a), b + 0.5 * (b - a))
    };
    let search = neutral::neutral_onset(
        context,
        window,
        crossing.value,
        crossing.eigenvalue.im.abs(),
    )?;
    if let Some(p) = search.point() {
        crossing.value = p.value;
        crossing.rotor_speed_rad_s = crossing.rotor_speed_rad_s.map(|_| p.value);
        crossing.eigenvalue = Complex64::new(0.0, p.frequency_rad_s);
    }
    crossing.neutral = Some(search);
    Ok(())
}
