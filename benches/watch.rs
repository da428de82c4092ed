//! How soon `campaign DIR --out OUT --watch` has a shot in its summary after the DAQ closes
//! the shot's file (`cargo bench --bench watch`; rounds from `BLASTLAB_BENCH_ROUNDS`,
//! default 3). Each round watches an empty folder with the built binary (models as given by
//! `BLASTLAB_WATCH_MODELS`, default `rppl,fv`), copies the bundled campaign's records into it
//! one by one (each written and closed at once, then 2 s for its round), and times from the
//! file's close to the summary.json that lists the shot (without its models), and to the one
//! that has its models. The settle time (300 ms) and the poll (100 ms) are part of what is
//! timed: they are what the user waits for. With `BLASTLAB_WATCH_PIPELINE=1` the same for
//! `run PIPELINE --watch`: a pipeline beside the folder (its compare stage as the models
//! given, outputs summary, shots and report).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("watch: timed by `cargo bench --bench watch`, not by cargo test");
        return;
    }
    let rounds: usize = std::env::var("BLASTLAB_BENCH_ROUNDS")
        .ok()
        .and_then(|r| r.parse().ok())
        .unwrap_or(3);
    let models = std::env::var("BLASTLAB_WATCH_MODELS").unwrap_or_else(|_| "rppl,fv".into());
    let pipeline = std::env::var("BLASTLAB_WATCH_PIPELINE").is_ok_and(|v| v == "1");
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shots = [
        "D01.csv",
        "D02.h5",
        "F384-L102.csv",
        "F384-L200.mcap",
        "F384-L300.h5",
        "F480-L76.h5",
        "F480-L115.mcap",
    ];
    let mut reduced: Vec<f64> = Vec::new();
    let mut modelled: Vec<f64> = Vec::new();
    for _ in 0..rounds {
        let dir = tempfile::tempdir().expect("temp dir");
        let watched = dir.path().join("shots");
        let out = dir.path().join("out");
        std::fs::create_dir(&watched).expect("folder");
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_blastlab"));
        if pipeline {
            let p = dir.path().join("watch.toml");
            std::fs::write(
                &p,
                format!(
                    "[inputs]\nfolder = \"shots\"\n[compare]\nrppl = {}\nfv = {}\n[outputs]\ndir = \"out\"\nwant = [\"summary\", \"shots\", \"report\"]\n",
                    models.contains("rppl"),
                    models.contains("fv")
                ),
            )
            .expect("pipeline");
            cmd.args(["run", p.to_str().unwrap(), "--watch"]);
        } else {
            cmd.args(["campaign", watched.to_str().unwrap(), "--out"])
                .arg(&out)
                .args(["--watch", "--models", &models]);
        }
        let mut child = cmd
            .env("XDG_CACHE_HOME", dir.path().join("cache"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("blastlab");
        std::thread::sleep(Duration::from_millis(300));
        for name in shots {
            let id = name.split('.').next().unwrap();
            let data = std::fs::read(root.join("fixtures/twin").join(name)).expect("fixture");
            std::fs::write(watched.join(name), data).expect("write");
            let closed = Instant::now();
            let direct = id.starts_with('D');
            let mut seen = None;
            while closed.elapsed() < Duration::from_secs(60) {
                match (seen, has(&out, id)) {
                    (None, Some(m)) => {
                        seen = Some(closed.elapsed().as_secs_f64());
                        if m || direct {
                            break;
                        }
                    }
                    (Some(_), Some(true)) => break,
                    _ => {}
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            let total = closed.elapsed().as_secs_f64();
            if let Some(s) = seen {
                reduced.push(s);
                if !direct {
                    modelled.push(total);
                }
                println!(
                    "{id}: in the summary {s:.3} s after the close, with its models {total:.3} s"
                );
            } else {
                println!("{id}: not in the summary after 60 s");
            }
            std::thread::sleep(Duration::from_millis(500));
        }
        let _ = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status();
        let _ = child.wait();
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    println!(
        "\n| {} rounds x {} shots | median | worst |\n|---|---|---|\n| close -> shot in the summary (no models) | {:.3} s | {:.3} s |\n| close -> its models in the summary ({models}) | {:.3} s | {:.3} s |",
        rounds,
        shots.len(),
        median(&mut reduced.clone()),
        worst(&reduced),
        median(&mut modelled.clone()),
        worst(&modelled),
    );
}

/// Whether the summary lists `id` (Some), and with its models (true).
fn has(out: &Path, id: &str) -> Option<bool> {
    let text = std::fs::read_to_string(out.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    let s = v["shots"]
        .as_array()?
        .iter()
        .find(|s| s["shot_id"] == id)?
        .clone();
    Some(s["models"]["rppl"].is_object() || s["models"]["fv"].is_object())
}
