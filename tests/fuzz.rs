//! Fuzzing on stable Rust (cargo-fuzz needs a nightly toolchain, which cannot be installed
//! here): a mutational fuzzer over seed inputs for every reader and parser a user's file or
//! flag reaches. docs/FUZZING.md says how to run it long.
//!
//! - File readers (CSV, foreign export, HDF5, MCAP, calibration, material, scenario, rod) run
//!   through the `blastlab` binary, one process per input, so a crash inside libhdf5 or a
//!   hang is caught as what it is (a signal, or no answer within [`HANG_S`]) instead of taking
//!   the harness down. An input passes when the process answers 0 or 2 (bad input) within
//!   the time, without "panicked" on stderr.
//! - String parsers (quantities, load specs) run in-process under `catch_unwind`.
//!
//! A failing input is saved under `tests/fuzz-regressions/TARGET/` and every saved input is
//! replayed by `saved_inputs_still_pass` in the test command. `BLASTLAB_FUZZ_SECS` sets the
//! time per target (default: a 1 s smoke run each), `BLASTLAB_FUZZ_TARGET` picks one target,
//! `BLASTLAB_FUZZ_SEED` the random seed (default: fixed, so the smoke run is reproducible).

mod common;
use blastlab::record::write_record;
use blastlab::twin::synthetic::lab_like_record;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An input taking longer than this is a hang.
const HANG_S: f64 = 20.0;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Tokens a hostile or careless file holds.
const TOKENS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "1e-320",
    "9999999999999999999",
    "",
    ",",
    ";",
    "\t",
    "\n",
    "\r\n",
    "#",
    ":",
    "=",
    "\"",
    "[",
    "]",
    "{",
    "}",
    ".",
    "..",
    "/",
    "../../x",
    "\u{feff}",
    "\0",
    "é",
    "MPa",
    "mm",
    "s",
    "kHz",
    "@",
    "record:",
    "P1",
    "t_s",
];

/// One mutation of `seed`: byte flips, random bytes, tokens, deletions, duplications,
/// truncation, splices of another part of the seed (a few at once).
fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = v.len();
        match rng.below(8) {
            0 if n > 0 => {
                let i = rng.below(n);
                v[i] ^= 1 << rng.below(8);
            }
            1 if n > 0 => {
                let i = rng.below(n);
                v[i] = rng.next() as u8;
            }
            2 => {
                let i = rng.below(n + 1);
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                v.splice(i..i, t.iter().copied());
            }
            3 if n > 0 => {
                let i = rng.below(n);
                let len = 1 + rng.below((n - i).min(64));
                v.drain(i..i + len);
            }
            4 if n > 0 => {
                let i = rng.below(n);
                let len = 1 + rng.below((n - i).min(256));
                let part = v[i..i + len].to_vec();
                let j = rng.below(v.len() + 1);
                v.splice(j..j, part);
            }
            5 if n > 0 => v.truncate(rng.below(n)),
            6 if n > 8 => {
                // overwrite a little-endian integer field with an extreme value
                let i = rng.below(n - 8);
                let x: u64 = match rng.below(4) {
                    0 => u64::MAX,
                    1 => 0,
                    2 => 1 << 31,
                    _ => rng.next(),
                };
                let w = [1, 2, 4, 8][rng.below(4)];
                v[i..i + w].copy_from_slice(&x.to_le_bytes()[..w]);
            }
            _ if n > 0 => {
                // replace a digit run by a token
                let i = rng.below(n);
                if v[i].is_ascii_digit() {
                    let mut j = i;
                    while j < v.len() && (v[j].is_ascii_digit() || v[j] == b'.') {
                        j += 1;
                    }
                    let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                    v.splice(i..j, t.iter().copied());
                }
            }
            _ => v.extend_from_slice(TOKENS[rng.below(TOKENS.len())].as_bytes()),
        }
    }
    v
}

