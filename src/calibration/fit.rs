//! The short rod's calibration factor from direct-blast shots (seed Sec 5.3.3): the factor
//! (Pa per volt of the filtered gauge mean) that makes the filtered gauge signal match the
//! applied pressure measured by P2, 45 mm upstream of the rod face.
//!
//! P2 sees the reflected shock some tens of microseconds after the face does (the reflected
//! shock travels back over the 45 mm), and the gauges at mid-rod see the face's stress a few
//! microseconds after the face: the lag between the two records is estimated from the data,
//! never assumed. Once P2's reflected shock has passed it, P2 reads the wall's pressure at
//! the same time, not delayed: between the wall and the reflected shock the gas is at rest,
//! and a pressure history at a rigid wall in linear acoustics is `p(d, t) = f(t + d/a) +
//! f(t - d/a) = p_wall(t) + O((d/a)^2 p'')`, for 45 mm and a ~450 m/s sound speed a
//! correction below 0.1% over a blast's decay. Only the reflected front itself arrives
//! late (by 45 mm over the reflected shock's speed), so the fit keeps to P2's samples after
//! it; the gauges lag the face by the wave's transit to them, taken from P1's front when the
//! record has one (P1 sits at the face) and neglected otherwise. Against P1 the lag is from
//! P1's front to the rod's, both located
//! to a fraction of a sample ([`crate::dsp::arrival`]). When the reference shows no such
//! front, the lag is the maximum of the
//! normalised cross-correlation over the window after the rod's front (parabolic sub-sample
//! refinement). The reference is filtered by the same moving
//! average as the gauges, so both carry the same smoothing of the front. The factor is then
//! the least-squares fit through the origin, `F = sum(p g) / sum(g^2)`, over the loading
//! window after the filtered rise, with the reference interpolated at the fitted lag.

use crate::dsp::condition::{Conditioned, FACE_CHANNEL, UPSTREAM_CHANNEL};
use crate::dsp::moving_average::moving_average;

/// Why a shot cannot calibrate the rod.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    #[error("no reference pressure channel {0:?}")]
    NoReference(String),
    /// The reference channel reads no pressure ([`crate::dsp::health`]).
    #[error("the reference {reference} cannot be used ({why}): calibrate against the other transducer (--reference)")]
    UnusableReference { reference: String, why: String },
    #[error("no strain channels: nothing to calibrate")]
    NoGauges,
    #[error("no transmitted front found on the rod: is this a blast shot?")]
    NoRodFront,
    #[error("the loading window is too short ({0} samples) for a fit")]
    ShortWindow(usize),
    /// A record that is not a direct shot was given to calibrate on.
    #[error("{file}: shot {shot} is kind {kind:?}; the rod is calibrated on direct shots (kind = direct)")]
    NotDirect {
        file: String,
        shot: String,
        kind: String,
    },
    /// A shot on another rod.
    #[error("{file}: shot {shot} is on rod {found:?}, not {rod:?}")]
    WrongRod {
        file: String,
        shot: String,
        found: String,
        rod: String,
    },
    /// One shot's conditioning failed.
    #[error("{file}: {source}")]
    Condition {
        file: String,
        #[source]
        source: crate::dsp::condition::DspError,
    },
    /// One shot's fit failed.
    #[error("{file}: {source}")]
    Shot {
        file: String,
        #[source]
        source: Box<CalibrationError>,
    },
    #[error("no direct shots to calibrate the rod on")]
    NoShots,
    /// The window `calibration` asked of the fit that makes it.
    #[error(
        "window \"calibration\": the calibration makes the window; give \"auto\" or a duration"
    )]
    CalibrationWindow,
    /// One shot given twice (one file twice, or a record and its conversion): it would count
    /// as two and shrink the stated uncertainty by sqrt(2) or more.
    #[error(
        "the same shot {shot} is in {a} and {b}: each shot counts once in the rod's calibration"
    )]
    Duplicate { shot: String, a: String, b: String },
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// The rod named has no description.
    #[error(transparent)]
    Rod(#[from] crate::lab::rods::RodError),
}

