//! ECEF to geodetic: Sofair's revisited closed form made cancellation-free, one Newton polish, and
//! exact fallbacks for the core, the axis, the equatorial plane, huge and tiny inputs.
//!
//! # Method
//! Work in the meridian half-plane with `r = hypot(x, y) >= 0`, `z >= 0` (the sign of z is put back at
//! the end). Write the foot point (nearest point of the ellipse) with the reduced latitude beta as
//! `(a cos(beta), b sin(beta))`. It is the root in `[0, pi/2]` of
//!
//! `g(beta) = r sin(beta) - (b/a) z cos(beta) - a e^2 sin(beta) cos(beta)`   (1)
//!
//! (the tangent is orthogonal to point minus foot, divided by a). `g / (sin cos)` is strictly increasing
//! on `(0, pi/2)` for `r, z > 0`, so the root is unique there and a bracket always holds it.
//!
//! 0. **Fast path** (everything the certificate below accepts: on the benchmark sets, every point
//!    from 10 km below the surface to 1e8 m out): one Bowring (1976) iteration from
//!    `tan(beta0) = z/(k r)` (two square roots, two divisions, no trigonometry), then the
//!    double-double Newton step of 3. The step `d` itself certifies the result a posteriori:
//!    with `M = r + k z + 4 a e^2` bounding |g''| and |g'''|, `4 |d| M <= |g'|` puts the root within
//!    `2|d|` and Newton's remainder below `2 (|g''| + 2 |d| M) d^2 / |g'|`, which must be under
//!    1e-18 rad (and `|d| <= 1e-6`, `M <= 4 |g'|`, the foot strictly in the first quadrant). The
//!    latitude and longitude then use the inlined table-driven `atan2` of `crate::atan` (within
//!    `2^-51 |u|^3 + 2^-97 |angle|` of the exact angle before its final rounding; libm's is
//!    occasionally 0.5001 ulp off), and the latitude is kept only where the lane's error bound
//!    (`root_error_bound`) plus the `atan2`'s decides its rounding (`fast_latitude`). Anything
//!    else (deep inside, the core, near the focal disk, tiny coordinates, a latitude within the
//!    bound of a midpoint) takes the general path 1-3. On x86-64 CPUs with
//!    AVX2 and FMA a clone compiled for them is dispatched at run time; the fused multiply-add
//!    appears only in error-free products, where it gives exactly Dekker's two doubles, so the
//!    results are the same bits on every machine (tested by forcing both ways).
//! 1. **Main path** (Sofair's `q > 0`, outside a prolate spheroid of semi-axes < 43 km): Sofair (2000)
//!    gives the foot's z in closed form. His radicand `sqrt(t^2+v) - u w - t/2 - 1/4` cancels to zero
//!    on the equatorial plane; with `2t - 1 = (Q-1)^2/(3Q)`, `Q - 1 = 2 sqrt(P) m/(Q^2+Q+1)` and
//!    `c - u = (2t-1)/(c+u)` it is exactly `v/(sqrt(t^2+v)+t) + w^2`, a sum of positive terms, and
//!    `w = (2t-1)/(2(c+u))`. The foot's r follows from the normal condition
//!    `X = r / (1 + (b/a)^2 (z/Z - 1))`, which stays accurate at the poles where the paper's
//!    `arcsin` loses up to 1e-5 rad. The closed form is then good to 5e-15 rad everywhere on the
//!    test vectors.
//! 2. **Core** (`q <= 0`, and any case the main path cannot certify): safeguarded Newton on (1)
//!    inside the bracket, in the variable `beta` or `pi/2 - beta`, whichever is below pi/4, so the
//!    angle near the pole keeps full relative precision down to subnormal inputs.
//! 3. **Polish** (both): one Newton step on (1) whose residual is evaluated in double-double
//!    (Dekker products, Knuth sums, b and a e^2 carried as double-doubles). In the core the terms of
//!    g are 30 times larger than g', so a plain evaluation loses the last 5 bits; this one leaves
//!    only the rounding of beta itself.
//! 4. **Far** (`max(r, |z|) > 2^60 a`): the ellipsoid is below rounding; latitude is the direction
//!    `atan2(z, r)` (error < e^2 a/r < 1e-20 rad) and `h = |p| - radius`, computed with a
//!    power-of-two scale so that nothing overflows up to `f64::MAX`.
//!
//! Latitude is always closed with `atan2(a sin(beta), b cos(beta))`, and the height is
//! `(p . N - a b nu)/|N|` with `N = (b cos, a sin)`, formed in double-double: no formula divides by
//! `cos(lat)` or takes an arcsin, so the poles and the equator are ordinary points.
//!
//! # Conventions
//! - Centre `(0, 0, 0)` (either sign of zero): `lat = +pi/2`, `h = -b` (both poles are nearest).
//! - Axis (`x = y = 0`, `z != 0`): `lat = sign(z) pi/2`, `h = |z| - b`.
//! - Equatorial plane inside the focal disk (`z = +-0`, `r < a e^2`): two mirror points are nearest;
//!   the positive latitude is returned for both `+0` and `-0` (as GeographicLib does).
//! - Longitude is `atan2(y, x)` with IEEE signed zeros, so it is 0 or pi on the axis.
//! - Any NaN input gives NaN in all three outputs. Infinite input (no NaN) gives `h = +inf` and the
//!   latitude and longitude of the direction in which the point went to infinity: each infinite
//!   coordinate counts as +-1 and each finite one as 0.

use crate::atan::{
    atan2_acc, atan2_acc_corr, atan2_index_f64, atan2_parts, atan2_rest, rounding_decided,
    table_slot, AtanParts, ATAN_K64_HI, ATAN_K64_LO,
};
use crate::dd::{cbrt_ge1, two_prod, two_prod_x, two_sum};
use crate::{Ecef, Ellipsoid, Geodetic};
use multiversion::multiversion;
use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4};

/// Points farther than this many equatorial radii take the far path (see module docs, step 3).
const FAR_IN_A: f64 = pow2(60);

/// Above this coordinate magnitude the far path works on the point scaled by `FAR_SCALE_DOWN`.
const HUGE: f64 = pow2(900);

/// Power-of-two scale for huge inputs (exact).
const FAR_SCALE_DOWN: f64 = pow2(-600);

/// 2^k exactly, for normal results.
const fn pow2(k: i64) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// Iteration cap of the core solver. Newton converges in a few steps; the bracket halves otherwise,
/// and 1100 halvings reach any double from pi/4 (the loop stops long before on the width test).
const CORE_MAX_ITER: usize = 1100;

/// ECEF to geodetic on `ell` (the main entry point).
///
/// # Frames and units
/// `p` is Earth-centred, Earth-fixed, in metres: z along the rotation axis (north), x through the
/// equator at the reference meridian. Returns geodetic latitude and longitude in radians
/// (latitude in `[-pi/2, pi/2]`, longitude in `[-pi, pi]`) and the height along the ellipsoid normal
/// in metres, negative inside. The crate docs (Conventions) give the answers at the special points.
///
/// ```
/// use geodetic::{to_geodetic, Ecef, Ellipsoid};
/// // 1 m from the centre: the nearest point of the ellipsoid is near the north pole, not the equator.
/// let g = to_geodetic(&Ellipsoid::WGS84, Ecef { x: 1.0, y: 0.0, z: 0.0 });
/// assert!((g.lat.to_degrees() - 89.998_662_604).abs() < 1e-9);
/// assert!((g.h + 6_356_752.314).abs() < 1e-3);
/// ```
#[must_use]
pub fn to_geodetic(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    if fma_available() {
        to_geodetic_fma(ell, p)
    } else {
        to_geodetic_impl::<false>(ell, p)
    }
}

