#![doc = include_str!("../README.md")]

pub mod angles;
pub mod error;
pub mod from_scenario;
pub mod mjcf;
pub mod mjcf_scene;
pub mod tree;

pub use angles::{ryp_angles, ryp_matrix, ryp_rate_matrix, ryp_rate_matrix_dot};
pub use error::AstronautError;
pub use from_scenario::spec_from_scenario;
pub use mjcf::astronaut_mjcf;
pub use mjcf_scene::{scene_mjcf, SceneMjcf, SceneState};
pub use tree::{
    AnatomicalJointKind, Astronaut, AstronautFrames, AstronautJoint, AstronautSpec, BallJoints,
    FreeBodySpec, JointSpec, SegmentSpec, EULER_CHAIN_MIN_COS_YAW,
};

#[cfg(test)]
mod tests;
