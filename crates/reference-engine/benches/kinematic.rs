//! The full 8 s STS-49 kinematic-coupling run (bar + satellite under the task laws, posture by IK at
//! every output instant), beside the same run without the posture (the ODE alone), so the posture's
//! share of the run is a same-run ratio.

use criterion::{criterion_group, criterion_main, Criterion};
use reference_engine::kinematic::{run, KinematicSettings};

fn scenario() -> scenario::Scenario {
    let text = include_str!("../../../assets/sts49.json");
    scenario::Scenario::from_json_str(text, "assets/sts49.json")
        .expect("the shipped scenario is valid")
}

fn bench(c: &mut Criterion) {
    let s = scenario();
    let full = KinematicSettings::from_scenario(&s);
    let ode_only = KinematicSettings {
        posture: false,
        ..full
    };
    let mut g = c.benchmark_group("kinematic");
    g.sample_size(20);
    g.bench_function("sts49_8s_with_posture", |b| {
        b.iter(|| run(&s, &full, &mut |_| {}).expect("run"))
    });
    g.bench_function("sts49_8s_ode_only", |b| {
        b.iter(|| run(&s, &ode_only, &mut |_| {}).expect("run"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
