//! The anatomical angle convention `R_distal_in_proximal = Rx(roll) Ry(yaw) Rz(pitch)` and its rate
//! matrices (`docs/model.md`).

use nalgebra::Matrix3;

/// `Rx(roll) Ry(yaw) Rz(pitch)` (`docs/model.md`; the one definition is [`scenario::ryp_matrix`]).
pub fn ryp_matrix(roll: f64, yaw: f64, pitch: f64) -> Matrix3<f64> {
    scenario::ryp_matrix(roll, yaw, pitch)
}

/// The principal inverse of [`ryp_matrix`]: `(roll, yaw, pitch)` with yaw in `[-pi/2, pi/2]`
/// ([`scenario::ryp_principal`]). A joint's angles are read back with its range of motion instead
/// ([`scenario::BallReadback`]): past 90 deg of yaw the principal triple is the other posture.
pub fn ryp_angles(r: &Matrix3<f64>) -> (f64, f64, f64) {
    let [roll, yaw, pitch] = scenario::ryp_principal(r);
    (roll, yaw, pitch)
}

/// `E` with `omega_distal = E (roll', yaw', pitch')` for `R = Rx Ry Rz` (angular velocity of distal
/// relative to proximal in distal axes).
pub fn ryp_rate_matrix(_roll: f64, yaw: f64, pitch: f64) -> Matrix3<f64> {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    // Columns: Rz(p)ᵀ Ry(y)ᵀ x, Rz(p)ᵀ y, z.
    Matrix3::new(cy * cp, sp, 0.0, -cy * sp, cp, 0.0, sy, 0.0, 1.0)
}

/// Time derivative of [`ryp_rate_matrix`] at angle rates `(_, yaw', pitch')`.
pub fn ryp_rate_matrix_dot(yaw: f64, pitch: f64, yaw_rate: f64, pitch_rate: f64) -> Matrix3<f64> {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let d_yaw = Matrix3::new(-sy * cp, 0.0, 0.0, sy * sp, 0.0, 0.0, cy, 0.0, 0.0);
    let d_pitch = Matrix3::new(-cy * sp, cp, 0.0, -cy * cp, -sp, 0.0, 0.0, 0.0, 0.0);
    d_yaw * yaw_rate + d_pitch * pitch_rate
}
