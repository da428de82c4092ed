//! Bad input of every kind: an error that names the file, the place and the problem; exit
//! code 2; no output written (not even a partial one); the input untouched.

mod common;
use blastlab::record::write_record;
use blastlab::twin::synthetic::lab_like_record;
use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

struct Case {
    dir: tempfile::TempDir,
    bad: PathBuf,
}

fn case(name: &str, bytes: &[u8]) -> Case {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join(name);
    std::fs::write(&bad, bytes).unwrap();
    Case { dir, bad }
}

/// `info` and `convert` both refuse the file with exit 2, naming it and each of `needles`;
/// `convert` leaves nothing behind and the input unchanged.
fn refused(c: &Case, needles: &[&str]) -> String {
    let before = std::fs::read(&c.bad).unwrap();
    let bad = c.bad.to_str().unwrap();
    let (code, out, err) = blastlab(&["info", bad]);
    assert_eq!(code, 2, "info exit code; stdout {out}; stderr {err}");
    assert!(err.contains(bad), "error does not name the file: {err}");
    for n in needles {
        assert!(err.contains(n), "error lacks {n:?}: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    for ext in ["csv", "h5", "mcap"] {
        let out_path = c.dir.path().join(format!("out.{ext}"));
        let listing_before = listing(c.dir.path());
        let (code, _, err) = blastlab(&["convert", bad, out_path.to_str().unwrap()]);
        assert_eq!(code, 2, "convert to {ext}: {err}");
        assert_eq!(
            listing(c.dir.path()),
            listing_before,
            "convert to {ext} left files behind"
        );
    }
    assert_eq!(
        std::fs::read(&c.bad).unwrap(),
        before,
        "the input was modified"
    );
    err
}

fn good_bytes(ext: &str, n: usize) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(format!("g.{ext}"));
    write_record(&lab_like_record("G1", n, 5), &p).unwrap();
    std::fs::read(p).unwrap()
}

const CSV: &str = "# shot_id: B1\n# kind: direct\n# sample_rate_hz: 625000\nt_s,P1,SG1\n0,0.1,0.2\n0.0000016,0.3,0.4\n0.0000032,0.5,0.6\n";

#[test]
fn non_numeric_csv_cell_names_row_and_column() {
    let c = case("cell.csv", CSV.replace("0.3,0.4", "0.3,zero").as_bytes());
    refused(&c, &["line 6", "column 3 (SG1)", "\"zero\""]);
}

#[test]
fn nan_and_infinite_csv_samples() {
    let c = case("nan.csv", CSV.replace("0.3,0.4", "NaN,0.4").as_bytes());
    refused(&c, &["line 6", "column 2 (P1)", "finite"]);
    let c = case("inf.csv", CSV.replace("0.5,0.6", "0.5,-inf").as_bytes());
    refused(&c, &["line 7", "column 3 (SG1)"]);
    let c = case("big.csv", CSV.replace("0.5,0.6", "0.5,1e60").as_bytes());
    refused(&c, &["line 7", "column 3 (SG1)"]);
}

#[test]
fn truncated_csv() {
    let text = good_bytes("csv", 500);
    let cut = text.len() - 20;
    let cut = cut
        - text[..cut]
            .iter()
            .rev()
            .position(|&b| b == b',')
            .unwrap_or(0);
    let c = case("trunc.csv", &text[..cut]);
    refused(&c, &["line 522", "column 7 (SG4)", "7 fields"]);
}

#[test]
fn missing_required_metadata() {
    let c = case("nokind.csv", CSV.replace("# kind: direct\n", "").as_bytes());
    refused(&c, &["\"kind\"", "missing"]);
    let c = case("noid.csv", CSV.replace("# shot_id: B1\n", "").as_bytes());
    refused(&c, &["\"shot_id\""]);
    let c = case(
        "norate.csv",
        CSV.replace("# sample_rate_hz: 625000\n", "")
            .replace("t_s,", "")
            .replace("0,0.1", "0.1")
            .replace("0.0000016,", "")
            .replace("0.0000032,", "")
            .as_bytes(),
    );
    refused(&c, &["sample_rate_hz"]);
    let c = case(
        "badkind.csv",
        CSV.replace("kind: direct", "kind: explosive").as_bytes(),
    );
    refused(&c, &["\"explosive\""]);
}

#[test]
fn duplicate_channel_names() {
    let c = case(
        "dup.csv",
        CSV.replace("t_s,P1,SG1", "t_s,SG1,SG1").as_bytes(),
    );
    refused(&c, &["line 4", "unique"]);
}

