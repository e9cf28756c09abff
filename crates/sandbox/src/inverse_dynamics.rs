//! `sandbox inverse-dynamics`: joint torques for a recorded motion (motion CSV in degrees, or a
//! trajectory CSV written by `sandbox run`), with the peak torque per dof against the strength band.
use anyhow::{Context, Result};
use inverse_dynamics::{
    motion_from_trajectory_csv, parse_motion_csv, peaks, InverseDynamics, Mode, StrengthLimits,
};
use std::io::Write;

#[derive(clap::Args)]
pub struct InverseDynamicsArgs {
    /// Motion CSV: `t` then the 31 joint angles in degrees in the scenario's coordinate order
    /// (`l_ankle.roll` ... `r_wrist.pitch`), optionally `qd.*` (deg/s) and `qdd.*` (deg/s^2); or a
    /// trajectory CSV from `sandbox run` (radians, with the hand forces applied to the palms).
    #[arg(long)]
    motion: std::path::PathBuf,
    /// Plain RNEA of the tree rooted at the left ankle: no loop closure, no external loads.
    #[arg(long)]
    open_tree: bool,
    /// Write the torque CSV here instead of standard output.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Scenario file.
    #[arg(long, default_value = "assets/sts49.json")]
    scenario: std::path::PathBuf,
}

pub fn run(args: InverseDynamicsArgs) -> Result<()> {
    let origin = args.scenario.display().to_string();
    let text =
        std::fs::read_to_string(&args.scenario).with_context(|| format!("reading {origin}"))?;
    let scn = scenario::Scenario::from_json_str(&text, &origin)?;
    let path = args.motion.display().to_string();
    let text = std::fs::read_to_string(&args.motion).with_context(|| format!("reading {path}"))?;
    let first = text
        .lines()
        .find(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let motion = if first.split(',').nth(1).map(str::trim) == Some("bar.x") {
        motion_from_trajectory_csv(&text).with_context(|| format!("reading trajectory {path}"))?
    } else {
        parse_motion_csv(&text, &scn.astronaut.dof_names())
            .with_context(|| format!("reading motion {path}"))?
    };
    let mode = if args.open_tree {
        Mode::OpenTree
    } else {
        Mode::Clamped
    };
    let mut id = InverseDynamics::new(&scn, astronaut::BallJoints::EulerChain)?;
    let history = id.run(&motion, mode)?;
    let mut csv = Vec::new();
    history.write_csv(&mut csv)?;
    match &args.out {
        Some(p) => crate::atomic::write(p, &csv)?,
        None => std::io::stdout()
            .write_all(&csv)
            .context("writing to stdout")?,
    }
    let limits = StrengthLimits::paper();
    let mut err = std::io::stderr().lock();
    writeln!(
        err,
        "inverse dynamics ({}): {} samples, {} to {} s",
        if args.open_tree {
            "open tree, no loads"
        } else {
            "both boots clamped, palm loads, loop by min sum tau^2/k"
        },
        motion.t.len(),
        motion.t.first().copied().unwrap_or(0.0),
        motion.t.last().copied().unwrap_or(0.0)
    )?;
    writeln!(
        err,
        "{:<18} {:>11} {:>8} {:>14}",
        "dof", "peak N m", "at s", "of 100 N m"
    )?;
    for p in peaks(&history, &limits) {
        writeln!(
            err,
            "{:<18} {:>11.3} {:>8.3} {:>13.1}%",
            p.dof,
            p.torque,
            p.t,
            100.0 * p.fraction_of_low_limit
        )?;
    }
    let worst = peaks(&history, &limits)
        .into_iter()
        .map(|p| p.torque.abs())
        .fold(0.0, f64::max);
    writeln!(
        err,
        "largest |torque| {worst:.3} N m: {} the paper's {}-{} N m strength band",
        if worst < limits.low {
            "well within"
        } else if worst < limits.high {
            "inside"
        } else {
            "ABOVE"
        },
        limits.low,
        limits.high
    )?;
    if let Some(p) = &args.out {
        writeln!(err, "wrote {}", p.display())?;
    }
    Ok(())
}
