//! `reduce` and `campaign` as library functions: a second twin campaign (other seeds, rod,
//! factor, ring and blasts than `fixtures/twin`), a shot built from closed forms, the
//! stored calibration against `--factor`, a campaign with no direct shot, and the seed's
//! Sec 5.6.2 reflection of the compaction front.
//!
//! Agreement with the twin is regression (the twin shares the analysis code); every figure
//! is also checked against a calculation written here from the seed: the closed-form shot
//! (impulses, plateau, duration, enhancement), the bracket rule applied to the truth's own
//! histories, Eq 5.7 by an independent bisection on Eq 4.1.

mod common;
use blastlab::calibration::choose::CalibrationChoice;
use blastlab::calibration::store::{self, Calibration};
use blastlab::campaign::{self, CampaignCalibration, CampaignInput, CampaignSettings};
use blastlab::compare::ModelSettings;
use blastlab::error::Blame;
use blastlab::record::{read_record, Channel, ChannelKind, Meta, Record};
use blastlab::reduce::{self, ReduceSettings, Window};
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The second campaign, made once for this file, and a rods folder with its R2.
fn second() -> &'static (tempfile::TempDir, PathBuf, PathBuf) {
    static C: OnceLock<(tempfile::TempDir, PathBuf, PathBuf)> = OnceLock::new();
    C.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let recs = dir.path().join("shots");
        blastlab::twin::run(&root().join("tests/data/campaign2.toml"), &recs).unwrap();
        let rods = dir.path().join("rods");
        std::fs::create_dir_all(&rods).unwrap();
        // the rod the twin was told to use: the seed's with a 3.6 mm head
        let r2 = blastlab::lab::rods::R1
            .replace("rod_id = \"R1\"", "rod_id = \"R2\"")
            .replace("length_m = 0.003,", "length_m = 0.0036,")
            .replace("length_m = 0.0655,", "length_m = 0.0649,");
        std::fs::write(rods.join("R2.toml"), r2).unwrap();
        (dir, recs, rods)
    })
}

fn truth_in(dir: &Path, id: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{id}.truth.json"))).unwrap())
        .unwrap()
}

/// The bracket rule of Sec 5.4.1, written here: above the longest specimen with the
/// effect, below the shortest without it.
fn bracket_of(series: &[(f64, bool)]) -> Option<[f64; 2]> {
    let lo = series
        .iter()
        .filter(|s| s.1)
        .map(|s| s.0)
        .fold(f64::NAN, f64::max);
    let hi = series
        .iter()
        .filter(|s| !s.1)
        .map(|s| s.0)
        .fold(f64::NAN, f64::min);
    (lo.is_finite() && hi.is_finite() && lo < hi).then_some([lo, hi])
}

