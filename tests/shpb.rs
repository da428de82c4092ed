//! `blastlab shpb` against closed forms and a one-dimensional wave solution written here
//! (issue 50): nothing of blastlab's wave code is used to make the records.
//!
//! - An elastic specimen between two elastic bars, solved exactly on the characteristic
//!   lattice (every segment one time step long: a wave moves one segment a step, and at each
//!   interface splits by the impedances, so the lattice is d'Alembert's solution sampled at
//!   its own times, not an approximation of it). The truth is the lattice's own faces: their
//!   forces and velocities.
//! - A massless, rigid-perfectly plastic specimen: the faces carry `min(F_i, sigma_y A_s)`.
//! - A specimen of the bars' own impedance: nothing is reflected, and the transmitted wave is
//!   the incident one `L / c0` later.

use blastlab::lab::bars::BarPair;
use blastlab::physics::bar::kolsky::{Method, Specimen};
use blastlab::record::{Channel, Meta, Record};
use blastlab::shpb::{reduce, Align, BarShot, Mode, Request};

const FS: f64 = 1e6;

fn bar() -> BarPair {
    blastlab::lab::bars::resolve("AL20").unwrap()
}

/// The incident pulse (strain): a 20 us rise, a 200 us plateau, a 20 us fall.
fn pulse(t: f64, amp: f64) -> f64 {
    let (r, p) = (20e-6, 200e-6);
    amp * if t <= 0.0 {
        0.0
    } else if t < r {
        t / r
    } else if t < r + p {
        1.0
    } else if t < 2.0 * r + p {
        1.0 - (t - r - p) / r
    } else {
        0.0
    }
}

/// A record of two gauge channels in volts through the bar's half bridges.
fn record(incident: &[f64], transmitted: &[f64], per_volt: f64) -> Record {
    let mut meta = Meta::new();
    meta.set("shot_id", "B1");
    meta.set("kind", "other");
    meta.set("sample_rate_hz", FS);
    let ch = |name: &str, x: &[f64]| {
        let mut c = Channel::new(name, x.iter().map(|v| (v / per_volt) as f32).collect());
        c.unit = "V".into();
        c
    };
    Record {
        meta,
        channels: vec![ch("incident", incident), ch("transmitted", transmitted)],
    }
}

fn request(specimen: Specimen, method: Method) -> Request {
    Request {
        bar: bar(),
        specimen,
        incident: vec![],
        transmitted: vec![],
        mode: Mode::Compression,
        method,
        dispersion: false,
        align: Align::None,
    }
}

/// The characteristic lattice: segments of one step's travel, the incident bar's forward
/// wave injected at the left end, the right end absorbing. Returns the force at every
/// interface at every step (interfaces by index).
struct Lattice {
    /// Impedance of each segment (N s/m); interface i lies between segments i-1 and i.
    z: Vec<f64>,
}

impl Lattice {
    /// Force and velocity at the interfaces named in `watch`, for `steps` steps.
    fn run(
        &self,
        inject: impl Fn(usize) -> f64,
        steps: usize,
        watch: &[usize],
    ) -> Vec<Vec<(f64, f64)>> {
        let k = self.z.len();
        // a[i]: right-going wave arriving at interface i from segment i-1; b[i]: left-going
        // arriving at interface i from segment i (forces, compression positive)
        let mut a = vec![0.0; k + 1];
        let mut b = vec![0.0; k + 1];
        let mut out = vec![Vec::with_capacity(steps); watch.len()];
        for n in 0..steps {
            a[0] = inject(n);
            let mut na = vec![0.0; k + 1];
            let mut nb = vec![0.0; k + 1];
            for i in 0..=k {
                let zl = if i == 0 { self.z[0] } else { self.z[i - 1] };
                let zr = if i == k { self.z[k - 1] } else { self.z[i] };
                // continuity of force and velocity: r leaves to the right, l to the left
                let r = (2.0 * zr * a[i] + (zl - zr) * b[i]) / (zl + zr);
                let l = r + b[i] - a[i];
                if let Some(w) = watch.iter().position(|&x| x == i) {
                    out[w].push((a[i] + l, (a[i] - l) / zl));
                }
                if i < k {
                    na[i + 1] = r;
                }
                if i > 0 {
                    nb[i - 1] = l;
                }
            }
            nb[k] = 0.0;
            a = na;
            b = nb;
        }
        out
    }
}

