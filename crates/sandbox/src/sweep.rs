//! `sandbox sweep / merge / sensitivity`: parameter studies on the real engines, resumable and
//! shardable, with tables and plots. The machinery is the `studies` crate and the case runner is
//! `engines::CaseSetup`; this module does the files, the terminal and the wiring.

use std::fs::{self, OpenOptions};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rayon::prelude::*;
use studies::fingerprint::Fingerprint;
use studies::results::{self, ParsedResults};
use studies::{sensitivity as sens, table, CaptureParams, CaseRecord, CaseSpec, Shard, Study};

use engines::CaseSetup;
use scenario::{Coupling, EngineKind};

use crate::sweep_plots;
use crate::{atomic, progress};

#[derive(clap::Args)]
pub struct SweepArgs {
    /// Study file (JSON), e.g. assets/studies/compliance.json.
    pub study: PathBuf,
    /// Output directory [default: out/studies/ followed by the study's name].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard I of N (0-based, e.g. `--shard $SLURM_ARRAY_TASK_ID/8`); join with `sandbox merge`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar even on a terminal.
    #[arg(long)]
    pub quiet: bool,
    /// How many best cases to list in best.txt.
    #[arg(long, default_value_t = 10)]
    pub top: usize,
    /// Wall-clock budget of one case in seconds, instead of the study's `case_timeout`: a case
    /// past it is recorded as failed and the sweep goes on.
    #[arg(long, value_name = "SECONDS")]
    pub case_timeout: Option<f64>,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// Shard result files to join.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The study the shards ran: checks every record against it, reports missing cases and writes
    /// the tables and plots.
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// Output directory for the merged results.jsonl (and tables, plots).
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, default_value_t = 10)]
    pub top: usize,
}

#[derive(clap::Args)]
pub struct SensitivityArgs {
    /// Scenario file.
    #[arg(long, default_value = "assets/sts49.json")]
    pub scenario: PathBuf,
    /// Engine: reference or rapier.
    #[arg(long, default_value = "reference")]
    pub engine: String,
    /// Coupling: kinematic or dynamic.
    #[arg(long, default_value = "kinematic")]
    pub coupling: String,
    /// Relative central-difference step (h = step * |p0|).
    #[arg(long, default_value_t = sens::DEFAULT_REL_STEP)]
    pub rel_step: f64,
    /// Only parameters whose path starts with one of these prefixes (repeatable)
    /// [default: contact, hand, bar, satellite, initial].
    #[arg(long)]
    pub only: Vec<String>,
    /// Output directory for sensitivity.csv.
    #[arg(long, default_value = "out/sensitivity")]
    pub out: PathBuf,
    /// Worker threads [default: all cores].
    #[arg(long)]
    pub threads: Option<usize>,
    /// How many parameters to print per outcome.
    #[arg(long, default_value_t = 12)]
    pub top: usize,
}

/// Parameters studied by default: the task physics and the bodies; not the astronaut's joint
/// tables (they act only through the posture in the kinematic coupling; ask with `--only
/// astronaut`), not the numerical settings (`sim`) nor the orbit (no effect on the capture).
const DEFAULT_PREFIXES: [&str; 5] = ["contact", "hand", "bar", "satellite", "initial"];

