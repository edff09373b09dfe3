//! The discretisation check of an onset, and its refinement: its bracket solved again with
//! twice the strips and with [`EXTRA_MODES`] more modes (crate::aeroelastic::sweep::relocate),
//! and in finer discretisations until the onset has converged ([`discretisation_check`]).

use super::document::*;
use super::records::*;
use crate::aeroelastic::problem::setup::SweepParameter;
use crate::aeroelastic::problem::trim::{BladeProblem, Operation, PreparedBladeProblem};
use crate::aeroelastic::sweep::phases::BladePhase;
use crate::aeroelastic::sweep::relocate::{Relocation, relocate};
use crate::aeroelastic::sweep::{Crossing, Solver, SweepSettings};
use crate::control::RunControl;
use crate::error::AnalysisError;
use crate::structure::BladeDefinition;

/// The blade of `problem` with `extra` more modes, where the definition has a mode count.
fn with_more_modes(problem: &BladeProblem, extra: usize) -> Option<BladeProblem> {
    match &problem.blade {
        BladeDefinition::Distributed(d) => {
            let mut d = d.clone();
            d.mode_count += extra;
            Some(BladeProblem {
                blade: BladeDefinition::Distributed(d),
                ..problem.clone()
            })
        }
        BladeDefinition::Modal(_) | BladeDefinition::TypicalSection(_) => None,
    }
}

/// The blade discretisations of the check and its refinement, each prepared on first use and
/// shared by every onset's check, at every inter-blade phase index
/// (crate::aeroelastic::problem::trim::PreparedBladeProblem::at_phase), as the nominal
/// sweep's problem is.
pub(super) struct CheckVariants<'a> {
    problem: &'a BladeProblem,
    solver: Solver,
    /// (strip count, modes added) and the variant, or `None` where the blade has no mode
    /// count to raise.
    prepared: Vec<((usize, usize), Option<PreparedBladeProblem>)>,
}

impl<'a> CheckVariants<'a> {
    pub(super) fn new(problem: &'a BladeProblem, solver: Solver) -> Self {
        Self {
            problem,
            solver,
            prepared: Vec::new(),
        }
    }

    fn prepare(&self, variant: &BladeProblem) -> Result<PreparedBladeProblem, AnalysisError> {
        let prepared = variant.prepared()?;
        Ok(match self.solver {
            Solver::Fast => prepared.with_shared_solutions(Default::default()),
            Solver::Dense => prepared,
        })
    }

    /// The blade with `strip_count` strips and `extra_modes` more modes at `blade_phase`;
    /// `None` when modes are asked for and the blade has no mode count.
    fn variant(
        &mut self,
        strip_count: usize,
        extra_modes: usize,
        blade_phase: u32,
    ) -> Result<Option<PreparedBladeProblem>, AnalysisError> {
        let key = (strip_count, extra_modes);
        if !self.prepared.iter().any(|(k, _)| *k == key) {
            let blade = match extra_modes {
                0 => Some(self.problem.clone()),
                extra => with_more_modes(self.problem, extra),
            };
            let variant = match blade {
                Some(b) => Some(self.prepare(&BladeProblem { strip_count, ..b })?),
                None => None,
            };
            self.prepared.push((key, variant));
        }
        Ok(self
            .prepared
            .iter()
            .find(|(k, _)| *k == key)
            .and_then(|(_, p)| p.as_ref())
            .map(|p| p.at_phase(blade_phase)))
    }
}

/// What every onset's check of one index's sweep reads: the index's blade problem, the
/// sweep's settings, grid spacing (the variant's search step) and parameter, and the run's
/// control.
#[derive(Clone, Copy)]
pub(super) struct CheckContext<'a> {
    pub(super) problem: &'a BladeProblem,
    pub(super) settings: &'a SweepSettings,
    pub(super) step: f64,
    pub(super) parameter: SweepParameter,
    pub(super) control: &'a RunControl<'a>,
}

