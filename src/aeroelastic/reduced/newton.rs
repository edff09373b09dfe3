//! Newton's method for one root of the reduced nonlinear eigenproblem.
//!
//! For F(s)·v = 0 (F = T of [`super::operator`], or a strip's bordered operator) with the
//! normalisation uᴴv = 1 (u = v0/‖v0‖², fixed by the start), Newton on [F(s)v; uᴴv - 1] = 0
//! is, eliminating the vector correction (Ruhe 1973; Güttel & Tisseur 2017, §4.3):
//!
//! ```text
//!     z = F(s_k)⁻¹ F'(s_k) v_k,    s_{k+1} = s_k - 1/(uᴴz),    v_{k+1} = z/(uᴴz)
//! ```
//!
//! quadratically convergent to a simple root. Each step is one complex LU of the n × n
//! (or (n + n_k) × (n + n_k)) matrix. The iteration stops when ‖F(s)v‖ / (‖F‖_F ‖v‖) is below
//! [`NewtonOptions::tolerance`] or the step |Δs| is below 1e-13·|s|; a root is accepted only
//! if the full system's residual ‖Ax - sx‖ / (‖A‖_F ‖x‖) of the reconstructed state vector is
//! below [`NewtonOptions::residual_tolerance`].
//!
//! **Which root.** Newton converges to some root near the start, not necessarily the one the
//! caller follows: two roots close together in s with different vectors is the typical trap.
//! The start therefore carries optional guards, checked on the converged root: the distance
//! |s - s0| at most `max_distance`, and the alignment |v0ᴴv| / (‖v0‖‖v‖) at least
//! `min_alignment`. A root that fails them is returned as [`FailureReason::WrongRoot`] with
//! where it went, never as a converged root.
//!
//! The left null vector w (wᴴF(s) = 0) is one inverse-iteration step, Fᴴw = v, at the
//! converged s (F is singular to working precision there, so one step suffices), repeated once,
//! on the F(s) that the convergence test evaluated.
//! Roots are returned with Im s ≥ 0, as the dense path does: a root found in the lower half
//! plane is replaced by its conjugate (F is real on the real axis, so conjugate roots pair).

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use num_complex::Complex64;

use super::operator::ReducedSystem;
use super::vectors::{
    full_left_vector, full_residual, full_right_vector, structural_participation,
};
use crate::aeroelastic::eigen::EigenPair;
use crate::error::AnalysisError;

/// Where Newton starts.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    pub value: Complex64,
    /// Start vector of the formulation: modal q (length n) for T(s), [q; x_k] for strip k's
    /// bordered operator.
    pub vector: Vec<Complex64>,
}

/// Iteration limits and acceptance checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Largest number of Newton steps (LU solves).
    pub max_steps: usize,
    /// Convergence on the reduced operator: ‖F(s)v‖ / (‖F‖_F‖v‖).
    pub tolerance: f64,
    /// Acceptance on the full system: ‖Ax - sx‖ / (‖A‖_F‖x‖).
    pub residual_tolerance: f64,
    /// Largest accepted |s - s0| [1/s].
    pub max_distance: Option<f64>,
    /// Smallest accepted alignment |v0ᴴv| / (‖v0‖‖v‖) with the start vector.
    pub min_alignment: Option<f64>,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            max_steps: 30,
            tolerance: 1e-14,
            residual_tolerance: 1e-10,
            max_distance: None,
            min_alignment: None,
        }
    }
}

/// Why Newton gave no root.
#[derive(Debug, Clone, PartialEq)]
pub enum FailureReason {
    /// The step cap was reached; `residual` is the reduced residual at the last iterate.
    NotConverged { residual: f64 },
    /// The Newton correction was not finite (singular F or uᴴz = 0) or F could not be
    /// evaluated (an iterate on a strip's pole).
    Breakdown,
    /// Converged, but to a root that fails the start's guards.
    WrongRoot { distance: f64, alignment: f64 },
    /// Converged on the reduced operator, but the full system's residual is too large.
    Residual { residual: f64 },
}

/// A failed Newton run: the caller falls back to the dense solve.
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonFailure {
    pub reason: FailureReason,
    pub steps: usize,
    /// The last iterate (for WrongRoot: the root it converged to).
    pub value: Complex64,
}

/// A root of the full system found on the reduced problem.
#[derive(Debug, Clone)]
pub struct ReducedRoot {
    /// s with Im s ≥ 0.
    pub value: Complex64,
    /// Newton steps (LU solves) taken.
    pub steps: usize,
    /// `Some(k)` if found on strip k's bordered operator (an aerodynamic root).
    pub bordered_strip: Option<usize>,
    /// Right and left modal vectors (T(s)q = 0, wᴴT(s) = 0).
    pub modal: Vec<Complex64>,
    pub modal_left: Vec<Complex64>,
    /// Full state eigenvector [q, sq, x_1 … x_S], unit 2-norm, as crate::aeroelastic::eigen.
    pub vector: Vec<Complex64>,
    /// Full left eigenvector ψ (ψᴴA = sψᴴ), scale arbitrary.
    pub left: Vec<Complex64>,
    /// Share of the participation factors in q, q̇ (crate::aeroelastic::eigen).
    pub structural_participation: f64,
    /// ‖Ax - sx‖ / (‖A‖_F‖x‖) of `vector`.
    pub residual: f64,
}

