//! The STS-49 astronaut as a kinematic tree rooted at the left ankle, plus (optionally) the satellite
//! and the capture bar as free bodies (the 43-dof system).
//!
//! # Tree
//! The left boot is the ground: the world frame is the left foot's segment frame (origin at the left
//! ankle centre, axes of `docs/model.md`). The tree grows left lower leg -> left upper leg -> pelvis ->
//! (right upper leg -> right lower leg -> right foot), (torso -> upper arms -> forearms -> hands). The
//! right foot is a real segment behind the right ankle joint (the scenario's `r_foot`: 1.17 kg, an
//! estimate from de Leva 1996, the paper having no feet); its frame `right_boot` at the ankle centre
//! is what the loop-closure weld clamps. The left foot is the ground itself. The palm frames
//! `left_palm` / `right_palm` sit at the mid-palm.
//!
//! # Angles
//! Joint coordinates are anatomical (distal relative to proximal, `docs/model.md`: `R_distal_in_proximal =
//! Rx(roll) Ry(yaw) Rz(pitch)`, hinge `Rz(angle)`) whatever the direction the tree grows. On the left
//! leg the tree goes distal to proximal, so those joints are inverted: the quaternion ball uses
//! [`JointModel::Spherical`] with `inverted = true`, the Euler chain reverses the axis order and negates
//! the axes (`Rz(-pitch) Ry(-yaw) Rx(-roll)`), the hinge turns about `-z`.
//!
//! # Coordinates
//! Joints take their coordinate blocks in the scenario's joint order. Quaternion balls: `q` = `name.qx,
//! name.qy, name.qz, name.qw`, `v` = `name.wx, name.wy, name.wz` (angular velocity of distal relative to
//! proximal in distal axes, rad/s). Euler chains: `q` = `v` coordinates = `name.roll, name.yaw,
//! name.pitch` (rad). Hinges: `name.pitch`. Free bodies (appended after the astronaut when present):
//! `q` = `name.px, py, pz, qx, qy, qz, qw` (position of the body frame origin in the world, orientation
//! world_from_body), `v` = `name.wx, wy, wz, vx, vy, vz` (body twist in body axes).
//! [`Astronaut::angle_names`] lists the 31 anatomical angles in the same joint order.

use crate::angles::{ryp_matrix, ryp_rate_matrix, ryp_rate_matrix_dot};
use crate::error::AstronautError;
use multibody::joint::{quat_to_matrix, quat_to_slice, JointModel};
use multibody::kinematics::frame_placement;
use multibody::{Model, ModelBuilder, ModelError, SpatialInertia, Transform, Workspace};
use nalgebra::{DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Smallest `|cos(yaw)|` of an Euler-chain ball for which [`Astronaut::forward_dynamics`] solves:
/// the joint inertia about the roll axis scales with `cos^2(yaw)`, so below 1e-6 (yaw within
/// 5.7e-5 deg of +-90 deg) it is 1e-12 of the segment's and the accelerations carry round-off of
/// 1e-4 relative and more.
pub const EULER_CHAIN_MIN_COS_YAW: f64 = 1e-6;

/// How to model the ball joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BallJoints {
    /// Unit-quaternion spherical joints (nq = 4, nv = 3, no singularity).
    Quaternion,
    /// Three revolutes roll-yaw-pitch through massless intermediate links (nq = nv = 3; the coordinates
    /// are exactly the paper's angles; singular at yaw = +-90 deg).
    EulerChain,
}

/// Joint kind in the anatomical description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnatomicalJointKind {
    /// Three dof: roll, yaw, pitch.
    Ball,
    /// One dof about the proximal z axis.
    Hinge,
}

/// A rigid segment in its anatomical frame (origin at its proximal joint centre, axes parallel to the
/// world in the zero posture).
#[derive(Clone, Debug)]
pub struct SegmentSpec {
    /// Segment name (e.g. `l_upper_leg`).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the segment frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, segment axes (kg m^2).
    pub inertia: Matrix3<f64>,
}

