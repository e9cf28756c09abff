//! Tests of the inverse-dynamics pass: analytic static loads (`-Jᵀ F`), optimality and equilibrium of the
//! loop resolution (static and moving), Euler-chain vs quaternion agreement, the finite differences and
//! the CSV errors.

use super::*;
use multibody::jacobian::{frame_jacobian, Jacobian};
use multibody::kinematics::forward_kinematics;
use multibody::SpatialForce;
use nalgebra::{DVector, Vector3};

/// Round-off of RNEA and a 6x6 solve on O(10 N m) torques.
const TOL_TORQUE: f64 = 1e-9;
/// Central differences of momentum with h = 1e-5 s on a smooth motion: O(h^2) truncation.
const TOL_MOMENTUM_RATE: f64 = 1e-6;

fn scenario() -> scenario::Scenario {
    scenario::Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("the shipped asset is valid")
}

/// A smooth motion about the initial posture: angle k = initial + 0.2 sin(w_k t + phi_k), with exact
/// rates and accelerations.
fn motion_at(scn: &scenario::Scenario, t: f64) -> (DVector<f64>, DVector<f64>, DVector<f64>) {
    let q0 = DVector::from_vec(scn.astronaut.initial_coordinates());
    let n = q0.len();
    let mut q = q0.clone();
    let mut qd = DVector::zeros(n);
    let mut qdd = DVector::zeros(n);
    for k in 0..n {
        let w = 1.0 + 0.37 * k as f64;
        let phi = 0.5 * k as f64;
        q[k] += 0.2 * (w * t + phi).sin();
        qd[k] = 0.2 * w * (w * t + phi).cos();
        qdd[k] = -0.2 * w * w * (w * t + phi).sin();
    }
    (q, qd, qdd)
}

fn loads() -> [Vector3<f64>; 2] {
    [Vector3::new(-7.0, 1.5, 2.0), Vector3::new(-6.0, -2.5, -1.0)]
}

fn wrench_about_origin(w: &SpatialForce, point: &Vector3<f64>) -> SpatialForce {
    SpatialForce::new(w.angular + point.cross(&w.linear), w.linear)
}

#[test]
fn static_palm_loads_give_minus_jacobian_transpose_forces() {
    let scn = scenario();
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let q = DVector::from_vec(scn.astronaut.initial_coordinates());
    let zero = DVector::zeros(q.len());
    let f = loads();
    let s = id
        .solve(0.0, &q, &zero, &zero, Some(&f), Mode::Clamped)
        .unwrap();
    // Analytic: at rest without gravity, tau = -(J_lᵀ [0; F_l] + J_rᵀ [0; F_r] + J_bootᵀ W).
    let a = &id.astronaut;
    let m = &a.model;
    let mut ws = multibody::Workspace::new(m);
    forward_kinematics(m, &mut ws, &q);
    let mut j = Jacobian::zeros(m.nv);
    let mut expected = DVector::zeros(m.nv);
    for (frame, w) in [
        (
            a.frames.left_palm,
            SpatialForce::new(Vector3::zeros(), f[0]),
        ),
        (
            a.frames.right_palm,
            SpatialForce::new(Vector3::zeros(), f[1]),
        ),
        (a.frames.right_boot, s.right_boot),
    ] {
        frame_jacobian(m, &ws, frame, &mut j);
        let jt_w: DVector<f64> = j.transpose() * w.to_vector();
        expected -= jt_w;
    }
    let err = (&s.tau - &expected).norm();
    assert!(
        err < TOL_TORQUE * (1.0 + expected.norm()),
        "tau vs -Jᵀ F: {err:e}"
    );
    // Optimality of the loop resolution: J_boot K⁻¹ tau = 0.
    frame_jacobian(m, &ws, a.frames.right_boot, &mut j);
    let weighted = DVector::from_fn(m.nv, |k, _| s.tau[k] * id.weights[k]);
    let grad = &j * weighted;
    assert!(
        grad.norm() < TOL_TORQUE * (1.0 + s.tau.norm()),
        "not the weighted minimum: {grad:?}"
    );
    // Static equilibrium of the whole astronaut: boots + palms balance (no gravity, at rest).
    let p_boot = multibody::kinematics::frame_placement(m, &ws, a.frames.right_boot).translation;
    let mut total = s.left_boot + wrench_about_origin(&s.right_boot, &p_boot);
    for (frame, force) in [(a.frames.left_palm, f[0]), (a.frames.right_palm, f[1])] {
        let p = multibody::kinematics::frame_placement(m, &ws, frame).translation;
        total += SpatialForce::from_force_at_point(force, p);
    }
    assert!(
        total.to_vector().norm() < TOL_TORQUE * 100.0,
        "unbalanced: {total:?}"
    );
    // The loads are carried: the legs see torques of the order of |F| x lever arm, not zero.
    assert!(s.tau.amax() > 1.0);
}

