//! The `"distributed"` blade definition: stations of sectional properties along the span, a
//! root condition and precone. Its modes come from the rotating finite-element beam
//! ([`crate::structure::beam`]).
//!
//! Geometry (blade frame B, see the beam module): a station's reference point, the elastic
//! axis (EA), lies at (`radius_m`, `sweep_offset_m`, `droop_offset_m`): `sweep_offset_m` is
//! in-plane and positive toward the leading edge, i.e. in the direction of rotation (a
//! swept-back tip has a negative offset); `droop_offset_m` is out-of-plane, positive up (the
//! thrust direction; an anhedral tip has a negative offset). Chordwise positions are fractions
//! of the chord from the leading edge. Between stations every property and offset varies
//! linearly with radius.

use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

use crate::aero::Airfoil;
use crate::structure::section::{AerodynamicSpan, SectionGeometry, interpolate, nearest};
use crate::validation::Validator;

/// Default number of beam elements: the first three flap frequencies of a uniform cantilever
/// are within 0.01 % and the fifth within 0.1 % with 24 Hermite elements.
pub const DEFAULT_ELEMENT_COUNT: usize = 24;
/// Default number of retained modes.
pub const DEFAULT_MODE_COUNT: usize = 8;
/// Largest element count accepted (cost of one modal solve grows with its cube).
pub const MAX_ELEMENT_COUNT: usize = 400;

// The bounds the validator enforces; the OpenAPI schema states the same constants
// (src/service/openapi/bounds.rs).
/// Precone [deg].
pub const PRECONE_DEG: RangeInclusive<f64> = -20.0..=20.0;
/// Built-in twist of a station [deg] (also of a modal blade's station).
pub const TWIST_DEG: RangeInclusive<f64> = -90.0..=90.0;
/// A position on the chord from the leading edge (elastic axis, CG).
pub const CHORD_FRACTION: RangeInclusive<f64> = 0.0..=1.0;
/// A viscous damping ratio (structural, modal, of a typical section's springs).
pub const DAMPING_RATIO: RangeInclusive<f64> = 0.0..=0.999;

/// One spanwise station of sectional properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DistributedStation {
    /// Distance from the rotation axis, measured along the undeformed (preconed) blade axis.
    pub radius_m: f64,
    pub chord_m: f64,
    /// Built-in twist, positive nose-up.
    #[serde(default)]
    pub twist_deg: f64,
    /// Elastic axis (shear centre, also taken as the tension centre) from the leading edge.
    pub elastic_axis_chord_fraction: f64,
    /// Sectional centre of gravity from the leading edge.
    pub center_of_gravity_chord_fraction: f64,
    pub mass_per_length_kg_m: f64,
    /// EI for out-of-plane (flapwise) bending: about the chordwise principal axis.
    pub flap_stiffness_n_m2: f64,
    /// EI for in-plane (chordwise, lag) bending: about the principal axis normal to the chord.
    pub lag_stiffness_n_m2: f64,
    /// GJ.
    pub torsion_stiffness_n_m2: f64,
    /// Polar mass moment of inertia per length about the elastic axis, Σ m (η² + ζ²).
    pub torsional_inertia_kg_m: f64,
    /// The part of `torsional_inertia_kg_m` that comes from mass spread through the thickness,
    /// Σ m ζ² (ζ normal to the chord). Default 0: the thin-section limit, in which the whole
    /// inertia is chordwise and the propeller moment stiffens torsion by Ω²·I.
    #[serde(default)]
    pub flapwise_inertia_kg_m: f64,
    /// In-plane offset of the elastic axis from the radial line, positive toward the leading
    /// edge (direction of rotation).
    #[serde(default)]
    pub sweep_offset_m: f64,
    /// Out-of-plane offset of the elastic axis, positive up (thrust direction).
    #[serde(default)]
    pub droop_offset_m: f64,
    /// Steady airfoil data; default the thin airfoil.
    #[serde(default)]
    pub airfoil: Option<Airfoil>,
}

