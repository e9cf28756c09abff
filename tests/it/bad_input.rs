//! The standing bad-input suite: seeded mutations of the STS-49 scenario and of the committed
//! study files (wrong types, magnitudes from subnormal to 1e308, NaN and infinities, missing and
//! duplicate keys, deep nesting, huge arrays) through loading and, for the scenarios that
//! validate, a short run on both engines under a wall-clock budget. Nothing may panic; every
//! rejection must name the file and a path; every run must end (the engines' step budgets and the
//! deadline bound it, no timed assertion here). The CLI over the corpus of bad files
//! (`tests/data/bad/`) is `crates/sandbox/tests/bad_corpus.rs`.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use scenario::{Coupling, EngineKind, Scenario};
use serde_json::{json, Value};
use studies::prng::Xoshiro256StarStar;
use studies::{Study, StudyError};

const ASSET: &str = include_str!("../../assets/sts49.json");
const STUDIES: [&str; 3] = [
    include_str!("../../assets/studies/compliance.json"),
    include_str!("../../assets/studies/design_lhs.json"),
    include_str!("../../assets/studies/friction.json"),
];
const ORIGIN: &str = "mutated.json";
/// Scenario mutations per run of the suite, and study mutations.
const SCENARIO_CASES: u64 = 240;
const STUDY_CASES: u64 = 160;
/// Simulated time of the runs of valid mutations, s (the scenario's own when the mutation is in
/// `sim`).
const RUN_DURATION_S: f64 = 0.2;
/// Wall-clock budget of one run: the engines check it before every step.
const RUN_BUDGET: Duration = Duration::from_secs(3);

/// One step of a path into a JSON value.
#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn path_text(path: &[Step]) -> String {
    path.iter()
        .map(|s| match s {
            Step::Key(k) => k.clone(),
            Step::Index(i) => i.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// Every node's path, depth first (the root excluded).
fn all_paths(v: &Value, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match v {
        Value::Object(m) => {
            for (k, c) in m {
                prefix.push(Step::Key(k.clone()));
                out.push(prefix.clone());
                all_paths(c, prefix, out);
                prefix.pop();
            }
        }
        Value::Array(a) => {
            for (i, c) in a.iter().enumerate() {
                prefix.push(Step::Index(i));
                out.push(prefix.clone());
                all_paths(c, prefix, out);
                prefix.pop();
            }
        }
        _ => {}
    }
}

fn node<'a>(root: &'a Value, path: &[Step]) -> &'a Value {
    path.iter().fold(root, |v, s| match s {
        Step::Key(k) => &v[k.as_str()],
        Step::Index(i) => &v[*i],
    })
}

fn node_mut<'a>(root: &'a mut Value, path: &[Step]) -> &'a mut Value {
    path.iter().fold(root, |v, s| match s {
        Step::Key(k) => &mut v[k.as_str()],
        Step::Index(i) => &mut v[*i],
    })
}

/// Magnitudes from the smallest subnormal to the largest finite double.
const MAGNITUDES: [f64; 12] = [
    5e-324, 2.2e-308, 1e-300, 1e-12, 0.0, -1.0, -0.0, 1e-3, 1e6, 1e12, 1e308, -1e308,
];

