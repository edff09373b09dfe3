//! The Wagner++ periodicity iteration by inverse iteration on A(P) = A0 + P·ΔA
//! (rotorflutter::aeroelastic::periodicity, the fast solver) against the dense path
//! (`tracking::track`) on every shipped rotor flutter-sweep example: the same modes, each mode's
//! frequency to 1e-6 relative and damping ratio to 1e-6, the same periodicity factors and
//! iteration counts, and the same roots (so any unstable aerodynamic root is still reported).

use nalgebra::DMatrix;
use rotorflutter::aero::AeroModel;
use rotorflutter::aeroelastic::periodicity::{
    AffineSystem, SolveCounts, rayleigh_quotient_iteration, track, track_fast,
};
use rotorflutter::aeroelastic::setup::{PointSetup, SweepProblem};
use rotorflutter::aeroelastic::system::assemble;
use rotorflutter::aeroelastic::tracking::{TrackedMode, identify};
use rotorflutter::aeroelastic::trim::BladeProblem;
use rotorflutter::analysis::{AnalysisDocument, with_silent_control};

fn document(name: &str, strip_count: Option<usize>, count: usize) -> AnalysisDocument {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("example exists"))
            .expect("json");
    if let Some(s) = strip_count {
        value["strip_count"] = s.into();
    }
    value["sweep"]["count"] = count.into();
    AnalysisDocument::from_value(value).expect("valid")
}

fn problem(doc: &AnalysisDocument) -> (BladeProblem, Vec<f64>) {
    let AnalysisDocument::FlutterSweep(sweep) = doc else {
        panic!("a flutter sweep")
    };
    let problem = sweep.problem().expect("a blade problem");
    (problem, sweep.values())
}

const TOLERANCE: f64 = 1e-6;
const MAX_ITERATIONS: usize = 20;
const PERIODICITY_TOLERANCE: f64 = 1e-6;

fn setup_and_basis(problem: &BladeProblem, value: f64) -> (PointSetup, DMatrix<f64>) {
    let setup = problem.setup_at(value).expect("setup");
    let basis = setup.shape_basis();
    (setup, basis)
}

/// Follows Wagner++ across `values` on both paths (each from its own previous point, as in a
/// sweep) and compares them point by point; returns the fast path's total counts.
fn compare(name: &str, problem: &BladeProblem, values: &[f64]) -> (SolveCounts, usize) {
    let model = AeroModel::WagnerInflowPeriodic;
    let (setup, basis) = setup_and_basis(problem, values[0]);
    let (start, _, _) =
        with_silent_control(|c| identify(&setup, &basis, model, 8, c)).expect("identifies");
    let mut dense_prev: Vec<TrackedMode> = start.clone();
    let mut fast_prev: Vec<TrackedMode> = start;
    let mut total = SolveCounts::default();
    for &value in values {
        let (setup, basis) = setup_and_basis(problem, value);
        let (dense, dense_roots, _) = with_silent_control(|c| {
            track(
                &setup,
                &basis,
                model,
                &dense_prev,
                PERIODICITY_TOLERANCE,
                MAX_ITERATIONS,
                c,
            )
        })
        .expect("dense");
        let (fast, fast_roots, counts) = with_silent_control(|c| {
            track_fast(
                &setup,
                &basis,
                model,
                &fast_prev,
                PERIODICITY_TOLERANCE,
                MAX_ITERATIONS,
                c,
            )
        })
        .expect("fast");
        total += counts;
        assert_eq!(dense.len(), fast.len());
        for (d, f) in dense.iter().zip(&fast) {
            assert_eq!(d.name, f.name, "{name} at {value}");
            let dw = d.frequency_rad_s();
            assert!(
                (f.frequency_rad_s() - dw).abs() <= TOLERANCE * dw.abs().max(1.0),
                "{name} at {value} rad/s, {}: frequency {} (fast) vs {dw} (dense)",
                d.name,
                f.frequency_rad_s()
            );
            assert!(
                (f.damping_ratio() - d.damping_ratio()).abs() <= TOLERANCE,
                "{name} at {value} rad/s, {}: damping ratio {} (fast) vs {} (dense)",
                d.name,
                f.damping_ratio(),
                d.damping_ratio()
            );
            let (dp, fp) = (
                d.periodicity.expect("dense P"),
                f.periodicity.expect("fast P"),
            );
            assert!(
                (dp.factor - fp.factor).abs() <= TOLERANCE,
                "{name} {}",
                d.name
            );
            assert_eq!(dp.converged, fp.converged, "{name} {}", d.name);
        }
        // The roots come from the same dense solve at P = 1.
        assert_eq!(dense_roots.len(), fast_roots.len());
        for (d, f) in dense_roots.iter().zip(&fast_roots) {
            assert_eq!(d.value, f.value);
            assert_eq!(d.tracked, f.tracked);
        }
        dense_prev = dense;
        fast_prev = fast;
    }
    eprintln!("{name}: {} points, {total:?}", values.len());
    (total, values.len() * dense_prev.len())
}

