//! `blastlab threat`, the `threat:` load spec and `design --threat` end to end: the figures
//! against an independent Python implementation of the published fits
//! (tests/python/kb_blast.py), and every bad threat refused with exit 2.

mod common;
use common::*;
use std::process::Command;

#[test]
fn threat_figures_match_an_independent_implementation() {
    let Some(py) = python() else { return };
    for (spec, burst, w, r, fp, fi) in [
        ("100kg@20m", "surface", 100.0, 20.0, 1.0, 1.0),
        ("5kg-C4@3m", "surface", 5.0, 3.0, 1.37, 1.19),
        ("5kg-C4@3m", "free-air", 5.0, 3.0, 1.37, 1.19),
        ("1000kg-CompB@150m", "free-air", 1000.0, 150.0, 1.11, 0.98),
        ("0.5kg@0.2m", "surface", 0.5, 0.2, 1.0, 1.0),
        ("220lb@50ft", "surface", 99.79032140, 15.24, 1.0, 1.0),
    ] {
        let v = blastlab_json(&["threat", spec, "--burst", burst, "--json"]);
        let out = Command::new(&py)
            .arg(root().join("tests/python/kb_blast.py"))
            .args([w.to_string(), r.to_string(), burst.to_string()])
            .args([fp.to_string(), fi.to_string()])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let theirs: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let ours = &v["parameters"];
        for key in [
            "arrival_s",
            "incident_overpressure_pa",
            "reflected_overpressure_pa",
            "incident_impulse_pa_s",
            "reflected_impulse_pa_s",
            "positive_duration_s",
            "shock_speed_m_s",
            "scaled_distance",
        ] {
            let (a, b) = (ours[key].as_f64().unwrap(), theirs[key].as_f64().unwrap());
            // the same formulas evaluated two ways: round-off (the lb and ft conversions are
            // typed to 10 figures in the Python call)
            assert!(
                (a / b - 1.0).abs() < 1e-8,
                "{spec} {burst}: {key} {a} against {b}"
            );
        }
        let (a, b) = (
            v["reflected_pulse"]["b"].as_f64().unwrap(),
            theirs["b"].as_f64().unwrap(),
        );
        assert!(
            (a / b - 1.0).abs() < 1e-6,
            "{spec} {burst}: b {a} against {b}"
        );
    }
}

