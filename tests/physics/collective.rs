//! Any collective (docs/MODEL.md §3.2): strips trimmed to zero or negative thrust run, with the
//! momentum balance of either sign of docs/MODEL.md §3 (crate::aero::inflow, "Any sign of
//! thrust"), their inflow roots strictly stable, and `examples/7ad-like.json` swept at
//! collective -2°, 0° and 2°.

use crate::common;

use common::{example, run_sweep};

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::DMatrix;
use rotorflutter::aero::inflow::{APPARENT_MASS, lift_feedback_gain, linearised_pole};
use rotorflutter::aero::{
    AeroModel, Circulation, LoadComponents, StripInflow, StripModel, StripSection,
};
use rotorflutter::aeroelastic::setup::{PeriodicityFrequency, PointSetup, SweepProblem};
use rotorflutter::aeroelastic::trim::{BladeProblem, Operation};
use rotorflutter::analysis::{AnalysisDocument, with_silent_control};
use rotorflutter::structure::BladeDefinition;
use serde_json::Value;

const NOMINAL_RAD_S: f64 = 100.0;

fn problem_7ad(collective_deg: f64, climb_speed_m_s: f64) -> BladeProblem {
    let doc = example("7ad-like.json");
    let rotor = &doc["rotor"];
    BladeProblem {
        blade: BladeDefinition::from_json(&rotor["blade"]).unwrap(),
        operation: Operation::Rotor {
            blade_count: rotor["blade_count"].as_u64().unwrap() as u32,
            nominal_rotor_speed_rad_s: rotor["nominal_rotor_speed_rad_s"].as_f64().unwrap(),
            collective_rad: collective_deg.to_radians(),
            density_kg_m3: rotor["density_kg_m3"].as_f64().unwrap(),
            climb_speed_m_s,
        },
        strip_count: 20,
        loads: LoadComponents::default(),
        blade_phase: 0,
        periodicity_frequency: PeriodicityFrequency::Mode,
    }
}

fn setup_7ad(collective_deg: f64, climb_speed_m_s: f64) -> PointSetup {
    problem_7ad(collective_deg, climb_speed_m_s)
        .setup_at(NOMINAL_RAD_S)
        .unwrap()
}

/// Eigenvalues of the strip's aerodynamic block (the blade held still).
fn strip_roots(model: &StripModel) -> Vec<num_complex::Complex64> {
    let ss = model.state_space();
    let n = ss.n_states;
    DMatrix::from_fn(n, n, |i, j| ss.a[(i, j)])
        .complex_eigenvalues()
        .iter()
        .copied()
        .collect()
}

fn wagner_inflow_strip(section: StripSection, inflow: StripInflow) -> StripModel {
    StripModel {
        section,
        circulation: Circulation::Wagner,
        inflow: Some(inflow),
        loads: LoadComponents::default(),
        lag: None,
    }
}

