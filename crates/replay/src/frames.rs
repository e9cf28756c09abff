//! The moving part of a replay: a recorded [`Trajectory`] decimated to at most [`MAX_FRAMES`] frames,
//! each with the world pose of every drawn body (segments by the astronaut's forward kinematics),
//! the contact and hand-force arrows and the overlay's scalars.

use std::fmt::Write as _;

use astronaut::{Astronaut, BallJoints};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{Transform, Workspace};
use nalgebra::{DVector, Rotation3, UnitQuaternion, Vector3};
use scenario::Scenario;
use task_physics::Trajectory;

use crate::ReplayError;

/// Most frames embedded per run. About 1 kB of text per frame (15 poses, 4 arrows, 6 scalars at the
/// rounding below), so one run embeds at most about 1 MB and a two-run overlay about 2 MB.
pub const MAX_FRAMES: usize = 1000;
/// Decimals of positions (m): 0.1 mm.
const POS_DECIMALS: usize = 4;
/// Decimals of quaternion components: 1e-5, an angle error below 2e-5 rad.
const QUAT_DECIMALS: usize = 5;
/// Decimals of forces (N): 1 mN.
const FORCE_DECIMALS: usize = 3;

/// Names of the moving bodies in the order of each frame's poses: the scenario's segments, the
/// right foot, the bar, the satellite.
pub fn moving_body_names(scn: &Scenario) -> Vec<String> {
    let mut names: Vec<String> = scn
        .astronaut
        .segments
        .iter()
        .map(|s| s.name.clone())
        .collect();
    names.extend(["r_foot", "bar", "satellite"].map(String::from));
    names
}

/// One run's frames, already written as the JSON object the page reads.
#[derive(Clone, Debug)]
pub struct RunFrames {
    /// Label shown in the overlay.
    pub label: String,
    /// Samples in the recorded trajectory.
    pub n_samples: usize,
    /// Every `stride`-th sample is kept (and the last one).
    pub stride: usize,
    /// Times of the kept frames, s.
    pub t: Vec<f64>,
    /// Whether the trajectory carried joint angles (otherwise the astronaut is drawn in its initial
    /// posture).
    pub has_posture: bool,
    /// The JSON object of this run.
    pub json: String,
}

fn push_num(out: &mut String, x: f64, decimals: usize) {
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    out.push_str(if s == "-0" { "0" } else { &s });
}

fn push_list(out: &mut String, xs: &[f64], decimals: usize) {
    out.push('[');
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        push_num(out, *x, decimals);
    }
    out.push(']');
}

fn push_pose(out: &mut Vec<f64>, p: &Vector3<f64>, q: &UnitQuaternion<f64>) {
    let c = q.quaternion();
    // The page's quaternion order is (x, y, z, w), with w >= 0 so rounding never flips a sign.
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    out.extend_from_slice(&[p.x, p.y, p.z, s * c.i, s * c.j, s * c.k, s * c.w]);
}

fn quat_of(t: &Transform) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(t.rotation))
}

/// The indices kept by decimation: every `stride`-th sample and the last one.
pub fn kept_indices(n: usize) -> (usize, Vec<usize>) {
    let stride = n.div_ceil(MAX_FRAMES).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    (stride, idx)
}