/// `println!` that ignores a closed stdout (`| head`): the files are what matters, and they are
/// written whatever happens to the terminal.
macro_rules! out {
    ($($arg:tt)*) => {{
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

fn read(path: &Path) -> Result<String> {
    fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

fn pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            bail!("--threads must be >= 1");
        }
        b = b.num_threads(n);
    }
    b.build().context("cannot start the worker threads")
}

/// A loaded study: the study, where it lives, the scenario text and the capture criterion.
pub struct LoadedStudy {
    pub study: Study,
    pub path: PathBuf,
    pub scenario_path: PathBuf,
    pub scenario_text: String,
    pub capture: CaptureParams,
}

/// Read a study file, its scenario, and its capture criterion (the study's `capture` block, or
/// `capture.json` beside the scenario file).
pub fn load_study(path: &Path) -> Result<LoadedStudy> {
    let text = read(path)?;
    let study = Study::from_json(&text).with_context(|| format!("{}", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let scenario_path = dir.join(&study.scenario);
    let scenario_text =
        read(&scenario_path).with_context(|| format!("{}: `scenario`", path.display()))?;
    let capture = match &study.capture {
        Some(c) => c.clone(),
        None => {
            let cpath = scenario_path
                .parent()
                .unwrap_or(Path::new("."))
                .join("capture.json");
            let ctext = read(&cpath).context("the study has no `capture` block")?;
            CaptureParams::from_json(&ctext).with_context(|| format!("{}", cpath.display()))?
        }
    };
    Ok(LoadedStudy {
        study,
        path: path.to_path_buf(),
        scenario_path,
        scenario_text,
        capture,
    })
}

fn results_name(shard: Option<Shard>) -> String {
    match shard {
        None => "results.jsonl".into(),
        Some(s) => format!("results-shard-{}-of-{}.jsonl", s.index, s.count),
    }
}

fn param_order(study: &Study) -> Vec<String> {
    study.parameters.iter().map(|p| p.path.clone()).collect()
}

pub fn run(args: SweepArgs) -> Result<()> {
    let loaded = load_study(&args.study)?;
    let study = &loaded.study;
    let setup = CaseSetup::for_study(
        study,
        &loaded.scenario_path.display().to_string(),
        loaded.scenario_text.clone(),
        loaded.capture.clone(),
    )
    .with_context(|| format!("{}", args.study.display()))?;
    let mut setup = setup;
    if let Some(t) = args.case_timeout {
        setup.case_timeout = Some(studies::study::case_timeout("--case-timeout", t)?);
    }
    let runner = setup.runner();

    let shard = args.shard.unwrap_or(Shard::ALL);
    let n_all = study.n_cases();
    let selected = study.shard_cases(shard);
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out/studies").join(&study.name));
    fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let file_path = out.join(results_name(args.shard));
    check_fingerprint(&loaded, &file_path)?;

    // One writer per results file: an advisory lock, released by the OS even if the process is
    // killed, so a stale lock never blocks a resume.
    let mut file = OpenOptions::new()
        .create(true)
        .read(true)
        .append(true)
        .open(&file_path)
        .with_context(|| format!("cannot open {}", file_path.display()))?;
    if let Err(e) = file.try_lock() {
        bail!(
            "{}: another sweep is writing this file ({e}); wait for it or use another --out",
            file_path.display()
        );
    }

    // Resume: keep every complete record, drop a torn last line, skip the cases done.
    let mut existing = Vec::new();
    file.read_to_end(&mut existing)
        .with_context(|| format!("cannot read {}", file_path.display()))?;
    let parsed: ParsedResults =
        results::parse_bytes(&existing).with_context(|| format!("{}", file_path.display()))?;
    if parsed.torn_tail.is_some() {
        eprintln!(
            "{}: dropping a torn last line ({} bytes) left by an interrupted run",
            file_path.display(),
            existing.len() - parsed.valid_len
        );
    }
    let lookup = study.case_lookup();
    let plan = results::plan_resume_by(lookup.len(), |c| lookup.get(c), &selected, &parsed.records)
        .with_context(|| format!("{}", file_path.display()))?;
    drop(lookup);
    if plan.repeats > 0 {
        eprintln!(
            "{}: {} repeated identical record(s) kept once",
            file_path.display(),
            plan.repeats
        );
    }
    file.set_len(parsed.valid_len as u64)
        .with_context(|| format!("cannot truncate {}", file_path.display()))?;

    eprintln!(
        "study `{}`: {} cases{}, {} already done, {} to run ({:?} engine, {:?} coupling) -> {}",
        study.name,
        selected.len(),
        if args.shard.is_some() {
            format!(" in shard {shard} of {n_all}")
        } else {
            String::new()
        },
        selected.len() - plan.todo.len(),
        plan.todo.len(),
        study.engine,
        study.coupling,
        file_path.display()
    );

    let pool = pool(args.threads)?;
    let bar = progress::bar(plan.todo.len() as u64, progress::CASES, args.quiet);
    let started = Instant::now();
    let stats = pool
        .install(|| {
            studies::run_cases(&plan.todo, &*runner, &mut file, &|r: &CaseRecord| {
                if let Some(e) = &r.error {
                    bar.set_message(format!("case {} failed: {}", r.case, truncate(e, 60)));
                }
                bar.inc(1);
            })
        })
        .with_context(|| format!("writing {}", file_path.display()))?;
    bar.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();
    if !plan.todo.is_empty() {
        eprintln!(
            "ran {} cases in {secs:.1} s ({:.1} cases/s on {} threads): {} ok, {} failed",
            plan.todo.len(),
            plan.todo.len() as f64 / secs.max(1e-9),
            pool.current_num_threads(),
            stats.ok,
            stats.failed
        );
    }

    // Finalise: sorted by case id, so the file's bytes do not depend on scheduling or resumes.
    let text = read(&file_path)?;
    let records = results::parse(&text)
        .and_then(|p| results::merge(&[(file_path.display().to_string(), p.records)]))
        .with_context(|| format!("{}", file_path.display()))?;
    atomic::write(&file_path, results::to_jsonl(&records).as_bytes())?;
    drop(file);
    if args.shard.is_some() {
        eprintln!(
            "shard {shard} complete; join the shards with `sandbox merge --study {} --out {} {}/results-shard-*-of-{}.jsonl`",
            args.study.display(),
            out.display(),
            out.display(),
            shard.count
        );
        return Ok(());
    }
    write_outputs(&loaded, &records, &out, args.top)
}

/// Name of the fingerprint file stored beside a results file.
fn fingerprint_path(results: &Path) -> PathBuf {
    let mut name = results.file_name().unwrap_or_default().to_os_string();
    name.push(".fingerprint");
    results.with_file_name(name)
}

/// Refuse to resume into results computed from other inputs: compare the stored fingerprint with
/// the current one, or store it when the results file is new. Results without a fingerprint are
/// refused too (nothing says what produced them).
fn check_fingerprint(loaded: &LoadedStudy, results_path: &Path) -> Result<()> {
    let now = Fingerprint::new(
        &loaded.study,
        loaded.scenario_text.as_bytes(),
        &loaded.capture,
        env!("CARGO_PKG_VERSION"),
    );
    let fp_path = fingerprint_path(results_path);
    let fresh = format!(
        "to start fresh, delete {} and {} or choose another --out",
        results_path.display(),
        fp_path.display()
    );
    match fs::read(&fp_path) {
        Ok(bytes) => {
            let stored = std::str::from_utf8(&bytes)
                .map_err(|e| e.to_string())
                .and_then(Fingerprint::from_json)
                .map_err(|e| {
                    anyhow::anyhow!(
                        "{}: not a results fingerprint ({}); {fresh}",
                        fp_path.display(),
                        truncate(&e, 200)
                    )
                })?;
            let changes = stored.changes(&now);
            if !changes.is_empty() {
                bail!(
                    "{} was computed from other inputs: {} changed since; {fresh}",
                    results_path.display(),
                    changes.join(", ")
                );
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let has_records = fs::metadata(results_path).is_ok_and(|m| m.len() > 0);
            if has_records {
                bail!(
                    "{} has results but no fingerprint ({}), so nothing says which inputs produced \
                     them; {fresh}",
                    results_path.display(),
                    fp_path.display()
                );
            }
            atomic::write(&fp_path, now.to_json().as_bytes())
        }
        Err(e) => Err(e).with_context(|| format!("cannot read {}", fp_path.display())),
    }
}

fn truncate(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}...", s.chars().take(n).collect::<String>())
    }
}

/// The CSV table, the best-cases summary and the plots.
fn write_outputs(
    loaded: &LoadedStudy,
    records: &[CaseRecord],
    out: &Path,
    top: usize,
) -> Result<()> {
    let order = param_order(&loaded.study);
    let mut sorted = records.to_vec();
    sorted.sort_by_key(|r| r.case);
    atomic::write(
        &out.join("results.csv"),
        table::to_csv(&sorted, &order).as_bytes(),
    )?;
    let mut best = format!(
        "study `{}` ({}), {:?} engine, {:?} coupling\n{}\n",
        loaded.study.name,
        loaded.path.display(),
        loaded.study.engine,
        loaded.study.coupling,
        loaded.study.description.as_deref().unwrap_or("")
    );
    best.push_str(&capture_assumptions(&loaded.capture));
    best.push('\n');
    best.push_str(&table::best_summary(&sorted, &order, top));
    atomic::write(&out.join("best.txt"), best.as_bytes())?;
    // Tables are on disk already: a closed pipe (`| head`) must not turn into a panic.
    let _ = write!(std::io::stdout().lock(), "{best}");
    let threshold = suit_threshold(&loaded.scenario_path)?;
    let written = sweep_plots::study_plots(&loaded.study, &sorted, out, threshold)?;
    let _ = writeln!(
        std::io::stdout().lock(),
        "\nwrote {}/results.jsonl, results.csv, best.txt and {} plots ({})",
        out.display(),
        written.len(),
        written.join(", ")
    );
    Ok(())
}

pub fn capture_assumptions(c: &CaptureParams) -> String {
    let angles: Vec<String> = c
        .trigger_angles
        .iter()
        .map(|a| format!("{:.1}", a.to_degrees()))
        .collect();
    format!(
        "capture criterion: latch trigger angles [{}] deg of satellite spin; seated = both v-guides \
         in contact, |radial deviation| <= {:.3} m, bar attitude error <= {:.1} deg; success = \
         seated continuously until the next trigger angle passes\n",
        angles.join(", "),
        c.radial_tolerance,
        c.attitude_tolerance.to_degrees()
    )
}

pub fn merge(args: MergeArgs) -> Result<()> {
    let mut sources = Vec::new();
    for f in &args.files {
        let text = read(f)?;
        let parsed = results::parse(&text).with_context(|| format!("{}", f.display()))?;
        if parsed.torn_tail.is_some() {
            eprintln!(
                "{}: ignoring a torn last line (the shard was interrupted; rerun it to finish)",
                f.display()
            );
        }
        sources.push((f.display().to_string(), parsed.records));
    }
    let merged = results::merge(&sources)?;
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let path = args.out.join("results.jsonl");
    let Some(study_path) = &args.study else {
        atomic::write(&path, results::to_jsonl(&merged).as_bytes())?;
        out!(
            "merged {} records from {} files into {}",
            merged.len(),
            args.files.len(),
            path.display()
        );
        return Ok(());
    };
    let loaded = load_study(study_path)?;
    let lookup = loaded.study.case_lookup();
    let n_all = lookup.len();
    results::plan_resume_by(n_all, |c| lookup.get(c), &[], &merged)
        .context("merged records vs the study")?;
    drop(lookup);
    atomic::write(&path, results::to_jsonl(&merged).as_bytes())?;
    let missing = n_all - merged.len();
    out!(
        "merged {} records from {} files into {} ({} of {} cases{})",
        merged.len(),
        args.files.len(),
        path.display(),
        merged.len(),
        n_all,
        if missing > 0 {
            format!(", {missing} missing: rerun the unfinished shards")
        } else {
            String::new()
        }
    );
    write_outputs(&loaded, &merged, &args.out, args.top)
}

pub fn sensitivity(args: SensitivityArgs) -> Result<()> {
    let text = read(&args.scenario)?;
    if !(args.rel_step > 0.0 && args.rel_step < 0.5) {
        bail!("--rel-step = {}: must be in (0, 0.5)", args.rel_step);
    }
    let doc: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not JSON", args.scenario.display()))?;
    let prefixes: Vec<String> = if args.only.is_empty() {
        DEFAULT_PREFIXES.iter().map(|s| s.to_string()).collect()
    } else {
        args.only.clone()
    };
    let scalars: Vec<(String, f64)> = sens::scalar_leaves(&doc)
        .into_iter()
        .filter(|(p, _)| {
            prefixes
                .iter()
                .any(|pre| p == pre || p.starts_with(&format!("{pre}.")))
        })
        .collect();
    if scalars.is_empty() {
        bail!(
            "no scalar parameters under {:?} in {}",
            prefixes,
            args.scenario.display()
        );
    }
    let engine: EngineKind = args
        .engine
        .parse()
        .with_context(|| format!("--engine {}", args.engine))?;
    let coupling: Coupling = args
        .coupling
        .parse()
        .with_context(|| format!("--coupling {}", args.coupling))?;
    let capture_path = args
        .scenario
        .parent()
        .unwrap_or(Path::new("."))
        .join("capture.json");
    let capture = CaptureParams::from_json(&read(&capture_path)?)
        .with_context(|| format!("{}", capture_path.display()))?;
    let setup = CaseSetup::from_parts(
        engine,
        coupling,
        &args.scenario.display().to_string(),
        text.clone(),
        vec![],
        capture,
    )?;
    let runner = setup.runner();
    let plan = sens::plan(&scalars, args.rel_step);
    let pool = pool(args.threads)?;
    let bar = progress::bar(plan.cases.len() as u64, progress::CASES, false);
    let started = Instant::now();
    let records: Vec<CaseRecord> = pool.install(|| {
        plan.cases
            .par_iter()
            .map(|c: &CaseSpec| {
                let r = studies::sweep::run_case(&*runner, c);
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    if let Some(e) = &records[0].error {
        bail!("the base case failed: {e}");
    }
    let table = sens::evaluate(&plan, &records);
    out!(
        "normalised sensitivity S = (p0/Y0) dY/dp by central differences, h = {} |p0|, \
         {} parameters ({} runs, {:.1} s); {} at 0 skipped: {}",
        args.rel_step,
        plan.probes.len(),
        plan.cases.len(),
        started.elapsed().as_secs_f64(),
        plan.skipped.len(),
        plan.skipped.join(", ")
    );
    let base = records[0].outcome.as_ref().expect("checked above");
    let mut csv = csv::Writer::from_writer(Vec::new());
    csv.write_record([
        "outcome",
        "rank",
        "path",
        "base_value",
        "step",
        "normalised_sensitivity",
        "note",
    ])?;
    for (out, rows) in &table {
        out!(
            "\n{out} (base {:.6}): top {} of {}",
            base.metric(out).unwrap_or(f64::NAN),
            args.top.min(rows.len()),
            rows.len()
        );
        out!(
            "{:>4} {:<44} {:>12} {:>10}",
            "rank",
            "parameter",
            "base",
            "S"
        );
        for (i, r) in rows.iter().enumerate() {
            if i < args.top {
                out!(
                    "{:>4} {:<44} {:>12.6} {:>10}",
                    i + 1,
                    r.path,
                    r.base,
                    r.normalised
                        .map(|s| format!("{s:+.4}"))
                        .unwrap_or_else(|| r.note.clone().unwrap_or_default())
                );
            }
            csv.write_record([
                out.to_string(),
                (i + 1).to_string(),
                r.path.clone(),
                r.base.to_string(),
                r.step.to_string(),
                r.normalised.map(|s| s.to_string()).unwrap_or_default(),
                r.note.clone().unwrap_or_default(),
            ])?;
        }
    }
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    let path = args.out.join("sensitivity.csv");
    atomic::write(&path, &csv.into_inner()?)?;
    out!("\nwrote {}", path.display());
    Ok(())
}

/// The 40 N suit force threshold from `studies/thresholds.json` beside the scenario file.
pub fn suit_threshold(scenario_path: &Path) -> Result<f64> {
    let path: PathBuf = scenario_path
        .parent()
        .unwrap_or(Path::new("."))
        .join("studies/thresholds.json");
    let text =
        fs::read_to_string(&path).with_context(|| format!("cannot read {}", path.display()))?;
    let v = scenario::get_value(&text, "suit_force_threshold")
        .with_context(|| format!("{}", path.display()))?;
    v.as_f64()
        .filter(|x| x.is_finite() && *x > 0.0)
        .with_context(|| {
            format!(
                "{}: `suit_force_threshold` = {v}: must be a number > 0",
                path.display()
            )
        })
}
