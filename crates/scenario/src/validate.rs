//! Stage 2 of loading: checks every raw value and converts it to SI ([`crate::Scenario`]).
//!
//! Rules, each reported as `` origin: `path` = value: problem ``:
//! - units must be exactly the expected ones (`"N/m"`, `"deg"`, ...); conversion to SI happens here;
//! - every number finite; masses, lengths, stiffnesses > 0; dampings, gap, friction >= 0;
//! - principal moments > 0 and each <= the sum of the other two (equality allowed, within
//!   [`TOL_TRIANGLE`]: the forearm's (0.009, 0.001, 0.010) sits exactly on it);
//! - joint limits min <= max, one pair (and one angle) per dof;
//! - time steps > 0 and bounded by the contact time scale ([`crate::contact_time_scale`]).

use crate::error::ScenarioError;
use crate::model::*;
use crate::raw::*;
use nalgebra::{Matrix3, Unit, Vector3};
use std::f64::consts::PI;

/// Relative slack of the triangle-inequality check: only round-off of the printed decimals
/// (0.009 + 0.001 is 0.010000000000000002 in binary) may be absorbed.
pub const TOL_TRIANGLE: f64 = 1e-12;

/// Relative slack of the unit-length check on direction vectors.
const TOL_UNIT: f64 = 1e-9;

const DEG: f64 = PI / 180.0;

/// Joint types as Table 1 names them, with kind and the anatomical chain they sit in.
const JOINT_TYPES: [&str; 7] = [
    "ankle",
    "knee",
    "hip",
    "sacroiliac",
    "shoulder",
    "elbow",
    "wrist",
];

/// (name, Table 1 type, kind, side, parent, child, joint centre in the parent frame).
type JointLayout<'a> = (
    &'a str,
    &'a str,
    JointKind,
    Side,
    &'a str,
    &'a str,
    Vector3<f64>,
);

struct Ctx<'a> {
    origin: &'a str,
}

/// A number as the user wrote it, or in exponent form when the plain form is long (`1e308` has
/// 309 digits written out).
fn fmt_num(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() > 24 {
        format!("{x:e}")
    } else {
        plain
    }
}

fn fmt_slice(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|x| fmt_num(*x)).collect();
    format!("[{}]", parts.join(", "))
}

impl Ctx<'_> {
    fn value_err(&self, path: &str, value: String, problem: impl Into<String>) -> ScenarioError {
        ScenarioError::Value {
            origin: self.origin.to_string(),
            path: path.to_string(),
            value,
            problem: problem.into(),
        }
    }

    fn structure_err(&self, path: &str, problem: impl Into<String>) -> ScenarioError {
        ScenarioError::Structure {
            origin: self.origin.to_string(),
            path: path.to_string(),
            problem: problem.into(),
        }
    }

    /// Checks the unit and returns the factor to SI.
    fn unit<T>(&self, q: &Quantity<T>, path: &str, expected: &str) -> Result<f64, ScenarioError> {
        if q.unit != expected {
            return Err(self.value_err(
                &format!("{path}.unit"),
                format!("\"{}\"", q.unit),
                format!("expected \"{expected}\""),
            ));
        }
        Ok(match expected {
            "deg" | "deg/s" => DEG,
            "rpm" => 2.0 * PI / 60.0,
            "N m/deg" | "N m s/deg" => 1.0 / DEG,
            _ => 1.0,
        })
    }

    fn finite(&self, path: &str, xs: &[f64]) -> Result<(), ScenarioError> {
        if xs.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            let shown = if xs.len() == 1 {
                fmt_num(xs[0])
            } else {
                fmt_slice(xs)
            };
            Err(self.value_err(path, shown, "must be finite"))
        }
    }

    /// A scalar in SI, with `check` applied to the value as written.
    fn scalar(
        &self,
        q: &Quantity<f64>,
        path: &str,
        unit: &str,
        check: Check,
    ) -> Result<f64, ScenarioError> {
        let factor = self.unit(q, path, unit)?;
        self.finite(path, &[q.value])?;
        if let Some(problem) = check.violated(q.value) {
            return Err(self.value_err(path, fmt_num(q.value), problem));
        }
        Ok(q.value * factor)
    }

    fn vec3(
        &self,
        q: &Quantity<[f64; 3]>,
        path: &str,
        unit: &str,
    ) -> Result<Vector3<f64>, ScenarioError> {
        let factor = self.unit(q, path, unit)?;
        self.finite(path, &q.value)?;
        Ok(Vector3::from(q.value) * factor)
    }

    /// Principal moments: each > 0 and the triangle inequality (equality allowed).
    fn principal_inertia(
        &self,
        q: &Quantity<[f64; 3]>,
        path: &str,
    ) -> Result<Matrix3<f64>, ScenarioError> {
        let v = self.vec3(q, path, "kg m^2")?;
        check_principal(v).map_err(|p| self.value_err(path, fmt_slice(&q.value), p))?;
        Ok(Matrix3::from_diagonal(&v))
    }
}

