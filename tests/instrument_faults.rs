//! Instrument faults (issue: real records, real faults): every fault the twin can make, on a
//! foam shot and a direct shot, gets its verdict and action, and the figures stay within
//! their tolerances where the action saves them or the shot is refused naming the channels;
//! a few faults made by a small writer of this test's own, which shares no code with the
//! twin; the factors against P1 and P2 on that writer's direct shots (DAQ triggered on P1);
//! the same shot at four sample rates; a moved trigger; no false alarm on the fixtures and
//! on the real exports.

mod common;

use blastlab::calibration::choose::CalibrationChoice;
use blastlab::calibration::fit::{fit_rod, DirectShot};
use blastlab::compare::ModelSettings;
use blastlab::dsp::health::{Action, Verdict};
use blastlab::error::Blame;
use blastlab::record::{read_record, Record};
use blastlab::reduce::{shot, ReduceError, ReduceSettings, ShotReduction, Window};
use serde_json::Value;
use std::path::Path;

const FOAM: &str = "kind = \"foam\"\nblast = \"p\"\nmaterial = \"cement-384\"\nlength = \"200mm\"\nduration = \"12ms\"\n";
const DIRECT: &str = "kind = \"direct\"\nblast = \"p\"\nduration = \"10ms\"\n";

/// What a fault should give.
enum Want {
    /// These verdicts, and the figures within `tol` (relative) of the truth.
    Saved(&'static [(&'static str, Verdict, Action)], f64),
    /// Refused, the message naming each channel.
    Refused(&'static [&'static str]),
}

/// The matrix: (faults, on foam, on direct, what it should give).
fn matrix() -> Vec<(&'static str, bool, bool, Want)> {
    use Action as A;
    use Verdict as V;
    vec![
        ("", true, true, Want::Saved(&[], 0.01)),
        (
            "dead:SG3",
            true,
            true,
            Want::Saved(
                &[("SG3", V::Dead, A::Dropped), ("SG1", V::Ok, A::Dropped)],
                0.035,
            ),
        ),
        (
            "disconnected:SG4",
            true,
            true,
            Want::Saved(&[("SG4", V::Disconnected, A::Dropped)], 0.035),
        ),
        (
            "inverted:SG2",
            true,
            true,
            Want::Saved(&[("SG2", V::Inverted, A::Flipped)], 0.01),
        ),
        (
            "gain:SG1:3",
            true,
            true,
            Want::Saved(&[("SG1", V::GainOff, A::Dropped)], 0.035),
        ),
        (
            "gain:SG3:0.2",
            true,
            false,
            Want::Saved(&[("SG3", V::GainOff, A::Dropped)], 0.035),
        ),
        (
            "spike:SG2:1V",
            true,
            true,
            Want::Saved(&[("SG2", V::Spikes, A::Despiked)], 0.01),
        ),
        (
            "spike:P1:2V",
            true,
            false,
            Want::Saved(&[("P1", V::Spikes, A::Despiked)], 0.01),
        ),
        (
            "step:SG3:50mV",
            true,
            true,
            Want::Saved(&[("SG3", V::BaselineStep, A::Rebased)], 0.01),
        ),
        (
            "drift:SG1:0.3V",
            true,
            true,
            Want::Saved(&[("SG1", V::Drift, A::Detrended)], 0.01),
        ),
        (
            "drift:P1:0.2V",
            true,
            false,
            Want::Saved(&[("P1", V::Drift, A::Detrended)], 0.01),
        ),
        ("trigger:P1", true, true, Want::Saved(&[], 0.01)),
        ("trigger_offset:1.5ms", true, true, Want::Saved(&[], 0.01)),
        ("trigger_offset:-1ms", true, false, Want::Saved(&[], 0.01)),
        ("pretrigger:0.3ms", true, true, Want::Saved(&[], 0.01)),
        (
            "dead:SG1,dead:SG2",
            true,
            false,
            Want::Saved(
                &[("SG1", V::Dead, A::Dropped), ("SG2", V::Dead, A::Dropped)],
                0.11,
            ),
        ),
        ("swap:SG1:P2", true, true, Want::Refused(&["SG1", "P2"])),
        ("swap:P1:P2", true, true, Want::Refused(&["P1", "P2"])),
        ("swap:P1:SG2", true, false, Want::Refused(&["P1", "SG2"])),
        ("dead:P1", true, false, Want::Refused(&["P1"])),
        (
            "dead:SG1,dead:SG2,dead:SG3",
            true,
            false,
            Want::Refused(&["fewer than two usable gauges"]),
        ),
    ]
}

