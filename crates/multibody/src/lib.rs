#![doc = include_str!("../README.md")]

pub mod aba;
pub mod center_of_mass;
pub mod composite;
pub mod configuration;
pub mod constraint;
pub mod crba;
pub mod error;
pub mod integrator;
pub mod jacobian;
pub mod joint;
pub mod kinematics;
pub mod kinetic_energy;
pub mod model;
pub mod momentum;
pub mod rnea;
pub mod spatial;
pub mod workspace;

pub use error::ModelError;
pub use joint::JointModel;
pub use model::{Body, Frame, Model, ModelBuilder};
pub use spatial::{Jacobian, SpatialForce, SpatialInertia, SpatialMotion, Transform};
pub use workspace::Workspace;
