//! Export of the whole capture scene as MuJoCo MJCF (`sandbox export mjcf --scene`): the astronaut of
//! [`crate::mjcf`] with the joint stops, springs and dampers of eqs. 6-7, the satellite and the bar as
//! free bodies, the ring and the v-guides as geoms, the right-boot and palm welds as equality
//! constraints, a keyframe of the initial state and a JSON map from our coordinate names to MuJoCo's
//! `qpos` / `qvel` indices.
//!
//! # What maps exactly, what does not
//! - Joints: each ball is three hinges roll, yaw, pitch (left leg: pitch, yaw, roll about the negated
//!   axes), so every MuJoCo hinge angle is one anatomical angle of `docs/model.md`. `stiffness` = k_j,
//!   `springref` = q_b and `damping` = b_j per hinge are eq. 6 exactly (MuJoCo's passive force is
//!   `-k (q - springref) - b qdot` per dof). `range` holds the eq. 7 stop angles, but MuJoCo enforces
//!   a range as its own soft limit constraint, not as eq. 7's k_l spring.
//! - Free bodies: MuJoCo's free joint has `qpos = (x, y, z, qw, qx, qy, qz)` and `qvel = (linear
//!   velocity of the body origin in world axes, angular velocity in body axes)`; our free bodies
//!   use `(angular, linear)` both in body axes. Body origins are the centres of mass.
//! - Welds: site-to-site `weld` equalities, `right_boot` to a world site at its initial pose, each
//!   palm to a bar site on the wheel rim (wheel centre -/+ r_w along bar z) with the palm's initial
//!   orientation relative to the bar: the welds of the dynamic coupling. MuJoCo solves them as soft
//!   constraints (its `solref`), ours are exact.
//! - Contact: the v-guide flanks (contype 2) touch the ring's capsule chain (conaffinity 2) through
//!   MuJoCo's own soft contact with friction `contact.mu`; the eq. 1-3 law (mouth gate, K_n, B_n)
//!   is ours alone. The astronaut's geoms never collide.
//! - Units m, kg, s, rad; gravity zero (orbit).

use std::fmt::Write as _;

use crate::error::AstronautError;
use crate::mjcf::{fmt, v3, write_body};
use crate::tree::{Astronaut, AstronautJoint, BallJoints};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::Workspace;
use nalgebra::{DVector, Matrix3, Rotation3, UnitQuaternion, Vector3};
use scenario::{Scenario, Side};

/// Capsules in the drawn interface ring (a closed chain around the circle).
pub const RING_CAPSULES: usize = 48;
/// Radius of the ring's capsules, m (a drawing of the lip; the contact law uses the circle).
const RING_TUBE: f64 = 0.02;

/// The state of the keyframe: anatomical angles and the two free bodies (axes parallel to the
/// world at t = 0, as the engines start them).
#[derive(Clone, Debug, PartialEq)]
pub struct SceneState {
    /// The 31 anatomical angles, rad, scenario order.
    pub angles: DVector<f64>,
    /// Bar CoM, world, m.
    pub bar_position: Vector3<f64>,
    /// Bar CoM velocity, world, m/s.
    pub bar_velocity: Vector3<f64>,
    /// Satellite CoM, world, m.
    pub satellite_position: Vector3<f64>,
    /// Satellite CoM velocity, world, m/s.
    pub satellite_velocity: Vector3<f64>,
    /// Satellite angular velocity, body axes, rad/s.
    pub satellite_omega_body: Vector3<f64>,
}

/// The exported scene: the MJCF text and the JSON coordinate map.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneMjcf {
    /// The MJCF document.
    pub xml: String,
    /// The JSON map from our coordinate names to MuJoCo's `qpos` / `qvel` indices.
    pub joint_map: String,
}

fn quat_wxyz(q: &UnitQuaternion<f64>) -> String {
    let c = q.quaternion();
    format!("{} {} {} {}", fmt(c.w), fmt(c.i), fmt(c.j), fmt(c.k))
}

fn inertial(mass: f64, inertia: &Matrix3<f64>) -> String {
    if inertia[(0, 1)] == 0.0 && inertia[(0, 2)] == 0.0 && inertia[(1, 2)] == 0.0 {
        format!(
            "<inertial pos=\"0 0 0\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
            fmt(mass),
            fmt(inertia[(0, 0)]),
            fmt(inertia[(1, 1)]),
            fmt(inertia[(2, 2)])
        )
    } else {
        format!(
            "<inertial pos=\"0 0 0\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>",
            fmt(mass),
            fmt(inertia[(0, 0)]),
            fmt(inertia[(1, 1)]),
            fmt(inertia[(2, 2)]),
            fmt(inertia[(0, 1)]),
            fmt(inertia[(0, 2)]),
            fmt(inertia[(1, 2)])
        )
    }
}

