//! The output of a run: every index's points and onsets as records, in parameter order, with
//! the warnings they carry, and the CSV table.

use std::f64::consts::PI;

use super::records::*;
use crate::aero::AeroModel;
use crate::aeroelastic::classification::{
    CountedRoots, InstabilityKind, is_real, is_unstable, kind_of, verdict_damping_ratio,
};
use crate::aeroelastic::problem::setup::SweepParameter;
use crate::aeroelastic::sweep::neutral::NeutralSearch;
use crate::aeroelastic::sweep::phases::BladePhase;
use crate::aeroelastic::sweep::{
    AerodynamicRoots, Crossing, CrossingKind, PointResult, Solver, SweepResult,
};
use crate::aeroelastic::tracking::LOW_CONFIDENCE;
use crate::analysis::csv::{CsvTable, number};
use crate::analysis::sweep_sensitivities::{OnsetSensitivity, RunSensitivities};
use crate::error::AnalysisError;

/// One inter-blade phase index's sweep (or the whole airstream sweep) with its checks.
pub(super) struct PhaseRun {
    pub(super) phase: Option<BladePhase>,
    pub(super) result: SweepResult,
    pub(super) checks: Vec<Option<DiscretisationCheck>>,
    /// With design variables, per model, point and mode, and per crossing.
    pub(super) sensitivities: Option<RunSensitivities>,
}

/// The counted group of an untracked root.
fn which_of(real: bool) -> CountedRoots {
    if real {
        CountedRoots::Real
    } else {
        CountedRoots::UntrackedOscillatory
    }
}

/// Whether a point is stable throughout, and its least-damped root. The neutral bound is read
/// as the sweep reads it (crate::aeroelastic::classification): a root with |Re s| ≤ σ_0 has
/// ζ = 0 (for the threshold test and the ranking alike), a real root (tracked or not) is
/// unstable only when Re s > σ_0, never by its damping ratio, and any root beyond the bound is
/// unstable whatever the threshold.
fn verdict(p: &PointResult, damping_threshold: f64) -> (bool, Option<LeastDampedRoot>) {
    let bound = p.neutral_bound;
    let mut stable = true;
    let mut least: Option<LeastDampedRoot> = None;
    let mut consider = |candidate: LeastDampedRoot| {
        let better = least.as_ref().is_none_or(|l| {
            candidate.damping_ratio < l.damping_ratio
                || (candidate.damping_ratio == l.damping_ratio
                    && candidate.eigenvalue_real > l.eigenvalue_real)
        });
        if better {
            least = Some(candidate);
        }
    };
    for m in &p.modes {
        let zeta = verdict_damping_ratio(m.eigenvalue, bound);
        let real = is_real(m.eigenvalue, bound);
        if (!real && zeta - damping_threshold < -1e-9) || is_unstable(m.eigenvalue, bound) {
            stable = false;
        }
        consider(LeastDampedRoot {
            eigenvalue_real: m.eigenvalue.re,
            eigenvalue_imag: m.eigenvalue.im,
            damping_ratio: zeta,
            kind: RootKind::Structural,
            mode: Some(m.name.clone()),
        });
    }
    for r in &p.roots {
        // Real roots count whether tracked or not (for Wagner++ the tracked oscillatory
        // roots of this P = 1 system are not the modes' own: those are in `modes`).
        let real = is_real(r.value, bound);
        if !real && r.tracked {
            continue;
        }
        if is_unstable(r.value, bound) {
            stable = false;
        }
        if !r.tracked {
            consider(LeastDampedRoot {
                eigenvalue_real: r.value.re,
                eigenvalue_imag: r.value.im,
                damping_ratio: verdict_damping_ratio(r.value, bound),
                // An untracked root is structural by its structural participation, real
                // (divergence) or oscillatory (flutter): crate::aeroelastic::classification.
                kind: if kind_of(r, which_of(real)) != InstabilityKind::Aerodynamic {
                    RootKind::Structural
                } else {
                    RootKind::Aerodynamic
                },
                mode: None,
            });
        }
    }
    (stable, least)
}

