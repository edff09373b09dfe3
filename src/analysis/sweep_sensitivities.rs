//! The sensitivities of a `flutter_sweep` with `design_variables` (docs/MODEL.md §5.8): after
//! each inter-blade phase index's sweep, every tracked mode at every point and every onset
//! and offset get their derivatives with respect to each variable's `value`
//! (crate::aeroelastic::sensitivity for the method).
//!
//! Cost: at each sweep point the setup (modal solve and trim) is built once more at the
//! point and twice per variable (value ± step), shared by every model; per model and mode one
//! complex LU gives both eigenvectors. Each onset adds two setups per variable and two for
//! the sweep parameter (Ω ± h). Setups are the dominant cost (crate::analysis::cost counts
//! them).

use std::f64::consts::PI;

use serde::Serialize;

use super::design_variables::{DesignVariable, applied};
use super::flutter_sweep::document::FlutterSweep;
use crate::aero::AeroModel;
use crate::aeroelastic::classification::{CountedRoots, DIVERGENCE_PARTICIPATION};
use crate::aeroelastic::flutter_equation::{Bordering, neutral_derivative};
use crate::aeroelastic::periodicity::returning_wake::has_returning_wake;
use crate::aeroelastic::problem::setup::{PointSetup, SweepParameter, SweepProblem};
use crate::aeroelastic::problem::trim::{BladeProblem, PreparedBladeProblem};
use crate::aeroelastic::sensitivity::{
    Affine, CrossingMeasure, Periodicity, TIE_TOLERANCE, VariableDerivative, align,
    damping_ratio_derivative, eigenvalue_derivatives, onset_derivative,
    periodicity_rotor_speed_slope,
};
use crate::aeroelastic::sweep::neutral::{NeutralSearch, flutter_matrix};
use crate::aeroelastic::sweep::{Crossing, Event, SweepResult};
use crate::control::RunControl;
use crate::error::AnalysisError;

/// Relative step of the sweep parameter's central difference (Ω ± h or U ± h).
pub const PARAMETER_STEP: f64 = 1e-4;

/// A mode's derivatives at one point with respect to one variable (null where the
/// derivative does not exist: a tied mode, a basis that is not continuous; a warning says
/// why).
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct ModeSensitivity {
    pub design_variable: String,
    /// dζ/d(value).
    pub d_damping_ratio: Option<f64>,
    /// d(damped frequency [Hz])/d(value).
    pub d_frequency_hz: Option<f64>,
}

/// An onset's derivatives with respect to one variable.
#[derive(Debug, Clone, PartialEq, Serialize, utoipa::ToSchema)]
pub struct OnsetSensitivity {
    pub design_variable: String,
    /// d(onset value [rad/s or m/s])/d(value).
    pub d_value: Option<f64>,
    /// d(percent of nominal speed)/d(value); null off a rotor.
    pub d_percent_nominal: Option<f64>,
    /// d(onset frequency [Hz])/d(value).
    pub d_frequency_hz: Option<f64>,
}

/// The design variables of a document, with the perturbed problems' recipe.
pub struct Variables<'a> {
    pub document: &'a FlutterSweep,
    pub variables: &'a [DesignVariable],
    pub values: Vec<f64>,
    pub steps: Vec<f64>,
}

impl<'a> Variables<'a> {
    pub fn new(document: &'a FlutterSweep, variables: &'a [DesignVariable]) -> Self {
        let values: Vec<f64> = variables.iter().map(DesignVariable::value).collect();
        let steps = variables.iter().map(|dv| dv.step(document)).collect();
        Self {
            document,
            variables,
            values,
            steps,
        }
    }

    /// The plain document at the variables' values.
    pub fn applied(&self) -> Result<FlutterSweep, AnalysisError> {
        applied(self.document, self.variables, &self.values).map_err(AnalysisError::numerical)
    }

    /// The blade problem at phase index `phase` with variable `k` moved by `delta`.
    fn problem(&self, k: usize, delta: f64, phase: u32) -> Result<BladeProblem, AnalysisError> {
        let mut values = self.values.clone();
        values[k] += delta;
        let d =
            applied(self.document, self.variables, &values).map_err(AnalysisError::numerical)?;
        Ok(BladeProblem {
            blade_phase: phase,
            ..d.problem()?
        })
    }

    /// Per variable, the problems at value + step and value − step.
    pub fn perturbed(
        &self,
        phase: u32,
    ) -> Result<Vec<(BladeProblem, BladeProblem)>, AnalysisError> {
        (0..self.variables.len())
            .map(|k| {
                Ok((
                    self.problem(k, self.steps[k], phase)?,
                    self.problem(k, -self.steps[k], phase)?,
                ))
            })
            .collect()
    }
}

