//! The flutter verdict misses nothing (docs/MODEL.md §5.5): divergence under every aerodynamic model at
//! its closed form, every onset with its kind and discretisation check, no unstable point
//! before the first onset, and the discretisation check catching an unconverged strip count.

use crate::common;

use common::{example, onsets_of, run_sweep};

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::AnalysisDocument;
use rotorflutter::analysis::flutter_sweep::{CheckStatus, CheckUnit, FlutterSweepOutput};
use serde_json::{Value, json};

/// Every point that is not stable throughout lies at or above its model's first onset, and
/// every point below it is stable: a root beyond the neutral bound never goes unreported.
fn assert_no_unreported_instability(out: &FlutterSweepOutput) {
    for r in &out.results {
        let first = out
            .first_onsets
            .iter()
            .find(|o| o.aero_model == r.aero_model)
            .map(|o| o.value - o.bracket_width);
        for p in &r.points {
            if !p.all_stable {
                let first = first.unwrap_or_else(|| {
                    panic!(
                        "{}: unstable at {} with no onset",
                        r.aero_model.name(),
                        p.value
                    )
                });
                assert!(
                    p.value >= first,
                    "{}: unstable at {} before the first onset {first}",
                    r.aero_model.name(),
                    p.value
                );
                let least = p.least_damped_root.as_ref().unwrap();
                assert!(least.damping_ratio < out.onsets[0].damping_threshold + 1e-9);
            }
        }
    }
}

/// A typical section with pitch frequency 1 rad/s, semichord 1 m.
fn section(a_h: f64, x_alpha: f64, r2: f64, to: f64, models: &[&str]) -> Value {
    json!({
        "analysis": "flutter_sweep",
        "blade": {"type": "typical_section", "semichord_m": 1.0, "elastic_axis_a_h": a_h,
                  "static_unbalance_x_alpha": x_alpha, "radius_of_gyration_squared": r2,
                  "mass_ratio": 20.0, "plunge_frequency_rad_s": 0.4, "pitch_frequency_rad_s": 1.0},
        "density_kg_m3": 1.225,
        "sweep": {"unit": "m_s", "from": 0.5, "to": to, "count": 51},
        "aero_models": models
    })
}

/// Closed form of a typical section's static divergence (Hodges & Pierce §4; Bisplinghoff,
/// Ashley & Halfman): the lift at the quarter chord, a lever (1/2 + a_h)·b ahead of the
/// elastic axis, cancels the pitch stiffness at U_D/(bω_α) = √(μ r_α² / (1 + 2a_h)).
fn divergence_closed_form(a_h: f64, r2: f64) -> f64 {
    (20.0 * r2 / (1.0 + 2.0 * a_h)).sqrt()
}

fn assert_divergence_at(out: &FlutterSweepOutput, model: &str, expected: f64) -> f64 {
    let d = onsets_of(out, model)
        .into_iter()
        .find(|o| o.kind == InstabilityKind::Divergence)
        .unwrap_or_else(|| panic!("{model}: no divergence onset in {:?}", out.onsets));
    assert_eq!(d.frequency_hz, 0.0);
    assert!(
        (d.value / expected - 1.0).abs() < 1e-3,
        "{model}: U_D = {} vs {expected}",
        d.value
    );
    d.value
}

/// Hodges & Pierce problem 5.5 (`examples/typical-section-hp1.json`, elastic axis ahead of
/// mid-chord, a_h = -0.2): every model diverges at √8 = 2.8284 within 0.1 %, after its
/// flutter onset; every onset carries its kind and a discretisation check.
#[test]
fn hodges_pierce_divergence_under_every_model_elastic_axis_ahead_of_mid_chord() {
    let out = run_sweep(example("typical-section-hp1.json"));
    let expected = divergence_closed_form(-0.2, 0.24);
    assert!((expected - 8f64.sqrt()).abs() < 1e-12);
    for model in ["quasi_steady", "wagner"] {
        assert_divergence_at(&out, model, expected);
        let first = out
            .first_onsets
            .iter()
            .find(|o| o.aero_model.name() == model)
            .unwrap();
        assert_eq!(first.kind, InstabilityKind::Flutter, "{model}");
    }
    for o in &out.onsets {
        let check = o.discretisation_check.as_ref().unwrap();
        assert_eq!(check.unit, CheckUnit::MS);
        assert_eq!((check.strip_count, check.doubled_strip_count), (1, 2));
        assert_eq!(check.status, CheckStatus::Checked, "{check:?}");
        // Review finding 8: an airstream's limit is relative, 0.5 % of the onset airspeed.
        assert!(
            (check.warning_limit - 0.005 * o.value).abs() < 1e-12,
            "{check:?}"
        );
        // A uniform section: twice the strips is the same section, to the bracket tolerance.
        assert!(check.strip_difference.unwrap().abs() <= 2.0 * o.bracket_width + 1e-12);
        assert!(!check.warning);
    }
    assert_no_unreported_instability(&out);
}

