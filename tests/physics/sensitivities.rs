//! Design variables and sensitivities (docs/MODEL.md §5.8). Every derivative the output gives is
//! checked against central differences of WHOLE sweeps: the document's variable set to
//! value ± H, the analysis run, the onset (or a mode's damping ratio and frequency at a
//! point) differenced. Done means: within 1 % for at least four design variables on two
//! rotor examples (7ad-like under Wagner++, hingeless under Wagner+) and the Goland wing.
//!
//! The sweeps are cheap: two points bracketing the onset, 8 strips, one model, the collective
//! index only, no discretisation check. H is chosen so that the onset moves by a few tenths
//! to a few rad/s (the central difference's own error, O(H²), is then well below 1 %, and
//! the onset refinement's tolerance, 10⁻⁴ of the range, is well below the difference).

use std::path::Path;

use rotorflutter::analysis::flutter_sweep::FlutterSweepOutput;
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::{Value, json};

fn example(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn run(value: Value) -> FlutterSweepOutput {
    let doc = AnalysisDocument::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    match with_silent_control(|c| doc.run(c)).unwrap() {
        AnalysisOutput::FlutterSweep(o) => *o,
        _ => panic!("not a flutter sweep"),
    }
}

/// A cheap sweep of an example bracketing its first onset.
fn cheap(name: &str, model: &str, unit: &str, from: f64, to: f64) -> Value {
    let mut doc = example(name);
    doc["sweep"] = json!({"unit": unit, "from": from, "to": to, "count": 2});
    doc["aero_models"] = json!([model]);
    doc["strip_count"] = json!(8);
    doc["discretisation_check"] = json!(false);
    if doc.get("rotor").is_some() {
        doc["blade_phases"] = json!([0]);
    }
    doc
}

fn with_variables(doc: &Value, variables: &Value) -> Value {
    let mut d = doc.clone();
    d["design_variables"] = variables.clone();
    d
}

fn default_value(v: &Value) -> f64 {
    v.get("value")
        .and_then(Value::as_f64)
        .unwrap_or(if v["operation"] == "scale" { 1.0 } else { 0.0 })
}

/// The document with variable k moved by `delta` (all variables kept, so the perturbed run
/// sees the same application order).
fn moved(doc: &Value, variables: &Value, k: usize, delta: f64) -> Value {
    let mut vars = variables.clone();
    let x = default_value(&vars[k]) + delta;
    vars[k]["value"] = json!(x);
    with_variables(doc, &vars)
}

fn relative(analytic: f64, fd: f64) -> f64 {
    (analytic - fd).abs() / fd.abs()
}

/// Checks every mode's dζ and df at the sweep's first point for variable `k` against the
/// central difference of the runs at value ± h: within 1 % wherever the derivative is not
/// small (above 1 % of the largest of its kind: below that the whole-sweep difference's own
/// O(H²) error can exceed 1 % of the derivative, e.g. Goland's T2 dζ/d(EI scale) = -2.472e-4
/// is -2.440e-4 / -2.470e-4 / -2.472e-4 by differences with H = 0.01 / 0.003 / 0.001).
/// Returns how many were checked.
fn check_modes(
    out: &FlutterSweepOutput,
    plus: &FlutterSweepOutput,
    minus: &FlutterSweepOutput,
    k: usize,
    h: f64,
) -> usize {
    let point = &out.results[0].points[0];
    let (pp, mp) = (&plus.results[0].points[0], &minus.results[0].points[0]);
    let fd: Vec<(f64, f64)> = (0..point.modes.len())
        .map(|j| {
            assert_eq!(pp.modes[j].name, point.modes[j].name);
            assert_eq!(mp.modes[j].name, point.modes[j].name);
            (
                (pp.modes[j].damping_ratio - mp.modes[j].damping_ratio) / (2.0 * h),
                (pp.modes[j].frequency_hz - mp.modes[j].frequency_hz) / (2.0 * h),
            )
        })
        .collect();
    let largest_z = fd.iter().map(|f| f.0.abs()).fold(0.0, f64::max);
    let largest_f = fd.iter().map(|f| f.1.abs()).fold(0.0, f64::max);
    let mut checked = 0;
    for (j, m) in point.modes.iter().enumerate() {
        let s = &m.sensitivities.as_ref().expect("mode sensitivities")[k];
        let dz = s.d_damping_ratio.expect("d_damping_ratio");
        let df = s.d_frequency_hz.expect("d_frequency_hz");
        eprintln!(
            "  {} {}: dζ {dz:.6e} fd {:.6e}; df {df:.6e} fd {:.6e}",
            s.design_variable, m.name, fd[j].0, fd[j].1
        );
        if fd[j].0.abs() > 1e-2 * largest_z {
            assert!(
                relative(dz, fd[j].0) < 0.01,
                "{} {}: dζ",
                s.design_variable,
                m.name
            );
            checked += 1;
        }
        if fd[j].1.abs() > 1e-2 * largest_f {
            assert!(
                relative(df, fd[j].1) < 0.01,
                "{} {}: df",
                s.design_variable,
                m.name
            );
            checked += 1;
        }
    }
    checked
}

/// Checks every variable's onset derivatives (value, percent of nominal, frequency) and
/// its modes' at the first point ([`check_modes`]) against central differences of whole
/// sweeps; returns the largest relative error of the onsets'.
fn check_onsets(doc: &Value, variables: &Value, steps: &[f64]) -> f64 {
    let out = run(with_variables(doc, variables));
    let onset = out
        .first_onsets
        .first()
        .expect("the sweep brackets an onset");
    let sens = onset.sensitivities.as_ref().expect("sensitivities");
    let mut worst: f64 = 0.0;
    for (k, &h) in steps.iter().enumerate() {
        let plus = run(moved(doc, variables, k, h));
        let minus = run(moved(doc, variables, k, -h));
        let (p, m) = (&plus.first_onsets[0], &minus.first_onsets[0]);
        assert_eq!((p.mode.as_str(), p.kind), (onset.mode.as_str(), onset.kind));
        assert_eq!((m.mode.as_str(), m.kind), (onset.mode.as_str(), onset.kind));
        let s = &sens[k];
        let name = variables[k]["name"].as_str().unwrap();
        assert_eq!(s.design_variable, name);
        let fd_value = (p.value - m.value) / (2.0 * h);
        let fd_frequency = (p.frequency_hz - m.frequency_hz) / (2.0 * h);
        let d_value = s.d_value.expect("d_value");
        let d_frequency = s.d_frequency_hz.expect("d_frequency_hz");
        let e_value = relative(d_value, fd_value);
        let e_frequency = relative(d_frequency, fd_frequency);
        eprintln!(
            "{name}: d_value {d_value:.6} fd {fd_value:.6} ({e_value:.1e}); d_frequency_hz \
             {d_frequency:.6} fd {fd_frequency:.6} ({e_frequency:.1e})"
        );
        assert!(e_value < 0.01, "{name}: d_value {d_value} vs {fd_value}");
        assert!(
            e_frequency < 0.01,
            "{name}: d_frequency_hz {d_frequency} vs {fd_frequency}"
        );
        match (p.percent_nominal, m.percent_nominal, s.d_percent_nominal) {
            (Some(pp), Some(mp), Some(d)) => {
                let fd = (pp - mp) / (2.0 * h);
                assert!(
                    relative(d, fd) < 0.01,
                    "{name}: d_percent_nominal {d} vs {fd}"
                );
            }
            (None, None, None) => {}
            other => panic!("{name}: percent_nominal and its derivative disagree: {other:?}"),
        }
        worst = worst.max(e_value).max(e_frequency);
        assert!(
            check_modes(&out, &plus, &minus, k, h) >= 4,
            "{name}: modes checked"
        );
    }
    worst
}

/// The Goland wing (airspeed sweep, Wagner): GJ over the outer tenth of the span (the tip
/// station: a ramp over the wing), CG position, mass and flap EI.
#[test]
fn goland_wing_onset_sensitivities_match_central_differences_of_whole_sweeps() {
    let doc = cheap("goland-wing.json", "wagner", "m_s", 130.0, 145.0);
    let variables = json!([
        {"name": "gj_tip", "property": "torsion_stiffness", "operation": "scale",
         "span_range": [0.9, 1.0]},
        {"name": "cg", "property": "cg_position", "operation": "offset", "value": 0.0},
        {"name": "m", "property": "mass", "operation": "scale"},
        {"name": "ei", "property": "flap_stiffness", "operation": "scale"}
    ]);
    let worst = check_onsets(&doc, &variables, &[0.01, 0.005, 0.01, 0.01]);
    assert!(worst < 0.01);
}

/// 7ad-like under Wagner++ (periodicity at the mode's own frequency: the 2×2 loop through
/// P'(ω) is exercised): outboard GJ, CG position, pitch-link stiffness, mass and collective.
#[test]
fn seven_ad_like_wagner_plus_plus_onset_sensitivities_match_central_differences() {
    let doc = cheap(
        "7ad-like.json",
        "wagner_inflow_periodic",
        "percent_nominal",
        140.0,
        155.0,
    );
    let variables = json!([
        {"name": "gj_outboard", "property": "torsion_stiffness", "operation": "scale",
         "span_range": [0.5, 1.0]},
        {"name": "cg", "property": "cg_position", "operation": "offset"},
        {"name": "kp", "property": "pitch_link_stiffness", "operation": "scale"},
        {"name": "m", "property": "mass", "operation": "scale"},
        {"name": "col", "property": "collective", "operation": "offset"}
    ]);
    let worst = check_onsets(&doc, &variables, &[0.01, 1e-4, 0.01, 0.01, 0.2]);
    assert!(worst < 0.01);
}

/// 7ad-like under Loewy's model at the cyclic index (n = 1): the onset is a neutral point of
/// the flutter equation, differentiated by the implicit-function theorem on its bordered
/// scalar (crate::analysis::sweep_sensitivities); d(value) and d(frequency) against central
/// differences of whole sweeps, to 1 %, for outboard GJ, CG position and mass. (Its modes'
/// sensitivities are null: the per-mode frequency iteration is not differentiated.)
#[test]
fn seven_ad_like_loewy_onset_sensitivities_match_central_differences() {
    let mut doc = cheap("7ad-like.json", "loewy", "percent_nominal", 130.0, 145.0);
    doc["blade_phases"] = json!([1]);
    let variables = json!([
        {"name": "gj_outboard", "property": "torsion_stiffness", "operation": "scale",
         "span_range": [0.5, 1.0]},
        {"name": "cg", "property": "cg_position", "operation": "offset"},
        {"name": "m", "property": "mass", "operation": "scale"}
    ]);
    let steps = [0.01, 1e-4, 0.01];
    let out = run(with_variables(&doc, &variables));
    let onset = out
        .first_onsets
        .first()
        .expect("the sweep brackets an onset");
    assert!(
        onset.flutter_equation.as_ref().is_some_and(|f| f.solved),
        "{onset:?}"
    );
    let sens = onset.sensitivities.as_ref().expect("sensitivities");
    for (k, &h) in steps.iter().enumerate() {
        let plus = run(moved(&doc, &variables, k, h));
        let minus = run(moved(&doc, &variables, k, -h));
        let (p, m) = (&plus.first_onsets[0], &minus.first_onsets[0]);
        assert_eq!((p.mode.as_str(), p.kind), (onset.mode.as_str(), onset.kind));
        let fd_value = (p.value - m.value) / (2.0 * h);
        let fd_frequency = (p.frequency_hz - m.frequency_hz) / (2.0 * h);
        let name = variables[k]["name"].as_str().unwrap();
        let d_value = sens[k]
            .d_value
            .unwrap_or_else(|| panic!("{name}: no d_value"));
        let d_frequency = sens[k].d_frequency_hz.unwrap();
        eprintln!(
            "{name}: d_value {d_value:.6} fd {fd_value:.6}; d_frequency_hz {d_frequency:.6} fd {fd_frequency:.6}"
        );
        assert!(
            relative(d_value, fd_value) < 0.01,
            "{name}: d_value {d_value} vs {fd_value}"
        );
        assert!(
            relative(d_frequency, fd_frequency) < 0.01,
            "{name}: d_frequency_hz {d_frequency} vs {fd_frequency}"
        );
    }
}

/// The hingeless rotor under Wagner+ (inflow, P = 1): GJ, CG position, mass and lag EI.
#[test]
fn hingeless_wagner_plus_onset_sensitivities_match_central_differences() {
    let doc = cheap(
        "hingeless.json",
        "wagner_inflow",
        "percent_nominal",
        180.0,
        195.0,
    );
    let variables = json!([
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale",
         "span_range": [0.3, 1.0]},
        {"name": "cg", "property": "cg_position", "operation": "offset"},
        {"name": "m", "property": "mass", "operation": "scale"},
        {"name": "ei_lag", "property": "lag_stiffness", "operation": "scale"}
    ]);
    let worst = check_onsets(&doc, &variables, &[0.01, 2e-5, 0.01, 0.01]);
    assert!(worst < 0.01);
}

