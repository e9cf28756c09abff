//! The STS-49 run on rapier: the bar and satellite world, the step loop of both couplings.
//!
//! # The step (both couplings)
//! rapier integrates with a fixed step `dt` (symplectic Euler on velocities then positions; the
//! multibody's joint springs and damping implicitly). Before every step the task loads are
//! evaluated at the current state and applied as external forces: `reset_forces` *and*
//! `reset_torques` first (the former alone leaves torques accumulating), then
//! `add_force_at_point` on the bar (and the equal and opposite force on the satellite at the
//! same point). The loads are therefore explicit (first order in `dt`): the convergence study
//! measures what that costs.
//!
//! # Contact detection
//! With [`ContactGeometry::Parry`] the ring and each v-guide are parry compounds on the satellite and
//! bar, with empty solver groups: rapier's narrow phase computes their contact manifolds but never
//! responds to them. A side's law is evaluated only while the narrow phase reports a manifold
//! point within the prediction distance (the gate; the manifolds are those of the previous step's
//! narrow phase, a lag covered by the 2 cm prediction margin), with the ring point projected by
//! parry onto the faceted ring. With [`ContactGeometry::Analytic`] the law runs every step on the
//! exact circle.

use std::time::Instant;

use nalgebra::{DVector, Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::dynamics::{
    FixedJointBuilder, GenericJoint, ImpulseJointHandle, MassProperties, RigidBodyBuilder,
    RigidBodyHandle, RigidBodySet,
};
use rapier3d_f64::geometry::{ColliderBuilder, ColliderHandle, InteractionGroups};
use rapier3d_f64::pipeline::PhysicsWorld;
use scenario::{Coupling, JointKind, NormalGate, OnCaptureLoss, Scenario, Side};

use crate::astronaut::{BallJointModel, Rig};
use crate::convert::{pose_from_rapier, pose_to_rapier, vec_from_rapier, vec_to_rapier};
use crate::error::EngineError;
use crate::ik::PostureSolver;
use crate::options::{ContactGeometry, ExtensionSource, RapierOptions};
use crate::setup::{initial_state, targets, Assembly, InitialState};
use crate::shapes::{v_guide_shape, FacetedRing, RingGeometry};
use crate::task::{self, BodyMotion, ParryRing, TaskInputs};
use task_physics::{
    CaptureLoss, CaptureWatch, ContactSample, HandSample, Sample as TrajSample, TaskForces,
    Trajectory,
};

/// Time step of the central differences that give the posture rates, s.
const RATE_STEP: f64 = 5e-3;
/// Tube radius of the ring capsules and v-guide arms (narrow phase only), m.
const SHAPE_RADIUS: f64 = 0.005;
/// Length of the v-guide stem behind the apex, m: the deepest penetration the gate covers.
const GUIDE_STEM: f64 = 1.0;
/// Radius of the stem with the comparison option `normal_gate = Ungated`, m: that law keeps its
/// normal force while the apex is past the ring plane whatever d_r (STS-49 reaches |d_r| = 0.35 m
/// that way), so the narrow phase must see the ring that far off the apex's radial line. With the
/// mouth gate (the default) the stem's radius is the mouth's capture range: the parry v-guide is
/// the mouth itself.
const UNGATED_STEM_RADIUS: f64 = 0.5;

/// A finished rapier run.
#[derive(Clone, Debug)]
pub struct RapierRun {
    /// Options used.
    pub options: RapierOptions,
    /// The recorded trajectory (the same type and columns as the reference engine's).
    pub trajectory: Trajectory,
    /// Edges of the faceted ring.
    pub ring_segments: usize,
    /// Faceting error, m.
    pub faceting_error: f64,
    /// Steps taken.
    pub steps: usize,
    /// Loop-closure error at each sample (boot and palms; position m): the IK residual in the
    /// kinematic coupling, the impulse joints' drift in the dynamic one.
    pub loop_drift: Vec<f64>,
    /// Narrow-phase gate per side at each sample (parry geometry only).
    pub gate: Vec<[bool; 2]>,
    /// Largest |ring point on the faceted ring - ring point on the circle| seen in contact, m.
    pub max_ring_point_difference: f64,
    /// Output instants whose posture could not be solved (targets out of reach); their joint
    /// columns are NaN.
    pub ik_failures: usize,
    /// Posture-solver iterations summed over the run.
    pub ik_iterations: usize,
    /// Where the capture was lost ([`task_physics::CaptureWatch`] at the output instants); the run
    /// stops at that output instant.
    pub capture_lost: Option<CaptureLoss>,
}

impl RapierRun {
    /// Largest loop drift over the samples, m.
    pub fn max_loop_drift(&self) -> f64 {
        self.loop_drift.iter().copied().fold(0.0, f64::max)
    }
}

/// Bar and satellite in a rapier world.
struct TaskBodies {
    bar: RigidBodyHandle,
    satellite: RigidBodyHandle,
    ring: ColliderHandle,
    guides: [ColliderHandle; 2],
    faceted: FacetedRing,
}

fn inertia_props(mass: f64, inertia: &Matrix3<f64>) -> MassProperties {
    let m = rapier3d_f64::math::Matrix::from_cols(
        vec_to_rapier(&inertia.column(0).into_owned()),
        vec_to_rapier(&inertia.column(1).into_owned()),
        vec_to_rapier(&inertia.column(2).into_owned()),
    );
    MassProperties::with_inertia_matrix(rapier3d_f64::math::Vector::ZERO, mass, m)
}

fn add_task_bodies(
    world: &mut PhysicsWorld,
    scenario: &Scenario,
    init: &InitialState,
    options: &RapierOptions,
) -> TaskBodies {
    let body = |m: &BodyMotion, mass: f64, inertia: &Matrix3<f64>| {
        RigidBodyBuilder::dynamic()
            .pose(pose_to_rapier(&m.pose))
            .linvel(vec_to_rapier(&m.velocity))
            .angvel(vec_to_rapier(&m.omega))
            .additional_mass_properties(inertia_props(mass, inertia))
            .can_sleep(false)
            .gyroscopic_forces_enabled(true)
    };
    let bar = world
        .bodies
        .insert(body(&init.bar, scenario.bar.mass, &scenario.bar.inertia));
    let satellite = world.bodies.insert(body(
        &init.satellite,
        scenario.satellite.mass,
        &scenario.satellite.inertia,
    ));
    let ring_geom = RingGeometry {
        centre: scenario.satellite.ring.centre_body,
        radius: scenario.satellite.ring.radius,
        normal: scenario.satellite.ring.normal_body,
    };
    let faceted = FacetedRing::new(&ring_geom, options.ring_faceting_tolerance);
    // No collider mass, no response: density 0 and empty solver groups.
    let collider = |shape| {
        ColliderBuilder::new(shape)
            .density(0.0)
            .solver_groups(InteractionGroups::none())
    };
    let ring = world.colliders.insert_with_parent(
        collider(faceted.compound_shape(SHAPE_RADIUS)),
        satellite,
        &mut world.bodies,
    );
    // The V: flanks from the apex to the mouth's half-width at its depth, and the stem that sees
    // the lip once it is past the apex, as wide as the mouth holds it.
    let mouth = &scenario.contact.mouth;
    let stem_radius = match scenario.contact.normal_gate {
        NormalGate::Mouth => mouth.capture_range(),
        NormalGate::Ungated => UNGATED_STEM_RADIUS,
    };
    let guide = |apex: &Vector3<f64>| {
        collider(v_guide_shape(
            apex,
            mouth.depth(),
            mouth.half_width,
            GUIDE_STEM,
            SHAPE_RADIUS,
            stem_radius,
        ))
    };
    let gl = world.colliders.insert_with_parent(
        guide(&scenario.bar.guide_left_body),
        bar,
        &mut world.bodies,
    );
    let gr = world.colliders.insert_with_parent(
        guide(&scenario.bar.guide_right_body),
        bar,
        &mut world.bodies,
    );
    TaskBodies {
        bar,
        satellite,
        ring,
        guides: [gl, gr],
        faceted,
    }
}

fn motion(bodies: &RigidBodySet, h: RigidBodyHandle) -> BodyMotion {
    let b = &bodies[h];
    BodyMotion {
        pose: pose_from_rapier(b.position()),
        velocity: vec_from_rapier(b.linvel()),
        omega: vec_from_rapier(b.angvel()),
    }
}

/// Per side: the faceted ring radius at the apex's azimuth when the narrow phase reports the
/// pair (parry geometry), and the gate; `None` radius on the exact circle.
fn ring_geometry(
    scenario: &Scenario,
    world: &PhysicsWorld,
    tb: &TaskBodies,
    options: &RapierOptions,
    bar: &BodyMotion,
    sat: &BodyMotion,
) -> ([Option<f64>; 2], [bool; 2], f64) {
    let mut radius = [None; 2];
    let mut gate = [true; 2];
    let mut diff: f64 = 0.0;
    if options.contact_geometry == ContactGeometry::Analytic {
        return (radius, gate, diff);
    }
    let apexes = [scenario.bar.guide_left_body, scenario.bar.guide_right_body];
    let prediction = world.integration_parameters.prediction_distance();
    let ring = &scenario.satellite.ring;
    for side in 0..2 {
        gate[side] = world
            .narrow_phase
            .contact_pair(tb.ring, tb.guides[side])
            .map(|p| {
                p.manifolds()
                    .iter()
                    .any(|m| m.points.iter().any(|c| c.dist <= prediction))
            })
            .unwrap_or(false);
        let apex_s = sat.pose.inverse() * (bar.pose * Point3::from(apexes[side]));
        let q = tb.faceted.nearest_point(&apex_s.coords);
        let n = ring.normal_body.into_inner();
        let w = q - ring.centre_body;
        let r_eff = (w - n * n.dot(&w)).norm();
        radius[side] = Some(r_eff);
        diff = diff.max((ring.radius - r_eff).abs());
    }
    (radius, gate, diff)
}

/// Forces of one instant, with the narrow-phase gate applied (a gated side exerts nothing).
#[allow(clippy::too_many_arguments)]
fn gated_forces(
    scenario: &Scenario,
    time: f64,
    bar: &BodyMotion,
    sat: &BodyMotion,
    mid: &Vector3<f64>,
    mid_v: &Vector3<f64>,
    radius: [Option<f64>; 2],
    gate: [bool; 2],
) -> TaskForces {
    let inputs = TaskInputs {
        shoulder_mid: *mid,
        shoulder_mid_velocity: *mid_v,
        ring: ParryRing { radius, gate },
        time,
    };
    task::forces(scenario, bar, sat, &inputs)
}

fn apply_contact_loads(world: &mut PhysicsWorld, tb: &TaskBodies, f: &TaskForces) {
    for h in [tb.bar, tb.satellite] {
        let b = &mut world.bodies[h];
        b.reset_forces(true);
        b.reset_torques(true);
    }
    for c in [&f.left, &f.right] {
        if c.in_contact {
            let p = vec_to_rapier(&c.point);
            world.bodies[tb.bar].add_force_at_point(vec_to_rapier(&c.force), p, true);
            world.bodies[tb.satellite].add_force_at_point(vec_to_rapier(&-c.force), p, true);
        }
    }
}

fn apply_hand_loads_on_bar(world: &mut PhysicsWorld, tb: &TaskBodies, f: &TaskForces) {
    let bar = &mut world.bodies[tb.bar];
    bar.add_force_at_point(
        vec_to_rapier(&f.hand.push),
        vec_to_rapier(&f.hand.wheel_centre),
        true,
    );
    bar.add_force_at_point(
        vec_to_rapier(&f.hand.tangential(Side::Left)),
        vec_to_rapier(&f.hand.palm_left),
        true,
    );
    bar.add_force_at_point(
        vec_to_rapier(&f.hand.tangential(Side::Right)),
        vec_to_rapier(&f.hand.palm_right),
        true,
    );
}

/// Bar CoM and angular acceleration under the task loads (free rigid body, world frame).
fn bar_acceleration(
    scenario: &Scenario,
    bar: &BodyMotion,
    f: &TaskForces,
) -> (Vector3<f64>, Vector3<f64>) {
    let b = bar.state();
    let c = f.contact_on_bar(&b);
    let h = f.hand_on_bar(&b);
    let force = c.force + h.force;
    let tau = c.torque + h.torque;
    let r = bar.pose.rotation.to_rotation_matrix();
    let i_w = r.matrix() * scenario.bar.inertia * r.matrix().transpose();
    let w = bar.omega;
    let alpha = i_w
        .try_inverse()
        .map(|inv| inv * (tau - w.cross(&(i_w * w))))
        .unwrap_or_else(Vector3::zeros);
    (force / scenario.bar.mass, alpha)
}

#[allow(clippy::too_many_arguments)] // one recorded row: every column is an argument
fn sample(
    time: f64,
    bar: &BodyMotion,
    sat: &BodyMotion,
    f: &TaskForces,
    received: Vector3<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
) -> TrajSample {
    let mut hand = HandSample::commanded(&f.hand);
    hand.received = received;
    TrajSample {
        t: time,
        bar: bar.state(),
        satellite: sat.state(),
        contact: [ContactSample::from(&f.left), ContactSample::from(&f.right)],
        hand,
        q,
        qd,
        qdd,
    }
}

/// Every component of a body's pose and twist finite, or [`EngineError::Diverged`] naming the
/// first one that is not (e.g. `bar velocity.y`).
fn check_motion(time: f64, body: &str, m: &BodyMotion) -> Result<(), EngineError> {
    let q = m.pose.rotation.quaternion();
    let t = &m.pose.translation.vector;
    let named: [(&str, f64); 13] = [
        ("position.x", t.x),
        ("position.y", t.y),
        ("position.z", t.z),
        ("orientation.w", q.w),
        ("orientation.i", q.i),
        ("orientation.j", q.j),
        ("orientation.k", q.k),
        ("velocity.x", m.velocity.x),
        ("velocity.y", m.velocity.y),
        ("velocity.z", m.velocity.z),
        ("omega.x", m.omega.x),
        ("omega.y", m.omega.y),
        ("omega.z", m.omega.z),
    ];
    match named.iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((what, value)) => Err(EngineError::Diverged {
            time,
            quantity: format!("{body} {what}"),
            value: *value,
        }),
    }
}

