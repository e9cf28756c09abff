//! `sandbox calibrate` end to end: the misfit it reports is the objective of the summary it writes,
//! the shipped calibrated variants reproduce their recorded misfit through `sandbox run`, a small
//! calibration leaves its input alone with `--skip-gap`, and a bad calibration file is named.

use std::path::{Path, PathBuf};
use std::process::Command;

use engines::calibration::config::CalibrationFile;
use engines::calibration::objective::Objective;
use report::{Published, Summary};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("workspace root")
}

fn sandbox(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sandbox"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("the sandbox binary runs")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The shipped objective.
fn objective() -> Objective {
    let root = workspace();
    let file = CalibrationFile::from_json_str(
        &read(&root.join("assets/calibration.json")),
        "assets/calibration.json",
    )
    .unwrap();
    let published = Published::from_json(&read(&root.join("assets/published.json"))).unwrap();
    Objective::new(&file, &published).unwrap()
}

/// The misfit of the `summary` object of a written `summary.json`.
fn misfit_of(summary_json: &Path) -> f64 {
    let v: serde_json::Value = serde_json::from_str(&read(summary_json)).unwrap();
    let s: Summary = serde_json::from_value(v["summary"].clone()).unwrap();
    objective().misfit(&s).total
}

/// The recorded misfit of a fit report (`fit.json` or the `.fit.json` beside a variant).
fn recorded_misfit(fit_json: &Path) -> f64 {
    let v: serde_json::Value = serde_json::from_str(&read(fit_json)).unwrap();
    v["misfit"]["total"]
        .as_f64()
        .unwrap_or_else(|| panic!("{}: no misfit.total", fit_json.display()))
}

/// Summary values go through JSON (shortest round-trip text) and back: the misfit is recomputed
/// from the same numbers, so only the summation order could differ.
const MISFIT_RTOL: f64 = 1e-12;

fn assert_same_misfit(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= MISFIT_RTOL * b.abs().max(1.0),
        "{what}: recomputed {a}, recorded {b}"
    );
}

#[test]
fn shipped_calibrated_variants_reproduce_their_misfit_through_sandbox_run() {
    for coupling in ["kinematic", "dynamic"] {
        let variant = format!("assets/sts49-calibrated-{coupling}.json");
        let fit = workspace().join(format!("assets/sts49-calibrated-{coupling}.fit.json"));
        let out = tempfile::tempdir().unwrap();
        let o = sandbox(&[
            "run",
            "--scenario",
            &variant,
            "--out",
            out.path().to_str().unwrap(),
            "--no-plots",
        ]);
        assert!(
            o.status.success(),
            "{variant}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value =
            serde_json::from_str(&read(&out.path().join("summary.json"))).unwrap();
        assert_eq!(
            v["coupling"], coupling,
            "{variant} runs in its own coupling"
        );
        assert_same_misfit(
            misfit_of(&out.path().join("summary.json")),
            recorded_misfit(&fit),
            &variant,
        );
    }
}

#[test]
fn calibrate_reports_the_misfit_of_the_summary_it_writes() {
    // A small budget on a copy of the default scenario: the fit's `summary.json` scores to the
    // misfit its `fit.json` reports, the calibrated variant loads, and with --skip-gap the input
    // is left byte for byte as it was.
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("input.json");
    let original = read(&workspace().join("assets/sts49.json"));
    std::fs::write(&input, &original).unwrap();
    let calibrated = dir.path().join("calibrated.json");
    let out = dir.path().join("out");
    let o = sandbox(&[
        "calibrate",
        "--scenario",
        input.to_str().unwrap(),
        "--skip-gap",
        "--budget",
        "11",
        "--calibrated",
        calibrated.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_same_misfit(
        misfit_of(&out.join("summary.json")),
        recorded_misfit(&out.join("fit.json")),
        "fit.json",
    );
    assert_same_misfit(
        recorded_misfit(&calibrated.with_extension("fit.json")),
        recorded_misfit(&out.join("fit.json")),
        "the report beside the variant",
    );
    let text = read(&calibrated);
    scenario::Scenario::from_json_str(&text, "calibrated.json").unwrap();
    assert!(text.contains("CALIBRATED by `sandbox calibrate`"));
    assert_eq!(
        read(&input),
        original,
        "the input is untouched with --skip-gap"
    );
    assert!(!dir.path().join("input.json.bak").exists());
}

#[test]
fn a_bad_calibration_file_is_named_with_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("calibration.json");
    let text = read(&workspace().join("assets/calibration.json")).replacen(
        "\"value\": 0.05, \"unit\": \"s\"",
        "\"value\": 0.0, \"unit\": \"s\"",
        1,
    );
    std::fs::write(&bad, text).unwrap();
    let o = sandbox(&["calibrate", "--config", bad.to_str().unwrap(), "--dry-run"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("targets[0]") && err.contains("sigma") && err.contains("> 0"),
        "{err}"
    );
    let o = sandbox(&["calibrate", "--free", "nonsense", "--dry-run"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--free nonsense") && err.contains("c_d_sign"),
        "{err}"
    );
}
