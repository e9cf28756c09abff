//! The published table covers every entry of the shipped file.

use crate::comparison::KNOWN_QUANTITIES;
use crate::Published;

const PUBLISHED: &str = include_str!("../../../assets/published.json");

#[test]
fn every_published_entry_is_known() {
    let p = Published::from_json(PUBLISHED).unwrap();
    assert_eq!(
        p.results.len(),
        KNOWN_QUANTITIES.len(),
        "entries and known quantities differ in number"
    );
    for e in &p.results {
        assert!(
            KNOWN_QUANTITIES.contains(&e.quantity.as_str()),
            "unknown quantity `{}`",
            e.quantity
        );
    }
}

#[test]
fn published_parse_error_names_the_path() {
    let bad = PUBLISHED.replacen("\"value\": 0.8", "\"value\": [0.8]", 1);
    let e = Published::from_json(&bad).unwrap_err().to_string();
    assert!(e.contains("results[0].value"), "{e}");
}

#[test]
fn ranges_parse() {
    let p = Published::from_json(PUBLISHED).unwrap();
    assert_eq!(
        p.entry("contact duration (Conclusion)")
            .unwrap()
            .value
            .range(),
        Some((5.0, 6.0))
    );
    assert_eq!(
        p.entry("contact end time").unwrap().value.range(),
        Some((6.3, 6.3))
    );
}
