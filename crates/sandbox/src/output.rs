//! The output directory: every file is written atomically ([`crate::atomic`]), so a failed run
//! never leaves a half-written file behind, and the files of one command are staged together
//! ([`Staging`]), so a command that fails leaves the previous complete set or nothing new.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A directory the run writes its results into.
pub struct OutputDir {
    dir: PathBuf,
}

impl OutputDir {
    /// Creates `dir` (and its parents) if needed.
    pub fn create(dir: &Path) -> Result<Self> {
        fs::create_dir_all(dir)
            .with_context(|| format!("creating output directory {}", dir.display()))?;
        Ok(OutputDir {
            dir: dir.to_path_buf(),
        })
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// A staging directory for one command's files: a hidden directory inside this one
    /// (`.staging.*`, same filesystem), removed with whatever it holds unless
    /// [`Staging::commit`] moves its files here.
    pub fn stage(&self) -> Result<Staging> {
        let tmp = tempfile::Builder::new()
            .prefix(".staging.")
            .tempdir_in(&self.dir)
            .with_context(|| format!("creating a staging directory in {}", self.dir.display()))?;
        Ok(Staging {
            tmp,
            target: self.dir.clone(),
        })
    }
}

/// The files of one command, written (each synced) into a hidden staging directory, then renamed
/// into the output directory one by one by [`Staging::commit`] once every file is complete. A
/// command that fails before the commit (an engine error, a full disk, a plot that cannot be
/// drawn) drops the staging directory and leaves the output directory as it was. Renames within
/// one filesystem do not run out of space; a kill during the commit's renames can leave some files
/// new and some old, each complete, and a hidden `.staging.*` directory.
pub struct Staging {
    tmp: tempfile::TempDir,
    target: PathBuf,
}

impl Staging {
    /// Where the staged files go (give this to plot writers as their directory).
    pub fn path(&self) -> &Path {
        self.tmp.path()
    }

    /// Stages a text file.
    pub fn write_text(&self, name: &str, text: &str) -> Result<()> {
        crate::atomic::write(&self.tmp.path().join(name), text.as_bytes())
            .with_context(|| format!("staging {}", self.target.join(name).display()))
    }

    /// Moves every staged file (names not starting with `.`) into the output directory, replacing
    /// files of the same name, removes the files named in `stale` that this command did not
    /// produce (outputs of an earlier run that would not match this one), syncs the directory and
    /// removes the staging directory. Returns the names moved, sorted.
    pub fn commit(self, stale: &[&str]) -> Result<Vec<String>> {
        let mut names: Vec<String> = fs::read_dir(self.tmp.path())
            .with_context(|| format!("reading {}", self.tmp.path().display()))?
            .filter_map(|e| e.ok())
            .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !n.starts_with('.'))
            .collect();
        names.sort();
        for n in &names {
            let to = self.target.join(n);
            fs::rename(self.tmp.path().join(n), &to)
                .with_context(|| format!("renaming into {}", to.display()))?;
        }
        for n in stale {
            if !names.iter().any(|m| m == n) {
                let p = self.target.join(n);
                match fs::remove_file(&p) {
                    Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                        return Err(e).with_context(|| format!("removing {}", p.display()))
                    }
                    _ => {}
                }
            }
        }
        // Make the renames durable (best effort: not every filesystem syncs a directory).
        if let Ok(d) = fs::File::open(&self.target) {
            let _ = d.sync_all();
        }
        self.tmp.close().with_context(|| {
            format!(
                "removing the staging directory in {}",
                self.target.display()
            )
        })?;
        Ok(names)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn listing(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_failed_command_leaves_the_previous_outputs_and_no_staging() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutputDir::create(dir.path()).unwrap();
        fs::write(dir.path().join("a.csv"), "old a").unwrap();
        fs::write(dir.path().join("b.json"), "old b").unwrap();
        let result = (|| -> Result<()> {
            let stage = out.stage()?;
            stage.write_text("a.csv", "new a")?;
            anyhow::bail!("the engine failed after the first file");
        })();
        assert!(result.is_err());
        assert_eq!(listing(dir.path()), ["a.csv", "b.json"]);
        assert_eq!(
            fs::read_to_string(dir.path().join("a.csv")).unwrap(),
            "old a"
        );
    }

    #[test]
    fn a_commit_replaces_the_set_and_removes_stale_files() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutputDir::create(dir.path()).unwrap();
        fs::write(dir.path().join("a.csv"), "old a").unwrap();
        fs::write(dir.path().join("torques.csv"), "old torques").unwrap();
        fs::write(dir.path().join("notes.txt"), "the user's").unwrap();
        let stage = out.stage().unwrap();
        stage.write_text("a.csv", "new a").unwrap();
        fs::write(stage.path().join("plot.svg"), "<svg/>").unwrap();
        let names = stage.commit(&["torques.csv"]).unwrap();
        assert_eq!(names, ["a.csv", "plot.svg"]);
        assert_eq!(listing(dir.path()), ["a.csv", "notes.txt", "plot.svg"]);
        assert_eq!(
            fs::read_to_string(dir.path().join("a.csv")).unwrap(),
            "new a"
        );
    }
}