fn scenario(faults: &[(&str, bool, bool)]) -> String {
    let mut s = String::from("[blasts.p]\npulse = \"friedlander:1.2MPa:6ms:1.0\"\n");
    for (k, (f, foam, direct)) in faults.iter().enumerate() {
        let list: Vec<String> = f
            .split(',')
            .filter(|x| !x.is_empty())
            .map(|x| format!("{x:?}"))
            .collect();
        for (kind, on, body) in [("F", *foam, FOAM), ("D", *direct, DIRECT)] {
            if on {
                s += &format!(
                    "[[shot]]\nid = \"{kind}{k:02}\"\nseed = {}\nlayout = \"h5\"\n{body}faults = [{}]\n",
                    300 + k,
                    list.join(", ")
                );
            }
        }
    }
    s
}

fn settings(factor: f64) -> ReduceSettings {
    ReduceSettings {
        calibration: CalibrationChoice::Factor(factor),
        window: Window::Auto,
        models: ModelSettings::none(),
        ..ReduceSettings::default()
    }
}

fn truth(dir: &Path, id: &str) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join(format!("{id}.truth.json"))).unwrap())
        .unwrap()
}

fn faults_of(r: &ShotReduction) -> Vec<(String, Verdict, Action)> {
    r.instruments
        .iter()
        .filter(|f| f.verdict != Verdict::Ok || f.action != Action::None)
        .map(|f| (f.channel.clone(), f.verdict, f.action))
        .collect()
}

