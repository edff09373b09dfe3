//! The `"modal"` blade definition: modes from the user's own finite-element program.
//!
//! Per mode: a generalized mass m_i, a frequency law in rotor speed, optional damping, and the
//! shape (flap, pitch, lag — the signs of [`crate::structure::modal_model`]) at the stations.
//! The frequency law is either Southwell's, ω² = ω₀² + K_s Ω², or a table of frequencies at
//! several rotor speeds, interpolated linearly in (Ω², ω²) — exact for a mode that follows
//! Southwell's law, and extrapolated with the end segments. The shapes do not change with
//! rotor speed. With `coriolis_matrix_per_rad_s` (C, skew-symmetric, modal) the Coriolis
//! coupling Ω·C is added to the modal damping matrix; without it the modes are uncoupled
//! except through the aerodynamics.
//!
//! A modal definition carries no mass distribution, so a mode's content (for its name and
//! report) is estimated from its shape: ∫flap², ∫lag², ∫(b·pitch)² (b the local semichord);
//! give `family` or `name` when you know better.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::aero::Airfoil;
use crate::error::AnalysisError;
use crate::structure::beam::modes::signed_frequency;
use crate::structure::modal_model::{ModalModel, ModeFamily, ModeInfo, StationMotion};
use crate::structure::naming::{content_from_energies, dominant_family};
use crate::structure::section::{AerodynamicSpan, SectionGeometry, interpolate, nearest};
use crate::validation::Validator;

