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

/// The gas loses exactly the work its pressure does on the moving face and what left
/// through its back end (to 1e-9).
fn assert_gas_gives_the_face_work(v: &serde_json::Value) {
    let lost = v["gas"]["energy_lost_j_m2"].as_f64().unwrap();
    let work_abs = v["gas"]["work_absolute_j_m2"].as_f64().unwrap();
    let back = v["gas"]["back_end_out_j_m2"].as_f64().unwrap();
    assert!(
        (lost / (work_abs + back) - 1.0).abs() < 1e-9,
        "{lost} vs {work_abs} + {back}"
    );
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

/// The RPPL's L_cr under a load given as steps (each value held over the step up to its
/// time), integrated here from Eqs 3.7-3.11 without the library: the momentum M = integral
/// of (p - sigma_0), compaction from the shock's jump (the first step past half the peak:
/// a model's load starts with its jump, the numerical rise before it dropped) until M is
/// back to zero, and u_f^2 = (2 eps_D / rho) integral of M dt, exact over each step (M
/// linear in it).
fn rppl_l_cr(t: &[f64], p: &[f64], sigma0: f64, rho: f64, eps_d: f64) -> f64 {
    let top = p.iter().cloned().fold(0.0, f64::max);
    let (mut m, mut im, mut started) = (0.0f64, 0.0f64, false);
    for k in 1..t.len() {
        let (dt, net) = (t[k] - t[k - 1], p[k] - sigma0);
        if !started && p[k] <= 0.5 * top {
            continue;
        }
        started = true;
        let m_end = m + net * dt;
        if m_end <= 0.0 {
            let tau = m / -net;
            im += m * tau + 0.5 * net * tau * tau;
            break;
        }
        im += m * dt + 0.5 * net * dt * dt;
        m = m_end;
    }
    (2.0 * eps_d / rho * im).sqrt() / eps_d
}

/// Ch. 3's two aluminium foams (Hanssen et al.) under the blast of Sec 3.6 built the seed's
/// way (`--tube sec3.6`: 100 cells; the seed's numbers against it are `blastlab verify
/// --only fsi`, which explains why they differ by up to 15%): the uncoupled L_cr the command
/// prints is the RPPL's under the rigid-wall history it prints (integrated here, to 0.5%:
/// the library integrates the same steps), the coupled one lies below it and by more for the
/// stronger foam (the seed's conclusion: 0.306/0.331 and 0.0259/0.0311), and within 15% of
/// the seed's; the coupled run's energy balances (Eq 3.44: work of the blast = dissipated
/// under the shock chord + kinetic) within 1% throughout, the quasi-static area falls short of
/// the dissipation (Fig 3.11), and the gas loses exactly the work its pressure does on the
/// moving face.
#[test]
fn chapter_3_foams_coupled_against_uncoupled() {
    let mut ratios = Vec::new();
    for (m, seed_coupled, sigma0, rho, eps_d) in [
        ("al-foam-150", 0.306, 1e6, 150.0, 0.922),
        ("al-foam-350", 0.0259, 5e6, 350.0, 0.819),
    ] {
        let v = fsi(&["--material", m, "--length", "1m", "--tube", "sec3.6"]);
        let c = &v["coupled"];
        let coupled = c["l_cr_m"].as_f64().unwrap_or_else(|| panic!("{m}: {c:?}"));
        let uncoupled = v["uncoupled"]["l_cr_m"].as_f64().unwrap();
        let wall = &v["uncoupled"]["wall"];
        let mine = rppl_l_cr(
            &floats(&wall["t_s"]),
            &floats(&wall["pa"]),
            sigma0,
            rho,
            eps_d,
        );
        assert!(
            (uncoupled / mine - 1.0).abs() < 5e-3,
            "{m}: uncoupled {uncoupled} vs {mine} integrated here"
        );
        assert!(
            (coupled / seed_coupled - 1.0).abs() < 0.15,
            "{m}: coupled L_cr {coupled} vs the seed's {seed_coupled}"
        );
        assert!(
            uncoupled > 1.1 * coupled,
            "{m}: uncoupled {uncoupled} vs coupled {coupled}"
        );
        ratios.push(coupled / uncoupled);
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
    assert!(ratios[1] < ratios[0], "coupled/uncoupled {ratios:?}");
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
        // --out, as every command that writes a folder (the old --plot is taken too: the
        // design test uses its old --svg)
        "--out",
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