/// The fault matrix on the twin's records: detection, actions, the figures' errors.
#[test]
fn the_fault_matrix() {
    let m = matrix();
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("faults.toml");
    let cells: Vec<(&str, bool, bool)> = m.iter().map(|(f, a, b, _)| (*f, *a, *b)).collect();
    std::fs::write(&sc, scenario(&cells)).unwrap();
    let out = dir.path().join("out");
    blastlab::twin::run(&sc, &out).unwrap();
    let (mut detected, mut cases) = (0, 0);
    let mut table = Vec::new();
    for (k, (fault, foam, direct, want)) in m.iter().enumerate() {
        for (kind, on) in [("F", *foam), ("D", *direct)] {
            if !on {
                continue;
            }
            let id = format!("{kind}{k:02}");
            let t = truth(&out, &id);
            let factor = t["rod"]["factor_pa_per_v"].as_f64().unwrap();
            let rec = read_record(&out.join(format!("{id}.h5"))).unwrap().record;
            let got = shot(&rec, &settings(factor));
            cases += 1;
            match want {
                Want::Saved(verdicts, tol) => {
                    let r = got.unwrap_or_else(|e| panic!("{id} ({fault}): refused: {e}"));
                    let found = faults_of(&r);
                    for (ch, v, a) in verdicts.iter() {
                        assert!(
                            found.iter().any(|f| f.0 == *ch && f.1 == *v && f.2 == *a),
                            "{id} ({fault}): expected {ch} {v:?} {a:?}, found {found:?}"
                        );
                    }
                    // no verdict the fault does not explain
                    for f in &found {
                        assert!(
                            verdicts.iter().any(|(ch, _, _)| *ch == f.0)
                                || (f.1 == Verdict::Ok && f.2 == Action::Dropped),
                            "{id} ({fault}): a false alarm {f:?}"
                        );
                    }
                    let err = if kind == "F" {
                        let want = t["transmitted"]["plateau_pa"].as_f64().unwrap();
                        let got = r.transmitted.as_ref().unwrap().plateau_pa.unwrap();
                        // the stated uncertainty covers the error where gauges were dropped
                        let unc = r
                            .transmitted
                            .as_ref()
                            .unwrap()
                            .uncertainty_rel
                            .unwrap_or(0.0);
                        let e = got / want - 1.0;
                        assert!(
                            e.abs() <= tol.max(2.0 * unc),
                            "{id} ({fault}): plateau {got} vs {want} ({e:+.4}, unc {unc})"
                        );
                        let pk = r.applied.as_ref().unwrap().peak_pa
                            / t["applied"]["peak_pa"].as_f64().unwrap()
                            - 1.0;
                        // the Kulite's 240 kHz ring, down to 16% under the peak's 4.8 us average, is ~2% of
                        // an analytic pulse's jump
                        assert!(pk.abs() < 0.03, "{id} ({fault}): applied peak {pk:+.4}");
                        e
                    } else {
                        let d = r
                            .direct
                            .as_ref()
                            .unwrap()
                            .against_p1
                            .as_ref()
                            .or(r.direct.as_ref().unwrap().against_reference.as_ref())
                            .unwrap()
                            .drift_rel;
                        assert!(d.abs() <= *tol, "{id} ({fault}): implied factor {d:+.4}");
                        d
                    };
                    if !verdicts.is_empty() {
                        detected += 1;
                    } else {
                        cases -= 1;
                    }
                    table.push(format!(
                        "{id:4} {fault:32} saved  error {:+.2}%",
                        100.0 * err
                    ));
                }
                Want::Refused(names) => {
                    let e = match got {
                        Err(e) => e,
                        Ok(r) => panic!("{id} ({fault}): not refused: {:?}", faults_of(&r)),
                    };
                    assert!(e.is_bad_input(), "{id}: {e}");
                    let msg = e.to_string();
                    for n in names.iter() {
                        assert!(msg.contains(n), "{id} ({fault}): {msg} does not name {n}");
                    }
                    assert!(!matches!(e, ReduceError::Compare { .. }));
                    detected += 1;
                    table.push(format!(
                        "{id:4} {fault:32} refused: {}",
                        &msg[..msg.len().min(90)]
                    ));
                }
            }
        }
    }
    eprintln!(
        "fault matrix: {detected} of {cases} faulted records detected\n{}",
        table.join("\n")
    );
    assert_eq!(detected, cases);
}

