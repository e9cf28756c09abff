//! The roles found in the shipped scenario's astronaut.

use super::*;

#[test]
fn roles_of_the_shipped_astronaut() {
    let json = include_str!("../../../../assets/sts49.json");
    let s = scenario::Scenario::from_json_str(json, "assets/sts49.json").unwrap();
    let g = JointGroups::from_astronaut(&s.astronaut);
    assert_eq!(
        [&g.left_ankle, &g.left_knee, &g.left_hip, &g.left_shoulder],
        ["l_ankle", "l_knee", "l_hip", "l_shoulder"]
    );
    assert_eq!(
        g.upper_body,
        [
            "sacroiliac",
            "l_shoulder",
            "l_elbow",
            "l_wrist",
            "r_shoulder",
            "r_elbow",
            "r_wrist"
        ]
    );
    assert_eq!(g.elbow_pitch, ["l_elbow.pitch", "r_elbow.pitch"]);
    assert_eq!(g.fig3_dofs().count(), 6);
    assert!(JointGroups::is_dof_of("l_knee.pitch", "l_knee"));
    assert!(!JointGroups::is_dof_of("l_knee.pitch", "l_kn"));
}
