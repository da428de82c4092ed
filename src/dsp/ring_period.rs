//! The rod's ring period from the spectrum of the gauge signal under load (seed Sec 5.3.3:
//! "the time period associated with the oscillations is measured to be 64 us"; the 1-D
//! estimate for the 68.5 mm rod is 54.2 us and the finite-element model gave 66.6 us).
//!
//! Method: first difference (pre-whitening: the load itself is a huge low-frequency
//! component whose leakage would bury the ring), Hann window, zero padding to at least 4x,
//! power spectrum divided by the differencer's response |2 sin(pi f / fs)|^2 (so the
//! pre-whitening does not bias the peak), the strongest local maximum inside the search
//! band (never a band edge), and Gaussian
//! (log-parabolic) interpolation between its neighbours, which is exact for a Gaussian peak
//! and within a few percent of a bin for a Hann-windowed sinusoid.

use realfft::RealFftPlanner;

/// A ring found in a signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RingEstimate {
    pub frequency_hz: f64,
    pub period_s: f64,
    /// Peak power over the median power in the band: how clearly the ring stands out.
    pub prominence: f64,
    /// Samples analysed.
    pub n_samples: usize,
}

/// The default band searched: 10 to 100 kHz (periods 10 to 100 us) holds the short rod's
/// ring with room either side.
pub const DEFAULT_BAND_HZ: (f64, f64) = (10e3, 100e3);

/// Estimate the dominant ring of `x` (sampled at `fs`) within `band_hz`. None if the slice is
/// too short (< 64 samples) or the band holds no bin.
pub fn ring_period(x: &[f64], fs: f64, band_hz: (f64, f64)) -> Option<RingEstimate> {
    let n = x.len();
    if n < 64 || fs.is_nan() || fs <= 0.0 {
        return None;
    }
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
    let power: Vec<f64> = spec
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
    let lo = ((band_hz.0 / df).ceil() as usize).max(1);
    let hi = ((band_hz.1 / df).floor() as usize).min(power.len() - 2);
    if lo + 2 > hi {
        return None;
    }
    // a ring is a peak: the strongest local maximum inside the band, not a band edge where
    // the load's low-frequency content (or the noise floor) happens to be highest
    let (k, pk) = (lo.max(1)..=hi)
        .filter(|&k| power[k] > power[k - 1] && power[k] >= power[k + 1])
        .map(|k| (k, power[k]))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let (a, b, c) = (
        power[k - 1].max(1e-300).ln(),
        pk.max(1e-300).ln(),
        power[k + 1].max(1e-300).ln(),
    );
    let denom = a - 2.0 * b + c;
    let delta = if denom < 0.0 {
        (0.5 * (a - c) / denom).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    let f = (k as f64 + delta) * df;
    let mut band: Vec<f64> = power[lo..=hi].to_vec();
    band.sort_by(f64::total_cmp);
    let median = band[band.len() / 2].max(1e-300);
    Some(RingEstimate {
        frequency_hz: f,
        period_s: 1.0 / f,
        prominence: pk / median,
        n_samples: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::synthetic::SplitMix64;

    #[test]
    fn finds_a_decaying_ring_under_a_large_load() {
        let fs = 625e3;
        let mut rng = SplitMix64::new(8);
        for &period in &[54.2e-6, 64.0e-6, 66.6e-6, 30e-6] {
            let x: Vec<f64> = (0..8192)
                .map(|i| {
                    let t = i as f64 / fs;
                    let load = 5.0 * (1.0 - t / 8e-3) * (-t / 3e-3).exp();
                    let ring = 2.0 * (-t / 2e-3).exp() * (std::f64::consts::TAU * t / period).cos();
                    load + ring + 0.05 * rng.normal()
                })
                .collect();
            let r = ring_period(&x, fs, DEFAULT_BAND_HZ).unwrap();
            assert!(
                (r.period_s / period - 1.0).abs() < 0.005,
                "{period}: {}",
                r.period_s
            );
            assert!(r.prominence > 100.0);
        }
    }

    #[test]
    fn too_short_or_empty_band_is_none() {
        assert!(ring_period(&[1.0; 10], 625e3, DEFAULT_BAND_HZ).is_none());
        assert!(ring_period(&[1.0; 1000], 625e3, (400e3, 500e3)).is_none());
    }
}
