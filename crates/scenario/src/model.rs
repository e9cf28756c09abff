//! The validated scenario: SI units, nalgebra types, frames of docs/model.md.
//!
//! Produced only by [`crate::Scenario::from_json_str`]; every value here has passed the checks of
//! [`crate::validate`], so engines may rely on positive masses, physical inertias and ordered limits.

use nalgebra::{Matrix3, Unit, Vector3};
use serde::{Deserialize, Serialize};

/// Name of the foot restraint (inertial) in joint `child` fields: the ankles attach to it.
pub const GROUND: &str = "ground";

/// A complete, validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Short name (`"sts49"`).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// The Intelsat VI satellite.
    pub satellite: Satellite,
    /// The capture bar.
    pub bar: Bar,
    /// The 12-segment, 31-dof astronaut.
    pub astronaut: Astronaut,
    /// The v-guide / ring contact law constants (eqs. 1-3).
    pub contact: Contact,
    /// The hand force law constants (eqs. 4-5).
    pub hand: Hand,
    /// Initial conditions.
    pub initial: Initial,
    /// Simulation settings.
    pub sim: Sim,
    /// Where the orbiter is (for the run summary's geodetic report), if given.
    pub orbit: Option<Orbit>,
}

/// The satellite: one free rigid body.
///
/// Body frame: principal axes at the CoM, x = spin axis. At t = 0 the body frame is parallel to the
/// world frame (docs/model.md, "Frames").
#[derive(Debug, Clone, PartialEq)]
pub struct Satellite {
    /// kg.
    pub mass: f64,
    /// Inertia about the CoM in the body frame, kg m^2 (diagonal: Table 1 gives principal moments).
    pub inertia: Matrix3<f64>,
    /// The interface ring the v-guides touch.
    pub ring: Ring,
    /// Initial spin about body +x, rad/s (1 rpm = 0.10472 rad/s).
    pub spin_rate: f64,
}

/// The interface ring: a circle fixed in the satellite body.
#[derive(Debug, Clone, PartialEq)]
pub struct Ring {
    /// Circle centre in the satellite body frame, m.
    pub centre_body: Vector3<f64>,
    /// Circle radius r_s, m.
    pub radius: f64,
    /// Unit normal of the ring plane in the satellite body frame, pointing out of the ring face
    /// toward the astronaut (the contact law's n).
    pub normal_body: Unit<Vector3<f64>>,
}

/// The capture bar: one free rigid body.
///
/// Body frame: origin at the bar CoM, x forward (toward the ring), y up, z along the bar from the
/// left v-guide to the right one. At t = 0 parallel to the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// kg.
    pub mass: f64,
    /// Inertia about the CoM in the body frame, kg m^2.
    pub inertia: Matrix3<f64>,
    /// Left v-guide apex in the bar frame, m.
    pub guide_left_body: Vector3<f64>,
    /// Right v-guide apex in the bar frame, m.
    pub guide_right_body: Vector3<f64>,
    /// Manipulation wheel centre in the bar frame, m.
    pub wheel_centre_body: Vector3<f64>,
    /// Wheel radius r_w, m. The palms hold the rim at wheel centre -/+ r_w along bar z.
    pub wheel_radius: f64,
}

impl Bar {
    /// Palm point of the left (`Side::Left`, -z) or right hand on the wheel rim, bar frame, m.
    pub fn palm_body(&self, side: Side) -> Vector3<f64> {
        let sign = match side {
            Side::Left => -1.0,
            Side::Right | Side::Centre => 1.0,
        };
        self.wheel_centre_body + Vector3::new(0.0, 0.0, sign * self.wheel_radius)
    }
}

/// Which side of the body a joint or segment is on (`Centre` for the sacroiliac, pelvis, torso).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Left (-z).
    Left,
    /// Right (+z).
    Right,
    /// On the sagittal plane.
    Centre,
}

/// One rigid segment of the astronaut.
///
/// Frame: origin at the proximal joint centre (pelvis: midpoint of the hip centres; torso:
/// sacroiliac), axes parallel to the world in the zero posture: x anterior, y superior (the long
/// axis, pointing proximally for the limbs), z right.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// `l_lower_leg`, `torso`, ...
    pub name: String,
    /// kg.
    pub mass: f64,
    /// Centre of mass in the segment frame, m.
    pub com: Vector3<f64>,
    /// Inertia about the CoM in the segment frame, kg m^2 (the torso's has products of inertia).
    pub inertia: Matrix3<f64>,
}

