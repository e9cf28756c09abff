//! The v-guide / ring contact law (paper eqs. 1-3 with docs/model.md, "Contact law"), one side at
//! a time.
//!
//! # Geometry
//! The ring is the circle of radius `r_s` about `centre` in the plane normal to `n` (world, unit,
//! pointing out of the ring face toward the astronaut). For the v-guide apex `p` let
//! `w = p - centre`, `h = w . n` and `w_p = w - h n` (the in-plane part). The radial unit is
//! `r = w_p / |w_p|`, the satellite's contact point is the nearest ring point `q = centre + r_s r`
//! (recomputed at every instant), and the tangent is `t = n x r`. The deviation (eq. 1) is
//! `delta = p - q = h n + (|w_p| - r_s) r`.
//!
//! # Signs
//! - Penetration `d_n = -delta . n` (> 0 when the apex is past the ring face, into the satellite);
//!   negative `d_n` is the gap.
//! - Radial deviation `d_r = delta . r` (> 0 when the apex is outside the ring circle).
//! - Rates are the relative velocity `v_rel = v_apex - v_q` of the two material points (the bar's at
//!   `p`, the satellite's at `q`) projected: `d_n' = -v_rel . n`, `d_r' = v_rel . r`; the sliding
//!   speed is `v_t = v_rel . t`.
//!
//! # The gate (the v-guide's mouth)
//! No component of the force acts unless the ring lip is inside the v-guide's mouth and the apex is
//! past the ring face: [`scenario::GuideMouth::holds`] (`d_n > 0` and `|d_r| <=`
//! [`scenario::GuideMouth::capture_range`]), the same test in both engines. With
//! `normal_gate = Ungated` (a comparison option, not a physical setting) the normal law and friction
//! act whenever `d_n > 0`, at any radial offset, and the radial spring only inside the mouth.
//!
//! # The law (forces on the bar, world, N), while the gate is open
//! - Normal, eq. 2, unilateral: `F_n = max(0, K_n d_n + B_n d_n')` along `+n` (the damper can not
//!   pull: the satellite can drift away, which is how contact is lost). With
//!   `model = HuntCrossley { alpha }`: `F_n = max(0, K_n d_n (1 + 3/2 alpha d_n'))`
//!   ([`normal_force`]).
//! - Radial, eq. 2: `-(K_r d_r + B_r d_r') r` (the flanks centre the lip in the V).
//! - Tangential, eq. 3: `f_t t` with `f_t = -mu F_n v_t / max(|v_t|, v_reg)`: Coulomb friction
//!   opposite to the apex's sliding relative to the ring, linear below `v_reg` (regularised so the
//!   law is continuous at zero sliding speed).
//!
//! # Where the force acts
//! The total force acts on the bar at the apex `p`, and its opposite acts on the satellite at the
//! same world point `p` (a point of the satellite's rigid extension, not `q`). Equal, opposite and
//! collinear forces make the pair's linear and angular momentum exact; applying the satellite's
//! share at `q` instead would add the couple `delta x F`.

use crate::body::BodyState;
use nalgebra::{Unit, Vector3};
use scenario::{Contact, ContactModel, NormalGate, Ring};

/// The contact law's result for one v-guide.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// The gate is open, so the law's force acts: the apex is past the ring face and the ring lip
    /// is inside the mouth (with `normal_gate = Ungated`: `d_n > 0` alone).
    pub in_contact: bool,
    /// The radial spring acts (in contact and the lip inside the mouth).
    pub radial_active: bool,
    /// Penetration d_n, m (negative: gap).
    pub d_n: f64,
    /// Radial deviation d_r, m.
    pub d_r: f64,
    /// Penetration rate d_n', m/s.
    pub d_n_rate: f64,
    /// Radial deviation rate d_r', m/s.
    pub d_r_rate: f64,
    /// Sliding speed of the apex relative to the ring along `t`, m/s.
    pub v_t: f64,
    /// Normal force magnitude F_n >= 0, N (acts on the bar along `+n`).
    pub f_n: f64,
    /// Radial force on the bar along `r`, N (signed).
    pub f_r: f64,
    /// Friction force on the bar along `t`, N (signed).
    pub f_t: f64,
    /// Total force of the satellite on the bar, world, N. The satellite receives `-force`.
    pub force: Vector3<f64>,
    /// Application point of `force` (and of `-force` on the satellite), world, m: the apex.
    pub point: Vector3<f64>,
    /// The nearest ring point q, world, m.
    pub ring_point: Vector3<f64>,
    /// Ring normal n (toward the astronaut), world.
    pub n: Unit<Vector3<f64>>,
    /// Radial unit r, world.
    pub r: Unit<Vector3<f64>>,
    /// Tangent t = n x r, world.
    pub t: Unit<Vector3<f64>>,
}

