//! Cost of one sweep point's setup ([`BladeProblem::prepared`](rotorflutter::aeroelastic::problem::trim::BladeProblem::prepared)) on `examples/erato-like.json` at 20
//! strips and 10 modes (the `flutter_sweep` bench's case), at the nominal rotor speed:
//! - `structure_direct`: the beam assembled at Ω and its generalized eigenproblem solved with
//!   M factored at the point (`direct_modal_model`, the per-point cost before the split);
//! - `structure_split_per_point`: the split beam (K0 + Ω²K1) built and evaluated once, as
//!   a single-Ω call does (`beam_modal_model`);
//! - `structure_reused`: one point of the split beam built once per sweep (C0 + Ω²C1, one
//!   self-adjoint solve, back-substitution, Coriolis projection);
//! - `standard_solve_all_vectors` / `…_retained_vectors`: the point's self-adjoint solve
//!   C y = λ y alone (n = 163), faer's complete solve against the one that back-transforms
//!   only the 10 retained vectors;
//! - `setup_direct` / `setup_prepared`: the whole point setup (structure, trim of every strip,
//!   strip motions) of `BladeProblem::setup_at` and of `BladeProblem::prepared()`'s.
//!
//! Under `cargo bench` it also runs the example's whole 101-point, 3-model sweep once with
//! each problem and prints what share of the sweep the setups take (every `setup_at` call the
//! sweep makes, timed inside it).

use std::hint::black_box;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use rotorflutter::aeroelastic::setup::{PointSetup, SweepParameter, SweepProblem};
use rotorflutter::aeroelastic::sweep::{SweepSettings, run_sweep};
use rotorflutter::aeroelastic::trim::Operation;
use rotorflutter::analysis::{AnalysisDocument, with_silent_control};
use rotorflutter::error::AnalysisError;
use rotorflutter::structure::BladeDefinition;
use rotorflutter::structure::beam::beam_modal_model;
use rotorflutter::structure::beam::modes::direct_modal_model;
use rotorflutter::structure::beam::rotating::RotatingBeam;
use rotorflutter::structure::solve::{full_standard_lowest, standard_lowest};

fn sweep_document(points: usize) -> rotorflutter::analysis::flutter_sweep::FlutterSweep {
    let path = format!("{}/examples/erato-like.json", env!("CARGO_MANIFEST_DIR"));
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("example exists"))
            .expect("json");
    value["strip_count"] = 20.into();
    value["rotor"]["blade"]["mode_count"] = 10.into();
    value["sweep"]["count"] = points.into();
    let AnalysisDocument::FlutterSweep(sweep) = AnalysisDocument::from_value(value).expect("valid")
    else {
        panic!("a flutter sweep")
    };
    *sweep
}

/// Times every setup the sweep asks for.
struct Timed<'a> {
    inner: &'a dyn SweepProblem,
    spent: Mutex<(usize, Duration)>,
}

impl SweepProblem for Timed<'_> {
    fn parameter(&self) -> SweepParameter {
        self.inner.parameter()
    }
    fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError> {
        let start = Instant::now();
        let setup = self.inner.setup_at(value);
        let elapsed = start.elapsed();
        if let Ok(mut s) = self.spent.lock() {
            s.0 += 1;
            s.1 += elapsed;
        }
        setup
    }
}

fn share(name: &str, problem: &dyn SweepProblem, settings: &SweepSettings) {
    let timed = Timed {
        inner: problem,
        spent: Mutex::new((0, Duration::ZERO)),
    };
    let start = Instant::now();
    with_silent_control(|c| run_sweep(&timed, settings, c)).expect("runs");
    let total = start.elapsed().as_secs_f64();
    let (calls, spent) = *timed.spent.lock().expect("not poisoned");
    println!(
        "{name}: sweep {total:.3} s, {calls} setups {:.3} s ({:.1} % of the sweep, {:.3} ms each)",
        spent.as_secs_f64(),
        100.0 * spent.as_secs_f64() / total,
        1e3 * spent.as_secs_f64() / calls.max(1) as f64
    );
}

fn point_setup(c: &mut Criterion) {
    let benching = std::env::args().any(|a| a == "--bench");
    let sweep = sweep_document(if benching { 101 } else { 5 });
    let problem = sweep.problem().expect("a blade problem");
    let prepared = problem.prepared().expect("prepares");
    let Operation::Rotor {
        nominal_rotor_speed_rad_s: omega,
        collective_rad,
        ..
    } = problem.operation
    else {
        panic!("a rotor")
    };
    let BladeDefinition::Distributed(blade) = &problem.blade else {
        panic!("a distributed blade")
    };
    let split = RotatingBeam::new(blade, collective_rad).expect("assembles");

    if benching {
        let values = sweep.values();
        let range = values.last().copied().unwrap_or(0.0) - values.first().copied().unwrap_or(0.0);
        let settings = SweepSettings {
            values,
            models: sweep.models(),
            damping_threshold: sweep.damping_threshold,
            refine_tolerance: 1e-4 * range.abs(),
            periodicity_tolerance: sweep.periodicity.tolerance,
            max_periodicity_iterations: sweep.periodicity.max_iterations,
            identification_steps: 8,
            solver: sweep.solver,
            aerodynamic_roots: sweep.aerodynamic_roots,
        };
        share("setup per point (BladeProblem)", &problem, &settings);
        share("setup reused (prepared)", &prepared, &settings);
    }

    let mut group = c.benchmark_group("point_setup");
    group.bench_function("structure_direct", |b| {
        b.iter(|| direct_modal_model(black_box(blade), omega, collective_rad).expect("solves"))
    });
    group.bench_function("structure_split_per_point", |b| {
        b.iter(|| beam_modal_model(black_box(blade), omega, collective_rad).expect("solves"))
    });
    group.bench_function("structure_reused", |b| {
        b.iter(|| black_box(&split).modal_model(omega).expect("solves"))
    });
    // The self-adjoint solve alone, faer's complete one against the retained-vector one.
    let c = split.standard_form_at(omega);
    group.bench_function("standard_solve_all_vectors", |b| {
        b.iter(|| full_standard_lowest(black_box(c.as_ref()), 10).expect("solves"))
    });
    group.bench_function("standard_solve_retained_vectors", |b| {
        b.iter(|| standard_lowest(black_box(c.as_ref()), 10).expect("solves"))
    });
    group.bench_function("prepare_once", |b| {
        b.iter(|| black_box(&problem).prepared().expect("prepares"))
    });
    group.bench_function("setup_direct", |b| {
        b.iter(|| black_box(&problem).setup_at(omega).expect("setup"))
    });
    group.bench_function("setup_prepared", |b| {
        b.iter(|| black_box(&prepared).setup_at(omega).expect("setup"))
    });
    group.finish();
}

criterion_group!(benches, point_setup);
criterion_main!(benches);
