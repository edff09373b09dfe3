//! The symmetric generalized eigenproblem K φ = λ M φ of the structure (no Coriolis, no
//! damping), solved with faer on one thread (`Par::Seq`: the worker pool parallelises across
//! jobs, not inside one).
//!
//! M is symmetric positive definite, K symmetric (it may be indefinite: a rigid lag mode with
//! no hinge offset has λ = 0, a statically divergent blade λ < 0). With the Cholesky factor
//! M = L Lᵀ the problem becomes the standard self-adjoint one C y = λ y with C = L⁻¹ K L⁻ᵀ, and
//! φ = L⁻ᵀ y. Because the y are orthonormal, the φ are mass-normalised: φᵢᵀ M φⱼ = δᵢⱼ.
//!
//! The three steps are separate ([`MassFactor`]: factor M, reduce K to C, recover φ from y;
//! [`standard_lowest`]: the self-adjoint solve) because on a rotating beam M does not depend on
//! the rotor speed and K = K0 + Ω²K1: a sweep factors M and reduces K0 and K1 once, and each
//! point only adds C = C0 + Ω²C1 and solves (`crate::structure::beam::rotating`).
//!
//! A dense self-adjoint solver resolves eigenvalues to a small multiple of ε·|λ|_max in absolute
//! terms, so a rigid-body mode (a free hinge at Ω = 0) comes out as ±(round-off), about
//! 0.05·ε·|λ|_max on the example blades. Eigenvalues within 4·ε·|λ|_max,
//! [`EigenPairs::resolution`], are reported as exactly zero.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{
    LltRegularization, cholesky_in_place, cholesky_in_place_scratch,
};
use faer::linalg::evd::tridiag::{tridiag_in_place, tridiag_in_place_scratch};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::linalg::householder::{
    apply_block_householder_sequence_on_the_left_in_place_scratch,
    apply_block_householder_sequence_on_the_left_in_place_with_conj,
};
use faer::linalg::qr::no_pivoting::factor::recommended_block_size;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Conj, Mat, MatRef, Par};

use super::tridiagonal::lowest_eigenpairs;
use crate::error::AnalysisError;

/// The lowest eigenpairs, eigenvalues ascending, vectors mass-normalised (columns).
#[derive(Debug, Clone)]
pub struct EigenPairs {
    /// λ = ω² [rad²/s²].
    pub eigenvalues: Vec<f64>,
    pub vectors: Mat<f64>,
    /// Eigenvalues this close to zero are reported as zero: 4·ε·|λ|_max [rad²/s²].
    pub resolution: f64,
}

const PAR: Par = Par::Seq;

fn all_finite(a: MatRef<'_, f64>) -> bool {
    (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)].is_finite()))
}

/// The Cholesky factor L of a symmetric positive definite mass matrix, M = L Lᵀ.
#[derive(Debug, Clone)]
pub struct MassFactor {
    /// Lower triangular (the strict upper triangle is zero).
    lower: Mat<f64>,
}

impl MassFactor {
    /// Factors M (only its lower triangle is read).
    pub fn new(mass: MatRef<'_, f64>) -> Result<Self, AnalysisError> {
        let n = mass.nrows();
        if n == 0 || mass.ncols() != n {
            return Err(AnalysisError::numerical(
                "eigenproblem: the mass matrix must be square and not empty",
            ));
        }
        if !all_finite(mass) {
            return Err(AnalysisError::numerical(
                "eigenproblem: non-finite entry in the mass or stiffness matrix",
            ));
        }
        let mut l = mass.to_owned();
        let mut buffer =
            MemBuffer::new(cholesky_in_place_scratch::<f64>(n, PAR, Default::default()));
        cholesky_in_place(
            l.as_mut(),
            LltRegularization::default(),
            PAR,
            MemStack::new(&mut buffer),
            Default::default(),
        )
        .map_err(|e| {
            AnalysisError::numerical(format!(
                "the mass matrix is not positive definite ({e}); check mass and inertia data"
            ))
        })?;
        for j in 0..n {
            for i in 0..j {
                l[(i, j)] = 0.0;
            }
        }
        Ok(Self { lower: l })
    }

    pub fn dimension(&self) -> usize {
        self.lower.nrows()
    }