/// Elastic axis behind mid-chord and the CG ahead of it (a_h = +0.3, x_α = -0.2,
/// r_α² = 0.25): every model diverges at √(5/1.6) = 1.7678, and under Wagner this comes
/// first, before the flutter onset near 2.24 that the sweep used to report as the first
/// instability. (Quasi-steady aerodynamics are already unstable in pitch at the sweep's start,
/// which is reported as an onset there.)
#[test]
fn divergence_comes_first_with_the_elastic_axis_behind_mid_chord() {
    let out = run_sweep(section(0.3, -0.2, 0.25, 3.0, &["quasi_steady", "wagner"]));
    let expected = divergence_closed_form(0.3, 0.25);
    assert_divergence_at(&out, "quasi_steady", expected);
    let u_d = assert_divergence_at(&out, "wagner", expected);
    let first = out
        .first_onsets
        .iter()
        .find(|o| o.aero_model.name() == "wagner")
        .unwrap();
    assert_eq!(first.kind, InstabilityKind::Divergence, "{first:?}");
    assert_eq!(first.value, u_d);
    let flutter = onsets_of(&out, "wagner")
        .into_iter()
        .find(|o| o.kind == InstabilityKind::Flutter)
        .unwrap();
    assert!(flutter.value > u_d + 0.3, "{}", flutter.value);
    let start = onsets_of(&out, "quasi_steady")[0];
    assert!(start.from_sweep_start && start.value == 0.5);
    assert!(out.warnings.iter().any(|w| w.contains("first sweep point")));
    // An onset from the sweep's start has no bracket to solve again; its check is skipped and
    // says so, rather than finding the mode's re-stabilisation ("not
    // found within the sweep's range of its bracket").
    let check = start.discretisation_check.as_ref().unwrap();
    assert_eq!(check.status, CheckStatus::Skipped, "{check:?}");
    assert!(check.reason.as_ref().unwrap().contains("first point"));
    assert!(check.doubled_strips_value.is_none() && !check.warning);
    for o in onsets_of(&out, "wagner") {
        let check = o.discretisation_check.as_ref().unwrap();
        assert_eq!(check.status, CheckStatus::Checked, "{o:?}");
    }
    assert!(
        !out.warnings.iter().any(|w| w.contains("lost the event")),
        "{:?}",
        out.warnings
    );
    assert_no_unreported_instability(&out);
}

/// The same divergence on a fine grid around it (0.25 points a step): 4 more modes move it by
/// almost 4 points, 16 of these steps, so the check's search widens beyond its first 8 steps
/// and the onset is checked and refined to the value the coarse grid gives, not lost.
#[test]
fn a_fine_grid_checks_and_refines_7ad_likes_divergence_as_a_coarse_grid_does() {
    let refined = |sweep: Value| {
        let mut doc = example("7ad-like.json");
        doc["aero_models"] = json!(["wagner"]);
        doc["blade_phases"] = json!([0]);
        doc["sweep"] = sweep;
        let out = run_sweep(doc);
        assert!(
            !out.warnings.iter().any(|w| w.contains("lost the event")),
            "{:?}",
            out.warnings
        );
        let divergence = onsets_of(&out, "wagner")
            .into_iter()
            .find(|o| o.kind == InstabilityKind::Divergence)
            .unwrap_or_else(|| panic!("{:?}", out.onsets));
        let check = divergence.discretisation_check.as_ref().unwrap();
        assert_eq!(check.status, CheckStatus::Checked, "{check:?}");
        assert_eq!(check.refinement.last().unwrap().mode_count, 16, "{check:?}");
        divergence.percent_nominal.unwrap()
    };
    let fine = refined(json!({"unit": "percent_nominal", "from": 176, "to": 188, "count": 49}));
    let coarse = refined(json!({"unit": "percent_nominal", "from": 130, "to": 200, "count": 29}));
    // each bisected to 1e-4 of its range
    assert!((fine - coarse).abs() < 0.02, "fine {fine}, coarse {coarse}");
}