/// The 7ad-like blade (thin airfoil, linear twist +6.3° at the root cut-out to -2.6° at the
/// tip) trimmed in hover at collective -2°, 0° and 2°: every strip's trim equals the closed form
/// of the momentum balance 2λ|λ| = C_T,loc with C_T,loc = G·α_eff, α_eff = θ - λ·R/r
/// (G = ∂C_T/∂L'·½ρU²c·2π, U = Ωr), λ = sgn(θ)·(G/4)·(-R/r + √((R/r)² + 8|θ|/G)), solved
/// independently of the code's bisection. Negative thrust is carried by the strips outboard of
/// θ = 0 (twist = -collective): 11 of 20 at -2°, 6 at 0°, the tip strip at 2° (r = 2.058 m, the
/// strip the old code refused).
#[test]
fn seven_ad_like_trim_at_negative_zero_and_positive_collective_is_the_momentum_closed_form() {
    let problem = problem_7ad(0.0, 0.0);
    let rotor_radius = problem.blade.aerodynamic_span().tip_radius_m;
    for (collective_deg, negative_strips) in [(-2.0, 11), (0.0, 6), (2.0, 1)] {
        let setup = setup_7ad(collective_deg, 0.0);
        let mut negative = 0;
        for strip in &setup.strips {
            let geometry = problem.blade.section_at(strip.radius_m);
            let theta = f64::to_radians(collective_deg) + geometry.twist_rad;
            let u = NOMINAL_RAD_S * strip.radius_m;
            let dct_dl = 4.0
                / (2.0
                    * PI
                    * strip.radius_m
                    * 1.225
                    * NOMINAL_RAD_S.powi(2)
                    * rotor_radius.powi(2));
            let g = dct_dl * 0.5 * 1.225 * u * u * geometry.chord_m * 2.0 * PI;
            let s = rotor_radius / strip.radius_m;
            let lambda = theta.signum() * g / 4.0 * (-s + (s * s + 8.0 * theta.abs() / g).sqrt());
            let inflow = strip.inflow.unwrap();
            let r = strip.radius_m;
            assert!(
                (inflow.trim_inflow - lambda).abs() < 1e-12,
                "{collective_deg}°, r = {r}: λ {} against {lambda}",
                inflow.trim_inflow
            );
            let ct = 2.0 * lambda * lambda.abs();
            assert!(
                (strip.thrust_coefficient - ct).abs() < 1e-13,
                "{collective_deg}°, r = {r}: C_T {} against {ct}",
                strip.thrust_coefficient
            );
            assert!((strip.trim_angle_rad - (theta - lambda * s)).abs() < 1e-12);
            negative += usize::from(strip.thrust_coefficient < 0.0);
        }
        assert_eq!(
            negative, negative_strips,
            "{collective_deg}°: strips with negative thrust"
        );
    }
}

/// In climb (V_c = 5 m/s, λ_c = 0.0238 at nominal) the negative-thrust strips of the -2° trim
/// satisfy F(λ) = 2λ(|λ| + λ_c) = C_T,loc and α_eff = θ - (λ + λ_c)·R/r.
#[test]
fn seven_ad_like_trim_in_climb_at_negative_collective_satisfies_the_momentum_balance() {
    let problem = problem_7ad(-2.0, 5.0);
    let setup = problem.setup_at(NOMINAL_RAD_S).unwrap();
    let rotor_radius = problem.blade.aerodynamic_span().tip_radius_m;
    let climb = 5.0 / (NOMINAL_RAD_S * rotor_radius);
    for strip in &setup.strips {
        let inflow = strip.inflow.unwrap();
        assert!((inflow.climb_ratio - climb).abs() < 1e-15);
        let l = inflow.trim_inflow;
        assert!(strip.thrust_coefficient < 0.0 && l < 0.0);
        assert!((2.0 * l * (l.abs() + climb) - strip.thrust_coefficient).abs() < 1e-15);
        let theta = f64::to_radians(-2.0) + problem.blade.section_at(strip.radius_m).twist_rad;
        let alpha = theta - (l + climb) * rotor_radius / strip.radius_m;
        assert!((strip.trim_angle_rad - alpha).abs() < 1e-12);
    }
}

