//! `blastlab shpb` as a user runs it (issue 50): the foam bar shot that
//! `tests/python/bar_shot.py` wrote (a massless Eq 4.1 specimen between the AL20 bars,
//! integrated in Python: no blastlab code made it), its curve against the law it was made
//! with, its fitted law used by `model fv`, and what is refused.

mod common;
use common::{assert_refused, blastlab, blastlab_json, fixture, floats};

const SHOT: &str = "shpb/al-foam-351.csv";

/// Eq 4.1 with the seed's Fig 4.1 constants (E 90 MPa, A 0.0294, alpha 1.5, eps_p0 0.024),
/// written here from the seed.
fn fig_4_1(eps: f64) -> f64 {
    eq_4_1([9e7, 0.0294, 1.5, 0.024], eps)
}

/// Eq 4.1 of constants `[E, A, alpha, eps_p0]`.
fn eq_4_1([e, a, alpha, p0]: [f64; 4], eps: f64) -> f64 {
    if eps <= p0 {
        e * eps
    } else {
        e * p0 - a * e * (1.0f64 - p0).powf(-alpha) + a * e * (1.0 - eps).powf(-alpha)
    }
}

fn reduce_json(extra: &[&str]) -> serde_json::Value {
    let shot = fixture(SHOT);
    let mut args = vec![
        "shpb",
        shot.to_str().unwrap(),
        "--bar",
        "AL20",
        "--specimen",
        "10mm:15mm",
        "--json",
    ];
    args.extend_from_slice(extra);
    blastlab_json(&args)
}

/// The reduced curve lies on the law the shot was made with, within 3% over the plateau
/// (strains 0.05 to the largest, loading: the massless specimen is in equilibrium, so what
/// is left is the gauges' 2 uV of noise on a 24 ue transmitted wave), and the fit gives the
/// law's constants back within 2%.
#[test]
fn the_foam_shot_gives_back_its_law() {
    let v = reduce_json(&[]);
    let strain = floats(&v["strain"]);
    let stress = floats(&v["stress_pa"]);
    let top = v["peak_strain"].as_f64().unwrap();
    assert!(top > 0.5, "{top}");
    let mut checked = 0;
    let mut last = 0.0;
    for (e, s) in strain.iter().zip(&stress) {
        if *e > 0.05 && *e > last && *e < top {
            let want = fig_4_1(*e);
            assert!((s / want - 1.0).abs() < 0.03, "eps {e}: {s} vs {want}");
            checked += 1;
        }
        last = last.max(*e);
    }
    assert!(checked > 150, "{checked}");
    let fit = &v["foam"]["fit"]["envelope"];
    for (key, want) in [
        ("e_pa", 9e7),
        ("a", 0.0294),
        ("alpha", 1.5),
        ("eps_p0", 0.024),
    ] {
        let got = fit[key].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 0.02, "{key}: {got} vs {want}");
    }
    // the massless specimen is balanced from its first 20 us on
    assert!(v["balance"]["share_within"].as_f64().unwrap() > 0.95);
    assert!(v["balance"]["from_s"].as_f64().unwrap() < 25e-6);
    // the rate 2 c0 (eps_i - eps_t) / L0 of a 2.2e-3 incident strain, less the specimen's share
    let rate = v["peak_strain_rate_per_s"].as_f64().unwrap();
    let c0 = (71.7e9f64 / 2810.0).sqrt();
    assert!(
        rate < 2.0 * c0 * 2.2e-3 / 0.01 && rate > 0.95 * 2.0 * c0 * 2.2e-3 / 0.01,
        "{rate}"
    );
    for key in [
        "t_s",
        "true_strain",
        "true_stress_pa",
        "strain_rate_per_s",
        "warnings",
    ] {
        assert!(v[key].is_array(), "{key}");
    }
    for key in ["incident", "reflected", "transmitted"] {
        assert_eq!(v["waves"][key].as_array().unwrap().len(), strain.len());
    }
    assert_eq!(v["method"], "one-wave");
    // the dispersion correction changes a 20 us rise in 20 mm bars by little: the plateau
    // stays on the law
    let d = reduce_json(&["--dispersion", "pochhammer-chree"]);
    assert_eq!(d["dispersion"], "pochhammer-chree");
    let (ds, dst) = (floats(&d["strain"]), floats(&d["stress_pa"]));
    let j = ds.iter().position(|e| *e > 0.3).unwrap();
    assert!((dst[j] / fig_4_1(ds[j]) - 1.0).abs() < 0.03);
}

