//! Naming and description: every track is named after the in-vacuo mode that carries most of
//! its modal energy at the reference point, and a crossing is described by its eigenvector
//! (modal participation, the work table of crate::aeroelastic::work and the physical content).

use num_complex::Complex64;

use super::settings::{ModelSweep, NamedPairWork};
use crate::aero::AeroModel;
use crate::aeroelastic::problem::setup::{PointSetup, SweepParameter, SweepProblem};
use crate::aeroelastic::work::{self, PairWork};
use crate::error::AnalysisError;
use crate::structure::{ModalModel, ModeContent};

/// Index of the sweep point at which tracks are named: the one nearest the nominal rotor
/// speed, or the first point of an airspeed sweep.
pub(crate) fn reference_point(parameter: SweepParameter, values: &[f64]) -> usize {
    match parameter {
        SweepParameter::RotorSpeed { nominal_rad_s } => (0..values.len())
            .min_by(|&a, &b| {
                (values[a] - nominal_rad_s)
                    .abs()
                    .total_cmp(&(values[b] - nominal_rad_s).abs())
            })
            .unwrap_or(0),
        SweepParameter::Airspeed => 0,
    }
}

/// Names every track after the in-vacuo mode that carries most of its modal energy at the
/// reference point (one-to-one), so that "F2" is the mode an engineer calls F2 on the fan plot
/// at nominal speed, whatever it veers into elsewhere.
pub(crate) fn name_by_content(
    sweep: &mut ModelSweep,
    reference: usize,
    problem: &dyn SweepProblem,
) -> Result<(), AnalysisError> {
    let Some(point) = sweep.points.get(reference) else {
        return Ok(());
    };
    let structure = problem.setup_at(point.value)?.structure;
    let cost: Vec<Vec<f64>> = point
        .modes
        .iter()
        .map(|m| {
            let shares = modal_energy_shares(m.eigenvalue, &m.modal, &structure);
            shares.iter().map(|s| 1.0 - s).collect()
        })
        .collect();
    if cost.is_empty() || cost[0].len() < cost.len() {
        return Ok(());
    }
    let names: Vec<String> = crate::aeroelastic::assignment::assign(&cost)
        .into_iter()
        .map(|i| structure.modes[i].name.clone())
        .collect();
    for p in &mut sweep.points {
        for (m, name) in p.modes.iter_mut().zip(&names) {
            m.name.clone_from(name);
        }
    }
    Ok(())
}

/// Modal energy of each in-vacuo mode in an eigenvector, as shares: kinetic plus strain,
/// ½(|s|² + ω_i²)·|q_i|²·M_ii. The diagonal is exact for mass-normalised modes (every beam and
/// modal blade); for the typical section's physical coordinates (h, α), whose mass matrix
/// couples them, the cross terms are not attributed to either. Kinetic energy alone would hide
/// a stiff torsion mode, whose small modal amplitude still carries much of the section's pitch.
fn modal_energy_shares(s: Complex64, modal: &[Complex64], structure: &ModalModel) -> Vec<f64> {
    let s2 = s.norm_sqr();
    let energy: Vec<f64> = (0..structure.mode_count())
        .map(|i| {
            let w2 = structure.modes[i].frequency_rad_s.powi(2);
            0.5 * (s2 + w2) * modal[i].norm_sqr() * structure.mass[(i, i)].abs()
        })
        .collect();
    let sum: f64 = energy.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    energy.into_iter().map(|e| e / sum).collect()
}

/// Named, sorted shares.
fn named(structure: &ModalModel, shares: &[f64]) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = structure
        .modes
        .iter()
        .zip(shares)
        .map(|(info, e)| (info.name.clone(), *e))
        .collect();
    v.sort_by(|x, y| y.1.total_cmp(&x.1));
    v
}

/// The parts of a crossing that its eigenvector gives.
pub(crate) struct Described {
    pub(crate) participation: Vec<(String, f64)>,
    pub(crate) amplitude_participation: Vec<(String, f64)>,
    pub(crate) work_pairs: Vec<NamedPairWork>,
    pub(crate) coupled_with: String,
    pub(crate) content: ModeContent,
    pub(crate) tip_pitch: Option<f64>,
}

impl Described {
    /// The mode that carries most of the eigenvector's modal energy: the root's name by
    /// content (docs/MODEL.md §5.5).
    pub(crate) fn dominant_mode(&self) -> Option<String> {
        self.participation.first().map(|(name, _)| name.clone())
    }
}

/// What the eigenvector (`s`, modal part `modal`) of a crossing at `setup` gives for `model`
/// at `periodicity`: participation, work table and content ([`work::describe`]).
pub(crate) fn described(
    setup: &PointSetup,
    model: AeroModel,
    periodicity: f64,
    s: Complex64,
    modal: &[Complex64],
) -> Result<Described, AnalysisError> {
    let structure = &setup.structure;
    let d = work::describe(
        structure,
        &setup.strips_for(model, periodicity),
        s,
        modal,
        setup.rotor.is_some(),
    )?;
    let name = |i: usize| structure.modes[i].name.clone();
    let work_pairs = d
        .work_pairs
        .iter()
        .map(|p: &PairWork| NamedPairWork {
            modes: (name(p.modes.0), name(p.modes.1)),
            work: p.work,
            share: p.share,
        })
        .collect();
    let amplitude_participation = named(structure, &d.amplitude_shares);
    Ok(Described {
        participation: named(structure, &modal_energy_shares(s, modal, structure)),
        amplitude_participation,
        coupled_with: work::coupling_name(structure, &d.work_pairs),
        work_pairs,
        content: d.content,
        tip_pitch: d.tip_pitch_deg_per_tip_flap_percent_r,
    })
}
