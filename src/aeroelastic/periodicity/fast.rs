//! The Wagner++ periodicity iteration without dense re-solves (`solver: fast` on the
//! collective).
//!
//! The wake periodicity factor P = cos(2πω/(N_bΩ)) enters the strips' inflow only linearly, so
//! the assembled system is exactly affine in it:
//!
//! ```text
//!     A(P) = A0 + P·ΔA,     A0 = A(0),  ΔA = A(1) - A(0)
//! ```
//!
//! (ΔA is non-zero only in the inflow columns; tests/physics/fast_periodicity.rs checks the identity on the erato-like
//! blade). The dense path (`dense::track_modes`) re-solves the whole eigenproblem of A(P)
//! once per mode per periodicity iteration. Here each mode's iteration is the same fixed-point
//! sequence `P_i = factor(ω_i)`, `ω_{i+1} = Im s(A(P_i))`, ended by the same relative test, but
//! each eigenpair of A(P_i) is found by Newton on the reduced nonlinear eigenproblem
//! T(s; P_i)·q = 0 (crate::aeroelastic::reduced: the structure plus each strip's Schur
//! complement, P entering through the strips' inflow blocks), an n × n problem where A(P) is
//! N × N (N = 2n + Σ n_s): one n × n complex LU and O(S·n²) work per Newton step, linear in the
//! strip count, where inverse iteration on A(P) costs an N × N LU:
//!
//! ```text
//!     z = T(s_k)⁻¹ T'(s_k) q_k,    s_{k+1} = s_k - 1/(uᴴz),    q_{k+1} = z/(uᴴz)
//! ```
//!
//! started at the previous sweep point's eigenvalue and the modal part of the mode's
//! eigenvector in the system at P = 1, which the point solves densely anyway for its
//! aerodynamic roots (their own frequency is zero, where P = 1). So every root of the coupled
//! system stays accounted for exactly as on the dense path: the aerodynamic roots, and any
//! unstable one among them, come from that dense solve; only the structural modes'
//! P-iteration changes method. The full eigenvector [q, s·q, x_1 … x_S] is rebuilt from q
//! (each strip's states x_s = R_s⁻¹B_s(s)Φ_sᵀq) and normalised as the dense solve's.
//! [`rayleigh_quotient_iteration`] on A0 + P·ΔA, the method this replaced, stays as a public
//! tool (tests/physics/fast_periodicity.rs checks it against the dense solve).
//!
//! Each factor's reduced system is interpolated between those at P = 0 and 1
//! ([`ReducedSystem::affine_at`]; the premise checked per point against the system at
//! P = -1, [`ReducedSystem::is_affine`], else rebuilt), and the intermediate iterations take
//! the eigenvalue alone ([`crate::aeroelastic::reduced::newton_value`]): the last one's vectors, left
//! vector and full residual come from [`crate::aeroelastic::reduced::newton_root`] started where the
//! iteration ended.
//!
//! A converged pair is accepted only if (o) it lies within [`JUMP_BOUND`] of the previous
//! point's root (relative), (a) the full system's residual of the rebuilt vector is
//! ‖A x - s x‖ ≤ 1e-10·‖A‖_F (unit x; [`crate::aeroelastic::reduced::NewtonOptions`], computed without
//! forming A), (b) its join to the previous point's mode has at least the tracking's
//! [`crate::aeroelastic::tracking::LOW_CONFIDENCE`], and (c) no other mode converged onto the same root.
//! A mode failing any check, or whose Newton iteration fails (step cap, breakdown, residual),
//! is re-done by the dense iteration, and counted as a fallback in the returned
//! [`SolveCounts`]; the Newton solves and their steps (the n × n LUs) are counted there too.

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use super::dense;
use super::newton::{JUMP_BOUND, accepted, counted_newton_root, counted_newton_value, settled};
use crate::aero::AeroModel;
use crate::aeroelastic::classification::Root;
use crate::aeroelastic::problem::setup::PointSetup;
use crate::aeroelastic::problem::solution::SolveCounts;
use crate::aeroelastic::problem::solve::solve_shared;
use crate::aeroelastic::reduced::{NewtonOptions, ReducedSystem, system_norm_frobenius};
use crate::aeroelastic::system::assemble;
use crate::aeroelastic::tracking::{
    PeriodicityIteration, TrackContext, TrackedMode, all_roots, join,
};
use crate::error::AnalysisError;

/// Relative residual ‖A x - s x‖ / ‖A‖_F (unit x) below which an inverse-iteration pair is
/// accepted: a backward error a few hundred times the rounding of a dense solve.
pub const RESIDUAL_TOLERANCE: f64 = 1e-12;

/// Factorisations (Rayleigh-quotient steps) per eigenpair before the pair is given up (they
/// converge quadratically: 3-4 from the previous point's pair).
const MAX_RQI_STEPS: usize = 12;

