//! A closed planar four-bar under gravity, closed by a 6D weld (three of whose rows are redundant):
//! closure error below 1e-9 m over 8 s, energy conserved, bit-identical reruns.

use multibody::constraint::{Baumgarte, ConstrainedSystem, NoForcing, Weld};
use multibody::integrator::{Dopri5, Dopri5Workspace, OutputMode, Ros2, Ros2Workspace};
use multibody::kinematics::forward_kinematics;
use multibody::{JointModel, Model, ModelBuilder, SpatialInertia, Transform, Workspace};
use nalgebra::{DVector, Matrix3, Vector3};

const G: f64 = 9.81;
/// Crank, coupler, rocker and ground lengths (m): a Grashof crank-rocker (s + l < p + q).
const CRANK: f64 = 0.3;
const COUPLER: f64 = 0.8;
const ROCKER: f64 = 0.6;
const GROUND: f64 = 0.7;

fn rod(mass: f64, length: f64) -> SpatialInertia {
    // Slender rod along body x with a 2 cm radius, so no principal moment is zero.
    let r = 0.02;
    let axial = 0.5 * mass * r * r;
    let transverse = mass * (3.0 * r * r + length * length) / 12.0;
    SpatialInertia::new(
        mass,
        Vector3::new(0.5 * length, 0.0, 0.0),
        Matrix3::from_diagonal(&Vector3::new(axial, transverse, transverse)),
    )
}

/// The four-bar tree (crank, coupler, rocker, and a small pin body at D welded to the ground), its
/// weld, and an assembled initial configuration at crank angle `theta1`.
fn four_bar(theta1: f64) -> (Model, DVector<f64>, usize) {
    let z = Vector3::z();
    let mut b = ModelBuilder::new();
    b.gravity(Vector3::new(0.0, -G, 0.0));
    let rev = || JointModel::Revolute { axis: z };
    let crank = b
        .add_body("crank", 0, rev(), Transform::identity(), rod(1.0, CRANK))
        .unwrap();
    let coupler = b
        .add_body(
            "coupler",
            crank,
            rev(),
            Transform::from_translation(Vector3::new(CRANK, 0.0, 0.0)),
            rod(2.0, COUPLER),
        )
        .unwrap();
    let rocker = b
        .add_body(
            "rocker",
            coupler,
            rev(),
            Transform::from_translation(Vector3::new(COUPLER, 0.0, 0.0)),
            rod(1.5, ROCKER),
        )
        .unwrap();
    let pin_inertia = SpatialInertia::new(0.05, Vector3::zeros(), Matrix3::identity() * 1e-4);
    let pin = b
        .add_body(
            "pin",
            rocker,
            rev(),
            Transform::from_translation(Vector3::new(ROCKER, 0.0, 0.0)),
            pin_inertia,
        )
        .unwrap();
    let frame = b
        .add_frame("pin_frame", pin, Transform::identity())
        .unwrap();
    let model = b.build();
    // Assemble: B on the crank circle, C at the intersection of circles (B, coupler) and (D, rocker).
    let pb = Vector3::new(CRANK * theta1.cos(), CRANK * theta1.sin(), 0.0);
    let pd = Vector3::new(GROUND, 0.0, 0.0);
    let d = (pd - pb).norm();
    let along = (COUPLER * COUPLER - ROCKER * ROCKER + d * d) / (2.0 * d);
    let h = (COUPLER * COUPLER - along * along).sqrt();
    let e = (pd - pb) / d;
    let pc = pb + e * along + Vector3::new(-e.y, e.x, 0.0) * h;
    let th2 = (pc.y - pb.y).atan2(pc.x - pb.x);
    let th3 = (pd.y - pc.y).atan2(pd.x - pc.x);
    let q = DVector::from_vec(vec![theta1, th2 - theta1, th3 - th2, -th3]);
    (model, q, frame)
}

/// Gravity potential (J), zero at y = 0.
fn potential(model: &Model, ws: &mut Workspace, q: &DVector<f64>) -> f64 {
    forward_kinematics(model, ws, q);
    (1..model.n_bodies())
        .map(|i| {
            let c = ws.world_from_body[i].transform_point(&model.bodies[i].inertia.com);
            model.bodies[i].inertia.mass * G * c.y
        })
        .sum()
}

struct Run {
    closure: Vec<f64>,
    energy: Vec<f64>,
    states: Vec<Vec<f64>>,
}

fn simulate(projection: bool, baumgarte: Baumgarte, tol: f64) -> Run {
    simulate_with(projection, baumgarte, tol, true, false)
}

