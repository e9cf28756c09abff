//! Criterion benchmarks of RNEA, CRBA and ABA on the STS-49 astronaut (31 dof, quaternion balls and Euler
//! chains) and on the 43-dof system (astronaut + satellite + bar), at seeded random states.

use astronaut::{Astronaut, BallJoints};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use multibody::configuration::random_configuration;
use multibody::Workspace;
use multibody::{aba::aba, crba::crba, rnea::rnea};
use nalgebra::DVector;

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn bench(c: &mut Criterion) {
    let scn = scenario::Scenario::from_json_str(
        include_str!("../../../assets/sts49.json"),
        "assets/sts49.json",
    )
    .expect("valid asset");
    for (label, balls, free) in [
        ("astronaut31_quaternion", BallJoints::Quaternion, false),
        ("astronaut31_euler", BallJoints::EulerChain, false),
        ("system43_quaternion", BallJoints::Quaternion, true),
    ] {
        let a = Astronaut::from_scenario(&scn, balls, free).expect("model");
        let m = &a.model;
        let mut ws = Workspace::new(m);
        let mut rng = Lcg(12345);
        // Joint angles within +-1.2 rad keep the Euler chains away from gimbal lock.
        let q = match balls {
            BallJoints::EulerChain => {
                let mut q = random_configuration(m, || rng.next());
                for x in q.iter_mut() {
                    *x *= 1.2 / std::f64::consts::PI;
                }
                q
            }
            BallJoints::Quaternion => random_configuration(m, || rng.next()),
        };
        let v = DVector::from_fn(m.nv, |_, _| 2.0 * rng.next() - 1.0);
        let acc = DVector::from_fn(m.nv, |_, _| 2.0 * rng.next() - 1.0);
        let tau = DVector::from_fn(m.nv, |_, _| 20.0 * rng.next() - 10.0);
        let mut g = c.benchmark_group(label);
        g.bench_function("rnea", |b| {
            b.iter(|| {
                black_box(
                    rnea(
                        m,
                        &mut ws,
                        black_box(&q),
                        black_box(&v),
                        black_box(&acc),
                        None,
                    )[0],
                );
            })
        });
        g.bench_function("crba", |b| {
            b.iter(|| {
                black_box(crba(m, &mut ws, black_box(&q))[(0, 0)]);
            })
        });
        g.bench_function("aba", |b| {
            b.iter(|| {
                black_box(
                    aba(
                        m,
                        &mut ws,
                        black_box(&q),
                        black_box(&v),
                        black_box(&tau),
                        None,
                    )[0],
                );
            })
        });
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(std::time::Duration::from_millis(500))
        .measurement_time(std::time::Duration::from_secs(2))
        .sample_size(30);
    targets = bench
}
criterion_main!(benches);
