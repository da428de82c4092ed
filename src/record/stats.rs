//! A channel's summary in one pass: its extremes, how many samples sit at each, and its
//! mean. What `info` prints, what the clipping test starts from and what says a channel is
//! dead (two codes at most) all come from this one pass, so a conditioning reads each
//! channel's samples once for all three.
//!
//! The pass runs in [`LANES`] independent f32 lanes (the compiler turns them into SIMD
//! compares and selects; no branch depends on the data) and folds the lanes at the end.
//! The mean is summed in f64 lanes, so it differs from a sequential f64 sum by rounding only
//! (a relative 1e-15 on a million samples). NaN samples compare false everywhere: they are
//! neither extremes nor counted at one (the readers refuse non-finite samples anyway), but
//! they make the mean NaN.

/// Summary statistics of a channel, in its unit.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ChannelStats {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    /// Samples equal to the minimum / to the maximum.
    pub n_min: usize,
    pub n_max: usize,
    /// Samples summarised.
    pub n: usize,
}

impl ChannelStats {
    /// At most two distinct values (a dead or flat channel, a converter toggling one code).
    pub fn at_most_two_values(&self) -> bool {
        self.n > 0 && (self.min == self.max || self.n_min + self.n_max == self.n)
    }
}

/// Independent lanes of the pass: 32, so the running extremes are eight SSE registers and
/// no compare waits for the one before (8 or 16 lanes measured 4-8 times slower here).
pub const LANES: usize = 32;
/// Samples a block: the pass keeps each block's extremes ([`Survey::blocks`]), so a later
/// search for the samples near an extreme visits only the blocks that reach it.
pub const BLOCK: usize = 4096;

/// A channel's summary with its blocks' extremes.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    /// The summary (`mean` is NaN unless asked for).
    pub stats: ChannelStats,
    /// Each [`BLOCK`] of samples' least and greatest value, in order.
    pub blocks: Vec<[f32; 2]>,
}

impl Survey {
    /// The least and greatest value of `x[a..b]`, where `x` is the surveyed channel: from
    /// the blocks wholly inside the span, the partial blocks at its ends read again.
    /// `[inf, -inf]` for an empty span.
    pub fn range(&self, x: &[f32], a: usize, b: usize) -> [f32; 2] {
        let b = b.min(x.len());
        let mut r = [f32::INFINITY, f32::NEG_INFINITY];
        let mut take = |q: [f32; 2]| {
            r[0] = if q[0] < r[0] { q[0] } else { r[0] };
            r[1] = if q[1] > r[1] { q[1] } else { r[1] };
        };
        if a >= b {
            return r;
        }
        let (ka, kb) = (a.div_ceil(BLOCK), b / BLOCK);
        if ka >= kb {
            take(block_range(&x[a..b]));
            return r;
        }
        take(block_range(&x[a..ka * BLOCK]));
        for q in &self.blocks[ka..kb] {
            take(*q);
        }
        take(block_range(&x[kb * BLOCK..b]));
        r
    }

    /// The sample ranges of the blocks whose values reach `edge` or beyond (`high`: at or
    /// above it; else at or below).
    pub fn blocks_reaching(
        &self,
        edge: f32,
        high: bool,
    ) -> impl Iterator<Item = (usize, usize)> + '_ {
        let n = self.stats.n;
        self.blocks.iter().enumerate().filter_map(move |(k, b)| {
            let reach = if high { b[1] >= edge } else { b[0] <= edge };
            reach.then(|| (k * BLOCK, ((k + 1) * BLOCK).min(n)))
        })
    }
}

/// One block's least and greatest value, in lanes (NaN skipped: it compares false): two
/// passes over the block, the second from the L1 cache, so each keeps its [`LANES`] running
/// extremes in registers (both at once spill on SSE2's sixteen registers).
#[inline]
fn block_range(x: &[f32]) -> [f32; 2] {
    [extreme(x, false), extreme(x, true)]
}

