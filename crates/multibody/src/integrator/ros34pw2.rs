//! Adaptive linearly implicit Rosenbrock-W method ROS34PW2 (Rang & Angermann 2005, BIT Numer. Math.
//! 45, 761-787, Table 4.2): four stages, order 3 with an embedded order-2 solution for the step-size
//! control, both orders for *any* matrix `A` in the stage equations (a W-method), L-stable and
//! stiffly accurate when `A` is the exact Jacobian.
//!
//! In the stage variables `u_i = h sum_j Gamma_ij k_j` (Hairer & Wanner II, Sec. IV.7, eq. 7.5'),
//! which need no product with `A`, a step is
//!
//! ```text
//! (I - g h A) u_i = g h f(t + alpha_i h, y + sum_{j<i} a_ij u_j) + g sum_{j<i} c_ij u_j
//! y_new = y + sum_i m_i u_i,      error estimate  sum_i (m_i - mhat_i) u_i
//! ```
//!
//! with `a = alpha Gamma^-1`, `c = diag(1/g) - Gamma^-1`, `m = b Gamma^-1`, `mhat = bhat Gamma^-1`
//! computed once from the published `alpha`, `Gamma`, `b`, `bhat` ([`Tableau`]). Only the
//! factorisation of one `I - g h A` per step is needed ([`LinearlyImplicit::prepare`]), and four
//! solves with it. A non-autonomous `f` is treated with `A` extended by a zero time column, which a
//! W-method allows.
//!
//! The test `tests::orders` measures orders 3 and 2 on a nonlinear system with an `A` that is not
//! its Jacobian.

// Index loops mirror the stage formulas component by component.
#![allow(clippy::needless_range_loop)]

use super::{
    all_finite, check_inputs, non_finite, Budget, IntegrateError, LinearlyImplicit, Stats,
};

/// Coefficients of ROS34PW2 as published (Rang & Angermann 2005): `gamma`, `alpha_ij`,
/// `gamma_ij` (the off-diagonal `Gamma`), `b`, `bhat`. They are written with the digits the paper
/// prints, more than an f64 holds (the compiler rounds them correctly).
#[allow(clippy::excessive_precision)]
const GAMMA: f64 = 0.435_866_521_508_459_00;
#[allow(clippy::excessive_precision)]
const ALPHA: [[f64; 4]; 4] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        0.844_570_600_153_694_23,
        -0.112_990_642_364_841_85,
        0.0,
        0.0,
    ],
    [0.0, 0.0, 1.0, 0.0],
];
#[allow(clippy::excessive_precision)]
const GAMMA_IJ: [[f64; 4]; 4] = [
    [0.0, 0.0, 0.0, 0.0],
    [-0.871_733_043_016_918_01, 0.0, 0.0, 0.0],
    [
        -0.903_380_570_130_440_82,
        0.054_180_672_388_095_326,
        0.0,
        0.0,
    ],
    [
        0.242_123_807_060_953_46,
        -1.223_250_583_904_514_7,
        0.545_260_255_335_102_14,
        0.0,
    ],
];
#[allow(clippy::excessive_precision)]
const B: [f64; 4] = [
    0.242_123_807_060_953_46,
    -1.223_250_583_904_514_7,
    1.545_260_255_335_102_14,
    0.435_866_521_508_459_00,
];
#[allow(clippy::excessive_precision)]
const BHAT: [f64; 4] = [
    0.378_109_031_458_193_69,
    -0.096_042_292_212_423_178,
    0.5,
    0.217_933_260_754_229_50,
];

/// The method in stage variables `u` (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tableau {
    /// `a = alpha Gamma^-1` (strictly lower).
    pub a: [[f64; 4]; 4],
    /// `c = diag(1/gamma) - Gamma^-1` (strictly lower).
    pub c: [[f64; 4]; 4],
    /// `m = b Gamma^-1`.
    pub m: [f64; 4],
    /// `m - mhat`, `mhat = bhat Gamma^-1`.
    pub e: [f64; 4],
    /// Stage times `alpha_i = sum_j alpha_ij`.
    pub alpha: [f64; 4],
    /// The diagonal `gamma`.
    pub gamma: f64,
}

