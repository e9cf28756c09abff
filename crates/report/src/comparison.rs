//! The published-results table: every entry of `published.json` beside our value, the difference and,
//! where the paper contradicts itself, a note that says how (docs/model.md, "Reporting").

use serde::{Deserialize, Serialize};

use crate::published::{Published, PublishedError, PublishedValue};
use crate::summary::{BodyRates, PeakTorque, Summary, TorqueParts};

/// The physical constants the momentum budget needs, taken from the scenario (never literals here).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BudgetConstants {
    /// Satellite mass, kg, and spin-axis moment of inertia, kg m^2.
    pub satellite_mass: f64,
    pub satellite_ixx: f64,
    /// Friction coefficient (eq. 3), ring radius r_s, m.
    pub mu: f64,
    pub ring_radius: f64,
    /// Hand-force gain C_p (eq. 4), N/m, and reach R, m.
    pub c_p: f64,
    pub reach: f64,
}

/// The momentum budget the paper's numbers imply, beside ours (all forces in N).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MomentumBudget {
    /// Contact span the paper states (6.3 - 0.7), s.
    pub published_span: f64,
    /// Mean normal force implied by the published final velocity: m dv / span.
    pub implied_by_velocity: f64,
    /// Mean normal force implied by the published spin-down: Ixx d(omega) / (mu r_s span).
    pub implied_by_spin_down: f64,
    /// Hand push available at the published reach left: C_p (R - e0).
    pub hand_push_available: f64,
    /// Force that the published 0.12 m/s^2 needs: m a.
    pub implied_by_acceleration: f64,
    /// Our mean normal force over our contact span.
    pub ours_mean_normal: f64,
}

/// Our side of one row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ours {
    Number(f64),
    Text(String),
    /// Not computed in this run (e.g. torques without the inverse-dynamics pass), with the reason.
    Missing(String),
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    pub quantity: String,
    pub unit: Option<String>,
    pub published: PublishedValue,
    pub ours: Ours,
    /// `ours - published` where both are numbers; for a published range, the distance to the range.
    pub difference: Option<f64>,
    /// Where the paper is inconsistent, or how our number is defined.
    pub note: String,
    /// Our value in a second run (see [`Comparison::second`]), if one was added.
    pub ours_second: Option<Ours>,
    /// Our value in each further run of [`Comparison::columns`] (`None`: the row is not in it).
    #[serde(default)]
    pub ours_columns: Vec<Option<Ours>>,
}

/// The full comparison.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub rows: Vec<Row>,
    pub budget: MomentumBudget,
    /// What the second column of ours is (e.g. "s = -1"), if one was added.
    pub second: Option<String>,
    /// Labels of further columns (e.g. calibrated variants), one per entry of each row's
    /// `ours_columns`.
    #[serde(default)]
    pub columns: Vec<String>,
}

/// The quantity names of `published.json` that this crate knows how to compute. A test checks that
/// every entry of the shipped file is among them, so a renamed entry cannot silently drop out.
pub const KNOWN_QUANTITIES: &[&str] = &[
    "left v-guide first contact time",
    "right v-guide first contact time",
    "initial capture-bar yaw sign",
    "duration of initial forward X acceleration of capture bar",
    "initial arm extension e0",
    "remaining reach envelope R - e0",
    "contact start time",
    "contact end time",
    "contact duration (Conclusion)",
    "satellite X acceleration",
    "satellite final X velocity",
    "satellite initial spin (roll) rate",
    "satellite final spin (roll) rate",
    "satellite imparted yaw rate",
    "satellite imparted pitch rate",
    "shoulder Z-axis rotation, settled",
    "elbow Z-axis rotation, settled",
    "wrist Z-axis rotation, settled",
    "max deviation of other body joints from start",
    "astronaut strength limit (most joint dof)",
    "peak left ankle torque",
    "peak left knee torque",
    "peak left hip torque",
    "peak upper-body torque (left shoulder)",
    "spacesuit force-precision threshold",
];

fn fmt_opt(t: Option<f64>) -> Ours {
    match t {
        Some(v) => Ours::Number(v),
        None => Ours::Missing("no contact in this run".into()),
    }
}

fn torque(s: &Summary, pick: impl Fn(&crate::summary::TorqueSummary) -> &PeakTorque) -> Ours {
    match &s.torques {
        Some(t) => Ours::Number(pick(t).value),
        None => Ours::Missing("inverse-dynamics pass not run".into()),
    }
}

fn joints(s: &Summary, pick: impl Fn(&crate::summary::JointSummary) -> f64) -> Ours {
    match &s.joints {
        Some(j) => Ours::Number(pick(j)),
        None => Ours::Missing("no posture in this run".into()),
    }
}

