//! Errors of the rapier engine.

/// What can go wrong building or running the rapier scene.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The scenario's astronaut cannot be built as a rapier multibody.
    #[error("astronaut model: {0}")]
    Model(String),
    /// The posture solver did not converge.
    #[error("inverse kinematics did not converge at t = {time} s: residual {residual:e} after {iterations} iterations")]
    Ik {
        /// Simulation time, s.
        time: f64,
        /// Constraint residual norm (m and rad mixed), at the last iterate.
        residual: f64,
        /// Iterations taken.
        iterations: usize,
    },
    /// The simulation diverged.
    #[error("simulation diverged at t = {time} s: {quantity} = {value}")]
    Diverged {
        /// Simulation time, s.
        time: f64,
        /// Name of the quantity that went bad.
        quantity: String,
        /// Its value.
        value: f64,
    },
    /// A size the run would allocate or step through is beyond its limit.
    #[error("`{field}` = {value}: {problem}")]
    TooLarge {
        /// Scenario field (or option) that sets the size.
        field: String,
        /// Its value.
        value: String,
        /// The size it gives and the limit.
        problem: String,
    },
    /// The scenario asks for what this coupling does not do ([`scenario::Scenario::unsupported_in`]).
    #[error("{0}")]
    Unsupported(String),
    /// Bad engine options.
    #[error("option `{option}`: {problem}")]
    Option {
        /// Option name.
        option: &'static str,
        /// What is wrong with it.
        problem: String,
    },
}
