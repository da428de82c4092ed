//! Every figure with its uncertainty (issue 52, `reduce::uncertainty`), checked against what
//! shares no code with the budget: the truth of twin shots whose instruments were drawn from
//! the distributions their records state (coverage), and a Monte Carlo over the same
//! reduction (the linear budget's `U`).
//!
//! The twin's truth is the physics' (the face's pressure and stress before any instrument),
//! so a figure's interval must cover the instruments' errors, the noise and the method's own
//! biases (the peak's reading, the filter's reading, the first crossing under noise).

mod common;
use blastlab::calibration::choose::CalibrationChoice;
use blastlab::calibration::store::Calibration;
use blastlab::compare::ModelSettings;
use blastlab::reduce::uncertainty::{keys, Method};
use blastlab::reduce::{self, ReduceSettings, ShotReduction, Window};
use std::path::PathBuf;
use std::sync::OnceLock;

/// 200 specimens (both foams, 80 to 320 mm, under the nozzle's three blasts: rectangular,
/// rising, enhanced and above-applied pulses), one shot of each, each with its own
/// instruments. One shot a specimen: the method's own biases (the peak's and the filter's
/// readings) are the same on every shot of one specimen, so five shots of 40 specimens
/// (as this test first had it) are 40 draws of them, not 200, and a 95% +- 3% coverage
/// cannot be told from 100% on 40 (0.95^40 = 13%).
const SPECIMENS: usize = 200;
const SEEDS: usize = 1;
/// The stated relative standard uncertainties of the transducers' and the gauges'
/// sensitivities (each shot's drawn from them), and of the rod factor (each shot reduced
/// with a factor drawn from it about the true one).
const SENSITIVITY_U: f64 = 0.01;
const GAUGE_U: f64 = 0.01;
const FACTOR_U: f64 = 0.005;

/// The i-th specimen: (blast, foam, length in mm).
fn specimen(i: usize) -> (&'static str, &'static str, usize) {
    (
        ["high", "mid", "low"][i % 3],
        ["cement-384", "cement-480"][(i / 3) % 2],
        80 + (i * 37) % 241,
    )
}

/// 200 twin shots, their instruments drawn per shot, made once for this file.
fn shots() -> &'static (tempfile::TempDir, Vec<PathBuf>) {
    static S: OnceLock<(tempfile::TempDir, Vec<PathBuf>)> = OnceLock::new();
    S.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let tube = |driver: &str| {
            format!("tube = {{ driver = \"{driver}\", driven = \"air:1bar:3.3m\", nozzle = \"8.9cm:4.5cm:20cm\", cells = 1000 }}\n")
        };
        let mut toml = format!(
            "[instruments]\nsensitivity_u_rel = {SENSITIVITY_U}\ngauge_u_rel = {GAUGE_U}\n\n\
             [blasts.high]\n{}[blasts.mid]\n{}[blasts.low]\n{}\n",
            tube("helium:20bar:0.1m"),
            tube("helium:17bar:0.1m"),
            tube("helium:14bar:0.1m")
        );
        let mut files = Vec::new();
        for i in 0..SPECIMENS {
            let (blast, material, length) = specimen(i);
            for k in 0..SEEDS {
                let id = format!("U{i:02}-{k}");
                toml += &format!(
                    "[[shot]]\nid = \"{id}\"\nkind = \"foam\"\nblast = \"{blast}\"\nmaterial = \"{material}\"\nlength = \"{length}mm\"\nseed = {}\nlayout = \"h5\"\n\n",
                    7000 + 10 * i + k
                );
                files.push(dir.path().join("out").join(format!("{id}.h5")));
            }
        }
        let scenario = dir.path().join("coverage.toml");
        std::fs::write(&scenario, toml).unwrap();
        blastlab::twin::run(&scenario, &dir.path().join("out")).unwrap();
        (dir, files)
    })
}

