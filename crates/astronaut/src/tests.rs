//! Unit tests of the astronaut builder: sizes, the anatomical angle convention on every joint whatever
//! the tree direction, zero-posture geometry, and agreement of the Euler-chain and quaternion models.

use crate::angles::ryp_matrix;
use crate::from_scenario::spec_from_scenario;
use crate::tree::*;
use multibody::crba::crba;
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::Workspace;
use nalgebra::{DMatrix, DVector};
use nalgebra::{Matrix3, Vector3};

/// Pure round-off of a dozen composed rotations.
const TOL_KINEMATICS: f64 = 1e-12;
/// Round-off of the CRBA on the 31-dof model (entries up to ~10 kg m^2).
const TOL_MASS_MATRIX: f64 = 1e-11;

fn scenario() -> scenario::Scenario {
    scenario::Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("the shipped asset is valid")
}

fn pseudo_random_angles(n: usize, seed: u64) -> DVector<f64> {
    let mut s = seed;
    DVector::from_fn(n, |_, _| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.4 // +-1.2 rad: away from yaw = 90 deg
    })
}

/// World rotation of a segment's anatomical frame (body frames are translated anatomical frames).
fn segment_rotation(a: &Astronaut, ws: &Workspace, seg: &str) -> Matrix3<f64> {
    ws.world_from_body[a.segment_body(seg).unwrap()].rotation
}

#[test]
fn sizes_match_the_paper() {
    let scn = scenario();
    let e = Astronaut::from_scenario(&scn, BallJoints::EulerChain, false).unwrap();
    let qm = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).unwrap();
    let full = Astronaut::from_scenario(&scn, BallJoints::Quaternion, true).unwrap();
    assert_eq!(e.model.nv, 31);
    assert_eq!(e.model.nq, 31);
    assert_eq!(qm.model.nv, 31);
    assert_eq!(qm.model.nq, 31 + 9, "nine ball joints, one extra q each");
    assert_eq!(full.model.nv, 43);
    assert_eq!(e.angle_names, scn.astronaut.dof_names());
    assert_eq!(
        e.model.q_names,
        scn.astronaut.dof_names(),
        "Euler q are the anatomical angles"
    );
}

#[test]
fn joint_angles_are_anatomical_whatever_the_tree_direction() {
    let scn = scenario();
    for balls in [BallJoints::EulerChain, BallJoints::Quaternion] {
        let a = Astronaut::from_scenario(&scn, balls, false).unwrap();
        let mut ws = Workspace::new(&a.model);
        let angles = pseudo_random_angles(31, 11);
        forward_kinematics(&a.model, &mut ws, &a.q_from_angles(&angles));
        for (ji, j) in scn.astronaut.joints.iter().enumerate() {
            let off = scn.astronaut.dof_offset(ji);
            let rel = match j.kind {
                scenario::JointKind::Ball => {
                    ryp_matrix(angles[off], angles[off + 1], angles[off + 2])
                }
                scenario::JointKind::Hinge => ryp_matrix(0.0, 0.0, angles[off]),
            };
            let prox = segment_rotation(&a, &ws, &j.parent);
            let dist = if j.child == scenario::GROUND {
                if j.name.starts_with("l_") {
                    Matrix3::identity() // the left boot is the world frame
                } else {
                    frame_placement(&a.model, &ws, a.frames.right_boot).rotation
                }
            } else {
                segment_rotation(&a, &ws, &j.child)
            };
            let err = (prox * rel - dist).norm();
            assert!(
                err < TOL_KINEMATICS,
                "{balls:?} {}: R_distal != R_proximal R(angles), err {err:e}",
                j.name
            );
        }
    }
}