/// Every shipped rotor flutter-sweep example with 20 strips (the method does not depend on the
/// strip count; 20 keeps the dense reference cheap), at 33 points (half of the 65 of three of
/// them, so twice their step, which makes the tracking harder, not easier).
#[test]
fn fast_periodicity_matches_dense_on_every_rotor_example() {
    let check = |name: &str| {
        let doc = document(name, Some(20), 33);
        let (problem, values) = problem(&doc);
        let (counts, mode_points) = compare(name, &problem, &values);
        // The fast path must not quietly have fallen back to the dense iteration everywhere:
        // at most 10 % of the mode-points (the fallbacks are where a join is uncertain).
        assert!(
            10 * counts.fallbacks <= mode_points,
            "{name}: {counts:?} over {mode_points} mode-points"
        );
        assert!(counts.dense >= values.len());
    };
    // The examples side by side (each comparison is single-threaded and this is one of the
    // physics crate's longest tests); a failure is re-raised as it was.
    std::thread::scope(|s| {
        let examples = [
            "erato-like.json",
            "7ad-like.json",
            "hingeless.json",
            "hingeless-rotor-flutter.json",
        ]
        .map(|name| s.spawn(move || check(name)));
        for example in examples {
            example
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        }
    });
}

/// A(P) = A0 + P·ΔA exactly: the assembled Wagner++ system at P = 0.37 and -0.8 against the
/// affine form, on the erato-like blade.
#[test]
fn wagner_pp_system_is_affine_in_the_periodicity_factor() {
    let doc = document("erato-like.json", Some(20), 3);
    let (problem, values) = problem(&doc);
    let (setup, _) = setup_and_basis(&problem, values[1]);
    let model = AeroModel::WagnerInflowPeriodic;
    let affine = AffineSystem::assemble(&setup, model).expect("assembles");
    let scale = affine.a0.norm_max().max(affine.delta.norm_max());
    assert!(affine.delta.norm_max() > 1e-6 * scale, "P must matter");
    for p in [0.37, -0.8] {
        let a = assemble(&setup.structure, &setup.strips_for(model, p), 1.0).expect("assembles");
        let affine_a = &affine.a0 + p * &affine.delta;
        let error = (&a.a - &affine_a).norm_max();
        assert!(error <= 1e-12 * scale, "P = {p}: {error} of {scale}");
    }
}

/// Rayleigh-quotient iteration from a perturbed start converges onto the dense eigenpair.
#[test]
fn rayleigh_quotient_iteration_reproduces_the_dense_eigenvalue() {
    use num_complex::Complex64;
    use rotorflutter::aeroelastic::eigen::eigen_upper_half;
    let doc = document("erato-like.json", Some(20), 3);
    let (problem, values) = problem(&doc);
    let (setup, _) = setup_and_basis(&problem, values[1]);
    let affine = AffineSystem::assemble(&setup, AeroModel::WagnerInflowPeriodic).expect("ok");
    let p = -0.3;
    let a = &affine.a0 + p * &affine.delta;
    let pairs = eigen_upper_half(a.as_ref(), 2 * affine.mode_count).expect("solves");
    let complex = faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| Complex64::new(a[(i, j)], 0.0));
    let mut checked = 0;
    for pair in pairs
        .iter()
        .filter(|p| p.value.im > 1.0 && p.leading_participation > 0.5)
    {
        let start = pair.value * Complex64::new(1.0 + 2e-3, 1e-3);
        let mut lu = 0;
        let (s, _) =
            rayleigh_quotient_iteration(&complex, start, &pair.vector, &mut lu).expect("converges");
        assert!(
            (s - pair.value).norm() <= 1e-9 * pair.value.norm(),
            "{s} vs {}",
            pair.value
        );
        assert!(lu <= 6, "{lu} LUs");
        checked += 1;
    }
    assert!(checked >= 5, "{checked} structural roots checked");
}

