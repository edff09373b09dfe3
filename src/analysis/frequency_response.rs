//! `frequency_response`: harmonic pitch or plunge oscillation of a wing section or a rotor
//! blade strip (paper Figures 5 and 12), exact from the linear state space, for each requested
//! aerodynamic model beside Theodorsen (wing and rotor) and Loewy (rotor) as references.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::csv::{CsvTable, number};
use super::section_input::{Flow, RotorStrip, Section, default_density_kg_m3};
use super::{Analysis, RunControl};
use crate::aero::harmonic::{HarmonicLoads, HarmonicMotion, reference_response, strip_response};
use crate::aero::inflow::{periodicity_factor, steady_inflow};
use crate::aero::loewy::{loewy, wake_spacing};
use crate::aero::steady::{StripRotor, solve_steady_strip};
use crate::aero::theodorsen::theodorsen;
use crate::aero::{AeroModel, LoadComponents};
use crate::error::AnalysisError;
use crate::validation::Validator;

// The bounds the validator enforces; the OpenAPI schema states the same constants
// (src/service/openapi/bounds.rs).
/// A rotor strip's trim thrust coefficient.
pub const THRUST_COEFFICIENT: RangeInclusive<f64> = 1e-6..=0.1;
/// A rotor strip's trim pitch [deg].
pub const TRIM_PITCH_DEG: RangeInclusive<f64> = -30.0..=30.0;
/// Frequencies of one response.
pub const MAX_FREQUENCIES: usize = 10_000;

/// The frequency axis in which the sweep is given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum FrequencyAxis {
    /// Reduced frequency k = ωb/U.
    ReducedFrequency,
    /// Multiples of the rotor speed, ω/Ω (rotor strips only).
    PerRev,
    /// Hertz.
    Hz,
}

/// The frequencies of the sweep: `values`, or `count` evenly spaced points from `from` to `to`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Frequencies {
    pub axis: FrequencyAxis,
    pub from: Option<f64>,
    pub to: Option<f64>,
    pub count: Option<usize>,
    pub values: Option<Vec<f64>>,
}

/// The trim of a rotor strip: its mean thrust coefficient, or its pitch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StripTrim {
    /// Annulus thrust coefficient C_T,0 of the strip (the paper's Figure 12 gives 0.008263).
    pub thrust_coefficient: Option<f64>,
    /// Pitch of the strip [deg]; the steady inflow then follows from momentum theory.
    pub pitch_deg: Option<f64>,
}

/// The `frequency_response` document.
#[derive(Debug, Clone, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FrequencyResponse {
    pub section: Section,
    pub airspeed_m_s: Option<f64>,
    pub rotor_strip: Option<RotorStrip>,
    #[serde(default = "default_density_kg_m3")]
    pub density_kg_m3: f64,
    /// Needed on a rotor strip.
    pub trim: Option<StripTrim>,
    pub motion: HarmonicMotion,
    /// Default: wagner, wagner_inflow and wagner_inflow_periodic on a rotor; wagner on a wing.
    pub aero_models: Option<Vec<AeroModel>>,
    #[serde(default)]
    pub loads: LoadComponents,
    pub frequencies: Frequencies,
}

/// Amplitude and phase of one normalised complex load.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, utoipa::ToSchema)]
pub struct Phasor {
    pub amplitude: f64,
    pub phase_deg: f64,
    pub real: f64,
    pub imag: f64,
}

impl From<Complex64> for Phasor {
    fn from(c: Complex64) -> Self {
        Self {
            amplitude: c.norm(),
            phase_deg: c.arg().to_degrees(),
            real: c.re,
            imag: c.im,
        }
    }
}

/// The loads of one curve at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ResponsePoint {
    /// Circulatory lift over its quasi-steady value: the lift deficiency function.
    pub circulatory_lift: Phasor,
    /// Total lift over the quasi-steady circulatory lift of the motion (q·U·α̂ or q·ω·ĥ).
    pub lift: Phasor,
    /// Moment about the elastic axis over that lift scale times b.
    pub moment: Phasor,
    /// The wake periodicity factor P used (Wagner++ only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub periodicity_factor: Option<f64>,
}