/// 7ad-like at 4 modes and 4 strips, 40-200 % in 5 points under Wagner+: across the last grid
/// step the tracker files T1 on another root, so T1's root is "untracked" only at 200 %. The
/// onset is where that root crosses (184.5 %, as a fine sweep shows it), with Re s near zero;
/// before, the bisection of the untracked count collapsed onto 200 %, an onset with
/// Re s = +11.5 (crate::aeroelastic::sweep::refine::refine_counted).
#[test]
fn a_mode_the_tracker_files_elsewhere_at_a_grid_point_has_its_onset_where_it_crosses() {
    let mut doc = example("7ad-like.json");
    doc["aero_models"] = json!(["wagner_inflow"]);
    doc["blade_phases"] = json!([0]);
    doc["strip_count"] = json!(4);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 40, "to": 200, "count": 5});
    doc["rotor"]["blade"]["mode_count"] = json!(4);
    let out = run_sweep(doc);
    let onsets = onsets_of(&out, "wagner_inflow");
    assert!(
        onsets.iter().all(|o| o.percent_nominal.unwrap() < 199.0),
        "{onsets:?}"
    );
    let t1 = onsets
        .iter()
        .find(|o| o.coupled_with == "F1-T1")
        .unwrap_or_else(|| panic!("{onsets:?}"));
    let value = t1.percent_nominal.unwrap();
    assert!((value - 184.5).abs() < 0.5, "{value}");
    assert!(t1.eigenvalue_real.abs() < 0.5, "{}", t1.eigenvalue_real);
}

/// 7ad-like with its torsion stiffness raised 10 %, on a coarse grid with 4 modes: the grid
/// finds its divergence at 181 %, and the refinement converges it (12 and 16 modes) at 201 %,
/// beyond the sweep's 200 %. The onset takes the converged value and says that it lies beyond
/// what the sweep shows, instead of passing for a checked onset inside it.
#[test]
fn an_onset_the_refinement_converges_beyond_the_sweep_says_so() {
    let mut doc = example("7ad-like.json");
    doc["aero_models"] = json!(["wagner"]);
    doc["blade_phases"] = json!([0]);
    doc["strip_count"] = json!(4);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 40, "to": 200, "count": 5});
    doc["rotor"]["blade"]["mode_count"] = json!(4);
    for station in doc["rotor"]["blade"]["stations"].as_array_mut().unwrap() {
        let gj = station["torsion_stiffness_n_m2"].as_f64().unwrap();
        station["torsion_stiffness_n_m2"] = json!(gj * 1.1);
    }
    let out = run_sweep(doc);
    let divergence = onsets_of(&out, "wagner")
        .into_iter()
        .find(|o| o.kind == InstabilityKind::Divergence)
        .unwrap_or_else(|| panic!("{:?}", out.onsets));
    let value = divergence.percent_nominal.unwrap();
    let check = divergence.discretisation_check.as_ref().unwrap();
    assert!(value > 200.0, "{value}: {check:?}");
    assert!(check.warning, "{check:?}");
    assert!(
        out.warnings
            .iter()
            .any(|w| w.contains("beyond the sweep's range")),
        "{:?}",
        out.warnings
    );
}

/// 7ad-like swept to 200 % under Wagner: the real root that crosses zero near 184 % is a
/// divergence onset, with its check; the flutter onset comes first.
#[test]
fn seven_ad_like_reports_its_real_root_crossing_under_wagner() {
    let mut doc = example("7ad-like.json");
    doc["aero_models"] = json!(["wagner"]);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 130, "to": 200, "count": 29});
    let out = run_sweep(doc);
    let wagner = onsets_of(&out, "wagner");
    let divergence = wagner
        .iter()
        .find(|o| o.kind == InstabilityKind::Divergence)
        .unwrap_or_else(|| panic!("{:?}", out.onsets));
    // near 182 % at the example's 8 modes, and converged at 16 by the refinement
    // (docs/MODEL.md §5.5): 4 more modes move it by almost 4 points
    let percent = divergence.percent_nominal.unwrap();
    let check = divergence.discretisation_check.as_ref().unwrap();
    let unrefined = 100.0 * check.unrefined_value.unwrap() / out.nominal_rotor_speed_rad_s.unwrap();
    assert!((180.0..188.0).contains(&unrefined), "{unrefined}");
    assert!((176.0..181.0).contains(&percent), "{percent}");
    assert_eq!(check.refinement.last().unwrap().mode_count, 16, "{check:?}");
    assert_eq!(divergence.frequency_hz, 0.0);
    assert_eq!(out.first_onsets[0].kind, InstabilityKind::Flutter);
    for o in &wagner {
        let check = o.discretisation_check.as_ref().unwrap();
        assert_eq!(check.unit, CheckUnit::PercentNominal);
        assert_eq!(check.doubled_strip_count, 2 * check.strip_count);
        assert_eq!(check.more_modes_count, check.mode_count + 4);
        if o.from_sweep_start {
            assert_eq!(check.status, CheckStatus::Skipped);
            continue;
        }
        assert_eq!(check.status, CheckStatus::Checked, "{check:?}");
        let worst = check
            .strip_difference
            .unwrap()
            .abs()
            .max(check.mode_difference.unwrap().abs());
        // a check beyond the limit is refined, and warns only where that did not converge
        assert_eq!(
            check.warning,
            worst > 0.5 && check.unrefined_value.is_none()
        );
        let rotor = o.tip_pitch_deg_per_tip_flap_percent_r.unwrap();
        assert!(rotor.is_finite() && rotor > 0.0);
        let c = o.content;
        assert!((c.flap + c.lag + c.torsion - 1.0).abs() < 1e-9);
        let share: f64 = o.work_pairs.iter().map(|w| w.share).sum();
        assert!((share - 1.0).abs() < 1e-9);
        assert_eq!(
            o.coupled_with.split('-').count(),
            if o.work_pairs[0].modes[0] == o.work_pairs[0].modes[1] {
                1
            } else {
                2
            }
        );
    }
    assert_no_unreported_instability(&out);
}

