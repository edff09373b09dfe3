//! Answers that say how converged they are (the discretisation check of docs/MODEL.md §5.6): an onset found again in another
//! discretisation of the same blade (twice the strips, or more modes), solving only around
//! its bracket rather than the whole sweep.
//!
//! The variant's modes are identified afresh (in vacuo, then with the loads switched on) at
//! the bracket's end where the event has not happened. What is followed from there is the
//! specific root of the event, never a count (a count of untracked roots depends on the
//! tracking path, and the variant's may differ):
//!
//! - a tracked mode's crossing follows the variant mode most like the nominal one there
//!   (modal assurance of the physical shapes plus the eigenvalue distance, as in the
//!   tracker), and the event is its damping margin changing sign;
//! - a real-root or untracked-root event follows the variant root nearest the nominal
//!   crossing root (`|Δs| / max(|s|, s_ref) + |Δπ|`, π the structural participation, among
//!   roots of the same class, real or oscillatory), then from point to point the root nearest
//!   the one followed before; the event is that root's Re s passing the neutral bound σ_0.
//!
//! From the start the variant is marched in steps of `step` (the sweep's spacing) forward, or
//! backward if the event has already happened there, until the event is bracketed: at most
//! [`MAX_STEPS`] steps, then up to [`MAX_WIDENING_STEPS`] more, each twice the one before, and
//! never further than the sweep's range from the start. A fine grid's spacing so does not
//! narrow the search below what a discretisation can move an onset (7ad-like's divergence moves
//! about 4 points with 4 more modes: 8 steps of a 65-point sweep over 40-200 %, but 12 of a
//! 500-point one). The bracket is then bisected to the sweep's tolerance (under the fast
//! solver refined by Illinois steps on the event's signed distance, `Illinois`). The root found
//! on the unstable side must be of the nominal onset's kind (flutter, divergence,
//! aerodynamic). An event not found within the march, or found as another kind, is
//! [`Relocation::Lost`] with the reason, which the caller reports as a warning.

use super::point::{evaluate, solve_point};
use super::refine::Illinois;
use super::settings::{Crossing, Event, PointResult, Solver, SweepSettings};
use crate::aeroelastic::classification::{CountedRoots, Root, is_real, is_unstable, kind_of};
use crate::aeroelastic::problem::setup::SweepProblem;
use crate::aeroelastic::tracking::{mac, reference_scale};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Steps of the sweep's spacing that the variant's onset is searched for on either side.
pub const MAX_STEPS: usize = 8;

/// Further steps of the search once the spacing's have not bracketed the event, each twice
/// the one before (the ninth is two spacings, the sixteenth 256): at most 518 spacings in all,
/// and at most the sweep's range.
pub const MAX_WIDENING_STEPS: usize = 8;

/// What the variant gave.
#[derive(Debug, Clone, PartialEq)]
pub enum Relocation {
    /// The event's parameter value in the variant.
    Found(f64),
    /// Why the event was not found.
    Lost(String),
}

/// The thing followed through the variant.
enum Follower {
    /// Tracked mode `index` of the variant, and the sign of its damping margin before.
    Mode { index: usize, sign: f64 },
    /// A root of the counted group.
    Root,
}

/// A variant's solution with the root followed in it (counted events).
struct Probe {
    result: PointResult,
    root: Option<Root>,
}

/// The root of `roots` nearest `target` (eigenvalue distance over `scale` plus the difference
/// of structural participation), among those `admit` lets through.
fn nearest(
    roots: &[Root],
    target: &Root,
    scale: f64,
    admit: impl Fn(&Root) -> bool,
) -> Option<Root> {
    roots
        .iter()
        .filter(|r| admit(r))
        .min_by(|x, y| {
            let cost = |r: &Root| {
                (r.value - target.value).norm() / target.value.norm().max(scale)
                    + (r.structural_participation - target.structural_participation).abs()
            };
            cost(x).total_cmp(&cost(y))
        })
        .copied()
}

