//! Frequency and damping targets under an aerodynamic model: a named mode's damped frequency
//! or damping ratio at a rotor speed, read on the `flutter_sweep` section's rotor
//! (docs/MODEL.md §5.10).
//!
//! Each distinct rotor speed of these targets is one point of a flutter sweep of the section
//! (its rotor, strips, loads and periodicity) on the blade at the variables' values, solved
//! under the models and at the inter-blade phase indices its targets name, without the
//! discretisation check. At a sweep's first point the structural roots are identified from
//! the in-vacuo modes at that speed with the loads switched on in steps (§5.4), and the tracks
//! are named by their modal energy there: a target's root is the tracked mode of its name at
//! that point. With derivatives the variables are the point sweep's `design_variables`, so a
//! row is the mode's analytic dζ/dp and df/dp of §5.8 (the eigenvalue sensitivity
//! yᴴ(∂A/∂p)x/(yᴴx), Wagner++'s periodicity chain included); ζ = −Re s/|s| and the damped
//! frequency Im s are those the sweep reports.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::evaluate::EvaluationError;
use super::onsets::{OnsetSweep, index_in_rotor, model_names};
use super::{Calibration, Target};
use crate::aero::AeroModel;
use crate::analysis::Analysis;
use crate::analysis::flutter_sweep::{FlutterSweep, FlutterSweepOutput, SweepRange, SweepUnit};
use crate::analysis::modes::RotorSpeedUnit;
use crate::control::RunControl;
use crate::validation::Validator;

/// Largest number of damping targets of one document.
pub const MAX_DAMPING_TARGETS: usize = 100;

/// A measured damping ratio of a named mode at a rotor speed under an aerodynamic model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DampingTarget {
    /// The tracked mode's name at this point (F1, L1, T1, …).
    pub mode: String,
    pub rotor_speed: f64,
    pub rotor_speed_unit: RotorSpeedUnit,
    /// A model the `flutter_sweep` section runs.
    pub aero_model: AeroModel,
    /// 0 … N_b − 1 (default 0, the collective).
    #[serde(default)]
    pub inter_blade_phase_index: u32,
    /// ζ = −Re s/|s|, a fraction of critical (0.02 is 2 %) in (−1, 1), not zero: the
    /// residual is relative to it.
    pub damping_ratio: f64,
    /// Weight of the relative residual (default 1).
    #[serde(default = "super::one")]
    pub weight: f64,
}

impl DampingTarget {
    /// E.g. "ζ of F1 at 100 percent_nominal under wagner, n = 0".
    pub fn label(&self) -> String {
        format!(
            "ζ of {} at {} {} under {}, n = {}",
            self.mode,
            self.rotor_speed,
            unit_name(self.rotor_speed_unit),
            self.aero_model.name(),
            self.inter_blade_phase_index
        )
    }
}

pub(super) fn unit_name(unit: RotorSpeedUnit) -> String {
    serde_json::to_value(unit)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// One aeroelastic root of a target at a set of values, and (when asked) its derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroRoot {
    /// Damped frequency Im s [rad/s].
    pub frequency_rad_s: f64,
    pub damping_ratio: f64,
    /// Per variable, d(frequency [rad/s])/d(value); empty when not asked.
    pub d_frequency_rad_s: Vec<f64>,
    /// Per variable, dζ/d(value); empty when not asked.
    pub d_damping_ratio: Vec<f64>,
}

/// The roots of the aeroelastic targets at one set of values.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroEvaluation {
    /// Per frequency target, its root (`None` for an in-vacuo target).
    pub frequencies: Vec<Option<AeroRoot>>,
    /// Per damping target, its root.
    pub damping: Vec<AeroRoot>,
}

/// Which target a root is read for.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Of {
    Frequency(usize),
    Damping(usize),
}