/// Ball (3 dof: roll, yaw, pitch with `R = Rx(roll) Ry(yaw) Rz(pitch)`) or hinge (1 dof: `Rz`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Three rotational dof, angles (roll, yaw, pitch).
    Ball,
    /// One rotational dof about z (pitch).
    Hinge,
}

impl JointKind {
    /// Number of dof (3 or 1).
    pub fn n_dof(self) -> usize {
        match self {
            JointKind::Ball => 3,
            JointKind::Hinge => 1,
        }
    }

    /// Names of the dof in order.
    pub fn dof_names(self) -> &'static [&'static str] {
        match self {
            JointKind::Ball => &["roll", "yaw", "pitch"],
            JointKind::Hinge => &["pitch"],
        }
    }
}

/// One anatomical joint. `parent` is the proximal body, `child` the distal one; the angles give
/// `R_child_in_parent = Rx(roll) Ry(yaw) Rz(pitch)` (ball) or `Rz(pitch)` (hinge) whatever the
/// direction in which a solver grows its tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// `l_ankle`, ..., `r_wrist`.
    pub name: String,
    /// Ball or hinge.
    pub kind: JointKind,
    /// Which side.
    pub side: Side,
    /// Proximal segment name.
    pub parent: String,
    /// Distal segment name, or [`GROUND`] for the ankles (the foot restraint). The ground anchor
    /// of each ankle is where the initial posture puts it (both feet clamped there).
    pub child: String,
    /// Joint centre in the parent frame, m. The child frame's origin is the joint centre.
    pub origin_in_parent: Vector3<f64>,
    /// Eq. 6 stiffness k_j, N m/rad, the same for every dof of the joint (Table 1).
    pub stiffness: f64,
    /// Eq. 6 damping b_j, N m s/rad.
    pub damping: f64,
    /// Eq. 6 bias angles q_b, rad, one per dof.
    pub bias: Vec<f64>,
    /// Initial angles, rad, one per dof (Table 1: the same as the bias).
    pub initial: Vec<f64>,
    /// Eq. 7 stop limits (min, max), rad, one pair per dof, min <= max.
    pub limits: Vec<(f64, f64)>,
    /// Weight of this joint's springs in the kinematic coupling's posture rule (dimensionless, > 0):
    /// the inverse kinematics minimises `1/2 sum w_j k_j (q_j - q_b,j)^2` (plus the stops), so a
    /// heavier joint moves less. It picks a posture only; the joint torques use `stiffness`.
    pub posture_weight: f64,
}

/// The astronaut: 12 segments, 13 joints, 31 dof.
#[derive(Debug, Clone, PartialEq)]
pub struct Astronaut {
    /// Segments in the order of [`SEGMENT_NAMES`].
    pub segments: Vec<Segment>,
    /// Joints in the order of [`JOINT_NAMES`]; their dof, in this order, are the 31 coordinates.
    pub joints: Vec<Joint>,
    /// Eq. 7 stop stiffness k_l, N m/rad.
    pub k_stop: f64,
    /// Mid-palm point in the hand frame, m (the point that holds the wheel rim).
    pub palm_in_hand: Vector3<f64>,
    /// The right foot (`r_foot`), distal to the right ankle: frame at the ankle centre, axes of a
    /// segment frame. The paper has no feet; this is an estimate (its source is in the asset). The
    /// left foot is the foot restraint itself (the tree's ground), so it has no body. Not counted
    /// in [`Astronaut::mass`], which is Table 1's segments.
    pub right_foot: Segment,
}

/// The segment names, in the order of [`Astronaut::segments`].
pub const SEGMENT_NAMES: [&str; 12] = [
    "l_lower_leg",
    "l_upper_leg",
    "pelvis",
    "r_upper_leg",
    "r_lower_leg",
    "torso",
    "l_upper_arm",
    "l_forearm",
    "l_hand",
    "r_upper_arm",
    "r_forearm",
    "r_hand",
];

/// The joint names, in the order of [`Astronaut::joints`] and of the 31 coordinates.
pub const JOINT_NAMES: [&str; 13] = [
    "l_ankle",
    "l_knee",
    "l_hip",
    "r_ankle",
    "r_knee",
    "r_hip",
    "sacroiliac",
    "l_shoulder",
    "l_elbow",
    "l_wrist",
    "r_shoulder",
    "r_elbow",
    "r_wrist",
];

