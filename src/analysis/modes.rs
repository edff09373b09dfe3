//! `modes`: the blade's natural modes over a range of rotor speeds — the fan (Campbell)
//! diagram. For each rotor speed every retained mode is reported by name (F1, L1, T1, … by
//! kinetic-energy content, with the fractions), frequency in rad/s, Hz and per rev, and, on
//! request, its shape along the span.
//!
//! Rotor speeds are given in the unit people think in: rad/s, rpm, or per cent of a nominal
//! speed (`nominal_rad_s` or `nominal_rpm`); a nominal speed, when given, is also reported as a
//! percentage at every point. Names are assigned at each speed independently, so a mode that
//! changes character through a veering changes its name there (that is the physics, not a
//! tracking error).

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use super::csv::{CsvTable, number};
use super::{Analysis, RunControl};
use crate::error::AnalysisError;
use crate::structure::naming::{describe, dominant_family};
use crate::structure::{BladeDefinition, ModeContent, ModeFamily, StructuralConditions};
use crate::validation::Validator;

/// Largest number of rotor speeds in one document.
pub const MAX_ROTOR_SPEEDS: usize = 2000;
/// Collective pitch of a fan plot [deg] (the validator and the OpenAPI schema,
/// src/service/openapi/bounds.rs, state this constant).
pub const COLLECTIVE_DEG: RangeInclusive<f64> = -45.0..=45.0;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum RotorSpeedUnit {
    RadS,
    Rpm,
    /// Per cent of the nominal rotor speed.
    PercentNominal,
}

/// The rotor speeds: `values`, or `count` evenly spaced from `from` to `to`, in `unit`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RotorSpeeds {
    pub unit: RotorSpeedUnit,
    #[serde(default)]
    pub nominal_rad_s: Option<f64>,
    #[serde(default)]
    pub nominal_rpm: Option<f64>,
    #[serde(default)]
    pub from: Option<f64>,
    #[serde(default)]
    pub to: Option<f64>,
    #[serde(default)]
    pub count: Option<usize>,
    #[serde(default)]
    pub values: Option<Vec<f64>>,
}

fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * 2.0 * PI / 60.0
}

impl RotorSpeeds {
    pub fn nominal(&self) -> Option<f64> {
        self.nominal_rad_s.or(self.nominal_rpm.map(rpm_to_rad_s))
    }

