//! Mode identification and tracking (MODEL.md §5): modes are followed from one solution to the
//! next by the similarity of their physical shapes (modal assurance criterion on the structural
//! part of the eigenvector, mapped through the mode shapes so that solutions at different rotor
//! speeds compare in one space) plus an eigenvalue-jump penalty, with a one-to-one assignment
//! (never by sorting).
//!
//! - Identification at the first point starts from the in-vacuo structure: with the
//!   aerodynamic loads switched off (coupling 0) the aerodynamic states do not act on the
//!   structure, so a pure aerodynamic root has an exactly zero structural part and the n
//!   structural roots are the ones with a structural part; each takes the name of the in-vacuo
//!   mode it is made of. The loads are then switched on in steps, tracking at each step.
//! - Tracking cost of joining mode k (previous eigenvalue s_k, shape φ_k) to candidate j:
//!   `(1 - MAC(φ_k, φ_j)) + |s_j - s_k| / max(|s_k|, s_ref) + 1.5·(1 - π_j)`, s_ref a tenth of
//!   the lowest in-vacuo frequency and π_j the candidate's structural participation (the
//!   unit-free share of its participation factors in the structural states, see
//!   [`super::eigen`]). The last term is what keeps a structural mode from being joined to an
//!   aerodynamic lag root that lies near it and, being driven by it, has a similar shape. The
//!   candidates left over are the aerodynamic lag roots.
//! - Confidence of a join: `MAC · exp(-|s_j - s_k| / (0.3·max(|s_k|, s_ref)))`, in [0, 1]; a join
//!   below [`LOW_CONFIDENCE`] is flagged in the output.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::assignment::assign;
use super::classification::Root;
use super::problem::setup::PointSetup;
use super::problem::solution::{Solution, SolveCounts};
use super::problem::solve::solve_shared_at;
use crate::aero::AeroModel;
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Joins with a confidence below this are flagged.
pub const LOW_CONFIDENCE: f64 = 0.6;

/// Weight of the structural-participation term of the tracking cost.
const PARTICIPATION_WEIGHT: f64 = 1.5;

/// The Wagner++ self-consistency of one mode's periodicity factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicityIteration {
    pub factor: f64,
    pub iterations: usize,
    pub converged: bool,
}

/// A structural mode at one solution.
#[derive(Debug, Clone)]
pub struct TrackedMode {
    pub name: String,
    pub eigenvalue: Complex64,
    /// Structural part of the eigenvector in modal coordinates q.
    pub modal: Vec<Complex64>,
    /// Physical shape (flap, pitch·ℓ, lag at the stations), for comparisons across points.
    pub shape: Vec<Complex64>,
    pub confidence: f64,
    pub periodicity: Option<PeriodicityIteration>,
}

impl TrackedMode {
    /// Damping ratio ζ = -σ/|s| (MODEL.md §1); 1 for a zero eigenvalue's limit is avoided.
    pub fn damping_ratio(&self) -> f64 {
        let s = self.eigenvalue;
        if s.norm() == 0.0 {
            0.0
        } else {
            -s.re / s.norm()
        }
    }

    pub fn frequency_rad_s(&self) -> f64 {
        self.eigenvalue.im
    }
}

/// What tracking one point's modes reads besides the previous modes: the point and its shape
/// basis, the aerodynamic model, the periodicity iteration's relative tolerance and iteration
/// cap, and the run's control (checked before every solve).
#[derive(Clone, Copy)]
pub struct TrackContext<'a> {
    pub setup: &'a PointSetup,
    pub basis: &'a DMatrix<f64>,
    pub model: AeroModel,
    /// Relative frequency change that ends a periodicity (or wake) iteration.
    pub tolerance: f64,
    pub max_iterations: usize,
    pub control: &'a RunControl<'a>,
}

impl<'a> TrackContext<'a> {
    /// The context of the positional arguments the tracking entry points take (those
    /// tests/physics/fast_periodicity.rs and tests/physics/fast_returning_wake.rs call).
    pub fn new(
        setup: &'a PointSetup,
        basis: &'a DMatrix<f64>,
        model: AeroModel,
        tolerance: f64,
        max_iterations: usize,
        control: &'a RunControl<'a>,
    ) -> Self {
        Self {
            setup,
            basis,
            model,
            tolerance,
            max_iterations,
            control,
        }
    }

    /// The reference eigenvalue scale of the point ([`reference_scale`]).
    pub fn s_ref(&self) -> f64 {
        reference_scale(self.setup)
    }
}

/// Modal assurance criterion |aᴴb|² / (|a|²|b|²); 0 if either is zero.
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    mac_of_norms(a, b, norm_sqr(a), norm_sqr(b))
}

/// Σ|x|² of a shape, the denominator's factor of [`mac`].
fn norm_sqr(a: &[Complex64]) -> f64 {
    a.iter().map(|x| x.norm_sqr()).sum()
}

/// [`mac`] with the shapes' Σ|x|² given: a join compares every mode with every root, and
/// computing each shape's sum once leaves one pass over the stations per pair instead of three
/// (the same sums in the same order, so the same value to the bit).
fn mac_of_norms(a: &[Complex64], b: &[Complex64], aa: f64, bb: f64) -> f64 {
    let ab: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (aa * bb)
    }
}

