//! The joints the summary reports by role (left leg, left shoulder, upper body, Fig. 3 angles),
//! named from the scenario's joint list.
//!
//! Roles follow the model's topology, not spellings: the left ankle is the left joint anchored to
//! the ground (the foot restraint), the knee and hip follow it up the leg, the sacroiliac joins the
//! pelvis (the hip's parent) to the torso, and the upper body is the sacroiliac with every joint
//! distal of the torso. Shoulder, elbow and wrist follow each other down the arm from the torso.

use serde::{Deserialize, Serialize};

/// Joint and dof names by role. Dof names are `joint.dof` (`l_shoulder.pitch`); the Fig. 3 angles
/// are the pitch (flexion, about z) of shoulder, elbow and wrist. A role missing from the model is
/// an empty name and matches no dof.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointGroups {
    /// Left ankle, knee, hip and shoulder joint names.
    pub left_ankle: String,
    pub left_knee: String,
    pub left_hip: String,
    pub left_shoulder: String,
    /// The sacroiliac and every joint distal of the torso, in model order.
    pub upper_body: Vec<String>,
    /// The lower body and torso: the sacroiliac and every joint that is not distal of the torso
    /// (ankles, knees, hips), in model order.
    pub lower_body: Vec<String>,
    /// Fig. 3 dof per side (left, right): shoulder, elbow and wrist pitch.
    pub shoulder_pitch: [String; 2],
    pub elbow_pitch: [String; 2],
    pub wrist_pitch: [String; 2],
}

impl JointGroups {
    /// The roles in the scenario's astronaut.
    pub fn from_astronaut(astronaut: &scenario::Astronaut) -> Self {
        use scenario::{Side, GROUND};
        let joints = &astronaut.joints;
        let name = |j: Option<&scenario::Joint>| j.map(|j| j.name.clone()).unwrap_or_default();
        let child_of = |parent: &str| -> Option<&scenario::Joint> {
            joints.iter().find(|j| j.parent == parent)
        };
        let with_child =
            |child: &str| -> Option<&scenario::Joint> { joints.iter().find(|j| j.child == child) };
        let ankle = joints
            .iter()
            .find(|j| j.side == Side::Left && j.child == GROUND);
        let knee = ankle.and_then(|a| with_child(&a.parent));
        let hip = knee.and_then(|k| with_child(&k.parent));
        let sacroiliac = hip.and_then(|h| {
            joints
                .iter()
                .find(|j| j.parent == h.parent && j.side == Side::Centre)
        });
        // Segments distal of the torso: grown along parent -> child from the sacroiliac's child.
        let mut upper_segments: Vec<&str> =
            sacroiliac.map(|s| s.child.as_str()).into_iter().collect();
        let mut grew = true;
        while grew {
            grew = false;
            for j in joints {
                if upper_segments.contains(&j.parent.as_str())
                    && !upper_segments.contains(&j.child.as_str())
                {
                    upper_segments.push(&j.child);
                    grew = true;
                }
            }
        }
        let upper_body = joints
            .iter()
            .filter(|j| {
                Some(j.name.as_str()) == sacroiliac.map(|s| s.name.as_str())
                    || upper_segments.contains(&j.parent.as_str())
            })
            .map(|j| j.name.clone())
            .collect();
        let lower_body = joints
            .iter()
            .filter(|j| {
                Some(j.name.as_str()) == sacroiliac.map(|s| s.name.as_str())
                    || !upper_segments.contains(&j.parent.as_str())
            })
            .map(|j| j.name.clone())
            .collect();
        let torso = sacroiliac.map(|s| s.child.as_str()).unwrap_or_default();
        let arm = |side: Side| {
            let shoulder = joints.iter().find(|j| j.side == side && j.parent == torso);
            let elbow = shoulder.and_then(|s| child_of(&s.child));
            let wrist = elbow.and_then(|e| child_of(&e.child));
            [shoulder, elbow, wrist]
        };
        let (l, r) = (arm(Side::Left), arm(Side::Right));
        let pitch = |j: Option<&scenario::Joint>| {
            j.map(|j| format!("{}.pitch", j.name)).unwrap_or_default()
        };
        JointGroups {
            left_ankle: name(ankle),
            left_knee: name(knee),
            left_hip: name(hip),
            left_shoulder: name(l[0]),
            upper_body,
            lower_body,
            shoulder_pitch: [pitch(l[0]), pitch(r[0])],
            elbow_pitch: [pitch(l[1]), pitch(r[1])],
            wrist_pitch: [pitch(l[2]), pitch(r[2])],
        }
    }

    /// Whether `dof` (`joint.dof`) belongs to the joint named `joint`.
    pub fn is_dof_of(dof: &str, joint: &str) -> bool {
        !joint.is_empty() && dof.split('.').next() == Some(joint)
    }

    /// The six Fig. 3 dof names.
    pub fn fig3_dofs(&self) -> impl Iterator<Item = &str> {
        self.shoulder_pitch
            .iter()
            .chain(&self.elbow_pitch)
            .chain(&self.wrist_pitch)
            .map(String::as_str)
            .filter(|d| !d.is_empty())
    }
}

#[cfg(test)]
mod tests;
