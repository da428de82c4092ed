//! Provenance of outputs: content hashes of inputs and the blastlab version.

use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::Path;

/// SHA-256 of a file's content, lowercase hex, read in 1 MiB pieces.
pub fn sha256_file(path: &Path) -> std::io::Result<String> {
    let mut f = std::fs::File::open(path)?;
    let mut h = Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = f.read(&mut buf)?;
        if n == 0 {
            break;
        }
        h.update(&buf[..n]);
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// A content key: SHA-256 over typed parts, each length-prefixed (so no two different
/// sequences of parts hash alike), the blastlab version first. Floats go in by their bits:
/// two inputs share a key only if every number is the same to the last bit.
pub struct ContentKey(Sha256);

impl ContentKey {
    /// A key for one kind of result (e.g. "fv_history") of this build of blastlab
    /// ([`crate::BUILD`]: its version and sources).
    pub fn new(kind: &str) -> Self {
        let mut k = ContentKey(Sha256::new());
        k.text(crate::BUILD).text(kind);
        k
    }

    pub fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.0.update((b.len() as u64).to_le_bytes());
        self.0.update(b);
        self
    }

    pub fn text(&mut self, s: &str) -> &mut Self {
        self.bytes(s.as_bytes())
    }

    pub fn f64(&mut self, x: f64) -> &mut Self {
        self.0.update(x.to_bits().to_le_bytes());
        self
    }

    pub fn f64s(&mut self, x: &[f64]) -> &mut Self {
        self.0.update((x.len() as u64).to_le_bytes());
        for v in x {
            self.0.update(v.to_bits().to_le_bytes());
        }
        self
    }

    pub fn u64(&mut self, x: u64) -> &mut Self {
        self.0.update(x.to_le_bytes());
        self
    }

    /// The key, lowercase hex.
    pub fn finish(self) -> String {
        self.0
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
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
