//! The applied and transmitted pulses of a foam shot (seed Sec 5.4).
//!
//! - the positive phase of a history: from its first rise to 10% of its peak until it first
//!   falls to zero (or the record ends), its impulse the integral over that time;
//! - the transmitted plateau (Figs 5.14, 5.19): the stress two ring periods after the
//!   transmitted front (past the filtered rise and the precursor's reflections), lasting
//!   while the stress stays within 10% of it;
//! - the regime: *rectangular* when the peak stays within [`RECTANGULAR`] of the plateau
//!   (L > L_cr, Sec 5.4.1), *enhanced* when the transmitted peak exceeds the applied one,
//!   *rising* in between (the stress climbs after the plateau: L < L_cr).

use crate::physics::load::Load;

/// A transmitted pulse whose peak stays within this factor of its plateau is rectangular.
pub const RECTANGULAR: f64 = 1.15;
/// The plateau lasts while the stress stays within this fraction of its level.
pub const PLATEAU_BAND: f64 = 0.10;

/// A history's positive phase; indices are samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PositivePhase {
    pub arrival: usize,
    pub peak: f64,
    pub peak_index: usize,
    pub impulse: f64,
    pub duration: f64,
}

/// The positive phase of `x` sampled every `dt` (None when it never rises above zero).
pub fn positive_phase(x: &[f64], dt: f64) -> Option<PositivePhase> {
    let (peak_index, peak) = x
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let arrival = x.iter().position(|&v| v >= 0.1 * peak)?;
    let end = x[arrival..]
        .iter()
        .position(|&v| v <= 0.0)
        .map_or(x.len(), |k| arrival + k);
    let impulse = x[arrival..end].iter().sum::<f64>() * dt;
    Some(PositivePhase {
        arrival,
        peak,
        peak_index,
        impulse,
        duration: (end - arrival) as f64 * dt,
    })
}

/// The span looked through for the top of a shock's rise (0.2 ms).
pub const RISE_S: f64 = 2e-4;

/// The top of a shock's rise: the largest sample in the `span` samples from `arrival` (a
/// recorded shock rises over a few samples; a model's load starts with its jump).
pub fn rise_top(x: &[f64], arrival: usize, span: usize) -> usize {
    let end = (arrival + span.max(1)).min(x.len());
    (arrival..end)
        .max_by(|&a, &b| x[a].total_cmp(&x[b]))
        .unwrap_or(arrival)
}

/// The applied pressure `x` (sampled every `dt`) as a model's load: from the top of its
/// shock's rise after `arrival` on (its index returned), negative values dropped (the gas
/// cannot pull on the specimen).
pub fn load_after_rise(x: &[f64], arrival: usize, dt: f64) -> (usize, Load) {
    let a = rise_top(x, arrival, (RISE_S / dt).round() as usize);
    let t = (a..x.len()).map(|i| (i - a) as f64 * dt).collect();
    let p = x[a..].iter().map(|p| p.max(0.0)).collect();
    (a, Load::sampled(t, p))
}

/// The plateau of a transmitted history after its `front`, with `ring` samples per ring
/// period: its level and the samples `[lo, hi)` it spans (from one period after the front).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Plateau {
    pub level: f64,
    pub lo: usize,
    pub hi: usize,
}

pub fn plateau(x: &[f64], front: usize, ring: usize) -> Option<Plateau> {
    let at = front + 2 * ring;
    let level = *x.get(at)?;
    if level.is_nan() || level <= 0.0 {
        return None;
    }
    let hi = x[at..]
        .iter()
        .position(|&v| (v / level - 1.0).abs() > PLATEAU_BAND)
        .map_or(x.len(), |k| at + k);
    (hi > at).then_some(Plateau {
        level,
        lo: front + ring,
        hi,
    })
}

/// What the transmitted pulse looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Regime {
    Rectangular,
    Rising,
    Enhanced,
}

