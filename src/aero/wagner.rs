//! Wagner's indicial lift function in R.T. Jones's two-state approximation (paper Eqs. 1-2).
//!
//! Eq. 2: Φ(τ) = 1 - A1·e^(-b1·τ) - A2·e^(-b2·τ), τ = U·t/b, with A1 = 0.165, b1 = 0.0455,
//! A2 = 0.335, b2 = 0.300.
//!
//! As a state space (the paper's "2 airfoil states (ABCD)", docs/MODEL.md §2), with ν = U/b and the
//! 3/4-chord downwash w as input and the effective downwash w_eff as output:
//!
//! ```text
//!     ẋ1 = -b1·ν·x1 + w
//!     ẋ2 = -b2·ν·x2 + w
//!     w_eff = (1 - A1 - A2)·w + A1·b1·ν·x1 + A2·b2·ν·x2
//! ```
//!
//! A unit step in w from rest gives x_j = (1 - e^(-b_j·τ))/(b_j·ν) and so w_eff = Φ(τ): the state
//! space reproduces Eq. 2 exactly, and Duhamel's integral of Eq. 1, L1 = 2πρUb·∫Φ(τ-σ)·dw(σ),
//! is the output L1 = 2πρUb·w_eff. Its transfer function at reduced frequency k = ωb/U is the
//! Jones approximation of Theodorsen's C(k):
//!
//! ```text
//!     C_J(k) = 1 - A1·ik/(ik + b1) - A2·ik/(ik + b2)
//! ```

use num_complex::Complex64;

/// Jones's coefficients of Eq. 2.
pub const A1: f64 = 0.165;
pub const B1: f64 = 0.0455;
pub const A2: f64 = 0.335;
pub const B2: f64 = 0.300;

/// Wagner's function Φ(τ) in Jones's approximation (Eq. 2), τ in semichords travelled.
pub fn wagner_function(tau: f64) -> f64 {
    1.0 - A1 * (-B1 * tau).exp() - A2 * (-B2 * tau).exp()
}

/// The Jones approximation of Theodorsen's function at reduced frequency k = ωb/U.
pub fn jones_lift_deficiency(k: f64) -> Complex64 {
    let ik = Complex64::new(0.0, k);
    1.0 - A1 * ik / (ik + B1) - A2 * ik / (ik + B2)
}

/// Time derivatives of the two Jones states for downwash `w` [m/s], with ν = U/b [1/s].
pub fn state_derivative(x: [f64; 2], w: f64, nu_per_s: f64) -> [f64; 2] {
    [-B1 * nu_per_s * x[0] + w, -B2 * nu_per_s * x[1] + w]
}

/// Effective (lagged) downwash of Eq. 1 from the states and the present downwash.
pub fn effective_downwash(x: [f64; 2], w: f64, nu_per_s: f64) -> f64 {
    (1.0 - A1 - A2) * w + A1 * B1 * nu_per_s * x[0] + A2 * B2 * nu_per_s * x[1]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jones (1938, NACA Report 681) via the paper's Eq. 2: the state space driven by a unit step
    /// of downwash reproduces Φ(τ), integrated with RK4.
    #[test]
    fn jones_state_space_step_response_equals_paper_eq2() {
        let (u, b) = (50.0, 0.25);
        let nu = u / b;
        let dt = 0.002 * b / u;
        let mut x = [0.0; 2];
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        while t < 60.0 * b / u {
            let f = |x: [f64; 2]| state_derivative(x, 1.0, nu);
            let k1 = f(x);
            let k2 = f([x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]]);
            let k3 = f([x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]]);
            let k4 = f([x[0] + dt * k3[0], x[1] + dt * k3[1]]);
            for i in 0..2 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += dt;
            let tau = u * t / b;
            worst = worst.max((effective_downwash(x, 1.0, nu) - wagner_function(tau)).abs());
        }
        assert!(worst < 1e-10, "state space departs from Eq. 2 by {worst}");
    }

    /// Eq. 2's end points: Φ(0) = 1 - A1 - A2 = 1/2 (the exact Wagner value at τ = 0) and Φ → 1.
    #[test]
    fn wagner_function_starts_at_one_half_and_tends_to_one() {
        assert!((wagner_function(0.0) - 0.5).abs() < 1e-15);
        assert!((wagner_function(1e4) - 1.0).abs() < 1e-12);
        assert!((jones_lift_deficiency(0.0) - Complex64::new(1.0, 0.0)).norm() < 1e-15);
        assert!((jones_lift_deficiency(1e6) - Complex64::new(0.5, 0.0)).norm() < 1e-5);
    }
}
