//! The eigen-sweep and flutter onset through analysis documents (docs/MODEL.md §5): the typical-section
//! references, the rotor flap damping of strip theory, the output contract and the rotor
//! examples with all three of the paper's aerodynamic models.

use crate::common;

use common::{articulated_rotor_on_the_axis, example, first_onset, run_sweep};

use std::f64::consts::PI;
use std::process::Command;

use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::{CSV_HEADER, CheckStatus};
use serde_json::json;

/// Hodges & Pierce problem 5.5 (MODEL.md §6), `examples/typical-section-hp1.json` with
/// b = 1 m and ω_α = 1 rad/s: the Wagner (Jones) onset at U/(bω_α) = 2.1704 and ω/ω_α = 0.6443
/// within 0.3 %, and the static divergence of the quasi-steady (and any) model at
/// U_D/(bω_α) = √(μ r_α² / (1 + 2a_h)) = √8 (flutter frequency zero).
#[test]
fn hodges_pierce_problem_5_5_onsets_from_the_example() {
    let out = run_sweep(example("typical-section-hp1.json"));
    let wagner = first_onset(&out, "wagner");
    assert_eq!(wagner.parameter, "airspeed");
    assert!(
        (wagner.value / 2.1704 - 1.0).abs() < 0.003,
        "U_F = {}",
        wagner.value
    );
    let omega = 2.0 * PI * wagner.frequency_hz;
    assert!((omega / 0.6443 - 1.0).abs() < 0.003, "ω_F = {omega}");
    // the pitch track goes unstable; its eigenvector there is mostly plunge by energy
    assert_eq!((wagner.mode.as_str(), wagner.track_name()), ("h", "alpha"));
    assert!(wagner.percent_nominal.is_none() && wagner.rotor_speed_rpm.is_none());
    let divergence = out
        .onsets
        .iter()
        .find(|o| o.aero_model.name() == "quasi_steady" && o.frequency_hz == 0.0)
        .unwrap();
    assert!(
        (divergence.value / 8f64.sqrt() - 1.0).abs() < 1e-3,
        "U_D = {}",
        divergence.value
    );
    assert!(
        out.onsets.windows(2).all(|w| w[0].value <= w[1].value),
        "onsets in increasing order"
    );
}

/// Strip theory's flap damping of a rigid articulated blade in hover (Johnson, Helicopter
/// Theory, §5.4; Bramwell): with quasi-steady lift, a hinge on the axis and no root cut-out,
/// s² + (γ/8)Ω s + Ω² = 0, so ζ = γ/16 with Lock number γ = ρ c_lα c R⁴ / I_β. The apparent
/// mass of the strips (Eq. 4) adds ρπb²R³/3 to I_β, which the reference includes.
#[test]
fn johnson_lock_number_flap_damping_of_an_articulated_blade() {
    let (rho, c, r, m, omega): (f64, f64, f64, f64, f64) = (1.0, 0.1, 2.0, 1.0, 30.0);
    let doc = json!({
        "analysis": "flutter_sweep",
        "rotor": articulated_rotor_on_the_axis(rho, omega),
        "sweep": {"unit": "percent_nominal", "from": 50, "to": 100, "count": 2},
        "strip_count": 200,
        "aero_models": ["quasi_steady"]
    });
    let out = run_sweep(doc);
    let i_beta = m * r.powi(3) / 3.0;
    let gamma = rho * 2.0 * PI * c * r.powi(4) / i_beta;
    let added = rho * PI * (c / 2.0f64).powi(2) * r.powi(3) / 3.0 / i_beta;
    let zeta = gamma / 16.0 / (1.0 + added).sqrt();
    let per_rev = (1.0 - zeta * zeta).sqrt() / (1.0 + added).sqrt();
    for p in &out.results[0].points {
        let f1 = p.modes.iter().find(|m| m.name == "F1").unwrap();
        assert!(
            (f1.damping_ratio / zeta - 1.0).abs() < 0.005,
            "ζ = {} vs {zeta}",
            f1.damping_ratio
        );
        assert!((f1.frequency_per_rev.unwrap() / per_rev - 1.0).abs() < 0.002);
    }
}

