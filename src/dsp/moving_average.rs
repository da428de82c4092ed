//! The centred moving average over the rod's ring period (seed Sec 5.3.2-5.3.3): the low-pass
//! that separates the applied stress from the oscillations of the waves bouncing in the
//! short rod. A boxcar one ring period long has zeros at the ring frequency and all its
//! harmonics, so it removes the ringing whatever its phase.
//!
//! The window is the continuous boxcar of length `L` samples (L may be fractional: a ring
//! period of 64.3 us at 625 kHz is 40.19 samples) centred on each sample: sample `i + k`
//! weighs the overlap of `[k - 1/2, k + 1/2]` with `[-L/2, L/2]`, divided by `L`. So an odd
//! integer L is a plain boxcar, an even one has half weights at both ends, and the filter is
//! symmetric: it adds no delay.
//!
//! Ends: where the full window does not fit, it shrinks symmetrically to the largest boxcar
//! of whole samples that does (down to the sample itself at the first and last sample).
//! Shrinking keeps the filter centred and unbiased (a linear trend passes unchanged), where
//! zero padding would pull the ends toward zero and one-sided windows would shift them.
//!
//! Cost: O(n) by a running sum in f64, re-summed exactly at the start of every block of
//! [`BLOCK`] outputs (so rounding cannot drift), blocks in parallel.

/// The longest window a user may give (100 ms). The rod's ring period is ~64 us and the
/// longest loading a shock tube gives is a few tens of ms: a window of 100 ms or more spans
/// the whole shot and writes a flattened record, never what anyone asked for.
pub const MAX_WINDOW_S: f64 = 0.1;

use rayon::prelude::*;

/// Outputs per block: the running sum restarts from an exact sum at each block.
pub const BLOCK: usize = 1 << 14;

/// Geometry of the window: `m` whole samples each side of the centre, edge weight `e` on the
/// samples at distance `m + 1`, total weight `len`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub len: f64,
    pub m: usize,
    pub e: f64,
}

impl Window {
    /// A window `len` samples long (`len >= 1`).
    pub fn new(len: f64) -> Window {
        let len = len.max(1.0);
        let a = len / 2.0;
        let m = (a - 0.5).floor().max(0.0) as usize;
        let e = (a - (m as f64 + 0.5)).clamp(0.0, 1.0);
        Window { len, m, e }
    }
    /// Samples the full window reaches on each side of its centre.
    pub fn reach(&self) -> usize {
        self.m + usize::from(self.e > 0.0)
    }
}

/// Centred moving average of `x` over `len` samples, into `out` (same length as `x`).
pub fn moving_average_into<T>(x: &[T], len: f64, out: &mut [f64])
where
    T: Copy + Into<f64> + Sync,
{
    assert_eq!(x.len(), out.len(), "moving_average_into: output length");
    let n = x.len();
    if n == 0 {
        return;
    }
    let w = Window::new(len);
    let r = w.reach();
    let inv = 1.0 / w.len;
    let (m, e) = (w.m, w.e);
    let edge = |i: usize| -> f64 {
        // near an end: the largest symmetric whole-sample boxcar that fits
        let h = i.min(n - 1 - i).min(m);
        x[i - h..=i + h].iter().map(|&v| v.into()).sum::<f64>() / (2 * h + 1) as f64
    };
    out.par_chunks_mut(BLOCK)
        .enumerate()
        .for_each(|(b, chunk)| {
            let start = b * BLOCK;
            let end = start + chunk.len();
            // interior: where the whole window fits
            let lo = start.max(r).min(end);
            let hi = end.min(n.saturating_sub(r)).max(lo);
            for i in (start..lo).chain(hi..end) {
                chunk[i - start] = edge(i);
            }
            if lo == hi {
                return;
            }
            // running sum of x[i-m ..= i+m], exact at the block's first interior sample
            let mut sum: f64 = x[lo - m..=lo + m].iter().map(|&v| v.into()).sum();
            let out = &mut chunk[lo - start..hi - start];
            if e > 0.0 {
                out[0] = (sum + e * (x[lo - m - 1].into() + x[lo + m + 1].into())) * inv;
                for (j, y) in out.iter_mut().enumerate().skip(1) {
                    let i = lo + j;
                    let (old, new) = (x[i - m - 1].into(), x[i + m].into());
                    sum += new - old;
                    *y = (sum + e * (old + x[i + m + 1].into())) * inv;
                }
            } else {
                out[0] = sum * inv;
                for (j, y) in out.iter_mut().enumerate().skip(1) {
                    let i = lo + j;
                    sum += x[i + m].into() - x[i - m - 1].into();
                    *y = sum * inv;
                }
            }
        });
}

