//! The quiet part of a record and each channel's level in it: where baselines are read,
//! wherever the DAQ triggered.
//!
//! A DAQ may trigger on P2 (the seed's lab), on P1 at the face (P2's incident shock then lies
//! before the trigger), on a gauge, or on an external line; only the time origin differs. So
//! fronts are searched over the whole record, pre-trigger samples included, and the quiet
//! part is the samples before the earliest front of any channel the conditioning uses, less
//! a guard of two level spans ([`crate::dsp::arrival::LEVEL_S`]). Each channel's baseline
//! and noise are read there ([`level`]): a level step in the quiet part (a relay, a
//! re-zeroed amplifier) moves the baseline to the level after the step, just before the
//! load; a significant linear drift is removed from the whole channel (the thermal drift of
//! semiconductor gauges is slow and straight over a record of milliseconds).
//!
//! Where the fronts are not yet known, a first estimate of each channel's level and noise is
//! the median and the median absolute deviation of the record's first [`PROBE_S`] (at most an
//! eighth of the record): robust to a front inside that span as long as it lies in its
//! second half.

use super::arrival::{first_front_in, mean_std, FrontScale, Range};

/// The span of the first level estimate (s).
pub const PROBE_S: f64 = 0.5e-3;
/// Quiet samples needed for a baseline.
pub const MIN_QUIET: usize = super::baseline::MIN_PRETRIGGER;
/// Quiet samples needed to look for a step or a drift in the quiet part.
pub const MIN_TREND: usize = 64;
/// A step or drift must stand out of the noise by this many standard errors.
pub const TREND_SIGMAS: f64 = 10.0;
/// A step smaller than this many noise deviations is noise, however significant.
pub const STEP_SIGMAS: f64 = 6.0;
/// A drift is removed when over the record it would move the level by more than this
/// fraction of the channel's largest excursion.
pub const DRIFT_FRACTION: f64 = 0.01;

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let k = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(k, f64::total_cmp);
    *m
}

/// The first estimate of a channel's level and noise: the median and 1.4826 times the
/// median absolute deviation of its first [`PROBE_S`] (at most n / 8, at least
/// [`MIN_QUIET`] samples).
pub fn probe(x: &[f64], fs: f64) -> (f64, f64) {
    median_mad(&x[..probe_len(x.len(), fs)])
}

/// [`probe`] of a channel's f32 samples (only the probe's span converted).
pub fn probe_of(samples: &[f32], fs: f64) -> (f64, f64) {
    let head: Vec<f64> = samples[..probe_len(samples.len(), fs)]
        .iter()
        .map(|&v| f64::from(v))
        .collect();
    median_mad(&head)
}

/// The probe's span in samples ([`PROBE_S`], at most n / 8, at least [`MIN_QUIET`]).
fn probe_len(n: usize, fs: f64) -> usize {
    ((PROBE_S * fs) as usize).min(n / 8).max(MIN_QUIET).min(n)
}

/// The median of `head` and 1.4826 times its median absolute deviation.
fn median_mad(head: &[f64]) -> (f64, f64) {
    let m = median(head.to_vec());
    let mad = median(head.iter().map(|v| (v - m).abs()).collect());
    (m, 1.4826 * mad)
}