/// The task forces finite (the hand push and each side's contact force), or
/// [`EngineError::Diverged`] naming the first that is not.
fn check_forces(time: f64, f: &TaskForces) -> Result<(), EngineError> {
    let named = [
        ("hand push force", f.hand.total_force()),
        ("left contact force", f.left.force),
        ("right contact force", f.right.force),
    ];
    for (what, v) in named {
        if let Some(value) = v.iter().copied().find(|x| !x.is_finite()) {
            return Err(EngineError::Diverged {
                time,
                quantity: what.to_string(),
                value,
            });
        }
    }
    Ok(())
}

/// [`EngineError::DeadlinePassed`] once `deadline` has passed.
fn check_deadline(time: f64, deadline: Option<Instant>) -> Result<(), EngineError> {
    match deadline {
        Some(d) if Instant::now() >= d => Err(EngineError::DeadlinePassed { time }),
        _ => Ok(()),
    }
}

fn new_world(options: &RapierOptions) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = rapier3d_f64::math::Vector::ZERO;
    let p = &mut world.integration_parameters;
    p.dt = options.dt;
    p.num_solver_iterations = options.solver_iterations;
    // Loop closures must not tolerate the default 5 mm slop (no rapier contacts are solved here).
    p.normalized_allowed_linear_error = 0.0;
    world
}

