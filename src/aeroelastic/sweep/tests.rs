//! The sweep's checks on the Hodges-Pierce sections (HP-1, problem 5.5) and the
//! shipped examples' physics: onsets, neutral grid points, counted roots, the p-k cross-check
//! and the time-domain dynamics.

mod onsets {
    use crate::aero::AeroModel;
    use crate::aero::Circulation;
    use crate::aeroelastic::classification::InstabilityKind;
    use crate::aeroelastic::sweep::*;
    use crate::aeroelastic::system::tests::Hp1Problem;
    use crate::control::with_silent_control;

    fn settings(models: Vec<AeroModel>) -> SweepSettings {
        SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models,
            damping_threshold: 0.0,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 30,
            identification_steps: 4,
            solver: Solver::default(),
            aerodynamic_roots: AerodynamicRoots::default(),
        }
    }

    /// A smooth crossing refined to 1e-4 of a grid step ends within its slope times the width
    /// (not a jump, however steep: a soft mode's ζ falling by 0.5 over the step); a mode whose
    /// ζ is +0.14 and −0.06 at the ends of a bracket of that width is one (7ad-like's n = 2
    /// onset); so is a mode whose ζ went smoothly to 0.01 on the grid and jumps inside the
    /// last bracket.
    #[test]
    fn damping_jump_tells_a_jump_from_a_smooth_crossing() {
        let grid = |m_a: f64, m_b: f64| ((100.0, m_a), (102.5, m_b));
        let width = 2.5e-4;
        assert!(!damping_jump(
            grid(0.02, -0.03),
            ((101.0, 2e-6), (101.0 + width, -3e-6))
        ));
        assert!(!damping_jump(
            grid(0.3, -0.2),
            ((101.0, 1e-5), (101.0 + width, -4e-5))
        ));
        assert!(damping_jump(
            grid(0.14, -0.06),
            ((101.0, 0.14), (101.0 + width, -0.06))
        ));
        assert!(damping_jump(
            grid(0.01, -0.011),
            ((101.0, 0.009), (101.0 + width, -0.01))
        ));
        // A bracket left wide (the bisection cap) is judged by the slope over its width.
        assert!(!damping_jump(
            grid(0.02, -0.03),
            ((100.5, 0.016), (102.0, -0.014))
        ));
    }

    /// Hodges & Pierce problem 5.5 (MODEL.md §6) with the Jones/Wagner state space: flutter at
    /// U/(bω_α) = 2.1704 and ω/ω_α = 0.6443, within 0.3 %, and the static divergence at the
    /// closed form U_D/(bω_α) = √(μ r_α² / (1 + 2a_h)) = √8 within 0.1 %, a real root that
    /// Wagner's lift-deficiency states share with the structure.
    #[test]
    fn hodges_pierce_problem_5_5_wagner_flutter_onset() {
        let result = with_silent_control(|c| {
            run_sweep(
                &Hp1Problem(Circulation::Wagner),
                &settings(vec![AeroModel::Wagner]),
                c,
            )
        })
        .unwrap();
        let onsets: Vec<&Crossing> = result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
            .collect();
        assert_eq!(onsets.len(), 2, "{:?}", result.crossings);
        let o = onsets[0];
        assert_eq!(o.instability, InstabilityKind::Flutter);
        assert!((o.value / 2.1704 - 1.0).abs() < 0.003, "U_F = {}", o.value);
        assert!(
            (o.eigenvalue.im / 0.6443 - 1.0).abs() < 0.003,
            "ω_F = {}",
            o.eigenvalue.im
        );
        // The pitch track goes unstable, but at the onset its eigenvector is made of plunge:
        // 67 % of the modal energy is h's (docs/MODEL.md §5.5, named by content).
        assert_eq!(o.tracked_mode.as_deref(), Some("alpha"));
        assert_eq!(o.mode, "h");
        assert!(
            (o.participation[0].1 - 0.673).abs() < 0.01,
            "{:?}",
            o.participation
        );
        assert_eq!(o.coupled_with, "h-alpha");
        assert_eq!(o.work_pairs[0].modes, ("h".into(), "alpha".into()));
        // At the refined onset (Re s = 0, no structural damping) the pairs'
        // works balance: the total is a small fraction of the feeding pair's (0.0003 against
        // 0.33 measured).
        let total: f64 = o.work_pairs.iter().map(|w| w.work).sum();
        assert!(
            total.abs() < 0.01 * o.work_pairs[0].work,
            "total {total}, pair {}",
            o.work_pairs[0].work
        );
        let d = onsets[1];
        assert_eq!(d.instability, InstabilityKind::Divergence);
        // Coupled by the left-eigenvector sensitivity, pitch's own term; named by content:
        // the static shape is 94 % plunge by strain energy (the lift deflects the plunge
        // spring), and no track follows a counted root.
        assert_eq!((d.mode.as_str(), d.coupled_with.as_str()), ("h", "alpha"));
        assert_eq!(d.tracked_mode, None);
        assert!(
            (d.value / 8f64.sqrt() - 1.0).abs() < 1e-3,
            "U_D = {}",
            d.value
        );
        assert_eq!(d.eigenvalue.im, 0.0);
    }
}