/// On the second campaign: the factor within 1% of the twin's, every foam shot's plateau
/// within 3% and impulses within 2% of the truth, the enhancement flags and regimes the
/// truth's, and the groups' brackets those the truth's flags give.
#[test]
fn the_second_twin_campaign_is_recovered() {
    let (_d, recs, rods) = second();
    let settings = CampaignSettings {
        rods_dir: Some(rods.clone()),
        calibration: CampaignCalibration::Auto {
            store: PathBuf::from("/nonexistent"),
        },
        ..CampaignSettings::default()
    };
    let input = CampaignInput::discover(recs).unwrap();
    let r = campaign::run(&input, &settings).unwrap();
    let t_rod = truth_in(recs, "R2-D1")["rod"].clone();
    let want = t_rod["factor_pa_per_v"].as_f64().unwrap();
    assert_eq!(r.rods.len(), 1);
    let got = r.rods[0].fit.combined.factor_pa_per_v;
    assert!((got / want - 1.0).abs() < 0.01, "factor {got} vs {want}");
    eprintln!("factor {:+.2}% of the twin's", 100.0 * (got / want - 1.0));
    let ring = r.rods[0].fit.ring_period_s.unwrap();
    let want_ring = t_rod["ring_period_s"].as_f64().unwrap();
    assert!(
        (ring / want_ring - 1.0).abs() < 0.02,
        "ring {ring} vs {want_ring}"
    );
    // the R2 head: 66.6 us, not R1's 64.2
    assert!(ring > 65.5e-6, "{ring}");
    let mut foam = 0;
    for s in r
        .shots
        .iter()
        .filter(|s| s.kind == blastlab::record::ShotKind::Foam)
    {
        let id = &s.shot_id;
        let t = truth_in(recs, id);
        let (tr, tt) = (s.transmitted.as_ref().unwrap(), &t["transmitted"]);
        let close = |got: f64, want: &Value, tol: f64, what: &str| {
            let want = want.as_f64().unwrap();
            eprintln!(
                "{id} {what}: {:+.2}% of the truth",
                100.0 * (got / want - 1.0)
            );
            assert!(
                (got / want - 1.0).abs() < tol,
                "{id} {what}: {got} vs {want} ({:+.2}%)",
                100.0 * (got / want - 1.0)
            );
        };
        close(tr.plateau_pa.unwrap(), &tt["plateau_pa"], 0.03, "plateau");
        // and against a closed form that shares no code with the twin's solver: the elastic
        // precursor reflected at a rigid end, Eq 5.4 solved on the envelope (Sec 5.6.1; the
        // rod is ~40 times stiffer than the foam, so its end is nearly rigid)
        let env = blastlab::lab::materials::resolve(&s.specimen.as_ref().unwrap().material)
            .unwrap()
            .envelope
            .unwrap();
        let eq54 = blastlab::physics::exact::wall_reflection::reflected_precursor(&env);
        let p = tr.plateau_pa.unwrap();
        eprintln!(
            "{id} plateau against Eq 5.4: {:+.2}%",
            100.0 * (p / eq54 - 1.0)
        );
        assert!(
            (p / eq54 - 1.0).abs() < 0.03,
            "{id}: plateau {p} vs Eq 5.4 {eq54}"
        );
        close(
            s.applied.as_ref().unwrap().impulse_pa_s,
            &t["applied"]["impulse_pa_s"],
            0.02,
            "applied impulse",
        );
        close(
            tr.impulse_pa_s,
            &tt["positive_impulse_pa_s"],
            0.02,
            "transmitted impulse",
        );
        assert_eq!(Value::Bool(tr.enhanced), tt["enhanced"], "{id}");
        assert_eq!(tr.regime.as_str(), tt["regime"].as_str().unwrap(), "{id}");
        // the transmitted figures carry the calibration's uncertainty
        assert_eq!(
            tr.uncertainty_rel,
            Some(r.rods[0].fit.combined.uncertainty_rel)
        );
        assert_eq!(s.calibration.rod_id.as_deref(), Some("R2"));
        foam += 1;
    }
    assert_eq!(foam, 7);
    // the groups: materials under the strong blast, bracketed as the truth's flags say
    for (material, ids) in [
        ("cement-384", ["C384-L90", "C384-L210", "C384-L380"]),
        ("cement-480", ["C480-L65", "C480-L120", "C480-L200"]),
    ] {
        let g = r
            .groups
            .iter()
            .find(|g| g.material == material && g.shots.len() == 3)
            .unwrap_or_else(|| panic!("no 3-shot group of {material}: {:?}", r.groups));
        assert_eq!(g.shots, ids.map(String::from).to_vec(), "ordered by length");
        let flags = |key: &str| -> Vec<(f64, bool)> {
            ids.iter()
                .map(|id| {
                    let t = truth_in(recs, id);
                    let tt = &t["transmitted"];
                    (
                        t["specimen"]["length_m"].as_f64().unwrap(),
                        tt[key].as_bool().unwrap(),
                    )
                })
                .collect()
        };
        let want_cr = bracket_of(&flags("enhanced"));
        let want_th = bracket_of(&flags("above_applied"));
        assert!(
            want_cr.is_some() && want_th.is_some(),
            "{material}: a weak series"
        );
        assert_eq!(g.l_cr_bracket_m, want_cr, "{material}");
        assert_eq!(g.l_th_bracket_m, want_th, "{material}");
        let fv = g.model_l_cr_m.fv.unwrap();
        let [lo, hi] = want_cr.unwrap();
        assert!(
            lo < fv && fv < hi,
            "{material}: FV L_cr {fv} outside {lo}..{hi}"
        );
        // the RPPL's L_cr under the group's blast, from Eqs 3.9-3.11 of the load: below L_cr
        let rppl = g.model_l_cr_m.rppl.unwrap();
        assert!(rppl > 0.0 && rppl < hi, "{material}: RPPL L_cr {rppl}");
    }
}

const FS: f64 = 625e3;
const N: usize = 10_000;
const TRIGGER: usize = 1250;
const FACTOR: f64 = 6.0e5;

/// A shot built from closed forms: P1 an incident step of 0.3 MPa for 40 us, then the
/// reflected Friedlander P = 1 MPa, Td = 8 ms, b = 1; the transmitted stress S = 0.45 MPa
/// from 1 ms after the reflection for 3 ms, then (`second`) a jump to `second` x S for 1 ms,
/// then a linear fall to zero over 5 ms; the rod rings at 64 us on top, decaying over 2 ms;
/// four gauges at +-5% spread (their mean is the stress / FACTOR).
fn closed_form_record(second: Option<f64>) -> Record {
    let dt = 1.0 / FS;
    let t = |i: usize| (i as f64 - TRIGGER as f64) * dt;
    let (t_inc, t_ref) = (0.2e-3, 0.24e-3);
    let fried = |tau: f64| 1e6 * (1.0 - tau / 8e-3) * (-tau / 8e-3).exp();
    let p1: Vec<f32> = (0..N)
        .map(|i| {
            let x = t(i);
            let p = if x >= t_ref {
                fried(x - t_ref)
            } else if x >= t_inc {
                0.3e6
            } else {
                0.0
            };
            (p / 4e5) as f32
        })
        .collect();
    let s = 0.45e6;
    let ts = t_ref + 1e-3;
    let sigma = |x: f64| -> f64 {
        let tau = x - ts;
        if tau < 0.0 {
            return 0.0;
        }
        let (extra, k) = match second {
            Some(k) => (1e-3, k),
            None => (0.0, 1.0),
        };
        let base = if tau < 3e-3 {
            s
        } else if tau < 3e-3 + extra {
            k * s
        } else {
            let f = (tau - 3e-3 - extra) / 5e-3;
            k * s * (1.0 - f).max(0.0)
        };
        base + 0.2 * s * (std::f64::consts::TAU * tau / 64e-6).sin() * (-tau / 2e-3).exp()
    };
    let mut meta = Meta::new();
    for (k, v) in [
        ("shot_id", "CF1"),
        ("kind", "foam"),
        ("rod_id", "R1"),
        ("date", "2026-12-05T10:00:00+00:00"),
        ("specimen.material", "cement-384"),
    ] {
        meta.set(k, v);
    }
    meta.set("sample_rate_hz", FS);
    meta.set("trigger_sample", TRIGGER as i64);
    meta.set("specimen.length_mm", 200.0);
    let mut channels = Vec::new();
    let mut c = Channel::new("P1", p1);
    c.kind = ChannelKind::Pressure;
    c.sensitivity_pa_per_v = Some(4e5);
    channels.push(c);
    for k in 0..4 {
        let spread = 1.0 + 0.05 * (k as f64 * std::f64::consts::FRAC_PI_2).cos();
        let g: Vec<f32> = (0..N)
            .map(|i| (sigma(t(i)) / FACTOR * spread) as f32)
            .collect();
        let mut c = Channel::new(format!("SG{}", k + 1), g);
        c.kind = ChannelKind::Strain;
        channels.push(c);
    }
    Record { meta, channels }
}

