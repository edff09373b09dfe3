//! The `"fast"` and `"dense"` solvers give the same flutter sweep on every shipped
//! flutter-sweep example (examples/*.json with `"analysis": "flutter_sweep"`), the fast one
//! under both `aerodynamic_roots` settings: the same modes at every point with frequencies
//! (relative) and damping ratios (absolute) to 1e-6, the same other roots (eigenvalues to 1e-6
//! relative) wherever the fast run lists them, the same stability verdicts and least damped
//! root at every point, and the same onsets and offsets (kind, model, mode) at parameter
//! values within 1e-4 of the sweep range (the refinement's own tolerance), at
//! every inter-blade phase index. An onset flagged `damping_jump` (the damping jumps across
//! the threshold inside the bracket: measured at the differential index n = 2 of 7ad-like and
//! hingeless-rotor-flutter, where the flutter frequency passes 2/rev, Loewy's wake resonance)
//! must be flagged by both, within one sweep step: the jump is where the refinement's path
//! meets it (bisection under dense, Illinois under fast).
//!
//! Cost: the rotor examples at 8 strips and 13 points (a coarser grid than shipped, which
//! makes the fast path's continuation harder, not easier), the airstream examples as shipped
//! but for Goland's strips; the discretisation check (twice the strips, 4 more modes) is kept
//! on one rotor example so that both solvers are compared in its re-solves too.

use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::Value;

const FREQUENCY_RELATIVE: f64 = 1e-6;
const DAMPING_ABSOLUTE: f64 = 1e-6;
const ONSET_FRACTION_OF_RANGE: f64 = 1e-4;

fn example(name: &str) -> Value {
    let path = format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).expect("example exists")).expect("json")
}

fn run(mut doc: Value, solver: &str, aerodynamic_roots: &str) -> Value {
    doc["solver"] = solver.into();
    doc["aerodynamic_roots"] = aerodynamic_roots.into();
    let doc = AnalysisDocument::from_value(doc).expect("valid");
    let out = with_silent_control(|c| doc.run(c)).expect("runs");
    let AnalysisOutput::FlutterSweep(_) = &out else {
        panic!("a flutter sweep")
    };
    serde_json::to_value(&out).expect("serialises")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

fn items<'a>(v: &'a Value, key: &str) -> &'a Vec<Value> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is an array"))
}

/// Compares the dense solver's output of `doc` (every point's roots listed, the reference)
/// with the fast solver's under both `aerodynamic_roots` settings: "onsets" (the default,
/// certified points between the reported ones) and "all"; returns (dense solves, fast dense
/// solves, fast LUs, fast fallbacks, certified points, certificate fallbacks) of the default,
/// summed over the models.
fn compare(name: &str, doc: Value) -> [u64; 6] {
    let range = (num(&doc["sweep"], "to") - num(&doc["sweep"], "from")).abs();
    let step = range / (num(&doc["sweep"], "count") - 1.0);
    // Side by side: each run is single-threaded, and these are the physics crate's longest
    // tests, so that its last of them does not leave a core idle (the dense run is the
    // longest of the three).
    let (dense, fast, fast_all) = std::thread::scope(|s| {
        let dense_doc = doc.clone();
        let dense = s.spawn(move || run(dense_doc, "dense", "all"));
        let fast = run(doc.clone(), "fast", "onsets");
        let fast_all = run(doc, "fast", "all");
        let dense = dense
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (dense, fast, fast_all)
    });
    assert_eq!(fast["aerodynamic_roots"], "onsets");
    assert_eq!(fast_all["aerodynamic_roots"], "all");
    let all = check(&format!("{name} (all)"), &dense, &fast_all, range, step);
    // Under "all" every point lists its roots, so none is certified.
    assert_eq!(all[4], 0, "{name}: no certified point under \"all\"");
    check(name, &dense, &fast, range, step)
}