mod neutral_grid_points {
    use crate::aero::AeroModel;
    use crate::aero::Circulation;
    use crate::aeroelastic::classification::verdict_damping_ratio;
    use crate::aeroelastic::sweep::*;
    use crate::aeroelastic::system::tests::Hp1Problem;
    use crate::control::with_silent_control;

    fn settings(threshold: f64) -> SweepSettings {
        SweepSettings {
            values: (0..=50).map(|i| 0.5 + 0.05 * i as f64).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: threshold,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
            aerodynamic_roots: AerodynamicRoots::default(),
        }
    }

    /// A grid point whose margin is exactly zero (the threshold set to HP-1's
    /// pitch-mode damping ratio at the point U = 2.0) used to make both neighbouring intervals
    /// neutral and drop the crossing; the sign carried across it finds the onset at that point.
    #[test]
    fn a_grid_point_exactly_on_the_threshold_keeps_its_crossing() {
        let problem = Hp1Problem(Circulation::Wagner);
        let plain = with_silent_control(|c| run_sweep(&problem, &settings(0.0), c)).unwrap();
        let points = &plain.models[0].points;
        let at = points
            .iter()
            .min_by(|a, b| (a.value - 2.0).abs().total_cmp(&(b.value - 2.0).abs()))
            .unwrap();
        let alpha = at.modes.iter().find(|m| m.name == "alpha").unwrap();
        let threshold = verdict_damping_ratio(alpha.eigenvalue, at.neutral_bound);
        // The pitch mode's damping falls through this value at U = 2.0 (0.094 measured).
        assert!(threshold > 0.0 && threshold < 0.2, "{threshold}");
        let result = with_silent_control(|c| run_sweep(&problem, &settings(threshold), c)).unwrap();
        let onset = result
            .crossings
            .iter()
            .find(|c| c.kind == CrossingKind::Onset && (c.value - at.value).abs() < 0.05)
            .unwrap_or_else(|| panic!("{:?}", result.crossings));
        assert!((onset.value - at.value).abs() < 1e-5, "{}", onset.value);
        assert!(!onset.from_sweep_start);
    }
}

mod every_root_counts {
    use crate::aero::AeroModel;
    use crate::aero::Circulation;
    use crate::aeroelastic::classification::InstabilityKind;
    use crate::aeroelastic::problem::setup::{PointSetup, SweepParameter, SweepProblem};
    use crate::aeroelastic::sweep::*;
    use crate::aeroelastic::system::tests::{hp1, point_setup};
    use crate::control::with_silent_control;

    /// The airspeed at which the injected strip's onset flow reverses.
    const REVERSAL: f64 = 1.501;

    /// HP-1 with a second strip of zero width whose onset flow is REVERSAL - U: it loads
    /// nothing, so its two Wagner states are pure aerodynamic roots at -b_i·(REVERSAL - U)/b,
    /// which turn unstable when the flow reverses. The real section diverges at √8 and
    /// flutters at 2.1704 as before.
    struct Injected;

