//! Provenance of outputs: content hashes of inputs and the blastlab version.
//!
//! SHA-256 (so `sha256sum` checks a recorded digest) by `ring`, whose assembly picks the
//! CPU's fastest path (SHA extensions where present, else AVX2/BMI2): on this project's
//! machine (no SHA extensions) it hashes ~250 MB/s where the `sha2` crate's portable code
//! managed ~130 (BENCHMARKS.md, "as the user runs it"). A record's digest is taken while it is
//! read and reduced ([`PendingSha256`]), on the other core.

#![warn(missing_docs)]

use ring::digest::{Context, SHA256};
use std::io::Read;
use std::path::Path;

/// SHA-256 of a file's content, lowercase hex, read in 1 MiB pieces.
///
/// A file of [`REMEMBERED_FROM`] bytes or more is hashed once per state: its digest is kept
/// in the digest store ([`digest_store`]) under the file's identity and state as the kernel
/// reports them (device, inode, size, modification and change times to the nanosecond), the
/// way `git` trusts its index. Any write to the file changes its change time (which no
/// program can set back), so a changed file is hashed again; a second reduction of a 30 MB
/// record does not pay the ~120 ms of SHA-256 again. The store is a cache: an entry that
/// cannot be read or written is ignored.
pub fn sha256_file(path: &Path) -> std::io::Result<String> {
    sha256_file_kept_in(path, digest_store().as_deref())
}

/// [`sha256_file`] with the digest store given (`None`: keep nothing).
fn sha256_file_kept_in(path: &Path, store: Option<&Path>) -> std::io::Result<String> {
    let mut f = std::fs::File::open(path)?;
    let meta = f.metadata()?;
    let remembered = store.and_then(|s| remembered_as(s, &meta));
    if let Some(d) = remembered.as_ref().and_then(|k| recall(k)) {
        return Ok(d);
    }
    let d = sha256_of(&mut f)?;
    if let Some(k) = &remembered {
        remember(k, &d);
    }
    Ok(d)
}

/// Files from this size on have their digests kept (below it, hashing is as quick as the
/// look-up).
pub const REMEMBERED_FROM: u64 = 4 << 20;

/// The digest store: `$BLASTLAB_DIGEST_STORE`, else `$XDG_CACHE_HOME/blastlab/sha256`, else
/// `~/.cache/blastlab/sha256`; `BLASTLAB_DIGEST_STORE=off` keeps nothing.
pub fn digest_store() -> Option<std::path::PathBuf> {
    use std::path::PathBuf;
    match std::env::var_os("BLASTLAB_DIGEST_STORE") {
        Some(v) if v == "off" => None,
        Some(v) if !v.is_empty() => Some(PathBuf::from(v)),
        _ => user_cache().map(|c| c.join("sha256")),
    }
}

/// This user's cache folder of blastlab: `$XDG_CACHE_HOME/blastlab`, else
/// `~/.cache/blastlab`.
fn user_cache() -> Option<std::path::PathBuf> {
    use std::path::PathBuf;
    std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))
        .map(|c| c.join("blastlab"))
}

/// The store's entry for a file in this state, if it is large enough to keep.
fn remembered_as(store: &Path, m: &std::fs::Metadata) -> Option<std::path::PathBuf> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if !m.is_file() || m.len() < REMEMBERED_FROM {
            return None;
        }
        let mut k = ContentKey(Context::new(&SHA256));
        k.text("file state")
            .u64(m.dev())
            .u64(m.ino())
            .u64(m.len())
            .u64(m.mtime() as u64)
            .u64(m.mtime_nsec() as u64)
            .u64(m.ctime() as u64)
            .u64(m.ctime_nsec() as u64);
        Some(store.join(k.finish()))
    }
    #[cfg(not(unix))]
    {
        let _ = (store, m);
        None
    }
}

/// What a digest-store entry holds: the digest and its seal ([`seal`]) under the entry's name
/// (a digest written there by anything but this user's blastlab is not believed).
fn entry_text(entry: &Path, digest: &str) -> String {
    let name = entry
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    format!(
        "{digest}\n{}",
        hex(&seal(&[name.as_bytes(), digest.as_bytes()]))
    )
}