pub(super) fn output(
    runs: &[PhaseRun],
    damping_threshold: f64,
    mut warnings: Vec<String>,
    solver: Solver,
    aerodynamic_roots: AerodynamicRoots,
) -> Result<FlutterSweepOutput, AnalysisError> {
    let Some(first_run) = runs.first() else {
        return Err(AnalysisError::numerical("the sweep ran no index"));
    };
    let parameter = first_run.result.parameter;
    let nominal = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => Some(nominal_rad_s),
        SweepParameter::Airspeed => None,
    };
    let scale = Scale { nominal };
    if let Some(warning) = below_nominal(runs, nominal) {
        warnings.push(warning);
    }
    let results = model_results(
        runs,
        damping_threshold,
        aerodynamic_roots,
        scale,
        &mut warnings,
    );
    // Every crossing of every index with its check, in increasing parameter order (a stable
    // sort: at equal values the indices keep their order).
    let mut all: Vec<Row> = runs
        .iter()
        .flat_map(|run| {
            run.result
                .crossings
                .iter()
                .zip(&run.checks)
                .enumerate()
                .map(move |(k, (c, check))| {
                    let sens = run
                        .sensitivities
                        .as_ref()
                        .and_then(|r| r.crossings.get(k).cloned());
                    Row {
                        crossing: c,
                        check,
                        phase: &run.phase,
                        sensitivities: sens,
                    }
                })
        })
        .collect();
    all.sort_by(|x, y| x.crossing.value.total_cmp(&y.crossing.value));
    for Row {
        crossing: c, phase, ..
    } in all.iter().filter(|r| r.crossing.from_sweep_start)
    {
        warnings.push(format!(
            "{}: {} is already unstable ({}) at the first sweep point {}; the onset lies at or below it",
            label(c.model, phase),
            c.mode,
            c.instability.name(),
            scale.stated(c.value)
        ));
    }
    // A jump of Loewy's frequency iteration whose bracket holds a neutral point of the
    // flutter equation is no warning: the onset is that point, whatever the iteration did.
    for Row {
        crossing: c, phase, ..
    } in all.iter().filter(|r| {
        r.crossing.damping_jump && !matches!(r.crossing.neutral, Some(NeutralSearch::Found(_)))
    }) {
        let wake = c.model.has_returning_wake();
        let reason = match &c.neutral {
            Some(NeutralSearch::None(why)) => format!("; no neutral point was found: {why}"),
            _ => String::new(),
        };
        warnings.push(format!(
            "{}: {}'s damping ratio jumps across {} between {} and {} (to {:.4} at {:.3} Hz) \
             instead of crossing it smoothly: the mode's branch ends there{}, so this {} is \
             where the jump was found, not a converged crossing (flagged damping_jump){reason}",
            label(c.model, phase),
            c.mode,
            c.damping_threshold,
            scale.stated(c.before_value),
            scale.stated(c.after_value),
            -c.eigenvalue.re / c.eigenvalue.norm(),
            c.eigenvalue.im / (2.0 * PI),
            if wake {
                " (the returning wake's iteration, as near Loewy's wake resonance)"
            } else {
                ""
            },
            match c.kind {
                CrossingKind::Onset => "onset",
                CrossingKind::Offset => "offset",
            }
        ));
    }
    let mut onsets: Vec<OnsetRecord> = all
        .iter()
        .filter(|r| r.crossing.kind == CrossingKind::Onset)
        .map(|r| r.record(parameter, scale))
        .collect();
    attach_exact_wake(&mut onsets);
    let aero_models: Vec<AeroModel> = first_run.result.models.iter().map(|m| m.model).collect();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    let first_onsets = aero_models
        .iter()
        .filter_map(|m| {
            let mut first = onsets.iter().find(|o| o.aero_model == *m).cloned()?;
            first.tied_blade_phases = onsets
                .iter()
                .filter(|o| {
                    o.aero_model == *m
                        && o.blade_phase != first.blade_phase
                        && o.kind == first.kind
                        && o.mode == first.mode
                        && same(o.value, first.value)
                        && same(o.frequency_hz, first.frequency_hz)
                })
                .filter_map(|o| o.blade_phase.clone())
                .collect();
            Some(first)
        })
        .collect();
    for model in &results {
        let stability: Vec<(f64, bool)> = model
            .points
            .iter()
            .map(|p| (p.value, p.all_stable))
            .collect();
        let starts: Vec<f64> = all
            .iter()
            .filter(|r| {
                r.crossing.kind == CrossingKind::Onset
                    && r.crossing.model == model.aero_model
                    && *r.phase == model.blade_phase
            })
            .map(|r| r.crossing.before_value.min(r.crossing.value))
            .collect();
        if let Some(value) = first_unexplained(&stability, &starts) {
            warnings.push(format!(
                "{}: the point at {value} has a root beyond the stability bound that no onset at \
                 or below it explains; the sweep may have missed its crossing (see its \
                 least_damped_root)",
                label(model.aero_model, &model.blade_phase)
            ));
        }
    }
    Ok(FlutterSweepOutput {
        analysis: "flutter_sweep",
        parameter: parameter.name(),
        parameter_unit: match parameter {
            SweepParameter::RotorSpeed { .. } => "rad/s",
            SweepParameter::Airspeed => "m/s",
        },
        nominal_rotor_speed_rad_s: nominal,
        aero_models,
        blade_phases: runs.iter().filter_map(|r| r.phase.clone()).collect(),
        onsets,
        first_onsets,
        offsets: all
            .iter()
            .filter(|r| r.crossing.kind == CrossingKind::Offset)
            .map(|r| r.record(parameter, scale))
            .collect(),
        results,
        warnings,
        solver,
        aerodynamic_roots,
        design_variables: None,
    })
}

