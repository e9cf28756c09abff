//! Published ECEF-to-geodetic methods, each exactly as its source gives it (no extra guards), for
//! the accuracy table (`benches/accuracy_table.rs`) and the speed bench (`benches/geodetic.rs`).
//! Not part of the library: they fail (NaN, or errors of metres) in some of the regions
//! `geodetic::to_geodetic` handles, and that failure is what the accuracy table shows.
//!
//! | function | source |
//! |---|---|
//! | [`bowring_1`], [`bowring_2`] | Bowring (1976), Survey Review 23(181), one or two iterations |
//! | [`heikkinen`] | Heikkinen (1982), Z. Vermessungswesen 107, closed form (as given by Zhu 1994) |
//! | [`vermeille`] | Vermeille (2002), J. Geodesy 76, closed form |
//! | [`fukushima_2006`] | Fukushima (2006), J. Geodesy 79, one Halley step, division-free form |
//! | [`sofair_printed`] | Sofair (2000), J. Guidance 23(2), the revised algorithm as printed |
//!
//! All return latitude and longitude in radians and height in metres, like `geodetic::to_geodetic`.

#![allow(dead_code)]
// `!(q > 0.0)` is the printed test, true for NaN too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use geodetic::{Ecef, Ellipsoid, Geodetic};

/// Height from the latitude, the usual closing formula `r cos + z sin - a sqrt(1 - e^2 sin^2)`.
#[inline]
fn height_from_lat(ell: &Ellipsoid, r: f64, z: f64, lat: f64) -> f64 {
    let (s, c) = lat.sin_cos();
    r * c + z * s - ell.a() * (1.0 - ell.e2() * s * s).sqrt()
}

/// Bowring (1976) with `iterations` evaluations of his latitude formula.
#[inline]
fn bowring(ell: &Ellipsoid, p: Ecef, iterations: u32) -> Geodetic {
    let (a, b, e2, ep2) = (ell.a(), ell.b(), ell.e2(), ell.ep2());
    let r = (p.x * p.x + p.y * p.y).sqrt();
    // Parametric latitude first guess: tan(beta) = a z / (b r).
    let mut beta = (a * p.z).atan2(b * r);
    let mut lat = 0.0;
    for i in 0..iterations {
        let (sb, cb) = beta.sin_cos();
        lat = (p.z + ep2 * b * sb * sb * sb).atan2(r - e2 * a * cb * cb * cb);
        if i + 1 < iterations {
            beta = (b * lat.sin()).atan2(a * lat.cos());
        }
    }
    Geodetic {
        lat,
        lon: p.y.atan2(p.x),
        h: height_from_lat(ell, r, p.z, lat),
    }
}

/// Bowring (1976), one iteration.
#[must_use]
pub fn bowring_1(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    bowring(ell, p, 1)
}

/// Bowring (1976), two iterations.
#[must_use]
pub fn bowring_2(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    bowring(ell, p, 2)
}

/// Heikkinen (1982), closed form.
#[must_use]
pub fn heikkinen(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    let (a, b, e2, ep2) = (ell.a(), ell.b(), ell.e2(), ell.ep2());
    let (x, y, z) = (p.x, p.y, p.z);
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    let z2 = z * z;
    let f = 54.0 * b * b * z2;
    let g = r2 + (1.0 - e2) * z2 - e2 * (a * a - b * b);
    let c = e2 * e2 * f * r2 / (g * g * g);
    let s = (1.0 + c + (c * c + 2.0 * c).sqrt()).cbrt();
    let k = s + 1.0 / s + 1.0;
    let pp = f / (3.0 * k * k * g * g);
    let q = (1.0 + 2.0 * e2 * e2 * pp).sqrt();
    let r0 = -(pp * e2 * r) / (1.0 + q)
        + (0.5 * a * a * (1.0 + 1.0 / q) - pp * (1.0 - e2) * z2 / (q * (1.0 + q)) - 0.5 * pp * r2)
            .sqrt();
    let t = r - e2 * r0;
    let u = (t * t + z2).sqrt();
    let v = (t * t + (1.0 - e2) * z2).sqrt();
    let z0 = b * b * z / (a * v);
    Geodetic {
        lat: ((z + ep2 * z0) / r).atan(),
        lon: y.atan2(x),
        h: u * (1.0 - b * b / (a * v)),
    }
}

