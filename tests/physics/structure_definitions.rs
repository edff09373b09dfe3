//! Blade definitions as the aeroelastic assembly sees them: parsing and validation, the
//! aerodynamic span and sections, precone and Coriolis coupling, modal input, and the wing.

use rotorflutter::structure::{
    ArticulatedRoot, BladeDefinition, BladeRoot, DistributedBlade, DistributedStation,
    FrequencyPoint, HingelessRoot, InputMode, ModalBlade, ModalStation, ModeFamily,
};
use serde_json::json;

fn station(r: f64) -> DistributedStation {
    DistributedStation {
        radius_m: r,
        chord_m: 0.3,
        twist_deg: 0.0,
        elastic_axis_chord_fraction: 0.25,
        center_of_gravity_chord_fraction: 0.25,
        mass_per_length_kg_m: 5.0,
        flap_stiffness_n_m2: 3e4,
        lag_stiffness_n_m2: 3e5,
        torsion_stiffness_n_m2: 2e4,
        torsional_inertia_kg_m: 0.05,
        flapwise_inertia_kg_m: 0.0,
        sweep_offset_m: 0.0,
        droop_offset_m: 0.0,
        airfoil: None,
    }
}

fn blade(stations: Vec<DistributedStation>, root: BladeRoot) -> DistributedBlade {
    DistributedBlade {
        stations,
        root,
        precone_deg: 0.0,
        element_count: 20,
        mode_count: 8,
        structural_damping_ratio: 0.0,
        root_cutout_m: None,
    }
}

fn free_hinges() -> ArticulatedRoot {
    ArticulatedRoot {
        flap_hinge_offset_m: 0.0,
        lag_hinge_offset_m: 0.0,
        lag_damper_n_m_s_rad: 0.0,
        pitch_link_stiffness_n_m_rad: 1e4,
        flap_hinge_spring_n_m_rad: 0.0,
        lag_hinge_spring_n_m_rad: 0.0,
    }
}

#[test]
fn json_definition_parses_with_defaults_and_rejects_unknown_fields_by_pointer() {
    let doc = json!({
        "type": "distributed",
        "stations": [
            {"radius_m": 0.5, "chord_m": 0.3, "elastic_axis_chord_fraction": 0.25,
             "center_of_gravity_chord_fraction": 0.27, "mass_per_length_kg_m": 5.0,
             "flap_stiffness_n_m2": 3e4, "lag_stiffness_n_m2": 3e5, "torsion_stiffness_n_m2": 2e4,
             "torsional_inertia_kg_m": 0.05},
            {"radius_m": 5.0, "chord_m": 0.2, "twist_deg": -8.0, "elastic_axis_chord_fraction": 0.25,
             "center_of_gravity_chord_fraction": 0.25, "mass_per_length_kg_m": 5.0,
             "flap_stiffness_n_m2": 3e4, "lag_stiffness_n_m2": 3e5, "torsion_stiffness_n_m2": 2e4,
             "torsional_inertia_kg_m": 0.05, "airfoil": {"lift_slope_per_rad": 5.7}}
        ],
        "root": {"type": "hingeless"},
        "root_cutout_m": 1.0
    });
    let b = BladeDefinition::from_json(&doc).unwrap();
    let BladeDefinition::Distributed(d) = &b else {
        panic!()
    };
    assert_eq!(d.element_count, 24);
    assert_eq!(d.mode_count, 8);
    let span = b.aerodynamic_span();
    assert_eq!((span.root_radius_m, span.tip_radius_m), (1.0, 5.0));
    let s = b.section_at(2.75);
    assert!((s.chord_m - 0.25).abs() < 1e-12);
    assert!((s.twist_rad + 4f64.to_radians()).abs() < 1e-12);
    assert!((s.elastic_axis_a_h + 0.5).abs() < 1e-12);
    assert_eq!(b.section_at(4.9).airfoil.lift_slope_per_rad, 5.7);
    assert_eq!(
        b.section_at(1.0).airfoil.lift_slope_per_rad,
        2.0 * std::f64::consts::PI
    );

    let mut bad = doc.clone();
    bad["stations"][1]["chord"] = json!(0.2);
    let err = BladeDefinition::from_json(&bad).unwrap_err().to_string();
    assert!(err.contains("chord"), "{err}");
    let mut bad = doc.clone();
    bad["flap_hinge_offset_m"] = json!(0.2); // not a field of a distributed blade
    assert!(BladeDefinition::from_json(&bad).is_err());
    let mut bad = doc.clone();
    bad["root"]["lag_damper_n_m_s_rad"] = json!(10.0); // not a field of a hingeless root
    assert!(BladeDefinition::from_json(&bad).is_err());
    let mut bad = doc;
    bad["type"] = json!("beam");
    assert!(BladeDefinition::from_json(&bad).is_err());
}

