//! `blastlab demo` (= `campaign fixtures/twin --out DIR`) on the bundled campaign: what it
//! recovers, what it writes, and that the same campaign gives the same bytes.

mod common;
use common::*;
use serde_json::Value;

fn demo(out: &std::path::Path) -> Value {
    let fx = fixture("twin");
    blastlab_json(&[
        "demo",
        out.to_str().unwrap(),
        "--fixtures",
        fx.to_str().unwrap(),
        "--json",
    ])
}

/// The demo recovers the twin's rod, the plateaus and regimes of every foam shot, brackets
/// each foam's critical length between the mid and long specimens, and its finite-volume
/// model (driven by the measured P1) follows the measured plateau.
#[test]
fn demo_recovers_the_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a");
    let s = demo(&out);
    let rod = &s["rods"][0];
    let want = twin_truth("D01")["rod"]["factor_pa_per_v"]
        .as_f64()
        .unwrap();
    let got = rod["fit"]["combined"]["factor_pa_per_v"].as_f64().unwrap();
    assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
    assert_eq!(rod["fit"]["reference"], "P2");
    let p1 = rod["against_p1_factor_pa_per_v"].as_f64().unwrap();
    assert!((p1 / want - 1.0).abs() < 0.01, "P1: {p1} vs {want}");
    let shots: Vec<&Value> = s["shots"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["kind"] == "foam")
        .collect();
    assert_eq!(shots.len(), 10);
    for r in shots {
        let id = r["shot_id"].as_str().unwrap();
        let t = twin_truth(id);
        assert_eq!(
            r["transmitted"]["regime"], t["transmitted"]["regime"],
            "{id}"
        );
        let (p, tp) = (
            r["transmitted"]["plateau_pa"].as_f64().unwrap(),
            t["transmitted"]["plateau_pa"].as_f64().unwrap(),
        );
        assert!((p / tp - 1.0).abs() < 0.03, "{id}: plateau {p} vs {tp}");
        let fv = r["models"]["fv"]["figures"]["plateau_pa"].as_f64().unwrap();
        assert!((fv / p - 1.0).abs() < 0.03, "{id}: FV plateau {fv} vs {p}");
        assert_eq!(r["models"]["fv"]["sweep"].as_array().unwrap().len(), 4);
        // the RPPL's plateau is the crushing stress sigma_0 (below the measured one)
        let s0 = r["models"]["rppl"]["sigma0_pa"].as_f64().unwrap();
        assert!(p > s0, "{id}");
        for f in ["filtered.h5", "trace.csv", "plot.svg", "reduction.json"] {
            assert!(out.join(id).join(f).is_file(), "{id}: no {f}");
        }
        let svg = std::fs::read_to_string(out.join(id).join("plot.svg")).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("finite volumes"),
            "{id}"
        );
    }
    let groups = s["groups"].as_array().unwrap();
    let find = |m: &str| {
        groups
            .iter()
            .find(|b| b["material"] == m && b["shots"].as_array().unwrap().len() == 3)
            .unwrap()
    };
    for (m, lo, hi) in [("cement-384", 0.200, 0.300), ("cement-480", 0.115, 0.178)] {
        let b = find(m);
        assert_eq!(b["l_cr"]["consistent"], true, "{m}");
        let got = floats(&b["l_cr_bracket_m"]);
        assert!(
            (got[0] - lo).abs() < 1e-6 && (got[1] - hi).abs() < 1e-6,
            "{m}: {b}"
        );
        // the finite volumes' L_cr on the group's blast lies inside the measured bracket
        let fv = b["model_l_cr_m"]["fv"].as_f64().unwrap();
        assert!(lo < fv && fv < hi, "{m}: FV L_cr {fv}");
    }
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("against P2") && md.contains("against P1") && md.contains("L_cr <"));
    for f in [
        "summary.md",
        "summary.json",
        "calibration/R1.toml",
        "D01/plot.svg",
        "report/index.html",
        "report/F384-L200.html",
    ] {
        assert!(out.join(f).is_file(), "no {f}");
    }
    assert!(md.contains("[report/index.html](report/index.html)"));
    // the same campaign, the same bytes; a rerun onto the same folder leaves no stale file
    let again = dir.path().join("b");
    demo(&again);
    for f in [
        "summary.json",
        "summary.md",
        "calibration/R1.toml",
        "F384-L102/trace.csv",
        "F480-L76/plot.svg",
        "F384-L300/filtered.h5",
        "report/index.html",
        "report/F480-L76.html",
    ] {
        let (x, y) = (
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(again.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between runs");
    }
    // a file the user put in is not deleted without --force (issue 31 case 8); with it, a
    // rerun leaves no stale file
    std::fs::write(out.join("stale.txt"), "old").unwrap();
    let fx = fixture("twin");
    let args = [
        "demo",
        out.to_str().unwrap(),
        "--fixtures",
        fx.to_str().unwrap(),
    ];
    let (code, _, err) = blastlab(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("stale.txt"), "{err}");
    assert!(out.join("stale.txt").exists());
    let (code, _, err) = blastlab(&[&args[..], &["--force"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(!out.join("stale.txt").exists());
}

#[test]
fn demo_refuses_a_folder_without_records() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    std::fs::write(empty.join("notes.md"), "# not a record").unwrap();
    assert_refused(
        &[
            "demo",
            out.to_str().unwrap(),
            "--fixtures",
            empty.to_str().unwrap(),
        ],
        "no shot records found",
    );
    assert!(!out.exists());
}
