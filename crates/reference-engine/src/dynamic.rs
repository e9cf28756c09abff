//! The dynamic (two-way) coupling of STS-49 (docs/model.md, "Two couplings", item 2): the full
//! 43-dof
//! system (31-dof astronaut rooted at the left ankle, free bar, free satellite) closed by three welds,
//! under the passive joint torques (eqs. 6-7), the v-guide/ring contact (eqs. 1-3) and the push
//! realised as joint torques `tau_H = sum over hands J_palm^T F_H` (eqs. 4-5).
//!
//! # Model
//! - Tree: [`::astronaut::Astronaut`] with quaternion ball joints (no singularity), plus the
//!   satellite and the bar as free bodies. Coordinates in the model's order; the trajectory reports
//!   the 31 anatomical angles (roll, yaw, pitch / hinge angle) in the scenario's order.
//! - Welds: `right_boot` to the ground at its initial pose; `left_palm` / `right_palm` to the bar at
//!   the wheel-rim points `wheel centre -/+ r_w` along bar z, orientation = the palm's initial
//!   orientation relative to the bar. The astronaut is assembled onto the rim before t = 0 by
//!   Gauss-Newton projection of the Table 1 posture with the bar held (minimum-norm joint change),
//!   and the assembled angles are reported ([`DynamicRun::assembly_change`]).
//! - Initial bar: axes parallel to the world, wheel centre at the midpoint of the palms. Initial
//!   satellite: axes parallel to the world, spin axis through the wheel centre, ring plane `gap` in
//!   front of the v-guide apexes, spinning at `spin_rate` about +x.
//!
//! # Forces
//! - Passive torques from [`task_physics::passive_torques`] on the anatomical angles and rates; a
//!   ball's angle torques map to the generalised forces of its angular velocity by `E^-T` (virtual
//!   power: `tau_angles . angle_rates = tau_v . omega` with `omega = E angle_rates`).
//! - Contact from [`task_physics::contact_force`] per v-guide: the force on the bar at the apex and
//!   its opposite on the satellite at the same world point.
//! - Hands from [`task_physics::hand_forces`]: `e` is the distance from the astronaut's shoulder
//!   midpoint to the bar's wheel centre; each palm's commanded force `F_H` (half the push plus its
//!   eq. 5 tangential force) becomes the joint torques `J_palm^T F_H`. They are formed exactly, as
//!   the generalised force of `F_H` applied to the hand body at the palm point (the backward pass of
//!   RNEA), which is `J_palm^T F_H` without building the Jacobians. The bar gets no external hand
//!   force: what it receives is the palm welds' constraint force, reported as `hand.received`
//!   beside the commanded forces (and per palm in [`DynamicRun::palm_force_on_bar`]).
//!
//! # Integration
//! `y = [q; v]` of the 43-dof system with KKT forward dynamics and projection onto the weld
//! manifold after every step ([`multibody::constraint`]), by one of
//! - DOPRI5 at the scenario's tolerances (the default, [`DynamicOptions::from_scenario`]); the
//!   joint dampers (b = 20 N m s/rad on segments of 0.01-0.1 kg m^2) make the problem stiff and
//!   limit its step to ~2 ms by stability;
//! - RK4 at a fixed step (stable up to ~3 ms for the same reason);
//! - ROS2 at a fixed step, with the damping treated implicitly (the stage solves are KKT systems
//!   with mass matrix `M + g h D`): stable and second order at 10 ms, the fast option.

mod forcing;
mod setup;

use ::astronaut::{Astronaut, AstronautError, BallJoints};
use forcing::Sts49Forcing;
use multibody::constraint::{
    Baumgarte, ConstrainedSystem, ConstraintError, Projection, ProjectionStats,
};
use multibody::integrator::{
    Dopri5, Dopri5Workspace, IntegrateError, OutputMode, Rk4, Rk4Workspace, Ros2, Ros2Workspace,
    Ros34Pw2, Ros34Pw2Workspace, Stats,
};
use multibody::ModelError;
use nalgebra::Vector3;
use scenario::{IntegratorKind, Scenario};
use task_physics::{CaptureLoss, CaptureWatch, HandSample, Sample, Trajectory};

