//! Workspace integration tests: one binary, one module per concern.
mod architecture;
mod bad_input;
mod capture;
mod mjcf_scene;
mod rapier;
mod scenario;
mod sts49_reference;
