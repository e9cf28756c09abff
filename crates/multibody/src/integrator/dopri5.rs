//! Adaptive embedded Dormand-Prince 5(4) with PI step-size control and dense output.
//!
//! Coefficients, error norm, PI controller, initial-step heuristic and 4th-order continuous
//! extension follow Hairer's `dopri5` (Hairer, Norsett & Wanner, *Solving ODEs I*, 2nd ed., Sec. II.4,
//! II.5 and II.6, Table 5.2; the code `DOPRI5` of 1996). The 5th-order solution is propagated (local
//! extrapolation); the 4th-order embedded one only estimates the error.

// Index loops mirror the Butcher tableau's sums over stages, component by component.
#![allow(clippy::needless_range_loop)]

use super::{check_inputs, non_finite, Budget, IntegrateError, OdeSystem, Stats};

/// How [`Dopri5`] produces the state at the requested output times.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputMode {
    /// Shorten the step so it ends exactly on each output time (no interpolation error).
    Land,
    /// Step freely, evaluate the 4th-order continuous extension at output times.
    Dense,
}

/// Dormand-Prince 5(4) settings.
///
/// The mixed error test per component is `|err_i| <= atol + rtol * max(|y_i|, |y_new_i|)` in the RMS
/// norm; a step is accepted when that norm is <= 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5 {
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance (units of the state), > 0.
    pub atol: f64,
    /// First step (s); 0 chooses it automatically (Hairer's `hinit`).
    pub h_init: f64,
    /// Largest step (s), > 0.
    pub h_max: f64,
    /// Smallest step (s) before giving up, >= 0.
    pub h_min: f64,
    /// Step budget (accepted plus rejected).
    pub max_steps: usize,
    /// Safety factor of the controller, in (0, 1).
    pub safety: f64,
    /// PI controller parameter beta (Hairer: 0.04; 0 gives the standard I controller).
    pub beta: f64,
    /// Smallest step ratio h_new / h per step, in (0, 1).
    pub fac_min: f64,
    /// Largest step ratio h_new / h per step, > 1.
    pub fac_max: f64,
    /// Exact landing or dense output.
    pub output: OutputMode,
}

impl Default for Dopri5 {
    /// Hairer's defaults with `rtol = atol = 1e-8`, unlimited step and exact landing.
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-8,
            h_init: 0.0,
            h_max: f64::INFINITY,
            h_min: 0.0,
            max_steps: 10_000_000,
            safety: 0.9,
            beta: 0.04,
            fac_min: 0.2,
            fac_max: 10.0,
            output: OutputMode::Land,
        }
    }
}

/// Scratch vectors for [`Dopri5`], allocated once per system size.
#[derive(Clone, Debug)]
pub struct Dopri5Workspace {
    k: [Vec<f64>; 7],
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    y_out: Vec<f64>,
    /// Continuous-extension coefficients (Hairer's `rcont1..5`).
    rcont: [Vec<f64>; 5],
}

impl Dopri5Workspace {
    /// Workspace for states of length `dim`.
    pub fn new(dim: usize) -> Self {
        let v = || vec![0.0; dim];
        Self {
            k: [v(), v(), v(), v(), v(), v(), v()],
            y_stage: v(),
            y_new: v(),
            y_out: v(),
            rcont: [v(), v(), v(), v(), v()],
        }
    }

    fn resize(&mut self, dim: usize) {
        for v in self.k.iter_mut().chain(self.rcont.iter_mut()) {
            v.resize(dim, 0.0);
        }
        self.y_stage.resize(dim, 0.0);
        self.y_new.resize(dim, 0.0);
        self.y_out.resize(dim, 0.0);
    }
}

// Dormand & Prince (1980) tableau, as printed in Hairer, Norsett & Wanner I, Table 5.2.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order weights minus the embedded 4th-order ones.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Continuous extension of order 4 (Hairer's `dopri5`, Shampine 1986).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

