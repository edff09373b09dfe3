//! The reduced kernel T(s) (src/aeroelastic/reduced) against the dense eigen-solve
//! on systems built from the shipped examples.

use std::path::Path;

use num_complex::Complex64;
use rotorflutter::aero::AeroModel;
use rotorflutter::aero::strip::LoadComponents;
use rotorflutter::aeroelastic::classification::neutral_bound;
use rotorflutter::aeroelastic::eigen::{EigenPair, eigen_upper_half};
use rotorflutter::aeroelastic::reduced::{
    Coverage, FailureReason, Incomplete, NewtonOptions, ReducedSystem, RootSet, Start, all_roots,
    apply_system, newton_root, system_norm_frobenius,
};
use rotorflutter::aeroelastic::reduced::{Wedge, unknown_roots_in, unknown_roots_right_of};
use rotorflutter::aeroelastic::setup::{PointSetup, SweepProblem};
use rotorflutter::aeroelastic::system::{AeroStrip, assemble};
use rotorflutter::aeroelastic::trim::BladeProblem;
use rotorflutter::aeroelastic::work::aerodynamic_force_matrix;
use rotorflutter::analysis::AnalysisDocument;

/// The example's blade problem with `strips` strips and (for a distributed blade) `modes`
/// modes, with lag aerodynamics (docs/MODEL.md §2.4a) as `lag` says (on is the default system); the sweep
/// value's scale (nominal rotor speed, or 1 m/s for an airstream).
fn problem_with(name: &str, strips: usize, modes: Option<usize>, lag: bool) -> (BladeProblem, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    if let Some(m) = modes {
        if value.get("rotor").is_some() {
            value["rotor"]["blade"]["mode_count"] = m.into();
        } else {
            value["blade"]["mode_count"] = m.into();
        }
    }
    value["strip_count"] = strips.into();
    let AnalysisDocument::FlutterSweep(sweep) = AnalysisDocument::from_value(value).unwrap() else {
        panic!("a flutter sweep")
    };
    let scale = sweep
        .rotor
        .as_ref()
        .map_or(1.0, |r| r.nominal_rotor_speed());
    let problem = sweep.problem().unwrap();
    assert!(problem.loads.lag, "lag aerodynamics is on by default");
    (
        BladeProblem {
            loads: LoadComponents {
                lag,
                ..problem.loads
            },
            ..problem
        },
        scale,
    )
}

/// The default system (lag aerodynamics on).
fn problem(name: &str, strips: usize, modes: Option<usize>) -> (BladeProblem, f64) {
    problem_with(name, strips, modes, true)
}

fn strips_at(setup: &PointSetup, model: AeroModel, p: f64) -> Vec<AeroStrip> {
    setup.strips_for(model, p)
}

fn dense(setup: &PointSetup, strips: &[AeroStrip]) -> Vec<EigenPair> {
    let sys = assemble(&setup.structure, strips, 1.0).unwrap();
    eigen_upper_half(sys.a.as_ref(), 2 * sys.mode_count).unwrap()
}

fn bound(setup: &PointSetup) -> f64 {
    neutral_bound(
        &setup.structure,
        setup.rotor.map_or(0.0, |r| r.rotor_speed_rad_s),
    )
}

/// Starts from the dense roots of a neighbouring point: its roots with structural
/// participation at least `share`, modal part of the vector.
fn starts_from(pairs: &[EigenPair], n: usize, share: f64) -> Vec<Start> {
    pairs
        .iter()
        .filter(|p| p.leading_participation >= share)
        .map(|p| Start {
            value: p.value,
            vector: p.vector[..n].to_vec(),
        })
        .collect()
}

fn rel(a: Complex64, b: Complex64, floor: f64) -> f64 {
    (a - b).norm() / b.norm().max(floor)
}

fn norm(v: &[Complex64]) -> f64 {
    v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt()
}

/// |aᴴb| / (‖a‖‖b‖).
fn alignment(a: &[Complex64], b: &[Complex64]) -> f64 {
    let d: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    d.norm() / (norm(a) * norm(b))
}

