//! The committed contract is the generated one: `openapi/openapi.yaml` must equal what the code
//! generates (src/service/openapi). Regenerate it with
//! `cargo run --bin rotorflutter -- openapi > openapi/openapi.yaml`, or run this test with
//! `UPDATE_OPENAPI=1`.

const COMMITTED: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.yaml");

#[test]
fn the_committed_openapi_yaml_is_what_the_code_generates() {
    let generated = rotorflutter::service::app::openapi_yaml().expect("the document generates");
    if std::env::var_os("UPDATE_OPENAPI").is_some() {
        std::fs::write(COMMITTED, &generated).expect("write openapi/openapi.yaml");
        return;
    }
    let committed = std::fs::read_to_string(COMMITTED).expect("openapi/openapi.yaml");
    if committed != generated {
        let line = committed
            .lines()
            .zip(generated.lines())
            .position(|(a, b)| a != b)
            .map_or_else(
                || committed.lines().count().min(generated.lines().count()) + 1,
                |i| i + 1,
            );
        panic!(
            "openapi/openapi.yaml differs from what the code generates (first at line {line}: \
             committed {:?}, generated {:?}). Regenerate it: \
             `cargo run --bin rotorflutter -- openapi > openapi/openapi.yaml` \
             (or `UPDATE_OPENAPI=1 cargo test --test product openapi_drift`)",
            committed.lines().nth(line - 1).unwrap_or(""),
            generated.lines().nth(line - 1).unwrap_or(""),
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Every bound of the schemas is the validator's: for each rule of
// rotorflutter::service::openapi::bounds::RULES, a valid document with the bounded field is
// changed at that field only. Just outside the bound the validator must name that field (the
// schema is not looser than the service); at the bound itself it must not (the service is not
// stricter than the schema).

use rotorflutter::analysis::AnalysisDocument;
use rotorflutter::service::openapi::bounds::{Bound, RULES, Target};
use rotorflutter::service::study;
use serde_json::{Value, json};

fn station(radius_m: f64) -> Value {
    json!({
        "radius_m": radius_m, "chord_m": 0.1, "twist_deg": 2.0,
        "elastic_axis_chord_fraction": 0.25, "center_of_gravity_chord_fraction": 0.25,
        "mass_per_length_kg_m": 1.0, "flap_stiffness_n_m2": 10.0, "lag_stiffness_n_m2": 100.0,
        "torsion_stiffness_n_m2": 10.0, "torsional_inertia_kg_m": 0.002,
        "flapwise_inertia_kg_m": 0.0001,
        "airfoil": {
            "lift_slope_per_rad": 6.0, "zero_lift_angle_deg": -1.0,
            "profile_drag_coefficient": 0.01,
            "polar": [
                {"alpha_deg": -10.0, "lift_coefficient": -1.0},
                {"alpha_deg": 10.0, "lift_coefficient": 1.0}
            ]
        }
    })
}

fn articulated_blade() -> Value {
    json!({
        "type": "distributed",
        "stations": [station(0.1), station(1.0)],
        "root": {
            "type": "articulated", "flap_hinge_offset_m": 0.05, "lag_hinge_offset_m": 0.05,
            "lag_damper_n_m_s_rad": 1.0, "pitch_link_stiffness_n_m_rad": 100.0,
            "flap_hinge_spring_n_m_rad": 1.0, "lag_hinge_spring_n_m_rad": 1.0
        },
        "precone_deg": 1.0, "element_count": 8, "mode_count": 4,
        "structural_damping_ratio": 0.01
    })
}

fn rotor_sweep(nominal: (&str, f64)) -> Value {
    json!({
        "analysis": "flutter_sweep",
        "rotor": {
            "blade": articulated_blade(), "blade_count": 64, nominal.0: nominal.1,
            "collective_deg": 2.0, "density_kg_m3": 1.2, "climb_speed_m_s": 1.0
        },
        "sweep": {"unit": "percent_nominal", "from": 50.0, "to": 150.0, "count": 3},
        "aero_models": ["wagner", "wagner_inflow"],
        "strip_count": 4, "damping_threshold": 0.0,
        "periodicity": {"tolerance": 1e-6, "max_iterations": 25},
        "blade_phases": [0, 1]
    })
}

fn typical_section(mass: (&str, f64)) -> Value {
    json!({
        "analysis": "flutter_sweep",
        "blade": {
            "type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": -0.2,
            "static_unbalance_x_alpha": 0.1, "radius_of_gyration_squared": 0.24,
            mass.0: mass.1, "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0,
            "structural_damping_ratio": 0.01
        },
        "density_kg_m3": 1.225, "pitch_deg": 1.0,
        "sweep": {"unit": "m_s", "from": 0.5, "to": 3.0, "count": 3}
    })
}

fn hingeless_modes() -> Value {
    json!({
        "analysis": "modes",
        "blade": {
            "type": "distributed", "stations": [station(0.0), station(1.0)],
            "root": {"type": "hingeless", "flap_spring_n_m_rad": 1e3,
                     "lag_spring_n_m_rad": 1e3, "torsion_spring_n_m_rad": 1e3}
        },
        "rotor_speeds": {"unit": "percent_nominal", "nominal_rad_s": 10.0,
                         "from": 0.0, "to": 100.0, "count": 3},
        "collective_deg": 1.0, "air_density_kg_m3": 1.2
    })
}

fn modal_modes() -> Value {
    json!({
        "analysis": "modes",
        "blade": {
            "type": "modal",
            "stations": [
                {"radius_m": 0.1, "chord_m": 0.1, "twist_deg": 1.0, "elastic_axis_chord_fraction": 0.25},
                {"radius_m": 1.0, "chord_m": 0.1, "twist_deg": 1.0, "elastic_axis_chord_fraction": 0.25}
            ],
            "modes": [
                {"nonrotating_frequency_rad_s": 5.0, "southwell_coefficient": 1.0,
                 "generalized_mass_kg": 1.0, "damping_ratio": 0.01,
                 "flap_m": [0.0, 1.0], "pitch_rad": [0.0, 0.0]},
                {"frequencies": [{"rotor_speed_rad_s": 0.0, "frequency_rad_s": 20.0},
                                 {"rotor_speed_rad_s": 10.0, "frequency_rad_s": 22.0}],
                 "generalized_mass_kg": 1.0, "flap_m": [0.0, 0.0], "pitch_rad": [0.0, 1.0]}
            ]
        },
        "rotor_speeds": {"unit": "rpm", "nominal_rpm": 100.0, "values": [0.0, 50.0, 100.0]}
    })
}

fn pitch_step_wing() -> Value {
    json!({
        "analysis": "pitch_step",
        "section": {"semichord_m": 0.05, "elastic_axis_a_h": -0.5},
        "airspeed_m_s": 60.0, "density_kg_m3": 1.2, "initial_pitch_deg": 1.0,
        "pitch_step_deg": 2.0, "ramp_time_s": 0.01, "duration_s": 0.5, "output_samples": 50
    })
}

fn pitch_step_rotor() -> Value {
    json!({
        "analysis": "pitch_step",
        "section": {"semichord_m": 0.05},
        "rotor_strip": {"blade_count": 4, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 60.0,
                        "radial_station_m": 0.9, "climb_speed_m_s": 1.0},
        "pitch_step_deg": 2.0
    })
}

fn response_wing() -> Value {
    json!({
        "analysis": "frequency_response",
        "section": {"semichord_m": 0.5},
        "airspeed_m_s": 50.0, "density_kg_m3": 1.2, "motion": "pitch",
        "aero_models": ["wagner"],
        "frequencies": {"axis": "reduced_frequency", "from": 0.1, "to": 1.0, "count": 3}
    })
}

fn response_strip(trim: (&str, f64)) -> Value {
    json!({
        "analysis": "frequency_response",
        "section": {"semichord_m": 0.05},
        "rotor_strip": {"blade_count": 4, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 60.0},
        "trim": {trim.0: trim.1},
        "motion": "plunge",
        "frequencies": {"axis": "per_rev", "values": [0.5, 1.0]}
    })
}

/// A shipped calibration, with every optional number the rules bound given explicitly.
fn calibration(name: &str) -> Value {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["max_iterations"] = json!(50);
    for list in ["targets", "damping_targets", "onset_targets"] {
        for target in doc
            .get_mut(list)
            .and_then(Value::as_array_mut)
            .into_iter()
            .flatten()
        {
            target["weight"] = json!(1.0);
        }
    }
    doc
}

/// A study of the typical section over a grid of one variable that the base does not define.
fn grid_study() -> Value {
    json!({
        "base": typical_section(("mass_ratio", 20.0)),
        "grid": [{"name": "xa", "property": "cg_position", "operation": "offset",
                  "values": [0.0, 0.01]}]
    })
}

/// Where each schema is found in the sample documents: (document, pointer of the object).
fn instances(schema: &str) -> Vec<(Value, &'static str)> {
    let rotors = || {
        vec![
            rotor_sweep(("nominal_rotor_speed_rad_s", 40.0)),
            rotor_sweep(("nominal_rotor_speed_rpm", 400.0)),
        ]
    };
    let at = |docs: Vec<Value>, pointer: &'static str| {
        docs.into_iter().map(|d| (d, pointer)).collect::<Vec<_>>()
    };
    let sections = || {
        vec![
            typical_section(("mass_ratio", 20.0)),
            typical_section(("mass_per_length_kg_m", 80.0)),
        ]
    };
    match schema {
        "FlutterSweep" => [at(rotors(), ""), at(sections(), "")].concat(),
        "SweepRange" => at(rotors(), "/sweep"),
        "PeriodicitySettings" => at(rotors(), "/periodicity"),
        "Rotor" => at(rotors(), "/rotor"),
        "DistributedBlade" => at(rotors(), "/rotor/blade"),
        "DistributedStation" => at(rotors(), "/rotor/blade/stations/0"),
        "ArticulatedRoot" => at(rotors(), "/rotor/blade/root"),
        "HingelessRoot" => at(vec![hingeless_modes()], "/blade/root"),
        "Airfoil" => at(rotors(), "/rotor/blade/stations/0/airfoil"),
        "PolarPoint" => at(rotors(), "/rotor/blade/stations/0/airfoil/polar/0"),
        "TypicalSection" => at(sections(), "/blade"),
        "ModalBlade" => at(vec![modal_modes()], "/blade"),
        "ModalStation" => at(vec![modal_modes()], "/blade/stations/0"),
        "InputMode" => [
            at(vec![modal_modes()], "/blade/modes/0"),
            at(vec![modal_modes()], "/blade/modes/1"),
        ]
        .concat(),
        "FrequencyPoint" => at(vec![modal_modes()], "/blade/modes/1/frequencies/0"),
        "Modes" => at(vec![hingeless_modes()], ""),
        "RotorSpeeds" => [
            at(vec![hingeless_modes()], "/rotor_speeds"),
            at(vec![modal_modes()], "/rotor_speeds"),
        ]
        .concat(),
        "PitchStep" => at(vec![pitch_step_wing()], ""),
        "Section" => at(vec![pitch_step_wing()], "/section"),
        "RotorStrip" => at(vec![pitch_step_rotor()], "/rotor_strip"),
        "FrequencyResponse" => at(vec![response_wing()], ""),
        "StripTrim" => [
            at(vec![response_strip(("thrust_coefficient", 0.008))], "/trim"),
            at(vec![response_strip(("pitch_deg", 8.0))], "/trim"),
        ]
        .concat(),
        "Frequencies" => [
            at(vec![response_wing()], "/frequencies"),
            at(vec![response_strip(("pitch_deg", 8.0))], "/frequencies"),
        ]
        .concat(),
        "Calibration" => [
            at(
                vec![calibration("calibration-hingeless-synthetic.json")],
                "",
            ),
            at(vec![calibration("calibration-7ad-class.json")], ""),
        ]
        .concat(),
        "Target" => at(
            vec![calibration("calibration-hingeless-synthetic.json")],
            "/targets/0",
        ),
        "DampingTarget" => at(
            vec![calibration("calibration-7ad-damping-synthetic.json")],
            "/damping_targets/0",
        ),
        "OnsetTarget" => at(
            vec![calibration("calibration-7ad-class.json")],
            "/onset_targets/0",
        ),
        "GridAxis" => at(vec![grid_study()], "/grid/0"),
        other => panic!("no sample document holds a {other}: add one to instances()"),
    }
}

/// The pointers of the validator's errors for `doc` (a document that does not parse names
/// the field serde stopped at).
fn error_pointers(doc: &Value) -> Vec<String> {
    if doc.get("base").is_some() {
        // a study: its request and its axes, which the service checks before the members
        let expanded = study::parse(doc.clone()).and_then(|r| study::expand(&r).map(drop));
        return expanded.err().map_or_else(Vec::new, |errors| {
            errors.0.into_iter().map(|e| e.pointer).collect()
        });
    }
    match AnalysisDocument::from_value(doc.clone()) {
        Ok(_) => Vec::new(),
        Err(errors) => errors.0.into_iter().map(|e| e.pointer).collect(),
    }
}

fn names(errors: &[String], field: &str) -> bool {
    errors
        .iter()
        .any(|p| p == field || p.starts_with(&format!("{field}/")))
}

/// Values just outside and at the bound, for a field whose current value is `current`.
fn probes(bound: Bound, current: &Value) -> (Vec<Value>, Vec<Value>) {
    let repeat = |n: u64| -> Value {
        let first = current.get(0).cloned().unwrap_or(json!(1.0));
        Value::Array(vec![first; n as usize])
    };
    match bound {
        Bound::Positive => (vec![json!(0.0), json!(-1.0)], vec![]),
        Bound::NonNegative => (vec![json!(-1e-9), json!(-1.0)], vec![json!(0.0)]),
        Bound::Within(lo, hi) => {
            let d = 1e-6 * (hi - lo);
            (
                vec![json!(lo - d), json!(hi + d)],
                vec![json!(lo), json!(hi)],
            )
        }
        Bound::AtMost(hi) => (vec![json!(hi * (1.0 + 1e-9) + 1e-9)], vec![json!(hi)]),
        Bound::NonZero => (vec![json!(0.0)], vec![]),
        Bound::Integer(lo, hi) => {
            let mut outside = vec![json!(hi + 1)];
            if lo > 0 {
                outside.push(json!(lo - 1));
            }
            (outside, vec![json!(lo), json!(hi)])
        }
        Bound::IntegerAtLeast(lo) => (vec![json!(lo.saturating_sub(1))], vec![json!(lo)]),
        Bound::Items(lo, hi) => {
            let mut outside = Vec::new();
            if lo > 0 {
                outside.push(repeat(lo - 1));
            }
            if let Some(hi) = hi {
                outside.push(repeat(hi + 1));
            }
            (outside, vec![])
        }
        Bound::Unique => (vec![repeat(2)], vec![]),
        Bound::VisibleAscii(..) => (vec![], vec![]),
    }
}

#[test]
fn every_bound_of_the_schemas_is_the_validators() {
    let mut checked = 0;
    for rule in RULES {
        let Target::Property { schema, path } = rule.target else {
            continue; // parameters: tests/api (pagination, long-poll, Idempotency-Key)
        };
        let field = path.replace("/items", "/0");
        let mut applied = false;
        for (doc, at) in instances(schema) {
            let pointer = format!("{at}/{field}");
            let Some(current) = doc.pointer(&pointer).cloned() else {
                continue;
            };
            assert!(
                !names(&error_pointers(&doc), &pointer),
                "the sample for {schema}.{path} is not valid at {pointer}: {:?}",
                error_pointers(&doc)
            );
            let (outside, inside) = probes(rule.bound, &current);
            for value in outside {
                let mut changed = doc.clone();
                *changed.pointer_mut(&pointer).unwrap() = value.clone();
                assert!(
                    names(&error_pointers(&changed), &pointer),
                    "{schema}.{path} = {value} is outside the schema's {:?} but the validator \
                     accepts it: {:?}",
                    rule.bound,
                    error_pointers(&changed)
                );
            }
            for value in inside {
                let mut changed = doc.clone();
                *changed.pointer_mut(&pointer).unwrap() = value.clone();
                let errors = error_pointers(&changed);
                assert!(
                    !names(&errors, &pointer),
                    "{schema}.{path} = {value} is inside the schema's {:?} but the validator \
                     refuses it: {errors:?}",
                    rule.bound
                );
            }
            applied = true;
            checked += 1;
            break;
        }
        assert!(
            applied,
            "no sample document has {schema}.{path}: add one to instances()"
        );
    }
    assert!(checked > 90, "{checked} rules checked");
}

/// The schemas name each kind by a string; serde alone would also take a variant's index
/// (`"type": 0`, found by schemathesis' negative data once the schema was complete).
#[test]
fn a_kind_is_named_by_a_string_not_by_its_index() {
    let mut doc = rotor_sweep(("nominal_rotor_speed_rad_s", 40.0));
    assert!(!names(&error_pointers(&doc), "/rotor/blade/root/type"));
    doc["rotor"]["blade"]["root"]["type"] = json!(0);
    assert!(names(&error_pointers(&doc), "/rotor/blade/root/type"));
    let mut doc = typical_section(("mass_ratio", 20.0));
    doc["blade"]["type"] = json!(2);
    assert!(names(&error_pointers(&doc), "/blade/type"));
}
