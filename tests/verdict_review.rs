//! The review findings of issue 9's verdict, each checked on the case the reviewer measured it
//! on (/work/prompts/review-findings.md, findings 1-8).

use std::path::Path;

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::{FlutterSweepOutput, OnsetRecord};
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::{Value, json};

fn run_value(value: Value) -> FlutterSweepOutput {
    let doc = AnalysisDocument::from_value(value).unwrap_or_else(|e| panic!("{e}"));
    match with_silent_control(|c| doc.run(c)).unwrap() {
        AnalysisOutput::FlutterSweep(o) => *o,
        _ => panic!("not a flutter sweep"),
    }
}

fn example(name: &str) -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn onsets_of<'a>(out: &'a FlutterSweepOutput, model: &str) -> Vec<&'a OnsetRecord> {
    out.onsets
        .iter()
        .filter(|o| o.aero_model.name() == model)
        .collect()
}

/// Findings 1 and 2: 7ad-like at zero collective (20 strips) goes unstable near 192.6 % of
/// nominal on a root the tracker leaves untracked, oscillating at about 0.35/rev with half its
/// participation in the structure. It is the blade (flutter, named from the work table), not
/// the inflow; and Wagner++ judges it at its own periodicity factor P = cos(2π·ω/(N_bΩ)) ≈ 0.86,
/// not at P = 1, so its onset and frequency differ from Wagner+'s (before the fix they were
/// identical to the last digit).
#[test]
fn seven_ad_like_untracked_structural_root_is_flutter_at_its_own_periodicity() {
    let mut doc = example("7ad-like.json");
    doc["rotor"]["collective_deg"] = json!(0.0);
    doc["strip_count"] = json!(20);
    doc["discretisation_check"] = json!(false);
    doc["aero_models"] = json!(["wagner_inflow", "wagner_inflow_periodic"]);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 185, "to": 200, "count": 6});
    let out = run_value(doc);
    let near = |model: &str| -> OnsetRecord {
        onsets_of(&out, model)
            .into_iter()
            .find(|o| (190.0..195.0).contains(&o.percent_nominal.unwrap()))
            .unwrap_or_else(|| panic!("{model}: {:?}", out.onsets))
            .clone()
    };
    let plus = near("wagner_inflow");
    let periodic = near("wagner_inflow_periodic");
    for o in [&plus, &periodic] {
        assert_eq!(o.kind, InstabilityKind::Flutter, "{o:?}");
        assert!(o.structural_participation > 0.4, "{o:?}");
        assert!(!o.coupled_with.is_empty());
    }
    let w_plus = plus.frequency_per_rev.unwrap();
    let w_periodic = periodic.frequency_per_rev.unwrap();
    assert!((0.3..0.4).contains(&w_plus), "{w_plus}");
    // Its own P lowers the frequency by some 7 % (0.3615 against 0.3363/rev measured).
    assert!(
        (w_periodic - w_plus).abs() > 0.01,
        "Wagner++ at {w_periodic}/rev, Wagner+ at {w_plus}/rev"
    );
    assert!(
        (periodic.value - plus.value).abs() > 2.0 * plus.bracket_width,
        "Wagner++ onset {} equals Wagner+'s {}",
        periodic.value,
        plus.value
    );
}
