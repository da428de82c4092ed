//! A channel's noise as it enters a figure: read from the record's own quiet part, with its
//! correlation (the amplifiers' roll-off and the moving average make neighbouring samples
//! alike, so a sum of n samples is not sqrt(n) times one sample's noise), and drawn again
//! from it for a Monte Carlo of the reduction (a block bootstrap of the quiet part).
//!
//! The autocovariance is read up to [`max_lag`] (a sixteenth of the quiet part, at most 64
//! samples: beyond it an estimate from a quiet part of a thousand samples is mostly its own
//! noise) and taken as zero past it, a choice that holds for the raw channels (the 100 kHz
//! roll-off correlates 625 kHz samples over about one sample); a sum over many samples of a
//! filtered history is read from the raw one (the moving average keeps a long sum). Removing
//! the quiet part's mean biases each covariance low by the mean's variance; the sum is
//! corrected for it (the bias over 2K + 1 lags is (2K + 1) / n of the whole).

use crate::numerics::rng::SplitMix64;

/// The longest lag at which the autocovariance of `quiet` samples is read.
pub fn max_lag(quiet: usize) -> usize {
    (quiet / 16).clamp(1, 64)
}

/// The autocovariance of `x` (its mean removed) at lags 0..=`k`.
pub fn autocovariance(x: &[f64], k: usize) -> Vec<f64> {
    let n = x.len();
    if n == 0 {
        return vec![0.0; k + 1];
    }
    let m = x.iter().sum::<f64>() / n as f64;
    let d: Vec<f64> = x.iter().map(|v| v - m).collect();
    (0..=k.min(n - 1))
        .map(|lag| {
            d[..n - lag]
                .iter()
                .zip(&d[lag..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / n as f64
        })
        .chain(std::iter::repeat(0.0))
        .take(k + 1)
        .collect()
}

/// A quiet part's noise, read once: its autocovariance up to [`max_lag`] and the mean's
/// variance each covariance lacks (module doc), for the noise of any sum over it.
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    cov: Vec<f64>,
    bias: f64,
}

impl Noise {
    /// The noise of the quiet samples `quiet`.
    pub fn of(quiet: &[f64]) -> Noise {
        let q = quiet.len();
        if q < 2 {
            return Noise {
                cov: vec![0.0],
                bias: 0.0,
            };
        }
        let kmax = max_lag(q).min(q - 1);
        let cov = autocovariance(quiet, kmax);
        // the mean's variance, which each covariance lacks: S0 / q, with S0 the whole sum
        let span = (2 * kmax + 1) as f64;
        let read: f64 = cov[0] + 2.0 * cov[1..].iter().sum::<f64>();
        let frac = span / q as f64;
        let bias = if frac < 0.5 && read > 0.0 {
            read / (1.0 - frac) / q as f64
        } else {
            0.0
        };
        Noise { cov, bias }
    }

    /// The standard deviation of the sum of `n` consecutive samples: `sqrt(n C0 + 2 sum_k
    /// (n - k) C_k)` over lags up to [`max_lag`], each covariance corrected for the quiet
    /// mean's removal. Where the estimated covariances sum below zero (a short, unlucky
    /// quiet part) the uncorrelated `sqrt(n C0)` is taken: a sum's noise is never read as
    /// nothing.
    pub fn sum_std(&self, n: usize) -> f64 {
        if n == 0 {
            return 0.0;
        }
        let k = (self.cov.len() - 1).min(n - 1);
        let nf = n as f64;
        let mut var = nf * (self.cov[0] + self.bias);
        for (lag, ck) in self.cov.iter().enumerate().take(k + 1).skip(1) {
            var += 2.0 * (nf - lag as f64) * (ck + self.bias);
        }
        if var > 0.0 {
            var.sqrt()
        } else {
            (nf * self.cov[0]).max(0.0).sqrt()
        }
    }

    /// The standard deviation of the mean of `n` consecutive samples.
    pub fn mean_std(&self, n: usize) -> f64 {
        if n == 0 {
            0.0
        } else {
            self.sum_std(n) / n as f64
        }
    }
}

/// [`Noise::sum_std`] of the quiet samples `quiet`.
pub fn sum_std(quiet: &[f64], n: usize) -> f64 {
    Noise::of(quiet).sum_std(n)
}

/// How early a falling history first reaches zero under noise: the history falls by `d`
/// noise deviations a sample through its true crossing, each sample's noise independent;
/// sample `k` before the crossing is at or below zero with probability `Phi(-k d)`, and the
/// first such sample ends the phase. Returns the mean and the standard deviation of how many
/// samples early that is (the mean a bias of the first crossing, not noise about it).
pub fn first_passage(d: f64) -> (f64, f64) {
    let d = d.abs().max(1e-3);
    // samples far enough before the crossing never reach zero (Phi(-8) = 6e-16)
    let kmax = ((8.0 / d).ceil() as usize).min(100_000);
    let (mut m1, mut m2, mut none_earlier) = (0.0, 0.0, 1.0);
    for k in (1..=kmax).rev() {
        let p = crate::numerics::normal::cdf(-(k as f64) * d);
        let first_here = none_earlier * p;
        m1 += first_here * k as f64;
        m2 += first_here * (k * k) as f64;
        none_earlier *= 1.0 - p;
    }
    // else the sample at the crossing (offset 0) ends it
    (m1, (m2 - m1 * m1).max(0.0).sqrt())
}

/// The block length of [`bootstrap`]: long against the noise's correlation (a quarter of the
/// quiet part, at most 256 samples), at least 8 samples.
pub fn block_len(quiet: usize) -> usize {
    (quiet / 4).clamp(8, 256).min(quiet.max(1))
}

/// A new realisation of the noise of `quiet`, `n` samples long: blocks of [`block_len`]
/// consecutive quiet samples (their mean removed) drawn at random and laid end to end (a
/// moving-block bootstrap), so its spectrum within a block's span is the record's own.
pub fn bootstrap(quiet: &[f64], n: usize, rng: &mut SplitMix64) -> Vec<f64> {
    let q = quiet.len();
    if q == 0 {
        return vec![0.0; n];
    }
    let m = quiet.iter().sum::<f64>() / q as f64;
    let b = block_len(q);
    let starts = q - b + 1;
    let mut out = Vec::with_capacity(n + b);
    while out.len() < n {
        let s = ((rng.next_f64() * starts as f64) as usize).min(starts - 1);
        out.extend(quiet[s..s + b].iter().map(|v| v - m));
    }
    out.truncate(n);
    out
}

/// The step of a quantised channel from its quiet samples: the smallest difference between
/// two distinct values, when every difference is a whole multiple of it (within 1%) and the
/// quiet part takes at least 3 distinct values; None otherwise (samples not on a grid).
pub fn quantum(quiet: &[f32]) -> Option<f64> {
    let mut v: Vec<f64> = quiet.iter().map(|&x| f64::from(x)).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() < 3 {
        return None;
    }
    let diffs: Vec<f64> = v.windows(2).map(|w| w[1] - w[0]).collect();
    let d = diffs.iter().copied().fold(f64::INFINITY, f64::min);
    if !(d.is_finite() && d > 0.0) {
        return None;
    }
    // f32 rounding of values far larger than a step would break the test: not a grid then
    let on_grid = diffs.iter().all(|x| {
        let r = x / d;
        (r - r.round()).abs() < 0.01
    });
    on_grid.then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// White noise: the sum of n samples has sqrt(n) sigma (within the estimate's error);
    /// a moving average of w samples of it, summed over n >> w, still sqrt(n) sigma (a
    /// filter that keeps the mean keeps the sum's variance), while one filtered sample has
    /// sigma / sqrt(w): both from the closed forms of the filter, not from this module.
    #[test]
    fn the_sum_of_white_and_of_filtered_noise() {
        let mut rng = SplitMix64::new(7);
        let sigma = 2.0;
        let white: Vec<f64> = (0..20_000).map(|_| sigma * rng.normal()).collect();
        for n in [1usize, 16, 400] {
            let got = sum_std(&white, n);
            let want = sigma * (n as f64).sqrt();
            assert!((got / want - 1.0).abs() < 0.06, "n {n}: {got} vs {want}");
        }
        let w = 40;
        let filtered: Vec<f64> = white
            .windows(w)
            .map(|s| s.iter().sum::<f64>() / w as f64)
            .collect();
        let one = sum_std(&filtered, 1);
        assert!(
            (one / (sigma / (w as f64).sqrt()) - 1.0).abs() < 0.05,
            "{one}"
        );
        // the sum over 1000 filtered samples: each raw sample enters with weight ~1
        let got = sum_std(&filtered, 1000);
        let want = sigma * 1000f64.sqrt();
        assert!((got / want - 1.0).abs() < 0.1, "{got} vs {want}");
        // the uncorrelated reading would be sqrt(w) = 6.3 times too small
        assert!(got > 4.0 * one * 1000f64.sqrt());
    }

    /// The bootstrap keeps the noise's variance and its correlation within a block.
    #[test]
    fn a_bootstrap_realisation_has_the_quiet_part_s_spectrum() {
        let mut rng = SplitMix64::new(3);
        let raw: Vec<f64> = (0..5000).map(|_| rng.normal()).collect();
        let filtered: Vec<f64> = raw
            .windows(10)
            .map(|s| s.iter().sum::<f64>() / 10.0)
            .collect();
        let mut rng = SplitMix64::new(11);
        let drawn = bootstrap(&filtered, 50_000, &mut rng);
        let c0 = autocovariance(&filtered, 5);
        let c1 = autocovariance(&drawn, 5);
        for k in 0..=5 {
            assert!(
                (c1[k] - c0[k]).abs() < 0.1 * c0[0],
                "lag {k}: {} vs {}",
                c1[k],
                c0[k]
            );
        }
        // lag 5 of a 10-sample average is half the variance (closed form 1 - 5/10)
        assert!((c1[5] / c1[0] - 0.5).abs() < 0.08);
    }

    /// The first crossing's bias against a direct simulation of the rule it describes.
    #[test]
    fn the_first_passage_against_a_simulation() {
        let mut rng = SplitMix64::new(9);
        for d in [0.05, 0.2, 1.0] {
            let (m, s) = first_passage(d);
            let trials = 20_000;
            let (mut a, mut b) = (0.0, 0.0);
            let kmax = (10.0 / d) as i64;
            for _ in 0..trials {
                // samples from kmax before the crossing on, signal k d, unit noise
                let mut first = 0i64;
                for k in (1..=kmax).rev() {
                    if k as f64 * d + rng.normal() <= 0.0 {
                        first = k;
                        break;
                    }
                }
                a += first as f64;
                b += (first * first) as f64;
            }
            let (sm, ss) = (
                a / trials as f64,
                (b / trials as f64 - (a / trials as f64).powi(2)).sqrt(),
            );
            assert!(
                (m - sm).abs() < 0.03 * sm.max(1.0),
                "d {d}: mean {m} vs {sm}"
            );
            assert!(
                (s - ss).abs() < 0.05 * ss.max(1.0),
                "d {d}: std {s} vs {ss}"
            );
        }
    }

    #[test]
    fn a_sixteen_bit_step_is_found_and_smooth_values_are_not_a_grid() {
        let lsb = 20.0 / 65536.0;
        let mut rng = SplitMix64::new(5);
        let q: Vec<f32> = (0..1000)
            .map(|_| ((0.0021 + 0.0015 * rng.normal()) / lsb).round() as f32 * lsb as f32)
            .collect();
        let d = quantum(&q).unwrap();
        assert!((d / lsb - 1.0).abs() < 1e-3, "{d}");
        let smooth: Vec<f32> = (0..1000).map(|_| (0.0015 * rng.normal()) as f32).collect();
        assert_eq!(quantum(&smooth), None);
    }
}
