//! Each figure of a reduction with its uncertainty (issue 52): the sources named, each one's
//! share, and the expanded uncertainty `U` at k = 2 (about 95% for a normal spread).
//!
//! Sources, and where each is read (a source the lab did not state is listed as missing,
//! never taken as zero):
//! - **P1's sensitivity**: `channel.P1.sensitivity_u_rel`, the relative *standard* uncertainty
//!   of the transducer-and-amplifier sensitivity (a maker's tolerance of +-T% with no stated
//!   distribution is T / sqrt 3). Scales the applied peak and impulse; the duration not.
//! - **the rod factor**: the calibration's relative standard uncertainty (its shots' spread,
//!   its fit's choices, its references: [`crate::calibration::fit`]). A factor given by hand
//!   states none: its term is zero, and the budget says so.
//! - **the gauges' sensitivity**: `channel.SGk.sensitivity_u_rel` (else the rod's
//!   `gauge_sensitivity_u_rel`): how far each gauge's sensitivity may have moved since the
//!   shots the rod was calibrated on (temperature, drift); the mean of n kept gauges moves
//!   by `sqrt(sum u_k^2) / n`. The gauges left out by the health checks add their own term
//!   ([`crate::dsp::health`]).
//! - **noise**: each channel's own, read from the record's quiet part with its correlation
//!   ([`crate::dsp::noise`]): the peak's noise is that of the samples it is read over, an
//!   impulse's that of the sum over its phase, the plateau's that of its median (sqrt(pi/2)
//!   times the mean's, the median's efficiency for a normal spread).
//! - **quantisation**: the converter's step (`channel.NAME.adc_lsb_v`, else found from the
//!   quiet samples' steps), `q / sqrt 12` a sample; only the part the quiet part's noise does
//!   not already hold enters (a noise larger than the step holds it all).
//! - **baseline**: the quiet part's mean, known to the noise of a mean over it; shifts a
//!   level by itself, an impulse by itself times the phase's duration.
//! - **the ring window**: the moving average's length, known to the shot's ring period's
//!   uncertainty ([`crate::dsp::ring_period`]); its effect found by running the figures at
//!   one sample longer and shorter (a central difference).
//! - **arrival**: the applied phase starts at the sample of its front's halfway crossing,
//!   which lies anywhere within that sample (uniform: `dt / sqrt 12`).
//! - **the peak's reading** (a bias of the method, not noise): the applied peak is read under
//!   a 4.8 us average; the raw maximum (the transducer's ring on it) and the decay
//!   extrapolated back to the front past the ring ([`super::peak_past_the_ring`]) are the
//!   same peak read otherwise. The truth is taken to lie within the widest spread `h` of
//!   these readings about the reported one (rectangular: `h / sqrt 3`). On the twin's
//!   nozzle blasts the averaged reading is 2.3% under the face's true peak and the raw
//!   maximum 1% over it; no noise term covers that.
//!
//! - **the filter's reading** (a bias of the method): the transmitted figures are read on
//!   the gauge mean averaged over the ring period, which smooths the face's stress and, on
//!   a rod of more than one mode, leaves part of its ring (a rectangular pulse reads about
//!   1% over its true peak on the twin's rod). The same figures read on the history averaged
//!   twice differ from once by `h`. For the **plateau** (a mean over its band, where the ring
//!   averages out) `h` is the second smoothing's estimate of what the first did, not a
//!   bound of it, and is taken as one standard uncertainty. For the **transmitted peak** and
//!   the **enhancement ratio** (whose numerator is the largest stress after the plateau) `h`
//!   is a bound, taken as a rectangle of half-width `h` (`h / sqrt 3`, as the peak's reading
//!   above): at a maximum the two effects of the filter have opposite signs (the smoothing
//!   lowers it, the residual ring the maximum picks out raises it), so once reads the truth
//!   to within the larger of the two, while the second pass takes the smoothing again and
//!   removes the ring, the two adding to `h`. On the twin's 200 coverage shots
//!   (`tests/uncertainty.rs`) the ratio's error (its scales cancel) lay within `h` and
//!   twice its other terms on 196; with `h` as a standard uncertainty the ratio's k = 2
//!   interval had covered every shot.
//! - **the plateau's end**: for a pulse that falls after its plateau, the largest stress
//!   after it (the enhancement ratio's numerator) is the plateau band's edge read on the
//!   first sample out of it, anywhere within that sample's fall (rectangular).
//!
//! Propagation: **linear** (the default: each source's standard uncertainty times the
//! figure's sensitivity to it, in quadrature; sensitivities are exact for the scale sources,
//! closed forms for the noise and the baseline, a central difference for the window), or a
//! **Monte Carlo** over the record's own reduction ([`Method::MonteCarlo`]): every stated
//! source drawn at once (scales and offsets from normals, the noise as a new realisation of
//! the record's own quiet part added to the channel, the arrival and the peak's reading from
//! their rectangles), the figures read again from the perturbed histories exactly as the
//! reduction reads them, and `U` twice the draws' root-mean-square deviation from the
//! reported value (their spread and, where the sources push a figure one way, their bias).
//! The Monte Carlo is the
//! one to trust where a figure is not linear in its sources (the duration's zero crossing
//! under noise, a plateau whose end moves); the budget's shares are the linear ones in both.