/// [`compare`] of one fast run against the dense one.
fn check(name: &str, dense: &Value, fast: &Value, range: f64, step: f64) -> [u64; 6] {
    let mut jumps = 0;
    assert_eq!(dense["solver"], "dense");
    assert_eq!(fast["solver"], "fast");
    let mut counts = [0; 6];
    let (dm, fm) = (items(dense, "results"), items(fast, "results"));
    assert_eq!(dm.len(), fm.len(), "{name}");
    for (d, f) in dm.iter().zip(fm) {
        let model = d["aero_model"].as_str().expect("model").to_string();
        assert_eq!(d["aero_model"], f["aero_model"]);
        counts[0] += d["eigen_solves"].as_u64().expect("count");
        counts[1] += f["eigen_solves"].as_u64().expect("count");
        counts[2] += f["lu_factorisations"].as_u64().expect("count");
        counts[3] += f["periodicity_fallbacks"].as_u64().expect("count");
        counts[4] += f["certified_points"].as_u64().expect("count");
        counts[5] += f["certificate_fallbacks"].as_u64().expect("count");
        assert_eq!(
            d["lu_factorisations"], 0,
            "{name} {model}: dense does no LU"
        );
        // Under "onsets" a repeat of another result's system writes its points in that
        // source alone: under "all" they are written under every name.
        let source = &f["same_system_as"];
        let listing_all = fast["aerodynamic_roots"] == "all";
        let fp = if source.is_null() || listing_all {
            items(f, "points")
        } else {
            assert!(items(f, "points").is_empty(), "{name} {model}: a repeat");
            let of = fm.iter().find(|r| {
                r["aero_model"] == source["aero_model"]
                    && r["blade_phase"]["index"] == source["blade_phase"]
            });
            items(of.expect("the repeat's source"), "points")
        };
        let dp = items(d, "points");
        assert_eq!(dp.len(), fp.len(), "{name} {model}");
        for (a, b) in dp.iter().zip(fp) {
            let at = num(a, "value");
            assert_eq!(a["all_stable"], b["all_stable"], "{name} {model} at {at}");
            let (am, bm) = (items(a, "modes"), items(b, "modes"));
            assert_eq!(am.len(), bm.len());
            for (x, y) in am.iter().zip(bm) {
                let mode = x["name"].as_str().expect("name");
                assert_eq!(x["name"], y["name"], "{name} {model} at {at}");
                let (wx, wy) = (num(x, "frequency_hz"), num(y, "frequency_hz"));
                assert!(
                    (wx - wy).abs() <= FREQUENCY_RELATIVE * wx.abs().max(1e-3),
                    "{name} {model} at {at}, {mode}: {wy} Hz (fast) vs {wx} Hz (dense)"
                );
                let (zx, zy) = (num(x, "damping_ratio"), num(y, "damping_ratio"));
                assert!(
                    (zx - zy).abs() <= DAMPING_ABSOLUTE,
                    "{name} {model} at {at}, {mode}: zeta {zy} (fast) vs {zx} (dense)"
                );
                assert_eq!(x["periodicity_converged"], y["periodicity_converged"]);
                assert_eq!(x["low_confidence"], y["low_confidence"]);
            }
            // The least damped root: a certified point's is the dense solve's.
            let (la, lb) = (&a["least_damped_root"], &b["least_damped_root"]);
            assert_eq!(la["kind"], lb["kind"], "{name} {model} at {at}");
            assert_eq!(la["mode"], lb["mode"], "{name} {model} at {at}");
            assert!(
                (num(la, "damping_ratio") - num(lb, "damping_ratio")).abs() <= DAMPING_ABSOLUTE,
                "{name} {model} at {at}: least damped {lb} (fast) vs {la} (dense)"
            );
            // Every other root where the fast solver lists them (Wagner++'s own-periodicity
            // ones by Newton under fast).
            assert_eq!(a["aerodynamic_roots_listed"], true);
            if listing_all {
                assert_eq!(
                    b["aerodynamic_roots_listed"], true,
                    "{name} {model} at {at}"
                );
            }
            if b["aerodynamic_roots_listed"] != true {
                assert!(items(b, "aerodynamic_roots").is_empty());
                continue;
            }
            let (ar, br) = (items(a, "aerodynamic_roots"), items(b, "aerodynamic_roots"));
            assert_eq!(ar.len(), br.len(), "{name} {model} at {at}");
            for (x, y) in ar.iter().zip(br) {
                let (sx, sy) = (
                    (num(x, "eigenvalue_real"), num(x, "eigenvalue_imag")),
                    (num(y, "eigenvalue_real"), num(y, "eigenvalue_imag")),
                );
                let size = sx.0.hypot(sx.1).max(1e-3);
                let distance = (sx.0 - sy.0).hypot(sx.1 - sy.1);
                assert!(
                    distance <= FREQUENCY_RELATIVE * size,
                    "{name} {model} at {at}: root {sy:?} (fast) vs {sx:?} (dense)"
                );
                assert_eq!(x["unstable"], y["unstable"], "{name} {model} at {at}");
            }
        }
    }
    for key in ["onsets", "offsets"] {
        let (a, b) = (items(dense, key), items(fast, key));
        assert_eq!(a.len(), b.len(), "{name}: {key} {a:?} vs {b:?}");
        for (x, y) in a.iter().zip(b) {
            for field in [
                "aero_model",
                "kind",
                "mode",
                "coupled_with",
                "from_sweep_start",
            ] {
                assert_eq!(x[field], y[field], "{name} {key} {field}");
            }
            // A jump of the damping (its branch ends inside the bracket: Wagner++ at n ≠ 0
            // near Loewy's wake resonance) is found where the refinement's path meets it, so
            // the two refinements (Illinois, bisection) agree on it to the sweep's step only.
            assert_eq!(x["damping_jump"], y["damping_jump"], "{name} {key}");
            let tolerance = if x["damping_jump"] == true {
                jumps += 1;
                step
            } else {
                ONSET_FRACTION_OF_RANGE * range
            };
            let (vx, vy) = (num(x, "value"), num(y, "value"));
            assert!(
                (vx - vy).abs() <= tolerance,
                "{name} {key}: {vy} (fast) vs {vx} (dense)"
            );
            let (cx, cy) = (&x["discretisation_check"], &y["discretisation_check"]);
            assert_eq!(cx["status"], cy["status"], "{name} {key}");
            for field in ["doubled_strips_value", "more_modes_value"] {
                if let (Some(p), Some(q)) = (cx[field].as_f64(), cy[field].as_f64()) {
                    assert!(
                        (p - q).abs() <= tolerance,
                        "{name} {key} {field}: {q} (fast) vs {p} (dense)"
                    );
                }
            }
        }
    }
    // The same warnings; the numbers in them (onsets, discretisation differences) are
    // compared above to their tolerances.
    let words = |out: &Value| -> Vec<String> {
        items(out, "warnings")
            .iter()
            .map(|w| {
                // Every number (a run of digits, points and signs) becomes one '#'.
                let mut text = String::new();
                for c in w.as_str().expect("text").chars() {
                    if c.is_ascii_digit() || c == '.' || c == '-' {
                        if !text.ends_with('#') {
                            text.push('#');
                        }
                    } else {
                        text.push(c);
                    }
                }
                text
            })
            .collect()
    };
    assert_eq!(words(dense), words(fast), "{name}");
    eprintln!(
        "{name}: dense {} solves; fast {} solves + {} LUs, {} fallbacks, {} certified points, {} certificate fallbacks; {} onsets ({jumps} jumps)",
        counts[0],
        counts[1],
        counts[2],
        counts[3],
        counts[4],
        counts[5],
        items(fast, "onsets").len()
    );
    counts
}

