//! A point without a dense eigen-solve: the structural roots followed by Newton on the
//! reduced problem T(s) from the previous point, and a certificate that the roots not found
//! (the aerodynamic lag roots, and any structural root no mode follows) change nothing in
//! the point's verdict. Used by the fast solver under `aerodynamic_roots: "onsets"` for the
//! models without a periodicity factor (Wagner, Wagner+, quasi-steady; airstream problems),
//! where the dense solve per point was needed only for those other roots.
//!
//! **Continuation.** Each tracked mode's root is found by [`newton_root`] on
//!
//! ```text
//!     T(s) q = 0,    T(s) = s²M + sG + K - Σ_s c·Δr_s·Φ_s [D_s(s) + C_s (sI - A_s)⁻¹ B_s(s)] Φ_sᵀ
//! ```
//!
//! (crate::aeroelastic::reduced; n × n, O(S·n²) per step) started at the previous point's
//! eigenvalue and modal vector, and accepted under the fast paths' checks (super::newton):
//! within [`JUMP_BOUND`] of the previous root, the full system's residual of the rebuilt
//! eigenvector ‖Ax - sx‖ ≤ 1e-10·‖A‖_F, the join's confidence at least the tracking's
//! `LOW_CONFIDENCE`, and no two modes on one root.
//!
//! **Certificate.** With the found roots K (conjugates included), σ_0 the neutral bound and
//! ζ_min the least verdict damping ratio among them, the argument-principle count of
//! [`unknown_roots_in`] over the wedge
//!
//! ```text
//!     W = { s : |arg(s + σ_0)| < π/2 + asin ζ_w },    ζ_w = max(ζ_min - max(10⁻³·|ζ_min|, 10⁻⁶), 0)
//! ```
//!
//! (crate::aeroelastic::reduced::Wedge::less_damped_than) must be conclusive and 0. W holds
//! every s with Re s > -σ_0 and every s with -Re s/|s| < ζ_w, so no root outside K is
//! unstable, neutral, or less damped than ζ_w: the point's `all_stable`, its counts of
//! unstable roots (crate::aeroelastic::classification::UnstableCounts) and its least damped
//! root (to 10⁻³ of ζ_min) are those of K. The margin keeps the least damped known root off
//! the contour, where its cancelled pole would leave the quadrature a near-singular
//! integrand. The count costs 2·PANELS + 1 evaluations (twice that when refined) of T(s), T'(s) and the strips'
//! resolvent traces, O(S·n²) each: linear in the strip count, where the dense solve of the
//! N × N system (N = 2n + Σ_s n_s) is O(N³).
//!
//! Any failed check, an inconclusive count or a non-zero one returns `None`: the caller
//! solves the point densely and reports its roots (super::super::sweep::RootCoverage).
//!
//! **When it pays.** The certificate replaces one dense solve, about 25·N³ flops (a real
//! non-symmetric eigenproblem with vectors: Hessenberg reduction, the shifted QR and the
//! back-substitutions, Golub & Van Loan §7.5.6), by about 3 Newton steps per mode and the
//! count's 2·PANELS + 1 evaluations. Each of those factors T(s), a complex n × n LU of
//! (8/3)·n³ flops, after evaluating it strip by strip, S·(24n² + 72n + 400) flops (each strip's
//! 3 × 3 loads, its rows of Y and their share of the product Φ·Y for T and T′,
//! crate::aeroelastic::reduced::operator); the count's evaluations also solve T⁻¹T′ for n
//! right-hand sides (8·n³). With many modes on few strips the modal LUs dominate and the
//! certificate costs more than the solve it saves: 120 modes on 4 strips (N = 248), five
//! points of 7ad-like under Wagner, ran 5.70 s of CPU certifying and 1.74 s with every root
//! solved (`aerodynamic_roots: "all"`, release binary). [`certificate_pays`] is that
//! comparison (taken anyway below 10⁷ flops, a few milliseconds); where it fails, the fast
//! solver solves the point densely, which gives the same verdict. By these counts 10 modes on
//! 20 strips (N = 60) are about even and 80 strips favour the certificate eightfold; in time
//! the reduced operator's small blocks run far below the dense solver's rate, so it is about
//! even at both (docs/PERFORMANCE.md): the rule keeps the certificate from the cases where it
//! loses by far, and does not claim a gain.

use num_complex::Complex64;

use super::newton::{
    JUMP_BOUND, SAME_ROOT_RELATIVE, accepted, counted_newton_root, distinct_or_none,
};
use crate::aeroelastic::classification::{Root, verdict_damping_ratio};
use crate::aeroelastic::problem::solution::SolveCounts;
use crate::aeroelastic::reduced::{
    NewtonOptions, PANELS, ReducedSystem, Wedge, system_norm_frobenius, unknown_roots_in,
};
use crate::aeroelastic::tracking::{PeriodicityIteration, TrackContext, TrackedMode};
use crate::error::AnalysisError;

/// The certificate's margin below the least damping ratio: relative, and an absolute floor.
const MARGIN_RELATIVE: f64 = 1e-3;
const MARGIN_ABSOLUTE: f64 = 1e-6;

/// Whether a certified point's work, by the flop counts of the module documentation, is less
/// than the dense solve of its N × N system (`mode_count` n, `strip_count` S, `dimension` N),
/// or negligible either way.
pub fn certificate_pays(mode_count: usize, strip_count: usize, dimension: usize) -> bool {
    let (n, strips, big_n) = (mode_count as f64, strip_count as f64, dimension as f64);
    let evaluations = (2 * PANELS + 1) as f64;
    let factorisation = 8.0 / 3.0 * n.powi(3) + strips * (24.0 * n * n + 72.0 * n + 400.0);
    let certificate = (3.0 * n + evaluations) * factorisation + evaluations * 8.0 * n.powi(3);
    certificate < 25.0 * big_n.powi(3) || certificate < NEGLIGIBLE_FLOPS
}

