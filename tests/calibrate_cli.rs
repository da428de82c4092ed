//! `calibrate`, `calibration` and `filter` end to end on files: direct shots with known truth
//! calibrate the rod (saved, listed, chosen by date), a shot filtered with the stored
//! calibration gives the applied pressure back, the real exports filter and report a ring.

mod common;
use blastlab::record::{read_record, write_record};
use blastlab::twin::synthetic::{shot, ShotSpec};
use common::*;

#[test]
fn calibrate_save_list_and_filter_with_the_stored_factor() {
    let dir = tempfile::tempdir().unwrap();
    let cal_dir = dir.path().join("calibration");
    let mut files = Vec::new();
    let mut truth_f = 0.0;
    for (k, peak) in [0.8e6, 1.2e6, 1.5e6].iter().enumerate() {
        let (rec, truth) = shot(&ShotSpec::direct(&format!("D{k}"), *peak, 60 + k as u64));
        truth_f = truth.factor_pa_per_v;
        let p = dir.path().join(format!("D{k}.h5"));
        write_record(&rec, &p).unwrap();
        files.push(p.to_str().unwrap().to_string());
    }
    let mut args = vec!["calibrate"];
    args.extend(files.iter().map(|s| s.as_str()));
    args.extend([
        "--rod",
        "R1",
        "--save",
        "--json",
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    let (code, out, err) = blastlab(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["rod_id"], "R1");
    let f = v["factor_pa_per_v"].as_f64().unwrap();
    assert!((f / truth_f - 1.0).abs() < 0.01, "{f} vs {truth_f}");
    assert!(v["uncertainty_rel"].as_f64().unwrap() < 0.01);
    assert!((v["ring_period_s"].as_f64().unwrap() / 64e-6 - 1.0).abs() < 0.02);
    assert_eq!(v["consistent"], true);
    assert_eq!(v["per_shot"].as_array().unwrap().len(), 3);
    for s in v["per_shot"].as_array().unwrap() {
        // P2 reads the face at the same time, the gauges a few microseconds later
        let lag = s["lag_s"].as_f64().unwrap();
        assert!(
            (-20e-6..0.0).contains(&lag) && s["residual_rel"].as_f64().unwrap() < 0.05,
            "{s}"
        );
    }
    let saved = cal_dir.join("R1/2026-11-20.toml");
    assert!(saved.exists(), "{}", v["saved"]);
    let toml_text = std::fs::read_to_string(&saved).unwrap();
    assert!(toml_text.contains("sha256") && toml_text.contains("blastlab_version"));

    // a second calibration the same day keeps the first
    let (code, _, err) = blastlab(&args);
    assert_eq!(code, 0, "{err}");
    assert!(cal_dir.join("R1/2026-11-20-2.toml").exists());
    let (code, out, _) = blastlab(&[
        "calibration",
        "list",
        "--json",
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let l: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(l["calibrations"].as_array().unwrap().len(), 2);
    let (code, out, _) = blastlab(&[
        "calibration",
        "show",
        "R1",
        "--json",
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(s["shots"].as_array().unwrap().len(), 3);

    // filter a later shot: the newest calibration of rod R1 on or before its date is used
    let mut spec = ShotSpec::direct("LATER", 1.0e6, 99);
    spec.date = "2026-12-01T10:00:00+00:00".into();
    let (rec, truth) = shot(&spec);
    let src = dir.path().join("later.mcap");
    write_record(&rec, &src).unwrap();
    let out_path = dir.path().join("later-filtered.h5");
    let (code, out, err) = blastlab(&[
        "filter",
        src.to_str().unwrap(),
        out_path.to_str().unwrap(),
        "--json",
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(j["calibration_source"]
        .as_str()
        .unwrap()
        .ends_with("2026-11-20-2.toml"));
    let fr = &j["friedlander"];
    assert!((fr["peak_pa"].as_f64().unwrap() / truth.peak_pa - 1.0).abs() < 0.03);
    let r = read_record(&out_path).unwrap().record;
    let sigma = &r.channel("sigma_t").unwrap().samples;
    assert_eq!(r.channel("P1").unwrap().unit, "Pa");
    // the calibrated transmitted stress follows the applied pulse after the filtered rise
    let t_face = truth.rod_arrival_s;
    let pulse = blastlab::dsp::friedlander::Friedlander {
        peak_pa: truth.peak_pa,
        duration_s: truth.duration_s,
        decay: truth.decay,
    };
    let mut worst: f64 = 0.0;
    for (i, s) in sigma.iter().enumerate() {
        let t = r.time_of(i) - t_face;
        if t > 2.0 * 64e-6 && t < 0.6 * truth.duration_s {
            worst = worst.max(((*s as f64) - pulse.at(t)).abs() / truth.peak_pa);
        }
    }
    assert!(
        worst < 0.03,
        "transmitted stress off by {:.2}% of the peak",
        100.0 * worst
    );
    assert!(
        r.meta.get("filter.window_s").is_some() && r.meta.get("provenance.source_sha256").is_some()
    );

    // a shot before any calibration of the rod: no sigma_t, said plainly
    let mut spec = ShotSpec::direct("EARLY", 1.0e6, 98);
    spec.date = "2025-01-01T10:00:00+00:00".into();
    let (rec, _) = shot(&spec);
    let src = dir.path().join("early.csv");
    write_record(&rec, &src).unwrap();
    let out_path = dir.path().join("early-filtered.csv");
    let (code, out, _) = blastlab(&[
        "filter",
        src.to_str().unwrap(),
        out_path.to_str().unwrap(),
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("calibration none"), "{out}");
    assert!(read_record(&out_path)
        .unwrap()
        .record
        .channel("sigma_t")
        .is_none());
}

#[test]
fn calibrate_refuses_what_it_cannot_use() {
    let dir = tempfile::tempdir().unwrap();
    let (mut rec, _) = shot(&ShotSpec::direct("F1", 1.0e6, 3));
    rec.meta.set("kind", "foam");
    let p = dir.path().join("foam.h5");
    write_record(&rec, &p).unwrap();
    let (code, _, err) = blastlab(&["calibrate", p.to_str().unwrap(), "--rod", "R1"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("kind \"foam\"") && err.contains("foam.h5"),
        "{err}"
    );
    rec.meta.set("kind", "direct");
    write_record(&rec, &p).unwrap();
    let (code, _, err) = blastlab(&["calibrate", p.to_str().unwrap(), "--rod", "R7"]);
    assert_eq!(code, 2);
    assert!(err.contains("rod \"R1\""), "{err}");
    let (code, _, err) = blastlab(&[
        "filter",
        p.to_str().unwrap(),
        dir.path().join("o.h5").to_str().unwrap(),
        "--window",
        "-3us",
    ]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = blastlab(&[
        "filter",
        p.to_str().unwrap(),
        dir.path().join("o.h5").to_str().unwrap(),
        "--gauges",
        "SG9",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("SG9"), "{err}");
    rec.channels[0].sensitivity_pa_per_v = None;
    write_record(&rec, &p).unwrap();
    let (code, _, err) = blastlab(&[
        "filter",
        p.to_str().unwrap(),
        dir.path().join("o.h5").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("sensitivity_pa_per_v") && err.contains("P1"),
        "{err}"
    );
    assert!(!dir.path().join("o.h5").exists());
}

#[test]
fn the_real_exports_filter_and_report_the_bar_ring() {
    let ring = |file: &str, gauges: &str| -> f64 {
        let dir = tempfile::tempdir().unwrap();
        let src = fixture(&format!("external-daq/{file}"));
        let out = dir.path().join("f.h5");
        let (code, stdout, err) = blastlab(&[
            "filter",
            src.to_str().unwrap(),
            out.to_str().unwrap(),
            "--gauges",
            gauges,
            "--json",
        ]);
        assert_eq!(code, 0, "{file}: {err}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let f = v["ring_frequency_hz"].as_f64().unwrap();
        assert!((10e3..100e3).contains(&f), "{file}: {f}");
        let f = v["ring_strongest_hz"].as_f64().unwrap();
        assert!(v["ring_prominence"].as_f64().unwrap() >= 10.0, "{file}");
        assert_eq!(v["window_source"], "ring period from the spectrum");
        assert!(read_record(&out)
            .unwrap()
            .record
            .channel("SG_mean")
            .is_some());
        f
    };
    ring("CaMa_SHPB_003_Ti25_40b_Al12b_0_001.txt", "A1,A2");
    ring("SeeSst_SHPB_001_Ti25_30b_Al12b_0_001.txt", "A1,A2");
    // the incident and transmission bars of one set-up ring alike: an independent check.
    // Their strongest lines are compared (63.9 kHz on both, as a plain numpy periodogram of
    // each pair's mean shows): from the incident pulse's front (its slow foot, issue 48) the
    // incident bar also shows a clear line at 18.8 kHz, which the rod's rule (the lowest
    // clear line is the fundamental) takes as its ring
    let a = ring("SaLi_SHPB_010_Ti25_50b_Al12b_0_001.txt", "A1,A2");
    let b = ring("SaLi_SHPB_010_Ti25_50b_Al12b_0_001.txt", "A3,A4");
    assert!((a / b - 1.0).abs() < 0.01, "{a} vs {b}");
}

/// Issue 14: the factor's stated uncertainty covers what the shots' spread cannot see. On the
/// twin's three direct shots the spread is ~0.03% while the factors against P1 and P2 differ
/// by 0.6% (a wave passes P2 before the wall at 0.5 ms): each reference's factor must lie within its stated uncertainty of the twin's
/// rod factor (an input of the twin, not an output of the estimator), and a P2 whose stated
/// sensitivity is 3% high moves the P2 factor by 3% and its uncertainty past 1%.
#[test]
fn the_factors_uncertainty_covers_the_references_disagreement() {
    let files: Vec<String> = ["twin/D01.csv", "twin/D02.h5", "twin/D03.mcap"]
        .iter()
        .map(|f| fixture(f).to_str().unwrap().to_string())
        .collect();
    let truth = twin_truth("D01")["rod"]["factor_pa_per_v"]
        .as_f64()
        .unwrap();
    let cal = |files: &[String], reference: &str| {
        let mut args = vec!["calibrate"];
        args.extend(files.iter().map(|s| s.as_str()));
        args.extend(["--rod", "R1", "--reference", reference, "--json"]);
        blastlab_json(&args)
    };
    let mut factors = Vec::new();
    for reference in ["P2", "P1"] {
        let v = cal(&files, reference);
        let f = v["factor_pa_per_v"].as_f64().unwrap();
        let u = v["uncertainty_rel"].as_f64().unwrap();
        let spread = v["uncertainty"]["spread_rel"].as_f64().unwrap();
        assert!(u > 3.0 * spread, "{reference}: {u} vs spread {spread}");
        assert!(
            (f / truth - 1.0).abs() <= u,
            "{reference}: {f} vs {truth} +- {u}"
        );
        assert!(u < 0.01, "{reference}: {u}");
        factors.push(f);
        let other = v["other_reference"]["factor_pa_per_v"].as_f64().unwrap();
        let whole = v["uncertainty"]["references_rel"].as_f64().unwrap();
        assert!((whole - (other / f - 1.0).abs()).abs() < 1e-12);
    }
    // each reference's factor is the other's "other reference"
    assert!((factors[0] / factors[1] - 1.0).abs() > 1e-4);
    // a P2 stated 3% too sensitive: pascals 3% high, the factor against it 3% high
    let dir = tempfile::tempdir().unwrap();
    let mut skewed = Vec::new();
    for f in &files {
        let mut r = read_record(std::path::Path::new(f)).unwrap().record;
        let c = r.channels.iter_mut().find(|c| c.name == "P2").unwrap();
        c.sensitivity_pa_per_v = c.sensitivity_pa_per_v.map(|s| 1.03 * s);
        let p = dir.path().join(format!("{}.h5", r.shot_id()));
        write_record(&r, &p).unwrap();
        skewed.push(p.to_str().unwrap().to_string());
    }
    let v = cal(&skewed, "P2");
    let f = v["factor_pa_per_v"].as_f64().unwrap();
    assert!(
        (f / factors[0] - 1.03).abs() < 1e-3,
        "{f} vs {}",
        factors[0]
    );
    assert!(v["uncertainty_rel"].as_f64().unwrap() > 0.011, "{v}");
}

/// `calibrate D01.*` picking up the twin's `D01.truth.json` says the file is JSON, not a
/// shot record; `calibrate --save` writes where `reduce` reads
/// (`$BLASTLAB_CALIBRATION_DIR`).
#[test]
fn a_truth_file_is_named_json_and_save_honours_the_store_variable() {
    let truth = fixture("twin/D01.truth.json");
    let rec = fixture("twin/D01.csv");
    let (code, _, err) = blastlab(&[
        "calibrate",
        rec.to_str().unwrap(),
        truth.to_str().unwrap(),
        "--rod",
        "R1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("D01.truth.json") && err.contains("JSON file"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let store = dir.path().join("store");
    let (code, out, err) = common::blastlab_env(
        &["calibrate", rec.to_str().unwrap(), "--rod", "R1", "--save"],
        &[("BLASTLAB_CALIBRATION_DIR", store.to_str().unwrap())],
    );
    assert_eq!(code, 0, "{err}");
    assert!(store.join("R1/2026-11-16.toml").is_file(), "{out}");
}