impl Astronaut {
    /// The joint named `name`, if any.
    pub fn joint(&self, name: &str) -> Option<&Joint> {
        self.joints.iter().find(|j| j.name == name)
    }

    /// Index of the joint named `name` in [`Astronaut::joints`].
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// The segment named `name`, if any.
    pub fn segment(&self, name: &str) -> Option<&Segment> {
        self.segments.iter().find(|s| s.name == name)
    }

    /// Index of the segment named `name` in [`Astronaut::segments`].
    pub fn segment_index(&self, name: &str) -> Option<usize> {
        self.segments.iter().position(|s| s.name == name)
    }

    /// Total number of dof (31 for the paper's model).
    pub fn n_dof(&self) -> usize {
        self.joints.iter().map(|j| j.kind.n_dof()).sum()
    }

    /// Index of the joint's first dof among the coordinates.
    pub fn dof_offset(&self, joint_idx: usize) -> usize {
        self.joints[..joint_idx]
            .iter()
            .map(|j| j.kind.n_dof())
            .sum()
    }

    /// Coordinate names `l_ankle.roll`, ..., `r_wrist.pitch` in coordinate order.
    pub fn dof_names(&self) -> Vec<String> {
        self.joints
            .iter()
            .flat_map(|j| {
                j.kind
                    .dof_names()
                    .iter()
                    .map(move |d| format!("{}.{d}", j.name))
            })
            .collect()
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.segments.iter().map(|s| s.mass).sum()
    }

    /// The initial angles of all joints stacked in coordinate order, rad.
    pub fn initial_coordinates(&self) -> Vec<f64> {
        self.joints
            .iter()
            .flat_map(|j| j.initial.iter().copied())
            .collect()
    }

    /// The bias angles of all joints stacked in coordinate order, rad.
    pub fn bias_coordinates(&self) -> Vec<f64> {
        self.joints
            .iter()
            .flat_map(|j| j.bias.iter().copied())
            .collect()
    }
}

/// Contact law constants (eqs. 1-3 and docs/model.md, "Contact law"), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// K_n, N/m.
    pub k_normal: f64,
    /// K_r, N/m.
    pub k_radial: f64,
    /// B_n, N s/m.
    pub b_normal: f64,
    /// B_r, N s/m.
    pub b_radial: f64,
    /// Coulomb friction coefficient.
    pub mu: f64,
    /// The v-guide's mouth at the ring lip: where the guide holds the lip.
    pub mouth: GuideMouth,
    /// Sliding speed below which friction is regularised (linear in speed), m/s.
    pub v_reg: f64,
    /// Where the law acts.
    pub normal_gate: NormalGate,
    /// The normal law's form.
    pub model: ContactModel,
}

/// The mouth of a v-guide where it meets the ring lip.
///
/// Each v-guide is a V whose flanks open from the apex toward the ring (bar body +x) and spread
/// radially (along bar z, the ring's radial direction at the guide). The ring lip, of radial
/// thickness `lip_thickness`, is held while its mid-plane lies within
/// [`GuideMouth::capture_range`] of the guide's axis; outside that the guide misses the lip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuideMouth {
    /// Half-width of the V's opening at the ring lip, m.
    pub half_width: f64,
    /// Half-angle of the V between a flank and the guide's axis, rad (0 < angle < pi/2).
    pub flank_angle: f64,
    /// Radial thickness of the ring lip, m (< 2 `half_width`).
    pub lip_thickness: f64,
}

impl GuideMouth {
    /// Largest radial deviation |d_r| of the lip's mid-plane from the guide's axis at which the
    /// lip is inside the mouth, m: `half_width - lip_thickness / 2`.
    pub fn capture_range(&self) -> f64 {
        self.half_width - 0.5 * self.lip_thickness
    }

    /// Depth of the V from its apex to the mouth along the guide's axis, m:
    /// `half_width / tan(flank_angle)`.
    pub fn depth(&self) -> f64 {
        self.half_width / self.flank_angle.tan()
    }

    /// The mouth test, the one both engines apply: the apex is past the ring face (`d_n > 0`, m)
    /// and the lip is inside the mouth (`|d_r| <= capture_range`, m).
    pub fn holds(&self, d_n: f64, d_r: f64) -> bool {
        d_n > 0.0 && d_r.abs() <= self.capture_range()
    }
}

