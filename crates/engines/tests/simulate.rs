//! `engines::simulate` without the posture (`SimOptions::posture` off): the run finishes, records the
//! bar and satellite, and carries no joint torques (the inverse-dynamics pass needs the posture).

use engines::SimOptions;
use scenario::{Coupling, EngineKind, Scenario};

#[test]
fn kinematic_run_without_posture_has_no_torques() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/sts49.json");
    let text = std::fs::read_to_string(path).expect("the shipped scenario is readable");
    let s = Scenario::from_json_str(&text, path).expect("the shipped scenario is valid");
    let opts = SimOptions {
        coupling: Coupling::Kinematic,
        integrator: None,
        posture: false,
        stop_at: Some(1.0),
    };
    let run = engines::simulate(EngineKind::Reference, &s, path, &opts, &mut |_| {})
        .expect("the run succeeds");
    assert!(run.torques_csv.is_none());
    assert!(run.series.torques.is_empty());
    let summary = run.series.summarize().expect("the series summarises");
    // The calibrated gap puts the left v-guide's first touch at 0.8 s, inside the 1 s run.
    let left = summary
        .contact
        .left_first
        .expect("the left v-guide touches");
    assert!((left - 0.8).abs() < 1e-3, "left first contact at {left} s");
}
