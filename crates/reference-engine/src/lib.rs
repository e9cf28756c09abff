#![doc = include_str!("../README.md")]

pub mod astronaut;
pub mod bar_satellite;
pub mod calibration;
pub mod dynamic;
pub mod ik;
pub mod kinematic;
pub mod laws;
pub mod posture;
pub mod rigid_body;
