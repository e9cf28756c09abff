//! Agreement with Pinocchio 4 on the STS-49 astronaut: RNEA with external forces, CRBA, ABA, palm and
//! boot placements and Jacobians at seeded random states. The vectors were made by
//! `crates/astronaut/golden/make_golden.py`, which builds the model independently from the raw asset.

use astronaut::{Astronaut, BallJoints};
use multibody::jacobian::{frame_jacobian, Jacobian};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{aba::aba, crba::crba, rnea::rnea};
use multibody::{SpatialForce, Workspace};
use nalgebra::{DMatrix, DVector, Vector3};
use serde_json::Value;

/// The bound: two independent double-precision implementations agree to round-off, far below.
const TOL_GOLDEN: f64 = 1e-9;

fn scenario() -> scenario::Scenario {
    scenario::Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("the shipped asset is valid")
}

fn vec_of(v: &Value) -> DVector<f64> {
    DVector::from_iterator(
        v.as_array().expect("array").len(),
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().expect("number")),
    )
}

fn mat_of(v: &Value) -> DMatrix<f64> {
    let rows: Vec<DVector<f64>> = v.as_array().expect("rows").iter().map(vec_of).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |r, c| rows[r][c])
}

#[track_caller]
fn check_rel(what: &str, got: &DMatrix<f64>, want: &DMatrix<f64>) -> f64 {
    let err = (got - want).norm() / want.norm().max(1.0);
    assert!(err < TOL_GOLDEN, "{what}: relative error {err:e}");
    err
}

fn check_file(text: &str, balls: BallJoints, free: bool) {
    let golden: Value = serde_json::from_str(text).expect("golden json");
    let a = Astronaut::from_scenario(&scenario(), balls, free).unwrap();
    let model = &a.model;
    assert_eq!(golden["nq"].as_u64().unwrap() as usize, model.nq);
    assert_eq!(golden["nv"].as_u64().unwrap() as usize, model.nv);
    let mut ws = Workspace::new(model);
    let states = golden["states"].as_array().unwrap();
    let mut worst: f64 = 0.0;
    assert!(!states.is_empty());
    for (k, s) in states.iter().enumerate() {
        let (q, v, acc, tau_in) = (
            vec_of(&s["q"]),
            vec_of(&s["v"]),
            vec_of(&s["a"]),
            vec_of(&s["tau_in"]),
        );
        let mut fext = vec![SpatialForce::zero(); model.n_bodies()];
        for (seg, f) in s["fext"].as_object().unwrap() {
            let f = vec_of(f);
            fext[a.segment_body(seg).unwrap()] = SpatialForce::new(
                Vector3::new(f[0], f[1], f[2]),
                Vector3::new(f[3], f[4], f[5]),
            );
        }
        let tau = rnea(model, &mut ws, &q, &v, &acc, Some(&fext)).clone();
        let want = vec_of(&s["rnea"]);
        let err = (&tau - &want).norm() / want.norm().max(1.0);
        assert!(err < TOL_GOLDEN, "state {k} rnea: relative error {err:e}");
        worst = worst.max(err);
        let m = crba(model, &mut ws, &q).clone();
        worst = worst.max(check_rel(
            &format!("state {k} crba"),
            &m,
            &mat_of(&s["crba"]),
        ));
        let ddq = aba(model, &mut ws, &q, &v, &tau_in, Some(&fext)).clone();
        let want = vec_of(&s["aba"]);
        let err = (&ddq - &want).norm() / want.norm().max(1.0);
        assert!(err < TOL_GOLDEN, "state {k} aba: relative error {err:e}");
        worst = worst.max(err);
        forward_kinematics(model, &mut ws, &q);
        let mut jac = Jacobian::zeros(model.nv);
        for (name, f) in s["frames"].as_object().unwrap() {
            let id = model.frame_index(name).unwrap();
            let t = frame_placement(model, &ws, id);
            let tw = vec_of(&f["translation"]);
            assert!(
                (t.translation - Vector3::new(tw[0], tw[1], tw[2])).norm() < TOL_GOLDEN,
                "state {k} {name} position"
            );
            let rw = mat_of(&f["rotation"]);
            let r = DMatrix::from_column_slice(3, 3, t.rotation.as_slice());
            check_rel(&format!("state {k} {name} rotation"), &r, &rw);
            frame_jacobian(model, &ws, id, &mut jac);
            let j = DMatrix::from_column_slice(6, model.nv, jac.as_slice());
            worst = worst.max(check_rel(
                &format!("state {k} {name} jacobian"),
                &j,
                &mat_of(&f["jacobian"]),
            ));
        }
    }
    println!("{balls:?} free={free}: worst relative error {worst:e}");
}

#[test]
fn astronaut_euler_chain_matches_pinocchio() {
    check_file(
        include_str!("../golden/astronaut_euler.json"),
        BallJoints::EulerChain,
        false,
    );
}

#[test]
fn astronaut_quaternion_matches_pinocchio() {
    check_file(
        include_str!("../golden/astronaut_quaternion.json"),
        BallJoints::Quaternion,
        false,
    );
}

#[test]
fn system_43_quaternion_matches_pinocchio() {
    check_file(
        include_str!("../golden/system_43_quaternion.json"),
        BallJoints::Quaternion,
        true,
    );
}

#[test]
fn system_43_euler_matches_pinocchio() {
    check_file(
        include_str!("../golden/system_43_euler.json"),
        BallJoints::EulerChain,
        true,
    );
}