#[test]
fn ragged_csv_rows_and_time_gaps() {
    let c = case("ragged.csv", CSV.replace("0.3,0.4", "0.3").as_bytes());
    refused(&c, &["line 6", "3 fields"]);
    let c = case(
        "gap.csv",
        CSV.replace("0.0000032,", "0.0000048,").as_bytes(),
    );
    refused(&c, &["line 7", "t_s"]);
}

#[test]
fn wrong_magic_and_unknown_binary() {
    let mut h5 = good_bytes("h5", 300);
    h5[5] ^= 0x55;
    let c = case("magic.h5", &h5);
    refused(&c, &["damaged", "signature"]);
    let mut mc = good_bytes("mcap", 300);
    mc[3] = b'X';
    let c = case("magic.mcap", &mc);
    refused(&c, &["damaged"]);
    let c = case("blob.bin", &[0u8, 1, 2, 3, 0, 0, 0, 9, 200, 100]);
    refused(&c, &["not a shot record", "binary"]);
    let c = case("empty.csv", b"");
    refused(&c, &["empty"]);
}

#[test]
fn truncated_and_corrupt_hdf5() {
    let h5 = good_bytes("h5", 200_000);
    let c = case("trunc.h5", &h5[..h5.len() / 2]);
    refused(&c, &["HDF5"]);
    // damage inside a compressed chunk (the data sit in the middle of the file)
    let mut bad = h5.clone();
    let mid = bad.len() / 2;
    for b in &mut bad[mid..mid + 64] {
        *b ^= 0xA5;
    }
    let c = case("corrupt.h5", &bad);
    refused(&c, &["HDF5", "/channels/"]);
}

#[test]
fn truncated_and_corrupt_mcap() {
    let mc = good_bytes("mcap", 200_000);
    let c = case("trunc.mcap", &mc[..mc.len() * 2 / 3]);
    refused(&c, &["MCAP", "bytes", "truncated"]);
    let mut bad = mc.clone();
    let mid = bad.len() / 2;
    for b in &mut bad[mid..mid + 16] {
        *b ^= 0x5A;
    }
    let c = case("corrupt.mcap", &bad);
    refused(&c, &["MCAP"]);
}

#[test]
fn hdf5_rank2_unequal_lengths_and_nan() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("rank2.h5");
    h5_with(&p, |g| {
        let a = ndarray::Array2::<f32>::zeros((4, 3));
        g.new_dataset_builder().with_data(&a).create("SG1").unwrap();
    });
    let c = Case { dir, bad: p };
    refused(&c, &["/channels/SG1", "rank 2", "1-D"]);

    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("unequal.h5");
    h5_with(&p, |g| {
        g.new_dataset_builder()
            .with_data(&[1.0f32, 2.0, 3.0][..])
            .create("P1")
            .unwrap();
        g.new_dataset_builder()
            .with_data(&[1.0f32, 2.0][..])
            .create("SG1")
            .unwrap();
    });
    let c = Case { dir, bad: p };
    refused(&c, &["\"SG1\"", "same length"]);

    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nan.h5");
    h5_with(&p, |g| {
        g.new_dataset_builder()
            .with_data(&[1.0f32, 2.0, f32::NAN][..])
            .create("P1")
            .unwrap();
    });
    let c = Case { dir, bad: p };
    refused(&c, &["\"P1\", sample 2", "NaN"]);

    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("nochannels.h5");
    {
        let f = create_h5(&p);
        f.new_attr::<i64>()
            .create("sample_rate_hz")
            .unwrap()
            .write_scalar(&1i64)
            .unwrap();
    }
    let c = Case { dir, bad: p };
    refused(&c, &["/channels", "missing"]);
}

