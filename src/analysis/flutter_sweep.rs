//! `flutter_sweep`: the product's main analysis. The linear aeroelastic system of a rotor blade
//! (or a typical section or wing) is solved at every point of a rotor-speed (or airspeed)
//! sweep for each requested aerodynamic model; modes are tracked; flutter onsets and offsets
//! are refined by bisection (crate::aeroelastic).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::csv::{CsvTable, number};
use super::definitions::Rotor;
use super::section_input::SEA_LEVEL_DENSITY_KG_M3;
use super::{Analysis, RunControl};
use crate::aero::{AeroModel, LoadComponents};
use crate::aeroelastic::setup::SweepParameter;
use crate::aeroelastic::sweep::{Crossing, CrossingKind, SweepResult, SweepSettings, run_sweep};
use crate::aeroelastic::tracking::LOW_CONFIDENCE;
use crate::aeroelastic::trim::{BladeProblem, Operation};
use crate::error::AnalysisError;
use crate::structure::BladeDefinition;
use crate::validation::Validator;

/// Unit of the sweep range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepUnit {
    /// Per cent of the rotor's nominal speed.
    PercentNominal,
    RadS,
    Rpm,
    /// Airspeed of a section or wing [m/s].
    MS,
}

/// `count` evenly spaced values from `from` to `to` in `unit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRange {
    pub unit: SweepUnit,
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

/// Wagner++ periodicity-factor iteration (MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PeriodicitySettings {
    /// Relative change of the mode's frequency that ends the iteration.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for PeriodicitySettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 25,
        }
    }
}

fn default_threshold() -> f64 {
    0.0
}

/// The `flutter_sweep` document: a `rotor` (rotor-speed sweep) or a `blade` in an airstream
/// (a typical section or a clamped wing: airspeed sweep).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlutterSweep {
    pub rotor: Option<Rotor>,
    pub blade: Option<BladeDefinition>,
    /// Air density of an airstream sweep [kg/m³] (a rotor has its own).
    pub density_kg_m3: Option<f64>,
    /// Angle of attack of an airstream sweep at the blade's zero-twist reference [deg].
    pub pitch_deg: Option<f64>,
    pub sweep: SweepRange,
    /// Default: wagner, wagner_inflow and wagner_inflow_periodic for a rotor; wagner otherwise.
    pub aero_models: Option<Vec<AeroModel>>,
    /// Number of aerodynamic strips along the span; default 20 (1 for a typical section).
    pub strip_count: Option<usize>,
    /// Flutter is where a mode's damping ratio falls below this (default 0).
    #[serde(default = "default_threshold")]
    pub damping_threshold: f64,
    #[serde(default)]
    pub loads: LoadComponents,
    #[serde(default)]
    pub periodicity: PeriodicitySettings,
}

/// One structural mode at one sweep point.
#[derive(Debug, Clone, Serialize)]
pub struct ModeRecord {
    pub name: String,
    pub frequency_hz: f64,
    pub frequency_per_rev: Option<f64>,
    pub damping_ratio: f64,
    pub eigenvalue_real: f64,
    pub eigenvalue_imag: f64,
    /// Confidence of the join to the previous point, in [0, 1] (1 at the first point).
    pub tracking_confidence: f64,
    /// The join is below the confidence threshold: inspect this mode here.
    pub low_confidence: bool,
    /// Wagner++ only: the self-consistent periodicity factor and whether it converged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_factor: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_converged: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_iterations: Option<usize>,
}

/// An aerodynamic lag root (not a structural mode).
#[derive(Debug, Clone, Serialize)]
pub struct RootRecord {
    pub eigenvalue_real: f64,
    pub eigenvalue_imag: f64,
}

/// One sweep point for one aerodynamic model.
#[derive(Debug, Clone, Serialize)]
pub struct PointRecord {
    /// Sweep value: rotor speed [rad/s] or airspeed [m/s].
    pub value: f64,
    pub percent_nominal: Option<f64>,
    pub rotor_speed_rpm: Option<f64>,
    pub modes: Vec<ModeRecord>,
    pub aerodynamic_roots: Vec<RootRecord>,
}

