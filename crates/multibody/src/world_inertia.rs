//! The world-axes quantities the composite-rigid-body algorithm ([`crate::crba`]) keeps per body in
//! the [`crate::workspace::Workspace`]: joint motion subspaces and additive world inertias.

use crate::spatial::{SpatialInertia, Transform};
use nalgebra::{Matrix3, Matrix6, Vector3};

/// Which kind of motion subspace a [`JointAxes`] describes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointKind {
    /// One column.
    #[default]
    Revolute,
    /// Three angular columns.
    Ball,
    /// Six columns (body twist).
    Free,
}

/// A joint's motion subspace in world axes, with what the CRBA walk up the tree needs in one place.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAxes {
    /// Ball / free: world angular axes (columns). Revolute: `[axis, p x axis, 0]` (its full column).
    pub axes: Matrix3<f64>,
    /// The body origin in world coordinates (m).
    pub origin: Vector3<f64>,
    /// First velocity coordinate.
    pub idx_v: usize,
    /// Parent body (0 = world).
    pub parent: usize,
    /// Subspace kind.
    pub kind: JointKind,
}

/// A rigid (or composite) inertia in world axes about the world origin, in additive form: the sum of
/// two bodies' inertias is the sum of the parts.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WorldInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment `m c` (kg m), `c` the centre of mass in world coordinates.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the world origin `Ic + m [c]xᵀ[c]x` (kg m^2), entries xx, yy, zz, xy,
    /// xz, yz.
    pub inertia_origin: [f64; 6],
}

impl WorldInertia {
    /// The inertia of a body with inertia `inertia` (body frame) placed at `world_from_body`.
    #[inline]
    pub fn from_body(inertia: &SpatialInertia, world_from_body: &Transform) -> Self {
        let r = &world_from_body.rotation;
        let m = inertia.mass;
        let c = r * inertia.com + world_from_body.translation;
        let h = c * m;
        // R Ic Rᵀ: only the six distinct entries.
        let a = r * inertia.inertia_com;
        let e = |i: usize, j: usize| {
            a[(i, 0)] * r[(j, 0)] + a[(i, 1)] * r[(j, 1)] + a[(i, 2)] * r[(j, 2)]
        };
        // m [c]xᵀ[c]x = m (|c|^2 1 - c cᵀ).
        let inertia_origin = [
            e(0, 0) + h[1] * c[1] + h[2] * c[2],
            e(1, 1) + h[0] * c[0] + h[2] * c[2],
            e(2, 2) + h[0] * c[0] + h[1] * c[1],
            e(0, 1) - h[0] * c[1],
            e(0, 2) - h[0] * c[2],
            e(1, 2) - h[1] * c[2],
        ];
        Self {
            mass: m,
            first_moment: h,
            inertia_origin,
        }
    }

    /// The 6x6 matrix (ang:lin) of this inertia in the frame `world_from_body` (Featherstone eq. 2.63):
    /// moved to the body origin `p` (`Ī_p = Ī_o + (m|p|² - 2 h·p) 1 - m p pᵀ + h pᵀ + p hᵀ`, first moment
    /// `h - m p`), then rotated into body axes.
    pub fn in_body_frame(&self, world_from_body: &Transform) -> Matrix6<f64> {
        let (r, p) = (&world_from_body.rotation, &world_from_body.translation);
        let (m, h, i) = (self.mass, &self.first_moment, &self.inertia_origin);
        let io = Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]);
        let ip = io + Matrix3::identity() * (m * p.norm_squared() - 2.0 * h.dot(p))
            - p * p.transpose() * m
            + h * p.transpose()
            + p * h.transpose();
        let ib = r.transpose() * ip * r;
        let hb = r.tr_mul(&(h - p * m));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ib);
        let hx = crate::spatial::skew(&hb);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * m));
        out
    }

    /// `self += o`.
    #[inline]
    pub fn add_assign(&mut self, o: &WorldInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        for (a, b) in self.inertia_origin.iter_mut().zip(o.inertia_origin.iter()) {
            *a += b;
        }
    }

    /// Momentum `(angular about the origin, linear)` of the body moving with the world-axes twist
    /// `(angular, linear velocity of the point at the origin)`: `n = Ī w + h x v`, `f = m v + w x h`.
    #[inline]
    pub fn apply(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let i = &self.inertia_origin;
        let h = &self.first_moment;
        let n = Vector3::new(
            i[0] * w[0] + i[3] * w[1] + i[4] * w[2],
            i[3] * w[0] + i[1] * w[1] + i[5] * w[2],
            i[4] * w[0] + i[5] * w[1] + i[2] * w[2],
        ) + h.cross(v);
        let f = v * self.mass + w.cross(h);
        (n, f)
    }
}