/// An MCAP file written with the mcap crate, with `samples` per message and a `count` field
/// that may lie.
fn mcap_with(path: &Path, count: u32, samples: usize, topic_dup: bool) {
    let f = std::fs::File::create(path).unwrap();
    let mut w = mcap::Writer::new(std::io::BufWriter::new(f)).unwrap();
    let sid = w
        .add_schema(
            "blastlab/SampleChunk",
            "ros1msg",
            b"float64 t0_s\nfloat64 dt_s\nfloat32[] samples\n",
        )
        .unwrap();
    let md = BTreeMap::from([("kind".to_string(), "strain".to_string())]);
    let ch = w.add_channel(sid, "/daq/SG1", "ros1", &md).unwrap();
    let md2 = BTreeMap::from([("kind".to_string(), "pressure".to_string())]);
    let ch2 = w
        .add_channel(
            sid,
            if topic_dup { "/daq/SG1" } else { "/daq/P1" },
            "ros1",
            &md2,
        )
        .unwrap();
    w.write_metadata(&mcap::records::Metadata {
        name: "shot".into(),
        metadata: BTreeMap::from([
            ("shot_id".to_string(), "M1".to_string()),
            ("kind".to_string(), "direct".to_string()),
            ("sample_rate_hz".to_string(), "625000".to_string()),
        ]),
    })
    .unwrap();
    for (m, id) in [(0u32, ch), (1, ch), (0, ch2), (1, ch2)] {
        let mut data = Vec::new();
        data.extend_from_slice(&(m as f64 * samples as f64 / 625000.0).to_le_bytes());
        data.extend_from_slice(&(1.0f64 / 625000.0).to_le_bytes());
        let cnt = if m == 1 && id == ch {
            count
        } else {
            samples as u32
        };
        data.extend_from_slice(&cnt.to_le_bytes());
        for i in 0..samples {
            data.extend_from_slice(&(i as f32).to_le_bytes());
        }
        let t = (m as u64) * samples as u64 * 1600;
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: m,
                log_time: t,
                publish_time: t,
            },
            &data,
        )
        .unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn mcap_count_disagreeing_with_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let ok = dir.path().join("ok.mcap");
    mcap_with(&ok, 100, 100, false);
    let (code, _, err) = blastlab(&["info", ok.to_str().unwrap()]);
    assert_eq!(code, 0, "the well-formed control must read: {err}");
    let p = dir.path().join("count.mcap");
    mcap_with(&p, 101, 100, false);
    let c = Case { dir, bad: p };
    refused(
        &c,
        &[
            "\"/daq/SG1\", message 1",
            "count says 101 samples (404 bytes) but 400 bytes follow",
        ],
    );
}

#[test]
fn mcap_duplicate_topics() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("dup.mcap");
    mcap_with(&p, 100, 100, true);
    let c = Case { dir, bad: p };
    refused(&c, &["duplicate channel name"]);
}

