//! The results table: quoting of parameter paths and error messages, read back by a CSV reader.

use std::collections::BTreeMap;

use super::*;

fn failed(case: u64, params: &[(&str, f64)], error: &str) -> CaseRecord {
    CaseRecord {
        case,
        params: params
            .iter()
            .map(|(k, v)| (k.to_string(), *v))
            .collect::<BTreeMap<_, _>>(),
        outcome: None,
        error: Some(error.to_string()),
    }
}

#[test]
fn fields_with_commas_quotes_and_newlines_round_trip() {
    let path = "weird,path \"x\"";
    let error = "panicked: \"bad\" value, at t = 1.5 s\nsecond line";
    let records = [
        failed(0, &[(path, 0.25)], error),
        failed(1, &[(path, -1e-300)], "plain"),
    ];
    let text = to_csv(&records, &[path.to_string()]);
    // The quoted header field doubles its quotes; plain fields stay bare.
    assert!(
        text.starts_with("case,\"weird,path \"\"x\"\"\",first_contact_s,"),
        "{text}"
    );
    assert!(text.ends_with(",plain\n"), "{text}");

    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().expect("header").clone();
    assert_eq!(header.len(), 2 + outcome_columns().len());
    assert_eq!(&header[1], path);
    assert_eq!(&header[header.len() - 1], "error");
    let rows: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>().expect("rows");
    assert_eq!(rows.len(), 2);
    assert_eq!(&rows[0][0], "0");
    assert_eq!(
        rows[0][1].parse::<f64>().unwrap().to_bits(),
        0.25f64.to_bits()
    );
    assert_eq!(
        rows[1][1].parse::<f64>().unwrap().to_bits(),
        (-1e-300f64).to_bits()
    );
    // A failed case has no outcome: every metric cell is empty.
    assert!(rows[0]
        .iter()
        .skip(2)
        .take(header.len() - 3)
        .all(str::is_empty));
    assert_eq!(&rows[0][header.len() - 1], error);
    assert_eq!(&rows[1][header.len() - 1], "plain");
}
