//! The capture model on the default run and the shipped studies: no force off the ring lip, the
//! capture loss as an outcome (never an IK error), the posture rule, and joint torques that split
//! into a static and an inertial part.

use reference_engine::kinematic::{self, KinematicRun, KinematicSettings};
use scenario::Scenario;
use serde_json::Value;

const ASSET: &str = include_str!("../../assets/sts49.json");

fn scenario_with(sets: &[(&str, &str)]) -> Scenario {
    let text = scenario::apply_overrides(ASSET, sets).expect("overrides apply");
    Scenario::from_json_str(&text, "assets/sts49.json").expect("the scenario is valid")
}

fn default_run(s: &Scenario) -> KinematicRun {
    kinematic::run(s, &KinematicSettings::from_scenario(s), &mut |_| {}).expect("default run")
}

/// Where the lip is outside the mouth no component of the contact force acts, on either side; and
/// force does act somewhere (the check is not vacuous).
#[test]
fn default_run_carries_no_force_outside_the_mouth() {
    let s = scenario_with(&[]);
    let run = default_run(&s);
    let range = s.contact.mouth.capture_range();
    let mut carried = 0;
    for smp in &run.samples {
        for c in [&smp.laws.left, &smp.laws.right] {
            if c.d_r.abs() > range {
                assert_eq!(c.force, nalgebra::Vector3::zeros(), "t = {} s", smp.t);
                assert!(!c.in_contact);
            } else if c.f_n > 0.0 {
                carried += 1;
            }
        }
    }
    assert!(carried > 10, "{carried} samples carry force");
}

/// The default run ends where a v-guide passes the ring plane outside the lip: recorded, the last
/// sample, and no earlier sample past the face outside the mouth; the summary says so.
#[test]
fn default_run_ends_at_the_capture_loss() {
    let s = scenario_with(&[]);
    let run = default_run(&s);
    let loss = run
        .capture_lost
        .expect("the default attempt loses the capture");
    let range = s.contact.mouth.capture_range();
    let past = |c: &task_physics::ContactForce| c.d_n > 0.0 && c.d_r.abs() > range;
    let (last, before) = run.samples.split_last().expect("samples");
    assert!(past(&last.laws.left) || past(&last.laws.right));
    assert!(before
        .iter()
        .all(|x| !past(&x.laws.left) && !past(&x.laws.right)));
    let dt = s.sim.output_interval;
    assert!(loss.time <= last.t && loss.time > last.t - dt, "{loss:?}");
    assert!(last.t < s.sim.duration);
    let meta = report::SeriesMeta {
        capture_watch: Some(task_physics::CaptureWatch::new(&s.contact)),
        ..Default::default()
    };
    let sum = report::RunSeries::from_trajectory(&run.trajectory(), &meta)
        .summarize()
        .expect("summary");
    let lost = sum.capture_lost.expect("summary records the loss");
    assert_eq!(lost.time, loss.time);
    assert_eq!(lost.side, loss.side_name());
    // Contact means force-carrying contact: every interval ends before the loss.
    assert!(sum.contact.overall.iter().all(|iv| iv.end <= loss.time));
}

/// The paper's posture rule: the arms reach, the lower body and torso stay within 5 deg of the
/// start (paper, Results).
#[test]
fn default_run_keeps_the_lower_body_within_5_deg() {
    let s = scenario_with(&[]);
    let run = default_run(&s);
    let names = s.astronaut.dof_names();
    let lower = [
        "l_ankle",
        "l_knee",
        "l_hip",
        "r_ankle",
        "r_knee",
        "r_hip",
        "sacroiliac",
    ];
    let q0 = &run.samples[0].posture.as_ref().expect("posture").q;
    let mut worst: (f64, &str) = (0.0, "none");
    for smp in &run.samples {
        let q = &smp.posture.as_ref().expect("posture").q;
        for (k, name) in names.iter().enumerate() {
            if lower.iter().any(|p| name.starts_with(p)) {
                let d = (q[k] - q0[k]).abs().to_degrees();
                if d > worst.0 {
                    worst = (d, name);
                }
            }
        }
    }
    assert!(worst.0 < 5.0, "{} moves {} deg", worst.1, worst.0);
}

/// Round-off of two inverse-dynamics passes (RNEA plus the leg loop's 6 x 6 solve) on torques of
/// ~100 N m.
const TOL_TORQUE_SPLIT: f64 = 1e-9;

/// The leg loop's load sharing is linear in the open-tree torques, so the static part (the loads
/// alone) plus the inertial part (the motion alone, no loads) is the total, to round-off.
#[test]
fn static_plus_inertial_is_the_total_torque() {
    let s = scenario_with(&[]);
    let traj = default_run(&s).trajectory();
    let mut id = inverse_dynamics::InverseDynamics::new(&s, astronaut::BallJoints::EulerChain)
        .expect("model");
    let clamped = inverse_dynamics::Mode::Clamped;
    let motion = inverse_dynamics::motion_from_trajectory(&traj);
    let total = id.run(&motion, clamped).expect("total");
    let mut loads_only = motion.clone();
    for v in loads_only
        .rates
        .iter_mut()
        .chain(loads_only.accels.iter_mut())
    {
        v.fill(0.0);
    }
    let stat = id.run(&loads_only, clamped).expect("static");
    let mut motion_only = motion.clone();
    motion_only.palm_loads = None;
    let inertial = id.run(&motion_only, clamped).expect("inertial");
    let mut scale: f64 = 0.0;
    let mut worst: f64 = 0.0;
    for ((a, b), c) in total
        .samples
        .iter()
        .zip(&stat.samples)
        .zip(&inertial.samples)
    {
        scale = scale.max(a.tau.amax());
        worst = worst.max((&a.tau - &b.tau - &c.tau).amax());
    }
    assert!(scale > 1.0, "torques of {scale} N m");
    assert!(worst <= TOL_TORQUE_SPLIT * scale, "{worst} N m of {scale}");
}