/// A direct shot written by this test alone (no blastlab code): the DAQ triggered on P1 at
/// the face, P2 45 mm upstream seeing the incident shock 75 us before the trigger and the
/// reflected one 100 us after it, then the wall's pressure; four gauges reading the face's
/// pressure 6.78 us late (R1's gauge station over its wave speed) over a factor `factor`,
/// with bending, the rod's 64.2 us ring, one-pole 100 kHz amplifiers, noise and a 16-bit
/// converter. `fault` changes one gauge: "", "dead:K", "inverted:K".
struct Writer {
    fs: f64,
    factor: f64,
    peak: f64,
    fault: (&'static str, usize),
    seed: u64,
}

impl Writer {
    fn record_text(&self, name: &str) -> String {
        let fs = self.fs;
        let pre = (2e-3 * fs) as usize;
        let n = pre + (10e-3 * fs) as usize;
        let (td, b) = (6e-3, 1.0);
        let face = |t: f64| {
            if (0.0..td).contains(&t) {
                self.peak * (1.0 - t / td) * (-b * t / td).exp()
            } else {
                0.0
            }
        };
        let (t_inc, t_ref) = (-75e-6, 100e-6);
        let p2 = |t: f64| {
            if t >= t_ref {
                face(t)
            } else if t >= t_inc {
                0.4 * self.peak * (-(t - t_inc) / td).exp()
            } else {
                0.0
            }
        };
        let delay = 0.03425 / (69e9f64 / 2700.0).sqrt();
        let ring_t = 64.2e-6;
        let bend = [0.04, 0.01, -0.04, -0.01];
        // a small generator of the test's own
        let mut z = self.seed.wrapping_add(0x1234_5678);
        let mut unif = move || {
            z = z
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((z >> 11) as f64) / (1u64 << 53) as f64
        };
        let mut gauss = move || {
            let (a, c) = (unif().max(1e-300), unif());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * c).cos()
        };
        let alpha = 1.0 - (-std::f64::consts::TAU * 100e3 / fs).exp();
        let lsb = 20.0 / 65536.0;
        let q = |v: f64| ((v.clamp(-10.0, 10.0) / lsb).round() * lsb) as f32;
        let mut state = [0.0f64; 6];
        let mut out = String::new();
        // each shot its own id (the file's stem): calibration counts a shot once
        let id = name.split('.').next().unwrap_or("W1");
        out += &format!("# shot_id: {id}\n# kind: direct\n");
        out += &format!("# sample_rate_hz: {fs}\n# trigger_sample: {pre}\n");
        out += "# date: 2026-11-16\n# rod_id: R1\n";
        for p in ["P1", "P2"] {
            out += &format!("# channel.{p}.kind: pressure\n# channel.{p}.unit: V\n# channel.{p}.sensitivity_pa_per_v: 400000\n");
        }
        out += "t_s,P1,P2,SG1,SG2,SG3,SG4\n";
        for i in 0..n {
            let t = (i as f64 - pre as f64) / fs;
            let tg = t - delay;
            let ring = if tg > 0.0 {
                0.25 * face(0.0) * (-tg / 2e-3).exp() * (std::f64::consts::TAU * tg / ring_t).sin()
            } else {
                0.0
            };
            let mut raw = [face(t) / 4e5, p2(t) / 4e5, 0.0, 0.0, 0.0, 0.0];
            for k in 0..4 {
                raw[2 + k] = (face(tg) * (1.0 + bend[k]) + ring) / self.factor;
            }
            let mut row = vec![format!("{t:.9}")];
            for (k, v) in raw.iter().enumerate() {
                state[k] += alpha * (v - state[k]);
                let noise = if k < 2 { 2e-3 } else { 1.5e-3 };
                let mut x = state[k] + noise * gauss();
                let g = k.wrapping_sub(2);
                match self.fault {
                    ("dead", j) if j == g => x = 0.0,
                    ("inverted", j) if j == g => x = -x,
                    _ => {}
                }
                row.push(format!("{}", q(x)));
            }
            out += &row.join(",");
            out += "\n";
        }
        out
    }

    fn record(&self, dir: &Path, name: &str) -> Record {
        let p = dir.join(name);
        std::fs::write(&p, self.record_text(name)).unwrap();
        read_record(&p).unwrap().record
    }
}

