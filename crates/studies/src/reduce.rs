//! Reducing a sampled run (any engine) to a [`CaseOutcome`]: contact intervals, satellite rates,
//! peak forces and the capture verdict.
//!
//! # Frames and units
//! [`RunRow`] vectors are world-frame except `sat_omega_body`, which is in the satellite body frame
//! (x = spin axis). SI in, degrees out only in the outcome's `*_deg*` fields. A side is in contact
//! where its `contact_indicator` is positive; interval ends are the indicator's linearly
//! interpolated zero crossings (`report::intervals`), so durations do not jump with the output step. The capture
//! criterion works on the samples themselves (seated from the first to the last seated sample).

use crate::capture::{self, CaptureError, CaptureParams, SeatSample};
use crate::case::{CaseOutcome, CaseSummary};
use report::intervals::{positive_intervals, union, Interval};

/// One output instant of a run, as every engine can provide it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunRow {
    pub t: f64,
    /// Per side (left, right): positive exactly while that v-guide touches the ring, m.
    pub contact_indicator: [f64; 2],
    /// Normal contact force per side, N (>= 0).
    pub normal_force: [f64; 2],
    /// Radial deviation of each apex from the nearest ring point, m.
    pub radial_deviation: [f64; 2],
    /// Satellite CoM velocity (world), m/s.
    pub sat_velocity: [f64; 3],
    /// Satellite angular velocity in its body frame, rad/s (x = spin).
    pub sat_omega_body: [f64; 3],
    /// Total hand force on the bar (normal push plus tangential, world), N.
    pub hand_force: [f64; 3],
    /// Angle between the bar's forward axis and the ring's inward normal, rad.
    pub attitude_error: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReduceError {
    #[error("the run has no samples")]
    Empty,
    #[error("capture criterion: {0}")]
    Capture(#[from] CaptureError),
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Reduce a run to its outcome.
pub fn reduce(rows: &[RunRow], capture: &CaptureParams) -> Result<CaseOutcome, ReduceError> {
    let (first, last) = match (rows.first(), rows.last()) {
        (Some(f), Some(l)) => (f, l),
        _ => return Err(ReduceError::Empty),
    };
    let t: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let sides: Vec<Vec<Interval>> = (0..2)
        .map(|k| {
            let s: Vec<f64> = rows.iter().map(|r| r.contact_indicator[k]).collect();
            positive_intervals(&t, &s)
        })
        .collect();
    let overall = union(&[&sides[0], &sides[1]]);
    let longest = overall
        .iter()
        .map(|iv| iv.end - iv.start)
        .fold(0.0, f64::max);
    let total: f64 = overall.iter().map(|iv| iv.end - iv.start).sum();

    // Spin angle: trapezoidal integral of the body spin rate (unwrapped by construction).
    let mut spin_angle = 0.0;
    let mut seats = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if i > 0 {
            let p = &rows[i - 1];
            spin_angle += 0.5 * (r.t - p.t) * (r.sat_omega_body[0] + p.sat_omega_body[0]);
        }
        seats.push(SeatSample {
            t: r.t,
            spin_angle,
            in_contact: [r.contact_indicator[0] > 0.0, r.contact_indicator[1] > 0.0],
            radial_deviation: r.radial_deviation,
            attitude_error: r.attitude_error,
        });
    }
    let verdict = capture::evaluate(&seats, capture)?;
    let deg = f64::to_degrees;
    let summary = CaseSummary {
        first_contact_s: overall.first().map(|iv| iv.start),
        contact_duration_s: longest,
        total_contact_s: total,
        contact_intervals: (sides[0].len() + sides[1].len()) as u32,
        sat_final_vx_m_per_s: last.sat_velocity[0],
        spin_initial_deg_per_s: deg(first.sat_omega_body[0]),
        spin_final_deg_per_s: deg(last.sat_omega_body[0]),
        spin_down_deg_per_s: deg(first.sat_omega_body[0] - last.sat_omega_body[0]),
        sat_yaw_rate_deg_per_s: deg(last.sat_omega_body[1]),
        sat_pitch_rate_deg_per_s: deg(last.sat_omega_body[2]),
        peak_hand_force_n: rows.iter().map(|r| norm(r.hand_force)).fold(0.0, f64::max),
        peak_contact_force_n: rows.iter().flat_map(|r| r.normal_force).fold(0.0, f64::max),
    };
    Ok(CaseOutcome {
        summary,
        capture: Some(verdict),
    })
}

#[cfg(test)]
mod tests;