impl Tableau {
    /// The ROS34PW2 coefficients in stage variables.
    pub fn ros34pw2() -> Self {
        // Gamma (lower triangular, diagonal gamma) and its inverse by forward substitution.
        let mut g = GAMMA_IJ;
        for (i, row) in g.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        let mut gi = [[0.0; 4]; 4];
        for i in 0..4 {
            gi[i][i] = 1.0 / g[i][i];
            for j in 0..i {
                let mut s = 0.0;
                for k in j..i {
                    s += g[i][k] * gi[k][j];
                }
                gi[i][j] = -s / g[i][i];
            }
        }
        let mut a = [[0.0; 4]; 4];
        let mut c = [[0.0; 4]; 4];
        let (mut m, mut e, mut alpha) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        for i in 0..4 {
            for j in 0..i {
                let mut s = 0.0;
                for k in 0..4 {
                    s += ALPHA[i][k] * gi[k][j];
                }
                a[i][j] = s;
                c[i][j] = -gi[i][j];
            }
            alpha[i] = ALPHA[i].iter().sum();
        }
        for j in 0..4 {
            let (mut s, mut sh) = (0.0, 0.0);
            for k in 0..4 {
                s += B[k] * gi[k][j];
                sh += BHAT[k] * gi[k][j];
            }
            m[j] = s;
            e[j] = s - sh;
        }
        Self {
            a,
            c,
            m,
            e,
            alpha,
            gamma: GAMMA,
        }
    }
}

/// Adaptive ROS34PW2; lands exactly on every output time (the step is shortened to end there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ros34Pw2 {
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance (state units), > 0.
    pub atol: f64,
    /// First step (s); 0 = `min(h_max, 1e-3 * span of the output times)`.
    pub h_init: f64,
    /// Largest step (s), > 0.
    pub h_max: f64,
    /// Smallest step (s) before [`IntegrateError::StepTooSmall`], >= 0.
    pub h_min: f64,
    /// Step budget (accepted + rejected).
    pub max_steps: usize,
    /// Safety factor of the step-size controller, in (0, 1).
    pub safety: f64,
    /// Smallest step ratio, in (0, 1).
    pub fac_min: f64,
    /// Largest step ratio, > 1.
    pub fac_max: f64,
}

impl Default for Ros34Pw2 {
    /// `rtol = atol = 1e-6`, no step bounds, safety 0.9, ratios 0.2-6.
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-6,
            h_init: 0.0,
            h_max: f64::INFINITY,
            h_min: 0.0,
            max_steps: 10_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 6.0,
        }
    }
}

/// Scratch vectors for [`Ros34Pw2`], allocated once per system size.
#[derive(Clone, Debug)]
pub struct Ros34Pw2Workspace {
    u: [Vec<f64>; 4],
    f: Vec<f64>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    tableau: Tableau,
    h_next: f64,
}

impl Ros34Pw2Workspace {
    /// Workspace for states of length `dim`.
    pub fn new(dim: usize) -> Self {
        let v = || vec![0.0; dim];
        Self {
            u: [v(), v(), v(), v()],
            f: v(),
            y_stage: v(),
            y_new: v(),
            tableau: Tableau::ros34pw2(),
            h_next: 0.0,
        }
    }

    /// The step the controller proposed when the last [`Ros34Pw2::integrate`] returned (0 before
    /// any): pass it as `h_init` to continue an integration without restarting the controller.
    pub fn next_step(&self) -> f64 {
        self.h_next
    }

    fn resize(&mut self, dim: usize) {
        for v in self.u.iter_mut() {
            v.resize(dim, 0.0);
        }
        self.f.resize(dim, 0.0);
        self.y_stage.resize(dim, 0.0);
        self.y_new.resize(dim, 0.0);
    }
}

