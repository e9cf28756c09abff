//! Conservation laws of the two-body ODE under synthetic action-reaction loads.

use super::*;
use multibody::integrator::{Dopri5, Dopri5Workspace};
use nalgebra::{Matrix3, UnitQuaternion};

/// A stiff, damped spring between a bar-fixed and a satellite-fixed point, applied at one point.
struct PairSpring {
    r_bar: Vector3<f64>,
    r_sat: Vector3<f64>,
    k: f64,
    b: f64,
    external: Option<Vector3<f64>>,
}

impl TaskLoads for PairSpring {
    fn loads(&mut self, _t: f64, bar: &BodyState, sat: &BodyState, loads: &mut Loads) {
        let xb = bar.point_world(&self.r_bar);
        let xs = sat.point_world(&self.r_sat);
        let rel_v = bar.point_velocity(&xb) - sat.point_velocity(&xs);
        let f = -self.k * (xb - xs) - self.b * rel_v;
        loads.contact_on_bar.push(PointForce {
            force: f,
            point: 0.5 * (xb + xs),
        });
        if let Some(fe) = self.external {
            loads.external_on_bar.push(PointForce {
                force: fe,
                point: xb,
            });
        }
    }
}

fn bodies() -> (MassProperties, MassProperties) {
    let bar = MassProperties {
        mass: 73.21,
        inertia_body: Matrix3::from_diagonal(&Vector3::new(71.763, 87.579, 15.869)),
    };
    let sat = MassProperties {
        mass: 4065.0,
        inertia_body: Matrix3::from_diagonal(&Vector3::new(6781.0, 6114.0, 6140.0)),
    };
    (bar, sat)
}

fn initial() -> Vec<f64> {
    let mut y = vec![0.0; STATE_LEN];
    BodyState {
        position: Vector3::new(0.3, 1.0, 0.2),
        orientation: UnitQuaternion::from_euler_angles(0.1, -0.2, 0.05),
        velocity: Vector3::new(0.05, 0.01, -0.02),
        omega: Vector3::new(0.01, 0.03, -0.02),
    }
    .write(&mut y[..13]);
    BodyState {
        position: Vector3::new(2.0, 1.1, 0.0),
        orientation: UnitQuaternion::from_euler_angles(0.0, 0.02, -0.01),
        velocity: Vector3::zeros(),
        omega: Vector3::new(0.10472, 0.002, 0.0),
    }
    .write(&mut y[13..]);
    y
}

/// Roundoff plus the 1e-12 integrator tolerance over a few hundred steps.
const TOL_MOMENTUM_REL: f64 = 1e-9;

#[test]
fn action_reaction_conserves_momentum() {
    let (bar, sat) = bodies();
    let laws = PairSpring {
        r_bar: Vector3::new(0.31, 0.0, -1.0),
        r_sat: Vector3::new(-1.34, 0.2, -0.9),
        k: 1000.0,
        b: 50.0,
        external: None,
    };
    let mut sys = BarSatellite::new(bar, sat, laws);
    let mut y = initial();
    let (p0, l0) = sys.momentum(&y);
    let integ = Dopri5 {
        rtol: 1e-12,
        atol: 1e-12,
        ..Dopri5::default()
    };
    let mut ws = Dopri5Workspace::new(STATE_LEN);
    let t_out: Vec<f64> = (1..=40).map(|i| 0.1 * i as f64).collect();
    integ
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, |_, _, _| {})
        .unwrap();
    let (p1, l1) = sys.momentum(&y);
    assert!(
        (p1 - p0).norm() <= TOL_MOMENTUM_REL * p0.norm(),
        "linear {p0} -> {p1}"
    );
    assert!(
        (l1 - l0).norm() <= TOL_MOMENTUM_REL * l0.norm(),
        "angular {l0} -> {l1}"
    );
}

#[test]
fn external_force_changes_momentum_by_its_impulse() {
    let (bar, sat) = bodies();
    let fe = Vector3::new(7.0, 0.0, 0.0);
    let laws = PairSpring {
        r_bar: Vector3::new(0.31, 0.0, -1.0),
        r_sat: Vector3::new(-1.34, 0.2, -0.9),
        k: 1000.0,
        b: 50.0,
        external: Some(fe),
    };
    let mut sys = BarSatellite::new(bar, sat, laws);
    let mut y = initial();
    let (p0, _) = sys.momentum(&y);
    let integ = Dopri5 {
        rtol: 1e-12,
        atol: 1e-12,
        ..Dopri5::default()
    };
    let mut ws = Dopri5Workspace::new(STATE_LEN);
    integ
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &[2.0], |_, _, _| {})
        .unwrap();
    let (p1, _) = sys.momentum(&y);
    let expected = p0 + 2.0 * fe;
    assert!(
        (p1 - expected).norm() <= TOL_MOMENTUM_REL * expected.norm(),
        "{p1} vs {expected}"
    );
}

/// Energy drift of DOPRI5 at 1e-12 over 20 s of torque-free tumbling.
const TOL_ENERGY_REL: f64 = 1e-9;

#[test]
fn free_tumbling_conserves_energy_and_momentum() {
    let (bar, sat) = bodies();
    struct NoLoads;
    impl TaskLoads for NoLoads {
        fn loads(&mut self, _: f64, _: &BodyState, _: &BodyState, _: &mut Loads) {}
    }
    let mut sys = BarSatellite::new(bar, sat, NoLoads);
    let mut y = initial();
    let e0 = sys.kinetic_energy(&y);
    let (_, l0) = sys.momentum(&y);
    let integ = Dopri5 {
        rtol: 1e-12,
        atol: 1e-12,
        ..Dopri5::default()
    };
    let mut ws = Dopri5Workspace::new(STATE_LEN);
    integ
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &[20.0], |_, _, _| {})
        .unwrap();
    let e1 = sys.kinetic_energy(&y);
    let (_, l1) = sys.momentum(&y);
    assert!(
        (e1 - e0).abs() <= TOL_ENERGY_REL * e0,
        "energy {e0} -> {e1}"
    );
    assert!(
        (l1 - l0).norm() <= TOL_MOMENTUM_REL * l0.norm(),
        "angular {l0} -> {l1}"
    );
}

#[test]
fn roll_yaw_pitch_inverts_the_model_convention() {
    let (a, b, c) = (0.3_f64, -0.4_f64, 0.7_f64);
    let r = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), b)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), c);
    let ryp = crate::rigid_body::roll_yaw_pitch(&r);
    assert!((ryp - Vector3::new(a, b, c)).norm() < 1e-14, "{ryp}");
}
