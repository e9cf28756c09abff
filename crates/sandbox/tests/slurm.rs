//! Runs the shipped Slurm recipe (`examples/slurm/sweep.sbatch`, `merge.sh`) on a real Slurm
//! cluster and requires the merged shards to be byte-identical to the same study run unsharded.
//!
//! The cluster is whatever `SLURM_CONF` (or Slurm's default configuration) names; `.ci/run` starts
//! a single-node one with `scripts/slurm-local.sh` and sets `EVA_SLURM=required`. With that
//! variable a cluster that does not answer fails the tests with the daemons' logs. Without it the
//! tests do not submit anything (a machine without Slurm, or a login node whose queue may take
//! hours) and say so on stderr, past the test harness's output capture.

mod common;
use common::{scratch, text};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Once;
use std::thread::sleep;
use std::time::{Duration, Instant};

/// The shipped study whose shards run long enough to be cancelled mid-run: 1,000 cases of about
/// 10 ms each, so a shard of a 3-task array runs for about 3 s on one CPU.
const LONG_STUDY: &str = "assets/studies/compliance_1000.json";
/// A small shipped study (11 cases, well under a second in all) for the dependent merge.
const SMALL_STUDY: &str = "assets/studies/friction.json";
const SHARDS: usize = 3;
/// The task cancelled mid-run and resubmitted.
const CANCELLED: usize = 1;
/// Bound on every wait for the scheduler. The whole array needs a few seconds of CPU; beyond this
/// the cluster is stuck (node down, job held) and the test fails with the logs instead of hanging.
const TIMEOUT: Duration = Duration::from_secs(300);
const POLL: Duration = Duration::from_millis(20);

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("workspace root")
}

fn sandbox() -> &'static str {
    env!("CARGO_BIN_EXE_sandbox")
}

/// The tail of every log of the local cluster (`EVA_SLURM_DIR/log`), and what `sinfo` says.
fn daemon_logs() -> String {
    let mut s = String::new();
    match std::env::var_os("EVA_SLURM_DIR") {
        None => s.push_str("EVA_SLURM_DIR is not set: no daemon logs to show\n"),
        Some(dir) => {
            let log_dir = Path::new(&dir).join("log");
            let mut logs: Vec<PathBuf> = std::fs::read_dir(&log_dir)
                .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
                .unwrap_or_default();
            logs.sort();
            if logs.is_empty() {
                let _ = writeln!(s, "no logs in {}", log_dir.display());
            }
            for log in logs {
                let body = std::fs::read_to_string(&log).unwrap_or_default();
                let lines: Vec<&str> = body.lines().collect();
                let tail = &lines[lines.len().saturating_sub(40)..];
                let _ = writeln!(s, "===== {} (last 40 lines) =====", log.display());
                for line in tail {
                    let _ = writeln!(s, "{line}");
                }
            }
        }
    }
    if let Ok(out) = Command::new("sinfo").arg("-N").arg("-l").output() {
        let _ = writeln!(s, "===== sinfo -N -l =====\n{}", text(&out));
    }
    s
}

/// Whether to run: `Some(())` with a cluster that answers; `None` (after saying why) when
/// `EVA_SLURM` is not set. With `EVA_SLURM=required` a cluster that does not answer is a failure.
fn cluster() -> Option<()> {
    match std::env::var("EVA_SLURM").as_deref() {
        Ok("required") => {}
        Ok(other) => panic!("EVA_SLURM = `{other}`: the only value is `required`"),
        Err(_) => {
            // Written to the process's stderr, not through `eprintln!`, so the test harness's
            // capture does not hide it when the test passes.
            let why = if Command::new("sbatch").arg("--version").output().is_ok() {
                "EVA_SLURM is not set (this machine has sbatch: start a cluster with \
                 `scripts/slurm-local.sh start` or use yours, then set EVA_SLURM=required)"
            } else {
                "no Slurm on this machine (sbatch not found) and EVA_SLURM is not set"
            };
            static SAID: Once = Once::new();
            SAID.call_once(|| {
                let _ = writeln!(
                    std::io::stderr(),
                    "slurm tests did not run: {why}; see docs/scale-out.md"
                );
            });
            return None;
        }
    }
    if let Some(conf) = std::env::var_os("SLURM_CONF") {
        // scontrol would retry a missing configuration file for a minute before saying so.
        if !Path::new(&conf).is_file() {
            panic!(
                "EVA_SLURM=required but SLURM_CONF = {} is not a file (the cluster did not \
                 start?)\n{}",
                Path::new(&conf).display(),
                daemon_logs()
            );
        }
    }
    let ping = Command::new("scontrol").arg("ping").output();
    match ping {
        Ok(out) if out.status.success() && String::from_utf8_lossy(&out.stdout).contains("UP") => {
            Some(())
        }
        Ok(out) => panic!(
            "EVA_SLURM=required but slurmctld does not answer (`scontrol ping`: {})\n{}",
            text(&out),
            daemon_logs()
        ),
        Err(e) => panic!(
            "EVA_SLURM=required but `scontrol` cannot run ({e}): install slurm-wlm and munge\n{}",
            daemon_logs()
        ),
    }
}

