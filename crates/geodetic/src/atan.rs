//! Branch-free, table-driven `atan2` to within 0.51 ulp, in plain arithmetic so that the batch
//! kernel's loops can keep it in SIMD registers (libm's `atan2` is an opaque call per lane).
//!
//! With `t = min(|x|, |y|)/max(|x|, |y|)` and `c = k/64` the nearest table point, `atan(t) =
//! atan(c) + atan(u)` with `u = (t - c)/(1 + t c)`, `|u| <= 1/128`. The numerator and denominator of
//! `u` are formed error-free (Dekker products, Sterbenz subtraction), `u` as a double-double, the
//! series to `u^9` (truncation below 2^-66 relative), and `atan(c)` and the octant's multiple of
//! pi/2 are double-doubles, so the only sizeable error is the final rounding: 0.5 ulp plus about
//! 2^-100 relative.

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
    let series = u * u2 * (-1.0 / 3.0 + u2 * (0.2 + u2 * (-1.0 / 7.0 + u2 * (1.0 / 9.0))));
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
    let (s1, e1) = two_sum(c_hi, sigma * a_hi);
    let (s2, e2) = two_sum(s1, sigma * u);
    // `corr` is the change of atan2(y, x) itself; alpha is atan2(|y|, x), flipped below.
    let corr_alpha = if y.is_sign_negative() { -corr } else { corr };
    let alpha = s2 + (((e2 + e1) + (c_lo + sigma * theta_lo)) + corr_alpha);
    alpha.copysign(y)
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

    #[test]
    fn table_matches_libm_atan() {
        for (k, (hi, lo)) in ATAN_K64.iter().enumerate() {
            let libm = (k as f64 / 64.0).atan();
            assert!((hi - libm).abs() <= ulp(libm), "k = {k}");
            assert!(lo.abs() <= 0.5 * ulp(*hi) || k == 0, "k = {k}");
        }
    }
}
