//! Unit tests of the loader internals (the asset-level tests live in `tests/it/scenario.rs`).

use super::*;
use nalgebra::{Matrix3, Vector3};

#[test]
fn combine_parts_of_two_points_is_the_dumbbell() {
    // Two 1 kg points 2 m apart along x: CoM in the middle, I = diag(0, 2, 2).
    let zero = Matrix3::zeros();
    let (m, c, i) = combine_parts(&[
        (1.0, Vector3::new(1.0, 0.0, 0.0), zero),
        (1.0, Vector3::new(3.0, 0.0, 0.0), zero),
    ]);
    assert_eq!(m, 2.0);
    assert_eq!(c, Vector3::new(2.0, 0.0, 0.0));
    assert_eq!(i, Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)));
}

#[test]
fn canonical_text_layout() {
    let v: serde_json::Value =
        serde_json::from_str(r#"{"b": {"value": [1, 2.5], "unit": "m"}, "a": [[1, 2], [3, 4]]}"#)
            .unwrap();
    let expected = "{\n  \"b\": {\n    \"value\": [1, 2.5],\n    \"unit\": \"m\"\n  },\n  \"a\": [\n    [1, 2],\n    [3, 4]\n  ]\n}\n";
    assert_eq!(to_canonical_text(&v), expected);
}

const ASSET: &str = include_str!("../../../assets/sts49.json");

#[test]
fn asset_loads_and_is_canonical() {
    let s = Scenario::from_json_str(ASSET, "assets/sts49.json").unwrap();
    assert_eq!(s.astronaut.n_dof(), 31);
    let v: serde_json::Value = serde_json::from_str(ASSET).unwrap();
    assert_eq!(
        to_canonical_text(&v),
        ASSET,
        "assets/sts49.json is not in canonical layout"
    );
}

/// Every choice's spelling parses back to it through `FromStr` and through serde, and `Display`
/// prints that spelling.
#[test]
fn choice_spellings_round_trip_through_from_str_display_and_serde() {
    #[track_caller]
    fn check<T>(all: &[T], names: &[&str])
    where
        T: Copy
            + PartialEq
            + std::fmt::Debug
            + std::fmt::Display
            + std::str::FromStr
            + serde::Serialize
            + serde::de::DeserializeOwned,
        <T as std::str::FromStr>::Err: std::fmt::Debug,
    {
        assert_eq!(all.len(), names.len());
        for (v, name) in all.iter().zip(names) {
            assert_eq!(v.to_string(), *name);
            assert_eq!(name.parse::<T>().unwrap(), *v);
            assert_eq!(serde_json::to_string(v).unwrap(), format!("\"{name}\""));
            assert_eq!(
                serde_json::from_str::<T>(&format!("\"{name}\"")).unwrap(),
                *v
            );
        }
    }
    check(EngineKind::ALL, &["reference", "rapier"]);
    check(Coupling::ALL, &["kinematic", "dynamic"]);
    check(
        IntegratorKind::ALL,
        &["adaptive", "rk4", "dopri5", "ros2", "ros34pw2"],
    );
}

#[test]
fn unknown_choice_names_what_and_the_spellings() {
    let e = "rk5".parse::<IntegratorKind>().unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown integrator `rk5`: expected `adaptive`, `rk4`, `dopri5`, `ros2` or `ros34pw2`"
    );
}

#[test]
fn output_sample_count_is_checked_before_an_engine_allocates() {
    for (path, value) in [
        ("sim.duration", "1e308"),
        ("sim.output_interval", "1e-300"),
        ("sim.output_interval", "1e-7"),
    ] {
        let text = crate::apply_overrides(ASSET, &[(path, value)]).unwrap();
        let e = Scenario::from_json_str(&text, "assets/sts49.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("assets/sts49.json: `sim.output_interval` = ") && e.contains("200000"),
            "{path}={value}: {e}"
        );
        assert!(e.len() < 300, "{e}");
    }
    let ok = crate::apply_overrides(ASSET, &[("sim.output_interval", "8e-5")]).unwrap();
    let s = Scenario::from_json_str(&ok, "assets/sts49.json").unwrap();
    assert_eq!((s.sim.duration / s.sim.output_interval).round(), 100_000.0);
}

#[test]
fn duplicate_keys_are_rejected_with_their_path_also_through_overrides() {
    // A second, valid copy of a joint entry after the first.
    let needle = "\"joints\": {";
    let at = ASSET.find(needle).unwrap() + needle.len();
    let dup = format!("{} \"x\": 1, \"x\": 2,{}", &ASSET[..at], &ASSET[at..]);
    let e = Scenario::from_json_str(&dup, "f.json")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "f.json: `astronaut.joints`: duplicate key `x` (each key may appear once)"
    );
    let e = crate::apply_overrides(&dup, &[("contact.k_normal", "2000")])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`astronaut.joints`") && e.contains("duplicate key `x`"),
        "{e}"
    );
}

#[test]
fn step_bound_error_names_the_contact_constants_it_comes_from() {
    let text = crate::apply_overrides(ASSET, &[("contact.k_normal", "1e308")]).unwrap();
    let e = Scenario::from_json_str(&text, "assets/sts49.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`sim.max_step`") && e.contains("`contact.k_normal`"),
        "{e}"
    );
    assert!(e.len() < 400, "{e}");
}
