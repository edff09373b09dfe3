//! The bounds the validators enforce, stated in the request schemas. Every number here is a
//! constant that the validator itself uses (or the zero of its `positive`/`non_negative`
//! check), so the two cannot drift apart; `tests/product/openapi_drift.rs` also sets every bounded
//! field just outside its bound and checks that the validator refuses it at that field, and at
//! the bound, that it accepts it.

use serde_json::{Value, json};

use super::{GenerateError, missing};
use crate::aero::airfoil::{MIN_POLAR_POINTS, POLAR_ALPHA_DEG, PROFILE_DRAG, ZERO_LIFT_ANGLE_DEG};
use crate::analysis::calibration::MAX_ITERATIONS;
use crate::analysis::definitions::{BLADE_COUNT, COLLECTIVE_DEG};
use crate::analysis::flutter_sweep::{
    AIRSTREAM_PITCH_DEG, DAMPING_THRESHOLD, PERIODICITY_ITERATIONS, PERIODICITY_TOLERANCE,
    STRIP_COUNT, SWEEP_COUNT,
};
use crate::analysis::frequency_response::{MAX_FREQUENCIES, THRUST_COEFFICIENT, TRIM_PITCH_DEG};
use crate::analysis::modes::{self, MAX_ROTOR_SPEEDS};
use crate::analysis::pitch_step::{MAX_DURATION_S, OUTPUT_SAMPLES, PITCH_DEG};
use crate::service::routes::MAX_PAGE;
use crate::service::routes::idempotency::IDEMPOTENCY_KEY_LEN;
use crate::structure::distributed::{
    CHORD_FRACTION, DAMPING_RATIO, MAX_ELEMENT_COUNT, PRECONE_DEG, TWIST_DEG,
};
use crate::structure::typical_section::ELASTIC_AXIS_A_H;
use crate::validation::{DIMENSIONLESS_MAXIMUM, physical_range};

/// What a bound applies to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// A property of a component schema; `path` is the property, then `items` for the
    /// elements of an array (`values/items`).
    Property {
        schema: &'static str,
        path: &'static str,
    },
    /// A parameter of an operation.
    Parameter {
        operation: &'static str,
        name: &'static str,
    },
}

/// One bound, as the validator checks it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// `positive`: > 0.
    Positive,
    /// `non_negative`: >= 0.
    NonNegative,
    /// `in_range`: lo <= x <= hi.
    Within(f64, f64),
    /// x <= hi.
    AtMost(f64),
    /// x != 0.
    NonZero,
    /// An integer in lo..=hi.
    Integer(u64, u64),
    /// An integer >= lo.
    IntegerAtLeast(u64),
    /// An array of at least `min` (and at most `max`) items.
    Items(u64, Option<u64>),
    /// An array whose items are all different (the validator's "is listed twice").
    Unique,
    /// A string of lo..=hi visible ASCII characters.
    VisibleAscii(u64, u64),
}

/// A bound on a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    pub target: Target,
    pub bound: Bound,
}

const fn p(schema: &'static str, path: &'static str, bound: Bound) -> Rule {
    Rule {
        target: Target::Property { schema, path },
        bound,
    }
}

const fn within(range: &std::ops::RangeInclusive<f64>) -> Bound {
    Bound::Within(*range.start(), *range.end())
}

const fn integer(lo: usize, hi: usize) -> Bound {
    Bound::Integer(lo as u64, hi as u64)
}

use Bound::{NonNegative, Positive};