/// The greatest (`high`) or least value of `x` in [`LANES`] lanes; infinite when empty.
#[inline]
fn extreme(x: &[f32], high: bool) -> f32 {
    let start = if high {
        f32::NEG_INFINITY
    } else {
        f32::INFINITY
    };
    let mut m = [start; LANES];
    let mut chunks = x.chunks_exact(LANES);
    if high {
        for c in &mut chunks {
            for k in 0..LANES {
                m[k] = if c[k] > m[k] { c[k] } else { m[k] };
            }
        }
    } else {
        for c in &mut chunks {
            for k in 0..LANES {
                m[k] = if c[k] < m[k] { c[k] } else { m[k] };
            }
        }
    }
    let better = |a: f32, b: f32| if high { a > b } else { a < b };
    chunks
        .remainder()
        .iter()
        .chain(&m)
        .fold(start, |e, &v| if better(v, e) { v } else { e })
}

/// The sum of a block in f64 lanes.
#[inline]
fn block_sum(x: &[f32]) -> f64 {
    let mut s = [0.0f64; LANES];
    let mut chunks = x.chunks_exact(LANES);
    for c in &mut chunks {
        for k in 0..LANES {
            s[k] += f64::from(c[k]);
        }
    }
    s.iter().sum::<f64>()
        + chunks
            .remainder()
            .iter()
            .map(|&v| f64::from(v))
            .sum::<f64>()
}

/// How many samples of a block equal `level`, in lanes.
#[inline]
fn count_in(x: &[f32], level: f32) -> usize {
    let mut n = [0u32; LANES];
    let mut chunks = x.chunks_exact(LANES);
    for c in &mut chunks {
        for k in 0..LANES {
            n[k] += u32::from(c[k] == level);
        }
    }
    let rest = chunks.remainder().iter().filter(|&&v| v == level).count();
    n.iter().map(|&c| c as usize).sum::<usize>() + rest
}

/// A survey taken block by block, so a caller can read each block for other work while it
/// is in the cache (`dsp::condition` screens it for spikes and converts it in the same
/// sweep): [`Surveyor::take`] every [`BLOCK`] of the channel in order, then
/// [`Surveyor::finish`].
pub struct Surveyor {
    blocks: Vec<[f32; 2]>,
    sum: f64,
    with_sum: bool,
}

impl Surveyor {
    /// A survey of `n` samples; the mean is summed when `with_sum`.
    pub fn new(n: usize, with_sum: bool) -> Surveyor {
        Surveyor {
            blocks: Vec::with_capacity(n.div_ceil(BLOCK)),
            sum: 0.0,
            with_sum,
        }
    }

    /// The next block (all but the last exactly [`BLOCK`] samples).
    #[inline]
    pub fn take(&mut self, block: &[f32]) {
        self.blocks.push(block_range(block));
        if self.with_sum {
            self.sum += block_sum(block);
        }
    }

    /// The survey of `x`, the samples taken: the samples at the extremes counted in the
    /// blocks that reach them only.
    pub fn finish(self, x: &[f32]) -> Survey {
        let blocks = self.blocks;
        if x.is_empty() {
            return Survey {
                stats: ChannelStats::default(),
                blocks,
            };
        }
        let lo = blocks
            .iter()
            .fold(f32::INFINITY, |m, r| if r[0] < m { r[0] } else { m });
        let hi = blocks
            .iter()
            .fold(f32::NEG_INFINITY, |m, r| if r[1] > m { r[1] } else { m });
        let count = |level: f32, side: usize| -> usize {
            blocks
                .iter()
                .enumerate()
                .filter(|(_, r)| r[side] == level)
                .map(|(k, _)| count_in(&x[k * BLOCK..((k + 1) * BLOCK).min(x.len())], level))
                .sum()
        };
        let (n_min, n_max) = (count(lo, 0), count(hi, 1));
        Survey {
            stats: ChannelStats {
                min: f64::from(lo),
                max: f64::from(hi),
                mean: if self.with_sum {
                    self.sum / x.len() as f64
                } else {
                    f64::NAN
                },
                n_min,
                n_max,
                n: x.len(),
            },
            blocks,
        }
    }
}

fn pass(x: &[f32], with_sum: bool) -> Survey {
    let mut s = Surveyor::new(x.len(), with_sum);
    for b in x.chunks(BLOCK) {
        s.take(b);
    }
    s.finish(x)
}

/// The one-pass summary of `x` (module doc); zeros when empty.
pub fn summarize(x: &[f32]) -> ChannelStats {
    if x.is_empty() {
        return ChannelStats::default();
    }
    pass(x, true).stats
}

