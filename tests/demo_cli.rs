//! `blastlab demo` on the bundled campaign: what it recovers, what it writes, and that the
//! same campaign gives the same bytes.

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
    let cal = &s["calibration"];
    let want = twin_truth("D01")["rod"]["factor_pa_per_v"]
        .as_f64()
        .unwrap();
    let got = cal["factor_pa_per_v"].as_f64().unwrap();
    assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want}");
    assert_eq!(cal["reference"], "P2");
    let p1 = cal["against_p1_factor_pa_per_v"].as_f64().unwrap();
    assert!((p1 / want - 1.0).abs() < 0.01, "P1: {p1} vs {want}");
    let shots = s["foam_shots"].as_array().unwrap();
    assert_eq!(shots.len(), 10);
    for r in shots {
        let id = r["id"].as_str().unwrap();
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
        let fv = r["fv"]["plateau_pa"].as_f64().unwrap();
        assert!((fv / p - 1.0).abs() < 0.03, "{id}: FV plateau {fv} vs {p}");
        // the RPPL's plateau is the crushing stress sigma_0 (below the measured one)
        let s0 = r["rppl"]["sigma0_pa"].as_f64().unwrap();
        assert!(p > s0, "{id}");
        for f in ["filtered", "trace", "plot"] {
            let path = out.join(r[f].as_str().unwrap());
            assert!(path.is_file(), "{id}: no {f}");
        }
        let svg = std::fs::read_to_string(out.join(r["plot"].as_str().unwrap())).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("finite volumes"),
            "{id}"
        );
    }
    let brackets = s["critical_length"].as_array().unwrap();
    let find = |m: &str| {
        brackets
            .iter()
            .find(|b| b["material"] == m && b["shots"].as_array().unwrap().len() == 3)
            .unwrap()
    };
    for (m, lo, hi) in [("cement-384", 0.200, 0.300), ("cement-480", 0.115, 0.178)] {
        let b = find(m);
        assert_eq!(b["consistent"], true, "{m}");
        assert!(
            (b["above_m"].as_f64().unwrap() - lo).abs() < 1e-6,
            "{m}: {b}"
        );
        assert!(
            (b["below_m"].as_f64().unwrap() - hi).abs() < 1e-6,
            "{m}: {b}"
        );
    }
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(md.contains("against P2") && md.contains("against P1") && md.contains("L_cr <"));
    for f in [
        "summary.md",
        "summary.json",
        "calibration.toml",
        "plots/D01.svg",
    ] {
        assert!(out.join(f).is_file(), "no {f}");
    }
    // the same campaign, the same bytes
    let again = dir.path().join("b");
    demo(&again);
    for f in [
        "summary.json",
        "summary.md",
        "calibration.toml",
        "traces/F384-L102.csv",
        "plots/F480-L76.svg",
        "filtered/F384-L300.h5",
    ] {
        let (x, y) = (
            std::fs::read(out.join(f)).unwrap(),
            std::fs::read(again.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs between runs");
    }
}

#[test]
fn demo_refuses_a_folder_without_a_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_refused(
        &[
            "demo",
            out.to_str().unwrap(),
            "--fixtures",
            dir.path().to_str().unwrap(),
        ],
        "index.json",
    );
    std::fs::write(
        dir.path().join("index.json"),
        "{\"records\": [{\"id\": \"X\"}]}",
    )
    .unwrap();
    assert_refused(
        &[
            "demo",
            out.to_str().unwrap(),
            "--fixtures",
            dir.path().to_str().unwrap(),
        ],
        "records[0]",
    );
    assert!(!out.exists());
}
