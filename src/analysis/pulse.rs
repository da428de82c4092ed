//! The applied and transmitted pulses of a foam shot (seed Sec 5.4): one definition of each
//! figure, used by the reduction of a measured shot, by the models' histories and by the
//! twin's truth alike.
//!
//! - the positive phase of a history: from its first rise to 10% of its peak until it first
//!   falls to zero (or the record ends), its impulse the integral over that time;
//! - the transmitted plateau (Figs 5.14, 5.19): its level is the median of the stress over
//!   the two ring periods that follow the first one after the transmitted front (past the
//!   filtered rise and the precursor's reflections), refined to the median over the whole
//!   plateau (the median, not the mean: the fall into the band's edge at the plateau's end
//!   and the rod's residual ring do not bias it); it starts at the transmitted rise and ends where the stress leaves the band of
//!   [`PLATEAU_BAND`] around that level *for good*: an excursion that comes back into the
//!   band within [`EXCURSION_RINGS`] ring periods is the rod's ring or noise, not the end
//!   (a careful reading of "the stress leaves the plateau", which the seed does not define);
//! - `enhanced` (Sec 5.4.1, the "second jump" of Sec 5.7 conclusion 3): the largest stress
//!   after the plateau exceeds the plateau by more than [`ENHANCEMENT`]; the enhancement
//!   ratio is that stress over the plateau;
//! - the regime: *rectangular* when not enhanced (L > L_cr), *enhanced* when enhanced but
//!   the transmitted peak stays at or below the applied peak (L_th < L < L_cr), and
//!   *above_applied* when the transmitted peak exceeds the applied peak (L < L_th);
//! - brackets of a length series under one blast: L_cr between the longest enhanced
//!   specimen and the shortest that is not, L_th between the longest above the applied peak
//!   and the shortest that is not.

use crate::physics::load::Load;

/// The plateau lasts while the stress stays within this fraction of its level.
pub const PLATEAU_BAND: f64 = 0.10;
/// A stress after the plateau more than this fraction above it is a stress enhancement.
pub const ENHANCEMENT: f64 = 0.10;
/// An excursion out of the plateau band shorter than this many ring periods does not end it.
pub const EXCURSION_RINGS: usize = 2;

/// A history's positive phase; indices are samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PositivePhase {
    pub arrival: usize,
    pub peak: f64,
    pub peak_index: usize,
    pub impulse: f64,
    pub duration: f64,
    /// One past the last sample of the phase.
    pub end: usize,
}

/// The positive phase of `x` sampled every `dt` (None when it never rises above zero).
pub fn positive_phase(x: &[f64], dt: f64) -> Option<PositivePhase> {
    let (_, peak) = x
        .iter()
        .copied()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let arrival = x.iter().position(|&v| v >= 0.1 * peak)?;
    positive_phase_from(x, arrival, dt)
}

/// The positive phase of `x` from the sample `arrival` on: until it first falls to zero.
pub fn positive_phase_from(x: &[f64], arrival: usize, dt: f64) -> Option<PositivePhase> {
    if arrival >= x.len() {
        return None;
    }
    let end = x[arrival..]
        .iter()
        .position(|&v| v <= 0.0)
        .map_or(x.len(), |k| arrival + k);
    let (peak_index, peak) = (arrival..end)
        .map(|i| (i, x[i]))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let impulse = x[arrival..end].iter().sum::<f64>() * dt;
    Some(PositivePhase {
        arrival,
        peak,
        peak_index,
        impulse,
        duration: (end - arrival) as f64 * dt,
        end,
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

/// The plateau of a transmitted history: its level, where it starts (the transmitted front)
/// and `[lo, hi)`, the samples whose mean is the level (from one ring period after the
/// front to the plateau's end, `hi`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Plateau {
    pub level: f64,
    pub start: usize,
    pub lo: usize,
    pub hi: usize,
}

/// Why a history has no plateau.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoPlateau {
    /// The record ends before three ring periods after the front.
    TooShort,
    /// The stress three ring periods after the front is not positive.
    NotPositive,
    /// The stress never stays within the band of its early level for a ring period: it
    /// climbs (or falls) straight on, as a short specimen's spike does.
    NoSteadyPart,
}

impl NoPlateau {
    pub fn reason(self) -> &'static str {
        match self {
            NoPlateau::TooShort => "the record ends within three ring periods of the front",
            NoPlateau::NotPositive => "the stress after the front is not positive",
            NoPlateau::NoSteadyPart => {
                "the stress does not stay within 10% of one level for a ring period"
            }
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The plateau of `x` after its `front`, with `ring` samples per ring period (module doc).
pub fn plateau(x: &[f64], front: usize, ring: usize) -> Result<Plateau, NoPlateau> {
    let ring = ring.max(1);
    let (a, b) = (front + ring, front + 3 * ring);
    if b > x.len() {
        return Err(NoPlateau::TooShort);
    }
    let level0 = median(&mut x[a..b].to_vec());
    if level0.is_nan() || level0 <= 0.0 {
        return Err(NoPlateau::NotPositive);
    }
    let inside = |v: f64, level: f64| (v / level - 1.0).abs() <= PLATEAU_BAND;
    let end_of = |level: f64| -> usize {
        // the first exit after which the stress stays out for EXCURSION_RINGS periods
        let guard = EXCURSION_RINGS * ring;
        let mut i = a;
        let mut last_in = a;
        while i < x.len() {
            if inside(x[i], level) {
                last_in = i;
            } else if i - last_in > guard {
                return last_in + 1;
            }
            i += 1;
        }
        last_in + 1
    };
    // steady: at least a ring period of samples inside the band before the end
    let steady = |hi: usize, level: f64| {
        hi >= a + ring && x[a..hi].iter().filter(|&&v| inside(v, level)).count() >= ring
    };
    let hi0 = end_of(level0);
    if !steady(hi0, level0) {
        return Err(NoPlateau::NoSteadyPart);
    }
    let level = median(&mut x[a..hi0].to_vec());
    let hi = end_of(level);
    if !steady(hi, level) {
        return Err(NoPlateau::NoSteadyPart);
    }
    Ok(Plateau {
        level,
        start: front,
        lo: a,
        hi,
    })
}

/// What the transmitted pulse looks like (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    Rectangular,
    Enhanced,
    AboveApplied,
}

impl Regime {
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Rectangular => "rectangular",
            Regime::Enhanced => "enhanced",
            Regime::AboveApplied => "above_applied",
        }
    }
}

