//! `sandbox calibrate`: (1) the initial gap for which the left v-guide first touches at the published
//! time, written into the scenario; (2) which single constant brings the satellite's final velocity
//! and spin-down nearest the paper, written as a separate calibrated scenario (never the default).
//!
//! Both searches run the kinematic coupling without the posture (the posture does not feed back into
//! the bar in this coupling, so the contact times and the satellite outcome do not depend on it);
//! the objective and the searches are [`engines::calibration`], this module prints and writes.

use std::path::PathBuf;

use anyhow::{anyhow, Context, Result};
use engines::calibration::{
    best_value, gap_for_first_contact, outcome, with_value, Fit, Outcome, CANDIDATES,
};
use report::Published;
use scenario::Scenario;
use serde_json::json;

use crate::inputs::{load_published, CALIBRATED_SCENARIO, DEFAULT_PUBLISHED, DEFAULT_SCENARIO};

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

pub fn calibrate(args: CalibrateArgs) -> Result<()> {
    let origin = args.scenario.display().to_string();
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("reading scenario {origin}"))?;
    let published: Published = load_published(&args.published)?;
    let t_target = published.number("left v-guide first contact time")?;
    let v_pub = published.number("satellite final X velocity")?;
    let spin_pub = published.number("satellite initial spin (roll) rate")?
        - published.number("satellite final spin (roll) rate")?;

    // (1) The gap.
    let gap = gap_for_first_contact(&text, &origin, t_target)?;
    let (text_gap, s_gap) = with_value(&text, "initial.gap", gap, &origin)?;
    let o_gap = outcome(&s_gap, None)?;
    println!(
        "gap for left v-guide contact at {t_target} s: {gap:.6} m (left first contact {:.4} s)",
        o_gap.left_first.unwrap_or(f64::NAN)
    );
    println!(
        "with the published constants: satellite final X velocity {:.4} m/s (paper {v_pub}), spin-down {:.3} deg/s (paper {spin_pub:.2})",
        o_gap.v_final, o_gap.spin_down
    );

    // (2) One constant at a time.
    let mut best: Option<(String, f64, f64, Outcome, f64)> = None;
    println!();
    println!(
        "{:<18} {:>12} {:>12} {:>14} {:>14} {:>10}",
        "constant", "published", "best value", "v_final (m/s)", "spin-down", "misfit"
    );
    for (path, eligible) in CANDIDATES {
        let Some(Fit {
            base,
            value,
            outcome: o,
            misfit: m,
        }) = best_value(&text_gap, path, &origin, v_pub, spin_pub)?
        else {
            let base = scenario::get_value(&text_gap, path)?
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
    println!();
    println!(
        "nearest single change: `{path}` {base} -> {value:.4} (x{:.3}): final velocity {:.4} m/s, spin-down {:.3} deg/s (misfit {m:.4})",
        value / base,
        o.v_final,
        o.spin_down
    );
    if args.dry_run {
        println!("dry run: nothing written");
        return Ok(());
    }
    let text_gap_doc = scenario::set_value(
        &text_gap,
        "initial.gap.source",
        json!(format!(
            "calibrated by `sandbox calibrate` (reference engine, kinematic coupling, published constants): the gap for \
             which the left v-guide first touches at {t_target} s (paper, Results: 'the left v-guide makes contact with \
             the satellite at 0.8 s'); docs/model.md 'Initial state'"
        )),
    )?;
    let (mut calibrated, _) = with_value(&text_gap, path.as_str(), value, &origin)?;
    calibrated = scenario::set_value(
        &calibrated,
        &format!("{path}.source"),
        json!(format!(
            "CALIBRATED by `sandbox calibrate` (not the paper's value {base}): the single constant that brings the \
             satellite's final X velocity and spin-down nearest the published {v_pub} m/s and {spin_pub:.2} deg/s"
        )),
    )
    .or_else(|_| -> Result<String> { Ok(calibrated.clone()) })?;
    // Both outputs are complete and valid before any file is touched; the input is backed up
    // before it is replaced, and every write goes through a temporary file and a rename.
    let _ = Scenario::from_json_str(&text_gap_doc, &origin)?;
    let _ = Scenario::from_json_str(&calibrated, &args.calibrated.display().to_string())?;
    let backup = backup_path(&args.scenario);
    crate::atomic::write(&backup, text.as_bytes())?;
    crate::atomic::write(&args.calibrated, calibrated.as_bytes())?;
    println!(
        "wrote the calibrated variant to {}",
        args.calibrated.display()
    );
    crate::atomic::write(&args.scenario, text_gap_doc.as_bytes())?;
    println!(
        "wrote initial.gap = {gap:.6} m into {origin} (the previous file is kept as {})",
        backup.display()
    );
    Ok(())
}

/// Where `calibrate` keeps the scenario file it rewrites: `<name>.bak` beside it.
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
