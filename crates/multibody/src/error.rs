//! Typed errors of model construction and look-up.

use thiserror::Error;

/// Errors building or querying a model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A body or frame name that is not in the model.
    #[error("unknown body `{0}`")]
    UnknownBody(String),
    /// A frame name that is not in the model.
    #[error("unknown frame `{0}`")]
    UnknownFrame(String),
    /// A coordinate name that is not in the model.
    #[error("unknown coordinate `{0}`")]
    UnknownCoordinate(String),
    /// A parent index that does not exist yet.
    #[error("body `{body}`: parent index {parent} does not exist")]
    BadParent {
        /// The body being added.
        body: String,
        /// The offending parent index.
        parent: usize,
    },
    /// Two bodies or frames with the same name.
    #[error("duplicate name `{0}`")]
    DuplicateName(String),
    /// Negative or non-finite mass.
    #[error("body `{0}`: mass must be finite and >= 0")]
    BadInertia(String),
    /// The coordinate order is not a permutation of the bodies.
    #[error("coordinate order must list every body except the world exactly once")]
    BadCoordinateOrder,
}
