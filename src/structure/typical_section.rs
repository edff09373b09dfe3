//! The `"typical_section"` definition: the classic two-degree-of-freedom spring-mounted
//! airfoil (Theodorsen; Hodges & Pierce §5), per unit span.
//!
//! Coordinates: plunge h of the elastic axis, positive down, and pitch α, positive nose-up
//! (MODEL.md §1). The CG lies x_α·b aft of the EA, so it moves down by h + x_α b α and
//!
//! ```text
//!   M = [[m, m x_α b], [m x_α b, I_α]],   K = diag(m ω_h², I_α ω_α²),   I_α = m r_α² b²
//! ```
//!
//! The two "modes" are these physical coordinates (named "h" and "alpha"); the one station
//! has flap_m = [−1, 0] (flap is positive up) and pitch_rad = [0, 1]. The mass per length is
//! either given, or follows from the mass ratio μ = m / (π ρ b²) and the air density.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::aero::Airfoil;
use crate::error::AnalysisError;
use crate::structure::modal_model::{ModalModel, ModeContent, ModeFamily, ModeInfo, StationMotion};
use crate::structure::section::{AerodynamicSpan, SectionGeometry};
use crate::validation::{ValidationErrors, Validator};

/// a_h, the elastic axis aft of mid-chord in semichords: on the chord (also of a `Section`).
/// The validator and the OpenAPI schema (src/service/openapi/bounds.rs) state this constant.
pub const ELASTIC_AXIS_A_H: RangeInclusive<f64> = -1.0..=1.0;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct TypicalSection {
    pub semichord_m: f64,
    /// a_h: elastic axis aft of mid-chord in semichords.
    pub elastic_axis_a_h: f64,
    /// x_α: CG aft of the EA in semichords.
    pub static_unbalance_x_alpha: f64,
    /// r_α²: squared radius of gyration about the EA in semichords².
    pub radius_of_gyration_squared: f64,
    /// μ = m / (π ρ b²); give this or `mass_per_length_kg_m`.
    #[serde(default)]
    pub mass_ratio: Option<f64>,
    #[serde(default)]
    pub mass_per_length_kg_m: Option<f64>,
    /// ω_h, uncoupled plunge frequency.
    pub plunge_frequency_rad_s: f64,
    /// ω_α, uncoupled pitch frequency about the EA.
    pub pitch_frequency_rad_s: f64,
    /// Viscous damping ratio of each uncoupled spring (default 0).
    #[serde(default)]
    pub structural_damping_ratio: f64,
    #[serde(default)]
    pub airfoil: Option<Airfoil>,
}

impl TypicalSection {
    pub fn validate(&self, v: &mut Validator) {
        v.positive("semichord_m", self.semichord_m);
        v.in_range(
            "elastic_axis_a_h",
            self.elastic_axis_a_h,
            *ELASTIC_AXIS_A_H.start(),
            *ELASTIC_AXIS_A_H.end(),
        );
        v.finite("static_unbalance_x_alpha", self.static_unbalance_x_alpha);
        if self.elastic_axis_a_h.is_finite() && self.static_unbalance_x_alpha.is_finite() {
            // CG position aft of mid-chord in semichords must stay on the chord.
            let cg = self.elastic_axis_a_h + self.static_unbalance_x_alpha;
            if !(-1.0..=1.0).contains(&cg) {
                v.error(
                    "static_unbalance_x_alpha",
                    format!("puts the centre of gravity off the chord (a_h + x_α = {cg})"),
                );
            }
        }
        v.positive(
            "radius_of_gyration_squared",
            self.radius_of_gyration_squared,
        );
        let x = self.static_unbalance_x_alpha;
        if self.radius_of_gyration_squared.is_finite()
            && x.is_finite()
            && self.radius_of_gyration_squared > 0.0
            && self.radius_of_gyration_squared <= x * x
        {
            v.error(
                "radius_of_gyration_squared",
                format!(
                    "must exceed x_α² = {} (inertia about the CG must be positive)",
                    x * x
                ),
            );
        }
        match (self.mass_ratio, self.mass_per_length_kg_m) {
            (Some(mu), None) => v.positive("mass_ratio", mu),
            (None, Some(m)) => v.positive("mass_per_length_kg_m", m),
            (Some(_), Some(_)) => v.error(
                "mass_ratio",
                "give either mass_ratio or mass_per_length_kg_m, not both",
            ),
            (None, None) => v.error("mass_ratio", "give mass_ratio or mass_per_length_kg_m"),
        }
        v.positive("plunge_frequency_rad_s", self.plunge_frequency_rad_s);
        v.positive("pitch_frequency_rad_s", self.pitch_frequency_rad_s);
        let damping = &crate::structure::distributed::DAMPING_RATIO;
        v.in_range(
            "structural_damping_ratio",
            self.structural_damping_ratio,
            *damping.start(),
            *damping.end(),
        );
        if let Some(a) = &self.airfoil {
            v.at("airfoil", |v| a.validate(v));
        }
    }