/// Every mode's dζ and df at a sweep point against central differences of the whole sweep's
/// mode records (Goland wing, the first point), for GJ and the elastic-axis position (the
/// onset tests check their own variables' modes the same way).
#[test]
fn mode_damping_and_frequency_sensitivities_at_a_point_match_central_differences() {
    let doc = cheap("goland-wing.json", "wagner", "m_s", 130.0, 145.0);
    let variables = json!([
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale"},
        {"name": "ea", "property": "elastic_axis_position", "operation": "offset"}
    ]);
    let out = run(with_variables(&doc, &variables));
    let mut checked = 0;
    for (k, h) in [0.01, 0.005].into_iter().enumerate() {
        let plus = run(moved(&doc, &variables, k, h));
        let minus = run(moved(&doc, &variables, k, -h));
        checked += check_modes(&out, &plus, &minus, k, h);
    }
    assert!(checked >= 16, "only {checked} derivatives checked");
}

fn pointers(value: Value) -> Vec<(String, String)> {
    match AnalysisDocument::from_value(value) {
        Ok(_) => Vec::new(),
        Err(e) => e.0.into_iter().map(|f| (f.pointer, f.message)).collect(),
    }
}

/// A property that does not apply is refused naming `/design_variables/i/property`: a pitch
/// link on a hingeless root without a torsion spring, a collective in an airstream; so are a
/// repeated name and a span range without stations.
#[test]
fn an_inapplicable_design_variable_is_refused_naming_the_field() {
    let rotor = cheap(
        "hingeless.json",
        "wagner_inflow",
        "percent_nominal",
        180.0,
        195.0,
    );
    let errors = pointers(with_variables(
        &rotor,
        &json!([
            {"name": "gj", "property": "torsion_stiffness", "operation": "scale"},
            {"name": "kp", "property": "pitch_link_stiffness", "operation": "scale"},
            {"name": "gj", "property": "mass", "operation": "scale"}
        ]),
    ));
    let at = |p: &str| errors.iter().any(|(pointer, _)| pointer == p);
    assert!(at("/design_variables/1/property"), "{errors:?}");
    assert!(at("/design_variables/2/name"), "{errors:?}");
    assert!(!at("/design_variables/0/property"), "{errors:?}");

    let wing = cheap("goland-wing.json", "wagner", "m_s", 130.0, 145.0);
    let errors = pointers(with_variables(
        &wing,
        &json!([
            {"name": "col", "property": "collective", "operation": "offset"},
            {"name": "gj", "property": "torsion_stiffness", "operation": "scale",
             "span_range": [0.2, 0.8]},
            {"name": "ld", "property": "lag_damper", "operation": "scale"}
        ]),
    ));
    let at = |p: &str| errors.iter().any(|(pointer, _)| pointer == p);
    assert!(at("/design_variables/0/property"), "{errors:?}");
    assert!(at("/design_variables/1/span_range"), "{errors:?}");
    assert!(at("/design_variables/2/property"), "{errors:?}");
    // An unknown property is a parse error at its pointer.
    let errors = pointers(with_variables(
        &wing,
        &json!([{"name": "x", "property": "chord", "operation": "scale"}]),
    ));
    assert!(
        errors
            .iter()
            .any(|(p, _)| p.starts_with("/design_variables/0")),
        "{errors:?}"
    );
}

