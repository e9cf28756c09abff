//! Errors of building the astronaut from its anatomical description.

use multibody::ModelError;
use thiserror::Error;

/// Why the astronaut could not be built or exported.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum AstronautError {
    /// The description is not the tree the builder expects (unknown segment, missing boot, palm or
    /// shoulder, wrong number of initial angles), or the model cannot be exported.
    #[error("scenario astronaut: {0}")]
    Spec(String),
    /// The multibody model rejected a body (duplicate name, bad inertia).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Forward dynamics of an Euler-chain ball at gimbal lock: its roll and pitch axes coincide,
    /// the mass matrix is singular and the accelerations are not determined.
    #[error(
        "joint `{joint}`: yaw {yaw_deg:.2} deg is at gimbal lock (+-90 deg) of the Euler-chain ball: \
         its roll and pitch axes coincide, so the mass matrix is singular and forward dynamics is \
         not determined (the quaternion ball joints have no such posture)"
    )]
    GimbalLock {
        /// The ball joint.
        joint: String,
        /// Its yaw coordinate, deg.
        yaw_deg: f64,
    },
    /// Forward dynamics found a singular joint inertia elsewhere.
    #[error(transparent)]
    Dynamics(#[from] multibody::aba::AbaError),
}
