//! The reduced nonlinear eigenproblem of the aeroelastic system (the fast solver's kernel):
//! the roots of ẋ = A·x (crate::aeroelastic::system) without a dense eigen-solve.
//!
//! The aerodynamic states are block-diagonal, at most 3 per strip, and enter the structure
//! only through each strip's flap force, moment and in-plane force. Eliminating them at a given s leaves the n × n
//! matrix function
//!
//! ```text
//!     T(s) = s²M + sG + K - Σ_s c·Δr_s·Φ_s [D_s(s) + C_s (sI - A_s)⁻¹ B_s(s)] Φ_sᵀ
//! ```
//!
//! whose singular points are exactly the eigenvalues of A away from the strip poles
//! ([`operator`]). The structural roots are found by Newton on T(s)v = 0 from a start
//! ([`newton`]), the aerodynamic roots by Newton on each strip's bordered operator from the
//! strip's poles ([`aerodynamic`]); the full right and left eigenvectors, the participation
//! factors and the full-system residual come from the reduced vectors ([`vectors`]). Work per
//! evaluation is O(S·n²): linear in the strip count S.
//!
//! Scope: the whole strip model of crate::aero::strip, lag aerodynamics (docs/MODEL.md §2.4a)
//! (`LoadComponents::lag`: the in-plane force rows and the lead-velocity columns) included:
//! each strip acts through three ports (flap, pitch, lag; [`operator`]), read from the strip's
//! state space as it stands, so T(s) is exact for the default system.
//!
//! What is guaranteed: every returned root passed a residual check on the full system; a
//! point's [`aerodynamic::RootSet`] says [`aerodynamic::Coverage::Complete`] only when its roots,
//! with conjugates, are distinct and number the dimension of A, which proves no eigenvalue is
//! missing. Otherwise it says why not, and the caller solves that point densely. Cheaper, and
//! linear in the strip count: [`count::unknown_roots_right_of`] counts, by the argument
//! principle on tr((sI - A)⁻¹) along Re s = σ, the eigenvalues right of the line that the known
//! (e.g. structural) roots leave; 0 at the neutral bound proves that no unstable root is
//! missing, without finding the aerodynamic roots. It answers `None` when it cannot tell.
//!
//! Cost (benches/reduced_kernel.rs): the structural roots are O(S·n²) per Newton step; the
//! aerodynamic roots of [`aerodynamic::all_roots`] are 3S roots at O(S·n²) per step, O(S²·n²)
//! in all, and measured slower than one dense solve; the count is 2·16 + 1 evaluations (up to 2·32 + 1 when refined) of
//! O(S·n²).
//!
//! Sign conventions are those of crate::aeroelastic::system: q modal, h = -flap (plunge
//! positive down), α = pitch (nose up), s the Laplace variable (Re s > 0 grows).

pub mod aerodynamic;
pub mod count;
pub mod newton;
pub mod operator;
pub mod vectors;

pub use aerodynamic::{
    Coverage, Incomplete, RootSet, SEPARATION, StripPole, all_roots, strip_poles,
};
pub use count::{PANELS, Wedge, resolvent_trace, unknown_roots_in, unknown_roots_right_of};
pub use newton::{
    FailureReason, NewtonFailure, NewtonOptions, ReducedRoot, Start, newton_root, newton_value,
};
pub use operator::{ReducedStrip, ReducedSystem};
pub use vectors::{
    apply_system, full_left_vector, full_residual, full_right_vector, structural_participation,
    system_norm_frobenius,
};
