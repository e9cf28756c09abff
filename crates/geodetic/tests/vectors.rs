//! Every one of the 3,106 exact WGS84 vectors, region by region, with named tolerances.

// `!(x <= tol)` is deliberate: it also fails on NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod support;

use geodetic::{to_ecef, to_geodetic, Ecef, Ellipsoid, Geodetic};
use std::collections::BTreeMap;
use support::{h_err_ulp, lat_condition_bound, lat_err, ulp, Point};

/// |dlat| bound in ulp of the exact latitude: correct rounding (the exact latitude is kept as a
/// double-double, so the error is measured against it, not against its rounding).
const TOL_LAT_ULP: f64 = 0.5;
/// |dlat| bound (rad) at the focal-disk edge, below the condition-number bound: 1.35 ulp of pi/2.
const TOL_LAT: f64 = 3e-16;
/// |dh| bound in ulp of max(|h|, |p|): the rounding of h plus the rounding of the inputs' scale.
const TOL_H_ULP: f64 = 1.0;
/// |dlon| bound in ulp of the exact longitude: libm's atan2 is faithfully rounded.
const TOL_LON_ULP: f64 = 1.0;
/// Forward map bound in ulp of max(|p|, |h|): N, sin and cos each round once. Relative to |h| as well
/// because for h near -N the output is a small difference of two numbers of size N.
const TOL_FWD_ULP: f64 = 3.0;

#[derive(Default, Debug)]
struct RegionStats {
    n: usize,
    max_lat: f64,
    max_h_ulp: f64,
    failures: Vec<String>,
}

#[track_caller]
fn check(p: &Point, stats: &mut RegionStats) {
    let ell = Ellipsoid::WGS84;
    let g = to_geodetic(
        &ell,
        Ecef {
            x: p.x,
            y: p.y,
            z: p.z,
        },
    );
    stats.n += 1;
    let finite = g.lat.is_finite() && g.lon.is_finite() && g.h.is_finite();
    let dlat = lat_err(p, g.lat).abs();
    let dh = h_err_ulp(p, g.h).abs();
    stats.max_lat = stats.max_lat.max(dlat);
    stats.max_h_ulp = stats.max_h_ulp.max(dh);
    let lat_tol = if p.region == "focal_edge" {
        // The problem itself is ill-conditioned at the focal-disk edge.
        TOL_LAT.max(lat_condition_bound(p, ell.a(), ell.b()))
    } else {
        TOL_LAT_ULP * ulp(p.lat.hi)
    };
    let mut why = Vec::new();
    if p.h.hi.is_infinite() {
        // The exact height exceeds f64::MAX (|p| > 1.8e308): +inf is its correct rounding.
        if g.h != p.h.hi {
            why.push(format!("h {} where the exact height overflows", g.h));
        }
        if !(dlat <= lat_tol) {
            why.push(format!("dlat {dlat:.3e} > {lat_tol:.3e}"));
        }
        if !why.is_empty() {
            stats
                .failures
                .push(format!("id {}: {}", p.id, why.join(", ")));
        }
        return;
    }
    if !finite {
        why.push("non-finite output".to_string());
    }
    if !(dlat <= lat_tol) {
        why.push(format!("dlat {dlat:.3e} > {lat_tol:.3e}"));
    }
    if !(dh <= TOL_H_ULP) {
        why.push(format!("dh {dh:.2} ulp > {TOL_H_ULP}"));
    }
    if !p.lon_ambiguous {
        let dlon = p.lon.err(g.lon).abs() / ulp(p.lon.hi);
        if !(dlon <= TOL_LON_ULP) && p.lon.hi != 0.0 {
            why.push(format!("dlon {dlon:.2} ulp"));
        }
    }
    if !why.is_empty() {
        stats.failures.push(format!(
            "id {} ({:e}, {:e}, {:e}): got lat {:e} h {:e}: {}",
            p.id,
            p.x,
            p.y,
            p.z,
            g.lat,
            g.h,
            why.join(", ")
        ));
    }
}