/// Removes every `sensitivities` and `design_variables` key, recursively.
fn strip(value: &mut Value) {
    match value {
        Value::Object(map) => {
            map.remove("sensitivities");
            map.remove("design_variables");
            for v in map.values_mut() {
                strip(v);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(strip),
        _ => {}
    }
}

fn contains_key(value: &Value, key: &str) -> bool {
    match value {
        Value::Object(map) => map.contains_key(key) || map.values().any(|v| contains_key(v, key)),
        Value::Array(items) => items.iter().any(|v| contains_key(v, key)),
        _ => false,
    }
}

/// Without design_variables the output has no sensitivity field at all, and with them at
/// their defaults (scale 1, offset 0) the rest of the output is the plain run's, byte for
/// byte: the variables only add fields.
#[test]
fn without_design_variables_the_output_is_unchanged() {
    let doc = cheap("goland-wing.json", "wagner", "m_s", 130.0, 145.0);
    let plain = serde_json::to_value(run(doc.clone())).unwrap();
    assert!(!contains_key(&plain, "sensitivities"));
    assert!(!contains_key(&plain, "design_variables"));
    let variables = json!([
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale"},
        {"name": "cg", "property": "cg_position", "operation": "offset"}
    ]);
    let mut with = serde_json::to_value(run(with_variables(&doc, &variables))).unwrap();
    assert!(contains_key(&with, "sensitivities"));
    assert_eq!(
        with["design_variables"],
        json!([
            {"name": "gj", "property": "torsion_stiffness", "operation": "scale",
             "value": 1.0, "span_range": [0.0, 1.0]},
            {"name": "cg", "property": "cg_position", "operation": "offset",
             "value": 0.0, "span_range": [0.0, 1.0]}
        ])
    );
    strip(&mut with);
    assert_eq!(
        serde_json::to_string(&plain).unwrap(),
        serde_json::to_string(&with).unwrap()
    );
}

/// CPU seconds (user + sys) of `target/debug/rotorflutter run DOC` (the optimised dev
/// profile) on the shipped examples with `"discretisation_check": false`, without and with
/// four design variables (GJ and mass scales, CG offset, flap EI scale), measured with
/// `/usr/bin/time -f "%U %S"` on the shared 2-core machine (7ad-like again since it sweeps
/// Loewy's model beside Wagner++).
const MEASURED_CPU_S: &[(&str, f64, f64)] = &[
    ("goland-wing.json", 1.10, 3.48),
    ("7ad-like.json", 7.85, 15.85),
    ("hingeless.json", 12.08, 18.11),
];

/// The admission estimate (crate::analysis::cost) counts the sensitivities: with four design
/// variables it is above the plain document's and, like tests/product/cost_estimate.rs holds it for
/// the plain examples, within [1, 4] times the measured CPU time.
#[test]
fn the_admission_estimate_counts_the_design_variables() {
    use rotorflutter::analysis::cost;
    let variables = json!([
        {"name": "gj", "property": "torsion_stiffness", "operation": "scale"},
        {"name": "cg", "property": "cg_position", "operation": "offset"},
        {"name": "m", "property": "mass", "operation": "scale"},
        {"name": "ei", "property": "flap_stiffness", "operation": "scale"}
    ]);
    for &(name, plain_s, with_s) in MEASURED_CPU_S {
        let mut doc = example(name);
        doc["discretisation_check"] = json!(false);
        let estimate = |v: Value| {
            cost::estimate(&AnalysisDocument::from_value(v).unwrap_or_else(|e| panic!("{e}")))
        };
        let plain = estimate(doc.clone());
        let with = estimate(with_variables(&doc, &variables));
        let ratio = with.work_s / with_s;
        eprintln!(
            "{name}: estimate {:.2} s / {:.2} s, measured {plain_s:.2} s / {with_s:.2} s \
             (without / with)",
            plain.work_s, with.work_s
        );
        assert!(with.work_s > plain.work_s);
        assert!(
            (1.0..=4.0).contains(&ratio),
            "{name}: estimate {:.2} s, measured {with_s:.2} s",
            with.work_s
        );
        assert!(
            with.work_drivers
                .iter()
                .any(|d| d.pointer == "/design_variables")
        );
    }
}