/// The kernel's roots at `setup` for `model` (Wagner++ at `p`), started from the dense roots
/// with structural participation ≥ 0.5 at `previous` (the previous sweep point).
fn kernel(
    setup: &PointSetup,
    previous: &PointSetup,
    model: AeroModel,
    p: f64,
) -> (RootSet, Vec<EigenPair>) {
    let n = setup.structure.mode_count();
    let starts = starts_from(&dense(previous, &strips_at(previous, model, p)), n, 0.5);
    let strips = strips_at(setup, model, p);
    let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
    let set = all_roots(&sys, &starts, &NewtonOptions::default(), bound(setup)).unwrap();
    (set, dense(setup, &strips))
}

/// Every dense root is matched by exactly one kernel root to 1e-9 relative (floor σ_0), with
/// the same structural participation (1e-9) and the same full eigenvector up to phase
/// (alignment 1 - 1e-9); every kernel root's left vector satisfies ψᴴA = sψᴴ on the assembled
/// matrix (1e-10 relative). Returns the largest relative eigenvalue error.
fn assert_matches_dense(
    label: &str,
    setup: &PointSetup,
    strips: &[AeroStrip],
    set: &RootSet,
    pairs: &[EigenPair],
    only_structural: bool,
) -> f64 {
    let floor = bound(setup);
    let a = assemble(&setup.structure, strips, 1.0).unwrap().a;
    let dim = a.nrows();
    let a_norm = a.norm_l2();
    let roots = if only_structural {
        &set.roots[..set.structural_count]
    } else {
        &set.roots[..]
    };
    if !only_structural {
        assert_eq!(roots.len(), pairs.len(), "{label}: root count");
    }
    let mut worst: f64 = 0.0;
    let mut used = vec![false; pairs.len()];
    for r in roots {
        let (j, d) = pairs
            .iter()
            .enumerate()
            .min_by(|a, b| {
                rel(r.value, a.1.value, floor).total_cmp(&rel(r.value, b.1.value, floor))
            })
            .unwrap();
        let e = rel(r.value, d.value, floor);
        assert!(
            e < 1e-9,
            "{label}: root {} vs dense {} ({e:e})",
            r.value,
            d.value
        );
        assert!(
            !used[j],
            "{label}: two kernel roots on dense root {}",
            d.value
        );
        used[j] = true;
        worst = worst.max(e);
        let dp = (r.structural_participation - d.leading_participation).abs();
        assert!(
            dp < 1e-9,
            "{label}: participation at {} off by {dp:e}",
            r.value
        );
        let al = alignment(&r.vector, &d.vector);
        assert!(
            al > 1.0 - 1e-9,
            "{label}: eigenvector at {} aligned {al}",
            r.value
        );
        // ψᴴA - sψᴴ on the assembled matrix.
        let res: f64 = (0..dim)
            .map(|j| {
                let mut z = -r.value * r.left[j].conj();
                for i in 0..dim {
                    z += r.left[i].conj() * a[(i, j)];
                }
                z.norm_sqr()
            })
            .sum::<f64>()
            .sqrt();
        let left = res / (a_norm * norm(&r.left));
        assert!(
            left < 1e-10,
            "{label}: left residual {left:e} at {}",
            r.value
        );
    }
    worst
}

/// Without lag aerodynamics, T(s) is s²M + sG + K minus the aerodynamic transfer matrix H(s)
/// that work.rs builds independently (per strip, through nalgebra LU; work.rs has no lag
/// terms), at complex s off the real axis, for every aerodynamic model. With and without lag
/// aerodynamics, T'(s) equals the central difference of T (step 1e-5·|s|) to 1e-7.
#[test]
fn operator_is_structure_minus_work_force_matrix_and_its_derivative_is_the_slope() {
    for lag in [false, true] {
        let (problem, scale) = problem_with("erato-like.json", 8, Some(6), lag);
        operator_against_work_and_slope(&problem, scale, lag);
    }
}

