//! What the aerodynamic strips need from a blade definition, whatever its kind: the spanwise
//! extent of the lifting surface and, at any radius, the section's geometry and airfoil.

use serde::Serialize;

use crate::aero::Airfoil;

/// Spanwise extent of the aerodynamic surface [m from the rotation axis].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, utoipa::ToSchema)]
pub struct AerodynamicSpan {
    /// Root cut-out: the inboard end of the lifting surface.
    pub root_radius_m: f64,
    /// Blade tip.
    pub tip_radius_m: f64,
}

impl AerodynamicSpan {
    pub fn length_m(&self) -> f64 {
        self.tip_radius_m - self.root_radius_m
    }
}

/// Aerodynamic section at one radius (MODEL.md §1 conventions).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct SectionGeometry {
    pub radius_m: f64,
    pub chord_m: f64,
    /// b = c/2.
    pub semichord_m: f64,
    /// Built-in twist of the section, positive nose-up, radians (collective pitch not included).
    pub twist_rad: f64,
    /// a_h: elastic axis position aft of mid-chord in semichords (a_h = 2·x_ea/c − 1).
    pub elastic_axis_a_h: f64,
    pub airfoil: Airfoil,
}

/// Linear interpolation in a table with strictly increasing abscissae, clamped at the ends.
pub(crate) fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    debug_assert_eq!(xs.len(), ys.len());
    let n = xs.len();
    if n == 1 || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let upper = xs.partition_point(|&p| p <= x).clamp(1, n - 1);
    let (x0, x1) = (xs[upper - 1], xs[upper]);
    let t = (x - x0) / (x1 - x0);
    ys[upper - 1] + t * (ys[upper] - ys[upper - 1])
}

/// Index of the table entry nearest to `x` (ties go inboard).
pub(crate) fn nearest(xs: &[f64], x: f64) -> usize {
    let mut best = 0;
    for (i, &p) in xs.iter().enumerate() {
        if (p - x).abs() < (xs[best] - x).abs() {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_and_clamped() {
        let xs = [1.0, 2.0, 4.0];
        let ys = [0.0, 1.0, 5.0];
        assert_eq!(interpolate(&xs, &ys, 3.0), 3.0);
        assert_eq!(interpolate(&xs, &ys, 0.0), 0.0);
        assert_eq!(interpolate(&xs, &ys, 9.0), 5.0);
        assert_eq!(nearest(&xs, 2.9), 1);
        assert_eq!(nearest(&xs, 3.0), 1);
        assert_eq!(nearest(&xs, 3.1), 2);
    }
}
