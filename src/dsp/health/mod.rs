//! Instrument health: a verdict for every channel of a shot, with its evidence and the
//! action taken, before any figure is computed from it.
//!
//! A lab's commonest accidents are instrument faults, and each one left alone gives a
//! figure that is quietly wrong (a dead gauge takes a quarter off the transmitted plateau,
//! an inverted one half). The checks, in the order they run (the table of verdicts, their
//! evidence and actions is in `docs/REDUCTION.md`):
//!
//! - **dead**: the channel holds fewer than three distinct values over the whole record (a
//!   flat line, or one toggling between two converter codes);
//! - **spikes** ([`super::spikes`]), a **baseline step** or a **drift** in the quiet part
//!   ([`super::quiet`]): corrected where they are found (despiked, the baseline read after
//!   the step, the drift's line removed), with a note;
//! - **clipped** ([`super::clipping`]): noted (its extreme is not measured);
//! - **wrong place** (timing): the four gauges sit at one station, so they feel the face's
//!   load within a sample of each other and never before P1 at the face does, and P2, 45 mm
//!   upstream, sees the incident shock before P1. A gauge whose first front precedes its
//!   siblings' by more than a level span ([`super::arrival::LEVEL_S`]) carries a
//!   pressure-shaped signal; P2's first front after P1's, or P1's after the rod's, puts a
//!   pressure channel in the wrong place. Channels in the wrong place are refused, naming
//!   them (a swap of a gauge with P2, of P1 with P2);
//! - among the gauges, on the loading window (from the gauges' front, up to
//!   [`LOADING_S`]), each against the sample-wise median of its usable siblings:
//!   **disconnected** (its rms there under [`NOISE_ONLY`] times its quiet noise while a
//!   sibling's is above [`SIGNAL`] times its own: noise only), **inverted** (correlation
//!   below `-`[`MIN_CORRELATION`]: flipped), **unlike its siblings** (|correlation| below
//!   [`MIN_CORRELATION`]: dropped), **gain off** (the least-squares gain against the siblings
//!   outside `1/`[`MAX_GAIN`] .. [`MAX_GAIN`]: dropped, the worst first, the others judged
//!   again without it). The batch's spread and a seated specimen's bending keep healthy
//!   gauges within 15% of each other; the limits are far outside that.
//!
//! Dropped gauges leave the mean; when the four gauges are 90 degrees apart (SG1 opposite
//! SG3, SG2 opposite SG4) the transmitted stress is then the mean of the opposite pairs that
//! are still whole (each pair's mean cancels the bending about its axis exactly), and a
//! gauge whose opposite is out is left out of the mean too. The figures' uncertainty widens:
//! the mean of k gauges departs from the four-gauge mean the calibration was made with by
//! the batch's gauge-factor spread ([`GAUGE_SPREAD`]) times sqrt(1/k - 1/4), and without a
//! whole pair by half the bending flag as well. Fewer than two usable gauges, or no usable
//! applied pressure, is refused.
//!
//! A lab can state a channel's status in the record's metadata or a campaign's manifest
//! (`channel.SG3.status = "dead"`; [`Status`]): the lab's word wins, and a note says when
//! the data show otherwise.
//!
//! Pure functions on slices: no I/O.

mod gauges;
mod pressures;
mod verdict;

use gauges::*;
use pressures::*;
pub use verdict::{Action, Finding, Status, Verdict};

/// The loading window the gauges are compared over (s): the first 5 ms after their front.
pub const LOADING_S: f64 = 5e-3;
/// A gauge whose rms over the loading window is under this many quiet-noise deviations
/// holds noise only.
pub const NOISE_ONLY: f64 = 3.0;
/// ... while a sibling shows a signal of at least this many of its own.
pub const SIGNAL: f64 = 30.0;
/// A usable gauge correlates with its siblings' median at least this well (in sign).
pub const MIN_CORRELATION: f64 = 0.5;
/// A gauge's gain against its siblings may lie within 1/MAX_GAIN .. MAX_GAIN.
pub const MAX_GAIN: f64 = 1.5;
/// The relative spread (one deviation) of a semiconductor gauge batch's gauge factors: the
/// twin's batch (1.03, 0.98, 1.01, 0.97) has 2.7%; a lab's matched set a few percent.
pub const GAUGE_SPREAD: f64 = 0.03;
/// A channel without a front that moves more than this many quiet noise deviations from its
/// baseline holds a signal ([`Verdict::NoFront`]), not noise: twice the front threshold
/// ([`crate::dsp::arrival::THRESHOLD_SIGMAS`]), so that noise's own extremes over a long record
/// (about five deviations in a million samples) never reach it.
pub const NO_FRONT_SIGMAS: f64 = 2.0 * super::arrival::THRESHOLD_SIGMAS;

