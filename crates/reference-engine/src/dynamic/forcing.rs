//! The applied forces of the dynamic coupling: passive joint torques (eqs. 6-7), v-guide/ring contact
//! (eqs. 1-3) on the bar and the satellite, and the hand push as joint torques `J_palm^T F_H`
//! (eqs. 4-5).

use super::DynamicError;
use ::astronaut::{ryp_rate_matrix, AnatomicalJointKind, Astronaut};
use multibody::constraint::Forcing;
use multibody::joint::{quat_from_slice, quat_to_matrix};
use multibody::kinematics::{frame_placement, frame_velocity_world_aligned};
use multibody::{Model, SpatialForce, Workspace};
use nalgebra::{DMatrix, DVector, Matrix3, Unit, Vector3};
use scenario::Scenario;
use task_physics::{
    arm_extension, contact_force, hand_forces, passive_torques, BodyState, ContactForce, HandForces,
};

/// The task forces of the last evaluation (for the recorder).
#[derive(Clone, Debug)]
pub(crate) struct LastForces {
    pub bar: BodyState,
    pub satellite: BodyState,
    /// Left, right v-guide.
    pub contact: [ContactForce; 2],
    pub hand: HandForces,
}

/// One anatomical joint's coordinates in the model and among the 31 angles.
#[derive(Clone, Copy, Debug)]
struct JointMap {
    ball: bool,
    idx_q: usize,
    idx_v: usize,
    idx_angle: usize,
    /// A ball's read-back against its range of motion (yaw beyond 90 deg reads as itself).
    readback: scenario::BallReadback,
}

/// The STS-49 forcing (see the module docs of `dynamic`).
pub(crate) struct Sts49Forcing<'s> {
    scn: &'s Scenario,
    joints: Vec<JointMap>,
    bar: usize,
    sat: usize,
    left_hand: usize,
    right_hand: usize,
    left_shoulder: usize,
    right_shoulder: usize,
    angles: Vec<f64>,
    rates: Vec<f64>,
    tau_angles: Vec<f64>,
    /// `E^-1` of each ball at the last evaluation (identity for hinges, unused).
    e_inv: Vec<Matrix3<f64>>,
    /// Forces of the last evaluation.
    pub last: Option<LastForces>,
}

impl<'s> Sts49Forcing<'s> {
    pub(crate) fn new(scn: &'s Scenario, astro: &Astronaut) -> Result<Self, DynamicError> {
        let joints: Vec<JointMap> = astro
            .joints
            .iter()
            .map(|j| JointMap {
                ball: j.kind == AnatomicalJointKind::Ball,
                idx_q: j.idx_q,
                idx_v: j.idx_v,
                idx_angle: j.idx_angle,
                readback: j.readback,
            })
            .collect();
        let n = astro.n_angles();
        Ok(Self {
            scn,
            bar: astro.free_body("bar")?,
            sat: astro.free_body("satellite")?,
            left_hand: astro.model.frames[astro.frames.left_palm].body,
            right_hand: astro.model.frames[astro.frames.right_palm].body,
            left_shoulder: astro.frames.left_shoulder,
            right_shoulder: astro.frames.right_shoulder,
            e_inv: vec![Matrix3::identity(); joints.len()],
            joints,
            angles: vec![0.0; n],
            rates: vec![0.0; n],
            tau_angles: vec![0.0; n],
            last: None,
        })
    }

    /// Anatomical angles and rates from `(q, v)` into `self.angles`, `self.rates` (and `E^-1`).
    fn read_angles(&mut self, q: &[f64], v: &[f64]) {
        for (k, j) in self.joints.iter().enumerate() {
            if j.ball {
                let [r, y, p] = j.readback.angles(&quat_to_matrix(&q[j.idx_q..j.idx_q + 4]));
                // Singular only at yaw = +-90 deg exactly, where the Euler-angle law itself is
                // (the rates of roll and pitch are not defined there); NaN then stops the
                // integration with a clear time.
                let e_inv = ryp_rate_matrix(r, y, p)
                    .try_inverse()
                    .unwrap_or(Matrix3::from_element(f64::NAN));
                let rates = e_inv * Vector3::new(v[j.idx_v], v[j.idx_v + 1], v[j.idx_v + 2]);
                self.angles[j.idx_angle..j.idx_angle + 3].copy_from_slice(&[r, y, p]);
                self.rates[j.idx_angle..j.idx_angle + 3].copy_from_slice(rates.as_slice());
                self.e_inv[k] = e_inv;
            } else {
                self.angles[j.idx_angle] = q[j.idx_q];
                self.rates[j.idx_angle] = v[j.idx_v];
            }
        }
    }