/// docs/MODEL.md §3: the inflow root of a strip held still is strictly stable at every trim,
/// including zero thrust in hover, where the momentum pole -(4|λ0| + 2λ_c)·Ω/0.849 is exactly 0.
/// With quasi-steady lift the root is -(Ω/0.849)·(4|λ0| + 2λ_c + σ·c_lα/4) in closed form; with
/// Wagner's lift all three roots of the block lie in the left half-plane. Checked on a strip
/// trimmed to exactly zero thrust and on every strip of 7ad-like at -2°, 0° and 2°.
#[test]
fn inflow_root_of_a_strip_stays_strictly_stable_at_zero_and_negative_thrust() {
    let mut strips: Vec<(StripSection, StripInflow)> = Vec::new();
    for collective_deg in [-2.0, 0.0, 2.0] {
        for s in setup_7ad(collective_deg, 0.0).strips {
            strips.push((s.section, s.inflow.unwrap()));
        }
    }
    // Zero thrust in hover: the 7ad-like tip strip at θ = 0 (c_lα = 2π, b = 0.07 m).
    let (tip_section, tip_inflow) = strips[strips.len() - 1];
    strips.push((
        tip_section,
        StripInflow {
            trim_inflow: 0.0,
            ..tip_inflow
        },
    ));
    let mut least_margin = f64::INFINITY;
    for (section, inflow) in strips {
        let omega = inflow.rotor_speed_rad_s;
        let momentum = linearised_pole(inflow.trim_inflow, inflow.climb_ratio, omega);
        let gain = lift_feedback_gain(
            inflow.blade_count,
            section.semichord_m,
            section.lift_slope_per_rad,
            inflow.rotor_radius_m,
        );
        let quasi_steady = StripModel {
            circulation: Circulation::QuasiSteady,
            ..wagner_inflow_strip(section, inflow)
        };
        let root = quasi_steady.state_space().a[(0, 0)];
        let closed_form = momentum - omega / APPARENT_MASS * gain;
        assert!(
            (root - closed_form).abs() < 1e-12 * closed_form.abs(),
            "λ0 = {}: root {root} against {closed_form}",
            inflow.trim_inflow
        );
        // σ·c_lα/4 = 4·0.07·2π/(2π·2.1) = 0.1333 on every strip: the root is at least
        // 0.1333·Ω/0.849 = 15.7 1/s from the axis even where the momentum pole is 0.
        assert!((gain - 4.0 * 0.07 / 2.1).abs() < 1e-12, "{gain}");
        assert!(root <= -omega / APPARENT_MASS * gain * (1.0 - 1e-12));
        let wagner = strip_roots(&wagner_inflow_strip(section, inflow));
        assert_eq!(wagner.len(), 3);
        let worst = wagner
            .iter()
            .map(|s| s.re)
            .fold(f64::NEG_INFINITY, f64::max);
        least_margin = least_margin.min(-worst / (omega / APPARENT_MASS));
        if inflow.trim_inflow == 0.0 {
            assert_eq!(momentum, 0.0, "the momentum pole alone is neutral here");
        }
    }
    // Measured: the least-damped Wagner+ strip root sits at -0.1372·Ω/0.849 (the zero-thrust
    // strip), above the bound of half the quasi-steady gain that Re C_J ≥ 1/2 guarantees.
    assert!(
        least_margin > 0.5 * 4.0 * 0.07 / 2.1,
        "least-damped strip root at -{least_margin}·Ω/0.849"
    );
}

