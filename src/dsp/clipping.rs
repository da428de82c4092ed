//! Saturated or clipped channels. A converter driven past its range writes its extreme code
//! for every sample out of range, so a clipped channel's histogram has a spike at its maximum
//! (or minimum): far more samples at the extreme code than at each of the codes just inside
//! it. A signal that merely peaks there does the opposite: it dwells less at its top code than
//! just below (a rounded top spends time as sqrt(depth) below the peak), and a noisy quiet
//! channel's extremes are the Gaussian tail's few samples. So a side is taken as clipped when
//! at least [`MIN_CLIPPED`] samples sit at the extreme value and they outnumber
//! [`SPIKE_RATIO`] times the fullest of the next [`NEIGHBOURS`] levels inside it. Channels with
//! fewer than 8 distinct levels (constant, or a digital line) are not judged. A converter held
//! past its range holds its extreme code for consecutive samples: fewer than
//! [`MIN_SCATTERED`] samples at the extreme must include a run of three.

/// At least this many samples at the extreme.
pub const MIN_CLIPPED: usize = 3;
/// ... outnumbering this many times the fullest neighbouring level.
pub const SPIKE_RATIO: f64 = 2.0;
/// The levels just inside the extreme that are compared.
pub const NEIGHBOURS: usize = 4;
/// At least this many samples at the extreme count as clipped even when none are
/// consecutive (a transducer ringing past the range at every cycle).
pub const MIN_SCATTERED: usize = 8;

/// One clipped side of a channel.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Clip {
    /// The extreme value (the channel's unit, volts for raw records).
    pub level: f64,
    /// Samples at it.
    pub samples: usize,
    /// Index of the first of them.
    pub first_index: usize,
}

/// The clipping of one channel: its high and low sides.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Clipping {
    pub high: Option<Clip>,
    pub low: Option<Clip>,
}

impl Clipping {
    pub fn any(&self) -> bool {
        self.high.is_some() || self.low.is_some()
    }
    /// "clipped at +9.9997 (37 samples from index 2612)" for a side, both if both.
    pub fn describe(&self) -> String {
        let side = |c: &Clip| {
            format!(
                "{:+.5} on {} samples from index {}",
                c.level, c.samples, c.first_index
            )
        };
        match (&self.high, &self.low) {
            (Some(h), Some(l)) => format!("clipped at {} and at {}", side(h), side(l)),
            (Some(c), None) | (None, Some(c)) => format!("clipped at {}", side(c)),
            (None, None) => "not clipped".into(),
        }
    }
}

/// The extreme of `x` on one side (`high`: the maximum) with its count, and the counts of the
/// next [`NEIGHBOURS`] distinct levels inside it, in one pass.
fn side(x: &[f32], high: bool) -> Option<(f32, usize, usize, Vec<usize>)> {
    // the top NEIGHBOURS + 1 distinct levels (descending for high) with their counts
    let mut top: Vec<(f32, usize, usize)> = Vec::with_capacity(NEIGHBOURS + 2);
    let above = |a: f32, b: f32| if high { a > b } else { a < b };
    for (i, &v) in x.iter().enumerate() {
        if top.len() == NEIGHBOURS + 1 && above(top[NEIGHBOURS].0, v) {
            continue;
        }
        match top.iter().position(|t| !above(t.0, v)) {
            Some(k) if top[k].0 == v => top[k].1 += 1,
            Some(k) => {
                top.insert(k, (v, 1, i));
                top.truncate(NEIGHBOURS + 1);
            }
            None => top.push((v, 1, i)),
        }
    }
    let (level, count, first) = *top.first()?;
    Some((level, count, first, top[1..].iter().map(|t| t.1).collect()))
}

/// The longest run of consecutive samples equal to `level`.
fn longest_run(x: &[f32], level: f32) -> usize {
    let (mut best, mut cur) = (0, 0);
    for &v in x {
        if v == level {
            cur += 1;
            best = best.max(cur);
        } else {
            cur = 0;
        }
    }
    best
}

/// Count distinct values up to `limit` (stops early).
fn distinct_at_least(x: &[f32], limit: usize) -> bool {
    let mut seen: Vec<u32> = Vec::with_capacity(limit);
    for v in x {
        let b = v.to_bits();
        if !seen.contains(&b) {
            seen.push(b);
            if seen.len() >= limit {
                return true;
            }
        }
    }
    false
}

