//! The astronaut's posture that follows the bar (kinematic coupling): right boot clamped, palms
//! welded to the wheel rim, redundancy resolved by the joint springs ([`crate::ik`]).
//!
//! # Constraint rows (m = 18)
//! Three frames, each `[rotation error (3); position error (3)]` in world axes, matching the rows of
//! `multibody`'s world-aligned frame Jacobian: the right boot against its initial placement, the left
//! and the right palm against their bar-fixed placements. The rotation error is
//! `log(R_current R_target^T)` (a world-frame rotation vector, whose rate is the angular-velocity
//! difference at the solution).
//!
//! # Placement of the bar
//! In the initial posture (Table 1 angles, leg pitch signs as the scenario gives them) the wheel centre
//! is the palms' midpoint and the bar is parallel to the world (docs/model.md, "Initial state").
//! The palm targets are the rim
//! points `wheel centre -/+ r_w` along bar z with the palm orientations of the initial posture; the first
//! solve (t = 0) moves the posture onto them.

use ::astronaut::Astronaut;
use multibody::jacobian::{frame_jacobian, Jacobian};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{Transform, Workspace};
use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use scenario::{Scenario, Side};

use crate::ik::{IkError, IkReport, IkSettings, JointSprings};
use crate::rigid_body::BodyState;

/// `(t, qdot, qddot, lambda_dot)` of the last solve, for the predictor.
type PathRates = (f64, DVector<f64>, DVector<f64>, DVector<f64>);

/// A dof on a constraint frame's chain: index, axis `z` and `z x (p - o)` (world).
type ChainDof = (usize, Vector3<f64>, Vector3<f64>);

/// Number of closure rows.
pub const N_CONSTRAINTS: usize = 18;

/// The bar's motion at one instant, as the palms see it (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarMotion {
    pub state: BodyState,
    /// CoM acceleration, m/s^2, and angular acceleration, rad/s^2 (world).
    pub acceleration: Vector3<f64>,
    pub angular_acceleration: Vector3<f64>,
}

/// Posture, rates and diagnostics at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Posture {
    /// The 31 anatomical angles (rad), their rates and accelerations.
    pub q: DVector<f64>,
    pub qdot: DVector<f64>,
    pub qddot: DVector<f64>,
    /// Constraint multipliers (the closure loads of the spring energy, rows as the constraints).
    pub lambda: DVector<f64>,
    /// Shoulder midpoint (world, m) and its velocity (m/s).
    pub shoulder_midpoint: Vector3<f64>,
    pub shoulder_midpoint_velocity: Vector3<f64>,
    pub report: IkReport,
}

/// Solves the posture instant after instant (warm-started).
pub struct PostureSolver {
    pub astronaut: Astronaut,
    ws: Workspace,
    jac_frame: Jacobian,
    /// `v = angle_to_v * angle_rates` (constant for Euler chains), `None` when it is the identity.
    angle_to_v: Option<DMatrix<f64>>,
    pub springs: JointSprings,
    pub settings: IkSettings,
    frames: [usize; 3],
    boot_target: Transform,
    bar_from_palm: [Transform; 2],
    /// Bar CoM at t = 0 (world, m), with the bar parallel to the world.
    pub bar_position0: Vector3<f64>,
    /// Wheel centre at t = 0 (world, m) = the palms' midpoint in the initial posture.
    pub wheel_centre0: Vector3<f64>,
    /// Last solution, the next solve's starting point, with its rates and time (second-order
    /// predictor).
    q_last: DVector<f64>,
    lambda_last: DVector<f64>,
    rates_last: Option<PathRates>,
    /// The body carrying each dof (Euler-chain revolutes: one dof per body).
    dof_body: Vec<usize>,
    /// `dof_ancestor[a * nv + b]`: the body of dof `a` is an ancestor of (or is) the body of `b`.
    dof_ancestor: Vec<bool>,
    /// Preallocated row-major KKT factorisations (the fast path).
    dense: dense::DenseKkt,
    /// Scratch of [`Self::constraint_curvature`]: `(dof, z, z x (p - o))` of one frame's chain.
    chain: std::cell::RefCell<Vec<ChainDof>>,
}

