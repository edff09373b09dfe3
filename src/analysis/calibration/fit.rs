//! Bounded Levenberg-Marquardt on the targets' weighted relative residuals
//! (docs/MODEL.md §5.10).
//!
//! Written here rather than taken from the `levenberg-marquardt` crate: that crate (0.15) is
//! built on nalgebra 0.34 while this crate uses 0.35, and it has no bounds. A calibration has a
//! handful of variables, so every step is one SVD of a small matrix.
//!
//! **Problem.** Variables x ∈ ℝⁿ with l ≤ x ≤ u; residuals rᵢ = wᵢ·(fᵢ(x) − tᵢ)/|tᵢ| (target
//! frequency tᵢ, weight wᵢ); Jacobian Jᵢₖ = wᵢ/|tᵢ|·∂fᵢ/∂xₖ (analytic, crate::analysis::
//! calibration::evaluate); cost C = ½‖r‖²; gradient g = Jᵀr.
//!
//! **Scaling.** D = diag(dₖ), dₖ the largest column norm ‖J₍:,ₖ₎‖ met so far (Moré's
//! scaling: invariant to the variables' units).
//!
//! **Active set.** A variable at a bound whose gradient points out of the box (xₖ = lₖ and
//! gₖ > 0, or xₖ = uₖ and gₖ < 0) is held; the step is solved over the free variables F only.
//!
//! **Step.** δ_F minimises ‖r + J_F δ‖² + μ‖D_F δ‖², the least-squares solution of
//! [J_F; √μ·D_F] δ = [−r; 0] (SVD); the trial point is the projection x⁺ = Π₍l,u₎(x + δ) and the
//! step s = x⁺ − x.
//!
//! **Damping update (Nielsen).** Gain ratio ρ = (C(x) − C(x⁺)) / (C(x) − ½‖r + J s‖²). For
//! ρ > [`ACCEPT_GAIN`] the step is taken and μ ← μ·max(1/3, 1 − (2ρ − 1)³), ν ← 2; otherwise
//! (also when the trial's model fails, e.g. a target mode is not found there) μ ← μ·ν, ν ← 2ν.
//! μ starts at [`INITIAL_DAMPING`].
//!
//! **Convergence** (tested at every accepted point):
//! - every target's weighted |relative residual| ≤ [`RESIDUAL_TOLERANCE`] (the targets are
//!   met);
//! - the scaled projected gradient max over free k of |gₖ|/dₖ ≤ [`GRADIENT_TOLERANCE`]·‖r‖
//!   (a stationary point: the best fit in the box);
//! - a trial step, accepted or not, ‖D s‖ ≤ [`STEP_TOLERANCE`]·(‖D x‖ + STEP_TOLERANCE)
//!   (MINPACK's xtol test: rejected trials raise μ and shrink the step, so a point the cost's
//!   round-off keeps the fit from improving ends here);
//! - a trial whose predicted and actual cost reductions are both at most
//!   [`REDUCTION_TOLERANCE`]·C (MINPACK's ftol test: the cost is at its least-squares minimum
//!   to the accuracy the frequencies are computed to).
//!
//! The fit stops unconverged at `max_iterations` trial steps, or when μ exceeds
//! [`MAX_DAMPING`] (no step that the model trusts reduces the cost); the answer says where.

use nalgebra::{DMatrix, DVector};

/// A step is accepted when the cost falls by more than this share of the predicted fall.
pub const ACCEPT_GAIN: f64 = 1e-4;
pub const INITIAL_DAMPING: f64 = 1e-3;
pub const MAX_DAMPING: f64 = 1e16;
/// Relative residual at which a target counts as met: far below any measurement's accuracy and
/// above the frequencies' round-off (about 1e-11 relative).
pub const RESIDUAL_TOLERANCE: f64 = 1e-10;
/// Relative to ‖r‖, the cosine between the residuals and a scaled Jacobian column: the analytic
/// derivatives are accurate to about 1e-8 (crate::analysis::design_variables's step).
pub const GRADIENT_TOLERANCE: f64 = 1e-8;
/// Relative cost reduction below which a trial counts as no reduction: √ε, MINPACK's default
/// ftol. The frequencies carry about 1e-11 relative round-off (measured by differencing whole
/// solves, tests/physics/calibration.rs), so a cost of residuals ‖r‖ ≈ 0.02 is only known to
/// about 1e-9 of itself.
pub const REDUCTION_TOLERANCE: f64 = 1.5e-8;
/// √ε, MINPACK's default xtol: the values are then known to about 1e-8 of themselves.
pub const STEP_TOLERANCE: f64 = 1.5e-8;

