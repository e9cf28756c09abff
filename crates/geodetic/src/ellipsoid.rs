//! Reference ellipsoids of revolution: validated semi-axes and the derived constants every method uses.

use crate::dd::{div_dd_d, fast_two_sum, mul_dd, two_prod, two_sum};
use crate::GeodeticError;

/// An oblate (or spherical) ellipsoid of revolution about the z axis.
///
/// Built from the semi-axes (a, b) or from a and the inverse flattening 1/f. Every derived
/// constant is computed once here so the conversions do no repeated work. The polar semi-axis is kept
/// as a double-double `b + b_lo` when it comes from 1/f: `a^2 - b^2` cancels 300-fold on WGS84, so the
/// rounding of b alone would move the latitude in the core by 3e-15 rad.
///
/// # Units
/// Lengths in metres (any consistent unit works: the conversions are scale-free).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Equatorial semi-axis a (m).
    pub(crate) a: f64,
    /// Polar semi-axis b (m), 0 < b <= a: the double nearest to the exact value.
    pub(crate) b: f64,
    /// The exact b minus `b` (m), zero when b was given directly.
    pub(crate) b_lo: f64,
    /// First eccentricity squared e^2 = 1 - b^2/a^2.
    pub(crate) e2: f64,
    /// Second eccentricity squared e'^2 = a^2/b^2 - 1 (Sofair's epsilon^2).
    pub(crate) ep2: f64,
    /// b/a.
    pub(crate) k: f64,
    /// a e^2 = (a^2 - b^2)/a: radius of the focal disk (m).
    pub(crate) ae2: f64,
    /// The same ellipsoid in units of `unit` (a power of two near a), so that the methods' squares
    /// stay in range for any a in [1e-150, 1e150]; scaling by a power of two is exact.
    pub(crate) s: Scaled,
}

/// Ellipsoid constants in units of `unit = 2^k` (a/unit lies in [1, 2)), double-double where the
/// polishing step needs them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scaled {
    /// 2^k with a/2^k in [1, 2) (m).
    pub unit: f64,
    /// 1/unit (exact).
    pub inv_unit: f64,
    /// a/unit.
    pub a: f64,
    /// b/unit.
    pub b: f64,
    /// Low part of b/unit.
    pub b_lo: f64,
    /// (b/unit)^2.
    pub b2: f64,
    /// (b/unit)^2 as a double-double: low part.
    pub b2_lo: f64,
    /// a b / unit^2 as a double-double.
    pub ab: f64,
    /// Low part of `ab`.
    pub ab_lo: f64,
    /// (a^2 - b^2)/unit^2.
    pub c2: f64,
    /// a e^2/unit as a double-double.
    pub ae2: f64,
    /// Low part of `ae2`.
    pub ae2_lo: f64,
    /// b/a as a double-double.
    pub k: f64,
    /// Low part of `k`.
    pub k_lo: f64,
    /// 1/(e^2 e'^2), Sofair's factor in s = r^2/(e^2 eps^2).
    pub inv_e2ep2: f64,
    /// 1/e'^2, Sofair's factor in p = |z|/eps^2.
    pub inv_ep2: f64,
    /// (b/a)^2.
    pub k2: f64,
    /// unit/a.
    pub inv_a: f64,
    /// unit/b.
    pub inv_b: f64,
    /// Whether the fast lane may run on this ellipsoid: not a sphere, and `a e^2/unit` large enough
    /// (> 1e-140) that none of its error-free products reaches the subnormal range, where fused
    /// and Dekker products would differ (a near-sphere with 1/f above about 1e140 takes the
    /// general path instead).
    pub fast_lane: bool,
}

/// 2^990: above it, Dekker's split of a double (multiplication by 2^27 + 1) is near overflow.
const POW2_990: f64 = f64::from_bits((1023 + 990) << 52);

/// 2^200 (exact).
const POW2_200: f64 = f64::from_bits((1023 + 200) << 52);

impl Ellipsoid {
    /// WGS84: a = 6378137 m, 1/f = 298.257223563 (NIMA TR8350.2, table 3.1). The decimal 1/f is
    /// not a double: its remainder -2.5023939087986946e-14 is carried so that b is the exact
    /// 6356752.314245179497563966... m to about 1e-22 m.
    pub const WGS84: Ellipsoid =
        Ellipsoid::from_a_inv_f_const(6_378_137.0, 298.257_223_563, -2.502_393_908_798_694_6e-14);
    /// GRS80: a = 6378137 m, 1/f = 298.257222101 (Moritz 1980, Geodetic Reference System 1980),
    /// with the decimal remainder of 1/f carried as for WGS84.
    pub const GRS80: Ellipsoid =
        Ellipsoid::from_a_inv_f_const(6_378_137.0, 298.257_222_101, -2.484_978_176_653_385_2e-14);

