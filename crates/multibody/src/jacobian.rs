//! Frame Jacobians in world-aligned axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).

use crate::kinematics::forward_kinematics;
use crate::model::Model;
pub use crate::spatial::Jacobian;
use crate::workspace::Workspace;
use nalgebra::DVector;

/// Jacobian of an operational frame from the placements of the last kinematics call.
///
/// # Frames
/// Rows `0..3`: angular velocity of the frame in world axes; rows `3..6`: velocity of the frame origin in
/// world axes: `[omega_world; v_origin_world] = J v`. Columns of joints not between the frame's body and
/// the world are zero. `out` must be 6 x nv.
pub fn frame_jacobian(model: &Model, ws: &Workspace, frame: usize, out: &mut Jacobian) {
    assert_eq!(out.ncols(), model.nv, "Jacobian must have nv columns");
    out.fill(0.0);
    let f = &model.frames[frame];
    let p = ws.world_from_body[f.body].transform_point(&f.body_from_frame.translation);
    let mut i = f.body;
    while i != 0 {
        let b = &model.bodies[i];
        let wfb = &ws.world_from_body[i];
        let s = &ws.motion_subspace[i];
        for k in 0..b.joint.nv() {
            let col = s.column(k);
            let w = wfb.rotation * col.fixed_rows::<3>(0);
            // Linear velocity of the body origin, then shifted to the frame origin p.
            let v_body = wfb.rotation * col.fixed_rows::<3>(3);
            let lin = v_body + w.cross(&(p - wfb.translation));
            let c = b.idx_v + k;
            out.fixed_view_mut::<3, 1>(0, c).copy_from(&w);
            out.fixed_view_mut::<3, 1>(3, c).copy_from(&lin);
        }
        i = b.parent;
    }
}

/// Run forward kinematics at `q`, then [`frame_jacobian`].
pub fn compute_frame_jacobian(
    model: &Model,
    ws: &mut Workspace,
    q: &DVector<f64>,
    frame: usize,
    out: &mut Jacobian,
) {
    forward_kinematics(model, ws, q);
    frame_jacobian(model, ws, frame, out);
}