/// Where the contact law of eqs. 2-3 acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalGate {
    /// Only while the ring lip is inside the v-guide's mouth and the apex is past the ring face
    /// ([`GuideMouth::holds`]): the physical setting and the default.
    Mouth,
    /// For comparison only: the normal law acts whenever the apex is past the ring plane
    /// (d_n > 0), whatever its radial deviation (the radial spring still only inside the mouth).
    /// Off-lip contacts then push the satellite through a guide that has missed the lip.
    Ungated,
}

/// The form of the normal law (eq. 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// `F_n = max(0, K_n d_n + B_n d_n')`, the paper's law (default). The damper acts on the
    /// approach speed at touch-down, so F_n steps from 0 to `B_n d_n'`.
    Linear,
    /// Hunt & Crossley (1975), damping proportional to penetration:
    /// `F_n = max(0, K_n d_n (1 + 3/2 alpha d_n'))` (damping `3/2 alpha K_n d_n` as in Marhefka &
    /// Orin 1999), continuous at touch-down; `alpha`, s/m, sets the restitution `~ 1 - alpha v`.
    HuntCrossley {
        /// s/m.
        alpha: f64,
    },
}

/// Hand force law constants (eqs. 4-5), SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hand {
    /// Maximum reach R (shoulder to mid-palm), m.
    pub reach: f64,
    /// C_p, N/m.
    pub c_p: f64,
    /// C_d, N s/m.
    pub c_d: f64,
    /// Sign s of the C_d term: +1 as printed (anti-damping), -1 damping.
    pub c_d_sign: f64,
    /// Ramp-up time T of the eq. 4 push, s: the push is `min(t / T, 1) F_Hn` (0: as printed).
    pub push_ramp_time: f64,
}

/// Initial conditions beyond the posture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Initial {
    /// Distance from the v-guide apexes to the ring plane at t = 0, m (>= 0).
    pub gap: f64,
    /// Satellite CoM velocity, world, m/s.
    pub satellite_velocity: Vector3<f64>,
    /// Satellite angular velocity about body y and z at t = 0, rad/s.
    pub satellite_transverse_rates: [f64; 2],
    /// Bar CoM velocity, world, m/s.
    pub bar_velocity: Vector3<f64>,
}

impl Scenario {
    /// Initial satellite angular velocity in its body frame, rad/s: (spin, transverse y, z).
    pub fn satellite_initial_omega_body(&self) -> Vector3<f64> {
        Vector3::new(
            self.satellite.spin_rate,
            self.initial.satellite_transverse_rates[0],
            self.initial.satellite_transverse_rates[1],
        )
    }

    /// The contact time scale, s, that bounds the time steps (see [`contact_time_scale`]).
    pub fn contact_time_scale(&self) -> f64 {
        contact_time_scale(self.bar.mass, self.satellite.mass, &self.contact)
    }
}

/// Contact time scale `tau = 1 / max(omega, lambda)`, s.
///
/// `m = m_bar m_sat / (m_bar + m_sat)` is the reduced mass of the bar-satellite pair; with both
/// v-guides in contact the springs and dampers act in parallel, so `omega = sqrt(2 max(K_n, K_r) / m)`
/// (natural frequency) and `lambda = 2 max(B_n, B_r) / m` (damping rate). The validation rule is
/// `rk4_dt <= tau / 20` (RK4 at `omega dt <= 0.05` has a relative amplitude error per period
/// below 1e-7) and `max_step <= tau / 2` (an adaptive step can not jump over a contact oscillation).
pub fn contact_time_scale(m_bar: f64, m_sat: f64, contact: &Contact) -> f64 {
    let m = m_bar * m_sat / (m_bar + m_sat);
    let omega = (2.0 * contact.k_normal.max(contact.k_radial) / m).sqrt();
    let lambda = 2.0 * contact.b_normal.max(contact.b_radial) / m;
    1.0 / omega.max(lambda)
}