use crate::analysis::pulse::{positive_phase_from, transmitted_pulse};
use crate::dsp::moving_average::moving_average;
use crate::dsp::noise;
use crate::numerics::rng::SplitMix64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

mod instruments;
mod monte_carlo;
mod reading;
pub use instruments::{Instruments, Stated};
use monte_carlo::monte_carlo;
pub use reading::{above, text, two_significant, verdicts, Verdicts};

/// The coverage factor of every stated `U`.
pub const K: f64 = 2.0;

/// The channel attribute of a sensitivity's relative standard uncertainty.
pub const SENSITIVITY_U: &str = "sensitivity_u_rel";
/// The channel attribute of the converter's step in volts.
pub const ADC_LSB: &str = "adc_lsb_v";

/// How the sources are carried to the figures (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    #[default]
    Linear,
    /// `draws` draws of every source, seeded (the same record gives the same `U`).
    MonteCarlo { draws: usize, seed: u64 },
}

/// The Monte Carlo's draws when none are asked for: `U` to about 2% (its relative standard
/// error is 1 / sqrt(2 draws)).
pub const DEFAULT_DRAWS: usize = 1000;
/// The most draws a reduction takes: each reads the figures again, about 0.75 ms a draw on
/// a 10 000-sample record (1000 draws: 0.8 s whole process), so 20 000 draws are about 15 s.
pub const MAX_DRAWS: usize = 20_000;

impl Method {
    /// `linear`, `mc` or `mc:N` (N draws, 100 to [`MAX_DRAWS`]).
    pub fn parse(text: &str) -> Result<Method, String> {
        let t = text.trim();
        match t {
            "linear" => Ok(Method::Linear),
            "mc" | "montecarlo" | "monte-carlo" => Ok(Method::MonteCarlo {
                draws: DEFAULT_DRAWS,
                seed: 52,
            }),
            _ => {
                let n = t
                    .strip_prefix("mc:")
                    .ok_or_else(|| format!("{t:?}: expected linear, mc or mc:DRAWS"))?;
                let draws: usize = n
                    .parse()
                    .map_err(|_| format!("{t:?}: the draws {n:?} are not a whole number"))?;
                if !(100..=MAX_DRAWS).contains(&draws) {
                    return Err(format!(
                        "{t:?}: {draws} draws; expected 100 to {MAX_DRAWS} (U to 7% at 100, 0.5% at 20 000)"
                    ));
                }
                Ok(Method::MonteCarlo { draws, seed: 52 })
            }
        }
    }

    fn describe(self) -> String {
        match self {
            Method::Linear => "linear (each source times the figure's sensitivity to it, in quadrature)".into(),
            Method::MonteCarlo { draws, .. } => format!(
                "Monte Carlo over the record's own reduction ({draws} draws of every source; the shares are the linear budget's)"
            ),
        }
    }
}

/// One source's part in a figure's uncertainty.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Term {
    pub source: String,
    /// The figure's standard uncertainty from this source alone, in the figure's unit.
    pub value: f64,
    /// Its share of the figure's variance (the shares of a figure sum to 1).
    pub share: f64,
    /// The source's own size and where it was read.
    pub basis: String,
}

/// A figure's value, its expanded uncertainty and its budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FigureBudget {
    /// The figure's key in `reduce --json` (`applied.peak_pa`, ...).
    pub figure: String,
    pub value: f64,
    /// `U` at k = [`K`].
    pub expanded: f64,
    pub terms: Vec<Term>,
    /// Sources that would enter but were not stated (not taken as zero: `U` is then a lower
    /// bound).
    pub missing: Vec<String>,
}

