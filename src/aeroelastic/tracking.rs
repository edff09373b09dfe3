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
use super::eigen::{EigenPair, eigen_upper_half};
use super::setup::PointSetup;
use super::system::{AeroelasticSystem, assemble};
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

/// One root of a solved system: the eigenvalue (Im s ≥ 0) and the share of its participation
/// factors in the structural states (crate::aeroelastic::eigen).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolvedPair {
    pub value: Complex64,
    pub leading_participation: f64,
}

/// The eigen-solution of one assembled system: every root with Im s ≥ 0, its modal part q
/// (the first n entries of the unit state eigenvector) and its physical shape. The full state
/// vectors are not kept: tracking, joins and descriptions read only q, and a solution is
/// shared between identical systems ([`super::solution_cache`]).
#[derive(Debug, Clone)]
pub struct Solution {
    pub pairs: Vec<SolvedPair>,
    pub modal: Vec<Vec<Complex64>>,
    pub shapes: Vec<Vec<Complex64>>,
}

impl Solution {
    /// The solution of `pairs` (full state vectors) with `n` modal coordinates.
    pub(crate) fn from_pairs(pairs: Vec<EigenPair>, n: usize, basis: &DMatrix<f64>) -> Self {
        let modal: Vec<Vec<Complex64>> = pairs.iter().map(|p| p.vector[..n].to_vec()).collect();
        Self::from_modal(
            pairs
                .iter()
                .map(|p| SolvedPair {
                    value: p.value,
                    leading_participation: p.leading_participation,
                })
                .collect(),
            modal,
            basis,
        )
    }

    /// The solution of roots `pairs` with modal parts `modal`, shapes through `basis`.
    pub(crate) fn from_modal(
        pairs: Vec<SolvedPair>,
        modal: Vec<Vec<Complex64>>,
        basis: &DMatrix<f64>,
    ) -> Self {
        let shapes = modal.iter().map(|q| physical_shape(basis, q)).collect();
        Self {
            pairs,
            modal,
            shapes,
        }
    }
}

/// What a solution cost, returned with it (not kept in a thread-local), so that a sweep can
/// report its solves per model and the fast path its fallbacks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolveCounts {
    /// Dense eigen-solves (Hessenberg + Schur QR + vectors).
    pub dense: usize,
    /// Complex LU factorisations of the fast path: Newton steps on the reduced operator T(s)
    /// (n × n, crate::aeroelastic::reduced) and inverse-iteration steps on A(P) (N × N).
    pub lu: usize,
    /// Newton solves on the reduced problem (one per mode per periodicity iteration).
    pub newton: usize,
    /// Modes (and Wagner++ roots judged at their own periodicity factor) whose fast solve
    /// failed a check and were re-done densely.
    pub fallbacks: usize,
    /// Dense solutions found already solved for an identical system
    /// (crate::aeroelastic::solution_cache), not counted in `dense`.
    pub shared: usize,
}

impl SolveCounts {
    /// `n` dense solves.
    pub fn dense(n: usize) -> Self {
        Self {
            dense: n,
            ..Self::default()
        }
    }
}

impl std::ops::AddAssign for SolveCounts {
    fn add_assign(&mut self, other: Self) {
        self.dense += other.dense;
        self.lu += other.lu;
        self.newton += other.newton;
        self.fallbacks += other.fallbacks;
        self.shared += other.shared;
    }
}

/// Assembles and solves the system of `setup` for `model`.
pub fn solve(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    periodicity: f64,
    coupling: f64,
) -> Result<Solution, AnalysisError> {
    let system = assemble(
        &setup.structure,
        &setup.strips_for(model, periodicity),
        coupling,
    )?;
    solve_system(&system, basis)
}

/// [`solve`] at full coupling through the point's shared solutions when it has them
/// ([`PointSetup::shared_solutions`]), with what it cost: one dense solve, or one shared.
pub(crate) fn solve_shared(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    periodicity: f64,
) -> Result<(Solution, SolveCounts), AnalysisError> {
    solve_shared_at(setup, basis, model, periodicity, 1.0)
}

/// [`solve_shared`] at aerodynamic load factor `coupling`.
pub(crate) fn solve_shared_at(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    periodicity: f64,
    coupling: f64,
) -> Result<(Solution, SolveCounts), AnalysisError> {
    let Some(cache) = &setup.shared_solutions else {
        return Ok((
            solve(setup, basis, model, periodicity, coupling)?,
            SolveCounts::dense(1),
        ));
    };
    let system = assemble(
        &setup.structure,
        &setup.strips_for(model, periodicity),
        coupling,
    )?;
    let (solution, solved) = cache.solve(&system, basis)?;
    let counts = if solved {
        SolveCounts::dense(1)
    } else {
        SolveCounts {
            shared: 1,
            ..SolveCounts::default()
        }
    };
    Ok((solution, counts))
}