/// Whether this CPU runs the AVX2+FMA clones (detected once, cached by std). Both versions return
/// the same bits: FMA is used only for error-free products, which are unique.
#[inline]
fn fma_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// [`to_geodetic`] compiled for AVX2+FMA (runtime-dispatched; its generic clone is correct too,
/// only slow, since `mul_add` then calls libm).
#[multiversion(targets("x86_64+avx2+fma"))]
fn to_geodetic_fma(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    to_geodetic_impl::<true>(ell, p)
}

/// [`to_geodetic`] with Dekker's (`FMA = false`) or fused error-free products.
#[inline(always)]
fn to_geodetic_impl<const FMA: bool>(ell: &Ellipsoid, p: Ecef) -> Geodetic {
    let Ecef { x, y, z } = p;
    if x.is_nan() || y.is_nan() || z.is_nan() {
        return Geodetic {
            lat: f64::NAN,
            lon: f64::NAN,
            h: f64::NAN,
        };
    }
    if x.is_infinite() || y.is_infinite() || z.is_infinite() {
        return at_infinity(x, y, z);
    }
    let lon = longitude::<FMA>(x, y);
    if x.abs().max(y.abs()).max(z.abs()) > HUGE {
        // r itself could overflow: go straight to the far path on the scaled point.
        let (xs, ys, zs) = (x * FAR_SCALE_DOWN, y * FAR_SCALE_DOWN, z * FAR_SCALE_DOWN);
        let (lat_abs, h) = far_scaled(ell, xs.hypot(ys), zs.abs(), FAR_SCALE_DOWN);
        let lat_abs = far_latitude(ell, x, y, z).unwrap_or(lat_abs);
        let lat = if z < 0.0 { -lat_abs } else { lat_abs };
        return Geodetic { lat, lon, h };
    }
    let r = planar_radius(x, y);
    let r_lo = if FMA && fused_ok(x, y) {
        planar_radius_lo_x::<FMA>(x, y, r)
    } else {
        planar_radius_lo(x, y, r)
    };
    let (lat_abs, h) = meridian::<FMA>(ell, r, r_lo, z.abs());
    // Far points (the test of `meridian`, off the axis): the correctly rounded direction latitude.
    let lat_abs = if r != 0.0 && r.max(z.abs()) * ell.s.inv_unit > FAR_IN_A {
        far_latitude(ell, x, y, z).unwrap_or(lat_abs)
    } else {
        lat_abs
    };
    // z = -0 counts as +0: the focal-disk and centre conventions return the positive latitude.
    let lat = if z < 0.0 { -lat_abs } else { lat_abs };
    Geodetic { lat, lon, h }
}

/// `atan2(y, x)`: the inlined [`atan2_acc`] (within 2^-65 relative before its rounding) where the
/// batch kernel uses it too, libm's elsewhere (both zero, tiny or huge), so batch = scalar.
#[inline(always)]
fn longitude<const FMA: bool>(x: f64, y: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if m > 1e-140 && m < 1e140 {
        if FMA && fused_ok(x, y) {
            atan2_acc::<true>(y, x)
        } else {
            atan2_acc::<false>(y, x)
        }
    } else {
        y.atan2(x)
    }
}

/// Whether fused and Dekker products agree on `x`, `y` (each zero or above 1e-140 in magnitude,
/// so that no error term of `x x`, `y y` or of the atan2 reduction underflows), given the caller's
/// range test `max(|x|, |y|) < 1e140`.
#[inline(always)]
fn fused_ok(x: f64, y: f64) -> bool {
    let n = x.abs().min(y.abs());
    (n == 0.0) | (n > 1e-140)
}

/// [`planar_radius_lo`] inside its range, with fused (`true`) or Dekker's products.
#[inline(always)]
fn planar_radius_lo_x<const FMA: bool>(x: f64, y: f64, r: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if !(m > 1e-140 && m < 1e140) {
        return 0.0;
    }
    planar_radius_lo_unchecked_x::<FMA>(x, y, r)
}

/// `hypot(x, y)`, with the cheap form where the squares can neither overflow nor lose digits.
#[inline]
fn planar_radius(x: f64, y: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if m > 1e-140 && m < 1e140 {
        (x * x + y * y).sqrt()
    } else {
        x.hypot(y)
    }
}

/// `hypot(x, y) - r` for `r` the rounded radius, so that `r + r_lo` is the radius to about 2^-104
/// (zero outside the range where the error-free products cannot underflow or overflow).
#[inline]
fn planar_radius_lo(x: f64, y: f64, r: f64) -> f64 {
    let m = x.abs().max(y.abs());
    if !(m > 1e-140 && m < 1e140) {
        return 0.0;
    }
    planar_radius_lo_unchecked(x, y, r)
}

/// The body of [`planar_radius_lo`] without its range test.
#[inline(always)]
fn planar_radius_lo_unchecked(x: f64, y: f64, r: f64) -> f64 {
    planar_radius_lo_unchecked_x::<false>(x, y, r)
}

/// [`planar_radius_lo_unchecked`] with fused (`true`) or Dekker's products.
#[inline(always)]
fn planar_radius_lo_unchecked_x<const FMA: bool>(x: f64, y: f64, r: f64) -> f64 {
    let (px, ex) = two_prod_x::<FMA>(x, x);
    let (py, ey) = two_prod_x::<FMA>(y, y);
    let (s1, e1) = two_sum(px, py);
    // r = sqrt(s1) rounded (as `planar_radius` and the batch form it), so s1 - r^2 is a double
    // (the remainder of a correctly rounded square root is representable) and both forms compute it
    // exactly: the fused one in one rounding, Dekker's as (s1 - rr) - rre, where s1 - rr is exact
    // (Sterbenz: rr is within an ulp of s1).
    let res = if FMA {
        (-r).mul_add(r, s1)
    } else {
        let (rr, rre) = two_prod(r, r);
        (s1 - rr) - rre
    };
    (res + (e1 + ex + ey)) / (2.0 * r)
}

/// The documented limit for infinite inputs (no NaN among them).
fn at_infinity(x: f64, y: f64, z: f64) -> Geodetic {
    let dir = |v: f64| {
        if v.is_infinite() {
            v.signum()
        } else {
            0.0
        }
    };
    let (dx, dy, dz) = (dir(x), dir(y), dir(z));
    Geodetic {
        lat: dz.atan2(dx.hypot(dy)),
        lon: dy.atan2(dx),
        h: f64::INFINITY,
    }
}

