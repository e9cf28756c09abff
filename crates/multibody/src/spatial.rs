//! Spatial algebra (Featherstone 2008, ch. 2): motion and force 6-vectors, Plücker transforms, rigid-body
//! spatial inertia.
//!
//! Stacked order everywhere in this crate is **angular then linear** (Featherstone). A [`SpatialMotion`]
//! expressed in frame `b` is the angular velocity and the linear velocity of the material point at `b`'s
//! origin, both in `b`'s axes; a [`SpatialForce`] in `b` is the moment about `b`'s origin and the force,
//! both in `b`'s axes.

use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

/// A 6 x nv Jacobian, rows stacked angular then linear (the crate's 6-vector order).
pub type Jacobian = nalgebra::OMatrix<f64, nalgebra::U6, nalgebra::Dyn>;

/// Skew-symmetric matrix `[v]x` such that `[v]x w = v x w`.
#[inline]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// A spatial motion vector (twist or spatial acceleration): angular part, linear part at the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpatialMotion {
    /// Angular velocity (rad/s) or acceleration (rad/s^2).
    pub angular: Vector3<f64>,
    /// Linear velocity (m/s) or acceleration (m/s^2) of the point at the frame origin.
    pub linear: Vector3<f64>,
}

/// A spatial force vector (wrench): moment about the frame origin, force.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SpatialForce {
    /// Moment about the frame origin (N m).
    pub angular: Vector3<f64>,
    /// Force (N).
    pub linear: Vector3<f64>,
}

impl SpatialMotion {
    /// Zero motion.
    pub fn zero() -> Self {
        Self::default()
    }
    /// From the two parts.
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }
    /// Stacked `[angular; linear]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }
    /// From stacked `[angular; linear]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            angular: Vector3::new(v[0], v[1], v[2]),
            linear: Vector3::new(v[3], v[4], v[5]),
        }
    }
    /// Motion cross product `self x m` (Featherstone eq. 2.31).
    #[inline]
    pub fn cross_motion(&self, m: &SpatialMotion) -> SpatialMotion {
        SpatialMotion {
            angular: self.angular.cross(&m.angular),
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
        }
    }
    /// Force cross product `self x* f` (Featherstone eq. 2.32).
    #[inline]
    pub fn cross_force(&self, f: &SpatialForce) -> SpatialForce {
        SpatialForce {
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
            linear: self.angular.cross(&f.linear),
        }
    }
    /// Power `self . f` (W).
    #[inline]
    pub fn dot(&self, f: &SpatialForce) -> f64 {
        self.angular.dot(&f.angular) + self.linear.dot(&f.linear)
    }
    /// Scale both parts.
    #[inline]
    pub fn scale(&self, s: f64) -> SpatialMotion {
        SpatialMotion {
            angular: self.angular * s,
            linear: self.linear * s,
        }
    }
}

impl SpatialForce {
    /// Zero force.
    pub fn zero() -> Self {
        Self::default()
    }
    /// From the two parts (moment, force).
    pub fn new(angular: Vector3<f64>, linear: Vector3<f64>) -> Self {
        Self { angular, linear }
    }
    /// A pure force `force` acting at `point`, both in the frame of expression: moment `point x force`.
    pub fn from_force_at_point(force: Vector3<f64>, point: Vector3<f64>) -> Self {
        Self {
            angular: point.cross(&force),
            linear: force,
        }
    }
    /// Stacked `[moment; force]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.angular.x,
            self.angular.y,
            self.angular.z,
            self.linear.x,
            self.linear.y,
            self.linear.z,
        )
    }
    /// From stacked `[moment; force]`.
    pub fn from_vector(v: &Vector6<f64>) -> Self {
        Self {
            angular: Vector3::new(v[0], v[1], v[2]),
            linear: Vector3::new(v[3], v[4], v[5]),
        }
    }
}

macro_rules! impl_arith {
    ($t:ty) => {
        impl std::ops::Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                Self {
                    angular: self.angular + o.angular,
                    linear: self.linear + o.linear,
                }
            }
        }
        impl std::ops::Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                Self {
                    angular: self.angular - o.angular,
                    linear: self.linear - o.linear,
                }
            }
        }
        impl std::ops::AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.angular += o.angular;
                self.linear += o.linear;
            }
        }
        impl std::ops::SubAssign for $t {
            #[inline]
            fn sub_assign(&mut self, o: $t) {
                self.angular -= o.angular;
                self.linear -= o.linear;
            }
        }
        impl std::ops::Neg for $t {
            type Output = $t;
            #[inline]
            fn neg(self) -> $t {
                Self {
                    angular: -self.angular,
                    linear: -self.linear,
                }
            }
        }
    };
}
impl_arith!(SpatialMotion);
impl_arith!(SpatialForce);