/// `log(R_current R_target^T)` as a rotation vector, robust near the identity: the axis from the skew
/// part (`sin(theta) axis`), the angle from `atan2(|skew|, (tr - 1) / 2)`, so roundoff that puts the
/// trace above 3 cannot produce NaN (as `acos` would).
fn rotation_error(current: &Matrix3<f64>, target: &Matrix3<f64>) -> Vector3<f64> {
    let r = current * target.transpose();
    let v = 0.5
        * Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    let theta = s.atan2(c);
    if s < 1e-12 {
        v
    } else {
        v * (theta / s)
    }
}

impl PostureSolver {
    /// Builds the astronaut, places the bar on the initial palms and records the targets.
    pub fn new(
        scenario: &Scenario,
        settings: IkSettings,
    ) -> Result<Self, ::astronaut::AstronautError> {
        let astronaut = crate::astronaut::build_astronaut(scenario)?;
        let model = &astronaut.model;
        let mut ws = Workspace::new(model);
        let n = astronaut.n_angles();
        let q0 = astronaut.initial_angles();
        let qm = astronaut.q_from_angles(&q0);
        forward_kinematics(model, &mut ws, &qm);
        let f = astronaut.frames;
        let frames = [f.right_boot, f.left_palm, f.right_palm];
        let boot_target = frame_placement(model, &ws, f.right_boot);
        let palm_l = frame_placement(model, &ws, f.left_palm);
        let palm_r = frame_placement(model, &ws, f.right_palm);
        let wheel_centre0 = 0.5 * (palm_l.translation + palm_r.translation);
        let bar = &scenario.bar;
        let bar_position0 = wheel_centre0 - bar.wheel_centre_body;
        let bar_from_palm = [
            Transform::new(palm_l.rotation, bar.palm_body(Side::Left)),
            Transform::new(palm_r.rotation, bar.palm_body(Side::Right)),
        ];
        let mut angle_to_v = DMatrix::zeros(model.nv, n);
        for k in 0..n {
            let mut e = DVector::zeros(n);
            e[k] = 1.0;
            angle_to_v.set_column(k, &astronaut.v_from_angle_rates(&q0, &e));
        }
        let a = &scenario.astronaut;
        let mut stiffness = DVector::zeros(n);
        let mut lower = DVector::zeros(n);
        let mut upper = DVector::zeros(n);
        for (ji, j) in a.joints.iter().enumerate() {
            let o = a.dof_offset(ji);
            for d in 0..j.kind.n_dof() {
                // The posture rule's weight picks which joints take the motion (Joint::posture_weight).
                stiffness[o + d] = j.stiffness * j.posture_weight;
                lower[o + d] = j.limits[d].0;
                upper[o + d] = j.limits[d].1;
            }
        }
        let springs = JointSprings {
            q_bias: DVector::from_vec(a.bias_coordinates()),
            stiffness,
            lower,
            upper,
            stop_stiffness: a.k_stop,
        };
        let jac_frame = Jacobian::zeros(model.nv);
        let mut dof_body = vec![0; model.nv];
        for (b, body) in model.bodies.iter().enumerate().skip(1) {
            for k in 0..body.joint.nv() {
                dof_body[body.idx_v + k] = b;
            }
        }
        let mut dof_ancestor = vec![false; model.nv * model.nv];
        for a in 0..model.nv {
            for b in 0..model.nv {
                dof_ancestor[a * model.nv + b] = model.is_ancestor(dof_body[a], dof_body[b]);
            }
        }
        let dense = dense::DenseKkt::new(n);
        let angle_to_v = if angle_to_v == DMatrix::identity(model.nv, n) {
            None
        } else {
            Some(angle_to_v)
        };
        Ok(PostureSolver {
            ws,
            jac_frame,
            angle_to_v,
            springs,
            settings,
            frames,
            boot_target,
            bar_from_palm,
            bar_position0,
            wheel_centre0,
            q_last: q0,
            lambda_last: DVector::zeros(N_CONSTRAINTS),
            rates_last: None,
            dof_body,
            dof_ancestor,
            dense,
            chain: std::cell::RefCell::new(Vec::with_capacity(model.nv)),
            astronaut,
        })
    }

    fn targets(&self, bar: &BodyState) -> [Transform; 3] {
        let world_from_bar = Transform::from_quaternion(&bar.orientation, bar.position);
        [
            self.boot_target,
            world_from_bar.compose(&self.bar_from_palm[0]),
            world_from_bar.compose(&self.bar_from_palm[1]),
        ]
    }