/// How an input is run.
#[derive(Clone, Copy)]
enum Runner {
    /// Write to this file (a name inside a fresh folder, or an extension for `in.EXT`) and
    /// run the binary with these arguments (`{}` = the file, `{dir}` = the folder).
    Cli(&'static str, &'static [&'static str]),
    /// Call a parser in-process.
    InProcess(fn(&str)),
}

struct Target {
    name: &'static str,
    seeds: Vec<Vec<u8>>,
    runner: Runner,
}

fn seeds_dir() -> PathBuf {
    root().join("tests/fuzz-regressions")
}

fn small_record(ext: &str) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(format!("s.{ext}"));
    let mut r = lab_like_record("FZ", 600, 4);
    r.meta.set("date", "2026-11-16");
    write_record(&r, &p).unwrap();
    std::fs::read(p).unwrap()
}

/// A small record as h5py writes it by default: contiguous f32 datasets, no filter (the
/// contiguous fast path's input).
fn contiguous_h5() -> Vec<u8> {
    use hdf5::types::VarLenUnicode;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("c.h5");
    let r = lab_like_record("FZ", 600, 4);
    // no file lock: a child process the other fuzz test spawns meanwhile would inherit the
    // descriptor (libhdf5 does not set close-on-exec) and hold the lock (as record::hdf5's
    // writer does)
    let f = hdf5::File::with_options()
        .with_fapl(|p| p.file_locking(false))
        .create(&p)
        .unwrap();
    for (k, v) in [("shot_id", "FZ"), ("kind", "foam"), ("date", "2026-11-16")] {
        let v: VarLenUnicode = v.parse().unwrap();
        f.new_attr::<VarLenUnicode>()
            .create(k)
            .unwrap()
            .write_scalar(&v)
            .unwrap();
    }
    f.new_attr::<f64>()
        .create("sample_rate_hz")
        .unwrap()
        .write_scalar(&625000.0)
        .unwrap();
    let g = f.create_group("channels").unwrap();
    for c in &r.channels {
        g.new_dataset_builder()
            .with_data(&c.samples)
            .create(c.name.as_str())
            .unwrap();
    }
    drop(g);
    f.close().unwrap();
    let name = &r.channels[0].name;
    assert_eq!(
        blastlab::record::hdf5::fast_path_of(&p, name).unwrap(),
        Some("contiguous")
    );
    std::fs::read(p).unwrap()
}

fn head_lines(path: &Path, n: usize) -> Vec<u8> {
    let t = String::from_utf8_lossy(&std::fs::read(path).unwrap()).into_owned();
    let mut s: String = t.lines().take(n).collect::<Vec<_>>().join("\n");
    s.push('\n');
    s.into_bytes()
}

fn quantity(text: &str) {
    use blastlab::units::*;
    for d in [
        LENGTH,
        TIME,
        PRESSURE,
        IMPULSE,
        DENSITY,
        FREQUENCY,
        VELOCITY,
        DIMENSIONLESS,
    ] {
        if let Ok(v) = parse_quantity(text, d) {
            assert!(v.is_finite(), "{text:?} parsed to {v}");
        }
    }
}

fn load_spec(text: &str) {
    if let Ok(load) = blastlab::lab::load::parse(text) {
        for t in [0.0, 1e-6, 1e-3, 1.0] {
            let p = load.at(t);
            assert!(!p.is_nan(), "{text:?} at {t}: NaN");
        }
    }
}

fn targets() -> Vec<Target> {
    let materials = std::fs::read_to_string(root().join("pipelines/materials.toml")).unwrap();
    let one_material = materials
        .split("\n[")
        .nth(3)
        .map(|s| s.split_once('\n').map_or("", |x| x.1).to_string())
        .unwrap();
    let calibration = b"rod_id = \"R1\"\ndate = \"2026-11-16\"\nfactor_pa_per_v = 612000.0\nuncertainty_rel = 0.004\nreference = \"P2\"\nring_period_s = 6.42e-5\nfilter_window_s = 6.42e-5\n".to_vec();
    let scenario = b"[blasts.a]\npulse = \"friedlander:1.2MPa:8ms:1\"\n[[shot]]\nid = \"D9\"\nkind = \"direct\"\nblast = \"a\"\nlayout = \"csv\"\nseed = 3\nduration = \"4ms\"\n".to_vec();
    let external = root().join("../shared/data/external-daq");
    let mut foreign: Vec<Vec<u8>> = std::fs::read_dir(&external)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "txt"))
                .map(|p| head_lines(&p, 60))
                .collect()
        })
        .unwrap_or_default();
    foreign.push(b"Samplerate;625000 Hz\nTriggerSample;10\nZeit;A1;A2\ns;V;V\n0;0,1;0,2\n1,6e-6;0,2;0,3\n3,2e-6;0,1;0,1\n".to_vec());
    vec![
        Target {
            name: "csv",
            seeds: vec![
                small_record("csv"),
                head_lines(&fixture("twin/D01.csv"), 120),
            ],
            runner: Runner::Cli("csv", &["info", "{}", "--json"]),
        },
        Target {
            name: "foreign",
            seeds: foreign,
            runner: Runner::Cli("txt", &["info", "{}", "--json"]),
        },
        Target {
            name: "hdf5",
            seeds: vec![small_record("h5"), contiguous_h5()],
            runner: Runner::Cli("h5", &["info", "{}", "--json"]),
        },
        Target {
            name: "mcap",
            seeds: vec![small_record("mcap")],
            runner: Runner::Cli("mcap", &["info", "{}", "--json"]),
        },
        Target {
            name: "calibration",
            seeds: vec![calibration],
            runner: Runner::Cli(
                "R1/2026-11-16.toml",
                &["calibration", "show", "R1", "--calibration-dir", "{dir}"],
            ),
        },
        Target {
            name: "material",
            seeds: vec![one_material.into_bytes()],
            runner: Runner::Cli(
                "toml",
                &[
                    "model",
                    "rppl",
                    "--material",
                    "{}",
                    "--length",
                    "100mm",
                    "--load",
                    "step:1MPa",
                ],
            ),
        },
        Target {
            name: "scenario",
            seeds: vec![scenario],
            runner: Runner::Cli("toml", &["twin", "{}", "{}.out", "--max-work", "1e7"]),
        },
        Target {
            name: "quantity",
            seeds: [
                "184mm", "1.3MPa", "3.3kPa.s", "384kg/m3", "625kHz", "1e-3s", "20degC",
            ]
            .iter()
            .map(|s| s.as_bytes().to_vec())
            .collect(),
            runner: Runner::InProcess(quantity),
        },
        Target {
            name: "loadspec",
            seeds: [
                "friedlander:1.2MPa:10ms:1",
                "steps:1MPa@0,2MPa@1ms",
                "triangle:1MPa:2ms",
                "exponential:2MPa:3ms",
                "step:1MPa",
            ]
            .iter()
            .map(|s| s.as_bytes().to_vec())
            .collect(),
            runner: Runner::InProcess(load_spec),
        },
    ]
}

