//! Step budgets, wall-clock deadlines and non-finite detection of the integrators: a run inside its
//! budget gives the same bits as an unlimited one, a run past it stops with the time reached, and a
//! state that goes NaN or infinite is reported with its time and component.

use std::time::{Duration, Instant};

use multibody::integrator::{
    Budget, Dopri5, Dopri5Workspace, IntegrateError, LinearlyImplicit, OdeSystem, Rk4,
    Rk4Workspace, Ros2, Ros2Workspace,
};

/// `x'' = -x` as `(x, v)`.
struct Oscillator;

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn derivative(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -y[0];
    }
}

impl LinearlyImplicit for Oscillator {
    // W-method with A = 0: the stage solve is the identity.
    fn prepare(&mut self, _t: f64, _y: &[f64], _gamma_h: f64) {}
    fn solve(&mut self, _r: &mut [f64]) {}
}

/// `(a, b)` with `a' = 1` and `b' = 1 / (1 - t)`: `b` reaches an infinity at `t = 1`.
struct Pole;

impl OdeSystem for Pole {
    fn dim(&self) -> usize {
        2
    }
    fn derivative(&mut self, t: f64, _y: &[f64], dydt: &mut [f64]) {
        dydt[0] = 1.0;
        dydt[1] = if t >= 1.0 {
            f64::INFINITY
        } else {
            1.0 / (1.0 - t)
        };
    }
}

const T_OUT: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

#[test]
fn a_run_inside_its_budget_gives_the_same_bits_as_an_unlimited_one() {
    let generous = Budget {
        max_steps: Some(1_000_000),
        deadline: Some(Instant::now() + Duration::from_secs(3600)),
    };
    let rk4 = Rk4 { h: 0.01 };
    let (mut a, mut b) = ([1.0, 0.0], [1.0, 0.0]);
    let mut ws = Rk4Workspace::new(2);
    let sa = rk4
        .integrate(&mut Oscillator, &mut ws, 0.0, &mut a, &T_OUT, |_, _, _| {})
        .unwrap();
    let sb = rk4
        .integrate_within(
            &mut Oscillator,
            &mut ws,
            0.0,
            &mut b,
            &T_OUT,
            generous,
            |_, _, _| {},
        )
        .unwrap();
    assert_eq!((a, sa), (b, sb));
    let d = Dopri5::default();
    let (mut a, mut b) = ([1.0, 0.0], [1.0, 0.0]);
    let mut ws = Dopri5Workspace::new(2);
    let sa = d
        .integrate(&mut Oscillator, &mut ws, 0.0, &mut a, &T_OUT, |_, _, _| {})
        .unwrap();
    let sb = d
        .integrate_within(
            &mut Oscillator,
            &mut ws,
            0.0,
            &mut b,
            &T_OUT,
            generous,
            |_, _, _| {},
        )
        .unwrap();
    assert_eq!((a, sa), (b, sb));
}

#[test]
fn the_step_budget_stops_every_integrator_at_the_time_reached() {
    let budget = Budget {
        max_steps: Some(10),
        deadline: None,
    };
    // RK4 at h = 0.01 needs 200 steps to t = 2: it stops before the 11th, at t = 0.1.
    let mut y = [1.0, 0.0];
    let err = Rk4 { h: 0.01 }
        .integrate_within(
            &mut Oscillator,
            &mut Rk4Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            budget,
            |_, _, _| {},
        )
        .unwrap_err();
    match err {
        IntegrateError::TooManySteps { t, steps } => {
            assert_eq!(steps, 10);
            assert!((t - 0.1).abs() < 1e-12, "t = {t}");
        }
        other => panic!("unexpected {other}"),
    }
    let mut y = [1.0, 0.0];
    let err = Ros2 { h: 0.01 }
        .integrate_within(
            &mut Oscillator,
            &mut Ros2Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            budget,
            |_, _, _| {},
        )
        .unwrap_err();
    assert!(
        matches!(err, IntegrateError::TooManySteps { steps: 10, .. }),
        "{err}"
    );
    // DOPRI5 with a tight tolerance needs far more than 10 steps.
    let tight = Dopri5 {
        rtol: 1e-12,
        atol: 1e-12,
        ..Dopri5::default()
    };
    let mut y = [1.0, 0.0];
    let err = tight
        .integrate_within(
            &mut Oscillator,
            &mut Dopri5Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            budget,
            |_, _, _| {},
        )
        .unwrap_err();
    match err {
        IntegrateError::TooManySteps { t, steps } => {
            assert_eq!(steps, 10);
            assert!(t > 0.0 && t < 2.0, "t = {t}");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(err.to_string().contains("gave up after 10 steps"), "{err}");
}

#[test]
fn a_passed_deadline_stops_before_the_first_step() {
    let past = Budget {
        max_steps: None,
        deadline: Some(Instant::now()),
    };
    let mut y = [1.0, 0.0];
    let err = Dopri5::default()
        .integrate_within(
            &mut Oscillator,
            &mut Dopri5Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            past,
            |_, _, _| {},
        )
        .unwrap_err();
    assert_eq!(err, IntegrateError::DeadlinePassed { t: 0.0, steps: 0 });
    assert_eq!(y, [1.0, 0.0]);
    assert!(err.to_string().contains("wall-clock budget"), "{err}");
    let err = Rk4 { h: 0.01 }
        .integrate_within(
            &mut Oscillator,
            &mut Rk4Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            past,
            |_, _, _| {},
        )
        .unwrap_err();
    assert_eq!(err, IntegrateError::DeadlinePassed { t: 0.0, steps: 0 });
}

#[test]
fn a_non_finite_state_names_its_time_and_component() {
    // RK4 at h = 0.25 evaluates 1 / (1 - t) at t = 1 in the step from 0.75: component 1 of the
    // state becomes infinite, and the error gives the step's start.
    let mut y = [0.0, 0.0];
    let err = Rk4 { h: 0.25 }
        .integrate(
            &mut Pole,
            &mut Rk4Workspace::new(2),
            0.0,
            &mut y,
            &T_OUT,
            |_, _, _| {},
        )
        .unwrap_err();
    match err {
        IntegrateError::NonFiniteComponent {
            t,
            index,
            value,
            derivative,
        } => {
            assert_eq!((t, index, derivative), (0.75, 1, false));
            assert!(value.is_infinite());
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        err.to_string()
            .starts_with("the state's component 1 became inf at t = 0.75 s"),
        "{err}"
    );
    // DOPRI5 started on the pole: the derivative is infinite at the initial state.
    let mut y = [0.0, 0.0];
    let err = Dopri5::default()
        .integrate(
            &mut Pole,
            &mut Dopri5Workspace::new(2),
            1.0,
            &mut y,
            &[2.0],
            |_, _, _| {},
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            IntegrateError::NonFiniteComponent {
                index: 1,
                derivative: true,
                ..
            }
        ),
        "{err}"
    );
}
