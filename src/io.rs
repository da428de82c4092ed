//! Outputs written whole or not at all (the ground floor: every layer that writes uses it).
//!
//! - [`write_atomic`]: one file, rendered in memory, written to a temporary beside it and
//!   renamed into place;
//! - [`Staged`]: an output folder: everything goes into a staging folder beside the target,
//!   which is then renamed into place (a previous output of blastlab's is replaced whole, so
//!   a rerun leaves no stale files; a folder blastlab did not write is never replaced, and a
//!   file the user put into one of blastlab's folders is never removed without `--force`).

#![warn(missing_docs)]

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// The marker file of a folder blastlab wrote. It lists the files blastlab put there, one
/// relative path a line after its first line, so a file the user added since is seen.
pub const MARKER: &str = ".blastlab-output";

/// The first line of [`MARKER`].
const MARKER_HEAD: &str = "written by blastlab; replaced whole by the next run; its files:";

/// The command line's `--force`: replace output folders that hold files blastlab did not
/// write, and files of the twin's names that it did not write (issue 31).
static FORCE: AtomicBool = AtomicBool::new(false);

/// Set `--force` for this process.
pub fn set_force(on: bool) {
    FORCE.store(on, Ordering::Relaxed);
}

/// Whether `--force` was given.
pub fn force() -> bool {
    FORCE.load(Ordering::Relaxed)
}

/// Why an output folder cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The file system refused a write.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// What was being written.
        path: PathBuf,
        /// The file system's error.
        source: std::io::Error,
    },
    /// An output folder that exists and is not one blastlab wrote.
    #[error("{path}: exists and was not written by blastlab (no {MARKER}); choose another --out or remove it")]
    Foreign {
        /// The folder.
        path: PathBuf,
    },
    /// A file's content could not be made (a chart, a PNG, a JSON text).
    #[error("{path}: {source}")]
    Render {
        /// The file it was for.
        path: PathBuf,
        /// Why.
        #[source]
        source: crate::error::Cause,
    },
    /// A path no file system takes (empty, a NUL, a name over 255 bytes).
    #[error("{path}: {problem}")]
    BadPath {
        /// The path, a NUL shown as `\\0`.
        path: PathBuf,
        /// What is wrong with it, in words ([`check_output_path`]'s three rules).
        problem: String,
    },
    /// An output folder that holds files the user put there since blastlab wrote it.
    #[error("{path}: holds {} the user put there since blastlab wrote it ({}); the folder is replaced whole, so move {} out or give --force", if files.len() == 1 { "a file" } else { "files" }, list(files), if files.len() == 1 { "it" } else { "them" })]
    UserFiles {
        /// The folder.
        path: PathBuf,
        /// The files the user put there, relative to it.
        files: Vec<String>,
    },
    /// Two output folders that are one, or one inside the other.
    #[error("{a_flag} {a} and {b_flag} {b} are the same folder or one holds the other: each output folder is replaced whole, so one would remove the other's files; give two folders apart")]
    Overlap {
        /// The first folder's flag.
        a_flag: &'static str,
        /// The first folder.
        a: PathBuf,
        /// The second folder's flag.
        b_flag: &'static str,
        /// The second folder.
        b: PathBuf,
    },
    /// A record file to write named as a folder.
    #[error("{path}: is a folder; name the record file to write")]
    IsFolder {
        /// The folder named.
        path: PathBuf,
    },
    /// A derived record to write over the record it is made from.
    #[error("{path}: the output is the input; raw records are never modified, write elsewhere")]
    IsInput {
        /// The path of both.
        path: PathBuf,
    },
}

impl crate::error::Blame for OutputError {
    /// Only a folder that is not ours is the user's input.
    fn is_bad_input(&self) -> bool {
        matches!(
            self,
            OutputError::Foreign { .. }
                | OutputError::Overlap { .. }
                | OutputError::BadPath { .. }
                | OutputError::UserFiles { .. }
                | OutputError::IsFolder { .. }
                | OutputError::IsInput { .. }
        )
    }
}

