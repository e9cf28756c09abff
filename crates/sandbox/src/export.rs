//! `sandbox export`: the astronaut model in other formats (MJCF for MuJoCo).
use anyhow::{Context, Result};
use std::io::Write;

/// Export formats.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum ExportFormat {
    /// MuJoCo MJCF: ball joints as three hinges in roll-yaw-pitch order, keyframe `initial`.
    Mjcf,
}

#[derive(clap::Args)]
pub struct ExportArgs {
    /// Output format.
    #[arg(value_enum)]
    format: ExportFormat,
    /// Write to this file instead of standard output.
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Scenario file.
    #[arg(long, default_value = "assets/sts49.json")]
    scenario: std::path::PathBuf,
}

pub fn run(args: ExportArgs) -> Result<()> {
    let origin = args.scenario.display().to_string();
    let text =
        std::fs::read_to_string(&args.scenario).with_context(|| format!("reading {origin}"))?;
    let scn = scenario::Scenario::from_json_str(&text, &origin)?;
    let text = match args.format {
        ExportFormat::Mjcf => {
            let a =
                astronaut::Astronaut::from_scenario(&scn, astronaut::BallJoints::Quaternion, false)
                    .context("building the astronaut model")?;
            astronaut::astronaut_mjcf(&a)?
        }
    };
    match args.out {
        Some(path) => {
            crate::atomic::write(&path, text.as_bytes())?;
            eprintln!("wrote {}", path.display());
        }
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .context("writing to stdout")?,
    }
    Ok(())
}
