//! The returning wake at an inter-blade phase index n ≠ 0 under Wagner++ (docs/MODEL.md §3.6a;
//! crate::aero::strip::ReturningWake, crate::aeroelastic::blade_phase). The strip's
//! circulatory lift at the correction's frequency must be Loewy's (1957) C'(k, h, m), and with
//! the wake layers far apart Theodorsen's (1935). Strip-level tests are closed-form and cost
//! microseconds; the sweep uses 8 strips and 4 points of examples/7ad-like.json.

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rotorflutter::aero::loewy::loewy;
use rotorflutter::aero::strip::{LagAerodynamics, ReturningWake, output};
use rotorflutter::aero::theodorsen::theodorsen;
use rotorflutter::aero::{AeroModel, Circulation, LoadComponents, StripModel, StripSection};
use rotorflutter::aeroelastic::classification::InstabilityKind;
use rotorflutter::analysis::flutter_sweep::FlutterSweepOutput;
use rotorflutter::analysis::{AnalysisDocument, AnalysisOutput, with_silent_control};
use serde_json::{Value, json};

fn strip(a_h: f64, lag: bool) -> StripModel {
    StripModel {
        section: StripSection {
            semichord_m: 0.05,
            elastic_axis_a_h: a_h,
            airspeed_m_s: 60.0,
            density_kg_m3: 1.2,
            lift_slope_per_rad: 2.0 * PI,
        },
        circulation: Circulation::Wagner,
        inflow: None,
        loads: LoadComponents::default(),
        lag: lag.then_some(LagAerodynamics {
            inflow_angle_rad: 0.06,
            trim_lift_coefficient: 0.5,
            profile_drag_coefficient: 0.01,
        }),
    }
}

/// (k, h, m): a close wake (h = 0.5 … 5 semichords), phases across the circle, m just below and
/// above an integer (where W is largest at small kh) and far from it.
const CASES: [(f64, f64, f64); 8] = [
    (0.05, 3.0, 0.999),
    (0.05, 3.0, 1.001),
    (0.1, 2.0, 0.25),
    (0.2, 1.0, -0.19),
    (0.3, 5.0, -0.3),
    (0.5, 1.0, 0.999),
    (0.8, 0.5, -0.5),
    (1.5, 2.0, 0.6),
];

/// Loewy (1957) through Theodorsen's form: the corrected strip's complete lift and moment per
/// pitch and per plunge at s = iω equal Theodorsen's loads (NACA Report 496) with C(k)
/// replaced by Loewy's C'(k, h, m), for several elastic-axis positions and every case. The
/// correction is far from small (|ΔC| up to 0.5 in these cases), so a wrong sign, a missing
/// rate term or a wrong moment arm fails by orders of magnitude above the 1e-9 tolerance.
#[test]
fn corrected_strip_loads_are_theodorsen_loads_with_loewy_function() {
    let mut largest_correction: f64 = 0.0;
    for a_h in [-0.5, -0.2, 0.3] {
        let model = strip(a_h, false);
        let s = model.section;
        let (b, u, rho) = (s.semichord_m, s.airspeed_m_s, s.density_kg_m3);
        for (k, h, m) in CASES {
            let omega = k * u / b;
            let wake =
                ReturningWake::loewy(Circulation::Wagner, &s, omega, h, m).expect("a correction");
            largest_correction = largest_correction.max(wake.correction.norm());
            let g = model
                .state_space_with_wake(Some(wake))
                .transfer(Complex64::new(0.0, omega))
                .unwrap();
            let iw = Complex64::new(0.0, omega);
            let c = loewy(k, h, m);
            let lift_pitch = g[(0, 3)] + g[(0, 4)] * iw + g[(0, 5)] * iw * iw;
            let moment_pitch = g[(1, 3)] + g[(1, 4)] * iw + g[(1, 5)] * iw * iw;
            let w = u + b * (0.5 - a_h) * iw;
            let l_ref =
                PI * rho * b * b * (u * iw - b * a_h * iw * iw) + 2.0 * PI * rho * u * b * c * w;
            let m_ref = PI
                * rho
                * b
                * b
                * (-u * b * (0.5 - a_h) * iw - b * b * (0.125 + a_h * a_h) * iw * iw)
                + 2.0 * PI * rho * u * b * b * (a_h + 0.5) * c * w;
            assert!(
                (lift_pitch - l_ref).norm() < 1e-9 * l_ref.norm(),
                "a_h {a_h}, (k, h, m) = {:?}: {lift_pitch} vs {l_ref}",
                (k, h, m)
            );
            assert!(
                (moment_pitch - m_ref).norm() < 1e-9 * l_ref.norm() * b,
                "a_h {a_h}, (k, h, m) = {:?}: {moment_pitch} vs {m_ref}",
                (k, h, m)
            );
            let lift_plunge = g[(0, 0)] + g[(0, 1)] * iw + g[(0, 2)] * iw * iw;
            let l_ref = PI * rho * b * b * iw * iw + 2.0 * PI * rho * u * b * c * iw;
            assert!((lift_plunge - l_ref).norm() < 1e-9 * l_ref.norm());
            // The circulatory lift alone, per unit quasi-steady lift, is C'.
            let l1 = g[(output::CIRCULATORY_LIFT, 3)]
                + g[(output::CIRCULATORY_LIFT, 4)] * iw
                + g[(output::CIRCULATORY_LIFT, 5)] * iw * iw;
            let ratio = l1 / (2.0 * PI * rho * u * b * w);
            assert!((ratio - c).norm() < 1e-10, "{ratio} vs {c}");
        }
    }
    assert!(largest_correction > 0.3, "{largest_correction}");
}

