//! The `calibration` analysis (docs/MODEL.md §5.10): a blade with known property changes is
//! recovered from its frequencies, an unidentifiable pair is named, the analytic Jacobian
//! agrees with central differences of whole modal solves, and the fit's failure modes are
//! answers. The blades are the shipped examples' at 12 elements (a solve takes milliseconds).

use rotorflutter::analysis::calibration::aero_targets::{AeroEvaluation, evaluate_aero};
use rotorflutter::analysis::calibration::evaluate::evaluate;
use rotorflutter::analysis::calibration::onsets::evaluate_onsets;
use rotorflutter::analysis::calibration::{BoundSide, Calibration, CalibrationOutput};
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use rotorflutter::error::AnalysisError;
use serde_json::{Value, json};

use crate::common::example;

const NOMINAL_RPM: f64 = 382.0;
const PERCENTS: [f64; 3] = [0.0, 60.0, 100.0];
/// The changes the synthetic recovery must find: EI_flap ×1.15, GJ ×0.90, m ×1.05.
const TRUE_SCALES: [f64; 3] = [1.15, 0.90, 1.05];

/// The full-scale hingeless blade of hingeless-rotor-flutter.json, coarsened to 12 elements.
fn hingeless_blade() -> Value {
    let mut blade = example("hingeless-rotor-flutter.json")["rotor"]["blade"].clone();
    blade["element_count"] = json!(12);
    blade
}

fn scaled(blade: &Value, scales: [f64; 3]) -> Value {
    let mut b = blade.clone();
    for s in b["stations"].as_array_mut().unwrap() {
        for (field, k) in [
            ("flap_stiffness_n_m2", scales[0]),
            ("torsion_stiffness_n_m2", scales[1]),
            ("mass_per_length_kg_m", scales[2]),
        ] {
            s[field] = json!(s[field].as_f64().unwrap() * k);
        }
    }
    b
}

fn run(value: Value) -> Result<CalibrationOutput, AnalysisError> {
    let doc = AnalysisDocument::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    with_silent_control(|c| doc.run(c)).map(|o| match o {
        AnalysisOutput::Calibration(o) => *o,
        _ => panic!("not a calibration"),
    })
}

fn parsed(value: Value) -> Calibration {
    match AnalysisDocument::from_value(value).unwrap_or_else(|e| panic!("{e}")) {
        AnalysisDocument::Calibration(c) => *c,
        _ => panic!("not a calibration"),
    }
}

/// The named modes of `blade` at `speeds` in `unit` (`percent_nominal` of [`NOMINAL_RPM`] or
/// `rad_s`) as targets in Hz.
fn targets_of(blade: &Value, unit: &str, speeds: &[f64], names: &[&str]) -> Vec<Value> {
    let doc = json!({
        "analysis": "modes",
        "blade": blade,
        "rotor_speeds": {"unit": unit, "nominal_rpm": NOMINAL_RPM, "values": speeds},
    });
    let doc = AnalysisDocument::from_value(doc).unwrap();
    let AnalysisOutput::Modes(out) = with_silent_control(|c| doc.run(c)).unwrap() else {
        panic!("not modes");
    };
    let mut targets = Vec::new();
    for (point, &speed) in out.points.iter().zip(speeds) {
        for m in point
            .modes
            .iter()
            .filter(|m| names.contains(&m.name.as_str()))
        {
            targets.push(json!({
                "mode": m.name, "rotor_speed": speed, "rotor_speed_unit": unit,
                "frequency": m.frequency_hz, "frequency_unit": "hz",
            }));
        }
    }
    targets
}

fn three_scales() -> Value {
    json!([
        {"name": "ei_flap", "property": "flap_stiffness", "operation": "scale", "bounds": [0.5, 2.0]},
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale", "bounds": [0.5, 2.0]},
        {"name": "mass", "property": "mass", "operation": "scale", "bounds": [0.5, 2.0]},
    ])
}

fn synthetic_document() -> Value {
    let blade = hingeless_blade();
    let truth = scaled(&blade, TRUE_SCALES);
    json!({
        "analysis": "calibration",
        "blade": blade,
        "nominal_rpm": NOMINAL_RPM,
        "targets": targets_of(&truth, "percent_nominal", &PERCENTS, &["F1", "F2", "L1", "T1"]),
        "design_variables": three_scales(),
    })
}

