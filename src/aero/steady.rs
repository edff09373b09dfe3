//! Steady equilibrium of one strip: the angle of attack that the strip's own inflow leaves
//! (the paper's §3.1 steady state, and the per-strip trim of docs/MODEL.md §5).
//!
//! In hover or axial climb the strip at radius r sees the onset speed U = Ω·r and the axial
//! velocity (λ + λ_c)·ΩR through the disk, so at pitch θ
//!
//! ```text
//!     α_eff = θ - (λ + λ_c)·ΩR/U                       (Eq. 15, steady)
//!     C_T,loc = ∂C_T/∂L' · ½ρU²c·c_l(α_eff)            (Eq. 14)
//!     2λ(|λ| + λ_c) = C_T,loc                          (Eq. 10 with λ̇ = 0, Eq. 12)
//! ```
//!
//! The last line is Eq. 10's momentum balance extended to either sign of thrust
//! (crate::aero::inflow, "Any sign of thrust"): a strip trimmed to zero or negative thrust (low
//! or negative collective, or the washed-out tip of a twisted blade) has λ with the thrust's
//! sign, and in hover the exact mirror image of the positive case. Solved for α_eff by
//! bisection: λ(C_T) is strictly increasing, so the residual α_eff - θ + (λ(α_eff) + λ_c)·ΩR/U
//! increases monotonically wherever c_l does; at the zero-lift angle it is α_0L - α_geo and at
//! α_geo = θ - λ_c·ΩR/U it is λ(α_geo)·ΩR/U, of the opposite sign, so the root lies between the
//! two (the bracket is searched outward from α_geo, which also covers a polar with a falling
//! lift curve).

use super::airfoil::Airfoil;
use super::inflow;

/// The rotor a strip belongs to, as far as its inflow is concerned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripRotor {
    pub blade_count: u32,
    pub rotor_radius_m: f64,
    pub rotor_speed_rad_s: f64,
    pub radius_m: f64,
    pub climb_ratio: f64,
}

impl StripRotor {
    /// ∂C_T,loc/∂L' [m/N].
    pub fn thrust_coefficient_per_lift(&self, density_kg_m3: f64) -> f64 {
        inflow::thrust_coefficient_per_lift(
            self.blade_count,
            self.radius_m,
            density_kg_m3,
            self.rotor_speed_rad_s,
            self.rotor_radius_m,
        )
    }
}

/// The steady state of a strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyStrip {
    pub effective_angle_rad: f64,
    /// λ (0 on a wing).
    pub inflow_ratio: f64,
    /// C_T,loc (0 on a wing).
    pub thrust_coefficient: f64,
    /// Circulatory lift per span L' [N/m].
    pub lift_per_span_n_m: f64,
}

/// Solves the steady strip at pitch `pitch_rad`; `rotor = None` is a wing (α_eff = θ).
pub fn solve_steady_strip(
    pitch_rad: f64,
    onset_speed_m_s: f64,
    semichord_m: f64,
    airfoil: &Airfoil,
    density_kg_m3: f64,
    rotor: Option<&StripRotor>,
) -> Result<SteadyStrip, String> {
    let dynamic_pressure_chord = 0.5 * density_kg_m3 * onset_speed_m_s.powi(2) * 2.0 * semichord_m;
    let Some(rotor) = rotor else {
        return Ok(SteadyStrip {
            effective_angle_rad: pitch_rad,
            inflow_ratio: 0.0,
            thrust_coefficient: 0.0,
            lift_per_span_n_m: dynamic_pressure_chord * airfoil.lift_coefficient(pitch_rad),
        });
    };
    let speed_ratio = rotor.rotor_speed_rad_s * rotor.rotor_radius_m / onset_speed_m_s;
    let dct_dl = rotor.thrust_coefficient_per_lift(density_kg_m3);
    let thrust = |alpha: f64| dct_dl * dynamic_pressure_chord * airfoil.lift_coefficient(alpha);
    let steady_state = |alpha: f64| {
        let ct = thrust(alpha);
        SteadyStrip {
            effective_angle_rad: alpha,
            inflow_ratio: inflow::steady_inflow(ct, rotor.climb_ratio),
            thrust_coefficient: ct,
            lift_per_span_n_m: dynamic_pressure_chord * airfoil.lift_coefficient(alpha),
        }
    };
    let residual = |alpha: f64| {
        let lambda = inflow::steady_inflow(thrust(alpha), rotor.climb_ratio);
        alpha - pitch_rad + (lambda + rotor.climb_ratio) * speed_ratio
    };
    // The geometric angle: the trim's angle if the strip had no induced inflow.
    let alpha_geo = pitch_rad - rotor.climb_ratio * speed_ratio;
    let at_geo = residual(alpha_geo);
    if at_geo == 0.0 {
        return Ok(steady_state(alpha_geo));
    }
    // Step away from α_geo against the residual's sign until it changes.
    let step = if at_geo > 0.0 { -0.05 } else { 0.05 };
    let mut far = alpha_geo;
    let mut found = false;
    for _ in 0..64 {
        far += step;
        if (residual(far) > 0.0) != (at_geo > 0.0) {
            found = true;
            break;
        }
    }
    if !found {
        return Err(format!(
            "no steady inflow found for the strip at r = {} m",
            rotor.radius_m
        ));
    }
    // Invariant: residual(lo) <= 0 < residual(hi) (up to a root exactly at `far`).
    let (mut lo, mut hi) = if at_geo > 0.0 {
        (far, alpha_geo)
    } else {
        (alpha_geo, far)
    };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    Ok(steady_state(0.5 * (lo + hi)))
}

