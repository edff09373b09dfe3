//! The section and flow description shared by the section analyses (pitch step, frequency
//! response): an airfoil section either as a wing in a uniform stream or as one strip of a
//! hovering or climbing rotor.

use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use crate::aero::inflow;
use crate::aero::{AeroModel, Airfoil, LoadComponents, StripInflow, StripModel, StripSection};
use crate::validation::Validator;

pub const SEA_LEVEL_DENSITY_KG_M3: f64 = 1.225;

/// Blades of a rotor strip's rotor, and of a stored rotor (crate::analysis::definitions); the
/// OpenAPI schema states the same bound (src/service/openapi/bounds.rs).
pub const BLADE_COUNT: RangeInclusive<u32> = 1..=64;

fn default_density() -> f64 {
    SEA_LEVEL_DENSITY_KG_M3
}

fn default_a_h() -> f64 {
    -0.5
}

/// The airfoil section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Section {
    pub semichord_m: f64,
    /// a_h: elastic axis (pitch axis) aft of mid-chord in semichords; default -0.5 (quarter chord).
    #[serde(default = "default_a_h")]
    pub elastic_axis_a_h: f64,
    #[serde(default)]
    pub airfoil: Airfoil,
}

/// The strip's place on a rotor in hover or axial climb.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RotorStrip {
    pub blade_count: u32,
    pub rotor_radius_m: f64,
    pub rotor_speed_rad_s: f64,
    /// Radius r of the strip; the onset speed is U = Ω·r. Default: the tip (r = R).
    pub radial_station_m: Option<f64>,
    /// Axial climb speed V_c (0 is hover) [m/s].
    #[serde(default)]
    pub climb_speed_m_s: f64,
}

impl RotorStrip {
    pub fn radius_m(&self) -> f64 {
        self.radial_station_m.unwrap_or(self.rotor_radius_m)
    }

    pub fn climb_ratio(&self) -> f64 {
        self.climb_speed_m_s / (self.rotor_speed_rad_s * self.rotor_radius_m)
    }

    /// ∂C_T,loc/∂L' of this strip [m/N].
    pub fn thrust_coefficient_per_lift(&self, density_kg_m3: f64) -> f64 {
        inflow::thrust_coefficient_per_lift(
            self.blade_count,
            self.radius_m(),
            density_kg_m3,
            self.rotor_speed_rad_s,
            self.rotor_radius_m,
        )
    }

    pub fn validate(&self, v: &mut Validator) {
        if self.blade_count < *BLADE_COUNT.start() {
            v.error(
                "blade_count",
                format!("must be at least {}", BLADE_COUNT.start()),
            );
        } else if self.blade_count > *BLADE_COUNT.end() {
            v.error(
                "blade_count",
                format!("must be at most {}", BLADE_COUNT.end()),
            );
        }
        v.positive("rotor_radius_m", self.rotor_radius_m);
        v.positive("rotor_speed_rad_s", self.rotor_speed_rad_s);
        v.finite("climb_speed_m_s", self.climb_speed_m_s);
        if self.climb_speed_m_s < 0.0 {
            v.error(
                "climb_speed_m_s",
                "descent (negative climb) is outside momentum theory's range (vortex ring state)",
            );
        }
        if let Some(r) = self.radial_station_m {
            v.positive("radial_station_m", r);
            if r.is_finite() && self.rotor_radius_m.is_finite() && r > self.rotor_radius_m {
                v.error("radial_station_m", "must not exceed rotor_radius_m");
            }
        }
    }
}

/// Where the section flies: exactly one of `airspeed_m_s` (a wing) or `rotor_strip` (a blade
/// strip). The documents carry these fields at their root and build a `Flow` from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Flow {
    pub airspeed_m_s: Option<f64>,
    pub rotor: Option<RotorStrip>,
    pub density_kg_m3: f64,
}

/// Serde default of `density_kg_m3` (sea level, ISA).
pub fn default_density_kg_m3() -> f64 {
    default_density()
}

impl Section {
    pub fn validate(&self, v: &mut Validator) {
        v.positive("semichord_m", self.semichord_m);
        let a_h = &crate::structure::typical_section::ELASTIC_AXIS_A_H;
        v.in_range(
            "elastic_axis_a_h",
            self.elastic_axis_a_h,
            *a_h.start(),
            *a_h.end(),
        );
        v.at("airfoil", |v| self.airfoil.validate(v));
    }
}

impl Flow {
    /// Validates the flow fields that sit at the document root.
    pub fn validate(&self, v: &mut Validator) {
        v.positive("density_kg_m3", self.density_kg_m3);
        match (&self.airspeed_m_s, &self.rotor) {
            (Some(u), None) => v.positive("airspeed_m_s", *u),
            (None, Some(r)) => v.at("rotor_strip", |v| r.validate(v)),
            (Some(_), Some(_)) => v.error(
                "airspeed_m_s",
                "give either airspeed_m_s (a wing) or rotor_strip, not both",
            ),
            (None, None) => v.error(
                "rotor_strip",
                "give either airspeed_m_s (a wing) or rotor_strip (a blade strip)",
            ),
        }
    }

    /// Onset speed U normal to the span [m/s].
    pub fn onset_speed_m_s(&self) -> f64 {
        match (&self.airspeed_m_s, &self.rotor) {
            (Some(u), _) => *u,
            (None, Some(r)) => r.rotor_speed_rad_s * r.radius_m(),
            (None, None) => f64::NAN,
        }
    }

    /// Requires that a model with inflow is only asked for on a rotor, and refuses `loewy`:
    /// Loewy's C' exists for harmonic motion of a blade in its rotor's wake, which a section
    /// analysis does not solve for (frequency_response reports it as its `loewy` curve on a
    /// rotor strip).
    pub fn validate_model(&self, v: &mut Validator, field: &str, model: AeroModel) {
        if model.has_returning_wake() {
            v.error(
                field,
                "'loewy' is a flutter_sweep model; on a rotor_strip, frequency_response \
                 reports Loewy's function as its 'loewy' curve",
            );
        }
        if model.has_inflow() && self.rotor.is_none() {
            v.error(
                field,
                format!(
                    "'{}' needs a rotor_strip: a wing has no rotor inflow",
                    model.name()
                ),
            );
        }
    }

    /// The linear strip model about a trim with inflow ratio `trim_inflow` (ignored on a wing),
    /// local lift slope `lift_slope_per_rad` and wake periodicity factor `periodicity_factor`.
    pub fn strip_model(
        &self,
        section: &Section,
        model: AeroModel,
        loads: LoadComponents,
        lift_slope_per_rad: f64,
        trim_inflow: f64,
        periodicity_factor: f64,
    ) -> StripModel {
        let inflow = match (&self.rotor, model.has_inflow()) {
            (Some(r), true) => Some(StripInflow {
                blade_count: r.blade_count,
                rotor_radius_m: r.rotor_radius_m,
                rotor_speed_rad_s: r.rotor_speed_rad_s,
                radius_m: r.radius_m(),
                trim_inflow,
                climb_ratio: r.climb_ratio(),
                periodicity_factor: if model.has_periodicity() {
                    periodicity_factor
                } else {
                    1.0
                },
            }),
            _ => None,
        };
        StripModel {
            section: StripSection {
                semichord_m: section.semichord_m,
                elastic_axis_a_h: section.elastic_axis_a_h,
                airspeed_m_s: self.onset_speed_m_s(),
                density_kg_m3: self.density_kg_m3,
                lift_slope_per_rad,
            },
            circulation: model.circulation(),
            inflow,
            loads,
            lag: None,
        }
    }
}