/// One curve: a model or a reference, at every frequency.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct ResponseCurve {
    /// `quasi_steady`, `wagner`, `wagner_inflow`, `wagner_inflow_periodic`, `theodorsen`, `loewy`.
    pub name: String,
    pub label: String,
    pub points: Vec<ResponsePoint>,
}

/// The result of a `frequency_response` analysis.
#[derive(Debug, Clone, Serialize, utoipa::ToSchema)]
pub struct FrequencyResponseOutput {
    pub analysis: &'static str,
    pub motion: HarmonicMotion,
    pub onset_speed_m_s: f64,
    /// Strip trim (rotor only).
    pub thrust_coefficient: Option<f64>,
    pub inflow_ratio: Option<f64>,
    /// Loewy's wake spacing h in semichords (rotor only).
    pub wake_spacing_semichords: Option<f64>,
    pub reduced_frequency: Vec<f64>,
    pub frequency_hz: Vec<f64>,
    pub frequency_per_rev: Option<Vec<f64>>,
    pub curves: Vec<ResponseCurve>,
}

impl FrequencyResponse {
    pub fn flow(&self) -> Flow {
        Flow {
            airspeed_m_s: self.airspeed_m_s,
            rotor: self.rotor_strip.clone(),
            density_kg_m3: self.density_kg_m3,
        }
    }

    pub fn models(&self) -> Vec<AeroModel> {
        self.aero_models
            .clone()
            .unwrap_or_else(|| AeroModel::defaults(self.rotor_strip.is_some()))
    }

    fn axis_values(&self) -> Vec<f64> {
        let f = &self.frequencies;
        if let Some(v) = &f.values {
            return v.clone();
        }
        let (from, to, count) = (
            f.from.unwrap_or(f64::NAN),
            f.to.unwrap_or(f64::NAN),
            f.count.unwrap_or(0),
        );
        if count == 1 {
            return vec![from];
        }
        (0..count)
            .map(|i| from + (to - from) * i as f64 / (count - 1) as f64)
            .collect()
    }

    /// Forcing frequencies ω [rad/s].
    fn omegas(&self) -> Vec<f64> {
        let flow = self.flow();
        let u = flow.onset_speed_m_s();
        let b = self.section.semichord_m;
        self.axis_values()
            .into_iter()
            .map(|x| match self.frequencies.axis {
                FrequencyAxis::ReducedFrequency => x * u / b,
                FrequencyAxis::PerRev => {
                    x * self
                        .rotor_strip
                        .as_ref()
                        .map_or(f64::NAN, |r| r.rotor_speed_rad_s)
                }
                FrequencyAxis::Hz => 2.0 * PI * x,
            })
            .collect()
    }

    /// Trim inflow ratio, C_T,0 and the lift slope there.
    fn trim_state(&self) -> Result<(f64, f64, f64), AnalysisError> {
        let airfoil = &self.section.airfoil;
        let Some(rotor) = &self.rotor_strip else {
            return Ok((0.0, 0.0, airfoil.lift_slope(airfoil.zero_lift_angle_rad())));
        };
        let trim = self
            .trim
            .as_ref()
            .ok_or_else(|| AnalysisError::numerical("a rotor strip needs a trim"))?;
        let flow = self.flow();
        let u = flow.onset_speed_m_s();
        let climb = rotor.climb_ratio();
        if let Some(ct) = trim.thrust_coefficient {
            // The effective angle whose lift gives C_T,0: invert c_l by bisection.
            let q = 0.5 * self.density_kg_m3 * u * u * 2.0 * self.section.semichord_m;
            let target_cl = ct / (rotor.thrust_coefficient_per_lift(self.density_kg_m3) * q);
            let (mut lo, mut hi) = (
                airfoil.zero_lift_angle_rad() - 0.5,
                airfoil.zero_lift_angle_rad() + 0.5,
            );
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if airfoil.lift_coefficient(mid) < target_cl {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok((
                steady_inflow(ct, climb),
                ct,
                airfoil.lift_slope(0.5 * (lo + hi)),
            ));
        }
        let pitch = trim.pitch_deg.unwrap_or(0.0).to_radians();
        let strip_rotor = StripRotor {
            blade_count: rotor.blade_count,
            rotor_radius_m: rotor.rotor_radius_m,
            rotor_speed_rad_s: rotor.rotor_speed_rad_s,
            radius_m: rotor.radius_m(),
            climb_ratio: climb,
        };
        let s = solve_steady_strip(
            pitch,
            u,
            self.section.semichord_m,
            airfoil,
            self.density_kg_m3,
            Some(&strip_rotor),
        )
        .map_err(AnalysisError::Numerical)?;
        Ok((
            s.inflow_ratio,
            s.thrust_coefficient,
            airfoil.lift_slope(s.effective_angle_rad),
        ))
    }
}

fn point(loads: HarmonicLoads, periodicity_factor: Option<f64>) -> ResponsePoint {
    ResponsePoint {
        circulatory_lift: loads.circulatory_lift.into(),
        lift: loads.lift.into(),
        moment: loads.moment.into(),
        periodicity_factor,
    }
}

impl Analysis for FrequencyResponse {
    type Output = FrequencyResponseOutput;