/// Write the capture scene. `astronaut` must be the scenario's quaternion astronaut without free
/// bodies (as for [`crate::astronaut_mjcf`]); `state` is the keyframe (the dynamic coupling's
/// assembled initial state puts the palms on the rim, so the welds hold there).
pub fn scene_mjcf(
    scn: &Scenario,
    astronaut: &Astronaut,
    state: &SceneState,
) -> Result<SceneMjcf, AstronautError> {
    if astronaut.ball_joints != BallJoints::Quaternion || !astronaut.free_bodies.is_empty() {
        return Err(AstronautError::Spec(
            "MJCF scene export needs the quaternion astronaut without free bodies".into(),
        ));
    }
    if state.angles.len() != astronaut.n_angles() {
        return Err(AstronautError::Spec(format!(
            "MJCF scene keyframe: {} angles, expected {}",
            state.angles.len(),
            astronaut.n_angles()
        )));
    }
    let m = &astronaut.model;
    // Operational frames at the keyframe.
    let mut ws = Workspace::new(m);
    forward_kinematics(m, &mut ws, &astronaut.q_from_angles(&state.angles));
    let boot = frame_placement(m, &ws, astronaut.frames.right_boot);
    let palm = |f: usize| frame_placement(m, &ws, f);
    let rot = |r: &Matrix3<f64>| {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r))
    };
    // Bar axes are the world's at the keyframe: a palm's orientation relative to the bar is its
    // world orientation.
    let bar_site = |side: Side, f: usize| (scn.bar.palm_body(side), rot(&palm(f).rotation));
    let (lp_pos, lp_rot) = bar_site(Side::Left, astronaut.frames.left_palm);
    let (rp_pos, rp_rot) = bar_site(Side::Right, astronaut.frames.right_palm);

    let n = m.n_bodies();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 1..n {
        children[m.bodies[i].parent].push(i);
    }
    let limits = |j: &AstronautJoint, k: usize| -> String {
        match scn.astronaut.joint(&j.name) {
            Some(sj) => format!(
                " range=\"{} {}\" stiffness=\"{}\" springref=\"{}\" damping=\"{}\"",
                fmt(sj.limits[k].0),
                fmt(sj.limits[k].1),
                fmt(sj.stiffness),
                fmt(sj.bias[k]),
                fmt(sj.damping)
            ),
            None => String::new(),
        }
    };
    let mut out = String::new();
    let w = &mut out;
    let _ = writeln!(
        w,
        "<!-- STS-49 capture scene (eva-sandbox `sandbox export mjcf --scene`): world = left boot frame"
    );
    let _ = writeln!(
        w,
        "     (x toward the satellite, y up, z right); ball joints as hinges roll-yaw-pitch with eq. 6"
    );
    let _ = writeln!(
        w,
        "     springs and dampers and the eq. 7 stop angles as ranges; satellite and bar free; welds as"
    );
    let _ = writeln!(
        w,
        "     equalities; keyframe `initial` = the dynamic coupling's assembled initial state. -->"
    );
    let _ = writeln!(w, "<mujoco model=\"sts49_capture_scene\">");
    let _ = writeln!(
        w,
        "  <compiler angle=\"radian\" inertiafromgeom=\"false\" autolimits=\"true\"/>"
    );
    let _ = writeln!(w, "  <option gravity=\"0 0 0\" timestep=\"0.001\"/>");
    let _ = writeln!(w, "  <default><geom type=\"capsule\" size=\"0.03\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.8 0.9 1\"/></default>");
    let _ = writeln!(w, "  <worldbody>");
    let _ = writeln!(
        w,
        "    <site name=\"left_boot\" pos=\"0 0 0\" size=\"0.02\"/>"
    );
    let _ = writeln!(
        w,
        "    <site name=\"right_boot_anchor\" pos=\"{}\" quat=\"{}\" size=\"0.02\"/>",
        v3(&boot.translation),
        quat_wxyz(&rot(&boot.rotation))
    );
    let mut joint_order: Vec<String> = Vec::new();
    let mut qpos0: Vec<f64> = Vec::new();
    for &c in &children[0] {
        write_body(
            astronaut,
            &children,
            c,
            2,
            w,
            &mut joint_order,
            &mut qpos0,
            &limits,
        )?;
    }
    // The satellite: free, its ring as a closed chain of capsules on the face toward the astronaut.
    let sat = &scn.satellite;
    let ring = &sat.ring;
    let normal = ring.normal_body.into_inner();
    let u = if normal.x.abs() < 0.9 {
        normal.cross(&Vector3::x()).normalize()
    } else {
        normal.cross(&Vector3::y()).normalize()
    };
    let v = normal.cross(&u);
    let _ = writeln!(
        w,
        "    <body name=\"satellite\" pos=\"{}\">",
        v3(&state.satellite_position)
    );
    let _ = writeln!(w, "      <freejoint name=\"satellite\"/>");
    let _ = writeln!(w, "      {}", inertial(sat.mass, &sat.inertia));
    let body_r = (2.0 * sat.inertia[(0, 0)] / sat.mass).sqrt();
    let _ = writeln!(
        w,
        "      <geom name=\"satellite_body\" type=\"cylinder\" fromto=\"{} {}\" size=\"{}\" rgba=\"0.45 0.5 0.62 1\"/>",
        v3(&(ring.centre_body - normal * 0.05)),
        v3(&(ring.centre_body - normal * 2.0)),
        fmt(body_r)
    );
    for k in 0..RING_CAPSULES {
        let a0 = k as f64 * std::f64::consts::TAU / RING_CAPSULES as f64;
        let a1 = (k + 1) as f64 * std::f64::consts::TAU / RING_CAPSULES as f64;
        let p = |a: f64| ring.centre_body + (u * a.cos() + v * a.sin()) * ring.radius;
        let _ = writeln!(
            w,
            "      <geom name=\"ring_{k}\" fromto=\"{} {}\" size=\"{}\" conaffinity=\"2\" rgba=\"0.9 0.55 0.15 1\"/>",
            v3(&p(a0)),
            v3(&p(a1)),
            fmt(RING_TUBE)
        );
    }
    let _ = writeln!(w, "    </body>");
    // The bar: free, beam, v-guides (flanks from the apex to the mouth), wheel, palm sites.
    let bar = &scn.bar;
    let mouth = &scn.contact.mouth;
    let depth = mouth.depth();
    let _ = writeln!(
        w,
        "    <body name=\"bar\" pos=\"{}\">",
        v3(&state.bar_position)
    );
    let _ = writeln!(w, "      <freejoint name=\"bar\"/>");
    let _ = writeln!(w, "      {}", inertial(bar.mass, &bar.inertia));
    let beam = |apex: &Vector3<f64>| Vector3::new(apex.x - 0.03, apex.y, apex.z);
    let _ = writeln!(
        w,
        "      <geom name=\"beam\" fromto=\"{} {}\" size=\"0.025\" rgba=\"0.95 0.78 0.2 1\"/>",
        v3(&beam(&bar.guide_left_body)),
        v3(&beam(&bar.guide_right_body))
    );
    for (side, apex) in [
        ("left", bar.guide_left_body),
        ("right", bar.guide_right_body),
    ] {
        for (k, s) in [(0, -1.0), (1, 1.0)] {
            let tip = apex + Vector3::new(depth, 0.0, s * mouth.half_width);
            let _ = writeln!(
                w,
                "      <geom name=\"{side}_guide_{k}\" fromto=\"{} {}\" size=\"0.012\" contype=\"2\" friction=\"{} 0.005 0.0001\" rgba=\"0.85 0.25 0.2 1\"/>",
                v3(&apex),
                v3(&tip),
                fmt(scn.contact.mu)
            );
        }
        let _ = writeln!(
            w,
            "      <site name=\"{side}_guide_apex\" pos=\"{}\" size=\"0.015\"/>",
            v3(&apex)
        );
    }
    let wc = bar.wheel_centre_body;
    const WHEEL_CAPSULES: usize = 16;
    for k in 0..WHEEL_CAPSULES {
        let a0 = k as f64 * std::f64::consts::TAU / WHEEL_CAPSULES as f64;
        let a1 = (k + 1) as f64 * std::f64::consts::TAU / WHEEL_CAPSULES as f64;
        let p = |a: f64| wc + Vector3::new(0.0, a.sin(), a.cos()) * bar.wheel_radius;
        let _ = writeln!(
            w,
            "      <geom name=\"wheel_{k}\" fromto=\"{} {}\" size=\"0.01\" rgba=\"0.3 0.3 0.32 1\"/>",
            v3(&p(a0)),
            v3(&p(a1))
        );
    }
    for (side, pos, q) in [("left", lp_pos, lp_rot), ("right", rp_pos, rp_rot)] {
        let _ = writeln!(
            w,
            "      <site name=\"bar_{side}_palm\" pos=\"{}\" quat=\"{}\" size=\"0.015\"/>",
            v3(&pos),
            quat_wxyz(&q)
        );
    }
    let _ = writeln!(w, "    </body>");
    let _ = writeln!(w, "  </worldbody>");
    let _ = writeln!(w, "  <equality>");
    let _ = writeln!(
        w,
        "    <weld name=\"right_boot\" site1=\"right_boot\" site2=\"right_boot_anchor\"/>"
    );
    let _ = writeln!(
        w,
        "    <weld name=\"left_palm\" site1=\"left_palm\" site2=\"bar_left_palm\"/>"
    );
    let _ = writeln!(
        w,
        "    <weld name=\"right_palm\" site1=\"right_palm\" site2=\"bar_right_palm\"/>"
    );
    let _ = writeln!(w, "  </equality>");

    // Keyframe: hinge angles in file order (from the state, not the joints' initial angles), then
    // the satellite and the bar.
    let mut qpos: Vec<f64> = Vec::new();
    let mut map_joints = Vec::new();
    for (i, name) in joint_order.iter().enumerate() {
        let a = astronaut
            .angle_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| AstronautError::Spec(format!("MJCF joint `{name}` is not an angle")))?;
        qpos.push(state.angles[a]);
        map_joints.push(format!("\"{name}\": {{\"qpos\": {i}, \"qvel\": {i}}}"));
    }
    let mut qvel = vec![0.0; qpos.len()];
    let n_hinges = qpos.len();
    let identity = UnitQuaternion::identity();
    let mut free_entries = Vec::new();
    for (name, pos, vel, omega) in [
        (
            "satellite",
            state.satellite_position,
            state.satellite_velocity,
            state.satellite_omega_body,
        ),
        (
            "bar",
            state.bar_position,
            state.bar_velocity,
            Vector3::zeros(),
        ),
    ] {
        let c = identity.quaternion();
        let (iq, iv) = (qpos.len(), qvel.len());
        qpos.extend_from_slice(&[pos.x, pos.y, pos.z, c.w, c.i, c.j, c.k]);
        qvel.extend_from_slice(&[vel.x, vel.y, vel.z, omega.x, omega.y, omega.z]);
        free_entries.push(format!(
            "\"{name}\": {{\"qpos\": {iq}, \"qvel\": {iv}, \"qpos_layout\": [\"x\", \"y\", \"z\", \"qw\", \"qx\", \"qy\", \"qz\"], \"qvel_layout\": [\"vx_world\", \"vy_world\", \"vz_world\", \"wx_body\", \"wy_body\", \"wz_body\"]}}"
        ));
    }
    let list = |x: &[f64]| x.iter().map(|v| fmt(*v)).collect::<Vec<_>>().join(" ");
    let _ = writeln!(w, "  <keyframe>");
    let _ = writeln!(
        w,
        "    <key name=\"initial\" qpos=\"{}\" qvel=\"{}\"/>",
        list(&qpos),
        list(&qvel)
    );
    let _ = writeln!(w, "  </keyframe>");
    let _ = writeln!(w, "</mujoco>");

    let angle_order: Vec<String> = astronaut
        .angle_names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect();
    let joint_map = format!(
        "{{\n  \"model\": \"sts49_capture_scene\",\n  \"nq\": {},\n  \"nv\": {},\n  \"hinges\": {n_hinges},\n  \"joints\": {{\n    {}\n  }},\n  \"free_joints\": {{\n    {}\n  }},\n  \"angle_order\": [{}],\n  \"welds\": [\"right_boot\", \"left_palm\", \"right_palm\"]\n}}\n",
        qpos.len(),
        qvel.len(),
        map_joints.join(",\n    "),
        free_entries.join(",\n    "),
        angle_order.join(", ")
    );
    Ok(SceneMjcf {
        xml: out,
        joint_map,
    })
}
