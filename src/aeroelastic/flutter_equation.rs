//! The flutter equation itself, T(iω_F; x_F)·q = 0, solved for the neutral point (x_F, ω_F, q)
//! of a frequency-domain model (docs/MODEL.md §3.6b): x is the sweep parameter (the rotor
//! speed Ω), ω the real frequency of harmonic motion, T the reduced problem of
//! crate::aeroelastic::reduced with the aerodynamics evaluated at ω.
//!
//! A per-mode frequency iteration (p-k: s with T(s; ω = Im s)·q = 0) gives the damping of a
//! model whose aerodynamics exists for harmonic motion only; at its zero it is a solution of
//! the flutter equation. But near a wake resonance the iteration can have no fixed point at
//! all (the damping curve jumps, crate::aeroelastic::sweep::damping_jump), and where it lands
//! then depends on the path. The neutral point does not: it is found here from the crossing's
//! bracket by Newton's method in the two real unknowns (x, ω) on the bordered scalar
//!
//! ```text
//!     [ T(iω; x)   b ] [ q ]   [ 0 ]
//!     [ cᴴ         0 ] [ γ ] = [ 1 ],     γ(x, ω) = 0  ⇔  T(iω; x) singular,
//! ```
//!
//! (Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, §3.4;
//! the bordered matrix is non-singular where T has a simple null vector not orthogonal to c
//! and b outside T's range), with b and c the left and right singular vectors of the smallest
//! singular value of T at the start. Re γ = Im γ = 0 are two real equations; the Jacobian in
//! (x/x₀, ω/ω₀) is taken by forward differences (relative step [`DIFFERENCE_STEP`]: T at a
//! new x needs the whole point set up again, the structure and the trim, so each difference
//! costs one setup), each step limited to [`MAX_STEP`] of x₀ and ω₀. The solution is accepted
//! where the steps have converged to [`STEP_TOLERANCE`] and the relative residual
//! ‖T q‖/(‖T‖_F ‖q‖) is below [`RESIDUAL_TOLERANCE`]; both are reported.
//!
//! The same method is the frequency-domain determinant of the independent reference
//! tests/reference/loewy_section_flutter.py (Newton on Re det = Im det = 0 in (Ω, ω)); here the
//! bordered γ stands for det T, which at n modes has a scale of ‖T‖ⁿ.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use num_complex::Complex64;
use serde::Serialize;

use crate::error::AnalysisError;

/// Relative forward-difference step of the Jacobian in (x, ω).
pub const DIFFERENCE_STEP: f64 = 1e-7;
/// Largest Newton step, relative to the start's x₀ and ω₀.
pub const MAX_STEP: f64 = 0.05;
/// Converged when both relative steps are below this.
pub const STEP_TOLERANCE: f64 = 1e-10;
/// Largest accepted ‖T q‖/(‖T‖_F ‖q‖) at the solution.
pub const RESIDUAL_TOLERANCE: f64 = 1e-8;
/// Newton iterations before the search gives up.
pub const MAX_ITERATIONS: usize = 30;

/// A neutral point of the flutter equation.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct NeutralPoint {
    /// The sweep parameter x_F (rotor speed [rad/s] or airspeed [m/s]).
    pub value: f64,
    /// ω_F [rad/s].
    pub frequency_rad_s: f64,
    /// ‖T(iω_F; x_F)·q‖ / (‖T‖_F·‖q‖).
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The null vector q in the model's modal coordinates, its largest component 1.
    #[serde(skip)]
    pub modal: Vec<Complex64>,
}

/// Why no neutral point was accepted.
#[derive(Debug, Clone, PartialEq)]
pub enum NoNeutralPoint {
    /// Newton did not converge within [`MAX_ITERATIONS`]; where it stopped (x, ω).
    NotConverged { value: f64, frequency_rad_s: f64 },
    /// It converged outside the window the caller allows, or to a non-positive frequency.
    OutsideWindow { value: f64, frequency_rad_s: f64 },
    /// The bordered system became singular (a multiple null vector or a bad bordering).
    Singular,
}

impl NoNeutralPoint {
    pub fn describe(&self) -> String {
        match self {
            Self::NotConverged {
                value,
                frequency_rad_s,
            } => format!(
                "Newton's method on the flutter equation did not converge (stopped at {value:.6}, \
                 {frequency_rad_s:.4} rad/s)"
            ),
            Self::OutsideWindow {
                value,
                frequency_rad_s,
            } => format!(
                "the flutter equation's nearest neutral point ({value:.6}, {frequency_rad_s:.4} \
                 rad/s) lies outside the crossing's bracket"
            ),
            Self::Singular => "the flutter equation's bordered system is singular there".into(),
        }
    }
}

