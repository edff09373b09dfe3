//! Inter-blade phase and both readings of periodicity (docs/MODEL.md §3.6 and §3.6a;
//! crate::aeroelastic::blade_phase). Cheap by construction: the system-level identities use
//! one point of `examples/7ad-like.json` with 8 strips; the sweeps use 8 strips and 4 points.

use std::f64::consts::PI;
use std::path::Path;

use rotorflutter::aero::{AeroModel, LoadComponents};
use rotorflutter::aeroelastic::eigen::eigen_upper_half;
use rotorflutter::aeroelastic::setup::{PeriodicityFrequency, PointSetup, SweepProblem};
use rotorflutter::aeroelastic::system::assemble;
use rotorflutter::aeroelastic::trim::{BladeProblem, Operation};
use rotorflutter::analysis::flutter_sweep::{CSV_HEADER, FlutterSweep, FlutterSweepOutput};
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use rotorflutter::structure::BladeDefinition;
use serde_json::{Value, json};

const NOMINAL_RAD_S: f64 = 100.0;

fn example_7ad() -> Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/7ad-like.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn problem_7ad(blade_count: u32, blade_phase: u32) -> BladeProblem {
    let doc = example_7ad();
    let rotor = &doc["rotor"];
    BladeProblem {
        blade: BladeDefinition::from_json(&rotor["blade"]).unwrap(),
        operation: Operation::Rotor {
            blade_count,
            nominal_rotor_speed_rad_s: NOMINAL_RAD_S,
            collective_rad: rotor["collective_deg"].as_f64().unwrap().to_radians(),
            density_kg_m3: rotor["density_kg_m3"].as_f64().unwrap(),
            climb_speed_m_s: 0.0,
        },
        strip_count: 8,
        loads: LoadComponents::default(),
        blade_phase,
        periodicity_frequency: PeriodicityFrequency::Mode,
    }
}

/// The structural eigenvalues of `setup` under `model` at periodicity factor `p`: the
/// mode-count roots of the upper half-plane with the largest structural participation, sorted
/// by frequency.
fn structural_roots(setup: &PointSetup, model: AeroModel, p: f64) -> Vec<num_complex::Complex64> {
    let system = assemble(&setup.structure, &setup.strips_for(model, p), 1.0).unwrap();
    let n = system.mode_count;
    let mut pairs = eigen_upper_half(system.a.as_ref(), 2 * n).unwrap();
    pairs.sort_by(|a, b| b.leading_participation.total_cmp(&a.leading_participation));
    let mut roots: Vec<_> = pairs.into_iter().take(n).map(|e| e.value).collect();
    roots.sort_by(|a, b| a.im.total_cmp(&b.im));
    roots
}

fn max_difference(a: &[num_complex::Complex64], b: &[num_complex::Complex64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / x.norm())
        .fold(0.0, f64::max)
}

/// Item 1: "one blade has only n = 0" (and an index ≥ N_b is refused); four blades analyse
/// 0 … 3 by default.
#[test]
fn one_blade_has_only_the_collective_index() {
    let mut doc = example_7ad();
    doc["rotor"]["blade_count"] = json!(1);
    let mut bare = doc.clone();
    bare.as_object_mut().unwrap().remove("analysis");
    let AnalysisDocument::FlutterSweep(sweep) = AnalysisDocument::from_value(doc.clone()).unwrap()
    else {
        panic!("a sweep");
    };
    assert_eq!(sweep.blade_phases(), vec![0]);
    doc["blade_phases"] = json!([1]);
    let errors = AnalysisDocument::from_value(doc).unwrap_err();
    assert!(format!("{errors:?}").contains("blade_phases"), "{errors:?}");
    let one: FlutterSweep = serde_json::from_value(bare.clone()).unwrap();
    assert_eq!(one.solved_models_per_phase().len(), 1);
    bare["rotor"]["blade_count"] = json!(4);
    let four: FlutterSweep = serde_json::from_value(bare).unwrap();
    assert_eq!(four.blade_phases(), vec![0, 1, 2, 3]);
}