/// Flops of a certificate below which it is taken whatever the dense solve costs: a few
/// milliseconds a point, where the flop counts are least accurate (small systems, whose
/// overheads they do not count) and either way costs little.
const NEGLIGIBLE_FLOPS: f64 = 1e7;

/// The damping ratio of the certificate's wedge for known roots whose least verdict damping
/// ratio is `zeta_min` (module documentation).
pub fn certificate_damping_ratio(zeta_min: f64) -> f64 {
    (zeta_min - (MARGIN_RELATIVE * zeta_min.abs()).max(MARGIN_ABSOLUTE)).max(0.0)
}

/// A certified point's modes and their roots (`tracked`: the only roots it knows).
pub(crate) struct CertifiedPoint {
    pub(crate) modes: Vec<TrackedMode>,
    pub(crate) roots: Vec<Root>,
}

/// The modes of `previous` followed into the point of `ctx` and their roots, when every check
/// passes and the certificate holds (module documentation); `None` otherwise. The counts are
/// what it cost either way.
pub(crate) fn track_certified(
    ctx: &TrackContext,
    previous: &[TrackedMode],
) -> Result<(Option<CertifiedPoint>, SolveCounts), AnalysisError> {
    let TrackContext {
        setup,
        basis,
        model,
        control,
        ..
    } = *ctx;
    let s_ref = ctx.s_ref();
    let n = setup.structure.mode_count();
    let mut counts = SolveCounts::default();
    let sys = ReducedSystem::new(&setup.structure, &setup.strips_for(model, 1.0), 1.0)?;
    let norm = system_norm_frobenius(&sys)?;
    let mut modes = Vec::with_capacity(previous.len());
    let mut roots = Vec::with_capacity(previous.len());
    for prev in previous {
        control.checkpoint()?;
        let options = NewtonOptions {
            max_distance: Some(JUMP_BOUND * prev.eigenvalue.norm().max(s_ref)),
            ..NewtonOptions::default()
        };
        counts.newton += 1;
        let Some(root) = counted_newton_root(
            &sys,
            prev.eigenvalue,
            prev.modal.clone(),
            &options,
            norm,
            &mut counts,
        ) else {
            return Ok((None, counts));
        };
        // The iteration count is not reported for a model without periodicity.
        let unused = PeriodicityIteration {
            factor: 1.0,
            iterations: 0,
            converged: true,
        };
        let Some(mode) = accepted(prev, root.value, &root.vector, n, basis, s_ref, unused) else {
            return Ok((None, counts));
        };
        roots.push(Root {
            value: root.value,
            structural_participation: root.structural_participation,
            tracked: true,
        });
        modes.push(TrackedMode {
            periodicity: None,
            ..mode
        });
    }
    let mut distinct: Vec<Option<TrackedMode>> = modes.into_iter().map(Some).collect();
    distinct_or_none(&mut distinct, s_ref, SAME_ROOT_RELATIVE);
    let Some(modes) = distinct.into_iter().collect::<Option<Vec<_>>>() else {
        return Ok((None, counts));
    };
    control.checkpoint()?;
    let known: Vec<Complex64> = modes.iter().map(|m| m.eigenvalue).collect();
    // A line through a root (T(s) singular on the contour) cannot be told either: solved
    // densely like any inconclusive count.
    let bound = setup.neutral_bound();
    if !others_certified(&sys, &known, least_damping_ratio(&modes, bound), bound) {
        return Ok((None, counts));
    }
    counts.certified += 1;
    Ok((Some(CertifiedPoint { modes, roots }), counts))
}

/// The least verdict damping ratio among `modes` (neutral bound `bound`): ζ_min of the
/// module documentation.
pub(crate) fn least_damping_ratio(modes: &[TrackedMode], bound: f64) -> f64 {
    modes
        .iter()
        .map(|m| verdict_damping_ratio(m.eigenvalue, bound))
        .fold(f64::INFINITY, f64::min)
}

/// Whether the argument-principle count over the wedge of `zeta_min` (module documentation)
/// proves that `sys` has no root outside `known` (conjugates implied) that is unstable,
/// neutral or less damped than `zeta_min` (to the margin), with neutral bound `bound`: conclusive and 0. An inconclusive count, or a
/// contour through a root, is not a certificate.
pub(crate) fn others_certified(
    sys: &ReducedSystem,
    known: &[Complex64],
    zeta_min: f64,
    bound: f64,
) -> bool {
    let wedge = Wedge::less_damped_than(certificate_damping_ratio(zeta_min), bound);
    matches!(unknown_roots_in(sys, known, wedge), Ok(Some(0)))
}

#[cfg(test)]
mod tests {
    use super::certificate_pays;

    /// The cases of the module documentation: a certificate pays on the shipped blades' sizes
    /// and on many strips, not on many modes over few strips.
    #[test]
    fn the_certificate_is_taken_where_it_costs_less_than_the_dense_solve_or_little() {
        // typical section (2 modes, 1 strip, Wagner) and erato-like at 8 strips: negligible
        assert!(certificate_pays(2, 1, 6));
        assert!(certificate_pays(10, 8, 36));
        // erato-like at 20 and 80 strips (Wagner: 2 states a strip)
        assert!(certificate_pays(10, 20, 60));
        assert!(certificate_pays(10, 80, 180));
        // 20 modes on 20 strips; 7ad-like with 40 and 120 modes on 4 strips
        assert!(!certificate_pays(20, 20, 80));
        assert!(!certificate_pays(40, 4, 88));
        assert!(!certificate_pays(120, 4, 248));
    }
}
