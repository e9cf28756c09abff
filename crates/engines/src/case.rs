//! The case runner of the parameter studies (`studies`): a case's overrides are applied to the
//! scenario text, the scenario is validated and run on the study's engine and coupling, and the
//! run is reduced to a [`studies::CaseOutcome`].

use anyhow::{bail, Context, Result};
use scenario::{Coupling, EngineKind, Scenario};
use studies::{CaptureParams, CaseOutcome, CaseSpec, Study};
use task_physics::Trajectory;

/// Everything a case needs besides its own parameters. Immutable and shared by every worker.
pub struct CaseSetup {
    pub engine: EngineKind,
    pub coupling: Coupling,
    pub origin: String,
    /// The scenario text with the study's fixed overrides applied.
    pub base_text: String,
    pub capture: CaptureParams,
    /// Wall-clock budget of one case (the study's `case_timeout`, or `sandbox sweep
    /// --case-timeout`): the engines check it before every step and a case past it fails with
    /// a message saying so. `None`: no limit beyond the engines' step budgets.
    pub case_timeout: Option<std::time::Duration>,
}

/// Format a value for `scenario::apply_overrides` (Rust's shortest round-trip form, so the JSON
/// number parses back to the same bits).
fn value_text(v: f64) -> String {
    format!("{v:?}")
}

impl CaseSetup {
    /// The setup of a study: its engine, coupling and fixed overrides on `scenario_text` (the
    /// study's scenario, named `origin`). Fails if the base scenario is bad or a swept path does
    /// not name a number.
    pub fn for_study(
        study: &Study,
        origin: &str,
        scenario_text: String,
        capture: CaptureParams,
    ) -> Result<Self> {
        let mut setup = Self::from_parts(
            study.engine,
            study.coupling,
            origin,
            scenario_text,
            study.overrides.clone(),
            capture,
        )?;
        setup.case_timeout = study.case_timeout;
        for (i, p) in study.parameters.iter().enumerate() {
            let path = &p.path;
            let v = scenario::get_value(&setup.base_text, path)
                .with_context(|| format!("`parameters[{i}].path`"))?;
            if !v.is_number() {
                bail!("`parameters[{i}].path` = {path:?}: names {v}, not a number");
            }
        }
        Ok(setup)
    }

    /// A setup from its parts: `overrides` are applied to `text` once, before any case's.
    pub fn from_parts(
        engine: EngineKind,
        coupling: Coupling,
        origin: &str,
        text: String,
        overrides: Vec<(String, f64)>,
        capture: CaptureParams,
    ) -> Result<Self> {
        let pairs: Vec<(String, String)> = overrides
            .iter()
            .map(|(p, v)| (p.clone(), value_text(*v)))
            .collect();
        let base_text = scenario::apply_overrides(&text, &pairs).context("`overrides`")?;
        // Fail before the sweep if the base scenario itself is bad.
        Scenario::from_json_str(&base_text, origin)?;
        Ok(Self {
            engine,
            coupling,
            origin: origin.to_string(),
            base_text,
            capture,
            case_timeout: None,
        })
    }

    /// The validated scenario of one case.
    pub fn scenario_for(&self, spec: &CaseSpec) -> Result<Scenario, String> {
        let pairs: Vec<(String, String)> = spec
            .params
            .iter()
            .map(|(p, v)| (p.clone(), value_text(*v)))
            .collect();
        let text = scenario::apply_overrides(&self.base_text, &pairs).map_err(|e| e.to_string())?;
        Scenario::from_json_str(&text, &self.origin).map_err(|e| e.to_string())
    }

    /// Runs one case: its scenario on the setup's engine and coupling, reduced to the outcome.
    pub fn run_case(&self, spec: &CaseSpec) -> Result<CaseOutcome, String> {
        let deadline = self
            .case_timeout
            .and_then(|d| std::time::Instant::now().checked_add(d));
        let s = self.scenario_for(spec)?;
        let trajectory = sweep_trajectory_within(self.engine, self.coupling, &s, deadline)
            .map_err(
                |e| match (e.contains("wall-clock budget"), self.case_timeout) {
                    (true, Some(d)) => format!(
                        "case timed out: {e} (case_timeout = {} s, docs/limits.md)",
                        d.as_secs_f64()
                    ),
                    _ => e,
                },
            )?;
        let rows = studies::trajectory::rows_from_trajectory(
            &trajectory,
            &s.satellite.ring.normal_body.into_inner(),
        );
        studies::reduce::reduce(&rows, &self.capture).map_err(|e| e.to_string())
    }

    /// The case runner for `studies::run_cases` and `studies::sweep::run_case`.
    pub fn runner(&self) -> Box<studies::Runner<'_>> {
        Box::new(move |spec: &CaseSpec| self.run_case(spec))
    }
}

/// The run a parameter study needs: the trajectory of `s` on `engine` in `coupling`, with the
/// options each engine uses by default. The posture is not solved at every output instant: in the
/// kinematic coupling it does not act back on the bar (the arm extension of eq. 4 comes from the
/// bar pose and the t = 0 posture's shoulder midpoint, which is still solved), and sweeps report no
/// joint torques. rapier runs with the step and iterations its convergence study chose
/// ([`rapier_engine::RapierOptions::for_coupling`]).
pub fn sweep_trajectory(
    engine: EngineKind,
    coupling: Coupling,
    s: &Scenario,
) -> Result<Trajectory, String> {
    sweep_trajectory_within(engine, coupling, s, None)
}

/// [`sweep_trajectory`] with a wall-clock deadline that every engine checks before each step
/// (the run then fails with a message containing "wall-clock budget"). A run that ends before
/// the deadline gives the same bits as [`sweep_trajectory`].
pub fn sweep_trajectory_within(
    engine: EngineKind,
    coupling: Coupling,
    s: &Scenario,
    deadline: Option<std::time::Instant>,
) -> Result<Trajectory, String> {
    match (engine, coupling) {
        (EngineKind::Reference, Coupling::Kinematic) => {
            let mut settings = reference_engine::kinematic::KinematicSettings::from_scenario(s);
            settings.posture = false;
            settings.deadline = deadline;
            let run = reference_engine::kinematic::run(s, &settings, &mut |_| {})
                .map_err(|e| e.to_string())?;
            Ok(run.trajectory())
        }
        (EngineKind::Reference, Coupling::Dynamic) => {
            let mut opts = reference_engine::dynamic::DynamicOptions::from_scenario(s);
            opts.deadline = deadline;
            reference_engine::dynamic::simulate(s, &opts)
                .map(|run| run.trajectory)
                .map_err(|e| e.to_string())
        }
        (EngineKind::Rapier, coupling) => {
            let mut opts = rapier_engine::RapierOptions::for_coupling(coupling);
            opts.posture = false;
            opts.check_sizes(s).map_err(|e| e.to_string())?;
            rapier_engine::run_within(s, &opts, deadline)
                .map(|run| run.trajectory)
                .map_err(|e| e.to_string())
        }
    }
}