/// Every figure's budget.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Budget {
    pub k: f64,
    pub method: String,
    pub figures: Vec<FigureBudget>,
}

impl Budget {
    /// The budget of the figure `key`.
    pub fn figure(&self, key: &str) -> Option<&FigureBudget> {
        self.figures.iter().find(|f| f.figure == key)
    }
    /// `U` of the figure `key`.
    pub fn expanded(&self, key: &str) -> Option<f64> {
        self.figure(key).map(|f| f.expanded)
    }
}

/// The figures' keys.
pub mod keys {
    pub const APPLIED_PEAK: &str = "applied.peak_pa";
    pub const APPLIED_IMPULSE: &str = "applied.impulse_pa_s";
    pub const APPLIED_DURATION: &str = "applied.positive_duration_s";
    pub const PLATEAU: &str = "transmitted.plateau_pa";
    pub const TRANSMITTED_PEAK: &str = "transmitted.peak_pa";
    pub const TRANSMITTED_IMPULSE: &str = "transmitted.impulse_pa_s";
    pub const ENHANCEMENT: &str = "transmitted.enhancement_ratio";
    pub const IMPULSE_RATIO: &str = "impulse_ratio";
    pub const FACTOR: &str = "calibration.factor_pa_per_v";
}

/// The histories and the choices a shot's figures are read from: what [`super::shot`] reads
/// them from, so that [`Setup::figures`] of the unperturbed histories is the reduction's own.
#[derive(Debug, Clone)]
pub struct Setup<'a> {
    pub fs: f64,
    /// P1 in pascals, its baseline removed.
    pub p1: &'a [f64],
    /// The sample the applied phase starts at and the face's front (fractional sample).
    pub start: usize,
    pub front: f64,
    /// The unfiltered gauge mean in volts (empty for none) and the factor.
    pub gauges_v: &'a [f64],
    /// The reduction's own filtered, calibrated gauge mean (the moving average of
    /// `gauges_v` over `window`, times `factor`; empty when it has none): read as it is
    /// where the figures are the reduction's, not filtered again.
    pub filtered_pa: &'a [f64],
    pub factor: f64,
    /// The moving average's length in samples.
    pub window: f64,
    /// The end of the quiet part (where the transmitted pulse is searched from).
    pub quiet_end: usize,
}

/// The figures a budget is made for (the transmitted ones absent without gauges).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    pub applied_peak: f64,
    pub applied_impulse: f64,
    pub applied_duration: f64,
    pub transmitted: Option<TransmittedFigures>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransmittedFigures {
    pub plateau: Option<f64>,
    pub peak: f64,
    pub impulse: f64,
    pub enhancement: Option<f64>,
    /// Samples of the transmitted phase and of the plateau's median, and one past the
    /// phase's last sample.
    pub phase_samples: usize,
    pub phase_end: usize,
    pub plateau_samples: usize,
    /// When the stress after the plateau is largest on its first sample out of the band
    /// (it falls): the fall over that sample (Pa), else 0.
    pub exit_step: f64,
}

impl Figures {
    fn impulse_ratio(&self) -> Option<f64> {
        self.transmitted.map(|t| t.impulse / self.applied_impulse)
    }
}

