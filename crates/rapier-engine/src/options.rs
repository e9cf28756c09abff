//! Options of a rapier run: coupling, ball-joint model, contact geometry, step and iterations.

use scenario::Coupling;

use crate::astronaut::BallJointModel;
use crate::error::EngineError;

/// Where the contact law's ring point comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactGeometry {
    /// rapier's narrow phase (faceted ring compound vs v-guide compound, response off) gates the
    /// law; the ring point is parry's projection of the apex onto the faceted ring.
    Parry,
    /// The exact circle: nearest ring point in closed form, no narrow phase.
    Analytic,
}

impl ContactGeometry {
    /// Short name (`parry`, `analytic`).
    pub fn name(self) -> &'static str {
        match self {
            ContactGeometry::Parry => "parry",
            ContactGeometry::Analytic => "analytic",
        }
    }
}

/// Where the kinematic coupling's arm extension e (eq. 4) comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ExtensionSource {
    /// The shoulder midpoint of the t = 0 posture, fixed (a comparison option).
    InitialShoulders,
    /// The shoulder midpoint of the posture solved at each output instant, carried between
    /// instants with its velocity (the default, and the reference engine's
    /// `kinematic::Extension::Posture`: one e per run, the solved posture's own).
    Posture,
}

/// Options of one rapier run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RapierOptions {
    /// Kinematic (posture by IK) or dynamic (31-dof astronaut with loop closures).
    pub coupling: Coupling,
    /// How ball joints are built.
    pub ball_model: BallJointModel,
    /// Ring point source.
    pub contact_geometry: ContactGeometry,
    /// Time step, s.
    pub dt: f64,
    /// rapier solver iterations per step (`IntegrationParameters::num_solver_iterations`).
    pub solver_iterations: usize,
    /// Largest faceting error of the parry ring, m.
    pub ring_faceting_tolerance: f64,
    /// Simulated time, s (`None`: the scenario's duration).
    pub duration: Option<f64>,
    /// Arm extension source of the kinematic coupling (the dynamic coupling always uses the
    /// simulated torso).
    pub extension: ExtensionSource,
    /// Solve the posture at the output instants (kinematic coupling; off: joint columns NaN).
    pub posture: bool,
}

impl Default for RapierOptions {
    fn default() -> Self {
        Self {
            coupling: Coupling::Kinematic,
            ball_model: BallJointModel::RevoluteChain,
            contact_geometry: ContactGeometry::Parry,
            dt: 1e-3,
            solver_iterations: 1,
            ring_faceting_tolerance: 1e-4,
            duration: None,
            extension: ExtensionSource::Posture,
            posture: true,
        }
    }
}

impl RapierOptions {
    /// The step and iteration count chosen from the convergence study (README) for `coupling`:
    /// kinematic 1 ms / 1 iteration (rapier's substeps buy nothing for two free bodies under
    /// explicit loads, and 4 of them measurably degrade the result); dynamic 2 ms / 1 iteration,
    /// within the agreement thresholds at the lowest cost.
    pub fn for_coupling(coupling: Coupling) -> Self {
        match coupling {
            Coupling::Kinematic => RapierOptions {
                coupling,
                dt: 1e-3,
                solver_iterations: 1,
                ..Default::default()
            },
            Coupling::Dynamic => RapierOptions {
                coupling,
                dt: 2e-3,
                solver_iterations: 1,
                ..Default::default()
            },
        }
    }

    /// Checks the sizes a run of `scenario` with these options would allocate or step through,
    /// before anything is built: steps (`duration / dt`) against [`MAX_STEPS`], recorded samples
    /// against [`scenario::MAX_OUTPUT_SAMPLES`], ring facets against [`MAX_RING_FACETS`]. The error
    /// names the scenario field, its value and the limit.
    pub fn check_sizes(&self, scenario: &scenario::Scenario) -> Result<(), EngineError> {
        self.validate()?;
        let too_large = |field: &str, value: f64, what: String| EngineError::TooLarge {
            field: field.to_string(),
            value: short(value),
            problem: what,
        };
        let (duration, field) = match self.duration {
            Some(d) => (d, "duration (run length)"),
            None => (scenario.sim.duration, "sim.duration"),
        };
        let steps = (duration / self.dt).round();
        if steps.is_nan() || steps > MAX_STEPS as f64 {
            return Err(too_large(
                field,
                duration,
                format!(
                    "{steps:.4e} rapier steps of {} s; at most {MAX_STEPS} are allowed \
                     (docs/limits.md)",
                    self.dt
                ),
            ));
        }
        if steps < 1.0 {
            return Err(too_large(
                field,
                duration,
                format!(
                    "shorter than one rapier step of {} s: a run needs at least two samples",
                    self.dt
                ),
            ));
        }
        let every = (scenario.sim.output_interval / self.dt).round().max(1.0);
        let samples = (steps / every).floor() + 2.0;
        if samples.is_nan() || samples > scenario::MAX_OUTPUT_SAMPLES as f64 {
            return Err(too_large(
                "sim.output_interval",
                scenario.sim.output_interval,
                format!(
                    "{samples:.4e} samples at rapier's step {} s; at most {} are allowed \
                     (docs/limits.md)",
                    self.dt,
                    scenario::MAX_OUTPUT_SAMPLES
                ),
            ));
        }
        let radius = scenario.satellite.ring.radius;
        let facets = ring_facets(radius, self.ring_faceting_tolerance);
        if facets.is_nan() || facets > MAX_RING_FACETS as f64 {
            return Err(too_large(
                "satellite.ring.diameter",
                2.0 * radius,
                format!(
                    "needs {facets:.4e} ring facets for a faceting error below {} m; at most \
                     {MAX_RING_FACETS} are allowed (docs/limits.md)",
                    self.ring_faceting_tolerance
                ),
            ));
        }
        Ok(())
    }

    /// Checks the options.
    pub fn validate(&self) -> Result<(), EngineError> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.01) {
            return Err(EngineError::Option {
                option: "dt",
                problem: format!("{} s: must be in (0, 0.01]", self.dt),
            });
        }
        if self.solver_iterations == 0 || self.solver_iterations > 64 {
            return Err(EngineError::Option {
                option: "solver_iterations",
                problem: format!("{}: must be in 1..=64", self.solver_iterations),
            });
        }
        if !(self.ring_faceting_tolerance > 0.0 && self.ring_faceting_tolerance < 0.01) {
            return Err(EngineError::Option {
                option: "ring_faceting_tolerance",
                problem: format!("{} m: must be in (0, 0.01)", self.ring_faceting_tolerance),
            });
        }
        if let Some(d) = self.duration {
            if !(d.is_finite() && d > 0.0) {
                return Err(EngineError::Option {
                    option: "duration",
                    problem: format!("{d} s: must be > 0"),
                });
            }
        }
        Ok(())
    }
}

/// Most rapier steps one run may take (`duration / dt`; 8,000 for the STS-49 scenario).
pub const MAX_STEPS: usize = 10_000_000;

/// Most edges of the faceted ring (about 330 for the STS-49 ring at 0.1 mm).
pub const MAX_RING_FACETS: usize = 100_000;

/// The facet count [`crate::shapes::ring_segments_for_tolerance`] would pick, as a float that may
/// be infinite (a ring of 1e308 m), so it can be checked before it is turned into a size.
fn ring_facets(radius: f64, tolerance: f64) -> f64 {
    let x = (1.0 - (tolerance / radius).min(1.0)).acos();
    (std::f64::consts::PI / x).ceil().max(3.0)
}

fn short(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() > 24 {
        format!("{x:e}")
    } else {
        plain
    }
}
