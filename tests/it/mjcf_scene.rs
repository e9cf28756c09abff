//! The exported capture scene (`sandbox export mjcf --scene`) against MuJoCo: the export reproduces
//! the committed `crates/astronaut/golden/scene.xml` and `scene.joints.json` byte for byte, and
//! MuJoCo's mass matrix, bias forces and passive forces on that file (written by
//! `scripts/mjcf/check_scene.py` into `mujoco_scene.json`) agree with our CRBA, RNEA and eq. 6
//! torques on the 43-dof Euler-chain system, through the coordinate map of the export.

use astronaut::{Astronaut, BallJoints, SceneState};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{crba::crba, rnea::rnea, Workspace};
use nalgebra::{DMatrix, DVector, Matrix3, Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;

/// Two double-precision implementations of the same dynamics (round-off ~1e-15, MuJoCo
/// diagonalises the torso inertia).
const TOL_MUJOCO: f64 = 1e-9;
/// The keyframe's welds: the dynamic coupling's assembly projects to ~1e-12 m.
const TOL_WELD: f64 = 1e-9;

fn scenario() -> scenario::Scenario {
    scenario::Scenario::from_json_str(include_str!("../../assets/sts49.json"), "assets/sts49.json")
        .expect("the shipped asset is valid")
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn index(v: &Value, key: &str) -> usize {
    v[key].as_u64().expect("index") as usize
}

/// What `sandbox export mjcf --scene` writes.
fn export() -> astronaut::SceneMjcf {
    let scn = scenario();
    let a = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).expect("astronaut");
    let init = reference_engine::dynamic::initial_configuration(&scn).expect("assembly");
    let state = SceneState {
        angles: init.angles,
        bar_position: init.bar_position,
        bar_velocity: init.bar_velocity,
        satellite_position: init.satellite_position,
        satellite_velocity: init.satellite_velocity,
        satellite_omega_body: init.satellite_omega_body,
    };
    astronaut::scene_mjcf(&scn, &a, &state).expect("scene")
}

#[test]
fn scene_export_matches_the_committed_files() {
    let scene = export();
    assert_eq!(
        scene.xml,
        include_str!("../../crates/astronaut/golden/scene.xml"),
        "regenerate with scripts/mjcf/run.sh"
    );
    assert_eq!(
        scene.joint_map,
        include_str!("../../crates/astronaut/golden/scene.joints.json"),
        "regenerate with scripts/mjcf/run.sh"
    );
}

#[test]
fn scene_keyframe_holds_the_welds() {
    let scn = scenario();
    let g: Value = serde_json::from_str(include_str!(
        "../../crates/astronaut/golden/mujoco_scene.json"
    ))
    .expect("golden");
    let residual = g["weld_residual_at_keyframe"].as_f64().expect("residual");
    assert!(residual < TOL_WELD, "MuJoCo weld residual {residual:e}");
    assert_eq!(g["warnings_after_1s"], serde_json::json!({}));
    // Our own kinematics at the keyframe: the palms are on the wheel rim.
    let a = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).expect("astronaut");
    let init = reference_engine::dynamic::initial_configuration(&scn).expect("assembly");
    let mut ws = Workspace::new(&a.model);
    forward_kinematics(&a.model, &mut ws, &a.q_from_angles(&init.angles));
    for (frame, side) in [
        (a.frames.left_palm, scenario::Side::Left),
        (a.frames.right_palm, scenario::Side::Right),
    ] {
        let palm = frame_placement(&a.model, &ws, frame).translation;
        let rim = init.bar_position + scn.bar.palm_body(side);
        assert!(
            (palm - rim).norm() < TOL_WELD,
            "{side:?} palm {palm} rim {rim}"
        );
    }
}