/// A rotor sweep of several points that ends below the nominal rotor speed says nothing of the
/// blade in operation: most often a unit mistaken (`rpm` for `percent_nominal`), which would
/// otherwise read as a clean "no flutter".
fn below_nominal(runs: &[PhaseRun], nominal_rad_s: Option<f64>) -> Option<String> {
    let nominal_rad_s = nominal_rad_s?;
    let sweep_points = runs.first()?.result.models.first()?.points.len();
    let top_rad_s = runs
        .iter()
        .flat_map(|r| &r.result.models)
        .flat_map(|m| &m.points)
        .filter_map(|p| p.rotor_speed_rad_s)
        .fold(f64::NEG_INFINITY, f64::max);
    let below = sweep_points > 1 && top_rad_s < nominal_rad_s * (1.0 - 1e-9);
    below.then(|| {
        format!(
            "the sweep ends at {:.4} rad/s, {:.2} % of the nominal rotor speed ({:.4} rad/s): \
             it says nothing of the blade at or above nominal (check the sweep's unit)",
            top_rad_s,
            100.0 * top_rad_s / nominal_rad_s,
            nominal_rad_s
        )
    })
}

/// How the output states sweep values: in per cent of the nominal speed on a rotor.
#[derive(Clone, Copy)]
struct Scale {
    nominal: Option<f64>,
}

impl Scale {
    fn rpm(w: f64) -> f64 {
        w * 30.0 / PI
    }

    fn percent(self, w: f64) -> Option<f64> {
        self.nominal.map(|n| 100.0 * w / n)
    }

    /// A sweep value in a warning, with its unit (and per cent of nominal on a rotor).
    fn stated(self, v: f64) -> String {
        match self.percent(v) {
            Some(p) => format!("{v:.4} rad/s ({p:.2} % of nominal)"),
            None => format!("{v:.4} m/s"),
        }
    }
}

/// A model's name in a warning, with the index its points belong to.
fn label(model: AeroModel, phase: &Option<BladePhase>) -> String {
    match phase {
        Some(ph) => format!("{} (blade phase {}, {})", model.name(), ph.index, ph.name),
        None => model.name().to_string(),
    }
}