/// All points of one aerodynamic model.
#[derive(Debug, Clone, Serialize)]
pub struct ModelResult {
    pub aero_model: AeroModel,
    pub label: &'static str,
    /// Size of the first-order system and the eigen-solves this model cost.
    pub system_dimension: usize,
    pub eigen_solves: usize,
    pub points: Vec<PointRecord>,
}

/// A mode's share in the unstable eigenvector.
#[derive(Debug, Clone, Serialize)]
pub struct Participation {
    pub mode: String,
    pub share: f64,
}

/// A refined flutter onset (or offset: re-stabilisation).
#[derive(Debug, Clone, Serialize)]
pub struct OnsetRecord {
    pub aero_model: AeroModel,
    pub mode: String,
    pub coupled_with: String,
    /// `rotor_speed` or `airspeed`.
    pub parameter: &'static str,
    /// Rotor speed [rad/s] or airspeed [m/s].
    pub value: f64,
    pub frequency_hz: f64,
    pub frequency_per_rev: Option<f64>,
    pub rotor_speed_rpm: Option<f64>,
    pub percent_nominal: Option<f64>,
    pub damping_threshold: f64,
    pub participation: Vec<Participation>,
    /// Width of the final bisection bracket and the bisections taken.
    pub bracket_width: f64,
    pub bisections: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_converged: Option<bool>,
}

/// The result of a `flutter_sweep` analysis.
#[derive(Debug, Clone, Serialize)]
pub struct FlutterSweepOutput {
    pub analysis: &'static str,
    pub parameter: &'static str,
    pub parameter_unit: &'static str,
    pub nominal_rotor_speed_rad_s: Option<f64>,
    pub aero_models: Vec<AeroModel>,
    /// Where a mode's damping falls below the threshold, in increasing parameter order.
    pub onsets: Vec<OnsetRecord>,
    /// Where it rises above it again.
    pub offsets: Vec<OnsetRecord>,
    pub results: Vec<ModelResult>,
    pub warnings: Vec<String>,
}

impl FlutterSweep {
    fn is_typical_section(&self) -> bool {
        matches!(self.blade, Some(BladeDefinition::TypicalSection(_)))
    }

    pub fn models(&self) -> Vec<AeroModel> {
        self.aero_models
            .clone()
            .unwrap_or_else(|| AeroModel::defaults(self.rotor.is_some()))
    }

    /// Aerodynamic strips along the span (the default when the document names none).
    pub fn strip_count(&self) -> usize {
        self.strip_count
            .unwrap_or(if self.is_typical_section() { 1 } else { 20 })
    }

    /// Sweep values in the parameter's SI unit (rad/s or m/s).
    pub fn values(&self) -> Vec<f64> {
        let r = &self.sweep;
        let nominal = self
            .rotor
            .as_ref()
            .map_or(f64::NAN, Rotor::nominal_rotor_speed);
        let to_si = |x: f64| match r.unit {
            SweepUnit::PercentNominal => x / 100.0 * nominal,
            SweepUnit::RadS | SweepUnit::MS => x,
            SweepUnit::Rpm => x * PI / 30.0,
        };
        if r.count == 1 {
            return vec![to_si(r.from)];
        }
        (0..r.count)
            .map(|i| to_si(r.from + (r.to - r.from) * i as f64 / (r.count - 1) as f64))
            .collect()
    }

