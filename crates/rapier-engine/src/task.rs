//! The task laws of the `task-physics` crate (eqs. 1-5) evaluated on rapier's bodies.
//!
//! Both engines call the very same function, `task_physics::task_forces_on`: the reference engine
//! with the exact ring, rapier with [`ParryRing`] (the exact circle with the analytic geometry;
//! the faceted ring's radius at each apex and the narrow-phase gate with the parry geometry).

use nalgebra::{Isometry3, Translation3, Vector3};
use scenario::{Ring, Scenario, Side};
use task_physics::{task_forces_on, BodyState, ContactRing, TaskForces};

/// Pose and twist of a rigid body (world frame; `velocity` of the CoM, which is the body origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// `world_from_body`.
    pub pose: Isometry3<f64>,
    /// CoM velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s, world axes.
    pub omega: Vector3<f64>,
}

impl BodyMotion {
    /// Velocity of the material point at `p` (world), m/s.
    pub fn point_velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.omega.cross(&(p - self.pose.translation.vector))
    }

    /// As the task laws read it.
    pub fn state(&self) -> BodyState {
        BodyState {
            position: self.pose.translation.vector,
            orientation: self.pose.rotation,
            velocity: self.velocity,
            omega: self.omega,
        }
    }

    /// From the task laws' state type.
    pub fn from_state(s: &BodyState) -> Self {
        BodyMotion {
            pose: Isometry3::from_parts(Translation3::from(s.position), s.orientation),
            velocity: s.velocity,
            omega: s.omega,
        }
    }
}

/// The ring as the contact law sees it on rapier, per side (left, right).
///
/// With the analytic geometry both radii are `None` (the exact circle) and both gates open. With
/// the parry geometry each radius is the faceted ring's at the apex's azimuth (the radial distance
/// of parry's projection of the apex onto the faceted ring), m, and a side is gated shut while the
/// narrow phase does not report its pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParryRing {
    /// Per side: `None` for the exact circle, or the faceted ring's radius on the apex's radial
    /// line, m.
    pub radius: [Option<f64>; 2],
    /// Per side: whether the narrow phase reports the pair (a gated side exerts nothing).
    pub gate: [bool; 2],
}

fn side_index(side: Side) -> usize {
    usize::from(side == Side::Right)
}

impl ContactRing for ParryRing {
    fn contact_radius(&self, side: Side, ring: &Ring) -> f64 {
        self.radius[side_index(side)].unwrap_or(ring.radius)
    }

    fn can_touch(&self, side: Side) -> bool {
        self.gate[side_index(side)]
    }
}

/// What the task laws need beyond the two bodies.
#[derive(Clone, Copy, Debug)]
pub struct TaskInputs {
    /// Shoulder midpoint, world, m.
    pub shoulder_mid: Vector3<f64>,
    /// Its velocity, m/s.
    pub shoulder_mid_velocity: Vector3<f64>,
    /// The ring each v-guide's contact law is measured against.
    pub ring: ParryRing,
    /// Time, s (the push ramp-up of eq. 4, `task_physics::push_ramp`).
    pub time: f64,
}

/// Eqs. 1-5 at one instant: `task_physics::task_forces_on` with rapier's ring.
pub fn forces(
    scenario: &Scenario,
    bar: &BodyMotion,
    satellite: &BodyMotion,
    inputs: &TaskInputs,
) -> TaskForces {
    task_forces_on(
        scenario,
        &inputs.ring,
        inputs.time,
        &bar.state(),
        &satellite.state(),
        &inputs.shoulder_mid,
        &inputs.shoulder_mid_velocity,
    )
}