/// Crossing `c` found again with twice the strips and with [`EXTRA_MODES`] more modes
/// (crate::aeroelastic::sweep::relocate), and refined where either moves it by more than the
/// warning limit (docs/MODEL.md §5.5): the modes are raised again by [`EXTRA_MODES`], up to
/// [`MAX_MODE_REFINEMENTS`] times, until the last step moves it by less; that value is
/// written to `refined` and becomes the onset. The strips are not refined beyond the check's
/// doubling, so an onset it moved beyond the limit is not converged. A warning says where the budget ran out first and what it reached. An onset from
/// the sweep's start is skipped (no bracket); a variant that fails to build or loses the
/// event gives a `lost` check with its reason and a warning.
pub(super) fn discretisation_check(
    ctx: &CheckContext,
    variants: &mut CheckVariants,
    c: &Crossing,
    warnings: &mut Vec<String>,
    refined: &mut Option<f64>,
) -> Result<Option<DiscretisationCheck>, AnalysisError> {
    let CheckContext {
        problem,
        settings,
        step,
        parameter,
        control,
    } = *ctx;
    let (unit, difference, warning_limit) = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => (
            CheckUnit::PercentNominal,
            100.0 / nominal_rad_s,
            DISCRETISATION_WARNING,
        ),
        SweepParameter::Airspeed => (
            CheckUnit::MS,
            1.0,
            DISCRETISATION_WARNING_AIRSPEED_FRACTION * c.value.abs(),
        ),
    };
    let unit_name = match unit {
        CheckUnit::PercentNominal => "points of nominal",
        CheckUnit::MS => "m/s",
    };
    let at = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => {
            format!("{:.3} % of nominal", 100.0 * c.value / nominal_rad_s)
        }
        SweepParameter::Airspeed => format!("{:.4} m/s", c.value),
    };
    // The index is named where the model's result is the index's own: Wagner's (and the
    // quasi-steady) system is the same at every index, and its check stands for all of them.
    let index_dependent = c.model.depends_on_blade_phase();
    let phase = match &problem.operation {
        Operation::Rotor { blade_count, .. } if index_dependent => {
            let phase = BladePhase::new(problem.blade_phase, *blade_count);
            format!(" (blade phase {}, {})", phase.index, phase.name)
        }
        _ => String::new(),
    };
    let what = format!(
        "{}{phase}: {} onset of {} at {at}",
        c.model.name(),
        c.instability.name(),
        c.mode
    );
    let mode_count = c.before_modes.len();
    let more_modes_count = mode_count
        + if with_more_modes(problem, EXTRA_MODES).is_some() {
            EXTRA_MODES
        } else {
            0
        };
    let mut check = DiscretisationCheck {
        status: CheckStatus::Checked,
        reason: None,
        strip_count: problem.strip_count,
        doubled_strip_count: 2 * problem.strip_count,
        doubled_strips_value: None,
        strip_difference: None,
        mode_count,
        more_modes_count,
        more_modes_value: None,
        mode_difference: None,
        unit,
        warning_limit,
        warning: false,
        refinement: Vec::new(),
        unrefined_value: None,
    };
    if c.from_sweep_start {
        // The event lies at or below the first point: there is no bracket whose event the
        // variant could be asked for (a tracked mode's search would find its re-stabilisation,
        // a count's an onset below the start).
        check.status = CheckStatus::Skipped;
        check.reason = Some(
            "the onset lies at or below the sweep's first point: no bracket to solve again".into(),
        );
        return Ok(Some(check));
    }
    let attempt = |variant: &PreparedBladeProblem,
                   label: &str|
     -> Result<Result<f64, String>, AnalysisError> {
        match relocate(variant, settings, c, step, control) {
            Ok(Relocation::Found(v)) => Ok(Ok(v)),
            Ok(Relocation::Lost(why)) => Ok(Err(format!("with {label}: {why}"))),
            Err(AnalysisError::Cancelled) => Err(AnalysisError::Cancelled),
            Err(e) => Ok(Err(format!("{label} failed ({e})"))),
        }
    };
    let lost = |check: &mut DiscretisationCheck, warnings: &mut Vec<String>, why: String| {
        warnings.push(format!("{what}: discretisation check lost the event {why}"));
        check.status = CheckStatus::Lost;
        check.reason = Some(why);
        check.warning = true;
    };
    let phase = problem.blade_phase;
    let strips = problem.strip_count;
    let has_mode_count = with_more_modes(problem, EXTRA_MODES).is_some();
    let doubled = variants
        .variant(2 * strips, 0, phase)?
        .ok_or_else(|| AnalysisError::numerical("the doubled-strip variant has no blade"))?;
    match attempt(&doubled, "twice the strips")? {
        Ok(v) => {
            check.doubled_strips_value = Some(v);
            check.strip_difference = Some((v - c.value) * difference);
        }
        Err(why) => {
            lost(&mut check, warnings, why);
            return Ok(Some(check));
        }
    }
    match variants.variant(strips, EXTRA_MODES, phase)? {
        Some(more) => match attempt(&more, &format!("{EXTRA_MODES} more modes"))? {
            Ok(v) => {
                check.more_modes_value = Some(v);
                check.mode_difference = Some((v - c.value) * difference);
            }
            Err(why) => {
                lost(&mut check, warnings, why);
                return Ok(Some(check));
            }
        },
        None => {
            check.more_modes_value = Some(c.value);
            check.mode_difference = Some(0.0);
        }
    }
    let strip_difference = check.strip_difference.unwrap_or(0.0);
    let mode_difference = check.mode_difference.unwrap_or(0.0);
    if strip_difference.abs() <= warning_limit && mode_difference.abs() <= warning_limit {
        return Ok(Some(check));
    }
    // The refinement: each dimension that moved the onset by more than the limit is refined
    // further (modes by EXTRA_MODES, strips doubled) until its last step moves it by less,
    // or its budget is spent; the onset is then solved at both converged counts together.
    let moved = |from: f64, to: f64| ((to - from) * difference).abs() > warning_limit;
    let solve = |variants: &mut CheckVariants,
                 check: &mut DiscretisationCheck,
                 strip_count: usize,
                 extra: usize|
     -> Result<Option<f64>, AnalysisError> {
        let value = match variants.variant(strip_count, extra, phase)? {
            Some(v) => attempt(
                &v,
                &format!("{strip_count} strips and {} modes", mode_count + extra),
            )?
            .ok(),
            None => None,
        };
        check.refinement.push(RefinementLevel {
            strip_count,
            mode_count: mode_count + extra,
            value,
        });
        Ok(value)
    };
    // The strips are not refined beyond the check's doubling (the budget's reason is at
    // MAX_MODE_REFINEMENTS): an onset that it moved beyond the limit is not converged in them.
    let strips_converged = check
        .doubled_strips_value
        .is_none_or(|v| !moved(c.value, v));
    let (mut extra_f, mut modes_converged) = (0, true);
    if let Some(mut last) = check
        .more_modes_value
        .filter(|&v| has_mode_count && moved(c.value, v))
    {
        extra_f = EXTRA_MODES;
        modes_converged = false;
        for _ in 0..MAX_MODE_REFINEMENTS {
            let Some(v) = solve(variants, &mut check, strips, extra_f + EXTRA_MODES)? else {
                break;
            };
            extra_f += EXTRA_MODES;
            modes_converged = !moved(last, v);
            last = v;
            if modes_converged {
                break;
            }
        }
    }
    // The onset at the most modes solved (at the sweep's strips).
    let finest_modes = match extra_f {
        0 => None,
        e if e == EXTRA_MODES => check.more_modes_value,
        e => check
            .refinement
            .iter()
            .rev()
            .find(|l| l.strip_count == strips && l.mode_count == mode_count + e)
            .and_then(|l| l.value),
    };
    let stated = |v: f64| match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => {
            format!("{:.3} % of nominal", 100.0 * v / nominal_rad_s)
        }
        SweepParameter::Airspeed => format!("{v:.4} m/s"),
    };
    match finest_modes {
        Some(v) if strips_converged && modes_converged => {
            check.unrefined_value = Some(c.value);
            check.warning = false;
            *refined = Some(v);
            // Converged beyond the swept range: the sweep's grid saw the event only because
            // its modes were too few, and nothing of the sweep shows the blade there.
            let (first, last) = settings
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                    (lo.min(x), hi.max(x))
                });
            if v < first || v > last {
                check.warning = true;
                warnings.push(format!(
                    "{what}: converged in the discretisation at {}, beyond the sweep's range \
                     ({} to {}); the sweep's own strips and modes put it at {}: extend the \
                     sweep to see the blade there",
                    stated(v),
                    stated(first),
                    stated(last),
                    stated(c.value)
                ));
            }
        }
        _ => {
            check.warning = true;
            let mut reached = Vec::new();
            if !strips_converged && let Some(v) = check.doubled_strips_value {
                reached.push(format!(
                    "{} strips give {} (the strips are not refined further)",
                    2 * strips,
                    stated(v)
                ));
            }
            if !modes_converged {
                reached.push(match finest_modes {
                    Some(v) => format!(
                        "{} modes, the most the refinement solves, give {}",
                        mode_count + extra_f,
                        stated(v)
                    ),
                    None => "the refinement's finer modes lost the event".into(),
                });
            }
            warnings.push(format!(
                "{what}: not converged in the discretisation within the refinement's budget: \
                 twice the strips move it by {strip_difference:+.2} and {EXTRA_MODES} more modes \
                 by {mode_difference:+.2} {unit_name} (limit {warning_limit:.3}); {}",
                reached.join("; ")
            ));
        }
    }
    Ok(Some(check))
}
