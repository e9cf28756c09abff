//! The scenario's astronaut (and optionally the satellite and bar) as an [`AstronautSpec`]: the only
//! place that reads `scenario` types.

use crate::error::AstronautError;
use crate::tree::{
    AnatomicalJointKind, Astronaut, AstronautSpec, BallJoints, FreeBodySpec, JointSpec, SegmentSpec,
};
use multibody::SpatialInertia;
use nalgebra::Vector3;

/// The anatomical description of the scenario's astronaut; with `free_bodies`, also the satellite and the
/// capture bar (each with its body frame at its centre of mass: satellite principal axes, bar frame of
/// `docs/model.md`).
pub fn spec_from_scenario(scn: &scenario::Scenario, free_bodies: bool) -> AstronautSpec {
    let a = &scn.astronaut;
    let segments = a
        .segments
        .iter()
        .map(|s| SegmentSpec {
            name: s.name.clone(),
            mass: s.mass,
            com: s.com,
            inertia: s.inertia,
        })
        .collect();
    let joints = a
        .joints
        .iter()
        .map(|j| JointSpec {
            name: j.name.clone(),
            kind: match j.kind {
                scenario::JointKind::Ball => AnatomicalJointKind::Ball,
                scenario::JointKind::Hinge => AnatomicalJointKind::Hinge,
            },
            proximal: Some(j.parent.clone()),
            distal: (j.child != scenario::GROUND).then(|| j.child.clone()),
            origin_in_proximal: j.origin_in_parent,
            initial: j.initial.clone(),
            readback: j.ball_readback(),
        })
        .collect();
    let palms = vec![
        ("l_hand".to_string(), a.palm_in_hand),
        ("r_hand".to_string(), a.palm_in_hand),
    ];
    let free_bodies = if free_bodies {
        vec![
            FreeBodySpec {
                name: "satellite".into(),
                inertia: SpatialInertia::new(
                    scn.satellite.mass,
                    Vector3::zeros(),
                    scn.satellite.inertia,
                ),
            },
            FreeBodySpec {
                name: "bar".into(),
                inertia: SpatialInertia::new(scn.bar.mass, Vector3::zeros(), scn.bar.inertia),
            },
        ]
    } else {
        Vec::new()
    };
    AstronautSpec {
        segments,
        joints,
        palms,
        free_bodies,
        right_foot_inertia: SpatialInertia::new(
            a.right_foot.mass,
            a.right_foot.com,
            a.right_foot.inertia,
        ),
    }
}

impl Astronaut {
    /// The scenario's astronaut (31 dof), plus the satellite and bar as free bodies when `free_bodies`
    /// (43 dof).
    pub fn from_scenario(
        scn: &scenario::Scenario,
        ball_joints: BallJoints,
        free_bodies: bool,
    ) -> Result<Astronaut, AstronautError> {
        Astronaut::build(&spec_from_scenario(scn, free_bodies), ball_joints)
    }
}
