//! A model's answer with the spread its parameters imply (issue 52): a seeded ensemble of
//! parameter draws, sized by its own convergence, each answer's band and a ranking of the
//! parameters by how much of its spread each explains.
//!
//! The parameters are given as standard-normal deviates `z` (the caller maps them to its
//! parameters: a material's `nominal (1 + u_rel z)`, [`crate::physics::material::Spread`]).
//! Draw `i` is a function of the seed and `i` alone ([`deviates`]), so an ensemble gives
//! the same answer whether its draws are evaluated in one loop, on every core or on a
//! cluster, in any order; a draw the caller rejects (a density below zero, a strain past
//! one) is replaced by the next deviates of the same draw's stream.
//!
//! **The band** of an answer is the central 95% of its draws (the 2.5% and 97.5% order
//! statistics, linearly interpolated), the same coverage as the reduction's k = 2. Where an
//! answer is a threshold (a critical length that drops to zero below the plateau) its band
//! is skewed, which a mean +- 2 sd would hide.
//!
//! **The size** is its own convergence: from `min_draws`, the ensemble doubles until both
//! ends of every answer's band move by at most `band_tolerance` of the band's width (10% by
//! default: the band known to a tenth of itself) from the half ensemble to the whole, or
//! `max_draws` is reached (then `converged` is false and says so). The ends of a 95% band of
//! N draws scatter by about 0.68/sqrt(N) of its width (the order statistic's standard error
//! for a normal answer), so the test stops near N = 128-512; 128 at least, so that the ranking
//! tells a parameter that matters (|r| > 3 / sqrt(N)) from one that does not.
//!
//! **The ranking**: each parameter's share of the answer's variance is its squared
//! correlation with the answer over the draws, normalised over the parameters (the
//! standardised regression coefficients of independent inputs); a first-order measure,
//! which `linear` (the shares' sum before normalising, near 1 for an answer linear in its
//! parameters) qualifies.

use crate::numerics::rng::SplitMix64;

/// One draw: its deviates and its answers.
pub type Draw = (Vec<f64>, Vec<Option<f64>>);

/// How an ensemble is sized and seeded.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Settings {
    pub seed: u64,
    /// The first ensemble's size (at least 16; 128 by default).
    pub min_draws: usize,
    /// The most draws it grows to.
    pub max_draws: usize,
    /// How far (in the band's width) the band's ends may move from half the ensemble to
    /// the whole for it to count as converged.
    pub band_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            seed: 52,
            min_draws: 128,
            max_draws: 4096,
            band_tolerance: 0.1,
        }
    }
}

/// One parameter's part in an answer's spread.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sensitivity {
    pub parameter: String,
    /// Its share of the answer's variance (the shares sum to 1).
    pub share: f64,
    /// Its correlation with the answer over the draws (the sign says which way it moves it).
    pub correlation: f64,
    /// Whether the correlation stands out of the draws' own scatter: |r| > 3 / sqrt(N) (a
    /// parameter that does not enter the answer scatters by 1 / sqrt(N)).
    pub significant: bool,
}

/// An answer's spread over the ensemble.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Band {
    /// The answer at the nominal parameters.
    pub nominal: f64,
    pub mean: f64,
    pub sd: f64,
    /// The central 95% of the draws: [2.5%, 97.5%].
    pub band: [f64; 2],
    /// The draws it rests on (those that gave an answer).
    pub draws: usize,
    /// Draws that gave no answer (a critical length not found in the search's range).
    pub missing: usize,
    /// Whether the band settled within the tolerance before `max_draws`.
    pub converged: bool,
    /// The band's largest move from half the ensemble to the whole, in its width.
    pub band_change: f64,
    /// The parameters, the one that moves the answer most first.
    pub ranking: Vec<Sensitivity>,
    /// The sum of the squared correlations before they were normalised: near 1 where the
    /// answer is linear in its parameters, lower where the ranking is only first order.
    pub linear: f64,
}

impl Band {
    /// The band of `k` times the answer (`k > 0`): an answer carried to another of the same
    /// spread in ratio (a coarse model's band to its refined value, a model's own answer to
    /// the figure read from its filtered history). The ranking is unchanged.
    pub fn scaled(mut self, k: f64) -> Band {
        self.nominal *= k;
        self.mean *= k;
        self.sd *= k.abs();
        self.band = [self.band[0] * k, self.band[1] * k];
        self
    }
}

