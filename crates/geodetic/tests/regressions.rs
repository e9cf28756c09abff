//! Named regressions and the documented conventions at the special points.

use geodetic::{to_ecef, to_geodetic, Ecef, Ellipsoid, Geodetic, GeodeticError};
use std::f64::consts::FRAC_PI_2;

const WGS84: Ellipsoid = Ellipsoid::WGS84;

fn geo(x: f64, y: f64, z: f64) -> Geodetic {
    to_geodetic(&WGS84, Ecef { x, y, z })
}

/// ECEF (1, 0, 0) is inside the focal disk: the nearest point is near a pole, not on the equator.
/// Exact answer from vectors.json (id 2710, mpmath at 80 digits): lat = 1.5707729848390888 rad
/// (89.99866260 deg), h = -6356752.314233509 m. Also checked against the focal-disk closed form
/// cos(beta) = r/(a e^2), lat = atan2(a sin(beta), b cos(beta)), computed here independently.
#[test]
fn ecef_1_0_0_is_near_the_pole_not_on_the_equator() {
    let g = geo(1.0, 0.0, 0.0);
    assert!(
        (g.lat - 1.570_772_984_839_088_8).abs() <= 3e-16,
        "lat {}",
        g.lat
    );
    assert!((g.h + 6_356_752.314_233_509).abs() <= 3e-9, "h {}", g.h);
    assert!((g.lat.to_degrees() - 89.998_662_6).abs() < 1e-7);
    let e = WGS84.focal_radius();
    let (a, b) = (WGS84.a(), WGS84.b());
    let c = 1.0 / e;
    let s = (1.0 - c * c).sqrt();
    let lat = (a * s).atan2(b * c);
    assert!(
        (g.lat - lat).abs() < 1e-15,
        "{} vs closed form {lat}",
        g.lat
    );
}

/// GeographicLib returns a height 4.95 m off at (1e-150, 1e-150, 1e-150); the exact answer is
/// h = -b + 1e-150 + O(1e-300), i.e. -b to the last bit.
#[test]
fn tiny_input_height_is_minus_b_not_metres_off() {
    let g = geo(1e-150, 1e-150, 1e-150);
    assert_eq!(g.h, -WGS84.b(), "h {}", g.h);
    assert_eq!(g.lat, FRAC_PI_2);
}

#[test]
fn subnormal_inputs_stay_finite_and_exact() {
    let tiny = f64::from_bits(1); // 4.9e-324
    for (x, y, z) in [
        (tiny, 0.0, 0.0),
        (tiny, tiny, tiny),
        (0.0, tiny, -tiny),
        (2.2e-308, 0.0, 1e-310),
    ] {
        let g = geo(x, y, z);
        assert!(
            g.lat.is_finite() && g.lon.is_finite() && g.h.is_finite(),
            "{g:?}"
        );
        assert_eq!(g.h, -WGS84.b(), "({x:e}, {y:e}, {z:e}) gave h {}", g.h);
        assert_eq!(g.lat.abs(), FRAC_PI_2);
    }
}

#[test]
fn centre_is_north_pole_at_depth_b_for_every_zero_sign() {
    for (x, y, z) in [
        (0.0, 0.0, 0.0),
        (-0.0, 0.0, 0.0),
        (0.0, -0.0, -0.0),
        (-0.0, -0.0, -0.0),
    ] {
        let g = geo(x, y, z);
        assert_eq!(g.lat, FRAC_PI_2, "({x}, {y}, {z})");
        assert_eq!(g.h, -WGS84.b());
        assert_eq!(g.lon, f64::atan2(y, x), "longitude is IEEE atan2(y, x)");
    }
}

#[test]
fn axis_latitude_follows_sign_of_z() {
    for z in [1e-300, 1.0, 42_841.311_513_313_58, 6_356_752.0, 1e7, 1e300] {
        let n = geo(0.0, 0.0, z);
        let s = geo(0.0, -0.0, -z);
        assert_eq!(n.lat, FRAC_PI_2);
        assert_eq!(s.lat, -FRAC_PI_2);
        assert_eq!(n.h, s.h);
        if z < 1e200 {
            assert!((n.h - (z - WGS84.b())).abs() <= 1e-9 * z.max(1.0));
        }
    }
}

#[test]
fn focal_disk_on_equator_returns_positive_latitude_for_both_zero_signs() {
    let r = 0.5 * WGS84.focal_radius();
    let plus = geo(r, 0.0, 0.0);
    let minus = geo(r, 0.0, -0.0);
    assert!(plus.lat > 0.0);
    assert_eq!(plus.lat.to_bits(), minus.lat.to_bits());
    assert_eq!(plus.h.to_bits(), minus.h.to_bits());
    // The mirror point below the plane is just as near: h is the same for -lat.
    let back = to_ecef(
        &WGS84,
        Geodetic {
            lat: -plus.lat,
            ..plus
        },
    );
    assert!((back.x - r).abs() < 1e-8 && back.z.abs() < 1e-8, "{back:?}");
}

