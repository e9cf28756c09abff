//! Study parsing, validation messages and the case list (grid order, spaces, Latin hypercube).

use super::*;

fn study(params: &str, extra: &str) -> Result<Study, StudyError> {
    Study::from_json(&format!(
        r#"{{"name": "t", "scenario": "s.json", "engine": "reference", "coupling": "kinematic",
            "parameters": [{params}] {extra}}}"#
    ))
}

#[test]
fn grid_varies_last_parameter_fastest() {
    let s = study(
        r#"{"path": "a.x", "list": [1, 2]}, {"path": "b.y", "list": [10, 20, 30]}"#,
        "",
    )
    .unwrap();
    let cases = s.cases();
    assert_eq!(cases.len(), 6);
    let flat: Vec<(f64, f64)> = cases
        .iter()
        .map(|c| (c.params[0].1, c.params[1].1))
        .collect();
    assert_eq!(
        flat,
        [
            (1., 10.),
            (1., 20.),
            (1., 30.),
            (2., 10.),
            (2., 20.),
            (2., 30.)
        ]
    );
    assert!(cases.iter().enumerate().all(|(i, c)| c.case == i as u64));
}

#[test]
fn spaces_hit_their_ends_exactly() {
    let s = study(
        r#"{"path": "a", "linspace": {"start": 0.1, "stop": 0.7, "n": 7}},
           {"path": "b", "logspace": {"start": 100, "stop": 10000, "n": 3}}"#,
        "",
    )
    .unwrap();
    let Values::Grid(lin) = &s.parameters[0].values else {
        panic!()
    };
    let Values::Grid(log) = &s.parameters[1].values else {
        panic!()
    };
    assert_eq!(lin[0], 0.1);
    assert_eq!(lin[6], 0.7);
    // Interior points: one rounding of start + i/(n-1) (stop - start).
    assert!((lin[3] - 0.4).abs() < 1e-15);
    assert_eq!(log[0], 100.0);
    assert_eq!(log[2], 10000.0);
    // exp(ln 100 + 0.5 (ln 1e4 - ln 100)) = 1000 to a few ulps of libm.
    assert!((log[1] - 1000.0).abs() < 1e-9);
}

