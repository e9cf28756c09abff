//! The run summary: the outcome numbers of one STS-49 run, engine- and coupling-independent.
//!
//! Angles and angular rates are in degrees and deg/s here (this is an output edge); everything else SI.

use serde::{Deserialize, Serialize};

use crate::intervals::Interval;

/// Contact bookkeeping, per v-guide and overall (either side in contact).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactSummary {
    pub left: Vec<Interval>,
    pub right: Vec<Interval>,
    pub overall: Vec<Interval>,
    /// First touch of the left / right v-guide, s.
    pub left_first: Option<f64>,
    pub right_first: Option<f64>,
    /// First touch of either side and the end of the last contact, s.
    pub first: Option<f64>,
    pub last: Option<f64>,
    /// `last - first`, s (the paper's "contact lasts from 0.7 s until 6.3 s").
    pub span: f64,
    /// Total time with at least one side in contact, s.
    pub total: f64,
    /// Normal impulse delivered to the satellite by both sides, N s, and its mean over `span`, N.
    pub normal_impulse: f64,
    pub mean_normal_force: f64,
    /// Peak normal force per side, N.
    pub peak_normal_left: f64,
    pub peak_normal_right: f64,
}

/// Roll, yaw and pitch rates (about world X, Y, Z), deg/s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    pub roll: f64,
    pub yaw: f64,
    pub pitch: f64,
}

/// The satellite's outcome.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SatelliteSummary {
    /// World-frame CoM velocity at the end of the run, m/s.
    pub final_velocity: [f64; 3],
    /// Angular velocity in the world frame at the start and end, deg/s (roll = spin about X).
    pub rates_initial: Rates,
    pub rates_final: Rates,
    /// Mean X acceleration over the contact span (`delta v_x / span`), m/s^2.
    pub mean_x_acceleration: f64,
    /// Peak X acceleration (largest total X force / mass), m/s^2.
    pub peak_x_acceleration: f64,
    /// Angular velocity in the satellite's body frame at the end of the last contact (`None`
    /// without contact), deg/s.
    pub body_rates_end_of_contact: Option<BodyRates>,
    /// Angular velocity in the satellite's body frame at the end of the run, deg/s.
    pub body_rates_final: BodyRates,
}

/// The satellite's angular velocity in its body frame (x = spin axis), deg/s, with the transverse
/// part as magnitude and phase.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyRates {
    /// Time, s.
    pub time: f64,
    /// About body x (spin), y (yaw) and z (pitch), deg/s.
    pub roll: f64,
    pub yaw: f64,
    pub pitch: f64,
    /// `|(yaw, pitch)|`, deg/s.
    pub transverse: f64,
    /// `atan2(pitch, yaw)`, deg: where the transverse rate points in the body's y-z plane.
    pub transverse_phase: f64,
}

impl BodyRates {
    /// From a body-frame angular velocity (rad/s) at time `time` (s).
    pub fn from_omega_body(time: f64, w: &[f64; 3]) -> Self {
        BodyRates {
            time,
            roll: w[0].to_degrees(),
            yaw: w[1].to_degrees(),
            pitch: w[2].to_degrees(),
            transverse: w[1].hypot(w[2]).to_degrees(),
            transverse_phase: w[2].atan2(w[1]).to_degrees(),
        }
    }
}

/// The capture bar's outcome (Fig. 2). Angles are `R = Rx(roll) Ry(yaw) Rz(pitch)` of the bar frame
/// relative to its initial orientation, deg.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarSummary {
    /// CoM displacement at the end, m (world).
    pub final_displacement: [f64; 3],
    /// Largest forward X displacement and its time.
    pub max_x_displacement: f64,
    pub max_x_time: f64,
    /// Most negative yaw before the first contact, deg (the paper's "initial negative yaw").
    pub min_yaw_before_contact: f64,
    /// Yaw at the end, deg, and the yaw extremes over the run.
    pub final_yaw: f64,
    pub yaw_range: [f64; 2],
    pub roll_range: [f64; 2],
    pub pitch_range: [f64; 2],
    /// End of the initial forward X acceleration: the first time the CoM X velocity stops growing, s.
    pub forward_acceleration_end: Option<f64>,
}

/// Arm extension e (shoulder midpoint to wheel centre), m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmSummary {
    /// Reach R (eq. 4), m.
    pub reach: f64,
    pub initial: f64,
    pub maximum: f64,
    pub final_value: f64,
    /// Largest e up to the end of the last contact (`None` without contact), m.
    #[serde(default)]
    pub maximum_before_contact_end: Option<f64>,
    /// How e is obtained (e.g. "bar pose and the initial shoulder midpoint").
    pub method: String,
}

/// Left/right pair of joint angles, deg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pair {
    pub left: f64,
    pub right: f64,
}

