//! Unit tests of the inverse's internals: identities between its independent paths.

use super::*;

/// The printed formula's own error off the equator and the axis (accuracy table: up to 2e-9 rad).
const TOL_PRINTED: f64 = 3e-9;

/// Sofair (2000), the revised algorithm exactly as printed (the cancelling radicand, the `arcsin`
/// closing), for a meridian point with `r, z > 0` in metres and `q > 0`: the latitude.
#[allow(non_snake_case)] // mirrors the paper's P, Q, N_e
fn sofair_printed_lat(ell: &Ellipsoid, r0: f64, z0: f64) -> f64 {
    let (a, b, e2, eps2) = (ell.a, ell.b, ell.e2, ell.ep2);
    let pp = z0 / eps2;
    let s = r0 * r0 / (e2 * eps2);
    let q = pp * pp - b * b + s;
    assert!(q > 0.0, "({r0}, {z0}) is in the core");
    let u = pp / q.sqrt();
    let v = b * b * u * u / q;
    let P = 27.0 * v * s / q;
    let Q = ((P + 1.0).sqrt() + P.sqrt()).powf(2.0 / 3.0);
    let t = (1.0 + Q + 1.0 / Q) / 6.0;
    let c = (u * u - 1.0 + 2.0 * t).sqrt();
    let w = (c - u) / 2.0;
    let z = q.sqrt() * (w + ((t * t + v).sqrt() - u * w - t / 2.0 - 0.25).sqrt());
    let Ne = a * (1.0 + eps2 * z * z / (b * b)).sqrt();
    ((eps2 + 1.0) * (z / Ne)).asin()
}

/// Sofair's closed form, rewritten, agrees with the paper's printed formula wherever the printed
/// one is usable (away from the equator and the axis), to the printed formula's accuracy.
#[test]
fn rewritten_radicand_matches_the_printed_formula_off_the_equator() {
    let ell = Ellipsoid::WGS84;
    for (r, z) in [
        (4.0e6, 4.8e6),
        (6.0e6, 2.0e6),
        (1.0e6, 6.5e6),
        (2.0e7, 3.0e7),
        (5.0e5, 8.0e5),
    ] {
        let (c, s) = sofair_foot(&ell, r * ell.s.inv_unit, z * ell.s.inv_unit).expect("q > 0");
        let lat = (ell.s.a * s).atan2(ell.s.b * c);
        let printed = sofair_printed_lat(&ell, r, z);
        assert!(
            (lat - printed).abs() < TOL_PRINTED,
            "({r}, {z}): {lat} vs printed {printed}"
        );
    }
}

/// The core solver and the main path are independent; where both apply they find the same root.
#[test]
fn core_solver_agrees_with_the_main_path_where_both_apply() {
    let ell = Ellipsoid::WGS84;
    let u = ell.s.inv_unit;
    for (r, z) in [
        (6.4e6, 1.0e5),
        (3.0e6, 5.0e6),
        (45_000.0, 2_000.0),
        (1.0e4, 44_000.0),
        (7.0e7, 1.0),
    ] {
        let (rs, zs) = (r * u, z * u);
        let (c1, s1) = sofair_foot(&ell, rs, zs).expect("q > 0 here");
        let (c2, s2) = core_foot(&ell, rs, zs);
        let (b1, b2) = (s1.atan2(c1), s2.atan2(c2));
        let (pa, pb) = (
            polish(&ell, rs, 0.0, zs, c1, s1),
            polish(&ell, rs, 0.0, zs, c2, s2),
        );
        let (p1, q1, p2, q2) = (pa.c, pa.s, pb.c, pb.s);
        assert!(
            (b1 - b2).abs() < 1e-13,
            "({r}, {z}): closed form {b1} vs core {b2}"
        );
        assert!(
            (q1.atan2(p1) - q2.atan2(p2)).abs() <= 2.3e-16,
            "({r}, {z}) after polish"
        );
    }
}

/// The polish is a contraction: from a 1e-9 rad error it lands within rounding of the root.
#[test]
fn polish_converges_quadratically() {
    let ell = Ellipsoid::WGS84;
    let u = ell.s.inv_unit;
    let (rs, zs) = (5.0e6 * u, 3.9e6 * u);
    let (c, s) = core_foot(&ell, rs, zs);
    let beta = s.atan2(c);
    let (sp, cp) = (beta + 1e-9).sin_cos();
    let Pair {
        c: c1, s: s1, dn, ..
    } = polish(&ell, rs, 0.0, zs, cp, sp);
    assert!(
        (s1.atan2(c1) - beta).abs() < 4e-16,
        "{} vs {beta}",
        s1.atan2(c1)
    );
    assert!(dn.abs() < 1e-15);
}

#[test]
fn norm_defect_is_exact_for_a_pythagorean_pair() {
    // 0.6^2 + 0.8^2 = 1 in exact arithmetic; the doubles 0.6 and 0.8 are slightly off, and the
    // defect must be their true defect, not a rounding artefact.
    let d = norm_defect(0.6, 0.8);
    assert!(d.abs() < 1e-16 && d != 0.0, "{d:e}");
    assert_eq!(norm_defect(1.0, 0.0), 0.0);
}

