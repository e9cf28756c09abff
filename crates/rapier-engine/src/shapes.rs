//! Parry shapes of the contact geometry: the interface ring and the two v-guides.
//!
//! parry has no torus, so the ring (a circle of radius `r_s` in the satellite's body frame) is a
//! regular polygon of `n` capsules whose axes are the polygon's edges. Its vertices lie on the
//! circle, so the faceting error (largest distance from the circle to the polygon) is the sagitta
//! `r_s (1 - cos(pi / n))`; [`ring_segments_for_tolerance`] picks the smallest `n` below a bound.
//! Each v-guide is the mouth of the contact law (`scenario::GuideMouth`): two capsules from the apex
//! opening toward the ring (bar body +x) to the mouth's half-width along the bar z axis (the radial
//! direction at the apex) at the mouth's depth, and a stem behind the apex as wide as the mouth's
//! capture range, so the narrow phase sees the ring lip exactly while it can be inside the mouth.
//!
//! The shapes only serve the narrow phase and the nearest-point query: rapier's own contact
//! response is disabled for them (empty solver groups) and they carry no mass.

use nalgebra::{Unit, Vector3};
use rapier3d_f64::geometry::SharedShape;
use rapier3d_f64::math::Pose;
use rapier3d_f64::parry::query::PointQuery;
use rapier3d_f64::parry::shape::Polyline;

use crate::convert::{vec_from_rapier, vec_to_rapier};

/// Largest distance between a circle of radius `radius` (m) and the regular `n`-gon inscribed in
/// it: the sagitta of one edge, `r (1 - cos(pi / n))`, in metres.
pub fn ring_faceting_error(radius: f64, n: usize) -> f64 {
    radius * (1.0 - (std::f64::consts::PI / n as f64).cos())
}

/// Smallest number of polygon edges whose faceting error is below `tolerance` (m).
pub fn ring_segments_for_tolerance(radius: f64, tolerance: f64) -> usize {
    assert!(
        radius > 0.0 && tolerance > 0.0,
        "radius and tolerance must be > 0"
    );
    // 1 - cos(x) <= tol / r  <=>  x <= acos(1 - tol / r).
    let x = (1.0 - (tolerance / radius).min(1.0)).acos();
    let n = (std::f64::consts::PI / x).ceil() as usize;
    n.max(3)
}

/// The ring circle in its body's frame (m; `normal` is a unit vector).
#[derive(Clone, Debug)]
pub struct RingGeometry {
    /// Centre of the circle in the body frame, m.
    pub centre: Vector3<f64>,
    /// Radius, m.
    pub radius: f64,
    /// Unit normal of the ring plane in the body frame.
    pub normal: Unit<Vector3<f64>>,
}

impl RingGeometry {
    /// Two unit vectors spanning the ring plane, `(u, v, normal)` right-handed.
    fn plane_basis(&self) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.normal.into_inner();
        let helper = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let u = (helper - n * n.dot(&helper)).normalize();
        let v = n.cross(&u);
        (u, v)
    }

    /// The `n` vertices of the inscribed polygon, in the body frame.
    pub fn polygon_vertices(&self, n: usize) -> Vec<Vector3<f64>> {
        let (u, v) = self.plane_basis();
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                self.centre + self.radius * (u * a.cos() + v * a.sin())
            })
            .collect()
    }
}

/// The faceted ring: a closed polyline for point queries and a compound of capsules for the
/// narrow phase, both in the satellite's body frame.
pub struct FacetedRing {
    polyline: Polyline,
    /// Number of edges.
    pub n_segments: usize,
    /// Faceting error, m.
    pub faceting_error: f64,
}

impl FacetedRing {
    /// Facets `ring` with the fewest edges whose faceting error is below `tolerance` (m).
    pub fn new(ring: &RingGeometry, tolerance: f64) -> Self {
        let n = ring_segments_for_tolerance(ring.radius, tolerance);
        let vertices: Vec<_> = ring.polygon_vertices(n).iter().map(vec_to_rapier).collect();
        let indices: Vec<[u32; 2]> = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
        Self {
            polyline: Polyline::new(vertices, Some(indices)),
            n_segments: n,
            faceting_error: ring_faceting_error(ring.radius, n),
        }
    }

    /// Point of the faceted ring nearest to `point` (both in the ring's body frame, m).
    pub fn nearest_point(&self, point: &Vector3<f64>) -> Vector3<f64> {
        let proj = self
            .polyline
            .project_local_point(vec_to_rapier(point), false);
        vec_from_rapier(proj.point)
    }

    /// Compound of capsules along the polygon's edges with tube radius `tube_radius` (m).
    pub fn compound_shape(&self, tube_radius: f64) -> SharedShape {
        let shapes = self
            .polyline
            .segments()
            .map(|s| (Pose::IDENTITY, SharedShape::capsule(s.a, s.b, tube_radius)))
            .collect();
        SharedShape::compound(shapes)
    }
}

/// A v-guide as a compound of two capsules from the apex (bar body frame, m) toward `+x`
/// (the ring side), spread by `+-half_width` along the bar z axis at depth `depth`, plus a stem
/// of length `stem` and radius `stem_radius` behind the apex (`-x`, the bar's body) so that the
/// narrow phase still sees the ring once the lip has passed the apex (penetration, where the law
/// acts) anywhere within `stem_radius` of the apex's radial line.
pub fn v_guide_shape(
    apex_body: &Vector3<f64>,
    depth: f64,
    half_width: f64,
    stem: f64,
    radius: f64,
    stem_radius: f64,
) -> SharedShape {
    let apex = vec_to_rapier(apex_body);
    let arm = |s: f64| {
        let tip = vec_to_rapier(&(apex_body + Vector3::new(depth, 0.0, s * half_width)));
        (Pose::IDENTITY, SharedShape::capsule(apex, tip, radius))
    };
    let back = vec_to_rapier(&(apex_body - Vector3::new(stem, 0.0, 0.0)));
    SharedShape::compound(vec![
        arm(-1.0),
        arm(1.0),
        (
            Pose::IDENTITY,
            SharedShape::capsule(apex, back, stem_radius),
        ),
    ])
}

#[cfg(test)]
mod tests;