#[test]
fn synthetic_recovery_finds_three_property_changes_to_one_percent_in_at_most_six_iterations() {
    let doc = synthetic_document();
    assert_eq!(doc["targets"].as_array().unwrap().len(), 12);
    let out = run(doc).unwrap();
    assert!(out.converged, "{}", out.stop_reason);
    // measured: 4 trial steps, all accepted, relative residuals ≈ 1e-11
    assert!(
        out.iteration_count <= 6,
        "{} iterations",
        out.iteration_count
    );
    for (v, truth) in out.variables.iter().zip(TRUE_SCALES) {
        let error = (v.value - truth).abs() / (truth - 1.0).abs();
        assert!(
            error <= 0.01,
            "{}: {} for {truth} ({:.2e} of the change)",
            v.name,
            v.value,
            error
        );
        assert_eq!(v.at_bound, None);
    }
    // the first guess was far off (so the fit had something to do), the fitted blade is not
    let start = out
        .targets
        .iter()
        .map(|t| (t.start - t.target).abs() / t.target);
    assert!(start.fold(0.0, f64::max) > 0.04);
    for t in &out.targets {
        assert!(t.relative_residual.abs() < 1e-8, "{t:?}");
    }
    // the path: the cost falls at every accepted step, and the linear model predicts the fall
    // (a gain ratio near 1: a wrong Jacobian would not)
    let accepted: Vec<_> = out.iterations.iter().filter(|i| i.accepted).collect();
    for pair in accepted.windows(2) {
        assert!(pair[1].cost.unwrap() < pair[0].cost.unwrap());
    }
    for i in accepted.iter().skip(1).take(3) {
        let rho = i.gain_ratio.unwrap();
        assert!(
            (rho - 1.0).abs() < 0.05,
            "gain ratio {rho} at {}",
            i.iteration
        );
    }
    assert!(out.identifiability.unidentifiable.is_empty());
    assert_eq!(out.identifiability.singular_values.len(), 3);
    // the calibrated document runs and reproduces the targets
    let calibrated = AnalysisDocument::from_value(out.calibrated_document.clone()).unwrap();
    let AnalysisOutput::Modes(modes) = with_silent_control(|c| calibrated.run(c)).unwrap() else {
        panic!("the calibrated document is not a modes document");
    };
    assert_eq!(modes, out.calibrated_modes);
    let f1_nominal = modes.points[2]
        .modes
        .iter()
        .find(|m| m.name == "F1")
        .unwrap();
    let target = out
        .targets
        .iter()
        .find(|t| t.mode == "F1" && (t.rotor_speed_rad_s - 40.003).abs() < 1e-3)
        .unwrap();
    assert!((f1_nominal.frequency_hz - target.target).abs() < 1e-8 * target.target);
    // the CSV: one row per trial with each variable's value
    let csv = AnalysisOutput::Calibration(Box::new(out.clone())).to_csv();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "iteration,accepted,cost,step_norm_scaled,damping,gain_ratio,value_ei_flap,value_gj,value_mass"
    );
    assert_eq!(lines.len(), out.iterations.len() + 1);
}

