//! Issue 31's hostile-input probe, each bad outcome a regression test: names that become
//! paths, manifests, and output folders that would overwrite each other.

mod common;
use common::*;
use std::path::Path;

/// A copy of the twin's CSV record D01 with its `shot_id` line replaced.
fn record_with_id(dir: &Path, file: &str, id: &str) -> String {
    let text = std::fs::read_to_string(fixture("twin/D01.csv")).unwrap();
    let text = text.replacen("# shot_id: D01\n", &format!("# shot_id: {id}\n"), 1);
    assert!(text.contains(&format!("# shot_id: {id}\n")));
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// Cases 6, 7 and 15: shot ids that would be a script link, the report's index page, a
/// summary file, an escape or an over-long name are refused where the record is read,
/// naming the file, the key and what is wrong; the lab's own ids pass.
#[test]
fn shot_ids_that_become_bad_paths_or_links_are_refused_at_the_record() {
    let dir = tempfile::tempdir().unwrap();
    let long = "S".repeat(252);
    for (id, word) in [
        ("javascript:alert(5)", "holds ':'"),
        ("index", "taken by blastlab's own outputs"),
        ("summary.md", "taken by blastlab's own outputs"),
        ("..", "must start with a letter or a digit"),
        (long.as_str(), "252 characters long"),
    ] {
        let p = record_with_id(dir.path(), "x.csv", id);
        for cmd in [
            vec!["info", p.as_str()],
            vec!["reduce", p.as_str(), "--factor", "6e5", "--models", "none"],
        ] {
            let (code, out, err) = blastlab(&cmd);
            assert_eq!(code, 2, "{id}: {err}");
            assert!(out.is_empty(), "{out}");
            assert!(err.contains("x.csv") && err.contains("shot_id"), "{err}");
            assert!(err.contains(word), "{id}: {err}");
        }
    }
    let p = record_with_id(dir.path(), "ok.csv", "2026-11-20_D01");
    let (code, _, err) = blastlab(&["info", &p]);
    assert_eq!(code, 0, "{err}");
}

/// Case 6: two records of one shot id in one `reduce` are refused, naming both files, and
/// nothing is written (the second's folder replaced the first's).
#[test]
fn reduce_refuses_one_shot_id_in_two_records() {
    let dir = tempfile::tempdir().unwrap();
    let a = record_with_id(dir.path(), "a.csv", "D01");
    let b = record_with_id(dir.path(), "b.csv", "D01");
    let out = dir.path().join("out");
    let (code, _, err) = blastlab(&[
        "reduce",
        &a,
        &b,
        "--factor",
        "6e5",
        "--models",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("a.csv") && err.contains("b.csv") && err.contains("D01"),
        "{err}"
    );
    assert!(!out.exists());
}

/// Case 4: a manifest's overrides are held to the record model's rules (a shot id that
/// escapes, a zero sample rate, an unknown kind, a date that is none), naming the manifest;
/// a `manifest.toml` that is a folder is refused, not ignored.
#[test]
fn a_manifests_overrides_are_checked_like_the_records_own() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture("twin/D01.csv"), dir.path().join("D01.csv")).unwrap();
    let out = dir.path().join("out");
    for (meta, word) in [
        ("shot_id = \"../x\"", "holds '/'"),
        ("sample_rate_hz = 0", "positive number of Hz"),
        ("kind = \"nonsense\"", "is not one of"),
        ("date = \"yesterday\"", "calendar date"),
    ] {
        std::fs::write(
            dir.path().join("manifest.toml"),
            format!("[[record]]\nfile = \"D01.csv\"\nmeta = {{ {meta} }}\n"),
        )
        .unwrap();
        let (code, _, err) = blastlab(&[
            "campaign",
            dir.path().to_str().unwrap(),
            "--models",
            "none",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{meta}: {err}");
        assert!(
            err.contains("manifest.toml") && err.contains(word),
            "{meta}: {err}"
        );
        assert!(!out.exists() && !dir.path().join("x").exists());
    }
    std::fs::remove_file(dir.path().join("manifest.toml")).unwrap();
    std::fs::create_dir(dir.path().join("manifest.toml")).unwrap();
    let (code, _, err) = blastlab(&["campaign", dir.path().to_str().unwrap(), "--models", "none"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("manifest.toml") && err.contains("not a regular file"),
        "{err}"
    );
}

/// Case 5: `--out` and `--report` in one folder (or one inside the other) are refused before
/// any work, and what the folder held is left as it was.
#[test]
fn out_and_report_in_one_folder_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let rec = fixture("twin/D01.csv");
    let x = dir.path().join("x");
    std::fs::create_dir(&x).unwrap();
    std::fs::write(x.join("keep.txt"), "mine").unwrap();
    let xs = x.to_str().unwrap().to_string();
    let nested = x.join("sub");
    let nested = nested.to_str().unwrap();
    let spelled = format!("{}/../x", x.display());
    for (out, rep) in [
        (xs.as_str(), xs.as_str()),
        (xs.as_str(), nested),
        (spelled.as_str(), xs.as_str()),
    ] {
        for cmd in ["reduce", "campaign"] {
            let (code, _, err) = blastlab(&[
                cmd,
                rec.to_str().unwrap(),
                "--factor",
                "6e5",
                "--models",
                "none",
                "--out",
                out,
                "--report",
                rep,
            ]);
            assert_eq!(code, 2, "{cmd} {out} {rep}: {err}");
            assert!(err.contains("--out") && err.contains("--report"), "{err}");
        }
    }
    assert_eq!(listing(&x), ["keep.txt"]);
}

/// Case 11: one direct shot given twice counts once: refused, naming both, nothing saved
/// (it shrank the stated uncertainty from +-6.5% to +-0.3% and was saved).
#[test]
fn calibrate_refuses_one_shot_given_twice() {
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("store");
    let d01 = fixture("twin/D01.csv");
    let d = d01.to_str().unwrap();
    let (code, _, err) = blastlab(&[
        "calibrate",
        d,
        fixture("twin/D02.h5").to_str().unwrap(),
        d,
        "--rod",
        "R1",
        "--save",
        "--calibration-dir",
        store.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("the same shot D01") && err.contains("D01.csv"),
        "{err}"
    );
    assert!(!store.exists() || listing(&store).is_empty());
}

/// Case 12: a filter window of 100 ms or more (the pipeline's rule) is refused by `filter`,
/// `calibrate` and `reduce` alike, and nothing is written.
#[test]
fn windows_past_100_ms_are_refused_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.h5");
    let rec = fixture("twin/D02.h5");
    let r = rec.to_str().unwrap();
    for w in ["1e9s", "100ms", "0.1s"] {
        let (code, _, err) = blastlab(&[
            "filter",
            r,
            out.to_str().unwrap(),
            "--window",
            w,
            "--factor",
            "6e5",
        ]);
        assert_eq!(code, 2, "{w}: {err}");
        assert!(err.contains("below 100 ms"), "{err}");
        assert!(!out.exists());
        assert_refused(
            &["calibrate", r, "--rod", "R1", "--window", w],
            "below 100 ms",
        );
        assert_refused(
            &[
                "reduce", r, "--factor", "6e5", "--models", "none", "--window", w,
            ],
            "below 100 ms",
        );
    }
    let (code, _, err) = blastlab(&[
        "filter",
        r,
        out.to_str().unwrap(),
        "--window",
        "99ms",
        "--factor",
        "6e5",
    ]);
    assert_eq!(code, 0, "{err}");
}

/// Case 10: a tau where the p-i closed forms lose their digits is refused (it printed
/// `inf inf`, and from 1e-6 wrong numbers, with exit 0); at the smallest tau admitted every
/// pulse's point is on its impulse asymptote (i = 1 to 1e-5, p = 1/tau times the pulse's
/// impulse factor).
#[test]
fn p_i_points_refuse_a_tau_below_their_digits() {
    for pulse in ["friedlander", "exponential", "triangular", "rectangular"] {
        for tau in ["1e-10", "1e-300", "1e-6"] {
            assert_refused(
                &["design", "pi", "--pulse", pulse, "--tau", tau],
                "impulse asymptote",
            );
        }
        let v = blastlab_json(&["design", "pi", "--pulse", pulse, "--tau", "1e-4", "--json"]);
        let i = v["points"][0]["i"].as_f64().unwrap();
        assert!((i - 1.0).abs() < 1e-5, "{pulse}: i = {i}");
    }
}

/// Cases 2 and 13: a rods folder given that is not there or not a folder, and an `R1.toml`
/// or a stored calibration that is a FIFO, are refused (exit 2, naming the path) instead of
/// the built-in R1 used without a word or a read that blocks forever.
#[cfg(unix)]
#[test]
fn rods_and_calibrations_that_are_not_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let rec = fixture("twin/F384-L200.mcap");
    let r = rec.to_str().unwrap();
    let reduce = |extra: &[&str]| {
        let mut a = vec!["reduce", r, "--models", "none"];
        a.extend_from_slice(extra);
        blastlab(&a)
    };
    let missing = dir.path().join("no-such-rods");
    let (code, _, err) = reduce(&["--factor", "6e5", "--rods-dir", missing.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("no-such-rods") && err.contains("does not exist"),
        "{err}"
    );
    let rods = dir.path().join("rods");
    std::fs::create_dir(&rods).unwrap();
    let fifo = |p: &Path| {
        assert!(std::process::Command::new("mkfifo")
            .arg(p)
            .status()
            .unwrap()
            .success());
    };
    fifo(&rods.join("R1.toml"));
    let (code, _, err) = reduce(&["--factor", "6e5", "--rods-dir", rods.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("R1.toml") && err.contains("not a regular file"),
        "{err}"
    );
    let store = dir.path().join("store");
    std::fs::create_dir_all(store.join("R1")).unwrap();
    fifo(&store.join("R1/2026-11-01.toml"));
    let (code, _, err) = reduce(&["--calibration-dir", store.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("2026-11-01.toml") && err.contains("not a regular file"),
        "{err}"
    );
}

/// `reduce SHOT --out OUT` on the twin's D01, models off.
fn reduce_into(out: &str, extra: &[&str]) -> (i32, String, String) {
    let rec = fixture("twin/D01.csv");
    let mut args = vec![
        "reduce",
        rec.to_str().unwrap(),
        "--factor",
        "6e5",
        "--models",
        "none",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    blastlab(&args)
}

/// Case 8: a file the user put into a blastlab output folder is not deleted by the next
/// run: refused, naming it, the folder untouched; `--force` replaces the folder whole.
#[test]
fn a_users_file_in_an_output_folder_is_kept_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    assert_eq!(reduce_into(o, &[]).0, 0);
    let before = listing(&out);
    std::fs::write(out.join("D01").join("notes.txt"), "my notes").unwrap();
    let (code, _, err) = reduce_into(o, &[]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("D01/notes.txt") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("D01/notes.txt")).unwrap(),
        "my notes"
    );
    let (code, _, err) = reduce_into(o, &["--force"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(listing(&out), before);
    // blastlab's own files are its to replace: a plain rerun passes
    assert_eq!(reduce_into(o, &[]).0, 0);
}

/// Case 8: an output folder that is a link stays a link (the folder it points to is
/// replaced); case 15: an output that is a file or a link to nothing is bad input (exit 2,
/// it was exit 1), and nothing is written.
#[test]
fn linked_output_folders_stay_links_and_files_are_not_folders() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real");
    std::fs::create_dir(&real).unwrap();
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&real, &link).unwrap();
    for _ in 0..2 {
        let (code, _, err) = reduce_into(link.to_str().unwrap(), &[]);
        assert_eq!(code, 0, "{err}");
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert!(real.join("D01").join("reduction.json").is_file());
    }
    let file = dir.path().join("afile");
    std::fs::write(&file, "x").unwrap();
    let dangling = dir.path().join("dangling");
    std::os::unix::fs::symlink(dir.path().join("nowhere"), &dangling).unwrap();
    let long = dir.path().join("n".repeat(300));
    for (p, word) in [
        (&file, "is a file"),
        (&dangling, "a link to nothing"),
        (&long, "at most 255"),
    ] {
        let (code, _, err) = reduce_into(p.to_str().unwrap(), &[]);
        assert_eq!(code, 2, "{}: {err}", p.display());
        assert!(err.contains(word), "{err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    assert!(!dir.path().join("nowhere").exists());
}

/// Case 1: a pipeline whose output folder is `/` (or a link to it, or holds a link to it) is
/// refused before anything under it is listed (the plan walked the whole disk).
#[test]
fn a_pipeline_writing_into_the_root_is_refused_before_any_walk() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("p.toml");
    std::fs::write(
        &spec,
        format!(
            "[inputs]\nfiles = [{:?}]\n[outputs]\ndir = \"o\"\nwant = [\"impulses\"]\n",
            fixture("twin/F480-L76.h5").display()
        ),
    )
    .unwrap();
    std::os::unix::fs::symlink("/", dir.path().join("root")).unwrap();
    let holder = dir.path().join("holder");
    std::fs::create_dir(&holder).unwrap();
    std::os::unix::fs::symlink("/", holder.join("up")).unwrap();
    let s = spec.to_str().unwrap();
    for d in ["/", "root", "holder"] {
        let set = format!("outputs.dir={d:?}");
        for extra in [&["--explain"][..], &[]] {
            let mut args = vec!["run", s, "--set", set.as_str()];
            args.extend_from_slice(extra);
            let (code, _, err) = blastlab(&args);
            assert_eq!(code, 2, "{d}: {err}");
            assert!(err.contains("not written by blastlab"), "{err}");
        }
    }
}

/// Case 8: the twin does not write over a file of one of its names that it did not write
/// (refused before anything is made, naming it); over its own files it does.
#[test]
fn the_twin_does_not_write_over_the_users_files() {
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("sc.toml");
    std::fs::write(
        &sc,
        "[blasts.b]\npulse = \"friedlander:1MPa:3ms:1.5\"\n[[shot]]\nid = \"S1\"\nblast = \"b\"\nkind = \"direct\"\nduration = \"4ms\"\nseed = 1\n",
    )
    .unwrap();
    let out = dir.path().join("tw");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("S1.h5"), "my own S1").unwrap();
    let (s, o) = (sc.to_str().unwrap(), out.to_str().unwrap());
    let (code, _, err) = blastlab(&["twin", s, o]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("S1.h5") && err.contains("--force"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("S1.h5")).unwrap(),
        "my own S1"
    );
    assert_eq!(listing(&out), ["S1.h5"]);
    std::fs::write(out.join("index.json"), "{}").unwrap();
    std::fs::remove_file(out.join("S1.h5")).unwrap();
    let (code, _, err) = blastlab(&["twin", s, o]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("index.json"), "{err}");
    std::fs::remove_file(out.join("index.json")).unwrap();
    for _ in 0..2 {
        let (code, _, err) = blastlab(&["twin", s, o]);
        assert_eq!(code, 0, "{err}");
    }
    std::fs::write(out.join("S1.h5"), "mine again").unwrap();
    std::fs::remove_file(out.join("index.json")).unwrap();
    assert_eq!(blastlab(&["twin", s, o]).0, 2);
    let (code, _, err) = blastlab(&["twin", s, o, "--force"]);
    assert_eq!(code, 0, "{err}");
}

/// Case 3: cache entries are this user's evidence, not authority. A cache another user's
/// blastlab filled (another secret: an entry copied in, or one forged with its checksum
/// recomputed) is not taken up: every shot is read and reduced again and the outputs are the
/// same bytes; under the user's own secret the entries serve.
#[test]
fn a_cache_sealed_under_another_secret_is_not_believed() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("p.toml");
    std::fs::write(
        &spec,
        format!(
            "[inputs]\nfolder = {:?}\n[compare]\nfv = false\nrppl = false\n[outputs]\ndir = \"o\"\nwant = [\"impulses\"]\n",
            fixture("twin").display()
        ),
    )
    .unwrap();
    let (mine, theirs) = (dir.path().join("mine"), dir.path().join("theirs"));
    let run = |secret: &Path| {
        let (code, out, err) = blastlab_env(
            &["run", spec.to_str().unwrap(), "--json", "--force"],
            &[("BLASTLAB_CACHE_SECRET", secret.to_str().unwrap())],
        );
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let impulses = std::fs::read(dir.path().join("o/impulses.csv")).unwrap();
        (
            v["shots_from_cache"].as_u64().unwrap(),
            v["shots_reduced"].as_u64().unwrap(),
            impulses,
        )
    };
    let (_, reduced, first) = run(&theirs);
    assert!(reduced >= 10, "{reduced}");
    assert!(theirs.is_file());
    // the folder's outputs are up to date: drop them so the shots are needed again
    std::fs::remove_dir_all(dir.path().join("o")).unwrap();
    let (hits, again, second) = run(&mine);
    assert_eq!((hits, again), (0, reduced));
    assert_eq!(first, second);
    std::fs::remove_dir_all(dir.path().join("o")).unwrap();
    let (hits, again, _) = run(&mine);
    assert_eq!((hits, again), (reduced, 0));
}

/// Case 14: a calibration far too uncertain to use (one shot's gauges at 1/100 of their
/// gain: +-168%) is said to be so, marked inconsistent, and not stored.
#[test]
fn a_calibration_too_uncertain_to_use_is_not_stored() {
    let dir = tempfile::tempdir().unwrap();
    let d03 = dir.path().join("d03.csv");
    assert_eq!(
        blastlab(&[
            "convert",
            fixture("twin/D03.mcap").to_str().unwrap(),
            d03.to_str().unwrap()
        ])
        .0,
        0
    );
    let text = std::fs::read_to_string(&d03).unwrap();
    let scaled: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with('#') || l.starts_with("t_s") {
                return l.replace("shot_id: D03", "shot_id: D03x");
            }
            let mut v: Vec<String> = l.split(',').map(str::to_string).collect();
            for x in &mut v[3..7] {
                *x = format!("{}", x.parse::<f64>().unwrap() * 0.01);
            }
            v.join(",")
        })
        .collect();
    let bad = dir.path().join("d03x.csv");
    std::fs::write(&bad, scaled.join("\n") + "\n").unwrap();
    let store = dir.path().join("store");
    let (d01, d02) = (fixture("twin/D01.csv"), fixture("twin/D02.h5"));
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "calibrate".to_string(),
            d01.display().to_string(),
            d02.display().to_string(),
            bad.display().to_string(),
            "--rod".into(),
            "R1".into(),
            "--calibration-dir".into(),
            store.display().to_string(),
        ];
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let a = args(&["--json"]);
    let v = blastlab_json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(v["uncertainty_rel"].as_f64().unwrap() > 1.0, "{v}");
    assert_eq!(v["consistent"], false);
    assert!(v["warnings"].to_string().contains("above the 20%"), "{v}");
    let a = args(&["--save"]);
    let (code, _, err) = blastlab(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("not stored") && err.contains("uncertainty_rel"),
        "{err}"
    );
    assert!(!store.exists() || listing(&store).is_empty());
}

