//! The misfit of one run against the published numbers: what `sandbox calibrate` minimises.
//!
//! `misfit = sum_i ((ours_i - published_i) / sigma_i)^2 + penalties`, with the targets, their
//! tolerances sigma_i and the penalties read from the calibration file (`assets/calibration.json`)
//! and the published values from `assets/published.json`. Everything is computed from a run's
//! [`Summary`] alone, so the misfit of any written `summary.json` can be recomputed.

use report::{Published, Summary};
use serde::{Deserialize, Serialize};

use super::config::{CalibrationFile, OursKind};

/// One target of the objective, with its published value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// The target's name: its `published.json` quantity or its label.
    pub quantity: String,
    /// What is compared with it.
    pub ours: OursKind,
    /// The published value (the spin-down: initial minus final spin rate).
    pub published: f64,
    /// Tolerance sigma, in the published unit.
    pub sigma: f64,
    pub unit: String,
}

/// The penalties (docs/model.md, "Calibration").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Penalties {
    /// Scale of the reach overshoot, m: `((max e before contact ends - R) / scale)^2` when positive.
    pub reach_scale: f64,
    /// Hand-force limit, N (the published spacesuit force-precision threshold) and the scale of
    /// the excess: `((max |F_Hn| - limit) / scale)^2` when positive.
    pub force_limit: f64,
    pub force_scale: f64,
    /// Contact intervals per side that end after `first contact + settle_time` beyond the first
    /// cost `extra_interval_weight` each.
    pub settle_time: f64,
    pub extra_interval_weight: f64,
}

/// The objective: targets and penalties.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Objective {
    pub targets: Vec<Target>,
    pub penalties: Penalties,
}

/// One target's term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Residual {
    pub quantity: String,
    pub ours: f64,
    pub published: f64,
    pub sigma: f64,
    /// `(ours - published) / sigma`.
    pub residual: f64,
}

/// The misfit of one run, term by term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Misfit {
    /// Sum of the squared residuals and the penalties.
    pub total: f64,
    pub residuals: Vec<Residual>,
    /// Penalty terms: reach overshoot, force excess, extra contact intervals.
    pub reach_penalty: f64,
    pub force_penalty: f64,
    pub interval_penalty: f64,
    /// The quantities the penalties are computed from: largest e before the last contact ends (m),
    /// largest |F_Hn| (N), contact intervals per side (left, right) ending after the settle time.
    pub max_extension_in_contact: f64,
    pub max_hand_force: f64,
    pub late_intervals: [usize; 2],
}

impl Misfit {
    /// The weighted residuals `(ours - published) / sigma` in target order.
    pub fn residual_vector(&self) -> Vec<f64> {
        self.residuals.iter().map(|r| r.residual).collect()
    }
}

/// Why the objective could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum ObjectiveError {
    #[error("calibration file, `targets[{index}]` ({quantity}): {problem}")]
    Target {
        index: usize,
        quantity: String,
        problem: String,
    },
    #[error("calibration file, `penalties.{field}`: {problem}")]
    Penalty { field: String, problem: String },
}