    fn validate(&self, v: &mut Validator) {
        v.at("section", |v| self.section.validate(v));
        let flow = self.flow();
        flow.validate(v);
        if let Some(models) = &self.aero_models {
            v.at("aero_models", |v| {
                if models.is_empty() {
                    v.error("", "needs at least one model");
                }
                for (i, m) in models.iter().enumerate() {
                    flow.validate_model(v, &i.to_string(), *m);
                }
            });
        }
        if self.rotor_strip.is_some() {
            match &self.trim {
                None => v.error(
                    "trim",
                    "a rotor strip needs a trim: thrust_coefficient or pitch_deg",
                ),
                Some(t) => v.at("trim", |v| match (t.thrust_coefficient, t.pitch_deg) {
                    (Some(ct), None) => v.in_range(
                        "thrust_coefficient",
                        ct,
                        *THRUST_COEFFICIENT.start(),
                        *THRUST_COEFFICIENT.end(),
                    ),
                    (None, Some(p)) => v.in_range(
                        "pitch_deg",
                        p,
                        *TRIM_PITCH_DEG.start(),
                        *TRIM_PITCH_DEG.end(),
                    ),
                    _ => v.error("", "give exactly one of thrust_coefficient and pitch_deg"),
                }),
            }
        } else if self.trim.is_some() {
            v.error("trim", "only a rotor strip has a trim");
        }
        v.at("frequencies", |v| {
            let f = &self.frequencies;
            if f.axis == FrequencyAxis::PerRev && self.rotor_strip.is_none() {
                v.error("axis", "per_rev needs a rotor_strip");
            }
            match (&f.values, f.from, f.to, f.count) {
                (Some(values), None, None, None) => {
                    if values.is_empty() || values.len() > MAX_FREQUENCIES {
                        v.error(
                            "values",
                            format!("needs between 1 and {MAX_FREQUENCIES} frequencies"),
                        );
                    }
                    for (i, x) in values.iter().enumerate() {
                        v.at("values", |v| v.positive(&i.to_string(), *x));
                    }
                }
                (None, Some(from), Some(to), Some(count)) => {
                    v.positive("from", from);
                    v.positive("to", to);
                    if from.is_finite() && to.is_finite() && to < from {
                        v.error("to", "must not be below from");
                    }
                    if count == 0 || count > MAX_FREQUENCIES {
                        v.error("count", format!("must lie in [1, {MAX_FREQUENCIES}]"));
                    }
                }
                _ => v.error("", "give either values, or from, to and count"),
            }
        });
    }

    fn point_count(&self) -> u64 {
        self.axis_values().len() as u64
    }

