//! A design sweep from code: a study written inline (the v-guide/ring friction from 0 to 0.5 on
//! the reference engine), its cases run in parallel through the engines' case runner, and one
//! metric read back from each record. `sandbox sweep STUDY.json` does the same from a file, with
//! resume, shards, tables and plots.
//!
//! `cargo run --release -p engines --example custom_sweep`

use anyhow::{Context, Result};
use engines::CaseSetup;
use studies::{CaptureParams, Study};

fn main() -> Result<()> {
    let assets = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets");
    let study = Study::from_json(
        r#"{
            "name": "friction_from_code",
            "scenario": "sts49.json",
            "engine": "reference",
            "coupling": "kinematic",
            "parameters": [
                { "path": "contact.mu", "linspace": { "start": 0.0, "stop": 0.5, "n": 6 } }
            ]
        }"#,
    )?;
    let scenario_path = format!("{assets}/sts49.json");
    let text = std::fs::read_to_string(&scenario_path)
        .with_context(|| format!("reading {scenario_path}"))?;
    let capture_path = format!("{assets}/capture.json");
    let capture = CaptureParams::from_json(
        &std::fs::read_to_string(&capture_path)
            .with_context(|| format!("reading {capture_path}"))?,
    )?;

    let setup = CaseSetup::for_study(&study, &scenario_path, text, capture)?;
    let runner = setup.runner();
    let cases = study.cases();
    // Each finished case is one JSON line; here they are kept in memory.
    let mut lines = Vec::new();
    let stats = studies::sweep::run_cases(&cases, &*runner, &mut lines, &|_| {})?;
    println!("{} cases ran, {} failed", stats.ok, stats.failed);

    // Records arrive in completion order; read them back and sort them by case id.
    let mut records = studies::results::parse(std::str::from_utf8(&lines)?)?.records;
    records.sort_by_key(|r| r.case);
    for record in &records {
        let mu = record.params["contact.mu"];
        match (&record.outcome, &record.error) {
            (Some(o), _) => println!(
                "mu = {mu:.2}: satellite final X velocity {:.5} m/s, spin-down {:.4} deg/s",
                o.summary.sat_final_vx_m_per_s, o.summary.spin_down_deg_per_s
            ),
            (None, e) => println!("mu = {mu:.2}: failed: {e:?}"),
        }
    }
    Ok(())
}