/// Frames of one run on `scn`'s astronaut.
pub fn run_frames(
    label: &str,
    scn: &Scenario,
    traj: &Trajectory,
) -> Result<RunFrames, ReplayError> {
    let n = traj.samples.len();
    if n == 0 {
        return Err(ReplayError::Empty {
            label: label.into(),
        });
    }
    let astro = Astronaut::from_scenario(scn, BallJoints::Quaternion, false)?;
    let has_posture = traj.samples.iter().all(|s| s.q.len() == astro.n_angles());
    if has_posture && traj.dof_names != astro.angle_names {
        return Err(ReplayError::DofNames {
            label: label.into(),
            expected: astro.angle_names.join(","),
            found: traj.dof_names.join(","),
        });
    }
    let mut ws = Workspace::new(&astro.model);
    let mut segs = Vec::new();
    for seg in &scn.astronaut.segments {
        let b = astro.segment_body(&seg.name)?;
        let bfs = astro
            .body_from_segment
            .iter()
            .find(|(n, _)| n == &seg.name)
            .map(|(_, t)| *t)
            .unwrap_or_default();
        segs.push((b, bfs));
    }
    let foot = astro.model.body_index("r_foot")?;
    let initial = astro.initial_angles();
    let (stride, kept) = kept_indices(n);

    let mut t = Vec::with_capacity(kept.len());
    let mut pose = String::new();
    let mut arrows = String::new();
    let mut contact = String::new();
    let mut f_n = String::new();
    let mut e = String::new();
    let mut f_hn = String::new();
    let mut flat: Vec<f64> = Vec::new();
    for (k, &i) in kept.iter().enumerate() {
        let s = &traj.samples[i];
        let angles = if has_posture {
            DVector::from_column_slice(&s.q)
        } else {
            initial.clone()
        };
        let check = |what: &str, xs: &[f64]| -> Result<(), ReplayError> {
            if xs.iter().all(|x| x.is_finite()) {
                Ok(())
            } else {
                Err(ReplayError::NonFinite {
                    label: label.into(),
                    t: s.t,
                    what: what.into(),
                })
            }
        };
        check("t", &[s.t])?;
        check("joint angles", angles.as_slice())?;
        let q = astro.q_from_angles(&angles);
        forward_kinematics(&astro.model, &mut ws, &q);
        flat.clear();
        for (b, bfs) in &segs {
            let w = ws.world_from_body[*b].compose(bfs);
            push_pose(&mut flat, &w.translation, &quat_of(&w));
        }
        let wf = ws.world_from_body[foot];
        push_pose(&mut flat, &wf.translation, &quat_of(&wf));
        push_pose(&mut flat, &s.bar.position, &s.bar.orientation);
        push_pose(&mut flat, &s.satellite.position, &s.satellite.orientation);
        check("body poses", &flat)?;
        let sep = if k > 0 { "," } else { "" };
        pose.push_str(sep);
        pose.push('[');
        for (j, x) in flat.iter().enumerate() {
            if j > 0 {
                pose.push(',');
            }
            // Every pose is 3 position then 4 quaternion entries.
            push_num(
                &mut pose,
                *x,
                if j % 7 < 3 {
                    POS_DECIMALS
                } else {
                    QUAT_DECIMALS
                },
            );
        }
        pose.push(']');

        let lp = frame_placement(&astro.model, &ws, astro.frames.left_palm).translation;
        let rp = frame_placement(&astro.model, &ws, astro.frames.right_palm).translation;
        let h = &s.hand;
        let hl = h.push * 0.5 + h.left;
        let hr = h.push * 0.5 + h.right;
        let c = &s.contact;
        let arrow_list: [(&Vector3<f64>, &Vector3<f64>); 4] = [
            (&c[0].point, &c[0].force),
            (&c[1].point, &c[1].force),
            (&lp, &hl),
            (&rp, &hr),
        ];
        arrows.push_str(sep);
        arrows.push('[');
        for (j, (p, f)) in arrow_list.iter().enumerate() {
            let xs = [p.x, p.y, p.z, f.x, f.y, f.z];
            check("force arrows", &xs)?;
            if j > 0 {
                arrows.push(',');
            }
            for (m, x) in xs.iter().enumerate() {
                if m > 0 {
                    arrows.push(',');
                }
                push_num(
                    &mut arrows,
                    *x,
                    if m < 3 { POS_DECIMALS } else { FORCE_DECIMALS },
                );
            }
        }
        arrows.push(']');
        let _ = write!(
            contact,
            "{sep}[{},{}]",
            u8::from(c[0].in_contact),
            u8::from(c[1].in_contact)
        );
        check("overlay scalars", &[c[0].f_n, c[1].f_n, h.e, h.f_n])?;
        f_n.push_str(sep);
        push_list(&mut f_n, &[c[0].f_n, c[1].f_n], FORCE_DECIMALS);
        e.push_str(sep);
        push_num(&mut e, h.e, POS_DECIMALS);
        f_hn.push_str(sep);
        push_num(&mut f_hn, h.f_n, FORCE_DECIMALS);
        t.push(s.t);
    }
    let mut json = String::new();
    let label_json = serde_json::to_string(label).unwrap_or_else(|_| "\"run\"".into());
    let _ = write!(
        json,
        "{{\"label\":{label_json},\"n_samples\":{n},\"stride\":{stride},\"has_posture\":{has_posture},\"t\":"
    );
    // Times keep 6 decimals (1 microsecond): the output interval is 10 ms.
    push_list(&mut json, &t, 6);
    let _ = write!(
        json,
        ",\"pose\":[{pose}],\"arrows\":[{arrows}],\"contact\":[{contact}],\"f_n\":[{f_n}],\"e\":[{e}],\"f_hn\":[{f_hn}]}}"
    );
    Ok(RunFrames {
        label: label.into(),
        n_samples: n,
        stride,
        t,
        has_posture,
        json,
    })
}

/// What the drawing of the right foot needs from the model's `r_foot` body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootInertia {
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the foot frame (at the ankle centre), m.
    pub com: Vector3<f64>,
    /// Moment about the foot's long axis (x, heel to toe), kg m^2.
    pub i_long: f64,
}

/// The right ankle centre at t = 0 (world, m) and the right foot's inertia, from the astronaut
/// model's `r_foot` body.
pub fn right_foot_at_start(scn: &Scenario) -> Result<(Vector3<f64>, FootInertia), ReplayError> {
    let astro = Astronaut::from_scenario(scn, BallJoints::Quaternion, false)?;
    let mut ws = Workspace::new(&astro.model);
    let q = astro.q_from_angles(&astro.initial_angles());
    forward_kinematics(&astro.model, &mut ws, &q);
    let foot = astro.model.body_index("r_foot")?;
    let inertia = &astro.model.bodies[foot].inertia;
    Ok((
        ws.world_from_body[foot].translation,
        FootInertia {
            mass: inertia.mass,
            com: inertia.com,
            i_long: inertia.inertia_com[(0, 0)],
        },
    ))
}
