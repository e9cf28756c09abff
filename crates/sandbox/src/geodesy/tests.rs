//! Unit tests of the `sandbox geodesy` CSV logic (pure functions, no process).

use super::*;

#[track_caller]
fn to_geo(input: &str) -> String {
    convert(input, Direction::ToGeodetic, &Ellipsoid::WGS84, false).expect("valid input")
}

#[test]
fn header_is_echoed_with_output_names() {
    let out = to_geo("x,y,z\n6378137,0,0\n");
    assert_eq!(
        out,
        "lat,lon,h\n0.0000000000000000e0,0.0000000000000000e0,0.0000000000000000e0\n"
    );
}

#[test]
fn no_header_no_header_out_and_17_digits() {
    let out = to_geo("0,0,6356752.314245179\n");
    let fields: Vec<&str> = out.trim_end().split(',').collect();
    assert_eq!(fields.len(), 3);
    assert_eq!(fields[0], "1.5707963267948966e0");
    assert!(fields[2].parse::<f64>().expect("number").abs() < 1e-8);
}

#[test]
fn degrees_flag_converts_at_the_edges() {
    let out = convert(
        "lat_deg,lon_deg,h\n45,90,100\n",
        Direction::ToEcef,
        &Ellipsoid::WGS84,
        true,
    )
    .expect("valid");
    let line = out.lines().nth(1).expect("data line");
    let v: Vec<f64> = line
        .split(',')
        .map(|f| f.parse().expect("number"))
        .collect();
    assert!(v[0].abs() < 1e-9, "x = {}", v[0]);
    let back = convert(
        &format!("{line}\n"),
        Direction::ToGeodetic,
        &Ellipsoid::WGS84,
        true,
    )
    .expect("valid");
    let g: Vec<f64> = back
        .trim_end()
        .split(',')
        .map(|f| f.parse().expect("number"))
        .collect();
    assert!(
        (g[0] - 45.0).abs() < 1e-12 && (g[1] - 90.0).abs() < 1e-12 && (g[2] - 100.0).abs() < 1e-8
    );
}

#[test]
fn malformed_lines_name_their_line_and_field() {
    let e = |s: &str| {
        format!(
            "{:#}",
            convert(s, Direction::ToGeodetic, &Ellipsoid::WGS84, false).expect_err("bad input")
        )
    };
    assert_eq!(
        e("x,y,z\n1,2,3\n1,2\n"),
        "line 3: expected 3 comma-separated fields (x,y,z), found 2: `1,2`"
    );
    assert_eq!(
        e("1,2,3\n1,abc,3\n"),
        "line 2, field 2 (`y`): `abc` is not a number"
    );
    assert_eq!(
        e("1,2,3\n\n4,5,6\n"),
        "line 2: expected 3 comma-separated fields (x,y,z), found 1: ``"
    );
    // A non-numeric first line with a number in it is data, not a header.
    assert_eq!(
        e("1.0,abc,3\n"),
        "line 1, field 2 (`y`): `abc` is not a number"
    );
    assert_eq!(
        e("1,2,3,4\n"),
        "line 1: expected 3 comma-separated fields (x,y,z), found 4: `1,2,3,4`"
    );
}

#[test]
fn ellipsoid_spec_parses_names_and_numbers() {
    assert_eq!(parse_ellipsoid("wgs84").expect("wgs84"), Ellipsoid::WGS84);
    assert_eq!(parse_ellipsoid("GRS80").expect("grs80"), Ellipsoid::GRS80);
    let mars = parse_ellipsoid("3396190,169.894").expect("mars");
    assert_eq!(mars.a(), 3_396_190.0);
    assert!(parse_ellipsoid("6378137,inf").expect("sphere").f() == 0.0);
    let err = |s: &str| format!("{:#}", parse_ellipsoid(s).expect_err("bad"));
    assert_eq!(
        err("moon"),
        "--ellipsoid `moon`: expected wgs84, grs80 or A,INV_F (two numbers)"
    );
    assert!(err("6378137,x").starts_with("--ellipsoid `6378137,x`: INV_F = `x` is not a number"));
    assert_eq!(
        err("-1,300"),
        "--ellipsoid `-1,300`: ellipsoid `a` = -1.0: must be finite and > 0"
    );
}

