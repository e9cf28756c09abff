//! Integrators against analytic solutions: exponential decay and the harmonic oscillator, with
//! convergence-order checks (RK4 order 4; DOPRI5 global error proportional to the tolerance).

use multibody::integrator::{
    Dopri5, Dopri5Workspace, IntegrateError, OdeSystem, OutputMode, Rk4, Rk4Workspace,
};

/// `y' = -lambda y`, solution `y0 exp(-lambda t)`.
struct Decay {
    lambda: f64,
}

impl OdeSystem for Decay {
    fn dim(&self) -> usize {
        1
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -self.lambda * y[0];
    }
}

/// `x'' = -omega^2 x` as `(x, v)`, solution `x = cos(omega t)` from `(1, 0)`.
struct Oscillator {
    omega: f64,
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -self.omega * self.omega * y[0];
    }
}

/// Output grid `0, dt, 2 dt, ..., t_end`.
fn grid(t_end: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| t_end * i as f64 / n as f64).collect()
}

/// Largest error of the oscillator's position over the output grid.
fn oscillator_error_rk4(h: f64) -> f64 {
    let omega = 2.0;
    let mut sys = Oscillator { omega };
    let mut ws = Rk4Workspace::new(2);
    let mut y = [1.0, 0.0];
    let mut max_err: f64 = 0.0;
    Rk4 { h }
        .integrate(
            &mut sys,
            &mut ws,
            0.0,
            &mut y,
            &grid(10.0, 20),
            |_, t, y| {
                max_err = max_err.max((y[0] - (omega * t).cos()).abs());
            },
        )
        .unwrap();
    max_err
}

fn oscillator_error_dopri5(tol: f64, output: OutputMode) -> (f64, usize) {
    let omega = 2.0;
    let mut sys = Oscillator { omega };
    let mut ws = Dopri5Workspace::new(2);
    let mut y = [1.0, 0.0];
    let mut max_err: f64 = 0.0;
    let stats = Dopri5 {
        rtol: tol,
        atol: tol,
        output,
        ..Dopri5::default()
    }
    .integrate(
        &mut sys,
        &mut ws,
        0.0,
        &mut y,
        &grid(10.0, 50),
        |_, t, y| {
            let exact = [(omega * t).cos(), -omega * (omega * t).sin()];
            max_err = max_err
                .max((y[0] - exact[0]).abs())
                .max((y[1] - exact[1]).abs() / omega);
        },
    )
    .unwrap();
    (max_err, stats.accepted)
}

#[test]
fn rk4_has_order_four_on_the_oscillator() {
    // Halving h must divide the error by 2^4 = 16; the observed order is allowed 4 +/- 0.15 (the
    // asymptotic regime is reached at these steps: omega h <= 0.1).
    const ORDER_TOL: f64 = 0.15;
    let hs = [0.05, 0.025, 0.0125];
    let errs: Vec<f64> = hs.iter().map(|&h| oscillator_error_rk4(h)).collect();
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (order - 4.0).abs() < ORDER_TOL,
            "observed order {order}, errors {errs:?}"
        );
    }
}

#[test]
fn rk4_matches_exponential_decay() {
    // Global error of RK4 on y' = -y over 5 s at h = 0.01: C h^4 with C ~ t e^{-t}/120 < 1e-2.
    const TOL_DECAY: f64 = 1e-10;
    let mut sys = Decay { lambda: 1.0 };
    let mut ws = Rk4Workspace::new(1);
    let mut y = [1.0];
    Rk4 { h: 0.01 }
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &grid(5.0, 10), |_, t, y| {
            let err = (y[0] - (-t).exp()).abs();
            assert!(err < TOL_DECAY, "t = {t}: error {err}");
        })
        .unwrap();
}

#[test]
fn dopri5_error_is_proportional_to_tolerance() {
    // Tolerance proportionality (Hairer I, Sec. II.4): over four decades of tolerance the global error
    // must fall by at least three decades, and stay within a factor 50 of the tolerance.
    const ERR_PER_TOL: f64 = 50.0;
    let tols = [1e-6, 1e-8, 1e-10, 1e-12];
    let mut errs = Vec::new();
    for &tol in &tols {
        let (err, _) = oscillator_error_dopri5(tol, OutputMode::Land);
        assert!(err < ERR_PER_TOL * tol, "tol {tol}: error {err}");
        errs.push(err);
    }
    assert!(errs[0] / errs[2] > 1e3, "errors {errs:?}");
    // Step counts grow like tol^(-1/5): a 5th-order method.
    let (_, n6) = oscillator_error_dopri5(1e-6, OutputMode::Dense);
    let (_, n11) = oscillator_error_dopri5(1e-11, OutputMode::Dense);
    let ratio = n11 as f64 / n6 as f64;
    let expected = 10f64.powf(5.0 / 5.0);
    assert!(
        ratio > 0.6 * expected && ratio < 1.6 * expected,
        "step ratio {ratio} ({n6} -> {n11})"
    );
}