/// Runs the scenario on rapier with `options`.
pub fn run(scenario: &Scenario, options: &RapierOptions) -> Result<RapierRun, EngineError> {
    run_within(scenario, options, None)
}

/// [`run`] with a wall-clock deadline, checked before every step: past it the run ends with
/// [`EngineError::DeadlinePassed`] (a sweep's per-case budget). A run that ends before the
/// deadline gives the same bits as [`run`].
pub fn run_within(
    scenario: &Scenario,
    options: &RapierOptions,
    deadline: Option<Instant>,
) -> Result<RapierRun, EngineError> {
    options.validate()?;
    if let Some(why) = scenario.unsupported_in(options.coupling) {
        return Err(EngineError::Unsupported(why));
    }
    let assembly = match options.coupling {
        Coupling::Kinematic => Assembly::SpringEnergy,
        Coupling::Dynamic => Assembly::MinimumNorm,
    };
    let (init, solver) = initial_state(scenario, assembly)?;
    match options.coupling {
        Coupling::Kinematic => run_kinematic(scenario, options, init, solver, deadline),
        Coupling::Dynamic => run_dynamic(scenario, options, init, solver, deadline),
    }
}

fn schedule(scenario: &Scenario, options: &RapierOptions) -> (usize, usize) {
    let duration = options.duration.unwrap_or(scenario.sim.duration);
    let n_steps = (duration / options.dt).round() as usize;
    let every = ((scenario.sim.output_interval / options.dt).round() as usize).max(1);
    (n_steps, every)
}