    /// Residual and Jacobian (18 x 31 in angle coordinates) at angles `q` for the given targets.
    #[allow(clippy::too_many_arguments)] // the split borrows of `self` that the IK closure needs
    fn residual_jacobian(
        astronaut: &Astronaut,
        ws: &mut Workspace,
        jac_frame: &mut Jacobian,
        angle_to_v: &Option<DMatrix<f64>>,
        frames: &[usize; 3],
        targets: &[Transform; 3],
        q: &DVector<f64>,
        c: &mut DVector<f64>,
        jac: &mut DMatrix<f64>,
    ) {
        let model = &astronaut.model;
        let qm = astronaut.q_from_angles(q);
        forward_kinematics(model, ws, &qm);
        for (k, (&f, tgt)) in frames.iter().zip(targets).enumerate() {
            let x = frame_placement(model, ws, f);
            let rot = rotation_error(&x.rotation, &tgt.rotation);
            let pos = x.translation - tgt.translation;
            c.fixed_rows_mut::<3>(6 * k).copy_from(&rot);
            c.fixed_rows_mut::<3>(6 * k + 3).copy_from(&pos);
            frame_jacobian(model, ws, f, jac_frame);
            match angle_to_v {
                None => jac
                    .view_mut((6 * k, 0), (6, q.len()))
                    .copy_from(&*jac_frame),
                Some(m) => jac
                    .view_mut((6 * k, 0), (6, q.len()))
                    .copy_from(&(&*jac_frame * m)),
            }
        }
    }

    /// `Jdot qdot` of the 18 constraint rows: each frame's angular and classical linear
    /// acceleration at zero joint acceleration, from one RNEA forward pass (`a = 0`, no gravity term
    /// matters since only accelerations of the tree are read, not torques).
    fn bias_acceleration(&mut self, q: &DVector<f64>, qdot: &DVector<f64>) -> DVector<f64> {
        let model = &self.astronaut.model;
        let qm = self.astronaut.q_from_angles(q);
        let v = match &self.angle_to_v {
            None => qdot.clone(),
            Some(m) => m * qdot,
        };
        let a = DVector::zeros(model.nv);
        multibody::rnea::rnea(model, &mut self.ws, &qm, &v, &a, None);
        let mut out = DVector::zeros(N_CONSTRAINTS);
        for (k, &f) in self.frames.iter().enumerate() {
            let fr = &model.frames[f];
            let body = fr.body;
            let r = fr.body_from_frame.translation;
            let vel = &self.ws.velocity[body];
            let acc = &self.ws.acceleration[body];
            let w = vel.angular;
            let v_point = vel.linear + w.cross(&r);
            let a_point = acc.linear + acc.angular.cross(&r) + w.cross(&v_point);
            let rot = self.ws.world_from_body[body].rotation;
            out.fixed_rows_mut::<3>(6 * k)
                .copy_from(&(rot * acc.angular));
            out.fixed_rows_mut::<3>(6 * k + 3)
                .copy_from(&(rot * a_point));
        }
        out
    }