/// Latitude (>= 0) and height for the meridian point `(r + r_lo, z)`, `r >= 0`, `z >= 0`, finite.
#[inline(always)]
pub(crate) fn meridian<const FMA: bool>(ell: &Ellipsoid, r: f64, r_lo: f64, z: f64) -> (f64, f64) {
    let sc = &ell.s;
    if r == 0.0 {
        // On the axis (and at the centre): the pole on the same side is nearest.
        return (FRAC_PI_2, (z - ell.b) - ell.b_lo);
    }
    let m = r.max(z);
    if m * sc.inv_unit > FAR_IN_A {
        return far(ell, r, z);
    }
    let rs = r * sc.inv_unit;
    let rs_lo = r_lo * sc.inv_unit;
    let zs = z * sc.inv_unit;
    if ell.e2 == 0.0 {
        // Sphere: the foot is the radial projection.
        return (zs.atan2(rs), (rs.hypot(zs) - sc.a) * sc.unit);
    }
    if z == 0.0 {
        return equatorial_plane(ell, rs, rs_lo);
    }
    if zs < 1e-200 && zs < 1e-30 * rs && rs >= 2.0 * sc.ae2 {
        return near_equatorial_plane(ell, rs, rs_lo, zs);
    }
    if sc.fast_lane {
        let f = fast_lane::<FMA>(ell, rs, rs_lo, zs);
        if f.ok {
            let (lat, decided) = fast_latitude::<FMA>(&f);
            if decided {
                return (lat, f.h);
            }
        }
    }
    meridian_general(ell, rs, rs_lo, zs)
}

/// The latitude of a certified fast lane, and whether its rounding is decided: the `atan2` of the
/// normal stopped before its final rounding, then [`rounding_decided`] with the lane's bound plus
/// the `atan2`'s own. Where it is not decided (the exact latitude may lie within that bound of a
/// midpoint between two doubles) the caller takes the general path.
#[inline(always)]
pub(crate) fn fast_latitude<const FMA: bool>(f: &FastLane) -> (f64, bool) {
    let kf = atan2_index_f64(f.nz, f.nx);
    let k = table_slot(kf);
    let parts = atan2_parts::<FMA>(f.nz, f.nx, kf, ATAN_K64_HI[k], ATAN_K64_LO[k], f.corr);
    fast_latitude_rounded(&parts, f.err)
}

/// The rounded latitude from its unrounded parts (positive: `nz > 0`), and whether the rounding is
/// decided given the lane's bound `err_lane`.
#[inline(always)]
pub(crate) fn fast_latitude_rounded(parts: &AtanParts, err_lane: f64) -> (f64, bool) {
    // Knuth's sum, not Dekker's: the tail carries the Newton step's correction, which can exceed a
    // latitude within 1e-6 rad of the equator.
    let (hi, lo) = two_sum(parts.hi, parts.tail);
    (hi, rounding_decided(hi, lo, err_lane + parts.err))
}

/// The certified general path for a meridian point in scaled units (`rs, zs > 0`, not far).
#[inline(never)]
fn meridian_general(ell: &Ellipsoid, rs: f64, rs_lo: f64, zs: f64) -> (f64, f64) {
    // Sofair's closed form is accurate to 5e-15 rad (measured on the 3,106 vectors), well inside
    // the polishing step's quadratic convergence; anything it cannot certify goes to the core solver.
    let (c, s) = match sofair_foot(ell, rs, zs) {
        Some(cs) => cs,
        None => core_foot(ell, rs, zs),
    };
    let pol = polish(ell, rs, rs_lo, zs, c, s);
    // Safety net: the first-order norm corrections in `polish` and `finish` need a pair within
    // 1e-9 of the unit circle; should the closed form ever miss that, the core solver decides.
    let pol = if pol.dn.abs() < 1e-9 {
        pol
    } else {
        let (c, s) = core_foot(ell, rs, zs);
        polish(ell, rs, rs_lo, zs, c, s)
    };
    finish(ell, rs, rs_lo, zs, pol)
}

/// A reduced-latitude pair `(c + c_lo, s + s_lo)` of the foot, `c^2 + s^2 = 1 + dn` (to about
/// 2^-104; the pair need not be a unit vector: every use is homogeneous or corrects by `dn`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pair {
    pub c: f64,
    pub c_lo: f64,
    pub s: f64,
    pub s_lo: f64,
    pub dn: f64,
}

/// The pair `(c, s)` turned by the Newton step `d = g/g'` (with `inv_gp = 1/g'`) and `gpp = g''`,
/// to second order: the root lies at `beta - d - g'' d^2/(2 g') + O(d^3)`.
/// The turned pair is kept as double-doubles (the products `s delta`, `c delta` are rounded, an
/// error below `2^-53 |delta|`), and its norm defect is `(1 + dn)(1 + delta^2) - 1`.
#[inline(always)]
fn newton_turn(c: f64, s: f64, dn: f64, d: f64, inv_gp: f64, gpp: f64) -> Pair {
    let delta = d + (0.5 * gpp) * (d * d) * inv_gp;
    let (c1, c1_lo) = two_sum(c, s * delta);
    let (s1, s1_lo) = two_sum(s, -(c * delta));
    Pair {
        c: c1,
        c_lo: c1_lo,
        s: s1,
        s_lo: s1_lo,
        dn: dn + delta * delta,
    }
}

/// A last Newton step on (1) with the residual evaluated in double-double (error-free products and
/// sums), so the root is found to the rounding of beta itself rather than to the rounding of the
/// terms of g, which in the core are 30 times larger than g'. Returns the turned pair (see
/// [`newton_turn`]); keeps `(c, s)` if the step is not usable (g' = 0 at the focal-disk edge).
#[inline]
fn polish(ell: &Ellipsoid, rh: f64, rl: f64, z: f64, c: f64, s: f64) -> Pair {
    let sc = &ell.s;
    let (p1, e1) = two_prod(rh, s);
    let e1 = e1 + rl * s;
    let (kz, kz_e) = two_prod(sc.k, z);
    let kz_lo = kz_e + sc.k_lo * z;
    let (p2, e2) = two_prod(kz, c);
    let e2 = e2 + kz_lo * c;
    let (sc_hi, sc_e) = two_prod(s, c);
    let (p3, e3) = two_prod(sc.ae2, sc_hi);
    let e3 = e3 + sc.ae2 * sc_e + sc.ae2_lo * sc_hi;
    // (c, s) is a unit vector only to a few ulp: g must be homogeneous of degree 1 in (c, s) or
    // that error (times a e^2, the largest term in the core) moves the root. With nu^2 = c^2 + s^2 =
    // 1 + dn, the degree-2 term is divided by nu, i.e. multiplied by 1 - dn/2.
    let dn = norm_defect(c, s);
    let e3 = e3 - 0.5 * dn * p3;
    let (t1, t1e) = two_sum(p1, -p2);
    let (t2, t2e) = two_sum(t1, -p3);
    let g = t2 + (((t2e + t1e) + e1) - e2 - e3);
    let gp = rh * c + kz * s - sc.ae2 * (c - s) * (c + s);
    let gpp = kz * c - rh * s + 4.0 * sc.ae2 * sc_hi;
    let inv_gp = 1.0 / gp;
    let d = g * inv_gp;
    let turned = newton_turn(c, s, dn, d, inv_gp, gpp);
    if turned.c >= 0.0
        && turned.s >= 0.0
        && turned.c.is_finite()
        && turned.s.is_finite()
        && d.abs() < 1e-3
    {
        turned
    } else {
        Pair {
            c,
            c_lo: 0.0,
            s,
            s_lo: 0.0,
            dn,
        }
    }
}