    /// The 31 anatomical angles (rad), rates (rad/s) and accelerations (rad/s^2) of a model state
    /// and its joint accelerations `vdot`. A ball's angle accelerations are
    /// `E^-1 (omega' - E' angle_rates)`.
    pub(crate) fn anatomical(
        &mut self,
        astro: &Astronaut,
        q: &[f64],
        v: &[f64],
        vdot: &[f64],
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        self.read_angles(q, v);
        let mut acc = vec![0.0; astro.n_angles()];
        for (k, j) in self.joints.iter().enumerate() {
            if j.ball {
                let a = &self.angles[j.idx_angle..j.idx_angle + 3];
                let r = &self.rates[j.idx_angle..j.idx_angle + 3];
                let (sy, cy) = a[1].sin_cos();
                let (sp, cp) = a[2].sin_cos();
                // dE/dyaw and dE/dpitch of E = [[cy cp, sp, 0], [-cy sp, cp, 0], [sy, 0, 1]].
                let de_dy = Matrix3::new(-sy * cp, 0.0, 0.0, sy * sp, 0.0, 0.0, cy, 0.0, 0.0);
                let de_dp = Matrix3::new(-cy * sp, cp, 0.0, -cy * cp, -sp, 0.0, 0.0, 0.0, 0.0);
                let e_dot = de_dy * r[1] + de_dp * r[2];
                let omega_dot = Vector3::new(vdot[j.idx_v], vdot[j.idx_v + 1], vdot[j.idx_v + 2]);
                let rr = Vector3::new(r[0], r[1], r[2]);
                let aa = self.e_inv[k] * (omega_dot - e_dot * rr);
                acc[j.idx_angle..j.idx_angle + 3].copy_from_slice(aa.as_slice());
            } else {
                acc[j.idx_angle] = vdot[j.idx_v];
            }
        }
        (self.angles.clone(), self.rates.clone(), acc)
    }
}

/// State of a free body from its free-joint coordinates (`q`: position, quaternion x y z w
/// world_from_body; `v`: body twist in body axes).
fn body_state(model: &Model, body: usize, q: &[f64], v: &[f64]) -> BodyState {
    let b = &model.bodies[body];
    let (iq, iv) = (b.idx_q, b.idx_v);
    let r = quat_to_matrix(&q[iq + 3..iq + 7]);
    BodyState {
        position: Vector3::new(q[iq], q[iq + 1], q[iq + 2]),
        orientation: quat_from_slice(&q[iq + 3..iq + 7]),
        velocity: r * Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]),
        omega: r * Vector3::new(v[iv], v[iv + 1], v[iv + 2]),
    }
}

/// Adds the world force `force` at world point `point` to body `b`'s external wrench (body frame,
/// about the body origin).
fn add_world_force(
    ws: &Workspace,
    f_ext: &mut [SpatialForce],
    b: usize,
    force: &Vector3<f64>,
    point: &Vector3<f64>,
) {
    let wfb = &ws.world_from_body[b];
    let rt = wfb.rotation.transpose();
    let moment = (point - wfb.translation).cross(force);
    f_ext[b] += SpatialForce::new(rt * moment, rt * force);
}