/// Articulated root: flap and lag hinges between the rotation axis and the blade root, then a
/// pitch bearing restrained by the pitch link. The hinges are joined to the blade root (the
/// first station) by rigid massless links.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ArticulatedRoot {
    /// Flap hinge distance from the rotation axis (0 ≤ e ≤ first station radius).
    pub flap_hinge_offset_m: f64,
    /// Lag hinge distance from the rotation axis (0 ≤ e ≤ first station radius).
    pub lag_hinge_offset_m: f64,
    /// Viscous lag damper, moment per lag rate about the lag hinge.
    #[serde(default)]
    pub lag_damper_n_m_s_rad: f64,
    /// Torsional stiffness of the pitch link about the pitch bearing.
    pub pitch_link_stiffness_n_m_rad: f64,
    /// Optional flap hinge spring (default 0: a free hinge).
    #[serde(default)]
    pub flap_hinge_spring_n_m_rad: f64,
    /// Optional lag hinge spring (default 0).
    #[serde(default)]
    pub lag_hinge_spring_n_m_rad: f64,
}

/// Hingeless root: the first station is clamped, unless a root spring is given for a rotation,
/// which then becomes a spring-restrained degree of freedom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct HingelessRoot {
    #[serde(default)]
    pub flap_spring_n_m_rad: Option<f64>,
    #[serde(default)]
    pub lag_spring_n_m_rad: Option<f64>,
    /// Torsional root spring, e.g. a pitch link on a hingeless hub.
    #[serde(default)]
    pub torsion_spring_n_m_rad: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum BladeRoot {
    Articulated(ArticulatedRoot),
    Hingeless(HingelessRoot),
}

// Read by its tag and then its body, as BladeDefinition is (crate::validation::located).
impl<'de> Deserialize<'de> for BladeRoot {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use crate::validation::{body_as, tagged_body};
        let (kind, body) = tagged_body(deserializer, &["articulated", "hingeless"])?;
        match kind {
            "articulated" => body_as(body).map(Self::Articulated),
            _ => body_as(body).map(Self::Hingeless),
        }
    }
}

/// A blade described by distributed properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DistributedBlade {
    /// At least two, radius strictly increasing; the first is the blade root, the last the tip.
    pub stations: Vec<DistributedStation>,
    pub root: BladeRoot,
    /// Precone: the blade axis is tilted up out of the rotor plane by this angle.
    #[serde(default)]
    pub precone_deg: f64,
    #[serde(default = "default_element_count")]
    pub element_count: usize,
    #[serde(default = "default_mode_count")]
    pub mode_count: usize,
    /// Viscous modal damping ratio added to every mode (ζ_s: 2·ζ_s·ω on the modal diagonal).
    #[serde(default)]
    pub structural_damping_ratio: f64,
    /// Inboard end of the aerodynamic surface; default the first station.
    #[serde(default)]
    pub root_cutout_m: Option<f64>,
}

fn default_element_count() -> usize {
    DEFAULT_ELEMENT_COUNT
}
fn default_mode_count() -> usize {
    DEFAULT_MODE_COUNT
}

/// Sectional properties at one radius, interpolated (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BeamSection {
    pub mass_per_length_kg_m: f64,
    pub flap_stiffness_n_m2: f64,
    pub lag_stiffness_n_m2: f64,
    pub torsion_stiffness_n_m2: f64,
    pub torsional_inertia_kg_m: f64,
    pub flapwise_inertia_kg_m: f64,
    pub chord_m: f64,
    pub twist_rad: f64,
    /// Centre of gravity ahead of (toward the leading edge from) the elastic axis [m].
    pub cg_ahead_of_ea_m: f64,
    pub sweep_offset_m: f64,
    pub droop_offset_m: f64,
}

/// Largest angle between the reference line and the radial direction that is accepted.
const MAX_REFERENCE_LINE_ANGLE_DEG: f64 = 60.0;

impl DistributedBlade {
    pub fn root_radius_m(&self) -> f64 {
        self.stations.first().map_or(0.0, |s| s.radius_m)
    }

    pub fn tip_radius_m(&self) -> f64 {
        self.stations.last().map_or(0.0, |s| s.radius_m)
    }

    pub fn aerodynamic_span(&self) -> AerodynamicSpan {
        AerodynamicSpan {
            root_radius_m: self.root_cutout_m.unwrap_or(self.root_radius_m()),
            tip_radius_m: self.tip_radius_m(),
        }
    }