/// A root to read: the target, its mode, speed [rad/s], model and index.
struct Request<'a> {
    of: Of,
    mode: &'a str,
    rotor_speed_rad_s: f64,
    aero_model: AeroModel,
    index: u32,
}

impl Target {
    /// The inter-blade phase index of a target under a model (default 0).
    pub fn phase_index(&self) -> u32 {
        self.inter_blade_phase_index.unwrap_or(0)
    }
}

impl Calibration {
    fn aero_requests(&self) -> Vec<Request<'_>> {
        let frequency = self.targets.iter().enumerate().filter_map(|(i, t)| {
            t.aero_model.map(|m| Request {
                of: Of::Frequency(i),
                mode: &t.mode,
                rotor_speed_rad_s: self.rotor_speed_rad_s(t),
                aero_model: m,
                index: t.phase_index(),
            })
        });
        let damping = self
            .damping_targets
            .iter()
            .enumerate()
            .map(|(j, t)| Request {
                of: Of::Damping(j),
                mode: &t.mode,
                rotor_speed_rad_s: self.speed_rad_s(t.rotor_speed, t.rotor_speed_unit),
                aero_model: t.aero_model,
                index: t.inter_blade_phase_index,
            });
        frequency.chain(damping).collect()
    }

    /// Whether any target is read under an aerodynamic model.
    pub fn has_aero_targets(&self) -> bool {
        !self.damping_targets.is_empty() || self.targets.iter().any(|t| t.aero_model.is_some())
    }

    /// The distinct rotor speeds of the aeroelastic targets, increasing [rad/s].
    pub fn aero_speeds_rad_s(&self) -> Vec<f64> {
        let mut speeds: Vec<f64> = self
            .aero_requests()
            .iter()
            .map(|r| r.rotor_speed_rad_s)
            .collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        speeds
    }

    /// The indices the aeroelastic targets name (increasing).
    pub(super) fn aero_phases(&self) -> Vec<u32> {
        let mut n: Vec<u32> = self.aero_requests().iter().map(|r| r.index).collect();
        n.sort_unstable();
        n.dedup();
        n
    }

    /// The one-point flutter sweep of the section at `omega_rad_s` under the models and at the
    /// indices of the aeroelastic targets at that speed.
    pub fn point_sweep(
        &self,
        section: &OnsetSweep,
        values: &[f64],
        derivatives: bool,
        omega_rad_s: f64,
    ) -> Result<FlutterSweep, String> {
        let here: Vec<Request> = self
            .aero_requests()
            .into_iter()
            .filter(|r| r.rotor_speed_rad_s == omega_rad_s)
            .collect();
        let mut models: Vec<AeroModel> = Vec::new();
        for m in AeroModel::ALL {
            if here.iter().any(|r| r.aero_model == m) {
                models.push(m);
            }
        }
        let mut phases: Vec<u32> = here.iter().map(|r| r.index).collect();
        phases.sort_unstable();
        phases.dedup();
        let mut sweep = self.onset_sweep(section, values, derivatives)?;
        sweep.sweep = SweepRange {
            unit: SweepUnit::RadS,
            from: omega_rad_s,
            to: omega_rad_s,
            count: 1,
        };
        sweep.aero_models = Some(models);
        sweep.blade_phases = Some(phases);
        sweep.discretisation_check = false;
        Ok(sweep)
    }

    /// The targets and damping targets under a model (pointers `/targets/i/...` and
    /// `/damping_targets/j/...`); the section's own fields are checked with the onset targets.
    pub(super) fn validate_aero_targets(&self, v: &mut Validator) {
        if self.damping_targets.len() > MAX_DAMPING_TARGETS {
            v.error(
                "damping_targets",
                format!("at most {MAX_DAMPING_TARGETS} damping targets"),
            );
        }
        let section = self.flutter_sweep.as_ref();
        let sweep = section.and_then(|s| self.onset_sweep(s, &self.start_values(), false).ok());
        let check = |v: &mut Validator, model: AeroModel, index: u32, speed_rad_s: f64| {
            let (Some(section), Some(sweep)) = (section, sweep.as_ref()) else {
                v.error(
                    "aero_model",
                    "a target under an aerodynamic model is read on the flutter_sweep \
                     section's rotor: give the section",
                );
                return;
            };
            let models = sweep.models();
            if !models.contains(&model) {
                v.error(
                    "aero_model",
                    format!(
                        "'{}' is not among the flutter_sweep section's models ({})",
                        model.name(),
                        model_names(&models)
                    ),
                );
            }
            index_in_rotor(index, section.rotor.blade_count, v);
            let values = sweep.values();
            let (first, last) = (
                values.first().copied().unwrap_or(f64::NAN),
                values.last().copied().unwrap_or(f64::NAN),
            );
            if speed_rad_s.is_finite() && !(first <= speed_rad_s && speed_rad_s <= last) {
                v.error(
                    "rotor_speed",
                    format!(
                        "{speed_rad_s:.6} rad/s lies outside the flutter_sweep section's range \
                         ({first:.6} to {last:.6} rad/s)"
                    ),
                );
            }
        };
        v.at("targets", |v| {
            for (i, t) in self.targets.iter().enumerate() {
                v.at(i, |v| match t.aero_model {
                    Some(m) => check(v, m, t.phase_index(), self.rotor_speed_rad_s(t)),
                    None if t.inter_blade_phase_index.is_some() => v.error(
                        "inter_blade_phase_index",
                        "an in-vacuo target has no inter-blade phase: give aero_model too",
                    ),
                    None => {}
                });
            }
        });
        v.at("damping_targets", |v| {
            for (j, t) in self.damping_targets.iter().enumerate() {
                v.at(j, |v| {
                    self.validate_mode_name(&t.mode, v);
                    v.non_negative("rotor_speed", t.rotor_speed);
                    if t.rotor_speed_unit == RotorSpeedUnit::PercentNominal
                        && self.nominal_rad_s().is_none()
                    {
                        v.error(
                            "rotor_speed_unit",
                            "per-cent rotor speeds need nominal_rpm or nominal_rad_s",
                        );
                    }
                    if v.finite("damping_ratio", t.damping_ratio)
                        && !(t.damping_ratio != 0.0 && t.damping_ratio.abs() < 1.0)
                    {
                        v.error(
                            "damping_ratio",
                            "must be a fraction of critical in (-1, 1) other than 0 (the \
                             residual is relative to it; a zero damping is an onset target)",
                        );
                    }
                    v.positive("weight", t.weight);
                    check(
                        v,
                        t.aero_model,
                        t.inter_blade_phase_index,
                        self.speed_rad_s(t.rotor_speed, t.rotor_speed_unit),
                    );
                    let speed = self.speed_rad_s(t.rotor_speed, t.rotor_speed_unit);
                    if self.damping_targets[..j].iter().any(|o| {
                        o.mode == t.mode
                            && o.aero_model == t.aero_model
                            && o.inter_blade_phase_index == t.inter_blade_phase_index
                            && self.speed_rad_s(o.rotor_speed, o.rotor_speed_unit) == speed
                    }) {
                        v.error(
                            "mode",
                            "this mode's damping at this rotor speed, model and index is a \
                             target twice",
                        );
                    }
                })
            }
        });
    }
}