/// The deviates of draw `i`: `n` standard normals from the draw's own stream, redrawn
/// (from the same stream) while `accept` refuses them, at most 1000 times (None then).
pub fn deviates(
    seed: u64,
    i: usize,
    n: usize,
    accept: impl Fn(&[f64]) -> bool,
) -> Option<Vec<f64>> {
    let mut rng = SplitMix64::new(
        seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (i as u64).wrapping_mul(0xD1B5_4A32_D192_ED03),
    );
    for _ in 0..1000 {
        let z: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        if accept(&z) {
            return Some(z);
        }
    }
    None
}

/// The p-quantile of sorted values, linearly interpolated between order statistics.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let x = p * (sorted.len() - 1) as f64;
    let k = x.floor() as usize;
    let f = x - k as f64;
    match sorted.get(k + 1) {
        Some(next) => sorted[k] + f * (next - sorted[k]),
        None => sorted[k],
    }
}

fn band_of(values: &[f64]) -> Option<[f64; 2]> {
    if values.len() < 2 {
        return None;
    }
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    Some([quantile(&s, 0.025), quantile(&s, 0.975)])
}

/// An ensemble in progress: the draws made so far and what each answered. Stepped by
/// [`Ensemble::next_draws`] and [`Ensemble::feed`] (the way a cluster runs it), or run at
/// once by [`run`].
#[derive(Debug, Clone)]
pub struct Ensemble {
    pub parameters: Vec<String>,
    pub settings: Settings,
    /// Each answer at the nominal parameters.
    pub nominal: Vec<Option<f64>>,
    /// How many of the answers, from the first, the convergence test watches (all by
    /// default; the rest are carried with them).
    pub watch: usize,
    /// Per draw made: its deviates and its answers.
    draws: Vec<Draw>,
}

impl Ensemble {
    pub fn new(parameters: Vec<String>, nominal: Vec<Option<f64>>, settings: Settings) -> Self {
        Ensemble {
            parameters,
            settings,
            watch: nominal.len(),
            nominal,
            draws: Vec::new(),
        }
    }

    /// The draws made.
    pub fn drawn(&self) -> usize {
        self.draws.len()
    }

    /// Every draw made: its deviates and its answers.
    pub fn draws(&self) -> &[Draw] {
        &self.draws
    }

    /// Answer `k` of every draw, in the draws' order.
    pub fn answers(&self, k: usize) -> Vec<Option<f64>> {
        self.draws.iter().map(|d| d.1[k]).collect()
    }

    /// The draws to evaluate next (their indices): the first ensemble, then each doubling
    /// while a band has not settled; empty when it is done.
    pub fn next_draws(&self) -> std::ops::Range<usize> {
        let n = self.draws.len();
        let min = self.settings.min_draws.max(16);
        let max = self.settings.max_draws.max(min);
        if n == 0 {
            return 0..min;
        }
        if n >= max || self.settled() {
            return n..n;
        }
        n..(2 * n).min(max)
    }

    /// Take the answers of draws `from..from + answers.len()` (their deviates with them).
    pub fn feed(&mut self, answers: Vec<Draw>) {
        self.draws.extend(answers);
    }

    fn column(&self, k: usize, upto: usize) -> Vec<f64> {
        self.draws[..upto].iter().filter_map(|d| d.1[k]).collect()
    }

