//! Posture by inverse kinematics on rapier's multibody (kinematic coupling).
//!
//! rapier's own `Multibody::inverse_kinematics` drives one link of one branch; the astronaut has
//! three closure frames (right boot, two palms) and 13 redundant dof, so this crate solves the
//! posture itself, with rapier's forward kinematics and body Jacobians.
//!
//! # Problem (docs/model.md, "Two couplings")
//! Find the 31 anatomical angles `q` with the closure residual `c(q) = 0` (18 rows: right boot,
//! left palm, right palm; each `[rotation (3); position (3)]` in world axes, the rotation error
//! being `log(R R_target^T)`), minimising the joint-spring energy
//! `E = 1/2 sum k_j (q_j - q_b,j)^2 + 1/2 sum k_l (q_j - q_l,j)^2 [past a stop]` (eqs. 6-7).
//!
//! # Iteration (Gauss-Newton SQP, damped)
//! `(J H^-1 J^T + mu^2 I) lambda = c - J H^-1 g`, `dq = -H^-1 (g + J^T lambda)`, with
//! `g = dE/dq`, `H = diag(k + k_l [past a stop])`. At convergence `c = 0` and `g + J^T lambda = 0`:
//! the KKT point of the exact problem, whatever `mu`.
//!
//! # Rates
//! `qdot = H^-1 J^T (J H^-1 J^T)^-1 w` with `w` the twists the bar imposes on the closure frames,
//! and `J qddot = a - Jdot qdot` likewise (`Jdot qdot` by a central difference of `J` along
//! `qdot`). First order in the redundancy (the constraint-curvature term is neglected), the same
//! choice as the reference solver.

use nalgebra::{DMatrix, DVector, Isometry3, Vector3};
use rapier3d_f64::dynamics::{MultibodyJointSet, RigidBodyHandle, RigidBodySet};
use scenario::Astronaut;

use crate::astronaut::{BallJointModel, Rig};
use crate::convert::{pose_from_rapier, vec_from_rapier};
use crate::error::EngineError;

/// Number of closure rows.
pub const N_CONSTRAINTS: usize = 18;

/// A frame that must follow a target: a point and orientation on a rig body.
#[derive(Clone, Copy, Debug)]
pub struct ClosureFrame {
    /// The rig body carrying the frame.
    pub body: RigidBodyHandle,
    /// Frame pose in the body frame.
    pub body_from_frame: Isometry3<f64>,
}

/// Motion of a closure frame's target: pose, twist and its derivative (world frame).
///
/// [`FrameTarget::advanced`] moves it along its second-order Taylor expansion.
#[derive(Clone, Copy, Debug)]
pub struct FrameTarget {
    /// Target pose of the frame.
    pub pose: Isometry3<f64>,
    /// Angular velocity, rad/s.
    pub omega: Vector3<f64>,
    /// Velocity of the frame origin, m/s.
    pub velocity: Vector3<f64>,
    /// Angular acceleration, rad/s^2.
    pub alpha: Vector3<f64>,
    /// Acceleration of the frame origin, m/s^2.
    pub acceleration: Vector3<f64>,
}

impl FrameTarget {
    /// The target `tau` seconds later on its second-order Taylor expansion:
    /// `p + v tau + a tau^2 / 2`, `R <- exp(w tau + alpha tau^2 / 2) R` (both exact to O(tau^3)),
    /// rates advanced to first order.
    pub fn advanced(&self, tau: f64) -> Self {
        let rot = nalgebra::UnitQuaternion::from_scaled_axis(
            self.omega * tau + self.alpha * (0.5 * tau * tau),
        );
        let p = self.pose.translation.vector
            + self.velocity * tau
            + self.acceleration * (0.5 * tau * tau);
        FrameTarget {
            pose: Isometry3::from_parts(p.into(), rot * self.pose.rotation),
            omega: self.omega + self.alpha * tau,
            velocity: self.velocity + self.acceleration * tau,
            alpha: self.alpha,
            acceleration: self.acceleration,
        }
    }
}