    impl SweepProblem for Injected {
        fn parameter(&self) -> SweepParameter {
            SweepParameter::Airspeed
        }
        fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError> {
            let (structure, mut strips) = hp1(value, Circulation::Wagner);
            let mut reversed = strips[0].clone();
            reversed.width_m = 0.0;
            reversed.model.section.airspeed_m_s = REVERSAL - value;
            strips.push(reversed);
            Ok(point_setup(structure, strips, value))
        }
    }

    /// A sweep with one unstable aerodynamic root and one divergence root reports both, each
    /// with its kind, besides the flutter onset; and no point with a root beyond the neutral
    /// bound comes before the first onset. Dropping any root group from the verdict fails it.
    #[test]
    fn unstable_aerodynamic_and_divergence_roots_are_both_reported() {
        let settings = SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: 0.0,
            refine_tolerance: 1e-6,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
            aerodynamic_roots: AerodynamicRoots::default(),
        };
        let result = with_silent_control(|c| run_sweep(&Injected, &settings, c)).unwrap();
        let onsets: Vec<&Crossing> = result
            .crossings
            .iter()
            .filter(|c| c.kind == CrossingKind::Onset)
            .collect();
        let kinds: Vec<(InstabilityKind, f64)> =
            onsets.iter().map(|c| (c.instability, c.value)).collect();
        assert_eq!(onsets.len(), 3, "{kinds:?}");
        let aero = onsets[0];
        assert_eq!(aero.instability, InstabilityKind::Aerodynamic, "{kinds:?}");
        assert!((aero.value - REVERSAL).abs() < 1e-5, "{kinds:?}");
        assert!(aero.structural_participation < 1e-9);
        assert_eq!(onsets[1].instability, InstabilityKind::Flutter);
        assert!((onsets[1].value / 2.1704 - 1.0).abs() < 0.003);
        assert_eq!(onsets[2].instability, InstabilityKind::Divergence);
        assert!((onsets[2].value / 8f64.sqrt() - 1.0).abs() < 1e-3);
        for p in &result.models[0].points {
            let unstable = p
                .roots
                .iter()
                .any(|r| crate::aeroelastic::classification::is_unstable(r.value, p.neutral_bound));
            assert_eq!(unstable, p.value > REVERSAL, "at U = {}", p.value);
        }
    }
}

mod pk_cross_checks {
    use crate::aero::AeroModel;
    use num_complex::Complex64;

    use crate::aero::Circulation;
    use crate::aero::theodorsen::theodorsen;
    use crate::aero::wagner::jones_lift_deficiency;
    use crate::aeroelastic::pk::pk_eigenvalues;
    use crate::aeroelastic::system::tests::hp1;

    /// The p-k flutter point: where the damping of the pitch-branch root crosses zero, by
    /// bisection on U after a march from U = 0.5.
    fn pk_flutter(deficiency: &dyn Fn(f64) -> Complex64) -> (f64, f64) {
        let roots = |u: f64, start: Option<&[Complex64]>| {
            let (structure, strips) = hp1(u, Circulation::Wagner);
            pk_eigenvalues(&structure, &strips, deficiency, start).unwrap()
        };
        let unstable = |r: &[Complex64]| r.iter().any(|s| s.re > 0.0);
        let mut u = 0.5;
        let mut prev = roots(u, None);
        while !unstable(&prev) {
            let next = roots(u + 0.02, Some(&prev));
            if unstable(&next) {
                break;
            }
            prev = next;
            u += 0.02;
        }
        let (mut lo, mut hi, mut at_lo) = (u, u + 0.02, prev);
        while hi - lo > 1e-9 {
            let mid = 0.5 * (lo + hi);
            let r = roots(mid, Some(&at_lo));
            if unstable(&r) {
                hi = mid;
            } else {
                lo = mid;
                at_lo = r;
            }
        }
        let omega = at_lo
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap()
            .im;
        (lo, omega)
    }

    /// Hodges & Pierce problem 5.5 (MODEL.md §6), exact Theodorsen: U/(bω_α) = 2.1839,
    /// ω/ω_α = 0.6490 by the p-k method, within 0.3 %.
    #[test]
    fn hodges_pierce_problem_5_5_theodorsen_pk_flutter() {
        let (u, w) = pk_flutter(&theodorsen);
        eprintln!("Theodorsen p-k flutter: U/(bω_α) = {u:.5}, ω/ω_α = {w:.5}");
        assert!((u / 2.1839 - 1.0).abs() < 0.003, "U_F = {u}");
        assert!((w / 0.6490 - 1.0).abs() < 0.003, "ω_F = {w}");
    }