/// Below this (in units of `ell.s.unit`) a meridian coordinate skips the fast lane, so that none of
/// its double-double products can reach the subnormal range and lose its exactness.
const FAST_MIN: f64 = 1e-100;

/// Bound on the error Newton's step may leave for the fast lane to accept it (rad): 1/300 of the
/// 3e-16 latitude target, so the result is the rounding of the exact root for all practical purposes.
const NEWTON_TOL: f64 = 1e-18;

/// Fast front end of the main path: one Bowring (1976) iteration (two square roots, two divisions,
/// no trigonometry) as the starting pair, then the double-double Newton step of [`polish`], whose
/// own size certifies the result a posteriori (see [`polish_cert`]). Returns the normal's direction,
/// the height, and whether the certificate holds; where it does not (deep inside the Earth, the
/// core, near the focal disk), the caller takes the general path. Branch-free.
#[inline(always)]
pub(crate) fn fast_lane<const FMA: bool>(
    ell: &Ellipsoid,
    rs: f64,
    rs_lo: f64,
    zs: f64,
) -> FastLane {
    let sc = &ell.s;
    // Bowring's start: tan(beta0) = z/(k r), as a unit pair.
    let u0 = sc.k * rs;
    let inv0 = 1.0 / (u0 * u0 + zs * zs).sqrt();
    let (c0, s0) = (u0 * inv0, zs * inv0);
    // tan(phi) = (z + e'^2 b sin^3 beta0)/(r - e^2 a cos^3 beta0), tan(beta1) = k tan(phi).
    let num = zs + (ell.ep2 * sc.b) * (s0 * s0 * s0);
    let den = rs - sc.ae2 * (c0 * c0 * c0);
    let v1 = sc.k * num;
    let inv1 = 1.0 / (den * den + v1 * v1).sqrt();
    let (c, s) = (den * inv1, v1 * inv1);
    let step = polish_cert::<FMA>(ell, rs, rs_lo, zs, c, s);
    // The normal and the height at beta0 do not wait for the Newton step: they are corrected for
    // it afterwards, to second order (both are smooth in beta, and the step is at most 1e-6).
    let pair0 = Pair {
        c,
        c_lo: 0.0,
        s,
        s_lo: 0.0,
        dn: step.dn,
    };
    let f0 = finish_dd_parts::<FMA>(ell, rs, rs_lo, zs, pair0);
    let delta = step.delta;
    // dlat/dbeta = a b nu^2/|N|^2 and d2lat/dbeta2 = -2 (dlat/dbeta) (a^2 - b^2) s c/|N|^2 for the
    // pair (c, s) of norm nu; beta* = beta0 - delta.
    let inv_n2 = f0.inv_n * f0.inv_n;
    let dlat = sc.ab * (1.0 + step.dn) * inv_n2;
    let d2lat = -2.0 * dlat * sc.c2 * (s * c) * inv_n2;
    let corr = f0.corr + (0.5 * d2lat * (delta * delta) - dlat * delta);
    // The height is the distance to the tangent at the foot, H(beta), stationary at the root with
    // H'' = -(dlat/dbeta) (|F'| + (dlat/dbeta) h), |F'| = |N|/nu: H* = H(beta0) - H'' delta^2/2.
    let h_corr = 0.5 * dlat * (f0.n * (1.0 - 0.5 * step.dn) + dlat * f0.q) * (delta * delta);
    let h = (f0.q + (f0.q_lo + h_corr)) * sc.unit;
    let (nx, nz) = (f0.nx, f0.nz);
    let ok = step.cert & (rs > FAST_MIN) & (zs > FAST_MIN) & (step.dn.abs() < 1e-9) & h.is_finite();
    // The step's own bound, and the rounding of `corr` into the atan2's tail (2^-52 |corr|).
    let err = root_error_bound(step.ad, sc.a * sc.inv_b) + TWO_M52 * corr.abs();
    FastLane {
        nx,
        nz,
        corr,
        h,
        err,
        ok,
    }
}

/// 2^-52.
const TWO_M52: f64 = 1.0 / (1u64 << 52) as f64;

/// What [`fast_lane`] returns: the normal `(nx, nz)` of the foot and the first-order change of its
/// angle `corr` (the latitude is `atan2(nz, nx) + corr`), the height, a bound `err` (rad) on the
/// error of that latitude from the root and the turn (the `atan2`'s own error and its final
/// rounding come on top), and whether the certificate holds.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FastLane {
    pub nx: f64,
    pub nz: f64,
    pub corr: f64,
    pub h: f64,
    pub err: f64,
    pub ok: bool,
}

/// The Newton step of [`polish`] with an a-posteriori certificate instead of the fallback (the
/// pair is not turned: the caller corrects the normal and the height for the step). With `d` the Newton step
/// from beta0, `M = r + k z + 4 a e^2` bounds |g''| and |g'''| everywhere; if `4 |d| M <= |g'|`,
/// then |g'| >= |g'(beta0)|/2 on `[beta0 - 2|d|, beta0 + 2|d|]`, the root lies there, and the
/// first-order step leaves at most `2 (|g''(beta0)| + 2 |d| M) d^2 / |g'(beta0)|` (Newton's
/// remainder; the second-order turn of [`newton_turn`] leaves less). The certificate asks that
/// bound to be below [`NEWTON_TOL`], `|d| <= 1e-6` (so the rotation by atan(d) instead of d errs by
/// d^3/3 < 4e-19) and the result to stay strictly in the first quadrant (the unique root in
/// (0, pi/2), not one of the other normals).
#[inline(always)]
fn polish_cert<const FMA: bool>(
    ell: &Ellipsoid,
    rh: f64,
    rl: f64,
    z: f64,
    c: f64,
    s: f64,
) -> NewtonStep {
    let sc = &ell.s;
    let (p1, e1) = two_prod_x::<FMA>(rh, s);
    let e1 = e1 + rl * s;
    let (kz, kz_e) = two_prod_x::<FMA>(sc.k, z);
    let kz_lo = kz_e + sc.k_lo * z;
    let (p2, e2) = two_prod_x::<FMA>(kz, c);
    let e2 = e2 + kz_lo * c;
    let (sc_hi, sc_e) = two_prod_x::<FMA>(s, c);
    let (p3, e3) = two_prod_x::<FMA>(sc.ae2, sc_hi);
    let e3 = e3 + sc.ae2 * sc_e + sc.ae2_lo * sc_hi;
    let dn = norm_defect_x::<FMA>(c, s);
    let e3 = e3 - 0.5 * dn * p3;
    let (t1, t1e) = two_sum(p1, -p2);
    let (t2, t2e) = two_sum(t1, -p3);
    let g = t2 + (((t2e + t1e) + e1) - e2 - e3);
    let gp = rh * c + kz * s - sc.ae2 * (c - s) * (c + s);
    let inv_gp = 1.0 / gp;
    let d = g * inv_gp;
    let gpp = kz * c - rh * s + 4.0 * sc.ae2 * sc_hi;
    // The root lies at beta0 - delta + O(d^3) (see `newton_turn`).
    let delta = d + (0.5 * gpp) * (d * d) * inv_gp;
    let m = rh + kz + 4.0 * sc.ae2;
    let ad = d.abs();
    let agp = gp.abs();
    let cert = (ad <= 1e-6)
        & (4.0 * ad * m <= agp)
        & (2.0 * (gpp.abs() + 2.0 * ad * m) * (d * d) <= NEWTON_TOL * agp)
        & (c + s * delta > 0.0)
        & (s - c * delta > 0.0)
        & (m <= MAX_M_OVER_GP * agp);
    NewtonStep {
        delta,
        dn,
        ad,
        cert,
    }
}

