//! rapier against the reference engine on STS-49: agreement thresholds a broken engine would fail,
//! stated from the convergence study (docs/validation.md, "rapier convergence"). (That the rapier crate
//! shares no code with the referee is checked in `architecture`.)

use rapier_engine::{run, ContactGeometry, RapierOptions};
use report::{compare_trajectories as compare, TrajectoryComparison as Comparison};
use scenario::{Coupling, Scenario};

fn scenario() -> Scenario {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/sts49.json"))
        .expect("assets/sts49.json");
    Scenario::from_json_str(&text, "assets/sts49.json").expect("valid asset")
}

/// Thresholds on one comparison.
struct Thresholds {
    /// Contact start and end per side, s (0.02 s: two output steps).
    contact_time: f64,
    /// Satellite final velocity, relative.
    velocity_rel: f64,
    /// Satellite final angular velocity, relative.
    rates_rel: f64,
    /// Bar CoM position RMS, m.
    bar_position_rms: f64,
}

#[track_caller]
fn check(c: &Comparison, t: &Thresholds) {
    for side in 0..2 {
        for (what, d) in [
            ("start", c.contact_start_diff[side]),
            ("end", c.contact_end_diff[side]),
        ] {
            let d =
                d.unwrap_or_else(|| panic!("side {side}: contact {what} missing in one engine"));
            assert!(
                d.abs() <= t.contact_time,
                "side {side}: contact {what} differs by {d} s"
            );
        }
    }
    assert!(
        c.satellite_velocity_rel_diff <= t.velocity_rel,
        "satellite velocity: {}",
        c.satellite_velocity_rel_diff
    );
    assert!(
        c.satellite_rates_rel_diff <= t.rates_rel,
        "satellite rates: {}",
        c.satellite_rates_rel_diff
    );
    assert!(
        c.bar_position_rms <= t.bar_position_rms,
        "bar position RMS: {} m",
        c.bar_position_rms
    );
}

#[test]
fn rapier_kinematic_coupling_agrees_with_the_reference() {
    let s = scenario();
    let k = reference_engine::kinematic::KinematicSettings::from_scenario(&s);
    let reference = reference_engine::kinematic::run(&s, &k, &mut |_| {})
        .expect("reference run")
        .trajectory();
    // dt = 0.5 ms: measured 0.3 ms (contact times), 0.46 % (velocity), 0.05 % (rates), 0.7 mm
    // (bar RMS); the explicit task loads make the error first order in dt (2.1 % at 2 ms).
    let o = RapierOptions {
        dt: 5e-4,
        contact_geometry: ContactGeometry::Analytic,
        posture: false,
        ..Default::default()
    };
    let rapier = run(&s, &o).expect("rapier run");
    let c = compare(&reference, &rapier.trajectory).expect("comparable");
    check(
        &c,
        &Thresholds {
            contact_time: 0.02,
            velocity_rel: 0.02,
            rates_rel: 0.005,
            bar_position_rms: 5e-3,
        },
    );
}

#[test]
fn rapier_dynamic_coupling_agrees_with_the_reference() {
    let s = scenario();
    let d = reference_engine::dynamic::DynamicOptions::from_scenario(&s);
    let reference = reference_engine::dynamic::simulate(&s, &d)
        .expect("reference run")
        .trajectory;
    // The default dynamic options (dt = 2 ms, 1 solver iteration, revolute-chain balls):
    // measured 1.9 ms (contact times), 0.45 % (velocity), 1e-5 (rates), 0.12 mm (bar RMS).
    let o = RapierOptions {
        contact_geometry: ContactGeometry::Analytic,
        ..RapierOptions::for_coupling(Coupling::Dynamic)
    };
    let rapier = run(&s, &o).expect("rapier run");
    let c = compare(&reference, &rapier.trajectory).expect("comparable");
    check(
        &c,
        &Thresholds {
            contact_time: 0.02,
            velocity_rel: 0.01,
            rates_rel: 0.005,
            bar_position_rms: 1e-3,
        },
    );
}

/// The agreement asked of `sandbox compare` on the capture model (mouth gate, runs ending at the
/// capture loss, posture rule, one arm extension), in both couplings: contact start and end per
/// side within 5 ms, satellite final velocity within 2 %, loop closure below 1e-6 m in both
/// engines. Kinematic: the compare defaults (parry ring, 1 ms, 1 iteration; measured 2 ms, 0.07 %,
/// IK residual 1e-9 m). Dynamic: the analytic ring at 1 ms with 2 iterations, where rapier's soft
/// loop closures drift less than 1e-6 m (measured 3.8e-7 m; at the 2 ms / 1 iteration default
/// they drift 5.5e-6 m, see docs/validation.md, "rapier convergence").
#[test]
fn compare_thresholds_hold_in_both_couplings_on_the_capture_model() {
    const TOL_CONTACT_TIME: f64 = 5e-3; // s
    const TOL_VELOCITY: f64 = 0.02; // relative
    const TOL_LOOP: f64 = 1e-6; // m
    let s = scenario();
    let thresholds = Thresholds {
        contact_time: TOL_CONTACT_TIME,
        velocity_rel: TOL_VELOCITY,
        rates_rel: 0.005,
        bar_position_rms: 5e-3,
    };
    // Kinematic.
    let k = reference_engine::kinematic::KinematicSettings::from_scenario(&s);
    let reference = reference_engine::kinematic::run(&s, &k, &mut |_| {}).expect("reference run");
    let ik = reference
        .samples
        .iter()
        .map(|x| x.posture.as_ref().expect("posture").report.residual)
        .fold(0.0, f64::max);
    assert!(ik < TOL_LOOP, "reference IK residual {ik}");
    assert!(
        reference.capture_lost.is_some(),
        "the as-flown attempt is lost"
    );
    let rapier = run(&s, &RapierOptions::for_coupling(Coupling::Kinematic)).expect("rapier run");
    assert!(rapier.capture_lost.is_some());
    assert!(
        rapier.max_loop_drift() < TOL_LOOP,
        "rapier IK residual {}",
        rapier.max_loop_drift()
    );
    let c = compare(&reference.trajectory(), &rapier.trajectory).expect("comparable");
    check(&c, &thresholds);
    // Dynamic.
    let d = reference_engine::dynamic::DynamicOptions::from_scenario(&s);
    let reference = reference_engine::dynamic::simulate(&s, &d).expect("reference run");
    assert!(reference.max_closure_position < TOL_LOOP);
    let o = RapierOptions {
        contact_geometry: ContactGeometry::Analytic,
        dt: 1e-3,
        solver_iterations: 2,
        ..RapierOptions::for_coupling(Coupling::Dynamic)
    };
    let rapier = run(&s, &o).expect("rapier run");
    assert!(
        rapier.max_loop_drift() < TOL_LOOP,
        "rapier loop drift {} m",
        rapier.max_loop_drift()
    );
    let c = compare(&reference.trajectory, &rapier.trajectory).expect("comparable");
    check(&c, &thresholds);
}
