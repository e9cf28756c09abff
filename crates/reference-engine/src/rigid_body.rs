//! Free rigid bodies in the world frame: Newton-Euler with a unit quaternion, flat 13-number states.
//!
//! # State layout (per body, 13 numbers)
//! `[p (3) | q (4: w, i, j, k) | v (3) | omega (3)]`: `p` is the CoM position in the world, `q` the
//! unit quaternion `world_from_body`, `v` the CoM velocity in the world and `omega` the angular velocity
//! in the **world** frame. All SI.
//!
//! # Equations (Newton-Euler about the CoM, world frame)
//! `p' = v`, `m v' = F`, `q' = (0, omega) (x) q / 2`, and with `I_w = R I_body R^T`:
//! `I_w omega' = tau - omega x (I_w omega)`, where `F` and `tau` (about the CoM) are world-frame.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// Number of state entries of one body.
pub const BODY_STATE_LEN: usize = BodyState::FLAT_LEN;

/// Mass and the body-frame inertia about the CoM.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// kg, > 0.
    pub mass: f64,
    /// kg m^2, body frame, about the CoM; symmetric positive definite.
    pub inertia_body: Matrix3<f64>,
}

/// The state of one free body, unpacked: the task laws' state type, so both read the same numbers.
pub use task_physics::BodyState;

impl MassProperties {
    /// World-frame inertia about the CoM of the body in `state`, `R I_body R^T`.
    pub fn inertia_world(&self, state: &BodyState) -> Matrix3<f64> {
        let r = state.orientation.to_rotation_matrix();
        r.matrix() * self.inertia_body * r.matrix().transpose()
    }

    /// Linear momentum, kg m/s.
    pub fn linear_momentum(&self, state: &BodyState) -> Vector3<f64> {
        self.mass * state.velocity
    }

    /// Angular momentum about the world origin, kg m^2/s.
    pub fn angular_momentum(&self, state: &BodyState) -> Vector3<f64> {
        state.position.cross(&(self.mass * state.velocity))
            + self.inertia_world(state) * state.omega
    }

    /// Kinetic energy, J.
    pub fn kinetic_energy(&self, state: &BodyState) -> f64 {
        0.5 * self.mass * state.velocity.norm_squared()
            + 0.5 * state.omega.dot(&(self.inertia_world(state) * state.omega))
    }
}

/// World-frame force and torque about the CoM accumulated on one body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// N.
    pub force: Vector3<f64>,
    /// N m, about the body's CoM.
    pub torque: Vector3<f64>,
}

impl Wrench {
    /// Adds a force `f` (world, N) applied at world point `x`, with `com` the body's CoM.
    pub fn add_force_at(&mut self, f: &Vector3<f64>, x: &Vector3<f64>, com: &Vector3<f64>) {
        self.force += f;
        self.torque += (x - com).cross(f);
    }
}

/// Writes the Newton-Euler derivative of one body into `dy[0..13]`.
pub fn derivative(state: &BodyState, mp: &MassProperties, wrench: &Wrench, dy: &mut [f64]) {
    let q = state.orientation.quaternion();
    let w = &state.omega;
    // q' = (0, omega) (x) q / 2 for a world-frame omega.
    let omega_q = Quaternion::new(0.0, w.x, w.y, w.z);
    let dq = (omega_q * q) * 0.5;
    let inertia_w = mp.inertia_world(state);
    let gyro = w.cross(&(inertia_w * w));
    // The inertia is symmetric positive definite (validated by the scenario), so the Cholesky
    // factorisation exists; fall back to the general inverse only to keep the function total.
    let domega = match inertia_w.cholesky() {
        Some(ch) => ch.solve(&(wrench.torque - gyro)),
        None => inertia_w.try_inverse().unwrap_or_else(Matrix3::zeros) * (wrench.torque - gyro),
    };
    dy[0..3].copy_from_slice(state.velocity.as_slice());
    dy[3] = dq.w;
    dy[4] = dq.i;
    dy[5] = dq.j;
    dy[6] = dq.k;
    let dv = wrench.force / mp.mass;
    dy[7..10].copy_from_slice(dv.as_slice());
    dy[10..13].copy_from_slice(domega.as_slice());
}

/// Renormalises the quaternion of the body state in `y[0..13]`; returns `true` if it changed.
pub fn normalize_quaternion(y: &mut [f64]) -> bool {
    let n = (y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]).sqrt();
    if n > 0.0 && n != 1.0 {
        for v in &mut y[3..7] {
            *v /= n;
        }
        true
    } else {
        false
    }
}

/// Roll, yaw, pitch (rad) of a rotation `R = Rx(roll) Ry(yaw) Rz(pitch)` (docs/model.md, "Frames"):
/// the principal triple, yaw in [-pi/2, pi/2] ([`scenario::ryp_principal`]), for the free bodies'
/// attitudes. Joint angles are read back with the joint's range of motion
/// ([`scenario::BallReadback`]).
pub fn roll_yaw_pitch(r: &UnitQuaternion<f64>) -> Vector3<f64> {
    Vector3::from(scenario::ryp_principal(r.to_rotation_matrix().matrix()))
}
