//! The linear aeroelastic system of the paper's §3.3: modal structure plus per-strip
//! aerodynamic states, its eigen-analysis, mode tracking across a sweep, and flutter onset.
//!
//! Layout: [`trim`] sets up each sweep point (structure at that rotor speed, trimmed strips),
//! [`system`] assembles ẋ = A·x, [`eigen`] solves it with faer, [`tracking`] identifies and
//! follows the structural modes, [`sweep`] runs the sweep and refines onsets, [`pk`] is the
//! frequency-domain cross-check and [`assignment`] the one-to-one matcher. Every root is
//! classified by [`classification`] (flutter, divergence, aerodynamic), each onset's
//! eigenvector is described by the aerodynamic work of its modal pairs in [`work`], and
//! [`convergence`] finds an onset again with more strips or modes.
//!
//! Scope, as in the paper's strip model: the strips see heave and pitch of the elastic axis;
//! in-plane (lag) motion has no aerodynamic forces (no δU, no drag), so lag modes get only
//! structural and lag-damper damping. Each blade is analysed with its own inflow states, which
//! is the collective (all blades in phase) mode of an N_b-bladed rotor in axial flight; cyclic
//! and reactionless modes, which do not change the thrust, are not separated. The
//! linearisation is about the undeformed blade under its steady aerodynamic trim.

pub mod assignment;
pub mod blade_phase;
pub mod classification;
pub mod convergence;
pub mod eigen;
pub mod periodicity;
pub mod pk;
pub mod reduced;
pub mod sensitivity;
pub mod setup;
pub mod sweep;
pub mod system;
pub mod tracking;
pub mod trim;
pub mod work;
