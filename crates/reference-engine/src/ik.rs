//! Posture by inverse kinematics: a stiffness-weighted least-squares root solver (docs/model.md,
//! "Two couplings"; the paper's "linearized least-squares root solver").
//!
//! # Problem
//! Find the joint angles `q` (n = 31) that satisfy the closure constraints `c(q) = 0` (m = 18: the right
//! boot on the foot restraint, each palm on the wheel rim, position and orientation) and, among the
//! `n - m` redundant directions, minimise the joint-spring energy
//! `E(q) = 1/2 sum_j k_j (q_j - q_b,j)^2 + 1/2 sum_j k_l (q_j - q_l,j)^2 [past a stop]` (eqs. 6-7).
//!
//! # Iteration (Newton on the KKT conditions)
//! With `g = dE/dq`, `H = diag(k_j + k_l [past a stop])`, `J = dc/dq` and the multipliers `lambda`,
//! the KKT point satisfies `g + J^T lambda = 0`, `c = 0`. Each Newton step solves
//! `[W J^T; J 0] [dq; lambda+] = [-g; -c]` with the exact Lagrangian Hessian
//! `W = H + sum_r lambda_r d2c_r/dq2` ([`crate::posture`] has the closed-form curvature), so it
//! converges quadratically. A Gauss-Newton step (`W = H`) would converge only linearly, and rates from
//! `H`-weighted pseudo-inverses would not be the derivative of the solved posture: measured on the
//! STS-49 run they differed from central differences of the posture by up to 100 %.
//!
//! # Rates
//! Differentiating the KKT conditions in time gives `J qdot = w` (w: the twists the bar imposes on
//! the constraint frames) together with `W qdot + J^T lambda_dot = 0`, and `J qddot = a - Jdot qdot`
//! with `W qddot + J^T lambda_ddot = -D2G`, the second directional derivative of the Lagrangian
//! gradient along the path; so the rates are exactly those of the posture.

use nalgebra::DVector;

/// Settings of the root solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSettings {
    /// Converged when the residual norm is below this (m and rad mixed, both ~1e-10 is roundoff-level).
    pub tol_residual: f64,
    /// ... and the step norm is below this (rad).
    pub tol_step: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for IkSettings {
    /// Residual and step tolerances of 1e-10 (m and rad: 0.1 nm at the palms); Newton's quadratic
    /// convergence lets the iteration stop once the step is below the square root of the tolerance.
    fn default() -> Self {
        IkSettings {
            tol_residual: 1e-10,
            tol_step: 1e-10,
            max_iterations: 30,
        }
    }
}

/// The joint springs: bias angles, stiffness, stop limits and stop stiffness (SI: rad, N m/rad).
#[derive(Clone, Debug, PartialEq)]
pub struct JointSprings {
    pub q_bias: DVector<f64>,
    /// `w_j k_j`: eq. 6 stiffness times the joint's posture-rule weight, N m/rad.
    pub stiffness: DVector<f64>,
    pub lower: DVector<f64>,
    pub upper: DVector<f64>,
    pub stop_stiffness: f64,
}

impl JointSprings {
    /// Gradient and diagonal Hessian of the spring energy at `q`.
    pub fn gradient_hessian(&self, q: &DVector<f64>, g: &mut DVector<f64>, h: &mut DVector<f64>) {
        for j in 0..q.len() {
            let mut gj = self.stiffness[j] * (q[j] - self.q_bias[j]);
            let mut hj = self.stiffness[j];
            if q[j] > self.upper[j] {
                gj += self.stop_stiffness * (q[j] - self.upper[j]);
                hj += self.stop_stiffness;
            } else if q[j] < self.lower[j] {
                gj += self.stop_stiffness * (q[j] - self.lower[j]);
                hj += self.stop_stiffness;
            }
            g[j] = gj;
            h[j] = hj;
        }
    }

    /// The spring energy at `q`, J.
    pub fn energy(&self, q: &DVector<f64>) -> f64 {
        let mut e = 0.0;
        for j in 0..q.len() {
            e += 0.5 * self.stiffness[j] * (q[j] - self.q_bias[j]).powi(2);
            let past = if q[j] > self.upper[j] {
                q[j] - self.upper[j]
            } else if q[j] < self.lower[j] {
                q[j] - self.lower[j]
            } else {
                0.0
            };
            e += 0.5 * self.stop_stiffness * past * past;
        }
        e
    }
}

/// Why the posture could not be found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IkError {
    #[error("inverse kinematics did not converge at t = {t} s: residual {residual:e} after {iterations} iterations")]
    NotConverged {
        t: f64,
        residual: f64,
        iterations: usize,
    },
    #[error("inverse kinematics: singular constraint system at t = {t} s")]
    Singular { t: f64 },
}

/// Outcome of one solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkReport {
    pub iterations: usize,
    pub residual: f64,
}