fn operator_against_work_and_slope(problem: &BladeProblem, scale: f64, lag: bool) {
    let setup = problem.setup_at(scale).unwrap();
    let st = &setup.structure;
    for (model, p) in [
        (AeroModel::QuasiSteady, 1.0),
        (AeroModel::Wagner, 1.0),
        (AeroModel::WagnerInflow, 1.0),
        (AeroModel::WagnerInflowPeriodic, -0.4),
    ] {
        let strips = strips_at(&setup, model, p);
        let sys = ReducedSystem::new(st, &strips, 1.0).unwrap();
        for s in [Complex64::new(-3.0, 40.0), Complex64::new(0.5, 250.0)] {
            let (t, dt) = sys.t_and_derivative(s).unwrap();
            let n = st.mode_count();
            if !lag {
                let h = aerodynamic_force_matrix(st, &strips, s).unwrap();
                let mut diff: f64 = 0.0;
                let mut size: f64 = 0.0;
                for i in 0..n {
                    for j in 0..n {
                        let e =
                            s * s * st.mass[(i, j)] + s * st.damping[(i, j)] + st.stiffness[(i, j)]
                                - h[(i, j)];
                        diff = diff.max((t[(i, j)] - e).norm());
                        size = size.max(e.norm());
                    }
                }
                assert!(
                    diff < 1e-12 * size,
                    "{model:?} at {s}: T off by {diff:e} of {size:e}"
                );
            }
            let step = 1e-5 * s.norm();
            let (tp, _) = sys.t_and_derivative(s + step).unwrap();
            let (tm, _) = sys.t_and_derivative(s - step).unwrap();
            let mut ddiff: f64 = 0.0;
            let mut dsize: f64 = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let fd = (tp[(i, j)] - tm[(i, j)]) / (2.0 * step);
                    ddiff = ddiff.max((dt[(i, j)] - fd).norm());
                    dsize = dsize.max(fd.norm());
                }
            }
            assert!(
                ddiff < 1e-7 * dsize,
                "{model:?} lag {lag} at {s}: T' off by {ddiff:e} of {dsize:e}"
            );
        }
    }
}

/// σ_min(T(s)) / σ_max(T(s)).
fn singularity(sys: &ReducedSystem, s: Complex64) -> f64 {
    let (t, _) = sys.t_and_derivative(s).unwrap();
    let sv = t.singular_values().unwrap();
    sv.iter().copied().fold(f64::INFINITY, f64::min) / sv.iter().copied().fold(0.0, f64::max)
}

/// The reduced kernel with the lag aerodynamics (in-plane force rows, lead-velocity
/// columns): on erato-like and 7ad-like (8 strips, 6 modes, nominal rotor speed; Wagner and
/// Wagner++ at P = 0.5) T(s) of the default system is singular (σ_min/σ_max < 1e-11) at every
/// structural eigenvalue of the dense solve of the system assembled with lag aerodynamics,
/// while T(s) without the lag terms is not singular there (σ_min/σ_max > 1e-4 at the
/// lag-dominated roots: the lag terms move them; measured 1.9e-3 to 3.0e-3), so the test fails
/// if the lag port is dropped. The other tests here run on the default system (lag on) too.
#[test]
fn lag_aerodynamics_singular_points_of_t_are_the_dense_eigenvalues() {
    for name in ["erato-like.json", "7ad-like.json"] {
        let (with_lag, scale) = problem_with(name, 8, Some(6), true);
        let (without, _) = problem_with(name, 8, Some(6), false);
        let setup = with_lag.setup_at(scale).unwrap();
        let setup_off = without.setup_at(scale).unwrap();
        for (model, p) in [
            (AeroModel::Wagner, 1.0),
            (AeroModel::WagnerInflowPeriodic, 0.5),
        ] {
            let strips = strips_at(&setup, model, p);
            let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
            let sys_off =
                ReducedSystem::new(&setup_off.structure, &strips_at(&setup_off, model, p), 1.0)
                    .unwrap();
            let mut moved = 0.0_f64;
            for d in dense(&setup, &strips)
                .iter()
                .filter(|d| d.leading_participation > 0.5)
            {
                let on = singularity(&sys, d.value);
                assert!(
                    on < 1e-11,
                    "{name} {model:?}: σ ratio {on:e} at {}",
                    d.value
                );
                moved = moved.max(singularity(&sys_off, d.value));
            }
            println!("{name} {model:?}: largest σ ratio without lag terms {moved:e}");
            assert!(moved > 1e-4, "{name} {model:?}: lag terms move no root");
        }
    }
}