impl Objective {
    /// The objective of a calibration file with the published values of `published`.
    pub fn new(file: &CalibrationFile, published: &Published) -> Result<Self, ObjectiveError> {
        let mut targets = Vec::with_capacity(file.targets.len());
        for (index, t) in file.targets.iter().enumerate() {
            let err = |problem: String| ObjectiveError::Target {
                index,
                quantity: t.quantity.clone(),
                problem,
            };
            let mut value = published
                .number(&t.quantity)
                .map_err(|e| err(e.to_string()))?;
            if let Some(minus) = &t.minus {
                value -= published.number(minus).map_err(|e| err(e.to_string()))?;
            }
            let unit = published
                .entry(&t.quantity)
                .map_err(|e| err(e.to_string()))?
                .unit
                .clone()
                .unwrap_or_default();
            if !(t.sigma.value.is_finite() && t.sigma.value > 0.0) {
                return Err(err(format!(
                    "`sigma` is {}: must be finite and > 0",
                    t.sigma.value
                )));
            }
            if t.sigma.unit != unit {
                return Err(err(format!(
                    "`sigma` is in `{}`, the published value in `{unit}`",
                    t.sigma.unit
                )));
            }
            targets.push(Target {
                quantity: t.label.clone().unwrap_or_else(|| t.quantity.clone()),
                ours: t.ours,
                published: value,
                sigma: t.sigma.value,
                unit,
            });
        }
        let p = &file.penalties;
        let positive = |field: &str, v: f64| -> Result<f64, ObjectiveError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(ObjectiveError::Penalty {
                    field: field.into(),
                    problem: format!("is {v}: must be finite and > 0"),
                })
            }
        };
        let force_limit =
            published
                .number(&p.force_limit_quantity)
                .map_err(|e| ObjectiveError::Penalty {
                    field: "force_limit_quantity".into(),
                    problem: e.to_string(),
                })?;
        Ok(Objective {
            targets,
            penalties: Penalties {
                reach_scale: positive("reach_scale", p.reach_scale.value)?,
                force_limit,
                force_scale: positive("force_scale", p.force_scale.value)?,
                settle_time: positive("settle_time", p.settle_time.value)?,
                extra_interval_weight: positive(
                    "extra_interval_weight",
                    p.extra_interval_weight.value,
                )?,
            },
        })
    }

    /// The misfit of a run from its summary.
    pub fn misfit(&self, s: &Summary) -> Misfit {
        let residuals: Vec<Residual> = self
            .targets
            .iter()
            .map(|t| {
                let ours = ours(t.ours, s);
                Residual {
                    quantity: t.quantity.clone(),
                    ours,
                    published: t.published,
                    sigma: t.sigma,
                    residual: (ours - t.published) / t.sigma,
                }
            })
            .collect();
        let p = &self.penalties;
        // Without contact the whole run counts as "before contact ends".
        let e_max = s.arm.maximum_before_contact_end.unwrap_or(s.arm.maximum);
        let over = (e_max - s.arm.reach).max(0.0);
        let reach_penalty = (over / p.reach_scale).powi(2);
        let f_max = s.hand.peak_normal.max(-s.hand.peak_pull);
        let excess = (f_max - p.force_limit).max(0.0);
        let force_penalty = (excess / p.force_scale).powi(2);
        let late = match s.contact.first {
            Some(first) => {
                let from = first + p.settle_time;
                let count = |iv: &[report::Interval]| iv.iter().filter(|i| i.end > from).count();
                [count(&s.contact.left), count(&s.contact.right)]
            }
            None => [0, 0],
        };
        let extra = late.iter().map(|&n| n.saturating_sub(1)).sum::<usize>();
        let interval_penalty = p.extra_interval_weight * extra as f64;
        let total = residuals.iter().map(|r| r.residual.powi(2)).sum::<f64>()
            + reach_penalty
            + force_penalty
            + interval_penalty;
        Misfit {
            total,
            residuals,
            reach_penalty,
            force_penalty,
            interval_penalty,
            max_extension_in_contact: e_max,
            max_hand_force: f_max,
            late_intervals: late,
        }
    }
}

/// Our value of one target. A contact time that never comes counts as the end of the run; the
/// imparted rates without contact are the body rates at the end of the run.
pub fn ours(kind: OursKind, s: &Summary) -> f64 {
    let body_end = s
        .satellite
        .body_rates_end_of_contact
        .unwrap_or(s.satellite.body_rates_final);
    match kind {
        OursKind::LeftFirstContact => s.contact.left_first.unwrap_or(s.duration),
        OursKind::RightFirstContact => s.contact.right_first.unwrap_or(s.duration),
        OursKind::ContactEnd => s.contact.last.unwrap_or(s.duration),
        OursKind::FinalXVelocity => s.satellite.final_velocity[0],
        OursKind::SpinDown => s.satellite.rates_initial.roll - s.satellite.rates_final.roll,
        OursKind::ImpartedYaw => body_end.yaw,
        OursKind::ImpartedPitch => body_end.pitch,
    }
}
