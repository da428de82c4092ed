//! The pulses on a bar's gauge: the quiet level before them, where the incident pulse starts
//! and ends, and a wave carried from its gauge to the specimen's face.
//!
//! The quiet level and its noise come from the samples before the pulse (the first tenth of
//! the record, or less when the pulse starts inside it). A pulse's front is
//! [`crate::dsp::arrival::first_front`]'s; its *foot*, where the windows start, is the last
//! sample before the front within `max(3 sigma, 2%)` of the quiet level. The incident pulse
//! ends where it last stands above 10% of its peak before its reflection reaches the gauge
//! (`2 x / c0` after its foot), extended to where it falls within 2% of the quiet level.

use crate::dsp::arrival::{mean_std, THRESHOLD_SIGMAS};

/// A pulse found on a gauge channel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Pulse {
    /// The quiet level before it and its noise (strain).
    pub baseline: f64,
    pub noise: f64,
    /// +1 for a pulse that rises, -1 for one that falls.
    pub sign: f64,
    /// The first sample past the threshold.
    pub front: f64,
    /// Sample where the pulse leaves the quiet level.
    pub foot: usize,
    /// Largest excursion from the quiet level within the searched span.
    pub peak: f64,
}

/// The first pulse of `x` (the whole channel), searched in `[from, to)`: the first sample
/// beyond [`THRESHOLD_SIGMAS`] noise deviations or 5% of the largest excursion there (the
/// rule of [`crate::dsp::arrival`]; not its halfway crossing, which wants a sharp front: a
/// bar's pulse may rise over hundreds of microseconds behind a pulse shaper). None when
/// nothing stands out of the noise there, or the quiet part before it is under 16 samples.
pub fn first_pulse(x: &[f64], from: usize, to: usize) -> Option<Pulse> {
    let to = to.min(x.len());
    if from >= to {
        return None;
    }
    // the quiet part: the first tenth, or less when the pulse starts inside it (its samples
    // would raise the noise past the pulse itself)
    let n = x.len();
    for quiet in [n / 10, n / 20, n / 40, 64, 32, 16] {
        let quiet = quiet.clamp(16.min(n), n);
        let (b, sd) = mean_std(&x[..quiet]);
        let peak_any = x[from..to].iter().fold(0.0f64, |m, v| m.max((v - b).abs()));
        let thr = (THRESHOLD_SIGMAS * sd).max(0.05 * peak_any);
        if peak_any.is_nan() || peak_any <= thr {
            continue;
        }
        let Some(j) = x[from..to].iter().position(|v| (v - b).abs() > thr) else {
            continue;
        };
        let j = from + j;
        let sign = if x[j] >= b { 1.0 } else { -1.0 };
        let peak = x[from..to]
            .iter()
            .map(|v| sign * (v - b))
            .fold(0.0, f64::max);
        let near = (3.0 * sd).max(0.02 * peak);
        let mut foot = j;
        while foot > from && sign * (x[foot] - b) > near {
            foot -= 1;
        }
        if foot >= quiet && foot >= 16 {
            return Some(Pulse {
                baseline: b,
                noise: sd,
                sign,
                front: j as f64,
                foot,
                peak,
            });
        }
    }
    None
}

/// Where the pulse that starts at `p.foot` ends before `limit` (its reflection's arrival at
/// the gauge): the last sample above 10% of its peak, then on to within 2% of the quiet level.
/// The flag says the pulse still stood above 10% at `limit` (it overlaps its reflection).
pub fn pulse_end(x: &[f64], p: &Pulse, limit: usize) -> (usize, bool) {
    let limit = limit.min(x.len());
    let above = |j: usize| p.sign * (x[j] - p.baseline) > 0.1 * p.peak;
    let mut last = p.foot;
    for j in p.foot..limit {
        if above(j) {
            last = j;
        }
    }
    let overlaps = limit > 0 && last + 2 >= limit;
    let mut end = last;
    while end + 1 < limit && p.sign * (x[end] - p.baseline) > (0.02 * p.peak).max(3.0 * p.noise) {
        end += 1;
    }
    (end, overlaps)
}