/// The certified Newton step of [`polish_cert`]: the root is at `beta0 - delta`, `dn` is the norm
/// defect `c^2 + s^2 - 1` of the pair at beta0, `ad = |d|` the first-order step.
#[derive(Debug, Clone, Copy)]
struct NewtonStep {
    delta: f64,
    dn: f64,
    ad: f64,
    cert: bool,
}

/// The certificate of [`polish_cert`] also asks `M <= 4 |g'|` (every point of the benchmark sets and
/// every public vector outside the core meets it), which bounds the constants of
/// [`root_error_bound`].
const MAX_M_OVER_GP: f64 = 4.0;

/// Bound (rad) on the latitude of the pair turned by [`newton_turn`] against the exact one, for a
/// step `d` (`ad = |d|`) that passed the certificate of [`polish_cert`]; `a_over_b` is `a/b`, the
/// largest `d(lat)/d(beta) = a b/|N|^2`.
///
/// With `e = beta0 - beta*`, Taylor's theorem gives `e = d + (g''/(2g')) e^2 - g'''(xi) e^3/(6g')`.
/// Write `A = |g''|/(2|g'|)` and `B = M/(6|g'|)` (`|g''|, |g'''| <= M`, so `A <= 2`, `B <= 2/3` under
/// `M <= 4|g'|`). The certificate puts `|e| <= 2|d|`, so `|e - d| <= 4A d^2 + 8B|d|^3`, and the
/// second-order step `delta = d + (g''/(2g')) d^2` leaves
/// `|e - delta| <= A |e^2 - d^2| + B|e|^3 <= (12A^2 + 8B + 24AB|d|) |d|^3 <= 53.4 |d|^3`
/// (`|d| <= 1e-6`). The latitude is then moved by the second-order Taylor step in beta, which
/// leaves `|lat'''| |delta|^3/6`: with `q = a/b`, `lat' = q/w`, `w = 1 + (q^2 - 1) sin^2(beta)`,
/// differentiating twice gives `|lat'''| <= 2 q (q^2 - 1)(1/w^2 + 4 cos^2(beta)/w^2) <= 10 q (q^2 - 1)`,
/// so `(5/3) q (q^2 - 1) |delta|^3` (0.011 |d|^3 on WGS84, 56 |d|^3 for b/a = 0.3). The arithmetic adds: `g'` rounded to `2^-50.5 M` absolute and
/// `d = g/g'` with two more roundings (relative `2^-50 M/|g'| <= 2^-48` on d), the product
/// `(dlat/dbeta) delta` and its factors (`2^-51 |delta|`), and the double-double residual `g`
/// (below `2^-103 M`, so `2^-101` on d): `6 * 2^-48 |d| + 2^-100` covers these. The factor 1.01
/// absorbs the rounding of the bound.
#[inline(always)]
fn root_error_bound(ad: f64, a_over_b: f64) -> f64 {
    const TWO_M48: f64 = 1.0 / (1u64 << 48) as f64;
    const TWO_M100: f64 = TWO_M48 * TWO_M48 / (1u64 << 4) as f64;
    let scale = 1.01 * a_over_b;
    // 53.4 for the root, (5/3) q (q^2 - 1) for the third-order term of the latitude's step (|delta|
    // is at most 1.000001 |d|, absorbed by 54 - 53.4).
    let k3 = 54.0 + (5.0 / 3.0) * a_over_b * (a_over_b * a_over_b - 1.0);
    (ad * (k3 * (ad * ad) + 6.0 * TWO_M48) + TWO_M100) * scale
}

/// Latitude and height from the reduced-latitude pair of the foot (general path).
///
/// Latitude is `atan2(a s, b c)` on the double-double normal of [`finish_dd`], within about 2^-65
/// relative of the exact latitude before its single rounding: no division by cos, no arcsin.
/// Where a component of the normal is below 1e-200 (the error-free products of the inlined
/// `atan2` would underflow) libm's `atan2` of the rounded normal is used instead.
#[inline]
fn finish(ell: &Ellipsoid, rs: f64, rs_lo: f64, zs: f64, pair: Pair) -> (f64, f64) {
    let (nx, nz, corr, h) = finish_dd::<false>(ell, rs, rs_lo, zs, pair);
    let lat = if nx.min(nz) > 1e-200 {
        atan2_acc_corr::<false>(nz, nx, corr)
    } else {
        nz.atan2(nx)
    };
    (lat, h)
}

/// The normal `N = (b c, a s)` (rounded, with the first-order change of its angle from the low
/// parts, `corr`, for [`atan2_acc_corr`]) and the height.
///
/// With the foot `F = (a c, b s)/nu` on the ellipse, `F . N = a b nu` exactly, so
/// `h = (p . N - a b nu)/|N|`: no support-function square root. `p . N - a b nu` and `|N|` are
/// formed in double-double (both terms of the difference are of the size of a while h may be much
/// smaller), and the quotient is rounded once, so h is within about half an ulp of its exact value.
#[inline(always)]
fn finish_dd<const FMA: bool>(
    ell: &Ellipsoid,
    rs: f64,
    rs_lo: f64,
    zs: f64,
    pair: Pair,
) -> (f64, f64, f64, f64) {
    let f = finish_dd_parts::<FMA>(ell, rs, rs_lo, zs, pair);
    (f.nx, f.nz, f.corr, (f.q + f.q_lo) * ell.s.unit)
}

/// The pieces of [`finish_dd`]: the rounded normal, `corr`, the height in scaled units before its
/// rounding (`q + q_lo`), and `|N|`, `1/|N|` (rounded).
#[derive(Debug, Clone, Copy)]
struct Finish {
    nx: f64,
    nz: f64,
    corr: f64,
    q: f64,
    q_lo: f64,
    n: f64,
    inv_n: f64,
}