/// Every bound of the request schemas.
pub const RULES: &[Rule] = &[
    // flutter_sweep
    p("FlutterSweep", "density_kg_m3", Positive),
    p("FlutterSweep", "pitch_deg", within(&AIRSTREAM_PITCH_DEG)),
    p("FlutterSweep", "aero_models", Bound::Items(1, None)),
    p("FlutterSweep", "aero_models", Bound::Unique),
    p(
        "FlutterSweep",
        "strip_count",
        integer(*STRIP_COUNT.start(), *STRIP_COUNT.end()),
    ),
    p(
        "FlutterSweep",
        "damping_threshold",
        within(&DAMPING_THRESHOLD),
    ),
    p("FlutterSweep", "blade_phases", Bound::Items(1, None)),
    p("FlutterSweep", "blade_phases", Bound::Unique),
    // an index below the blade count, which is at most BLADE_COUNT's end
    p(
        "FlutterSweep",
        "blade_phases/items",
        Bound::Integer(0, *BLADE_COUNT.end() as u64 - 1),
    ),
    p("SweepRange", "from", Positive),
    p("SweepRange", "to", Positive),
    p(
        "SweepRange",
        "count",
        integer(*SWEEP_COUNT.start(), *SWEEP_COUNT.end()),
    ),
    p(
        "PeriodicitySettings",
        "tolerance",
        within(&PERIODICITY_TOLERANCE),
    ),
    p(
        "PeriodicitySettings",
        "max_iterations",
        integer(
            *PERIODICITY_ITERATIONS.start(),
            *PERIODICITY_ITERATIONS.end(),
        ),
    ),
    // rotors
    p(
        "Rotor",
        "blade_count",
        Bound::Integer(*BLADE_COUNT.start() as u64, *BLADE_COUNT.end() as u64),
    ),
    p("Rotor", "nominal_rotor_speed_rad_s", Positive),
    p("Rotor", "nominal_rotor_speed_rpm", Positive),
    p("Rotor", "collective_deg", within(&COLLECTIVE_DEG)),
    p("Rotor", "density_kg_m3", Positive),
    p("Rotor", "climb_speed_m_s", NonNegative),
    // distributed blades
    p("DistributedBlade", "stations", Bound::Items(2, None)),
    p("DistributedBlade", "precone_deg", within(&PRECONE_DEG)),
    p(
        "DistributedBlade",
        "element_count",
        integer(1, MAX_ELEMENT_COUNT),
    ),
    p("DistributedBlade", "mode_count", Bound::IntegerAtLeast(1)),
    p(
        "DistributedBlade",
        "structural_damping_ratio",
        within(&DAMPING_RATIO),
    ),
    p("DistributedStation", "radius_m", NonNegative),
    p("DistributedStation", "chord_m", Positive),
    p("DistributedStation", "twist_deg", within(&TWIST_DEG)),
    p(
        "DistributedStation",
        "elastic_axis_chord_fraction",
        within(&CHORD_FRACTION),
    ),
    p(
        "DistributedStation",
        "center_of_gravity_chord_fraction",
        within(&CHORD_FRACTION),
    ),
    p("DistributedStation", "mass_per_length_kg_m", Positive),
    p("DistributedStation", "flap_stiffness_n_m2", Positive),
    p("DistributedStation", "lag_stiffness_n_m2", Positive),
    p("DistributedStation", "torsion_stiffness_n_m2", Positive),
    p("DistributedStation", "torsional_inertia_kg_m", Positive),
    p("DistributedStation", "flapwise_inertia_kg_m", NonNegative),
    p("ArticulatedRoot", "flap_hinge_offset_m", NonNegative),
    p("ArticulatedRoot", "lag_hinge_offset_m", NonNegative),
    p("ArticulatedRoot", "lag_damper_n_m_s_rad", NonNegative),
    p("ArticulatedRoot", "pitch_link_stiffness_n_m_rad", Positive),
    p("ArticulatedRoot", "flap_hinge_spring_n_m_rad", NonNegative),
    p("ArticulatedRoot", "lag_hinge_spring_n_m_rad", NonNegative),
    p("HingelessRoot", "flap_spring_n_m_rad", Positive),
    p("HingelessRoot", "lag_spring_n_m_rad", Positive),
    p("HingelessRoot", "torsion_spring_n_m_rad", Positive),
    // airfoils
    p("Airfoil", "lift_slope_per_rad", Positive),
    p(
        "Airfoil",
        "zero_lift_angle_deg",
        within(&ZERO_LIFT_ANGLE_DEG),
    ),
    p("Airfoil", "profile_drag_coefficient", within(&PROFILE_DRAG)),
    p(
        "Airfoil",
        "polar",
        Bound::Items(MIN_POLAR_POINTS as u64, None),
    ),
    p("PolarPoint", "alpha_deg", within(&POLAR_ALPHA_DEG)),
    // typical sections
    p("TypicalSection", "semichord_m", Positive),
    p(
        "TypicalSection",
        "elastic_axis_a_h",
        within(&ELASTIC_AXIS_A_H),
    ),
    p("TypicalSection", "radius_of_gyration_squared", Positive),
    p("TypicalSection", "mass_ratio", Positive),
    p("TypicalSection", "mass_per_length_kg_m", Positive),
    p("TypicalSection", "plunge_frequency_rad_s", Positive),
    p("TypicalSection", "pitch_frequency_rad_s", Positive),
    p(
        "TypicalSection",
        "structural_damping_ratio",
        within(&DAMPING_RATIO),
    ),
    // modal blades
    p("ModalBlade", "stations", Bound::Items(2, None)),
    p("ModalBlade", "modes", Bound::Items(1, None)),
    p("ModalStation", "radius_m", NonNegative),
    p("ModalStation", "chord_m", Positive),
    p("ModalStation", "twist_deg", within(&TWIST_DEG)),
    p(
        "ModalStation",
        "elastic_axis_chord_fraction",
        within(&CHORD_FRACTION),
    ),
    p("InputMode", "generalized_mass_kg", Positive),
    p("InputMode", "damping_ratio", within(&DAMPING_RATIO)),
    p("InputMode", "nonrotating_frequency_rad_s", NonNegative),
    p("InputMode", "frequencies", Bound::Items(1, None)),
    p("FrequencyPoint", "rotor_speed_rad_s", NonNegative),
    p("FrequencyPoint", "frequency_rad_s", NonNegative),
    // modes (fan plot)
    p("Modes", "collective_deg", within(&modes::COLLECTIVE_DEG)),
    p("Modes", "air_density_kg_m3", Positive),
    p("RotorSpeeds", "nominal_rad_s", Positive),
    p("RotorSpeeds", "nominal_rpm", Positive),
    p("RotorSpeeds", "from", NonNegative),
    p("RotorSpeeds", "to", NonNegative),
    p("RotorSpeeds", "count", integer(1, MAX_ROTOR_SPEEDS)),
    p(
        "RotorSpeeds",
        "values",
        Bound::Items(1, Some(MAX_ROTOR_SPEEDS as u64)),
    ),
    p("RotorSpeeds", "values/items", NonNegative),
    // pitch_step
    p("PitchStep", "airspeed_m_s", Positive),
    p("PitchStep", "density_kg_m3", Positive),
    p("PitchStep", "initial_pitch_deg", within(&PITCH_DEG)),
    p("PitchStep", "pitch_step_deg", within(&PITCH_DEG)),
    p("PitchStep", "pitch_step_deg", Bound::NonZero),
    p("PitchStep", "ramp_time_s", NonNegative),
    p("PitchStep", "duration_s", Positive),
    p("PitchStep", "duration_s", Bound::AtMost(MAX_DURATION_S)),
    p(
        "PitchStep",
        "output_samples",
        integer(*OUTPUT_SAMPLES.start(), *OUTPUT_SAMPLES.end()),
    ),
    p("Section", "semichord_m", Positive),
    p("Section", "elastic_axis_a_h", within(&ELASTIC_AXIS_A_H)),
    p(
        "RotorStrip",
        "blade_count",
        Bound::Integer(*BLADE_COUNT.start() as u64, *BLADE_COUNT.end() as u64),
    ),
    p("RotorStrip", "rotor_radius_m", Positive),
    p("RotorStrip", "rotor_speed_rad_s", Positive),
    p("RotorStrip", "radial_station_m", Positive),
    p("RotorStrip", "climb_speed_m_s", NonNegative),
    // frequency_response
    p("FrequencyResponse", "airspeed_m_s", Positive),
    p("FrequencyResponse", "density_kg_m3", Positive),
    p("FrequencyResponse", "aero_models", Bound::Items(1, None)),
    p(
        "StripTrim",
        "thrust_coefficient",
        within(&THRUST_COEFFICIENT),
    ),
    p("StripTrim", "pitch_deg", within(&TRIM_PITCH_DEG)),
    p("Frequencies", "from", Positive),
    p("Frequencies", "to", Positive),
    p("Frequencies", "count", integer(1, MAX_FREQUENCIES)),
    p(
        "Frequencies",
        "values",
        Bound::Items(1, Some(MAX_FREQUENCIES as u64)),
    ),
    p("Frequencies", "values/items", Positive),
    // calibration (the damping ratio's open (-1, 1) without zero and the indices below the
    // rotor's blade count are in the fields' descriptions)
    p(
        "Calibration",
        "collective_deg",
        within(&modes::COLLECTIVE_DEG),
    ),
    p("Calibration", "nominal_rad_s", Positive),
    p("Calibration", "nominal_rpm", Positive),
    p("Calibration", "max_iterations", integer(1, MAX_ITERATIONS)),
    p("Target", "rotor_speed", NonNegative),
    p("Target", "frequency", Positive),
    p("Target", "weight", Positive),
    // under a model the speed lies in the flutter_sweep section's range, which starts above 0
    p("DampingTarget", "rotor_speed", Positive),
    p("DampingTarget", "weight", Positive),
    p("OnsetTarget", "percent_nominal", Positive),
    p("OnsetTarget", "weight", Positive),
    // studies: a grid's values are a design variable's, dimensionless
    p(
        "GridAxis",
        "values/items",
        Bound::Within(-DIMENSIONLESS_MAXIMUM, DIMENSIONLESS_MAXIMUM),
    ),
    // parameters
    Rule {
        target: Target::Parameter {
            operation: "listBlades",
            name: "limit",
        },
        bound: Bound::Integer(1, MAX_PAGE as u64),
    },
    Rule {
        target: Target::Parameter {
            operation: "listRotors",
            name: "limit",
        },
        bound: Bound::Integer(1, MAX_PAGE as u64),
    },
    Rule {
        target: Target::Parameter {
            operation: "listAnalyses",
            name: "limit",
        },
        bound: Bound::Integer(1, MAX_PAGE as u64),
    },
    Rule {
        target: Target::Parameter {
            operation: "listStudies",
            name: "limit",
        },
        bound: Bound::Integer(1, MAX_PAGE as u64),
    },
    Rule {
        target: Target::Parameter {
            operation: "submitStudy",
            name: "Idempotency-Key",
        },
        bound: Bound::VisibleAscii(
            *IDEMPOTENCY_KEY_LEN.start() as u64,
            *IDEMPOTENCY_KEY_LEN.end() as u64,
        ),
    },
    Rule {
        target: Target::Parameter {
            operation: "getAnalysis",
            name: "wait",
        },
        bound: NonNegative,
    },
    Rule {
        target: Target::Parameter {
            operation: "submitAnalysis",
            name: "Idempotency-Key",
        },
        bound: Bound::VisibleAscii(
            *IDEMPOTENCY_KEY_LEN.start() as u64,
            *IDEMPOTENCY_KEY_LEN.end() as u64,
        ),
    },
];

