#![doc = include_str!("../README.md")]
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
pub use sim::{run, run_within, RapierRun};