#[test]
fn unknown_unit_suffix_and_bad_requests() {
    let ext = fixture("external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.h5");
    let (code, _, err) = blastlab(&[
        "import",
        ext.to_str().unwrap(),
        out.to_str().unwrap(),
        "--set",
        "sample_rate_hz=1.25MHzz",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("unknown unit \"MHzz\""), "{err}");
    let (code, _, err) = blastlab(&[
        "import",
        ext.to_str().unwrap(),
        out.to_str().unwrap(),
        "--set",
        "sample_rate_hz=1.25MPa",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("not a frequency"), "{err}");
    let (code, _, err) = blastlab(&[
        "import",
        ext.to_str().unwrap(),
        out.to_str().unwrap(),
        "--rename",
        "A9=SG1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("no channel \"A9\""), "{err}");
    let (code, _, err) = blastlab(&[
        "import",
        ext.to_str().unwrap(),
        out.to_str().unwrap(),
        "--set",
        "novalue",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("KEY=VALUE"), "{err}");
    let (code, _, err) = blastlab(&[
        "convert",
        fixture("foundation/S001.csv").to_str().unwrap(),
        dir.path().join("o.txt").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains(".csv, .h5"), "{err}");
    let (code, _, err) = blastlab(&["info", dir.path().join("absent.h5").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("absent.h5"), "{err}");
    assert!(listing(dir.path()).is_empty(), "{:?}", listing(dir.path()));
}

#[test]
fn convert_refuses_to_overwrite_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("raw.csv");
    std::fs::write(&p, CSV).unwrap();
    let (code, _, err) = blastlab(&["convert", p.to_str().unwrap(), p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("never modified"), "{err}");
    assert_eq!(std::fs::read_to_string(&p).unwrap(), CSV);
}

/// Issue 14 (first items): a zero-sample HDF5 record is refused by every reader, convert
/// does not replace an existing file without --force, an impossible calibration date is
/// refused before anything is saved, and a full stdout is an error (exit 1), not a panic.
#[test]
fn zero_samples_existing_outputs_bad_dates_and_a_full_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("empty.h5");
    h5_with(&p, |g| {
        let none: Vec<f32> = Vec::new();
        g.new_dataset_builder()
            .with_data(&none[..])
            .create("P1")
            .unwrap();
    });
    for cmd in ["info", "filter"] {
        let mut args = vec![cmd, p.to_str().unwrap()];
        let out = dir.path().join("out.csv");
        if cmd == "filter" {
            args.push(out.to_str().unwrap());
        }
        let (code, _, err) = blastlab(&args);
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(
            err.contains("empty.h5") && err.contains("no samples"),
            "{cmd}: {err}"
        );
        assert!(!out.exists());
    }
    // convert onto an existing file
    let src = fixture("foundation/S001.h5");
    let dst = dir.path().join("S001.csv");
    std::fs::write(&dst, "keep me").unwrap();
    let (code, _, err) = blastlab(&["convert", src.to_str().unwrap(), dst.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&dst).unwrap(), "keep me");
    let (code, _, err) = blastlab(&[
        "convert",
        src.to_str().unwrap(),
        dst.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&dst).unwrap().starts_with('#'));
    // an impossible date
    let cal = dir.path().join("cal");
    let (code, _, err) = blastlab(&[
        "calibrate",
        fixture("twin/D01.csv").to_str().unwrap(),
        "--rod",
        "R1",
        "--save",
        "--date",
        "2026-13-45",
        "--calibration-dir",
        cal.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("2026-13-45"), "{err}");
    assert!(!cal.exists(), "a calibration was written");
    // a full stdout
    let full = std::fs::File::create("/dev/full").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args(["info", src.to_str().unwrap()])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("cannot write the output") && !err.contains("panicked"),
        "{err}"
    );
}

/// Issue 14: `import --set date=yesterday` or `--set shot_id=../../x` is refused (the shot
/// id names output folders), nothing written.
#[test]
fn import_refuses_a_bad_date_or_a_shot_id_that_is_a_path() {
    let dir = tempfile::tempdir().unwrap();
    let src = fixture("external-daq/CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt");
    for (set, word) in [
        ("date=yesterday", "date"),
        ("shot_id=../../x", "shot_id"),
        ("date=2026-02-30", "date"),
    ] {
        let out = dir.path().join("out.h5");
        let (code, _, err) = blastlab(&[
            "import",
            src.to_str().unwrap(),
            out.to_str().unwrap(),
            "--set",
            set,
        ]);
        assert_eq!(code, 2, "{set}: {err}");
        assert!(err.contains(word), "{set}: {err}");
        assert!(!out.exists(), "{set}");
    }
    let out = dir.path().join("ok.h5");
    let (code, _, err) = blastlab(&[
        "import",
        src.to_str().unwrap(),
        out.to_str().unwrap(),
        "--set",
        "date=2026-11-17T10:15:00+00:00",
    ]);
    assert_eq!(code, 0, "{err}");
}

/// Issue 14: `model rppl` refuses a length of zero, a negative one and a bare 200 (200 m,
/// with the hint), and a load that is never positive; a load that never exceeds sigma_0 is
/// reported as such, not as T_c = L_cr = 0 of a "rectangular pulse".
#[test]
fn model_rppl_refuses_impossible_lengths_and_loads() {
    for (len, word) in [
        ("--length=0", "outside"),
        ("--length=-100mm", "outside"),
        ("--length=200", "did you mean 200mm?"),
    ] {
        assert_refused(
            &[
                "model",
                "rppl",
                "--material",
                "cement-384",
                len,
                "--load",
                "triangle:2MPa:1ms",
            ],
            word,
        );
    }
    assert_refused(
        &[
            "model",
            "rppl",
            "--material",
            "cement-384",
            "--load",
            "triangle:-2MPa:1ms",
        ],
        "never positive",
    );
    let v = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--length",
        "200mm",
        "--load",
        "triangle:0.1MPa:1ms",
        "--json",
    ]);
    assert_eq!(v["compacts"], false, "{v}");
    assert!(v["note"].as_str().unwrap().contains("never exceeds"));
    let v = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--length",
        "200mm",
        "--load",
        "triangle:2MPa:1ms",
        "--json",
    ]);
    assert_eq!(v["compacts"], true);
    assert!(v["t_c_s"].as_f64().unwrap() > 0.0);
}

