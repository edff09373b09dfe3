//! One dense solve for identical systems (src/aeroelastic/solution_cache.rs) and one
//! modal model per rotor speed for every inter-blade phase index
//! (`PreparedBladeProblem::at_phase`). Sharing may change what a sweep costs, never what it
//! finds: with and without it, every tracked eigenvalue, every root and every crossing of a
//! fast 3-model sweep is the same to the last bit, on the collective and off it, and the
//! systems that are the same matrix are solved once:
//! - on the collective Wagner++'s system at P = 1 is Wagner+'s, so Wagner++ solves densely
//!   only where its identification and refinement need other systems;
//! - off the collective (no inflow state) Wagner++'s P = 1 system is Wagner's at every index,
//!   so an index n ≠ 0 after the collective finds every point's solve already done;
//! - a sweep's first point repeats its identification's last step (the loads fully on).
//!
//! Cost: erato-like at 6 strips, 6 modes, 9 points; a few seconds.

use std::sync::Arc;

use rotorflutter::aero::AeroModel;
use rotorflutter::aeroelastic::setup::SweepProblem;
use rotorflutter::aeroelastic::solution_cache::SolutionCache;
use rotorflutter::aeroelastic::sweep::{
    AerodynamicRoots, Solver, SweepResult, SweepSettings, run_sweep,
};
use rotorflutter::aeroelastic::trim::BladeProblem;
use rotorflutter::analysis::{AnalysisDocument, with_silent_control};

fn erato_like() -> (BladeProblem, SweepSettings) {
    let path = format!("{}/examples/erato-like.json", env!("CARGO_MANIFEST_DIR"));
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("example exists"))
            .expect("json");
    doc["strip_count"] = 6.into();
    doc["rotor"]["blade"]["mode_count"] = 6.into();
    doc["sweep"]["count"] = 9.into();
    let AnalysisDocument::FlutterSweep(sweep) = AnalysisDocument::from_value(doc).expect("valid")
    else {
        panic!("a flutter sweep")
    };
    let values = sweep.values();
    let range = values.last().copied().unwrap_or(0.0) - values.first().copied().unwrap_or(0.0);
    let settings = SweepSettings {
        values,
        models: vec![
            AeroModel::Wagner,
            AeroModel::WagnerInflow,
            AeroModel::WagnerInflowPeriodic,
        ],
        damping_threshold: sweep.damping_threshold,
        refine_tolerance: 1e-4 * range.abs(),
        periodicity_tolerance: sweep.periodicity.tolerance,
        max_periodicity_iterations: sweep.periodicity.max_iterations,
        identification_steps: 8,
        solver: Solver::Fast,
        aerodynamic_roots: AerodynamicRoots::All,
    };
    (sweep.problem().expect("a blade problem"), settings)
}

fn run(problem: &dyn SweepProblem, settings: &SweepSettings) -> SweepResult {
    with_silent_control(|c| run_sweep(problem, settings, c)).expect("runs")
}

