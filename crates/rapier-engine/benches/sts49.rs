//! The full 8 s STS-49 run on rapier, per coupling and ball-joint variant, at the step and
//! iteration counts chosen from the convergence study (docs/validation.md). The baseline is the bar and
//! satellite alone (analytic contact, no posture), timed in the same run.
use criterion::{criterion_group, criterion_main, Criterion};
use rapier_engine::{run, BallJointModel, ContactGeometry, RapierOptions};
use scenario::{Coupling, Scenario};

fn scenario() -> Scenario {
    Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("valid asset")
}

fn bench(c: &mut Criterion) {
    let s = scenario();
    let mut g = c.benchmark_group("rapier_engine::sim::run_8s");
    g.sample_size(10);
    let cases = [
        (
            "kinematic_bodies_only_baseline",
            RapierOptions {
                contact_geometry: ContactGeometry::Analytic,
                posture: false,
                ..Default::default()
            },
        ),
        ("kinematic_parry_posture", RapierOptions::default()),
        (
            "dynamic_chain_1ms_1it",
            RapierOptions {
                coupling: Coupling::Dynamic,
                solver_iterations: 1,
                ..Default::default()
            },
        ),
        (
            "dynamic_spherical_1ms_1it",
            RapierOptions {
                coupling: Coupling::Dynamic,
                ball_model: BallJointModel::Spherical,
                solver_iterations: 1,
                ..Default::default()
            },
        ),
        (
            "dynamic_chain_2ms_1it",
            RapierOptions {
                coupling: Coupling::Dynamic,
                solver_iterations: 1,
                dt: 2e-3,
                ..Default::default()
            },
        ),
    ];
    for (name, o) in cases {
        g.bench_function(name, |b| b.iter(|| run(&s, &o).expect("run")));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