/// `examples/7ad-like.json` runs every point of its sweep (here 9
/// points over its 40-200 % range, to keep the test short) at collective -2°, 0° and 2°, for
/// all three of the paper's models. Every point has all its tracked modes with finite
/// eigenvalues; below 180 % of nominal no aerodynamic root is unstable (above it the Wagner
/// divergence root near 185 %, coupled to the inflow, turns into a slow oscillation); and each
/// model has its F2 onset between 140 % and 152 % (the full 65-point sweeps at -2°, 0°, 2° and
/// the example's 8° put them between 143.8 % and 149.1 %).
#[test]
fn seven_ad_like_runs_every_point_at_collective_minus_2_0_and_2() {
    for collective_deg in [-2.0, 0.0, 2.0] {
        let mut doc = example("7ad-like.json");
        doc["rotor"]["collective_deg"] = collective_deg.into();
        doc["sweep"]["count"] = 9.into();
        // what runs at any collective is the trim: 20 strips and no discretisation check keep
        // the test short (the check's own tests are in flutter_verdict.rs)
        doc["strip_count"] = 20.into();
        doc["discretisation_check"] = false.into();
        // this is about the collective's trim: the other inter-blade phases drive no inflow
        doc["blade_phases"] = serde_json::json!([0]);
        let out = run_sweep(doc);
        // the three models and Loewy's, which Wagner++ brings
        assert_eq!(out.results.len(), 4);
        for model in &out.results {
            let name = model.aero_model.name();
            assert_eq!(model.points.len(), 9, "{collective_deg}° {name}");
            let modes = model.points[0].modes.len();
            for p in &model.points {
                assert_eq!(p.modes.len(), modes);
                assert!(
                    p.modes
                        .iter()
                        .all(|m| m.eigenvalue_real.is_finite() && m.eigenvalue_imag.is_finite()),
                    "{collective_deg}° {name} at {:?} %",
                    p.percent_nominal
                );
                if p.percent_nominal.unwrap() < 180.0 && model.aero_model != AeroModel::Wagner {
                    let worst = p
                        .aerodynamic_roots
                        .iter()
                        .map(|r| r.eigenvalue_real)
                        .fold(f64::NEG_INFINITY, f64::max);
                    assert!(
                        worst < 0.0,
                        "{collective_deg}° {name} at {:?} %: aerodynamic root at Re s = {worst}",
                        p.percent_nominal
                    );
                }
            }
            let f2 = out
                .onsets
                .iter()
                .find(|o| o.aero_model == model.aero_model && o.track_name() == "F2")
                .unwrap_or_else(|| panic!("{collective_deg}° {name}: no F2 onset"));
            let percent = f2.percent_nominal.unwrap();
            // Loewy's returning wake lowers it by about 8 points (docs/MODEL.md §3.6b)
            let range = if model.aero_model == AeroModel::Loewy {
                130.0..145.0
            } else {
                140.0..152.0
            };
            assert!(
                range.contains(&percent),
                "{collective_deg}° {name}: F2 onset at {percent} %"
            );
        }
    }
}

/// Paper Table 3's strip (N_b = 4, r = R = 1 m, b = 0.05 m, Ω = 62.83 rad/s) stepped by -6°
/// from zero lift instead of +6°: in hover the momentum balance of either sign makes the
/// response the exact mirror image, with the same secant and incremental lift deficiencies and
/// Miller's C at |C_T,0|, and the thrust and inflow negated.
#[test]
fn pitch_step_to_negative_thrust_is_the_mirror_image_of_paper_table3() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/seed-table3-nb4.json"),
    )
    .unwrap();
    let up: Value = serde_json::from_str(&text).unwrap();
    let mut down = up.clone();
    down["pitch_step_deg"] = (-6.0).into();
    let steady = |doc: Value| {
        let doc = AnalysisDocument::from_value(doc).unwrap_or_else(|e| panic!("{e}"));
        let out = with_silent_control(|c| doc.run(c)).unwrap();
        serde_json::to_value(&out).unwrap()["steady"].clone()
    };
    let (up, down) = (steady(up), steady(down));
    for (field, sign) in [
        ("lift_deficiency", 1.0),
        ("incremental_lift_deficiency", 1.0),
        ("miller_lift_deficiency", 1.0),
        ("thrust_coefficient_mean", -1.0),
        ("inflow_ratio", -1.0),
        ("effective_angle_of_attack_deg", -1.0),
    ] {
        let (a, b) = (up[field].as_f64().unwrap(), down[field].as_f64().unwrap());
        assert!(
            (b - sign * a).abs() < 1e-12 * a.abs(),
            "{field}: {b} against {a}"
        );
    }
    // Table 3, N_b = 4: Miller 0.391 at C_T,0 = 0.008263 (the 6° step lands at 0.008165).
    let c = down["miller_lift_deficiency"].as_f64().unwrap();
    assert!((c - 0.391).abs() < 2e-3, "{c}");
}
