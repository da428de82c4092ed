//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// Run the blastlab binary; returns (exit code, stdout, stderr).
pub fn blastlab(args: &[&str]) -> (i32, String, String) {
    blastlab_env(args, &[])
}

pub fn blastlab_env(args: &[&str], env: &[(&str, &str)]) -> (i32, String, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_blastlab"));
    cmd.args(args);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().expect("run blastlab");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every `.rs` file under `dir`, depth first.
pub fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().filter_map(|e| e.ok()) {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The repository root (where Cargo.toml is).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn fixture(rel: &str) -> PathBuf {
    root().join("fixtures").join(rel)
}

/// Names of the files in `dir` (to check that nothing partial was left behind).
pub fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Samples equal bit for bit.
pub fn same_bits(a: &[f32], b: &[f32]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// A minimal HDF5 shot file written by hand (not by blastlab): the required root
/// attributes, then whatever `build` puts in `/channels`.
pub fn h5_with(path: &Path, build: impl FnOnce(&hdf5::Group)) {
    let f = create_h5(path);
    for (k, v) in [("shot_id", "H1"), ("kind", "direct")] {
        let s: hdf5::types::VarLenUnicode = v.parse().unwrap();
        f.new_attr::<hdf5::types::VarLenUnicode>()
            .create(k)
            .unwrap()
            .write_scalar(&s)
            .unwrap();
    }
    f.new_attr::<i64>()
        .create("sample_rate_hz")
        .unwrap()
        .write_scalar(&625000i64)
        .unwrap();
    let g = f.create_group("channels").unwrap();
    build(&g);
}

/// Create an HDF5 file the way blastlab's writer does, without a file lock: test threads
/// spawn `blastlab` children while others write, the children inherit libhdf5's descriptor
/// (it is not close-on-exec), and an inherited lock would lock them out of the file.
pub fn create_h5(path: &Path) -> hdf5::File {
    hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .create(path)
        .unwrap()
}

/// The truth file of a record of the twin's bundled campaign.
pub fn twin_truth(id: &str) -> serde_json::Value {
    let p = fixture(&format!("twin/{id}.truth.json"));
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// Run the binary on a request that must succeed and answer in JSON; the parsed answer.
pub fn blastlab_json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = blastlab(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap()
}

/// A request the binary must refuse: exit code 2, nothing on stdout, `word` in the message.
pub fn assert_refused(args: &[&str], word: &str) {
    let (code, out, err) = blastlab(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(out.is_empty(), "{args:?}: {out}");
    assert!(err.contains(word), "{args:?}: {err}");
}

/// A JSON array of numbers.
pub fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// The cross tests' python: `BLASTLAB_PYTHON` or `.venv-xtest/bin/python` (the venv the test
/// command makes). Without it the tests say so and pass, unless `BLASTLAB_REQUIRE_PYTHON` is
/// set (as the test command sets it), when a missing venv fails them.
pub fn python() -> Option<PathBuf> {
    let p = std::env::var_os("BLASTLAB_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join(".venv-xtest/bin/python"));
    if p.exists() {
        return Some(p);
    }
    if std::env::var_os("BLASTLAB_REQUIRE_PYTHON").is_some() {
        panic!("no python venv at {}; run scripts/test.sh", p.display());
    }
    eprintln!(
        "SKIPPED: the Python cross tests need {} (scripts/test.sh creates it)",
        p.display()
    );
    None
}

/// The RPPL critical length (m) of cement-384 under a load spec (`model rppl --json`).
pub fn rppl_l_cr(load: &str) -> f64 {
    blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--load",
        load,
        "--json",
    ])["l_cr_m"]
        .as_f64()
        .unwrap()
}
