//! Onset targets of a calibration: the rotor and sweep they are found in (`flutter_sweep`),
//! which onset each names, and their values and derivatives at a set of variable values
//! (docs/MODEL.md §5.10).
//!
//! An onset target is found by running the `flutter_sweep` the section describes on the blade
//! at the variables' values, with the variables as the sweep's `design_variables`, so that
//! the onset's derivatives are the analytic onset sensitivities of docs/MODEL.md §5.8
//! (crate::analysis::sweep_sensitivities). The onset is identified by its aerodynamic model,
//! inter-blade phase index, kind and, when given, the work table's coupling at the onset
//! (`coupled_with`), never by the onset's mode name: the first onset in increasing rotor speed
//! that matches is the target's.

use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use super::Calibration;
use super::evaluate::{EvaluationError, blade_at};
use crate::aero::{AeroModel, LoadComponents};
use crate::aeroelastic::classification::InstabilityKind;
use crate::analysis::Analysis;
use crate::analysis::definitions::Rotor;
use crate::analysis::design_variables::DesignVariable;
use crate::analysis::flutter_sweep::{
    FlutterSweep, FlutterSweepOutput, OnsetRecord, PeriodicitySettings, SweepRange, SweepUnit,
};
use crate::analysis::section_input::default_density_kg_m3;
use crate::control::RunControl;
use crate::validation::Validator;

/// Largest number of onset targets of one document.
pub const MAX_ONSET_TARGETS: usize = 20;

/// The rotor an onset target's sweep runs: a flutter sweep's `rotor` without its blade (the
/// calibration's blade at the variables' values is its blade).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepRotor {
    pub blade_count: u32,
    /// Nominal rotor speed [rad/s] (give this or `nominal_rotor_speed_rpm`): the onsets'
    /// `percent_nominal` is of it.
    pub nominal_rotor_speed_rad_s: Option<f64>,
    pub nominal_rotor_speed_rpm: Option<f64>,
    /// Collective pitch of the sweep at the blade's zero-twist reference [deg].
    #[serde(default)]
    pub collective_deg: f64,
    #[serde(default = "default_density_kg_m3")]
    pub density_kg_m3: f64,
    /// Axial climb speed, 0 in hover [m/s].
    #[serde(default)]
    pub climb_speed_m_s: f64,
}

fn default_true() -> bool {
    true
}

/// The flutter sweep the onset targets are found in: the fields of a `flutter_sweep`
/// document with the same meanings and defaults, its rotor's blade the calibration's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct OnsetSweep {
    pub rotor: SweepRotor,
    /// A rotor-speed range (`percent_nominal`, `rad_s` or `rpm`).
    pub sweep: SweepRange,
    /// As a flutter sweep's (default the paper's three; Loewy's added with Wagner++).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aero_models: Option<Vec<AeroModel>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strip_count: Option<usize>,
    /// As a flutter sweep's (default on: the onsets are the refined ones, the derivatives
    /// those of the sweep's own discretisation).
    #[serde(default = "default_true")]
    pub discretisation_check: bool,
    #[serde(default)]
    pub damping_threshold: f64,
    #[serde(default)]
    pub loads: LoadComponents,
    #[serde(default)]
    pub periodicity: PeriodicitySettings,
    /// Default: the indices the onset targets name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blade_phases: Option<Vec<u32>>,
}

/// The kind of onset a target names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum OnsetKind {
    Flutter,
    Divergence,
}

impl OnsetKind {
    fn matches(self, kind: InstabilityKind) -> bool {
        matches!(
            (self, kind),
            (Self::Flutter, InstabilityKind::Flutter)
                | (Self::Divergence, InstabilityKind::Divergence)
        )
    }

    fn name(self) -> &'static str {
        match self {
            Self::Flutter => "flutter",
            Self::Divergence => "divergence",
        }
    }
}

/// A required onset: the rotor speed, in per cent of the sweep rotor's nominal speed, where
/// the first onset of this model, index, kind (and coupling) is to lie.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct OnsetTarget {
    pub aero_model: AeroModel,
    pub inter_blade_phase_index: u32,
    pub kind: OnsetKind,
    /// The work table's coupling at the onset (`coupled_with`, e.g. "F2-T1" in either order,
    /// or one mode): only an onset with this coupling is the target's. Absent: any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coupling: Option<String>,
    pub percent_nominal: f64,
    /// Weight of the relative residual (default 1).
    #[serde(default = "super::one")]
    pub weight: f64,
}