/// Runs a Slurm command (or anything else) from the workspace root; panics with its output and
/// the daemon logs when it fails.
fn run(program: &str, args: &[&str]) -> String {
    let out = Command::new(program)
        .args(args)
        .current_dir(workspace())
        .env("SANDBOX", sandbox())
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    if !out.status.success() {
        panic!(
            "`{program} {}` failed: {}\n{}",
            args.join(" "),
            text(&out),
            daemon_logs()
        );
    }
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `sbatch --parsable ARGS...`: the new job's id.
fn sbatch(args: &[&str]) -> String {
    let mut all = vec!["--parsable"];
    all.extend_from_slice(args);
    let id = run("sbatch", &all);
    // --parsable prints `id` or `id;cluster`.
    id.trim().split(';').next().unwrap_or_default().to_string()
}

/// `(array task id or "-", state)` of every task of a job, from `scontrol show job`.
fn states(job: &str) -> Vec<(String, String)> {
    let out = run("scontrol", &["show", "job", "--oneliner", job]);
    out.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let field = |key: &str| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(key))
                    .unwrap_or("-")
                    .to_string()
            };
            (field("ArrayTaskId="), field("JobState="))
        })
        .collect()
}

fn finished(state: &str) -> bool {
    !matches!(
        state,
        "PENDING" | "CONFIGURING" | "RUNNING" | "COMPLETING" | "SUSPENDED" | "REQUEUED"
    )
}

/// Everything a failure message needs: the job's state, its output files and the daemon logs.
fn diagnose(job: &str, logs: &Path) -> String {
    let mut s = format!("job {job}: {:?}\n", states(job));
    if let Ok(entries) = std::fs::read_dir(logs) {
        let mut files: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.sort();
        for f in files {
            let body = std::fs::read_to_string(&f).unwrap_or_default();
            let _ = writeln!(s, "===== {} =====\n{body}", f.display());
        }
    }
    s + &daemon_logs()
}

/// Waits (bounded) until no task of `job` is pending or running; returns the final states.
fn wait(job: &str, logs: &Path) -> Vec<(String, String)> {
    let start = Instant::now();
    loop {
        let now = states(job);
        if now.iter().all(|(_, state)| finished(state)) {
            return now;
        }
        if start.elapsed() > TIMEOUT {
            panic!(
                "job {job} not finished after {TIMEOUT:?}\n{}",
                diagnose(job, logs)
            );
        }
        sleep(POLL * 10);
    }
}

#[track_caller]
fn assert_completed(job: &str, states: &[(String, String)], logs: &Path) {
    if states.iter().any(|(_, state)| state != "COMPLETED") {
        panic!("job {job} did not complete\n{}", diagnose(job, logs));
    }
}

/// The study run unsharded, without Slurm (`sandbox sweep STUDY --out DIR`), into `dir`.
fn unsharded(study: &str, dir: &Path) {
    let out = dir.to_str().expect("utf-8 path");
    run(sandbox(), &["sweep", study, "--out", out, "--quiet"]);
}

/// Complete lines (records) in a results file; a torn last line left by a kill is not counted.
fn records(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.matches('\n').count())
        .unwrap_or(0)
}

/// Every file `merge` wrote equals the unsharded run's file of the same name, byte for byte, and
/// neither directory has a file the other lacks. A sweep's `*.fingerprint` (what its resume checks
/// against, written by `sweep` beside its results file, not by `merge`) is not a result and is left
/// out.
#[track_caller]
fn assert_same_bytes(merged: &Path, unsharded: &Path) {
    let names = |dir: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("read output directory")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .filter(|n| !n.ends_with(".fingerprint"))
            .collect();
        v.sort();
        v
    };
    let (a, b) = (names(merged), names(unsharded));
    assert_eq!(a, b, "merged vs unsharded file names");
    assert!(a.iter().any(|n| n == "results.jsonl"), "no results.jsonl");
    for name in &a {
        let x = std::fs::read(merged.join(name)).expect("read merged file");
        let y = std::fs::read(unsharded.join(name)).expect("read unsharded file");
        assert!(
            x == y,
            "{name}: merged shards differ from the unsharded run"
        );
    }
}