/// The flap frequencies of a uniform blade with its CG on the elastic axis obey
/// ω² = (EI/m)·a + Ω²·b (the centrifugal stiffness is proportional to m, as the inertia is), at
/// any rotor speed: a flap-stiffness and a mass scale cannot be told apart by them. A lag
/// frequency (EI_lag known) separates them.
#[test]
fn a_stiffness_and_a_mass_seen_only_through_flap_frequencies_are_named_unidentifiable() {
    let mut blade = example("uniform-rotating-beam.json")["blade"].clone();
    blade["element_count"] = json!(12);
    let mut truth = blade.clone();
    for s in truth["stations"].as_array_mut().unwrap() {
        s["flap_stiffness_n_m2"] = json!(1.2);
    }
    let variables = json!([
        {"name": "ei_flap", "property": "flap_stiffness", "operation": "scale", "bounds": [0.5, 2.0]},
        {"name": "mass", "property": "mass", "operation": "scale", "bounds": [0.5, 2.0]},
    ]);
    let flap_only = json!({
        "analysis": "calibration",
        "blade": blade,
        "nominal_rad_s": 10.0,
        "targets": targets_of(&truth, "rad_s", &[0.0, 10.0], &["F1", "F2"]),
        "design_variables": variables,
    });
    let out = run(flap_only.clone()).unwrap();
    let pairs = &out.identifiability.unidentifiable;
    assert_eq!(pairs.len(), 1, "{:?}", out.identifiability);
    let c = &pairs[0];
    assert!(c.relative_singular_value < 1e-6);
    // d ln ω = (d EI/EI − d m/m)/2: the null combination is (EI, m)/|(EI, m)| at the fitted
    // values, and they lie on EI/m = 1.2
    let (ei, m) = (out.variables[0].value, out.variables[1].value);
    assert!((ei / m - 1.2).abs() < 1e-6, "EI {ei}, m {m}");
    let norm = ei.hypot(m);
    assert!(
        (c.components[0].coefficient - ei / norm).abs() < 1e-4,
        "{c:?}"
    );
    assert!(
        (c.components[1].coefficient - m / norm).abs() < 1e-4,
        "{c:?}"
    );
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("cannot identify") && w.contains("ei_flap") && w.contains("mass"))
    );

    let mut with_lag = flap_only;
    with_lag["targets"] = json!(targets_of(
        &truth,
        "rad_s",
        &[0.0, 10.0],
        &["F1", "F2", "L1"]
    ));
    let out = run(with_lag).unwrap();
    assert!(out.identifiability.unidentifiable.is_empty());
    assert!(out.converged, "{}", out.stop_reason);
    assert!((out.variables[0].value - 1.2).abs() < 1e-6);
    assert!((out.variables[1].value - 1.0).abs() < 1e-6);
}

/// The Jacobian the fit uses, against central differences of the whole modal solves (the
/// frequencies at values ± h): scales, a scale over part of the span and an offset.
#[test]
fn the_analytic_jacobian_agrees_with_central_differences_of_whole_modal_solves() {
    let mut doc = synthetic_document();
    doc["design_variables"] = json!([
        {"name": "ei_flap_inboard", "property": "flap_stiffness", "operation": "scale", "span_range": [0.0, 0.5], "bounds": [0.5, 2.0]},
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale", "bounds": [0.5, 2.0]},
        {"name": "mass", "property": "mass", "operation": "scale", "value": 1.05, "bounds": [0.5, 2.0]},
        {"name": "cg", "property": "cg_position", "operation": "offset", "value": 0.01, "bounds": [-0.03, 0.03]},
    ]);
    let calibration = parsed(doc);
    let values = [1.0, 1.0, 1.05, 0.01];
    // small enough for the near-veering of L1 and F1 at 100 % (7.0 and 7.2 Hz)
    let steps = [1e-4, 1e-4, 1e-4, 1e-4];
    let never = || Ok(());
    let at = |v: &[f64], jacobian: bool| {
        evaluate(&calibration, v, jacobian, &never).unwrap_or_else(|e| panic!("{e:?}"))
    };
    let base = at(&values, true);
    for k in 0..values.len() {
        let (mut plus, mut minus) = (values.to_vec(), values.to_vec());
        plus[k] += steps[k];
        minus[k] -= steps[k];
        let (fp, fm) = (at(&plus, false), at(&minus, false));
        for i in 0..calibration.targets.len() {
            let difference = (fp.frequencies_rad_s[i] - fm.frequencies_rad_s[i]) / (2.0 * steps[k]);
            let analytic = base.jacobian_rad_s[i][k];
            // the difference's truncation is below 1e-6 of it; the frequencies' round-off of
            // about 1e-11 relative makes its noise ~1e-7 of the frequency (measured)
            let tolerance = 1e-4 * difference.abs() + 1e-6 * base.frequencies_rad_s[i];
            assert!(
                (analytic - difference).abs() <= tolerance,
                "target {i}, variable {k}: analytic {analytic}, difference {difference}"
            );
        }
    }
    // every variable moves some target (so the comparison is not of zeros)
    for k in 0..values.len() {
        assert!(base.jacobian_rad_s.iter().any(|row| row[k].abs() > 1e-3));
    }
}

#[test]
fn a_variable_held_by_its_bound_is_flagged_and_the_others_fit_the_rest() {
    let mut doc = synthetic_document();
    doc["design_variables"][0]["bounds"] = json!([0.5, 1.1]);
    let out = run(doc).unwrap();
    assert_eq!(out.variables[0].at_bound, Some(BoundSide::Upper));
    assert_eq!(out.variables[0].value, 1.1);
    assert!(out.variables[1..].iter().all(|v| v.at_bound.is_none()));
    assert!(out.converged, "{}", out.stop_reason);
    assert!(out.stop_reason.contains("the best fit within the bounds"));
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("'ei_flap' ended at its upper bound"))
    );
}

