//! `sandbox` (default run), `sandbox run` and `sandbox calibrate`: run a scenario on an engine, print
//! the published comparison and write `trajectory.csv`, `torques.csv`, `summary.json` and the plots.
//!
//! An engine is one variant of [`EngineKind`]; each produces an [`EngineRun`] (the engine-neutral
//! [`report::RunSeries`] plus its CSV tables), so the report, the plots and the files are the same
//! code for every engine.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use report::{BudgetConstants, Published, RunSeries};
use scenario::{Coupling, Scenario};

use crate::output::OutputDir;

/// Default scenario file.
pub const DEFAULT_SCENARIO: &str = "assets/sts49.json";
/// Published results shipped with the repository.
pub const DEFAULT_PUBLISHED: &str = "assets/published.json";
/// Default output directory.
pub const DEFAULT_OUT: &str = "out/sts49";
/// Output directory of the default run's dynamic-coupling part.
pub const DEFAULT_DYNAMIC_OUT: &str = "out/sts49-dynamic";
/// The calibrated variant written by `sandbox calibrate`.
pub const CALIBRATED_SCENARIO: &str = "assets/sts49-calibrated.json";

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EngineKind {
    /// Our reduced-coordinate reference solver.
    Reference,
    /// rapier3d-f64 0.36 (crates/rapier-engine).
    Rapier,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CouplingArg {
    /// The paper's method: bar and satellite under contact and hand forces, posture by IK.
    Kinematic,
    /// Two-way: the astronaut as a dynamic body with loop closures.
    Dynamic,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Adaptive Dormand-Prince 5(4) (`sim.rtol`, `sim.atol`, `sim.max_step`).
    Adaptive,
    /// Fixed-step RK4 (`sim.rk4_dt`).
    Rk4,
}

#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Scenario file (JSON).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Coupling of the astronaut to the bar (default: the scenario's `sim.coupling`).
    #[arg(long, value_enum)]
    pub coupling: Option<CouplingArg>,
    /// Engine (default: reference).
    #[arg(long, value_enum, default_value = "reference")]
    pub engine: EngineKind,
    /// Integrator (default: the scenario's `sim.integrator`).
    #[arg(long, value_enum)]
    pub integrator: Option<IntegratorArg>,
    /// Override a scenario value, e.g. `--set contact.k_normal=2000` (repeatable).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Output directory.
    #[arg(long, default_value = DEFAULT_OUT)]
    pub out: PathBuf,
    /// Published results to compare with.
    #[arg(long, default_value = DEFAULT_PUBLISHED)]
    pub published: PathBuf,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

impl Default for RunArgs {
    fn default() -> Self {
        RunArgs {
            scenario: DEFAULT_SCENARIO.into(),
            coupling: None,
            engine: EngineKind::Reference,
            integrator: None,
            set: Vec::new(),
            out: DEFAULT_OUT.into(),
            published: DEFAULT_PUBLISHED.into(),
            no_plots: false,
        }
    }
}

#[derive(clap::Args, Debug, Clone)]
pub struct CalibrateArgs {
    /// Scenario file to calibrate (its `initial.gap` is rewritten in place).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Where the calibrated variant goes.
    #[arg(long, default_value = CALIBRATED_SCENARIO)]
    pub calibrated: PathBuf,
    /// Published results (the 0.8 s target, the satellite numbers).
    #[arg(long, default_value = DEFAULT_PUBLISHED)]
    pub published: PathBuf,
    /// Report only; write nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// A scenario loaded from a file with overrides applied, and the edited text.
pub struct Loaded {
    pub scenario: Scenario,
    pub origin: String,
}

/// Splits `PATH=VALUE`.
fn parse_set(s: &str) -> Result<(String, String)> {
    match s.split_once('=') {
        Some((p, v)) if !p.trim().is_empty() => Ok((p.trim().to_string(), v.to_string())),
        _ => bail!("`--set {s}`: expected PATH=VALUE, e.g. `--set contact.k_normal=2000`"),
    }
}

/// Reads, overrides and validates a scenario file.
pub fn load_scenario(path: &Path, sets: &[String]) -> Result<Loaded> {
    let origin = path.display().to_string();
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading scenario {origin}"))?;
    let overrides = sets
        .iter()
        .map(|s| parse_set(s))
        .collect::<Result<Vec<_>>>()?;
    let text = if overrides.is_empty() {
        text
    } else {
        scenario::apply_overrides(&text, &overrides)?
    };
    let scenario = Scenario::from_json_str(&text, &origin)?;
    Ok(Loaded { scenario, origin })
}

/// Reads the published results.
pub fn load_published(path: &Path) -> Result<Published> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading published results {}", path.display()))?;
    Published::from_json(&text).with_context(|| path.display().to_string())
}

/// The momentum-budget constants from the scenario.
pub fn budget_constants(s: &Scenario) -> BudgetConstants {
    BudgetConstants {
        satellite_mass: s.satellite.mass,
        satellite_ixx: s.satellite.inertia[(0, 0)],
        mu: s.contact.mu,
        ring_radius: s.satellite.ring.radius,
        c_p: s.hand.c_p,
        reach: s.hand.reach,
    }
}

/// The orbiter's geodetic position (WGS84) from the scenario's ECEF `orbit` block, if it has one.
pub fn orbit_summary(s: &Scenario) -> Option<report::OrbitSummary> {
    let o = s.orbit?;
    let g = geodetic::to_geodetic(
        &geodetic::Ellipsoid::WGS84,
        geodetic::Ecef {
            x: o.ecef.x,
            y: o.ecef.y,
            z: o.ecef.z,
        },
    );
    Some(report::OrbitSummary {
        lat_deg: g.lat.to_degrees(),
        lon_deg: g.lon.to_degrees(),
        height: g.h,
    })
}

/// What an engine hands back.
pub struct EngineRun {
    pub series: RunSeries,
    /// The recorded trajectory and its `trajectory.csv` text.
    pub trajectory: task_physics::Trajectory,
    pub trajectory_csv: String,
    /// `torques.csv` text, when the inverse-dynamics pass ran.
    pub torques_csv: Option<String>,
    /// Extra per-run facts for summary.json (integrator counters, IK statistics, ...).
    pub diagnostics: serde_json::Value,
    /// Series for the plots beyond the summary's (friction, radial, tangential hand forces).
    pub extra_plots: crate::plots_sts49::ExtraSeries,
}

/// Options common to every engine.
#[derive(Clone, Copy, Debug)]
pub struct SimOptions {
    pub coupling: Coupling,
    pub integrator: Option<IntegratorArg>,
    pub posture: bool,
    pub stop_at: Option<f64>,
}

impl EngineKind {
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Reference => "reference",
            EngineKind::Rapier => "rapier",
        }
    }

    /// Runs the scenario on this engine.
    pub fn simulate(
        self,
        s: &Scenario,
        origin: &str,
        opts: &SimOptions,
        progress: &mut dyn FnMut(f64),
    ) -> Result<EngineRun> {
        match self {
            EngineKind::Reference => crate::reference::simulate(s, origin, opts, progress),
            EngineKind::Rapier => crate::rapier::simulate(s, origin, opts, progress),
        }
    }
}

