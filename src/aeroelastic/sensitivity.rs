//! Eigenvalue and onset sensitivities (docs/MODEL.md §5.8): derivatives of the sweep's
//! eigenvalues, damping ratios, frequencies and onsets with respect to a design variable p,
//! from the left and right eigenvectors, without re-solving any eigenproblem.
//!
//! **Eigenvalue.** For a simple eigenvalue λ of the first-order system A (ẋ = A·x,
//! crate::aeroelastic::system) with right and left eigenvectors A·x = λx, yᴴA = λyᴴ:
//!
//! ```text
//!     dλ/dp = yᴴ (∂A/∂p) x / (yᴴ x)
//! ```
//!
//! x and y come from one complex LU of (A − λ̃I) at the sweep's eigenvalue λ̃: inverse iteration
//! with the LU for x and with its adjoint for y ([`eigentriplet`]); λ is then the two-sided
//! Rayleigh quotient yᴴAx/(yᴴx).
//!
//! **∂A/∂p** is the central difference of the **assembly** only: the point setup (modal
//! model at the point's rotor speed and trim) is built again with p ± h, and the two systems
//! are assembled and differenced, (A(p+h) − A(p−h))/(2h). The aeroelastic eigenproblem is
//! never differenced. The in-vacuo modal solve of the blade is (the modes at p ± h are part
//! of the assembly, which is why [`align`] exists): that is the derivative of the truncated
//! system the sweep solves, and what whole-sweep differences measure, where holding the base
//! modes fixed would not be.
//!
//! **The modal basis.** A design variable changes the modes themselves (EI changes the mode
//! shapes), so A(p ± h) are in the bases of their own modal solves. Any basis gives the same
//! eigenvalues (the reduced system in basis Φ(p)·T is similar to the one in Φ(p)), but a
//! central difference needs a basis that is *continuous* in p: the perturbed solve may return
//! the modes in another order or with flipped signs. [`align`] maps each perturbed setup onto
//! the base one by a signed permutation T, chosen by the largest modal assurance criterion
//! of the physical shapes (one-to-one), and applies it to the modal mass, damping and
//! stiffness (Tᵀ·M·T) and to the station and strip shapes. The derivative is then that of
//! the very eigenvalues the sweep computes at p (truncation to the retained modes included);
//! tests/physics/sensitivities.rs checks it against central differences of whole sweeps. A pair with
//! a MAC below [`MIN_ALIGNMENT_MAC`] (a mode veering within the step: nearly equal in-vacuo
//! frequencies, or a mode entering the retained set) has no continuous basis at that step:
//! an error, reported per variable.
//!
//! **Wagner++** (`periodicity.frequency = mode`, collective index): the mode's eigenvalue
//! solves λ ∈ eig(A0 + P(ω)·ΔA) with ω = Im λ (crate::aeroelastic::periodicity), so
//!
//! ```text
//!     dλ = g + h·(P_q + P_ω·dω),   dω = Im dλ,   g = yᴴ(∂A/∂p)x/(yᴴx),   h = yᴴΔAx/(yᴴx)
//!     ⇒ dω = (Im g + Im h·P_q) / (1 − Im h·P_ω),   dλ = g + h·(P_q + P_ω·dω)
//! ```
//!
//! P_ω = ∂P/∂ω and P_q the explicit derivative of P with respect to the variable (∂P/∂Ω at
//! fixed ω for the rotor speed, 0 for a design variable), both central differences of the
//! closed-form factor. For `trim`, n ≠ 0 and the other models P is a constant (P_ω = 0, or
//! ΔA = 0) and the formula reduces to dλ = g. A root held at P = 1 (real roots, the
//! aerodynamic roots without a structural part) is differenced at P = 1 without the loop.
//!
//! **Damping ratio and frequency.** ζ = −Re λ/|λ|, f = Im λ/(2π):
//! dζ = −Re dλ/|λ| + Re λ·(Re λ·Re dλ + Im λ·Im dλ)/|λ|³, df = Im dλ/(2π).
//!
//! **Onsets.** An onset is where the crossing measure σ(λ(Ω, p)) = 0 — the damping ratio minus
//! the threshold for a tracked mode's flutter, Re λ for a counted root (divergence,
//! aerodynamic) — so by the implicit-function theorem
//!
//! ```text
//!     dΩ*/dp = −(∂σ/∂p)/(∂σ/∂Ω),    dω*/dp = ∂ω/∂p + ∂ω/∂Ω·dΩ*/dp
//! ```
//!
//! with ∂/∂Ω from the assembly at Ω ± h (the whole point setup depends on Ω: centrifugal
//! stiffening, modes, trim, inflow), with the same basis alignment; for an airstream sweep Ω
//! is the airspeed. The derivative is taken at the refined onset point (within the sweep's
//! refinement tolerance of σ = 0).
//!
//! **Tied and defective eigenvalues.** A repeated eigenvalue has no derivative in this sense
//! (its eigenvectors are not unique). [`eigentriplet`] refuses an eigenvalue whose condition
//! number 1/|yᴴx| (unit x and y) exceeds [`MAX_CONDITION`], and the caller refuses a mode
//! another mode of the same point lies within [`TIE_TOLERANCE`]·|λ| of; their sensitivities
//! are reported as null with a warning rather than as a number that means nothing.

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use super::assignment::assign;
use super::problem::setup::{PointSetup, RotorContext};
use super::system::assemble;
use crate::aero::AeroModel;
use crate::error::AnalysisError;

