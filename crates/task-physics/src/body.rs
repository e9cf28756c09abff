//! The state of a free rigid body (bar, satellite) as the task laws read it.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Pose and twist of a rigid body, all in the world frame.
///
/// `orientation` maps body to world (`world_from_body`); `velocity` is the CoM velocity and
/// `omega` the angular velocity, both expressed in the world frame. Units: m, m/s, rad/s.
///
/// # Flat form
/// Integrators carry a body as [`BodyState::FLAT_LEN`] = 13 numbers
/// `[p (3) | q (4: w, i, j, k) | v (3) | omega (3)]` ([`BodyState::read`], [`BodyState::write`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// CoM position (the body frame's origin), world, m.
    pub position: Vector3<f64>,
    /// Rotation body -> world.
    pub orientation: UnitQuaternion<f64>,
    /// CoM velocity, world, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, world, rad/s.
    pub omega: Vector3<f64>,
}

impl BodyState {
    /// Number of entries of the flat form.
    pub const FLAT_LEN: usize = 13;

    /// Reads a state from the flat form `y[0..13]`, normalising the quaternion (an integrator may
    /// drift off the unit sphere by the local error between projections).
    ///
    /// # Panics
    /// If `y` has fewer than 13 entries (callers size their state vectors).
    pub fn read(y: &[f64]) -> Self {
        let q = Quaternion::new(y[3], y[4], y[5], y[6]);
        BodyState {
            position: Vector3::new(y[0], y[1], y[2]),
            orientation: UnitQuaternion::from_quaternion(q),
            velocity: Vector3::new(y[7], y[8], y[9]),
            omega: Vector3::new(y[10], y[11], y[12]),
        }
    }

    /// Writes the state into the flat form `y[0..13]`.
    ///
    /// # Panics
    /// If `y` has fewer than 13 entries.
    pub fn write(&self, y: &mut [f64]) {
        let q = self.orientation.quaternion();
        y[0..3].copy_from_slice(self.position.as_slice());
        y[3] = q.w;
        y[4] = q.i;
        y[5] = q.j;
        y[6] = q.k;
        y[7..10].copy_from_slice(self.velocity.as_slice());
        y[10..13].copy_from_slice(self.omega.as_slice());
    }

    /// A body at `position`, axes parallel to the world, at rest.
    pub fn at_rest(position: Vector3<f64>) -> Self {
        BodyState {
            position,
            orientation: UnitQuaternion::identity(),
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        }
    }

    /// World position of a body-fixed point given in the body frame, m.
    pub fn point_world(&self, p_body: &Vector3<f64>) -> Vector3<f64> {
        self.position + self.orientation * p_body
    }

    /// World direction of a body-fixed vector.
    pub fn vector_world(&self, v_body: &Vector3<f64>) -> Vector3<f64> {
        self.orientation * v_body
    }

    /// Velocity of the body's material point currently at `p_world`, world, m/s.
    pub fn point_velocity(&self, p_world: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.omega.cross(&(p_world - self.position))
    }

    /// Moment about the CoM of `force` (world, N) applied at `p_world`, N m.
    pub fn torque_about_com(&self, p_world: &Vector3<f64>, force: &Vector3<f64>) -> Vector3<f64> {
        (p_world - self.position).cross(force)
    }
}
