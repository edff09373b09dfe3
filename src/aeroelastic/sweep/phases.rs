//! Inter-blade phase (docs/MODEL.md §3.6a): a rotor's blades as a rotor has them.
//!
//! An N_b-bladed rotor in axial flight is cyclically symmetric, so its linear motions separate
//! by inter-blade phase index n = 0 … N_b−1: blade k (k = 0 … N_b−1, counted in the direction
//! of rotation) moves as `q_k(t) = Re{q̂·e^{i(ωt + 2πnk/N_b)}}`, the same shape q̂ on every
//! blade with the phase 2πnk/N_b. Each index is an independent eigenproblem of one blade's
//! size. Names (docs/MODEL.md §5):
//!
//! - n = 0, **collective**: all blades in phase;
//! - n = 1 and n = N_b − 1, **cyclic** (N_b ≥ 2): the disk tilts (in the rotating frame the
//!   tilt's frequency is ω; in the non-rotating frame it is ω ± Ω);
//! - n = N_b/2 for even N_b ≥ 4, **differential**: neighbouring blades in opposite phase,
//!   reactionless at the hub (for N_b = 2 the index 1 tilts the disk and is named cyclic);
//! - any other index is named "n = k".
//!
//! # What each index sees of the rotor's aerodynamics
//!
//! - **Uniform inflow (Carpenter-Fridovich, Eq. 10).** Its driving thrust perturbation is
//!   the sum over the blades, `Σ_k e^{i2πnk/N_b}·δT̂ = N_b·δT̂` for n = 0 and exactly 0 for every
//!   n ≠ 0. So n = 0 couples the inflow state as the collective analysis always has, and an
//!   index n ≠ 0 does not drive it: its strips carry no inflow state
//!   ([`crate::aeroelastic::problem::setup::PointSetup::strips_for`]), under every model.
//! - **No cyclic inflow (the choice made here).** The cyclic indices would drive the
//!   first-harmonic inflow of Pitt-Peters (the disk's pitch and roll inflow states, Peters &
//!   HaQuang 1988; Johnson, Rotorcraft Aeromechanics §11), seen by the blade at ω ± Ω. It is
//!   not modelled: a cyclic index sees the blade airfoil's Wagner lift only. What that leaves
//!   out is the cyclic inflow's feedback: the first-harmonic states (apparent mass 16/(45π)
//!   against the uniform state's 8/(3π), and in hover the mean inflow's momentum damping)
//!   lag the tilting disk's thrust moment and lower the cyclic lift deficiency the way
//!   Wagner+ lowers the collective one, at the frequencies ω ± Ω of the non-rotating frame.
//!   The differential and the other indices drive no inflow under either model.
//! - **Wake periodicity (Eq. 11 per index).** The wake of the preceding blade, k+1, returns
//!   under blade k after the rotor turns 2π/N_b, lagging blade k's motion by 2π(ν − n)/N_b
//!   (ν = ω/Ω), so the real factor of index n is `P_n = cos(2π(ν − n)/N_b)`
//!   ([`crate::aero::inflow::blade_phase_periodicity_factor`]); the set of factors over all n
//!   is the same whichever way n is counted. At n = 0 it scales the inflow state's
//!   contribution to the downwash (the paper's Eq. 11 and Figure 10, unchanged).
//! - **The returning wake at n ≠ 0 (Wagner++ only).** There is no inflow state for P_n to
//!   scale off the collective, but the layers the preceding blades shed still pass under the
//!   blade: Loewy's (1957) theory, which the paper's P stands for (its Eq. 11 is the phase
//!   e^{i2πm} of Loewy's W, Figure 12 compares with C'), gives every index the lift deficiency
//!
//!   ```text
//!       C'(k, h, m_n) = [H1 + 2·J1·W] / [H1 + i·H0 + 2·(J1 + i·J0)·W],
//!       W = 1/(e^{kh}·e^{i2πm_n} − 1),   m_n = (ν − n)/N_b,   cos(2πm_n) = P_n
//!   ```
//!
//!   (crate::aero::loewy; ν = ω/Ω under `periodicity.frequency = mode`, 0 under `trim`;
//!   k = ωb/U and h = 2π|λ0 + λ_c|R/(N_b·b) per strip, from its trim inflow). The method is
//!   the p-k one: at the mode's own damped frequency ω each strip's circulatory lift gets
//!   ΔC = C'(k, h, m_n) − C_J(k) (C_J the Jones states' own deficiency) as the real
//!   feed-through ΔC_r·w + (ΔC_i/ω)·ẇ on the motion's 3/4-chord downwash
//!   ([`crate::aero::strip::ReturningWake`]: aerodynamic stiffness, damping and, through ḧ, α̈
//!   and v̈, mass), whose transfer ΔC_r + ΔC_i·s/ω is ΔC at s = iω; ω is iterated per mode
//!   until Im s = ω (crate::aeroelastic::periodicity::returning_wake). So at zero damping, the flutter boundary,
//!   the strip's circulatory lift is exactly Loewy's (tests/physics/returning_wake.rs; HP-1 with the
//!   correction flutters where p-k with the same C' does, crate::aeroelastic::system tests);
//!   off it, like p-k, the aerodynamics is that of the frequency, not of the growing
//!   oscillation. Where the wake is far (h → ∞) C' is Theodorsen's C(k), so Wagner++ at n ≠ 0
//!   is then Theodorsen's strip, not Jones's approximation of it (they differ by at most 2 % of
//!   the quasi-steady lift, Figure 5). As k → 0 at n ≠ 0 (m_n not an integer) C' → 1: no
//!   quasi-steady lift deficiency, as there is no uniform inflow for the index to drive.
//! - **n = 0 keeps the paper's model, and why.** At the collective the returning wake is
//!   already the inflow state read with P_0 (Carpenter-Fridovich, Eqs. 10-15); adding Loewy's
//!   correction would count the same wake twice, so Wagner++ at n = 0 is unchanged and the two
//!   models differ there. Their low-frequency limits show how: Loewy's at integer m is Miller's
//!   1/(1 + π/h) = 1/(1 + g/(2λ0)) (g = N_b·b/R for the thin airfoil, docs/MODEL.md §3.3), the
//!   secant deficiency of Table 3, while the linearised inflow state gives the incremental
//!   1/(1 + g/(4|λ0| + 2λ_c)) (MODEL.md §3.5): Loewy's wake keeps its spacing when the thrust
//!   changes, momentum theory lets the inflow, and with it the spacing, respond. Away from
//!   k → 0 the real factor P_0 keeps the phase's sign but not Loewy's amplitude minima
//!   (MODEL.md §3.6).
//! - **Wagner and Wagner+ are unchanged**: neither carries a returning wake; at n ≠ 0 both are
//!   Wagner's system (no cyclic inflow, above).
//!
//! # Cost
//!
//! For n ≠ 0, Wagner and Wagner+ are the same system (no inflow state), so it is solved once,
//! under Wagner, and reported under each name ([`solved_models`], [`expand`]); Wagner++ there
//! is its own system, solved per index with a per-mode wake iteration
//! (crate::aeroelastic::periodicity::returning_wake): dense re-solves under `solver: dense` (2-6 per mode
//! and point on 7ad-like), Newton on the reduced problem under `fast`, with one dense solve
//! per point for the aerodynamic roots. A model without inflow state (quasi-steady,
//! Wagner) has the same system at every index (nothing else in it depends on n), so it is
//! solved at the first index that needs it and reused at the others ([`solved_per_phase`],
//! [`KeptSweeps`], [`assemble_index`]).
//!
//! # Left out
//!
//! The work table (crate::aeroelastic::work) and an untracked oscillatory root's own
//! periodicity (crate::aeroelastic::periodicity::own) are evaluated without the returning wake at n ≠ 0 (their
//! system is built from P alone); the onsets and modes are not.

