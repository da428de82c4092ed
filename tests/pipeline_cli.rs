//! `blastlab run PIPELINE` and `demo` through `pipelines/campaign.toml`: only what the
//! outputs need runs, a warm rerun does nothing, a finite-volume run is never made twice for
//! the same inputs, the outputs do not depend on the cache or the threads, and a bad
//! pipeline file is named at its line.

mod common;
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The shipped campaign pipeline on a copy of the bundled campaign, writing into `out`.
fn pipeline(dir: &Path, out: &Path) -> PathBuf {
    let shots = dir.join("shots");
    std::fs::create_dir_all(&shots).unwrap();
    for e in std::fs::read_dir(fixture("twin")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, shots.join(p.file_name().unwrap())).unwrap();
    }
    let text = std::fs::read_to_string(root().join("pipelines/campaign.toml"))
        .unwrap()
        .replace("\"../fixtures/twin\"", "\"shots\"")
        .replace("\"../demo-out\"", &format!("{:?}", out.to_str().unwrap()));
    let p = dir.join("campaign.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str], env: &[(&str, &str)]) -> Value {
    let (code, out, err) = blastlab_env(args, env);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

fn bytes(dir: &Path, files: &[&str]) -> Vec<Vec<u8>> {
    files
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}")))
        .collect()
}

const FILES: [&str; 11] = [
    "summary.json",
    "summary.md",
    "impulses.csv",
    "brackets.json",
    "calibration/R1.toml",
    "F480-L76/trace.csv",
    "F480-L76/reduction.json",
    "F480-L76/filtered.h5",
    "D02/trace.csv",
    "report/index.html",
    "report/F384-L200.html",
];

/// (reductions from the cache, shots reduced, records read for their header).
fn shots(r: &Value) -> (u64, u64, u64) {
    let n = |k: &str| r[k].as_u64().unwrap_or_else(|| panic!("{k}: {r}"));
    (n("shots_from_cache"), n("shots_reduced"), n("records_read"))
}