/// Bit-for-bit the same modes, roots and crossings.
fn assert_identical(what: &str, a: &SweepResult, b: &SweepResult) {
    assert_eq!(a.models.len(), b.models.len(), "{what}");
    for (x, y) in a.models.iter().zip(&b.models) {
        assert_eq!(x.model, y.model, "{what}");
        assert_eq!(x.points.len(), y.points.len(), "{what}");
        for (p, q) in x.points.iter().zip(&y.points) {
            let modes = |r: &rotorflutter::aeroelastic::sweep::PointResult| {
                r.modes
                    .iter()
                    .map(|m| (m.name.clone(), m.eigenvalue, m.modal.clone(), m.confidence))
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                modes(p),
                modes(q),
                "{what} {} at {}",
                x.model.name(),
                p.value
            );
            let roots = |r: &rotorflutter::aeroelastic::sweep::PointResult| {
                r.roots
                    .iter()
                    .map(|r| (r.value, r.structural_participation, r.tracked))
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                roots(p),
                roots(q),
                "{what} {} at {}",
                x.model.name(),
                p.value
            );
        }
    }
    let crossings = |r: &SweepResult| {
        r.crossings
            .iter()
            .map(|c| (c.model, c.value, c.eigenvalue, c.mode.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(crossings(a), crossings(b), "{what}");
}

#[test]
fn sharing_solves_identical_systems_once_and_changes_no_result() {
    let (problem, settings) = erato_like();
    let points = settings.values.len();
    let plain = problem.prepared().expect("prepares");
    let cache = Arc::new(SolutionCache::default());
    let shared = problem
        .prepared()
        .expect("prepares")
        .with_shared_solutions(Arc::clone(&cache));

    // The collective: Wagner++ at P = 1 is Wagner+'s system.
    let (alone, together) = (run(&plain, &settings), run(&shared, &settings));
    assert_identical("collective", &alone, &together);
    let solves = |r: &SweepResult, m: AeroModel| {
        let sweep = r.models.iter().find(|s| s.model == m).expect("solved");
        (sweep.solves.dense, sweep.solves.shared)
    };
    let (dense_alone, _) = solves(&alone, AeroModel::WagnerInflowPeriodic);
    let (dense_shared, found) = solves(&together, AeroModel::WagnerInflowPeriodic);
    assert!(
        found >= points,
        "Wagner++ found {found} of its {points} P = 1 solves"
    );
    assert_eq!(dense_shared + found, dense_alone, "the solves add up");
    // Wagner and Wagner+ are different matrices and share nothing with each other; each
    // finds one solve, its first point's, which is its identification's last step (the
    // loads fully on).
    assert_eq!(solves(&together, AeroModel::Wagner).1, 1);
    assert_eq!(solves(&together, AeroModel::WagnerInflow).1, 1);

    // Off the collective: Wagner++'s P = 1 system is Wagner's, already solved above at every
    // point (and Wagner's identification steps with it).
    let off = SweepSettings {
        models: vec![AeroModel::WagnerInflowPeriodic],
        ..settings.clone()
    };
    let alone = run(&plain.at_phase(1), &off);
    let together = run(&shared.at_phase(1), &off);
    assert_identical("index 1", &alone, &together);
    let (dense_alone, _) = solves(&alone, AeroModel::WagnerInflowPeriodic);
    let (dense_shared, found) = solves(&together, AeroModel::WagnerInflowPeriodic);
    assert!(
        found >= points,
        "index 1 found {found} of its {points} P = 1 solves"
    );
    assert_eq!(dense_shared + found, dense_alone, "the solves add up");
    assert!(!cache.is_empty());
}

#[test]
fn every_phase_index_of_a_prepared_problem_sets_up_the_same_structure() {
    let (problem, _) = erato_like();
    let prepared = problem.prepared().expect("prepares");
    let value = 100.0;
    let collective = prepared.setup_at(value).expect("setup");
    for n in 1..4 {
        let other = prepared.at_phase(n).setup_at(value).expect("setup");
        assert_eq!(other.rotor.map(|r| r.blade_phase), Some(n));
        assert_eq!(collective.structure.mass, other.structure.mass);
        assert_eq!(collective.structure.stiffness, other.structure.stiffness);
        assert_eq!(collective.structure.damping, other.structure.damping);
        // The same as a problem prepared at that index from the start.
        let fresh = BladeProblem {
            blade_phase: n,
            ..problem.clone()
        }
        .prepared()
        .expect("prepares")
        .setup_at(value)
        .expect("setup");
        assert_eq!(fresh.structure.stiffness, other.structure.stiffness);
        assert_eq!(fresh.strips.len(), other.strips.len());
        for (a, b) in fresh.strips.iter().zip(&other.strips) {
            assert_eq!(a.trim_angle_rad, b.trim_angle_rad);
            assert_eq!(a.inflow.is_some(), b.inflow.is_some());
        }
    }
}