/// Smallest modal assurance criterion accepted between a base mode and the perturbed mode it
/// is aligned with. A basis that is smooth in p moves by 1 − MAC ≈ (θ′h)² ≈ 1e-8 over the
/// step h = 1e-4; 1 − MAC = 1e-4 is already a 0.6° rotation within the step, where the
/// central difference of A in a fast-rotating basis (a veering) carries an error of order
/// θ′θ″h²‖A‖ that no longer is negligible (an estimate: about 1 % at
/// MAC = 0.99). Beyond it the derivative is refused rather than given wrong.
pub const MIN_ALIGNMENT_MAC: f64 = 1.0 - 1e-4;

/// Relative distance |λ − λ̃|/|λ̃| within which the eigentriplet must lie of the sweep's
/// eigenvalue λ̃: further away, inverse iteration converged to another root (e.g. the P = 1
/// sibling of a Wagner++ root), whose derivative is not the one asked for. The sweep's own
/// periodicity tolerance (1e-6 by default) moves λ̃ by far less.
pub const SAME_ROOT_TOLERANCE: f64 = 1e-4;

/// Largest condition number 1/|yᴴx| of an eigenvalue whose derivative is given.
pub const MAX_CONDITION: f64 = 1e8;

/// Relative distance below which two modes of one point are tied.
pub const TIE_TOLERANCE: f64 = 1e-6;

/// Inverse-iteration steps with one factorisation; refactorisations at the Rayleigh
/// quotient when the residual is not yet small.
const INVERSE_STEPS: usize = 4;
const MAX_FACTORISATIONS: usize = 3;

/// Relative residual ‖Ax − λx‖/‖A‖ (unit x) an eigentriplet must reach.
const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// A simple eigenvalue with its right and left eigenvectors (unit 2-norm) and yᴴx.
#[derive(Debug, Clone)]
pub struct Eigentriplet {
    pub value: Complex64,
    pub right: Vec<Complex64>,
    pub left: Vec<Complex64>,
    pub left_dot_right: Complex64,
}

fn unit(x: &mut Mat<Complex64>) -> Result<(), AnalysisError> {
    let norm = x.norm_l2();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(AnalysisError::numerical(
            "inverse iteration for an eigenvector did not give a finite vector",
        ));
    }
    for i in 0..x.nrows() {
        x[(i, 0)] /= norm;
    }
    Ok(())
}

