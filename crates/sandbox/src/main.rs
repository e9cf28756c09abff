//! The `sandbox` binary: wiring, CLI, reports, plots and sweeps. No physics lives here.
//!
//! Each subcommand lives in its own module with its own `clap::Args` type, so the modules can grow
//! independently. With no subcommand the binary runs the STS-49 scenario from `assets/`.

use clap::{Parser, Subcommand};

mod atomic;
mod calibrate;
mod cli;
mod compare;
mod export;
mod geodesy;
mod inputs;
mod inverse_dynamics;
mod output;
mod plots;
mod plots_sts49;
mod progress;
mod recommendations;
mod replay;
mod run;
mod sweep;
mod sweep_plots;

#[derive(Parser)]
#[command(
    name = "sandbox",
    version,
    about = "EVA satellite-capture physics sandbox (STS-49) and exact geodesy"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario on one engine and coupling, writing trajectory, torques, summary and plots.
    Run(run::RunArgs),
    /// Find the initial gap for the published first-contact time and a calibrated variant.
    Calibrate(calibrate::CalibrateArgs),
    /// Run both engines on one scenario and compare them.
    Compare(compare::CompareArgs),
    /// Write the 3D browser replay (`replay.html`) of a run directory, or of two overlaid.
    Replay(replay::ReplayArgs),
    /// Export the astronaut model (or the whole capture scene) to other formats.
    Export(export::ExportArgs),
    /// Joint torques for a recorded motion (CSV).
    InverseDynamics(inverse_dynamics::InverseDynamicsArgs),
    /// ECEF <-> geodetic conversion on CSV streams.
    Geodesy(geodesy::GeodesyArgs),
    /// Run a parameter study (grid or Latin hypercube) in parallel, resumable.
    Sweep(sweep::SweepArgs),
    /// Join the result files of sharded sweeps.
    Merge(sweep::MergeArgs),
    /// Normalised sensitivity of the outcomes to each scalar parameter.
    Sensitivity(sweep::SensitivityArgs),
    /// The paper's recommendations, each as a measured effect.
    Recommendations(recommendations::RecommendationsArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        None => run::default_run(),
        Some(Command::Run(a)) => run::run(a),
        Some(Command::Calibrate(a)) => calibrate::calibrate(a),
        Some(Command::Compare(a)) => compare::run(a),
        Some(Command::Export(a)) => export::run(a),
        Some(Command::Replay(a)) => replay::run(a),
        Some(Command::InverseDynamics(a)) => inverse_dynamics::run(a),
        Some(Command::Geodesy(a)) => geodesy::run(a),
        Some(Command::Sweep(a)) => sweep::run(a),
        Some(Command::Merge(a)) => sweep::merge(a),
        Some(Command::Sensitivity(a)) => sweep::sensitivity(a),
        Some(Command::Recommendations(a)) => recommendations::run(a),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        std::process::exit(1);
    }
}
