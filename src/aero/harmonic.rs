//! Harmonic response of a strip, exact from its linear state space (paper §2.2 Figure 5 and
//! §3.2 Figure 12), and the frequency-domain references it is compared with.
//!
//! For a harmonic motion u = û·e^(iωt) the steady periodic loads are ŷ = G(iω)·û with
//! G(s) = C(sI - A)⁻¹B + D of [`super::strip::StripStateSpace`]. For Wagner++ the strip is
//! built with P = cos(2πω/(N_bΩ)) at the forcing frequency (Eq. 11, docs/MODEL.md §3).
//!
//! The references replace the lag of the circulation by an exact function:
//!
//! ```text
//!     L  = πρb²(ḧ + Uα̇ - baα̈) + q·F·w
//!     M  = πρb²[baḧ - Ub(1/2 - a)α̇ - b²(1/8 + a²)α̈] + (1/2 + a)b·q·F·w
//! ```
//!
//! with q = (c_lα/2)ρUc, w the geometric 3/4-chord downwash and F Theodorsen's C(k) (a wing)
//! or Loewy's C'(k, h, m) (a rotor strip). The circulatory lift is normalised by q·ŵ, the
//! quasi-steady circulatory lift of the same motion, so that it is the model's effective lift
//! deficiency function, directly comparable with C(k) and C'(k, h, m). Total lift is normalised
//! by q·U·α̂ for pitch and q·ω·ĥ for plunge, the moment by that times b.

use std::f64::consts::PI;

use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::strip::{LoadComponents, StripModel, input, output};

/// Which motion oscillates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum HarmonicMotion {
    /// α = α̂·e^(iωt) about the elastic axis.
    Pitch,
    /// h = ĥ·e^(iωt), positive down.
    Plunge,
}

impl HarmonicMotion {
    /// Motion input û for unit amplitude at ω.
    pub fn input(self, omega_rad_s: f64) -> [Complex64; 6] {
        let iw = Complex64::new(0.0, omega_rad_s);
        let zero = Complex64::new(0.0, 0.0);
        let mut u = [zero; 6];
        let (x, xd, xdd) = match self {
            Self::Pitch => (input::ALPHA, input::ALPHA_DOT, input::ALPHA_DDOT),
            Self::Plunge => (input::H, input::H_DOT, input::H_DDOT),
        };
        u[x] = Complex64::new(1.0, 0.0);
        u[xd] = iw;
        u[xdd] = iw * iw;
        u
    }
}

/// Complex amplitudes of the loads, normalised as in the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicLoads {
    pub circulatory_lift: Complex64,
    pub lift: Complex64,
    pub moment: Complex64,
}

/// (q·ŵ, lift scale, moment scale) for unit motion at ω.
fn normalisation(
    strip: &StripModel,
    motion: HarmonicMotion,
    omega_rad_s: f64,
) -> (Complex64, f64, f64) {
    let s = &strip.section;
    let q = 0.5 * s.lift_slope_per_rad * s.density_kg_m3 * s.airspeed_m_s * 2.0 * s.semichord_m;
    let m = motion.input(omega_rad_s);
    let w = s.airspeed_m_s * m[input::ALPHA]
        + m[input::H_DOT]
        + s.semichord_m * (0.5 - s.elastic_axis_a_h) * m[input::ALPHA_DOT];
    let lift = match motion {
        HarmonicMotion::Pitch => q * s.airspeed_m_s,
        HarmonicMotion::Plunge => q * omega_rad_s,
    };
    (q * w, lift, lift * s.semichord_m)
}

/// The strip's loads for unit harmonic motion at ω > 0; `None` at a pole of the strip.
pub fn strip_response(
    strip: &StripModel,
    motion: HarmonicMotion,
    omega_rad_s: f64,
) -> Option<HarmonicLoads> {
    let g = strip
        .state_space()
        .transfer(Complex64::new(0.0, omega_rad_s))?;
    let u = motion.input(omega_rad_s);
    let row = |r: usize| (0..6).map(|j| g[(r, j)] * u[j]).sum::<Complex64>();
    let (nc, nl, nm) = normalisation(strip, motion, omega_rad_s);
    Some(HarmonicLoads {
        circulatory_lift: row(output::CIRCULATORY_LIFT) / nc,
        lift: row(output::LIFT) / nl,
        moment: row(output::MOMENT) / nm,
    })
}

