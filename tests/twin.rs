//! The digital twin and its bundled campaign (`fixtures/twin/`): regeneration, and what a
//! reduction of the records recovers against the truth the twin wrote.

mod common;
use blastlab::dsp::condition::{condition, ConditionOptions};
use blastlab::dsp::window::Window;
use blastlab::record::read_record;
use common::*;
use serde_json::Value;
use std::path::Path;

fn records() -> Vec<(String, String, String)> {
    let idx: Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("twin/index.json")).unwrap())
            .unwrap();
    idx["records"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            (
                r["id"].as_str().unwrap().to_string(),
                r["kind"].as_str().unwrap().to_string(),
                r["file"].as_str().unwrap().to_string(),
            )
        })
        .collect()
}

/// The checked-in campaign is exactly what `blastlab twin` writes from its scenario, and it
/// stays small.
#[test]
fn campaign_regenerates_byte_identically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("twin");
    let scenario = fixture("twin/campaign.toml");
    let (code, _, err) = blastlab(&["twin", scenario.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let mut kept = listing(&fixture("twin"));
    kept.retain(|n| n != "campaign.toml");
    assert_eq!(listing(&out), kept);
    let mut total = 0;
    for name in &kept {
        let a = std::fs::read(out.join(name)).unwrap();
        let b = std::fs::read(fixture(&format!("twin/{name}"))).unwrap();
        assert!(a == b, "{name} differs from its regeneration");
        total += b.len();
    }
    assert!(total < 10_000_000, "the campaign is {total} bytes");
    // the three layouts, direct, foam and quasi-static shots
    let recs = records();
    for ext in ["csv", "h5", "mcap"] {
        assert!(recs.iter().any(|r| r.2.ends_with(ext)), "no {ext} record");
    }
    for kind in ["direct", "foam", "quasistatic"] {
        assert!(recs.iter().any(|r| r.1 == kind), "no {kind} record");
    }
}

/// Calibrating the rod on the direct shots (against P2 as the seed does, and against P1 at
/// the rod's face) recovers the factor the twin's instruments imply within 1% and its ring
/// period within 2%.
#[test]
fn calibration_recovers_the_twins_rod() {
    for reference in ["P2", "P1"] {
        calibration_against(reference);
    }
}

/// `blastlab calibrate` on the campaign's direct shots, with `extra` arguments, as JSON.
fn calibrate_direct(extra: &[&str]) -> Value {
    let direct: Vec<String> = records()
        .into_iter()
        .filter(|r| r.1 == "direct")
        .map(|r| fixture(&format!("twin/{}", r.2)).display().to_string())
        .collect();
    assert_eq!(direct.len(), 3);
    let mut args = vec!["calibrate"];
    args.extend(direct.iter().map(|s| s.as_str()));
    args.extend(["--rod", "R1", "--json"]);
    args.extend_from_slice(extra);
    blastlab_json(&args)
}

fn calibration_against(reference: &str) {
    let cal = calibrate_direct(&["--reference", reference]);
    let t = twin_truth("D01");
    let want = t["rod"]["factor_pa_per_v"].as_f64().unwrap();
    let got = cal["factor_pa_per_v"].as_f64().unwrap();
    assert!(
        (got / want - 1.0).abs() < 0.01,
        "{reference}: factor {got} vs {want}"
    );
    let ring = t["rod"]["ring_period_s"].as_f64().unwrap();
    let found = cal["ring_period_s"].as_f64().unwrap();
    assert!((found / ring - 1.0).abs() < 0.02, "ring {found} vs {ring}");
    for s in cal["per_shot"].as_array().unwrap() {
        let f = s["factor_pa_per_v"].as_f64().unwrap();
        assert!((f / want - 1.0).abs() < 0.01, "{reference}: {s}");
    }
}

/// The transmitted stress of every foam shot, filtered over the rod's ring period and
/// calibrated with the factor the direct shots give against P2, follows the finite-volume history the twin put on the rod's face
/// within 3% of the plateau over the plateau (less half a filter window at its start and
/// one at its end, where the moving average spreads the plateau's edges).
#[test]
fn reduced_transmitted_stress_matches_the_fv_history() {
    let cal = calibrate_direct(&[]);
    let (factor, window) = (
        cal["factor_pa_per_v"].as_f64().unwrap(),
        cal["filter_window_s"].as_f64().unwrap(),
    );
    let mut checked = 0;
    for (id, kind, file) in records() {
        if kind != "foam" {
            continue;
        }
        let t = twin_truth(&id);
        let tr = &t["transmitted"];
        let rec = read_record(&fixture(&format!("twin/{file}")))
            .unwrap()
            .record;
        // filtered over the rod's ring period as the calibration measured it
        let opts = ConditionOptions {
            factor_pa_per_v: Some(factor),
            window: Window::Seconds(window),
            ..Default::default()
        };
        let c = condition(&rec, &opts).unwrap();
        let sigma = c.transmitted_pa.as_ref().unwrap();
        let plateau = tr["plateau_pa"].as_f64().unwrap();
        let win = floats(&tr["plateau_window_s"]);
        let h = &tr["history"];
        let (t0, dt) = (h["t0_s"].as_f64().unwrap(), h["dt_s"].as_f64().unwrap());
        let fv = floats(&h["pa"]);
        let w = c.window_s;
        let (lo, hi) = (win[0] + 0.5 * w, win[1] - w);
        assert!(hi - lo > 5.0 * w, "{id}: plateau too short to check");
        let (mut worst, mut at, mut bias, mut count) = (0.0f64, 0.0, 0.0, 0.0);
        let mut t_s = lo;
        while t_s < hi {
            let k = ((t_s - t0) / dt).round() as usize;
            let i = (c.trigger as f64 + t_s * c.fs).round() as usize;
            let off = (sigma[i] - fv[k]) / plateau;
            if off.abs() > worst {
                (worst, at) = (off.abs(), t_s);
            }
            bias += off;
            count += 1.0;
            t_s += dt;
        }
        eprintln!(
            "{id}: worst {:.2}% at {:.3} ms, mean {:+.2}%, window {:.2} us, plateau {:.3}..{:.3} ms",
            100.0 * worst,
            at * 1e3,
            100.0 * bias / count,
            w * 1e6,
            lo * 1e3,
            hi * 1e3
        );
        assert!(
            worst < 0.03,
            "{id}: off by {:.2}% of the plateau",
            100.0 * worst
        );
        checked += 1;
    }
    assert_eq!(checked, 10);
}

/// Sec 5.4.1: under one blast the long specimens transmit a rectangular pulse a little above
/// the crushing stress, the short ones enhance the stress beyond the applied peak, and the
/// twin's critical length lies between them; Sec 5.4.3: long specimens under three levels
/// transmit rectangular pulses of the same plateau whatever the level.
#[test]
fn long_specimens_transmit_rectangles_short_ones_enhance() {
    for (foam, long, mid, short, levels) in [
        (
            "384",
            "F384-L300",
            "F384-L200",
            "F384-L102",
            ["F384-L300", "F384-L230-mid", "F384-L165-low"],
        ),
        (
            "480",
            "F480-L178",
            "F480-L115",
            "F480-L76",
            ["F480-L178", "F480-L152-mid", "F480-L115-low"],
        ),
    ] {
        let (l, m, s) = (twin_truth(long), twin_truth(mid), twin_truth(short));
        let tr = |v: &Value, k: &str| v["transmitted"][k].as_f64().unwrap();
        let regime = |v: &Value| v["transmitted"]["regime"].as_str().unwrap().to_string();
        assert_eq!(regime(&l), "rectangular", "{foam}");
        assert!(tr(&l, "peak_over_plateau") < 1.15, "{foam}");
        assert_eq!(regime(&m), "enhanced", "{foam}");
        assert_eq!(m["transmitted"]["enhanced"], true, "{foam}");
        assert!(tr(&m, "peak_over_plateau") > 1.15, "{foam}");
        assert_eq!(regime(&s), "above_applied", "{foam}");
        assert!(
            tr(&s, "peak_pa") > s["applied"]["peak_pa"].as_f64().unwrap(),
            "{foam}"
        );
        let sigma_p0 = l["specimen"]["sigma_p0_pa"].as_f64().unwrap();
        for v in [&l, &m, &s] {
            let ratio = tr(v, "plateau_pa") / sigma_p0;
            assert!(
                (1.0..1.2).contains(&ratio),
                "{foam}: plateau {ratio} sigma_p0"
            );
        }
        // the same blast for the three lengths
        assert_eq!(l["applied"], s["applied"]);
        // the RPPL's critical length is below the long specimen
        let lcr = l["rppl"]["l_cr_m"].as_f64().unwrap();
        assert!(lcr < l["specimen"]["length_m"].as_f64().unwrap(), "{foam}");
        let plateaus: Vec<f64> = levels
            .iter()
            .map(|id| {
                let v = twin_truth(id);
                assert_eq!(regime(&v), "rectangular", "{id}");
                tr(&v, "plateau_pa")
            })
            .collect();
        let peaks: Vec<f64> = levels
            .iter()
            .map(|id| twin_truth(id)["applied"]["peak_pa"].as_f64().unwrap())
            .collect();
        assert!(peaks[0] > peaks[1] && peaks[1] > peaks[2], "{peaks:?}");
        for p in &plateaus {
            assert!((p / plateaus[0] - 1.0).abs() < 0.03, "{foam}: {plateaus:?}");
        }
    }
}

/// `blastlab material fit` on the quasi-static records gives back the envelope the twin
/// loaded them with (Eq 4.1, Table 5.1).
#[test]
fn quasi_static_records_give_back_their_envelope() {
    for id in ["QS384", "QS480"] {
        let t = twin_truth(id);
        let p = fixture(&format!("twin/{id}.csv"));
        let f = blastlab_json(&["material", "fit", p.to_str().unwrap(), "--json"]);
        for (key, tol) in [
            ("e_pa", 0.02),
            ("a", 0.02),
            ("alpha", 0.005),
            ("eps_p0", 0.02),
            ("sigma_p0_pa", 0.005),
        ] {
            let (got, want) = (
                f[key].as_f64().unwrap(),
                t["envelope"][key].as_f64().unwrap(),
            );
            assert!(
                (got / want - 1.0).abs() < tol,
                "{id} {key}: {got} vs {want}"
            );
        }
    }
}

/// A scenario of one direct shot under a Friedlander pulse.
const ONE_PULSE: &str = "[blasts.p]\npulse = \"friedlander:1.2MPa:6ms:1.0\"\n\
     [[shot]]\nid = \"P\"\nkind = \"direct\"\nblast = \"p\"\nseed = 5\nduration = \"8ms\"\n";

fn scenario(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// An analytic pulse: P2 sees the incident shock whose normal reflection has the pulse's
/// peak (Rankine-Hugoniot), then the reflected shock 45 mm / W_r after the face.
#[test]
fn analytic_pulse_has_the_incident_shock_of_its_reflection() {
    use blastlab::physics::exact::ideal_tube::{gas, shock_for_reflected};
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path(), "pulse.toml", ONE_PULSE);
    let out = dir.path().join("out");
    let (code, _, err) = blastlab(&["twin", &sc, out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let rec = read_record(&out.join("P.h5")).unwrap().record;
    let c = condition(&rec, &ConditionOptions::default()).unwrap();
    let air = gas("air").unwrap();
    let s = shock_for_reflected(air, 1e5, 293.15, 1.2e6).unwrap();
    let p2 = c.pressure("P2").unwrap();
    let inc = p2.arrival.unwrap().index;
    let refl = p2.reflected.unwrap().index;
    // the incident level, once the transducer's ring has died (40 us after the shock)
    let mid = (inc + 0.6 * (refl - inc)) as usize;
    let level = p2.pa[mid];
    // decaying with the pulse's Friedlander shape from the incident shock on
    let x = (mid as f64 - inc) / c.fs / 6e-3;
    let want = (s.p2_pa - 1e5) * (1.0 - x) * (-x).exp();
    assert!((level / want - 1.0).abs() < 0.03, "{level} vs {want}");
    // the reflected shock reaches P2 45 mm / W_r after the face
    let p1 = c.pressure("P1").unwrap().arrival.unwrap().index;
    let delay = (refl - p1) / c.fs;
    let w = 0.045 / s.reflected_speed_m_s(air);
    assert!((delay / w - 1.0).abs() < 0.03, "{delay} vs {w}");
}

/// A converter range too small for the gauges clips them, and the truth says how often.
#[test]
fn clipping_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(
        dir.path(),
        "clip.toml",
        "[instruments]\nadc_range_v = 1.0\n[blasts.p]\npulse = \"friedlander:1.2MPa:6ms:1.0\"\n\
         [[shot]]\nid = \"C\"\nkind = \"direct\"\nblast = \"p\"\nseed = 5\nduration = \"8ms\"\n",
    );
    let out = dir.path().join("out");
    let (code, _, err) = blastlab(&["twin", &sc, out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let t: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("C.truth.json")).unwrap()).unwrap();
    let rec = read_record(&out.join("C.h5")).unwrap().record;
    for ch in &rec.channels {
        let clipped = t["clipped_samples"][&ch.name].as_u64().unwrap();
        let top = ch.samples.iter().filter(|v| v.abs() >= 0.9999).count() as u64;
        // the 1.2 MPa face drives the gauges to ~2 V and the transducers to ~3 V
        assert!(clipped > 100, "{}: {clipped}", ch.name);
        assert_eq!(clipped, top, "{}", ch.name);
    }
}

/// Bad scenarios exit 2 naming the file and what is wrong, and write nothing.
#[test]
fn bad_scenarios_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap().to_string();
    let cases = [
        ("unknown.toml", "[blasts.a]\npulse = \"step:1MPa\"\nfoo = 1\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\n", "foo"),
        ("noblast.toml", "[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"b\"\nseed=1\n", "no [blasts.b]"),
        ("layout.toml", "[blasts.a]\npulse = \"step:1MPa\"\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\nlayout=\"xls\"\n", "layout"),
        ("nomat.toml", "[blasts.a]\npulse = \"step:1MPa\"\n[[shot]]\nid=\"X\"\nkind=\"foam\"\nblast=\"a\"\nseed=1\nlength=\"100mm\"\n", "material"),
        ("both.toml", "[blasts.a]\npulse = \"step:1MPa\"\ntube = { driver = \"helium:10bar:0.3m\", driven = \"air:1bar:3m\" }\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\n", "either"),
        ("twice.toml", "[blasts.a]\npulse = \"step:1MPa\"\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=2\n", "twice"),
        ("empty.toml", "", "nothing to make"),
        ("units.toml", "[blasts.a]\npulse = \"step:1MPa\"\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\nduration=\"16kg\"\n", "16kg"),
        // the second shot fails after the first is made: nothing may be written
        ("late.toml", "[blasts.a]\npulse = \"step:1MPa\"\n[[shot]]\nid=\"X\"\nkind=\"direct\"\nblast=\"a\"\nseed=1\n[[shot]]\nid=\"Y\"\nkind=\"foam\"\nblast=\"a\"\nseed=2\nmaterial=\"al-foam-150\"\nlength=\"100mm\"\n", "envelope"),
    ];
    for (name, text, word) in cases {
        let sc = scenario(dir.path(), name, text);
        assert_refused(&["twin", &sc, &o], word);
        let (_, _, err) = blastlab(&["twin", &sc, &o]);
        assert!(err.contains(name), "{name}: {err}");
        assert!(!out.exists(), "{name}: output written");
    }
    assert_refused(&["twin", "/nonexistent/s.toml", &o], "cannot read");
}

/// `blastlab filter --window calibration` filters a foam shot over the window stored with the
/// rod's calibration (saved from the campaign's direct shots); without a calibration it is
/// refused.
#[test]
fn filter_takes_the_calibrations_window() {
    let dir = tempfile::tempdir().unwrap();
    let cdir = dir.path().join("cal");
    let cal = calibrate_direct(&["--save", "--calibration-dir", cdir.to_str().unwrap()]);
    let window = cal["filter_window_s"].as_f64().unwrap();
    let shot = fixture("twin/F480-L76.h5");
    let dest = dir.path().join("f.h5");
    let v = blastlab_json(&[
        "filter",
        shot.to_str().unwrap(),
        dest.to_str().unwrap(),
        "--window",
        "calibration",
        "--calibration-dir",
        cdir.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["window_s"].as_f64().unwrap(), window);
    assert!(v["calibration_source"].as_str().unwrap().contains("R1"));
    let empty = dir.path().join("none");
    assert_refused(
        &[
            "filter",
            shot.to_str().unwrap(),
            dir.path().join("g.h5").to_str().unwrap(),
            "--window",
            "calibration",
            "--calibration-dir",
            empty.to_str().unwrap(),
        ],
        "--window calibration",
    );
}

/// The truth files are one type, written and read alike: every shot's truth reads as
/// `twin::truth::Truth` and writes back to the same bytes (foam and direct shots).
#[test]
fn truth_files_round_trip_through_their_type() {
    let mut n = 0;
    for (id, kind, _) in records() {
        if kind != "foam" && kind != "direct" {
            continue;
        }
        let path = fixture(&format!("twin/{id}.truth.json"));
        let text = std::fs::read_to_string(&path).unwrap();
        let t: blastlab::twin::truth::Truth = serde_json::from_str(&text).unwrap();
        assert_eq!(t.shot_id, id);
        assert_eq!(t.transmitted.is_some(), kind == "foam", "{id}");
        let back = serde_json::to_string_pretty(&t).unwrap() + "\n";
        assert!(
            back == text,
            "{id}: the truth does not write back to its bytes"
        );
        n += 1;
    }
    assert_eq!(n, 13);
}

/// A twin blast given as a threat (`pulse = "threat:..."`) is the threat's reflected pulse on
/// the face: the reduction of its record, which knows nothing of the threat, finds the
/// threat's reflected peak and impulse (measured 1.009 and 0.999 of them).
#[test]
fn a_threat_blast_reduces_to_the_threats_reflected_pulse() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(
        dir.path(),
        "threat.toml",
        "[blasts.p]\npulse = \"threat:5kg-C4@3m\"\n\
         [[shot]]\nid = \"T\"\nkind = \"direct\"\nblast = \"p\"\nseed = 5\nduration = \"8ms\"\n",
    );
    let out = dir.path().join("out");
    let (code, _, err) = blastlab(&["twin", &sc, out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let truth: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("T.truth.json")).unwrap()).unwrap();
    let factor = truth["rod"]["factor_pa_per_v"]
        .as_f64()
        .unwrap()
        .to_string();
    let rec = out.join("T.h5");
    let v = blastlab_json(&[
        "reduce",
        rec.to_str().unwrap(),
        "--factor",
        &factor,
        "--models",
        "none",
        "--threat",
        "5kg-C4@3m",
        "--json",
    ]);
    let (p, i) = (
        v["threat"]["peak_ratio"].as_f64().unwrap(),
        v["threat"]["impulse_ratio"].as_f64().unwrap(),
    );
    // the peak past the transducer's ring, read from a 625 kHz record: 2%; the impulse 1%
    assert!((p - 1.0).abs() < 0.02, "peak ratio {p}");
    assert!((i - 1.0).abs() < 0.01, "impulse ratio {i}");
}

/// A twin that cannot make its output folder says so, and keeps the file system's error
/// itself as the cause (a caller asks its kind), exit code 1: the machine's failure, not the
/// scenario's.
#[test]
fn a_folder_the_twin_cannot_make_keeps_its_cause() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scenario(dir.path(), "pulse.toml", ONE_PULSE);
    // the folder would go under a file
    let file = dir.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("out");
    let e = blastlab::twin::run(Path::new(&sc), &out).unwrap_err();
    assert!(
        matches!(e, blastlab::twin::ScenarioError::Write { .. }),
        "{e:?}"
    );
    let cause = std::error::Error::source(&e).expect("a source");
    let io = cause
        .downcast_ref::<std::io::Error>()
        .expect("the io::Error itself");
    assert_eq!(io.kind(), std::io::ErrorKind::NotADirectory, "{io}");
    assert_eq!(
        e.to_string(),
        format!("{}: cannot write: {io}", out.display())
    );
    let (code, _, err) = blastlab(&["twin", &sc, out.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains(&format!("{}: cannot write: ", out.display())),
        "{err}"
    );
}

/// A scenario refused for what a lower layer found keeps that layer's error as its source
/// (the fault's parse error, the file system's), with the message the command prints.
#[test]
fn a_refused_scenario_keeps_the_lower_error() {
    use blastlab::twin::faults::{FaultProblem, FaultSpecError};
    let dir = tempfile::tempdir().unwrap();
    let bad_fault = format!("{ONE_PULSE}faults = [\"dead:SG9\"]\n");
    let sc = scenario(dir.path(), "fault.toml", &bad_fault);
    let e = blastlab::twin::run(Path::new(&sc), &dir.path().join("o1")).unwrap_err();
    let cause = std::error::Error::source(&e).expect("a source");
    let f = cause
        .downcast_ref::<FaultSpecError>()
        .expect("the fault's own error");
    assert_eq!(
        f.problem,
        FaultProblem::UnknownChannel("SG9".into()),
        "{f:?}"
    );
    assert_eq!(e.to_string(), format!("{sc}: [[shot]] P: faults: {f}"));
    let missing = dir.path().join("nosuch.toml");
    let e = blastlab::twin::run(&missing, &dir.path().join("o2")).unwrap_err();
    let io = std::error::Error::source(&e)
        .and_then(|c| c.downcast_ref::<std::io::Error>())
        .expect("the io::Error itself");
    assert_eq!(io.kind(), std::io::ErrorKind::NotFound, "{io}");
    let o3 = dir.path().join("o3");
    let (code, _, err) = blastlab(&["twin", missing.to_str().unwrap(), o3.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(&format!("{}: cannot read: {io}", missing.display())),
        "{err}"
    );
}