#[test]
fn loop_resolution_balances_the_momentum_rate_in_motion() {
    let scn = scenario();
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let t = 0.3;
    let (q, qd, qdd) = motion_at(&scn, t);
    let f = loads();
    let s = id.solve(t, &q, &qd, &qdd, Some(&f), Mode::Clamped).unwrap();
    let a = id.astronaut.clone();
    let m = &a.model;
    let mut ws = multibody::Workspace::new(m);
    let h = 1e-5;
    let momentum = |tt: f64, ws: &mut multibody::Workspace| {
        let (q, qd, _) = motion_at(&scn, tt);
        multibody::momentum::momentum(m, ws, &a.q_from_angles(&q), &a.v_from_angle_rates(&q, &qd))
    };
    let dh = (momentum(t + h, &mut ws) - momentum(t - h, &mut ws)).to_vector() / (2.0 * h);
    forward_kinematics(m, &mut ws, &a.q_from_angles(&q));
    let p_boot = multibody::kinematics::frame_placement(m, &ws, a.frames.right_boot).translation;
    let mut total = s.left_boot + wrench_about_origin(&s.right_boot, &p_boot);
    for (frame, force) in [(a.frames.left_palm, f[0]), (a.frames.right_palm, f[1])] {
        let p = multibody::kinematics::frame_placement(m, &ws, frame).translation;
        total += SpatialForce::from_force_at_point(force, p);
    }
    let err = (total.to_vector() - dh).norm();
    assert!(
        err < TOL_MOMENTUM_RATE * (1.0 + dh.norm()),
        "external wrench vs dh/dt: {err:e}"
    );
}

#[test]
fn euler_chain_and_quaternion_models_give_the_same_torques() {
    let scn = scenario();
    let mut e = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let mut qm = InverseDynamics::new(&scn, astronaut::BallJoints::Quaternion).unwrap();
    for (k, t) in [0.0, 0.25, 0.9].into_iter().enumerate() {
        let (q, qd, qdd) = motion_at(&scn, t);
        for mode in [Mode::Clamped, Mode::OpenTree] {
            let f = loads();
            let se = e.solve(t, &q, &qd, &qdd, Some(&f), mode).unwrap();
            let sq = qm.solve(t, &q, &qd, &qdd, Some(&f), mode).unwrap();
            let err = (&se.tau - &sq.tau).norm() / (1.0 + se.tau.norm());
            assert!(err < TOL_TORQUE, "sample {k} {mode:?}: {err:e}");
        }
    }
}

#[test]
fn open_tree_at_rest_needs_no_torque() {
    let scn = scenario();
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let q = DVector::from_vec(scn.astronaut.initial_coordinates());
    let zero = DVector::zeros(q.len());
    let s = id
        .solve(0.0, &q, &zero, &zero, Some(&loads()), Mode::OpenTree)
        .unwrap();
    assert_eq!(s.tau.amax(), 0.0, "no gravity, no motion, loads ignored");
}

