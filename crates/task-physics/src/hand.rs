//! The astronaut's hand forces on the bar: the normal push (eq. 4) and the counter-rotary
//! tangential forces (eq. 5), with the arm extension e they are driven by.
//!
//! # Frames and signs
//! All vectors are world. `n` is the ring normal pointing toward the astronaut (as in
//! [`crate::contact`]), so the push on the bar is `-F_Hn n` (toward the satellite) for `F_Hn > 0`.
//! The law is used as printed: `F_Hn < 0` (arms beyond the reach R) pulls.
//!
//! The tangential forces act along the bar's y axis `tau` (world), at the palms, which hold the
//! wheel rim at `wheel centre -/+ r_w` along the bar's z axis. With `phi_L`, `phi_R` the friction
//! forces on the bar along `tau` at the left and right v-guides (which sit `-/+ r_s` along bar z
//! from the wheel centre), eq. 5 and its left-hand mirror are the unique hand forces `h_L`, `h_R`
//! along `tau` that cancel both the friction force along `tau` and its moment about the bar's
//! forward axis through the wheel centre:
//!
//! ```text
//! h_R = [(r_s - r_w) phi_L - (r_s + r_w) phi_R] / (2 r_w)      (eq. 5, F_HtR)
//! h_L = [(r_s - r_w) phi_R - (r_s + r_w) phi_L] / (2 r_w)      (F_HtL, by symmetry)
//! ```
//!
//! In the paper's notation (magnitudes, `F_tL = phi_L > 0` up on the left, `F_tR = -phi_R > 0` down
//! on the right for the +X spin) the first line is eq. 5 exactly, with `h_R` opposite to the right
//! friction and `h_L` opposite to the left one.

use crate::body::BodyState;
use nalgebra::{Unit, Vector3};
use scenario::{Bar, Hand, Side};

/// Arm extension e (shoulder midpoint to wheel centre, m) and its rate de/dt (m/s).
///
/// Inputs are world positions (m) and velocities (m/s) of the two points. For coincident points
/// the rate is 0 (the direction is undefined).
pub fn arm_extension(
    shoulder_mid: &Vector3<f64>,
    shoulder_mid_velocity: &Vector3<f64>,
    wheel_centre: &Vector3<f64>,
    wheel_centre_velocity: &Vector3<f64>,
) -> (f64, f64) {
    let d = wheel_centre - shoulder_mid;
    let e = d.norm();
    let e_dot = if e > 0.0 {
        d.dot(&(wheel_centre_velocity - shoulder_mid_velocity)) / e
    } else {
        0.0
    };
    (e, e_dot)
}

/// Eq. 4: `F_Hn = C_p (R - e) + s C_d v`, N. `e` in m, `e_dot` (= v) in m/s; `s` is
/// `hand.c_d_sign` (+1 as printed). The law as printed, without the ramp-up of [`push_ramp`]
/// (which [`hand_forces`] applies).
pub fn normal_push(hand: &Hand, e: f64, e_dot: f64) -> f64 {
    hand.c_p * (hand.reach - e) + hand.c_d_sign * hand.c_d * e_dot
}

/// The push ramp-up factor at time `t` (s): `min(t / T, 1)` (0 before t = 0) with
/// `T = hand.push_ramp_time`, and 1 at every time when `T = 0` (eq. 4 as printed). [`hand_forces`]
/// multiplies the eq. 4 force by it, so the push grows linearly from zero over the first `T`
/// seconds; the eq. 5 tangential forces are not ramped (they cancel the friction).
pub fn push_ramp(hand: &Hand, t: f64) -> f64 {
    if hand.push_ramp_time > 0.0 {
        (t / hand.push_ramp_time).clamp(0.0, 1.0)
    } else {
        1.0
    }
}

/// Eq. 5: the hand forces `(h_L, h_R)` along the bar's y axis, N, from the friction forces on the
/// bar along the same axis at the left and right v-guides (`phi_left`, `phi_right`, N). `r_s`:
/// ring radius, `r_w`: wheel radius, m. See the module docs for the derivation and signs.
pub fn counter_rotary_forces(r_s: f64, r_w: f64, phi_left: f64, phi_right: f64) -> (f64, f64) {
    let h_right = ((r_s - r_w) * phi_left - (r_s + r_w) * phi_right) / (2.0 * r_w);
    let h_left = ((r_s - r_w) * phi_right - (r_s + r_w) * phi_left) / (2.0 * r_w);
    (h_left, h_right)
}

