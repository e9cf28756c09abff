//! `sandbox replay DIR [DIR2]`: the 3D browser replay (`replay.html`) of one run directory, or of
//! two overlaid; `sandbox run` writes the same page beside its files ([`write_for_run`]).
//!
//! A run directory holds `trajectory.csv` and `summary.json`; the summary names the scenario file
//! and the `--set` overrides of the run, which give the drawn geometry and the astronaut's
//! kinematics.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use scenario::Scenario;
use task_physics::Trajectory;

use crate::inputs::load_scenario;

/// File name of the replay page.
pub const REPLAY_FILE: &str = "replay.html";

#[derive(clap::Args, Debug, Clone)]
pub struct ReplayArgs {
    /// Run directory (holding `trajectory.csv` and `summary.json`).
    pub dir: PathBuf,
    /// A second run directory, overlaid on the first (drawn tinted).
    pub dir2: Option<PathBuf>,
    /// Where to write the page (default: `DIR/replay.html`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Scenario file of the runs, instead of the one their `summary.json` names (its overrides
    /// still apply).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
}

/// One run directory read back.
struct RunDir {
    label: String,
    scenario: Scenario,
    trajectory: Trajectory,
}

fn read_run(dir: &Path, scenario_path: Option<&Path>) -> Result<RunDir> {
    let summary_path = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path)
        .with_context(|| format!("reading {}", summary_path.display()))?;
    let summary: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not JSON", summary_path.display()))?;
    let field = |name: &str| -> Result<String> {
        summary[name].as_str().map(String::from).ok_or_else(|| {
            anyhow!(
                "{}: `{name}` is missing or not a string",
                summary_path.display()
            )
        })
    };
    let scenario_file = match scenario_path {
        Some(p) => p.to_path_buf(),
        None => PathBuf::from(field("scenario")?),
    };
    let overrides: Vec<String> = match &summary["overrides"] {
        serde_json::Value::Null => Vec::new(),
        serde_json::Value::Array(a) => a
            .iter()
            .map(|v| {
                v.as_str().map(String::from).ok_or_else(|| {
                    anyhow!(
                        "{}: `overrides` holds a non-string entry",
                        summary_path.display()
                    )
                })
            })
            .collect::<Result<_>>()?,
        _ => {
            return Err(anyhow!(
                "{}: `overrides` is not a list",
                summary_path.display()
            ))
        }
    };
    let loaded = load_scenario(&scenario_file, &overrides)
        .with_context(|| format!("the scenario of {}", summary_path.display()))?;
    let traj_path = dir.join("trajectory.csv");
    let csv = std::fs::read_to_string(&traj_path)
        .with_context(|| format!("reading {}", traj_path.display()))?;
    let trajectory =
        Trajectory::read_csv(&csv).with_context(|| format!("{}", traj_path.display()))?;
    let label = format!(
        "{} engine, {} coupling ({})",
        field("engine")?,
        field("coupling")?,
        dir.display()
    );
    Ok(RunDir {
        label,
        scenario: loaded.scenario,
        trajectory,
    })
}

pub fn run(args: ReplayArgs) -> Result<()> {
    let mut dirs = vec![read_run(&args.dir, args.scenario.as_deref())?];
    if let Some(d2) = &args.dir2 {
        dirs.push(read_run(d2, args.scenario.as_deref())?);
    }
    let inputs: Vec<replay::RunInput<'_>> = dirs
        .iter()
        .map(|d| replay::RunInput {
            label: &d.label,
            scenario: &d.scenario,
            trajectory: &d.trajectory,
        })
        .collect();
    let html = replay::replay_html(&inputs)?;
    let target = args.out.unwrap_or_else(|| args.dir.join(REPLAY_FILE));
    crate::atomic::write(&target, html.as_bytes())?;
    println!(
        "wrote {} ({} run{}, {:.0} kB): open it in a browser",
        target.display(),
        dirs.len(),
        if dirs.len() > 1 { "s overlaid" } else { "" },
        html.len() as f64 / 1e3
    );
    Ok(())
}

/// The replay page of a run just made, written into `dir` (the run's staging directory).
pub fn write_for_run(
    dir: &Path,
    label: &str,
    scenario: &Scenario,
    trajectory: &Trajectory,
) -> Result<PathBuf> {
    let html = replay::replay_html(&[replay::RunInput {
        label,
        scenario,
        trajectory,
    }])
    .context("writing the replay page")?;
    write_page(dir, &html)
}

/// The replay page of two runs of one scenario (for example both engines), written into `dir`.
pub fn write_overlay(
    dir: &Path,
    runs: [(&str, &Trajectory); 2],
    scenario: &Scenario,
) -> Result<PathBuf> {
    let inputs = runs.map(|(label, trajectory)| replay::RunInput {
        label,
        scenario,
        trajectory,
    });
    let html = replay::replay_html(&inputs).context("writing the replay page")?;
    write_page(dir, &html)
}

fn write_page(dir: &Path, html: &str) -> Result<PathBuf> {
    let path = dir.join(REPLAY_FILE);
    crate::atomic::write(&path, html.as_bytes())?;
    Ok(path)
}