#[test]
fn a_fit_stopped_by_its_iteration_limit_says_so_and_where() {
    let mut doc = synthetic_document();
    doc["max_iterations"] = json!(1);
    let out = run(doc).unwrap();
    assert!(!out.converged);
    assert!(out.stop_reason.contains("iteration limit"));
    assert_eq!(out.iterations.len(), 2);
    assert_eq!(out.iteration_count, 1);
    let last = out.iterations.last().unwrap();
    for (v, x) in out.variables.iter().zip(&last.values) {
        assert_eq!(v.value, *x);
    }
    assert!(out.warnings.iter().any(|w| w.contains("did not converge")));
}

#[test]
fn a_target_mode_that_is_not_retained_fails_the_analysis_naming_the_target() {
    let mut doc = synthetic_document();
    doc["targets"][3]["mode"] = json!("T4");
    let error = run(doc).unwrap_err();
    // the start blade's own modes: an input error at the target's field
    let AnalysisError::Invalid(errors) = &error else {
        panic!("not an input error: {error}");
    };
    assert_eq!(errors.0[0].pointer, "/targets/3/mode", "{errors}");
    let message = error.to_string();
    assert!(
        message.contains("target 3 (T4 at 0 percent_nominal)"),
        "{message}"
    );
    assert!(message.contains("no mode named 'T4'"), "{message}");
}

#[test]
fn bounds_and_targets_that_cannot_be_met_are_refused_at_their_fields() {
    let mut doc = synthetic_document();
    doc["design_variables"][0]["bounds"] = json!([1.2, 1.1]);
    doc["design_variables"][1]["value"] = json!(3.0);
    doc["design_variables"][2]["bounds"] = json!([0.0, 2.0]);
    doc["targets"][0]["frequency"] = json!(-1.0);
    doc["targets"][1]["frequency_unit"] = json!("per_rev");
    doc["targets"][2]["rotor_speed_unit"] = json!("percent_nominal");
    // a sign is no mode number: `usize` parses "+1", no mode is named "F+1"
    doc["targets"][3]["mode"] = json!("F+1");
    doc["targets"][4]["mode"] = json!("F7");
    doc["targets"][5]["mode"] = json!("first flap");
    doc.as_object_mut().unwrap().remove("nominal_rpm");
    let errors = AnalysisDocument::from_value(doc).unwrap_err();
    let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
    for expected in [
        "/design_variables/0/bounds",
        "/design_variables/1/value",
        "/design_variables/2/bounds",
        "/targets/0/frequency",
        "/targets/1/frequency_unit",
        "/targets/2/rotor_speed_unit",
        "/targets/3/mode",
        "/targets/4/mode",
        "/targets/5/mode",
    ] {
        assert!(
            pointers.contains(&expected),
            "{expected} not in {pointers:?}"
        );
    }
}

/// 7ad-like's rotor without its blade, and its sweep coarsened for the onset targets: Wagner
/// at the collective, 10 strips, 11 points from 100 to 200 % of nominal, no discretisation
/// check (the onsets move by a few points from the default's, alike for every blade here).
fn seven_ad_sweep_section() -> Value {
    let mut rotor = example("7ad-like.json")["rotor"].clone();
    rotor.as_object_mut().unwrap().remove("blade");
    json!({
        "rotor": rotor,
        "sweep": { "unit": "percent_nominal", "from": 100.0, "to": 200.0, "count": 11 },
        "aero_models": ["wagner"],
        "strip_count": 10,
        "discretisation_check": false,
    })
}

fn seven_ad_blade() -> Value {
    example("7ad-like.json")["rotor"]["blade"].clone()
}

/// 7ad-like's blade with GJ times `gj_scale` and the CG moved aft by `cg_offset_m`.
fn seven_ad_changed(gj_scale: f64, cg_offset_m: f64) -> Value {
    let mut b = seven_ad_blade();
    for s in b["stations"].as_array_mut().unwrap() {
        let gj = s["torsion_stiffness_n_m2"].as_f64().unwrap();
        let cg = s["center_of_gravity_chord_fraction"].as_f64().unwrap();
        let chord = s["chord_m"].as_f64().unwrap();
        s["torsion_stiffness_n_m2"] = json!(gj * gj_scale);
        s["center_of_gravity_chord_fraction"] = json!(cg + cg_offset_m / chord);
    }
    b
}