/// Solver settings.
#[derive(Clone, Copy, Debug)]
pub struct IkSettings {
    /// Convergence bound on the residual norm (m / rad).
    pub tol_residual: f64,
    /// Convergence bound on the step norm (rad).
    pub tol_step: f64,
    /// Iteration cap.
    pub max_iterations: usize,
    /// Residual below which a posture is used even if not converged (m / rad).
    pub tol_fail: f64,
    /// Damping `mu` of the Schur complement (units of `sqrt(1 / (N m))`-scaled rows).
    pub damping: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            tol_residual: 1e-9,
            tol_step: 1e-8,
            max_iterations: 100,
            tol_fail: 1e-2,
            damping: 1e-6,
        }
    }
}

/// Posture and rates at one instant.
#[derive(Clone, Debug)]
pub struct PostureState {
    /// Anatomical angles, rad.
    pub q: DVector<f64>,
    /// Rates, rad/s.
    pub qdot: DVector<f64>,
    /// Accelerations, rad/s^2.
    pub qddot: DVector<f64>,
    /// Shoulder midpoint, world, m.
    pub shoulder_midpoint: Vector3<f64>,
    /// Its velocity, m/s.
    pub shoulder_midpoint_velocity: Vector3<f64>,
    /// Iterations used.
    pub iterations: usize,
    /// Final residual norm.
    pub residual: f64,
}

/// The joint springs seen by the IK energy (per anatomical dof).
#[derive(Clone, Debug)]
pub struct Springs {
    /// Eq. 6 stiffness times the joint's posture-rule weight, N m/rad.
    pub k: DVector<f64>,
    /// Bias angles, rad.
    pub bias: DVector<f64>,
    /// Stop limits, rad.
    pub limits: Vec<(f64, f64)>,
    /// Eq. 7 stop stiffness, N m/rad.
    pub k_stop: f64,
}

impl Springs {
    /// From the scenario's joints.
    pub fn new(astronaut: &Astronaut) -> Self {
        let mut k = Vec::new();
        let mut limits = Vec::new();
        for j in &astronaut.joints {
            for d in 0..j.kind.n_dof() {
                // The posture rule's weight picks which joints take the motion (Joint::posture_weight).
                k.push(j.stiffness * j.posture_weight);
                limits.push(j.limits[d]);
            }
        }
        Self {
            k: DVector::from_vec(k),
            bias: DVector::from_vec(astronaut.bias_coordinates()),
            limits,
            k_stop: astronaut.k_stop,
        }
    }

    /// Energy gradient and Hessian diagonal at `q`.
    fn gradient_hessian(&self, q: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let n = q.len();
        let mut g = DVector::zeros(n);
        let mut h = DVector::zeros(n);
        for i in 0..n {
            g[i] = self.k[i] * (q[i] - self.bias[i]);
            h[i] = self.k[i];
            let (lo, hi) = self.limits[i];
            if q[i] > hi {
                g[i] += self.k_stop * (q[i] - hi);
                h[i] += self.k_stop;
            } else if q[i] < lo {
                g[i] += self.k_stop * (q[i] - lo);
                h[i] += self.k_stop;
            }
        }
        (g, h)
    }
}

/// The posture solver: a rig (revolute-chain balls) in its own rapier sets, never stepped.
pub struct PostureSolver {
    /// The rig.
    pub rig: Rig,
    bodies: RigidBodySet,
    multibody_joints: MultibodyJointSet,
    /// Closure frames: right boot, left palm, right palm.
    pub frames: [ClosureFrame; 3],
    /// Springs.
    pub springs: Springs,
    /// Settings.
    pub settings: IkSettings,
    /// (anatomical index -> (tree dof, sign)).
    dof_map: Vec<(usize, f64)>,
    torso: RigidBodyHandle,
    shoulders_in_torso: [Vector3<f64>; 2],
    /// Current angles (warm start).
    q: DVector<f64>,
    /// Rates at the last solve.
    qdot: DVector<f64>,
}