/// Which time integrator the engines use (`"adaptive"`, `"rk4"`, `"dopri5"`, `"ros2"` or
/// `"ros34pw2"` in scenario files and on the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorKind {
    /// The coupling's embedded method with error control: Dormand-Prince 5(4) for the kinematic
    /// coupling (`rtol`, `atol`, `max_step`), the Rosenbrock-W method ROS34PW2 for the dynamic
    /// coupling, whose joint dampers are stiff (`implicit_rtol`, `implicit_atol`, `max_step`).
    Adaptive,
    /// Classical RK4 at the fixed step `rk4_dt`.
    Rk4,
    /// Dormand-Prince 5(4) with error control (`rtol`, `atol`, `max_step`) on either coupling.
    Dopri5,
    /// The linearly implicit Rosenbrock-W method ROS2 (order 2) at the fixed step `max_step`
    /// (dynamic coupling; the kinematic coupling runs Dormand-Prince 5(4) instead).
    Ros2,
    /// The adaptive Rosenbrock-W method ROS34PW2 (order 3(2); `implicit_rtol`, `implicit_atol`,
    /// `max_step`; dynamic coupling; the kinematic coupling runs Dormand-Prince 5(4) instead).
    Ros34pw2,
}

/// Which engine runs the scenario (`"reference"` or `"rapier"` in scenario and study files and on
/// the command line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EngineKind {
    /// Our reduced-coordinate reference solver.
    Reference,
    /// rapier3d-f64.
    Rapier,
}

/// How the astronaut is coupled to the bar (docs/model.md, "Two couplings"); `"kinematic"` or
/// `"dynamic"` in scenario and study files and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// The paper's method: bar and satellite under contact and hand forces, posture by IK.
    Kinematic,
    /// Two-way: the astronaut as a dynamic body with loop closures.
    Dynamic,
}

/// A name that is not one of a choice's spellings (`"rk5"` for an integrator).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{given}`: expected {expected}")]
pub struct UnknownChoice {
    /// What was being chosen: `engine`, `coupling` or `integrator`.
    pub what: &'static str,
    /// The text given.
    pub given: String,
    /// The accepted spellings, quoted.
    pub expected: &'static str,
}

/// `name`, `ALL`, `Display` and `FromStr` for a choice enum, from one table of spellings.
macro_rules! choice {
    ($ty:ident, $what:literal, $expected:literal, [$($variant:ident => $name:literal),+]) => {
        impl $ty {
            /// Every variant, in declaration order.
            pub const ALL: &'static [$ty] = &[$($ty::$variant),+];

            /// The spelling in scenario and study files and on the command line.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name),+
                }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = UnknownChoice;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($name => Ok($ty::$variant),)+
                    _ => Err(UnknownChoice {
                        what: $what,
                        given: s.to_string(),
                        expected: $expected,
                    }),
                }
            }
        }
    };
}

choice!(IntegratorKind, "integrator", "`adaptive`, `rk4`, `dopri5`, `ros2` or `ros34pw2`", [Adaptive => "adaptive", Rk4 => "rk4", Dopri5 => "dopri5", Ros2 => "ros2", Ros34pw2 => "ros34pw2"]);
choice!(EngineKind, "engine", "`reference` or `rapier`", [Reference => "reference", Rapier => "rapier"]);
choice!(Coupling, "coupling", "`kinematic` or `dynamic`", [Kinematic => "kinematic", Dynamic => "dynamic"]);

/// Simulation settings, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sim {
    /// Simulated time, s.
    pub duration: f64,
    /// Trajectory sample interval, s.
    pub output_interval: f64,
    /// Integrator used by default.
    pub integrator: IntegratorKind,
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrator (SI state components).
    pub atol: f64,
    /// Relative tolerance of the adaptive Rosenbrock-W method ROS34PW2 (the dynamic coupling's
    /// `adaptive` and `ros34pw2`); `sim.implicit_rtol`, optional.
    pub implicit_rtol: f64,
    /// Absolute tolerance of ROS34PW2 (SI state components); `sim.implicit_atol`, optional.
    pub implicit_atol: f64,
    /// Largest step of the adaptive integrator, s.
    pub max_step: f64,
    /// Step of the fixed-step RK4 integrator, s.
    pub rk4_dt: f64,
    /// Default engine.
    pub engine: EngineKind,
    /// Default coupling.
    pub coupling: Coupling,
    /// What a run does once the capture is lost.
    pub on_capture_loss: OnCaptureLoss,
}

/// What a run does once the capture is lost (`task_physics::CaptureWatch`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OnCaptureLoss {
    /// The run stops at that instant (the default): the attempt is over.
    Stop,
    /// Kinematic coupling: the run carries on with the bar free of the ring (the contact law off
    /// from then on) until its end or until no posture holds the palms on the wheel. The dynamic
    /// coupling stops.
    Continue,
}

/// Where the orbiter is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orbit {
    /// Orbiter position, Earth-centred Earth-fixed (WGS84), m.
    pub ecef: Vector3<f64>,
}