/// The body of [`finish_dd`].
#[inline(always)]
fn finish_dd_parts<const FMA: bool>(
    ell: &Ellipsoid,
    rs: f64,
    rs_lo: f64,
    zs: f64,
    pair: Pair,
) -> Finish {
    let sc = &ell.s;
    let Pair {
        c,
        c_lo,
        s,
        s_lo,
        dn,
    } = pair;
    let (nx, nx_e) = two_prod_x::<FMA>(sc.b, c);
    let nx_lo = nx_e + (sc.b_lo * c + sc.b * c_lo);
    let (nz, nz_e) = two_prod_x::<FMA>(sc.a, s);
    let nz_lo = nz_e + sc.a * s_lo;
    let (p1, e1) = two_prod_x::<FMA>(rs, nx);
    let (p2, e2) = two_prod_x::<FMA>(zs, nz);
    let (num, num_e) = two_sum(p1, p2);
    let num_lo = num_e + e1 + e2 + rs * nx_lo + zs * nz_lo + rs_lo * nx;
    let (diff, diff_e) = two_sum(num, -sc.ab);
    let diff_lo = diff_e + num_lo - sc.ab_lo - 0.5 * dn * sc.ab;
    // |N|^2 and |N| as double-doubles.
    let (xx, xx_e) = two_prod_x::<FMA>(nx, nx);
    let (zz, zz_e) = two_prod_x::<FMA>(nz, nz);
    let (n2, n2_e) = two_sum(xx, zz);
    let n2_lo = n2_e + (xx_e + zz_e) + 2.0 * (nx * nx_lo + nz * nz_lo);
    let n = n2.sqrt();
    let inv_n = 1.0 / n;
    let (nn, nn_e) = two_prod_x::<FMA>(n, n);
    let n_lo = (((n2 - nn) - nn_e) + n2_lo) * (0.5 * inv_n);
    // h = (diff + diff_lo)/(n + n_lo), one rounding: q, then the exact remainder.
    let d_hi = diff + diff_lo;
    let d_lo = diff_lo - (d_hi - diff);
    let q = d_hi * inv_n;
    let (qn, qn_e) = two_prod_x::<FMA>(q, n);
    let r = ((d_hi - qn) - qn_e) + (d_lo - q * n_lo);
    let corr = (nx * nz_lo - nz * nx_lo) * (inv_n * inv_n);
    Finish {
        nx,
        nz,
        corr,
        q,
        q_lo: r * inv_n,
        n,
        inv_n,
    }
}

/// Exact answer on the equatorial plane (`z = 0`, `r > 0`), `rs + rs_lo` in scaled units.
fn equatorial_plane(ell: &Ellipsoid, rs: f64, rs_lo: f64) -> (f64, f64) {
    let sc = &ell.s;
    if rs >= 2.0 * sc.ae2 {
        // Well outside the focal disk: the foot is (a, 0). Also keeps `rs/ae2` below, which
        // overflows Dekker's split on a near-sphere, out of this case.
        return (0.0, ((rs - sc.a) + rs_lo) * sc.unit);
    }
    // cos(beta) = r/(a e^2) in double-double: near the focal-disk edge 1 - cos(beta) cancels.
    let c = rs / sc.ae2;
    let (p, e) = two_prod(c, sc.ae2);
    let c_lo = (((rs - p) - e) + rs_lo - c * sc.ae2_lo) / sc.ae2;
    let one_m_c = (1.0 - c) - c_lo;
    if one_m_c <= 0.0 {
        return (0.0, ((rs - sc.a) + rs_lo) * sc.unit);
    }
    // Inside the focal disk: two mirror feet; we return the northern one.
    let s = (one_m_c * (1.0 + c)).sqrt();
    let pair = Pair {
        c,
        c_lo,
        s,
        s_lo: 0.0,
        dn: norm_defect(c, s) + 2.0 * c * c_lo,
    };
    finish(ell, rs, rs_lo, 0.0, pair)
}

/// Sofair (2000), revised formulas, with the radicand and `w` rewritten without cancellation and
/// the divisions shared (one reciprocal of `sqrt(q)`, one of `2 (c + u)(sqrt(t^2 + v) + t)`).
/// Returns the foot's `(X/a, Z/b) = (cos(beta), sin(beta))`, or `None` where `q <= 0` (the formula
/// does not apply) or q is too close to 0 to carry digits. `rs`, `zs` > 0 in scaled units.
#[inline]
pub(crate) fn sofair_foot(ell: &Ellipsoid, rs: f64, zs: f64) -> Option<(f64, f64)> {
    let (c, s, ok) = sofair_lane(ell, rs, zs);
    if ok {
        Some((c, s))
    } else {
        None
    }
}

/// Branch-free body of [`sofair_foot`]: always returns a pair, and whether it is usable (q above
/// its threshold, the foot finite and in the first quadrant). The `(1, 0)` fallback for a foot
/// that underflowed is selected, not branched to.
#[inline(always)]
fn sofair_lane(ell: &Ellipsoid, rs: f64, zs: f64) -> (f64, f64, bool) {
    let sc = &ell.s;
    // Sofair: p = |z0|/eps^2, s = r0^2/(e^2 eps^2), q = p^2 - b^2 + s.
    let p = zs * sc.inv_ep2;
    let s_ = rs * rs * sc.inv_e2ep2;
    let q_raw = p * p - sc.b2 + s_;
    // Below this, q is within a few roundings of zero and u = p/sqrt(q) carries no digits.
    // Not finite: e^2 e'^2 underflowed (a near-sphere, 1/f above about 1e154); the core solver decides.
    let q_ok = q_raw > 1e-6 * sc.b2 && q_raw.is_finite();
    let q = if q_ok { q_raw } else { sc.b2 };
    let sqrt_q = q.sqrt();
    let inv_sqrt_q = 1.0 / sqrt_q;
    let inv_q = inv_sqrt_q * inv_sqrt_q;
    // u = p/sqrt(q), v = b^2 u^2/q, P = 27 v s/q.
    let u = p * inv_sqrt_q;
    let v = sc.b2 * u * u * inv_q;
    let big_p = 27.0 * v * s_ * inv_q;
    let sqrt_p = big_p.sqrt();
    let m = (big_p + 1.0).sqrt() + sqrt_p;
    let cbrt_m = cbrt_ge1(m);
    // Q = (sqrt(P+1) + sqrt(P))^(2/3).
    let big_q = cbrt_m * cbrt_m;
    // 2t - 1 = (Q - 1)^2/(3Q) with Q - 1 = 2 sqrt(P) m/(Q^2 + Q + 1): no cancellation at P -> 0.
    let den = big_q * big_q + big_q + 1.0;
    let two_t_m1 = 4.0 * big_p * m * m / (3.0 * big_q * den * den);
    let t = 0.5 + 0.5 * two_t_m1;
    // c = sqrt(u^2 - 1 + 2t); w = (c - u)/2 = (2t - 1)/(2(c + u)).
    let c = (u * u + two_t_m1).sqrt();
    let cu = c + u;
    let st = (t * t + v).sqrt() + t;
    let inv = 1.0 / (2.0 * cu * st);
    // Products grouped so that no intermediate underflows when z (hence u, v) is tiny.
    let w = two_t_m1 * (st * inv);
    // sqrt(t^2+v) - u w - t/2 - 1/4 == v/(sqrt(t^2+v) + t) + w^2 (a sum of positive terms).
    let radicand = 2.0 * v * (cu * inv) + w * w;
    let foot_z = sqrt_q * (w + radicand.sqrt());
    // Normal condition r = X (1 + lambda/a^2), z = Z (1 + lambda/b^2), solved for X; this replaces
    // the paper's arcsin closing, which loses up to 1e-5 rad near the axis.
    let foot_r = rs * foot_z / (foot_z + sc.k2 * (zs - foot_z));
    // z so small that Sofair's squares underflowed (or c + u = 0): the foot is on the equator to
    // first order, and the polishing step supplies the rest exactly.
    let underflow = !(foot_z > 0.0 && foot_z.is_finite());
    let (c0, s0) = if underflow {
        (1.0, 0.0)
    } else {
        (foot_r * sc.inv_a, foot_z * sc.inv_b)
    };
    let ok = q_ok && c0 >= 0.0 && s0 >= 0.0 && c0.is_finite() && s0.is_finite();
    (c0, s0, ok)
}

