//! Arrival times of shocks and stress fronts: the incident and reflected shock on P1 and P2,
//! the transmitted front on the rod.
//!
//! A front is a jump between two levels. Its arrival is where the signal crosses halfway
//! between the level before and the level after, by linear interpolation between samples:
//! for a step smoothed by the amplifier's one-pole roll-off this is `tau ln 2` after the true
//! step (half a sample at 200 kHz and 625 kHz); for a transducer ringing at 240 kHz after the
//! jump, the levels are medians over [`LEVEL_SAMPLES`] samples, so the ringing does not move
//! them. A first front is found as the first sample beyond a threshold of
//! [`THRESHOLD_SIGMAS`] noise deviations (from the pre-trigger window) or 5% of the record's
//! peak, whichever is larger; a later front (the reflected shock on P2) as the largest jump
//! of the windowed mean difference after the first one.
//!
//! Every span is a duration, turned into samples at the record's rate ([`FrontScale::at`]):
//! the same fronts are found at 100 kHz and at 10 MHz.

/// The span over which a level is taken: 12.8 us (8 samples at 625 kHz), longer than a few
/// periods of the transducer's 240 kHz resonance, shorter than the rod's ring.
pub const LEVEL_S: f64 = 12.8e-6;
/// The amplifier's rise skipped after a threshold crossing before the level after a front
/// is read: 3.2 us (two samples at 625 kHz; the 100 kHz roll-off's time constant is 1.6 us).
pub const RISE_S: f64 = 3.2e-6;
/// Samples over which a level is taken at the seed's 625 kHz ([`LEVEL_S`]).
pub const LEVEL_SAMPLES: usize = 8;

/// The spans of front detection in samples at one sample rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrontScale {
    /// Samples of a level ([`LEVEL_S`]), at least 3.
    pub level: usize,
    /// Samples of the amplifier's rise ([`RISE_S`]), at least 1.
    pub rise: usize,
}

impl FrontScale {
    /// The spans at `fs` (Hz); the seed's 625 kHz gives 8 and 2 samples.
    pub fn at(fs: f64) -> FrontScale {
        let n = |s: f64, min: usize| {
            let k = (s * fs).round();
            if k.is_finite() && k >= min as f64 {
                (k as usize).min(1 << 20)
            } else {
                min
            }
        };
        FrontScale {
            level: n(LEVEL_S, 3),
            rise: n(RISE_S, 1),
        }
    }
}
/// Noise deviations a first front must exceed.
pub const THRESHOLD_SIGMAS: f64 = 8.0;

/// Mean and standard deviation of a slice (the pre-trigger noise).
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (0.0, 0.0);
    }
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n;
    (m, v.sqrt())
}

fn median(x: &[f64]) -> f64 {
    let mut v = x.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        0.0
    } else {
        v[v.len() / 2]
    }
}

/// Where `x` crosses `level` going from `before` toward `after`, searched in `[lo, hi)`, as a
/// fractional sample index.
fn crossing(x: &[f64], lo: usize, hi: usize, before: f64, after: f64) -> Option<f64> {
    let mid = 0.5 * (before + after);
    let up = after > before;
    for i in lo.max(1)..hi.min(x.len()) {
        let (a, b) = (x[i - 1], x[i]);
        let crossed = if up {
            a < mid && b >= mid
        } else {
            a > mid && b <= mid
        };
        if crossed {
            return Some(i as f64 - 1.0 + (mid - a) / (b - a));
        }
    }
    None
}

/// A detected front.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Front {
    /// Fractional sample index of the halfway crossing.
    pub index: f64,
    pub level_before: f64,
    pub level_after: f64,
}

/// The least and greatest value of a signal: its largest excursion from any baseline
/// follows from them ([`Range::excursion`]), so a channel's range taken while it is being
/// written serves every front search on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    /// The range of nothing: every excursion from it is zero.
    pub const EMPTY: Range = Range {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    /// The range of `x` (eight running extremes, so the loop vectorises; NaN samples are
    /// skipped).
    pub fn of(x: &[f64]) -> Range {
        let mut lo = [f64::INFINITY; 8];
        let mut hi = [f64::NEG_INFINITY; 8];
        let mut chunks = x.chunks_exact(8);
        for c in &mut chunks {
            for k in 0..8 {
                lo[k] = if c[k] < lo[k] { c[k] } else { lo[k] };
                hi[k] = if c[k] > hi[k] { c[k] } else { hi[k] };
            }
        }
        let mut r = Range::EMPTY;
        for &v in chunks.remainder() {
            r.take(v);
        }
        for k in 0..8 {
            r.take(lo[k]);
            r.take(hi[k]);
        }
        r
    }

    /// Widen the range to hold `v` (NaN is skipped).
    #[inline]
    pub fn take(&mut self, v: f64) {
        self.lo = if v < self.lo { v } else { self.lo };
        self.hi = if v > self.hi { v } else { self.hi };
    }

    /// The largest |x - baseline| over the range's samples (0 for an empty range).
    pub fn excursion(&self, baseline: f64) -> f64 {
        (self.hi - baseline).max(baseline - self.lo).max(0.0)
    }
}

/// The first front at or after `from`, for a signal whose quiet level and noise are
/// `(baseline, sigma)`, with the spans of `scale`. Rises and falls both count (the sign of
/// the larger excursion).
pub fn first_front(
    x: &[f64],
    from: usize,
    baseline: f64,
    sigma: f64,
    scale: FrontScale,
) -> Option<Front> {
    let tail = x.get(from..)?;
    first_front_in(x, from, baseline, sigma, scale, Range::of(tail))
}