/// The problem as the fit sees it: residuals and their Jacobian at a point, or `None` where the
/// model cannot be evaluated (the trial is then rejected). `jacobian` asks for J.
pub trait Residuals {
    fn at(&mut self, x: &[f64], jacobian: bool) -> Result<Option<Point>, Stop>;
}

/// Residuals r(x) and, when asked, J(x) (rows: residuals, columns: variables).
#[derive(Debug, Clone)]
pub struct Point {
    pub residuals: DVector<f64>,
    pub jacobian: Option<DMatrix<f64>>,
}

/// Why a fit ends without a result of its own (cancellation, or the start point fails).
#[derive(Debug, Clone)]
pub struct Stop(pub String);

/// One trial step of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    pub cost: f64,
    pub step_norm_scaled: f64,
    pub damping: f64,
    pub gain_ratio: Option<f64>,
    pub accepted: bool,
    /// The trial point's values (the accepted point's when the trial was rejected).
    pub values: Vec<f64>,
    /// The residuals at the trial point (none where it could not be evaluated).
    pub residuals: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    TargetsMet,
    Stationary,
    SmallStep,
    SmallReduction,
    IterationLimit,
    DampingLimit,
}

impl Outcome {
    pub fn converged(self) -> bool {
        matches!(
            self,
            Self::TargetsMet | Self::Stationary | Self::SmallStep | Self::SmallReduction
        )
    }

    pub fn describe(self) -> &'static str {
        match self {
            Self::TargetsMet => "every target is met within the residual tolerance",
            Self::Stationary => {
                "the projected gradient vanishes: the best fit within the bounds, targets not all met"
            }
            Self::SmallStep => "the step fell below the step tolerance",
            Self::SmallReduction => {
                "the predicted and actual cost reductions fell below the tolerance: the best fit \
                 within the bounds, targets not all met"
            }
            Self::IterationLimit => "not converged: the iteration limit was reached",
            Self::DampingLimit => {
                "not converged: no step the linear model trusts reduces the cost (damping limit)"
            }
        }
    }
}

#[derive(Debug, Clone)]
pub struct FitResult {
    pub values: Vec<f64>,
    pub outcome: Outcome,
    /// The start point (iteration 0, accepted) and every trial after it.
    pub trials: Vec<Trial>,
    /// Residuals and Jacobian at `values`.
    pub point: Point,
}

fn cost(r: &DVector<f64>) -> f64 {
    0.5 * r.norm_squared()
}