/// One mutation of `root` drawn from `rng`: returns the text and a description. Some mutations
/// are textual (NaN, duplicate keys, deep nesting), placed through a marker string.
fn mutate(root: &Value, rng: &mut Xoshiro256StarStar) -> (String, String) {
    let mut v = root.clone();
    let mut paths = Vec::new();
    all_paths(&v, &mut Vec::new(), &mut paths);
    // Numbers are where the physics is: draw them more often than other nodes.
    let numbers: Vec<&Vec<Step>> = paths.iter().filter(|p| node(root, p).is_number()).collect();
    let pick = |rng: &mut Xoshiro256StarStar, from: &[&Vec<Step>]| -> Vec<Step> {
        from[rng.next_below(from.len() as u64) as usize].clone()
    };
    let all: Vec<&Vec<Step>> = paths.iter().collect();
    let kind = rng.next_below(9);
    let path = if kind <= 2 && !numbers.is_empty() {
        pick(rng, &numbers)
    } else {
        pick(rng, &all)
    };
    let at = path_text(&path);
    const MARK: &str = "\u{1}MARK\u{1}";
    let mut replace_text: Option<String> = None;
    let what = match kind {
        0 | 1 => {
            let m = MAGNITUDES[rng.next_below(MAGNITUDES.len() as u64) as usize];
            *node_mut(&mut v, &path) = json!(m);
            format!("`{at}` = {m:e}")
        }
        2 => {
            let text = ["NaN", "Infinity", "-Infinity", "1e999", "nan"][rng.next_below(5) as usize];
            *node_mut(&mut v, &path) = json!(MARK);
            replace_text = Some(text.into());
            format!("`{at}` = {text}")
        }
        3 => {
            let t = [
                json!("text"),
                json!(true),
                Value::Null,
                json!([]),
                json!({}),
                json!([1, 2]),
                json!(-7),
            ];
            let new = t[rng.next_below(t.len() as u64) as usize].clone();
            let shown = new.to_string();
            *node_mut(&mut v, &path) = new;
            format!("`{at}` = {shown} (type)")
        }
        4 => {
            // Remove the key (or array element) at `path`.
            let (last, parent) = path.split_last().expect("paths are not the root");
            match (node_mut(&mut v, parent), last) {
                (Value::Object(m), Step::Key(k)) => {
                    m.remove(k);
                }
                (Value::Array(a), Step::Index(i)) => {
                    a.remove(*i);
                }
                _ => unreachable!("a path step matches its parent's kind"),
            }
            format!("`{at}` removed")
        }
        5 => {
            // A second copy of the key at `path` in its object (textual: a map cannot hold it).
            let (last, parent) = path.split_last().expect("paths are not the root");
            match (node_mut(&mut v, parent), last) {
                (Value::Object(m), Step::Key(k)) => {
                    let copy = m[k].clone();
                    m.insert(MARK.into(), copy);
                    replace_text = Some(format!("\"{k}\""));
                    format!("`{at}` duplicated")
                }
                (node, _) => {
                    *node = json!(MARK);
                    replace_text = Some("[".repeat(300) + &"]".repeat(300));
                    format!("`{}` nested 300 deep", path_text(parent))
                }
            }
        }
        6 => {
            let depth = [129, 5_000, 100_000][rng.next_below(3) as usize];
            *node_mut(&mut v, &path) = json!(MARK);
            replace_text = Some("[".repeat(depth) + &"]".repeat(depth));
            format!("`{at}` nested {depth} deep")
        }
        7 => {
            let n = [1_000, 1_000_000][rng.next_below(2) as usize];
            *node_mut(&mut v, &path) = Value::Array(vec![json!(0.5); n]);
            format!("`{at}` = array of {n}")
        }
        _ => {
            // Two numbers at once at extreme magnitudes.
            let mut shown = Vec::new();
            for _ in 0..2 {
                if numbers.is_empty() {
                    break;
                }
                let p = pick(rng, &numbers);
                let m = MAGNITUDES[rng.next_below(MAGNITUDES.len() as u64) as usize];
                *node_mut(&mut v, &p) = json!(m);
                shown.push(format!("`{}` = {m:e}", path_text(&p)));
            }
            shown.join(", ")
        }
    };
    let mut text = serde_json::to_string(&v).expect("a Value serialises");
    if let Some(r) = replace_text {
        let marked = serde_json::to_string(MARK).expect("a string serialises");
        text = text.replacen(&marked, &r, 1);
    }
    (text, what)
}

/// The scenario value with its run shortened to [`RUN_DURATION_S`].
fn short_run(mut v: Value) -> Value {
    v["sim"]["duration"]["value"] = json!(RUN_DURATION_S);
    v
}

/// Runs `s` on `engine` in `coupling` under [`RUN_BUDGET`]; an error is a message.
fn budgeted_run(engine: EngineKind, coupling: Coupling, s: &Scenario) -> Result<usize, String> {
    let deadline = Instant::now() + RUN_BUDGET;
    engines::sweep_trajectory_within(engine, coupling, s, Some(deadline)).map(|t| t.samples.len())
}