/// Incremental lift deficiency of a small pitch change about a steady strip, from the
/// linearised inflow (δC_T = (4|λ0| + 2λ_c)·δλ): 1/(1 + g/(4|λ0| + 2λ_c)) with the lift-feedback
/// gain g = ΩR·∂C_T/∂L'·½ρUc·c_lα. docs/MODEL.md §3: larger than the secant ratio (0.56
/// against 0.39 for Table 3's N_b = 4). At zero thrust in hover the momentum term vanishes and
/// the whole increment of lift is cancelled by its own inflow (0), the limit of Eq. 10.
pub fn incremental_lift_deficiency(
    steady: &SteadyStrip,
    onset_speed_m_s: f64,
    semichord_m: f64,
    airfoil: &Airfoil,
    density_kg_m3: f64,
    rotor: &StripRotor,
) -> f64 {
    let slope = airfoil.lift_slope(steady.effective_angle_rad);
    let lift_per_angle = 0.5 * density_kg_m3 * onset_speed_m_s.powi(2) * 2.0 * semichord_m * slope;
    let damping = 4.0 * steady.inflow_ratio.abs() + 2.0 * rotor.climb_ratio;
    let gain = rotor.rotor_speed_rad_s * rotor.rotor_radius_m / onset_speed_m_s
        * rotor.thrust_coefficient_per_lift(density_kg_m3)
        * lift_per_angle;
    if damping + gain == 0.0 {
        // No lift slope and no momentum damping: nothing drives or resists the inflow.
        return 1.0;
    }
    damping / (damping + gain)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::super::loewy::miller;
    use super::*;

    fn table3_rotor(blade_count: u32) -> StripRotor {
        StripRotor {
            blade_count,
            rotor_radius_m: 1.0,
            rotor_speed_rad_s: 62.83,
            radius_m: 1.0,
            climb_ratio: 0.0,
        }
    }

    /// docs/MODEL.md §3: the steady secant ratio α_eff/θ is Miller's C at the resulting C_T,0.
    #[test]
    fn steady_secant_ratio_is_miller_at_its_own_thrust() {
        for nb in 1..=4 {
            let rotor = table3_rotor(nb);
            let theta = 6f64.to_radians();
            let s = solve_steady_strip(theta, 62.83, 0.05, &Airfoil::thin(), 1.225, Some(&rotor))
                .unwrap();
            let c = s.effective_angle_rad / theta;
            assert!(
                (c - miller(nb, 0.05, 1.0, s.thrust_coefficient)).abs() < 1e-9,
                "N_b = {nb}"
            );
        }
    }

    /// docs/MODEL.md §3: the incremental deficiency for N_b = 4 at Table 3's C_T,0 is about 0.56.
    #[test]
    fn incremental_lift_deficiency_table3_nb4() {
        let rotor = table3_rotor(4);
        // θ giving C_T,0 = 0.008263: α_eff = C_T/(N_b·b/R), θ = α_eff/C_Miller.
        let alpha = 0.008263 / 0.2;
        let theta = alpha / miller(4, 0.05, 1.0, 0.008263);
        let s =
            solve_steady_strip(theta, 62.83, 0.05, &Airfoil::thin(), 1.225, Some(&rotor)).unwrap();
        assert!((s.thrust_coefficient - 0.008263).abs() < 1e-9);
        let c = incremental_lift_deficiency(&s, 62.83, 0.05, &Airfoil::thin(), 1.225, &rotor);
        let lambda = (0.008263f64 / 2.0).sqrt();
        assert!((c - 1.0 / (1.0 + 0.2 / (4.0 * lambda))).abs() < 1e-9);
        assert!((c - 0.5625).abs() < 1e-3, "{c}");
    }

    /// Closed form of the hover trim of a thin-airfoil strip (docs/MODEL.md §3): with
    /// C_T = G·α_eff (G = ∂C_T/∂L'·½ρU²c·2π), α_eff = θ - λ·ΩR/U and 2λ|λ| = C_T, the inflow
    /// λ = x solves 2x|x|/G + x·ΩR/U = θ, so x = sgn(θ)·(G/4)·(-ΩR/U + √((ΩR/U)² + 8|θ|/G)).
    /// At negative pitch the strip trims to the mirror image of the positive one, at zero pitch
    /// to zero thrust and zero inflow.
    #[test]
    fn hover_trim_of_negative_zero_and_positive_pitch_matches_the_momentum_closed_form() {
        let rotor = StripRotor {
            radius_m: 0.7,
            ..table3_rotor(4)
        };
        let (u, b, rho) = (62.83 * 0.7, 0.05, 1.225);
        let g = rotor.thrust_coefficient_per_lift(rho) * 0.5 * rho * u * u * 2.0 * b * 2.0 * PI;
        let speed_ratio = 62.83 / u;
        let mut previous: Option<f64> = None;
        for theta_deg in [-6.0, -2.0, -0.01, 0.0, 0.01, 2.0, 6.0] {
            let theta: f64 = f64::to_radians(theta_deg);
            let s = solve_steady_strip(theta, u, b, &Airfoil::thin(), rho, Some(&rotor)).unwrap();
            let x = theta.signum()
                * g
                * 0.25
                * (-speed_ratio + (speed_ratio * speed_ratio + 8.0 * theta.abs() / g).sqrt());
            let x = if theta == 0.0 { 0.0 } else { x };
            assert!(
                (s.inflow_ratio - x).abs() < 1e-12,
                "θ {theta_deg}°: λ {}",
                s.inflow_ratio
            );
            assert!(
                (s.thrust_coefficient - 2.0 * x * x.abs()).abs() < 1e-13,
                "θ {theta_deg}°"
            );
            assert!((s.effective_angle_rad - (theta - x * speed_ratio)).abs() < 1e-12);
            assert_eq!(s.thrust_coefficient.signum(), s.inflow_ratio.signum());
            if let Some(p) = previous {
                assert!(s.effective_angle_rad > p, "α_eff increases with θ");
            }
            previous = Some(s.effective_angle_rad);
        }
        let up = solve_steady_strip(0.05, u, b, &Airfoil::thin(), rho, Some(&rotor)).unwrap();
        let down = solve_steady_strip(-0.05, u, b, &Airfoil::thin(), rho, Some(&rotor)).unwrap();
        assert!((up.inflow_ratio + down.inflow_ratio).abs() < 1e-15);
        assert!((up.thrust_coefficient + down.thrust_coefficient).abs() < 1e-15);
    }

    /// A cambered airfoil (zero-lift angle -2°) at θ = -2° has zero lift: the trim is the
    /// zero-lift angle with λ = 0; below it the thrust and inflow are negative, in climb too,
    /// and the trim satisfies α_eff = θ - (λ + λ_c)·ΩR/U with 2λ(|λ| + λ_c) = C_T.
    #[test]
    fn trim_at_and_below_zero_lift_with_climb_satisfies_the_momentum_balance() {
        let airfoil = Airfoil {
            zero_lift_angle_deg: -2.0,
            ..Airfoil::thin()
        };
        for climb in [0.0, 0.03] {
            let rotor = StripRotor {
                climb_ratio: climb,
                ..table3_rotor(4)
            };
            let speed_ratio = 1.0;
            // θ at which α_geo = θ - λ_c·ΩR/U is the zero-lift angle: zero thrust.
            let theta0 = (-2f64).to_radians() + climb * speed_ratio;
            let zero =
                solve_steady_strip(theta0, 62.83, 0.05, &airfoil, 1.225, Some(&rotor)).unwrap();
            assert!(zero.thrust_coefficient.abs() < 1e-14, "{zero:?}");
            assert!(zero.inflow_ratio.abs() < 1e-12, "{zero:?}");
            for dtheta in [-0.5f64, -3.0] {
                let theta = theta0 + dtheta.to_radians();
                let s =
                    solve_steady_strip(theta, 62.83, 0.05, &airfoil, 1.225, Some(&rotor)).unwrap();
                assert!(s.thrust_coefficient < 0.0 && s.inflow_ratio < 0.0, "{s:?}");
                let balance = 2.0 * s.inflow_ratio * (s.inflow_ratio.abs() + climb);
                assert!((balance - s.thrust_coefficient).abs() < 1e-15, "{s:?}");
                let alpha = theta - (s.inflow_ratio + climb) * speed_ratio;
                assert!((s.effective_angle_rad - alpha).abs() < 1e-12, "{s:?}");
                let ct = rotor.thrust_coefficient_per_lift(1.225)
                    * 0.5
                    * 1.225
                    * 62.83f64.powi(2)
                    * 0.1
                    * airfoil.lift_coefficient(s.effective_angle_rad);
                assert!((ct - s.thrust_coefficient).abs() < 1e-15);
            }
        }
    }

    /// At zero thrust in hover the momentum term has no damping, so all of an increment of lift
    /// is cancelled by its own inflow in the steady state: the incremental deficiency is 0.
    #[test]
    fn incremental_lift_deficiency_at_zero_hover_thrust_is_zero() {
        let rotor = table3_rotor(4);
        let s =
            solve_steady_strip(0.0, 62.83, 0.05, &Airfoil::thin(), 1.225, Some(&rotor)).unwrap();
        assert_eq!(s.thrust_coefficient, 0.0);
        let c = incremental_lift_deficiency(&s, 62.83, 0.05, &Airfoil::thin(), 1.225, &rotor);
        assert_eq!(c, 0.0);
    }
}
