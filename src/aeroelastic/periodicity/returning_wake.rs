//! Each mode's returning-wake iteration under Loewy's exact wake model (docs/MODEL.md §3.6b;
//! crate::aeroelastic::sweep::phases), at every inter-blade phase index, on both solvers.
//!
//! Every strip's circulatory lift is corrected by ΔC(ω) = C'(k, h, m_n) − C_J(k), exact at the
//! mode's own damped frequency ω (crate::aero::strip::ReturningWake, a feed-through). ω is
//! iterated per mode until Im s(ω) = ω, by the secant on r(ω) = Im s(ω) − ω started by one
//! fixed-point step ([`FrequencySecant`]): near an integer m_n, where Loewy's W is large and C'
//! turns quickly with ω, the fixed-point sequence ω ← Im s(ω) oscillates (measured on
//! 7ad-like's L2 at n = 2, ν ≈ 2.18: not converged in 25 steps); the secant converges
//! superlinearly. Where the iteration has no fixed point at all (a branch that ends at a wake
//! resonance), the onset is not read from it: crate::aeroelastic::flutter_equation solves the
//! flutter equation itself.
//!
//! - **Dense** ([`track_returning_wake`]): each step re-solves the whole eigenproblem of the
//!   corrected system A(ω) and joins the mode among all its roots.
//! - **Fast** ([`track_returning_wake_fast`]): each step solves T(s; ω)·q = 0, the reduced
//!   problem of the corrected strips (crate::aeroelastic::reduced; the correction is
//!   feed-through, so it enters each strip's D(s) alone), by Newton from the mode's current
//!   root. The steps follow the same secant sequence as the dense path's, so the two agree to
//!   Newton's accuracy (tests/physics/fast_returning_wake.rs). A mode's result is accepted under the
//!   checks of crate::aeroelastic::periodicity::fast (jump bound, full-system residual, the join's
//!   confidence, no two modes on one root); a mode failing any is re-done densely and counted
//!   as a fallback.
//!
//! Both read the aerodynamic lag roots where the correction vanishes (ω = 0, Wagner's system
//! at this index) from one dense solve per point, which also gives each mode's start vector;
//! under the fast solver that solve is Wagner's own, found already done when the sweep solves
//! Wagner (crate::aeroelastic::problem::solution_cache). Why it is not certified instead:
//! docs/MODEL.md §5.9.

use nalgebra::DMatrix;

use num_complex::Complex64;

use super::newton::{JUMP_BOUND, accepted, counted_newton_root, counted_newton_value, settled};
use crate::aero::AeroModel;
use crate::aero::loewy::wake_spacing;
use crate::aero::strip::ReturningWake;
use crate::aeroelastic::classification::Root;
use crate::aeroelastic::problem::setup::{PointSetup, RotorContext};
use crate::aeroelastic::problem::solution::{Solution, SolveCounts, solve_system};
use crate::aeroelastic::problem::solve::solve_shared;
use crate::aeroelastic::reduced::{NewtonOptions, ReducedSystem, system_norm_frobenius};
use crate::aeroelastic::system::{AeroStrip, assemble_with_wake};
use crate::aeroelastic::tracking::{
    PeriodicityIteration, TrackContext, TrackedMode, all_roots, join, reference_scale, tracked,
};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Relative change of ω within which the fast path reuses the residual check's ‖A‖_F.
const NORM_REUSE: f64 = 0.05;

/// Whether `model` at `setup` carries the returning wake of the preceding blades as a
/// per-mode Loewy correction: Loewy's model on a rotor, at every index (module documentation).
pub fn has_returning_wake(setup: &PointSetup, model: AeroModel) -> bool {
    model.has_returning_wake() && setup.rotor.is_some()
}

/// Loewy's frequency ratio of index n, m_n = (ν − n)/N_b with ν = ω/Ω, the motion's own
/// frequency (C' is exact there and nowhere else, so `periodicity.frequency`, a setting of
/// Wagner++'s real factor, does not apply): e^{i2πm_n} is the phase by which the preceding
/// blade's wake lags the motion.
pub fn loewy_frequency_ratio(rotor: &RotorContext, frequency_rad_s: f64) -> f64 {
    let nu = frequency_rad_s / rotor.rotor_speed_rad_s;
    (nu - rotor.blade_phase as f64) / rotor.blade_count as f64
}