/// Checks principal moments; returns the problem if any.
fn check_principal(v: Vector3<f64>) -> Result<(), String> {
    if v.iter().any(|x| *x <= 0.0) {
        return Err("principal moments must be > 0".to_string());
    }
    let names = ["Ixx", "Iyy", "Izz"];
    let sum = v.sum();
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let (j, k) = (j.min(k), j.max(k));
        if v[i] > v[j] + v[k] + TOL_TRIANGLE * sum {
            return Err(format!(
                "violates the triangle inequality: {} = {} > {} + {} = {} + {}",
                names[i], v[i], names[j], names[k], v[j], v[k]
            ));
        }
    }
    Ok(())
}

/// A requirement on a scalar as written.
#[derive(Clone, Copy)]
enum Check {
    Positive,
    NonNegative,
    Any,
    /// Exactly +1 or -1.
    Sign,
}

impl Check {
    fn violated(self, x: f64) -> Option<String> {
        match self {
            Check::Positive if x <= 0.0 => Some("must be > 0".into()),
            Check::NonNegative if x < 0.0 => Some("must be >= 0".into()),
            Check::Sign if x != 1.0 && x != -1.0 => Some("must be 1 or -1".into()),
            _ => None,
        }
    }
}

/// Validates a raw scenario and converts it to SI.
pub(crate) fn validate(raw: &RawScenario, origin: &str) -> Result<Scenario, ScenarioError> {
    let cx = Ctx { origin };
    use Check::*;
    if raw.format.value != crate::FORMAT {
        return Err(cx.value_err(
            "format",
            format!("\"{}\"", raw.format.value),
            format!("expected \"{}\"", crate::FORMAT),
        ));
    }

    // Satellite.
    let s = &raw.satellite;
    let ring_normal = cx.vec3(&s.ring.normal_body, "satellite.ring.normal_body", "1")?;
    if (ring_normal.norm() - 1.0).abs() > TOL_UNIT {
        return Err(cx.value_err(
            "satellite.ring.normal_body",
            fmt_slice(&s.ring.normal_body.value),
            "must be a unit vector",
        ));
    }
    let satellite = Satellite {
        mass: cx.scalar(&s.mass, "satellite.mass", "kg", Positive)?,
        inertia: cx.principal_inertia(&s.principal_inertia, "satellite.principal_inertia")?,
        ring: Ring {
            centre_body: cx.vec3(&s.ring.centre_body, "satellite.ring.centre_body", "m")?,
            radius: 0.5 * cx.scalar(&s.ring.diameter, "satellite.ring.diameter", "m", Positive)?,
            normal_body: Unit::new_normalize(ring_normal),
        },
        spin_rate: cx.scalar(&s.spin_rate, "satellite.spin_rate", "rpm", Any)?,
    };

    // Bar: the paper's dimensions turned into body-frame points (docs/model.md, "Geometry").
    let b = &raw.bar;
    let spacing = cx.scalar(&b.guide_spacing, "bar.guide_spacing", "m", Positive)?;
    let wheel_radius = 0.5 * cx.scalar(&b.wheel_diameter, "bar.wheel_diameter", "m", Positive)?;
    let right_of_wheel = cx.scalar(&b.com_right_of_wheel, "bar.com_right_of_wheel", "m", Any)?;
    let behind_front = cx.scalar(&b.com_behind_front, "bar.com_behind_front", "m", Any)?;
    let wheel_centre_body = Vector3::new(behind_front, 0.0, -right_of_wheel);
    let half = Vector3::new(0.0, 0.0, 0.5 * spacing);
    let bar = Bar {
        mass: cx.scalar(&b.mass, "bar.mass", "kg", Positive)?,
        inertia: cx.principal_inertia(&b.principal_inertia, "bar.principal_inertia")?,
        guide_left_body: wheel_centre_body - half,
        guide_right_body: wheel_centre_body + half,
        wheel_centre_body,
        wheel_radius,
    };
    if wheel_radius >= 0.5 * spacing {
        return Err(cx.value_err(
            "bar.wheel_diameter",
            fmt_num(b.wheel_diameter.value),
            format!("must be < `bar.guide_spacing` = {}", b.guide_spacing.value),
        ));
    }

    // Contact.
    let c = &raw.contact;
    let m = &c.mouth;
    let mouth = GuideMouth {
        half_width: cx.scalar(&m.half_width, "contact.mouth.half_width", "m", Positive)?,
        flank_angle: cx.scalar(&m.flank_angle, "contact.mouth.flank_angle", "deg", Positive)?,
        lip_thickness: cx.scalar(
            &m.lip_thickness,
            "contact.mouth.lip_thickness",
            "m",
            Positive,
        )?,
    };
    if m.flank_angle.value >= 90.0 {
        return Err(cx.value_err(
            "contact.mouth.flank_angle",
            fmt_num(m.flank_angle.value),
            "must be < 90 (the half-angle of a V that opens toward the ring)",
        ));
    }
    if mouth.lip_thickness >= 2.0 * mouth.half_width {
        return Err(cx.value_err(
            "contact.mouth.lip_thickness",
            fmt_num(m.lip_thickness.value),
            format!(
                "must be < twice `contact.mouth.half_width` = {} (the lip must fit in the mouth)",
                2.0 * m.half_width.value
            ),
        ));
    }
    let k_normal = cx.scalar(&c.k_normal, "contact.k_normal", "N/m", Positive)?;
    let contact = Contact {
        k_normal,
        k_radial: cx.scalar(&c.k_radial, "contact.k_radial", "N/m", NonNegative)?,
        b_normal: cx.scalar(&c.b_normal, "contact.b_normal", "N s/m", NonNegative)?,
        b_radial: cx.scalar(&c.b_radial, "contact.b_radial", "N s/m", NonNegative)?,
        mu: cx.scalar(&c.mu, "contact.mu", "1", NonNegative)?,
        mouth,
        v_reg: cx.scalar(&c.v_reg, "contact.v_reg", "m/s", Positive)?,
        normal_gate: match &c.normal_gate {
            None => NormalGate::Mouth,
            Some(choice) => match choice.value.as_str() {
                "mouth" => NormalGate::Mouth,
                "ungated" => NormalGate::Ungated,
                other => {
                    return Err(cx.value_err(
                        "contact.normal_gate",
                        format!("\"{other}\""),
                        format!("must be one of {}", quoted_list(&["mouth", "ungated"])),
                    ))
                }
            },
        },
        model: match &c.model {
            None => ContactModel::Linear,
            Some(choice) => match choice.value.as_str() {
                "linear" => ContactModel::Linear,
                "hunt_crossley" => {
                    let alpha = c.hunt_crossley_alpha.as_ref().ok_or_else(|| {
                        cx.structure_err(
                            "contact",
                            "missing field `hunt_crossley_alpha` (needed by `model` = \"hunt_crossley\")",
                        )
                    })?;
                    ContactModel::HuntCrossley {
                        alpha: cx.scalar(
                            alpha,
                            "contact.hunt_crossley_alpha",
                            "s/m",
                            NonNegative,
                        )?,
                    }
                }
                other => {
                    return Err(cx.value_err(
                        "contact.model",
                        format!("\"{other}\""),
                        format!(
                            "must be one of {}",
                            quoted_list(&["linear", "hunt_crossley"])
                        ),
                    ))
                }
            },
        },
    };
    if let (ContactModel::Linear, Some(alpha)) = (contact.model, &c.hunt_crossley_alpha) {
        // Present but unused: still checked, so a later `--set contact.model=hunt_crossley` finds
        // it valid.
        cx.scalar(alpha, "contact.hunt_crossley_alpha", "s/m", NonNegative)?;
    }

    // Hand.
    let h = &raw.hand;
    let hand = Hand {
        reach: cx.scalar(&h.reach, "hand.reach", "m", Positive)?,
        c_p: cx.scalar(&h.c_p, "hand.c_p", "N/m", NonNegative)?,
        c_d: cx.scalar(&h.c_d, "hand.c_d", "N s/m", NonNegative)?,
        c_d_sign: cx.scalar(&h.c_d_sign, "hand.c_d_sign", "1", Sign)?,
        push_ramp_time: match &h.push_ramp_time {
            Some(q) => cx.scalar(q, "hand.push_ramp_time", "s", NonNegative)?,
            None => 0.0,
        },
    };

    let astronaut = astronaut(&cx, &raw.astronaut)?;

    // Initial state.
    let i = &raw.initial;
    let rates = &i.satellite_transverse_rates;
    let rates_factor = cx.unit(rates, "initial.satellite_transverse_rates", "deg/s")?;
    cx.finite("initial.satellite_transverse_rates", &rates.value)?;
    let initial = Initial {
        gap: cx.scalar(&i.gap, "initial.gap", "m", NonNegative)?,
        satellite_velocity: cx.vec3(&i.satellite_velocity, "initial.satellite_velocity", "m/s")?,
        satellite_transverse_rates: [rates.value[0] * rates_factor, rates.value[1] * rates_factor],
        bar_velocity: cx.vec3(&i.bar_velocity, "initial.bar_velocity", "m/s")?,
    };

    let sim = sim(
        &cx,
        &raw.sim,
        contact_time_scale(bar.mass, satellite.mass, &contact),
    )?;

    let orbit = match &raw.orbit {
        Some(o) => Some(Orbit {
            ecef: cx.vec3(&o.ecef, "orbit.ecef", "m")?,
        }),
        None => None,
    };

    Ok(Scenario {
        name: raw.name.clone(),
        description: raw.description.clone(),
        satellite,
        bar,
        astronaut,
        contact,
        hand,
        initial,
        sim,
        orbit,
    })
}

