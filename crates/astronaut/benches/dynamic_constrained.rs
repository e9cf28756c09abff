//! Benchmarks of the constrained forward dynamics on the 43-dof STS-49 system (astronaut, bar,
//! satellite) closed by three welds (right boot to the ground, palms to the bar): one KKT evaluation,
//! one projection, and its parts (CRBA, RNEA) timed in the same run.

use astronaut::{Astronaut, BallJoints};
use criterion::{criterion_group, criterion_main, Criterion};
use multibody::constraint::{ConstrainedSystem, NoForcing, Weld};
use multibody::crba::crba;
use multibody::kinematics::{forward_kinematics, frame_placement};
use multibody::rnea::rnea;
use multibody::Workspace;
use nalgebra::DVector;
use std::hint::black_box;

fn setup() -> (Astronaut, DVector<f64>) {
    let text = include_str!("../../../assets/sts49.json");
    let scn = scenario::Scenario::from_json_str(text, "assets/sts49.json").expect("asset loads");
    let astro = Astronaut::from_scenario(&scn, BallJoints::Quaternion, true).expect("model builds");
    let mut q = astro.q_from_angles(&astro.initial_angles());
    // Bar at the palms' midpoint (axes parallel to the world), so the palm welds hold a real pose.
    let mut ws = Workspace::new(&astro.model);
    forward_kinematics(&astro.model, &mut ws, &q);
    let l = frame_placement(&astro.model, &ws, astro.frames.left_palm).translation;
    let r = frame_placement(&astro.model, &ws, astro.frames.right_palm).translation;
    let bar = astro.free_body("bar").unwrap();
    let iq = astro.model.bodies[bar].idx_q;
    for k in 0..3 {
        q[iq + k] = 0.5 * (l[k] + r[k]);
    }
    (astro, q)
}

fn welds(astro: &Astronaut, q: &DVector<f64>) -> Vec<Weld> {
    let model = &astro.model;
    let mut ws = Workspace::new(model);
    forward_kinematics(model, &mut ws, q);
    let bar_frame = model.frame_index("bar").unwrap();
    vec![
        Weld::to_world_at_current_pose(model, &ws, "right_boot", astro.frames.right_boot),
        Weld::to_frame_at_current_pose(model, &ws, "left_palm", astro.frames.left_palm, bar_frame),
        Weld::to_frame_at_current_pose(
            model,
            &ws,
            "right_palm",
            astro.frames.right_palm,
            bar_frame,
        ),
    ]
}

fn bench(c: &mut Criterion) {
    let (astro, q) = setup();
    let model = &astro.model;
    let v = DVector::from_fn(model.nv, |i, _| 0.01 * ((i as f64) * 1.3).sin());
    let zero = DVector::zeros(model.nv);
    let mut ws = Workspace::new(model);
    c.bench_function("dynamic_constrained/crba_43dof", |b| {
        b.iter(|| black_box(crba(model, &mut ws, black_box(&q))[(0, 0)]))
    });
    c.bench_function("dynamic_constrained/rnea_43dof", |b| {
        b.iter(|| black_box(rnea(model, &mut ws, black_box(&q), &v, &zero, None)[0]))
    });
    let mut sys = ConstrainedSystem::new(model, welds(&astro, &q), NoForcing).unwrap();
    // Two states, alternated, so neither the evaluation cache nor the factor cache (keyed by q)
    // of the constrained system ever hits: every call does the full work.
    let y1 = sys.state(&q, &v);
    let mut y2 = y1.clone();
    let bar = astro.free_body("bar").unwrap();
    y2[model.bodies[bar].idx_q] += 1e-6;
    let states = [y1, y2];
    let mut k = 0usize;
    c.bench_function("dynamic_constrained/kkt_evaluate_43dof_3welds", |b| {
        b.iter(|| {
            k += 1;
            sys.evaluate(0.0, black_box(&states[k % 2])).unwrap();
            black_box(sys.qdd()[0])
        })
    });
    let mut yp = states[0].clone();
    c.bench_function("dynamic_constrained/project_43dof_3welds", |b| {
        b.iter(|| {
            k += 1;
            yp.copy_from_slice(&states[k % 2]);
            black_box(sys.project_state(black_box(&mut yp)).unwrap())
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
