//! Command-line spellings of the scenario's choice types ([`EngineKind`], [`Coupling`],
//! [`IntegratorKind`]): clap value parsers that list each value with its help and parse through
//! the types' `FromStr`, so the binary has no second set of these enums.

use std::str::FromStr;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use scenario::{Coupling, EngineKind, IntegratorKind};

/// A parser accepting exactly `values` (spelling, help), parsed into `T`.
fn choice<T>(values: &'static [(&'static str, &'static str)]) -> impl TypedValueParser<Value = T>
where
    T: FromStr + Clone + Send + Sync + 'static,
    T::Err: std::error::Error + Send + Sync + 'static,
{
    PossibleValuesParser::new(
        values
            .iter()
            .map(|(name, help)| PossibleValue::new(*name).help(*help)),
    )
    .try_map(|s: String| s.parse::<T>())
}

/// `--engine reference|rapier`.
pub fn engine() -> impl TypedValueParser<Value = EngineKind> {
    choice(&[
        ("reference", "Our reduced-coordinate reference solver"),
        ("rapier", "rapier3d-f64 0.36 (crates/rapier-engine)"),
    ])
}

/// `--coupling kinematic|dynamic`.
pub fn coupling() -> impl TypedValueParser<Value = Coupling> {
    choice(&[
        (
            "kinematic",
            "The paper's method: bar and satellite under contact and hand forces, posture by IK",
        ),
        (
            "dynamic",
            "Two-way: the astronaut as a dynamic body with loop closures",
        ),
    ])
}

/// `--integrator adaptive|rk4|dopri5|ros2|ros34pw2`.
pub fn integrator() -> impl TypedValueParser<Value = IntegratorKind> {
    choice(&[
        (
            "adaptive",
            "The coupling's adaptive method: Dormand-Prince 5(4) (kinematic), ROS34PW2 (dynamic) \
             (`--rtol`, `--atol`, `--max-step`)",
        ),
        ("rk4", "Fixed-step RK4 (`--rk4-dt`)"),
        (
            "dopri5",
            "Adaptive Dormand-Prince 5(4) on either coupling (`--rtol`, `--atol`, `--max-step`)",
        ),
        (
            "ros2",
            "Dynamic coupling: linearly implicit ROS2 at the fixed step `--max-step`",
        ),
        (
            "ros34pw2",
            "Dynamic coupling: adaptive Rosenbrock-W ROS34PW2 (`--rtol`, `--atol`, `--max-step`)",
        ),
    ])
}