/// The reduction of shot `i`: with the rod factor drawn about the true one (the nominal
/// instruments', the truth's) from its stated uncertainty, and that uncertainty stated.
fn reduced(i: usize, method: Method) -> ShotReduction {
    let file = &shots().1[i];
    let t = blastlab::twin::truth::Truth::beside(file).unwrap();
    let mut rng = blastlab::numerics::rng::SplitMix64::new(900 + i as u64);
    let factor = t.rod.factor_pa_per_v * (1.0 + FACTOR_U * rng.normal());
    let calibration = Calibration {
        rod_id: "R1".into(),
        date: "2026-11-16".into(),
        factor_pa_per_v: factor,
        uncertainty_rel: FACTOR_U,
        ring_period_s: t.rod.ring_period_s,
        filter_window_s: t.rod.ring_period_s,
        reference: "P2".into(),
        consistent: true,
        blastlab_version: "test".into(),
        shots: Vec::new(),
        rod: None,
    };
    let settings = ReduceSettings {
        calibration: CalibrationChoice::Made {
            calibration: Box::new(calibration),
            source: format!("drawn about the twin's factor by {FACTOR_U}"),
        },
        window: Window::Auto,
        models: ModelSettings::none(),
        uncertainty: method,
        ..ReduceSettings::default()
    };
    reduce::shot_file(file, None, &settings).unwrap()
}

/// The stated k = 2 intervals against the twin's truth over 200 shots whose sensitivities
/// and rod factor were drawn from the uncertainties stated for them (and whose noise is the
/// twin's own): for the applied peak, impulse and duration, the plateau and the
/// transmitted peak and impulse and the enhancement ratio the interval covers the truth
/// 95% +- 3% of the time (a budget too small fails, and one too large). Found when written:
/// 188, 188, 195, 192, 192, 191 and 196 of 200. With five shots of each of 40 specimens
/// and the filter's reading of a maximum taken as a standard uncertainty (as this test and
/// the budget first had them) the ratio covered 200 of 200. The shots' verdicts against
/// the truth's: 0 of 395 near certain ones wrong; 5 open ones (1 enhanced, 2.7 expected).
#[test]
fn the_stated_intervals_cover_the_truth_95_percent_of_the_time() {
    let (_, files) = shots();
    assert_eq!(files.len(), 200);
    let reductions: Vec<(ShotReduction, blastlab::twin::truth::Truth)> = (0..files.len())
        .map(|i| {
            (
                reduced(i, Method::Linear),
                blastlab::twin::truth::Truth::beside(&files[i]).unwrap(),
            )
        })
        .collect();
    type Pick = fn(&blastlab::twin::truth::Truth) -> Option<f64>;
    let figures: [(&str, Pick); 7] = [
        (keys::APPLIED_PEAK, |t| Some(t.applied.peak_pa)),
        (keys::APPLIED_IMPULSE, |t| Some(t.applied.impulse_pa_s)),
        (keys::APPLIED_DURATION, |t| {
            Some(t.applied.positive_duration_s)
        }),
        (keys::PLATEAU, |t| t.transmitted.as_ref()?.plateau_pa),
        (keys::TRANSMITTED_PEAK, |t| {
            Some(t.transmitted.as_ref()?.peak_pa)
        }),
        (keys::TRANSMITTED_IMPULSE, |t| {
            Some(t.transmitted.as_ref()?.positive_impulse_pa_s)
        }),
        (keys::ENHANCEMENT, |t| {
            t.transmitted.as_ref()?.enhancement_ratio
        }),
    ];
    let mut table = String::new();
    let mut failures = Vec::new();
    for (key, truth) in figures {
        let (mut inside, mut n) = (0usize, 0usize);
        for (r, t) in &reductions {
            let b = r.uncertainty.as_ref().unwrap();
            let (Some(f), Some(want)) = (b.figure(key), truth(t)) else {
                continue;
            };
            // every source the records state is in the budget: nothing is missing
            assert!(f.missing.is_empty(), "{key}: {:?}", f.missing);
            n += 1;
            if (f.value - want).abs() <= f.expanded {
                inside += 1;
            }
        }
        table += &format!("{key}: {inside}/{n}\n");
        // 95% +- 3% of the shots that have the figure; 150 shots at least have each
        let too_small = 100 * inside < 92 * n;
        let too_large = 100 * inside > 98 * n;
        if n < 150 || too_small || too_large {
            failures.push(format!("{key}: {inside}/{n}"));
        }
    }
    // the filter's reading of a maximum is a bound (reduce::uncertainty's module doc): the
    // ratio's error (its scales cancel) within the rectangle's half-width on most shots
    let (mut within, mut n) = (0usize, 0usize);
    for (r, t) in &reductions {
        let (Some(f), Some(want)) = (
            r.uncertainty.as_ref().unwrap().figure(keys::ENHANCEMENT),
            t.transmitted.as_ref().and_then(|x| x.enhancement_ratio),
        ) else {
            continue;
        };
        let h = f
            .terms
            .iter()
            .find(|t| t.source == "the filter's reading")
            .map_or(0.0, |t| t.value * 3f64.sqrt());
        let rest = f
            .terms
            .iter()
            .filter(|t| t.source != "the filter's reading")
            .map(|t| t.value * t.value)
            .sum::<f64>()
            .sqrt();
        n += 1;
        if (f.value - want).abs() <= h + 2.0 * rest {
            within += 1;
        }
    }
    table += &format!("enhancement within the filter's bound (+ 2 u of the rest): {within}/{n}\n");
    if 100 * within < 95 * n {
        failures.push(format!("the filter's bound: {within}/{n}"));
    }
    // each shot's verdicts against the truth's: a verdict stated as near certain (its
    // probability beyond 2.5% or 97.5%) is wrong on at most 5% of the shots, and of the
    // shots in between the expected number that are enhanced is the number that are
    let (mut sure, mut wrong, mut open, mut expect, mut var, mut are) = (0, 0, 0, 0.0, 0.0, 0);
    for (r, t) in &reductions {
        let (Some(v), Some(tt)) = (
            r.transmitted.as_ref().and_then(|x| x.verdicts),
            t.transmitted.as_ref(),
        ) else {
            continue;
        };
        for (p, truth) in [
            (v.enhanced, tt.enhanced),
            (v.above_applied, tt.above_applied),
        ] {
            if !(0.025..=0.975).contains(&p) {
                sure += 1;
                if (p > 0.5) != truth {
                    wrong += 1;
                }
            } else {
                open += 1;
                expect += p;
                var += p * (1.0 - p);
                are += usize::from(truth);
            }
        }
    }
    table += &format!(
        "verdicts: {wrong} of {sure} near certain wrong; {are} of {open} open ones true, {expect:.1} expected\n"
    );
    if 100 * wrong > 5 * sure || (are as f64 - expect).abs() > 3.0 * var.sqrt() + 1.0 {
        failures.push("verdicts".into());
    }
    println!("{table}");
    assert!(failures.is_empty(), "{failures:?}\n{table}");
}