/// The largest |a - b| over `range`, relative to the largest |b| there.
fn rel_err(a: &[f64], b: &[f64], range: std::ops::Range<usize>) -> f64 {
    let top = b[range.clone()].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a[range.clone()]
        .iter()
        .zip(&b[range])
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / top
}

/// The shot's sample index of face time `t`.
fn idx(s: &BarShot, t: f64) -> usize {
    s.t_s.iter().position(|&x| x >= t - 1e-9).unwrap()
}

#[test]
fn an_elastic_specimen_between_two_bars() {
    let b = bar();
    let (ci, bi) = (b.incident.bar.wave_speed(), b.incident.bar);
    let dt = 1.0 / FS;
    // the bar's segments are c0 dt long: the gauges 1.0 m and 0.5 m from the faces are not a
    // whole number of them, so the bar's description is given in whole segments
    let seg = ci * dt;
    let (ni, nt) = (200usize, 100usize);
    let mut pair = b.clone();
    pair.incident.gauge_to_specimen_m = ni as f64 * seg;
    pair.transmitted.gauge_to_specimen_m = nt as f64 * seg;
    pair.transmitted.gauge_to_free_end_m = Some(10.0);
    // a polymer-like specimen: E 3 GPa, rho 1200, 10 segments of its own travel
    let (es, rhos, ds) = (3e9f64, 1200.0, 0.015);
    let cs = (es / rhos).sqrt();
    let ns = 10usize;
    let sp = Specimen {
        length_m: ns as f64 * cs * dt,
        diameter_m: ds,
    };
    let zb = bi.impedance();
    let zs = rhos * cs * sp.area();
    let lead = 300usize;
    let mut z = vec![zb; lead + ni];
    z.extend(std::iter::repeat_n(zs, ns));
    z.extend(std::iter::repeat_n(zb, nt + 600));
    let lat = Lattice { z };
    let gauge_i = lead;
    let face1 = lead + ni;
    let face2 = face1 + ns;
    let gauge_t = face2 + nt;
    let steps = 2400;
    let t0 = 100usize; // the pulse enters at step 100
    let amp = 1e-3;
    let ka = bi.stiffness();
    let w = lat.run(
        |n| ka * pulse((n as f64 - t0 as f64) * dt, amp),
        steps,
        &[gauge_i, face1, face2, gauge_t],
    );
    let strain = |k: usize| -> Vec<f64> { w[k].iter().map(|(f, _)| f / ka).collect() };
    let rec = record(
        &strain(0),
        &strain(3),
        pair.incident.strain_per_volt().unwrap(),
    );
    for method in [Method::OneWave, Method::TwoWave, Method::ThreeWave] {
        let mut req = request(sp, method);
        req.bar = pair.clone();
        let s = reduce(&rec, "lattice", &req).unwrap();
        // the truth on the shot's grid: face time 0 is the incident foot at the face
        let foot = s.timing.incident_foot_s * FS;
        let at_face = |k: usize, t: f64| -> (f64, f64) {
            let n = (foot + ni as f64 + t * FS).round() as usize;
            w[k][n]
        };
        let a_s = sp.area();
        let mut truth_stress = vec![];
        let mut truth_rate = vec![];
        for &t in &s.t_s {
            let (f1, v1) = at_face(1, t);
            let (f2, v2) = at_face(2, t);
            truth_stress.push(match method {
                Method::OneWave => f2 / a_s,
                Method::TwoWave => f1 / a_s,
                Method::ThreeWave => 0.5 * (f1 + f2) / a_s,
            });
            truth_rate.push((v1 - v2) / sp.length_m);
        }
        let mut truth_strain = vec![0.0];
        for j in 1..truth_rate.len() {
            let e = truth_strain[j - 1] + 0.5 * (truth_rate[j] + truth_rate[j - 1]) * dt;
            truth_strain.push(e);
        }
        let m = s.t_s.len();
        assert!(
            s.timing.alignment_s.abs() < 0.1e-6,
            "{}",
            s.timing.alignment_s
        );
        assert!(
            rel_err(&s.stress_pa, &truth_stress, 0..m) < 0.01,
            "{method:?} stress"
        );
        assert!(
            rel_err(&s.strain, &truth_strain, 0..m) < 0.01,
            "{method:?} strain"
        );
        if method != Method::OneWave {
            assert!(
                rel_err(&s.strain_rate_per_s, &truth_rate, 0..m) < 0.01,
                "{method:?} rate"
            );
        } else {
            // the one-wave rate assumes equal face forces: right once the specimen rang up
            let from = idx(&s, 60e-6);
            let to = idx(&s, 200e-6);
            assert!(
                rel_err(&s.strain_rate_per_s, &truth_rate, from..to) < 0.01,
                "one-wave rate"
            );
        }
        // in equilibrium, the specimen's own modulus: sigma / eps over the plateau's second
        // half (the strain is elastic, its rate small: the ring-up is long past)
        let j = idx(&s, 200e-6);
        let modulus = s.stress_pa[j] / s.strain[j];
        assert!(
            (modulus / es - 1.0).abs() < 0.01,
            "{method:?} modulus {modulus:e}"
        );
    }
}

