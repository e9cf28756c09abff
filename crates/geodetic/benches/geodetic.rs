//! Speed of ECEF -> geodetic: this crate (scalar loop and batch API) and the published methods of
//! `tests/support/published.rs`, on the two seeded point sets of `common`, per point over 100k-point
//! batches. Times are the benchmarking thread's CPU time, reported directly as ns per point.
//! GeographicLib is timed on the same points by `scripts/geographiclib/run.sh` (see `anchor.rs`).

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use geodetic::{to_ecef, to_geodetic, to_geodetic_batch, Ecef, Ellipsoid, Geodetic};

mod common;
#[path = "../tests/support/published.rs"]
mod published;

use common::{thread_cpu_ns, N};

/// Criterion measurement: CPU time of the benchmarking thread (`CLOCK_THREAD_CPUTIME_ID`), so that
/// the other jobs on a shared 2-core machine do not inflate the figures.
struct ThreadCpuTime;

impl Measurement for ThreadCpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        thread_cpu_ns()
    }
    fn end(&self, i: u64) -> u64 {
        thread_cpu_ns() - i
    }
    fn add(&self, v1: &u64, v2: &u64) -> u64 {
        v1 + v2
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, value: &u64) -> f64 {
        *value as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NsPerPoint
    }
}

/// Formats thread CPU time as ns per point (every benchmark here converts N points).
struct NsPerPoint;

impl ValueFormatter for NsPerPoint {
    fn scale_values(&self, _typical: f64, values: &mut [f64]) -> &'static str {
        for v in values.iter_mut() {
            *v /= N as f64;
        }
        "ns/pt (cpu)"
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _t: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        for v in values.iter_mut() {
            *v /= N as f64;
        }
        "ns/pt (cpu)"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

fn bench_sets(c: &mut Criterion<ThreadCpuTime>) {
    let ell = Ellipsoid::WGS84;
    for (set, pts) in &common::sets() {
        let mut group = c.benchmark_group(format!("to_geodetic/{set}"));
        group.sample_size(20);
        let mut out = vec![Geodetic::default(); N];
        group.bench_function(BenchmarkId::from_parameter("this_crate_scalar"), |b| {
            b.iter(|| {
                for (o, p) in out.iter_mut().zip(pts.iter()) {
                    *o = to_geodetic(&ell, *p);
                }
                black_box(&out);
            })
        });
        group.bench_function(BenchmarkId::from_parameter("this_crate_batch"), |b| {
            b.iter(|| {
                to_geodetic_batch(&ell, black_box(pts), &mut out).expect("same length");
                black_box(&out);
            })
        });
        for (name, f) in published::ALL {
            let id = name.to_lowercase().replace([' ', '(', ')'], "_");
            group.bench_function(BenchmarkId::from_parameter(id), |b| {
                b.iter(|| {
                    for (o, p) in out.iter_mut().zip(pts.iter()) {
                        *o = f(&ell, *p);
                    }
                    black_box(&out);
                })
            });
        }
        group.finish();
    }
}

fn bench_forward(c: &mut Criterion<ThreadCpuTime>) {
    let ell = Ellipsoid::WGS84;
    let pts = common::points(3, |u| -10e3 + u * 110e3);
    let geo: Vec<Geodetic> = pts.iter().map(|p| to_geodetic(&ell, *p)).collect();
    let mut group = c.benchmark_group("to_ecef");
    group.sample_size(20);
    let mut out = vec![Ecef::default(); N];
    group.bench_function("this_crate", |b| {
        b.iter(|| {
            for (o, g) in out.iter_mut().zip(geo.iter()) {
                *o = to_ecef(&ell, *g);
            }
            black_box(&out);
        })
    });
    group.finish();
}

fn config() -> Criterion<ThreadCpuTime> {
    Criterion::default().with_measurement(ThreadCpuTime)
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_sets, bench_forward
}
criterion_main!(benches);