#[test]
fn differentiation_is_exact_for_quartics() {
    let t: Vec<f64> = (0..9).map(|k| 0.5 + 0.1 * k as f64).collect();
    let f = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 3.0 * t.powi(3) - 1.5 * t.powi(4);
    let df = |t: f64| -2.0 + t + 9.0 * t * t - 6.0 * t.powi(3);
    let x: Vec<DVector<f64>> = t.iter().map(|&t| DVector::from_element(1, f(t))).collect();
    let (xd, _) = differentiate(&t, &x).unwrap();
    for (k, &tk) in t.iter().enumerate() {
        assert!((xd[k][0] - df(tk)).abs() < 1e-9, "sample {k}");
    }
    // Second derivatives (from the 5-point second-derivative stencils) of a cubic are exact too.
    let g = |t: f64| 2.0 * t.powi(3) - t;
    let x: Vec<DVector<f64>> = t.iter().map(|&t| DVector::from_element(1, g(t))).collect();
    let (_, xdd) = differentiate(&t, &x).unwrap();
    for (k, &tk) in t.iter().enumerate() {
        assert!((xdd[k][0] - 12.0 * tk).abs() < 1e-7, "sample {k}");
    }
}

#[test]
fn differentiation_rejects_bad_time_axes() {
    let x: Vec<DVector<f64>> = (0..5).map(|_| DVector::zeros(1)).collect();
    let err = differentiate(&[0.0, 0.1, 0.2, 0.35, 0.4], &x).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("motion: non-uniform time step at t = 0.35 s"),
        "{err}"
    );
    let err = differentiate(&[0.0, 0.1, 0.2], &x[..3]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "motion: 3 samples: differentiation needs at least 5"
    );
}

#[test]
fn motion_csv_errors_name_the_column() {
    let scn = scenario();
    let names = scn.astronaut.dof_names();
    let mut header = vec!["t".to_string()];
    header.extend(names.iter().cloned());
    let mut bad = header.clone();
    bad[3] = "l_ankle.pitchh".into();
    let err = parse_motion_csv(&bad.join(","), &names).unwrap_err();
    assert_eq!(
        err.to_string(),
        "motion csv header: column 4: expected `l_ankle.pitch`, found `l_ankle.pitchh`"
    );
    let row: Vec<String> = std::iter::once("0".to_string())
        .chain((0..names.len()).map(|k| if k == 2 { "x".into() } else { "0".into() }))
        .collect();
    let text = format!("{}\n{}\n", header.join(","), row.join(","));
    let err = parse_motion_csv(&text, &names).unwrap_err();
    assert_eq!(
        err.to_string(),
        "motion csv line 2, column `l_ankle.pitch`: `x` is not a number"
    );
}

#[test]
fn motion_csv_skips_comments_and_blank_lines_and_counts_them() {
    let scn = scenario();
    let names = scn.astronaut.dof_names();
    let zeros = vec!["0"; names.len()].join(",");
    let mut bad = vec!["0"; names.len()];
    bad[30] = "1e999";
    let text = format!(
        "# angles in degrees\n\nt,{}\n  # an indented comment\n0,{zeros}\n\n0.1,{}\n",
        names.join(","),
        bad.join(",")
    );
    let err = parse_motion_csv(&text, &names).unwrap_err();
    assert_eq!(
        err.to_string(),
        "motion csv line 7, column `r_wrist.pitch`: `1e999` is not finite"
    );
    let text = format!("t,{}\n0,{zeros}\n0.1,0,0\n", names.join(","));
    let err = parse_motion_csv(&text, &names).unwrap_err();
    assert_eq!(
        err.to_string(),
        "motion csv line 3, column `l_ankle.pitch`: 3 cells, header has 32"
    );
}