/// P1 and P2 tell the same story on records not made by the twin: the factors against
/// each within 0.5% of the truth and within 0.3% of each other, with the DAQ triggered on
/// P1 (P2's incident shock before the trigger), at three blast levels; P2's fronts read
/// right.
#[test]
fn p1_and_p2_agree_on_an_independent_writer_s_shots() {
    let dir = tempfile::tempdir().unwrap();
    let factor = 6.1e5;
    let recs: Vec<Record> = [0.8e6, 1.0e6, 1.3e6]
        .iter()
        .enumerate()
        .map(|(k, p)| {
            Writer {
                fs: 625e3,
                factor,
                peak: *p,
                fault: ("", 9),
                seed: k as u64,
            }
            .record(dir.path(), &format!("W{k}.csv"))
        })
        .collect();
    // P2's incident front before the trigger, the reflected one after it
    let c = blastlab::dsp::condition::condition(&recs[1], &Default::default()).unwrap();
    let p2 = c.pressure("P2").unwrap();
    let (inc, refl) = (
        c.time(p2.arrival.unwrap().index),
        c.time(p2.reflected.unwrap().index),
    );
    assert!((inc + 75e-6).abs() < 4e-6, "P2 incident at {inc}");
    assert!((refl - 100e-6).abs() < 4e-6, "P2 reflected at {refl}");
    let shots: Vec<DirectShot> = recs
        .iter()
        .map(|r| DirectShot {
            record: r,
            file: "writer",
            sha256: "-",
        })
        .collect();
    let delay = Some(0.03425 / (69e9f64 / 2700.0).sqrt());
    let against = |reference: &str| {
        fit_rod(&shots, "R1", reference, Window::Auto, delay)
            .unwrap()
            .combined
            .factor_pa_per_v
    };
    let (f2, f1) = (against("P2"), against("P1"));
    eprintln!(
        "writer's shots: against P2 {f2:.1} ({:+.3}%), against P1 {f1:.1} ({:+.3}%)",
        100.0 * (f2 / factor - 1.0),
        100.0 * (f1 / factor - 1.0)
    );
    assert!((f2 / factor - 1.0).abs() < 0.005, "P2: {f2}");
    assert!((f1 / factor - 1.0).abs() < 0.005, "P1: {f1}");
    assert!((f1 / f2 - 1.0).abs() < 0.003, "P1 {f1} vs P2 {f2}");
    let fit = fit_rod(&shots, "R1", "P2", Window::Auto, delay).unwrap();
    assert!(fit.warnings.is_empty(), "{:?}", fit.warnings);
}

/// Faults made by the test's own writer (no twin code): a dead gauge dropped, an inverted
/// one flipped, the factor still within 3.5% / 0.5%.
#[test]
fn faults_made_outside_the_twin_are_caught() {
    let dir = tempfile::tempdir().unwrap();
    let factor = 6.1e5;
    for (fault, verdict, action, tol) in [
        (("dead", 2), Verdict::Dead, Action::Dropped, 0.035),
        (("inverted", 1), Verdict::Inverted, Action::Flipped, 0.005),
    ] {
        let rec = Writer {
            fs: 625e3,
            factor,
            peak: 1.0e6,
            fault,
            seed: 9,
        }
        .record(dir.path(), "F.csv");
        let r = shot(&rec, &settings(factor)).unwrap();
        let ch = format!("SG{}", fault.1 + 1);
        assert!(
            r.instruments
                .iter()
                .any(|f| f.channel == ch && f.verdict == verdict && f.action == action),
            "{fault:?}: {:?}",
            faults_of(&r)
        );
        let d = r.direct.unwrap().against_p1.unwrap().drift_rel;
        assert!(d.abs() < tol, "{fault:?}: {d}");
    }
}