    fn radii(&self) -> Vec<f64> {
        self.stations.iter().map(|s| s.radius_m).collect()
    }

    fn column(&self, f: impl Fn(&DistributedStation) -> f64) -> Vec<f64> {
        self.stations.iter().map(f).collect()
    }

    /// Interpolated property `f` at `radius_m`.
    fn at(&self, radius_m: f64, f: impl Fn(&DistributedStation) -> f64) -> f64 {
        interpolate(&self.radii(), &self.column(f), radius_m)
    }

    pub fn section_at(&self, radius_m: f64) -> SectionGeometry {
        let chord_m = self.at(radius_m, |s| s.chord_m);
        let x_ea = self.at(radius_m, |s| s.elastic_axis_chord_fraction);
        let airfoil = self.stations[nearest(&self.radii(), radius_m)]
            .airfoil
            .clone()
            .unwrap_or_default();
        SectionGeometry {
            radius_m,
            chord_m,
            semichord_m: 0.5 * chord_m,
            twist_rad: self.at(radius_m, |s| s.twist_deg).to_radians(),
            elastic_axis_a_h: 2.0 * x_ea - 1.0,
            airfoil,
        }
    }

    /// All sectional properties at `radius_m` (one segment search, then linear in radius;
    /// clamped to the end stations). Called at every quadrature point of the beam.
    pub(crate) fn beam_section_at(&self, radius_m: f64) -> BeamSection {
        let st = &self.stations;
        let last = st.len() - 1;
        let (a, b, t) = if st.len() == 1 || radius_m <= st[0].radius_m {
            (0, 0, 0.0)
        } else if radius_m >= st[last].radius_m {
            (last, last, 0.0)
        } else {
            let upper = st
                .partition_point(|s| s.radius_m <= radius_m)
                .clamp(1, last);
            let (p, q) = (&st[upper - 1], &st[upper]);
            (
                upper - 1,
                upper,
                (radius_m - p.radius_m) / (q.radius_m - p.radius_m),
            )
        };
        let (p, q) = (&st[a], &st[b]);
        let lerp = |f: fn(&DistributedStation) -> f64| f(p) + t * (f(q) - f(p));
        let chord_m = lerp(|s| s.chord_m);
        let x_ea = lerp(|s| s.elastic_axis_chord_fraction);
        let x_cg = lerp(|s| s.center_of_gravity_chord_fraction);
        BeamSection {
            mass_per_length_kg_m: lerp(|s| s.mass_per_length_kg_m),
            flap_stiffness_n_m2: lerp(|s| s.flap_stiffness_n_m2),
            lag_stiffness_n_m2: lerp(|s| s.lag_stiffness_n_m2),
            torsion_stiffness_n_m2: lerp(|s| s.torsion_stiffness_n_m2),
            torsional_inertia_kg_m: lerp(|s| s.torsional_inertia_kg_m),
            flapwise_inertia_kg_m: lerp(|s| s.flapwise_inertia_kg_m),
            chord_m,
            twist_rad: lerp(|s| s.twist_deg).to_radians(),
            cg_ahead_of_ea_m: (x_ea - x_cg) * chord_m,
            sweep_offset_m: lerp(|s| s.sweep_offset_m),
            droop_offset_m: lerp(|s| s.droop_offset_m),
        }
    }