/// The first front of `x` anywhere in the record, on the [`probe`] level. When the front
/// lies inside the probe's span (a record that starts a few tens of microseconds before
/// it), the span is halved until the front lies in its second half or beyond, so the level
/// is read before the front (down to [`MIN_QUIET`] samples).
///
/// When the record's head is not quiet (a burst of the trigger's pickup, a settling
/// amplifier), no span of it gives a level to find the front on; the front is then sought
/// after the quietest leading stretch ([`quiet_lead`]), on its level, and the stretch is
/// returned with it (the second member: the quiet part then starts there, not at sample 0).
/// (A loaded plateau past a burst is as still as a baseline: the conditioning takes a
/// stretch only before the record's trigger.)
///
/// `range` is the range of the whole of `x` ([`Range::of`]), taken once for every span tried.
pub fn probe_front(x: &[f64], fs: f64, range: Range) -> (Option<f64>, Option<Lead>) {
    let scale = FrontScale::at(fs);
    let k0 = probe_len(x.len(), fs);
    let mut k = k0;
    loop {
        let (m, s) = median_mad(&x[..k]);
        let f = first_front_in(x, 0, m, s, scale, range).map(|f| f.index);
        match f {
            Some(i) if i >= 0.5 * k as f64 => return (Some(i), None),
            _ if k / 2 < MIN_QUIET => {
                if let Some(i) = f.filter(|_| k == k0) {
                    return (Some(i), None);
                }
                break;
            }
            _ => k /= 2,
        }
    }
    // the head is not quiet: the quietest leading stretch, and the front after it
    let Some((lead, peak)) = quiet_lead(x, fs) else {
        return (None, None);
    };
    let tail = Range::of(&x[lead.start..]);
    let f = first_front_in(x, lead.start, lead.level, lead.noise, scale, tail)
        .map(|f| f.index)
        .filter(|&i| i >= lead.end as f64);
    match f {
        Some(_) => (f, Some(lead)),
        // no front: the stretch is still the baseline's place, when it lies before the
        // largest excursion and after a head that is not quiet
        None => (None, (lead.start > 0 && lead.end <= peak).then_some(lead)),
    }
}

/// A channel's quiet leading stretch, found by [`quiet_lead`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lead {
    /// Its first sample.
    pub start: usize,
    /// One past its last sample.
    pub end: usize,
    /// Its median level.
    pub level: f64,
    /// Its noise (1.4826 times the median absolute deviation).
    pub noise: f64,
}

/// The quiet leading stretch of `x`: a change-point search in level and spread, block by
/// block.
///
/// The record is cut into blocks of one level span ([`crate::dsp::arrival::LEVEL_S`], at
/// least [`MIN_QUIET`] samples). The reference noise `s0` is the smallest standard deviation
/// of any block (the record's stillest stretch: a burst at its head may be its largest
/// excursion), and at least the channel's resolution (the smallest step between two of its
/// samples). A block is quiet when its deviation is within
/// four times `s0`, and a quiet block continues a stretch when its mean lies within six `s0`
/// of the stretch's first block. The stretch is the first run of at least two quiet blocks: a
/// burst at the head (the trigger's pickup, an amplifier settling) is left before it, and a
/// small step later in the quiet part (a precursor) after it, for [`level`] to judge. `None`
/// when the record holds no such run. `peak` is the index of the largest excursion (from the
/// blocks' median level), for the caller to see that the stretch lies before it.
///
/// A careful experimentalist reads the baseline where the channel is visibly still and
/// level, before the load; this is that rule, stated so a machine can keep it.
pub fn quiet_lead(x: &[f64], fs: f64) -> Option<(Lead, usize)> {
    let b = FrontScale::at(fs).level.max(MIN_QUIET);
    let nb = x.len() / b;
    if nb < 2 {
        return None;
    }
    let stats: Vec<(f64, f64)> = x.chunks_exact(b).map(mean_std).collect();
    let centre = median(stats.iter().map(|s| s.0).collect());
    let peak = x
        .iter()
        .enumerate()
        .fold((0, 0.0f64), |(k, e), (i, v)| {
            let d = (v - centre).abs();
            if d > e {
                (i, d)
            } else {
                (k, e)
            }
        })
        .0;
    let before = (peak / b).min(nb);
    let reference = &stats[..];
    let resolution = x[..reference.len() * b]
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    let s0 = reference
        .iter()
        .map(|s| s.1)
        .fold(f64::INFINITY, f64::min)
        .max(if resolution.is_finite() {
            resolution
        } else {
            0.0
        });
    if s0.is_nan() || s0 <= 0.0 {
        // a flat head: quiet from the first sample
        let end = (before.max(1) * b).min(x.len());
        return Some((
            Lead {
                start: 0,
                end,
                level: stats[0].0,
                noise: 0.0,
            },
            peak,
        ));
    }
    let quiet = |s: &(f64, f64)| s.1 <= 4.0 * s0;
    let mut k = 0;
    while k + 1 < nb {
        if quiet(&stats[k]) {
            let m0 = stats[k].0;
            let run = stats[k..]
                .iter()
                .take_while(|s| quiet(s) && (s.0 - m0).abs() <= 6.0 * s0)
                .count();
            if run >= 2 {
                let (start, end) = (k * b, (k + run) * b);
                let (level, noise) = median_mad(&x[start..end]);
                return Some((
                    Lead {
                        start,
                        end,
                        level,
                        noise,
                    },
                    peak,
                ));
            }
            k += run.max(1);
        } else {
            k += 1;
        }
    }
    None
}

