//! `campaign DIR --out OUT --watch` (issue 51): a writer copies the bundled fixtures into the
//! watched folder one by one, in pieces with pauses, as a DAQ writes; every shot is reduced
//! once its file is whole, none is read half-written, the summary follows each file, and
//! Ctrl-C leaves the outputs whole with exit 130.

mod common;
use common::fixture;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Copy `src` to `dst` in pieces of `piece` bytes, `pause` between them (a DAQ's blocks);
/// one pause of `stall` after the first piece (a writer that stops for a while mid-file).
fn write_slowly(src: &Path, dst: &Path, piece: usize, pause: Duration, stall: Duration) {
    let data = std::fs::read(src).unwrap();
    let mut f = std::fs::File::create(dst).unwrap();
    for (k, c) in data.chunks(piece).enumerate() {
        f.write_all(c).unwrap();
        f.flush().unwrap();
        std::thread::sleep(if k == 0 { stall } else { pause });
    }
}

/// The shot ids in OUT/summary.json, when it is there and whole.
fn summary_shots(out: &Path) -> Option<(Vec<String>, serde_json::Value)> {
    let text = std::fs::read_to_string(out.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let ids = v["shots"]
        .as_array()?
        .iter()
        .filter_map(|s| s["shot_id"].as_str().map(str::to_string))
        .collect();
    Some((ids, v))
}

/// The DAQ writes each fixture `(name, id, stall)` into `watched` slowly (16 kB pieces 30 ms
/// apart, one stall after the first piece), and the summary in `out` lists the shot before
/// the next file is begun.
fn daq_writes(watched: &Path, out: &Path, files: &[(&str, &str, Duration)]) {
    for &(name, id, stall) in files {
        write_slowly(
            &fixture(&format!("twin/{name}")),
            &watched.join(name),
            16 * 1024,
            Duration::from_millis(30),
            stall,
        );
        // the CI machine may be loaded: the figure of merit (within 1 s) is the bench's
        wait_for(out, id, Duration::from_secs(30));
    }
}

fn wait_for(out: &Path, id: &str, limit: Duration) -> serde_json::Value {
    let t0 = Instant::now();
    loop {
        if let Some((ids, v)) = summary_shots(out) {
            if ids.iter().any(|i| i == id) {
                return v;
            }
        }
        assert!(
            t0.elapsed() < limit,
            "{id} not in the summary {:?} after {limit:?}",
            summary_shots(out).map(|s| s.0)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn the_campaign_follows_the_daq_file_by_file() {
    let dir = tempfile::tempdir().unwrap();
    let watched = dir.path().join("shots");
    let out = dir.path().join("out");
    std::fs::create_dir(&watched).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args([
            "campaign",
            watched.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--watch",
            "--models",
            "rppl",
        ])
        .env("XDG_CACHE_HOME", dir.path().join("cache"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // a direct shot first (the campaign calibrates on it), then two foam shots; the second
    // file stalls 1 s after its first piece, longer than the 300 ms a file must hold still:
    // read then, it is truncated, listed as skipped, and read whole once it settles again
    let files = [
        ("D01.csv", "D01", Duration::ZERO),
        ("F480-L76.h5", "F480-L76", Duration::from_millis(1000)),
        ("F480-L115.mcap", "F480-L115", Duration::ZERO),
    ];
    daq_writes(&watched, &out, &files);
    // every file read whole: nothing left skipped, the three shots reduced with the RPPL
    // once its round's models ran
    let t0 = Instant::now();
    let last = loop {
        let Some((_, v)) = summary_shots(&out) else {
            assert!(t0.elapsed() < Duration::from_secs(30), "no summary");
            std::thread::sleep(Duration::from_millis(20));
            continue;
        };
        let done = v["shots"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["shot_id"] != "D01")
            .all(|s| s["models"]["rppl"].is_object());
        if done && v["skipped"].as_array().unwrap().is_empty() {
            break v;
        }
        assert!(t0.elapsed() < Duration::from_secs(30), "{v}");
        std::thread::sleep(Duration::from_millis(100));
    };
    let shots = last["shots"].as_array().unwrap();
    assert_eq!(shots.len(), 3, "{last}");
    // the figures are those of the campaign run on the finished folder at once
    let whole = common::blastlab_json(&[
        "campaign",
        watched.to_str().unwrap(),
        "--models",
        "rppl",
        "--json",
    ]);
    for s in shots {
        let w = whole["shots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["shot_id"] == s["shot_id"])
            .unwrap();
        assert_eq!(s["applied"], w["applied"], "{}", s["shot_id"]);
        assert_eq!(s["transmitted"], w["transmitted"], "{}", s["shot_id"]);
        assert_eq!(s["models"]["rppl"], w["models"]["rppl"], "{}", s["shot_id"]);
    }
    // a shot's file taken away: the campaign follows (its summary without the shot)
    std::fs::remove_file(watched.join("F480-L115.mcap")).unwrap();
    let t0 = Instant::now();
    let ids = loop {
        // (None only in the instant the staged folder is swapped in)
        if let Some((ids, _)) = summary_shots(&out) {
            if !ids.iter().any(|i| i == "F480-L115") {
                break ids;
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "the removed shot stays"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(ids, vec!["D01", "F480-L76"]);
    // Ctrl-C: exit 130, the outputs whole (the staged folder's marker, the summary parses)
    let (code, stdout, stderr) = interrupt(&mut child);
    assert_eq!(code, Some(130), "{stdout}\n{stderr}");
    assert!(out.join(".blastlab").is_file() || out.join("summary.md").is_file());
    assert!(summary_shots(&out).is_some());
    // each shot printed as it came in, with its figures and verdicts
    for id in ["D01", "F480-L76", "F480-L115"] {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(id) && l.contains("instruments ok")),
            "{id}: {stdout}"
        );
    }
    assert!(stdout.contains("RPPL L_cr"), "{stdout}");
    assert!(stdout.contains("stopped after"), "{stdout}");
    // no staging folder left beside the output
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.starts_with(".blastlab"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn watch_takes_one_folder() {
    let (code, _, err) = common::blastlab(&[
        "campaign",
        fixture("twin/D01.csv").to_str().unwrap(),
        "--watch",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a folder"), "{err}");
}

/// Send Ctrl-C to `child` and wait for it: its exit status, stdout and stderr.
fn interrupt(child: &mut std::process::Child) -> (Option<i32>, String, String) {
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "no exit after Ctrl-C"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    use std::io::Read;
    let (mut stdout, mut stderr) = (String::new(), String::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut stdout)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    (status.code(), stdout, stderr)
}

/// `run PIPELINE --watch`: the pipeline's folder (empty at the start) filled by a slow
/// writer, the second file stalling 1 s mid-file; the pipeline's summary follows each file,
/// the stalled one is not kept half-read, the models come after, the figures are the
/// pipeline's own on the finished folder, and Ctrl-C exits 130 with the outputs whole.
#[test]
fn a_pipeline_follows_the_daq_file_by_file() {
    let dir = tempfile::tempdir().unwrap();
    let watched = dir.path().join("shots");
    let out = dir.path().join("out");
    std::fs::create_dir(&watched).unwrap();
    let pipeline = dir.path().join("watch.toml");
    std::fs::write(
        &pipeline,
        "[inputs]\nfolder = \"shots\"\n[compare]\nrppl = true\nfv = false\n[outputs]\ndir = \"out\"\nwant = [\"summary\", \"shots\"]\n",
    )
    .unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args(["run", pipeline.to_str().unwrap(), "--watch"])
        .env("XDG_CACHE_HOME", dir.path().join("cache"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let files = [
        ("D01.csv", "D01", Duration::ZERO),
        ("F480-L76.h5", "F480-L76", Duration::from_millis(1000)),
    ];
    daq_writes(&watched, &out, &files);
    let t0 = Instant::now();
    let last = loop {
        if let Some((_, v)) = summary_shots(&out) {
            let foam = v["shots"]
                .as_array()
                .unwrap()
                .iter()
                .find(|s| s["shot_id"] == "F480-L76")
                .cloned();
            if foam.is_some_and(|f| f["models"]["rppl"].is_object())
                && v["skipped"].as_array().unwrap().is_empty()
            {
                break v;
            }
        }
        assert!(t0.elapsed() < Duration::from_secs(30), "no models");
        std::thread::sleep(Duration::from_millis(100));
    };
    let (code, stdout, stderr) = interrupt(&mut child);
    assert_eq!(code, Some(130), "{stdout}\n{stderr}");
    // the same pipeline run once on the finished folder, into another folder
    let again = dir.path().join("again.toml");
    std::fs::write(
        &again,
        std::fs::read_to_string(&pipeline)
            .unwrap()
            .replace("dir = \"out\"", "dir = \"out2\""),
    )
    .unwrap();
    let (code, _, err) = common::blastlab(&["run", again.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (_, whole) = summary_shots(&dir.path().join("out2")).unwrap();
    let (ids, v) = summary_shots(&out).expect("the summary whole after Ctrl-C");
    assert_eq!(ids, vec!["D01", "F480-L76"]);
    for (s, w) in v["shots"]
        .as_array()
        .unwrap()
        .iter()
        .zip(whole["shots"].as_array().unwrap())
    {
        assert_eq!(s["applied"], w["applied"], "{}", s["shot_id"]);
        assert_eq!(s["transmitted"], w["transmitted"], "{}", s["shot_id"]);
        assert_eq!(s["models"], w["models"], "{}", s["shot_id"]);
    }
    assert_eq!(last["shots"], v["shots"]);
    for id in ["D01", "F480-L76"] {
        assert!(stdout.lines().any(|l| l.starts_with(id)), "{id}: {stdout}");
    }
    assert!(stdout.contains("stopped after"), "{stdout}");
}

#[test]
fn a_watched_pipeline_takes_one_folder() {
    let dir = tempfile::tempdir().unwrap();
    let pipeline = dir.path().join("files.toml");
    let d01 = fixture("twin/D01.csv");
    std::fs::write(
        &pipeline,
        format!(
            "[inputs]\nfiles = [{:?}]\n[outputs]\ndir = \"out\"\nwant = [\"summary\"]\n",
            d01.to_str().unwrap()
        ),
    )
    .unwrap();
    let (code, _, err) = common::blastlab(&["run", pipeline.to_str().unwrap(), "--watch"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a folder"), "{err}");
}