#[test]
fn torque_csv_quotes_names_with_commas() {
    let scn = scenario();
    let names = scn.astronaut.dof_names();
    let q0 = scn.astronaut.initial_coordinates();
    let mut text = format!("t,{}\n", names.join(","));
    for k in 0..5 {
        let row: Vec<String> = q0.iter().map(|x| format!("{}", x.to_degrees())).collect();
        text.push_str(&format!("{},{}\n", 0.01 * k as f64, row.join(",")));
    }
    let motion = parse_motion_csv(&text, &names).unwrap();
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let mut h = id.run(&motion, Mode::OpenTree).unwrap();
    h.dof_names[0] = "left \"ankle\", roll".into();
    let mut buf = Vec::new();
    h.write_csv(&mut buf).unwrap();
    let out = String::from_utf8(buf).unwrap();
    assert!(
        out.starts_with("t,\"tau.left \"\"ankle\"\", roll\",tau.l_ankle.yaw,"),
        "{out}"
    );
    let mut reader = csv::Reader::from_reader(out.as_bytes());
    let header = reader.headers().unwrap().clone();
    assert_eq!(header.len(), 1 + 31 + 12);
    assert_eq!(&header[1], "tau.left \"ankle\", roll");
    let rows: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>().unwrap();
    assert_eq!(rows.len(), 5);
    for (row, s) in rows.iter().zip(&h.samples) {
        assert_eq!(row[0].parse::<f64>().unwrap().to_bits(), s.t.to_bits());
        for (cell, tau) in row.iter().skip(1).zip(s.tau.iter()) {
            assert_eq!(cell.parse::<f64>().unwrap().to_bits(), tau.to_bits());
        }
    }
}

#[test]
fn motion_csv_in_degrees_round_trips_through_the_solver() {
    // A constant posture in degrees: rates and accelerations differentiate to zero, so the open-tree
    // torques vanish and the angles are read in radians.
    let scn = scenario();
    let names = scn.astronaut.dof_names();
    let q0 = scn.astronaut.initial_coordinates();
    let mut text = format!("t,{}\n", names.join(","));
    for k in 0..6 {
        let row: Vec<String> = q0.iter().map(|x| format!("{}", x.to_degrees())).collect();
        text.push_str(&format!("{},{}\n", 0.01 * k as f64, row.join(",")));
    }
    let motion = parse_motion_csv(&text, &names).unwrap();
    assert!((motion.angles[0][2] - q0[2]).abs() < 1e-12);
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain).unwrap();
    let h = id.run(&motion, Mode::OpenTree).unwrap();
    assert!(h.samples.iter().all(|s| s.tau.amax() < 1e-9));
    let peaks = peaks(&h, &StrengthLimits::paper());
    assert_eq!(peaks.len(), 31);
    assert_eq!(
        StrengthLimits::paper(),
        StrengthLimits {
            low: 100.0,
            high: 200.0
        }
    );
}

#[test]
fn motion_csv_out_of_domain_values_are_refused_with_their_column() {
    let scn = scenario();
    let names = scn.astronaut.dof_names();
    let mut header = vec!["t".to_string()];
    header.extend(names.iter().cloned());
    let row = |k0: usize, v: &str| -> String {
        std::iter::once("0".to_string())
            .chain((0..names.len()).map(|k| if k == k0 { v.into() } else { "0".into() }))
            .collect::<Vec<_>>()
            .join(",")
    };
    let text = format!("{}\n{}\n", header.join(","), row(2, "1e308"));
    let err = parse_motion_csv(&text, &names).unwrap_err().to_string();
    assert_eq!(
        err,
        "motion csv line 2, column `l_ankle.pitch`: 1e308 deg is outside +-7.2e2 deg"
    );
    let long = "9".repeat(100_000) + "x";
    let text = format!("{}\n{}\n", header.join(","), row(2, &long));
    let err = parse_motion_csv(&text, &names).unwrap_err().to_string();
    assert!(
        err.len() < 200 && err.contains("(100001 characters)"),
        "{err}"
    );
}