/// The aeroelastic targets' roots at `values` and, with `jacobian`, their derivatives. A
/// target whose mode the point does not have, or has without a confident identification or a
/// derivative, fails the evaluation naming it.
pub fn evaluate_aero(
    document: &Calibration,
    values: &[f64],
    jacobian: bool,
    control: &RunControl,
) -> Result<AeroEvaluation, EvaluationError> {
    let mut frequencies = vec![None; document.targets.len()];
    let mut damping = Vec::with_capacity(document.damping_targets.len());
    let requests = document.aero_requests();
    let Some(section) = document
        .flutter_sweep
        .as_ref()
        .filter(|_| !requests.is_empty())
    else {
        return Ok(AeroEvaluation {
            frequencies,
            damping,
        });
    };
    let quiet = |_: u64, _: u64| {};
    let mut damping_roots: Vec<Option<AeroRoot>> = vec![None; document.damping_targets.len()];
    for omega in document.aero_speeds_rad_s() {
        control.checkpoint()?;
        let sweep = document
            .point_sweep(section, values, jacobian, omega)
            .map_err(EvaluationError::Model)?;
        let output: FlutterSweepOutput = sweep.run(&control.with_progress(&quiet))?;
        for r in requests.iter().filter(|r| r.rotor_speed_rad_s == omega) {
            let failed = |message: String| match r.of {
                Of::Frequency(index) => EvaluationError::Target { index, message },
                Of::Damping(index) => EvaluationError::Damping { index, message },
            };
            let root = root_of(&output, r, values.len(), jacobian).map_err(failed)?;
            match r.of {
                Of::Frequency(i) => frequencies[i] = Some(root),
                Of::Damping(j) => damping_roots[j] = Some(root),
            }
        }
    }
    for (j, root) in damping_roots.into_iter().enumerate() {
        damping.push(root.ok_or_else(|| EvaluationError::Damping {
            index: j,
            message: "its rotor speed was not solved".into(),
        })?);
    }
    Ok(AeroEvaluation {
        frequencies,
        damping,
    })
}