/// The sensitivities of one phase run: per model (in the order of the result's models),
/// point and mode, one entry per variable; per crossing (in the result's order).
#[derive(Debug, Clone, Default)]
pub struct RunSensitivities {
    pub modes: Vec<Vec<Vec<Vec<ModeSensitivity>>>>,
    pub crossings: Vec<Vec<OnsetSensitivity>>,
}

/// The setups of `problems` at `value`, aligned with `base` (an error per variable).
fn perturbed_setups(
    base: &PointSetup,
    problems: &[(PreparedBladeProblem, PreparedBladeProblem)],
    value: f64,
) -> Vec<Result<(PointSetup, PointSetup), String>> {
    problems
        .iter()
        .map(|(plus, minus)| {
            let mut p = plus.setup_at(value).map_err(|e| e.to_string())?;
            let mut m = minus.setup_at(value).map_err(|e| e.to_string())?;
            align(base, &mut p).map_err(|e| e.to_string())?;
            align(base, &mut m).map_err(|e| e.to_string())?;
            Ok((p, m))
        })
        .collect()
}

/// ∂A/∂q of `model` for each perturbed pair.
fn derivatives(
    pairs: &[Result<(PointSetup, PointSetup), String>],
    steps: &[f64],
    model: AeroModel,
) -> Vec<VariableDerivative> {
    pairs
        .iter()
        .zip(steps)
        .map(|(pair, &step)| VariableDerivative {
            system: pair.as_ref().map_err(Clone::clone).and_then(|(p, m)| {
                let p = Affine::of(p, model).map_err(|e| e.to_string())?;
                let m = Affine::of(m, model).map_err(|e| e.to_string())?;
                Ok(Affine::central_difference(&p, &m, step))
            }),
            explicit_periodicity: 0.0,
        })
        .collect()
}

/// Everything after one phase's sweep; `warnings` names what has no derivative and why.
pub fn run_sensitivities(
    vars: &Variables,
    problem: &BladeProblem,
    result: &SweepResult,
    control: &RunControl,
    warnings: &mut Vec<String>,
) -> Result<RunSensitivities, AnalysisError> {
    // Prepared once (the beam split into K0 + Ω²K1, the hover trim), as the sweep's own
    // problem is: every point below sets the base and 2 per variable up again.
    let perturbed = vars
        .perturbed(problem.blade_phase)?
        .iter()
        .map(|(plus, minus)| Ok((plus.prepared()?, minus.prepared()?)))
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    let problem = &problem.prepared()?;
    let names: Vec<&str> = vars.variables.iter().map(|v| v.name.as_str()).collect();
    let mut out = RunSensitivities {
        modes: result
            .models
            .iter()
            .map(|m| Vec::with_capacity(m.points.len()))
            .collect(),
        crossings: Vec::with_capacity(result.crossings.len()),
    };
    let mut noted: Vec<String> = Vec::new();
    let mut note = |warnings: &mut Vec<String>, message: String| {
        if !noted.contains(&message) {
            noted.push(message.clone());
            warnings.push(message);
        }
    };
    let point_count = result.models.first().map_or(0, |m| m.points.len());
    for i in 0..point_count {
        control.checkpoint()?;
        let value = result.models[0].points[i].value;
        let base = problem.setup_at(value)?;
        let pairs = perturbed_setups(&base, &perturbed, value);
        for (k, pair) in pairs.iter().enumerate() {
            if let Err(e) = pair {
                note(
                    warnings,
                    format!(
                        "design variable '{}': no derivative at {value}: {e}",
                        names[k]
                    ),
                );
            }
        }
        for (s, sweep) in result.models.iter().enumerate() {
            let point = &sweep.points[i];
            if has_returning_wake(&base, sweep.model) {
                note(
                    warnings,
                    RETURNING_WAKE_LEFT_OUT.replace("{model}", sweep.model.name()),
                );
                out.modes[s].push(
                    point
                        .modes
                        .iter()
                        .map(|_| names.iter().map(|n| null_mode(n)).collect())
                        .collect(),
                );
                continue;
            }
            let base_system = Affine::of(&base, sweep.model)?;
            let dv = derivatives(&pairs, &vars.steps, sweep.model);
            let dv_refs: Vec<&VariableDerivative> = dv.iter().collect();
            let mut modes = Vec::with_capacity(point.modes.len());
            for (j, m) in point.modes.iter().enumerate() {
                let tied = point.modes.iter().enumerate().any(|(l, o)| {
                    l != j
                        && (o.eigenvalue - m.eigenvalue).norm()
                            <= TIE_TOLERANCE * m.eigenvalue.norm().max(f64::MIN_POSITIVE)
                });
                let periodicity = match (base.rotor, m.periodicity) {
                    (Some(rotor), Some(_)) if sweep.model.has_periodicity() => {
                        Periodicity::Own(rotor)
                    }
                    _ => Periodicity::Fixed(1.0),
                };
                let unconverged = m.periodicity.is_some_and(|p| !p.converged);
                let found = if tied {
                    Err(format!("{} is tied with another mode", m.name))
                } else if unconverged {
                    // The derivative of a fixed point the sweep did not reach means nothing.
                    Err(format!(
                        "{}'s periodicity iteration did not converge",
                        m.name
                    ))
                } else {
                    eigenvalue_derivatives(&base_system, m.eigenvalue, periodicity, &dv_refs)
                        .map_err(|e| e.to_string())
                };
                let entries = match found {
                    Ok((lambda, ds)) => ds
                        .into_iter()
                        .zip(&names)
                        .map(|(d, name)| match d {
                            Ok(d) => ModeSensitivity {
                                design_variable: name.to_string(),
                                d_damping_ratio: Some(damping_ratio_derivative(lambda, d)),
                                d_frequency_hz: Some(d.im / (2.0 * PI)),
                            },
                            Err(_) => null_mode(name),
                        })
                        .collect(),
                    Err(e) => {
                        note(
                            warnings,
                            format!(
                                "{}: no sensitivities of {} at {value}: {e}",
                                sweep.model.name(),
                                m.name
                            ),
                        );
                        names.iter().map(|n| null_mode(n)).collect()
                    }
                };
                modes.push(entries);
            }
            out.modes[s].push(modes);
        }
    }
    for c in &result.crossings {
        control.checkpoint()?;
        let entries = match crossing_sensitivities(vars, problem, &perturbed, c, result.parameter) {
            Ok(e) => e,
            Err(e) => {
                note(
                    warnings,
                    format!(
                        "{}: no sensitivities of the {} crossing at {}: {e}",
                        c.model.name(),
                        c.mode,
                        c.value
                    ),
                );
                names
                    .iter()
                    .map(|n| OnsetSensitivity {
                        design_variable: n.to_string(),
                        d_value: None,
                        d_percent_nominal: None,
                        d_frequency_hz: None,
                    })
                    .collect()
            }
        };
        out.crossings.push(entries);
    }
    Ok(out)
}

