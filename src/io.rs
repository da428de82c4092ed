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
    #[error("{a_flag} {a} and {b_flag} {b} are the same folder or one holds the other: each output folder is replaced whole, so one would remove the other's files; give two folders apart")]
    Overlap {
        a_flag: &'static str,
        a: PathBuf,
        b_flag: &'static str,
        b: PathBuf,
    },
}

impl OutputError {
    /// Only a folder that is not ours is the user's input.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            OutputError::Foreign { .. } | OutputError::Overlap { .. }
        )
    }
}

/// Read the whole of `path` if it is a regular file of at most `max` bytes (a link is
/// followed only when `follow_links`). A FIFO, device, socket or folder is refused before it
/// is opened (a FIFO blocks the read forever, `/dev/zero` never ends: issue 31), and a file
/// that grows past `max` while read is refused too. The error is an `io::Error` of kind
/// `InvalidInput` saying which.
pub fn read_regular(path: &Path, max: u64, follow_links: bool) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let refuse = |what: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, what);
    let meta = if follow_links {
        std::fs::metadata(path)?
    } else {
        std::fs::symlink_metadata(path)?
    };
    if !meta.is_file() {
        return Err(refuse(if meta.file_type().is_symlink() {
            "is a link; a regular file was expected".into()
        } else {
            "is not a regular file (a folder, FIFO, device or socket)".into()
        }));
    }
    if meta.len() > max {
        return Err(refuse(format!(
            "is {} bytes; at most {max} are read here",
            meta.len()
        )));
    }
    let mut out = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)?
        .take(max + 1)
        .read_to_end(&mut out)?;
    if out.len() as u64 > max {
        return Err(refuse(format!("grew past {max} bytes while read")));
    }
    Ok(out)
}

/// `path` made absolute with its links resolved as far as it exists (the rest taken as
/// written), so two spellings of one folder compare equal.
fn resolved(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut head = abs.as_path();
    let mut tail = Vec::new();
    loop {
        if let Ok(c) = head.canonicalize() {
            return tail.iter().rev().fold(c, |p: PathBuf, n| p.join(n));
        }
        match (head.parent(), head.file_name()) {
            (Some(p), Some(n)) => {
                tail.push(n.to_os_string());
                head = p;
            }
            _ => return abs,
        }
    }
}

/// Refuse two output folders of one command that are the same or nested (`reduce --out X
/// --report X`: the report's replacement of X removed the shots' folders, issue 31).
pub fn check_apart(a: (&'static str, &Path), b: (&'static str, &Path)) -> Result<(), OutputError> {
    let (ra, rb) = (resolved(a.1), resolved(b.1));
    if ra.starts_with(&rb) || rb.starts_with(&ra) {
        return Err(OutputError::Overlap {
            a_flag: a.0,
            a: a.1.to_path_buf(),
            b_flag: b.0,
            b: b.1.to_path_buf(),
        });
    }
    Ok(())
}

/// The prefix of a staging folder, followed by the writing process's id.
const STAGING: &str = ".blastlab-staging-";

/// Remove the staging folders in `parent` left by a process that no longer runs (a run
/// killed midway cannot remove its own); on systems without `/proc` nothing is removed.
fn remove_abandoned(parent: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(parent) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let Some(rest) = name.strip_prefix(STAGING) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        if pid != std::process::id() && !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_dir_all(e.path());
        }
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
        remove_abandoned(&parent);
        let dir = tempfile::Builder::new()
            .prefix(&format!("{STAGING}{}-", std::process::id()))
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

#[cfg(test)]
mod tests {
    /// A staging folder of a process that is gone is removed when the next output is
    /// staged beside it; one of a running process (pid 1) is left alone.
    #[test]
    fn abandoned_staging_folders_are_removed() {
        let d = tempfile::tempdir().unwrap();
        let dead = d.path().join(format!("{}4294967294-abc", super::STAGING));
        let live = d.path().join(format!("{}1-abc", super::STAGING));
        std::fs::create_dir_all(dead.join("x")).unwrap();
        std::fs::create_dir_all(&live).unwrap();
        let s = super::Staged::new(&d.path().join("out")).unwrap();
        assert!(!dead.exists() && live.exists());
        s.commit().unwrap();
        assert!(d.path().join("out").join(super::MARKER).is_file());
    }
}