/// The fitted law, written as a material file, is what `model fv --material PATH` takes,
/// and it answers as the library's al-foam-351 (the same law) within 0.5% of the peak.
#[test]
fn the_fitted_law_runs_in_the_finite_volumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bar-out");
    let shot = fixture(SHOT);
    let (code, text, err) = blastlab(&[
        "shpb",
        shot.to_str().unwrap(),
        "--bar",
        "AL20",
        "--specimen",
        "10mm:15mm",
        "--density",
        "351kg/m3",
        "--eps-d",
        "0.818",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("Eq 4.1: E 8.9"), "{text}");
    let m = out.join("material.toml");
    assert!(out.join("curve.csv").is_file() && out.join("bar-shot.json").is_file());
    let run = |material: &str| {
        let v = blastlab_json(&[
            "model",
            "fv",
            "--material",
            material,
            "--length",
            "100mm",
            "--cells",
            "100",
            "--load",
            "friedlander:2MPa:6ms:1.5",
            "--t-end",
            "8ms",
            "--json",
        ]);
        floats(&v["transmitted_pa"]).into_iter().fold(0.0, f64::max)
    };
    let fitted = run(m.to_str().unwrap());
    let library = run("al-foam-351");
    assert!((fitted / library - 1.0).abs() < 0.005, "{fitted} {library}");
    // the page: the five charts and the fit
    let rep = dir.path().join("rep");
    let (code, _, err) = blastlab(&[
        "shpb",
        shot.to_str().unwrap(),
        "--bar",
        "AL20",
        "--specimen",
        "10mm:15mm",
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let page = std::fs::read_to_string(rep.join("al-foam-351.html")).unwrap();
    assert_eq!(page.matches("<svg").count(), 5);
    assert!(page.contains("Eq 4.1 fit") && page.contains("No warnings."));
    // without the density there is no material file, and the text says why
    let (code, text, _) = blastlab(&[
        "shpb",
        shot.to_str().unwrap(),
        "--bar",
        "AL20",
        "--specimen",
        "10mm:15mm",
    ]);
    assert_eq!(code, 0);
    assert!(
        text.contains("material: none: the specimen's density is not known"),
        "{text}"
    );
}

/// The committed shot is what the Python writer writes (so the fixture's provenance holds).
#[test]
fn the_fixture_is_the_python_writers() {
    let Some(py) = common::python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("shot.csv");
    let st = std::process::Command::new(py)
        .arg(common::root().join("tests/python/bar_shot.py"))
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    assert_eq!(
        std::fs::read(&out).unwrap(),
        std::fs::read(fixture(SHOT)).unwrap()
    );
}

/// What is refused, with exit 2 and the words that say why.
#[test]
fn bad_bar_shots_are_refused() {
    let shot = fixture(SHOT);
    let s = shot.to_str().unwrap();
    // the channels swapped: the "transmitted" pulse comes before the incident one
    assert_refused(
        &[
            "shpb",
            s,
            "--bar",
            "AL20",
            "--specimen",
            "10mm:15mm",
            "--incident",
            "transmitted",
            "--transmitted",
            "incident",
        ],
        "do not time like an incident and a transmitted bar",
    );
    assert_refused(&["shpb", s, "--bar", "AL20"], "give --specimen");
    // an alignment bound past the pulses' curve (1e30 s searched over 1e37 shifts and
    // overflowed the search's allocation: issue 49's probe of the Python package)
    assert_refused(
        &[
            "shpb",
            s,
            "--bar",
            "AL20",
            "--specimen",
            "10mm:15mm",
            "--align-bound",
            "1e30s",
        ],
        "a time within the pulses' curve",
    );
    assert_refused(
        &["shpb", s, "--bar", "no-such-bar", "--specimen", "1cm:1cm"],
        "no bar \"no-such-bar\"",
    );
    assert_refused(
        &["shpb", s, "--bar", "AL20", "--specimen", "1cm"],
        "LENGTH:DIAMETER",
    );
    assert_refused(
        &[
            "shpb",
            s,
            "--bar",
            "AL20",
            "--specimen",
            "1cm:1cm",
            "--incident",
            "P9",
        ],
        "no channel \"P9\"",
    );
    assert_refused(
        &[
            "shpb",
            s,
            "--bar",
            "AL20",
            "--specimen",
            "1cm:1cm",
            "--method",
            "four-wave",
        ],
        "one-wave",
    );
    // a bar whose incident gauge is 0.1 m from the specimen: the 290 us pulse meets its
    // reflection after 40 us
    let dir = tempfile::tempdir().unwrap();
    let short = dir.path().join("short.toml");
    let text = std::fs::read_to_string(common::root().join("data/bars/AL20.toml"))
        .unwrap()
        .replace("gauge_to_specimen_m = 1.0", "gauge_to_specimen_m = 0.1");
    std::fs::write(&short, text).unwrap();
    let (code, _, err) = blastlab(&[
        "shpb",
        s,
        "--bar",
        short.to_str().unwrap(),
        "--specimen",
        "10mm:15mm",
    ]);
    // the record was shot with the gauge at 1.0 m: described at 0.1 m, the transmitted wave
    // comes far too late for this bar, and that is what is said first
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("gauge distances"), "{err}");
    // a strain channel in Pa is no gauge
    let csv = dir.path().join("pa.csv");
    let body = std::fs::read_to_string(&shot)
        .unwrap()
        .replacen("s,V,V", "s,Pa,V", 1);
    std::fs::write(&csv, body).unwrap();
    assert_refused(
        &[
            "shpb",
            csv.to_str().unwrap(),
            "--bar",
            "AL20",
            "--specimen",
            "10mm:15mm",
        ],
        "a bar's gauge channel is in volts",
    );
}

/// A campaign folder with a bar shot (its bar and specimen in its metadata): the shot is
/// reduced with the bar's analysis, not passed over, and its fitted law stands beside the
/// library's for the material it names, within 2% (the shot was made from that law).
#[test]
fn a_campaign_reduces_its_bar_shots() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("shots");
    std::fs::create_dir(&folder).unwrap();
    let shot = fixture(SHOT);
    let rec = folder.join("B351.h5");
    let (code, _, err) = blastlab(&[
        "import",
        shot.to_str().unwrap(),
        rec.to_str().unwrap(),
        "--set",
        "bar=AL20",
        "--set",
        "specimen.length_mm=10",
        "--set",
        "specimen.diameter_mm=15",
        "--set",
        "specimen.material=al-foam-351",
    ]);
    assert_eq!(code, 0, "{err}");
    let rep = dir.path().join("rep");
    let v = blastlab_json(&[
        "campaign",
        folder.to_str().unwrap(),
        "--models",
        "none",
        "--json",
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert_eq!(
        v["skipped"].as_array().unwrap().len(),
        0,
        "{}",
        v["skipped"]
    );
    let rows = v["bar_shots"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    let (fit, lib) = (&rows[0]["fitted"], &rows[0]["library"]);
    for key in ["e_pa", "a", "alpha", "eps_p0"] {
        let (f, l) = (fit[key].as_f64().unwrap(), lib[key].as_f64().unwrap());
        assert!((f / l - 1.0).abs() < 0.02, "{key}: {f} vs {l}");
    }
    let page = std::fs::read_to_string(rep.join("index.html")).unwrap();
    assert!(page.contains("Split-Hopkinson bar shots") && page.contains("al-foam-351"));
    // a bar shot whose bar is unknown is listed with the reason, not as "not a blast shot"
    let bad = folder.join("B352.h5");
    let (code, _, err) = blastlab(&[
        "import",
        shot.to_str().unwrap(),
        bad.to_str().unwrap(),
        "--set",
        "bar=NOPE",
        "--set",
        "shot_id=B352",
        "--set",
        "specimen.length_mm=10",
        "--set",
        "specimen.diameter_mm=15",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = blastlab_json(&[
        "campaign",
        folder.to_str().unwrap(),
        "--models",
        "none",
        "--json",
    ]);
    let skipped = v["skipped"].to_string();
    assert!(
        skipped.contains("a bar shot on bar NOPE") && skipped.contains("no bar"),
        "{skipped}"
    );
}

/// A twin scenario's `[[bar_shot]]` (issue 50): `blastlab twin` writes the record and its
/// truth; `shpb` reads the specimen from the record's metadata and its one-wave curve (a
/// 4 mm specimen at 10 m/s, in equilibrium) lies within 3% of the law the truth names over
/// the plateau, its peak within 2% of the truth's back face (the finite volumes' own, which
/// share nothing with shpb's wave relations); a campaign of the folder gives the shot its
/// own page (waves, balance, curves), linked from the campaign's table of bar shots, and no
/// empty rod tables. A bad quantity is refused naming the table and the key.
#[test]
fn a_scenario_s_bar_shot_reduces_to_its_law_and_has_its_page_in_a_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let table = |speed: &str| {
        format!(
            "[[bar_shot]]\nid = \"TB4\"\nbar = \"AL20\"\nmaterial = \"al-foam-351\"\nlength = \"4mm\"\ndiameter = \"15mm\"\nstriker_speed = \"{speed}\"\nnoise_v = 2e-6\nseed = 7\n"
        )
    };
    std::fs::write(p("bars.toml"), table("10m/s")).unwrap();
    let (code, _, err) = blastlab(&["twin", &p("bars.toml"), &p("shots")]);
    assert_eq!(code, 0, "{err}");
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p("shots/TB4.truth.json")).unwrap()).unwrap();
    let env = &truth["envelope"];
    let c = ["e_pa", "a", "alpha", "eps_p0"].map(|k| env[k].as_f64().unwrap());
    let j = blastlab_json(&["shpb", &p("shots/TB4.h5"), "--bar", "AL20", "--json"]);
    let (strain, stress) = (floats(&j["strain"]), floats(&j["stress_pa"]));
    let peak_strain = j["peak_strain"].as_f64().unwrap();
    let (mut worst, mut n, mut last) = (0.0f64, 0, 0.0);
    for (e, s) in strain.iter().zip(&stress) {
        if *e > 0.05 && *e > last && *e < 0.98 * peak_strain {
            worst = worst.max((s / eq_4_1(c, *e) - 1.0).abs());
            n += 1;
        }
        last = last.max(*e);
    }
    assert!(n > 100 && worst < 0.03, "{n} points, worst {worst}");
    let back = floats(&truth["faces"]["back_pa"])
        .into_iter()
        .fold(0.0, f64::max);
    let peak = j["peak_stress_pa"].as_f64().unwrap();
    assert!((peak / back - 1.0).abs() < 0.02, "{peak} against {back}");

    let (code, _, err) = blastlab(&[
        "campaign",
        &p("shots"),
        "--out",
        &p("c"),
        "--report",
        &p("r"),
    ]);
    assert_eq!(code, 0, "{err}");
    // the --out folder's report holds the page too (its table links to it)
    assert_eq!(
        std::fs::read_to_string(p("c/report/TB4.html")).unwrap(),
        std::fs::read_to_string(p("r/TB4.html")).unwrap()
    );
    let page = std::fs::read_to_string(p("r/TB4.html")).unwrap();
    assert!(page.contains("Bar shot TB4") && page.contains("href=\"index.html\""));
    assert_eq!(
        page.matches("<svg").count(),
        5,
        "the three waves, balance, curve, rate"
    );
    let index = std::fs::read_to_string(p("r/index.html")).unwrap();
    assert!(index.contains("href=\"TB4.html\""));
    assert!(!index.contains("Rod calibration") && !index.contains("<h2>Shots"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p("c/summary.json")).unwrap()).unwrap();
    let row = &summary["bar_shots"][0];
    assert_eq!(row["shot_id"], "TB4");
    assert_eq!(row["material"], "al-foam-351");
    assert!(
        row["fitted"].is_object() && row.get("reduced").is_none(),
        "{row}"
    );
    let md = std::fs::read_to_string(p("c/summary.md")).unwrap();
    assert!(
        !md.contains("Calibration:") && md.contains("| TB4 |"),
        "{md}"
    );

    std::fs::write(p("bad.toml"), table("10bar")).unwrap();
    let (code, _, err) = blastlab(&["twin", &p("bad.toml"), &p("bad")]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("[[bar_shot]] TB4") && err.contains("striker_speed"),
        "{err}"
    );
    assert!(!dir.path().join("bad").exists());
}
