//! The reference engine behind [`simulate`](crate::simulate): runs the kinematic or the dynamic coupling of
//! `reference-engine` and turns its samples into the engine-neutral series and CSV tables.

use anyhow::Result;
use reference_engine::kinematic::{self, Integrator, KinematicRun, KinematicSettings};
use report::{RunSeries, SeriesMeta};
use scenario::{Coupling, Scenario};

use crate::run::{extra_series, trajectory_csv, EngineRun, SimOptions};
use crate::torques::attach_torques;

/// How the arm extension that drives eq. 4 is obtained (reported in summary.json).
pub const E_METHOD: &str =
    "bar pose and the shoulder midpoint of the posture solved at each output instant, carried on \
     with its velocity to the next";

/// The reference engine's settings for a scenario and the command-line options.
pub fn settings(s: &Scenario, opts: &SimOptions) -> KinematicSettings {
    let mut k = KinematicSettings::from_scenario(s);
    if let Some(kind) = opts.integrator {
        let mut with = s.clone();
        with.sim.integrator = kind;
        k.integrator = Integrator::from_scenario(&with);
    }
    k.posture = opts.posture;
    k.stop_at = opts.stop_at;
    k
}

/// Runs the scenario on the reference engine in `opts.coupling`.
pub fn simulate(
    s: &Scenario,
    origin: &str,
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<EngineRun> {
    if opts.coupling == Coupling::Dynamic {
        return simulate_dynamic(s, origin, opts, progress);
    }
    let run = kinematic::run(s, &settings(s, opts), progress)?;
    to_engine_run(s, origin, &run)
}

/// The dynamic coupling (43 dof, loop closures, push as `J_palm^T F_H` joint torques).
fn simulate_dynamic(
    s: &Scenario,
    origin: &str,
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<EngineRun> {
    use reference_engine::dynamic::{self, DynamicOptions};
    let o = match opts.integrator {
        Some(kind) => {
            let mut with = s.clone();
            with.sim.integrator = kind;
            DynamicOptions::from_scenario(&with)
        }
        None => DynamicOptions::from_scenario(s),
    };
    let mut o = o;
    if let Some(t) = opts.stop_at {
        o.duration = o.duration.min(t);
    }
    let run = dynamic::simulate(s, &o)?;
    progress(o.duration);
    let traj = run.trajectory;
    let meta = SeriesMeta {
        engine: "reference".into(),
        coupling: "dynamic".into(),
        scenario: origin.into(),
        satellite_mass: s.satellite.mass,
        reach: s.hand.reach,
        joints: report::JointGroups::from_astronaut(&s.astronaut),
        arm_extension_method: "shoulder midpoint of the dynamic posture".into(),
        capture_watch: Some(task_physics::CaptureWatch::new(&s.contact)),
    };
    let mut series = RunSeries::from_trajectory(&traj, &meta);
    let mut extra = extra_series(&traj);
    extra.hand_received_normal = traj
        .samples
        .iter()
        .map(|x| {
            let n = x
                .hand
                .push
                .try_normalize(1e-300)
                .unwrap_or_else(nalgebra::Vector3::x);
            x.hand.received.dot(&n)
        })
        .collect();
    let max_diff = traj
        .samples
        .iter()
        .map(|x| (x.hand.received - x.hand.push - x.hand.left - x.hand.right).norm())
        .fold(0.0, f64::max);
    let torques_csv = attach_torques(s, &traj, &mut series)?;
    let diagnostics = serde_json::json!({
        "integrator": format!("{:?}", o.integrator),
        "accepted_steps": run.stats.accepted,
        "rejected_steps": run.stats.rejected,
        "derivative_evaluations": run.stats.evaluations,
        "dof": run.nv,
        "max_closure_position_m": run.max_closure_position,
        "max_closure_rotation_rad": run.max_closure_rotation,
        "assembly_change_rad": run.assembly_change,
        "max_abs_received_minus_commanded_hand_force_n": max_diff,
    });
    Ok(EngineRun {
        trajectory_csv: trajectory_csv(&traj)?,
        trajectory: traj,
        torques_csv: Some(torques_csv),
        diagnostics,
        extra_plots: extra,
        series,
    })
}

/// The engine-neutral series of a kinematic run (from its trajectory, as for any engine).
pub fn series(s: &Scenario, origin: &str, run: &KinematicRun) -> RunSeries {
    let traj = run.trajectory();
    let mut r = RunSeries::from_trajectory(&traj, &meta(s, origin));
    if let Some(loss) = &run.capture_lost {
        r.capture_lost = Some(report::CaptureLostSummary::from_loss(loss));
    }
    r.ik_residual = run
        .samples
        .iter()
        .filter_map(|x| x.posture.as_ref().map(|p| p.report.residual))
        .collect();
    r
}

fn meta(s: &Scenario, origin: &str) -> SeriesMeta {
    SeriesMeta {
        engine: "reference".into(),
        coupling: "kinematic".into(),
        scenario: origin.into(),
        satellite_mass: s.satellite.mass,
        reach: s.hand.reach,
        joints: report::JointGroups::from_astronaut(&s.astronaut),
        arm_extension_method: E_METHOD.into(),
        capture_watch: Some(task_physics::CaptureWatch::new(&s.contact)),
    }
}

fn to_engine_run(s: &Scenario, origin: &str, run: &KinematicRun) -> Result<EngineRun> {
    let traj = run.trajectory();
    let mut series = RunSeries::from_trajectory(&traj, &meta(s, origin));
    // The engine's own record also covers the loss the samples can not show (no posture).
    if let Some(loss) = &run.capture_lost {
        series.capture_lost = Some(report::CaptureLostSummary::from_loss(loss));
    }
    series.ik_residual = run
        .samples
        .iter()
        .filter_map(|x| x.posture.as_ref().map(|p| p.report.residual))
        .collect();
    let mut extra = extra_series(&traj);
    extra.e_ik = run
        .samples
        .iter()
        .map(|x| x.e_ik.unwrap_or(f64::NAN))
        .collect();
    let max_e_diff = run
        .samples
        .iter()
        .filter_map(|x| x.e_ik.map(|e| (e - x.laws.hand.e).abs()))
        .fold(0.0, f64::max);
    let max_iter = run
        .samples
        .iter()
        .filter_map(|x| x.posture.as_ref().map(|p| p.report.iterations))
        .max();
    let diagnostics = serde_json::json!({
        "integrator": format!("{:?}", reference_engine::kinematic::KinematicSettings::from_scenario(s).integrator),
        "accepted_steps": run.stats.accepted,
        "rejected_steps": run.stats.rejected,
        "derivative_evaluations": run.stats.evaluations,
        "arm_extension_method": E_METHOD,
        "shoulder_midpoint_t0": [run.shoulder_midpoint.x, run.shoulder_midpoint.y, run.shoulder_midpoint.z],
        "max_abs_e_minus_e_ik": max_e_diff,
        "ik_max_iterations_per_instant": max_iter,
    });
    // The inverse-dynamics pass on the recorded motion; without the posture at every output
    // instant (`SimOptions::posture` off) there is no motion to feed it, and no torques.
    let torques_csv = if run.samples.iter().all(|x| x.posture.is_some()) {
        Some(attach_torques(s, &traj, &mut series)?)
    } else {
        None
    };
    Ok(EngineRun {
        trajectory_csv: trajectory_csv(&traj)?,
        trajectory: traj,
        torques_csv,
        diagnostics,
        extra_plots: extra,
        series,
    })
}
