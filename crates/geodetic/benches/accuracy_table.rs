//! Prints the per-region accuracy of `to_geodetic` and of the published methods against the exact
//! WGS84 vectors, as the markdown table of `docs/benchmarks-geodesy.md`:
//! `cargo bench -p geodetic --bench accuracy_table`.

#[path = "../tests/support/published.rs"]
mod published;
#[path = "../tests/support/mod.rs"]
mod support;

use geodetic::{to_geodetic, Ecef, Ellipsoid};
use published::Method;
use std::collections::BTreeMap;

/// Worst |dlat| (rad), worst |dh| (ulp of max(|h|, |p|)) and how many outputs were not finite, for one region.
#[derive(Default, Clone, Copy)]
struct Worst {
    lat: f64,
    h: f64,
    nonfinite: usize,
}

fn fmt(w: &Worst) -> String {
    let h = if w.h < 100.0 {
        format!("{:.1}", w.h)
    } else {
        format!("{:.0e}", w.h)
    };
    let mut s = format!("{:.0e} / {h}", w.lat);
    if w.nonfinite > 0 {
        s.push_str(&format!(" ({} NaN)", w.nonfinite));
    }
    s
}

fn main() {
    let ell = Ellipsoid::WGS84;
    let points = support::points();
    let mut methods: Vec<(&str, Method)> = vec![("this crate", to_geodetic)];
    methods.extend(published::ALL.iter().copied());
    let mut regions: Vec<String> = Vec::new();
    for p in &points {
        if !regions.contains(&p.region) {
            regions.push(p.region.clone());
        }
    }
    let mut table: BTreeMap<(usize, String), Worst> = BTreeMap::new();
    for p in &points {
        for (mi, (_, f)) in methods.iter().enumerate() {
            let g = f(
                &ell,
                Ecef {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                },
            );
            let w = table.entry((mi, p.region.clone())).or_default();
            if !(g.lat.is_finite() && g.h.is_finite()) {
                if p.h.hi.is_finite() {
                    w.nonfinite += 1;
                }
                continue;
            }
            let dlat = support::lat_err(p, g.lat).abs();
            let dh = if p.h.hi.is_finite() {
                support::h_err_ulp(p, g.h).abs()
            } else {
                0.0
            };
            w.lat = w.lat.max(dlat);
            w.h = w.h.max(dh);
        }
    }
    print!("| region (n) |");
    for (name, _) in &methods {
        print!(" {name} |");
    }
    println!();
    print!("|---|");
    for _ in &methods {
        print!("---|");
    }
    println!();
    for r in &regions {
        let n = points.iter().filter(|p| &p.region == r).count();
        print!("| {r} ({n}) |");
        for mi in 0..methods.len() {
            print!(" {} |", fmt(&table[&(mi, r.clone())]));
        }
        println!();
    }
    // Worst latitude error of this crate outside the focal-disk edge (which is held to its
    // condition number instead), in full digits and in ulp of the exact latitude.
    let worst = regions
        .iter()
        .filter(|r| r.as_str() != "focal_edge")
        .map(|r| table[&(0, r.clone())].lat)
        .fold(0.0, f64::max);
    let worst_h = regions
        .iter()
        .map(|r| table[&(0, r.clone())].h)
        .fold(0.0, f64::max);
    let worst_ulp = points
        .iter()
        .filter(|p| p.region != "focal_edge")
        .map(|p| {
            let g = to_geodetic(
                &ell,
                Ecef {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                },
            );
            support::lat_err(p, g.lat).abs() / support::ulp(p.lat.hi)
        })
        .fold(0.0, f64::max);
    println!();
    println!(
        "this crate: worst |dlat| off the focal edge {worst:.3e} rad ({worst_ulp:.3} ulp of the exact latitude), worst |dh| {worst_h:.2} ulp"
    );
}
