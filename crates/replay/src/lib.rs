#![doc = include_str!("../README.md")]

pub mod frames;
pub mod scene;

use std::fmt::Write as _;

use scenario::Scenario;
use task_physics::Trajectory;
use thiserror::Error;

pub use frames::{kept_indices, moving_body_names, RunFrames, MAX_FRAMES};
pub use scene::{BodyVisual, Role, Shape};

/// The page template; `/*@DATA@*/` and `/*@RENDERER@*/` are replaced.
const TEMPLATE: &str = include_str!("../renderer/replay.html");
/// The WebGL renderer and player (our own, see the crate's README).
const RENDERER: &str = include_str!("../renderer/replay.js");

/// Why a replay could not be written.
#[derive(Debug, Error)]
pub enum ReplayError {
    /// No run was given.
    #[error("replay: no run to show")]
    NoRuns,
    /// More runs than the page overlays.
    #[error("replay: {0} runs given, at most 2 are overlaid")]
    TooManyRuns(usize),
    /// A trajectory without samples.
    #[error("replay of `{label}`: the trajectory has no samples")]
    Empty {
        /// The run's label.
        label: String,
    },
    /// The trajectory's joint names are not the scenario's.
    #[error(
        "replay of `{label}`: trajectory joints `{found}` are not the scenario's `{expected}`"
    )]
    DofNames {
        /// The run's label.
        label: String,
        /// The scenario's coordinate names.
        expected: String,
        /// The trajectory's.
        found: String,
    },
    /// A NaN or infinity in a recorded value.
    #[error("replay of `{label}`: non-finite {what} at t = {t} s")]
    NonFinite {
        /// The run's label.
        label: String,
        /// Sample time, s.
        t: f64,
        /// Which values.
        what: String,
    },
    /// The astronaut model could not be built.
    #[error(transparent)]
    Astronaut(#[from] astronaut::AstronautError),
    /// A body of the model is missing.
    #[error(transparent)]
    Model(#[from] multibody::ModelError),
}

/// One run to show: its label, the scenario it ran (for the astronaut's kinematics) and its trajectory.
#[derive(Clone, Copy, Debug)]
pub struct RunInput<'a> {
    /// Label shown in the overlay (engine, coupling, directory).
    pub label: &'a str,
    /// The scenario of the run.
    pub scenario: &'a Scenario,
    /// The recorded trajectory.
    pub trajectory: &'a Trajectory,
}

/// The scene's static description (bodies and their shapes) as drawn for `scn`.
pub fn scene_bodies(scn: &Scenario) -> Result<Vec<BodyVisual>, ReplayError> {
    let (right_ankle, foot) = frames::right_foot_at_start(scn)?;
    let mut bodies = scene::astronaut_visuals(scn);
    bodies.push(BodyVisual {
        name: "r_foot".into(),
        role: Role::Astronaut,
        shapes: scene::foot_shapes(foot.mass, &foot.com, foot.i_long),
        colors: vec![[0.55, 0.55, 0.6]],
    });
    bodies.push(scene::bar_visual(scn));
    bodies.push(scene::satellite_visual(scn));
    bodies.push(scene::restraint_visual(&right_ankle, Some(foot)));
    Ok(bodies)
}

/// Arrow scale, m per N: `1 m = N newtons` with N on the 1-2-5 series, the largest recorded force
/// drawn at most 1.5 m long.
pub fn force_scale(max_force: f64) -> f64 {
    let mut n = 1.0;
    // Bounded: 40 steps of the 1-2-5 series reach 1e13 N.
    for k in 0..40 {
        if max_force / n <= 1.5 {
            break;
        }
        n *= [2.0, 2.5, 2.0][k % 3];
    }
    1.0 / n
}

/// The self-contained replay page of one run, or of two runs overlaid (the first run's scenario
/// gives the drawn geometry; each run's own scenario gives its astronaut's kinematics).
pub fn replay_html(runs: &[RunInput<'_>]) -> Result<String, ReplayError> {
    let first = runs.first().ok_or(ReplayError::NoRuns)?;
    if runs.len() > 2 {
        return Err(ReplayError::TooManyRuns(runs.len()));
    }
    let bodies = scene_bodies(first.scenario)?;
    let mut run_json = Vec::new();
    let mut max_force: f64 = 0.0;
    for r in runs {
        let f = frames::run_frames(r.label, r.scenario, r.trajectory)?;
        for s in &r.trajectory.samples {
            let h = &s.hand;
            for v in [
                s.contact[0].force,
                s.contact[1].force,
                h.push * 0.5 + h.left,
                h.push * 0.5 + h.right,
            ] {
                if v.norm().is_finite() {
                    max_force = max_force.max(v.norm());
                }
            }
        }
        run_json.push(f.json);
    }
    let scale = force_scale(max_force);
    let moving = moving_body_names(first.scenario);
    // Plain structs of strings and numbers: serialising them cannot fail.
    let bodies_json = serde_json::to_string(&bodies).expect("bodies serialise");
    let moving_json = serde_json::to_string(&moving).expect("names serialise");
    let mut data = String::new();
    let _ = write!(
        data,
        "{{\"format\":1,\"force_scale\":{scale},\"newtons_per_metre\":{},\"bodies\":{bodies_json},\"moving\":{moving_json},\"arrows\":[\"contact left\",\"contact right\",\"hand left\",\"hand right\"],\"runs\":[{}]}}",
        (1.0 / scale).round(),
        run_json.join(",")
    );
    // Inside a <script> element only `</` can end it early.
    let data = data.replace("</", "<\\/");
    Ok(TEMPLATE
        .replace("/*@RENDERER@*/", RENDERER)
        .replace("/*@DATA@*/", &data))
}

#[cfg(test)]
mod tests;
