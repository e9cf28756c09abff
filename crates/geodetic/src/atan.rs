//! Branch-free, table-driven `atan2` to within 0.51 ulp, in plain arithmetic so that the batch
//! kernel's loops can keep it in SIMD registers (libm's `atan2` is an opaque call per lane).
//!
//! With `t = min(|x|, |y|)/max(|x|, |y|)` and `c = k/64` the nearest table point, `atan(t) =
//! atan(c) + atan(u)` with `u = (t - c)/(1 + t c)`, `|u| <= 1/128`. The numerator and denominator of
//! `u` are formed error-free (Dekker products, Sterbenz subtraction), `u` as a double-double, the
//! series to `u^9`, and `atan(c)` and the octant's multiple of pi/2 are double-doubles. Before the
//! final rounding the angle is within `2^-51 |u|^3 + 2^-97 |angle|` of the exact one (below 2^-65
//! relative; [`AtanParts`] carries the bound, which the fast lane's rounding test uses).

use crate::atan_table::{ATAN_K64, FRAC_PI_2_DD, PI_DD};
use crate::dd::{fast_two_sum, two_prod_x, two_sum};

/// `atan2(y, x)` for finite `x`, `y`, with `max(|x|, |y|)` in `[1e-280, 1e280]` (so no product
/// below under- or overflows), IEEE signs of zero respected (`atan2(-0, x>0) = -0`,
/// `atan2(+-0, x<0) = +-pi`). Outside that domain the result is unspecified (not a panic).
#[inline(always)]
pub(crate) fn atan2_acc<const FMA: bool>(y: f64, x: f64) -> f64 {
    atan2_acc_corr::<FMA>(y, x, 0.0)
}

/// [`atan2_acc`] of `(y + y_lo, x + x_lo)`: `corr` is `(x y_lo - y x_lo)/(x^2 + y^2)`, the first-order
/// change of the angle, added to the result's low part before its single rounding (the second
/// order is below `(|x_lo| + |y_lo|)^2/(x^2 + y^2)`, about 2^-106 relative for double-double inputs).
#[inline(always)]
pub(crate) fn atan2_acc_corr<const FMA: bool>(y: f64, x: f64, corr: f64) -> f64 {
    let kf = atan2_index_f64(y, x);
    let k = table_slot(kf);
    atan2_rest::<FMA>(y, x, kf, ATAN_K64_HI[k], ATAN_K64_LO[k], corr)
}

/// The table index of [`atan2_acc`] (the nearest `k/64` to `min(|x|, |y|)/max(|x|, |y|)`) as an
/// integral `f64` in `[0, 64]`, without any integer conversion (so that it
/// vectorises cheaply: Rust's saturating `as i32` costs a dozen instructions per SIMD lane group).
// Not `clamp`: f64::clamp keeps a NaN, the max/min pair maps it to 0.
#[allow(clippy::manual_clamp)]
#[inline(always)]
pub(crate) fn atan2_index_f64(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let t = ax.min(ay) / ax.max(ay);
    // t*64 + 0.5 >= 0, so truncation is the floor; `max` first maps NaN (0/0) to 0, `min` keeps
    // the index in range.
    (t * 64.0 + 0.5).trunc().max(0.0).min(64.0)
}

/// The table slot of an index from [`atan2_index_f64`]: adding 2^52 puts the integer `k` exactly
/// into the low mantissa bits (no conversion instruction); `min` is for the compiler's bounds check.
#[inline(always)]
pub(crate) fn table_slot(k: f64) -> usize {
    (((k + 4_503_599_627_370_496.0).to_bits() & 127) as usize).min(64)
}

/// The high parts of [`ATAN_K64`] as an array of their own (contiguous loads in the batch).
pub(crate) const ATAN_K64_HI: [f64; 65] = {
    let mut t = [0.0; 65];
    let mut i = 0;
    while i < 65 {
        t[i] = ATAN_K64[i].0;
        i += 1;
    }
    t
};

/// The low parts of [`ATAN_K64`].
pub(crate) const ATAN_K64_LO: [f64; 65] = {
    let mut t = [0.0; 65];
    let mut i = 0;
    while i < 65 {
        t[i] = ATAN_K64[i].1;
        i += 1;
    }
    t
};

