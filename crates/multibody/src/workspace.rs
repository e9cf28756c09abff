//! Scratch memory of the algorithms ([`Workspace`]), allocated once per model: no algorithm allocates
//! per call (Pinocchio's `Data`).

use crate::model::Model;
use crate::spatial::{SpatialForce, SpatialMotion, Transform};
use nalgebra::{DMatrix, DVector, Matrix6};

/// Per-model scratch memory and the results of the last algorithm calls. Fields are public so callers can
/// read intermediate quantities (placements, velocities); they are overwritten by every call.
#[derive(Clone, Debug)]
pub struct Workspace {
    /// `parent_from_body` of each body (joint placement times joint transform).
    pub parent_from_body: Vec<Transform>,
    /// `world_from_body` of each body.
    pub world_from_body: Vec<Transform>,
    /// Motion subspace of each joint in its body frame (first nv columns used). Constant subspaces are
    /// written once here; kinematics refreshes only the configuration-dependent ones.
    pub motion_subspace: Vec<Matrix6<f64>>,
    /// Body spatial velocities (body frames).
    pub velocity: Vec<SpatialMotion>,
    /// Body spatial accelerations (body frames).
    pub acceleration: Vec<SpatialMotion>,
    /// Body forces transmitted through the joints (RNEA), body frames.
    pub force: Vec<SpatialForce>,
    /// Velocity-product accelerations `v x S qdot` (ABA), body frames.
    pub bias_acceleration: Vec<SpatialMotion>,
    /// Articulated-body inertias (ABA), later composite inertias in world axes (`crba_baseline`).
    pub inertia: Vec<Matrix6<f64>>,
    /// Articulated bias forces (ABA).
    pub bias_force: Vec<SpatialForce>,
    /// `U = I^A S` (ABA), first nv columns.
    pub u_mat: Vec<Matrix6<f64>>,
    /// `D^-1 = (Sᵀ U)^-1` (ABA), top-left nv x nv block.
    pub d_inv: Vec<Matrix6<f64>>,
    /// `u = tau - Sᵀ p^A` (ABA), first nv entries.
    pub u_vec: Vec<nalgebra::Vector6<f64>>,
    /// Joint torques (RNEA output).
    pub tau: DVector<f64>,
    /// Joint accelerations (ABA output).
    pub ddq: DVector<f64>,
    /// Joint-space inertia matrix (CRBA output, full symmetric).
    pub mass_matrix: DMatrix<f64>,
    /// Motion subspace columns of every dof in world axes about the world origin (CRBA scratch).
    pub s_world: nalgebra::OMatrix<f64, nalgebra::U6, nalgebra::Dyn>,
    /// Per joint, its motion subspace in world axes (CRBA).
    pub joint_axes: Vec<crate::world_inertia::JointAxes>,
    /// Composite inertias in world axes about the world origin (CRBA).
    pub crb: Vec<crate::world_inertia::WorldInertia>,
}

impl Workspace {
    /// Allocate scratch memory for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.n_bodies();
        let mut motion_subspace = vec![Matrix6::zeros(); n];
        for (b, s) in model.bodies.iter().zip(motion_subspace.iter_mut()).skip(1) {
            b.joint.motion_subspace(&nalgebra::Matrix3::identity(), s);
        }
        Self {
            parent_from_body: vec![Transform::identity(); n],
            world_from_body: vec![Transform::identity(); n],
            motion_subspace,
            velocity: vec![SpatialMotion::zero(); n],
            acceleration: vec![SpatialMotion::zero(); n],
            force: vec![SpatialForce::zero(); n],
            bias_acceleration: vec![SpatialMotion::zero(); n],
            inertia: vec![Matrix6::zeros(); n],
            bias_force: vec![SpatialForce::zero(); n],
            u_mat: vec![Matrix6::zeros(); n],
            d_inv: vec![Matrix6::zeros(); n],
            u_vec: vec![nalgebra::Vector6::zeros(); n],
            tau: DVector::zeros(model.nv),
            ddq: DVector::zeros(model.nv),
            mass_matrix: DMatrix::zeros(model.nv, model.nv),
            s_world: nalgebra::OMatrix::<f64, nalgebra::U6, nalgebra::Dyn>::zeros(model.nv),
            joint_axes: vec![crate::world_inertia::JointAxes::default(); n],
            crb: vec![crate::world_inertia::WorldInertia::default(); n],
        }
    }
}
