//! Design variables of a `flutter_sweep` (docs/MODEL.md §5.8): scale factors or offsets of blade
//! and rotor properties, applied to the document before it is analysed. The document is
//! analysed **at** the given values; the sensitivities ([`crate::aeroelastic::sensitivity`])
//! are derivatives with respect to `value`.
//!
//! Which property applies to which blade (anything else is refused, naming
//! `/design_variables/i/property`):
//!
//! | property | distributed blade | typical section | modal blade |
//! |---|---|---|---|
//! | `flap_stiffness`, `lag_stiffness`, `torsion_stiffness` | EI_flap, EI_lag, GJ [N·m²] at the stations in `span_range` | `flap_stiffness`: K_h (ω_h scales by √value); `torsion_stiffness`: K_α (ω_α by √value); scale only | no |
//! | `mass`, `torsional_inertia` | m [kg/m], I_θ [kg·m] at the stations in `span_range` | no | no |
//! | `cg_position`, `elastic_axis_position` | chordwise position [m, positive aft]: the station's chord fraction moves by value/c | `cg_position`: x_α moves by value/b (offset only) | no |
//! | `pitch_link_stiffness` | articulated: the pitch link; hingeless: the torsion root spring (when one is given) | no | no |
//! | `hinge_offset` | articulated: the flap and the lag hinge offsets together [m] | no | no |
//! | `lag_damper` | articulated: the lag damper [N·m·s/rad] | no | no |
//! | `collective` | a rotor's collective [deg] (offset; a scale multiplies it) | no | a rotor's collective |
//!
//! - `operation`: `scale` multiplies the property by `value` (default 1); `offset` adds `value`
//!   in the property's SI unit (default 0). Positions are offsets in metres of chord, positive
//!   aft; the collective an offset in degrees.
//! - `span_range` = [r_start, r_end] as fractions r/R of the tip radius (default [0, 1]); a
//!   property is changed at the **stations** whose r/R lies in the range (ends included).
//!   Between stations every property is interpolated linearly (crate::structure::distributed),
//!   so the change ramps to zero over the intervals next to the range's end stations. A range
//!   with no station in it is refused.
//! - Variables are applied in their order (a scale and an offset of the same property
//!   compose in that order).

pub mod variable;

pub use self::variable::{DesignOperation, DesignVariable, Property};
use crate::analysis::flutter_sweep::document::FlutterSweep;
use crate::structure::BladeDefinition;
use crate::structure::distributed::{BladeRoot, DistributedBlade};
use crate::validation::Validator;

impl DesignVariable {
    /// The central-difference step of the assembly's derivative with respect to `value`: a
    /// relative 1e-4 of a scale; of an offset, 1e-4 of the property's typical size (the
    /// mean magnitude over the affected stations, 0.1 m for positions and hinge offsets, 1°
    /// for the collective). The modal solve is accurate to about 1e-13 relative, so the
    /// difference's rounding (≈1e-9) and its truncation (≈1e-8) are both far below 1 %.
    pub fn step(&self, document: &FlutterSweep) -> f64 {
        self.step_on(blade_of(document))
    }

    /// [`Self::step`] for a variable of `blade`.
    pub fn step_on(&self, blade: Option<&BladeDefinition>) -> f64 {
        let typical = match (self.operation, self.property) {
            (DesignOperation::Scale, _) => 1.0,
            (_, Property::CgPosition | Property::ElasticAxisPosition | Property::HingeOffset) => {
                0.1
            }
            (_, Property::Collective) => 1.0,
            _ => blade
                .and_then(|b| magnitude(b, self))
                .filter(|m| *m > 0.0)
                .unwrap_or(1.0),
        };
        1e-4 * self.value().abs().max(typical)
    }
}

fn blade_of(document: &FlutterSweep) -> Option<&BladeDefinition> {
    document
        .rotor
        .as_ref()
        .map(|r| &r.blade)
        .or(document.blade.as_ref())
}

fn blade_of_mut(document: &mut FlutterSweep) -> Option<&mut BladeDefinition> {
    match &mut document.rotor {
        Some(r) => Some(&mut r.blade),
        None => document.blade.as_mut(),
    }
}