/// The reference loads with the exact lift deficiency function `deficiency` (C(k) or C'),
/// using the strip's geometry, flow and load switches.
pub fn reference_response(
    strip: &StripModel,
    motion: HarmonicMotion,
    omega_rad_s: f64,
    deficiency: Complex64,
) -> HarmonicLoads {
    let s = &strip.section;
    let (b, a, u, rho) = (
        s.semichord_m,
        s.elastic_axis_a_h,
        s.airspeed_m_s,
        s.density_kg_m3,
    );
    let q = 0.5 * s.lift_slope_per_rad * rho * u * 2.0 * b;
    let m = motion.input(omega_rad_s);
    let (h_dot, h_ddot) = (m[input::H_DOT], m[input::H_DDOT]);
    let (alpha, alpha_dot, alpha_ddot) =
        (m[input::ALPHA], m[input::ALPHA_DOT], m[input::ALPHA_DDOT]);
    let w = u * alpha + h_dot + b * (0.5 - a) * alpha_dot;
    let l1 = q * deficiency * w;
    let rho_pi_b2 = rho * PI * b * b;
    let l2 = rho_pi_b2 * (h_ddot - a * b * alpha_ddot);
    let l3 = rho_pi_b2 * u * alpha_dot;
    let ma = -rho_pi_b2 * b * b / 8.0 * alpha_ddot;
    let on = |f: bool| if f { 1.0 } else { 0.0 };
    let LoadComponents {
        l1: s1,
        l2: s2,
        l3: s3,
        ma: s4,
        ..
    } = strip.loads;
    let lift = l1 * on(s1) + l2 * on(s2) + l3 * on(s3);
    let moment = (0.5 + a) * b * l1 * on(s1) + a * b * l2 * on(s2) - (0.5 - a) * b * l3 * on(s3)
        + ma * on(s4);
    let (nc, nl, nm) = normalisation(strip, motion, omega_rad_s);
    HarmonicLoads {
        circulatory_lift: l1 / nc,
        lift: lift / nl,
        moment: moment / nm,
    }
}

#[cfg(test)]
mod tests {
    use super::super::strip::{Circulation, StripInflow, StripSection};
    use super::super::theodorsen::theodorsen;
    use super::super::wagner::jones_lift_deficiency;
    use super::*;

    fn rotor_strip(periodicity_factor: f64) -> StripModel {
        StripModel {
            section: StripSection {
                semichord_m: 0.05,
                elastic_axis_a_h: 0.0,
                airspeed_m_s: 62.83,
                density_kg_m3: 1.225,
                lift_slope_per_rad: 2.0 * PI,
            },
            circulation: Circulation::Wagner,
            inflow: Some(StripInflow {
                blade_count: 4,
                rotor_radius_m: 1.0,
                rotor_speed_rad_s: 62.83,
                radius_m: 1.0,
                trim_inflow: (0.008263f64 / 2.0).sqrt(),
                climb_ratio: 0.0,
                periodicity_factor,
            }),
            loads: LoadComponents::default(),
            lag: None,
        }
    }

