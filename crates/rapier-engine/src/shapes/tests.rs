//! Tests of the faceted ring and v-guide shapes.
use super::*;

/// The model's interface ring radius (docs/model.md, "Geometry": r_s = 1.175 m); a literal only in
/// this test.
const R_S: f64 = 1.175;
/// The faceting bound the ring shape is built to (0.1 mm).
const FACETING_BOUND: f64 = 1e-4;

fn ring() -> RingGeometry {
    RingGeometry {
        centre: Vector3::new(-1.34, 0.0, 0.0),
        radius: R_S,
        normal: Vector3::x_axis(),
    }
}

#[test]
fn faceting_error_below_bound_with_fewest_segments() {
    let n = ring_segments_for_tolerance(R_S, FACETING_BOUND);
    assert!(ring_faceting_error(R_S, n) < FACETING_BOUND);
    assert!(ring_faceting_error(R_S, n - 1) >= FACETING_BOUND);
}

#[test]
fn projection_onto_faceted_ring_is_within_faceting_error_of_the_circle() {
    let r = ring();
    let faceted = FacetedRing::new(&r, FACETING_BOUND);
    let mut worst: f64 = 0.0;
    for i in 0..997 {
        let a = 0.0123 + std::f64::consts::TAU * i as f64 / 997.0;
        // A point off the plane and off the circle, as a v-guide apex would be.
        let p = r.centre + Vector3::new(0.02, 1.19 * a.cos(), 1.19 * a.sin());
        let on_polygon = faceted.nearest_point(&p);
        let in_plane = Vector3::new(0.0, p.y, p.z);
        let on_circle = r.centre + in_plane.normalize() * R_S;
        worst = worst.max((on_polygon - on_circle).norm());
    }
    // The projection onto an edge is perpendicular to the edge, not radial: the distance to the
    // radial point is bounded by the sagitta plus the tangential slip of the projection, which is
    // second order too; 2x the faceting error bounds both.
    assert!(worst < 2.0 * faceted.faceting_error, "worst {worst}");
    assert!(worst > 0.0);
}
