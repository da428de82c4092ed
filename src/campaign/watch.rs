//! A campaign's folder watched as the DAQ writes into it (`campaign DIR --watch`, issue 51):
//! which files have been written to their end.
//!
//! Nothing in a file says the writer has closed it, and a DAQ writes a record in pieces
//! (a header, then blocks of samples; an HDF5 library rewrites its superblock at close), so
//! a file is taken as *settled* once its size and modification time have held still for
//! [`SETTLE`] over at least two polls (by polling: the folder is asked every [`POLL`], which
//! needs no notification service and sees a network share's files too). A file that changes
//! after it was taken (rewritten, or appended after a long pause) is taken again once it
//! settles again. A record read while still growing cannot be mistaken for a whole one by
//! this alone (a writer may pause longer than [`SETTLE`]): the campaign's reader refuses a
//! truncated file, which is then listed as skipped with its reason until it changes again.

use super::{CampaignError, CampaignInput, CampaignReport};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

/// How long a file's size and modification time must hold still before it is read.
pub const SETTLE: Duration = Duration::from_millis(300);
/// How often the folder is listed.
pub const POLL: Duration = Duration::from_millis(100);

/// What was seen of one file: its size and modification time, since when they have held,
/// and whether the file as it is now has been handed out.
#[derive(Debug, Clone, Copy)]
struct Seen {
    len: u64,
    modified: Option<SystemTime>,
    since: Instant,
    polls: u32,
    taken: bool,
}

/// The settled files of a watched folder at one instant ([`Watcher::snapshot`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// The folder, canonical.
    root: PathBuf,
    names: std::collections::BTreeSet<std::ffi::OsString>,
}

impl Settled {
    /// Whether a record at `path` may be read: a file of the folder once it has settled; a
    /// file elsewhere (which a manifest may name) as it is.
    pub fn keeps(&self, path: &Path) -> bool {
        let parent = path.parent().and_then(|d| d.canonicalize().ok());
        match (parent, path.file_name()) {
            (Some(d), Some(name)) if d == self.root => self.names.contains(name),
            _ => true,
        }
    }
}

/// The files of a folder and when each settled.
#[derive(Debug)]
pub struct Watcher {
    dir: PathBuf,
    settle: Duration,
    seen: BTreeMap<PathBuf, Seen>,
}

impl Watcher {
    /// A watcher of `dir` that takes a file once it has held still for `settle`.
    pub fn new(dir: &Path, settle: Duration) -> Watcher {
        Watcher {
            dir: dir.to_path_buf(),
            settle,
            seen: BTreeMap::new(),
        }
    }

    /// One look at the folder: the files that have settled since the last look (new ones,
    /// or ones changed since they were taken), in name order, then the taken ones that have
    /// gone (a shot deleted or moved away: the campaign changes too). Hidden files and
    /// subfolders are passed over, as the campaign's discovery passes them over.
    pub fn poll(&mut self) -> std::io::Result<Vec<PathBuf>> {
        self.poll_at(Instant::now())
    }

    fn poll_at(&mut self, now: Instant) -> std::io::Result<Vec<PathBuf>> {
        let mut present = BTreeMap::new();
        for e in std::fs::read_dir(&self.dir)?.filter_map(|e| e.ok()) {
            let p = e.path();
            if p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
            {
                continue;
            }
            // a link is followed, as discovery follows it
            let Ok(m) = std::fs::metadata(&p) else {
                continue;
            };
            if m.is_file() {
                present.insert(p, (m.len(), m.modified().ok()));
            }
        }
        let gone: Vec<PathBuf> = self
            .seen
            .iter()
            .filter(|(p, s)| s.taken && !present.contains_key(*p))
            .map(|(p, _)| p.clone())
            .collect();
        self.seen.retain(|p, _| present.contains_key(p));
        let mut out = Vec::new();
        for (p, (len, modified)) in present {
            let s = self.seen.entry(p.clone()).or_insert(Seen {
                len,
                modified,
                since: now,
                polls: 0,
                taken: false,
            });
            if s.len != len || s.modified != modified {
                *s = Seen {
                    len,
                    modified,
                    since: now,
                    polls: 0,
                    taken: false,
                };
            } else {
                s.polls += 1;
            }
            if !s.taken && s.polls >= 2 && now.duration_since(s.since) >= self.settle {
                s.taken = true;
                out.push(p);
            }
        }
        out.extend(gone);
        Ok(out)
    }