    /// Integrates ẋ = Ax + Bu(t) with RK4 for a harmonic input until periodic, and returns the
    /// complex amplitude of output `row` by Fourier projection over the last whole cycles.
    fn time_domain_amplitude(
        strip: &StripModel,
        motion: HarmonicMotion,
        omega: f64,
        row: usize,
    ) -> Complex64 {
        let ss = strip.state_space();
        let n = ss.n_states;
        let u_hat = motion.input(omega);
        let u_at = |t: f64| -> [f64; 6] {
            let e = Complex64::from_polar(1.0, omega * t);
            std::array::from_fn(|j| (u_hat[j] * e).re)
        };
        let rhs = |x: &[f64; 3], t: f64| -> [f64; 3] {
            let u = u_at(t);
            std::array::from_fn(|i| {
                if i >= n {
                    return 0.0;
                }
                (0..n).map(|k| ss.a[(i, k)] * x[k]).sum::<f64>()
                    + (0..6).map(|j| ss.b[(i, j)] * u[j]).sum::<f64>()
            })
        };
        let period = 2.0 * PI / omega;
        let slowest = (0..n)
            .map(|i| ss.a[(i, i)].abs())
            .fold(f64::INFINITY, f64::min);
        let settle_cycles = ((30.0 / slowest) / period).ceil().max(20.0);
        let steps_per_cycle = 2000;
        let dt = period / steps_per_cycle as f64;
        let (mut x, mut t) = ([0.0; 3], 0.0);
        let total_cycles = settle_cycles as usize + 4;
        let mut acc = Complex64::new(0.0, 0.0);
        for cycle in 0..total_cycles {
            for _ in 0..steps_per_cycle {
                if cycle >= total_cycles - 4 {
                    let u = u_at(t);
                    let y = (0..n).map(|k| ss.c[(row, k)] * x[k]).sum::<f64>()
                        + (0..6).map(|j| ss.d[(row, j)] * u[j]).sum::<f64>();
                    acc += y * Complex64::from_polar(1.0, -omega * t) * dt;
                }
                let k1 = rhs(&x, t);
                let k2 = rhs(
                    &std::array::from_fn(|i| x[i] + 0.5 * dt * k1[i]),
                    t + 0.5 * dt,
                );
                let k3 = rhs(
                    &std::array::from_fn(|i| x[i] + 0.5 * dt * k2[i]),
                    t + 0.5 * dt,
                );
                let k4 = rhs(&std::array::from_fn(|i| x[i] + dt * k3[i]), t + dt);
                for i in 0..3 {
                    x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                t += dt;
            }
        }
        acc * 2.0 / (4.0 * period)
    }

    /// The exact frequency response equals a time-domain integration run to periodic steady
    /// state, for Wagner+ and Wagner++ strips in pitch and plunge, at several per-rev points.
    #[test]
    fn frequency_response_equals_time_domain_periodic_steady_state() {
        let omega_rotor = 62.83;
        for per_rev in [0.5, 2.0, 4.5] {
            let omega = per_rev * omega_rotor;
            for p in [
                1.0,
                super::super::inflow::periodicity_factor(omega, 4, omega_rotor),
            ] {
                let strip = rotor_strip(p);
                for motion in [HarmonicMotion::Pitch, HarmonicMotion::Plunge] {
                    let exact = strip_response(&strip, motion, omega).unwrap();
                    let (_, nl, nm) = normalisation(&strip, motion, omega);
                    let lift = time_domain_amplitude(&strip, motion, omega, output::LIFT) / nl;
                    let moment = time_domain_amplitude(&strip, motion, omega, output::MOMENT) / nm;
                    assert!(
                        (lift - exact.lift).norm() < 1e-5 * exact.lift.norm(),
                        "{per_rev}/rev {motion:?}"
                    );
                    assert!((moment - exact.moment).norm() < 1e-5 * exact.moment.norm().max(1e-3));
                }
            }
        }
    }

    /// On a wing, the Wagner strip's circulatory entry is C_J(k), and the Theodorsen reference's
    /// is C(k) exactly.
    #[test]
    fn wing_entries_are_jones_and_theodorsen_functions() {
        let mut strip = rotor_strip(1.0);
        strip.inflow = None;
        for k in [0.05, 0.2, 0.8] {
            let omega = k * 62.83 / 0.05;
            let r = strip_response(&strip, HarmonicMotion::Pitch, omega).unwrap();
            assert!((r.circulatory_lift - jones_lift_deficiency(k)).norm() < 1e-12);
            let t = reference_response(&strip, HarmonicMotion::Pitch, omega, theodorsen(k));
            assert!((t.circulatory_lift - theodorsen(k)).norm() < 1e-12);
        }
    }
}