    /// Records every non-physical or inconsistent field.
    pub fn validate(&self, v: &mut Validator) {
        if self.stations.len() < 2 {
            v.error("stations", "needs at least two stations (root and tip)");
        }
        v.at("stations", |v| {
            for (i, s) in self.stations.iter().enumerate() {
                v.at(i, |v| validate_station(s, v));
                if i > 0 {
                    let p = &self.stations[i - 1];
                    if s.radius_m.is_finite()
                        && p.radius_m.is_finite()
                        && s.radius_m <= p.radius_m
                    {
                        v.at(i, |v| {
                            v.error("radius_m", "station radii must increase strictly")
                        });
                    } else if s.radius_m > p.radius_m {
                        let dr = s.radius_m - p.radius_m;
                        let limit = MAX_REFERENCE_LINE_ANGLE_DEG.to_radians().tan();
                        let check = |v: &mut Validator, field: &str, d: f64| {
                            if d.is_finite() && (d / dr).abs() > limit {
                                v.error(
                                    field,
                                    format!(
                                        "the reference line between stations {} and {i} is inclined \
                                         more than {MAX_REFERENCE_LINE_ANGLE_DEG}° to the radial direction",
                                        i - 1
                                    ),
                                );
                            }
                        };
                        v.at(i, |v| {
                            check(v, "sweep_offset_m", s.sweep_offset_m - p.sweep_offset_m);
                            check(v, "droop_offset_m", s.droop_offset_m - p.droop_offset_m);
                        });
                    }
                }
            }
        });
        let root_r = self.root_radius_m();
        v.at("root", |v| match &self.root {
            BladeRoot::Articulated(a) => {
                for (field, e) in [
                    ("flap_hinge_offset_m", a.flap_hinge_offset_m),
                    ("lag_hinge_offset_m", a.lag_hinge_offset_m),
                ] {
                    v.non_negative(field, e);
                    if e.is_finite() && root_r.is_finite() && e > root_r {
                        v.error(
                            field,
                            format!(
                                "the hinge lies outboard of the blade root (first station at {root_r} m); \
                                 it must lie between the rotation axis and the first station"
                            ),
                        );
                    }
                }
                v.non_negative("lag_damper_n_m_s_rad", a.lag_damper_n_m_s_rad);
                v.positive("pitch_link_stiffness_n_m_rad", a.pitch_link_stiffness_n_m_rad);
                v.non_negative("flap_hinge_spring_n_m_rad", a.flap_hinge_spring_n_m_rad);
                v.non_negative("lag_hinge_spring_n_m_rad", a.lag_hinge_spring_n_m_rad);
            }
            BladeRoot::Hingeless(h) => {
                for (field, k) in [
                    ("flap_spring_n_m_rad", h.flap_spring_n_m_rad),
                    ("lag_spring_n_m_rad", h.lag_spring_n_m_rad),
                    ("torsion_spring_n_m_rad", h.torsion_spring_n_m_rad),
                ] {
                    if let Some(k) = k {
                        v.positive(field, k);
                    }
                }
            }
        });
        v.in_range(
            "precone_deg",
            self.precone_deg,
            *PRECONE_DEG.start(),
            *PRECONE_DEG.end(),
        );
        if self.element_count == 0 || self.element_count > MAX_ELEMENT_COUNT {
            v.error(
                "element_count",
                format!(
                    "must lie in [1, {MAX_ELEMENT_COUNT}] (got {})",
                    self.element_count
                ),
            );
        }
        if self.mode_count == 0 {
            v.error("mode_count", "must be at least 1");
        } else if self.element_count > 0 && self.mode_count > self.element_count.saturating_mul(5) {
            // saturating: element_count is user input and may be absurdly large (it is
            // rejected above, but every check runs so that all errors are reported at once).
            v.error(
                "mode_count",
                format!(
                    "cannot exceed the beam's {} degrees of freedom (5 per element); raise element_count",
                    self.element_count.saturating_mul(5)
                ),
            );
        }
        v.in_range(
            "structural_damping_ratio",
            self.structural_damping_ratio,
            *DAMPING_RATIO.start(),
            *DAMPING_RATIO.end(),
        );
        if let Some(rc) = self.root_cutout_m {
            let (r0, tip) = (root_r, self.tip_radius_m());
            if v.finite("root_cutout_m", rc) && !(rc >= r0 && rc < tip) {
                v.error(
                    "root_cutout_m",
                    format!("must lie in [{r0}, {tip}) m, between the first and last station"),
                );
            }
        }
    }
}

