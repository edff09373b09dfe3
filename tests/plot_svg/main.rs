//! The SVG pictures of `rotorflutter::plot::render_svg`, for every analysis kind: well-formed
//! XML, lines drawn, onsets marked where (and only where) the sweep has them, low-confidence
//! joins flagged, the rotor references (100 % nominal, n/rev) present; and `run --svg` writes it.

#[path = "../common/mod.rs"]
mod common;

use common::example;

use std::process::Command;
use std::sync::OnceLock;

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::FlutterSweepOutput;
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::Value;

mod cli;
mod geometry;
mod rendering;
mod roots;

use geometry::panels;

fn run(document: Value) -> AnalysisOutput {
    let document = AnalysisDocument::from_value(document).expect("valid document");
    with_silent_control(|c| document.run(c)).expect("analysis runs")
}

/// Parses the picture and checks what every picture must have: an `svg` root with a size, and
/// for every `path` a non-empty `d`; returns the number of drawn lines (paths with a segment).
fn check_well_formed(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    for attribute in ["width", "height", "viewBox"] {
        assert!(
            root.attribute(attribute).is_some(),
            "svg without {attribute}"
        );
    }
    let paths: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("path"))
        .collect();
    for p in &paths {
        let d = p.attribute("d").unwrap_or("");
        assert!(!d.is_empty(), "a path without data");
        assert!(
            !d.contains("NaN") && !d.contains("inf"),
            "non-finite path data: {d}"
        );
    }
    paths
        .iter()
        .filter(|p| p.attribute("d").is_some_and(|d| d.contains('L')))
        .count()
}

fn count_class(svg: &str, tag: &str, class: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("class") == Some(class))
        .count()
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("XML");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").to_string())
        .collect()
}

#[test]
fn hp1_sweep_marks_and_labels_its_onsets() {
    let output = run(example("typical-section-hp1.json"));
    let AnalysisOutput::FlutterSweep(sweep) = &output else {
        panic!("a flutter sweep");
    };
    assert!(!sweep.onsets.is_empty(), "HP-1 has onsets");
    let svg = rotorflutter::plot::render_svg(&output);
    // Two panels per model, one line per mode in each.
    let modes = sweep.results[0].points[0].modes.len();
    assert!(check_well_formed(&svg) >= 2 * sweep.results.len() * modes);
    // Each onset: one marker in the frequency panel, one in the damping panel, one label;
    // plus one in the symbol key for each kind of onset there is.
    let mut kinds: Vec<InstabilityKind> = sweep.onsets.iter().map(|o| o.kind).collect();
    kinds.dedup();
    kinds.sort_by_key(|k| *k as u8);
    kinds.dedup();
    assert_eq!(
        count_class(&svg, "path", "onset"),
        2 * sweep.onsets.len() + kinds.len()
    );
    assert_eq!(count_class(&svg, "text", "onset-label"), sweep.onsets.len());
    let wagner = sweep
        .onsets
        .iter()
        .find(|o| o.aero_model.name() == "wagner" && o.kind == InstabilityKind::Flutter)
        .expect("a Wagner flutter onset");
    // Three significant digits: 2.17 m/s.
    assert!((1.0..10.0).contains(&wagner.value));
    let label = format!("flutter {} {:.2} m/s", wagner.coupled_with, wagner.value);
    assert!(
        texts(&svg).iter().any(|t| t == &label),
        "no label {label:?} in {:?}",
        texts(&svg)
    );
    // Every low-confidence join is flagged in both panels of its model (all lie in range).
    let low: usize = sweep
        .results
        .iter()
        .flat_map(|m| m.points.iter().flat_map(|p| p.modes.iter()))
        .filter(|m| m.low_confidence)
        .count();
    assert!(
        low > 0,
        "the quasi-steady HP-1 sweep has low-confidence joins"
    );
    // In the damping panel, those the damping axis shows (it is scaled to the data near ζ = 0,
    // and a low-confidence join at a real root's ζ = ±1 lies beyond it).
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let damping = panels(&doc, "sweep-damping-").remove(0);
    let shown = sweep
        .results
        .iter()
        .flat_map(|m| m.points.iter().flat_map(|p| p.modes.iter()))
        .filter(|m| m.low_confidence)
        .filter(|m| m.damping_ratio >= damping.y_lo && m.damping_ratio <= damping.y_hi)
        .count();
    assert_eq!(count_class(&svg, "circle", "low-confidence"), low + shown);
}

#[test]
fn a_sweep_without_onset_draws_no_onset_marker() {
    let mut document = example("typical-section-hp1.json");
    // Below the quasi-steady onset at 0.94 m/s.
    document["sweep"] = serde_json::json!({ "unit": "m_s", "from": 0.5, "to": 0.8, "count": 7 });
    let output = run(document);
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    assert_eq!(count_class(&svg, "text", "onset-label"), 0);
    // Not even in the symbol key.
    assert_eq!(count_class(&svg, "path", "onset"), 0);
    assert!(texts(&svg).iter().any(|t| t.starts_with("No onset")));
}

