//! Per-point setup reuse. A sweep over the rotor speed assembles the beam once
//! as K(Ω) = K0 + Ω²K1, G(Ω) = ΩG1, factors the mass matrix once, and in hover trims once
//! (`BladeProblem::prepared`). These tests hold the reuse path to the direct path (assembly,
//! eigen-solve and trim at every point):
//! - the split matrices equal the direct assembly to round-off at several Ω on every
//!   distributed example blade (articulated roots with hinge offsets and pitch links, hingeless
//!   roots with springs, swept-tip and double-swept reference lines), at a non-zero collective;
//! - the modal models agree: eigenvalues to 1e-10 relative, mode shapes by MAC > 1 − 1e-10 with
//!   the same sign, the same names, modal damping (Coriolis) to 1e-9;
//! - the flutter sweeps of every flutter-sweep example agree (Wagner and Wagner+): every
//!   tracked mode's eigenvalue at every point to 1e-8 relative (1e-9 but for the soft lag
//!   modes, see [`ROOT_RELATIVE`]) and every onset and offset to 1e-9 relative, in hover, in
//!   climb (which trims at every point) and in an airstream; the strips' trim to 1e-12.
//!
//! Cost: the sweeps at 6 strips and 7 points (the tracking is not under test, only that both
//! paths give it the same setups); the whole target runs in a few seconds.

use rotorflutter::aero::AeroModel;
use rotorflutter::aeroelastic::setup::SweepProblem;
use rotorflutter::aeroelastic::sweep::{
    AerodynamicRoots, Solver, SweepResult, SweepSettings, run_sweep,
};
use rotorflutter::aeroelastic::trim::{BladeProblem, Operation};
use rotorflutter::analysis::AnalysisDocument;
use rotorflutter::analysis::with_silent_control;
use rotorflutter::structure::beam::modes::direct_modal_model;
use rotorflutter::structure::beam::rotating::{BeamMatricesAt, RotatingBeam, direct_matrices};
use rotorflutter::structure::solve::lowest_modes;
use rotorflutter::structure::{BladeDefinition, DistributedBlade, ModalModel};
use serde_json::Value;

const DISTRIBUTED_EXAMPLES: [&str; 9] = [
    "7ad-like.json",
    "articulated-blade.json",
    "double-swept-blade.json",
    "erato-like.json",
    "goland-wing.json",
    "hingeless-rotor-flutter.json",
    "hingeless.json",
    "swept-tip-blade.json",
    "uniform-rotating-beam.json",
];

const SWEEP_EXAMPLES: [&str; 6] = [
    "7ad-like.json",
    "erato-like.json",
    "goland-wing.json",
    "hingeless-rotor-flutter.json",
    "hingeless.json",
    "typical-section-hp1.json",
];

fn example(name: &str) -> Value {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("example exists")).expect("json")
}

/// The first object with `"type": "distributed"` in the document.
fn distributed_blade(v: &Value) -> Option<DistributedBlade> {
    match v {
        Value::Object(map) => {
            if map.get("type").and_then(Value::as_str) == Some("distributed") {
                let BladeDefinition::Distributed(b) =
                    BladeDefinition::from_json(v).expect("a valid blade")
                else {
                    unreachable!()
                };
                return Some(b);
            }
            map.values().find_map(distributed_blade)
        }
        Value::Array(items) => items.iter().find_map(distributed_blade),
        _ => None,
    }
}

