//! `sandbox geodesy to-geodetic|to-ecef`: exact ECEF <-> geodetic conversion of CSV streams.
//!
//! Input is CSV on stdin, one point per line (`x,y,z` in metres, or `lat,lon,h`); a first line
//! that is not numeric is taken as a header and echoed with the output's column names. Output has
//! 17 significant digits, enough to round-trip every double. A malformed line is an error naming
//! its line number and field (echoed text cut to [`ECHO_CHARS`] characters), and nothing is
//! written then: no line is ever skipped. A UTF-8 byte-order mark before the first line is
//! ignored. A finite input whose conversion is not finite (an ellipsoid too close to a sphere for
//! the formulas, a point beyond the range of doubles) is an error naming its line, never a `NaN`
//! printed with exit code 0.

use anyhow::{bail, Context, Result};
use geodetic::{to_ecef_batch, to_geodetic_batch, Ecef, Ellipsoid, Geodetic};
use std::io::{Read, Write};

#[derive(clap::Args)]
pub struct GeodesyArgs {
    #[command(subcommand)]
    command: GeodesyCommand,
}

#[derive(clap::Subcommand)]
enum GeodesyCommand {
    /// Read `x,y,z` (m) on stdin, write `lat,lon,h` (rad or deg, m).
    ToGeodetic(ConvertArgs),
    /// Read `lat,lon,h` (rad or deg, m) on stdin, write `x,y,z` (m).
    ToEcef(ConvertArgs),
}

#[derive(clap::Args, Clone)]
struct ConvertArgs {
    /// Reference ellipsoid: `wgs84`, `grs80`, or `A,INV_F` (equatorial radius in metres and
    /// inverse flattening; `A,inf` is a sphere).
    #[arg(long, default_value = "wgs84")]
    ellipsoid: String,
    /// Latitude and longitude in degrees instead of radians.
    #[arg(long)]
    degrees: bool,
}

/// Which way a stream is converted.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Direction {
    ToGeodetic,
    ToEcef,
}

pub fn run(args: GeodesyArgs) -> Result<()> {
    let (dir, conv) = match args.command {
        GeodesyCommand::ToGeodetic(c) => (Direction::ToGeodetic, c),
        GeodesyCommand::ToEcef(c) => (Direction::ToEcef, c),
    };
    let ell = parse_ellipsoid(&conv.ellipsoid)?;
    let mut input = String::new();
    std::io::stdin()
        .read_to_string(&mut input)
        .context("reading CSV from stdin")?;
    let output = convert(&input, dir, &ell, conv.degrees)?;
    let mut out = std::io::stdout().lock();
    out.write_all(output.as_bytes())
        .and_then(|()| out.flush())
        .context("writing CSV to stdout")?;
    Ok(())
}

/// `wgs84`, `grs80` (any case) or `A,INV_F`.
fn parse_ellipsoid(spec: &str) -> Result<Ellipsoid> {
    match spec.trim().to_ascii_lowercase().as_str() {
        "wgs84" => return Ok(Ellipsoid::WGS84),
        "grs80" => return Ok(Ellipsoid::GRS80),
        _ => {}
    }
    let parts: Vec<&str> = spec.split(',').map(str::trim).collect();
    let [a, inv_f] = parts[..] else {
        bail!("--ellipsoid `{spec}`: expected wgs84, grs80 or A,INV_F (two numbers)");
    };
    let a: f64 = a
        .parse()
        .with_context(|| format!("--ellipsoid `{spec}`: A = `{a}` is not a number"))?;
    let inv_f: f64 = inv_f
        .parse()
        .with_context(|| format!("--ellipsoid `{spec}`: INV_F = `{inv_f}` is not a number"))?;
    Ellipsoid::from_a_inv_f(a, inv_f).with_context(|| format!("--ellipsoid `{spec}`"))
}

/// Longest echo of the user's text in an error message, characters.
pub const ECHO_CHARS: usize = 80;

/// `text` as echoed in an error: at most [`ECHO_CHARS`] characters, then how long it was.
fn cut(text: &str) -> String {
    if text.chars().count() <= ECHO_CHARS {
        text.to_string()
    } else {
        format!(
            "{}... ({} characters)",
            text.chars().take(ECHO_CHARS).collect::<String>(),
            text.chars().count()
        )
    }
}

/// The first output row (of finite input) that has a non-finite value, as an error naming its line.
fn check_finite_output(rows: &[Row], out: &[[f64; 3]], names: &[&str; 3]) -> Result<()> {
    for (&(input, line_no), o) in rows.iter().zip(out) {
        if input.iter().all(|v| v.is_finite()) {
            if let Some(k) = o.iter().position(|v| !v.is_finite()) {
                bail!(
                    "line {line_no}: the conversion of this point gives {} for `{}`: the \
                     ellipsoid or the point is beyond what the method resolves in double \
                     precision (for a sphere use `--ellipsoid A,inf`)",
                    o[k],
                    names[k]
                );
            }
        }
    }
    Ok(())
}

