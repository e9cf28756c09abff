//! Same-run timing against GeographicLib, and a profiling probe.
//!
//! `scripts/geographiclib/run.sh` drives this target and the C++ program beside it on the same
//! points with the same clock (thread CPU time, best of several passes), alternating the two; it is
//! not a criterion bench. Usage (after `cargo bench -p geodetic --bench anchor --no-run`, or through
//! `cargo bench -p geodetic --bench anchor -- ARGS`):
//!
//! - `write DIR`: the criterion bench's two inverse sets (`near_earth`, `wide`), as
//!   `DIR/<set>.f64`: x, y, z per point, little-endian doubles.
//! - `time [PASSES]`: best-of-`PASSES` thread CPU time per point of `to_geodetic` (one call per
//!   point) and `to_geodetic_batch` on each set; with `--features rayon` also the wall-clock time of
//!   `par_to_geodetic_batch` on 1 and on all threads.
//! - `profile scalar|batch [PASSES]`: only that conversion on the near-Earth set, for
//!   `valgrind --tool=callgrind` or `perf stat`.

use geodetic::{to_geodetic, to_geodetic_batch, Ecef, Ellipsoid, Geodetic};
use std::hint::black_box;
use std::io::Write;

mod common;

use common::thread_cpu_ns;

/// Best-of-`passes` thread CPU time per point of `f` over `n` points, in ns.
fn best_ns_per_pt(passes: usize, n: usize, mut f: impl FnMut()) -> f64 {
    let mut best = u64::MAX;
    for _ in 0..passes {
        let t0 = thread_cpu_ns();
        f();
        best = best.min(thread_cpu_ns() - t0);
    }
    best as f64 / n as f64
}

fn scalar(ell: &Ellipsoid, pts: &[Ecef], out: &mut [Geodetic]) {
    for (o, p) in out.iter_mut().zip(black_box(pts)) {
        *o = to_geodetic(ell, *p);
    }
    black_box(out);
}

fn batch(ell: &Ellipsoid, pts: &[Ecef], out: &mut [Geodetic]) {
    to_geodetic_batch(ell, black_box(pts), out).expect("same length");
    black_box(out);
}

fn write_sets(dir: &str) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (name, pts) in common::sets() {
        let mut bytes = Vec::with_capacity(pts.len() * 24);
        for p in &pts {
            for v in [p.x, p.y, p.z] {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        let path = format!("{dir}/{name}.f64");
        std::fs::File::create(&path)?.write_all(&bytes)?;
        println!("wrote {path} ({} points)", pts.len());
    }
    Ok(())
}

fn time_sets(passes: usize) {
    let ell = Ellipsoid::WGS84;
    for (name, pts) in common::sets() {
        let mut out = vec![Geodetic::default(); pts.len()];
        let s = best_ns_per_pt(passes, pts.len(), || scalar(&ell, &pts, &mut out));
        let b = best_ns_per_pt(passes, pts.len(), || batch(&ell, &pts, &mut out));
        println!("geodetic to_geodetic {name} {s:.2} ns/pt");
        println!("geodetic to_geodetic_batch {name} {b:.2} ns/pt");
        #[cfg(feature = "rayon")]
        par_scaling(&ell, name, &pts, passes);
    }
}

/// Wall-clock time of the rayon batch on one thread and on all of them (thread CPU time would not
/// see the other workers).
#[cfg(feature = "rayon")]
fn par_scaling(ell: &Ellipsoid, name: &str, pts: &[Ecef], passes: usize) {
    let mut out = vec![Geodetic::default(); pts.len()];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for t in [1, threads] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .expect("thread pool");
        let mut best = f64::INFINITY;
        for _ in 0..passes {
            let t0 = std::time::Instant::now();
            pool.install(|| {
                geodetic::par_to_geodetic_batch(ell, black_box(pts), &mut out).expect("same length")
            });
            black_box(&out);
            best = best.min(t0.elapsed().as_nanos() as f64 / pts.len() as f64);
        }
        println!("geodetic par_to_geodetic_batch:{t}-threads-wall {name} {best:.2} ns/pt");
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let arg = |i: usize| args.get(i).map(String::as_str);
    let passes = |i: usize| arg(i).and_then(|s| s.parse().ok()).unwrap_or(5);
    match arg(0) {
        Some("write") => {
            let dir = arg(1).unwrap_or("target/geodesy-anchor");
            if let Err(e) = write_sets(dir) {
                eprintln!("error: writing the point sets to {dir}: {e}");
                std::process::exit(1);
            }
        }
        Some("time") => time_sets(passes(1)),
        Some("profile") => {
            let ell = Ellipsoid::WGS84;
            let pts = common::near_earth();
            let mut out = vec![Geodetic::default(); pts.len()];
            for _ in 0..passes(2) {
                match arg(1) {
                    Some("scalar") => scalar(&ell, &pts, &mut out),
                    _ => batch(&ell, &pts, &mut out),
                }
            }
        }
        // `cargo bench` with no arguments: nothing to time here (see scripts/geographiclib/run.sh).
        None => println!("anchor: see scripts/geographiclib/run.sh (usage in benches/anchor.rs)"),
        Some(other) => {
            eprintln!("error: unknown mode `{other}` (write DIR | time [PASSES] | profile scalar|batch [PASSES])");
            std::process::exit(2);
        }
    }
}
