//! All task forces at one instant from the scenario and the states: the one call both engines make,
//! so they apply the very same physics, on the exact ring or on an engine's own ring geometry.

use crate::body::BodyState;
use crate::contact::{contact_force, ContactForce};
use crate::hand::{arm_extension, hand_forces, HandForces};
use nalgebra::{Unit, Vector3};
use scenario::{Ring, Scenario, Side};

/// The contact forces of both v-guides and the commanded hand forces (world frame, N, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskForces {
    /// Left v-guide contact.
    pub left: ContactForce,
    /// Right v-guide contact.
    pub right: ContactForce,
    /// Commanded hand forces (eqs. 4-5).
    pub hand: HandForces,
}

/// A force and a moment about a stated point, world frame (N, N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// Force, N.
    pub force: Vector3<f64>,
    /// Moment about the body's CoM, N m.
    pub torque: Vector3<f64>,
}

impl TaskForces {
    /// Contact forces on the bar, moment about the bar CoM.
    pub fn contact_on_bar(&self, bar: &BodyState) -> Wrench {
        let mut w = Wrench {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
        };
        for c in [&self.left, &self.right] {
            w.force += c.force;
            w.torque += bar.torque_about_com(&c.point, &c.force);
        }
        w
    }

    /// Contact forces on the satellite (the opposites, at the same points), moment about its CoM.
    pub fn contact_on_satellite(&self, satellite: &BodyState) -> Wrench {
        let mut w = Wrench {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
        };
        for c in [&self.left, &self.right] {
            w.force += c.force_on_satellite();
            w.torque += satellite.torque_about_com(&c.point, &c.force_on_satellite());
        }
        w
    }

    /// Commanded hand forces on the bar, moment about the bar CoM (the kinematic coupling applies
    /// this directly; the dynamic coupling realises it through `J_palm^T` joint torques).
    pub fn hand_on_bar(&self, bar: &BodyState) -> Wrench {
        Wrench {
            force: self.hand.total_force(),
            torque: self.hand.torque_about(&bar.position),
        }
    }

    /// Whether each v-guide is in contact: `(left, right)`.
    pub fn in_contact(&self) -> (bool, bool) {
        (self.left.in_contact, self.right.in_contact)
    }
}

/// Where the contact law finds the satellite's ring, per v-guide, at one instant.
///
/// The law itself (eqs. 1-3 and the hand law fed with its friction, eqs. 4-5) is the same for
/// every geometry; a geometry only says which circle each v-guide's apex is measured against and
/// whether that v-guide can touch at all. [`ExactRing`] is the scenario's circle; an engine that
/// represents the ring by a collision shape (a faceted ring) supplies its own implementation.
pub trait ContactRing {
    /// Radius, m, of the circle (about the ring's centre, in its plane) against which the apex of
    /// the v-guide on `side` is measured: the nearest ring point is on the apex's radial line at
    /// this distance from the centre.
    fn contact_radius(&self, side: Side, ring: &Ring) -> f64;

    /// Whether the v-guide on `side` can touch the ring at this instant. A side that cannot exerts
    /// no force (its penetration is still reported) and its friction is not fed to the hand law.
    fn can_touch(&self, side: Side) -> bool;
}

/// The scenario's ring: the exact circle, both v-guides free to touch it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ExactRing;

impl ContactRing for ExactRing {
    fn contact_radius(&self, _side: Side, ring: &Ring) -> f64 {
        ring.radius
    }

    fn can_touch(&self, _side: Side) -> bool {
        true
    }
}

/// Evaluates eqs. 1-5 for the scenario at one instant on the exact ring
/// ([`task_forces_on`] with [`ExactRing`]).
///
/// `t`: time, s (the push ramp-up, [`crate::push_ramp`]); `bar`, `satellite`: world states; `shoulder_mid`, `shoulder_mid_velocity`: the midpoint of the
/// two shoulder joint centres and its velocity (world, m and m/s), from the astronaut's posture.
/// The hand law's friction inputs are this instant's contact friction (eq. 5).
pub fn task_forces(
    scenario: &Scenario,
    t: f64,
    bar: &BodyState,
    satellite: &BodyState,
    shoulder_mid: &Vector3<f64>,
    shoulder_mid_velocity: &Vector3<f64>,
) -> TaskForces {
    task_forces_on(
        scenario,
        &ExactRing,
        t,
        bar,
        satellite,
        shoulder_mid,
        shoulder_mid_velocity,
    )
}

/// Evaluates eqs. 1-5 for the scenario at one instant, each v-guide's contact law measured against
/// the ring `geometry` gives it.
///
/// Arguments as [`task_forces`]. The hand law (eqs. 4-5) always uses the scenario's ring radius and
/// normal; its friction inputs are the contact friction that acts (zero on a side that
/// [`ContactRing::can_touch`] excludes).
pub fn task_forces_on(
    scenario: &Scenario,
    geometry: &impl ContactRing,
    t: f64,
    bar: &BodyState,
    satellite: &BodyState,
    shoulder_mid: &Vector3<f64>,
    shoulder_mid_velocity: &Vector3<f64>,
) -> TaskForces {
    let ring = &scenario.satellite.ring;
    let side_force = |side: Side, apex_body: &Vector3<f64>| {
        let r = geometry.contact_radius(side, ring);
        let mut c = if r == ring.radius {
            contact_force(bar, apex_body, satellite, ring, &scenario.contact)
        } else {
            let faceted = Ring {
                radius: r,
                ..ring.clone()
            };
            contact_force(bar, apex_body, satellite, &faceted, &scenario.contact)
        };
        if !geometry.can_touch(side) {
            c.in_contact = false;
            c.radial_active = false;
            c.f_n = 0.0;
            c.f_r = 0.0;
            c.f_t = 0.0;
            c.force = Vector3::zeros();
        }
        c
    };
    let left = side_force(Side::Left, &scenario.bar.guide_left_body);
    let right = side_force(Side::Right, &scenario.bar.guide_right_body);
    let wheel = bar.point_world(&scenario.bar.wheel_centre_body);
    let (e, e_dot) = arm_extension(
        shoulder_mid,
        shoulder_mid_velocity,
        &wheel,
        &bar.point_velocity(&wheel),
    );
    let n = Unit::new_normalize(satellite.vector_world(ring.normal_body.as_ref()));
    let hand = hand_forces(
        &scenario.hand,
        t,
        bar,
        &scenario.bar,
        &n,
        ring.radius,
        e,
        e_dot,
        &left.friction_on_bar(),
        &right.friction_on_bar(),
    );
    TaskForces { left, right, hand }
}

#[cfg(test)]
mod tests;