fn recall(entry: &Path) -> Option<String> {
    let text = crate::io::read_regular(entry, 256, false).ok()?;
    let text = String::from_utf8(text).ok()?;
    let d = text.split('\n').next()?;
    (d.len() == 64 && d.bytes().all(|b| b.is_ascii_hexdigit()) && entry_text(entry, d) == text)
        .then(|| d.to_string())
}

/// The length of this user's cache secret.
const SECRET_LEN: usize = 32;

/// Where this user's cache secret is kept: `$BLASTLAB_CACHE_SECRET`, else
/// `$XDG_CACHE_HOME/blastlab/secret`, else `~/.cache/blastlab/secret`.
fn secret_path() -> Option<std::path::PathBuf> {
    use std::path::PathBuf;
    match std::env::var_os("BLASTLAB_CACHE_SECRET") {
        Some(v) if !v.is_empty() => Some(PathBuf::from(v)),
        _ => user_cache().map(|c| c.join("secret")),
    }
}

/// This user's cache secret: 32 random bytes made once and kept (mode 0600) at
/// [`secret_path`]; where it can be neither read nor made, a secret of this process alone
/// (what it caches is then not taken up by a later run, only made again).
fn secret() -> &'static [u8; SECRET_LEN] {
    static SECRET: std::sync::OnceLock<[u8; SECRET_LEN]> = std::sync::OnceLock::new();
    SECRET.get_or_init(|| {
        let read = |p: &Path| -> Option<[u8; SECRET_LEN]> {
            crate::io::read_regular(p, SECRET_LEN as u64, false)
                .ok()?
                .try_into()
                .ok()
        };
        let mut fresh = [0u8; SECRET_LEN];
        use ring::rand::SecureRandom;
        if ring::rand::SystemRandom::new().fill(&mut fresh).is_err() {
            // no system randomness: the time and the process, which no other user knows
            let t = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            fresh = sha256(format!("{t} {} {:p}", std::process::id(), &fresh).as_bytes());
        }
        // the user's cache folder, else (a home that cannot be written) a folder of this
        // user's own in the temporary folder
        for path in secret_path().into_iter().chain(temp_secret_path()) {
            if let Some(s) = read(&path) {
                return s;
            }
            // made beside it and linked into place: of two first runs at once, one secret
            // wins and both use it
            let made = (|| -> Option<()> {
                let dir = path.parent()?;
                std::fs::create_dir_all(dir).ok()?;
                let mut t = tempfile::NamedTempFile::new_in(dir).ok()?;
                use std::io::Write;
                t.write_all(&fresh).ok()?;
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    std::fs::set_permissions(t.path(), std::fs::Permissions::from_mode(0o600))
                        .ok()?;
                }
                let _ = std::fs::hard_link(t.path(), &path);
                Some(())
            })();
            if let Some(s) = made.and_then(|_| read(&path)) {
                return s;
            }
        }
        fresh
    })
}

/// `$TMPDIR/blastlab-UID/secret`, in a folder this user owns and no one else may enter (a
/// folder of that name someone else made, or a link, is not used).
fn temp_secret_path() -> Option<std::path::PathBuf> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::{DirBuilderExt, MetadataExt};
        let uid = std::fs::metadata("/proc/self").ok()?.uid();
        let dir = std::env::temp_dir().join(format!("blastlab-{uid}"));
        let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
        let m = std::fs::symlink_metadata(&dir).ok()?;
        (m.is_dir() && m.uid() == uid && m.mode() & 0o077 == 0).then(|| dir.join("secret"))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// A seal of `parts` under this user's cache secret (HMAC-SHA-256): what this user's
/// blastlab wrote into a cache carries it, and anything else (an entry copied from another
/// machine, or edited and its checksum recomputed: issue 31 case 3) cannot, so it is not
/// believed and the work is done again. Each part is length-prefixed.
pub fn seal(parts: &[&[u8]]) -> [u8; 32] {
    let key = ring::hmac::Key::new(ring::hmac::HMAC_SHA256, secret());
    let mut ctx = ring::hmac::Context::with_key(&key);
    for p in parts {
        ctx.update(&(p.len() as u64).to_le_bytes());
        ctx.update(p);
    }
    let mut out = [0u8; 32];
    out.copy_from_slice(ctx.sign().as_ref());
    out
}

