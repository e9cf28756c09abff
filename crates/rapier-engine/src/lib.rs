//! rapier-engine: the STS-49 capture on rapier3d-f64 0.36.
//!
//! # Conventions
//! Frames, units and signs are those of MODEL.md (world X toward the satellite, Y up, Z right).
//! rapier's glam types never leave this crate: [`convert`] turns them into nalgebra.
//!
//! # What this crate does not do
//! It does not depend on the reference solver (`multibody`, `reference-engine`).
pub mod astronaut;
pub mod convert;
pub mod error;
pub mod ik;
pub mod shapes;

pub use astronaut::BallJointModel;
pub use error::EngineError;
pub mod options;
pub mod setup;
pub mod sim;
pub mod task;

pub use options::{ContactGeometry, ExtensionSource, RapierOptions};
pub use sim::{run, RapierRun};
