//! Unit tests of the task laws against hand-computed cases.

use crate::*;
use nalgebra::{UnitQuaternion, Vector3};
use scenario::{Scenario, Side};

const ASSET: &str = include_str!("../../../assets/sts49.json");
/// Hand-computed cases: only round-off of a few products and sums.
const TOL: f64 = 1e-12;

fn sts49() -> Scenario {
    Scenario::from_json_str(ASSET, "assets/sts49.json").unwrap()
}

/// Bar with its wheel centre at (0.31, 0, 0) on the satellite's spin axis; the satellite placed so
/// that the v-guide apexes are `depth` past the ring face (negative: a gap), spinning `spin` about
/// +X (rad/s) and receding at `recede` m/s along +X.
fn setup(s: &Scenario, depth: f64, spin: f64, recede: f64, bar_dz: f64) -> (BodyState, BodyState) {
    let bar = BodyState::at_rest(Vector3::new(0.0, 0.0, 0.81 + bar_dz));
    let ring_x = 0.31 - depth;
    let mut sat = BodyState::at_rest(Vector3::new(
        ring_x - s.satellite.ring.centre_body.x,
        0.0,
        0.0,
    ));
    sat.omega = Vector3::new(spin, 0.0, 0.0);
    sat.velocity = Vector3::new(recede, 0.0, 0.0);
    (bar, sat)
}

fn contact(s: &Scenario, bar: &BodyState, sat: &BodyState, side: Side) -> ContactForce {
    let apex = match side {
        Side::Left => s.bar.guide_left_body,
        _ => s.bar.guide_right_body,
    };
    contact_force(bar, &apex, sat, &s.satellite.ring, &s.contact)
}

#[track_caller]
fn close(a: f64, b: f64) {
    assert!((a - b).abs() <= TOL * b.abs().max(1.0), "{a} != {b}");
}

#[track_caller]
fn close_v(a: Vector3<f64>, b: Vector3<f64>) {
    assert!((a - b).norm() <= TOL * b.norm().max(1.0), "{a} != {b}");
}

#[test]
fn penetration_gives_the_normal_spring_force() {
    let s = sts49();
    let (bar, sat) = setup(&s, 0.01, 0.0, 0.0, 0.0);
    for side in [Side::Left, Side::Right] {
        let c = contact(&s, &bar, &sat, side);
        assert!(c.in_contact && c.radial_active);
        close(c.d_n, 0.01);
        close(c.d_r, 0.0);
        close(c.f_n, s.contact.k_normal * 0.01);
        // The ring pushes the bar back toward the astronaut (-X), at the apex.
        close_v(c.force, Vector3::new(-s.contact.k_normal * 0.01, 0.0, 0.0));
        let apex = if side == Side::Left { -1.175 } else { 1.175 };
        close_v(c.point, Vector3::new(0.31, 0.0, apex));
        close_v(c.ring_point, Vector3::new(0.30, 0.0, apex));
        assert_eq!(c.f_t, 0.0);
    }
}

#[test]
fn normal_damper_uses_the_relative_velocity_and_never_pulls() {
    let s = sts49();
    // Receding satellite: d_n' = -0.02 m/s.
    let (bar, sat) = setup(&s, 0.01, 0.0, 0.02, 0.0);
    let c = contact(&s, &bar, &sat, Side::Left);
    close(c.d_n_rate, -0.02);
    close(c.f_n, s.contact.k_normal * 0.01 - s.contact.b_normal * 0.02);
    // Shallow penetration, fast recession: spring + damper < 0, clipped to zero (no pull).
    let (bar, sat) = setup(&s, 0.0005, 0.0, 0.02, 0.0);
    let c = contact(&s, &bar, &sat, Side::Left);
    assert!(c.in_contact);
    assert!(s.contact.k_normal * 0.0005 - s.contact.b_normal * 0.02 < 0.0);
    assert_eq!(c.f_n, 0.0);
    assert_eq!(c.force, Vector3::zeros());
}

#[test]
fn separation_gives_no_force() {
    let s = sts49();
    let (bar, sat) = setup(&s, -0.01, 0.1, -0.05, 0.03);
    for side in [Side::Left, Side::Right] {
        let c = contact(&s, &bar, &sat, side);
        assert!(!c.in_contact && !c.radial_active);
        close(c.d_n, -0.01);
        assert_eq!(c.force, Vector3::zeros());
    }
}

#[test]
fn radial_spring_restores_inside_the_mouth() {
    let s = sts49();
    // Bar moved 0.03 m to the left (-Z): left apex outside the circle, right apex inside.
    let (bar, sat) = setup(&s, 0.01, 0.0, 0.0, -0.03);
    let left = contact(&s, &bar, &sat, Side::Left);
    let right = contact(&s, &bar, &sat, Side::Right);
    close(left.d_r, 0.03);
    close(right.d_r, -0.03);
    // Both push the bar back toward +Z.
    close(left.force.z, s.contact.k_radial * 0.03);
    close(right.force.z, s.contact.k_radial * 0.03);
}