/// The end of the quiet part: before the earliest of `fronts` (fractional indices) by two
/// level spans; the record's length when no channel shows a front.
pub fn quiet_end(fronts: &[f64], n: usize, fs: f64) -> usize {
    let guard = 2 * FrontScale::at(fs).level;
    fronts
        .iter()
        .copied()
        .filter(|f| f.is_finite())
        .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.min(f))))
        .map_or(n, |f| (f.floor().max(0.0) as usize).saturating_sub(guard))
        .min(n)
}

/// A level step found in the quiet part.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Step {
    /// The first sample after the step.
    pub index: usize,
    /// The level after minus the level before (the channel's unit).
    pub height: f64,
}

/// A channel's level over the quiet part.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Level {
    /// The baseline at sample 0 (with `slope`, the line to remove).
    pub baseline: f64,
    /// The drift removed, per sample (0 unless significant).
    pub slope: f64,
    /// The noise's standard deviation about the level.
    pub noise: f64,
    /// A step found in the quiet part (the baseline is the level after it).
    pub step: Option<Step>,
    /// A step found in the quiet part that is part of the signal (a precursor: the channel's
    /// end settles back to the level before it), so the baseline is the level before it.
    pub precursor: Option<Step>,
    /// Whether there were quiet samples to read a level from.
    pub measured: bool,
}

impl Level {
    /// The baseline at sample `i`.
    pub fn at(&self, i: usize) -> f64 {
        self.baseline + self.slope * i as f64
    }
    /// No quiet part: nothing removed.
    pub const NONE: Level = Level {
        baseline: 0.0,
        slope: 0.0,
        noise: 0.0,
        step: None,
        precursor: None,
        measured: false,
    };
}

/// Least-squares line through `x` over its indices: (intercept, slope, residual std, the
/// slope's standard error).
pub(crate) fn line(x: &[f64]) -> (f64, f64, f64, f64) {
    let n = x.len() as f64;
    let im = 0.5 * (n - 1.0);
    let xm = x.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, v) in x.iter().enumerate() {
        let d = i as f64 - im;
        sxy += d * (v - xm);
        sxx += d * d;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let a = xm - slope * im;
    let res = x
        .iter()
        .enumerate()
        .map(|(i, v)| (v - a - slope * i as f64).powi(2))
        .sum::<f64>();
    let sd = (res / (n - 2.0).max(1.0)).sqrt();
    let se = if sxx > 0.0 {
        sd / sxx.sqrt()
    } else {
        f64::INFINITY
    };
    (a, slope, sd, se)
}

