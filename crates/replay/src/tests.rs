//! Unit tests: decimation, arrow scale, the embedded data's geometry against the scenario, errors.

use super::*;
use astronaut::{Astronaut, BallJoints};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::Workspace;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use task_physics::{ContactSample, HandSample, Sample};

/// Rounding of the embedded positions (0.1 mm) plus roundoff.
const TOL_POSITION: f64 = 6e-5;

fn scenario() -> Scenario {
    Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("shipped scenario")
}

/// A trajectory at the initial posture with the bar and satellite where the engines start them,
/// the satellite spinning by `spin * t`, and a left contact force of 30 N from t = 0.5 s.
fn trajectory(scn: &Scenario, n: usize) -> Trajectory {
    let astro = Astronaut::from_scenario(scn, BallJoints::Quaternion, false).expect("astronaut");
    let mut ws = Workspace::new(&astro.model);
    let angles = astro.initial_angles();
    forward_kinematics(&astro.model, &mut ws, &astro.q_from_angles(&angles));
    let lp = frame_placement(&astro.model, &ws, astro.frames.left_palm).translation;
    let rp = frame_placement(&astro.model, &ws, astro.frames.right_palm).translation;
    let (bar, sat) = task_physics::initial_bodies(scn, &((lp + rp) * 0.5));
    let none = ContactSample {
        in_contact: false,
        d_n: 0.0,
        d_r: 0.0,
        f_n: 0.0,
        f_r: 0.0,
        f_t: 0.0,
        force: Vector3::zeros(),
        point: bar.point_world(&scn.bar.guide_left_body),
    };
    let samples = (0..n)
        .map(|i| {
            let t = i as f64 * 0.01;
            let mut satellite = sat;
            satellite.orientation =
                UnitQuaternion::from_scaled_axis(Vector3::x() * scn.satellite.spin_rate * t);
            let mut left = none;
            if t >= 0.5 {
                left.in_contact = true;
                left.f_n = 30.0;
                left.force = Vector3::new(-30.0, 0.0, 0.0);
            }
            let mut right = none;
            right.point = bar.point_world(&scn.bar.guide_right_body);
            Sample {
                t,
                bar,
                satellite,
                contact: [left, right],
                hand: HandSample {
                    e: 0.5,
                    e_dot: 0.0,
                    f_n: 7.0,
                    push: Vector3::new(7.0, 0.0, 0.0),
                    left: Vector3::zeros(),
                    right: Vector3::zeros(),
                    received: Vector3::new(7.0, 0.0, 0.0),
                },
                q: angles.as_slice().to_vec(),
                qd: vec![0.0; angles.len()],
                qdd: vec![0.0; angles.len()],
            }
        })
        .collect();
    Trajectory {
        dof_names: astro.angle_names.clone(),
        samples,
    }
}

/// The embedded data object of a page.
fn data_of(html: &str) -> serde_json::Value {
    let start = html.find("const REPLAY_DATA = ").expect("data marker") + 20;
    let end = start + html[start..].find(";\n").expect("end of data");
    serde_json::from_str(&html[start..end]).expect("embedded data is JSON")
}

fn v3(x: &serde_json::Value, k: usize) -> Vector3<f64> {
    let f = |i: usize| x[k + i].as_f64().expect("number");
    Vector3::new(f(0), f(1), f(2))
}

fn pose(x: &serde_json::Value, body: usize) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let k = body * 7;
    let f = |i: usize| x[k + i].as_f64().expect("number");
    (
        Vector3::new(f(0), f(1), f(2)),
        UnitQuaternion::from_quaternion(Quaternion::new(f(6), f(3), f(4), f(5))),
    )
}

#[test]
fn decimation_keeps_every_stride_th_sample_and_the_last() {
    let (stride, idx) = kept_indices(801);
    assert_eq!((stride, idx.len()), (1, 801));
    let (stride, idx) = kept_indices(2500);
    assert_eq!(stride, 3);
    assert_eq!(idx.last(), Some(&2499));
    assert!(idx.len() <= MAX_FRAMES + 1, "{} frames", idx.len());
    assert!(idx.windows(2).all(|w| w[1] - w[0] <= 3));
    assert_eq!(kept_indices(0).1.len(), 0);
}

#[test]
fn force_scale_is_on_the_1_2_5_series() {
    for (max, newtons_per_metre) in [
        (0.0, 1.0),
        (1.5, 1.0),
        (2.0, 2.0),
        (37.0, 50.0),
        (140.0, 100.0),
    ] {
        let scale = force_scale(max);
        assert_eq!(1.0 / scale, newtons_per_metre, "largest force {max} N");
        assert!(max * scale <= 1.5);
    }
}