impl crate::error::Blame for CalibrationError {
    /// Bad input (exit 2) unless a record could not be read for another cause.
    fn is_bad_input(&self) -> bool {
        match self {
            CalibrationError::Record(r) => r.is_bad_input(),
            CalibrationError::Rod(r) => r.is_bad_input(),
            _ => true,
        }
    }
}

/// The reflected shock reaches P2 within this after the face: 45 mm at more than the
/// ~300 m/s of the weakest reflected shock in air.
pub const REFLECTED_GUARD_S: f64 = 2.5e-4;

/// The factors against P1 and P2 may differ by this before a warning names both (the fit's
/// own uncertainty, twice, when larger). Where both read the wall's pressure they agree to
/// 0.3% (tests/instrument_faults.rs); a transducer's sensitivity is itself known to about
/// 0.5-1%, and a wave passing P2 before the wall (the twin's tube shows one at 0.5 ms, 20%
/// high on P2 for 0.2 ms) moves the factor against P2 by a few tenths of a percent: 1% is
/// beyond all of that and short of a wrong sensitivity or position.
pub const REFERENCES_AGREE: f64 = 0.01;

/// The longest lag searched: 1 ms.
pub const MAX_LAG_S: f64 = 1e-3;
/// The loading window's length after the front: up to 5 ms, or the applied pulse's fitted
/// positive duration, whichever is shorter, and at most the record.
pub const MAX_WINDOW_S: f64 = 5e-3;

/// One shot's calibration.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShotFactor {
    pub factor_pa_per_v: f64,
    /// P2's record lags the gauges' by this much: F g(t) matches p2(t + lag).
    pub lag_s: f64,
    /// ||F g - p|| / ||p|| over the fit window.
    pub residual_rel: f64,
    /// The fit window, seconds from the trigger.
    pub window_s: (f64, f64),
    /// How far the fit's own choices move the factor (relative, root sum of squares): the
    /// window's start one filter window later, its end at 80%, the lag one sample either way.
    pub systematic_rel: f64,
}

fn interp(x: &[f64], at: f64) -> f64 {
    let i = at.floor();
    let k = i as isize;
    if k < 0 || k as usize + 1 >= x.len() {
        return f64::NAN;
    }
    let f = at - i;
    x[k as usize] * (1.0 - f) + x[k as usize + 1] * f
}