/// Run one input; Err(why) when it failed.
fn run_one(t: &Target, input: &[u8]) -> Result<(), String> {
    match t.runner {
        Runner::InProcess(f) => {
            let text = String::from_utf8_lossy(input).into_owned();
            let started = Instant::now();
            let r = std::panic::catch_unwind(|| f(&text));
            if started.elapsed().as_secs_f64() > HANG_S {
                return Err("took longer than the hang limit".into());
            }
            r.map_err(|e| {
                e.downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "panic".into())
            })
        }
        Runner::Cli(ext, args) => {
            let dir = tempfile::tempdir().unwrap();
            let file = if ext.contains('/') {
                dir.path().join(ext)
            } else {
                dir.path().join(format!("in.{ext}"))
            };
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(&file, input).unwrap();
            let f = file.to_str().unwrap();
            let d = dir.path().to_str().unwrap();
            let args: Vec<String> = args
                .iter()
                .map(|a| a.replace("{dir}", d).replace("{}", f))
                .collect();
            let mut child = Command::new(env!("CARGO_BIN_EXE_blastlab"))
                .args(&args)
                .current_dir(dir.path())
                .env("BLASTLAB_CALIBRATION_DIR", dir.path())
                .stdin(Stdio::null())
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            let started = Instant::now();
            loop {
                if let Some(status) = child.try_wait().unwrap() {
                    let mut err = String::new();
                    use std::io::Read;
                    child.stderr.take().unwrap().read_to_string(&mut err).ok();
                    return match status.code() {
                        Some(0) | Some(2) if !err.contains("panicked") => Ok(()),
                        Some(c) => Err(format!("exit {c}: {}", err.trim())),
                        None => Err(format!("killed by a signal: {status}; {}", err.trim())),
                    };
                }
                if started.elapsed().as_secs_f64() > HANG_S {
                    child.kill().ok();
                    child.wait().ok();
                    return Err(format!("no answer within {HANG_S} s"));
                }
                std::thread::sleep(Duration::from_millis(2));
            }
        }
    }
}