#[test]
fn a_warm_rerun_does_nothing_and_changes_rerun_only_what_they_touch() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = pipeline(dir.path(), &out);
    let ps = p.to_str().unwrap();
    let cold = run(&["run", ps, "--json"], &[]);
    let made = cold["fv_runs_made"].as_u64().unwrap();
    // 10 foam shots x 5 lengths, and the bisections
    assert!(made >= 50, "{cold}");
    // 13 blast shots reduced, 15 records read (the two quasi-static ones too)
    assert_eq!(shots(&cold), (0, 13, 15), "{cold}");
    let first = bytes(&out, &FILES);
    // warm: every output up to date, nothing loaded or run
    let warm = run(&["run", ps, "--json"], &[]);
    assert!(
        warm["plan"]["outputs"]
            .as_array()
            .unwrap()
            .iter()
            .all(|o| o["up_to_date"] == true),
        "{warm}"
    );
    assert_eq!(warm["fv_runs_made"], 0);
    assert_eq!(bytes(&out, &FILES), first);
    // a changed report option rewrites the outputs but makes no finite-volume run
    let r = run(
        &["run", ps, "--set", "report.formats=[\"svg\"]", "--json"],
        &[],
    );
    assert_eq!(r["fv_runs_made"], 0, "{r}");
    // no shot reduced again, no record read: every reduction from the cache
    assert_eq!(shots(&r), (13, 0, 0), "{r}");
    // (the bisections' runs are asked for again; the shots' come with their reductions)
    assert!(r["fv_runs_from_cache"].as_u64().unwrap() >= 10, "{r}");
    let report = r["plan"]["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["output"] == "report")
        .unwrap()
        .clone();
    assert!(
        report["why"].as_str().unwrap().contains("report"),
        "{report}"
    );
    // one shot's length changed: its runs (and its group's bisection) are made again,
    // every other shot's come from the cache
    let csv = dir.path().join("shots/F384-L102.csv");
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(
        &csv,
        text.replace("specimen.length_mm: 102", "specimen.length_mm: 104"),
    )
    .unwrap();
    // the plan names the shot that changed
    let plan = run(&["run", ps, "--explain", "--json"], &[]);
    let why = plan["outputs"][1]["why"].as_str().unwrap();
    assert!(why.contains("inputs (F384-L102.csv changed)"), "{why}");
    let load = &plan["stages"][0];
    assert_eq!(load["stage"], "load");
    let why = load["why"].as_str().unwrap();
    assert!(
        why.contains("1 of 15 records new or changed, read and reduced (F384-L102.csv)"),
        "{why}"
    );
    let r = run(&["run", ps, "--json"], &[]);
    let (made, cached) = (
        r["fv_runs_made"].as_u64().unwrap(),
        r["fv_runs_from_cache"].as_u64().unwrap(),
    );
    assert!((5..40).contains(&made), "{made} made");
    assert!(cached >= 5, "{cached} from the cache");
    // only the changed shot is read and reduced
    assert_eq!(shots(&r), (12, 1, 1), "{r}");
    // a file the user put into the output folder is not deleted (issue 31 case 8) ...
    std::fs::write(out.join("stale.txt"), "x").unwrap();
    let (code, _, err) = blastlab(&["run", ps, "--json"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("stale.txt") && err.contains("--force"),
        "{err}"
    );
    assert!(out.join("stale.txt").exists());
    // ... but with --force it is not left behind either
    let r = run(&["run", ps, "--json", "--force"], &[]);
    assert!(r["plan"]["outputs"][0]["why"]
        .as_str()
        .unwrap()
        .contains("files no output wrote"));
    assert!(!out.join("stale.txt").exists());
    // a reduction setting changes every shot's key: all are reduced again (no record read)
    let r = run(
        &["run", ps, "--set", "condition.window=\"auto\"", "--json"],
        &[],
    );
    assert_eq!(shots(&r), (0, 13, 0), "{r}");
}

/// The outputs are the same bytes with a cold or warm cache, on one thread or two; a
/// damaged or foreign cache entry is ignored and made again.
#[test]
fn outputs_do_not_depend_on_the_cache_or_the_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let p = pipeline(dir.path(), &a);
    let ps = p.to_str().unwrap();
    let c1 = dir.path().join("cache1");
    let c2 = dir.path().join("cache2");
    let cold = run(&["run", ps, "--cache", c1.to_str().unwrap(), "--json"], &[]);
    // every shot's reduction taken back from the cache: the same bytes as computed
    let d = dir.path().join("d");
    let set_out = format!("outputs.dir={:?}", d.to_str().unwrap());
    let warm = run(
        &[
            "run",
            ps,
            "--cache",
            c1.to_str().unwrap(),
            "--set",
            &set_out,
            "--json",
        ],
        &[],
    );
    assert_eq!(shots(&warm), (13, 0, 0), "{warm}");
    assert_eq!(
        bytes(&a, &FILES),
        bytes(&d, &FILES),
        "reductions from the cache"
    );
    // damage every kept run and reduction: all are made again, to the same bytes
    let mut damaged = 0;
    for kind in ["runs", "shots"] {
        for sub in std::fs::read_dir(c1.join(kind)).unwrap() {
            for e in std::fs::read_dir(sub.unwrap().path()).unwrap() {
                let p = e.unwrap().path();
                let mut v = std::fs::read(&p).unwrap();
                let k = v.len() - 1;
                v[k] ^= 0x55;
                std::fs::write(&p, v).unwrap();
                damaged += 1;
            }
        }
    }
    assert!(damaged >= 63);
    let set_out = format!("outputs.dir={:?}", b.to_str().unwrap());
    let r = run(
        &[
            "run",
            ps,
            "--cache",
            c1.to_str().unwrap(),
            "--set",
            &set_out,
            "--json",
        ],
        &[("RAYON_NUM_THREADS", "1")],
    );
    // every damaged reduction and run made again (the cold run made each once and served
    // its repeats)
    assert_eq!(shots(&r), (0, 13, 0), "{r}");
    assert_eq!(r["fv_runs_made"], cold["fv_runs_made"], "{r}");
    assert_eq!(r["fv_runs_from_cache"], cold["fv_runs_from_cache"], "{r}");
    assert_eq!(
        bytes(&a, &FILES),
        bytes(&b, &FILES),
        "damaged cache, one thread"
    );
    // a cache from scratch on two threads: the same bytes again
    let c = dir.path().join("c");
    let set_out = format!("outputs.dir={:?}", c.to_str().unwrap());
    run(
        &[
            "run",
            ps,
            "--cache",
            c2.to_str().unwrap(),
            "--set",
            &set_out,
            "--json",
        ],
        &[("RAYON_NUM_THREADS", "2")],
    );
    assert_eq!(
        bytes(&a, &FILES),
        bytes(&c, &FILES),
        "cold cache, two threads"
    );
}

