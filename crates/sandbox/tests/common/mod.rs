//! Helpers shared by the sandbox's command-line test binaries.

use std::path::{Path, PathBuf};
use std::process::Output;

/// A fresh scratch directory `GROUP/NAME` under Cargo's per-target temporary directory.
pub fn scratch(group: &str, name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(group)
        .join(name);
    if dir.exists() {
        std::fs::remove_dir_all(&dir).expect("remove old scratch directory");
    }
    std::fs::create_dir_all(&dir).expect("create scratch directory");
    dir
}

/// A finished command's status, stdout and stderr, for assertion messages.
pub fn text(out: &Output) -> String {
    format!(
        "status {}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}
