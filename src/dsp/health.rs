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

use serde::{Deserialize, Serialize};
use std::borrow::Cow;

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

/// What a channel's data show.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    Ok,
    Dead,
    Disconnected,
    Inverted,
    Clipped,
    GainOff,
    UnlikeSiblings,
    Spikes,
    BaselineStep,
    Drift,
    WrongPlace,
    /// A gauge loaded at another time than its siblings: not at the rod's station.
    OffStation,
    /// A channel that moves far out of its quiet noise but shows no front to place it by
    /// (no quiet level before it, or no crossing a front is read from): the figures that
    /// need its front are left out, not read off a guessed one.
    NoFront,
}

impl Verdict {
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Ok => "ok",
            Verdict::Dead => "dead",
            Verdict::Disconnected => "disconnected",
            Verdict::Inverted => "inverted",
            Verdict::Clipped => "clipped",
            Verdict::GainOff => "gain_off",
            Verdict::UnlikeSiblings => "unlike_siblings",
            Verdict::Spikes => "spikes",
            Verdict::BaselineStep => "baseline_step",
            Verdict::Drift => "drift",
            Verdict::WrongPlace => "wrong_place",
            Verdict::OffStation => "off_station",
            Verdict::NoFront => "no_front",
        }
    }
    /// Whether the channel is healthy under this verdict (ok) or only corrected (spikes,
    /// step, drift, clipping noted): the figures do not lose it.
    pub fn keeps_channel(self) -> bool {
        matches!(
            self,
            Verdict::Ok
                | Verdict::Spikes
                | Verdict::BaselineStep
                | Verdict::Drift
                | Verdict::Clipped
        )
    }
}

/// What was done about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Action {
    /// Used as it is.
    None,
    /// Left out of the figures.
    Dropped,
    /// Its sign flipped.
    Flipped,
    /// Its spikes replaced by the mean of their neighbours.
    Despiked,
    /// Its baseline read after the step.
    Rebased,
    /// Its drift's line removed.
    Detrended,
    /// Noted: the figure it feeds is a bound.
    Noted,
    /// The shot refused.
    Refused,
}

impl Action {
    pub fn as_str(self) -> &'static str {
        match self {
            Action::None => "none",
            Action::Dropped => "dropped",
            Action::Flipped => "flipped",
            Action::Despiked => "despiked",
            Action::Rebased => "rebased",
            Action::Detrended => "detrended",
            Action::Noted => "noted",
            Action::Refused => "refused",
        }
    }
}

/// One verdict on one channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    pub channel: String,
    pub verdict: Verdict,
    pub action: Action,
    pub evidence: Cow<'static, str>,
}

impl Finding {
    fn new(channel: &str, verdict: Verdict, action: Action, evidence: String) -> Finding {
        Finding {
            channel: channel.to_string(),
            verdict,
            action,
            evidence: Cow::Owned(evidence),
        }
    }
    /// "SG3: dead (dropped): 1 distinct value over 10000 samples".
    pub fn line(&self) -> String {
        format!(
            "{}: {} ({}): {}",
            self.channel,
            self.verdict.as_str(),
            self.action.as_str(),
            self.evidence
        )
    }
    /// Whether the finding is a fault (anything but ok).
    pub fn is_fault(&self) -> bool {
        self.verdict != Verdict::Ok
    }
}

/// A channel's status as the lab states it (`channel.NAME.status`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Use it as it is, whatever the data show.
    Ok,
    /// Leave it out (dead, disconnected, or known bad: `dead`, `disconnected`, `drop`).
    Drop,
    /// Flip its sign.
    Inverted,
}

impl Status {
    /// The status of a metadata value: ok, dead, disconnected, drop, inverted.
    pub fn parse(text: &str) -> Option<Status> {
        match text.trim().to_ascii_lowercase().as_str() {
            "ok" | "good" => Some(Status::Ok),
            "dead" | "disconnected" | "drop" | "bad" | "off" => Some(Status::Drop),
            "inverted" => Some(Status::Inverted),
            _ => None,
        }
    }
    pub const KNOWN: &'static str = "ok, dead, disconnected, drop, inverted";
}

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