/// `--only impulses` runs no model and no report; the plan says so.
#[test]
fn only_what_an_output_needs_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = pipeline(dir.path(), &out);
    let ps = p.to_str().unwrap();
    let plan = run(
        &["run", ps, "--only", "impulses", "--explain", "--json"],
        &[],
    );
    let status = |stage: &str| {
        plan["stages"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["stage"] == stage)
            .unwrap()["status"]
            .as_str()
            .unwrap()
            .to_string()
    };
    assert_eq!(status("analyse"), "runs");
    for s in ["compare.rppl", "compare.fv", "bracket", "report"] {
        assert_eq!(status(s), "not needed", "{s}");
    }
    let r = run(&["run", ps, "--only", "impulses", "--json"], &[]);
    assert_eq!(r["fv_runs_made"], 0);
    assert!(!out.join("report").exists() && !out.join("summary.json").exists());
    // 13 blast shots (3 direct, 10 foam) and a header; the quasi-static ones are not blasts
    let csv = std::fs::read_to_string(out.join("impulses.csv")).unwrap();
    assert_eq!(csv.lines().count(), 14, "{csv}");
    // the applied impulse of F480-L76 against the twin's truth
    let row = csv.lines().find(|l| l.starts_with("F480-L76,")).unwrap();
    let applied: f64 = row.split(',').nth(5).unwrap().parse().unwrap();
    let truth = twin_truth("F480-L76")["applied"]["impulse_pa_s"]
        .as_f64()
        .unwrap();
    assert!((applied / truth - 1.0).abs() < 0.02, "{applied} vs {truth}");
    // and against a reduction written here from the definition (docs/REDUCTION.md), on the
    // record's own P1 volts: baseline over the pre-trigger samples, times the sensitivity,
    // summed from the first sample above a tenth of the peak until a 64 us moving average
    // falls below zero
    let rec = blastlab::record::read_record(&dir.path().join("shots/F480-L76.h5"))
        .unwrap()
        .record;
    let p1 = rec.channel("P1").unwrap();
    let (fs, trig) = (rec.sample_rate_hz(), rec.trigger_sample() as usize);
    let base = p1.samples[..trig].iter().map(|&v| v as f64).sum::<f64>() / trig as f64;
    let sens = p1.sensitivity_pa_per_v.unwrap();
    let pa: Vec<f64> = p1
        .samples
        .iter()
        .map(|&v| (v as f64 - base) * sens)
        .collect();
    let peak = pa.iter().copied().fold(0.0, f64::max);
    let start = pa.iter().position(|&x| x > 0.1 * peak).unwrap();
    let w = (64e-6 * fs).round() as usize;
    let top = start + pa[start..].iter().position(|&x| x == peak).unwrap();
    let end = (top..pa.len() - w)
        .find(|&i| pa[i..i + w].iter().sum::<f64>() < 0.0)
        .map_or(pa.len(), |i| i + w / 2);
    let mine = pa[start..end].iter().sum::<f64>() / fs;
    assert!(
        (applied / mine - 1.0).abs() < 0.005,
        "{applied} vs {mine} by hand"
    );
    // a calibration alone reduces no foam shot
    let r = run(&["run", ps, "--only", "calibration", "--json"], &[]);
    assert_eq!(r["fv_runs_made"], 0);
    assert!(out.join("calibration/R1.toml").is_file());
    assert!(
        out.join("impulses.csv").is_file(),
        "the earlier output is carried over"
    );
}

