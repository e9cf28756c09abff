//! Initial placement of the astronaut, bar and satellite (docs/model.md, "Initial state", "The
//! astronaut").
//!
//! 1. The posture is Table 1's initial angles (the scenario's `initial`), left ankle at the origin.
//! 2. The bar is parallel to the world, its wheel centre at the palms' midpoint.
//! 3. The palm targets are the rim points `wheel centre -/+ r_w` along bar z with the palm
//!    orientations of the initial posture; the right boot target is its initial placement. A first
//!    posture solve moves the body onto the palm targets (the same rule as the reference solver).
//! 4. The satellite is parallel to the world, its spin axis through the wheel centre, its ring
//!    plane `gap` beyond the v-guide apexes, spinning at `spin_rate` about +X.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use scenario::{Scenario, Side};

use crate::astronaut::Rig;
use crate::error::EngineError;
use crate::ik::{ClosureFrame, FrameTarget, PostureSolver, PostureState};
use crate::task::BodyMotion;

/// Everything the two couplings start from.
#[derive(Clone, Debug)]
pub struct InitialState {
    /// Bar motion at t = 0.
    pub bar: BodyMotion,
    /// Satellite motion at t = 0.
    pub satellite: BodyMotion,
    /// Right boot clamp (world pose of the right-foot frame).
    pub right_foot: Isometry3<f64>,
    /// Palm frames in the bar frame (left, right): the welds.
    pub bar_from_palm: [Isometry3<f64>; 2],
    /// Palm frame in the hand frame (the mid-palm point, hand orientation).
    pub hand_from_palm: Isometry3<f64>,
    /// Posture at t = 0 after the first solve onto the palm targets.
    pub posture: PostureState,
}

/// The three closure frames of a rig: right boot, left palm, right palm.
pub fn closure_frames(scenario: &Scenario, rig: &Rig) -> Result<[ClosureFrame; 3], EngineError> {
    let a = &scenario.astronaut;
    let seg = |n: &str| {
        a.segment_index(n)
            .map(|i| rig.segments[i])
            .ok_or_else(|| EngineError::Model(format!("no segment `{n}`")))
    };
    let palm = Isometry3::from_parts(
        Translation3::from(a.palm_in_hand),
        UnitQuaternion::identity(),
    );
    Ok([
        ClosureFrame {
            body: rig.right_foot,
            body_from_frame: Isometry3::identity(),
        },
        ClosureFrame {
            body: seg("l_hand")?,
            body_from_frame: palm,
        },
        ClosureFrame {
            body: seg("r_hand")?,
            body_from_frame: palm,
        },
    ])
}

/// Targets of the closure frames for a bar motion (right boot fixed).
pub fn targets(
    init_foot: &Isometry3<f64>,
    bar_from_palm: &[Isometry3<f64>; 2],
    bar: &BodyMotion,
    bar_acc: &Vector3<f64>,
    bar_alpha: &Vector3<f64>,
) -> [FrameTarget; 3] {
    let foot = FrameTarget {
        pose: *init_foot,
        omega: Vector3::zeros(),
        velocity: Vector3::zeros(),
        alpha: Vector3::zeros(),
        acceleration: Vector3::zeros(),
    };
    let palm = |i: usize| {
        let pose = bar.pose * bar_from_palm[i];
        let r = pose.translation.vector - bar.pose.translation.vector;
        let w = bar.omega;
        FrameTarget {
            pose,
            omega: w,
            velocity: bar.velocity + w.cross(&r),
            alpha: *bar_alpha,
            acceleration: bar_acc + bar_alpha.cross(&r) + w.cross(&w.cross(&r)),
        }
    };
    [foot, palm(0), palm(1)]
}

/// How the Table 1 posture is moved onto the palm targets at t = 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Assembly {
    /// The kinematic coupling's posture rule: minimum joint-spring energy (stiffness weighted,
    /// stops included).
    SpringEnergy,
    /// Minimum (unweighted) norm of the joint change, the reference solver's assembly of the
    /// dynamic coupling.
    MinimumNorm,
}

/// Places everything and solves the initial posture; returns the state and the posture solver.
pub fn initial_state(
    scenario: &Scenario,
    assembly: Assembly,
) -> Result<(InitialState, PostureSolver), EngineError> {
    let a = &scenario.astronaut;
    let q0 = a.initial_coordinates();
    let mut frames_out = None;
    let mut solver = PostureSolver::new(a, &q0, |rig| {
        let f = closure_frames(scenario, rig);
        frames_out = Some(f.as_ref().map(|f| *f).map_err(|e| e.to_string()));
        f.unwrap_or_else(|_| {
            [ClosureFrame {
                body: rig.right_foot,
                body_from_frame: Isometry3::identity(),
            }; 3]
        })
    })?;
    if let Some(Err(e)) = frames_out {
        return Err(EngineError::Model(e));
    }
    let foot = solver.frame_pose(0);
    let palm_l = solver.frame_pose(1);
    let palm_r = solver.frame_pose(2);
    let wheel = (palm_l.translation.vector + palm_r.translation.vector) / 2.0;
    let bar_pos = wheel - scenario.bar.wheel_centre_body;
    let bar_pose = Isometry3::from_parts(Translation3::from(bar_pos), UnitQuaternion::identity());
    let bar = BodyMotion {
        pose: bar_pose,
        velocity: scenario.initial.bar_velocity,
        omega: Vector3::zeros(),
    };
    let palm_target = |side: Side, current: &Isometry3<f64>| {
        Isometry3::from_parts(
            Translation3::from(scenario.bar.palm_body(side)),
            current.rotation,
        )
    };
    let bar_from_palm = [
        palm_target(Side::Left, &palm_l),
        palm_target(Side::Right, &palm_r),
    ];
    // Satellite: ring plane `gap` beyond the apexes, spin axis through the wheel centre.
    let apex_x = (bar_pose * Point3::from(scenario.bar.guide_left_body)).x;
    let ring = &scenario.satellite.ring;
    let ring_plane_x = apex_x + scenario.initial.gap;
    // Ring centre in body frame is at body x = centre_body.x; the body is parallel to the world.
    let sat_pos = Vector3::new(
        ring_plane_x - ring.centre_body.x,
        wheel.y - ring.centre_body.y,
        wheel.z - ring.centre_body.z,
    );
    let satellite = BodyMotion {
        pose: Isometry3::from_parts(Translation3::from(sat_pos), UnitQuaternion::identity()),
        velocity: scenario.initial.satellite_velocity,
        omega: scenario.satellite_initial_omega_body(),
    };
    let t = targets(
        &foot,
        &bar_from_palm,
        &bar,
        &Vector3::zeros(),
        &Vector3::zeros(),
    );
    let posture = match assembly {
        Assembly::SpringEnergy => solver.solve(0.0, &t)?,
        Assembly::MinimumNorm => {
            let springs = solver.springs.clone();
            solver.springs.k.fill(1.0);
            solver.springs.k_stop = 0.0;
            solver.springs.bias = nalgebra::DVector::from_column_slice(&q0);
            let p = solver.solve(0.0, &t);
            solver.springs = springs;
            p?
        }
    };
    Ok((
        InitialState {
            bar,
            satellite,
            right_foot: foot,
            bar_from_palm,
            hand_from_palm: solver.frames[1].body_from_frame,
            posture,
        },
        solver,
    ))
}