#[test]
fn a_perfectly_plastic_specimen_carries_its_flow_stress() {
    let b = bar();
    let (c, k) = (b.incident.bar.wave_speed(), b.incident.bar.stiffness());
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let sp = Specimen {
        length_m: 0.008,
        diameter_m: 0.012,
    };
    let sigma_y = 120e6;
    let amp = 1e-3;
    let ey = sigma_y * sp.area() / k; // 0.353e-3 in these bars
    let t0 = 300e-6;
    let n = 4000;
    let ei = |t: f64| pulse(t - t0, amp);
    let et = |t: f64| ei(t).min(ey);
    let er = |t: f64| et(t) - ei(t);
    let inc: Vec<f64> = (0..n)
        .map(|j| {
            let t = j as f64 / FS;
            ei(t) + er(t - 2.0 * xi / c)
        })
        .collect();
    let tr: Vec<f64> = (0..n)
        .map(|j| et(j as f64 / FS - xi / c - xt / c))
        .collect();
    let rec = record(&inc, &tr, b.incident.strain_per_volt().unwrap());
    let s = reduce(&rec, "plastic", &request(sp, Method::OneWave)).unwrap();
    // on the plateau: the flow stress, and the rate 2 c0 (eps_i - eps_y) / L0
    let (from, to) = (idx(&s, 30e-6), idx(&s, 210e-6));
    let rate = 2.0 * c * (amp - ey) / sp.length_m;
    for j in from..to {
        assert!(
            (s.stress_pa[j] / sigma_y - 1.0).abs() < 0.01,
            "{j} {}",
            s.stress_pa[j]
        );
        assert!((s.strain_rate_per_s[j] / rate - 1.0).abs() < 0.01, "{j}");
    }
    // the strain at the end: the closed form's integral of 2 c0 (eps_i - eps_t) / L0
    let total = {
        let (mut e, h) = (0.0, 1e-8);
        let mut t = 0.0;
        while t < 300e-6 {
            e += 2.0 * c * (ei(t + t0) - et(t + t0)) / sp.length_m * h;
            t += h;
        }
        e
    };
    let last = *s.strain.last().unwrap();
    assert!((last / total - 1.0).abs() < 0.01, "{last} {total}");
    assert!((s.peak_stress_pa / sigma_y - 1.0).abs() < 0.01);
    // it yields at once and stays balanced: the faces agree within the 5% all along
    let bad: Vec<(usize, f64)> = s
        .balance
        .ratio
        .iter()
        .enumerate()
        .filter_map(|(j, r)| r.filter(|r| r.abs() > 0.05).map(|r| (j, r)))
        .collect();
    assert!(
        s.balance.share_within > 0.95,
        "{} {} {:?} {:?}",
        s.balance.share_within,
        s.timing.alignment_s,
        bad,
        s.timing
    );
}