/// Keep a digest (a temporary name renamed into place: a reader never sees half an entry).
fn remember(entry: &Path, digest: &str) {
    let Some(dir) = entry.parent() else { return };
    if std::fs::create_dir_all(dir).is_err() {
        return;
    }
    if let Ok(mut t) = tempfile::NamedTempFile::new_in(dir) {
        use std::io::Write;
        if t.write_all(entry_text(entry, digest).as_bytes()).is_ok() {
            let _ = t.persist(entry);
        }
    }
}

fn sha256_of(f: &mut std::fs::File) -> std::io::Result<String> {
    let mut h = Context::new(&SHA256);
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = match f.read(&mut buf) {
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(hex(h.finish().as_ref()))
}

/// SHA-256 of bytes in memory (the raw 32 bytes).
pub fn sha256(bytes: &[u8]) -> [u8; 32] {
    let d = ring::digest::digest(&SHA256, bytes);
    let mut out = [0u8; 32];
    out.copy_from_slice(d.as_ref());
    out
}

/// A file's SHA-256 being taken on a thread of its own while the command reads and reduces
/// the record: the command pays for the digest only where it outlasts the work (the file is
/// read twice, the second time from the page cache).
pub struct PendingSha256(std::thread::JoinHandle<std::io::Result<String>>);

impl PendingSha256 {
    /// Start taking the digest of the file at `path`.
    pub fn start(path: &Path) -> PendingSha256 {
        let p = path.to_path_buf();
        PendingSha256(std::thread::spawn(move || sha256_file(&p)))
    }

    /// The digest (lowercase hex), or why the file could not be read.
    pub fn wait(self) -> std::io::Result<String> {
        self.0
            .join()
            .unwrap_or_else(|_| Err(std::io::Error::other("the hashing thread panicked")))
    }
}

/// Bytes as lower-case hexadecimal (a digest as it is printed).
pub fn hex(b: &[u8]) -> String {
    use std::fmt::Write;
    b.iter()
        .fold(String::with_capacity(2 * b.len()), |mut s, x| {
            let _ = write!(s, "{x:02x}");
            s
        })
}

/// A content key: SHA-256 over typed parts, each length-prefixed (so no two different
/// sequences of parts hash alike), the blastlab version first. Floats go in by their bits:
/// two inputs share a key only if every number is the same to the last bit.
pub struct ContentKey(Context);

impl ContentKey {
    /// A key for one kind of result (e.g. "fv_history") of this build of blastlab
    /// ([`crate::BUILD`]: its version and sources).
    pub fn new(kind: &str) -> Self {
        let mut k = ContentKey(Context::new(&SHA256));
        k.text(crate::BUILD).text(kind);
        k
    }

    /// Bytes, prefixed by their length.
    pub fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.0.update(&(b.len() as u64).to_le_bytes());
        self.0.update(b);
        self
    }

    /// A text, as its UTF-8 bytes ([`ContentKey::bytes`]).
    pub fn text(&mut self, s: &str) -> &mut Self {
        self.bytes(s.as_bytes())
    }

    /// A number, by its bits.
    pub fn f64(&mut self, x: f64) -> &mut Self {
        self.0.update(&x.to_bits().to_le_bytes());
        self
    }

    /// Numbers, prefixed by their count, each by its bits.
    pub fn f64s(&mut self, x: &[f64]) -> &mut Self {
        self.0.update(&(x.len() as u64).to_le_bytes());
        for v in x {
            self.0.update(&v.to_bits().to_le_bytes());
        }
        self
    }

    /// A count or an index, little-endian.
    pub fn u64(&mut self, x: u64) -> &mut Self {
        self.0.update(&x.to_le_bytes());
        self
    }

    /// The key, lowercase hex.
    pub fn finish(self) -> String {
        hex(self.0.finish().as_ref())
    }
}