/// The eigenvalue of `a` nearest `guess` with its right and left eigenvectors: inverse
/// iteration with one complex LU of (A − guess·I) (its adjoint gives y), refactored at the
/// two-sided Rayleigh quotient if the residual is not yet below 1e-9·‖A‖.
pub fn eigentriplet(a: &Mat<f64>, guess: Complex64) -> Result<Eigentriplet, AnalysisError> {
    let n = a.nrows();
    let ac = Mat::from_fn(n, n, |i, j| Complex64::new(a[(i, j)], 0.0));
    let norm_a = ac.norm_l2().max(f64::MIN_POSITIVE);
    // A start with no special structure, so that it is not orthogonal to the eigenvector.
    let start = |k: usize| Complex64::new(1.0 + 0.1 * (k % 7) as f64, 0.05 * (k % 3) as f64);
    let mut x = Mat::from_fn(n, 1, |i, _| start(i));
    let mut y = Mat::from_fn(n, 1, |i, _| start(i + 1));
    unit(&mut x)?;
    unit(&mut y)?;
    // Shift slightly off the eigenvalue so that an exact eigenvalue does not make the LU
    // singular to the last bit (inverse iteration converges at once either way).
    let mut shift = guess + Complex64::new(1e-10, 1e-10) * guess.norm().max(1e-6);
    let mut value = guess;
    for _ in 0..MAX_FACTORISATIONS {
        let mut shifted = ac.clone();
        for i in 0..n {
            shifted[(i, i)] -= shift;
        }
        let lu = shifted.partial_piv_lu();
        for _ in 0..INVERSE_STEPS {
            x = lu.solve(&x);
            unit(&mut x)?;
            y = lu.solve_adjoint(&y);
            unit(&mut y)?;
        }
        let ax = &ac * &x;
        let yx: Complex64 = (0..n).map(|i| y[(i, 0)].conj() * x[(i, 0)]).sum();
        let yax: Complex64 = (0..n).map(|i| y[(i, 0)].conj() * ax[(i, 0)]).sum();
        if yx.norm() < 1.0 / MAX_CONDITION {
            return Err(AnalysisError::numerical(format!(
                "the eigenvalue {:.6}{:+.6}i is defective or tied (condition 1/|yᴴx| = {:.2e})",
                guess.re,
                guess.im,
                1.0 / yx.norm()
            )));
        }
        value = yax / yx;
        let residual = (0..n)
            .map(|i| (ax[(i, 0)] - value * x[(i, 0)]).norm_sqr())
            .sum::<f64>()
            .sqrt();
        if residual <= RESIDUAL_TOLERANCE * norm_a {
            return Ok(Eigentriplet {
                value,
                right: (0..n).map(|i| x[(i, 0)]).collect(),
                left: (0..n).map(|i| y[(i, 0)]).collect(),
                left_dot_right: yx,
            });
        }
        shift = value;
    }
    Err(AnalysisError::numerical(format!(
        "inverse iteration did not converge on the eigenvalue near {:.6}{:+.6}i (reached {:.6}{:+.6}i)",
        guess.re, guess.im, value.re, value.im
    )))
}

/// yᴴ·B·x / (yᴴx): the first-order change of the eigenvalue under A → A + B.
pub fn first_order(t: &Eigentriplet, b: &Mat<f64>) -> Complex64 {
    let n = t.right.len();
    let mut sum = Complex64::new(0.0, 0.0);
    for i in 0..n {
        let mut bx = Complex64::new(0.0, 0.0);
        for j in 0..n {
            bx += b[(i, j)] * t.right[j];
        }
        sum += t.left[i].conj() * bx;
    }
    sum / t.left_dot_right
}

/// The physical shapes of a setup's modes (the sweep's tracking basis), as columns.
fn shapes(setup: &PointSetup) -> Vec<Vec<f64>> {
    let basis = setup.shape_basis();
    (0..basis.ncols())
        .map(|j| basis.column(j).iter().copied().collect())
        .collect()
}

fn real_mac(a: &[f64], b: &[f64]) -> (f64, f64) {
    let ab: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    let aa: f64 = a.iter().map(|x| x * x).sum();
    let bb: f64 = b.iter().map(|x| x * x).sum();
    if aa == 0.0 || bb == 0.0 {
        (0.0, 1.0)
    } else {
        (ab * ab / (aa * bb), ab.signum())
    }
}

/// Maps `other`'s modes onto `base`'s (see the module documentation): base mode i becomes
/// perturbed mode π(i) times the sign s_i, in the modal matrices, the station shapes and the
/// strips' shapes.
pub fn align(base: &PointSetup, other: &mut PointSetup) -> Result<(), AnalysisError> {
    align_within(base, other, MIN_ALIGNMENT_MAC)
}