/// The clipping of channel samples `x` (module doc).
pub fn clipping(x: &[f32]) -> Clipping {
    if x.len() < 16 {
        return Clipping::default();
    }
    // the common case first, in two branch-free passes: fewer than MIN_CLIPPED samples at
    // either extreme is no clipping, whatever the levels inside
    // one pass: each extreme and how often it occurs (a new extreme is rare, so the
    // branches predict well)
    let (mut lo, mut hi, mut n_lo, mut n_hi) = (x[0], x[0], 0usize, 0usize);
    for &v in x {
        if v > hi {
            hi = v;
            n_hi = 1;
        } else if v == hi {
            n_hi += 1;
        }
        if v < lo {
            lo = v;
            n_lo = 1;
        } else if v == lo {
            n_lo += 1;
        }
    }
    if (n_lo < MIN_CLIPPED && n_hi < MIN_CLIPPED) || !distinct_at_least(x, 8) {
        return Clipping::default();
    }
    let judge = |high: bool| {
        let (level, count, first, inside) = side(x, high)?;
        let fullest = inside.iter().copied().max().unwrap_or(0);
        // a converter held past its range holds its extreme code for consecutive samples;
        // a few scattered samples at a noisy rounded extreme are chance (a clean twin shot
        // showed three, two of them adjacent): fewer than MIN_SCATTERED need a run of three
        let run = longest_run(x, level);
        let held = run >= 3 || count >= MIN_SCATTERED;
        (held && count >= MIN_CLIPPED && count as f64 >= SPIKE_RATIO * fullest as f64).then_some(
            Clip {
                level: level as f64,
                samples: count,
                first_index: first,
            },
        )
    };
    Clipping {
        high: if n_hi >= MIN_CLIPPED {
            judge(true)
        } else {
            None
        },
        low: if n_lo >= MIN_CLIPPED {
            judge(false)
        } else {
            None
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::twin::synthetic::SplitMix64;

    /// A 16-bit converter of +-10 V: the code of v, clipped.
    fn adc(v: f64) -> f32 {
        let lsb = 20.0 / 65536.0;
        ((v / lsb).round().clamp(-32768.0, 32767.0) * lsb) as f32
    }

    fn pulse(peak: f64, noise: f64, seed: u64) -> Vec<f32> {
        let mut rng = SplitMix64::new(seed);
        (0..20000)
            .map(|i| {
                let t = i as f64 / 625e3;
                let s = if t > 2e-3 {
                    peak * (1.0 - (t - 2e-3) / 20e-3) * (-(t - 2e-3) / 8e-3).exp()
                } else {
                    0.0
                };
                adc(s + noise * rng.normal())
            })
            .collect()
    }

    #[test]
    fn a_pulse_past_the_range_is_clipped_and_one_inside_it_is_not() {
        let lsb = 20.0 / 65536.0;
        for noise in [0.0, 2.0 * lsb, 0.01] {
            let c = clipping(&pulse(12.0, noise, 3));
            let h = c.high.expect("clipped");
            assert!((h.level - 32767.0 * lsb).abs() < 1e-6, "{}", h.level);
            assert!(h.samples > 100, "{}", h.samples);
            assert!(c.low.is_none(), "{c:?}");
            assert!(
                c.describe().contains("clipped at +9.99969"),
                "{}",
                c.describe()
            );
            // inside the range: a rounded top dwells less at its top code than just below
            let c = clipping(&pulse(8.0, noise, 4));
            assert!(!c.any(), "noise {noise}: {c:?}");
            // a slow, noiseless top, many samples per code
            let slow: Vec<f32> = (0..20000)
                .map(|i| adc(5.0 * (std::f64::consts::PI * i as f64 / 20000.0).sin()))
                .collect();
            assert!(!clipping(&slow).any());
        }
        // the negative side, and a noisy quiet channel
        let neg: Vec<f32> = pulse(12.0, 0.005, 5).iter().map(|v| -v).collect();
        let c = clipping(&neg);
        assert!(c.low.is_some() && c.high.is_none(), "{c:?}");
        let mut rng = SplitMix64::new(9);
        let quiet: Vec<f32> = (0..20000).map(|_| adc(0.01 * rng.normal())).collect();
        assert!(!clipping(&quiet).any());
        // constant and two-level channels are not judged
        assert!(!clipping(&[1.0; 100]).any());
        let digital: Vec<f32> = (0..100).map(|i| (i % 2) as f32).collect();
        assert!(!clipping(&digital).any());
    }
}