    /// At zero damping p-k is exact: with Jones's C_J(k) it reproduces the state-space Wagner
    /// onset (2.1704, 0.6443), and with F = 1 the state-space quasi-steady one.
    #[test]
    fn pk_with_jones_function_equals_state_space_wagner_onset() {
        let (u, w) = pk_flutter(&jones_lift_deficiency);
        assert!((u / 2.1704 - 1.0).abs() < 1e-3, "U_F = {u}");
        assert!((w / 0.6443 - 1.0).abs() < 1e-3, "ω_F = {w}");
    }

    #[test]
    fn pk_quasi_steady_equals_state_space_quasi_steady_onset() {
        use crate::aeroelastic::sweep::*;
        use crate::aeroelastic::system::tests::Hp1Problem;
        use crate::control::with_silent_control;
        let settings = SweepSettings {
            values: (0..=60).map(|i| 0.5 + 2.5 * i as f64 / 60.0).collect(),
            models: vec![AeroModel::QuasiSteady],
            damping_threshold: 0.0,
            refine_tolerance: 1e-7,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
            aerodynamic_roots: AerodynamicRoots::default(),
        };
        let result =
            with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::QuasiSteady), &settings, c))
                .unwrap();
        let onset = result
            .crossings
            .iter()
            .find(|c| c.kind == CrossingKind::Onset)
            .unwrap();
        let (u, w) = pk_flutter(&|_| Complex64::new(1.0, 0.0));
        eprintln!(
            "quasi-steady onset: state space {} {}, p-k {u} {w}",
            onset.value, onset.eigenvalue.im
        );
        assert!((onset.value / u - 1.0).abs() < 1e-5);
        assert!((onset.eigenvalue.im / w - 1.0).abs() < 1e-5);
        assert!(
            u < 2.1704,
            "quasi-steady flutter comes earlier than Wagner's"
        );
    }
}

mod dynamics_checks {
    use crate::aero::AeroModel;
    use crate::aeroelastic::sweep::refine::Illinois;
    use std::f64::consts::PI;

    use nalgebra::DMatrix;

    use crate::aero::Circulation;
    use crate::aeroelastic::eigen::eigen_upper_half;
    use crate::aeroelastic::problem::setup::{PointSetup, SweepParameter, SweepProblem};
    use crate::aeroelastic::sweep::*;
    use crate::aeroelastic::system::assemble;
    use crate::aeroelastic::system::tests::{Hp1Problem, hp1, point_setup};
    use crate::control::with_silent_control;

    /// A time-domain integration of ẋ = A·x (RK4) started from the real part of a mode's
    /// eigenvector decays at the eigenvalue's rate: the ratio of successive maxima of q_α gives
    /// σ within 1 %.
    #[test]
    fn time_domain_decay_from_modal_perturbation_matches_eigenvalue() {
        let (structure, strips) = hp1(1.5, Circulation::Wagner);
        let system = assemble(&structure, &strips, 1.0).unwrap();
        let pairs = eigen_upper_half(system.a.as_ref(), 2 * system.mode_count).unwrap();
        let mode = pairs
            .iter()
            .filter(|p| p.value.im > 0.1)
            .max_by(|a, b| a.value.re.total_cmp(&b.value.re))
            .unwrap();
        let n = system.dimension();
        let a = DMatrix::from_fn(n, n, |i, j| system.a[(i, j)]);
        let mut x = nalgebra::DVector::from_fn(n, |i, _| mode.vector[i].re);
        let period = 2.0 * PI / mode.value.im;
        let dt = period / 4000.0;
        let (mut t, mut prev, mut rising) = (0.0, x[1], false);
        let mut peaks: Vec<(f64, f64)> = Vec::new();
        while peaks.len() < 6 {
            let k1 = &a * &x;
            let k2 = &a * (&x + &k1 * (0.5 * dt));
            let k3 = &a * (&x + &k2 * (0.5 * dt));
            let k4 = &a * (&x + &k3 * dt);
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
            t += dt;
            let q = x[1];
            if rising && q < prev {
                peaks.push((t - dt, prev));
            }
            rising = q > prev;
            prev = q;
        }
        let (t0, p0) = peaks[1];
        let (t1, p1) = peaks[5];
        let sigma = (p1.abs() / p0.abs()).ln() / (t1 - t0);
        assert!(
            (sigma / mode.value.re - 1.0).abs() < 0.01,
            "σ from time history {sigma}, eigenvalue {}",
            mode.value.re
        );
    }

