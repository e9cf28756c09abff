//! The kinematic coupling (the paper's method) on the reference solver: bar and satellite integrated
//! as free bodies under the task laws, then the astronaut's posture by inverse kinematics at every
//! output instant.
//!
//! # Arm extension
//! The hand-force law needs e = |wheel centre - shoulder midpoint| and its rate inside the ODE. The
//! posture is solved at each output instant and its shoulder midpoint, carried on with its velocity
//! over the output interval, anchors e ([`Extension::Posture`], the default), so the ODE of the two
//! bodies stays closed over each interval. [`Extension::InitialShoulders`] keeps the t = 0
//! posture's shoulder midpoint fixed instead. The IK posture's own e is recorded beside the law's
//! (`e_ik`), and the run reports how far the two differ.

use multibody::integrator::{Budget, Dopri5, Dopri5Workspace, IntegrateError, Rk4, Rk4Workspace};
use nalgebra::{UnitQuaternion, Vector3};
use scenario::{IntegratorKind, OnCaptureLoss, Scenario};

use crate::bar_satellite::{BarSatellite, STATE_LEN};
use crate::ik::{IkError, IkSettings};
use crate::laws::Laws;
use crate::posture::{BarMotion, Posture, PostureSolver};
use crate::rigid_body::{BodyState, MassProperties, BODY_STATE_LEN};
use task_physics::{CaptureLoss, CaptureWatch, ContactSample, HandSample, TaskForces, Trajectory};

/// Step budget of a whole run (every output interval together), for either integrator: the default
/// 8 s run takes ~1200 adaptive steps (8000 RK4 steps at `sim.rk4_dt` = 1 ms), so 200 000 only
/// stops a run that has gone stiff or runaway (and says at what time) within a second or two instead
/// of grinding through millions of tiny steps. A fixed-step run that would need more is refused
/// before its first step ([`RunError::TooManySteps`]).
pub const MAX_STEPS: usize = 200_000;

/// Which integrator and with what settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    Adaptive(Dopri5),
    Rk4(Rk4),
}

impl Integrator {
    /// The scenario's choice (`sim.integrator`, tolerances, steps). The kinematic coupling's ODE
    /// (bar and satellite) is not stiff: the linearly implicit choices, made for the dynamic
    /// coupling's joint dampers, run Dormand-Prince 5(4) here.
    pub fn from_scenario(s: &Scenario) -> Self {
        match s.sim.integrator {
            IntegratorKind::Adaptive
            | IntegratorKind::Dopri5
            | IntegratorKind::Ros2
            | IntegratorKind::Ros34pw2 => Integrator::Adaptive(Dopri5 {
                rtol: s.sim.rtol,
                atol: s.sim.atol,
                h_max: s.sim.max_step,
                max_steps: MAX_STEPS,
                ..Dopri5::default()
            }),
            IntegratorKind::Rk4 => Integrator::Rk4(Rk4 { h: s.sim.rk4_dt }),
        }
    }
}

/// Where the arm extension e of eq. 4 is measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extension {
    /// The shoulder midpoint of the posture solved at each output instant, carried on with its
    /// velocity to the next (the default: one e per run, the solved posture's own).
    Posture,
    /// The shoulder midpoint of the t = 0 posture, fixed (a comparison option: e then differs
    /// from the solved posture's own shoulder-to-wheel distance by what the torso moves).
    InitialShoulders,
}

/// How to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicSettings {
    pub integrator: Integrator,
    pub ik: IkSettings,
    /// Record the posture at every output instant (off for fast calibration runs; with
    /// [`Extension::Posture`] it is solved, and recorded, anyway).
    pub posture: bool,
    /// Where e is measured from.
    pub extension: Extension,
    /// Stop after this time even if `sim.duration` is longer (s).
    pub stop_at: Option<f64>,
    /// Wall-clock deadline, checked before every integrator step and at every output instant: past
    /// it the run ends with [`RunError::DeadlinePassed`] (a sweep's per-case budget).
    pub deadline: Option<std::time::Instant>,
}

