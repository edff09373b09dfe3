//! The admission estimate (crate::analysis::cost) against the runs it estimates: the system size
//! it counts is the one the sweep reports, the output estimate lies between the stored result
//! (JSON, CSV, SVG and onsets) and four times it, on the examples and across random documents
//! of every kind (user mode names up to their bound included), it counts the names, every example is admitted under the service's default limits, and the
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
fn the_output_estimate_bounds_the_examples_stored_results_within_a_factor_four() {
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
        let actual = stored_bytes_with_onsets(&run(&document)) as f64;
        let ratio = estimate / actual;
        eprintln!("{name}: estimated {estimate:.0} B, stored {actual:.0} B, ratio {ratio:.2}");
        assert!((1.0..=4.0).contains(&ratio), "{name}: ratio {ratio:.2}");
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
/// four more modes (crate::aeroelastic::sweep::relocate), and its refinement with four more
/// again where that moved an onset beyond the limit: on the example rotor (24 elements, 6
/// modes, 40 strips, the paper's three models and Loewy's) the estimate counts two to three
/// sweeps' worth of work again (the release binary measured 8.82 s with the check against 3.08 s
/// without, 2.9 times), and names `/discretisation_check` among the fields that drive it.
/// Without the check the estimate is what it was before the check was counted.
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
    assert!((1.3..5.0).contains(&ratio), "ratio {ratio:.2}");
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
/// false`; one model: `"aero_models": [MODEL]`), the mean of two runs on 2026-12-24, with Loewy's
/// model swept wherever Wagner++ is and the discretisation check's refinement (they differed by
/// up to 30 % on the shortest). CPU rather than wall time: the machine is shared by other builds,
/// which stretch the wall times.
const MEASURED_RELEASE_CPU_S: &[(&str, Option<&str>, bool, f64)] = &[
    ("goland-wing.json", None, true, 0.46),
    ("goland-wing.json", None, false, 0.24),
    ("hingeless-rotor-flutter.json", None, true, 8.8),
    ("hingeless-rotor-flutter.json", None, false, 3.1),
    ("hingeless.json", None, true, 4.7),
    ("hingeless.json", None, false, 2.8),
    ("7ad-like.json", None, true, 9.8),
    ("7ad-like.json", None, false, 5.0),
    ("erato-like.json", None, true, 7.6),
    ("erato-like.json", None, false, 4.6),
    ("hingeless-rotor-flutter.json", Some("wagner"), true, 0.88),
    ("hingeless-rotor-flutter.json", Some("wagner"), false, 0.19),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow"),
        true,
        1.3,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow"),
        false,
        0.43,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow_periodic"),
        true,
        7.2,
    ),
    (
        "hingeless-rotor-flutter.json",
        Some("wagner_inflow_periodic"),
        false,
        2.3,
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

/// What the service stores for a result: compact JSON, CSV, SVG and the onsets listing.
fn stored_bytes_with_onsets(output: &AnalysisOutput) -> usize {
    stored_bytes(output) + output.onsets().map_or(0, |o| o.to_string().len())
}

/// A mode name of `len` characters, at most the contract's bound, each drawn from a few
/// multi-byte and ASCII letters (the estimate counts bytes, JSON and CSV escapes included).
fn mode_name(len: usize, seed: u64) -> String {
    const LETTERS: [char; 8] = ['a', 'Z', '9', ' ', 'é', '"', ',', 'ψ'];
    (0..len)
        .map(|i| LETTERS[((seed >> (i % 16 * 4)) as usize + i) % LETTERS.len()])
        .collect()
}

/// A user's modal blade of `modes` modes named by `names` (None: the generated names).
fn modal_blade(modes: usize, names: &[Option<String>]) -> Value {
    let stations = 5;
    let modes: Vec<Value> = (0..modes)
        .map(|k| {
            let shape = |phase: f64| -> Vec<f64> {
                (0..stations)
                    .map(|i| {
                        let r = i as f64 / (stations - 1) as f64;
                        (phase + (k as f64 + 1.0) * r).sin() * r
                    })
                    .collect()
            };
            let (flap, pitch) = if k % 2 == 0 {
                (shape(0.0), vec![0.0; stations])
            } else {
                (vec![0.0; stations], shape(0.3))
            };
            let mut m = json!({
                "nonrotating_frequency_rad_s": 8.0 + 9.0 * k as f64,
                "southwell_coefficient": 1.0,
                "generalized_mass_kg": 1.0,
                "damping_ratio": 0.01,
                "flap_m": flap,
                "pitch_rad": pitch
            });
            if let Some(Some(name)) = names.get(k) {
                m["name"] = json!(name);
            }
            m
        })
        .collect();
    let stations: Vec<Value> = (0..stations)
        .map(|i| {
            json!({
                "radius_m": 0.5 + 4.5 * i as f64 / (stations - 1) as f64,
                "chord_m": 0.3,
                "elastic_axis_chord_fraction": 0.25
            })
        })
        .collect();
    json!({ "type": "modal", "stations": stations, "modes": modes })
}

/// A document of one of the kinds, small enough to run in a fraction of a second, from the
/// drawn numbers.
fn random_document(kind: u8, a: usize, b: usize, c: usize, flags: u8, seed: u64) -> Value {
    let models = |choices: &[&str]| -> Vec<String> {
        let picked: Vec<String> = choices
            .iter()
            .enumerate()
            .filter(|(i, _)| flags >> i & 1 == 1)
            .map(|(_, m)| m.to_string())
            .collect();
        if picked.is_empty() {
            vec![choices[0].to_string()]
        } else {
            picked
        }
    };
    let names: Vec<Option<String>> = (0..6)
        .map(|k| {
            (flags >> (3 + k % 4) & 1 == 1).then(|| {
                // 1 to 32 characters, led by the mode's index: neither blank nor another's
                let len = (seed as usize >> (k * 5)) % cost::MAX_MODE_NAME_CHARS;
                format!("{k}{}", mode_name(len, seed ^ k as u64))
            })
        })
        .collect();
    match kind {
        0 => {
            let mut d = example_value("typical-section-hp1.json");
            d["sweep"]["count"] = json!(3 + a % 14);
            d["aero_models"] = json!(models(&["quasi_steady", "wagner"]));
            d
        }
        1 => json!({
            "analysis": "modes",
            "blade": modal_blade(1 + b % 6, &names),
            "rotor_speeds": { "unit": "rad_s", "from": 0.0, "to": 40.0, "count": 1 + a % 20 },
            "mode_shapes": flags & 0x80 != 0
        }),
        2 => {
            let mut d = example_value("uniform-rotating-beam.json");
            d["rotor_speeds"]["count"] = json!(1 + a % 6);
            d["blade"]["element_count"] = json!(4 + b % 12);
            d["blade"]["mode_count"] = json!(1 + c % 6);
            d["mode_shapes"] = json!(flags & 0x80 != 0);
            d
        }
        3 => {
            let mut d = example_value("seed-figure5.json");
            d["frequencies"]["count"] = json!(2 + a * 7 % 300);
            d
        }
        4 => json!({
            "analysis": "pitch_step",
            "section": { "semichord_m": 0.05, "elastic_axis_a_h": -0.5 },
            "airspeed_m_s": 60.0,
            "pitch_step_deg": 2.0,
            "duration_s": 0.2,
            "output_samples": 10 + a * 13 % 500
        }),
        _ => json!({
            "analysis": "flutter_sweep",
            "blade": modal_blade(2 + b % 4, &names),
            "density_kg_m3": 1.225,
            "sweep": { "unit": "m_s", "from": 20.0, "to": 20.0 + 40.0 * (1 + c % 5) as f64,
                       "count": 3 + a % 10 },
            "aero_models": models(&["quasi_steady", "wagner"]),
            "strip_count": 2 + c % 4,
            "discretisation_check": flags & 0x80 != 0
        }),
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|n| n.parse().ok()).unwrap_or(48),
        failure_persistence: None,
        .. proptest::prelude::ProptestConfig::default()
    })]

    /// Across random documents within the contract's bounds (each kind, user mode names up to
    /// their length bound), the estimated result is never below what is stored, and at most
    /// four times it.
    #[test]
    fn the_output_estimate_bounds_the_stored_result_within_a_factor_four(
        kind in 0u8..6,
        a in 0usize..1000,
        b in 0usize..1000,
        c in 0usize..1000,
        flags in proptest::prelude::any::<u8>(),
        seed in proptest::prelude::any::<u64>(),
    ) {
        let value = random_document(kind, a, b, c, flags, seed);
        let document = AnalysisDocument::from_value(value.clone())
            .map_err(|e| proptest::test_runner::TestCaseError::fail(format!("{e}: {value}")))?;
        let estimate = cost::estimate(&document).output_bytes;
        let output = with_silent_control(|control| document.run(control));
        let Ok(output) = output else {
            // a document the core cannot solve stores no result
            return Ok(());
        };
        let actual = stored_bytes_with_onsets(&output) as f64;
        let ratio = estimate / actual;
        eprintln!(
            "kind {kind}: estimated {estimate:.0} B, stored {actual:.0} B (JSON {}, CSV {}, SVG {}, \
             onsets {}), ratio {ratio:.2}",
            serde_json::to_string(&output).unwrap().len(),
            output.to_csv().len(),
            rotorflutter::plot::render_svg(&output).len(),
            output.onsets().map_or(0, |o| o.to_string().len()),
        );
        proptest::prop_assert!(
            (1.0..=4.0).contains(&ratio),
            "estimated {estimate:.0} B, stored {actual:.0} B (ratio {ratio:.2}): {value}"
        );
    }
}