/// The output contract: the CSV header exactly, one row per model, point and mode.
#[test]
fn csv_has_the_contract_header_and_one_row_per_model_point_and_mode() {
    let out = run_sweep(example("typical-section-hp1.json"));
    let csv = out.to_csv();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "aero_model,parameter,value,percent_nominal,mode,frequency_hz,frequency_per_rev,damping_ratio,eigenvalue_real,eigenvalue_imag,tracking_confidence"
    );
    assert_eq!(CSV_HEADER.len(), 11);
    let rows: Vec<&str> = lines.collect();
    let expected: usize = out
        .results
        .iter()
        .map(|r| r.points.iter().map(|p| p.modes.len()).sum::<usize>())
        .sum();
    assert_eq!(rows.len(), expected);
    assert!(rows.iter().all(|r| r.split(',').count() == 11));
    assert!(rows[0].starts_with("quasi_steady,airspeed,0.5,,"));
}

/// `rotorflutter run --csv` prints the same table.
#[test]
fn command_line_csv_of_a_sweep() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorflutter"))
        .args(["run", "--csv", "examples/typical-section-hp1.json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("aero_model,parameter,value,percent_nominal,mode,"));
}

/// The three rotor examples run all three of the paper's models: every model finds a flutter
/// onset with the contract's fields, Wagner++'s periodicity iteration converges everywhere,
/// and the straight articulated blade flutters above nominal speed in a flap mode. At the
/// collective index, the paper's: the other indices (the returning wake, three more sweeps of
/// Wagner++ per example) are tested in tests/physics/blade_phase.rs, tests/physics/returning_wake.rs,
/// tests/physics/fast_returning_wake.rs and tests/physics/fast_dense_sweep.rs.
#[test]
fn rotor_examples_with_wagner_wagner_plus_and_wagner_plus_plus() {
    for name in ["7ad-like.json", "erato-like.json", "hingeless.json"] {
        let mut document = example(name);
        document["blade_phases"] = json!([0]);
        let out = run_sweep(document);
        assert_eq!(out.parameter, "rotor_speed");
        for model in ["wagner", "wagner_inflow", "wagner_inflow_periodic"] {
            let onset = out
                .onsets
                .iter()
                .find(|o| o.aero_model.name() == model)
                .unwrap_or_else(|| panic!("{name}: no onset for {model}"));
            let nominal = out.nominal_rotor_speed_rad_s.unwrap();
            assert!((onset.percent_nominal.unwrap() - 100.0 * onset.value / nominal).abs() < 1e-9);
            assert!((onset.rotor_speed_rpm.unwrap() - onset.value * 30.0 / PI).abs() < 1e-9);
            assert!(onset.frequency_hz > 0.0 && !onset.coupled_with.is_empty());
            assert!(onset.bracket_width <= 1e-4 * nominal * 1.6 + 1e-12);
        }
        // Every onset carries its discretisation check, and a warning exactly when it moves
        // by more than 0.5 points of nominal (docs/MODEL.md §5, the discretisation check).
        for onset in &out.onsets {
            let check = onset
                .discretisation_check
                .as_ref()
                .unwrap_or_else(|| panic!("{name}: no check on {onset:?}: {:?}", out.warnings));
            if check.status != CheckStatus::Checked {
                // A start onset is not checked; a lost event warns with its reason.
                assert_eq!(
                    check.status == CheckStatus::Skipped,
                    onset.from_sweep_start,
                    "{name}: {check:?}"
                );
                assert_eq!(check.warning, check.status == CheckStatus::Lost);
                assert!(check.reason.is_some());
                continue;
            }
            let worst = check
                .strip_difference
                .unwrap()
                .abs()
                .max(check.mode_difference.unwrap().abs());
            // Beyond the limit the refinement raises the modes until converged; only an onset
            // it could not converge warns, and a converged one is the finest value.
            let refined = check.unrefined_value.is_some();
            assert_eq!(check.warning, worst > 0.5 && !refined, "{name}: {check:?}");
            assert_eq!(
                worst > 0.5,
                !check.refinement.is_empty(),
                "{name}: {check:?}"
            );
            if refined {
                assert_eq!(
                    Some(onset.value),
                    check.refinement.last().unwrap().value,
                    "{name}: {check:?}"
                );
            }
            if check.warning {
                assert!(
                    out.warnings
                        .iter()
                        .any(|w| w.contains(onset.aero_model.name()) && w.contains("not converged")),
                    "{name}: {:?}",
                    out.warnings
                );
            }
        }
        let plus_plus = out
            .results
            .iter()
            .find(|r| r.aero_model.name() == "wagner_inflow_periodic")
            .unwrap();
        for p in &plus_plus.points {
            for m in &p.modes {
                assert_eq!(
                    m.periodicity_converged,
                    Some(true),
                    "{name}: {} at {}",
                    m.name,
                    p.value
                );
            }
        }
        if name == "7ad-like.json" {
            for o in &out.onsets {
                assert!(o.percent_nominal.unwrap() > 100.0, "above nominal: {o:?}");
                match o.kind {
                    // the pitch-flap flutter of the CG behind the elastic axis
                    InstabilityKind::Flutter => {
                        assert!(
                            o.mode.starts_with('F') && o.coupled_with.contains('F'),
                            "{o:?}"
                        )
                    }
                    // coupled by the left eigenvector (the eigenvalue's sensitivity to each
                    // pair): the aerodynamic moment overcoming the torsional stiffness; named by
                    // content, a static flap shape (90 % F1 by strain energy, 2 % T1)
                    InstabilityKind::Divergence => assert!(
                        o.coupled_with.starts_with('T')
                            && o.mode == "F1"
                            && o.tracked_mode.is_none(),
                        "{o:?}"
                    ),
                    InstabilityKind::Aerodynamic => panic!("no aerodynamic onset expected: {o:?}"),
                }
            }
        }
    }
}

/// The Goland wing (Goland 1945; the strip-theory reference used e.g. by Patil, Hodges and
/// Cesnik 2001): a clamped uniform wing of 6.096 m span and 1.8288 m chord, EA at 33 % and CG
/// at 43 % chord, in sea-level air. Strip theory with Theodorsen's function flutters at
/// 137.2 m/s and 70.7 rad/s; the Wagner (Jones) state space agrees within 2 % and 3 %.
#[test]
fn goland_wing_flutter_speed_and_frequency() {
    let out = run_sweep(example("goland-wing.json"));
    let wagner = first_onset(&out, "wagner");
    assert_eq!(wagner.parameter, "airspeed");
    assert!(
        (wagner.value / 137.2 - 1.0).abs() < 0.02,
        "U_F = {}",
        wagner.value
    );
    let omega = 2.0 * PI * wagner.frequency_hz;
    assert!((omega / 70.7 - 1.0).abs() < 0.03, "ω_F = {omega}");
    assert_eq!(wagner.coupled_with, "F1-T1");
}

/// A sweep's ends lie in the physical range of the sweep's unit (docs/SERVICE.md "Bounds"):
/// an airspeed to 1e5 m/s, a rotor speed to 2e5 rad/s, are refused at `/sweep/to`; the same
/// numbers in per cent of nominal (dimensionless, up to 1e6) or rpm are not.
#[test]
fn sweep_ends_beyond_their_units_physical_range_are_refused_at_the_field() {
    use rotorflutter::analysis::AnalysisDocument;
    let refused = |mut doc: serde_json::Value, unit: &str, to: f64| {
        doc["sweep"]["unit"] = json!(unit);
        doc["sweep"]["to"] = json!(to);
        AnalysisDocument::from_value(doc)
            .err()
            .map(|e| e.0.iter().map(|f| f.pointer.clone()).collect::<Vec<_>>())
    };
    let section = example("typical-section-hp1.json");
    assert_eq!(
        refused(section.clone(), "m_s", 1e5),
        Some(vec!["/sweep/to".to_string()])
    );
    assert_eq!(refused(section, "m_s", 1e4), None);
    let rotor = example("hingeless-rotor-flutter.json");
    assert_eq!(
        refused(rotor.clone(), "rad_s", 2e5),
        Some(vec!["/sweep/to".to_string()])
    );
    assert_eq!(refused(rotor.clone(), "rpm", 2e5), None);
    assert_eq!(refused(rotor, "percent_nominal", 2e5), None);
}
