//! Capture loss: the instant the attempt is over, and the force-carrying contact indicator.
//!
//! The v-guide holds the ring lip only inside its mouth ([`scenario::GuideMouth::holds`]). Once a
//! guide's apex is past the ring face with the lip outside the mouth, the guide has missed the lip:
//! either it slid off while seated ([`LossCause::LeftMouth`]) or it crossed the ring plane beside
//! the lip ([`LossCause::PassedOutsideMouth`]). Nothing in the model stops the bar after that (the
//! law gives no force), so the attempt is over: engines stop there (or, if asked, carry on with the
//! bar free of the ring) and record the [`CaptureLoss`].
//!
//! In the kinematic coupling the attempt also ends when no posture holds the palms on the wheel
//! ([`LossCause::NoPosture`]: the bar has left the astronaut's reach); the engines record that
//! themselves, where the posture solve fails.
//!
//! [`CaptureWatch`] is the one rule every engine and coupling applies, at its output instants, to
//! the quantities of the contact law itself (`d_n`, `d_r`, whether the gate was open). With
//! `normal_gate = Ungated` the normal law acts at any radial offset and the watch never fires.

use crate::contact::ContactForce;
use crate::trajectory::{ContactSample, Sample};
use scenario::{Contact, NormalGate, Side};

/// Why the capture was lost.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LossCause {
    /// The guide was holding the lip and the lip left its mouth while the apex was past the ring
    /// face.
    LeftMouth,
    /// The apex crossed the ring face with the lip outside the mouth.
    PassedOutsideMouth,
    /// Kinematic coupling: no posture keeps the feet clamped and both palms on the wheel (the
    /// wheel has left the astronaut's reach), so the hands have lost the bar.
    NoPosture,
}

impl LossCause {
    /// Short name for files (`left_mouth`, `passed_outside_mouth`).
    pub fn name(self) -> &'static str {
        match self {
            LossCause::LeftMouth => "left_mouth",
            LossCause::PassedOutsideMouth => "passed_outside_mouth",
            LossCause::NoPosture => "no_posture",
        }
    }

    /// A phrase for reports ("the ring lip left the mouth").
    pub fn describe(self) -> &'static str {
        match self {
            LossCause::LeftMouth => "the ring lip left the v-guide's mouth past the ring face",
            LossCause::PassedOutsideMouth => "the v-guide passed the ring plane outside the lip",
            LossCause::NoPosture => "no posture keeps both palms on the wheel (out of reach)",
        }
    }
}

/// The end of the attempt: when, which v-guide, why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaptureLoss {
    /// Time, s, interpolated between the two observations that bracket it (see
    /// [`CaptureWatch::observe`]).
    pub time: f64,
    /// The v-guide (`Left` or `Right`; `Centre` for [`LossCause::NoPosture`], the hands).
    pub side: Side,
    /// Why.
    pub cause: LossCause,
}

impl CaptureLoss {
    /// `left`, `right` (v-guides) or `hands`.
    pub fn side_name(&self) -> &'static str {
        match self.side {
            Side::Left => "left",
            Side::Right => "right",
            Side::Centre => "hands",
        }
    }

    /// The hands lost the bar at time `t` (s): no posture holds the palms on the wheel.
    pub fn no_posture(t: f64) -> Self {
        CaptureLoss {
            time: t,
            side: Side::Centre,
            cause: LossCause::NoPosture,
        }
    }
}

/// One v-guide as the watch sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuideState {
    /// Penetration d_n, m (> 0 past the ring face).
    pub d_n: f64,
    /// Radial deviation d_r, m.
    pub d_r: f64,
    /// The law's gate was open (force-carrying contact).
    pub in_contact: bool,
}

impl From<&ContactForce> for GuideState {
    fn from(c: &ContactForce) -> Self {
        GuideState {
            d_n: c.d_n,
            d_r: c.d_r,
            in_contact: c.in_contact,
        }
    }
}