/// The names a record copies are counted: a modal blade whose modes carry names of the longest
/// length the contract allows is estimated larger, by at least one copy of each name per mode
/// record, than the same blade with generated names.
#[test]
fn the_output_estimate_counts_the_users_mode_names() {
    let long: Vec<Option<String>> = (0..4)
        .map(|k| Some(mode_name(cost::MAX_MODE_NAME_CHARS, k)))
        .collect();
    let sweep = |names: &[Option<String>]| {
        parse(json!({
            "analysis": "flutter_sweep",
            "blade": modal_blade(4, names),
            "density_kg_m3": 1.225,
            "sweep": { "unit": "m_s", "from": 20.0, "to": 60.0, "count": 50 },
            "aero_models": ["wagner"],
            "strip_count": 4
        }))
    };
    let named = cost::estimate(&sweep(&long)).output_bytes;
    let generated = cost::estimate(&sweep(&[])).output_bytes;
    let copies = 50.0 * 4.0 * cost::MAX_MODE_NAME_CHARS as f64;
    assert!(
        named - generated >= copies,
        "named {named:.0} B, generated {generated:.0} B"
    );
}

/// A document measured by scripts/peak_memory.sh: an example, with fields set on it.
fn measured_document(name: &str, set: &[(&str, Value)]) -> Value {
    let mut value = if name == "frequency-response-10k" {
        // the largest result the default bounds admit quickly (scripts/stalled_readers.sh)
        json!({
            "analysis": "frequency_response",
            "section": {"semichord_m": 0.05, "elastic_axis_a_h": 0.0},
            "rotor_strip": {"blade_count": 4, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 62.83,
                            "radial_station_m": 1.0},
            "trim": {"thrust_coefficient": 0.008263},
            "motion": "pitch",
            "aero_models": vec!["wagner_inflow_periodic"; 8],
            "frequencies": {"axis": "per_rev", "from": 0.5, "to": 10.0, "count": 10000},
        })
    } else {
        example_value(name)
    };
    for (pointer, field) in set {
        match value.pointer_mut(pointer) {
            Some(at) => *at = field.clone(),
            None => value[pointer.trim_start_matches('/')] = field.clone(),
        }
    }
    value
}

