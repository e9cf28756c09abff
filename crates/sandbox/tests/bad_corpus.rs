//! The `sandbox` binary over the committed corpus of bad files (`tests/data/bad/` at the
//! workspace root) and the bad `--set` values of the robustness review: every command ends with
//! exit code 1 and a message naming the file, the field and the problem, and writes nothing. Each
//! case is bounded by the limits it is refused by (sizes, step budgets, case budgets), so the
//! whole corpus runs in seconds.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `sandbox args...` from the workspace root with `stdin` as input.
fn sandbox(args: &[&str], stdin: &[u8]) -> Output {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_sandbox"))
        .args(args)
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn sandbox");
    // The child may exit before reading stdin: a broken pipe here is expected then.
    let _ = child.stdin.take().expect("stdin").write_all(stdin);
    child.wait_with_output().expect("wait for sandbox")
}

/// Asserts exit code 1, every `parts` in the error message, and a message of sane length.
#[track_caller]
fn refused(args: &[&str], stdin: &[u8], parts: &[&str]) -> String {
    let out = sandbox(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    for p in parts {
        assert!(err.contains(p), "{args:?}: `{p}` not in: {err}");
    }
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(err.len() < 1_000, "{args:?}: {} bytes", err.len());
    err
}

#[test]
fn bad_scenario_files_are_refused_with_file_path_and_problem() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    for (file, parts) in [
        ("truncated.json", &["`format.?`", "EOF while parsing"][..]),
        (
            "number_out_of_range.json",
            &["`contact.k_normal.value`", "number out of range", "line 76"],
        ),
        (
            "duplicate_joint.json",
            &["`astronaut.joints`", "duplicate key `ankle`"],
        ),
        (
            "wrong_type.json",
            &["`contact.k_normal.value`", "invalid type: string"],
        ),
        // 10,000 nested arrays: refused at the first one, no deep recursion.
        (
            "deep_nesting.json",
            &["`format[0]`", "invalid type: sequence"],
        ),
    ] {
        let path = format!("tests/data/bad/{file}");
        let mut parts = parts.to_vec();
        parts.push(&path);
        for cmd in [&["run", "--no-plots"][..], &["compare", "--no-plots"]] {
            let mut args = cmd.to_vec();
            args.extend(["--scenario", &path, "--out", o]);
            refused(&args, b"", &parts);
        }
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

#[test]
fn bad_values_are_refused_before_any_work() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    for (args, parts) in [
        (
            &["run", "--set", "sim.duration=1e308"][..],
            &[
                "assets/sts49.json",
                "`sim.output_interval`",
                "at most 200000",
            ][..],
        ),
        (
            &["run", "--set", "sim.output_interval=1e-300"],
            &["`sim.output_interval` = 1e-300"],
        ),
        (
            &["run", "--integrator", "rk4", "--set", "sim.rk4_dt=1e-9"],
            &[
                "`sim.rk4_dt` = 1e-9",
                "8.0000e9 RK4 steps",
                "at most 200000 steps",
            ],
        ),
        (
            &[
                "run",
                "--coupling",
                "dynamic",
                "--integrator",
                "rk4",
                "--set",
                "sim.rk4_dt=1e-9",
            ],
            &["`sim.rk4_dt` = 1e-9", "at most 50000 steps"],
        ),
        (
            &[
                "run",
                "--engine",
                "rapier",
                "--set",
                "satellite.ring.diameter=1e308",
            ],
            &["`satellite.ring.diameter`", "ring facets"],
        ),
        (
            &[
                "run",
                "--engine",
                "rapier",
                "--set",
                "sim.duration=0.0004",
                "--set",
                "sim.output_interval=0.0002",
            ],
            &[
                "assets/sts49.json",
                "`sim.duration` = 0.0004",
                "shorter than one rapier step",
            ],
        ),
        (
            &["compare", "--dt", "1e-9"],
            &["`--dt`", "rapier steps", "at most 10000000"],
        ),
    ] {
        let mut a = args.to_vec();
        a.extend(["--no-plots", "--out", o]);
        refused(&a, b"", parts);
    }
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 0);
}

#[test]
fn bad_motion_and_trajectory_csvs_name_line_and_column() {
    for (file, parts) in [
        (
            "trajectory_nan.csv",
            &[
                "trajectory csv line 3, column `q.l_ankle.roll`",
                "NaN is not finite",
            ][..],
        ),
        (
            "trajectory_huge_rate.csv",
            &[
                "trajectory csv line 3, column `qd.r_knee.pitch`",
                "1e308 rad/s is outside",
            ],
        ),
        (
            "motion_huge_angle.csv",
            &[
                "motion csv line 4, column `l_hip.roll`",
                "1e308 deg is outside",
            ],
        ),
    ] {
        let path = format!("tests/data/bad/{file}");
        let mut parts = parts.to_vec();
        parts.push(&path);
        refused(&["inverse-dynamics", "--motion", &path], b"", &parts);
    }
}

#[test]
fn geodesy_corpus_exit_codes_and_messages() {
    let read = |f: &str| std::fs::read(root().join("tests/data/bad").join(f)).unwrap();
    refused(
        &["geodesy", "to-ecef", "--degrees"],
        &read("geodesy_latitude_deg.csv"),
        &["line 1, field 1 (`lat_deg`): 100 is outside [-90, 90] degrees"],
    );
    // A byte-order mark is accepted: the same output as without it.
    let with_bom = sandbox(&["geodesy", "to-geodetic"], &read("geodesy_bom.csv"));
    let without = sandbox(&["geodesy", "to-geodetic"], b"6378137,0,0\n");
    assert!(with_bom.status.success(), "{:?}", with_bom);
    assert_eq!(with_bom.stdout, without.stdout);
    // A 10 MB line is echoed cut.
    let long = format!("1,2,{}\n", "x".repeat(10_000_000));
    let err = refused(
        &["geodesy", "to-geodetic"],
        long.as_bytes(),
        &["line 1, field 3"],
    );
    assert!(err.contains("(10000000 characters)"), "{err}");
}

#[test]
fn bad_study_files_are_refused_and_a_timed_out_case_is_recorded_as_failed() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    refused(
        &[
            "sweep",
            "tests/data/bad/study_huge_grid.json",
            "--out",
            o,
            "--quiet",
        ],
        b"",
        &[
            "tests/data/bad/study_huge_grid.json",
            "`parameters[0].linspace.n`",
            "at most",
        ],
    );
    refused(
        &[
            "sweep",
            "tests/data/bad/study_bad_timeout.json",
            "--out",
            o,
            "--quiet",
        ],
        b"",
        &["`case_timeout` = -1", "must be a number of seconds > 0"],
    );
    refused(
        &[
            "sweep",
            "tests/data/bad/study_timeout.json",
            "--out",
            o,
            "--quiet",
            "--case-timeout",
            "nan",
        ],
        b"",
        &["`--case-timeout` = NaN"],
    );
    // Both cases of a study whose budget no run can meet are recorded as failed, the sweep ends
    // (exit 0: failed cases are results), and a resume runs nothing again.
    for _ in 0..2 {
        let run = sandbox(
            &[
                "sweep",
                "tests/data/bad/study_timeout.json",
                "--out",
                o,
                "--quiet",
            ],
            b"",
        );
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let results = std::fs::read_to_string(out.path().join("results.jsonl")).unwrap();
    assert_eq!(results.lines().count(), 2, "{results}");
    for line in results.lines() {
        assert!(line.contains("case timed out"), "{line}");
        assert!(line.contains("case_timeout = 0.001 s"), "{line}");
    }
}