/// Fit one conditioned direct shot against its `reference` pressure channel. With
/// `gauge_delay_s` (the rod's description: the gauge station's distance from the face over
/// the bar's wave speed, [`crate::physics::rod::Rod::gauge_delay_s`]) the gauges lag the
/// face's pressure by exactly that, for P1 and for P2 alike (behind its reflected shock P2
/// reads the wall's pressure at the same time): the lag is not a free parameter traded
/// against the factor. Without it the lag comes from the fronts (module doc).
pub fn fit_shot(
    c: &Conditioned,
    reference: &str,
    gauge_delay_s: Option<f64>,
) -> Result<ShotFactor, CalibrationError> {
    let p = c
        .pressure(reference)
        .ok_or_else(|| CalibrationError::NoReference(reference.to_string()))?;
    if c.gauge_filtered_v.is_empty() {
        return Err(CalibrationError::NoGauges);
    }
    // a reference without a front (dead, disconnected: dsp::health) reads no pressure
    if p.arrival.is_none() {
        let why = c
            .instruments
            .iter()
            .find(|f| f.channel == reference && f.is_fault())
            .map_or("no front anywhere in the record".to_string(), |f| f.line());
        return Err(CalibrationError::UnusableReference {
            reference: reference.to_string(),
            why,
        });
    }
    let front = c.rod_arrival.ok_or(CalibrationError::NoRodFront)?;
    let wlen = c.window_samples();
    let g = &c.gauge_filtered_v;
    let pf = moving_average(&p.pa, wlen);
    let n = g.len() as f64;
    let duration = c
        .applied
        .map(|a| a.params.duration_s)
        .unwrap_or(MAX_WINDOW_S)
        .min(MAX_WINDOW_S);
    // both windows start one filter window after the front (past the filtered rise); a P2
    // whose reflected front was not found may still show its incident wave for up to
    // REFLECTED_GUARD_S after the face, so then both start that much later
    let blind = p.name != FACE_CHANNEL && p.reflected.is_none();
    let fit_lo = front.index + wlen + if blind { REFLECTED_GUARD_S * c.fs } else { 0.0 };
    let lag_lo = fit_lo;
    let hi = (front.index + duration * c.fs).min(n - 1.0);
    let max_lag = (MAX_LAG_S * c.fs) as isize;
    let lo_i = lag_lo.ceil() as usize;
    let hi_i = hi.floor() as usize;
    if hi_i <= fit_lo.ceil() as usize + 16 {
        return Err(CalibrationError::ShortWindow(
            hi_i.saturating_sub(fit_lo.ceil() as usize),
        ));
    }
    // where the face's load lies on the reference's clock. P1 sits at the face: its own
    // front. P2, once its reflected shock has passed, reads the wall's pressure at the same
    // time (see the module doc), so the face's load time is P1's front when the record has
    // one, else the rod's own front (the few microseconds the wave takes to the gauges are
    // then neglected); the fit keeps to P2's samples after its reflected front.
    let p1_front = c.pressure(FACE_CHANNEL).and_then(|q| q.arrival);
    let face_front = if p.name == FACE_CHANNEL {
        p.arrival
    } else if p.reflected.is_some() {
        Some(p1_front.unwrap_or(front))
    } else {
        None
    };
    let lag = match (gauge_delay_s, face_front) {
        (Some(d), _) if d.is_finite() && d >= 0.0 => -d * c.fs,
        (_, Some(r)) => r.index - front.index,
        // a given gauge delay that is not a finite non-negative time leaves the lag at 0,
        // as it always has (a rod's delay, its gauges' distance over its wave speed, is one)
        _ if gauge_delay_s.is_some() => 0.0,
        _ => correlated_lag(g, &pf, lo_i, hi_i, max_lag),
    };
    // P2 before its filtered reflected front still shows the incident wave: the window
    // starts one filter window after it has passed, for either reference (the same window,
    // so the factors against P1 and P2 differ by the references alone)
    let upstream_reflected = c
        .pressure(crate::dsp::condition::UPSTREAM_CHANNEL)
        .and_then(|q| q.reflected)
        .or(p.reflected);
    let after_reflected = upstream_reflected.map_or(0.0, |r| r.index + wlen - lag);
    let fit_start = fit_lo.max(after_reflected).ceil() as usize;
    let fit_at = |lag: f64, start: usize, end: usize| factor_at(g, &pf, lag, start, end);
    let (factor, residual_rel, _) =
        fit_at(lag, fit_start, hi_i).ok_or(CalibrationError::ShortWindow(0))?;
    // what the fit's own choices move the factor by (the spread over shots cannot see a
    // choice every shot shares): the window started one filter window later, ended at 80%
    // of its span, and the lag one sample either way
    let rel = |alt: Option<(f64, f64, usize)>| alt.map_or(0.0, |a| (a.0 / factor - 1.0).abs());
    let span = hi_i.saturating_sub(fit_start);
    let later = rel(fit_at(lag, fit_start + wlen.ceil() as usize, hi_i));
    let shorter = rel(fit_at(
        lag,
        fit_start,
        fit_start + (0.8 * span as f64) as usize,
    ));
    let lagged =
        rel(fit_at(lag - 1.0, fit_start, hi_i)).max(rel(fit_at(lag + 1.0, fit_start, hi_i)));
    let systematic_rel = (later * later + shorter * shorter + lagged * lagged).sqrt();
    Ok(ShotFactor {
        factor_pa_per_v: factor,
        lag_s: lag / c.fs,
        residual_rel,
        window_s: (c.time(fit_lo), c.time(hi)),
        systematic_rel,
    })
}

