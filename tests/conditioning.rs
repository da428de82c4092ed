//! Signal conditioning against records with known truth (ringing rod, noisy gauges with
//! bending and gain spread, ringing transducers, amplifier roll-off, AC coupling, 16-bit
//! ADC): ring period within 2%, arrival times within 2 samples, Friedlander peak within 3%,
//! calibration factor within 1%.

mod common;
use blastlab::dsp::condition::{condition, ConditionOptions};
use blastlab::twin::synthetic::{shot, ShotSpec};
use common::*;

#[test]
fn recovers_the_truth_of_synthetic_direct_shots() {
    for (k, peak) in [0.6e6, 1.0e6, 1.5e6].iter().enumerate() {
        let mut spec = ShotSpec::direct(&format!("D{k}"), *peak, 100 + k as u64);
        spec.ring_period_s = [54.2e-6, 64e-6, 66.6e-6][k];
        let (rec, truth) = shot(&spec);
        let c = condition(&rec, &ConditionOptions::default()).unwrap();
        let fs = c.fs;
        let ring = c.ring.unwrap();
        assert!(
            (ring.period_s / truth.ring_period_s - 1.0).abs() < 0.02,
            "ring {} vs {}",
            ring.period_s,
            truth.ring_period_s
        );
        assert_eq!(c.window_source, "ring period from the spectrum");
        let samples = |t: f64, idx: f64| (c.time(idx) - t).abs() * fs;
        let p1 = c.pressure("P1").unwrap().arrival.unwrap();
        assert!(
            samples(truth.p1_arrival_s, p1.index) < 2.0,
            "P1 {}",
            samples(truth.p1_arrival_s, p1.index)
        );
        let p2 = c.pressure("P2").unwrap();
        assert!(samples(truth.p2_incident_s, p2.arrival.unwrap().index) < 2.0);
        assert!(
            samples(truth.p2_reflected_s, p2.reflected.unwrap().index) < 2.0,
            "P2 reflected {}",
            samples(truth.p2_reflected_s, p2.reflected.unwrap().index)
        );
        let rod = c.rod_arrival.unwrap();
        assert!(
            samples(truth.rod_arrival_s, rod.index) < 2.0,
            "rod {}",
            samples(truth.rod_arrival_s, rod.index)
        );
        let f = c.applied.unwrap();
        assert!(
            (f.params.peak_pa / truth.peak_pa - 1.0).abs() < 0.03,
            "peak {} vs {}",
            f.params.peak_pa,
            truth.peak_pa
        );
        assert!(
            (f.impulse_pa_s / truth.impulse_pa_s - 1.0).abs() < 0.03,
            "impulse {} vs {}",
            f.impulse_pa_s,
            truth.impulse_pa_s
        );
        eprintln!(
            "shot {k}: ring {:+.2}%, arrivals P1 {:.2} P2 {:.2}/{:.2} rod {:.2} samples, peak {:+.2}%, impulse {:+.2}%, bending {:.3}",
            100.0 * (ring.period_s / truth.ring_period_s - 1.0),
            samples(truth.p1_arrival_s, p1.index),
            samples(truth.p2_incident_s, p2.arrival.unwrap().index),
            samples(truth.p2_reflected_s, p2.reflected.unwrap().index),
            samples(truth.rod_arrival_s, rod.index),
            100.0 * (f.params.peak_pa / truth.peak_pa - 1.0),
            100.0 * (f.impulse_pa_s / truth.impulse_pa_s - 1.0),
            c.bending_ratio
        );
        assert!(!c.bending_flagged, "bending {}", c.bending_ratio);
        assert!(
            (c.bending_ratio - spec.bending).abs() < 0.03,
            "bending {}",
            c.bending_ratio
        );
    }
}

#[test]
fn flags_bending_above_the_threshold() {
    let mut spec = ShotSpec::direct("B", 1.0e6, 7);
    spec.bending = 0.25;
    let (rec, _) = shot(&spec);
    let c = condition(&rec, &ConditionOptions::default()).unwrap();
    assert!(
        c.bending_flagged && (c.bending_ratio - 0.25).abs() < 0.04,
        "{}",
        c.bending_ratio
    );
}

#[test]
fn calibration_recovers_the_factor_and_the_lag() {
    use blastlab::calibration::fit::{combine, fit_shot};
    let mut fits = Vec::new();
    let mut truth_f = 0.0;
    for (k, peak) in [0.7e6, 1.1e6, 1.4e6].iter().enumerate() {
        let (rec, truth) = shot(&ShotSpec::direct(&format!("C{k}"), *peak, 40 + k as u64));
        let c = condition(&rec, &ConditionOptions::default()).unwrap();
        let f = fit_shot(&c, "P2", None).unwrap();
        eprintln!(
            "shot {k}: factor {:+.3}%, lag {:.2} us (truth {:.2}), residual {:.4}",
            100.0 * (f.factor_pa_per_v / truth.factor_pa_per_v - 1.0),
            f.lag_s * 1e6,
            truth.lag_s * 1e6,
            f.residual_rel
        );
        assert!((f.factor_pa_per_v / truth.factor_pa_per_v - 1.0).abs() < 0.01);
        assert!((f.lag_s - truth.lag_s).abs() * c.fs < 2.0);
        assert!(f.residual_rel < 0.05);
        truth_f = truth.factor_pa_per_v;
        fits.push(f);
    }
    let all = combine(&fits).unwrap();
    assert!((all.factor_pa_per_v / truth_f - 1.0).abs() < 0.01);
    assert!(all.agrees.iter().all(|a| *a));
    assert!(all.uncertainty_rel < 0.01);
}

