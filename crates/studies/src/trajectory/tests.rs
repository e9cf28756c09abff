//! Trajectory to rows on hand-built samples: body-frame spin, attitude error, forces.

use nalgebra::{UnitQuaternion, Vector3};
use task_physics::{BodyState, ContactSample, HandSample, Sample, Trajectory};

use super::*;

/// Rotations and dot products of unit vectors: roundoff only.
const TOL: f64 = 1e-12;

fn contact(d_n: f64, d_r: f64, f_n: f64) -> ContactSample {
    ContactSample {
        in_contact: d_n > 0.0,
        d_n,
        d_r,
        f_n,
        f_r: 0.0,
        f_t: 0.0,
        force: Vector3::zeros(),
        point: Vector3::zeros(),
    }
}

fn sample(t: f64, bar_tilt: f64) -> Sample {
    let spin = 0.1; // rad/s about world x
    let sat_q = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), spin * t);
    Sample {
        t,
        bar: BodyState {
            position: Vector3::zeros(),
            orientation: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), bar_tilt),
            velocity: Vector3::zeros(),
            omega: Vector3::zeros(),
        },
        satellite: BodyState {
            position: Vector3::new(2.0, 0.0, 0.0),
            orientation: sat_q,
            velocity: Vector3::new(0.01, 0.0, 0.0),
            // A transverse rate of 0.002 rad/s about the satellite's body y, expressed in the world.
            omega: Vector3::new(spin, 0.0, 0.0) + sat_q * Vector3::new(0.0, 0.002, 0.0),
        },
        contact: [contact(0.01, 0.003, 20.0), contact(-0.02, 0.0, 0.0)],
        hand: HandSample {
            e: 0.5,
            e_dot: 0.0,
            f_n: 7.0,
            push: Vector3::new(7.0, 0.0, 0.0),
            left: Vector3::zeros(),
            right: Vector3::zeros(),
            received: Vector3::new(7.0, 0.0, 1.0),
        },
        q: vec![],
        qd: vec![],
        qdd: vec![],
    }
}

#[test]
fn rows_carry_body_rates_attitude_and_forces() {
    let traj = Trajectory {
        dof_names: vec![],
        samples: vec![sample(0.0, 0.0), sample(3.0, 0.1)],
    };
    // The scenario's ring normal points from the satellite toward the astronaut: body -x.
    let rows = rows_from_trajectory(&traj, &Vector3::new(-1.0, 0.0, 0.0));
    assert_eq!(rows.len(), 2);
    let r = &rows[1];
    assert!((r.sat_omega_body[0] - 0.1).abs() < TOL);
    assert!((r.sat_omega_body[1] - 0.002).abs() < TOL);
    assert!(r.sat_omega_body[2].abs() < TOL);
    assert!(
        rows[0].attitude_error.abs() < 1e-7,
        "aligned bar: {}",
        rows[0].attitude_error
    );
    // Tilting the bar by 0.1 rad about y tilts its forward axis off the spin axis by 0.1 rad,
    // whatever the satellite's spin angle (the normal is the spin axis).
    assert!((r.attitude_error - 0.1).abs() < TOL);
    assert_eq!(r.contact_indicator, [0.01, -0.02]);
    assert_eq!(r.radial_deviation, [0.003, 0.0]);
    assert_eq!(r.normal_force, [20.0, 0.0]);
    assert_eq!(r.hand_force, [7.0, 0.0, 1.0]);
    assert_eq!(r.sat_velocity, [0.01, 0.0, 0.0]);
}