#[test]
fn zero_posture_places_joints_by_summing_offsets() {
    // In the zero posture every segment frame is parallel to the world, so each joint centre is the sum
    // of the offsets along the anatomical chain from the left ankle (the world origin).
    let scn = scenario();
    let ast = &scn.astronaut;
    // Position of each segment origin, found by walking the anatomical joints from the left ankle.
    let mut origin: std::collections::HashMap<String, Vector3<f64>> = Default::default();
    let l_ankle = ast.joint("l_ankle").unwrap();
    origin.insert(l_ankle.parent.clone(), -l_ankle.origin_in_parent);
    for _ in 0..ast.joints.len() {
        for j in &ast.joints {
            if j.child == scenario::GROUND {
                continue;
            }
            if let Some(p) = origin.get(&j.parent).copied() {
                origin
                    .entry(j.child.clone())
                    .or_insert(p + j.origin_in_parent);
            } else if let Some(c) = origin.get(&j.child).copied() {
                origin.insert(j.parent.clone(), c - j.origin_in_parent);
            }
        }
    }
    let r_ankle = ast.joint("r_ankle").unwrap();
    let right_boot = origin[&r_ankle.parent] + r_ankle.origin_in_parent;
    let l_palm = origin["l_hand"] + ast.palm_in_hand;
    let r_palm = origin["r_hand"] + ast.palm_in_hand;
    for balls in [BallJoints::EulerChain, BallJoints::Quaternion] {
        let a = Astronaut::from_scenario(&scn, balls, false).unwrap();
        let mut ws = Workspace::new(&a.model);
        forward_kinematics(&a.model, &mut ws, &a.model.neutral());
        let check = |f: usize, want: &Vector3<f64>, what: &str| {
            let got = frame_placement(&a.model, &ws, f).translation;
            assert!(
                (got - want).norm() < TOL_KINEMATICS,
                "{balls:?} {what}: {got:?} vs {want:?}"
            );
        };
        check(a.frames.right_boot, &right_boot, "right boot");
        check(a.frames.left_palm, &l_palm, "left palm");
        check(a.frames.right_palm, &r_palm, "right palm");
        for (name, body) in &a.segments {
            let seg_origin = ws.world_from_body[*body]
                .compose(
                    &a.body_from_segment
                        .iter()
                        .find(|(n, _)| n == name)
                        .unwrap()
                        .1,
                )
                .translation;
            assert!(
                (seg_origin - origin[name]).norm() < TOL_KINEMATICS,
                "{balls:?} segment {name}"
            );
        }
    }
}

#[test]
fn euler_and_quaternion_models_agree() {
    let scn = scenario();
    let e = Astronaut::from_scenario(&scn, BallJoints::EulerChain, false).unwrap();
    let qm = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).unwrap();
    let (mut we, mut wq) = (Workspace::new(&e.model), Workspace::new(&qm.model));
    let angles = pseudo_random_angles(31, 5);
    let q_e = e.q_from_angles(&angles);
    let q_q = qm.q_from_angles(&angles);
    let back = qm.angles_from_q(&q_q);
    assert!(
        (back - &angles).norm() < TOL_KINEMATICS,
        "angles survive the quaternion round trip"
    );
    forward_kinematics(&e.model, &mut we, &q_e);
    forward_kinematics(&qm.model, &mut wq, &q_q);
    for f in [e.frames.left_palm, e.frames.right_palm, e.frames.right_boot] {
        let (te, tq) = (
            frame_placement(&e.model, &we, f),
            frame_placement(&qm.model, &wq, f),
        );
        assert!((te.translation - tq.translation).norm() < TOL_KINEMATICS);
        assert!((te.rotation - tq.rotation).norm() < TOL_KINEMATICS);
    }
    // Same kinetic energy for every angle rate: M_euler = Eᵀ M_quat E, E = d v_quat / d angle rates.
    let mut big_e = DMatrix::zeros(31, 31);
    for k in 0..31 {
        let mut r = DVector::zeros(31);
        r[k] = 1.0;
        big_e.set_column(k, &qm.v_from_angle_rates(&angles, &r));
    }
    let m_e = crba(&e.model, &mut we, &q_e).clone();
    let m_q = crba(&qm.model, &mut wq, &q_q).clone();
    let err = (&m_e - big_e.transpose() * m_q * &big_e).norm();
    assert!(
        err < TOL_MASS_MATRIX * m_e.norm(),
        "M_euler vs Eᵀ M_quat E: {err:e}"
    );
}

