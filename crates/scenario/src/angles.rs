//! Reading a ball joint's anatomical angles back from its rotation (docs/model.md, "Joint torques").
//!
//! Every rotation off gimbal lock has two angle triples in the convention
//! `R = Rx(roll) Ry(yaw) Rz(pitch)`: the principal one, `(r, y, p)` with yaw in [-90, 90] deg, and
//! `(r + 180, 180 - y, p + 180)` deg. The scenario's ranges of motion reach past 90 deg of yaw (the
//! shoulder to 97, the wrist to -113), where the principal triple is the wrong posture: a wrist at
//! (10, 100, 20) deg reads (-170, 80, -160). [`BallReadback::angles`] picks, of the two, the triple
//! closest to the joint's range of motion (the sum of squared excursions past the limits), then the
//! one nearest the bias posture; each angle is taken within 180 deg of its range's midpoint. The
//! reading is a function of the rotation alone (no history), so eqs. 6-7 stay a potential on the
//! rotation. For every joint but the shoulder one of the two triples always lies outside the range
//! (roll or pitch range narrower than 180 deg, or yaw range not reaching past 90 deg), so every
//! posture inside the limits reads back as itself; the shoulder's ranges (roll 182 deg, pitch 249
//! deg wide, yaw to 97) admit both triples in one corner (yaw beyond 83 deg, roll within 2 deg of
//! its lower limit, pitch below 8 deg), where the reading is the one nearer the bias. At yaw = +-90
//! deg exactly only `roll -/+ pitch` is defined: there the convention itself is singular.

use nalgebra::{Matrix3, Rotation3, Vector3};
use std::f64::consts::{PI, TAU};

/// `Rx(roll) Ry(yaw) Rz(pitch)`, angles in rad.
pub fn ryp_matrix(roll: f64, yaw: f64, pitch: f64) -> Matrix3<f64> {
    let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), roll);
    let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), yaw);
    let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), pitch);
    (rx * ry * rz).into_inner()
}

/// The principal `(roll, yaw, pitch)` of `r = Rx Ry Rz` (rad): yaw in [-pi/2, pi/2], roll and
/// pitch in (-pi, pi]. With `R = Rx(a) Ry(b) Rz(c)`: `R[0][2] = sin b`, `R[1][2] = -sin a cos b`,
/// `R[2][2] = cos a cos b`, `R[0][1] = -cos b sin c`, `R[0][0] = cos b cos c`.
pub fn ryp_principal(r: &Matrix3<f64>) -> [f64; 3] {
    let yaw = r[(0, 2)].clamp(-1.0, 1.0).asin();
    let roll = (-r[(1, 2)]).atan2(r[(2, 2)]);
    let pitch = (-r[(0, 1)]).atan2(r[(0, 0)]);
    [roll, yaw, pitch]
}

/// What a ball joint's rotation is read back against: its eq. 7 limits and eq. 6 bias (rad), per
/// angle (roll, yaw, pitch).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallReadback {
    /// `(min, max)` per angle, rad.
    pub limits: [(f64, f64); 3],
    /// Bias angles, rad.
    pub bias: [f64; 3],
}

impl BallReadback {
    /// No range of motion (every angle unbounded) and a zero bias: the triple nearest zero.
    pub fn unbounded() -> BallReadback {
        BallReadback {
            limits: [(f64::NEG_INFINITY, f64::INFINITY); 3],
            bias: [0.0; 3],
        }
    }

    /// The anatomical `(roll, yaw, pitch)` (rad) of the ball-joint rotation `r` (module docs).
    pub fn angles(&self, r: &Matrix3<f64>) -> [f64; 3] {
        let p = ryp_principal(r);
        let a = self.nearest_turn(p);
        let b = self.nearest_turn([p[0] + PI, PI - p[1], p[2] + PI]);
        let (ea, eb) = (self.excursion(&a), self.excursion(&b));
        if eb < ea || (eb == ea && self.bias_distance(&b) < self.bias_distance(&a)) {
            b
        } else {
            a
        }
    }

    /// Each angle moved by whole turns to within pi of its range's midpoint (of the bias when the
    /// range is unbounded).
    fn nearest_turn(&self, x: [f64; 3]) -> [f64; 3] {
        let mut out = x;
        for (k, o) in out.iter_mut().enumerate() {
            let (lo, hi) = self.limits[k];
            let centre = if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                self.bias[k]
            };
            *o -= TAU * ((*o - centre) / TAU).round();
        }
        out
    }

    /// Sum of squared excursions past the limits, rad^2 (zero inside the range).
    fn excursion(&self, x: &[f64; 3]) -> f64 {
        x.iter()
            .zip(&self.limits)
            .map(|(v, (lo, hi))| {
                let d = if v > hi {
                    v - hi
                } else if v < lo {
                    lo - v
                } else {
                    0.0
                };
                d * d
            })
            .sum()
    }

    fn bias_distance(&self, x: &[f64; 3]) -> f64 {
        x.iter()
            .zip(&self.bias)
            .map(|(v, b)| (v - b) * (v - b))
            .sum()
    }
}

