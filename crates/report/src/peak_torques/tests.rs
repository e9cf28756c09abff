//! Peaks per joint on constructed torque histories with known maxima.

use super::*;

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

#[test]
fn peak_is_the_largest_magnitude_over_dof_and_time() {
    let dof = names(&["l_ankle.roll", "l_ankle.yaw", "l_knee.pitch"]);
    let rows: [&[f64]; 3] = [&[1.0, -2.0, 0.5], &[-4.0, 3.0, 0.25], &[2.0, 3.5, -0.75]];
    let p = peak_per_joint(&dof, rows);
    assert_eq!(
        p,
        [("l_ankle".to_string(), 4.0), ("l_knee".to_string(), 0.75)]
    );
}

#[test]
fn no_samples_give_zero_peaks() {
    let p = peak_per_joint(&names(&["sacroiliac.roll"]), std::iter::empty::<&[f64]>());
    assert_eq!(p, [("sacroiliac".to_string(), 0.0)]);
}

#[test]
fn rows_pair_joints_by_name() {
    let a = [("l_hip".to_string(), 3.0), ("r_hip".to_string(), 5.0)];
    let b = [("r_hip".to_string(), 6.0), ("l_hip".to_string(), 2.0)];
    let rows = torque_rows(&a, &b);
    assert_eq!(rows.len(), 2);
    assert_eq!(
        rows[1],
        TorqueRow {
            joint: "r_hip".into(),
            reference: 5.0,
            rapier: 6.0
        }
    );
}
