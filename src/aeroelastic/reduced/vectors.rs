//! Full state vectors of the first-order system from the reduced ones, and the checks that
//! are expressed on the full system.
//!
//! Write the system of crate::aeroelastic::system as the pencil 𝓔ż = 𝓕z, z = [q, v, x]:
//!
//! ```text
//!     q̇ = v,    M̃v̇ = -K̃q - G̃v + Σ E_s x_s,    ẋ_s - B2_s Φ_sᵀ v̇ = A_s x_s + (B0_s q + B1_s v)Φ_sᵀ
//! ```
//!
//! (B_k Φᵀ = B_s·P_k of system.rs, with the lag port's b_v·lagᵀ in B1; E_s = c·Δr·Φ_s·C_s,
//! Φ_s = [flap, pitch, lag] and C_s's rows F_z, M, F_v: crate::aeroelastic::reduced::operator),
//! so A = 𝓔⁻¹𝓕.
//!
//! **Right vector.** A root (s, q) of T(s)q = 0 is the eigenpair of A with
//! x = [q, s·q, x_1, …, x_S], x_s = R_s⁻¹ B_s(s) Φ_sᵀ q (R_s = sI - A_s); a strip whose states
//! were kept in the bordered problem gives its x_k directly.
//!
//! **Left vector.** ψᴴA = sψᴴ is χᴴ(𝓕 - s𝓔) = 0 with ψᴴ = χᴴ𝓔. Column by column, with w the
//! left null vector of T(s) (wᴴT(s) = 0):
//!
//! ```text
//!     χ2 = w,   χ3_s = R_s⁻ᴴ E_sᵀ w,   χ1 = (G̃ᵀ + s̄M̃ᵀ)w - Σ Φ_s (B1_s + s̄B2_s)ᵀ χ3_s
//!     ψ  = [χ1,  M̃ᵀw - Σ Φ_s B2_sᵀ χ3_s,  χ3]
//! ```
//!
//! (the q-column then reduces to wᴴT(s) = 0); the bordered problem's left null vector [w; y]
//! gives χ3_k = y. With ψ and x the participation factors are those of crate::aeroelastic::eigen.
//!
//! **Residual.** A·x is applied without forming A: y = [v, M̃⁻¹(-K̃q - G̃v + ΣE_s x_s),
//! A_s x_s + (B0 q + B1 v + B2 y_v)Φᵀ]; the check is ‖Ax - sx‖ / (‖A‖_F ‖x‖), with the
//! Frobenius norm of A computed blockwise (‖A‖_F ≥ ‖A‖_2, so the ratio is at most √dim smaller
//! than the 2-norm backward error).

use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;

use super::operator::{Mat3c, PORTS, ReducedSystem, Vec3c};
use crate::error::AnalysisError;

fn zero() -> Complex64 {
    Complex64::new(0.0, 0.0)
}

/// M̃⁻¹ applied to a complex vector (real and imaginary parts through one real LU).
fn solve_mass(sys: &ReducedSystem, rhs: &[Complex64]) -> Result<Vec<Complex64>, AnalysisError> {
    let n = sys.mode_count;
    let lu = sys.mass_total.partial_piv_lu();
    let b = Mat::<f64>::from_fn(n, 2, |i, j| if j == 0 { rhs[i].re } else { rhs[i].im });
    let x = lu.solve(&b);
    let out: Vec<Complex64> = (0..n)
        .map(|i| Complex64::new(x[(i, 0)], x[(i, 1)]))
        .collect();
    if out.iter().all(|z| z.is_finite()) {
        Ok(out)
    } else {
        Err(AnalysisError::numerical(
            "the aeroelastic mass matrix is singular",
        ))
    }
}

/// A modal vector of length n and, if given, a kept strip with its n_k states.
fn check_lengths(
    sys: &ReducedSystem,
    modal: &[Complex64],
    kept: Option<(usize, &[Complex64])>,
) -> Result<(), AnalysisError> {
    let kept_ok = kept.is_none_or(|(k, states)| {
        sys.strips
            .get(k)
            .is_some_and(|st| states.len() >= st.n_states)
    });
    if modal.len() == sys.mode_count && kept_ok {
        Ok(())
    } else {
        Err(AnalysisError::numerical(
            "the reduced vector does not match the system",
        ))
    }
}

/// The full right eigenvector [q, s·q, x_1 … x_S] (not normalised); `kept` gives the states
/// of the strip whose states were unknowns of the bordered problem.
pub fn full_right_vector(
    sys: &ReducedSystem,
    s: Complex64,
    q: &[Complex64],
    kept: Option<(usize, &[Complex64])>,
) -> Result<Vec<Complex64>, AnalysisError> {
    check_lengths(sys, q, kept)?;
    let mut x = Vec::with_capacity(sys.dimension());
    x.extend_from_slice(q);
    x.extend(q.iter().map(|v| s * v));
    for (k, st) in sys.strips.iter().enumerate() {
        match kept {
            Some((strip, states)) if strip == k => x.extend_from_slice(&states[..st.n_states]),
            _ if st.n_states > 0 => {
                let (bs, _) = st.input(s);
                let rhs = bs * st.project(q);
                let xs = st.resolvent_matrix(s).lu().solve(&rhs).ok_or_else(|| {
                    AnalysisError::numerical("a root coincides with a pole of a strip")
                })?;
                x.extend(xs.iter().take(st.n_states));
            }
            _ => {}
        }
    }
    Ok(x)
}