#[test]
fn scene_dynamics_match_mujoco() {
    let scn = scenario();
    let g: Value = serde_json::from_str(include_str!(
        "../../crates/astronaut/golden/mujoco_scene.json"
    ))
    .expect("golden");
    let map: Value = serde_json::from_str(include_str!(
        "../../crates/astronaut/golden/scene.joints.json"
    ))
    .expect("map");
    let a = Astronaut::from_scenario(&scn, BallJoints::EulerChain, true).expect("43 dof");
    let m = &a.model;
    let nv_mj = index(&map, "nv");
    assert_eq!((nv_mj, m.nv), (43, 43));
    let joints = map["joints"].as_object().expect("joints");
    assert_eq!(joints.len(), 31);
    let mut ws = Workspace::new(m);
    let mut worst: f64 = 0.0;
    let states = g["states"].as_array().expect("states");
    assert!(states.len() >= 2, "the keyframe and random states");
    for (k, s) in states.iter().enumerate() {
        let (qpos, qvel) = (nums(&s["qpos"]), nums(&s["qvel"]));
        let mut q = DVector::zeros(m.nq);
        let mut v = DVector::zeros(m.nv);
        // v_mujoco = T v_ours.
        let mut t = DMatrix::zeros(nv_mj, m.nv);
        for (name, e) in joints {
            let (iq, iv) = (index(e, "qpos"), index(e, "qvel"));
            let ours = m.v_index(name).expect("hinge of ours");
            q[ours] = qpos[iq];
            v[ours] = qvel[iv];
            t[(iv, ours)] = 1.0;
        }
        for (name, e) in map["free_joints"].as_object().expect("free joints") {
            let (iq, iv) = (index(e, "qpos"), index(e, "qvel"));
            let body = &m.bodies[a.free_body(name).expect("free body")];
            let rot = UnitQuaternion::from_quaternion(Quaternion::new(
                qpos[iq + 3],
                qpos[iq + 4],
                qpos[iq + 5],
                qpos[iq + 6],
            ));
            let c = rot.quaternion();
            // Ours: position, then (x, y, z, w).
            let ours_q = [qpos[iq], qpos[iq + 1], qpos[iq + 2], c.i, c.j, c.k, c.w];
            q.as_mut_slice()[body.idx_q..body.idx_q + 7].copy_from_slice(&ours_q);
            let r: Matrix3<f64> = rot.to_rotation_matrix().into_inner();
            let lin_world = Vector3::new(qvel[iv], qvel[iv + 1], qvel[iv + 2]);
            // With the linear velocity zero the map has no rate term (T' v = (R (w x v_body), 0)).
            assert_eq!(lin_world, Vector3::zeros(), "state {k}: {name} moves");
            let lin_body = r.transpose() * lin_world;
            for i in 0..3 {
                v[body.idx_v + i] = qvel[iv + 3 + i];
                v[body.idx_v + 3 + i] = lin_body[i];
                t[(iv + 3 + i, body.idx_v + i)] = 1.0;
                for j in 0..3 {
                    t[(iv + i, body.idx_v + 3 + j)] = r[(i, j)];
                }
            }
        }
        let rows: Vec<Vec<f64>> = s["mass_matrix"]
            .as_array()
            .expect("rows")
            .iter()
            .map(nums)
            .collect();
        let m_mj = DMatrix::from_fn(nv_mj, nv_mj, |r, c| rows[r][c]);
        let m_ours = crba(m, &mut ws, &q).clone();
        let want = t.transpose() * &m_mj * &t;
        let err = (&m_ours - &want).norm() / want.norm();
        assert!(
            err < TOL_MUJOCO,
            "state {k} mass matrix: relative error {err:e}"
        );
        worst = worst.max(err);
        let bias_mj = DVector::from_vec(nums(&s["bias"]));
        let bias = rnea(m, &mut ws, &q, &v, &DVector::zeros(m.nv), None).clone();
        let want = t.transpose() * bias_mj;
        // The keyframe's bias is all but zero (astronaut at rest, satellite spinning about a
        // principal axis): compare against the mass matrix's scale there.
        let scale = want.norm().max(1e-6 * m_ours.norm());
        let err = (&bias - &want).norm() / scale;
        assert!(
            err < TOL_MUJOCO,
            "state {k} bias forces: relative error {err:e}"
        );
        worst = worst.max(err);
        // Eq. 6 springs and dampers on the hinges (the anatomical angles themselves).
        let passive = nums(&s["passive"]);
        for j in &scn.astronaut.joints {
            for (d, dof) in j.kind.dof_names().iter().enumerate() {
                let name = format!("{}.{dof}", j.name);
                let e = &joints[&name];
                let (iq, iv) = (index(e, "qpos"), index(e, "qvel"));
                let ours =
                    task_physics::pd_torque(j.stiffness, j.damping, qpos[iq], j.bias[d], qvel[iv]);
                let err = (ours - passive[iv]).abs() / (1.0 + ours.abs());
                assert!(
                    err < TOL_MUJOCO,
                    "state {k} {name}: passive {ours} vs {}",
                    passive[iv]
                );
            }
        }
    }
    println!("MuJoCo scene cross-check: worst relative error {worst:e}");
}
