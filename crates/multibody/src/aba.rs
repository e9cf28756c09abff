//! Articulated-body algorithm for forward dynamics (Featherstone 2008, Table 7.1): `qddot = M⁻¹ (tau -
//! C v - g + sum J_iᵀ f_ext_i)` in O(n).

use crate::joint::JointModel;
use crate::kinematics::{forward_kinematics, joint_motion};
use crate::model::Model;
use crate::spatial::{SpatialForce, SpatialMotion};
use crate::workspace::Workspace;
use nalgebra::{DVector, Matrix3, Matrix6, Matrix6x3, Vector3, Vector6};

/// Joint accelerations (returned, also in `ws.ddq`) at state `(q, v)` under joint torques `tau` and
/// external forces `f_ext` (as in [`crate::rnea::rnea`]).
///
/// Each joint type has its own fixed-size path (`S = [axis; 0]`, `[1; 0]`, `[-A; 0]`, `1`), so `U = I^A
/// S` and `D = Sᵀ U` cost a column selection rather than 6 x 6 products.
///
/// # Panics
/// If a joint's articulated inertia `Sᵀ I^A S` is singular (a massless subtree or an Euler chain at
/// gimbal lock, yaw = +-90 deg); [`try_aba`] returns that as an error instead.
pub fn aba<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    f_ext: Option<&[SpatialForce]>,
) -> &'w DVector<f64> {
    match try_aba(model, ws, q, v, tau, f_ext) {
        Ok(ddq) => ddq,
        Err(e) => panic!("{e}"),
    }
}

/// A revolute joint's articulated inertia `Sᵀ I^A S` at or below this fraction of the largest entry
/// of `I^A`'s rotational block is singular: a subtree that can turn about the axis is never that
/// thin, while an Euler chain at gimbal lock leaves only round-off (an STS-49 wrist at yaw = 90
/// deg: 1e34 rad/s^2 of acceleration from O(1) N m torques).
pub const MIN_RELATIVE_JOINT_INERTIA: f64 = 1e-12;

/// Why [`try_aba`] has no acceleration to give.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AbaError {
    /// The articulated inertia `Sᵀ I^A S` of a joint is singular: the mass matrix is, so the
    /// accelerations are not determined (a massless subtree, or an Euler chain at gimbal lock).
    #[error(
        "ABA: singular joint inertia at body `{body}` (the mass matrix is singular: a massless \
         subtree, or an Euler chain at gimbal lock, yaw = +-90 deg)"
    )]
    SingularJointInertia {
        /// The body whose joint it is.
        body: String,
    },
}

