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

/// Relative distance within which two Newton roots are one root: both solve T(s) to a
/// residual of 1e-10 of its norm.
pub(crate) const SAME_ROOT_RELATIVE: f64 = 1e-8;

/// How many times the iteration's tolerance two iterated roots may differ by and still be one:
/// a mode's periodicity or returning-wake iteration stops when its frequency moves by less
/// than `tolerance` (relative), so two modes that converge onto one self-consistent root end
/// where their own sequences stopped, up to about that tolerance apart (erato-class under
/// Loewy at 8 strips, 133 %: L3 and T1 on one root 2·10⁻⁷ apart, tolerance 10⁻⁶).
const SAME_ITERATED_ROOT_TOLERANCES: f64 = 10.0;

/// The fast path's modes, each converged by an iteration on its own frequency to `tolerance`
/// (relative), settled: two modes on one root are both rejected ([`distinct_or_none`], within
/// [`SAME_ITERATED_ROOT_TOLERANCES`] tolerances), and each rejected mode is re-done by `dense`
/// (mode index → the mode and its dense solves) and counted as a fallback in `counts`. A mode
/// re-done so can land on the root a Newton mode holds (one mode's iteration has two
/// self-consistent roots: erato-class under Loewy at 8 strips, 133 %, where Newton took T1 to
/// the root the dense iteration gives L3); that Newton mode is re-done too, until no two
/// modes share a root or every one that does is the dense iteration's, as on the dense path.
pub(crate) fn settled(
    mut modes: Vec<Option<TrackedMode>>,
    s_ref: f64,
    tolerance: f64,
    counts: &mut SolveCounts,
    mut dense: impl FnMut(usize) -> Result<(TrackedMode, usize), AnalysisError>,
) -> Result<Vec<TrackedMode>, AnalysisError> {
    let same_root = SAME_ROOT_RELATIVE.max(SAME_ITERATED_ROOT_TOLERANCES * tolerance);
    distinct_or_none(&mut modes, s_ref, same_root);
    let mut out = Vec::with_capacity(modes.len());
    let mut by_newton = Vec::with_capacity(modes.len());
    let mut redo = |k: usize, counts: &mut SolveCounts| {
        counts.fallbacks += 1;
        dense(k).map(|(m, solves)| {
            counts.dense += solves;
            m
        })
    };
    for (k, m) in modes.into_iter().enumerate() {
        by_newton.push(m.is_some());
        out.push(match m {
            Some(m) => m,
            None => redo(k, counts)?,
        });
    }
    while let Some(k) = newton_mode_on_a_dense_ones_root(&out, &by_newton, s_ref, same_root) {
        out[k] = redo(k, counts)?;
        by_newton[k] = false;
    }
    Ok(out)
}

/// A mode found by Newton (`by_newton`) whose root another mode of `modes` shares.
fn newton_mode_on_a_dense_ones_root(
    modes: &[TrackedMode],
    by_newton: &[bool],
    s_ref: f64,
    same_root: f64,
) -> Option<usize> {
    (0..modes.len()).filter(|&k| by_newton[k]).find(|&k| {
        let scale = modes[k].eigenvalue.norm().max(s_ref);
        (0..modes.len()).any(|j| {
            j != k && (modes[k].eigenvalue - modes[j].eigenvalue).norm() <= same_root * scale
        })
    })
}

/// Two modes converged onto one root (within `same_root` of max(|s|, `s_ref`)): neither is
/// trusted.
pub(crate) fn distinct_or_none(modes: &mut [Option<TrackedMode>], s_ref: f64, same_root: f64) {
    for a in 0..modes.len() {
        for b in a + 1..modes.len() {
            if let (Some(x), Some(y)) = (&modes[a], &modes[b]) {
                let scale = x.eigenvalue.norm().max(s_ref);
                if (x.eigenvalue - y.eigenvalue).norm() <= same_root * scale {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(name: &str, re: f64, im: f64) -> TrackedMode {
        TrackedMode {
            name: name.into(),
            eigenvalue: Complex64::new(re, im),
            modal: vec![],
            shape: vec![],
            confidence: 1.0,
            periodicity: None,
        }
    }

    /// The dense iteration's roots: mode 0 has two self-consistent roots, Newton found the one
    /// the dense iteration gives mode 1.
    fn dense(k: usize) -> Result<(TrackedMode, usize), AnalysisError> {
        Ok(match k {
            0 => (mode("T1", -2.0, 583.8), 3),
            _ => (mode("L3", -18.1, 561.38), 5),
        })
    }

    #[test]
    fn a_newton_mode_on_the_root_a_fallback_took_is_re_done_densely() {
        let mut counts = SolveCounts::default();
        let newton = vec![Some(mode("T1", -18.1, 561.380_1)), None];
        let out = settled(newton, 1.0, 1e-6, &mut counts, dense).unwrap();
        assert_eq!(out[0].eigenvalue, Complex64::new(-2.0, 583.8));
        assert_eq!(out[1].eigenvalue, Complex64::new(-18.1, 561.38));
        assert_eq!((counts.fallbacks, counts.dense), (2, 8));
    }

    #[test]
    fn distinct_newton_modes_are_kept_and_close_iterated_ones_are_both_re_done() {
        let mut counts = SolveCounts::default();
        let newton = vec![
            Some(mode("T1", -2.0, 583.0)),
            Some(mode("L3", -18.1, 561.0)),
        ];
        let out = settled(newton, 1.0, 1e-6, &mut counts, dense).unwrap();
        assert_eq!(out[0].eigenvalue, Complex64::new(-2.0, 583.0));
        assert_eq!(counts.fallbacks, 0);
        // 2·10⁻⁷ apart, within ten tolerances: one root, neither trusted
        let newton = vec![
            Some(mode("T1", -18.1, 561.38)),
            Some(mode("L3", -18.1, 561.38 * (1.0 + 2e-7))),
        ];
        let out = settled(newton, 1.0, 1e-6, &mut counts, dense).unwrap();
        assert_eq!(counts.fallbacks, 2);
        assert_eq!(out[0].eigenvalue, Complex64::new(-2.0, 583.8));
    }
}