#[test]
fn seeded_scenario_mutations_load_or_are_refused_with_a_path_and_runs_end() {
    let base = short_run(serde_json::from_str(ASSET).expect("the asset is JSON"));
    let (mut refused, mut ran, mut run_errors) = (0, 0, 0);
    for seed in 0..SCENARIO_CASES {
        let mut rng = Xoshiro256StarStar::seed_from_u64(0x5eed_0000 + seed);
        let (text, what) = mutate(&base, &mut rng);
        let loaded = catch_unwind(AssertUnwindSafe(|| Scenario::from_json_str(&text, ORIGIN)))
            .unwrap_or_else(|_| panic!("seed {seed}: {what}: loading panicked"));
        let s = match loaded {
            Err(e) => {
                let msg = e.to_string();
                assert!(
                    msg.starts_with(&format!("{ORIGIN}: `")),
                    "seed {seed}: {what}: the rejection names no file and path: {msg}"
                );
                assert!(
                    msg.len() < 2_000,
                    "seed {seed}: {what}: {} bytes",
                    msg.len()
                );
                refused += 1;
                continue;
            }
            Ok(s) => s,
        };
        let coupling = if seed % 4 == 3 {
            Coupling::Dynamic
        } else {
            Coupling::Kinematic
        };
        for engine in [EngineKind::Reference, EngineKind::Rapier] {
            let r = catch_unwind(AssertUnwindSafe(|| budgeted_run(engine, coupling, &s)))
                .unwrap_or_else(|_| {
                    panic!("seed {seed}: {what}: {engine:?} {coupling:?} panicked")
                });
            ran += 1;
            match r {
                Ok(n) => assert!(n >= 1, "seed {seed}: {what}: an empty trajectory"),
                Err(e) => {
                    assert!(!e.is_empty(), "seed {seed}: {what}: an empty error");
                    assert!(e.len() < 2_000, "seed {seed}: {what}: {} bytes", e.len());
                    run_errors += 1;
                }
            }
        }
    }
    // The generator must exercise both sides: most mutations are refused, some run.
    assert!(refused > SCENARIO_CASES / 3, "only {refused} refused");
    assert!(ran >= 20, "only {ran} runs");
    eprintln!(
        "{SCENARIO_CASES} scenario mutations: {refused} refused, {ran} runs, {run_errors} ended \
         with an error"
    );
}

/// The path a study error names (`Syntax` from serde, `Invalid` from validation).
fn study_error_path(e: &StudyError) -> &str {
    match e {
        StudyError::Syntax { path, .. } => path,
        StudyError::Invalid { field, .. } => field,
    }
}

#[test]
fn seeded_study_mutations_load_or_are_refused_with_a_path() {
    let bases: Vec<Value> = STUDIES
        .iter()
        .map(|t| serde_json::from_str(t).expect("committed studies are JSON"))
        .collect();
    let (mut refused, mut valid) = (0, 0);
    for seed in 0..STUDY_CASES {
        let mut rng = Xoshiro256StarStar::seed_from_u64(0x57d7_0000 + seed);
        let base = &bases[(seed % bases.len() as u64) as usize];
        let (text, what) = mutate(base, &mut rng);
        let loaded = catch_unwind(AssertUnwindSafe(|| Study::from_json(&text)))
            .unwrap_or_else(|_| panic!("seed {seed}: {what}: loading panicked"));
        match loaded {
            Err(e) => {
                assert!(
                    !study_error_path(&e).is_empty(),
                    "seed {seed}: {what}: the rejection names no path: {e}"
                );
                assert!(e.to_string().len() < 2_000, "seed {seed}: {what}");
                refused += 1;
            }
            Ok(study) => {
                valid += 1;
                let n = study.n_cases();
                assert!(
                    n <= studies::study::MAX_CASES,
                    "seed {seed}: {what}: {n} cases"
                );
                // A grid's cases are computed from their id, never built all at once.
                if matches!(study.design, studies::study::Design::Grid) && n > 0 {
                    let lookup = study.case_lookup();
                    for id in [0, n as u64 - 1] {
                        let case = lookup.get(id).expect("an id below n_cases");
                        assert_eq!(case.case, id);
                        assert!(case.params.iter().all(|(_, v)| v.is_finite()));
                    }
                }
            }
        }
    }
    assert!(refused > STUDY_CASES / 3, "only {refused} refused");
    assert!(valid > 0, "no mutation was valid");
    eprintln!("{STUDY_CASES} study mutations: {refused} refused, {valid} valid");
}

#[test]
fn the_mutations_are_a_pure_function_of_the_seed() {
    let base: Value = serde_json::from_str(ASSET).expect("JSON");
    for seed in [1, 17, 400] {
        let a = mutate(&base, &mut Xoshiro256StarStar::seed_from_u64(seed));
        let b = mutate(&base, &mut Xoshiro256StarStar::seed_from_u64(seed));
        assert_eq!(a, b);
    }
    // Re-serialising reorders keys but changes nothing else: the unmutated short-run scenario
    // loads, so a refusal in the suite comes from its mutation.
    let untouched = serde_json::to_string(&short_run(base)).expect("serialises");
    Scenario::from_json_str(&untouched, ORIGIN).expect("the untouched asset loads");
}