/// The root of `r` in a point sweep's output.
fn root_of(
    output: &FlutterSweepOutput,
    r: &Request,
    variable_count: usize,
    jacobian: bool,
) -> Result<AeroRoot, String> {
    let result = output
        .results
        .iter()
        .find(|m| {
            m.aero_model == r.aero_model && m.blade_phase.as_ref().map(|p| p.index) == Some(r.index)
        })
        .ok_or_else(|| {
            format!(
                "the sweep has no {} result at n = {}",
                r.aero_model.name(),
                r.index
            )
        })?;
    let point = result
        .points
        .first()
        .ok_or_else(|| "the sweep has no point at this rotor speed".to_string())?;
    let Some(mode) = point.modes.iter().find(|m| m.name == r.mode) else {
        let named: Vec<&str> = point.modes.iter().map(|m| m.name.as_str()).collect();
        return Err(format!(
            "no tracked mode named '{}' at this rotor speed under {} at n = {} (the tracked \
             modes: {})",
            r.mode,
            r.aero_model.name(),
            r.index,
            named.join(", ")
        ));
    };
    if mode.low_confidence {
        return Err(format!(
            "the mode is not tracked with confidence at this rotor speed (confidence {:.2})",
            mode.tracking_confidence
        ));
    }
    if mode.frequency_hz <= 0.0 {
        return Err("the mode's root is real here (no damped frequency)".into());
    }
    let (mut d_frequency_rad_s, mut d_damping_ratio) = (Vec::new(), Vec::new());
    if jacobian {
        let rows = mode.sensitivities.as_ref().and_then(|s| {
            s.iter()
                .map(|e| Some((2.0 * PI * e.d_frequency_hz?, e.d_damping_ratio?)))
                .collect::<Option<Vec<_>>>()
        });
        let Some(rows) = rows.filter(|r| r.len() == variable_count) else {
            return Err(
                "the mode has no derivative with respect to every variable here (a repeated \
                 root or a veering mode: the sweep's warnings say why)"
                    .into(),
            );
        };
        (d_frequency_rad_s, d_damping_ratio) = rows.into_iter().unzip();
    }
    Ok(AeroRoot {
        frequency_rad_s: 2.0 * PI * mode.frequency_hz,
        damping_ratio: mode.damping_ratio,
        d_frequency_rad_s,
        d_damping_ratio,
    })
}