/// What the contact time scale comes from, for the step-bound messages: a stiffness of 1e308 is
/// reported against the step it bounds, so the message says where the bound comes from.
const TAU_SOURCES: &str = "set by `contact.k_normal`, `contact.k_radial`, `contact.b_normal`, \
                           `contact.b_radial` and the bar and satellite masses";

fn sim(cx: &Ctx, s: &RawSim, tau: f64) -> Result<Sim, ScenarioError> {
    use Check::*;
    let duration = cx.scalar(&s.duration, "sim.duration", "s", Positive)?;
    let output_interval = cx.scalar(&s.output_interval, "sim.output_interval", "s", Positive)?;
    if output_interval > duration {
        return Err(cx.value_err(
            "sim.output_interval",
            fmt_num(s.output_interval.value),
            format!("must be <= `sim.duration` = {}", s.duration.value),
        ));
    }
    // Compared as floats: the quotient may be far beyond any integer type.
    let samples = (duration / output_interval).round() + 1.0;
    if samples.is_nan() || samples > crate::MAX_OUTPUT_SAMPLES as f64 {
        return Err(cx.value_err(
            "sim.output_interval",
            fmt_num(s.output_interval.value),
            format!(
                "gives {samples:.4e} output samples over `sim.duration` = {}; at most {} are \
                 allowed (docs/limits.md)",
                fmt_num(s.duration.value),
                crate::MAX_OUTPUT_SAMPLES
            ),
        ));
    }
    let rtol = cx.scalar(&s.rtol, "sim.rtol", "1", Positive)?;
    if rtol >= 1.0 {
        return Err(cx.value_err("sim.rtol", fmt_num(rtol), "must be < 1"));
    }
    let atol = cx.scalar(&s.atol, "sim.atol", "1", Positive)?;
    let implicit_rtol = match &s.implicit_rtol {
        None => crate::DEFAULT_IMPLICIT_RTOL,
        Some(q) => {
            let r = cx.scalar(q, "sim.implicit_rtol", "1", Positive)?;
            if r >= 1.0 {
                return Err(cx.value_err("sim.implicit_rtol", fmt_num(r), "must be < 1"));
            }
            r
        }
    };
    let implicit_atol = match &s.implicit_atol {
        None => crate::DEFAULT_IMPLICIT_ATOL,
        Some(q) => cx.scalar(q, "sim.implicit_atol", "1", Positive)?,
    };
    let max_step = cx.scalar(&s.max_step, "sim.max_step", "s", Positive)?;
    let max_step_bound = 0.5 * tau;
    if max_step > max_step_bound {
        return Err(cx.value_err(
            "sim.max_step",
            fmt_num(s.max_step.value),
            format!(
                "must be <= {max_step_bound:.4e} s (1/2 of the contact time scale {tau:.4e} s, \
                 {TAU_SOURCES})"
            ),
        ));
    }
    let rk4_dt = cx.scalar(&s.rk4_dt, "sim.rk4_dt", "s", Positive)?;
    let dt_bound = tau / 20.0;
    if rk4_dt > dt_bound {
        return Err(cx.value_err(
            "sim.rk4_dt",
            fmt_num(s.rk4_dt.value),
            format!(
                "must be <= {dt_bound:.4e} s (1/20 of the contact time scale {tau:.4e} s, \
                 {TAU_SOURCES})"
            ),
        ));
    }
    let choice = |c: &Choice, path: &str, options: &[&str]| -> Result<usize, ScenarioError> {
        options.iter().position(|o| *o == c.value).ok_or_else(|| {
            cx.value_err(
                path,
                format!("\"{}\"", c.value),
                format!("must be one of {}", quoted_list(options)),
            )
        })
    };
    let integrator_names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
    let integrator =
        IntegratorKind::ALL[choice(&s.integrator, "sim.integrator", &integrator_names)?];
    let engine = match choice(&s.engine, "sim.engine", &["reference", "rapier"])? {
        0 => EngineKind::Reference,
        _ => EngineKind::Rapier,
    };
    let coupling = match choice(&s.coupling, "sim.coupling", &["kinematic", "dynamic"])? {
        0 => Coupling::Kinematic,
        _ => Coupling::Dynamic,
    };
    let on_capture_loss = match &s.on_capture_loss {
        None => OnCaptureLoss::Stop,
        Some(c) => match choice(c, "sim.on_capture_loss", &["stop", "continue"])? {
            0 => OnCaptureLoss::Stop,
            _ => OnCaptureLoss::Continue,
        },
    };
    if coupling == Coupling::Dynamic && on_capture_loss == OnCaptureLoss::Continue {
        return Err(cx.value_err(
            "sim.on_capture_loss",
            "\"continue\"".into(),
            "is supported in the kinematic coupling only (sim.coupling is \"dynamic\"): the \
             dynamic coupling stops at a capture loss",
        ));
    }
    Ok(Sim {
        duration,
        output_interval,
        integrator,
        rtol,
        atol,
        implicit_rtol,
        implicit_atol,
        max_step,
        rk4_dt,
        engine,
        coupling,
        on_capture_loss,
    })
}