impl Dopri5 {
    fn validate(&self) -> Result<(), IntegrateError> {
        let bad = |name, value, problem| {
            Err(IntegrateError::BadSetting {
                name,
                value,
                problem,
            })
        };
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return bad("rtol", self.rtol, "must be finite and > 0");
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return bad("atol", self.atol, "must be finite and > 0");
        }
        if !(self.h_init.is_finite() && self.h_init >= 0.0) {
            return bad("h_init", self.h_init, "must be finite and >= 0");
        }
        if self.h_max.is_nan() || self.h_max <= 0.0 {
            return bad("h_max", self.h_max, "must be > 0");
        }
        if !(self.h_min.is_finite() && self.h_min >= 0.0 && self.h_min <= self.h_max) {
            return bad("h_min", self.h_min, "must be finite, >= 0 and <= h_max");
        }
        if !(self.safety > 0.0 && self.safety < 1.0) {
            return bad("safety", self.safety, "must be in (0, 1)");
        }
        if !(self.beta >= 0.0 && self.beta <= 0.2) {
            return bad("beta", self.beta, "must be in [0, 0.2]");
        }
        if !(self.fac_min > 0.0 && self.fac_min < 1.0) {
            return bad("fac_min", self.fac_min, "must be in (0, 1)");
        }
        if !(self.fac_max > 1.0 && self.fac_max.is_finite()) {
            return bad("fac_max", self.fac_max, "must be finite and > 1");
        }
        Ok(())
    }

    /// Integrates from `(t0, y)` through every time of `t_out` (non-decreasing, >= `t0`), calling
    /// `callback(index, t, y)` at each; `y` holds the state at the last step on return (which is the
    /// last output time). Output times equal to `t0` report the initial state.
    pub fn integrate<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Dopri5Workspace,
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

    /// [`Self::integrate`] within `budget` as well as [`Dopri5::max_steps`]: stops with
    /// [`IntegrateError::TooManySteps`] before the step that would exceed the smaller step count,
    /// with [`IntegrateError::DeadlinePassed`] at the first step begun after the deadline.
    #[allow(clippy::too_many_arguments)] // `integrate`'s arguments plus the budget
    pub fn integrate_within<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Dopri5Workspace,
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
        self.validate()?;
        check_inputs(sys.dim(), y.len(), t0, t_out)?;
        let n = y.len();
        ws.resize(n);
        let mut stats = Stats::default();
        let mut t = t0;
        let mut out_idx = 0;
        while out_idx < t_out.len() && t_out[out_idx] <= t {
            callback(out_idx, t, y);
            out_idx += 1;
        }
        if out_idx == t_out.len() {
            return Ok(stats);
        }
        let t_end = t_out[t_out.len() - 1];

        sys.derivative(t, y, &mut ws.k[0]);
        stats.evaluations += 1;
        if let Some(e) = non_finite(t, y, &ws.k[0]) {
            return Err(e);
        }
        let mut h = if self.h_init > 0.0 {
            self.h_init
        } else {
            self.initial_step(sys, ws, t, y, &mut stats)
        }
        .min(self.h_max);

        let expo1 = 0.2 - 0.75 * self.beta;
        let mut fac_old: f64 = 1e-4;
        let mut last_rejected = false;

        while out_idx < t_out.len() {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t,
                    steps: stats.accepted + stats.rejected,
                });
            }
            budget.check(t, stats.accepted + stats.rejected)?;
            let target = match self.output {
                OutputMode::Land => t_out[out_idx],
                OutputMode::Dense => t_end,
            };
            // As in Hairer's code: stretch by up to 1 % to land rather than leave a sliver.
            let landing = t + 1.01 * h >= target;
            let h_step = if landing { target - t } else { h };
            let t_new = if landing { target } else { t + h_step };
            let floor = self.h_min.max(4.0 * f64::EPSILON * t.abs().max(1.0));
            if !landing && h_step < floor {
                return Err(IntegrateError::StepTooSmall { t, h: h_step });
            }

            self.stages(sys, ws, t, h_step, y);
            sys.derivative(t_new, &ws.y_new, &mut ws.k[6]);
            stats.evaluations += 6;

            // RMS error norm with mixed absolute/relative scale.
            let mut err_sq = 0.0;
            for i in 0..n {
                let k = &ws.k;
                let e = h_step
                    * (E1 * k[0][i]
                        + E3 * k[2][i]
                        + E4 * k[3][i]
                        + E5 * k[4][i]
                        + E6 * k[5][i]
                        + E7 * k[6][i]);
                let sk = self.atol + self.rtol * y[i].abs().max(ws.y_new[i].abs());
                err_sq += (e / sk) * (e / sk);
            }
            let err = (err_sq / n.max(1) as f64).sqrt();

            if !err.is_finite() {
                // A non-finite trial state: retreat as far as the controller allows.
                stats.rejected += 1;
                last_rejected = true;
                h = h_step * self.fac_min;
                continue;
            }

            let fac11 = err.powf(expo1);
            if err <= 1.0 {
                // PI controller (Gustafsson 1991, as in Hairer's dopri5).
                let fac = (fac11 / fac_old.powf(self.beta) / self.safety)
                    .clamp(1.0 / self.fac_max, 1.0 / self.fac_min);
                let mut h_new = (h_step / fac).min(self.h_max);
                if last_rejected {
                    h_new = h_new.min(h_step);
                }
                fac_old = err.max(1e-4);
                stats.accepted += 1;
                last_rejected = false;

                if self.output == OutputMode::Dense {
                    self.dense_coefficients(ws, h_step, y);
                }
                y.copy_from_slice(&ws.y_new);
                if sys.project(t_new, y) {
                    sys.derivative(t_new, y, &mut ws.k[0]);
                    stats.evaluations += 1;
                } else {
                    // First same as last: the 7th stage is the next step's 1st.
                    ws.k.swap(0, 6);
                }
                if let Some(e) = non_finite(t, y, &ws.k[0]) {
                    return Err(e);
                }
                while out_idx < t_out.len() && t_out[out_idx] <= t_new {
                    let t_o = t_out[out_idx];
                    if t_o == t_new {
                        callback(out_idx, t_new, y);
                    } else {
                        // Only in dense mode can an output fall strictly inside a step.
                        let theta = (t_o - t) / h_step;
                        let theta1 = 1.0 - theta;
                        let r = &ws.rcont;
                        for i in 0..n {
                            ws.y_out[i] = r[0][i]
                                + theta
                                    * (r[1][i]
                                        + theta1
                                            * (r[2][i] + theta * (r[3][i] + theta1 * r[4][i])));
                        }
                        sys.project(t_o, &mut ws.y_out);
                        callback(out_idx, t_o, &ws.y_out);
                    }
                    out_idx += 1;
                }
                t = t_new;
                h = h_new;
            } else {
                stats.rejected += 1;
                last_rejected = true;
                h = h_step / (1.0 / self.fac_min).min(fac11 / self.safety);
            }
        }
        Ok(stats)
    }

    /// Stages 2..6 and the 5th-order solution `ws.y_new` of one step of size `h` from `(t, y)`, with
    /// `ws.k[0] = f(t, y)` already set.
    fn stages<S: OdeSystem + ?Sized>(
        &self,
        sys: &mut S,
        ws: &mut Dopri5Workspace,
        t: f64,
        h: f64,
        y: &[f64],
    ) {
        let n = y.len();
        let [k1, k2, k3, k4, k5, k6, _] = &mut ws.k;
        let ys = &mut ws.y_stage;
        for i in 0..n {
            ys[i] = y[i] + h * A21 * k1[i];
        }
        sys.derivative(t + C2 * h, ys, k2);
        for i in 0..n {
            ys[i] = y[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.derivative(t + C3 * h, ys, k3);
        for i in 0..n {
            ys[i] = y[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.derivative(t + C4 * h, ys, k4);
        for i in 0..n {
            ys[i] = y[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.derivative(t + C5 * h, ys, k5);
        for i in 0..n {
            ys[i] =
                y[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        sys.derivative(t + h, ys, k6);
        for i in 0..n {
            ws.y_new[i] =
                y[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
    }

    /// Hairer's `rcont1..5` for the step `y -> ws.y_new` of size `h` (needs `ws.k[6]` at the end).
    fn dense_coefficients(&self, ws: &mut Dopri5Workspace, h: f64, y: &[f64]) {
        let k = &ws.k;
        let [r1, r2, r3, r4, r5] = &mut ws.rcont;
        for i in 0..y.len() {
            let y_diff = ws.y_new[i] - y[i];
            let b_spl = h * k[0][i] - y_diff;
            r1[i] = y[i];
            r2[i] = y_diff;
            r3[i] = b_spl;
            r4[i] = y_diff - h * k[6][i] - b_spl;
            r5[i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
    }

    /// Hairer's `hinit`: a first step from the size of `y`, `f` and an estimate of `f'`.
    fn initial_step<S: OdeSystem + ?Sized>(
        &self,
        sys: &mut S,
        ws: &mut Dopri5Workspace,
        t: f64,
        y: &[f64],
        stats: &mut Stats,
    ) -> f64 {
        let n = y.len();
        let mut dnf = 0.0;
        let mut dny = 0.0;
        for i in 0..n {
            let sk = self.atol + self.rtol * y[i].abs();
            dnf += (ws.k[0][i] / sk).powi(2);
            dny += (y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        h = h.min(self.h_max);
        for i in 0..n {
            ws.y_stage[i] = y[i] + h * ws.k[0][i];
        }
        let [k1, k2, ..] = &mut ws.k;
        sys.derivative(t + h, &ws.y_stage, k2);
        stats.evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..n {
            let sk = self.atol + self.rtol * y[i].abs();
            der2 += ((k2[i] - k1[i]) / sk).powi(2);
        }
        let der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 || !der12.is_finite() {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(self.h_max)
    }
}
