//! How many roots right of a vertical line, or inside a wedge, the known roots leave: a
//! certificate, linear in the strip count, that no root with Re s above the neutral bound (or
//! less damped than the known roots, [`Wedge::less_damped_than`]) was missed.
//!
//! For the real N × N matrix A and s = σ + iω, tr((sI - A)⁻¹) = Σ_j 1/(s - λ_j) is computed
//! from the reduced operators (tr(T⁻¹T') + Σ_s tr(R_s⁻¹), valid off the strip poles: see
//! [`super::aerodynamic`]). With the known roots K (conjugates included) divided out,
//! g(ω) = tr((sI - A)⁻¹) - Σ_K 1/(s - r) = Σ_U 1/(σ - λ + iω) over the unknown roots U, and
//!
//! ```text
//!     ∫_{-∞}^{∞} Re g(ω) dω = π·Σ_U sign(σ - Re λ) = π·(N_U,left - N_U,right)
//!     N_U,right = (N_U - (1/π)∫ Re g dω) / 2,     N_U = N - |K|
//! ```
//!
//! Re g is even in ω (A is real), so the integral is 2∫_0^∞, taken in θ with ω = c·tan θ
//! (c = the median strip-pole magnitude), where the integrand is smooth and bounded on
//! [0, π/2], by composite Simpson rules with m and 2m panels (the finer reusing the coarser's
//! points; m = 16, doubled once while the two disagree, to 2m = 64). The count is accepted only
//! if both rules give the same integer within 0.2; an unknown root close to the line makes g sharply peaked
//! and the rules disagree, which reports no count: the caller then solves densely.

use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use super::operator::ReducedSystem;
use crate::error::AnalysisError;

/// Simpson panels of the first coarse rule (the fine rule has twice as many). An inconclusive
/// pair of rules is refined by doubling both, up to [`MAX_PANELS`] for the finer.
pub const PANELS: usize = 16;
/// Panels of the finest rule tried before the count is given up.
pub const MAX_PANELS: usize = 64;

/// |Im r| / |r| at or below which a known root is taken as real.
const NEARLY_REAL: f64 = 1e-8;

/// tr((sI - A)⁻¹) from T(s) and the strip resolvents (module documentation).
pub fn resolvent_trace(sys: &ReducedSystem, s: Complex64) -> Result<Complex64, AnalysisError> {
    let (t, dt, strips) = sys.modal_operator(s, None)?;
    let x = t.partial_piv_lu().solve(&dt);
    let trace: Complex64 = (0..x.nrows()).map(|i| x[(i, i)]).sum::<Complex64>() + strips;
    if trace.is_finite() {
        Ok(trace)
    } else {
        Err(AnalysisError::numerical("T(s) is singular on the line"))
    }
}

/// The number of eigenvalues of A with Re λ > `sigma` that are not among `known` (Im ≥ 0; a
/// root with Im r = 0 counts once, any other with its conjugate), or `None` if the quadrature
/// cannot tell (module documentation).
pub fn unknown_roots_right_of(
    sys: &ReducedSystem,
    known: &[Complex64],
    sigma: f64,
) -> Result<Option<usize>, AnalysisError> {
    unknown_roots_in(sys, known, Wedge::right_of(sigma))
}

/// The region of a count: the wedge |arg(s - apex)| < ψ, ψ in [π/2, π). ψ = π/2 is the half
/// plane Re s > apex; ψ = π/2 + asin ζ with the apex at -σ_0 holds every root with
/// Re s > -σ_0 and every root with a damping ratio -Re s/|s| below ζ ([`Wedge::less_damped_than`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wedge {
    /// The apex on the real axis [1/s].
    pub apex: f64,
    /// The half opening ψ [rad].
    pub half_opening: f64,
}

impl Wedge {
    /// The half plane Re s > `sigma`.
    pub fn right_of(sigma: f64) -> Self {
        Self {
            apex: sigma,
            half_opening: std::f64::consts::FRAC_PI_2,
        }
    }

    /// The wedge with apex -`bound` and ψ = π/2 + asin ζ (ζ clamped to [0, 0.9]): it holds every
    /// root with Re s > -σ_0 and, since adding σ_0 > 0 to s only turns it towards the positive
    /// real axis, every root with -Re s/|s| < ζ. Zero unknown roots in it prove that no unknown
    /// root is unstable, neutral, or less damped than ζ.
    pub fn less_damped_than(zeta: f64, bound: f64) -> Self {
        Self {
            apex: -bound,
            half_opening: std::f64::consts::FRAC_PI_2 + zeta.clamp(0.0, 0.9).asin(),
        }
    }
}

