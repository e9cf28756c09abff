//! The rapier multibody astronaut: anatomical angles, both ball-joint models, frame conventions.
use nalgebra::{Rotation3, Vector3};
use rapier3d_f64::dynamics::{MultibodyJointSet, RigidBodySet};
use rapier_engine::astronaut::{anatomical_rotation, Rig};
use rapier_engine::BallJointModel;
use scenario::{Scenario, GROUND};

/// Round-off through a few dozen composed rotations.
const TOL_KINEMATICS: f64 = 1e-12;

fn scenario() -> Scenario {
    Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .unwrap()
}

/// A posture away from every symmetry: initial angles plus distinct offsets per dof.
fn test_posture(s: &Scenario) -> Vec<f64> {
    s.astronaut
        .initial_coordinates()
        .iter()
        .enumerate()
        .map(|(i, q)| q + 0.05 * ((i as f64) * 0.7).sin())
        .collect()
}

fn build(model: BallJointModel, q: &[f64]) -> (Rig, RigidBodySet, MultibodyJointSet) {
    let s = scenario();
    let mut bodies = RigidBodySet::new();
    let mut mbj = MultibodyJointSet::new();
    let rig = Rig::build(&s.astronaut, model, &mut bodies, &mut mbj).unwrap();
    rig.set_posture(q, &mut bodies, &mut mbj);
    (rig, bodies, mbj)
}

#[test]
fn anatomical_angles_round_trip_in_both_models() {
    let s = scenario();
    let q = test_posture(&s);
    for model in [BallJointModel::RevoluteChain, BallJointModel::Spherical] {
        let (rig, _b, mbj) = build(model, &q);
        let back = rig.anatomical_angles(rig.multibody(&mbj));
        for (i, (a, b)) in q.iter().zip(&back).enumerate() {
            assert!(
                (a - b).abs() < TOL_KINEMATICS,
                "{model:?} dof {i}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn relative_rotations_follow_the_anatomical_convention() {
    // For every joint between two segments, R_distal_in_proximal = Rx(roll) Ry(yaw) Rz(pitch),
    // whichever way the tree runs through it (inverted on the left leg).
    let s = scenario();
    let q = test_posture(&s);
    for model in [BallJointModel::RevoluteChain, BallJointModel::Spherical] {
        let (rig, bodies, _mbj) = build(model, &q);
        let a = &s.astronaut;
        for (ji, j) in a.joints.iter().enumerate() {
            if j.child == GROUND {
                continue;
            }
            let p = bodies[rig.segments[a.segment_index(&j.parent).unwrap()]].position();
            let c = bodies[rig.segments[a.segment_index(&j.child).unwrap()]].position();
            let rp = Rotation3::from(rapier_engine::convert::rot_from_rapier(p.rotation));
            let rc = Rotation3::from(rapier_engine::convert::rot_from_rapier(c.rotation));
            let off = a.dof_offset(ji);
            let expected = anatomical_rotation(j.kind, &q[off..off + j.kind.n_dof()]);
            let got = rp.transpose() * rc;
            assert!(
                (got.matrix() - expected.matrix()).norm() < TOL_KINEMATICS,
                "{model:?} {}",
                j.name
            );
            // The child's origin is the joint centre, at origin_in_parent in the parent frame.
            let pc = rapier_engine::convert::vec_from_rapier(c.translation);
            let pp = rapier_engine::convert::vec_from_rapier(p.translation);
            let expected_origin = pp + rp * j.origin_in_parent;
            assert!(
                (pc - expected_origin).norm() < TOL_KINEMATICS,
                "{model:?} {} origin",
                j.name
            );
        }
        // The left ankle centre is the world origin and the left lower leg's rotation in the
        // ground is the transpose of the ankle's anatomical rotation.
        let ll = bodies[rig.segments[a.segment_index("l_lower_leg").unwrap()]].position();
        let ankle = ll.transform_point(rapier_engine::convert::vec_to_rapier(
            &a.joint("l_ankle").unwrap().origin_in_parent,
        ));
        assert!(rapier_engine::convert::vec_from_rapier(ankle).norm() < TOL_KINEMATICS);
    }
}

#[test]
fn chain_and_spherical_place_every_segment_identically() {
    let s = scenario();
    let q = test_posture(&s);
    let (rc, bc, _) = build(BallJointModel::RevoluteChain, &q);
    let (rs, bs, _) = build(BallJointModel::Spherical, &q);
    for (hc, hs) in rc.segments.iter().zip(&rs.segments) {
        let pc = rapier_engine::convert::pose_from_rapier(bc[*hc].position());
        let ps = rapier_engine::convert::pose_from_rapier(bs[*hs].position());
        assert!((pc.to_homogeneous() - ps.to_homogeneous()).norm() < TOL_KINEMATICS);
    }
    let _ = Vector3::<f64>::zeros();
}

/// A ball joint past 90 deg of yaw: the right wrist at (10, 100, 20) deg (23 deg past its yaw
/// stop) reads back as itself in both ball models (the principal triple would be
/// (-170, 80, -160) deg), so eqs. 6-7 on the read angles are the analytic torques, stop included.
/// In the chain model the read angles are the coordinates the joint springs act on.
#[test]
fn a_wrist_past_90_deg_of_yaw_reads_back_and_gets_the_analytic_eq_6_7_torques() {
    let s = scenario();
    let a = &s.astronaut;
    let ji = a.joint_index("r_wrist").unwrap();
    let (off, j) = (a.dof_offset(ji), &a.joints[ji]);
    let x = [10f64.to_radians(), 100f64.to_radians(), 20f64.to_radians()];
    assert!(x[1] > j.limits[1].1, "yaw is past the stop");
    let mut q = a.initial_coordinates();
    q[off..off + 3].copy_from_slice(&x);
    for model in [BallJointModel::RevoluteChain, BallJointModel::Spherical] {
        let (rig, _b, mbj) = build(model, &q);
        let back = rig.anatomical_angles(rig.multibody(&mbj));
        for k in 0..3 {
            assert!(
                (back[off + k] - x[k]).abs() < TOL_KINEMATICS,
                "{model:?}: {:?}",
                &back[off..off + 3]
            );
        }
        let rates = vec![0.0; back.len()];
        let mut tau = vec![0.0; back.len()];
        task_physics::passive_torques(a, &back, &rates, &mut tau);
        for k in 0..3 {
            let (lo, hi) = j.limits[k];
            let stop = -a.k_stop * (x[k] - x[k].clamp(lo, hi));
            let expected = -j.stiffness * (x[k] - j.bias[k]) + stop;
            assert!(
                (tau[off + k] - expected).abs() < 1e-9 * expected.abs().max(1.0),
                "{model:?} dof {k}: {} vs {expected}",
                tau[off + k]
            );
        }
        assert!(tau[off + 1].abs() > 100.0, "the yaw stop engages");
    }
}
