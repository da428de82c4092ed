//! The rod's ring period from the spectrum of the gauge signal under load (seed Sec 5.3.3:
//! "the time period associated with the oscillations is measured to be 64 us"; the 1-D
//! estimate for the 68.5 mm rod is 54.2 us and the finite-element model gave 66.6 us).
//!
//! Method: first difference (pre-whitening: the load itself is a huge low-frequency
//! component whose leakage would bury the ring), Hann window, zero padding to at least 4x,
//! power spectrum divided by the differencer's response |2 sin(pi f / fs)|^2 (so the
//! pre-whitening does not bias the peak), then the *fundamental*, and Gaussian
//! (log-parabolic) interpolation between its neighbours, which is exact for a Gaussian peak
//! and within a few percent of a bin for a Hann-windowed sinusoid.
//!
//! The fundamental is not always the strongest line. A lossless rod loaded by a step rings
//! as a square or staircase wave (odd harmonics falling as 1/f), a stepped rod has
//! non-harmonic higher modes, and a gauge sitting near a node of the first mode sees it
//! weakly: filtering over a harmonic's period leaves the fundamental's ring in the
//! "transmitted stress". So the estimator takes every *clear line* in the band (a local
//! maximum at least [`LINE_FRACTION`] of the strongest one's power, [`LINE_OVER_MEDIAN`]
//! times the band's median power, and standing [`LINE_PROMINENCE`] times above the deeper
//! of the valleys that separate it from a higher line: a line, not a ripple on the load's
//! leakage or a noise spike) and returns the lowest one, saying when a stronger line sat
//! above it and at what ratio. Noise alone passes the 30x-median test with probability
//! e^-21 per bin, so a noise spike below a weak ring is not mistaken for its fundamental.
//! A caller that knows the rod (its geometry or a stored calibration) narrows the band
//! around the expected period, which removes the question altogether.

use realfft::RealFftPlanner;

/// A clear line must carry at least this fraction of the strongest line's power (-17 dB:
/// a square wave's third harmonic carries 1/9 of its fundamental's, a staircase's 1/9).
pub const LINE_FRACTION: f64 = 0.02;
/// ... and stand this many times above the band's median power.
pub const LINE_OVER_MEDIAN: f64 = 30.0;
/// ... and this many times above the deeper of the valleys separating it from a higher line.
pub const LINE_PROMINENCE: f64 = 10.0;

/// A ring found in a signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RingEstimate {
    pub frequency_hz: f64,
    pub period_s: f64,
    /// Peak power over the median power in the band: how clearly the ring stands out.
    pub prominence: f64,
    /// Samples analysed.
    pub n_samples: usize,
    /// The strongest line in the band; equal to `frequency_hz` when the fundamental is it.
    pub strongest_hz: f64,
    /// `strongest_hz / frequency_hz`: 1 when the fundamental is the strongest line, about
    /// 3 or 5 when a square wave's harmonic was stronger (then the fundamental was chosen).
    pub strongest_ratio: f64,
    /// Clear lines found in the band (the fundamental, its harmonics, other modes).
    pub lines: usize,
    /// One standard uncertainty of the period (s): a twentieth of an analysis bin (the
    /// interpolation's bias for a Hann-windowed sinusoid) plus one bin over the square root
    /// of the prominence (the noise's share), converted to a period.
    pub uncertainty_s: f64,
}

impl RingEstimate {
    /// How sure the estimate is, in words for the text output.
    pub fn confidence(&self, min_prominence: f64) -> String {
        if self.prominence < min_prominence {
            format!(
                "weak: prominence {:.0} < {min_prominence:.0}",
                self.prominence
            )
        } else if self.strongest_ratio > 1.05 {
            format!(
                "fundamental below a stronger line at {:.2} kHz ({:.2} x)",
                self.strongest_hz / 1e3,
                self.strongest_ratio
            )
        } else {
            "clear: the strongest line is the fundamental".into()
        }
    }
}

/// The default band searched: 10 to 100 kHz (periods 10 to 100 us) holds the short rod's
/// ring with room either side.
pub const DEFAULT_BAND_HZ: (f64, f64) = (10e3, 100e3);

/// The band a rod whose period is expected near `period_s` is searched in: 0.6 to 1.6 times
/// the expected period (the 1-D estimate of the seed's rod, 54.2 us, sits 15-19% below the
/// measured 64-66.6 us; its third harmonic, at a third of the period, falls outside).
pub fn band_around(period_s: f64) -> (f64, f64) {
    (1.0 / (1.6 * period_s), 1.0 / (0.6 * period_s))
}