impl Ros34Pw2 {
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
        if !(self.fac_min > 0.0 && self.fac_min < 1.0) {
            return bad("fac_min", self.fac_min, "must be in (0, 1)");
        }
        if !(self.fac_max > 1.0 && self.fac_max.is_finite()) {
            return bad("fac_max", self.fac_max, "must be finite and > 1");
        }
        Ok(())
    }

    /// One step of size `h` from `(t, y)` into `ws.y_new` (not projected); `ws.f` must hold
    /// `f(t, y)`. Returns the error estimate `sum_i (m_i - mhat_i) u_i` scaled by
    /// `atol + rtol max(|y|, |y_new|)` (root mean square); with `rtol = atol = 1` it is unscaled.
    fn attempt<S: LinearlyImplicit + ?Sized>(
        &self,
        sys: &mut S,
        ws: &mut Ros34Pw2Workspace,
        t: f64,
        h: f64,
        y: &[f64],
    ) -> f64 {
        let n = y.len();
        let tb = ws.tableau;
        let g = tb.gamma;
        sys.prepare(t, y, g * h);
        for s in 0..4 {
            if s > 0 {
                for i in 0..n {
                    let mut acc = y[i];
                    for j in 0..s {
                        acc += tb.a[s][j] * ws.u[j][i];
                    }
                    ws.y_stage[i] = acc;
                }
                sys.derivative(t + tb.alpha[s] * h, &ws.y_stage, &mut ws.f);
            }
            let (done, rest) = ws.u.split_at_mut(s);
            let us = &mut rest[0];
            for i in 0..n {
                let mut acc = g * h * ws.f[i];
                for j in 0..s {
                    acc += g * tb.c[s][j] * done[j][i];
                }
                us[i] = acc;
            }
            sys.solve(us);
        }
        let mut err_sq = 0.0;
        for i in 0..n {
            let mut y_new = y[i];
            let mut e = 0.0;
            for j in 0..4 {
                y_new += tb.m[j] * ws.u[j][i];
                e += tb.e[j] * ws.u[j][i];
            }
            ws.y_new[i] = y_new;
            let sk = self.atol + self.rtol * y[i].abs().max(y_new.abs());
            err_sq += (e / sk) * (e / sk);
        }
        (err_sq / n.max(1) as f64).sqrt()
    }

    /// Integrates from `(t0, y)` through every time of `t_out`, calling `callback(index, t, y)` at
    /// each (the projected state); `y` holds the state at the last output time on return. The
    /// error is estimated before [`crate::integrator::OdeSystem::project`] is applied to an
    /// accepted step.
    pub fn integrate<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Ros34Pw2Workspace,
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

    /// [`Self::integrate`] within `budget` as well as [`Ros34Pw2::max_steps`] (see
    /// [`Budget`]); a non-finite state or derivative is reported by its component.
    #[allow(clippy::too_many_arguments)] // `integrate`'s arguments plus the budget
    pub fn integrate_within<S, F>(
        &self,
        sys: &mut S,
        ws: &mut Ros34Pw2Workspace,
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
        let span = t_out[t_out.len() - 1] - t0;
        let mut h = if self.h_init > 0.0 {
            self.h_init
        } else {
            1e-3 * span
        }
        .min(self.h_max);
        let mut last_rejected = false;
        while out_idx < t_out.len() {
            if stats.accepted + stats.rejected >= self.max_steps {
                return Err(IntegrateError::TooManySteps {
                    t,
                    steps: stats.accepted + stats.rejected,
                });
            }
            budget.check(t, stats.accepted + stats.rejected)?;
            // f(t, y) at every attempt: after a projection or a rejection the stages have moved on
            // (a system that caches its last evaluation makes the repeat after a recorded output
            // free).
            sys.derivative(t, y, &mut ws.f);
            stats.evaluations += 1;
            if let Some(e) = non_finite(t, y, &ws.f) {
                return Err(e);
            }
            let target = t_out[out_idx];
            let landing = t + 1.01 * h >= target;
            let h_step = if landing { target - t } else { h };
            let t_new = if landing { target } else { t + h_step };
            let floor = self.h_min.max(4.0 * f64::EPSILON * t.abs().max(1.0));
            if !landing && h_step < floor {
                return Err(IntegrateError::StepTooSmall { t, h: h_step });
            }
            let err = self.attempt(sys, ws, t, h_step, y);
            stats.evaluations += 3;
            if !err.is_finite() {
                // Retry from (t, y) with a smaller step; the stages overwrote f(t, y).
                stats.rejected += 1;
                last_rejected = true;
                h = h_step * self.fac_min;
                continue;
            }
            // Order of the embedded solution + 1 = 3.
            let fac =
                (self.safety * err.max(1e-10).powf(-1.0 / 3.0)).clamp(self.fac_min, self.fac_max);
            if err <= 1.0 {
                stats.accepted += 1;
                let mut h_new = (h_step * fac).min(self.h_max);
                if last_rejected {
                    h_new = h_new.min(h_step);
                }
                last_rejected = false;
                y.copy_from_slice(&ws.y_new);
                sys.project(t_new, y);
                if let Some(e) = non_finite(t, y, &[]) {
                    return Err(e);
                }
                while out_idx < t_out.len() && t_out[out_idx] <= t_new {
                    callback(out_idx, t_new, y);
                    out_idx += 1;
                }
                t = t_new;
                // A landing step shortened below the controller's step says nothing against
                // that step unless its own error asks for less.
                h = if landing && h_step < h && fac >= 1.0 {
                    h.max(h_new).min(self.h_max)
                } else {
                    h_new
                };
            } else {
                stats.rejected += 1;
                last_rejected = true;
                h = h_step * fac;
            }
        }
        ws.h_next = h;
        Ok(stats)
    }

    /// Integrates at the fixed step `h` (each output interval split into the fewest equal steps
    /// no longer than `h`), with no error control, calling `callback(index, t, y)` at each output
    /// time.
    pub fn integrate_fixed<S, F>(
        h: f64,
        sys: &mut S,
        ws: &mut Ros34Pw2Workspace,
        t0: f64,
        y: &mut [f64],
        t_out: &[f64],
        mut callback: F,
    ) -> Result<Stats, IntegrateError>
    where
        S: LinearlyImplicit + ?Sized,
        F: FnMut(usize, f64, &[f64]),
    {
        if !(h.is_finite() && h > 0.0) {
            return Err(IntegrateError::BadSetting {
                name: "h",
                value: h,
                problem: "must be finite and > 0",
            });
        }
        check_inputs(sys.dim(), y.len(), t0, t_out)?;
        ws.resize(y.len());
        let unscaled = Ros34Pw2 {
            rtol: 1.0,
            atol: 1.0,
            ..Ros34Pw2::default()
        };
        let mut stats = Stats::default();
        let mut t = t0;
        for (index, &t_next) in t_out.iter().enumerate() {
            let span = t_next - t;
            if span > 0.0 {
                let n_steps = (span / h * (1.0 - 1e-12)).ceil().max(1.0) as usize;
                let h_k = span / n_steps as f64;
                for k in 0..n_steps {
                    let t_k = t + k as f64 * h_k;
                    sys.derivative(t_k, y, &mut ws.f);
                    unscaled.attempt(sys, ws, t_k, h_k, y);
                    y.copy_from_slice(&ws.y_new);
                    sys.project(t_k + h_k, y);
                    stats.accepted += 1;
                    stats.evaluations += 4;
                    if !all_finite(y) {
                        return Err(IntegrateError::NonFinite { t: t_k });
                    }
                }
                t = t_next;
            }
            callback(index, t, y);
        }
        Ok(stats)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::OdeSystem;

    /// `y' = (-50 y0 + y1^2, sin y0 - y1)` with a fixed `A` that is not its Jacobian.
    struct Test {
        a: [[f64; 2]; 2],
        m: [[f64; 2]; 2],
    }
    impl OdeSystem for Test {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = -50.0 * y[0] + y[1] * y[1];
            d[1] = y[0].sin() - y[1];
        }
    }
    impl LinearlyImplicit for Test {
        fn prepare(&mut self, _t: f64, _y: &[f64], gh: f64) {
            for r in 0..2 {
                for c in 0..2 {
                    self.m[r][c] = f64::from(u8::from(r == c)) - gh * self.a[r][c];
                }
            }
        }
        fn solve(&mut self, r: &mut [f64]) {
            let m = self.m;
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let (a, b) = (r[0], r[1]);
            r[0] = (m[1][1] * a - m[0][1] * b) / det;
            r[1] = (-m[1][0] * a + m[0][0] * b) / det;
        }
    }

    fn run(n: usize) -> [f64; 2] {
        let mut sys = Test {
            a: [[-40.0, 3.0], [0.5, -2.0]],
            m: [[0.0; 2]; 2],
        };
        let mut ws = Ros34Pw2Workspace::new(2);
        let mut y = [1.0, 0.5];
        Ros34Pw2::integrate_fixed(
            1.0 / n as f64,
            &mut sys,
            &mut ws,
            0.0,
            &mut y,
            &[1.0],
            |_, _, _| {},
        )
        .expect("runs");
        y
    }

    #[test]
    fn orders() {
        // Order 3 of the solution with an inexact A: halving the step divides the error by ~8.
        let reference = run(20_000);
        let err = |n| {
            let y = run(n);
            (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs())
        };
        let (e1, e2) = (err(200), err(400));
        let order = (e1 / e2).log2();
        assert!((2.8..3.2).contains(&order), "observed order {order}");
    }

    #[test]
    fn tableau_identities() {
        // Stiffly accurate: the last stage's argument plus u_4 is the solution (m = a_4. and m_4 = 1).
        let tb = Tableau::ros34pw2();
        for j in 0..3 {
            assert!((tb.m[j] - tb.a[3][j]).abs() < 1e-13, "m[{j}]");
        }
        assert!((tb.m[3] - 1.0).abs() < 1e-13);
        // Consistency: sum b = sum bhat = 1.
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((BHAT.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn adaptive_meets_its_tolerance() {
        let reference = run(20_000);
        let mut sys = Test {
            a: [[-40.0, 3.0], [0.5, -2.0]],
            m: [[0.0; 2]; 2],
        };
        let mut ws = Ros34Pw2Workspace::new(2);
        for tol in [1e-5, 1e-8] {
            let mut y = [1.0, 0.5];
            let s = Ros34Pw2 {
                rtol: tol,
                atol: tol,
                ..Ros34Pw2::default()
            }
            .integrate(&mut sys, &mut ws, 0.0, &mut y, &[1.0], |_, _, _| {})
            .expect("runs");
            let e = (y[0] - reference[0]).abs().max((y[1] - reference[1]).abs());
            assert!(e < 100.0 * tol, "tol {tol}: error {e}, {s:?}");
            assert!(s.accepted > 3);
        }
    }
}