#[test]
fn validation_reports_every_non_physical_field_at_once() {
    let mut stations = vec![station(0.5), station(2.0), station(1.5), station(5.0)];
    stations[0].mass_per_length_kg_m = 0.0;
    stations[1].center_of_gravity_chord_fraction = 1.2;
    stations[1].torsion_stiffness_n_m2 = f64::NAN;
    stations[3].elastic_axis_chord_fraction = -0.1;
    stations[3].torsional_inertia_kg_m = 1e-4; // < m·e² with e = 0.35·0.3 m
    stations[3].center_of_gravity_chord_fraction = 0.25;
    let mut b = blade(
        stations,
        BladeRoot::Articulated(ArticulatedRoot {
            flap_hinge_offset_m: 0.8,
            pitch_link_stiffness_n_m_rad: -1.0,
            ..free_hinges()
        }),
    );
    b.element_count = 0;
    let errors = BladeDefinition::Distributed(b).validated().unwrap_err();
    let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
    for expected in [
        "/stations/0/mass_per_length_kg_m",
        "/stations/1/center_of_gravity_chord_fraction",
        "/stations/1/torsion_stiffness_n_m2",
        "/stations/2/radius_m",
        "/stations/3/elastic_axis_chord_fraction",
        "/stations/3/torsional_inertia_kg_m",
        "/root/flap_hinge_offset_m",
        "/root/pitch_link_stiffness_n_m_rad",
        "/element_count",
    ] {
        assert!(
            pointers.contains(&expected),
            "{expected} missing from {pointers:?}"
        );
    }
}

/// Linearising a rigid blade hinged on the axis, β̈ + Ω² sin β cos β = 0, about its precone
/// β_p gives ν² = cos 2β_p; the Coriolis force couples its rigid flap and lag modes by
/// 2Ω sin β_p in mass-normalised coordinates (Johnson, Helicopter Theory §12: the
/// 2Ωβ₀ β̇ term of the lag equation), and not at all without precone.
#[test]
fn precone_flap_frequency_and_coriolis_flap_lag_coupling() {
    let omega = 30.0;
    for precone_deg in [0.0f64, 5.0] {
        let mut b = blade(
            vec![station(0.0), station(5.0)],
            BladeRoot::Articulated(free_hinges()),
        );
        b.precone_deg = precone_deg;
        for s in &mut b.stations {
            s.flap_stiffness_n_m2 = 1e8;
            s.lag_stiffness_n_m2 = 1e8;
            s.torsional_inertia_kg_m = 1e-5;
        }
        let model = BladeDefinition::Distributed(b).modal_model(omega).unwrap();
        let index = |n: &str| model.modes.iter().position(|m| m.name == n).unwrap();
        let (f1, l1) = (index("F1"), index("L1"));
        let beta = precone_deg.to_radians();
        let nu = model.modes[f1].frequency_rad_s / omega;
        println!(
            "precone {precone_deg}°: ν_F1 = {nu:.6}, √cos 2β_p = {:.6}",
            (2.0 * beta).cos().sqrt()
        );
        assert!((nu - (2.0 * beta).cos().sqrt()).abs() < 1e-4, "ν {nu}");
        let coupling = model.damping[(f1, l1)];
        assert!((coupling + model.damping[(l1, f1)]).abs() < 1e-9, "skew");
        let expected = 2.0 * omega * beta.sin();
        println!(
            "  |G_F1,L1| = {:.6} vs 2Ω sin β_p = {expected:.6}",
            coupling.abs()
        );
        assert!(
            (coupling.abs() - expected).abs() < 1e-3 * omega,
            "{coupling} vs {expected}"
        );
    }
}