#[test]
fn nan_in_nan_out() {
    for (x, y, z) in [
        (f64::NAN, 0.0, 0.0),
        (0.0, f64::NAN, 0.0),
        (1e7, 0.0, f64::NAN),
    ] {
        let g = geo(x, y, z);
        assert!(g.lat.is_nan() && g.lon.is_nan() && g.h.is_nan(), "{g:?}");
    }
}

#[test]
fn infinities_give_infinite_height_and_the_direction() {
    let inf = f64::INFINITY;
    let g = geo(inf, 0.0, 0.0);
    assert_eq!((g.lat, g.lon, g.h), (0.0, 0.0, inf));
    let g = geo(0.0, 0.0, -inf);
    assert_eq!((g.lat, g.h), (-FRAC_PI_2, inf));
    let g = geo(inf, inf, inf);
    assert!((g.lat - (1.0f64).atan2(2f64.sqrt())).abs() < 1e-15 && g.h == inf);
    assert!((g.lon - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
}

#[test]
fn huge_inputs_do_not_overflow() {
    let m = f64::MAX;
    let g = geo(m, 0.0, 6_356_752.314_245_179);
    assert_eq!(g.h, m);
    assert!(g.lat > 0.0 && g.lat < 1e-300);
    let g = geo(m / 2.0, m / 2.0, 0.0);
    assert!(g.h.is_finite() && (g.h / (m / 2.0) - 2f64.sqrt()).abs() < 1e-15);
}

#[test]
fn sphere_is_supported() {
    let moon = Ellipsoid::from_axes(1_737_400.0, 1_737_400.0).expect("sphere");
    let g = to_geodetic(
        &moon,
        Ecef {
            x: 1_737_400.0 + 100.0,
            y: 0.0,
            z: 0.0,
        },
    );
    assert_eq!((g.lat, g.h), (0.0, 100.0));
    let g = to_geodetic(
        &moon,
        Ecef {
            x: 1.0,
            y: 0.0,
            z: 1.0,
        },
    );
    assert!((g.lat - std::f64::consts::FRAC_PI_4).abs() < 1e-16);
    let inf_f = Ellipsoid::from_a_inv_f(1_737_400.0, f64::INFINITY).expect("1/f = inf is a sphere");
    assert_eq!(inf_f, moon);
}

#[test]
fn wgs84_constants_are_the_defining_ones() {
    assert_eq!(WGS84.a(), 6_378_137.0);
    // b from the decimal 1/f = 298.257223563, nearest double (vectors.json: 6356752.31424517949756...).
    assert_eq!(WGS84.b(), 6_356_752.314_245_179);
    assert!((1.0 / WGS84.f() - 298.257_223_563).abs() < 1e-9);
    let grs80 = Ellipsoid::GRS80;
    assert!((1.0 / grs80.f() - 298.257_222_101).abs() < 1e-9);
    assert_eq!(
        Ellipsoid::from_a_inv_f(6_378_137.0, 298.257_223_563).map(|e| e.b()),
        Ok(WGS84.b())
    );
}

#[test]
fn bad_ellipsoids_are_rejected_with_the_field_named() {
    let cases: [(Result<Ellipsoid, GeodeticError>, &str); 7] = [
        (
            Ellipsoid::from_axes(-1.0, 1.0),
            "ellipsoid `a` = -1.0: must be finite and > 0",
        ),
        (
            Ellipsoid::from_axes(f64::NAN, 1.0),
            "ellipsoid `a` = NaN: must be finite and > 0",
        ),
        (
            Ellipsoid::from_axes(1.0, 2.0),
            "ellipsoid `b` = 2.0: must be finite with 0 < b <= a",
        ),
        (
            Ellipsoid::from_axes(1.0, 0.0),
            "ellipsoid `b` = 0.0: must be finite with 0 < b <= a",
        ),
        (
            Ellipsoid::from_axes(1e200, 1e200),
            "ellipsoid `a` = 1e200: axes must lie in [1e-150, 1e150]",
        ),
        (
            Ellipsoid::from_a_inv_f(1.0, 0.5),
            "ellipsoid `inv_f` = 0.5: must be >= 1 (infinity for a sphere)",
        ),
        (
            Ellipsoid::from_a_inv_f(1.0, 1.0),
            "ellipsoid `inv_f` = 1.0: gives b = 0 (a flat disk)",
        ),
    ];
    for (got, msg) in cases {
        assert_eq!(got.map_err(|e| e.to_string()), Err(msg.to_string()));
    }
}

/// Near-spherical ellipsoids (inverse flattening up to `f64::MAX`) give finite answers that agree
/// with the sphere's to within the flattening: from about 1/f = 1.3e154 on, e^2 e'^2 underflows,
/// and from about 1.34e300 on this used to give NaN.
#[test]
fn near_spherical_ellipsoids_give_finite_answers_close_to_the_sphere() {
    let a = 6_378_137.0;
    let sphere = Ellipsoid::from_axes(a, a).expect("sphere");
    let mut inv_f: f64 = 1e3;
    while inv_f.is_finite() {
        let ell = Ellipsoid::from_a_inv_f(a, inv_f).expect("valid near-sphere");
        let f = 1.0 / inv_f;
        for (x, y, z) in [
            (a, 0.0, 0.0),
            (4e6, 3e6, 4.2e6),
            (1.0, 2.0, 3.0),
            (1e-3, 0.0, 1e-3),
            (7e6, -1e5, -3e6),
            (0.0, 0.0, 6e6),
            (2e6, 0.0, 0.0),
            (1e-200, 0.0, 1e-200),
        ] {
            let p = Ecef { x, y, z };
            let (g, s) = (to_geodetic(&ell, p), to_geodetic(&sphere, p));
            let d = x.hypot(y).hypot(z);
            let scale = d.max(a);
            // The normals of the ellipsoid pass within its focal disk (radius a e^2, about 2 a f) of
            // the centre, so the latitude differs from the sphere's (the direction) by at most
            // about a e^2/d at distance d, and by 2 f near the surface, plus two roundings.
            let outside_focal = d > 1e3 * a * f;
            let tol_lat = 4.0 * a * f / d + 4.0 * f + 5e-16;
            assert!(
                g.lat.is_finite() && g.lon.is_finite() && g.h.is_finite(),
                "1/f = {inv_f:e}, {p:?}: {g:?}"
            );
            if outside_focal {
                assert!(
                    (g.lat - s.lat).abs() <= tol_lat,
                    "1/f = {inv_f:e}, {p:?}: lat {} vs sphere {}",
                    g.lat,
                    s.lat
                );
            }
            assert!(
                (g.h - s.h).abs() <= 2.0 * a * f + 4.0 * f64::EPSILON * scale,
                "1/f = {inv_f:e}, {p:?}: h {} vs sphere {}",
                g.h,
                s.h
            );
            assert_eq!(g.lon, s.lon);
        }
        inv_f *= 7.3;
    }
    let max = Ellipsoid::from_a_inv_f(a, f64::MAX).expect("1/f = f64::MAX");
    let g = to_geodetic(
        &max,
        Ecef {
            x: 4e6,
            y: 3e6,
            z: 4.2e6,
        },
    );
    assert!(g.lat.is_finite() && g.h.is_finite(), "{g:?}");
}

/// `to_ecef` takes any latitude: one beyond +-pi/2 continues the meridian over the pole, the
/// documented behaviour (the CLI rejects such latitudes instead).
#[test]
fn to_ecef_beyond_the_pole_continues_over_it() {
    let over = to_ecef(
        &WGS84,
        Geodetic {
            lat: FRAC_PI_2 + 0.1,
            lon: 0.3,
            h: 50.0,
        },
    );
    let mirror = to_ecef(
        &WGS84,
        Geodetic {
            lat: FRAC_PI_2 - 0.1,
            lon: 0.3 - std::f64::consts::PI,
            h: 50.0,
        },
    );
    for (u, v) in [(over.x, mirror.x), (over.y, mirror.y), (over.z, mirror.z)] {
        assert!((u - v).abs() < 1e-8, "{over:?} vs {mirror:?}");
    }
}

/// The orbiter position of the STS-49 scenario (`assets/sts49.json`, `orbit.ecef`): latitude and
/// height are the correct roundings of the exact values (mpmath at 60 digits: lat =
/// 0.497418836827577835076 rad, h = 359999.999496183929954 m). Heights used to be 3 ulp off here.
#[test]
fn sts49_orbiter_position_is_correctly_rounded() {
    let g = geo(967_847.876, -5_846_295.09, 3_197_093.971);
    assert_eq!(
        g.lat.to_bits(),
        0.497_418_836_827_577_8_f64.to_bits(),
        "lat {}",
        g.lat
    );
    assert_eq!(
        g.h.to_bits(),
        359_999.999_496_183_94_f64.to_bits(),
        "h {}",
        g.h
    );
}