/// Converts a whole CSV text; returns the output text, or the first error (nothing partial).
fn convert(input: &str, dir: Direction, ell: &Ellipsoid, degrees: bool) -> Result<String> {
    let input = input.strip_prefix('\u{feff}').unwrap_or(input);
    let (in_names, out_names) = match (dir, degrees) {
        (Direction::ToGeodetic, false) => (["x", "y", "z"], ["lat", "lon", "h"]),
        (Direction::ToGeodetic, true) => (["x", "y", "z"], ["lat_deg", "lon_deg", "h"]),
        (Direction::ToEcef, false) => (["lat", "lon", "h"], ["x", "y", "z"]),
        (Direction::ToEcef, true) => (["lat_deg", "lon_deg", "h"], ["x", "y", "z"]),
    };
    let (rows, header) = read_rows(input, &in_names)?;
    let mut text = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::with_capacity(rows.len() * 72));
    if header {
        text.write_record(out_names)
            .context("writing the CSV header")?;
    }
    match dir {
        Direction::ToGeodetic => {
            let pts: Vec<Ecef> = rows
                .iter()
                .map(|&([x, y, z], _)| Ecef { x, y, z })
                .collect();
            let mut geo = vec![Geodetic::default(); pts.len()];
            to_geodetic_batch(ell, &pts, &mut geo).context("batch conversion")?;
            let values: Vec<[f64; 3]> = geo.iter().map(|g| [g.lat, g.lon, g.h]).collect();
            check_finite_output(&rows, &values, &out_names)?;
            for g in &geo {
                let (lat, lon) = if degrees {
                    (g.lat.to_degrees(), g.lon.to_degrees())
                } else {
                    (g.lat, g.lon)
                };
                text.write_record([lat, lon, g.h].map(sig17))
                    .context("writing CSV")?;
            }
        }
        Direction::ToEcef => {
            let geo = rows
                .iter()
                .map(|&([lat, lon, h], line_no)| {
                    check_latitude(lat, degrees, line_no, &in_names)?;
                    let (lat, lon) = if degrees {
                        (lat.to_radians(), lon.to_radians())
                    } else {
                        (lat, lon)
                    };
                    Ok(Geodetic { lat, lon, h })
                })
                .collect::<Result<Vec<Geodetic>>>()?;
            let mut pts = vec![Ecef::default(); geo.len()];
            to_ecef_batch(ell, &geo, &mut pts).context("batch conversion")?;
            let values: Vec<[f64; 3]> = pts.iter().map(|p| [p.x, p.y, p.z]).collect();
            check_finite_output(&rows, &values, &out_names)?;
            for p in &pts {
                text.write_record([p.x, p.y, p.z].map(sig17))
                    .context("writing CSV")?;
            }
        }
    }
    let bytes = text.into_inner().context("writing CSV")?;
    String::from_utf8(bytes).context("CSV output is not UTF-8")
}

/// One data row and the line it came from.
type Row = ([f64; 3], usize);

/// Reads the data rows (exactly three numbers each, with their line numbers) and whether the first
/// record was a header.
///
/// The `csv` reader skips empty lines; here an empty line is an error like any malformed one, so
/// that no line of the input is ever dropped silently.
fn read_rows(input: &str, names: &[&str; 3]) -> Result<(Vec<Row>, bool)> {
    if let Some(idx) = input.lines().position(str::is_empty) {
        bail!(
            "line {}: expected 3 comma-separated fields ({}), found 1: ``",
            idx + 1,
            names.join(",")
        );
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(input.as_bytes());
    let mut rows = Vec::new();
    let mut header = false;
    for (idx, record) in reader.records().enumerate() {
        let record = record.context("reading CSV from stdin")?;
        let line_no = record.position().map_or(idx + 1, |p| p.line() as usize);
        if idx == 0 && is_header(&record) {
            header = true;
            continue;
        }
        rows.push((parse_row(&record, line_no, names)?, line_no));
    }
    Ok((rows, header))
}

/// A first line is a header when some field is not a number but starts with a letter (so that
/// `1.0,abc,3` is still reported as a malformed data line, while `x,y,z` is a header).
fn is_header(record: &csv::StringRecord) -> bool {
    record.iter().any(|f| {
        let f = f.trim();
        f.parse::<f64>().is_err() && f.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
    }) && record.iter().all(|f| f.trim().parse::<f64>().is_err())
}

/// One data record: exactly three numbers.
fn parse_row(record: &csv::StringRecord, line_no: usize, names: &[&str; 3]) -> Result<[f64; 3]> {
    if record.len() != 3 {
        let line: Vec<&str> = record.iter().collect();
        bail!(
            "line {line_no}: expected 3 comma-separated fields ({}), found {}: `{}`",
            names.join(","),
            record.len(),
            cut(&line.join(","))
        );
    }
    let mut row = [0.0; 3];
    for (k, (f, name)) in record.iter().zip(names).enumerate() {
        let f = f.trim();
        row[k] = f.parse().map_err(|_| {
            anyhow::anyhow!(
                "line {line_no}, field {} (`{name}`): `{}` is not a number",
                k + 1,
                cut(f)
            )
        })?;
    }
    Ok(row)
}

/// Latitudes beyond the poles are an input error (`to_ecef` would silently continue the meridian
/// over the pole); NaN passes through as NaN.
fn check_latitude(lat: f64, degrees: bool, line_no: usize, names: &[&str; 3]) -> Result<()> {
    let (limit, unit) = if degrees {
        (90.0, "degrees")
    } else {
        (std::f64::consts::FRAC_PI_2, "radians")
    };
    if lat.abs() > limit {
        bail!(
            "line {line_no}, field 1 (`{}`): {lat} is outside [-{limit}, {limit}] {unit}",
            names[0]
        );
    }
    Ok(())
}

/// 17 significant digits in scientific notation (`NaN`, `inf`, `-inf` as Rust prints them).
fn sig17(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.16e}")
    } else {
        format!("{v}")
    }
}

#[cfg(test)]
mod tests;