/// The derivatives of a Loewy onset, a neutral point of the flutter equation
/// T(iω_F; Ω_F, p)·q = 0 (crate::aeroelastic::flutter_equation), by the implicit-function
/// theorem on its bordered scalar γ: ∂γ/∂Ω and ∂γ/∂ω by forward differences (relative step
/// [`PARAMETER_STEP`], the point set up again at Ω and aligned to the base), ∂γ/∂p by the
/// central difference of each variable's perturbed pair at the same (Ω_F, ω_F). A crossing
/// without a neutral point has none.
fn neutral_point_sensitivities(
    vars: &Variables,
    problem: &PreparedBladeProblem,
    perturbed: &[(PreparedBladeProblem, PreparedBladeProblem)],
    c: &Crossing,
    parameter: SweepParameter,
    base: &PointSetup,
) -> Result<Vec<OnsetSensitivity>, String> {
    if !matches!(c.neutral, Some(NeutralSearch::Found(_))) {
        return Err("the crossing is no neutral point of the flutter equation".into());
    }
    let e = |e: AnalysisError| e.to_string();
    let (x, w) = (c.value, c.eigenvalue.im);
    let t = |setup: &PointSetup, w: f64| flutter_matrix(setup, c.model, w).map_err(e);
    let t0 = t(base, w)?;
    let bordering = Bordering::of(&t0).ok_or("no bordering of T at the onset")?;
    let gamma = |m: &nalgebra::DMatrix<num_complex::Complex64>| {
        bordering.gamma(m).ok_or("the bordered system is singular")
    };
    let g0 = gamma(&t0)?;
    let (hx, hw) = (PARAMETER_STEP * x.abs().max(1e-6), PARAMETER_STEP * w.abs());
    let mut moved = problem.setup_at(x + hx).map_err(e)?;
    align(base, &mut moved).map_err(e)?;
    let d_dx = (gamma(&t(&moved, w)?)? - g0) / hx;
    let d_dw = (gamma(&t(base, w + hw)?)? - g0) / hw;
    let nominal = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => Some(nominal_rad_s),
        SweepParameter::Airspeed => None,
    };
    let pairs = perturbed_setups(base, perturbed, x);
    Ok(pairs
        .iter()
        .zip(&vars.steps)
        .zip(vars.variables)
        .map(|((pair, &step), dv)| {
            let found = pair.as_ref().ok().and_then(|(plus, minus)| {
                let gp = gamma(&t(plus, w).ok()?).ok()?;
                let gm = gamma(&t(minus, w).ok()?).ok()?;
                neutral_derivative(d_dx, d_dw, (gp - gm) / (2.0 * step))
            });
            onset_sensitivity(dv, found, nominal)
        })
        .collect())
}