/// Centred moving average of `x` over `len` samples.
pub fn moving_average<T>(x: &[T], len: f64) -> Vec<f64>
where
    T: Copy + Into<f64> + Sync,
{
    let mut out = vec![0.0; x.len()];
    moving_average_into(x, len, &mut out);
    out
}

/// The same filter by its definition, one window at a time: O(n L). For tests and as the
/// naive reference of the benchmark.
pub fn moving_average_naive(x: &[f64], len: f64) -> Vec<f64> {
    let n = x.len();
    let w = Window::new(len);
    let r = w.reach();
    (0..n)
        .map(|i| {
            if i >= r && i + r < n {
                let mut s = 0.0;
                for k in -(w.m as i64)..=(w.m as i64) {
                    s += x[(i as i64 + k) as usize];
                }
                if w.e > 0.0 {
                    s += w.e * (x[i - w.m - 1] + x[i + w.m + 1]);
                }
                s / w.len
            } else {
                let h = i.min(n - 1 - i).min(w.m);
                x[i - h..=i + h].iter().sum::<f64>() / (2 * h + 1) as f64
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::rng::SplitMix64;

    #[test]
    fn window_geometry() {
        assert_eq!(
            Window::new(41.0),
            Window {
                len: 41.0,
                m: 20,
                e: 0.0
            }
        );
        assert_eq!(
            Window::new(40.0),
            Window {
                len: 40.0,
                m: 19,
                e: 0.5
            }
        );
        let w = Window::new(40.19);
        assert_eq!(w.m, 19);
        assert!((w.e - 0.595).abs() < 1e-12);
        assert!(((2 * w.m + 1) as f64 + 2.0 * w.e - 40.19).abs() < 1e-12);
        assert_eq!(
            Window::new(1.0),
            Window {
                len: 1.0,
                m: 0,
                e: 0.0
            }
        );
    }

    #[test]
    fn equals_the_naive_windowed_sum() {
        let mut rng = SplitMix64::new(3);
        for &n in &[1usize, 2, 7, 100, 5000, 3 * BLOCK + 17] {
            let x: Vec<f64> = (0..n).map(|_| rng.normal() * 3.0 + 1.0).collect();
            for &len in &[1.0, 2.0, 3.0, 40.0, 41.0, 40.19, 63.7, 200.0] {
                let fast = moving_average(&x, len);
                let slow = moving_average_naive(&x, len);
                for i in 0..n {
                    assert!(
                        (fast[i] - slow[i]).abs() <= 1e-12 * (1.0 + slow[i].abs()),
                        "n {n} len {len} i {i}: {} vs {}",
                        fast[i],
                        slow[i]
                    );
                }
            }
        }
    }

    #[test]
    fn a_symmetric_pulse_stays_centred_and_keeps_its_area() {
        let n = 2001;
        let c = 1000.0;
        let x: Vec<f64> = (0..n)
            .map(|i| (-((i as f64 - c) / 30.0).powi(2)).exp())
            .collect();
        for &len in &[40.0, 41.0, 40.19] {
            let y = moving_average(&x, len);
            let area: f64 = y.iter().sum();
            let centroid: f64 = y.iter().enumerate().map(|(i, v)| i as f64 * v).sum::<f64>() / area;
            assert!(
                (centroid - c).abs() < 1e-9,
                "len {len}: centroid {centroid}"
            );
            assert!((area - x.iter().sum::<f64>()).abs() < 1e-9);
            for k in 1..200 {
                assert!((y[1000 - k] - y[1000 + k]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn removes_a_ring_of_its_own_period_and_passes_trends() {
        // a ring of period exactly L samples averages to zero over the window
        let len = 40.19;
        let n = 4000;
        let x: Vec<f64> = (0..n)
            .map(|i| 2.0 + 0.001 * i as f64 + (std::f64::consts::TAU * i as f64 / len).sin())
            .collect();
        let y = moving_average(&x, len);
        for (i, v) in y.iter().enumerate().take(n - 100).skip(100) {
            let trend = 2.0 + 0.001 * i as f64;
            // the fractional end weights make the boxcar only nearly exact: residue < 1%
            assert!((v - trend).abs() < 0.01, "i {i}: {v}");
        }
        // a linear trend passes unchanged everywhere, ends included
        let t: Vec<f64> = (0..500).map(|i| 3.0 - 0.25 * i as f64).collect();
        for (a, b) in moving_average(&t, 41.0).iter().zip(&t) {
            assert!((a - b).abs() < 1e-10);
        }
        // an exact integer period is removed to round-off
        let x: Vec<f64> = (0..4000)
            .map(|i| (std::f64::consts::TAU * i as f64 / 40.0).cos())
            .collect();
        let y = moving_average(&x, 40.0);
        assert!(y[100..3900].iter().all(|v| v.abs() < 1e-12));
    }
}