#[test]
fn embedded_geometry_matches_the_scenario() {
    let scn = scenario();
    let traj = trajectory(&scn, 120);
    let html = replay_html(&[RunInput {
        label: "test </script> run",
        scenario: &scn,
        trajectory: &traj,
    }])
    .expect("page");
    assert_eq!(
        html.matches("</script>").count(),
        1,
        "the label must not end the script"
    );
    let d = data_of(&html);
    let moving: Vec<&str> = d["moving"]
        .as_array()
        .expect("list")
        .iter()
        .map(|v| v.as_str().expect("name"))
        .collect();
    assert_eq!(moving.len(), 15);
    let run = &d["runs"][0];
    assert_eq!(run["t"].as_array().expect("times").len(), 120);
    let p0 = &run["pose"][0];
    // The left ankle (the tree's root) is the world origin: the lower leg's pose puts its ankle
    // joint centre there.
    let i_leg = moving
        .iter()
        .position(|n| *n == "l_lower_leg")
        .expect("leg");
    let (pos, rot) = pose(p0, i_leg);
    let ankle = scn
        .astronaut
        .joint("l_ankle")
        .expect("ankle")
        .origin_in_parent;
    assert!(
        (pos + rot * ankle).norm() < TOL_POSITION,
        "{}",
        pos + rot * ankle
    );
    // The hand arrows start at the palms, whose midpoint is the bar's wheel centre at t = 0.
    let a0 = &run["arrows"][0];
    let mid = (v3(a0, 12) + v3(a0, 18)) * 0.5;
    let i_bar = moving.iter().position(|n| *n == "bar").expect("bar");
    let (bar_pos, bar_rot) = pose(p0, i_bar);
    let wheel = bar_pos + bar_rot * scn.bar.wheel_centre_body;
    assert!((mid - wheel).norm() < TOL_POSITION, "{mid} vs {wheel}");
    // The satellite's recorded spin survives the rounding.
    let i_sat = moving
        .iter()
        .position(|n| *n == "satellite")
        .expect("satellite");
    let (_, q_last) = pose(&run["pose"][119], i_sat);
    let angle = q_last.scaled_axis().x;
    assert!(
        (angle - scn.satellite.spin_rate * 1.19).abs() < 1e-4,
        "{angle}"
    );
    // Contact state and the arrow of the left contact force.
    assert_eq!(run["contact"][49], serde_json::json!([0, 0]));
    assert_eq!(run["contact"][50], serde_json::json!([1, 0]));
    assert_eq!(v3(&run["arrows"][50], 3), Vector3::new(-30.0, 0.0, 0.0));
    assert_eq!(d["newtons_per_metre"].as_f64(), Some(20.0));
    // Every body drawn has a colour per shape.
    for b in d["bodies"].as_array().expect("bodies") {
        assert_eq!(
            b["shapes"].as_array().map(Vec::len),
            b["colors"].as_array().map(Vec::len),
            "{}",
            b["name"]
        );
    }
}

#[test]
fn a_long_run_is_decimated_under_the_size_limit() {
    let scn = scenario();
    let traj = trajectory(&scn, 2501);
    let html = replay_html(&[RunInput {
        label: "long",
        scenario: &scn,
        trajectory: &traj,
    }])
    .expect("page");
    let d = data_of(&html);
    let t = d["runs"][0]["t"].as_array().expect("times");
    assert!(t.len() <= MAX_FRAMES + 1, "{} frames", t.len());
    assert_eq!(t.last().and_then(|x| x.as_f64()), Some(25.0));
    // About 1 kB per frame: the whole page of one run stays under 1.3 MB.
    assert!(html.len() < 1_300_000, "{} bytes", html.len());
}

#[test]
fn bad_trajectories_are_errors_that_say_why() {
    let scn = scenario();
    let empty = Trajectory::default();
    let err = replay_html(&[RunInput {
        label: "empty",
        scenario: &scn,
        trajectory: &empty,
    }])
    .expect_err("no samples");
    assert_eq!(
        err.to_string(),
        "replay of `empty`: the trajectory has no samples"
    );
    let mut traj = trajectory(&scn, 5);
    traj.samples[3].bar.position.y = f64::NAN;
    let err = replay_html(&[RunInput {
        label: "nan",
        scenario: &scn,
        trajectory: &traj,
    }])
    .expect_err("NaN");
    assert_eq!(
        err.to_string(),
        "replay of `nan`: non-finite body poses at t = 0.03 s"
    );
    let mut traj = trajectory(&scn, 5);
    traj.dof_names[0] = "x".into();
    let err = replay_html(&[RunInput {
        label: "names",
        scenario: &scn,
        trajectory: &traj,
    }])
    .expect_err("names");
    assert!(
        err.to_string()
            .starts_with("replay of `names`: trajectory joints `x,"),
        "{err}"
    );
    assert!(matches!(replay_html(&[]), Err(ReplayError::NoRuns)));
}

#[test]
fn same_input_same_bytes() {
    let scn = scenario();
    let traj = trajectory(&scn, 50);
    let input = [RunInput {
        label: "a",
        scenario: &scn,
        trajectory: &traj,
    }];
    assert_eq!(
        replay_html(&input).expect("page"),
        replay_html(&input).expect("page")
    );
}
