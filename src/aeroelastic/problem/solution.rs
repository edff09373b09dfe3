//! The eigen-solution of one assembled system as the tracking reads it (the roots, their
//! structural participation and modal parts, and the physical shapes) and what a solve cost.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::aeroelastic::eigen::{EigenPair, eigen_upper_half};
use crate::aeroelastic::system::AeroelasticSystem;
use crate::error::AnalysisError;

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
    /// (crate::aeroelastic::problem::solution_cache), not counted in `dense`.
    pub shared: usize,
    /// Points whose other roots were certified by an argument-principle count instead of a
    /// dense solve (crate::aeroelastic::periodicity::continuation).
    pub certified: usize,
    /// Points where continuation or the certificate failed or could not tell, solved densely
    /// instead.
    pub certificate_fallbacks: usize,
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
        self.certified += other.certified;
        self.certificate_fallbacks += other.certificate_fallbacks;
    }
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
