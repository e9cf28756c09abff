//! Composite-rigid-body algorithm for the joint-space inertia matrix `M(q)` (Featherstone 2008, Table
//! 6.2), in the world-frame form Pinocchio uses: composite inertias are summed in world axes, so the walk
//! up the tree needs no transforms.

use crate::joint::JointModel;
use crate::kinematics::forward_kinematics;
use crate::model::Model;
use crate::workspace::Workspace;
pub use crate::world_inertia::{JointAxes, JointKind, WorldInertia};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};

/// The joint-space inertia matrix `M(q)` (returned, also in `ws.mass_matrix`), full and symmetric.
///
/// Composite inertias are kept in world axes about the world origin in the additive form
/// [`WorldInertia`] (mass, first moment, rotational inertia: summing children is 10 additions, no
/// transform). Each joint keeps its world angular axes `Q` (3x3); for a ball (or free) ancestor the three
/// entries `S_jᵀ F` are `Qᵀ (n - p_j x f)`, the moment about the joint centre, instead of three 6-term
/// dot products.
pub fn crba<'w>(model: &Model, ws: &'w mut Workspace, q: &DVector<f64>) -> &'w DMatrix<f64> {
    forward_kinematics(model, ws, q);
    let n = model.n_bodies();
    let nv = model.nv;
    for i in 1..n {
        let b = &model.bodies[i];
        let wfb = &ws.world_from_body[i];
        ws.crb[i] = WorldInertia::from_body(&b.inertia, wfb);
        let r = &wfb.rotation;
        let (axes, kind) = match &b.joint {
            // Revolute: [axis, p x axis, unused] (the full world-axes column).
            JointModel::Revolute { axis } => {
                let a = r * axis;
                let mut m = Matrix3::zeros();
                m.set_column(0, &a);
                m.set_column(1, &wfb.translation.cross(&a));
                (m, JointKind::Revolute)
            }
            // World angular axes R S_ang (S_ang = -A for an inverted ball).
            JointModel::Spherical { inverted: true } => (
                r * ws.motion_subspace[i].fixed_view::<3, 3>(0, 0),
                JointKind::Ball,
            ),
            JointModel::Spherical { inverted: false } => (*r, JointKind::Ball),
            JointModel::Free => (*r, JointKind::Free),
        };
        ws.joint_axes[i] = JointAxes {
            axes,
            origin: wfb.translation,
            idx_v: b.idx_v,
            parent: b.parent,
            kind,
        };
    }
    let mm = ws.mass_matrix.as_mut_slice();
    for i in (1..n).rev() {
        let bi = &model.bodies[i];
        let y = ws.crb[i];
        let pi = ws.world_from_body[i].translation;
        let qi = &ws.joint_axes[i].axes;
        if bi.parent == 0 && matches!(bi.joint, JointModel::Free) {
            // A free root: its block is the composite inertia in its own body frame, no ancestors.
            let r0 = bi.idx_v;
            let blk = y.in_body_frame(&ws.world_from_body[i]);
            for c in 0..6 {
                mm[(r0 + c) * nv + r0..][..6].copy_from_slice(blk.column(c).as_slice());
            }
            continue;
        }
        let c0 = bi.idx_v;
        let ja = &ws.joint_axes;
        match bi.joint.nv() {
            1 => {
                // Column S = [axis; p x axis], F = I^c_i S.
                let (f, l) = y.apply(&qi.column(0).into(), &qi.column(1).into());
                walk::<1>(ja, mm, nv, i, c0, &[f], &[l]);
            }
            3 => {
                let mut fa = [Vector3::zeros(); 3];
                let mut fl = [Vector3::zeros(); 3];
                for k in 0..3 {
                    let a: Vector3<f64> = qi.column(k).into();
                    (fa[k], fl[k]) = y.apply(&a, &pi.cross(&a));
                }
                walk::<3>(ja, mm, nv, i, c0, &fa, &fl);
            }
            _ => {
                let mut fa = [Vector3::zeros(); 6];
                let mut fl = [Vector3::zeros(); 6];
                for k in 0..3 {
                    let a: Vector3<f64> = qi.column(k).into();
                    (fa[k], fl[k]) = y.apply(&a, &pi.cross(&a));
                    (fa[k + 3], fl[k + 3]) = y.apply(&Vector3::zeros(), &a);
                }
                walk::<6>(ja, mm, nv, i, c0, &fa, &fl);
            }
        }
        let p = bi.parent;
        if p != 0 {
            // Composite inertia of the parent (children have larger indices, so are complete here).
            ws.crb[p].add_assign(&y);
        }
    }
    // Entries between joints on different branches are never written: they stay zero from
    // `Workspace::new`.
    &ws.mass_matrix
}