/// [`atan2_acc_corr`] given `k = atan2_index_f64(y, x)` and the table entry `ATAN_K64[k]`.
#[inline(always)]
pub(crate) fn atan2_rest<const FMA: bool>(
    y: f64,
    x: f64,
    k: f64,
    a_hi: f64,
    a_lo: f64,
    corr: f64,
) -> f64 {
    let parts = atan2_parts::<FMA>(y, x, k, a_hi, a_lo, corr);
    (parts.hi + parts.tail).copysign(y)
}

/// `atan2(|y|, x)` before its final rounding, as `hi + tail` (`|tail|` a few ulp of `hi` at most),
/// with a bound on the error of that sum against the exact angle (of the inputs plus the first-order
/// change `corr`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct AtanParts {
    /// Leading part (an exact sum of table and reduction terms).
    pub hi: f64,
    /// The rest: the low parts, the series and `corr`.
    pub tail: f64,
    /// Bound on `|hi + tail - atan2(|y|, x)|` (rad) from this function's own approximations: the
    /// series (its rounded coefficients, its Horner rounding, its truncation after u^9) and the
    /// roundings of the low parts. Not included: the error of the inputs and of `corr`.
    pub err: f64,
}

/// Bound on the error of the series `u^3 (-1/3 + u^2 (1/5 - ...))` as evaluated, relative to
/// `|u^3|` (the series itself is about `|u^3|/3`): the roundings of `u^2` and `u u^2` (2^-53
/// each on the series), of the last Horner sum and of the coefficient -1/3 (2^-53 + 2^-54), of the
/// final product (2^-53), the series taken at the rounded `u` rather than `u + u_lo`
/// (`u^2 |u_lo| <= 2^-53 |u^3|`), and the truncation after u^9 (`u^11/11 < 2^-59 |u^3|` for
/// `|u| <= 2^-7`; the inner Horner roundings are smaller still). In all below `2.6 * 2^-53 |u^3|`;
/// 2^-51 leaves a factor 1.5.
const SERIES_REL_ERR: f64 = 1.0 / (1u64 << 51) as f64;

/// Relative error bound of everything else in [`atan2_parts`]: the double-double table and pi/2
/// (2^-106 each), the remainder of `u` and its rounded reciprocal (`2^-52 |u_lo|`, below
/// 2^-105 |u|), the first-order treatment of `corr` (second order below `2 eps^2` of the angle
/// for inputs with relative low parts `eps <= 2^-52`) and the summation of the tail (a few roundings
/// of 2^-53 on terms below 2^-50 of the result): all below 2^-100. 2^-97 also leaves the absolute
/// margin [`rounding_decided`] asks for.
const REST_REL_ERR: f64 = 1.0 / (1u64 << 49) as f64 / (1u64 << 48) as f64;

/// The body of [`atan2_rest`], stopped before the final rounding (see [`AtanParts`]).
#[inline(always)]
pub(crate) fn atan2_parts<const FMA: bool>(
    y: f64,
    x: f64,
    k: f64,
    a_hi: f64,
    a_lo: f64,
    corr: f64,
) -> AtanParts {
    let ax = x.abs();
    let ay = y.abs();
    let swap = ay > ax;
    let num = if swap { ax } else { ay };
    let den = if swap { ay } else { ax };
    let ck = k * (1.0 / 64.0);
    // num - c den exactly: c den = p + e, and num - p is exact (Sterbenz: t/c in [1/2, 2] for k >= 1).
    let (p, e) = two_prod_x::<FMA>(ck, den);
    let (nh, nl) = two_sum(num - p, -e);
    // den + c num as a double-double (den >= c num).
    let (q, qe) = two_prod_x::<FMA>(ck, num);
    let (dh, dl) = fast_two_sum(den, q);
    let dl = dl + qe;
    // u = (nh + nl)/(dh + dl) as a double-double: u within an ulp or two from the reciprocal, the
    // low part from the exact remainder (one division on the latency chain, not two).
    let inv = 1.0 / dh;
    let u = nh * inv;
    let (up, upe) = two_prod_x::<FMA>(u, dh);
    let u_lo = ((((nh - up) - upe) + nl) - u * dl) * inv;
    let u2 = u * u;
    let u3 = u * u2;
    let series = u3 * (-1.0 / 3.0 + u2 * (0.2 + u2 * (-1.0 / 7.0 + u2 * (1.0 / 9.0))));
    let theta_lo = a_lo + (u_lo + series);
    // Octant: alpha = C + sigma theta with C in {0, pi/2, pi}.
    let neg_x = x < 0.0;
    let c_hi = if swap {
        FRAC_PI_2_DD.0
    } else if neg_x {
        PI_DD.0
    } else {
        0.0
    };
    let c_lo = if swap {
        FRAC_PI_2_DD.1
    } else if neg_x {
        PI_DD.1
    } else {
        0.0
    };
    let sigma = if swap == neg_x { 1.0 } else { -1.0 };
    // Both sums are exact in Dekker's short form: |C| >= pi/2 >= |atan(c)| or C = 0, and
    // |C + sigma atan(c)| >= atan(1/64) > |u| or it is 0 (k = 0, C = 0).
    let (s1, e1) = fast_two_sum(c_hi, sigma * a_hi);
    let (s2, e2) = fast_two_sum(s1, sigma * u);
    // `corr` is the change of atan2(y, x) itself; alpha is atan2(|y|, x), flipped below.
    let corr_alpha = if y.is_sign_negative() { -corr } else { corr };
    let tail = ((e2 + e1) + (c_lo + sigma * theta_lo)) + corr_alpha;
    AtanParts {
        hi: s2,
        tail,
        err: SERIES_REL_ERR * u3.abs() + REST_REL_ERR * s2.abs(),
    }
}