/// The first Wagner flutter onset at n = 0 of `blade` in the section's sweep [% of nominal].
fn wagner_onset_percent(blade: &Value) -> f64 {
    let section = seven_ad_sweep_section();
    let mut rotor = section["rotor"].clone();
    rotor["blade"] = blade.clone();
    let mut doc = section.clone();
    doc["analysis"] = json!("flutter_sweep");
    doc["rotor"] = rotor;
    doc["blade_phases"] = json!([0]);
    let doc = AnalysisDocument::from_value(doc).unwrap_or_else(|e| panic!("{e}"));
    let AnalysisOutput::FlutterSweep(out) = with_silent_control(|c| doc.run(c)).unwrap() else {
        panic!("not a flutter sweep");
    };
    out.onsets
        .iter()
        .find(|o| serde_json::to_value(o.kind).unwrap() == json!("flutter"))
        .and_then(|o| o.percent_nominal)
        .expect("a Wagner flutter onset")
}

/// GJ ×1.10 and the CG 5 mm aft of 7ad-like's, seen through the Wagner flutter onset at the
/// collective and T1 at nominal speed; the fit starts from 7ad-like's blade.
const TRUE_GJ_SCALE: f64 = 1.10;
const TRUE_CG_OFFSET_M: f64 = 0.005;

fn onset_document() -> Value {
    let truth = seven_ad_changed(TRUE_GJ_SCALE, TRUE_CG_OFFSET_M);
    let modes = json!({
        "analysis": "modes",
        "blade": truth,
        "rotor_speeds": { "unit": "rad_s", "values": [100.0] },
    });
    let doc = AnalysisDocument::from_value(modes).unwrap();
    let AnalysisOutput::Modes(m) = with_silent_control(|c| doc.run(c)).unwrap() else {
        panic!("not modes");
    };
    let t1 = m.points[0].modes.iter().find(|m| m.name == "T1").unwrap();
    json!({
        "analysis": "calibration",
        "blade": seven_ad_blade(),
        "targets": [{
            "mode": "T1", "rotor_speed": 100.0, "rotor_speed_unit": "rad_s",
            "frequency": t1.frequency_hz, "frequency_unit": "hz",
        }],
        "onset_targets": [{
            "aero_model": "wagner", "inter_blade_phase_index": 0, "kind": "flutter",
            "percent_nominal": wagner_onset_percent(&truth),
        }],
        "flutter_sweep": seven_ad_sweep_section(),
        "design_variables": [
            { "name": "gj", "property": "torsion_stiffness", "operation": "scale",
              "bounds": [0.7, 1.5] },
            { "name": "cg", "property": "cg_position", "operation": "offset",
              "bounds": [-0.01, 0.01] },
        ],
    })
}

#[test]
fn synthetic_onset_recovery_finds_torsion_stiffness_and_cg_from_the_wagner_onset_and_t1() {
    let doc = onset_document();
    let start_onset = wagner_onset_percent(&seven_ad_blade());
    let target = doc["onset_targets"][0]["percent_nominal"].as_f64().unwrap();
    // the change moves the onset by far more than the recovery's tolerance
    assert!(start_onset - target > 10.0, "{start_onset} → {target}");
    let out = run(doc).unwrap();
    assert!(out.converged, "{}", out.stop_reason);
    let gj = out.variables[0].value;
    let cg = out.variables[1].value;
    assert!((gj / TRUE_GJ_SCALE - 1.0).abs() < 0.01, "GJ scale {gj}");
    assert!(
        (cg / TRUE_CG_OFFSET_M - 1.0).abs() < 0.01,
        "CG offset {cg} m"
    );
    let onset = &out.onset_targets[0];
    assert!((onset.start - start_onset).abs() < 1e-9);
    assert!(onset.relative_residual.abs() < 1e-6, "{onset:?}");
    assert!(out.iteration_count <= 8, "{} trials", out.iteration_count);
    // the iterations carry each trial's onset, the CSV in its last column
    let last = out.iterations.last().unwrap();
    assert!((last.onsets_percent_nominal[0].unwrap() - onset.fitted).abs() < 1e-9);
    assert!((out.iterations[0].onsets_percent_nominal[0].unwrap() - onset.start).abs() < 1e-9);
    let csv = out.to_csv();
    let header = csv.lines().next().unwrap();
    assert!(
        header.ends_with(",value_cg,onset_0_percent_nominal"),
        "{header}"
    );
    let first_row = csv.lines().nth(1).unwrap();
    let printed: f64 = first_row.rsplit(',').next().unwrap().parse().unwrap();
    assert!(
        (printed - onset.start).abs() < 1e-6 * onset.start,
        "{first_row}"
    );
    // the calibrated sweep, run as it is, finds the target onset
    let sweep = out.calibrated_flutter_sweep.clone().unwrap();
    let blade = sweep["rotor"]["blade"].clone();
    assert!((wagner_onset_percent(&blade) - target).abs() < 1e-6);
}

