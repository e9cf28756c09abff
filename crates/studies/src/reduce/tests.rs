//! Reduction of synthetic runs with known intervals, rates and forces.

use super::*;
use crate::capture::RawCapture;

/// Interpolated crossings of piecewise-linear signals are exact up to roundoff.
const TOL: f64 = 1e-9;

fn capture() -> CaptureParams {
    RawCapture {
        source: None,
        trigger_angles_deg: vec![45.0],
        radial_tolerance_m: 0.02,
        attitude_tolerance_deg: 5.0,
    }
    .validate("")
    .unwrap()
}

/// Left side in contact on (0.75, 6.25) s, right on (1.25, 6.05) s (indicators are linear ramps
/// crossing zero there), spin 0.1 rad/s slowing linearly to 0.09 rad/s over 8 s.
fn rows() -> Vec<RunRow> {
    (0..=80)
        .map(|i| {
            let t = i as f64 * 0.1;
            let tri = |a: f64, b: f64| (t - a).min(b - t);
            RunRow {
                t,
                contact_indicator: [tri(0.75, 6.25), tri(1.25, 6.05)],
                normal_force: [
                    if t > 0.75 && t < 6.25 { 30.0 } else { 0.0 },
                    12.0 * (t / 8.0),
                ],
                radial_deviation: [0.0, 0.01],
                sat_velocity: [0.005 * t, 0.0, 0.0],
                sat_omega_body: [0.1 - 0.01 * t / 8.0, 1e-4, -2e-4],
                hand_force: [3.0, 4.0, 0.0],
                attitude_error: 0.01,
            }
        })
        .collect()
}

#[track_caller]
fn close(a: f64, b: f64) {
    assert!((a - b).abs() < TOL, "{a} vs {b}");
}

#[test]
fn intervals_rates_and_peaks() {
    let out = reduce(&rows(), &capture()).unwrap();
    let s = &out.summary;
    close(s.first_contact_s.unwrap(), 0.75);
    close(s.contact_duration_s, 6.25 - 0.75);
    close(s.total_contact_s, 5.5);
    assert_eq!(s.contact_intervals, 2);
    close(s.sat_final_vx_m_per_s, 0.04);
    close(s.spin_down_deg_per_s, 0.01f64.to_degrees());
    close(s.sat_yaw_rate_deg_per_s, 1e-4f64.to_degrees());
    close(s.peak_hand_force_n, 5.0);
    close(s.peak_contact_force_n, 30.0);
    // Seated while both touch: samples 1.3 .. 6.0 s.
    let c = out.capture.unwrap();
    close(c.longest_seated_s, 6.0 - 1.3);
    assert!(!c.success);
}

#[test]
fn empty_run_is_an_error() {
    assert_eq!(reduce(&[], &capture()).unwrap_err(), ReduceError::Empty);
}
