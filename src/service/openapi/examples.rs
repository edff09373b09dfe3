//! The request body examples of the contract: each is accepted by the service and (for an
//! analysis) runs to success (tests/api/openapi.rs sends every one).

use serde_json::Value;

use super::{GenerateError, missing};

/// (operation, example name, summary, the body as JSON).
const EXAMPLES: &[(&str, &str, &str, &str)] = &[
    (
        "createBlade",
        "uniform-hingeless",
        "A uniform hingeless beam by distributed properties (examples/uniform-rotating-beam.json)",
        r#"{"name": "uniform-hingeless", "type": "distributed", "stations": [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}], "root": {"type": "hingeless"}, "element_count": 24, "mode_count": 6}"#,
    ),
    (
        "createRotor",
        "four-bladed",
        "A four-bladed rotor with its blade inline (or the id of a stored blade)",
        r#"{"name": "demo-rotor", "blade": {"type": "distributed", "stations": [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}], "root": {"type": "hingeless"}, "element_count": 24, "mode_count": 6}, "blade_count": 4, "nominal_rotor_speed_rad_s": 40.0, "collective_deg": 8.0, "density_kg_m3": 1.225, "climb_speed_m_s": 0.0}"#,
    ),
    (
        "submitAnalysis",
        "pitch-step-wing",
        "Pitch step of a wing section, Wagner aerodynamics (paper Figure 11)",
        r#"{"analysis": "pitch_step", "section": {"semichord_m": 0.05, "elastic_axis_a_h": -0.5}, "airspeed_m_s": 62.83, "aero_model": "wagner", "pitch_step_deg": 6.0, "duration_s": 0.5}"#,
    ),
    (
        "submitAnalysis",
        "pitch-step-rotor",
        "Pitch step of a four-bladed rotor's tip strip, Wagner++ (paper Table 3)",
        r#"{"analysis": "pitch_step", "section": {"semichord_m": 0.05, "elastic_axis_a_h": -0.5}, "rotor_strip": {"blade_count": 4, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 62.83, "radial_station_m": 1.0}, "density_kg_m3": 1.225, "aero_model": "wagner_inflow_periodic", "pitch_step_deg": 6.0}"#,
    ),
    (
        "submitAnalysis",
        "flutter-sweep-hp1",
        "Flutter sweep of the HP-1 typical section over airspeed (examples/typical-section-hp1.json)",
        r#"{"analysis": "flutter_sweep", "blade": {"type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": -0.2, "static_unbalance_x_alpha": 0.1, "radius_of_gyration_squared": 0.24, "mass_ratio": 20.0, "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0}, "density_kg_m3": 1.225, "sweep": {"unit": "m_s", "from": 0.5, "to": 3.0, "count": 51}, "aero_models": ["quasi_steady", "wagner"]}"#,
    ),
    (
        "submitAnalysis",
        "modes-fan-plot",
        "Fan plot of a uniform hingeless beam (examples/uniform-rotating-beam.json)",
        r#"{"analysis": "modes", "blade": {"type": "distributed", "stations": [{"radius_m": 0.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}, {"radius_m": 1.0, "chord_m": 0.05, "twist_deg": 0.0, "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 1.0, "lag_stiffness_n_m2": 10.0, "torsion_stiffness_n_m2": 100.0, "torsional_inertia_kg_m": 1e-05}], "root": {"type": "hingeless"}, "element_count": 24, "mode_count": 6}, "rotor_speeds": {"unit": "rad_s", "from": 0.0, "to": 12.0, "count": 13}}"#,
    ),
    (
        "submitAnalysis",
        "frequency-response",
        "Harmonic pitch oscillation against reduced frequency (paper Figure 5)",
        r#"{"analysis": "frequency_response", "section": {"semichord_m": 0.5, "elastic_axis_a_h": -0.5}, "airspeed_m_s": 50.0, "motion": "pitch", "aero_models": ["quasi_steady", "wagner"], "frequencies": {"axis": "reduced_frequency", "from": 0.01, "to": 1.0, "count": 100}}"#,
    ),
];

/// Writes every example into its operation's request body.
pub fn apply(doc: &mut Value) -> Result<(), GenerateError> {
    for &(operation, name, summary, body) in EXAMPLES {
        let value: Value = serde_json::from_str(body)
            .map_err(|e| GenerateError(format!("example {name} of {operation}: {e}")))?;
        let content = doc
            .get_mut("paths")
            .and_then(Value::as_object_mut)
            .into_iter()
            .flat_map(|paths| paths.values_mut())
            .filter_map(Value::as_object_mut)
            .flat_map(|item| item.values_mut())
            .find(|op| op["operationId"] == operation)
            .and_then(|op| op.pointer_mut("/requestBody/content/application~1json"))
            .ok_or_else(|| missing(format!("the JSON request body of {operation}")))?;
        content["examples"][name] = serde_json::json!({ "summary": summary, "value": value });
    }
    Ok(())
}
