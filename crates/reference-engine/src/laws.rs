//! The task laws of `task-physics` (eqs. 1-5, shared with the rapier engine) as the loads of the
//! bar + satellite ODE, with the arm extension measured from a shoulder midpoint that moves
//! linearly in time (fixed when its velocity is zero).

use nalgebra::Vector3;
use scenario::Scenario;
use scenario::{Ring, Side};
use task_physics::{task_forces, task_forces_on, ContactRing, TaskForces};

use crate::bar_satellite::{Loads, PointForce, TaskLoads};
use crate::rigid_body::BodyState;

/// The scenario's task laws with the shoulder midpoint that anchors the arm extension.
#[derive(Clone, Debug)]
pub struct Laws<'s> {
    pub scenario: &'s Scenario,
    /// Shoulder midpoint (world, m) at `shoulder_time`: e is measured from
    /// `shoulder_midpoint + shoulder_velocity (t - shoulder_time)`.
    pub shoulder_midpoint: Vector3<f64>,
    /// Its velocity, m/s (zero: fixed).
    pub shoulder_velocity: Vector3<f64>,
    /// When `shoulder_midpoint` was taken, s.
    pub shoulder_time: f64,
    /// Contact law on (off for the free-spin test).
    pub contact_enabled: bool,
    /// The bar is free of the ring (after a capture loss the run carries on from): the contact
    /// law gives no force and feeds no friction to the hand law.
    pub free_of_ring: bool,
    /// Hand forces on (off for the conservation tests).
    pub hands_enabled: bool,
    /// The last evaluation (for recording).
    pub last: Option<TaskForces>,
}

impl<'s> Laws<'s> {
    pub fn new(scenario: &'s Scenario, shoulder_midpoint: Vector3<f64>) -> Self {
        Laws {
            scenario,
            shoulder_midpoint,
            shoulder_velocity: Vector3::zeros(),
            shoulder_time: 0.0,
            contact_enabled: true,
            free_of_ring: false,
            hands_enabled: true,
            last: None,
        }
    }

    /// Anchors e at the shoulder midpoint `midpoint` (world, m) moving at `velocity` (m/s) from
    /// time `t` (s) on.
    pub fn follow_shoulders(&mut self, t: f64, midpoint: Vector3<f64>, velocity: Vector3<f64>) {
        self.shoulder_time = t;
        self.shoulder_midpoint = midpoint;
        self.shoulder_velocity = velocity;
    }

    /// All task forces at a state at time `t` (s); none from the ring once the bar is free of it
    /// (`free_of_ring`, after a capture loss the run carries on from).
    pub fn evaluate(&self, t: f64, bar: &BodyState, satellite: &BodyState) -> TaskForces {
        let mid = self.shoulder_midpoint + self.shoulder_velocity * (t - self.shoulder_time);
        if self.free_of_ring {
            task_forces_on(
                self.scenario,
                &FreeOfRing,
                t,
                bar,
                satellite,
                &mid,
                &self.shoulder_velocity,
            )
        } else {
            task_forces(
                self.scenario,
                t,
                bar,
                satellite,
                &mid,
                &self.shoulder_velocity,
            )
        }
    }
}

/// The ring as a bar that has lost the capture sees it: neither v-guide can touch it.
struct FreeOfRing;

impl ContactRing for FreeOfRing {
    fn contact_radius(&self, _side: Side, ring: &Ring) -> f64 {
        ring.radius
    }

    fn can_touch(&self, _side: Side) -> bool {
        false
    }
}

impl TaskLoads for Laws<'_> {
    fn loads(&mut self, t: f64, bar: &BodyState, satellite: &BodyState, loads: &mut Loads) {
        let tf = self.evaluate(t, bar, satellite);
        if self.contact_enabled {
            for c in [&tf.left, &tf.right] {
                if c.in_contact {
                    loads.contact_on_bar.push(PointForce {
                        force: c.force,
                        point: c.point,
                    });
                }
            }
        }
        if self.hands_enabled {
            for (point, force) in tf.hand.palm_forces() {
                loads.external_on_bar.push(PointForce { force, point });
            }
        }
        self.last = Some(tf);
    }
}
