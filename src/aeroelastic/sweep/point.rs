//! One sweep point: its setup and shape basis ([`Evaluated`]), and its solve for one model
//! ([`solve_point`]), a function of the point alone so that it can be called once per system
//! variant.

use nalgebra::DMatrix;

use super::settings::{AerodynamicRoots, PointResult, RootCoverage, Solver, SweepSettings};
use crate::aero::AeroModel;
use crate::aeroelastic::classification::{Root, verdict_damping_ratio};
use crate::aeroelastic::periodicity::continuation::{
    CertifiedPoint, certificate_pays, track_certified,
};
use crate::aeroelastic::periodicity::own::{OwnSolution, own_periodicity};
use crate::aeroelastic::periodicity::track_modes;
use crate::aeroelastic::problem::setup::{PointSetup, SweepProblem};
use crate::aeroelastic::problem::solution::{Solution, SolveCounts};
use crate::aeroelastic::problem::solve::solve;
use crate::aeroelastic::tracking::{TrackContext, TrackedMode, all_roots, identify, join};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// A sweep point: its setup and the shape basis its modes are compared in.
pub(crate) struct Evaluated {
    pub(crate) setup: PointSetup,
    pub(crate) basis: DMatrix<f64>,
}

pub(crate) fn evaluate(problem: &dyn SweepProblem, value: f64) -> Result<Evaluated, AnalysisError> {
    let setup = problem.setup_at(value)?;
    let basis = setup.shape_basis();
    Ok(Evaluated { setup, basis })
}

impl Evaluated {
    /// The tracking context of this point for `model` under `settings`.
    pub(crate) fn track_context<'a>(
        &'a self,
        model: AeroModel,
        settings: &SweepSettings,
        control: &'a RunControl<'a>,
    ) -> TrackContext<'a> {
        TrackContext {
            setup: &self.setup,
            basis: &self.basis,
            model,
            tolerance: settings.periodicity_tolerance,
            max_iterations: settings.max_periodicity_iterations,
            control,
        }
    }
}

/// One model's sweep as its points and brackets are solved: the problem that sets up each
/// point, the sweep's settings, the model and the run's control.
#[derive(Clone, Copy)]
pub(crate) struct SweepContext<'a> {
    pub(crate) problem: &'a dyn SweepProblem,
    pub(crate) settings: &'a SweepSettings,
    pub(crate) model: AeroModel,
    pub(crate) control: &'a RunControl<'a>,
}

impl SweepContext<'_> {
    /// The point at `value`.
    pub(crate) fn evaluate(&self, value: f64) -> Result<Evaluated, AnalysisError> {
        evaluate(self.problem, value)
    }

    /// [`solve_point`] of this model (no audit).
    pub(crate) fn solve(
        &self,
        point: &Evaluated,
        previous: Option<&[TrackedMode]>,
    ) -> Result<PointResult, AnalysisError> {
        solve_point(
            point,
            self.model,
            previous,
            self.settings,
            self.control,
            false,
        )
    }
}

/// Whether a point of `model` at `setup` may skip its dense solve under `settings`: the fast
/// solver under `aerodynamic_roots: "onsets"`, a model without a periodicity factor or
/// returning wake (crate::aeroelastic::periodicity::continuation), a certificate that costs
/// less than the dense solve (crate::aeroelastic::periodicity::continuation::certificate_pays),
/// and not a system that Wagner++ or Loewy's model solves densely at this point anyway (their
/// lag roots' and start vectors' system: Wagner+'s on the collective for Wagner++, Wagner's
/// for Loewy), which shares that solve (crate::aeroelastic::problem::solution_cache) for
/// nothing.
fn may_certify(setup: &PointSetup, model: AeroModel, settings: &SweepSettings) -> bool {
    let fast_onsets = settings.solver == Solver::Fast
        && settings.aerodynamic_roots == AerodynamicRoots::Onsets
        && !model.has_periodicity()
        && !model.has_returning_wake();
    if !fast_onsets {
        return false;
    }
    let n = setup.structure.mode_count();
    if !certificate_pays(n, setup.strips.len(), setup.system_dimension(model)) {
        return false;
    }
    let Some(rotor) = setup.rotor else {
        return true;
    };
    // The systems that another model solves densely at every point anyway: Wagner++'s at
    // P = 1 on the collective (Wagner+'s), and Loewy's at ω = 0 (Wagner's).
    let shared_with_periodic = rotor.drives_uniform_inflow()
        && model == AeroModel::WagnerInflow
        && settings.models.iter().any(|m| m.has_periodicity());
    let shared_with_wake =
        model == AeroModel::Wagner && settings.models.iter().any(|m| m.has_returning_wake());
    !shared_with_periodic && !shared_with_wake
}

