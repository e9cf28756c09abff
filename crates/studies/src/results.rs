//! `results.jsonl`: one case record per line, appended as cases finish, in any order.
//!
//! A write is one `write_all` of a whole line ending in `\n`, followed by a flush, so a killed sweep
//! leaves at most one torn line, and it is the last one and lacks its newline. Reading drops that
//! tail (and reports it); any other line that is not a record is corruption and an error. A finished
//! sweep is *finalised*: records sorted by case id and written anew, so the final file is the same
//! bytes however the cases were scheduled, interrupted or sharded.

use std::collections::{BTreeMap, BTreeSet};

use crate::case::{CaseRecord, CaseSpec};
use crate::error::ResultsError;

/// The usable content of a results file.
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedResults {
    pub records: Vec<CaseRecord>,
    /// Bytes of the file that hold complete records: truncate to this before appending.
    pub valid_len: usize,
    /// The torn last line, if there was one (dropped).
    pub torn_tail: Option<String>,
}

/// Read a results file's bytes. Everything after the last newline is the torn tail whatever its
/// bytes (a write cut inside a multi-byte character leaves invalid UTF-8 there); a complete line
/// that is not UTF-8 is corruption.
pub fn parse_bytes(bytes: &[u8]) -> Result<ParsedResults, ResultsError> {
    let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let text = std::str::from_utf8(&bytes[..complete]).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        ResultsError::BadLine {
            line,
            message: "not valid UTF-8".into(),
        }
    })?;
    let mut parsed = parse(text)?;
    if complete < bytes.len() {
        parsed.torn_tail = Some(String::from_utf8_lossy(&bytes[complete..]).into_owned());
    }
    Ok(parsed)
}

/// Read a results file's text.
pub fn parse(text: &str) -> Result<ParsedResults, ResultsError> {
    let mut records = Vec::new();
    let mut offset = 0;
    let mut line_no = 0;
    while offset < text.len() {
        line_no += 1;
        let rest = &text[offset..];
        let Some(nl) = rest.find('\n') else {
            return Ok(ParsedResults {
                records,
                valid_len: offset,
                torn_tail: Some(rest.to_string()),
            });
        };
        let line = &rest[..nl];
        offset += nl + 1;
        if line.trim().is_empty() {
            continue;
        }
        let record: CaseRecord = serde_json::from_str(line).map_err(|e| ResultsError::BadLine {
            line: line_no,
            message: e.to_string(),
        })?;
        if record.outcome.is_some() == record.error.is_some() {
            return Err(ResultsError::BadLine {
                line: line_no,
                message: "needs exactly one of `outcome` and `error`".into(),
            });
        }
        records.push(record);
    }
    Ok(ParsedResults {
        records,
        valid_len: offset,
        torn_tail: None,
    })
}

/// What is left to do, given the study's cases (all of them, or a shard's) and the records found.
#[derive(Clone, Debug, PartialEq)]
pub struct ResumePlan {
    /// Cases with no record yet, in case order.
    pub todo: Vec<CaseSpec>,
    /// Case ids already recorded.
    pub done: BTreeSet<u64>,
    /// The records with identical repeats dropped (the first copy kept), in file order.
    pub records: Vec<CaseRecord>,
    /// How many identical repeats were dropped.
    pub repeats: usize,
}

/// Check every record against the study and list the cases still to run. `cases` is the full case
/// list of the study (records are checked against it even outside the current shard).
pub fn plan_resume(
    all_cases: &[CaseSpec],
    selected: &[CaseSpec],
    records: &[CaseRecord],
) -> Result<ResumePlan, ResultsError> {
    plan_resume_by(
        all_cases.len(),
        |case| {
            usize::try_from(case)
                .ok()
                .and_then(|i| all_cases.get(i))
                .cloned()
        },
        selected,
        records,
    )
}

/// [`plan_resume`] with the study's cases given by a lookup (`Study::case_lookup`), so a grid is
/// never built whole. Records are checked as `merge` checks them: identical repeats of a case are
/// kept once, two different records for one case are an error naming both lines.
pub fn plan_resume_by(
    n_cases: usize,
    case_of: impl Fn(u64) -> Option<CaseSpec>,
    selected: &[CaseSpec],
    records: &[CaseRecord],
) -> Result<ResumePlan, ResultsError> {
    let mut done = BTreeSet::new();
    let mut first: BTreeMap<u64, (usize, String)> = BTreeMap::new();
    let mut kept = Vec::with_capacity(records.len());
    let mut repeats = 0;
    for (i, r) in records.iter().enumerate() {
        let line = i + 1;
        let text = r.to_line();
        if let Some((first_line, existing)) = first.get(&r.case) {
            if *existing == text {
                repeats += 1;
                continue;
            }
            return Err(ResultsError::Duplicate {
                case: r.case,
                first_line: *first_line,
                second_line: line,
            });
        }
        let Some(spec) = case_of(r.case) else {
            return Err(ResultsError::UnknownCase {
                line,
                case: r.case,
                n_cases,
            });
        };
        let expected = spec.param_map();
        if !same_params(&expected, &r.params) {
            return Err(ResultsError::ForeignCase {
                line,
                case: r.case,
                found: format!("{:?}", r.params),
                expected: format!("{expected:?}"),
            });
        }
        done.insert(r.case);
        first.insert(r.case, (line, text));
        kept.push(r.clone());
    }
    let todo = selected
        .iter()
        .filter(|c| !done.contains(&c.case))
        .cloned()
        .collect();
    Ok(ResumePlan {
        todo,
        done,
        records: kept,
        repeats,
    })
}

/// Parameters match bit for bit (they went through the same JSON round trip).
fn same_params(a: &BTreeMap<String, f64>, b: &BTreeMap<String, f64>) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|((ka, va), (kb, vb))| ka == kb && va.to_bits() == vb.to_bits())
}

/// Join record sets (shards, or a file with repeats): identical records for one case are kept
/// once, differing ones are a conflict. Sources are `(name, records)`; names go into errors.
/// Returns the records sorted by case id.
pub fn merge(sources: &[(String, Vec<CaseRecord>)]) -> Result<Vec<CaseRecord>, ResultsError> {
    let mut by_case: BTreeMap<u64, (&str, &CaseRecord, String)> = BTreeMap::new();
    for (name, records) in sources {
        for r in records {
            let line = r.to_line();
            match by_case.get(&r.case) {
                None => {
                    by_case.insert(r.case, (name, r, line));
                }
                Some((_, _, existing)) if *existing == line => {}
                Some((first, _, _)) => {
                    return Err(ResultsError::Conflict {
                        case: r.case,
                        first: first.to_string(),
                        second: name.clone(),
                    })
                }
            }
        }
    }
    Ok(by_case.into_values().map(|(_, r, _)| r.clone()).collect())
}

/// The finalised file: records sorted by case id, one line each.
pub fn to_jsonl(records: &[CaseRecord]) -> String {
    let mut sorted: Vec<&CaseRecord> = records.iter().collect();
    sorted.sort_by_key(|r| r.case);
    sorted.iter().map(|r| r.to_line()).collect()
}

#[cfg(test)]
mod tests;