/// The matrix-free A·x and the blockwise ‖A‖_F equal those of the assembled matrix
/// (system.rs), for a Wagner++ rotor system and with the coupling factor 0.3.
#[test]
fn matrix_free_product_and_norm_equal_the_assembled_matrix() {
    let (problem, scale) = problem("7ad-like.json", 6, Some(5));
    let setup = problem.setup_at(1.2 * scale).unwrap();
    for coupling in [1.0, 0.3] {
        let strips = strips_at(&setup, AeroModel::WagnerInflowPeriodic, 0.3);
        let sys = ReducedSystem::new(&setup.structure, &strips, coupling).unwrap();
        let a = assemble(&setup.structure, &strips, coupling).unwrap().a;
        let dim = a.nrows();
        assert_eq!(sys.dimension(), dim);
        let x: Vec<Complex64> = (0..dim)
            .map(|i| Complex64::new((i as f64 * 0.37).sin(), (i as f64 * 0.91).cos()))
            .collect();
        let y = apply_system(&sys, &x).unwrap();
        let dense: Vec<Complex64> = (0..dim)
            .map(|i| (0..dim).map(|j| x[j] * a[(i, j)]).sum())
            .collect();
        let err: f64 = y
            .iter()
            .zip(&dense)
            .map(|(p, q)| (p - q).norm_sqr())
            .sum::<f64>()
            .sqrt();
        assert!(err < 1e-12 * norm(&dense), "A·x off by {err:e}");
        let frob = system_norm_frobenius(&sys).unwrap();
        assert!(
            (frob / a.norm_l2() - 1.0).abs() < 1e-12,
            "{frob} vs {}",
            a.norm_l2()
        );
    }
}

/// The reduced kernel on the rotor examples (8 strips, 6 modes), each aerodynamic model (Wagner,
/// Wagner+, Wagner++ at P = 0.5 and -0.7) at 60, 100 and 160 % of the nominal rotor speed,
/// started from the dense roots 2 % lower: the set is complete and every root matches the dense
/// solve (assert_matches_dense); Newton on T(s) takes at most 5 steps (measured 3-4).
#[test]
fn rotor_examples_every_root_matches_the_dense_solve() {
    let mut worst: f64 = 0.0;
    let mut most_steps = 0;
    for name in ["erato-like.json", "7ad-like.json", "hingeless.json"] {
        let (problem, scale) = problem(name, 8, Some(6));
        for fraction in [0.6, 1.0, 1.6] {
            let setup = problem.setup_at(fraction * scale).unwrap();
            let previous = problem.setup_at(0.98 * fraction * scale).unwrap();
            for (model, p) in [
                (AeroModel::Wagner, 1.0),
                (AeroModel::WagnerInflow, 1.0),
                (AeroModel::WagnerInflowPeriodic, 0.5),
                (AeroModel::WagnerInflowPeriodic, -0.7),
            ] {
                let label = format!("{name} {model:?} P {p} at {fraction}");
                let (set, pairs) = kernel(&setup, &previous, model, p);
                assert_eq!(set.coverage, Coverage::Complete, "{label}");
                let strips = strips_at(&setup, model, p);
                worst = worst.max(assert_matches_dense(
                    &label, &setup, &strips, &set, &pairs, false,
                ));
                let steps = set.roots[..set.structural_count]
                    .iter()
                    .map(|r| r.steps)
                    .max()
                    .unwrap();
                assert!(steps <= 5, "{label}: {steps} Newton steps");
                most_steps = most_steps.max(steps);
            }
        }
    }
    println!(
        "rotor examples: worst relative root error {worst:.2e}, most Newton steps {most_steps}"
    );
}

/// The configuration, erato-like at 20 strips and 10 modes (dimension 80 with
/// Wagner+), at the nominal rotor speed: complete and equal to the dense solve.
#[test]
fn erato_like_at_twenty_strips_and_ten_modes_matches_the_dense_solve() {
    let (problem, scale) = problem("erato-like.json", 20, Some(10));
    let setup = problem.setup_at(scale).unwrap();
    let previous = problem.setup_at(0.98 * scale).unwrap();
    for (model, p) in [
        (AeroModel::Wagner, 1.0),
        (AeroModel::WagnerInflow, 1.0),
        (AeroModel::WagnerInflowPeriodic, 0.8),
    ] {
        let (set, pairs) = kernel(&setup, &previous, model, p);
        assert_eq!(set.coverage, Coverage::Complete, "{model:?}");
        let strips = strips_at(&setup, model, p);
        assert_matches_dense(&format!("{model:?}"), &setup, &strips, &set, &pairs, false);
    }
}