#[test]
fn a_specimen_of_the_bars_impedance_reflects_nothing() {
    let b = bar();
    let c = b.incident.bar.wave_speed();
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let sp = Specimen {
        length_m: 0.05,
        diameter_m: b.incident.bar.diameter_m,
    };
    let amp = 0.8e-3;
    let t0 = 300e-6;
    let n = 4000;
    let lag = sp.length_m / c;
    let ei = |t: f64| pulse(t - t0, amp);
    let inc: Vec<f64> = (0..n).map(|j| ei(j as f64 / FS)).collect();
    let tr: Vec<f64> = (0..n)
        .map(|j| ei(j as f64 / FS - xi / c - lag - xt / c))
        .collect();
    let rec = record(&inc, &tr, b.incident.strain_per_volt().unwrap());
    let s = reduce(&rec, "matched", &request(sp, Method::ThreeWave)).unwrap();
    assert!(s.waves.reflected.iter().all(|v| v.abs() < 1e-9));
    assert!(
        (s.timing.specimen_transit_s / lag - 1.0).abs() < 0.1,
        "{}",
        s.timing.specimen_transit_s
    );
    let e = b.incident.bar.e_pa;
    let (from, to) = (idx(&s, 40e-6), idx(&s, 200e-6));
    for j in from..to {
        let t = s.t_s[j];
        let stress = 0.5 * e * (ei(t + t0) + ei(t + t0 - lag));
        let rate = c * (ei(t + t0) - ei(t + t0 - lag)) / sp.length_m;
        assert!((s.stress_pa[j] / stress - 1.0).abs() < 0.01, "{j}");
        assert!(
            (s.strain_rate_per_s[j] - rate).abs() < 0.01 * c * amp / sp.length_m,
            "{j}"
        );
        // once the whole specimen carries the plateau, its strain is the bar's own strain
        if t > 20e-6 + lag {
            assert!(
                (s.strain[j] / amp - 1.0).abs() < 0.01,
                "{j} {}",
                s.strain[j]
            );
        }
    }
}

/// A bar whose description puts the incident gauge 3 mm further than it is: the waves are
/// timed 1.2 us off, and `--align-bound auto` (here +-4.75 us) finds the shift back; the
/// flow stress and the rate come back within 1% on the plateau.
#[test]
fn alignment_corrects_a_gauge_3_mm_off() {
    let b = bar();
    let (c, k) = (b.incident.bar.wave_speed(), b.incident.bar.stiffness());
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let sp = Specimen {
        length_m: 0.008,
        diameter_m: 0.012,
    };
    let (sigma_y, amp, t0) = (120e6, 1e-3, 300e-6);
    let ey = sigma_y * sp.area() / k;
    let ei = |t: f64| pulse(t - t0, amp);
    let et = |t: f64| ei(t).min(ey);
    let inc: Vec<f64> = (0..4000)
        .map(|j| {
            let t = j as f64 / FS;
            ei(t) + (et(t - 2.0 * xi / c) - ei(t - 2.0 * xi / c))
        })
        .collect();
    let tr: Vec<f64> = (0..4000)
        .map(|j| et(j as f64 / FS - xi / c - xt / c))
        .collect();
    let rec = record(&inc, &tr, b.incident.strain_per_volt().unwrap());
    let mut req = request(sp, Method::OneWave);
    req.bar.incident.gauge_to_specimen_m = xi + 0.003;
    // not aligned, the 1.2 us error shows at the plateau's ends; aligned, it is gone
    let off = reduce(&rec, "off", &req).unwrap();
    req.align = Align::Auto;
    let s = reduce(&rec, "aligned", &req).unwrap();
    let moved = s.timing.alignment_s;
    assert!((moved + 2.0 * 0.003 / c).abs() < 0.1e-6, "{moved}");
    assert!((s.timing.alignment_bound_s - 2.0 * (0.002 + 0.01 * (xi + 0.003)) / c).abs() < 1e-12);
    let rate = 2.0 * c * (amp - ey) / sp.length_m;
    let worst = |s: &BarShot| {
        // the foot at the face is 3 mm / c0 later than described: the plateau's rate
        let (from, to) = (idx(s, 30e-6), idx(s, 210e-6));
        (from..to)
            .map(|j| (s.strain_rate_per_s[j] / rate - 1.0).abs())
            .fold(0.0, f64::max)
    };
    assert!(worst(&s) < 0.01, "{}", worst(&s));
    // over the whole pulse, misaligned waves leave an imbalance at each kink
    let spread = |s: &BarShot| s.balance.share_within;
    assert!(spread(&off) < spread(&s), "{} {}", spread(&off), spread(&s));
}