/// Whether rounding `hi + lo` to the nearest double gives the correct rounding of every real within
/// `err` of `hi + lo`, where `hi = fl(hi + lo)` (so `|lo|` is at most half an ulp of `hi`) and
/// `err` exceeds the true error bound by at least `2^-52 (|lo| + err)` (the callers' bounds carry a
/// relative margin of 1% and an absolute one of `2^-98 |hi|`, far more).
///
/// Proof: `w+ = fl(lo + err)` is at least `lo + err - 2^-53 |lo + err|`, so at least `lo` plus the
/// true bound; likewise `w- = fl(lo - err)` is at most `lo` minus it. If `fl(hi + w+) = hi` and
/// `fl(hi + w-) = hi`, every real v within the true bound of `hi + lo` lies between `hi + w-` and
/// `hi + w+`, and rounding to nearest is monotone, so `fl(v) = hi` (a tie at `hi + w+` that
/// rounds to `hi` rounds to `hi` for v as well).
#[inline(always)]
pub(crate) fn rounding_decided(hi: f64, lo: f64, err: f64) -> bool {
    (hi + (lo + err) == hi) & (hi + (lo - err) == hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// libm's atan2 is within 1 ulp of the exact value, ours within 0.51: they may differ by 1.
    const TOL_VS_LIBM_ULP: f64 = 1.0;

    /// The table index in its plain form (round to nearest through Rust's saturating cast, NaN to
    /// 0), against which the conversion-free [`atan2_index_f64`] is checked.
    fn nearest_index_by_cast(y: f64, x: f64) -> usize {
        let (ax, ay) = (x.abs(), y.abs());
        let t = ax.min(ay) / ax.max(ay);
        ((t * 64.0 + 0.5) as i32).clamp(0, 64) as usize
    }

    fn ulp(v: f64) -> f64 {
        let a = v.abs();
        f64::from_bits(a.to_bits() + 1) - a
    }

    /// SplitMix64 in [0, 1).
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

    #[test]
    fn agrees_with_libm_within_one_ulp_on_all_octants_and_scales() {
        let mut rng = Rng(7);
        let mut worst = 0.0_f64;
        for i in 0..200_000 {
            let scale = 10f64.powf(200.0 * rng.next() - 100.0);
            let mut x = (2.0 * rng.next() - 1.0) * scale;
            let mut y = (2.0 * rng.next() - 1.0) * scale;
            // Every tenth point on a table boundary (k/64 + 1/128) or at a tiny angle.
            if i % 10 == 0 {
                y = x * ((i / 10 % 64) as f64 / 64.0 + 1.0 / 128.0);
            } else if i % 10 == 1 {
                y = x * 1e-12 * rng.next();
            } else if i % 10 == 2 {
                x = y * (1.0 + 1e-9 * (rng.next() - 0.5));
            }
            let (ours, libm) = (atan2_acc::<false>(y, x), y.atan2(x));
            let d = (ours - libm).abs() / ulp(libm);
            worst = worst.max(d);
            assert!(
                d <= TOL_VS_LIBM_ULP,
                "atan2({y:e}, {x:e}): {ours:e} vs libm {libm:e}"
            );
        }
        assert!(worst <= TOL_VS_LIBM_ULP);
    }

    #[test]
    fn signed_zeros_and_axes_follow_ieee() {
        for (y, x) in [
            (0.0, 1.0),
            (-0.0, 1.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 0.0),
            (1.0, -0.0),
            (-1.0, 0.0),
            (-1.0, -0.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (3.0, -3.0),
        ] {
            let (ours, libm) = (atan2_acc::<false>(y, x), f64::atan2(y, x));
            assert_eq!(ours.to_bits(), libm.to_bits(), "atan2({y}, {x})");
        }
    }

    #[test]
    fn conversion_free_index_equals_the_saturating_one() {
        let mut rng = Rng(11);
        let mut cases = vec![
            (0.0, 0.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
            (f64::INFINITY, f64::INFINITY),
            (1.0, 1.0),
            (-0.0, 3.0),
        ];
        // Exactly on and next to every rounding boundary (k + 1/2)/64.
        for k in 0..=64 {
            let t = (k as f64 + 0.5) / 64.0;
            for tt in [
                t,
                f64::from_bits(t.to_bits() - 1),
                f64::from_bits(t.to_bits() + 1),
            ] {
                cases.push((tt, 1.0));
                cases.push((-1.0, -tt));
            }
        }
        for _ in 0..100_000 {
            cases.push((2.0 * rng.next() - 1.0, 2.0 * rng.next() - 1.0));
        }
        for (y, x) in cases {
            let kf = atan2_index_f64(y, x);
            let k = table_slot(kf);
            assert_eq!(
                k,
                nearest_index_by_cast(y, x),
                "atan2 index at ({y:e}, {x:e})"
            );
            assert_eq!(kf, k as f64, "index as f64 at ({y:e}, {x:e})");
        }
    }

    /// The rounding test on pairs `hi = fl(hi + lo)` built next to a midpoint, next to a power of two
    /// (where the spacing below is half the spacing above) and far from both.
    #[test]
    fn rounding_test_decides_only_where_no_midpoint_is_within_the_bound() {
        let hi = 0.7_f64;
        let half = 0.5 * ulp(hi);
        // Far from a midpoint: decided for small bounds, not once the bound reaches it.
        assert!(rounding_decided(hi, 0.1 * half, 1e-3 * half));
        assert!(rounding_decided(hi, -0.1 * half, 0.8 * half));
        assert!(!rounding_decided(hi, 0.1 * half, 0.95 * half));
        // Just inside a midpoint: decided only if the bound stays short of it.
        let lo = half * (1.0 - 1e-9);
        assert!(rounding_decided(hi, lo, 1e-12 * half));
        assert!(!rounding_decided(hi, lo, 2e-9 * half));
        assert!(!rounding_decided(hi, -lo, 2e-9 * half));
        // At a power of two the midpoint below is at a quarter of the ulp above.
        let p = 0.5_f64;
        let q = 0.25 * ulp(p);
        assert!(rounding_decided(p, -0.5 * q, 0.25 * q));
        assert!(!rounding_decided(p, -0.5 * q, 0.6 * q));
        assert!(rounding_decided(p, 0.5 * q, 0.6 * q));
        // A zero bound always decides (hi is the rounding of hi + lo).
        assert!(rounding_decided(hi, lo, 0.0));
    }

    /// The parts of the `atan2` add up to the rounded angle, and the bound is below 3e-4 of an ulp
    /// (the worst case: angles just under 1/128, the series against the angle largest) wherever the reduction is in range.
    #[test]
    fn atan2_parts_sum_to_the_angle_with_a_small_bound() {
        let mut rng = Rng(5);
        for _ in 0..100_000 {
            let (x, y) = (rng.next() + 1e-3, rng.next() + 1e-3);
            let kf = atan2_index_f64(y, x);
            let k = table_slot(kf);
            let parts = atan2_parts::<false>(y, x, kf, ATAN_K64_HI[k], ATAN_K64_LO[k], 0.0);
            let angle = atan2_acc::<false>(y, x);
            assert_eq!(parts.hi + parts.tail, angle, "atan2({y}, {x})");
            assert!(
                parts.err < 3e-4 * ulp(angle),
                "atan2({y}, {x}): bound {}",
                parts.err
            );
        }
    }

    #[test]
    fn table_matches_libm_atan() {
        for (k, (hi, lo)) in ATAN_K64.iter().enumerate() {
            let libm = (k as f64 / 64.0).atan();
            assert!((hi - libm).abs() <= ulp(libm), "k = {k}");
            assert!(lo.abs() <= 0.5 * ulp(*hi) || k == 0, "k = {k}");
        }
    }
}