/// The schema a rule's target names.
fn target_mut<'a>(doc: &'a mut Value, target: &Target) -> Result<&'a mut Value, GenerateError> {
    match *target {
        Target::Property { schema, path } => {
            let mut node = doc
                .pointer_mut(&format!("/components/schemas/{schema}"))
                .ok_or_else(|| missing(format!("schema {schema}")))?;
            for segment in path.split('/') {
                node = if segment == "items" {
                    node.get_mut("items")
                } else {
                    node.get_mut("properties").and_then(|p| p.get_mut(segment))
                }
                .ok_or_else(|| missing(format!("{schema}.{path}")))?;
            }
            Ok(node)
        }
        Target::Parameter { operation, name } => {
            let paths = doc
                .get_mut("paths")
                .and_then(Value::as_object_mut)
                .ok_or_else(|| missing("paths"))?;
            paths
                .values_mut()
                .filter_map(Value::as_object_mut)
                .flat_map(|item| item.values_mut())
                .filter(|op| op["operationId"] == operation)
                .filter_map(|op| op.get_mut("parameters").and_then(Value::as_array_mut))
                .flat_map(|params| params.iter_mut())
                .find(|param| param["name"] == name)
                .and_then(|param| param.get_mut("schema"))
                .ok_or_else(|| missing(format!("parameter {name} of {operation}")))
        }
    }
}