/// Variable `dv`'s entry of an onset from its (d value, d ω [rad/s]) where `found`, in per cent
/// of `nominal` too on a rotor.
fn onset_sensitivity(
    dv: &DesignVariable,
    found: Option<(f64, f64)>,
    nominal: Option<f64>,
) -> OnsetSensitivity {
    OnsetSensitivity {
        design_variable: dv.name.clone(),
        d_value: found.map(|f| f.0),
        d_percent_nominal: found.and_then(|f| nominal.map(|n| 100.0 * f.0 / n)),
        d_frequency_hz: found.map(|f| f.1 / (2.0 * PI)),
    }
}

/// Loewy's model carries the returning wake's correction at each mode's own frequency
/// (crate::aeroelastic::periodicity::returning_wake), which the affine system A0 + P·ΔA
/// differenced here does not contain: its modes' derivatives would be those of another
/// system, so they are null (its onsets have theirs, [`neutral_point_sensitivities`]).
const RETURNING_WAKE_LEFT_OUT: &str = "{model}: no sensitivities of the modes: the returning \
    wake's correction (Loewy's C' at each mode's frequency) is not differentiated";

fn null_mode(name: &str) -> ModeSensitivity {
    ModeSensitivity {
        design_variable: name.to_string(),
        d_damping_ratio: None,
        d_frequency_hz: None,
    }
}

/// The derivatives of crossing `c` (implicit-function theorem at the refined point).
fn crossing_sensitivities(
    vars: &Variables,
    problem: &PreparedBladeProblem,
    perturbed: &[(PreparedBladeProblem, PreparedBladeProblem)],
    c: &Crossing,
    parameter: SweepParameter,
) -> Result<Vec<OnsetSensitivity>, String> {
    if c.from_sweep_start {
        return Err("the onset lies at or below the sweep's first point (no crossing)".into());
    }
    let e = |e: AnalysisError| e.to_string();
    let value = c.value;
    let base = problem.setup_at(value).map_err(e)?;
    if has_returning_wake(&base, c.model) {
        return neutral_point_sensitivities(vars, problem, perturbed, c, parameter, &base);
    }
    let h = PARAMETER_STEP * value.abs().max(1e-6);
    let mut plus = problem.setup_at(value + h).map_err(e)?;
    let mut minus = problem.setup_at(value - h).map_err(e)?;
    align(&base, &mut plus).map_err(e)?;
    align(&base, &mut minus).map_err(e)?;
    let model = c.model;
    let base_system = Affine::of(&base, model).map_err(e)?;
    let (periodicity, measure) = match (c.event, base.rotor) {
        (Event::Tracked(_), Some(rotor)) if model.has_periodicity() => {
            (Periodicity::Own(rotor), CrossingMeasure::DampingRatio)
        }
        (Event::Tracked(_), _) => (Periodicity::Fixed(1.0), CrossingMeasure::DampingRatio),
        (Event::Counted(CountedRoots::UntrackedOscillatory), Some(rotor))
            if model.has_periodicity()
                && c.structural_participation >= DIVERGENCE_PARTICIPATION =>
        {
            (Periodicity::Own(rotor), CrossingMeasure::RealPart)
        }
        (Event::Counted(_), _) => (Periodicity::Fixed(1.0), CrossingMeasure::RealPart),
    };
    let parameter_derivative = VariableDerivative {
        system: Ok(Affine::central_difference(
            &Affine::of(&plus, model).map_err(e)?,
            &Affine::of(&minus, model).map_err(e)?,
            h,
        )),
        explicit_periodicity: base
            .rotor
            .map_or(0.0, |r| periodicity_rotor_speed_slope(&r, c.eigenvalue.im)),
    };
    let pairs = perturbed_setups(&base, perturbed, value);
    let dv = derivatives(&pairs, &vars.steps, model);
    let mut all: Vec<&VariableDerivative> = vec![&parameter_derivative];
    all.extend(dv.iter());
    let (lambda, ds) =
        eigenvalue_derivatives(&base_system, c.eigenvalue, periodicity, &all).map_err(e)?;
    let mut ds = ds.into_iter();
    let d_parameter = ds
        .next()
        .ok_or("no parameter derivative")?
        .map_err(|e| format!("the sweep parameter's derivative: {e}"))?;
    // A counted real root is real by definition (its frequency is zero).
    let lambda = if measure == CrossingMeasure::RealPart && c.eigenvalue.im == 0.0 {
        lambda.re.into()
    } else {
        lambda
    };
    let nominal = match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => Some(nominal_rad_s),
        SweepParameter::Airspeed => None,
    };
    Ok(ds
        .zip(vars.variables)
        .map(|(d, dv)| {
            let found = d
                .ok()
                .and_then(|d| onset_derivative(measure, lambda, d_parameter, d));
            onset_sensitivity(dv, found, nominal)
        })
        .collect())
}