/// Every index's models with their points' records, and the warnings of their tracking.
fn model_results(
    runs: &[PhaseRun],
    damping_threshold: f64,
    aerodynamic_roots: AerodynamicRoots,
    scale: Scale,
    warnings: &mut Vec<String>,
) -> Vec<ModelResult> {
    runs
        .iter()
        .flat_map(|run| {
            run.result
                .models
                .iter()
                .enumerate()
                .map(move |(s, sweep)| (run, s, sweep))
        })
        .map(|(run, s, sweep)| {
            // Under "onsets" a copy of another sweep of the same system lists its roots there.
            let listed = |p: &PointResult| {
                p.roots_reported
                    && (aerodynamic_roots == AerodynamicRoots::All || sweep.same_system_as.is_none())
            };
            let mut low = 0;
            let mut unconverged = 0;
            let points = sweep
                .points
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let (all_stable, least_damped_root) = verdict(p, damping_threshold);
                    PointRecord {
                    value: p.value,
                    percent_nominal: scale.percent(p.value).filter(|_| p.rotor_speed_rad_s.is_some()),
                    rotor_speed_rpm: p.rotor_speed_rad_s.map(Scale::rpm),
                    modes: p
                        .modes
                        .iter()
                        .enumerate()
                        .map(|(j, m)| {
                            let low_confidence = m.confidence < LOW_CONFIDENCE;
                            low += usize::from(low_confidence);
                            unconverged += usize::from(m.periodicity.is_some_and(|it| !it.converged));
                            ModeRecord {
                                name: m.name.clone(),
                                frequency_hz: m.frequency_rad_s() / (2.0 * PI),
                                frequency_per_rev: p.rotor_speed_rad_s.map(|w| m.frequency_rad_s() / w),
                                damping_ratio: m.damping_ratio(),
                                eigenvalue_real: m.eigenvalue.re,
                                eigenvalue_imag: m.eigenvalue.im,
                                tracking_confidence: m.confidence,
                                low_confidence,
                                periodicity_factor: m.periodicity.map(|it| it.factor),
                                periodicity_converged: m.periodicity.map(|it| it.converged),
                                periodicity_iterations: m.periodicity.map(|it| it.iterations),
                                sensitivities: run.sensitivities.as_ref().and_then(|r| {
                                    r.modes.get(s)?.get(i)?.get(j).cloned()
                                }),
                            }
                        })
                        .collect(),
                    aerodynamic_roots: p
                        .aero_roots()
                        .filter(|_| listed(p))
                        .map(|r| RootRecord {
                            eigenvalue_real: r.value.re,
                            eigenvalue_imag: r.value.im,
                            structural_participation: r.structural_participation,
                            unstable: is_unstable(r.value, p.neutral_bound),
                        })
                        .collect(),
                    aerodynamic_roots_listed: listed(p),
                    all_stable,
                    least_damped_root,
                    blade_phase: run.phase.clone(),
                }})
                .collect();
            if low > 0 {
                warnings.push(format!(
                    "{}: {low} mode joins below tracking confidence {LOW_CONFIDENCE} (flagged low_confidence)",
                    label(sweep.model, &run.phase)
                ));
            }
            if unconverged > 0 {
                warnings.push(format!(
                    "{}: the periodicity factor did not converge for {unconverged} mode-points",
                    label(sweep.model, &run.phase)
                ));
            }
            ModelResult {
                aero_model: sweep.model,
                label: sweep.model.paper_label(),
                system_dimension: sweep.system_dimension,
                eigen_solves: sweep.solves.dense,
                lu_factorisations: sweep.solves.lu,
                periodicity_fallbacks: sweep.solves.fallbacks,
                certified_points: sweep.solves.certified,
                certificate_fallbacks: sweep.solves.certificate_fallbacks,
                same_system_as: sweep.same_system_as,
                points: Points {
                    records: points,
                    written: aerodynamic_roots == AerodynamicRoots::All
                        || sweep.same_system_as.is_none(),
                },
                blade_phase: run.phase.clone(),
            }
        })
        .collect()
}

fn shares(v: &[(String, f64)]) -> Vec<Participation> {
    v.iter()
        .map(|(mode, share)| Participation {
            mode: mode.clone(),
            share: *share,
        })
        .collect()
}