/// The Jacobian row of an onset target against central differences of whole sweeps at
/// value ± H (H moves the onset by about a point, 100 times the bisection's tolerance of
/// 10⁻⁴ of the range).
#[test]
fn an_onset_targets_jacobian_row_agrees_with_central_differences_of_whole_sweeps() {
    let document = parsed(onset_document());
    let x = [1.05, 0.002];
    let steps = [0.02, 2e-4];
    let at = |values: &[f64], jacobian: bool| {
        with_silent_control(|c| evaluate_onsets(&document, values, jacobian, c)).unwrap()
    };
    let analytic = at(&x, true).jacobian[0].clone();
    for (k, h) in steps.iter().enumerate() {
        let mut plus = x.to_vec();
        let mut minus = x.to_vec();
        plus[k] += h;
        minus[k] -= h;
        let fd = (at(&plus, false).onsets[0].percent_nominal
            - at(&minus, false).onsets[0].percent_nominal)
            / (2.0 * h);
        let error = (analytic[k] - fd).abs() / fd.abs();
        eprintln!(
            "variable {k}: analytic {} central {fd} ({error:.2e})",
            analytic[k]
        );
        assert!(error < 2e-3, "variable {k}: {} against {fd}", analytic[k]);
    }
}

#[test]
fn onset_targets_that_the_sweep_cannot_find_are_refused_at_their_fields() {
    let mut doc = onset_document();
    let target = doc["onset_targets"][0].clone();
    let mut others = vec![target.clone(); 5];
    others[0]["aero_model"] = json!("wagner_inflow");
    others[1]["inter_blade_phase_index"] = json!(4);
    others[2]["coupling"] = json!("flap-torsion");
    others[3]["percent_nominal"] = json!(250.0);
    doc["onset_targets"].as_array_mut().unwrap().extend(others);
    doc["flutter_sweep"]["strip_count"] = json!(0);
    let errors = AnalysisDocument::from_value(doc).unwrap_err();
    let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
    for expected in [
        "/onset_targets/1/aero_model",
        "/onset_targets/2/inter_blade_phase_index",
        "/onset_targets/3/coupling",
        "/onset_targets/4/percent_nominal",
        "/onset_targets/5/kind",
        "/flutter_sweep/strip_count",
    ] {
        assert!(
            pointers.contains(&expected),
            "{expected} not in {pointers:?}"
        );
    }
    assert!(!pointers.contains(&"/onset_targets/0/kind"), "{pointers:?}");

    let mut without = onset_document();
    without.as_object_mut().unwrap().remove("flutter_sweep");
    let errors = AnalysisDocument::from_value(without).unwrap_err();
    assert_eq!(errors.0[0].pointer, "/flutter_sweep", "{errors}");
}

#[test]
fn an_onset_of_a_coupling_the_start_blade_does_not_have_fails_the_analysis_naming_it() {
    let mut doc = onset_document();
    doc["onset_targets"][0]["coupling"] = json!("F3-T2");
    let message = run(doc).unwrap_err().to_string();
    assert!(
        message.contains("onset target 0 (wagner flutter F3-T2 at n = 0)"),
        "{message}"
    );
    assert!(message.contains("no onset of this coupling"), "{message}");
}

/// The aeroelastic targets of the synthetic aeroelastic recovery on 7ad-like's rotor (100 rad/s
/// nominal, the section's 10 strips under Wagner at the collective): F2's damped frequency at
/// nominal speed, T1's damping at 100 and 110 rad/s and F2's at 110 rad/s, all below both
/// blades' Wagner flutter onsets.
const AERO_ROOTS: [(&str, f64, bool); 4] = [
    ("F2", 100.0, false),
    ("T1", 100.0, true),
    ("T1", 110.0, true),
    ("F2", 110.0, true),
];

