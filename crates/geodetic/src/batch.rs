//! Batch conversions over slices, and their rayon-parallel versions behind the `rayon` feature.
//!
//! The batch paths give bit-for-bit the same results as the scalar functions. The inverse batch
//! runs a staged kernel (see `inverse::to_geodetic_staged`): each stage is a short branch-free loop
//! over a chunk, so the chains of neighbouring points overlap; large batches can also be split
//! across threads (feature `rayon`).

use crate::{to_ecef, Ecef, Ellipsoid, Geodetic, GeodeticError};

/// Converts every point of `input` into `out` (same length required): bit for bit what
/// [`crate::to_geodetic`] returns for each point, several times faster per point.
///
/// ```
/// use geodetic::{to_geodetic, to_geodetic_batch, Ecef, Ellipsoid, Geodetic, GeodeticError};
/// let ell = Ellipsoid::WGS84;
/// let pts = [Ecef { x: 4e6, y: 3e6, z: 4.2e6 }, Ecef { x: 0.0, y: 0.0, z: 7e6 }];
/// let mut out = [Geodetic::default(); 2];
/// to_geodetic_batch(&ell, &pts, &mut out)?;
/// assert_eq!(out[0], to_geodetic(&ell, pts[0]));
/// // Slices of different lengths are an error.
/// assert!(to_geodetic_batch(&ell, &pts, &mut out[..1]).is_err());
/// # Ok::<(), GeodeticError>(())
/// ```
pub fn to_geodetic_batch(
    ell: &Ellipsoid,
    input: &[Ecef],
    out: &mut [Geodetic],
) -> Result<(), GeodeticError> {
    check_len(input.len(), out.len())?;
    crate::inverse::to_geodetic_staged(ell, input, out);
    Ok(())
}

/// Converts every point of `input` into `out` (same length required): [`crate::to_ecef`] per point.
///
/// ```
/// use geodetic::{to_ecef, to_ecef_batch, Ecef, Ellipsoid, Geodetic, GeodeticError};
/// let ell = Ellipsoid::GRS80;
/// let geo = [Geodetic { lat: 0.5, lon: 1.0, h: 360e3 }];
/// let mut out = [Ecef::default(); 1];
/// to_ecef_batch(&ell, &geo, &mut out)?;
/// assert_eq!(out[0], to_ecef(&ell, geo[0]));
/// # Ok::<(), GeodeticError>(())
/// ```
pub fn to_ecef_batch(
    ell: &Ellipsoid,
    input: &[Geodetic],
    out: &mut [Ecef],
) -> Result<(), GeodeticError> {
    check_len(input.len(), out.len())?;
    for (o, g) in out.iter_mut().zip(input) {
        *o = to_ecef(ell, *g);
    }
    Ok(())
}

fn check_len(input: usize, output: usize) -> Result<(), GeodeticError> {
    if input == output {
        Ok(())
    } else {
        Err(GeodeticError::LengthMismatch { input, output })
    }
}

/// Points per rayon task: large enough that scheduling costs little against ~50 ns per point.
#[cfg(feature = "rayon")]
const PAR_CHUNK: usize = 4096;

/// Parallel [`to_geodetic_batch`] (same results, bit for bit), on rayon's current pool.
///
/// ```
/// use geodetic::{par_to_geodetic_batch, to_geodetic_batch, Ecef, Ellipsoid, Geodetic};
/// let ell = Ellipsoid::WGS84;
/// let pts: Vec<Ecef> = (0..10_000).map(|i| Ecef { x: 6.4e6, y: f64::from(i), z: 1e5 }).collect();
/// let (mut a, mut b) = (vec![Geodetic::default(); pts.len()], vec![Geodetic::default(); pts.len()]);
/// par_to_geodetic_batch(&ell, &pts, &mut a).unwrap();
/// to_geodetic_batch(&ell, &pts, &mut b).unwrap();
/// assert_eq!(a, b);
/// ```
#[cfg(feature = "rayon")]
pub fn par_to_geodetic_batch(
    ell: &Ellipsoid,
    input: &[Ecef],
    out: &mut [Geodetic],
) -> Result<(), GeodeticError> {
    use rayon::prelude::*;
    check_len(input.len(), out.len())?;
    out.par_chunks_mut(PAR_CHUNK)
        .zip(input.par_chunks(PAR_CHUNK))
        .for_each(|(o, i)| crate::inverse::to_geodetic_staged(ell, i, o));
    Ok(())
}

/// Parallel [`to_ecef_batch`] (same results, bit for bit), on rayon's current pool.
///
/// ```
/// use geodetic::{par_to_ecef_batch, to_ecef_batch, Ecef, Ellipsoid, Geodetic};
/// let ell = Ellipsoid::WGS84;
/// let geo: Vec<Geodetic> = (0..10_000).map(|i| Geodetic { lat: 1e-4 * f64::from(i), lon: 0.3, h: 0.0 }).collect();
/// let (mut a, mut b) = (vec![Ecef::default(); geo.len()], vec![Ecef::default(); geo.len()]);
/// par_to_ecef_batch(&ell, &geo, &mut a).unwrap();
/// to_ecef_batch(&ell, &geo, &mut b).unwrap();
/// assert_eq!(a, b);
/// ```
#[cfg(feature = "rayon")]
pub fn par_to_ecef_batch(
    ell: &Ellipsoid,
    input: &[Geodetic],
    out: &mut [Ecef],
) -> Result<(), GeodeticError> {
    use rayon::prelude::*;
    check_len(input.len(), out.len())?;
    out.par_chunks_mut(PAR_CHUNK)
        .zip(input.par_chunks(PAR_CHUNK))
        .for_each(|(o, i)| {
            for (oo, g) in o.iter_mut().zip(i) {
                *oo = to_ecef(ell, *g);
            }
        });
    Ok(())
}