/// The modal input fed with the distributed model's own modes (frequencies at two rotor
/// speeds, shapes, Coriolis matrix) reproduces that model at the speed the shapes come from,
/// and interpolates the frequencies in between (Southwell-like behaviour of flap modes).
#[test]
fn modal_input_reproduces_the_distributed_model_fed_its_own_modes() {
    let b = BladeDefinition::Distributed(blade(
        vec![station(0.5), station(5.0)],
        BladeRoot::Hingeless(HingelessRoot::default()),
    ));
    let (w0, w1) = (0.0, 40.0);
    let at0 = b.modal_model(w0).unwrap();
    let at1 = b.modal_model(w1).unwrap();
    let n = at1.mode_count();
    // Match modes by name between the two speeds.
    let nonrotating = |name: &str| {
        at0.modes
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.frequency_rad_s)
            .unwrap()
    };
    let radii: Vec<f64> = at1.stations.iter().map(|s| s.radius_m).collect();
    let input = ModalBlade {
        stations: radii
            .iter()
            .map(|&r| {
                let s = b.section_at(r);
                ModalStation {
                    radius_m: r,
                    chord_m: s.chord_m,
                    twist_deg: s.twist_rad.to_degrees(),
                    elastic_axis_chord_fraction: 0.5 * (s.elastic_axis_a_h + 1.0),
                    airfoil: None,
                }
            })
            .collect(),
        modes: at1
            .modes
            .iter()
            .enumerate()
            .map(|(j, m)| InputMode {
                name: Some(m.name.clone()),
                family: Some(m.family),
                nonrotating_frequency_rad_s: None,
                southwell_coefficient: None,
                frequencies: Some(vec![
                    FrequencyPoint {
                        rotor_speed_rad_s: w0,
                        frequency_rad_s: nonrotating(&m.name),
                    },
                    FrequencyPoint {
                        rotor_speed_rad_s: w1,
                        frequency_rad_s: m.frequency_rad_s,
                    },
                ]),
                generalized_mass_kg: at1.mass[(j, j)],
                damping_ratio: 0.0,
                flap_m: at1.stations.iter().map(|s| s.flap_m[j]).collect(),
                pitch_rad: at1.stations.iter().map(|s| s.pitch_rad[j]).collect(),
                lag_m: at1.stations.iter().map(|s| s.lag_m[j]).collect(),
            })
            .collect(),
        root_cutout_m: None,
        coriolis_matrix_per_rad_s: Some(
            (0..n)
                .map(|i| (0..n).map(|j| at1.damping[(i, j)] / w1).collect())
                .collect(),
        ),
    };
    let modal = BladeDefinition::Modal(input);
    modal.validated().unwrap();
    let m1 = modal.modal_model(w1).unwrap();
    assert!((&m1.mass - &at1.mass).norm() < 1e-12);
    assert!((&m1.stiffness - &at1.stiffness).norm() < 1e-9 * at1.stiffness.norm());
    assert!((&m1.damping - &at1.damping).norm() < 1e-12 * (1.0 + at1.damping.norm()));
    for r in [0.7, 2.3, 4.99] {
        let (a, c) = (m1.motion_at(r), at1.motion_at(r));
        for j in 0..n {
            assert!((a.flap_m[j] - c.flap_m[j]).abs() < 1e-12);
            assert!((a.pitch_rad[j] - c.pitch_rad[j]).abs() < 1e-12);
            assert!((a.lag_m[j] - c.lag_m[j]).abs() < 1e-12);
        }
    }
    for (a, c) in m1.modes.iter().zip(&at1.modes) {
        assert_eq!(a.name, c.name);
    }
    // In between, the interpolated flap frequencies follow the beam within 1 % (the beam's
    // flap modes obey Southwell's law closely; the modal shapes are frozen at 40 rad/s).
    let mid = b.modal_model(25.0).unwrap();
    let interpolated = modal.modal_model(25.0).unwrap();
    for m in mid.modes.iter().filter(|m| m.family == ModeFamily::Flap) {
        let i = interpolated
            .modes
            .iter()
            .find(|x| x.name == m.name)
            .unwrap();
        let e = i.frequency_rad_s / m.frequency_rad_s - 1.0;
        println!(
            "{}: beam {:.4}, modal input {:.4} ({:+.3} %)",
            m.name,
            m.frequency_rad_s,
            i.frequency_rad_s,
            100.0 * e
        );
        assert!(e.abs() < 0.01, "{}: {e}", m.name);
    }
}

