//! Initial state of the dynamic coupling: bar and satellite placement, the three welds, and the
//! assembly of the Table 1 posture onto the wheel rim.

use super::DynamicError;
use ::astronaut::Astronaut;
use multibody::constraint::{ConstrainedSystem, NoForcing, Weld, WeldTarget};
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::{Transform, Workspace};
use nalgebra::{DVector, Vector3};
use scenario::{Scenario, Side};

/// The assembled initial state.
pub(crate) struct InitialState {
    /// `[q; v]` of the 43-dof system (velocities not yet projected).
    pub y: Vec<f64>,
    /// Right boot to the ground, left palm to the bar, right palm to the bar (in this order).
    pub welds: Vec<Weld>,
    /// Largest change of an anatomical angle made by the assembly, rad.
    pub assembly_change: f64,
}

pub(crate) fn initial_state(
    scn: &Scenario,
    astro: &Astronaut,
) -> Result<InitialState, DynamicError> {
    let model = &astro.model;
    let angles0 = astro.initial_angles();
    let mut q = astro.q_from_angles(&angles0);
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, &q);
    let bar = astro.free_body("bar")?;
    let sat = astro.free_body("satellite")?;
    let bar_frame = model.frame_index("bar")?;

    // Bar parallel to the world with its wheel centre at the palms' midpoint (docs/model.md,
    // "Initial state").
    let palm_l = frame_placement(model, &ws, astro.frames.left_palm);
    let palm_r = frame_placement(model, &ws, astro.frames.right_palm);
    let mid = (palm_l.translation + palm_r.translation) * 0.5;
    let bar_pos = mid - scn.bar.wheel_centre_body;
    let iq_bar = model.bodies[bar].idx_q;
    q.as_mut_slice()[iq_bar..iq_bar + 3].copy_from_slice(bar_pos.as_slice());
    forward_kinematics(model, &mut ws, &q);
    let world_from_bar = frame_placement(model, &ws, bar_frame);

    // Palm targets on the rim, keeping each palm's initial orientation relative to the bar.
    let palm_target = |palm: &Transform, side: Side| {
        Transform::new(
            world_from_bar.rotation.transpose() * palm.rotation,
            scn.bar.palm_body(side),
        )
    };
    let left_target = palm_target(&palm_l, Side::Left);
    let right_target = palm_target(&palm_r, Side::Right);
    let boot = Weld::to_world_at_current_pose(model, &ws, "right_boot", astro.frames.right_boot);

    // Assembly: the same welds with the bar held fixed (targets in the world), so only the
    // astronaut moves, by the minimum-norm Gauss-Newton projection.
    let to_world = |name: &str, frame: usize, target: &Transform| Weld {
        name: name.to_string(),
        frame,
        target: WeldTarget::World(world_from_bar.compose(target)),
    };
    let assembly_welds = vec![
        boot.clone(),
        to_world("left_palm", astro.frames.left_palm, &left_target),
        to_world("right_palm", astro.frames.right_palm, &right_target),
    ];
    let mut assembly = ConstrainedSystem::new(model, assembly_welds, NoForcing)?;
    // The Table 1 posture may be centimetres off the rim: allow more Gauss-Newton iterations.
    assembly.projection.max_iterations = 50;
    let mut y: Vec<f64> = q
        .iter()
        .copied()
        .chain(std::iter::repeat_n(0.0, model.nv))
        .collect();
    assembly
        .project_state(&mut y)
        .map_err(DynamicError::Assembly)?;
    q.as_mut_slice().copy_from_slice(&y[..model.nq]);
    let angles1 = astro.angles_from_q(&q);
    let assembly_change = (&angles1 - &angles0).amax();

    // Satellite: axes parallel to the world, spin axis through the wheel centre, ring plane `gap` in
    // front of the v-guide apexes (both apexes share their x in the bar frame).
    let apex = world_from_bar.transform_point(&scn.bar.guide_left_body);
    let wheel = world_from_bar.transform_point(&scn.bar.wheel_centre_body);
    let ring_plane_x = apex.x + scn.initial.gap;
    let c = scn.satellite.ring.centre_body;
    let sat_pos = Vector3::new(ring_plane_x - c.x, wheel.y - c.y, wheel.z - c.z);
    let iq_sat = model.bodies[sat].idx_q;
    q.as_mut_slice()[iq_sat..iq_sat + 3].copy_from_slice(sat_pos.as_slice());

    // Velocities: astronaut at rest, bar and satellite as the scenario says (body axes = world axes
    // at t = 0); the palm welds' velocity projection makes the bar's consistent.
    let mut v = DVector::zeros(model.nv);
    let iv_bar = model.bodies[bar].idx_v;
    v.as_mut_slice()[iv_bar + 3..iv_bar + 6].copy_from_slice(scn.initial.bar_velocity.as_slice());
    let iv_sat = model.bodies[sat].idx_v;
    let omega = scn.satellite_initial_omega_body();
    v.as_mut_slice()[iv_sat..iv_sat + 3].copy_from_slice(omega.as_slice());
    v.as_mut_slice()[iv_sat + 3..iv_sat + 6]
        .copy_from_slice(scn.initial.satellite_velocity.as_slice());

    let welds = vec![
        boot,
        Weld {
            name: "left_palm".into(),
            frame: astro.frames.left_palm,
            target: WeldTarget::Frame {
                frame: bar_frame,
                frame_from_target: left_target,
            },
        },
        Weld {
            name: "right_palm".into(),
            frame: astro.frames.right_palm,
            target: WeldTarget::Frame {
                frame: bar_frame,
                frame_from_target: right_target,
            },
        },
    ];
    let y = q.iter().chain(v.iter()).copied().collect();
    Ok(InitialState {
        y,
        welds,
        assembly_change,
    })
}