use serde::Serialize;

use super::settings::{Crossing, ModelSweep, SweepResult, SystemSource};
use crate::aero::AeroModel;
use crate::aeroelastic::problem::setup::{RotorContext, SweepParameter};
use crate::aeroelastic::problem::solution::SolveCounts;
use crate::error::AnalysisError;

/// An inter-blade phase index and its name.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, utoipa::ToSchema)]
pub struct BladePhase {
    pub index: u32,
    /// `collective`, `cyclic`, `differential` or `n = k`.
    pub name: String,
}

impl BladePhase {
    pub fn new(index: u32, blade_count: u32) -> Self {
        Self {
            index,
            name: phase_name(index, blade_count),
        }
    }
}

/// The name of index `n` of an `blade_count`-bladed rotor (see the module documentation).
pub fn phase_name(n: u32, blade_count: u32) -> String {
    if n == 0 {
        "collective".into()
    } else if n == 1 || n + 1 == blade_count {
        "cyclic".into()
    } else if blade_count.is_multiple_of(2) && 2 * n == blade_count {
        "differential".into()
    } else {
        format!("n = {n}")
    }
}

/// Every index of an `blade_count`-bladed rotor, 0 … N_b−1.
pub fn all_phases(blade_count: u32) -> Vec<u32> {
    (0..blade_count).collect()
}

