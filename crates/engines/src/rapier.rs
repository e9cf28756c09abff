//! The rapier engine behind [`simulate`](crate::simulate): runs `rapier-engine` and turns its trajectory into
//! the engine-neutral series and CSV tables (the same inverse-dynamics pass as the reference's).

use anyhow::Result;
use rapier_engine::{BallJointModel, ContactGeometry, ExtensionSource, RapierOptions, RapierRun};
use report::{RunSeries, SeriesMeta};
use scenario::{Coupling, Scenario};

use crate::run::{EngineRun, SimOptions};

/// The options a rapier run uses by default: the step and iteration count chosen from the
/// convergence study (crates/rapier-engine/README.md), revolute-chain balls, parry contact.
pub fn default_options(coupling: Coupling) -> RapierOptions {
    RapierOptions::for_coupling(coupling)
}

/// How e is obtained, for summary.json.
pub fn e_method(o: &RapierOptions) -> &'static str {
    match (o.coupling, o.extension) {
        (Coupling::Dynamic, _) => "simulated torso: shoulder midpoint of the dynamic astronaut",
        (Coupling::Kinematic, ExtensionSource::InitialShoulders) => {
            "bar pose and the shoulder midpoint of the t = 0 IK posture (fixed)"
        }
        (Coupling::Kinematic, ExtensionSource::Posture) => {
            "shoulder midpoint of the IK posture at each output instant, carried with its velocity"
        }
    }
}

/// Runs rapier with `options` (the progress callback is called at every output instant).
pub fn run_with(s: &Scenario, options: &RapierOptions) -> Result<RapierRun> {
    options.check_sizes(s)?;
    Ok(rapier_engine::run(s, options)?)
}

/// Runs the scenario on rapier in `opts.coupling`.
pub fn simulate(
    s: &Scenario,
    origin: &str,
    opts: &SimOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<EngineRun> {
    let mut o = default_options(opts.coupling);
    o.posture = opts.posture;
    if let Some(t) = opts.stop_at {
        o.duration = Some(t);
    }
    let run = run_with(s, &o)?;
    progress(s.sim.duration);
    to_engine_run(s, origin, &run)
}

/// The engine-neutral series of a rapier run.
pub fn series(s: &Scenario, origin: &str, run: &RapierRun) -> RunSeries {
    let meta = SeriesMeta {
        engine: "rapier".into(),
        coupling: match run.options.coupling {
            Coupling::Kinematic => "kinematic".into(),
            Coupling::Dynamic => "dynamic".into(),
        },
        scenario: origin.into(),
        satellite_mass: s.satellite.mass,
        reach: s.hand.reach,
        joints: report::JointGroups::from_astronaut(&s.astronaut),
        arm_extension_method: e_method(&run.options).into(),
        capture_watch: Some(task_physics::CaptureWatch::new(&s.contact)),
    };
    let mut r = RunSeries::from_trajectory(&run.trajectory, &meta);
    // The engine's own record also covers the loss the samples can not show (no posture).
    if let Some(loss) = &run.capture_lost {
        r.capture_lost = Some(report::CaptureLostSummary::from_loss(loss));
    }
    r.ik_residual = run.loop_drift.clone();
    r
}

/// Diagnostics for summary.json.
pub fn diagnostics(run: &RapierRun) -> serde_json::Value {
    let o = &run.options;
    serde_json::json!({
        "rapier": "rapier3d-f64 0.36",
        "dt": o.dt,
        "solver_iterations": o.solver_iterations,
        "ball_joints": o.ball_model.name(),
        "contact_geometry": o.contact_geometry.name(),
        "ring_segments": run.ring_segments,
        "ring_faceting_error_m": run.faceting_error,
        "max_ring_radius_difference_m": run.max_ring_point_difference,
        "max_loop_drift_m": run.max_loop_drift(),
        "ik_failures": run.ik_failures,
        "arm_extension_method": e_method(o),
    })
}

fn to_engine_run(s: &Scenario, origin: &str, run: &RapierRun) -> Result<EngineRun> {
    let mut series = series(s, origin, run);
    let extra = crate::run::extra_series(&run.trajectory);
    // The same inverse-dynamics pass as the reference engine's, on rapier's trajectory.
    let torques_csv = match crate::torques::attach_torques(s, &run.trajectory, &mut series) {
        Ok(csv) => Some(csv),
        Err(e) => {
            eprintln!("warning: no joint torques for the rapier run: {e:#}");
            None
        }
    };
    Ok(EngineRun {
        trajectory_csv: crate::run::trajectory_csv(&run.trajectory)?,
        trajectory: run.trajectory.clone(),
        torques_csv,
        diagnostics: diagnostics(run),
        extra_plots: extra,
        series,
    })
}

/// Parses a ball-joint model name.
pub fn parse_ball(s: &str) -> Option<BallJointModel> {
    match s {
        "chain" => Some(BallJointModel::RevoluteChain),
        "spherical" => Some(BallJointModel::Spherical),
        _ => None,
    }
}

/// Parses a contact geometry name.
pub fn parse_geometry(s: &str) -> Option<ContactGeometry> {
    match s {
        "parry" => Some(ContactGeometry::Parry),
        "analytic" => Some(ContactGeometry::Analytic),
        _ => None,
    }
}