/// A rigid transform (Plücker transform) `a_from_b`: `rotation` maps `b` coordinates to `a` coordinates,
/// `translation` is the position of `b`'s origin in `a`. Point map: `p_a = rotation p_b + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Rotation `a_from_b`.
    pub rotation: Matrix3<f64>,
    /// Origin of `b` in `a` (m).
    pub translation: Vector3<f64>,
}

impl Default for Transform {
    fn default() -> Self {
        Self::identity()
    }
}

impl Transform {
    /// The identity.
    pub fn identity() -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }
    /// From parts.
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }
    /// Pure translation.
    pub fn from_translation(translation: Vector3<f64>) -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation,
        }
    }
    /// From a unit quaternion and a translation.
    pub fn from_quaternion(q: &UnitQuaternion<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation: q.to_rotation_matrix().into_inner(),
            translation,
        }
    }
    /// `self * other`: `a_from_b * b_from_c = a_from_c`.
    #[inline]
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }
    /// `b_from_a` from `a_from_b`.
    #[inline]
    pub fn inverse(&self) -> Transform {
        let rt = self.rotation.transpose();
        Transform {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }
    /// Map a point from `b` to `a`.
    #[inline]
    pub fn transform_point(&self, p_b: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p_b + self.translation
    }
    /// Motion expressed in `b` to the same motion expressed in `a`.
    #[inline]
    pub fn act_motion(&self, m_b: &SpatialMotion) -> SpatialMotion {
        let w = self.rotation * m_b.angular;
        SpatialMotion {
            angular: w,
            linear: self.rotation * m_b.linear + self.translation.cross(&w),
        }
    }
    /// Motion expressed in `a` to the same motion expressed in `b`.
    #[inline]
    pub fn inv_act_motion(&self, m_a: &SpatialMotion) -> SpatialMotion {
        let rt = self.rotation.transpose();
        SpatialMotion {
            angular: rt * m_a.angular,
            linear: rt * (m_a.linear - self.translation.cross(&m_a.angular)),
        }
    }
    /// Force expressed in `b` to the same force expressed in `a`.
    #[inline]
    pub fn act_force(&self, f_b: &SpatialForce) -> SpatialForce {
        let f = self.rotation * f_b.linear;
        SpatialForce {
            angular: self.rotation * f_b.angular + self.translation.cross(&f),
            linear: f,
        }
    }
    /// Force expressed in `a` to the same force expressed in `b`.
    #[inline]
    pub fn inv_act_force(&self, f_a: &SpatialForce) -> SpatialForce {
        let rt = self.rotation.transpose();
        SpatialForce {
            angular: rt * (f_a.angular - self.translation.cross(&f_a.linear)),
            linear: rt * f_a.linear,
        }
    }
    /// 6x6 motion transform matrix `X_a_from_b` (ang:lin).
    pub fn motion_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let pr = skew(&self.translation) * self.rotation;
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&pr);
        x
    }
    /// Transform a symmetric 6x6 spatial inertia (or articulated inertia) from `b` to `a`:
    /// `I_a = X*_a_from_b I_b X*_a_from_bᵀ` (Featherstone eq. 2.66), done in 3x3 blocks.
    #[inline]
    pub fn act_inertia_matrix(&self, i_b: &Matrix6<f64>) -> Matrix6<f64> {
        let r = &self.rotation;
        let rt = r.transpose();
        let a = r * i_b.fixed_view::<3, 3>(0, 0) * rt;
        let b = r * i_b.fixed_view::<3, 3>(0, 3) * rt;
        let c = r * i_b.fixed_view::<3, 3>(3, 3) * rt;
        if self.translation == Vector3::zeros() {
            // Pure rotation (Euler-chain intermediate links): no shift terms.
            let mut out = Matrix6::zeros();
            out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
            out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
            out.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.transpose());
            out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c);
            return out;
        }
        let p = skew(&self.translation);
        let pc = p * c;
        let pbt = p * b.transpose();
        let top_left = a + pbt + pbt.transpose() + pc * p.transpose();
        let top_right = b + pc;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&top_left);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&top_right);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&top_right.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c);
        out
    }
}

/// Rigid-body spatial inertia: mass, centre of mass and rotational inertia about the centre of mass, all
/// in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialInertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// Rotational inertia about the centre of mass, body axes (kg m^2).
    pub inertia_com: Matrix3<f64>,
}