/// A wing is a distributed blade with a clamped root at rest: at Ω = 0 it has the clamped
/// beam's frequencies, zero Coriolis coupling, and a span from its root to its tip.
#[test]
fn a_wing_is_a_clamped_blade_at_rest() {
    let mut w = blade(
        vec![station(0.0), station(2.0)],
        BladeRoot::Hingeless(HingelessRoot::default()),
    );
    w.mode_count = 4;
    let wing = BladeDefinition::Distributed(w);
    let model = wing.modal_model(0.0).unwrap();
    let f1 = model
        .modes
        .iter()
        .find(|m| m.name == "F1")
        .unwrap()
        .frequency_rad_s;
    let reference = 3.5160 * (3e4f64 / (5.0 * 2f64.powi(4))).sqrt();
    assert!((f1 / reference - 1.0).abs() < 1e-3, "{f1} vs {reference}");
    assert!(model.damping.norm() < 1e-12);
    assert_eq!(wing.aerodynamic_span().tip_radius_m, 2.0);
    assert!(
        model.motion_at(0.0).flap_m.iter().all(|x| x.abs() < 1e-14),
        "clamped root"
    );
}

/// The lag damper acts on the lag hinge rate: for a rigid uniform blade, mass-normalised lag
/// rotation is 1/√I_ζ with I_ζ = m (R − e)³/3, so the modal damping of L1 is c/I_ζ; the
/// structural damping ratio adds 2ζ_s ω on every mode.
#[test]
fn lag_damper_and_structural_damping_enter_the_modal_damping() {
    let (e, tip, c, zeta) = (0.25, 5.0, 2000.0, 0.01);
    let mut b = blade(
        vec![station(e), station(tip)],
        BladeRoot::Articulated(ArticulatedRoot {
            flap_hinge_offset_m: e,
            lag_hinge_offset_m: e,
            lag_damper_n_m_s_rad: c,
            ..free_hinges()
        }),
    );
    for s in &mut b.stations {
        s.flap_stiffness_n_m2 = 1e9;
        s.lag_stiffness_n_m2 = 1e9;
        s.torsional_inertia_kg_m = 1e-5;
    }
    b.structural_damping_ratio = zeta;
    let model = BladeDefinition::Distributed(b).modal_model(30.0).unwrap();
    let l1 = model.modes.iter().position(|m| m.name == "L1").unwrap();
    let f1 = model.modes.iter().position(|m| m.name == "F1").unwrap();
    let inertia = 5.0 * (tip - e).powi(3) / 3.0;
    let expected = c / inertia + 2.0 * zeta * model.modes[l1].frequency_rad_s;
    let got = model.damping[(l1, l1)];
    assert!((got / expected - 1.0).abs() < 1e-3, "{got} vs {expected}");
    let flap = model.damping[(f1, f1)];
    assert!((flap / (2.0 * zeta * model.modes[f1].frequency_rad_s) - 1.0).abs() < 1e-9);
}

