//! `blastlab fsi`: the foam at the end of the shock tube, coupled (seed Sec 3.5.2) and
//! uncoupled (the rigid-wall reflected pressure applied to it).

mod common;
use common::*;

fn fsi(args: &[&str]) -> serde_json::Value {
    let mut a = vec!["fsi"];
    a.extend_from_slice(args);
    a.push("--json");
    blastlab_json(&a)
}

/// The gas loses exactly the work its pressure does on the moving face (to 1e-9).
fn assert_gas_gives_the_face_work(v: &serde_json::Value) {
    let lost = v["gas"]["energy_lost_j_m2"].as_f64().unwrap();
    let work_abs = v["gas"]["work_absolute_j_m2"].as_f64().unwrap();
    assert!((lost / work_abs - 1.0).abs() < 1e-9, "{lost} vs {work_abs}");
}

/// The peaks of the coupled face's overpressure and of the rigid wall's.
fn face_and_wall_peaks(v: &serde_json::Value) -> (f64, f64) {
    let peak = |x: &serde_json::Value| floats(x).iter().cloned().fold(0.0, f64::max);
    (
        peak(&v["coupled"]["face_pa"]),
        peak(&v["uncoupled"]["wall"]["pa"]),
    )
}

/// A blast like Sec 3.6's: a short, hot, high-pressure driver (the seed heats its driver with
/// an energy source) decaying in a few tenths of a millisecond.
const TUBE: &str = "--driver air:150atm:7.5cm:2270K --driven air:1atm:1.425m --cells 600";

/// Ch. 3's two aluminium foams (Hanssen et al.): the uncoupled analysis over-predicts the
/// compacted length (Sec 3.6: 0.331 > 0.306 m and 0.0311 > 0.0259 m there); the coupled run's
/// energy balances (Eq 3.44: work of the blast = dissipated under the shock chord + kinetic)
/// within 1% throughout, the quasi-static area falls short of the dissipation (Fig 3.11),
/// and the gas loses exactly the work its pressure does on the moving face.
#[test]
fn chapter_3_foams_coupled_against_uncoupled() {
    for (m, lo, hi) in [("al-foam-150", 0.15, 0.5), ("al-foam-350", 0.012, 0.05)] {
        let v = fsi(&["--material", m, "--length", "1m", "--tube", TUBE]);
        let c = &v["coupled"];
        let coupled = c["l_cr_m"].as_f64().unwrap_or_else(|| panic!("{m}: {c:?}"));
        let uncoupled = v["uncoupled"]["l_cr_m"].as_f64().unwrap();
        assert!(coupled > lo && coupled < hi, "{m}: coupled L_cr {coupled}");
        assert!(
            uncoupled > 1.1 * coupled,
            "{m}: uncoupled {uncoupled} vs coupled {coupled}"
        );
        assert!(c["compaction_end_s"].as_f64().is_some());
        // Eq 3.44 along the run (once the work is 1% of its final value)
        let e = &c["energy_j_m2"];
        let w_end = e["work"].as_f64().unwrap();
        let disp = floats(&c["face_disp_m"]);
        assert!(disp.windows(2).all(|w| w[1] >= w[0] - 1e-12));
        assert!(
            (disp.last().unwrap() / (coupled * if m == "al-foam-150" { 0.922 } else { 0.819 })
                - 1.0)
                .abs()
                < 1e-9
        );
        let dissipated = e["dissipated"].as_f64().unwrap();
        let kinetic = e["kinetic"].as_f64().unwrap();
        assert!(
            ((dissipated + kinetic) / w_end - 1.0).abs() < 0.01,
            "{m}: {e:?}"
        );
        assert!(e["quasi_static"].as_f64().unwrap() < dissipated);
        assert_gas_gives_the_face_work(&v);
        // the face yields: its reflected overpressure peaks below the rigid wall's
        let (fmax, wmax) = face_and_wall_peaks(&v);
        assert!(fmax < wmax, "{m}: face {fmax} vs wall {wmax}");
    }
}

