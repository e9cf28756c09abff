//! Contact intervals of a sampled signal: where it is positive, its interpolated zero crossings,
//! and the union of interval lists.
//!
//! A side is in contact where its indicator (the penetration `d_n` of the contact law, or any
//! signal positive exactly while in contact) is `> 0`. Interval ends are the indicator's linearly
//! interpolated zero crossings, so durations do not jump with the output step. An interval still
//! open at the last sample closes there.

use serde::{Deserialize, Serialize};

/// A closed time interval `[start, end]` in s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// s.
    pub start: f64,
    /// s, `>= start`.
    pub end: f64,
}

impl Interval {
    /// `end - start`, s.
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// First touch and last release of one side, s (`None`: never in contact).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ContactSpan {
    /// First touch, s.
    pub start: Option<f64>,
    /// Last release (or the end of the run if still in contact), s.
    pub end: Option<f64>,
}

/// Intervals where `s(t) > 0`, ends at linearly interpolated zero crossings; an interval still
/// open at the end closes at the last sample.
///
/// `t`: sample times, s, increasing; `s`: the signal at those times (only the first
/// `min(t.len(), s.len())` samples are read). A signal positive at the first sample starts an
/// interval at `t[0]`.
pub fn positive_intervals(t: &[f64], s: &[f64]) -> Vec<Interval> {
    let cross = |i: usize| -> f64 {
        let (s0, s1) = (s[i - 1], s[i]);
        if s1 == s0 {
            t[i]
        } else {
            t[i - 1] + (t[i] - t[i - 1]) * (s0 / (s0 - s1)).clamp(0.0, 1.0)
        }
    };
    let mut out = Vec::new();
    let mut start = None;
    for (i, &si) in s.iter().enumerate().take(t.len()) {
        let on = si > 0.0;
        match (on, start) {
            (true, None) => start = Some(if i == 0 { t[0] } else { cross(i) }),
            (false, Some(t0)) => {
                out.push(Interval {
                    start: t0,
                    end: cross(i),
                });
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(t0), Some(&t1)) = (start, t.last()) {
        out.push(Interval { start: t0, end: t1 });
    }
    out
}

/// The first zero crossing into `s > 0` and the last one out of it (the end of the run if the
/// signal is still positive there): the first and last ends of [`positive_intervals`].
pub fn contact_span(t: &[f64], s: &[f64]) -> ContactSpan {
    let iv = positive_intervals(t, s);
    ContactSpan {
        start: iv.first().map(|i| i.start),
        end: iv.last().map(|i| i.end),
    }
}

/// Union of interval lists, each sorted by start: overlapping and touching intervals merge.
pub fn union(lists: &[&[Interval]]) -> Vec<Interval> {
    let mut all: Vec<Interval> = lists.iter().flat_map(|l| l.iter().copied()).collect();
    all.sort_by(|a, b| a.start.total_cmp(&b.start));
    let mut out: Vec<Interval> = Vec::new();
    for iv in all {
        match out.last_mut() {
            Some(last) if iv.start <= last.end => last.end = last.end.max(iv.end),
            _ => out.push(iv),
        }
    }
    out
}

/// Trapezoidal integral of `y(t)`.
pub fn trapezoid(t: &[f64], y: &[f64]) -> f64 {
    t.windows(2)
        .zip(y.windows(2))
        .map(|(tt, yy)| 0.5 * (tt[1] - tt[0]) * (yy[0] + yy[1]))
        .sum()
}

#[cfg(test)]
mod tests;