/// A mode whose inverse-iteration result fails the join check (here: its previous shape is
/// zeroed, so the MAC and with it the confidence are 0) is re-done densely, counted, and gives
/// the dense result.
#[test]
fn a_failed_check_falls_back_to_the_dense_iteration_and_is_counted() {
    let doc = document("erato-like.json", Some(20), 101);
    let (problem, values) = problem(&doc);
    let model = AeroModel::WagnerInflowPeriodic;
    let (setup, basis) = setup_and_basis(&problem, values[0]);
    let (mut start, _, _) =
        with_silent_control(|c| identify(&setup, &basis, model, 8, c)).expect("identifies");
    let (setup, basis) = setup_and_basis(&problem, values[1]);
    for s in &mut start[2].shape {
        *s = num_complex::Complex64::new(0.0, 0.0);
    }
    let (dense, _, _) = with_silent_control(|c| {
        track(
            &setup,
            &basis,
            model,
            &start,
            PERIODICITY_TOLERANCE,
            MAX_ITERATIONS,
            c,
        )
    })
    .expect("dense");
    let (fast, _, counts) = with_silent_control(|c| {
        track_fast(
            &setup,
            &basis,
            model,
            &start,
            PERIODICITY_TOLERANCE,
            MAX_ITERATIONS,
            c,
        )
    })
    .expect("fast");
    assert_eq!(counts.fallbacks, 1, "{counts:?}");
    assert!(counts.dense >= 2, "{counts:?}");
    assert!(
        (dense[2].eigenvalue - fast[2].eigenvalue).norm() <= 1e-12 * dense[2].eigenvalue.norm()
    );
}

/// The dense and fast tracking of Wagner++ from `start` at the second point of the erato-like
/// sweep (20 strips).
fn both_from(
    start: &[TrackedMode],
) -> (Vec<TrackedMode>, Vec<TrackedMode>, SolveCounts, PointSetup) {
    let doc = document("erato-like.json", Some(20), 101);
    let (problem, values) = problem(&doc);
    let model = AeroModel::WagnerInflowPeriodic;
    let (setup, basis) = setup_and_basis(&problem, values[1]);
    let run = |fast: bool| {
        with_silent_control(|c| {
            let tracker = if fast { track_fast } else { track };
            tracker(
                &setup,
                &basis,
                model,
                start,
                PERIODICITY_TOLERANCE,
                MAX_ITERATIONS,
                c,
            )
        })
        .expect("tracks")
    };
    let (dense, _, _) = run(false);
    let (fast, _, counts) = run(true);
    (dense, fast, counts, setup)
}

fn identified_start() -> Vec<TrackedMode> {
    let doc = document("erato-like.json", Some(20), 101);
    let (problem, values) = problem(&doc);
    let (setup, basis) = setup_and_basis(&problem, values[0]);
    let (start, _, _) =
        with_silent_control(|c| identify(&setup, &basis, AeroModel::WagnerInflowPeriodic, 8, c))
            .expect("identifies");
    start
}

/// A Newton solve that fails its guard: mode 2's previous eigenvalue is moved 25 % off its
/// root (its vector kept), so the root Newton converges to from there is further than the
/// jump bound (0.153 of |s_prev|: the true root is 0.2 away) or is another mode's, which the
/// join's confidence rejects. Either way the mode is re-done by the dense iteration, counted as
/// a fallback, and equals the dense path's result from the same start; the other modes are
/// Newton's.
#[test]
fn a_newton_solve_failing_its_guard_falls_back_to_the_dense_iteration() {
    let mut start = identified_start();
    start[2].eigenvalue *= 1.25;
    let (dense, fast, counts, _) = both_from(&start);
    eprintln!("{counts:?}");
    assert!(counts.fallbacks >= 1, "{counts:?}");
    assert!(counts.newton >= start.len() - 1, "{counts:?}");
    for (d, f) in dense.iter().zip(&fast) {
        assert!(
            (d.eigenvalue - f.eigenvalue).norm() <= 1e-9 * d.eigenvalue.norm(),
            "{}: {} (fast) vs {} (dense)",
            d.name,
            f.eigenvalue,
            d.eigenvalue
        );
    }
}

/// The trap of a crossing or veering: mode 3's previous state is replaced by a copy of mode
/// 2's (name kept), so its Newton start sits on mode 2's root. Whatever Newton finds from there
/// fails a check (the join's confidence against the copied shape, or two modes on one root):
/// the fast path re-does it by the dense iteration, whose one-to-one join separates the two,
/// counts the fallback, and equals the dense path on every mode.
#[test]
fn a_mode_started_on_its_neighbours_root_falls_back_to_the_dense_join() {
    let mut start = identified_start();
    start[3] = TrackedMode {
        name: start[3].name.clone(),
        ..start[2].clone()
    };
    let (dense, fast, counts, _) = both_from(&start);
    eprintln!("{counts:?}");
    assert!(counts.fallbacks >= 1, "{counts:?}");
    assert!(
        (dense[2].eigenvalue - dense[3].eigenvalue).norm() > 1e-6 * dense[2].eigenvalue.norm(),
        "the dense join gives the two modes different roots"
    );
    for (d, f) in dense.iter().zip(&fast) {
        assert!(
            (d.eigenvalue - f.eigenvalue).norm() <= 1e-9 * d.eigenvalue.norm(),
            "{}: {} (fast) vs {} (dense)",
            d.name,
            f.eigenvalue,
            d.eigenvalue
        );
    }
}