/// The mouth's edge: 1 mm inside the capture range the law acts in full, 1 mm outside no component
/// of the force acts (the guide has missed the lip), whatever the penetration and rates.
#[test]
fn no_force_outside_the_mouth_and_the_full_law_inside() {
    let s = sts49();
    let range = s.contact.mouth.capture_range();
    close(range, 0.05);
    let spin = s.satellite.spin_rate;
    // Outside: the bar 1 mm beyond the range to the left, both apexes off the lip.
    let (bar, sat) = setup(&s, 0.02, spin, -0.01, -(range + 1e-3));
    for side in [Side::Left, Side::Right] {
        let c = contact(&s, &bar, &sat, side);
        assert!(c.d_n > 0.0 && c.d_r.abs() > range);
        assert!(!c.in_contact && !c.radial_active);
        assert_eq!((c.f_n, c.f_r, c.f_t), (0.0, 0.0, 0.0));
        assert_eq!(c.force, Vector3::zeros());
    }
    // Inside: 1 mm within the range, the law's value.
    let (bar, sat) = setup(&s, 0.02, spin, -0.01, -(range - 1e-3));
    let c = contact(&s, &bar, &sat, Side::Left);
    assert!(c.in_contact && c.radial_active);
    close(c.d_r, range - 1e-3);
    close(c.d_n_rate, 0.01);
    close(c.f_n, s.contact.k_normal * 0.02 + s.contact.b_normal * 0.01);
    close(c.f_r, -s.contact.k_radial * (range - 1e-3));
    close(c.f_t.abs(), s.contact.mu * c.f_n);
    // The law's test is the mouth's own.
    assert_eq!(c.in_contact, s.contact.mouth.holds(c.d_n, c.d_r));
}

/// The ungated comparison option keeps the normal force off the lip (and the radial spring off).
#[test]
fn ungated_option_keeps_the_normal_law_off_the_lip() {
    let mut s = sts49();
    s.contact.normal_gate = scenario::NormalGate::Ungated;
    let (bar, sat) = setup(&s, 0.01, 0.0, 0.0, -0.06);
    let left = contact(&s, &bar, &sat, Side::Left);
    assert!(left.in_contact && !left.radial_active);
    assert_eq!(left.f_r, 0.0);
    close(left.f_n, s.contact.k_normal * 0.01);
}

/// Hunt-Crossley: the spring alone at zero rate, the damping grows with penetration, and the force
/// vanishes as the penetration does whatever the approach speed (no step at touch-down).
#[test]
fn hunt_crossley_normal_force_is_continuous_at_touch_down() {
    let mut s = sts49();
    let alpha = 0.95;
    s.contact.model = scenario::ContactModel::HuntCrossley { alpha };
    let k = s.contact.k_normal;
    close(normal_force(&s.contact, 0.01, 0.0), k * 0.01);
    close(
        normal_force(&s.contact, 0.01, 0.3),
        k * 0.01 * (1.0 + 1.5 * alpha * 0.3),
    );
    for rate in [0.01, 0.27, 1.0] {
        let f = normal_force(&s.contact, 1e-9, rate);
        assert!(f < 1e-5, "{f} N at 1 nm and {rate} m/s");
    }
    // Separating fast from a shallow penetration: clipped at zero, never a pull.
    assert_eq!(normal_force(&s.contact, 0.01, -1.0), 0.0);
    // The linear law steps to B_n d_n' at touch-down.
    let linear = sts49();
    close(
        normal_force(&linear.contact, 0.0, 0.27),
        linear.contact.b_normal * 0.27,
    );
}

fn guide(d_n: f64, d_r: f64, in_contact: bool) -> GuideState {
    GuideState {
        d_n,
        d_r,
        in_contact,
    }
}

/// A seated guide whose lip slides out of the mouth past the ring face: lost where |d_r| crosses
/// the range, interpolated between the two observations.
#[test]
fn capture_lost_when_the_lip_leaves_the_mouth() {
    let s = sts49();
    let mut w = CaptureWatch::new(&s.contact);
    let away = guide(-0.1, 0.0, false);
    assert_eq!(w.observe(0.0, [guide(0.01, 0.04, true), away]), None);
    let loss = w
        .observe(0.01, [guide(0.01, 0.07, false), away])
        .expect("lost");
    assert_eq!(loss.side, Side::Left);
    assert_eq!(loss.cause, LossCause::LeftMouth);
    close(loss.time, 0.005);
    // Reported once.
    assert_eq!(w.observe(0.02, [guide(0.01, 0.08, false), away]), None);
    assert_eq!(w.lost(), Some(loss));
}

/// A guide that crosses the ring plane beside the lip: lost where d_n crosses zero.
#[test]
fn capture_lost_when_a_guide_passes_the_ring_plane_outside_the_mouth() {
    let s = sts49();
    let mut w = CaptureWatch::new(&s.contact);
    let seated = guide(0.01, 0.0, true);
    assert_eq!(w.observe(3.0, [seated, guide(-0.003, 0.11, false)]), None);
    let loss = w
        .observe(3.01, [seated, guide(0.001, 0.11, false)])
        .expect("lost");
    assert_eq!(loss.side, Side::Right);
    assert_eq!(loss.cause, LossCause::PassedOutsideMouth);
    close(loss.time, 3.0075);
    // Backing off outside the mouth is not a loss (the guide can come back).
    let mut w = CaptureWatch::new(&s.contact);
    assert_eq!(w.observe(0.0, [guide(-0.01, 0.2, false), seated]), None);
    assert_eq!(w.observe(0.01, [guide(-0.02, 0.3, false), seated]), None);
    // The ungated law acts off the lip: nothing is ever lost.
    let mut ungated = s.contact;
    ungated.normal_gate = scenario::NormalGate::Ungated;
    let mut w = CaptureWatch::new(&ungated);
    w.observe(0.0, [seated, seated]);
    assert_eq!(w.observe(0.01, [guide(0.5, 0.3, true), seated]), None);
}