impl MomentumBudget {
    /// The budget from the published numbers and the scenario's constants.
    pub fn new(
        published: &Published,
        c: &BudgetConstants,
        summary: &Summary,
    ) -> Result<Self, PublishedError> {
        let span =
            published.number("contact end time")? - published.number("contact start time")?;
        let dv = published.number("satellite final X velocity")?;
        let spin0 = published.number("satellite initial spin (roll) rate")?;
        let spin1 = published.number("satellite final spin (roll) rate")?;
        let e0 = published.number("initial arm extension e0")?;
        let accel = published.number("satellite X acceleration")?;
        let d_omega = (spin0 - spin1).to_radians();
        Ok(MomentumBudget {
            published_span: span,
            implied_by_velocity: c.satellite_mass * dv / span,
            implied_by_spin_down: c.satellite_ixx * d_omega / (c.mu * c.ring_radius * span),
            hand_push_available: c.c_p * (c.reach - e0),
            implied_by_acceleration: c.satellite_mass * accel,
            ours_mean_normal: summary.contact.mean_normal_force,
        })
    }
}

/// Builds the table for every entry of `published`, in file order.
pub fn compare(
    published: &Published,
    summary: &Summary,
    constants: &BudgetConstants,
) -> Result<Comparison, PublishedError> {
    let budget = MomentumBudget::new(published, constants, summary)?;
    let s = summary;
    let budget_note = format!(
        "momentum budget: the published final velocity implies {:.1} N of mean normal force over {:.1} s and the \
         spin-down {:.1} N, while C_p (R - e0) leaves {:.1} N of hand push; ours averages {:.1} N",
        budget.implied_by_velocity,
        budget.published_span,
        budget.implied_by_spin_down,
        budget.hand_push_available,
        budget.ours_mean_normal
    );
    let mut rows = Vec::with_capacity(published.results.len());
    for entry in &published.results {
        let q = entry.quantity.as_str();
        let (ours, note): (Ours, String) = match q {
            "left v-guide first contact time" => (fmt_opt(s.contact.left_first), String::new()),
            "right v-guide first contact time" => (fmt_opt(s.contact.right_first), String::new()),
            "initial capture-bar yaw sign" => {
                let sign = if s.bar.min_yaw_before_contact < 0.0 { "negative" } else { "not negative" };
                let text = format!(
                    "{sign} (min {:.3} deg before first contact), final {:.3} deg",
                    s.bar.min_yaw_before_contact, s.bar.final_yaw
                );
                (Ours::Text(text), String::new())
            }
            "duration of initial forward X acceleration of capture bar" => (
                fmt_opt(s.bar.forward_acceleration_end),
                "ours: first time the bar's X velocity stops growing".into(),
            ),
            "initial arm extension e0" => (
                Ours::Number(s.arm.initial),
                "ours: shoulder midpoint to wheel centre in the Table 1 posture".into(),
            ),
            "remaining reach envelope R - e0" => (Ours::Number(s.arm.reach - s.arm.initial), String::new()),
            "contact start time" => (
                fmt_opt(s.contact.first),
                "the paper is inconsistent: 0.7 s here, 0.8 s for the left v-guide (Fig. 2 sentence)".into(),
            ),
            "contact end time" => (
                fmt_opt(s.contact.last),
                match (&s.capture_lost, s.contact.last) {
                    (Some(lost), _) => format!("ours: capture lost at {:.2} s ({})", lost.time, lost.describe()),
                    (None, Some(t)) if (t - s.duration).abs() < 1e-9 => "ours: still in contact at the end of the run".into(),
                    _ => String::new(),
                },
            ),
            "contact duration (Conclusion)" => (
                Ours::Number(s.contact.span),
                "ours: last contact end minus first touch".into(),
            ),
            "satellite X acceleration" => (
                Ours::Number(s.satellite.mean_x_acceleration),
                format!(
                    "the paper is inconsistent: 0.12 m/s^2 needs {:.0} N on the satellite and would reach 0.047 m/s \
                     in {:.2} s; 0.012 m/s^2 fits; ours is the mean over the contact span (peak {:.4} m/s^2)",
                    budget.implied_by_acceleration,
                    published.number("satellite final X velocity")? / published.number(q)?,
                    s.satellite.peak_x_acceleration
                ),
            ),
            "satellite final X velocity" => (Ours::Number(s.satellite.final_velocity[0]), budget_note.clone()),
            "satellite initial spin (roll) rate" => (
                Ours::Number(s.satellite.rates_initial.roll),
                "the paper is inconsistent: 6.02 deg/s here, 1 rpm = 6.00 deg/s in Methods (we start at 1 rpm)".into(),
            ),
            "satellite final spin (roll) rate" => (Ours::Number(s.satellite.rates_final.roll), budget_note.clone()),
            "satellite imparted yaw rate" => body_rate(s, |b| b.yaw, "y"),
            "satellite imparted pitch rate" => body_rate(s, |b| b.pitch, "z"),
            "shoulder Z-axis rotation, settled" => (
                joints(s, |j| j.settled_shoulder_pitch.left),
                joint_note(s, |j| (j.settled_shoulder_pitch, j.initial_shoulder_pitch)),
            ),
            "elbow Z-axis rotation, settled" => (
                joints(s, |j| j.settled_elbow.left),
                joint_note(s, |j| (j.settled_elbow, j.initial_elbow)),
            ),
            "wrist Z-axis rotation, settled" => (
                joints(s, |j| j.settled_wrist_pitch.left),
                joint_note(s, |j| (j.settled_wrist_pitch, j.initial_wrist_pitch)),
            ),
            "max deviation of other body joints from start" => (
                joints(s, |j| j.max_other_deviation),
                match &s.joints {
                    Some(j) => format!(
                        "upper bound; ours: {}; lower body and torso: {:.2} deg ({})",
                        j.max_other_deviation_dof, j.max_lower_body_deviation, j.max_lower_body_deviation_dof
                    ),
                    None => String::new(),
                },
            ),
            "astronaut strength limit (most joint dof)" => (
                match &s.torques {
                    Some(t) => Ours::Number(t.overall.value.abs()),
                    None => Ours::Missing("inverse-dynamics pass not run".into()),
                },
                match &s.torques {
                    Some(t) => format!(
                        "ours: largest |torque| of any dof ({}, {:.2} s); the paper's claim is 'well within' the band",
                        t.overall.dof, t.overall.time
                    ),
                    None => String::new(),
                },
            ),
            "peak left ankle torque" => (torque(s, |t| &t.left_ankle), parts_note(s, |p| &p.left_ankle)),
            "peak left knee torque" => (torque(s, |t| &t.left_knee), parts_note(s, |p| &p.left_knee)),
            "peak left hip torque" => (torque(s, |t| &t.left_hip), parts_note(s, |p| &p.left_hip)),
            "peak upper-body torque (left shoulder)" => (
                torque(s, |t| &t.left_shoulder),
                match &s.torques {
                    Some(t) => format!(
                        "{}; largest upper-body peak: {} {:.2} N m",
                        parts_note(s, |p| &p.left_shoulder),
                        t.upper_body.dof,
                        t.upper_body.value
                    ),
                    None => String::new(),
                },
            ),
            "spacesuit force-precision threshold" => (
                Ours::Number(s.hand.peak_normal),
                "ours: peak commanded hand normal force F_Hn (eq. 4)".into(),
            ),
            other => (
                Ours::Missing(format!("quantity `{other}` is not known to the report crate")),
                String::new(),
            ),
        };
        let difference = match (&ours, entry.value.range()) {
            (Ours::Number(v), Some((lo, hi))) => Some(if *v < lo {
                v - lo
            } else if *v > hi {
                v - hi
            } else {
                0.0
            }),
            _ => None,
        };
        rows.push(Row {
            quantity: entry.quantity.clone(),
            unit: entry.unit.clone(),
            published: entry.value.clone(),
            ours,
            difference,
            note,
            ours_second: None,
            ours_columns: Vec::new(),
        });
    }
    Ok(Comparison {
        rows,
        budget,
        second: None,
        columns: Vec::new(),
    })
}