fn closed_form_settings() -> ReduceSettings {
    ReduceSettings {
        calibration: CalibrationChoice::Factor(FACTOR),
        window: Window::Seconds(64e-6),
        models: ModelSettings::none(),
        ..ReduceSettings::default()
    }
}

/// The closed forms: the applied impulse P Td (1/b - (1 - e^-b)/b^2) from the reflected
/// arrival (the incident step excluded), its positive duration Td; the plateau S, lasting
/// from the rise until 10% into the fall (3 ms + 0.5 ms); the transmitted impulse
/// S (3 ms + 5 ms / 2); no enhancement; with a second jump to 1.6 S, enhanced, ratio 1.6,
/// below the applied peak.
#[test]
fn a_closed_form_shot_gives_its_closed_form_figures() {
    let r = reduce::shot(&closed_form_record(None), &closed_form_settings()).unwrap();
    let a = r.applied.as_ref().unwrap();
    let b: f64 = 1.0;
    let impulse = 1e6 * 8e-3 * (1.0 / b - (1.0 - (-b).exp()) / (b * b));
    assert!(
        (a.impulse_pa_s / impulse - 1.0).abs() < 2e-3,
        "{} vs {impulse}",
        a.impulse_pa_s
    );
    assert!((a.arrival_s - 0.24e-3).abs() < 2.0 / FS, "{}", a.arrival_s);
    assert!((a.incident_arrival_s.unwrap() - 0.2e-3).abs() < 2.0 / FS);
    assert!((a.positive_duration_s - 8e-3).abs() < 2.0 / FS);
    assert!((a.peak_pa / 1e6 - 1.0).abs() < 2e-3, "{}", a.peak_pa);
    let f = a.friedlander.unwrap();
    assert!(
        (f.peak_pa / 1e6 - 1.0).abs() < 0.01 && (f.decay - 1.0).abs() < 0.05,
        "{f:?}"
    );
    assert!(f.residual_rel < 0.01, "{f:?}");
    let t = r.transmitted.as_ref().unwrap();
    let s = 0.45e6;
    assert!(
        (t.plateau_pa.unwrap() / s - 1.0).abs() < 5e-3,
        "{:?}",
        t.plateau_pa
    );
    let dur = t.plateau_duration_s.unwrap();
    assert!((dur - 3.5e-3).abs() < 64e-6, "duration {dur}");
    let ti = s * (3e-3 + 2.5e-3);
    assert!(
        (t.impulse_pa_s / ti - 1.0).abs() < 5e-3,
        "{} vs {ti}",
        t.impulse_pa_s
    );
    assert!(!t.enhanced && t.regime.as_str() == "rectangular");
    assert!((t.enhancement_ratio.unwrap() - 0.9).abs() < 0.02);
    assert!((r.impulse_ratio.unwrap() - ti / impulse).abs() < 0.01);
    assert_eq!(
        t.uncertainty_rel, None,
        "a factor by hand has no stated uncertainty"
    );
    // the second jump
    let r = reduce::shot(&closed_form_record(Some(1.6)), &closed_form_settings()).unwrap();
    let t = r.transmitted.as_ref().unwrap();
    assert!(t.enhanced && t.regime.as_str() == "enhanced", "{t:?}");
    assert!((t.enhancement_ratio.unwrap() - 1.6).abs() < 0.02, "{t:?}");
    assert!((t.plateau_duration_s.unwrap() - 3e-3).abs() < 64e-6);
    assert!((t.peak_pa / (1.6 * s) - 1.0).abs() < 0.01);
    // the implied RPPL: the plateau ends when the front reaches the rod, X_f(t_f) = L:
    // eps_D = 2 int_0^t_f M / (rho L^2), M = int (p - sigma0), here from the closed form
    let mut settings = closed_form_settings();
    settings.models = ModelSettings {
        rppl: true,
        ..ModelSettings::none()
    };
    let r = reduce::shot(&closed_form_record(Some(1.6)), &settings).unwrap();
    let imp = r.models.rppl.as_ref().unwrap().implied.as_ref().unwrap();
    let t_f = 1e-3 + 3e-3; // the load starts at the reflection, the plateau ends 4 ms later
    let h = 1e-7;
    let (mut m, mut im) = (0.0, 0.0);
    let mut x: f64 = 0.0;
    while x < t_f {
        m += (1e6 * (1.0 - x / 8e-3) * (-x / 8e-3).exp() - imp.sigma0_pa) * h;
        im += m * h;
        x += h;
    }
    let eps_d = 2.0 * im / (384.0 * 0.2 * 0.2);
    let got = imp.eps_d.unwrap();
    assert!(
        (got / eps_d - 1.0).abs() < 0.03,
        "implied eps_D {got} vs {eps_d}"
    );
}