/// [`aba`] that reports a singular joint inertia as an error rather than panicking (slice lengths
/// are still asserted: they are the caller's invariant).
pub fn try_aba<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &DVector<f64>,
    v: &DVector<f64>,
    tau: &DVector<f64>,
    f_ext: Option<&[SpatialForce]>,
) -> Result<&'w DVector<f64>, AbaError> {
    let singular = |body: &str| AbaError::SingularJointInertia {
        body: body.to_string(),
    };
    forward_kinematics(model, ws, q);
    assert_eq!(
        v.len(),
        model.nv,
        "v has {} entries, model nv = {}",
        v.len(),
        model.nv
    );
    assert_eq!(
        tau.len(),
        model.nv,
        "tau has {} entries, model nv = {}",
        tau.len(),
        model.nv
    );
    if let Some(f) = f_ext {
        assert_eq!(
            f.len(),
            model.n_bodies(),
            "one external force per body (world included)"
        );
    }
    let n = model.n_bodies();
    ws.velocity[0] = SpatialMotion::zero();
    // Pass 1: velocities, velocity-product accelerations, rigid inertias and bias forces.
    for i in 1..n {
        let p = model.bodies[i].parent;
        let vj = joint_motion(model, ws, i, v.as_slice());
        let vi = ws.parent_from_body[i].inv_act_motion(&ws.velocity[p]) + vj;
        ws.velocity[i] = vi;
        ws.bias_acceleration[i] = vi.cross_motion(&vj);
        let inertia = &model.bodies[i].inertia;
        ws.inertia[i] = model.inertia_matrices[i];
        let mut pa = vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(f) = f_ext {
            pa -= f[i];
        }
        ws.bias_force[i] = pa;
    }
    // Pass 2: articulated inertias, leaf to root.
    for i in (1..n).rev() {
        let b = &model.bodies[i];
        let iv = b.idx_v;
        let ia = &ws.inertia[i];
        let pa = ws.bias_force[i].to_vector();
        let c = ws.bias_acceleration[i].to_vector();
        // (reduced articulated inertia, reduced bias force) to pass to the parent.
        let reduced: (Matrix6<f64>, Vector6<f64>) = match &b.joint {
            JointModel::Revolute { axis } => {
                let u: Vector6<f64> = ia.fixed_columns::<3>(0) * axis;
                let d = axis.dot(&u.fixed_rows::<3>(0));
                // Relative to the articulated inertia's rotational block: an Euler chain at
                // gimbal lock leaves round-off (~1e-17 of it) rather than an exact zero here.
                let scale = ia.fixed_view::<3, 3>(0, 0).amax();
                if d.is_nan() || d <= MIN_RELATIVE_JOINT_INERTIA * scale {
                    return Err(singular(&b.name));
                }
                let d_inv = 1.0 / d;
                let uu = tau[iv] - axis.dot(&pa.fixed_rows::<3>(0));
                ws.u_mat[i].set_column(0, &u);
                ws.d_inv[i][(0, 0)] = d_inv;
                ws.u_vec[i][0] = uu;
                let ia_red = ia - u * (u.transpose() * d_inv);
                let pa_red = pa + ia_red * c + u * (d_inv * uu);
                (ia_red, pa_red)
            }
            JointModel::Spherical { inverted } => {
                let cols = ia.fixed_columns::<3>(0);
                let tau_j = Vector3::new(tau[iv], tau[iv + 1], tau[iv + 2]);
                let (u, d, uu) = if *inverted {
                    let sa: Matrix3<f64> =
                        ws.motion_subspace[i].fixed_view::<3, 3>(0, 0).into_owned();
                    let u: Matrix6x3<f64> = cols * sa;
                    let d: Matrix3<f64> = sa.transpose() * u.fixed_rows::<3>(0);
                    (u, d, tau_j - sa.transpose() * pa.fixed_rows::<3>(0))
                } else {
                    let u: Matrix6x3<f64> = cols.into_owned();
                    let d: Matrix3<f64> = u.fixed_rows::<3>(0).into_owned();
                    (u, d, tau_j - pa.fixed_rows::<3>(0))
                };
                let d_inv = d.try_inverse().ok_or_else(|| singular(&b.name))?;
                ws.u_mat[i].fixed_columns_mut::<3>(0).copy_from(&u);
                ws.d_inv[i].fixed_view_mut::<3, 3>(0, 0).copy_from(&d_inv);
                ws.u_vec[i].fixed_rows_mut::<3>(0).copy_from(&uu);
                let udinv: Matrix6x3<f64> = u * d_inv;
                let ia_red = ia - udinv * u.transpose();
                let pa_red = pa + ia_red * c + udinv * uu;
                (ia_red, pa_red)
            }
            JointModel::Free => {
                // S = 1: U = D = I^A, nothing is left to pass on (I^a = 0, p^a = p^A + u).
                let d_inv = invert_spd(ia, 6).ok_or_else(|| singular(&b.name))?;
                let uu = Vector6::from_fn(|r, _| tau[iv + r]) - pa;
                ws.u_mat[i] = *ia;
                ws.d_inv[i] = d_inv;
                ws.u_vec[i] = uu;
                (Matrix6::zeros(), pa + uu)
            }
        };
        if b.parent != 0 {
            let x = ws.parent_from_body[i];
            let ia_p = x.act_inertia_matrix(&reduced.0);
            let pa_p = x.act_force(&SpatialForce::from_vector(&reduced.1));
            ws.inertia[b.parent] += ia_p;
            ws.bias_force[b.parent] += pa_p;
        }
    }
    // Pass 3: accelerations, root to leaf.
    ws.acceleration[0] = SpatialMotion::new(Vector3::zeros(), -model.gravity);
    for i in 1..n {
        let b = &model.bodies[i];
        let iv = b.idx_v;
        let a_prime = ws.parent_from_body[i].inv_act_motion(&ws.acceleration[b.parent])
            + ws.bias_acceleration[i];
        let ap = a_prime.to_vector();
        let acc = match &b.joint {
            JointModel::Revolute { axis } => {
                let u = ws.u_mat[i].fixed_columns::<1>(0);
                let qdd = ws.d_inv[i][(0, 0)] * (ws.u_vec[i][0] - u.dot(&ap));
                ws.ddq[iv] = qdd;
                SpatialMotion::new(a_prime.angular + axis * qdd, a_prime.linear)
            }
            JointModel::Spherical { .. } => {
                let u = ws.u_mat[i].fixed_columns::<3>(0);
                let rhs: Vector3<f64> = ws.u_vec[i].fixed_rows::<3>(0) - u.transpose() * ap;
                let qdd: Vector3<f64> = ws.d_inv[i].fixed_view::<3, 3>(0, 0) * rhs;
                ws.ddq.fixed_rows_mut::<3>(iv).copy_from(&qdd);
                let sa = ws.motion_subspace[i].fixed_view::<3, 3>(0, 0);
                SpatialMotion::new(a_prime.angular + sa * qdd, a_prime.linear)
            }
            JointModel::Free => {
                let qdd: Vector6<f64> = ws.d_inv[i] * (ws.u_vec[i] - ws.u_mat[i].transpose() * ap);
                ws.ddq.fixed_rows_mut::<6>(iv).copy_from(&qdd);
                SpatialMotion::from_vector(&(ap + qdd))
            }
        };
        ws.acceleration[i] = acc;
    }
    Ok(&ws.ddq)
}

/// Inverse of the symmetric positive definite top-left `nv x nv` block of `d`; `None` if singular.
fn invert_spd(d: &Matrix6<f64>, nv: usize) -> Option<Matrix6<f64>> {
    let mut out = Matrix6::zeros();
    match nv {
        1 => {
            if d[(0, 0)].is_nan() || d[(0, 0)] <= 0.0 {
                return None;
            }
            out[(0, 0)] = 1.0 / d[(0, 0)];
        }
        3 => {
            let m: Matrix3<f64> = d.fixed_view::<3, 3>(0, 0).into_owned();
            out.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&m.try_inverse()?);
        }
        6 => out = d.cholesky()?.inverse(),
        _ => {
            let m = d.view((0, 0), (nv, nv)).into_owned();
            out.view_mut((0, 0), (nv, nv)).copy_from(&m.try_inverse()?);
        }
    }
    Some(out)
}
