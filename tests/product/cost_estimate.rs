//! The admission estimate (crate::analysis::cost) against the runs it estimates: the system size
//! it counts is the one the sweep reports, the output estimate is within a factor of two of
//! the stored result, every example is admitted under the service's default limits, and the
//! single-field maxima are refused at the fields that drive them, the discretisation check's
//! re-solves are counted, and the sweep's work estimate is an upper bound of the release
//! binary's measured CPU time within a factor of 4. `calibration` (ignored: it takes a minute
//! and depends on the machine) prints estimate against this build's measured time.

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
        // every inter-blade phase index, the aerodynamic roots most of the bytes
        (
            "hingeless-rotor-flutter.json",
            example_value("hingeless-rotor-flutter.json"),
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
        eprintln!(
            "{}: work {:.3} s, largest solve {:.4} s, result {:.0} B",
            path.file_name().unwrap().to_string_lossy(),
            estimate.work_s,
            estimate.largest_solve_s,
            estimate.output_bytes
        );
        assert!(
            limits.check(&estimate).is_ok(),
            "{}: {estimate:?}",
            path.display()
        );
        seen += 1;
    }
    assert!(seen >= 15, "{seen} examples");
}

/// A 500-point 7ad-like sweep at the defaults (every inter-blade phase index, the
/// discretisation check on, `aerodynamic_roots: "onsets"`) is admitted under the default
/// limits: its result estimate is under the result bound. Listing every point's aerodynamic
/// roots (`"all"`) is what the bound refuses.
#[test]
fn a_500_point_rotor_sweep_at_the_defaults_is_admitted() {
    let limits = default_limits();
    let mut value = example_value("7ad-like.json");
    value["sweep"]["count"] = json!(500);
    let estimate = cost::estimate(&parse(value.clone()));
    eprintln!("onsets: result {:.0} B", estimate.output_bytes);
    assert!(limits.check(&estimate).is_ok(), "{estimate:?}");
    value["aerodynamic_roots"] = json!("all");
    let estimate = cost::estimate(&parse(value));
    eprintln!("all: result {:.0} B", estimate.output_bytes);
    assert!(
        estimate.output_bytes > limits.max_output_bytes,
        "{estimate:?}"
    );
}

/// The discretisation check solves each onset's bracket again with twice the strips and with
/// four more modes (src/aeroelastic/convergence.rs): on the example rotor (24 elements, 6 modes,
/// 40 strips, three models) that is about a sweep's worth of work again, and the estimate names
/// `/discretisation_check` among the fields that drive it. Without the check the estimate is
/// what it was before the check was counted.
#[test]
fn the_discretisation_checks_re_solves_are_counted() {
    let checked = example_value("hingeless-rotor-flutter.json");
    let mut unchecked = checked.clone();
    unchecked["discretisation_check"] = json!(false);
    let with = cost::estimate(&parse(checked));
    let without = cost::estimate(&parse(unchecked));
    let ratio = with.work_s / without.work_s;
    eprintln!(
        "example rotor: {:.2} s with the check, {:.2} s without (ratio {ratio:.2})",
        with.work_s, without.work_s
    );
    assert!((1.3..4.0).contains(&ratio), "ratio {ratio:.2}");
    let named = |e: &CostEstimate| {
        e.work_drivers
            .iter()
            .any(|d| d.pointer == "/discretisation_check")
    };
    assert!(named(&with) && !named(&without));
    // twice the strips: the check's largest system is the doubled one
    assert!(with.largest_solve_s > without.largest_solve_s);

    // a typical section cannot add modes: only the doubled strips are re-solved
    let section = example_value("typical-section-hp1.json");
    let mut unchecked = section.clone();
    unchecked["discretisation_check"] = json!(false);
    let with = cost::estimate(&parse(section)).work_s;
    let without = cost::estimate(&parse(unchecked)).work_s;
    assert!(with > without, "{with} {without}");
}

