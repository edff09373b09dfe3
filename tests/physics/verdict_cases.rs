//! The flutter verdict on the cases where it once went wrong (docs/MODEL.md §5), each checked on
//! the document that showed it.

use crate::common;

use common::{articulated_rotor_on_the_axis, example, onsets_of, run_sweep};

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::{CheckStatus, FlutterSweepOutput, OnsetRecord};
use serde_json::json;

/// 7ad-like at zero collective (20 strips) goes unstable near 192.6 % of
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
    let out = run_sweep(doc);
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

/// the articulated blade with both hinges on the axis (the Johnson Lock-number
/// case) has a rigid lag mode at a round-off split double zero root (Re s ≈ 1e-8..1e-11,
/// within σ_0 = 1e-6·max(ω, Ω)); nothing else is unstable. Every point is stable throughout,
/// its least-damped root has ζ ≥ 0, and no onset is reported, under every model (before the
/// fix 3 of 6 Wagner points and 5 of 6 Wagner+ points read all_stable = false, with L1 the
/// least-damped root at ζ = -1).
#[test]
fn articulated_blade_with_hinges_on_the_axis_is_stable_at_every_point() {
    let doc = json!({
        "analysis": "flutter_sweep",
        "rotor": articulated_rotor_on_the_axis(1.0, 30.0),
        "sweep": {"unit": "percent_nominal", "from": 50, "to": 100, "count": 6},
        "strip_count": 40,
        "discretisation_check": false,
        "aero_models": ["quasi_steady", "wagner", "wagner_inflow", "wagner_inflow_periodic"]
    });
    let out = run_sweep(doc);
    assert!(out.onsets.is_empty(), "{:?}", out.onsets);
    for model in &out.results {
        for p in &model.points {
            let least = p.least_damped_root.as_ref().unwrap();
            assert!(
                p.all_stable,
                "{} at {}: least-damped {least:?}",
                model.aero_model.name(),
                p.value
            );
            assert!(least.damping_ratio >= 0.0, "{least:?}");
        }
    }
}

/// a negative damping threshold does not hide a growing root. HP-1 under Wagner
/// with a threshold of -0.02 still reports the flutter onset where Re s crosses zero (2.1704,
/// Hodges & Pierce problem 5.5) as an onset of damping ratio 0, before the threshold's own
/// crossing (2.208 measured); every point from 2.1704 on is not stable throughout.
#[test]
fn negative_damping_threshold_still_reports_the_growing_root() {
    let mut doc = example("typical-section-hp1.json");
    doc["aero_models"] = json!(["wagner"]);
    doc["damping_threshold"] = json!(-0.02);
    doc["discretisation_check"] = json!(false);
    let out = run_sweep(doc);
    let first = &out.first_onsets[0];
    assert_eq!(first.kind, InstabilityKind::Flutter);
    assert_eq!(first.damping_threshold, 0.0, "{:?}", out.onsets);
    assert!((first.value / 2.1704 - 1.0).abs() < 3e-3, "{}", first.value);
    let at_threshold = out
        .onsets
        .iter()
        .find(|o| o.damping_threshold == -0.02)
        .unwrap_or_else(|| panic!("{:?}", out.onsets));
    assert!(
        at_threshold.value > first.value + 0.02,
        "{}",
        at_threshold.value
    );
    for p in &out.results[0].points {
        if p.value > first.value + first.bracket_width && p.value < 2.8 {
            assert!(!p.all_stable, "stable at {}", p.value);
        }
    }
}

/// the check follows the onset's own root, not a count of untracked roots.
/// 7ad-like at zero collective, Wagner+, 20 strips: the flutter onset near 192.6 % on an
/// untracked root was "not found with twice the strips" (no check, no warning), though an
/// independent 40-strip sweep finds it 0.49 points lower (192.144 %). Now its doubled-strips
/// value is the independent sweep's within the two bisection tolerances.
#[test]
fn seven_ad_like_untracked_onset_is_found_again_with_twice_the_strips() {
    let run = |strips: usize, check: bool| {
        let mut doc = example("7ad-like.json");
        doc["rotor"]["collective_deg"] = json!(0.0);
        doc["strip_count"] = json!(strips);
        doc["discretisation_check"] = json!(check);
        doc["aero_models"] = json!(["wagner_inflow"]);
        doc["sweep"] = json!({"unit": "percent_nominal", "from": 185, "to": 200, "count": 6});
        run_sweep(doc)
    };
    // the onset at the sweep's own discretisation (the refinement moves it with 4 and 8
    // more modes; docs/MODEL.md §5.5)
    let near = |out: &FlutterSweepOutput| -> OnsetRecord {
        let nominal = out.nominal_rotor_speed_rad_s.unwrap();
        out.onsets
            .iter()
            .find(|o| {
                let own = o
                    .discretisation_check
                    .as_ref()
                    .and_then(|c| c.unrefined_value)
                    .unwrap_or(o.value);
                (190.0..195.0).contains(&(100.0 * own / nominal))
            })
            .unwrap_or_else(|| panic!("{:?}", out.onsets))
            .clone()
    };
    let out = run(20, true);
    let onset = near(&out);
    let reference = near(&run(40, false));
    let check = onset
        .discretisation_check
        .as_ref()
        .unwrap_or_else(|| panic!("{:?}", out.warnings));
    assert_eq!(
        check.status,
        CheckStatus::Checked,
        "{check:?} {:?}",
        out.warnings
    );
    let doubled = check.doubled_strips_value.unwrap();
    let nominal = out.nominal_rotor_speed_rad_s.unwrap();
    let own = |o: &OnsetRecord| {
        o.discretisation_check
            .as_ref()
            .and_then(|c| c.unrefined_value)
            .unwrap_or(o.value)
    };
    assert!(
        (doubled - own(&reference)).abs() <= onset.bracket_width + reference.bracket_width,
        "twice the strips {} %, independent 40-strip sweep {} %",
        100.0 * doubled / nominal,
        reference.percent_nominal.unwrap()
    );
    assert!(check.strip_difference.unwrap() < -0.3, "{check:?}");
}

/// hingeless-rotor-flutter swept 40 to 200 rpm where 40 to 200 % was meant (nominal 382 rpm):
/// no onset, and before, no warning either, a clean "no flutter". The sweep now says that it
/// ends below nominal; the shipped sweep through nominal does not.
#[test]
fn a_rotor_sweep_that_ends_below_nominal_speed_says_so() {
    let mut doc = example("hingeless-rotor-flutter.json");
    doc["strip_count"] = json!(8);
    doc["blade_phases"] = json!([0]);
    doc["aero_models"] = json!(["wagner"]);
    doc["discretisation_check"] = json!(false);
    doc["sweep"] = json!({ "unit": "rpm", "from": 40, "to": 200, "count": 5 });
    let below = run_sweep(doc.clone());
    assert!(below.onsets.is_empty());
    let said: Vec<&String> = below
        .warnings
        .iter()
        .filter(|w| w.contains("below the nominal") || w.contains("of the nominal rotor speed"))
        .collect();
    assert_eq!(said.len(), 1, "{:?}", below.warnings);
    assert!(said[0].contains("52.36 % of the nominal"), "{}", said[0]);
    doc["sweep"] = json!({ "unit": "percent_nominal", "from": 40, "to": 200, "count": 5 });
    let through = run_sweep(doc);
    assert!(
        !through
            .warnings
            .iter()
            .any(|w| w.contains("of the nominal rotor speed")),
        "{:?}",
        through.warnings
    );
}
