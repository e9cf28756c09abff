//! `sandbox recommendations`: the paper's recommendations, each as a measured effect (the as-flown
//! case against the variants of `assets/studies/recommendations.json`), with the assumptions.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use rayon::prelude::*;
use studies::recommend::RawRecommendations;
use studies::CaptureParams;

use engines::CaseSetup;

use crate::atomic;
use crate::sweep::{capture_assumptions, suit_threshold};

#[derive(clap::Args)]
pub struct RecommendationsArgs {
    /// The recommendations file.
    #[arg(long, default_value = "assets/studies/recommendations.json")]
    pub file: PathBuf,
    /// Also write the report to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Engine instead of the file's: reference or rapier.
    #[arg(long)]
    pub engine: Option<String>,
    /// Coupling instead of the file's: kinematic or dynamic.
    #[arg(long)]
    pub coupling: Option<String>,
}

pub fn run(args: RecommendationsArgs) -> Result<()> {
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("cannot read {}", args.file.display()))?;
    let mut rec =
        RawRecommendations::from_json(&text).with_context(|| format!("{}", args.file.display()))?;
    if let Some(e) = &args.engine {
        rec.engine = e.parse().with_context(|| format!("--engine {e}"))?;
    }
    if let Some(c) = &args.coupling {
        rec.coupling = c.parse().with_context(|| format!("--coupling {c}"))?;
    }
    let dir = args.file.parent().unwrap_or(Path::new("."));
    let scenario_path = dir.join(&rec.scenario);
    let scenario_text = std::fs::read_to_string(&scenario_path)
        .with_context(|| format!("cannot read {}", scenario_path.display()))?;
    let capture_path = scenario_path
        .parent()
        .unwrap_or(Path::new("."))
        .join("capture.json");
    let capture_text = std::fs::read_to_string(&capture_path)
        .with_context(|| format!("cannot read {}", capture_path.display()))?;
    let capture = CaptureParams::from_json(&capture_text)
        .with_context(|| format!("{}", capture_path.display()))?;
    let threshold = suit_threshold(&scenario_path)?;
    let setup = CaseSetup::from_parts(
        rec.engine,
        rec.coupling,
        &scenario_path.display().to_string(),
        scenario_text,
        vec![],
        capture.clone(),
    )?;
    let runner = setup.runner();
    let cases = rec.cases();
    let records: Vec<_> = cases
        .par_iter()
        .map(|c| studies::sweep::run_case(&*runner, c))
        .collect();

    let mut report = format!(
        "The paper's recommendations, measured ({:?} engine, {:?} coupling, scenario {}).\n\
         Assumptions: the published constants unless a variant changes them; the posture is \
         solved at each output instant for the arm extension of eq. 4 (no joint torques); a run \
         ends where the capture is lost; suit force threshold {threshold} N (paper, Conclusion).\n{}",
        rec.engine,
        rec.coupling,
        scenario_path.display(),
        capture_assumptions(&capture)
    );
    report.push_str(&rec.report(&records));
    if let Some(base) = records[0].outcome.as_ref() {
        let f = base.summary.peak_hand_force_n;
        report.push_str(&format!(
            "\nas flown, the peak hand force is {f:.1} N: {} the ~{threshold} N a suited hand can \
             control finely.\n",
            if f < threshold { "below" } else { "above" }
        ));
    }
    report.push_str(
        "(The paper's fifth recommendation, training with physical and computational simulators \
         together, has no measurable effect in a simulation and is not reproduced.)\n",
    );
    if let Some(out) = &args.out {
        atomic::write(out, report.as_bytes())?;
    }
    // A closed stdout (`| head`) is not an error: the report file is written already.
    let _ = std::io::Write::write_all(&mut std::io::stdout().lock(), report.as_bytes());
    Ok(())
}