    /// Each answer's band change from half the draws to all of them (in the band's width).
    fn changes(&self) -> Vec<f64> {
        let n = self.draws.len();
        (0..self.nominal.len())
            .map(|k| {
                let (Some(half), Some(all)) =
                    (band_of(&self.column(k, n / 2)), band_of(&self.column(k, n)))
                else {
                    return 0.0;
                };
                let width = all[1] - all[0];
                let moved = (half[0] - all[0]).abs().max((half[1] - all[1]).abs());
                if width > 0.0 {
                    moved / width
                } else if moved == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                }
            })
            .collect()
    }

    fn settled(&self) -> bool {
        self.draws.len() >= 2 * 16
            && self
                .changes()
                .iter()
                .take(self.watch)
                .all(|c| *c <= self.settings.band_tolerance)
    }

    /// Each answer's band (None where no draw gave one).
    pub fn bands(&self) -> Vec<Option<Band>> {
        let changes = self.changes();
        let converged = self.settled();
        (0..self.nominal.len())
            .map(|k| {
                let rows: Vec<(&[f64], f64)> = self
                    .draws
                    .iter()
                    .filter_map(|(z, a)| a[k].map(|y| (z.as_slice(), y)))
                    .collect();
                let y: Vec<f64> = rows.iter().map(|r| r.1).collect();
                let band = band_of(&y)?;
                let n = y.len() as f64;
                let mean = y.iter().sum::<f64>() / n;
                let sd = (y.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
                let mut ranking: Vec<Sensitivity> = (0..self.parameters.len())
                    .map(|j| {
                        let zj: Vec<f64> = rows.iter().map(|r| r.0[j]).collect();
                        let r = correlation(&zj, &y);
                        Sensitivity {
                            parameter: self.parameters[j].clone(),
                            share: 0.0,
                            correlation: r,
                            significant: r.abs() > 3.0 / (zj.len() as f64).sqrt(),
                        }
                    })
                    .collect();
                let linear: f64 = ranking.iter().map(|s| s.correlation.powi(2)).sum();
                for s in &mut ranking {
                    s.share = if linear > 0.0 {
                        s.correlation.powi(2) / linear
                    } else {
                        0.0
                    };
                }
                ranking.sort_by(|a, b| b.share.total_cmp(&a.share));
                Some(Band {
                    nominal: self.nominal[k].unwrap_or(f64::NAN),
                    mean,
                    sd,
                    band,
                    draws: y.len(),
                    missing: self.draws.len() - y.len(),
                    converged,
                    band_change: changes[k],
                    ranking,
                    linear,
                })
            })
            .collect()
    }
}

/// Pearson's correlation (0 where either side does not vary).
fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    if n < 2.0 {
        return 0.0;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx > 0.0 && syy > 0.0 {
        sxy / (sxx * syy).sqrt()
    } else {
        0.0
    }
}

/// An ensemble run here: `answer(z)` for each draw's deviates (those `accept` takes), the
/// draws of each round on every core, until it settles.
pub fn run<E: Send>(
    parameters: Vec<String>,
    nominal: Vec<Option<f64>>,
    settings: Settings,
    accept: impl Fn(&[f64]) -> bool + Sync,
    answer: impl Fn(&[f64]) -> Result<Vec<Option<f64>>, E> + Sync,
) -> Result<Ensemble, E> {
    use rayon::prelude::*;
    let n = parameters.len();
    let mut e = Ensemble::new(parameters, nominal, settings);
    loop {
        let next = e.next_draws();
        if next.is_empty() {
            return Ok(e);
        }
        let got: Vec<Draw> = next
            .into_par_iter()
            .map(|i| match deviates(settings.seed, i, n, &accept) {
                Some(z) => answer(&z).map(|a| (z, a)),
                None => Ok((vec![0.0; n], vec![None; e.nominal.len()])),
            })
            .collect::<Result<_, E>>()?;
        e.feed(got);
    }
}

/// An ensemble over a material's stated scatter ([`crate::physics::material::Spread`]):
/// `answer` of each drawn material ([`crate::physics::material::Material::drawn`]), its
/// nominal answers first. None when the material states no scatter.
pub fn over_material<E: Send>(
    m: &crate::physics::material::Material,
    settings: Settings,
    answer: impl Fn(&crate::physics::material::Material) -> Result<Vec<Option<f64>>, E> + Sync,
) -> Result<Option<Ensemble>, E> {
    if m.spread.parameters().is_empty() {
        return Ok(None);
    }
    let nominal = answer(m)?;
    over_material_from(m, settings, nominal, answer)
}