fn save(target: &str, input: &[u8]) -> PathBuf {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    input.hash(&mut h);
    let d = seeds_dir().join(target);
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(format!("{:016x}", h.finish()));
    std::fs::write(&p, input).unwrap();
    p
}

#[test]
fn fuzz_every_reader_and_parser() {
    let secs: f64 = std::env::var("BLASTLAB_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let only = std::env::var("BLASTLAB_FUZZ_TARGET").ok();
    let seed: u64 = std::env::var("BLASTLAB_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(14);
    let mut failures = Vec::new();
    for t in targets() {
        if only.as_deref().is_some_and(|o| o != t.name) {
            continue;
        }
        assert!(!t.seeds.is_empty(), "{}: no seeds", t.name);
        let mut rng = Rng(seed ^ (t.name.len() as u64 * 0x1234_5678));
        // the seeds themselves first: they must pass
        for s in &t.seeds {
            if let Err(why) = run_one(&t, s) {
                failures.push(format!("{} seed: {why}", t.name));
            }
        }
        let started = Instant::now();
        let mut n = 0u64;
        let mut corpus = t.seeds.clone();
        while started.elapsed().as_secs_f64() < secs {
            let base = &corpus[rng.below(corpus.len())];
            let input = mutate(base, &mut rng);
            n += 1;
            match run_one(&t, &input) {
                Ok(()) => {
                    // keep some mutants as new bases so mutations compound
                    if rng.below(8) == 0 && corpus.len() < 64 {
                        corpus.push(input);
                    }
                }
                Err(why) => {
                    let p = save(t.name, &input);
                    failures.push(format!("{}: {why} (saved as {})", t.name, p.display()));
                }
            }
        }
        eprintln!(
            "fuzz {}: {n} inputs in {:.0} s",
            t.name,
            started.elapsed().as_secs_f64()
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every input a fuzz run ever saved (a crash, a hang, a panic, a wrong exit code) is run
/// again: each must now pass.
#[test]
fn saved_inputs_still_pass() {
    let targets = targets();
    let Ok(dirs) = std::fs::read_dir(seeds_dir()) else {
        return;
    };
    let mut failures = Vec::new();
    for d in dirs.filter_map(|e| e.ok()) {
        let name = d.file_name().to_string_lossy().into_owned();
        let t = targets
            .iter()
            .find(|t| t.name == name)
            .unwrap_or_else(|| panic!("tests/fuzz-regressions/{name}: no such target"));
        for f in std::fs::read_dir(d.path()).unwrap().filter_map(|e| e.ok()) {
            let input = std::fs::read(f.path()).unwrap();
            if let Err(why) = run_one(t, &input) {
                failures.push(format!("{}: {why}", f.path().display()));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
