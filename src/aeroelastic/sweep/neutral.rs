//! The onset of a tracked mode under Loewy's exact wake as a solution of the flutter equation
//! T(iω_F; Ω_F)·q = 0 (crate::aeroelastic::flutter_equation; docs/MODEL.md §3.6b), found from
//! the crossing that the per-mode frequency iteration and its refinement located.
//!
//! The refined crossing (x_c, Im s_c) starts Newton's method; T at each (x, ω) is the reduced
//! problem of the point at x, its modal basis aligned to the start's (permutation and signs,
//! crate::aeroelastic::sensitivity::align_within), with every strip's lift corrected to Loewy's C' at
//! ω. A neutral point is accepted within the grid bracket widened by half its width on each
//! side: it is a solution of the equation wherever it lies, and a neighbouring grid brackets
//! the same point. Where the frequency iteration's damping jumps instead of crossing
//! (crate::aeroelastic::sweep::damping_jump: near a wake resonance the iteration has no fixed
//! point, or several), the grid's bracket says nothing about where the neutral point is, and
//! the search accepts the one Newton's method reaches from the jump anywhere in the sweep's
//! range (measured on 7ad-like's F2 at n = 2: the jump at 157.5 % of nominal, the neutral
//! point at 149.1 %, which is where twice the strips put the iteration's crossing). Where none
//! is accepted the crossing keeps its refined value, and the output says so with the reason.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::point::SweepContext;
use crate::aero::AeroModel;
use crate::aeroelastic::flutter_equation::{NeutralPoint, solve_neutral};
use crate::aeroelastic::periodicity::returning_wake::returning_wake;
use crate::aeroelastic::problem::setup::PointSetup;
use crate::aeroelastic::reduced::ReducedSystem;
use crate::aeroelastic::sensitivity::align_within;
use crate::error::AnalysisError;

/// What the search from a crossing found: the neutral point, or why there is none.
#[derive(Debug, Clone, PartialEq)]
pub enum NeutralSearch {
    Found(NeutralPoint),
    None(String),
}

/// T(iω; x) of `model` at `setup` with the returning wake at ω, as a dense n × n matrix.
pub fn flutter_matrix(
    setup: &PointSetup,
    model: AeroModel,
    frequency_rad_s: f64,
) -> Result<DMatrix<Complex64>, AnalysisError> {
    let strips = setup.strips_for(model, 1.0);
    let wake = returning_wake(setup, model, frequency_rad_s);
    let sys = ReducedSystem::with_wake(&setup.structure, &strips, &wake, 1.0)?;
    let (t, _) = sys.t_and_derivative(Complex64::new(0.0, frequency_rad_s))?;
    let n = t.nrows();
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let v = t[(i, j)];
        Complex64::new(v.re, v.im)
    }))
}

/// Smallest MAC at which a mode of a point is taken as the start's mode: the solution at each
/// x is exact in that point's own basis, and the alignment only keeps the bordered scalar
/// continuous, so a mode may turn (a veering) as long as the pairing stays unambiguous.
const ALIGNMENT_MAC: f64 = 0.7;

/// Points set up for the search, the start first (its basis is the reference).
const KEPT_SETUPS: usize = 4;

/// The neutral point near the crossing at `value` with frequency `frequency_rad_s`, accepted
/// within `window` (module documentation). Cancellation is an error; every other failure is
/// an answer.
pub(crate) fn neutral_onset(
    sweep: &SweepContext,
    window: (f64, f64),
    value: f64,
    frequency_rad_s: f64,
) -> Result<NeutralSearch, AnalysisError> {
    let model = sweep.model;
    let start = sweep.evaluate(value)?.setup;
    let mut kept: Vec<(f64, PointSetup)> = vec![(value, start)];
    let t_at = |x: f64, w: f64| -> Result<DMatrix<Complex64>, AnalysisError> {
        sweep.control.checkpoint()?;
        let at = match kept.iter().position(|(v, _)| *v == x) {
            Some(at) => at,
            None => {
                let mut setup = sweep.evaluate(x)?.setup;
                align_within(&kept[0].1, &mut setup, ALIGNMENT_MAC)?;
                if kept.len() == KEPT_SETUPS {
                    kept.remove(1);
                }
                kept.push((x, setup));
                kept.len() - 1
            }
        };
        flutter_matrix(&kept[at].1, model, w)
    };
    match solve_neutral(t_at, (value, frequency_rad_s), window) {
        Ok(Ok(point)) => Ok(NeutralSearch::Found(point)),
        Ok(Err(none)) => Ok(NeutralSearch::None(none.describe())),
        Err(AnalysisError::Cancelled) => Err(AnalysisError::Cancelled),
        Err(e) => Ok(NeutralSearch::None(format!(
            "the flutter equation could not be evaluated near the crossing: {e}"
        ))),
    }
}

impl NeutralSearch {
    pub fn point(&self) -> Option<&NeutralPoint> {
        match self {
            Self::Found(p) => Some(p),
            Self::None(_) => None,
        }
    }
}