/// How to integrate the dynamic coupling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DynamicIntegrator {
    /// DOPRI5 with these tolerances and largest step (s).
    Adaptive {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (SI state components).
        atol: f64,
        /// Largest step, s.
        max_step: f64,
    },
    /// RK4 at a fixed step (s).
    Rk4 {
        /// Step, s.
        dt: f64,
    },
    /// The linearly implicit Rosenbrock-W method ROS2 (order 2) at a fixed step (s), with the joint
    /// damping of eq. 6 treated implicitly: the step is no longer limited by the damped joints'
    /// millisecond time constants.
    Ros2 {
        /// Step, s.
        dt: f64,
    },
    /// The adaptive linearly implicit Rosenbrock-W method ROS34PW2 (order 3, embedded order 2)
    /// with the same implicit treatment of the joint damping as [`DynamicIntegrator::Ros2`], at
    /// these tolerances and largest step (s).
    Ros34Pw2 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance (SI state components).
        atol: f64,
        /// Largest step, s.
        max_step: f64,
    },
}

/// Options of [`simulate`]. [`DynamicOptions::from_scenario`] takes them from `scenario.sim`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicOptions {
    /// Time integrator.
    pub integrator: DynamicIntegrator,
    /// Simulated time, s.
    pub duration: f64,
    /// Output interval, s.
    pub output_interval: f64,
    /// Baumgarte gains of the acceleration-level constraints (off by default: projection suffices).
    pub baumgarte: Baumgarte,
    /// Projection onto the weld manifold after each accepted step.
    pub projection: Projection,
    /// Steps the linearly implicit integrators may keep one stage-equation operator for while
    /// the step is unchanged ([`ConstrainedSystem::implicit_reuse`]).
    pub implicit_reuse: usize,
}

/// The default [`DynamicOptions::implicit_reuse`]: one operator for up to 4 further steps of the
/// same size (40 ms at 10 ms steps, over which the posture, `M`, `J` and the damping's `E^-1` move
/// little).
pub const IMPLICIT_REUSE: usize = 4;

impl DynamicOptions {
    /// The scenario's integrator, tolerances, duration and output interval; Baumgarte off,
    /// projection on. `adaptive` is ROS34PW2 at `sim.implicit_rtol`, `sim.implicit_atol` and
    /// `sim.max_step`; `dopri5` is DOPRI5 at `sim.rtol`, `sim.atol`, `sim.max_step`; `ros2` steps
    /// at `sim.max_step`.
    pub fn from_scenario(scn: &Scenario) -> Self {
        let integrator = match scn.sim.integrator {
            IntegratorKind::Adaptive | IntegratorKind::Ros34pw2 => DynamicIntegrator::Ros34Pw2 {
                rtol: scn.sim.implicit_rtol,
                atol: scn.sim.implicit_atol,
                max_step: scn.sim.max_step,
            },
            IntegratorKind::Dopri5 => DynamicIntegrator::Adaptive {
                rtol: scn.sim.rtol,
                atol: scn.sim.atol,
                max_step: scn.sim.max_step,
            },
            IntegratorKind::Rk4 => DynamicIntegrator::Rk4 { dt: scn.sim.rk4_dt },
            IntegratorKind::Ros2 => DynamicIntegrator::Ros2 {
                dt: scn.sim.max_step,
            },
        };
        Self {
            integrator,
            duration: scn.sim.duration,
            output_interval: scn.sim.output_interval,
            baumgarte: Baumgarte::OFF,
            projection: Projection::default(),
            implicit_reuse: IMPLICIT_REUSE,
        }
    }
}

