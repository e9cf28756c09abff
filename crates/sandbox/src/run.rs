//! `sandbox` (default run) and `sandbox run`: run a scenario on an engine, print
//! the published comparison and write `trajectory.csv`, `torques.csv`, `summary.json`, the 3D
//! replay `replay.html` and the plots.
//!
//! An engine is one variant of [`EngineKind`]; each produces an [`engines::EngineRun`] (the
//! engine-neutral [`report::RunSeries`] plus its CSV tables), so the report, the plots and the files
//! are the same code for every engine.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result};
use engines::SimOptions;
use scenario::{Coupling, EngineKind, IntegratorKind};

use crate::cli;
use crate::inputs::{
    budget_constants, load_published, load_scenario, orbit_summary, CALIBRATED_DYNAMIC,
    CALIBRATED_KINEMATIC, CALIBRATED_SCENARIO, DEFAULT_DYNAMIC_OUT, DEFAULT_OUT, DEFAULT_PUBLISHED,
    DEFAULT_SCENARIO,
};
use crate::output::OutputDir;

#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// Scenario file (JSON).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Coupling of the astronaut to the bar (default: the scenario's `sim.coupling`).
    #[arg(long, value_parser = cli::coupling())]
    pub coupling: Option<Coupling>,
    /// Engine (default: reference).
    #[arg(long, value_parser = cli::engine(), default_value = "reference")]
    pub engine: EngineKind,
    /// Integrator (default: the scenario's `sim.integrator`).
    #[arg(long, value_parser = cli::integrator())]
    pub integrator: Option<IntegratorKind>,
    /// Relative tolerance of the adaptive integrators (sets `sim.rtol` and `sim.implicit_rtol`).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance of the adaptive integrators (sets `sim.atol` and `sim.implicit_atol`).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Largest step of the adaptive integrators and the fixed step of `ros2`, s (sets
    /// `sim.max_step`).
    #[arg(long)]
    pub max_step: Option<f64>,
    /// Fixed step of `rk4`, s (sets `sim.rk4_dt`).
    #[arg(long)]
    pub rk4_dt: Option<f64>,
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
    /// Another scenario (e.g. a calibrated variant) run the same way and shown as a further column
    /// of the published table, labelled by its file name (repeatable).
    #[arg(long = "column", value_name = "FILE")]
    pub columns: Vec<PathBuf>,
}

impl Default for RunArgs {
    fn default() -> Self {
        RunArgs {
            scenario: DEFAULT_SCENARIO.into(),
            coupling: None,
            engine: EngineKind::Reference,
            integrator: None,
            rtol: None,
            atol: None,
            max_step: None,
            rk4_dt: None,
            set: Vec::new(),
            out: DEFAULT_OUT.into(),
            published: DEFAULT_PUBLISHED.into(),
            no_plots: false,
            columns: Vec::new(),
        }
    }
}

