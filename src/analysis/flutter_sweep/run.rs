//! The sweep of a document: each inter-blade phase index's sweep, its onsets' discretisation
//! checks and (with design variables) sensitivities, assembled into the output.

use super::discretisation::{CheckContext, CheckVariants, discretisation_check};
use super::document::*;
use super::output::{PhaseRun, output};
use super::records::*;
use crate::aeroelastic::problem::setup::{RotorContext, SweepProblem};
use crate::aeroelastic::problem::trim::BladeProblem;
use crate::aeroelastic::sweep::phases::{KeptSweeps, ModelPiece, assemble_index};
use crate::aeroelastic::sweep::{CrossingKind, Solver, SweepResult, SweepSettings, run_sweep};
use crate::analysis::sweep_sensitivities::{
    ModeSensitivity, OnsetSensitivity, RunSensitivities, Variables, run_sensitivities,
};
use crate::control::RunControl;
use crate::error::AnalysisError;

impl FlutterSweep {
    /// The sweep of this (plain) document, with the sensitivities of `variables` when given.
    pub(super) fn run_with(
        &self,
        control: &RunControl,
        variables: Option<&Variables>,
    ) -> Result<FlutterSweepOutput, AnalysisError> {
        let problem = self.problem()?;
        let values = self.values();
        let range = values.last().copied().unwrap_or(0.0) - values.first().copied().unwrap_or(0.0);
        let settings = SweepSettings {
            values,
            models: self.models(),
            damping_threshold: self.damping_threshold,
            refine_tolerance: 1e-4 * range.abs(),
            periodicity_tolerance: self.periodicity.tolerance,
            max_periodicity_iterations: self.periodicity.max_iterations,
            identification_steps: 8,
            solver: self.solver,
            aerodynamic_roots: self.aerodynamic_roots,
        };
        let models = settings.models.clone();
        let phases = self.blade_phases();
        let solved_per_phase = self.solved_models_per_phase();
        let total =
            (settings.values.len() * solved_per_phase.iter().map(Vec::len).sum::<usize>()) as u64;
        let step = match settings.values.as_slice() {
            [a, b, ..] => b - a,
            _ => range.abs(),
        };
        let mut warnings = Vec::new();
        let mut runs = Vec::with_capacity(solved_per_phase.len());
        let mut done = 0;
        // The index-independent models' sweeps (no inflow state), kept for reuse.
        let mut kept: KeptSweeps<CrossingItem, ModeSensitivities> = KeptSweeps::default();
        // Prepared once for every index (the structure and trim do not depend on it); the fast
        // solver shares each point's dense solutions between identical systems, the dense
        // solver (the reference) solves every one.
        let prepared = problem.prepared()?;
        let prepared = match settings.solver {
            Solver::Fast => prepared.with_shared_solutions(Default::default()),
            Solver::Dense => prepared,
        };
        let mut variants = CheckVariants::new(&problem, settings.solver);
        for (k, solved) in solved_per_phase.into_iter().enumerate() {
            let phase = phases.get(k).copied();
            let problem = BladeProblem {
                blade_phase: phase.unwrap_or(0),
                ..problem.clone()
            };
            let settings = SweepSettings {
                models: solved.clone(),
                ..settings.clone()
            };
            let mut pieces = Vec::new();
            if !solved.is_empty() {
                let offset = done;
                let progress = move |d: u64, _: u64| control.progress(offset + d, total);
                let sub = control.with_progress(&progress);
                let result = run_sweep(&prepared.at_phase(problem.blade_phase), &settings, &sub)?;
                done += (settings.values.len() * solved.len()) as u64;
                let check_context = CheckContext {
                    problem: &problem,
                    settings: &settings,
                    step,
                    parameter: result.parameter,
                    control,
                };
                let mut checks = Vec::with_capacity(result.crossings.len());
                let mut refined_values = Vec::with_capacity(result.crossings.len());
                for c in &result.crossings {
                    let mut refined = None;
                    checks.push(
                        if self.discretisation_check && c.kind == CrossingKind::Onset {
                            discretisation_check(
                                &check_context,
                                &mut variants,
                                c,
                                &mut warnings,
                                &mut refined,
                            )?
                        } else {
                            None
                        },
                    );
                    refined_values.push(refined);
                }

                // The sensitivities of the models solved here; a reused or copied model
                // carries its source's (the same system).
                let sensitivities = match variables {
                    Some(vars) => Some(run_sensitivities(
                        vars,
                        &problem,
                        &result,
                        control,
                        &mut warnings,
                    )?),
                    None => None,
                };
                // A refined onset is the refinement's converged value (its check keeps the
                // sweep's own as `unrefined_value`); its sensitivities above are those of the
                // sweep's own discretisation, where its eigenvector was found.
                let mut result = result;
                for (c, v) in result.crossings.iter_mut().zip(&refined_values) {
                    if let Some(v) = *v {
                        c.value = v;
                        c.rotor_speed_rad_s = c.rotor_speed_rad_s.map(|_| v);
                    }
                }
                pieces = pieces_of(result, &checks, sensitivities.as_ref());
            }
            // The index as the sweep saw it (each point has its own rotor speed).
            let rotor = self.rotor.as_ref().map(|r| RotorContext {
                blade_count: r.blade_count,
                rotor_speed_rad_s: r.nominal_rotor_speed(),
                blade_phase: problem.blade_phase,
                periodicity_frequency: problem.periodicity_frequency,
            });
            let index = phase.zip(rotor);
            let sweep = assemble_index(pieces, &mut kept, &models, problem.parameter(), index)?;
            let (checks, onsets): (Vec<_>, Vec<_>) = sweep
                .items
                .into_iter()
                .map(|item| (item.check, item.sensitivities))
                .unzip();
            let sensitivities = variables.map(|_| RunSensitivities {
                modes: sweep.model_items,
                crossings: onsets.into_iter().map(Option::unwrap_or_default).collect(),
            });
            runs.push(PhaseRun {
                phase: sweep.phase,
                result: sweep.result,
                checks,
                sensitivities,
            });
        }
        output(
            &runs,
            self.damping_threshold,
            warnings,
            self.solver,
            self.aerodynamic_roots,
        )
    }
}

/// What travels with a crossing: its discretisation check and its sensitivities.
#[derive(Debug, Clone)]
struct CrossingItem {
    check: Option<DiscretisationCheck>,
    sensitivities: Option<Vec<OnsetSensitivity>>,
}

/// Per point and mode, one entry per design variable.
type ModeSensitivities = Vec<Vec<Vec<ModeSensitivity>>>;

/// Each model's sweep of `result` with its crossings' `checks` and sensitivities and its
/// modes' sensitivities.
fn pieces_of(
    result: SweepResult,
    checks: &[Option<DiscretisationCheck>],
    sensitivities: Option<&RunSensitivities>,
) -> Vec<ModelPiece<CrossingItem, ModeSensitivities>> {
    let crossings = &result.crossings;
    result
        .models
        .into_iter()
        .enumerate()
        .map(|(s, sweep)| {
            let crossings = crossings
                .iter()
                .zip(checks)
                .enumerate()
                .filter(|(_, (c, _))| c.model == sweep.model)
                .map(|(i, (c, check))| {
                    let item = CrossingItem {
                        check: check.clone(),
                        sensitivities: sensitivities.and_then(|r| r.crossings.get(i).cloned()),
                    };
                    (c.clone(), item)
                })
                .collect();
            let model_item = sensitivities
                .and_then(|r| r.modes.get(s).cloned())
                .unwrap_or_default();
            ModelPiece {
                sweep,
                crossings,
                model_item,
            }
        })
        .collect()
}
