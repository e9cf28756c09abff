//! `sandbox calibrate`: (1) the initial gap for which the left v-guide first touches at the
//! published time with the published constants, written into the scenario (kinematic coupling);
//! (2) the well-posed fit of C_p, the initial gap and the push ramp-up time (and optionally the C_d
//! sign and the initial bar speed) to every published target it can reach, written as a separate
//! calibrated scenario per coupling (never the default), with its report; optionally (3) the older
//! one-constant-at-a-time fit of the final velocity and spin-down alone.
//!
//! The objective and the searches are [`engines::calibration`]; this module prints and writes.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use engines::calibration::config::CalibrationFile;
use engines::calibration::fit::{self, Report, Settings, Sts49Problem};
use engines::calibration::objective::{Misfit, Objective};
use engines::calibration::{
    best_value, gap_for_first_contact, outcome, with_value, Fit, Outcome, CANDIDATES,
};
use report::Published;
use scenario::{Coupling, EngineKind, Scenario};
use serde_json::json;

use crate::cli;
use crate::inputs::{
    load_published, CALIBRATED_DYNAMIC, CALIBRATED_KINEMATIC, CALIBRATED_SCENARIO,
    DEFAULT_PUBLISHED, DEFAULT_SCENARIO,
};

/// The calibration file shipped with the repository.
pub const DEFAULT_CALIBRATION: &str = "assets/calibration.json";

#[derive(clap::Args, Debug, Clone)]
pub struct CalibrateArgs {
    /// Scenario file to calibrate (its `initial.gap` is rewritten in place by step 1).
    #[arg(long, default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Published results (the targets).
    #[arg(long, default_value = DEFAULT_PUBLISHED)]
    pub published: PathBuf,
    /// The objective's tolerances and penalties, the free parameters and the search settings.
    #[arg(long, default_value = DEFAULT_CALIBRATION)]
    pub config: PathBuf,
    /// Coupling to fit (default: kinematic).
    #[arg(long, value_parser = cli::coupling(), default_value = "kinematic")]
    pub coupling: Coupling,
    /// Engine to fit on (default: reference).
    #[arg(long, value_parser = cli::engine(), default_value = "reference")]
    pub engine: EngineKind,
    /// Total number of simulated cases (hypercube, polish, Jacobian, final run); default: the
    /// calibration file's `search.budget`.
    #[arg(long)]
    pub budget: Option<usize>,
    /// Free an optional parameter of the calibration file too (`c_d_sign`, `bar_speed`; repeatable).
    #[arg(long = "free", value_name = "NAME")]
    pub free: Vec<String>,
    /// Where the calibrated variant goes (default: `assets/sts49-calibrated-<coupling>.json`, its
    /// report beside it as `.fit.json`).
    #[arg(long)]
    pub calibrated: Option<PathBuf>,
    /// Directory for the fit's full report (`fit.json`) and the best run's `summary.json`
    /// (default: `out/calibrate-<coupling>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip step 1 (the gap for the published constants, written into the scenario).
    #[arg(long)]
    pub skip_gap: bool,
    /// Also run the one-constant-at-a-time fit of the final velocity and spin-down alone, written
    /// to `--one-constant-out`.
    #[arg(long)]
    pub one_constant: bool,
    /// Where the one-constant variant goes.
    #[arg(long, default_value = CALIBRATED_SCENARIO)]
    pub one_constant_out: PathBuf,
    /// Only score these scenario files on the objective (each in its own `sim.coupling`) and print
    /// the misfit term by term; no search, nothing written (repeatable).
    #[arg(long, value_name = "FILE")]
    pub score: Vec<PathBuf>,
    /// Report only; write nothing.
    #[arg(long)]
    pub dry_run: bool,
}

/// The default calibrated variant of a coupling.
pub fn calibrated_path(coupling: Coupling) -> PathBuf {
    PathBuf::from(match coupling {
        Coupling::Kinematic => CALIBRATED_KINEMATIC,
        Coupling::Dynamic => CALIBRATED_DYNAMIC,
    })
}

/// The report beside a calibrated variant: `<stem>.fit.json`.
pub fn fit_path(calibrated: &Path) -> PathBuf {
    calibrated.with_extension("fit.json")
}

/// Reads the calibration file and the objective it defines with `published`.
pub fn load_objective(path: &Path, published: &Published) -> Result<(CalibrationFile, Objective)> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading calibration file {origin}"))?;
    let file = CalibrationFile::from_json_str(&text, &origin)?;
    let objective = Objective::new(&file, published).with_context(|| origin.clone())?;
    Ok((file, objective))
}

pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    let published: Published = load_published(&args.published)?;
    let (file, objective) = load_objective(&args.config, &published)?;
    if !args.score.is_empty() {
        return score(&args, &file, &objective);
    }
    let origin = args.scenario.display().to_string();
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("reading scenario {origin}"))?;
    let params = file.parameters(&args.config.display().to_string(), &args.free)?;
    let budget = args.budget.unwrap_or(file.search.budget);
    if budget == 0 || budget > engines::calibration::config::MAX_BUDGET {
        return Err(anyhow!(
            "--budget {budget}: must be 1..={}",
            engines::calibration::config::MAX_BUDGET
        ));
    }

    // (1) The gap for the published constants (kinematic coupling, reference engine).
    let gap_step = !args.skip_gap && args.coupling == Coupling::Kinematic;
    let mut text_gap = text.clone();
    let mut gap = None;
    if gap_step {
        let t_target = published.number("left v-guide first contact time")?;
        let g = gap_for_first_contact(&text, &origin, t_target)?;
        let (t, s_gap) = with_value(&text, "initial.gap", g, &origin)?;
        let o_gap = outcome(&s_gap, None)?;
        println!(
            "(1) gap for left v-guide contact at {t_target} s with the published constants: {g:.6} m (left first contact {:.4} s)",
            o_gap.left_first.unwrap_or(f64::NAN)
        );
        text_gap = t;
        gap = Some((g, t_target));
    }

    // (2) The fit.
    let problem = Sts49Problem {
        text: &text_gap,
        origin: &origin,
        engine: args.engine,
        coupling: args.coupling,
        params,
        objective: &objective,
    };
    println!(
        "(2) fitting {} on the {} engine, {} coupling: {budget} cases",
        problem
            .params
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        args.engine.name(),
        args.coupling.name()
    );
    let (before_summary, before) = problem
        .run(
            &problem
                .params
                .iter()
                .map(|p| {
                    scenario::get_value(&text_gap, &p.path).map(|v| v.as_f64().unwrap_or(f64::NAN))
                })
                .collect::<Result<Vec<_>, _>>()?,
            false,
        )
        .context("the input scenario itself")?;
    let _ = before_summary;
    let pb = crate::progress::bar(budget as u64, crate::progress::CASES, false);
    let started = std::time::Instant::now();
    let done = || pb.inc(1);
    let result = fit::calibrate(
        &problem,
        &Settings {
            budget,
            search: file.search.clone(),
        },
        &done,
    );
    pb.finish_and_clear();
    let (mut report, best_summary) = result?;
    report.misfit_before = Some(before);
    let wall = started.elapsed().as_secs_f64();
    print!("{}", report_text(&report, wall));

    // (3) The one-constant fit, if asked for.
    let one_constant = if args.one_constant {
        Some(one_constant_fit(&text_gap, &origin, &published)?)
    } else {
        None
    };

    if args.dry_run {
        println!("dry run: nothing written");
        return Ok(());
    }
    // Every output is complete and valid before any file is touched; the input is backed up
    // before it is replaced, and every write goes through a temporary file and a rename.
    let calibrated = fit::calibrated_text(&problem, &report)?;
    let calibrated_file = args
        .calibrated
        .clone()
        .unwrap_or_else(|| calibrated_path(args.coupling));
    Scenario::from_json_str(&calibrated, &calibrated_file.display().to_string())?;
    let mut lean = report.clone();
    lean.hypercube.clear();
    let lean_json = serde_json::to_string_pretty(&lean)? + "\n";
    let full_json = serde_json::to_string_pretty(&report)? + "\n";
    let summary_json = serde_json::to_string_pretty(&json!({
        "engine": best_summary.engine,
        "coupling": best_summary.coupling,
        "scenario": calibrated_file.display().to_string(),
        "summary": best_summary,
        "misfit": report.misfit,
    }))? + "\n";
    let text_gap_doc = match gap {
        Some((_, t_target)) => Some(scenario::set_value(
            &text_gap,
            "initial.gap.source",
            json!(format!(
                "calibrated by `sandbox calibrate` (reference engine, kinematic coupling, published constants): the gap for \
                 which the left v-guide first touches at {t_target} s (paper, Results: 'the left v-guide makes contact with \
                 the satellite at 0.8 s'); docs/model.md 'Initial state'"
            )),
        )?),
        None => None,
    };
    if let Some(t) = &text_gap_doc {
        Scenario::from_json_str(t, &origin)?;
    }
    let out_dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/calibrate-{}", args.coupling.name())));
    let out = crate::output::OutputDir::create(&out_dir)?;
    let stage = out.stage()?;
    stage.write_text("fit.json", &full_json)?;
    stage.write_text("summary.json", &summary_json)?;
    stage.commit(&[])?;
    crate::atomic::write(&calibrated_file, calibrated.as_bytes())?;
    crate::atomic::write(&fit_path(&calibrated_file), lean_json.as_bytes())?;
    println!(
        "wrote the calibrated variant to {} (report {}), the full report and the best run's summary to {}/",
        calibrated_file.display(),
        fit_path(&calibrated_file).display(),
        out_dir.display()
    );
    if let Some((text_one, _)) = &one_constant {
        crate::atomic::write(&args.one_constant_out, text_one.as_bytes())?;
        println!(
            "wrote the one-constant variant to {}",
            args.one_constant_out.display()
        );
    }
    if let (Some(t), Some((g, _))) = (text_gap_doc, gap) {
        let backup = backup_path(&args.scenario);
        crate::atomic::write(&backup, text.as_bytes())?;
        crate::atomic::write(&args.scenario, t.as_bytes())?;
        println!(
            "wrote initial.gap = {g:.6} m into {origin} (the previous file is kept as {})",
            backup.display()
        );
    }
    Ok(())
}

