//! Cost of one evaluation of the task laws, the work an engine does per integrator stage.
//!
//! `task_forces` (both contacts + hands) is timed beside `contact_force` (one side), the baseline
//! it is built from, so the ratio shows the overhead of the combined call.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3};
use scenario::Scenario;
use task_physics::{contact_force, passive_torques, task_forces, BodyState};

fn states(s: &Scenario) -> (BodyState, BodyState) {
    // Seeded, in contact: apexes 5 mm past the ring face, bar slightly yawed, satellite spinning.
    let mut bar = BodyState::at_rest(Vector3::new(0.0, 0.0, 0.81));
    bar.orientation = UnitQuaternion::from_scaled_axis(Vector3::new(0.001, 0.002, -0.001));
    bar.velocity = Vector3::new(0.02, 0.001, 0.0);
    let mut sat = BodyState::at_rest(Vector3::new(
        0.305 - s.satellite.ring.centre_body.x,
        0.0,
        0.0,
    ));
    sat.omega = Vector3::new(s.satellite.spin_rate, 0.0, 0.0);
    (bar, sat)
}

fn bench(c: &mut Criterion) {
    let s = Scenario::from_json_str(include_str!("../../../assets/sts49.json"), "sts49.json")
        .expect("asset loads");
    let (bar, sat) = states(&s);
    let shoulder = Vector3::new(-0.2, 1.0, 0.0);
    c.bench_function(
        "task_physics::contact::contact_force (baseline, one side)",
        |b| {
            b.iter(|| {
                contact_force(
                    black_box(&bar),
                    &s.bar.guide_left_body,
                    black_box(&sat),
                    &s.satellite.ring,
                    &s.contact,
                )
            })
        },
    );
    c.bench_function(
        "task_physics::task::task_forces (both sides + hands)",
        |b| {
            b.iter(|| {
                task_forces(
                    &s,
                    0.0,
                    black_box(&bar),
                    black_box(&sat),
                    &shoulder,
                    &Vector3::zeros(),
                )
            })
        },
    );
    let q = s.astronaut.initial_coordinates();
    let qd = vec![0.01; q.len()];
    let mut tau = vec![0.0; q.len()];
    c.bench_function("task_physics::joint::passive_torques (31 dof)", |b| {
        b.iter(|| passive_torques(&s.astronaut, black_box(&q), black_box(&qd), &mut tau))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