fn max_abs(a: faer::MatRef<'_, f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// max |A − B| relative to max |B| (0 when both are zero).
fn relative_difference(a: &faer::Mat<f64>, b: &faer::Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let scale = max_abs(b.as_ref());
    let diff = max_abs((a - b).as_ref());
    if scale == 0.0 { diff } else { diff / scale }
}

/// Tracked roots at the sweep points, relative. 1e-9 but for the soft lag modes: their
/// in-vacuo λ is resolved by any dense eigen-solver only to a few ε·λ_max absolute (up to
/// 3e-8 relative for an articulated blade's L1, on the direct path as much as on the reuse
/// path: `prepared_modes_…` measures it), and the aeroelastic L1 root inherits ~1e-9 of that.
const ROOT_RELATIVE: f64 = 1e-8;

const COLLECTIVE_RAD: f64 = 0.14;
const SPEEDS_RAD_S: [f64; 4] = [0.0, 12.0, 40.0, 110.0];

#[test]
fn split_assembly_k0_plus_omega2_k1_reproduces_the_direct_assembly_on_every_example_blade() {
    for name in DISTRIBUTED_EXAMPLES {
        let blade = distributed_blade(&example(name)).expect("a distributed blade");
        let split = RotatingBeam::new(&blade, COLLECTIVE_RAD).expect("assembles");
        for omega in SPEEDS_RAD_S {
            let BeamMatricesAt {
                mass,
                stiffness,
                gyroscopic,
                damping,
            } = split.matrices_at(omega);
            let direct = direct_matrices(&blade, omega, COLLECTIVE_RAD);
            for (what, a, b) in [
                ("M", &mass, &direct.mass),
                ("K", &stiffness, &direct.stiffness),
                ("G", &gyroscopic, &direct.gyroscopic),
                ("D", &damping, &direct.damping),
            ] {
                let d = relative_difference(a, b);
                assert!(d <= 1e-13, "{name} at Ω = {omega}: {what} differs by {d:e}");
            }
            // The centrifugal part is not negligible at speed, so the check has teeth: a
            // split that dropped K1 or scaled it by Ω would fail by far more than round-off.
            if omega >= 40.0 {
                let without = split.matrices_at(0.0).stiffness;
                assert!(
                    relative_difference(&without, &direct.stiffness) > 1e-6,
                    "{name}"
                );
            }
        }
    }
}

fn shape_vector(model: &ModalModel, mode: usize) -> Vec<f64> {
    model
        .stations
        .iter()
        .flat_map(|s| [s.flap_m[mode], s.pitch_rad[mode], s.lag_m[mode]])
        .collect()
}

/// The largest eigenvalue of K φ = λ M φ over all degrees of freedom, not only the retained
/// modes: a dense eigen-solver resolves every eigenvalue to a few ε·λ_max in absolute terms.
fn largest_eigenvalue(m: &BeamMatricesAt) -> f64 {
    let n = m.mass.nrows();
    let all = lowest_modes(m.mass.as_ref(), m.stiffness.as_ref(), n).expect("solves");
    all.eigenvalues.iter().fold(0.0f64, |a, &l| a.max(l.abs()))
}

/// Worst differences seen: eigenvalue relative, eigenvalue in units of ε·λ_max, 1 − MAC.
#[derive(Default, Debug)]
struct Worst {
    relative: f64,
    resolution: f64,
    mac_defect: f64,
    damping: f64,
}

fn assert_same_modes(
    what: &str,
    reuse: &ModalModel,
    direct: &ModalModel,
    lambda_max: f64,
    worst: &mut Worst,
) {
    assert_eq!(reuse.mode_count(), direct.mode_count(), "{what}");
    for i in 0..direct.mode_count() {
        let (a, b) = (&reuse.modes[i], &direct.modes[i]);
        assert_eq!(a.name, b.name, "{what} mode {i}");
        let (la, lb) = (reuse.stiffness[(i, i)], direct.stiffness[(i, i)]);
        // Relative to the eigenvalue, except where the solver's own resolution (a few
        // ε·λ_max absolute, the same for both paths) is larger: the soft lag and rigid modes.
        let d = (la - lb).abs();
        worst.relative = worst.relative.max(d / lb.abs().max(f64::MIN_POSITIVE));
        worst.resolution = worst.resolution.max(d / (f64::EPSILON * lambda_max));
        assert!(
            d <= 1e-10 * lb.abs() + 16.0 * f64::EPSILON * lambda_max,
            "{what} {}: λ {la} vs {lb} (λ_max {lambda_max:e})",
            b.name
        );
        let (x, y) = (shape_vector(reuse, i), shape_vector(direct, i));
        let dot: f64 = x.iter().zip(&y).map(|(p, q)| p * q).sum();
        let xx: f64 = x.iter().map(|p| p * p).sum();
        let yy: f64 = y.iter().map(|p| p * p).sum();
        let mac = dot * dot / (xx * yy);
        worst.mac_defect = worst.mac_defect.max(1.0 - mac);
        assert!(mac > 1.0 - 1e-10, "{what} {}: MAC {mac}", b.name);
        assert!(dot > 0.0, "{what} {}: sign flipped", b.name);
    }
    // The modal Coriolis matrix carries the shapes' differences (up to ~1e-5 in angle for
    // MAC 1 − 1e-10; in practice far less).
    let scale = direct.damping.amax().max(f64::MIN_POSITIVE);
    let d = (&reuse.damping - &direct.damping).amax() / scale;
    if direct.damping.amax() >= 1e-12 {
        worst.damping = worst.damping.max(d);
    }
    assert!(
        d <= 1e-9 || direct.damping.amax() < 1e-12,
        "{what}: damping differs by {d:e}"
    );
}

#[test]
fn prepared_modes_equal_the_direct_eigen_solution_on_every_example_blade() {
    let mut worst = Worst::default();
    for name in DISTRIBUTED_EXAMPLES {
        let blade = distributed_blade(&example(name)).expect("a distributed blade");
        let split = RotatingBeam::new(&blade, COLLECTIVE_RAD).expect("assembles");
        for omega in SPEEDS_RAD_S {
            let reuse = split.modal_model(omega).expect("solves");
            let direct = direct_modal_model(&blade, omega, COLLECTIVE_RAD).expect("solves");
            let lambda_max = largest_eigenvalue(&direct_matrices(&blade, omega, COLLECTIVE_RAD));
            let what = format!("{name} at Ω = {omega}");
            assert_same_modes(&what, &reuse, &direct, lambda_max, &mut worst);
        }
    }
    println!("worst over the examples: {worst:?}");
}

/// The example as a sweep problem and its settings, at 6 strips and 7 points.
fn sweep_of(mut doc: Value) -> (BladeProblem, SweepSettings) {
    doc["strip_count"] = 6.into();
    doc["sweep"]["count"] = 7.into();
    let AnalysisDocument::FlutterSweep(sweep) = AnalysisDocument::from_value(doc).expect("valid")
    else {
        panic!("a flutter sweep")
    };
    let values = sweep.values();
    let range = values.last().copied().unwrap_or(0.0) - values.first().copied().unwrap_or(0.0);
    let settings = SweepSettings {
        values,
        // Wagner++ differs from Wagner+ only by the periodicity factor, which both paths take
        // from the same rotor context; its iteration's stopping rule (1e-6 relative by
        // default) would blur a comparison at 1e-9, and iterating it to 1e-12 costs minutes.
        models: vec![AeroModel::Wagner, AeroModel::WagnerInflow],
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

/// The problem with every point's structure from the direct assembly at that point (the
/// reference): `BladeProblem::setup_at` itself uses the split beam, rebuilt per point.
struct DirectAssembly(BladeProblem);

impl SweepProblem for DirectAssembly {
    fn parameter(&self) -> rotorflutter::aeroelastic::setup::SweepParameter {
        self.0.parameter()
    }

    fn setup_at(
        &self,
        value: f64,
    ) -> Result<rotorflutter::aeroelastic::setup::PointSetup, rotorflutter::error::AnalysisError>
    {
        let mut setup = self.0.setup_at(value)?;
        let BladeDefinition::Distributed(blade) = &self.0.blade else {
            return Ok(setup);
        };
        let (omega, collective) = match self.0.operation {
            Operation::Rotor { collective_rad, .. } => (value, collective_rad),
            Operation::Airstream { pitch_rad, .. } => (0.0, pitch_rad),
        };
        setup.structure = direct_modal_model(blade, omega, collective)?;
        for strip in &mut setup.strips {
            strip.motion = setup.structure.motion_at(strip.radius_m);
        }
        Ok(setup)
    }
}

fn run(problem: &dyn SweepProblem, settings: &SweepSettings) -> SweepResult {
    with_silent_control(|c| run_sweep(problem, settings, c)).expect("runs")
}

fn assert_same_sweep(what: &str, reuse: &SweepResult, direct: &SweepResult) {
    assert_eq!(reuse.models.len(), direct.models.len(), "{what}");
    for (a, b) in reuse.models.iter().zip(&direct.models) {
        let model = b.model.name();
        assert_eq!(a.points.len(), b.points.len(), "{what} {model}");
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!(
                p.modes.len(),
                q.modes.len(),
                "{what} {model} at {}",
                q.value
            );
            for (x, y) in p.modes.iter().zip(&q.modes) {
                assert_eq!(x.name, y.name, "{what} {model} at {}", q.value);
                let d = (x.eigenvalue - y.eigenvalue).norm() / y.eigenvalue.norm().max(1e-9);
                assert!(
                    d <= ROOT_RELATIVE,
                    "{what} {model} {} at {}: s {} vs {} ({d:e})",
                    y.name,
                    q.value,
                    x.eigenvalue,
                    y.eigenvalue
                );
            }
        }
    }
    assert_eq!(reuse.crossings.len(), direct.crossings.len(), "{what}");
    for (x, y) in reuse.crossings.iter().zip(&direct.crossings) {
        assert_eq!(
            (x.model, x.kind, &x.mode),
            (y.model, y.kind, &y.mode),
            "{what}"
        );
        assert!(
            (x.value - y.value).abs() <= 1e-9 * y.value.abs(),
            "{what} {} onset {} vs {}",
            y.mode,
            x.value,
            y.value
        );
        // A divergence crosses at s ≈ 0, where a relative measure means nothing: the scale
        // is the system's, the largest tracked root at the bracket's end.
        let scale = y
            .before_modes
            .iter()
            .map(|m| m.eigenvalue.norm())
            .fold(y.eigenvalue.norm(), f64::max);
        let d = (x.eigenvalue - y.eigenvalue).norm() / scale;
        assert!(
            d <= 1e-9,
            "{what} {} {} crossing eigenvalue {} vs {} ({d:e}), converged {:?}",
            y.model.name(),
            y.mode,
            x.eigenvalue,
            y.eigenvalue,
            y.periodicity_converged
        );
    }
}

#[test]
fn sweeps_on_the_reused_setup_equal_the_direct_setup_on_every_flutter_example() {
    let mut crossings = 0;
    for name in SWEEP_EXAMPLES {
        let (problem, settings) = sweep_of(example(name));
        let prepared = problem.prepared().expect("prepares");
        let start = std::time::Instant::now();
        let reuse = run(&prepared, &settings);
        let mid = std::time::Instant::now();
        let direct = run(&DirectAssembly(problem.clone()), &settings);
        println!(
            "{name}: reuse {:.2} s, direct {:.2} s",
            (mid - start).as_secs_f64(),
            mid.elapsed().as_secs_f64()
        );
        assert_same_sweep(name, &reuse, &direct);
        crossings += direct.crossings.len();
        // The point setups themselves, including the trim of every strip, against a fresh
        // trim at the point.
        let value = settings.values[settings.values.len() / 2];
        let (a, b) = (
            prepared.setup_at(value).expect("setup"),
            problem.setup_at(value).expect("setup"),
        );
        assert_eq!(a.strips.len(), b.strips.len());
        for (s, t) in a.strips.iter().zip(&b.strips) {
            let close = |x: f64, y: f64| (x - y).abs() <= 1e-12 * y.abs().max(1e-12);
            assert!(close(s.trim_angle_rad, t.trim_angle_rad), "{name}");
            assert!(close(s.thrust_coefficient, t.thrust_coefficient), "{name}");
            assert!(close(
                s.section.lift_slope_per_rad,
                t.section.lift_slope_per_rad
            ));
            assert!(close(s.section.airspeed_m_s, t.section.airspeed_m_s));
            let (fs, ft) = (
                s.inflow.map(|f| f.trim_inflow),
                t.inflow.map(|f| f.trim_inflow),
            );
            assert_eq!(fs.is_some(), ft.is_some());
            if let (Some(x), Some(y)) = (fs, ft) {
                assert!(close(x, y), "{name}: λ {x} vs {y}");
            }
        }
        match (a.thrust_coefficient, b.thrust_coefficient) {
            (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-12 * y.abs(), "{name}"),
            (None, None) => {}
            _ => panic!("{name}: thrust on one path only"),
        }
    }
    assert!(crossings > 0, "the examples have onsets to compare");
}

#[test]
fn a_climbing_rotor_trims_at_every_point_and_still_matches() {
    // λ_c = V_c/(ΩR) changes with Ω, so the trim is not reused; the structure still is.
    let mut doc = example("7ad-like.json");
    doc["rotor"]["climb_speed_m_s"] = 6.0.into();
    let (problem, settings) = sweep_of(doc);
    let prepared = problem.prepared().expect("prepares");
    assert_same_sweep(
        "7ad-like in climb",
        &run(&prepared, &settings),
        &run(&DirectAssembly(problem.clone()), &settings),
    );
}