impl ContactForce {
    /// The friction part of [`ContactForce::force`] (the bar's share), world, N.
    pub fn friction_on_bar(&self) -> Vector3<f64> {
        self.t.into_inner() * self.f_t
    }

    /// Force on the satellite, world, N.
    pub fn force_on_satellite(&self) -> Vector3<f64> {
        -self.force
    }
}

/// The normal law's magnitude (eq. 2, or its Hunt-Crossley form), N, for a penetration `d_n` > 0 (m)
/// at the rate `d_n_rate` (m/s); never negative (the ring can not pull the guide).
pub fn normal_force(params: &Contact, d_n: f64, d_n_rate: f64) -> f64 {
    let f = match params.model {
        ContactModel::Linear => params.k_normal * d_n + params.b_normal * d_n_rate,
        ContactModel::HuntCrossley { alpha } => {
            params.k_normal * d_n * (1.0 + 1.5 * alpha * d_n_rate)
        }
    };
    f.max(0.0)
}

/// Contact force between one v-guide apex of the bar and the satellite's ring (eqs. 1-3).
///
/// # Arguments
/// `bar`, `satellite`: states in the world frame; `apex_body`: the v-guide apex in the bar frame,
/// m; `ring`: the ring in the satellite body frame; `params`: K_n, K_r (N/m), B_n, B_r (N s/m), mu,
/// the v-guide's mouth (m), v_reg (m/s), gate and normal law. See the module docs for frames, signs,
/// the gate and where it acts.
///
/// If the apex lies exactly on the ring axis the radial direction is undefined; the satellite's
/// body y axis (or z, if y is along the normal), made perpendicular to `n`, is used.
pub fn contact_force(
    bar: &BodyState,
    apex_body: &Vector3<f64>,
    satellite: &BodyState,
    ring: &Ring,
    params: &Contact,
) -> ContactForce {
    let p = bar.point_world(apex_body);
    let centre = satellite.point_world(&ring.centre_body);
    let n = Unit::new_normalize(satellite.vector_world(ring.normal_body.as_ref()));
    let w = p - centre;
    let h = w.dot(&n);
    let w_plane = w - n.into_inner() * h;
    let rho = w_plane.norm();
    let r = if rho > 0.0 {
        Unit::new_normalize(w_plane)
    } else {
        let nb = ring.normal_body.into_inner();
        let guess = if nb.y.abs() < 0.9 {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let perp_body = guess - nb * guess.dot(&nb);
        Unit::new_normalize(satellite.vector_world(&perp_body))
    };
    let t = Unit::new_normalize(n.cross(&r));
    let q = centre + r.into_inner() * ring.radius;

    let d_n = -h;
    let d_r = rho - ring.radius;
    let v_rel = bar.point_velocity(&p) - satellite.point_velocity(&q);
    let d_n_rate = -v_rel.dot(&n);
    let d_r_rate = v_rel.dot(&r);
    let v_t = v_rel.dot(&t);

    let in_contact = match params.normal_gate {
        NormalGate::Mouth => params.mouth.holds(d_n, d_r),
        NormalGate::Ungated => d_n > 0.0,
    };
    let radial_active = in_contact && params.mouth.holds(d_n, d_r);
    let f_n = if in_contact {
        normal_force(params, d_n, d_n_rate)
    } else {
        0.0
    };
    let f_r = if radial_active {
        -(params.k_radial * d_r + params.b_radial * d_r_rate)
    } else {
        0.0
    };
    let f_t = if in_contact {
        -params.mu * f_n * v_t / v_t.abs().max(params.v_reg)
    } else {
        0.0
    };
    let force = n.into_inner() * f_n + r.into_inner() * f_r + t.into_inner() * f_t;
    ContactForce {
        in_contact,
        radial_active,
        d_n,
        d_r,
        d_n_rate,
        d_r_rate,
        v_t,
        f_n,
        f_r,
        f_t,
        force,
        point: p,
        ring_point: q,
        n,
        r,
        t,
    }
}