/// At most five names, then how many more.
fn list(files: &[String]) -> String {
    let mut s = files.iter().take(5).cloned().collect::<Vec<_>>().join(", ");
    if files.len() > 5 {
        s += &format!(" and {} more", files.len() - 5);
    }
    s
}

/// Refuse an output path no file system takes: a NUL, or a name longer than 255 bytes
/// (each would fail deep in the writing as an I/O error, exit 1; issue 31 case 15).
/// Refuse to write a record derived from `input` over it (raw records are never modified),
/// into a folder, or to a path no file system takes ([`check_output_path`]).
pub fn refuse_overwrite(input: &Path, output: &Path) -> Result<(), OutputError> {
    check_output_path(output)?;
    if output.is_dir() {
        return Err(OutputError::IsFolder {
            path: output.to_path_buf(),
        });
    }
    if let (Ok(a), Ok(b)) = (input.canonicalize(), output.canonicalize()) {
        if a == b {
            return Err(OutputError::IsInput {
                path: output.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// Refuse an output path no file system takes, before anything is run or written: empty,
/// holding a NUL, or with a name over 255 bytes ([`OutputError::BadPath`]).
pub fn check_output_path(path: &Path) -> Result<(), OutputError> {
    let bad = |problem: String| OutputError::BadPath {
        path: PathBuf::from(path.to_string_lossy().replace('\0', "\\0")),
        problem,
    };
    if path.as_os_str().is_empty() {
        return Err(bad("an empty path; name a file or folder".into()));
    }
    if path.as_os_str().as_encoded_bytes().contains(&0) {
        return Err(bad("holds a NUL character, which no path can".into()));
    }
    if let Some(c) = path.components().find(|c| c.as_os_str().len() > 255) {
        return Err(bad(format!(
            "a name of {} bytes; file systems take at most 255",
            c.as_os_str().len()
        )));
    }
    Ok(())
}

/// Every file under `dir` (relative, '/'-separated, sorted; links listed, never followed,
/// so a walk stays inside `dir` whatever it holds: issue 31 case 1).
pub fn files_under(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<String>) {
        let Ok(rd) = std::fs::read_dir(d) else { return };
        for e in rd.flatten() {
            let p = e.path();
            if e.file_type().is_ok_and(|t| t.is_dir()) {
                walk(root, &p, out);
            } else if let Ok(rel) = p.strip_prefix(root) {
                out.push(rel.to_string_lossy().replace('\\', "/"));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// The files a blastlab folder's marker lists, or `None` for a marker of a blastlab before
/// the list (its files are all taken as blastlab's, as they were then).
fn marker_files(dir: &Path) -> Option<Vec<String>> {
    let text = read_regular(&dir.join(MARKER), 1 << 24, false).ok()?;
    let text = String::from_utf8_lossy(&text);
    let mut lines = text.lines();
    if lines.next() != Some(MARKER_HEAD) {
        return None;
    }
    Some(lines.map(str::to_string).collect())
}

/// Check `target` as an output folder: a path that can be, not a file, empty or blastlab's
/// with no file the user put in since (unless `--force`). Links are taken as the folder
/// they point to. Nothing under a folder that is not blastlab's is listed.
pub fn check_output_dir(target: &Path) -> Result<(), OutputError> {
    check_output_path(target)?;
    let link = std::fs::symlink_metadata(target).is_ok_and(|m| m.file_type().is_symlink());
    if link && !target.exists() {
        return Err(OutputError::BadPath {
            path: target.to_path_buf(),
            problem: "is a link to nothing; give a folder, or a link to one".into(),
        });
    }
    if !target.exists() {
        return Ok(());
    }
    if !target.is_dir() {
        return Err(OutputError::BadPath {
            path: target.to_path_buf(),
            problem: "is a file; an output folder was expected".into(),
        });
    }
    let empty = std::fs::read_dir(target)
        .map_err(io(target))?
        .next()
        .is_none();
    if empty {
        return Ok(());
    }
    if !target.join(MARKER).is_file() {
        return Err(OutputError::Foreign {
            path: target.to_path_buf(),
        });
    }
    if let Some(ours) = marker_files(target) {
        let theirs: Vec<String> = files_under(target)
            .into_iter()
            .filter(|f| f != MARKER && !ours.contains(f))
            .collect();
        if !theirs.is_empty() && !force() {
            return Err(OutputError::UserFiles {
                path: target.to_path_buf(),
                files: theirs,
            });
        }
    }
    Ok(())
}

/// The metadata of `path` if it is a regular file (a link is followed only when
/// `follow_links`); a folder, FIFO, device, socket or (unfollowed) link is refused with an
/// `io::Error` of kind `InvalidInput` saying which, before anything opens it (a FIFO blocks
/// a read forever, a device never ends: issue 31).
pub fn check_regular(path: &Path, follow_links: bool) -> std::io::Result<std::fs::Metadata> {
    let meta = if follow_links {
        std::fs::metadata(path)?
    } else {
        std::fs::symlink_metadata(path)?
    };
    if meta.is_file() {
        return Ok(meta);
    }
    let what = if meta.file_type().is_symlink() {
        "is a link; a regular file was expected"
    } else if meta.is_dir() {
        "is a folder, not a regular file"
    } else {
        "is not a regular file (a FIFO, device or socket)"
    };
    Err(std::io::Error::new(std::io::ErrorKind::InvalidInput, what))
}

/// Read the whole of `path` if it is a regular file of at most `max` bytes (a link is
/// followed only when `follow_links`). A FIFO, device, socket or folder is refused before it
/// is opened (a FIFO blocks the read forever, `/dev/zero` never ends: issue 31), and a file
/// that grows past `max` while read is refused too. The error is an `io::Error` of kind
/// `InvalidInput` saying which.
pub fn read_regular(path: &Path, max: u64, follow_links: bool) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let refuse = |what: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, what);
    let meta = check_regular(path, follow_links)?;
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

/// The largest text file read whole as an input (a pipeline, scenario, manifest, material,
/// load history): 64 MiB, far past any a lab writes by hand.
pub const MAX_TEXT: u64 = 64 << 20;

/// Read a text input that must be a regular file (links followed) of at most [`MAX_TEXT`]
/// bytes: a FIFO given as a pipeline or scenario blocked the command forever (issue 31).
pub fn read_text(path: &Path) -> std::io::Result<String> {
    let bytes = read_regular(path, MAX_TEXT, true)?;
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "is not UTF-8 text".to_string(),
        )
    })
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
    /// The folder replaced (a link's folder when the user named a link).
    target: PathBuf,
    /// The path as the user gave it.
    shown: PathBuf,
    dir: tempfile::TempDir,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Staged {
    /// Stage an output for `target`; refused up front ([`check_output_dir`]) when `target`
    /// exists, is not empty and is not a blastlab output, or holds the user's files. A
    /// `target` that is a link stays one: the folder it points to is replaced.
    pub fn new(target: &Path) -> Result<Staged, OutputError> {
        check_output_dir(target)?;
        let shown = target.to_path_buf();
        let target = &if std::fs::symlink_metadata(target).is_ok_and(|m| m.file_type().is_symlink())
        {
            target.canonicalize().map_err(io(target))?
        } else {
            target.to_path_buf()
        };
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
            shown,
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
        let mut marker = MARKER_HEAD.to_string() + "\n";
        for f in files_under(self.dir.path())
            .into_iter()
            .filter(|f| f != MARKER)
        {
            marker += &f;
            marker += "\n";
        }
        self.write(MARKER, &marker)?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ =
                std::fs::set_permissions(self.dir.path(), std::fs::Permissions::from_mode(0o755));
        }
        // a file the user put in while the run ran is not lost either
        check_output_dir(&self.shown)?;
        let staged = self.dir.keep();
        let (target, shown) = (self.target, self.shown);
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
        Ok(shown)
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
