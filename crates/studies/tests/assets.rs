//! The shipped studies (`assets/studies/*.json`) and the capture criterion (`assets/capture.json`)
//! validate, and every swept path names a number in the scenario they point to.

use studies::{CaptureParams, Study};

const SCENARIO: &str = include_str!("../../../assets/sts49.json");

const STUDIES: [(&str, &str, usize); 8] = [
    (
        "compliance",
        include_str!("../../../assets/studies/compliance.json"),
        42,
    ),
    (
        "friction",
        include_str!("../../../assets/studies/friction.json"),
        11,
    ),
    (
        "bar_com",
        include_str!("../../../assets/studies/bar_com.json"),
        10,
    ),
    (
        "hand_gains",
        include_str!("../../../assets/studies/hand_gains.json"),
        30,
    ),
    (
        "approach_speed",
        include_str!("../../../assets/studies/approach_speed.json"),
        11,
    ),
    (
        "design_lhs",
        include_str!("../../../assets/studies/design_lhs.json"),
        64,
    ),
    (
        "compliance_1000",
        include_str!("../../../assets/studies/compliance_1000.json"),
        1000,
    ),
    (
        "compliance_1000_dynamic",
        include_str!("../../../assets/studies/compliance_1000_dynamic.json"),
        1000,
    ),
];

#[test]
fn shipped_studies_validate_and_name_scenario_numbers() {
    for (name, text, n_cases) in STUDIES {
        let study = Study::from_json(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(study.name, name);
        assert_eq!(study.scenario, "../sts49.json");
        assert_eq!(study.n_cases(), n_cases, "{name}");
        assert_eq!(study.cases().len(), n_cases, "{name}");
        for p in &study.parameters {
            let v = scenario::get_value(SCENARIO, &p.path)
                .unwrap_or_else(|e| panic!("{name}: {}: {e}", p.path));
            assert!(v.is_number(), "{name}: {} is {v}", p.path);
        }
    }
}

#[test]
fn shipped_capture_criterion_validates() {
    let c = CaptureParams::from_json(include_str!("../../../assets/capture.json")).unwrap();
    assert_eq!(c.trigger_angles.len(), 4);
    // The first trigger must lie beyond the 5-6 s of contact at 1 rpm the paper says fell short
    // (36 deg of spin at 6 deg/s): the criterion must be able to reproduce that failure.
    assert!(c.trigger_angles[0].to_degrees() > 36.0);
}

#[test]
fn shipped_recommendations_validate_and_report_every_variant() {
    use studies::recommend::RawRecommendations;
    let rec =
        RawRecommendations::from_json(include_str!("../../../assets/studies/recommendations.json"))
            .unwrap();
    assert_eq!(rec.recommendations.len(), 4);
    let cases = rec.cases();
    let n_variants: usize = rec.recommendations.iter().map(|r| r.variants.len()).sum();
    assert_eq!(cases.len(), 1 + n_variants);
    assert!(
        cases[0].params.is_empty(),
        "case 0 is the as-flown baseline"
    );
    for c in &cases {
        for (p, _) in &c.params {
            let v = scenario::get_value(SCENARIO, p).unwrap_or_else(|e| panic!("{p}: {e}"));
            assert!(v.is_number(), "{p}");
        }
    }
    // With every case failed the report still names each recommendation and each failure.
    let records: Vec<_> = cases
        .iter()
        .map(|c| studies::sweep::run_case(&|_: &studies::CaseSpec| Err("no engine".to_string()), c))
        .collect();
    let text = rec.report(&records);
    for r in &rec.recommendations {
        assert!(text.contains(&r.name));
    }
    assert_eq!(text.matches("failed: no engine").count(), n_variants + 1);
}

#[test]
fn recommendations_reject_unknown_metrics() {
    use studies::recommend::RawRecommendations;
    let err = RawRecommendations::from_json(
        r#"{"scenario": "s.json", "engine": "reference", "coupling": "kinematic",
            "recommendations": [{"name": "x", "paper": "y", "metrics": ["speed"],
            "variants": [{"label": "a", "overrides": {"contact.mu": 0}}]}]}"#,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.starts_with(
            "`recommendations[0].metrics[0]` = \"speed\": not a metric (one of first_contact_s, "
        ),
        "{err}"
    );
}
