//! Time integrators for ODEs `y' = f(t, y)` on flat `f64` state vectors: fixed-step RK4, adaptive
//! Dormand-Prince 5(4), and the linearly implicit Rosenbrock-W methods ROS2 (fixed step, order 2)
//! and ROS34PW2 (adaptive, order 3(2)) for systems whose stiffness (joint damping) they can
//! linearise themselves.
//!
//! The integrators are generic over the state: a system implements [`OdeSystem`] (dimension,
//! derivative and an optional projection hook) and lays its state out in one `&[f64]`. Nothing is
//! allocated per step: the scratch vectors live in [`Rk4Workspace`] / [`Dopri5Workspace`], made once.
//!
//! # Output times
//! Both integrators report the state at a caller-given, non-decreasing list of output times `t_out`.
//! [`Rk4`] lands exactly on every output time (it divides each interval into equal steps no longer
//! than `h`). [`Dopri5`] either lands exactly on them ([`OutputMode::Land`]: the step is shortened to
//! end on the next output time) or steps freely and evaluates Hairer's 4th-order continuous extension
//! ([`OutputMode::Dense`]).
//!
//! # Manifold projection (quaternions)
//! [`OdeSystem::project`] is called after every accepted step (and on every dense-output copy). A
//! state containing unit quaternions renormalises them there. This is consistent because
//! 1. the exact flow of `q' = q (x) (0, omega) / 2` keeps `|q|` constant (the right-hand side is
//!    orthogonal to `q`), so the unit sphere is an invariant manifold of the exact solution and the
//!    exact solution through a projected point is the same physical motion;
//! 2. the numerical solution leaves the manifold only by the local error `O(h^{p+1})`, and the
//!    nearest point of the sphere (normalisation is the Euclidean projection) is within that same
//!    distance, so the projected method keeps the order `p` of the underlying method (Hairer, Lubich &
//!    Wanner, *Geometric Numerical Integration*, 2nd ed., Sec. IV.4, Theorem 4.2);
//! 3. the error estimate is taken before the projection, as that theorem assumes, and when the
//!    projection moved the state the first stage of the next step is re-evaluated at the projected
//!    state, so the FSAL stage never refers to a state the integrator no longer holds.
//!
//! The same hook does the Gauss-Newton projection of `(q, v)` onto a loop-closure manifold
//! (see the `constraint` module).

mod dopri5;
mod rk4;
mod ros2;
mod ros34pw2;

pub use dopri5::{Dopri5, Dopri5Workspace, OutputMode};
pub use rk4::{Rk4, Rk4Workspace};
pub use ros2::{LinearlyImplicit, Ros2, Ros2Workspace};
pub use ros34pw2::{Ros34Pw2, Ros34Pw2Workspace, Tableau};

/// Limits on the work of one integration, on top of an integrator's own settings: a step budget
/// and a cooperative wall-clock deadline. Both are checked before every step (accepted or
/// rejected), so a run stops within one step of either; a run that stays inside them gives the
/// same bits as without them. The `*_within` methods ([`Rk4::integrate_within`],
/// [`Dopri5::integrate_within`], [`Ros2::integrate_within`]) take one; `integrate` is
/// `integrate_within` with [`Budget::UNLIMITED`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Budget {
    /// Largest number of steps (accepted plus rejected) this call may take.
    pub max_steps: Option<usize>,
    /// Wall-clock instant after which the call stops with [`IntegrateError::DeadlinePassed`].
    pub deadline: Option<std::time::Instant>,
}

impl Budget {
    /// No limit beyond the integrator's own settings.
    pub const UNLIMITED: Budget = Budget {
        max_steps: None,
        deadline: None,
    };

    /// Errors when `steps` steps are already spent or the deadline has passed (at time `t`).
    pub fn check(&self, t: f64, steps: usize) -> Result<(), IntegrateError> {
        if let Some(max) = self.max_steps {
            if steps >= max {
                return Err(IntegrateError::TooManySteps { t, steps });
            }
        }
        if let Some(deadline) = self.deadline {
            if std::time::Instant::now() >= deadline {
                return Err(IntegrateError::DeadlinePassed { t, steps });
            }
        }
        Ok(())
    }

    /// The budget left after `steps` steps were spent (the deadline is unchanged).
    pub fn after(&self, steps: usize) -> Budget {
        Budget {
            max_steps: self.max_steps.map(|m| m.saturating_sub(steps)),
            deadline: self.deadline,
        }
    }
}