/// The dense solve of an assembled system: its roots with Im s ≥ 0, their modal parts and
/// physical shapes.
pub(crate) fn solve_system(
    system: &AeroelasticSystem,
    basis: &DMatrix<f64>,
) -> Result<Solution, AnalysisError> {
    let n = system.mode_count;
    let pairs = eigen_upper_half(system.a.as_ref(), 2 * n)?;
    Ok(Solution::from_pairs(pairs, n, basis))
}

pub(crate) fn physical_shape(basis: &DMatrix<f64>, q: &[Complex64]) -> Vec<Complex64> {
    (0..basis.nrows())
        .map(|r| (0..q.len()).map(|i| q[i] * basis[(r, i)]).sum())
        .collect()
}

/// Modal assurance criterion |aᴴb|² / (|a|²|b|²); 0 if either is zero.
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    let ab: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let aa: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let bb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    if aa == 0.0 || bb == 0.0 {
        0.0
    } else {
        ab.norm_sqr() / (aa * bb)
    }
}

/// The one-to-one join of `previous` modes to candidates of `solution`: per mode, the
/// candidate index and the join's confidence.
pub fn join(previous: &[TrackedMode], solution: &Solution, s_ref: f64) -> Vec<(usize, f64)> {
    let cost: Vec<Vec<f64>> = previous
        .iter()
        .map(|p| {
            let scale = p.eigenvalue.norm().max(s_ref);
            solution
                .pairs
                .iter()
                .zip(&solution.shapes)
                .map(|(c, shape)| {
                    (1.0 - mac(&p.shape, shape))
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

/// Tracks `previous` modes into the system of `setup` for `model`. For Wagner++ each mode's
/// periodicity factor P_n (crate::aeroelastic::setup::RotorContext) is iterated with the mode's
/// own damped frequency until the frequency changes by less than `tolerance` (relative), at
/// most `max_iterations` times.
/// Returns the modes and every root of the system (for Wagner++ the system at P(0) = 1, the
/// real roots' own frequency), each marked whether it was joined to a structural mode there,
/// and the dense solves spent.
pub fn track(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    previous: &[TrackedMode],
    tolerance: f64,
    max_iterations: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    if super::blade_phase::has_returning_wake(setup, model) {
        return super::wake_iteration::track_returning_wake(
            setup,
            basis,
            model,
            previous,
            tolerance,
            max_iterations,
            control,
        );
    }
    let s_ref = reference_scale(setup);
    let Some(rotor) = setup.rotor.filter(|_| model.has_periodicity()) else {
        control.checkpoint()?;
        let (solution, counts) = solve_shared(setup, basis, model, 1.0)?;
        let joins = join(previous, &solution, s_ref);
        let roots = all_roots(&solution, &joins);
        let modes = previous
            .iter()
            .zip(joins)
            .map(|(m, (j, c))| tracked(m, &solution, j, c))
            .collect();
        return Ok((modes, roots, counts));
    };
    let factor = |w: f64| rotor.periodicity_factor(w);
    let mut modes = Vec::with_capacity(previous.len());
    let mut counts = SolveCounts::default();
    for (k, prev) in previous.iter().enumerate() {
        let mut omega = prev.frequency_rad_s();
        let mut result = None;
        for iteration in 1..=max_iterations.max(1) {
            let p = factor(omega);
            control.checkpoint()?;
            let solution = solve(setup, basis, model, p, 1.0)?;
            counts.dense += 1;
            let (j, c) = join(previous, &solution, s_ref)[k];
            let new_omega = solution.pairs[j].value.im;
            let converged = (new_omega - omega).abs() <= tolerance * new_omega.abs().max(s_ref);
            let mut m = tracked(prev, &solution, j, c);
            m.periodicity = Some(PeriodicityIteration {
                factor: p,
                iterations: iteration,
                converged,
            });
            omega = new_omega;
            let done = converged || iteration == max_iterations.max(1);
            result = Some((m, solution));
            if done {
                break;
            }
        }
        let Some((m, _)) = result else {
            return Err(AnalysisError::numerical("no periodicity iteration ran"));
        };
        modes.push(m);
    }
    // The aerodynamic lag roots are real: their own frequency is zero, where P(0) = 1. Read
    // them in that system, not in a mode's, where a negative P can turn the inflow state's
    // own feedback positive and show a spurious unstable real root (P scales the inflow's
    // contribution to the downwash, which closes the inflow loop too).
    control.checkpoint()?;
    let solution = solve(setup, basis, model, 1.0, 1.0)?;
    counts.dense += 1;
    let roots = all_roots(&solution, &join(previous, &solution, s_ref));
    Ok((modes, roots, counts))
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
