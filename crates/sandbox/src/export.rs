//! `sandbox export`: the astronaut model, or the whole capture scene, in other formats (MJCF for
//! MuJoCo).
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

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
    out: Option<PathBuf>,
    /// Scenario file.
    #[arg(long, default_value = "assets/sts49.json")]
    scenario: PathBuf,
    /// The whole capture scene (astronaut with stops, springs and dampers, free satellite and bar,
    /// ring, v-guides, welds, keyframe of the initial state); also writes the coordinate map
    /// `FILE.joints.json` beside `--out FILE` (required).
    #[arg(long)]
    scene: bool,
}

/// `scene.xml` -> `scene.joints.json`.
pub fn joint_map_path(xml: &Path) -> PathBuf {
    xml.with_extension("joints.json")
}

pub fn run(args: ExportArgs) -> Result<()> {
    let origin = args.scenario.display().to_string();
    let text =
        std::fs::read_to_string(&args.scenario).with_context(|| format!("reading {origin}"))?;
    let scn = scenario::Scenario::from_json_str(&text, &origin)?;
    let a = astronaut::Astronaut::from_scenario(&scn, astronaut::BallJoints::Quaternion, false)
        .context("building the astronaut model")?;
    let (text, map) = match args.format {
        ExportFormat::Mjcf if args.scene => {
            let init = reference_engine::dynamic::initial_configuration(&scn)
                .context("assembling the initial state of the dynamic coupling")?;
            let state = astronaut::SceneState {
                angles: init.angles,
                bar_position: init.bar_position,
                bar_velocity: init.bar_velocity,
                satellite_position: init.satellite_position,
                satellite_velocity: init.satellite_velocity,
                satellite_omega_body: init.satellite_omega_body,
            };
            let scene = astronaut::scene_mjcf(&scn, &a, &state)?;
            (scene.xml, Some(scene.joint_map))
        }
        ExportFormat::Mjcf => (astronaut::astronaut_mjcf(&a)?, None),
    };
    match (args.out, map) {
        (Some(path), map) => {
            crate::atomic::write(&path, text.as_bytes())?;
            eprintln!("wrote {}", path.display());
            if let Some(map) = map {
                let map_path = joint_map_path(&path);
                crate::atomic::write(&map_path, map.as_bytes())?;
                eprintln!("wrote {}", map_path.display());
            }
        }
        (None, Some(_)) => bail!(
            "`export mjcf --scene` writes the scene and its coordinate map: give `--out FILE.xml`"
        ),
        (None, None) => std::io::stdout()
            .write_all(text.as_bytes())
            .context("writing to stdout")?,
    }
    Ok(())
}
