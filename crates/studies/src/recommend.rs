//! The paper's recommendations as measured effects: each recommendation names variants of the
//! scenario (overrides), the report runs them and prints every metric against the as-flown case.
//!
//! The paper's Conclusion recommends (1) very small, precise forces, (2) additional compliance and
//! (3) minimal friction at the contact interface, (4) the bar's centre of mass aligned with the
//! manipulation wheel (a fifth, using physical and computational simulators together, is about
//! training and has no measurable effect here). The file `assets/studies/recommendations.json`
//! holds, per recommendation, the paper's sentence, the variants and the metrics to compare.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::case::{CaseRecord, CaseSpec};
use crate::error::{parse_json, StudyError};
use scenario::{Coupling, EngineKind};

use crate::study::valid_path;

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRecommendations {
    pub scenario: String,
    pub engine: EngineKind,
    pub coupling: Coupling,
    pub recommendations: Vec<RawRecommendation>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRecommendation {
    pub name: String,
    /// The paper's sentence, quoted.
    pub paper: String,
    /// The quantities the recommendation is about (metric names of the case outcome).
    pub metrics: Vec<String>,
    /// The changed designs; the as-flown case (no override) is always run as the baseline.
    pub variants: Vec<RawVariant>,
    /// Assumptions behind the variants, printed with the result.
    #[serde(default)]
    pub assumptions: Vec<String>,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawVariant {
    pub label: String,
    pub overrides: BTreeMap<String, f64>,
}

/// Every metric a case outcome reports, by name.
pub fn metric_names() -> Vec<&'static str> {
    let mut v = crate::table::outcome_columns();
    v.retain(|c| *c != "error");
    v
}

impl RawRecommendations {
    pub fn from_json(text: &str) -> Result<Self, StudyError> {
        let raw: Self = parse_json(text)?;
        let names = metric_names();
        if raw.recommendations.is_empty() {
            return Err(StudyError::invalid(
                "recommendations",
                "[]",
                "needs at least one",
            ));
        }
        for (i, r) in raw.recommendations.iter().enumerate() {
            for (j, m) in r.metrics.iter().enumerate() {
                if !names.contains(&m.as_str()) {
                    return Err(StudyError::invalid(
                        format!("recommendations[{i}].metrics[{j}]"),
                        format!("{m:?}"),
                        format!("not a metric (one of {})", names.join(", ")),
                    ));
                }
            }
            if r.variants.is_empty() {
                return Err(StudyError::invalid(
                    format!("recommendations[{i}].variants"),
                    "[]",
                    "needs at least one variant",
                ));
            }
            for (j, v) in r.variants.iter().enumerate() {
                for (path, value) in &v.overrides {
                    let field = format!("recommendations[{i}].variants[{j}].overrides.{path}");
                    if !valid_path(path) {
                        return Err(StudyError::invalid(field, value, "not a scenario path"));
                    }
                    if !value.is_finite() {
                        return Err(StudyError::invalid(field, value, "must be finite"));
                    }
                }
            }
        }
        Ok(raw)
    }

    /// The cases to run: 0 is the as-flown baseline, then every variant in file order.
    pub fn cases(&self) -> Vec<CaseSpec> {
        let mut cases = vec![CaseSpec {
            case: 0,
            params: vec![],
        }];
        for r in &self.recommendations {
            for v in &r.variants {
                cases.push(CaseSpec {
                    case: cases.len() as u64,
                    params: v.overrides.iter().map(|(k, x)| (k.clone(), *x)).collect(),
                });
            }
        }
        cases
    }

    /// The report text: per recommendation, the baseline and each variant for each metric, with
    /// the change. `records` are the results of [`Self::cases`] (any order).
    pub fn report(&self, records: &[CaseRecord]) -> String {
        let find = |case: u64| records.iter().find(|r| r.case == case);
        let mut s = String::new();
        let base = find(0);
        let mut case = 1u64;
        for (i, r) in self.recommendations.iter().enumerate() {
            let _ = writeln!(s, "\n{}. {}: \"{}\"", i + 1, r.name, r.paper);
            for a in &r.assumptions {
                let _ = writeln!(s, "   assumption: {a}");
            }
            let mut header = format!("   {:<26}", "metric");
            let _ = write!(header, " {:>14}", "as flown");
            let first = case;
            for v in &r.variants {
                let _ = write!(header, " {:>24}", v.label);
            }
            let _ = writeln!(s, "{header}");
            for m in &r.metrics {
                let value = |rec: Option<&CaseRecord>| -> Option<f64> {
                    rec.and_then(|x| x.outcome.as_ref())
                        .and_then(|o| o.metric(m))
                };
                let b = value(base);
                let mut line = format!("   {m:<26} {:>14}", fmt_metric(m, b));
                for k in 0..r.variants.len() as u64 {
                    let rec = find(first + k);
                    let v = value(rec);
                    let cell = match (b, v, rec.and_then(|x| x.error.as_deref())) {
                        (_, None, Some(_)) => "failed".to_string(),
                        (Some(b), Some(v), _) if is_quantity(m) && b != 0.0 => {
                            // Rates are signed: compare magnitudes, the size of the disturbance.
                            let (b, vv) = if m.contains("_rate_") {
                                (b.abs(), v.abs())
                            } else {
                                (b, v)
                            };
                            let tag = if m.contains("_rate_") { "|.| " } else { "" };
                            format!(
                                "{} ({tag}{:+.0}%)",
                                fmt(Some(v)),
                                100.0 * (vv - b) / b.abs()
                            )
                        }
                        (_, v, _) => fmt_metric(m, v),
                    };
                    let _ = write!(line, " {cell:>24}");
                }
                let _ = writeln!(s, "{line}");
            }
            for k in 0..r.variants.len() as u64 {
                if let Some(e) = find(first + k).and_then(|x| x.error.as_deref()) {
                    let _ = writeln!(s, "   {} failed: {e}", r.variants[k as usize].label);
                }
            }
            case += r.variants.len() as u64;
        }
        if let Some(e) = base.and_then(|x| x.error.as_deref()) {
            let _ = writeln!(s, "\nthe as-flown case failed: {e}");
        }
        s
    }
}

/// Counts and verdicts are not compared in percent.
fn is_quantity(metric: &str) -> bool {
    !matches!(metric, "capture_success" | "contact_intervals")
}

fn fmt_metric(metric: &str, v: Option<f64>) -> String {
    match (metric, v) {
        ("capture_success", Some(x)) => if x == 1.0 { "yes" } else { "no" }.into(),
        ("contact_intervals", Some(x)) => format!("{x:.0}"),
        _ => fmt(v),
    }
}

fn fmt(v: Option<f64>) -> String {
    match v {
        None => "-".into(),
        Some(0.0) => "0".into(),
        Some(v) if v.abs() >= 100.0 => format!("{v:.1}"),
        Some(v) if v.abs() >= 1.0 => format!("{v:.3}"),
        Some(v) => format!("{v:.4}"),
    }
}