/// The strip check finds what it should: erato-like with 10 strips flutters some 4 points of
/// nominal below its 20-strip onset (107.65 % against 111.99 % when measured), so its check
/// warns, and the doubled-strips value it reports is the onset an independent 20-strip sweep
/// finds, within the two bisection tolerances.
#[test]
fn erato_like_strip_check_warns_at_ten_strips_and_matches_a_twenty_strip_sweep() {
    let doc = |strips: usize, check: bool| {
        let mut doc = example("erato-like.json");
        doc["aero_models"] = json!(["wagner"]);
        doc["sweep"] = json!({"unit": "percent_nominal", "from": 100, "to": 120, "count": 9});
        doc["strip_count"] = json!(strips);
        doc["discretisation_check"] = json!(check);
        run_sweep(doc)
    };
    let coarse = doc(10, true);
    let fine = doc(20, false);
    let onset = coarse.first_onsets[0].clone();
    let reference = &fine.first_onsets[0];
    assert_eq!(onset.kind, InstabilityKind::Flutter);
    assert!(reference.discretisation_check.is_none());
    let check = onset.discretisation_check.unwrap();
    assert_eq!((check.strip_count, check.doubled_strip_count), (10, 20));
    assert!(
        (check.doubled_strips_value.unwrap() - reference.value).abs()
            <= onset.bracket_width + reference.bracket_width + 1e-9,
        "{} vs {}",
        check.doubled_strips_value.unwrap(),
        reference.value
    );
    let nominal = coarse.nominal_rotor_speed_rad_s.unwrap();
    let points = 100.0 * (reference.value - onset.value) / nominal;
    assert!((check.strip_difference.unwrap() - points).abs() < 0.01);
    assert!(check.strip_difference.unwrap() > 3.0, "{check:?}");
    assert!(check.warning);
    assert!(coarse.warnings.iter().any(|w| w.contains("not converged")));
}

/// Cancellation takes effect inside a point (crate::control): the first point of a 100-strip
/// Wagner++ sweep of 7ad-like costs some fifty eigen-solves of a 316-state system (seconds),
/// and a cancel requested 0.2 s into it ends the run well within a second, because every
/// eigen-solve of the identification, the periodicity iteration, the refinement and the
/// discretisation check is preceded by a checkpoint.
#[test]
fn cancellation_ends_a_run_within_a_second_inside_one_point() {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::time::{Duration, Instant};

    use rotorflutter::analysis::RunControl;
    use rotorflutter::error::AnalysisError;

    let mut doc = example("7ad-like.json");
    doc["aero_models"] = json!(["wagner_inflow_periodic"]);
    doc["strip_count"] = json!(100);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 90, "to": 110, "count": 2});
    let doc = AnalysisDocument::from_value(doc).unwrap();
    let cancel = AtomicBool::new(false);
    let quiet = |_: u64, _: u64| {};
    let control = RunControl::new(&quiet, &cancel);
    let (result, late) = std::thread::scope(|scope| {
        let cancelled_at = scope.spawn(|| {
            std::thread::sleep(Duration::from_millis(200));
            cancel.store(true, Ordering::Relaxed);
            Instant::now()
        });
        let result = doc.run(&control);
        let returned = Instant::now();
        let cancelled_at = cancelled_at.join().unwrap();
        (result, returned.saturating_duration_since(cancelled_at))
    });
    assert!(
        matches!(result, Err(AnalysisError::Cancelled)),
        "{result:?}"
    );
    assert!(
        late < Duration::from_secs(1),
        "returned {late:?} after the cancel"
    );
}
