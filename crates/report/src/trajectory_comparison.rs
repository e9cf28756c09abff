//! Differences between two recorded trajectories of the same scenario (one engine against
//! another, or one engine under two settings).
//!
//! Pure data in, numbers out: the comparison knows only `task_physics::Trajectory`, so it needs
//! no engine. The second trajectory is interpolated linearly onto the first one's times.
//!
//! # Quantities
//! - contact start and end per side: the first and last zero crossing of the force-carrying
//!   indicator (`task_physics::ContactSample::carrying_indicator`, [`contact_span`]), difference
//!   `b - a` in s;
//! - satellite final CoM velocity and angular velocity: `|x_b - x_a| / |x_a|`;
//! - bar CoM position: RMS and maximum of `|p_b - p_a|` over time, m;
//! - bar attitude: RMS and maximum of the rotation angle of `R_a^T R_b`, rad;
//! - bar X translation and yaw (about world Y) series for the overlay plot.

use nalgebra::Vector3;
use task_physics::Trajectory;

use crate::intervals::{contact_span, ContactSpan};

/// Why two trajectories cannot be compared.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TrajectoryCompareError {
    /// One trajectory has fewer than two samples.
    #[error("trajectory `{which}` has {n} samples: at least 2 needed")]
    TooShort {
        /// `a` or `b`.
        which: &'static str,
        /// Its sample count.
        n: usize,
    },
    /// The time spans differ.
    #[error("time spans differ: a ends at {a} s, b at {b} s")]
    Span {
        /// End of a, s.
        a: f64,
        /// End of b, s.
        b: f64,
    },
}

/// The differences `b - a`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TrajectoryComparison {
    /// Contact spans of a, per side (left, right).
    pub contact_a: [ContactSpan; 2],
    /// Contact spans of b.
    pub contact_b: [ContactSpan; 2],
    /// `b - a` contact start per side, s (`None` if either never touches).
    pub contact_start_diff: [Option<f64>; 2],
    /// `b - a` contact end per side, s.
    pub contact_end_diff: [Option<f64>; 2],
    /// Satellite final velocity of a and b, m/s (world).
    pub satellite_velocity: [[f64; 3]; 2],
    /// `|v_b - v_a| / |v_a|` at the end.
    pub satellite_velocity_rel_diff: f64,
    /// Satellite final angular velocity of a and b (world, rad/s): roll (X), yaw (Y), pitch (Z).
    pub satellite_rates: [[f64; 3]; 2],
    /// `|w_b - w_a| / |w_a|` at the end.
    pub satellite_rates_rel_diff: f64,
    /// Spin-down (initial minus final X rate) of a and b, rad/s.
    pub spin_down: [f64; 2],
    /// RMS of the bar CoM position difference, m.
    pub bar_position_rms: f64,
    /// Maximum of it, m.
    pub bar_position_max: f64,
    /// RMS of the bar attitude difference angle, rad.
    pub bar_attitude_rms: f64,
    /// Maximum of it, rad.
    pub bar_attitude_max: f64,
}