/// cos(2πm_n) at ω: the real part of the returning wake's phase, reported as each mode's
/// factor under Loewy's model (the value Wagner++'s P_n would take at the mode's frequency).
pub fn loewy_phase_factor(rotor: &RotorContext, frequency_rad_s: f64) -> f64 {
    (2.0 * std::f64::consts::PI * loewy_frequency_ratio(rotor, frequency_rad_s)).cos()
}

/// Each strip's returning-wake correction at ω for `model` at the index of `setup`
/// ([`has_returning_wake`]; empty otherwise): ΔC = C'(k, h_s, m_n) − C_J(k), k = ωb/U,
/// h_s = 2π|λ0 + λ_c|R/(N_b·b) from the strip's trim inflow (crate::aero::loewy::wake_spacing).
pub fn returning_wake(
    setup: &PointSetup,
    model: AeroModel,
    frequency_rad_s: f64,
) -> Vec<Option<ReturningWake>> {
    let Some(rotor) = setup.rotor.filter(|_| has_returning_wake(setup, model)) else {
        return Vec::new();
    };
    let m = loewy_frequency_ratio(&rotor, frequency_rad_s);
    setup
        .strips
        .iter()
        .map(|s| {
            let f = s.inflow?;
            let h = wake_spacing(
                f.trim_inflow + f.climb_ratio,
                f.rotor_radius_m,
                f.blade_count,
                s.section.semichord_m,
            );
            ReturningWake::loewy(model.circulation(), &s.section, frequency_rad_s, h, m)
        })
        .collect()
}

/// The secant iteration on r(ω) = Im s(ω) − ω of one mode, started by a fixed-point step.
#[derive(Debug, Clone, Copy)]
pub struct FrequencySecant {
    omega: f64,
    last: Option<(f64, f64)>,
}

impl FrequencySecant {
    pub fn new(frequency_rad_s: f64) -> Self {
        Self {
            omega: frequency_rad_s,
            last: None,
        }
    }

    /// The frequency to solve at next [rad/s].
    pub fn frequency_rad_s(&self) -> f64 {
        self.omega
    }

    /// Takes Im s of the solve at [`Self::frequency_rad_s`]; true when it changed the frequency
    /// by at most `tolerance` (relative, floor `s_ref`), otherwise moves to the next frequency.
    /// A secant step that leaves the positive frequencies or jumps further than twice the
    /// fixed-point step is not trusted: the fixed-point step is taken instead.
    pub fn advance(&mut self, solved_frequency_rad_s: f64, tolerance: f64, s_ref: f64) -> bool {
        let (omega, new_omega) = (self.omega, solved_frequency_rad_s);
        if (new_omega - omega).abs() <= tolerance * new_omega.abs().max(s_ref) {
            return true;
        }
        let residual = new_omega - omega;
        let next = match self.last {
            Some((w0, r0)) if (residual - r0).abs() > 0.0 => {
                omega - residual * (omega - w0) / (residual - r0)
            }
            _ => new_omega,
        };
        self.last = Some((omega, residual));
        self.omega = if next > 0.0 && (next - omega).abs() <= 2.0 * residual.abs() {
            next
        } else {
            new_omega
        };
        false
    }
}

/// The system of `setup` for `model` with the returning wake at ω, solved densely.
pub fn solve_with_wake(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    frequency_rad_s: f64,
) -> Result<Solution, AnalysisError> {
    let wake = returning_wake(setup, model, frequency_rad_s);
    let system = assemble_with_wake(&setup.structure, &setup.strips_for(model, 1.0), &wake, 1.0)?;
    solve_system(&system, basis)
}

fn rotor_of(setup: &PointSetup) -> Result<RotorContext, AnalysisError> {
    setup
        .rotor
        .ok_or_else(|| AnalysisError::numerical("a returning wake needs a rotor"))
}