/// Item 1: on two blades the index n = 1 has P_1 = cos(π(ν − 1)) (= −P_0), at any frequency,
/// as the sweep reads it.
#[test]
fn two_blades_have_p1_equal_cos_pi_nu_minus_one() {
    let setup = problem_7ad(2, 1).setup_at(NOMINAL_RAD_S).unwrap();
    let rotor = setup.rotor.unwrap();
    assert_eq!(rotor.blade_phase, 1);
    for nu in [0.0, 0.37, 1.0, 1.77, 2.5, 3.0, 4.2] {
        let p = rotor.periodicity_factor(nu * NOMINAL_RAD_S);
        assert!((p - (PI * (nu - 1.0)).cos()).abs() < 1e-12, "ν = {nu}: {p}");
        let collective =
            rotorflutter::aero::inflow::periodicity_factor(nu * NOMINAL_RAD_S, 2, NOMINAL_RAD_S);
        assert!((p + collective).abs() < 1e-12);
    }
}

/// Item 1: with every index but 0 the inflow state has no effect on the structural roots:
/// Wagner+ and Wagner++ (at any P) are Wagner's system. At n = 0 the same inflow moves them
/// (the test can fail).
#[test]
fn off_the_collective_the_inflow_state_does_not_move_the_structural_roots() {
    let collective = problem_7ad(4, 0).setup_at(1.5 * NOMINAL_RAD_S).unwrap();
    let wagner = structural_roots(&collective, AeroModel::Wagner, 1.0);
    let with_inflow = structural_roots(&collective, AeroModel::WagnerInflow, 1.0);
    assert!(max_difference(&wagner, &with_inflow) > 1e-3);
    for n in 1..4 {
        let setup = problem_7ad(4, n).setup_at(1.5 * NOMINAL_RAD_S).unwrap();
        let wagner_n = structural_roots(&setup, AeroModel::Wagner, 1.0);
        assert_eq!(wagner_n, wagner, "the Wagner system does not depend on n");
        for (model, p) in [
            (AeroModel::WagnerInflow, 1.0),
            (AeroModel::WagnerInflowPeriodic, -0.94),
            (AeroModel::WagnerInflowPeriodic, 0.35),
        ] {
            assert_eq!(
                structural_roots(&setup, model, p),
                wagner,
                "n = {n}, {model:?}"
            );
        }
    }
}

/// Item 4, the identities where the frequency is imposed at 3.00/rev: with N_b = 4,
/// P_0(3/rev) = cos(3π/2) = 0, so Wagner++'s system is Wagner's (the inflow state is driven
/// but feeds nothing back); with N_b = 3, P_0(3/rev) = cos(2π) = 1, so it is Wagner+'s.
#[test]
fn at_three_per_rev_wagner_plus_plus_is_wagner_on_four_blades_and_wagner_plus_on_three() {
    let four = problem_7ad(4, 0).setup_at(NOMINAL_RAD_S).unwrap();
    let p4 = four.rotor.unwrap().periodicity_factor(3.0 * NOMINAL_RAD_S);
    assert!(p4.abs() < 1e-15, "{p4}");
    let wagner = structural_roots(&four, AeroModel::Wagner, 1.0);
    let plus_plus = structural_roots(&four, AeroModel::WagnerInflowPeriodic, p4);
    let plus = structural_roots(&four, AeroModel::WagnerInflow, 1.0);
    // Equal to the eigen-solver's round-off (1e-11 measured: the systems differ in size).
    assert!(max_difference(&wagner, &plus_plus) < 1e-9);
    assert!(max_difference(&plus, &plus_plus) > 1e-3);

    let three = problem_7ad(3, 0).setup_at(NOMINAL_RAD_S).unwrap();
    let p3 = three.rotor.unwrap().periodicity_factor(3.0 * NOMINAL_RAD_S);
    assert!((p3 - 1.0).abs() < 1e-15, "{p3}");
    let plus = structural_roots(&three, AeroModel::WagnerInflow, 1.0);
    let plus_plus = structural_roots(&three, AeroModel::WagnerInflowPeriodic, p3);
    let wagner = structural_roots(&three, AeroModel::Wagner, 1.0);
    assert!(max_difference(&plus, &plus_plus) < 1e-12);
    assert!(max_difference(&wagner, &plus_plus) > 1e-3);
}