impl From<&ContactSample> for GuideState {
    fn from(c: &ContactSample) -> Self {
        GuideState {
            d_n: c.d_n,
            d_r: c.d_r,
            in_contact: c.in_contact,
        }
    }
}

impl ContactSample {
    /// A continuous signal, m, positive exactly while this v-guide carries force: `d_n` while the
    /// gate is open, else `min(d_n, 0)`. Interval ends found as its zero crossings interpolate where
    /// the apex crosses the ring face and fall on the sample where the lip leaves the mouth.
    pub fn carrying_indicator(&self) -> f64 {
        if self.in_contact {
            self.d_n
        } else {
            self.d_n.min(0.0)
        }
    }
}

/// Watches the two v-guides for the loss of the capture, one observation at a time.
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureWatch {
    /// The mouth's capture range, m; `None` when the law is ungated (the watch never fires).
    capture_range: Option<f64>,
    /// The previous observation.
    last: Option<(f64, [GuideState; 2])>,
    /// The loss, once found.
    lost: Option<CaptureLoss>,
}

impl CaptureWatch {
    /// A watch for the scenario's contact law.
    pub fn new(contact: &Contact) -> Self {
        CaptureWatch {
            capture_range: match contact.normal_gate {
                NormalGate::Mouth => Some(contact.mouth.capture_range()),
                NormalGate::Ungated => None,
            },
            last: None,
            lost: None,
        }
    }

    /// How far past the loss condition a guide is, m: `min(d_n, |d_r| - capture_range)`, positive
    /// exactly when the apex is past the ring face with the lip outside the mouth.
    fn margin(range: f64, g: &GuideState) -> f64 {
        g.d_n.min(g.d_r.abs() - range)
    }

    /// Feeds the observation at time `t` (s, increasing) of the left and right guide; returns the
    /// loss at the first observation where it has happened (and only then).
    ///
    /// The time is the zero crossing of the margin `min(d_n, |d_r| - capture_range)`, interpolated
    /// linearly from the previous observation (the observation's own time if there is none). If
    /// both guides are lost between the same two observations the earlier crossing wins (the left
    /// guide on a tie). The cause is [`LossCause::LeftMouth`] if that guide carried force at the
    /// previous observation.
    pub fn observe(&mut self, t: f64, sides: [GuideState; 2]) -> Option<CaptureLoss> {
        let last = self.last.replace((t, sides));
        let range = self.capture_range?;
        if self.lost.is_some() {
            return None;
        }
        let mut found: Option<CaptureLoss> = None;
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let m1 = Self::margin(range, &sides[k]);
            if m1 <= 0.0 {
                continue;
            }
            let (time, was_holding) = match last {
                Some((t0, prev)) => {
                    let m0 = Self::margin(range, &prev[k]);
                    let time = if m0 < 0.0 {
                        t0 + (t - t0) * (-m0 / (m1 - m0))
                    } else {
                        t0
                    };
                    (time, prev[k].in_contact)
                }
                None => (t, false),
            };
            let cause = if was_holding {
                LossCause::LeftMouth
            } else {
                LossCause::PassedOutsideMouth
            };
            if found.is_none_or(|f| time < f.time) {
                found = Some(CaptureLoss { time, side, cause });
            }
        }
        self.lost = found;
        found
    }

    /// The loss, if one was observed.
    pub fn lost(&self) -> Option<CaptureLoss> {
        self.lost
    }
}

/// The first sample of a recorded run at which the capture is lost, with the loss: `watch` (fresh,
/// e.g. `CaptureWatch::new(&scenario.contact)`) fed the samples in order, the same rule the
/// engines apply while running.
pub fn first_capture_loss(
    mut watch: CaptureWatch,
    samples: &[Sample],
) -> Option<(usize, CaptureLoss)> {
    samples.iter().enumerate().find_map(|(i, s)| {
        watch
            .observe(s.t, [(&s.contact[0]).into(), (&s.contact[1]).into()])
            .map(|loss| (i, loss))
    })
}