/// A stored calibration of rod R1 on `date` with factor `f`.
fn stored(date: &str, f: f64) -> Calibration {
    Calibration {
        rod_id: "R1".into(),
        date: date.into(),
        factor_pa_per_v: f,
        uncertainty_rel: 0.004,
        ring_period_s: 64.16e-6,
        filter_window_s: 64.16e-6,
        reference: "P2".into(),
        consistent: true,
        blastlab_version: "test".into(),
        shots: vec![],
        rod: None,
    }
}

/// One shot reduced with a stored calibration (chosen by its rod and date) and with the same
/// factor by hand gives the same figures; a campaign with no direct shot takes the store.
#[test]
fn stored_calibration_and_factor_agree_and_a_campaign_without_direct_shots_uses_the_store() {
    let store_dir = tempfile::tempdir().unwrap();
    let cal = stored;
    store::save(store_dir.path(), &cal("2026-10-01", 5.0e5)).unwrap();
    let chosen = store::save(store_dir.path(), &cal("2026-11-16", 6.1e5)).unwrap();
    store::save(store_dir.path(), &cal("2027-01-01", 7.0e5)).unwrap();
    let file = fixture("twin/F384-L200.mcap");
    let record = read_record(&file).unwrap().record;
    let from_store = ReduceSettings {
        calibration: CalibrationChoice::Store(store_dir.path().to_path_buf()),
        models: ModelSettings::none(),
        ..ReduceSettings::default()
    };
    let by_hand = ReduceSettings {
        calibration: CalibrationChoice::Factor(6.1e5),
        window: Window::Seconds(64.16e-6),
        models: ModelSettings::none(),
        ..ReduceSettings::default()
    };
    let a = reduce::shot(&record, &from_store).unwrap();
    let b = reduce::shot(&record, &by_hand).unwrap();
    assert_eq!(a.calibration.file.as_deref(), Some(chosen.as_path()));
    assert_eq!(a.calibration.factor_pa_per_v, 6.1e5);
    let strip = |r: &reduce::ShotReduction| {
        let mut t = serde_json::to_value(r.transmitted.as_ref().unwrap()).unwrap();
        t.as_object_mut()
            .unwrap()
            .retain(|k, _| !k.contains("uncertainty") && k != "verdicts");
        (t, serde_json::to_value(&r.applied).unwrap())
    };
    assert_eq!(strip(&a), strip(&b));
    // a campaign of foam shots only
    let dir = tempfile::tempdir().unwrap();
    for f in ["F384-L200.mcap", "F384-L300.h5", "F384-L102.csv"] {
        std::fs::copy(fixture(&format!("twin/{f}")), dir.path().join(f)).unwrap();
    }
    let settings = CampaignSettings {
        calibration: CampaignCalibration::Auto {
            store: store_dir.path().to_path_buf(),
        },
        models: ModelSettings::none(),
        ..CampaignSettings::default()
    };
    let r = campaign::run(&CampaignInput::discover(dir.path()).unwrap(), &settings).unwrap();
    assert!(r.rods.is_empty());
    assert_eq!(r.shots.len(), 3);
    for s in &r.shots {
        assert_eq!(
            s.calibration.file.as_deref(),
            Some(chosen.as_path()),
            "{}",
            s.shot_id
        );
    }
    assert_eq!(r.groups.len(), 1);
    assert_eq!(r.groups[0].l_cr_bracket_m, Some([0.2, 0.3]));
    // without a store the campaign says which shot has no calibration
    let settings = CampaignSettings {
        calibration: CampaignCalibration::Auto {
            store: dir.path().join("none"),
        },
        models: ModelSettings::none(),
        ..CampaignSettings::default()
    };
    let e = campaign::run(&CampaignInput::discover(dir.path()).unwrap(), &settings).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("no calibration for rod \"R1\""),
        "{e}"
    );
}

/// Sec 5.6.2: the compaction front arriving at the rigid end with sigma_2 = 1.0 MPa,
/// eps_2 = 0.55, v_2 = 23.5 m/s in cement-384 reflects to sigma_3 = 2.46 MPa (Eq 5.7 on the
/// envelope of Eq 4.1): the library against the seed's printed digits and against a
/// bisection written here.
#[test]
fn the_reflected_compaction_front_of_sec_5_6_2() {
    let m = blastlab::lab::materials::resolve("cement-384").unwrap();
    let env = m.envelope.unwrap();
    let (s3, e3) =
        blastlab::physics::exact::wall_reflection::reflect_at_wall(&env, 1.0e6, 0.55, 23.5, 384.0);
    assert!((s3 / 2.46e6 - 1.0).abs() < 0.005 / 2.46, "{s3}");
    // Eq 4.1 and Eq 5.7, independently
    let (e, a, al, ep0): (f64, f64, f64, f64) = (2.4e7, 1.0 / 350.0, 2.9, 0.016);
    let stress = |x: f64| e * ep0 + a * e * ((1.0 - x).powf(-al) - (1.0 - ep0).powf(-al));
    let g = |x: f64| (stress(x) - 1.0e6) * (x - 0.55) - 384.0 * 23.5 * 23.5;
    let (mut lo, mut hi) = (0.55, 0.99);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    assert!(
        (e3 - lo).abs() < 1e-9 && (s3 - stress(lo)).abs() < 1.0,
        "{e3} {lo}"
    );
}