/// The contact indicator is positive only while the law's gate is open.
#[test]
fn contact_indicator_is_positive_only_where_force_is_carried() {
    let s = sts49();
    let (bar, sat) = setup(&s, 0.02, 0.0, 0.0, -0.2);
    let off_lip = ContactSample::from(&contact(&s, &bar, &sat, Side::Left));
    assert!(off_lip.d_n > 0.0);
    assert_eq!(off_lip.carrying_indicator(), 0.0);
    let (bar, sat) = setup(&s, 0.02, 0.0, 0.0, 0.0);
    let seated = ContactSample::from(&contact(&s, &bar, &sat, Side::Left));
    close(seated.carrying_indicator(), 0.02);
    let (bar, sat) = setup(&s, -0.02, 0.0, 0.0, 0.0);
    let gap = ContactSample::from(&contact(&s, &bar, &sat, Side::Left));
    close(gap.carrying_indicator(), -0.02);
}

#[test]
fn friction_drags_the_bar_with_the_ring_for_both_spin_senses() {
    let s = sts49();
    let spin = s.satellite.spin_rate; // 1 rpm: rim speed 0.123 m/s >> v_reg
    for sense in [1.0, -1.0] {
        let (bar, sat) = setup(&s, 0.01, sense * spin, 0.0, 0.0);
        let f = s.contact.mu * s.contact.k_normal * 0.01;
        // +X spin moves the ring up (+Y) at the left guide (Z < 0) and down at the right one.
        let left = contact(&s, &bar, &sat, Side::Left);
        let right = contact(&s, &bar, &sat, Side::Right);
        close_v(left.friction_on_bar(), Vector3::new(0.0, sense * f, 0.0));
        close_v(right.friction_on_bar(), Vector3::new(0.0, -sense * f, 0.0));
        // On the satellite the friction moment opposes the spin: spin-down.
        let tau_sat = sat.torque_about_com(&left.point, &left.force_on_satellite())
            + sat.torque_about_com(&right.point, &right.force_on_satellite());
        assert!(tau_sat.x * sense < 0.0, "{tau_sat}");
        close(tau_sat.x, -sense * 2.0 * f * 1.175);
    }
}

#[test]
fn friction_is_linear_below_the_regularisation_speed() {
    let s = sts49();
    let spin = 0.5 * s.contact.v_reg / 1.175; // rim speed v_reg / 2 at the guides
    let (bar, sat) = setup(&s, 0.01, spin, 0.0, 0.0);
    let c = contact(&s, &bar, &sat, Side::Left);
    close(c.v_t.abs(), 0.5 * s.contact.v_reg);
    close(c.f_t.abs(), 0.5 * s.contact.mu * c.f_n);
}

#[test]
fn contact_law_is_invariant_under_the_rings_rotation() {
    // The ring is a circle: spinning the satellite about its axis changes nothing geometric.
    let s = sts49();
    let (bar, sat) = setup(&s, 0.01, 0.0, 0.0, -0.02);
    let mut turned = sat;
    turned.orientation = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 1.234);
    for side in [Side::Left, Side::Right] {
        let a = contact(&s, &bar, &sat, side);
        let b = contact(&s, &bar, &turned, side);
        close(a.d_n, b.d_n);
        close(a.d_r, b.d_r);
        close_v(a.force, b.force);
    }
}

