//! Time-domain response of one strip to a prescribed pitch history, with the nonlinear
//! Carpenter-Fridovich inflow (paper §3.1, Figure 11 and Table 3).
//!
//! States: the Jones states x1, x2 (Wagner models) and the strip's inflow ratio λ (models with
//! inflow). With θ(t) the pitch about the elastic axis and U the onset speed:
//!
//! ```text
//!     w      = U·θ + b(1/2 - a_h)·θ̇ - (λ + λ_c)·ΩR                     (Eq. 15)
//!     ẋj     = -bj·ν·xj + w,   w_eff = (1 - A1 - A2)·w + Σ Aj·bj·ν·xj    (Eq. 2)
//!     α_eff  = w_eff / U,      L1 = ½ρU²c·c_l(α_eff)                    (Eq. 1 with airfoil data)
//!     λ̇      = (Ω/0.849)·(C_T,loc - 2λ(|λ| + λ_c)), C_T,loc = ∂C_T/∂L'·L1 (Eqs. 10, 14)
//!     L2     = -ρπb²·a_h·b·θ̈,   L3 = ρπb²·U·θ̇,   Ma = -ρπb⁴/8·θ̈       (Eqs. 4-6, h = 0)
//!     M      = (1/2 + a_h)·b·L1 + a_h·b·L2 - (1/2 - a_h)·b·L3 + Ma + ½ρU²c²·c_m(α_eff)
//! ```
//!
//! Models without inflow keep λ at its initial steady value (the paper's case 1 has no rotor
//! inflow dynamics). The run starts from the steady state at the initial pitch and integrates
//! with classical fourth-order Runge-Kutta at a step far below the fastest time constant.
//! The pitch follows a smooth cosine ramp over `ramp_time_s`; a zero ramp is an ideal step,
//! whose impulsive apparent-mass lift at t = 0 is not representable and is left out.

use std::f64::consts::PI;

use super::airfoil::Airfoil;
use super::inflow;
use super::model::AeroModel;
use super::steady::{SteadyStrip, StripRotor, solve_steady_strip};
use super::strip::LoadComponents;
use super::wagner::{A1, A2, B1, B2};

/// Time steps between two questions to the caller's stop condition (about 10 ms of marching).
pub const STOP_CHECK_STEPS: usize = 1 << 16;

/// The most RK4 steps one simulation takes (measured at 3.8 s, crate::analysis::cost).
pub const MAX_TIME_STEPS: f64 = 2e7;
/// A strip and its pitch history.
#[derive(Debug, Clone)]
pub struct PitchStepCase {
    pub semichord_m: f64,
    pub elastic_axis_a_h: f64,
    pub airfoil: Airfoil,
    pub onset_speed_m_s: f64,
    pub density_kg_m3: f64,
    pub rotor: Option<StripRotor>,
    pub model: AeroModel,
    pub loads: LoadComponents,
    pub initial_pitch_rad: f64,
    pub pitch_step_rad: f64,
    pub ramp_time_s: f64,
    /// Simulated time; `None` chooses enough for both the Wagner and the inflow transients.
    pub duration_s: Option<f64>,
    pub output_samples: usize,
}

/// One output sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchStepSample {
    pub time_s: f64,
    pub pitch_rad: f64,
    pub effective_angle_rad: f64,
    pub circulatory_lift_n_m: f64,
    pub total_lift_n_m: f64,
    pub moment_n: f64,
    pub inflow_ratio: f64,
    pub thrust_coefficient: f64,
}

/// The time grid of a march ([`PitchStepCase::time_grid`]).
#[derive(Debug, Clone)]
pub struct TimeGrid {
    pub initial: SteadyStrip,
    pub final_steady: SteadyStrip,
    pub duration_s: f64,
    pub time_step_s: f64,
    pub steps: usize,
}

/// Why a march has no time grid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeGridError {
    /// A steady state before or after the step was not found.
    #[error("{0}")]
    Steady(String),
    /// The duration needs more than [`MAX_TIME_STEPS`] steps.
    #[error(
        "{steps_needed:.3e} time steps of {time_step_s:.3e} s needed for {duration_s:.3e} s, \
         more than the {MAX_TIME_STEPS:.0e} allowed (a step is at most 5 % of the time the flow \
         takes to cross the semichord); shorten duration_s to at most {:.3e} s",
        MAX_TIME_STEPS * time_step_s
    )]
    TooManySteps {
        steps_needed: f64,
        time_step_s: f64,
        duration_s: f64,
    },
}