/// Tracks `previous` into `point` (identifying first when there is no previous). With a
/// previous point and [`may_certify`], the modes are followed by continuation and the other
/// roots certified, unless `audit` asks for the dense solve; a failed continuation or
/// certificate falls back to it ([`RootCoverage`]).
pub(crate) fn solve_point(
    point: &Evaluated,
    model: AeroModel,
    previous: Option<&[TrackedMode]>,
    settings: &SweepSettings,
    control: &RunControl,
    audit: bool,
) -> Result<PointResult, AnalysisError> {
    let identified;
    let mut solves = SolveCounts::default();
    let mut coverage = RootCoverage::Complete;
    if let Some(previous) = previous
        && !audit
        && may_certify(&point.setup, model, settings)
    {
        let ctx = point.track_context(model, settings, control);
        let (certified, counts) = track_certified(&ctx, previous)?;
        solves += counts;
        match certified {
            Some(CertifiedPoint { modes, roots }) => {
                return Ok(PointResult {
                    value: point.setup.value,
                    rotor_speed_rad_s: point.setup.rotor.map(|r| r.rotor_speed_rad_s),
                    modes,
                    roots,
                    coverage: RootCoverage::Certified,
                    roots_reported: false,
                    neutral_bound: point.setup.neutral_bound(),
                    solves,
                });
            }
            None => {
                solves.certificate_fallbacks += 1;
                coverage = RootCoverage::Uncertified;
            }
        }
    }
    let previous = match previous {
        Some(p) => p,
        None => {
            let (modes, _, counts) = identify(
                &point.setup,
                &point.basis,
                model,
                settings.identification_steps,
                control,
            )?;
            solves += counts;
            identified = modes;
            &identified
        }
    };
    let ctx = point.track_context(model, settings, control);
    let (modes, roots, counts) = track_modes(&ctx, previous, settings.solver)?;
    solves += counts;
    let roots = roots
        .into_iter()
        .map(|r| {
            own_periodicity(&ctx, settings.solver, r, false).map(|(r, _, n)| {
                solves += n;
                r
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PointResult {
        value: point.setup.value,
        rotor_speed_rad_s: point.setup.rotor.map(|r| r.rotor_speed_rad_s),
        modes,
        roots,
        coverage,
        roots_reported: settings.aerodynamic_roots == AerodynamicRoots::All
            || coverage == RootCoverage::Uncertified,
        neutral_bound: point.setup.neutral_bound(),
        solves,
    })
}

/// A tracked mode's damping margin over `threshold`, with the damping ratio read as the
/// verdict reads it (0 within the neutral bound, [`verdict_damping_ratio`]).
pub(crate) fn verdict_margin(m: &TrackedMode, bound: f64, threshold: f64) -> f64 {
    verdict_damping_ratio(m.eigenvalue, bound) - threshold
}

/// The roots of the system at `point` (P = 1) joined to `previous`; cheaper than
/// [`solve_point`] for Wagner++, which is all a count needs.
pub(crate) fn roots_at(
    sweep: &SweepContext,
    point: &Evaluated,
    previous: &[TrackedMode],
    counts: &mut SolveCounts,
) -> Result<(Vec<Root>, Solution), AnalysisError> {
    sweep.control.checkpoint()?;
    let solution = solve(&point.setup, &point.basis, sweep.model, 1.0, 1.0)?;
    counts.dense += 1;
    let ctx = point.track_context(sweep.model, sweep.settings, sweep.control);
    let joins = join(previous, &solution, ctx.s_ref());
    let roots = all_roots(&solution, &joins)
        .into_iter()
        .map(|r| {
            own_periodicity(&ctx, sweep.settings.solver, r, false).map(|(r, _, n)| {
                *counts += n;
                r
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((roots, solution))
}

/// Root `root` of `point` at its own periodicity factor with the solution it is in, when it
/// moved ([`own_periodicity`]), and what it cost.
pub(crate) fn own_solution(
    sweep: &SweepContext,
    point: &Evaluated,
    root: Root,
) -> Result<(Option<OwnSolution>, SolveCounts), AnalysisError> {
    let ctx = point.track_context(sweep.model, sweep.settings, sweep.control);
    let (_, own, n) = own_periodicity(&ctx, sweep.settings.solver, root, true)?;
    Ok((own, n))
}
