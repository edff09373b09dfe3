//! What the analysis tests share: the shipped examples as JSON, and running a flutter-sweep
//! document to its typed output. Each test target uses a subset, hence `dead_code` allowed.
#![allow(dead_code)]

use std::path::Path;

use rotorflutter::analysis::flutter_sweep::{FlutterSweepOutput, OnsetRecord};
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::Value;

/// `examples/<name>` as JSON.
pub fn example(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Validates and runs a `flutter_sweep` document; panics (naming the problem) on anything else.
pub fn run_sweep(value: Value) -> FlutterSweepOutput {
    let doc = AnalysisDocument::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    match with_silent_control(|c| doc.run(c)).unwrap_or_else(|e| panic!("{e}")) {
        AnalysisOutput::FlutterSweep(o) => *o,
        _ => panic!("not a flutter sweep"),
    }
}

/// Every onset of one aerodynamic model, in increasing parameter order.
pub fn onsets_of<'a>(out: &'a FlutterSweepOutput, model: &str) -> Vec<&'a OnsetRecord> {
    out.onsets
        .iter()
        .filter(|o| o.aero_model.name() == model)
        .collect()
}

/// The lowest onset of one aerodynamic model.
pub fn first_onset<'a>(out: &'a FlutterSweepOutput, model: &str) -> &'a OnsetRecord {
    onsets_of(out, model)
        .into_iter()
        .next()
        .unwrap_or_else(|| panic!("no {model} onset in {:?}", out.onsets))
}

/// The rotor of Johnson's Lock-number case: a uniform blade of chord 0.1 m, radius 2 m and
/// 1 kg/m, flap and lag hinges on the axis, 4 blades, zero collective, 4 modes.
pub fn articulated_rotor_on_the_axis(density_kg_m3: f64, nominal_rotor_speed_rad_s: f64) -> Value {
    let station = |radius_m: f64| {
        serde_json::json!({"radius_m": radius_m, "chord_m": 0.1, "elastic_axis_chord_fraction": 0.25,
               "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 1.0,
               "flap_stiffness_n_m2": 1e5, "lag_stiffness_n_m2": 1e6, "torsion_stiffness_n_m2": 1e5,
               "torsional_inertia_kg_m": 1e-4})
    };
    serde_json::json!({
        "blade": {"type": "distributed", "stations": [station(0.0), station(2.0)], "mode_count": 4,
                  "root": {"type": "articulated", "flap_hinge_offset_m": 0.0, "lag_hinge_offset_m": 0.0,
                           "pitch_link_stiffness_n_m_rad": 1e5}},
        "blade_count": 4, "nominal_rotor_speed_rad_s": nominal_rotor_speed_rad_s,
        "collective_deg": 0.0, "density_kg_m3": density_kg_m3})
}