fn run(value: Value) -> FlutterSweepOutput {
    let doc = AnalysisDocument::from_value(value).unwrap();
    match with_silent_control(|c| doc.run(c)).unwrap() {
        AnalysisOutput::FlutterSweep(out) => *out,
        _ => panic!("not a sweep"),
    }
}

/// A cheap 7ad-like sweep bracketing its flutter (8 strips, 4 points, no discretisation check).
fn cheap_7ad() -> Value {
    let mut doc = example_7ad();
    doc["strip_count"] = json!(8);
    doc["discretisation_check"] = json!(false);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 130, "to": 160, "count": 4});
    doc
}

/// Item 3 and item 4's last identity: under `periodicity.frequency = trim` every mode's
/// P_0 = cos(0) = 1, so Wagner++ at n = 0 finds Wagner+'s onsets; under `mode` it does not.
#[test]
fn trim_reading_makes_wagner_plus_plus_equal_wagner_plus_at_the_collective() {
    let mut doc = cheap_7ad();
    doc["aero_models"] = json!(["wagner_inflow", "wagner_inflow_periodic"]);
    doc["blade_phases"] = json!([0]);
    doc["periodicity"] = json!({"frequency": "trim"});
    let out = run(doc.clone());
    let first = |out: &FlutterSweepOutput, model: AeroModel| {
        out.first_onsets
            .iter()
            .find(|o| o.aero_model == model)
            .unwrap_or_else(|| panic!("no onset for {model:?}: {:?}", out.onsets))
            .value
    };
    let plus = first(&out, AeroModel::WagnerInflow);
    let plus_plus = first(&out, AeroModel::WagnerInflowPeriodic);
    assert!(
        (plus_plus / plus - 1.0).abs() < 1e-9,
        "{plus} vs {plus_plus}"
    );
    for p in &out.results[1].points {
        for m in &p.modes {
            assert_eq!(m.periodicity_factor, Some(1.0), "{}", m.name);
        }
    }
    doc["periodicity"] = json!({"frequency": "mode"});
    let by_mode = first(&run(doc), AeroModel::WagnerInflowPeriodic);
    assert!(
        (by_mode / plus - 1.0).abs() > 1e-3,
        "{by_mode} vs {plus}: the mode reading differs"
    );
}

