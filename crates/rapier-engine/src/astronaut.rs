//! The astronaut as a rapier multibody rooted at the ground (foot restraint) through the left ankle.
//!
//! The anatomical tree of the scenario (parent = proximal segment) is regrown from the left ankle:
//! ground -> l_lower_leg -> l_upper_leg -> pelvis -> {torso -> arms, r_upper_leg -> r_lower_leg ->
//! right foot}. Along the left leg the tree runs distal to proximal, so each of those joints is
//! *inverted*: the tree child's rotation in the tree parent is the transpose of the anatomical one,
//! `R_proximal_in_distal = (Rx(roll) Ry(yaw) Rz(pitch))^T = Rz(-pitch) Ry(-yaw) Rx(-roll)`.
//! The right foot is a massless link after the right ankle; the boot clamp is an impulse joint
//! (see `scene`).
//!
//! # Ball joints, two ways ([`BallJointModel`])
//! - `RevoluteChain`: three revolute multibody joints through two massless links, in the order of
//!   the paper's angles (`x`, `y`, `z`; reversed and negated when inverted). The tree coordinates
//!   *are* the anatomical angles up to sign and order, so eq. 6 in angles is exact.
//! - `Spherical`: one native spherical multibody joint. Its three coordinates are the time integral
//!   of the relative angular velocity in the parent joint frame (path dependent); the anatomical
//!   angles are recovered from the joint rotation by an `x-y-z` Euler decomposition.
//!
//! # Conventions
//! Segment frames as in docs/model.md ("Frames"): origin at the proximal joint centre, parallel to
//! the world in the
//! zero posture. Tree coordinates are rapier's generalised coordinates (`Multibody` dof order).

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};
use rapier3d_f64::dynamics::{
    GenericJoint, MassProperties, Multibody, MultibodyJointHandle, MultibodyJointSet,
    RevoluteJointBuilder, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SphericalJointBuilder,
};
use rapier3d_f64::math::Pose;
use scenario::{Astronaut, JointKind, GROUND};

use crate::convert::{pose_from_rapier, vec_to_rapier};
use crate::error::EngineError;

/// How ball joints are built in rapier.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BallJointModel {
    /// Three revolute joints through massless links, roll-yaw-pitch order (exact Euler angles).
    RevoluteChain,
    /// rapier's native spherical multibody joint (coordinates: integrated angular velocity).
    Spherical,
}

impl BallJointModel {
    /// Short name for reports and CLI (`chain`, `spherical`).
    pub fn name(self) -> &'static str {
        match self {
            BallJointModel::RevoluteChain => "chain",
            BallJointModel::Spherical => "spherical",
        }
    }
}

/// One anatomical joint as built in the multibody.
#[derive(Clone, Debug)]
pub struct RigJoint {
    /// Index in `Astronaut::joints`.
    pub joint_idx: usize,
    /// Ball or hinge.
    pub kind: JointKind,
    /// True when the tree runs distal to proximal through this joint (the left leg).
    pub inverted: bool,
    /// Multibody link ids carrying this joint's dof (3 for a revolute chain, else 1).
    pub links: Vec<usize>,
    /// First anatomical coordinate index (`Astronaut::dof_offset`).
    pub anat_offset: usize,
    /// Tree body (tree child) whose frame is the anatomical child's or parent's frame.
    pub tree_child_body: RigidBodyHandle,
    /// How a spherical ball's rotation is read back as angles (its range of motion and bias,
    /// [`scenario::BallReadback`]: yaw beyond 90 deg reads as itself).
    pub readback: scenario::BallReadback,
}

/// The built astronaut: body handles and the map between tree and anatomical coordinates.
#[derive(Clone, Debug)]
pub struct Rig {
    /// The fixed foot restraint (world frame, origin at the left ankle centre).
    pub ground: RigidBodyHandle,
    /// One body per scenario segment, in `Astronaut::segments` order.
    pub segments: Vec<RigidBodyHandle>,
    /// The massless right-foot link (frame: the right ankle's ground frame).
    pub right_foot: RigidBodyHandle,
    /// A joint handle of the multibody (to look it up).
    pub handle: MultibodyJointHandle,
    /// Joints in `Astronaut::joints` order.
    pub joints: Vec<RigJoint>,
    /// Ball joint model used.
    pub ball_model: BallJointModel,
    /// Total dof (31).
    pub n_dof: usize,
}