/// A calibration of 7ad-like's blade with the targets of [`AERO_ROOTS`] at `values` (ζ and
/// Hz), T1 in vacuo at nominal speed as in [`onset_document`], GJ and the CG as variables.
fn aero_document(blade: Value, values: &[f64]) -> Value {
    let mut doc = onset_document();
    doc.as_object_mut().unwrap().remove("onset_targets");
    doc["blade"] = blade;
    let mut targets = vec![doc["targets"][0].clone()];
    let mut damping = Vec::new();
    for ((mode, speed, is_damping), value) in AERO_ROOTS.iter().zip(values) {
        if *is_damping {
            damping.push(json!({
                "mode": mode, "rotor_speed": speed, "rotor_speed_unit": "rad_s",
                "aero_model": "wagner", "inter_blade_phase_index": 0, "damping_ratio": value,
            }));
        } else {
            targets.push(json!({
                "mode": mode, "rotor_speed": speed, "rotor_speed_unit": "rad_s",
                "frequency": value, "frequency_unit": "hz", "aero_model": "wagner",
            }));
        }
    }
    doc["targets"] = json!(targets);
    doc["damping_targets"] = json!(damping);
    doc
}

/// [`AERO_ROOTS`] of `blade` as its calibration reads them (Hz and ζ).
fn aero_roots_of(blade: Value) -> Vec<f64> {
    // valid targets; their values do not change the roots read
    let placeholder = [10.0, 0.05, 0.05, 0.05];
    let document = parsed(aero_document(blade, &placeholder));
    let a = with_silent_control(|c| evaluate_aero(&document, &[1.0, 0.0], false, c)).unwrap();
    let hz = a.frequencies[1].as_ref().unwrap().frequency_rad_s / (2.0 * std::f64::consts::PI);
    let mut roots = vec![hz];
    roots.extend(a.damping.iter().map(|r| r.damping_ratio));
    roots
}

/// The Jacobian rows of a frequency target and of damping targets under Wagner against central
/// differences of whole evaluations (each a one-point sweep of the section) at value ± H.
#[test]
fn aeroelastic_frequency_and_damping_rows_agree_with_central_differences_of_whole_evaluations() {
    let document = parsed(aero_document(seven_ad_blade(), &[10.0, 0.05, 0.05, 0.05]));
    let x = [1.05, 0.002];
    let steps = [1e-3, 1e-5];
    let at = |values: &[f64], jacobian: bool| {
        with_silent_control(|c| evaluate_aero(&document, values, jacobian, c)).unwrap()
    };
    let quantities = |a: &AeroEvaluation, derivative: Option<usize>| -> Vec<f64> {
        let f = a.frequencies[1].as_ref().unwrap();
        let mut q = vec![match derivative {
            Some(k) => f.d_frequency_rad_s[k],
            None => f.frequency_rad_s,
        }];
        q.extend(a.damping.iter().map(|r| match derivative {
            Some(k) => r.d_damping_ratio[k],
            None => r.damping_ratio,
        }));
        q
    };
    let base = at(&x, true);
    for (k, h) in steps.iter().enumerate() {
        let mut plus = x.to_vec();
        let mut minus = x.to_vec();
        plus[k] += h;
        minus[k] -= h;
        let (qp, qm) = (
            quantities(&at(&plus, false), None),
            quantities(&at(&minus, false), None),
        );
        let analytic = quantities(&base, Some(k));
        for (i, a) in analytic.iter().enumerate() {
            let fd = (qp[i] - qm[i]) / (2.0 * h);
            let error = (a - fd).abs() / fd.abs();
            eprintln!("row {i}, variable {k}: analytic {a} central {fd} ({error:.2e})");
            // every row moves with every variable here (the comparison is not of zeros)
            assert!(fd.abs() > 1e-5, "row {i}, variable {k}: {fd}");
            assert!(error < 1e-4, "row {i}, variable {k}: {a} against {fd}");
        }
    }
}

