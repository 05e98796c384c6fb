//! The workspace of one model: every buffer the algorithms write, allocated once.

use crate::cholesky::TreeFactor;
use crate::coupled_joint::CoupledTerms;
use crate::model::Model;
use crate::spatial::{Force, Inertia, Motion, Se3, Vector3};
use nalgebra::{DMatrix, DVector};

/// Preallocated results and scratch for the algorithms of one [`Model`].
///
/// Spatial quantities whose name starts with `o_` are expressed in **world axes about the world
/// origin** (so they add along the tree without transforms). Per-joint vectors have `njoints`
/// entries (index 0: the world, always zero); per-dof vectors have `nv`.
#[derive(Clone, Debug)]
pub struct Data {
    /// `[njoints]` world placement of each joint's body frame. Filled by `forward_kinematics`
    /// (and every algorithm that takes `q`).
    pub o_m_i: Vec<Se3>,
    /// `[nframes]` world placement of each frame. Filled by `update_frame_placements` and the
    /// frame functions.
    pub o_m_f: Vec<Se3>,
    /// `[nv]` joint motion subspace columns in the body frame of their joint. Constant kinds are
    /// written by `Data::new`; configuration-dependent ones by `forward_kinematics`.
    pub s_local: Vec<Motion>,
    /// `[nv]` motion subspace columns in world axes about the world origin: column k of the
    /// world-frame joint Jacobian. Filled by `forward_kinematics`.
    pub o_s: Vec<Motion>,
    /// `[njoints]` body inertias, world axes about the world origin. Filled by `forward_kinematics`.
    pub o_inertia: Vec<Inertia>,
    /// `[njoints]` `Ṡ q̇` of each joint in its body frame (zero for constant subspaces). Filled by
    /// `forward_kinematics_velocity`.
    pub c_local: Vec<Motion>,
    /// `[njoints]` a coupled joint's terms of `S(q)` from the placements' pass, for `Ṡ q̇` in the
    /// velocities' pass at the same q.
    pub(crate) coupled_terms: Vec<CoupledTerms>,
    /// `[njoints]` spatial velocity of each body. Filled by `forward_kinematics_velocity`.
    pub o_v: Vec<Motion>,
    /// `[njoints]` spatial acceleration of each body when `v̇ = 0` (the velocity-product, or
    /// bias, acceleration; no gravity). Filled by `forward_kinematics_velocity`.
    pub o_a_bias: Vec<Motion>,
    /// `[njoints]` spatial acceleration of each body for the `a` last passed (no gravity).
    /// Filled by `forward_kinematics_acceleration` and `rnea`.
    pub o_a: Vec<Motion>,
    /// `[njoints]` spatial force transmitted by each joint to its body (after the backward pass:
    /// the whole subtree's). Filled by `rnea`, `nonlinear_effects`, `gravity_torques`.
    pub o_f: Vec<Force>,
    /// `[njoints]` composite inertia of each subtree. Filled by `crba`.
    pub o_ycrb: Vec<Inertia>,
    /// `nv × nv` joint-space mass matrix M(q), both triangles. Filled by `crba`.
    pub mass_matrix: DMatrix<f64>,
    /// The factor M = Lᵀ D L along the tree (D's diagonal and L's rows packed along each dof's
    /// path to the root). Filled by `factorize_mass_matrix` (and `forward_dynamics`,
    /// `compute_all_terms`).
    pub mass_factor: TreeFactor,
    /// `[nv]` nonlinear effects `h = b + g` = rnea(q, v, 0). Filled by `nonlinear_effects`.
    pub nle: DVector<f64>,
    /// `[nv]` gravity torques g(q) = rnea(q, 0, 0). Filled by `gravity_torques`.
    pub gravity_torque: DVector<f64>,
    /// `[nv]` generalized forces of the last `rnea`.
    pub tau: DVector<f64>,
    /// `[nv]` accelerations of the last `forward_dynamics`.
    pub ddq: DVector<f64>,
    /// World position of the centre of mass. Filled by `center_of_mass`.
    pub com: Vector3<f64>,
    /// Kinetic energy \[J\]. Filled by `kinetic_energy`.
    pub kinetic_energy: f64,
    /// Potential energy in the model's gravity, zero at the world origin \[J\]. Filled by `potential_energy`.
    pub potential_energy: f64,
}

impl Data {
    pub fn new(model: &Model) -> Self {
        let nj = model.njoints();
        let nv = model.nv();
        let mut s_local = vec![Motion::zero(); nv];
        for j in &model.joints()[1..] {
            j.kind.constant_subspace(&mut s_local[j.idx_v..j.idx_v + j.nv]);
        }
        Self {
            o_m_i: vec![Se3::identity(); nj],
            o_m_f: vec![Se3::identity(); model.nframes()],
            s_local,
            o_s: vec![Motion::zero(); nv],
            o_inertia: vec![Inertia::zero(); nj],
            c_local: vec![Motion::zero(); nj],
            coupled_terms: vec![CoupledTerms::default(); nj],
            o_v: vec![Motion::zero(); nj],
            o_a_bias: vec![Motion::zero(); nj],
            o_a: vec![Motion::zero(); nj],
            o_f: vec![Force::zero(); nj],
            o_ycrb: vec![Inertia::zero(); nj],
            mass_matrix: DMatrix::zeros(nv, nv),
            mass_factor: TreeFactor::new(model),
            nle: DVector::zeros(nv),
            gravity_torque: DVector::zeros(nv),
            tau: DVector::zeros(nv),
            ddq: DVector::zeros(nv),
            com: Vector3::zeros(),
            kinetic_energy: 0.0,
            potential_energy: 0.0,
        }
    }
}