/// A bar too short for its pulse: with the incident gauge 0.15 m from the specimen, the
/// 240 us pulse meets its reflection after 59 us; the curve stops there, and says so with the
/// lengths. At 0.05 m (20 us, under a quarter of the pulse) it is refused.
#[test]
fn a_pulse_that_meets_its_reflection_is_not_reduced_past_it() {
    let make = |xi: f64| {
        let mut b = bar();
        b.incident.gauge_to_specimen_m = xi;
        let c = b.incident.bar.wave_speed();
        let xt = b.transmitted.gauge_to_specimen_m;
        let t0 = 300e-6;
        let ei = |t: f64| pulse(t - t0, 1e-3);
        // a soft specimen: nearly all reflected, a little transmitted
        let inc: Vec<f64> = (0..4000)
            .map(|j| {
                let t = j as f64 / FS;
                ei(t) - 0.98 * ei(t - 2.0 * xi / c)
            })
            .collect();
        let tr: Vec<f64> = (0..4000)
            .map(|j| 0.02 * ei(j as f64 / FS - xi / c - xt / c))
            .collect();
        let rec = record(&inc, &tr, b.incident.strain_per_volt().unwrap());
        let mut req = request(
            Specimen {
                length_m: 0.01,
                diameter_m: 0.015,
            },
            Method::OneWave,
        );
        req.bar = b;
        reduce(&rec, "short", &req)
    };
    let s = make(0.15).unwrap();
    let round_trip = 2.0 * 0.15 / bar().incident.bar.wave_speed();
    assert!(
        (s.timing.window_end_s - round_trip).abs() < 2e-6,
        "{:?}",
        s.timing
    );
    assert!(
        s.warnings
            .iter()
            .any(|w| w.contains("still going when its reflection returns") && w.contains("0.15 m")),
        "{:?}",
        s.warnings
    );
    let e = make(0.05).unwrap_err().to_string();
    assert!(
        e.contains("too short for the pulse") && e.contains("0.05 m"),
        "{e}"
    );
}