/// Back-substitutions with one LU before it is given up for a new shift.
const MAX_BACK_SUBSTITUTIONS: usize = 30;

/// A(P) = A0 + P·ΔA of one point for one model.
pub struct AffineSystem {
    pub a0: Mat<f64>,
    pub delta: Mat<f64>,
    pub mode_count: usize,
}

impl AffineSystem {
    /// Assembles A(0) and A(1) of `setup` for `model` at full coupling.
    pub fn assemble(setup: &PointSetup, model: AeroModel) -> Result<Self, AnalysisError> {
        let a1 = assemble(&setup.structure, &setup.strips_for(model, 1.0), 1.0)?;
        let a0 = assemble(&setup.structure, &setup.strips_for(model, 0.0), 1.0)?;
        let delta = &a1.a - &a0.a;
        Ok(Self {
            a0: a0.a,
            delta,
            mode_count: a1.mode_count,
        })
    }

    /// A(P), complex.
    pub fn at(&self, p: f64) -> Mat<Complex64> {
        let n = self.a0.nrows();
        Mat::from_fn(n, n, |i, j| {
            Complex64::new(self.a0[(i, j)] + p * self.delta[(i, j)], 0.0)
        })
    }
}

/// The eigenpair of `a` nearest the start (`s`, `x`); `None` if it does not reach the residual
/// tolerance. Adds the LUs done to `lu`.
///
/// Inverse iteration with the LU of A - σI kept while it converges fast, and refactored at the
/// current Rayleigh quotient (a Rayleigh-quotient step, quadratic) when it does not: from a
/// nearby start one LU and a few O(n²) back-substitutions usually suffice, where pure RQI
/// would factor at every step.
pub fn rayleigh_quotient_iteration(
    a: &Mat<Complex64>,
    mut s: Complex64,
    x: &[Complex64],
    lu: &mut usize,
) -> Option<(Complex64, Vec<Complex64>)> {
    let n = a.nrows();
    let norm_a = a.norm_l2().max(f64::MIN_POSITIVE);
    let mut x = Mat::from_fn(n, 1, |i, _| x[i]);
    normalise(&mut x)?;
    let residual_of = |x: &Mat<Complex64>, s: Complex64| {
        let ax = a * x;
        (0..n)
            .map(|i| (ax[(i, 0)] - s * x[(i, 0)]).norm_sqr())
            .sum::<f64>()
            .sqrt()
    };
    let rayleigh = |x: &Mat<Complex64>| {
        let ax = a * x;
        (0..n)
            .map(|i| x[(i, 0)].conj() * ax[(i, 0)])
            .sum::<Complex64>()
    };
    let mut residual = f64::INFINITY;
    'factorisations: for _ in 0..MAX_RQI_STEPS {
        let mut shifted = a.clone();
        for i in 0..n {
            shifted[(i, i)] -= s;
        }
        *lu += 1;
        let factors = shifted.partial_piv_lu();
        for _ in 0..MAX_BACK_SUBSTITUTIONS {
            let mut y = factors.solve(&x);
            if normalise(&mut y).is_none() {
                // (A - σI) singular to working precision: σ is an eigenvalue and x its vector.
                break 'factorisations;
            }
            x = y;
            let q = rayleigh(&x);
            let r = residual_of(&x, q);
            let slow = r > 0.25 * residual;
            s = q;
            residual = r;
            if residual <= 0.1 * RESIDUAL_TOLERANCE * norm_a {
                break 'factorisations;
            }
            if slow {
                // Linear convergence too slow for this shift: refactor at the new quotient.
                continue 'factorisations;
            }
        }
    }
    let residual = residual_of(&x, s);
    (s.re.is_finite() && s.im.is_finite() && residual <= RESIDUAL_TOLERANCE * norm_a)
        .then(|| (s, (0..n).map(|i| x[(i, 0)]).collect()))
}

/// Scales `x` to unit 2-norm; `None` if it is zero or not finite.
fn normalise(x: &mut Mat<Complex64>) -> Option<()> {
    let norm = x.norm_l2();
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    for i in 0..x.nrows() {
        x[(i, 0)] /= norm;
    }
    Some(())
}