/// Why the dynamic coupling failed.
#[derive(Debug, thiserror::Error)]
pub enum DynamicError {
    /// The multibody model could not be built from the scenario.
    #[error("building the 43-dof model: {0}")]
    Astronaut(#[from] AstronautError),
    /// A frame of the built model could not be found.
    #[error("building the 43-dof model: {0}")]
    Model(#[from] ModelError),
    /// The constrained system is inconsistent (bad weld, singular mass matrix, projection failure).
    #[error("loop closures: {0}")]
    Constraint(#[from] ConstraintError),
    /// Assembling the Table 1 posture onto the wheel rim failed.
    #[error("assembling the initial posture onto the wheel rim: {0}")]
    Assembly(ConstraintError),
    /// The integration failed (diverged, step too small); `cause` is the constraint error behind a
    /// NaN, if any.
    #[error("integrating the dynamic coupling: {source}{}", cause.as_ref().map(|c| format!(" (cause: {c})")).unwrap_or_default())]
    Integrate {
        /// The integrator's error (names the time).
        source: IntegrateError,
        /// The constrained system's error that produced it, if any.
        cause: Option<ConstraintError>,
    },
    /// The scenario asks for what the dynamic coupling does not do
    /// ([`Scenario::unsupported_in`]).
    #[error("{0}")]
    Unsupported(String),
    /// An option is out of range.
    #[error("dynamic option `{name}` = {value}: {problem}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What is wrong.
        problem: &'static str,
    },
}

/// The result of [`simulate`].
#[derive(Clone, Debug)]
pub struct DynamicRun {
    /// The recorded run (`hand.received` = the palm welds' constraint force on the bar).
    pub trajectory: Trajectory,
    /// Weld wrench on the bar at each sample, per palm (left, right): force (N, world).
    pub palm_force_on_bar: Vec<[Vector3<f64>; 2]>,
    /// Largest weld position error over the samples, m.
    pub max_closure_position: f64,
    /// Largest weld rotation error over the samples, rad.
    pub max_closure_rotation: f64,
    /// Largest change of an anatomical angle made by the assembly onto the rim, rad.
    pub assembly_change: f64,
    /// Integrator counters.
    pub stats: Stats,
    /// Projection counters.
    pub projection_stats: ProjectionStats,
    /// Degrees of freedom of the system (43).
    pub nv: usize,
    /// Where the capture was lost ([`CaptureWatch`] at the output instants): the run's last sample
    /// is that instant.
    pub capture_lost: Option<CaptureLoss>,
}

/// Runs the dynamic coupling of `scn` with `opts`.
pub fn simulate(scn: &Scenario, opts: &DynamicOptions) -> Result<DynamicRun, DynamicError> {
    check_options(opts)?;
    if let Some(why) = scn.unsupported_in(scenario::Coupling::Dynamic) {
        return Err(DynamicError::Unsupported(why));
    }
    let astro = Astronaut::from_scenario(scn, BallJoints::Quaternion, true)?;
    let init = setup::initial_state(scn, &astro)?;
    let forcing = Sts49Forcing::new(scn, &astro)?;
    let mut sys = ConstrainedSystem::new(&astro.model, init.welds.clone(), forcing)?;
    sys.set_baumgarte(opts.baumgarte)?;
    sys.projection = opts.projection;
    sys.implicit_reuse = opts.implicit_reuse;
    let mut y = init.y.clone();
    sys.project_state(&mut y)?;

    let n_out = (opts.duration / opts.output_interval).round() as usize;
    let t_out: Vec<f64> = (0..=n_out)
        .map(|i| (i as f64 * opts.output_interval).min(opts.duration))
        .collect();
    let mut rec = Recorder::new(t_out.len(), CaptureWatch::new(&scn.contact));
    let mut stats = Stats::default();
    let result: Result<(), IntegrateError> = match opts.integrator {
        DynamicIntegrator::Adaptive {
            rtol,
            atol,
            max_step,
        } => {
            // One adaptive run over all output times (the step-size controller keeps its state),
            // then each sample is evaluated for its forces.
            let mut ws = Dopri5Workspace::new(y.len());
            let settings = Dopri5 {
                rtol,
                atol,
                h_max: max_step,
                output: OutputMode::Land,
                ..Dopri5::default()
            };
            let mut states: Vec<(f64, Vec<f64>)> = Vec::with_capacity(t_out.len());
            let r = settings.integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, |_, t, y| {
                states.push((t, y.to_vec()))
            });
            if let Ok(s) = &r {
                stats = *s;
            }
            // The states up to a failure are kept: a run whose capture was lost before the
            // integration failed ends at the loss, like any other.
            for (t, y) in &states {
                rec.record(&mut sys, &astro, *t, y)?;
                if rec.capture_lost.is_some() {
                    break;
                }
            }
            match r {
                Err(_) if rec.capture_lost.is_some() => Ok(()),
                r => r.map(|_| ()),
            }
        }
        DynamicIntegrator::Rk4 { .. }
        | DynamicIntegrator::Ros2 { .. }
        | DynamicIntegrator::Ros34Pw2 { .. } => {
            // Fixed steps: one output interval at a time, recording in between. The first
            // derivative of the next step is at the recorded state, so the recording's evaluation
            // is reused (no extra cost).
            let mut rk4_ws = Rk4Workspace::new(y.len());
            let mut ros2_ws = Ros2Workspace::new(y.len());
            let mut ros34_ws = Ros34Pw2Workspace::new(y.len());
            rec.record(&mut sys, &astro, t_out[0], &y)?;
            let mut out = Ok(());
            for w in t_out.windows(2) {
                let r = match opts.integrator {
                    DynamicIntegrator::Rk4 { dt } => Rk4 { h: dt }.integrate(
                        &mut sys,
                        &mut rk4_ws,
                        w[0],
                        &mut y,
                        &w[1..],
                        |_, _, _| {},
                    ),
                    DynamicIntegrator::Ros2 { dt } => Ros2 { h: dt }.integrate(
                        &mut sys,
                        &mut ros2_ws,
                        w[0],
                        &mut y,
                        &w[1..],
                        |_, _, _| {},
                    ),
                    // One output interval per call, the controller's step carried over.
                    DynamicIntegrator::Ros34Pw2 {
                        rtol,
                        atol,
                        max_step,
                    } => Ros34Pw2 {
                        rtol,
                        atol,
                        h_max: max_step,
                        h_init: ros34_ws.next_step(),
                        ..Ros34Pw2::default()
                    }
                    .integrate(
                        &mut sys,
                        &mut ros34_ws,
                        w[0],
                        &mut y,
                        &w[1..],
                        |_, _, _| {},
                    ),
                    DynamicIntegrator::Adaptive { .. } => unreachable!("handled above"),
                };
                match r {
                    Ok(s) => {
                        stats.accepted += s.accepted;
                        stats.rejected += s.rejected;
                        stats.evaluations += s.evaluations;
                        rec.record(&mut sys, &astro, w[1], &y)?;
                        if rec.capture_lost.is_some() {
                            break;
                        }
                    }
                    Err(e) => {
                        out = Err(e);
                        break;
                    }
                }
            }
            out
        }
    };
    let projection_stats = sys.projection_stats;
    result.map_err(|source| DynamicError::Integrate {
        source,
        cause: sys.take_error(),
    })?;
    let Recorder {
        samples,
        palm_force_on_bar,
        max_pos,
        max_rot,
        capture_lost,
        ..
    } = rec;
    Ok(DynamicRun {
        trajectory: Trajectory {
            dof_names: scn.astronaut.dof_names(),
            samples,
        },
        palm_force_on_bar,
        max_closure_position: max_pos,
        max_closure_rotation: max_rot,
        assembly_change: init.assembly_change,
        stats,
        projection_stats,
        nv: astro.model.nv,
        capture_lost,
    })
}

/// The assembled initial configuration of the dynamic coupling: what [`simulate`] starts from
/// (before its velocity projection, which leaves these velocities unchanged when the bar starts at
/// rest). Bar and satellite axes are parallel to the world at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct InitialConfiguration {
    /// The 31 anatomical angles after the assembly onto the wheel rim, rad (scenario order).
    pub angles: nalgebra::DVector<f64>,
    /// Bar CoM, world, m.
    pub bar_position: Vector3<f64>,
    /// Bar CoM velocity, world, m/s.
    pub bar_velocity: Vector3<f64>,
    /// Satellite CoM, world, m.
    pub satellite_position: Vector3<f64>,
    /// Satellite CoM velocity, world, m/s.
    pub satellite_velocity: Vector3<f64>,
    /// Satellite angular velocity in its body axes, rad/s.
    pub satellite_omega_body: Vector3<f64>,
    /// Largest change of an anatomical angle made by the assembly, rad.
    pub assembly_change: f64,
}