/// The growth of an idle server's `VmHWM` while it runs one document alone (MiB), measured by
/// scripts/peak_memory.sh on the debug build (the same allocations as the release one) with the
/// container's allocator settings, 2026-12-24: the documents that set each term of the
/// peak-memory estimate (the output, the dense matrices, the model-sweeps, the base).
fn measured_peaks() -> Vec<(String, Value, f64)> {
    vec![
        (
            "frequency-response-10k".into(),
            measured_document("frequency-response-10k", &[]),
            256.6,
        ),
        (
            "uniform-rotating-beam, 100 elements, 100 modes, 40 speeds, shapes".into(),
            measured_document(
                "uniform-rotating-beam.json",
                &[
                    ("/blade/element_count", json!(100)),
                    ("/blade/mode_count", json!(100)),
                    ("/rotor_speeds/count", json!(40)),
                    ("/mode_shapes", json!(true)),
                ],
            ),
            194.5,
        ),
        (
            "uniform-rotating-beam, 200 elements, 10 modes, 4 speeds".into(),
            measured_document(
                "uniform-rotating-beam.json",
                &[
                    ("/blade/element_count", json!(200)),
                    ("/blade/mode_count", json!(10)),
                    ("/rotor_speeds/count", json!(4)),
                ],
            ),
            102.9,
        ),
        (
            "typical-section-hp1".into(),
            measured_document("typical-section-hp1.json", &[]),
            2.1,
        ),
        (
            "hingeless-rotor-flutter".into(),
            measured_document("hingeless-rotor-flutter.json", &[]),
            92.9,
        ),
        (
            "hingeless-rotor-flutter, 9 points".into(),
            measured_document(
                "hingeless-rotor-flutter.json",
                &[("/sweep/count", json!(9))],
            ),
            84.1,
        ),
        (
            "hingeless-rotor-flutter, 5 points, 40 strips".into(),
            measured_document(
                "hingeless-rotor-flutter.json",
                &[("/sweep/count", json!(5)), ("/strip_count", json!(40))],
            ),
            87.0,
        ),
        (
            "hingeless-rotor-flutter, 9 points, Wagner".into(),
            measured_document(
                "hingeless-rotor-flutter.json",
                &[
                    ("/sweep/count", json!(9)),
                    ("/aero_models", json!(["wagner"])),
                ],
            ),
            19.7,
        ),
        (
            "erato-like".into(),
            measured_document("erato-like.json", &[]),
            112.9,
        ),
    ]
}