/// [`dense::track_modes`] with the periodicity iteration by Newton on the reduced problem
/// T(s; P) (module documentation); the same result, and what it cost. Models without
/// periodicity, and airstream problems, take the dense path's single solve, which is their
/// floor. The returning wake off the collective is [`super::returning_wake`]'s.
pub(crate) fn track_modes(
    ctx: &TrackContext,
    previous: &[TrackedMode],
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let TrackContext {
        setup,
        basis,
        model,
        tolerance,
        max_iterations,
        control,
    } = *ctx;
    let s_ref = ctx.s_ref();
    let Some(rotor) = setup
        .rotor
        .filter(|r| model.has_periodicity() && r.drives_uniform_inflow())
    else {
        return dense::track_modes(ctx, previous);
    };
    let factor = |w: f64| rotor.periodicity_factor(w);
    let mut counts = SolveCounts::default();
    control.checkpoint()?;
    // The system at P = 1: the aerodynamic roots' own, and each mode's start vector.
    let (at_one, cost) = solve_shared(setup, basis, model, 1.0)?;
    counts += cost;
    let joins_at_one = join(previous, &at_one, s_ref);
    let roots = all_roots(&at_one, &joins_at_one);
    let n = setup.structure.mode_count();
    let iterations = max_iterations.max(1);
    let reduced = |p: f64| ReducedSystem::new(&setup.structure, &setup.strips_for(model, p), 1.0);
    let (at_zero_sys, at_one_sys, at_minus_one_sys) =
        (reduced(0.0)?, reduced(1.0)?, reduced(-1.0)?);
    // A(P) = A0 + P·ΔA, so ‖A(P)‖_F² = f0 + β·P + γ·P² exactly: three norms per point give
    // the residual check's scale at every P (computing it per solve cost as much as Newton).
    let (f0, f1, fm) = (
        system_norm_frobenius(&at_zero_sys)?.powi(2),
        system_norm_frobenius(&at_one_sys)?.powi(2),
        system_norm_frobenius(&at_minus_one_sys)?.powi(2),
    );
    let (beta, gamma) = (0.5 * (f1 - fm), 0.5 * (f1 + fm) - f0);
    // The reduced system at each P: interpolated between P = 0 and 1 where the three systems
    // show it affine (always, for the strip models of crate::aero::strip), else rebuilt from
    // the strips' state spaces at that factor.
    let affine = at_zero_sys.is_affine(&at_one_sys, &at_minus_one_sys);
    let reduced_at = |p: f64| -> Result<(ReducedSystem, f64), AnalysisError> {
        let norm = (f0 + beta * p + gamma * p * p).max(0.0).sqrt();
        let sys = match affine
            .then(|| at_zero_sys.affine_at(&at_one_sys, p))
            .flatten()
        {
            Some(sys) => sys,
            None => reduced(p)?,
        };
        Ok((sys, norm))
    };

    let mut modes: Vec<Option<TrackedMode>> = Vec::with_capacity(previous.len());
    for (k, prev) in previous.iter().enumerate() {
        control.checkpoint()?;
        let (j, _) = joins_at_one[k];
        let mut s = prev.eigenvalue;
        // Newton on T(s)q = 0 starts from the modal part of the mode's P = 1 eigenvector.
        let mut q = at_one.modal[j].clone();
        let mut x = Vec::new();
        let mut omega = prev.frequency_rad_s();
        let mut found = None;
        // A root further from the previous point's than JUMP_BOUND (relative) would fail the
        // join's confidence even at MAC = 1: Newton rejects it as the wrong root.
        let options = NewtonOptions {
            max_distance: Some(JUMP_BOUND * prev.eigenvalue.norm().max(s_ref)),
            ..NewtonOptions::default()
        };
        let mut last = None;
        for iteration in 1..=iterations {
            let p = factor(omega);
            let (sys, norm) = reduced_at(p)?;
            // The eigenvalue alone at each factor; the last one's vectors and full residual
            // are checked below.
            match counted_newton_value(&sys, s, &q, &options, &mut counts) {
                Some((value, modal)) => {
                    s = value;
                    q = modal;
                }
                None => {
                    found = None;
                    last = None;
                    break;
                }
            }
            let new_omega = s.im;
            let converged = (new_omega - omega).abs() <= tolerance * new_omega.abs().max(s_ref);
            omega = new_omega;
            found = Some((p, iteration, converged));
            last = Some((sys, norm));
            if converged {
                break;
            }
        }
        // The accepted root: its full vectors and the full system's residual at its factor,
        // from where the iteration ended (converged there: no further step).
        if let Some((sys, norm)) = last {
            match counted_newton_root(&sys, s, q.clone(), &options, norm, &mut counts) {
                Some(root) => {
                    s = root.value;
                    x = root.vector;
                }
                None => found = None,
            }
        }
        let accepted = found.and_then(|(p, iteration, converged)| {
            // The dense path reports the root with Im s ≥ 0.
            let (value, vector) = if s.im < 0.0 {
                (s.conj(), x.iter().map(|v| v.conj()).collect::<Vec<_>>())
            } else {
                (s, x.clone())
            };
            let periodicity = PeriodicityIteration {
                factor: p,
                iterations: iteration,
                converged,
            };
            accepted(prev, value, &vector, n, basis, s_ref, periodicity)
        });
        modes.push(accepted);
    }
    let out = settled(modes, s_ref, ctx.tolerance, &mut counts, |k| {
        dense::mode_iteration(ctx, previous, k, &factor)
    })?;
    Ok((out, roots, counts))
}