/// The lag (samples; sub-sample by the parabola through the best score and its two
/// neighbours) at which the gauges' filtered volts `g` over [lo, hi] best correlate with the
/// reference's filtered pressure `pf`, searched over +-`max_lag` samples.
fn correlated_lag(g: &[f64], pf: &[f64], lo_i: usize, hi_i: usize, max_lag: isize) -> f64 {
    let corr = |lag: isize| -> f64 {
        let (mut sgp, mut sgg, mut spp) = (0.0, 0.0, 0.0);
        for (i, &a) in g.iter().enumerate().take(hi_i + 1).skip(lo_i) {
            let j = i as isize + lag;
            if j < 0 || j as usize >= pf.len() {
                return f64::NEG_INFINITY;
            }
            let b = pf[j as usize];
            sgp += a * b;
            sgg += a * a;
            spp += b * b;
        }
        if sgg > 0.0 && spp > 0.0 {
            sgp / (sgg * spp).sqrt()
        } else {
            f64::NEG_INFINITY
        }
    };
    let scores: Vec<(isize, f64)> = (-max_lag..=max_lag).map(|l| (l, corr(l))).collect();
    let (best, _) = scores
        .iter()
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let at = |l: isize| scores.iter().find(|s| s.0 == l).map(|s| s.1);
    let delta = match (at(best - 1), at(best), at(best + 1)) {
        (Some(a), Some(b), Some(cc))
            if a.is_finite() && cc.is_finite() && a - 2.0 * b + cc < 0.0 =>
        {
            (0.5 * (a - cc) / (a - 2.0 * b + cc)).clamp(-0.5, 0.5)
        }
        _ => 0.0,
    };
    best as f64 + delta
}

/// The least-squares factor through the origin of `pf` on the gauges' `g` over [start, end]
/// at a lag (samples): (factor, relative residual, samples used), None below 16 samples.
fn factor_at(
    g: &[f64],
    pf: &[f64],
    lag: f64,
    start: usize,
    end: usize,
) -> Option<(f64, f64, usize)> {
    let (mut sgp, mut sgg, mut spp) = (0.0, 0.0, 0.0);
    let mut pairs = Vec::new();
    for (i, &gi) in g.iter().enumerate().take(end + 1).skip(start) {
        let pv = interp(pf, i as f64 + lag);
        if pv.is_nan() {
            continue;
        }
        sgp += gi * pv;
        sgg += gi * gi;
        spp += pv * pv;
        pairs.push((gi, pv));
    }
    if pairs.len() < 16 || sgg <= 0.0 {
        return None;
    }
    let factor = sgp / sgg;
    let res: f64 = pairs.iter().map(|(a, b)| (factor * a - b).powi(2)).sum();
    Some((factor, (res / spp).sqrt(), pairs.len()))
}

/// Several shots' factors combined.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Combined {
    pub factor_pa_per_v: f64,
    /// The whole relative uncertainty: the spread, the fit's systematic share and the
    /// references' disagreement in quadrature.
    pub uncertainty_rel: f64,
    /// The shots' spread: sample standard deviation over the mean; for a single shot, its
    /// fit residual (there is no spread to take).
    pub spread_rel: f64,
    /// The mean of the shots' [`ShotFactor::systematic_rel`]: shared by every shot, so not
    /// reduced by averaging them.
    pub systematic_rel: f64,
    /// The relative difference between the factors against P1 and against P2 when a record
    /// has both (the references' own systematic: position, a wave passing P2 before the
    /// wall, sensitivity); 0 with one reference. The whole difference, not half: the factor
    /// reported is the reference's own, not the two's mean, and either reference may be
    /// the one that is off.
    pub references_rel: f64,
    /// The factor against the other pressure channel (P1 when the reference is P2, and so
    /// on), when the shots have it.
    pub other_reference: Option<(String, f64)>,
    /// Each shot agrees with the mean of the others (see [`combine`]).
    pub agrees: Vec<bool>,
}

/// A shot agrees with the others when its factor lies within three of their relative
/// standard deviations of their mean, and never closer than this floor demands (2%, the
/// spread the seed's Fig 5.12 shows between blast levels).
pub const AGREEMENT_FLOOR: f64 = 0.02;