/// Joint angles (Fig. 3): pitch (Z-axis) angles of the arm joints, deg.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointSummary {
    pub initial_shoulder_pitch: Pair,
    pub initial_elbow: Pair,
    pub initial_wrist_pitch: Pair,
    /// Mean over the settling window `[t_end - window, t_end]`.
    pub settled_window: f64,
    pub settled_shoulder_pitch: Pair,
    pub settled_elbow: Pair,
    pub settled_wrist_pitch: Pair,
    /// Largest deviation from the start of any joint dof other than shoulder/elbow/wrist pitch, deg.
    pub max_other_deviation: f64,
    pub max_other_deviation_dof: String,
    /// Largest deviation from the start of the lower body and torso (ankles, knees, hips,
    /// sacroiliac), deg, and its dof.
    pub max_lower_body_deviation: f64,
    pub max_lower_body_deviation_dof: String,
    /// Largest IK constraint residual over the run (palm/foot position), m.
    pub max_ik_residual: f64,
}

/// The peak torque of one dof: the signed value of largest magnitude and when it occurs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PeakTorque {
    pub dof: String,
    pub value: f64,
    pub time: f64,
}

/// Joint torques from the inverse-dynamics pass, N m.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TorqueSummary {
    /// Peak per dof, in model order.
    pub peaks: Vec<PeakTorque>,
    /// Largest-magnitude peak over the dofs of each named joint.
    pub left_ankle: PeakTorque,
    pub left_knee: PeakTorque,
    pub left_hip: PeakTorque,
    pub left_shoulder: PeakTorque,
    /// Largest-magnitude peak of the upper body (sacroiliac and arms) and of all dofs.
    pub upper_body: PeakTorque,
    pub overall: PeakTorque,
    /// How the leg loop was resolved.
    pub method: String,
    /// The static part (the palm loads alone: the same postures with rates and accelerations
    /// zero) and the inertial part (total - static), peaks over the whole run; `None` when the
    /// static pass was not run.
    pub static_part: Option<TorqueParts>,
    pub inertial: Option<TorqueParts>,
    /// The total, static and inertial peaks inside force-carrying contact (`None`: no contact).
    pub in_contact: Option<ContactTorques>,
}

impl TorqueSummary {
    /// The total torque's peaks as [`TorqueParts`].
    pub fn total(&self) -> TorqueParts {
        TorqueParts {
            left_ankle: self.left_ankle.clone(),
            left_knee: self.left_knee.clone(),
            left_hip: self.left_hip.clone(),
            left_shoulder: self.left_shoulder.clone(),
            upper_body: self.upper_body.clone(),
            overall: self.overall.clone(),
        }
    }
}

/// Peaks of one torque history (total, static or inertial part) for the joints the paper names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TorqueParts {
    pub left_ankle: PeakTorque,
    pub left_knee: PeakTorque,
    pub left_hip: PeakTorque,
    pub left_shoulder: PeakTorque,
    pub upper_body: PeakTorque,
    pub overall: PeakTorque,
}

/// Torque peaks inside force-carrying contact.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactTorques {
    pub total: TorqueParts,
    pub static_part: Option<TorqueParts>,
    pub inertial: Option<TorqueParts>,
}

/// Hand forces (eqs. 4-5), N.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandSummary {
    pub peak_normal: f64,
    /// Most negative F_Hn (a pull), N; 0 when the hands never pull.
    #[serde(default)]
    pub peak_pull: f64,
    pub mean_normal_over_contact: f64,
    pub initial_normal: f64,
}

/// Orbiter position from the scenario's `orbit` block.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrbitSummary {
    pub lat_deg: f64,
    pub lon_deg: f64,
    pub height: f64,
}

/// Everything a run reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub engine: String,
    pub coupling: String,
    pub scenario: String,
    pub duration: f64,
    pub contact: ContactSummary,
    pub satellite: SatelliteSummary,
    pub bar: BarSummary,
    pub arm: ArmSummary,
    pub hand: HandSummary,
    pub joints: Option<JointSummary>,
    pub torques: Option<TorqueSummary>,
    pub orbit: Option<OrbitSummary>,
    /// Where the attempt ended because a v-guide missed the ring lip (`None`: it did not).
    pub capture_lost: Option<CaptureLostSummary>,
}

/// The loss of the capture (see `task_physics::capture`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaptureLostSummary {
    /// s.
    pub time: f64,
    /// `left` or `right` v-guide, or `hands`.
    pub side: String,
    /// `left_mouth`, `passed_outside_mouth` or `no_posture`.
    pub cause: String,
}

impl CaptureLostSummary {
    /// From the watch's record.
    pub fn from_loss(loss: &task_physics::CaptureLoss) -> Self {
        CaptureLostSummary {
            time: loss.time,
            side: loss.side_name().into(),
            cause: loss.cause.name().into(),
        }
    }

    /// A phrase for the published table ("right v-guide: the v-guide passed ...").
    pub fn describe(&self) -> String {
        use task_physics::LossCause;
        let cause = [
            LossCause::LeftMouth,
            LossCause::PassedOutsideMouth,
            LossCause::NoPosture,
        ]
        .into_iter()
        .find(|c| c.name() == self.cause);
        match cause {
            Some(LossCause::NoPosture) => LossCause::NoPosture.describe().to_string(),
            Some(c) => format!("{} v-guide: {}", self.side, c.describe()),
            None => format!("{}: {}", self.side, self.cause),
        }
    }
}
