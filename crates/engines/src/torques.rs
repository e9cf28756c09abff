//! Joint torques of a recorded trajectory, whatever engine recorded it: the inverse-dynamics pass
//! of `inverse-dynamics` on the trajectory's motion and hand loads.

use anyhow::Result;
use report::{RunSeries, TorqueRow};
use scenario::Scenario;
use task_physics::Trajectory;

/// How the inverse-dynamics pass resolves the leg loop (reported in summary.json).
pub const TORQUE_METHOD: &str =
    "RNEA with the palm loads -F_H, both boots clamped; the leg loop resolved by the \
     minimum stiffness-weighted torque norm (sum tau^2 / k)";

/// Joint torques of a recorded trajectory (any engine) and their CSV text.
pub fn inverse_dynamics_pass(
    s: &Scenario,
    traj: &Trajectory,
) -> Result<(String, inverse_dynamics::TorqueHistory)> {
    let mut id = inverse_dynamics::InverseDynamics::new(s, astronaut::BallJoints::EulerChain)?;
    let motion = inverse_dynamics::motion_from_trajectory(traj);
    let history = id.run(&motion, inverse_dynamics::Mode::Clamped)?;
    let mut csv = Vec::new();
    history.write_csv(&mut csv)?;
    Ok((String::from_utf8(csv)?, history))
}

/// The static part of the joint torques along `traj`: the same postures and palm loads with every
/// rate and acceleration zero, so only the loads act (no gravity in orbit). The leg loop's
/// resolution is linear in the open-tree torques, so total - static is the inertial part.
pub fn static_torques(s: &Scenario, traj: &Trajectory) -> Result<inverse_dynamics::TorqueHistory> {
    let mut id = inverse_dynamics::InverseDynamics::new(s, astronaut::BallJoints::EulerChain)?;
    let mut motion = inverse_dynamics::motion_from_trajectory(traj);
    for v in motion.rates.iter_mut().chain(motion.accels.iter_mut()) {
        v.fill(0.0);
    }
    Ok(id.run(&motion, inverse_dynamics::Mode::Clamped)?)
}

/// The inertial part of the joint torques along `traj`: the same motion with no palm loads. The
/// leg loop's resolution is linear in the open-tree torques, so static + inertial = total to
/// round-off.
pub fn inertial_torques(
    s: &Scenario,
    traj: &Trajectory,
) -> Result<inverse_dynamics::TorqueHistory> {
    let mut id = inverse_dynamics::InverseDynamics::new(s, astronaut::BallJoints::EulerChain)?;
    let mut motion = inverse_dynamics::motion_from_trajectory(traj);
    motion.palm_loads = None;
    Ok(id.run(&motion, inverse_dynamics::Mode::Clamped)?)
}

/// Runs the inverse-dynamics pass on `traj` (the total, its static and its inertial part), puts
/// the torques into `series` and returns `torques.csv`: the total and the boot wrenches, then the
/// `static.<dof>` and `inertial.<dof>` columns (one place for every engine and coupling).
pub fn attach_torques(s: &Scenario, traj: &Trajectory, series: &mut RunSeries) -> Result<String> {
    let (_, history) = inverse_dynamics_pass(s, traj)?;
    let stat = static_torques(s, traj)?;
    let inertial = inertial_torques(s, traj)?;
    let mut csv = Vec::new();
    history.write_csv_with_parts(&[("static", &stat), ("inertial", &inertial)], &mut csv)?;
    let rows = |h: &inverse_dynamics::TorqueHistory| -> Vec<Vec<f64>> {
        h.samples
            .iter()
            .map(|x| x.tau.as_slice().to_vec())
            .collect()
    };
    series.torque_dof_names = history.dof_names.clone();
    series.torques = rows(&history);
    series.torques_static = rows(&stat);
    series.torque_method = TORQUE_METHOD.into();
    Ok(String::from_utf8(csv)?)
}

/// The inverse-dynamics pass on both trajectories, peaks per joint ([`report::peak_per_joint`]).
pub fn peak_torques(
    s: &Scenario,
    reference: &Trajectory,
    rapier: &Trajectory,
) -> Result<Vec<TorqueRow>> {
    let peak = |traj: &Trajectory| -> Result<Vec<(String, f64)>> {
        let (_, h) = inverse_dynamics_pass(s, traj)?;
        Ok(report::peak_per_joint(
            &h.dof_names,
            h.samples.iter().map(|x| x.tau.as_slice()),
        ))
    };
    Ok(report::torque_rows(&peak(reference)?, &peak(rapier)?))
}