/// Combine per-shot factors: the mean, the spread as the uncertainty, and each shot checked
/// against the mean of the others (leave-one-out, as Fig 5.12 applies one shot's factor to
/// the others).
pub fn combine(shots: &[ShotFactor]) -> Option<Combined> {
    let k = shots.len();
    if k == 0 {
        return None;
    }
    let f: Vec<f64> = shots.iter().map(|s| s.factor_pa_per_v).collect();
    let mean = f.iter().sum::<f64>() / k as f64;
    let rel_sd = |v: &[f64]| -> f64 {
        if v.len() < 2 {
            return 0.0;
        }
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt() / m.abs()
    };
    let spread_rel = if k == 1 {
        shots[0].residual_rel
    } else {
        rel_sd(&f)
    };
    let systematic_rel = shots.iter().map(|s| s.systematic_rel).sum::<f64>() / k as f64;
    let agrees = (0..k)
        .map(|i| {
            if k == 1 {
                return true;
            }
            let others: Vec<f64> = f
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, v)| *v)
                .collect();
            let m = others.iter().sum::<f64>() / others.len() as f64;
            let tol = (3.0 * rel_sd(&others)).max(AGREEMENT_FLOOR);
            ((f[i] - m) / m).abs() <= tol
        })
        .collect();
    Some(Combined {
        factor_pa_per_v: mean,
        uncertainty_rel: spread_rel.hypot(systematic_rel),
        spread_rel,
        systematic_rel,
        references_rel: 0.0,
        other_reference: None,
        agrees,
    })
}

impl Combined {
    /// Add the factor the same shots give against another reference: the relative
    /// difference joins the uncertainty.
    pub fn with_other_reference(mut self, name: &str, factor: f64) -> Combined {
        self.references_rel = (factor / self.factor_pa_per_v - 1.0).abs();
        self.uncertainty_rel = self
            .spread_rel
            .hypot(self.systematic_rel)
            .hypot(self.references_rel);
        self.other_reference = Some((name.to_string(), factor));
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lag search finds a known shift between two sampled Gaussian pulses, to a
    /// fraction of a sample (the parabola through three samples of the correlation, a
    /// Gaussian 57 samples wide, is off by ~1e-3 samples), and the factor through the origin
    /// is the ratio the pulses were made with (exactly, on a whole-sample lag).
    #[test]
    fn lag_and_factor_of_a_shifted_scaled_pulse() {
        let pulse = |x: f64| (-((x - 500.0) / 40.0).powi(2)).exp();
        let pf: Vec<f64> = (0..1000).map(|j| 2.5e6 * pulse(j as f64)).collect();
        let g: Vec<f64> = (0..1000).map(|i| pulse(i as f64 + 3.3)).collect();
        let lag = correlated_lag(&g, &pf, 300, 700, 20);
        assert!((lag - 3.3).abs() < 0.02, "{lag}");
        let whole: Vec<f64> = (0..1000).map(|i| pulse(i as f64 + 3.0)).collect();
        let (factor, residual, used) = factor_at(&whole, &pf, 3.0, 300, 700).unwrap();
        assert!((factor / 2.5e6 - 1.0).abs() < 1e-12, "{factor}");
        assert!(residual < 1e-12, "{residual}");
        assert_eq!(used, 401);
        // fewer than 16 samples: no factor
        assert!(factor_at(&whole, &pf, 3.0, 300, 310).is_none());
    }

    fn sf(f: f64) -> ShotFactor {
        ShotFactor {
            factor_pa_per_v: f,
            lag_s: 0.0,
            residual_rel: 0.01,
            window_s: (0.0, 1.0),
            systematic_rel: 0.0,
        }
    }

    #[test]
    fn combination_and_the_odd_shot_out() {
        let c = combine(&[sf(100.0), sf(101.0), sf(99.0), sf(100.5)]).unwrap();
        assert!((c.factor_pa_per_v - 100.125).abs() < 1e-12);
        assert!(c.agrees.iter().all(|a| *a));
        let c = combine(&[sf(100.0), sf(101.0), sf(99.0), sf(110.0)]).unwrap();
        assert_eq!(c.agrees, vec![true, true, true, false]);
        let c = combine(&[sf(100.0)]).unwrap();
        assert_eq!(c.uncertainty_rel, 0.01);
    }
}

/// A direct shot handed to [`fit_rod`]: the record and where it came from.
#[derive(Debug, Clone, Copy)]
pub struct DirectShot<'a> {
    pub record: &'a crate::record::Record,
    /// The file, as it should be named in messages and in the calibration.
    pub file: &'a str,
    /// The file's SHA-256 (provenance).
    pub sha256: &'a str,
}