    /// Whether `path` has settled (been handed out as it is now).
    pub fn settled(&self, path: &Path) -> bool {
        self.seen.get(path).is_some_and(|s| s.taken)
    }

    /// The folder's records as [`CampaignInput::discover`] finds them, of the settled files
    /// only (a file outside the folder, which a manifest may name, is taken as it is).
    pub fn settled_input(&self) -> Result<CampaignInput, CampaignError> {
        let mut input = CampaignInput::discover(&self.dir)?;
        let settled = self.snapshot();
        input.retain_files(|p| settled.keeps(p));
        Ok(input)
    }

    /// Which of the folder's files have settled, now: what a pipeline watching the folder
    /// reads ([`crate::pipeline::Pipeline::settled`]).
    pub fn snapshot(&self) -> Settled {
        Settled {
            root: self.dir.canonicalize().unwrap_or_else(|_| self.dir.clone()),
            names: self
                .seen
                .iter()
                .filter(|(_, s)| s.taken)
                .filter_map(|(p, _)| p.file_name().map(|n| n.to_os_string()))
                .collect(),
        }
    }

    /// Files seen but not yet settled (still being written, or just arrived).
    pub fn waiting(&self) -> Vec<PathBuf> {
        self.seen
            .iter()
            .filter(|(_, s)| !s.taken)
            .map(|(p, _)| p.clone())
            .collect()
    }
}

/// The shots of `r` read from the files in `files` (by file name: the campaign's inputs
/// keep the path as discovery gave it).
pub fn shots_from<'a>(
    r: &'a CampaignReport,
    files: &[PathBuf],
) -> impl Iterator<Item = &'a crate::reduce::ShotReduction> {
    let ids: Vec<&str> = r
        .inputs
        .iter()
        .filter(|i| {
            let name = Path::new(&i.file).file_name();
            files.iter().any(|p| p.file_name() == name)
        })
        .map(|i| i.shot_id.as_str())
        .collect();
    r.shots
        .iter()
        .filter(move |s| ids.contains(&s.shot_id.as_str()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// A file written in pieces is handed out once, after it held still for the settle time
    /// over two polls; a change after that hands it out again; a hidden file never.
    #[test]
    fn a_file_is_taken_once_it_holds_still() {
        let dir = tempfile::tempdir().unwrap();
        let mut w = Watcher::new(dir.path(), Duration::from_millis(300));
        let t0 = Instant::now();
        let p = dir.path().join("shot.csv");
        let mut f = std::fs::File::create(&p).unwrap();
        f.write_all(b"t,P1\n").unwrap();
        std::fs::write(dir.path().join(".part"), b"x").unwrap();
        let ms = |n: u64| t0 + Duration::from_millis(n);
        assert!(w.poll_at(ms(0)).unwrap().is_empty());
        assert!(w.poll_at(ms(100)).unwrap().is_empty());
        // it grows: the clock starts again
        f.write_all(b"0,1\n").unwrap();
        f.flush().unwrap();
        assert!(w.poll_at(ms(350)).unwrap().is_empty());
        assert_eq!(w.waiting(), vec![p.clone()]);
        assert!(w.poll_at(ms(500)).unwrap().is_empty());
        // held still 300 ms over two polls
        assert_eq!(w.poll_at(ms(650)).unwrap(), vec![p.clone()]);
        assert!(w.settled(&p));
        assert!(w.poll_at(ms(900)).unwrap().is_empty());
        // rewritten: waited for again, then handed out again
        f.write_all(b"1,2\n").unwrap();
        f.flush().unwrap();
        assert!(w.poll_at(ms(1000)).unwrap().is_empty());
        assert!(!w.settled(&p));
        assert!(w.poll_at(ms(1100)).unwrap().is_empty());
        assert_eq!(w.poll_at(ms(1300)).unwrap(), vec![p.clone()]);
        // removed: handed out once more (the campaign changes), then forgotten
        std::fs::remove_file(&p).unwrap();
        assert_eq!(w.poll_at(ms(1400)).unwrap(), vec![p.clone()]);
        assert!(!w.settled(&p) && w.waiting().is_empty());
        assert!(w.poll_at(ms(1500)).unwrap().is_empty());
        // a file never taken that goes is not handed out
        std::fs::write(dir.path().join("brief.csv"), b"x").unwrap();
        assert!(w.poll_at(ms(1600)).unwrap().is_empty());
        std::fs::remove_file(dir.path().join("brief.csv")).unwrap();
        assert!(w.poll_at(ms(1700)).unwrap().is_empty());
    }
}