/// Where the fast lane's certificate holds, its answer is the general path's to the rounding of
/// the latitude and the height (the two paths start from different first guesses, so the last bit
/// may differ); near-Earth points must all be certified (or the fast path is never taken).
#[test]
fn fast_lane_agrees_with_the_general_path_wherever_it_certifies() {
    /// Two roundings of a latitude near pi/2 (one per path).
    const TOL_LAT_PATHS: f64 = 4.5e-16;
    /// Height: two roundings of max(|h|, |p|), in ulp.
    const TOL_H_PATHS_ULP: f64 = 4.0;
    let ell = Ellipsoid::WGS84;
    let u = ell.s.inv_unit;
    let mut certified = 0;
    for i in 0..=40 {
        for j in 0..=40 {
            // r and z from 1 m to 1e8 m, log-spaced, so the core and the focal disk are in.
            let r = 10f64.powf(f64::from(i) * 0.2);
            let z = 10f64.powf(f64::from(j) * 0.2);
            let f = fast_lane::<false>(&ell, r * u, 0.0, z * u);
            let (h, ok) = (f.h, f.ok);
            let near_earth = (r.hypot(z) - 6.37e6).abs() < 1e5;
            assert!(
                ok || !near_earth,
                "({r}, {z}) near the surface not certified"
            );
            if !ok {
                continue;
            }
            certified += 1;
            let (lat_g, h_g) = meridian_general(&ell, r * u, 0.0, z * u);
            let lat = atan2_acc_corr::<false>(f.nz, f.nx, f.corr);
            // Where the rounding test decides, the latitude is that of the lane's atan2.
            let (lat_decided, decided) = fast_latitude::<false>(&f);
            assert!(!decided || lat_decided == lat, "({r}, {z})");
            assert!(
                (lat - lat_g).abs() <= TOL_LAT_PATHS,
                "({r}, {z}): {lat} vs {lat_g}"
            );
            let scale = h_g.abs().max(r.hypot(z));
            let ulp = f64::EPSILON * scale;
            assert!(
                (h - h_g).abs() <= TOL_H_PATHS_ULP * ulp,
                "({r}, {z}): h {h} vs {h_g}"
            );
        }
    }
    assert!(certified > 500, "only {certified} of 1681 certified");
}

/// A point whose fast-lane latitude lies, before its rounding, within the lane's error bound of a
/// midpoint between two doubles must leave the fast lane; everywhere else the lane decides.
///
/// The points sit on the WGS84 surface at the latitude whose normal has `tan(lat) = 0.99/128`,
/// the end of the `atan2`'s first table interval, where its series is largest against the angle,
/// so the bound is largest too (about 2e-22 rad, 2.4e-4 of an ulp); their coordinates are stepped
/// ulp by ulp, which moves the unrounded latitude through all positions between two doubles. The test asserts that the search found a
/// point within the bound of a midpoint, so it cannot pass vacuously.
#[test]
fn fast_lane_falls_back_next_to_a_rounding_midpoint() {
    let ell = Ellipsoid::WGS84;
    let u = ell.s.inv_unit;
    let lat0 = (0.99_f64 / 128.0).atan();
    let n = ell.a / (1.0 - ell.e2 * lat0.sin().powi(2)).sqrt();
    let (r0, z0) = (n * lat0.cos(), n * (1.0 - ell.e2) * lat0.sin());
    let step = |v: f64, k: i64| f64::from_bits((v.to_bits() as i64 + k) as u64);
    let (mut best, mut best_margin, mut decided_count, mut count) = ((0.0, 0.0), f64::MAX, 0, 0);
    for i in 0..200 {
        for j in 0..500 {
            let (r, z) = (step(r0, i * 7), step(z0, j * 3));
            let f = fast_lane::<false>(&ell, r * u, 0.0, z * u);
            assert!(f.ok, "({r}, {z}) on the surface not certified");
            let kf = atan2_index_f64(f.nz, f.nx);
            let k = table_slot(kf);
            let parts =
                atan2_parts::<false>(f.nz, f.nx, kf, ATAN_K64_HI[k], ATAN_K64_LO[k], f.corr);
            let (hi, lo) = two_sum(parts.hi, parts.tail);
            let half_ulp = 0.5 * (f64::from_bits(hi.to_bits() + 1) - hi);
            // Distance to the nearer midpoint, in units of the bound.
            let margin = (half_ulp - lo.abs()) / (f.err + parts.err);
            let (_, decided) = fast_latitude::<false>(&f);
            count += 1;
            decided_count += usize::from(decided);
            if margin > 1.5 {
                assert!(decided, "({r}, {z}): margin {margin} but not decided");
            }
            if margin < best_margin {
                best_margin = margin;
                best = (r, z);
            }
        }
    }
    assert!(
        best_margin < 1.0,
        "no point within the bound of a midpoint (best margin {best_margin})"
    );
    let (r, z) = best;
    let f = fast_lane::<false>(&ell, r * u, 0.0, z * u);
    assert!(
        !fast_latitude::<false>(&f).1,
        "({r}, {z}) decided next to a midpoint"
    );
    // The public call then returns the general path's answer.
    let g = crate::to_geodetic(&ell, crate::Ecef { x: r, y: 0.0, z });
    let (lat_general, h_general) = meridian_general(&ell, r * u, 0.0, z * u);
    assert_eq!((g.lat, g.h), (lat_general, h_general), "({r}, {z})");
    println!(
        "fast lane: {decided_count} of {count} decided next to the table midpoint (best margin {best_margin:.3})"
    );
    // The bound is far below an ulp, so undecided points are rare even here.
    assert!(
        count - decided_count < count / 500,
        "{} undecided",
        count - decided_count
    );
}

