//! The bar and the satellite as two free rigid bodies under task loads: the ODE of the kinematic
//! coupling (26 states: bar then satellite, each laid out as in [`crate::rigid_body`]).
//!
//! The loads come from a [`TaskLoads`] implementation (the contact and hand-force laws of the
//! `task-physics` crate in the real run; synthetic laws in tests), so the integration here knows
//! nothing of the laws themselves.

use multibody::integrator::OdeSystem;
use nalgebra::Vector3;

use crate::rigid_body::{self, BodyState, MassProperties, Wrench, BODY_STATE_LEN};

/// State length of the bar + satellite system.
pub const STATE_LEN: usize = 2 * BODY_STATE_LEN;

/// A force `force` (world, N) applied at world point `point`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointForce {
    pub force: Vector3<f64>,
    pub point: Vector3<f64>,
}

/// All loads at one instant, world frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Loads {
    /// Forces on the bar from the satellite; the satellite receives the opposite force at the same
    /// point (action and reaction), so the pair never creates momentum.
    pub contact_on_bar: Vec<PointForce>,
    /// External forces on the bar (the astronaut's hands), with no reaction on the satellite.
    pub external_on_bar: Vec<PointForce>,
}

/// The task laws, evaluated from the two body states.
pub trait TaskLoads {
    /// Writes the loads at time `t` into `loads` (cleared by the caller).
    fn loads(&mut self, t: f64, bar: &BodyState, satellite: &BodyState, loads: &mut Loads);
}

/// The ODE of the two bodies.
pub struct BarSatellite<L> {
    pub bar: MassProperties,
    pub satellite: MassProperties,
    pub laws: L,
    loads: Loads,
}

impl<L: TaskLoads> BarSatellite<L> {
    pub fn new(bar: MassProperties, satellite: MassProperties, laws: L) -> Self {
        BarSatellite {
            bar,
            satellite,
            laws,
            loads: Loads::default(),
        }
    }

    /// The loads at a state (for recording and diagnostics).
    pub fn loads_at(&mut self, t: f64, y: &[f64]) -> &Loads {
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let sat = BodyState::read(&y[BODY_STATE_LEN..]);
        self.loads.contact_on_bar.clear();
        self.loads.external_on_bar.clear();
        self.laws.loads(t, &bar, &sat, &mut self.loads);
        &self.loads
    }

    /// Bar and satellite wrenches about their CoMs at a state.
    pub fn wrenches(&mut self, t: f64, y: &[f64]) -> (Wrench, Wrench) {
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let sat = BodyState::read(&y[BODY_STATE_LEN..]);
        self.loads_at(t, y);
        let mut wb = Wrench::default();
        let mut ws = Wrench::default();
        for pf in &self.loads.contact_on_bar {
            wb.add_force_at(&pf.force, &pf.point, &bar.position);
            ws.add_force_at(&(-pf.force), &pf.point, &sat.position);
        }
        for pf in &self.loads.external_on_bar {
            wb.add_force_at(&pf.force, &pf.point, &bar.position);
        }
        (wb, ws)
    }

    /// Total linear and angular momentum (about the world origin) of the two bodies.
    pub fn momentum(&self, y: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let sat = BodyState::read(&y[BODY_STATE_LEN..]);
        (
            self.bar.linear_momentum(&bar) + self.satellite.linear_momentum(&sat),
            self.bar.angular_momentum(&bar) + self.satellite.angular_momentum(&sat),
        )
    }

    /// Kinetic energy of the two bodies, J.
    pub fn kinetic_energy(&self, y: &[f64]) -> f64 {
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let sat = BodyState::read(&y[BODY_STATE_LEN..]);
        self.bar.kinetic_energy(&bar) + self.satellite.kinetic_energy(&sat)
    }
}

impl<L: TaskLoads> OdeSystem for BarSatellite<L> {
    fn dim(&self) -> usize {
        STATE_LEN
    }

    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let (wb, ws) = self.wrenches(t, y);
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let sat = BodyState::read(&y[BODY_STATE_LEN..]);
        let (d_bar, d_sat) = dydt.split_at_mut(BODY_STATE_LEN);
        rigid_body::derivative(&bar, &self.bar, &wb, d_bar);
        rigid_body::derivative(&sat, &self.satellite, &ws, d_sat);
    }

    fn project(&mut self, _t: f64, y: &mut [f64]) -> bool {
        let a = rigid_body::normalize_quaternion(&mut y[..BODY_STATE_LEN]);
        let b = rigid_body::normalize_quaternion(&mut y[BODY_STATE_LEN..]);
        a || b
    }
}

#[cfg(test)]
mod tests;
