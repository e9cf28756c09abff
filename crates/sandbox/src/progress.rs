//! The terminal progress bar of the long commands (`run`, `sweep`, `sensitivity`): one builder, so
//! every bar is drawn the same way and only its template differs.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Template of a simulation's bar: the position counts hundredths of a simulated second.
pub const SIMULATION: &str = "{spinner} simulating [{bar:40}] {msg} ({elapsed})";

/// Template of a study's bar: the position counts finished cases.
pub const CASES: &str =
    "{elapsed_precise} [{wide_bar}] {pos}/{len} cases  {per_sec}  ETA {eta}  {msg}";

/// A bar of `len` steps drawn on stderr with `template`; hidden when `quiet` or when stderr is not a
/// terminal, so redirected output never carries bar frames.
pub fn bar(len: u64, template: &str, quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    // The templates are the constants above; a bad one is a bug, not user input.
    let style = ProgressStyle::with_template(template)
        .expect("a valid progress template")
        .progress_chars("=> ");
    bar.set_style(style);
    bar
}