    /// `sum_r lambda_r d2c_r/dq2` (31 x 31) at the placements of the last kinematics call: the
    /// constraint-curvature part of the Lagrangian Hessian, in closed form for revolute chains.
    ///
    /// For dofs `a`, `b` on a frame's chain with `a` an ancestor of (or equal to) `b`, axes `z` and
    /// joint origins `o` (world) and frame origin `p`:
    /// position rows `d2p/dq_a dq_b = z_a x (z_b x (p - o_b))`; rotation rows (`c = log(R R_t^T)`,
    /// at `c = 0`) `d2c/dq_a dq_b = (z_a x z_b) / 2` (the `-[dc]x / 2` term of the inverse left
    /// Jacobian of SO(3) plus `dz_b/dq_a = z_a x z_b`). The module tests check both against second
    /// differences of `lambda . c(q)`.
    ///
    /// With `path = true` the rotation rows give instead `d(J^T lambda)/dq`, the derivative of the
    /// Lagrangian gradient along the solution path, where `c_rot = 0` throughout and so
    /// `dc/dq = J` exactly: `dz_b/dq_a = z_a x z_b` for `a` an ancestor of `b`, zero otherwise (not
    /// symmetric). That is the matrix whose KKT system gives the posture's exact rates; the symmetric
    /// Hessian is the one Newton's iteration needs.
    fn constraint_curvature(
        &self,
        jac: &DMatrix<f64>,
        lambda: &DVector<f64>,
        path: bool,
        out: &mut DMatrix<f64>,
    ) {
        let model = &self.astronaut.model;
        out.as_mut_slice().fill(0.0);
        for (k, &f) in self.frames.iter().enumerate() {
            let p = frame_placement(model, &self.ws, f).translation;
            let lam_rot = lambda.fixed_rows::<3>(6 * k).into_owned();
            let lam_pos = lambda.fixed_rows::<3>(6 * k + 3).into_owned();
            // The chain's dofs with their axes `z` and `z x (p - o)` (the same products as per pair).
            let chain = &mut *self.chain.borrow_mut();
            chain.clear();
            for j in 0..jac.ncols() {
                let z: Vector3<f64> = jac.fixed_view::<3, 1>(6 * k, j).into_owned();
                if z.norm_squared() > 0.25 {
                    let o = self.ws.world_from_body[self.dof_body[j]].translation;
                    chain.push((j, z, z.cross(&(p - o))));
                }
            }
            for (ia, &(a, za, wa)) in chain.iter().enumerate() {
                for &(b, zb, wb) in &chain[ia..] {
                    let ((anc, z_anc), (desc, z_desc, w_desc)) =
                        if self.dof_ancestor[a * model.nv + b] {
                            ((a, za), (b, zb, wb))
                        } else {
                            ((b, zb), (a, za, wa))
                        };
                    let d2p = z_anc.cross(&w_desc);
                    let v = lam_pos.dot(&d2p);
                    out[(a, b)] += v;
                    if a != b {
                        out[(b, a)] += v;
                    }
                    let r = lam_rot.dot(&z_anc.cross(&z_desc));
                    if path {
                        out[(desc, anc)] += r;
                    } else {
                        out[(a, b)] += 0.5 * r;
                        if a != b {
                            out[(b, a)] += 0.5 * r;
                        }
                    }
                }
            }
        }
    }

    /// Factors `[W J^T; J 0]` once for several right-hand sides.
    fn kkt(t: f64, w: &DMatrix<f64>, jac: &DMatrix<f64>) -> Result<Kkt, IkError> {
        Kkt::new(t, w, jac)
    }

    /// Residual, Jacobian, spring gradient and the Lagrangian Hessian `W = H + sum lambda d2c` at `q`.
    fn linearise(
        &mut self,
        targets: &[Transform; 3],
        q: &DVector<f64>,
        lambda: &DVector<f64>,
        path: bool,
    ) -> (DVector<f64>, DMatrix<f64>, DVector<f64>, DMatrix<f64>) {
        let n = q.len();
        let mut c = DVector::zeros(N_CONSTRAINTS);
        let mut jac = DMatrix::zeros(N_CONSTRAINTS, n);
        Self::residual_jacobian(
            &self.astronaut,
            &mut self.ws,
            &mut self.jac_frame,
            &self.angle_to_v,
            &self.frames,
            targets,
            q,
            &mut c,
            &mut jac,
        );
        let mut g = DVector::zeros(n);
        let mut h = DVector::zeros(n);
        self.springs.gradient_hessian(q, &mut g, &mut h);
        let mut w = DMatrix::zeros(n, n);
        self.constraint_curvature(&jac, lambda, path, &mut w);
        for j in 0..n {
            w[(j, j)] += h[j];
        }
        (c, jac, g, w)
    }

    /// `G(q, lambda) = dE/dq + J(q)^T lambda`, the Lagrangian gradient (zero on the solution path).
    fn lagrangian_gradient(&mut self, q: &DVector<f64>, lambda: &DVector<f64>) -> DVector<f64> {
        let n = q.len();
        let mut c = DVector::zeros(N_CONSTRAINTS);
        let mut jac = DMatrix::zeros(N_CONSTRAINTS, n);
        let targets = [self.boot_target; 3];
        Self::residual_jacobian(
            &self.astronaut,
            &mut self.ws,
            &mut self.jac_frame,
            &self.angle_to_v,
            &self.frames,
            &targets,
            q,
            &mut c,
            &mut jac,
        );
        let mut g = DVector::zeros(n);
        let mut h = DVector::zeros(n);
        self.springs.gradient_hessian(q, &mut g, &mut h);
        g + jac.transpose() * lambda
    }