/// What a file or folder holds now, as a short text that changes whenever it does:
/// `absent`, `file <SHA-256>`, or `dir <key>` over every entry's name and state (folders
/// walked whole, entries in name order; an entry that cannot be read counts as
/// `unreadable`). A result that depends on whether a file exists (a rod description
/// beside the built-in one, a calibration store's folder) records its path's state.
pub fn path_state(path: &Path) -> String {
    if path.is_file() {
        return match sha256_file(path) {
            Ok(h) => format!("file {h}"),
            Err(_) => "unreadable".into(),
        };
    }
    if !path.is_dir() {
        return "absent".into();
    }
    let Ok(rd) = std::fs::read_dir(path) else {
        return "unreadable".into();
    };
    let mut names: Vec<std::ffi::OsString> = rd.flatten().map(|e| e.file_name()).collect();
    names.sort();
    let mut k = ContentKey::new("folder state");
    for n in names {
        let entry = path.join(&n);
        // a link to a folder counts by its target's name, not walked: a link back up the
        // tree would never end
        let linked_dir = std::fs::symlink_metadata(&entry)
            .is_ok_and(|m| m.file_type().is_symlink())
            && entry.is_dir();
        let state = if linked_dir {
            format!(
                "link {}",
                std::fs::read_link(&entry).unwrap_or_default().display()
            )
        } else {
            path_state(&entry)
        };
        k.text(&n.to_string_lossy()).text(&state);
    }
    format!("dir {}", k.finish())
}

#[cfg(test)]
mod tests {
    /// The build names the version and a 64-bit hash of the sources (`build.rs`), and every
    /// content key starts with it.
    #[test]
    fn keys_carry_the_build() {
        let (v, src) = crate::BUILD.split_once('+').unwrap();
        assert_eq!(v, crate::VERSION);
        assert!(
            src.len() == 16 && src.bytes().all(|b| b.is_ascii_hexdigit()),
            "{src}"
        );
        let key = |build: &str| {
            let mut h = sha2::Sha256::new();
            use sha2::Digest;
            for part in [build, "k"] {
                h.update((part.len() as u64).to_le_bytes());
                h.update(part.as_bytes());
            }
            h.finalize()
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect::<String>()
        };
        assert_eq!(super::ContentKey::new("k").finish(), key(crate::BUILD));
        assert_ne!(super::ContentKey::new("k").finish(), key(crate::VERSION));
    }

