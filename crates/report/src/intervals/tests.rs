//! Intervals, crossings and unions of constructed signals with known zero crossings.

use super::*;

/// Linear interpolation of a linear signal is exact up to roundoff.
const TOL_CROSSING: f64 = 1e-12;

#[track_caller]
fn check_interval(got: &Interval, start: f64, end: f64) {
    assert!(
        (got.start - start).abs() < TOL_CROSSING && (got.end - end).abs() < TOL_CROSSING,
        "{got:?}, expected [{start}, {end}]"
    );
}

#[test]
fn intervals_start_and_end_at_interpolated_crossings() {
    // s(t) = 0.25 - |t - 0.5|: positive on (0.25, 0.75), sampled every 0.1 s.
    let t: Vec<f64> = (0..=10).map(|i| 0.1 * i as f64).collect();
    let s: Vec<f64> = t.iter().map(|&x| 0.25 - (x - 0.5).abs()).collect();
    let iv = positive_intervals(&t, &s);
    assert_eq!(iv.len(), 1);
    check_interval(&iv[0], 0.25, 0.75);
}

#[test]
fn two_contacts_give_two_intervals() {
    // Positive on (0.5, 2.25) and on (3.75, 4.0]: the second is still open at the end.
    let t = [0.0, 1.0, 2.0, 3.0, 4.0];
    let s = [-1.0, 1.0, 1.0, -3.0, 1.0];
    let iv = positive_intervals(&t, &s);
    assert_eq!(iv.len(), 2);
    check_interval(&iv[0], 0.5, 2.25);
    check_interval(&iv[1], 3.75, 4.0);
}

#[test]
fn interval_open_at_the_end_closes_at_the_last_sample() {
    let t = [0.0, 1.0, 2.0];
    let iv = positive_intervals(&t, &[-1.0, 1.0, 1.0]);
    assert_eq!(iv.len(), 1);
    check_interval(&iv[0], 0.5, 2.0);
}

#[test]
fn positive_first_sample_starts_at_the_first_time() {
    let iv = positive_intervals(&[1.0, 2.0, 3.0], &[2.0, 1.0, -1.0]);
    assert_eq!(iv.len(), 1);
    check_interval(&iv[0], 1.0, 2.5);
}

#[test]
fn a_signal_that_only_touches_zero_is_never_in_contact() {
    assert!(positive_intervals(&[0.0, 1.0, 2.0], &[-1.0, 0.0, -1.0]).is_empty());
    assert!(positive_intervals(&[], &[]).is_empty());
}

#[test]
fn crossings_are_interpolated() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let s = contact_span(&t, &[-1.0, 1.0, 1.0, -3.0]);
    assert_eq!(s.start, Some(0.5));
    assert_eq!(s.end, Some(2.25));
    let never = contact_span(&t, &[-1.0; 4]);
    assert_eq!(
        never,
        ContactSpan {
            start: None,
            end: None
        }
    );
    let still = contact_span(&t, &[-1.0, -1.0, 1.0, 1.0]);
    assert_eq!(still.start, Some(1.5));
    assert_eq!(still.end, Some(3.0));
}

#[test]
fn span_runs_from_the_first_touch_to_the_last_release() {
    let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let s = contact_span(&t, &[-1.0, 1.0, -1.0, -1.0, 3.0, -1.0]);
    assert_eq!(s.start, Some(0.5));
    assert_eq!(s.end, Some(4.75));
}

#[test]
fn union_merges_overlaps() {
    let a = [
        Interval {
            start: 0.8,
            end: 2.0,
        },
        Interval {
            start: 3.0,
            end: 4.0,
        },
    ];
    let b = [Interval {
        start: 1.3,
        end: 3.5,
    }];
    let u = union(&[&a, &b]);
    assert_eq!(u.len(), 1);
    check_interval(&u[0], 0.8, 4.0);
}

#[test]
fn touching_intervals_merge_in_the_union() {
    let a = [
        Interval {
            start: 0.0,
            end: 1.0,
        },
        Interval {
            start: 3.0,
            end: 4.0,
        },
    ];
    let b = [Interval {
        start: 1.0,
        end: 2.0,
    }];
    assert_eq!(
        union(&[&a, &b]),
        [
            Interval {
                start: 0.0,
                end: 2.0
            },
            Interval {
                start: 3.0,
                end: 4.0
            }
        ]
    );
}

#[test]
fn trapezoid_integrates_linear_exactly() {
    let t = [0.0, 0.5, 2.0];
    assert!((trapezoid(&t, &[1.0, 2.0, 5.0]) - 6.0).abs() < 1e-15);
}
