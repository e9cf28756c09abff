//! The passive joint law: eq. 6 (PD toward the bias angle) plus eq. 7 (stiff stops past the limits).
//!
//! Per dof `j`, angles in rad, rates in rad/s, gains in N m/rad and N m s/rad, torques in N m on
//! the distal segment about the joint axis (the sign convention of the angle):
//!
//! ```text
//! tau_j = -k_j (q_j - q_b) - b_j q_j'                       (eq. 6, always)
//!       - k_l (q_j - q_max)   if q_j > q_max                (eq. 7, upper stop)
//!       - k_l (q_j - q_min)   if q_j < q_min                (eq. 7, lower stop)
//! ```
//!
//! The paper prints eq. 7 as `tau_j = -k_l (q_l - q_j)`, which pushes a joint further past its
//! limit; we use the restoring sign. We add the stop to eq. 6 rather than replace it, so the torque
//! is continuous at the limit (the paper's "in the nominal range" could be read either way).

use scenario::Astronaut;

/// Eq. 6: `-k (q - q_b) - b q'`, N m.
pub fn pd_torque(k: f64, b: f64, q: f64, q_bias: f64, q_rate: f64) -> f64 {
    -k * (q - q_bias) - b * q_rate
}

/// Eq. 7 (restoring sign): `-k_l (q - clamp(q, min, max))`, N m; zero inside the limits.
pub fn stop_torque(k_stop: f64, q: f64, limits: (f64, f64)) -> f64 {
    let (lo, hi) = limits;
    if q > hi {
        -k_stop * (q - hi)
    } else if q < lo {
        -k_stop * (q - lo)
    } else {
        0.0
    }
}

/// The passive torques (eq. 6 + eq. 7) of every dof, in the astronaut's coordinate order.
///
/// `q`, `q_rate` and `tau` have `astronaut.n_dof()` entries (rad, rad/s, N m).
///
/// # Panics
/// If a slice has the wrong length (an internal invariant: callers size them from the model).
pub fn passive_torques(astronaut: &Astronaut, q: &[f64], q_rate: &[f64], tau: &mut [f64]) {
    let n = astronaut.n_dof();
    assert!(
        q.len() == n && q_rate.len() == n && tau.len() == n,
        "passive_torques: expected {n} coordinates, got q {}, q_rate {}, tau {}",
        q.len(),
        q_rate.len(),
        tau.len()
    );
    let mut i = 0;
    for joint in &astronaut.joints {
        for k in 0..joint.kind.n_dof() {
            tau[i] = pd_torque(
                joint.stiffness,
                joint.damping,
                q[i],
                joint.bias[k],
                q_rate[i],
            ) + stop_torque(astronaut.k_stop, q[i], joint.limits[k]);
            i += 1;
        }
    }
}

/// Stiffness weight of each dof (k_j, N m/rad) in coordinate order, for the stiffness-weighted
/// redundancy resolution of the inverse kinematics and the inverse-dynamics leg loop.
pub fn stiffness_weights(astronaut: &Astronaut) -> Vec<f64> {
    astronaut
        .joints
        .iter()
        .flat_map(|j| std::iter::repeat_n(j.stiffness, j.kind.n_dof()))
        .collect()
}