fn validate_station(s: &DistributedStation, v: &mut Validator) {
    v.non_negative("radius_m", s.radius_m);
    v.positive("chord_m", s.chord_m);
    v.in_range(
        "twist_deg",
        s.twist_deg,
        *TWIST_DEG.start(),
        *TWIST_DEG.end(),
    );
    v.in_range(
        "elastic_axis_chord_fraction",
        s.elastic_axis_chord_fraction,
        *CHORD_FRACTION.start(),
        *CHORD_FRACTION.end(),
    );
    v.in_range(
        "center_of_gravity_chord_fraction",
        s.center_of_gravity_chord_fraction,
        *CHORD_FRACTION.start(),
        *CHORD_FRACTION.end(),
    );
    v.positive("mass_per_length_kg_m", s.mass_per_length_kg_m);
    v.positive("flap_stiffness_n_m2", s.flap_stiffness_n_m2);
    v.positive("lag_stiffness_n_m2", s.lag_stiffness_n_m2);
    v.positive("torsion_stiffness_n_m2", s.torsion_stiffness_n_m2);
    v.positive("torsional_inertia_kg_m", s.torsional_inertia_kg_m);
    v.non_negative("flapwise_inertia_kg_m", s.flapwise_inertia_kg_m);
    v.finite("sweep_offset_m", s.sweep_offset_m);
    v.finite("droop_offset_m", s.droop_offset_m);
    if let Some(a) = &s.airfoil {
        v.at("airfoil", |v| a.validate(v));
    }
    // Parallel-axis theorem: the chordwise inertia about the CG must not be negative.
    let offset = (s.elastic_axis_chord_fraction - s.center_of_gravity_chord_fraction) * s.chord_m;
    let chordwise_about_cg = s.torsional_inertia_kg_m
        - s.flapwise_inertia_kg_m
        - s.mass_per_length_kg_m * offset * offset;
    if chordwise_about_cg.is_finite()
        && s.torsional_inertia_kg_m > 0.0
        && s.mass_per_length_kg_m > 0.0
    {
        if s.flapwise_inertia_kg_m >= s.torsional_inertia_kg_m {
            v.error(
                "flapwise_inertia_kg_m",
                "must be smaller than torsional_inertia_kg_m (it is part of it)",
            );
        } else if chordwise_about_cg < -1e-9 * s.torsional_inertia_kg_m {
            v.error(
                "torsional_inertia_kg_m",
                format!(
                    "is smaller than mass × (CG offset from the elastic axis)² + flapwise inertia = {:.6} kg·m: \
                     the inertia about the centre of gravity would be negative",
                    s.torsional_inertia_kg_m - chordwise_about_cg
                ),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::section::interpolate;

    #[test]
    fn beam_section_interpolation_agrees_with_the_table_interpolation() {
        let station = |r: f64, c: f64, k: f64| DistributedStation {
            radius_m: r,
            chord_m: c,
            twist_deg: -k,
            elastic_axis_chord_fraction: 0.25,
            center_of_gravity_chord_fraction: 0.3,
            mass_per_length_kg_m: 2.0 * k,
            flap_stiffness_n_m2: 1.0,
            lag_stiffness_n_m2: 1.0,
            torsion_stiffness_n_m2: 1.0,
            torsional_inertia_kg_m: 1.0,
            flapwise_inertia_kg_m: 0.0,
            sweep_offset_m: k,
            droop_offset_m: 0.0,
            airfoil: None,
        };
        let blade = DistributedBlade {
            stations: vec![
                station(0.5, 0.4, 1.0),
                station(2.0, 0.3, 3.0),
                station(5.0, 0.2, 4.0),
            ],
            root: BladeRoot::Hingeless(HingelessRoot::default()),
            precone_deg: 0.0,
            element_count: 4,
            mode_count: 4,
            structural_damping_ratio: 0.0,
            root_cutout_m: None,
        };
        let radii = [0.5, 2.0, 5.0];
        for r in [0.0, 0.5, 1.1, 2.0, 3.7, 5.0, 6.0] {
            let s = blade.beam_section_at(r);
            let chord = interpolate(&radii, &[0.4, 0.3, 0.2], r);
            assert!((s.chord_m - chord).abs() < 1e-14);
            assert!((s.sweep_offset_m - interpolate(&radii, &[1.0, 3.0, 4.0], r)).abs() < 1e-14);
            assert!(
                (s.cg_ahead_of_ea_m + 0.05 * chord).abs() < 1e-14,
                "CG 5 % chord aft"
            );
            assert!(
                (s.twist_rad + interpolate(&radii, &[1.0, 3.0, 4.0], r).to_radians()).abs() < 1e-14
            );
        }
    }
}