impl PostureSolver {
    /// Builds the solver's private rig at the posture `q0`.
    pub fn new(
        astronaut: &Astronaut,
        q0: &[f64],
        make_frames: impl FnOnce(&Rig) -> [ClosureFrame; 3],
    ) -> Result<Self, EngineError> {
        let mut bodies = RigidBodySet::new();
        let mut multibody_joints = MultibodyJointSet::new();
        let rig = Rig::build(
            astronaut,
            BallJointModel::RevoluteChain,
            &mut bodies,
            &mut multibody_joints,
        )?;
        let frames = make_frames(&rig);
        let mb = rig.multibody(&multibody_joints);
        let dof_map = rig
            .chain_dof_map(mb)
            .into_iter()
            .map(|m| m.expect("chain model maps every dof"))
            .collect();
        let torso_idx = astronaut
            .segment_index("torso")
            .ok_or_else(|| EngineError::Model("no segment `torso`".into()))?;
        let sh = |name: &str| {
            astronaut
                .joint(name)
                .map(|j| j.origin_in_parent)
                .ok_or_else(|| EngineError::Model(format!("no joint `{name}`")))
        };
        let shoulders_in_torso = [sh("l_shoulder")?, sh("r_shoulder")?];
        let torso = rig.segments[torso_idx];
        let mut s = Self {
            rig,
            bodies,
            multibody_joints,
            frames,
            springs: Springs::new(astronaut),
            settings: IkSettings::default(),
            dof_map,
            torso,
            shoulders_in_torso,
            q: DVector::from_column_slice(q0),
            qdot: DVector::zeros(q0.len()),
        };
        s.set(&DVector::from_column_slice(q0));
        Ok(s)
    }

    /// The rig's private sets (for reading poses after a solve).
    pub fn sets(&self) -> (&RigidBodySet, &MultibodyJointSet) {
        (&self.bodies, &self.multibody_joints)
    }

    fn set(&mut self, q: &DVector<f64>) {
        self.rig
            .set_posture(q.as_slice(), &mut self.bodies, &mut self.multibody_joints);
    }

    /// World pose of a rig body at the current posture.
    pub fn body_pose(&self, body: RigidBodyHandle) -> Isometry3<f64> {
        let mb = self.rig.multibody(&self.multibody_joints);
        let id = self
            .multibody_joints
            .rigid_body_link(body)
            .expect("link")
            .id;
        pose_from_rapier(mb.link(id).expect("link").local_to_world())
    }

    /// World pose of closure frame `i` at the current posture.
    pub fn frame_pose(&self, i: usize) -> Isometry3<f64> {
        self.body_pose(self.frames[i].body) * self.frames[i].body_from_frame
    }

    /// 6 x n Jacobian (`[angular; linear]` rows, world axes) of a point fixed on `body`, in
    /// anatomical coordinates.
    fn point_jacobian(&self, body: RigidBodyHandle, point_world: &Vector3<f64>) -> DMatrix<f64> {
        let mb = self.rig.multibody(&self.multibody_joints);
        let link_id = self
            .multibody_joints
            .rigid_body_link(body)
            .expect("link")
            .id;
        let link = mb.link(link_id).expect("link");
        let jb = mb.body_jacobian(link_id);
        let com_local = vec_from_rapier(self.bodies[body].mass_properties().local_mprops.local_com);
        let com_world = pose_from_rapier(link.local_to_world()) * nalgebra::Point3::from(com_local);
        let r = point_world - com_world.coords;
        let n = self.q.len();
        let mut j = DMatrix::zeros(6, n);
        for (i, &(dof, sign)) in self.dof_map.iter().enumerate() {
            let lin = Vector3::new(jb[(0, dof)], jb[(1, dof)], jb[(2, dof)]);
            let ang = Vector3::new(jb[(3, dof)], jb[(4, dof)], jb[(5, dof)]);
            let lin_p = lin + ang.cross(&r);
            for k in 0..3 {
                j[(k, i)] = sign * ang[k];
                j[(3 + k, i)] = sign * lin_p[k];
            }
        }
        j
    }

    /// Stacked closure Jacobian (18 x n) at the current posture.
    fn closure_jacobian(&self) -> DMatrix<f64> {
        let n = self.q.len();
        let mut j = DMatrix::zeros(N_CONSTRAINTS, n);
        for f in 0..3 {
            let p = self.frame_pose(f).translation.vector;
            let jf = self.point_jacobian(self.frames[f].body, &p);
            j.view_mut((6 * f, 0), (6, n)).copy_from(&jf);
        }
        j
    }

