//! The fit's view of a calibration (docs/MODEL.md §5.10): every target's value at a set of
//! variable values, as weighted relative residuals wᵢ(yᵢ − tᵢ)/|tᵢ| and their Jacobian, in the
//! order of [`Calibration::residual_count`] (frequency targets, damping targets, onset
//! targets).

use nalgebra::{DMatrix, DVector};

use super::Calibration;
use super::aero_targets::{AeroEvaluation, evaluate_aero};
use super::evaluate::{Evaluation, EvaluationError, evaluate};
use super::fit::{Point, Residuals, Stop};
use super::onsets::{OnsetEvaluation, evaluate_onsets};
use crate::analysis::{Analysis, RunControl};

/// The fit's view of the document: weighted relative residuals and their Jacobian.
pub(super) struct Problem<'a> {
    pub(super) document: &'a Calibration,
    pub(super) control: &'a RunControl<'a>,
    pub(super) targets_rad_s: &'a [f64],
    /// The last evaluation's failure (the start point's is the answer).
    pub(super) failure: Option<EvaluationError>,
    pub(super) trials: u64,
}

/// Every kind of target's values at one set of variable values.
pub(super) struct Evaluated {
    pub(super) frequencies: Evaluation,
    pub(super) aero: AeroEvaluation,
    pub(super) onsets: OnsetEvaluation,
}

/// One residual before its scale: the target's quantity (frequency [rad/s], damping ratio,
/// onset [% of nominal]), its target, the scale wᵢ/|tᵢ| and, when asked, the derivatives.
pub(super) struct Row {
    pub(super) value: f64,
    pub(super) target: f64,
    pub(super) scale: f64,
    pub(super) derivatives: Vec<f64>,
}

pub(super) fn evaluate_all(
    document: &Calibration,
    x: &[f64],
    jacobian: bool,
    control: &RunControl,
) -> Result<Evaluated, EvaluationError> {
    Ok(Evaluated {
        frequencies: evaluate(document, x, jacobian, &|| control.checkpoint())?,
        aero: evaluate_aero(document, x, jacobian, control)?,
        onsets: evaluate_onsets(document, x, jacobian, control)?,
    })
}

impl Evaluated {
    /// The residuals' rows in the fit's order ([`Calibration::residual_count`]).
    pub(super) fn rows(
        &self,
        document: &Calibration,
        targets_rad_s: &[f64],
    ) -> Result<Vec<Row>, EvaluationError> {
        let mut rows = Vec::with_capacity(document.residual_count());
        let mut in_vacuo = 0;
        for (i, t) in document.targets.iter().enumerate() {
            let scale = t.weight / targets_rad_s[i].abs();
            let (value, derivatives) = match (t.aero_model, &self.aero.frequencies[i]) {
                (None, _) => {
                    let k = in_vacuo;
                    in_vacuo += 1;
                    (
                        self.frequencies.frequencies_rad_s[k],
                        self.frequencies
                            .jacobian_rad_s
                            .get(k)
                            .cloned()
                            .unwrap_or_default(),
                    )
                }
                (Some(_), Some(root)) => (root.frequency_rad_s, root.d_frequency_rad_s.clone()),
                (Some(_), None) => {
                    return Err(EvaluationError::Target {
                        index: i,
                        message: "its rotor speed was not solved".into(),
                    });
                }
            };
            rows.push(Row {
                value,
                target: targets_rad_s[i],
                scale,
                derivatives,
            });
        }
        for (t, root) in document.damping_targets.iter().zip(&self.aero.damping) {
            rows.push(Row {
                value: root.damping_ratio,
                target: t.damping_ratio,
                scale: t.weight / t.damping_ratio.abs(),
                derivatives: root.d_damping_ratio.clone(),
            });
        }
        for (j, t) in document.onset_targets.iter().enumerate() {
            rows.push(Row {
                value: self.onsets.onsets[j].percent_nominal,
                target: t.percent_nominal,
                scale: t.weight / t.percent_nominal.abs(),
                derivatives: self.onsets.jacobian.get(j).cloned().unwrap_or_default(),
            });
        }
        Ok(rows)
    }
}

impl Residuals for Problem<'_> {
    fn at(&mut self, x: &[f64], jacobian: bool) -> Result<Option<Point>, Stop> {
        let control = self.control;
        let evaluated = evaluate_all(self.document, x, jacobian, control)
            .and_then(|e| e.rows(self.document, self.targets_rad_s));
        self.trials += 1;
        control.progress(
            self.trials.min(self.document.point_count()),
            self.document.point_count(),
        );
        match evaluated {
            Ok(rows) => {
                let residuals = DVector::from_iterator(
                    rows.len(),
                    rows.iter().map(|r| r.scale * (r.value - r.target)),
                );
                let jacobian = jacobian.then(|| {
                    DMatrix::from_fn(rows.len(), x.len(), |i, k| {
                        rows[i].scale * rows[i].derivatives.get(k).copied().unwrap_or(f64::NAN)
                    })
                });
                Ok(Some(Point {
                    residuals,
                    jacobian,
                }))
            }
            Err(EvaluationError::Cancelled) => {
                self.failure = Some(EvaluationError::Cancelled);
                Err(Stop("cancelled".into()))
            }
            Err(e) => {
                if self.trials == 1 {
                    let message = e.message(self.document);
                    self.failure = Some(e);
                    return Err(Stop(message));
                }
                self.failure = Some(e);
                Ok(None)
            }
        }
    }
}