impl Setup<'_> {
    /// The applied figures of `p1` (the reduction's: [`super::applied`]).
    fn applied(&self, p1: &[f64]) -> Option<(f64, f64, f64)> {
        let dt = 1.0 / self.fs;
        let phase = positive_phase_from(p1, self.start, dt)?;
        let peak = super::read_peak(
            &p1[self.start..phase.end],
            self.front - self.start as f64,
            self.fs,
        );
        Some((peak, phase.impulse, phase.duration))
    }

    /// The transmitted figures of the gauge mean `g` (V) under the window `window`
    /// (samples) and the factor `factor`.
    fn transmitted(
        &self,
        g: &[f64],
        window: f64,
        factor: f64,
        applied_peak: f64,
    ) -> Option<TransmittedFigures> {
        if g.is_empty() {
            return None;
        }
        let filtered: Vec<f64> = moving_average(g, window)
            .into_iter()
            .map(|v| v * factor)
            .collect();
        Setup {
            window,
            ..self.clone()
        }
        .read_transmitted(&filtered, applied_peak)
    }

    /// The transmitted figures of the filtered, calibrated history `filtered` (Pa).
    fn read_transmitted(&self, filtered: &[f64], applied_peak: f64) -> Option<TransmittedFigures> {
        let ring = self.window.round().max(1.0) as usize;
        let tp = transmitted_pulse(
            filtered,
            self.quiet_end.min(filtered.len()),
            1.0 / self.fs,
            ring,
            applied_peak,
        )?;
        let plat = tp.plateau.ok();
        // the largest stress after the plateau, when it is the plateau's first sample out
        // of the band (a falling pulse): the band's edge read on one sample of the fall
        let exit_step = plat.map_or(0.0, |p| {
            let (hi, end) = (p.hi.min(tp.phase.end), tp.phase.end);
            let first_is_largest =
                hi > 0 && hi < end && filtered[hi..end].iter().all(|v| *v <= filtered[hi]);
            if first_is_largest {
                (filtered[hi] - filtered[hi - 1]).abs()
            } else {
                0.0
            }
        });
        Some(TransmittedFigures {
            plateau: plat.map(|p| p.level),
            peak: tp.phase.peak,
            impulse: tp.phase.impulse,
            enhancement: tp.enhancement_ratio,
            phase_samples: tp.phase.end - tp.phase.arrival,
            phase_end: tp.phase.end,
            plateau_samples: plat.map_or(0, |p| p.hi - p.lo),
            exit_step,
        })
    }

    /// The setup over the samples the figures `f` are read from: each history up to its
    /// phase's end and a margin (a quarter of the phase, at least 256 samples, and the
    /// moving average's reach), so that a long record's quiet tail is not filtered again for
    /// every source. The figures read from it are the same.
    fn around(&self, f: &Figures) -> Setup<'_> {
        let dt = 1.0 / self.fs;
        let margin = |phase: usize| (phase / 4).max(256) + 2 * self.window.ceil() as usize + 2;
        let n_app = (f.applied_duration / dt).round() as usize;
        let p1_end = (self.start + n_app + margin(n_app)).min(self.p1.len());
        let g_end = f.transmitted.map_or(self.gauges_v.len(), |t| {
            (t.phase_end + margin(t.phase_samples)).min(self.gauges_v.len())
        });
        Setup {
            p1: &self.p1[..p1_end],
            gauges_v: &self.gauges_v[..g_end],
            filtered_pa: &self.filtered_pa[..g_end.min(self.filtered_pa.len())],
            ..self.clone()
        }
    }

    /// The shot's figures from its own histories.
    pub fn figures(&self) -> Option<Figures> {
        let (peak, impulse, duration) = self.applied(self.p1)?;
        Some(Figures {
            applied_peak: peak,
            applied_impulse: impulse,
            applied_duration: duration,
            transmitted: if self.filtered_pa.len() == self.gauges_v.len()
                && !self.filtered_pa.is_empty()
            {
                self.read_transmitted(self.filtered_pa, peak)
            } else {
                self.transmitted(self.gauges_v, self.window, self.factor, peak)
            },
        })
    }
}

/// What else a budget takes: the calibration, the gauges left out, the ring's uncertainty.
#[derive(Debug, Clone, PartialEq)]
pub struct Context<'a> {
    pub instruments: &'a Instruments,
    /// The factor's relative standard uncertainty and where it came from (None: given by
    /// hand, stated as zero).
    pub factor_u_rel: Option<f64>,
    pub factor_source: &'a str,
    /// The gauges left out by the health checks, relative ([`crate::dsp::health`]).
    pub dropped_gauges_rel: f64,
    /// The ring period's standard uncertainty (s), when the shot's ring was found.
    pub ring_u_s: Option<f64>,
}

/// A figure's terms before their shares.
struct Terms {
    key: &'static str,
    value: f64,
    terms: Vec<(String, f64, String)>,
    missing: Vec<String>,
}

impl Terms {
    fn new(key: &'static str, value: f64) -> Terms {
        Terms {
            key,
            value,
            terms: Vec::new(),
            missing: Vec::new(),
        }
    }
    fn add(&mut self, source: &str, u: f64, basis: impl Into<String>) {
        self.terms.push((source.to_string(), u.abs(), basis.into()));
    }
    fn missing(&mut self, what: impl Into<String>) {
        self.missing.push(what.into());
    }
    fn combined(&self) -> f64 {
        self.terms.iter().map(|t| t.1 * t.1).sum::<f64>().sqrt()
    }
    fn finish(self, u: f64) -> FigureBudget {
        let var: f64 = self.terms.iter().map(|t| t.1 * t.1).sum();
        FigureBudget {
            figure: self.key.to_string(),
            value: self.value,
            expanded: K * u,
            terms: self
                .terms
                .into_iter()
                .map(|(source, value, basis)| Term {
                    share: if var > 0.0 { value * value / var } else { 0.0 },
                    source,
                    value,
                    basis,
                })
                .collect(),
            missing: self.missing,
        }
    }
}