/// Item 1 at sweep level: every index reports its onsets, each onset and point carries its
/// `blade_phase` in the JSON, off the collective the three Wagner models give one answer,
/// the first onset of each model is the lowest over all indices, and the CSV keeps its
/// header with `blade_phase` appended.
#[test]
fn a_four_bladed_sweep_reports_every_index_and_its_lowest_onset() {
    let out = run(cheap_7ad());
    let json = serde_json::to_value(&out).unwrap();
    let phases: Vec<u64> = json["blade_phases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["index"].as_u64().unwrap())
        .collect();
    assert_eq!(phases, [0, 1, 2, 3]);
    assert_eq!(json["blade_phases"][2]["name"], "differential");
    for onset in json["onsets"].as_array().unwrap() {
        assert!(onset["blade_phase"]["name"].is_string(), "{onset}");
    }
    for result in json["results"].as_array().unwrap() {
        for p in result["points"].as_array().unwrap() {
            assert_eq!(p["blade_phase"], result["blade_phase"]);
        }
    }
    // A repeat of another result's system writes its points once, in that source (under the
    // default "onsets"); the library keeps them under both names, equal point for point.
    let mut repeats = 0;
    for (r, written) in out.results.iter().zip(json["results"].as_array().unwrap()) {
        let Some(source) = r.same_system_as else {
            assert_eq!(written["points"].as_array().unwrap().len(), r.points.len());
            continue;
        };
        repeats += 1;
        assert_eq!(written["points"], json!([]), "{:?}", r.aero_model);
        let of = out
            .results
            .iter()
            .find(|s| {
                s.aero_model == source.aero_model
                    && s.blade_phase.as_ref().map(|p| p.index) == source.blade_phase
            })
            .unwrap();
        assert_eq!(of.same_system_as, None);
        for (p, q) in r.points.iter().zip(of.points.iter()) {
            assert_eq!(p.all_stable, q.all_stable);
            for (m, n) in p.modes.iter().zip(&q.modes) {
                assert_eq!((&m.name, m.eigenvalue_real), (&n.name, n.eigenvalue_real));
            }
        }
    }
    // Wagner at n = 1..3, and Wagner+ and Wagner++ there (Wagner's system)
    assert_eq!(repeats, 9);
    // the paper's three models and Loewy's, which Wagner++ brings, at each of the 4 indices
    assert_eq!(out.results.len(), 4 * 4);
    for model in [
        AeroModel::Wagner,
        AeroModel::WagnerInflow,
        AeroModel::WagnerInflowPeriodic,
        AeroModel::Loewy,
    ] {
        let of = |n: u32| {
            out.onsets
                .iter()
                .filter(|o| o.aero_model == model && o.blade_phase.as_ref().unwrap().index == n)
                .map(|o| o.value)
                .collect::<Vec<f64>>()
        };
        for n in 0..4 {
            assert!(!of(n).is_empty(), "{model:?} has an onset at n = {n}");
        }
        let lowest = out
            .onsets
            .iter()
            .filter(|o| o.aero_model == model)
            .map(|o| o.value)
            .fold(f64::INFINITY, f64::min);
        let first = out
            .first_onsets
            .iter()
            .find(|o| o.aero_model == model)
            .unwrap();
        assert_eq!(first.value, lowest);
        // Off the collective Wagner+ and Wagner++ are Wagner's system; Loewy's model carries
        // the returning wake (docs/MODEL.md §3.6b), so it differs from Wagner's at every n ≠ 0.
        let wagner_at = |n: u32| {
            out.onsets
                .iter()
                .filter(|o| {
                    o.aero_model == AeroModel::Wagner && o.blade_phase.as_ref().unwrap().index == n
                })
                .map(|o| o.value)
                .collect::<Vec<f64>>()
        };
        for n in 1..4 {
            if model == AeroModel::Loewy {
                assert!(
                    (of(n)[0] / wagner_at(n)[0] - 1.0).abs() > 1e-3,
                    "{model:?} at n = {n}: {:?} vs {:?}",
                    of(n),
                    wagner_at(n)
                );
            } else {
                assert_eq!(of(n), wagner_at(n), "{model:?} at n = {n}");
            }
        }
    }
    // Wagner++ at the collective differs from its value off it (P_0 acts through the inflow).
    let plus_plus_0 = out
        .onsets
        .iter()
        .find(|o| {
            o.aero_model == AeroModel::WagnerInflowPeriodic
                && o.blade_phase.as_ref().unwrap().index == 0
        })
        .unwrap()
        .value;
    let plus_plus_1 = out
        .onsets
        .iter()
        .find(|o| {
            o.aero_model == AeroModel::WagnerInflowPeriodic
                && o.blade_phase.as_ref().unwrap().index == 1
        })
        .unwrap()
        .value;
    assert!((plus_plus_0 / plus_plus_1 - 1.0).abs() > 1e-3);
    // Off the collective Loewy's model reports cos 2πm_n = cos(2π(ν − n)/4) beside each mode,
    // at the frequency of its last wake iteration (converged to the relative tolerance 1e-6).
    let r = out
        .results
        .iter()
        .find(|r| r.aero_model == AeroModel::Loewy && r.blade_phase.as_ref().unwrap().index == 1)
        .unwrap();
    for p in &r.points {
        for m in &p.modes {
            let nu = m.frequency_per_rev.unwrap();
            let expected = (2.0 * PI * (nu - 1.0) / 4.0).cos();
            assert!((m.periodicity_factor.unwrap() - expected).abs() < 1e-5);
            assert!(m.periodicity_iterations.unwrap() >= 1, "iterated");
        }
    }
    // Ties (item 3): Wagner's system is the same at every index, so its first onset names the
    // other three as tied, and the picture names all four; Loewy's indices differ.
    let first_of = |model: AeroModel| {
        out.first_onsets
            .iter()
            .find(|o| o.aero_model == model)
            .unwrap()
    };
    let tied: Vec<u32> = first_of(AeroModel::Wagner)
        .tied_blade_phases
        .iter()
        .map(|p| p.index)
        .collect();
    assert_eq!(
        first_of(AeroModel::Wagner)
            .blade_phase
            .as_ref()
            .unwrap()
            .index,
        0
    );
    assert_eq!(tied, [1, 2, 3]);
    assert!(first_of(AeroModel::Loewy).tied_blade_phases.is_empty());
    let svg = rotorflutter::plot::render_svg(&AnalysisOutput::FlutterSweep(Box::new(out.clone())));
    assert!(
        svg.contains("(n = 0 collective, 1 cyclic, 2 differential, 3 cyclic)"),
        "the summary names every tied index"
    );
    // The caption wraps before what the index is tied with.
    assert!(svg.contains("n = 0 collective,</text>"));
    assert!(svg.contains(">tied with n = 1 cyclic, 2 differential, 3 cyclic</text>"));
    let csv = out.to_csv();
    let header = csv.lines().next().unwrap();
    assert_eq!(header, format!("{},blade_phase", CSV_HEADER.join(",")));
    assert!(csv.lines().skip(1).any(|l| l.ends_with(",3")));
}

/// Item 4 by whole sweeps: erato-like (8 strips, n = 0, 4 points from 80 to 120 %) with every
/// station's flap stiffness scaled so that the flutter frequency is exactly 3.00/rev (the
/// scales were found by secant on the onset's frequency: 1.6181885 for Wagner on four blades,
/// 1.589237 for Wagner+ on three). On four blades P_0(3/rev) = cos(3π/2) = 0, so Wagner++'s
/// onset is Wagner's; on three P_0(3/rev) = cos(2π) = 1, so it is Wagner+'s; under
/// `periodicity.frequency = trim` P_0 = 1 at any frequency, so Wagner++ is Wagner+ as well.
/// The other model is 0.8-1.1 % away in each case (measured 97.97 against 96.89 % on four
/// blades, 97.14 against 97.94 % on three), so the identities are not trivial; the measured
/// identities hold to 2e-7 (the onset refinement's bracket), within the 1e-5 asserted.
#[test]
fn whole_sweeps_fluttering_at_three_per_rev_give_the_identities_of_p0() {
    let erato = |blade_count: u32, flap_scale: f64, periodicity: &str| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/erato-like.json");
        let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        doc["rotor"]["blade_count"] = json!(blade_count);
        for st in doc["rotor"]["blade"]["stations"].as_array_mut().unwrap() {
            let ei = st["flap_stiffness_n_m2"].as_f64().unwrap();
            st["flap_stiffness_n_m2"] = json!(ei * flap_scale);
        }
        doc["strip_count"] = json!(8);
        doc["discretisation_check"] = json!(false);
        doc["blade_phases"] = json!([0]);
        doc["sweep"] = json!({"unit": "percent_nominal", "from": 80, "to": 120, "count": 4});
        doc["periodicity"] = json!({"frequency": periodicity});
        run(doc)
    };
    let onset = |out: &FlutterSweepOutput, model: AeroModel| {
        let o = out
            .first_onsets
            .iter()
            .find(|o| o.aero_model == model)
            .unwrap_or_else(|| panic!("no onset for {model:?}: {:?}", out.onsets));
        (o.percent_nominal.unwrap(), o.frequency_per_rev.unwrap())
    };
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-5;

    let four = erato(4, 1.6181885, "mode");
    let (wagner, nu) = onset(&four, AeroModel::Wagner);
    assert!(
        (nu - 3.0).abs() < 1e-6,
        "retune: Wagner flutters at {nu}/rev"
    );
    let (plus_plus, nu_pp) = onset(&four, AeroModel::WagnerInflowPeriodic);
    let (plus, _) = onset(&four, AeroModel::WagnerInflow);
    assert!((nu_pp - 3.0).abs() < 1e-6, "{nu_pp}");
    assert!(close(plus_plus, wagner), "{plus_plus} vs Wagner {wagner}");
    assert!((plus / wagner - 1.0).abs() > 5e-3, "{plus} vs {wagner}");

    let three = erato(3, 1.589237, "mode");
    let (plus, nu) = onset(&three, AeroModel::WagnerInflow);
    assert!(
        (nu - 3.0).abs() < 1e-6,
        "retune: Wagner+ flutters at {nu}/rev"
    );
    let (plus_plus, _) = onset(&three, AeroModel::WagnerInflowPeriodic);
    let (wagner, _) = onset(&three, AeroModel::Wagner);
    assert!(close(plus_plus, plus), "{plus_plus} vs Wagner+ {plus}");
    assert!((wagner / plus - 1.0).abs() > 5e-3, "{wagner} vs {plus}");

    let trim = erato(3, 1.589237, "trim");
    let (plus_t, _) = onset(&trim, AeroModel::WagnerInflow);
    let (plus_plus_t, _) = onset(&trim, AeroModel::WagnerInflowPeriodic);
    assert!(close(plus_plus_t, plus_t), "{plus_plus_t} vs {plus_t}");
}

