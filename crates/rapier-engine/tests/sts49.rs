//! The STS-49 run on rapier: determinism, momentum through contact, loop closures, contact
//! geometry, option errors. (Agreement with the reference engine: tests/it/rapier.rs.)
use nalgebra::Vector3;
use rapier_engine::{run, BallJointModel, ContactGeometry, EngineError, RapierOptions};
use scenario::{Coupling, Scenario};

const ASSET: &str = include_str!("../../../assets/sts49.json");

/// Equal and opposite forces at one point and rapier's symplectic Euler: momentum is exact up to
/// round-off summed over 4000 steps.
const TOL_MOMENTUM_REL: f64 = 1e-12;
/// Loop-closure error of the impulse joints over the dynamic run (measured at 1 ms, 1 iteration:
/// 1.5e-6 m with revolute-chain balls, 1.0e-5 m with spherical ones).
const TOL_DYNAMIC_DRIFT: f64 = 5e-5;
/// Parry (faceted ring, narrow-phase gate) vs analytic circle while the lip is inside the guide:
/// the faceting error is 0.1 mm, 0.1 N of normal force at K_n = 1000 N/m.
const TOL_GEOMETRY_CONTACT_TIME: f64 = 5e-3;
const TOL_GEOMETRY_VELOCITY_REL: f64 = 1e-2;

fn scenario_with(sets: &[(&str, &str)]) -> Scenario {
    let owned: Vec<(String, String)> = sets
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let text = if owned.is_empty() {
        ASSET.to_string()
    } else {
        scenario::apply_overrides(ASSET, &owned).unwrap()
    };
    Scenario::from_json_str(&text, "assets/sts49.json").unwrap()
}

