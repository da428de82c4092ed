//! The pipeline's cache folder (`.blastlab-cache/` beside the pipeline, or `--cache DIR`):
//! finite-volume runs, shots' reductions and records' headers under their content keys
//! ([`crate::compare::RunCache`], [`crate::reduce::store`]). (What an
//! output folder holds is recorded in the folder itself: [`super::OUTPUTS_RECORD`].)
//!
//! An entry is `BLCACHE2`, the build ([`crate::BUILD`]: the version and a hash of the
//! sources), the key, the payload's length and its seal (HMAC-SHA-256 of the build, key and
//! payload under this user's cache secret, [`crate::provenance::seal`]), then the payload.
//! One that does not match in any of these (another version, a truncated write, a file
//! copied under another key, bytes changed, an entry forged with its checksum recomputed or
//! copied from another user) is ignored and rebuilt, never trusted: entries are evidence of
//! this user's own earlier work, not authority. Entries are written to a temporary name and renamed, so a run killed midway
//! leaves no half entry under a key.

use crate::compare::RunCache;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

const MAGIC: &[u8] = b"BLCACHE2\n";

/// One kind of entry of a cache folder (its subfolder: `runs`, finite-volume runs;
/// `shots`, shots' reductions; `records`, records' headers), counting what it served and
/// what it had to store.
#[derive(Debug)]
pub struct DirCache {
    pub dir: PathBuf,
    pub sub: &'static str,
    pub hits: AtomicUsize,
    /// Asked for and not there (or not whole).
    pub misses: AtomicUsize,
    pub stored: AtomicUsize,
}

impl DirCache {
    /// The finite-volume runs of the cache folder `dir`.
    pub fn new(dir: &Path) -> Self {
        DirCache::of(dir, "runs")
    }

    /// The entries of the cache folder `dir` kept in its subfolder `sub`.
    pub fn of(dir: &Path, sub: &'static str) -> Self {
        DirCache {
            dir: dir.to_path_buf(),
            sub,
            hits: AtomicUsize::new(0),
            misses: AtomicUsize::new(0),
            stored: AtomicUsize::new(0),
        }
    }

    /// How many entries the folder keeps.
    pub fn kept(&self) -> usize {
        std::fs::read_dir(self.dir.join(self.sub)).map_or(0, |d| {
            d.flatten()
                .map(|e| std::fs::read_dir(e.path()).map_or(0, |x| x.count()))
                .sum::<usize>()
        })
    }

    fn entry(&self, key: &str) -> Option<PathBuf> {
        // keys are lowercase hex content keys; anything else is not ours
        (key.len() == 64 && key.bytes().all(|b| b.is_ascii_hexdigit()))
            .then(|| self.dir.join(self.sub).join(&key[..2]).join(key))
    }

    /// Whether a whole entry of this version is kept under `key` (not counted as a hit).
    pub fn holds(&self, key: &str) -> bool {
        self.read(key).is_some()
    }

    fn read(&self, key: &str) -> Option<Vec<u8>> {
        // an entry is a regular file this cache wrote: not a link, FIFO or device, and no
        // larger than any entry can be
        let bytes = crate::io::read_regular(&self.entry(key)?, MAX_ENTRY, false).ok()?;
        unwrap_entry(&bytes, key)
    }
}

/// The largest entry read back (1 GiB): a reduction with its traces is tens of MB.
pub const MAX_ENTRY: u64 = 1 << 30;

/// The header and payload of an entry (see the module doc).
pub fn wrap_entry(key: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + 200);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(format!("{}\n{key}\n{}\n", crate::BUILD, payload.len()).as_bytes());
    out.extend_from_slice(&seal_of(key, payload));
    out.extend_from_slice(payload);
    out
}

fn seal_of(key: &str, payload: &[u8]) -> [u8; 32] {
    crate::provenance::seal(&[crate::BUILD.as_bytes(), key.as_bytes(), payload])
}

/// The payload of an entry, if it is a whole entry of this build under `key`.
pub fn unwrap_entry(bytes: &[u8], key: &str) -> Option<Vec<u8>> {
    let rest = bytes.strip_prefix(MAGIC)?;
    let mut lines = rest.splitn(4, |&b| b == b'\n');
    let version = lines.next()?;
    let k = lines.next()?;
    let len = lines.next()?;
    let tail = lines.next()?;
    if version != crate::BUILD.as_bytes() || k != key.as_bytes() {
        return None;
    }
    let len: usize = std::str::from_utf8(len).ok()?.parse().ok()?;
    let (digest, payload) = tail.split_at_checked(32)?;
    (payload.len() == len && seal_of(key, payload) == digest).then(|| payload.to_vec())
}

impl RunCache for DirCache {
    fn get(&self, key: &str) -> Option<Vec<u8>> {
        let v = self.read(key);
        if v.is_some() {
            self.hits.fetch_add(1, Ordering::Relaxed);
        } else {
            self.misses.fetch_add(1, Ordering::Relaxed);
        }
        v
    }