/// A transverse rate row: the body-frame component at the end of contact (it stays put there,
/// while world-frame components rotate with the spin), with magnitude and phase in the note.
fn body_rate(s: &Summary, pick: impl Fn(&BodyRates) -> f64, axis: &str) -> (Ours, String) {
    match &s.satellite.body_rates_end_of_contact {
        Some(b) => (
            Ours::Number(pick(b)),
            format!(
                "body-frame rate about {axis} at the end of contact ({:.2} s); transverse {:.4} deg/s at \
                 phase {:.1} deg (end of run: {:.4} deg/s at {:.1} deg)",
                b.time,
                b.transverse,
                b.transverse_phase,
                s.satellite.body_rates_final.transverse,
                s.satellite.body_rates_final.transverse_phase
            ),
        ),
        None => (Ours::Missing("no contact".into()), String::new()),
    }
}

fn joint_note(
    s: &Summary,
    pick: impl Fn(&crate::summary::JointSummary) -> (crate::summary::Pair, crate::summary::Pair),
) -> String {
    match &s.joints {
        Some(j) => {
            let (settled, initial) = pick(j);
            format!(
                "left {:.1} / right {:.1} (from {:.1} / {:.1}), mean of the last {:.1} s",
                settled.left, settled.right, initial.left, initial.right, j.settled_window
            )
        }
        None => String::new(),
    }
}

