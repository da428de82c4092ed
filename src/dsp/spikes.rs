//! Spikes: single-sample glitches (EMI from the diaphragm's rupture, a converter's missed
//! code) that no physical signal on these channels can make.
//!
//! With `d[i] = x[i] - (x[i-1] + x[i+1]) / 2` (the second difference), a lone sample of
//! height `h` gives `d = (-h/2, h, -h/2)` at `i-1, i, i+1` and noise elsewhere. A step (a
//! shock front) gives `(-h/2, h/2)`: two samples of one size and opposite sign; a transducer
//! ringing near the Nyquist rate gives large `d` on every sample around. So a sample is a
//! spike when `|d[i]|` exceeds [`SPIKE_SIGMAS`] times the second difference's quiet noise,
//! both neighbours have the opposite sign at between 30% and 70% of it, and the six samples
//! beyond them (two to four away) stay below [`SPIKE_ISOLATION`] of it. Found spikes are
//! replaced by the mean of their neighbours, which is what the sample would have read.

/// A spike's second difference exceeds the quiet noise's by this factor.
pub const SPIKE_SIGMAS: f64 = 30.0;
/// The samples two to four away stay below this fraction of a spike's second difference.
pub const SPIKE_ISOLATION: f64 = 0.15;

/// The spikes of `x` (indices, ascending), with `noise` the standard deviation of `x` in its
/// quiet part.
pub fn find<T: Copy + Into<f64>>(x: &[T], noise: f64) -> Vec<usize> {
    let n = x.len();
    if n < 9 || !(noise.is_finite()) {
        return Vec::new();
    }
    let v = |i: usize| -> f64 { x[i].into() };
    let d = |i: usize| v(i) - 0.5 * (v(i - 1) + v(i + 1));
    // white noise of deviation s gives a second difference of deviation s sqrt(3/2); a
    // quantised flat channel (noise 0) has no spikes to find below one level
    let thr = SPIKE_SIGMAS * noise.max(f64::MIN_POSITIVE) * 1.5f64.sqrt();
    let mut out = Vec::new();
    let mut i = 4;
    while i + 4 < n {
        let di = d(i);
        if di.abs() > thr {
            let (l, r) = (d(i - 1), d(i + 1));
            let half = |e: f64| e * di < 0.0 && (0.3..=0.7).contains(&(e.abs() / di.abs()));
            let isolated = [i - 4, i - 3, i - 2, i + 2, i + 3, i + 4]
                .iter()
                .all(|&j| d(j).abs() < SPIKE_ISOLATION * di.abs());
            if half(l) && half(r) && isolated {
                out.push(i);
                i += 5;
                continue;
            }
        }
        i += 1;
    }
    out
}

/// Replace each spike of `at` by the mean of its neighbours.
pub fn remove(x: &mut [f64], at: &[usize]) {
    for &i in at {
        if i > 0 && i + 1 < x.len() {
            x[i] = 0.5 * (x[i - 1] + x[i + 1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::quiet::tests::noise;

    #[test]
    fn lone_glitches_are_found_and_fronts_are_not() {
        let mut x = noise(5000, 1e-3, 7);
        // a front through a one-pole roll-off, ringing at 240 kHz sampled at 625 kHz
        for (i, v) in x.iter_mut().enumerate().skip(2000) {
            let t = (i - 2000) as f64;
            *v += 1.0 - (-t / 0.6).exp()
                + 0.3 * (-t / 6.0).exp() * (std::f64::consts::TAU * t * 240e3 / 625e3).sin();
        }
        // a plain step, too
        for v in &mut x[3500..] {
            *v += 0.5;
        }
        assert!(find(&x, 1e-3).is_empty(), "{:?}", find(&x, 1e-3));
        let clean = x.clone();
        x[1000] += 0.8;
        x[2600] -= 2.0;
        let s = find(&x, 1e-3);
        assert_eq!(s, vec![1000, 2600]);
        remove(&mut x, &s);
        assert!((x[1000] - clean[1000]).abs() < 5e-3);
        assert!((x[2600] - clean[2600]).abs() < 5e-3);
    }
}