#[test]
fn calibration_lag_by_correlation_when_p2_shows_no_reflected_front() {
    // With the reflected front hidden the lag comes from the cross-correlation over the
    // loading window alone: a smooth decay constrains it less sharply than a front, so the
    // tolerance is looser (5 samples), and the factor must still be within 1%.
    use blastlab::calibration::fit::fit_shot;
    let (rec, truth) = shot(&ShotSpec::direct("X", 1.2e6, 77));
    let mut c = condition(&rec, &ConditionOptions::default()).unwrap();
    let with_front = fit_shot(&c, "P2", None).unwrap();
    for p in &mut c.pressures {
        p.reflected = None;
    }
    let f = fit_shot(&c, "P2", None).unwrap();
    eprintln!(
        "lag by correlation {:.2} us vs truth {:.2} us (from fronts {:.2} us)",
        f.lag_s * 1e6,
        truth.lag_s * 1e6,
        with_front.lag_s * 1e6
    );
    assert!((f.lag_s - truth.lag_s).abs() * c.fs < 5.0);
    assert!((f.factor_pa_per_v / truth.factor_pa_per_v - 1.0).abs() < 0.01);
}

/// Issue 14: a saturated channel is detected and reported by `info`, `filter` and `reduce`
/// (a twin shot whose P1 and one gauge are clipped at 80% of their extremes, as a converter
/// set to too small a range writes them), and the unclipped shot reports nothing.
#[test]
fn clipped_channels_are_reported_by_info_filter_and_reduce() {
    use blastlab::record::{read_record, write_record};
    let dir = tempfile::tempdir().unwrap();
    let src = fixture("twin/F384-L300.h5");
    let mut r = read_record(&src).unwrap().record;
    for name in ["P1", "SG2"] {
        let c = r.channels.iter_mut().find(|c| c.name == name).unwrap();
        let top = c.samples.iter().copied().fold(f32::MIN, f32::max);
        let level = 0.8 * top;
        for v in &mut c.samples {
            *v = v.min(level);
        }
    }
    let clipped = dir.path().join("clipped.h5");
    write_record(&r, &clipped).unwrap();
    let c = clipped.to_str().unwrap();
    let info = blastlab_json(&["info", c, "--json"]);
    let chans = info["channels"].as_array().unwrap();
    for ch in chans {
        let name = ch["name"].as_str().unwrap();
        let expect = name == "P1" || name == "SG2";
        assert_eq!(
            !ch["clipped"].is_null(),
            expect,
            "{name}: {}",
            ch["clipped"]
        );
        if expect {
            assert!(ch["clipped"]["high"]["samples"].as_u64().unwrap() > 10);
        }
    }
    let (code, out, _) = blastlab(&["info", c]);
    assert_eq!(code, 0);
    assert!(
        out.contains("warning: channel P1 clipped at") && out.contains("SG2"),
        "{out}"
    );
    let out_h5 = dir.path().join("f.h5");
    let (code, out, err) = blastlab(&["filter", c, out_h5.to_str().unwrap(), "--factor", "6e5"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("channel P1 is clipped at"), "{out}");
    let red = blastlab_json(&["reduce", c, "--factor", "6e5", "--models", "none", "--json"]);
    let warnings = red["warnings"].to_string();
    assert!(
        warnings.contains("channel P1 is clipped") && warnings.contains("channel SG2 is clipped"),
        "{warnings}"
    );
    // the original reports nothing
    let info = blastlab_json(&["info", src.to_str().unwrap(), "--json"]);
    assert!(info["channels"]
        .as_array()
        .unwrap()
        .iter()
        .all(|ch| ch["clipped"].is_null()));
}

/// A product not asked for is not made, and what is made does not depend on it: with the
/// window given, the traces only (no spectrum, bending or fit) are the same bits as with
/// every product; an `Auto` window makes the spectrum whatever is asked, since it needs it.
#[test]
fn products_not_asked_for_are_not_made_and_change_nothing_else() {
    use blastlab::dsp::condition::Products;
    use blastlab::dsp::window::Window;
    let mut spec = ShotSpec::direct("D9", 1.0e6, 9);
    spec.bending = 0.2;
    let (rec, _) = shot(&spec);
    let all = ConditionOptions {
        window: Window::Seconds(64e-6),
        factor_pa_per_v: Some(6.1e5),
        ..ConditionOptions::default()
    };
    let few = ConditionOptions {
        products: Products::TRACES,
        ..all.clone()
    };
    let (a, b) = (
        condition(&rec, &all).unwrap(),
        condition(&rec, &few).unwrap(),
    );
    assert!(a.ring.is_some() && a.applied.is_some() && a.bending_ratio > 0.1);
    assert!(b.ring.is_none() && b.applied.is_none());
    assert_eq!((b.bending_ratio, b.bending_flagged), (0.0, false));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.gauge_filtered_v), bits(&b.gauge_filtered_v));
    assert_eq!(
        bits(a.transmitted_pa.as_ref().unwrap()),
        bits(b.transmitted_pa.as_ref().unwrap())
    );
    for (x, y) in a.pressures.iter().zip(&b.pressures) {
        assert_eq!(bits(&x.pa), bits(&y.pa));
        assert_eq!(x.arrival.map(|f| f.index), y.arrival.map(|f| f.index));
    }
    let auto = ConditionOptions {
        window: Window::Auto,
        products: Products::TRACES,
        ..all.clone()
    };
    assert!(condition(&rec, &auto).unwrap().ring.is_some());
}