/// [`align`] refusing a pair whose MAC is below `min_mac` instead of [`MIN_ALIGNMENT_MAC`]:
/// for a caller that needs a basis continuous in the parameter but no derivative of it
/// (crate::aeroelastic::sweep::neutral, whose solution does not depend on the basis).
pub fn align_within(
    base: &PointSetup,
    other: &mut PointSetup,
    min_mac: f64,
) -> Result<(), AnalysisError> {
    let n = base.structure.mode_count();
    if other.structure.mode_count() != n
        || other.structure.stations.len() != base.structure.stations.len()
        || other.strips.len() != base.strips.len()
    {
        return Err(AnalysisError::numerical(
            "the perturbed setup has another mode, station or strip count",
        ));
    }
    let (a, b) = (shapes(base), shapes(other));
    let cost: Vec<Vec<f64>> = a
        .iter()
        .map(|ai| b.iter().map(|bj| 1.0 - real_mac(ai, bj).0).collect())
        .collect();
    let perm = assign(&cost);
    let mut sign = vec![1.0; n];
    for i in 0..n {
        let (mac, s) = real_mac(&a[i], &b[perm[i]]);
        if mac < min_mac {
            return Err(AnalysisError::numerical(format!(
                "mode {} has no continuous counterpart in the perturbed setup (MAC {mac:.3})",
                base.structure.modes[i].name
            )));
        }
        sign[i] = s;
    }
    let s = &mut other.structure;
    let t = |m: &nalgebra::DMatrix<f64>| {
        nalgebra::DMatrix::from_fn(n, n, |i, j| sign[i] * sign[j] * m[(perm[i], perm[j])])
    };
    s.mass = t(&s.mass);
    s.damping = t(&s.damping);
    s.stiffness = t(&s.stiffness);
    s.modes = (0..n).map(|i| s.modes[perm[i]].clone()).collect();
    let permute = |v: &mut Vec<f64>| {
        let old = v.clone();
        for i in 0..n {
            v[i] = sign[i] * old[perm[i]];
        }
    };
    for st in &mut s.stations {
        permute(&mut st.flap_m);
        permute(&mut st.pitch_rad);
        permute(&mut st.lag_m);
    }
    for strip in &mut other.strips {
        permute(&mut strip.motion.flap_m);
        permute(&mut strip.motion.pitch_rad);
        permute(&mut strip.motion.lag_m);
    }
    Ok(())
}

/// A system affine in the periodicity factor: A(P) = a0 + P·delta (delta `None` when the
/// model has no periodicity: A does not depend on P).
#[derive(Debug, Clone)]
pub struct Affine {
    pub a0: Mat<f64>,
    pub delta: Option<Mat<f64>>,
}

impl Affine {
    pub fn at(&self, p: f64) -> Mat<f64> {
        match &self.delta {
            Some(d) => &self.a0 + d * faer::Scale(p),
            None => self.a0.clone(),
        }
    }

    /// Assembles `setup` for `model` (A(0) and A(1) when the model has periodicity).
    pub fn of(setup: &PointSetup, model: AeroModel) -> Result<Self, AnalysisError> {
        let a1 = assemble(&setup.structure, &setup.strips_for(model, 1.0), 1.0)?.a;
        if model.has_periodicity() && setup.rotor.is_some() {
            let a0 = assemble(&setup.structure, &setup.strips_for(model, 0.0), 1.0)?.a;
            let delta = &a1 - &a0;
            Ok(Self {
                a0,
                delta: Some(delta),
            })
        } else {
            Ok(Self {
                a0: a1,
                delta: None,
            })
        }
    }

    /// The central difference (plus − minus)/(2·step).
    pub fn central_difference(plus: &Self, minus: &Self, step: f64) -> Self {
        let k = faer::Scale(0.5 / step);
        Self {
            a0: (&plus.a0 - &minus.a0) * k,
            delta: match (&plus.delta, &minus.delta) {
                (Some(p), Some(m)) => Some((p - m) * k),
                _ => None,
            },
        }
    }
}

/// How a root's periodicity factor is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Periodicity {
    /// Held at this value (P = 1 for the roots the sweep judges at P = 1, and every model
    /// without periodicity).
    Fixed(f64),
    /// Self-consistent at the root's own frequency, P = P(Im λ) of this rotor.
    Own(RotorContext),
}