/// A discretisation-check warning names the inter-blade phase index its onset belongs to
/// where the model's result is that index's own (Wagner+ on the collective, Wagner++), so
/// that the indices' warnings are told apart; Wagner's check stands for every index and for
/// Wagner+ off the collective (Wagner's system there) and names none.
#[test]
fn discretisation_warnings_name_the_index_of_their_onset() {
    let mut doc = cheap_7ad();
    doc["discretisation_check"] = json!(true);
    // 4 strips: twice the strips move the onsets by more than the limit, and the refinement
    // does not refine the strips further (docs/MODEL.md §5.5), so the checks warn
    doc["strip_count"] = json!(4);
    let json = serde_json::to_value(run(doc)).unwrap();
    let warnings: Vec<&str> = json["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .filter(|w| w.contains("not converged in the discretisation"))
        .collect();
    let mut named_off_the_collective = 0;
    for onset in json["onsets"].as_array().unwrap() {
        if onset["discretisation_check"]["warning"] != true {
            continue;
        }
        let model = onset["aero_model"].as_str().unwrap();
        let phase = &onset["blade_phase"];
        let wagners =
            model == "wagner" || (model.starts_with("wagner_inflow") && phase["index"] != 0);
        let label = if wagners {
            "wagner: ".to_string()
        } else {
            format!(
                "{model} (blade phase {}, {}): ",
                phase["index"],
                phase["name"].as_str().unwrap()
            )
        };
        let at = format!(
            "at {:.3} % of nominal",
            onset["percent_nominal"].as_f64().unwrap()
        );
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with(&label) && w.contains(&at)),
            "no warning {label}... {at} among {warnings:#?}"
        );
        if !wagners && phase["index"] != 0 {
            named_off_the_collective += 1;
        }
    }
    assert!(named_off_the_collective > 0, "{warnings:#?}");
}