    /// The posture, rates and accelerations for the bar motion at time `t`.
    ///
    /// The posture is the KKT point of the spring energy on the closure constraints, found by Newton
    /// iterations on the KKT system with the exact Lagrangian Hessian `W` (quadratic convergence,
    /// warm-started by a second-order predictor). The rates are the exact time derivatives of that
    /// KKT point (implicit function theorem): `[W J^T; J 0] [qdot; lambda_dot] = [0; w]` and
    /// `[W J^T; J 0] [qddot; lambda_ddot] = [-D2G; a - Jdot qdot]`, where `D2G` is the second
    /// directional derivative of the Lagrangian gradient along `(qdot, lambda_dot)` (a central second
    /// difference of analytic gradients) and `Jdot qdot` the frames' bias accelerations (RNEA).
    pub fn solve(&mut self, t: f64, bar: &BarMotion) -> Result<Posture, IkError> {
        let targets = self.targets(&bar.state);
        let n = self.astronaut.n_angles();
        let mut q = self.q_last.clone();
        let mut lambda = self.lambda_last.clone();
        if let Some((t_last, qd, qdd, ld)) = &self.rates_last {
            let dt = t - t_last;
            q += qd * dt + qdd * (0.5 * dt * dt);
            lambda += ld * dt;
        }
        let mut iterations = 0;
        let mut residual;
        loop {
            let (c, jac, g, w) = self.linearise(&targets, &q, &lambda, false);
            residual = c.norm();
            let (dq, lam) = if self.dense.factor_symmetric(&w, &jac) {
                self.dense_solve(&(-&g), &(-&c))
            } else {
                Self::kkt(t, &w, &jac)?.solve(&(-&g), &(-&c))
            };
            iterations += 1;
            let step = dq.norm();
            q += &dq;
            lambda = lam;
            // Newton converges quadratically: a step below sqrt(tol) leaves an error below tol.
            if step < self.settings.tol_step.sqrt() && residual < self.settings.tol_residual.sqrt()
            {
                break;
            }
            if iterations >= self.settings.max_iterations {
                return Err(IkError::NotConverged {
                    t,
                    residual,
                    iterations,
                });
            }
        }
        // Linearise at the converged point (also its residual) for the rates.
        let (c, jac, g_sol, w) = self.linearise(&targets, &q, &lambda, true);
        // Shoulder midpoint at the solution (the placements of that linearisation).
        let shoulder_midpoint = self.astronaut.shoulder_midpoint(&self.ws);
        // The Lagrangian gradient at the solution (the centre of the second difference below).
        let g0 = &g_sol + jac.transpose() * &lambda;
        residual = c.norm();
        if residual > self.settings.tol_residual {
            return Err(IkError::NotConverged {
                t,
                residual,
                iterations,
            });
        }
        let report = IkReport {
            iterations,
            residual,
        };
        // The dense Schur path, or the fallback `Kkt` (which ends in a whole-matrix LU) where it fails.
        let kkt = if self.dense.factor_general(&w, &jac) {
            None
        } else {
            Some(Kkt::new_general(t, &w, &jac)?)
        };
        let kkt_solve = |this: &mut Self, r1: &DVector<f64>, r2: &DVector<f64>| match &kkt {
            None => this.dense_solve(r1, r2),
            Some(k) => k.solve(r1, r2),
        };
        let s = &bar.state;
        let mut tw = DVector::zeros(N_CONSTRAINTS);
        let mut ta = DVector::zeros(N_CONSTRAINTS);
        for (k, target) in targets.iter().enumerate().skip(1) {
            let p = target.translation;
            let r = p - s.position;
            let v = s.velocity + s.omega.cross(&r);
            let acc = bar.acceleration
                + bar.angular_acceleration.cross(&r)
                + s.omega.cross(&s.omega.cross(&r));
            tw.fixed_rows_mut::<3>(6 * k).copy_from(&s.omega);
            tw.fixed_rows_mut::<3>(6 * k + 3).copy_from(&v);
            ta.fixed_rows_mut::<3>(6 * k)
                .copy_from(&bar.angular_acceleration);
            ta.fixed_rows_mut::<3>(6 * k + 3).copy_from(&acc);
        }
        let (qdot, lambda_dot) = kkt_solve(self, &DVector::zeros(n), &tw);
        let jdot_qdot = self.bias_acceleration(&q, &qdot);
        // The placements are at `q` again (the RNEA pass above): the shoulders' velocity.
        let shoulder_midpoint_velocity = self.shoulder_midpoint_velocity(&qdot);
        // Second directional derivative of G along (qdot, lambda_dot), by a central second difference.
        let h = D2G_STEP / qdot.norm().max(lambda_dot.norm() * 1e-2).max(1e-12);
        let gp = self.lagrangian_gradient(&(&q + &qdot * h), &(&lambda + &lambda_dot * h));
        let gm = self.lagrangian_gradient(&(&q - &qdot * h), &(&lambda - &lambda_dot * h));
        let d2g = (gp - g0 * 2.0 + gm) / (h * h);
        let (qddot, _lambda_ddot) = kkt_solve(self, &(-d2g), &(ta - jdot_qdot));
        self.q_last = q.clone();
        self.lambda_last = lambda.clone();
        self.rates_last = Some((t, qdot.clone(), qddot.clone(), lambda_dot));
        Ok(Posture {
            q,
            qdot,
            qddot,
            lambda,
            shoulder_midpoint,
            shoulder_midpoint_velocity,
            report,
        })
    }

