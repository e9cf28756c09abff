//! Criterion benchmark of the dynamic coupling: the full 8 s STS-49 run on the 43-dof system with
//! three welds, with the default integrator (`DynamicOptions::from_scenario`), with DOPRI5 at the
//! scenario's tolerances, with RK4 at 2.5 ms (the largest step the
//! damped joints allow an explicit method) and with ROS2 at 10 ms (joint damping implicit). The same scene in MuJoCo is
//! timed by `benches/mujoco_dynamic.py`, run just before and after this bench (figures in
//! docs/benchmarks.md, "The dynamic coupling against MuJoCo").

use criterion::{criterion_group, criterion_main, Criterion};
use reference_engine::dynamic::{simulate, DynamicIntegrator, DynamicOptions};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let text = include_str!("../../../assets/sts49.json");
    let scn = scenario::Scenario::from_json_str(text, "assets/sts49.json").expect("asset loads");
    let mut group = c.benchmark_group("dynamic");
    group.sample_size(10);
    let default = DynamicOptions::from_scenario(&scn);
    group.bench_function("sts49_8s_default", |b| {
        b.iter(|| {
            black_box(
                simulate(black_box(&scn), &default)
                    .expect("run")
                    .max_closure_position,
            )
        })
    });
    let mut adaptive = DynamicOptions::from_scenario(&scn);
    adaptive.integrator = DynamicIntegrator::Adaptive {
        rtol: scn.sim.rtol,
        atol: scn.sim.atol,
        max_step: scn.sim.max_step,
    };
    group.bench_function("sts49_8s_dopri5", |b| {
        b.iter(|| {
            black_box(
                simulate(black_box(&scn), &adaptive)
                    .expect("run")
                    .max_closure_position,
            )
        })
    });
    let mut rk4 = DynamicOptions::from_scenario(&scn);
    rk4.integrator = DynamicIntegrator::Rk4 { dt: 0.0025 };
    group.bench_function("sts49_8s_rk4_2_5ms", |b| {
        b.iter(|| {
            black_box(
                simulate(black_box(&scn), &rk4)
                    .expect("run")
                    .max_closure_position,
            )
        })
    });
    let mut ros2 = DynamicOptions::from_scenario(&scn);
    ros2.integrator = DynamicIntegrator::Ros2 { dt: 0.01 };
    group.bench_function("sts49_8s_ros2_10ms", |b| {
        b.iter(|| {
            black_box(
                simulate(black_box(&scn), &ros2)
                    .expect("run")
                    .max_closure_position,
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