/// One crossing of one index with its check and sensitivities.
struct Row<'r> {
    crossing: &'r Crossing,
    check: &'r Option<DiscretisationCheck>,
    phase: &'r Option<BladePhase>,
    sensitivities: Option<Vec<OnsetSensitivity>>,
}

impl Row<'_> {
    fn record(&self, parameter: SweepParameter, scale: Scale) -> OnsetRecord {
        onset_record(
            self.crossing,
            self.check,
            self.phase,
            &self.sensitivities,
            parameter,
            scale,
        )
    }
}

/// The record of crossing `c` at index `phase` with its check and sensitivities.
fn onset_record(
    c: &Crossing,
    check: &Option<DiscretisationCheck>,
    phase: &Option<BladePhase>,
    sensitivities: &Option<Vec<OnsetSensitivity>>,
    parameter: SweepParameter,
    scale: Scale,
) -> OnsetRecord {
    OnsetRecord {
        aero_model: c.model,
        kind: c.instability,
        mode: c.mode.clone(),
        tracked_mode: c.tracked_mode.clone().filter(|t| *t != c.mode),
        coupled_with: c.coupled_with.clone(),
        parameter: parameter.name(),
        value: c.value,
        frequency_hz: c.eigenvalue.im / (2.0 * PI),
        frequency_per_rev: c.rotor_speed_rad_s.map(|w| c.eigenvalue.im / w),
        rotor_speed_rpm: c.rotor_speed_rad_s.map(Scale::rpm),
        percent_nominal: c.rotor_speed_rad_s.and_then(|w| scale.percent(w)),
        damping_threshold: c.damping_threshold,
        participation: shares(&c.participation),
        participation_modal_amplitude: shares(&c.amplitude_participation),
        work_pairs: c
            .work_pairs
            .iter()
            .map(|w| WorkPair {
                modes: [w.modes.0.clone(), w.modes.1.clone()],
                work: w.work,
                share: w.share,
            })
            .collect(),
        content: c.content,
        tip_pitch_deg_per_tip_flap_percent_r: c.tip_pitch_deg_per_tip_flap_percent_r,
        structural_participation: c.structural_participation,
        eigenvalue_real: c.eigenvalue.re,
        bracket_width: c.bracket_width,
        bisections: c.bisections,
        from_sweep_start: c.from_sweep_start,
        discretisation_check: check.clone(),
        periodicity_converged: c.periodicity_converged,
        damping_jump: c.damping_jump,
        blade_phase: phase.clone(),
        sensitivities: sensitivities.clone(),
        tied_blade_phases: Vec::new(),
        flutter_equation: c.neutral.as_ref().map(|n| match n {
            NeutralSearch::Found(p) => FlutterEquationRecord {
                solved: true,
                residual: Some(p.residual),
                iterations: Some(p.iterations),
                reason: None,
            },
            NeutralSearch::None(why) => FlutterEquationRecord {
                solved: false,
                residual: None,
                iterations: None,
                reason: Some(why.clone()),
            },
        }),
        exact_wake: None,
    }
}

/// Gives every Wagner++ onset its counterpart under Loewy's model: the onset of the same root
/// (same kind, more than [`SAME_ROOT_CONTENT`] of the modal energy in the same modes) at the
/// same index nearest to it. The roots are matched by content, not by track name: the two
/// models' tracks are named apart, and one model's flutter root may sit on another track.
fn attach_exact_wake(onsets: &mut [OnsetRecord]) {
    let loewy: Vec<OnsetRecord> = onsets
        .iter()
        .filter(|o| o.aero_model == AeroModel::Loewy)
        .cloned()
        .collect();
    for o in onsets
        .iter_mut()
        .filter(|o| o.aero_model == AeroModel::WagnerInflowPeriodic)
    {
        let index = o.blade_phase.as_ref().map(|p| p.index);
        let nearest = loewy
            .iter()
            .filter(|l| {
                l.kind == o.kind
                    && l.blade_phase.as_ref().map(|p| p.index) == index
                    && l.content_overlap(o) > SAME_ROOT_CONTENT
            })
            .min_by(|a, b| {
                (a.value - o.value)
                    .abs()
                    .total_cmp(&(b.value - o.value).abs())
            });
        o.exact_wake = Some(ExactWakeOnset {
            value: nearest.map(|l| l.value),
            percent_nominal: nearest.and_then(|l| l.percent_nominal),
            frequency_hz: nearest.map(|l| l.frequency_hz),
            difference_percent_nominal: nearest
                .and_then(|l| Some(o.percent_nominal? - l.percent_nominal?)),
        });
    }
}

