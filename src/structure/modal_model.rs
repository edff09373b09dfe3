//! The one thing every blade definition produces: linear structural dynamics in modal
//! coordinates at one rotor speed, and the modes' motion at any spanwise station.
//!
//! In modal coordinates q (one per retained mode) the blade obeys
//!
//! ```text
//!     M q̈ + G q̇ + K q = Φᵀ f
//! ```
//!
//! with M the generalized mass, G structural damping plus the Coriolis (gyroscopic) coupling of
//! the rotating frame, K elastic plus centrifugal stiffness, all at `rotor_speed_rad_s`. The
//! aeroelastic assembly (crate::aeroelastic) evaluates each aerodynamic strip's heave and pitch
//! from [`ModalModel::motion_at`] and projects the strip's lift and moment back with the same
//! shapes (virtual work), so the only contract between structure and aerodynamics is this file.
//!
//! Sign conventions of the shapes (per unit modal coordinate), at the section's elastic axis:
//! - `flap_m`: out-of-plane displacement, positive in the thrust (lift) direction, i.e. up. The
//!   aerodynamic plunge of MODEL.md §1 (positive down) is its negative.
//! - `pitch_rad`: aerodynamic pitch of the section about the local span axis, positive nose-up;
//!   it contains elastic torsion and, on a swept or drooped reference line, the pitch that
//!   bending slope produces there.
//! - `lag_m`: in-plane displacement, positive in the direction of rotation (lead).

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// The dominant content of a mode, as fractions of its modal kinetic energy (they sum to 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModeContent {
    pub flap: f64,
    pub lag: f64,
    pub torsion: f64,
}

/// Family of a mode by its dominant content.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ModeFamily {
    Flap,
    Lag,
    Torsion,
    /// A rigid-body or section degree of freedom with a name of its own (typical section h, α).
    Other,
}

/// One retained mode.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModeInfo {
    /// F1, F2, … L1, … T1, … by dominant content (numbered in frequency order per family);
    /// for a typical section "h" and "alpha".
    pub name: String,
    pub family: ModeFamily,
    /// Natural frequency at this rotor speed without Coriolis coupling and damping [rad/s].
    pub frequency_rad_s: f64,
    pub content: ModeContent,
}

/// Motion of every mode at one spanwise station, per unit modal coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct StationMotion {
    pub radius_m: f64,
    pub flap_m: Vec<f64>,
    pub pitch_rad: Vec<f64>,
    pub lag_m: Vec<f64>,
}

/// Linear structural dynamics of a blade (or section) in modal coordinates.
#[derive(Debug, Clone)]
pub struct ModalModel {
    pub rotor_speed_rad_s: f64,
    pub modes: Vec<ModeInfo>,
    pub mass: DMatrix<f64>,
    pub damping: DMatrix<f64>,
    pub stiffness: DMatrix<f64>,
    /// Mode shapes sampled at increasing radii; [`ModalModel::motion_at`] interpolates them.
    pub stations: Vec<StationMotion>,
}

impl ModalModel {
    pub fn mode_count(&self) -> usize {
        self.modes.len()
    }

    /// Shapes at `radius_m`, linearly interpolated between the sampled stations (clamped to the
    /// sampled range). The sampling is fine (every finite-element node), so linear interpolation
    /// is within the discretisation error of the beam itself.
    pub fn motion_at(&self, radius_m: f64) -> StationMotion {
        let s = &self.stations;
        let n = s[0].flap_m.len();
        if s.len() == 1 || radius_m <= s[0].radius_m {
            return StationMotion {
                radius_m,
                ..s[0].clone()
            };
        }
        let last = s.len() - 1;
        if radius_m >= s[last].radius_m {
            return StationMotion {
                radius_m,
                ..s[last].clone()
            };
        }
        let upper = s.partition_point(|p| p.radius_m <= radius_m).min(last);
        let (p0, p1) = (&s[upper - 1], &s[upper]);
        let t = (radius_m - p0.radius_m) / (p1.radius_m - p0.radius_m);
        let lerp = |a: &[f64], b: &[f64]| (0..n).map(|i| a[i] + t * (b[i] - a[i])).collect();
        StationMotion {
            radius_m,
            flap_m: lerp(&p0.flap_m, &p1.flap_m),
            pitch_rad: lerp(&p0.pitch_rad, &p1.pitch_rad),
            lag_m: lerp(&p0.lag_m, &p1.lag_m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn motion_is_interpolated_linearly_and_clamped() {
        let station = |r: f64, f: f64| StationMotion {
            radius_m: r,
            flap_m: vec![f],
            pitch_rad: vec![2.0 * f],
            lag_m: vec![0.0],
        };
        let model = ModalModel {
            rotor_speed_rad_s: 0.0,
            modes: vec![],
            mass: DMatrix::identity(1, 1),
            damping: DMatrix::zeros(1, 1),
            stiffness: DMatrix::identity(1, 1),
            stations: vec![station(1.0, 0.0), station(2.0, 1.0), station(4.0, 3.0)],
        };
        let m = model.motion_at(3.0);
        assert!((m.flap_m[0] - 2.0).abs() < 1e-12);
        assert!((m.pitch_rad[0] - 4.0).abs() < 1e-12);
        assert_eq!(model.motion_at(9.0).flap_m[0], 3.0);
        assert_eq!(model.motion_at(0.0).flap_m[0], 0.0);
    }
}
