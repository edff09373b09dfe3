//! Cost of the main analysis: a 20-strip, 10-mode blade (`examples/erato-like.json`), 101
//! sweep points, the three aerodynamic models of the paper (and Loewy's exact wake, which a
//! rotor sweep adds as Wagner++'s reference). Criterion times the whole sweep
//! at the defaults (`"fast"` solver, `aerodynamic_roots: "onsets"`) and one assemble-and-solve
//! per model. Under `cargo bench` the run also prints, for 20 and 80 strips and for the dense
//! solver, the fast solver listing every point's roots (`"all"`, the previous default) and
//! the default, the whole sweep's wall time once, its solve counts (dense eigen-solves, LUs,
//! fallbacks, certified points and certificate fallbacks), its compact JSON's bytes, what
//! share of the sweep the dense eigen-solves take (count × time per solve ÷ sweep time), and
//! the floor of a dense method: one dense solve with left and right vectors per point per
//! model (points × Σ_models time per solve, over the results that solve: reused
//! inter-blade-phase results add nothing; each result's solve timed on its own index's
//! system), timed in the same run. Two configurations: the collective alone, the sweep the fast
//! solver was first measured on (`blade_phases: [0]`, no discretisation check), and the
//! example's default (all four inter-blade phase indices, the discretisation check on).

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use rotorflutter::aero::AeroModel;
use rotorflutter::aeroelastic::problem::solve::solve;
use rotorflutter::aeroelastic::setup::{PointSetup, SweepProblem};
use rotorflutter::aeroelastic::trim::BladeProblem;
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};

/// The collective alone (no discretisation check) or the example's default
/// (every inter-blade phase index, the discretisation check on).
#[derive(Clone, Copy, PartialEq)]
enum Configuration {
    Collective,
    Default,
}

impl Configuration {
    fn name(self) -> &'static str {
        match self {
            Configuration::Collective => "collective, no check",
            Configuration::Default => "all phases, check",
        }
    }
}

fn document(strip_count: usize, solver: &str) -> AnalysisDocument {
    configured(strip_count, solver, "onsets", Configuration::Default)
}

fn configured(
    strip_count: usize,
    solver: &str,
    aerodynamic_roots: &str,
    configuration: Configuration,
) -> AnalysisDocument {
    let path = format!("{}/examples/erato-like.json", env!("CARGO_MANIFEST_DIR"));
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("example exists"))
            .expect("json");
    value["strip_count"] = strip_count.into();
    value["rotor"]["blade"]["mode_count"] = 10.into();
    // 101 points under `cargo bench`; a 5-point smoke run under `cargo test --all-targets`.
    let points = if std::env::args().any(|a| a == "--bench") {
        101
    } else {
        5
    };
    value["sweep"]["count"] = points.into();
    value["solver"] = solver.into();
    value["aerodynamic_roots"] = aerodynamic_roots.into();
    if configuration == Configuration::Collective {
        value["blade_phases"] = serde_json::json!([0]);
        value["discretisation_check"] = false.into();
    }
    AnalysisDocument::from_value(value).expect("valid")
}

fn problem(doc: &AnalysisDocument, strip_count: usize) -> BladeProblem {
    let AnalysisDocument::FlutterSweep(sweep) = doc else {
        panic!("a flutter sweep")
    };
    BladeProblem {
        strip_count,
        ..sweep.problem().expect("a blade problem")
    }
}