/// `M[r, c0 + k] = S_rᵀ F_k` (and the mirrored entries) for the `NI` columns `F` of body `i` and every
/// row `r` of its support, one joint (one `NJ x NI` block) at a time up to the root.
#[inline(always)]
fn walk<const NI: usize>(
    joint_axes: &[JointAxes],
    mm: &mut [f64],
    nv: usize,
    i: usize,
    c0: usize,
    fa: &[Vector3<f64>; NI],
    fl: &[Vector3<f64>; NI],
) {
    let mut j = i;
    while j != 0 {
        let ja = &joint_axes[j];
        let (q, r0) = (&ja.axes, ja.idx_v);
        match ja.kind {
            JointKind::Revolute => {
                let mut b = [[0.0; 1]; NI];
                for k in 0..NI {
                    b[k][0] = q.column(0).dot(&fa[k]) + q.column(1).dot(&fl[k]);
                }
                store(mm, nv, r0, c0, &b);
            }
            JointKind::Ball => {
                // S_jᵀ F = Q_jᵀ (n - p_j x f): the moment about the joint centre.
                let mut b = [[0.0; 3]; NI];
                for k in 0..NI {
                    let m = q.tr_mul(&(fa[k] - ja.origin.cross(&fl[k])));
                    b[k] = [m[0], m[1], m[2]];
                }
                store(mm, nv, r0, c0, &b);
            }
            JointKind::Free => {
                let mut b = [[0.0; 6]; NI];
                for k in 0..NI {
                    let ma = q.tr_mul(&(fa[k] - ja.origin.cross(&fl[k])));
                    let ml = q.tr_mul(&fl[k]);
                    b[k] = [ma[0], ma[1], ma[2], ml[0], ml[1], ml[2]];
                }
                store(mm, nv, r0, c0, &b);
            }
        }
        j = ja.parent;
    }
}

/// Write the block `M[r0 + l, c0 + k] = b[k][l]` and its mirror `M[c0 + k, r0 + l]` (column-major `mm`).
#[inline(always)]
fn store<const NI: usize, const NJ: usize>(
    mm: &mut [f64],
    nv: usize,
    r0: usize,
    c0: usize,
    b: &[[f64; NJ]; NI],
) {
    for (k, col) in b.iter().enumerate() {
        mm[(c0 + k) * nv + r0..][..NJ].copy_from_slice(col);
    }
    for l in 0..NJ {
        let row = &mut mm[(r0 + l) * nv + c0..][..NI];
        for k in 0..NI {
            row[k] = b[k][l];
        }
    }
}

/// The previous implementation of [`crba`] (6x6 world inertias, 6-term dot products per entry), kept so
/// the benchmarks time old and new in one run.
pub fn crba_baseline<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &DVector<f64>,
) -> &'w DMatrix<f64> {
    forward_kinematics(model, ws, q);
    let n = model.n_bodies();
    // Body inertias and motion subspaces in world axes (about the world origin).
    for i in 1..n {
        let wfb = &ws.world_from_body[i];
        // Rigid-body inertia in world axes straight from (m, c, Ic): one 3x3 rotation instead of the
        // general 6x6 congruence; massless links (Euler-chain intermediates) cost nothing.
        let inertia = &model.bodies[i].inertia;
        ws.inertia[i] = if inertia.mass == 0.0 && inertia.inertia_com == nalgebra::Matrix3::zeros()
        {
            nalgebra::Matrix6::zeros()
        } else {
            inertia.transformed(wfb).to_matrix()
        };
        let b = &model.bodies[i];
        let s = &ws.motion_subspace[i];
        for k in 0..b.joint.nv() {
            let ang = wfb.rotation * s.fixed_view::<3, 1>(0, k);
            let lin = wfb.rotation * s.fixed_view::<3, 1>(3, k) + wfb.translation.cross(&ang);
            let c = b.idx_v + k;
            ws.s_world.fixed_view_mut::<3, 1>(0, c).copy_from(&ang);
            ws.s_world.fixed_view_mut::<3, 1>(3, c).copy_from(&lin);
        }
    }
    let nv = model.nv;
    for i in (1..n).rev() {
        let bi = &model.bodies[i];
        let sw = ws.s_world.as_slice();
        let mm = ws.mass_matrix.as_mut_slice();
        for k in 0..bi.joint.nv() {
            // F = I^c_i S_i (world axes); M[r, col] = S_rᵀ F over the support of body i. Plain slices
            // (column-major, 6 per column) keep this innermost loop free of view bookkeeping.
            let col = bi.idx_v + k;
            let f: Vector6<f64> = ws.inertia[i] * ws.s_world.column(col);
            let f = [f[0], f[1], f[2], f[3], f[4], f[5]];
            for &r in &model.support_v[i] {
                let c = &sw[6 * r..6 * r + 6];
                let m = c[0] * f[0]
                    + c[1] * f[1]
                    + c[2] * f[2]
                    + c[3] * f[3]
                    + c[4] * f[4]
                    + c[5] * f[5];
                mm[col * nv + r] = m;
                mm[r * nv + col] = m;
            }
        }
        let p = bi.parent;
        if p != 0 {
            // Composite inertia of the parent (children have larger indices, so are complete here).
            let (head, tail) = ws.inertia.split_at_mut(i);
            head[p] += tail[0];
        }
    }
    // Entries between joints on different branches are never written: they stay zero from
    // `Workspace::new`.
    &ws.mass_matrix
}

/// Kinetic energy `1/2 vᵀ M v` from a mass matrix (for cross-checks).
pub fn quadratic_form(m: &DMatrix<f64>, v: &DVector<f64>) -> f64 {
    0.5 * v.dot(&(m * v))
}