/// 7ad-like's blade with GJ ×1.10 and the CG 5 mm aft, seen through F2's frequency and three
/// damping ratios under Wagner and T1 in vacuo; the fit starts from 7ad-like's blade.
#[test]
fn synthetic_aeroelastic_recovery_finds_torsion_stiffness_and_cg_from_damping_and_frequencies() {
    let truth = aero_roots_of(seven_ad_changed(TRUE_GJ_SCALE, TRUE_CG_OFFSET_M));
    let start = aero_roots_of(seven_ad_blade());
    eprintln!("truth {truth:?}, start {start:?}");
    // the change moves a damping target by more than a tenth of itself
    assert!(
        (1..truth.len()).any(|i| (start[i] / truth[i] - 1.0).abs() > 0.1),
        "{start:?} → {truth:?}"
    );
    let out = run(aero_document(seven_ad_blade(), &truth)).unwrap();
    assert!(out.converged, "{}", out.stop_reason);
    let gj = out.variables[0].value;
    let cg = out.variables[1].value;
    let accepted = out.iterations.iter().skip(1).filter(|t| t.accepted).count();
    eprintln!(
        "GJ ×{gj}, CG {cg} m in {} trials ({accepted} accepted)",
        out.iteration_count
    );
    assert!((gj / TRUE_GJ_SCALE - 1.0).abs() < 0.01, "GJ scale {gj}");
    assert!(
        (cg / TRUE_CG_OFFSET_M - 1.0).abs() < 0.01,
        "CG offset {cg} m"
    );
    // 16 trials measured: the damping targets start up to twice their values
    assert!(out.iteration_count <= 20, "{} trials", out.iteration_count);
    // the answer carries the damping targets, start to fitted, and the CSV their last columns
    assert_eq!(out.damping_targets.len(), 3);
    for (j, d) in out.damping_targets.iter().enumerate() {
        assert!((d.start - start[j + 1]).abs() < 1e-12, "{d:?}");
        assert!(d.relative_residual.abs() < 1e-6, "{d:?}");
    }
    let aero = &out.targets[1];
    assert_eq!(aero.aero_model, Some(rotorflutter::aero::AeroModel::Wagner));
    assert!(aero.relative_residual.abs() < 1e-6, "{aero:?}");
    let header = out.to_csv().lines().next().unwrap().to_string();
    assert!(
        header.ends_with(",value_cg,damping_0_ratio,damping_1_ratio,damping_2_ratio"),
        "{header}"
    );
    assert!(out.calibrated_flutter_sweep.is_some());
}

#[test]
fn a_damping_targets_mode_the_point_does_not_track_fails_the_analysis_naming_it() {
    let mut doc = aero_document(seven_ad_blade(), &[10.0, 0.05, 0.05, 0.05]);
    doc["damping_targets"][1]["mode"] = json!("T4");
    let message = run(doc).unwrap_err().to_string();
    assert!(
        message.contains("damping target 1 (ζ of T4 at 110 rad_s under wagner, n = 0)"),
        "{message}"
    );
    assert!(message.contains("no tracked mode named 'T4'"), "{message}");
}

#[test]
fn targets_under_a_model_that_the_section_cannot_read_are_refused_at_their_fields() {
    let mut doc = aero_document(seven_ad_blade(), &[10.0, 0.05, 0.05, 0.05]);
    doc["targets"][1]["aero_model"] = json!("wagner_inflow");
    doc["targets"][0]["inter_blade_phase_index"] = json!(1);
    doc["damping_targets"][0]["inter_blade_phase_index"] = json!(4);
    doc["damping_targets"][1]["rotor_speed"] = json!(250.0);
    doc["damping_targets"][2]["damping_ratio"] = json!(0.0);
    let errors = AnalysisDocument::from_value(doc).unwrap_err();
    let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
    for expected in [
        "/targets/1/aero_model",
        "/targets/0/inter_blade_phase_index",
        "/damping_targets/0/inter_blade_phase_index",
        "/damping_targets/1/rotor_speed",
        "/damping_targets/2/damping_ratio",
    ] {
        assert!(
            pointers.contains(&expected),
            "{expected} not in {pointers:?}"
        );
    }
    assert_eq!(pointers.len(), 5, "{pointers:?}");

    let mut without = aero_document(seven_ad_blade(), &[10.0, 0.05, 0.05, 0.05]);
    without.as_object_mut().unwrap().remove("flutter_sweep");
    let errors = AnalysisDocument::from_value(without).unwrap_err();
    let pointers: Vec<&str> = errors.0.iter().map(|e| e.pointer.as_str()).collect();
    assert!(
        pointers.contains(&"/damping_targets/0/aero_model"),
        "{pointers:?}"
    );
}
