//! The initial placement of bar and satellite (docs/model.md "Initial state"), shared by both engines so
//! they start from the same bits.

use crate::body::BodyState;
use nalgebra::{UnitQuaternion, Vector3};
use scenario::Scenario;

/// Bar and satellite at t = 0, given where the initial posture puts the palms' midpoint.
///
/// Both bodies' frames are parallel to the world. The bar's wheel centre is at `wheel_centre`
/// (world, m: the palms' midpoint from the posture's forward kinematics); the satellite's spin
/// axis passes through the wheel centre, and its ring plane lies `scenario.initial.gap` beyond the
/// foremost v-guide apex along the push direction `-n`. Velocities and rates come from
/// `scenario.initial` and `scenario.satellite.spin_rate` (body x = world X at t = 0).
pub fn initial_bodies(scenario: &Scenario, wheel_centre: &Vector3<f64>) -> (BodyState, BodyState) {
    let bar_geom = &scenario.bar;
    let mut bar = BodyState::at_rest(wheel_centre - bar_geom.wheel_centre_body);
    bar.velocity = scenario.initial.bar_velocity;

    let ring = &scenario.satellite.ring;
    let push = -ring.normal_body.into_inner(); // world = body at t = 0
    let depth = [bar_geom.guide_left_body, bar_geom.guide_right_body]
        .iter()
        .map(|apex| (bar.point_world(apex) - wheel_centre).dot(&push))
        .fold(f64::NEG_INFINITY, f64::max);
    let ring_centre = wheel_centre + push * (depth + scenario.initial.gap);
    let satellite = BodyState {
        position: ring_centre - ring.centre_body,
        orientation: UnitQuaternion::identity(),
        velocity: scenario.initial.satellite_velocity,
        omega: scenario.satellite_initial_omega_body(),
    };
    (bar, satellite)
}
