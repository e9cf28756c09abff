//! The laws of the STS-49 capture task, as pure functions of states, shared by every engine.
//!
//! - [`contact`]: the v-guide / ring contact law (eqs. 1-3 with docs/model.md's nearest ring point,
//!   unilateral normal, capture range and friction regularisation).
//! - [`hand`]: the arm extension e and its rate, the normal push (eq. 4) and the counter-rotary
//!   tangential hand forces (eq. 5).
//! - [`joint`]: the passive joint torques (eq. 6 PD, eq. 7 stops).
//! - [`bookkeeping`]: first/last touch and continuous-contact intervals.
//! - [`initial`]: the placement of bar and satellite at t = 0.
//! - [`task`]: all of the above at one instant from the scenario ([`task_forces`]; on an engine's
//!   own ring geometry, [`task_forces_on`] with a [`ContactRing`]), with the wrenches on bar and
//!   satellite.
//! - [`trajectory`]: the recorded run and its CSV form.
//!
//! Both engines call these functions with their own states, so a difference between engines is a
//! difference of integration, never of the task's physics.
//!
//! # Conventions
//! - SI throughout (m, kg, s, N, rad); frames of docs/model.md: world origin at the left ankle, X toward
//!   the satellite, Y up, Z to the astronaut's right.
//! - Body states ([`BodyState`]) are world-frame: CoM position, body-to-world quaternion, CoM
//!   velocity and angular velocity in world coordinates.
//! - The ring normal `n` points toward the astronaut; forces are reported as acting on the bar,
//!   with the equal and opposite force on the satellite at the same world point.
//!
//! # What this crate does not do
//! - No integration, no kinematics of the astronaut: callers supply states, the shoulder
//!   midpoint and joint coordinates.
//! - No filesystem: CSV goes to an `impl Write` and comes from a `&str`.

pub mod body;
pub mod bookkeeping;
pub mod contact;
pub mod hand;
pub mod initial;
pub mod joint;
pub mod task;
pub mod trajectory;

pub use body::BodyState;
pub use bookkeeping::{ContactLog, IntervalLog};
pub use contact::{contact_force, ContactForce};
pub use hand::{arm_extension, counter_rotary_forces, hand_forces, normal_push, HandForces};
pub use initial::initial_bodies;
pub use joint::{passive_torques, pd_torque, stiffness_weights, stop_torque};
pub use task::{task_forces, task_forces_on, ContactRing, ExactRing, TaskForces, Wrench};
pub use trajectory::{ContactSample, HandSample, Sample, Trajectory, TrajectoryError, WriteError};

#[cfg(test)]
mod tests;