/// The energy terms at every step of the coupled RPPL run: work = dissipated + kinetic
/// within 1% (after the first percent of the work).
#[test]
fn energy_balance_holds_along_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let (code, out, err) = blastlab(&[
        "fsi",
        "--material",
        "al-foam-150",
        "--length",
        "1m",
        "--tube",
        TUBE,
        "--json",
        "--plot",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let h = &v["coupled"]["energy_history_j_m2"];
    let (w, d, k) = (
        floats(&h["work"]),
        floats(&h["dissipated"]),
        floats(&h["kinetic"]),
    );
    let w_end = *w.last().unwrap();
    assert!(w_end > 1e4);
    let mut checked = 0;
    for i in 0..w.len() {
        if w[i] > 0.01 * w_end {
            assert!(
                ((d[i] + k[i]) / w[i] - 1.0).abs() < 0.01,
                "step {i}: {} + {} vs {}",
                d[i],
                k[i],
                w[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
    // the kinetic energy rises, then falls to zero when the compaction ends (Fig 3.11)
    let kmax = k.iter().cloned().fold(0.0, f64::max);
    assert!(kmax > 0.05 * w_end && *k.last().unwrap() < 1e-9 * kmax);
    for (name, word) in [
        ("fsi_face.svg", "coupled"),
        ("fsi_energy.svg", "work by the blast"),
    ] {
        let svg = std::fs::read_to_string(dir.path().join(name)).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains(word), "{name}");
    }
}

/// The finite-volume foam against the gas: the gas loses the work its pressure does on the
/// face; the face's overpressure at the reflection lies between the incident one (a face
/// that gave way entirely) and the rigid wall's (one that did not move).
#[test]
fn finite_volume_foam_against_the_gas() {
    let v = fsi(&[
        "--material",
        "cement-384",
        "--length",
        "0.2m",
        "--foam-model",
        "fv",
        "--tube",
        "--driver helium:6bar:0.5m --driven air:1bar:1.5m --cells 600",
        "--t-end",
        "5ms",
    ]);
    assert_gas_gives_the_face_work(&v);
    let (fmax, wmax) = face_and_wall_peaks(&v);
    // the incident overpressure from ideal theory for helium 6 bar into air 1 bar
    let (code, out, _) = blastlab(&[
        "tube",
        "--driver",
        "helium:6bar:0.5m",
        "--driven",
        "air:1bar:1.5m",
        "--json",
    ]);
    assert_eq!(code, 0);
    let t: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p2 = t["ideal"]["p2_pa"].as_f64().unwrap() - 1e5;
    assert!(
        fmax > p2 && fmax < wmax,
        "face {fmax}, incident {p2}, wall {wmax}"
    );
    let e = &v["coupled"]["energy_j_m2"];
    assert!(e["work"].as_f64().unwrap() > 0.0 && e["dissipated"].as_f64().unwrap() > 0.0);
    assert!(!floats(&v["coupled"]["transmitted_pa"]).is_empty());
}

#[test]
fn bad_fsi_requests_exit_2() {
    let with = |material: &'static str,
                length: &'static str,
                tube: &'static str,
                extra: &[&'static str]| {
        let mut a = vec![
            "fsi",
            "--material",
            material,
            "--length",
            length,
            "--tube",
            tube,
        ];
        a.extend_from_slice(extra);
        a
    };
    for (args, word) in [
        (
            with("al-foam-150", "1m", "--driver air:10bar:1m", &[]),
            "--tube",
        ),
        (
            with("al-foam-150", "1m", TUBE, &["--foam-model", "fv"]),
            "envelope",
        ),
        (with("al-foam-150", "-1m", TUBE, &[]), "--length"),
        (
            with("al-foam-150", "1m", TUBE, &["--foam-model", "sph"]),
            "rppl or fv",
        ),
        (with("no-such-foam", "1m", TUBE, &[]), "no-such-foam"),
    ] {
        assert_refused(&args, word);
    }
}