/// Segment mass properties as rapier wants them (CoM in the body frame, full inertia matrix).
fn mass_props(mass: f64, com: &Vector3<f64>, inertia: &Matrix3<f64>) -> MassProperties {
    let m = rapier3d_f64::math::Matrix::from_cols(
        vec_to_rapier(&inertia.column(0).into_owned()),
        vec_to_rapier(&inertia.column(1).into_owned()),
        vec_to_rapier(&inertia.column(2).into_owned()),
    );
    MassProperties::with_inertia_matrix(vec_to_rapier(com), mass, m)
}

/// Anatomical rotation of a joint from its angles: `Rx(roll) Ry(yaw) Rz(pitch)` or `Rz(pitch)`.
pub fn anatomical_rotation(kind: JointKind, angles: &[f64]) -> Rotation3<f64> {
    match kind {
        JointKind::Ball => {
            Rotation3::from_axis_angle(&Vector3::x_axis(), angles[0])
                * Rotation3::from_axis_angle(&Vector3::y_axis(), angles[1])
                * Rotation3::from_axis_angle(&Vector3::z_axis(), angles[2])
        }
        JointKind::Hinge => Rotation3::from_axis_angle(&Vector3::z_axis(), angles[0]),
    }
}

/// The principal angles `(roll, yaw, pitch)` with `R = Rx(roll) Ry(yaw) Rz(pitch)` (yaw in
/// [-pi/2, pi/2]; [`scenario::ryp_principal`]). Joint angles are read back with the joint's range
/// of motion instead ([`RigJoint::readback`]).
pub fn xyz_euler(r: &Rotation3<f64>) -> [f64; 3] {
    scenario::ryp_principal(r.matrix())
}

/// Tree axes and signs of a joint's tree coordinates relative to the anatomical ones:
/// tree coordinate `i` = `sign * anat[perm[i]]` about body axis `axes[i]`.
fn tree_layout(kind: JointKind, inverted: bool) -> (Vec<Vector3<f64>>, Vec<usize>, f64) {
    match (kind, inverted) {
        (JointKind::Hinge, false) => (vec![Vector3::z()], vec![0], 1.0),
        (JointKind::Hinge, true) => (vec![Vector3::z()], vec![0], -1.0),
        (JointKind::Ball, false) => (
            vec![Vector3::x(), Vector3::y(), Vector3::z()],
            vec![0, 1, 2],
            1.0,
        ),
        (JointKind::Ball, true) => (
            vec![Vector3::z(), Vector3::y(), Vector3::x()],
            vec![2, 1, 0],
            -1.0,
        ),
    }
}

impl Rig {
    /// Builds the astronaut into `bodies` / `multibody_joints` in the zero posture, then sets the
    /// posture `q_anat` (anatomical coordinates, rad). Returns the rig; the right foot and palms
    /// are not yet clamped (the caller adds the loop-closing impulse joints).
    pub fn build(
        astronaut: &Astronaut,
        ball_model: BallJointModel,
        bodies: &mut RigidBodySet,
        multibody_joints: &mut MultibodyJointSet,
    ) -> Result<Rig, EngineError> {
        let ground = bodies.insert(RigidBodyBuilder::fixed());
        let segments: Vec<RigidBodyHandle> = astronaut
            .segments
            .iter()
            .map(|s| {
                bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .can_sleep(false)
                        .gyroscopic_forces_enabled(true)
                        .additional_mass_properties(mass_props(s.mass, &s.com, &s.inertia)),
                )
            })
            .collect();
        let right_foot = bodies.insert(RigidBodyBuilder::dynamic().can_sleep(false));
        let seg_idx = |name: &str| astronaut.segment_index(name);

        // Grow the tree from the left ankle (breadth first over the anatomical joints).
        let root_joint = astronaut
            .joint_index("l_ankle")
            .ok_or_else(|| EngineError::Model("no joint named `l_ankle`".into()))?;
        let mut visited_joint = vec![false; astronaut.joints.len()];
        let mut rig_joints: Vec<Option<RigJoint>> = vec![None; astronaut.joints.len()];
        // (tree body handle, segment index or None for ground)
        let mut frontier: Vec<(RigidBodyHandle, Option<usize>)> = Vec::new();