/// Everything the hands apply to the bar at one instant (world frame, N and m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandForces {
    /// Arm extension e, m.
    pub e: f64,
    /// de/dt, m/s.
    pub e_dot: f64,
    /// F_Hn of eq. 4 times the ramp-up factor [`push_ramp`], N (> 0 pushes toward the satellite).
    pub f_normal: f64,
    /// The push `-F_Hn n`, N, applied at the wheel centre.
    pub push: Vector3<f64>,
    /// Unit axis of the tangential forces (the bar's y axis).
    pub tau: Unit<Vector3<f64>>,
    /// Signed tangential force of the left hand along `tau`, N.
    pub h_left: f64,
    /// Signed tangential force of the right hand along `tau`, N.
    pub h_right: f64,
    /// Wheel centre, m.
    pub wheel_centre: Vector3<f64>,
    /// Left palm on the wheel rim, m.
    pub palm_left: Vector3<f64>,
    /// Right palm on the wheel rim, m.
    pub palm_right: Vector3<f64>,
}

impl HandForces {
    /// Tangential force of one hand (world, N); `Side::Centre` gives zero.
    pub fn tangential(&self, side: Side) -> Vector3<f64> {
        let h = match side {
            Side::Left => self.h_left,
            Side::Right => self.h_right,
            Side::Centre => 0.0,
        };
        self.tau.into_inner() * h
    }

    /// Force of each palm on the bar (half the push plus its tangential force) with its world
    /// application point: `[(left point, left force), (right point, right force)]`. Same total
    /// force as `push` at the wheel centre plus the tangential forces, and the same moment
    /// (the halves of the push sit symmetrically about the wheel centre).
    pub fn palm_forces(&self) -> [(Vector3<f64>, Vector3<f64>); 2] {
        [
            (
                self.palm_left,
                self.push * 0.5 + self.tangential(Side::Left),
            ),
            (
                self.palm_right,
                self.push * 0.5 + self.tangential(Side::Right),
            ),
        ]
    }

    /// Total force of the hands on the bar, world, N.
    pub fn total_force(&self) -> Vector3<f64> {
        self.push + self.tangential(Side::Left) + self.tangential(Side::Right)
    }

    /// Moment of the hand forces about `point` (world, m), N m.
    pub fn torque_about(&self, point: &Vector3<f64>) -> Vector3<f64> {
        self.palm_forces()
            .iter()
            .map(|(p, f)| (p - point).cross(f))
            .sum()
    }
}

/// The hand forces of eqs. 4-5 on the bar.
///
/// # Arguments
/// `t`: time, s (for the ramp-up, [`push_ramp`]); `bar`: bar state (world); `bar_geometry`: wheel centre and radius in the bar frame;
/// `ring_normal`: ring normal n (world, toward the astronaut); `ring_radius`: r_s, m; `e`, `e_dot`:
/// arm extension (m) and rate (m/s) from [`arm_extension`]; `friction_left`, `friction_right`: the
/// friction forces on the bar at the two v-guides (world, N, e.g.
/// [`crate::ContactForce::friction_on_bar`]).
#[allow(clippy::too_many_arguments)]
pub fn hand_forces(
    hand: &Hand,
    t: f64,
    bar: &BodyState,
    bar_geometry: &Bar,
    ring_normal: &Unit<Vector3<f64>>,
    ring_radius: f64,
    e: f64,
    e_dot: f64,
    friction_left: &Vector3<f64>,
    friction_right: &Vector3<f64>,
) -> HandForces {
    let f_normal = push_ramp(hand, t) * normal_push(hand, e, e_dot);
    let tau = Unit::new_normalize(bar.vector_world(&Vector3::y()));
    let (h_left, h_right) = counter_rotary_forces(
        ring_radius,
        bar_geometry.wheel_radius,
        friction_left.dot(&tau),
        friction_right.dot(&tau),
    );
    HandForces {
        e,
        e_dot,
        f_normal,
        push: -ring_normal.into_inner() * f_normal,
        tau,
        h_left,
        h_right,
        wheel_centre: bar.point_world(&bar_geometry.wheel_centre_body),
        palm_left: bar.point_world(&bar_geometry.palm_body(Side::Left)),
        palm_right: bar.point_world(&bar_geometry.palm_body(Side::Right)),
    }
}
