//! `engines::simulate` with `SimOptions::posture` off: the run finishes and records the bar and
//! satellite; joint torques come with it exactly when every output instant has a posture (the
//! default arm extension solves it anyway; the inverse-dynamics pass needs it at every instant).

use engines::SimOptions;
use scenario::{Coupling, EngineKind, Scenario};

#[test]
fn kinematic_run_without_posture_recording_finishes() {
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
    let every_instant_posed = run.series.ik_residual.len() == run.series.t.len();
    assert_eq!(run.torques_csv.is_some(), every_instant_posed);
    assert_eq!(run.series.torques.is_empty(), !every_instant_posed);
    let summary = run.series.summarize().expect("the series summarises");
    // The calibrated gap puts the left v-guide's first touch at 0.8 s, inside the 1 s run.
    let left = summary
        .contact
        .left_first
        .expect("the left v-guide touches");
    assert!((left - 0.8).abs() < 1e-3, "left first contact at {left} s");
}