impl crate::Joint {
    /// The read-back of this joint's rotation ([`BallReadback`]); a hinge's first angle only.
    pub fn ball_readback(&self) -> BallReadback {
        let mut r = BallReadback::unbounded();
        for k in 0..self.limits.len().min(3) {
            r.limits[k] = self.limits[k];
        }
        for k in 0..self.bias.len().min(3) {
            r.bias[k] = self.bias[k];
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deg(x: [f64; 3]) -> [f64; 3] {
        x.map(f64::to_radians)
    }

    /// The right wrist of docs/model.md, "Ranges of motion".
    fn wrist() -> BallReadback {
        BallReadback {
            limits: [
                (-27f64.to_radians(), 47f64.to_radians()),
                (-113f64.to_radians(), 77f64.to_radians()),
                (-99f64.to_radians(), 90f64.to_radians()),
            ],
            bias: [0.0; 3],
        }
    }

    /// Round-off of the atan2/asin read-back at yaw 100 deg (cos yaw = -0.17).
    const TOL_ANGLE: f64 = 1e-12;

    #[test]
    fn a_wrist_at_100_deg_of_yaw_reads_back_as_itself() {
        let x = deg([10.0, 100.0, 20.0]);
        let r = ryp_matrix(x[0], x[1], x[2]);
        let p = ryp_principal(&r);
        // The principal triple is the other posture of the same rotation.
        let other = deg([-170.0, 80.0, -160.0]);
        for k in 0..3 {
            assert!((p[k] - other[k]).abs() < TOL_ANGLE, "principal {p:?}");
        }
        let a = wrist().angles(&r);
        for k in 0..3 {
            assert!((a[k] - x[k]).abs() < TOL_ANGLE, "read {a:?}");
        }
    }

    #[test]
    fn past_the_limit_the_reading_stays_on_the_limit_side() {
        // 10 deg past the wrist's yaw stop in both directions: the stop must see the excursion.
        for yaw in [87.0, -123.0] {
            let x = deg([5.0, yaw, -30.0]);
            let a = wrist().angles(&ryp_matrix(x[0], x[1], x[2]));
            assert!((a[1] - x[1]).abs() < TOL_ANGLE, "yaw {yaw}: {a:?}");
        }
    }

    #[test]
    fn every_posture_inside_a_range_narrower_than_a_half_turn_reads_back_as_itself() {
        let ranges = wrist();
        let mut n = 0;
        for i in 0..=10 {
            for j in 0..=20 {
                for k in 0..=10 {
                    let f = |t: usize, m: usize, (lo, hi): (f64, f64)| {
                        lo + (hi - lo) * t as f64 / m as f64
                    };
                    let x = [
                        f(i, 10, ranges.limits[0]),
                        f(j, 20, ranges.limits[1]),
                        f(k, 10, ranges.limits[2]),
                    ];
                    // Within 0.5 deg of gimbal lock roll and pitch are ill-conditioned.
                    if (x[1].abs() - PI / 2.0).abs() < 0.5f64.to_radians() {
                        continue;
                    }
                    let a = ranges.angles(&ryp_matrix(x[0], x[1], x[2]));
                    for c in 0..3 {
                        assert!((a[c] - x[c]).abs() < 1e-9, "{x:?} read {a:?}");
                    }
                    n += 1;
                }
            }
        }
        assert!(n > 2000);
    }

    #[test]
    fn unbounded_reading_is_the_principal_triple_near_zero() {
        let x = [0.3, -0.4, 1.1];
        let a = BallReadback::unbounded().angles(&ryp_matrix(x[0], x[1], x[2]));
        for c in 0..3 {
            assert!((a[c] - x[c]).abs() < TOL_ANGLE);
        }
    }
    /// Every ball joint of the STS-49 asset on a grid over its range of motion: the reading is the
    /// posture itself, except where the other triple of the same rotation is inside the range too
    /// (the shoulder's corner, module docs), where it is the one nearer the bias.
    #[test]
    fn every_posture_inside_the_asset_ranges_reads_back_as_itself_or_its_nearer_twin() {
        let scn = crate::Scenario::from_json_str(
            include_str!("../../../assets/sts49.json"),
            "assets/sts49.json",
        )
        .expect("asset");
        let (mut n, mut twins) = (0, 0);
        for j in scn
            .astronaut
            .joints
            .iter()
            .filter(|j| j.kind == crate::JointKind::Ball)
        {
            let rb = j.ball_readback();
            let m = 12;
            let at = |t: usize, (lo, hi): (f64, f64)| lo + (hi - lo) * t as f64 / m as f64;
            for i in 0..=m {
                for jj in 0..=m {
                    for k in 0..=m {
                        let x = [
                            at(i, rb.limits[0]),
                            at(jj, rb.limits[1]),
                            at(k, rb.limits[2]),
                        ];
                        if (x[1].abs() - PI / 2.0).abs() < 0.5f64.to_radians() {
                            continue;
                        }
                        let a = rb.angles(&ryp_matrix(x[0], x[1], x[2]));
                        n += 1;
                        if (0..3).all(|c| (a[c] - x[c]).abs() < 1e-9) {
                            continue;
                        }
                        // A twin: inside the range, the same rotation, nearer the bias.
                        twins += 1;
                        assert!(rb.excursion(&a) == 0.0, "{}: {x:?} read {a:?}", j.name);
                        let (ra, rx) = (ryp_matrix(a[0], a[1], a[2]), ryp_matrix(x[0], x[1], x[2]));
                        assert!((ra - rx).amax() < 1e-12, "{}: {x:?} read {a:?}", j.name);
                        assert!(rb.bias_distance(&a) <= rb.bias_distance(&x), "{}", j.name);
                        assert!(j.name.ends_with("shoulder"), "{}: {x:?} read {a:?}", j.name);
                    }
                }
            }
        }
        assert!(n > 10_000, "{n} postures");
        assert!(twins < n / 100, "{twins} twins of {n}");
    }
}