    /// Mass per unit span [kg/m] in air of density `air_density_kg_m3` (ignored when the mass
    /// is given directly).
    pub fn mass_per_length(&self, air_density_kg_m3: f64) -> Result<f64, AnalysisError> {
        match (self.mass_per_length_kg_m, self.mass_ratio) {
            (Some(m), _) => Ok(m),
            (None, Some(mu)) => {
                if air_density_kg_m3.is_finite() && air_density_kg_m3 > 0.0 {
                    Ok(mu * PI * air_density_kg_m3 * self.semichord_m.powi(2))
                } else {
                    Err(AnalysisError::Invalid(ValidationErrors::single(
                        "/mass_ratio",
                        "a section given by its mass ratio needs a positive air density",
                    )))
                }
            }
            (None, None) => Err(AnalysisError::Invalid(ValidationErrors::single(
                "/mass_ratio",
                "give mass_ratio or mass_per_length_kg_m",
            ))),
        }
    }

    /// A typical section is one metre of a uniform two-dimensional wing.
    pub fn aerodynamic_span(&self) -> AerodynamicSpan {
        AerodynamicSpan {
            root_radius_m: 0.0,
            tip_radius_m: 1.0,
        }
    }

    pub fn section_at(&self, radius_m: f64) -> SectionGeometry {
        SectionGeometry {
            radius_m,
            chord_m: 2.0 * self.semichord_m,
            semichord_m: self.semichord_m,
            twist_rad: 0.0,
            elastic_axis_a_h: self.elastic_axis_a_h,
            airfoil: self.airfoil.clone().unwrap_or_default(),
        }
    }