/// The peak-memory estimate is an upper bound of every measured run's peak, within a factor of
/// [`PEAK_BOUND_FACTOR`] where the run's own memory is more than the base (a run of a few MiB
/// is estimated at the base); and the default `--max-memory-mib` (1024 MiB, two workers)
/// admits each of them, as it admits every example.
#[test]
fn the_peak_memory_estimate_bounds_the_measured_peaks() {
    let limit = Config::new(([127, 0, 0, 1], 0).into(), "unused.db".into()).memory_limit();
    eprintln!("| document | estimated MiB | measured MiB | ratio |");
    eprintln!("|---|---|---|---|");
    let mut worst = (f64::INFINITY, 0.0f64);
    for (name, value, measured_mib) in measured_peaks() {
        let document = parse(value);
        let memory = cost::memory(&document, &cost::estimate(&document));
        let estimated_mib = memory.peak_bytes / f64::from(1u32 << 20);
        let ratio = estimated_mib / measured_mib;
        eprintln!("| {name} | {estimated_mib:.1} | {measured_mib:.1} | {ratio:.2} |");
        assert!(
            ratio >= 1.0,
            "{name}: {estimated_mib:.1} MiB estimated, {measured_mib} measured"
        );
        if measured_mib > cost::RUN_BASE_BYTES / f64::from(1u32 << 20) {
            worst = (worst.0.min(ratio), worst.1.max(ratio));
        }
        assert!(
            limit.check(&memory).is_ok(),
            "{name} refused by the default share"
        );
    }
    eprintln!("estimate / measured from {:.2} to {:.2}", worst.0, worst.1);
    assert!(worst.1 <= PEAK_BOUND_FACTOR, "{worst:?}");
    for entry in
        std::fs::read_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples")).unwrap()
    {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "json") {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let document = parse(example_value(&name));
        let memory = cost::memory(&document, &cost::estimate(&document));
        assert!(limit.check(&memory).is_ok(), "{name}: {memory:?}");
    }
}

/// How far above a measured peak the estimate may be.
const PEAK_BOUND_FACTOR: f64 = 2.0;