/// An anatomical joint: `proximal` and `distal` segment names, `None` meaning the boot (ground).
#[derive(Clone, Debug)]
pub struct JointSpec {
    /// Joint name (e.g. `l_knee`).
    pub name: String,
    /// Ball or hinge.
    pub kind: AnatomicalJointKind,
    /// Proximal segment (`None` = a boot).
    pub proximal: Option<String>,
    /// Distal segment (`None` = a boot, i.e. the ankles).
    pub distal: Option<String>,
    /// Joint centre in the proximal segment frame (m).
    pub origin_in_proximal: Vector3<f64>,
    /// Initial anatomical angles (rad): roll, yaw, pitch for a ball, one for a hinge.
    pub initial: Vec<f64>,
    /// How a quaternion ball's rotation is read back as angles (its range of motion and bias;
    /// [`scenario::BallReadback`]). Unused by hinges and Euler chains, whose coordinates are angles.
    pub readback: scenario::BallReadback,
}

/// A free rigid body (satellite, capture bar) in its own body frame.
#[derive(Clone, Debug)]
pub struct FreeBodySpec {
    /// Name.
    pub name: String,
    /// Inertia in the body frame.
    pub inertia: SpatialInertia,
}

/// Everything the builder needs, in SI units and the frames of `docs/model.md`.
#[derive(Clone, Debug)]
pub struct AstronautSpec {
    /// The 12 segments.
    pub segments: Vec<SegmentSpec>,
    /// The 13 joints in the scenario's order (their coordinate order).
    pub joints: Vec<JointSpec>,
    /// Mid-palm point in each hand's frame, by hand segment name.
    pub palms: Vec<(String, Vector3<f64>)>,
    /// Free bodies to append (satellite, bar), possibly empty.
    pub free_bodies: Vec<FreeBodySpec>,
    /// Inertia of the right foot body (frame at the right ankle centre, segment axes). Once the boot is
    /// welded the foot has zero velocity and acceleration, so it exerts no force on the constrained
    /// motion; in the open tree it is a segment like the others (a foot much lighter than the
    /// shank makes the open-tree mass matrix ill-conditioned).
    pub right_foot_inertia: SpatialInertia,
}

/// One anatomical joint of the built model.
#[derive(Clone, Debug)]
pub struct AstronautJoint {
    /// Joint name.
    pub name: String,
    /// Ball or hinge.
    pub kind: AnatomicalJointKind,
    /// Whether the tree runs distal -> proximal through it (the left leg).
    pub inverted: bool,
    /// Bodies carrying the joint's coordinates in order (one for a quaternion ball or hinge; roll, yaw,
    /// pitch revolutes for an Euler chain).
    pub bodies: Vec<usize>,
    /// First index in `q`.
    pub idx_q: usize,
    /// First index in `v`.
    pub idx_v: usize,
    /// First index among the 31 anatomical angles.
    pub idx_angle: usize,
    /// Initial anatomical angles (rad).
    pub initial: Vec<f64>,
    /// Read-back of a quaternion ball's rotation ([`JointSpec::readback`]).
    pub readback: scenario::BallReadback,
}

/// Indices of the operational frames.
#[derive(Clone, Copy, Debug)]
pub struct AstronautFrames {
    /// Right foot frame at the right ankle centre (clamped to the foot restraint).
    pub right_boot: usize,
    /// Left mid-palm (left hand axes).
    pub left_palm: usize,
    /// Right mid-palm (right hand axes).
    pub right_palm: usize,
    /// Left shoulder centre (torso axes).
    pub left_shoulder: usize,
    /// Right shoulder centre (torso axes).
    pub right_shoulder: usize,
}

/// The built astronaut (and free bodies).
#[derive(Clone, Debug)]
pub struct Astronaut {
    /// The multibody model.
    pub model: Model,
    /// Ball joint modelling.
    pub ball_joints: BallJoints,
    /// Anatomical joints in coordinate order.
    pub joints: Vec<AstronautJoint>,
    /// The 31 anatomical angle names (`l_ankle.roll`, ..., `l_knee.pitch`, ...), the scenario's `dof_names()`.
    pub angle_names: Vec<String>,
    /// Operational frames.
    pub frames: AstronautFrames,
    /// Segment name -> body index.
    pub segments: Vec<(String, usize)>,
    /// Free body name -> body index.
    pub free_bodies: Vec<(String, usize)>,
    /// Anatomical frame origin of each segment in its body (tree) frame, by segment.
    pub body_from_segment: Vec<(String, Transform)>,
}