/// The four-bar run, with the constrained system's caches on or off, by DOPRI5 or by ROS2 at 1 ms.
fn simulate_with(
    projection: bool,
    baumgarte: Baumgarte,
    tol: f64,
    caching: bool,
    ros2: bool,
) -> Run {
    let (model, q0, frame) = four_bar(1.0);
    let mut ws = Workspace::new(&model);
    forward_kinematics(&model, &mut ws, &q0);
    let weld = Weld::to_world_at_current_pose(&model, &ws, "pin_to_ground", frame);
    let mut sys = ConstrainedSystem::new(&model, vec![weld], NoForcing).unwrap();
    sys.set_baumgarte(baumgarte).unwrap();
    sys.projection.enabled = projection;
    sys.caching = caching;
    // Start with a crank speed of 3 rad/s; the projection makes the other rates consistent.
    let v0 = DVector::from_vec(vec![3.0, 0.0, 0.0, 0.0]);
    let mut y = sys.state(&q0, &v0);
    sys.project_state(&mut y).unwrap();
    let t_out: Vec<f64> = (0..=800).map(|i| 0.01 * i as f64).collect();
    let mut ws_dopri = Dopri5Workspace::new(y.len());
    let settings = Dopri5 {
        rtol: tol,
        atol: tol,
        output: OutputMode::Land,
        ..Dopri5::default()
    };
    let mut states = Vec::new();
    if ros2 {
        let mut ws = Ros2Workspace::new(y.len());
        Ros2 { h: 1e-3 }
            .integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, |_, _, y| {
                states.push(y.to_vec())
            })
            .unwrap();
    } else {
        settings
            .integrate(&mut sys, &mut ws_dopri, 0.0, &mut y, &t_out, |_, _, y| {
                states.push(y.to_vec())
            })
            .unwrap();
    }
    assert!(sys.take_error().is_none());
    let mut closure = Vec::new();
    let mut energy = Vec::new();
    for y in &states {
        closure.push(sys.closure_error(&y[..4]).position);
        let q = DVector::from_column_slice(&y[..4]);
        energy.push(sys.kinetic_energy(y) + potential(&model, &mut ws, &q));
    }
    Run {
        closure,
        energy,
        states,
    }
}

#[test]
fn four_bar_keeps_closure_and_energy_over_8_s() {
    const TOL_CLOSURE: f64 = 1e-9; // m: closure held to round-off over the run
    const TOL_ENERGY: f64 = 1e-10; // relative; measured 2.5e-12 at DOPRI5 tol 1e-11 with M-orthogonal projection
    let run = simulate(true, Baumgarte::OFF, 1e-11);
    let max_closure = run.closure.iter().copied().fold(0.0, f64::max);
    assert!(max_closure < TOL_CLOSURE, "closure error {max_closure} m");
    let e0 = run.energy[0];
    let scale = e0.abs().max(1.0);
    let max_de = run
        .energy
        .iter()
        .map(|e| (e - e0).abs() / scale)
        .fold(0.0, f64::max);
    eprintln!("four-bar 8 s: max closure {max_closure:.3e} m, max energy drift {max_de:.3e}");
    assert!(max_de < TOL_ENERGY, "energy drift {max_de}");
    // The crank really turns (a crank-rocker driven at 3 rad/s under gravity): it passes 2 pi.
    let crank_travel = run.states.last().unwrap()[0] - run.states[0][0];
    assert!(
        crank_travel.abs() > std::f64::consts::TAU,
        "crank moved {crank_travel} rad only"
    );
}

#[test]
fn without_projection_the_loop_drifts_and_baumgarte_bounds_it() {
    // At a loose tolerance, the index-1 equations alone let the closure error grow; Baumgarte
    // stabilisation holds it near the integrator error. This guards that projection is what gives
    // the 1e-9 m bound.
    let free = simulate(false, Baumgarte::OFF, 1e-6);
    let stabilised = simulate(
        false,
        Baumgarte {
            alpha: 20.0,
            beta: 20.0,
        },
        1e-6,
    );
    let projected = simulate(true, Baumgarte::OFF, 1e-6);
    let max = |r: &Run| r.closure.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "closure at tol 1e-6: free {:.3e} m, Baumgarte {:.3e} m, projected {:.3e} m",
        max(&free),
        max(&stabilised),
        max(&projected)
    );
    assert!(max(&free) > 1e-7, "free drift {}", max(&free));
    assert!(
        max(&stabilised) < max(&free),
        "Baumgarte {} vs free {}",
        max(&stabilised),
        max(&free)
    );
    assert!(max(&projected) < 1e-9, "projected {}", max(&projected));
}

#[test]
fn four_bar_reruns_are_bit_identical() {
    let a = simulate(true, Baumgarte::OFF, 1e-9);
    let b = simulate(true, Baumgarte::OFF, 1e-9);
    for (ya, yb) in a.states.iter().zip(&b.states) {
        for (x, z) in ya.iter().zip(yb) {
            assert_eq!(x.to_bits(), z.to_bits());
        }
    }
}

#[test]
fn caches_change_no_bits() {
    // The factor cache (keyed by q) and the evaluation cache (keyed by (t, y)) only skip
    // recomputation of identical inputs: results must be bit-identical with them off, for the
    // adaptive integrator (projection reuses the last stage's factors) and for ROS2 (the stage
    // solves reuse the factors of the step's start).
    for ros2 in [false, true] {
        let on = simulate_with(true, Baumgarte::OFF, 1e-9, true, ros2);
        let off = simulate_with(true, Baumgarte::OFF, 1e-9, false, ros2);
        for (ya, yb) in on.states.iter().zip(&off.states) {
            for (x, z) in ya.iter().zip(yb) {
                assert_eq!(x.to_bits(), z.to_bits(), "ros2 = {ros2}");
            }
        }
    }
}
