//! The task laws of `task-physics` (eqs. 1-5, shared with the rapier engine) as the loads of the
//! bar + satellite ODE, with the arm extension measured from a fixed shoulder midpoint.

use nalgebra::Vector3;
use scenario::Scenario;
use task_physics::{task_forces, TaskForces};

use crate::bar_satellite::{Loads, PointForce, TaskLoads};
use crate::rigid_body::BodyState;

/// The scenario's task laws with the shoulder midpoint that anchors the arm extension.
#[derive(Clone, Debug)]
pub struct Laws<'s> {
    pub scenario: &'s Scenario,
    /// Shoulder midpoint (world, m), fixed: e is measured from it and its velocity is zero.
    pub shoulder_midpoint: Vector3<f64>,
    /// Contact law on (off for the free-spin test).
    pub contact_enabled: bool,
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
            contact_enabled: true,
            hands_enabled: true,
            last: None,
        }
    }

    /// All task forces at a state.
    pub fn evaluate(&self, bar: &BodyState, satellite: &BodyState) -> TaskForces {
        task_forces(
            self.scenario,
            bar,
            satellite,
            &self.shoulder_midpoint,
            &Vector3::zeros(),
        )
    }
}

impl TaskLoads for Laws<'_> {
    fn loads(&mut self, _t: f64, bar: &BodyState, satellite: &BodyState, loads: &mut Loads) {
        let tf = self.evaluate(bar, satellite);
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