        // Insert one anatomical joint between tree parent `p_body` and tree child `c_body`.
        let insert_joint = |joint_idx: usize,
                            inverted: bool,
                            p_body: RigidBodyHandle,
                            c_body: RigidBodyHandle,
                            bodies: &mut RigidBodySet,
                            multibody_joints: &mut MultibodyJointSet|
         -> Result<RigJoint, EngineError> {
            let j = &astronaut.joints[joint_idx];
            let (anchor_p, anchor_c) = if inverted {
                (Vector3::zeros(), j.origin_in_parent)
            } else {
                (j.origin_in_parent, Vector3::zeros())
            };
            let (axes, _, _) = tree_layout(j.kind, inverted);
            let fail =
                || EngineError::Model(format!("rapier refused the multibody joint `{}`", j.name));
            if j.kind == JointKind::Ball && ball_model == BallJointModel::Spherical {
                let data: GenericJoint = SphericalJointBuilder::new()
                    .local_anchor1(vec_to_rapier(&anchor_p))
                    .local_anchor2(vec_to_rapier(&anchor_c))
                    .build()
                    .into();
                multibody_joints
                    .insert(p_body, c_body, data, true)
                    .ok_or_else(fail)?;
            } else {
                let n = axes.len();
                let mut prev = p_body;
                for (i, axis) in axes.iter().enumerate() {
                    let next = if i + 1 == n {
                        c_body
                    } else {
                        // Massless intermediate link of the revolute chain.
                        bodies.insert(RigidBodyBuilder::dynamic().can_sleep(false))
                    };
                    let a1 = if i == 0 { anchor_p } else { Vector3::zeros() };
                    let a2 = if i + 1 == n {
                        anchor_c
                    } else {
                        Vector3::zeros()
                    };
                    let data: GenericJoint = RevoluteJointBuilder::new(vec_to_rapier(axis))
                        .local_anchor1(vec_to_rapier(&a1))
                        .local_anchor2(vec_to_rapier(&a2))
                        .build()
                        .into();
                    multibody_joints
                        .insert(prev, next, data, true)
                        .ok_or_else(fail)?;
                    prev = next;
                }
            }
            Ok(RigJoint {
                joint_idx,
                kind: j.kind,
                inverted,
                // Filled by `resolve_links` once every joint is in (link ids are final then).
                links: Vec::new(),
                anat_offset: astronaut.dof_offset(joint_idx),
                tree_child_body: c_body,
                readback: j.ball_readback(),
            })
        };