/// A gauge channel as the checks see it.
#[derive(Debug, Clone, Copy)]
pub struct GaugeView<'a> {
    pub name: &'a str,
    /// Baseline removed and despiked, over the analysis span (from the record's start).
    pub x: &'a [f64],
    /// Its quiet noise.
    pub noise: f64,
    /// Its first front (fractional index), on the final baseline.
    pub front: Option<f64>,
    /// Fewer than three distinct values in the record.
    pub dead: bool,
    pub status: Option<Status>,
}

/// A pressure channel as the checks see it.
#[derive(Debug, Clone, Copy)]
pub struct PressureView<'a> {
    pub name: &'a str,
    /// Baseline removed and despiked, over the analysis span.
    pub x: &'a [f64],
    /// Its quiet noise (in the unit of `x`).
    pub noise: f64,
    pub front: Option<f64>,
    pub dead: bool,
    pub status: Option<Status>,
}

/// What the checks decided for the gauges and pressures.
#[derive(Debug, Clone, PartialEq)]
pub struct Assessment {
    pub findings: Vec<Finding>,
    /// Each gauge's weight in the mean: +1 kept, -1 flipped, 0 out.
    pub gauge_sign: Vec<f64>,
    /// Pressure channels that cannot be used (dead, disconnected).
    pub unusable_pressures: Vec<String>,
    /// The relative uncertainty the dropped gauges add to the transmitted figures.
    pub uncertainty_rel: f64,
    /// Why the shot cannot be reduced, when it cannot.
    pub refusal: Option<String>,
}

impl Assessment {
    /// Whether any gauge was dropped (the transmitted figures rest on fewer gauges).
    pub fn degraded(&self) -> bool {
        self.gauge_sign.contains(&0.0)
    }
}

/// Whether a channel holds fewer than three distinct values (a dead channel), from its
/// one-pass summary ([`crate::record::stats`]).
pub fn is_dead(x: &[f32]) -> bool {
    crate::record::stats::summarize(x).at_most_two_values()
}