/// Vermeille (2002), closed form.
#[must_use]
pub fn vermeille(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    let (a, e2) = (ell.a(), ell.e2());
    let e4 = e2 * e2;
    let (x, y, z) = (p.x, p.y, p.z);
    let pp = (x * x + y * y) / (a * a);
    let q = (1.0 - e2) / (a * a) * z * z;
    let r = (pp + q - e4) / 6.0;
    let s = e4 * pp * q / (4.0 * r * r * r);
    let t = (1.0 + s + (s * (2.0 + s)).sqrt()).cbrt();
    let u = r * (1.0 + t + 1.0 / t);
    let v = (u * u + e4 * q).sqrt();
    let w = e2 * (u + v - q) / (2.0 * v);
    let k = (u + v + w * w).sqrt() - w;
    let d = k * (x * x + y * y).sqrt() / (k + e2);
    let dz = (d * d + z * z).sqrt();
    Geodetic {
        lat: 2.0 * (z / (d + dz)).atan(),
        lon: y.atan2(x),
        h: (k + e2 - 1.0) / k * dz,
    }
}

/// Fukushima (2006), one Halley correction of the reduced-latitude tangent `T = S/C` from the
/// geocentric start, without divisions until the final `atan2` (his eqs. for `D`, `F`, `B`), closed
/// with the usual height formula.
#[must_use]
pub fn fukushima_2006(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    let ec = ell.b() / ell.a(); // sqrt(1 - e^2)
    let e2 = ell.e2();
    let r = (p.x * p.x + p.y * p.y).sqrt();
    let z = p.z.abs();
    // Normalised: P = r/a, Z = ec |z|/a; start S0 = Z, C0 = ec P (T0 = z/r).
    let pp = r / ell.a();
    let zz = ec * z / ell.a();
    let s0 = zz;
    let c0 = ec * pp;
    let a0 = (s0 * s0 + c0 * c0).sqrt();
    let a03 = a0 * a0 * a0;
    let d0 = zz * a03 + e2 * s0 * s0 * s0;
    let f0 = pp * a03 - e2 * c0 * c0 * c0;
    let b0 = 1.5 * e2 * s0 * c0 * c0 * ((pp * s0 - zz * c0) * a0 - e2 * s0 * c0);
    let s1 = d0 * f0 - b0 * s0;
    let c1 = f0 * f0 - b0 * c0;
    let lat = s1.atan2(ec * c1);
    Geodetic {
        lat: lat.copysign(p.z),
        lon: p.y.atan2(p.x),
        h: height_from_lat(ell, r, z, lat),
    }
}

/// Sofair (2000), the revised algorithm exactly as printed: `arcsin` closing, the cancelling
/// radicand, and NaN where `q <= 0` (the paper's excluded core).
#[must_use]
#[allow(non_snake_case)] // mirrors the paper's P, Q, N_e
pub fn sofair_printed(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    let (a, b, e2, eps2) = (ell.a(), ell.b(), ell.e2(), ell.ep2());
    let (x0, y0, z0) = (p.x, p.y, p.z);
    let r0 = (x0 * x0 + y0 * y0).sqrt();
    let pp = z0.abs() / eps2;
    let s = r0 * r0 / (e2 * eps2);
    let q = pp * pp - b * b + s;
    let lon = y0.atan2(x0);
    if !(q > 0.0) {
        return Geodetic {
            lat: f64::NAN,
            lon,
            h: f64::NAN,
        };
    }
    let u = pp / q.sqrt();
    let v = b * b * u * u / q;
    let P = 27.0 * v * s / q;
    let Q = ((P + 1.0).sqrt() + P.sqrt()).powf(2.0 / 3.0);
    let t = (1.0 + Q + 1.0 / Q) / 6.0;
    let c = (u * u - 1.0 + 2.0 * t).sqrt();
    let w = (c - u) / 2.0;
    let z = z0.signum() * q.sqrt() * (w + ((t * t + v).sqrt() - u * w - t / 2.0 - 0.25).sqrt());
    let Ne = a * (1.0 + eps2 * z * z / (b * b)).sqrt();
    let lat = ((eps2 + 1.0) * (z / Ne)).asin();
    let h = r0 * lat.cos() + z0 * lat.sin() - a * a / Ne;
    Geodetic { lat, lon, h }
}

/// The signature every method shares.
pub type Method = fn(&Ellipsoid, Ecef) -> Geodetic;

/// Every published method with its display name, in the order of the accuracy table.
pub const ALL: [(&str, Method); 6] = [
    ("Bowring (1 iteration)", bowring_1),
    ("Bowring (2 iterations)", bowring_2),
    ("Heikkinen 1982", heikkinen),
    ("Vermeille 2002", vermeille),
    ("Fukushima 2006", fukushima_2006),
    ("Sofair as printed", sofair_printed),
];