mod properties {
    //! Properties of the contact law over random poses and twists (proptest, fixed seed).

    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed};

    /// Moments of forces of order 10 N at lever arms of order 1 m: round-off only.
    const TOL_MOMENT: f64 = 1e-12;

    fn config() -> Config {
        Config {
            cases: 512,
            rng_seed: RngSeed::Fixed(0x5EED_0001),
            failure_persistence: None,
            ..Config::default()
        }
    }

    fn vec3(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_map(move |(x, y, z)| Vector3::new(x, y, z) * scale)
    }

    prop_compose! {
        /// Bar and satellite near contact: depth -2..2 cm, sideways -4..4 cm, small attitudes,
        /// any spin up to 0.2 rad/s, random twists.
        fn near_contact()(
            depth in -0.02..0.02f64,
            spin in -0.2..0.2f64,
            recede in -0.05..0.05f64,
            dz in -0.04..0.04f64,
            bar_att in vec3(0.05),
            sat_att in vec3(0.05),
            bar_v in vec3(0.05),
            bar_w in vec3(0.1),
            sat_w in vec3(0.01),
        ) -> (BodyState, BodyState) {
            let s = sts49();
            let (mut bar, mut sat) = setup(&s, depth, spin, recede, dz);
            bar.orientation = UnitQuaternion::from_scaled_axis(bar_att);
            sat.orientation = UnitQuaternion::from_scaled_axis(sat_att);
            bar.velocity = bar_v;
            bar.omega = bar_w;
            sat.omega += sat_w;
            (bar, sat)
        }
    }

    proptest! {
        #![proptest_config(config())]

        #[test]
        fn the_force_pair_conserves_momentum((bar, sat) in near_contact()) {
            // d/dt of the total angular momentum about the origin:
            // (x_bar x F + tau_bar) + (x_sat x (-F) + tau_sat) = 0, as the pair is collinear.
            let s = sts49();
            for side in [Side::Left, Side::Right] {
                let c = contact(&s, &bar, &sat, side);
                let total = bar.position.cross(&c.force)
                    + bar.torque_about_com(&c.point, &c.force)
                    + sat.position.cross(&c.force_on_satellite())
                    + sat.torque_about_com(&c.point, &c.force_on_satellite());
                prop_assert!(total.norm() <= TOL_MOMENT * 10.0 * c.force.norm().max(1.0), "{}", total);
            }
        }

        #[test]
        fn normal_pushes_friction_dissipates_radial_restores((bar, sat) in near_contact()) {
            let s = sts49();
            for side in [Side::Left, Side::Right] {
                let c = contact(&s, &bar, &sat, side);
                prop_assert!(c.f_n >= 0.0);
                // Friction power on the sliding motion is never positive (eq. 3 opposes sliding).
                prop_assert!(c.f_t * c.v_t <= 0.0);
                prop_assert!(c.f_t.abs() <= s.contact.mu * c.f_n * (1.0 + 1e-15));
                // The radial spring part pulls the apex back toward the circle.
                let spring = -s.contact.k_radial * c.d_r;
                let damper = -s.contact.b_radial * c.d_r_rate;
                if c.radial_active {
                    prop_assert!((c.f_r - spring - damper).abs() <= 1e-12);
                    prop_assert!(spring * c.d_r <= 0.0);
                } else {
                    prop_assert_eq!(c.f_r, 0.0);
                }
                // Out of contact nothing acts.
                if !c.in_contact {
                    prop_assert_eq!(c.force, Vector3::zeros());
                }
                // n, r, t are an orthonormal right-handed frame.
                let (n, r, t) = (c.n.into_inner(), c.r.into_inner(), c.t.into_inner());
                prop_assert!((n.cross(&r) - t).norm() < 1e-12 && n.dot(&r).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn arm_extension_and_its_rate() {
    let (e, e_dot) = arm_extension(
        &Vector3::zeros(),
        &Vector3::zeros(),
        &Vector3::new(0.3, 0.4, 0.0),
        &Vector3::new(0.3, 0.0, 0.0),
    );
    close(e, 0.5);
    close(e_dot, 0.3 * 0.3 / 0.5);
}

#[test]
fn normal_push_follows_eq_4_with_either_sign() {
    let s = sts49();
    let mut h = s.hand;
    // 0.16 m of reach left, extending at 0.1 m/s.
    close(normal_push(&h, 0.51, 0.1), h.c_p * 0.16 + h.c_d * 0.1);
    h.c_d_sign = -1.0;
    close(normal_push(&h, 0.51, 0.1), h.c_p * 0.16 - h.c_d * 0.1);
}

#[test]
fn push_ramps_linearly_from_zero_and_only_the_push() {
    // T = 0 is eq. 4 as printed at every instant; T = 2 s scales the whole eq. 4 force (both
    // terms) by t / T up to T, then by 1; the eq. 5 tangential forces are not ramped.
    let s = sts49();
    let mut h = s.hand;
    for t in [-1.0, 0.0, 0.3, 5.0] {
        assert_eq!(push_ramp(&h, t), 1.0, "T = 0 at t = {t}");
    }
    h.push_ramp_time = 2.0;
    assert_eq!(push_ramp(&h, -0.1), 0.0);
    assert_eq!(push_ramp(&h, 0.0), 0.0);
    close(push_ramp(&h, 0.5), 0.25);
    close(push_ramp(&h, 1.5), 0.75);
    assert_eq!(push_ramp(&h, 2.0), 1.0);
    assert_eq!(push_ramp(&h, 7.0), 1.0);
    let (bar, sat) = setup(&s, 0.01, s.satellite.spin_rate, 0.0, 0.0);
    let left = contact(&s, &bar, &sat, Side::Left);
    let right = contact(&s, &bar, &sat, Side::Right);
    let n = nalgebra::Unit::new_normalize(sat.vector_world(s.satellite.ring.normal_body.as_ref()));
    let at = |hand: &scenario::Hand, t: f64| {
        hand_forces(
            hand,
            t,
            &bar,
            &s.bar,
            &n,
            s.satellite.ring.radius,
            0.55,
            0.2,
            &left.friction_on_bar(),
            &right.friction_on_bar(),
        )
    };
    let full = at(&s.hand, 0.5);
    let ramped = at(&h, 0.5);
    close(full.f_normal, normal_push(&s.hand, 0.55, 0.2));
    close(ramped.f_normal, 0.25 * full.f_normal);
    close_v(ramped.push, full.push * 0.25);
    assert_eq!((ramped.h_left, ramped.h_right), (full.h_left, full.h_right));
    assert_eq!(at(&h, 3.0), full);
}

#[test]
fn eq_5_by_hand() {
    // F_tL = 2.5 N up on the left, F_tR = 2.5 N down on the right, r_s = 1.175, r_w = 0.145:
    // F_HtR = ((1.03)(2.5) + (1.32)(2.5)) / 0.29 = 20.2586... N, upward (opposite to F_tR).
    let (h_l, h_r) = counter_rotary_forces(1.175, 0.145, 2.5, -2.5);
    close(h_r, (1.03 * 2.5 + 1.32 * 2.5) / 0.29);
    close(h_l, -h_r);
}

#[test]
fn hand_forces_cancel_the_friction_moment_and_force() {
    // Full laws, both guides in contact and only the left one: the friction plus the
    // counter-rotary hand forces leave no moment about the bar's forward axis through the wheel
    // centre and no force along the bar's y axis (eq. 5; the apexes sit r_s from the wheel centre).
    let s = sts49();
    let (bar, sat) = setup(&s, 0.01, s.satellite.spin_rate, 0.0, 0.0);
    let left = contact(&s, &bar, &sat, Side::Left);
    let right = contact(&s, &bar, &sat, Side::Right);
    let n = nalgebra::Unit::new_normalize(sat.vector_world(s.satellite.ring.normal_body.as_ref()));
    for right_friction in [right.friction_on_bar(), Vector3::zeros()] {
        let h = hand_forces(
            &s.hand,
            0.0,
            &bar,
            &s.bar,
            &n,
            s.satellite.ring.radius,
            0.51,
            0.0,
            &left.friction_on_bar(),
            &right_friction,
        );
        let wheel = h.wheel_centre;
        let moment = (left.point - wheel).cross(&left.friction_on_bar())
            + (right.point - wheel).cross(&right_friction)
            + h.torque_about(&wheel);
        let force = left.friction_on_bar() + right_friction + h.total_force() - h.push;
        close(moment.x, 0.0);
        close(force.y, 0.0);
        // The push is along -n (toward the satellite, +X) at the wheel centre, split equally
        // between the palms, so it adds no moment about the wheel centre.
        close_v(h.push, Vector3::new(h.f_normal, 0.0, 0.0));
        close(h.f_normal, s.hand.c_p * (s.hand.reach - 0.51));
        let palms = h.palm_forces();
        close_v(palms[0].1 + palms[1].1, h.total_force());
        close_v(
            (palms[0].0 - wheel).cross(&(h.push * 0.5))
                + (palms[1].0 - wheel).cross(&(h.push * 0.5)),
            Vector3::zeros(),
        );
    }
}

#[test]
fn joint_law_pd_and_stops() {
    close(pd_torque(2.0, 0.5, 0.3, 0.1, 0.2), -2.0 * 0.2 - 0.5 * 0.2);
    close(stop_torque(1000.0, 1.2, (-1.0, 1.0)), -200.0);
    close(stop_torque(1000.0, -1.1, (-1.0, 1.0)), 100.0);
    assert_eq!(stop_torque(1000.0, 0.9, (-1.0, 1.0)), 0.0);
    // The asset's initial posture is the bias posture and inside every limit: no torque at rest.
    let s = sts49();
    let a = &s.astronaut;
    let q = a.initial_coordinates();
    let zero = vec![0.0; a.n_dof()];
    let mut tau = vec![f64::NAN; a.n_dof()];
    passive_torques(a, &q, &zero, &mut tau);
    assert!(tau.iter().all(|t| *t == 0.0), "{tau:?}");
    // Push the right elbow 10 deg past its 142 deg flexion limit.
    let i = a.dof_offset(a.joint_index("r_elbow").unwrap());
    let mut q2 = q.clone();
    let lim = a.joints[a.joint_index("r_elbow").unwrap()].limits[0].1;
    q2[i] = lim + 10f64.to_radians();
    passive_torques(a, &q2, &zero, &mut tau);
    let k = a.joint("r_elbow").unwrap().stiffness;
    close(tau[i], -k * (q2[i] - q[i]) - a.k_stop * 10f64.to_radians());
    assert_eq!(stiffness_weights(a).len(), 31);
}

#[test]
fn contact_intervals_from_samples() {
    let mut log = ContactLog::new();
    let pattern = [
        (false, false),
        (false, false),
        (true, false),
        (true, true),
        (false, true),
        (true, true),
    ];
    for (k, (l, r)) in pattern.iter().enumerate() {
        log.push(k as f64 * 0.1, *l, *r);
    }
    log.finish();
    assert_eq!(
        log.left.intervals,
        vec![(0.2, 0.30000000000000004), (0.5, 0.5)]
    );
    assert!(log.left.open_at_end);
    assert_eq!(log.right.intervals, vec![(0.30000000000000004, 0.5)]);
    assert_eq!(log.any.intervals, vec![(0.2, 0.5)]);
    assert_eq!(log.any.first_touch(), Some(0.2));
    assert_eq!(log.any.last_touch(), Some(0.5));
    close(log.left.total_duration(), 0.1);
}

fn sample_trajectory() -> Trajectory {
    let s = sts49();
    let names = s.astronaut.dof_names();
    let n = names.len();
    let mut samples = Vec::new();
    for k in 0..3 {
        let t = k as f64 * 0.01;
        let (mut bar, sat) = setup(&s, 0.01 + t, 0.1047, 1e-300, 0.01);
        bar.orientation = UnitQuaternion::from_scaled_axis(Vector3::new(0.1, -0.2, 0.3 + t));
        let left = contact(&s, &bar, &sat, Side::Left);
        let right = contact(&s, &bar, &sat, Side::Right);
        let n_w =
            nalgebra::Unit::new_normalize(sat.vector_world(s.satellite.ring.normal_body.as_ref()));
        let h = hand_forces(
            &s.hand,
            0.0,
            &bar,
            &s.bar,
            &n_w,
            1.175,
            0.51 + t,
            0.1,
            &left.friction_on_bar(),
            &right.friction_on_bar(),
        );
        samples.push(Sample {
            t,
            bar,
            satellite: sat,
            contact: [(&left).into(), (&right).into()],
            hand: HandSample::commanded(&h),
            q: (0..n)
                .map(|i| (i as f64 + t) * std::f64::consts::PI / 7.0)
                .collect(),
            qd: (0..n).map(|i| -0.1 + 0.2 * i as f64).collect(),
            qdd: (0..n).map(|i| 1.0 / (i as f64 + 3.0)).collect(),
        });
    }
    Trajectory {
        dof_names: names,
        samples,
    }
}

#[test]
fn trajectory_csv_round_trips_bit_for_bit() {
    let traj = sample_trajectory();
    let mut buf = Vec::new();
    traj.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert_eq!(text.lines().count(), 4);
    let header = text.lines().next().unwrap();
    assert_eq!(header.split(',').count(), 1 + 26 + 24 + 15 + 3 * 31);
    assert!(header.starts_with("t,bar.x,bar.y,bar.z,bar.qw"));
    assert!(header.ends_with("qdd.r_wrist.yaw,qdd.r_wrist.pitch"));
    let back = Trajectory::read_csv(&text).unwrap();
    assert_eq!(back, traj);
    let bits = |t: &Trajectory| -> Vec<u64> {
        t.samples
            .iter()
            .flat_map(|s| {
                s.q.iter()
                    .chain(s.bar.orientation.coords.iter())
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    assert_eq!(bits(&back), bits(&traj));
}

#[test]
fn trajectory_csv_errors_name_line_and_column() {
    let traj = sample_trajectory();
    let mut buf = Vec::new();
    traj.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let bad_header = text.replacen("bar.qw", "bar.w", 1);
    assert_eq!(
        Trajectory::read_csv(&bad_header).unwrap_err().to_string(),
        "trajectory csv header: column 5: expected `bar.qw`, found `bar.w`"
    );
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut fields: Vec<String> = lines[2].split(',').map(String::from).collect();
    fields[1] = "abc".into();
    lines[2] = fields.join(",");
    assert_eq!(
        Trajectory::read_csv(&lines.join("\n"))
            .unwrap_err()
            .to_string(),
        "trajectory csv line 3, column `bar.x`: `abc` is not a number"
    );
    assert_eq!(
        Trajectory::read_csv("").unwrap_err(),
        TrajectoryError::Empty
    );
}

#[test]
fn trajectory_csv_quotes_names_with_commas_and_quotes() {
    let mut traj = sample_trajectory();
    traj.dof_names[0] = "l_ankle,roll".into();
    traj.dof_names[1] = "say \"pitch\"".into();
    let mut buf = Vec::new();
    traj.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.contains(",\"q.l_ankle,roll\",\"q.say \"\"pitch\"\"\",q.l_ankle.pitch,"),
        "{header}"
    );
    assert!(header.contains(",\"qdd.l_ankle,roll\","), "{header}");
    let back = Trajectory::read_csv(&text).unwrap();
    assert_eq!(back.dof_names, traj.dof_names);
    assert_eq!(back, traj);
}

#[test]
fn trajectory_csv_row_errors_count_physical_lines() {
    let traj = sample_trajectory();
    let mut buf = Vec::new();
    traj.write_csv(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    // A blank line is skipped but still counted, so the short row below is on line 4.
    lines.insert(1, String::new());
    let short: Vec<&str> = lines[3].split(',').take(40).collect();
    lines[3] = short.join(",");
    let err = Trajectory::read_csv(&lines.join("\n")).unwrap_err();
    assert_eq!(
        err.to_string(),
        "trajectory csv line 4, column `right.d_n`: expected 159 fields, found 40"
    );
    // Quoted numbers are numbers.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut fields: Vec<String> = lines[1].split(',').map(String::from).collect();
    fields[0] = format!("\"{}\"", fields[0]);
    lines[1] = fields.join(",");
    assert_eq!(Trajectory::read_csv(&lines.join("\n")).unwrap(), traj);
}

/// Time derivatives of two `Free` bodies: (velocity, omega, force, torque), world.
type Rates = [(Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>); 2];

/// State of one free body for the test integrator: position, orientation, linear and angular
/// momentum (world).
#[derive(Clone, Copy)]
struct Free {
    x: Vector3<f64>,
    q: UnitQuaternion<f64>,
    p: Vector3<f64>,
    l: Vector3<f64>,
}

fn body_state(f: &Free, mass: f64, inertia_body: &nalgebra::Matrix3<f64>) -> BodyState {
    let r = f.q.to_rotation_matrix();
    let i_world = r.matrix() * inertia_body * r.matrix().transpose();
    BodyState {
        position: f.x,
        orientation: f.q,
        velocity: f.p / mass,
        omega: i_world.try_inverse().unwrap() * f.l,
    }
}

/// The outcome of a free flight of bar and satellite under the contact law alone.
struct Flight {
    start: [Free; 2],
    end: [Free; 2],
    log: ContactLog,
    /// Kinetic + contact-spring energy at each step, J.
    energy: Vec<f64>,
}

/// Bar and satellite as free bodies under the contact law only (hands off), integrated by RK4 with
/// the momenta as state (dt = 1 ms, 3 s): the bar, thrown at 0.05 m/s at the spinning satellite
/// 1 cm away (and `bar_dz` to the side), touches, slides and bounces back.
fn fly(s: &Scenario, bar_dz: f64) -> Flight {
    let (bar0, sat0) = setup(s, -0.01, s.satellite.spin_rate, 0.0, bar_dz);
    let (mb, ms) = (s.bar.mass, s.satellite.mass);
    let (ib, is) = (s.bar.inertia, s.satellite.inertia);
    let start = [
        Free {
            x: bar0.position,
            q: bar0.orientation,
            p: Vector3::new(0.05, 0.0, 0.0) * mb,
            l: Vector3::zeros(),
        },
        Free {
            x: sat0.position,
            q: sat0.orientation,
            p: Vector3::zeros(),
            l: is * Vector3::new(s.satellite.spin_rate, 0.0, 0.0),
        },
    ];
    let contacts = |st: &[Free; 2]| {
        let bar = body_state(&st[0], mb, &ib);
        let sat = body_state(&st[1], ms, &is);
        let l = contact_force(
            &bar,
            &s.bar.guide_left_body,
            &sat,
            &s.satellite.ring,
            &s.contact,
        );
        let r = contact_force(
            &bar,
            &s.bar.guide_right_body,
            &sat,
            &s.satellite.ring,
            &s.contact,
        );
        (bar, sat, [l, r])
    };
    // d/dt of (x, q, p, L) for both bodies, as (v, omega, F, tau).
    let deriv = |st: &[Free; 2]| -> Rates {
        let (bar, sat, cs) = contacts(st);
        let mut wb = (Vector3::zeros(), Vector3::zeros());
        let mut ws = (Vector3::zeros(), Vector3::zeros());
        for c in &cs {
            wb.0 += c.force;
            wb.1 += bar.torque_about_com(&c.point, &c.force);
            ws.0 += c.force_on_satellite();
            ws.1 += sat.torque_about_com(&c.point, &c.force_on_satellite());
        }
        [
            (bar.velocity, bar.omega, wb.0, wb.1),
            (sat.velocity, sat.omega, ws.0, ws.1),
        ]
    };
    let advance = |st: &[Free; 2], k: &Rates, h: f64| {
        let mut out = *st;
        for i in 0..2 {
            out[i].x += k[i].0 * h;
            out[i].q = UnitQuaternion::from_scaled_axis(k[i].1 * h) * st[i].q;
            out[i].p += k[i].2 * h;
            out[i].l += k[i].3 * h;
        }
        out
    };
    let energy = |st: &[Free; 2]| {
        let (bar, sat, cs) = contacts(st);
        let kinetic = 0.5 * (st[0].p.norm_squared() / mb + st[1].p.norm_squared() / ms)
            + 0.5 * (bar.omega.dot(&st[0].l) + sat.omega.dot(&st[1].l));
        let spring: f64 = cs
            .iter()
            .filter(|c| c.in_contact)
            .map(|c| {
                let radial = if c.radial_active {
                    s.contact.k_radial * c.d_r * c.d_r
                } else {
                    0.0
                };
                0.5 * (s.contact.k_normal * c.d_n * c.d_n + radial)
            })
            .sum();
        kinetic + spring
    };
    let dt = 1e-3;
    let mut st = start;
    let mut log = ContactLog::new();
    let mut energies = vec![energy(&st)];
    for step in 0..3000 {
        // RK4; the orientation is advanced by the exponential map of the stage's omega.
        let k1 = deriv(&st);
        let k2 = deriv(&advance(&st, &k1, dt / 2.0));
        let k3 = deriv(&advance(&st, &k2, dt / 2.0));
        let k4 = deriv(&advance(&st, &k3, dt));
        let mut avg = k1;
        for i in 0..2 {
            avg[i].0 = (k1[i].0 + k2[i].0 * 2.0 + k3[i].0 * 2.0 + k4[i].0) / 6.0;
            avg[i].1 = (k1[i].1 + k2[i].1 * 2.0 + k3[i].1 * 2.0 + k4[i].1) / 6.0;
            avg[i].2 = (k1[i].2 + k2[i].2 * 2.0 + k3[i].2 * 2.0 + k4[i].2) / 6.0;
            avg[i].3 = (k1[i].3 + k2[i].3 * 2.0 + k3[i].3 * 2.0 + k4[i].3) / 6.0;
        }
        st = advance(&st, &avg, dt);
        let (_, _, cs) = contacts(&st);
        log.push((step + 1) as f64 * dt, cs[0].in_contact, cs[1].in_contact);
        energies.push(energy(&st));
    }
    log.finish();
    Flight {
        start,
        end: st,
        log,
        energy: energies,
    }
}

fn momentum(st: &[Free; 2]) -> (Vector3<f64>, Vector3<f64>) {
    let lin = st[0].p + st[1].p;
    let ang = st[0].x.cross(&st[0].p) + st[0].l + st[1].x.cross(&st[1].p) + st[1].l;
    (lin, ang)
}

#[test]
fn contact_alone_conserves_the_pairs_momentum_through_a_bounce() {
    // Linear momentum: equal and opposite forces at every RK stage, so round-off only.
    const TOL_LINEAR: f64 = 1e-12;
    // The x cross p terms make the angular momentum nonlinear in the state, so RK4 keeps it only
    // to its truncation error, which at dt = 1 ms is below round-off here (measured 4e-16).
    const TOL_ANGULAR: f64 = 1e-12;
    let s = sts49();
    let f = fly(&s, 0.01);
    let (lin0, ang0) = momentum(&f.start);
    let (lin, ang) = momentum(&f.end);
    assert!(
        (lin - lin0).norm() <= TOL_LINEAR * f.start[0].p.norm(),
        "linear {lin} vs {lin0}"
    );
    assert!(
        (ang - ang0).norm() <= TOL_ANGULAR * ang0.norm(),
        "angular {ang} vs {ang0}"
    );
    // The bounce happened: contact began when the 0.01 m gap closed at 0.05 m/s, and ended.
    let first = f.log.any.first_touch().expect("contact must occur");
    assert!((0.19..0.21).contains(&first), "first touch {first}");
    assert!(!f.log.any.open_at_end, "the bar must bounce off");
    // The bar now recedes; the satellite took X momentum and lost spin to friction.
    assert!(f.end[0].p.x < 0.0 && f.end[1].p.x > 0.0);
    assert!(f.end[1].l.x < f.start[1].l.x);
    // Dampers and friction only take energy out.
    assert!(f.energy.last().unwrap() < &f.energy[0]);
}

#[test]
fn undamped_frictionless_contact_is_conservative() {
    // With B = 0, mu = 0 and K_r = 0 the law derives from the potential 1/2 K_n d_n^2 of the
    // apex's position relative to the ring, *provided* the satellite's share acts at the apex (the
    // same point as the bar's): then kinetic plus spring energy is conserved through the bounce,
    // up to RK4's error at the contact-onset kink (d_n^2 is only C1 at d_n = 0; measured 5e-7 of
    // the bar's kinetic energy). The radial spring is off here because it is gated by contact:
    // switching it on or off at d_r != 0 adds or removes 1/2 K_r d_r^2 by design (the left guide
    // lets go at 0.58 s with d_r of about 1 mm while the bar yaws). The drift is measured against
    // the bar's kinetic energy (0.09 J), not the satellite's spin (37 J).
    const TOL_ENERGY: f64 = 2e-6;
    let mut s = sts49();
    s.contact.b_normal = 0.0;
    s.contact.b_radial = 0.0;
    s.contact.k_radial = 0.0;
    s.contact.mu = 0.0;
    let f = fly(&s, 0.0);
    assert!(f.log.any.first_touch().is_some() && !f.log.any.open_at_end);
    let e0 = f.energy[0];
    let bar_kinetic = 0.5 * f.start[0].p.norm_squared() / s.bar.mass;
    let worst = f.energy.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max) / bar_kinetic;
    assert!(
        worst <= TOL_ENERGY,
        "energy drift {worst} of the bar's kinetic energy"
    );
}

#[test]
fn initial_placement_leaves_the_gap_and_centres_the_wheel() {
    let s = sts49();
    let wheel = Vector3::new(0.197, 1.304, 0.09);
    let (bar, sat) = initial_bodies(&s, &wheel);
    close_v(bar.point_world(&s.bar.wheel_centre_body), wheel);
    // Both apexes `gap` in front of the ring plane, on the ring circle, nothing touching.
    for side in [Side::Left, Side::Right] {
        let c = contact(&s, &bar, &sat, side);
        close(c.d_n, -s.initial.gap);
        close(c.d_r, 0.0);
        assert!(!c.in_contact);
    }
    // The spin axis passes through the wheel centre.
    let axis_point = sat.point_world(&s.satellite.ring.centre_body);
    close(axis_point.y, wheel.y);
    close(axis_point.z, wheel.z);
    close_v(sat.omega, Vector3::new(s.satellite.spin_rate, 0.0, 0.0));
    assert_eq!(bar.velocity, Vector3::zeros());
}