    /// Two modes whose frequencies cross as the parameter varies (heave frequency swept through
    /// the pitch frequency, no inertial coupling): tracking by shape keeps each name on its own
    /// branch where sorting by frequency would swap them.
    #[test]
    fn tracking_follows_modes_through_a_frequency_crossing() {
        struct Crossing;
        impl SweepProblem for Crossing {
            fn parameter(&self) -> SweepParameter {
                SweepParameter::Airspeed
            }
            fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError> {
                // value = ω_h/ω_α from 0.5 to 1.5 at an airspeed of 0.01 bω_α, so that the aerodynamic
                // coupling (which would turn the crossing into a veering) is negligible.
                let (mut structure, mut strips) = hp1(0.01, Circulation::Wagner);
                // Elastic axis at mid-chord: no apparent-mass coupling of ḧ and α̈ either.
                strips[0].model.section.elastic_axis_a_h = 0.0;
                structure.mass[(0, 1)] = 0.0;
                structure.mass[(1, 0)] = 0.0;
                structure.stiffness[(0, 0)] = structure.mass[(0, 0)] * value * value;
                structure.modes[0].frequency_rad_s = value;
                Ok(point_setup(structure, strips, value))
            }
        }
        let settings = SweepSettings {
            values: (0..=38).map(|i| 0.5 + i as f64 / 38.0).collect(),
            models: vec![AeroModel::Wagner],
            damping_threshold: -1.0,
            refine_tolerance: 1e-4,
            periodicity_tolerance: 1e-9,
            max_periodicity_iterations: 1,
            identification_steps: 4,
            solver: Solver::default(),
            aerodynamic_roots: AerodynamicRoots::default(),
        };
        let result = with_silent_control(|c| run_sweep(&Crossing, &settings, c)).unwrap();
        let points = &result.models[0].points;
        for p in points {
            let h = p.modes.iter().find(|m| m.name == "h").unwrap();
            let alpha = p.modes.iter().find(|m| m.name == "alpha").unwrap();
            assert!(
                (h.frequency_rad_s() / p.value - 1.0).abs() < 0.08,
                "h follows ω_h at {}",
                p.value
            );
            assert!(
                (alpha.frequency_rad_s() - 1.0).abs() < 0.08,
                "alpha stays near ω_α at {}",
                p.value
            );
            // At the crossing itself the weak aerodynamic coupling mixes the two; away from it
            // each branch keeps its own shape.
            if (p.value - 1.0).abs() > 0.05 {
                assert!(
                    h.modal[0].norm() > 3.0 * h.modal[1].norm(),
                    "h stays heave-dominated at {}",
                    p.value
                );
                assert!(
                    alpha.modal[1].norm() > 3.0 * alpha.modal[0].norm(),
                    "alpha stays pitch at {}",
                    p.value
                );
            }
            assert!(h.confidence > 0.5 && alpha.confidence > 0.5);
        }
        let before = &points[9];
        let after = &points[29];
        let freq = |p: &PointResult, name: &str| {
            p.modes
                .iter()
                .find(|m| m.name == name)
                .unwrap()
                .frequency_rad_s()
        };
        assert!(
            freq(before, "h") < freq(before, "alpha") && freq(after, "h") > freq(after, "alpha"),
            "they do cross"
        );
    }