/// Indices of the stations of `blade` whose r/R lies in `range`.
fn stations_in(blade: &DistributedBlade, range: [f64; 2]) -> Vec<usize> {
    let tip = blade.tip_radius_m();
    blade
        .stations
        .iter()
        .enumerate()
        .filter(|(_, s)| {
            let x = if tip > 0.0 { s.radius_m / tip } else { 0.0 };
            x >= range[0] - 1e-12 && x <= range[1] + 1e-12
        })
        .map(|(i, _)| i)
        .collect()
}

/// Why `property` does not apply to the document's blade or operation (`None`: it does).
fn inapplicable(document: &FlutterSweep, property: Property) -> Option<String> {
    inapplicable_to(blade_of(document), document.rotor.is_some(), property)
}

/// Why `property` does not apply to `blade` (on a rotor when `rotor`); `None`: it does.
pub fn inapplicable_to(
    blade: Option<&BladeDefinition>,
    rotor: bool,
    property: Property,
) -> Option<String> {
    let Some(blade) = blade else {
        return Some("the document has no blade".into());
    };
    let name = property.name();
    match (blade, property) {
        (_, Property::Collective) if !rotor => {
            Some("'collective' needs a rotor (an airstream's pitch is pitch_deg)".into())
        }
        (BladeDefinition::Modal(_), Property::Collective) => None,
        (BladeDefinition::Modal(_), _) => Some(format!(
            "a modal blade's structure is the user's modes: '{name}' does not apply (only \
             'collective' does)"
        )),
        (
            BladeDefinition::TypicalSection(_),
            Property::FlapStiffness | Property::TorsionStiffness | Property::CgPosition,
        ) => None,
        (BladeDefinition::TypicalSection(_), _) => Some(format!(
            "a typical section takes flap_stiffness, torsion_stiffness and cg_position, not \
             '{name}'"
        )),
        (BladeDefinition::Distributed(_), Property::Collective) => None,
        (BladeDefinition::Distributed(_), p) if p.is_distributed() => None,
        (BladeDefinition::Distributed(b), p) => match (&b.root, p) {
            (BladeRoot::Articulated(_), _) => None,
            (BladeRoot::Hingeless(h), Property::PitchLinkStiffness)
                if h.torsion_spring_n_m_rad.is_some() =>
            {
                None
            }
            (BladeRoot::Hingeless(_), Property::PitchLinkStiffness) => Some(
                "a hingeless root without torsion_spring_n_m_rad has no pitch link to change"
                    .into(),
            ),
            (BladeRoot::Hingeless(_), _) => Some(format!("'{name}' needs an articulated root")),
        },
    }
}

/// Checks the document's `design_variables` (pointers `/design_variables/i/...`).
pub fn validate(document: &FlutterSweep, variables: &[DesignVariable], v: &mut Validator) {
    validate_for(blade_of(document), document.rotor.is_some(), variables, v);
}

