//! Each point's structural modes under the wake's periodicity: one dispatch over the solver ×
//! the wake model ([`track_modes`]).
//!
//! | | dense (the reference) | fast |
//! |---|---|---|
//! | P = 1, or no periodicity | [`dense`]: one solve | the same |
//! | Wagner++ on the collective: A(P) = A0 + P·ΔA | [`dense`]: A(P) re-solved per mode and iteration | [`fast`]: Newton on T(s; P) |
//! | Wagner++ off the collective: the returning wake | [`returning_wake`]: A(ω) re-solved | [`returning_wake`]: Newton on T(s; ω) |
//!
//! The fast paths share [`newton`]'s checks and fall back to the dense iteration per mode,
//! counted in [`SolveCounts::fallbacks`]. A Wagner++ root that no mode is joined to is judged
//! at its own periodicity factor by [`own`]. Without a periodicity factor, the fast solver
//! under `aerodynamic_roots: "onsets"` skips the dense solve where [`continuation`] follows
//! the modes and certifies the other roots.

pub mod continuation;
pub mod dense;
pub mod fast;
pub mod newton;
pub mod own;
pub mod returning_wake;

use nalgebra::DMatrix;

pub use self::fast::{AffineSystem, RESIDUAL_TOLERANCE, rayleigh_quotient_iteration};
pub use self::newton::JUMP_BOUND;
use self::returning_wake::has_returning_wake;
use crate::aero::AeroModel;
use crate::aeroelastic::classification::Root;
use crate::aeroelastic::problem::setup::PointSetup;
pub use crate::aeroelastic::problem::solution::SolveCounts;
use crate::aeroelastic::problem::solve::Solver;
use crate::aeroelastic::tracking::{TrackContext, TrackedMode};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Tracks `previous` into the point of `ctx` under `solver` (module documentation): the
/// modes, every root of the system (for Wagner++ the system at P = 1, the real roots' own)
/// marked whether a mode is joined to it, and what it cost.
pub fn track_modes(
    ctx: &TrackContext,
    previous: &[TrackedMode],
    solver: Solver,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let wake = has_returning_wake(ctx.setup, ctx.model);
    match (solver, wake) {
        (Solver::Dense, false) => dense::track_modes(ctx, previous),
        (Solver::Dense, true) => returning_wake::track_modes_dense(ctx, previous),
        (Solver::Fast, false) => fast::track_modes(ctx, previous),
        (Solver::Fast, true) => returning_wake::track_modes_fast(ctx, previous),
    }
}

/// [`track_modes`] under [`Solver::Dense`], with the arguments of a [`TrackContext`]
/// (tests/physics/fast_periodicity.rs compares the two solvers so).
pub fn track(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    previous: &[TrackedMode],
    tolerance: f64,
    max_iterations: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let ctx = TrackContext::new(setup, basis, model, tolerance, max_iterations, control);
    track_modes(&ctx, previous, Solver::Dense)
}

/// [`track_modes`] under [`Solver::Fast`], with the arguments of a [`TrackContext`].
pub fn track_fast(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    previous: &[TrackedMode],
    tolerance: f64,
    max_iterations: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let ctx = TrackContext::new(setup, basis, model, tolerance, max_iterations, control);
    track_modes(&ctx, previous, Solver::Fast)
}
