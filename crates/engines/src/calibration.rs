//! The calibration objective behind `sandbox calibrate`: the satellite outcome of one run, the
//! misfit against the published numbers, and the constants a calibration may change.
//!
//! Every run is the kinematic coupling without the posture (the posture does not feed back into the
//! bar in this coupling, so the contact times and the satellite outcome do not depend on it).

use anyhow::Result;
use reference_engine::kinematic;
use scenario::{Coupling, Scenario};
use serde_json::json;

use crate::run::SimOptions;

pub mod config;
pub mod fit;
pub mod objective;
pub mod search;

/// Gap search interval, m: from touching at t = 0 to a gap the bar cannot cross in the window.
pub const GAP_BRACKET: (f64, f64) = (0.0, 0.3);
/// Gap tolerance, m (1 um: far below anything the contact time resolves).
pub const GAP_TOL: f64 = 1e-6;
/// The gap runs stop this long after the target time (s).
pub const GAP_WINDOW: f64 = 1.0;
/// Multiplier range searched for each candidate constant (log scale), and the coarse scan size.
pub const FACTOR_RANGE: (f64, f64) = (0.1, 30.0);
pub const SCAN_POINTS: usize = 17;
/// Golden-section tolerance on log10 of the multiplier (0.1 %).
pub const LOG_TOL: f64 = 4e-4;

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

/// The satellite outcome of `s` on the reference engine, kinematic coupling, without the posture,
/// stopped at `stop_at` if given.
pub fn outcome(s: &Scenario, stop_at: Option<f64>) -> Result<Outcome> {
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

/// `text` with `path` set to `value`, and the validated scenario.
pub fn with_value(text: &str, path: &str, value: f64, origin: &str) -> Result<(String, Scenario)> {
    let t = scenario::set_value(text, path, json!(value))?;
    let s = Scenario::from_json_str(&t, origin)?;
    Ok((t, s))
}

/// Squared relative misfit of final velocity and spin-down against the paper.
pub fn misfit(o: &Outcome, v_pub: f64, spin_pub: f64) -> f64 {
    ((o.v_final - v_pub) / v_pub).powi(2) + ((o.spin_down - spin_pub) / spin_pub).powi(2)
}

/// The initial gap (m) for which the left v-guide first touches at `t_target` (s): a Brent root
/// search over [`GAP_BRACKET`] to [`GAP_TOL`], each run stopped [`GAP_WINDOW`] after the target.
pub fn gap_for_first_contact(text: &str, origin: &str, t_target: f64) -> Result<f64> {
    let stop = t_target + GAP_WINDOW;
    reference_engine::calibration::brent_root(
        |gap| -> Result<f64> {
            let (_, s) = with_value(text, "initial.gap", gap, origin)?;
            let o = outcome(&s, Some(stop))?;
            Ok(o.left_first.unwrap_or(stop) - t_target)
        },
        GAP_BRACKET.0,
        GAP_BRACKET.1,
        GAP_TOL,
        100,
    )
    .map_err(|e| anyhow::anyhow!("gap search: {e}"))
}

/// The best multiplier of one constant: where its misfit is smallest.
#[derive(Clone, Copy, Debug)]
pub struct Fit {
    /// The constant's value in `text`.
    pub base: f64,
    /// The best value found.
    pub value: f64,
    /// The outcome at `value`.
    pub outcome: Outcome,
    /// [`misfit`] at `value`.
    pub misfit: f64,
}

/// The value of the constant at `path` in `text` that brings the outcome nearest `v_pub` (m/s) and
/// `spin_pub` (deg/s): a log-spaced scan of [`SCAN_POINTS`] multipliers over [`FACTOR_RANGE`], then
/// a golden-section search to [`LOG_TOL`] around the best scan point. `Ok(None)` when every scan
/// run failed.
pub fn best_value(
    text: &str,
    path: &str,
    origin: &str,
    v_pub: f64,
    spin_pub: f64,
) -> Result<Option<Fit>> {
    let base = scenario::get_value(text, path)?
        .as_f64()
        .ok_or_else(|| anyhow::anyhow!("`{path}` is not a number"))?;
    let eval = |lf: f64| -> Result<(f64, Outcome)> {
        let (_, s) = with_value(text, path, base * 10f64.powf(lf), origin)?;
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
        return Ok(None);
    }
    let (a, b) = ((scan_best.1 - step).max(lo), (scan_best.1 + step).min(hi));
    let (lf, m) =
        reference_engine::calibration::golden_min(|lf| eval(lf).map(|(m, _)| m), a, b, LOG_TOL)?;
    let (_, o) = eval(lf)?;
    Ok(Some(Fit {
        base,
        value: base * 10f64.powf(lf),
        outcome: o,
        misfit: m,
    }))
}