/// Runs the fit from `start` within `[lower, upper]` for at most `max_iterations` trials.
pub fn fit(
    problem: &mut dyn Residuals,
    start: &[f64],
    lower: &[f64],
    upper: &[f64],
    max_iterations: usize,
) -> Result<FitResult, Stop> {
    let n = start.len();
    let mut x: Vec<f64> = (0..n).map(|k| start[k].clamp(lower[k], upper[k])).collect();
    let Some(mut point) = problem.at(&x, true)? else {
        return Err(Stop(
            "the model cannot be evaluated at the start values".into(),
        ));
    };
    let mut c = cost(&point.residuals);
    let mut mu = INITIAL_DAMPING;
    let mut nu = 2.0;
    let mut d = vec![0.0f64; n];
    let mut trials = vec![Trial {
        cost: c,
        step_norm_scaled: 0.0,
        damping: mu,
        gain_ratio: None,
        accepted: true,
        values: x.clone(),
        residuals: Some(point.residuals.iter().copied().collect()),
    }];
    let mut outcome = None;
    let mut fresh = true;
    while outcome.is_none() {
        let Some(j) = point.jacobian.clone() else {
            return Err(Stop("an accepted point came without its Jacobian".into()));
        };
        let r = &point.residuals;
        if fresh {
            for (k, dk) in d.iter_mut().enumerate() {
                *dk = dk.max(j.column(k).norm());
            }
            fresh = false;
            let g = j.transpose() * r;
            let free = free_variables(&x, &g, lower, upper);
            let residual_met = r.iter().all(|v| v.abs() <= RESIDUAL_TOLERANCE);
            let gradient = free
                .iter()
                .map(|&k| if d[k] > 0.0 { g[k].abs() / d[k] } else { 0.0 })
                .fold(0.0, f64::max);
            if residual_met {
                outcome = Some(Outcome::TargetsMet);
                break;
            }
            if free.is_empty() || gradient <= GRADIENT_TOLERANCE * r.norm() {
                outcome = Some(Outcome::Stationary);
                break;
            }
        }
        if trials.len() > max_iterations {
            outcome = Some(Outcome::IterationLimit);
            break;
        }
        if mu > MAX_DAMPING {
            outcome = Some(Outcome::DampingLimit);
            break;
        }
        let g = j.transpose() * r;
        let free = free_variables(&x, &g, lower, upper);
        let delta = damped_step(&j, r, &d, &free, mu);
        let trial: Vec<f64> = (0..n)
            .map(|k| (x[k] + delta[k]).clamp(lower[k], upper[k]))
            .collect();
        let s = DVector::from_iterator(n, (0..n).map(|k| trial[k] - x[k]));
        let scaled_step = DVector::from_iterator(n, (0..n).map(|k| d[k] * s[k])).norm();
        let scaled_x = DVector::from_iterator(n, (0..n).map(|k| d[k] * x[k])).norm();
        let small_step = scaled_step <= STEP_TOLERANCE * (scaled_x + STEP_TOLERANCE);
        let predicted = c - cost(&(r + &j * &s));
        let evaluated = if predicted > 0.0 {
            problem.at(&trial, true)?
        } else {
            None
        };
        let (accepted, gain) = match &evaluated {
            Some(p) => {
                let rho = (c - cost(&p.residuals)) / predicted;
                (rho > ACCEPT_GAIN, Some(rho))
            }
            None => (false, None),
        };
        let trial_cost = evaluated.as_ref().map_or(f64::NAN, |p| cost(&p.residuals));
        let trial_residuals = evaluated
            .as_ref()
            .map(|p| p.residuals.iter().copied().collect());
        let actual = evaluated.as_ref().map(|_| c - trial_cost);
        let negligible = |x: f64| x.abs() <= REDUCTION_TOLERANCE * c;
        let no_reduction =
            predicted >= 0.0 && negligible(predicted) && actual.is_some_and(negligible);
        if let Some(p) = evaluated.filter(|_| accepted && !no_reduction) {
            let rho = gain.unwrap_or(1.0);
            mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
            nu = 2.0;
            x = trial;
            point = p;
            c = cost(&point.residuals);
            fresh = true;
            trials.push(Trial {
                cost: c,
                step_norm_scaled: scaled_step,
                damping: mu,
                gain_ratio: gain,
                accepted: true,
                values: x.clone(),
                residuals: trial_residuals,
            });
        } else {
            if !no_reduction {
                mu *= nu;
                nu *= 2.0;
            }
            trials.push(Trial {
                cost: trial_cost,
                step_norm_scaled: scaled_step,
                damping: mu,
                gain_ratio: gain,
                accepted: false,
                values: trial,
                residuals: trial_residuals,
            });
        }
        if no_reduction {
            outcome = Some(Outcome::SmallReduction);
        } else if small_step {
            outcome = Some(Outcome::SmallStep);
        }
    }
    Ok(FitResult {
        values: x,
        outcome: outcome.unwrap_or(Outcome::IterationLimit),
        trials,
        point,
    })
}

/// The variables not held at a bound by the gradient.
fn free_variables(x: &[f64], g: &DVector<f64>, lower: &[f64], upper: &[f64]) -> Vec<usize> {
    (0..x.len())
        .filter(|&k| !((x[k] <= lower[k] && g[k] > 0.0) || (x[k] >= upper[k] && g[k] < 0.0)))
        .collect()
}

/// δ over the `free` variables (zero elsewhere): the least-squares solution of
/// [J_F; √μ·D_F] δ = [−r; 0].
fn damped_step(j: &DMatrix<f64>, r: &DVector<f64>, d: &[f64], free: &[usize], mu: f64) -> Vec<f64> {
    let m = j.nrows();
    let f = free.len();
    let mut a = DMatrix::zeros(m + f, f);
    let mut b = DVector::zeros(m + f);
    for (col, &k) in free.iter().enumerate() {
        for i in 0..m {
            a[(i, col)] = j[(i, k)];
        }
        // a column that no target sees still gets a damping row, so the system has full rank
        a[(m + col, col)] = mu.sqrt() * if d[k] > 0.0 { d[k] } else { 1.0 };
    }
    for i in 0..m {
        b[i] = -r[i];
    }
    let svd = a.svd(true, true);
    let largest = svd.singular_values.max();
    let solution = svd
        .solve(&b, largest * f64::EPSILON * (m + f) as f64)
        .unwrap_or_else(|_| DVector::zeros(f));
    let mut delta = vec![0.0; j.ncols()];
    for (col, &k) in free.iter().enumerate() {
        delta[k] = solution[col];
    }
    delta
}
