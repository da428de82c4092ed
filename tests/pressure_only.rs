//! A pressure-only shot (no gauges) is reduced for what its pressures hold, with no rod and
//! no calibration: P1's peak, impulse and positive phase, the incident shock's speed from P2
//! to P1 and the reflected to incident ratio, the transmitted part absent and said so.
//!
//! Checked against what shares no code with the reduction: the twin's truth of a direct shot
//! (its gauges dropped), and the ideal-air normal shock written out here, `U = c0 sqrt(1 + 6
//! ps / 7 p0)` with c0 = 340.3 m/s, p0 = 101 325 Pa (the twin's tube drives air at ambient).

mod common;
use common::*;

/// `fixtures/twin/D01.csv` without its gauges: the header's channel attributes and the SG
/// columns left out (a tube's commissioning record, as the twin fired it).
fn d01_without_gauges(dir: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(fixture("twin/D01.csv")).unwrap();
    let mut out = String::new();
    let mut keep: Vec<usize> = Vec::new();
    for line in text.lines() {
        if line.starts_with('#') {
            if !line.starts_with("# channel.SG") {
                out += line;
                out.push('\n');
            }
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        if keep.is_empty() {
            keep = (0..f.len()).filter(|&i| !f[i].starts_with("SG")).collect();
        }
        let row: Vec<&str> = keep.iter().map(|&i| f[i]).collect();
        out += &row.join(",");
        out.push('\n');
    }
    let p = dir.join("D01-pressures.csv");
    std::fs::write(&p, out).unwrap();
    p
}

#[test]
fn a_twin_shot_without_gauges_gives_its_applied_figures() {
    let dir = tempfile::tempdir().unwrap();
    let p = d01_without_gauges(dir.path());
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("twin/D01.truth.json")).unwrap())
            .unwrap();
    // no --factor, no calibration store, no rod: none is needed
    let (code, out, err) = blastlab(&[
        "reduce",
        p.to_str().unwrap(),
        "--calibration-dir",
        dir.path().join("no-store").to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(r["reduction"], "pressure_only");
    let a = &r["applied"];
    let t = &truth["applied"];
    let rel = |k: &str| a[k].as_f64().unwrap() / t[k].as_f64().unwrap() - 1.0;
    assert!(
        rel("impulse_pa_s").abs() < 0.01,
        "impulse {}",
        rel("impulse_pa_s")
    );
    assert!(
        rel("positive_duration_s").abs() < 0.01,
        "duration {}",
        rel("positive_duration_s")
    );
    // the peak is every reduction's (the 4.8 us average behind the transducer's 240 kHz ring
    // and the amplifier's rise): 2.3% under the face's instantaneous peak on this shot
    assert!(rel("peak_pa").abs() < 0.03, "peak {}", rel("peak_pa"));
    // the front's halfway crossing lags the shock at the face by the transducer's and the
    // amplifier's rise (4.0 us on this shot): within 5 us
    let arrival = a["arrival_s"].as_f64().unwrap() - t["arrival_s"].as_f64().unwrap();
    assert!((0.0..5e-6).contains(&arrival), "arrival off by {arrival} s");
    // the incident shock against the ideal-air normal shock of P2's overpressure
    let i = &r["incident"];
    let ps = i["overpressure_pa"].as_f64().unwrap();
    let ideal = 340.3 * (1.0 + 6.0 * ps / (7.0 * 101_325.0)).sqrt();
    let u = i["speed_m_s"].as_f64().unwrap();
    assert!(
        (u / ideal - 1.0).abs() < 0.03,
        "U {u} m/s, ideal {ideal} m/s"
    );
    let ratio = i["reflected_ratio"].as_f64().unwrap();
    let ideal_ratio = 2.0 * (7.0 * 101_325.0 + 4.0 * ps) / (7.0 * 101_325.0 + ps);
    assert!(
        (ratio / ideal_ratio - 1.0).abs() < 0.05,
        "reflected/incident {ratio}, ideal {ideal_ratio}"
    );
    assert!(r["transmitted"].as_str().unwrap().contains("not measured"));
    // the text says the same, and says what is absent
    let (code, text, err) = blastlab(&["reduce", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("pressure-only") && text.contains("transmitted  not measured"),
        "{text}"
    );
}

#[test]
fn a_kpa_export_reduces_to_megapascals_without_a_calibration() {
    let dir = tempfile::tempdir().unwrap();
    let (fs, pre, n) = (625e3, 1500usize, 6000usize);
    let b: f64 = 1.2;
    let mut text = String::from("Time;P1;P2\ns;kPa;kPa\n");
    for k in 0..n {
        let t = (k as f64 - pre as f64) / fs;
        let f = |t: f64, p: f64| {
            if (0.0..2e-3).contains(&t) {
                p * (1.0 - t / 2e-3) * (-b * t / 2e-3).exp()
            } else {
                0.0
            }
        };
        // a little noise of the test's own, so the record is not exactly flat
        let e = ((k * 7919 % 1000) as f64 / 1000.0 - 0.5) * 40.0;
        text += &format!(
            "{t:.10e};{:.9e};{:.9e}\n",
            f(t, 40e6) / 1e3 + e,
            f(t + 1.3e-4, 15e6) / 1e3 + e
        );
    }
    let p = dir.path().join("tube.txt");
    std::fs::write(&p, text).unwrap();
    let (code, out, err) = blastlab(&["reduce", p.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    let peak = r["applied"]["peak_pa"].as_f64().unwrap();
    assert!((peak / 40e6 - 1.0).abs() < 0.01, "peak {peak} Pa");
    let impulse = 40e6 * 2e-3 * (1.0 / b - (1.0 - (-b).exp()) / (b * b));
    let got = r["applied"]["impulse_pa_s"].as_f64().unwrap();
    assert!(
        (got / impulse - 1.0).abs() < 0.01,
        "{got} against {impulse}"
    );
    assert_eq!(r["positive_phase_to_end"], false);
}

/// A campaign folder with a file that cannot be read (a damaged export beside the shots):
/// listed under `skipped` with its reason, the rest reduced; `--strict` makes it an error.
#[test]
fn a_campaign_lists_an_unreadable_file_and_reduces_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["D01.csv", "D02.h5", "F480-L76.h5", "F480-L115.mcap"] {
        std::fs::copy(fixture(&format!("twin/{f}")), dir.path().join(f)).unwrap();
    }
    // an export whose row 7 holds text where a number belongs
    let mut text = String::from("Time;P1;P2\ns;V;V\n");
    for k in 0..30 {
        let v = if k == 5 {
            "x0.1".to_string()
        } else {
            format!("{}", k as f64 * 0.01)
        };
        text += &format!("{};{v};0.0\n", k as f64 * 1.6e-6);
    }
    std::fs::write(dir.path().join("scope.txt"), text).unwrap();
    let d = dir.path().to_str().unwrap();
    let (code, out, err) = blastlab(&["campaign", d, "--models", "none", "--json"]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).unwrap();
    let skipped = r["skipped"].as_array().unwrap();
    let scope = skipped
        .iter()
        .find(|s| s[0].as_str().unwrap().ends_with("scope.txt"))
        .unwrap_or_else(|| panic!("scope.txt not under skipped: {skipped:?}"));
    let why = scope[1].as_str().unwrap();
    assert!(
        why.contains("cannot be read") && why.contains("line 8") && why.contains("x0.1"),
        "{why}"
    );
    assert_eq!(r["shots"].as_array().unwrap().len(), 4);
    let (code, _, err) = blastlab(&["campaign", d, "--models", "none", "--strict"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("scope.txt") && err.contains("--strict"),
        "{err}"
    );
}

/// A pressure-only shot inside a campaign: not a calibration's direct shot (the rod is
/// calibrated on the gauged direct shots alone), not a foam shot to bracket, but reduced for
/// its pressures and listed in a table of its own, against the twin's truth of the shot it
/// was made from.
#[test]
fn a_campaign_reduces_its_pressure_only_shot_beside_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let p = d01_without_gauges(dir.path());
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("# shot_id: D01", "# shot_id: P01");
    std::fs::write(&p, text).unwrap();
    for f in ["D01.csv", "D02.h5", "F384-L102.csv"] {
        std::fs::copy(fixture(&format!("twin/{f}")), dir.path().join(f)).unwrap();
    }
    let out = dir.path().join("out");
    let d = dir.path().to_str().unwrap();
    let (code, stdout, err) = blastlab(&[
        "campaign",
        d,
        "--models",
        "none",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // the rod calibrated on D01 and D02 only
    assert_eq!(r["rods"][0]["fit"]["shots"].as_array().unwrap().len(), 2);
    let ids: Vec<&str> = r["shots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["shot_id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["D01", "D02", "F384-L102"]);
    assert!(
        r["skipped"].as_array().unwrap().is_empty(),
        "{}",
        r["skipped"]
    );
    let ps = r["pressure_shots"].as_array().unwrap();
    assert_eq!(ps.len(), 1);
    assert_eq!(ps[0]["shot_id"], "P01");
    let truth: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(fixture("twin/D01.truth.json")).unwrap())
            .unwrap();
    let rel = |k: &str| {
        ps[0]["applied"][k].as_f64().unwrap() / truth["applied"][k].as_f64().unwrap() - 1.0
    };
    assert!(rel("impulse_pa_s").abs() < 0.01, "{}", rel("impulse_pa_s"));
    assert!(rel("positive_duration_s").abs() < 0.01);
    assert!(rel("peak_pa").abs() < 0.03);
    assert!(ps[0]["incident"]["speed_m_s"].as_f64().is_some());
    // the summary's table, and the page's
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        md.contains("Pressure-only shots") && md.contains("| P01 |"),
        "{md}"
    );
    let (code, _, err) = blastlab(&[
        "campaign",
        d,
        "--models",
        "none",
        "--report",
        dir.path().join("rep").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(dir.path().join("rep/index.html")).unwrap();
    assert!(html.contains("<h2>Pressure-only shots</h2>") && html.contains("<td>P01</td>"));
}
