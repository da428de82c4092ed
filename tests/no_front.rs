//! Records whose head is not quiet (issue 48): a burst of the trigger's pickup at the start
//! of every channel, larger than the shot itself. The baselines are read in the quiet
//! stretch after it (not over the whole record, not over the burst), the fronts found
//! after it; where the burst hides every front, each channel is `no_front` with its
//! evidence, no figure is read off a missing front and bending is "not measured".
//!
//! The records are the test's own: P1 and P2 in kPa (no sensitivity needed), four gauges in
//! volts, at 10 MHz, 0.2 ms before the trigger; offsets 20 kPa on the pressures and 0.1 V on
//! the gauges, 5 mV (gauges) and 5 kPa (pressures) of noise; P1 a 1 MPa step decaying over
//! 0.3 ms at t = 0, P2 the same 20 us earlier, the gauges a 1.5 V trapezoid from 60 us.

mod common;
use common::*;

const FS: f64 = 10e6;
const PRE: usize = 2000;
const N: usize = 20_000;

/// The record with a 1 MHz burst of `burst` times each channel's peak over its first
/// `burst_us`.
fn write(dir: &std::path::Path, name: &str, burst: f64, burst_us: f64) -> std::path::PathBuf {
    let decay = |t: f64, t0: f64| {
        if t < t0 {
            0.0
        } else {
            (-(t - t0) / 3e-4).exp()
        }
    };
    let trapezoid = |t: f64, t0: f64| {
        let up = ((t - t0) / 4e-5).clamp(0.0, 1.0);
        let down = ((t0 + 4e-4 - t) / 4e-5).clamp(0.0, 1.0);
        up * down
    };
    // uniform noise of the test's own (a linear congruential generator), unit rms
    let mut z: u64 = 777;
    let mut noise = move || {
        z = z
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((z >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 12f64.sqrt()
    };
    let mut text = String::from("Time;P1;P2;SG1;SG2;SG3;SG4\ns;kPa;kPa;V;V;V;V\n");
    for k in 0..N {
        let t = (k as f64 - PRE as f64) / FS;
        let b = if (k as f64) < burst_us * 1e-6 * FS {
            burst * (std::f64::consts::TAU * 1e6 * k as f64 / FS).sin()
        } else {
            0.0
        };
        let p1 = 20.0 + 1000.0 * (decay(t, 0.0) + b) + 5.0 * noise();
        let p2 = 20.0 + 1000.0 * (decay(t, -2e-5) + b) + 5.0 * noise();
        text += &format!("{t:.7e};{p1:.4};{p2:.4}");
        for _ in 0..4 {
            let g = 0.1 + 1.5 * (trapezoid(t, 6e-5) + b) + 5e-3 * noise();
            text += &format!(";{g:.6}");
        }
        text += "\n";
    }
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn filter_json(input: &std::path::Path, out: &std::path::Path) -> serde_json::Value {
    let (code, stdout, err) = blastlab(&[
        "filter",
        input.to_str().unwrap(),
        out.to_str().unwrap(),
        "--factor",
        "1e6",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
}

/// Columns of a filtered CSV (P1 in Pa, SG_mean the gauges' mean in V), by name.
fn columns(path: &std::path::Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("{n} in {header:?}"))
        })
        .collect();
    let mut cols = vec![Vec::new(); names.len()];
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        for (c, &i) in cols.iter_mut().zip(&idx) {
            c.push(f[i].parse().unwrap());
        }
    }
    cols
}

#[test]
fn a_burst_at_the_head_leaves_the_baselines_and_fronts_where_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let clean = write(dir.path(), "clean.csv", 0.0, 0.0);
    let burst = write(dir.path(), "burst.csv", 2.0, 100.0);
    let (oc, ob) = (dir.path().join("c.csv"), dir.path().join("b.csv"));
    let (jc, jb) = (filter_json(&clean, &oc), filter_json(&burst, &ob));
    // the fronts: P1 at t = 0 and P2 20 us before it, to a sample's tenth of a microsecond
    // and the amplifier-free step's half-sample
    for j in [&jc, &jb] {
        let a = &j["arrivals_s"];
        let p1 = a["P1"].as_f64().unwrap_or_else(|| panic!("{j}"));
        let p2 = a["P2_incident"].as_f64().unwrap();
        assert!(p1.abs() < 0.2e-6, "P1 at {p1}");
        assert!((p2 + 2e-5).abs() < 0.2e-6, "P2 at {p2}");
        assert!(j["friedlander"].is_object(), "{j}");
        assert!(j["bending_ratio"].as_f64().is_some(), "{j}");
    }
    let notes = jb["notes"].to_string();
    assert!(
        notes.contains("not quiet") && notes.contains("burst"),
        "{notes}"
    );
    assert!(
        !notes.contains("disconnected") && !notes.contains("no_front"),
        "{notes}"
    );
    // the baselines: in the quiet stretch after the burst (100 to 170 us) the conditioned
    // P1 averages the truth's 0 within four standard errors of its 5 kPa noise (700 samples),
    // and the gauges' mean within four of its 2.5 mV
    let cols = columns(&ob, &["t_s", "P1", "SG_mean"]);
    let mean_over = |c: &[f64], span: std::ops::Range<f64>| {
        let k: Vec<usize> = (0..cols[0].len())
            .filter(|&i| span.contains(&cols[0][i]))
            .collect();
        let m = k.iter().map(|&i| c[i]).sum::<f64>() / k.len() as f64;
        (m, 1.0 / (k.len() as f64).sqrt())
    };
    let (m, se) = mean_over(&cols[1], -1e-4..-3e-5);
    assert!(m.abs() < 4.0 * 5e3 * se, "P1 {m}");
    // the gauges' mean is filtered over ~47 us: read where its window holds no burst and no
    // front (the gauges load at 60 us)
    let (m, se) = mean_over(&cols[2], -4e-5..0.0);
    assert!(m.abs() < 4.0 * 2.5e-3 * se, "gauges {m}");
    // past the burst the two records hold the same samples: the peak P1 and the fitted
    // pulse agree to the baselines' standard error (5 kPa / sqrt(700) of 1 MPa: 2e-4)
    let peak = |p: &std::path::Path| {
        columns(p, &["P1"])[0]
            .iter()
            .skip(1000)
            .fold(f64::MIN, |m, v| m.max(*v))
    };
    let (pc, pb) = (peak(&oc), peak(&ob));
    assert!((pb / pc - 1.0).abs() < 1e-3, "{pb} against {pc}");
    assert!((pc / 1e6 - 1.0).abs() < 0.02, "{pc}");
    let fp = |j: &serde_json::Value| j["friedlander"]["peak_pa"].as_f64().unwrap();
    assert!(
        (fp(&jb) / fp(&jc) - 1.0).abs() < 2e-3,
        "{} {}",
        fp(&jb),
        fp(&jc)
    );
}

