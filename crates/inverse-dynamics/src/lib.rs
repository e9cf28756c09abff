#![doc = include_str!("../README.md")]

pub mod motion;
pub mod solver;

pub use motion::{
    differentiate, motion_from_trajectory, motion_from_trajectory_csv, parse_motion_csv, Motion,
    MotionError,
};
pub use solver::{InverseDynamics, Mode, TorqueHistory, TorqueSample};

use serde_json::Value;
use thiserror::Error;

/// Errors of the inverse-dynamics pass.
#[derive(Debug, Error)]
pub enum IdError {
    /// The motion input is unusable.
    #[error(transparent)]
    Motion(#[from] MotionError),
    /// The model could not be built.
    #[error("astronaut model: {0}")]
    Model(#[from] astronaut::AstronautError),
    /// The loop-closure system is singular (right-boot Jacobian rank-deficient).
    #[error(
        "t = {t} s: the right-boot Jacobian is rank-deficient, the leg loop cannot be resolved"
    )]
    SingularLoop {
        /// Time of the sample.
        t: f64,
    },
    /// An input of the pass (joint angle, rate, acceleration, palm load) or its result is NaN or
    /// infinite.
    #[error("t = {t} s: {quantity} is {value}")]
    NonFinite {
        /// Time of the sample.
        t: f64,
        /// Which quantity, by dof name.
        quantity: String,
        /// Its value.
        value: f64,
    },
}

/// The paper's strength band for most joint dof (N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrengthLimits {
    /// Lower end of the band, N m.
    pub low: f64,
    /// Upper end of the band, N m.
    pub high: f64,
}

impl StrengthLimits {
    /// The band of the paper ("100-200 Nm for most joint dof", Results), read from
    /// `crates/inverse-dynamics/strength_limits.json` which quotes the sentence.
    pub fn paper() -> StrengthLimits {
        let v: Value = serde_json::from_str(include_str!("../strength_limits.json"))
            .expect("strength_limits.json is valid JSON");
        let band = &v["strength_limits"]["value"];
        StrengthLimits {
            low: band[0]
                .as_f64()
                .expect("strength_limits.value[0] is a number"),
            high: band[1]
                .as_f64()
                .expect("strength_limits.value[1] is a number"),
        }
    }
}

/// Peak torque of one dof over a history.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// Dof name (`l_ankle.pitch`).
    pub dof: String,
    /// Signed torque of largest magnitude, N m.
    pub torque: f64,
    /// When it occurs, s.
    pub t: f64,
    /// `|torque| / low end of the strength band`.
    pub fraction_of_low_limit: f64,
}

/// Peak torque per dof, compared with the strength band.
pub fn peaks(history: &TorqueHistory, limits: &StrengthLimits) -> Vec<Peak> {
    history
        .dof_names
        .iter()
        .enumerate()
        .map(|(k, name)| {
            let mut best = (0.0f64, f64::NAN);
            for s in &history.samples {
                if s.tau[k].abs() > best.0.abs() || best.1.is_nan() {
                    best = (s.tau[k], s.t);
                }
            }
            Peak {
                dof: name.clone(),
                torque: best.0,
                t: best.1,
                fraction_of_low_limit: best.0.abs() / limits.low,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;