impl ReducedRoot {
    /// The root as the dense path reports it.
    pub fn to_eigen_pair(&self) -> EigenPair {
        EigenPair {
            value: self.value,
            vector: self.vector.clone(),
            leading_participation: self.structural_participation,
        }
    }
}

fn norm(v: &[Complex64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

fn mat_vec(m: &Mat<c64>, v: &[Complex64]) -> Vec<Complex64> {
    let mut out = vec![Complex64::new(0.0, 0.0); m.nrows()];
    for j in 0..m.ncols() {
        for (i, o) in out.iter_mut().enumerate() {
            *o += m[(i, j)] * v[j];
        }
    }
    out
}

fn to_column(v: &[Complex64]) -> Mat<c64> {
    Mat::from_fn(v.len(), 1, |i, _| v[i])
}

/// Newton on F(s)v = 0 from `start`; returns (s, v, steps) or the failure.
fn iterate<F>(
    operator: &F,
    start: &Start,
    options: &NewtonOptions,
) -> Result<(Complex64, Vec<Complex64>, usize, Mat<c64>), NewtonFailure>
where
    F: Fn(Complex64, &[Complex64]) -> Result<(Mat<c64>, Vec<Complex64>), AnalysisError>,
{
    let mut s = start.value;
    let fail = |reason, steps, value| NewtonFailure {
        reason,
        steps,
        value,
    };
    let v0_norm2 = start.vector.iter().map(|z| z.norm_sqr()).sum::<f64>();
    if !(v0_norm2 > 0.0 && v0_norm2.is_finite() && s.is_finite()) {
        return Err(fail(FailureReason::Breakdown, 0, s));
    }
    let u: Vec<Complex64> = start.vector.iter().map(|z| z / v0_norm2).collect();
    let mut v = start.vector.clone();
    let mut last_step = f64::INFINITY;
    for step in 0..=options.max_steps {
        let (f, dfv) = operator(s, &v).map_err(|_| fail(FailureReason::Breakdown, step, s))?;
        let r = mat_vec(&f, &v);
        let residual = norm(&r) / (f.norm_l2() * norm(&v));
        if !residual.is_finite() {
            return Err(fail(FailureReason::Breakdown, step, s));
        }
        if residual <= options.tolerance || last_step <= 1e-13 * s.norm() {
            return Ok((s, v, step, f));
        }
        if step == options.max_steps {
            return Err(fail(FailureReason::NotConverged { residual }, step, s));
        }
        let z = f.partial_piv_lu().solve(to_column(&dfv));
        let den: Complex64 = (0..z.nrows()).map(|i| u[i].conj() * z[(i, 0)]).sum();
        let delta = Complex64::new(1.0, 0.0) / den;
        if !delta.is_finite() {
            return Err(fail(FailureReason::Breakdown, step + 1, s));
        }
        s -= delta;
        v = (0..z.nrows()).map(|i| z[(i, 0)] * delta).collect();
        last_step = delta.norm();
        if !(s.is_finite() && v.iter().all(|x| x.is_finite())) {
            return Err(fail(FailureReason::Breakdown, step + 1, s));
        }
    }
    Err(fail(
        FailureReason::NotConverged {
            residual: f64::INFINITY,
        },
        options.max_steps,
        s,
    ))
}

/// The left null vector of F(s): two steps of inverse iteration on Fᴴ from `guess`, with
/// `f` = F(s) as the last Newton iterate evaluated it.
fn left_null_vector<F>(
    operator: &F,
    s: Complex64,
    guess: &[Complex64],
    f: Mat<c64>,
) -> Option<Vec<Complex64>>
where
    F: Fn(Complex64, &[Complex64]) -> Result<(Mat<c64>, Vec<Complex64>), AnalysisError>,
{
    let inverse_iteration = |f: &Mat<c64>| {
        let lu = f.partial_piv_lu();
        let mut w = to_column(guess);
        for _ in 0..2 {
            w = lu.solve_adjoint(&w);
            let n = w.norm_l2();
            if !(n.is_finite() && n > 0.0) {
                return None;
            }
            w *= faer::Scale(c64::new(1.0 / n, 0.0));
        }
        Some((0..w.nrows()).map(|i| w[(i, 0)]).collect::<Vec<_>>())
    };
    // At a root that is exact to the last bit F(s) is exactly singular and the LU breaks
    // down; the left vector is then taken a relative 1e-12 away, which changes it by as much.
    inverse_iteration(&f).or_else(|| {
        let sigma = s + Complex64::new(1e-12 * s.norm().max(1e-300), 0.0);
        operator(sigma, guess)
            .ok()
            .and_then(|(g, _)| inverse_iteration(&g))
    })
}

/// The eigenvalue and modal vector of one root of T(s) = 0 from `start`, with the start's
/// guards checked, but without the left vector, the full state vectors and the full system's
/// residual of [`newton_root`]: for the intermediate steps of an outer iteration (Wagner++'s
/// periodicity factor, the returning wake's frequency) whose last root is then accepted by
/// [`newton_root`] from where this one ended. Returns (s, q, steps) with Im s ≥ 0.
pub fn newton_value(
    sys: &ReducedSystem,
    start: &Start,
    options: &NewtonOptions,
) -> Result<(Complex64, Vec<Complex64>, usize), NewtonFailure> {
    if start.vector.len() != sys.mode_count {
        return Err(NewtonFailure {
            reason: FailureReason::Breakdown,
            steps: 0,
            value: start.value,
        });
    }
    let operator = |s: Complex64, v: &[Complex64]| sys.t_and_slope_times(s, v);
    let (s, v, steps, _) = iterate(&operator, start, options)?;
    guard(start, &v, s, steps, options)?;
    Ok(if s.im < 0.0 {
        (s.conj(), v.into_iter().map(|z| z.conj()).collect(), steps)
    } else {
        (s, v, steps)
    })
}

/// The start's guards on a converged root: distance and alignment (module documentation).
fn guard(
    start: &Start,
    v: &[Complex64],
    s: Complex64,
    steps: usize,
    options: &NewtonOptions,
) -> Result<(), NewtonFailure> {
    let alignment = {
        let dot: Complex64 = start.vector.iter().zip(v).map(|(a, b)| a.conj() * b).sum();
        dot.norm() / (norm(&start.vector) * norm(v))
    };
    let distance = (s - start.value).norm();
    if options.max_distance.is_some_and(|d| distance > d)
        || options.min_alignment.is_some_and(|a| alignment < a)
    {
        return Err(NewtonFailure {
            reason: FailureReason::WrongRoot {
                distance,
                alignment,
            },
            steps,
            value: s,
        });
    }
    Ok(())
}

/// One root of T(s) = 0 (`bordered = None`) or of strip k's bordered operator
/// (`bordered = Some(k)`, start vector [q; x_k]) from `start`, with its full right and left
/// eigenvectors, participation and residual; or why not.
pub fn newton_root(
    sys: &ReducedSystem,
    start: &Start,
    bordered: Option<usize>,
    options: &NewtonOptions,
    system_norm: f64,
) -> Result<ReducedRoot, NewtonFailure> {
    let n = sys.mode_count;
    let expected = match bordered {
        None => n,
        Some(k) => n + sys.strips.get(k).map_or(usize::MAX - n, |s| s.n_states),
    };
    if start.vector.len() != expected {
        return Err(NewtonFailure {
            reason: FailureReason::Breakdown,
            steps: 0,
            value: start.value,
        });
    }
    // Newton needs T(s) and T'(s)·v only; the bordered operator is small enough to form.
    let operator = |s: Complex64, v: &[Complex64]| match bordered {
        None => sys.t_and_slope_times(s, v),
        Some(k) => sys
            .bordered_and_derivative(s, k)
            .map(|(f, df)| (f, mat_vec(&df, v))),
    };
    let (s, v, steps, f) = iterate(&operator, start, options)?;
    guard(start, &v, s, steps, options)?;
    let breakdown = |steps| NewtonFailure {
        reason: FailureReason::Breakdown,
        steps,
        value: s,
    };
    let w = left_null_vector(&operator, s, &v, f).ok_or_else(|| breakdown(steps))?;
    // Conjugate a lower-half-plane root onto its upper-half partner.
    let (s, v, w) = if s.im < 0.0 {
        let c = |x: Vec<Complex64>| x.into_iter().map(|z| z.conj()).collect::<Vec<_>>();
        (s.conj(), c(v), c(w))
    } else {
        (s, v, w)
    };
    let kept_right = bordered.map(|k| (k, &v[n..]));
    let kept_left = bordered.map(|k| (k, &w[n..]));
    let mut vector =
        full_right_vector(sys, s, &v[..n], kept_right).map_err(|_| breakdown(steps))?;
    let left = full_left_vector(sys, s, &w[..n], kept_left).map_err(|_| breakdown(steps))?;
    let xn = norm(&vector);
    if !(xn > 0.0 && xn.is_finite()) {
        return Err(breakdown(steps));
    }
    for z in &mut vector {
        *z /= xn;
    }
    let residual = full_residual(sys, s, &vector, system_norm).map_err(|_| breakdown(steps))?;
    if residual.is_nan() || residual > options.residual_tolerance {
        return Err(NewtonFailure {
            reason: FailureReason::Residual { residual },
            steps,
            value: s,
        });
    }
    let structural_participation = structural_participation(sys, &vector, &left);
    Ok(ReducedRoot {
        value: s,
        steps,
        bordered_strip: bordered,
        modal: vector[..n].to_vec(),
        modal_left: w[..n].to_vec(),
        vector,
        left,
        structural_participation,
        residual,
    })
}
