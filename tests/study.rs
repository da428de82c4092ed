//! `blastlab study` (issue 52): the answer against the design method's closed forms, the
//! runs kept between studies, and bad study files refused with the file and the place.

use std::path::Path;
use std::process::Command;

fn blastlab(args: &[&str], dir: &Path) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Eq 6.6 (p_sigma >= 2) and its other branch, written out from the seed.
fn l_cr(p0: f64, i0: f64, rho: f64, eps_d: f64, sigma0: f64) -> f64 {
    let ps = p0 / sigma0;
    let il = i0 / (rho * eps_d * sigma0).sqrt();
    if ps <= 1.0 {
        0.0
    } else if ps < 2.0 {
        4.0 / 3f64.sqrt() * il * (1.0 - 1.0 / ps).powf(1.5) / ps.sqrt()
    } else {
        il * (1.0 - 4.0 / (3.0 * ps)).sqrt()
    }
}

#[test]
fn an_rppl_study_answers_eq_6_6_with_the_band_of_the_scatter_and_keeps_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("foam.toml"),
        "rho_kg_m3 = 480.0\nsigma0_pa = 0.63e6\neps_d = 0.63\nuncertainty = { sigma0_pa = 0.05 }\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "[study]\nlengths = [\"50mm\", \"150mm\"]\n[threats]\nloads = [\"1.0MPa:1.5kPa.s\", \"3MPa:2kPa.s\", \"0.5MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"foam.toml\"\n",
    )
    .unwrap();
    let (code, out, err) = blastlab(&["study", "s.toml", "--json"], dir.path());
    assert_eq!(code, 0, "{err}");
    let a: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &a["foams"][0];
    let mut longest: f64 = 0.0;
    for (t, (p0, i0)) in f["threats"].as_array().unwrap().iter().zip([
        (1.0e6, 1500.0),
        (3e6, 2000.0),
        (0.5e6, 1000.0),
    ]) {
        let want = l_cr(p0, i0, 480.0, 0.63, 0.63e6);
        longest = longest.max(want);
        let got = t["l_cr_m"]["nominal"].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.max(1e-3),
            "{got} vs {want}"
        );
        // the probability a length suffices is the share of draws whose L_cr it covers:
        // with sigma0 normal by 5%, P(L_cr(sigma0) <= L) from the formula's inverse
        for l in t["lengths"].as_array().unwrap() {
            let length = l["length_m"].as_f64().unwrap();
            let p = l["suffices_probability"].as_f64().unwrap();
            // L_cr falls as sigma0 rises: L_cr <= L for sigma0 above the root of L_cr = L
            let root = {
                let (mut lo, mut hi) = (0.3e6, 2e6);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if l_cr(p0, i0, 480.0, 0.63, mid) > length {
                        lo = mid
                    } else {
                        hi = mid
                    }
                }
                0.5 * (lo + hi)
            };
            let z = (root / 0.63e6 - 1.0) / 0.05;
            let want = 0.5 * libm_erfc(z / 2f64.sqrt());
            let n = f["draws"].as_f64().unwrap();
            // a share of n draws scatters by sqrt(p (1 - p) / n); 4 of that, and 1/n
            let tol = 4.0 * (want * (1.0 - want) / n).sqrt() + 1.0 / n;
            assert!(
                (p - want).abs() <= tol,
                "{length}: P {p} vs {want} (tol {tol})"
            );
        }
    }
    let req = f["required_length_m"]["nominal"].as_f64().unwrap();
    assert!((req / longest - 1.0).abs() < 1e-9);
    // sigma0 is the only parameter stated: it explains the whole band
    let rank = &f["required_length_m"]["spread"]["ranking"][0];
    assert_eq!(rank["parameter"], "sigma0_pa");
    assert!(rank["share"].as_f64().unwrap() > 0.999);
    // the second study makes no run: all of them were kept
    let (code, out2, err) = blastlab(&["study", "s.toml", "--json"], dir.path());
    assert_eq!(code, 0);
    assert_eq!(out2, out, "the same bytes from the cache");
    assert!(err.contains(" 0 made, "), "{err}");
    assert!(dir.path().join(".blastlab-cache/study").is_dir());
    // and with an output folder: the answer, the runs, the chart
    let (code, _, err) = blastlab(&["study", "s.toml", "--out", "o"], dir.path());
    assert_eq!(code, 0, "{err}");
    let runs = std::fs::read_to_string(dir.path().join("o/runs.csv")).unwrap();
    assert_eq!(
        runs.lines().count(),
        2 + f["draws"].as_u64().unwrap() as usize
    );
    assert!(dir.path().join("o/required_length.svg").is_file());
}

/// The complementary error function to 1e-7 (Abramowitz and Stegun 7.1.26 for erf).
fn libm_erfc(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let y = t
        * (0.254829592
            + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))))
        * (-x * x).exp();
    if x >= 0.0 {
        y
    } else {
        2.0 - y
    }
}

#[test]
fn bad_studies_are_refused_naming_the_file_and_the_place() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("[study]\nmodel = \"fem\"\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"cement-384\"\n", "study.model"),
        ("[study]\n[threats]\ncharges = [\"10kg\"]\n[[foams]]\nmaterial = \"cement-384\"\n", "threats.standoffs"),
        ("[study]\n[threats]\ncharges = [\"10kg\"]\nstandoffs = \"5m..1m:3\"\n[[foams]]\nmaterial = \"cement-384\"\n", "threats.standoffs"),
        ("[study]\n[threats]\nloads = [\"1MPa\"]\n[[foams]]\nmaterial = \"cement-384\"\n", "threats.loads[0]"),
        ("[study]\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"unobtainium\"\n", "foams[0].material"),
        ("[study]\nmodel = \"fv\"\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"al-foam-150\"\n", "foams[0].material"),
        ("[study]\nlengths = [\"-1mm\"]\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"cement-384\"\n", "study.lengths[0]"),
        ("[study]\n[threats]\n[[foams]]\nmaterial = \"cement-384\"\n", "threats"),
        // 60 blasts x 2 foams x 6 lengths at 800 cells: refused up front
        ("[study]\nmodel = \"fv\"\ncells = 800\nlengths = [\"1m\", \"2m\", \"3m\", \"4m\", \"5m\", \"6m\"]\n[threats]\ncharges = [\"100kg\", \"500kg\", \"1000kg\"]\nstandoffs = \"3m..30m:10\"\n[[foams]]\nmaterial = \"cement-384\"\n[[foams]]\nmaterial = \"cement-480\"\n", "finite-volume cell updates"),
        ("[study]\nmax_cell_updates = -1\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"cement-384\"\n", "study.max_cell_updates"),
    ];
    for (k, (text, place)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{k}.toml"));
        std::fs::write(&p, text).unwrap();
        let (code, out, err) = blastlab(&["study", p.to_str().unwrap()], dir.path());
        assert_eq!(code, 2, "{k}: {err}");
        assert!(
            err.contains(&format!("bad{k}.toml")) && err.contains(place),
            "{k}: {err}"
        );
        assert!(out.is_empty() && !err.contains("panicked"), "{k}");
    }
}

#[test]
fn dask_without_a_python_to_drive_it_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "[study]\n[threats]\nloads = [\"1MPa:1kPa.s\"]\n[[foams]]\nmaterial = \"cement-384\"\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_blastlab"))
        .args(["study", "s.toml", "--dask", "tcp://127.0.0.1:9"])
        .env("BLASTLAB_PYTHON", dir.path().join("no-python"))
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("BLASTLAB_PYTHON") && err.contains("no-python"),
        "{err}"
    );
}