/// One variable's derivative of the system: ∂A/∂q (affine in P) and the explicit ∂P/∂q at
/// fixed ω (∂P/∂Ω for the rotor speed, 0 for a design variable). `None` where the assembly
/// could not be differenced (the error is reported per variable).
pub struct VariableDerivative {
    pub system: Result<Affine, String>,
    pub explicit_periodicity: f64,
}

/// ∂P/∂ω and the factor of a rotor at frequency ω (central differences of the closed form).
fn factor_and_slope(rotor: &RotorContext, omega: f64) -> (f64, f64) {
    let h = 1e-6 * omega.abs().max(rotor.rotor_speed_rad_s.abs()).max(1e-3);
    let p = rotor.periodicity_factor(omega);
    let slope =
        (rotor.periodicity_factor(omega + h) - rotor.periodicity_factor(omega - h)) / (2.0 * h);
    (p, slope)
}

/// ∂P/∂Ω at fixed ω (central difference of the closed form).
pub fn periodicity_rotor_speed_slope(rotor: &RotorContext, omega: f64) -> f64 {
    let h = 1e-6 * rotor.rotor_speed_rad_s.abs().max(1e-3);
    let at = |w: f64| {
        RotorContext {
            rotor_speed_rad_s: w,
            ..*rotor
        }
        .periodicity_factor(omega)
    };
    (at(rotor.rotor_speed_rad_s + h) - at(rotor.rotor_speed_rad_s - h)) / (2.0 * h)
}

/// The eigenvalue of `base` near `eigenvalue` and its derivative with respect to each
/// variable (see the module documentation for the Wagner++ loop).
pub fn eigenvalue_derivatives(
    base: &Affine,
    eigenvalue: Complex64,
    periodicity: Periodicity,
    variables: &[&VariableDerivative],
) -> Result<(Complex64, Vec<Result<Complex64, String>>), AnalysisError> {
    let (p, slope) = match periodicity {
        Periodicity::Fixed(p) => (p, 0.0),
        Periodicity::Own(rotor) => factor_and_slope(&rotor, eigenvalue.im),
    };
    let t = eigentriplet(&base.at(p), eigenvalue)?;
    if (t.value - eigenvalue).norm() > SAME_ROOT_TOLERANCE * eigenvalue.norm().max(1e-6) {
        return Err(AnalysisError::numerical(format!(
            "the eigenvalue found near {:.6}{:+.6}i is another root ({:.6}{:+.6}i)",
            eigenvalue.re, eigenvalue.im, t.value.re, t.value.im
        )));
    }
    // h = yᴴΔAx/(yᴴx): how the eigenvalue moves with P.
    let h = match (&base.delta, periodicity) {
        (Some(d), Periodicity::Own(_)) => first_order(&t, d),
        _ => Complex64::new(0.0, 0.0),
    };
    let derivatives = variables
        .iter()
        .map(|v| {
            let system = v.system.as_ref().map_err(Clone::clone)?;
            let g = first_order(&t, &system.at(p));
            let pq = if matches!(periodicity, Periodicity::Own(_)) {
                v.explicit_periodicity
            } else {
                0.0
            };
            let denominator = 1.0 - h.im * slope;
            if denominator.abs() < 1e-12 {
                return Err("the periodicity loop is singular (1 − Im h·P_ω = 0)".to_string());
            }
            let d_omega = (g.im + h.im * pq) / denominator;
            Ok(g + h * (pq + slope * d_omega))
        })
        .collect();
    Ok((t.value, derivatives))
}

/// dζ/dq for ζ = −Re λ/|λ|.
pub fn damping_ratio_derivative(lambda: Complex64, d_lambda: Complex64) -> f64 {
    let r = lambda.norm();
    if r == 0.0 {
        return f64::NAN;
    }
    -d_lambda.re / r + lambda.re * (lambda.re * d_lambda.re + lambda.im * d_lambda.im) / r.powi(3)
}

/// What crosses at an onset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrossingMeasure {
    /// A tracked mode's damping ratio (minus the threshold).
    DampingRatio,
    /// A counted root's real part.
    RealPart,
}

