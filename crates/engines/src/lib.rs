#![doc = include_str!("../README.md")]

pub mod calibration;
pub mod case;
pub mod convergence;
pub mod rapier;
pub mod reference;
pub mod run;
pub mod torques;

pub use case::{sweep_trajectory, sweep_trajectory_within, CaseSetup};
pub use run::{extra_series, trajectory_csv, EngineRun, ExtraSeries, SimOptions};
pub use torques::{attach_torques, inverse_dynamics_pass};

use anyhow::Result;
use scenario::{EngineKind, Scenario};

/// Runs the scenario on `engine`; `origin` names the scenario in the series and the diagnostics,
/// `progress` is called with the simulated time.
pub fn simulate(
    engine: EngineKind,
    s: &Scenario,
    origin: &str,
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<EngineRun> {
    match engine {
        EngineKind::Reference => reference::simulate(s, origin, opts, progress),
        EngineKind::Rapier => rapier::simulate(s, origin, opts, progress),
    }
}