    /// Velocity of the shoulder midpoint (world, m/s) for the angle rates `qdot` (rad/s), at the
    /// placements of the last kinematics call: half the sum of the two shoulder frames' linear
    /// Jacobian rows times the generalised velocity.
    fn shoulder_midpoint_velocity(&mut self, qdot: &DVector<f64>) -> Vector3<f64> {
        let v = match &self.angle_to_v {
            None => qdot.clone(),
            Some(m) => m * qdot,
        };
        let frames = self.astronaut.frames;
        let mut out = Vector3::zeros();
        for f in [frames.left_shoulder, frames.right_shoulder] {
            frame_jacobian(&self.astronaut.model, &self.ws, f, &mut self.jac_frame);
            let jv = &self.jac_frame * &v;
            out += Vector3::new(jv[3], jv[4], jv[5]) * 0.5;
        }
        out
    }

    /// Solves with the last dense factorisation.
    fn dense_solve(
        &mut self,
        r1: &DVector<f64>,
        r2: &DVector<f64>,
    ) -> (DVector<f64>, DVector<f64>) {
        let mut x = DVector::zeros(r1.len());
        let mut y = DVector::zeros(r2.len());
        self.dense.solve(
            r1.as_slice(),
            r2.as_slice(),
            x.as_mut_slice(),
            y.as_mut_slice(),
        );
        (x, y)
    }

    /// Moves the warm start (e.g. back to the initial angles before a new run).
    pub fn reset(&mut self, q: DVector<f64>, lambda: DVector<f64>) {
        self.q_last = q;
        self.lambda_last = lambda;
        self.rates_last = None;
    }

    /// The bar's initial orientation (parallel to the world).
    pub fn bar_orientation0(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::identity()
    }
}

/// Step of the second difference along the solution path, in rad of joint motion: large against
/// roundoff (the difference divides by its square: 1e-16 / 1e-8 = 1e-8 relative), small against the
/// posture's curvature scale (truncation O(h^2) ~ 1e-8 relative).
const D2G_STEP: f64 = 1e-4;

/// The KKT matrix `[W J^T; J 0]` factored through its Schur complement (`W` SPD: Cholesky of `W`
/// and of `S = J W^-1 J^T`; LU of both for the non-symmetric path matrix), or by LU of the whole.
enum Kkt {
    Schur {
        chol_w: nalgebra::Cholesky<f64, nalgebra::Dyn>,
        winv_jt: DMatrix<f64>,
        jac: DMatrix<f64>,
        chol_s: nalgebra::Cholesky<f64, nalgebra::Dyn>,
        rho: f64,
    },
    SchurLu {
        lu_w: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
        winv_jt: DMatrix<f64>,
        jac: DMatrix<f64>,
        lu_s: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    },
    Lu {
        lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
        n: usize,
        m: usize,
    },
}

