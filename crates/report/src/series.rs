//! The sampled run that a summary is computed from: plain columns, one entry per output instant.
//!
//! Any engine's trajectory converts into this (the reference engine and rapier alike), so the summary
//! and the published comparison are computed by exactly the same code for both.

use serde::{Deserialize, Serialize};

use crate::intervals::{positive_intervals, trapezoid, union, Interval};
use crate::joints::JointGroups;
use crate::summary::*;

/// One run, sampled. Vectors are world-frame, SI; angles in rad.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunSeries {
    pub engine: String,
    pub coupling: String,
    pub scenario: String,
    /// Sample times, s, strictly increasing.
    pub t: Vec<f64>,
    /// Bar CoM position, velocity; bar roll/yaw/pitch relative to its initial orientation.
    pub bar_position: Vec<[f64; 3]>,
    pub bar_velocity: Vec<[f64; 3]>,
    pub bar_ryp: Vec<[f64; 3]>,
    /// Satellite CoM velocity, angular velocity, and the total force on it (N).
    pub satellite_velocity: Vec<[f64; 3]>,
    pub satellite_omega: Vec<[f64; 3]>,
    /// Satellite angular velocity in its body frame (x = spin axis), rad/s (empty: not recorded).
    pub satellite_omega_body: Vec<[f64; 3]>,
    pub satellite_force: Vec<[f64; 3]>,
    pub satellite_mass: f64,
    /// Per side, a continuous signal that is positive exactly while that v-guide is in contact (m);
    /// contact boundaries are its interpolated zero crossings.
    pub contact_indicator_left: Vec<f64>,
    pub contact_indicator_right: Vec<f64>,
    /// Normal contact force per side, N (>= 0).
    pub normal_left: Vec<f64>,
    pub normal_right: Vec<f64>,
    /// Commanded total hand normal force F_Hn (eq. 4), N.
    pub hand_normal: Vec<f64>,
    /// Arm extension e, m, its reach R and how e was obtained.
    pub arm_extension: Vec<f64>,
    pub reach: f64,
    pub arm_extension_method: String,
    /// Joint angles (rad) in `joint_dof_names` order, one row per sample (empty without a posture).
    pub joint_dof_names: Vec<String>,
    pub joint_angles: Vec<Vec<f64>>,
    /// IK constraint residual per sample (m / rad).
    pub ik_residual: Vec<f64>,
    /// Joint torques (N m) per sample in `torque_dof_names` order, and how the leg loop was resolved.
    pub torque_dof_names: Vec<String>,
    pub torques: Vec<Vec<f64>>,
    /// The static part of `torques` (same postures, rates and accelerations zero), same shape;
    /// empty when not computed.
    pub torques_static: Vec<Vec<f64>>,
    pub torque_method: String,
    /// The joints the summary reports by role, from the scenario's joint list.
    #[serde(default)]
    pub joints: JointGroups,
    pub orbit: Option<OrbitSummary>,
    /// Where the capture was lost, if it was (the run ends there).
    pub capture_lost: Option<CaptureLostSummary>,
}

/// What a trajectory does not carry: names, and the two constants the summary needs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeriesMeta {
    pub engine: String,
    pub coupling: String,
    pub scenario: String,
    /// Satellite mass, kg (for its acceleration).
    pub satellite_mass: f64,
    /// Reach R of eq. 4, m.
    pub reach: f64,
    /// How e was obtained.
    pub arm_extension_method: String,
    /// The joints the summary reports by role ([`JointGroups::from_astronaut`]).
    pub joints: JointGroups,
    /// The scenario's capture-loss rule (`task_physics::CaptureWatch::new(&scenario.contact)`),
    /// run over the samples; `None` records no loss.
    pub capture_watch: Option<task_physics::CaptureWatch>,
}

