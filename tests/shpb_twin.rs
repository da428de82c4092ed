//! The twin's bar shot against `blastlab shpb` (issue 50): the foam specimen is the finite
//! volumes' (its inertia, compaction and unloading), the bars are the twin's, and nothing of
//! `shpb`'s wave relations made the record.

use blastlab::physics::bar::kolsky::{Method, Specimen};
use blastlab::shpb::{reduce, Align, Mode, Request};
use blastlab::twin::bar_shot::{bar_shot, BarShotScenario};

fn scenario(length_m: f64, speed: f64, noise_v: f64) -> BarShotScenario {
    let (_, foam) = blastlab::lab::materials::fv_foam("al-foam-351").unwrap();
    BarShotScenario {
        shot_id: "TB1".into(),
        bar: blastlab::lab::bars::resolve("AL20").unwrap(),
        specimen: Specimen {
            length_m,
            diameter_m: 0.015,
        },
        foam,
        striker_speed_m_s: speed,
        striker_length_m: 0.5,
        rise_s: 20e-6,
        noise_v,
        rate_hz: 1e6,
        cells: 100,
        seed: 7,
    }
}

fn request(sc: &BarShotScenario, method: Method) -> Request {
    Request {
        bar: sc.bar.clone(),
        specimen: sc.specimen,
        incident: vec![],
        transmitted: vec![],
        mode: Mode::Compression,
        method,
        dispersion: false,
        align: Align::None,
    }
}

/// `x` of the truth at face time `t` (linear between the finite volumes' steps).
fn at(ts: &[f64], x: &[f64], t: f64) -> f64 {
    let i = ts.partition_point(|&v| v <= t).clamp(1, ts.len() - 1);
    let (t0, t1) = (ts[i - 1], ts[i]);
    x[i - 1] + (x[i] - x[i - 1]) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// Without noise, each method's stress is its faces' (the front, the back, their mean) and
/// the strain the faces' `integral (v1 - v2) / L0`: the back face and the strain within 1% of
/// their peaks. The front face within 3%: it is the difference of two waves of 2e-3 read
/// between samples (`x / c0` is no whole number of microseconds), and linear interpolation
/// errs by `h^2 |eps''| / 8`, 3e-6 during the 20 us rise, against a difference of 2.4e-5
/// (this foam's `eps_i + eps_r` is 1% of `eps_i`: why the one-wave analysis is the foam's).
#[test]
fn the_twins_foam_shot_reduces_to_its_faces() {
    let sc = scenario(0.010, 20.0, 0.0);
    let (rec, truth) = bar_shot(&sc).unwrap();
    for method in [Method::OneWave, Method::TwoWave, Method::ThreeWave] {
        let s = reduce(&rec, "twin", &request(&sc, method)).unwrap();
        // the shot's face time 0 is its detected foot; the truth's is the foot itself
        let shift = s.timing.incident_foot_s - truth.incident_foot_s;
        let top = s.stress_pa.iter().fold(0.0f64, |m, v| m.max(*v));
        let mut worst = (0.0f64, 0.0f64);
        for (j, &t) in s.t_s.iter().enumerate() {
            let tt = t + shift;
            if tt < 0.0 || tt > *truth.t_s.last().unwrap() {
                continue;
            }
            let (f, b) = (
                at(&truth.t_s, &truth.front_pa, tt),
                at(&truth.t_s, &truth.back_pa, tt),
            );
            let stress = match method {
                Method::OneWave => b,
                Method::TwoWave => f,
                Method::ThreeWave => 0.5 * (f + b),
            };
            worst.0 = worst.0.max((s.stress_pa[j] - stress).abs() / top);
            let e = at(&truth.t_s, &truth.strain, tt);
            worst.1 = worst.1.max((s.strain[j] - e).abs() / s.peak_strain);
        }
        let tol = if method == Method::OneWave {
            0.01
        } else {
            0.03
        };
        assert!(worst.0 < tol && worst.1 < 0.01, "{method:?} {worst:?}");
    }
}

/// With the gauges' noise (2 uV, 0.2 ue through AL20's half bridges), the one-wave curve of
/// a specimen thin enough to be in equilibrium (4 mm at 10 m/s, about 2500 /s) lies on the
/// foam's law within 3% over the plateau, and its fit gives the law back: the finite volumes'
/// inertia and compaction fronts are then small.
#[test]
fn the_twins_foam_shot_in_equilibrium_lies_on_its_law() {
    let sc = scenario(0.004, 10.0, 2e-6);
    let (rec, _) = bar_shot(&sc).unwrap();
    let o = reduce(&rec, "twin", &request(&sc, Method::OneWave)).unwrap();
    let (worst, n) = off_the_law(&o, &sc);
    assert!(n > 100, "{n}");
    assert!(worst < 0.03, "{worst}");
    assert!(o.balance.share_within > 0.8, "{}", o.balance.share_within);
    assert!(
        !o.warnings.iter().any(|w| w.contains("no equilibrium")),
        "{:?}",
        o.warnings
    );
}

/// A 10 mm specimen at 20 m/s is not in equilibrium (the foam's plastic waves, at about
/// 100 m/s, cross it in 100 us): its curve strays from the law by more than 10%, and the
/// reduction says the curve is not the material's.
#[test]
fn a_thick_foam_is_not_in_equilibrium_and_is_told_so() {
    let sc = scenario(0.010, 20.0, 2e-6);
    let (rec, _) = bar_shot(&sc).unwrap();
    let o = reduce(&rec, "twin", &request(&sc, Method::OneWave)).unwrap();
    let (worst, _) = off_the_law(&o, &sc);
    assert!(worst > 0.1, "{worst}");
    assert!(o.balance.share_within < 0.5, "{}", o.balance.share_within);
    assert!(
        o.warnings.iter().any(|w| w.contains("no equilibrium")),
        "{:?}",
        o.warnings
    );
}

/// The largest relative distance of a loading curve from the foam's law over the plateau
/// (strains from 0.05 to 98% of the largest), and how many points were judged.
fn off_the_law(o: &blastlab::shpb::BarShot, sc: &BarShotScenario) -> (f64, usize) {
    let env = sc.foam.env;
    let mut last = 0.0;
    let mut worst = 0.0f64;
    let mut n = 0;
    for (e, sg) in o.strain.iter().zip(&o.stress_pa) {
        if *e > 0.05 && *e > last && *e < 0.98 * o.peak_strain {
            worst = worst.max((sg / env.stress(*e) - 1.0).abs());
            n += 1;
        }
        last = last.max(*e);
    }
    (worst, n)
}