/// The one-to-one join of `previous` modes to candidates of `solution`: per mode, the
/// candidate index and the join's confidence.
pub fn join(previous: &[TrackedMode], solution: &Solution, s_ref: f64) -> Vec<(usize, f64)> {
    let candidate_norms: Vec<f64> = solution.shapes.iter().map(|q| norm_sqr(q)).collect();
    let cost: Vec<Vec<f64>> = previous
        .iter()
        .map(|p| {
            let scale = p.eigenvalue.norm().max(s_ref);
            let own = norm_sqr(&p.shape);
            solution
                .pairs
                .iter()
                .zip(&solution.shapes)
                .zip(&candidate_norms)
                .map(|((c, shape), &norm)| {
                    (1.0 - mac_of_norms(&p.shape, shape, own, norm))
                        + (c.value - p.eigenvalue).norm() / scale
                        + PARTICIPATION_WEIGHT * (1.0 - c.leading_participation)
                })
                .collect()
        })
        .collect();
    let chosen = assign(&cost);
    previous
        .iter()
        .zip(chosen)
        .map(|(p, j)| {
            let scale = p.eigenvalue.norm().max(s_ref);
            let jump = (solution.pairs[j].value - p.eigenvalue).norm() / scale;
            (j, mac(&p.shape, &solution.shapes[j]) * (-jump / 0.3).exp())
        })
        .collect()
}

/// Mode `previous` joined to root `j` of `solution` (no periodicity iteration recorded).
pub(crate) fn tracked(
    previous: &TrackedMode,
    solution: &Solution,
    j: usize,
    confidence: f64,
) -> TrackedMode {
    TrackedMode {
        name: previous.name.clone(),
        eigenvalue: solution.pairs[j].value,
        modal: solution.modal[j].clone(),
        shape: solution.shapes[j].clone(),
        confidence,
        periodicity: None,
    }
}

/// Reference eigenvalue scale s_ref: a tenth of the lowest non-zero in-vacuo frequency.
pub fn reference_scale(setup: &PointSetup) -> f64 {
    let lowest = setup
        .structure
        .modes
        .iter()
        .map(|m| m.frequency_rad_s)
        .filter(|w| *w > 0.0)
        .fold(f64::INFINITY, f64::min);
    if lowest.is_finite() {
        0.1 * lowest
    } else {
        1.0
    }
}

/// Identifies the structural modes at the first point of a sweep: in vacuo first, then with the
/// aerodynamic loads switched on in `steps` steps. Returns the modes, the final solution and
/// the dense solves spent (1 + steps).
pub fn identify(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    steps: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Solution, SolveCounts), AnalysisError> {
    let n = setup.structure.mode_count();
    let s_ref = reference_scale(setup);
    let p_initial = |w: f64| match setup.rotor {
        Some(r) => r.periodicity_factor(w),
        None => 1.0,
    };
    control.checkpoint()?;
    // Through the shared solutions: in vacuo the models of one system size are one matrix,
    // and off the collective Wagner++'s steps are Wagner's (no inflow state for P to act on).
    let (vacuo, mut counts) = solve_shared_at(setup, basis, model, 1.0, 0.0)?;
    // Cost of naming candidate j after in-vacuo mode i: its share of q outside mode i plus its
    // frequency distance; candidates without structural part cost more than any structural one.
    let cost: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let w = setup.structure.modes[i].frequency_rad_s;
            vacuo
                .pairs
                .iter()
                .zip(&vacuo.modal)
                .map(|(p, q)| {
                    let norm: f64 = q.iter().map(|x| x.norm_sqr()).sum();
                    if norm < 1e-20 {
                        return 10.0;
                    }
                    (1.0 - q[i].norm_sqr() / norm)
                        + (p.value - Complex64::new(0.0, w)).norm() / w.max(s_ref)
                })
                .collect()
        })
        .collect();
    let chosen = assign(&cost);
    let mut modes: Vec<TrackedMode> = chosen
        .iter()
        .enumerate()
        .map(|(i, &j)| TrackedMode {
            name: setup.structure.modes[i].name.clone(),
            eigenvalue: vacuo.pairs[j].value,
            modal: vacuo.modal[j].clone(),
            shape: vacuo.shapes[j].clone(),
            confidence: 1.0,
            periodicity: None,
        })
        .collect();
    let mut last = vacuo;
    for step in 1..=steps.max(1) {
        let coupling = step as f64 / steps.max(1) as f64;
        control.checkpoint()?;
        if model.has_periodicity() {
            // Continuation with the periodicity factor at each mode's current frequency is done
            // by the caller's self-consistent solve at full coupling; here one common factor
            // (that of the lowest mode) keeps the continuation cheap.
            let p = p_initial(modes[0].frequency_rad_s());
            let (solution, cost) = solve_shared_at(setup, basis, model, p, coupling)?;
            last = solution;
            counts += cost;
        } else {
            let (solution, cost) = solve_shared_at(setup, basis, model, 1.0, coupling)?;
            last = solution;
            counts += cost;
        }
        let joins = join(&modes, &last, s_ref);
        modes = modes
            .iter()
            .zip(joins)
            .map(|(m, (j, c))| tracked(m, &last, j, c))
            .collect();
    }
    Ok((modes, last, counts))
}

/// Every eigenvalue of `solution` with its structural participation, marked `tracked` when it
/// is joined to a structural mode; the others are the aerodynamic lag roots.
pub fn all_roots(solution: &Solution, joins: &[(usize, f64)]) -> Vec<Root> {
    solution
        .pairs
        .iter()
        .enumerate()
        .map(|(j, p)| Root {
            value: p.value,
            structural_participation: p.leading_participation,
            tracked: joins.iter().any(|(k, _)| *k == j),
        })
        .collect()
}