/// [`validate`] for the variables of `blade` (on a rotor when `rotor`).
pub fn validate_for(
    blade: Option<&BladeDefinition>,
    rotor: bool,
    variables: &[DesignVariable],
    v: &mut Validator,
) {
    v.at("design_variables", |v| {
        if variables.is_empty() {
            v.error(
                "",
                "needs at least one variable (or leave design_variables out)",
            );
        }
        for (i, dv) in variables.iter().enumerate() {
            v.at(i, |v| {
                let valid_name = (1..=64).contains(&dv.name.len())
                    && dv
                        .name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-'));
                if !valid_name {
                    v.error("name", "must match [A-Za-z0-9_.-]{1,64}");
                }
                if variables[..i].iter().any(|o| o.name == dv.name) {
                    v.error("name", format!("'{}' is used twice", dv.name));
                }
                if let Some(why) = inapplicable_to(blade, rotor, dv.property) {
                    v.error("property", why);
                }
                if let Some(x) = dv.value {
                    v.finite("value", x);
                }
                let section = matches!(blade, Some(BladeDefinition::TypicalSection(_)));
                if section {
                    match (dv.property, dv.operation) {
                        (
                            Property::FlapStiffness | Property::TorsionStiffness,
                            DesignOperation::Offset,
                        ) => v.error(
                            "operation",
                            "a typical section's spring is given by its frequency: scale it",
                        ),
                        (Property::CgPosition, DesignOperation::Scale) => v.error(
                            "operation",
                            "a typical section's CG position takes an offset [m]",
                        ),
                        _ => {}
                    }
                    if dv.value() < 0.0 && dv.operation == DesignOperation::Scale {
                        v.error("value", "a stiffness scale must not be negative");
                    }
                }
                if let Some(range) = dv.span_range {
                    match blade {
                        Some(BladeDefinition::Distributed(b)) if dv.property.is_distributed() => {
                            if !(range[0].is_finite()
                                && range[1].is_finite()
                                && 0.0 <= range[0]
                                && range[0] <= range[1]
                                && range[1] <= 1.0)
                            {
                                v.error(
                                    "span_range",
                                    "must be [r_start, r_end] with 0 ≤ r_start ≤ r_end ≤ 1",
                                );
                            } else if stations_in(b, range).is_empty() {
                                v.error("span_range", "no station of the blade lies in this range");
                            }
                        }
                        _ => v.error(
                            "span_range",
                            "only a distributed blade's sectional properties take a span_range",
                        ),
                    }
                }
            });
        }
    });
    // The blade at the variables' values must itself be valid (a scale of 0 on a stiffness,
    // a CG moved off the chord): reported at /design_variables with the blade's own problems.
    let Some(mut blade) = blade.cloned() else {
        return;
    };
    let applies = variables.iter().all(|dv| {
        inapplicable_to(Some(&blade), rotor, dv.property).is_none()
            && (dv.property == Property::Collective
                || apply_to_blade(&mut blade, dv, dv.value()).is_ok())
    });
    if applies {
        let mut inner = Validator::new();
        blade.validate(&mut inner);
        if let Err(errors) = inner.finish() {
            v.error(
                "design_variables",
                format!("at these values the blade is not valid: {errors}"),
            );
        }
    }
}