/// The best single step in `x` (by the largest cumulative-sum excursion): (first index
/// after it, mean before, mean after, residual std).
fn best_step(x: &[f64]) -> Option<(usize, f64, f64, f64)> {
    let n = x.len();
    if n < 2 * MIN_QUIET {
        return None;
    }
    let total: f64 = x.iter().sum();
    let mut acc = 0.0;
    let mut best = (0.0, 0usize);
    for k in 1..=n - MIN_QUIET {
        acc += x[k - 1];
        if k < MIN_QUIET {
            continue;
        }
        // the two-sample statistic of a split at k
        let (m1, m2) = (acc / k as f64, (total - acc) / (n - k) as f64);
        let t = (m2 - m1).abs() * ((k * (n - k)) as f64 / n as f64).sqrt();
        if t > best.0 {
            best = (t, k);
        }
    }
    let k = best.1;
    if k == 0 {
        return None;
    }
    let m1 = x[..k].iter().sum::<f64>() / k as f64;
    let m2 = x[k..].iter().sum::<f64>() / (n - k) as f64;
    let res = x[..k].iter().map(|v| (v - m1).powi(2)).sum::<f64>()
        + x[k..].iter().map(|v| (v - m2).powi(2)).sum::<f64>();
    Some((k, m1, m2, (res / (n - 2) as f64).sqrt()))
}

/// Whether a step in the quiet part (the levels `before` and `after` it) is part of the
/// signal rather than a change of the channel's zero: the channel's end (its last tenth, at
/// least [`MIN_QUIET`] samples, after the quiet part) settles, within three times the quiet
/// noise, back to the level before the step (nearer than a quarter of the step to it, and
/// farther than three quarters from the level after it). A re-zeroed amplifier or a relay
/// keeps its new level to the record's end and is rebased as before; a precursor of the
/// pulse (a small wave ahead of the main one) ends with the pulse, and taking its level as
/// the baseline would shift every later value by it.
fn settles_back(x: &[f64], (before, after): (f64, f64), noise: f64, quiet: usize) -> bool {
    let n = x.len();
    let len = (n / 10).max(MIN_QUIET).min(n.saturating_sub(quiet));
    if len < MIN_QUIET {
        return false;
    }
    let (m, sd) = mean_std(&x[n - len..]);
    let h = (after - before).abs();
    sd < 3.0 * noise.max(f64::MIN_POSITIVE)
        && (m - before).abs() < 0.25 * h
        && (m - after).abs() > 0.75 * h
}

/// The level of `x` over its quiet part `[0, quiet)` (module doc). A drift is judged by what
/// it would do over the record's `n_total` samples against the largest excursion of `x`
/// from the quiet level (computed only when a drift stands out of the noise).
pub fn level(x: &[f64], quiet: usize, n_total: usize) -> Level {
    level_in(x, 0..quiet, n_total)
}

/// [`level`] over the quiet part `quiet` that starts after the record's head (a head that
/// is not quiet, [`quiet_lead`]): the line is fitted there and given from sample 0, a step's
/// index counts from sample 0.
pub fn level_in(x: &[f64], quiet: std::ops::Range<usize>, n_total: usize) -> Level {
    let from = quiet.start.min(x.len());
    if from == 0 {
        return level_from_start(x, quiet.end, n_total);
    }
    let mut l = level_from_start(&x[from..], quiet.end.saturating_sub(from), n_total);
    l.baseline -= l.slope * from as f64;
    for s in [&mut l.step, &mut l.precursor].into_iter().flatten() {
        s.index += from;
    }
    l
}