/// The low and high ends of each parameter of a study file (the corners of its box: all low, all
/// high and, for two parameters, the mixed ones).
fn corners(study: &Value) -> Vec<Vec<(String, f64)>> {
    let ends: Vec<(String, f64, f64)> = study["parameters"]
        .as_array()
        .map(|ps| {
            ps.iter()
                .map(|p| {
                    let path = p["path"].as_str().expect("path").to_string();
                    let (lo, hi) = if let Some(list) = p["list"].as_array() {
                        let v: Vec<f64> =
                            list.iter().map(|x| x.as_f64().expect("number")).collect();
                        (
                            v.iter().copied().fold(f64::INFINITY, f64::min),
                            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                        )
                    } else {
                        let r = ["linspace", "logspace", "range"]
                            .iter()
                            .find_map(|k| p.get(*k))
                            .expect("a range");
                        (
                            r["start"].as_f64().expect("start"),
                            r["stop"].as_f64().expect("stop"),
                        )
                    };
                    (path, lo, hi)
                })
                .collect()
        })
        .unwrap_or_default();
    let pick = |mask: usize| -> Vec<(String, f64)> {
        ends.iter()
            .enumerate()
            .map(|(k, (p, lo, hi))| (p.clone(), if mask >> k & 1 == 1 { *hi } else { *lo }))
            .collect()
    };
    let all_high = (1usize << ends.len()) - 1;
    let mut out = vec![pick(0), pick(all_high)];
    if ends.len() == 2 {
        out.extend([pick(1), pick(2)]);
    }
    out
}

/// Every shipped study, at the corners of its parameter box, runs to its end or to a capture loss:
/// never an inverse-kinematics (or any other) error.
#[test]
fn shipped_studies_never_end_in_an_error() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/studies");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("assets/studies")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    let mut cases = 0;
    for file in files {
        let study: Value =
            serde_json::from_str(&std::fs::read_to_string(&file).expect("readable")).expect("json");
        if study.get("parameters").is_none() {
            continue;
        }
        for corner in corners(&study) {
            let values: Vec<(String, String)> = corner
                .iter()
                .map(|(p, v)| (p.clone(), v.to_string()))
                .collect();
            let sets: Vec<(&str, &str)> = values
                .iter()
                .map(|(p, v)| (p.as_str(), v.as_str()))
                .collect();
            let s = scenario_with(&sets);
            let settings = KinematicSettings {
                posture: false,
                ..KinematicSettings::from_scenario(&s)
            };
            if let Err(e) = kinematic::run(&s, &settings, &mut |_| {}) {
                panic!("{}: {corner:?}: {e}", file.display());
            }
            cases += 1;
        }
    }
    assert!(cases >= 12, "{cases} cases");
}

/// `sim.on_capture_loss = continue`: the same loss, then the run carries on with the bar free of
/// the ring (no contact force after the loss) until its end or until the hands lose the wheel.
#[test]
fn continuing_after_the_capture_loss_leaves_the_bar_free_of_the_ring() {
    let stopped = default_run(&scenario_with(&[]));
    let s = scenario_with(&[("sim.on_capture_loss", "continue")]);
    let run = default_run(&s);
    let loss = run.capture_lost.expect("lost");
    assert_eq!(Some(loss), stopped.capture_lost);
    let last = run.samples.last().expect("samples");
    assert!(last.t > loss.time + 0.5, "ends at {} s", last.t);
    let after: Vec<_> = run.samples.iter().filter(|x| x.t > loss.time).collect();
    assert!(after.len() > 50);
    for smp in after {
        for c in [&smp.laws.left, &smp.laws.right] {
            assert!(!c.in_contact, "t = {} s", smp.t);
            assert_eq!(c.force, nalgebra::Vector3::zeros());
        }
    }
}

/// `sim.on_capture_loss = continue` is the kinematic coupling's: in the dynamic coupling it is an
/// error naming the field, from the scenario file (its own `sim.coupling`) and from both engines
/// (a coupling chosen on the command line).
#[test]
fn continuing_after_a_loss_is_refused_in_the_dynamic_coupling() {
    let text = scenario::apply_overrides(
        ASSET,
        &[
            ("sim.on_capture_loss", "continue"),
            ("sim.coupling", "dynamic"),
        ],
    )
    .expect("overrides apply");
    let err = Scenario::from_json_str(&text, "assets/sts49.json")
        .expect_err("refused")
        .to_string();
    assert!(
        err.contains("assets/sts49.json")
            && err.contains("sim.on_capture_loss")
            && err.contains("kinematic coupling only"),
        "{err}"
    );
    let s = scenario_with(&[("sim.on_capture_loss", "continue")]);
    let opts = engines::SimOptions {
        coupling: scenario::Coupling::Dynamic,
        integrator: None,
        posture: true,
        stop_at: Some(0.1),
    };
    for engine in [
        scenario::EngineKind::Reference,
        scenario::EngineKind::Rapier,
    ] {
        let err = match engines::simulate(engine, &s, "assets/sts49.json", &opts, &mut |_| {}) {
            Ok(_) => panic!("{engine:?}: the dynamic coupling ran with continue"),
            Err(e) => format!("{e:#}"),
        };
        assert!(
            err.contains("sim.on_capture_loss = \"continue\"") && err.contains("kinematic"),
            "{engine:?}: {err}"
        );
    }
}