/// Case 15: `--x -1` reaches the value's own check (it was "unexpected argument '-1'"), and
/// `run --only design` on a pipeline without `[design]` is bad input (it was exit 1 from
/// inside the staging folder).
#[test]
fn negative_values_and_a_missing_design_section_are_bad_input_named() {
    let (code, _, err) = blastlab(&["design", "pi", "--pulse", "rectangular", "--tau", "-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--tau -1") && err.contains("positive"),
        "{err}"
    );
    let (code, _, err) = blastlab(&[
        "model",
        "fv",
        "--material",
        "cement-384",
        "--length",
        "-1",
        "--cells",
        "10",
        "--load",
        "step:1MPa",
        "--t-end",
        "1ms",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--length -1"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("p.toml");
    std::fs::write(
        &spec,
        format!(
            "[inputs]\nfiles = [{:?}]\n[outputs]\ndir = \"o\"\nwant = [\"impulses\"]\n",
            fixture("twin/F480-L76.h5").display()
        ),
    )
    .unwrap();
    let (code, _, err) = blastlab(&["run", spec.to_str().unwrap(), "--only", "design"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("p.toml") && err.contains("[design]"), "{err}");
    assert!(!err.contains("staging"), "{err}");
    assert!(!dir.path().join("o").exists());
    // a record written to a name no file system takes, or into a folder: bad input, named
    let long = dir.path().join(format!("{}.h5", "n".repeat(300)));
    let rec = fixture("twin/D01.csv");
    for cmd in ["convert", "import", "filter"] {
        for (out, word) in [(long.as_path(), "at most 255"), (dir.path(), "")] {
            let mut args = vec![cmd, rec.to_str().unwrap(), out.to_str().unwrap()];
            if cmd == "filter" {
                args.extend(["--factor", "6e5"]);
            }
            let (code, _, err) = blastlab(&args);
            assert_eq!(code, 2, "{cmd}: {err}");
            assert!(err.contains(word), "{cmd}: {err}");
        }
    }
}

/// Case 9: a tube whose driven gas is squeezed far past the estimate's incident shock
/// (helium 1e4 bar on air 1e-3 bar) stops at the work limit with what it would need (it ran
/// past 300 s: the default limit now also holds during the run, here a small one for speed),
/// and one that runs says its peak is not to be believed; `--rate 1e9` with `--json` is
/// refused up front for its samples' memory (it took 5.6 GB past the 2 GB limit).
#[test]
fn a_tube_past_its_estimate_stops_at_the_limit_and_sampling_is_counted() {
    let tube = [
        "tube",
        "--driver",
        "helium:1e4bar:1.3m",
        "--driven",
        "air:1e-3bar:3.3m",
        "--cells",
        "200",
        "--t-end",
        "1.2ms",
    ];
    let mut args = tube.to_vec();
    args.extend(["--max-work", "2e7"]);
    let (code, _, err) = blastlab(&args);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("stopped at t =") && err.contains("--max-work"),
        "{err}"
    );
    let mut args = tube[..5].to_vec();
    args.extend(["--cells", "100", "--t-end", "1.05ms", "--json"]);
    let v = blastlab_json(&args);
    let w = v["warnings"].to_string();
    assert!(w.contains("not to be believed"), "{v}");
    // and a tube of the seed's lab is believed
    let v = blastlab_json(&[
        "tube",
        "--driver",
        "helium:20bar:0.1m",
        "--driven",
        "air:1bar:3.3m",
        "--nozzle",
        "8.9cm:4.5cm:20cm",
        "--cells",
        "400",
        "--json",
    ]);
    assert_eq!(v["warnings"].as_array().map(Vec::len), Some(0), "{v}");
    let (code, _, err) = blastlab(&[
        "tube",
        "--driver",
        "helium:10bar:2m",
        "--driven",
        "air:1bar:1.5m",
        "--t-end",
        "10ms",
        "--rate",
        "1e9",
        "--json",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("samples") && err.contains("--rate"), "{err}");
}

/// Case 2: a FIFO or a dangling link in a campaign's folder is skipped with a note before
/// anything opens it (a FIFO's read blocks forever); a link to a record is taken.
#[test]
fn a_campaign_folder_skips_what_is_not_a_regular_file_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::copy(fixture("twin/D01.csv"), d.join("D01.csv")).unwrap();
    std::os::unix::fs::symlink(fixture("twin/D02.h5"), d.join("D02.h5")).unwrap();
    std::os::unix::fs::symlink(d.join("nowhere.h5"), d.join("gone.h5")).unwrap();
    let made = std::process::Command::new("mkfifo")
        .arg(d.join("pipe.csv"))
        .status()
        .unwrap();
    assert!(made.success());
    let (code, out, err) = blastlab(&[
        "campaign",
        d.to_str().unwrap(),
        "--factor",
        "6e5",
        "--models",
        "none",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let skipped = v["skipped"].to_string();
    assert!(
        skipped.contains("pipe.csv") && skipped.contains("gone.h5"),
        "{skipped}"
    );
    assert!(skipped.contains("not a regular file"), "{skipped}");
    assert!(!skipped.contains("D02"), "{skipped}");
}

/// Case 2: a FIFO given as a record, a pipeline, a scenario or a material is refused before
/// it is opened (each blocked the command forever); run under `timeout` so a regression
/// fails instead of hanging the suite.
#[test]
fn a_fifo_given_as_an_input_is_refused_not_waited_on() {
    let dir = tempfile::tempdir().unwrap();
    let (rec, toml) = (dir.path().join("f.csv"), dir.path().join("f.toml"));
    for f in [&rec, &toml] {
        let made = std::process::Command::new("mkfifo")
            .arg(f)
            .status()
            .unwrap();
        assert!(made.success());
    }
    let (r, t) = (rec.to_str().unwrap(), toml.to_str().unwrap());
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    for args in [
        vec!["info", r],
        vec!["reduce", r, "--factor", "6e5"],
        vec!["convert", r, "x.h5"],
        vec!["run", t],
        vec!["twin", t, o],
        vec![
            "model",
            "rppl",
            "--material",
            t,
            "--length",
            "0.1",
            "--load",
            "step:1MPa",
        ],
    ] {
        let got = std::process::Command::new("timeout")
            .arg("20")
            .arg(env!("CARGO_BIN_EXE_blastlab"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&got.stderr);
        assert_eq!(got.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{args:?}: {err}");
    }
}

/// Issue 49: a campaign manifest sets a channel's status (`channel.NAME.status`), as the
/// README and docs/REDUCTION.md say, checked where the manifest is read; other `channel.*`
/// keys, a status that is none, and a channel the record lacks are refused naming the key.
#[test]
fn a_manifest_sets_a_channels_status() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(fixture("twin/D01.csv"), dir.path().join("D01.csv")).unwrap();
    let write = |meta: &str| {
        std::fs::write(
            dir.path().join("manifest.toml"),
            format!("[[record]]\nfile = \"D01.csv\"\nmeta = {{ {meta} }}\n"),
        )
        .unwrap()
    };
    let campaign = |out: &std::path::Path| {
        blastlab(&[
            "campaign",
            dir.path().to_str().unwrap(),
            "--models",
            "none",
            "--out",
            out.to_str().unwrap(),
        ])
    };
    write("\"channel.SG3.status\" = \"dead\"");
    let out = dir.path().join("out");
    let (code, _, err) = campaign(&out);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("D01/reduction.json")).unwrap())
            .unwrap();
    let sg3 = r["instruments"]
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["channel"] == "SG3")
        .unwrap();
    assert_ne!(sg3["action"], "none", "{sg3}");
    for (meta, word) in [
        (
            "\"channel.SG3.status\" = \"broken-ish\"",
            "expected one of ok, dead",
        ),
        (
            "\"channel.SG3.unit\" = \"mV\"",
            "channel.NAME.ATTR for ATTR one of status, kind, sensitivity_pa_per_v",
        ),
        ("\"channel.SG9.status\" = \"dead\"", "no channel \"SG9\""),
    ] {
        write(meta);
        let out = dir.path().join("out2");
        let (code, _, err) = campaign(&out);
        assert_eq!(code, 2, "{meta}: {err}");
        assert!(err.contains(word), "{meta}: {err}");
    }
}

/// Issue 49: two contradictory `channel.SG3.status` lines in one record are refused naming
/// both lines (the last won).
#[test]
fn a_channel_attribute_given_twice_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("twin/D01.csv")).unwrap();
    let text = text.replacen(
        "# channel.P1.kind: pressure\n",
        "# channel.SG3.status: dead\n# channel.P1.kind: pressure\n# channel.SG3.status: ok\n",
        1,
    );
    let p = dir.path().join("D01.csv");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 13")
            && err.contains("on line 11")
            && err.contains("each channel attribute once"),
        "{err}"
    );
}
