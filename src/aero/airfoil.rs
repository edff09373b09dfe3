//! Steady two-dimensional airfoil data (paper §2.1, Table 2: L0 and M0).
//!
//! The steady loads set the trim, the rotor thrust and the local lift slope c_lα that scales the
//! circulatory lift L1 (docs/MODEL.md §2). Either a linear airfoil (lift slope, zero-lift angle,
//! c_m0 about the quarter chord) or a tabulated polar (c_l, c_m against angle of attack,
//! interpolated linearly, slope by central difference of the interpolant).

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use serde::{Deserialize, Serialize};

use crate::validation::Validator;

/// One row of a tabulated polar.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PolarPoint {
    pub alpha_deg: f64,
    pub lift_coefficient: f64,
    /// Moment coefficient about the quarter chord, positive nose-up.
    #[serde(default)]
    pub moment_coefficient: f64,
}

/// Steady airfoil data. The default is the thin airfoil: c_lα = 2π, α0 = 0, c_m0 = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields, default)]
pub struct Airfoil {
    /// c_lα of the linear airfoil [1/rad]; ignored when a polar is given.
    pub lift_slope_per_rad: f64,
    /// Zero-lift angle of attack α0 of the linear airfoil [deg].
    pub zero_lift_angle_deg: f64,
    /// c_m0 about the quarter chord of the linear airfoil, positive nose-up.
    pub moment_coefficient_zero_lift: f64,
    /// Tabulated polar, angles strictly increasing; outside its range the end slopes continue.
    pub polar: Option<Vec<PolarPoint>>,
    /// Profile drag coefficient c_d0, taken constant (lag aerodynamics, crate::aero::strip).
    /// Default [`DEFAULT_PROFILE_DRAG`].
    pub profile_drag_coefficient: f64,
}

/// The default c_d0: 0.01, the customary mean profile drag of a rotor section in hover
/// performance estimates (Johnson, Helicopter Theory, 1980, ch. 2, uses c_d ≈ 0.008-0.012).
pub const DEFAULT_PROFILE_DRAG: f64 = 0.01;

// The bounds the validator enforces; the OpenAPI schema states the same constants
// (src/service/openapi/bounds.rs).
/// Angle of zero lift [deg].
pub const ZERO_LIFT_ANGLE_DEG: RangeInclusive<f64> = -30.0..=30.0;
/// Profile drag coefficient.
pub const PROFILE_DRAG: RangeInclusive<f64> = 0.0..=0.2;
/// Angle of attack of a polar point [deg].
pub const POLAR_ALPHA_DEG: RangeInclusive<f64> = -180.0..=180.0;
/// Points of a polar.
pub const MIN_POLAR_POINTS: usize = 2;

impl Default for Airfoil {
    fn default() -> Self {
        Self {
            lift_slope_per_rad: 2.0 * PI,
            zero_lift_angle_deg: 0.0,
            moment_coefficient_zero_lift: 0.0,
            polar: None,
            profile_drag_coefficient: DEFAULT_PROFILE_DRAG,
        }
    }
}

impl Airfoil {
    pub fn thin() -> Self {
        Self::default()
    }

    pub fn validate(&self, v: &mut Validator) {
        v.positive("lift_slope_per_rad", self.lift_slope_per_rad);
        v.in_range(
            "zero_lift_angle_deg",
            self.zero_lift_angle_deg,
            *ZERO_LIFT_ANGLE_DEG.start(),
            *ZERO_LIFT_ANGLE_DEG.end(),
        );
        v.finite(
            "moment_coefficient_zero_lift",
            self.moment_coefficient_zero_lift,
        );
        v.in_range(
            "profile_drag_coefficient",
            self.profile_drag_coefficient,
            *PROFILE_DRAG.start(),
            *PROFILE_DRAG.end(),
        );
        if let Some(polar) = &self.polar {
            v.at("polar", |v| {
                if polar.len() < MIN_POLAR_POINTS {
                    v.error("", format!("needs at least {MIN_POLAR_POINTS} points"));
                }
                for (i, p) in polar.iter().enumerate() {
                    v.at(i, |v| {
                        v.in_range(
                            "alpha_deg",
                            p.alpha_deg,
                            *POLAR_ALPHA_DEG.start(),
                            *POLAR_ALPHA_DEG.end(),
                        );
                        v.finite("lift_coefficient", p.lift_coefficient);
                        v.finite("moment_coefficient", p.moment_coefficient);
                    });
                    if i > 0 && p.alpha_deg <= polar[i - 1].alpha_deg {
                        v.at(i, |v| v.error("alpha_deg", "angles must increase strictly"));
                    }
                }
            });
        }
    }