/// The full left eigenvector ψ (ψᴴA = sψᴴ), from the left null vector `w` of T(s) and, for
/// a bordered root, the kept strip's part `y` (module documentation).
pub fn full_left_vector(
    sys: &ReducedSystem,
    s: Complex64,
    w: &[Complex64],
    kept: Option<(usize, &[Complex64])>,
) -> Result<Vec<Complex64>, AnalysisError> {
    check_lengths(sys, w, kept)?;
    let n = sys.mode_count;
    let sc = s.conj();
    let mut chi3: Vec<Vec3c> = Vec::with_capacity(sys.strips.len());
    for (k, st) in sys.strips.iter().enumerate() {
        let mut y = Vec3c::zeros();
        match kept {
            Some((strip, states)) if strip == k => {
                for m in 0..st.n_states {
                    y[m] = states[m];
                }
            }
            _ if st.n_states > 0 => {
                // E_sᵀw = c·Δr·Cᵀ·Φᵀw; Φᵀw uses the plain (bilinear) product: ψ's parts are
                // conjugated only where ᴴ says so.
                let u = st.project(w);
                let mut rhs = Vec3c::zeros();
                for m in 0..st.n_states {
                    rhs[m] =
                        (0..PORTS).map(|p| st.c[(p, m)] * u[p]).sum::<Complex64>() * st.weight_m;
                }
                let r: Mat3c = st.resolvent_matrix(s).adjoint();
                y = r.lu().solve(&rhs).ok_or_else(|| {
                    AnalysisError::numerical("a root coincides with a pole of a strip")
                })?;
            }
            _ => {}
        }
        chi3.push(y);
    }
    let mut chi1 = vec![zero(); n];
    let mut psi2 = vec![zero(); n];
    for i in 0..n {
        for (j, wj) in w.iter().enumerate().take(n) {
            chi1[i] += (sys.damping_total[(j, i)] + sc * sys.mass_total[(j, i)]) * wj;
            psi2[i] += sys.mass_total[(j, i)] * wj;
        }
    }
    for (st, y) in sys.strips.iter().zip(&chi3) {
        let [_, b1, b2] = &st.b;
        // (B1 + s̄B2)ᵀχ3 and B2ᵀχ3 (port vectors), spread by Φ.
        let mut g1 = [zero(); PORTS];
        let mut g2 = [zero(); PORTS];
        for m in 0..st.n_states {
            for c in 0..PORTS {
                g1[c] += (b1[(m, c)] + sc * b2[(m, c)]) * y[m];
                g2[c] += b2[(m, c)] * y[m];
            }
        }
        for i in 0..n {
            for p in 0..PORTS {
                let phi = st.shape(p)[i];
                chi1[i] -= g1[p] * phi;
                psi2[i] -= g2[p] * phi;
            }
        }
    }
    let mut psi = chi1;
    psi.extend(psi2);
    for (st, y) in sys.strips.iter().zip(&chi3) {
        psi.extend(y.iter().take(st.n_states));
    }
    Ok(psi)
}

/// A·x for a full state vector x, without forming A (module documentation).
pub fn apply_system(sys: &ReducedSystem, x: &[Complex64]) -> Result<Vec<Complex64>, AnalysisError> {
    let n = sys.mode_count;
    if x.len() != sys.dimension() {
        return Err(AnalysisError::numerical(
            "the state vector does not match the system",
        ));
    }
    let (q, v) = (&x[..n], &x[n..2 * n]);
    let mut force = vec![zero(); n];
    for (i, f) in force.iter_mut().enumerate() {
        for j in 0..n {
            *f -= sys.stiffness_total[(i, j)] * q[j] + sys.damping_total[(i, j)] * v[j];
        }
    }
    for st in &sys.strips {
        let xs = &x[2 * n + st.state_offset..2 * n + st.state_offset + st.n_states];
        // E_s x_s = c·Δr·Φ·C·x_s.
        let mut load = [zero(); PORTS];
        for (m, xm) in xs.iter().enumerate() {
            for (p, l) in load.iter_mut().enumerate() {
                *l += st.c[(p, m)] * xm;
            }
        }
        for (i, f) in force.iter_mut().enumerate() {
            *f += (0..PORTS)
                .map(|p| load[p] * st.shape(p)[i])
                .sum::<Complex64>()
                * st.weight_m;
        }
    }
    let acc = solve_mass(sys, &force)?;
    let mut y = Vec::with_capacity(x.len());
    y.extend_from_slice(v);
    y.extend_from_slice(&acc);
    for st in &sys.strips {
        let off = 2 * n + st.state_offset;
        let xs = &x[off..off + st.n_states];
        let u = [st.project(q), st.project(v), st.project(&acc)];
        for m in 0..st.n_states {
            let mut z = zero();
            for (l, xl) in xs.iter().enumerate() {
                z += st.a[(m, l)] * xl;
            }
            for (bk, uk) in st.b.iter().zip(&u) {
                for p in 0..PORTS {
                    z += bk[(m, p)] * uk[p];
                }
            }
            y.push(z);
        }
    }
    Ok(y)
}