/// The dewhitened power spectrum of `x` and its bin width (Hz); None if too short.
fn spectrum(x: &[f64], fs: f64) -> Option<(Vec<f64>, f64, f64)> {
    let d: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let len = d.len();
    let nfft = (4 * len).next_power_of_two();
    let mut buf = vec![0.0f64; nfft];
    for (i, v) in d.iter().enumerate() {
        let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / (len - 1) as f64).cos();
        buf[i] = (v - mean) * w;
    }
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).ok()?;
    let df = fs / nfft as f64;
    let power = spec
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let resp = (2.0 * (std::f64::consts::PI * k as f64 * df / fs).sin()).powi(2);
            if resp > 0.0 {
                c.norm_sqr() / resp
            } else {
                0.0
            }
        })
        .collect();
    Some((power, df, fs / len as f64))
}

/// The topographic prominence of the local maximum at `k` within `lo..=hi`: its power over
/// the higher of the two valley floors between it and the nearest higher sample each side
/// (or the band's edge).
fn topographic_prominence(p: &[f64], k: usize, lo: usize, hi: usize) -> f64 {
    let floor = |it: &mut dyn Iterator<Item = usize>| {
        let mut m = p[k];
        for j in it {
            if p[j] > p[k] {
                break;
            }
            m = m.min(p[j]);
        }
        m
    };
    let left = floor(&mut (lo..k).rev());
    let right = floor(&mut (k + 1..=hi));
    p[k] / left.max(right).max(1e-300)
}

