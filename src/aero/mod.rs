//! Section aerodynamics of the seed paper (§2): steady airfoil data, Wagner's function in
//! Jones's state-space form, apparent mass, Theodorsen's and Loewy's functions, Carpenter-
//! Fridovich dynamic inflow with wake periodicity, and their assembly into the linear
//! state-space block of one blade strip ([`strip::StripModel`]).
//!
//! Sign convention (docs/MODEL.md §1, Theodorsen's): plunge h positive down, pitch α positive
//! nose-up, lift positive up, moment about the elastic axis positive nose-up; the elastic axis
//! lies a_h·b aft of mid-chord.

pub mod airfoil;
pub mod harmonic;
pub mod inflow;
pub mod loewy;
pub mod model;
pub mod steady;
pub mod strip;
pub mod theodorsen;
pub mod transient;
pub mod wagner;

pub use airfoil::{Airfoil, PolarPoint};
pub use model::AeroModel;
pub use strip::{
    Circulation, LoadComponents, StripInflow, StripModel, StripSection, StripStateSpace,
};