/// The criterion bench's point sets (`benches/common/mod.rs`, same seeds and generator): how many
/// points leave the fast lane (certificate or rounding test), so that the fast lane's share of
/// the timings is known. All of them are certified, and the rounding test sends at most one in
/// 10,000 to the general path.
#[test]
fn fast_lane_decides_on_the_benchmark_sets() {
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }
    let ell = Ellipsoid::WGS84;
    let u = ell.s.inv_unit;
    /// A seed and the height of a uniform variate in [0, 1).
    type HeightSet = (u64, fn(f64) -> f64);
    let heights: [HeightSet; 2] = [(1, |v| -10e3 + v * 110e3), (2, |v| 10f64.powf(8.0 * v))];
    for (seed, height) in heights {
        let mut rng = Rng(seed);
        let (mut uncertified, mut undecided) = (0, 0);
        let n = 100_000;
        for _ in 0..n {
            let lat = (2.0 * rng.next() - 1.0).asin();
            let lon = std::f64::consts::PI * (2.0 * rng.next() - 1.0);
            let h = height(rng.next());
            let p = crate::to_ecef(&ell, crate::Geodetic { lat, lon, h });
            let r = planar_radius(p.x, p.y);
            let r_lo = planar_radius_lo(p.x, p.y, r);
            let f = fast_lane::<false>(&ell, r * u, r_lo * u, p.z.abs() * u);
            if !f.ok {
                uncertified += 1;
            } else if !fast_latitude::<false>(&f).1 {
                undecided += 1;
            }
        }
        println!("seed {seed}: {uncertified} uncertified, {undecided} undecided of {n}");
        assert_eq!(uncertified, 0, "seed {seed}");
        assert!(
            undecided <= n / 10_000,
            "seed {seed}: {undecided} undecided"
        );
    }
}

/// The AVX2+FMA clone and the portable one must give the same bits (the fused multiply-add only
/// forms error-free products, which are unique): forced both ways, scalar and batch, on every
/// public vector (`tests/data/vectors_dd.json`) and on points spread from the centre to 1e9 m.
#[test]
fn fused_and_dekker_products_give_the_same_bits() {
    let ell = Ellipsoid::WGS84;
    let root: serde_json::Value =
        serde_json::from_str(include_str!("../../tests/data/vectors_dd.json"))
            .expect("vectors_dd.json parses");
    let coord = |p: &serde_json::Value, key: &str| -> f64 {
        let s = p[key].as_str().expect("coordinate as a string");
        s.parse().expect("coordinate parses")
    };
    let mut pts: Vec<Ecef> = root["points"]
        .as_array()
        .expect("points array")
        .iter()
        .map(|p| Ecef {
            x: coord(p, "x"),
            y: coord(p, "y"),
            z: coord(p, "z"),
        })
        .collect();
    assert!(pts.len() > 3000, "{} vectors", pts.len());
    let mut state = 0x0123_4567_89ab_cdef_u64;
    let mut next = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..5000 {
        let rad = 10f64.powf(9.0 * next());
        pts.push(Ecef {
            x: (2.0 * next() - 1.0) * rad,
            y: (2.0 * next() - 1.0) * rad,
            z: (2.0 * next() - 1.0) * rad,
        });
    }
    let bits = |g: &Geodetic| (g.lat.to_bits(), g.lon.to_bits(), g.h.to_bits());
    let mut dekker = vec![Geodetic::default(); pts.len()];
    let mut fused = vec![Geodetic::default(); pts.len()];
    to_geodetic_staged_with::<false>(&ell, &pts, &mut dekker);
    to_geodetic_staged_with::<true>(&ell, &pts, &mut fused);
    for ((p, d), f) in pts.iter().zip(&dekker).zip(&fused) {
        let sd = to_geodetic_impl::<false>(&ell, *p);
        let sf = to_geodetic_impl::<true>(&ell, *p);
        let dispatched = to_geodetic(&ell, *p);
        assert_eq!(bits(&sd), bits(&sf), "scalar, Dekker vs fused at {p:?}");
        assert_eq!(bits(&sd), bits(d), "batch (Dekker) vs scalar at {p:?}");
        assert_eq!(bits(&sd), bits(f), "batch (fused) vs scalar at {p:?}");
        assert_eq!(
            bits(&sd),
            bits(&dispatched),
            "dispatched vs portable at {p:?}"
        );
    }
}
