//! Joint torques of a recorded trajectory, whatever engine recorded it: the inverse-dynamics pass
//! of `inverse-dynamics` on the trajectory's motion and hand loads.

use anyhow::Result;
use report::RunSeries;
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
    let mut id = inverse_dynamics::InverseDynamics::new(s, multibody::BallJoints::EulerChain)?;
    let motion = inverse_dynamics::motion_from_trajectory(traj);
    let history = id.run(&motion, inverse_dynamics::Mode::Clamped)?;
    let mut csv = Vec::new();
    history.write_csv(&mut csv)?;
    Ok((String::from_utf8(csv)?, history))
}

/// Runs the inverse-dynamics pass on `traj`, puts its torques into `series` and returns
/// `torques.csv` (one place for every engine and coupling).
pub fn attach_torques(s: &Scenario, traj: &Trajectory, series: &mut RunSeries) -> Result<String> {
    let (torques_csv, history) = inverse_dynamics_pass(s, traj)?;
    series.torque_dof_names = history.dof_names.clone();
    series.torques = history
        .samples
        .iter()
        .map(|x| x.tau.as_slice().to_vec())
        .collect();
    series.torque_method = TORQUE_METHOD.into();
    Ok(torques_csv)
}

/// Peak |torque| of one joint (largest over its dof and over time), both engines.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TorqueRow {
    pub joint: String,
    pub reference: f64,
    pub rapier: f64,
}

/// The inverse-dynamics pass on both trajectories, peaks per joint.
pub fn peak_torques(
    s: &scenario::Scenario,
    reference: &task_physics::Trajectory,
    rapier: &task_physics::Trajectory,
) -> Result<Vec<TorqueRow>> {
    let peak = |traj: &task_physics::Trajectory| -> Result<Vec<(String, f64)>> {
        let (_, h) = inverse_dynamics_pass(s, traj)?;
        let limits = inverse_dynamics::StrengthLimits::paper();
        let mut per_joint: Vec<(String, f64)> = Vec::new();
        for p in inverse_dynamics::peaks(&h, &limits) {
            let joint = p.dof.split('.').next().unwrap_or(&p.dof).to_string();
            match per_joint.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, v)) => *v = v.max(p.torque.abs()),
                None => per_joint.push((joint, p.torque.abs())),
            }
        }
        Ok(per_joint)
    };
    let (a, b) = (peak(reference)?, peak(rapier)?);
    Ok(a.into_iter()
        .zip(b)
        .map(|((joint, r), (_, p))| TorqueRow {
            joint,
            reference: r,
            rapier: p,
        })
        .collect())
}