fn csv(r: &rapier_engine::RapierRun) -> String {
    let mut out = Vec::new();
    r.trajectory.write_csv(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn reruns_are_bit_identical() {
    let s = scenario_with(&[]);
    for (coupling, duration, ball) in [
        (Coupling::Kinematic, 2.0, BallJointModel::RevoluteChain),
        (Coupling::Dynamic, 0.3, BallJointModel::RevoluteChain),
        (Coupling::Dynamic, 0.3, BallJointModel::Spherical),
    ] {
        let o = RapierOptions {
            coupling,
            duration: Some(duration),
            ball_model: ball,
            solver_iterations: 1,
            ..Default::default()
        };
        let a = csv(&run(&s, &o).unwrap());
        let b = csv(&run(&s, &o).unwrap());
        // The CSV writes shortest round-trip numbers: equal text is equal bits.
        assert!(a == b, "{coupling:?} {ball:?}: reruns differ");
    }
}

#[test]
fn bar_and_satellite_momentum_changes_only_by_the_hand_impulse() {
    // Push off (C_p = C_d = 0) and an initial bar velocity: the contact law acts in equal and
    // opposite pairs, so the pair's momentum changes only by the impulse of the eq. 5 hand forces
    // (external). Samples at every step, where the loads are constant over the step.
    let s = scenario_with(&[
        ("hand.c_p", "0"),
        ("hand.c_d", "0"),
        ("initial.bar_velocity", "[0.1, 0.0, 0.0]"),
        ("sim.output_interval", "0.001"),
    ]);
    let o = RapierOptions {
        duration: Some(3.0),
        contact_geometry: ContactGeometry::Analytic,
        posture: false,
        ..Default::default()
    };
    let r = run(&s, &o).unwrap();
    let p = |smp: &task_physics::Sample| {
        smp.bar.velocity * s.bar.mass + smp.satellite.velocity * s.satellite.mass
    };
    let samples = &r.trajectory.samples;
    let p0 = p(&samples[0]);
    let touched = samples
        .iter()
        .any(|x| x.contact[0].in_contact && x.contact[1].in_contact);
    assert!(
        touched,
        "both guides must reach the ring for the test to mean anything"
    );
    let mut impulse = Vector3::zeros();
    let mut scale = p0.norm();
    for w in samples.windows(2) {
        impulse += w[0].hand.received * o.dt;
        scale += (w[0].contact[0].force.norm() + w[0].contact[1].force.norm()) * o.dt;
        let dp: Vector3<f64> = p(&w[1]) - p0 - impulse;
        assert!(
            dp.norm() <= TOL_MOMENTUM_REL * scale,
            "t = {}: momentum off by {dp:?}",
            w[1].t
        );
    }
    assert!(impulse.norm() > 0.0, "eq. 5 forces acted");
}

#[test]
fn dynamic_loop_closures_hold() {
    let s = scenario_with(&[]);
    for ball in [BallJointModel::RevoluteChain, BallJointModel::Spherical] {
        let o = RapierOptions {
            coupling: Coupling::Dynamic,
            ball_model: ball,
            duration: Some(1.0),
            solver_iterations: 1,
            ..Default::default()
        };
        let r = run(&s, &o).unwrap();
        assert!(
            r.max_loop_drift() < TOL_DYNAMIC_DRIFT,
            "{ball:?}: drift {} m",
            r.max_loop_drift()
        );
        // The push reaches the bar only through the welds: it must be there and of the commanded size.
        let smp = &r.trajectory.samples[10];
        let commanded = smp.hand.push + smp.hand.left + smp.hand.right;
        assert!(
            smp.hand.received.norm() > 0.1 * commanded.norm(),
            "{ball:?}: bar receives {:?}",
            smp.hand.received
        );
    }
}

#[test]
fn parry_and_analytic_ring_agree_while_the_lip_is_in_the_guide() {
    let s = scenario_with(&[]);
    let base = RapierOptions {
        duration: Some(4.0),
        posture: false,
        ..Default::default()
    };
    let parry = run(
        &s,
        &RapierOptions {
            contact_geometry: ContactGeometry::Parry,
            ..base
        },
    )
    .unwrap();
    let circle = run(
        &s,
        &RapierOptions {
            contact_geometry: ContactGeometry::Analytic,
            ..base
        },
    )
    .unwrap();
    assert!(
        parry.faceting_error < 1e-4
            && parry.max_ring_point_difference <= parry.faceting_error + 1e-12
    );
    let c = report::compare_trajectories(&circle.trajectory, &parry.trajectory).unwrap();
    for side in 0..2 {
        let d = c.contact_start_diff[side].expect("both touch");
        assert!(
            d.abs() < TOL_GEOMETRY_CONTACT_TIME,
            "side {side}: start differs by {d} s"
        );
    }
    assert!(
        c.satellite_velocity_rel_diff < TOL_GEOMETRY_VELOCITY_REL,
        "{}",
        c.satellite_velocity_rel_diff
    );
    // The gate is real: with the ring far away the narrow phase never reports the pair.
    let far = scenario_with(&[("initial.gap", "2.0")]);
    let r = run(
        &far,
        &RapierOptions {
            duration: Some(0.5),
            ..base
        },
    )
    .unwrap();
    assert!(r.gate.iter().all(|g| !g[0] && !g[1]));
}

#[test]
fn bad_options_name_the_option() {
    let s = scenario_with(&[]);
    let err = run(
        &s,
        &RapierOptions {
            dt: -1.0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(err, EngineError::Option { option: "dt", .. }));
    assert_eq!(err.to_string(), "option `dt`: -1 s: must be in (0, 0.01]");
    let err = run(
        &s,
        &RapierOptions {
            solver_iterations: 0,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "option `solver_iterations`: 0: must be in 1..=64"
    );
}

/// Posture rates against a central difference of the recorded angles (0.01 s apart): the
/// truncation of that check is (0.01 s)^2 / 6 |q'''|. The arms take the bar's motion (the posture
/// rule's weights), so the linear law's force step at the left touch-down (0.80 s) makes the
/// elbow's |q'''| reach ~350 rad/s^3 within one sample (measured on the reference run): 6e-3 rad/s,
/// and 1e-2 leaves room for rapier's first-order steps (measured 8e-3). The recorded rates must be
/// the derivative of the recorded posture (what the inverse-dynamics pass assumes), not an
/// approximation of it.
const TOL_RATE_CONSISTENCY: f64 = 1e-2;

#[test]
fn posture_rates_are_the_derivative_of_the_recorded_posture() {
    let s = scenario_with(&[]);
    // The fixed-shoulder extension keeps the bar's motion smooth between output instants (with
    // the posture's shoulders e's anchor is renewed at each, a small step in the push).
    let r = run(
        &s,
        &RapierOptions {
            duration: Some(3.0),
            extension: rapier_engine::ExtensionSource::InitialShoulders,
            ..Default::default()
        },
    )
    .unwrap();
    let smp = &r.trajectory.samples;
    let mut worst: f64 = 0.0;
    for w in smp.windows(3) {
        let dt = w[2].t - w[0].t;
        for k in 0..w[1].q.len() {
            let fd = (w[2].q[k] - w[0].q[k]) / dt;
            worst = worst.max((w[1].qd[k] - fd).abs());
        }
    }
    assert!(
        worst < TOL_RATE_CONSISTENCY,
        "largest |qd - dq/dt| {worst} rad/s"
    );
    let moving = smp
        .iter()
        .flat_map(|x| x.qd.iter())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        moving > 0.05,
        "the arms must move for the test to mean anything ({moving} rad/s)"
    );
}

#[test]
fn rapier_sizes_are_checked_before_anything_is_allocated() {
    let opts = RapierOptions::for_coupling(Coupling::Kinematic);
    let check = |sets: &[(&str, &str)]| {
        opts.check_sizes(&scenario_with(sets))
            .unwrap_err()
            .to_string()
    };
    let e = check(&[("sim.duration", "20000"), ("sim.output_interval", "1")]);
    assert!(
        e.starts_with("`sim.duration` = 20000: 2.0000e7 rapier steps") && e.contains("10000000"),
        "{e}"
    );
    let e = check(&[("satellite.ring.diameter", "1e308")]);
    assert!(
        e.starts_with("`satellite.ring.diameter` = 1e308: needs inf ring facets")
            && e.contains("100000"),
        "{e}"
    );
    let e = check(&[("sim.duration", "1e-4"), ("sim.output_interval", "1e-4")]);
    assert!(
        e.starts_with("`sim.duration` = 0.0001: shorter than one rapier step"),
        "{e}"
    );
    opts.check_sizes(&scenario_with(&[])).unwrap();
}