enum Node {
    Boot(usize),
    Segment(usize),
}

impl Astronaut {
    /// Build the tree from an anatomical description.
    pub fn build(
        spec: &AstronautSpec,
        ball_joints: BallJoints,
    ) -> Result<Astronaut, AstronautError> {
        let seg_index = |name: &str| -> Result<usize, AstronautError> {
            spec.segments
                .iter()
                .position(|s| s.name == name)
                .ok_or_else(|| AstronautError::Spec(format!("unknown segment `{name}`")))
        };
        // Boots are the `None` ends of the two ankle joints; the left one (name starting "l_") is the
        // ground.
        let ankle_of = |side: &str| -> Result<usize, AstronautError> {
            spec.joints
                .iter()
                .position(|j| j.distal.is_none() && j.name.starts_with(side))
                .ok_or_else(|| AstronautError::Spec(format!("no {side}ankle joint to a boot")))
        };
        let l_ankle = ankle_of("l_")?;
        let r_ankle = ankle_of("r_")?;
        let n_seg = spec.segments.len();
        // Tree frame origin of each segment in its anatomical frame (set when the segment is reached).
        let mut tree_origin: Vec<Option<Vector3<f64>>> = vec![None; n_seg];
        let mut seg_body = vec![0usize; n_seg];
        let mut joint_bodies: Vec<Vec<usize>> = vec![Vec::new(); spec.joints.len()];
        let mut joint_inverted = vec![false; spec.joints.len()];
        let mut joint_used = vec![false; spec.joints.len()];
        let mut b = ModelBuilder::new();
        let mut right_foot_body = None;
        // Breadth-first from the left boot.
        let mut queue: std::collections::VecDeque<(Node, usize)> = Default::default();
        queue.push_back((Node::Boot(l_ankle), 0));
        while let Some((node, body)) = queue.pop_front() {
            // Origin of this node's tree frame relative to its anatomical frame.
            let (node_seg, offset) = match node {
                Node::Boot(_) => (None, Vector3::zeros()),
                Node::Segment(s) => (Some(s), tree_origin[s].unwrap_or_default()),
            };
            for (ji, j) in spec.joints.iter().enumerate() {
                if joint_used[ji] {
                    continue;
                }
                let prox = j.proximal.as_deref().map(seg_index).transpose()?;
                let dist = j.distal.as_deref().map(seg_index).transpose()?;
                let is_prox = prox.is_some() && prox == node_seg;
                let is_dist = match node {
                    Node::Boot(a) => ji == a,
                    Node::Segment(s) => dist == Some(s),
                };
                if !(is_prox || is_dist) {
                    continue;
                }
                joint_used[ji] = true;
                let inverted = is_dist;
                joint_inverted[ji] = inverted;
                // Joint centre in this node's tree frame.
                let centre = if inverted {
                    -offset
                } else {
                    j.origin_in_proximal - offset
                };
                let placement = Transform::from_translation(centre);
                // The segment (or right boot) on the far side.
                let (child_name, child_inertia, child_seg) = if inverted {
                    let s = prox.ok_or_else(|| {
                        AstronautError::Spec(format!("joint `{}` has no proximal segment", j.name))
                    })?;
                    // Reached through its distal joint: tree origin at that joint.
                    tree_origin[s] = Some(j.origin_in_proximal);
                    (spec.segments[s].name.clone(), Some(s), Some(s))
                } else if let Some(s) = dist {
                    tree_origin[s] = Some(Vector3::zeros());
                    (spec.segments[s].name.clone(), Some(s), Some(s))
                } else {
                    ("r_foot".to_string(), None, None)
                };
                let inertia = match child_inertia {
                    Some(s) => {
                        let seg = &spec.segments[s];
                        let o = tree_origin[s].unwrap_or_default();
                        SpatialInertia::new(seg.mass, seg.com - o, seg.inertia)
                    }
                    None => spec.right_foot_inertia,
                };
                let child_body = add_joint(
                    &mut b,
                    j,
                    inverted,
                    ball_joints,
                    body,
                    placement,
                    &child_name,
                    inertia,
                    &mut joint_bodies[ji],
                )?;
                if let Some(s) = child_seg {
                    seg_body[s] = child_body;
                    queue.push_back((Node::Segment(s), child_body));
                } else {
                    right_foot_body = Some(child_body);
                }
            }
        }
        if let Some(ji) = joint_used.iter().position(|u| !u) {
            return Err(AstronautError::Spec(format!(
                "joint `{}` is not reachable from the left boot",
                spec.joints[ji].name
            )));
        }
        let right_foot_body =
            right_foot_body.ok_or_else(|| AstronautError::Spec("right boot not reached".into()))?;
        let _ = r_ankle;
        // Operational frames.
        let right_boot = b.add_frame("right_boot", right_foot_body, Transform::identity())?;
        let mut palm_frames = Vec::new();
        for (hand, p) in &spec.palms {
            let s = seg_index(hand)?;
            let o = tree_origin[s].unwrap_or_default();
            let side = if hand.starts_with("l_") {
                "left"
            } else {
                "right"
            };
            palm_frames.push((
                side,
                b.add_frame(
                    &format!("{side}_palm"),
                    seg_body[s],
                    Transform::from_translation(p - o),
                )?,
            ));
        }
        let palm = |side: &str| {
            palm_frames
                .iter()
                .find(|(s, _)| *s == side)
                .map(|(_, f)| *f)
                .ok_or_else(|| AstronautError::Spec(format!("no {side} palm")))
        };
        let (left_palm, right_palm) = (palm("left")?, palm("right")?);
        let shoulder = |side: &str| -> Result<(usize, Vector3<f64>), AstronautError> {
            let j = spec
                .joints
                .iter()
                .find(|j| j.name == format!("{side}shoulder"))
                .ok_or_else(|| AstronautError::Spec(format!("no joint `{side}shoulder`")))?;
            let s = seg_index(j.proximal.as_deref().unwrap_or(""))?;
            Ok((
                seg_body[s],
                j.origin_in_proximal - tree_origin[s].unwrap_or_default(),
            ))
        };
        let (lb, lp) = shoulder("l_")?;
        let (rb, rp) = shoulder("r_")?;
        let left_shoulder = b.add_frame("left_shoulder", lb, Transform::from_translation(lp))?;
        let right_shoulder = b.add_frame("right_shoulder", rb, Transform::from_translation(rp))?;
        // Free bodies.
        let mut free_bodies = Vec::new();
        for fb in &spec.free_bodies {
            let n = &fb.name;
            let q_names = ["px", "py", "pz", "qx", "qy", "qz", "qw"]
                .iter()
                .map(|s| format!("{n}.{s}"))
                .collect();
            let v_names = ["wx", "wy", "wz", "vx", "vy", "vz"]
                .iter()
                .map(|s| format!("{n}.{s}"))
                .collect();
            let id = b.add_body_named(
                n,
                0,
                JointModel::Free,
                Transform::identity(),
                fb.inertia,
                q_names,
                v_names,
            )?;
            b.add_frame(n, id, Transform::identity())?;
            free_bodies.push((n.clone(), id));
        }
        // Coordinate order: scenario joint order, then free bodies.
        let mut order = Vec::new();
        for jb in &joint_bodies {
            order.extend(jb.iter().copied());
        }
        order.extend(free_bodies.iter().map(|(_, id)| *id));
        let model = b.build_with_order(&order)?;
        let mut joints = Vec::new();
        let mut angle_names = Vec::new();
        for (ji, j) in spec.joints.iter().enumerate() {
            let first = &model.bodies[joint_bodies[ji][0]];
            let names: &[&str] = match j.kind {
                AnatomicalJointKind::Ball => &["roll", "yaw", "pitch"],
                AnatomicalJointKind::Hinge => &["pitch"],
            };
            if j.initial.len() != names.len() {
                return Err(AstronautError::Spec(format!(
                    "joint `{}`: {} initial angles, expected {}",
                    j.name,
                    j.initial.len(),
                    names.len()
                )));
            }
            joints.push(AstronautJoint {
                name: j.name.clone(),
                kind: j.kind,
                inverted: joint_inverted[ji],
                bodies: joint_bodies[ji].clone(),
                idx_q: first.idx_q,
                idx_v: first.idx_v,
                idx_angle: angle_names.len(),
                initial: j.initial.clone(),
                readback: j.readback,
            });
            angle_names.extend(names.iter().map(|s| format!("{}.{s}", j.name)));
        }
        let segments = spec
            .segments
            .iter()
            .enumerate()
            .map(|(s, seg)| (seg.name.clone(), seg_body[s]))
            .collect();
        let body_from_segment = spec
            .segments
            .iter()
            .enumerate()
            .map(|(s, seg)| {
                (
                    seg.name.clone(),
                    Transform::from_translation(-tree_origin[s].unwrap_or_default()),
                )
            })
            .collect();
        Ok(Astronaut {
            model,
            ball_joints,
            joints,
            angle_names,
            frames: AstronautFrames {
                right_boot,
                left_palm,
                right_palm,
                left_shoulder,
                right_shoulder,
            },
            segments,
            free_bodies,
            body_from_segment,
        })
    }