impl CrossingMeasure {
    fn derivative(self, lambda: Complex64, d_lambda: Complex64) -> f64 {
        match self {
            Self::DampingRatio => damping_ratio_derivative(lambda, d_lambda),
            Self::RealPart => d_lambda.re,
        }
    }
}

/// The onset's derivatives from the eigenvalue's: (dΩ*/dp, dω*/dp [rad/s per unit]), by the
/// implicit-function theorem; `None` when the measure does not change with Ω (a tangent
/// crossing, which has no derivative).
pub fn onset_derivative(
    measure: CrossingMeasure,
    lambda: Complex64,
    d_lambda_d_parameter: Complex64,
    d_lambda_d_variable: Complex64,
) -> Option<(f64, f64)> {
    let s_q = measure.derivative(lambda, d_lambda_d_parameter);
    let s_p = measure.derivative(lambda, d_lambda_d_variable);
    if !(s_q.is_finite() && s_p.is_finite()) || s_q == 0.0 {
        return None;
    }
    let d_onset = -s_p / s_q;
    let d_frequency = match measure {
        // A counted real root's frequency is zero by definition.
        CrossingMeasure::RealPart if lambda.im == 0.0 => 0.0,
        _ => d_lambda_d_variable.im + d_lambda_d_parameter.im * d_onset,
    };
    Some((d_onset, d_frequency))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form: for A = [[0, 1], [−k, −c]] the eigenvalue λ = −c/2 + i·√(k − c²/4) has
    /// dλ/dk = i/(2√(k − c²/4)) and dλ/dc = −1/2 − i·c/(4√(k − c²/4)).
    #[test]
    fn two_by_two_oscillator_eigenvalue_derivative_matches_the_closed_form() {
        let (k, c) = (4.0_f64, 0.4_f64);
        let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -k,
            (1, 1) => -c,
            _ => 0.0,
        });
        let wd = (k - c * c / 4.0).sqrt();
        let t = eigentriplet(&a, Complex64::new(-0.19, 1.99)).expect("triplet");
        assert!((t.value - Complex64::new(-c / 2.0, wd)).norm() < 1e-12);
        let dk = Mat::from_fn(2, 2, |i, j| if (i, j) == (1, 0) { -1.0 } else { 0.0 });
        let dc = Mat::from_fn(2, 2, |i, j| if (i, j) == (1, 1) { -1.0 } else { 0.0 });
        let gk = first_order(&t, &dk);
        let gc = first_order(&t, &dc);
        assert!((gk - Complex64::new(0.0, 0.5 / wd)).norm() < 1e-10, "{gk}");
        assert!(
            (gc - Complex64::new(-0.5, -c / (4.0 * wd))).norm() < 1e-10,
            "{gc}"
        );
    }

    /// dζ/dq by the chain rule equals the difference quotient of ζ = −Re λ/|λ|.
    #[test]
    fn damping_ratio_chain_rule_matches_its_difference_quotient() {
        let l = Complex64::new(-0.3, 2.0);
        let d = Complex64::new(0.7, -1.1);
        let z = |l: Complex64| -l.re / l.norm();
        let h = 1e-6;
        let fd = (z(l + d * h) - z(l - d * h)) / (2.0 * h);
        assert!((damping_ratio_derivative(l, d) - fd).abs() < 1e-9);
    }

    /// The Wagner++ loop on a system with a closed-form eigenvalue: A(P) = A0 + P·ΔA with
    /// A0 = [[0, 1], [−k, −c]], ΔA = [[0, 0], [−d, 0]] and P = cos(2πω/(N_bΩ)) at the root's
    /// own ω = Im λ. Its self-consistent λ(k, Ω) (fixed-point iteration on the closed form)
    /// differenced in k and Ω equals [`eigenvalue_derivatives`]; without the loop (P held)
    /// the derivative misses by far more than 1 %.
    #[test]
    fn periodicity_loop_matches_the_self_consistent_eigenvalue_of_a_two_by_two_system() {
        use crate::aeroelastic::problem::setup::PeriodicityFrequency;
        let (c, d) = (0.3_f64, 1.5_f64);
        let rotor = |omega_rotor: f64| RotorContext {
            blade_count: 4,
            rotor_speed_rad_s: omega_rotor,
            blade_phase: 0,
            periodicity_frequency: PeriodicityFrequency::Mode,
        };
        let root = |k: f64, p: f64| {
            let stiffness = k + p * d;
            Complex64::new(-c / 2.0, (stiffness - c * c / 4.0).sqrt())
        };
        let consistent = |k: f64, omega_rotor: f64| {
            let r = rotor(omega_rotor);
            let mut l = root(k, 1.0);
            for _ in 0..200 {
                l = root(k, r.periodicity_factor(l.im));
            }
            l
        };
        let (k, omega_rotor) = (4.0, 1.3);
        let l = consistent(k, omega_rotor);
        let base = Affine {
            a0: Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => 1.0,
                (1, 0) => -k,
                (1, 1) => -c,
                _ => 0.0,
            }),
            delta: Some(Mat::from_fn(
                2,
                2,
                |i, j| if (i, j) == (1, 0) { -d } else { 0.0 },
            )),
        };
        let dk = VariableDerivative {
            system: Ok(Affine {
                a0: Mat::from_fn(2, 2, |i, j| if (i, j) == (1, 0) { -1.0 } else { 0.0 }),
                delta: Some(Mat::zeros(2, 2)),
            }),
            explicit_periodicity: 0.0,
        };
        let d_rotor = VariableDerivative {
            system: Ok(Affine {
                a0: Mat::zeros(2, 2),
                delta: Some(Mat::zeros(2, 2)),
            }),
            explicit_periodicity: periodicity_rotor_speed_slope(&rotor(omega_rotor), l.im),
        };
        let (value, ds) = eigenvalue_derivatives(
            &base,
            l,
            Periodicity::Own(rotor(omega_rotor)),
            &[&dk, &d_rotor],
        )
        .expect("derivatives");
        assert!((value - l).norm() < 1e-9, "{value} {l}");
        let h = 1e-5;
        let fd_k = (consistent(k + h, omega_rotor) - consistent(k - h, omega_rotor)) / (2.0 * h);
        let fd_rotor =
            (consistent(k, omega_rotor + h) - consistent(k, omega_rotor - h)) / (2.0 * h);
        let (an_k, an_rotor) = (ds[0].clone().expect("k"), ds[1].clone().expect("Ω"));
        assert!((an_k - fd_k).norm() < 1e-6 * fd_k.norm(), "{an_k} {fd_k}");
        assert!(
            (an_rotor - fd_rotor).norm() < 1e-6 * fd_rotor.norm(),
            "{an_rotor} {fd_rotor}"
        );
        // Held P: the loop's share is not small here.
        let (_, held) = eigenvalue_derivatives(
            &base,
            l,
            Periodicity::Fixed(rotor(omega_rotor).periodicity_factor(l.im)),
            &[&dk],
        )
        .expect("held");
        let held = held[0].clone().expect("k");
        assert!((held - fd_k).norm() > 0.05 * fd_k.norm(), "{held} {fd_k}");
    }

    /// A tie is refused: a 2×2 Jordan block's eigenvalue has yᴴx = 0.
    #[test]
    fn a_defective_eigenvalue_is_refused() {
        let a = Mat::from_fn(2, 2, |i, j| if (i, j) == (0, 1) { 1.0 } else { 0.0 });
        assert!(eigentriplet(&a, Complex64::new(1e-3, 0.0)).is_err());
    }

    /// The sweep's eigenvalue names the root: a guess that inverse iteration carries to
    /// another root (the oscillator's roots lie at −0.1 ± 1.997i, the guess 25 % away) is
    /// refused rather than given that root's derivative.
    #[test]
    fn a_guess_that_converges_to_another_root_is_refused() {
        let base = Affine {
            a0: Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => 1.0,
                (1, 0) => -4.0,
                (1, 1) => -0.2,
                _ => 0.0,
            }),
            delta: None,
        };
        let exact = Complex64::new(-0.1, (4.0f64 - 0.01).sqrt());
        assert!(eigenvalue_derivatives(&base, exact, Periodicity::Fixed(1.0), &[]).is_ok());
        let far = exact + Complex64::new(0.0, -0.5);
        let refused = eigenvalue_derivatives(&base, far, Periodicity::Fixed(1.0), &[]);
        assert!(refused.is_err_and(|e| e.to_string().contains("another root")));
    }
}