    /// C = L⁻¹ K L⁻ᵀ = L⁻¹ (L⁻¹ K)ᵀ for a symmetric K, symmetrised against round-off (the
    /// self-adjoint solver reads one triangle).
    pub fn reduce(&self, stiffness: MatRef<'_, f64>) -> Result<Mat<f64>, AnalysisError> {
        let n = self.dimension();
        if stiffness.nrows() != n || stiffness.ncols() != n {
            return Err(AnalysisError::numerical(
                "eigenproblem: mass and stiffness must be square and of equal size",
            ));
        }
        if !all_finite(stiffness) {
            return Err(AnalysisError::numerical(
                "eigenproblem: non-finite entry in the mass or stiffness matrix",
            ));
        }
        let mut x = stiffness.to_owned();
        solve_lower_triangular_in_place(self.lower.as_ref(), x.as_mut(), PAR);
        let mut c = x.transpose().to_owned();
        solve_lower_triangular_in_place(self.lower.as_ref(), c.as_mut(), PAR);
        Ok(Mat::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)])))
    }

    /// φ = L⁻ᵀ y, column by column.
    pub fn recover(&self, mut y: Mat<f64>) -> Mat<f64> {
        solve_upper_triangular_in_place(self.lower.transpose(), y.as_mut(), PAR);
        y
    }
}

/// The `count` lowest eigenpairs of the symmetric C (only its lower triangle is read), with
/// orthonormal vectors; eigenvalues within [`EigenPairs::resolution`] of zero are set to zero.
///
/// The steps of faer's `self_adjoint_evd` (Householder tridiagonalisation C = Q T Qᵀ, the
/// tridiagonal problem T = W S Wᵀ, y = Q w), with only the `count` lowest pairs of T solved
/// (bisection and inverse iteration, crate::structure::tridiagonal, where faer's divide and
/// conquer computes all n) and the back-transformation y = Q w applied to those columns only
/// (2n³ of about 6n³ flops of a full solve). [`full_standard_lowest`] is the complete solve
/// it is tested against.
pub fn standard_lowest(c: MatRef<'_, f64>, count: usize) -> Result<EigenPairs, AnalysisError> {
    let n = c.nrows();
    let count = count.min(n);
    if n < 2 {
        return full_standard_lowest(c, count);
    }
    let mut trid = Mat::<f64>::zeros(n, n);
    trid.copy_from_triangular_lower(c);
    let block = recommended_block_size::<f64>(n, n);
    let mut householder = Mat::<f64>::zeros(block, n - 1);
    {
        let mut buffer =
            MemBuffer::new(tridiag_in_place_scratch::<f64>(n, PAR, Default::default()));
        tridiag_in_place(
            trid.as_mut(),
            householder.as_mut(),
            PAR,
            MemStack::new(&mut buffer),
            Default::default(),
        );
    }
    let diagonal: Vec<f64> = (0..n).map(|i| trid[(i, i)]).collect();
    let subdiagonal: Vec<f64> = (0..n - 1).map(|i| trid[(i + 1, i)]).collect();
    // Only the `count` lowest pairs of the tridiagonal problem (crate::structure::tridiagonal).
    let lowest = lowest_eigenpairs(&diagonal, &subdiagonal, count)?;
    let mut vectors = Mat::<f64>::from_fn(n, count, |i, j| lowest.vectors[j][i]);
    {
        let mut buffer = MemBuffer::new(
            apply_block_householder_sequence_on_the_left_in_place_scratch::<f64>(
                n - 1,
                block,
                count,
            ),
        );
        apply_block_householder_sequence_on_the_left_in_place_with_conj(
            trid.as_ref().submatrix(1, 0, n - 1, n - 1),
            householder.as_ref(),
            Conj::No,
            vectors.as_mut().subrows_mut(1, n - 1),
            PAR,
            MemStack::new(&mut buffer),
        );
    }
    let largest = lowest.smallest.abs().max(lowest.largest.abs());
    Ok(lowest_of(&lowest.eigenvalues, largest, vectors))
}

/// The `count` lowest eigenvalues ascending, with the resolution rule of the module doc
/// (`largest`: the largest |λ| of the whole problem).
fn lowest_of(s: &[f64], largest: f64, vectors: Mat<f64>) -> EigenPairs {
    let resolution = 4.0 * f64::EPSILON * largest;
    let eigenvalues: Vec<f64> = s
        .iter()
        .map(|&v| if v.abs() <= resolution { 0.0 } else { v })
        .collect();
    EigenPairs {
        eigenvalues,
        vectors,
        resolution,
    }
}

/// [`standard_lowest`] by faer's complete self-adjoint solve (every vector back-transformed).
pub fn full_standard_lowest(c: MatRef<'_, f64>, count: usize) -> Result<EigenPairs, AnalysisError> {
    let n = c.nrows();
    let count = count.min(n);
    let mut s = Diag::<f64>::zeros(n);
    let mut u = Mat::<f64>::zeros(n, n);
    {
        let mut buffer = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
            n,
            ComputeEigenvectors::Yes,
            PAR,
            Default::default(),
        ));
        self_adjoint_evd(
            c,
            s.as_mut(),
            Some(u.as_mut()),
            PAR,
            MemStack::new(&mut buffer),
            Default::default(),
        )
        .map_err(|_| AnalysisError::numerical("the structural eigen-solver did not converge"))?;
    }
    let largest = (0..n).map(|j| s[j].abs()).fold(0.0, f64::max);
    let lowest: Vec<f64> = (0..count).map(|j| s[j]).collect();
    Ok(lowest_of(&lowest, largest, u.subcols(0, count).to_owned()))
}

