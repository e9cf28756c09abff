//! The scenario's astronaut as a `multibody` tree (rooted at the left boot, palms and right boot as
//! frames), with Euler-chain balls so the model coordinates are the paper's 31 angles.

use ::astronaut::{Astronaut, AstronautError, BallJoints};
use scenario::Scenario;

/// The astronaut with Euler-chain balls (no free bodies).
pub fn build_astronaut(scenario: &Scenario) -> Result<Astronaut, AstronautError> {
    Astronaut::from_scenario(scenario, BallJoints::EulerChain, false)
}
