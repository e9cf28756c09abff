//! Opens the replay pages that `sandbox run` and `sandbox replay` write in a real headless
//! Chromium: the page, stepped to t = 1 s by its `?t=1` query, must report the expected bodies,
//! the time and the contact state in its own state (`#replay-state`, read through `--dump-dom`),
//! and its screenshot must show a drawn scene, not a blank canvas.
//!
//! The browser is `EVA_BROWSER_BIN` or the first of `chromium`, `chromium-browser`,
//! `google-chrome`, `google-chrome-stable` on `PATH`. `.ci/run` installs Debian's `chromium` and
//! sets `EVA_BROWSER=required`, with which a missing browser fails the tests; without it they say
//! on stderr that no browser was found and check nothing.

mod common;
use common::{scratch, text};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Bodies every replay draws (the 12 segments, the right foot, bar, satellite, restraint).
const EXPECTED_OBJECTS: [&str; 16] = [
    "l_lower_leg",
    "l_upper_leg",
    "pelvis",
    "r_upper_leg",
    "r_lower_leg",
    "torso",
    "l_upper_arm",
    "l_forearm",
    "l_hand",
    "r_upper_arm",
    "r_forearm",
    "r_hand",
    "r_foot",
    "bar",
    "satellite",
    "restraint",
];
/// Simulated time of the runs, s: past the stepped-to 1 s and the first contact (0.8 s).
const DURATION: &str = "sim.duration=1.3";
/// Smallest share of the screenshot's pixels that must differ from the background: the satellite
/// alone covers far more at the default camera.
const MIN_DRAWN_FRACTION: f64 = 0.05;

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("workspace root")
}

/// The browser to use, or `None` (after saying so) when there is none and none is required.
fn browser() -> Option<PathBuf> {
    let required = std::env::var("EVA_BROWSER").is_ok_and(|v| v == "required");
    let mut candidates: Vec<PathBuf> = Vec::new();
    if let Some(b) = std::env::var_os("EVA_BROWSER_BIN") {
        candidates.push(b.into());
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ] {
        for dir in std::env::split_paths(&path) {
            candidates.push(dir.join(name));
        }
    }
    if let Some(found) = candidates.into_iter().find(|p| p.is_file()) {
        return Some(found);
    }
    let msg = "no Chromium found (EVA_BROWSER_BIN, or chromium / chromium-browser / google-chrome \
               on PATH; `apt-get install chromium`)";
    assert!(!required, "EVA_BROWSER=required: {msg}");
    eprintln!("browser tests: {msg}: the replay pages were NOT opened in a browser");
    None
}

fn sandbox(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_sandbox"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("run sandbox");
    assert!(out.status.success(), "sandbox {args:?}\n{}", text(&out));
    out
}

/// Chromium flags: headless, software WebGL (SwiftShader: no GPU on CI), a fixed window.
fn chromium(browser: &Path, profile: &Path, extra: &[String], url: &str) -> Output {
    let mut cmd = Command::new(browser);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--no-first-run",
        "--disable-extensions",
        "--hide-scrollbars",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--window-size=1000,700",
    ])
    .arg(format!("--user-data-dir={}", profile.display()))
    .args(extra)
    .arg(url);
    let out = cmd.output().expect("start the browser");
    assert!(
        out.status.success(),
        "{}\n{}",
        browser.display(),
        text(&out)
    );
    out
}

/// The page's state after it was stepped to `t` by its query.
fn page_state(browser: &Path, dir: &Path, page: &Path, t: f64) -> serde_json::Value {
    let url = format!("file://{}?t={t}", page.display());
    let out = chromium(browser, &dir.join("profile"), &["--dump-dom".into()], &url);
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom
        .find("<pre id=\"replay-state\">")
        .unwrap_or_else(|| panic!("no #replay-state in the DOM:\n{}", text(&out)))
        + "<pre id=\"replay-state\">".len();
    let end = start + dom[start..].find("</pre>").expect("end of #replay-state");
    // The DOM dump escapes the text's `&`, `<`, `>` (labels may hold them; the JSON does not).
    let json = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    serde_json::from_str(&json)
        .unwrap_or_else(|e| panic!("#replay-state is not JSON ({e}): {json}"))
}