/// Dispersion: the striker's clean pulse at the incident gauge is carried to the faces and
/// on to the transmitted gauge through the first Pochhammer-Chree mode by a plain discrete
/// Fourier transform written in this test (blastlab's table gives `c(w)`; its roots are
/// checked against a second solution of the frequency equation in the library's own tests),
/// the specimen being of the bars' own impedance (the bar goes on). `--dispersion
/// pochhammer-chree` gives the waves at the faces as this carriage made them, within 1% of
/// the pulse; carrying them at the bar speed alone leaves the ringing of a 5 us rise in
/// 20 mm bars, over 5%.
#[test]
fn dispersion_is_undone() {
    use blastlab::physics::bar::dispersion::PhaseVelocity;
    let b = bar();
    let bi = b.incident.bar;
    let (c, a) = (bi.wave_speed(), 0.5 * bi.diameter_m);
    let pv = PhaseVelocity::first_mode(bi.poisson.unwrap()).unwrap();
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let n = 2048;
    let dt = 1.0 / FS;
    let sp = Specimen {
        length_m: 0.02,
        diameter_m: bi.diameter_m,
    };
    let clean = |t: f64| {
        let (r, p) = (5e-6, 150e-6);
        1e-3 * if t <= 0.0 {
            0.0
        } else if t < r {
            t / r
        } else if t < r + p {
            1.0
        } else if t < 2.0 * r + p {
            1.0 - (t - r - p) / r
        } else {
            0.0
        }
    };
    // carry x(t) (on n samples) a distance d with a plain DFT (the pulses sit well inside
    // the record, so its circularity moves nothing into them)
    let carry = |x: &[f64], d: f64| -> Vec<f64> {
        let m = x.len();
        let mut spec = vec![(0.0, 0.0); m / 2 + 1];
        for (k, s) in spec.iter_mut().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let ph = -2.0 * std::f64::consts::PI * (k * j) as f64 / m as f64;
                re += v * ph.cos();
                im += v * ph.sin();
            }
            let w = 2.0 * std::f64::consts::PI * k as f64 / (m as f64 * dt);
            let phase = -w * d / (c * pv.ratio_at(w * a / c));
            *s = (
                re * phase.cos() - im * phase.sin(),
                re * phase.sin() + im * phase.cos(),
            );
        }
        (0..m)
            .map(|j| {
                let mut v = spec[0].0;
                for (k, s) in spec.iter().enumerate().skip(1) {
                    let ph = 2.0 * std::f64::consts::PI * (k * j) as f64 / m as f64;
                    let w = if k == m / 2 { 1.0 } else { 2.0 };
                    v += w * (s.0 * ph.cos() - s.1 * ph.sin());
                }
                v / m as f64
            })
            .collect()
    };
    let tg = 400e-6;
    let inc: Vec<f64> = (0..n).map(|j| clean(j as f64 * dt - tg)).collect();
    let face_inc = carry(&inc, xi);
    let face_tr = carry(&inc, xi + sp.length_m);
    let tr = carry(&inc, xi + sp.length_m + xt);
    let rec = record(&inc, &tr, b.incident.strain_per_volt().unwrap());
    let mut req = request(sp, Method::ThreeWave);
    let plain = reduce(&rec, "plain", &req).unwrap();
    req.dispersion = true;
    let fixed = reduce(&rec, "fixed", &req).unwrap();
    // the largest difference from the carriage's faces, over the pulse, on the record's clock
    let err = |s: &BarShot, w: &[f64], truth: &[f64]| {
        let t0 = s.timing.incident_foot_s + xi / c;
        s.t_s
            .iter()
            .zip(w)
            .map(|(t, v)| {
                let k = (t0 + t) * FS;
                let (i, f) = (k.floor() as usize, k - k.floor());
                (v - (truth[i] + f * (truth[i + 1] - truth[i]))).abs()
            })
            .fold(0.0f64, f64::max)
            / 1e-3
    };
    let e_inc = err(&fixed, &fixed.waves.incident, &face_inc);
    let e_tr = err(&fixed, &fixed.waves.transmitted, &face_tr);
    assert!(e_inc < 0.01 && e_tr < 0.01, "{e_inc} {e_tr}");
    let p_inc = err(&plain, &plain.waves.incident, &face_inc);
    assert!(p_inc > 0.05, "{p_inc}");
    assert!(fixed.waves.reflected.iter().all(|v| v.abs() < 0.01e-3));
}

