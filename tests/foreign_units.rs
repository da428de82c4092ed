//! A pressure column in a physical unit is converted to pascals before any figure: a tube's
//! shot written with its pressures in kPa gives 40 MPa, not 40 kPa (the bug of a `kPa`
//! column read as Pa), and the same shot written in Pa, kPa, MPa, bar, psi and atm gives the
//! same figures to 1e-6. The truth is the form the test writes: a Friedlander pulse on P1
//! (Eq 2.1's form, peak 40 MPa, 2 ms, b = 1.2) and a smaller one on P2 earlier.

mod common;
use common::*;

const FS: f64 = 625e3;
const PRE: usize = 1500;
const N: usize = 6000;

/// Noise of a transducer (20 kPa, 0.05% of the peak), the same in every file: a test
/// generator of its own (SplitMix64, uniform), so a figure's rounding does not hang on a
/// noise-free record's ties.
fn noise(k: usize, ch: u64) -> f64 {
    let mut v = (k as u64 * 2 + ch).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    v ^= v >> 31;
    ((v >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 20e3
}

/// P1 and P2 in Pa at sample k.
fn pressures(k: usize) -> (f64, f64) {
    let t = (k as f64 - PRE as f64) / FS;
    let f = |t: f64, p: f64, td: f64| {
        if (0.0..td).contains(&t) {
            p * (1.0 - t / td) * (-1.2 * t / td).exp()
        } else {
            0.0
        }
    };
    (
        f(t, 40e6, 2e-3) + noise(k, 0),
        f(t + 1.3e-4, 15e6, 2e-3) + noise(k, 1),
    )
}

/// The shot as a tube DAQ exports it: a names row, a units row, pressures in `unit`.
fn write(dir: &std::path::Path, unit: &str, per_unit_pa: f64) -> std::path::PathBuf {
    let mut text = format!("Time;P1;P2\ns;{unit};{unit}\n");
    for k in 0..N {
        let (p1, p2) = pressures(k);
        let t = (k as f64 - PRE as f64) / FS;
        text += &format!(
            "{t:.10e};{:.9e};{:.9e}\n",
            p1 / per_unit_pa,
            p2 / per_unit_pa
        );
    }
    let p = dir.join(format!("shot-{}.txt", unit.replace('/', "_")));
    std::fs::write(&p, text).unwrap();
    p
}

fn filter_json(p: &std::path::Path, dir: &std::path::Path) -> serde_json::Value {
    let out = dir.join(format!(
        "{}.filtered.h5",
        p.file_stem().unwrap().to_string_lossy()
    ));
    let (code, stdout, err) = blastlab(&[
        "filter",
        p.to_str().unwrap(),
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&stdout).unwrap()
}

#[test]
fn a_kpa_column_gives_megapascals_and_every_unit_the_same_figures() {
    let dir = tempfile::tempdir().unwrap();
    let kpa = filter_json(&write(dir.path(), "kPa", 1e3), dir.path());
    let f = &kpa["friedlander"];
    let peak = f["peak_pa"].as_f64().unwrap();
    assert!(
        (peak / 40e6 - 1.0).abs() < 0.01,
        "the kPa shot's Friedlander peak {peak} Pa, the truth 40 MPa"
    );
    // the written form's impulse: p td (1/b - (1 - e^-b)/b^2)
    let b: f64 = 1.2;
    let impulse = 40e6 * 2e-3 * (1.0 / b - (1.0 - (-b).exp()) / (b * b));
    let got = f["impulse_pa_s"].as_f64().unwrap();
    assert!(
        (got / impulse - 1.0).abs() < 0.01,
        "{got} against {impulse}"
    );
    for (unit, per) in [
        ("Pa", 1.0),
        ("MPa", 1e6),
        ("bar", 1e5),
        ("psi", 6894.757293168361),
        ("atm", 101_325.0),
    ] {
        let other = filter_json(&write(dir.path(), unit, per), dir.path());
        for key in [
            "peak_pa",
            "impulse_pa_s",
            "duration_s",
            "decay",
            "arrival_s",
        ] {
            let (a, b) = (
                kpa["friedlander"][key].as_f64().unwrap(),
                other["friedlander"][key].as_f64().unwrap(),
            );
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1e-12),
                "{unit}: friedlander.{key} {b} against the kPa shot's {a}"
            );
        }
    }
}

#[test]
fn info_says_how_a_physical_unit_reaches_si() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "psi", 6894.757293168361);
    let (code, out, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("-> channel P1 (psi, x6894.757293168361 to Pa before any figure)"),
        "{out}"
    );
    // an unknown unit is refused naming its column, never relabelled
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replacen("s;psi;psi", "s;psi;furlong", 1);
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("line 2") && err.contains("column 3 (P2)") && err.contains("furlong"),
        "{err}"
    );
}

/// A time column whose steps truly vary (an adaptive solver's output: 1 us steps, then 2 us)
/// is refused at the row where they change, pointing to `--resample`; with it, the channels
/// are interpolated onto the asked clock: a ramp of 1000 V/s reads 1000 t at every new
/// sample (linear interpolation is exact on a line).
#[test]
fn varying_steps_are_refused_unless_resampled_on_request() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("Time;P1\ns;V\n");
    let mut t = 0.0f64;
    for k in 0..200 {
        text += &format!("{t:.9e};{:.9e}\n", 1000.0 * t);
        t += if k < 100 { 1e-6 } else { 2e-6 };
    }
    let p = dir.path().join("adaptive.txt");
    std::fs::write(&p, text).unwrap();
    let (code, _, err) = blastlab(&["info", p.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--resample") && err.contains("(time)"),
        "{err}"
    );
    let out = dir.path().join("uniform.h5");
    let (code, stdout, err) = blastlab(&[
        "import",
        p.to_str().unwrap(),
        out.to_str().unwrap(),
        "--resample",
        "1MHz",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("resampled as asked"), "{stdout}");
    let rec = blastlab::record::read_record(&out).unwrap().record;
    assert_eq!(rec.sample_rate_hz(), 1e6);
    let x = &rec.channel("P1").unwrap().samples;
    // 100 us at 1 us steps and 99 steps of 2 us: 298 us, 299 samples
    assert_eq!(x.len(), 299);
    for (k, &v) in x.iter().enumerate() {
        let want = 1000.0 * k as f64 * 1e-6;
        assert!(
            (v as f64 - want).abs() <= 1e-6 * want.max(1e-3),
            "sample {k}: {v} for {want}"
        );
    }
}