/// The bordered scalar γ and the null vector q of T (module documentation).
fn bordered(
    t: &DMatrix<Complex64>,
    b: &DVector<Complex64>,
    c: &DVector<Complex64>,
) -> Option<(Complex64, DVector<Complex64>)> {
    let n = t.nrows();
    let mut m = DMatrix::<Complex64>::zeros(n + 1, n + 1);
    m.view_mut((0, 0), (n, n)).copy_from(t);
    for i in 0..n {
        m[(i, n)] = b[i];
        m[(n, i)] = c[i].conj();
    }
    let mut rhs = DVector::<Complex64>::zeros(n + 1);
    rhs[n] = Complex64::new(1.0, 0.0);
    let x = m.lu().solve(&rhs)?;
    x.iter()
        .all(|v| v.is_finite())
        .then(|| (x[n], x.rows(0, n).into_owned()))
}

/// The bordering vectors b, c of T: its left and right singular vectors of the smallest
/// singular value (module documentation).
#[derive(Debug, Clone)]
pub struct Bordering {
    b: DVector<Complex64>,
    c: DVector<Complex64>,
}

impl Bordering {
    /// The bordering of `t`; `None` where its SVD fails.
    pub fn of(t: &DMatrix<Complex64>) -> Option<Self> {
        let svd = t.clone().svd(true, true);
        let (u, v_t) = (svd.u?, svd.v_t?);
        let smallest = svd.singular_values.imin();
        Some(Self {
            b: u.column(smallest).into_owned(),
            c: v_t.row(smallest).adjoint().into_owned(),
        })
    }

    /// The bordered scalar γ of `t` under this bordering.
    pub fn gamma(&self, t: &DMatrix<Complex64>) -> Option<Complex64> {
        bordered(t, &self.b, &self.c).map(|(g, _)| g)
    }
}

/// The derivative of a neutral point (x_F, ω_F) with respect to a parameter p, by the
/// implicit-function theorem on γ(x, ω; p) = 0: the 2 × 2 real system
/// [∂γ/∂x ∂γ/∂ω]·[dx/dp; dω/dp] = −∂γ/∂p (real and imaginary parts). `None` where the
/// Jacobian is singular.
pub fn neutral_derivative(
    d_gamma_dx: Complex64,
    d_gamma_dw: Complex64,
    d_gamma_dp: Complex64,
) -> Option<(f64, f64)> {
    Matrix2::new(d_gamma_dx.re, d_gamma_dw.re, d_gamma_dx.im, d_gamma_dw.im)
        .lu()
        .solve(&Vector2::new(-d_gamma_dp.re, -d_gamma_dp.im))
        .filter(|d| d.iter().all(|v| v.is_finite()))
        .map(|d| (d[0], d[1]))
}

/// ‖T q‖/(‖T‖_F ‖q‖).
pub fn relative_residual(t: &DMatrix<Complex64>, q: &DVector<Complex64>) -> f64 {
    (t * q).norm() / (t.norm() * q.norm()).max(f64::MIN_POSITIVE)
}