impl OnsetTarget {
    /// E.g. "wagner flutter F2-T1 at n = 0".
    pub fn label(&self) -> String {
        let coupling = self
            .coupling
            .as_ref()
            .map_or(String::new(), |c| format!(" {c}"));
        format!(
            "{} {}{coupling} at n = {}",
            self.aero_model.name(),
            self.kind.name(),
            self.inter_blade_phase_index
        )
    }

    fn matches(&self, o: &OnsetRecord) -> bool {
        o.aero_model == self.aero_model
            && o.blade_phase.as_ref().map(|p| p.index) == Some(self.inter_blade_phase_index)
            && self.kind.matches(o.kind)
            && self
                .coupling
                .as_deref()
                .is_none_or(|c| same_coupling(c, &o.coupled_with))
    }
}

/// Whether two coupling names ("F2-T1", "T1-F2", "T1") name the same modes.
fn same_coupling(a: &str, b: &str) -> bool {
    let modes = |s: &str| {
        let mut m: Vec<String> = s.split('-').map(|p| p.trim().to_string()).collect();
        m.sort();
        m
    };
    modes(a) == modes(b)
}

/// The onset found for a target.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundOnset {
    pub percent_nominal: f64,
    pub frequency_hz: f64,
    pub mode: String,
    pub coupled_with: String,
}

/// The onset targets' values at one set of variable values, and (when asked) their
/// derivatives d(percent of nominal)/d(value).
#[derive(Debug, Clone)]
pub struct OnsetEvaluation {
    pub onsets: Vec<FoundOnset>,
    pub jacobian: Vec<Vec<f64>>,
}

impl Calibration {
    /// The flutter sweep of the onset targets on the blade at `values`; with `derivatives`,
    /// the variables are the sweep's design variables at `values` (their sensitivities are
    /// the Jacobian's rows), otherwise they are written into the blade.
    pub fn onset_sweep(
        &self,
        section: &OnsetSweep,
        values: &[f64],
        derivatives: bool,
    ) -> Result<FlutterSweep, String> {
        let variables = self.design_variables();
        let (blade, design_variables) = if derivatives {
            let at: Vec<DesignVariable> = variables
                .iter()
                .zip(values)
                .map(|(dv, &x)| DesignVariable {
                    value: Some(x),
                    ..dv.clone()
                })
                .collect();
            (self.blade.clone(), Some(at))
        } else {
            (blade_at(&self.blade, &variables, values)?, None)
        };
        let r = &section.rotor;
        Ok(FlutterSweep {
            rotor: Some(Rotor {
                blade,
                blade_count: r.blade_count,
                nominal_rotor_speed_rad_s: r.nominal_rotor_speed_rad_s,
                nominal_rotor_speed_rpm: r.nominal_rotor_speed_rpm,
                collective_deg: r.collective_deg,
                density_kg_m3: r.density_kg_m3,
                climb_speed_m_s: r.climb_speed_m_s,
            }),
            blade: None,
            density_kg_m3: None,
            pitch_deg: None,
            sweep: section.sweep.clone(),
            aero_models: section.aero_models.clone(),
            strip_count: section.strip_count,
            discretisation_check: section.discretisation_check,
            damping_threshold: section.damping_threshold,
            loads: section.loads,
            periodicity: section.periodicity,
            solver: Default::default(),
            aerodynamic_roots: Default::default(),
            blade_phases: Some(self.onset_phases(section)),
            design_variables,
        })
    }

    /// The indices swept: the section's, or those the onset targets name (increasing), or
    /// without onset targets those the targets under a model name.
    fn onset_phases(&self, section: &OnsetSweep) -> Vec<u32> {
        section.blade_phases.clone().unwrap_or_else(|| {
            if self.onset_targets.is_empty() {
                // an index beyond the rotor's is refused at its target
                let mut n = self.aero_phases();
                n.retain(|&n| n < section.rotor.blade_count);
                return n;
            }
            let mut n: Vec<u32> = self
                .onset_targets
                .iter()
                .map(|t| t.inter_blade_phase_index)
                .collect();
            n.sort_unstable();
            n.dedup();
            n
        })
    }

    /// The calibrated blade's flutter sweep as a document ready to run.
    pub fn onset_sweep_document(&self, blade: &Value, section: &OnsetSweep) -> Value {
        let mut rotor = serde_json::to_value(&section.rotor).unwrap_or_else(|_| json!({}));
        rotor["blade"] = blade.clone();
        let mut d = json!({
            "analysis": "flutter_sweep",
            "rotor": rotor,
            "sweep": section.sweep,
            "discretisation_check": section.discretisation_check,
            "damping_threshold": section.damping_threshold,
            "loads": section.loads,
            "periodicity": section.periodicity,
            "blade_phases": self.onset_phases(section),
        });
        if let Some(m) = &section.aero_models {
            d["aero_models"] = json!(m);
        }
        if let Some(s) = section.strip_count {
            d["strip_count"] = json!(s);
        }
        d
    }