/// `--score`: the objective of each file, term by term.
fn score(args: &CalibrateArgs, _file: &CalibrationFile, objective: &Objective) -> Result<()> {
    for path in &args.score {
        let origin = path.display().to_string();
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading scenario {origin}"))?;
        let s = Scenario::from_json_str(&text, &origin)?;
        let problem = Sts49Problem {
            text: &text,
            origin: &origin,
            engine: args.engine,
            coupling: s.sim.coupling,
            params: vec![],
            objective,
        };
        let (_, m) = problem.run(&[], true).with_context(|| origin.clone())?;
        println!(
            "{origin} ({} engine, {} coupling): misfit {:.3}",
            args.engine.name(),
            s.sim.coupling.name(),
            m.total
        );
        print!("{}", misfit_text(&m));
    }
    Ok(())
}

/// The misfit term by term.
pub fn misfit_text(m: &Misfit) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "  {:<40} {:>10} {:>10} {:>8} {:>9} {:>9}",
        "target", "published", "ours", "sigma", "residual", "squared"
    );
    for r in &m.residuals {
        let _ = writeln!(
            t,
            "  {:<40} {:>10.4} {:>10.4} {:>8.3} {:>9.3} {:>9.3}",
            r.quantity,
            r.published,
            r.ours,
            r.sigma,
            r.residual,
            r.residual * r.residual
        );
    }
    let _ = writeln!(
        t,
        "  penalties: reach {:.3} (max e in contact {:.3} m), force {:.3} (max |F_Hn| {:.1} N), intervals {:.1} (late contact intervals left/right {}/{})",
        m.reach_penalty,
        m.max_extension_in_contact,
        m.force_penalty,
        m.max_hand_force,
        m.interval_penalty,
        m.late_intervals[0],
        m.late_intervals[1]
    );
    let _ = writeln!(t, "  total misfit {:.4}", m.total);
    t
}