    fn run(&self, control: &RunControl) -> Result<FrequencyResponseOutput, AnalysisError> {
        let flow = self.flow();
        let u = flow.onset_speed_m_s();
        let b = self.section.semichord_m;
        let (trim_inflow, ct, lift_slope) = self.trim_state()?;
        let omegas = self.omegas();
        let models = self.models();
        let rotor = self.rotor_strip.as_ref();
        let wake = rotor.map(|r| {
            wake_spacing(
                trim_inflow + r.climb_ratio(),
                r.rotor_radius_m,
                r.blade_count,
                b,
            )
        });
        let mut curves: Vec<ResponseCurve> = models
            .iter()
            .map(|m| ResponseCurve {
                name: m.name().into(),
                label: m.paper_label().into(),
                points: Vec::with_capacity(omegas.len()),
            })
            .collect();
        let mut theodorsen_curve = ResponseCurve {
            name: "theodorsen".into(),
            label: "Theodorsen C(k)".into(),
            points: Vec::new(),
        };
        let mut loewy_curve = ResponseCurve {
            name: "loewy".into(),
            label: "Loewy C'(k, h, m)".into(),
            points: Vec::new(),
        };
        let total = omegas.len() as u64;
        for (i, &omega) in omegas.iter().enumerate() {
            control.checkpoint()?;
            let k = omega * b / u;
            for (curve, model) in curves.iter_mut().zip(&models) {
                let p = rotor.map_or(1.0, |r| {
                    periodicity_factor(omega, r.blade_count, r.rotor_speed_rad_s)
                });
                let strip = flow.strip_model(
                    &self.section,
                    *model,
                    self.loads,
                    lift_slope,
                    trim_inflow,
                    p,
                );
                let loads = strip_response(&strip, self.motion, omega).ok_or_else(|| {
                    AnalysisError::numerical(format!("ω = {omega} rad/s is a pole of the strip"))
                })?;
                curve
                    .points
                    .push(point(loads, model.has_periodicity().then_some(p)));
            }
            let reference = flow.strip_model(
                &self.section,
                AeroModel::Wagner,
                self.loads,
                lift_slope,
                trim_inflow,
                1.0,
            );
            theodorsen_curve.points.push(point(
                reference_response(&reference, self.motion, omega, theodorsen(k)),
                None,
            ));
            if let (Some(r), Some(h)) = (rotor, wake) {
                let m = omega / (r.blade_count as f64 * r.rotor_speed_rad_s);
                loewy_curve.points.push(point(
                    reference_response(&reference, self.motion, omega, loewy(k, h, m)),
                    None,
                ));
            }
            control.progress(i as u64 + 1, total);
        }
        curves.push(theodorsen_curve);
        if rotor.is_some() {
            curves.push(loewy_curve);
        }
        Ok(FrequencyResponseOutput {
            analysis: "frequency_response",
            motion: self.motion,
            onset_speed_m_s: u,
            thrust_coefficient: rotor.map(|_| ct),
            inflow_ratio: rotor.map(|_| trim_inflow),
            wake_spacing_semichords: wake,
            reduced_frequency: omegas.iter().map(|w| w * b / u).collect(),
            frequency_hz: omegas.iter().map(|w| w / (2.0 * PI)).collect(),
            frequency_per_rev: rotor
                .map(|r| omegas.iter().map(|w| w / r.rotor_speed_rad_s).collect()),
            curves,
        })
    }
}

impl FrequencyResponseOutput {
    pub fn to_csv(&self) -> String {
        let mut t = CsvTable::with_header(&[
            "curve",
            "reduced_frequency",
            "frequency_per_rev",
            "frequency_hz",
            "circulatory_amplitude",
            "circulatory_phase_deg",
            "lift_amplitude",
            "lift_phase_deg",
            "moment_amplitude",
            "moment_phase_deg",
            "periodicity_factor",
        ]);
        for c in &self.curves {
            for (i, p) in c.points.iter().enumerate() {
                t.push_row([
                    c.name.clone(),
                    number(Some(self.reduced_frequency[i])),
                    number(self.frequency_per_rev.as_ref().map(|v| v[i])),
                    number(Some(self.frequency_hz[i])),
                    number(Some(p.circulatory_lift.amplitude)),
                    number(Some(p.circulatory_lift.phase_deg)),
                    number(Some(p.lift.amplitude)),
                    number(Some(p.lift.phase_deg)),
                    number(Some(p.moment.amplitude)),
                    number(Some(p.moment.phase_deg)),
                    number(p.periodicity_factor),
                ]);
            }
        }
        t.finish()
    }
}
