//! Global matrices of the rotating beam in independent coordinates q (see `constraints`):
//! M q̈ + (G + D) q̇ + K q = Tᵀ f, with G the Coriolis matrix, D the lag damper, and
//! K = elastic + geometric (tension) + centrifugal section terms + root springs + the tension
//! acting on the rigid hinge links.
//!
//! **Dependence on the rotor speed.** The tension, the section's centrifugal terms and the
//! links' tension are all proportional to Ω², the Coriolis matrix to Ω, and nothing else
//! depends on Ω, so K(Ω) = K0 + Ω²K1 and G(Ω) = ΩG1 exactly. The stiffness is therefore
//! assembled in two parts, [`BeamMatrices::elastic_stiffness`] (K0: elastic and root springs)
//! and [`BeamMatrices::rotating_stiffness`] (Ω²K1 at the assembly's rate): assembled once at
//! Ω = 1 they give K1 and G1 for a whole sweep (`beam/rotating.rs`).
//!
//! Element algebra is nalgebra's fixed-size (12×12, 6×6); the assembled matrices are faer's.

use faer::Mat;
use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::structure::beam::constraints::{Reduction, RootRotation, reduction};
use crate::structure::beam::element::{
    GAUSS_4, Matrix12, elastic_stiffness, geometric_stiffness, interpolation, to_local,
};
use crate::structure::beam::geometry::{BeamGeometry, ElementGeometry, beam_geometry};
use crate::structure::beam::section_inertia::{Rotation, SectionInertia, section_matrices};
use crate::structure::distributed::{BladeRoot, DistributedBlade};

/// Gauss–Legendre, three points on [0, 1].
const GAUSS_3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Lumped nodal inertia, used only to split a mode's kinetic energy into flap, lag, torsion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NodeInertia {
    pub mass_kg: f64,
    pub polar_kg_m2: f64,
    pub tangent: Vector3<f64>,
}

#[derive(Debug, Clone)]
pub(crate) struct BeamMatrices {
    pub geometry: BeamGeometry,
    pub reduction: Reduction,
    pub mass: Mat<f64>,
    /// Coriolis matrix at the assembly's rotor speed (skew-symmetric, ∝ Ω).
    pub gyroscopic: Mat<f64>,
    /// The lag damper (constant).
    pub damping: Mat<f64>,
    /// K0: elastic stiffness and root springs (independent of Ω).
    pub elastic_stiffness: Mat<f64>,
    /// Ω²K1 at the assembly's rotor speed: tension, section centrifugal terms, link tension.
    pub rotating_stiffness: Mat<f64>,
    pub nodes: Vec<NodeInertia>,
}

impl BeamMatrices {
    /// K = K0 + Ω²K1 at the assembly's rotor speed.
    pub fn stiffness(&self) -> Mat<f64> {
        &self.elastic_stiffness + &self.rotating_stiffness
    }
}

/// Tᵀ A T (the reduction to the independent coordinates).
fn reduce(t: &Mat<f64>, a: &Mat<f64>) -> Mat<f64> {
    t.transpose() * (a * t)
}

/// ½(A + Aᵀ) and ½(A − Aᵀ): removes the round-off asymmetry of Tᵀ A T.
fn symmetric(a: Mat<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}
fn skew_symmetric(a: Mat<f64>) -> Mat<f64> {
    Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] - a[(j, i)]))
}

/// Unit rotation axis in the blade frame: the blade is tilted up by the precone β_p, so the
/// hub's up axis has B components (sin β_p, 0, cos β_p).
pub(crate) fn rotation_axis(precone_rad: f64) -> Vector3<f64> {
    Vector3::new(precone_rad.sin(), 0.0, precone_rad.cos())
}

fn section_inertia(
    blade: &DistributedBlade,
    element: &ElementGeometry,
    xi: f64,
) -> (SectionInertia, Vector3<f64>) {
    let position = element.point(xi);
    let s = blade.beam_section_at(position.x);
    (
        SectionInertia {
            mass_kg_m: s.mass_per_length_kg_m,
            cg_ahead_of_ea_m: s.cg_ahead_of_ea_m,
            polar_inertia_kg_m: s.torsional_inertia_kg_m,
            flapwise_inertia_kg_m: s.flapwise_inertia_kg_m,
            chord_direction: element.chord_direction(),
            normal_direction: element.normal_direction(),
        },
        position,
    )
}

/// Steady centrifugal force per length at ξ: Ω² P (m r₀ + m e ĉ) [N/m].
fn centrifugal_force_density(
    blade: &DistributedBlade,
    element: &ElementGeometry,
    xi: f64,
    rotation: &Rotation,
) -> Vector3<f64> {
    let (s, r0) = section_inertia(blade, element, xi);
    let first_moment = r0 * s.mass_kg_m + s.chord_direction * (s.mass_kg_m * s.cg_ahead_of_ea_m);
    rotation.projector() * first_moment * rotation.rate_rad_s.powi(2)
}

fn integrate_force(
    blade: &DistributedBlade,
    element: &ElementGeometry,
    from_xi: f64,
    rotation: &Rotation,
) -> Vector3<f64> {
    let span = 1.0 - from_xi;
    GAUSS_3
        .iter()
        .map(|&(s, w)| {
            centrifugal_force_density(blade, element, from_xi + span * s, rotation)
                * (w * span * element.length_m)
        })
        .sum()
}