/// The model whose system `model` has at an index that does not drive the inflow: without the
/// inflow state Wagner+ and Wagner++ (whose factor P scales that state alone) are Wagner;
/// Loewy's model is its own at every index.
pub fn representative(model: AeroModel, drives_inflow: bool) -> AeroModel {
    if drives_inflow || model == AeroModel::QuasiSteady || model.has_returning_wake() {
        model
    } else {
        AeroModel::Wagner
    }
}

/// The distinct models to solve at an index, in the order first asked for.
pub fn solved_models(models: &[AeroModel], drives_inflow: bool) -> Vec<AeroModel> {
    let mut out = Vec::new();
    for &m in models {
        let r = representative(m, drives_inflow);
        if !out.contains(&r) {
            out.push(r);
        }
    }
    out
}

/// The sweep of the solved models (and one item per crossing, e.g. its discretisation
/// check) reported under every requested model: each requested model gets its
/// representative's points and crossings under its own name (off the collective Wagner+ and
/// Wagner++ get Wagner's; Loewy's model is always its own). The eigen-solves are counted once,
/// on the first model reported from each solved sweep. `rotor` names the index; its rotor
/// speed is replaced by each point's own.
pub fn expand<T: Clone>(
    solved: SweepResult,
    per_crossing: Vec<T>,
    requested: &[AeroModel],
    rotor: RotorContext,
) -> (SweepResult, Vec<T>) {
    let drives = rotor.drives_uniform_inflow();
    let mut models = Vec::with_capacity(requested.len());
    let mut counted: Vec<AeroModel> = Vec::new();
    let mut crossings = Vec::new();
    let mut items = Vec::new();
    for &m in requested {
        let r = representative(m, drives);
        let Some(source) = solved.models.iter().find(|s| s.model == r) else {
            continue;
        };
        let mut copy: ModelSweep = source.clone();
        copy.model = m;
        if counted.contains(&r) {
            copy.solves = SolveCounts::default();
            copy.same_system_as = source.same_system_as.or(Some(SystemSource {
                aero_model: r,
                blade_phase: Some(rotor.blade_phase),
            }));
        } else {
            counted.push(r);
        }
        models.push(copy);
        for (c, item) in solved.crossings.iter().zip(&per_crossing) {
            if c.model == r {
                let mut c = c.clone();
                c.model = m;
                crossings.push(c);
                items.push(item.clone());
            }
        }
    }
    let mut order: Vec<usize> = (0..crossings.len()).collect();
    order.sort_by(|&x, &y| crossings[x].value.total_cmp(&crossings[y].value));
    let crossings_sorted = order.iter().map(|&i| crossings[i].clone()).collect();
    let items_sorted = order.iter().map(|&i| items[i].clone()).collect();
    (
        SweepResult {
            parameter: solved.parameter,
            models,
            crossings: crossings_sorted,
        },
        items_sorted,
    )
}

/// The models newly solved at each of `phases`; one entry, `models`, off a rotor (no
/// phases). Off the collective the three Wagner models are one system ([`solved_models`]),
/// and a model that does not depend on the index (quasi-steady, Wagner: no inflow state, no
/// returning wake) has the same system at every index, so it is solved at the first index
/// that needs it and reused at the others.
pub fn solved_per_phase(models: &[AeroModel], phases: &[u32]) -> Vec<Vec<AeroModel>> {
    if phases.is_empty() {
        return vec![models.to_vec()];
    }
    let mut done: Vec<AeroModel> = Vec::new();
    phases
        .iter()
        .map(|&n| {
            let new: Vec<AeroModel> = solved_models(models, n == 0)
                .into_iter()
                .filter(|m| !done.contains(m))
                .collect();
            done.extend(new.iter().filter(|m| !m.depends_on_blade_phase()));
            new
        })
        .collect()
}

/// One solved model's sweep at an index with what travels with it: an item `C` per crossing
/// (e.g. its discretisation check) and an item `M` for the model (e.g. its modes'
/// sensitivities).
#[derive(Debug, Clone)]
pub struct ModelPiece<C, M> {
    pub sweep: ModelSweep,
    pub crossings: Vec<(Crossing, C)>,
    pub model_item: M,
}

/// The pieces of the index-independent models (no inflow state, no returning wake), kept from the index that
/// solved them for the indices that reuse them ([`solved_per_phase`]).
#[derive(Debug)]
pub struct KeptSweeps<C, M>(Vec<ModelPiece<C, M>>);

impl<C, M> Default for KeptSweeps<C, M> {
    fn default() -> Self {
        Self(Vec::new())
    }
}

/// One index's sweep as reported: the index (none off a rotor), each requested model's
/// sweep and the crossings in parameter order with their items, and per reported model its
/// representative's model item.
#[derive(Debug)]
pub struct IndexSweep<C, M> {
    pub phase: Option<BladePhase>,
    pub result: SweepResult,
    pub items: Vec<C>,
    pub model_items: Vec<M>,
}