#[test]
fn a_burst_that_hides_every_front_gives_no_front_verdicts_and_no_figures_read_off_one() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "hidden.csv", 0.5, 300.0);
    let out = dir.path().join("f.csv");
    let j = filter_json(&p, &out);
    let notes: Vec<String> = j["notes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_string())
        .collect();
    for ch in ["P1", "P2", "SG1", "SG2", "SG3", "SG4"] {
        assert!(
            notes
                .iter()
                .any(|n| n.starts_with(&format!("instrument {ch}: no_front"))
                    && n.contains("times its quiet noise")),
            "{ch}: {notes:?}"
        );
    }
    assert!(
        !notes.iter().any(|n| n.contains("disconnected")),
        "{notes:?}"
    );
    let a = &j["arrivals_s"];
    assert!(
        a["P1"].is_null() && a["P2_incident"].is_null() && a["rod"].is_null(),
        "{a}"
    );
    assert!(
        j["friedlander"].is_null() && j["bending_ratio"].is_null(),
        "{j}"
    );
    // the text says bending was not measured, not 0.0%
    let (code, text, err) = blastlab(&[
        "filter",
        p.to_str().unwrap(),
        dir.path().join("g.csv").to_str().unwrap(),
        "--factor",
        "1e6",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("bending     not measured"), "{text}");
    // a reduction has no applied pressure to read: refused, naming the verdict
    let h5 = dir.path().join("hidden.h5");
    let (code, _, err) = blastlab(&[
        "import",
        p.to_str().unwrap(),
        h5.to_str().unwrap(),
        "--set",
        "kind=foam",
        "--set",
        "specimen.material=cement-384",
        "--set",
        "specimen.length_mm=100",
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = blastlab(&[
        "reduce",
        h5.to_str().unwrap(),
        "--factor",
        "1e6",
        "--models",
        "none",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("no usable applied pressure") && err.contains("P1: no_front"),
        "{err}"
    );
}