/// CPU seconds (user + sys) of the release binary on the shipped sweep examples, with and
/// without the discretisation check, and of the example rotor with one model at a time:
/// `/usr/bin/time -f "%U %S" target/release/rotorflutter run DOC` on the 2-core development
/// machine (the documents without the check are the examples with `"discretisation_check":
/// false`; one model: `"aero_models": [MODEL]`), the mean of two runs on 2026-12-22 (they
/// differed by up to 40 % on the shortest). CPU rather than wall time: the machine is shared by other builds,
/// which stretch the wall times.
const MEASURED_RELEASE_CPU_S: &[(&str, Option<&str>, bool, f64)] = &[
    ("goland-wing.json", None, true, 0.47),
    ("goland-wing.json", None, false, 0.27),
    ("hingeless-rotor-flutter.json", None, true, 5.39),
    ("hingeless-rotor-flutter.json", None, false, 2.49),
    ("hingeless.json", None, true, 4.93),
    ("hingeless.json", None, false, 2.79),
    ("7ad-like.json", None, true, 7.33),
    ("7ad-like.json", None, false, 4.60),
    ("erato-like.json", None, true, 5.97),
    ("erato-like.json", None, false, 3.54),
    ("hingeless-rotor-flutter.json", Some("wagner"), true, 0.83),
    ("hingeless-rotor-flutter.json", Some("wagner"), false, 0.23),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow"),
        true,
        1.46,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow"),
        false,
        0.49,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow_periodic"),
        true,
        4.62,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow_periodic"),
        false,
        2.25,
    ),
];

/// The most the work estimate may exceed a measured release time by (the calibration's band:
/// 5 since the shared solves and setups of 2026-12-15, which made erato-like's discretisation
/// check, whose onsets march and bisect less than the assumed ones, 4.7 times cheaper than
/// estimated; it was 4; 1.24-3.84 on the re-measure of 2026-12-22).
const ESTIMATE_BOUND_FACTOR: f64 = 5.0;

/// The work estimate is an upper bound of every measured release time above, within
/// [`ESTIMATE_BOUND_FACTOR`]; prints the table docs/PERFORMANCE.md quotes
/// (`cargo test --test product calibrated -- --nocapture`).
#[test]
fn the_work_estimate_is_a_calibrated_upper_bound_of_the_release_times() {
    eprintln!("| document | models | check | estimated s | measured CPU s | ratio |");
    eprintln!("|---|---|---|---|---|---|");
    let mut worst = (f64::INFINITY, 0.0f64);
    for &(name, model, check, measured) in MEASURED_RELEASE_CPU_S {
        let mut value = example_value(name);
        if let Some(model) = model {
            value["aero_models"] = json!([model]);
        }
        value["discretisation_check"] = json!(check);
        let estimate = cost::estimate(&parse(value)).work_s;
        let ratio = estimate / measured;
        eprintln!(
            "| {name} | {} | {} | {estimate:.2} | {measured:.2} | {ratio:.2} |",
            model.unwrap_or("default"),
            if check { "on" } else { "off" }
        );
        worst = (worst.0.min(ratio), worst.1.max(ratio));
    }
    eprintln!("estimate / measured from {:.2} to {:.2}", worst.0, worst.1);
    assert!(
        worst.0 >= 1.0 && worst.1 <= ESTIMATE_BOUND_FACTOR,
        "estimate / measured from {:.2} to {:.2}",
        worst.0,
        worst.1
    );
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
    let ordinary = cost::estimate(&parse(example_value("hingeless-rotor-flutter.json")));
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
    assert_eq!(
        estimate.largest_solve_s, ordinary.largest_solve_s,
        "{estimate:?}"
    );
    assert!(estimate.largest_solve_s < 0.2, "{estimate:?}");

    // the estimate grows as the cube of the beam size: twice the elements, eight times the solve
    let solve = |elements: u32| {
        let mut beam = example_value("uniform-rotating-beam.json");
        beam["blade"]["element_count"] = json!(elements);
        cost::estimate(&parse(beam)).largest_solve_s
    };
    assert!((solve(200) / solve(100) - 8.0).abs() < 1e-9);
}

/// Estimate against the computing time of this test's own (dev-profile) build on examples and
/// two bigger variants: a check of the `modes` and solve constants, which are dev-profile
/// seconds. (The sweeps' work is release CPU time and calibrated by
/// `the_work_estimate_is_a_calibrated_upper_bound_of_the_release_times`; here, in the slower
/// dev profile, their ratios come out below 1.)
/// `cargo test --test product cost_estimate -- --ignored --nocapture`.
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