/// With the wake layers far apart (h = 10⁴ semichords) Loewy's C' is Theodorsen's C(k), so the
/// corrected Wagner strip's circulatory lift is Theodorsen's, not Jones's approximation of it:
/// the correction is then C(k) − C_J(k), up to 2 % of the quasi-steady lift.
#[test]
fn far_wake_correction_makes_the_circulatory_lift_theodorsen() {
    let model = strip(-0.2, false);
    let s = model.section;
    for k in [0.05, 0.2, 0.5, 1.0] {
        let omega = k * s.airspeed_m_s / s.semichord_m;
        let wake = ReturningWake::loewy(Circulation::Wagner, &s, omega, 1e4, 0.37).unwrap();
        let iw = Complex64::new(0.0, omega);
        let g = model
            .state_space_with_wake(Some(wake))
            .transfer(iw)
            .unwrap();
        let r = output::CIRCULATORY_LIFT;
        let ratio = (g[(r, 3)] + g[(r, 4)] * iw + g[(r, 5)] * iw * iw)
            / (2.0
                * PI
                * s.density_kg_m3
                * s.airspeed_m_s
                * s.semichord_m
                * (s.airspeed_m_s + s.semichord_m * 0.7 * iw));
        assert!((ratio - theodorsen(k)).norm() < 1e-10, "k = {k}: {ratio}");
    }
}

/// The lag velocity's lift (crate::aero::strip::LagBlock: w gains e_v·v̇) passes through the
/// correction like the heave's and pitch's: its circulatory lift per v̇ at s = iω is
/// q_l·e_v·C'(k, h, m), through the Jones states, the feed-through and the v̈ (mass) term.
#[test]
fn lag_velocity_circulatory_lift_follows_loewy() {
    let model = strip(-0.2, true);
    let s = model.section;
    let (b, u) = (s.semichord_m, s.airspeed_m_s);
    let q_l = 0.5 * s.lift_slope_per_rad * s.density_kg_m3 * u * 2.0 * b;
    let trim = model.lag.unwrap();
    let e_v = 2.0 * trim.trim_lift_coefficient / s.lift_slope_per_rad + trim.inflow_angle_rad;
    for (k, h, m) in CASES {
        let omega = k * u / b;
        let wake = ReturningWake::loewy(Circulation::Wagner, &s, omega, h, m).unwrap();
        let ss = model.state_space_with_wake(Some(wake));
        let lag = ss.lag.unwrap();
        let iw = Complex64::new(0.0, omega);
        let n = ss.n_states;
        let shifted = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
            let d = if i == j { iw } else { Complex64::new(0.0, 0.0) };
            d - ss.a[(i, j)]
        });
        let rhs = DVector::<Complex64>::from_fn(n, |i, _| Complex64::new(lag.b[i], 0.0));
        let x = shifted.lu().solve(&rhs).unwrap();
        let r = output::CIRCULATORY_LIFT;
        let through_states: Complex64 = (0..n).map(|j| ss.c[(r, j)] * x[j]).sum();
        let per_v_dot = through_states + lag.d[r] + lag.d_accel[r] * iw;
        let expected = q_l * e_v * loewy(k, h, m);
        assert!(
            (per_v_dot - expected).norm() < 1e-10 * expected.norm(),
            "(k, h, m) = {:?}: {per_v_dot} vs {expected}",
            (k, h, m)
        );
    }
}