    /// Constant constructor from a and 1/f = `inv_f + inv_f_lo` (inputs known to be valid).
    const fn from_a_inv_f_const(a: f64, inv_f: f64, inv_f_lo: f64) -> Ellipsoid {
        // f = 1/inv_f as a double-double, then b = a - a f, all error-free to about 2^-104.
        let f = 1.0 / inv_f;
        // Dekker's split of inv_f overflows above 2^996 (1/f from about 1.34e300 on, a sphere to
        // within rounding but for points within the focal disk): then both factors are scaled
        // by powers of two, which leaves the product and its error term unchanged.
        let (p, e) = if inv_f > POW2_990 {
            two_prod(f * POW2_200, inv_f * (1.0 / POW2_200))
        } else {
            two_prod(f, inv_f)
        };
        let f_lo = ((1.0 - p) - e) / inv_f - inv_f_lo * f * f;
        let (af, af_e) = two_prod(a, f);
        let af_lo = af_e + a * f_lo;
        let (b, b_e) = fast_two_sum(a, -af);
        let (b, b_lo) = fast_two_sum(b, b_e - af_lo);
        Ellipsoid::derive(a, b, b_lo)
    }

    /// All derived constants from valid semi-axes `a` and `b + b_lo`.
    const fn derive(a: f64, b: f64, b_lo: f64) -> Ellipsoid {
        // a - b is exact (Sterbenz) whenever b >= a/2; with the low part and a + b as double-doubles
        // c^2 = (a - b)(a + b) keeps full precision even when the flattening is tiny.
        let (d, d_lo) = two_sum(a - b, -b_lo);
        let (sum, sum_e) = two_sum(a, b);
        let (c2, c2_lo) = mul_dd(d, d_lo, sum, sum_e + b_lo);
        let e2 = c2 / (a * a);
        let ep2 = c2 / (b * b);
        let (ae2, ae2_lo) = div_dd_d(c2, c2_lo, a);
        let (k, k_lo) = div_dd_d(b, b_lo, a);
        // Power of two at or below a: keep the exponent bits of a, zero the mantissa.
        let unit = f64::from_bits(a.to_bits() & 0x7ff0_0000_0000_0000);
        let inv_unit = 1.0 / unit;
        let sa = a * inv_unit;
        let sb = b * inv_unit;
        let sb_lo = b_lo * inv_unit;
        let (b2, b2_e) = two_prod(sb, sb);
        let (ab, ab_e) = two_prod(sa, sb);
        let s = Scaled {
            unit,
            inv_unit,
            a: sa,
            b: sb,
            b_lo: sb_lo,
            b2,
            b2_lo: b2_e + 2.0 * sb * sb_lo,
            ab,
            ab_lo: ab_e + sa * sb_lo,
            c2: c2 * inv_unit * inv_unit,
            ae2: ae2 * inv_unit,
            ae2_lo: ae2_lo * inv_unit,
            k,
            k_lo,
            inv_e2ep2: 1.0 / (e2 * ep2),
            inv_ep2: 1.0 / ep2,
            k2: k * k,
            inv_a: 1.0 / sa,
            inv_b: 1.0 / sb,
            fast_lane: e2 != 0.0 && ae2 * inv_unit > 1e-140,
        };
        Ellipsoid {
            a,
            b,
            b_lo,
            e2,
            ep2,
            k,
            ae2,
            s,
        }
    }