#[test]
fn total_mass_is_the_sum_of_table_1() {
    let scn = scenario();
    let a = Astronaut::from_scenario(&scn, BallJoints::Quaternion, true).unwrap();
    let want =
        scn.astronaut.mass() + scn.satellite.mass + scn.bar.mass + scn.astronaut.right_foot.mass;
    assert!((a.model.total_mass() - want).abs() < 1e-12 * want);
}

#[test]
fn initial_posture_extension_is_within_reach() {
    // e = |palm midpoint - shoulder midpoint| in the initial posture; the paper's reach R (eq. 4) bounds
    // it from above. Printed for the README (the paper quotes 0.51 m).
    let scn = scenario();
    let a = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).unwrap();
    let mut ws = Workspace::new(&a.model);
    forward_kinematics(&a.model, &mut ws, &a.q_from_angles(&a.initial_angles()));
    let l = frame_placement(&a.model, &ws, a.frames.left_palm).translation;
    let r = frame_placement(&a.model, &ws, a.frames.right_palm).translation;
    let e = ((l + r) * 0.5 - a.shoulder_midpoint(&ws)).norm();
    let boot = frame_placement(&a.model, &ws, a.frames.right_boot).translation;
    println!("initial extension e = {e:.4} m; palms {l:?} {r:?}; right boot {boot:?}");
    assert!(
        e > 0.0 && e < scn.hand.reach,
        "e = {e} m, reach {} m",
        scn.hand.reach
    );
}

#[test]
fn bad_specs_are_errors_naming_the_problem() {
    let scn = scenario();
    let mut spec = spec_from_scenario(&scn, false);
    spec.joints[7].proximal = Some("torsoo".into());
    let err = Astronaut::build(&spec, BallJoints::Quaternion).unwrap_err();
    assert_eq!(
        err.to_string(),
        "scenario astronaut: unknown segment `torsoo`"
    );
    let mut spec = spec_from_scenario(&scn, false);
    spec.joints[1].initial = vec![0.0, 0.0];
    let err = Astronaut::build(&spec, BallJoints::EulerChain).unwrap_err();
    assert_eq!(
        err.to_string(),
        "scenario astronaut: joint `l_knee`: 2 initial angles, expected 1"
    );
}

/// Condition number (2-norm) of a symmetric positive definite matrix.
fn spd_condition(m: &DMatrix<f64>) -> f64 {
    let e = m.clone().symmetric_eigen().eigenvalues;
    e.max() / e.min()
}

#[test]
fn open_tree_mass_matrix_is_well_conditioned_with_a_real_foot() {
    // The right foot is a 1.17 kg segment (de Leva 1996 estimate). With the former 10 g,
    // 1e-5 kg m^2 regulariser cond(M) was 3.2e7 at the zero posture (Pinocchio on the same tree);
    // with the foot it is 4.2e5 there. The bound leaves room for other postures, not for a foot
    // hundreds of times lighter than the shank.
    const MAX_CONDITION: f64 = 2e6;
    let scn = scenario();
    let a = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).unwrap();
    let mut ws = Workspace::new(&a.model);
    let n = a.n_angles();
    let postures = [
        ("initial", a.initial_angles()),
        ("zero", DVector::zeros(n)),
        (
            "alternating 0.6 rad",
            DVector::from_fn(n, |i, _| if i % 2 == 0 { 0.6 } else { -0.6 }),
        ),
    ];
    for (label, angles) in postures {
        let m = crba(&a.model, &mut ws, &a.q_from_angles(&angles)).clone();
        let c = spd_condition(&m);
        println!("cond(M) at the {label} posture: {c:.3e}");
        assert!(c < MAX_CONDITION, "{label} posture: cond(M) = {c:e}");
    }
}