/// An ODE `y' = f(t, y)` on a flat state vector, optionally constrained to a manifold.
pub trait OdeSystem {
    /// Length of the state vector.
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dydt` (same length as `y`).
    fn derivative(&mut self, t: f64, y: &[f64], dydt: &mut [f64]);

    /// Projects `y` back onto the system's invariant manifold after an accepted step at time `t`
    /// (for instance renormalising quaternions). Returns `true` when `y` was changed, so that the
    /// integrator re-evaluates the derivative there. The default does nothing.
    fn project(&mut self, _t: f64, _y: &mut [f64]) -> bool {
        false
    }
}

/// Counters of one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps (adaptive integrator only).
    pub rejected: usize,
    /// Calls of [`OdeSystem::derivative`].
    pub evaluations: usize,
}

/// Why an integration stopped early or could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// A setting is out of range.
    #[error("integrator setting `{name}` = {value}: {problem}")]
    BadSetting {
        /// Setting name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The state length does not match [`OdeSystem::dim`].
    #[error("state has length {got}, the system expects {expected}")]
    DimensionMismatch {
        /// `OdeSystem::dim()`.
        expected: usize,
        /// Length of the given state.
        got: usize,
    },
    /// Output times must be finite, not before `t0` and non-decreasing.
    #[error("output time t_out[{index}] = {value}: {problem}")]
    BadOutputTime {
        /// Index in `t_out`.
        index: usize,
        /// Offending time (s).
        value: f64,
        /// What is wrong with it.
        problem: &'static str,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("state became non-finite at t = {t} s")]
    NonFinite {
        /// Time (s) of the last good state.
        t: f64,
    },
    /// One component of the state (`derivative` false) or of its derivative (`derivative` true)
    /// became NaN or infinite; `t` is the time of the last good state. The system names the
    /// component (see `index`).
    #[error("{} component {index} became {value} at t = {t} s", if *derivative { "the derivative's" } else { "the state's" })]
    NonFiniteComponent {
        /// Time (s) of the last good state.
        t: f64,
        /// Index of the first non-finite component in the state vector.
        index: usize,
        /// Its value (NaN or an infinity).
        value: f64,
        /// `true` when it is the derivative's component, `false` the state's.
        derivative: bool,
    },
    /// The wall-clock deadline of the [`Budget`] passed.
    #[error("stopped at t = {t} s after {steps} steps: the wall-clock budget is spent")]
    DeadlinePassed {
        /// Time (s) reached.
        t: f64,
        /// Steps taken.
        steps: usize,
    },
    /// The adaptive step fell below the minimum step.
    #[error("step size {h} s fell below the minimum at t = {t} s (stiff or singular system)")]
    StepTooSmall {
        /// Time (s).
        t: f64,
        /// Step (s).
        h: f64,
    },
    /// The step budget was spent.
    #[error("gave up after {steps} steps at t = {t} s")]
    TooManySteps {
        /// Time (s).
        t: f64,
        /// Steps taken.
        steps: usize,
    },
}

/// Checks the state length and the output-time list shared by both integrators.
fn check_inputs(dim: usize, y_len: usize, t0: f64, t_out: &[f64]) -> Result<(), IntegrateError> {
    if y_len != dim {
        return Err(IntegrateError::DimensionMismatch {
            expected: dim,
            got: y_len,
        });
    }
    if !t0.is_finite() {
        return Err(IntegrateError::BadSetting {
            name: "t0",
            value: t0,
            problem: "must be finite",
        });
    }
    let mut prev = t0;
    for (index, &value) in t_out.iter().enumerate() {
        if !value.is_finite() {
            return Err(IntegrateError::BadOutputTime {
                index,
                value,
                problem: "must be finite",
            });
        }
        if value < prev {
            return Err(IntegrateError::BadOutputTime {
                index,
                value,
                problem: "must not precede t0 or the previous output time",
            });
        }
        prev = value;
    }
    Ok(())
}

/// `true` when every entry is finite.
fn all_finite(y: &[f64]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// [`IntegrateError::NonFiniteComponent`] for the first non-finite entry of `y` (the state) or,
/// when `y` is finite, of `dydt` (its derivative); `None` when both are finite.
fn non_finite(t: f64, y: &[f64], dydt: &[f64]) -> Option<IntegrateError> {
    if all_finite(y) && all_finite(dydt) {
        return None;
    }
    let find = |v: &[f64], derivative: bool| {
        v.iter()
            .position(|x| !x.is_finite())
            .map(|index| IntegrateError::NonFiniteComponent {
                t,
                index,
                value: v[index],
                derivative,
            })
    };
    find(y, false).or_else(|| find(dydt, true))
}