    /// An ellipsoid from its semi-axes (m): requires finite a > 0 and 0 < b <= a (b = a is a sphere).
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// let moon = Ellipsoid::from_axes(1_737_400.0, 1_737_400.0)?;
    /// assert_eq!(moon.f(), 0.0);
    /// let err = Ellipsoid::from_axes(1.0, 2.0).unwrap_err();
    /// assert_eq!(err.to_string(), "ellipsoid `b` = 2.0: must be finite with 0 < b <= a");
    /// # Ok::<(), geodetic::GeodeticError>(())
    /// ```
    pub fn from_axes(a: f64, b: f64) -> Result<Ellipsoid, GeodeticError> {
        if !(a.is_finite() && a > 0.0) {
            return Err(GeodeticError::InvalidEllipsoid {
                field: "a",
                value: a,
                reason: "must be finite and > 0",
            });
        }
        if !(b.is_finite() && b > 0.0 && b <= a) {
            return Err(GeodeticError::InvalidEllipsoid {
                field: "b",
                value: b,
                reason: "must be finite with 0 < b <= a",
            });
        }
        // Keep the squares of the axes finite and normal, so every intermediate in the methods stays
        // in range after their own scaling.
        if a > 1e150 || b < 1e-150 {
            return Err(GeodeticError::InvalidEllipsoid {
                field: if a > 1e150 { "a" } else { "b" },
                value: if a > 1e150 { a } else { b },
                reason: "axes must lie in [1e-150, 1e150]",
            });
        }
        Ok(Ellipsoid::derive(a, b, 0.0))
    }

    /// An ellipsoid from the equatorial radius a (m) and the inverse flattening 1/f.
    ///
    /// `inv_f` must be finite and >= 1; `f64::INFINITY` gives a sphere.
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// let mars = Ellipsoid::from_a_inv_f(3_396_190.0, 169.894)?;
    /// assert!((mars.b() - 3_376_200.0).abs() < 1.0);
    /// assert!(Ellipsoid::from_a_inv_f(6e6, 0.5).is_err());
    /// # Ok::<(), geodetic::GeodeticError>(())
    /// ```
    pub fn from_a_inv_f(a: f64, inv_f: f64) -> Result<Ellipsoid, GeodeticError> {
        if inv_f.is_nan() || inv_f < 1.0 {
            return Err(GeodeticError::InvalidEllipsoid {
                field: "inv_f",
                value: inv_f,
                reason: "must be >= 1 (infinity for a sphere)",
            });
        }
        if !(a.is_finite() && a > 0.0) {
            return Err(GeodeticError::InvalidEllipsoid {
                field: "a",
                value: a,
                reason: "must be finite and > 0",
            });
        }
        if inv_f.is_infinite() {
            return Ellipsoid::from_axes(a, a);
        }
        let b = a - a / inv_f;
        if b <= 0.0 {
            // inv_f = 1 is a flat disk: not an ellipsoid of revolution with b > 0.
            return Err(GeodeticError::InvalidEllipsoid {
                field: "inv_f",
                value: inv_f,
                reason: "gives b = 0 (a flat disk)",
            });
        }
        // Range checks on the axes, then the double-double construction of b.
        Ellipsoid::from_axes(a, b)?;
        Ok(Ellipsoid::from_a_inv_f_const(a, inv_f, 0.0))
    }

    /// Equatorial semi-axis a (m).
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert_eq!(Ellipsoid::WGS84.a(), 6_378_137.0);
    /// ```
    pub fn a(&self) -> f64 {
        self.a
    }
    /// Polar semi-axis b (m).
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert!((Ellipsoid::WGS84.b() - 6_356_752.314_245_179).abs() < 1e-9);
    /// ```
    pub fn b(&self) -> f64 {
        self.b
    }
    /// Flattening f = (a - b)/a.
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert!((1.0 / Ellipsoid::WGS84.f() - 298.257_223_563).abs() < 1e-6);
    /// ```
    pub fn f(&self) -> f64 {
        (self.a - self.b) / self.a
    }
    /// First eccentricity squared e^2 = 1 - b^2/a^2.
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert!((Ellipsoid::WGS84.e2() - 6.694_379_990_141_3e-3).abs() < 1e-15);
    /// ```
    pub fn e2(&self) -> f64 {
        self.e2
    }
    /// Second eccentricity squared e'^2 = a^2/b^2 - 1.
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert!((Ellipsoid::WGS84.ep2() - 6.739_496_742_276_4e-3).abs() < 1e-15);
    /// ```
    pub fn ep2(&self) -> f64 {
        self.ep2
    }
    /// Radius of the focal disk a e^2 (m): inside it, on the equatorial plane, two mirror points are
    /// nearest and the latitude sign is a convention.
    ///
    /// ```
    /// use geodetic::Ellipsoid;
    /// assert!((Ellipsoid::WGS84.focal_radius() - 42_697.67).abs() < 0.01);
    /// ```
    pub fn focal_radius(&self) -> f64 {
        self.ae2
    }
}
