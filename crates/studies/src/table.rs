//! Tables from results: the CSV of every case and the text summary of the best cases.

use std::fmt::Write as _;

use crate::case::{CaseOutcome, CaseRecord};

/// Column names of the outcome part of the CSV (summary then capture), in order.
pub fn outcome_columns() -> Vec<&'static str> {
    let mut cols: Vec<&'static str> = CaseOutcome::columns_template();
    cols.push("error");
    cols
}

impl CaseOutcome {
    fn columns_template() -> Vec<&'static str> {
        let dummy = crate::case::CaseSummary {
            first_contact_s: None,
            contact_duration_s: 0.0,
            total_contact_s: 0.0,
            contact_intervals: 0,
            sat_final_vx_m_per_s: 0.0,
            spin_initial_deg_per_s: 0.0,
            spin_final_deg_per_s: 0.0,
            spin_down_deg_per_s: 0.0,
            sat_yaw_rate_deg_per_s: 0.0,
            sat_pitch_rate_deg_per_s: 0.0,
            peak_hand_force_n: 0.0,
            peak_contact_force_n: 0.0,
        };
        let capture = crate::capture::CaptureOutcome {
            success: false,
            capture_time_s: None,
            time_seated_s: 0.0,
            longest_seated_s: 0.0,
            longest_seated_start_s: None,
            angle_missing_deg: 0.0,
        };
        dummy
            .scalars()
            .into_iter()
            .chain(capture.scalars())
            .map(|(k, _)| k)
            .collect()
    }
}

/// The CSV table: `case`, the swept parameters in `param_order`, every outcome column, `error`.
/// Numbers are written in Rust's shortest round-trip form; absent values are empty. Fields that hold
/// a comma, a quote or a line break (parameter paths, error messages) are quoted.
pub fn to_csv(records: &[CaseRecord], param_order: &[String]) -> String {
    let mut csv = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["case".into()];
    header.extend(param_order.iter().cloned());
    header.extend(outcome_columns().iter().map(|c| c.to_string()));
    // Every record below has the header's length and the sink is memory, so no write can fail.
    const IN_MEMORY: &str = "writing a csv record to memory";
    csv.write_record(&header).expect(IN_MEMORY);
    let metric_cols = CaseOutcome::columns_template();
    for r in records {
        let mut row = vec![r.case.to_string()];
        for p in param_order {
            row.push(r.params.get(p).map(|v| v.to_string()).unwrap_or_default());
        }
        for c in &metric_cols {
            let v = r.outcome.as_ref().and_then(|o| o.metric(c));
            row.push(v.map(|v| v.to_string()).unwrap_or_default());
        }
        row.push(r.error.clone().unwrap_or_default());
        csv.write_record(&row).expect(IN_MEMORY);
    }
    let bytes = csv.into_inner().expect(IN_MEMORY);
    String::from_utf8(bytes).expect("csv of utf-8 fields is utf-8")
}

