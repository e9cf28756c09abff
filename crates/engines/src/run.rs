//! What a run of a scenario on any engine takes and hands back: [`SimOptions`] in, [`EngineRun`]
//! out (the engine-neutral series, the CSV tables, diagnostics), and the tables made the same way
//! for every engine. The dispatch itself is [`crate::simulate`].

use anyhow::Result;
use report::RunSeries;
use scenario::{Coupling, IntegratorKind};
use task_physics::Trajectory;

/// What an engine hands back.
pub struct EngineRun {
    pub series: RunSeries,
    /// The recorded trajectory and its `trajectory.csv` text.
    pub trajectory: Trajectory,
    pub trajectory_csv: String,
    /// `torques.csv` text, when the inverse-dynamics pass ran.
    pub torques_csv: Option<String>,
    /// Extra per-run facts for summary.json (integrator counters, IK statistics, ...).
    pub diagnostics: serde_json::Value,
    /// Series for the plots beyond the summary's (friction, radial, tangential hand forces).
    pub extra_plots: ExtraSeries,
}

/// Force columns for the plots beyond the summary's, one value per output instant, N (and the IK
/// arm extension, m).
#[derive(Default, Clone, Debug)]
pub struct ExtraSeries {
    pub radial_left: Vec<f64>,
    pub radial_right: Vec<f64>,
    pub friction_left: Vec<f64>,
    pub friction_right: Vec<f64>,
    pub hand_tangential_left: Vec<f64>,
    pub hand_tangential_right: Vec<f64>,
    pub e_ik: Vec<f64>,
    /// Normal component of the force the bar actually receives from the hands (dynamic coupling), N.
    pub hand_received_normal: Vec<f64>,
}

/// Options common to every engine.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    pub coupling: Coupling,
    /// The integrator instead of the scenario's `sim.integrator` (reference engine only).
    pub integrator: Option<IntegratorKind>,
    /// Solve the astronaut's posture at every output instant (needed for the joint torques).
    pub posture: bool,
    /// Stop the run early at this time, s.
    pub stop_at: Option<f64>,
}

/// `trajectory.csv` text of a recorded trajectory.
pub fn trajectory_csv(traj: &Trajectory) -> Result<String> {
    let mut csv = Vec::new();
    traj.write_csv(&mut csv)?;
    Ok(String::from_utf8(csv)?)
}

/// Force columns for the plots, from any trajectory.
pub fn extra_series(traj: &Trajectory) -> ExtraSeries {
    let mut extra = ExtraSeries::default();
    for smp in &traj.samples {
        extra.radial_left.push(smp.contact[0].f_r);
        extra.radial_right.push(smp.contact[1].f_r);
        extra.friction_left.push(smp.contact[0].f_t.abs());
        extra.friction_right.push(smp.contact[1].f_t.abs());
        extra.hand_tangential_left.push(smp.hand.left.norm());
        extra.hand_tangential_right.push(smp.hand.right.norm());
    }
    extra
}