/// The linear budget's `U` against a Monte Carlo of 4000 draws over the same reduction,
/// where the figures are near-linear in their sources: within 10% of each other (the
/// Monte Carlo's own error is 1 / sqrt(2 x 4000) = 1.1%). The duration, whose zero crossing
/// under noise is not linear, is left out.
#[test]
fn the_linear_budget_agrees_with_a_monte_carlo_of_the_reduction() {
    for i in [0, 16] {
        let file = &shots().1[i];
        let lin = reduced(i, Method::Linear);
        let mc = reduced(
            i,
            Method::MonteCarlo {
                draws: 4000,
                seed: 1,
            },
        );
        let (bl, bm) = (lin.uncertainty.unwrap(), mc.uncertainty.unwrap());
        for key in [
            keys::APPLIED_PEAK,
            keys::APPLIED_IMPULSE,
            keys::PLATEAU,
            keys::TRANSMITTED_PEAK,
            keys::TRANSMITTED_IMPULSE,
            keys::IMPULSE_RATIO,
        ] {
            let (a, b) = (bl.expanded(key).unwrap(), bm.expanded(key).unwrap());
            assert!(
                (b / a - 1.0).abs() < 0.10,
                "{}: {key}: linear {a}, Monte Carlo {b}",
                file.display()
            );
        }
        // the same figures either way: the method changes only U
        assert_eq!(lin.applied.unwrap().peak_pa, mc.applied.unwrap().peak_pa);
    }
}