/// [`over_material`] with the nominal answers already known (a search whose nominal was
/// found otherwise, and whose draws start from it).
pub fn over_material_from<E: Send>(
    m: &crate::physics::material::Material,
    settings: Settings,
    nominal: Vec<Option<f64>>,
    answer: impl Fn(&crate::physics::material::Material) -> Result<Vec<Option<f64>>, E> + Sync,
) -> Result<Option<Ensemble>, E> {
    let parameters: Vec<String> = m
        .spread
        .parameters()
        .into_iter()
        .map(|(k, _)| k.to_string())
        .collect();
    if parameters.is_empty() {
        return Ok(None);
    }
    let k = nominal.len();
    run(
        parameters,
        nominal,
        settings,
        |z| m.drawn(z).is_some(),
        |z| match m.drawn(z) {
            Some(d) => answer(&d),
            None => Ok(vec![None; k]),
        },
    )
    .map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_answer_has_the_band_and_ranking_of_its_closed_form() {
        // y = 3 + 2 z0 + 1 z1: sd sqrt(5), the 95% band 3 -+ 1.96 sqrt(5), shares 4/5, 1/5
        let e = run::<()>(
            vec!["a".into(), "b".into()],
            vec![Some(3.0)],
            Settings::default(),
            |_| true,
            |z| Ok(vec![Some(3.0 + 2.0 * z[0] + z[1])]),
        )
        .unwrap();
        let b = e.bands()[0].clone().unwrap();
        assert!(b.converged, "{b:?}");
        let sd = 5f64.sqrt();
        // the sd of N normal draws scatters by 1/sqrt(2N)
        assert!(
            (b.sd / sd - 1.0).abs() < 4.0 / (2.0 * b.draws as f64).sqrt(),
            "{b:?}"
        );
        let half = 1.959964 * sd;
        for (got, want) in b.band.iter().zip([3.0 - half, 3.0 + half]) {
            // the 2.5% order statistic's standard error: 2.67 sd / sqrt(N)
            assert!(
                (got - want).abs() < 4.0 * 2.67 * sd / (b.draws as f64).sqrt(),
                "{b:?}"
            );
        }
        assert_eq!(b.ranking[0].parameter, "a");
        assert!((b.ranking[0].share - 0.8).abs() < 0.1, "{b:?}");
        assert!(b.ranking[0].correlation > 0.0);
        assert!((b.linear - 1.0).abs() < 0.05, "{b:?}");
        assert!(b.draws >= 128 && b.draws <= 4096);
        assert!(b.ranking.iter().all(|r| r.significant));
    }

    #[test]
    fn the_draws_are_the_same_in_any_order_and_rejections_are_redrawn() {
        let a = deviates(7, 3, 4, |_| true).unwrap();
        assert_eq!(a, deviates(7, 3, 4, |_| true).unwrap());
        assert_ne!(a, deviates(7, 4, 4, |_| true).unwrap());
        let positive = deviates(7, 3, 4, |z| z.iter().all(|v| *v > 0.0)).unwrap();
        assert!(positive.iter().all(|v| *v > 0.0));
        assert!(deviates(7, 3, 1, |_| false).is_none());
        // stepping the ensemble by hand (as a cluster does) gives the run's bands
        let answer = |z: &[f64]| vec![Some(z[0] * z[0])];
        let one = run::<()>(
            vec!["a".into()],
            vec![Some(0.0)],
            Settings::default(),
            |_| true,
            |z| Ok(answer(z)),
        )
        .unwrap();
        let mut e = Ensemble::new(vec!["a".into()], vec![Some(0.0)], Settings::default());
        loop {
            let next = e.next_draws();
            if next.is_empty() {
                break;
            }
            let mut got: Vec<_> = next
                .rev()
                .map(|i| {
                    let z = deviates(52, i, 1, |_| true).unwrap();
                    let a = answer(&z);
                    (z, a)
                })
                .collect();
            got.reverse();
            e.feed(got);
        }
        assert_eq!(e.bands(), one.bands());
    }

    #[test]
    fn an_ensemble_that_cannot_settle_says_so() {
        let s = Settings {
            min_draws: 64,
            max_draws: 64,
            band_tolerance: 1e-9,
            ..Settings::default()
        };
        let e = run::<()>(
            vec!["a".into()],
            vec![Some(0.0)],
            s,
            |_| true,
            |z| Ok(vec![Some(z[0])]),
        )
        .unwrap();
        let b = e.bands()[0].clone().unwrap();
        assert!(!b.converged);
        assert_eq!(b.draws, 64);
        assert!(b.band_change > 1e-9);
    }
}