    /// Number of anatomical angles (31).
    pub fn n_angles(&self) -> usize {
        self.angle_names.len()
    }

    /// Body index of a segment.
    pub fn segment_body(&self, name: &str) -> Result<usize, ModelError> {
        self.segments
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| *b)
            .ok_or_else(|| ModelError::UnknownBody(name.into()))
    }

    /// Body index of a free body (`satellite`, `bar`).
    pub fn free_body(&self, name: &str) -> Result<usize, ModelError> {
        self.free_bodies
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| *b)
            .ok_or_else(|| ModelError::UnknownBody(name.into()))
    }

    /// The 31 initial anatomical angles (rad).
    pub fn initial_angles(&self) -> DVector<f64> {
        let mut a = DVector::zeros(self.n_angles());
        for j in &self.joints {
            for (k, x) in j.initial.iter().enumerate() {
                a[j.idx_angle + k] = *x;
            }
        }
        a
    }

    /// The model configuration of 31 anatomical angles (free bodies, if any, at identity).
    pub fn q_from_angles(&self, angles: &DVector<f64>) -> DVector<f64> {
        assert_eq!(
            angles.len(),
            self.n_angles(),
            "expected 31 anatomical angles"
        );
        let mut q = self.model.neutral();
        self.write_angles(angles, &mut q);
        q
    }

    /// Overwrite the astronaut part of `q` with the configuration of `angles` (free bodies untouched).
    pub fn write_angles(&self, angles: &DVector<f64>, q: &mut DVector<f64>) {
        for j in &self.joints {
            let a = &angles.as_slice()[j.idx_angle..];
            match (j.kind, self.ball_joints) {
                (AnatomicalJointKind::Hinge, _)
                | (AnatomicalJointKind::Ball, BallJoints::EulerChain) => {
                    let n = if j.kind == AnatomicalJointKind::Ball {
                        3
                    } else {
                        1
                    };
                    q.as_mut_slice()[j.idx_q..j.idx_q + n].copy_from_slice(&a[..n]);
                }
                (AnatomicalJointKind::Ball, BallJoints::Quaternion) => {
                    let r = ryp_matrix(a[0], a[1], a[2]);
                    let u =
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
                    quat_to_slice(&u, &mut q.as_mut_slice()[j.idx_q..j.idx_q + 4]);
                }
            }
        }
    }

    /// The 31 anatomical angles of a configuration. A quaternion ball's rotation is read back with
    /// its range of motion ([`AstronautJoint::readback`]), so yaw beyond 90 deg reads as itself.
    pub fn angles_from_q(&self, q: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(self.n_angles());
        for j in &self.joints {
            let qs = &q.as_slice()[j.idx_q..];
            match (j.kind, self.ball_joints) {
                (AnatomicalJointKind::Hinge, _) => out[j.idx_angle] = qs[0],
                (AnatomicalJointKind::Ball, BallJoints::EulerChain) => {
                    for k in 0..3 {
                        out[j.idx_angle + k] = qs[k];
                    }
                }
                (AnatomicalJointKind::Ball, BallJoints::Quaternion) => {
                    let a = j.readback.angles(&quat_to_matrix(&qs[..4]));
                    for (k, x) in a.iter().enumerate() {
                        out[j.idx_angle + k] = *x;
                    }
                }
            }
        }
        out
    }

    /// Model velocity of anatomical angles and their rates (free bodies at rest). For quaternion balls
    /// `omega_distal = E(angles) rates` ([`ryp_rate_matrix`]).
    pub fn v_from_angle_rates(&self, angles: &DVector<f64>, rates: &DVector<f64>) -> DVector<f64> {
        let mut v = DVector::zeros(self.model.nv);
        for j in &self.joints {
            let a = &angles.as_slice()[j.idx_angle..];
            let r = &rates.as_slice()[j.idx_angle..];
            match (j.kind, self.ball_joints) {
                (AnatomicalJointKind::Hinge, _) => v[j.idx_v] = r[0],
                (AnatomicalJointKind::Ball, BallJoints::EulerChain) => {
                    for k in 0..3 {
                        v[j.idx_v + k] = r[k];
                    }
                }
                (AnatomicalJointKind::Ball, BallJoints::Quaternion) => {
                    let w = ryp_rate_matrix(a[0], a[1], a[2]) * Vector3::new(r[0], r[1], r[2]);
                    v.as_mut_slice()[j.idx_v..j.idx_v + 3].copy_from_slice(w.as_slice());
                }
            }
        }
        v
    }

    /// Model acceleration of anatomical angles, rates and accelerations (free bodies at rest). For
    /// quaternion balls `omega_distal' = E accels + E' rates`.
    pub fn a_from_angle_accels(
        &self,
        angles: &DVector<f64>,
        rates: &DVector<f64>,
        accels: &DVector<f64>,
    ) -> DVector<f64> {
        let mut a = self.v_from_angle_rates(angles, accels);
        if self.ball_joints == BallJoints::Quaternion {
            for j in &self.joints {
                if j.kind != AnatomicalJointKind::Ball {
                    continue;
                }
                let an = &angles.as_slice()[j.idx_angle..];
                let r = &rates.as_slice()[j.idx_angle..];
                let extra =
                    ryp_rate_matrix_dot(an[1], an[2], r[1], r[2]) * Vector3::new(r[0], r[1], r[2]);
                for k in 0..3 {
                    a[j.idx_v + k] += extra[k];
                }
            }
        }
        a
    }

    /// Anatomical generalised forces (one per angle, N m) from model generalised forces `tau_model`:
    /// `tau_angles = Eᵀ tau_model` per quaternion ball (power is the same in both coordinates); a copy
    /// for Euler chains and hinges.
    pub fn angle_torques(&self, angles: &DVector<f64>, tau_model: &DVector<f64>) -> DVector<f64> {
        let mut out = DVector::zeros(self.n_angles());
        for j in &self.joints {
            let n = if j.kind == AnatomicalJointKind::Ball {
                3
            } else {
                1
            };
            if j.kind == AnatomicalJointKind::Ball && self.ball_joints == BallJoints::Quaternion {
                let an = &angles.as_slice()[j.idx_angle..];
                let e = ryp_rate_matrix(an[0], an[1], an[2]);
                let t = Vector3::new(
                    tau_model[j.idx_v],
                    tau_model[j.idx_v + 1],
                    tau_model[j.idx_v + 2],
                );
                let ta = e.transpose() * t;
                for k in 0..3 {
                    out[j.idx_angle + k] = ta[k];
                }
            } else {
                for k in 0..n {
                    out[j.idx_angle + k] = tau_model[j.idx_v + k];
                }
            }
        }
        out
    }

    /// Forward dynamics ([`multibody::aba::try_aba`]) of the astronaut model: joint accelerations
    /// at `(q, v)` under `tau` and `f_ext`. An Euler-chain ball within
    /// [`EULER_CHAIN_MIN_COS_YAW`] of yaw = +-90 deg is an error naming the joint
    /// ([`AstronautError::GimbalLock`]), as is any other singular joint inertia; never a panic.
    pub fn forward_dynamics<'w>(
        &self,
        ws: &'w mut Workspace,
        q: &DVector<f64>,
        v: &DVector<f64>,
        tau: &DVector<f64>,
        f_ext: Option<&[multibody::SpatialForce]>,
    ) -> Result<&'w DVector<f64>, AstronautError> {
        if self.ball_joints == BallJoints::EulerChain {
            for j in &self.joints {
                if j.kind != AnatomicalJointKind::Ball {
                    continue;
                }
                let yaw = q[j.idx_q + 1];
                if yaw.cos().abs() < EULER_CHAIN_MIN_COS_YAW {
                    return Err(AstronautError::GimbalLock {
                        joint: j.name.clone(),
                        yaw_deg: yaw.to_degrees(),
                    });
                }
            }
        }
        Ok(multibody::aba::try_aba(&self.model, ws, q, v, tau, f_ext)?)
    }

    /// Shoulder midpoint in world coordinates (m), from the placements of the last kinematics call.
    pub fn shoulder_midpoint(&self, ws: &Workspace) -> Vector3<f64> {
        let l = frame_placement(&self.model, ws, self.frames.left_shoulder);
        let r = frame_placement(&self.model, ws, self.frames.right_shoulder);
        (l.translation + r.translation) * 0.5
    }
}