/// [`first_front`] with the range of `x[from..]` already taken (`tail_range`).
pub fn first_front_in(
    x: &[f64],
    from: usize,
    baseline: f64,
    sigma: f64,
    scale: FrontScale,
    tail_range: Range,
) -> Option<Front> {
    let tail = x.get(from..)?;
    let peak = tail_range.excursion(baseline);
    let thr = (THRESHOLD_SIGMAS * sigma).max(0.05 * peak);
    if peak <= thr || peak == 0.0 {
        return None;
    }
    let j = from + tail.iter().position(|v| (v - baseline).abs() > thr)?;
    let w = scale.level;
    let r = scale.rise;
    let after_hi = (j + r + w).min(x.len());
    let after = median(&x[(j + r).min(after_hi)..after_hi]);
    let before = baseline;
    // a slow foot (a bar's ramped pulse: the signal lingers near the threshold for longer
    // than a level span) crosses halfway before the span around the threshold: the last
    // crossing before it is the front
    let index = crossing(x, j.saturating_sub(w).max(from), j + w, before, after)
        .or_else(|| last_crossing_before(x, from, j, before, after))?;
    Some(Front {
        index,
        level_before: before,
        level_after: after,
    })
}

/// The last halfway crossing between `before` and `after` in `x[lo..hi]` (linear
/// interpolation), searched back from `hi`.
fn last_crossing_before(x: &[f64], lo: usize, hi: usize, before: f64, after: f64) -> Option<f64> {
    let mid = 0.5 * (before + after);
    let up = after > before;
    (lo.max(1)..hi.min(x.len())).rev().find_map(|i| {
        let (a, b) = (x[i - 1], x[i]);
        let crossed = if up {
            a < mid && b >= mid
        } else {
            a > mid && b <= mid
        };
        crossed.then(|| i as f64 - 1.0 + (mid - a) / (b - a))
    })
}

/// The largest jump (by the difference of means over `scale.level` samples either side) in
/// `[lo, hi)`, in the direction `sign` (+1 rises, -1 falls). For the reflected shock on P2.
pub fn largest_jump(
    x: &[f64],
    lo: usize,
    hi: usize,
    sign: f64,
    scale: FrontScale,
) -> Option<Front> {
    let w = scale.level;
    let r = scale.rise;
    let hi = hi.min(x.len().saturating_sub(w + r));
    let lo = lo.max(w);
    if lo >= hi {
        return None;
    }
    // the difference of the windowed means either side (direct sums: w is 8)
    // the difference of the windowed means either side (direct sums: w is a few tens of
    // samples at most, and the window a few milliseconds)
    let mut best = (f64::NEG_INFINITY, lo);
    for i in lo..hi {
        let before: f64 = x[i - w..i].iter().sum::<f64>() / w as f64;
        let after: f64 = x[i + 1..i + 1 + w].iter().sum::<f64>() / w as f64;
        let d = sign * (after - before);
        if d > best.0 {
            best = (d, i);
        }
    }
    let i = best.1;
    // the level before leaves out the last sample, which may already be on the rise
    let before = median(&x[i - w..i - 1]);
    let after = median(&x[(i + r).min(x.len())..(i + r + w).min(x.len())]);
    let index = crossing(x, i - w / 2, i + w, before, after)?;
    Some(Front {
        index,
        level_before: before,
        level_after: after,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::rng::SplitMix64;

    /// A step at fractional index `t0` through a one-pole low-pass of time constant `tau`
    /// samples, with a 240 kHz ring and noise; the exact halfway time is t0 + tau ln 2.
    fn step(n: usize, t0: f64, h: f64, tau: f64, ring: f64, noise: f64, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        (0..n)
            .map(|i| {
                let t = i as f64 - t0;
                let v = if t > 0.0 {
                    h * (1.0 - (-t / tau).exp())
                        + ring
                            * h
                            * (-t / 6.0).exp()
                            * (std::f64::consts::TAU * t * 240e3 / 625e3).sin()
                } else {
                    0.0
                };
                v + noise * rng.normal()
            })
            .collect()
    }

    #[test]
    fn first_front_within_a_sample_of_truth() {
        for (k, &t0) in [300.0, 300.3, 301.7].iter().enumerate() {
            let tau = 0.5;
            let x = step(1000, t0, 1.0, tau, 0.3, 0.01, k as u64);
            let (b, s) = mean_std(&x[..200]);
            let f = first_front(&x, 200, b, s, FrontScale::at(625e3)).unwrap();
            let truth = t0 + tau * std::f64::consts::LN_2;
            assert!(
                (f.index - truth).abs() < 1.0,
                "t0 {t0}: {} vs {truth}",
                f.index
            );
            assert!((f.level_after - 1.0).abs() < 0.15);
        }
    }

    #[test]
    fn largest_jump_finds_the_second_step() {
        let mut x = step(2000, 300.0, 0.4, 0.5, 0.2, 0.005, 4);
        let y = step(2000, 1012.4, 0.6, 0.5, 0.2, 0.005, 5);
        for (a, b) in x.iter_mut().zip(&y) {
            *a += b;
        }
        let f = largest_jump(&x, 320, 2000, 1.0, FrontScale::at(625e3)).unwrap();
        assert!(
            (f.index - (1012.4 + 0.5 * std::f64::consts::LN_2)).abs() < 1.0,
            "{}",
            f.index
        );
    }

    #[test]
    fn quiet_signal_has_no_front() {
        let x = vec![0.0; 500];
        assert!(first_front(&x, 0, 0.0, 0.0, FrontScale::at(625e3)).is_none());
    }
}
