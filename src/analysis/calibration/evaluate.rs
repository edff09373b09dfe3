//! The targets' in-vacuo frequencies at a set of variable values, and their analytic
//! derivatives with respect to the variables (docs/MODEL.md §5.10).
//!
//! For a mass-normalised eigenpair K φ = λ M φ (φᵀMφ = 1, λ = ω²) of the blade's beam in
//! independent coordinates, a simple eigenvalue's derivative with respect to a variable p is
//!
//! ```text
//!     dλ/dp = φᵀ (∂K/∂p − λ ∂M/∂p) φ,      dω/dp = (dλ/dp) / (2ω)
//! ```
//!
//! with ∂K/∂p and ∂M/∂p the central differences of the **assembly** at p ± h (h from
//! [`DesignVariable::step_on`]), as the flutter-sweep sensitivities difference the assembly
//! and never the eigenproblem (crate::aeroelastic::sensitivity). The coordinates of the
//! assembly (the nodes' six degrees of freedom less the constraints) do not depend on the
//! variables' values, so the three assemblies share φ's coordinates and no basis alignment is
//! needed. The derivative is that of the frequency the `modes` analysis reports at the same
//! element and mode count; a repeated eigenvalue has none ([`TIE_TOLERANCE`]).

use super::Calibration;
use crate::analysis::design_variables::{DesignVariable, apply_to_blade};
use crate::error::AnalysisError;
use crate::structure::beam::rotating::direct_matrices;
use crate::structure::solve::lowest_modes;
use crate::structure::{BladeDefinition, ModalModel, StructuralConditions};

/// A target mode whose eigenvalue lies within this fraction of another retained mode's has no
/// derivative (its eigenvector is not unique): the fit cannot use it there.
pub const TIE_TOLERANCE: f64 = 1e-8;

/// The direct assembly's eigenvalue and the sweep path's may differ by round-off magnified by
/// the dense solver (crate::structure::beam::modes::direct_modal_model: up to about 1e-4
/// relative for a stiff articulated blade's rigid lag mode); more than this means the two
/// solves did not order the modes alike.
const ORDER_TOLERANCE: f64 = 1e-3;

/// The in-vacuo targets' frequencies at one set of values, and (when asked) their
/// derivatives, in the order of [`Calibration::in_vacuo_targets`].
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Per in-vacuo target, the frequency of its mode [rad/s].
    pub frequencies_rad_s: Vec<f64>,
    /// Per in-vacuo target, per variable, d(frequency [rad/s])/d(value); empty when not asked.
    pub jacobian_rad_s: Vec<Vec<f64>>,
    /// The modal models at the document's distinct rotor speeds (in [`Calibration::speeds_rad_s`]
    /// order).
    pub models: Vec<ModalModel>,
}

/// Why an evaluation failed: at a trial point the fit steps back, at the start it is the
/// answer.
#[derive(Debug, Clone)]
pub enum EvaluationError {
    /// A target's mode is not among the retained (in vacuo) or tracked (under a model) modes
    /// at its speed, or has no derivative; `index` in `targets`.
    Target {
        index: usize,
        message: String,
    },
    /// A damping target's mode is not tracked at its speed, or has no derivative.
    Damping {
        index: usize,
        message: String,
    },
    /// An onset target's onset is not found by the sweep, or has no derivative
    /// (crate::analysis::calibration::onsets).
    Onset {
        index: usize,
        message: String,
    },
    /// The blade at these values is not valid, or its solve failed.
    Model(String),
    Cancelled,
}

impl EvaluationError {
    pub fn message(&self, document: &Calibration) -> String {
        match self {
            Self::Target { index, message } => {
                format!(
                    "target {index} ({}): {message}",
                    document.targets[*index].label()
                )
            }
            Self::Damping { index, message } => format!(
                "damping target {index} ({}): {message}",
                document.damping_targets[*index].label()
            ),
            Self::Onset { index, message } => format!(
                "onset target {index} ({}): {message}",
                document.onset_targets[*index].label()
            ),
            Self::Model(m) => m.clone(),
            Self::Cancelled => "cancelled".into(),
        }
    }
}

impl From<AnalysisError> for EvaluationError {
    fn from(e: AnalysisError) -> Self {
        match e {
            AnalysisError::Cancelled => Self::Cancelled,
            other => Self::Model(other.to_string()),
        }
    }
}

/// `blade` with every variable applied at `values`.
pub fn blade_at(
    blade: &BladeDefinition,
    variables: &[DesignVariable],
    values: &[f64],
) -> Result<BladeDefinition, String> {
    let mut b = blade.clone();
    for (dv, &x) in variables.iter().zip(values) {
        apply_to_blade(&mut b, dv, x)?;
    }
    Ok(b)
}

