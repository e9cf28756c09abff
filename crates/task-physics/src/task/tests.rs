//! The task forces on a ring geometry other than the exact circle: a per-side radius moves the
//! nearest ring point, a gated side exerts nothing and feeds no friction to the hand law.

use super::*;
use nalgebra::Vector3;

const ASSET: &str = include_str!("../../../../assets/sts49.json");
/// Radii and penetrations compared after a few sums: round-off only.
const TOL: f64 = 1e-12;

/// Per-side radius offset from the exact ring and per-side gate.
struct Offset {
    dr: [f64; 2],
    gate: [bool; 2],
}

impl ContactRing for Offset {
    fn contact_radius(&self, side: Side, ring: &Ring) -> f64 {
        ring.radius + self.dr[usize::from(side == Side::Right)]
    }

    fn can_touch(&self, side: Side) -> bool {
        self.gate[usize::from(side == Side::Right)]
    }
}

/// Both apexes 2 mm past the ring face, the satellite spinning at 0.1 rad/s (friction acts).
fn states(s: &Scenario) -> (BodyState, BodyState) {
    let bar = BodyState::at_rest(Vector3::new(0.0, 0.0, 0.81));
    let mut sat = BodyState::at_rest(Vector3::new(
        0.31 - 0.002 - s.satellite.ring.centre_body.x,
        0.0,
        0.0,
    ));
    sat.omega = Vector3::new(0.1, 0.0, 0.0);
    (bar, sat)
}

fn forces(s: &Scenario, ring: &impl ContactRing) -> TaskForces {
    let (bar, sat) = states(s);
    let mid = Vector3::new(-0.3, 1.2, 0.81);
    task_forces_on(s, ring, 0.0, &bar, &sat, &mid, &Vector3::zeros())
}

#[test]
fn the_exact_radius_gives_the_exact_rings_bits() {
    let s = Scenario::from_json_str(ASSET, "assets/sts49.json").unwrap();
    let open = Offset {
        dr: [0.0, 0.0],
        gate: [true, true],
    };
    assert_eq!(forces(&s, &open), forces(&s, &ExactRing));
}

#[test]
fn a_smaller_radius_shifts_the_radial_deviation_by_the_difference() {
    let s = Scenario::from_json_str(ASSET, "assets/sts49.json").unwrap();
    let exact = forces(&s, &ExactRing);
    let faceted = forces(
        &s,
        &Offset {
            dr: [-1e-4, 0.0],
            gate: [true, true],
        },
    );
    assert!((faceted.left.d_r - (exact.left.d_r + 1e-4)).abs() < TOL);
    assert_eq!(faceted.right, exact.right);
    // The hand law keeps the scenario's ring radius: only the left friction input differs.
    assert_eq!(faceted.hand.e, exact.hand.e);
}

#[test]
fn a_gated_side_exerts_nothing_and_feeds_no_friction() {
    let s = Scenario::from_json_str(ASSET, "assets/sts49.json").unwrap();
    let exact = forces(&s, &ExactRing);
    assert!(exact.left.in_contact && exact.left.f_t != 0.0);
    let gated = forces(
        &s,
        &Offset {
            dr: [0.0, 0.0],
            gate: [false, true],
        },
    );
    assert!(!gated.left.in_contact);
    assert_eq!(gated.left.force, Vector3::zeros());
    assert_eq!(gated.left.d_n, exact.left.d_n);
    assert_eq!(gated.right, exact.right);
    // The hand law sees only the right side's friction.
    let (bar, sat) = states(&s);
    let ring = &s.satellite.ring;
    let n = Unit::new_normalize(sat.vector_world(ring.normal_body.as_ref()));
    let hand = hand_forces(
        &s.hand,
        0.0,
        &bar,
        &s.bar,
        &n,
        ring.radius,
        exact.hand.e,
        exact.hand.e_dot,
        &Vector3::zeros(),
        &exact.right.friction_on_bar(),
    );
    assert_eq!(gated.hand, hand);
    assert_ne!(gated.hand, exact.hand);
}