/// [`survey`] with the mean summed in the same pass (what `info` prints, with its clipping
/// test read from the same survey). Zeros when empty.
pub fn survey_with_mean(x: &[f32]) -> Survey {
    pass(x, true)
}

/// The extremes of `x` and its blocks' extremes, without the mean (its `mean` is NaN); what
/// the clipping and dead tests read. Zeros when empty.
pub fn survey(x: &[f32]) -> Survey {
    if x.is_empty() {
        return Survey {
            stats: ChannelStats::default(),
            blocks: Vec::new(),
        };
    }
    pass(x, false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The same figures sample by sample, in f64 (the reference).
    fn plain(x: &[f32]) -> (f64, f64, f64, usize, usize) {
        let min = x.iter().fold(f64::INFINITY, |m, &v| m.min(v as f64));
        let max = x.iter().fold(f64::NEG_INFINITY, |m, &v| m.max(v as f64));
        let mean = x.iter().map(|&v| v as f64).sum::<f64>() / x.len() as f64;
        let n_min = x.iter().filter(|&&v| v as f64 == min).count();
        let n_max = x.iter().filter(|&&v| v as f64 == max).count();
        (min, max, mean, n_min, n_max)
    }

    proptest! {
        #[test]
        fn lanes_agree_with_the_plain_pass(
            x in proptest::collection::vec(-40i16..40, 1..300),
            scale in 1e-4f32..10.0,
        ) {
            // few distinct codes, so the extremes repeat across lanes
            let x: Vec<f32> = x.iter().map(|&c| c as f32 * scale).collect();
            let s = summarize(&x);
            let (min, max, mean, n_min, n_max) = plain(&x);
            prop_assert_eq!((s.min, s.max, s.n_min, s.n_max, s.n), (min, max, n_min, n_max, x.len()));
            prop_assert!((s.mean - mean).abs() <= 1e-12 * (1.0 + mean.abs()));
            let v = survey(&x);
            prop_assert_eq!((v.stats.min, v.stats.max, v.stats.n_min, v.stats.n_max), (min, max, n_min, n_max));
        }
    }

    #[test]
    fn blocks_hold_their_extremes() {
        let x: Vec<f32> = (0..3 * BLOCK + 5)
            .map(|i| ((i * 7919) % 1000) as f32)
            .collect();
        let v = survey(&x);
        assert_eq!(v.blocks.len(), 4);
        for (k, b) in v.blocks.iter().enumerate() {
            let part = &x[k * BLOCK..((k + 1) * BLOCK).min(x.len())];
            let lo = part.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = part.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(*b, [lo, hi]);
        }
        // the blocks reaching the last block's greatest value, by their samples
        let edge = v.blocks[3][1];
        let reach: Vec<_> = v.blocks_reaching(edge, true).collect();
        let want: Vec<_> = (0..4)
            .map(|k| (k * BLOCK, ((k + 1) * BLOCK).min(x.len())))
            .filter(|&(a, b)| x[a..b].iter().any(|&s| s >= edge))
            .collect();
        assert_eq!(reach, want);
        assert_eq!(reach.last(), Some(&(3 * BLOCK, 3 * BLOCK + 5)));
        assert!(v.stats.mean.is_nan());
        // any span's range from the blocks, against the samples
        for (a, b) in [
            (0, x.len()),
            (5, 9),
            (100, 2 * BLOCK + 7),
            (BLOCK, 3 * BLOCK),
            (17, 17),
        ] {
            let part = &x[a..b];
            let lo = part.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = part.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            assert_eq!(v.range(&x, a, b), [lo, hi], "{a}..{b}");
        }
    }

    #[test]
    fn two_values_and_nan() {
        let toggle: Vec<f32> = (0..101).map(|i| (i % 2) as f32 * 3e-4).collect();
        assert!(summarize(&toggle).at_most_two_values());
        assert!(summarize(&[1.5; 9]).at_most_two_values());
        assert!(!summarize(&[0.0, 1.0, 2.0]).at_most_two_values());
        assert!(!summarize(&[]).at_most_two_values());
        let s = summarize(&[1.0, f32::NAN, -2.0, 1.0]);
        assert_eq!((s.min, s.max, s.n_min, s.n_max), (-2.0, 1.0, 1, 2));
        assert!(s.mean.is_nan());
    }
}
