//! The rod's gauges: their mean (what the seed records, Sec 5.2.2: "the average of the four
//! strain gages was recorded" to reduce bending, misalignment and unsymmetric loading) and a
//! bending indicator from their spread.
//!
//! With four gauges 90 degrees apart, axial strain is their mean and bending about the two
//! axes is `(g1 - g3)/2` and `(g2 - g4)/2`; the indicator is the peak of the bending
//! amplitude `sqrt(b1^2 + b2^2)` over the peak of the mean, both taken on ring-filtered
//! signals over the loading window. With other counts, half the range between gauges stands
//! in for the bending amplitude. Above [`BENDING_FLAG`] the shot is flagged: the lab's
//! experience is that a well-seated specimen keeps it to a few percent.

/// Bending over axial peak above which a shot is flagged.
pub const BENDING_FLAG: f64 = 0.10;

/// Sample-wise mean of the gauges, each given as raw samples and the baseline to remove:
/// one pass over each block of samples (f64 arithmetic), gauge by gauge so the inner loop
/// is a plain sum the compiler vectorises, blocks in parallel. The sum runs in the gauges'
/// order, so the result does not depend on the blocking.
pub fn mean<T: Copy + Into<f64> + Sync>(gauges: &[(&[T], f64)]) -> Vec<f64> {
    use rayon::prelude::*;
    let n = gauges.first().map_or(0, |g| g.0.len());
    let inv = 1.0 / gauges.len() as f64;
    let base: f64 = gauges.iter().map(|g| g.1).sum();
    let mut m = vec![0.0f64; n];
    m.par_chunks_mut(1 << 15).enumerate().for_each(|(ci, out)| {
        let (off, len) = (ci << 15, out.len());
        for (s, _) in gauges {
            for (o, &v) in out.iter_mut().zip(&s[off..off + len]) {
                *o += v.into();
            }
        }
        for o in out.iter_mut() {
            *o = (*o - base) * inv;
        }
    });
    m
}

/// A gauge as the mean takes it: its raw samples, the level to remove (`base + slope i`)
/// and its sign (+1, or -1 for a gauge wired inverted).
#[derive(Debug, Clone, Copy)]
pub struct GaugeSource<'a> {
    pub samples: &'a [f32],
    pub base: f64,
    pub slope: f64,
    pub sign: f64,
}

impl GaugeSource<'_> {
    /// Its values over `[a, b)`, level removed and sign applied.
    pub fn values(&self, a: usize, b: usize) -> Vec<f64> {
        self.samples[a..b]
            .iter()
            .enumerate()
            .map(|(k, &v)| self.sign * (v as f64 - self.base - self.slope * (a + k) as f64))
            .collect()
    }
}

/// [`mean`] of gauges with their levels and signs ([`GaugeSource`]): the same pass, the
/// same bits as [`mean`] when every sign is +1 and no slope is removed.
pub fn signed_mean(gauges: &[GaugeSource]) -> Vec<f64> {
    use rayon::prelude::*;
    if gauges.iter().all(|g| g.sign == 1.0 && g.slope == 0.0) {
        let plain: Vec<(&[f32], f64)> = gauges.iter().map(|g| (g.samples, g.base)).collect();
        return mean(&plain);
    }
    let n = gauges.first().map_or(0, |g| g.samples.len());
    let inv = 1.0 / gauges.len() as f64;
    let base: f64 = gauges.iter().map(|g| g.sign * g.base).sum();
    let slope: f64 = gauges.iter().map(|g| g.sign * g.slope).sum();
    let mut m = vec![0.0f64; n];
    m.par_chunks_mut(1 << 15).enumerate().for_each(|(ci, out)| {
        let (off, len) = (ci << 15, out.len());
        for g in gauges {
            let s = g.sign;
            for (o, &v) in out.iter_mut().zip(&g.samples[off..off + len]) {
                *o += s * v as f64;
            }
        }
        for (k, o) in out.iter_mut().enumerate() {
            *o = (*o - base - slope * (off + k) as f64) * inv;
        }
    });
    m
}

/// The bending components, to be filtered before taking the amplitude: `(g1 - g3)/2` and
/// `(g2 - g4)/2` for four gauges 90 degrees apart; otherwise half the range between gauges
/// and zero.
pub fn bending_components(gauges: &[&[f64]]) -> (Vec<f64>, Vec<f64>) {
    let n = gauges.first().map_or(0, |g| g.len());
    (0..n)
        .map(|i| {
            if gauges.len() == 4 {
                (
                    0.5 * (gauges[0][i] - gauges[2][i]),
                    0.5 * (gauges[1][i] - gauges[3][i]),
                )
            } else {
                let (lo, hi) = gauges
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), g| {
                        (l.min(g[i]), h.max(g[i]))
                    });
                (0.5 * (hi - lo), 0.0)
            }
        })
        .unzip()
}

/// Bending amplitude at each sample (see the module doc).
pub fn bending(gauges: &[&[f64]]) -> Vec<f64> {
    let (b1, b2) = bending_components(gauges);
    b1.iter()
        .zip(&b2)
        .map(|(a, b)| (a * a + b * b).sqrt())
        .collect()
}

/// Peak bending over peak |mean| within `[lo, hi)`.
pub fn bending_ratio(mean: &[f64], bending: &[f64], lo: usize, hi: usize) -> f64 {
    let hi = hi.min(mean.len());
    if lo >= hi {
        return 0.0;
    }
    let peak = mean[lo..hi].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let bend = bending[lo..hi].iter().fold(0.0f64, |m, v| m.max(*v));
    if peak > 0.0 {
        bend / peak
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bending_cancels_in_the_mean_and_shows_in_the_indicator() {
        // axial a(t), bending amplitude 0.2 a about an axis at 30 degrees
        let n = 100;
        let a: Vec<f64> = (0..n).map(|i| i as f64 / 10.0).collect();
        let phi = 30f64.to_radians();
        let g: Vec<Vec<f64>> = (0..4)
            .map(|k| {
                let th = k as f64 * std::f64::consts::FRAC_PI_2;
                a.iter()
                    .map(|v| v * (1.0 + 0.2 * (th - phi).cos()))
                    .collect()
            })
            .collect();
        let refs: Vec<&[f64]> = g.iter().map(|v| v.as_slice()).collect();
        let with_base: Vec<(&[f64], f64)> = refs.iter().map(|r| (*r, 0.0)).collect();
        let m = mean(&with_base);
        for (x, y) in m.iter().zip(&a) {
            assert!((x - y).abs() < 1e-12);
        }
        let b = bending(&refs);
        assert!((bending_ratio(&m, &b, 0, n) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn the_signed_mean_flips_and_detrends() {
        // gauge 2 inverted and drifting: its sign and line removed, the mean is the load
        let a: Vec<f32> = (0..100).map(|i| i as f32 / 10.0).collect();
        let inv: Vec<f32> = (0..100)
            .map(|i| -(i as f32) / 10.0 + 0.5 + 0.01 * i as f32)
            .collect();
        let g = [
            GaugeSource {
                samples: &a,
                base: 0.0,
                slope: 0.0,
                sign: 1.0,
            },
            GaugeSource {
                samples: &inv,
                base: 0.5,
                slope: 0.01,
                sign: -1.0,
            },
        ];
        let m = signed_mean(&g);
        for (i, v) in m.iter().enumerate() {
            assert!((v - i as f64 / 10.0).abs() < 1e-5, "{i}: {v}");
        }
    }
}