/// `c^2 + s^2 - 1`, computed without rounding error beyond 2^-104.
#[inline(always)]
fn norm_defect(c: f64, s: f64) -> f64 {
    norm_defect_x::<false>(c, s)
}

/// [`norm_defect`] with Dekker's (`false`) or fused (`true`) products (same bits).
#[inline(always)]
fn norm_defect_x<const FMA: bool>(c: f64, s: f64) -> f64 {
    let (cc, cce) = two_prod_x::<FMA>(c, c);
    let (ss, sse) = two_prod_x::<FMA>(s, s);
    let (nu2, nu2e) = two_sum(cc, ss);
    (nu2 - 1.0) + (nu2e + cce + sse)
}

/// Safeguarded Newton on (1) within its bracket: exact in the core (`q <= 0`) down to subnormals.
/// Returns `(cos(beta), sin(beta))`. `rs`, `zs` > 0 in scaled units.
pub(crate) fn core_foot(ell: &Ellipsoid, rs: f64, zs: f64) -> (f64, f64) {
    let e = ell.s.ae2;
    let kz = ell.s.k * zs;
    // Which half of [0, pi/2] holds the root: the sign of g at pi/4.
    let g_mid = (rs - kz) * FRAC_1_SQRT_2 - 0.5 * e;
    // Near the pole the variable is theta = pi/2 - beta, so it keeps full relative precision.
    let polar = g_mid < 0.0;
    let pair = |theta: f64| {
        let (st, ct) = theta.sin_cos();
        if polar {
            (st, ct)
        } else {
            (ct, st)
        }
    };
    // A function of theta that increases through the root: g itself, or -g in the polar variable.
    let eval = |theta: f64| {
        let (c, s) = pair(theta);
        let g = rs * s - kz * c - e * s * c;
        let gp = rs * c + kz * s - e * (c - s) * (c + s);
        (if polar { -g } else { g }, gp)
    };
    let mut lo = 0.0_f64;
    let mut hi = FRAC_PI_4;
    // Starting points from the linearised equation at each end.
    let mut theta = if polar {
        (rs / (e + kz)).min(FRAC_1_SQRT_2).asin()
    } else if rs > e {
        (kz / (rs - e)).atan().min(FRAC_PI_4)
    } else {
        0.5 * FRAC_PI_4
    };
    for _ in 0..CORE_MAX_ITER {
        let (f, fp) = eval(theta);
        if f == 0.0 {
            break;
        }
        if f > 0.0 {
            hi = theta;
        } else {
            lo = theta;
        }
        let mut next = theta - f / fp;
        if !(next > lo && next < hi) {
            // Newton left the bracket: halve it (geometrically when lo = 0, so tiny roots are
            // reached in a few hundred steps instead of a thousand).
            next = if lo == 0.0 {
                hi * 0.5_f64.min(hi)
            } else {
                0.5 * (lo + hi)
            };
            if !(next > lo && next < hi) {
                break;
            }
        }
        let step = (next - theta).abs();
        theta = next;
        if step <= 2.0 * f64::EPSILON * theta || hi - lo <= f64::EPSILON * hi {
            break;
        }
    }
    pair(theta)
}

/// Latitude (>= 0) of a far point (`max(r, |z|) > 2^60 a`) to the correct rounding: the direction
/// `atan2(|z|, r)` with `r` as a double-double and the first-order ellipsoid term: with `psi` the
/// direction, the geodetic latitude is `psi + e^2 (a/d) sin(psi) cos(psi)` to a relative
/// `e^2 (a/d)^2 + e^4 a/d`, below 2^-66 of the term itself (`d = |p|`). The point is first scaled
/// by a power of two to a largest coordinate in [1, 2). Returns `None` where a coordinate is so much
/// smaller than the largest that the scaled products would underflow (the caller keeps libm's
/// `atan2` of the rounded direction there).
fn far_latitude(ell: &Ellipsoid, x: f64, y: f64, z: f64) -> Option<f64> {
    let m = x.abs().max(y.abs()).max(z.abs());
    // Power of two at or below m (m is normal and finite here), and its inverse.
    let unit = f64::from_bits(m.to_bits() & 0x7ff0_0000_0000_0000);
    let scale = 1.0 / unit;
    let (xs, ys, zs) = (x * scale, y * scale, z.abs() * scale);
    let r = planar_radius(xs, ys);
    if !(r.min(zs) > 1e-200) {
        return None;
    }
    let r_lo = planar_radius_lo(xs, ys, r);
    let d2 = r * r + zs * zs;
    let d = d2.sqrt();
    // a/d in the scaled units: a * scale underflows to 0 only when the term is far below rounding.
    let a_over_d = (ell.a * scale) / d;
    let corr = -zs * r_lo / d2 + ell.e2 * a_over_d * (zs * r / d2);
    Some(atan2_acc_corr::<false>(zs, r, corr))
}

/// Latitude (>= 0) of a point next to the equatorial plane outside the focal disk
/// (`z < 1e-200` in scaled units, `z < 1e-30 r`, `r >= 2 a e^2`), to the correct rounding, and its
/// height. There `g` is linear in beta to a relative `(z/r)^2 < 1e-60`, and the normal condition gives
/// `lat = z/(r - a e^2)`, formed as a double-double quotient on `z` scaled up by 2^600 (exact) so
/// that no error term underflows; the height is the equatorial one, `r - a`.
fn near_equatorial_plane(ell: &Ellipsoid, rs: f64, rs_lo: f64, zs: f64) -> (f64, f64) {
    let sc = &ell.s;
    let (den, den_e) = two_sum(rs, -sc.ae2);
    let den_lo = den_e + (rs_lo - sc.ae2_lo);
    let up = pow2(600);
    let zb = zs * up;
    let q = zb / den;
    let (p, e) = two_prod(q, den);
    let q_lo = (((zb - p) - e) - q * den_lo) / den;
    let lat = (q + q_lo) * (1.0 / up);
    (lat, ((rs - sc.a) + rs_lo) * sc.unit)
}

/// Far path: the ellipsoid is below the rounding of the point's magnitude (`r`, `z` unscaled).
fn far(ell: &Ellipsoid, r: f64, z: f64) -> (f64, f64) {
    far_scaled(ell, r, z, 1.0)
}

/// Far path on the point scaled by the power of two `scale` (`rs = r scale`, `zs = z scale`).
fn far_scaled(ell: &Ellipsoid, rs: f64, zs: f64, scale: f64) -> (f64, f64) {
    let lat = zs.atan2(rs);
    let dist = rs.hypot(zs);
    // Subtract the ellipsoid's radius in that direction; it is at most 2^-60 of the distance.
    let (sl, cl) = lat.sin_cos();
    let radius = ell.a * ell.b / (ell.b * cl).hypot(ell.a * sl);
    (lat, (dist - radius * scale) / scale)
}

/// Points per chunk of the staged batch kernel: the scratch arrays (8 of them, 16 KB) stay in L1.
/// Measured: 256 is 5% faster than 64 or 16.
const CHUNK: usize = 256;

