#![doc = include_str!("../README.md")]

pub mod angles;
pub mod dupkeys;
pub mod edit;
mod error;
mod model;
pub mod raw;
pub mod validate;

pub use angles::{ryp_matrix, ryp_principal, BallReadback};
pub use edit::{
    apply_overrides, bare_numbers, get_value, quantities, set_value, to_canonical_text, QuantityRow,
};
pub use error::ScenarioError;
pub use model::*;
pub use validate::combine_parts;

/// The `format.value` this crate reads.
/// Most trajectory samples a run may record (`sim.duration / sim.output_interval` + 1), checked
/// when the scenario is validated, before an engine allocates them (the STS-49 scenario records
/// 801; docs/limits.md).
pub const MAX_OUTPUT_SAMPLES: usize = 200_000;

/// Relative tolerance of the dynamic coupling's adaptive Rosenbrock-W method when the scenario
/// has no `sim.implicit_rtol`: with [`DEFAULT_IMPLICIT_ATOL`] the 8 s default run keeps the bar's
/// centre of mass within 1e-6 m of a converged reference (docs/benchmarks.md, "Work-precision").
pub const DEFAULT_IMPLICIT_RTOL: f64 = 1e-5;

/// Absolute tolerance (SI state components) paired with [`DEFAULT_IMPLICIT_RTOL`].
pub const DEFAULT_IMPLICIT_ATOL: f64 = 1e-7;

pub const FORMAT: &str = "eva-sandbox scenario 1";

impl Scenario {
    /// Parses and validates a scenario. `origin` names the text's source in error messages
    /// (usually the file path, e.g. `assets/sts49.json`).
    pub fn from_json_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        if let Some((path, key)) = dupkeys::first_duplicate_key(text) {
            return Err(ScenarioError::Format {
                origin: origin.to_string(),
                path: if path.is_empty() { ".".into() } else { path },
                message: format!("duplicate key `{key}` (each key may appear once)"),
            });
        }
        let mut de = serde_json::Deserializer::from_str(text);
        let raw: raw::RawScenario =
            serde_path_to_error::deserialize(&mut de).map_err(|e| ScenarioError::Format {
                origin: origin.to_string(),
                path: e.path().to_string(),
                message: e.into_inner().to_string(),
            })?;
        de.end().map_err(|e| ScenarioError::Format {
            origin: origin.to_string(),
            path: ".".to_string(),
            message: e.to_string(),
        })?;
        validate::validate(&raw, origin)
    }

    /// Why this scenario cannot run in `coupling`, naming the field, or `None`. The one case:
    /// `sim.on_capture_loss = "continue"` is supported in the kinematic coupling only; the dynamic
    /// coupling stops at a capture loss (docs/model.md, "Capture loss"). The file's own
    /// `sim.coupling` is checked when it is validated; engines check the coupling they are asked
    /// to run, which the command line may choose.
    pub fn unsupported_in(&self, coupling: Coupling) -> Option<String> {
        (coupling == Coupling::Dynamic && self.sim.on_capture_loss == OnCaptureLoss::Continue).then(
            || {
                "sim.on_capture_loss = \"continue\": supported in the kinematic coupling only; the \
                 dynamic coupling stops at a capture loss (set it to \"stop\" or run the kinematic \
                 coupling)"
                    .to_string()
            },
        )
    }
}

#[cfg(test)]
mod tests;