/// Direct shots fitted and combined: what `calibrate` reports and saves, and what a
/// campaign calibrates its foam shots with.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RodFit {
    pub rod_id: String,
    pub reference: String,
    pub combined: Combined,
    pub shots: Vec<super::store::SourceShot>,
    /// The mean ring period the shots' spectra show (None when none showed one).
    pub ring_period_s: Option<f64>,
    /// The mean filter window used.
    pub filter_window_s: f64,
    /// The shots' dates (YYYY-MM-DD), in the order given.
    pub dates: Vec<String>,
    pub consistent: bool,
    /// What the fit found doubtful (the references disagreeing beyond its uncertainty).
    pub warnings: Vec<String>,
}

impl RodFit {
    /// The calibration to store, dated `date` (YYYY-MM-DD).
    pub fn calibration(&self, date: String) -> super::store::Calibration {
        super::store::Calibration {
            rod_id: self.rod_id.clone(),
            date,
            factor_pa_per_v: self.combined.factor_pa_per_v,
            uncertainty_rel: self.combined.uncertainty_rel,
            ring_period_s: self.ring_period_s.unwrap_or(0.0),
            filter_window_s: self.filter_window_s,
            reference: self.reference.clone(),
            consistent: self.consistent,
            blastlab_version: crate::VERSION.into(),
            shots: self.shots.clone(),
            rod: None,
        }
    }

    /// The newest shot's date.
    pub fn newest_date(&self) -> Option<String> {
        self.dates.iter().max().cloned()
    }

    /// The fit as `calibrate --json` gives it (without `saved`).
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        let all = &self.combined;
        let shots: Vec<_> = self
            .shots
            .iter()
            .map(|s| json!({"shot_id": s.shot_id, "factor_pa_per_v": s.factor_pa_per_v, "lag_s": s.lag_s, "residual_rel": s.residual_rel, "agrees": s.agrees}))
            .collect();
        json!({
            "rod_id": self.rod_id,
            "factor_pa_per_v": all.factor_pa_per_v,
            "uncertainty_rel": all.uncertainty_rel,
            "uncertainty": {
                "spread_rel": all.spread_rel,
                "fit_choices_rel": all.systematic_rel,
                "references_rel": all.references_rel,
            },
            "other_reference": all.other_reference.as_ref().map(|(n, f)| json!({"channel": n, "factor_pa_per_v": f})),
            "ring_period_s": self.ring_period_s,
            "filter_window_s": self.filter_window_s,
            "per_shot": shots,
            "consistent": self.consistent,
            "warnings": self.warnings,
        })
    }

    /// Store the calibration in `dir` ([`super::store::save`]), dated `date` or else the
    /// newest shot's date; its path.
    pub fn save(
        &self,
        dir: &std::path::Path,
        date: Option<&str>,
    ) -> Result<std::path::PathBuf, super::store::StoreError> {
        use super::store::StoreError;
        let date = match date {
            Some(d) => d.to_string(),
            None => self.newest_date().ok_or(StoreError::NoDate)?,
        };
        if !super::store::is_date(&date) {
            return Err(StoreError::BadDate(date));
        }
        super::store::save(dir, &self.calibration(date))
    }
}