impl RunArgs {
    /// `--set` overrides followed by the integrator settings given as their own flags (which are
    /// the same overrides of `sim.*`, validated with the scenario).
    pub fn overrides(&self) -> Vec<String> {
        let mut set = self.set.clone();
        for (path, value) in [
            ("sim.rtol", self.rtol),
            ("sim.atol", self.atol),
            ("sim.max_step", self.max_step),
            ("sim.rk4_dt", self.rk4_dt),
        ] {
            if let Some(v) = value {
                set.push(format!("{path}={v:e}"));
            }
        }
        set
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
    let mut loaded = load_scenario(&args.scenario, &args.overrides())?;
    // `--rtol` / `--atol` are the tolerances of whichever adaptive integrator runs: validated as
    // `sim.rtol` / `sim.atol` above, the same values for the Rosenbrock-W method.
    if let Some(r) = args.rtol {
        loaded.scenario.sim.implicit_rtol = r;
    }
    if let Some(a) = args.atol {
        loaded.scenario.sim.implicit_atol = a;
    }
    let published = load_published(&args.published)?;
    let s = &loaded.scenario;
    let coupling = args.coupling.unwrap_or(s.sim.coupling);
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
    let result = engines::simulate(args.engine, s, &loaded.origin, &opts, &mut progress);
    pb.finish_and_clear();
    let engine_run = result.with_context(|| {
        format!(
            "{} engine, {} coupling, {}",
            args.engine.name(),
            coupling.name(),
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
    let mut comparison = report::compare(&published, &summary, &budget_constants(s))?;
    // The paper prints eq. 4's C_d term with a sign that makes it anti-damping (the hand pulls
    // back at times): the same run with the damped sign s = -1 is the table's second column.
    let mut summary_damped = None;
    if s.hand.c_d_sign > 0.0 {
        let mut damped = s.clone();
        damped.hand.c_d_sign = -1.0;
        let second = engines::simulate(args.engine, &damped, &loaded.origin, &opts, &mut |_| {})
            .context("the same run with the damped hand-law sign (hand.c_d_sign = -1)")?;
        let mut sum = second
            .series
            .summarize()
            .context("summarising the damped run")?;
        sum.orbit = summary.orbit.clone();
        let c = report::compare(&published, &sum, &budget_constants(&damped))?;
        comparison.add_second("s = -1", &c);
        summary_damped = Some(sum);
    }

    // Further scenarios (calibrated variants) as further columns, in the same coupling.
    let mut column_summaries = Vec::new();
    for path in &args.columns {
        let col = load_scenario(path, &[])?;
        let label = path
            .file_stem()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| col.origin.clone());
        let r = engines::simulate(args.engine, &col.scenario, &col.origin, &opts, &mut |_| {})
            .with_context(|| format!("the column scenario {}", col.origin))?;
        let mut sum = r
            .series
            .summarize()
            .with_context(|| format!("summarising {}", col.origin))?;
        sum.orbit = summary.orbit.clone();
        let c = report::compare(&published, &sum, &budget_constants(&col.scenario))?;
        comparison.add_column(&label, &c);
        column_summaries.push(serde_json::json!({ "scenario": col.origin, "summary": sum }));
    }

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
    // Every file is staged and the set renamed into place at the end: a run that fails leaves the
    // previous complete outputs (docs/limits.md).
    let out = OutputDir::create(&args.out)?;
    let stage = out.stage()?;
    stage.write_text("trajectory.csv", &engine_run.trajectory_csv)?;
    if let Some(t) = &engine_run.torques_csv {
        stage.write_text("torques.csv", t)?;
    }
    let json = serde_json::json!({
        "engine": summary.engine,
        "coupling": summary.coupling,
        "scenario": loaded.origin,
        "overrides": args.set,
        "summary": summary,
        "summary_damped_hand_law": summary_damped,
        "summary_columns": column_summaries,
        "comparison": comparison,
        "samples": engine_run.trajectory.samples.len(),
        "diagnostics": engine_run.diagnostics,
    });
    stage.write_text(
        "summary.json",
        &(serde_json::to_string_pretty(&json)? + "\n"),
    )?;
    let label = format!(
        "{} engine, {} coupling ({})",
        summary.engine,
        summary.coupling,
        out.path().display()
    );
    crate::replay::write_for_run(stage.path(), &label, s, &engine_run.trajectory)?;
    if !args.no_plots {
        crate::plots_sts49::write_all(
            &engine_run.series,
            &engine_run.extra_plots,
            &published,
            stage.path(),
        )
        .with_context(|| format!("plots for {}", out.path().display()))?;
    }
    // A torques.csv of an earlier run would not belong to this one.
    stage.commit(&["torques.csv"])?;
    let _ = writeln!(text);
    let _ = writeln!(
        text,
        "wrote {}/ (trajectory.csv{}, summary.json, replay.html{})",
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
    // The paper's method first (kinematic coupling, reference engine), with the published table;
    // the calibrated variants of this coupling (`sandbox calibrate`) are further columns.
    let shipped = |names: &[&str]| -> Vec<PathBuf> {
        names
            .iter()
            .map(PathBuf::from)
            .filter(|p| p.exists())
            .collect()
    };
    run(RunArgs {
        columns: shipped(&[CALIBRATED_SCENARIO, CALIBRATED_KINEMATIC]),
        ..RunArgs::default()
    })?;
    // The two-way dynamic coupling of docs/model.md on the same scenario: what none of the published
    // work did (the body's inertia and passive stiffness act on the bar; the force the bar actually
    // receives is reported beside the commanded push).
    println!();
    run(RunArgs {
        coupling: Some(Coupling::Dynamic),
        out: DEFAULT_DYNAMIC_OUT.into(),
        columns: shipped(&[CALIBRATED_DYNAMIC]),
        ..RunArgs::default()
    })?;
    // The same scenario on rapier beside the reference: `sandbox compare`.
    println!();
    crate::compare::run(crate::compare::CompareArgs::default())
}