/// The airstream examples. HP-1 typical section (Wagner and quasi-steady, U/(bω_α) = 1, 2 and
/// 2.5, beyond its Wagner flutter at 2.17) and the Goland wing (8 strips, 4 modes) quasi-steady
/// are complete and equal to the dense solve. The Goland wing under Wagner has the same poles on
/// every strip (constant chord, uniform stream), where the full system has roots at the poles
/// themselves with q = 0: the kernel's structural roots still match the dense solve, and the
/// set says it is incomplete (coincident strip poles), and the count of unknown roots right of
/// the neutral bound (count.rs) is conclusive and equals the dense count.
#[test]
fn airstream_examples_match_the_dense_solve_or_say_they_cannot() {
    let (hp1, _) = problem("typical-section-hp1.json", 1, None);
    let (goland, _) = problem("goland-wing.json", 8, Some(4));
    let cases = [
        (&hp1, AeroModel::Wagner, [1.0, 2.0, 2.5]),
        (&hp1, AeroModel::QuasiSteady, [1.0, 2.0, 2.5]),
        (&goland, AeroModel::QuasiSteady, [80.0, 130.0, 170.0]),
        (&goland, AeroModel::Wagner, [80.0, 130.0, 170.0]),
    ];
    for (problem, model, speeds) in cases {
        for u in speeds {
            let setup = problem.setup_at(u).unwrap();
            let previous = problem.setup_at(0.98 * u).unwrap();
            let (set, pairs) = kernel(&setup, &previous, model, 1.0);
            let strips = strips_at(&setup, model, 1.0);
            let label = format!("{model:?} at {u}");
            let coincident = problem.strip_count > 1 && model == AeroModel::Wagner;
            if coincident {
                assert!(
                    matches!(
                        set.coverage,
                        Coverage::Incomplete(Incomplete::CoincidentStripPoles { .. })
                    ),
                    "{label}: {:?}",
                    set.coverage
                );
                assert_eq!(set.structural_count, 4);
                // The count right of the neutral bound still certifies that no unstable root
                // is missing: it needs no strip pole to be separated.
                let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
                let known: Vec<Complex64> = set.roots.iter().map(|r| r.value).collect();
                let sigma = bound(&setup);
                assert_eq!(
                    unknown_roots_right_of(&sys, &known, sigma).unwrap(),
                    Some(dense_unknown_right_of(&pairs, &known, sigma)),
                    "{label}"
                );
            } else {
                assert_eq!(set.coverage, Coverage::Complete, "{label}");
            }
            assert_matches_dense(&label, &setup, &strips, &set, &pairs, coincident);
        }
    }
}

/// Two structural roots of HP-1 under Wagner at U/(bω_α) = 2 (s_a = -0.066 + 0.703i and
/// s_b = -0.173 + 0.521i, modal vectors aligned 0.76): a caller that follows s_b but starts
/// on s_a's value with s_b's vector converges to s_a. Without guards that root comes back as
/// converged; with an alignment guard of 0.9 it is reported as the wrong root, with where it
/// went. From 2 % off s_b with the same guard the kernel converges to s_b.
#[test]
fn a_start_on_the_neighbouring_root_is_reported_as_the_wrong_root() {
    let (problem, _) = problem("typical-section-hp1.json", 1, None);
    let setup = problem.setup_at(2.0).unwrap();
    let strips = strips_at(&setup, AeroModel::Wagner, 1.0);
    let pairs = dense(&setup, &strips);
    let mut structural: Vec<&EigenPair> = pairs
        .iter()
        .filter(|p| p.leading_participation > 0.5)
        .collect();
    structural.sort_by(|a, b| b.value.im.total_cmp(&a.value.im));
    let (a, b) = (structural[0], structural[1]);
    assert!(alignment(&a.vector[..2], &b.vector[..2]) < 0.8);
    let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
    let norm_a = system_norm_frobenius(&sys).unwrap();
    let trap = Start {
        value: a.value,
        vector: b.vector[..2].to_vec(),
    };
    let unguarded = newton_root(&sys, &trap, None, &NewtonOptions::default(), norm_a).unwrap();
    assert!(
        rel(unguarded.value, a.value, 1.0) < 1e-9,
        "{}",
        unguarded.value
    );
    let guarded = NewtonOptions {
        min_alignment: Some(0.9),
        ..NewtonOptions::default()
    };
    let failure = newton_root(&sys, &trap, None, &guarded, norm_a).unwrap_err();
    assert!(
        matches!(failure.reason, FailureReason::WrongRoot { alignment, .. } if alignment < 0.9),
        "{failure:?}"
    );
    assert!(rel(failure.value, a.value, 1.0) < 1e-9);
    let fair = Start {
        value: b.value * 1.02,
        vector: b.vector[..2].to_vec(),
    };
    let root = newton_root(&sys, &fair, None, &guarded, norm_a).unwrap();
    assert!(rel(root.value, b.value, 1.0) < 1e-9, "{}", root.value);
    // The distance guard catches the same trap when the caller knows how far a root can move.
    let near = NewtonOptions {
        max_distance: Some(0.05),
        ..NewtonOptions::default()
    };
    let moved = Start {
        value: 0.5 * (a.value + b.value) + (a.value - b.value) * 0.3,
        vector: b.vector[..2].to_vec(),
    };
    match newton_root(&sys, &moved, None, &near, norm_a) {
        Err(f) => {
            assert!(
                matches!(f.reason, FailureReason::WrongRoot { distance, .. } if distance > 0.05),
                "{f:?}"
            );
            // It went to one of the two roots, further than the guard allows.
            assert!(rel(f.value, a.value, 1.0).min(rel(f.value, b.value, 1.0)) < 1e-9);
        }
        Ok(r) => panic!(
            "converged to {} from {} past the distance guard",
            r.value, moved.value
        ),
    }
}

