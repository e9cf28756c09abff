//! Fixed-step linearly implicit Rosenbrock-W method ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999,
//! SIAM J. Sci. Comput. 20(4), eq. 2.1-2.3): second order for *any* matrix `A` in the stage
//! equations (a W-method), L-stable when `A` is the exact Jacobian.
//!
//! ```text
//! (I - g h A) k1 = f(t, y)
//! (I - g h A) k2 = f(t + h, y + h k1) - 2 k1
//! y_new = y + h (3/2 k1 + 1/2 k2),      g = 1 + 1/sqrt(2)
//! ```
//!
//! Use it when the stiffness of a system comes from one identifiable linear term (joint damping),
//! whose Jacobian the system can supply cheaply as `A`: the step is then limited by accuracy, not
//! by the stability of an explicit method.

// Index loops mirror the stage formulas component by component.
#![allow(clippy::needless_range_loop)]

use super::{check_inputs, non_finite, Budget, IntegrateError, OdeSystem, Stats};

/// A system that can solve the stage equations `(I - g h A) k = r` of a W-method.
pub trait LinearlyImplicit: OdeSystem {
    /// Prepares `I - gamma_h A` at `(t, y)`; called once per step, right after the derivative at
    /// `(t, y)`.
    fn prepare(&mut self, t: f64, y: &[f64], gamma_h: f64);
    /// Solves `(I - gamma_h A) k = r` in place (`r` becomes `k`).
    fn solve(&mut self, r: &mut [f64]);
}

/// ROS2 at a fixed step; each output interval is split into the fewest equal steps no longer than
/// `h`, so it lands exactly on every output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ros2 {
    /// Maximum step (s), > 0.
    pub h: f64,
}

/// Scratch vectors for [`Ros2`].
#[derive(Clone, Debug)]
pub struct Ros2Workspace {
    k1: Vec<f64>,
    k2: Vec<f64>,
    tmp: Vec<f64>,
}

impl Ros2Workspace {
    /// Workspace for states of length `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            tmp: vec![0.0; dim],
        }
    }
    fn resize(&mut self, dim: usize) {
        for v in [&mut self.k1, &mut self.k2, &mut self.tmp] {
            v.resize(dim, 0.0);
        }
    }
}

/// `1 + 1/sqrt(2)`: makes ROS2 L-stable (Verwer et al. 1999).
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

impl Ros2 {
    /// One ROS2 step of size `h` from `(t, y)`, in place, followed by [`OdeSystem::project`].
    pub fn step<S: LinearlyImplicit + ?Sized>(
        sys: &mut S,
        ws: &mut Ros2Workspace,
        t: f64,
        h: f64,
        y: &mut [f64],
    ) {
        let n = y.len();
        ws.resize(n);
        sys.derivative(t, y, &mut ws.k1);
        sys.prepare(t, y, GAMMA * h);
        sys.solve(&mut ws.k1);
        for i in 0..n {
            ws.tmp[i] = y[i] + h * ws.k1[i];
        }
        sys.derivative(t + h, &ws.tmp, &mut ws.k2);
        for i in 0..n {
            ws.k2[i] -= 2.0 * ws.k1[i];
        }
        sys.solve(&mut ws.k2);
        for i in 0..n {
            y[i] += h * (1.5 * ws.k1[i] + 0.5 * ws.k2[i]);
        }
        sys.project(t + h, y);
    }

    /// Integrates from `(t0, y)` through every time of `t_out`, calling `callback(index, t, y)` at
    /// each; `y` holds the state at the last output time on return.
    pub fn integrate<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Ros2Workspace,
        t0: f64,
        y: &mut [f64],
        t_out: &[f64],
        callback: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: LinearlyImplicit + ?Sized,
        F: FnMut(usize, f64, &[f64]),
    {
        self.integrate_within(sys, ws, t0, y, t_out, Budget::UNLIMITED, callback)
    }

    /// [`Self::integrate`] within `budget`: stops with [`IntegrateError::TooManySteps`] before the
    /// step that would exceed its step count, with [`IntegrateError::DeadlinePassed`] at the first
    /// step begun after its deadline.
    #[allow(clippy::too_many_arguments)] // `integrate`'s arguments plus the budget
    pub fn integrate_within<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Ros2Workspace,
        t0: f64,
        y: &mut [f64],
        t_out: &[f64],
        budget: Budget,
        mut callback: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: LinearlyImplicit + ?Sized,
        F: FnMut(usize, f64, &[f64]),
    {
        if !(self.h.is_finite() && self.h > 0.0) {
            return Err(IntegrateError::BadSetting {
                name: "h",
                value: self.h,
                problem: "must be finite and > 0",
            });
        }
        check_inputs(sys.dim(), y.len(), t0, t_out)?;
        ws.resize(y.len());
        let mut stats = Stats::default();
        let mut t = t0;
        for (index, &t_next) in t_out.iter().enumerate() {
            let span = t_next - t;
            if span > 0.0 {
                let n_steps = (span / self.h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
                let h = span / n_steps as f64;
                for k in 0..n_steps {
                    let t_k = t + k as f64 * h;
                    budget.check(t_k, stats.accepted)?;
                    Self::step(sys, ws, t_k, h, y);
                    stats.accepted += 1;
                    stats.evaluations += 2;
                    if let Some(e) = non_finite(t_k, y, &[]) {
                        return Err(e);
                    }
                }
                t = t_next;
            }
            callback(index, t, y);
        }
        Ok(stats)
    }
}