    /// The 2-DOF model (independent of rotor speed).
    pub fn modal_model(&self, air_density_kg_m3: f64) -> Result<ModalModel, AnalysisError> {
        let m = self.mass_per_length(air_density_kg_m3)?;
        let b = self.semichord_m;
        let s = m * self.static_unbalance_x_alpha * b;
        let i_alpha = m * self.radius_of_gyration_squared * b * b;
        let (wh, wa) = (self.plunge_frequency_rad_s, self.pitch_frequency_rad_s);
        let zeta = self.structural_damping_ratio;
        let mode = |name: &str, frequency_rad_s: f64, flap: f64, torsion: f64| ModeInfo {
            name: name.to_string(),
            family: ModeFamily::Other,
            frequency_rad_s,
            content: ModeContent {
                flap,
                lag: 0.0,
                torsion,
            },
        };
        Ok(ModalModel {
            rotor_speed_rad_s: 0.0,
            modes: vec![mode("h", wh, 1.0, 0.0), mode("alpha", wa, 0.0, 1.0)],
            mass: DMatrix::from_row_slice(2, 2, &[m, s, s, i_alpha]),
            damping: DMatrix::from_row_slice(
                2,
                2,
                &[2.0 * zeta * m * wh, 0.0, 0.0, 2.0 * zeta * i_alpha * wa],
            ),
            stiffness: DMatrix::from_row_slice(2, 2, &[m * wh * wh, 0.0, 0.0, i_alpha * wa * wa]),
            stations: vec![StationMotion {
                radius_m: 0.0,
                flap_m: vec![-1.0, 0.0],
                pitch_rad: vec![0.0, 1.0],
                lag_m: vec![0.0, 0.0],
            }],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hodges & Pierce problem 5.5 parameters (MODEL.md §6).
    pub(crate) fn hodges_pierce() -> TypicalSection {
        TypicalSection {
            semichord_m: 0.5,
            elastic_axis_a_h: -0.2,
            static_unbalance_x_alpha: 0.1,
            radius_of_gyration_squared: 6.0 / 25.0,
            mass_ratio: Some(20.0),
            mass_per_length_kg_m: None,
            plunge_frequency_rad_s: 0.4 * 50.0,
            pitch_frequency_rad_s: 50.0,
            structural_damping_ratio: 0.0,
            airfoil: None,
        }
    }

    #[test]
    fn hodges_pierce_matrices_from_mass_ratio() {
        let s = hodges_pierce();
        let mut v = Validator::new();
        s.validate(&mut v);
        v.finish().unwrap();
        let rho = 1.225;
        let model = s.modal_model(rho).unwrap();
        let m = 20.0 * PI * rho * 0.25;
        assert!((model.mass[(0, 0)] - m).abs() < 1e-12);
        assert!((model.mass[(0, 1)] - m * 0.1 * 0.5).abs() < 1e-12);
        assert!((model.mass[(1, 1)] - m * 0.24 * 0.25).abs() < 1e-12);
        assert!((model.stiffness[(0, 0)] / model.mass[(0, 0)] - 400.0).abs() < 1e-9);
        assert!((model.stiffness[(1, 1)] / model.mass[(1, 1)] - 2500.0).abs() < 1e-9);
        assert_eq!(model.stiffness[(0, 1)], 0.0);
        // Plunge positive down is flap negative; pitch is pitch.
        let motion = model.motion_at(0.7);
        assert_eq!(motion.flap_m, vec![-1.0, 0.0]);
        assert_eq!(motion.pitch_rad, vec![0.0, 1.0]);
        assert_eq!(model.modes[0].name, "h");
        assert_eq!(model.modes[1].name, "alpha");
        assert!(matches!(s.modal_model(0.0), Err(AnalysisError::Invalid(_))));
    }

    #[test]
    fn coupled_frequencies_solve_the_2dof_characteristic_equation() {
        // det(K − λM) = 0 with λ in units of ω_α² and σ = ω_h/ω_α:
        // (r_α² − x_α²) λ² − r_α² (1 + σ²) λ + r_α² σ² = 0, against the eigen-solver.
        let s = hodges_pierce();
        let model = s.modal_model(1.0).unwrap();
        let (m, k) = (
            crate::structure::to_faer(&model.mass),
            crate::structure::to_faer(&model.stiffness),
        );
        let e = crate::structure::solve::lowest_modes(m.as_ref(), k.as_ref(), 2).unwrap();
        let (x, r2, sigma) = (0.1f64, 0.24f64, 0.4f64);
        let (a, b, c) = (r2 - x * x, -r2 * (1.0 + sigma * sigma), r2 * sigma * sigma);
        let disc = (b * b - 4.0 * a * c).sqrt();
        let l1 = (-b - disc) / (2.0 * a) * 2500.0;
        let l2 = (-b + disc) / (2.0 * a) * 2500.0;
        assert!((e.eigenvalues[0] - l1).abs() < 1e-9 * l1);
        assert!((e.eigenvalues[1] - l2).abs() < 1e-9 * l2);
    }

    #[test]
    fn validation_names_every_offending_field() {
        let s = TypicalSection {
            semichord_m: -1.0,
            radius_of_gyration_squared: 0.005,
            mass_ratio: None,
            pitch_frequency_rad_s: f64::NAN,
            ..hodges_pierce()
        };
        let mut v = Validator::new();
        s.validate(&mut v);
        let errors = v.finish().unwrap_err();
        let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(
            pointers,
            [
                "/semichord_m",
                "/radius_of_gyration_squared",
                "/mass_ratio",
                "/pitch_frequency_rad_s"
            ]
        );
    }
}