impl RunSeries {
    /// The series of a recorded trajectory (either engine). Contacts are force-carrying contacts:
    /// boundaries are the zero crossings of [`task_physics::ContactSample::carrying_indicator`]
    /// (interpolated where the apex crosses the ring face); bar angles are relative to the first
    /// sample's orientation; joint columns are taken when finite; the capture loss is the meta's
    /// watch run over the samples.
    pub fn from_trajectory(traj: &task_physics::Trajectory, meta: &SeriesMeta) -> Self {
        let arr = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let mut r = RunSeries {
            engine: meta.engine.clone(),
            coupling: meta.coupling.clone(),
            scenario: meta.scenario.clone(),
            satellite_mass: meta.satellite_mass,
            reach: meta.reach,
            arm_extension_method: meta.arm_extension_method.clone(),
            joint_dof_names: traj.dof_names.clone(),
            joints: meta.joints.clone(),
            ..RunSeries::default()
        };
        let Some(first) = traj.samples.first() else {
            return r;
        };
        let q0_inv = first.bar.orientation.inverse();
        let has_joints = traj
            .samples
            .iter()
            .all(|s| !s.q.is_empty() && s.q.iter().all(|v| v.is_finite()));
        for s in &traj.samples {
            r.t.push(s.t);
            r.bar_position.push(arr(&s.bar.position));
            r.bar_velocity.push(arr(&s.bar.velocity));
            r.bar_ryp.push(ryp(&(q0_inv * s.bar.orientation)));
            r.satellite_velocity.push(arr(&s.satellite.velocity));
            r.satellite_omega.push(arr(&s.satellite.omega));
            r.satellite_omega_body
                .push(arr(&(s.satellite.orientation.inverse() * s.satellite.omega)));
            let f_sat = -(s.contact[0].force + s.contact[1].force);
            r.satellite_force.push(arr(&f_sat));
            r.contact_indicator_left
                .push(s.contact[0].carrying_indicator());
            r.contact_indicator_right
                .push(s.contact[1].carrying_indicator());
            r.normal_left.push(s.contact[0].f_n);
            r.normal_right.push(s.contact[1].f_n);
            r.hand_normal.push(s.hand.f_n);
            r.arm_extension.push(s.hand.e);
            if has_joints {
                r.joint_angles.push(s.q.clone());
            }
        }
        if let Some(watch) = &meta.capture_watch {
            r.capture_lost = task_physics::first_capture_loss(watch.clone(), &traj.samples)
                .map(|(_, loss)| CaptureLostSummary::from_loss(&loss));
        }
        r
    }
}

/// Roll, yaw, pitch (rad) of `R = Rx(roll) Ry(yaw) Rz(pitch)`, the principal triple (the bar's
/// attitude relative to its start).
fn ryp(q: &nalgebra::UnitQuaternion<f64>) -> [f64; 3] {
    scenario::ryp_principal(q.to_rotation_matrix().matrix())
}

fn range(v: impl Iterator<Item = f64>) -> [f64; 2] {
    v.fold([f64::INFINITY, f64::NEG_INFINITY], |[lo, hi], x| {
        [lo.min(x), hi.max(x)]
    })
}

/// Signed value of largest magnitude of `v` over the samples where `keep` holds.
fn peak(
    name: &str,
    t: &[f64],
    v: impl Iterator<Item = f64>,
    keep: &dyn Fn(usize) -> bool,
) -> PeakTorque {
    let mut best = PeakTorque {
        dof: name.to_string(),
        value: 0.0,
        time: t.first().copied().unwrap_or(0.0),
    };
    for (i, x) in v.enumerate() {
        if keep(i) && x.abs() > best.value.abs() {
            best.value = x;
            best.time = t[i];
        }
    }
    best
}

/// Per-dof peaks of a torque history (rows = samples) over the samples where `keep` holds.
fn peaks_of(
    names: &[String],
    t: &[f64],
    rows: &[Vec<f64>],
    keep: &dyn Fn(usize) -> bool,
) -> Vec<PeakTorque> {
    names
        .iter()
        .enumerate()
        .map(|(k, name)| peak(name, t, rows.iter().map(|r| r[k]), keep))
        .collect()
}

/// The peaks of the joints the paper names, by role.
fn parts_of(peaks: &[PeakTorque], g: &JointGroups) -> TorqueParts {
    let of = |joint: &str| {
        largest(
            peaks
                .iter()
                .filter(|p| JointGroups::is_dof_of(&p.dof, joint)),
        )
    };
    TorqueParts {
        left_ankle: of(&g.left_ankle),
        left_knee: of(&g.left_knee),
        left_hip: of(&g.left_hip),
        left_shoulder: of(&g.left_shoulder),
        upper_body: largest(peaks.iter().filter(|p| {
            g.upper_body
                .iter()
                .any(|u| JointGroups::is_dof_of(&p.dof, u))
        })),
        overall: largest(peaks.iter()),
    }
}

