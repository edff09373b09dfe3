//! The calibration's admission estimate (crate::analysis::cost): the trials' beam solves and
//! assemblies, the onset targets' sweep and the one-point sweeps of the targets under a model
//! at every evaluation, and the stored answer.

use super::Calibration;
use crate::analysis::cost::{BEAM_MODEL_S_PER_ELEMENT, BEAM_SOLVE_S_PER_N3, CostEstimate, Driver};
use crate::structure::BladeDefinition;

impl Calibration {
    /// The admission estimate: every trial step solves the blade at each distinct rotor speed
    /// twice (the named modes, and the assembled beam's eigenvectors for the derivatives) and
    /// assembles it twice more per variable; `max_iterations` + 3 evaluations at most (besides the
    /// trials, the start twice, once without derivatives, and the final report). An upper bound: the fit usually stops after a
    /// few trials (4 of the 50 allowed on examples/calibration-hingeless-synthetic.json).
    pub fn cost_estimate(&self) -> CostEstimate {
        let (dof, elements, modes) = match &self.blade {
            BladeDefinition::Distributed(b) => (
                5.0 * b.element_count as f64,
                b.element_count as f64,
                b.mode_count as f64,
            ),
            _ => (0.0, 0.0, 0.0),
        };
        let speeds = self.speeds_rad_s().len() as f64;
        let variables = self.design_variables.len() as f64;
        let evaluations = self.max_iterations as f64 + 3.0;
        let solve = BEAM_SOLVE_S_PER_N3 * dof.powi(3);
        let per_speed = 2.0 * solve + BEAM_MODEL_S_PER_ELEMENT * elements * (2.0 + 2.0 * variables);
        let drivers = vec![
            Driver {
                pointer: "/max_iterations".into(),
                value: self.max_iterations as f64,
            },
            Driver {
                pointer: "/targets".into(),
                value: speeds,
            },
            Driver {
                pointer: "/design_variables".into(),
                value: variables,
            },
            Driver {
                pointer: "/blade/element_count".into(),
                value: elements,
            },
        ];
        let records = evaluations
            * (ITERATION_BYTES + VALUE_BYTES * (variables + self.onset_targets.len() as f64));
        let stations = match &self.blade {
            BladeDefinition::Distributed(b) => b.stations.len() as f64,
            _ => 0.0,
        };
        let mut estimate = CostEstimate {
            work_s: evaluations * speeds * per_speed,
            work_drivers: drivers.clone(),
            largest_solve_s: solve,
            solve_drivers: vec![drivers[3].clone()],
            output_bytes: records
                + self.targets.len() as f64 * TARGET_BYTES
                + stations * STATION_BYTES
                + speeds * modes * MODE_BYTES,
            output_drivers: drivers,
        };
        if let Some(sweep) = self.onset_sweep_estimate() {
            // Every evaluation runs the onset targets' sweep, with the variables' sensitivities
            // (an upper bound: the start and the final report run it without them).
            estimate.work_s += evaluations * sweep.work_s;
            estimate.work_drivers.extend(sweep.work_drivers);
            if sweep.largest_solve_s > estimate.largest_solve_s {
                estimate.largest_solve_s = sweep.largest_solve_s;
                estimate.solve_drivers = sweep.solve_drivers;
            }
            // the calibrated flutter sweep's blade, and the results
            estimate.output_bytes +=
                stations * STATION_BYTES + self.onset_targets.len() as f64 * ONSET_TARGET_BYTES;
        }
        let points = self.point_sweep_estimates();
        for point in &points {
            // Every evaluation solves each speed of the targets under a model (with the
            // sensitivities, an upper bound as above).
            estimate.work_s += evaluations * point.work_s;
            if point.largest_solve_s > estimate.largest_solve_s {
                estimate.largest_solve_s = point.largest_solve_s;
                estimate.solve_drivers = point.solve_drivers.clone();
            }
        }
        if let Some(first) = points.first() {
            // A point sweep's one point is not the section's count: the targets' distinct
            // speeds drive their number.
            let speeds = Driver {
                pointer: if self.damping_targets.is_empty() {
                    "/targets".into()
                } else {
                    "/damping_targets".into()
                },
                value: points.len() as f64,
            };
            for d in &first.work_drivers {
                let d = if d.pointer == "/flutter_sweep/sweep/count" {
                    speeds.clone()
                } else {
                    d.clone()
                };
                if !estimate.work_drivers.iter().any(|o| o.pointer == d.pointer) {
                    estimate.work_drivers.push(d);
                }
            }
        }
        if self.has_aero_targets() {
            estimate.output_bytes += self.damping_targets.len() as f64 * TARGET_BYTES;
            if self.onset_targets.is_empty() {
                // the calibrated flutter sweep's blade
                estimate.output_bytes += stations * STATION_BYTES;
            }
        }
        estimate
    }

    /// The estimates of one evaluation's one-point sweeps (with the sensitivities).
    fn point_sweep_estimates(&self) -> Vec<CostEstimate> {
        let Some(section) = self.flutter_sweep.as_ref() else {
            return Vec::new();
        };
        let start = self.start_values();
        self.aero_speeds_rad_s()
            .into_iter()
            .filter_map(|omega| self.point_sweep(section, &start, true, omega).ok())
            .map(|sweep| self.relocated(sweep))
            .collect()
    }

    /// The estimate of one evaluation's onset sweep (with the sensitivities), its drivers'
    /// pointers into this document.
    fn onset_sweep_estimate(&self) -> Option<CostEstimate> {
        let section = self.flutter_sweep.as_ref()?;
        if self.onset_targets.is_empty() {
            return None;
        }
        let sweep = self.onset_sweep(section, &self.start_values(), true).ok()?;
        Some(self.relocated(sweep))
    }

    /// A sweep's estimate, its drivers' pointers into this document.
    fn relocated(&self, sweep: crate::analysis::flutter_sweep::FlutterSweep) -> CostEstimate {
        let mut e = crate::analysis::cost::estimate(
            &crate::analysis::AnalysisDocument::FlutterSweep(Box::new(sweep)),
        );
        let here = |d: &mut Vec<Driver>| {
            for driver in d.iter_mut() {
                driver.pointer = if let Some(rest) = driver.pointer.strip_prefix("/rotor/blade") {
                    format!("/blade{rest}")
                } else if driver.pointer.starts_with("/design_variables") {
                    driver.pointer.clone()
                } else {
                    format!("/flutter_sweep{}", driver.pointer)
                };
            }
        };
        here(&mut e.work_drivers);
        here(&mut e.solve_drivers);
        here(&mut e.output_drivers);
        e
    }
}

// Stored sizes measured on examples/calibration-hingeless-synthetic.json (3 variables, 12
// targets, 6 stations, 3 speeds × 6 modes; compact JSON, CSV and SVG).
/// One iteration record besides its values: JSON ≈ 160 B, CSV row ≈ 70 B.
const ITERATION_BYTES: f64 = 230.0;
/// One value in an iteration record: JSON ≈ 23 B, CSV ≈ 22 B.
const VALUE_BYTES: f64 = 45.0;
/// One target's result (JSON ≈ 231 B).
const TARGET_BYTES: f64 = 230.0;
/// One station of the calibrated document's blade (2785 B for 6).
const STATION_BYTES: f64 = 465.0;
/// One onset target's result (JSON 325 B on tests/physics/calibration.rs's synthetic onset
/// recovery).
const ONSET_TARGET_BYTES: f64 = 330.0;
/// One mode at one speed of the calibrated modes: JSON ≈ 281 B, the fan plot ≈ 550 B.
const MODE_BYTES: f64 = 830.0;