/// `x` at fractional sample `s` by linear interpolation (0 outside the record: the waves are
/// read only where the record has them).
pub fn at(x: &[f64], s: f64) -> f64 {
    if x.is_empty() || s.is_nan() || s < 0.0 || s > (x.len() - 1) as f64 {
        return 0.0;
    }
    let i = s.floor() as usize;
    if i + 1 >= x.len() {
        return x[x.len() - 1];
    }
    let f = s - i as f64;
    x[i] + f * (x[i + 1] - x[i])
}

/// The lag (s, within `+-bound_s`, resolved below a sample by a parabola through the best
/// three) at which the pulse `b` best matches `a`, by the magnitude of their correlation over
/// the first `span` samples: `b(t + lag)` lines up with `a(t)`. `b_at(lag)` gives `b` on
/// `a`'s grid shifted by `lag`. Whole pulses, not their rises, are correlated: a reflected
/// wave that departs from the incident one's shape symmetrically (a flow stress clipping it,
/// a foam's plateau) keeps its centre, where the rises of the two need not line up at all
/// (a specimen that reflects only once it yields).
pub fn align(a: &[f64], b_at: impl Fn(f64) -> Vec<f64>, dt: f64, bound_s: f64, span: usize) -> f64 {
    let steps = (bound_s / dt).floor() as i64;
    if steps <= 0 {
        return 0.0;
    }
    let span = span.min(a.len());
    let score = |lag: f64| -> f64 {
        let bb = b_at(lag);
        a[..span]
            .iter()
            .zip(&bb)
            .map(|(x, y)| x * y)
            .sum::<f64>()
            .abs()
    };
    let scores: Vec<(i64, f64)> = (-steps..=steps)
        .map(|k| (k, score(k as f64 * dt)))
        .collect();
    let (kbest, sbest) =
        scores
            .iter()
            .copied()
            .fold((0, f64::NEG_INFINITY), |b, s| if s.1 > b.1 { s } else { b });
    if sbest.is_nan() || sbest <= 0.0 {
        return 0.0;
    }
    let idx = (kbest + steps) as usize;
    let frac = if idx > 0 && idx + 1 < scores.len() {
        let (l, c, r) = (scores[idx - 1].1, scores[idx].1, scores[idx + 1].1);
        let d = l - 2.0 * c + r;
        if d < 0.0 {
            (0.5 * (l - r) / d).clamp(-0.5, 0.5)
        } else {
            0.0
        }
    } else {
        0.0
    };
    (kbest as f64 + frac) * dt
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trapezoidal pulse on noise: its foot within a sample of where it starts, its end
    /// where it falls back, and no overlap when the limit is past it.
    #[test]
    fn a_trapezoid_is_found_whole() {
        let mut rng = crate::numerics::rng::SplitMix64::new(3);
        let x: Vec<f64> = (0..4000)
            .map(|j| {
                let t = j as f64;
                let p = if t < 1000.0 {
                    0.0
                } else if t < 1010.0 {
                    (t - 1000.0) / 10.0
                } else if t < 1200.0 {
                    1.0
                } else if t < 1210.0 {
                    1.0 - (t - 1200.0) / 10.0
                } else {
                    0.0
                };
                -1e-3 * p + 1e-6 * rng.normal() + 2e-4
            })
            .collect();
        let p = first_pulse(&x, 0, x.len()).unwrap();
        assert_eq!(p.sign, -1.0);
        assert!((p.baseline - 2e-4).abs() < 1e-6);
        assert!((999..=1001).contains(&p.foot), "{}", p.foot);
        let (end, overlaps) = pulse_end(&x, &p, 2000);
        assert!(!overlaps);
        assert!((1208..=1211).contains(&end), "{end}");
        let (_, overlaps) = pulse_end(&x, &p, 1100);
        assert!(overlaps);
        assert!((at(&x, 1005.5) - 0.5 * (x[1005] + x[1006])).abs() < 1e-15);
    }

    /// A copy of a pulse delayed by 2.3 samples is found 2.3 samples late, to a tenth.
    #[test]
    fn alignment_finds_a_delay() {
        let dt = 1.0;
        let f = |t: f64| (-((t - 80.0) / 15.0).powi(2)).exp();
        let a: Vec<f64> = (0..200).map(|j| f(j as f64)).collect();
        let lag = align(
            &a,
            |lag| (0..200).map(|j| -0.7 * f(j as f64 + lag - 2.3)).collect(),
            dt,
            6.0,
            120,
        );
        assert!((lag - 2.3).abs() < 0.1, "{lag}");
    }
}