/// Forward dynamics past 90 deg of yaw is correct on the Euler chain (it equals the quaternion
/// model's, mapped by `E`), and at yaw = 90 deg it is an error naming the joint, not a panic.
#[test]
fn euler_chain_forward_dynamics_past_and_at_gimbal_lock() {
    // Two ABA passes on differently parametrised models, accelerations of ~1e3 rad/s^2.
    const TOL_ACCEL: f64 = 1e-9;
    let scn = scenario();
    let e = Astronaut::from_scenario(&scn, BallJoints::EulerChain, false).unwrap();
    let qm = Astronaut::from_scenario(&scn, BallJoints::Quaternion, false).unwrap();
    let wrist = e.joints.iter().find(|j| j.name == "r_wrist").unwrap();
    let mut angles = e.initial_angles();
    for (k, x) in [10.0f64, 100.0, 20.0].iter().enumerate() {
        angles[wrist.idx_angle + k] = x.to_radians();
    }
    let zero = DVector::zeros(31);
    let tau_q = DVector::from_fn(31, |i, _| ((i as f64) * 0.37).sin());
    // The same generalised force in Euler coordinates: tau_e = E^T tau_q (equal power).
    let tau_e = qm.angle_torques(&angles, &tau_q);
    let mut we = Workspace::new(&e.model);
    let mut wq = Workspace::new(&qm.model);
    let qdd_e = e
        .forward_dynamics(&mut we, &e.q_from_angles(&angles), &zero, &tau_e, None)
        .expect("yaw 100 deg is no gimbal lock")
        .clone();
    let a_q = qm
        .forward_dynamics(&mut wq, &qm.q_from_angles(&angles), &zero, &tau_q, None)
        .expect("quaternion balls")
        .clone();
    let mapped = qm.a_from_angle_accels(&angles, &zero, &qdd_e);
    let scale = a_q.amax();
    assert!(scale > 1.0, "{scale}");
    assert!(
        (&mapped - &a_q).amax() < TOL_ACCEL * scale,
        "{}",
        (&mapped - &a_q).amax()
    );
    angles[wrist.idx_angle + 1] = std::f64::consts::FRAC_PI_2;
    let err = e
        .forward_dynamics(&mut we, &e.q_from_angles(&angles), &zero, &tau_e, None)
        .unwrap_err();
    assert!(
        matches!(&err, crate::AstronautError::GimbalLock { joint, .. } if joint == "r_wrist"),
        "{err}"
    );
    assert!(
        err.to_string().contains("`r_wrist`: yaw 90.00 deg"),
        "{err}"
    );
    // The quaternion model has no such posture.
    assert!(qm
        .forward_dynamics(&mut wq, &qm.q_from_angles(&angles), &zero, &tau_q, None)
        .is_ok());
}

/// The generic solver at the same gimbal lock: an error naming the body, not 1e34 rad/s^2 of
/// round-off (what ABA returned there before it compared the joint inertia with its scale).
#[test]
fn try_aba_reports_an_euler_chain_at_gimbal_lock() {
    let scn = scenario();
    let e = Astronaut::from_scenario(&scn, BallJoints::EulerChain, false).unwrap();
    let wrist = e.joints.iter().find(|j| j.name == "r_wrist").unwrap();
    let mut angles = e.initial_angles();
    angles[wrist.idx_angle + 1] = std::f64::consts::FRAC_PI_2;
    let zero = DVector::zeros(31);
    let tau = DVector::from_fn(31, |i, _| ((i as f64) * 0.37).sin());
    let mut ws = Workspace::new(&e.model);
    let err = multibody::aba::try_aba(
        &e.model,
        &mut ws,
        &e.q_from_angles(&angles),
        &zero,
        &tau,
        None,
    )
    .unwrap_err();
    assert!(err.to_string().contains("r_wrist"), "{err}");
}