    fn put(&self, key: &str, bytes: &[u8]) {
        let Some(path) = self.entry(key) else { return };
        let Some(parent) = path.parent() else { return };
        if std::fs::create_dir_all(parent).is_err() {
            return;
        }
        let tmp = parent.join(format!(".{key}.{}.tmp", std::process::id()));
        if std::fs::write(&tmp, wrap_entry(key, bytes)).is_ok()
            && std::fs::rename(&tmp, &path).is_ok()
        {
            self.stored.fetch_add(1, Ordering::Relaxed);
        } else {
            let _ = std::fs::remove_file(&tmp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stored run comes back; a changed byte, a truncation, another key or another
    /// version's header make it absent.
    #[test]
    fn entries_are_checked_before_they_are_trusted() {
        let dir = tempfile::tempdir().unwrap();
        let c = DirCache::new(dir.path());
        let key = "ab".repeat(32);
        c.put(&key, b"payload");
        assert_eq!(c.get(&key).as_deref(), Some(&b"payload"[..]));
        let path = c.entry(&key).unwrap();
        let good = std::fs::read(&path).unwrap();
        let mut bad = good.clone();
        *bad.last_mut().unwrap() ^= 1;
        std::fs::write(&path, &bad).unwrap();
        assert!(c.get(&key).is_none(), "a changed byte");
        std::fs::write(&path, &good[..good.len() - 1]).unwrap();
        assert!(c.get(&key).is_none(), "truncated");
        let other = "cd".repeat(32);
        std::fs::write(c.entry(&other).unwrap().parent().unwrap().join("x"), b"").ok();
        assert!(unwrap_entry(&good, &other).is_none(), "another key");
        let foreign =
            String::from_utf8_lossy(&good).replacen(crate::BUILD, "0.1.0+other-sources", 1);
        assert!(
            unwrap_entry(foreign.as_bytes(), &key).is_none(),
            "another version"
        );
        assert!(c.get("../../etc/passwd").is_none(), "not a key");
        assert_eq!(c.hits.load(Ordering::Relaxed), 1);
    }

    /// Issue 31, case 3: an entry edited and given a checksum anyone can compute (the
    /// payload's SHA-256, the seal of the old entries, or a seal under another secret) is not
    /// believed; only this user's seal is.
    #[test]
    fn a_forged_entry_with_its_checksum_recomputed_is_not_believed() {
        let dir = tempfile::tempdir().unwrap();
        let c = DirCache::of(dir.path(), "records");
        let key = "0f".repeat(32);
        c.put(&key, b"{\"material\":\"cement-384\"}");
        let path = c.entry(&key).unwrap();
        let good = std::fs::read(&path).unwrap();
        let forged_payload = b"{\"material\":\"cement-480\"}";
        let head = good.len() - forged_payload.len() - 32;
        let forge = |digest: &[u8]| {
            let mut f = good[..head].to_vec();
            f.extend_from_slice(digest);
            f.extend_from_slice(forged_payload);
            f
        };
        assert_eq!(
            good[head..head + 32],
            seal_of(&key, b"{\"material\":\"cement-384\"}")
        );
        for digest in [crate::provenance::sha256(forged_payload), {
            let k = ring::hmac::Key::new(ring::hmac::HMAC_SHA256, &[9u8; 32]);
            let mut out = [0u8; 32];
            out.copy_from_slice(ring::hmac::sign(&k, forged_payload).as_ref());
            out
        }] {
            std::fs::write(&path, forge(&digest)).unwrap();
            assert!(c.get(&key).is_none());
        }
        std::fs::write(&path, forge(&seal_of(&key, forged_payload))).unwrap();
        assert_eq!(c.get(&key).as_deref(), Some(&forged_payload[..]));
    }

    /// Issue 31, case 2: an entry that is a FIFO (whose read would block forever), a link to
    /// `/dev/zero` (read without end: 18 GiB) or a link to a good entry is not read at all.
    #[cfg(unix)]
    #[test]
    fn entries_that_are_no_regular_file_are_not_read() {
        let dir = tempfile::tempdir().unwrap();
        let c = DirCache::new(dir.path());
        let key = "ef".repeat(32);
        c.put(&key, b"payload");
        let path = c.entry(&key).unwrap();
        let good = dir.path().join("good");
        std::fs::rename(&path, &good).unwrap();
        std::os::unix::fs::symlink(&good, &path).unwrap();
        assert!(c.get(&key).is_none(), "a link, even to a good entry");
        std::fs::remove_file(&path).unwrap();
        std::os::unix::fs::symlink("/dev/zero", &path).unwrap();
        assert!(c.get(&key).is_none(), "a link to /dev/zero");
        std::fs::remove_file(&path).unwrap();
        let made = std::process::Command::new("mkfifo")
            .arg(&path)
            .status()
            .unwrap();
        assert!(made.success());
        assert!(c.get(&key).is_none(), "a FIFO");
        let e = crate::io::read_regular(&path, 10, true).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        // and a regular file past the bound is refused, one within it read whole
        std::fs::remove_file(&path).unwrap();
        std::fs::write(&path, [7u8; 11]).unwrap();
        assert!(crate::io::read_regular(&path, 10, false).is_err());
        assert_eq!(
            crate::io::read_regular(&path, 11, false).unwrap(),
            [7u8; 11]
        );
    }
}