/// A CG ahead of the elastic axis couples flap and torsion inertially (static unbalance m·e)
/// and, rotating, through the tension at the offset CG: the flap modes gain torsion content
/// and pitch; with the CG on the elastic axis they have none.
#[test]
fn cg_offset_couples_flap_and_torsion_in_the_modes() {
    let mut offset = vec![station(0.5), station(5.0)];
    for s in &mut offset {
        s.center_of_gravity_chord_fraction = 0.20;
    }
    let coupled = BladeDefinition::Distributed(blade(
        offset,
        BladeRoot::Hingeless(HingelessRoot::default()),
    ));
    let straight = BladeDefinition::Distributed(blade(
        vec![station(0.5), station(5.0)],
        BladeRoot::Hingeless(HingelessRoot::default()),
    ));
    let m = coupled.modal_model(40.0).unwrap();
    let s = straight.modal_model(40.0).unwrap();
    let f2 = |model: &rotorflutter::structure::ModalModel| {
        model
            .modes
            .iter()
            .find(|m| m.name == "F2")
            .unwrap()
            .content
            .torsion
    };
    assert!(f2(&m) > 1e-4, "{}", f2(&m));
    assert_eq!(f2(&s), 0.0);
}

/// Found by `tests/product/proptest_documents.rs`: an absurd element count next to a mode count once
/// overflowed the mode-count check (a panic in a debug build). Both fields are now reported.
#[test]
fn huge_element_count_is_a_field_error_not_an_overflow() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/articulated-blade.json"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut blade = doc["blade"].clone();
    blade["element_count"] = serde_json::json!(1u64 << 62);
    blade["mode_count"] = serde_json::json!(10);
    let errors = rotorflutter::analysis::definitions::validate_blade(&blade).unwrap_err();
    assert!(
        errors.0.iter().any(|e| e.pointer == "/element_count"),
        "{errors}"
    );
}

/// An error inside a `"type"`-tagged definition (a blade, its root) is named by the field's
/// own pointer through the whole document, as an error outside one is: serde's derive for a
/// tagged enum buffers the body and would report `/rotor/blade` for all of these.
#[test]
fn errors_inside_tagged_definitions_name_the_field_through_the_document() {
    use rotorflutter::analysis::AnalysisDocument;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/hingeless-rotor-flutter.json"
    );
    let example: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let first_error = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut doc = example.clone();
        edit(&mut doc);
        let errors = AnalysisDocument::from_value(doc).unwrap_err();
        let e = &errors.0[0];
        (e.pointer.clone(), e.message.clone())
    };
    type Edit<'a> = &'a dyn Fn(&mut serde_json::Value);
    let cases: [(Edit, &str, &str); 8] = [
        (
            &|d| d["rotor"]["blade"]["stations"][2]["chord_m"] = json!("0.35"),
            "/rotor/blade/stations/2/chord_m",
            "invalid type: string \"0.35\", expected f64",
        ),
        (
            &|d| {
                let station = d["rotor"]["blade"]["stations"][2].as_object_mut().unwrap();
                let chord = station.remove("chord_m").unwrap();
                station.insert("chord_mm".into(), chord);
            },
            "/rotor/blade/stations/2/chord_mm",
            "unknown field `chord_mm`",
        ),
        (
            &|d| {
                let station = d["rotor"]["blade"]["stations"][1].as_object_mut().unwrap();
                station.remove("radius_m");
            },
            "/rotor/blade/stations/1/radius_m",
            "missing field `radius_m`",
        ),
        (
            &|d| d["rotor"]["blade"]["type"] = json!("beam"),
            "/rotor/blade/type",
            "unknown variant `beam`, expected one of `distributed`, `modal`, `typical_section`",
        ),
        (
            &|d| {
                d["rotor"]["blade"].as_object_mut().unwrap().remove("type");
            },
            "/rotor/blade/type",
            "missing field `type`",
        ),
        (
            &|d| d["rotor"]["blade"]["root"] = json!({"type": "hingeless", "flap_spring": 1.0}),
            "/rotor/blade/root/flap_spring",
            "unknown field `flap_spring`",
        ),
        (
            &|d| d["rotor"]["blade"]["root"] = json!({"kind": "hingeless"}),
            "/rotor/blade/root/type",
            "missing field `type`",
        ),
        (
            &|d| d["rotor"]["blade"] = json!("distributed"),
            "/rotor/blade",
            "invalid type: string, expected an object with a \"type\"",
        ),
    ];
    for (edit, pointer, message) in cases {
        let (got_pointer, got_message) = first_error(edit);
        assert_eq!(got_pointer, pointer, "{got_message}");
        assert!(
            got_message.starts_with(message),
            "{pointer}: {got_message:?} does not start with {message:?}"
        );
    }

    // a typical section's blade, at the top level of its document
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/typical-section-hp1.json"
    );
    let mut section: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let field = section["blade"]
        .as_object()
        .unwrap()
        .keys()
        .find(|k| *k != "type")
        .unwrap()
        .clone();
    section["blade"][&field] = json!("20");
    let errors = AnalysisDocument::from_value(section).unwrap_err();
    assert_eq!(errors.0[0].pointer, format!("/blade/{field}"));
}