/// With a step cap of 1 from a start 2 % off, Newton reports NotConverged (with the iterate),
/// not a root.
#[test]
fn the_step_cap_gives_a_failure_value() {
    let (problem, scale) = problem("erato-like.json", 8, Some(6));
    let setup = problem.setup_at(scale).unwrap();
    let strips = strips_at(&setup, AeroModel::WagnerInflow, 1.0);
    let pairs = dense(&setup, &strips);
    let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
    let norm_a = system_norm_frobenius(&sys).unwrap();
    let target = pairs
        .iter()
        .find(|p| p.leading_participation > 0.9)
        .unwrap();
    let start = Start {
        value: target.value * 1.02,
        vector: target.vector[..6].to_vec(),
    };
    let capped = NewtonOptions {
        max_steps: 1,
        ..NewtonOptions::default()
    };
    let failure = newton_root(&sys, &start, None, &capped, norm_a).unwrap_err();
    assert!(
        matches!(failure.reason, FailureReason::NotConverged { .. }),
        "{failure:?}"
    );
    assert_eq!(failure.steps, 1);
    let root = newton_root(&sys, &start, None, &NewtonOptions::default(), norm_a).unwrap();
    assert!(rel(root.value, target.value, 1.0) < 1e-9);
}

/// The dense count of roots with Re s > σ that are not among `known`.
fn dense_unknown_right_of(pairs: &[EigenPair], known: &[Complex64], sigma: f64) -> usize {
    pairs
        .iter()
        .filter(|d| d.value.re > sigma)
        .filter(|d| !known.iter().any(|k| (k - d.value).norm() < 1e-6 * k.norm()))
        .map(|d| if d.value.im == 0.0 { 1 } else { 2 })
        .sum()
}

/// The argument-principle count (src/aeroelastic/reduced/count.rs) of the roots that the
/// structural roots leave right of Re s = σ, on the rotor examples (8 strips, 6 modes, nominal
/// speed, Wagner and Wagner++ at P = 0.5), against the dense solve: at the neutral bound it is
/// conclusive and 0 in every case (no unstable root missed); at σ = -30, -100 and -400 1/s,
/// between the aerodynamic roots, every conclusive count equals the dense count (measured: 18
/// of 24 conclusive, up to 19 roots; the others have a root within 1.8 1/s of the line).
#[test]
fn unknown_root_count_right_of_a_line_matches_the_dense_solve() {
    let mut conclusive = 0;
    for name in ["erato-like.json", "7ad-like.json", "hingeless.json"] {
        let (problem, scale) = problem(name, 8, Some(6));
        let setup = problem.setup_at(scale).unwrap();
        let previous = problem.setup_at(0.98 * scale).unwrap();
        for (model, p) in [
            (AeroModel::Wagner, 1.0),
            (AeroModel::WagnerInflowPeriodic, 0.5),
        ] {
            let (set, pairs) = kernel(&setup, &previous, model, p);
            let strips = strips_at(&setup, model, p);
            let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
            let known: Vec<Complex64> = set.roots[..set.structural_count]
                .iter()
                .map(|r| r.value)
                .collect();
            for sigma in [bound(&setup), -30.0, -100.0, -400.0] {
                let got = unknown_roots_right_of(&sys, &known, sigma).unwrap();
                let expected = dense_unknown_right_of(&pairs, &known, sigma);
                if sigma > 0.0 {
                    assert_eq!(got, Some(0), "{name} {model:?} at the neutral bound");
                }
                if let Some(k) = got {
                    assert_eq!(k, expected, "{name} {model:?} σ = {sigma}");
                    conclusive += 1;
                }
            }
        }
    }
    assert!(conclusive >= 18, "{conclusive} conclusive counts");
}

