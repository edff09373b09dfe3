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
//! [`blade_phase`] separates a rotor's motions by inter-blade phase index and
//! [`wake_iteration`] iterates the returning wake of the preceding blades per mode off the
//! collective; [`periodicity`] and [`reduced`] are the fast solver's Newton iterations on the
//! reduced problem T(s) (issue 11), [`sensitivity`] the eigenvalue derivatives (issue 14).
//!
//! Scope: the strips see heave, pitch and (with `loads.lag`) the lag velocity of the elastic
//! axis; the linearisation is about the undeformed blade under its steady aerodynamic trim.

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
pub mod solution_cache;
pub mod sweep;
pub mod system;
pub mod tracking;
pub mod trim;
pub mod wake_iteration;
pub mod work;