fn largest<'a>(peaks: impl Iterator<Item = &'a PeakTorque>) -> PeakTorque {
    peaks
        .fold(None::<&PeakTorque>, |acc, p| match acc {
            Some(a) if a.value.abs() >= p.value.abs() => Some(a),
            _ => Some(p),
        })
        .cloned()
        .unwrap_or(PeakTorque {
            dof: "none".into(),
            value: 0.0,
            time: 0.0,
        })
}

/// Length of the settling window for the "settled" joint angles, s (the last second of Fig. 3).
pub const SETTLED_WINDOW: f64 = 1.0;

/// Why a summary could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum SeriesError {
    #[error("run series: column `{column}` has {got} samples, `t` has {expected}")]
    Length {
        column: &'static str,
        got: usize,
        expected: usize,
    },
    #[error("run series: fewer than two samples")]
    TooShort,
}

impl RunSeries {
    fn check(&self) -> Result<(), SeriesError> {
        let n = self.t.len();
        if n < 2 {
            return Err(SeriesError::TooShort);
        }
        let cols: [(&'static str, usize); 11] = [
            ("bar_position", self.bar_position.len()),
            ("bar_velocity", self.bar_velocity.len()),
            ("bar_ryp", self.bar_ryp.len()),
            ("satellite_velocity", self.satellite_velocity.len()),
            ("satellite_omega", self.satellite_omega.len()),
            ("satellite_force", self.satellite_force.len()),
            ("contact_indicator_left", self.contact_indicator_left.len()),
            (
                "contact_indicator_right",
                self.contact_indicator_right.len(),
            ),
            ("normal_left", self.normal_left.len()),
            ("normal_right", self.normal_right.len()),
            ("hand_normal", self.hand_normal.len()),
        ];
        for (column, got) in cols {
            if got != n {
                return Err(SeriesError::Length {
                    column,
                    got,
                    expected: n,
                });
            }
        }
        if self.arm_extension.len() != n {
            return Err(SeriesError::Length {
                column: "arm_extension",
                got: self.arm_extension.len(),
                expected: n,
            });
        }
        if !self.joint_angles.is_empty() && self.joint_angles.len() != n {
            return Err(SeriesError::Length {
                column: "joint_angles",
                got: self.joint_angles.len(),
                expected: n,
            });
        }
        if !self.torques.is_empty() && self.torques.len() != n {
            return Err(SeriesError::Length {
                column: "torques",
                got: self.torques.len(),
                expected: n,
            });
        }
        Ok(())
    }

    /// The outcome numbers of this run.
    pub fn summarize(&self) -> Result<Summary, SeriesError> {
        self.check()?;
        let t = &self.t;
        let n = t.len();
        let t_end = t[n - 1];
        let deg = f64::to_degrees;

        let left = positive_intervals(t, &self.contact_indicator_left);
        let right = positive_intervals(t, &self.contact_indicator_right);
        let overall = union(&[&left, &right]);
        let first = overall.first().map(|i| i.start);
        let last = overall.last().map(|i| i.end);
        let span = match (first, last) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        let total_normal: Vec<f64> = self
            .normal_left
            .iter()
            .zip(&self.normal_right)
            .map(|(a, b)| a + b)
            .collect();
        let normal_impulse = trapezoid(t, &total_normal);
        let contact = ContactSummary {
            left_first: left.first().map(|i| i.start),
            right_first: right.first().map(|i| i.start),
            first,
            last,
            span,
            total: overall.iter().map(Interval::duration).sum(),
            normal_impulse,
            mean_normal_force: if span > 0.0 {
                normal_impulse / span
            } else {
                0.0
            },
            peak_normal_left: self.normal_left.iter().copied().fold(0.0, f64::max),
            peak_normal_right: self.normal_right.iter().copied().fold(0.0, f64::max),
            left,
            right,
            overall,
        };

        let rates = |w: &[f64; 3]| Rates {
            roll: deg(w[0]),
            yaw: deg(w[1]),
            pitch: deg(w[2]),
        };
        let vx0 = self.satellite_velocity[0][0];
        let vx1 = self.satellite_velocity[n - 1][0];
        // Body-frame rates: recorded, or the world rates when the series carries no attitude.
        let omega_body = if self.satellite_omega_body.len() == n {
            &self.satellite_omega_body
        } else {
            &self.satellite_omega
        };
        let body_rates_at = |time: f64| -> BodyRates {
            let i = t.partition_point(|&ti| ti < time).clamp(1, n - 1);
            let w = if t[i] > t[i - 1] {
                ((time - t[i - 1]) / (t[i] - t[i - 1])).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let (a, b) = (omega_body[i - 1], omega_body[i]);
            BodyRates::from_omega_body(time, &[0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * w))
        };
        let satellite = SatelliteSummary {
            body_rates_end_of_contact: last.map(body_rates_at),
            body_rates_final: BodyRates::from_omega_body(t_end, &omega_body[n - 1]),
            final_velocity: self.satellite_velocity[n - 1],
            rates_initial: rates(&self.satellite_omega[0]),
            rates_final: rates(&self.satellite_omega[n - 1]),
            mean_x_acceleration: if span > 0.0 { (vx1 - vx0) / span } else { 0.0 },
            peak_x_acceleration: self
                .satellite_force
                .iter()
                .map(|f| f[0] / self.satellite_mass)
                .fold(0.0, |a: f64, b| if b.abs() > a.abs() { b } else { a }),
        };

        let p0 = self.bar_position[0];
        let dx: Vec<f64> = self.bar_position.iter().map(|p| p[0] - p0[0]).collect();
        let (imax, xmax) =
            dx.iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &v)| {
                    if v > bv {
                        (i, v)
                    } else {
                        (bi, bv)
                    }
                });
        let t_first = first.unwrap_or(t_end);
        let min_yaw = self
            .bar_ryp
            .iter()
            .zip(t)
            .filter(|(_, &ti)| ti <= t_first)
            .map(|(r, _)| r[1])
            .fold(f64::INFINITY, f64::min);
        // The first sample after which the bar's X velocity stops growing.
        let forward_acceleration_end = (1..n)
            .find(|&i| {
                self.bar_velocity[i][0] < self.bar_velocity[i - 1][0]
                    && self.bar_velocity[i - 1][0] > 0.0
            })
            .map(|i| t[i - 1]);
        let pn = self.bar_position[n - 1];
        let bar = BarSummary {
            final_displacement: [pn[0] - p0[0], pn[1] - p0[1], pn[2] - p0[2]],
            max_x_displacement: xmax,
            max_x_time: t[imax],
            min_yaw_before_contact: deg(min_yaw),
            final_yaw: deg(self.bar_ryp[n - 1][1]),
            yaw_range: range(self.bar_ryp.iter().map(|r| deg(r[1]))),
            roll_range: range(self.bar_ryp.iter().map(|r| deg(r[0]))),
            pitch_range: range(self.bar_ryp.iter().map(|r| deg(r[2]))),
            forward_acceleration_end,
        };

        let arm = ArmSummary {
            reach: self.reach,
            initial: self.arm_extension[0],
            maximum: self
                .arm_extension
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
            final_value: self.arm_extension[n - 1],
            method: self.arm_extension_method.clone(),
        };

        let mean_over = |y: &[f64], iv: Option<(f64, f64)>| -> f64 {
            match iv {
                Some((a, b)) if b > a => {
                    let (mut s, mut w) = (0.0, 0.0);
                    for i in 1..n {
                        let (t0, t1) = (t[i - 1].max(a), t[i].min(b));
                        if t1 > t0 {
                            s += 0.5 * (y[i - 1] + y[i]) * (t1 - t0);
                            w += t1 - t0;
                        }
                    }
                    if w > 0.0 {
                        s / w
                    } else {
                        0.0
                    }
                }
                _ => 0.0,
            }
        };
        let hand = HandSummary {
            peak_normal: self
                .hand_normal
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max),
            mean_normal_over_contact: mean_over(&self.hand_normal, first.zip(last)),
            initial_normal: self.hand_normal[0],
        };

