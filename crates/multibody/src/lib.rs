//! `multibody`: the reference reduced-coordinate multibody solver of eva-sandbox (Featherstone 2008,
//! "Rigid Body Dynamics Algorithms" (RBDA); Pinocchio's Model/Data split).
//!
//! # Conventions
//! - Spatial 6-vectors are structs with named parts ([`SpatialMotion`], [`SpatialForce`]). Wherever a
//!   stacked 6-vector or 6x6 matrix appears (Jacobians, inertia matrices, joint subspaces), the order is
//!   **angular then linear** (Featherstone), unlike Pinocchio (linear:angular).
//! - Transforms are named by what they map: `world_from_body`. [`Transform`] `a_from_b` holds the
//!   rotation `a_from_b` and the origin of `b` in `a`.
//! - Body 0 is the world. Body frames are joint frames (origin at the joint centre).
//! - Body velocities, accelerations and forces inside the algorithms are expressed in body frames.
//!   External forces passed to RNEA/ABA are per body, in that body's frame, about its origin.
//! - Frame Jacobians are world-aligned at the frame origin: `[omega_world; v_origin_world] = J v`.
//! - Quaternions are stored `(x, y, z, w)`. Free-joint velocities are body twists in body axes.
//! - SI units throughout. Gravity is a model field (zero by default: orbital free fall).
//!
//! # What this crate does not do
//! - No loop closures, integrators or contact (the `constraint*` / `integrator*` modules, written by the
//!   constraints engineer, and the `task-physics` crate).
//! - No file or terminal I/O; no dependence on rapier (a referee that shares code with the player proves
//!   nothing).
//! - No collision geometry, joint limits or actuator models (those are task physics).

pub mod aba;
pub mod astronaut;
pub mod center_of_mass;
pub mod configuration;
pub mod constraint;
pub mod crba;
pub mod error;
pub mod integrator;
pub mod jacobian;
pub mod joint;
pub mod kinematics;
pub mod kinetic_energy;
pub mod mjcf;
pub mod model;
pub mod momentum;
pub mod rnea;
pub mod spatial;
pub mod workspace;
pub mod world_inertia;

pub use astronaut::{Astronaut, AstronautSpec, BallJoints};
pub use error::ModelError;
pub use jacobian::Jacobian;
pub use joint::JointModel;
pub use model::{Body, Frame, Model, ModelBuilder};
pub use spatial::{SpatialForce, SpatialInertia, SpatialMotion, Transform};
pub use workspace::Workspace;