fn flutter_sweep(c: &mut Criterion) {
    let doc = document(20, "fast");
    let setup = problem(&doc, 20).setup_at(100.0).expect("setup");
    let basis = setup.shape_basis();

    // The breakdown, measured once outside criterion, and only under `cargo bench` (which
    // passes --bench): `cargo test --all-targets` runs each benchmark once as a smoke test.
    if std::env::args().any(|a| a == "--bench") {
        for configuration in [Configuration::Collective, Configuration::Default] {
            for strips in [20, 80] {
                // The reference, the fast solver with every point's aerodynamic roots (the
                // previous default) and the default, which certifies the points between.
                for (solver, roots) in [("dense", "all"), ("fast", "all"), ("fast", "onsets")] {
                    // ROTORFLUTTER_BENCH_ONLY="<strips> <solver> <roots>" (e.g. "80 fast
                    // onsets") runs that breakdown alone, for a profiler.
                    if let Ok(only) = std::env::var("ROTORFLUTTER_BENCH_ONLY")
                        && only != format!("{strips} {solver} {roots}")
                    {
                        continue;
                    }
                    breakdown(
                        &configured(strips, solver, roots, configuration),
                        strips,
                        configuration,
                    );
                }
            }
        }
    }

    let mut group = c.benchmark_group("flutter_sweep");
    group.sample_size(10);
    group.bench_function("erato_like_20_strips_10_modes_101_points_3_models", |b| {
        b.iter(|| with_silent_control(|ctl| black_box(&doc).run(ctl)).expect("runs"))
    });
    for model in [
        AeroModel::Wagner,
        AeroModel::WagnerInflow,
        AeroModel::WagnerInflowPeriodic,
    ] {
        group.bench_function(format!("assemble_and_solve_{}", model.name()), |b| {
            b.iter(|| solve(&setup, &basis, model, 1.0, 1.0).expect("solves"))
        });
    }
    group.finish();
}

/// Times the whole sweep once and each model's assemble-and-solve, and prints the solve
/// counts, the share of the sweep that the dense eigen-solves take and the dense floor (one
/// solve per point per model).
fn breakdown(doc: &AnalysisDocument, strips: usize, configuration: Configuration) {
    let start = Instant::now();
    let out = with_silent_control(|ctl| doc.run(ctl)).expect("runs");
    let total = start.elapsed().as_secs_f64();
    let AnalysisOutput::FlutterSweep(out) = out else {
        panic!("a flutter sweep")
    };
    let solver = format!(
        "{}, aerodynamic_roots {}",
        out.solver.name(),
        out.aerodynamic_roots.name()
    );
    let bytes = serde_json::to_vec(&out).expect("serialises").len();
    let mut eigen = 0.0;
    let mut floor = 0.0;
    let (mut solves, mut lus, mut fallbacks) = (0, 0, 0);
    let (mut certified, mut certificate_fallbacks) = (0, 0);
    for r in &out.results {
        // Each result's solve is timed on its own index's system (off the collective there is
        // no inflow state: a smaller system than the collective's).
        let phase = r.blade_phase.as_ref().map_or(0, |p| p.index);
        let setup: PointSetup = BladeProblem {
            blade_phase: phase,
            ..problem(doc, strips)
        }
        .setup_at(100.0)
        .expect("setup");
        let (setup, basis) = (&setup, &setup.shape_basis());
        let t = Instant::now();
        let reps = 20;
        for _ in 0..reps {
            black_box(solve(setup, basis, r.aero_model, 1.0, 1.0).expect("solves"));
        }
        let per_solve = t.elapsed().as_secs_f64() / reps as f64;
        eigen += per_solve * r.eigen_solves as f64;
        // The floor is one solve per point per model of the sweep: a result that reuses
        // another's model-sweep (an inter-blade phase whose model is index-independent, 0
        // solves) solves nothing and adds nothing to it.
        if r.eigen_solves > 0 {
            floor += per_solve * r.points.len() as f64;
        }
        solves += r.eigen_solves;
        lus += r.lu_factorisations;
        fallbacks += r.periodicity_fallbacks;
        certified += r.certified_points;
        certificate_fallbacks += r.certificate_fallbacks;
        eprintln!(
            "{:>24}: dimension {:3}, {:5} eigen-solves at {:.2} ms, {:5} LUs, {} fallbacks, \
             {} certified points, {} certificate fallbacks",
            r.aero_model.name(),
            r.system_dimension,
            r.eigen_solves,
            1e3 * per_solve,
            r.lu_factorisations,
            r.periodicity_fallbacks,
            r.certified_points,
            r.certificate_fallbacks
        );
    }
    eprintln!(
        "{}: {strips} strips, {solver}: whole sweep {total:.2} s, {solves} eigen-solves ({:.2} s = {:.0} %), \
         {lus} LUs, {fallbacks} fallbacks, {certified} certified points, \
         {certificate_fallbacks} certificate fallbacks, {} onsets, {bytes} bytes of JSON; dense \
         floor (one solve per point per model) {floor:.2} s; sweep / floor = {:.2}",
        configuration.name(),
        eigen,
        100.0 * eigen / total,
        out.onsets.len(),
        total / floor
    );
}

criterion_group!(benches, flutter_sweep);
criterion_main!(benches);
