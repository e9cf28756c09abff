//! Recursive Newton-Euler inverse dynamics (Featherstone 2008, Table 5.1): `tau = M(q) a + C(q, v) v +
//! g(q) - sum J_iᵀ f_ext_i`.

use crate::joint::JointModel;
use crate::kinematics::{forward_kinematics, joint_motion_typed};
use crate::model::Model;
use crate::spatial::{SpatialForce, SpatialMotion};
use crate::workspace::Workspace;
use nalgebra::DVector;

#[inline]
fn i_v(model: &Model, i: usize) -> usize {
    model.bodies[i].idx_v
}

/// Joint torques/forces `tau` (returned, also in `ws.tau`) that produce the accelerations `a` at state
/// `(q, v)` under the external forces `f_ext` (one per body including the world at index 0, which is
/// ignored; each in its body's frame, about the body origin; `None` = no external forces).
///
/// After the call, `ws.force[i]` is the spatial force the parent exerts on body `i` through its joint
/// (body `i` frame), and `ws.force[0]` the total force the world exerts on its children (world frame):
/// for a tree rooted at a clamped ankle, the ground reaction.
///
/// Joint motions `S v`, the velocity product `v x S v` and `Sᵀ f` are evaluated per joint kind (a ball's
/// `S = [1; 0]` costs nothing) instead of as generic 6 x nv products.
pub fn rnea<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
    f_ext: Option<&[SpatialForce]>,
) -> &'w DVector<f64> {
    forward_kinematics(model, ws, q);
    assert_eq!(
        v.len(),
        model.nv,
        "v has {} entries, model nv = {}",
        v.len(),
        model.nv
    );
    assert_eq!(
        a.len(),
        model.nv,
        "a has {} entries, model nv = {}",
        a.len(),
        model.nv
    );
    if let Some(f) = f_ext {
        assert_eq!(
            f.len(),
            model.n_bodies(),
            "one external force per body (world included)"
        );
    }
    ws.velocity[0] = SpatialMotion::zero();
    // Gravity as a fictitious upward acceleration of the base (Featherstone sec. 5.3).
    ws.acceleration[0] = SpatialMotion::new(nalgebra::Vector3::zeros(), -model.gravity);
    ws.force[0] = SpatialForce::zero();
    for i in 1..model.n_bodies() {
        let p = model.bodies[i].parent;
        let x = ws.parent_from_body[i];
        let joint = &model.bodies[i].joint;
        let s = &ws.motion_subspace[i];
        let vj = joint_motion_typed(joint, s, i_v(model, i), v.as_slice());
        let aj = joint_motion_typed(joint, s, i_v(model, i), a.as_slice());
        let vi = x.inv_act_motion(&ws.velocity[p]) + vj;
        // vi x vj; revolute and ball joint motions have no linear part.
        let c = if matches!(joint, JointModel::Free) {
            vi.cross_motion(&vj)
        } else {
            SpatialMotion::new(vi.angular.cross(&vj.angular), vi.linear.cross(&vj.angular))
        };
        let ai = x.inv_act_motion(&ws.acceleration[p]) + aj + c;
        let inertia = &model.bodies[i].inertia;
        let mut fi = inertia.mul_motion(&ai) + vi.cross_force(&inertia.mul_motion(&vi));
        if let Some(f) = f_ext {
            fi -= f[i];
        }
        ws.velocity[i] = vi;
        ws.acceleration[i] = ai;
        ws.force[i] = fi;
    }
    for i in (1..model.n_bodies()).rev() {
        let b = &model.bodies[i];
        let fi = ws.force[i];
        let c = b.idx_v;
        // Sᵀ f per joint kind.
        match &b.joint {
            JointModel::Revolute { axis } => ws.tau[c] = axis.dot(&fi.angular),
            JointModel::Spherical { inverted: false } => {
                ws.tau.as_mut_slice()[c..c + 3].copy_from_slice(fi.angular.as_slice())
            }
            JointModel::Spherical { inverted: true } => {
                let t = ws.motion_subspace[i]
                    .fixed_view::<3, 3>(0, 0)
                    .tr_mul(&fi.angular);
                ws.tau.as_mut_slice()[c..c + 3].copy_from_slice(t.as_slice());
            }
            JointModel::Free => {
                let t = &mut ws.tau.as_mut_slice()[c..c + 6];
                t[..3].copy_from_slice(fi.angular.as_slice());
                t[3..].copy_from_slice(fi.linear.as_slice());
            }
        }
        let fp = ws.parent_from_body[i].act_force(&fi);
        ws.force[b.parent] += fp;
    }
    &ws.tau
}

/// Generalised external-force-free bias `C(q, v) v + g(q)` (RNEA with zero acceleration).
pub fn nonlinear_effects<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &DVector<f64>,
    v: &DVector<f64>,
) -> &'w DVector<f64> {
    let zero = DVector::zeros(model.nv);
    rnea(model, ws, q, v, &zero, None)
}