/// Add the bodies of one anatomical joint below `parent`; returns the body of the far segment.
#[allow(clippy::too_many_arguments)]
fn add_joint(
    b: &mut ModelBuilder,
    j: &JointSpec,
    inverted: bool,
    balls: BallJoints,
    parent: usize,
    placement: Transform,
    child_name: &str,
    inertia: SpatialInertia,
    bodies: &mut Vec<usize>,
) -> Result<usize, ModelError> {
    let n = &j.name;
    let sign = if inverted { -1.0 } else { 1.0 };
    match (j.kind, balls) {
        (AnatomicalJointKind::Hinge, _) => {
            let id = b.add_body_named(
                child_name,
                parent,
                JointModel::Revolute {
                    axis: Vector3::z() * sign,
                },
                placement,
                inertia,
                vec![format!("{n}.pitch")],
                vec![format!("{n}.pitch")],
            )?;
            bodies.push(id);
            Ok(id)
        }
        (AnatomicalJointKind::Ball, BallJoints::Quaternion) => {
            let id = b.add_body_named(
                child_name,
                parent,
                JointModel::Spherical { inverted },
                placement,
                inertia,
                ["qx", "qy", "qz", "qw"]
                    .iter()
                    .map(|s| format!("{n}.{s}"))
                    .collect(),
                ["wx", "wy", "wz"]
                    .iter()
                    .map(|s| format!("{n}.{s}"))
                    .collect(),
            )?;
            bodies.push(id);
            Ok(id)
        }
        (AnatomicalJointKind::Ball, BallJoints::EulerChain) => {
            // Anatomical R = Rx(roll) Ry(yaw) Rz(pitch). Inverted: Rᵀ = Rz(-pitch) Ry(-yaw) Rx(-roll).
            let axes = [
                ("roll", Vector3::x()),
                ("yaw", Vector3::y()),
                ("pitch", Vector3::z()),
            ];
            let seq: Vec<usize> = if inverted {
                vec![2, 1, 0]
            } else {
                vec![0, 1, 2]
            };
            let mut ids = [0usize; 3];
            let mut p = parent;
            let mut place = placement;
            for (k, &ax) in seq.iter().enumerate() {
                let (label, axis) = axes[ax];
                let last = k == 2;
                let name = if last {
                    child_name.to_string()
                } else {
                    format!("{n}.{label}_link")
                };
                let id = b.add_body_named(
                    &name,
                    p,
                    JointModel::Revolute { axis: axis * sign },
                    place,
                    if last {
                        inertia
                    } else {
                        SpatialInertia::zero()
                    },
                    vec![format!("{n}.{label}")],
                    vec![format!("{n}.{label}")],
                )?;
                ids[ax] = id;
                p = id;
                place = Transform::identity();
            }
            bodies.extend_from_slice(&ids);
            Ok(p)
        }
    }
}