    /// The angle of zero lift [rad] (of the polar: the first zero crossing, linearly
    /// interpolated; α0 if the polar never crosses zero).
    pub fn zero_lift_angle_rad(&self) -> f64 {
        if let Some(p) = self.polar.as_deref() {
            for w in p.windows(2) {
                let (a, b) = (w[0], w[1]);
                if a.lift_coefficient <= 0.0
                    && b.lift_coefficient >= 0.0
                    && b.lift_coefficient > a.lift_coefficient
                {
                    let t = -a.lift_coefficient / (b.lift_coefficient - a.lift_coefficient);
                    return (a.alpha_deg + t * (b.alpha_deg - a.alpha_deg)).to_radians();
                }
            }
        }
        self.zero_lift_angle_deg.to_radians()
    }

    /// Steady lift coefficient c_l(α).
    pub fn lift_coefficient(&self, alpha_rad: f64) -> f64 {
        match self.polar.as_deref() {
            Some(p) if p.len() >= 2 => {
                interpolate(p, alpha_rad.to_degrees(), |q| q.lift_coefficient)
            }
            _ => self.lift_slope_per_rad * (alpha_rad - self.zero_lift_angle_deg.to_radians()),
        }
    }

    /// Local lift slope dc_l/dα at α [1/rad], the c_lα of the linearised L1.
    pub fn lift_slope(&self, alpha_rad: f64) -> f64 {
        match self.polar.as_deref() {
            Some(p) if p.len() >= 2 => {
                let a = alpha_rad.to_degrees();
                let i = segment(p, a);
                (p[i + 1].lift_coefficient - p[i].lift_coefficient)
                    / (p[i + 1].alpha_deg - p[i].alpha_deg).to_radians()
            }
            _ => self.lift_slope_per_rad,
        }
    }

    /// Steady moment coefficient about the quarter chord c_m(α), positive nose-up.
    pub fn moment_coefficient(&self, alpha_rad: f64) -> f64 {
        match self.polar.as_deref() {
            Some(p) if p.len() >= 2 => {
                interpolate(p, alpha_rad.to_degrees(), |q| q.moment_coefficient)
            }
            _ => self.moment_coefficient_zero_lift,
        }
    }
}

/// Index of the polar segment used at `alpha_deg` (end segments extrapolate).
fn segment(p: &[PolarPoint], alpha_deg: f64) -> usize {
    p.partition_point(|q| q.alpha_deg <= alpha_deg)
        .clamp(1, p.len() - 1)
        - 1
}

fn interpolate(p: &[PolarPoint], alpha_deg: f64, f: impl Fn(&PolarPoint) -> f64) -> f64 {
    let i = segment(p, alpha_deg);
    let t = (alpha_deg - p[i].alpha_deg) / (p[i + 1].alpha_deg - p[i].alpha_deg);
    f(&p[i]) + t * (f(&p[i + 1]) - f(&p[i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_airfoil_is_two_pi_through_zero() {
        let a = Airfoil::thin();
        assert!((a.lift_coefficient(0.1) - 0.2 * PI).abs() < 1e-14);
        assert_eq!(a.lift_slope(0.3), 2.0 * PI);
    }

    #[test]
    fn polar_interpolates_and_extrapolates_with_end_slopes() {
        let point = |alpha_deg: f64, lift_coefficient: f64| PolarPoint {
            alpha_deg,
            lift_coefficient,
            moment_coefficient: 0.0,
        };
        let a = Airfoil {
            polar: Some(vec![
                point(-10.0, -1.0),
                point(0.0, 0.1),
                point(10.0, 1.2),
                point(16.0, 1.3),
            ]),
            ..Airfoil::thin()
        };
        assert!((a.lift_coefficient(5f64.to_radians()) - 0.65).abs() < 1e-12);
        assert!((a.lift_coefficient(-20f64.to_radians()) + 2.1).abs() < 1e-12);
        let slope = a.lift_slope(3f64.to_radians());
        assert!((slope - 1.1 / 10f64.to_radians()).abs() < 1e-12);
        assert!(
            a.lift_slope(15f64.to_radians()) < slope / 5.0,
            "stall flattens the slope"
        );
    }
}