#[test]
fn rotor_sweep_has_nominal_and_per_rev_lines_and_percent_onsets() {
    // The example's rotor, on a short sweep with one model to keep the test quick.
    let mut document = example("hingeless-rotor-flutter.json");
    document["sweep"] =
        serde_json::json!({ "unit": "percent_nominal", "from": 100.0, "to": 160.0, "count": 7 });
    document["aero_models"] = serde_json::json!(["wagner"]);
    let output = run(document);
    let AnalysisOutput::FlutterSweep(sweep) = &output else {
        panic!("a flutter sweep");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "100 % nominal"));
    assert!(texts.iter().any(|t| t == "1/rev" || t == "2/rev"));
    assert!(texts.iter().any(|t| t == "rotor speed [% of nominal]"));
    assert!(texts.iter().any(|t| t == "frequency [per rev]"));
    let onset = sweep
        .onsets
        .first()
        .expect("the example rotor flutters below 160 %");
    let percent = onset
        .percent_nominal
        .expect("a rotor onset has a percentage");
    assert!(
        texts
            .iter()
            .any(|t| t.ends_with(&format!("{percent:.0} %")) && t.contains(&onset.coupled_with)),
        "no onset label at {percent:.0} % in {texts:?}"
    );
}

/// A rotor at a very low nominal speed (1e-4 rpm) puts its modes at millions of per-rev: the
/// picture still draws only as many n/rev lines as its panel can space 30 px apart, not one
/// per rev (which made an SVG of 88 MB from a 2 kB document, and at lower speeds never ended).
#[test]
fn a_very_low_nominal_speed_draws_only_the_per_rev_lines_the_panel_can_space() {
    let mut document = example("hingeless-rotor-flutter.json");
    document["rotor"]["nominal_rotor_speed_rpm"] = serde_json::json!(1e-4);
    document["sweep"] =
        serde_json::json!({ "unit": "percent_nominal", "from": 40.0, "to": 200.0, "count": 3 });
    document["aero_models"] = serde_json::json!(["wagner"]);
    let svg = rotorflutter::plot::render_svg(&run(document));
    check_well_formed(&svg);
    let per_rev = texts(&svg).iter().filter(|t| t.ends_with("/rev")).count();
    // a panel of 240 px holds at most 9 lines 30 px apart
    assert!((1..=9).contains(&per_rev), "{per_rev} per-rev labels");
    assert!(svg.len() < 200_000, "{} bytes", svg.len());
}

#[test]
fn campbell_diagram_has_a_line_per_mode_and_the_per_rev_lines() {
    let output = run(example("uniform-rotating-beam.json"));
    let AnalysisOutput::Modes(modes) = &output else {
        panic!("modes");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    let lines = check_well_formed(&svg);
    let mode_count = modes.points[0].modes.len();
    // Mode lines, their leader lines, and the n/rev lines.
    assert!(lines > 2 * mode_count, "{lines} lines");
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "1/rev"));
    for m in &modes.points.last().expect("points").modes {
        assert!(texts.contains(&m.name), "no label for {}", m.name);
    }
}

#[test]
fn frequency_response_draws_models_solid_and_references_dashed() {
    let output = run(example("seed-figure12.json"));
    let AnalysisOutput::FrequencyResponse(response) = &output else {
        panic!("frequency response");
    };
    let svg = rotorflutter::plot::render_svg(&output);
    check_well_formed(&svg);
    let doc = roxmltree::Document::parse(&svg).expect("XML");
    let dashed_curves = doc
        .descendants()
        .filter(|n| {
            n.has_tag_name("path")
                && n.attribute("stroke-dasharray").is_some()
                && n.attribute("d")
                    .is_some_and(|d| d.matches('L').count() > 10)
        })
        .count();
    let references = response
        .curves
        .iter()
        .filter(|c| c.name == "theodorsen" || c.name == "loewy")
        .count();
    assert!(references >= 2, "Figure 12 has Theodorsen and Loewy");
    // Amplitude and phase of each reference.
    assert_eq!(dashed_curves, 2 * references);
    let texts = texts(&svg);
    for c in &response.curves {
        assert!(texts.contains(&c.label), "no label for {}", c.label);
    }
}

#[test]
fn pitch_step_draws_effective_angle_and_pitch() {
    let output = run(example("seed-figure11-rotor.json"));
    let svg = rotorflutter::plot::render_svg(&output);
    assert!(check_well_formed(&svg) >= 2);
    let texts = texts(&svg);
    assert!(texts.iter().any(|t| t == "α_eff"));
    assert!(texts.iter().any(|t| t == "pitch θ"));
}

#[test]
fn run_writes_the_picture_with_svg() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("hp1.svg");
    let status = Command::new(env!("CARGO_BIN_EXE_rotorflutter"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["run", "--csv", "--svg"])
        .arg(&out)
        .arg("examples/typical-section-hp1.json")
        .output()
        .expect("rotorflutter runs");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(String::from_utf8_lossy(&status.stdout).starts_with("aero_model,"));
    let svg = std::fs::read_to_string(&out).expect("the picture was written");
    check_well_formed(&svg);
    assert!(count_class(&svg, "path", "onset") > 1);
}