/// Estimate the ring (the fundamental, see the module doc) of `x` (sampled at `fs`) within
/// `band_hz`. None if the slice is too short (< 64 samples) or the band holds no peak.
pub fn ring_period(x: &[f64], fs: f64, band_hz: (f64, f64)) -> Option<RingEstimate> {
    let n = x.len();
    if n < 64 || fs.is_nan() || fs <= 0.0 {
        return None;
    }
    let (power, df, bin) = spectrum(x, fs)?;
    let lo = ((band_hz.0 / df).ceil() as usize).max(1);
    let hi = ((band_hz.1 / df).floor() as usize).min(power.len() - 2);
    if lo + 2 > hi {
        return None;
    }
    let mut band: Vec<f64> = power[lo..=hi].to_vec();
    band.sort_by(f64::total_cmp);
    let median = band[band.len() / 2].max(1e-300);
    // a ring is a peak: local maxima inside the band, not a band edge where the load's
    // low-frequency content (or the noise floor) happens to be highest
    let peaks: Vec<usize> = (lo.max(1)..=hi)
        .filter(|&k| power[k] > power[k - 1] && power[k] >= power[k + 1])
        .collect();
    let strongest = *peaks
        .iter()
        .max_by(|a, b| power[**a].total_cmp(&power[**b]))?;
    let ps = power[strongest];
    let clear: Vec<usize> = peaks
        .iter()
        .copied()
        .filter(|&k| {
            k == strongest
                || (power[k] >= LINE_FRACTION * ps
                    && power[k] >= LINE_OVER_MEDIAN * median
                    && topographic_prominence(&power, k, lo, hi) >= LINE_PROMINENCE)
        })
        .collect();
    let k = clear[0];
    let interpolate = |k: usize| {
        let (a, b, c) = (
            power[k - 1].max(1e-300).ln(),
            power[k].max(1e-300).ln(),
            power[k + 1].max(1e-300).ln(),
        );
        let denom = a - 2.0 * b + c;
        let delta = if denom < 0.0 {
            (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
        } else {
            0.0
        };
        (k as f64 + delta) * df
    };
    let f = interpolate(k);
    let fstrong = interpolate(strongest);
    let prominence = power[k] / median;
    let sigma_f = bin * (0.05 + 1.0 / prominence.sqrt());
    Some(RingEstimate {
        frequency_hz: f,
        period_s: 1.0 / f,
        prominence,
        n_samples: n,
        strongest_hz: fstrong,
        strongest_ratio: fstrong / f,
        lines: clear.len(),
        uncertainty_s: sigma_f / (f * f),
    })
}

/// The ring of a signal that starts at the rod's front: [`ring_period`] over the whole slice
/// and over its first quarter and sixteenth (at least 512 samples), the clearest of them. A
/// Hann window over the whole slice gives a ring that dies within the first few
/// milliseconds almost no weight (it is zero at the front), so a ring damped within 2 ms
/// drowns in the noise of a 26 ms window; a short window loses resolution on a long,
/// lossless ring. The one with the highest prominence is the one that sees the ring best.
pub fn ring_period_under_load(x: &[f64], fs: f64, band_hz: (f64, f64)) -> Option<RingEstimate> {
    let mut lens = vec![x.len()];
    for d in [4, 16] {
        if x.len() / d >= 512 {
            lens.push(x.len() / d);
        }
    }
    lens.into_iter()
        .filter_map(|n| ring_period(&x[..n], fs, band_hz))
        .max_by(|a, b| a.prominence.total_cmp(&b.prominence))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::moving_average::moving_average;
    use crate::numerics::rng::SplitMix64;
    use std::f64::consts::{PI, TAU};

    const FS: f64 = 625e3;

    #[derive(Clone, Copy, Debug)]
    enum Shape {
        Sine,
        Square,
        Triangle,
        Sawtooth,
    }

    /// Fourier amplitude of harmonic `k` of a unit wave of `shape` (sine series).
    fn harmonic(shape: Shape, k: usize) -> f64 {
        let kf = k as f64;
        match shape {
            Shape::Sine => (k == 1) as u8 as f64,
            Shape::Square => (k % 2 == 1) as u8 as f64 * 4.0 / (PI * kf),
            Shape::Triangle => {
                let s = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
                (k % 2 == 1) as u8 as f64 * s * 8.0 / (PI * PI * kf * kf)
            }
            Shape::Sawtooth => 2.0 / (PI * kf) * if k % 2 == 1 { 1.0 } else { -1.0 },
        }
    }

    /// A ring of `shape` and `period` (harmonics up to Nyquist, each through a first-order
    /// gauge roll-off at 100 kHz), damped over `tau` (infinite: lossless), on a slow load
    /// (a Friedlander-like decay after a step) with white noise.
    fn signal(shape: Shape, period: f64, tau: f64, load: f64, noise: f64, seed: u64) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        let f0 = 1.0 / period;
        let kmax = (0.5 * FS / f0) as usize;
        (0..16384)
            .map(|i| {
                let t = i as f64 / FS;
                let mut ring = 0.0;
                for k in 1..=kmax {
                    let f = k as f64 * f0;
                    let (g, phi) = (
                        1.0 / (1.0 + (f / 100e3).powi(2)).sqrt(),
                        -(f / 100e3).atan(),
                    );
                    ring += harmonic(shape, k) * g * (TAU * f * t + phi).sin();
                }
                let slow = load * (1.0 - t / 12e-3) * (-t / 5e-3).exp();
                slow + ring * (-t / tau).exp() + noise * rng.normal()
            })
            .collect()
    }

    #[test]
    fn finds_the_fundamental_of_every_wave_shape() {
        for shape in [Shape::Sine, Shape::Square, Shape::Triangle, Shape::Sawtooth] {
            for &period in &[61.3e-6, 54.2e-6, 66.6e-6, 30e-6] {
                for &(tau, load, noise) in &[
                    (f64::INFINITY, 0.0, 0.0),
                    (f64::INFINITY, 5.0, 0.05),
                    (2e-3, 5.0, 0.05),
                    (2e-3, 0.0, 0.2),
                ] {
                    let x = signal(shape, period, tau, load, noise, 8);
                    let r = ring_period_under_load(&x, FS, DEFAULT_BAND_HZ).unwrap();
                    assert!(
                        (r.period_s / period - 1.0).abs() < 0.005,
                        "{shape:?} {period} tau {tau} load {load} noise {noise}: {} (strongest {} Hz)",
                        r.period_s,
                        r.strongest_hz
                    );
                    assert!(r.prominence > 10.0, "{shape:?}: {}", r.prominence);
                    // the stated uncertainty covers the error (and is not absurdly wide)
                    assert!(r.uncertainty_s < 0.01 * period);
                }
            }
        }
    }

    #[test]
    fn a_stronger_harmonic_does_not_take_the_fundamentals_place() {
        // the gauge near a node of the first mode: the third and fifth harmonics stronger
        let period = 61.3e-6;
        let f0 = 1.0 / period;
        let mut rng = SplitMix64::new(3);
        let x: Vec<f64> = (0..16384)
            .map(|i| {
                let t = i as f64 / FS;
                0.3 * (TAU * f0 * t).sin()
                    + 1.0 * (TAU * 3.0 * f0 * t).sin()
                    + 0.8 * (TAU * 5.0 * f0 * t).sin()
                    + 4.0 * (-t / 4e-3).exp()
                    + 0.05 * rng.normal()
            })
            .collect();
        let r = ring_period(&x, FS, DEFAULT_BAND_HZ).unwrap();
        assert!((r.period_s / period - 1.0).abs() < 0.005, "{}", r.period_s);
        assert!(
            (r.strongest_ratio - 3.0).abs() < 0.02,
            "{}",
            r.strongest_ratio
        );
        assert!(r.confidence(10.0).contains("fundamental below"));
        assert_eq!(r.lines, 3);
        // a noise spike below a weak ring is not taken for its fundamental
        let weak: Vec<f64> = (0..16384)
            .map(|i| {
                let t = i as f64 / FS;
                0.02 * (TAU * 40e3 * t).sin() + 0.05 * rng.normal()
            })
            .collect();
        let r = ring_period(&weak, FS, DEFAULT_BAND_HZ).unwrap();
        assert!(
            (r.frequency_hz / 40e3 - 1.0).abs() < 0.005,
            "{}",
            r.frequency_hz
        );
        assert_eq!(r.strongest_ratio, 1.0);
    }

    /// The stress at a gauge of a lossless uniform rod, free and loaded at x = 0, fixed at
    /// x = L (d'Alembert: the wave doubles at the fixed end and changes sign at the loaded
    /// one), sampled at 16 FS, through a first-order 100 kHz roll-off, then at FS. Written
    /// here from the wave equation, sharing nothing with the twin's modal rod.
    fn lossless_rod(period: f64, gauge_at: f64, noise: f64) -> Vec<f64> {
        let up = 16;
        let h = 1.0 / (FS * up as f64);
        let transit = period / 4.0; // L / c
        let t_on = 0.4e-3;
        let p = |t: f64| {
            let s = t - t_on;
            if s < 0.0 {
                0.0
            } else {
                1.0e6 * (1.0 - s / 10e-3) * (-1.2 * s / 10e-3).exp()
            }
        };
        let n = 16384 * up;
        let alpha = h / (h + 1.0 / (TAU * 100e3));
        let mut y = 0.0;
        let mut out = Vec::with_capacity(16384);
        let mut rng = SplitMix64::new(11);
        for i in 0..n {
            let t = i as f64 * h;
            let mut s = 0.0;
            let mut m = 0usize;
            loop {
                let t1 = t - (2.0 * m as f64 + gauge_at) * transit;
                if t1 < t_on {
                    break;
                }
                let t2 = t - (2.0 * m as f64 + 2.0 - gauge_at) * transit;
                let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
                s += sign * (p(t1) + p(t2));
                m += 1;
            }
            y += alpha * (s - y);
            if i % up == 0 {
                out.push(y + noise * rng.normal());
            }
        }
        out
    }

    #[test]
    fn finds_the_fundamental_of_a_lossless_rod_and_its_filter_removes_the_ring() {
        let period = 61.3e-6;
        for &gauge_at in &[0.5, 0.7, 0.9] {
            let x = lossless_rod(period, gauge_at, 2e3);
            let a = (0.4e-3 * FS) as usize;
            let r = ring_period_under_load(&x[a..], FS, DEFAULT_BAND_HZ).unwrap();
            assert!(
                (r.period_s / period - 1.0).abs() < 0.005,
                "gauge at {gauge_at} L: {} us (strongest {:.0} Hz)",
                r.period_s * 1e6,
                r.strongest_hz
            );
            // filtering over it leaves the load: over a harmonic's period (a third) the
            // fundamental's ring stays
            let residual = |w: f64| {
                let f = moving_average(&x, w * FS);
                let (lo, hi) = (a + (0.3e-3 * FS) as usize, a + (5e-3 * FS) as usize);
                let mut worst: f64 = 0.0;
                for i in lo..hi {
                    // the filtered signal's own trend over +-2 periods
                    let span = (2.0 * period * FS) as usize;
                    let m = f[i - span..i + span].iter().sum::<f64>() / (2 * span) as f64;
                    worst = worst.max((f[i] - m).abs());
                }
                worst
            };
            let good = residual(r.period_s);
            let bad = residual(period / 3.0);
            assert!(good < 0.03e6, "gauge at {gauge_at}: ring left {good:.0} Pa");
            assert!(bad > 5.0 * good, "{bad} vs {good}");
        }
    }

    #[test]
    fn the_band_around_a_rod_excludes_its_third_harmonic() {
        let (lo, hi) = band_around(54.2e-6);
        assert!(lo < 1.0 / 66.6e-6 && hi > 1.0 / 54.2e-6);
        assert!(hi < 3.0 / 66.6e-6);
    }

    #[test]
    fn too_short_or_empty_band_is_none() {
        assert!(ring_period(&[1.0; 10], 625e3, DEFAULT_BAND_HZ).is_none());
        assert!(ring_period(&[1.0; 1000], 625e3, (400e3, 500e3)).is_none());
    }
}