    fn problem(&self) -> Result<BladeProblem, AnalysisError> {
        let (blade, operation) = match (&self.rotor, &self.blade) {
            (Some(rotor), None) => (
                rotor.blade.clone(),
                Operation::Rotor {
                    blade_count: rotor.blade_count,
                    nominal_rotor_speed_rad_s: rotor.nominal_rotor_speed(),
                    collective_rad: rotor.collective_deg.to_radians(),
                    density_kg_m3: rotor.density_kg_m3,
                    climb_speed_m_s: rotor.climb_speed_m_s,
                },
            ),
            (None, Some(blade)) => (
                blade.clone(),
                Operation::Airstream {
                    density_kg_m3: self.density_kg_m3.unwrap_or(SEA_LEVEL_DENSITY_KG_M3),
                    pitch_rad: self.pitch_deg.unwrap_or(0.0).to_radians(),
                },
            ),
            _ => {
                return Err(AnalysisError::numerical(
                    "give exactly one of rotor and blade",
                ));
            }
        };
        Ok(BladeProblem {
            blade,
            operation,
            strip_count: self.strip_count(),
            loads: self.loads,
        })
    }
}

impl Analysis for FlutterSweep {
    type Output = FlutterSweepOutput;

    fn validate(&self, v: &mut Validator) {
        match (&self.rotor, &self.blade) {
            (Some(rotor), None) => {
                v.at("rotor", |v| rotor.validate(v));
                if self.density_kg_m3.is_some() {
                    v.error("density_kg_m3", "a rotor carries its own density_kg_m3");
                }
                if self.pitch_deg.is_some() {
                    v.error("pitch_deg", "a rotor's pitch is its collective_deg");
                }
            }
            (None, Some(blade)) => {
                v.at("blade", |v| blade.validate(v));
                if let Some(d) = self.density_kg_m3 {
                    v.positive("density_kg_m3", d);
                }
                if let Some(p) = self.pitch_deg {
                    v.in_range("pitch_deg", p, -20.0, 20.0);
                }
            }
            (Some(_), Some(_)) => v.error(
                "blade",
                "give either rotor (rotor-speed sweep) or blade (airspeed sweep), not both",
            ),
            (None, None) => v.error(
                "rotor",
                "give rotor (rotor-speed sweep) or blade (airspeed sweep)",
            ),
        }
        let is_rotor = self.rotor.is_some();
        v.at("sweep", |v| {
            let r = &self.sweep;
            let rotor_unit = !matches!(r.unit, SweepUnit::MS);
            if is_rotor != rotor_unit {
                v.error(
                    "unit",
                    if is_rotor {
                        "a rotor sweeps rotor speed: percent_nominal, rad_s or rpm"
                    } else {
                        "an airstream sweep is in m_s"
                    },
                );
            }
            v.positive("from", r.from);
            v.positive("to", r.to);
            if r.from.is_finite() && r.to.is_finite() && r.to <= r.from && r.count > 1 {
                v.error("to", "must be greater than from");
            }
            if !(2..=2001).contains(&r.count) {
                v.error("count", "must lie in [2, 2001]");
            }
        });
        if let Some(models) = &self.aero_models {
            v.at("aero_models", |v| {
                if models.is_empty() {
                    v.error("", "needs at least one model");
                }
                for (i, m) in models.iter().enumerate() {
                    if m.has_inflow() && !is_rotor {
                        v.error(
                            &i.to_string(),
                            format!(
                                "'{}' needs a rotor: an airstream has no rotor inflow",
                                m.name()
                            ),
                        );
                    }
                    if models[..i].contains(m) {
                        v.error(&i.to_string(), "is listed twice");
                    }
                }
            });
        }
        if let Some(n) = self.strip_count
            && !(1..=200).contains(&n)
        {
            v.error("strip_count", "must lie in [1, 200]");
        }
        v.in_range("damping_threshold", self.damping_threshold, -0.5, 0.5);
        v.at("periodicity", |v| {
            v.in_range("tolerance", self.periodicity.tolerance, 1e-12, 1e-2);
            if !(1..=200).contains(&self.periodicity.max_iterations) {
                v.error("max_iterations", "must lie in [1, 200]");
            }
        });
    }