/// Aerodynamic data of one station.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModalStation {
    pub radius_m: f64,
    pub chord_m: f64,
    #[serde(default)]
    pub twist_deg: f64,
    pub elastic_axis_chord_fraction: f64,
    #[serde(default)]
    pub airfoil: Option<Airfoil>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FrequencyPoint {
    pub rotor_speed_rad_s: f64,
    pub frequency_rad_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InputMode {
    /// At most 32 characters (crate::validation::MAX_MODE_NAME_CHARS), no control characters.
    #[serde(default)]
    #[schema(max_length = 32)]
    pub name: Option<String>,
    #[serde(default)]
    pub family: Option<ModeFamily>,
    /// ω₀ at Ω = 0 (with `southwell_coefficient`), or give `frequencies`.
    #[serde(default)]
    pub nonrotating_frequency_rad_s: Option<f64>,
    /// K_s in ω² = ω₀² + K_s Ω² (default 0).
    #[serde(default)]
    pub southwell_coefficient: Option<f64>,
    /// Frequencies at several rotor speeds (rotor speed strictly increasing).
    #[serde(default)]
    pub frequencies: Option<Vec<FrequencyPoint>>,
    /// Generalized mass φᵀMφ of the shape as given.
    pub generalized_mass_kg: f64,
    #[serde(default)]
    pub damping_ratio: f64,
    /// Shape at the stations, one value per station.
    pub flap_m: Vec<f64>,
    pub pitch_rad: Vec<f64>,
    /// Optional (default zero).
    #[serde(default)]
    pub lag_m: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModalBlade {
    /// At least two, radius strictly increasing.
    pub stations: Vec<ModalStation>,
    pub modes: Vec<InputMode>,
    #[serde(default)]
    pub root_cutout_m: Option<f64>,
    /// C with G_Coriolis = Ω·C in modal coordinates; n×n, skew-symmetric, each entry within
    /// ±1e5 (the physical range of a `_rad_s` quantity).
    #[serde(default)]
    pub coriolis_matrix_per_rad_s: Option<Vec<Vec<f64>>>,
}

impl InputMode {
    /// ω² at rotor speed Ω.
    pub fn frequency_squared(&self, rotor_speed_rad_s: f64) -> f64 {
        let o2 = rotor_speed_rad_s * rotor_speed_rad_s;
        match (&self.frequencies, self.nonrotating_frequency_rad_s) {
            (Some(table), _) if !table.is_empty() => {
                if table.len() == 1 {
                    return table[0].frequency_rad_s.powi(2);
                }
                let x: Vec<f64> = table.iter().map(|p| p.rotor_speed_rad_s.powi(2)).collect();
                let y: Vec<f64> = table.iter().map(|p| p.frequency_rad_s.powi(2)).collect();
                // Linear in (Ω², ω²), end segments extended.
                let n = x.len();
                let seg = x.partition_point(|&p| p <= o2).clamp(1, n - 1);
                let t = (o2 - x[seg - 1]) / (x[seg] - x[seg - 1]);
                y[seg - 1] + t * (y[seg] - y[seg - 1])
            }
            (_, Some(w0)) => w0 * w0 + self.southwell_coefficient.unwrap_or(0.0) * o2,
            _ => 0.0,
        }
    }
}

impl ModalBlade {
    fn radii(&self) -> Vec<f64> {
        self.stations.iter().map(|s| s.radius_m).collect()
    }

    pub fn aerodynamic_span(&self) -> AerodynamicSpan {
        let r = self.radii();
        AerodynamicSpan {
            root_radius_m: self
                .root_cutout_m
                .unwrap_or(r.first().copied().unwrap_or(0.0)),
            tip_radius_m: r.last().copied().unwrap_or(0.0),
        }
    }

    pub fn section_at(&self, radius_m: f64) -> SectionGeometry {
        let r = self.radii();
        let col =
            |f: fn(&ModalStation) -> f64| -> Vec<f64> { self.stations.iter().map(f).collect() };
        let chord_m = interpolate(&r, &col(|s| s.chord_m), radius_m);
        let x_ea = interpolate(&r, &col(|s| s.elastic_axis_chord_fraction), radius_m);
        SectionGeometry {
            radius_m,
            chord_m,
            semichord_m: 0.5 * chord_m,
            twist_rad: interpolate(&r, &col(|s| s.twist_deg), radius_m).to_radians(),
            elastic_axis_a_h: 2.0 * x_ea - 1.0,
            airfoil: self.stations[nearest(&r, radius_m)]
                .airfoil
                .clone()
                .unwrap_or_default(),
        }
    }

    pub fn validate(&self, v: &mut Validator) {
        let n_st = self.stations.len();
        if n_st < 2 {
            v.error("stations", "needs at least two stations");
        }
        v.at("stations", |v| {
            for (i, s) in self.stations.iter().enumerate() {
                v.at(i, |v| {
                    v.non_negative("radius_m", s.radius_m);
                    v.positive("chord_m", s.chord_m);
                    let twist = &crate::structure::distributed::TWIST_DEG;
                    let chord = &crate::structure::distributed::CHORD_FRACTION;
                    v.in_range("twist_deg", s.twist_deg, *twist.start(), *twist.end());
                    v.in_range(
                        "elastic_axis_chord_fraction",
                        s.elastic_axis_chord_fraction,
                        *chord.start(),
                        *chord.end(),
                    );
                    if let Some(a) = &s.airfoil {
                        v.at("airfoil", |v| a.validate(v));
                    }
                    if i > 0 && s.radius_m <= self.stations[i - 1].radius_m {
                        v.error("radius_m", "station radii must increase strictly");
                    }
                });
            }
        });
        if self.modes.is_empty() {
            v.error("modes", "needs at least one mode");
        }
        v.at("modes", |v| {
            for (i, m) in self.modes.iter().enumerate() {
                v.at(i, |v| validate_mode(m, n_st, v));
                // the output tells modes apart by name: two of one name would be one mode's
                if let Some(name) = &m.name
                    && let Some(k) = self.modes[..i]
                        .iter()
                        .position(|o| o.name.as_deref() == Some(name.as_str()))
                {
                    v.at(i, |v| v.error("name", format!("is mode {k}'s name too")));
                }
            }
        });
        if let Some(rc) = self.root_cutout_m {
            let span = self.aerodynamic_span();
            let r0 = self.stations.first().map_or(0.0, |s| s.radius_m);
            if v.finite("root_cutout_m", rc) && !(rc >= r0 && rc < span.tip_radius_m) {
                v.error(
                    "root_cutout_m",
                    "must lie between the first and the last station",
                );
            }
        }
        if let Some(c) = &self.coriolis_matrix_per_rad_s {
            let n = self.modes.len();
            v.at("coriolis_matrix_per_rad_s", |v| {
                if c.len() != n || c.iter().any(|row| row.len() != n) {
                    v.error("", format!("must be {n}×{n}, one row and column per mode"));
                    return;
                }
                let scale = c.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
                for (i, row) in c.iter().enumerate() {
                    for (j, &x) in row.iter().enumerate() {
                        // each entry in the physical range its name's unit gives (_rad_s)
                        let mut bounded = false;
                        v.at(i, |v| bounded = v.finite(&j.to_string(), x));
                        if bounded && (x + c[j][i]).abs() > 1e-9 * scale {
                            v.at(i, |v| {
                                v.error(
                                    &j.to_string(),
                                    "the Coriolis matrix must be skew-symmetric",
                                )
                            });
                        }
                    }
                }
            });
        }
    }

    pub fn modal_model(&self, rotor_speed_rad_s: f64) -> Result<ModalModel, AnalysisError> {
        if !rotor_speed_rad_s.is_finite() {
            return Err(AnalysisError::numerical("rotor speed must be finite"));
        }
        let n = self.modes.len();
        let n_st = self.stations.len();
        let lambda: Vec<f64> = self
            .modes
            .iter()
            .map(|m| m.frequency_squared(rotor_speed_rad_s))
            .collect();
        let masses: Vec<f64> = self.modes.iter().map(|m| m.generalized_mass_kg).collect();
        let lag = |m: &InputMode, i: usize| m.lag_m.get(i).copied().unwrap_or(0.0);
        let radii = self.radii();
        let mut counts = [0usize; 4];
        let modes = self
            .modes
            .iter()
            .zip(&lambda)
            .map(|(m, &l)| {
                let (mut ef, mut el, mut et) = (0.0, 0.0, 0.0);
                for i in 0..n_st {
                    let w = tributary(&radii, i);
                    let b = 0.5 * self.stations[i].chord_m;
                    ef += w * m.flap_m[i].powi(2);
                    el += w * lag(m, i).powi(2);
                    et += w * (b * m.pitch_rad[i]).powi(2);
                }
                let content = content_from_energies(ef, el, et);
                let family = m.family.unwrap_or_else(|| dominant_family(&content));
                let (slot, letter) = match family {
                    ModeFamily::Flap => (0, "F"),
                    ModeFamily::Lag => (1, "L"),
                    ModeFamily::Torsion => (2, "T"),
                    ModeFamily::Other => (3, "M"),
                };
                counts[slot] += 1;
                ModeInfo {
                    name: m
                        .name
                        .clone()
                        .unwrap_or_else(|| format!("{letter}{}", counts[slot])),
                    family,
                    frequency_rad_s: signed_frequency(l),
                    content,
                }
            })
            .collect();
        let mut damping = DMatrix::<f64>::zeros(n, n);
        for (i, m) in self.modes.iter().enumerate() {
            damping[(i, i)] = 2.0 * m.damping_ratio * masses[i] * lambda[i].max(0.0).sqrt();
        }
        if let Some(c) = &self.coriolis_matrix_per_rad_s {
            for (i, row) in c.iter().enumerate() {
                for (j, &x) in row.iter().enumerate() {
                    damping[(i, j)] += rotor_speed_rad_s * x;
                }
            }
        }
        let stations = (0..n_st)
            .map(|i| StationMotion {
                radius_m: radii[i],
                flap_m: self.modes.iter().map(|m| m.flap_m[i]).collect(),
                pitch_rad: self.modes.iter().map(|m| m.pitch_rad[i]).collect(),
                lag_m: self.modes.iter().map(|m| lag(m, i)).collect(),
            })
            .collect();
        Ok(ModalModel {
            rotor_speed_rad_s,
            modes,
            mass: DMatrix::from_diagonal(&nalgebra::DVector::from_vec(masses.clone())),
            damping,
            stiffness: DMatrix::from_fn(
                n,
                n,
                |i, j| {
                    if i == j { masses[i] * lambda[i] } else { 0.0 }
                },
            ),
            stations,
        })
    }
}

/// Trapezoidal weight of station i.
fn tributary(r: &[f64], i: usize) -> f64 {
    let lo = if i == 0 {
        r[0]
    } else {
        0.5 * (r[i - 1] + r[i])
    };
    let hi = if i + 1 == r.len() {
        r[i]
    } else {
        0.5 * (r[i] + r[i + 1])
    };
    hi - lo
}

fn validate_mode(m: &InputMode, stations: usize, v: &mut Validator) {
    if let Some(name) = &m.name {
        v.short_name("name", name, crate::validation::MAX_MODE_NAME_CHARS);
        if name.trim().is_empty() {
            v.error(
                "name",
                "must not be empty or blank (leave it out for a generated name)",
            );
        }
    }
    v.positive("generalized_mass_kg", m.generalized_mass_kg);
    let damping = &crate::structure::distributed::DAMPING_RATIO;
    v.in_range(
        "damping_ratio",
        m.damping_ratio,
        *damping.start(),
        *damping.end(),
    );
    match (&m.frequencies, m.nonrotating_frequency_rad_s) {
        (Some(_), Some(_)) => v.error(
            "frequencies",
            "give either nonrotating_frequency_rad_s (with southwell_coefficient) or frequencies, not both",
        ),
        (None, None) => v.error(
            "nonrotating_frequency_rad_s",
            "give nonrotating_frequency_rad_s (with southwell_coefficient) or frequencies",
        ),
        (None, Some(w0)) => {
            v.non_negative("nonrotating_frequency_rad_s", w0);
            if let Some(k) = m.southwell_coefficient {
                v.finite("southwell_coefficient", k);
            }
        }
        (Some(table), None) => {
            if m.southwell_coefficient.is_some() {
                v.error(
                    "southwell_coefficient",
                    "only with nonrotating_frequency_rad_s, not with a frequency table",
                );
            }
            v.at("frequencies", |v| {
                if table.is_empty() {
                    v.error("", "needs at least one point");
                }
                for (i, p) in table.iter().enumerate() {
                    v.at(i, |v| {
                        v.non_negative("rotor_speed_rad_s", p.rotor_speed_rad_s);
                        v.non_negative("frequency_rad_s", p.frequency_rad_s);
                        if i > 0 && p.rotor_speed_rad_s <= table[i - 1].rotor_speed_rad_s {
                            v.error("rotor_speed_rad_s", "rotor speeds must increase strictly");
                        }
                    });
                }
            });
        }
    }
    for (field, values, required) in [
        ("flap_m", &m.flap_m, true),
        ("pitch_rad", &m.pitch_rad, true),
        ("lag_m", &m.lag_m, false),
    ] {
        if (required || !values.is_empty()) && values.len() != stations {
            v.error(
                field,
                format!(
                    "needs one value per station ({stations}), got {}",
                    values.len()
                ),
            );
        }
        v.at(field, |v| {
            for (i, x) in values.iter().enumerate() {
                v.finite(&i.to_string(), *x);
            }
        });
    }
}