impl Regime {
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Rectangular => "rectangular",
            Regime::Rising => "rising",
            Regime::Enhanced => "enhanced",
        }
    }
}

/// The regime from the transmitted peak, its plateau and the applied peak.
pub fn regime(transmitted_peak: f64, plateau: Option<f64>, applied_peak: f64) -> Regime {
    match plateau {
        _ if transmitted_peak > applied_peak => Regime::Enhanced,
        Some(p) if transmitted_peak / p <= RECTANGULAR => Regime::Rectangular,
        _ => Regime::Rising,
    }
}

/// The critical length bracketed by a length series under one blast (Sec 5.4.1): above the
/// longest specimen that is not rectangular (`lower_m`), below the shortest that is
/// (`upper_m`). Either is None when the series does not reach it; `consistent` is false when
/// a rectangular specimen is shorter than a non-rectangular one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bracket {
    pub lower_m: Option<f64>,
    pub upper_m: Option<f64>,
    pub consistent: bool,
}

pub fn bracket(series: &[(f64, Regime)]) -> Bracket {
    let lengths = |rect: bool| {
        series
            .iter()
            .filter(move |s| (s.1 == Regime::Rectangular) == rect)
            .map(|s| s.0)
    };
    let below = lengths(false).reduce(f64::max);
    let above = lengths(true).reduce(f64::min);
    Bracket {
        lower_m: below,
        upper_m: above,
        consistent: match (below, above) {
            (Some(b), Some(a)) => b < a,
            _ => true,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle's positive phase: peak, impulse (p t / 2 to the sampling's first order)
    /// and duration.
    #[test]
    fn triangle_positive_phase() {
        let dt = 1e-6;
        let x: Vec<f64> = (0..3000)
            .map(|i| {
                let t = i as f64 * dt - 1e-3;
                if (0.0..1e-3).contains(&t) {
                    2e6 * (1.0 - t / 1e-3)
                } else {
                    0.0
                }
            })
            .collect();
        let p = positive_phase(&x, dt).unwrap();
        assert_eq!(p.arrival, 1000);
        assert_eq!(p.peak, 2e6);
        assert!((p.impulse / 1000.0 - 1.0).abs() < 2e-3, "{}", p.impulse);
        assert!((p.duration - 1e-3).abs() <= dt);
        assert!(positive_phase(&[0.0, -1.0], dt).is_none());
        let rise = [0.0, 0.2, 0.9, 1.1, 1.0, 0.9, 1.3];
        assert_eq!(rise_top(&rise, 1, 4), 3);
        assert_eq!(rise_top(&rise, 6, 4), 6);
    }

    /// A rectangle then a rise: the plateau is the rectangle's level and ends where the
    /// stress leaves its 10% band; the regimes; the bracket of a series.
    #[test]
    fn plateau_regime_and_bracket() {
        let mut x = vec![0.0; 100];
        x.extend(vec![4e5; 400]);
        x.extend((0..100).map(|i| 4e5 + 1.5e4 * i as f64));
        let p = plateau(&x, 100, 20).unwrap();
        assert_eq!(p.level, 4e5);
        assert_eq!((p.lo, p.hi), (120, 503));
        assert_eq!(regime(4.2e5, Some(4e5), 1.2e6), Regime::Rectangular);
        assert_eq!(regime(9e5, Some(4e5), 1.2e6), Regime::Rising);
        assert_eq!(regime(1.5e6, Some(4e5), 1.2e6), Regime::Enhanced);
        let b = bracket(&[
            (0.3, Regime::Rectangular),
            (0.2, Regime::Rising),
            (0.1, Regime::Enhanced),
        ]);
        assert_eq!(
            (b.lower_m, b.upper_m, b.consistent),
            (Some(0.2), Some(0.3), true)
        );
        let b = bracket(&[(0.1, Regime::Rectangular), (0.2, Regime::Rising)]);
        assert!(!b.consistent);
    }
}