/// Issue 14: `model rppl --load record:FILE:P1` starts at the shock's arrival (it started at
/// the trigger and answered T_c = 0): the same critical time and length as the reduction's
/// RPPL model of the shot; `@T0` outside the record is refused.
#[test]
fn a_recorded_load_starts_at_the_shocks_arrival() {
    let f = fixture("twin/F384-L200.mcap");
    let spec = format!("record:{}:P1", f.display());
    let m = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--length",
        "200mm",
        "--load",
        &spec,
        "--json",
    ]);
    let r = blastlab_json(&[
        "reduce",
        f.to_str().unwrap(),
        "--factor",
        "6.11e5",
        "--models",
        "rppl",
        "--json",
    ]);
    let (a, b) = (
        m["l_cr_m"].as_f64().unwrap(),
        r["models"]["rppl"]["l_cr_m"].as_f64().unwrap(),
    );
    assert!(a > 0.1 && (a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
    let (a, b) = (
        m["t_c_s"].as_f64().unwrap(),
        r["models"]["rppl"]["t_c_s"].as_f64().unwrap(),
    );
    assert!((a / b - 1.0).abs() < 1e-9, "{a} vs {b}");
    assert_refused(
        &[
            "model",
            "rppl",
            "--material",
            "cement-384",
            "--load",
            &format!("{spec}@1s"),
        ],
        "outside the record",
    );
}

/// Issue 14: the Friedlander fit of `filter` is bounded by the record: on every twin foam
/// shot its duration lies within the applied pulse's positive phase (the free fit answered
/// durations of 900-3300 s), and the reduction reports the fit's residual.
#[test]
fn the_friedlander_fit_stays_inside_the_positive_phase() {
    let dir = tempfile::tempdir().unwrap();
    for id in ["F384-L200.mcap", "F480-L76.h5", "F384-L102.csv"] {
        let out = dir.path().join("f.h5");
        let _ = std::fs::remove_file(&out);
        let v = blastlab_json(&[
            "filter",
            fixture(&format!("twin/{id}")).to_str().unwrap(),
            out.to_str().unwrap(),
            "--json",
        ]);
        let td = v["friedlander"]["duration_s"].as_f64().unwrap();
        let r = blastlab_json(&[
            "reduce",
            fixture(&format!("twin/{id}")).to_str().unwrap(),
            "--factor",
            "6.11e5",
            "--models",
            "none",
            "--json",
        ]);
        let phase = r["applied"]["positive_duration_s"].as_f64().unwrap();
        assert!(
            td > 0.5 * phase && td <= 1.05 * phase,
            "{id}: Td {td} s, phase {phase} s"
        );
        let res = r["applied"]["friedlander"]["residual_rel"]
            .as_f64()
            .unwrap();
        assert!(res > 0.0 && res < 0.15, "{id}: residual {res}");
    }
}

/// Issue 14: runaway work is estimated and refused up front, with the estimate in the
/// message and the flag that raises the limit; each refusal takes no time (a hang here is
/// the bug coming back).
#[test]
fn runaway_work_is_estimated_and_refused_up_front() {
    let fv = |extra: &[&str]| {
        let mut a = vec![
            "model",
            "fv",
            "--material",
            "cement-384",
            "--length",
            "200mm",
            "--load",
            "step:1MPa",
        ];
        if !extra.contains(&"--t-end") {
            a.extend_from_slice(&["--t-end", "1ms"]);
        }
        if !extra.contains(&"--cells") {
            a.extend_from_slice(&["--cells", "100"]);
        }
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let refused_with = |args: Vec<String>, needles: &[&str]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let started = std::time::Instant::now();
        let (code, out, err) = blastlab(&a);
        assert_eq!(code, 2, "{a:?}: stdout {out} stderr {err}");
        for n in needles {
            assert!(err.contains(n), "{a:?}: lacks {n:?}: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
        assert!(out.is_empty(), "{a:?} printed {out}");
        // refused, not run: far below the seconds the work would take
        assert!(started.elapsed().as_secs_f64() < 20.0, "{a:?} ran");
    };
    // 1e9 x-t rows: 4.7 GB held; 1e20 Pa initial stress: the envelope's stiffness makes the
    // step tiny (the old guard used the elastic speed and was bypassed); 100 s of window
    refused_with(fv(&["--xt", "1000000000"]), &["MiB", "--max-memory"]);
    refused_with(
        fv(&["--initial-stress", "1e20"]),
        &["outside the plausible"],
    );
    refused_with(fv(&["--t-end", "100s"]), &["outside the plausible"]);
    // a plausible window on many cells: past the work limit (the old guard admitted ~15 min)
    refused_with(
        fv(&["--t-end", "100ms", "--cells", "20000"]),
        &["cell updates", "past the limit"],
    );
    // the limit is the user's: a tiny one refuses an ordinary run, the default admits it
    refused_with(fv(&["--max-work", "1e3"]), &["past the limit of 1.0e3"]);
    let a = fv(&[]);
    let (code, _, err) = blastlab(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    let euler = |cells: &str, t_end: &str| {
        [
            "model",
            "euler",
            "--left",
            "1.2,0,1e5",
            "--right",
            "0.12,0,1e4",
            "--length",
            "1m",
            "--cells",
            cells,
            "--t-end",
            t_end,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
    };
    refused_with(euler("1000000000", "1ms"), &["Euler run", "cell updates"]);
    refused_with(euler("100", "1e9"), &["outside the plausible"]);
    refused_with(euler("1000", "900s"), &["Euler run", "cell updates"]);
    let tube = |extra: &[&str]| {
        let mut a = vec![
            "tube",
            "--driver",
            "helium:10bar:2m",
            "--driven",
            "air:1bar:1.5m",
        ];
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    refused_with(tube(&["--t-end", "100s"]), &["outside the plausible"]);
    refused_with(
        tube(&["--t-end", "5s"]),
        &["shock-tube run", "cell updates"],
    );
    refused_with(
        tube(&["--cells", "1000000"]),
        &["shock-tube run", "1000000 cells"],
    );
    // a twin scenario whose tube has 10^6 cells: refused before any record is made
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(fixture("twin/campaign.toml"))
        .unwrap()
        .replace("cells = 1000 }", "cells = 1000000 }");
    let sc = dir.path().join("big.toml");
    std::fs::write(&sc, text).unwrap();
    let out = dir.path().join("out");
    refused_with(
        vec![
            "twin".into(),
            sc.display().to_string(),
            out.display().to_string(),
        ],
        &["shock-tube run", "big.toml"],
    );
    assert!(!out.exists(), "the refused twin left {out:?}");
    // a p-i point's scan grows with tau
    refused_with(
        ["design", "pi", "--pulse", "triangular", "--tau", "1e300"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        &["--tau 1e300", "asymptote"],
    );
}

/// Issue 14: NaN and infinite values in numeric flags are refused (clap's own f64 parser
/// takes "nan" and "inf").
#[test]
fn nan_and_infinite_numeric_flags_are_refused() {
    let rec = fixture("twin/D01.csv");
    let rec = rec.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o.h5");
    let o = o.to_str().unwrap();
    for args in [
        vec![
            "design",
            "pi",
            "--pulse",
            "friedlander",
            "--tau",
            "1",
            "--decay",
            "nan",
        ],
        vec![
            "design",
            "pi",
            "--pulse",
            "friedlander",
            "--tau",
            "1",
            "--decay=-1",
        ],
        vec![
            "model",
            "euler",
            "--left",
            "1.2,0,1e5",
            "--right",
            "0.12,0,1e4",
            "--length",
            "1m",
            "--cells",
            "100",
            "--t-end",
            "1ms",
            "--gamma",
            "nan",
        ],
        vec![
            "model",
            "fv",
            "--material",
            "cement-384",
            "--length",
            "200mm",
            "--cells",
            "100",
            "--load",
            "step:1MPa",
            "--t-end",
            "1ms",
            "--cfl",
            "inf",
        ],
        vec!["filter", rec, o, "--factor", "nan"],
        vec!["filter", rec, o, "--factor", "0"],
        vec!["reduce", rec, "--factor=-inf"],
        vec!["campaign", "fixtures/twin", "--blast-tolerance", "nan"],
        vec![
            "model",
            "fv",
            "--material",
            "cement-384",
            "--length",
            "200mm",
            "--cells",
            "100",
            "--load",
            "step:1MPa",
            "--t-end",
            "1ms",
            "--max-work",
            "nan",
        ],
    ] {
        let (code, out, err) = blastlab(&args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert!(
            err.contains("not a finite number")
                || err.contains("not above zero")
                || err.contains("negative")
                || err.contains("outside (0, 1]"),
            "{args:?}: {err}"
        );
        assert!(!std::path::Path::new(o).exists());
    }
}

/// Issue 14: a CSV header rate of 0, negative or NaN is refused naming the header's line
/// (it used to blame `t_s`, or NaN was silently replaced by the time column's rate).
#[test]
fn csv_header_rate_must_be_positive_and_finite() {
    let text = std::fs::read_to_string(fixture("twin/D01.csv")).unwrap();
    for bad in ["0", "-5", "NaN", "inf"] {
        let body = text.replace(
            "# sample_rate_hz: 625000",
            &format!("# sample_rate_hz: {bad}"),
        );
        let c = case("rate.csv", body.as_bytes());
        let err = refused(&c, &["line 3", "sample_rate_hz", bad]);
        assert!(!err.contains("t_s"), "{err}");
    }
}

/// Issue 14: `filter --gauges` refuses a pressure channel and a gauge named twice.
#[test]
fn filter_gauges_must_be_distinct_gauges() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o.h5");
    let rec = fixture("twin/D01.csv");
    for (g, word) in [
        ("P1", "is a pressure channel"),
        ("SG1,SG2,SG1", "named twice"),
    ] {
        let (code, out, err) = blastlab(&[
            "filter",
            rec.to_str().unwrap(),
            o.to_str().unwrap(),
            "--gauges",
            g,
        ]);
        assert_eq!(code, 2, "{g}: {out} {err}");
        assert!(err.contains(word) && err.contains("D01.csv"), "{g}: {err}");
        assert!(!o.exists());
    }
}

/// Issue 14: a shot record whose trigger lies beyond its end is refused (in every layout);
/// an unimported export (kind other) keeps the index its DAQ wrote.
#[test]
fn trigger_beyond_the_record_is_refused_for_shots() {
    // (the check is the record model's, shared by every layout's reader)
    for ext in ["h5", "csv"] {
        let mut r = lab_like_record("TRIG", 400, 5);
        r.meta.set("trigger_sample", 400i64);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(format!("t.{ext}"));
        // written by hand where the writer refuses: the HDF5 layout through h5py-like attrs
        if write_record(&r, &p).is_ok() {
            let c = Case {
                bad: p.clone(),
                dir,
            };
            refused(&c, &["trigger_sample", "beyond the record's 400 samples"]);
        } else {
            let mut ok = r.clone();
            ok.meta.set("trigger_sample", 10i64);
            write_record(&ok, &p).unwrap();
            patch_trigger(&p, ext, 400);
            let c = Case {
                bad: p.clone(),
                dir,
            };
            // a CSV's t_s column contradicts the patched index first
            let why = if ext == "csv" {
                "trigger_sample is 400"
            } else {
                "beyond the record's 400 samples"
            };
            refused(&c, &["trigger_sample", why]);
        }
    }
    let mut r = lab_like_record("TRIG", 400, 5);
    r.meta.set("kind", "other");
    r.meta.set("trigger_sample", 5_611_702i64);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t.h5");
    write_record(&r, &p).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}

/// Set the trigger of a written record file in place (the writer validates what it writes).
fn patch_trigger(p: &Path, ext: &str, trig: i64) {
    match ext {
        "h5" => {
            // no file lock: a child process another test spawns meanwhile would inherit the
            // descriptor (libhdf5 does not set close-on-exec) and hold the lock, and the
            // `blastlab info` that follows would find the file locked (as tests/fuzz.rs and
            // record::hdf5's writer do)
            let f = hdf5::File::with_options()
                .with_fapl(|p| p.file_locking(false))
                .open_rw(p)
                .unwrap();
            let a = f.attr("trigger_sample").unwrap();
            a.write_scalar(&trig).unwrap();
        }
        "csv" => {
            let t = std::fs::read_to_string(p).unwrap();
            std::fs::write(
                p,
                t.replace("# trigger_sample: 10", &format!("# trigger_sample: {trig}")),
            )
            .unwrap();
        }
        _ => panic!("cannot patch {ext}"),
    }
}

/// Issue 14: bare numbers are SI, so every parsed quantity is echoed in the text output and a
/// value outside the flag's plausible range is refused with the prefixed unit it probably
/// meant.
#[test]
fn quantities_are_echoed_and_implausible_ones_refused_with_a_hint() {
    for (args, hint) in [
        (
            vec![
                "model",
                "fv",
                "--material",
                "cement-384",
                "--length",
                "200",
                "--cells",
                "100",
                "--load",
                "step:1MPa",
                "--t-end",
                "1ms",
            ],
            "did you mean 200mm?",
        ),
        (
            vec![
                "model",
                "rppl",
                "--rho",
                "384",
                "--sigma0",
                "0.38",
                "--eps-d",
                "0.7",
                "--load",
                "step:1MPa",
            ],
            "did you mean 0.38MPa?",
        ),
        (
            vec![
                "tube",
                "--driver",
                "helium:10bar:2m",
                "--driven",
                "air:1bar:1.5m",
                "--rate",
                "625",
            ],
            "did you mean 625kHz?",
        ),
        (
            vec![
                "fsi",
                "--tube",
                "--driver helium:10bar:2m --driven air:1bar:1.5m",
                "--material",
                "cement-384",
                "--length",
                "150",
                "--t-end",
                "5ms",
            ],
            "did you mean 150mm?",
        ),
    ] {
        let (code, out, err) = blastlab(&args);
        assert_eq!(code, 2, "{args:?}: {out} {err}");
        assert!(
            err.contains(hint) && err.contains("bare numbers are SI"),
            "{args:?}: {err}"
        );
    }
    let (code, out, err) = blastlab(&[
        "model",
        "euler",
        "--left",
        "1.2,0,1e5",
        "--right",
        "0.12,0,1e4",
        "--length",
        "1",
        "--cells",
        "100",
        "--t-end",
        "0.5ms",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("given   --length 1 = 1 m (a bare number is SI); --t-end 0.5ms = 0.0005 s"),
        "{out}"
    );
}

/// One window rule (issue 32): `filter`, `calibrate`, `reduce`, `campaign` and a pipeline
/// refuse the same windows with the same words, and `calibrate` refuses the window its own
/// fit makes.
#[test]
fn one_window_rule_for_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let shot = fixture("twin/F384-L102.csv");
    let direct = fixture("twin/D01.csv");
    let (shot, direct) = (shot.to_str().unwrap(), direct.to_str().unwrap());
    let out = tmp.path().join("out.csv");
    let out = out.to_str().unwrap();
    let folder = fixture("twin");
    let folder = folder.to_str().unwrap();
    let commands: Vec<Vec<&str>> = vec![
        vec!["filter", shot, out],
        vec!["calibrate", direct, "--rod", "R1"],
        vec!["reduce", shot, "--models", "none"],
        vec!["campaign", folder, "--models", "none"],
    ];
    for (window, words) in [
        (
            "5s",
            "--window 5s: expected a window below 100 ms (the rod rings at ~64 us",
        ),
        (
            "0us",
            "--window 0us: the window must be a positive duration",
        ),
        (
            "nope",
            "--window \"nope\": expected a number with an optional unit suffix",
        ),
    ] {
        for c in &commands {
            let mut args = c.clone();
            args.extend(["--window", window]);
            let (code, _, err) = blastlab(&args);
            assert_eq!(code, 2, "{args:?}: {err}");
            assert!(err.contains(words), "{args:?}: {err}");
        }
    }
    assert!(!Path::new(out).exists(), "filter wrote {out}");
    let pipeline = root().join("pipelines/shot.toml");
    let (code, _, err) = blastlab(&[
        "run",
        pipeline.to_str().unwrap(),
        "--set",
        "condition.window=\"5s\"",
        "--explain",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("condition.window: 5s: expected a window below 100 ms"),
        "{err}"
    );
    let (code, _, err) = blastlab(&[
        "calibrate",
        direct,
        "--rod",
        "R1",
        "--window",
        "calibration",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("window \"calibration\": the calibration makes the window"),
        "{err}"
    );
}

/// Every command that writes a folder takes `--out DIR` (issue 32); the commands whose folder
/// was a positional OUT_DIR (twin, demo) take either, refuse both when they differ, and twin
/// refuses neither.
#[test]
fn out_names_the_folder_in_every_command() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let scenario = fixture("twin/campaign.toml");
    let scenario = scenario.to_str().unwrap();
    let (code, _, err) = blastlab(&["twin", scenario]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("no output folder: give OUT_DIR or --out DIR"),
        "{err}"
    );
    for cmd in [
        vec!["twin", scenario, a, "--out", b],
        vec!["demo", a, "--out", b],
    ] {
        let (code, _, err) = blastlab(&cmd);
        assert_eq!(code, 2, "{cmd:?}: {err}");
        assert!(err.contains("two output folders"), "{err}");
    }
    assert_eq!(listing(tmp.path()), Vec::<String>::new());
    // --out is in the help of each command that writes a folder
    for cmd in [
        "twin", "demo", "fsi", "design", "verify", "reduce", "campaign",
    ] {
        let (code, out, _) = blastlab(&[cmd, "--help"]);
        assert_eq!(code, 0);
        assert!(out.contains("--out <"), "{cmd} --help lacks --out:\n{out}");
    }
}

/// Issue 49, cause 6: a factor given on the command line gets the store's plausibility
/// range (1e2 to 1e10 Pa/V) in `reduce` and `filter`: `--factor 1e300`
/// reduced to `nrmse inf` with exit 0. The message states the range and the factor in a
/// few digits, not 300.
#[test]
fn a_factor_given_by_hand_must_be_plausible() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o.h5");
    let rec = fixture("twin/F384-L102.csv");
    let (rec, o) = (rec.to_str().unwrap(), o.to_str().unwrap());
    for args in [
        vec!["reduce", rec, "--factor", "1e300", "--models", "none"],
        vec!["reduce", rec, "--factor", "1e-300", "--models", "none"],
        vec!["reduce", rec, "--factor", "50", "--models", "none"],
        vec!["filter", rec, o, "--factor", "1e300"],
        vec!["filter", rec, o, "--factor", "3e11"],
    ] {
        let (code, out, err) = blastlab(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains("1e2 to 1e10 Pa per volt"), "{args:?}: {err}");
        assert!(err.len() < 200, "{args:?}: {err}");
        assert!(
            out.is_empty() && !std::path::Path::new(o).exists(),
            "{args:?}"
        );
    }
    // the lab's own factors pass
    for args in [
        vec!["reduce", rec, "--factor", "6.1e5", "--models", "none"],
        vec!["filter", rec, o, "--factor", "6.1e5"],
    ] {
        let (code, _, err) = blastlab(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
    }
}

/// Issue 49, cause 5: a bar may not start pulled past its foam's tensile strength (cement-384
/// holds 57.6 kPa; -100 kPa was accepted and pulled the rod).
#[test]
fn an_initial_stress_past_the_tensile_strength_is_refused() {
    let args = |stress: &'static str| {
        vec![
            "model",
            "fv",
            "--material",
            "cement-384",
            "--length",
            "100mm",
            "--cells",
            "50",
            "--load",
            "step:1MPa",
            "--t-end",
            "0.1ms",
            "--boundary",
            "fixed",
            stress,
        ]
    };
    let (code, out, err) = blastlab(&args("--initial-stress=-100kPa"));
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("no more tension than the foam's tensile strength"),
        "{err}"
    );
    let (code, _, err) = blastlab(&args("--initial-stress=-50kPa"));
    assert_eq!(code, 0, "{err}");
}