impl std::fmt::Display for Regime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The regime from the enhancement and the transmitted and applied peaks.
pub fn regime(enhanced: bool, transmitted_peak: f64, applied_peak: f64) -> Regime {
    if transmitted_peak > applied_peak {
        Regime::AboveApplied
    } else if enhanced {
        Regime::Enhanced
    } else {
        Regime::Rectangular
    }
}

/// The figures of a transmitted history (module doc); indices are samples of `x`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TransmittedPulse {
    pub phase: PositivePhase,
    pub plateau: Result<Plateau, NoPlateau>,
    /// The largest stress after the plateau (None without a plateau or after it).
    pub peak_after_plateau: Option<f64>,
    pub enhanced: bool,
    /// peak after the plateau / plateau (None without a plateau).
    pub enhancement_ratio: Option<f64>,
    pub regime: Regime,
}

/// The transmitted pulse of `x` (sampled every `dt`, `ring` samples per ring period) after
/// the sample `from` (the trigger), against the applied peak. Without a plateau the pulse is
/// enhanced when its peak is above the applied one (a spike with nothing steady before it),
/// and not otherwise.
///
/// ```
/// use blastlab::analysis::pulse::transmitted_pulse;
/// // 1.6 ms to a 0.4 MPa plateau held 8 ms, then a 0.6 MPa rise (the densified foam reaching
/// // the rod) and the fall: a plateau, enhanced by 1.5 (at 625 kHz, 40 samples a ring)
/// let x: Vec<f64> = (0..20_000)
///     .map(|i| match i {
///         0..=999 => 0.0,
///         1000..=5999 => 0.4e6,
///         6000..=6999 => 0.6e6,
///         _ => 0.0,
///     })
///     .collect();
/// let p = transmitted_pulse(&x, 0, 1.6e-6, 40, 1.1e6).unwrap();
/// let plateau = p.plateau.unwrap();
/// assert!((plateau.level - 0.4e6).abs() < 1.0 && plateau.start == 1000);
/// assert!(p.enhanced && (p.enhancement_ratio.unwrap() - 1.5).abs() < 1e-9);
/// ```
pub fn transmitted_pulse(
    x: &[f64],
    from: usize,
    dt: f64,
    ring: usize,
    applied_peak: f64,
) -> Option<TransmittedPulse> {
    let tail = x.get(from..)?;
    let mut phase = positive_phase(tail, dt)?;
    phase.arrival += from;
    phase.peak_index += from;
    phase.end += from;
    let plat = plateau(&x[..phase.end], phase.arrival, ring);
    let after = plat.ok().and_then(|p| {
        x[p.hi.min(phase.end)..phase.end]
            .iter()
            .copied()
            .reduce(f64::max)
    });
    let ratio = match (plat, after) {
        (Ok(p), Some(a)) => Some(a / p.level),
        (Ok(_), None) => Some(0.0),
        _ => None,
    };
    let enhanced = match ratio {
        Some(r) => r > 1.0 + ENHANCEMENT,
        None => phase.peak > applied_peak,
    };
    Some(TransmittedPulse {
        phase,
        plateau: plat,
        peak_after_plateau: after,
        enhanced,
        enhancement_ratio: ratio,
        regime: regime(enhanced, phase.peak, applied_peak),
    })
}