/// The number of eigenvalues of A inside `wedge` that are not among `known` (as
/// [`unknown_roots_right_of`]), or `None` if the quadrature cannot tell.
///
/// The contour is the wedge's two rays and the arc at infinity. With g(s) as in the module
/// documentation, a = apex, ψ the half opening and J = ∫_0^∞ g(a + t·e^{iψ})·e^{iψ} dt, the ray
/// below is the conjugate of the ray above (A is real) and the arc adds N_U·2ψ·i (g ~ N_U/s),
/// so that
///
/// ```text
///     N_U,inside = (ψ·N_U - Im J) / π
/// ```
///
/// which for ψ = π/2 is the line's count. Im(g·e^{iψ}) falls as 1/t² (its 1/t term, N_U/t, is
/// real), so J's imaginary part converges; it is taken in θ with t = c·tan θ.
pub fn unknown_roots_in(
    sys: &ReducedSystem,
    known: &[Complex64],
    wedge: Wedge,
) -> Result<Option<usize>, AnalysisError> {
    let mut all_known: Vec<Complex64> = Vec::with_capacity(2 * known.len());
    for r in known {
        all_known.push(*r);
        // A real root that Newton returns with a rounding-level imaginary part is one root,
        // not a pair: subtracting its "conjugate" too would hide one unknown root. (A genuine
        // pair that close to the axis is then counted as one unknown: never a certificate.)
        if r.im.abs() > NEARLY_REAL * r.norm() {
            all_known.push(r.conj());
        }
    }
    let dim = sys.dimension();
    let Some(unknown) = dim.checked_sub(all_known.len()) else {
        return Ok(None);
    };
    if unknown == 0 {
        return Ok(Some(0));
    }
    let mut poles: Vec<f64> = super::aerodynamic::strip_poles(sys)
        .iter()
        .map(|p| p.value.norm())
        .filter(|m| *m > 0.0)
        .collect();
    poles.sort_by(f64::total_cmp);
    let c = poles.get(poles.len() / 2).copied().unwrap_or(1.0);
    let half_pi = std::f64::consts::FRAC_PI_2;
    let direction = Complex64::from_polar(1.0, wedge.half_opening);
    // Integrand in θ: Im(g(a + c·tan θ·e^{iψ})·e^{iψ})·c·sec²θ (for the line Re g); at θ = π/2
    // its limit (for the line Σ_U (σ - Re λ)/c) is not known in advance, so the rules' last
    // point is taken inside by a hundredth of the finest rule's panel (t ≈ 8000·c), where the
    // integrand, smooth in θ, is its limit to that hundredth of a panel's change; closer, at
    // |s| ~ 1e9·c, the rounding of tr((sI - A)⁻¹) times sec²θ swamps it off the imaginary axis.
    let last = half_pi - 1e-2 * half_pi / MAX_PANELS as f64;
    let integrand = |theta: f64| -> Result<f64, AnalysisError> {
        let theta = theta.min(last);
        let (sin, cos) = theta.sin_cos();
        let t = c * sin / cos;
        let s = Complex64::new(wedge.apex, 0.0) + direction * t;
        let mut g = resolvent_trace(sys, s)?;
        for r in &all_known {
            g -= 1.0 / (s - r);
        }
        Ok((g * direction).im * c / (cos * cos))
    };
    let count =
        |integral: f64| (wedge.half_opening * unknown as f64 - integral) / std::f64::consts::PI;
    // Simpson with m and 2m panels on the values of the 2m-panel grid.
    let simpson = |values: &[f64], step: usize| {
        let fine = values.len() - 1;
        let n = fine / step;
        let hh = half_pi / fine as f64 * step as f64;
        let mut sum = values[0] + values[fine];
        for k in 1..n {
            sum += values[k * step] * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * hh / 3.0
    };
    let mut fine = 2 * PANELS;
    let mut values: Vec<f64> = (0..=fine)
        .map(|i| integrand(i as f64 * half_pi / fine as f64))
        .collect::<Result<_, _>>()?;
    loop {
        let (coarse, finer) = (count(simpson(&values, 2)), count(simpson(&values, 1)));
        let rounded = finer.round();
        let conclusive = (finer - rounded).abs() < 0.2
            && (coarse - rounded).abs() < 0.2
            && rounded >= 0.0
            && rounded <= unknown as f64;
        if conclusive {
            return Ok(Some(rounded as usize));
        }
        if fine >= MAX_PANELS {
            return Ok(None);
        }
        // Twice the panels: the new points between the old ones.
        fine *= 2;
        let h = half_pi / fine as f64;
        let mut refined = Vec::with_capacity(fine + 1);
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                refined.push(integrand((2 * i - 1) as f64 * h)?);
            }
            refined.push(*v);
        }
        values = refined;
    }
}
