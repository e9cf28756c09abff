//! Export of the astronaut as MuJoCo MJCF: the same tree (rooted at the left ankle), each ball joint as
//! three hinges in roll-yaw-pitch order, so MuJoCo users can load it and check our dynamics.
//!
//! MuJoCo applies the joints of one body in the order they are listed, each about its axis in the
//! body's local frame, so hinges `x, y, z` give `Rx(roll) Ry(yaw) Rz(pitch)`, the convention of `docs/model.md`. On
//! the left leg the tree runs distal to proximal: the hinges are listed pitch, yaw, roll about `-z, -y,
//! -x`, so each MuJoCo joint angle is still the anatomical angle. Units: m, kg, rad. Gravity is zero
//! (orbit). Geoms are visual capsules only (no contacts, no mass: `inertiafromgeom="false"`).

use crate::error::AstronautError;
use crate::tree::{AnatomicalJointKind, Astronaut, AstronautJoint, BallJoints};
use std::fmt::Write;

/// Write the astronaut's MJCF. `astronaut` must be built with quaternion balls and without free bodies
/// (one model body per segment); the keyframe `initial` holds the initial posture.
pub fn astronaut_mjcf(astronaut: &Astronaut) -> Result<String, AstronautError> {
    if astronaut.ball_joints != BallJoints::Quaternion || !astronaut.free_bodies.is_empty() {
        return Err(AstronautError::Spec(
            "MJCF export needs the quaternion astronaut without free bodies".into(),
        ));
    }
    let m = &astronaut.model;
    let n = m.n_bodies();
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 1..n {
        children[m.bodies[i].parent].push(i);
    }
    let mut out = String::new();
    let w = &mut out;
    // `write!` into a String cannot fail.
    let _ = writeln!(
        w,
        "<!-- STS-49 astronaut (eva-sandbox `sandbox export mjcf`): tree rooted at the left ankle,"
    );
    let _ = writeln!(
        w,
        "     world = left boot frame (x toward the satellite, y up, z right); ball joints as"
    );
    let _ = writeln!(w, "     three hinges roll-yaw-pitch (R = Rx Ry Rz), anatomical angles (distal rel. proximal). -->");
    let _ = writeln!(w, "<mujoco model=\"sts49_astronaut\">");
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
            &|_, _| String::new(),
        )?;
    }
    let _ = writeln!(w, "  </worldbody>");
    let _ = writeln!(w, "  <keyframe>");
    let q: Vec<String> = qpos0.iter().map(|x| fmt(*x)).collect();
    let _ = writeln!(w, "    <key name=\"initial\" qpos=\"{}\"/>", q.join(" "));
    let _ = writeln!(w, "  </keyframe>");
    let _ = writeln!(w, "</mujoco>");
    Ok(out)
}

pub(crate) fn fmt(x: f64) -> String {
    // Shortest round-trip representation: the file reproduces our f64 values exactly.
    let s = format!("{x:?}");
    if s == "-0.0" {
        "0".into()
    } else {
        s
    }
}

pub(crate) fn v3(v: &nalgebra::Vector3<f64>) -> String {
    format!("{} {} {}", fmt(v.x), fmt(v.y), fmt(v.z))
}