/// The checks of the module doc on a shot's gauges and pressure channels, sampled at `fs`.
/// `face` names the pressure at the loaded face (P1), `upstream` the one upstream of it
/// (P2); `need_face` says whether the figures need the face's pressure (a foam shot).
pub fn assess(
    g: &[GaugeView],
    p: &[PressureView],
    fs: f64,
    face: &str,
    upstream: &str,
) -> Assessment {
    let mut findings: Vec<Finding> = Vec::new();
    let mut out = vec![false; g.len()];

    // dead gauges
    for (k, v) in g.iter().enumerate() {
        if v.dead {
            out[k] = true;
            findings.push(Finding::new(
                v.name,
                Verdict::Dead,
                Action::Dropped,
                "fewer than three distinct values over the record (a flat line)".into(),
            ));
        }
    }
    // the gauges' common front and the loading window
    let mut fronts: Vec<f64> = g
        .iter()
        .enumerate()
        .filter(|(k, _)| !out[*k])
        .filter_map(|(_, v)| v.front)
        .collect();
    let front = (!fronts.is_empty()).then(|| median_of(&mut fronts));
    let span = g.iter().map(|v| v.x.len()).min().unwrap_or(0);
    let mut verdicts = GaugeVerdicts {
        findings,
        sign: vec![1.0; g.len()],
        out,
        refusal: None,
        wrong_gauges: Vec::new(),
    };
    if let Some(f) = front {
        loaded_gauge_checks(g, f, span, fs, &mut verdicts);
    } else {
        // no gauge shows a front: the station's checks cannot be made, and a gauge that
        // moves far out of its noise is not called ok
        for (k, v) in g.iter().enumerate() {
            if verdicts.out[k] {
                continue;
            }
            if let Some(evidence) = no_front(v.x, v.noise, fs) {
                verdicts.findings.push(Finding::new(
                    v.name,
                    Verdict::NoFront,
                    Action::Noted,
                    format!(
                        "{evidence}: the rod's arrival and bending are not measured, nor are the gauges' station checks (noise only, timing, gain) made"
                    ),
                ));
            }
        }
    }
    let GaugeVerdicts {
        mut findings,
        mut sign,
        mut out,
        mut refusal,
        mut wrong_gauges,
    } = verdicts;

    let (mut unusable, mut wrong_pressures) =
        pressure_checks(g, p, (face, upstream), fs, &wrong_gauges, &mut findings);

    // the lab's word wins
    apply_status(g, p, &mut findings, &mut sign, &mut out, &mut unusable);
    let overridden = |name: &str| {
        g.iter()
            .map(|v| (v.name, v.status))
            .chain(p.iter().map(|v| (v.name, v.status)))
            .any(|(n, s)| n == name && s.is_some())
    };
    wrong_gauges.retain(|&k| !overridden(g[k].name));
    wrong_pressures.retain(|n| !overridden(n));
    if refusal.is_none() && (!wrong_gauges.is_empty() || !wrong_pressures.is_empty()) {
        let names: Vec<&str> = wrong_gauges
            .iter()
            .map(|&k| g[k].name)
            .chain(wrong_pressures.iter().copied())
            .collect();
        refusal = Some(misplaced_refusal(&names));
    }
    let no_pair = keep_whole_pairs(g, &mut out, &mut findings);
    let kept = |out: &[bool]| (0..g.len()).filter(|k| !out[*k]).count();
    let k = kept(&out);
    if refusal.is_none() && !g.is_empty() && k < 2 && front.is_some() {
        refusal = Some(format!(
            "fewer than two usable gauges ({}): the transmitted stress cannot be had",
            if k == 0 {
                "none".to_string()
            } else {
                (0..g.len())
                    .filter(|j| !out[*j])
                    .map(|j| g[j].name)
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        ));
    }
    let uncertainty_rel = kept_uncertainty(k, g.len(), no_pair);
    let gauge_sign: Vec<f64> = (0..g.len())
        .map(|k| if out[k] { 0.0 } else { sign[k] })
        .collect();
    // every channel without a finding is ok
    for name in g.iter().map(|v| v.name).chain(p.iter().map(|v| v.name)) {
        if !findings.iter().any(|f| f.channel == name) {
            findings.push(Finding::new(name, Verdict::Ok, Action::None, "".into()));
        }
    }
    Assessment {
        findings,
        gauge_sign,
        unusable_pressures: unusable,
        uncertainty_rel,
        refusal,
    }
}

/// What the mean rests on: with four gauges 90 degrees apart and some out, whole opposite
/// pairs only (a gauge whose opposite is out is left out too, its bending would not
/// cancel); true when no whole pair is left.
fn keep_whole_pairs(g: &[GaugeView], out: &mut [bool], findings: &mut Vec<Finding>) -> bool {
    let kept = |out: &[bool]| (0..g.len()).filter(|k| !out[*k]).count();
    let mut no_pair = false;
    if g.len() == 4 && kept(out) < 4 {
        let whole: Vec<(usize, usize)> = [(0usize, 2usize), (1, 3)]
            .into_iter()
            .filter(|(a, b)| !out[*a] && !out[*b])
            .collect();
        if whole.is_empty() {
            no_pair = true;
        } else {
            for k in 0..4 {
                if !out[k] && !whole.iter().any(|(a, b)| *a == k || *b == k) {
                    out[k] = true;
                    let opposite = g[(k + 2) % 4].name;
                    findings.push(Finding::new(
                        g[k].name,
                        Verdict::Ok,
                        Action::Dropped,
                        format!(
                            "left out of the mean: its opposite gauge {opposite} is out, so its bending would not cancel"
                        ),
                    ));
                }
            }
        }
    }
    no_pair
}

/// The mean's uncertainty from the gauges left out: `k` of `n` kept (GAUGE_SPREAD, the
/// gauges' spread), and half the bending flag more when no whole opposite pair is left.
fn kept_uncertainty(k: usize, n: usize, no_pair: bool) -> f64 {
    if k > 0 && k < n {
        let base = GAUGE_SPREAD * (1.0 / k as f64 - 1.0 / n as f64).max(0.0).sqrt();
        if no_pair {
            base.hypot(0.5 * super::gauges::BENDING_FLAG)
        } else {
            base
        }
    } else {
        0.0
    }
}

/// The lab's stated statuses over the data's verdicts, with a note where they differ.
fn apply_status(
    g: &[GaugeView],
    p: &[PressureView],
    findings: &mut Vec<Finding>,
    sign: &mut [f64],
    out: &mut [bool],
    unusable: &mut Vec<String>,
) {
    let shown = |findings: &[Finding], name: &str| -> String {
        let f: Vec<&str> = findings
            .iter()
            .filter(|f| f.channel == name && f.is_fault())
            .map(|f| f.verdict.as_str())
            .collect();
        if f.is_empty() {
            "ok".into()
        } else {
            f.join(", ")
        }
    };
    for (k, v) in g.iter().enumerate() {
        let Some(s) = v.status else { continue };
        let data = shown(findings, v.name);
        // the data's verdicts that decide use give way to the lab's
        findings.retain(|f| f.channel != v.name || f.verdict.keeps_channel());
        let (action, said) = match s {
            Status::Ok => {
                out[k] = false;
                sign[k] = 1.0;
                (Action::None, "ok")
            }
            Status::Drop => {
                out[k] = true;
                (Action::Dropped, "out of use")
            }
            Status::Inverted => {
                out[k] = false;
                sign[k] = -1.0;
                (Action::Flipped, "inverted")
            }
        };
        let verdict = match s {
            Status::Ok => Verdict::Ok,
            Status::Drop => Verdict::Dead,
            Status::Inverted => Verdict::Inverted,
        };
        findings.push(Finding::new(
            v.name,
            verdict,
            action,
            format!(
                "the lab states it {said} (channel.{}.status){}",
                v.name,
                if data == "ok" && s == Status::Ok {
                    String::new()
                } else {
                    format!("; the data show: {data}")
                }
            ),
        ));
    }
    for v in p {
        let Some(s) = v.status else { continue };
        let data = shown(findings, v.name);
        findings.retain(|f| f.channel != v.name || f.verdict.keeps_channel());
        match s {
            Status::Drop => {
                if !unusable.iter().any(|u| u == v.name) {
                    unusable.push(v.name.to_string());
                }
            }
            _ => unusable.retain(|u| u != v.name),
        }
        findings.push(Finding::new(
            v.name,
            if s == Status::Drop {
                Verdict::Dead
            } else {
                Verdict::Ok
            },
            if s == Status::Drop {
                Action::Dropped
            } else {
                Action::None
            },
            format!(
                "the lab states it {} (channel.{}.status); the data show: {data}",
                match s {
                    Status::Ok => "ok",
                    Status::Drop => "out of use",
                    Status::Inverted => "inverted (a pressure is not flipped: used as recorded)",
                },
                v.name
            ),
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::quiet::tests::noise;

    /// Four gauges reading a load that rises at sample 300 to a plateau, each with its gain
    /// and bending, with noise.
    fn gauges(gains: [f64; 4], seed: u64) -> Vec<Vec<f64>> {
        (0..4)
            .map(|k| {
                let b = 0.04 * (k as f64 * std::f64::consts::FRAC_PI_2 - 0.6).cos();
                let nz = noise(4000, 1.5e-3, seed + k as u64);
                (0..4000)
                    .map(|i| {
                        let s = if i >= 300 {
                            0.6 * (1.0 - (-((i - 300) as f64) / 20.0).exp())
                        } else {
                            0.0
                        };
                        gains[k] * s * (1.0 + b) + nz[i]
                    })
                    .collect()
            })
            .collect()
    }

    fn views<'a>(x: &'a [Vec<f64>], dead: [bool; 4]) -> Vec<GaugeView<'a>> {
        const NAMES: [&str; 4] = ["SG1", "SG2", "SG3", "SG4"];
        x.iter()
            .enumerate()
            .map(|(k, v)| {
                let (b, s) = crate::dsp::arrival::mean_std(&v[..250]);
                GaugeView {
                    name: NAMES[k],
                    x: v,
                    noise: s,
                    front: crate::dsp::arrival::first_front(
                        v,
                        0,
                        b,
                        s,
                        crate::dsp::arrival::FrontScale::at(625e3),
                    )
                    .map(|f| f.index),
                    dead: dead[k],
                    status: None,
                }
            })
            .collect()
    }

    fn verdict(a: &Assessment, ch: &str) -> Vec<Verdict> {
        a.findings
            .iter()
            .filter(|f| f.channel == ch)
            .map(|f| f.verdict)
            .collect()
    }

    #[test]
    fn healthy_gauges_are_all_ok() {
        let x = gauges([1.03, 0.98, 1.01, 0.97], 1);
        let a = assess(&views(&x, [false; 4]), &[], 625e3, "P1", "P2");
        assert!(a.findings.iter().all(|f| f.verdict == Verdict::Ok), "{a:?}");
        assert_eq!(a.gauge_sign, vec![1.0; 4]);
        assert_eq!(a.uncertainty_rel, 0.0);
    }

    #[test]
    fn each_gauge_fault_gets_its_verdict_and_action() {
        // inverted
        let x = gauges([1.0, -1.0, 1.0, 1.0], 2);
        let a = assess(&views(&x, [false; 4]), &[], 625e3, "P1", "P2");
        assert_eq!(verdict(&a, "SG2"), vec![Verdict::Inverted]);
        assert_eq!(a.gauge_sign, vec![1.0, -1.0, 1.0, 1.0]);
        // disconnected: noise only
        let x = gauges([1.0, 1.0, 0.0, 1.0], 3);
        let a = assess(&views(&x, [false; 4]), &[], 625e3, "P1", "P2");
        assert_eq!(verdict(&a, "SG3"), vec![Verdict::Disconnected]);
        // SG1 is left out too: its opposite is gone; the pair SG2-SG4 carries the mean
        assert_eq!(a.gauge_sign, vec![0.0, 1.0, 0.0, 1.0]);
        let want = GAUGE_SPREAD * (0.5f64 - 0.25).sqrt();
        assert!((a.uncertainty_rel - want).abs() < 1e-12);
        // a gain far off
        let x = gauges([1.0, 1.0, 1.0, 4.0], 4);
        let a = assess(&views(&x, [false; 4]), &[], 625e3, "P1", "P2");
        assert_eq!(verdict(&a, "SG4"), vec![Verdict::GainOff]);
        assert_eq!(a.gauge_sign, vec![1.0, 0.0, 1.0, 0.0]);
        // dead
        let mut x = gauges([1.0; 4], 5);
        x[0] = vec![0.0; 4000];
        let a = assess(
            &views(&x, [true, false, false, false]),
            &[],
            625e3,
            "P1",
            "P2",
        );
        assert_eq!(verdict(&a, "SG1"), vec![Verdict::Dead]);
        assert_eq!(a.gauge_sign, vec![0.0, 1.0, 0.0, 1.0]);
        assert!(a.refusal.is_none());
    }

    #[test]
    fn too_few_gauges_and_the_lab_s_word() {
        let x = gauges([0.0, 0.0, 0.0, 1.0], 6);
        let a = assess(&views(&x, [false; 4]), &[], 625e3, "P1", "P2");
        assert!(a
            .refusal
            .as_deref()
            .unwrap()
            .contains("fewer than two usable gauges"));
        // the lab says SG2 is inverted though the data say it is fine: flipped, with a note
        let x = gauges([1.0; 4], 7);
        let mut v = views(&x, [false; 4]);
        v[1].status = Some(Status::Inverted);
        let a = assess(&v, &[], 625e3, "P1", "P2");
        assert_eq!(a.gauge_sign[1], -1.0);
        let f = a.findings.iter().find(|f| f.channel == "SG2").unwrap();
        assert!(f.evidence.contains("the lab states it inverted"), "{f:?}");
    }

    #[test]
    fn dead_is_fewer_than_three_values() {
        assert!(is_dead(&[0.0; 100]));
        assert!(is_dead(&[0.0, 3e-4, 0.0, 3e-4]));
        assert!(!is_dead(&[0.0, 3e-4, 6e-4]));
    }
}