#[test]
fn threat_prints_what_a_designer_reads() {
    let (code, text, err) = blastlab(&["threat", "100kg@20m"]);
    assert_eq!(code, 0, "{err}");
    for want in [
        "threat: 100 kg TNT at 20 m, surface burst",
        "scaled distance Z = 4.3089 m/kg^(1/3)",
        "incident overpressure         56.45 kPa",
        "reflected overpressure       137.76 kPa   impulse      688.1 Pa.s",
        "positive phase               16.542 ms",
        "Friedlander P = 137.76 kPa, Td = 16.542 ms, b = 1.7459",
        "as a load: threat:100kg-TNT@20m",
    ] {
        assert!(text.contains(want), "{want:?} not in\n{text}");
    }
    let (code, text, _) = blastlab(&["threat", "5kg-C4@3m"]);
    assert_eq!(code, 0);
    assert!(
        text.contains(
            "TNT equivalent: 6.8500 kg for pressures (x1.37), 5.9500 kg for impulses (x1.19)"
        ),
        "{text}"
    );
    // --explosive names the explosive when the spec does not, and must agree when it does
    let a = blastlab_json(&["threat", "5kg@3m", "--explosive", "c4", "--json"]);
    let b = blastlab_json(&["threat", "5kg-C4@3m", "--json"]);
    assert_eq!(a["parameters"], b["parameters"]);
    // a threat too weak to crush the foam: the design says so
    let (code, text, err) = blastlab(&[
        "design",
        "--foam",
        "sigma0=0.384MPa,eps_d=0.70,rho=384",
        "--structure",
        "k=5.38e8,m=193.53,yc=10mm",
        "--threat",
        "100kg@20m",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("required foam length: 0.0000 m") && text.contains("the foam does not crush"),
        "{text}"
    );
    let (code, _, err) = blastlab(&["threat", "5kg-C4@3m", "--explosive", "PETN"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("names C-4 and --explosive names \"PETN\""),
        "{err}"
    );
    // a mass written with an exponent names no explosive: --explosive names it
    let a = blastlab_json(&["threat", "1e-3kg@0.05m", "--explosive", "PETN", "--json"]);
    assert_eq!(a["threat"]["explosive"]["name"], "PETN");
}

#[test]
fn bad_threats_are_refused_with_exit_2() {
    for (args, says) in [
        (vec!["threat", "0kg@20m"], "1 g to 1000 t (got 0 kg)"),
        (vec!["threat", "-5kg@20m"], "1 g to 1000 t"),
        (
            vec!["threat", "1e300kg@1e100m"],
            "1 g to 1000 t (got 1e300 kg)",
        ),
        (vec!["threat", "1e4kg@2e4m"], "1 mm to 10 km (got 20000 m)"),
        (vec!["threat", "NaNkg@20m"], "not a mass"),
        (vec!["threat", "infkg@20m"], "kg"),
        (vec!["threat", "100kg@0m"], "1 mm to 10 km"),
        (vec!["threat", "100kg@-2m"], "1 mm to 10 km"),
        (vec!["threat", "100kg"], "no '@'"),
        (vec!["threat", "100kg@0.5m"], "fireball's near field"),
        (vec!["threat", "1kg@100m"], "below the fits' weakest"),
        (
            vec!["threat", "5kg-semtex@3m"],
            "known: TNT, C-4, Composition B, PETN, Pentolite, H-6, Tritonal",
        ),
        (
            vec!["threat", "100kg@20m", "--burst", "water"],
            "surface or free-air",
        ),
        (
            vec![
                "model",
                "rppl",
                "--material",
                "cement-384",
                "--load",
                "threat:100kg@0.8m",
            ],
            "outside the Kingery-Bulmash fits' range",
        ),
        (
            vec![
                "design",
                "--foam",
                "sigma0=0.38MPa,eps_d=0.7,rho=384",
                "--structure",
                "k=5.38e8,m=193.53,yc=10mm",
                "--threat",
                "100kg-ANFO@20m",
            ],
            "unknown explosive",
        ),
    ] {
        let (code, out, err) = blastlab(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn a_threat_is_a_load_and_a_design_case() {
    // model rppl under the threat is model rppl under the Friedlander threat prints
    let t = blastlab_json(&["threat", "5kg-C4@3m", "--json"]);
    let load = t["load"].as_str().unwrap().to_string();
    let a = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--load",
        "threat:5kg-C4@3m",
        "--json",
    ]);
    let b = blastlab_json(&[
        "model",
        "rppl",
        "--material",
        "cement-384",
        "--load",
        &load,
        "--json",
    ]);
    let (la, lb) = (a["l_cr_m"].as_f64().unwrap(), b["l_cr_m"].as_f64().unwrap());
    // the printed load carries 7 figures
    assert!((la / lb - 1.0).abs() < 1e-5, "{la} against {lb}");
    // design --threat is design --blast of the threat's reflected peak and impulse
    let foam = "sigma0=0.38MPa,eps_d=0.7,rho=384";
    let st = "k=5.38e8,m=193.53,yc=10mm";
    let d = blastlab_json(&[
        "design",
        "--foam",
        foam,
        "--structure",
        st,
        "--threat",
        "5kg-C4@3m",
        "--json",
    ]);
    let p0 = t["parameters"]["reflected_overpressure_pa"]
        .as_f64()
        .unwrap();
    let i0 = t["parameters"]["reflected_impulse_pa_s"].as_f64().unwrap();
    let blast = format!("{p0}Pa:{i0}Pa.s");
    let e = blastlab_json(&[
        "design",
        "--foam",
        foam,
        "--structure",
        st,
        "--blast",
        &blast,
        "--json",
    ]);
    assert_eq!(d["blasts"], e["blasts"]);
    assert_eq!(d["required_length_m"], e["required_length_m"]);
    assert_eq!(
        d["threats"][0]["description"],
        "5 kg C-4 at 3 m, surface burst"
    );
    // the seed's RPPL L_cr of the reflected pulse is what the design reports for it
    let l = d["blasts"][0]["l_cr_m"].as_f64().unwrap();
    assert!(l > 0.0, "{d}");
}

#[test]
fn a_reduced_shot_beside_a_threat() {
    let shot = fixture("twin/F384-L102.csv");
    let shot = shot.to_str().unwrap();
    let base = [
        "reduce",
        shot,
        "--models",
        "none",
        "--factor",
        "613059.87",
        "--json",
    ];
    let plain = blastlab_json(&base);
    // without --threat the answer has no threat in it (unchanged)
    assert!(plain.get("threat").is_none());
    let mut with = base.to_vec();
    with.extend(["--threat", "100kg@20m"]);
    let v = blastlab_json(&with);
    let t = blastlab_json(&["threat", "100kg@20m", "--json"]);
    let th = &v["threat"];
    assert_eq!(th["description"], "100 kg TNT at 20 m, surface burst");
    assert_eq!(th["peak_pa"], t["reflected_pulse"]["peak_pa"]);
    assert_eq!(th["impulse_pa_s"], t["reflected_pulse"]["impulse_pa_s"]);
    let ratio = |m: &str, k: &str| {
        v["applied"][m].as_f64().unwrap() / t["reflected_pulse"][k].as_f64().unwrap()
    };
    assert!((th["peak_ratio"].as_f64().unwrap() - ratio("peak_pa", "peak_pa")).abs() < 1e-12);
    assert!(
        (th["impulse_ratio"].as_f64().unwrap() - ratio("impulse_pa_s", "impulse_pa_s")).abs()
            < 1e-12
    );
    // everything else as without it
    let mut rest = v.clone();
    rest.as_object_mut().unwrap().remove("threat");
    assert_eq!(rest, plain);
    // the figure and the report show the threat's pulse
    let dir = tempfile::tempdir().unwrap();
    let (out, rep) = (dir.path().join("o"), dir.path().join("r"));
    let (code, text, err) = blastlab(&[
        "reduce",
        shot,
        "--models",
        "none",
        "--factor",
        "613059.87",
        "--threat",
        "100kg@20m",
        "--out",
        out.to_str().unwrap(),
        "--report",
        rep.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("threat       100 kg TNT at 20 m, surface burst: reflected peak 0.1378 MPa"),
        "{text}"
    );
    let svg = std::fs::read_to_string(out.join("F384-L102/plot.svg")).unwrap();
    assert!(svg.contains("threat: 100 kg TNT at 20 m, surface burst (reflected)"));
    let html = std::fs::read_to_string(rep.join("F384-L102.html")).unwrap();
    assert!(
        html.contains("threat: 100 kg TNT at 20 m, surface burst (reflected)")
            && html.contains("measured / threat: peak 8.03"),
        "report"
    );
    // a bad threat writes nothing
    let bad = dir.path().join("bad");
    let (code, _, err) = blastlab(&[
        "reduce",
        shot,
        "--models",
        "none",
        "--factor",
        "613059.87",
        "--threat",
        "100kg@0.4m",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--threat") && err.contains("outside the Kingery-Bulmash fits' range"),
        "{err}"
    );
    assert!(!bad.exists());
}

/// Every load spec `threat` prints carries every choice that shaped the blast: fired as a
/// load it gives the RPPL critical length of the Friedlander pulse printed beside it (issue
/// 49: `threat 5kg@3m --explosive C4` printed `threat:5kg@3m`, 5 kg of TNT, L_cr 52 mm
/// against 66 mm). The Friedlander is printed to 7 digits, so the two agree to 1e-5.
#[test]
fn every_printed_load_is_the_threat_printed() {
    let l_cr = rppl_l_cr;
    for args in [
        vec!["5kg@3m", "--explosive", "C4"],
        vec!["5kg-PETN@3m"],
        vec!["5kg@3m", "--explosive", "PETN", "--burst", "free-air"],
        vec!["3kg-comp b@2.5m", "--burst", "free-air"],
        vec!["22lb-H6@4m"],
        vec!["0.7kg-tritonal@1.7m"],
        vec!["100kg@8m"],
    ] {
        let mut a = vec!["threat"];
        a.extend(args.iter().copied());
        a.push("--json");
        let t = blastlab_json(&a);
        let spec = t["load_threat"].as_str().unwrap().to_string();
        let friedlander = t["load"].as_str().unwrap().to_string();
        let (by_spec, by_pulse) = (l_cr(&spec), l_cr(&friedlander));
        assert!(
            (by_spec / by_pulse - 1.0).abs() < 1e-5,
            "{args:?}: {spec} gives L_cr {by_spec}, {friedlander} {by_pulse}"
        );
        // and the text prints that spec
        a.pop();
        let (code, text, err) = blastlab(&a);
        assert_eq!(code, 0, "{err}");
        assert!(
            text.contains(&format!("as a load: {spec} (or {friedlander})")),
            "{text}"
        );
    }
}
