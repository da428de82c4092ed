//! The build's source identity: a hash of the sources blastlab is compiled from (`src/`,
//! the files it embeds, the manifest and the lock file), as `BLASTLAB_SOURCE`. The caches
//! key their entries by the version and this hash, so a run made by one build is never
//! taken back by a build of other sources, even under the same version number.

use std::path::{Path, PathBuf};

/// 64-bit FNV-1a: stable across toolchains and machines (std's hasher is not promised to be).
fn fnv(h: &mut u64, bytes: &[u8]) {
    for b in bytes {
        *h ^= u64::from(*b);
        *h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let mut paths = Vec::new();
    files(Path::new("src"), &mut paths);
    for f in [
        "Cargo.toml",
        "Cargo.lock",
        "build.rs",
        "data/rods/R1.toml",
        "pipelines/materials.toml",
        "pipelines/campaign.toml",
    ] {
        paths.push(PathBuf::from(f));
    }
    paths.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in &paths {
        let rel = p.to_string_lossy().replace('\\', "/");
        fnv(&mut h, rel.as_bytes());
        fnv(&mut h, &[0]);
        let bytes = std::fs::read(p).unwrap_or_default();
        fnv(&mut h, &(bytes.len() as u64).to_le_bytes());
        fnv(&mut h, &bytes);
        println!("cargo:rerun-if-changed={rel}");
    }
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rustc-env=BLASTLAB_SOURCE={h:016x}");
}