/// The assembled initial configuration of the dynamic coupling (for exporting the scene).
pub fn initial_configuration(scn: &Scenario) -> Result<InitialConfiguration, DynamicError> {
    let astro = Astronaut::from_scenario(scn, BallJoints::Quaternion, true)?;
    let init = setup::initial_state(scn, &astro)?;
    let model = &astro.model;
    let q = nalgebra::DVector::from_column_slice(&init.y[..model.nq]);
    let v = &init.y[model.nq..];
    let bar = &model.bodies[astro.free_body("bar")?];
    let sat = &model.bodies[astro.free_body("satellite")?];
    let vec3 = |x: &[f64]| Vector3::new(x[0], x[1], x[2]);
    Ok(InitialConfiguration {
        angles: astro.angles_from_q(&q),
        bar_position: vec3(&q.as_slice()[bar.idx_q..]),
        bar_velocity: vec3(&v[bar.idx_v + 3..]),
        satellite_position: vec3(&q.as_slice()[sat.idx_q..]),
        satellite_velocity: vec3(&v[sat.idx_v + 3..]),
        satellite_omega_body: vec3(&v[sat.idx_v..]),
        assembly_change: init.assembly_change,
    })
}

/// Turns integrated states into trajectory samples (forces from one evaluation at each).
struct Recorder {
    samples: Vec<Sample>,
    palm_force_on_bar: Vec<[Vector3<f64>; 2]>,
    max_pos: f64,
    max_rot: f64,
    watch: CaptureWatch,
    capture_lost: Option<CaptureLoss>,
}