        // Root: ground -> l_lower_leg through the inverted left ankle.
        let handle = {
            let j = &astronaut.joints[root_joint];
            if j.child != GROUND {
                return Err(EngineError::Model(
                    "`l_ankle` must attach to the ground".into(),
                ));
            }
            let c = seg_idx(&j.parent)
                .ok_or_else(|| EngineError::Model(format!("unknown segment `{}`", j.parent)))?;
            let rj = insert_joint(
                root_joint,
                true,
                ground,
                segments[c],
                bodies,
                multibody_joints,
            )?;
            let handle = MultibodyJointHandle(segments[c].0);
            rig_joints[root_joint] = Some(rj);
            visited_joint[root_joint] = true;
            frontier.push((segments[c], Some(c)));
            handle
        };
        while let Some((body, seg)) = frontier.pop() {
            let Some(seg) = seg else { continue };
            let name = &astronaut.segments[seg].name;
            for (ji, j) in astronaut.joints.iter().enumerate() {
                if visited_joint[ji] {
                    continue;
                }
                let (inverted, other) = if &j.parent == name {
                    (false, &j.child)
                } else if &j.child == name {
                    (true, &j.parent)
                } else {
                    continue;
                };
                visited_joint[ji] = true;
                let (c_body, c_seg) = if other == GROUND {
                    (right_foot, None)
                } else {
                    let c = seg_idx(other)
                        .ok_or_else(|| EngineError::Model(format!("unknown segment `{other}`")))?;
                    (segments[c], Some(c))
                };
                let rj = insert_joint(ji, inverted, body, c_body, bodies, multibody_joints)?;
                rig_joints[ji] = Some(rj);
                frontier.push((c_body, c_seg));
            }
        }
        let joints: Vec<RigJoint> = rig_joints
            .into_iter()
            .enumerate()
            .map(|(i, r)| {
                r.ok_or_else(|| {
                    EngineError::Model(format!(
                        "joint `{}` is not reachable from the left ankle",
                        astronaut.joints[i].name
                    ))
                })
            })
            .collect::<Result<_, _>>()?;
        let mut rig = Rig {
            ground,
            segments,
            right_foot,
            handle,
            joints,
            ball_model,
            n_dof: astronaut.n_dof(),
        };
        // The first forward kinematics turns the root (created free) into the fixed ground root,
        // dropping its 6 dof: only then are the dof (assembly) indices final.
        rig.multibody_mut(multibody_joints)
            .forward_kinematics(bodies, false);
        rig.resolve_links(bodies, multibody_joints);
        Ok(rig)
    }

    /// Finds the multibody link ids of every joint (after all insertions, ids are final).
    fn resolve_links(&mut self, bodies: &RigidBodySet, multibody_joints: &MultibodyJointSet) {
        let _ = bodies;
        let (mb, _) = multibody_joints.get(self.handle).expect("rig multibody");
        for rj in &mut self.joints {
            // Walk up from the tree child through the massless chain links.
            let n = match (rj.kind, self.ball_model) {
                (JointKind::Ball, BallJointModel::RevoluteChain) => 3,
                _ => 1,
            };
            let mut ids = Vec::with_capacity(n);
            let mut link = multibody_joints
                .rigid_body_link(rj.tree_child_body)
                .expect("tree child is a link")
                .id;
            for _ in 0..n {
                ids.push(link);
                link = mb.link(link).and_then(|l| l.parent_id()).unwrap_or(0);
            }
            ids.reverse();
            rj.links = ids;
        }
    }

    /// The multibody.
    pub fn multibody<'a>(&self, set: &'a MultibodyJointSet) -> &'a Multibody {
        set.get(self.handle).expect("rig multibody").0
    }

    /// The multibody, mutably.
    pub fn multibody_mut<'a>(&self, set: &'a mut MultibodyJointSet) -> &'a mut Multibody {
        set.get_mut(self.handle).expect("rig multibody").0
    }

    /// For each anatomical coordinate: (generalised dof index, sign) in the chain model; `None`
    /// entries for spherical joints (not a linear map).
    pub fn chain_dof_map(&self, mb: &Multibody) -> Vec<Option<(usize, f64)>> {
        let mut map = vec![None; self.n_dof];
        for rj in &self.joints {
            if rj.kind == JointKind::Ball && self.ball_model == BallJointModel::Spherical {
                continue;
            }
            let (_, perm, sign) = tree_layout(rj.kind, rj.inverted);
            for (i, link) in rj.links.iter().enumerate() {
                let dof = mb.link(*link).expect("link").assembly_id();
                map[rj.anat_offset + perm[i]] = Some((dof, sign));
            }
        }
        map
    }

    /// Anatomical angles (rad, scenario coordinate order) of the current multibody state.
    pub fn anatomical_angles(&self, mb: &Multibody) -> Vec<f64> {
        let mut q = vec![0.0; self.n_dof];
        for rj in &self.joints {
            if rj.kind == JointKind::Ball && self.ball_model == BallJointModel::Spherical {
                let link = mb.link(rj.links[0]).expect("link");
                let r = Rotation3::from(crate::convert::rot_from_rapier(link.joint.joint_rot()));
                let r_anat = if rj.inverted { r.transpose() } else { r };
                q[rj.anat_offset..rj.anat_offset + 3]
                    .copy_from_slice(&rj.readback.angles(r_anat.matrix()));
            } else {
                let (_, perm, sign) = tree_layout(rj.kind, rj.inverted);
                for (i, link) in rj.links.iter().enumerate() {
                    let c = mb.link(*link).expect("link").joint.coords()[3];
                    q[rj.anat_offset + perm[i]] = sign * c;
                }
            }
        }
        q
    }

    /// Anatomical angular rates (rad/s) of the current multibody state. For spherical joints: the
    /// Euler-angle rates from the relative angular velocity.
    pub fn anatomical_rates(&self, mb: &Multibody) -> Vec<f64> {
        let v = mb.generalized_velocity();
        let q = self.anatomical_angles(mb);
        let mut qd = vec![0.0; self.n_dof];
        for rj in &self.joints {
            let link = mb.link(rj.links[0]).expect("link");
            if rj.kind == JointKind::Ball && self.ball_model == BallJointModel::Spherical {
                // Relative angular velocity of the tree child in the tree parent's joint frame.
                let a = link.assembly_id();
                let w = Vector3::new(v[a], v[a + 1], v[a + 2]);
                let r = Rotation3::from(crate::convert::rot_from_rapier(link.joint.joint_rot()));
                // Anatomical: omega of distal relative to proximal, in the proximal frame.
                let w_anat = if rj.inverted { -(r.transpose() * w) } else { w };
                let ang = &q[rj.anat_offset..rj.anat_offset + 3];
                qd[rj.anat_offset..rj.anat_offset + 3]
                    .copy_from_slice(&euler_rates_from_omega(ang, &w_anat));
            } else {
                let (_, perm, sign) = tree_layout(rj.kind, rj.inverted);
                for (i, l) in rj.links.iter().enumerate() {
                    let dof = mb.link(*l).expect("link").assembly_id();
                    qd[rj.anat_offset + perm[i]] = sign * v[dof];
                }
            }
        }
        qd
    }

    /// Sets the posture to the anatomical angles `q_anat` (rad) with zero velocities, and runs
    /// forward kinematics (link poses and rigid bodies updated).
    pub fn set_posture(
        &self,
        q_anat: &[f64],
        bodies: &mut RigidBodySet,
        multibody_joints: &mut MultibodyJointSet,
    ) {
        assert_eq!(q_anat.len(), self.n_dof, "one angle per dof expected");
        let mb = self.multibody_mut(multibody_joints);
        let mut disp = vec![0.0; mb.ndofs()];
        for rj in &self.joints {
            let ang = &q_anat[rj.anat_offset..rj.anat_offset + rj.kind.n_dof()];
            if rj.kind == JointKind::Ball && self.ball_model == BallJointModel::Spherical {
                let r_anat = anatomical_rotation(rj.kind, ang);
                let target = if rj.inverted {
                    r_anat.transpose()
                } else {
                    r_anat
                };
                let link = mb.link(rj.links[0]).expect("link");
                let cur = Rotation3::from(crate::convert::rot_from_rapier(link.joint.joint_rot()));
                // joint_rot <- exp(d) joint_rot: d is the rotation vector of target * cur^T.
                let d = (target * cur.transpose()).scaled_axis();
                let a = link.assembly_id();
                disp[a..a + 3].copy_from_slice(d.as_slice());
            } else {
                let (_, perm, sign) = tree_layout(rj.kind, rj.inverted);
                for (i, l) in rj.links.iter().enumerate() {
                    let link = mb.link(*l).expect("link");
                    let target = sign * ang[perm[i]];
                    disp[link.assembly_id()] = target - link.joint.coords()[3];
                }
            }
        }
        mb.apply_displacements(&disp);
        mb.generalized_velocity_mut().fill(0.0);
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
    }

    /// World pose of a rig body from the multibody's link poses (after forward kinematics).
    pub fn link_pose(
        &self,
        mb: &Multibody,
        multibody_joints: &MultibodyJointSet,
        body: RigidBodyHandle,
    ) -> Isometry3<f64> {
        let id = multibody_joints.rigid_body_link(body).expect("link").id;
        pose_from_rapier(mb.link(id).expect("link").local_to_world())
    }
}

/// Euler-angle rates of `R = Rx(a) Ry(b) Rz(c)` from the angular velocity `w` expressed in the
/// parent frame: `w = e_x a' + Rx(a) e_y b' + Rx(a) Ry(b) e_z c'`.
pub fn euler_rates_from_omega(ang: &[f64], w: &Vector3<f64>) -> [f64; 3] {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), ang[0]);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), ang[1]);
    let e = Matrix3::from_columns(&[Vector3::x(), rx * Vector3::y(), rx * ry * Vector3::z()]);
    let r = e.lu().solve(w).unwrap_or_else(Vector3::zeros);
    [r.x, r.y, r.z]
}

/// The world pose `Pose` of a `UnitQuaternion` + translation, for callers building joints.
pub fn iso(translation: Vector3<f64>, rotation: UnitQuaternion<f64>) -> Pose {
    crate::convert::pose_to_rapier(&Isometry3::from_parts(translation.into(), rotation))
}