/// ‖A‖_F of the first-order system, blockwise (module documentation); O(S·n²). The strips'
/// blocks are stacked, E = [E_1 … E_S] (n × Σn_s) and X_k = [X_k,1; …; X_k,S] (Σn_s × n), so
/// that the work is a few products of whole matrices instead of small ones per strip (this
/// norm scales every residual check of the fast solver, once per point and periodicity
/// factor, and per strip its allocations cost more than its arithmetic).
pub fn system_norm_frobenius(sys: &ReducedSystem) -> Result<f64, AnalysisError> {
    let n = sys.mode_count;
    let lu = sys.mass_total.partial_piv_lu();
    // -M̃⁻¹K̃ and -M̃⁻¹G̃.
    let acc_q = lu.solve(&sys.stiffness_total);
    let acc_qd = lu.solve(&sys.damping_total);
    let states: usize = sys.strips.iter().map(|st| st.n_states).sum();
    let mut e = Mat::<f64>::zeros(n, states);
    let mut x = [
        Mat::<f64>::zeros(states, n),
        Mat::<f64>::zeros(states, n),
        Mat::<f64>::zeros(states, n),
    ];
    let mut offset = 0;
    for st in &sys.strips {
        let shapes = [st.shape(0), st.shape(1), st.shape(2)];
        for m in 0..st.n_states {
            let row = offset + m;
            for i in 0..n {
                e[(i, row)] =
                    (0..PORTS).map(|p| shapes[p][i] * st.c[(p, m)]).sum::<f64>() * st.weight_m;
                // X_k = B_k Φᵀ, k = 0, 1, 2.
                for (k, xk) in x.iter_mut().enumerate() {
                    xk[(row, i)] = (0..PORTS).map(|p| st.b[k][(m, p)] * shapes[p][i]).sum();
                }
            }
        }
        offset += st.n_states;
    }
    // M̃⁻¹E and the Gram matrix (M̃⁻¹E)(M̃⁻¹E)ᵀ.
    let ax = lu.solve(&e);
    let gram = &ax * ax.transpose();
    let sq = |m: &Mat<f64>| m.squared_norm_l2();
    let [x0, x1, x2] = &x;
    let mut total = n as f64 + sq(&acc_q) + sq(&acc_qd) + gram.diagonal().column_vector().sum();
    total += sq(&(x0 - x2 * &acc_q)) + sq(&(x1 - x2 * &acc_qd));
    // ‖X2·M̃⁻¹E + blockdiag(A_s)‖² = tr(X2 Gram X2ᵀ) - Σ‖diag block‖² + Σ‖diag block + A_s‖².
    let x2_gram = x2 * &gram;
    for j in 0..n {
        for r in 0..states {
            total += x2_gram[(r, j)] * x2[(r, j)];
        }
    }
    let mut offset = 0;
    for st in &sys.strips {
        for i in 0..st.n_states {
            for j in 0..st.n_states {
                let d: f64 = (0..n)
                    .map(|l| x2[(offset + i, l)] * ax[(l, offset + j)])
                    .sum();
                total += (d + st.a[(i, j)]).powi(2) - d * d;
            }
        }
        offset += st.n_states;
    }
    if total.is_finite() {
        Ok(total.max(0.0).sqrt())
    } else {
        Err(AnalysisError::numerical(
            "the aeroelastic mass matrix is singular",
        ))
    }
}

/// ‖Ax - sx‖ / (‖A‖_F ‖x‖) of a full state vector; `norm` is [`system_norm_frobenius`].
pub fn full_residual(
    sys: &ReducedSystem,
    s: Complex64,
    x: &[Complex64],
    norm: f64,
) -> Result<f64, AnalysisError> {
    let y = apply_system(sys, x)?;
    let r: f64 = y
        .iter()
        .zip(x)
        .map(|(a, b)| (a - s * b).norm_sqr())
        .sum::<f64>()
        .sqrt();
    let xn = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    Ok(r / (norm * xn))
}

/// Share of |ψ_i*·φ_i| in the first 2n (structural) states, as crate::aeroelastic::eigen.
pub fn structural_participation(
    sys: &ReducedSystem,
    right: &[Complex64],
    left: &[Complex64],
) -> f64 {
    let weights: Vec<f64> = right
        .iter()
        .zip(left)
        .map(|(r, l)| (l.conj() * r).norm())
        .collect();
    let total: f64 = weights.iter().sum();
    if total > 0.0 {
        weights[..2 * sys.mode_count].iter().sum::<f64>() / total
    } else {
        0.0
    }
}
