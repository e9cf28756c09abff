//! Geodetic to ECEF (the forward map), closed form.

use crate::{Ecef, Ellipsoid, Geodetic};

/// Geodetic to ECEF on `ell`.
///
/// # Units
/// `g.lat`, `g.lon` in radians, `g.h` in metres along the ellipsoid normal; returns metres.
///
/// Uses the prime-vertical radius `N = a / sqrt(1 - e^2 sin^2(lat))`:
/// `x = (N + h) cos(lat) cos(lon)`, `y = (N + h) cos(lat) sin(lon)`, `z = (N b^2/a^2 + h) sin(lat)`.
/// NaN in gives NaN out; no input panics. A latitude beyond ±pi/2 continues the meridian over the
/// pole: the point at latitude `±pi - lat` on the opposite meridian.
///
/// ```
/// use geodetic::{to_ecef, Ellipsoid, Geodetic};
/// let ell = Ellipsoid::WGS84;
/// let p = to_ecef(&ell, Geodetic { lat: std::f64::consts::FRAC_PI_2, lon: 0.0, h: 100.0 });
/// assert!(p.x.abs() < 1e-9 && (p.z - (ell.b() + 100.0)).abs() < 1e-9);
/// ```
#[must_use]
pub fn to_ecef(ell: &Ellipsoid, g: Geodetic) -> Ecef {
    let (sphi, cphi) = g.lat.sin_cos();
    let (slam, clam) = g.lon.sin_cos();
    // 1 - e^2 sin^2 = cos^2 + (b/a)^2 sin^2: a sum of positive terms, no cancellation near the pole.
    let k = ell.k;
    let w = (cphi * cphi + (k * sphi) * (k * sphi)).sqrt();
    let n = ell.a / w;
    let nb = n * k * k;
    let rho = (n + g.h) * cphi;
    Ecef {
        x: rho * clam,
        y: rho * slam,
        z: (nb + g.h) * sphi,
    }
}