/// A tension bar: the same shot with every wave's sign turned gives every figure with its
/// sign turned (compression stays positive), and no foam figures.
#[test]
fn a_tension_shot_is_the_compression_shot_turned() {
    let b = bar();
    let c = b.incident.bar.wave_speed();
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let sp = Specimen {
        length_m: 0.008,
        diameter_m: 0.012,
    };
    let (ey, t0) = (0.35e-3, 300e-6);
    let ei = |t: f64| pulse(t - t0, 1e-3);
    let et = |t: f64| ei(t).min(ey);
    let inc: Vec<f64> = (0..4000)
        .map(|j| {
            let t = j as f64 / FS;
            ei(t) + (et(t - 2.0 * xi / c) - ei(t - 2.0 * xi / c))
        })
        .collect();
    let tr: Vec<f64> = (0..4000)
        .map(|j| et(j as f64 / FS - xi / c - xt / c))
        .collect();
    let per_volt = b.incident.strain_per_volt().unwrap();
    let comp = reduce(
        &record(&inc, &tr, per_volt),
        "c",
        &request(sp, Method::OneWave),
    )
    .unwrap();
    let neg = |x: &[f64]| x.iter().map(|v| -v).collect::<Vec<f64>>();
    let mut req = request(sp, Method::OneWave);
    req.mode = Mode::Tension;
    let ten = reduce(&record(&neg(&inc), &neg(&tr), per_volt), "t", &req).unwrap();
    assert_eq!(comp.t_s.len(), ten.t_s.len());
    for j in 0..comp.t_s.len() {
        for (a, b) in [
            (comp.stress_pa[j], ten.stress_pa[j]),
            (comp.strain[j], ten.strain[j]),
            (comp.strain_rate_per_s[j], ten.strain_rate_per_s[j]),
        ] {
            assert!((a + b).abs() <= 1e-6 * a.abs().max(1e-9), "{j}: {a} {b}");
        }
    }
    assert!(ten.peak_stress_pa < 0.0 && (ten.peak_stress_pa + comp.peak_stress_pa).abs() < 1.0);
    assert!(ten.foam.is_none() && comp.foam.is_some());
}

/// Two gauges of one station averaged: a dead or inverted one is refused, naming it, where
/// it would halve or cancel the average without a word; two live ones give one gauge's curve.
#[test]
fn a_dead_gauge_in_an_average_is_refused() {
    let b = bar();
    let c = b.incident.bar.wave_speed();
    let (xi, xt) = (
        b.incident.gauge_to_specimen_m,
        b.transmitted.gauge_to_specimen_m,
    );
    let t0 = 300e-6;
    let ei = |t: f64| pulse(t - t0, 1e-3);
    let inc: Vec<f64> = (0..4000)
        .map(|j| {
            let t = j as f64 / FS;
            ei(t) - 0.9 * ei(t - 2.0 * xi / c)
        })
        .collect();
    let tr: Vec<f64> = (0..4000)
        .map(|j| 0.1 * ei(j as f64 / FS - xi / c - xt / c))
        .collect();
    let per_volt = b.incident.strain_per_volt().unwrap();
    let sp = Specimen {
        length_m: 0.01,
        diameter_m: 0.015,
    };
    let with = |second: Vec<f64>| {
        let mut rec = record(&inc, &tr, per_volt);
        let mut c2 = Channel::new(
            "IB2",
            second.iter().map(|v| (v / per_volt) as f32).collect(),
        );
        c2.unit = "V".into();
        rec.channels.push(c2);
        let mut req = request(sp, Method::OneWave);
        req.incident = vec!["incident".into(), "IB2".into()];
        reduce(&rec, "avg", &req)
    };
    let one = reduce(
        &record(&inc, &tr, per_volt),
        "one",
        &request(sp, Method::OneWave),
    )
    .unwrap();
    let two = with(inc.clone()).unwrap();
    assert_eq!(one.stress_pa, two.stress_pa);
    for bad in [vec![0.0; 4000], inc.iter().map(|v| -v).collect()] {
        let e = with(bad).unwrap_err().to_string();
        assert!(
            e.contains("channel IB2") && e.contains("leave it out"),
            "{e}"
        );
    }
}