    fn point_count(&self) -> u64 {
        self.sweep.count.saturating_mul(self.models().len()) as u64
    }

    fn run(&self, control: &RunControl) -> Result<FlutterSweepOutput, AnalysisError> {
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
        };
        let result = run_sweep(&problem, &settings, control)?;
        Ok(output(&result, self.damping_threshold))
    }
}

fn output(result: &SweepResult, damping_threshold: f64) -> FlutterSweepOutput {
    let nominal = match result.parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => Some(nominal_rad_s),
        SweepParameter::Airspeed => None,
    };
    let rpm = |w: f64| w * 30.0 / PI;
    let percent = |w: f64| nominal.map(|n| 100.0 * w / n);
    let mut warnings = Vec::new();
    let results: Vec<ModelResult> = result
        .models
        .iter()
        .map(|sweep| {
            let mut low = 0;
            let mut unconverged = 0;
            let points = sweep
                .points
                .iter()
                .map(|p| PointRecord {
                    value: p.value,
                    percent_nominal: percent(p.value).filter(|_| p.rotor_speed_rad_s.is_some()),
                    rotor_speed_rpm: p.rotor_speed_rad_s.map(rpm),
                    modes: p
                        .modes
                        .iter()
                        .map(|m| {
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
                            }
                        })
                        .collect(),
                    aerodynamic_roots: p
                        .aero_roots
                        .iter()
                        .map(|r| RootRecord {
                            eigenvalue_real: r.re,
                            eigenvalue_imag: r.im,
                        })
                        .collect(),
                })
                .collect();
            if low > 0 {
                warnings.push(format!(
                    "{}: {low} mode joins below tracking confidence {LOW_CONFIDENCE} (flagged low_confidence)",
                    sweep.model.name()
                ));
            }
            if unconverged > 0 {
                warnings.push(format!(
                    "{}: the periodicity factor did not converge for {unconverged} mode-points",
                    sweep.model.name()
                ));
            }
            ModelResult {
                aero_model: sweep.model,
                label: sweep.model.paper_label(),
                system_dimension: sweep.system_dimension,
                eigen_solves: sweep.eigen_solves,
                points,
            }
        })
        .collect();
    let record = |c: &Crossing| OnsetRecord {
        aero_model: c.model,
        mode: c.mode.clone(),
        coupled_with: c.coupled_with.clone(),
        parameter: result.parameter.name(),
        value: c.value,
        frequency_hz: c.eigenvalue.im / (2.0 * PI),
        frequency_per_rev: c.rotor_speed_rad_s.map(|w| c.eigenvalue.im / w),
        rotor_speed_rpm: c.rotor_speed_rad_s.map(rpm),
        percent_nominal: c.rotor_speed_rad_s.and_then(percent),
        damping_threshold,
        participation: c
            .participation
            .iter()
            .map(|(mode, share)| Participation {
                mode: mode.clone(),
                share: *share,
            })
            .collect(),
        bracket_width: c.bracket_width,
        bisections: c.bisections,
        periodicity_converged: c.periodicity_converged,
    };
    FlutterSweepOutput {
        analysis: "flutter_sweep",
        parameter: result.parameter.name(),
        parameter_unit: match result.parameter {
            SweepParameter::RotorSpeed { .. } => "rad/s",
            SweepParameter::Airspeed => "m/s",
        },
        nominal_rotor_speed_rad_s: nominal,
        aero_models: result.models.iter().map(|m| m.model).collect(),
        onsets: result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
            .map(record)
            .collect(),
        offsets: result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Offset)
            .map(record)
            .collect(),
        results,
        warnings,
    }
}

/// The CSV header of the output contract (issue 4).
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
    pub fn to_csv(&self) -> String {
        let mut t = CsvTable::with_header(&CSV_HEADER);
        for model in &self.results {
            for p in &model.points {
                for m in &p.modes {
                    t.push_row([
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
                    ]);
                }
            }
        }
        t.finish()
    }
}