/// `blastlab reduce` on the command line: the JSON keys the lab scripts read, the
/// calibration used printed with its file, the outputs; bad input refused with exit 2.
#[test]
fn reduce_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let store_dir = dir.path().join("cal");
    let cal = stored("2026-11-16", 6.11e5);
    let saved = store::save(&store_dir, &cal).unwrap();
    let f = fixture("twin/F480-L115.mcap");
    let out = dir.path().join("out");
    let (code, stdout, stderr) = blastlab(&[
        "reduce",
        f.to_str().unwrap(),
        "--calibration-dir",
        store_dir.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains(saved.to_str().unwrap()), "{stdout}");
    assert!(
        stdout.contains("plateau") && stdout.contains("enhanced"),
        "{stdout}"
    );
    for f in ["filtered.h5", "trace.csv", "plot.svg", "reduction.json"] {
        assert!(out.join("F480-L115").join(f).is_file(), "no {f}");
    }
    let v = blastlab_json(&[
        "reduce",
        f.to_str().unwrap(),
        "--factor",
        "6.11e5",
        "--models",
        "rppl,fv",
        "--json",
    ]);
    for k in [
        "shot_id",
        "kind",
        "calibration",
        "ring_period_s",
        "filter_window_s",
        "applied",
        "transmitted",
        "impulse_ratio",
        "models",
        "warnings",
    ] {
        assert!(v.get(k).is_some(), "no {k}");
    }
    for k in ["factor_pa_per_v", "source"] {
        assert!(v["calibration"].get(k).is_some(), "calibration.{k}");
    }
    for k in [
        "arrival_s",
        "peak_pa",
        "impulse_pa_s",
        "positive_duration_s",
        "friedlander",
    ] {
        assert!(v["applied"].get(k).is_some(), "applied.{k}");
    }
    assert!(v["applied"]["friedlander"]["residual_rel"].is_number());
    for k in [
        "arrival_s",
        "plateau_pa",
        "plateau_start_s",
        "plateau_duration_s",
        "peak_pa",
        "peak_time_s",
        "impulse_pa_s",
        "enhanced",
        "enhancement_ratio",
        "regime",
    ] {
        assert!(v["transmitted"].get(k).is_some(), "transmitted.{k}");
    }
    assert!(v["models"]["rppl"]["errors"]["nrmse"].is_number());
    assert_eq!(v["models"]["fv"]["sweep"].as_array().unwrap().len(), 4);
    // a Friedlander fit bounded by the record: its duration inside the positive phase
    let td = v["applied"]["friedlander"]["duration_s"].as_f64().unwrap();
    assert!(td <= v["applied"]["positive_duration_s"].as_f64().unwrap() + 1e-9);
    // a direct shot: the drift check, no foam model
    let d = blastlab_json(&[
        "reduce",
        fixture("twin/D02.h5").to_str().unwrap(),
        "--factor",
        "6.11e5",
        "--json",
    ]);
    let drift = d["direct"]["against_reference"]["drift_rel"]
        .as_f64()
        .unwrap();
    assert!(drift.abs() < 0.01, "{drift}");
    assert!(d["models"]["fv"].is_null() && d["models"]["rppl"].is_null());
    // refused: unknown model, no calibration anywhere, a record without its specimen
    assert_refused(
        &[
            "reduce",
            f.to_str().unwrap(),
            "--factor",
            "6e5",
            "--models",
            "lsdyna",
        ],
        "unknown model",
    );
    assert_refused(
        &[
            "reduce",
            f.to_str().unwrap(),
            "--calibration-dir",
            dir.path().join("nothing").to_str().unwrap(),
        ],
        "no calibration for rod",
    );
    let bare = dir.path().join("bare.h5");
    let mut r = read_record(&f).unwrap().record;
    r.meta.remove("specimen.length_mm");
    blastlab::record::write_record(&r, &bare).unwrap();
    assert_refused(
        &["reduce", bare.to_str().unwrap(), "--factor", "6e5"],
        "specimen.length_mm",
    );
}