/// No frequency, no correction: ω ≤ 0 gives none (the aerodynamic roots are read at ω = 0).
#[test]
fn no_correction_without_a_frequency() {
    let s = strip(-0.2, false).section;
    assert!(ReturningWake::loewy(Circulation::Wagner, &s, 0.0, 2.0, 0.3).is_none());
    assert!(ReturningWake::loewy(Circulation::Wagner, &s, -1.0, 2.0, 0.3).is_none());
}

fn run(value: Value) -> FlutterSweepOutput {
    let doc = AnalysisDocument::from_value(value).unwrap();
    match with_silent_control(|c| doc.run(c)).unwrap() {
        AnalysisOutput::FlutterSweep(out) => *out,
        _ => panic!("not a sweep"),
    }
}

/// A sweep at n = 2 of 7ad-like (8 strips, 4 points): Loewy's model iterates every mode to its
/// own frequency (converged, cos 2πm_n reported at it, at least two iterations where the wake
/// moved the root), its onset differs from Wagner's and is a neutral point of the flutter
/// equation (residual below 1e-8); Wagner+ and Wagner++ there are Wagner's system, and the
/// Wagner++ onset names its Loewy counterpart.
#[test]
fn off_the_collective_loewy_iterates_the_wake_to_each_modes_frequency() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/7ad-like.json");
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["strip_count"] = json!(8);
    doc["discretisation_check"] = json!(false);
    doc["sweep"] = json!({"unit": "percent_nominal", "from": 120, "to": 160, "count": 4});
    doc["blade_phases"] = json!([2]);
    doc["aero_models"] = json!(["wagner", "wagner_inflow", "wagner_inflow_periodic", "loewy"]);
    let out = run(doc);
    let result = |model: AeroModel| {
        out.results
            .iter()
            .find(|r| r.aero_model == model)
            .unwrap_or_else(|| panic!("{model:?}"))
    };
    let loewy = result(AeroModel::Loewy);
    let mut iterated = 0;
    for p in &loewy.points {
        for m in &p.modes {
            assert_eq!(m.periodicity_converged, Some(true), "{}", m.name);
            let nu = m.frequency_per_rev.unwrap();
            let expected = (2.0 * PI * (nu - 2.0) / 4.0).cos();
            assert!((m.periodicity_factor.unwrap() - expected).abs() < 1e-5);
            iterated += usize::from(m.periodicity_iterations.unwrap() >= 2);
        }
    }
    assert!(iterated > 0);
    let onset = |model: AeroModel| {
        out.onsets
            .iter()
            .filter(|o| o.aero_model == model)
            .map(|o| o.value)
            .collect::<Vec<f64>>()
    };
    let wagner = onset(AeroModel::Wagner);
    assert!(!wagner.is_empty());
    assert_eq!(onset(AeroModel::WagnerInflow), wagner);
    assert_eq!(onset(AeroModel::WagnerInflowPeriodic), wagner);
    let with_wake = onset(AeroModel::Loewy);
    assert!(!with_wake.is_empty(), "{:?}", out.onsets);
    assert!(
        (with_wake[0] / wagner[0] - 1.0).abs() > 1e-3,
        "{with_wake:?} vs {wagner:?}"
    );
    for c in out
        .onsets
        .iter()
        .filter(|o| o.aero_model == AeroModel::Loewy && o.kind == InstabilityKind::Flutter)
    {
        let solved = c
            .flutter_equation
            .as_ref()
            .expect("Loewy's onset solves the equation");
        assert!(solved.solved, "{solved:?}");
        assert!(solved.residual.unwrap() < 1e-8, "{solved:?}");
    }
    for c in out
        .onsets
        .iter()
        .filter(|o| o.aero_model == AeroModel::WagnerInflowPeriodic && o.track_name() == "F2")
    {
        let exact = c
            .exact_wake
            .as_ref()
            .expect("a Wagner++ onset names Loewy's");
        assert!(
            exact.value.is_some_and(|v| with_wake.contains(&v)),
            "{exact:?} vs {with_wake:?}"
        );
    }
}