impl SpatialInertia {
    /// From parts.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            inertia_com,
        }
    }
    /// The inertia of nothing (massless link).
    pub fn zero() -> Self {
        Self::new(0.0, Vector3::zeros(), Matrix3::zeros())
    }
    /// Momentum of the body moving with `v` (both in the body frame).
    #[inline]
    pub fn mul_motion(&self, v: &SpatialMotion) -> SpatialForce {
        let h = (v.linear - self.com.cross(&v.angular)) * self.mass;
        SpatialForce {
            angular: self.inertia_com * v.angular + self.com.cross(&h),
            linear: h,
        }
    }
    /// The 6x6 matrix `[[Ic + m [c]x[c]xᵀ, m[c]x], [m[c]xᵀ, m 1]]` (Featherstone eq. 2.63, ang:lin).
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let cx = skew(&self.com);
        let mut m = Matrix6::zeros();
        let tl = self.inertia_com + cx * cx.transpose() * self.mass;
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&tl);
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * self.mass));
        m.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(cx.transpose() * self.mass));
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.mass));
        m
    }
    /// Sum of two rigid inertias expressed in the same frame.
    pub fn add(&self, o: &SpatialInertia) -> SpatialInertia {
        let mass = self.mass + o.mass;
        if mass == 0.0 {
            return SpatialInertia::zero();
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let d1 = skew(&(self.com - com));
        let d2 = skew(&(o.com - com));
        let inertia_com = self.inertia_com
            + o.inertia_com
            + d1 * d1.transpose() * self.mass
            + d2 * d2.transpose() * o.mass;
        SpatialInertia::new(mass, com, inertia_com)
    }
    /// The same inertia expressed in frame `a`, given `a_from_b` (self in `b`).
    pub fn transformed(&self, a_from_b: &Transform) -> SpatialInertia {
        let r = &a_from_b.rotation;
        SpatialInertia::new(
            self.mass,
            a_from_b.transform_point(&self.com),
            r * self.inertia_com * r.transpose(),
        )
    }
}

/// Exponential of a body twist `xi` (ang:lin, body frame) over unit time: the transform
/// `start_from_end` of a body moving with constant body twist `xi` for one second.
pub fn exp6(xi: &SpatialMotion) -> Transform {
    let w = xi.angular;
    let v = xi.linear;
    let theta2 = w.norm_squared();
    let theta = theta2.sqrt();
    let wx = skew(&w);
    let wx2 = wx * wx;
    // Coefficients of Rodrigues' formula and of the left Jacobian V; Taylor series near zero keep full
    // precision (the closed forms cancel catastrophically below ~1e-4 rad).
    let (a, b, c) = if theta < 1e-4 {
        (
            1.0 - theta2 / 6.0,
            0.5 - theta2 / 24.0,
            1.0 / 6.0 - theta2 / 120.0,
        )
    } else {
        let (s, co) = theta.sin_cos();
        (
            s / theta,
            (1.0 - co) / theta2,
            (theta - s) / (theta2 * theta),
        )
    };
    let rotation = Matrix3::identity() + wx * a + wx2 * b;
    let vmat = Matrix3::identity() + wx * b + wx2 * c;
    Transform::new(rotation, vmat * v)
}

/// Logarithm of a transform: the body twist `xi` with `exp6(xi) = t` (rotation angle in [0, pi]).
pub fn log6(t: &Transform) -> SpatialMotion {
    let w = log3(&t.rotation);
    let theta2 = w.norm_squared();
    let theta = theta2.sqrt();
    let wx = skew(&w);
    // V^-1 = I - wx/2 + (1/theta^2)(1 - (theta sin)/(2(1-cos))) wx^2.
    let d = if theta < 1e-4 {
        1.0 / 12.0 + theta2 / 720.0
    } else {
        let (s, c) = theta.sin_cos();
        (1.0 - theta * s / (2.0 * (1.0 - c))) / theta2
    };
    let vinv = Matrix3::identity() - wx * 0.5 + wx * wx * d;
    SpatialMotion::new(w, vinv * t.translation)
}

/// Rotation vector of a rotation matrix (angle in [0, pi]).
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let rot = nalgebra::Rotation3::from_matrix_unchecked(*r);
    let q = UnitQuaternion::from_rotation_matrix(&rot);
    quat_log(&q)
}

/// Rotation vector of a unit quaternion, taking the shorter of the two equivalent rotations.
pub fn quat_log(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (mut w, mut v) = (q.w, q.imag());
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let s = v.norm();
    if s < 1e-12 {
        // atan2(s, w) / s -> 1 / w as s -> 0 (w ~ 1 here).
        v * (2.0 / w)
    } else {
        v * (2.0 * s.atan2(w) / s)
    }
}

/// Unit quaternion of a rotation vector (exact exponential).
pub fn quat_exp(w: &Vector3<f64>) -> UnitQuaternion<f64> {
    let theta = w.norm();
    let half = 0.5 * theta;
    let k = if theta < 1e-6 {
        0.5 - theta * theta / 48.0
    } else {
        half.sin() / theta
    };
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        half.cos(),
        w.x * k,
        w.y * k,
        w.z * k,
    ))
}

#[cfg(test)]
mod tests;