fn pct(v: f64) -> String {
    format!("{:.3}%", 100.0 * v)
}

/// The standard uncertainties of the sources, as they act on the histories.
struct Sources {
    p1_sens: Option<f64>,
    factor: f64,
    gauges: Option<f64>,
    dropped: f64,
    p1_noise: f64,
    p1_quant: f64,
    p1_base: f64,
    g_quant_pa: f64,
    g_base_pa: f64,
    window: f64,
    /// The peak's reading: the rectangle's half-width (Pa).
    reading: f64,
    /// The filter's reading of the plateau (one standard uncertainty), the transmitted
    /// peak and the enhancement (each a rectangle's half-width): module doc.
    filter: [f64; 3],
}

/// The budget of every figure of the shot (module doc), by `method`.
pub fn budget(setup: &Setup, ctx: &Context, method: Method) -> Option<Budget> {
    let nominal = setup.figures()?;
    let whole = setup;
    let around = whole.around(&nominal);
    // the shorter span only where it reads the same figures (it does unless a later pulse
    // outgrows the shot's own)
    let setup = if around.figures() == Some(nominal) {
        &around
    } else {
        whole
    };
    let fs = setup.fs;
    let dt = 1.0 / fs;
    let q_end = setup.quiet_end.min(setup.p1.len());
    let p1q = &setup.p1[..q_end];
    let quiet_known = q_end >= crate::dsp::quiet::MIN_QUIET;
    let inst = ctx.instruments;

    // the sources' sizes
    let smooth = (super::TRANSDUCER_SMOOTH_S * fs).round().max(1.0) as usize;
    let p1n = noise::Noise::of(p1q);
    let p1_sigma = p1n.sum_std(1);
    let p1_lsb_pa = match (&inst.p1_lsb_v, inst.p1_pa_per_v) {
        (Some(l), Some(s)) => Some(l.value * s.abs()),
        _ => None,
    };
    let unseen = |q: f64, sigma: f64| ((q * q / 12.0) - sigma * sigma).max(0.0).sqrt();
    let p1_quant = p1_lsb_pa.map_or(0.0, |q| unseen(q, p1_sigma));
    let (g_rel, g_missing) = inst.gauge_mean();
    let gq: Vec<f64> = setup
        .gauges_v
        .iter()
        .take(q_end)
        .map(|v| v * setup.factor)
        .collect();
    let gn = noise::Noise::of(&gq);
    let g_sigma = gn.sum_std(1);
    let n_g = inst.gauge_sensitivity.len().max(1) as f64;
    let g_quant_pa = inst.gauge_lsb_v.as_ref().map_or(0.0, |l| {
        unseen(l.value * setup.factor.abs() / n_g.sqrt(), g_sigma)
    });
    let window_u = ctx.ring_u_s.map_or(0.0, |u| u * fs);
    let seg_end = positive_phase_from(setup.p1, setup.start, dt).map_or(setup.p1.len(), |p| p.end);
    let seg = &setup.p1[setup.start..seg_end];
    let raw_max = seg.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let past_ring = super::peak_past_the_ring(seg, setup.front - setup.start as f64, fs);
    let reading = [raw_max, past_ring]
        .into_iter()
        .filter(|v| v.is_finite())
        .map(|v| (v - nominal.applied_peak).abs())
        .fold(0.0, f64::max);
    let mut src = Sources {
        p1_sens: inst.p1_sensitivity.as_ref().map(|s| s.value),
        factor: ctx.factor_u_rel.unwrap_or(0.0),
        gauges: g_rel,
        dropped: ctx.dropped_gauges_rel,
        p1_noise: p1_sigma,
        p1_quant,
        p1_base: p1n.mean_std(q_end),
        g_quant_pa,
        g_base_pa: gn.mean_std(q_end),
        window: window_u,
        reading,
        filter: [0.0; 3],
    };

    // the linear budget
    let mut out = Vec::new();
    let duration_slope = end_slope(setup.p1, seg_end, fs);
    {
        let a = &nominal;
        let mut peak = Terms::new(keys::APPLIED_PEAK, a.applied_peak);
        let mut imp = Terms::new(keys::APPLIED_IMPULSE, a.applied_impulse);
        let mut dur = Terms::new(keys::APPLIED_DURATION, a.applied_duration);
        match (&inst.p1_sensitivity, src.p1_sens) {
            (Some(s), Some(u)) => {
                let basis = format!("{} ({})", pct(u), s.from);
                peak.add("P1 sensitivity", u * a.applied_peak, basis.clone());
                imp.add("P1 sensitivity", u * a.applied_impulse, basis);
            }
            _ => {
                for t in [&mut peak, &mut imp] {
                    t.missing(format!(
                        "P1 sensitivity: not stated (channel.P1.{SENSITIVITY_U})"
                    ));
                }
            }
        }
        if quiet_known {
            let n_phase = ((a.applied_duration * fs).round() as usize).max(1);
            let basis = format!(
                "{:.0} Pa rms a sample over {q_end} quiet samples",
                src.p1_noise
            );
            peak.add(
                "P1 noise",
                p1n.mean_std(smooth.min(seg.len().max(1))),
                basis.clone(),
            );
            imp.add("P1 noise", dt * p1n.sum_std(n_phase), basis.clone());
            // the phase ends at the first sample at or below zero: under noise that comes
            // early, a bias of the rule (dsp::noise::first_passage) as well as a spread
            let (early, spread) =
                noise::first_passage(duration_slope * dt / src.p1_noise.max(1e-300));
            dur.add(
                "P1 noise",
                early.hypot(spread) * dt,
                format!("{basis}: the first crossing {early:.1} +- {spread:.1} samples early"),
            );
            let qb = p1_lsb_pa.map_or_else(
                || "no step stated or found".to_string(),
                |q| {
                    format!(
                        "step {:.1} Pa ({}): {}",
                        q,
                        inst.p1_lsb_v.as_ref().map_or("", |l| l.from.as_str()),
                        if src.p1_quant > 0.0 {
                            "larger than the noise"
                        } else {
                            "within the noise"
                        }
                    )
                },
            );
            peak.add(
                "P1 quantisation",
                src.p1_quant / (smooth as f64).sqrt(),
                qb.clone(),
            );
            imp.add(
                "P1 quantisation",
                dt * src.p1_quant * (n_phase as f64).sqrt(),
                qb,
            );
            let bb = format!("{:.1} Pa (the mean of {q_end} quiet samples)", src.p1_base);
            peak.add("P1 baseline", src.p1_base, bb.clone());
            imp.add("P1 baseline", src.p1_base * a.applied_duration, bb.clone());
            dur.add("P1 baseline", src.p1_base / duration_slope, bb);
        } else {
            for t in [&mut peak, &mut imp, &mut dur] {
                t.missing("P1 noise and baseline: the record has no quiet part to read them in");
            }
        }
        let ut = dt / 12f64.sqrt();
        let ab = format!("{:.2} us (a sample, uniform)", ut * 1e6);
        imp.add(
            "arrival",
            setup.p1.get(setup.start).copied().unwrap_or(0.0) * ut,
            ab.clone(),
        );
        dur.add("arrival", ut, ab);
        peak.add(
            "the peak's reading",
            src.reading / 3f64.sqrt(),
            format!(
                "+-{:.0} Pa: raw maximum {:.0} Pa, past the ring {:.0} Pa (rectangular)",
                src.reading, raw_max, past_ring
            ),
        );
        out.extend([peak, imp, dur]);
    }
    if let Some(t) = nominal.transmitted {
        let factor_basis = match ctx.factor_u_rel {
            Some(u) => format!("{} ({})", pct(u), ctx.factor_source),
            None => format!(
                "0: {} states no uncertainty (taken as exact; give a calibration to carry one)",
                ctx.factor_source
            ),
        };
        let rel_terms = |tm: &mut Terms, v: f64| {
            tm.add("rod factor", src.factor * v, factor_basis.clone());
            match src.gauges {
                Some(u) => tm.add(
                    "gauges' sensitivity",
                    u * v,
                    format!(
                        "{} for the mean of {} ({})",
                        pct(u),
                        inst.gauge_sensitivity.len(),
                        inst.gauge_sensitivity
                            .first()
                            .and_then(|g| g.1.as_ref())
                            .map_or("", |s| s.from.as_str())
                    ),
                ),
                None => tm.missing(format!(
                    "gauges' sensitivity: not stated for {} (channel.SGk.{SENSITIVITY_U} or the rod's gauge_sensitivity_u_rel)",
                    g_missing.join(", ")
                )),
            }
            if src.dropped > 0.0 {
                tm.add(
                    "gauges left out",
                    src.dropped * v,
                    format!("{} (the instruments' verdicts)", pct(src.dropped)),
                );
            }
        };
        let fq: Vec<f64> = if setup.filtered_pa.len() >= q_end {
            setup.filtered_pa[..q_end].to_vec()
        } else {
            moving_average(setup.gauges_v, setup.window)
                .into_iter()
                .take(q_end)
                .map(|v| v * setup.factor)
                .collect()
        };
        let f_sigma = noise::Noise::of(&fq).sum_std(1);
        let nb = format!(
            "{:.0} Pa rms a filtered sample over {q_end} quiet samples",
            f_sigma
        );
        // a long mean or sum of the filtered history is read from the raw one's noise
        // (dsp::noise: the moving average keeps a long sum)
        let nb_raw = format!(
            "{:.0} Pa rms a raw sample over {q_end} quiet samples",
            g_sigma
        );
        let bb = format!(
            "{:.1} Pa (the mean of {q_end} quiet samples)",
            src.g_base_pa
        );
        // the window's effect: the figures one sample longer and shorter
        let (wp, wm) = (
            setup.transmitted(
                setup.gauges_v,
                setup.window + 1.0,
                setup.factor,
                nominal.applied_peak,
            ),
            setup.transmitted(
                setup.gauges_v,
                (setup.window - 1.0).max(1.0),
                setup.factor,
                nominal.applied_peak,
            ),
        );
        // the filter's own reading: the figures of the history filtered once more (the
        // moving average's smoothing and the ring it leaves, taken again) against once
        let twice: Vec<f64> = if setup.filtered_pa.len() == setup.gauges_v.len() {
            setup.filtered_pa.iter().map(|v| v / setup.factor).collect()
        } else {
            moving_average(setup.gauges_v, setup.window)
        };
        let again = setup.transmitted(&twice, setup.window, setup.factor, nominal.applied_peak);
        let reading = |f: fn(&TransmittedFigures) -> Option<f64>, v: f64| -> f64 {
            again.as_ref().and_then(f).map_or(0.0, |a| (a - v).abs())
        };
        src.filter = [
            t.plateau.map_or(0.0, |p| reading(|x| x.plateau, p)),
            reading(|x| Some(x.peak), t.peak),
            t.enhancement.map_or(0.0, |r| reading(|x| x.enhancement, r)),
        ];
        let fb = |h: f64| {
            format!("{h:.4e}: the history filtered twice against once (an estimate of the filter's effect: one standard uncertainty)")
        };
        // at a maximum, a bound (module doc)
        let fb_max = |h: f64| {
            format!("{h:.4e}: the history filtered twice against once (at a maximum a bound of the filter's effect: rectangular)")
        };
        let wb = match ctx.ring_u_s {
            Some(u) => format!("{:.3} us (the ring period's)", u * 1e6),
            None => "0: no ring found on the shot (the window as chosen)".into(),
        };
        let slope = |f: fn(&TransmittedFigures) -> Option<f64>| -> f64 {
            match (wp.as_ref().and_then(f), wm.as_ref().and_then(f)) {
                (Some(a), Some(b)) => 0.5 * (a - b),
                _ => 0.0,
            }
        };
        if let Some(p) = t.plateau {
            let mut tm = Terms::new(keys::PLATEAU, p);
            rel_terms(&mut tm, p);
            if quiet_known {
                tm.add(
                    "gauges' noise",
                    (std::f64::consts::FRAC_PI_2).sqrt() * gn.mean_std(t.plateau_samples.max(1)),
                    nb_raw.clone(),
                );
                tm.add("gauges' baseline", src.g_base_pa, bb.clone());
            }
            tm.add(
                "gauges' quantisation",
                src.g_quant_pa / (t.plateau_samples.max(1) as f64).sqrt(),
                "the part of the step's noise the quiet part does not hold",
            );
            tm.add("ring window", slope(|x| x.plateau) * src.window, wb.clone());
            let h = reading(|x| x.plateau, p);
            tm.add("the filter's reading", h, fb(h));
            out.push(tm);
        }
        let mut pk = Terms::new(keys::TRANSMITTED_PEAK, t.peak);
        rel_terms(&mut pk, t.peak);
        let mut ti = Terms::new(keys::TRANSMITTED_IMPULSE, t.impulse);
        rel_terms(&mut ti, t.impulse);
        if quiet_known {
            pk.add("gauges' noise", f_sigma, nb.clone());
            pk.add("gauges' baseline", src.g_base_pa, bb.clone());
            ti.add(
                "gauges' noise",
                dt * gn.sum_std(t.phase_samples.max(1)),
                nb_raw.clone(),
            );
            ti.add(
                "gauges' baseline",
                src.g_base_pa * t.phase_samples as f64 * dt,
                bb.clone(),
            );
        }
        pk.add(
            "ring window",
            slope(|x| Some(x.peak)) * src.window,
            wb.clone(),
        );
        let h = reading(|x| Some(x.peak), t.peak);
        pk.add("the filter's reading", h / 3f64.sqrt(), fb_max(h));
        ti.add(
            "ring window",
            slope(|x| Some(x.impulse)) * src.window,
            wb.clone(),
        );
        out.push(pk);
        let ti_rel = ti.combined() / t.impulse.abs().max(f64::MIN_POSITIVE);
        out.push(ti);
        if let (Some(r), Some(p)) = (t.enhancement, t.plateau) {
            let mut tm = Terms::new(keys::ENHANCEMENT, r);
            if quiet_known {
                let after = f_sigma / p;
                let plat = r
                    * (std::f64::consts::FRAC_PI_2).sqrt()
                    * gn.mean_std(t.plateau_samples.max(1))
                    / p;
                tm.add("gauges' noise", after.hypot(plat), nb.clone());
                tm.add(
                    "gauges' baseline",
                    (1.0 - r).abs() * src.g_base_pa / p,
                    bb.clone(),
                );
            }
            tm.add("ring window", slope(|x| x.enhancement) * src.window, wb);
            let h = reading(|x| x.enhancement, r);
            tm.add("the filter's reading", h / 3f64.sqrt(), fb_max(h));
            if t.exit_step > 0.0 {
                tm.add(
                    "the plateau's end",
                    t.exit_step / p / 3f64.sqrt(),
                    format!(
                        "the stress after the plateau is the band's edge read on a sample of the fall ({:.0} Pa a sample; rectangular)",
                        t.exit_step
                    ),
                );
            }
            out.push(tm);
        }
        // the impulse ratio: the two impulses' relative uncertainties, independent
        if let Some(ratio) = nominal.impulse_ratio() {
            let ai = out
                .iter()
                .find(|x| x.key == keys::APPLIED_IMPULSE)
                .map_or(0.0, |x| x.combined() / nominal.applied_impulse.abs());
            let mut tm = Terms::new(keys::IMPULSE_RATIO, ratio);
            tm.add("applied impulse", ai * ratio, "its budget above");
            tm.add("transmitted impulse", ti_rel * ratio, "its budget above");
            if inst.p1_sensitivity.is_none() {
                tm.missing("P1 sensitivity: not stated");
            }
            if src.gauges.is_none() {
                tm.missing("gauges' sensitivity: not stated");
            }
            out.push(tm);
        }
    }
    // the rod factor itself
    let mut fac = Terms::new(keys::FACTOR, setup.factor);
    match ctx.factor_u_rel {
        Some(u) => fac.add(
            "calibration",
            u * setup.factor,
            format!("{} ({})", pct(u), ctx.factor_source),
        ),
        None => fac.add(
            "calibration",
            0.0,
            format!("0: {} states no uncertainty", ctx.factor_source),
        ),
    }
    out.push(fac);
    let mc = match method {
        Method::Linear => None,
        Method::MonteCarlo { draws, seed } => Some(monte_carlo(setup, &src, draws, seed)),
    };
    let figures = out
        .into_iter()
        .map(|t| {
            let u = match &mc {
                Some(m) => m.rms(t.key, t.value).unwrap_or_else(|| t.combined()),
                None => t.combined(),
            };
            t.finish(u)
        })
        .collect();
    Some(Budget {
        k: K,
        method: method.describe(),
        figures,
    })
}

/// The magnitude of P1's slope where its positive phase ends (Pa/s): a least-squares line
/// over the 128 samples about the crossing (205 us at 625 kHz: its slope known to about 3%
/// of a tube blast's under the transducer's noise, where 16 samples would leave it
/// uncertain by half); at least one pascal a second.
fn end_slope(p: &[f64], end: usize, fs: f64) -> f64 {
    let lo = end.saturating_sub(64);
    let hi = (end + 64).min(p.len());
    if hi < lo + 3 {
        return 1.0;
    }
    let (_, slope, _, _) = crate::dsp::quiet::line(&p[lo..hi]);
    (slope * fs).abs().max(1.0)
}

#[cfg(test)]
mod tests;