/// One reference case of tests/reference/loewy_section_flutter.py (its README's tables):
/// index n, μ, x_α, ω_h/ω_α, a_h, b [m], r/b, λ, and the onset Ω_F [rad/s], ω_F [rad/s].
struct SectionCase {
    name: &'static str,
    n: u32,
    mu: f64,
    x_alpha: f64,
    sigma: f64,
    a_h: f64,
    semichord_m: f64,
    r_over_b: f64,
    inflow_ratio: f64,
    omega_f_rad_s: f64,
    frequency_rad_s: f64,
}

/// R1 and R3 at the collective, R2, R4a and R4b at n = 2 of a 4-bladed rotor; R3 lies 0.18/rev
/// and R4b 0.085/rev below a wake resonance (ν = 4 and ν = 2).
const SECTION_CASES: [SectionCase; 5] = [
    SectionCase {
        name: "R1",
        n: 0,
        mu: 20.0,
        x_alpha: 0.1,
        sigma: 0.3,
        a_h: -0.2,
        semichord_m: 0.15625,
        r_over_b: 24.0,
        inflow_ratio: 0.06,
        omega_f_rad_s: 18.1483,
        frequency_rad_s: 115.005,
    },
    SectionCase {
        name: "R2",
        n: 2,
        mu: 20.0,
        x_alpha: 0.1,
        sigma: 0.3,
        a_h: -0.2,
        semichord_m: 0.234375,
        r_over_b: 16.0,
        inflow_ratio: 0.06,
        omega_f_rad_s: 26.6957,
        frequency_rad_s: 114.993,
    },
    SectionCase {
        name: "R3",
        n: 0,
        mu: 25.0,
        x_alpha: 0.2,
        sigma: 0.5,
        a_h: -0.2,
        semichord_m: 0.234375,
        r_over_b: 16.0,
        inflow_ratio: 0.05,
        omega_f_rad_s: 30.1938,
        frequency_rad_s: 115.217,
    },
    SectionCase {
        name: "R4a",
        n: 2,
        mu: 25.0,
        x_alpha: 0.2,
        sigma: 0.4,
        a_h: -0.3,
        semichord_m: 0.3125,
        r_over_b: 12.0,
        inflow_ratio: 0.05,
        omega_f_rad_s: 35.4114,
        frequency_rad_s: 138.928,
    },
    SectionCase {
        name: "R4b",
        n: 2,
        mu: 25.0,
        x_alpha: 0.2,
        sigma: 0.4,
        a_h: -0.3,
        semichord_m: 0.3125,
        r_over_b: 12.0,
        inflow_ratio: 0.05,
        omega_f_rad_s: 49.8169,
        frequency_rad_s: 95.3844,
    },
];

