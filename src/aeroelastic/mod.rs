//! The linear aeroelastic system of the paper's §3.3: modal structure plus per-strip
//! aerodynamic states, its eigen-analysis, mode tracking across a sweep, and flutter onset.
//!
//! Layout, from the bottom up (each module imports only those above it in this list):
//!
//! - [`assignment`] the one-to-one matcher, [`classification`] the verdict on every root
//!   (flutter, divergence, aerodynamic), [`eigen`] the dense eigen-solve with faer,
//!   [`system`] the assembly of ẋ = A·x, [`pk`] the frequency-domain cross-check, [`work`] the
//!   aerodynamic work of an eigenvector's modal pairs, [`reduced`] the reduced problem T(s)
//!   and its Newton iteration, [`flutter_equation`] the neutral point T(iω; x)·q = 0 of a
//!   frequency-domain model;
//! - [`problem`]: the blade problem and each sweep point's setup (structure at that rotor
//!   speed, trimmed strips), the dense solve of a point's system and the cache that shares
//!   the solutions of identical systems;
//! - [`tracking`] identifies and follows the structural modes from one solution to the next;
//! - [`periodicity`]: each point's modes under the wake's periodicity, one dispatch over the
//!   solver (dense, fast) and the wake model (the inflow's factor P of Wagner++ on the
//!   collective, Loewy's returning wake at every index), and a root's own periodicity;
//! - [`sweep`] runs the sweep, finds and refines its crossings, describes them, finds an
//!   onset again in another discretisation ([`sweep::relocate`]) and holds the inter-blade
//!   phase policy ([`sweep::phases`]);
//! - [`sensitivity`] the eigenvalue derivatives with respect to design variables.
//!
//! The modules' former paths stay as re-exports: [`setup`], [`trim`] and [`solution_cache`]
//! (in [`problem`]), [`convergence`] (now [`sweep::relocate`]), [`wake_iteration`] (now
//! [`periodicity::returning_wake`]) and [`blade_phase`] (the policy in [`sweep::phases`], the
//! returning wake's physics in [`periodicity::returning_wake`]).
//!
//! Scope: the strips see heave, pitch and (with `loads.lag`) the lag velocity of the elastic
//! axis; the linearisation is about the undeformed blade under its steady aerodynamic trim.

pub mod assignment;
pub mod classification;
pub mod eigen;
pub mod flutter_equation;
pub mod periodicity;
pub mod pk;
pub mod problem;
pub mod reduced;
pub mod sensitivity;
pub mod sweep;
pub mod system;
pub mod tracking;
pub mod work;

pub use self::periodicity::returning_wake as wake_iteration;
pub use self::problem::{setup, solution_cache, trim};
pub use self::sweep::relocate as convergence;

/// Inter-blade phase indices: their names and the models solved at each
/// ([`sweep::phases`]), and the returning wake an index n ≠ 0 sees
/// ([`periodicity::returning_wake`]).
pub mod blade_phase {
    pub use super::periodicity::returning_wake::{
        has_returning_wake, loewy_frequency_ratio, returning_wake,
    };
    pub use super::sweep::phases::*;
}