impl Recorder {
    fn new(n: usize, watch: CaptureWatch) -> Self {
        Self {
            samples: Vec::with_capacity(n),
            palm_force_on_bar: Vec::with_capacity(n),
            max_pos: 0.0,
            max_rot: 0.0,
            watch,
            capture_lost: None,
        }
    }

    fn record(
        &mut self,
        sys: &mut ConstrainedSystem<'_, Sts49Forcing<'_>>,
        astro: &Astronaut,
        t: f64,
        y: &[f64],
    ) -> Result<(), DynamicError> {
        let nq = astro.model.nq;
        sys.evaluate(t, y)?;
        // Welds 1 and 2 are the palms; the bar receives the opposite of each weld's wrench.
        let left = -sys.weld_wrench(1).linear;
        let right = -sys.weld_wrench(2).linear;
        self.palm_force_on_bar.push([left, right]);
        let qdd = sys.qdd().as_slice().to_vec();
        let f = &mut sys.forcing;
        let (angles, rates, accels) = f.anatomical(astro, &y[..nq], &y[nq..], &qdd);
        let last = f.last.as_ref().expect("the forcing ran in evaluate");
        let guides = [(&last.contact[0]).into(), (&last.contact[1]).into()];
        let mut hand = HandSample::commanded(&last.hand);
        hand.received = left + right;
        self.samples.push(Sample {
            t,
            bar: last.bar,
            satellite: last.satellite,
            contact: [(&last.contact[0]).into(), (&last.contact[1]).into()],
            hand,
            q: angles,
            qd: rates,
            qdd: accels,
        });
        let e = sys.closure_error(&y[..nq]);
        self.max_pos = self.max_pos.max(e.position);
        self.max_rot = self.max_rot.max(e.rotation);
        if let Some(loss) = self.watch.observe(t, guides) {
            self.capture_lost = Some(loss);
        }
        Ok(())
    }
}

fn check_options(o: &DynamicOptions) -> Result<(), DynamicError> {
    let bad = |name, value, problem| {
        Err(DynamicError::BadOption {
            name,
            value,
            problem,
        })
    };
    if !(o.duration.is_finite() && o.duration > 0.0) {
        return bad("duration", o.duration, "must be finite and > 0");
    }
    if !(o.output_interval.is_finite()
        && o.output_interval > 0.0
        && o.output_interval <= o.duration)
    {
        return bad(
            "output_interval",
            o.output_interval,
            "must be finite, > 0 and <= duration",
        );
    }
    match o.integrator {
        DynamicIntegrator::Adaptive {
            rtol,
            atol,
            max_step,
        }
        | DynamicIntegrator::Ros34Pw2 {
            rtol,
            atol,
            max_step,
        } => {
            for (name, value) in [("rtol", rtol), ("atol", atol), ("max_step", max_step)] {
                if !(value.is_finite() && value > 0.0) {
                    return bad(name, value, "must be finite and > 0");
                }
            }
        }
        DynamicIntegrator::Rk4 { dt } => {
            if !(dt.is_finite() && dt > 0.0) {
                return bad("rk4_dt", dt, "must be finite and > 0");
            }
        }
        DynamicIntegrator::Ros2 { dt } => {
            if !(dt.is_finite() && dt > 0.0) {
                return bad("ros2_dt", dt, "must be finite and > 0");
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
