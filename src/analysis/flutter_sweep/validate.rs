//! The physics checks of a parsed `flutter_sweep` document; pointers relative to its root.

use super::document::*;
use crate::analysis::design_variables;
use crate::validation::{Validator, physical_range};

impl FlutterSweep {
    pub(super) fn check(&self, v: &mut Validator) {
        self.check_operation(v);
        self.check_sweep(v);
        self.check_models(v);
        v.in_range(
            "damping_threshold",
            self.damping_threshold,
            *DAMPING_THRESHOLD.start(),
            *DAMPING_THRESHOLD.end(),
        );
        if let Some(variables) = &self.design_variables {
            design_variables::validate(self, variables, v);
        }
        v.at("periodicity", |v| {
            v.in_range(
                "tolerance",
                self.periodicity.tolerance,
                *PERIODICITY_TOLERANCE.start(),
                *PERIODICITY_TOLERANCE.end(),
            );
            if !PERIODICITY_ITERATIONS.contains(&self.periodicity.max_iterations) {
                v.error(
                    "max_iterations",
                    format!(
                        "must lie in [{}, {}]",
                        PERIODICITY_ITERATIONS.start(),
                        PERIODICITY_ITERATIONS.end()
                    ),
                );
            }
        });
    }

    /// A rotor or a blade in an airstream, and what each carries.
    fn check_operation(&self, v: &mut Validator) {
        match (&self.rotor, &self.blade) {
            (Some(rotor), None) => {
                v.at("rotor", |v| rotor.validate(v));
                if self.density_kg_m3.is_some() {
                    v.error("density_kg_m3", "a rotor carries its own density_kg_m3");
                }
                if self.pitch_deg.is_some() {
                    v.error("pitch_deg", "a rotor's pitch is its collective_deg");
                }
            }
            (None, Some(blade)) => {
                v.at("blade", |v| blade.validate(v));
                if let Some(d) = self.density_kg_m3 {
                    v.positive("density_kg_m3", d);
                }
                if let Some(p) = self.pitch_deg {
                    v.in_range(
                        "pitch_deg",
                        p,
                        *AIRSTREAM_PITCH_DEG.start(),
                        *AIRSTREAM_PITCH_DEG.end(),
                    );
                }
            }
            (Some(_), Some(_)) => v.error(
                "blade",
                "give either rotor (rotor-speed sweep) or blade (airspeed sweep), not both",
            ),
            (None, None) => v.error(
                "rotor",
                "give rotor (rotor-speed sweep) or blade (airspeed sweep)",
            ),
        }
    }

    /// The sweep range in its unit.
    fn check_sweep(&self, v: &mut Validator) {
        let is_rotor = self.rotor.is_some();
        v.at("sweep", |v| {
            let r = &self.sweep;
            let rotor_unit = !matches!(r.unit, SweepUnit::MS);
            if is_rotor != rotor_unit {
                v.error(
                    "unit",
                    if is_rotor {
                        "a rotor sweeps rotor speed: percent_nominal, rad_s or rpm"
                    } else {
                        "an airstream sweep is in m_s"
                    },
                );
            }
            // The ends' physical range is their unit's (docs/SERVICE.md "Bounds"), not that of
            // a dimensionless number: an airspeed sweep to 1e5 m/s was accepted and run.
            let (smallest, largest) = physical_range(match r.unit {
                SweepUnit::MS => "_m_s",
                SweepUnit::RadS => "_rad_s",
                SweepUnit::Rpm => "_rpm",
                SweepUnit::PercentNominal => "percent",
            });
            for (field, value) in [("from", r.from), ("to", r.to)] {
                if value.is_finite() && value > largest {
                    v.error(
                        field,
                        format!(
                            "must lie in [{smallest:e}, {largest:e}], the physical range of the \
                             sweep's unit (got {value:e})"
                        ),
                    );
                } else {
                    v.positive(field, value);
                }
            }
            if r.from.is_finite() && r.to.is_finite() && r.to <= r.from && r.count > 1 {
                v.error("to", "must be greater than from");
            }
            if !SWEEP_COUNT.contains(&r.count) {
                v.error(
                    "count",
                    format!(
                        "must lie in [{}, {}]",
                        SWEEP_COUNT.start(),
                        SWEEP_COUNT.end()
                    ),
                );
            }
        });
    }

    /// The aerodynamic models, strips and inter-blade phase indices.
    fn check_models(&self, v: &mut Validator) {
        if let Some(models) = &self.aero_models {
            v.at("aero_models", |v| {
                if models.is_empty() {
                    v.error("", "needs at least one model");
                }
                for (i, m) in models.iter().enumerate() {
                    if m.has_inflow() && self.rotor.is_none() {
                        v.error(
                            &i.to_string(),
                            format!(
                                "'{}' needs a rotor: an airstream has no rotor inflow",
                                m.name()
                            ),
                        );
                    }
                    if m.has_returning_wake() && self.rotor.is_none() {
                        v.error(
                            &i.to_string(),
                            "'loewy' needs a rotor: an airstream has no returning wake",
                        );
                    }
                    if models[..i].contains(m) {
                        v.error(&i.to_string(), "is listed twice");
                    }
                }
            });
        }
        if let Some(n) = self.strip_count
            && !STRIP_COUNT.contains(&n)
        {
            v.error(
                "strip_count",
                format!(
                    "must lie in [{}, {}]",
                    STRIP_COUNT.start(),
                    STRIP_COUNT.end()
                ),
            );
        }
        if let Some(phases) = &self.blade_phases {
            v.at("blade_phases", |v| match &self.rotor {
                None => v.error(
                    "",
                    "an airstream has no inter-blade phase: give it for a rotor",
                ),
                Some(rotor) => {
                    if phases.is_empty() {
                        v.error("", "needs at least one index");
                    }
                    for (i, &n) in phases.iter().enumerate() {
                        if n >= rotor.blade_count {
                            v.error(
                                &i.to_string(),
                                format!(
                                    "index {n} is not one of 0 … N_b−1 = {}",
                                    rotor.blade_count.saturating_sub(1)
                                ),
                            );
                        }
                        if phases[..i].contains(&n) {
                            v.error(&i.to_string(), "is listed twice");
                        }
                    }
                }
            });
        }
    }
}
