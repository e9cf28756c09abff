#![doc = include_str!("../README.md")]

pub mod body;
pub mod bookkeeping;
pub mod capture;
pub mod contact;
pub mod hand;
pub mod initial;
pub mod joint;
pub mod task;
pub mod trajectory;

pub use body::BodyState;
pub use bookkeeping::{ContactLog, IntervalLog};
pub use capture::{first_capture_loss, CaptureLoss, CaptureWatch, GuideState, LossCause};
pub use contact::{contact_force, normal_force, ContactForce};
pub use hand::{
    arm_extension, counter_rotary_forces, hand_forces, normal_push, push_ramp, HandForces,
};
pub use initial::initial_bodies;
pub use joint::{passive_torques, pd_torque, stiffness_weights, stop_torque};
pub use task::{task_forces, task_forces_on, ContactRing, ExactRing, TaskForces, Wrench};
pub use trajectory::{ContactSample, HandSample, Sample, Trajectory, TrajectoryError, WriteError};

#[cfg(test)]
mod tests;