/// Any sample rate: the same shot at 250 kHz, 625 kHz, 1.25 MHz and 2.5 MHz reduces to its
/// truth (windows, fronts, ring and filter follow the rate).
#[test]
fn the_same_shot_at_four_sample_rates() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = String::from("[blasts.p]\npulse = \"friedlander:1.2MPa:6ms:1.0\"\n");
    let rates = ["250kHz", "625kHz", "1.25MHz", "2.5MHz"];
    for (k, r) in rates.iter().enumerate() {
        s += &format!(
            "[[shot]]\nid = \"R{k}\"\nseed = 77\nlayout = \"h5\"\n{FOAM}faults = [\"rate:{r}\"]\n"
        );
        s += &format!("[[shot]]\nid = \"Q{k}\"\nseed = 78\nlayout = \"h5\"\n{DIRECT}faults = [\"rate:{r}\"]\n");
    }
    let sc = dir.path().join("rates.toml");
    std::fs::write(&sc, s).unwrap();
    let out = dir.path().join("out");
    blastlab::twin::run(&sc, &out).unwrap();
    let mut plateaus = Vec::new();
    for (k, r) in rates.iter().enumerate() {
        let t = truth(&out, &format!("R{k}"));
        let factor = t["rod"]["factor_pa_per_v"].as_f64().unwrap();
        let rec = read_record(&out.join(format!("R{k}.h5"))).unwrap().record;
        let red = shot(&rec, &settings(factor)).unwrap();
        assert!(faults_of(&red).is_empty(), "{r}: {:?}", faults_of(&red));
        let tr = red.transmitted.as_ref().unwrap();
        let want = t["transmitted"]["plateau_pa"].as_f64().unwrap();
        let e = tr.plateau_pa.unwrap() / want - 1.0;
        let w = red.filter_window_s;
        eprintln!(
            "{r}: plateau {:+.3}%, window {:.2} us, applied peak {:+.3}%",
            100.0 * e,
            w * 1e6,
            100.0
                * (red.applied.as_ref().unwrap().peak_pa
                    / t["applied"]["peak_pa"].as_f64().unwrap()
                    - 1.0)
        );
        assert!(e.abs() < 0.01, "{r}: plateau {e:+.4}");
        assert!(
            (w / t["rod"]["ring_period_s"].as_f64().unwrap() - 1.0).abs() < 0.03,
            "{r}: window {w}"
        );
        let a = red.applied.as_ref().unwrap();
        // 3%: at 625 kHz and above the Kulite's ring is down to 16% under the 4.8 us average
        // (2% of an analytic pulse's jump); below, the peak is read past the ring
        assert!(
            (a.peak_pa / t["applied"]["peak_pa"].as_f64().unwrap() - 1.0).abs() < 0.03,
            "{r}"
        );
        assert!(
            (a.impulse_pa_s / t["applied"]["impulse_pa_s"].as_f64().unwrap() - 1.0).abs() < 0.01,
            "{r}"
        );
        assert!(
            (a.arrival_s - t["applied"]["arrival_s"].as_f64().unwrap()).abs() < 2.0 / 250e3,
            "{r}"
        );
        plateaus.push(tr.plateau_pa.unwrap());
        // the direct shot: the factor it implies
        let rec = read_record(&out.join(format!("Q{k}.h5"))).unwrap().record;
        let red = shot(&rec, &settings(factor)).unwrap();
        let d = red.direct.unwrap().against_p1.unwrap().drift_rel;
        assert!(d.abs() < 0.01, "{r}: direct shot's factor {d:+.4}");
    }
    let (lo, hi) = plateaus
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), p| (l.min(*p), h.max(*p)));
    assert!(hi / lo - 1.0 < 0.01, "{plateaus:?}");
}

/// A record triggered anywhere reduces to the same figures: moving the trigger index moves
/// the time origin only.
#[test]
fn moving_the_trigger_moves_the_time_origin_only() {
    let rec = read_record(&common::fixture("twin/F384-L200.mcap"))
        .unwrap()
        .record;
    let s = settings(6.13e5);
    let base = shot(&rec, &s).unwrap();
    let trig = rec.trigger_sample();
    for shift in [-1200i64, -300, 600, 1250, 4000] {
        let mut moved = rec.clone();
        moved.meta.set("trigger_sample", trig + shift);
        let r = shot(&moved, &s).unwrap();
        let dt = shift as f64 / rec.sample_rate_hz();
        let (a, b) = (
            base.transmitted.as_ref().unwrap(),
            r.transmitted.as_ref().unwrap(),
        );
        assert_eq!(a.plateau_pa, b.plateau_pa, "shift {shift}");
        assert_eq!(a.peak_pa, b.peak_pa);
        assert_eq!(a.impulse_pa_s, b.impulse_pa_s);
        let (p, q) = (base.applied.as_ref().unwrap(), r.applied.as_ref().unwrap());
        assert_eq!(p.peak_pa, q.peak_pa);
        assert_eq!(p.impulse_pa_s, q.impulse_pa_s);
        assert!(
            (q.arrival_s - (p.arrival_s - dt)).abs() < 1e-12,
            "shift {shift}"
        );
        assert!((b.arrival_s - (a.arrival_s - dt)).abs() < 1e-12);
        assert_eq!(faults_of(&r), faults_of(&base));
    }
}

