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

use crate::record::stats::{survey, Survey};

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

/// The extreme of `x` on one side (`high`: the maximum) with its count and the index of its
/// first sample, the counts of the next [`NEIGHBOURS`] distinct levels inside it, and the
/// longest run of consecutive samples at the extreme.
struct Side {
    level: f32,
    count: usize,
    first: usize,
    inside: Vec<usize>,
    run: usize,
}

/// At most this many samples are gathered near an extreme before [`side_plain`] takes over.
const MAX_NEAR: usize = 1 << 14;

/// [`Side`] from the samples near the extreme: those within `band` of it, the band widened
/// until it holds [`NEIGHBOURS`] levels inside the extreme (or the whole range). The samples
/// outside the band cannot be among the extreme's neighbours, so this is exact; the
/// gathering pass is one compare a sample, rarely true.
fn side(x: &[f32], survey: &Survey, high: bool) -> Side {
    side_with(x, survey, high, MAX_NEAR)
}

/// [`side`], gathering at most `max_near` samples.
fn side_with(x: &[f32], survey: &Survey, high: bool, max_near: usize) -> Side {
    let stats = &survey.stats;
    let (extreme, range) = if high {
        (stats.max, stats.max - stats.min)
    } else {
        (stats.min, stats.max - stats.min)
    };
    let mut band = range / 4096.0;
    loop {
        let whole = band >= range;
        // the band's edge in f32, rounded outwards (the comparison is in f32)
        let edge = if high {
            (extreme - band) as f32
        } else {
            (extreme + band) as f32
        };
        let mut near: Vec<(usize, f32)> = Vec::new();
        let mut full = false;
        // only the blocks that reach the band
        let edge = if whole {
            if high {
                f32::NEG_INFINITY
            } else {
                f32::INFINITY
            }
        } else {
            edge
        };
        'gather: for (a, b) in survey.blocks_reaching(edge, high) {
            for (i, &v) in x[a..b].iter().enumerate() {
                let inside = if high { v >= edge } else { v <= edge };
                if inside {
                    if near.len() == max_near {
                        full = true;
                        break 'gather;
                    }
                    near.push((a + i, v));
                }
            }
        }
        if full {
            return side_plain(x, high);
        }
        let mut levels: Vec<f32> = near.iter().map(|p| p.1).collect();
        levels.sort_by(|a, b| if high { b.total_cmp(a) } else { a.total_cmp(b) });
        levels.dedup();
        if levels.len() > NEIGHBOURS || whole {
            levels.truncate(NEIGHBOURS + 1);
            let count = |l: f32| near.iter().filter(|p| p.1 == l).count();
            let at: Vec<usize> = near
                .iter()
                .filter(|p| p.1 == levels[0])
                .map(|p| p.0)
                .collect();
            let mut run = 0;
            let mut cur = 0;
            for (k, &i) in at.iter().enumerate() {
                cur = if k > 0 && at[k - 1] + 1 == i {
                    cur + 1
                } else {
                    1
                };
                run = run.max(cur);
            }
            return Side {
                level: levels[0],
                count: at.len(),
                first: at.first().copied().unwrap_or(0),
                inside: levels[1..].iter().map(|&l| count(l)).collect(),
                run,
            };
        }
        band *= 16.0;
    }
}

/// [`Side`] sample by sample: the top [`NEIGHBOURS`] + 1 distinct levels kept as the samples
/// go by (the reference [`side`] is held to, and its fall-back when many samples crowd the
/// extreme).
fn side_plain(x: &[f32], high: bool) -> Side {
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
    let (level, count, first) = top.first().copied().unwrap_or((0.0, 0, 0));
    Side {
        level,
        count,
        first,
        inside: top.iter().skip(1).map(|t| t.1).collect(),
        run: longest_run(x, level),
    }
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
    clipping_given(x, &survey(x))
}

/// [`clipping`] with the channel's survey already taken ([`survey`] of `x`).
pub fn clipping_given(x: &[f32], survey: &Survey) -> Clipping {
    let stats = &survey.stats;
    // the common case first: fewer than MIN_CLIPPED samples at either extreme is no
    // clipping, whatever the levels inside
    if x.len() < 16
        || (stats.n_min < MIN_CLIPPED && stats.n_max < MIN_CLIPPED)
        || !distinct_at_least(x, 8)
    {
        return Clipping::default();
    }
    let judge = |high: bool| {
        let s = side(x, survey, high);
        let fullest = s.inside.iter().copied().max().unwrap_or(0);
        // a converter held past its range holds its extreme code for consecutive samples;
        // a few scattered samples at a noisy rounded extreme are chance (a clean twin shot
        // showed three, two of them adjacent): fewer than MIN_SCATTERED need a run of three
        let held = s.run >= 3 || s.count >= MIN_SCATTERED;
        (held && s.count >= MIN_CLIPPED && s.count as f64 >= SPIKE_RATIO * fullest as f64)
            .then_some(Clip {
                level: s.level as f64,
                samples: s.count,
                first_index: s.first,
            })
    };
    Clipping {
        high: if stats.n_max >= MIN_CLIPPED {
            judge(true)
        } else {
            None
        },
        low: if stats.n_min >= MIN_CLIPPED {
            judge(false)
        } else {
            None
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::rng::SplitMix64;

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

    proptest::proptest! {
        /// The banded gathering finds what the sample-by-sample pass finds.
        #[test]
        fn the_band_agrees_with_the_plain_pass(
            codes in proptest::collection::vec(-300i32..300, 16..3000),
            clip in 0i32..300,
            crowd in proptest::bool::ANY,
        ) {
            let lsb = 20.0f32 / 65536.0;
            // clipped at +-clip codes (some runs at the extremes), or a crowd of samples
            // near the top that overflows the gathering and takes the fall-back
            let x: Vec<f32> = codes
                .iter()
                .enumerate()
                .map(|(i, &c)| {
                    let c = if crowd && i % 2 == 0 { 290 + c.rem_euclid(7) } else { c };
                    c.clamp(-clip - 1, clip + 1) as f32 * lsb
                })
                .collect();
            let st = survey(&x);
            for high in [true, false] {
                let max_near = if crowd { 50 } else { MAX_NEAR };
                let (a, b) = (side_with(&x, &st, high, max_near), side_plain(&x, high));
                proptest::prop_assert_eq!(
                    (a.level, a.count, a.first, &a.inside, a.run),
                    (b.level, b.count, b.first, &b.inside, b.run)
                );
            }
        }
    }
}