    fn residual(&self, targets: &[FrameTarget; 3]) -> DVector<f64> {
        let mut c = DVector::zeros(N_CONSTRAINTS);
        for f in 0..3 {
            let x = self.frame_pose(f);
            let e_rot = (x.rotation * targets[f].pose.rotation.inverse()).scaled_axis();
            let e_pos = x.translation.vector - targets[f].pose.translation.vector;
            for k in 0..3 {
                c[6 * f + k] = e_rot[k];
                c[6 * f + 3 + k] = e_pos[k];
            }
        }
        c
    }

    /// Weighted minimum-norm solve `x = H^-1 J^T (J H^-1 J^T + mu^2 I)^-1 b`.
    fn weighted_solve(
        j: &DMatrix<f64>,
        h: &DVector<f64>,
        b: &DVector<f64>,
        mu: f64,
    ) -> DVector<f64> {
        let hinv_jt = {
            let mut m = j.transpose();
            for (i, mut row) in m.row_iter_mut().enumerate() {
                row /= h[i];
            }
            m
        };
        let mut s = j * &hinv_jt;
        for i in 0..s.nrows() {
            s[(i, i)] += mu * mu;
        }
        let y = s
            .cholesky()
            .map(|c| c.solve(b))
            .unwrap_or_else(|| DVector::zeros(b.len()));
        hinv_jt * y
    }

    /// Solves the posture at time `time` for the closure targets, warm-started from the last
    /// solution; returns the posture and its rates.
    pub fn solve(
        &mut self,
        time: f64,
        targets: &[FrameTarget; 3],
    ) -> Result<PostureState, EngineError> {
        let (q, iterations, res) = self.solve_positions(time, targets)?;
        // Rates at the solution (weighted pseudo-inverse, first order in the redundancy).
        let (_, h) = self.springs.gradient_hessian(&q);
        let j = self.closure_jacobian();
        let mut w = DVector::zeros(N_CONSTRAINTS);
        for f in 0..3 {
            let t = &targets[f];
            for k in 0..3 {
                w[6 * f + k] = t.omega[k];
                w[6 * f + 3 + k] = t.velocity[k];
            }
        }
        let qdot = Self::weighted_solve(&j, &h, &w, 0.0);
        self.qdot = qdot.clone();
        let qddot = self.accelerations_with(&j, &h, targets);
        let (mid, mid_v) = self.shoulder_midpoint(&qdot);
        Ok(PostureState {
            q,
            qdot,
            qddot,
            shoulder_midpoint: mid,
            shoulder_midpoint_velocity: mid_v,
            iterations,
            residual: res,
        })
    }

    /// The posture at three instants `t - h, t, t + h` of the targets' motion, with the rates as
    /// central differences of the KKT point: `qdot = (q+ - q-) / 2h`, `qddot = (q+ - 2 q + q-) / h^2`
    /// (truncation O(h^2); the targets at `t -/+ h` are their second-order Taylor poses, so the
    /// differences see the true velocities and accelerations). This is the exact derivative of the
    /// redundancy-resolved posture, constraint curvature included, unlike the weighted
    /// pseudo-inverse of [`Self::solve`].
    pub fn solve_with_difference_rates(
        &mut self,
        time: f64,
        targets: &[FrameTarget; 3],
        h: f64,
    ) -> Result<PostureState, EngineError> {
        let (q, iterations, res) = self.solve_positions(time, targets)?;
        let shifted = |tau: f64| targets.map(|t| t.advanced(tau));
        let (qp, ip, _) = self.solve_positions(time + h, &shifted(h))?;
        let (qm, im, _) = self.solve_positions(time - h, &shifted(-h))?;
        let qdot = (&qp - &qm) / (2.0 * h);
        let qddot = (&qp - &q * 2.0 + &qm) / (h * h);
        // Back to the posture at t (warm start and shoulder midpoint).
        self.q = q.clone();
        self.set(&q);
        self.qdot = qdot.clone();
        let (mid, mid_v) = self.shoulder_midpoint(&qdot);
        Ok(PostureState {
            q,
            qdot,
            qddot,
            shoulder_midpoint: mid,
            shoulder_midpoint_velocity: mid_v,
            iterations: iterations + ip + im,
            residual: res,
        })
    }