/// Share of the screenshot's pixels that differ from its most common colour (the background),
/// and the number of distinct colours.
fn screenshot_coverage(browser: &Path, dir: &Path, page: &Path) -> (f64, usize) {
    let png_path = dir.join("shot.png");
    let url = format!("file://{}?t=1", page.display());
    chromium(
        browser,
        &dir.join("profile"),
        &[format!("--screenshot={}", png_path.display())],
        &url,
    );
    let file = std::fs::File::open(&png_path).expect("the screenshot was written");
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = decoder.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png frame");
    let channels = info.color_type.samples();
    let px: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let mut counts = std::collections::HashMap::new();
    for p in &px {
        *counts.entry(*p).or_insert(0usize) += 1;
    }
    let background = counts.values().copied().max().unwrap_or(0);
    (1.0 - background as f64 / px.len() as f64, counts.len())
}

fn names(v: &serde_json::Value) -> Vec<String> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn run_replay_opens_in_chromium_at_one_second() {
    let Some(browser) = browser() else { return };
    let dir = scratch("browser", "run");
    let run_dir = dir.join("kinematic");
    sandbox(&[
        "run",
        "--set",
        DURATION,
        "--no-plots",
        "--out",
        run_dir.to_str().expect("utf-8 path"),
    ]);
    let page = run_dir.join("replay.html");
    let state = page_state(&browser, &dir, &page, 1.0);
    assert_eq!(state["webgl"], serde_json::json!(true), "{state}");
    assert_eq!(state["t"].as_f64(), Some(1.0), "{state}");
    let frame_t = state["frame_t"][0].as_f64().expect("frame time");
    assert!((frame_t - 1.0).abs() < 1e-9, "{state}");
    assert_eq!(names(&state["objects"]), EXPECTED_OBJECTS, "{state}");
    // The published first contact is the left v-guide at 0.8 s (the calibrated gap): at 1 s the
    // left guide carries a normal force.
    assert_eq!(state["contact"][0][0], serde_json::json!(1), "{state}");
    assert!(state["f_n"][0][0].as_f64().expect("F_n") > 0.0, "{state}");
    // The two hand arrows at least (the contact ones while in contact).
    assert!(
        state["arrows_drawn"].as_u64().expect("arrows") >= 3,
        "{state}"
    );
    assert!(
        state["non_background_pixels"].as_u64().expect("pixels") > 10_000,
        "{state}"
    );
    let (coverage, colours) = screenshot_coverage(&browser, &dir, &page);
    assert!(
        coverage > MIN_DRAWN_FRACTION && colours > 50,
        "screenshot looks blank: {:.1} % drawn, {colours} colours",
        coverage * 100.0
    );
}

#[test]
fn two_runs_overlay_in_chromium() {
    let Some(browser) = browser() else { return };
    let dir = scratch("browser", "overlay");
    let a = dir.join("kinematic");
    let b = dir.join("dynamic");
    for (out, coupling) in [(&a, "kinematic"), (&b, "dynamic")] {
        sandbox(&[
            "run",
            "--coupling",
            coupling,
            "--set",
            DURATION,
            "--no-plots",
            "--out",
            out.to_str().expect("utf-8 path"),
        ]);
    }
    let page = dir.join("overlay.html");
    sandbox(&[
        "replay",
        a.to_str().expect("utf-8 path"),
        b.to_str().expect("utf-8 path"),
        "--out",
        page.to_str().expect("utf-8 path"),
    ]);
    let state = page_state(&browser, &dir, &page, 1.0);
    let runs = state["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2, "{state}");
    assert!(
        runs[0]["label"]
            .as_str()
            .is_some_and(|l| l.contains("kinematic"))
            && runs[1]["label"]
                .as_str()
                .is_some_and(|l| l.contains("dynamic")),
        "{state}"
    );
    for k in 0..2 {
        let ft = state["frame_t"][k].as_f64().expect("frame time");
        assert!((ft - 1.0).abs() < 1e-9, "run {k}: {state}");
    }
    assert_eq!(names(&state["objects"]), EXPECTED_OBJECTS, "{state}");
}
