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
}