    /// Onset refinement converges: halving the tolerance down to 1e-7 moves the HP-1 onset by
    /// less than the coarser tolerance, with the expected number of bisections.
    #[test]
    fn onset_refinement_converges() {
        let range = 2.5;
        let run = |tolerance: f64| {
            let settings = SweepSettings {
                values: (0..=25).map(|i| 0.5 + range * i as f64 / 25.0).collect(),
                models: vec![AeroModel::Wagner],
                damping_threshold: 0.0,
                refine_tolerance: tolerance,
                periodicity_tolerance: 1e-9,
                max_periodicity_iterations: 1,
                identification_steps: 4,
                // The bisection's step count is pinned below.
                solver: Solver::Dense,
                aerodynamic_roots: AerodynamicRoots::default(),
            };
            let r =
                with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::Wagner), &settings, c))
                    .unwrap();
            r.crossings
                .into_iter()
                .find(|c| c.kind == CrossingKind::Onset)
                .unwrap()
        };
        let coarse = run(1e-4 * range);
        let fine = run(1e-7 * range);
        assert!(
            (coarse.value - fine.value).abs() < 1e-4 * range,
            "{} vs {}",
            coarse.value,
            fine.value
        );
        assert!(coarse.bracket_width <= 1e-4 * range);
        // Bracket 0.1 halved to 2.5e-4: ceil(log2(400)) = 9 bisections.
        assert_eq!(coarse.bisections, 9);
        assert!((fine.value / 2.1704 - 1.0).abs() < 2e-4);
    }

    /// The fast solver's Illinois refinement of HP-1's Wagner onset
    /// (Hodges & Pierce problem 5.5, U_F ≈ 2.1704 m/s) lands within the refinement tolerance
    /// of the dense solver's bisection, with a bracket narrower than the tolerance, in fewer
    /// steps than bisection's 9.
    #[test]
    fn illinois_refinement_matches_bisection_in_fewer_steps_hp1() {
        let range = 2.5;
        let run = |solver: Solver| {
            let settings = SweepSettings {
                values: (0..=25).map(|i| 0.5 + range * i as f64 / 25.0).collect(),
                models: vec![AeroModel::Wagner],
                damping_threshold: 0.0,
                refine_tolerance: 1e-4 * range,
                periodicity_tolerance: 1e-9,
                max_periodicity_iterations: 1,
                identification_steps: 4,
                solver,
                aerodynamic_roots: AerodynamicRoots::default(),
            };
            let r =
                with_silent_control(|c| run_sweep(&Hp1Problem(Circulation::Wagner), &settings, c))
                    .unwrap();
            r.crossings
                .into_iter()
                .find(|c| c.kind == CrossingKind::Onset)
                .unwrap()
        };
        let (dense, fast) = (run(Solver::Dense), run(Solver::Fast));
        assert!(
            (dense.value - fast.value).abs() <= 1e-4 * range,
            "{} vs {}",
            dense.value,
            fast.value
        );
        assert!(fast.bracket_width <= 1e-4 * range, "{}", fast.bracket_width);
        assert!(fast.bisections < dense.bisections, "{}", fast.bisections);
        assert!(fast.before_value < fast.value);
    }

    /// Illinois on cos x - x (root 0.739085133215160...) from [0, 1]: a bracket below the
    /// tolerance that holds the root, in fewer steps than bisection's ceil(log2(1/1e-6)) = 20.
    #[test]
    fn illinois_closes_its_bracket_around_the_root_of_cos_x_minus_x() {
        let f = |x: f64| x.cos() - x;
        let root = 0.739_085_133_215_160_6;
        let tolerance = 1e-6;
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut s = Illinois::new(lo, f(lo), hi, f(hi)).unwrap();
        let mut steps = 0;
        while hi - lo > tolerance {
            let x = s.next(tolerance);
            assert!(x > lo && x < hi);
            let fx = f(x);
            let lo_side = fx > 0.0;
            s.update(x, fx, lo_side);
            if lo_side {
                lo = x;
            } else {
                hi = x;
            }
            steps += 1;
            assert!(steps < 20, "{lo} {hi}");
        }
        assert!(lo <= root && root <= hi, "[{lo}, {hi}]");
        assert!(steps <= 8, "{steps}");
        // No bracket without a sign change.
        assert!(Illinois::new(0.0, 1.0, 1.0, 2.0).is_none());
    }
}