/// `reduce --json` carries each figure's U (k = 2) beside it and the budget; a factor given
/// by hand has a zero term that says so, and sources a record does not state are listed as
/// missing (the bundled fixtures state no sensitivity uncertainty).
#[test]
fn the_json_carries_each_u_and_says_what_is_missing() {
    let f = common::fixture("twin/F384-L200.mcap");
    let f = f.to_str().unwrap();
    let (code, out, err) = common::blastlab(&[
        "reduce", f, "--factor", "6.13e5", "--models", "none", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // one record: its reduction itself (several: under "shots")
    let s = if v["shots"].is_array() {
        &v["shots"][0]
    } else {
        &v
    };
    let budget = &s["uncertainty"];
    assert_eq!(budget["k"], 2.0);
    let fig = |key: &str| {
        budget["figures"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["figure"] == key)
            .unwrap_or_else(|| panic!("{key}"))
            .clone()
    };
    for (path, key) in [
        (("applied", "peak_uncertainty_pa"), keys::APPLIED_PEAK),
        (
            ("applied", "impulse_uncertainty_pa_s"),
            keys::APPLIED_IMPULSE,
        ),
        (("transmitted", "plateau_uncertainty_pa"), keys::PLATEAU),
        (
            ("transmitted", "impulse_uncertainty_pa_s"),
            keys::TRANSMITTED_IMPULSE,
        ),
    ] {
        assert_eq!(s[path.0][path.1], fig(key)["expanded"], "{key}");
        let shares: f64 = fig(key)["terms"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["share"].as_f64().unwrap())
            .sum();
        assert!((shares - 1.0).abs() < 1e-9, "{key}: shares sum to {shares}");
    }
    let peak = fig(keys::APPLIED_PEAK);
    assert!(peak["missing"][0]
        .as_str()
        .unwrap()
        .contains("P1 sensitivity: not stated"));
    let factor = fig(keys::FACTOR);
    assert_eq!(factor["expanded"], 0.0);
    assert!(factor["terms"][0]["basis"]
        .as_str()
        .unwrap()
        .starts_with("0: given with --factor"));
    // a bad method is refused with exit 2, naming the flag
    let (code, _, err) =
        common::blastlab(&["reduce", f, "--factor", "6.13e5", "--uncertainty", "mc:5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--uncertainty"), "{err}");
}

/// The rod factor's stated uncertainty (the calibration's: its shots' spread and the fit's
/// systematic share) against the twin's factor, over 200 calibrations of three direct shots
/// each (as the bundled campaign's), under Friedlander blasts of 0.6 to 2 MPa and 2 to 6 ms
/// whose transducers were drawn from their stated 1% (the reference P2's error enters the
/// factor whole). Each calibration's k = 2 interval covers the truth 95% +- 3% of the time.
/// Found when written: 193 of 200 (196 under 3 to 9 ms blasts, where the misses were three
/// shots that agreed by chance: a spread of 0.14% against a common error of 0.86%, three
/// shots' spread being itself uncertain); the factors read 0.33% high on average (sd
/// 0.54%), inside the U of almost every calibration.
#[test]
fn the_rod_factors_stated_uncertainty_covers_the_twins_factor() {
    const CALIBRATIONS: usize = 200;
    let dir = tempfile::tempdir().unwrap();
    let mut toml = format!("[instruments]\nsensitivity_u_rel = {SENSITIVITY_U}\n\n");
    for c in 0..CALIBRATIONS {
        for k in 0..3 {
            let (p, t) = (0.6 + 0.07 * ((c * 3 + k) % 21) as f64, 2 + (c + 2 * k) % 5);
            toml += &format!(
                "[blasts.b{c}_{k}]\npulse = \"friedlander:{p:.2}MPa:{t}ms:1.0\"\n\
                 [[shot]]\nid = \"C{c:03}-{k}\"\nkind = \"direct\"\nblast = \"b{c}_{k}\"\nduration = \"{}ms\"\nseed = {}\nlayout = \"csv\"\n\n",
                t + 2,
                50_000 + 10 * c + k
            );
        }
    }
    let scenario = dir.path().join("calibrations.toml");
    std::fs::write(&scenario, toml).unwrap();
    let out = dir.path().join("out");
    blastlab::twin::run(&scenario, &out).unwrap();
    let (mut inside, mut n, mut worst) = (0usize, 0usize, 0.0f64);
    for c in 0..CALIBRATIONS {
        let files: Vec<PathBuf> = (0..3)
            .map(|k| out.join(format!("C{c:03}-{k}.csv")))
            .collect();
        let truth = blastlab::twin::truth::Truth::beside(&files[0]).unwrap();
        let fit = blastlab::calibration::fit::fit_named_rod(&files, "R1", "P2", Window::Auto, None)
            .unwrap();
        let f = &fit.combined;
        let z = (f.factor_pa_per_v / truth.rod.factor_pa_per_v - 1.0) / f.uncertainty_rel;
        worst = worst.max(z.abs());
        n += 1;
        if z.abs() <= 2.0 {
            inside += 1;
        }
    }
    println!("rod factor: {inside}/{n} (largest |error| / u: {worst:.2})");
    assert!(
        100 * inside >= 92 * n && 100 * inside <= 98 * n,
        "rod factor: {inside}/{n}"
    );
}