        let joints = if self.joint_angles.is_empty() {
            None
        } else {
            let idx = |name: &str| self.joint_dof_names.iter().position(|d| d == name);
            let window = SETTLED_WINDOW.min(t_end - t[0]);
            let settled_from = t_end - window;
            let pair_at = |name: &str, row: usize| -> f64 {
                idx(name)
                    .map(|k| deg(self.joint_angles[row][k]))
                    .unwrap_or(f64::NAN)
            };
            let settled = |name: &str| -> f64 {
                match idx(name) {
                    Some(k) => {
                        let col: Vec<f64> = self.joint_angles.iter().map(|r| r[k]).collect();
                        deg(mean_over(&col, Some((settled_from, t_end))))
                    }
                    None => f64::NAN,
                }
            };
            let pair = |f: &dyn Fn(&str) -> f64, dofs: &[String; 2]| Pair {
                left: f(&dofs[0]),
                right: f(&dofs[1]),
            };
            let init = |name: &str| pair_at(name, 0);
            let g = &self.joints;
            let mut max_dev = 0.0;
            let mut max_dof = String::from("none");
            let mut max_lower = 0.0;
            let mut max_lower_dof = String::from("none");
            for (k, name) in self.joint_dof_names.iter().enumerate() {
                let lower = g.lower_body.iter().any(|j| JointGroups::is_dof_of(name, j));
                let other = !g.fig3_dofs().any(|f| f == name);
                for row in &self.joint_angles {
                    let d = deg((row[k] - self.joint_angles[0][k]).abs());
                    if other && d > max_dev {
                        max_dev = d;
                        max_dof = name.clone();
                    }
                    if lower && d > max_lower {
                        max_lower = d;
                        max_lower_dof = name.clone();
                    }
                }
            }
            Some(JointSummary {
                initial_shoulder_pitch: pair(&init, &g.shoulder_pitch),
                initial_elbow: pair(&init, &g.elbow_pitch),
                initial_wrist_pitch: pair(&init, &g.wrist_pitch),
                settled_window: window,
                settled_shoulder_pitch: pair(&settled, &g.shoulder_pitch),
                settled_elbow: pair(&settled, &g.elbow_pitch),
                settled_wrist_pitch: pair(&settled, &g.wrist_pitch),
                max_other_deviation: max_dev,
                max_other_deviation_dof: max_dof,
                max_lower_body_deviation: max_lower,
                max_lower_body_deviation_dof: max_lower_dof,
                max_ik_residual: self.ik_residual.iter().copied().fold(0.0, f64::max),
            })
        };