/// The fit's report as text.
pub fn report_text(r: &Report, wall: f64) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} cases ({} failed) in {wall:.1} s: hypercube {} (best misfit {:.3}), polish {} x {}, Jacobian {}, final run 1",
        r.cases_run,
        r.cases_failed,
        r.budget.hypercube,
        r.hypercube_best,
        r.budget.starts,
        r.budget.polish_each,
        r.budget.jacobian
    );
    for p in &r.polishes {
        let _ = writeln!(
            t,
            "  polish: misfit {:.3} -> {:.3} in {} evaluations ({})",
            p.start_misfit, p.misfit, p.evaluations, p.stop
        );
    }
    let _ = writeln!(t, "best fit:");
    for p in &r.parameters {
        let _ = writeln!(
            t,
            "  {:<10} {:>12.6} {:<5} (was {}; range {}..{}){}",
            p.name,
            p.value,
            p.unit,
            p.before,
            p.lo,
            p.hi,
            p.sigma
                .map(|s| format!(", sigma {s:.3e}"))
                .unwrap_or_default()
        );
    }
    t.push_str(&misfit_text(&r.misfit));
    if let Some(b) = &r.misfit_before {
        let _ = writeln!(t, "the input scenario's misfit: {:.3}", b.total);
    }
    if let Some(id) = &r.identifiability {
        if let Some(e) = &id.error {
            let _ = writeln!(t, "identifiability: a Jacobian case failed ({e})");
        } else {
            let _ = writeln!(
                t,
                "identifiability (Jacobian of the residuals over {}): singular values {}",
                id.names.join(", "),
                id.inner
                    .singular_values
                    .iter()
                    .map(|s| format!("{s:.3e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            match &id.inner.correlation {
                Some(c) => {
                    let _ = writeln!(t, "  parameter correlations (J^T J)^-1:");
                    for (name, row) in id.names.iter().zip(c) {
                        let _ = writeln!(
                            t,
                            "    {name:<10} {}",
                            row.iter()
                                .map(|v| format!("{v:>7.3}"))
                                .collect::<Vec<_>>()
                                .join(" ")
                        );
                    }
                }
                None => {
                    let _ = writeln!(
                        t,
                        "  J^T J is singular: the parameters are not all identifiable"
                    );
                }
            }
        }
    }
    if let Some(i) = &r.impulse {
        let _ = writeln!(
            t,
            "final velocity and spin-down are one constraint: spin-down / velocity = mu r_s m / I_xx = {:.3} (deg/s)/(m/s) \
             predicted, published {:.3}; over {} hypercube cases {:.3} (min {:.3}, max {:.3}), correlation {:.6}{}",
            i.predicted_ratio,
            i.published_ratio,
            i.cases,
            i.ratio_mean,
            i.ratio_min,
            i.ratio_max,
            i.correlation,
            i.jacobian_row_cosine
                .map(|c| format!("; cosine of their Jacobian rows at the optimum {c:.6}"))
                .unwrap_or_default()
        );
    }
    t
}

/// The best constant of the one-constant fit, as the search over constants keeps it.
type OneConstantBest = (String, f64, f64, Outcome, f64);

/// The one-constant-at-a-time fit of the final velocity and spin-down alone: the calibrated text
/// and the fit.
fn one_constant_fit(
    text_gap: &str,
    origin: &str,
    published: &Published,
) -> Result<(String, OneConstantBest)> {
    let v_pub = published.number("satellite final X velocity")?;
    let spin_pub = published.number("satellite initial spin (roll) rate")?
        - published.number("satellite final spin (roll) rate")?;
    let mut best: Option<OneConstantBest> = None;
    println!();
    println!(
        "(3) one constant at a time, final velocity and spin-down only:\n{:<18} {:>12} {:>12} {:>14} {:>14} {:>10}",
        "constant", "published", "best value", "v_final (m/s)", "spin-down", "misfit"
    );
    for (path, eligible) in CANDIDATES {
        let Some(Fit {
            base,
            value,
            outcome: o,
            misfit: m,
        }) = best_value(text_gap, path, origin, v_pub, spin_pub)?
        else {
            let base = scenario::get_value(text_gap, path)?
                .as_f64()
                .ok_or_else(|| anyhow!("`{path}` is not a number"))?;
            println!("{path:<18} {base:>12} (every run failed)");
            continue;
        };
        println!(
            "{path:<18} {base:>12} {value:>12.4} {:>14.4} {:>14.3} {m:>10.4}{}",
            o.v_final,
            o.spin_down,
            if eligible {
                ""
            } else {
                "  (geometry: not eligible)"
            }
        );
        if eligible && best.as_ref().is_none_or(|b| m < b.4) {
            best = Some((path.to_string(), base, value, o, m));
        }
    }
    let (path, base, value, o, m) =
        best.ok_or_else(|| anyhow!("no candidate constant gave a run"))?;
    println!(
        "nearest single change: `{path}` {base} -> {value:.4} (x{:.3}): final velocity {:.4} m/s, spin-down {:.3} deg/s (misfit {m:.4})",
        value / base,
        o.v_final,
        o.spin_down
    );
    let (mut calibrated, _) = with_value(text_gap, path.as_str(), value, origin)?;
    calibrated = scenario::set_value(
        &calibrated,
        &format!("{path}.source"),
        json!(format!(
            "CALIBRATED by `sandbox calibrate --one-constant` (not the paper's value {base}): the single constant that \
             brings the satellite's final X velocity and spin-down nearest the published {v_pub} m/s and {spin_pub:.2} deg/s"
        )),
    )
    .or_else(|_| -> Result<String> { Ok(calibrated.clone()) })?;
    Scenario::from_json_str(&calibrated, origin)?;
    Ok((calibrated, (path, base, value, o, m)))
}

pub fn backup_path(scenario: &std::path::Path) -> PathBuf {
    let mut name = scenario.file_name().unwrap_or_default().to_os_string();
    name.push(".bak");
    scenario.with_file_name(name)
}

#[cfg(test)]
mod tests {
    #[test]
    fn calibrate_backup_sits_beside_the_input() {
        let p = super::backup_path(std::path::Path::new("assets/sts49.json"));
        assert_eq!(p, std::path::Path::new("assets/sts49.json.bak"));
    }
}