pub(crate) fn assemble(
    blade: &DistributedBlade,
    rotor_speed_rad_s: f64,
    collective_rad: f64,
) -> BeamMatrices {
    let geometry = beam_geometry(blade, collective_rad);
    let rotation = Rotation {
        rate_rad_s: rotor_speed_rad_s,
        axis: rotation_axis(blade.precone_deg.to_radians()),
    };
    let elements = &geometry.elements;
    let n_full = 6 * geometry.nodes_m.len();

    // Centrifugal force carried through the inboard end of each element (outboard sum).
    let element_force: Vec<Vector3<f64>> = elements
        .iter()
        .map(|e| integrate_force(blade, e, 0.0, &rotation))
        .collect();
    let mut outboard = vec![Vector3::zeros(); elements.len() + 1];
    for i in (0..elements.len()).rev() {
        outboard[i] = outboard[i + 1] + element_force[i];
    }

    let mut mass = Mat::<f64>::zeros(n_full, n_full);
    let mut gyroscopic = Mat::<f64>::zeros(n_full, n_full);
    let mut elastic = Mat::<f64>::zeros(n_full, n_full);
    let mut rotating = Mat::<f64>::zeros(n_full, n_full);
    let mut nodes = vec![
        NodeInertia {
            mass_kg: 0.0,
            polar_kg_m2: 0.0,
            tangent: Vector3::zeros(),
        };
        geometry.nodes_m.len()
    ];

    for (index, element) in elements.iter().enumerate() {
        let l = element.length_m;
        let te = to_local(&element.frame);
        let tangent = element.tangent();
        let k_elastic = elastic_stiffness(l, |xi| {
            let s = blade.beam_section_at(element.point(xi).x);
            (
                s.flap_stiffness_n_m2,
                s.lag_stiffness_n_m2,
                s.torsion_stiffness_n_m2,
            )
        });
        let k_geometric = geometric_stiffness(l, |xi| {
            tangent.dot(&(outboard[index + 1] + integrate_force(blade, element, xi, &rotation)))
        });
        let k_el: Matrix12 = te.transpose() * k_elastic * te;
        let mut k_e: Matrix12 = te.transpose() * k_geometric * te;
        let mut m_e = Matrix12::zeros();
        let mut g_e = Matrix12::zeros();
        // Section motion in B: a_B = diag(Λᵀ, Λᵀ) · N(ξ) · Tₑ · q_B.
        let mut back = SMatrix::<f64, 6, 6>::zeros();
        let lt: Matrix3<f64> = element.frame.transpose();
        back.fixed_view_mut::<3, 3>(0, 0).copy_from(&lt);
        back.fixed_view_mut::<3, 3>(3, 3).copy_from(&lt);
        for (xi, w) in GAUSS_4 {
            let (inertia, position) = section_inertia(blade, element, xi);
            let sm = section_matrices(&inertia, &position, &tangent, &rotation);
            let h = back * interpolation(xi, l) * te;
            let ht = h.transpose();
            m_e += (w * l) * ht * sm.mass * h;
            g_e += (w * l) * ht * sm.gyroscopic * h;
            k_e += (w * l) * ht * sm.centrifugal_stiffness * h;
        }
        let offset = 6 * index;
        for r in 0..12 {
            for c in 0..12 {
                mass[(offset + r, offset + c)] += m_e[(r, c)];
                gyroscopic[(offset + r, offset + c)] += g_e[(r, c)];
                elastic[(offset + r, offset + c)] += k_el[(r, c)];
                rotating[(offset + r, offset + c)] += k_e[(r, c)];
            }
        }
        for (node, xi) in [(index, 0.0), (index + 1, 1.0)] {
            let s = blade.beam_section_at(element.point(xi).x);
            nodes[node].mass_kg += 0.5 * l * s.mass_per_length_kg_m;
            nodes[node].polar_kg_m2 += 0.5 * l * s.torsional_inertia_kg_m;
            nodes[node].tangent += 0.5 * tangent;
        }
    }
    for node in nodes.iter_mut() {
        node.tangent = node.tangent.normalize();
    }

    let reduction = reduction(&geometry, &blade.root);
    let t = &reduction.transform;
    let mass_r = reduce(t, &mass);
    let gyro_r = reduce(t, &gyroscopic);
    let mut elastic_r = reduce(t, &elastic);
    let mut rotating_r = reduce(t, &rotating);
    let n = mass_r.nrows();
    let mut damping_r = Mat::<f64>::zeros(n, n);

    let root_force = outboard[0];
    for &(kind, q) in &reduction.root {
        match &blade.root {
            BladeRoot::Articulated(a) => match kind {
                RootRotation::Pitch => elastic_r[(q, q)] += a.pitch_link_stiffness_n_m_rad,
                RootRotation::Flap => {
                    let arm = reduction.flap_link_m;
                    elastic_r[(q, q)] += a.flap_hinge_spring_n_m_rad;
                    rotating_r[(q, q)] += root_force.dot(&arm) - root_force.y * arm.y;
                }
                RootRotation::Lag => {
                    let arm = reduction.lag_link_m;
                    elastic_r[(q, q)] += a.lag_hinge_spring_n_m_rad;
                    rotating_r[(q, q)] += root_force.dot(&arm) - root_force.z * arm.z;
                    damping_r[(q, q)] += a.lag_damper_n_m_s_rad;
                }
            },
            BladeRoot::Hingeless(h) => {
                let k = match kind {
                    RootRotation::Pitch => h.torsion_spring_n_m_rad,
                    RootRotation::Flap => h.flap_spring_n_m_rad,
                    RootRotation::Lag => h.lag_spring_n_m_rad,
                };
                elastic_r[(q, q)] += k.unwrap_or(0.0);
            }
        }
    }
    BeamMatrices {
        geometry,
        reduction,
        mass: symmetric(mass_r),
        gyroscopic: skew_symmetric(gyro_r),
        damping: damping_r,
        elastic_stiffness: symmetric(elastic_r),
        rotating_stiffness: symmetric(rotating_r),
        nodes,
    }
}