impl KinematicSettings {
    pub fn from_scenario(s: &Scenario) -> Self {
        KinematicSettings {
            integrator: Integrator::from_scenario(s),
            ik: IkSettings::default(),
            posture: true,
            extension: Extension::Posture,
            stop_at: None,
            deadline: None,
        }
    }
}

/// One output instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub bar: BodyState,
    pub satellite: BodyState,
    /// Bar CoM and angular acceleration (world), from the equations of motion at this state.
    pub bar_acceleration: Vector3<f64>,
    pub bar_angular_acceleration: Vector3<f64>,
    /// Total force on the satellite (world, N).
    pub satellite_force: Vector3<f64>,
    pub laws: TaskForces,
    pub posture: Option<Posture>,
    /// Arm extension from the IK posture's own shoulder midpoint (m), when solved.
    pub e_ik: Option<f64>,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct KinematicRun {
    pub samples: Vec<Sample>,
    pub stats: multibody::integrator::Stats,
    pub dof_names: Vec<String>,
    pub shoulder_midpoint: Vector3<f64>,
    pub bar_mass: MassProperties,
    pub satellite_mass: MassProperties,
    /// Where the capture was lost ([`CaptureWatch`] at the output instants): the run's last sample
    /// is that instant.
    pub capture_lost: Option<CaptureLoss>,
}