/// The safety net under the crossing search: the first point, of `(value, all_stable)` points,
/// that is not stable throughout although no onset starts at or below it (`onset_starts`, the
/// stable ends of the onsets' brackets).
fn first_unexplained(points: &[(f64, bool)], onset_starts: &[f64]) -> Option<f64> {
    points
        .iter()
        .find(|(value, stable)| !stable && !onset_starts.iter().any(|s| s <= value))
        .map(|(value, _)| *value)
}

/// The CSV header of the output contract (docs/MODEL.md §5.6).
pub const CSV_HEADER: [&str; 11] = [
    "aero_model",
    "parameter",
    "value",
    "percent_nominal",
    "mode",
    "frequency_hz",
    "frequency_per_rev",
    "damping_ratio",
    "eigenvalue_real",
    "eigenvalue_imag",
    "tracking_confidence",
];

impl FlutterSweepOutput {
    /// The results a picture draws, one per model: a rotor's model at the inter-blade phase
    /// index that goes unstable first (the model's first onset over every index; the first
    /// index analysed, the collective by default, when it has none).
    pub fn plotted_results(&self) -> Vec<&ModelResult> {
        self.aero_models
            .iter()
            .filter_map(|&model| {
                let first = self.first_onsets.iter().find(|o| o.aero_model == model);
                let of_model = || self.results.iter().filter(move |r| r.aero_model == model);
                first
                    .and_then(|o| of_model().find(|r| r.blade_phase == o.blade_phase))
                    .or_else(|| of_model().next())
            })
            .collect()
    }
}

/// The column a rotor sweep's CSV appends to [`CSV_HEADER`]: the inter-blade phase index.
pub const CSV_BLADE_PHASE_COLUMN: &str = "blade_phase";

impl FlutterSweepOutput {
    /// One row per model, point and mode. A rotor's rows end with the extra column
    /// [`CSV_BLADE_PHASE_COLUMN`] (the index n); an airstream's table is the contract's.
    pub fn to_csv(&self) -> String {
        let rotor = !self.blade_phases.is_empty();
        let mut header: Vec<&str> = CSV_HEADER.to_vec();
        if rotor {
            header.push(CSV_BLADE_PHASE_COLUMN);
        }
        let mut t = CsvTable::with_header(&header);
        for model in &self.results {
            for p in &model.points {
                for m in &p.modes {
                    let mut row = vec![
                        model.aero_model.name().to_string(),
                        self.parameter.to_string(),
                        number(Some(p.value)),
                        number(p.percent_nominal),
                        m.name.clone(),
                        number(Some(m.frequency_hz)),
                        number(m.frequency_per_rev),
                        number(Some(m.damping_ratio)),
                        number(Some(m.eigenvalue_real)),
                        number(Some(m.eigenvalue_imag)),
                        number(Some(m.tracking_confidence)),
                    ];
                    if rotor {
                        row.push(
                            p.blade_phase
                                .as_ref()
                                .map_or(String::new(), |b| b.index.to_string()),
                        );
                    }
                    t.push_row(row);
                }
            }
        }
        t.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::first_unexplained;

    /// The crossing search's safety net: an unstable point with no onset at or below it is
    /// found; one above an onset is explained.
    #[test]
    fn an_unstable_point_without_an_onset_below_it_is_found() {
        let points = [(1.0, true), (2.0, false), (3.0, false)];
        assert_eq!(first_unexplained(&points, &[]), Some(2.0));
        assert_eq!(first_unexplained(&points, &[2.5]), Some(2.0));
        assert_eq!(first_unexplained(&points, &[1.5]), None);
        assert_eq!(first_unexplained(&[(1.0, true)], &[]), None);
    }
}