/// Writes to stdout; a closed pipe (`sandbox | head`) is not an error.
fn emit(text: &str) -> Result<()> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

/// Runs, reports and writes everything for one configuration.
pub fn run(args: RunArgs) -> Result<()> {
    let loaded = load_scenario(&args.scenario, &args.set)?;
    let published = load_published(&args.published)?;
    let s = &loaded.scenario;
    let coupling = match args.coupling {
        Some(CouplingArg::Kinematic) => Coupling::Kinematic,
        Some(CouplingArg::Dynamic) => Coupling::Dynamic,
        None => s.sim.coupling,
    };
    let opts = SimOptions {
        coupling,
        integrator: args.integrator,
        posture: true,
        stop_at: None,
    };
    // One step per hundredth of a simulated second.
    let steps = (s.sim.duration * 100.0).round().max(1.0) as u64;
    let pb = crate::progress::bar(steps, crate::progress::SIMULATION, false);
    let duration = s.sim.duration;
    let mut progress = |t: f64| {
        pb.set_position((t * 100.0).round() as u64);
        pb.set_message(format!("t = {t:.2} / {duration:.2} s"));
    };
    let started = std::time::Instant::now();
    let result = args
        .engine
        .simulate(s, &loaded.origin, &opts, &mut progress);
    pb.finish_and_clear();
    let engine_run = result.with_context(|| {
        format!(
            "{} engine, {} coupling, {}",
            args.engine.name(),
            match coupling {
                Coupling::Kinematic => "kinematic",
                Coupling::Dynamic => "dynamic",
            },
            loaded.origin
        )
    })?;
    let elapsed = started.elapsed().as_secs_f64();
    let mut text = String::new();

    let mut summary = engine_run
        .series
        .summarize()
        .context("summarising the run")?;
    summary.orbit = orbit_summary(s);
    let comparison = report::compare(&published, &summary, &budget_constants(s))?;

    let _ =
        writeln!(text,
        "STS-49 capture: {} engine, {} coupling, scenario {} ({:.2} s simulated in {:.3} s wall)",
        summary.engine, summary.coupling, loaded.origin, summary.duration, elapsed
    );
    let _ = writeln!(text);
    text.push_str(&comparison.to_text());
    if let Some(o) = &summary.orbit {
        let _ = writeln!(text);
        let _ = writeln!(
            text,
            "orbiter (scenario `orbit`, WGS84): lat {:.4} deg, lon {:.4} deg, h {:.1} km",
            o.lat_deg,
            o.lon_deg,
            o.height / 1000.0
        );
    }
    let _ = writeln!(text);
    let _ = writeln!(text,
        "momentum budget (N): published velocity implies {:.1}, spin-down implies {:.1}, 0.12 m/s^2 needs {:.0}; \
         hand push available C_p (R - e0) = {:.1}; ours: mean normal force {:.1}",
        comparison.budget.implied_by_velocity,
        comparison.budget.implied_by_spin_down,
        comparison.budget.implied_by_acceleration,
        comparison.budget.hand_push_available,
        comparison.budget.ours_mean_normal
    );

    if coupling == Coupling::Dynamic {
        // In the dynamic coupling the push is realised through the body (J_palm^T F_H), so the
        // bar receives the palm welds' constraint force, not F_H: say how much of it arrives.
        let samples = &engine_run.trajectory.samples;
        let n = samples.len().max(1) as f64;
        let commanded: f64 = samples.iter().map(|p| p.hand.f_n).sum::<f64>() / n;
        // The engine's own received-force series (the plots use the same one).
        let received_series = &engine_run.extra_plots.hand_received_normal;
        let received: f64 =
            received_series.iter().sum::<f64>() / received_series.len().max(1) as f64;
        let _ = writeln!(
            text,
            "hand force (dynamic coupling): mean commanded F_Hn {commanded:.2} N, mean force the bar \
             receives along the push {received:.2} N (the rest moves the astronaut's own body)"
        );
    }
    emit(&text)?;
    text.clear();
    let out = OutputDir::create(&args.out)?;
    out.write_text("trajectory.csv", &engine_run.trajectory_csv)?;
    if let Some(t) = &engine_run.torques_csv {
        out.write_text("torques.csv", t)?;
    }
    let json = serde_json::json!({
        "engine": summary.engine,
        "coupling": summary.coupling,
        "scenario": loaded.origin,
        "overrides": args.set,
        "summary": summary,
        "comparison": comparison,
        "samples": engine_run.trajectory.samples.len(),
        "diagnostics": engine_run.diagnostics,
    });
    out.write_text(
        "summary.json",
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    if !args.no_plots {
        crate::plots_sts49::write_all(&engine_run.series, &engine_run.extra_plots, out.path())?;
    }
    let _ = writeln!(text);
    let _ = writeln!(
        text,
        "wrote {}/ (trajectory.csv{}, summary.json{})",
        out.path().display(),
        if engine_run.torques_csv.is_some() {
            ", torques.csv"
        } else {
            ""
        },
        if args.no_plots {
            ""
        } else {
            ", plots as SVG and PNG"
        }
    );
    emit(&text)
}

/// `cargo run --release -p sandbox` with no arguments.
pub fn default_run() -> Result<()> {
    // The paper's method first (kinematic coupling, reference engine), with the published table.
    run(RunArgs::default())?;
    // The two-way dynamic coupling of docs/model.md ("Two couplings") on the same scenario: what
    // none of the published
    // work did (the body's inertia and passive stiffness act on the bar; the force the bar actually
    // receives is reported beside the commanded push).
    println!();
    run(RunArgs {
        coupling: Some(CouplingArg::Dynamic),
        out: DEFAULT_DYNAMIC_OUT.into(),
        ..RunArgs::default()
    })?;
    // The same scenario on rapier beside the reference (issue 5): `sandbox compare`.
    println!();
    crate::compare::run(crate::compare::CompareArgs::default())
}

pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    crate::calibrate::calibrate(args)
}
