//! Unit tests of the dynamic coupling: closure over the full run, Newton's law for the bar and the
//! satellite from the recorded forces (which checks the sign and size of the weld force the bar
//! receives), the `E^-T` mapping of the passive torques, determinism and option errors.

use super::forcing::Sts49Forcing;
use super::*;
use multibody::configuration;
use multibody::constraint::Forcing;
use multibody::kinematics::forward_kinematics_velocity;
use multibody::{SpatialForce, Workspace};
use nalgebra::{DVector, Vector3};
use task_physics::Sample;

fn scenario() -> Scenario {
    Scenario::from_json_str(
        include_str!("../../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .unwrap()
}

fn short(scn: &Scenario, duration: f64) -> DynamicOptions {
    let mut opts = DynamicOptions::from_scenario(scn);
    opts.duration = duration;
    opts
}

#[test]
fn closure_holds_and_ros2_converges_to_dopri5_over_the_8_s_run() {
    const TOL_CLOSURE: f64 = 1e-9; // m: closure held to round-off over the run
    const TOL_CLOSURE_ROTATION: f64 = 1e-9; // rad
                                            // ROS2 at 10 ms against DOPRI5 at the scenario tolerance: the satellite's final velocity within
                                            // 2e-3 relative, the bar's position within 2e-4 m and every joint angle within 2e-4 rad over
                                            // the run (measured: 7e-4, 9e-5 m, 8e-5 rad). The contact law's kink at onset spoils a clean
                                            // order-2 ratio: how much a 4x smaller step gains depends on where in a step the onsets
                                            // fall (19x with a 0.09769 m gap; 1.7x, 4.5e-5 -> 2.7e-5 m, with the 0.09711 m the
                                            // calibration gives under the mouth gate), so the check is that it brings the bar closer.
    const TOL_ROS2_VX: f64 = 2e-3;
    const TOL_ROS2_BAR: f64 = 2e-4; // m
    const TOL_ROS2_ANGLE: f64 = 2e-4; // rad
    let scn = scenario();
    let mut dopri5 = DynamicOptions::from_scenario(&scn);
    dopri5.integrator = DynamicIntegrator::Adaptive {
        rtol: scn.sim.rtol,
        atol: scn.sim.atol,
        max_step: scn.sim.max_step,
    };
    let reference = simulate(&scn, &dopri5).unwrap();
    let ros2 = |dt: f64| {
        let mut o = DynamicOptions::from_scenario(&scn);
        o.integrator = DynamicIntegrator::Ros2 { dt };
        simulate(&scn, &o).unwrap()
    };
    // The default (ROS34PW2 at sim.implicit_rtol / implicit_atol): the bar within 1e-6 m of
    // DOPRI5 at the scenario tolerance over the run (measured 4.8e-7 m; DOPRI5 itself is within
    // 3e-10 m of DOPRI5 at rtol 1e-11), closure to round-off.
    const TOL_DEFAULT_BAR: f64 = 1e-6; // m
    let default = simulate(&scn, &DynamicOptions::from_scenario(&scn)).unwrap();
    assert!(matches!(
        DynamicOptions::from_scenario(&scn).integrator,
        DynamicIntegrator::Ros34Pw2 { .. }
    ));
    let (r10, r2) = (ros2(0.01), ros2(0.0025));
    let rs = &reference.trajectory.samples;
    let v_ref = rs.last().unwrap().satellite.velocity.x;
    let e_vx = |r: &DynamicRun| {
        (r.trajectory.samples.last().unwrap().satellite.velocity.x - v_ref).abs() / v_ref.abs()
    };
    let e_bar = |r: &DynamicRun| {
        r.trajectory
            .samples
            .iter()
            .zip(rs)
            .map(|(a, b)| (a.bar.position - b.bar.position).norm())
            .fold(0.0, f64::max)
    };
    let e_angle = |r: &DynamicRun| {
        r.trajectory
            .samples
            .iter()
            .zip(rs)
            .map(|(a, b)| {
                a.q.iter()
                    .zip(&b.q)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    let (e10, e5) = (e_vx(&r10), e_vx(&r2));
    let last = reference.trajectory.samples.last().unwrap();
    eprintln!(
        "dynamic 8 s (DOPRI5): closure {:.2e} m / {:.2e} rad, {:?}, {:?}, assembly {:.4} rad, \
         satellite vx {:.6} m/s, received {:?} vs commanded push {:?}; ROS2 10 ms: rel. error {e10:.2e} \
         (closure {:.2e} m), 2.5 ms: {e5:.2e}",
        reference.max_closure_position,
        reference.max_closure_rotation,
        reference.stats,
        reference.projection_stats,
        reference.assembly_change,
        v_ref,
        last.hand.received,
        last.hand.push,
        r10.max_closure_position,
    );
    assert_eq!(reference.nv, 43);
    assert!((last.t - scn.sim.duration).abs() < 1e-12);
    assert!(
        e_bar(&default) < TOL_DEFAULT_BAR,
        "default integrator: bar off by {} m",
        e_bar(&default)
    );
    for run in [&reference, &r10, &r2, &default] {
        assert!(
            run.max_closure_position < TOL_CLOSURE,
            "{}",
            run.max_closure_position
        );
        assert!(
            run.max_closure_rotation < TOL_CLOSURE_ROTATION,
            "{}",
            run.max_closure_rotation
        );
    }
    assert!(
        e10 < TOL_ROS2_VX,
        "ROS2 at 10 ms: satellite velocity off by {e10}"
    );
    assert!(
        e_bar(&r10) < TOL_ROS2_BAR,
        "ROS2 at 10 ms: bar off by {} m",
        e_bar(&r10)
    );
    assert!(
        e_angle(&r10) < TOL_ROS2_ANGLE,
        "ROS2 at 10 ms: angles off by {} rad",
        e_angle(&r10)
    );
    assert!(
        e_bar(&r2) < e_bar(&r10),
        "ROS2 does not converge: {} -> {}",
        e_bar(&r10),
        e_bar(&r2)
    );
}

#[test]
fn bar_and_satellite_obey_newton_with_the_recorded_forces() {
    // The change of momentum between samples 20 ms apart must equal the impulse of the recorded
    // contact forces plus, for the bar, of the palm welds' force (Simpson's rule). A wrong sign or a
    // missing force in `hand.received` would miss by its whole impulse (~1e-2 N s); Simpson's own
    // error is O(h^5 F'''') except where the force law switches. The release of the assembled
    // posture at t = 0 excites millisecond transients of the damped joints: the first 0.2 s are
    // skipped.
    const TOL_NEWTON: f64 = 1e-4; // N s
    const SETTLE: f64 = 0.2; // s
    let scn = scenario();
    let run = simulate(&scn, &short(&scn, 1.5)).unwrap();
    let s = &run.trajectory.samples;
    let mut checked = 0;
    let mut max_err: f64 = 0.0;
    for i in 1..s.len() - 1 {
        // Impulse over [t_{i-1}, t_{i+1}] by Simpson's rule (the samples are equally spaced).
        let h = s[i + 1].t - s[i].t;
        let simpson = |f: &dyn Fn(&Sample) -> Vector3<f64>| {
            (f(&s[i - 1]) + f(&s[i]) * 4.0 + f(&s[i + 1])) * (h / 3.0)
        };
        let contact_of = |x: &Sample| x.contact[0].force + x.contact[1].force;
        let impulse_contact = simpson(&contact_of);
        let impulse_hands = simpson(&|x: &Sample| x.hand.received);
        // Contact switches the force law on within a sample and its damper makes the force rise
        // steeply: skip two samples either side of a switch.
        let window = i.saturating_sub(2)..=(i + 2).min(s.len() - 1);
        let switching = window.into_iter().any(|k| {
            s[k].contact[0].in_contact != s[i].contact[0].in_contact
                || s[k].contact[1].in_contact != s[i].contact[1].in_contact
        });
        if switching || s[i].t < SETTLE {
            continue;
        }
        let dp_bar = (s[i + 1].bar.velocity - s[i - 1].bar.velocity) * scn.bar.mass;
        let dp_sat =
            (s[i + 1].satellite.velocity - s[i - 1].satellite.velocity) * scn.satellite.mass;
        let bar_err = (dp_bar - impulse_contact - impulse_hands).norm();
        let sat_err = (dp_sat + impulse_contact).norm();
        max_err = max_err.max(bar_err).max(sat_err);
        assert!(
            bar_err < TOL_NEWTON,
            "t = {}: bar off by {bar_err} N s",
            s[i].t
        );
        assert!(
            sat_err < TOL_NEWTON,
            "t = {}: satellite off by {sat_err} N s",
            s[i].t
        );
        checked += 1;
    }
    eprintln!("Newton check: max error {max_err:.2e} N s over {checked} samples");
    assert!(checked > 100);
    // The astronaut pushes the bar toward the satellite (+x), but the bar receives less than the
    // commanded push: the body's own inertia and springs take part of it.
    let mid = &s[s.len() / 2];
    assert!(
        mid.hand.received.x > 0.0 && mid.hand.received.x < mid.hand.push.x,
        "{:?}",
        mid.hand
    );
}

#[test]
fn passive_torques_are_the_gradient_of_the_joint_springs() {
    // With damping and stops off, eq. 6 is the gradient of V = sum k (a - a_b)^2 / 2 over the
    // anatomical angles a(q); the generalised force on the model's velocity coordinates must be
    // -dV/d(eps) along q (+) eps e_i, whatever the E^-T mapping of the balls does.
    const TOL_GRADIENT: f64 = 1e-5; // N m; central differences with eps = 1e-6 rad
    let mut scn = scenario();
    for j in scn.astronaut.joints.iter_mut() {
        j.damping = 0.0;
        j.limits.iter_mut().for_each(|l| *l = (-10.0, 10.0));
        // Bias away from the initial posture so every spring is loaded.
        j.bias
            .iter_mut()
            .enumerate()
            .for_each(|(k, b)| *b += 0.1 * (k as f64 + 1.0));
    }
    let astro = Astronaut::from_scenario(&scn, BallJoints::Quaternion, true).unwrap();
    let model = &astro.model;
    let mut forcing = Sts49Forcing::new(&scn, &astro).unwrap();
    let q = astro.q_from_angles(&astro.initial_angles());
    let v = DVector::zeros(model.nv);
    let mut ws = Workspace::new(model);
    forward_kinematics_velocity(model, &mut ws, &q, &v);
    let mut tau = DVector::zeros(model.nv);
    let mut f_ext = vec![SpatialForce::zero(); model.n_bodies()];
    forcing.apply(0.0, model, &ws, &q, &v, &mut tau, &mut f_ext);
    let energy = |q: &DVector<f64>| {
        let a = astro.angles_from_q(q);
        let bias: Vec<f64> = scn.astronaut.bias_coordinates();
        let k: Vec<f64> = task_physics::stiffness_weights(&scn.astronaut);
        (0..a.len())
            .map(|i| 0.5 * k[i] * (a[i] - bias[i]).powi(2))
            .sum::<f64>()
    };
    let eps = 1e-6;
    let mut qp = q.clone();
    for i in 0..31 {
        let mut dv = DVector::zeros(model.nv);
        dv[i] = eps;
        configuration::integrate(model, &q, &dv, 1.0, &mut qp);
        let ep = energy(&qp);
        configuration::integrate(model, &q, &dv, -1.0, &mut qp);
        let em = energy(&qp);
        let grad = (ep - em) / (2.0 * eps);
        assert!(
            (tau[i] + grad).abs() < TOL_GRADIENT,
            "{}: tau {} vs -dV {}",
            model.v_names[i],
            tau[i],
            -grad
        );
    }
}

#[test]
fn reruns_are_bit_identical() {
    let scn = scenario();
    let a = simulate(&scn, &short(&scn, 0.3)).unwrap();
    let b = simulate(&scn, &short(&scn, 0.3)).unwrap();
    let mut csv_a = Vec::new();
    let mut csv_b = Vec::new();
    a.trajectory.write_csv(&mut csv_a).unwrap();
    b.trajectory.write_csv(&mut csv_b).unwrap();
    assert!(csv_a == csv_b, "two runs differ");
    assert!(a.trajectory.samples.len() == 31);
}

#[test]
fn bad_options_name_the_field() {
    let scn = scenario();
    let mut opts = DynamicOptions::from_scenario(&scn);
    opts.output_interval = -1.0;
    let err = simulate(&scn, &opts).unwrap_err();
    assert_eq!(
        err.to_string(),
        "dynamic option `output_interval` = -1: must be finite, > 0 and <= duration"
    );
    let mut opts = DynamicOptions::from_scenario(&scn);
    opts.integrator = DynamicIntegrator::Rk4 { dt: 0.0 };
    let err = simulate(&scn, &opts).unwrap_err();
    assert_eq!(
        err.to_string(),
        "dynamic option `rk4_dt` = 0: must be finite and > 0"
    );
}

/// Eq. 7 on a ball joint past 90 deg of yaw: the right wrist at rest at (10, 100, 20) deg, 23 deg
/// past its 77 deg yaw stop, with its eq. 6 bias at that posture (so the whole torque is the yaw
/// stop's, whatever else acts on the bias error). The forcing's generalised torques on the wrist's
/// angular velocity are `E^-T` times the analytic angle torques (the principal read-back,
/// (-170, 80, -160) deg, gives torques hundreds of N m away and misses the yaw stop).
#[test]
fn ball_joint_torques_past_90_deg_of_yaw_are_the_analytic_eq_6_7() {
    // Round-off of the read-back and of E^-T at cos(yaw) = -0.17 on torques of ~100 N m.
    const TOL_TORQUE: f64 = 1e-9;
    let x = [10f64.to_radians(), 100f64.to_radians(), 20f64.to_radians()];
    let mut scn = scenario();
    let ji = scn.astronaut.joint_index("r_wrist").unwrap();
    scn.astronaut.joints[ji].bias = x.to_vec();
    let astro = Astronaut::from_scenario(&scn, BallJoints::Quaternion, true).unwrap();
    let model = &astro.model;
    let (wrist, spec) = (&astro.joints[ji], &scn.astronaut.joints[ji]);
    let rate = [0.0; 3];
    assert!(x[1] > spec.limits[1].1, "yaw is past the stop");
    let mut angles = astro.initial_angles();
    let mut rates = DVector::zeros(angles.len());
    for k in 0..3 {
        angles[wrist.idx_angle + k] = x[k];
        rates[wrist.idx_angle + k] = rate[k];
    }
    let q = astro.q_from_angles(&angles);
    let v = astro.v_from_angle_rates(&angles, &rates);
    let back = astro.angles_from_q(&q);
    for k in 0..3 {
        assert!((back[wrist.idx_angle + k] - x[k]).abs() < 1e-12, "{back:?}");
    }
    let mut ws = Workspace::new(model);
    forward_kinematics_velocity(model, &mut ws, &q, &v);
    let mut forcing = Sts49Forcing::new(&scn, &astro).unwrap();
    let mut tau = DVector::zeros(model.nv);
    let mut f_ext = vec![SpatialForce::zero(); model.n_bodies()];
    forcing.apply(0.0, model, &ws, &q, &v, &mut tau, &mut f_ext);
    // Eq. 6 always, eq. 7 past a limit, written out.
    let analytic = |x: [f64; 3]| -> Vector3<f64> {
        Vector3::from_fn(|k, _| {
            let (lo, hi) = spec.limits[k];
            let stop = if x[k] > hi {
                -scn.astronaut.k_stop * (x[k] - hi)
            } else if x[k] < lo {
                -scn.astronaut.k_stop * (x[k] - lo)
            } else {
                0.0
            };
            -spec.stiffness * (x[k] - spec.bias[k]) - spec.damping * rate[k] + stop
        })
    };
    let e_inv_t = |x: [f64; 3]| {
        ::astronaut::ryp_rate_matrix(x[0], x[1], x[2])
            .try_inverse()
            .unwrap()
            .transpose()
    };
    let expected = e_inv_t(x) * analytic(x);
    let got = Vector3::new(tau[wrist.idx_v], tau[wrist.idx_v + 1], tau[wrist.idx_v + 2]);
    let scale = expected.amax();
    assert!(scale > 100.0, "the stop is loaded: {expected}");
    assert!(
        (got - expected).amax() < TOL_TORQUE * scale,
        "{got} vs {expected}"
    );
    // The principal triple (yaw 80 deg, inside the range, roll 170 deg past its stop) is
    // another torque altogether.
    let p = scenario::ryp_principal(&::astronaut::ryp_matrix(x[0], x[1], x[2]));
    assert!((e_inv_t(p) * analytic(p) - expected).amax() > 10.0);
}