#[test]
fn a_bad_pipeline_is_named_at_its_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = pipeline(dir.path(), &out);
    let text = std::fs::read_to_string(&p).unwrap();
    let bad = |name: &str, from: &str, to: &str, words: &[&str]| {
        let q = dir.path().join(name);
        assert!(text.contains(from), "{from}");
        std::fs::write(&q, text.replacen(from, to, 1)).unwrap();
        let line = text[..text.find(from).unwrap()].matches('\n').count() + 1;
        let (code, _, err) = blastlab(&["run", q.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(
            err.contains(name) && err.contains(&format!("line {line}")),
            "{name}: {err}"
        );
        for w in words {
            assert!(err.contains(w), "{name}: {w}: {err}");
        }
        assert!(!out.exists(), "{name}: wrote output");
    };
    bad(
        "unknown.toml",
        "blast_tolerance = 0.15",
        "blast_tolerence = 0.15",
        &["blast_tolerence"],
    );
    bad("type.toml", "sweep = true", "sweep = \"yes\"", &["bool"]);
    bad(
        "missing.toml",
        "folder = \"shots\"",
        "folder = \"nowhere\"",
        &["nowhere", "inputs.folder"],
    );
    bad("output.toml", "\"impulses\",", "\"impulse\",", &["impulse"]);
    let (code, _, err) = blastlab(&["run", p.to_str().unwrap(), "--set", "compare.fv=maybe"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--set") && err.contains("bool"), "{err}");
}

/// The README's commands: `demo` runs through pipelines/campaign.toml and the plan names
/// every stage.
#[test]
fn demo_runs_through_the_shipped_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let cache = dir.path().join("cache");
    let (code, plan, err) = blastlab(&[
        "demo",
        out.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
        "--explain",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(plan.contains("pipelines/campaign.toml"), "{plan}");
    for s in [
        "load",
        "condition",
        "calibrate",
        "analyse",
        "compare.rppl",
        "compare.fv",
        "bracket",
        "report",
    ] {
        assert!(plan.contains(&format!("stage  {s}")), "{s}: {plan}");
    }
    assert!(!out.exists(), "--explain wrote nothing");
}

/// `pipelines/design.toml` (the seed's worked example, Sec 6.4) reads no record and gives
/// Table 6.4's required length (0.2 m) and Table 6.3's first threat (p_sigma = 6/3.27, i =
/// 1.0227), the charts beside.
#[test]
fn the_design_pipeline_runs_no_record_stage() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("design");
    let text = std::fs::read_to_string(root().join("pipelines/design.toml"))
        .unwrap()
        .replace("\"../design-out\"", &format!("{:?}", out.to_str().unwrap()));
    let p = dir.path().join("design.toml");
    std::fs::write(&p, text).unwrap();
    let plan = run(&["run", p.to_str().unwrap(), "--explain", "--json"], &[]);
    for s in plan["stages"].as_array().unwrap() {
        let want = if s["stage"] == "design" {
            "runs"
        } else {
            "not needed"
        };
        assert_eq!(s["status"], want, "{s}");
    }
    run(&["run", p.to_str().unwrap(), "--json"], &[]);
    let d: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("design.json")).unwrap()).unwrap();
    let req = d["required_length_m"].as_f64().unwrap();
    assert!((req - 0.2).abs() < 0.005, "{req}");
    let b0 = &d["blasts"][0];
    assert!((b0["p_sigma"].as_f64().unwrap() - 6.0 / 3.27).abs() < 1e-9);
    assert!((b0["i"].as_f64().unwrap() - 1.0227).abs() < 5e-5);
    for f in ["p_sigma_i_l.svg", "p_i_transmitted.svg", "p_i_combined.svg"] {
        assert!(out.join("design").join(f).is_file(), "{f}");
    }
}

/// A run killed midway leaves no output (the first run) and the rerun completes, to the
/// bytes of an uninterrupted run.
#[test]
fn a_killed_run_leaves_no_partial_output_and_the_rerun_completes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = pipeline(dir.path(), &out);
    let cache = dir.path().join("cache");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args([
            "run",
            p.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            "--json",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(300));
    let _ = child.kill();
    let status = child.wait().unwrap();
    if status.success() {
        // it finished first: then its output is whole
        assert!(out.join(".blastlab-outputs.json").is_file());
    } else {
        assert!(!out.exists(), "a killed run left {:?}", listing(&out));
    }
    run(
        &[
            "run",
            p.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            "--json",
        ],
        &[],
    );
    let clean = dir.path().join("clean");
    let set_out = format!("outputs.dir={:?}", clean.to_str().unwrap());
    let other = dir.path().join("other-cache");
    run(
        &[
            "run",
            p.to_str().unwrap(),
            "--cache",
            other.to_str().unwrap(),
            "--set",
            &set_out,
            "--json",
        ],
        &[],
    );
    assert_eq!(bytes(&out, &FILES), bytes(&clean, &FILES));
    // no staging folder is left beside the output, the killed run's included
    let left: Vec<String> = listing(dir.path())
        .into_iter()
        .filter(|f| f.contains(".blastlab-staging-"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// What the reductions read besides the records is part of the outputs' keys: a changed
/// rod description, or a newer calibration in the store, makes the outputs stale (the plan
/// names the file) and every shot is reduced again; going back to the old file takes the
/// old reductions back from the cache.
#[test]
fn a_changed_rod_description_or_calibration_store_reruns_what_read_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let p = pipeline(dir.path(), &out);
    let ps = p.to_str().unwrap();
    let rods = dir.path().join("rods");
    std::fs::create_dir_all(&rods).unwrap();
    let r1 = std::fs::read_to_string(root().join("data/rods/R1.toml")).unwrap();
    std::fs::write(rods.join("R1.toml"), &r1).unwrap();
    let base = [
        "--set",
        "calibrate.rods=\"rods\"",
        "--set",
        "compare.fv=false",
    ];
    let go = |extra: &[&str]| {
        let mut a = vec!["run", ps];
        a.extend_from_slice(&base);
        a.extend_from_slice(extra);
        a.push("--json");
        run(&a, &[])
    };
    let first = go(&[]);
    assert_eq!(shots(&first), (0, 13, 15), "{first}");
    let before = bytes(&out, &["summary.json"]);
    assert_eq!(shots(&go(&[])), (0, 0, 0), "warm: nothing runs");
    // the rod's gauge station moved by a millimetre
    assert!(r1.contains("gauge_x_m = 0.03425"));
    std::fs::write(
        rods.join("R1.toml"),
        r1.replace("gauge_x_m = 0.03425", "gauge_x_m = 0.03325"),
    )
    .unwrap();
    let plan = go(&["--explain"]);
    let why = plan["outputs"][0]["why"].as_str().unwrap();
    assert!(
        why.contains("read (") && why.contains("R1.toml changed"),
        "{why}"
    );
    let r = go(&[]);
    assert_eq!(shots(&r), (0, 13, 0), "{r}");
    assert_ne!(bytes(&out, &["summary.json"]), before);
    std::fs::write(rods.join("R1.toml"), &r1).unwrap();
    let r = go(&[]);
    assert_eq!(shots(&r), (13, 0, 0), "{r}");
    assert_eq!(
        bytes(&out, &["summary.json"]),
        before,
        "back to the first bytes"
    );
    // from the store: a newer calibration there changes every shot's
    let cal = std::fs::read_to_string(out.join("calibration/R1.toml")).unwrap();
    let store = dir.path().join("store/R1");
    std::fs::create_dir_all(&store).unwrap();
    // (dated as its name: the store checks the two agree)
    assert!(cal.contains("date = \"2026-11-16\""), "{cal}");
    let cal = cal.replace("date = \"2026-11-16\"", "date = \"2026-11-01\"");
    std::fs::write(store.join("2026-11-01.toml"), &cal).unwrap();
    let from_store = [
        "--set",
        "calibrate.from=\"store\"",
        "--set",
        "calibrate.store=\"store\"",
    ];
    let r = go(&from_store);
    assert_eq!(shots(&r), (0, 13, 0), "{r}");
    assert_eq!(shots(&go(&from_store)), (0, 0, 0), "warm");
    let factor = cal
        .lines()
        .find_map(|l| l.strip_prefix("factor_pa_per_v = "))
        .unwrap();
    let newer = cal
        .replacen(
            &format!("factor_pa_per_v = {factor}"),
            &format!(
                "factor_pa_per_v = {}",
                factor.parse::<f64>().unwrap() * 1.01
            ),
            1,
        )
        .replace("date = \"2026-11-01\"", "date = \"2026-11-02\"");
    std::fs::write(store.join("2026-11-02.toml"), newer).unwrap();
    let mut explain = from_store.to_vec();
    explain.push("--explain");
    let plan = go(&explain);
    let why = plan["outputs"][1]["why"].as_str().unwrap();
    assert!(why.contains("read (") && why.contains("store"), "{why}");
    let r = go(&from_store);
    assert_eq!(shots(&r), (0, 13, 0), "{r}");
}
