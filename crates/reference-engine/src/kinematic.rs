//! The kinematic coupling (the paper's method) on the reference solver: bar and satellite integrated
//! as free bodies under the task laws, then the astronaut's posture by inverse kinematics at every
//! output instant.
//!
//! # Arm extension
//! The hand-force law needs e = |wheel centre - shoulder midpoint| and its rate inside the ODE. We
//! take the shoulder midpoint **fixed at its place in the initial (t = 0) IK posture**, so the ODE of
//! the two bodies is closed and does not wait on the IK; the IK posture's own shoulder midpoint is
//! recorded beside it (`e_ik`), and the run reports how far the two differ.

use multibody::integrator::{Dopri5, Dopri5Workspace, IntegrateError, Rk4, Rk4Workspace};
use nalgebra::{UnitQuaternion, Vector3};
use scenario::{IntegratorKind, Scenario};

use crate::bar_satellite::{BarSatellite, STATE_LEN};
use crate::ik::{IkError, IkSettings};
use crate::laws::Laws;
use crate::posture::{BarMotion, Posture, PostureSolver};
use crate::rigid_body::{BodyState, MassProperties, BODY_STATE_LEN};
use task_physics::{ContactSample, HandSample, TaskForces, Trajectory};

/// Step budget of the adaptive integrator: the default 8 s run takes ~1200 steps, so 200 000 only
/// stops a run that has gone stiff or runaway (and says at what time) within a second or two instead
/// of grinding through millions of tiny steps.
pub const MAX_STEPS: usize = 200_000;

/// Which integrator and with what settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    Adaptive(Dopri5),
    Rk4(Rk4),
}

impl Integrator {
    /// The scenario's choice (`sim.integrator`, tolerances, steps).
    pub fn from_scenario(s: &Scenario) -> Self {
        match s.sim.integrator {
            IntegratorKind::Adaptive => Integrator::Adaptive(Dopri5 {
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

/// How to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicSettings {
    pub integrator: Integrator,
    pub ik: IkSettings,
    /// Solve the posture at every output instant (off for fast calibration runs).
    pub posture: bool,
    /// Stop after this time even if `sim.duration` is longer (s).
    pub stop_at: Option<f64>,
}

impl KinematicSettings {
    pub fn from_scenario(s: &Scenario) -> Self {
        KinematicSettings {
            integrator: Integrator::from_scenario(s),
            ik: IkSettings::default(),
            posture: true,
            stop_at: None,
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
}

/// Why a run failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("astronaut model: {0}")]
    Model(String),
    #[error("integration failed")]
    Integrate(#[from] IntegrateError),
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
    let p0 = posture.solve(
        0.0,
        &BarMotion {
            state: bar0,
            acceleration: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
        },
    )?;
    let shoulder_midpoint = p0.shoulder_midpoint;
    posture.reset(p0.q.clone(), p0.lambda.clone());
    let laws = Laws::new(s, shoulder_midpoint);
    let mut sys = BarSatellite::new(bar_mp, sat_mp, laws);

    let duration = settings
        .stop_at
        .map_or(s.sim.duration, |t| t.min(s.sim.duration));
    let n_out = (duration / s.sim.output_interval).round() as usize;
    let t_out: Vec<f64> = (0..=n_out)
        .map(|i| i as f64 * s.sim.output_interval)
        .collect();
    let e_initial = sys.kinetic_energy(&y);
    let mut states: Vec<(f64, [f64; STATE_LEN])> = Vec::with_capacity(t_out.len());
    let mut record = |_: usize, t: f64, y: &[f64]| {
        let mut a = [0.0; STATE_LEN];
        a.copy_from_slice(y);
        states.push((t, a));
    };
    let stats = match settings.integrator {
        Integrator::Adaptive(d) => {
            let mut ws = Dopri5Workspace::new(STATE_LEN);
            d.integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, &mut record)?
        }
        Integrator::Rk4(r) => {
            let mut ws = Rk4Workspace::new(STATE_LEN);
            r.integrate(&mut sys, &mut ws, 0.0, &mut y, &t_out, &mut record)?
        }
    };

    let mut samples = Vec::with_capacity(states.len());
    for (t, y) in &states {
        let energy = sys.kinetic_energy(y);
        let limit = ENERGY_BLOW_UP_FACTOR * e_initial.max(f64::MIN_POSITIVE);
        // NaN energy counts as a blow-up too.
        if energy.is_nan() || energy > limit {
            return Err(RunError::EnergyBlowUp {
                t: *t,
                energy,
                limit,
                factor: ENERGY_BLOW_UP_FACTOR,
                initial: e_initial,
            });
        }
        let mut dy = [0.0; STATE_LEN];
        use multibody::integrator::OdeSystem;
        sys.derivative(*t, y, &mut dy);
        let laws = sys.laws.last.expect("the derivative evaluates the laws");
        let (_, w_sat) = sys.wrenches(*t, y);
        let bar = BodyState::read(&y[..BODY_STATE_LEN]);
        let satellite = BodyState::read(&y[BODY_STATE_LEN..]);
        let bar_acceleration = Vector3::new(dy[7], dy[8], dy[9]);
        let bar_angular_acceleration = Vector3::new(dy[10], dy[11], dy[12]);
        let (post, e_ik) = if settings.posture {
            let p = posture.solve(
                *t,
                &BarMotion {
                    state: bar,
                    acceleration: bar_acceleration,
                    angular_acceleration: bar_angular_acceleration,
                },
            )?;
            let e = (bar.point_world(&s.bar.wheel_centre_body) - p.shoulder_midpoint).norm();
            (Some(p), Some(e))
        } else {
            (None, None)
        };
        samples.push(Sample {
            t: *t,
            bar,
            satellite,
            bar_acceleration,
            bar_angular_acceleration,
            satellite_force: w_sat.force,
            laws,
            posture: post,
            e_ik,
        });
        progress(*t);
    }
    Ok(KinematicRun {
        samples,
        stats,
        dof_names: s.astronaut.dof_names(),
        shoulder_midpoint,
        bar_mass: bar_mp,
        satellite_mass: sat_mp,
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