fn level_from_start(x: &[f64], quiet: usize, n_total: usize) -> Level {
    let q = quiet.min(x.len());
    if q < MIN_QUIET {
        return Level::NONE;
    }
    let head = &x[..q];
    let (m, sd) = mean_std(head);
    let flat = Level {
        baseline: m,
        slope: 0.0,
        noise: sd,
        step: None,
        precursor: None,
        measured: true,
    };
    if q < MIN_TREND {
        return flat;
    }
    let (a, slope, sd_line, se) = line(head);
    if let Some((k, m1, m2, sd_step)) = best_step(head) {
        let h = m2 - m1;
        let se_step = sd_step * (1.0 / k as f64 + 1.0 / (q - k) as f64).sqrt();
        if h.abs() > STEP_SIGMAS * sd_step
            && h.abs() > TREND_SIGMAS * se_step
            && sd_step < 0.8 * sd_line
        {
            if settles_back(x, (m1, m2), sd_step, q) {
                // part of the signal: the baseline is the level before it
                let (m_before, sd_before) = mean_std(&head[..k]);
                return Level {
                    baseline: m_before,
                    slope: 0.0,
                    noise: sd_before,
                    step: None,
                    precursor: Some(Step {
                        index: k,
                        height: h,
                    }),
                    measured: true,
                };
            }
            // the level after the step, just before the load
            let (m_after, sd_after) = mean_std(&head[k..]);
            return Level {
                baseline: m_after,
                slope: 0.0,
                noise: sd_after,
                step: Some(Step {
                    index: k,
                    height: h,
                }),
                precursor: None,
                measured: true,
            };
        }
    }
    let t = (slope / se).abs();
    let over_record = (slope * n_total as f64).abs();
    let excursion = || x.iter().fold(0.0f64, |e, v| e.max((v - m).abs()));
    if t > TREND_SIGMAS && over_record > 4.0 * sd_line && over_record > DRIFT_FRACTION * excursion()
    {
        return Level {
            baseline: a,
            slope,
            noise: sd_line,
            step: None,
            precursor: None,
            measured: true,
        };
    }
    flat
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Gaussian noise of deviation `s` (a small generator of the test's own: SplitMix64
    /// and Box-Muller).
    pub(crate) fn noise(n: usize, s: f64, seed: u64) -> Vec<f64> {
        let mut z = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
        let mut u = move || {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut v = z;
            v = (v ^ (v >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            v = (v ^ (v >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((v ^ (v >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (a, b) = (u().max(1e-300), u());
                s * (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
            })
            .collect()
    }

    #[test]
    fn quiet_noise_has_no_step_and_no_drift() {
        for seed in 0..20 {
            let x = noise(1250, 1e-3, seed);
            let l = level(&x, 1250, 10_000);
            assert!(l.step.is_none() && l.slope == 0.0, "seed {seed}: {l:?}");
            assert!((l.noise / 1e-3 - 1.0).abs() < 0.1);
        }
    }

    #[test]
    fn a_step_moves_the_baseline_to_the_level_after_it() {
        let mut x = noise(1250, 1e-3, 3);
        for v in &mut x[700..] {
            *v += 0.05;
        }
        let l = level(&x, 1250, 10_000);
        let s = l.step.expect("a step");
        assert!((s.index as i64 - 700).abs() <= 2, "{s:?}");
        assert!((s.height - 0.05).abs() < 1e-3);
        assert!((l.baseline - 0.05).abs() < 3e-4, "{}", l.baseline);
    }

    #[test]
    fn a_precursor_that_ends_with_the_pulse_is_not_the_baseline() {
        // quiet, a 4% step at 500, the pulse at 1250..1500, then back to the first level
        let mut x = noise(4000, 1e-3, 9);
        for v in &mut x[500..1500] {
            *v += 0.06;
        }
        for v in &mut x[1250..1500] {
            *v += 1.5;
        }
        let l = level(&x, 1200, 4000);
        assert!(l.step.is_none(), "{l:?}");
        let p = l.precursor.expect("a precursor");
        assert!((p.index as i64 - 500).abs() <= 2 && (p.height - 0.06).abs() < 1e-3);
        assert!(l.baseline.abs() < 3e-4, "{}", l.baseline);
        // the same step kept to the record's end is a new zero: rebased
        let mut y = noise(4000, 1e-3, 9);
        for v in &mut y[500..] {
            *v += 0.06;
        }
        for v in &mut y[1250..1500] {
            *v += 1.5;
        }
        let l = level(&y, 1200, 4000);
        assert!(l.precursor.is_none() && l.step.is_some(), "{l:?}");
        assert!((l.baseline - 0.06).abs() < 3e-4);
    }

    #[test]
    fn a_drift_is_measured_as_a_line() {
        // 0.2 V over 10 000 samples: 2e-5 V a sample
        let mut x = noise(1250, 1e-3, 5);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 0.01 + 2e-5 * i as f64;
        }
        let l = level(&x, 1250, 10_000);
        assert!(l.step.is_none());
        assert!((l.slope / 2e-5 - 1.0).abs() < 0.02, "{}", l.slope);
        assert!((l.at(5000) - (0.01 + 0.1)).abs() < 2e-3);
    }

    /// A 1 MHz burst of twice the pulse's height over the first 100 us (the trigger's
    /// pickup), then 100 us quiet at an offset of 0.02, then a 1.5 pulse: the stretch is
    /// the quiet one, its level the offset, and the front is found after it.
    #[test]
    fn a_burst_at_the_head_is_left_before_the_quiet_stretch() {
        let fs = 10e6;
        let mut x = noise(20_000, 5e-3, 11);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 0.02;
            if i < 1000 {
                *v += 3.0 * (std::f64::consts::TAU * 1e6 * i as f64 / fs).sin();
            }
            if i >= 2000 {
                *v += 1.5 * (-((i - 2000) as f64) / 3000.0).exp();
            }
        }
        let (l, _) = quiet_lead(&x, fs).expect("a quiet stretch");
        // blocks of 128 samples: the burst ends inside the eighth
        assert_eq!(l.start, 1024, "{l:?}");
        assert!(l.end <= 2000 && l.end >= 1800, "{l:?}");
        assert!((l.level - 0.02).abs() < 5e-3 * 3.0 / 20.0, "{l:?}");
        assert!((l.noise / 5e-3 - 1.0).abs() < 0.15, "{l:?}");
        let (f, lead) = probe_front(&x, fs, Range::of(&x));
        let f = f.expect("the front");
        assert!((f - 2000.0).abs() < 2.0, "{f}");
        assert_eq!(lead, Some(l));
        // the level over that quiet part, given from sample 0
        let lv = level_in(&x, l.start..1900, 20_000);
        assert!((lv.baseline - 0.02).abs() < 1e-3, "{lv:?}");
        assert_eq!(lv.slope, 0.0);
        // a quiet head needs no stretch: the ordinary probe finds the front
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, v)| if i < 1000 { 0.02 } else { *v })
            .collect();
        assert_eq!(probe_front(&y, fs, Range::of(&y)).1, None);
        // noise alone has no front and no stretch to report
        let z = noise(20_000, 5e-3, 12);
        assert_eq!(probe_front(&z, fs, Range::of(&z)), (None, None));
    }

    #[test]
    fn a_level_after_the_head_is_the_level_of_the_shifted_samples() {
        let mut x = noise(3000, 1e-3, 4);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 0.01 + 2e-5 * i as f64;
            if (1000..1700).contains(&i) {
                *v += 0.0;
            }
        }
        let shifted = level(&x[500..], 2500, 10_000);
        let l = level_in(&x, 500..3000, 10_000);
        assert!((l.slope - shifted.slope).abs() < 1e-15);
        assert!(
            (l.at(800) - shifted.at(300)).abs() < 1e-12,
            "{l:?} {shifted:?}"
        );
        assert!((l.at(0) - 0.01).abs() < 1e-3, "{l:?}");
    }

    #[test]
    fn the_quiet_part_ends_before_the_earliest_front() {
        assert_eq!(quiet_end(&[1000.4, 925.7], 5000, 625e3), 925 - 16);
        assert_eq!(quiet_end(&[], 5000, 625e3), 5000);
        assert_eq!(quiet_end(&[3.0], 5000, 625e3), 0);
    }
}