/// Solves K φ = λ M φ for the `count` lowest eigenpairs.
pub fn lowest_modes(
    mass: MatRef<'_, f64>,
    stiffness: MatRef<'_, f64>,
    count: usize,
) -> Result<EigenPairs, AnalysisError> {
    let factor = MassFactor::new(mass)?;
    let c = factor.reduce(stiffness)?;
    let standard = standard_lowest(c.as_ref(), count)?;
    finish(&factor, standard)
}

/// Mass-normalised vectors from the standard problem's, checked finite.
pub fn finish(factor: &MassFactor, standard: EigenPairs) -> Result<EigenPairs, AnalysisError> {
    let vectors = factor.recover(standard.vectors);
    if standard.eigenvalues.iter().any(|x| !x.is_finite()) || !all_finite(vectors.as_ref()) {
        return Err(AnalysisError::numerical(
            "the structural eigen-solution is not finite",
        ));
    }
    Ok(EigenPairs {
        vectors,
        ..standard
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat(rows: usize, data: &[f64]) -> Mat<f64> {
        Mat::from_fn(rows, data.len() / rows, |i, j| {
            data[i * (data.len() / rows) + j]
        })
    }

    #[test]
    fn two_mass_chain_matches_closed_form_and_is_mass_normalised() {
        // m1 = 1, m2 = 2 on springs k1 = 3 (to ground), k2 = 1 between them:
        // det(K - λM) = (4 - λ)(1 - 2λ) - 1 = 2λ² - 9λ + 3 = 0.
        let m = mat(2, &[1.0, 0.0, 0.0, 2.0]);
        let k = mat(2, &[4.0, -1.0, -1.0, 1.0]);
        let e = lowest_modes(m.as_ref(), k.as_ref(), 2).unwrap();
        let disc = (81.0f64 - 24.0).sqrt();
        assert!((e.eigenvalues[0] - (9.0 - disc) / 4.0).abs() < 1e-12);
        assert!((e.eigenvalues[1] - (9.0 + disc) / 4.0).abs() < 1e-12);
        let modal_mass = e.vectors.transpose() * &m * &e.vectors;
        assert!((modal_mass - Mat::<f64>::identity(2, 2)).norm_l2() < 1e-12);
        let lambda = Mat::from_fn(2, 2, |i, j| if i == j { e.eigenvalues[i] } else { 0.0 });
        let residual = &k * &e.vectors - &m * &e.vectors * lambda;
        assert!(residual.norm_l2() < 1e-12);
    }

    #[test]
    fn lowest_pairs_by_bisection_and_truncated_back_transformation_equal_the_full_solve() {
        // A symmetric indefinite 40×40 matrix with a spread of scales, and its 7 lowest pairs.
        let n = 40;
        let c = Mat::from_fn(n, n, |i, j| {
            let (a, b) = (i.min(j) as f64, i.max(j) as f64);
            if i == j {
                (a - 12.0) * 3.0 + 1e3 * (a / 39.0).powi(4)
            } else {
                ((a + 1.0) * (b + 2.0)).sin() / (1.0 + b - a)
            }
        });
        let fast = standard_lowest(c.as_ref(), 7).unwrap();
        let full = full_standard_lowest(c.as_ref(), 7).unwrap();
        for j in 0..7 {
            let scale = full.eigenvalues[n.min(7) - 1].abs().max(1.0);
            assert!((fast.eigenvalues[j] - full.eigenvalues[j]).abs() < 1e-12 * scale);
            let dot: f64 = (0..n)
                .map(|i| fast.vectors[(i, j)] * full.vectors[(i, j)])
                .sum();
            assert!(
                (dot.abs() - 1.0).abs() < 1e-12,
                "vector {j}: |y·y'| = {dot}"
            );
            // The residual of the pair itself.
            let y = fast.vectors.col(j);
            let r = &c * y - fast.eigenvalues[j] * y;
            assert!(r.norm_l2() < 1e-10, "vector {j}: residual {}", r.norm_l2());
        }
    }

    #[test]
    fn indefinite_mass_is_a_numerical_error_not_a_panic() {
        let m = mat(2, &[1.0, 0.0, 0.0, -1.0]);
        let k = Mat::<f64>::identity(2, 2);
        assert!(matches!(
            lowest_modes(m.as_ref(), k.as_ref(), 2),
            Err(AnalysisError::Numerical(_))
        ));
    }
}