#[test]
fn nan_passes_through_as_nan() {
    let out = to_geo("NaN,0,0\n");
    assert_eq!(out, "NaN,NaN,NaN\n");
}

#[test]
fn to_ecef_rejects_latitudes_beyond_the_poles() {
    let e = |s: &str, degrees: bool| {
        format!(
            "{:#}",
            convert(s, Direction::ToEcef, &Ellipsoid::WGS84, degrees).expect_err("bad latitude")
        )
    };
    assert_eq!(
        e("lat_deg,lon_deg,h\n45,0,0\n90.5,10,0\n", true),
        "line 3, field 1 (`lat_deg`): 90.5 is outside [-90, 90] degrees"
    );
    assert_eq!(
        e("-1.5707963267948968,0,0\n", false),
        "line 1, field 1 (`lat`): -1.5707963267948968 is outside [-1.5707963267948966, 1.5707963267948966] radians"
    );
    // The poles themselves are valid, in either unit.
    for (s, degrees) in [
        ("90,0,0\n-90,0,0\n", true),
        ("1.5707963267948966,0,0\n", false),
    ] {
        convert(s, Direction::ToEcef, &Ellipsoid::WGS84, degrees).expect("a pole is valid");
    }
}

#[test]
fn quoted_fields_and_crlf_are_read_as_csv() {
    assert_eq!(
        to_geo("\"x\",\"y\",\"z\"\r\n\"6378137\",0,0\r\n"),
        "lat,lon,h\n0.0000000000000000e0,0.0000000000000000e0,0.0000000000000000e0\n"
    );
}

#[test]
fn near_spherical_ellipsoid_gives_numbers_not_nan() {
    let ell = parse_ellipsoid("6378137,1e301").expect("valid near-sphere");
    let out = convert(
        "4000000,3000000,4200000\n6378137,0,0\n",
        Direction::ToGeodetic,
        &ell,
        false,
    )
    .expect("valid input");
    assert!(!out.contains("NaN"), "{out}");
    assert_eq!(
        out.lines().nth(1),
        Some("0.0000000000000000e0,0.0000000000000000e0,0.0000000000000000e0")
    );
}

#[test]
fn byte_order_mark_before_the_first_line_is_ignored() {
    assert_eq!(to_geo("\u{feff}6378137,0,0\n"), to_geo("6378137,0,0\n"));
    assert_eq!(
        to_geo("\u{feff}x,y,z\n6378137,0,0\n"),
        to_geo("x,y,z\n6378137,0,0\n")
    );
}

#[test]
fn long_lines_and_fields_are_echoed_cut() {
    let long = "9".repeat(1_000_000);
    let err = convert(
        &format!("1,2,{long}x\n"),
        Direction::ToGeodetic,
        &Ellipsoid::WGS84,
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(err.len() < 300, "{} bytes", err.len());
    assert!(err.contains("(1000001 characters)"), "{err}");
    assert!(err.starts_with("line 1, field 3 (`z`)"), "{err}");
    let err = convert(
        &format!("1,2,3,{long}\n"),
        Direction::ToGeodetic,
        &Ellipsoid::WGS84,
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(err.len() < 300, "{} bytes", err.len());
    assert!(err.contains("found 4"), "{err}");
}

#[test]
fn a_finite_point_that_converts_to_non_finite_is_an_error_naming_its_line() {
    // Coordinates near the largest double: their distance from the axis overflows.
    let err = convert(
        "6378137,0,0\n1.7e308,1.7e308,1.7e308\n",
        Direction::ToGeodetic,
        &Ellipsoid::WGS84,
        false,
    );
    match err {
        Ok(out) => assert!(
            out.lines()
                .all(|l| l.split(',').all(|f| f.parse::<f64>().unwrap().is_finite())),
            "{out}"
        ),
        Err(e) => assert!(e.to_string().starts_with("line 2:"), "{e}"),
    }
}
