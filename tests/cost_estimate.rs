//! The admission estimate (crate::analysis::cost) against the runs it estimates: the system size
//! it counts is the one the sweep reports, the output estimate is within a factor of two of
//! the stored result, every example is admitted under the service's default limits, and the
//! single-field maxima are refused at the fields that drive them. `calibration` (ignored: it
//! takes a minute and depends on the machine) prints estimate against measured time.

use std::path::PathBuf;
use std::time::Instant;

use rotorflutter::analysis::cost::{self, CostEstimate, CostLimits};
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use rotorflutter::service::config::Config;
use serde_json::{Value, json};

fn example_value(name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn parse(value: Value) -> AnalysisDocument {
    AnalysisDocument::from_value(value).unwrap()
}

fn run(document: &AnalysisDocument) -> AnalysisOutput {
    with_silent_control(|control| document.run(control)).unwrap()
}

/// What the service stores for a result: compact JSON, CSV and SVG.
fn stored_bytes(output: &AnalysisOutput) -> usize {
    serde_json::to_string(output).unwrap().len()
        + output.to_csv().len()
        + rotorflutter::plot::render_svg(output).len()
}

fn default_limits() -> CostLimits {
    Config::new(([127, 0, 0, 1], 0).into(), "unused.db".into()).limits
}

#[test]
fn the_system_size_counted_is_the_one_each_sweep_reports() {
    for name in ["typical-section-hp1.json", "goland-wing.json"] {
        let document = parse(example_value(name));
        let AnalysisDocument::FlutterSweep(sweep) = &document else {
            panic!("{name} is a sweep");
        };
        let counted = cost::sweep_system_dimensions(sweep);
        let AnalysisOutput::FlutterSweep(output) = run(&document) else {
            panic!("{name} runs as a sweep");
        };
        let reported: Vec<_> = output
            .results
            .iter()
            .map(|r| (r.aero_model, r.system_dimension))
            .collect();
        assert_eq!(counted, reported, "{name}");
    }
}

#[test]
fn the_output_estimate_is_within_a_factor_two_of_the_stored_result() {
    let mut shapes = example_value("uniform-rotating-beam.json");
    shapes["mode_shapes"] = json!(true);
    let cases = [
        (
            "typical-section-hp1.json",
            example_value("typical-section-hp1.json"),
        ),
        ("goland-wing.json", example_value("goland-wing.json")),
        (
            "uniform-rotating-beam.json",
            example_value("uniform-rotating-beam.json"),
        ),
        ("uniform-rotating-beam.json with mode shapes", shapes),
        ("seed-figure5.json", example_value("seed-figure5.json")),
        (
            "seed-figure11-wing.json",
            example_value("seed-figure11-wing.json"),
        ),
    ];
    for (name, value) in cases {
        let document = parse(value);
        let estimate = cost::estimate(&document).output_bytes;
        let actual = stored_bytes(&run(&document)) as f64;
        let ratio = estimate / actual;
        eprintln!("{name}: estimated {estimate:.0} B, stored {actual:.0} B, ratio {ratio:.2}");
        assert!((0.5..=2.0).contains(&ratio), "{name}: ratio {ratio:.2}");
    }
}

#[test]
fn every_example_is_admitted_under_the_default_limits() {
    let limits = default_limits();
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let value: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let estimate = cost::estimate(&parse(value));
        assert!(
            limits.check(&estimate).is_ok(),
            "{}: {estimate:?}",
            path.display()
        );
        seen += 1;
    }
    assert!(seen >= 15, "{seen} examples");
}

fn pointers(estimate: &CostEstimate) -> Vec<String> {
    match default_limits().check(estimate) {
        Ok(()) => Vec::new(),
        Err(errors) => errors.0.into_iter().map(|e| e.pointer).collect(),
    }
}

#[test]
fn single_field_maxima_are_refused_at_the_fields_that_drive_them() {
    // 400 beam elements: one structural solve of 2000 degrees of freedom (about 6 s here)
    let mut beam = example_value("uniform-rotating-beam.json");
    beam["blade"]["element_count"] = json!(400);
    let estimate = cost::estimate(&parse(beam));
    assert!(estimate.largest_solve_s > 5.0, "{estimate:?}");
    assert_eq!(pointers(&estimate), ["/blade/element_count"]);

    // Wagner++ with 200 periodicity iterations on the rotor: work, not one solve
    let mut sweep = example_value("hingeless-rotor-flutter.json");
    sweep["periodicity"] = json!({ "max_iterations": 200 });
    sweep["sweep"]["count"] = json!(2001);
    let estimate = cost::estimate(&parse(sweep));
    let fields = pointers(&estimate);
    assert!(
        fields.contains(&"/periodicity/max_iterations".to_string())
            && fields.contains(&"/sweep/count".to_string()),
        "{fields:?}"
    );
    assert!(estimate.largest_solve_s < 0.1, "{estimate:?}");

    // the estimate grows as the cube of the beam size: twice the elements, eight times the solve
    let solve = |elements: u32| {
        let mut beam = example_value("uniform-rotating-beam.json");
        beam["blade"]["element_count"] = json!(elements);
        cost::estimate(&parse(beam)).largest_solve_s
    };
    assert!((solve(200) / solve(100) - 8.0).abs() < 1e-9);
}

/// Estimate against measured computing time on examples and two bigger variants; prints the
/// table the README quotes. `cargo test --test cost_estimate -- --ignored --nocapture`.
#[test]
#[ignore = "takes a minute; the times depend on the machine and its load"]
fn calibration() {
    let mut big_beam = example_value("uniform-rotating-beam.json");
    big_beam["blade"]["element_count"] = json!(200);
    big_beam["rotor_speeds"]["count"] = json!(5);
    let mut big_sweep = example_value("hingeless-rotor-flutter.json");
    big_sweep["rotor"]["blade"]["mode_count"] = json!(50);
    big_sweep["rotor"]["blade"]["element_count"] = json!(24);
    big_sweep["strip_count"] = json!(100);
    big_sweep["aero_models"] = json!(["wagner"]);
    big_sweep["sweep"]["count"] = json!(5);
    let cases = [
        (
            "typical-section-hp1.json",
            example_value("typical-section-hp1.json"),
        ),
        ("goland-wing.json", example_value("goland-wing.json")),
        (
            "hingeless-rotor-flutter.json",
            example_value("hingeless-rotor-flutter.json"),
        ),
        (
            "articulated-blade.json",
            example_value("articulated-blade.json"),
        ),
        ("modes, 200 elements, 5 speeds", big_beam),
        ("sweep, 50 modes, 100 strips, 5 points", big_sweep),
    ];
    eprintln!("| document | estimated s | measured s | estimate / measured |");
    eprintln!("|---|---|---|---|");
    for (name, value) in cases {
        let document = parse(value);
        let estimate = cost::estimate(&document).work_s;
        let start = Instant::now();
        run(&document);
        let measured = start.elapsed().as_secs_f64();
        eprintln!(
            "| {name} | {estimate:.3} | {measured:.3} | {:.2} |",
            estimate / measured
        );
    }
}