    /// The onset targets and the sweep section (pointers `/onset_targets/i/...` and
    /// `/flutter_sweep/...`).
    pub(super) fn validate_onsets(&self, v: &mut Validator) {
        if self.onset_targets.len() > MAX_ONSET_TARGETS {
            v.error(
                "onset_targets",
                format!("at most {MAX_ONSET_TARGETS} onset targets"),
            );
        }
        let Some(section) = &self.flutter_sweep else {
            if !self.onset_targets.is_empty() {
                v.error(
                    "flutter_sweep",
                    "onset targets need the flutter_sweep they are found in",
                );
            }
            return;
        };
        if self.onset_targets.is_empty() && !self.has_aero_targets() {
            v.error(
                "flutter_sweep",
                "is only used by onset_targets and targets under an aero_model: give them or \
                 leave it out",
            );
        }
        if section.sweep.unit == SweepUnit::MS {
            v.at("flutter_sweep", |v| {
                v.at("sweep", |v| {
                    v.error("unit", "an onset target's sweep is a rotor-speed sweep")
                })
            });
        }
        // The sweep's own checks at their pointers under /flutter_sweep; the blade is the
        // calibration's, checked at /blade.
        match self.onset_sweep(section, &self.start_values(), false) {
            Ok(sweep) => {
                let mut inner = Validator::at_root("/flutter_sweep");
                sweep.validate(&mut inner);
                if let Err(errors) = inner.finish() {
                    v.extend(crate::validation::ValidationErrors(
                        errors
                            .0
                            .into_iter()
                            .filter(|e| !e.pointer.starts_with("/flutter_sweep/rotor/blade"))
                            .collect(),
                    ));
                }
                let models = sweep.models();
                let phases = sweep.blade_phases();
                let (from, to) = percent_range(&sweep);
                v.at("onset_targets", |v| {
                    for (i, t) in self.onset_targets.iter().enumerate() {
                        v.at(i, |v| {
                            self.validate_onset_target(t, &models, &phases, section, (from, to), v)
                        });
                    }
                });
            }
            Err(e) => v.error("flutter_sweep", e),
        }
    }

    fn validate_onset_target(
        &self,
        t: &OnsetTarget,
        models: &[AeroModel],
        phases: &[u32],
        section: &OnsetSweep,
        (from, to): (f64, f64),
        v: &mut Validator,
    ) {
        if !models.contains(&t.aero_model) {
            v.error(
                "aero_model",
                format!(
                    "'{}' is not among the sweep's models ({})",
                    t.aero_model.name(),
                    model_names(models)
                ),
            );
        }
        if index_in_rotor(t.inter_blade_phase_index, section.rotor.blade_count, v)
            && !phases.contains(&t.inter_blade_phase_index)
        {
            v.error(
                "inter_blade_phase_index",
                "is not among the sweep's blade_phases",
            );
        }
        if let Some(c) = &t.coupling {
            let valid = !c.is_empty()
                && c.len() <= 64
                && c.split('-').all(|m| {
                    m.strip_prefix(['F', 'L', 'T'])
                        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
                });
            if !valid {
                v.error(
                    "coupling",
                    "must name one mode or two joined by '-' as the work table does (F2-T1, T1)",
                );
            }
        }
        v.positive("percent_nominal", t.percent_nominal);
        if t.percent_nominal.is_finite() && !(from < t.percent_nominal && t.percent_nominal <= to) {
            v.error(
                "percent_nominal",
                format!(
                    "lies outside the sweep's range ({from:.6} to {to:.6} % of nominal): an \
                     onset there is never found"
                ),
            );
        }
        v.positive("weight", t.weight);
        if self
            .onset_targets
            .iter()
            .take_while(|o| !std::ptr::eq(*o, t))
            .any(|o| {
                o.aero_model == t.aero_model
                    && o.inter_blade_phase_index == t.inter_blade_phase_index
                    && o.kind == t.kind
                    && o.coupling == t.coupling
            })
        {
            v.error("kind", "this onset is a target twice");
        }
    }

    /// The start values of the variables.
    pub(super) fn start_values(&self) -> Vec<f64> {
        self.design_variables()
            .iter()
            .map(DesignVariable::value)
            .collect()
    }
}