/// The parameter value at which `variant` shows the event of `crossing`.
pub fn relocate(
    variant: &dyn SweepProblem,
    settings: &SweepSettings,
    crossing: &Crossing,
    step: f64,
    control: &RunControl,
) -> Result<Relocation, AnalysisError> {
    let model = crossing.model;
    let start = crossing.before_value;
    let point = evaluate(variant, start)?;
    let scale = reference_scale(&point.setup);
    let first = solve_point(&point, model, None, settings, control, false)?;
    let threshold = crossing.damping_threshold;
    let margin = |p: &PointResult, index: usize| p.modes[index].damping_ratio() - threshold;
    let (follower, first_root) = match crossing.event {
        Event::Tracked(k) => {
            let Some(nominal) = crossing.before_modes.get(k) else {
                return Ok(Relocation::Lost(
                    "its mode is not in the nominal sweep".into(),
                ));
            };
            let mode_scale = nominal.eigenvalue.norm().max(scale);
            let Some(index) = (0..first.modes.len()).min_by(|&x, &y| {
                let cost = |j: usize| {
                    let m = &first.modes[j];
                    (1.0 - mac(&nominal.shape, &m.shape))
                        + (m.eigenvalue - nominal.eigenvalue).norm() / mode_scale
                };
                cost(x).total_cmp(&cost(y))
            }) else {
                return Ok(Relocation::Lost("the variant has no modes".into()));
            };
            let sign = (nominal.damping_ratio() - threshold).signum();
            (Follower::Mode { index, sign }, None)
        }
        Event::Counted(which) => {
            let target = Root {
                value: crossing.eigenvalue,
                structural_participation: crossing.structural_participation,
                tracked: false,
            };
            let bound = first.neutral_bound;
            let class = move |r: &Root| match which {
                CountedRoots::Real => is_real(r.value, bound),
                CountedRoots::UntrackedOscillatory => !is_real(r.value, bound),
            };
            let Some(root) = nearest(&first.roots, &target, scale, class) else {
                return Ok(Relocation::Lost(
                    "the variant has no root of its class at the bracket".into(),
                ));
            };
            (Follower::Root, Some(root))
        }
    };
    let happened = |probe: &Probe| match (&follower, &probe.root) {
        (Follower::Mode { index, sign }, _) => margin(&probe.result, *index).signum() != *sign,
        (Follower::Root, Some(r)) => is_unstable(r.value, probe.result.neutral_bound),
        (Follower::Root, None) => false,
    };
    // The root followed into `result` from `from`.
    let follow = |result: PointResult, from: Option<&Root>| -> Probe {
        let root = from.and_then(|f| nearest(&result.roots, f, scale, |_| true));
        Probe { result, root }
    };
    let first = Probe {
        result: first,
        root: first_root,
    };
    let forward = !happened(&first);
    let direction = if forward { 1.0 } else { -1.0 };
    let mut previous = first;
    let mut found = None;
    let reach = match settings.values.as_slice() {
        [first, .., last] => (last - first).abs(),
        _ => 0.0,
    }
    .max(MAX_STEPS as f64 * step);
    let mut stride = step;
    for k in 0..MAX_STEPS + MAX_WIDENING_STEPS {
        control.checkpoint()?;
        if k >= MAX_STEPS {
            stride *= 2.0;
        }
        let value = previous.result.value + direction * stride;
        if value <= 0.0 || (value - start).abs() > reach * (1.0 + 1e-9) {
            break;
        }
        let point = evaluate(variant, value)?;
        let next = solve_point(
            &point,
            model,
            Some(&previous.result.modes),
            settings,
            control,
            false,
        )?;
        let next = follow(next, previous.root.as_ref());
        if happened(&next) == forward {
            found = Some((previous, next));
            break;
        }
        previous = next;
    }
    let Some((clear, done)) = found else {
        return Ok(Relocation::Lost(
            "not found within the sweep's range of its bracket".into(),
        ));
    };
    // Order the bracket by the parameter; bisect, following from the lower end.
    let (mut lo, mut hi) = if forward {
        (clear, done)
    } else {
        (done, clear)
    };
    // The event's signed distance, positive once it has happened: what the fast solver's
    // Illinois steps refine (NaN when a followed root is lost, which leaves bisection).
    let distance = |probe: &Probe| match (&follower, &probe.root) {
        (Follower::Mode { index, sign }, _) => -*sign * margin(&probe.result, *index),
        (Follower::Root, Some(r)) => r.value.re - probe.result.neutral_bound,
        (Follower::Root, None) => f64::NAN,
    };
    let mut secant = match settings.solver {
        Solver::Fast => Illinois::new(
            lo.result.value,
            distance(&lo),
            hi.result.value,
            distance(&hi),
        )
        .filter(|_| {
            (distance(&lo) > 0.0) == happened(&lo) && (distance(&hi) > 0.0) == happened(&hi)
        }),
        Solver::Dense => None,
    };
    let mut bisections = 0;
    while (hi.result.value - lo.result.value).abs() > settings.refine_tolerance && bisections < 60 {
        control.checkpoint()?;
        let x = match &secant {
            Some(s) => s.next(settings.refine_tolerance),
            None => 0.5 * (lo.result.value + hi.result.value),
        };
        let point = evaluate(variant, x)?;
        let result = solve_point(
            &point,
            model,
            Some(&lo.result.modes),
            settings,
            control,
            false,
        )?;
        let probe = follow(result, lo.root.as_ref());
        bisections += 1;
        let lo_side = happened(&probe) == happened(&lo);
        let d = distance(&probe);
        match &mut secant {
            Some(s) if d.is_finite() && (d > 0.0) == happened(&probe) => s.update(x, d, lo_side),
            // A distance that disagrees with the verdict (a zero, a lost root): bisect on.
            _ => secant = None,
        }
        if lo_side {
            lo = probe;
        } else {
            hi = probe;
        }
    }
    // The kind on the unstable side must be the nominal onset's.
    let unstable = if happened(&hi) { &hi } else { &lo };
    let kind = match (&follower, &unstable.root) {
        (Follower::Mode { index, .. }, _) => {
            let s = unstable.result.modes[*index].eigenvalue;
            if is_real(s, unstable.result.neutral_bound) {
                None
            } else {
                Some(crossing.instability)
            }
        }
        (Follower::Root, Some(r)) => {
            let which = if is_real(r.value, unstable.result.neutral_bound) {
                CountedRoots::Real
            } else {
                CountedRoots::UntrackedOscillatory
            };
            Some(kind_of(r, which))
        }
        (Follower::Root, None) => None,
    };
    if kind != Some(crossing.instability) {
        return Ok(Relocation::Lost(format!(
            "the root it follows goes unstable as {} instead",
            kind.map_or("a real root", |k| k.name())
        )));
    }
    Ok(Relocation::Found(0.5 * (lo.result.value + hi.result.value)))
}