/// The simulated history and the steady states before and after the step.
#[derive(Debug, Clone)]
pub struct PitchStepResponse {
    pub initial: SteadyStrip,
    pub final_steady: SteadyStrip,
    pub samples: Vec<PitchStepSample>,
    pub duration_s: f64,
    pub time_step_s: f64,
}

impl PitchStepCase {
    fn pitch(&self, t: f64) -> (f64, f64, f64) {
        let (theta0, d) = (self.initial_pitch_rad, self.pitch_step_rad);
        let tr = self.ramp_time_s;
        if tr <= 0.0 || t >= tr {
            return (theta0 + d, 0.0, 0.0);
        }
        let phase = PI * t / tr;
        (
            theta0 + 0.5 * d * (1.0 - phase.cos()),
            0.5 * d * PI / tr * phase.sin(),
            0.5 * d * (PI / tr).powi(2) * phase.cos(),
        )
    }

    fn steady(&self, pitch_rad: f64) -> Result<SteadyStrip, String> {
        solve_steady_strip(
            pitch_rad,
            self.onset_speed_m_s,
            self.semichord_m,
            &self.airfoil,
            self.density_kg_m3,
            self.rotor.as_ref(),
        )
    }

    /// The march's time grid and the steady states it runs between: the duration (given, or
    /// long enough for both the Wagner and the inflow transients), the step (at most 5 % of the
    /// time the flow takes to cross the semichord, and fine enough for the inflow pole and the
    /// ramp), and their count, at most [`MAX_TIME_STEPS`]. Cheap (two steady solves): the
    /// validator asks it before a simulation is accepted.
    pub fn time_grid(&self) -> Result<TimeGrid, TimeGridError> {
        let initial = self
            .steady(self.initial_pitch_rad)
            .map_err(TimeGridError::Steady)?;
        let final_steady = self
            .steady(self.initial_pitch_rad + self.pitch_step_rad)
            .map_err(TimeGridError::Steady)?;
        let (b, u) = (self.semichord_m, self.onset_speed_m_s);
        let has_inflow = self.model.has_inflow() && self.rotor.is_some();

        let inflow_rate_scale = self
            .rotor
            .map(|r| {
                inflow::linearised_pole(
                    // The faster end of the step: the pole grows with |λ| (either sign of thrust).
                    final_steady
                        .inflow_ratio
                        .abs()
                        .max(initial.inflow_ratio.abs()),
                    r.climb_ratio,
                    r.rotor_speed_rad_s,
                )
                .abs()
            })
            .filter(|_| has_inflow)
            .unwrap_or(0.0);
        let duration = self.duration_s.unwrap_or_else(|| {
            let wagner_time = 200.0 * b / u;
            let inflow_time = if inflow_rate_scale > 0.0 {
                12.0 / inflow_rate_scale
            } else {
                0.0
            };
            wagner_time.max(inflow_time).max(2.0 * self.ramp_time_s)
        });
        let mut dt = 0.05 * b / u;
        if inflow_rate_scale > 0.0 {
            dt = dt.min(0.01 / inflow_rate_scale);
        }
        if self.ramp_time_s > 0.0 {
            dt = dt.min(self.ramp_time_s / 200.0);
        }
        // counted as a real number: a tiny semichord over a fast rotor needs more steps than a
        // usize holds, and the cast would saturate into a meaningless count
        let steps_needed = (duration / dt).ceil().max(1.0);
        if steps_needed.is_nan() || steps_needed > MAX_TIME_STEPS {
            return Err(TimeGridError::TooManySteps {
                steps_needed,
                time_step_s: dt,
                duration_s: duration,
            });
        }
        let steps = steps_needed as usize;
        Ok(TimeGrid {
            initial,
            final_steady,
            duration_s: duration,
            time_step_s: duration / steps as f64,
            steps,
        })
    }