/// A modal blade's Coriolis matrix is bounded as every number is (an entry of 1e150 made the
/// picture's axis run to 10⁷/rev and a singular mass matrix beyond), and its modes' names, which
/// the output tells modes apart by, are neither blank nor given twice.
#[test]
fn a_modal_blades_coriolis_entries_and_mode_names_are_refused_at_their_fields() {
    use rotorflutter::analysis::AnalysisDocument;
    let modal = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut doc = json!({
            "analysis": "modes",
            "blade": {
                "type": "modal",
                "stations": [
                    {"radius_m": 0.1, "chord_m": 0.1, "twist_deg": 1.0,
                     "elastic_axis_chord_fraction": 0.25},
                    {"radius_m": 1.0, "chord_m": 0.1, "twist_deg": 1.0,
                     "elastic_axis_chord_fraction": 0.25}
                ],
                "modes": [
                    {"nonrotating_frequency_rad_s": 5.0, "southwell_coefficient": 1.0,
                     "generalized_mass_kg": 1.0, "flap_m": [0.0, 1.0], "pitch_rad": [0.0, 0.0]},
                    {"nonrotating_frequency_rad_s": 20.0, "generalized_mass_kg": 1.0,
                     "flap_m": [0.0, 0.0], "pitch_rad": [0.0, 1.0]}
                ],
                "coriolis_matrix_per_rad_s": [[0.0, 0.5], [-0.5, 0.0]]
            },
            "rotor_speeds": {"unit": "rpm", "nominal_rpm": 100.0, "values": [0.0, 100.0]}
        });
        edit(&mut doc);
        match AnalysisDocument::from_value(doc) {
            Ok(_) => Vec::new(),
            Err(errors) => errors.0.into_iter().map(|e| e.pointer).collect::<Vec<_>>(),
        }
    };
    assert_eq!(modal(&|_| {}), Vec::<String>::new());
    let c = "/blade/coriolis_matrix_per_rad_s";
    for x in [1e150, -1e6] {
        let errors = modal(&|d| {
            d["blade"]["coriolis_matrix_per_rad_s"] = json!([[0.0, x], [-x, 0.0]]);
        });
        assert_eq!(errors, [format!("{c}/0/1"), format!("{c}/1/0")], "{x}");
    }
    // within the range it is only its symmetry that is checked
    let errors =
        modal(&|d| d["blade"]["coriolis_matrix_per_rad_s"] = json!([[0.0, 1e4], [1e4, 0.0]]));
    assert_eq!(errors, [format!("{c}/0/1"), format!("{c}/1/0")]);
    for name in ["", "  "] {
        let errors = modal(&|d| d["blade"]["modes"][0]["name"] = json!(name));
        assert_eq!(errors, ["/blade/modes/0/name"], "{name:?}");
    }
    let errors = modal(&|d| {
        d["blade"]["modes"][0]["name"] = json!("T1");
        d["blade"]["modes"][1]["name"] = json!("T1");
    });
    assert_eq!(errors, ["/blade/modes/1/name"]);
}