        let torques = if self.torques.is_empty() {
            None
        } else {
            let names = &self.torque_dof_names;
            let g = &self.joints;
            let all = |_: usize| true;
            let spans = &contact.overall;
            let in_contact = |i: usize| spans.iter().any(|iv| t[i] >= iv.start && t[i] <= iv.end);
            let has_static = self.torques_static.len() == self.torques.len();
            let inertial: Vec<Vec<f64>> = if has_static {
                self.torques
                    .iter()
                    .zip(&self.torques_static)
                    .map(|(a, b)| a.iter().zip(b).map(|(x, y)| x - y).collect())
                    .collect()
            } else {
                Vec::new()
            };
            let peaks = peaks_of(names, t, &self.torques, &all);
            let total = parts_of(&peaks, g);
            let part = |rows: &[Vec<f64>], keep: &dyn Fn(usize) -> bool| {
                has_static.then(|| parts_of(&peaks_of(names, t, rows, keep), g))
            };
            let contact_parts = (!spans.is_empty()).then(|| ContactTorques {
                total: parts_of(&peaks_of(names, t, &self.torques, &in_contact), g),
                static_part: part(&self.torques_static, &in_contact),
                inertial: part(&inertial, &in_contact),
            });
            Some(TorqueSummary {
                left_ankle: total.left_ankle,
                left_knee: total.left_knee,
                left_hip: total.left_hip,
                left_shoulder: total.left_shoulder,
                upper_body: total.upper_body,
                overall: total.overall,
                peaks,
                method: self.torque_method.clone(),
                static_part: part(&self.torques_static, &all),
                inertial: part(&inertial, &all),
                in_contact: contact_parts,
            })
        };

        Ok(Summary {
            engine: self.engine.clone(),
            coupling: self.coupling.clone(),
            scenario: self.scenario.clone(),
            duration: t_end - t[0],
            contact,
            satellite,
            bar,
            arm,
            hand,
            joints,
            torques,
            orbit: self.orbit.clone(),
            capture_lost: self.capture_lost.clone(),
        })
    }
}