/// Order for "best": captured first, then the longest continuous seat, then the least angle
/// missing, then the longest contact; ties by case id (so the order is total and deterministic).
pub fn rank(records: &[CaseRecord]) -> Vec<&CaseRecord> {
    let key = |r: &CaseRecord| {
        let o = r.outcome.as_ref();
        let m = |name: &str| o.and_then(|o| o.metric(name));
        (
            m("capture_success").unwrap_or(0.0),
            m("longest_seated_s").unwrap_or(0.0),
            -m("angle_missing_deg").unwrap_or(f64::INFINITY),
            m("contact_duration_s").unwrap_or(0.0),
        )
    };
    let mut ok: Vec<&CaseRecord> = records.iter().filter(|r| r.outcome.is_some()).collect();
    ok.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        kb.0.total_cmp(&ka.0)
            .then(kb.1.total_cmp(&ka.1))
            .then(kb.2.total_cmp(&ka.2))
            .then(kb.3.total_cmp(&ka.3))
            .then(a.case.cmp(&b.case))
    });
    ok
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    v.map(|v| format!("{v:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

/// A plain-text summary: counts, the `top` best cases, and the extreme case of each outcome.
pub fn best_summary(records: &[CaseRecord], param_order: &[String], top: usize) -> String {
    let mut s = String::new();
    let n_ok = records.iter().filter(|r| r.outcome.is_some()).count();
    let n_fail = records.len() - n_ok;
    let n_capt = records
        .iter()
        .filter(|r| r.outcome.as_ref().and_then(|o| o.metric("capture_success")) == Some(1.0))
        .count();
    let _ = writeln!(
        s,
        "{} cases: {n_ok} ran, {n_fail} failed, {n_capt} captured",
        records.len()
    );
    let ranked = rank(records);
    let _ = writeln!(
        s,
        "\nbest {} (captured, longest seat, least angle missing, longest contact):",
        top.min(ranked.len())
    );
    let mut header = format!("{:>6}", "case");
    for p in param_order {
        let _ = write!(header, " {p:>18}");
    }
    let _ = write!(
        header,
        " {:>8} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9}",
        "capture", "seat[s]", "miss[deg]", "contact[s]", "vx[m/s]", "spin-[d/s]", "hand[N]"
    );
    let _ = writeln!(s, "{header}");
    for r in ranked.iter().take(top) {
        let o = r.outcome.as_ref().expect("ranked records ran");
        let mut line = format!("{:>6}", r.case);
        for p in param_order {
            let _ = write!(line, " {:>18}", fmt_opt(r.params.get(p).copied(), 4));
        }
        let _ = write!(
            line,
            " {:>8} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9}",
            match o.capture.as_ref().map(|c| c.success) {
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            },
            fmt_opt(o.metric("longest_seated_s"), 2),
            fmt_opt(o.metric("angle_missing_deg"), 1),
            fmt_opt(o.metric("contact_duration_s"), 2),
            fmt_opt(o.metric("sat_final_vx_m_per_s"), 4),
            fmt_opt(o.metric("spin_down_deg_per_s"), 3),
            fmt_opt(o.metric("peak_hand_force_n"), 1),
        );
        let _ = writeln!(s, "{line}");
    }
    let extremes: [(&str, bool); 5] = [
        ("contact_duration_s", true),
        ("longest_seated_s", true),
        ("spin_down_deg_per_s", false),
        ("sat_final_vx_m_per_s", false),
        ("peak_hand_force_n", false),
    ];
    let _ = writeln!(s, "\nextremes:");
    for (name, max) in extremes {
        let best = records
            .iter()
            .filter_map(|r| {
                r.outcome
                    .as_ref()
                    .and_then(|o| o.metric(name))
                    .map(|v| (v, r))
            })
            .reduce(|a, b| {
                let better = if max { b.0 > a.0 } else { b.0 < a.0 };
                if better {
                    b
                } else {
                    a
                }
            });
        if let Some((v, r)) = best {
            let params: Vec<String> = param_order
                .iter()
                .filter_map(|p| r.params.get(p).map(|x| format!("{p} = {x}")))
                .collect();
            let _ = writeln!(
                s,
                "  {} {name} = {v:.4} at case {} ({})",
                if max { "max" } else { "min" },
                r.case,
                params.join(", ")
            );
        }
    }
    let failed: Vec<&CaseRecord> = records.iter().filter(|r| r.error.is_some()).collect();
    if !failed.is_empty() {
        let _ = writeln!(s, "\nfailed cases:");
        for r in failed.iter().take(20) {
            let _ = writeln!(s, "  case {}: {}", r.case, r.error.as_deref().unwrap_or(""));
        }
        if failed.len() > 20 {
            let _ = writeln!(s, "  ... and {} more (see results.csv)", failed.len() - 20);
        }
    }
    s
}

#[cfg(test)]
mod tests;