/// The sweep of one index reported under every model in `requested`, from the pieces
/// `solved` there and those `kept` from earlier indices (a newly solved index-independent
/// piece is kept, its solves counted once: a reused copy cost no eigen-solves). `rotor` is the
/// index as the sweep saw it and `phase` its index n, both `None` off a rotor.
pub fn assemble_index<C: Clone, M: Clone + Default>(
    solved: Vec<ModelPiece<C, M>>,
    kept: &mut KeptSweeps<C, M>,
    requested: &[AeroModel],
    parameter: SweepParameter,
    index: Option<(u32, RotorContext)>,
) -> Result<IndexSweep<C, M>, AnalysisError> {
    let representatives = match index {
        Some((n, _)) => solved_models(requested, n == 0),
        None => requested.to_vec(),
    };
    let mut models = Vec::with_capacity(representatives.len());
    let mut model_items = Vec::with_capacity(representatives.len());
    let mut crossings: Vec<(Crossing, C)> = Vec::new();
    for m in representatives {
        let piece = solved
            .iter()
            .find(|p| p.sweep.model == m)
            .or_else(|| kept.0.iter().find(|p| p.sweep.model == m))
            .cloned()
            .ok_or_else(|| AnalysisError::numerical(format!("no sweep of {} was run", m.name())))?;
        if !m.depends_on_blade_phase() && !kept.0.iter().any(|p| p.sweep.model == m) {
            let mut copy = piece.clone();
            copy.sweep.solves = SolveCounts::default();
            copy.sweep.same_system_as = Some(SystemSource {
                aero_model: m,
                blade_phase: index.map(|(n, _)| n),
            });
            kept.0.push(copy);
        }
        model_items.push((piece.sweep.model, piece.model_item));
        models.push(piece.sweep);
        crossings.extend(piece.crossings);
    }
    crossings.sort_by(|x, y| x.0.value.total_cmp(&y.0.value));
    let (crossings, items): (Vec<Crossing>, Vec<C>) = crossings.into_iter().unzip();
    let result = SweepResult {
        parameter,
        models,
        crossings,
    };
    let (result, items, phase) = match index {
        Some((n, rotor)) => {
            let (r, c) = expand(result, items, requested, rotor);
            (r, c, Some(BladePhase::new(n, rotor.blade_count)))
        }
        None => (result, items, None),
    };
    let drives_inflow = index.is_none_or(|(_, r)| r.drives_uniform_inflow());
    // Each reported model has its representative's points ([`expand`]).
    let model_items = result
        .models
        .iter()
        .map(|m| {
            let source = representative(m.model, drives_inflow);
            model_items
                .iter()
                .find(|(s, _)| *s == source)
                .map(|(_, item)| item.clone())
                .unwrap_or_default()
        })
        .collect();
    Ok(IndexSweep {
        phase,
        result,
        items,
        model_items,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_of_the_indices() {
        let names: Vec<String> = (0..4).map(|n| phase_name(n, 4)).collect();
        assert_eq!(names, ["collective", "cyclic", "differential", "cyclic"]);
        let names: Vec<String> = (0..6).map(|n| phase_name(n, 6)).collect();
        assert_eq!(
            names,
            [
                "collective",
                "cyclic",
                "n = 2",
                "differential",
                "n = 4",
                "cyclic"
            ]
        );
        assert_eq!(phase_name(1, 2), "cyclic");
        assert_eq!(all_phases(1), vec![0]);
        assert_eq!(all_phases(3), vec![0, 1, 2]);
    }

    #[test]
    fn off_the_collective_the_wagner_models_are_wagner_and_loewy_its_own() {
        assert_eq!(
            solved_models(&AeroModel::ALL, true),
            AeroModel::ALL.to_vec()
        );
        assert_eq!(
            solved_models(&AeroModel::ALL, false),
            vec![AeroModel::QuasiSteady, AeroModel::Wagner, AeroModel::Loewy]
        );
        assert_eq!(
            solved_models(&[AeroModel::WagnerInflowPeriodic], false),
            vec![AeroModel::Wagner]
        );
    }

    #[test]
    fn loewy_is_solved_at_every_index_and_wagner_once() {
        let models = [
            AeroModel::Wagner,
            AeroModel::WagnerInflowPeriodic,
            AeroModel::Loewy,
        ];
        assert_eq!(
            solved_per_phase(&models, &[0, 1, 2]),
            vec![
                models.to_vec(),
                vec![AeroModel::Loewy],
                vec![AeroModel::Loewy]
            ]
        );
    }
}