#[test]
fn dopri5_dense_output_is_as_accurate_as_landing() {
    // The continuous extension has order 4, one less than the step: at tolerance 1e-9 its error may
    // exceed the landing error, but by no more than a factor 20 of the tolerance.
    const DENSE_ERR_PER_TOL: f64 = 20.0;
    let tol = 1e-9;
    let (err_land, n_land) = oscillator_error_dopri5(tol, OutputMode::Land);
    let (err_dense, n_dense) = oscillator_error_dopri5(tol, OutputMode::Dense);
    assert!(
        err_dense < DENSE_ERR_PER_TOL * tol,
        "dense error {err_dense}"
    );
    assert!(
        err_land < DENSE_ERR_PER_TOL * tol,
        "landing error {err_land}"
    );
    assert!(
        n_dense < n_land,
        "dense mode should take fewer steps: {n_dense} vs {n_land}"
    );
}

#[test]
fn dopri5_matches_stiffish_decay() {
    // lambda = 50 over 1 s: the controller must find the stability-limited step by itself.
    const TOL_DECAY: f64 = 1e-8;
    let mut sys = Decay { lambda: 50.0 };
    let mut ws = Dopri5Workspace::new(1);
    let mut y = [1.0];
    let settings = Dopri5 {
        rtol: 1e-10,
        atol: 1e-12,
        ..Dopri5::default()
    };
    settings
        .integrate(
            &mut sys,
            &mut ws,
            0.0,
            &mut y,
            &grid(1.0, 100),
            |_, t, y| {
                let err = (y[0] - (-50.0 * t).exp()).abs();
                assert!(err < TOL_DECAY, "t = {t}: error {err}");
            },
        )
        .unwrap();
}

#[test]
fn bad_settings_and_outputs_are_errors() {
    let mut sys = Decay { lambda: 1.0 };
    let mut ws = Dopri5Workspace::new(1);
    let mut y = [1.0];
    let err = Dopri5 {
        rtol: -1.0,
        ..Dopri5::default()
    }
    .integrate(&mut sys, &mut ws, 0.0, &mut y, &[1.0], |_, _, _| {})
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "integrator setting `rtol` = -1: must be finite and > 0"
    );
    let err = Dopri5::default()
        .integrate(&mut sys, &mut ws, 0.0, &mut y, &[1.0, 0.5], |_, _, _| {})
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "output time t_out[1] = 0.5: must not precede t0 or the previous output time"
    );
    let mut y2 = [1.0, 2.0];
    let err = Dopri5::default()
        .integrate(&mut sys, &mut ws, 0.0, &mut y2, &[1.0], |_, _, _| {})
        .unwrap_err();
    assert_eq!(
        err,
        IntegrateError::DimensionMismatch {
            expected: 1,
            got: 2
        }
    );
    let mut rk_ws = Rk4Workspace::new(1);
    let err = Rk4 { h: 0.0 }
        .integrate(&mut sys, &mut rk_ws, 0.0, &mut y, &[1.0], |_, _, _| {})
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "integrator setting `h` = 0: must be finite and > 0"
    );
}

#[test]
fn blow_up_is_reported_with_its_time() {
    // y' = y^2 from y(0) = 1 blows up at t = 1.
    struct BlowUp;
    impl OdeSystem for BlowUp {
        fn dim(&self) -> usize {
            1
        }
        fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
            dydt[0] = y[0] * y[0];
        }
    }
    let mut ws = Dopri5Workspace::new(1);
    let mut y = [1.0];
    let err = Dopri5::default()
        .integrate(&mut BlowUp, &mut ws, 0.0, &mut y, &[2.0], |_, _, _| {})
        .unwrap_err();
    match err {
        IntegrateError::StepTooSmall { t, .. }
        | IntegrateError::NonFinite { t }
        | IntegrateError::NonFiniteComponent { t, .. } => {
            assert!((t - 1.0).abs() < 1e-3, "stopped at t = {t}");
        }
        other => panic!("unexpected error {other}"),
    }
}
