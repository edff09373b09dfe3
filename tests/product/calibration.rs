//! The shipped calibration example (examples/calibration-hingeless-synthetic.json, docs/MODEL.md
//! §5.10): run as `rotorflutter run` runs it, it recovers the three scales its targets were
//! made with, and its admission estimate bounds what it costs and stores.

use std::path::PathBuf;
use std::time::Instant;

use rotorflutter::analysis::cost;
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::{Value, json};

fn example() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples/calibration-hingeless-synthetic.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The example's targets are the frequencies of the hingeless-rotor-flutter blade with
/// EI_flap ×1.15, GJ ×0.90 and m ×1.05, rounded to 1e-6 Hz as a shake test would print them.
#[test]
fn the_calibration_example_recovers_its_three_scales_within_its_estimate() {
    let document = AnalysisDocument::from_value(example()).unwrap();
    let estimate = cost::estimate(&document);
    let started = Instant::now();
    let output = with_silent_control(|c| document.run(c)).unwrap();
    let elapsed_s = started.elapsed().as_secs_f64();
    let AnalysisOutput::Calibration(out) = &output else {
        panic!("not a calibration");
    };
    assert!(out.converged, "{}", out.stop_reason);
    for (v, truth) in out.variables.iter().zip([1.15, 0.90, 1.05]) {
        // the targets' rounding to 1e-6 Hz leaves the scales a few 1e-8 off
        assert!((v.value - truth).abs() < 1e-6, "{}: {}", v.name, v.value);
    }
    assert!(out.iteration_count <= 6, "{} trials", out.iteration_count);
    let stored = serde_json::to_string(&output).unwrap().len()
        + output.to_csv().len()
        + rotorflutter::plot::render_svg(&output).len();
    // an upper bound: the estimate counts every allowed iteration's record
    eprintln!(
        "estimated {:.0} B and {:.2} s, stored {stored} B in {elapsed_s:.2} s",
        estimate.output_bytes, estimate.work_s
    );
    assert!(estimate.output_bytes >= stored as f64);
    assert!(estimate.output_bytes <= 3.0 * stored as f64);
    assert!(estimate.work_s >= elapsed_s);
}

#[test]
fn more_iterations_than_the_bound_are_refused_at_max_iterations() {
    let mut value = example();
    value["max_iterations"] = json!(201);
    let errors = AnalysisDocument::from_value(value).unwrap_err();
    assert_eq!(errors.0.len(), 1, "{errors}");
    assert_eq!(errors.0[0].pointer, "/max_iterations");
}

/// The stdlib Python client (examples/clients/rotorflutter_client.py) against a live
/// `rotorflutter serve`: it prints the fitted values the library computes.
#[test]
fn the_python_client_prints_the_librarys_fitted_values() {
    let mut value = example();
    value["blade"]["element_count"] = json!(12);
    let document = AnalysisDocument::from_value(value.clone()).unwrap();
    let AnalysisOutput::Calibration(expected) = with_silent_control(|c| document.run(c)).unwrap()
    else {
        panic!("not a calibration");
    };

    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("calibration.json");
    std::fs::write(&file, value.to_string()).unwrap();
    let server = crate::spawn::Binary::start(&dir.path().join("rf.db"), &[], None);
    let script =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/clients/rotorflutter_client.py");
    let out = std::process::Command::new("python3")
        .current_dir(dir.path())
        .arg(script)
        .args(["--url", &server.address])
        .arg(&file)
        .output()
        .expect("python3 is needed for the client tests");
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let printed: Value = serde_json::from_slice(&out.stdout).expect("a JSON object");
    // the server's result differs from this thread's run in the last bits (measured: an ulp)
    for v in &expected.variables {
        let value = printed[&v.name].as_f64().expect("a number per variable");
        assert!((value - v.value).abs() < 1e-9 * v.value.abs(), "{printed}");
    }
    assert_eq!(printed.as_object().unwrap().len(), expected.variables.len());
    drop(server);
}

fn example_named(name: &str) -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every number of `a` equals `b`'s within `relative` (and the same structure otherwise).
fn assert_close(a: &Value, b: &Value, relative: f64, at: &str) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (k, v) in x {
                assert_close(v, &y[k], relative, &format!("{at}/{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_close(v, w, relative, &format!("{at}/{i}"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= relative * x.abs().max(y.abs()),
                "{at}: {x} vs {y}"
            );
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

/// examples/7ad-class.json is the blade examples/calibration-7ad-class.json fits: run as
/// shipped, the calibration meets its onset and frequency targets with the couplings asked
/// for, and its calibrated blade is the shipped document's.
#[test]
fn the_7ad_class_blade_is_what_its_calibration_fits() {
    let document = AnalysisDocument::from_value(example_named("calibration-7ad-class.json"))
        .unwrap_or_else(|e| panic!("{e}"));
    let estimate = cost::estimate(&document);
    let started = Instant::now();
    let output = with_silent_control(|c| document.run(c)).unwrap();
    let elapsed_s = started.elapsed().as_secs_f64();
    let AnalysisOutput::Calibration(out) = &output else {
        panic!("not a calibration");
    };
    let stored = serde_json::to_string(&output).unwrap().len()
        + output.to_csv().len()
        + rotorflutter::plot::render_svg(&output).len();
    eprintln!(
        "estimated {:.0} B and {:.2} s, stored {stored} B in {elapsed_s:.2} s",
        estimate.output_bytes, estimate.work_s
    );
    // upper bounds: the estimate counts every allowed trial, each a sweep with sensitivities
    assert!(estimate.output_bytes >= stored as f64);
    assert!(estimate.work_s >= elapsed_s);
    assert!(out.converged, "{}", out.stop_reason);
    for t in &out.targets {
        assert!(t.relative_residual.abs() < 1e-9, "{t:?}");
    }
    assert!(!out.onset_targets.is_empty());
    for t in &out.onset_targets {
        assert!(t.relative_residual.abs() < 1e-9, "{t:?}");
        assert_eq!(Some(&t.coupled_with), t.coupling.as_ref(), "{t:?}");
    }
    let fitted = &out.calibrated_flutter_sweep.as_ref().unwrap()["rotor"]["blade"];
    let shipped = &example_named("7ad-class.json")["rotor"]["blade"];
    // the shipped values are the fit's to the digits JSON prints; another machine's fit
    // differs in the last bits
    assert_close(fitted, shipped, 1e-9, "/rotor/blade");
}
