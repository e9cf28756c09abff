//! Muscle actuation in the dynamic coupling (docs/model.md, "Muscle actuation"; measured in
//! docs/validation.md): on the default scenario both engines deliver the commanded push to the bar,
//! the arms extend and the lower body holds its posture; with the muscles off (the passive joints
//! of eqs. 6-7 alone) the push does not arrive.

use report::{ActuationSummary, JointGroups};
use scenario::{apply_overrides, Coupling, Scenario};

fn text() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/sts49.json"))
        .expect("assets/sts49.json")
}

fn scenario_with(sets: &[(&str, &str)]) -> Scenario {
    let t = apply_overrides(&text(), sets).expect("overrides");
    Scenario::from_json_str(&t, "assets/sts49.json").expect("valid asset")
}

fn reference(s: &Scenario) -> task_physics::Trajectory {
    let o = reference_engine::dynamic::DynamicOptions::from_scenario(s);
    reference_engine::dynamic::simulate(s, &o)
        .expect("reference dynamic run")
        .trajectory
}

fn rapier(s: &Scenario) -> rapier_engine::RapierRun {
    let o = rapier_engine::RapierOptions::for_coupling(Coupling::Dynamic);
    rapier_engine::run(s, &o).expect("rapier dynamic run")
}

fn summary(s: &Scenario, traj: &task_physics::Trajectory) -> ActuationSummary {
    ActuationSummary::from_trajectory(traj, &JointGroups::from_astronaut(&s.astronaut))
        .expect("force-carrying contact")
}

/// The bounds of the actuation deliverable: received / commanded >= 0.8 over force-carrying
/// contact, the lower body and torso within 5 deg of their start (the paper: the joints other than
/// shoulder, elbow and wrist "deviate less than 5 deg"), and the arms extending by at least half
/// of the reach left at t = 0 (R - e0 = 0.17 m) without passing R by more than 2 cm.
#[track_caller]
fn check_actuated(engine: &str, s: &Scenario, a: &ActuationSummary) {
    eprintln!("{engine}: {a:?}");
    assert!(
        a.received_over_commanded >= 0.8,
        "{engine}: received / commanded {:.3} < 0.8",
        a.received_over_commanded
    );
    assert!(
        a.lower_body_max_deviation <= 5f64.to_radians(),
        "{engine}: {} moved {:.2} deg > 5 deg",
        a.lower_body_max_dof,
        a.lower_body_max_deviation.to_degrees()
    );
    let reach_left = s.hand.reach - a.e_initial;
    assert!(
        a.e_max >= a.e_initial + 0.5 * reach_left && a.e_max <= s.hand.reach + 0.02,
        "{engine}: arm extension {:.3} -> {:.3} m (R = {})",
        a.e_initial,
        a.e_max,
        s.hand.reach
    );
}

#[test]
fn reference_dynamic_coupling_delivers_the_push() {
    let s = scenario_with(&[]);
    let a = summary(&s, &reference(&s));
    check_actuated("reference", &s, &a);
}

#[test]
fn rapier_dynamic_coupling_delivers_the_push() {
    let s = scenario_with(&[]);
    let a = summary(&s, &rapier(&s).trajectory);
    check_actuated("rapier", &s, &a);
}

#[test]
fn without_muscles_the_passive_springs_swallow_the_push() {
    // The same run with the muscle feed-forward off on every joint: eq. 6's springs hold the start
    // posture and the bar receives a small part of the push (measured 0.67 N of 7.4 N before the
    // muscles existed), the arms barely extend.
    let off: Vec<(String, &str)> = ["shoulder", "elbow", "wrist"]
        .iter()
        .map(|j| (format!("astronaut.muscle_feed_forward.{j}"), "0"))
        .collect();
    let sets: Vec<(&str, &str)> = off.iter().map(|(p, v)| (p.as_str(), *v)).collect();
    let s = scenario_with(&sets);
    let a = summary(&s, &reference(&s));
    eprintln!("reference, passive: {a:?}");
    assert!(
        a.received_over_commanded < 0.5,
        "passive joints: received / commanded {:.3}",
        a.received_over_commanded
    );
    assert!(a.e_max < a.e_initial + 0.02, "passive joints: e {:?}", a);
}

/// The dof indices with muscles (`muscle_feed_forward > 0`).
fn muscle_dofs(s: &Scenario) -> Vec<usize> {
    let mut out = Vec::new();
    let mut i = 0;
    for j in &s.astronaut.joints {
        for _ in 0..j.kind.n_dof() {
            if j.muscle_feed_forward > 0.0 {
                out.push(i);
            }
            i += 1;
        }
    }
    out
}