/// The unknown roots of the dense solve inside `wedge`, each conjugate pair counted twice.
fn dense_unknown_in(pairs: &[EigenPair], known: &[Complex64], wedge: Wedge) -> usize {
    pairs
        .iter()
        .filter(|d| (d.value - wedge.apex).arg().abs() < wedge.half_opening)
        .filter(|d| !known.iter().any(|k| (k - d.value).norm() < 1e-6 * k.norm()))
        .map(|d| if d.value.im == 0.0 { 1 } else { 2 })
        .sum()
}

/// The wedge count (src/aeroelastic/reduced/count.rs, `Wedge::less_damped_than`: every root
/// with Re s > -σ_0 or a damping ratio below ζ) against the dense solve, on the rotor examples
/// (8 strips, 6 modes, nominal speed, Wagner and Wagner+): with the structural roots known and
/// the wedge at 0.9 of their least damping ratio it is conclusive and 0 in every case (the
/// certificate the fast solver's points rest on); with the least damped structural root left
/// out (ζ below 0.15) and the wedge at ζ = 0.3 it is conclusive and counts that root and its
/// conjugate; at ζ = 0.05, 0.2 and 0.5 every
/// conclusive count equals the dense count.
#[test]
fn unknown_root_count_in_a_wedge_matches_the_dense_solve() {
    let mut conclusive = 0;
    for name in ["erato-like.json", "7ad-like.json", "hingeless.json"] {
        let (problem, scale) = problem(name, 8, Some(6));
        let setup = problem.setup_at(scale).unwrap();
        let previous = problem.setup_at(0.98 * scale).unwrap();
        let sigma = bound(&setup);
        for model in [AeroModel::Wagner, AeroModel::WagnerInflow] {
            let (set, pairs) = kernel(&setup, &previous, model, 1.0);
            let strips = strips_at(&setup, model, 1.0);
            let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
            let mut known: Vec<Complex64> = set.roots[..set.structural_count]
                .iter()
                .map(|r| r.value)
                .collect();
            let zeta = |s: &Complex64| -s.re / s.norm();
            known.sort_by(|a, b| zeta(a).total_cmp(&zeta(b)));
            let zeta_min = zeta(&known[0]);
            assert!(
                zeta_min > 0.0 && zeta_min < 0.15,
                "{name} {model:?}: ζ_min {zeta_min}"
            );
            let certificate = Wedge::less_damped_than(0.9 * zeta_min, sigma);
            assert_eq!(
                unknown_roots_in(&sys, &known, certificate).unwrap(),
                Some(0),
                "{name} {model:?}: the certificate"
            );
            let wider = Wedge::less_damped_than(0.3, sigma);
            assert_eq!(
                unknown_roots_in(&sys, &known[1..], wider).unwrap(),
                Some(2 + dense_unknown_in(&pairs, &known, wider)),
                "{name} {model:?}: the least damped root left out"
            );
            for z in [0.05, 0.2, 0.5] {
                let wedge = Wedge::less_damped_than(z, sigma);
                if let Some(k) = unknown_roots_in(&sys, &known, wedge).unwrap() {
                    assert_eq!(
                        k,
                        dense_unknown_in(&pairs, &known, wedge),
                        "{name} {model:?} ζ {z}"
                    );
                    conclusive += 1;
                }
            }
        }
    }
    assert!(conclusive >= 12, "{conclusive} of 18 conclusive");
}

