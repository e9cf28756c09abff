//! Converts a batch of ECEF points to geodetic coordinates and back, and prints them:
//! `cargo run --release -p geodetic --example batch`.

use geodetic::{to_ecef_batch, to_geodetic_batch, Ecef, Ellipsoid, Geodetic, GeodeticError};

fn main() -> Result<(), GeodeticError> {
    let ell = Ellipsoid::WGS84;
    let points = [
        // On the equator at the zero meridian, 360 km up (the altitude of a low orbit).
        Ecef {
            x: 6_738_137.0,
            y: 0.0,
            z: 0.0,
        },
        // Somewhere over the Mediterranean.
        Ecef {
            x: 4_000_000.0,
            y: 3_000_000.0,
            z: 4_200_000.0,
        },
        // Near the north pole, 1 km below the ellipsoid.
        Ecef {
            x: 1_000.0,
            y: -2_000.0,
            z: 6_355_752.0,
        },
        // 1 m from the centre of the Earth: the nearest surface point is near a pole.
        Ecef {
            x: 1.0,
            y: 0.0,
            z: 0.0,
        },
    ];
    let mut geo = vec![Geodetic::default(); points.len()];
    to_geodetic_batch(&ell, &points, &mut geo)?;
    let mut back = vec![Ecef::default(); points.len()];
    to_ecef_batch(&ell, &geo, &mut back)?;

    println!(
        "{:>14} {:>14} {:>15}   round trip (m)",
        "lat (deg)", "lon (deg)", "h (m)"
    );
    for ((p, g), q) in points.iter().zip(&geo).zip(&back) {
        let err = (p.x - q.x).hypot(p.y - q.y).hypot(p.z - q.z);
        println!(
            "{:>14.9} {:>14.9} {:>15.6}   {err:.1e}",
            g.lat.to_degrees(),
            g.lon.to_degrees(),
            g.h
        );
    }

    // Slices of different lengths are an error, not a panic.
    let mut short = vec![Geodetic::default(); 1];
    if let Err(e) = to_geodetic_batch(&ell, &points, &mut short) {
        println!("error: {e}");
    }
    Ok(())
}
