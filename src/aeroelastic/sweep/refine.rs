//! A crossing refined between two grid points until its bracket is narrower than the
//! tolerance: by bisection, or for a tracked mode under [`Solver::Fast`] by safeguarded
//! Illinois steps on its damping ([`Illinois`]); and whether the refined crossing is a jump of
//! the damping rather than a smooth zero ([`damping_jump`]).

use super::crossing::{Bracket, counted_crossing, tracked_crossing};
use super::point::{Evaluated, SweepContext, roots_at, verdict_margin};
use super::settings::{Crossing, CrossingKind, PointResult};
use crate::aeroelastic::classification::{CountedRoots, is_real, is_unstable};
use crate::aeroelastic::problem::solution::SolveCounts;
use crate::aeroelastic::problem::solve::Solver;
use crate::aeroelastic::tracking::TrackedMode;
use crate::error::AnalysisError;

/// Bisection steps after which a bracket is accepted whatever its width.
const MAX_BISECTIONS: usize = 60;

/// A bracket end's solve: the point's result and the point.
struct Solved {
    result: PointResult,
    point: Evaluated,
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
/// refinement stopped by `MAX_BISECTIONS` has a wide bracket and is not flagged by this.
/// `grid` is the grid bracket ((a, m_a), (b, m_b)), `ends` the final one.
pub fn damping_jump(grid: ((f64, f64), (f64, f64)), ends: ((f64, f64), (f64, f64))) -> bool {
    let ((a, m_a), (b, m_b)) = grid;
    let ((lo, m_lo), (hi, m_hi)) = ends;
    let slope = (m_b - m_a).abs() / (b - a).abs().max(f64::MIN_POSITIVE);
    let smooth = (JUMP_SLOPE_FACTOR * slope * (hi - lo).abs()).max(JUMP_DAMPING_RATIO);
    m_lo.abs().max(m_hi.abs()) > smooth
}

/// Bisection (Illinois steps under [`Solver::Fast`]) of the damping crossing of mode `k`
/// between points `a` and `b`.
pub(crate) fn refine_tracked(
    sweep: &SweepContext,
    (a, b): (&PointResult, &PointResult),
    k: usize,
    damping_threshold: f64,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let settings = sweep.settings;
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
    let mut lo_result: Option<Solved> = None;
    let mut hi_result: Option<Solved> = None;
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
        let point = sweep.evaluate(x)?;
        let result = sweep.solve(&point, Some(&lo_modes))?;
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
            lo_result = Some(Solved { result, point });
        } else {
            hi = x;
            hi_modes = Some(result.modes.clone());
            hi_result = Some(Solved { result, point });
        }
    }
    let (side, end) = match kind {
        CrossingKind::Onset => (hi_result, b),
        CrossingKind::Offset => (lo_result, a),
    };
    let Solved { result, point } = match side {
        Some(found) => found,
        None => Solved {
            result: end.clone(),
            point: sweep.evaluate(end.value)?,
        },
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
    let bracket = Bracket {
        kind,
        before_value: lo,
        before_modes: &lo_modes,
        before_count: 0,
        after_value: hi,
        bisections,
    };
    let mut crossing = tracked_crossing(
        &point.setup,
        sweep.model,
        k,
        m,
        &result.roots,
        bracket,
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

/// A counted bisection's outcome: the final bracket, the modes tracked at its ends, the steps.
struct CountBisection {
    kind: CrossingKind,
    before: usize,
    lo: f64,
    hi: f64,
    lo_modes: Vec<TrackedMode>,
    hi_modes: Vec<TrackedMode>,
    bisections: usize,
}

/// Bisection of a change of `count` between points `a` and `b` (the modes tracked from the
/// lower end at each midpoint).
fn bisect_count(
    sweep: &SweepContext,
    (a, b): (&PointResult, &PointResult),
    count: &dyn Fn(&PointResult) -> usize,
    counts: &mut SolveCounts,
) -> Result<CountBisection, AnalysisError> {
    let settings = sweep.settings;
    let before = count(a);
    let kind = if count(b) > before {
        CrossingKind::Onset
    } else {
        CrossingKind::Offset
    };
    let (mut lo, mut hi) = (a.value, b.value);
    let (mut lo_modes, mut hi_modes) = (a.modes.clone(), b.modes.clone());
    let mut bisections = 0;
    while hi - lo > settings.refine_tolerance && bisections < MAX_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let point = sweep.evaluate(mid)?;
        let result = sweep.solve(&point, Some(&lo_modes))?;
        *counts += result.solves;
        bisections += 1;
        if count(&result) == before {
            lo = mid;
            lo_modes = result.modes;
        } else {
            hi = mid;
            hi_modes = result.modes;
        }
    }
    Ok(CountBisection {
        kind,
        before,
        lo,
        hi,
        lo_modes,
        hi_modes,
        bisections,
    })
}

/// The unstable oscillatory roots of a point, tracked or not.
fn unstable_oscillatory(p: &PointResult) -> usize {
    p.roots
        .iter()
        .filter(|r| is_unstable(r.value, p.neutral_bound) && !is_real(r.value, p.neutral_bound))
        .count()
}

/// Bisection of a change of the count `which` between points `a` and `b`.
///
/// The untracked oscillatory count also changes where the tracker, across a grid step, files
/// a mode on another root: a mode that went unstable inside the bracket is then "untracked"
/// at `b` only. The midpoints, tracked in small steps, keep it tracked, so no midpoint shows
/// the change and the bisection collapses onto `b`, reporting a root unstable for a while as
/// an onset there (measured: 7ad-like at 4 modes and 4 strips, 40-200 % in 5 points under
/// Wagner+, T1 at 200 % with Re s = +11.5 where it crosses at 184.5 %). When no midpoint
/// showed the change and the count of all unstable oscillatory roots, which no tracking
/// decides, changes across the bracket too, that count is bisected instead, and the onset is
/// the root that crossed, tracked or not.
pub(crate) fn refine_counted(
    sweep: &SweepContext,
    (a, b): (&PointResult, &PointResult),
    which: CountedRoots,
    counts: &mut SolveCounts,
) -> Result<Crossing, AnalysisError> {
    let mut run = bisect_count(sweep, (a, b), &|p| p.counts().get(which), counts)?;
    let mut any_oscillatory = false;
    if which == CountedRoots::UntrackedOscillatory
        && run.hi == b.value
        && run.bisections > 0
        && unstable_oscillatory(a) != unstable_oscillatory(b)
    {
        run = bisect_count(sweep, (a, b), &unstable_oscillatory, counts)?;
        any_oscillatory = true;
    }
    let CountBisection {
        kind,
        before,
        lo,
        hi,
        lo_modes,
        hi_modes,
        bisections,
    } = run;
    // The unstable side: after an onset, before an offset.
    let (value, modes) = match kind {
        CrossingKind::Onset => (hi, &hi_modes),
        CrossingKind::Offset => (lo, &lo_modes),
    };
    let point = sweep.evaluate(value)?;
    let (mut roots, solution) = roots_at(sweep, &point, modes, counts)?;
    if any_oscillatory {
        // the root that crossed may be a tracked mode's: every oscillatory root is a candidate
        for r in &mut roots {
            r.tracked = false;
        }
    }
    let bracket = Bracket {
        kind,
        before_value: lo,
        before_modes: &lo_modes,
        before_count: before,
        after_value: hi,
        bisections,
    };
    counted_crossing(sweep, &point, which, &roots, &solution, bracket, counts)
}
