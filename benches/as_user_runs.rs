//! Whole commands as a user runs them, against the Python a lab would write for the same
//! work on the same file (`cargo bench --bench as_user_runs [-- FILTER]`; rounds from
//! `BLASTLAB_BENCH_ROUNDS`, default 7; `BLASTLAB_BENCH_DIR=DIR` keeps the files there).
//!
//! The record is the 2 s, 6-channel synthetic shot (30 MB of f32) rewritten by h5py in its
//! defaults (`python_shapes.py write`), with the CSV numpy writes and the MCAP the python mcap
//! writer makes. Each round runs the built `blastlab` and then the Python peer
//! (`benches/python_peers.py`), each a fresh process, so the two share the machine's load;
//! the table gives medians. Python's figures are two: the whole process (interpreter start and
//! imports included) and its work alone (after the imports: what a notebook would wait for);
//! the ratio a target is judged on is the stricter, Python's work against blastlab's whole
//! process. Needs the test command's venv (`.venv-xtest`, with benches/requirements.txt).

use blastlab::record;
use blastlab::twin::synthetic::lab_like_record;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

const N: usize = 1_250_000;

struct Case {
    name: &'static str,
    /// Run blastlab with its digest store off (`BLASTLAB_DIGEST_STORE=off`): what the first
    /// command on a new record pays.
    first: bool,
    blastlab: Vec<String>,
    python: Option<Vec<String>>,
}

