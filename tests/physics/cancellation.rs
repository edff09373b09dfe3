//! Cancellation inside a run of the core: a pitch step's longest time march (2·10⁷ RK4 steps,
//! seconds of work in one call) stops within milliseconds of the request, as `Cancelled`, not
//! as a numerical failure; the same document runs to its end when nobody cancels.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rotorflutter::analysis::{AnalysisDocument, RunControl};
use rotorflutter::error::AnalysisError;
use serde_json::json;

/// The rotor strip's pitch step at the core's step limit: a 6 ms ramp (a 30 µs step) over
/// 600 s.
fn longest_march() -> AnalysisDocument {
    AnalysisDocument::from_value(march(0.006, 600.0)).unwrap()
}

/// The rotor strip's pitch step with a ramp of `ramp_time_s` (a step of a 200th of it) over
/// `duration_s`.
fn march(ramp_time_s: f64, duration_s: f64) -> serde_json::Value {
    json!({
        "analysis": "pitch_step",
        "section": { "semichord_m": 0.05, "elastic_axis_a_h": -0.5 },
        "rotor_strip": { "blade_count": 2, "rotor_radius_m": 1.0, "rotor_speed_rad_s": 62.83 },
        "aero_model": "wagner_inflow",
        "pitch_step_deg": 1.0,
        "ramp_time_s": ramp_time_s,
        "duration_s": duration_s,
        "output_samples": 1000
    })
}

#[test]
fn a_pitch_step_stops_inside_its_time_march() {
    let document = longest_march();
    let cancel = AtomicBool::new(false);
    let quiet = |_: u64, _: u64| {};
    let (result, stopped_after) = std::thread::scope(|scope| {
        let asked = scope.spawn(|| {
            std::thread::sleep(Duration::from_millis(200));
            cancel.store(true, Ordering::SeqCst);
            Instant::now()
        });
        let result = document.run(&RunControl::new(&quiet, &cancel));
        let ended = Instant::now();
        let asked = asked.join().unwrap();
        (result, ended.saturating_duration_since(asked))
    });
    assert!(
        matches!(result, Err(AnalysisError::Cancelled)),
        "{:?}",
        result.err()
    );
    eprintln!("pitch step stopped {stopped_after:?} after the cancel");
    assert!(
        stopped_after < Duration::from_millis(200),
        "{stopped_after:?}"
    );
}

#[test]
fn the_same_march_runs_to_its_end_uncancelled() {
    let document = longest_march();
    let started = Instant::now();
    let output = rotorflutter::analysis::with_silent_control(|c| document.run(c)).unwrap();
    eprintln!("the longest pitch step: {:?}", started.elapsed());
    let json = serde_json::to_value(&output).unwrap();
    assert_eq!(
        json["history"]["time_s"].as_array().map(Vec::len),
        Some(1000),
        "{}",
        json.to_string().chars().take(300).collect::<String>()
    );
}

/// The step limit is known before a march runs (crate::aero::transient::PitchStepCase::
/// time_grid): the longest march is accepted, and the same 600 s with half the ramp (twice
/// the steps) is refused by the validator, naming `duration_s` and the longest duration this
/// strip allows, instead of failing once a worker has taken it up.
#[test]
fn a_march_beyond_the_step_limit_is_refused_at_validation_naming_duration_s() {
    let document = longest_march();
    document.validate().expect("the longest march is allowed");
    let errors = match AnalysisDocument::from_value(march(0.003, 600.0)) {
        Ok(document) => document
            .validate()
            .expect_err("4e7 steps are more than one march's"),
        Err(errors) => errors,
    };
    let text = format!("{errors:?}");
    assert!(text.contains("/duration_s"), "{text}");
    assert!(text.contains("4.000e7 time steps"), "{text}");
    assert!(text.contains("at most 3.000e2 s"), "{text}");
}