/// Condition and fit each direct shot on `rod` against `reference` (Sec 5.3.3), and combine
/// them ([`combine`]). Shots are conditioned in parallel; the result keeps their order.
///
/// ```
/// use blastlab::calibration::fit::{fit_rod, DirectShot};
/// use blastlab::dsp::window::Window;
/// use blastlab::record::read_record;
/// // the bundled campaign's three direct shots: the rod's factor against P2 within 1% of
/// // the one the twin built them with (fixtures/twin/D01.truth.json: 613059.87 Pa/V)
/// let made: Vec<_> = ["D01.csv", "D02.h5", "D03.mcap"]
///     .iter()
///     .map(|f| read_record(format!("fixtures/twin/{f}").as_ref()).map(|l| l.record))
///     .collect::<Result<_, _>>()?;
/// let shots: Vec<DirectShot> = made
///     .iter()
///     .map(|r| DirectShot { record: r, file: "fixture", sha256: "-" })
///     .collect();
/// let fit = fit_rod(&shots, "R1", "P2", Window::Auto, None)?;
/// assert!((fit.combined.factor_pa_per_v / 613059.87 - 1.0).abs() < 0.01);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn fit_rod(
    shots: &[DirectShot],
    rod: &str,
    reference: &str,
    window: crate::dsp::window::Window,
    gauge_delay_s: Option<f64>,
) -> Result<RodFit, CalibrationError> {
    if shots.is_empty() {
        return Err(CalibrationError::NoShots);
    }
    if window == crate::dsp::window::Window::Calibration {
        return Err(CalibrationError::CalibrationWindow);
    }
    check_shots(shots, rod)?;
    let fitted = fit_each(shots, reference, window, gauge_delay_s)?;
    let per_shot: Vec<ShotFactor> = fitted.iter().map(|f| f.0.clone()).collect();
    let mut all = combine(&per_shot).ok_or(CalibrationError::NoShots)?;
    // every shot fitted against the other reference too: their mean beside
    let others: Vec<(&str, f64)> = fitted.iter().filter_map(|f| f.3).collect();
    if others.len() == fitted.len() {
        let name = others[0].0;
        if others.iter().all(|o| o.0 == name) {
            let m = others.iter().map(|o| o.1).sum::<f64>() / others.len() as f64;
            all = all.with_other_reference(name, m);
        }
    }
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let rings: Vec<f64> = fitted.iter().filter_map(|f| f.1).collect();
    let windows: Vec<f64> = fitted.iter().map(|f| f.2).collect();
    let dates = shots
        .iter()
        .filter_map(|s| s.record.meta.get("date").map(|v| v.to_string()))
        .map(|d| d.get(..10).unwrap_or(&d).to_string())
        .collect();
    let (warnings, consistent) = combined_warnings(&all, reference);
    let rows = per_shot
        .iter()
        .zip(shots)
        .zip(&all.agrees)
        .map(|((f, s), ok)| super::store::SourceShot {
            shot_id: s.record.shot_id(),
            file: s.file.to_string(),
            sha256: s.sha256.to_string(),
            factor_pa_per_v: f.factor_pa_per_v,
            lag_s: f.lag_s,
            residual_rel: f.residual_rel,
            agrees: *ok,
        })
        .collect();
    Ok(RodFit {
        rod_id: rod.to_string(),
        reference: reference.to_string(),
        ring_period_s: mean(&rings),
        filter_window_s: mean(&windows).unwrap_or(0.0),
        combined: all,
        shots: rows,
        dates,
        consistent,
        warnings,
    })
}

/// Every shot once, direct, and on the rod `rod` (a shot that names no rod is taken).
fn check_shots(shots: &[DirectShot], rod: &str) -> Result<(), CalibrationError> {
    for (i, s) in shots.iter().enumerate() {
        let r = s.record;
        if let Some(first) = shots[..i]
            .iter()
            .find(|o| o.record.shot_id() == r.shot_id())
        {
            return Err(CalibrationError::Duplicate {
                shot: r.shot_id(),
                a: first.file.to_string(),
                b: s.file.to_string(),
            });
        }
        if r.shot_kind() != crate::record::ShotKind::Direct {
            return Err(CalibrationError::NotDirect {
                file: s.file.to_string(),
                shot: r.shot_id(),
                kind: r.kind(),
            });
        }
        if let Some(found) = r.meta.get("rod_id").map(|v| v.to_string()) {
            if found != rod {
                return Err(CalibrationError::WrongRod {
                    file: s.file.to_string(),
                    shot: r.shot_id(),
                    found,
                    rod: rod.to_string(),
                });
            }
        }
    }
    Ok(())
}

