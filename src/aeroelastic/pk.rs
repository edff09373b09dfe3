//! The p-k method (Hassig 1971): the frequency-domain cross-check of the state-space
//! eigen-analysis, with an exact lift deficiency function such as Theodorsen's C(k).
//!
//! For each mode the circulatory lift of every strip is frozen at F(k_s), k_s = ω·b_s/U_s with
//! ω the mode's current damped frequency, so that the loads become
//! L = L_nc + F·(L_qs - L_nc) with L_qs the quasi-steady strip loads and L_nc their
//! non-circulatory part (crate::aero::strip with L1 off). The complex quadratic eigenproblem
//!
//! ```text
//!     [s²(M - M_a(F)) + s(G - G_a(F)) + (K - K_a(F))] q = 0
//! ```
//!
//! is solved in companion form, and ω is iterated to self-consistency. At zero damping s = iω
//! exactly, so the p-k flutter point with F = C_J(k) (Jones) equals the state-space Wagner
//! flutter point, and with F = C(k) it is the exact Theodorsen flutter point.

use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Par, diag::Diag};
use nalgebra::DMatrix;
use num_complex::Complex64;

use super::system::AeroStrip;
use crate::aero::strip::{input, output};
use crate::aero::{Circulation, LoadComponents};
use crate::error::AnalysisError;
use crate::structure::ModalModel;

/// Eigenvalues s of the p-k problem for the strips' circulation frozen at `deficiency(k_s)`.
fn frozen_eigenvalues(
    structure: &ModalModel,
    strips: &[AeroStrip],
    omega_rad_s: f64,
    deficiency: &dyn Fn(f64) -> Complex64,
) -> Result<Vec<Complex64>, AnalysisError> {
    let n = structure.mode_count();
    let to_c = |m: &DMatrix<f64>| m.map(|v| Complex64::new(v, 0.0));
    let (mut m_t, mut g_t, mut k_t) = (
        to_c(&structure.mass),
        to_c(&structure.damping),
        to_c(&structure.stiffness),
    );
    for strip in strips {
        let mut qs = strip.model;
        qs.circulation = Circulation::QuasiSteady;
        qs.inflow = None;
        let mut nc = qs;
        nc.loads = LoadComponents {
            l1: false,
            ..qs.loads
        };
        let (d_qs, d_nc) = (qs.state_space().d, nc.state_space().d);
        let s = &strip.model.section;
        let f = deficiency(omega_rad_s * s.semichord_m / s.airspeed_m_s);
        let d = |r: usize, j: usize| {
            Complex64::new(d_nc[(r, j)], 0.0) + f * (d_qs[(r, j)] - d_nc[(r, j)])
        };
        let (flap, pitch) = (&strip.motion.flap_m, &strip.motion.pitch_rad);
        for i in 0..n {
            for k in 0..n {
                let w = |r: usize| {
                    strip.width_m * (flap[i] * d(output::LIFT, r) + pitch[i] * d(output::MOMENT, r))
                };
                let motion =
                    |h_row: usize, a_row: usize| w(h_row) * (-flap[k]) + w(a_row) * pitch[k];
                m_t[(i, k)] -= motion(input::H_DDOT, input::ALPHA_DDOT);
                g_t[(i, k)] -= motion(input::H_DOT, input::ALPHA_DOT);
                k_t[(i, k)] -= motion(input::H, input::ALPHA);
            }
        }
    }
    // -M̃⁻¹K̃ and -M̃⁻¹G̃ by one LU (no explicit inverse).
    let lu = m_t.lu();
    let singular = || AnalysisError::numerical("the p-k mass matrix is singular");
    let ak = -lu.solve(&k_t).ok_or_else(singular)?;
    let ag = -lu.solve(&g_t).ok_or_else(singular)?;
    let a = Mat::<Complex64>::from_fn(2 * n, 2 * n, |r, c| match (r < n, c < n) {
        (true, true) => Complex64::new(0.0, 0.0),
        (true, false) => Complex64::new(if c - n == r { 1.0 } else { 0.0 }, 0.0),
        (false, true) => ak[(r - n, c)],
        (false, false) => ag[(r - n, c - n)],
    });
    let dim = 2 * n;
    let mut s = Diag::<Complex64>::zeros(dim);
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(evd::evd_scratch::<Complex64>(
        dim,
        ComputeEigenvectors::No,
        ComputeEigenvectors::No,
        par,
        Default::default(),
    ));
    evd::evd_cplx(
        a.as_ref(),
        s.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .map_err(|e| AnalysisError::numerical(format!("p-k eigen-solve failed ({e:?})")))?;
    Ok((0..dim).map(|i| s[i]).collect())
}

/// The p-k eigenvalue of each mode (started at its in-vacuo frequency, or at `start`), with
/// its frequency iterated until it changes by less than 1e-10 relative.
pub fn pk_eigenvalues(
    structure: &ModalModel,
    strips: &[AeroStrip],
    deficiency: &dyn Fn(f64) -> Complex64,
    start: Option<&[Complex64]>,
) -> Result<Vec<Complex64>, AnalysisError> {
    let n = structure.mode_count();
    let mut result = Vec::with_capacity(n);
    for i in 0..n {
        let mut current = match start {
            Some(s) => s[i],
            None => Complex64::new(0.0, structure.modes[i].frequency_rad_s),
        };
        let mut converged = false;
        for _ in 0..200 {
            let roots = frozen_eigenvalues(structure, strips, current.im.abs(), deficiency)?;
            let next = roots
                .iter()
                .filter(|r| r.im >= 0.0)
                .min_by(|a, b| (**a - current).norm().total_cmp(&(**b - current).norm()))
                .copied()
                .ok_or_else(|| {
                    AnalysisError::numerical("the p-k problem has no oscillatory root")
                })?;
            let change = (next.im - current.im).abs();
            current = next;
            if change <= 1e-10 * current.im.abs().max(1e-12) {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(AnalysisError::numerical(format!(
                "p-k iteration of mode {i} did not converge"
            )));
        }
        result.push(current);
    }
    Ok(result)
}
