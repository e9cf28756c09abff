//! How well the astronaut's joints deliver the commanded push (the dynamic coupling, where the bar
//! receives only what the palm welds transmit): received against commanded hand force over
//! force-carrying contact, the arm extension, and how far the lower body and torso move.

use serde::{Deserialize, Serialize};
use task_physics::Trajectory;

use crate::JointGroups;

/// Actuation measures of one run (docs/validation.md, "Muscle actuation").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuationSummary {
    /// Samples with force-carrying contact (either v-guide's normal force > 0).
    pub samples_in_contact: usize,
    /// Over those samples: sum of the received force along the commanded push's direction over
    /// the sum of the commanded F_Hn (eq. 4), 1.
    pub received_over_commanded: f64,
    /// Over those samples: RMS of |received - commanded| (push plus both eq. 5 forces), N.
    pub rms_error: f64,
    /// Over those samples: mean commanded F_Hn, N.
    pub mean_commanded: f64,
    /// Over those samples: mean received force along the push direction, N.
    pub mean_received: f64,
    /// Arm extension e at the first sample and its largest value over the run, m.
    pub e_initial: f64,
    pub e_max: f64,
    /// Largest |q - q(0)| of any lower-body or torso dof over the run, rad, and that dof's name.
    pub lower_body_max_deviation: f64,
    pub lower_body_max_dof: String,
}

impl ActuationSummary {
    /// The measures of `traj`; `None` without a sample in force-carrying contact.
    pub fn from_trajectory(traj: &Trajectory, groups: &JointGroups) -> Option<Self> {
        let first = traj.samples.first()?;
        let (mut n, mut sum_cmd, mut sum_rec, mut sum_sq) = (0usize, 0.0, 0.0, 0.0);
        for s in &traj.samples {
            if !(s.contact[0].f_n > 0.0 || s.contact[1].f_n > 0.0) {
                continue;
            }
            let h = &s.hand;
            // push = F_Hn u with u the push's unit direction (the ring's inward normal).
            let along = if h.f_n != 0.0 {
                h.received.dot(&(h.push / h.f_n))
            } else {
                0.0
            };
            n += 1;
            sum_cmd += h.f_n;
            sum_rec += along;
            sum_sq += (h.received - (h.push + h.left + h.right)).norm_squared();
        }
        if n == 0 {
            return None;
        }
        let lower: Vec<usize> = traj
            .dof_names
            .iter()
            .enumerate()
            .filter(|(_, d)| {
                let joint = d.split('.').next().unwrap_or("");
                groups.lower_body.iter().any(|j| j == joint)
            })
            .map(|(i, _)| i)
            .collect();
        let (mut dev, mut dev_dof) = (0.0f64, String::new());
        for s in &traj.samples {
            for &i in &lower {
                let d = (s.q[i] - first.q[i]).abs();
                if d > dev {
                    dev = d;
                    dev_dof = traj.dof_names[i].clone();
                }
            }
        }
        Some(Self {
            samples_in_contact: n,
            received_over_commanded: sum_rec / sum_cmd,
            rms_error: (sum_sq / n as f64).sqrt(),
            mean_commanded: sum_cmd / n as f64,
            mean_received: sum_rec / n as f64,
            e_initial: first.hand.e,
            e_max: traj
                .samples
                .iter()
                .map(|s| s.hand.e)
                .fold(f64::MIN, f64::max),
            lower_body_max_deviation: dev,
            lower_body_max_dof: dev_dof,
        })
    }
}