/// T(iω; Ω) of the reference's typical section (Hodges & Pierce ch. 5: m·ḧ + S_α·α̈ + k_h·h =
/// −L, S_α·ḧ + I_α·α̈ + k_α·α = M, springs that do not rotate) on a rotor of N_b = 4, R = 5 m,
/// ω_α = 200 rad/s, r_α² = 0.25, with the crate's Wagner strip at U = Ω·r corrected to Loewy's
/// C'(k, h, m_n) at ω: h = crate::aero::loewy::wake_spacing, m_n = (ω/Ω − n)/N_b
/// (crate::aeroelastic::periodicity::returning_wake::loewy_frequency_ratio).
fn section_flutter_matrix(
    c: &SectionCase,
    rotor_speed_rad_s: f64,
    omega: f64,
) -> DMatrix<Complex64> {
    let (blade_count, radius_m, omega_alpha, r_alpha2, rho) = (4u32, 5.0, 200.0, 0.25, 1.225);
    let b = c.semichord_m;
    let mass = c.mu * PI * rho * b * b;
    let s_alpha = c.x_alpha * mass * b;
    let i_alpha = r_alpha2 * mass * b * b;
    let k_h = mass * (c.sigma * omega_alpha).powi(2);
    let k_alpha = i_alpha * omega_alpha * omega_alpha;
    let model = StripModel {
        section: StripSection {
            semichord_m: b,
            elastic_axis_a_h: c.a_h,
            airspeed_m_s: rotor_speed_rad_s * c.r_over_b * b,
            density_kg_m3: rho,
            lift_slope_per_rad: 2.0 * PI,
        },
        circulation: Circulation::Wagner,
        inflow: None,
        loads: LoadComponents::default(),
        lag: None,
    };
    let h = rotorflutter::aero::loewy::wake_spacing(c.inflow_ratio, radius_m, blade_count, b);
    let m_n = (omega / rotor_speed_rad_s - c.n as f64) / blade_count as f64;
    let wake = ReturningWake::loewy(Circulation::Wagner, &model.section, omega, h, m_n)
        .expect("a correction at ω > 0");
    let iw = Complex64::new(0.0, omega);
    let g = model
        .state_space_with_wake(Some(wake))
        .transfer(iw)
        .expect("no pole on the imaginary axis");
    let per = |row: usize, col: usize| {
        g[(row, col)] + g[(row, col + 1)] * iw + g[(row, col + 2)] * iw * iw
    };
    let (lift_h, lift_alpha, moment_h, moment_alpha) = (per(0, 0), per(0, 3), per(1, 0), per(1, 3));
    let w2 = omega * omega;
    DMatrix::from_row_slice(
        2,
        2,
        &[
            k_h - w2 * mass + lift_h,
            -w2 * s_alpha + lift_alpha,
            -w2 * s_alpha - moment_h,
            k_alpha - w2 * i_alpha - moment_alpha,
        ],
    )
}

/// Loewy's model against the independent reference tests/reference/loewy_section_flutter.py
/// (Python, numpy/scipy: the section's frequency-domain determinant with Theodorsen's loads
/// and Loewy's C', solved by Newton in (Ω, ω)): the crate's corrected strip and its neutral
/// point solver (crate::aeroelastic::flutter_equation), started 3 % away from each reference
/// onset, land on it to 1e-5 of Ω_F and ω_F (the reference's six digits), at the collective
/// and at n = 2, two of the cases within 0.3/rev of a wake resonance (R3 0.18/rev below 4/rev,
/// R4b 0.085/rev below 2/rev). A wrong m_n (the index's direction or N_b), a wrong spacing h,
/// or C' at the wrong k moves these onsets by percents.
#[test]
fn loewy_section_flutter_matches_the_independent_reference() {
    use rotorflutter::aeroelastic::flutter_equation::solve_neutral;
    for c in &SECTION_CASES {
        let start = (1.03 * c.omega_f_rad_s, 0.97 * c.frequency_rad_s);
        let found = solve_neutral(
            |x, w| Ok(section_flutter_matrix(c, x, w)),
            start,
            (0.5 * c.omega_f_rad_s, 2.0 * c.omega_f_rad_s),
        )
        .expect("T evaluates")
        .unwrap_or_else(|e| panic!("{}: no neutral point: {e:?}", c.name));
        let rel = |a: f64, b: f64| (a - b).abs() / b;
        assert!(
            rel(found.value, c.omega_f_rad_s) < 1e-5
                && rel(found.frequency_rad_s, c.frequency_rad_s) < 1e-5,
            "{}: Ω_F {:.6} (reference {}), ω_F {:.6} (reference {})",
            c.name,
            found.value,
            c.omega_f_rad_s,
            found.frequency_rad_s,
            c.frequency_rad_s
        );
        assert!(
            found.residual < 1e-10,
            "{}: residual {}",
            c.name,
            found.residual
        );
    }
}
