//! The STS-49 figures: the paper's Fig. 2 (bar X translation, roll/yaw/pitch) and Fig. 3 (shoulder,
//! elbow, wrist pitch), contact forces per side, hand forces and joint torques.

use std::path::Path;

use anyhow::Result;
use engines::ExtraSeries;
use report::RunSeries;

use crate::plots::{render, Figure, Panel, Series};

fn line(label: &str, x: &[f64], y: Vec<f64>) -> Series {
    Series {
        label: label.into(),
        x: x.to_vec(),
        y,
    }
}

/// The `published.json` entries of the paper's settled Fig. 3 angles, with their plot labels.
const SETTLED: [(&str, &str); 3] = [
    ("paper: shoulder", "shoulder Z-axis rotation, settled"),
    ("paper: elbow", "elbow Z-axis rotation, settled"),
    ("paper: wrist", "wrist Z-axis rotation, settled"),
];

/// Writes every figure into `dir` as SVG and PNG; Fig. 3 shows the paper's settled angles from
/// `published`.
pub fn write_all(
    r: &RunSeries,
    extra: &ExtraSeries,
    published: &report::Published,
    dir: &Path,
) -> Result<()> {
    let t = &r.t;
    let title = |what: &str| {
        format!(
            "STS-49 {what} ({} engine, {} coupling)",
            r.engine, r.coupling
        )
    };
    let x0 = r.bar_position.first().map_or(0.0, |p| p[0]);
    let fig2 = Figure {
        stem: "fig2_bar_motion".into(),
        title: title("capture bar motion, cf. paper Fig. 2"),
        x_label: "time (s)".into(),
        panels: vec![
            Panel {
                title: "bar CoM X translation from start".into(),
                y_label: "X (m)".into(),
                series: vec![line(
                    "X",
                    t,
                    r.bar_position.iter().map(|p| p[0] - x0).collect(),
                )],
            },
            Panel {
                title: "bar rotation from start, R = Rx(roll) Ry(yaw) Rz(pitch)".into(),
                y_label: "angle (deg)".into(),
                series: ["roll", "yaw", "pitch"]
                    .iter()
                    .enumerate()
                    .map(|(k, n)| line(n, t, r.bar_ryp.iter().map(|a| a[k].to_degrees()).collect()))
                    .collect(),
            },
        ],
    };
    render(&fig2, dir)?;

    if !r.joint_angles.is_empty() {
        let col = |name: &str| -> Option<Vec<f64>> {
            let k = r.joint_dof_names.iter().position(|d| d == name)?;
            Some(
                r.joint_angles
                    .iter()
                    .map(|row| row[k].to_degrees())
                    .collect(),
            )
        };
        let mut series = Vec::new();
        for (label, dof) in [
            ("shoulder (L)", "l_shoulder.pitch"),
            ("elbow (L)", "l_elbow.pitch"),
            ("wrist (L)", "l_wrist.pitch"),
            ("shoulder (R)", "r_shoulder.pitch"),
            ("elbow (R)", "r_elbow.pitch"),
            ("wrist (R)", "r_wrist.pitch"),
        ] {
            if let Some(y) = col(dof) {
                series.push(line(label, t, y));
            }
        }
        // The paper's settled values (Results: "stabilize around 80, 10, and -10 deg", in
        // published.json), as flat lines over the last second for comparison.
        if let (Some(&t0), Some(&t1)) = (t.first(), t.last()) {
            let from = (t1 - 1.0).max(t0);
            for (label, quantity) in SETTLED {
                let deg = published.number(quantity)?;
                series.push(line(&format!("{label} {deg}"), &[from, t1], vec![deg, deg]));
            }
        }
        let fig3 = Figure {
            stem: "fig3_joint_angles".into(),
            title: title("arm joint pitch (Z) angles, cf. paper Fig. 3"),
            x_label: "time (s)".into(),
            panels: vec![Panel {
                title: "pitch angles".into(),
                y_label: "angle (deg)".into(),
                series,
            }],
        };
        render(&fig3, dir)?;
    }

    let contact = Figure {
        stem: "contact_forces".into(),
        title: title("v-guide contact forces"),
        x_label: "time (s)".into(),
        panels: vec![
            Panel {
                title: "left v-guide".into(),
                y_label: "force (N)".into(),
                series: vec![
                    line("normal F_n", t, r.normal_left.clone()),
                    line("radial F_r", t, extra.radial_left.clone()),
                    line("friction |F_t|", t, extra.friction_left.clone()),
                ],
            },
            Panel {
                title: "right v-guide".into(),
                y_label: "force (N)".into(),
                series: vec![
                    line("normal F_n", t, r.normal_right.clone()),
                    line("radial F_r", t, extra.radial_right.clone()),
                    line("friction |F_t|", t, extra.friction_right.clone()),
                ],
            },
        ],
    };
    render(&contact, dir)?;

    let mut e_series = vec![
        line(
            "e (ODE, fixed shoulder midpoint)",
            t,
            r.arm_extension.clone(),
        ),
        line("reach R", t, vec![r.reach; t.len()]),
    ];
    if extra.e_ik.iter().any(|v| v.is_finite()) {
        e_series.push(line("e (IK posture)", t, extra.e_ik.clone()));
    }
    let hand = Figure {
        stem: "hand_forces".into(),
        title: title("hand forces (eqs. 4-5) and arm extension"),
        x_label: "time (s)".into(),
        panels: vec![
            Panel {
                title: "hand forces on the bar".into(),
                y_label: "force (N)".into(),
                series: {
                    let mut v = vec![line(
                        "normal push F_Hn (commanded)",
                        t,
                        r.hand_normal.clone(),
                    )];
                    if !extra.hand_received_normal.is_empty() {
                        v.push(line(
                            "normal force received by the bar",
                            t,
                            extra.hand_received_normal.clone(),
                        ));
                    }
                    v.extend([
                        line(
                            "tangential, left |F_HtL|",
                            t,
                            extra.hand_tangential_left.clone(),
                        ),
                        line(
                            "tangential, right |F_HtR|",
                            t,
                            extra.hand_tangential_right.clone(),
                        ),
                    ]);
                    v
                },
            },
            Panel {
                title: "arm extension".into(),
                y_label: "e (m)".into(),
                series: e_series,
            },
        ],
    };
    render(&hand, dir)?;

    if !r.torques.is_empty() {
        let groups: [(&str, &[&str]); 3] = [
            (
                "legs",
                &["l_ankle", "l_knee", "l_hip", "r_ankle", "r_knee", "r_hip"],
            ),
            (
                "sacroiliac and left arm",
                &["sacroiliac", "l_shoulder", "l_elbow", "l_wrist"],
            ),
            ("right arm", &["r_shoulder", "r_elbow", "r_wrist"]),
        ];
        let panels = groups
            .iter()
            .map(|(title, joints)| Panel {
                title: (*title).into(),
                y_label: "torque (N m)".into(),
                series: {
                    let mut cols: Vec<(f64, usize)> = r
                        .torque_dof_names
                        .iter()
                        .enumerate()
                        .filter(|(_, n)| joints.iter().any(|j| n.starts_with(j)))
                        .map(|(k, _)| {
                            (
                                r.torques.iter().map(|row| row[k].abs()).fold(0.0, f64::max),
                                k,
                            )
                        })
                        .collect();
                    cols.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
                    cols.truncate(6);
                    cols.sort_by_key(|c| c.1);
                    cols.iter()
                        .map(|&(_, k)| {
                            line(
                                &r.torque_dof_names[k],
                                t,
                                r.torques.iter().map(|row| row[k]).collect(),
                            )
                        })
                        .collect()
                },
            })
            .collect();
        let fig = Figure {
            stem: "joint_torques".into(),
            title: title("joint torques, inverse dynamics (6 largest peaks per panel)"),
            x_label: "time (s)".into(),
            panels,
        };
        render(&fig, dir)?;
    }
    Ok(())
}
