//! A blade definition of any kind, as it arrives in a document (`"type"`-tagged JSON), and the
//! one interface the aeroelastic assembly uses: validation, the aerodynamic span, the section
//! at a radius and the modal model at a rotor speed.

use serde::{Deserialize, Serialize};

use crate::error::AnalysisError;
use crate::structure::beam::beam_modal_model;
use crate::structure::beam::rotating::RotatingBeam;
use crate::structure::distributed::DistributedBlade;
use crate::structure::modal_input::ModalBlade;
use crate::structure::modal_model::ModalModel;
use crate::structure::section::{AerodynamicSpan, SectionGeometry};
use crate::structure::typical_section::TypicalSection;
use crate::validation::{ValidationErrors, Validator};

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BladeDefinition {
    /// Distributed sectional properties, rotating finite-element beam.
    Distributed(DistributedBlade),
    /// Modes from the user's own finite-element program.
    Modal(ModalBlade),
    /// Two-degree-of-freedom heave-pitch section.
    TypicalSection(TypicalSection),
}

// Read by its tag and then its body, not by serde's derive, which buffers the body and would
// report an error inside it at the definition itself (crate::validation::located).
impl<'de> Deserialize<'de> for BladeDefinition {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use crate::validation::{body_as, tagged_body};
        const KINDS: &[&str] = &["distributed", "modal", "typical_section"];
        let (kind, body) = tagged_body(deserializer, KINDS)?;
        match kind {
            "distributed" => body_as(body).map(Self::Distributed),
            "modal" => body_as(body).map(Self::Modal),
            _ => body_as(body).map(Self::TypicalSection),
        }
    }
}

/// Operating conditions that change the structural model besides the rotor speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StructuralConditions {
    /// Collective pitch added to every section's twist: it turns the principal bending axes
    /// (flap-lag structural coupling) and sets the propeller moment's cos 2θ (distributed
    /// blades only).
    pub collective_pitch_rad: f64,
    /// Air density, needed by a typical section given by its mass ratio.
    pub air_density_kg_m3: Option<f64>,
}

impl BladeDefinition {
    /// Parses a JSON blade definition (errors name the field by JSON pointer) and validates it.
    pub fn from_json(value: &serde_json::Value) -> Result<Self, AnalysisError> {
        let blade: Self = serde_path_to_error::deserialize(value).map_err(|e| {
            let (pointer, message) = crate::validation::located(e.path(), e.inner().to_string());
            AnalysisError::Invalid(ValidationErrors::single(pointer, message))
        })?;
        blade.validated()?;
        Ok(blade)
    }

    /// Records every offending field under the validator's current prefix.
    pub fn validate(&self, v: &mut Validator) {
        match self {
            Self::Distributed(b) => b.validate(v),
            Self::Modal(b) => b.validate(v),
            Self::TypicalSection(b) => b.validate(v),
        }
    }

    /// All offending fields at once, pointers relative to the definition.
    pub fn validated(&self) -> Result<(), ValidationErrors> {
        let mut v = Validator::new();
        self.validate(&mut v);
        v.finish()
    }

    /// Root cut-out to tip of the lifting surface (a typical section: one metre of span).
    pub fn aerodynamic_span(&self) -> AerodynamicSpan {
        match self {
            Self::Distributed(b) => b.aerodynamic_span(),
            Self::Modal(b) => b.aerodynamic_span(),
            Self::TypicalSection(b) => b.aerodynamic_span(),
        }
    }

    /// Chord, twist, a_h and airfoil at `radius_m` (linear between stations, clamped at the
    /// ends; the airfoil of the nearest station). The definition must be valid
    /// ([`Self::validated`]: at least two stations).
    pub fn section_at(&self, radius_m: f64) -> SectionGeometry {
        match self {
            Self::Distributed(b) => b.section_at(radius_m),
            Self::Modal(b) => b.section_at(radius_m),
            Self::TypicalSection(b) => b.section_at(radius_m),
        }
    }

    /// Modal model at `rotor_speed_rad_s`, zero collective. A typical section given by its
    /// mass ratio needs the air density: use [`Self::modal_model_with`].
    pub fn modal_model(&self, rotor_speed_rad_s: f64) -> Result<ModalModel, AnalysisError> {
        self.modal_model_with(rotor_speed_rad_s, &StructuralConditions::default())
    }

    /// What a sweep over the rotor speed under fixed `conditions` can prepare once: a
    /// distributed blade's beam assembled and split as K0 + Ω²K1, G = ΩG1 with its mass matrix
    /// factored ([`RotatingBeam`]), a typical section's model (it does not depend on Ω). Checks
    /// the definition once, as [`Self::modal_model_with`] does per call.
    pub fn prepare(
        &self,
        conditions: &StructuralConditions,
    ) -> Result<PreparedStructure, AnalysisError> {
        self.validated()?;
        Ok(match self {
            Self::Distributed(b) => PreparedStructure::Beam(Box::new(RotatingBeam::new(
                b,
                conditions.collective_pitch_rad,
            )?)),
            Self::Modal(b) => PreparedStructure::Modal(b.clone()),
            Self::TypicalSection(b) => PreparedStructure::Fixed(Box::new(
                b.modal_model(conditions.air_density_kg_m3.unwrap_or(0.0))?,
            )),
        })
    }

    /// Modal model at `rotor_speed_rad_s` under `conditions`. An invalid definition is
    /// [`AnalysisError::Invalid`] (checked here too, so that no input can make the numerics
    /// index out of range); numerical failures are [`AnalysisError::Numerical`].
    pub fn modal_model_with(
        &self,
        rotor_speed_rad_s: f64,
        conditions: &StructuralConditions,
    ) -> Result<ModalModel, AnalysisError> {
        self.validated()?;
        match self {
            Self::Distributed(b) => {
                beam_modal_model(b, rotor_speed_rad_s, conditions.collective_pitch_rad)
            }
            Self::Modal(b) => b.modal_model(rotor_speed_rad_s),
            Self::TypicalSection(b) => b.modal_model(conditions.air_density_kg_m3.unwrap_or(0.0)),
        }
    }
}

/// A blade definition prepared for many rotor speeds ([`BladeDefinition::prepare`]).
#[derive(Debug, Clone)]
pub enum PreparedStructure {
    Beam(Box<RotatingBeam>),
    /// The user's modes are interpolated in Ω per call (no assembly to reuse).
    Modal(ModalBlade),
    /// Independent of the rotor speed.
    Fixed(Box<ModalModel>),
}

impl PreparedStructure {
    /// The modal model at `rotor_speed_rad_s`; agrees with
    /// [`BladeDefinition::modal_model_with`] under the prepared conditions to round-off.
    pub fn modal_model(&self, rotor_speed_rad_s: f64) -> Result<ModalModel, AnalysisError> {
        match self {
            Self::Beam(b) => b.modal_model(rotor_speed_rad_s),
            Self::Modal(b) => b.modal_model(rotor_speed_rad_s),
            Self::Fixed(m) => Ok((**m).clone()),
        }
    }
}
