#![doc = include_str!("../README.md")]
// `!(x > y)` is deliberate throughout: unlike `x <= y` it is also true when x is NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod atan;
mod atan_table;
mod batch;
mod dd;
mod ellipsoid;
mod forward;
mod inverse;

#[cfg(feature = "rayon")]
pub use batch::{par_to_ecef_batch, par_to_geodetic_batch};
pub use batch::{to_ecef_batch, to_geodetic_batch};
pub use ellipsoid::Ellipsoid;
pub use forward::to_ecef;
pub use inverse::to_geodetic;

/// A point in Earth-centred, Earth-fixed Cartesian coordinates (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ecef {
    /// Towards latitude 0, longitude 0 (m).
    pub x: f64,
    /// Towards latitude 0, longitude +pi/2 (m).
    pub y: f64,
    /// Towards the north pole (m).
    pub z: f64,
}

/// Geodetic coordinates: latitude and longitude in radians, height above the ellipsoid in metres.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Geodetic {
    /// Geodetic latitude (rad), positive north.
    pub lat: f64,
    /// Longitude (rad), positive east.
    pub lon: f64,
    /// Height along the ellipsoid normal (m), negative inside.
    pub h: f64,
}

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeodeticError {
    /// An ellipsoid parameter is out of range.
    #[error("ellipsoid `{field}` = {value:?}: {reason}")]
    InvalidEllipsoid {
        /// Which parameter (`a`, `b` or `inv_f`).
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// A batch call got slices of different lengths.
    #[error("batch output has {output} slots for {input} inputs")]
    LengthMismatch {
        /// Input length.
        input: usize,
        /// Output length.
        output: usize,
    },
}

impl Ellipsoid {
    /// Shorthand for [`to_geodetic`] on this ellipsoid.
    ///
    /// ```
    /// use geodetic::{Ecef, Ellipsoid};
    /// let g = Ellipsoid::WGS84.to_geodetic(Ecef { x: 0.0, y: 0.0, z: -7e6 });
    /// assert_eq!(g.lat, -std::f64::consts::FRAC_PI_2);
    /// ```
    #[must_use]
    pub fn to_geodetic(&self, p: Ecef) -> Geodetic {
        to_geodetic(self, p)
    }
    /// Shorthand for [`to_ecef`] on this ellipsoid.
    ///
    /// ```
    /// use geodetic::{Ellipsoid, Geodetic};
    /// let p = Ellipsoid::WGS84.to_ecef(Geodetic { lat: 0.0, lon: 0.0, h: 0.0 });
    /// assert_eq!((p.x, p.y, p.z), (6_378_137.0, 0.0, 0.0));
    /// ```
    #[must_use]
    pub fn to_ecef(&self, g: Geodetic) -> Ecef {
        to_ecef(self, g)
    }
}