#[test]
fn every_vector_per_region_within_tolerance() {
    let points = support::points();
    assert_eq!(
        points.len(),
        3106,
        "vectors_dd.json should hold 3,106 points"
    );
    let mut regions: BTreeMap<String, RegionStats> = BTreeMap::new();
    for p in &points {
        check(p, regions.entry(p.region.clone()).or_default());
    }
    assert_eq!(regions.len(), 14, "14 regions expected");
    let mut report = String::new();
    let mut failed = 0;
    for (name, s) in &regions {
        report.push_str(&format!(
            "{name:>18}: n {:4}  max|dlat| {:.2e} rad  max|dh| {:.2} ulp\n",
            s.n, s.max_lat, s.max_h_ulp
        ));
        for f in s.failures.iter().take(8) {
            report.push_str(&format!("    FAIL {f}\n"));
        }
        failed += s.failures.len();
    }
    println!("{report}");
    assert!(failed == 0, "{failed} vectors out of tolerance:\n{report}");
}

#[test]
fn forward_vectors_within_tolerance() {
    let ell = Ellipsoid::WGS84;
    let fwd = support::forwards();
    assert_eq!(fwd.len(), 384);
    let mut worst = 0.0_f64;
    let mut failures = Vec::new();
    for f in &fwd {
        let p = to_ecef(
            &ell,
            Geodetic {
                lat: f.lat,
                lon: f.lon,
                h: f.h,
            },
        );
        let scale = f.x.hi.hypot(f.y.hi).hypot(f.z.hi).max(f.h.abs());
        let e = [f.x.err(p.x), f.y.err(p.y), f.z.err(p.z)]
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            / ulp(scale);
        worst = worst.max(e);
        if !(e <= TOL_FWD_ULP) {
            failures.push(format!("id {}: {e:.2} ulp", f.id));
        }
    }
    println!("forward: max error {worst:.2} ulp");
    assert!(
        failures.is_empty(),
        "forward out of tolerance: {failures:?}"
    );
}

#[test]
fn nonfinite_inputs_follow_the_documented_rules() {
    let ell = Ellipsoid::WGS84;
    for [x, y, z] in support::nonfinite_inputs() {
        let g = to_geodetic(&ell, Ecef { x, y, z });
        if x.is_nan() || y.is_nan() || z.is_nan() {
            assert!(
                g.lat.is_nan() && g.lon.is_nan() && g.h.is_nan(),
                "NaN in ({x}, {y}, {z}) gave {g:?}"
            );
        } else {
            assert_eq!(g.h, f64::INFINITY, "({x}, {y}, {z}) gave {g:?}");
            assert!(
                g.lat.is_finite() && g.lon.is_finite(),
                "({x}, {y}, {z}) gave {g:?}"
            );
        }
    }
}

/// The staged batch kernel must return exactly the scalar results, special points included
/// (every region's points go through the batch; lanes off the main path fall back to the scalar).
#[test]
fn batch_matches_scalar_bit_for_bit_on_every_vector() {
    let ell = Ellipsoid::WGS84;
    let pts: Vec<Ecef> = support::points()
        .iter()
        .map(|p| Ecef {
            x: p.x,
            y: p.y,
            z: p.z,
        })
        .collect();
    let mut out = vec![Geodetic::default(); pts.len()];
    geodetic::to_geodetic_batch(&ell, &pts, &mut out).expect("same length");
    for (p, b) in pts.iter().zip(&out) {
        let s = to_geodetic(&ell, *p);
        assert_eq!(
            (s.lat.to_bits(), s.lon.to_bits(), s.h.to_bits()),
            (b.lat.to_bits(), b.lon.to_bits(), b.h.to_bits()),
            "batch differs from scalar at {p:?}"
        );
    }
}