fn median_of(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len();
    if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// Correlation and least-squares gain (through the origin) of `x` against `r`.
fn corr_gain(x: &[f64], r: &[f64]) -> (f64, f64) {
    let (mut sxr, mut srr, mut sxx) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(r) {
        sxr += a * b;
        srr += b * b;
        sxx += a * a;
    }
    if srr <= 0.0 || sxx <= 0.0 {
        return (0.0, 0.0);
    }
    (sxr / (sxx * srr).sqrt(), sxr / srr)
}

fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The sample-wise median of the members `of` (each times its sign) over `[lo, hi)`.
fn median_signal(g: &[GaugeView], sign: &[f64], of: &[usize], lo: usize, hi: usize) -> Vec<f64> {
    let mut buf = Vec::with_capacity(of.len());
    (lo..hi)
        .map(|i| {
            buf.clear();
            buf.extend(of.iter().map(|&j| sign[j] * g[j].x[i]));
            median_of(&mut buf)
        })
        .collect()
}

/// What the gauges' checks have found and decided so far: the findings, each gauge's sign
/// and whether it is left out, a refusal, and the gauges that sit in the wrong place.
struct GaugeVerdicts {
    findings: Vec<Finding>,
    sign: Vec<f64>,
    out: Vec<bool>,
    refusal: Option<String>,
    wrong_gauges: Vec<usize>,
}

/// The gauges' checks over the loading window from their common front at sample `f` (the
/// first `span` samples of every gauge): noise only, inverted, swapped or misplaced, and
/// gain off, against their siblings ([`assess`]'s steps, in its order).
fn loaded_gauge_checks(
    g: &[GaugeView],
    f: f64,
    span: usize,
    fs: f64,
    verdicts: &mut GaugeVerdicts,
) {
    let GaugeVerdicts {
        findings,
        sign,
        out,
        refusal,
        wrong_gauges,
    } = verdicts;
    let us = |samples: f64| samples / fs * 1e6;
    let tol = super::arrival::FrontScale::at(fs).level as f64;
    // gauges off the rod's station first; the others' checks then take the station's front
    let f = off_station(g, span, fs, (&mut *findings, &mut out[..], &mut *refusal)).unwrap_or(f);
    let lo = (f.ceil() as usize).min(span);
    let hi = (lo + (LOADING_S * fs) as usize).min(span);
    // noise only
    let snr: Vec<f64> = g
        .iter()
        .map(|v| rms(&v.x[lo..hi]) / v.noise.max(f64::MIN_POSITIVE))
        .collect();
    let best = (0..g.len())
        .filter(|k| !out[*k])
        .map(|k| snr[k])
        .fold(0.0, f64::max);
    for (k, v) in g.iter().enumerate() {
        if !out[k] && snr[k] < NOISE_ONLY && best > SIGNAL {
            out[k] = true;
            findings.push(Finding::new(
                v.name,
                Verdict::Disconnected,
                Action::Dropped,
                format!(
                    "noise only: rms {:.2} times its quiet noise over the loading window, where a sibling shows {:.0} times",
                    snr[k], best
                ),
            ));
        }
    }
    // timing: a gauge feeling the load well before its siblings carries a pressure
    for (k, v) in g.iter().enumerate() {
        if out[k] {
            continue;
        }
        if let Some(fk) = v.front {
            if fk < f - tol {
                wrong_gauges.push(k);
                out[k] = true;
                findings.push(Finding::new(
                    v.name,
                    Verdict::WrongPlace,
                    Action::Refused,
                    format!(
                        "its first front comes {:.1} us before its siblings' (gauges at one station feel the load within a sample of each other): a pressure-shaped signal on a gauge channel",
                        us(f - fk)
                    ),
                ));
            }
        }
    }
    // polarity, likeness and gain against the siblings' median
    let u = usable(out);
    if u.len() >= 2 && hi > lo + 16 {
        let polar = agreeing_polarity(g, &u, (lo, hi));
        for &k in &u {
            let others: Vec<usize> = u.iter().copied().filter(|&j| j != k).collect();
            let r = median_signal(g, &polar, &others, lo, hi);
            let (rho, gain) = corr_gain(&g[k].x[lo..hi], &r);
            if polar[k] < 0.0 && rho < -MIN_CORRELATION {
                sign[k] = -1.0;
                findings.push(Finding::new(
                    g[k].name,
                    Verdict::Inverted,
                    Action::Flipped,
                    format!(
                        "its loading-window signal is anti-correlated with its siblings' (correlation {rho:.3}, gain {gain:.2})"
                    ),
                ));
            } else if rho.abs() < MIN_CORRELATION {
                out[k] = true;
                findings.push(Finding::new(
                    g[k].name,
                    Verdict::UnlikeSiblings,
                    Action::Dropped,
                    format!(
                        "its loading-window signal does not follow its siblings' (correlation {rho:.3})"
                    ),
                ));
            }
        }
        gain_checks(g, (lo, hi), sign, out, findings, refusal);
    }
}

/// Gauges loaded at another time than their siblings: the gauges whose own pulse is real
/// (their rms over the loading window after their own front at least [`SIGNAL`] times their
/// noise) fall into groups whose fronts lie within a level span of each other; when there is
/// more than one group, the largest (the earliest of equal ones) is taken for the rod's
/// station and a later group, or an earlier one of two or more gauges, is not at it (two
/// bars of a split-Hopkinson bar, a gauge of another rod; one gauge loaded early is the
/// pressure-on-a-gauge case of the timing check that follows). Such a gauge is neither disconnected (it holds a pulse) nor in the mean:
/// the record is refused naming both groups and the time between them. The check runs
/// before the noise-only one, which over the common loading window would call it
/// disconnected; the station's front is returned for the other checks.
fn off_station(
    g: &[GaugeView],
    span: usize,
    fs: f64,
    (findings, out, refusal): (&mut Vec<Finding>, &mut [bool], &mut Option<String>),
) -> Option<f64> {
    let tol = super::arrival::FrontScale::at(fs).level as f64;
    let window = (LOADING_S * fs) as usize;
    let mut loud: Vec<(f64, usize)> = g
        .iter()
        .enumerate()
        .filter(|(k, _)| !out[*k])
        .filter_map(|(k, v)| {
            let fk = v.front?;
            let a = (fk.ceil().max(0.0) as usize).min(span);
            let own = rms(&v.x[a..(a + window).min(span)]) / v.noise.max(f64::MIN_POSITIVE);
            (own >= SIGNAL).then_some((fk, k))
        })
        .collect();
    loud.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut groups: Vec<Vec<(f64, usize)>> = Vec::new();
    for x in loud {
        match groups.last_mut() {
            Some(last) if x.0 - last[last.len() - 1].0 <= tol => last.push(x),
            _ => groups.push(vec![x]),
        }
    }
    if groups.len() < 2 {
        return None;
    }
    let main = (0..groups.len())
        .max_by(|&a, &b| groups[a].len().cmp(&groups[b].len()).then(b.cmp(&a)))
        .unwrap_or(0);
    let f = groups[main][0].0;
    // a single gauge loaded before the others is the pressure-on-a-gauge case, which the
    // timing check after this one names with the pressure it was swapped with
    let off: Vec<usize> = (0..groups.len())
        .filter(|&j| j != main && (groups[j][0].0 > f || groups[j].len() >= 2))
        .collect();
    if off.is_empty() {
        return None;
    }
    let ms = |i: f64| i / fs * 1e3;
    let names = |grp: &[(f64, usize)]| {
        let mut ks: Vec<usize> = grp.iter().map(|&(_, k)| k).collect();
        ks.sort_unstable();
        ks.iter().map(|&k| g[k].name).collect::<Vec<_>>().join(", ")
    };
    let mut parts = Vec::new();
    for grp in off.iter().map(|&j| &groups[j]) {
        let (fk, dir) = (grp[0].0, if grp[0].0 < f { "before" } else { "after" });
        for &(fk, k) in grp {
            out[k] = true;
            findings.push(Finding::new(
                g[k].name,
                Verdict::OffStation,
                Action::Refused,
                format!(
                    "its own pulse ({:.3} ms into the record) comes {:.1} us {} that of {} ({:.3} ms): gauges at one station feel one front within a sample",
                    ms(fk),
                    (fk - f).abs() / fs * 1e6,
                    if fk < f { "before" } else { "after" },
                    names(&groups[main]),
                    ms(f)
                ),
            ));
        }
        parts.push(format!(
            "{} {:.1} us {dir} {}",
            names(grp),
            (fk - f).abs() / fs * 1e6,
            names(&groups[main])
        ));
    }
    if refusal.is_none() {
        *refusal = Some(format!(
            "the gauges are loaded at different times ({}; see their verdicts): these are not one rod's gauges at one station (two bars of a split-Hopkinson bar?); keep the rod's gauges only (blastlab import --rename, or channel.NAME.status = drop for the others in the metadata)",
            parts.join("; ")
        ));
    }
    Some(f)
}

/// The gauges not left out (`out[k]` false), in order.
fn usable(out: &[bool]) -> Vec<usize> {
    (0..out.len()).filter(|k| !out[*k]).collect()
}

/// The signs of the usable gauges `u` (+1 or -1, 1 for the rest) that make them agree best
/// over the loading window [lo, hi): the signs maximising the sum of their pairwise
/// correlations (at most 8 choices for four gauges), then the compressive-positive
/// convention for the whole set (its loading-window mean is positive). A gauge left with
/// the minus sign reads the load inverted.
fn agreeing_polarity(g: &[GaugeView], u: &[usize], (lo, hi): (usize, usize)) -> Vec<f64> {
    let w = |k: usize| &g[k].x[lo..hi];
    let rho: Vec<Vec<f64>> = u
        .iter()
        .map(|&a| u.iter().map(|&b| corr_gain(w(a), w(b)).0).collect())
        .collect();
    let m = u.len();
    let mut best = (f64::NEG_INFINITY, 0usize);
    for bits in 0..(1usize << (m - 1)) {
        let s_of = |i: usize| {
            if i > 0 && bits >> (i - 1) & 1 == 1 {
                -1.0
            } else {
                1.0
            }
        };
        let mut score = 0.0;
        for (i, row) in rho.iter().enumerate() {
            for (j, r) in row.iter().enumerate().skip(i + 1) {
                score += s_of(i) * s_of(j) * r;
            }
        }
        if score > best.0 + 1e-12 {
            best = (score, bits);
        }
    }
    let mut polar = vec![1.0; g.len()];
    for (i, &k) in u.iter().enumerate() {
        polar[k] = if i > 0 && best.1 >> (i - 1) & 1 == 1 {
            -1.0
        } else {
            1.0
        };
    }
    let mean_of = |k: usize| w(k).iter().sum::<f64>() / (hi - lo) as f64;
    let total: f64 = u.iter().map(|&k| polar[k] * mean_of(k)).sum();
    // fewer minus signs than plus ones decide a tie-free case; the mean decides the rest
    let minus = u.iter().filter(|&&k| polar[k] < 0.0).count();
    let flip_all = if 2 * minus == m {
        total < 0.0
    } else {
        2 * minus > m
    };
    if flip_all {
        for &k in u {
            polar[k] = -polar[k];
        }
    }
    polar
}

/// The gains against the siblings' median over the loading window [lo, hi), the worst
/// first: a gauge past MAX_GAIN is left out while three or more are usable; with two left,
/// the run is refused (no third gauge says which is right).
fn gain_checks(
    g: &[GaugeView],
    (lo, hi): (usize, usize),
    sign: &[f64],
    out: &mut [bool],
    findings: &mut Vec<Finding>,
    refusal: &mut Option<String>,
) {
    loop {
        let u = usable(out);
        if u.len() < 2 {
            break;
        }
        let gains: Vec<(usize, f64)> = u
            .iter()
            .map(|&k| {
                let others: Vec<usize> = u.iter().copied().filter(|&j| j != k).collect();
                let r = median_signal(g, sign, &others, lo, hi);
                let x: Vec<f64> = g[k].x[lo..hi].iter().map(|v| v * sign[k]).collect();
                (k, corr_gain(&x, &r).1)
            })
            .collect();
        let worst = gains
            .iter()
            .copied()
            .filter(|(_, k)| !(*k > 0.0 && k.ln().abs() <= MAX_GAIN.ln()))
            .max_by(|a, b| {
                let d = |x: f64| if x > 0.0 { x.ln().abs() } else { f64::INFINITY };
                d(a.1).total_cmp(&d(b.1))
            });
        let Some((k, gain)) = worst else { break };
        if u.len() == 2 {
            *refusal = Some(format!(
                "{} and {} read {:.2} times apart and no third gauge says which is right",
                g[u[0]].name,
                g[u[1]].name,
                gains[0]
                    .1
                    .abs()
                    .max(1e-9)
                    .max(1.0 / gains[0].1.abs().max(1e-9))
            ));
            break;
        }
        out[k] = true;
        findings.push(Finding::new(
            g[k].name,
            Verdict::GainOff,
            Action::Dropped,
            format!(
                "it reads {gain:.2} times its siblings' median over the loading window (healthy gauges stay within {:.0}%)",
                100.0 * (MAX_GAIN - 1.0)
            ),
        ));
    }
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

/// The evidence that a channel without a front holds a signal: its largest excursion from
/// the baseline, when more than [`NO_FRONT_SIGMAS`] times its noise (a channel of noise only
/// gives `None`: it is disconnected, not without a front). The noise is the smaller of the
/// quiet part's and that of the channel's stillest stretch (its quietest block of four level
/// spans, at least 64 samples): where no quiet part precedes the signal, the one read
/// holds the signal itself.
fn no_front(x: &[f64], noise: f64, fs: f64) -> Option<String> {
    let (i, e) =
        x.iter().enumerate().fold(
            (0, 0.0f64),
            |(k, e), (i, v)| if v.abs() > e { (i, v.abs()) } else { (k, e) },
        );
    let block = (4 * super::arrival::FrontScale::at(fs).level).max(64);
    let stillest = x
        .chunks_exact(block)
        .map(|c| super::arrival::mean_std(c).1)
        .fold(f64::INFINITY, f64::min);
    let noise = noise.min(stillest);
    let ratio = e / noise;
    (noise > 0.0 && ratio > NO_FRONT_SIGMAS).then(|| {
        format!(
            "no front found, though it moves {ratio:.0} times its quiet noise from its baseline ({:.3} ms into the record)",
            i as f64 / fs * 1e3
        )
    })
}

/// The pressure channels: dead or without a front (`unusable`, the first of the two
/// returned), and where they sit: P2 (`upstream`) must see the incident shock before P1
/// (`face`), and P1 its load before the rod's gauges in their place (those not in
/// `wrong_gauges`); the channels found in the wrong place, the second.
fn pressure_checks<'a>(
    g: &[GaugeView],
    p: &[PressureView<'a>],
    (face, upstream): (&str, &str),
    fs: f64,
    wrong_gauges: &[usize],
    findings: &mut Vec<Finding>,
) -> (Vec<String>, Vec<&'a str>) {
    let us = |samples: f64| samples / fs * 1e6;
    let tol = super::arrival::FrontScale::at(fs).level as f64;
    let mut unusable = Vec::new();
    for v in p {
        if v.dead {
            unusable.push(v.name.to_string());
            findings.push(Finding::new(
                v.name,
                Verdict::Dead,
                Action::Dropped,
                "fewer than three distinct values over the record (a flat line)".into(),
            ));
        } else if v.front.is_none() {
            unusable.push(v.name.to_string());
            findings.push(match no_front(v.x, v.noise, fs) {
                Some(evidence) => Finding::new(
                    v.name,
                    Verdict::NoFront,
                    Action::Dropped,
                    format!("{evidence}: its arrival, peak and impulse are not read"),
                ),
                None => Finding::new(
                    v.name,
                    Verdict::Disconnected,
                    Action::Dropped,
                    "no front above its quiet noise anywhere in the record".into(),
                ),
            });
        }
    }
    let find = |name: &str| {
        p.iter()
            .find(|v| v.name == name && !v.dead && v.front.is_some())
    };
    let (pf, pu) = (find(face), find(upstream));
    let mut wrong_pressures: Vec<&str> = Vec::new();
    if let (Some(a), Some(b)) = (pf, pu) {
        let (fa, fb) = (a.front.unwrap_or(0.0), b.front.unwrap_or(0.0));
        // P2 sits 45 mm upstream (RECORDS.md): the incident shock reaches it 45 mm / U
        // before P1, more than a level span for any shock slower than Mach 10
        if fb > fa - tol {
            // which of the two holds the other's signal the data cannot say when no gauge
            // carries a pressure: both are named
            wrong_pressures.push(b.name);
            findings.push(Finding::new(
                b.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes {:+.1} us from {}'s, but it sits 45 mm upstream and sees the incident shock first (or the record starts after that shock: no quiet part before it)",
                    us(fb - fa),
                    a.name
                ),
            ));
            if wrong_gauges.is_empty() {
                wrong_pressures.push(a.name);
                findings.push(Finding::new(
                    a.name,
                    Verdict::WrongPlace,
                    Action::Refused,
                    format!(
                        "its first front comes {:+.1} us from {}'s, which sits upstream of the face and should see the shock first",
                        us(fa - fb),
                        b.name
                    ),
                ));
            }
        }
    }
    // the rod's front from the gauges in their place
    let mut placed: Vec<f64> = g
        .iter()
        .enumerate()
        .filter(|(k, v)| !v.dead && !wrong_gauges.contains(k))
        .filter_map(|(_, v)| v.front)
        .collect();
    let placed_front = (!placed.is_empty()).then(|| median_of(&mut placed));
    if let (Some(a), Some(f)) = (pf, placed_front) {
        let fa = a.front.unwrap_or(0.0);
        // a gauge carrying a pressure while P1 reads the rod's front: the two swapped
        let p2_wrong = wrong_pressures.contains(&upstream);
        let swapped_with_gauge = !wrong_gauges.is_empty() && !p2_wrong && fa > f - tol;
        if swapped_with_gauge {
            wrong_pressures.push(a.name);
            findings.push(Finding::new(
                a.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes with the rod's gauges' ({:+.1} us), not before them as the face's load does: a gauge-shaped signal on a pressure channel",
                    us(fa - f)
                ),
            ));
        } else if f < fa - tol && wrong_gauges.is_empty() {
            wrong_pressures.push(a.name);
            findings.push(Finding::new(
                a.name,
                Verdict::WrongPlace,
                Action::Refused,
                format!(
                    "its first front comes {:.1} us after the rod's gauges', but the face is loaded before the rod",
                    us(fa - f)
                ),
            ));
        }
    }

    (unusable, wrong_pressures)
}

/// The refusal when channels sit in the wrong place: two of them look swapped, or they are
/// named.
fn misplaced_refusal(names: &[&str]) -> String {
    if names.len() == 2 {
        format!(
            "{} and {} look swapped (see their verdicts); check the wiring, or state each channel's status in the metadata (channel.NAME.status)",
            names[0], names[1]
        )
    } else {
        format!(
            "{} in the wrong place (see the verdicts); check the wiring, or state the channel's status in the metadata (channel.NAME.status)",
            names.join(", ")
        )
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