/// Staged batch kernel behind [`crate::to_geodetic_batch`]: bit-for-bit the scalar results.
///
/// Each stage runs over a chunk of points in its own short loop without early exits, so the
/// independent chains of neighbouring points overlap in the pipeline and the loops can use packed
/// `sqrtpd`/`divpd`. Lanes that are not on the fast path (axis, equatorial plane, far, tiny,
/// non-finite, or where the fast lane's certificate fails) are flagged and recomputed by
/// [`to_geodetic`], which then takes the same decisions, so every output is exactly what the
/// scalar call returns.
pub(crate) fn to_geodetic_staged(ell: &Ellipsoid, input: &[Ecef], out: &mut [Geodetic]) {
    if fma_available() {
        to_geodetic_staged_fma(ell, input, out);
    } else {
        to_geodetic_staged_with::<false>(ell, input, out);
    }
}

/// [`to_geodetic_staged`] compiled for AVX2+FMA (4-wide loops, fused error-free products).
#[multiversion(targets("x86_64+avx512f+avx512vl+avx512dq+avx2+fma", "x86_64+avx2+fma"))]
fn to_geodetic_staged_fma(ell: &Ellipsoid, input: &[Ecef], out: &mut [Geodetic]) {
    to_geodetic_staged_with::<true>(ell, input, out);
}

/// The staged kernel with Dekker's (`false`) or fused (`true`) products.
#[inline(always)]
pub(crate) fn to_geodetic_staged_with<const FMA: bool>(
    ell: &Ellipsoid,
    input: &[Ecef],
    out: &mut [Geodetic],
) {
    let (mut nxs, mut nzs, mut hs) = ([0.0; CHUNK], [0.0; CHUNK], [0.0; CHUNK]);
    let (mut corrs, mut errs) = ([0.0; CHUNK], [0.0; CHUNK]);
    let mut ok = [false; CHUNK];
    let (mut klat, mut klon) = ([0.0; CHUNK], [0.0; CHUNK]);
    let (mut tlat_hi, mut tlat_lo) = ([0.0; CHUNK], [0.0; CHUNK]);
    let (mut tlon_hi, mut tlon_lo) = ([0.0; CHUNK], [0.0; CHUNK]);
    for (pin, pout) in input.chunks(CHUNK).zip(out.chunks_mut(CHUNK)) {
        let w = Scratch {
            nxs: &mut nxs,
            nzs: &mut nzs,
            corrs: &mut corrs,
            errs: &mut errs,
            hs: &mut hs,
            ok: &mut ok,
            klat: &mut klat,
            klon: &mut klon,
            tlat_hi: &mut tlat_hi,
            tlat_lo: &mut tlat_lo,
            tlon_hi: &mut tlon_hi,
            tlon_lo: &mut tlon_lo,
        };
        staged_chunk::<FMA>(ell, pin, pout, w);
    }
}

/// Scratch arrays of the staged kernel, one chunk's worth each: zeroed once per batch call and
/// reused by every chunk (zeroing them per chunk cost about 36 instructions per point). Separate
/// arrays (separate stack slots, not fields of one struct) so that the compiler sees they cannot
/// overlap and vectorises the stage loops without run-time alias checks.
struct Scratch<'a> {
    nxs: &'a mut [f64; CHUNK],
    nzs: &'a mut [f64; CHUNK],
    corrs: &'a mut [f64; CHUNK],
    errs: &'a mut [f64; CHUNK],
    hs: &'a mut [f64; CHUNK],
    ok: &'a mut [bool; CHUNK],
    klat: &'a mut [f64; CHUNK],
    klon: &'a mut [f64; CHUNK],
    tlat_hi: &'a mut [f64; CHUNK],
    tlat_lo: &'a mut [f64; CHUNK],
    tlon_hi: &'a mut [f64; CHUNK],
    tlon_lo: &'a mut [f64; CHUNK],
}

#[inline(always)]
fn staged_chunk<const FMA: bool>(
    ell: &Ellipsoid,
    pin: &[Ecef],
    pout: &mut [Geodetic],
    w: Scratch<'_>,
) {
    // `min(CHUNK)` lets the compiler drop every bounds check in the stage loops.
    let n = pin.len().min(pout.len()).min(CHUNK);
    let sc = &ell.s;
    let Scratch {
        nxs,
        nzs,
        corrs,
        errs,
        hs,
        ok,
        klat,
        klon,
        tlat_hi,
        tlat_lo,
        tlon_hi,
        tlon_lo,
    } = w;
    let fast = sc.fast_lane;
    // Stage 1: meridian coordinates and the range test (the same tests as `to_geodetic` and
    // `meridian`), the fast lane (Bowring start, certified double-double Newton step, height),
    // and the table indices of both atan2 (in SIMD registers: no table access here).
    for i in 0..n {
        let p = pin[i];
        let mxy = p.x.abs().max(p.y.abs());
        let z = p.z.abs();
        let r = (p.x * p.x + p.y * p.y).sqrt();
        // `&` rather than `&&` and no branch around the low part (garbage, never used, on lanes
        // that are not `good`): the loop stays branch-free.
        let good = (mxy > 1e-140)
            & (mxy < 1e140)
            & (z > 0.0)
            & (z < HUGE)
            & (r.max(z) * sc.inv_unit <= FAR_IN_A)
            & fast
            & fused_ok(p.x, p.y);
        let r_lo = planar_radius_lo_unchecked_x::<FMA>(p.x, p.y, r);
        let f = fast_lane::<FMA>(ell, r * sc.inv_unit, r_lo * sc.inv_unit, z * sc.inv_unit);
        nxs[i] = f.nx;
        nzs[i] = f.nz;
        corrs[i] = f.corr;
        hs[i] = f.h;
        errs[i] = f.err;
        ok[i] = good & f.ok;
        klat[i] = atan2_index_f64(f.nz, f.nx);
        klon[i] = atan2_index_f64(p.y, p.x);
    }
    // Stage 3: latitude and longitude with the inlined atan2, its table gathered in a loop of its
    // own (loads only) so that the arithmetic stays in SIMD registers (garbage, never used, on
    // lanes that are not `ok`; nothing here can panic: the indices lie in 0..=64).
    for i in 0..n {
        let (kt, kn) = (table_slot(klat[i]), table_slot(klon[i]));
        tlat_hi[i] = ATAN_K64_HI[kt];
        tlat_lo[i] = ATAN_K64_LO[kt];
        tlon_hi[i] = ATAN_K64_HI[kn];
        tlon_lo[i] = ATAN_K64_LO[kn];
    }
    for i in 0..n {
        let p = pin[i];
        let (kt, kn) = (klat[i], klon[i]);
        let parts = atan2_parts::<FMA>(nzs[i], nxs[i], kt, tlat_hi[i], tlat_lo[i], corrs[i]);
        let (lat_abs, decided) = fast_latitude_rounded(&parts, errs[i]);
        ok[i] &= decided;
        nxs[i] = if p.z < 0.0 { -lat_abs } else { lat_abs };
        nzs[i] = atan2_rest::<FMA>(p.y, p.x, kn, tlon_hi[i], tlon_lo[i], 0.0);
    }
    // Stage 4: store every lane without a branch, then redo the (rare) lanes that need the
    // general function.
    for i in 0..n {
        pout[i] = Geodetic {
            lat: nxs[i],
            lon: nzs[i],
            h: hs[i],
        };
    }
    for i in 0..n {
        if !ok[i] {
            pout[i] = to_geodetic(ell, pin[i]);
        }
    }
}

#[cfg(test)]
mod tests;