/// Why a run failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("astronaut model: {0}")]
    Model(String),
    #[error("integration failed")]
    Integrate(#[from] IntegrateError),
    /// A component of the bar's or the satellite's state went NaN or infinite.
    #[error("simulation diverged at t = {t} s: {quantity} became {value}")]
    NonFinite {
        /// Time of the last good state, s.
        t: f64,
        /// The quantity, e.g. `satellite omega.x` (rad/s) or `d/dt bar velocity.y`.
        quantity: String,
        /// Its value.
        value: f64,
    },
    /// The run would need more integrator steps than [`MAX_STEPS`] (a fixed-step run, refused
    /// before it starts), or spent them (an adaptive run, stopped where it was).
    #[error("{what}; at most {limit} steps are allowed per run (docs/limits.md)")]
    TooManySteps {
        /// What needs or took the steps, with the scenario field that sets them.
        what: String,
        /// [`MAX_STEPS`].
        limit: usize,
    },
    /// The wall-clock deadline of [`KinematicSettings::deadline`] passed.
    #[error("stopped at t = {t} s: the wall-clock budget of the run is spent")]
    DeadlinePassed {
        /// Simulated time reached, s.
        t: f64,
    },
    #[error(transparent)]
    Ik(#[from] IkError),
    #[error("simulation diverged at t = {t} s: kinetic energy {energy:.3e} J exceeds {limit:.3e} J ({factor}x the initial {initial:.3e} J)")]
    EnergyBlowUp {
        t: f64,
        energy: f64,
        limit: f64,
        factor: f64,
        initial: f64,
    },
}

/// The quantity at `index` of the bar-satellite state (`BarSatellite`: bar then satellite, each
/// position, orientation quaternion w i j k, velocity, angular velocity).
pub fn state_quantity(index: usize) -> String {
    let body = if index < BODY_STATE_LEN {
        "bar"
    } else {
        "satellite"
    };
    let k = index % BODY_STATE_LEN;
    let (what, axes): (&str, &[&str]) = match k {
        0..=2 => ("position", &["x", "y", "z"]),
        3..=6 => ("orientation", &["w", "i", "j", "k"]),
        7..=9 => ("velocity", &["x", "y", "z"]),
        _ => ("omega", &["x", "y", "z"]),
    };
    let first = match k {
        0..=2 => 0,
        3..=6 => 3,
        7..=9 => 7,
        _ => 10,
    };
    match axes.get(k - first) {
        Some(axis) if index < STATE_LEN => format!("{body} {what}.{axis}"),
        _ => format!("state component {index}"),
    }
}

/// A run-level error from an integrator's: the component that went non-finite by name, the
/// step budget and the deadline with what they stopped (`spent`: steps of the earlier intervals).
fn integrate_error(e: IntegrateError, integrator: &Integrator, spent: usize) -> RunError {
    match e {
        IntegrateError::NonFiniteComponent {
            t,
            index,
            value,
            derivative,
        } => RunError::NonFinite {
            t,
            quantity: if derivative {
                format!("d/dt {}", state_quantity(index))
            } else {
                state_quantity(index)
            },
            value,
        },
        IntegrateError::TooManySteps { t, steps } => RunError::TooManySteps {
            what: format!(
                "the {} integrator took {} steps up to t = {t} s (the system has gone stiff or \
                 runaway; see `sim.max_step`, `sim.rtol`, `sim.atol`)",
                match integrator {
                    Integrator::Adaptive(_) => "adaptive",
                    Integrator::Rk4(_) => "rk4",
                },
                spent + steps
            ),
            limit: MAX_STEPS,
        },
        IntegrateError::DeadlinePassed { t, .. } => RunError::DeadlinePassed { t },
        e => RunError::Integrate(e),
    }
}

/// Refuses a fixed-step run of `n_out` output intervals of `interval` s at step `h` that needs
/// more than [`MAX_STEPS`] steps, before any is taken (the RK4 integrator takes the fewest equal
/// steps no longer than `h` in each interval).
pub fn check_fixed_steps(
    n_out: usize,
    interval: f64,
    h: f64,
    duration: f64,
) -> Result<(), RunError> {
    let per_interval = (interval / h * (1.0 - 1e-12)).ceil().max(1.0);
    let steps = per_interval * n_out as f64;
    if steps.is_nan() || steps > MAX_STEPS as f64 {
        return Err(RunError::TooManySteps {
            what: format!("`sim.rk4_dt` = {h:e}: gives {steps:.4e} RK4 steps over {duration} s"),
            limit: MAX_STEPS,
        });
    }
    Ok(())
}

/// Kinetic energy may grow by the hands' work (a few J against ~37 J of spin); a tenfold growth can
/// only be a numerical blow-up.
pub const ENERGY_BLOW_UP_FACTOR: f64 = 10.0;

fn mass_props(mass: f64, inertia: nalgebra::Matrix3<f64>) -> MassProperties {
    MassProperties {
        mass,
        inertia_body: inertia,
    }
}

/// Initial state of the two bodies: bar at rest on the initial palms, satellite spinning with its
/// ring `gap` beyond the v-guide apexes, its spin axis through the wheel centre.
pub fn initial_state(s: &Scenario, bar_position0: Vector3<f64>) -> [f64; STATE_LEN] {
    let mut y = [0.0; STATE_LEN];
    let bar = BodyState {
        position: bar_position0,
        orientation: UnitQuaternion::identity(),
        velocity: s.initial.bar_velocity,
        omega: Vector3::zeros(),
    };
    bar.write(&mut y[..BODY_STATE_LEN]);
    let wheel = bar_position0 + s.bar.wheel_centre_body;
    // The apexes lie in the wheel's x (docs/model.md, "Geometry"); the ring plane is `gap` ahead
    // of them.
    let apex_x = bar_position0.x + s.bar.guide_left_body.x;
    let ring_plane_x = apex_x + s.initial.gap;
    let sat_position = Vector3::new(
        ring_plane_x - s.satellite.ring.centre_body.x,
        wheel.y,
        wheel.z,
    );
    let sat = BodyState {
        position: sat_position,
        orientation: UnitQuaternion::identity(),
        velocity: s.initial.satellite_velocity,
        omega: s.satellite_initial_omega_body(),
    };
    sat.write(&mut y[BODY_STATE_LEN..]);
    y
}

/// Runs the kinematic coupling. `progress(t)` is called at every output instant.
///
/// With `sim.on_capture_loss = Continue` the run carries on after the loss with the bar free of the
/// ring (the contact law off). With [`Extension::Posture`] an instant where no posture holds the
/// palms on the wheel ends the run (that instant is not recorded), as a
/// [`task_physics::LossCause::NoPosture`] loss unless the capture was lost before; with the
/// fixed-shoulder extension a failed posture solve is an error.
///
/// The run goes one output interval at a time. At each output instant the posture is solved at the
/// bar's pose and twist; with [`Extension::Posture`] its shoulder midpoint, carried on with its
/// velocity, anchors the arm extension e of eq. 4 over the next interval (rapier's
/// `ExtensionSource::Posture` is the same rule), so e is the solved posture's own shoulder-to-wheel
/// distance. The instant is then recorded (with the posture's accelerations), checked for the loss
/// of the capture ([`CaptureWatch`]), and the run stops at a loss.
pub fn run(
    s: &Scenario,
    settings: &KinematicSettings,
    progress: &mut dyn FnMut(f64),
) -> Result<KinematicRun, RunError> {
    let mut posture =
        PostureSolver::new(s, settings.ik).map_err(|e| RunError::Model(e.to_string()))?;
    let bar_mp = mass_props(s.bar.mass, s.bar.inertia);
    let sat_mp = mass_props(s.satellite.mass, s.satellite.inertia);
    let mut y = initial_state(s, posture.bar_position0);
    // The t = 0 posture puts the palms on the rim; its shoulder midpoint anchors e.
    let bar0 = BodyState::read(&y[..BODY_STATE_LEN]);
    let at_rest = |state: BodyState| BarMotion {
        state,
        acceleration: Vector3::zeros(),
        angular_acceleration: Vector3::zeros(),
    };
    let p0 = posture.solve(0.0, &at_rest(bar0))?;
    let shoulder_midpoint = p0.shoulder_midpoint;
    posture.reset(p0.q.clone(), p0.lambda.clone());
    let laws = Laws::new(s, shoulder_midpoint);
    let mut sys = BarSatellite::new(bar_mp, sat_mp, laws);
    // Without the posture's shoulders in the loop the posture is solved only when recorded.
    let follow_shoulders = settings.extension == Extension::Posture;
    let solve_posture = settings.posture || follow_shoulders;

    let duration = settings
        .stop_at
        .map_or(s.sim.duration, |t| t.min(s.sim.duration));
    let n_out = (duration / s.sim.output_interval).round() as usize;
    if let Integrator::Rk4(r) = settings.integrator {
        check_fixed_steps(n_out, s.sim.output_interval, r.h, duration)?;
    }
    let t_out: Vec<f64> = (0..=n_out)
        .map(|i| i as f64 * s.sim.output_interval)
        .collect();
    let e_initial = sys.kinetic_energy(&y);
    let mut stats = multibody::integrator::Stats::default();
    let mut dopri_ws = Dopri5Workspace::new(STATE_LEN);
    let mut rk4_ws = Rk4Workspace::new(STATE_LEN);
    let mut samples = Vec::with_capacity(t_out.len());
    let mut watch = CaptureWatch::new(&s.contact);
    let mut capture_lost = None;
    let run_budget = Budget {
        max_steps: Some(MAX_STEPS),
        deadline: settings.deadline,
    };
    for (i, &t) in t_out.iter().enumerate() {
        if i > 0 {
            let segment = &t_out[i..=i];
            // The run's budget, less what the earlier intervals spent.
            let budget = run_budget.after(stats.accepted + stats.rejected);
            let st = match settings.integrator {
                Integrator::Adaptive(d) => d.integrate_within(
                    &mut sys,
                    &mut dopri_ws,
                    t_out[i - 1],
                    &mut y,
                    segment,
                    budget,
                    |_, _, _| {},
                ),
                Integrator::Rk4(r) => r.integrate_within(
                    &mut sys,
                    &mut rk4_ws,
                    t_out[i - 1],
                    &mut y,
                    segment,
                    budget,
                    |_, _, _| {},
                ),
            }
            .map_err(|e| {
                integrate_error(e, &settings.integrator, stats.accepted + stats.rejected)
            })?;
            stats.accepted += st.accepted;
            stats.rejected += st.rejected;
            stats.evaluations += st.evaluations;
        }
        let energy = sys.kinetic_energy(&y);
        let limit = ENERGY_BLOW_UP_FACTOR * e_initial.max(f64::MIN_POSITIVE);
        // NaN energy counts as a blow-up too.
        if energy.is_nan() || energy > limit {
            return Err(RunError::EnergyBlowUp {
                t,
                energy,
                limit,
                factor: ENERGY_BLOW_UP_FACTOR,
                initial: e_initial,
            });
        }
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let satellite = BodyState::read(&y[BODY_STATE_LEN..]);
        if follow_shoulders {
            // The posture at the bar's pose and twist (its position and rates do not depend on
            // the bar's acceleration): its shoulders anchor e from this instant on. Where none
            // holds the palms on the wheel the hands have lost the bar: the attempt is over.
            match posture.solve(t, &at_rest(bar)) {
                Ok(p) => {
                    sys.laws
                        .follow_shoulders(t, p.shoulder_midpoint, p.shoulder_midpoint_velocity)
                }
                Err(_) => {
                    capture_lost.get_or_insert(CaptureLoss::no_posture(t));
                    break;
                }
            }
        }
        let mut dy = [0.0; STATE_LEN];
        use multibody::integrator::OdeSystem;
        sys.derivative(t, &y, &mut dy);
        let laws = sys.laws.last.expect("the derivative evaluates the laws");
        let (_, w_sat) = sys.wrenches(t, &y);
        // The attempt is over once a guide is past the ring face outside the mouth: this instant
        // is recorded like any other, then the run stops (nothing holds the bar any more).
        let lost_now = watch.observe(t, [(&laws.left).into(), (&laws.right).into()]);
        if lost_now.is_some() {
            capture_lost = lost_now;
        }
        let bar_acceleration = Vector3::new(dy[7], dy[8], dy[9]);
        let bar_angular_acceleration = Vector3::new(dy[10], dy[11], dy[12]);
        let (post, e_ik) = if solve_posture {
            let motion = BarMotion {
                state: bar,
                acceleration: bar_acceleration,
                angular_acceleration: bar_angular_acceleration,
            };
            let p = match posture.solve(t, &motion) {
                Ok(p) => p,
                Err(_) if follow_shoulders => {
                    capture_lost.get_or_insert(CaptureLoss::no_posture(t));
                    break;
                }
                Err(e) => return Err(e.into()),
            };
            let e = (bar.point_world(&s.bar.wheel_centre_body) - p.shoulder_midpoint).norm();
            (Some(p), Some(e))
        } else {
            (None, None)
        };
        samples.push(Sample {
            t,
            bar,
            satellite,
            bar_acceleration,
            bar_angular_acceleration,
            satellite_force: w_sat.force,
            laws,
            posture: post,
            e_ik,
        });
        progress(t);
        if settings
            .deadline
            .is_some_and(|d| std::time::Instant::now() >= d)
        {
            return Err(RunError::DeadlinePassed { t });
        }
        if lost_now.is_some() {
            match s.sim.on_capture_loss {
                OnCaptureLoss::Stop => break,
                // From here on the bar is free of the ring.
                OnCaptureLoss::Continue => sys.laws.free_of_ring = true,
            }
        }
    }
    Ok(KinematicRun {
        samples,
        stats,
        dof_names: s.astronaut.dof_names(),
        shoulder_midpoint,
        bar_mass: bar_mp,
        satellite_mass: sat_mp,
        capture_lost,
    })
}

impl KinematicRun {
    /// The recorded trajectory (task-physics format): the commanded hand forces are what the bar
    /// receives in this coupling. Joint columns are NaN when the posture was not solved.
    pub fn trajectory(&self) -> Trajectory {
        let n = self.dof_names.len();
        let samples = self
            .samples
            .iter()
            .map(|s| {
                let (q, qd, qdd) = match &s.posture {
                    Some(p) => (
                        p.q.as_slice().to_vec(),
                        p.qdot.as_slice().to_vec(),
                        p.qddot.as_slice().to_vec(),
                    ),
                    None => (vec![f64::NAN; n], vec![f64::NAN; n], vec![f64::NAN; n]),
                };
                task_physics::Sample {
                    t: s.t,
                    bar: s.bar,
                    satellite: s.satellite,
                    contact: [
                        ContactSample::from(&s.laws.left),
                        ContactSample::from(&s.laws.right),
                    ],
                    hand: HandSample::commanded(&s.laws.hand),
                    q,
                    qd,
                    qdd,
                }
            })
            .collect();
        Trajectory {
            dof_names: self.dof_names.clone(),
            samples,
        }
    }
}
