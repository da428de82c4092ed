//! The applied peak as the transducer reads it (docs/REDUCTION.md): under a short moving
//! average where the record resolves the transducer's ring, else past the ring by a
//! least-squares quadratic back to the front.

use crate::dsp::moving_average::moving_average;
use crate::numerics::linear::solve3;

/// The applied peak is read under a moving average this long (module doc).
pub const TRANSDUCER_SMOOTH_S: f64 = 4.8e-6;
/// The transducer's ring is taken out of the applied peak by the 4.8 us average when the
/// record has at least 2.5 samples a period of it (600 kHz for the Kulite's 240 kHz); below
/// that rate it aliases into a slow beat no short average removes, and the peak is read past
/// it ([`peak_past_the_ring`]).
pub const RING_RESOLVED_HZ: f64 = 2.5 * crate::instruments::TRANSDUCER_RESONANCE_HZ;

/// The applied peak of `seg` (P1 from the front's sample on; the halfway crossing
/// `front` samples in) at a rate that aliases the transducer's ring: the larger of the
/// decay's value at the front, extrapolated by a least-squares quadratic over the 150 us
/// after five decay times of the ring (1 / (zeta 2 pi f): 13 us for the Kulite), and the
/// largest sample after that (a pulse that rises after its front).
pub fn peak_past_the_ring(seg: &[f64], front: f64, fs: f64) -> f64 {
    let tau = 1.0
        / (crate::instruments::TRANSDUCER_DAMPING
            * std::f64::consts::TAU
            * crate::instruments::TRANSDUCER_RESONANCE_HZ);
    let lo = (front + 5.0 * tau * fs).ceil().max(0.0) as usize;
    let hi = (lo + (150e-6 * fs).round() as usize).min(seg.len());
    let later = seg
        .get(lo..)
        .unwrap_or(&[])
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    if hi < lo + 4 {
        return later.max(seg.iter().copied().fold(f64::NEG_INFINITY, f64::max));
    }
    // quadratic in t (samples from the front): normal equations, centred for conditioning
    let ts: Vec<f64> = (lo..hi).map(|i| i as f64 - front).collect();
    let tm = ts.iter().sum::<f64>() / ts.len() as f64;
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    for (t, &y) in ts.iter().zip(&seg[lo..hi]) {
        let u = t - tm;
        let b = [1.0, u, u * u];
        for i in 0..3 {
            r[i] += b[i] * y;
            for j in 0..3 {
                m[i][j] += b[i] * b[j];
            }
        }
    }
    let c = solve3(m, r);
    let at_front = c.map_or(f64::NEG_INFINITY, |c| {
        let u = -tm;
        c[0] + c[1] * u + c[2] * u * u
    });
    at_front.max(later)
}

/// The applied peak of `seg` (P1 over its positive phase, the front `front` samples in) at
/// the rate `fs`: the largest value under the [`TRANSDUCER_SMOOTH_S`] average where the
/// record resolves the transducer's ring, else read past the ring ([`peak_past_the_ring`]).
pub fn read_peak(seg: &[f64], front: f64, fs: f64) -> f64 {
    if fs >= RING_RESOLVED_HZ {
        let smooth_len = (TRANSDUCER_SMOOTH_S * fs).round().max(1.0);
        moving_average(seg, smooth_len)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max)
    } else {
        peak_past_the_ring(seg, front, fs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At 250 kHz a Friedlander decay with the Kulite's 240 kHz ring (aliased to a 10 kHz
    /// beat) reads its peak past the ring: within 0.2% of the closed form at the front,
    /// where the raw samples overshoot by ~20%.
    #[test]
    fn the_peak_past_an_aliased_ring() {
        let (fs, p, td) = (250e3, 1.2e6, 6e-3);
        let front = 0.37; // the halfway crossing, samples into the segment
        let zeta_w = crate::instruments::TRANSDUCER_DAMPING
            * std::f64::consts::TAU
            * crate::instruments::TRANSDUCER_RESONANCE_HZ;
        // the ring's crest on the first sample after the front
        let t1 = (1.0 - front) / fs;
        let seg: Vec<f64> = (0..3000)
            .map(|i| {
                let t = (i as f64 - front) / fs;
                if t < 0.0 {
                    return 0.0;
                }
                let decay = p * (1.0 - t / td) * (-t / td).exp();
                let ring = 0.25
                    * p
                    * (-zeta_w * t).exp()
                    * (std::f64::consts::TAU
                        * crate::instruments::TRANSDUCER_RESONANCE_HZ
                        * (t - t1))
                        .cos();
                decay + ring
            })
            .collect();
        let raw = seg.iter().copied().fold(f64::MIN, f64::max);
        assert!(raw / p - 1.0 > 0.1, "the raw samples overshoot: {raw}");
        let got = peak_past_the_ring(&seg, front, fs);
        assert!((got / p - 1.0).abs() < 2e-3, "{got} vs {p}");
    }
}