    /// Runs the simulation.
    pub fn simulate(&self) -> Result<PitchStepResponse, String> {
        self.simulate_until(&|| false)
    }

    /// [`Self::simulate`], abandoned with an error as soon as `stop` answers true (asked every
    /// [`STOP_CHECK_STEPS`] time steps: a long march, up to 2·10⁷ steps, stays cancellable).
    pub fn simulate_until(&self, stop: &dyn Fn() -> bool) -> Result<PitchStepResponse, String> {
        let TimeGrid {
            initial,
            final_steady,
            duration_s: duration,
            time_step_s: dt,
            steps,
        } = self.time_grid().map_err(|e| e.to_string())?;
        let (b, u) = (self.semichord_m, self.onset_speed_m_s);
        let nu = u / b;
        let has_inflow = self.model.has_inflow() && self.rotor.is_some();
        let wagner = self.model.circulation() == super::strip::Circulation::Wagner;

        let (speed_ratio, climb, dct_dl, omega) = match &self.rotor {
            Some(r) => (
                r.rotor_speed_rad_s * r.rotor_radius_m / u,
                r.climb_ratio,
                r.thrust_coefficient_per_lift(self.density_kg_m3),
                r.rotor_speed_rad_s,
            ),
            None => (0.0, 0.0, 0.0, 0.0),
        };
        let q_chord = 0.5 * self.density_kg_m3 * u * u * 2.0 * b;
        let frozen_lambda = initial.inflow_ratio;

        // state: [x1, x2, λ]
        let downwash = |s: &[f64; 3], t: f64| {
            let (theta, theta_dot, _) = self.pitch(t);
            let lambda = if has_inflow { s[2] } else { frozen_lambda };
            u * theta + b * (0.5 - self.elastic_axis_a_h) * theta_dot
                - (lambda + climb) * speed_ratio * u
        };
        let effective = |s: &[f64; 3], w: f64| {
            if wagner {
                (1.0 - A1 - A2) * w + A1 * B1 * nu * s[0] + A2 * B2 * nu * s[1]
            } else {
                w
            }
        };
        let rhs = |s: &[f64; 3], t: f64| -> [f64; 3] {
            let w = downwash(s, t);
            let alpha_eff = effective(s, w) / u;
            let ct = dct_dl * q_chord * self.airfoil.lift_coefficient(alpha_eff);
            [
                if wagner { -B1 * nu * s[0] + w } else { 0.0 },
                if wagner { -B2 * nu * s[1] + w } else { 0.0 },
                if has_inflow {
                    inflow::inflow_rate(s[2], ct, omega, climb)
                } else {
                    0.0
                },
            ]
        };
        let sample = |s: &[f64; 3], t: f64| {
            let (theta, theta_dot, theta_ddot) = self.pitch(t);
            let w = downwash(s, t);
            let alpha_eff = effective(s, w) / u;
            let l1 = q_chord * self.airfoil.lift_coefficient(alpha_eff);
            let rho_pi_b2 = self.density_kg_m3 * PI * b * b;
            let a = self.elastic_axis_a_h;
            let l2 = -rho_pi_b2 * a * b * theta_ddot;
            let l3 = rho_pi_b2 * u * theta_dot;
            let ma = -rho_pi_b2 * b * b / 8.0 * theta_ddot;
            let on = |f: bool| if f { 1.0 } else { 0.0 };
            let sw = &self.loads;
            let (l1o, l2o, l3o, mao) = (
                on(sw.l1) * l1,
                on(sw.l2) * l2,
                on(sw.l3) * l3,
                on(sw.ma) * ma,
            );
            let m0 = q_chord * 2.0 * b * self.airfoil.moment_coefficient(alpha_eff);
            PitchStepSample {
                time_s: t,
                pitch_rad: theta,
                effective_angle_rad: alpha_eff,
                circulatory_lift_n_m: l1,
                total_lift_n_m: l1o + l2o + l3o,
                moment_n: (0.5 + a) * b * l1o + a * b * l2o - (0.5 - a) * b * l3o
                    + mao
                    + on(sw.l1) * m0,
                inflow_ratio: if has_inflow { s[2] } else { frozen_lambda },
                thrust_coefficient: dct_dl * l1,
            }
        };

        let w0 = u * self.initial_pitch_rad - (initial.inflow_ratio + climb) * speed_ratio * u;
        let mut s = [w0 / (B1 * nu), w0 / (B2 * nu), initial.inflow_ratio];
        let samples_wanted = self.output_samples.max(2);
        let mut samples = Vec::with_capacity(samples_wanted);
        let mut next_sample = 0usize;
        for step in 0..=steps {
            if step % STOP_CHECK_STEPS == 0 && stop() {
                return Err(format!("stopped at time step {step} of {steps}"));
            }
            let t = step as f64 * dt;
            while next_sample < samples_wanted
                && (next_sample as f64) * duration / ((samples_wanted - 1) as f64) <= t + 0.5 * dt
            {
                samples.push(sample(&s, t));
                next_sample += 1;
            }
            if step == steps {
                break;
            }
            let add = |a: &[f64; 3], k: &[f64; 3], h: f64| {
                [a[0] + h * k[0], a[1] + h * k[1], a[2] + h * k[2]]
            };
            let k1 = rhs(&s, t);
            let k2 = rhs(&add(&s, &k1, 0.5 * dt), t + 0.5 * dt);
            let k3 = rhs(&add(&s, &k2, 0.5 * dt), t + 0.5 * dt);
            let k4 = rhs(&add(&s, &k3, dt), t + dt);
            for i in 0..3 {
                s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if !s.iter().all(|v| v.is_finite()) {
                return Err(format!("the time integration diverged at t = {t} s"));
            }
        }
        Ok(PitchStepResponse {
            initial,
            final_steady,
            samples,
            duration_s: duration,
            time_step_s: dt,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::wagner::wagner_function;
    use super::*;

    fn case(model: AeroModel, rotor: Option<StripRotor>) -> PitchStepCase {
        PitchStepCase {
            semichord_m: 0.05,
            elastic_axis_a_h: -0.5,
            airfoil: Airfoil::thin(),
            onset_speed_m_s: 62.83,
            density_kg_m3: 1.225,
            rotor,
            model,
            loads: LoadComponents::default(),
            initial_pitch_rad: 0.0,
            pitch_step_rad: 6f64.to_radians(),
            ramp_time_s: 0.0,
            duration_s: None,
            output_samples: 801,
        }
    }

    /// Paper Figure 11, the wing: a pitch step about the quarter chord follows Wagner's function
    /// (Eq. 2) and reaches the commanded pitch.
    #[test]
    fn wing_pitch_step_follows_wagner_function_figure11() {
        let r = case(AeroModel::Wagner, None).simulate().unwrap();
        let theta = 6f64.to_radians();
        for s in &r.samples {
            let tau = 62.83 * s.time_s / 0.05;
            assert!(
                (s.effective_angle_rad / theta - wagner_function(tau)).abs() < 1e-6,
                "τ = {tau}"
            );
        }
        let last = r.samples.last().unwrap();
        assert!((last.effective_angle_rad / theta - 1.0).abs() < 1e-3);
    }

    /// Paper Figure 11, the rotor strip: inflow builds up and lowers α_eff to the steady
    /// secant ratio; the time history ends there.
    #[test]
    fn rotor_pitch_step_settles_at_steady_state() {
        let rotor = StripRotor {
            blade_count: 2,
            rotor_radius_m: 1.0,
            rotor_speed_rad_s: 62.83,
            radius_m: 1.0,
            climb_ratio: 0.0,
        };
        let r = case(AeroModel::WagnerInflow, Some(rotor))
            .simulate()
            .unwrap();
        let last = r.samples.last().unwrap();
        let rel = last.effective_angle_rad / r.final_steady.effective_angle_rad - 1.0;
        assert!(
            rel.abs() < 1e-4,
            "end of history off the steady state by {rel}"
        );
        assert!((last.thrust_coefficient / r.final_steady.thrust_coefficient - 1.0).abs() < 1e-4);
        let peak = r
            .samples
            .iter()
            .map(|s| s.effective_angle_rad)
            .fold(f64::MIN, f64::max);
        assert!(
            peak > 1.2 * r.final_steady.effective_angle_rad,
            "Wagner rise precedes the inflow"
        );
    }
}
