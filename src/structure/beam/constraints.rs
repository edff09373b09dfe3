//! From the nodal degrees of freedom of the beam to the independent ones: the root condition
//! and the inextensibility of the elastic axis.
//!
//! Full DOFs: per node (B frame) x = (u_x, u_y, u_z, θ_x, θ_y, θ_z). Independent DOFs q: the
//! root rotations that are free (articulated: pitch θ_x, flap θ_y, lag θ_z; hingeless: only
//! those with a root spring), then per node i ≥ 1 (u_y, u_z, θ_x, θ_y, θ_z). The map is
//! x = T q:
//! - root node: the translation follows the hinge rotations through the rigid links from the
//!   hinges to the first station, d₀ = θ_y ŷ × ℓ_f + θ_z ẑ × ℓ_l (ℓ = root − hinge);
//!   hingeless: d₀ = 0;
//! - inextensible axis: element e (tangent t) keeps its length, t·(d_{e+1} − d_e) = 0, so
//!   u_x,{e+1} = u_x,e − (t_y Δu_y + t_z Δu_z)/t_x (t_x > 0 because radii increase).
//!
//! The user gives no axial stiffness: blades are axially stiff far beyond the frequencies of
//! interest, and this elimination is the exact inextensible limit (not a penalty).

use faer::Mat;
use nalgebra::Vector3;

use crate::structure::beam::geometry::BeamGeometry;
use crate::structure::distributed::BladeRoot;

/// A root rotation kept as an independent DOF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RootRotation {
    /// About the radial axis x (pitch bearing or torsional root spring).
    Pitch,
    /// About y (flap hinge or flap spring); a positive θ_y moves the blade down.
    Flap,
    /// About z (lag hinge or lag spring); a positive θ_z moves the blade forward (lead).
    Lag,
}

#[derive(Debug, Clone)]
pub(crate) struct Reduction {
    /// Full (6 per node) × independent.
    pub transform: Mat<f64>,
    /// Independent index of each free root rotation.
    pub root: Vec<(RootRotation, usize)>,
    /// Arms of the rigid links, root node minus hinge point (articulated only).
    pub flap_link_m: Vector3<f64>,
    pub lag_link_m: Vector3<f64>,
}

pub(crate) fn reduction(geometry: &BeamGeometry, root: &BladeRoot) -> Reduction {
    let p0 = geometry.nodes_m[0];
    let (free, flap_link_m, lag_link_m) = match root {
        BladeRoot::Articulated(a) => (
            vec![RootRotation::Pitch, RootRotation::Flap, RootRotation::Lag],
            p0 - Vector3::new(a.flap_hinge_offset_m, 0.0, 0.0),
            p0 - Vector3::new(a.lag_hinge_offset_m, 0.0, 0.0),
        ),
        BladeRoot::Hingeless(h) => {
            let mut free = Vec::new();
            if h.torsion_spring_n_m_rad.is_some() {
                free.push(RootRotation::Pitch);
            }
            if h.flap_spring_n_m_rad.is_some() {
                free.push(RootRotation::Flap);
            }
            if h.lag_spring_n_m_rad.is_some() {
                free.push(RootRotation::Lag);
            }
            (free, Vector3::zeros(), Vector3::zeros())
        }
    };
    let articulated = matches!(root, BladeRoot::Articulated(_));
    let nodes = geometry.nodes_m.len();
    let n_root = free.len();
    let n = n_root + 5 * (nodes - 1);
    let mut t = Mat::<f64>::zeros(6 * nodes, n);
    let root: Vec<(RootRotation, usize)> = free.iter().copied().zip(0..).collect();
    for &(kind, q) in &root {
        match kind {
            RootRotation::Pitch => t[(3, q)] = 1.0,
            RootRotation::Flap => {
                t[(4, q)] = 1.0;
                if articulated {
                    // θ_y ŷ × ℓ = θ_y (ℓ_z, 0, −ℓ_x).
                    t[(0, q)] = flap_link_m.z;
                    t[(2, q)] = -flap_link_m.x;
                }
            }
            RootRotation::Lag => {
                t[(5, q)] = 1.0;
                if articulated {
                    // θ_z ẑ × ℓ = θ_z (−ℓ_y, ℓ_x, 0).
                    t[(0, q)] = -lag_link_m.y;
                    t[(1, q)] = lag_link_m.x;
                }
            }
        }
    }
    for i in 1..nodes {
        let base = n_root + 5 * (i - 1);
        for k in 0..5 {
            t[(6 * i + 1 + k, base + k)] = 1.0;
        }
        let tangent = geometry.elements[i - 1].tangent();
        let (ry, rz) = (tangent.y / tangent.x, tangent.z / tangent.x);
        for q in 0..n {
            t[(6 * i, q)] = t[(6 * (i - 1), q)]
                - ry * (t[(6 * i + 1, q)] - t[(6 * (i - 1) + 1, q)])
                - rz * (t[(6 * i + 2, q)] - t[(6 * (i - 1) + 2, q)]);
        }
    }
    Reduction {
        transform: t,
        root,
        flap_link_m,
        lag_link_m,
    }
}