/// A bracket of a length series: the length lies above `lower_m` (the longest specimen that
/// shows the effect) and below `upper_m` (the shortest that does not). Either is None when
/// the series does not reach it; `consistent` is false when a specimen without the effect is
/// shorter than one with it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Bracket {
    pub lower_m: Option<f64>,
    pub upper_m: Option<f64>,
    pub consistent: bool,
}

impl Bracket {
    /// `[lo, hi]` when both ends are known and consistent.
    pub fn pair(&self) -> Option<[f64; 2]> {
        match (self.lower_m, self.upper_m, self.consistent) {
            (Some(a), Some(b), true) => Some([a, b]),
            _ => None,
        }
    }
}

/// Bracket the length at which `shows` stops: `series` holds (length, shows the effect).
pub fn bracket(series: &[(f64, bool)]) -> Bracket {
    let lengths = |effect: bool| series.iter().filter(move |s| s.1 == effect).map(|s| s.0);
    let below = lengths(true).reduce(f64::max);
    let above = lengths(false).reduce(f64::min);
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
        assert_eq!(p.end, 2000);
        assert_eq!(p.peak, 2e6);
        assert!((p.impulse / 1000.0 - 1.0).abs() < 2e-3, "{}", p.impulse);
        assert!((p.duration - 1e-3).abs() <= dt);
        assert!(positive_phase(&[0.0, -1.0], dt).is_none());
        let rise = [0.0, 0.2, 0.9, 1.1, 1.0, 0.9, 1.3];
        assert_eq!(rise_top(&rise, 1, 4), 3);
        assert_eq!(rise_top(&rise, 6, 4), 6);
    }

    /// A rectangle then a rise: the plateau is the rectangle's level and ends where the
    /// stress leaves its 10% band for good (a short dip does not end it); the flags and
    /// regimes; the brackets of a series.
    #[test]
    fn plateau_enhancement_regime_and_bracket() {
        let mut x = vec![0.0; 100];
        x.extend(vec![4e5; 400]);
        // a dip of half a ring period inside the plateau
        for v in &mut x[300..310] {
            *v = 3e5;
        }
        x.extend((0..100).map(|i| 4e5 + 1.5e4 * i as f64));
        x.extend(vec![0.0; 10]);
        let p = plateau(&x, 100, 20).unwrap();
        // the median over [120, 503): neither the dip nor the ramp's first samples move it
        assert_eq!(p.level, 4e5);
        assert_eq!((p.start, p.lo, p.hi), (100, 120, 503));
        let t = transmitted_pulse(&x, 0, 1e-6, 20, 1.2e6).unwrap();
        assert!(t.enhanced);
        assert_eq!(t.regime, Regime::AboveApplied);
        let r = t.enhancement_ratio.unwrap();
        assert!((r - (4e5 + 1.5e4 * 99.0) / p.level).abs() < 1e-9, "{r}");
        let t = transmitted_pulse(&x, 0, 1e-6, 20, 2.0e6).unwrap();
        assert_eq!(t.regime, Regime::Enhanced);
        // a rectangle that ends: no enhancement
        let mut y = vec![0.0; 50];
        y.extend(vec![4e5; 300]);
        y.extend((0..200).map(|i| 4e5 * (1.0 - i as f64 / 200.0)));
        let t = transmitted_pulse(&y, 0, 1e-6, 20, 1e6).unwrap();
        assert!(!t.enhanced);
        assert_eq!(t.regime, Regime::Rectangular);
        // the median over [70, 371), the first 21 samples of the fall inside the band
        let level = t.plateau.unwrap().level;
        assert_eq!(level, 4e5);
        assert!((t.enhancement_ratio.unwrap() - 4e5 * (1.0 - 21.0 / 200.0) / level).abs() < 1e-9);
        // a spike without a steady part has no plateau
        let z: Vec<f64> = (0..400).map(|i| 1e3 * (i as f64).powi(2)).collect();
        assert_eq!(plateau(&z, 10, 20), Err(NoPlateau::NoSteadyPart));
        let b = bracket(&[(0.3, false), (0.2, true), (0.1, true)]);
        assert_eq!(
            (b.lower_m, b.upper_m, b.consistent),
            (Some(0.2), Some(0.3), true)
        );
        assert_eq!(b.pair(), Some([0.2, 0.3]));
        let b = bracket(&[(0.1, false), (0.2, true)]);
        assert!(!b.consistent);
        assert_eq!(b.pair(), None);
    }
}
