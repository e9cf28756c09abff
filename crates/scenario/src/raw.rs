//! Stage 1 of loading: the scenario file as written (serde types, units as printed, no checks).
//!
//! Every struct denies unknown fields, so a misspelt key is an error naming its path. Nothing here
//! is SI yet; [`crate::validate`] turns these into the validated [`crate::Scenario`].

use serde::Deserialize;
use std::collections::BTreeMap;

/// A number (or array of numbers) with its unit and the sentence or choice it comes from.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quantity<T> {
    /// The value in `unit`.
    pub value: T,
    /// The unit as written (`"N/m"`, `"deg"`, `"N m/deg"`, `"1"` for dimensionless).
    pub unit: String,
    /// Where the value comes from ("Table 1", "eq. 4", "docs/model.md choice: ...").
    pub source: String,
}

/// A named option (integrator, engine, coupling) with the reason it was chosen.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Choice {
    /// The option's name.
    pub value: String,
    /// Where the choice comes from.
    pub source: String,
}

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    pub format: Choice,
    pub name: String,
    pub description: String,
    pub satellite: RawSatellite,
    pub bar: RawBar,
    pub contact: RawContact,
    pub hand: RawHand,
    pub astronaut: RawAstronaut,
    pub initial: RawInitial,
    pub sim: RawSim,
    #[serde(default)]
    pub orbit: Option<RawOrbit>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSatellite {
    pub mass: Quantity<f64>,
    pub principal_inertia: Quantity<[f64; 3]>,
    pub ring: RawRing,
    pub spin_rate: Quantity<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRing {
    pub diameter: Quantity<f64>,
    pub centre_body: Quantity<[f64; 3]>,
    pub normal_body: Quantity<[f64; 3]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBar {
    pub mass: Quantity<f64>,
    pub principal_inertia: Quantity<[f64; 3]>,
    pub guide_spacing: Quantity<f64>,
    pub wheel_diameter: Quantity<f64>,
    pub com_right_of_wheel: Quantity<f64>,
    pub com_behind_front: Quantity<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawContact {
    pub k_normal: Quantity<f64>,
    pub k_radial: Quantity<f64>,
    pub b_normal: Quantity<f64>,
    pub b_radial: Quantity<f64>,
    pub mu: Quantity<f64>,
    pub mouth: RawMouth,
    pub v_reg: Quantity<f64>,
    /// Optional (absent: `"mouth"`).
    #[serde(default)]
    pub normal_gate: Option<Choice>,
    /// Optional (absent: `"linear"`, eq. 2 as printed).
    #[serde(default)]
    pub model: Option<Choice>,
    /// Hunt-Crossley alpha, s/m; required only with `model = "hunt_crossley"`.
    #[serde(default)]
    pub hunt_crossley_alpha: Option<Quantity<f64>>,
}

/// The v-guide's mouth at the ring lip.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMouth {
    pub half_width: Quantity<f64>,
    pub flank_angle: Quantity<f64>,
    pub lip_thickness: Quantity<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawHand {
    pub reach: Quantity<f64>,
    pub c_p: Quantity<f64>,
    pub c_d: Quantity<f64>,
    pub c_d_sign: Quantity<f64>,
    /// Optional (absent: 0 s, eq. 4 as printed): the push ramps up linearly over this time.
    #[serde(default)]
    pub push_ramp_time: Option<Quantity<f64>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMassRow {
    pub mass: Quantity<f64>,
    pub principal_inertia: Quantity<[f64; 3]>,
}

/// Table 1's rows, one per segment type (left and right share a row).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawMassProperties {
    pub hand: RawMassRow,
    pub forearm: RawMassRow,
    pub upper_arm: RawMassRow,
    pub head: RawMassRow,
    pub trunk: RawMassRow,
    pub plss: RawMassRow,
    pub pelvis: RawMassRow,
    pub upper_leg: RawMassRow,
    pub lower_leg: RawMassRow,
    /// The right foot (with its boot): not in Table 1, an estimate with its source.
    pub foot: RawMassRow,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAnthropometry {
    pub upper_arm_length: Quantity<f64>,
    pub upper_arm_com: Quantity<f64>,
    pub forearm_length: Quantity<f64>,
    pub forearm_com: Quantity<f64>,
    pub hand_length: Quantity<f64>,
    pub hand_com: Quantity<f64>,
    pub upper_leg_length: Quantity<f64>,
    pub upper_leg_com: Quantity<f64>,
    pub lower_leg_length: Quantity<f64>,
    pub lower_leg_com: Quantity<f64>,
    pub hip_half_width: Quantity<f64>,
    pub sacroiliac_height: Quantity<f64>,
    pub pelvis_com_height: Quantity<f64>,
    pub shoulder_height: Quantity<f64>,
    pub shoulder_half_width: Quantity<f64>,
    pub trunk_com: Quantity<[f64; 3]>,
    pub head_com: Quantity<[f64; 3]>,
    pub plss_com: Quantity<[f64; 3]>,
    /// The right foot's centre of mass in its frame at the right ankle centre.
    pub foot_com: Quantity<[f64; 3]>,
}

/// One joint type of Table 1. Sided joints (all but the sacroiliac) carry `*_right` and `*_left`;
/// the sacroiliac carries `initial` and `limits`. Which set applies is checked in validation.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawJoint {
    pub stiffness: Quantity<f64>,
    pub damping: Quantity<f64>,
    #[serde(default)]
    pub initial: Option<Quantity<Vec<f64>>>,
    #[serde(default)]
    pub initial_right: Option<Quantity<Vec<f64>>>,
    #[serde(default)]
    pub initial_left: Option<Quantity<Vec<f64>>>,
    #[serde(default)]
    pub limits: Option<Quantity<Vec<[f64; 2]>>>,
    #[serde(default)]
    pub limits_right: Option<Quantity<Vec<[f64; 2]>>>,
    #[serde(default)]
    pub limits_left: Option<Quantity<Vec<[f64; 2]>>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAstronaut {
    pub mass_properties: RawMassProperties,
    pub anthropometry: RawAnthropometry,
    pub k_stop: Quantity<f64>,
    /// Optional posture-rule weights per joint type (absent: 1 for every joint).
    #[serde(default)]
    pub posture_weights: Option<Quantity<BTreeMap<String, f64>>>,
    pub joints: BTreeMap<String, RawJoint>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub gap: Quantity<f64>,
    pub satellite_velocity: Quantity<[f64; 3]>,
    pub satellite_transverse_rates: Quantity<[f64; 2]>,
    pub bar_velocity: Quantity<[f64; 3]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSim {
    pub duration: Quantity<f64>,
    pub output_interval: Quantity<f64>,
    pub integrator: Choice,
    pub rtol: Quantity<f64>,
    pub atol: Quantity<f64>,
    pub max_step: Quantity<f64>,
    pub rk4_dt: Quantity<f64>,
    pub engine: Choice,
    pub coupling: Choice,
    /// Optional (absent: `"stop"`).
    #[serde(default)]
    pub on_capture_loss: Option<Choice>,
    /// Optional (absent: [`crate::DEFAULT_IMPLICIT_RTOL`]).
    #[serde(default)]
    pub implicit_rtol: Option<Quantity<f64>>,
    /// Optional (absent: [`crate::DEFAULT_IMPLICIT_ATOL`]).
    #[serde(default)]
    pub implicit_atol: Option<Quantity<f64>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOrbit {
    pub ecef: Quantity<[f64; 3]>,
}