fn quoted_list(options: &[&str]) -> String {
    let q: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
    q.join(", ")
}

/// A length and a mass-centre distance along it (0 < com < length).
fn length_and_com(
    cx: &Ctx,
    length: &Quantity<f64>,
    length_path: &str,
    com: &Quantity<f64>,
    com_path: &str,
) -> Result<(f64, f64), ScenarioError> {
    let l = cx.scalar(length, length_path, "m", Check::Positive)?;
    let c = cx.scalar(com, com_path, "m", Check::Positive)?;
    if c >= l {
        return Err(cx.value_err(
            com_path,
            fmt_num(com.value),
            format!("must be < `{length_path}` = {}", length.value),
        ));
    }
    Ok((l, c))
}

fn mass_row(cx: &Ctx, row: &RawMassRow, path: &str) -> Result<(f64, Matrix3<f64>), ScenarioError> {
    Ok((
        cx.scalar(&row.mass, &format!("{path}.mass"), "kg", Check::Positive)?,
        cx.principal_inertia(&row.principal_inertia, &format!("{path}.principal_inertia"))?,
    ))
}

/// Mass, CoM and inertia about the CoM of rigidly joined parts (parallel-axis theorem).
pub fn combine_parts(
    parts: &[(f64, Vector3<f64>, Matrix3<f64>)],
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    let com = parts.iter().map(|p| p.1 * p.0).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in parts {
        let d = c - com;
        inertia += i + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * *m;
    }
    (mass, com, inertia)
}

