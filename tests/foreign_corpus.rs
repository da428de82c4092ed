//! The foreign-export corpus (`fixtures/foreign/`): exports written by the tools a lab uses
//! (pandas, numpy, the csv module, scope and DAQ layouts, a tunnel's one-gauge files:
//! `tests/python/foreign_corpus.py`), each beside its writer's truth. Every file is read by
//! content alone and checked against that truth: the rate and the trigger exact, each
//! channel's name, label and unit (its factor to SI exactly the writer's: 1 psi = 6894.757
//! Pa), every sample within the file's printed precision (and f32's rounding).

mod common;
use blastlab::record::{read_record_with, ImportHints};
use blastlab::units::signal_unit;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/foreign")
}

fn files() -> Vec<String> {
    let index = std::fs::read_to_string(corpus().join("index.json")).unwrap();
    serde_json::from_str(&index).unwrap()
}

fn truth(name: &str) -> Value {
    let t = std::fs::read_to_string(corpus().join(format!("{name}.truth.json"))).unwrap();
    serde_json::from_str(&t).unwrap()
}

/// One export against its truth; the mismatches as text (empty when it reads right).
fn check(name: &str) -> Vec<String> {
    let t = truth(name);
    let mut hints = ImportHints::default();
    if let Some(fs) = t["hints"]["sample_rate_hz"].as_f64() {
        hints.sample_rate_hz = Some(fs);
    }
    let loaded = match read_record_with(&corpus().join(name), &hints) {
        Ok(l) => l,
        Err(e) => return vec![format!("refused: {e}")],
    };
    let mut bad = Vec::new();
    let reader = t["reader"].as_str().unwrap_or("foreign");
    if loaded.layout.as_str() != reader {
        bad.push(format!("read as {:?}, not {reader}", loaded.layout));
    }
    let rec = &loaded.record;
    let fs = rec.sample_rate_hz();
    let want_fs = t["sample_rate_hz"].as_f64().unwrap();
    if fs != want_fs {
        bad.push(format!("rate {fs} Hz, the writer's {want_fs} Hz"));
    }
    let want_trig = t["trigger_sample"].as_i64().unwrap();
    if rec.trigger_sample() != want_trig {
        bad.push(format!(
            "trigger {} , the writer's {want_trig}",
            rec.trigger_sample()
        ));
    }
    let want = t["channels"].as_array().unwrap();
    let names: Vec<&str> = rec.channels.iter().map(|c| c.name.as_str()).collect();
    if rec.channels.len() != want.len() {
        bad.push(format!("channels {names:?}, the writer's {}", want.len()));
        return bad;
    }
    let (rel, abs) = (
        t["rel_tol"].as_f64().unwrap(),
        t["abs_tol"].as_f64().unwrap(),
    );
    for (c, w) in rec.channels.iter().zip(want) {
        let wname = w["name"].as_str().unwrap();
        if c.name != wname {
            bad.push(format!("channel {:?}, the writer's {wname:?}", c.name));
        }
        if let Some(l) = w["label"].as_str() {
            let got = c
                .extra
                .get("label")
                .map(|v| v.to_string())
                .unwrap_or_default();
            if got != l {
                bad.push(format!("{wname}: label {got:?}, the writer's {l:?}"));
            }
        }
        let to_si = w["to_si"].as_f64().unwrap();
        match signal_unit(&c.unit) {
            Some(u) if u.to_si == to_si => {}
            other => bad.push(format!(
                "{wname}: unit {:?} ({:?}), the writer's {:?} (x{to_si} to SI)",
                c.unit,
                other.map(|u| u.to_si),
                w["unit"]
            )),
        }
        let samples = w["samples"].as_array().unwrap();
        if samples.len() != c.samples.len() {
            bad.push(format!(
                "{wname}: {} samples, the writer's {}",
                c.samples.len(),
                samples.len()
            ));
            continue;
        }
        let worst = samples
            .iter()
            .zip(&c.samples)
            .enumerate()
            .map(|(k, (x, &y))| {
                let x = x.as_f64().unwrap();
                let tol = abs + (rel + 1.2e-7) * x.abs() + 1e-30;
                ((y as f64 - x).abs() / tol, k, x, y)
            })
            .fold((0.0, 0, 0.0, 0.0f32), |a, b| if b.0 > a.0 { b } else { a });
        if worst.0 > 1.0 {
            bad.push(format!(
                "{wname}: sample {} reads {} where the writer held {} ({:.2}x the tolerance)",
                worst.1, worst.3, worst.2, worst.0
            ));
        }
    }
    bad
}

#[test]
fn every_export_of_the_corpus_reads_as_its_writer_wrote_it() {
    let files = files();
    assert!(files.len() >= 33, "{} files", files.len());
    let mut failures = Vec::new();
    for f in &files {
        let bad = check(f);
        if !bad.is_empty() {
            failures.push(format!("{f}:\n    {}", bad.join("\n    ")));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} exports misread:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

/// An oscilloscope's one file a channel is one shot: `import` joins the four Tektronix files
/// (their rate, trigger and length checked), each channel's samples as its own file read; a
/// file of another acquisition is refused naming both files.
#[test]
fn one_file_a_channel_joins_into_one_shot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("shot.h5");
    let tek: Vec<String> = (1..=4)
        .map(|k| {
            corpus()
                .join(format!("tek-CH{k}.csv"))
                .display()
                .to_string()
        })
        .collect();
    let mut args: Vec<&str> = vec!["import"];
    args.extend(tek.iter().map(String::as_str));
    args.extend([out.to_str().unwrap(), "--rename", "CH1=P1,CH2=P2"]);
    let (code, _, err) = common::blastlab(&args);
    assert_eq!(code, 0, "{err}");
    let rec = blastlab::record::read_record(&out).unwrap().record;
    let names: Vec<&str> = rec.channels.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["P1", "P2", "CH3", "CH4"]);
    assert_eq!(rec.sample_rate_hz(), 25e6);
    assert_eq!(rec.trigger_sample(), 250);
    for (k, c) in rec.channels.iter().enumerate() {
        let t = truth(&format!("tek-CH{}.csv", k + 1));
        let want = t["channels"][0]["samples"].as_array().unwrap();
        let worst = want
            .iter()
            .zip(&c.samples)
            .map(|(w, &s)| (w.as_f64().unwrap() - s as f64).abs())
            .fold(0.0, f64::max);
        assert!(worst <= 5e-6 + 1e-7, "{}: {worst}", c.name);
    }
    // another acquisition (the LeCroy file: 10 MHz) is refused naming both
    let lecroy = corpus().join("lecroy-C1.csv");
    let (code, _, err) = common::blastlab(&[
        "import",
        &tek[0],
        lecroy.to_str().unwrap(),
        dir.path().join("bad.h5").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("lecroy-C1.csv") && err.contains("tek-CH1.csv") && err.contains("sample rate"),
        "{err}"
    );
    assert!(!dir.path().join("bad.h5").exists());
}

/// A scope's rate past 10 MHz is read, and `info` says what the conditioning does with it:
/// its spans are times (the 12.8 us level is 160 samples at 12.5 MHz), nothing decimated.
#[test]
fn info_says_what_happens_past_10_mhz() {
    let p = corpus().join("pandas-time-us-12MHz.csv");
    let (code, out, err) = common::blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("12.5 MHz, past the 10 MHz") && out.contains("12.8 us = 160 samples"),
        "{out}"
    );
}
