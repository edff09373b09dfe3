//! A crossing's record at the point it was refined to: a tracked mode's ([`tracked_crossing`])
//! or a counted root group's ([`counted_crossing`]), described by its eigenvector
//! ([`super::describe`]), and the onsets that lie at or before the sweep's first point.

use num_complex::Complex64;

use super::describe::described;
use super::point::{Evaluated, SweepContext, own_solution, roots_at};
use super::settings::{Crossing, CrossingKind, Event, PointResult};
use crate::aero::AeroModel;
use crate::aeroelastic::classification::{
    CountedRoots, InstabilityKind, Root, UnstableCounts, is_real, kind_of,
};
use crate::aeroelastic::problem::setup::PointSetup;
use crate::aeroelastic::problem::solution::{Solution, SolveCounts};
use crate::aeroelastic::tracking::TrackedMode;
use crate::error::AnalysisError;

/// A refined bracket: which way the event goes across it, its end on the side where the event
/// has not happened with the tracked modes there (and, for a counted event, the count of
/// unstable roots there), its other end and the steps taken.
#[derive(Clone, Copy)]
pub(crate) struct Bracket<'a> {
    pub(crate) kind: CrossingKind,
    pub(crate) before_value: f64,
    pub(crate) before_modes: &'a [TrackedMode],
    /// 0 for a tracked mode's crossing.
    pub(crate) before_count: usize,
    pub(crate) after_value: f64,
    pub(crate) bisections: usize,
}

impl<'a> Bracket<'a> {
    /// The zero-width bracket of an onset at the sweep's first point.
    fn at_start(first: &'a PointResult) -> Self {
        Self {
            kind: CrossingKind::Onset,
            before_value: first.value,
            before_modes: &first.modes,
            before_count: 0,
            after_value: first.value,
            bisections: 0,
        }
    }
}

/// The crossing of tracked mode `k` (`m` at the point `setup`, whose roots are `roots`).
pub(crate) fn tracked_crossing(
    setup: &PointSetup,
    model: AeroModel,
    k: usize,
    m: &TrackedMode,
    roots: &[Root],
    bracket: Bracket,
    damping_threshold: f64,
) -> Result<Crossing, AnalysisError> {
    let structural_participation = participation_of(m, roots);
    let periodicity = m.periodicity.map_or(1.0, |p| p.factor);
    let d = described(setup, model, periodicity, m.eigenvalue, &m.modal)?;
    Ok(Crossing {
        model,
        kind: bracket.kind,
        instability: InstabilityKind::Flutter,
        event: Event::Tracked(k),
        mode: d.dominant_mode().unwrap_or_else(|| m.name.clone()),
        tracked_mode: Some(m.name.clone()),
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
        before_value: bracket.before_value,
        before_modes: bracket.before_modes.to_vec(),
        after_value: bracket.after_value,
        before_count: 0,
        bracket_width: (bracket.after_value - bracket.before_value).abs(),
        bisections: bracket.bisections,
        from_sweep_start: false,
        periodicity_converged: m.periodicity.map(|p| p.converged),
        damping_jump: false,
        neutral: None,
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

/// Tracked mode `k`, unstable at the sweep's first point: an onset at or before it.
pub(crate) fn at_sweep_start_tracked(
    sweep: &SweepContext,
    first: &PointResult,
    k: usize,
    damping_threshold: f64,
) -> Result<Crossing, AnalysisError> {
    let point = sweep.evaluate(first.value)?;
    let m = &first.modes[k];
    let mut c = tracked_crossing(
        &point.setup,
        sweep.model,
        k,
        m,
        &first.roots,
        Bracket::at_start(first),
        damping_threshold,
    )?;
    c.from_sweep_start = true;
    Ok(c)
}

/// The crossing of the counted root group `which` at `point` (its `roots`, in `solution`):
/// the unstable member nearest the imaginary axis (the one that has just crossed).
pub(crate) fn counted_crossing(
    sweep: &SweepContext,
    point: &Evaluated,
    which: CountedRoots,
    roots: &[Root],
    solution: &Solution,
    bracket: Bracket,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let model = sweep.model;
    let bound = point.setup.neutral_bound();
    let candidates = UnstableCounts::members(roots, bound, which);
    let root = candidates
        .iter()
        .min_by(|x, y| x.value.re.total_cmp(&y.value.re))
        .copied()
        .ok_or_else(|| AnalysisError::numerical("no unstable root at a refined count change"))?;
    // A root judged at its own periodicity factor is in that factor's solution: solving
    // again from it (one iteration, it is converged) gives its eigenvector.
    let (own, n) = own_solution(sweep, point, root)?;
    *counts += n;
    let (solution, periodicity) = match &own {
        Some(own) => (&own.solution, own.periodicity_factor),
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
        kind: bracket.kind,
        instability,
        event: Event::Counted(which),
        mode: d.dominant_mode().unwrap_or_default(),
        tracked_mode: None,
        participation: d.participation,
        amplitude_participation: d.amplitude_participation,
        work_pairs: d.work_pairs,
        coupled_with: d.coupled_with,
        content: d.content,
        tip_pitch_deg_per_tip_flap_percent_r: d.tip_pitch,
        structural_participation: root.structural_participation,
        value: point.setup.value,
        rotor_speed_rad_s: point.setup.rotor.map(|r| r.rotor_speed_rad_s),
        // A real root's frequency is zero by definition (within the bound).
        eigenvalue: if is_real(root.value, bound) {
            Complex64::new(root.value.re, 0.0)
        } else {
            root.value
        },
        before_value: bracket.before_value,
        before_modes: bracket.before_modes.to_vec(),
        after_value: bracket.after_value,
        before_count: bracket.before_count,
        bracket_width: (bracket.after_value - bracket.before_value).abs(),
        bisections: bracket.bisections,
        from_sweep_start: false,
        periodicity_converged: None,
        damping_jump: false,
        neutral: None,
        damping_threshold: sweep.settings.damping_threshold,
    })
}

/// The counted group `which`, unstable at the sweep's first point: an onset at or before it.
pub(crate) fn at_sweep_start_counted(
    sweep: &SweepContext,
    first: &PointResult,
    which: CountedRoots,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let point = sweep.evaluate(first.value)?;
    let (roots, solution) = roots_at(sweep, &point, &first.modes, counts)?;
    let mut c = counted_crossing(
        sweep,
        &point,
        which,
        &roots,
        &solution,
        Bracket::at_start(first),
        counts,
    )?;
    c.from_sweep_start = true;
    Ok(c)
}