/// Tracks `previous` into the system of `setup` for Loewy's model by dense
/// re-solves (module documentation): each mode reports cos 2πm_n at the frequency of its last solve,
/// the iterations and whether they converged. The aerodynamic lag roots are read at ω = 0,
/// where the correction vanishes: in Wagner's system. The arguments are those of a
/// [`TrackContext`] (tests/physics/fast_returning_wake.rs calls it so).
pub fn track_returning_wake(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    previous: &[TrackedMode],
    tolerance: f64,
    max_iterations: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let ctx = TrackContext::new(setup, basis, model, tolerance, max_iterations, control);
    track_modes_dense(&ctx, previous)
}

/// [`track_returning_wake`] of a [`TrackContext`].
pub(crate) fn track_modes_dense(
    ctx: &TrackContext,
    previous: &[TrackedMode],
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let TrackContext {
        setup,
        basis,
        model,
        control,
        ..
    } = *ctx;
    let mut counts = SolveCounts::default();
    let mut modes = Vec::with_capacity(previous.len());
    for k in 0..previous.len() {
        let (mode, dense) = mode_iteration(ctx, previous, k)?;
        counts.dense += dense;
        modes.push(mode);
    }
    control.checkpoint()?;
    let (at_zero, cost) = solve_shared(setup, basis, model, 1.0)?;
    counts += cost;
    let roots = all_roots(&at_zero, &join(previous, &at_zero, reference_scale(setup)));
    Ok((modes, roots, counts))
}

/// Mode `k`'s wake iteration by dense re-solves, and the solves it took.
fn mode_iteration(
    ctx: &TrackContext,
    previous: &[TrackedMode],
    k: usize,
) -> Result<(TrackedMode, usize), AnalysisError> {
    let TrackContext {
        setup,
        basis,
        model,
        tolerance,
        max_iterations,
        control,
    } = *ctx;
    let rotor = rotor_of(setup)?;
    let s_ref = reference_scale(setup);
    let prev = &previous[k];
    let mut secant = FrequencySecant::new(prev.frequency_rad_s());
    let mut result = None;
    let mut solves = 0;
    for iteration in 1..=max_iterations.max(1) {
        control.checkpoint()?;
        let omega = secant.frequency_rad_s();
        let solution = solve_with_wake(setup, basis, model, omega)?;
        solves += 1;
        let (j, confidence) = join(previous, &solution, s_ref)[k];
        let converged = secant.advance(solution.pairs[j].value.im, tolerance, s_ref);
        result = Some(TrackedMode {
            periodicity: Some(PeriodicityIteration {
                factor: loewy_phase_factor(&rotor, omega),
                iterations: iteration,
                converged,
            }),
            ..tracked(prev, &solution, j, confidence)
        });
        if converged {
            break;
        }
    }
    result
        .map(|m| (m, solves))
        .ok_or_else(|| AnalysisError::numerical("no wake iteration ran"))
}

/// [`track_returning_wake`] with each step by Newton on the reduced problem (module
/// documentation): the same result to Newton's accuracy, one dense solve per point (the
/// aerodynamic roots at ω = 0) and the modes' fallbacks.
pub fn track_returning_wake_fast(
    setup: &PointSetup,
    basis: &DMatrix<f64>,
    model: AeroModel,
    previous: &[TrackedMode],
    tolerance: f64,
    max_iterations: usize,
    control: &RunControl,
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let ctx = TrackContext::new(setup, basis, model, tolerance, max_iterations, control);
    track_modes_fast(&ctx, previous)
}