fn coarse_rotor(name: &str, discretisation_check: bool) -> Value {
    let mut doc = example(name);
    doc["strip_count"] = 8.into();
    doc["sweep"]["count"] = 13.into();
    doc["discretisation_check"] = discretisation_check.into();
    doc
}

#[test]
fn fast_equals_dense_on_erato_like_with_the_discretisation_check() {
    // The collective (inflow states, Wagner++'s factor) and one index off it (Loewy's m_n ≠ 0,
    // Wagner's system shared); the other indices repeat the second's code paths, and the
    // coarse sweep's check refines every onset it moves, which makes each index costly.
    let mut doc = coarse_rotor("erato-like.json", true);
    doc["blade_phases"] = serde_json::json!([0, 1]);
    let counts = compare("erato-like", doc);
    // The point of the fast path: far fewer dense solves.
    assert!(counts[1] * 3 < counts[0], "{counts:?}");
}

#[test]
fn fast_equals_dense_on_7ad_like() {
    compare("7ad-like", coarse_rotor("7ad-like.json", false));
}

#[test]
fn fast_equals_dense_on_7ad_class() {
    compare("7ad-class", coarse_rotor("7ad-class.json", false));
}

#[test]
fn fast_equals_dense_on_erato_class() {
    // The collective. Under Loewy, at 133 %, this blade's T1 iteration has two
    // self-consistent roots, one of them the root the dense iteration gives L3: the fast
    // path must not leave T1 on it (crate::aeroelastic::periodicity::newton::settled).
    let mut doc = coarse_rotor("erato-class.json", false);
    doc["blade_phases"] = serde_json::json!([0]);
    doc["aero_models"] = serde_json::json!(["wagner", "wagner_inflow", "loewy"]);
    compare("erato-class", doc);
}