#[test]
fn array_with_a_cancelled_task_resumed_merges_to_the_unsharded_bytes() {
    let Some(()) = cluster() else { return };
    let dir = scratch("slurm", "cancel_resume");
    let (shards, logs, merged) = (dir.join("shards"), dir.join("logs"), dir.join("merged"));
    std::fs::create_dir_all(&logs).expect("create log directory");
    let reference = dir.join("unsharded");
    unsharded(LONG_STUDY, &reference);
    let n_cases = records(&reference.join("results.jsonl"));
    let in_shard = (0..n_cases).filter(|c| c % SHARDS == CANCELLED).count();

    let (shards_s, merged_s) = (
        shards.to_str().expect("utf-8 path"),
        merged.to_str().expect("utf-8 path"),
    );
    let n = SHARDS.to_string();
    let output = format!("--output={}/%A_%a.out", logs.display());
    let sweep = "examples/slurm/sweep.sbatch";
    let array = format!("--array=0-{}", SHARDS - 1);
    let job = sbatch(&[&array, &output, sweep, LONG_STUDY, shards_s, &n]);

    // Cancel one task once a quarter of its shard is written, long before it has finished.
    let shard_file = shards.join(format!("results-shard-{CANCELLED}-of-{SHARDS}.jsonl"));
    let task = format!("{job}_{CANCELLED}");
    let cancel_at = in_shard / 4;
    let start = Instant::now();
    while records(&shard_file) < cancel_at {
        if start.elapsed() > TIMEOUT {
            panic!(
                "{task} wrote fewer than {cancel_at} cases in {TIMEOUT:?}\n{}",
                diagnose(&job, &logs)
            );
        }
        sleep(POLL);
    }
    run("scancel", &[&task]);
    let after_cancel = wait(&job, &logs);
    let kept = records(&shard_file);
    assert!(
        (cancel_at..in_shard).contains(&kept),
        "{task} was not cancelled mid-run: {kept} of {in_shard} cases written"
    );
    let expected: Vec<(String, String)> = (0..SHARDS)
        .map(|i| {
            let state = if i == CANCELLED {
                "CANCELLED"
            } else {
                "COMPLETED"
            };
            (i.to_string(), state.to_string())
        })
        .collect();
    let mut got = after_cancel;
    got.sort();
    assert_eq!(got, expected, "{}", diagnose(&job, &logs));

    // Resubmit only the cancelled index: the shard resumes from the cases it kept.
    let again = format!("--array={CANCELLED}");
    let rerun = sbatch(&[&again, &output, sweep, LONG_STUDY, shards_s, &n]);
    let rerun_states = wait(&rerun, &logs);
    assert_completed(&rerun, &rerun_states, &logs);
    let rerun_log = std::fs::read_to_string(logs.join(format!("{rerun}_{CANCELLED}.out")))
        .expect("resubmitted task's output");
    let resumed = format!(
        "{in_shard} cases in shard {CANCELLED}/{SHARDS} of {n_cases}, \
         {kept} already done, {} to run",
        in_shard - kept
    );
    assert!(
        rerun_log.contains(&resumed),
        "the resubmitted task did not resume ({resumed}): {rerun_log}"
    );

    run(
        "bash",
        &[
            "examples/slurm/merge.sh",
            LONG_STUDY,
            shards_s,
            merged_s,
            &n,
        ],
    );
    assert_same_bytes(&merged, &reference);
}

#[test]
fn merge_as_a_dependent_job_matches_the_unsharded_bytes() {
    let Some(()) = cluster() else { return };
    let dir = scratch("slurm", "dependent_merge");
    let (shards, logs, merged) = (dir.join("shards"), dir.join("logs"), dir.join("merged"));
    std::fs::create_dir_all(&logs).expect("create log directory");
    let reference = dir.join("unsharded");
    unsharded(SMALL_STUDY, &reference);

    let (shards_s, merged_s) = (
        shards.to_str().expect("utf-8 path"),
        merged.to_str().expect("utf-8 path"),
    );
    let n = SHARDS.to_string();
    let output = format!("--output={}/%A_%a.out", logs.display());
    let array = format!("--array=0-{}", SHARDS - 1);
    let sweep = "examples/slurm/sweep.sbatch";
    let job = sbatch(&[&array, &output, sweep, SMALL_STUDY, shards_s, &n]);
    let dependency = format!("--dependency=afterok:{job}");
    let merge_output = format!("--output={}/merge-%j.out", logs.display());
    let merge = sbatch(&[
        &dependency,
        &merge_output,
        "examples/slurm/merge.sh",
        SMALL_STUDY,
        shards_s,
        merged_s,
        &n,
    ]);
    // The merge job starts only after every task of the array succeeded, so once it has
    // finished the array has too.
    let merge_states = wait(&merge, &logs);
    assert_completed(&merge, &merge_states, &logs);
    let array_states = wait(&job, &logs);
    assert_completed(&job, &array_states, &logs);
    assert_eq!(array_states.len(), SHARDS, "array tasks: {array_states:?}");
    assert_same_bytes(&merged, &reference);
}

/// `docs/scale-out.md` quotes both recipe files whole; the quotes stay equal to the files.
#[test]
fn docs_quote_the_shipped_recipe_files() {
    let read = |path: PathBuf| {
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    let doc = read(workspace().join("docs/scale-out.md"));
    for name in ["sweep.sbatch", "merge.sh"] {
        let file = read(workspace().join("examples/slurm").join(name));
        let quote = format!("`examples/slurm/{name}`:\n\n```bash\n{file}```\n");
        assert!(
            doc.contains(&quote),
            "docs/scale-out.md does not quote examples/slurm/{name} as it is"
        );
    }
}