/// No false alarm: every bundled fixture's shots and the real exports' channels are ok.
#[test]
fn no_false_alarms_on_the_fixtures_and_the_real_exports() {
    let dir = common::fixture("twin");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
        if !["csv", "h5", "mcap"].contains(&ext) {
            continue;
        }
        let rec = read_record(&p).unwrap().record;
        if !rec.shot_kind().is_blast() {
            continue;
        }
        let r = shot(&rec, &settings(6.13e5)).unwrap();
        assert!(
            faults_of(&r).is_empty(),
            "{}: {:?}",
            p.display(),
            faults_of(&r)
        );
        assert!(
            r.instruments.len() >= 6,
            "{}: every channel judged",
            p.display()
        );
    }
    // the real exports: the incident bar's two gauges (A1, A2) and the transmission bar's
    // (A3, A4), each pair conditioned as gauges at one station: every verdict ok
    for e in std::fs::read_dir(common::fixture("external-daq")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|x| x.to_str()) != Some("txt") {
            continue;
        }
        let rec = read_record(&p).unwrap().record;
        for pair in [["A1", "A2"], ["A3", "A4"]] {
            let opts = blastlab::dsp::condition::ConditionOptions {
                gauges: Some(pair.iter().map(|s| s.to_string()).collect()),
                ..Default::default()
            };
            let c = blastlab::dsp::condition::condition(&rec, &opts)
                .unwrap_or_else(|e| panic!("{} {pair:?}: {e}", p.display()));
            let bad: Vec<String> = c
                .instruments
                .iter()
                .filter(|f| f.is_fault() || f.action != Action::None)
                .map(|f| f.line())
                .collect();
            assert!(bad.is_empty(), "{} {pair:?}: {bad:?}", p.display());
        }
    }
}

/// The lab's word wins over the data's verdict, with a note of what the data showed; an
/// unknown status is refused naming the channel.
#[test]
fn a_stated_status_wins_with_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let sc = dir.path().join("s.toml");
    std::fs::write(
        &sc,
        format!(
            "[blasts.p]\npulse = \"friedlander:1.2MPa:6ms:1.0\"\n[[shot]]\nid = \"S\"\nseed = 5\nlayout = \"h5\"\n{FOAM}faults = [\"inverted:SG2\"]\n"
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    blastlab::twin::run(&sc, &out).unwrap();
    let t = truth(&out, "S");
    let factor = t["rod"]["factor_pa_per_v"].as_f64().unwrap();
    let mut rec = read_record(&out.join("S.h5")).unwrap().record;
    // the lab says SG2 is fine: kept as recorded (the plateau then half low), noted
    rec.meta.set("channel.SG2.status", "ok");
    let r = shot(&rec, &settings(factor)).unwrap();
    let f = r.instruments.iter().find(|f| f.channel == "SG2").unwrap();
    assert_eq!((f.verdict, f.action), (Verdict::Ok, Action::None));
    assert!(f.evidence.contains("the data show: inverted"), "{f:?}");
    let plateau = r.transmitted.unwrap().plateau_pa.unwrap();
    let want = t["transmitted"]["plateau_pa"].as_f64().unwrap();
    assert!(plateau < 0.6 * want, "{plateau} vs {want}");
    // the lab says SG3 is dead: dropped although the data look fine
    rec.meta.set("channel.SG2.status", "inverted");
    rec.meta.set("channel.SG3.status", "dead");
    let r = shot(&rec, &settings(factor)).unwrap();
    let f = r.instruments.iter().find(|f| f.channel == "SG3").unwrap();
    assert_eq!(f.action, Action::Dropped);
    assert!(f.evidence.contains("the data show: ok"), "{f:?}");
    let plateau = r.transmitted.unwrap().plateau_pa.unwrap();
    assert!((plateau / want - 1.0).abs() < 0.035, "{plateau} vs {want}");
    rec.meta.set("channel.SG3.status", "broken-ish");
    let e = shot(&rec, &settings(factor)).unwrap_err();
    assert!(
        e.is_bad_input() && e.to_string().contains("channel.SG3.status"),
        "{e}"
    );
}