    /// The posture alone: returns `(q, iterations, residual)`.
    pub fn solve_positions(
        &mut self,
        time: f64,
        targets: &[FrameTarget; 3],
    ) -> Result<(DVector<f64>, usize, f64), EngineError> {
        let mut q = self.q.clone();
        let mut iterations = 0;
        let mut res;
        loop {
            self.set(&q);
            let c = self.residual(targets);
            res = c.norm();
            let (g, h) = self.springs.gradient_hessian(&q);
            let j = self.closure_jacobian();
            // dq = -H^-1 g - H^-1 J^T lambda, lambda = S^-1 (c - J H^-1 g).
            let hinv_g = g.component_div(&h);
            let rhs = &c - &j * &hinv_g;
            let corr = Self::weighted_solve(&j, &h, &rhs, self.settings.damping);
            let dq = -(hinv_g + corr);
            let step = dq.norm();
            if res < self.settings.tol_residual && step < self.settings.tol_step {
                break;
            }
            if iterations >= self.settings.max_iterations {
                // The stop springs make the energy piecewise quadratic: near a stop the
                // iteration can cycle between the two pieces at a residual far below anything
                // that matters; accept it below `tol_accept`.
                // Beyond that the targets are out of reach (a straight arm): keep the damped
                // least-squares posture and report its residual as loop drift, unless it is
                // grossly wrong.
                if res.is_finite() && res < self.settings.tol_fail {
                    break;
                }
                return Err(EngineError::Ik {
                    time,
                    residual: res,
                    iterations,
                });
            }
            // A dof sitting on a stop can make the full step cycle between the two quadratic
            // pieces of the energy; after a few full steps, relax the step to break the cycle.
            let relax = if iterations < 8 { 1.0 } else { 0.5 };
            q += dq * relax;
            iterations += 1;
        }
        self.q = q.clone();
        Ok((q, iterations, res))
    }

    /// Restarts the warm start from the bias posture (after a failed solve).
    pub fn reset_warm_start(&mut self) {
        self.q = self.springs.bias.clone();
        self.qdot.fill(0.0);
    }

    /// Joint accelerations at the last solved posture and rates for the targets' accelerations:
    /// `J qddot = a - Jdot qdot`, weighted minimum norm.
    pub fn accelerations(&mut self, targets: &[FrameTarget; 3]) -> DVector<f64> {
        let q = self.q.clone();
        self.set(&q);
        let (_, h) = self.springs.gradient_hessian(&q);
        let j = self.closure_jacobian();
        self.accelerations_with(&j, &h, targets)
    }

    fn accelerations_with(
        &mut self,
        j: &DMatrix<f64>,
        h: &DVector<f64>,
        targets: &[FrameTarget; 3],
    ) -> DVector<f64> {
        let q = self.q.clone();
        let qdot = self.qdot.clone();
        let mut a = DVector::zeros(N_CONSTRAINTS);
        for f in 0..3 {
            for k in 0..3 {
                a[6 * f + k] = targets[f].alpha[k];
                a[6 * f + 3 + k] = targets[f].acceleration[k];
            }
        }
        // Jdot qdot by a central difference of J along qdot.
        let eps = 1e-6;
        self.set(&(&q + &qdot * eps));
        let jp = self.closure_jacobian();
        self.set(&(&q - &qdot * eps));
        let jm = self.closure_jacobian();
        self.set(&q);
        let jdot_qdot = (jp - jm) * &qdot / (2.0 * eps);
        Self::weighted_solve(j, h, &(a - jdot_qdot), 0.0)
    }

    /// Shoulder midpoint and its velocity at the current posture.
    fn shoulder_midpoint(&self, qdot: &DVector<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let x = self.body_pose(self.torso);
        let p: Vec<Vector3<f64>> = self
            .shoulders_in_torso
            .iter()
            .map(|s| (x * nalgebra::Point3::from(*s)).coords)
            .collect();
        let mid = (p[0] + p[1]) / 2.0;
        let jm = self.point_jacobian(self.torso, &mid);
        let v = jm.rows(3, 3) * qdot;
        (mid, Vector3::new(v[0], v[1], v[2]))
    }
}