/// Where the total peak sits, and the static (loads alone) and inertial parts' peaks of the same
/// joint, over the run and inside force-carrying contact.
fn parts_note(s: &Summary, pick: impl Fn(&TorqueParts) -> &PeakTorque) -> String {
    let Some(t) = &s.torques else {
        return String::new();
    };
    let p = t.total();
    let total = pick(&p);
    let mut note = format!("{} at {:.2} s", total.dof, total.time);
    if let (Some(st), Some(inert)) = (&t.static_part, &t.inertial) {
        note += &format!(
            "; static {:.2}, inertial {:.2} N m",
            pick(st).value,
            pick(inert).value
        );
    }
    if let Some(c) = &t.in_contact {
        note += &format!("; in contact: total {:.2}", pick(&c.total).value);
        if let (Some(st), Some(inert)) = (&c.static_part, &c.inertial) {
            note += &format!(
                ", static {:.2}, inertial {:.2}",
                pick(st).value,
                pick(inert).value
            );
        }
    }
    note
}

impl Comparison {
    /// Adds `other`'s values (the same table for a second run, e.g. the damped hand-law sign) as a
    /// second column of ours labelled `label`; rows are matched by quantity.
    pub fn add_second(&mut self, label: &str, other: &Comparison) {
        self.second = Some(label.to_string());
        for row in &mut self.rows {
            row.ours_second = other
                .rows
                .iter()
                .find(|o| o.quantity == row.quantity)
                .map(|o| o.ours.clone());
        }
    }

    /// Adds `other`'s values as a further column labelled `label` (rows matched by quantity).
    pub fn add_column(&mut self, label: &str, other: &Comparison) {
        self.columns.push(label.to_string());
        for row in &mut self.rows {
            let v = other
                .rows
                .iter()
                .find(|o| o.quantity == row.quantity)
                .map(|o| o.ours.clone());
            row.ours_columns.push(v);
        }
    }

    /// The table as fixed-width text for the terminal.
    pub fn to_text(&self) -> String {
        let show = |o: &Ours| match o {
            Ours::Number(v) => format_number(*v),
            Ours::Text(t) => t.clone(),
            Ours::Missing(why) => format!("n/a ({why})"),
        };
        // Extra columns: the second run, then the further ones, each `(header, width, label of
        // its continuation line)`.
        let mut extras: Vec<(String, usize, String)> = Vec::new();
        if let Some(label) = &self.second {
            extras.push((format!("ours, {label}"), 12, "second:".into()));
        }
        for label in &self.columns {
            extras.push((label.clone(), label.len().max(12), format!("{label}:")));
        }
        let mut out = String::new();
        out.push_str(&format!(
            "{:<58} {:>16} {:>12} {:>10}",
            "quantity [unit]", "published", "ours", "diff"
        ));
        for (header, width, _) in &extras {
            out.push_str(&format!(" {header:>width$}"));
        }
        out.push_str("  note\n");
        for r in &self.rows {
            let name = match &r.unit {
                Some(u) => format!("{} [{}]", r.quantity, u),
                None => r.quantity.clone(),
            };
            let ours = show(&r.ours);
            let diff = r.difference.map(format_number).unwrap_or_default();
            let published = r.published.display();
            let mut values: Vec<String> = Vec::new();
            if self.second.is_some() {
                values.push(r.ours_second.as_ref().map(show).unwrap_or_default());
            }
            for k in 0..self.columns.len() {
                values.push(
                    r.ours_columns
                        .get(k)
                        .and_then(|o| o.as_ref())
                        .map(show)
                        .unwrap_or_default(),
                );
            }
            let too_wide = values
                .iter()
                .zip(&extras)
                .any(|(v, (_, width, _))| v.len() > *width);
            if ours.len() > 12 || too_wide {
                out.push_str(&format!("{name:<58} {published:>16} {ours}\n"));
                for (v, (_, _, label)) in values.iter().zip(&extras) {
                    out.push_str(&format!("{:<58} {label:>16} {v}\n", ""));
                }
                if !r.note.is_empty() {
                    out.push_str(&format!(
                        "{:<58} {:>16} {:>12} {:>10}  {}\n",
                        "", "", "", diff, r.note
                    ));
                }
            } else {
                out.push_str(&format!("{name:<58} {published:>16} {ours:>12} {diff:>10}"));
                for (v, (_, width, _)) in values.iter().zip(&extras) {
                    out.push_str(&format!(" {v:>width$}"));
                }
                out.push_str(&format!("  {}\n", r.note));
            }
        }
        out
    }
}

/// Four significant digits, plain notation for ordinary magnitudes.
pub fn format_number(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if (-3..5).contains(&mag) {
        let decimals = (3 - mag).max(0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.3e}")
    }
}