/// The mean magnitude of the property over the stations the variable changes (`None` when
/// it does not apply).
fn magnitude(blade: &BladeDefinition, dv: &DesignVariable) -> Option<f64> {
    match blade {
        BladeDefinition::Distributed(b) => {
            if dv.property.is_distributed() {
                let idx = stations_in(b, dv.span_range());
                let values: Vec<f64> = idx
                    .iter()
                    .map(|&i| {
                        let s = &b.stations[i];
                        match dv.property {
                            Property::FlapStiffness => s.flap_stiffness_n_m2,
                            Property::LagStiffness => s.lag_stiffness_n_m2,
                            Property::TorsionStiffness => s.torsion_stiffness_n_m2,
                            Property::Mass => s.mass_per_length_kg_m,
                            Property::TorsionalInertia => s.torsional_inertia_kg_m,
                            _ => s.chord_m,
                        }
                        .abs()
                    })
                    .collect();
                (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
            } else {
                match (&b.root, dv.property) {
                    (BladeRoot::Articulated(a), Property::PitchLinkStiffness) => {
                        Some(a.pitch_link_stiffness_n_m_rad)
                    }
                    (BladeRoot::Articulated(a), Property::LagDamper) => {
                        Some(a.lag_damper_n_m_s_rad)
                    }
                    (BladeRoot::Hingeless(h), Property::PitchLinkStiffness) => {
                        h.torsion_spring_n_m_rad
                    }
                    _ => None,
                }
            }
        }
        _ => None,
    }
}

/// `x` changed by `operation` with `value`.
fn changed(x: f64, operation: DesignOperation, value: f64) -> f64 {
    match operation {
        DesignOperation::Scale => x * value,
        DesignOperation::Offset => x + value,
    }
}

/// The document with `dv` applied at `value`. The variable must have passed [`validate`];
/// an inapplicable one is an error naming it.
pub fn apply(document: &mut FlutterSweep, dv: &DesignVariable, value: f64) -> Result<(), String> {
    if let Some(why) = inapplicable(document, dv.property) {
        return Err(format!("design variable '{}': {why}", dv.name));
    }
    let op = dv.operation;
    if dv.property == Property::Collective {
        if let Some(rotor) = &mut document.rotor {
            rotor.collective_deg = changed(rotor.collective_deg, op, value);
        }
        return Ok(());
    }
    let Some(blade) = blade_of_mut(document) else {
        return Err("the document has no blade".into());
    };
    apply_to_blade(blade, dv, value)
}

/// `blade` with `dv` (any property but the collective, an operating condition) applied at
/// `value`; an inapplicable variable is an error naming it.
pub fn apply_to_blade(
    blade: &mut BladeDefinition,
    dv: &DesignVariable,
    value: f64,
) -> Result<(), String> {
    let op = dv.operation;
    let range = dv.span_range();
    match blade {
        BladeDefinition::TypicalSection(t) => match dv.property {
            // K = m·ω²: a stiffness scale s multiplies the uncoupled frequency by √s.
            Property::FlapStiffness => t.plunge_frequency_rad_s *= value.max(0.0).sqrt(),
            Property::TorsionStiffness => t.pitch_frequency_rad_s *= value.max(0.0).sqrt(),
            Property::CgPosition => t.static_unbalance_x_alpha += value / t.semichord_m,
            _ => return Err(format!("design variable '{}' does not apply", dv.name)),
        },
        BladeDefinition::Distributed(b) => {
            if dv.property.is_distributed() {
                for i in stations_in(b, range) {
                    let s = &mut b.stations[i];
                    match dv.property {
                        Property::FlapStiffness => {
                            s.flap_stiffness_n_m2 = changed(s.flap_stiffness_n_m2, op, value)
                        }
                        Property::LagStiffness => {
                            s.lag_stiffness_n_m2 = changed(s.lag_stiffness_n_m2, op, value)
                        }
                        Property::TorsionStiffness => {
                            s.torsion_stiffness_n_m2 = changed(s.torsion_stiffness_n_m2, op, value)
                        }
                        Property::Mass => {
                            s.mass_per_length_kg_m = changed(s.mass_per_length_kg_m, op, value)
                        }
                        Property::TorsionalInertia => {
                            s.torsional_inertia_kg_m = changed(s.torsional_inertia_kg_m, op, value)
                        }
                        // Positions in metres of chord: a scale multiplies the position
                        // from the leading edge, an offset moves it by value/c.
                        Property::CgPosition => {
                            s.center_of_gravity_chord_fraction = match op {
                                DesignOperation::Scale => {
                                    s.center_of_gravity_chord_fraction * value
                                }
                                DesignOperation::Offset => {
                                    s.center_of_gravity_chord_fraction + value / s.chord_m
                                }
                            }
                        }
                        Property::ElasticAxisPosition => {
                            s.elastic_axis_chord_fraction = match op {
                                DesignOperation::Scale => s.elastic_axis_chord_fraction * value,
                                DesignOperation::Offset => {
                                    s.elastic_axis_chord_fraction + value / s.chord_m
                                }
                            }
                        }
                        _ => {}
                    }
                }
            } else {
                match (&mut b.root, dv.property) {
                    (BladeRoot::Articulated(a), Property::PitchLinkStiffness) => {
                        a.pitch_link_stiffness_n_m_rad =
                            changed(a.pitch_link_stiffness_n_m_rad, op, value)
                    }
                    (BladeRoot::Articulated(a), Property::HingeOffset) => {
                        a.flap_hinge_offset_m = changed(a.flap_hinge_offset_m, op, value);
                        a.lag_hinge_offset_m = changed(a.lag_hinge_offset_m, op, value);
                    }
                    (BladeRoot::Articulated(a), Property::LagDamper) => {
                        a.lag_damper_n_m_s_rad = changed(a.lag_damper_n_m_s_rad, op, value)
                    }
                    (BladeRoot::Hingeless(h), Property::PitchLinkStiffness) => {
                        h.torsion_spring_n_m_rad =
                            h.torsion_spring_n_m_rad.map(|k| changed(k, op, value))
                    }
                    _ => return Err(format!("design variable '{}' does not apply", dv.name)),
                }
            }
        }
        BladeDefinition::Modal(_) => {
            return Err(format!("design variable '{}' does not apply", dv.name));
        }
    }
    Ok(())
}

/// The document with every variable applied at `values` (one per variable, in order) and
/// without its `design_variables`: the plain document the sweep analyses.
pub fn applied(
    document: &FlutterSweep,
    variables: &[DesignVariable],
    values: &[f64],
) -> Result<FlutterSweep, String> {
    let mut d = document.clone();
    d.design_variables = None;
    for (dv, &x) in variables.iter().zip(values) {
        apply(&mut d, dv, x)?;
    }
    Ok(d)
}
