//! The v-guide's mouth on rapier is the reference engine's: constructed states with both apexes
//! 1 cm past the ring face at radial offsets across the capture range get, from
//! `rapier_engine::task::forces`, exactly the forces of `task_physics::task_forces` (the
//! reference engine's call): zero outside the mouth, the law's value inside.
use nalgebra::{Isometry3, Vector3};
use rapier_engine::task::{forces, BodyMotion, ParryRing, TaskInputs};
use scenario::Scenario;

#[test]
fn the_mouth_gate_is_the_same_function_as_the_reference_engines() {
    let s = Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .unwrap();
    let range = s.contact.mouth.capture_range();
    let apex = s.bar.guide_left_body;
    let ring = &s.satellite.ring;
    let bar = BodyMotion {
        pose: Isometry3::identity(),
        velocity: Vector3::new(0.05, 0.0, 0.0),
        omega: Vector3::zeros(),
    };
    let inputs = TaskInputs {
        shoulder_mid: Vector3::new(-0.5, 0.0, -0.81),
        shoulder_mid_velocity: Vector3::zeros(),
        ring: ParryRing {
            radius: [None, None],
            gate: [true, true],
        },
        time: 1.0,
    };
    let (mut inside, mut outside) = (0, 0);
    for i in 0..=40 {
        let d_r = -0.1 + 0.005 * i as f64;
        // Ring face 1 cm behind the apexes, the ring axis r_s + d_r from the left apex (and so
        // r_s - d_r from the right one, 2.35 m = 2 r_s along the bar).
        let sat = BodyMotion {
            pose: Isometry3::translation(
                apex.x - 0.01 - ring.centre_body.x,
                apex.y,
                apex.z + ring.radius + d_r,
            ),
            velocity: Vector3::zeros(),
            omega: Vector3::new(0.1, 0.0, 0.0),
        };
        let rapier = forces(&s, &bar, &sat, &inputs);
        let reference = task_physics::task_forces(
            &s,
            inputs.time,
            &bar.state(),
            &sat.state(),
            &inputs.shoulder_mid,
            &inputs.shoulder_mid_velocity,
        );
        assert_eq!(rapier, reference, "d_r = {d_r}");
        for c in [&rapier.left, &rapier.right] {
            assert!(c.d_n > 0.0, "past the face");
            if c.d_r.abs() > range {
                assert_eq!(c.force, Vector3::zeros(), "d_r = {}", c.d_r);
                assert!(!c.in_contact);
                outside += 1;
            } else {
                assert!(c.in_contact && c.f_n > 0.0, "d_r = {}", c.d_r);
                inside += 1;
            }
        }
    }
    assert!(
        inside > 10 && outside > 10,
        "{inside} inside, {outside} outside"
    );
}
