//! What the fast paths' Newton iterations share: the jump bound a root may move by, one
//! counted Newton step for the eigenvalue alone, a null vector to start from, and the check
//! that no two modes converged onto one root.

use faer::linalg::solvers::Solve;
use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::aeroelastic::problem::solution::{SolveCounts, physical_shape};
use crate::aeroelastic::reduced::{
    NewtonOptions, ReducedRoot, ReducedSystem, Start, newton_root, newton_value,
};
use crate::aeroelastic::tracking::{LOW_CONFIDENCE, PeriodicityIteration, TrackedMode, mac};
use crate::error::AnalysisError;

/// Largest relative move |s - s_prev| / max(|s_prev|, s_ref) of a mode's root that Newton
/// accepts: the jump at which the join's confidence MAC·exp(-jump/0.3) falls below
/// [`crate::aeroelastic::tracking::LOW_CONFIDENCE`] with MAC = 1, 0.3·ln(1/0.6) = 0.153.
pub const JUMP_BOUND: f64 = 0.153;

/// Mode `prev` at the Newton root `value` with full eigenvector `vector` (modal part its first
/// `n` entries, shape through `basis`), when the join keeps the tracking's
/// [`LOW_CONFIDENCE`]: MAC · exp(-jump/0.3), the jump relative to max(|s_prev|, `s_ref`).
pub(crate) fn accepted(
    prev: &TrackedMode,
    value: Complex64,
    vector: &[Complex64],
    n: usize,
    basis: &DMatrix<f64>,
    s_ref: f64,
    periodicity: PeriodicityIteration,
) -> Option<TrackedMode> {
    let modal = vector[..n].to_vec();
    let shape = physical_shape(basis, &modal);
    let jump = (value - prev.eigenvalue).norm() / prev.eigenvalue.norm().max(s_ref);
    let confidence = mac(&prev.shape, &shape) * (-jump / 0.3).exp();
    (confidence >= LOW_CONFIDENCE).then(|| TrackedMode {
        name: prev.name.clone(),
        eigenvalue: value,
        modal,
        shape,
        confidence,
        periodicity: Some(periodicity),
    })
}

/// The fast path's modes, settled: two modes on one root are both rejected
/// ([`distinct_or_none`]), and each rejected mode is re-done by `dense` (mode index → the
/// mode and its dense solves) and counted as a fallback in `counts`.
pub(crate) fn settled(
    mut modes: Vec<Option<TrackedMode>>,
    s_ref: f64,
    counts: &mut SolveCounts,
    mut dense: impl FnMut(usize) -> Result<(TrackedMode, usize), AnalysisError>,
) -> Result<Vec<TrackedMode>, AnalysisError> {
    distinct_or_none(&mut modes, s_ref);
    let mut out = Vec::with_capacity(modes.len());
    for (k, m) in modes.into_iter().enumerate() {
        match m {
            Some(m) => out.push(m),
            None => {
                counts.fallbacks += 1;
                let (m, solves) = dense(k)?;
                counts.dense += solves;
                out.push(m);
            }
        }
    }
    Ok(out)
}

/// Two modes converged onto one root: neither is trusted.
pub(crate) fn distinct_or_none(modes: &mut [Option<TrackedMode>], s_ref: f64) {
    for a in 0..modes.len() {
        for b in a + 1..modes.len() {
            if let (Some(x), Some(y)) = (&modes[a], &modes[b]) {
                let scale = x.eigenvalue.norm().max(s_ref);
                if (x.eigenvalue - y.eigenvalue).norm() <= 1e-8 * scale {
                    modes[a] = None;
                    modes[b] = None;
                }
            }
        }
    }
}

/// One Newton solve on T(s) for the eigenvalue alone, from root `s` and modal vector `q`,
/// counted in `counts` (the solve and its LUs, failed or not): the new root and its modal
/// vector, or `None` when Newton fails a check. The periodicity, own-periodicity and
/// returning-wake iterations each take one per step.
pub(crate) fn counted_newton_value(
    sys: &ReducedSystem,
    s: Complex64,
    q: &[Complex64],
    options: &NewtonOptions,
    counts: &mut SolveCounts,
) -> Option<(Complex64, Vec<Complex64>)> {
    let start = Start {
        value: s,
        vector: q.to_vec(),
    };
    counts.newton += 1;
    match newton_value(sys, &start, options) {
        Ok((value, modal, steps)) => {
            counts.lu += steps;
            Some((value, modal))
        }
        Err(failure) => {
            counts.lu += failure.steps;
            None
        }
    }
}

/// An approximate null vector of T(s) at (or next to) a root s: one inverse-iteration step
/// from a vector of ones, T shifted by a relative 1e-10 so that its LU exists; `None` if it
/// breaks down.
pub(crate) fn null_vector(sys: &ReducedSystem, s: Complex64, s_ref: f64) -> Option<Vec<Complex64>> {
    let n = sys.mode_count;
    let ones = vec![Complex64::new(1.0, 0.0); n];
    let shifted = s + Complex64::new(1e-10 * s.norm().max(s_ref), 0.0);
    let (t, _) = sys.t_and_slope_times(shifted, &ones).ok()?;
    let column = faer::Mat::from_fn(n, 1, |i, _| ones[i]);
    let z = t.partial_piv_lu().solve(&column);
    let norm = z.norm_l2();
    (norm.is_finite() && norm > 0.0).then(|| (0..n).map(|i| z[(i, 0)] / norm).collect())
}

/// The full root (vectors, structural participation, the full system's residual checked
/// against `norm` = ‖A‖_F) where an eigenvalue-only iteration ended at `s`, `q`: one
/// [`newton_root`] from there, its steps counted in `counts`, failed or not; `None` when it
/// fails a check.
pub(crate) fn counted_newton_root(
    sys: &ReducedSystem,
    s: Complex64,
    q: Vec<Complex64>,
    options: &NewtonOptions,
    norm: f64,
    counts: &mut SolveCounts,
) -> Option<ReducedRoot> {
    let start = Start {
        value: s,
        vector: q,
    };
    match newton_root(sys, &start, None, options, norm) {
        Ok(root) => {
            counts.lu += root.steps;
            Some(root)
        }
        Err(failure) => {
            counts.lu += failure.steps;
            None
        }
    }
}
