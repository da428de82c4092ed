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
/// `range` is the range of the whole of `x` ([`Range::of`]), taken once for every span tried.
pub fn probe_front(x: &[f64], fs: f64, range: Range) -> Option<f64> {
    let scale = FrontScale::at(fs);
    let k0 = probe_len(x.len(), fs);
    let mut k = k0;
    loop {
        let (m, s) = median_mad(&x[..k]);
        let f = first_front_in(x, 0, m, s, scale, range).map(|f| f.index);
        match f {
            Some(i) if i >= 0.5 * k as f64 => return Some(i),
            _ if k / 2 < MIN_QUIET => {
                return f.filter(|_| k == k0);
            }
            _ => k /= 2,
        }
    }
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
fn line(x: &[f64]) -> (f64, f64, f64, f64) {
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

    #[test]
    fn the_quiet_part_ends_before_the_earliest_front() {
        assert_eq!(quiet_end(&[1000.4, 925.7], 5000, 625e3), 925 - 16);
        assert_eq!(quiet_end(&[], 5000, 625e3), 5000);
        assert_eq!(quiet_end(&[3.0], 5000, 625e3), 0);
    }
}
