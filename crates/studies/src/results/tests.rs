//! Reading results files: torn tails, corruption, resume plans and merge conflicts.

use super::*;
use crate::case::{CaseOutcome, CaseSummary};

fn spec(case: u64, k: f64) -> CaseSpec {
    CaseSpec {
        case,
        params: vec![("contact.k_normal".into(), k)],
    }
}

fn record(case: u64, k: f64, error: Option<&str>) -> CaseRecord {
    let outcome = error.is_none().then(|| CaseOutcome {
        summary: CaseSummary {
            first_contact_s: Some(0.8),
            contact_duration_s: k / 1000.0,
            total_contact_s: 1.0,
            contact_intervals: 2,
            sat_final_vx_m_per_s: 0.01,
            spin_initial_deg_per_s: 6.0,
            spin_final_deg_per_s: 5.9,
            spin_down_deg_per_s: 0.1,
            sat_yaw_rate_deg_per_s: 0.0,
            sat_pitch_rate_deg_per_s: 0.0,
            peak_hand_force_n: 7.0,
            peak_contact_force_n: 30.0,
        },
        capture: None,
    });
    CaseRecord {
        case,
        params: spec(case, k).param_map(),
        outcome,
        error: error.map(str::to_string),
    }
}

#[test]
fn torn_last_line_is_dropped_and_reported() {
    let full = format!(
        "{}{}",
        record(0, 1.0, None).to_line(),
        record(1, 2.0, None).to_line()
    );
    let cut = full.len() - 7;
    let parsed = parse(&full[..cut]).unwrap();
    assert_eq!(parsed.records.len(), 1);
    assert_eq!(parsed.valid_len, record(0, 1.0, None).to_line().len());
    assert!(parsed.torn_tail.is_some());
    let whole = parse(&full).unwrap();
    assert_eq!(whole.records.len(), 2);
    assert_eq!(whole.valid_len, full.len());
    assert_eq!(whole.torn_tail, None);
}

#[test]
fn corrupt_complete_line_is_an_error() {
    let text = format!("{}{{\"case\": 1}}\n", record(0, 1.0, None).to_line());
    let err = parse(&text).unwrap_err();
    assert!(
        matches!(err, ResultsError::BadLine { line: 2, .. }),
        "{err}"
    );
}

#[test]
fn resume_skips_done_and_rejects_foreign_records() {
    let cases: Vec<CaseSpec> = (0..4).map(|i| spec(i, i as f64)).collect();
    let plan = plan_resume(
        &cases,
        &cases,
        &[record(2, 2.0, None), record(0, 0.0, Some("x"))],
    )
    .unwrap();
    assert_eq!(plan.todo.iter().map(|c| c.case).collect::<Vec<_>>(), [1, 3]);
    let err = plan_resume(&cases, &cases, &[record(1, 5.0, None)]).unwrap_err();
    assert!(
        matches!(err, ResultsError::ForeignCase { case: 1, .. }),
        "{err}"
    );
    let err = plan_resume(&cases, &cases, &[record(9, 9.0, None)]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "line 1: case 9 is not in the study (4 cases)"
    );
}

#[test]
fn merge_dedups_sorts_and_detects_conflicts() {
    let a = vec![record(3, 3.0, None), record(1, 1.0, None)];
    let b = vec![record(1, 1.0, None), record(0, 0.0, None)];
    let merged = merge(&[("a".into(), a.clone()), ("b".into(), b)]).unwrap();
    assert_eq!(merged.iter().map(|r| r.case).collect::<Vec<_>>(), [0, 1, 3]);
    let c = vec![record(1, 1.0, Some("diverged at t = 3 s"))];
    let err = merge(&[("a".into(), a), ("c".into(), c)]).unwrap_err();
    assert_eq!(err.to_string(), "case 1: conflicting records in a and c");
}

#[test]
fn records_round_trip_through_a_line() {
    for r in [record(5, 1234.5, None), record(6, 1.0, Some("boom"))] {
        let back: CaseRecord = serde_json::from_str(r.to_line().trim_end()).unwrap();
        assert_eq!(back, r);
    }
}

#[test]
fn resume_keeps_an_identical_repeated_record_once() {
    let cases: Vec<CaseSpec> = (0..3).map(|i| spec(i, i as f64)).collect();
    let r = record(1, 1.0, None);
    let plan = plan_resume(
        &cases,
        &cases,
        &[r.clone(), record(0, 0.0, None), r.clone()],
    )
    .unwrap();
    assert_eq!(plan.repeats, 1);
    assert_eq!(plan.records.len(), 2);
    assert_eq!(plan.todo.iter().map(|c| c.case).collect::<Vec<_>>(), [2]);
}

#[test]
fn resume_refuses_conflicting_records_for_one_case() {
    let cases: Vec<CaseSpec> = (0..3).map(|i| spec(i, i as f64)).collect();
    let err = plan_resume(
        &cases,
        &cases,
        &[
            record(1, 1.0, None),
            record(0, 0.0, None),
            record(1, 1.0, Some("boom")),
        ],
    )
    .unwrap_err();
    assert_eq!(
        err,
        ResultsError::Duplicate {
            case: 1,
            first_line: 1,
            second_line: 3
        }
    );
    assert!(err.to_string().contains("record 1 and record 3"), "{err}");
}

#[test]
fn invalid_utf8_torn_tail_is_dropped() {
    let good = record(0, 1.0, None).to_line();
    let mut bytes = good.clone().into_bytes();
    bytes.extend_from_slice(b"{\"case\": 1, \"error\": \"\xc3");
    let parsed = parse_bytes(&bytes).unwrap();
    assert_eq!(parsed.records.len(), 1);
    assert_eq!(parsed.valid_len, good.len());
    assert!(parsed.torn_tail.is_some());
    // Invalid UTF-8 inside a complete line is corruption, reported with its line.
    let mut bad = good.into_bytes();
    bad.extend_from_slice(b"\xff\n");
    let err = parse_bytes(&bad).unwrap_err();
    assert!(
        matches!(err, ResultsError::BadLine { line: 2, .. }),
        "{err}"
    );
}