#[test]
fn rapier_motor_torques_match_the_inverse_dynamics_pass() {
    // rapier's muscle torques (motor impulses plus the damping share) against what the separate
    // inverse-dynamics pass says the muscles must supply on the same trajectory: its total torque
    // less the static part (the commanded palm loads, J^T F_H) less eqs. 6-7 at the recorded
    // state. On the arms (determinate: a joint's torque is its distal segments' dynamics plus the
    // palm load) the two differ by the palm loads: the pass takes the commanded -F_H on each
    // palm, the bar exerts the welds' force. The bound per sample is therefore
    // ARM * |received - commanded| (ARM = 0.67 m, shoulder to palm, the longest lever of an arm
    // joint, times 2 for a ball's angle map E^-T near this posture) plus FD, the one-step
    // difference between the recorded backward-difference accelerations and the step the motors
    // act over.
    const ARM: f64 = 2.0 * 0.67; // m
    const FD: f64 = 0.5; // N m
    let s = scenario_with(&[("sim.duration", "3.0")]);
    let run = rapier(&s);
    let traj = &run.trajectory;
    let (_, id) = engines::torques::inverse_dynamics_pass(&s, traj).expect("inverse dynamics");
    let st = engines::torques::static_torques(&s, traj).expect("static part");
    assert_eq!(id.dof_names, s.astronaut.dof_names());
    let dofs = muscle_dofs(&s);
    assert_eq!(dofs.len(), 14, "shoulders, elbows, wrists");
    let n = s.astronaut.n_dof();
    let (mut worst, mut worst_ratio, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    let mut passive = vec![0.0; n];
    // The first sample has no backward-difference acceleration, the last no step after it.
    for k in 1..traj.samples.len() - 1 {
        let smp = &traj.samples[k];
        task_physics::passive_torques(&s.astronaut, &smp.q, &smp.qd, &mut passive);
        let h = &smp.hand;
        let mismatch = (h.received - (h.push + h.left + h.right)).norm();
        let bound = ARM * mismatch + FD;
        for &i in &dofs {
            let predicted = id.samples[k].tau[i] - st.samples[k].tau[i] - passive[i];
            let motor = run.motor_torques[k][i];
            assert!(
                motor.is_finite(),
                "sample {k} dof {i}: motor torque {motor}"
            );
            let err = (motor - predicted).abs();
            worst = worst.max(err);
            worst_ratio = worst_ratio.max(err / bound);
            peak = peak.max(motor.abs());
            assert!(
                err <= bound,
                "t = {:.2} s, {}: motor {motor:.3} N m, inverse dynamics {predicted:.3} N m \
                 (bound {bound:.3} N m from |received - commanded| = {mismatch:.3} N)",
                smp.t,
                id.dof_names[i]
            );
        }
    }
    eprintln!(
        "motor vs inverse dynamics: largest difference {worst:.3} N m ({:.0} % of its bound), \
         peak motor torque {peak:.2} N m",
        100.0 * worst_ratio
    );
    // The comparison is not empty: the muscles work against the arms' springs.
    assert!(peak > 5.0, "peak motor torque {peak} N m");
}

#[test]
fn rapier_joint_meets_the_compliant_stop_before_the_hard_limit() {
    // The elbows extend from 90 deg; with their eq. 7 stop onset moved to 80 deg (flexion) they
    // pass it. With the default 10 deg margin the compliant stop (k_l = 17.45 N m/deg) holds
    // them a fraction of a degree past the onset and the hard limit (70 deg) never engages; with a
    // 0.01 deg margin the hard limit catches them there. The difference shows the compliant stop
    // acts first.
    let stop = 80.0f64;
    let onset = [
        ("astronaut.joints.elbow.limits_right.0.0", "80"),
        ("astronaut.joints.elbow.limits_left.0.0", "80"),
        ("sim.duration", "3.0"),
    ];
    let min_elbow = |margin: &str| -> f64 {
        let mut sets = onset.to_vec();
        sets.push(("astronaut.hard_limit_margin", margin));
        let s = scenario_with(&sets);
        let names = s.astronaut.dof_names();
        let idx: Vec<usize> = ["l_elbow.pitch", "r_elbow.pitch"]
            .iter()
            .map(|d| names.iter().position(|n| n == d).expect("elbow dof"))
            .collect();
        let run = rapier(&s);
        run.trajectory
            .samples
            .iter()
            .flat_map(|x| idx.iter().map(move |&i| x.q[i]))
            .fold(f64::INFINITY, f64::min)
            .to_degrees()
    };
    let compliant = min_elbow("10");
    let hard = min_elbow("0.01");
    eprintln!("elbow minimum: {compliant:.4} deg (margin 10 deg), {hard:.4} deg (margin 0.01 deg)");
    let past = stop - compliant;
    assert!(
        past > 0.05 && past < 10.0,
        "with the 10 deg margin the elbow passes the 80 deg onset by {past:.4} deg"
    );
    // rapier's limit is soft by a few hundredths of a degree at 2 ms (its ERP / CFM).
    assert!(
        stop - hard < 0.5 * past,
        "with a 0.01 deg margin the hard limit holds at {hard:.4} deg (compliant alone: {compliant:.4})"
    );
}

#[test]
fn dynamic_coupling_first_left_contact_at_the_published_0_8_s() {
    // initial.gap_dynamic is calibrated on the reference engine to 0.1 ms; rapier (2 ms steps)
    // within 5 ms, the output interval's half.
    let s = scenario_with(&[("sim.duration", "1.2")]);
    let first = |traj: &task_physics::Trajectory| {
        let k = traj
            .samples
            .iter()
            .position(|x| x.contact[0].in_contact)
            .expect("left contact");
        // Linear interpolation of d_n's zero crossing between the two samples.
        let (a, b) = (&traj.samples[k - 1], &traj.samples[k]);
        a.t + (b.t - a.t) * (-a.contact[0].d_n) / (b.contact[0].d_n - a.contact[0].d_n)
    };
    let t_ref = first(&reference(&s));
    let t_rap = first(&rapier(&s).trajectory);
    eprintln!("first left contact: reference {t_ref:.4} s, rapier {t_rap:.4} s");
    assert!((t_ref - 0.8).abs() < 1e-3, "reference {t_ref}");
    assert!((t_rap - 0.8).abs() < 5e-3, "rapier {t_rap}");
}