/// The name whose unit gives a property's physical range (crate::validation::physical_range):
/// the property, or for the items of an array the array.
fn quantity(target: &Target) -> &'static str {
    match *target {
        Target::Property { path, .. } => path.split('/').rfind(|s| *s != "items").unwrap_or(path),
        Target::Parameter { name, .. } => name,
    }
}

/// Writes every rule into the document.
pub fn apply(doc: &mut Value) -> Result<(), GenerateError> {
    for rule in RULES {
        let node = target_mut(doc, &rule.target)?;
        // a positive or non-negative quantity is bounded by its unit, as the validator does
        let (smallest, largest) = physical_range(quantity(&rule.target));
        let physical = matches!(rule.target, Target::Property { .. });
        match rule.bound {
            Bound::Positive if physical => {
                node["minimum"] = json!(smallest);
                node["maximum"] = json!(largest);
            }
            Bound::NonNegative if physical => {
                node["minimum"] = json!(0);
                node["maximum"] = json!(largest);
            }
            Bound::Positive => node["exclusiveMinimum"] = json!(0),
            Bound::NonNegative => node["minimum"] = json!(0),
            Bound::Within(lo, hi) => {
                node["minimum"] = json!(lo);
                node["maximum"] = json!(hi);
            }
            Bound::AtMost(hi) => node["maximum"] = json!(hi),
            Bound::NonZero => node["not"] = json!({ "const": 0 }),
            Bound::Integer(lo, hi) => {
                node["minimum"] = json!(lo);
                node["maximum"] = json!(hi);
            }
            Bound::IntegerAtLeast(lo) => node["minimum"] = json!(lo),
            Bound::Items(lo, hi) => {
                node["minItems"] = json!(lo);
                if let Some(hi) = hi {
                    node["maxItems"] = json!(hi);
                }
            }
            Bound::Unique => node["uniqueItems"] = json!(true),
            Bound::VisibleAscii(lo, hi) => node["pattern"] = json!(format!("^[!-~]{{{lo},{hi}}}$")),
        }
    }
    Ok(())
}