/// The sweep's first and last values in per cent of nominal.
fn percent_range(sweep: &FlutterSweep) -> (f64, f64) {
    let nominal = sweep
        .rotor
        .as_ref()
        .map_or(f64::NAN, Rotor::nominal_rotor_speed);
    let values = sweep.values();
    let first = values.first().copied().unwrap_or(f64::NAN);
    let last = values.last().copied().unwrap_or(f64::NAN);
    (100.0 * first / nominal, 100.0 * last / nominal)
}

/// The onset targets' values at `values` and, with `jacobian`, their derivatives. A target
/// whose onset the sweep does not find, or whose onset has no derivative, is a failed
/// evaluation naming it ([`EvaluationError::Onset`]).
pub fn evaluate_onsets(
    document: &Calibration,
    values: &[f64],
    jacobian: bool,
    control: &RunControl,
) -> Result<OnsetEvaluation, EvaluationError> {
    let targets = &document.onset_targets;
    let Some(section) = &document.flutter_sweep else {
        return Ok(OnsetEvaluation {
            onsets: Vec::new(),
            jacobian: Vec::new(),
        });
    };
    if targets.is_empty() {
        return Ok(OnsetEvaluation {
            onsets: Vec::new(),
            jacobian: Vec::new(),
        });
    }
    let sweep = document
        .onset_sweep(section, values, jacobian)
        .map_err(EvaluationError::Model)?;
    let quiet = |_: u64, _: u64| {};
    let output: FlutterSweepOutput = sweep.run(&control.with_progress(&quiet))?;
    let mut onsets = Vec::with_capacity(targets.len());
    let mut rows = Vec::with_capacity(targets.len());
    for (i, t) in targets.iter().enumerate() {
        let Some(o) = output.onsets.iter().find(|o| t.matches(o)) else {
            let same_kind: Vec<String> = output
                .onsets
                .iter()
                .filter(|o| {
                    o.aero_model == t.aero_model
                        && o.blade_phase.as_ref().map(|p| p.index)
                            == Some(t.inter_blade_phase_index)
                        && t.kind.matches(o.kind)
                })
                .map(|o| {
                    format!(
                        "{} at {:.2} %",
                        o.coupled_with,
                        o.percent_nominal.unwrap_or(f64::NAN)
                    )
                })
                .collect();
            return Err(EvaluationError::Onset {
                index: i,
                message: if same_kind.is_empty() {
                    "the sweep has no such onset".into()
                } else {
                    format!(
                        "the sweep has no onset of this coupling; those of this model, index \
                         and kind: {}",
                        same_kind.join(", ")
                    )
                },
            });
        };
        let Some(percent) = o.percent_nominal else {
            return Err(EvaluationError::Onset {
                index: i,
                message: "the onset has no per cent of nominal".into(),
            });
        };
        if o.from_sweep_start {
            return Err(EvaluationError::Onset {
                index: i,
                message: "the onset lies at or below the sweep's first point".into(),
            });
        }
        if jacobian {
            let row: Option<Vec<f64>> = o
                .sensitivities
                .as_ref()
                .and_then(|s| s.iter().map(|e| e.d_percent_nominal).collect());
            let Some(row) = row.filter(|r| r.len() == values.len()) else {
                return Err(EvaluationError::Onset {
                    index: i,
                    message: "the onset has no derivative with respect to every variable \
                              (the sweep's warnings say why)"
                        .into(),
                });
            };
            rows.push(row);
        }
        onsets.push(FoundOnset {
            percent_nominal: percent,
            frequency_hz: o.frequency_hz,
            mode: o.mode.clone(),
            coupled_with: o.coupled_with.clone(),
        });
    }
    Ok(OnsetEvaluation {
        onsets,
        jacobian: rows,
    })
}

/// The models' names, for a message that lists them.
pub(super) fn model_names(models: &[AeroModel]) -> String {
    models
        .iter()
        .map(|m| m.name())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether a target's inter-blade phase `index` is one of a rotor of `blade_count` blades'; an
/// error at `inter_blade_phase_index` otherwise.
pub(super) fn index_in_rotor(index: u32, blade_count: u32, v: &mut Validator) -> bool {
    let in_rotor = index < blade_count;
    if !in_rotor {
        v.error(
            "inter_blade_phase_index",
            format!(
                "a rotor of {} blades has the indices 0 to {}",
                blade_count,
                blade_count.saturating_sub(1)
            ),
        );
    }
    in_rotor
}