/// The in-vacuo targets' frequencies at `values` and, with `jacobian`, their derivatives.
pub fn evaluate(
    document: &Calibration,
    values: &[f64],
    jacobian: bool,
    checkpoint: &dyn Fn() -> Result<(), AnalysisError>,
) -> Result<Evaluation, EvaluationError> {
    let variables = document.design_variables();
    let blade = blade_at(&document.blade, &variables, values).map_err(EvaluationError::Model)?;
    let conditions = StructuralConditions {
        collective_pitch_rad: document.collective_deg.to_radians(),
        air_density_kg_m3: None,
    };
    let speeds = document.speeds_rad_s();
    let mut models = Vec::with_capacity(speeds.len());
    for &omega in &speeds {
        checkpoint()?;
        models.push(blade.modal_model_with(omega, &conditions)?);
    }
    let targets = &document.targets;
    let in_vacuo = document.in_vacuo_targets();
    let mut frequencies = Vec::with_capacity(in_vacuo.len());
    let mut indices = Vec::with_capacity(in_vacuo.len());
    for &i in &in_vacuo {
        let t = &targets[i];
        let model = &models[document.speed_index(t)];
        let Some(j) = model.modes.iter().position(|m| m.name == t.mode) else {
            let named: Vec<&str> = model.modes.iter().map(|m| m.name.as_str()).collect();
            return Err(EvaluationError::Target {
                index: i,
                message: format!(
                    "no mode named '{}' among the {} retained modes at this rotor speed ({})",
                    t.mode,
                    named.len(),
                    named.join(", ")
                ),
            });
        };
        frequencies.push(model.modes[j].frequency_rad_s);
        indices.push(j);
    }
    let mut rows = vec![Vec::new(); in_vacuo.len()];
    if jacobian {
        let BladeDefinition::Distributed(base) = &blade else {
            return Err(EvaluationError::Model(
                "the analytic derivatives need a distributed blade".into(),
            ));
        };
        // The perturbed blades, per variable (value + step, value − step).
        let mut perturbed = Vec::with_capacity(variables.len());
        for (k, dv) in variables.iter().enumerate() {
            let h = dv.step_on(Some(&document.blade));
            let mut plus = values.to_vec();
            let mut minus = values.to_vec();
            plus[k] += h;
            minus[k] -= h;
            let at = |v: &[f64]| match blade_at(&document.blade, &variables, v) {
                Ok(BladeDefinition::Distributed(b)) => Ok(b),
                Ok(_) => Err(EvaluationError::Model("not a distributed blade".into())),
                Err(e) => Err(EvaluationError::Model(e)),
            };
            perturbed.push((at(&plus)?, at(&minus)?, h));
        }
        let collective = conditions.collective_pitch_rad;
        for (s, &omega) in speeds.iter().enumerate() {
            checkpoint()?;
            // positions in `in_vacuo`
            let here: Vec<usize> = (0..in_vacuo.len())
                .filter(|&k| document.speed_index(&targets[in_vacuo[k]]) == s)
                .collect();
            let matrices = direct_matrices(base, omega, collective);
            let count = models[s].mode_count();
            let eig = lowest_modes(matrices.mass.as_ref(), matrices.stiffness.as_ref(), count)
                .map_err(|e| EvaluationError::Model(e.to_string()))?;
            let differences: Vec<_> = perturbed
                .iter()
                .map(|(plus, minus, h)| {
                    let p = direct_matrices(plus, omega, collective);
                    let m = direct_matrices(minus, omega, collective);
                    (&p.stiffness - &m.stiffness, &p.mass - &m.mass, *h)
                })
                .collect();
            for &i in &here {
                let j = indices[i];
                let lambda = eig.eigenvalues[j];
                let omega_j = frequencies[i];
                if ((lambda - omega_j * omega_j.abs()).abs())
                    > ORDER_TOLERANCE * lambda.abs().max(eig.resolution)
                {
                    return Err(EvaluationError::Target {
                        index: in_vacuo[i],
                        message: "the assembled beam's eigenvalue does not match the mode's \
                                  frequency (the two solves order the modes differently)"
                            .into(),
                    });
                }
                let tied = eig.eigenvalues.iter().enumerate().any(|(o, &l)| {
                    o != j && (l - lambda).abs() <= TIE_TOLERANCE * lambda.abs().max(1.0)
                });
                if tied || omega_j <= 0.0 {
                    return Err(EvaluationError::Target {
                        index: in_vacuo[i],
                        message: "the mode's frequency is repeated (or not positive) at this \
                                  rotor speed and has no derivative"
                            .into(),
                    });
                }
                let phi = eig.vectors.col(j);
                rows[i] = differences
                    .iter()
                    .map(|(dk, dm, h)| {
                        let mut quadratic = 0.0;
                        for a in 0..phi.nrows() {
                            let mut row = 0.0;
                            for b in 0..phi.nrows() {
                                row += (dk[(a, b)] - lambda * dm[(a, b)]) * phi[b];
                            }
                            quadratic += phi[a] * row;
                        }
                        quadratic / (2.0 * h) / (2.0 * omega_j)
                    })
                    .collect();
            }
        }
    }
    Ok(Evaluation {
        frequencies_rad_s: frequencies,
        jacobian_rad_s: if jacobian { rows } else { Vec::new() },
        models,
    })
}