/// One shot fitted: its factor, its ring period, its filter window and, when it has the
/// other pressure channel, the factor against that one.
type One = (ShotFactor, Option<f64>, f64, Option<(&'static str, f64)>);

/// Each shot conditioned and fitted against `reference` (and the other pressure channel
/// beside), the shots on both cores.
fn fit_each(
    shots: &[DirectShot],
    reference: &str,
    window: crate::dsp::window::Window,
    gauge_delay_s: Option<f64>,
) -> Result<Vec<One>, CalibrationError> {
    use rayon::prelude::*;
    shots
        .par_iter()
        .map(|s| {
            let opts = crate::dsp::condition::ConditionOptions {
                window,
                reference: reference.to_string(),
                ..Default::default()
            };
            let c = crate::dsp::condition::condition(s.record, &opts).map_err(|source| {
                CalibrationError::Condition {
                    file: s.file.to_string(),
                    source,
                }
            })?;
            let f = fit_shot(&c, reference, gauge_delay_s).map_err(|e| CalibrationError::Shot {
                file: s.file.to_string(),
                source: Box::new(e),
            })?;
            // the other pressure channel beside (P1 for P2, P2 for P1), when the shot has it
            let other = [FACE_CHANNEL, UPSTREAM_CHANNEL]
                .into_iter()
                .find(|o| *o != reference && c.pressure(o).is_some())
                .and_then(|o| {
                    fit_shot(&c, o, gauge_delay_s)
                        .ok()
                        .map(|f| (o, f.factor_pa_per_v))
                });
            Ok((f, c.ring.map(|r| r.period_s), c.window_s, other))
        })
        .collect::<Result<_, CalibrationError>>()
}

/// The combined factor's warnings (an uncertainty above a consistent calibration's, the
/// two references disagreeing beyond the fit's allowance) and whether it is consistent.
fn combined_warnings(all: &Combined, reference: &str) -> (Vec<String>, bool) {
    let mut warnings = Vec::new();
    // consistent: every shot agrees with the others, and the factor is known well enough
    let limit = super::store::CONSISTENT_UNCERTAINTY;
    if all.uncertainty_rel > limit {
        warnings.push(format!(
            "the factor's uncertainty is +-{:.1}%, above the {:.0}% a consistent calibration may have: look at the shots (a dead or clipped reference, a misread arrival) before using it",
            100.0 * all.uncertainty_rel,
            100.0 * limit
        ));
    }
    let consistent = all.agrees.iter().all(|x| *x) && all.uncertainty_rel <= limit;
    if let Some((name, f)) = &all.other_reference {
        let d = f / all.factor_pa_per_v - 1.0;
        let allowed = (2.0 * all.spread_rel.hypot(all.systematic_rel)).max(REFERENCES_AGREE);
        if d.abs() > allowed {
            warnings.push(format!(
                "the factors against {reference} ({:.5e} Pa/V) and against {name} ({f:.5e} Pa/V) differ by {:+.2}%, beyond the {:.2}% the fit allows: check both transducers' sensitivities and positions",
                all.factor_pa_per_v,
                100.0 * d,
                100.0 * allowed
            ));
        }
    }
    (warnings, consistent)
}

/// [`fit_rod_files`] on the rod `rod` as described in `rods_dir` (else the default folder,
/// [`crate::lab::rods::resolve`]): its gauges' lag behind the face from its description. When the
/// rod is unknown, a shot on another rod is the error said first (it says more).
pub fn fit_named_rod(
    files: &[std::path::PathBuf],
    rod: &str,
    reference: &str,
    window: crate::dsp::window::Window,
    rods_dir: Option<&std::path::Path>,
) -> Result<RodFit, CalibrationError> {
    match crate::lab::rods::resolve(rod, rods_dir) {
        Ok(r) => fit_rod_files(files, rod, reference, window, Some(r.rod().gauge_delay_s())),
        Err(e) => {
            fit_rod_files(files, rod, reference, window, None)?;
            Err(e.into())
        }
    }
}

/// [`fit_rod`] on record files: each read (any layout) and hashed for the calibration's
/// provenance.
pub fn fit_rod_files(
    files: &[std::path::PathBuf],
    rod: &str,
    reference: &str,
    window: crate::dsp::window::Window,
    gauge_delay_s: Option<f64>,
) -> Result<RodFit, CalibrationError> {
    if window == crate::dsp::window::Window::Calibration {
        return Err(CalibrationError::CalibrationWindow);
    }
    let mut recs = Vec::new();
    for path in files {
        let pending = crate::provenance::PendingSha256::start(path);
        let record = crate::record::read_record(path)?.record;
        let sha = crate::record::wait_digest(pending, path)?;
        recs.push((record, path.display().to_string(), sha));
    }
    let shots: Vec<DirectShot> = recs
        .iter()
        .map(|(r, f, s)| DirectShot {
            record: r,
            file: f,
            sha256: s,
        })
        .collect();
    fit_rod(&shots, rod, reference, window, gauge_delay_s)
}
