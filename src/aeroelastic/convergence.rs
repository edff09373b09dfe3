//! Answers that say how converged they are (issue 9): an onset found again in another
//! discretisation of the same blade (twice the strips, or more modes), solving only around
//! its bracket rather than the whole sweep.
//!
//! The variant's modes are identified afresh (in vacuo, then with the loads switched on) at
//! the bracket's end where the event has not happened. A flutter onset follows the variant
//! mode most like the nominal one there (modal assurance of the physical shapes plus the
//! eigenvalue distance, as in the tracker); a real-root or untracked-root event follows the
//! count of unstable roots. From that end the variant is marched in steps of `step` (the
//! sweep's spacing) forward, or backward if the event has already happened there, until the
//! event is bracketed, at most [`MAX_STEPS`] steps; the bracket is then bisected to the
//! sweep's tolerance. An event not found within the march is `None`: the variant moved it by
//! more than [`MAX_STEPS`] steps, or lost it.

use super::setup::SweepProblem;
use super::sweep::{Crossing, Event, SweepSettings, evaluate, solve_point};
use super::tracking::{TrackedMode, mac, reference_scale};
use crate::analysis::RunControl;
use crate::error::AnalysisError;

/// Steps of the sweep's spacing that the variant's onset is searched for on either side.
pub const MAX_STEPS: usize = 8;

/// The parameter value at which `variant` shows the event of `crossing`, if found.
pub fn relocate(
    variant: &dyn SweepProblem,
    settings: &SweepSettings,
    crossing: &Crossing,
    step: f64,
    control: &RunControl,
) -> Result<Option<f64>, AnalysisError> {
    let model = crossing.model;
    let start = crossing.before_value;
    let point = evaluate(variant, start)?;
    let first = solve_point(&point, model, None, settings, control)?;
    // What "the event has happened" means in the variant.
    let threshold = crossing.damping_threshold;
    let margin = move |m: &TrackedMode| m.damping_ratio() - threshold;
    let happened: Box<dyn Fn(&super::sweep::PointResult) -> bool> = match crossing.event {
        Event::Tracked(k) => {
            let Some(nominal) = crossing.before_modes.get(k) else {
                return Ok(None);
            };
            let scale = nominal.eigenvalue.norm().max(reference_scale(&point.setup));
            let Some(index) = (0..first.modes.len()).min_by(|&x, &y| {
                let cost = |j: usize| {
                    let m = &first.modes[j];
                    (1.0 - mac(&nominal.shape, &m.shape))
                        + (m.eigenvalue - nominal.eigenvalue).norm() / scale
                };
                cost(x).total_cmp(&cost(y))
            }) else {
                return Ok(None);
            };
            let sign = margin(nominal).signum();
            Box::new(move |p| margin(&p.modes[index]).signum() != sign)
        }
        Event::Counted(which) => {
            let before = crossing.before_count;
            Box::new(move |p| p.counts().get(which) != before)
        }
    };
    let forward = !happened(&first);
    let direction = if forward { 1.0 } else { -1.0 };
    let mut previous = first;
    let mut found = None;
    for _ in 0..MAX_STEPS {
        control.checkpoint()?;
        let value = previous.value + direction * step;
        if value <= 0.0 {
            break;
        }
        let point = evaluate(variant, value)?;
        let next = solve_point(&point, model, Some(&previous.modes), settings, control)?;
        if happened(&next) == forward {
            found = Some((previous, next));
            break;
        }
        previous = next;
    }
    let Some((clear, done)) = found else {
        return Ok(None);
    };
    // `clear` has not had the event (forward) or has (backward); bisect between them.
    let (mut lo, mut hi) = if forward {
        (clear, done)
    } else {
        (done, clear)
    };
    let mut bisections = 0;
    while (hi.value - lo.value).abs() > settings.refine_tolerance && bisections < 60 {
        control.checkpoint()?;
        let mid = 0.5 * (lo.value + hi.value);
        let point = evaluate(variant, mid)?;
        let result = solve_point(&point, model, Some(&lo.modes), settings, control)?;
        bisections += 1;
        if happened(&result) == happened(&lo) {
            lo = result;
        } else {
            hi = result;
        }
    }
    Ok(Some(0.5 * (lo.value + hi.value)))
}
