//! The two engines on one scenario: the reference trajectory that rapier is measured against, and
//! rapier's convergence study (time step and solver iterations) against it.

use anyhow::{bail, Context, Result};
use rapier_engine::RapierOptions;
use report::compare_trajectories as compare;
use scenario::Coupling;

use crate::run::SimOptions;

/// The reference engine's trajectory of `s` in `coupling`, with the posture solved (the run
/// `sandbox compare` sets beside rapier's).
pub fn reference_trajectory(
    s: &scenario::Scenario,
    origin: &str,
    coupling: Coupling,
) -> Result<task_physics::Trajectory> {
    if coupling == Coupling::Dynamic {
        let d = reference_engine::dynamic::DynamicOptions::from_scenario(s);
        let r = reference_engine::dynamic::simulate(s, &d)
            .context("reference engine, dynamic coupling")?;
        return Ok(r.trajectory);
    }
    let opts = SimOptions {
        coupling: Coupling::Kinematic,
        integrator: None,
        posture: true,
        stop_at: None,
    };
    let r = crate::reference::simulate(s, origin, &opts, &mut |_| {})
        .context("reference engine, kinematic coupling")?;
    Ok(r.trajectory)
}

/// One row of the convergence study.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ConvergenceRow {
    pub dt: f64,
    pub iterations: usize,
    pub wall_s: f64,
    pub contact_start_left_diff: Option<f64>,
    pub contact_start_right_diff: Option<f64>,
    pub contact_end_left_diff: Option<f64>,
    pub satellite_velocity_rel_diff: f64,
    pub satellite_rates_rel_diff: f64,
    pub bar_position_rms: f64,
    pub bar_attitude_rms: f64,
    pub max_loop_drift: f64,
}

/// rapier at dt = 2, 1, 0.5, 0.25 ms and 1-4 solver iterations against the reference.
pub fn convergence(
    s: &scenario::Scenario,
    base: &RapierOptions,
    reference: &task_physics::Trajectory,
) -> Result<Vec<ConvergenceRow>> {
    let mut rows = Vec::new();
    for &dt in &[2e-3, 1e-3, 5e-4, 2.5e-4] {
        for iterations in 1..=4 {
            // The smallest step with 4 iterations costs minutes in the dynamic coupling; it
            // adds nothing the 2-iteration row does not show.
            if base.coupling == Coupling::Dynamic && dt < 4e-4 && iterations > 2 {
                continue;
            }
            let o = RapierOptions {
                dt,
                solver_iterations: iterations,
                ..*base
            };
            let t0 = std::time::Instant::now();
            let r = crate::rapier::run_with(s, &o)
                .with_context(|| format!("rapier at dt = {dt} s, {iterations} iterations"))?;
            let wall = t0.elapsed().as_secs_f64();
            let c = compare(reference, &r.trajectory)?;
            rows.push(ConvergenceRow {
                dt,
                iterations,
                wall_s: wall,
                contact_start_left_diff: c.contact_start_diff[0],
                contact_start_right_diff: c.contact_start_diff[1],
                contact_end_left_diff: c.contact_end_diff[0],
                satellite_velocity_rel_diff: c.satellite_velocity_rel_diff,
                satellite_rates_rel_diff: c.satellite_rates_rel_diff,
                bar_position_rms: c.bar_position_rms,
                bar_attitude_rms: c.bar_attitude_rms,
                max_loop_drift: r.max_loop_drift(),
            });
        }
    }
    if rows.is_empty() {
        bail!("empty convergence study");
    }
    Ok(rows)
}