#[test]
fn fast_equals_dense_on_7ad_class_inflow() {
    compare(
        "7ad-class-inflow",
        coarse_rotor("7ad-class-inflow.json", false),
    );
}

#[test]
fn fast_equals_dense_on_hingeless() {
    compare("hingeless", coarse_rotor("hingeless.json", false));
}

#[test]
fn fast_equals_dense_on_hingeless_rotor_flutter() {
    compare(
        "hingeless-rotor-flutter",
        coarse_rotor("hingeless-rotor-flutter.json", false),
    );
}

/// Airstream sweeps have no periodicity: the fast solver certifies most points (Newton on
/// T(s) and the argument-principle count) where the dense solver solves each, so it takes
/// fewer dense solves.
#[test]
fn fast_equals_dense_on_the_airstream_examples() {
    let counts = compare("typical-section-hp1", example("typical-section-hp1.json"));
    assert!(counts[1] < counts[0] && counts[4] > 0, "{counts:?}");
    let mut goland = example("goland-wing.json");
    goland["strip_count"] = 10.into();
    goland["sweep"]["count"] = 31.into();
    goland["discretisation_check"] = false.into();
    let counts = compare("goland-wing", goland);
    assert!(counts[1] < counts[0] && counts[4] > 0, "{counts:?}");
}

/// Every flutter-sweep example is covered above.
#[test]
fn every_flutter_sweep_example_is_compared() {
    let covered = [
        "7ad-class-inflow.json",
        "7ad-class.json",
        "7ad-like.json",
        "erato-class.json",
        "erato-like.json",
        "goland-wing.json",
        "hingeless-rotor-flutter.json",
        "hingeless.json",
        "typical-section-hp1.json",
    ];
    let dir = format!("{}/examples", env!("CARGO_MANIFEST_DIR"));
    let mut sweeps: Vec<String> = std::fs::read_dir(dir)
        .expect("examples")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json"))
        .filter(|n| example(n)["analysis"] == "flutter_sweep")
        .collect();
    sweeps.sort();
    assert_eq!(sweeps, covered);
}