/// HP-1 under Wagner at U/(bω_α) = 2.5, past its flutter speed: with the fluttering root left
/// out of the known roots the count right of the neutral bound is 2 (the root and its
/// conjugate), with every structural root known it is 0.
#[test]
fn a_missed_unstable_root_is_counted() {
    let (problem, _) = problem("typical-section-hp1.json", 1, None);
    let setup = problem.setup_at(2.5).unwrap();
    let strips = strips_at(&setup, AeroModel::Wagner, 1.0);
    let pairs = dense(&setup, &strips);
    let sys = ReducedSystem::new(&setup.structure, &strips, 1.0).unwrap();
    let sigma = bound(&setup);
    let structural: Vec<Complex64> = pairs
        .iter()
        .filter(|p| p.leading_participation > 0.5)
        .map(|p| p.value)
        .collect();
    assert_eq!(structural.len(), 2);
    let unstable: Vec<Complex64> = structural
        .iter()
        .copied()
        .filter(|s| s.re > sigma)
        .collect();
    assert_eq!(unstable.len(), 1, "{structural:?}");
    let stable: Vec<Complex64> = structural
        .iter()
        .copied()
        .filter(|s| s.re <= sigma)
        .collect();
    assert_eq!(
        unknown_roots_right_of(&sys, &stable, sigma).unwrap(),
        Some(2)
    );
    assert_eq!(
        unknown_roots_right_of(&sys, &structural, sigma).unwrap(),
        Some(0)
    );
}

/// The Wagner++ system at factor P interpolated between P = 0 and 1
/// (`ReducedSystem::affine_at`, what the fast periodicity iteration evaluates) is the one built
/// at P from the strips' state spaces: T(s) and T'(s)·v agree to round-off at several s and P
/// (inside and outside [0, 1]), on the collective of every rotor example; `is_affine` holds
/// for the three systems the iteration checks, and fails for a system that is not their
/// affine extension.
#[test]
fn periodicity_factor_interpolation_reproduces_the_system_built_at_that_factor() {
    let model = AeroModel::WagnerInflowPeriodic;
    for name in ["7ad-like.json", "erato-like.json", "hingeless.json"] {
        let (problem, scale) = problem(name, 8, Some(6));
        let setup = problem.setup_at(scale).unwrap();
        let at = |p: f64| {
            ReducedSystem::new(&setup.structure, &strips_at(&setup, model, p), 1.0).unwrap()
        };
        let (zero, one, minus_one) = (at(0.0), at(1.0), at(-1.0));
        assert!(zero.is_affine(&one, &minus_one), "{name}");
        assert!(
            !zero.is_affine(&one, &at(-0.5)),
            "{name}: not the extension"
        );
        let v: Vec<Complex64> = (0..6)
            .map(|i| Complex64::new(1.0 + i as f64, 0.5 - i as f64))
            .collect();
        for p in [-0.83, 0.0, 0.37, 1.0] {
            let (built, lerped) = (at(p), zero.affine_at(&one, p).unwrap());
            for s in [
                Complex64::new(-0.05, 1.3) * scale,
                Complex64::new(-0.4, 4.1) * scale,
            ] {
                let (t, tv) = built.t_and_slope_times(s, &v).unwrap();
                let (u, uv) = lerped.t_and_slope_times(s, &v).unwrap();
                let (tn, dn) = (t.norm_l2(), norm(&tv));
                assert!((&t - &u).norm_l2() <= 1e-12 * tn, "{name} P {p}: T(s)");
                let d: Vec<Complex64> = tv.iter().zip(&uv).map(|(a, b)| a - b).collect();
                assert!(norm(&d) <= 1e-12 * dn, "{name} P {p}: T'(s)v");
                // T'(s)·v is the formed T'(s) applied to v.
                let (_, dt) = built.t_and_derivative(s).unwrap();
                let formed: Vec<Complex64> = (0..6)
                    .map(|i| (0..6).map(|j| dt[(i, j)] * v[j]).sum())
                    .collect();
                let d: Vec<Complex64> = tv.iter().zip(&formed).map(|(a, b)| a - b).collect();
                assert!(norm(&d) <= 1e-12 * dn, "{name} P {p}: T'(s)v vs T'(s)");
            }
        }
    }
}