/// [`track_returning_wake_fast`] of a [`TrackContext`].
pub(crate) fn track_modes_fast(
    ctx: &TrackContext,
    previous: &[TrackedMode],
) -> Result<(Vec<TrackedMode>, Vec<Root>, SolveCounts), AnalysisError> {
    let TrackContext {
        setup,
        model,
        tolerance,
        control,
        ..
    } = *ctx;
    let rotor = rotor_of(setup)?;
    let s_ref = reference_scale(setup);
    let mut counts = SolveCounts::default();
    control.checkpoint()?;
    let (at_zero, cost) = solve_shared(setup, ctx.basis, model, 1.0)?;
    counts += cost;
    let joins = join(previous, &at_zero, s_ref);
    let roots = all_roots(&at_zero, &joins);
    let strips = setup.strips_for(model, 1.0);
    let mut modes: Vec<Option<TrackedMode>> = Vec::with_capacity(previous.len());
    for (k, prev) in previous.iter().enumerate() {
        control.checkpoint()?;
        let start = at_zero.modal[joins[k].0].clone();
        modes.push(newton_mode(ctx, &rotor, &strips, prev, start, &mut counts)?);
    }
    let out = settled(modes, s_ref, tolerance, &mut counts, |k| {
        mode_iteration(ctx, previous, k)
    })?;
    Ok((out, roots, counts))
}

/// Mode `prev`'s wake iteration by Newton on T(s; ω) (the secant sequence of
/// [`FrequencySecant`], each step's eigenvalue alone, the last one's vectors and full residual),
/// started at the previous point's eigenvalue and the modal vector `start`: the mode when it
/// passes the fast path's checks (crate::aeroelastic::periodicity::newton::accepted), `None`
/// otherwise. Its Newton solves and LUs are added to `counts`.
fn newton_mode(
    ctx: &TrackContext,
    rotor: &RotorContext,
    strips: &[AeroStrip],
    prev: &TrackedMode,
    start: Vec<Complex64>,
    counts: &mut SolveCounts,
) -> Result<Option<TrackedMode>, AnalysisError> {
    let TrackContext {
        setup,
        basis,
        model,
        tolerance,
        max_iterations,
        ..
    } = *ctx;
    let s_ref = reference_scale(setup);
    let n = setup.structure.mode_count();
    let mut secant = FrequencySecant::new(prev.frequency_rad_s());
    let mut s = prev.eigenvalue;
    let mut q = start;
    let mut norm: Option<(f64, f64)> = None;
    let mut found = None;
    let mut last = None;
    let options = NewtonOptions {
        max_distance: Some(JUMP_BOUND * prev.eigenvalue.norm().max(s_ref)),
        ..NewtonOptions::default()
    };
    for iteration in 1..=max_iterations.max(1) {
        let omega = secant.frequency_rad_s();
        let wake = returning_wake(setup, model, omega);
        let sys = ReducedSystem::with_wake(&setup.structure, strips, &wake, 1.0)?;
        // The residual check's scale ‖A‖_F, recomputed when ω has moved by more than
        // NORM_REUSE (relative) from where it was taken: between nearby frequencies the
        // correction moves it little and the check is relative at 1e-10, but near Loewy's
        // wake resonance C' turns quickly with ω. A norm that cannot be computed sends the
        // mode to the dense fallback.
        let scale = match norm {
            Some((at, v)) if (omega - at).abs() <= NORM_REUSE * at.abs() => v,
            _ => match system_norm_frobenius(&sys) {
                Ok(v) => norm.insert((omega, v)).1,
                Err(_) => return Ok(None),
            },
        };
        // The eigenvalue alone at each frequency; the last one's vectors and full residual
        // are checked below.
        let Some((value, modal)) = counted_newton_value(&sys, s, &q, &options, counts) else {
            return Ok(None);
        };
        s = value;
        q = modal;
        let converged = secant.advance(s.im, tolerance, s_ref);
        found = Some((loewy_phase_factor(rotor, omega), iteration, converged));
        last = Some((sys, scale));
        if converged {
            break;
        }
    }
    // The accepted root: its full vectors and the full system's residual at the wake of its
    // last frequency, from where the iteration ended.
    let (Some((factor, iterations, converged)), Some((sys, scale))) = (found, last) else {
        return Ok(None);
    };
    let Some(root) = counted_newton_root(&sys, s, q, &options, scale, counts) else {
        return Ok(None);
    };
    let periodicity = PeriodicityIteration {
        factor,
        iterations,
        converged,
    };
    Ok(accepted(
        prev,
        root.value,
        &root.vector,
        n,
        basis,
        s_ref,
        periodicity,
    ))
}