    /// The sweep in the given unit.
    /// The rotor speeds as given, in `unit`.
    pub fn raw(&self) -> Vec<f64> {
        if let Some(values) = &self.values {
            return values.clone();
        }
        match (self.from, self.to, self.count) {
            (Some(a), Some(b), Some(1)) if a == b => vec![a],
            (Some(a), Some(_), Some(1)) => vec![a],
            (Some(a), Some(b), Some(n)) => (0..n)
                .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The sweep in rad/s.
    pub fn rad_s(&self) -> Vec<f64> {
        let nominal = self.nominal().unwrap_or(f64::NAN);
        self.raw()
            .into_iter()
            .map(|x| match self.unit {
                RotorSpeedUnit::RadS => x,
                RotorSpeedUnit::Rpm => rpm_to_rad_s(x),
                RotorSpeedUnit::PercentNominal => 0.01 * x * nominal,
            })
            .collect()
    }

    fn validate(&self, v: &mut Validator) {
        match (self.nominal_rad_s, self.nominal_rpm) {
            (Some(_), Some(_)) => {
                v.error("nominal_rpm", "give nominal_rad_s or nominal_rpm, not both")
            }
            (Some(n), None) => v.positive("nominal_rad_s", n),
            (None, Some(n)) => v.positive("nominal_rpm", n),
            (None, None) if self.unit == RotorSpeedUnit::PercentNominal => v.error(
                "nominal_rpm",
                "per-cent rotor speeds need nominal_rpm or nominal_rad_s",
            ),
            (None, None) => {}
        }
        match (&self.values, self.from, self.to, self.count) {
            (Some(values), None, None, None) => v.at("values", |v| {
                if values.is_empty() {
                    v.error("", "needs at least one rotor speed");
                }
                if values.len() > MAX_ROTOR_SPEEDS {
                    v.error("", format!("at most {MAX_ROTOR_SPEEDS} rotor speeds"));
                }
                for (i, x) in values.iter().enumerate() {
                    v.non_negative(&i.to_string(), *x);
                }
            }),
            (None, Some(a), Some(b), Some(n)) => {
                v.non_negative("from", a);
                v.non_negative("to", b);
                if n == 0 || n > MAX_ROTOR_SPEEDS {
                    v.error("count", format!("must lie in [1, {MAX_ROTOR_SPEEDS}]"));
                }
            }
            _ => v.error("", "give either values, or from, to and count"),
        }
    }
}

/// The `modes` document.
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Modes {
    pub blade: BladeDefinition,
    pub rotor_speeds: RotorSpeeds,
    /// Collective pitch added to the blade's twist, degrees (turns the principal axes).
    #[serde(default)]
    pub collective_deg: f64,
    /// Air density, needed only by a typical section given by its mass ratio.
    #[serde(default)]
    pub air_density_kg_m3: Option<f64>,
    /// Report every mode's shape at the model's stations.
    #[serde(default)]
    pub mode_shapes: bool,
}

/// A mode's shape at one station, normalised so that the dominant component's largest
/// magnitude along the span is 1 (flap and lag in metres, pitch in radians per unit).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ShapePoint {
    pub radius_m: f64,
    pub flap_m: f64,
    pub pitch_rad: f64,
    pub lag_m: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModeResult {
    pub name: String,
    pub family: ModeFamily,
    /// E.g. "F2 (78 % flap, 20 % torsion)".
    pub description: String,
    /// Signed: a mode whose stiffness is negative at this speed (ω² < 0, statically divergent,
    /// e.g. a negative Southwell coefficient beyond its speed) is reported as −√|ω²|.
    pub frequency_rad_s: f64,
    /// As `frequency_rad_s`, in Hz (negative for a statically divergent mode).
    pub frequency_hz: f64,
    /// ω/Ω; absent at Ω = 0.
    pub frequency_per_rev: Option<f64>,
    pub content: ModeContent,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shape: Option<Vec<ShapePoint>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModesPoint {
    pub rotor_speed_rad_s: f64,
    pub rotor_speed_rpm: f64,
    pub percent_nominal: Option<f64>,
    pub modes: Vec<ModeResult>,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModesOutput {
    pub nominal_rotor_speed_rad_s: Option<f64>,
    pub points: Vec<ModesPoint>,
}

impl Modes {
    fn shape(
        model: &crate::structure::ModalModel,
        mode: usize,
        family: ModeFamily,
    ) -> Vec<ShapePoint> {
        let mut points: Vec<ShapePoint> = model
            .stations
            .iter()
            .map(|s| ShapePoint {
                radius_m: s.radius_m,
                flap_m: s.flap_m[mode],
                pitch_rad: s.pitch_rad[mode],
                lag_m: s.lag_m[mode],
            })
            .collect();
        let pick = |p: &ShapePoint| match family {
            ModeFamily::Lag => p.lag_m,
            ModeFamily::Torsion => p.pitch_rad,
            _ => {
                if p.flap_m.abs() >= p.pitch_rad.abs() {
                    p.flap_m
                } else {
                    p.pitch_rad
                }
            }
        };
        let largest = points.iter().map(|p| pick(p).abs()).fold(0.0, f64::max);
        if largest > 0.0 {
            for p in &mut points {
                p.flap_m /= largest;
                p.pitch_rad /= largest;
                p.lag_m /= largest;
            }
        }
        points
    }
}

impl Analysis for Modes {
    type Output = ModesOutput;

    fn validate(&self, v: &mut Validator) {
        v.at("blade", |v| self.blade.validate(v));
        v.at("rotor_speeds", |v| self.rotor_speeds.validate(v));
        v.in_range(
            "collective_deg",
            self.collective_deg,
            *COLLECTIVE_DEG.start(),
            *COLLECTIVE_DEG.end(),
        );
        if let Some(rho) = self.air_density_kg_m3 {
            v.positive("air_density_kg_m3", rho);
        }
        if let BladeDefinition::TypicalSection(s) = &self.blade
            && s.mass_ratio.is_some()
            && self.air_density_kg_m3.is_none()
        {
            v.error(
                "air_density_kg_m3",
                "a typical section given by its mass ratio needs the air density",
            );
        }
    }

    fn point_count(&self) -> u64 {
        self.rotor_speeds.raw().len() as u64
    }

    fn run(&self, control: &RunControl) -> Result<ModesOutput, AnalysisError> {
        let speeds = self.rotor_speeds.rad_s();
        let nominal = self.rotor_speeds.nominal();
        let conditions = StructuralConditions {
            collective_pitch_rad: self.collective_deg.to_radians(),
            air_density_kg_m3: self.air_density_kg_m3,
        };
        let total = speeds.len() as u64;
        let mut points = Vec::with_capacity(speeds.len());
        for (i, &omega) in speeds.iter().enumerate() {
            control.checkpoint()?;
            let model = self.blade.modal_model_with(omega, &conditions)?;
            let modes = model
                .modes
                .iter()
                .enumerate()
                .map(|(j, m)| ModeResult {
                    name: m.name.clone(),
                    family: m.family,
                    description: describe(m),
                    frequency_rad_s: m.frequency_rad_s,
                    frequency_hz: m.frequency_rad_s / (2.0 * PI),
                    frequency_per_rev: (omega > 0.0).then(|| m.frequency_rad_s / omega),
                    content: m.content,
                    shape: self.mode_shapes.then(|| {
                        let family = match m.family {
                            ModeFamily::Other => dominant_family(&m.content),
                            f => f,
                        };
                        Self::shape(&model, j, family)
                    }),
                })
                .collect();
            points.push(ModesPoint {
                rotor_speed_rad_s: omega,
                rotor_speed_rpm: omega * 60.0 / (2.0 * PI),
                percent_nominal: nominal.map(|n| 100.0 * omega / n),
                modes,
            });
            control.progress(i as u64 + 1, total);
        }
        Ok(ModesOutput {
            nominal_rotor_speed_rad_s: nominal,
            points,
        })
    }
}

impl ModesOutput {
    /// One row per rotor speed and mode (shapes are in the JSON only).
    pub fn to_csv(&self) -> String {
        let mut t = CsvTable::with_header(&[
            "rotor_speed_rad_s",
            "rotor_speed_rpm",
            "percent_nominal",
            "mode",
            "family",
            "frequency_rad_s",
            "frequency_hz",
            "frequency_per_rev",
            "flap_fraction",
            "lag_fraction",
            "torsion_fraction",
        ]);
        for p in &self.points {
            for m in &p.modes {
                let family = serde_json::to_value(m.family)
                    .ok()
                    .and_then(|v| v.as_str().map(str::to_string))
                    .unwrap_or_default();
                t.push_row([
                    number(Some(p.rotor_speed_rad_s)),
                    number(Some(p.rotor_speed_rpm)),
                    number(p.percent_nominal),
                    m.name.clone(),
                    family,
                    number(Some(m.frequency_rad_s)),
                    number(Some(m.frequency_hz)),
                    number(m.frequency_per_rev),
                    number(Some(m.content.flap)),
                    number(Some(m.content.lag)),
                    number(Some(m.content.torsion)),
                ]);
            }
        }
        t.finish()
    }
}