impl Forcing for Sts49Forcing<'_> {
    fn apply(
        &mut self,
        t: f64,
        model: &Model,
        ws: &Workspace,
        q: &DVector<f64>,
        v: &DVector<f64>,
        tau: &mut DVector<f64>,
        f_ext: &mut [SpatialForce],
    ) {
        let scn = self.scn;
        let (qs, vs) = (q.as_slice(), v.as_slice());

        // Eqs. 6-7 on the anatomical angles, mapped to the model's generalised forces.
        self.read_angles(qs, vs);
        passive_torques(
            &scn.astronaut,
            &self.angles,
            &self.rates,
            &mut self.tau_angles,
        );
        for (k, j) in self.joints.iter().enumerate() {
            if j.ball {
                let ta = Vector3::new(
                    self.tau_angles[j.idx_angle],
                    self.tau_angles[j.idx_angle + 1],
                    self.tau_angles[j.idx_angle + 2],
                );
                let tv = self.e_inv[k].transpose() * ta;
                for a in 0..3 {
                    tau[j.idx_v + a] += tv[a];
                }
            } else {
                tau[j.idx_v] += self.tau_angles[j.idx_angle];
            }
        }

        // Eqs. 1-3 per v-guide: on the bar at the apex, the opposite on the satellite there.
        let bar = body_state(model, self.bar, qs, vs);
        let satellite = body_state(model, self.sat, qs, vs);
        let ring = &scn.satellite.ring;
        let contact = [
            contact_force(
                &bar,
                &scn.bar.guide_left_body,
                &satellite,
                ring,
                &scn.contact,
            ),
            contact_force(
                &bar,
                &scn.bar.guide_right_body,
                &satellite,
                ring,
                &scn.contact,
            ),
        ];
        for c in &contact {
            add_world_force(ws, f_ext, self.bar, &c.force, &c.point);
            add_world_force(ws, f_ext, self.sat, &(-c.force), &c.point);
        }

        // Eqs. 4-5, driven by the astronaut's own arm extension, as joint torques J_palm^T F_H.
        let sl = frame_placement(model, ws, self.left_shoulder).translation;
        let sr = frame_placement(model, ws, self.right_shoulder).translation;
        let vl = frame_velocity_world_aligned(model, ws, self.left_shoulder).linear;
        let vr = frame_velocity_world_aligned(model, ws, self.right_shoulder).linear;
        let wheel = bar.point_world(&scn.bar.wheel_centre_body);
        let wheel_velocity = bar.point_velocity(&wheel);
        let (e, e_dot) = arm_extension(
            &((sl + sr) * 0.5),
            &((vl + vr) * 0.5),
            &wheel,
            &wheel_velocity,
        );
        let normal = Unit::new_normalize(satellite.vector_world(ring.normal_body.as_ref()));
        let hand = hand_forces(
            &scn.hand,
            t,
            &bar,
            &scn.bar,
            &normal,
            ring.radius,
            e,
            e_dot,
            &contact[0].friction_on_bar(),
            &contact[1].friction_on_bar(),
        );
        // tau_H = sum over hands J_palm^T F_H: applied as the palm forces on the hand bodies, whose
        // generalised forces the constrained system forms with RNEA's backward pass (the same
        // J^T F, without building the two Jacobians).
        let palm_forces = hand.palm_forces();
        for (body, (point, force)) in [
            (self.left_hand, palm_forces[0]),
            (self.right_hand, palm_forces[1]),
        ] {
            add_world_force(ws, f_ext, body, &force, &point);
        }
        self.last = Some(LastForces {
            bar,
            satellite,
            contact,
            hand,
        });
    }

    /// `D = -d tau / d v` of eq. 6's damping: `b` on a hinge, `b E^-T E^-1` on a ball (the rates
    /// are `E^-1 omega`, the torques map back by `E^-T`); the stops have no damping.
    fn damping(
        &mut self,
        _model: &Model,
        q: &DVector<f64>,
        v: &DVector<f64>,
        d: &mut DMatrix<f64>,
    ) -> bool {
        self.read_angles(q.as_slice(), v.as_slice());
        for (k, j) in self.joints.iter().enumerate() {
            let b = self.scn.astronaut.joints[k].damping;
            if j.ball {
                let block = self.e_inv[k].transpose() * self.e_inv[k] * b;
                for r in 0..3 {
                    for c in 0..3 {
                        d[(j.idx_v + r, j.idx_v + c)] = block[(r, c)];
                    }
                }
            } else {
                d[(j.idx_v, j.idx_v)] = b;
            }
        }
        true
    }
}