/// Writes body `i` and its subtree. `joint_attrs(joint, k)` gives extra attributes of the hinge of
/// the joint's anatomical dof `k` (empty for the bare astronaut); `joint_order` receives the MJCF
/// joint names in file order and `qpos0` their initial angles.
#[allow(clippy::too_many_arguments)]
pub(crate) fn write_body(
    a: &Astronaut,
    children: &[Vec<usize>],
    i: usize,
    depth: usize,
    w: &mut String,
    joint_order: &mut Vec<String>,
    qpos0: &mut Vec<f64>,
    joint_attrs: &dyn Fn(&AstronautJoint, usize) -> String,
) -> Result<(), AstronautError> {
    let m = &a.model;
    let b = &m.bodies[i];
    let pad = "  ".repeat(depth);
    let _ = writeln!(
        w,
        "{pad}<body name=\"{}\" pos=\"{}\">",
        b.name,
        v3(&b.parent_from_joint.translation)
    );
    let j = a.joints.iter().find(|j| j.bodies[0] == i).ok_or_else(|| {
        AstronautError::Spec(format!("body `{}` has no anatomical joint", b.name))
    })?;
    let sign = if j.inverted { -1.0 } else { 1.0 };
    let dofs: Vec<(&str, [f64; 3], usize)> = match j.kind {
        AnatomicalJointKind::Hinge => vec![("pitch", [0.0, 0.0, 1.0], 0)],
        AnatomicalJointKind::Ball => {
            let d = vec![
                ("roll", [1.0, 0.0, 0.0], 0),
                ("yaw", [0.0, 1.0, 0.0], 1),
                ("pitch", [0.0, 0.0, 1.0], 2),
            ];
            if j.inverted {
                d.into_iter().rev().collect()
            } else {
                d
            }
        }
    };
    for (label, axis, k) in dofs {
        let name = format!("{}.{label}", j.name);
        let _ = writeln!(
            w,
            "{pad}  <joint name=\"{name}\" type=\"hinge\" pos=\"0 0 0\" axis=\"{} {} {}\"{}/>",
            fmt(axis[0] * sign),
            fmt(axis[1] * sign),
            fmt(axis[2] * sign),
            joint_attrs(j, k)
        );
        joint_order.push(name);
        qpos0.push(j.initial[k]);
    }
    let inr = &b.inertia;
    let ic = &inr.inertia_com;
    if ic[(0, 1)] == 0.0 && ic[(0, 2)] == 0.0 && ic[(1, 2)] == 0.0 {
        // Diagonal: written as such, so MuJoCo skips the eigen-decomposition. The forearm (0.009, 0.001,
        // 0.010) sits on the triangle inequality, but in f64 0.009 + 0.001 < 0.010 by 2e-18, which
        // MuJoCo's strict check rejects: clamp each moment to the f64 sum of the other two (a relative
        // change of 2e-16).
        let mut d = [ic[(0, 0)], ic[(1, 1)], ic[(2, 2)]];
        for k in 0..3 {
            let sum = d[(k + 1) % 3] + d[(k + 2) % 3];
            if d[k] > sum && d[k] - sum <= 1e-12 * d[k] {
                d[k] = sum;
            }
        }
        let _ = writeln!(
            w,
            "{pad}  <inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
            v3(&inr.com),
            fmt(inr.mass),
            fmt(d[0]),
            fmt(d[1]),
            fmt(d[2])
        );
    } else {
        let _ = writeln!(
            w,
            "{pad}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>",
            v3(&inr.com),
            fmt(inr.mass),
            fmt(ic[(0, 0)]),
            fmt(ic[(1, 1)]),
            fmt(ic[(2, 2)]),
            fmt(ic[(0, 1)]),
            fmt(ic[(0, 2)]),
            fmt(ic[(1, 2)])
        );
    }
    // Visual capsules from the joint centre to each child joint centre.
    for &c in &children[i] {
        let p = m.bodies[c].parent_from_joint.translation;
        if p.norm() > 1e-9 {
            let _ = writeln!(w, "{pad}  <geom fromto=\"0 0 0 {}\"/>", v3(&p));
        }
    }
    for f in &m.frames {
        if f.body == i {
            let _ = writeln!(
                w,
                "{pad}  <site name=\"{}\" pos=\"{}\" size=\"0.02\"/>",
                f.name,
                v3(&f.body_from_frame.translation)
            );
            if f.name.ends_with("_palm") {
                let _ = writeln!(
                    w,
                    "{pad}  <geom fromto=\"0 0 0 {}\"/>",
                    v3(&f.body_from_frame.translation)
                );
            }
        }
    }
    for &c in &children[i] {
        write_body(
            a,
            children,
            c,
            depth + 1,
            w,
            joint_order,
            qpos0,
            joint_attrs,
        )?;
    }
    let _ = writeln!(w, "{pad}</body>");
    Ok(())
}