fn astronaut(cx: &Ctx, a: &RawAstronaut) -> Result<Astronaut, ScenarioError> {
    use Check::*;
    let mp = &a.mass_properties;
    let p = "astronaut.mass_properties";
    let hand = mass_row(cx, &mp.hand, &format!("{p}.hand"))?;
    let forearm = mass_row(cx, &mp.forearm, &format!("{p}.forearm"))?;
    let upper_arm = mass_row(cx, &mp.upper_arm, &format!("{p}.upper_arm"))?;
    let head = mass_row(cx, &mp.head, &format!("{p}.head"))?;
    let trunk = mass_row(cx, &mp.trunk, &format!("{p}.trunk"))?;
    let plss = mass_row(cx, &mp.plss, &format!("{p}.plss"))?;
    let pelvis = mass_row(cx, &mp.pelvis, &format!("{p}.pelvis"))?;
    let upper_leg = mass_row(cx, &mp.upper_leg, &format!("{p}.upper_leg"))?;
    let lower_leg = mass_row(cx, &mp.lower_leg, &format!("{p}.lower_leg"))?;
    let foot = mass_row(cx, &mp.foot, &format!("{p}.foot"))?;

    let an = &a.anthropometry;
    let p = "astronaut.anthropometry";
    let path = |f: &str| format!("{p}.{f}");
    let (l_ua, c_ua) = length_and_com(
        cx,
        &an.upper_arm_length,
        &path("upper_arm_length"),
        &an.upper_arm_com,
        &path("upper_arm_com"),
    )?;
    let (l_fa, c_fa) = length_and_com(
        cx,
        &an.forearm_length,
        &path("forearm_length"),
        &an.forearm_com,
        &path("forearm_com"),
    )?;
    let (l_h, c_h) = length_and_com(
        cx,
        &an.hand_length,
        &path("hand_length"),
        &an.hand_com,
        &path("hand_com"),
    )?;
    let (l_ul, c_ul) = length_and_com(
        cx,
        &an.upper_leg_length,
        &path("upper_leg_length"),
        &an.upper_leg_com,
        &path("upper_leg_com"),
    )?;
    let (l_ll, c_ll) = length_and_com(
        cx,
        &an.lower_leg_length,
        &path("lower_leg_length"),
        &an.lower_leg_com,
        &path("lower_leg_com"),
    )?;
    let hip_w = cx.scalar(&an.hip_half_width, &path("hip_half_width"), "m", Positive)?;
    let sacro_h = cx.scalar(&an.sacroiliac_height, &path("sacroiliac_height"), "m", Any)?;
    let pelvis_com_h = cx.scalar(&an.pelvis_com_height, &path("pelvis_com_height"), "m", Any)?;
    let shoulder_h = cx.scalar(&an.shoulder_height, &path("shoulder_height"), "m", Any)?;
    let shoulder_w = cx.scalar(
        &an.shoulder_half_width,
        &path("shoulder_half_width"),
        "m",
        Positive,
    )?;
    let trunk_com = cx.vec3(&an.trunk_com, &path("trunk_com"), "m")?;
    let head_com = cx.vec3(&an.head_com, &path("head_com"), "m")?;
    let plss_com = cx.vec3(&an.plss_com, &path("plss_com"), "m")?;
    let foot_com = cx.vec3(&an.foot_com, &path("foot_com"), "m")?;

    // The torso: head + trunk + PLSS as one rigid segment (docs/model.md, "The astronaut").
    let (torso_mass, torso_com, torso_inertia) = combine_parts(&[
        (head.0, head_com, head.1),
        (trunk.0, trunk_com, trunk.1),
        (plss.0, plss_com, plss.1),
    ]);

    let down = |d: f64| Vector3::new(0.0, -d, 0.0);
    let seg = |name: &str, (m, i): (f64, Matrix3<f64>), com: Vector3<f64>| Segment {
        name: name.to_string(),
        mass: m,
        com,
        inertia: i,
    };
    let segments = vec![
        seg("l_lower_leg", lower_leg, down(c_ll)),
        seg("l_upper_leg", upper_leg, down(c_ul)),
        seg("pelvis", pelvis, Vector3::new(0.0, pelvis_com_h, 0.0)),
        seg("r_upper_leg", upper_leg, down(c_ul)),
        seg("r_lower_leg", lower_leg, down(c_ll)),
        Segment {
            name: "torso".to_string(),
            mass: torso_mass,
            com: torso_com,
            inertia: torso_inertia,
        },
        seg("l_upper_arm", upper_arm, down(c_ua)),
        seg("l_forearm", forearm, down(c_fa)),
        seg("l_hand", hand, down(c_h)),
        seg("r_upper_arm", upper_arm, down(c_ua)),
        seg("r_forearm", forearm, down(c_fa)),
        seg("r_hand", hand, down(c_h)),
    ];
    debug_assert!(segments.iter().zip(SEGMENT_NAMES).all(|(s, n)| s.name == n));

    let k_stop = cx.scalar(&a.k_stop, "astronaut.k_stop", "N m/deg", Positive)?;

    // Posture-rule weights per joint type (absent: 1, the stiffness-weighted rule alone).
    let posture_weights = match &a.posture_weights {
        None => None,
        Some(w) => {
            cx.unit(w, "astronaut.posture_weights", "1")?;
            for (name, value) in &w.value {
                let path = format!("astronaut.posture_weights.{name}");
                if !JOINT_TYPES.contains(&name.as_str()) {
                    return Err(cx.structure_err(
                        &path,
                        format!("unknown joint `{name}` (known: {})", JOINT_TYPES.join(", ")),
                    ));
                }
                cx.finite(&path, &[*value])?;
                if *value <= 0.0 {
                    return Err(cx.value_err(&path, fmt_num(*value), "must be > 0"));
                }
            }
            Some(&w.value)
        }
    };

    // Table 1 joint types must be exactly the seven known ones.
    for name in a.joints.keys() {
        if !JOINT_TYPES.contains(&name.as_str()) {
            return Err(cx.structure_err(
                &format!("astronaut.joints.{name}"),
                format!("unknown joint `{name}` (known: {})", JOINT_TYPES.join(", ")),
            ));
        }
    }
    for name in JOINT_TYPES {
        if !a.joints.contains_key(name) {
            return Err(cx.structure_err("astronaut.joints", format!("missing joint `{name}`")));
        }
    }

    // (name, type, kind, side, parent, child, origin in parent)
    let z = |s: f64| Vector3::new(0.0, 0.0, s);
    let layout: [JointLayout; 13] = [
        (
            "l_ankle",
            "ankle",
            JointKind::Ball,
            Side::Left,
            "l_lower_leg",
            GROUND,
            down(l_ll),
        ),
        (
            "l_knee",
            "knee",
            JointKind::Hinge,
            Side::Left,
            "l_upper_leg",
            "l_lower_leg",
            down(l_ul),
        ),
        (
            "l_hip",
            "hip",
            JointKind::Ball,
            Side::Left,
            "pelvis",
            "l_upper_leg",
            z(-hip_w),
        ),
        (
            "r_ankle",
            "ankle",
            JointKind::Ball,
            Side::Right,
            "r_lower_leg",
            GROUND,
            down(l_ll),
        ),
        (
            "r_knee",
            "knee",
            JointKind::Hinge,
            Side::Right,
            "r_upper_leg",
            "r_lower_leg",
            down(l_ul),
        ),
        (
            "r_hip",
            "hip",
            JointKind::Ball,
            Side::Right,
            "pelvis",
            "r_upper_leg",
            z(hip_w),
        ),
        (
            "sacroiliac",
            "sacroiliac",
            JointKind::Ball,
            Side::Centre,
            "pelvis",
            "torso",
            Vector3::new(0.0, sacro_h, 0.0),
        ),
        (
            "l_shoulder",
            "shoulder",
            JointKind::Ball,
            Side::Left,
            "torso",
            "l_upper_arm",
            Vector3::new(0.0, shoulder_h, -shoulder_w),
        ),
        (
            "l_elbow",
            "elbow",
            JointKind::Hinge,
            Side::Left,
            "l_upper_arm",
            "l_forearm",
            down(l_ua),
        ),
        (
            "l_wrist",
            "wrist",
            JointKind::Ball,
            Side::Left,
            "l_forearm",
            "l_hand",
            down(l_fa),
        ),
        (
            "r_shoulder",
            "shoulder",
            JointKind::Ball,
            Side::Right,
            "torso",
            "r_upper_arm",
            Vector3::new(0.0, shoulder_h, shoulder_w),
        ),
        (
            "r_elbow",
            "elbow",
            JointKind::Hinge,
            Side::Right,
            "r_upper_arm",
            "r_forearm",
            down(l_ua),
        ),
        (
            "r_wrist",
            "wrist",
            JointKind::Ball,
            Side::Right,
            "r_forearm",
            "r_hand",
            down(l_fa),
        ),
    ];

    let mut joints = Vec::with_capacity(layout.len());
    for (name, ty, kind, side, parent, child, origin_in_parent) in layout {
        let raw = &a.joints[ty];
        let jp = format!("astronaut.joints.{ty}");
        let stiffness = cx.scalar(
            &raw.stiffness,
            &format!("{jp}.stiffness"),
            "N m/deg",
            NonNegative,
        )?;
        let damping = cx.scalar(
            &raw.damping,
            &format!("{jp}.damping"),
            "N m s/deg",
            NonNegative,
        )?;
        let (init_key, lim_key, init, lim) = match side {
            Side::Centre => ("initial", "limits", &raw.initial, &raw.limits),
            Side::Left => (
                "initial_left",
                "limits_left",
                &raw.initial_left,
                &raw.limits_left,
            ),
            Side::Right => (
                "initial_right",
                "limits_right",
                &raw.initial_right,
                &raw.limits_right,
            ),
        };
        // A centre joint must not carry sided fields and vice versa.
        let foreign: &[(&str, bool)] = match side {
            Side::Centre => &[
                ("initial_right", raw.initial_right.is_some()),
                ("initial_left", raw.initial_left.is_some()),
                ("limits_right", raw.limits_right.is_some()),
                ("limits_left", raw.limits_left.is_some()),
            ],
            _ => &[
                ("initial", raw.initial.is_some()),
                ("limits", raw.limits.is_some()),
            ],
        };
        if let Some((key, _)) = foreign.iter().find(|(_, present)| *present) {
            let why = if side == Side::Centre {
                "a centre joint"
            } else {
                "a sided joint"
            };
            return Err(cx.structure_err(
                &format!("{jp}.{key}"),
                format!("field `{key}` does not apply to {why}"),
            ));
        }
        let init = init
            .as_ref()
            .ok_or_else(|| cx.structure_err(&jp, format!("missing field `{init_key}`")))?;
        let lim = lim
            .as_ref()
            .ok_or_else(|| cx.structure_err(&jp, format!("missing field `{lim_key}`")))?;
        let n = kind.n_dof();
        let kind_name = match kind {
            JointKind::Ball => "ball joint: roll, yaw, pitch",
            JointKind::Hinge => "hinge: pitch",
        };
        let init_path = format!("{jp}.{init_key}");
        let f = cx.unit(init, &init_path, "deg")?;
        cx.finite(&init_path, &init.value)?;
        if init.value.len() != n {
            return Err(cx.value_err(
                &init_path,
                fmt_slice(&init.value),
                format!("expected {n} angle(s) ({kind_name})"),
            ));
        }
        let lim_path = format!("{jp}.{lim_key}");
        let fl = cx.unit(lim, &lim_path, "deg")?;
        if lim.value.len() != n {
            let shown: Vec<String> = lim.value.iter().map(|p| fmt_slice(p)).collect();
            return Err(cx.value_err(
                &lim_path,
                format!("[{}]", shown.join(", ")),
                format!("expected {n} [min, max] pair(s) ({kind_name})"),
            ));
        }
        let mut limits = Vec::with_capacity(n);
        for (k, pair) in lim.value.iter().enumerate() {
            let pp = format!("{lim_path}[{k}]");
            cx.finite(&pp, pair)?;
            if pair[0] > pair[1] {
                return Err(cx.value_err(&pp, fmt_slice(pair), "min must be <= max"));
            }
            limits.push((pair[0] * fl, pair[1] * fl));
        }
        let initial: Vec<f64> = init.value.iter().map(|x| x * f).collect();
        joints.push(Joint {
            name: name.to_string(),
            kind,
            side,
            parent: parent.to_string(),
            child: child.to_string(),
            origin_in_parent,
            stiffness,
            damping,
            bias: initial.clone(),
            initial,
            limits,
            posture_weight: posture_weights
                .and_then(|w| w.get(ty).copied())
                .unwrap_or(1.0),
        });
    }
    debug_assert!(joints.iter().zip(JOINT_NAMES).all(|(j, n)| j.name == n));

    Ok(Astronaut {
        segments,
        joints,
        k_stop,
        palm_in_hand: down(l_h),
        right_foot: Segment {
            name: "r_foot".to_string(),
            mass: foot.0,
            com: foot_com,
            inertia: foot.1,
        },
    })
}