fn main() {
    // `cargo test --all-targets` runs bench targets without `--bench`: nothing to time then
    if !std::env::args().any(|a| a == "--bench") {
        println!("as_user_runs: timed by `cargo bench --bench as_user_runs`, not by cargo test");
        return;
    }
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let rounds: usize = std::env::var("BLASTLAB_BENCH_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(7);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let py = root.join(".venv-xtest/bin/python");
    if !py.exists() {
        eprintln!("as_user_runs: no .venv-xtest (bash scripts/setup.sh --python; .venv-xtest/bin/pip install -r benches/requirements.txt)");
        return;
    }
    // BLASTLAB_BENCH_DIR keeps the files (to profile one command by hand)
    let dir = tempfile::tempdir().expect("temp dir");
    let kept = std::env::var_os("BLASTLAB_BENCH_DIR").map(PathBuf::from);
    if let Some(k) = &kept {
        std::fs::create_dir_all(k).expect("BLASTLAB_BENCH_DIR");
    }
    let d = kept.as_deref().unwrap_or(dir.path());
    write_files(&root, &py, d);
    let exe = env!("CARGO_BIN_EXE_blastlab");
    println!(
        "| command ({rounds} rounds, medians) | blastlab | Python process | Python work | work / blastlab |"
    );
    println!("|---|---|---|---|---|");
    for c in cases(&root, &py, d) {
        if filter
            .as_ref()
            .is_some_and(|f| !c.name.contains(f.as_str()))
        {
            continue;
        }
        time_case(exe, &c, d, rounds);
    }
    println!();
    fv_table(exe, d, filter.as_deref(), rounds.div_ceil(2).min(3));
}

/// The bench record in `d` as blastlab writes it, and the peers' HDF5, CSV and MCAP of it.
fn write_files(root: &Path, py: &Path, d: &Path) {
    let rec = lab_like_record("BENCH", N, 42);
    let src = d.join("bench.h5");
    record::write_record(&rec, &src).expect("write the record");
    let ok = Command::new(py)
        .arg(root.join("benches/python_shapes.py"))
        .args(["write", s(&src), s(d)])
        .status()
        .is_ok_and(|st| st.success());
    assert!(ok, "python_shapes.py write failed");
}

/// The commands timed, each with its Python peer (none for the campaigns).
fn cases(root: &Path, py: &Path, d: &Path) -> Vec<Case> {
    let peers = root.join("benches/python_peers.py");
    let p = |args: &[&str]| -> Option<Vec<String>> {
        let mut v = vec![s(py).to_string(), s(&peers).to_string()];
        v.extend(args.iter().map(|a| a.to_string()));
        Some(v)
    };
    let h5 = d.join("h5py_contig.h5");
    let csv = d.join("numpy.csv");
    let mcap = d.join("python.mcap");
    let conv_b = d.join("conv_blastlab.h5");
    let conv_p = d.join("conv_python.h5");
    let camp = d.join("campaign");
    let twin = root.join("fixtures/twin");
    let reduce = args(&[
        "reduce",
        s(&h5),
        "--factor",
        "6.11e5",
        "--models",
        "none",
        "--json",
    ]);
    vec![
        Case {
            name: "floor (--version / python start)",
            first: false,
            blastlab: args(&["--version"]),
            python: p(&["floor"]),
        },
        Case {
            name: "info HDF5 --json",
            first: false,
            blastlab: args(&["info", s(&h5), "--json"]),
            python: p(&["info", s(&h5)]),
        },
        Case {
            name: "info CSV --json",
            first: false,
            blastlab: args(&["info", s(&csv), "--json"]),
            python: p(&["info", s(&csv)]),
        },
        Case {
            name: "info MCAP --json",
            first: false,
            blastlab: args(&["info", s(&mcap), "--json"]),
            python: p(&["info", s(&mcap)]),
        },
        Case {
            name: "reduce --models none --json, first run of a record",
            first: true,
            blastlab: reduce.clone(),
            python: p(&["reduce", s(&h5)]),
        },
        Case {
            name: "reduce --models none --json",
            first: false,
            blastlab: reduce.clone(),
            python: p(&["reduce", s(&h5)]),
        },
        Case {
            name: "convert HDF5 -> HDF5",
            first: false,
            blastlab: args(&["convert", s(&h5), s(&conv_b), "--force"]),
            python: p(&["convert", s(&h5), s(&conv_p)]),
        },
        Case {
            name: "campaign fixtures/twin --models none",
            first: false,
            blastlab: args(&["campaign", s(&twin), "--models", "none", "--json"]),
            python: None,
        },
        Case {
            name: "campaign fixtures/twin --out (models)",
            first: false,
            blastlab: args(&["campaign", s(&twin), "--out", s(&camp), "--json"]),
            python: None,
        },
    ]
}

/// One untimed run of each, then `rounds` rounds alternating blastlab and its peer; one row
/// of medians.
fn time_case(exe: &str, c: &Case, d: &Path, rounds: usize) {
    // one untimed run each: the files in the page cache, a record's digest kept
    let env: &[(&str, &str)] = if c.first {
        &[("BLASTLAB_DIGEST_STORE", "off")]
    } else {
        &[]
    };
    run_in(exe, &c.blastlab, d, env);
    if let Some(py) = &c.python {
        run(&py[0], &py[1..], d);
    }
    let (mut tb, mut tp, mut wp) = (vec![], vec![], vec![]);
    for _ in 0..rounds {
        tb.push(run_in(exe, &c.blastlab, d, env).0);
        if let Some(py) = &c.python {
            let (t, out) = run(&py[0], &py[1..], d);
            tp.push(t);
            wp.push(work(&out));
        }
    }
    let b = median(&mut tb);
    if c.python.is_some() {
        let (pt, pw) = (median(&mut tp), median(&mut wp));
        println!(
            "| `{}` | {:.1} ms | {:.1} ms | {:.1} ms | {:.2}x |",
            c.name,
            b * 1e3,
            pt * 1e3,
            pw * 1e3,
            pw / b
        );
    } else {
        println!("| `{}` | {:.1} ms | | | |", c.name, b * 1e3);
    }
}

/// `model fv` over a spread of loads (issue 27): the seed's 3.5 MPa step (Sec 4.5), Friedlander
/// blasts on cement-384 and cement-480, the seed's Sec 3.6 blast as stated (10 MPa, 1/e in
/// 0.32 ms) on al-foam-351 (the library's al-foam-150, the foam of Sec 3.6, has no load
/// envelope, so the finite volumes cannot take it), a rigid impactor (Sec 4.7.1), each at
/// 100, 1000 and 2000 cells,
/// whole process; the rate is the run's cell updates (its `--json` stats) over the wall time.
fn fv_table(exe: &str, d: &Path, filter: Option<&str>, rounds: usize) {
    if filter.is_some_and(|f| !"model fv".contains(f)) {
        return;
    }
    let cases: [(&str, [&str; 6]); 6] = [
        (
            "step 3.5 MPa, al-foam-351, 0.2 m",
            [
                "al-foam-351",
                "0.2m",
                "--load",
                "step:3.5MPa",
                "--boundary",
                "fixed",
            ],
        ),
        (
            "friedlander 1.3 MPa 6 ms, cement-384, 0.2 m",
            [
                "cement-384",
                "0.2m",
                "--load",
                "friedlander:1.3MPa:6ms:1.2",
                "--boundary",
                "fixed",
            ],
        ),
        (
            "friedlander 2 MPa 6 ms, cement-384, 0.1 m, rod",
            [
                "cement-384",
                "0.1m",
                "--load",
                "friedlander:2MPa:6ms:1.5",
                "--boundary",
                "elastic:2700kg/m3:5100m/s",
            ],
        ),
        (
            "friedlander 1.3 MPa 6 ms, cement-480, 0.15 m",
            [
                "cement-480",
                "0.15m",
                "--load",
                "friedlander:1.3MPa:6ms:1.2",
                "--boundary",
                "fixed",
            ],
        ),
        (
            "Sec 3.6 blast 10 MPa 0.32 ms, al-foam-351, 0.4 m",
            [
                "al-foam-351",
                "0.4m",
                "--load",
                "exponential:10MPa:0.32ms",
                "--boundary",
                "fixed",
            ],
        ),
        (
            "impactor 320 kg/m2 at 52.6 m/s, al-foam-351, 0.2 m",
            [
                "al-foam-351",
                "0.2m",
                "--impactor",
                "320kg/m2:52.6m/s",
                "--boundary",
                "fixed",
            ],
        ),
    ];
    println!("| `model fv` ({rounds} rounds, medians, whole process) | cells | t_end | wall | cell updates | M updates/s |");
    println!("|---|---|---|---|---|---|");
    for (name, c) in cases {
        for cells in [100usize, 1000, 2000] {
            // the same simulated time at every resolution where it stays a few seconds
            let t_end = match (c[3], cells) {
                ("step:3.5MPa", _) => "0.3543ms",
                ("exponential:10MPa:0.32ms", _) => "3ms",
                ("320kg/m2:52.6m/s", _) => "2ms",
                (_, 2000) => "3ms",
                _ => "10ms",
            };
            let cells_s = cells.to_string();
            let a = args(&[
                "model",
                "fv",
                "--material",
                c[0],
                "--length",
                c[1],
                c[2],
                c[3],
                "--boundary",
                c[5],
                "--cells",
                &cells_s,
                "--t-end",
                t_end,
                "--json",
            ]);
            let (_, out) = run(exe, &a, d);
            let v: serde_json::Value = serde_json::from_str(&out).expect("model fv --json");
            let updates = find_u64(&v, "cell_updates").expect("cell_updates in model fv --json");
            let mut t: Vec<f64> = (0..rounds).map(|_| run(exe, &a, d).0).collect();
            let w = median(&mut t);
            println!(
                "| {name} | {cells} | {t_end} | {:.0} ms | {:.3e} | {:.1} |",
                w * 1e3,
                updates as f64,
                updates as f64 / w / 1e6
            );
        }
    }
    println!();
}

/// The first value under `key` anywhere in a JSON document.
fn find_u64(v: &serde_json::Value, key: &str) -> Option<u64> {
    match v {
        serde_json::Value::Object(m) => m
            .get(key)
            .and_then(|x| x.as_u64())
            .or_else(|| m.values().find_map(|x| find_u64(x, key))),
        serde_json::Value::Array(a) => a.iter().find_map(|x| find_u64(x, key)),
        _ => None,
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temp path")
}

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|x| x.to_string()).collect()
}

/// One process, its wall time and stdout; a failure stops the benchmark (a figure of a
/// failing command would be meaningless).
fn run(exe: &str, a: &[String], cwd: &Path) -> (f64, String) {
    run_in(exe, a, cwd, &[])
}

fn run_in(exe: &str, a: &[String], cwd: &Path, env: &[(&str, &str)]) -> (f64, String) {
    let t = Instant::now();
    let out = Command::new(exe)
        .args(a)
        .envs(env.iter().copied())
        .current_dir(cwd)
        .output()
        .expect("start the process");
    let dt = t.elapsed().as_secs_f64();
    assert!(
        out.status.success(),
        "{exe} {a:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    (dt, String::from_utf8_lossy(&out.stdout).into_owned())
}

fn work(out: &str) -> f64 {
    out.lines()
        .rev()
        .find_map(|l| l.strip_prefix("work_s="))
        .and_then(|v| v.trim().parse().ok())
        .expect("the peer prints work_s= last")
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}
