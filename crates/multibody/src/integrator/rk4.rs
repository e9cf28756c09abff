//! Classical fixed-step fourth-order Runge-Kutta (Kutta 1901; Hairer, Norsett & Wanner I, Table 1.2).

// Index loops mirror the Butcher tableau's sums over stages, component by component.
#![allow(clippy::needless_range_loop)]

use super::{check_inputs, non_finite, Budget, IntegrateError, OdeSystem, Stats};

/// Fixed-step RK4. Each output interval is split into the fewest equal steps no longer than `h`, so
/// the integrator lands exactly on every output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk4 {
    /// Maximum step (s), > 0.
    pub h: f64,
}

/// Scratch vectors for [`Rk4`], allocated once per system size.
#[derive(Clone, Debug)]
pub struct Rk4Workspace {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4Workspace {
    /// Workspace for states of length `dim`.
    pub fn new(dim: usize) -> Self {
        Self {
            k1: vec![0.0; dim],
            k2: vec![0.0; dim],
            k3: vec![0.0; dim],
            k4: vec![0.0; dim],
            tmp: vec![0.0; dim],
        }
    }

    fn resize(&mut self, dim: usize) {
        for v in [
            &mut self.k1,
            &mut self.k2,
            &mut self.k3,
            &mut self.k4,
            &mut self.tmp,
        ] {
            v.resize(dim, 0.0);
        }
    }
}

impl Rk4 {
    /// One RK4 step of size `h` from `(t, y)`, in place, followed by [`OdeSystem::project`].
    pub fn step<S: OdeSystem + ?Sized>(
        sys: &mut S,
        ws: &mut Rk4Workspace,
        t: f64,
        h: f64,
        y: &mut [f64],
    ) {
        let n = y.len();
        ws.resize(n);
        sys.derivative(t, y, &mut ws.k1);
        for i in 0..n {
            ws.tmp[i] = y[i] + 0.5 * h * ws.k1[i];
        }
        sys.derivative(t + 0.5 * h, &ws.tmp, &mut ws.k2);
        for i in 0..n {
            ws.tmp[i] = y[i] + 0.5 * h * ws.k2[i];
        }
        sys.derivative(t + 0.5 * h, &ws.tmp, &mut ws.k3);
        for i in 0..n {
            ws.tmp[i] = y[i] + h * ws.k3[i];
        }
        sys.derivative(t + h, &ws.tmp, &mut ws.k4);
        for i in 0..n {
            y[i] += h / 6.0 * (ws.k1[i] + 2.0 * ws.k2[i] + 2.0 * ws.k3[i] + ws.k4[i]);
        }
        sys.project(t + h, y);
    }

    /// Integrates from `(t0, y)` through every time of `t_out`, calling `callback(index, t, y)` at
    /// each; `y` holds the state at the last output time on return.
    pub fn integrate<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Rk4Workspace,
        t0: f64,
        y: &mut [f64],
        t_out: &[f64],
        callback: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: OdeSystem + ?Sized,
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
        ws: &mut Rk4Workspace,
        t0: f64,
        y: &mut [f64],
        t_out: &[f64],
        budget: Budget,
        mut callback: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: OdeSystem + ?Sized,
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
                // The fewest equal steps no longer than h (up to roundoff: an interval of exactly
                // k steps must not become k + 1 because 0.01 / 0.002 = 5.000000000000001).
                let n_steps = (span / self.h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
                let h = span / n_steps as f64;
                for k in 0..n_steps {
                    // Times are recomputed from the interval start so roundoff does not accumulate.
                    let t_k = t + k as f64 * h;
                    budget.check(t_k, stats.accepted)?;
                    Self::step(sys, ws, t_k, h, y);
                    stats.accepted += 1;
                    stats.evaluations += 4;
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
