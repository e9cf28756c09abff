//! `torques.csv` on every engine and coupling: the total per dof, then its static part (the palm
//! loads on the same postures, no motion) and its inertial part (the motion alone, no loads), an
//! independent pass; static + inertial = total to round-off.

use engines::SimOptions;
use scenario::{Coupling, EngineKind, Scenario};

/// Round-off of three inverse-dynamics passes (RNEA and the leg loop's 6 x 6 solve) on torques of
/// ~10 N m; printing is shortest round trip, so the text adds nothing.
const TOL_TORQUE_SPLIT: f64 = 1e-9;

/// Columns of `torques.csv` by name.
fn columns(csv: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = csv.lines();
    let header: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

#[test]
fn torques_csv_splits_every_joint_into_static_and_inertial_parts() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/sts49.json");
    let text = std::fs::read_to_string(path).expect("the shipped scenario is readable");
    let s = Scenario::from_json_str(&text, path).expect("the shipped scenario is valid");
    for (engine, coupling, stop) in [
        (EngineKind::Reference, Coupling::Kinematic, 2.0),
        (EngineKind::Rapier, Coupling::Kinematic, 2.0),
        (EngineKind::Reference, Coupling::Dynamic, 3.0),
    ] {
        let opts = SimOptions {
            coupling,
            integrator: None,
            posture: true,
            stop_at: Some(stop),
        };
        let run = engines::simulate(engine, &s, path, &opts, &mut |_| {}).expect("the run");
        let csv = run.torques_csv.expect("torques.csv");
        let (header, rows) = columns(&csv);
        let col = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .unwrap_or_else(|| panic!("{engine:?} {coupling:?}: no column `{name}`"))
        };
        let mut scale: f64 = 0.0;
        let mut worst: f64 = 0.0;
        let mut inertial: f64 = 0.0;
        for dof in s.astronaut.dof_names() {
            let (t, st, ine) = (
                col(&format!("tau.{dof}")),
                col(&format!("static.{dof}")),
                col(&format!("inertial.{dof}")),
            );
            for r in &rows {
                scale = scale.max(r[t].abs());
                inertial = inertial.max(r[ine].abs());
                worst = worst.max((r[t] - r[st] - r[ine]).abs());
            }
        }
        assert_eq!(header.len(), 1 + 3 * 31 + 12, "{engine:?} {coupling:?}");
        assert!(
            scale > 1.0 && inertial > 1e-3,
            "{engine:?} {coupling:?}: {scale} {inertial}"
        );
        assert!(
            worst <= TOL_TORQUE_SPLIT * scale,
            "{engine:?} {coupling:?}: {worst} N m of {scale}"
        );
    }
}
