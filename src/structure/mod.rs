//! Blade structural dynamics: every blade definition ends as a [`ModalModel`].
//!
//! Three kinds of definition ([`BladeDefinition`], tagged by `"type"`):
//! `"distributed"` (sectional properties → rotating finite-element beam, [`beam`]),
//! `"modal"` (the user's modes, [`modal_input`]) and `"typical_section"` (2-DOF heave-pitch
//! airfoil, [`typical_section`]). A wing is a distributed blade with a hingeless root at Ω = 0.
//!
//! # The rotating beam
//!
//! **Frames.** The hub frame H rotates with the rotor at Ω about its z axis (up, the thrust
//! direction); x points radially out along the undeformed blade, y in the direction of
//! rotation (toward the leading edge). The blade frame B is H turned about −y by the precone
//! β_p (the blade axis tilted up): all blade quantities, degrees of freedom and reported shapes
//! are in B, where the rotation axis is ω̂ = (sin β_p, 0, cos β_p). The rotation axis passes
//! through the origin, so radii (and the hub offset) are distances from it.
//!
//! **Reference line.** The elastic axis through the stations' (r, sweep, droop) points, sweep
//! positive toward the leading edge (+y), droop positive up (+z); piecewise straight between
//! equally spaced nodes. Each element has its own frame e₁ (tangent), e₂ (chord toward the
//! leading edge, turned nose-up by twist + collective about the radial axis and made normal to
//! e₁), e₃ = e₁ × e₂. On a swept or drooped line these frames differ from B, and the rotation
//! Λ between them couples bending and torsion: a flapwise bending moment of an outboard swept
//! segment is a torque on the straight segment inboard of it, and the bending rotation of a
//! swept segment has a component about the radial axis (aerodynamic pitch).
//!
//! **Degrees of freedom.** Per node, in B: translations (u_x, u_y, u_z) of the elastic axis
//! and rotations (θ_x, θ_y, θ_z), right-handed: θ_x positive nose-up (leading edge up),
//! θ_y = −∂u_z/∂x on a straight blade (positive θ_y moves the tip down), θ_z = ∂u_y/∂x
//! (positive θ_z leads). The axis is inextensible: u_x follows from the others
//! (`beam/constraints.rs`).
//!
//! **Equations.** With q the independent DOFs, M q̈ + (G + D) q̇ + K q = Tᵀ f, where
//! - elastic: ½∫(EI_flap w″² + EI_lag v″² + GJ φ′²) in element coordinates (Hermite cubics for
//!   the bending displacements v, w, linear for the twist φ) (`beam/element.rs`);
//! - inertia of each section, exact for its mass m, CG offset e (along the chord, positive
//!   toward the leading edge) and second moments (I_η chordwise, I_ζ through the thickness,
//!   I_η + I_ζ = `torsional_inertia_kg_m` about the EA): kinetic energy ½∫ m ḋ_p² summed over
//!   the section's mass points d_p = d + θ × ρ — rotary inertia and static unbalance m e
//!   included (`beam/section_inertia.rs`);
//! - Coriolis: G = ∫ Σ 2 m Ω B_pᵀ [ω̂]× B_p, skew-symmetric, projected into the modal damping;
//! - centrifugal, from the potential −½ Ω² ∫ m |P r|² (P = I − ω̂ω̂ᵀ): the tension
//!   N(s) = e₁·∫_s^tip Ω² P(m r₀ + m e ĉ) ds acting on the axis' foreshortening,
//!   ½∫ N (v′² + w′²) (centrifugal stiffening, hub offset included since r₀ is measured from
//!   the axis); −Ω² m |P d_p|² (in-plane softening: −Ω² m for lag); the second-order motion of
//!   the offset section masses (propeller moment Ω²(I_η − I_ζ) cos 2θ in torsion, and the
//!   torque of the tension at an offset CG on a sloped beam, m Ω² x e w′ φ);
//! - root: articulated — flap hinge θ_y, lag hinge θ_z, pitch bearing θ_x at the first station
//!   joined to hinges at offsets e_f, e_l by rigid massless links (the tension F acting on a
//!   link ℓ adds F·ℓ − F_k ℓ_k to its hinge stiffness), hinge springs, pitch-link stiffness on
//!   θ_x, the lag damper on θ̇_z; hingeless — the first station clamped, or spring-restrained
//!   in the rotations that have a root spring;
//! - structural damping: 2 ζ_s ω_i on the modal diagonal.
//!
//! **Linearisation.** About the undeformed (preconed) blade: steady deflections and the steady
//! bending moments they carry are not included (the tension is), nor the torsional "trapeze"
//! stiffening of tension (which needs area moments that the input does not carry); the
//! tension centre and the shear centre are the elastic axis.
//!
//! **Rotor speed.** K(Ω) = K0 + Ω²K1 and G(Ω) = ΩG1 exactly (tension, section centrifugal
//! terms and link tension ∝ Ω², Coriolis ∝ Ω; M, D and the reduction independent of Ω), so
//! the beam is assembled once per blade and collective ([`beam::rotating::RotatingBeam`]) and a
//! rotor speed costs one sum and one self-adjoint eigen-solve.
//!
//! **Modes.** K φ = ω² M φ without Coriolis and damping (faer, Cholesky reduction to a
//! self-adjoint problem, M factored once per blade), mass-normalised, named F/L/T by the kinetic-energy split of
//! out-of-plane translation, in-plane translation and twist ([`naming`]), signed so that the
//! dominant component is positive at the tip. Reported shapes per node: flap = u_z, lag = u_y,
//! pitch = θ_x (the rotation about the radial axis, which includes the bending rotation of a
//! swept segment).

pub mod beam;
pub mod blade;
pub mod distributed;
pub mod modal_input;
pub mod modal_model;
pub mod naming;
pub mod section;
pub mod solve;
pub mod tridiagonal;
pub mod typical_section;

pub use blade::{BladeDefinition, PreparedStructure, StructuralConditions};
pub use distributed::{
    ArticulatedRoot, BladeRoot, DistributedBlade, DistributedStation, HingelessRoot,
};
pub use modal_input::{FrequencyPoint, InputMode, ModalBlade, ModalStation};
pub use modal_model::{ModalModel, ModeContent, ModeFamily, ModeInfo, StationMotion};
pub use section::{AerodynamicSpan, SectionGeometry};
pub use typical_section::TypicalSection;

use faer::MatRef;
use nalgebra::DMatrix;

/// The boundary between the structure's matrices (faer) and the [`ModalModel`] contract, whose
/// small modal matrices the aeroelastic assembly reads as nalgebra's.
pub(crate) fn to_nalgebra(a: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// The other direction of [`to_nalgebra`].
#[cfg(test)]
pub(crate) fn to_faer(a: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}