/// Solves T(iω; x)·q = 0 for (x, ω, q) from `start` = (x₀, ω₀) by Newton's method on the
/// bordered scalar (module documentation). `t_at(x, ω)` is T(iω; x), n × n, in a modal basis
/// continuous in x. A solution is accepted where x lies in `window` and ω > 0; anything else
/// is an answer ([`NoNeutralPoint`]), and only a failure to evaluate T is an error.
pub fn solve_neutral(
    mut t_at: impl FnMut(f64, f64) -> Result<DMatrix<Complex64>, AnalysisError>,
    start: (f64, f64),
    window: (f64, f64),
) -> Result<Result<NeutralPoint, NoNeutralPoint>, AnalysisError> {
    let (x0, w0) = start;
    if !(x0.is_finite() && w0.is_finite() && x0 != 0.0 && w0 > 0.0) {
        return Err(AnalysisError::numerical(format!(
            "the flutter equation needs a finite start with ω > 0 (got {x0}, {w0})"
        )));
    }
    let t0 = t_at(x0, w0)?;
    let Some(Bordering { b, c }) = Bordering::of(&t0) else {
        return Ok(Err(NoNeutralPoint::Singular));
    };

    let (mut ux, mut uw) = (1.0, 1.0);
    let mut t = t0;
    for iteration in 1..=MAX_ITERATIONS {
        let Some((gamma, q)) = bordered(&t, &b, &c) else {
            return Ok(Err(NoNeutralPoint::Singular));
        };
        let g = |t: &DMatrix<Complex64>| bordered(t, &b, &c).map(|(g, _)| g);
        let h = DIFFERENCE_STEP;
        let (Some(gx), Some(gw)) = (
            g(&t_at((ux + h) * x0, uw * w0)?),
            g(&t_at(ux * x0, (uw + h) * w0)?),
        ) else {
            return Ok(Err(NoNeutralPoint::Singular));
        };
        let (dx, dw) = ((gx - gamma) / h, (gw - gamma) / h);
        let jacobian = Matrix2::new(dx.re, dw.re, dx.im, dw.im);
        let Some(step) = jacobian
            .lu()
            .solve(&Vector2::new(-gamma.re, -gamma.im))
            .filter(|s| s.iter().all(|v| v.is_finite()))
        else {
            return Ok(Err(NoNeutralPoint::Singular));
        };
        let scale = (step.amax() / MAX_STEP).max(1.0);
        let step = step / scale;
        ux += step[0];
        uw += step[1];
        t = t_at(ux * x0, uw * w0)?;
        if step.amax() < STEP_TOLERANCE && scale == 1.0 {
            let Some((_, q_new)) = bordered(&t, &b, &c) else {
                return Ok(Err(NoNeutralPoint::Singular));
            };
            let q = if q_new.iter().all(|v| v.is_finite()) {
                q_new
            } else {
                q
            };
            let (value, frequency_rad_s) = (ux * x0, uw * w0);
            let residual = relative_residual(&t, &q);
            let (lo, hi) = window;
            if !(frequency_rad_s > 0.0 && value >= lo && value <= hi)
                || residual > RESIDUAL_TOLERANCE
            {
                return Ok(Err(NoNeutralPoint::OutsideWindow {
                    value,
                    frequency_rad_s,
                }));
            }
            let largest = q.iter().map(|v| v.norm()).fold(0.0, f64::max);
            let pivot = q
                .iter()
                .find(|v| v.norm() == largest)
                .copied()
                .unwrap_or(Complex64::new(1.0, 0.0));
            return Ok(Ok(NeutralPoint {
                value,
                frequency_rad_s,
                residual,
                iterations: iteration,
                modal: q.iter().map(|v| v / pivot).collect(),
            }));
        }
    }
    Ok(Err(NoNeutralPoint::NotConverged {
        value: ux * x0,
        frequency_rad_s: uw * w0,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 "flutter equation" with a known neutral point: T(iω; x) =
    /// diag(x − 2, 1) + (iω − 3i)·[[1, 1], [0, 1]], singular exactly at x = 2, ω = 3.
    fn known(x: f64, w: f64) -> Result<DMatrix<Complex64>, AnalysisError> {
        let d = Complex64::new(0.0, w - 3.0);
        Ok(DMatrix::from_row_slice(
            2,
            2,
            &[
                Complex64::new(x - 2.0, 0.0) + d,
                d,
                Complex64::new(0.0, 0.0),
                Complex64::new(1.0, 0.0) + d,
            ],
        ))
    }

    #[test]
    fn newton_on_the_bordered_scalar_finds_the_known_neutral_point() {
        let found = solve_neutral(known, (2.3, 2.7), (1.0, 3.0))
            .expect("evaluates")
            .expect("converges");
        assert!((found.value - 2.0).abs() < 1e-9, "{found:?}");
        assert!((found.frequency_rad_s - 3.0).abs() < 1e-9, "{found:?}");
        assert!(found.residual < 1e-10, "{found:?}");
    }

    /// T(iω; x, p) = diag(x − 2p, 1) + (iω − 3i)·[[1, 1], [0, 1]] is singular at x = 2p,
    /// ω = 3: dx/dp = 2, dω/dp = 0.
    #[test]
    fn the_neutral_points_derivative_is_the_implicit_functions() {
        let t = |x: f64, w: f64, p: f64| known(x - 2.0 * (p - 1.0), w).expect("evaluates");
        let bordering = Bordering::of(&t(2.0, 3.0, 1.0)).expect("svd");
        let g = |x, w, p| bordering.gamma(&t(x, w, p)).expect("bordered");
        let h = 1e-6;
        let g0 = g(2.0, 3.0, 1.0);
        let (dx, dw) = neutral_derivative(
            (g(2.0 + h, 3.0, 1.0) - g0) / h,
            (g(2.0, 3.0 + h, 1.0) - g0) / h,
            (g(2.0, 3.0, 1.0 + h) - g(2.0, 3.0, 1.0 - h)) / (2.0 * h),
        )
        .expect("regular");
        assert!((dx - 2.0).abs() < 1e-6 && dw.abs() < 1e-6, "{dx} {dw}");
    }

    #[test]
    fn a_neutral_point_outside_the_window_is_an_answer_not_a_solution() {
        let found = solve_neutral(known, (2.3, 2.7), (2.1, 3.0)).expect("evaluates");
        assert!(
            matches!(found, Err(NoNeutralPoint::OutsideWindow { .. })),
            "{found:?}"
        );
    }
}