fn run_kinematic(
    scenario: &Scenario,
    options: &RapierOptions,
    init: InitialState,
    mut solver: PostureSolver,
    deadline: Option<Instant>,
) -> Result<RapierRun, EngineError> {
    let mut world = new_world(options);
    let tb = add_task_bodies(&mut world, scenario, &init, options);
    let (n_steps, every) = schedule(scenario, options);
    let mut traj = Trajectory {
        dof_names: scenario.astronaut.dof_names(),
        samples: Vec::with_capacity(n_steps / every + 2),
    };
    let mut drift = Vec::new();
    let mut gates = Vec::new();
    let mut max_diff: f64 = 0.0;
    let mut last_mid = (0.0, Vector3::zeros(), Vector3::zeros());
    let mut ik_failures = 0;
    let mut ik_iterations = 0;
    let mut watch = CaptureWatch::new(&scenario.contact);
    let mut capture_lost = None;
    let mut free_of_ring = false;
    for step in 0..=n_steps {
        let time = step as f64 * options.dt;
        let bar = motion(&world.bodies, tb.bar);
        let sat = motion(&world.bodies, tb.satellite);
        check_deadline(time, deadline)?;
        check_motion(time, "bar", &bar)?;
        check_motion(time, "satellite", &sat)?;
        let output = step % every == 0 || step == n_steps;
        // With `ExtensionSource::Posture` the shoulder midpoint comes from the posture solved at
        // each output instant and moves on with its velocity in between: the error is at most
        // 1/2 |a_mid| (output interval)^2, about 1e-6 m here.
        if output && options.extension == ExtensionSource::Posture {
            let tg = targets(
                &init.right_foot,
                &init.bar_from_palm,
                &bar,
                &Vector3::zeros(),
                &Vector3::zeros(),
            );
            // Where no posture holds the palms on the wheel the hands have lost the bar: the
            // attempt is over (the instant is not recorded).
            match solver.solve(time, &tg) {
                Ok(p) => last_mid = (time, p.shoulder_midpoint, p.shoulder_midpoint_velocity),
                Err(EngineError::Ik { .. }) => {
                    capture_lost.get_or_insert(CaptureLoss::no_posture(time));
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        let (mid, mid_v) = match options.extension {
            ExtensionSource::InitialShoulders => (init.posture.shoulder_midpoint, Vector3::zeros()),
            ExtensionSource::Posture => (last_mid.1 + last_mid.2 * (time - last_mid.0), last_mid.2),
        };
        let (radius, mut gate, diff) = ring_geometry(scenario, &world, &tb, options, &bar, &sat);
        if free_of_ring {
            // After a capture loss the run carries on from, neither v-guide touches the ring.
            gate = [false, false];
        }
        let f = gated_forces(scenario, time, &bar, &sat, &mid, &mid_v, radius, gate);
        check_forces(time, &f)?;
        if f.left.in_contact || f.right.in_contact {
            max_diff = max_diff.max(diff);
        }
        let mut lost_now = None;
        if output {
            // The attempt is over once a guide is past the ring face outside the mouth: this
            // instant is recorded like any other, then the run stops (or carries on with the bar
            // free of the ring, `sim.on_capture_loss = continue`).
            lost_now = watch.observe(time, [(&f.left).into(), (&f.right).into()]);
            if lost_now.is_some() {
                capture_lost = lost_now;
            }
        }
        if output {
            // The recorded posture and its exact rates (central differences of the KKT point
            // along the bar's motion, see `PostureSolver::solve_with_difference_rates`).
            let posture = if options.posture {
                let (acc, alpha) = bar_acceleration(scenario, &bar, &f);
                let tg = targets(&init.right_foot, &init.bar_from_palm, &bar, &acc, &alpha);
                match solver.solve_with_difference_rates(time, &tg, RATE_STEP) {
                    Ok(p) => {
                        ik_iterations += p.iterations;
                        Some(p)
                    }
                    // Out of reach (the bar has left the arms' workspace): with the fixed-shoulder
                    // extension the dynamics do not need the posture; record it as missing.
                    Err(EngineError::Ik { .. })
                        if options.extension == ExtensionSource::InitialShoulders =>
                    {
                        ik_failures += 1;
                        solver.reset_warm_start();
                        None
                    }
                    // With the posture's shoulders in the loop the hands have lost the bar.
                    Err(EngineError::Ik { .. }) => {
                        capture_lost.get_or_insert(CaptureLoss::no_posture(time));
                        break;
                    }
                    Err(e) => return Err(e),
                }
            } else {
                None
            };
            gates.push(gate);
            match posture {
                Some(p) => {
                    drift.push(p.residual);
                    traj.samples.push(sample(
                        time,
                        &bar,
                        &sat,
                        &f,
                        f.hand.total_force(),
                        p.q.as_slice().to_vec(),
                        p.qdot.as_slice().to_vec(),
                        p.qddot.as_slice().to_vec(),
                    ));
                }
                None => {
                    drift.push(f64::NAN);
                    let nan = vec![f64::NAN; scenario.astronaut.n_dof()];
                    traj.samples.push(sample(
                        time,
                        &bar,
                        &sat,
                        &f,
                        f.hand.total_force(),
                        nan.clone(),
                        nan.clone(),
                        nan,
                    ));
                }
            }
        }
        if lost_now.is_some() {
            match scenario.sim.on_capture_loss {
                OnCaptureLoss::Stop => break,
                OnCaptureLoss::Continue => free_of_ring = true,
            }
        }
        if step == n_steps {
            break;
        }
        apply_contact_loads(&mut world, &tb, &f);
        apply_hand_loads_on_bar(&mut world, &tb, &f);
        world.step();
    }
    Ok(RapierRun {
        options: *options,
        trajectory: traj,
        ring_segments: tb.faceted.n_segments,
        faceting_error: tb.faceted.faceting_error,
        steps: n_steps,
        loop_drift: drift,
        gate: gates,
        max_ring_point_difference: max_diff,
        ik_failures,
        ik_iterations,
        capture_lost,
    })
}

/// Handles of the dynamic coupling's extra parts.
struct DynamicParts {
    rig: Rig,
    welds: [ImpulseJointHandle; 3],
    hands: [RigidBodyHandle; 2],
    torso: RigidBodyHandle,
    shoulders_in_torso: [Vector3<f64>; 2],
    /// Per anatomical dof: (multibody dof, sign, k, bias, limits) for the chain/hinge dof.
    springs: Vec<SpringDof>,
}

#[derive(Clone, Copy, Debug)]
struct SpringDof {
    link: usize,
    axis: usize,
    sign: f64,
    k: f64,
    bias: f64,
    limits: (f64, f64),
    /// False for spherical joints' dof: their coordinates are not the anatomical angles, the
    /// spring acts on the integrated angular velocity about each parent-frame axis.
    exact: bool,
}

fn run_dynamic(
    scenario: &Scenario,
    options: &RapierOptions,
    init: InitialState,
    _solver: PostureSolver,
    deadline: Option<Instant>,
) -> Result<RapierRun, EngineError> {
    let mut world = new_world(options);
    let tb = add_task_bodies(&mut world, scenario, &init, options);
    let a = &scenario.astronaut;
    let rig = Rig::build(
        a,
        options.ball_model,
        &mut world.bodies,
        &mut world.multibody_joints,
    )?;
    rig.set_posture(
        init.posture.q.as_slice(),
        &mut world.bodies,
        &mut world.multibody_joints,
    );
    let seg = |n: &str| {
        a.segment_index(n)
            .map(|i| rig.segments[i])
            .ok_or_else(|| EngineError::Model(format!("no segment `{n}`")))
    };
    let hands = [seg("l_hand")?, seg("r_hand")?];
    let torso = seg("torso")?;
    let sh = |name: &str| {
        a.joint(name)
            .map(|j| j.origin_in_parent)
            .ok_or_else(|| EngineError::Model(format!("no joint `{name}`")))
    };
    let shoulders_in_torso = [sh("l_shoulder")?, sh("r_shoulder")?];
    // Loop closures: right boot to the ground, palms welded to the bar at their initial pose.
    let foot_joint: GenericJoint = FixedJointBuilder::new()
        .local_frame1(pose_to_rapier(&Isometry3::identity()))
        .local_frame2(pose_to_rapier(&init.right_foot))
        .build()
        .into();
    let w_foot = world
        .impulse_joints
        .insert(rig.right_foot, rig.ground, foot_joint, true);
    let mut welds = [w_foot; 3];
    for i in 0..2 {
        let j: GenericJoint = FixedJointBuilder::new()
            .local_frame1(pose_to_rapier(&init.hand_from_palm))
            .local_frame2(pose_to_rapier(&init.bar_from_palm[i]))
            .build()
            .into();
        welds[i + 1] = world.impulse_joints.insert(hands[i], tb.bar, j, true);
    }
    // Joint law through rapier: implicit per-dof springs toward q_b and multibody damping on
    // every dof (overwriting rapier's default 0.1).
    let mut springs = Vec::new();
    {
        let mb = rig.multibody(&world.multibody_joints);
        for rj in &rig.joints {
            let j = &a.joints[rj.joint_idx];
            let spherical =
                rj.kind == JointKind::Ball && options.ball_model == BallJointModel::Spherical;
            // A spherical joint's coordinates are the integrated relative angular velocity (in
            // the parent joint frame), started from the identity when the posture is set: at the
            // posture `q` they equal the rotation vector of the tree rotation. The spring's rest
            // is therefore the rotation vector of the bias rotation, a proxy for eq. 6 that is
            // exact only along paths of constant axis (the chain model is the exact one), and the
            // stops, defined on Euler angles, are not applied.
            let bias_rv = if spherical {
                let r = crate::astronaut::anatomical_rotation(j.kind, &j.bias);
                let r_tree = if rj.inverted { r.transpose() } else { r };
                r_tree.scaled_axis()
            } else {
                Vector3::zeros()
            };
            for d in 0..j.kind.n_dof() {
                let (link, axis, sign, bias) = if spherical {
                    (rj.links[0], 3 + d, 1.0, bias_rv[d])
                } else {
                    let (perm_pos, sign) = chain_position(j.kind, rj.inverted, d);
                    (rj.links[perm_pos], 3, sign, j.bias[d])
                };
                let _ = mb;
                springs.push(SpringDof {
                    link,
                    axis,
                    sign,
                    k: j.stiffness,
                    bias,
                    limits: j.limits[d],
                    exact: !spherical,
                });
            }
        }
    }
    {
        let mb = rig.multibody_mut(&mut world.multibody_joints);
        // Damping per generalised dof: each dof belongs to exactly one anatomical joint.
        let mut damping = DVector::zeros(mb.ndofs());
        for rj in &rig.joints {
            let b = a.joints[rj.joint_idx].damping;
            for l in &rj.links {
                let link = mb.link(*l).expect("link");
                let id = link.assembly_id();
                for k in 0..link.joint.ndofs() {
                    damping[id + k] = b;
                }
            }
        }
        mb.damping_mut().copy_from(&damping);
    }
    let parts = DynamicParts {
        rig,
        welds,
        hands,
        torso,
        shoulders_in_torso,
        springs,
    };
    let (n_steps, every) = schedule(scenario, options);
    let mut traj = Trajectory {
        dof_names: a.dof_names(),
        samples: Vec::with_capacity(n_steps / every + 2),
    };
    let mut drift = Vec::new();
    let mut gates = Vec::new();
    let mut max_diff: f64 = 0.0;
    // (sample index, contact force on the bar, bar velocity before the step) awaiting the
    // post-step velocity to measure the force the bar received from the astronaut.
    let mut pending: Option<(usize, Vector3<f64>, Vector3<f64>)> = None;
    let mut prev_qdot: Option<Vec<f64>> = None;
    let mut watch = CaptureWatch::new(&scenario.contact);
    let mut capture_lost = None;
    for step in 0..=n_steps {
        let time = step as f64 * options.dt;
        let bar = motion(&world.bodies, tb.bar);
        let sat = motion(&world.bodies, tb.satellite);
        check_deadline(time, deadline)?;
        check_motion(time, "bar", &bar)?;
        check_motion(time, "satellite", &sat)?;
        if let Some((i, f_contact, v_before)) = pending.take() {
            // rapier's step: v+ = v + dt (F_ext + F_joints) / m, so the welds' force is exact.
            let received = scenario.bar.mass * (bar.velocity - v_before) / options.dt - f_contact;
            traj.samples[i].hand.received = received;
        }
        if capture_lost.is_some() {
            // The sample at the loss has its received force: the attempt is over.
            break;
        }
        update_springs(&mut world, &parts, a.k_stop);
        let (mid, mid_v) = shoulder_midpoint(&world, &parts);
        let (radius, gate, diff) = ring_geometry(scenario, &world, &tb, options, &bar, &sat);
        let f = gated_forces(scenario, time, &bar, &sat, &mid, &mid_v, radius, gate);
        check_forces(time, &f)?;
        if f.left.in_contact || f.right.in_contact {
            max_diff = max_diff.max(diff);
        }
        if step % every == 0 || step == n_steps {
            let mb = parts.rig.multibody(&world.multibody_joints);
            let q = parts.rig.anatomical_angles(mb);
            let qdot = parts.rig.anatomical_rates(mb);
            let qddot = match &prev_qdot {
                Some(p) => qdot
                    .iter()
                    .zip(p)
                    .map(|(a, b)| (a - b) / options.dt)
                    .collect(),
                None => vec![0.0; qdot.len()],
            };
            drift.push(loop_drift(&world, &parts, &init, &tb));
            gates.push(gate);
            traj.samples.push(sample(
                time,
                &bar,
                &sat,
                &f,
                f.hand.total_force(),
                q,
                qdot,
                qddot,
            ));
            let c = f.contact_on_bar(&bar.state());
            pending = Some((traj.samples.len() - 1, c.force, bar.velocity));
            capture_lost = watch.observe(time, [(&f.left).into(), (&f.right).into()]);
        }
        if step == n_steps {
            break;
        }
        // Contacts on bar and satellite; the push as joint torques J_palm^T F_H, i.e. each
        // palm's share (half the push plus its eq. 5 force) applied to the hand link at the
        // palm: rapier maps link forces through the link Jacobian onto the generalised forces
        // (the root is fixed), and the bar receives the push only through the welds.
        apply_contact_loads(&mut world, &tb, &f);
        for (i, h) in parts.hands.iter().enumerate() {
            let b = &mut world.bodies[*h];
            b.reset_forces(true);
            b.reset_torques(true);
            let palm = (pose_from_rapier(b.position())
                * Point3::from(init.hand_from_palm.translation.vector))
            .coords;
            let force = f.hand.palm_forces()[i].1;
            b.add_force_at_point(vec_to_rapier(&force), vec_to_rapier(&palm), true);
        }
        // Accelerations: backward difference of the rates over the step before a sample.
        if (step + 1) % every == 0 || step + 1 == n_steps {
            let mb = parts.rig.multibody(&world.multibody_joints);
            prev_qdot = Some(parts.rig.anatomical_rates(mb));
        }
        world.step();
    }
    let _ = parts.welds;
    Ok(RapierRun {
        options: *options,
        trajectory: traj,
        ring_segments: tb.faceted.n_segments,
        faceting_error: tb.faceted.faceting_error,
        steps: n_steps,
        loop_drift: drift,
        gate: gates,
        max_ring_point_difference: max_diff,
        ik_failures: 0,
        ik_iterations: 0,
        capture_lost,
    })
}

/// Position in the revolute chain and sign of anatomical dof `d` (see `astronaut`).
fn chain_position(kind: JointKind, inverted: bool, d: usize) -> (usize, f64) {
    match (kind, inverted) {
        (JointKind::Hinge, false) => (0, 1.0),
        (JointKind::Hinge, true) => (0, -1.0),
        (JointKind::Ball, false) => (d, 1.0),
        (JointKind::Ball, true) => (2 - d, -1.0),
    }
}

/// Eq. 6 springs plus the eq. 7 stop as one linear spring per dof, re-chosen each step: past a
/// limit the sum `k (q - q_b) + k_l (q - q_l)` is the spring `(k + k_l)` with rest
/// `(k q_b + k_l q_l) / (k + k_l)`, exact for the piecewise-linear law.
fn update_springs(world: &mut PhysicsWorld, parts: &DynamicParts, k_stop: f64) {
    let mb = parts.rig.multibody_mut(&mut world.multibody_joints);
    for s in &parts.springs {
        let link = mb.link_mut(s.link).expect("link");
        let coord = link.joint.coords()[s.axis];
        let q = s.sign * coord;
        let (k, rest) = if s.exact && q > s.limits.1 {
            (
                s.k + k_stop,
                (s.k * s.bias + k_stop * s.limits.1) / (s.k + k_stop),
            )
        } else if s.exact && q < s.limits.0 {
            (
                s.k + k_stop,
                (s.k * s.bias + k_stop * s.limits.0) / (s.k + k_stop),
            )
        } else {
            (s.k, s.bias)
        };
        link.joint.set_spring(s.axis, k, s.sign * rest);
    }
}

fn shoulder_midpoint(world: &PhysicsWorld, parts: &DynamicParts) -> (Vector3<f64>, Vector3<f64>) {
    let b = &world.bodies[parts.torso];
    let x = pose_from_rapier(b.position());
    let p: Vec<Vector3<f64>> = parts
        .shoulders_in_torso
        .iter()
        .map(|s| (x * Point3::from(*s)).coords)
        .collect();
    let mid = (p[0] + p[1]) / 2.0;
    let v = vec_from_rapier(b.velocity_at_point(vec_to_rapier(&mid)));
    (mid, v)
}

fn loop_drift(
    world: &PhysicsWorld,
    parts: &DynamicParts,
    init: &InitialState,
    tb: &TaskBodies,
) -> f64 {
    let foot = pose_from_rapier(world.bodies[parts.rig.right_foot].position());
    let mut d = (foot.translation.vector - init.right_foot.translation.vector).norm();
    let bar = pose_from_rapier(world.bodies[tb.bar].position());
    for i in 0..2 {
        let hand = pose_from_rapier(world.bodies[parts.hands[i]].position());
        let palm = hand * init.hand_from_palm;
        let target = bar * init.bar_from_palm[i];
        d = d.max((palm.translation.vector - target.translation.vector).norm());
    }
    d
}
