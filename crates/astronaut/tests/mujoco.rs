//! Cross-check of the exported MJCF against our Euler-chain model: MuJoCo's mass matrix, inverse dynamics
//! and site positions (made by `crates/astronaut/golden/make_mujoco_golden.py` from the committed
//! `golden/astronaut.xml`) agree with CRBA, RNEA and frame placements; and the export reproduces that
//! committed file byte for byte, so the cross-check covers what `sandbox export mjcf` writes today.

use astronaut::{Astronaut, BallJoints};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{crba::crba, rnea::rnea, Workspace};
use nalgebra::{DMatrix, DVector, Vector3};
use serde_json::Value;

/// Two double-precision implementations; MuJoCo diagonalises the torso inertia (round-off ~1e-15).
const TOL_MUJOCO: f64 = 1e-9;

fn scenario() -> scenario::Scenario {
    scenario::Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("the shipped asset is valid")
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn export_matches_the_committed_mjcf() {
    let a = Astronaut::from_scenario(&scenario(), BallJoints::Quaternion, false).unwrap();
    let xml = astronaut::astronaut_mjcf(&a).unwrap();
    assert_eq!(
        xml,
        include_str!("../golden/astronaut.xml"),
        "regenerate golden/astronaut.xml and mujoco.json"
    );
}

#[test]
fn euler_model_matches_mujoco() {
    let g: Value = serde_json::from_str(include_str!("../golden/mujoco.json")).unwrap();
    let a = Astronaut::from_scenario(&scenario(), BallJoints::EulerChain, false).unwrap();
    let m = &a.model;
    let names: Vec<String> = g["dof_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap().to_string())
        .collect();
    // perm[k] = our index of MuJoCo dof k.
    let perm: Vec<usize> = names.iter().map(|n| m.v_index(n).unwrap()).collect();
    let mut ws = Workspace::new(m);
    let mut worst: f64 = 0.0;
    for (k, s) in g["states"].as_array().unwrap().iter().enumerate() {
        let (qm, vm, am) = (nums(&s["q"]), nums(&s["v"]), nums(&s["a"]));
        let mut q = DVector::zeros(m.nq);
        let mut v = DVector::zeros(m.nv);
        let mut acc = DVector::zeros(m.nv);
        for (j, &p) in perm.iter().enumerate() {
            q[p] = qm[j];
            v[p] = vm[j];
            acc[p] = am[j];
        }
        let tau = rnea(m, &mut ws, &q, &v, &acc, None).clone();
        let inv = DVector::from_vec(nums(&s["inverse"]));
        let ours = DVector::from_iterator(m.nv, perm.iter().map(|&p| tau[p]));
        let err = (&ours - &inv).norm() / inv.norm();
        assert!(
            err < TOL_MUJOCO,
            "state {k} inverse dynamics: relative error {err:e}"
        );
        worst = worst.max(err);
        let mm = crba(m, &mut ws, &q).clone();
        let rows: Vec<Vec<f64>> = s["mass_matrix"]
            .as_array()
            .unwrap()
            .iter()
            .map(nums)
            .collect();
        let mj = DMatrix::from_fn(m.nv, m.nv, |r, c| rows[r][c]);
        let ours = DMatrix::from_fn(m.nv, m.nv, |r, c| mm[(perm[r], perm[c])]);
        let err = (&ours - &mj).norm() / mj.norm();
        assert!(
            err < TOL_MUJOCO,
            "state {k} mass matrix: relative error {err:e}"
        );
        worst = worst.max(err);
        forward_kinematics(m, &mut ws, &q);
        for (site, p) in s["sites"].as_object().unwrap() {
            let p = nums(p);
            let want = Vector3::new(p[0], p[1], p[2]);
            let ours = if site == "left_boot" {
                Vector3::zeros() // the world origin
            } else {
                frame_placement(m, &ws, m.frame_index(site).unwrap()).translation
            };
            assert!((ours - want).norm() < TOL_MUJOCO, "state {k} site {site}");
        }
    }
    println!("MuJoCo cross-check: worst relative error {worst:e}");
}