/// Linear interpolation of `b`'s samples at time `time` (clamped to its span).
fn interp(
    b: &Trajectory,
    time: f64,
    f: impl Fn(&task_physics::Sample) -> Vector3<f64>,
) -> Vector3<f64> {
    let s = &b.samples;
    let i = s.partition_point(|x| x.t <= time).clamp(1, s.len() - 1);
    let (s0, s1) = (&s[i - 1], &s[i]);
    let w = if s1.t > s0.t {
        ((time - s0.t) / (s1.t - s0.t)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    f(s0) * (1.0 - w) + f(s1) * w
}

/// Largest difference of the two runs' ends, relative to the longer run.
pub const SPAN_TOLERANCE: f64 = 0.05;

/// Compares `b` against `a`.
pub fn compare_trajectories(
    a: &Trajectory,
    b: &Trajectory,
) -> Result<TrajectoryComparison, TrajectoryCompareError> {
    for (which, t) in [("a", a), ("b", b)] {
        if t.samples.len() < 2 {
            return Err(TrajectoryCompareError::TooShort {
                which,
                n: t.samples.len(),
            });
        }
    }
    let (ea, eb) = (
        a.samples[a.samples.len() - 1].t,
        b.samples[b.samples.len() - 1].t,
    );
    // Runs that end at a capture loss stop where each engine observes it: a v-guide crossing the
    // ring plane slowly beside the lip makes that instant sensitive to the integration (STS-49:
    // 3.54 s on the reference, 3.58 s on rapier at 0.5 ms), so the ends may differ by up to
    // SPAN_TOLERANCE of the run; the comparisons below cover the common span (the satellite's
    // final state is its state after the last contact in both).
    if (ea - eb).abs() > 1e-6 * ea.abs().max(1.0) + SPAN_TOLERANCE * ea.max(eb) {
        return Err(TrajectoryCompareError::Span { a: ea, b: eb });
    }
    let spans = |t: &Trajectory| {
        let times: Vec<f64> = t.samples.iter().map(|s| s.t).collect();
        [0, 1].map(|side| {
            let d: Vec<f64> = t
                .samples
                .iter()
                .map(|s| s.contact[side].carrying_indicator())
                .collect();
            contact_span(&times, &d)
        })
    };
    let (ca, cb) = (spans(a), spans(b));
    let diff = |x: Option<f64>, y: Option<f64>| x.zip(y).map(|(x, y)| y - x);
    let (fa, fb) = (
        &a.samples[a.samples.len() - 1],
        &b.samples[b.samples.len() - 1],
    );
    let arr = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let rel = |x: &Vector3<f64>, y: &Vector3<f64>| (y - x).norm() / x.norm().max(f64::MIN_POSITIVE);
    let mut sq_p = 0.0;
    let mut max_p: f64 = 0.0;
    let mut sq_r = 0.0;
    let mut max_r: f64 = 0.0;
    for s in &a.samples {
        let pb = interp(b, s.t, |x| x.bar.position);
        let dp = (pb - s.bar.position).norm();
        // Attitude: interpolate b's quaternion components (nearly equal neighbours), renormalised.
        let qb = interp(b, s.t, |x| x.bar.orientation.as_vector().xyz());
        let wb = {
            let st = &b.samples;
            let i = st.partition_point(|x| x.t <= s.t).clamp(1, st.len() - 1);
            let w = if st[i].t > st[i - 1].t {
                ((s.t - st[i - 1].t) / (st[i].t - st[i - 1].t)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            st[i - 1].bar.orientation.w * (1.0 - w) + st[i].bar.orientation.w * w
        };
        let q_b = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            wb, qb.x, qb.y, qb.z,
        ));
        let dr = s.bar.orientation.angle_to(&q_b);
        sq_p += dp * dp;
        sq_r += dr * dr;
        max_p = max_p.max(dp);
        max_r = max_r.max(dr);
    }
    let n = a.samples.len() as f64;
    Ok(TrajectoryComparison {
        contact_a: ca,
        contact_b: cb,
        contact_start_diff: [
            diff(ca[0].start, cb[0].start),
            diff(ca[1].start, cb[1].start),
        ],
        contact_end_diff: [diff(ca[0].end, cb[0].end), diff(ca[1].end, cb[1].end)],
        satellite_velocity: [arr(&fa.satellite.velocity), arr(&fb.satellite.velocity)],
        satellite_velocity_rel_diff: rel(&fa.satellite.velocity, &fb.satellite.velocity),
        satellite_rates: [arr(&fa.satellite.omega), arr(&fb.satellite.omega)],
        satellite_rates_rel_diff: rel(&fa.satellite.omega, &fb.satellite.omega),
        spin_down: [
            a.samples[0].satellite.omega.x - fa.satellite.omega.x,
            b.samples[0].satellite.omega.x - fb.satellite.omega.x,
        ],
        bar_position_rms: (sq_p / n).sqrt(),
        bar_position_max: max_p,
        bar_attitude_rms: (sq_r / n).sqrt(),
        bar_attitude_max: max_r,
    })
}