/// `blastlab campaign` on a folder: a manifest overrides metadata (the raw record is
/// untouched), an entry outside the folder is refused, and a failed run writes nothing.
#[test]
fn campaign_on_the_command_line_with_a_manifest() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["F384-L200.mcap", "F384-L300.h5", "D01.csv"] {
        std::fs::copy(fixture(&format!("twin/{f}")), dir.path().join(f)).unwrap();
    }
    let before = std::fs::read(dir.path().join("F384-L300.h5")).unwrap();
    std::fs::write(
        dir.path().join("manifest.toml"),
        "[[record]]\nfile = \"F384-L300.h5\"\nmeta = { \"specimen.length_mm\" = 310.0 }\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let v = blastlab_json(&[
        "campaign",
        dir.path().to_str().unwrap(),
        "--models",
        "none",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    let s = v["shots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["shot_id"] == "F384-L300")
        .unwrap();
    assert!((s["specimen"]["length_m"].as_f64().unwrap() - 0.31).abs() < 1e-12);
    assert_eq!(
        std::fs::read(dir.path().join("F384-L300.h5")).unwrap(),
        before
    );
    assert!(out.join("summary.json").is_file() && out.join("calibration/R1.toml").is_file());
    assert_eq!(
        v["groups"][0]["l_cr_bracket_m"],
        serde_json::json!([0.2, 0.31])
    );
    std::fs::write(
        dir.path().join("manifest.toml"),
        "[[record]]\nfile = \"../outside.h5\"\n",
    )
    .unwrap();
    std::fs::copy(
        fixture("twin/F384-L102.csv"),
        dir.path().parent().unwrap().join("outside.h5"),
    )
    .ok();
    let out2 = dir.path().join("out2");
    assert_refused(
        &[
            "campaign",
            dir.path().to_str().unwrap(),
            "--out",
            out2.to_str().unwrap(),
        ],
        "manifest.toml",
    );
    assert!(!out2.exists());
}

/// The campaign's finite-volume L_cr (issue 27): by default (`--cells auto`) the bisection is
/// refined by doubling from half the cells its blast shot's comparison chose until the L_cr
/// moves by at most 2%; `--cells N` bisects at N cells at every length. On the bundled
/// cement-480 under the strong blast the seed's 100 cells put the L_cr 3.2% long against
/// 400 cells; the refined one lies within 1.5% of those (each bisected to 2%: their
/// midpoints carry +-1%).
#[test]
fn campaign_refines_the_models_l_cr() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["F480-L76.h5", "F480-L115.mcap", "F480-L178.h5"] {
        std::fs::copy(fixture(&format!("twin/{f}")), dir.path().join(f)).unwrap();
    }
    let run = |extra: &[&str]| {
        let mut a = vec![
            "campaign",
            dir.path().to_str().unwrap(),
            "--factor",
            "6.13e5",
            "--no-sweep",
            "--json",
        ];
        a.extend_from_slice(extra);
        blastlab_json(&a)
    };
    let auto = run(&[]);
    assert_eq!(auto["groups"].as_array().unwrap().len(), 1);
    let g = &auto["groups"][0];
    let m = &g["model_l_cr_m"];
    let blast = m["blast_shot"].as_str().unwrap();
    let shot = auto["shots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["shot_id"] == blast)
        .unwrap();
    let chosen = shot["models"]["fv"]["cells"].as_u64().unwrap();
    let r = &m["fv_refinement"];
    assert!(r["converged"].as_bool().unwrap(), "{m}");
    assert!(r["estimate_rel"].as_f64().unwrap() <= 0.02, "{m}");
    assert_eq!(r["runs"][0]["cells"].as_u64().unwrap(), chosen / 2, "{m}");
    assert_eq!(m["fv_cells"], r["cells"]);
    let l_cr = |v: &Value| v["groups"][0]["model_l_cr_m"]["fv"].as_f64().unwrap();
    let seed = run(&["--cells", "100"]);
    assert_eq!(seed["groups"][0]["model_l_cr_m"]["fv_cells"], 100);
    assert!(seed["groups"][0]["model_l_cr_m"]
        .get("fv_refinement")
        .is_none());
    let fine = l_cr(&run(&["--cells", "400"]));
    let (la, ls) = (l_cr(&auto), l_cr(&seed));
    assert!(
        (la / fine - 1.0).abs() < 0.015,
        "auto {la} against 400 cells {fine}"
    );
    assert!(
        ls / fine - 1.0 > 0.02,
        "the seed's cells {ls} against 400 cells {fine}"
    );
    // all in the measured bracket
    let b = g["l_cr_bracket_m"].as_array().unwrap();
    let (lo, hi) = (b[0].as_f64().unwrap(), b[1].as_f64().unwrap());
    assert!(
        lo < la && la < hi && lo < ls && ls < hi,
        "{la} {ls} in {lo}..{hi}"
    );
}

/// The README's "Reduce your own shot", step by step: a DAQ program's text export (no
/// metadata, channels A1..A6) imported with the metadata a lab fills in, the rod calibrated
/// and saved from the direct shots, the shot reduced with the stored calibration: the same
/// figures as the record the export was made from.
#[test]
fn a_daq_export_to_its_figures() {
    let dir = tempfile::tempdir().unwrap();
    let src = read_record(&fixture("twin/F384-L200.mcap")).unwrap().record;
    let n = src.n_samples();
    let trig = src.trigger_sample();
    let mut text = String::from(
        "Starttime;11/17/2026 10:15:00 AM\nTriggerSample;1250\nSamplerate;625000 Hz\n",
    );
    text += &format!("Blocklength;{n}\n\nChannel;");
    for k in 1..=src.channels.len() {
        text += &format!("A{k} (0.A{k});");
    }
    text += "\nTime;";
    text += &"Signal;".repeat(src.channels.len());
    text += "\ns;";
    text += &"V;".repeat(src.channels.len());
    text += "\n\n\n";
    for i in 0..n {
        text += &format!("{:e}", (i as f64 - trig as f64) / 625e3);
        for c in &src.channels {
            text += &format!(";{:e}", c.samples[i]);
        }
        text += "\n";
    }
    let export = dir.path().join("shot_017.txt");
    std::fs::write(&export, text).unwrap();
    let names: Vec<String> = src.channels.iter().map(|c| c.name.clone()).collect();
    assert_eq!(names, ["P1", "P2", "SG1", "SG2", "SG3", "SG4"]);
    let shot = dir.path().join("F384-L200.h5");
    let (code, _, err) = blastlab(&[
        "import",
        export.to_str().unwrap(),
        shot.to_str().unwrap(),
        "--rename",
        "A1=P1,A2=P2,A3=SG1,A4=SG2,A5=SG3,A6=SG4",
        "--set",
        "shot_id=F384-L200",
        "--set",
        "kind=foam",
        "--set",
        "rod_id=R1",
        "--set",
        "date=2026-11-17",
        "--set",
        "specimen.material=cement-384",
        "--set",
        "specimen.length_mm=200",
        "--set",
        "channel.P1.sensitivity_pa_per_v=4e5",
        "--set",
        "channel.P2.sensitivity_pa_per_v=4e5",
    ]);
    assert_eq!(code, 0, "{err}");
    let cal_dir = dir.path().join("calibration");
    let (code, _, err) = blastlab(&[
        "calibrate",
        fixture("twin/D01.csv").to_str().unwrap(),
        fixture("twin/D02.h5").to_str().unwrap(),
        fixture("twin/D03.mcap").to_str().unwrap(),
        "--rod",
        "R1",
        "--save",
        "--calibration-dir",
        cal_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let reduce = |f: &Path| {
        blastlab_json(&[
            "reduce",
            f.to_str().unwrap(),
            "--calibration-dir",
            cal_dir.to_str().unwrap(),
            "--models",
            "none",
            "--json",
        ])
    };
    let (a, b) = (reduce(&shot), reduce(&fixture("twin/F384-L200.mcap")));
    assert!(
        a["calibration"]["source"]
            .as_str()
            .unwrap()
            .ends_with("R1/2026-11-16.toml"),
        "{}",
        a["calibration"]
    );
    assert_eq!(a["transmitted"], b["transmitted"]);
    assert_eq!(a["applied"], b["applied"]);
}

/// Sec 5.6.2 with the finite volumes: the seed's 110 mm cement-384 bar, fixed at the target
/// end, 100 cells at CFL 0.6 (Sec 5.5.1), under a 1 MPa, 10 ms Friedlander blast (b = 1):
/// just before the compaction front reaches the end, the state behind it is the seed's
/// (sigma_2 = 1.0 MPa, eps_2 = 0.55, v_2 = 23.5 m/s, read from its Fig 5.29 c: within 5%),
/// and the stress enhancement the reflection makes is within 10% of Eq 5.7's 2.46 MPa; Eq 5.7
/// from the bar's own state predicts it within 5%.
#[test]
fn the_finite_volumes_reproduce_the_enhancement_of_sec_5_6_2() {
    use blastlab::physics::fv::{run, Distal, Drive, Foam, Limiter, Problem, Scheme};
    use blastlab::physics::load::Load;
    let m = blastlab::lab::materials::resolve("cement-384").unwrap();
    let env = m.envelope.unwrap();
    let times: Vec<f64> = (0..120).map(|k| 0.5e-3 + 2e-5 * k as f64).collect();
    let p = Problem {
        foam: Foam::new(env, 384.0).unwrap(),
        length_m: 0.110,
        cells: 100,
        cfl: 0.6,
        scheme: Scheme::Waf(Limiter::VanLeer),
        drive: Drive::Pressure(Load::Friedlander {
            p: 1.0e6,
            td: 10e-3,
            b: 1.0,
        }),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end: 3e-3,
        profile_times: times,
        xt_rows: 0,
    };
    let sol = run(&p).unwrap();
    // the last profile before the front (strain above 0.3) reaches the end cell
    let before = sol
        .profiles
        .iter()
        .take_while(|q| *q.eps.last().unwrap() < 0.3)
        .last()
        .unwrap();
    let k = (0..before.eps.len() - 1)
        .max_by(|&a, &b| before.eps[a].total_cmp(&before.eps[b]))
        .unwrap();
    let (s2, e2, v2) = (before.sigma_pa[k], before.eps[k], before.v_m_s[k]);
    assert!((s2 / 1.0e6 - 1.0).abs() < 0.05, "sigma_2 {s2}");
    assert!((e2 - 0.55).abs() < 0.02, "eps_2 {e2}");
    assert!((v2 / 23.5 - 1.0).abs() < 0.05, "v_2 {v2}");
    let peak = sol.transmitted_pa.iter().copied().fold(0.0, f64::max);
    assert!(
        (peak / 2.46e6 - 1.0).abs() < 0.10,
        "FV enhancement {peak} vs 2.46 MPa"
    );
    let (s3, _) =
        blastlab::physics::exact::wall_reflection::reflect_at_wall(&env, s2, e2, v2, 384.0);
    assert!(
        (peak / s3 - 1.0).abs() < 0.05,
        "FV {peak} vs Eq 5.7 from its own state {s3}"
    );
    eprintln!(
        "Sec 5.6.2: state before reflection {:.3} MPa, eps {:.3}, {:.1} m/s; FV peak {:.3} MPa; Eq 5.7: {:.3} MPa (own state), 2.461 MPa (seed's)",
        s2 / 1e6,
        e2,
        v2,
        peak / 1e6,
        s3 / 1e6
    );
}

/// `reduce --cells auto` (issue 27, item 6): the cells doubled from 25 until the nominal
/// finite-volume run's plateau, peak and arrival settle to 1%; its peak then lies within 1%
/// of a run with far more cells (1600: within 0.12% of 3200 on every shot of the campaign,
/// BENCHMARKS.md), where the seed's 100 cells are 1.5-2.7% off on this enhanced shot.
#[test]
fn reduce_cells_auto_settles_the_peak() {
    let reduce = |extra: &[&str]| {
        let f = fixture("twin/F480-L115.mcap");
        let mut a = vec![
            "reduce",
            f.to_str().unwrap(),
            "--factor",
            "6.11e5",
            "--models",
            "fv",
            "--no-sweep",
            "--json",
        ];
        a.extend_from_slice(extra);
        blastlab_json(&a)
    };
    let run = |cells: &str| reduce(&["--cells", cells]);
    let auto = run("auto");
    let fv = &auto["models"]["fv"];
    let r = &fv["refinement"];
    assert!(r["converged"].as_bool().unwrap(), "{r}");
    assert!(r["estimate_rel"].as_f64().unwrap() <= 0.01, "{r}");
    assert_eq!(r["cells"], fv["cells"]);
    let peak = |v: &Value| v["models"]["fv"]["figures"]["peak_pa"].as_f64().unwrap();
    let fine = peak(&run("1600"));
    let seed = peak(&run("100"));
    assert!(
        (peak(&auto) / fine - 1.0).abs() < 0.01,
        "auto {} fine {fine}",
        peak(&auto)
    );
    assert!(
        (seed / fine - 1.0).abs() > 0.01,
        "the seed's cells {seed}, fine {fine}"
    );
    assert!(
        run("auto")["models"]["fv"]["refinement"] == *r,
        "auto is deterministic"
    );
    // auto is the default (the seed's 100 cells miss 1% here, above); 100 is one flag away
    // and refines nothing
    let default = reduce(&[]);
    assert_eq!(default["models"]["fv"], auto["models"]["fv"]);
    let seed_run = run("100");
    assert_eq!(seed_run["models"]["fv"]["cells"], 100);
    assert!(seed_run["models"]["fv"].get("refinement").is_none());
    assert_refused(
        &[
            "reduce",
            fixture("twin/F480-L115.mcap").to_str().unwrap(),
            "--factor",
            "6.11e5",
            "--cells",
            "5",
        ],
        "--cells",
    );
}

/// A shot kept as one file a channel (a scope's `Ch1.csv` .. `Ch6.csv`, each `Time/s,CHn/V`
/// rows) is put together by the manifest (`files`, `rename`, channel attributes), and the
/// campaign reduces it to the figures of the same shot in one file: the samples are the same
/// text, so the figures agree to the last printed digit. Files of another acquisition are
/// refused naming both.
#[test]
fn a_manifest_joins_one_file_a_channel_into_a_shot() {
    let text = std::fs::read_to_string(fixture("twin/F384-L102.csv")).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let names = ["P1", "P2", "SG1", "SG2", "SG3", "SG4"];
    let dir = tempfile::tempdir().unwrap();
    let (one, scope) = (dir.path().join("one"), dir.path().join("scope"));
    std::fs::create_dir_all(&one).unwrap();
    std::fs::create_dir_all(&scope).unwrap();
    std::fs::copy(fixture("twin/F384-L102.csv"), one.join("F384-L102.csv")).unwrap();
    for k in 0..names.len() {
        let mut f = format!("Time/s,CH{}/V\n", k + 1);
        for r in &rows {
            f += &format!("{},{}\n", r[0], r[k + 1]);
        }
        std::fs::write(scope.join(format!("Ch{}.csv", k + 1)), f).unwrap();
    }
    let manifest = r#"[[record]]
files = ["Ch1.csv", "Ch2.csv", "Ch3.csv", "Ch4.csv", "Ch5.csv", "Ch6.csv"]
rename = { CH1 = "P1", CH2 = "P2", CH3 = "SG1", CH4 = "SG2", CH5 = "SG3", CH6 = "SG4" }
meta = { shot_id = "F384-L102", kind = "foam", rod_id = "R1", date = "2026-11-17T11:00:00+00:00", "specimen.material" = "cement-384", "specimen.length_mm" = 102, "channel.P1.sensitivity_pa_per_v" = 400000, "channel.P2.sensitivity_pa_per_v" = 400000 }
"#;
    std::fs::write(scope.join("manifest.toml"), manifest).unwrap();
    let run = |d: &Path| {
        blastlab_json(&[
            "campaign",
            d.to_str().unwrap(),
            "--factor",
            "6.1e5",
            "--models",
            "none",
            "--json",
        ])
    };
    let (a, b) = (run(&one), run(&scope));
    assert_eq!(b["shots"].as_array().unwrap().len(), 1, "{b}");
    assert!(
        b["skipped"].as_array().unwrap().is_empty(),
        "{}",
        b["skipped"]
    );
    let joined = &b["inputs"][0]["joined"];
    assert_eq!(joined.as_array().map(Vec::len), Some(5), "{}", b["inputs"]);
    for key in ["applied", "transmitted"] {
        assert_eq!(a["shots"][0][key], b["shots"][0][key], "{key}");
    }
    assert_eq!(a["shots"][0]["instruments"], b["shots"][0]["instruments"]);
    // a channel of another acquisition (one sample short) is refused, naming both files
    let short: String = std::fs::read_to_string(scope.join("Ch6.csv"))
        .unwrap()
        .lines()
        .take(rows.len())
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(scope.join("Ch6.csv"), short).unwrap();
    let (code, _, err) = blastlab(&[
        "campaign",
        scope.to_str().unwrap(),
        "--factor",
        "6.1e5",
        "--models",
        "none",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("Ch6.csv") && err.contains("Ch1.csv") && err.contains("number of samples"),
        "{err}"
    );
}
