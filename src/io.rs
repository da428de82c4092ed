//! Outputs written whole or not at all (the ground floor: every layer that writes uses it).
//!
//! - [`write_atomic`]: one file, rendered in memory, written to a temporary beside it and
//!   renamed into place;
//! - [`Staged`]: an output folder: everything goes into a staging folder beside the target,
//!   which is then renamed into place (a previous output of blastlab's is replaced whole, so
//!   a rerun leaves no stale files; a folder blastlab did not write is never replaced).

use std::path::{Path, PathBuf};

/// The marker file of a folder blastlab wrote.
pub const MARKER: &str = ".blastlab-output";

/// Why an output folder cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: cannot write: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: exists and was not written by blastlab (no {MARKER}); choose another --out or remove it")]
    Foreign { path: PathBuf },
    #[error("{path}: {problem}")]
    Render { path: PathBuf, problem: String },
}

impl OutputError {
    /// Only a folder that is not ours is the user's input.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, OutputError::Foreign { .. })
    }
}

/// A staging folder for `target`.
pub struct Staged {
    target: PathBuf,
    dir: tempfile::TempDir,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Staged {
    /// Stage an output for `target`; refused up front when `target` exists, is not empty
    /// and is not a blastlab output.
    pub fn new(target: &Path) -> Result<Staged, OutputError> {
        if target.exists() {
            let empty = std::fs::read_dir(target)
                .map_err(io(target))?
                .next()
                .is_none();
            if !empty && !target.join(MARKER).is_file() {
                return Err(OutputError::Foreign {
                    path: target.to_path_buf(),
                });
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent).map_err(io(&parent))?;
        let dir = tempfile::Builder::new()
            .prefix(".blastlab-staging-")
            .tempdir_in(&parent)
            .map_err(io(&parent))?;
        Ok(Staged {
            target: target.to_path_buf(),
            dir,
        })
    }

    /// Where to write inside the staging folder.
    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// Write a text file (folders made as needed).
    pub fn write(&self, rel: &str, text: &str) -> Result<PathBuf, OutputError> {
        let p = self.dir.path().join(rel);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(io(d))?;
        }
        std::fs::write(&p, text).map_err(io(&p))?;
        Ok(p)
    }

    /// Rename the staged folder into place (replacing a previous blastlab output whole).
    pub fn commit(self) -> Result<PathBuf, OutputError> {
        self.write(
            MARKER,
            "written by blastlab; replaced whole by the next run\n",
        )?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ =
                std::fs::set_permissions(self.dir.path(), std::fs::Permissions::from_mode(0o755));
        }
        let staged = self.dir.keep();
        let target = self.target;
        if target.exists() {
            let old = target.with_file_name(format!(
                ".blastlab-old-{}",
                target
                    .file_name()
                    .map(|s| s.to_string_lossy().to_string())
                    .unwrap_or_default()
            ));
            let _ = std::fs::remove_dir_all(&old);
            std::fs::rename(&target, &old).map_err(io(&target))?;
            if let Err(e) = std::fs::rename(&staged, &target) {
                let _ = std::fs::rename(&old, &target);
                let _ = std::fs::remove_dir_all(&staged);
                return Err(OutputError::Io {
                    path: target,
                    source: e,
                });
            }
            let _ = std::fs::remove_dir_all(&old);
        } else if let Err(e) = std::fs::rename(&staged, &target) {
            let _ = std::fs::remove_dir_all(&staged);
            return Err(OutputError::Io {
                path: target,
                source: e,
            });
        }
        Ok(target)
    }
}

/// Write `text` to `path` atomically.
pub fn write_atomic(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    let tmp = tempfile::Builder::new()
        .prefix(".blastlab-partial-")
        .tempfile_in(dir)?;
    std::fs::write(tmp.path(), text)?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
