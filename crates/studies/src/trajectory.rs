//! From a recorded run to [`RunRow`]s: a task-physics [`Trajectory`] (what every engine records)
//! sampled into the engine-neutral rows that [`crate::reduce`] turns into a case outcome and the
//! capture verdict. The sweep machinery itself never calls this; a case runner does.
//!
//! # Frames
//! Trajectory states are world-frame; the satellite's angular velocity is rotated into its body
//! frame (x = spin axis) for the spin and transverse rates. The bar attitude error is the angle
//! between the bar's forward axis (body x) and the ring's inward normal `-n`, with `n` the ring
//! normal (satellite body frame in the scenario) pointing from the satellite toward the astronaut.

use nalgebra::Vector3;
use task_physics::Trajectory;

use crate::reduce::RunRow;

/// Sample a trajectory into rows. `ring_normal_body`: the ring normal in the satellite body frame
/// (`scenario.satellite.ring.normal_body`). The contact indicator is
/// `task_physics::ContactSample::carrying_indicator` (positive exactly while the guide carries
/// force; interval ends interpolate where the apex crosses the ring face).
pub fn rows_from_trajectory(traj: &Trajectory, ring_normal_body: &Vector3<f64>) -> Vec<RunRow> {
    let arr = |v: Vector3<f64>| [v.x, v.y, v.z];
    traj.samples
        .iter()
        .map(|smp| {
            let sat_q = smp.satellite.orientation;
            let forward = smp.bar.orientation * Vector3::x();
            let inward = -(sat_q * ring_normal_body);
            let cos = (forward.dot(&inward) / inward.norm()).clamp(-1.0, 1.0);
            let [l, r] = &smp.contact;
            RunRow {
                t: smp.t,
                contact_indicator: [l.carrying_indicator(), r.carrying_indicator()],
                normal_force: [l.f_n, r.f_n],
                radial_deviation: [l.d_r, r.d_r],
                sat_velocity: arr(smp.satellite.velocity),
                sat_omega_body: arr(sat_q.inverse() * smp.satellite.omega),
                hand_force: arr(smp.hand.received),
                attitude_error: cos.acos(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;