#[test]
fn latin_hypercube_puts_one_sample_in_every_stratum() {
    let n = 50;
    let s = study(
        r#"{"path": "a", "range": {"start": 2, "stop": 4}},
           {"path": "b", "range": {"start": 10, "stop": 1000, "log": true}}"#,
        &format!(r#", "latin_hypercube": {{"samples": {n}, "seed": 2026}}"#),
    )
    .unwrap();
    let cases = s.cases();
    assert_eq!(cases.len(), n);
    for dim in 0..2 {
        let mut seen = vec![false; n];
        for c in &cases {
            let v = c.params[dim].1;
            let u = if dim == 0 {
                (v - 2.0) / 2.0
            } else {
                (v.ln() - 10f64.ln()) / (1000f64.ln() - 10f64.ln())
            };
            let k = (u * n as f64).floor() as usize;
            assert!(!seen[k], "stratum {k} of dim {dim} hit twice");
            seen[k] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }
}

#[test]
fn latin_hypercube_is_a_function_of_the_seed() {
    let mk = |seed: u64| {
        study(
            r#"{"path": "a", "range": {"start": 0, "stop": 1}}"#,
            &format!(r#", "latin_hypercube": {{"samples": 8, "seed": {seed}}}"#),
        )
        .unwrap()
        .cases()
    };
    let bits =
        |c: Vec<CaseSpec>| -> Vec<u64> { c.iter().map(|c| c.params[0].1.to_bits()).collect() };
    assert_eq!(bits(mk(1)), bits(mk(1)));
    assert_ne!(bits(mk(1)), bits(mk(2)));
}

/// Every known-bad study asserts its exact message.
#[test]
fn bad_studies_give_clear_errors() {
    #[track_caller]
    fn check(params: &str, extra: &str, expected: &str) {
        let err = study(params, extra).unwrap_err().to_string();
        assert_eq!(err, expected);
    }
    check(
        r#"{"path": "contact.k_normal", "linspace": {"start": 1, "stop": 2, "n": 0}}"#,
        "",
        "`parameters[0].linspace.n` = 0: must be >= 1",
    );
    check(
        r#"{"path": "contact.k_normal", "logspace": {"start": 0, "stop": 2, "n": 3}}"#,
        "",
        "`parameters[0].logspace.start` = 0: must be > 0 for a logspace",
    );
    check(
        r#"{"path": "contact.k_normal", "list": [1], "linspace": {"start": 1, "stop": 2, "n": 2}}"#,
        "",
        "`parameters[0]` = {list, linspace}: needs exactly one of `list`, `linspace`, `logspace`, `range`",
    );
    check(
        r#"{"path": "contact..mu", "list": [1]}"#,
        "",
        "`parameters[0].path` = \"contact..mu\": not a scenario path (dot-separated names and array indices)",
    );
    check(
        r#"{"path": "contact.mu", "list": [1]}, {"path": "contact.mu", "list": [2]}"#,
        "",
        "`parameters[1].path` = \"contact.mu\": is swept twice",
    );
    check(
        r#"{"path": "contact.mu", "range": {"start": 0, "stop": 1}}"#,
        "",
        "`parameters[0].range` = {..}: a range needs a `latin_hypercube` block; a grid uses list/linspace/logspace",
    );
    check(
        r#"{"path": "contact.mu", "range": {"start": 1, "stop": 1}}"#,
        r#", "latin_hypercube": {"samples": 4, "seed": 1}"#,
        "`parameters[0].range.stop` = 1: must be > start (1)",
    );
    check(
        r#"{"path": "contact.mu", "list": [0.1]}"#,
        r#", "latin_hypercube": {"samples": 4, "seed": 1}"#,
        "`parameters[0]` = list: a latin_hypercube study samples ranges: use `range`",
    );
    check(
        r#"{"path": "contact.mu", "list": [0.1]}"#,
        r#", "latin_hypercube": {"samples": 0, "seed": 1}"#,
        "`parameters[0]` = list: a latin_hypercube study samples ranges: use `range`",
    );
    check(
        r#"{"path": "contact.mu", "range": {"start": 0, "stop": 1}}"#,
        r#", "latin_hypercube": {"samples": 0, "seed": 1}"#,
        "`latin_hypercube.samples` = 0: must be in 1..=10000000",
    );
    check(
        r#"{"path": "contact.mu", "list": []}"#,
        "",
        "`parameters[0].list` = []: needs at least one value",
    );
    check(
        r#"{"path": "contact.mu", "lst": [1]}"#,
        "",
        "`parameters[0].lst`: unknown field `lst`, expected one of `path`, `list`, `linspace`, `logspace`, `range` at line 2 column 55",
    );
    check(
        r#"{"path": "contact.mu", "list": [1]}"#,
        r#", "capture": {"trigger_angles_deg": [45], "radial_tolerance_m": 0, "attitude_tolerance_deg": 5}"#,
        "`capture.radial_tolerance_m` = 0: must be > 0",
    );
    check("", "", "`parameters` = []: needs at least one parameter");
    let err = Study::from_json(r#"{"name": "t", "scenario": "s.json", "engine": "mujoco"}"#)
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "`engine`: unknown variant `mujoco`, expected `reference` or `rapier` at line 1 column 54"
    );
    let err = Study::from_json(r#"{"name": "a b", "scenario": "s.json", "engine": "rapier", "coupling": "dynamic", "parameters": []}"#)
        .unwrap_err()
        .to_string();
    assert_eq!(
        err,
        "`name` = \"a b\": must be non-empty letters, digits, '_' or '-' (it names the output folder)"
    );
}

#[test]
fn paths_accept_indices() {
    for ok in [
        "a",
        "contact.k_normal",
        "initial.bar_velocity.0",
        "astronaut.joints.wrist.k.2",
    ] {
        assert!(valid_path(ok), "{ok}");
    }
    for bad in ["", ".a", "a.", "a..b", "a[1]", "a-b", "a b"] {
        assert!(!valid_path(bad), "{bad}");
    }
}

#[test]
fn grid_size_is_checked_before_the_grid_is_built() {
    for n in ["10000000000000", "18446744073709551615"] {
        let err = study(
            &format!(
                r#"{{"path": "contact.k_normal", "linspace": {{"start": 0, "stop": 1, "n": {n}}}}}"#
            ),
            "",
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("parameters[0].linspace.n"), "{err}");
        assert!(err.contains(n) && err.contains("10000000"), "{err}");
    }
    // Two axes each within the limit whose product is not.
    let err = study(
        r#"{"path": "contact.k_normal", "linspace": {"start": 0, "stop": 1, "n": 10000000}},
           {"path": "contact.b_normal", "logspace": {"start": 1, "stop": 2, "n": 10000000}}"#,
        "",
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("100000000000000 cases"), "{err}");
}

#[test]
fn shard_of_a_ten_million_case_grid_builds_only_its_cases() {
    let s = study(
        r#"{"path": "contact.k_normal", "linspace": {"start": 0, "stop": 1, "n": 10000}},
           {"path": "contact.b_normal", "logspace": {"start": 1, "stop": 100, "n": 1000}}"#,
        "",
    )
    .unwrap();
    assert_eq!(s.n_cases(), 10_000_000);
    let shard = Shard {
        index: 4_999_999,
        count: 5_000_000,
    };
    let mine = s.shard_cases(shard);
    assert_eq!(
        mine.iter().map(|c| c.case).collect::<Vec<_>>(),
        [4_999_999, 9_999_999]
    );
    let lookup = s.case_lookup();
    assert_eq!(lookup.len(), 10_000_000);
    assert_eq!(lookup.get(9_999_999).as_ref(), Some(&mine[1]));
    assert_eq!(lookup.get(10_000_000), None);
    assert_eq!(mine[1].params[0].1, 1.0);
    assert_eq!(mine[1].params[1].1, 100.0);
    // The same cases as selecting from the full list, on a grid small enough to list.
    let small = study(
        r#"{"path": "contact.k_normal", "list": [1, 2, 3]},
           {"path": "contact.b_normal", "list": [4, 5]}"#,
        "",
    )
    .unwrap();
    for count in 1..=7 {
        for index in 0..count {
            let sh = Shard { index, count };
            assert_eq!(small.shard_cases(sh), sh.select(&small.cases()));
        }
    }
}