    /// A folder's state changes when a file in it is added, changed or removed, a file's
    /// when a byte changes; a missing path is absent.
    #[test]
    fn path_states_follow_their_contents() {
        use super::path_state;
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("store");
        assert_eq!(path_state(&d), "absent");
        std::fs::create_dir_all(d.join("R1")).unwrap();
        let empty = path_state(&d);
        assert!(empty.starts_with("dir "), "{empty}");
        std::fs::write(d.join("R1/2026-01-01.toml"), "a").unwrap();
        let one = path_state(&d);
        assert_ne!(one, empty);
        std::fs::write(d.join("R1/2026-01-01.toml"), "b").unwrap();
        let changed = path_state(&d);
        assert_ne!(changed, one);
        std::fs::write(d.join("R1/2026-01-01.toml"), "a").unwrap();
        assert_eq!(path_state(&d), one, "the same contents, the same state");
        std::fs::remove_file(d.join("R1/2026-01-01.toml")).unwrap();
        assert_eq!(path_state(&d), empty);
        assert!(path_state(&d.join("R1")).starts_with("dir "));
        // a link back up the tree is named, not walked
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(&d, d.join("R1/up")).unwrap();
            let looped = path_state(&d);
            assert!(looped.starts_with("dir ") && looped != empty);
        }
    }

    #[test]
    fn known_digest() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("abc");
        std::fs::write(&p, b"abc").unwrap();
        assert_eq!(
            super::sha256_file(&p).unwrap(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    /// The file's digest, taken on its own thread or not, is the one `sha2` (an independent
    /// implementation) gives for its bytes, across the 1 MiB read pieces and a length that is
    /// no multiple of SHA-256's 64-byte block; a missing file is its error, not a panic.
    #[test]
    fn digest_beside_the_work_is_the_files() {
        use sha2::Digest;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big");
        let bytes: Vec<u8> = (0..(3usize << 20) + 77)
            .map(|i| (i * 31 % 251) as u8)
            .collect();
        std::fs::write(&p, &bytes).unwrap();
        let want: String = sha2::Sha256::digest(&bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        let pending = super::PendingSha256::start(&p);
        assert_eq!(super::sha256_file(&p).unwrap(), want);
        assert_eq!(pending.wait().unwrap(), want);
        assert_eq!(
            super::sha256(&bytes).as_slice(),
            sha2::Sha256::digest(&bytes).as_slice()
        );
        let missing = super::PendingSha256::start(&dir.path().join("none")).wait();
        assert_eq!(missing.unwrap_err().kind(), std::io::ErrorKind::NotFound);
    }

    /// A large file's digest is kept and served again while the file is unchanged; a file
    /// rewritten with other bytes of the same size is hashed again (its change time moved),
    /// and a damaged entry is not trusted.
    #[test]
    fn kept_digests_follow_the_file() {
        use sha2::Digest;
        let dir = tempfile::tempdir().unwrap();
        let store = dir.path().join("store");
        let p = dir.path().join("rec.h5");
        let mut bytes = vec![7u8; super::REMEMBERED_FROM as usize + 5];
        std::fs::write(&p, &bytes).unwrap();
        let want = |b: &[u8]| -> String {
            sha2::Sha256::digest(b)
                .iter()
                .map(|x| format!("{x:02x}"))
                .collect()
        };
        let first = super::sha256_file_kept_in(&p, Some(&store)).unwrap();
        assert_eq!(first, want(&bytes));
        let entries: Vec<_> = std::fs::read_dir(&store).unwrap().flatten().collect();
        assert_eq!(entries.len(), 1, "one entry kept");
        let kept = std::fs::read_to_string(entries[0].path()).unwrap();
        assert!(kept.starts_with(&format!("{first}\n")), "{kept}");
        // served from the store: an entry sealed by this user shows through (the file's
        // state did not change), so the store is really consulted...
        let forged = "f".repeat(64);
        let sealed = super::entry_text(&entries[0].path(), &forged);
        std::fs::write(entries[0].path(), &sealed).unwrap();
        assert_eq!(
            super::sha256_file_kept_in(&p, Some(&store)).unwrap(),
            forged
        );
        // ...a digest written without this user's seal is not (issue 31 case 3)...
        for unsealed in [forged.clone(), kept.replacen(&first, &forged, 1)] {
            std::fs::write(entries[0].path(), &unsealed).unwrap();
            assert_eq!(super::sha256_file_kept_in(&p, Some(&store)).unwrap(), first);
        }
        // ...and a damaged entry is not trusted
        std::fs::write(entries[0].path(), "not a digest").unwrap();
        assert_eq!(super::sha256_file_kept_in(&p, Some(&store)).unwrap(), first);
        // the same size, other bytes: hashed again
        std::thread::sleep(std::time::Duration::from_millis(20));
        bytes[3] = 8;
        std::fs::write(&p, &bytes).unwrap();
        assert_eq!(
            super::sha256_file_kept_in(&p, Some(&store)).unwrap(),
            want(&bytes)
        );
        // a small file is never kept
        let small = dir.path().join("small.csv");
        std::fs::write(&small, b"abc").unwrap();
        let empty = tempfile::tempdir().unwrap();
        super::sha256_file_kept_in(&small, Some(empty.path())).unwrap();
        assert_eq!(std::fs::read_dir(empty.path()).unwrap().count(), 0);
    }

    /// Parts are length-prefixed: ("ab", "c") and ("a", "bc") differ; a float's last bit
    /// changes the key; the same parts give the same key.
    #[test]
    fn content_keys_separate_parts_and_bits() {
        use super::ContentKey;
        let key = |a: &str, b: &str, x: f64| {
            let mut k = ContentKey::new("t");
            k.text(a).text(b).f64(x);
            k.finish()
        };
        assert_ne!(key("ab", "c", 1.0), key("a", "bc", 1.0));
        assert_ne!(
            key("a", "b", 1.0),
            key("a", "b", f64::from_bits(1.0f64.to_bits() + 1))
        );
        assert_eq!(key("a", "b", 0.5), key("a", "b", 0.5));
        assert_eq!(key("a", "b", 0.5).len(), 64);
    }
}