impl Kkt {
    /// `W` itself is tried first; where it is indefinite (the constraint curvature can outweigh the
    /// springs in some directions while the reduced Hessian stays positive) the equivalent
    /// augmented system `(W + rho J^T J) x + J^T y = r1 + rho J^T r2` is used, which has the same
    /// solution and is positive definite for large enough `rho`; LU is the last resort.
    fn new(t: f64, w: &DMatrix<f64>, jac: &DMatrix<f64>) -> Result<Self, IkError> {
        let (n, m) = (w.nrows(), jac.nrows());
        let scale = (0..n).map(|i| w[(i, i)].abs()).fold(0.0, f64::max);
        let jtj = jac.transpose() * jac;
        for rho in [0.0, 10.0 * scale, 1000.0 * scale] {
            let wr = if rho == 0.0 {
                w.clone()
            } else {
                w + &jtj * rho
            };
            if let Some(chol_w) = wr.cholesky() {
                let winv_jt = chol_w.solve(&jac.transpose());
                if let Some(chol_s) = (jac * &winv_jt).cholesky() {
                    return Ok(Kkt::Schur {
                        chol_w,
                        winv_jt,
                        jac: jac.clone(),
                        chol_s,
                        rho,
                    });
                }
            }
        }
        let mut k = DMatrix::zeros(n + m, n + m);
        k.view_mut((0, 0), (n, n)).copy_from(w);
        k.view_mut((0, n), (n, m)).copy_from(&jac.transpose());
        k.view_mut((n, 0), (m, n)).copy_from(jac);
        let lu = k.lu();
        if !lu.is_invertible() {
            return Err(IkError::Singular { t });
        }
        Ok(Kkt::Lu { lu, n, m })
    }

    /// For a non-symmetric `W`: LU of `W` and of `S = J W^-1 J^T` (Schur complement), or LU of
    /// the whole KKT matrix if `W` itself is singular.
    fn new_general(t: f64, w: &DMatrix<f64>, jac: &DMatrix<f64>) -> Result<Self, IkError> {
        let (n, m) = (w.nrows(), jac.nrows());
        let lu_w = w.clone().lu();
        if lu_w.is_invertible() {
            if let Some(winv_jt) = lu_w.solve(&jac.transpose()) {
                let lu_s = (jac * &winv_jt).lu();
                if lu_s.is_invertible() {
                    return Ok(Kkt::SchurLu {
                        lu_w,
                        winv_jt,
                        jac: jac.clone(),
                        lu_s,
                    });
                }
            }
        }
        let mut k = DMatrix::zeros(n + m, n + m);
        k.view_mut((0, 0), (n, n)).copy_from(w);
        k.view_mut((0, n), (n, m)).copy_from(&jac.transpose());
        k.view_mut((n, 0), (m, n)).copy_from(jac);
        let lu = k.lu();
        if !lu.is_invertible() {
            return Err(IkError::Singular { t });
        }
        Ok(Kkt::Lu { lu, n, m })
    }

    /// `[x; y]` with `W x + J^T y = r1`, `J x = r2`.
    fn solve(&self, r1: &DVector<f64>, r2: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        match self {
            Kkt::Schur {
                chol_w,
                winv_jt,
                jac,
                chol_s,
                rho,
            } => {
                let r1 = if *rho == 0.0 {
                    r1.clone()
                } else {
                    r1 + jac.transpose() * r2 * *rho
                };
                let winv_r1 = chol_w.solve(&r1);
                let y = chol_s.solve(&(jac * &winv_r1 - r2));
                let x = winv_r1 - winv_jt * &y;
                (x, y)
            }
            Kkt::SchurLu {
                lu_w,
                winv_jt,
                jac,
                lu_s,
            } => {
                // Both factors were checked invertible, so the solves succeed.
                let winv_r1 = lu_w.solve(r1).unwrap_or_else(|| r1.clone() * 0.0);
                let y = lu_s
                    .solve(&(jac * &winv_r1 - r2))
                    .unwrap_or_else(|| r2.clone() * 0.0);
                let x = winv_r1 - winv_jt * &y;
                (x, y)
            }
            Kkt::Lu { lu, n, m } => {
                let mut rhs = DVector::zeros(n + m);
                rhs.rows_mut(0, *n).copy_from(r1);
                rhs.rows_mut(*n, *m).copy_from(r2);
                // Invertibility was checked at factorisation.
                let sol = lu.solve(&rhs).unwrap_or_else(|| DVector::zeros(n + m));
                (sol.rows(0, *n).into_owned(), sol.rows(*n, *m).into_owned())
            }
        }
    }
}

mod dense;
#[cfg(test)]
mod tests;
