//! The seeded point sets every geodetic bench times (the criterion bench, the same-run timing against
//! GeographicLib, the profiling probe), so that all of them see exactly the same inputs.
#![allow(dead_code)]

use geodetic::{to_ecef, Ecef, Ellipsoid, Geodetic};
use std::f64::consts::PI;

/// Points per set: a 100k batch (2.4 MB in, 2.4 MB out) already exceeds L2, so the per-point figure
/// is the streaming one.
pub const N: usize = 100_000;

/// SplitMix64 in [0, 1): seeded, portable, no dependency.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `N` WGS84 points, directions uniform on the sphere, heights from `height(u)` for u uniform in
/// [0, 1), converted to ECEF with `geodetic::to_ecef`.
pub fn points(seed: u64, height: impl Fn(f64) -> f64) -> Vec<Ecef> {
    let ell = Ellipsoid::WGS84;
    let mut rng = Rng(seed);
    (0..N)
        .map(|_| {
            let lat = (2.0 * rng.next() - 1.0).asin();
            let lon = PI * (2.0 * rng.next() - 1.0);
            let h = height(rng.next());
            to_ecef(&ell, Geodetic { lat, lon, h })
        })
        .collect()
}

/// Heights uniform in [-10 km, 100 km].
pub fn near_earth() -> Vec<Ecef> {
    points(1, |u| -10e3 + u * 110e3)
}

/// Heights log-uniform in [1 m, 1e8 m].
pub fn wide() -> Vec<Ecef> {
    points(2, |u| 10f64.powf(8.0 * u))
}

/// The two inverse sets by name, in the order the benches report them.
pub fn sets() -> [(&'static str, Vec<Ecef>); 2] {
    [("near_earth", near_earth()), ("wide", wide())]
}

/// CPU time of the calling thread (`CLOCK_THREAD_CPUTIME_ID`), in ns: other jobs on a shared
/// machine do not count.
pub fn thread_cpu_ns() -> u64 {
    cpu_time::ThreadTime::now().as_duration().as_nanos() as u64
}
