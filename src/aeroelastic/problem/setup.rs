//! What one sweep point needs before an aerodynamic model is chosen: the structure at that
//! rotor speed (or airspeed) and the trimmed strips. The trim is steady and so shared by every
//! aerodynamic model of a sweep; only the strips' unsteady parts differ between models.

use std::sync::Arc;

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::solution_cache::SolutionCache;
use crate::aero::inflow::blade_phase_periodicity_factor;
use crate::aero::strip::LagAerodynamics;
use crate::aero::{AeroModel, LoadComponents, StripInflow, StripModel, StripSection};
use crate::aeroelastic::classification::neutral_bound;
use crate::aeroelastic::system::AeroStrip;
use crate::error::AnalysisError;
use crate::structure::{ModalModel, StationMotion};

/// The sweep parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SweepParameter {
    /// Rotor speed Ω [rad/s], with the nominal speed that per-cent values refer to.
    RotorSpeed { nominal_rad_s: f64 },
    /// Airspeed U of a typical section or wing [m/s].
    Airspeed,
}

impl SweepParameter {
    pub fn name(&self) -> &'static str {
        match self {
            Self::RotorSpeed { .. } => "rotor_speed",
            Self::Airspeed => "airspeed",
        }
    }
}

/// A strip after trim, before the aerodynamic model is chosen.
#[derive(Debug, Clone)]
pub struct TrimmedStrip {
    pub radius_m: f64,
    pub width_m: f64,
    pub motion: StationMotion,
    /// Geometry, onset speed and the lift slope at the trim angle of attack.
    pub section: StripSection,
    /// Inflow about the trim (periodicity factor 1); `None` off a rotor.
    pub inflow: Option<StripInflow>,
    /// The trim of the lag aerodynamics (applied when the loads switch it on).
    pub lag: Option<LagAerodynamics>,
    /// Trim effective angle of attack [rad] and local thrust coefficient, for reporting.
    pub trim_angle_rad: f64,
    pub thrust_coefficient: f64,
}

/// The rotor, as far as the periodicity factor and the uniform inflow are concerned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorContext {
    pub blade_count: u32,
    pub rotor_speed_rad_s: f64,
    /// Inter-blade phase index n (0 … N_b−1) of the motion analysed: blade k moves with the
    /// phase 2πnk/N_b (crate::aeroelastic::sweep::phases).
    pub blade_phase: u32,
    /// Which frequency the periodicity factor is read at.
    pub periodicity_frequency: PeriodicityFrequency,
}

/// The two readings of the paper's periodicity factor (docs/MODEL.md §3.6a).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum PeriodicityFrequency {
    /// At each mode's own damped frequency, iterated to self-consistency (the default).
    #[default]
    Mode,
    /// At the trim, ω = 0: P_n = cos(2πn/N_b), one factor for every mode.
    Trim,
}

impl RotorContext {
    /// The periodicity factor of index n, P_n = cos(2π(ν − n)/N_b) with ν = ω/Ω, ν = 0 when
    /// read at the trim (crate::aero::inflow::blade_phase_periodicity_factor).
    pub fn periodicity_factor(&self, frequency_rad_s: f64) -> f64 {
        let omega = match self.periodicity_frequency {
            PeriodicityFrequency::Mode => frequency_rad_s,
            PeriodicityFrequency::Trim => 0.0,
        };
        blade_phase_periodicity_factor(
            omega,
            self.blade_count,
            self.rotor_speed_rad_s,
            self.blade_phase,
        )
    }

    /// Whether the motion drives the disk's uniform inflow: only the collective index n = 0
    /// (the other indices' thrust perturbations sum to zero over the blades).
    pub fn drives_uniform_inflow(&self) -> bool {
        self.blade_phase == 0
    }
}

/// One sweep point, ready for any aerodynamic model.
#[derive(Debug, Clone)]
pub struct PointSetup {
    pub value: f64,
    pub structure: ModalModel,
    pub strips: Vec<TrimmedStrip>,
    pub rotor: Option<RotorContext>,
    pub loads: LoadComponents,
    /// Length that converts pitch into a displacement for shape comparisons [m].
    pub pitch_length_m: f64,
    /// Rotor thrust coefficient summed over the strips (rotor only).
    pub thrust_coefficient: Option<f64>,
    /// The dense solutions this point shares with the other results of its sweep that
    /// assemble the same system (the fast solver's; crate::aeroelastic::problem::solution_cache).
    /// `None`: every solve is its own.
    pub shared_solutions: Option<Arc<SolutionCache>>,
}

impl PointSetup {
    /// N, the order of the first-order system for `model`: 2·modes and every strip's states.
    pub fn system_dimension(&self, model: AeroModel) -> usize {
        2 * self.structure.mode_count()
            + self
                .strips_for(model, 1.0)
                .iter()
                .map(|s| s.model.state_space().n_states)
                .sum::<usize>()
    }

    /// The aerodynamic strips for `model`, with wake periodicity factor `periodicity_factor`
    /// (used by Wagner++ only). A rotor's inter-blade phase index n ≠ 0 does not drive the
    /// uniform inflow: its strips carry no inflow state under any model.
    pub fn strips_for(&self, model: AeroModel, periodicity_factor: f64) -> Vec<AeroStrip> {
        self.strips
            .iter()
            .map(|s| AeroStrip {
                radius_m: s.radius_m,
                width_m: s.width_m,
                motion: s.motion.clone(),
                model: StripModel {
                    section: s.section,
                    circulation: model.circulation(),
                    inflow: s
                        .inflow
                        .filter(|_| {
                            model.has_inflow()
                                && self.rotor.is_none_or(|r| r.drives_uniform_inflow())
                        })
                        .map(|f| StripInflow {
                            periodicity_factor: if model.has_periodicity() {
                                periodicity_factor
                            } else {
                                1.0
                            },
                            ..f
                        }),
                    loads: self.loads,
                    lag: s.lag,
                },
            })
            .collect()
    }

    /// The neutral bound σ_0 of this point [1/s]
    /// ([`crate::aeroelastic::classification::neutral_bound`]).
    pub fn neutral_bound(&self) -> f64 {
        neutral_bound(
            &self.structure,
            self.rotor.map_or(0.0, |r| r.rotor_speed_rad_s),
        )
    }

    /// Physical shape basis: rows flap, pitch·ℓ and lag at every station, columns modes.
    pub fn shape_basis(&self) -> DMatrix<f64> {
        let s = &self.structure.stations;
        let n = self.structure.mode_count();
        let mut basis = DMatrix::zeros(3 * s.len(), n);
        for (k, st) in s.iter().enumerate() {
            for i in 0..n {
                basis[(3 * k, i)] = st.flap_m[i];
                basis[(3 * k + 1, i)] = st.pitch_rad[i] * self.pitch_length_m;
                basis[(3 * k + 2, i)] = st.lag_m[i];
            }
        }
        basis
    }
}

/// Builds the point setup at each sweep value.
pub trait SweepProblem: Sync {
    fn parameter(&self) -> SweepParameter;
    fn setup_at(&self, value: f64) -> Result<PointSetup, AnalysisError>;
}
