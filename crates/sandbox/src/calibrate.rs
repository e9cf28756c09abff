//! `sandbox calibrate`: (1) the initial gap for which the left v-guide first touches at the published
//! time, written into the scenario; (2) which single constant brings the satellite's final velocity
//! and spin-down nearest the paper, written as a separate calibrated scenario (never the default).
//!
//! Both searches run the kinematic coupling without the posture (the posture does not feed back into
//! the bar in this coupling, so the contact times and the satellite outcome do not depend on it).

use anyhow::{anyhow, Context, Result};
use reference_engine::calibration::{brent_root, golden_min};
use reference_engine::kinematic;
use report::Published;
use scenario::{Coupling, Scenario};
use serde_json::json;

use crate::run::{load_published, CalibrateArgs, SimOptions};

/// Gap search interval, m: from touching at t = 0 to a gap the bar cannot cross in the window.
const GAP_BRACKET: (f64, f64) = (0.0, 0.3);
/// Gap tolerance, m (1 um: far below anything the contact time resolves).
const GAP_TOL: f64 = 1e-6;
/// The gap runs stop this long after the target time (s).
const GAP_WINDOW: f64 = 1.0;
/// Multiplier range searched for each candidate constant (log scale), and the coarse scan size.
const FACTOR_RANGE: (f64, f64) = (0.1, 30.0);
const SCAN_POINTS: usize = 17;
/// Golden-section tolerance on log10 of the multiplier (0.1 %).
const LOG_TOL: f64 = 4e-4;

/// The constants a calibration may change, one at a time, and whether the choice may fall on them.
///
/// The reach R is searched for information but not eligible: it is geometry the paper states twice
/// (R = 0.67 m in eq. 4 and "0.51 m of extension ... the remaining 0.16 m"), whereas the gains and
/// contact constants were "obtained partly ... from trial and error" (Methods).
pub const CANDIDATES: [(&str, bool); 7] = [
    ("hand.c_p", true),
    ("hand.c_d", true),
    ("contact.mu", true),
    ("contact.k_normal", true),
    ("contact.b_normal", true),
    ("contact.k_radial", true),
    ("hand.reach", false),
];

/// Satellite outcome of one run: final X velocity (m/s) and spin-down (deg/s), left first touch (s).
#[derive(Clone, Copy, Debug)]
pub struct Outcome {
    pub v_final: f64,
    pub spin_down: f64,
    pub left_first: Option<f64>,
}

fn outcome(s: &Scenario, stop_at: Option<f64>) -> Result<Outcome> {
    let opts = SimOptions {
        coupling: Coupling::Kinematic,
        integrator: None,
        posture: false,
        stop_at,
    };
    let settings = crate::reference::settings(s, &opts);
    let run = kinematic::run(s, &settings, &mut |_| {})?;
    let series = crate::reference::series(s, "calibration", &run);
    let sum = series.summarize()?;
    Ok(Outcome {
        v_final: sum.satellite.final_velocity[0],
        spin_down: sum.satellite.rates_initial.roll - sum.satellite.rates_final.roll,
        left_first: sum.contact.left_first,
    })
}

fn with_value(text: &str, path: &str, value: f64, origin: &str) -> Result<(String, Scenario)> {
    let t = scenario::set_value(text, path, json!(value))?;
    let s = Scenario::from_json_str(&t, origin)?;
    Ok((t, s))
}

/// Squared relative misfit of final velocity and spin-down against the paper.
fn misfit(o: &Outcome, v_pub: f64, spin_pub: f64) -> f64 {
    ((o.v_final - v_pub) / v_pub).powi(2) + ((o.spin_down - spin_pub) / spin_pub).powi(2)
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
    let stop = t_target + GAP_WINDOW;
    let gap = brent_root(
        |gap| -> Result<f64> {
            let (_, s) = with_value(&text, "initial.gap", gap, &origin)?;
            let o = outcome(&s, Some(stop))?;
            Ok(o.left_first.unwrap_or(stop) - t_target)
        },
        GAP_BRACKET.0,
        GAP_BRACKET.1,
        GAP_TOL,
        100,
    )
    .map_err(|e| anyhow!("gap search: {e}"))?;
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
        let base = scenario::get_value(&text_gap, path)?
            .as_f64()
            .ok_or_else(|| anyhow!("`{path}` is not a number"))?;
        let eval = |lf: f64| -> Result<(f64, Outcome)> {
            let (_, s) = with_value(&text_gap, path, base * 10f64.powf(lf), &origin)?;
            let o = outcome(&s, None)?;
            Ok((misfit(&o, v_pub, spin_pub), o))
        };
        let (lo, hi) = (FACTOR_RANGE.0.log10(), FACTOR_RANGE.1.log10());
        let step = (hi - lo) / (SCAN_POINTS - 1) as f64;
        let mut scan_best = (f64::INFINITY, 0.0);
        for i in 0..SCAN_POINTS {
            let lf = lo + step * i as f64;
            // A constant that makes the run fail (e.g. diverge) is simply not a candidate there.
            if let Ok((m, _)) = eval(lf) {
                if m < scan_best.0 {
                    scan_best = (m, lf);
                }
            }
        }
        if !scan_best.0.is_finite() {
            println!("{path:<18} {base:>12} (every run failed)");
            continue;
        }
        let (a, b) = ((scan_best.1 - step).max(lo), (scan_best.1 + step).min(hi));
        let (lf, m) = golden_min(|lf| eval(lf).map(|(m, _)| m), a, b, LOG_TOL)?;
        let (_, o) = eval(lf)?;
        let value = base * 10f64.powf(lf);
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
    crate::atomic::write(&args.scenario, text_gap_doc.as_bytes())?;
    println!("wrote initial.gap = {gap:.6} m into {origin}");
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
    let _ = Scenario::from_json_str(&calibrated, &args.calibrated.display().to_string())?;
    crate::atomic::write(&args.calibrated, calibrated.as_bytes())?;
    println!(
        "wrote the calibrated variant to {}",
        args.calibrated.display()
    );
    Ok(())
}
