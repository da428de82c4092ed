//! The conditioning of one shot record (seed Sec 5.3): every step of `dsp` in order.
//!
//! 1. Each channel to f64, its pre-trigger mean removed; AC-coupling droop undone if asked.
//! 2. Pressure channels to pascals by their sensitivity.
//! 3. The gauges' mean and, on ring-filtered bending components, the bending indicator.
//! 4. The transmitted front on the rod; the ring period from the spectrum of the gauge mean
//!    from that front on; the moving-average window = the ring period (or as given).
//! 5. The filtered gauge mean, and with a calibration factor the transmitted stress.
//! 6. Arrivals on the pressure channels (P2: incident and reflected shock).
//! 7. The Friedlander fit of the applied pressure (P1, else P2 after its reflected shock).

use super::arrival::{first_front, largest_jump, mean_std, Front};
use super::baseline::{pretrigger_mean, undo_ac_coupling, AC_COUPLING_TAU_S};
use super::friedlander::{self, Friedlander};
use super::gauges::{self, BENDING_FLAG};
use super::moving_average::moving_average;
use super::ring_period::{ring_period_under_load, RingEstimate, DEFAULT_BAND_HZ};
use crate::record::{ChannelKind, Record};
use rayon::prelude::*;

/// Why a record cannot be conditioned.
#[derive(Debug, thiserror::Error)]
pub enum DspError {
    /// A pressure channel lacks the sensitivity that turns its volts into pascals.
    #[error("channel {channel:?} is a pressure channel without sensitivity_pa_per_v; set it (blastlab import --set channel.{channel}.sensitivity_pa_per_v=...)")]
    NoSensitivity { channel: String },
    /// A channel named in the options is not in the record.
    #[error("no channel {channel:?} in the record (channels: {available})")]
    MissingChannel { channel: String, available: String },
    /// A channel named as a gauge is a pressure channel.
    #[error("channel {channel:?} is a pressure channel, not a strain gauge (the rod's gauges: {gauges})")]
    NotAGauge { channel: String, gauges: String },
    /// A gauge is named twice (it would weigh double in the mean).
    #[error("gauge {channel:?} is named twice; each gauge once")]
    RepeatedGauge { channel: String },
    /// The requested filter window is not a positive duration.
    #[error("filter window {window_s} s is not positive")]
    BadWindow { window_s: f64 },
}

/// How the moving-average window is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowChoice {
    /// The ring period found in the gauge signal (64 us if none stands out).
    Auto,
    /// A given window in seconds.
    Seconds(f64),
}

/// The pressure channel at the loaded face (RECORDS.md).
pub const FACE_CHANNEL: &str = "P1";

/// The window used when the spectrum shows no ring: the seed's measured 64 us.
pub const FALLBACK_WINDOW_S: f64 = 64e-6;
/// A ring must stand this far above the band's median power to set the window.
pub const MIN_PROMINENCE: f64 = 10.0;
/// The longest positive phase looked for (s).
pub const MAX_PHASE_S: f64 = 50e-3;
/// Samples taken as quiet when the record has no pre-trigger window.
pub const QUIET_FALLBACK: usize = 64;
/// Samples of gauge signal analysed for the ring (26 ms at 625 kHz).
pub const RING_SAMPLES: usize = 16384;

#[derive(Debug, Clone)]
pub struct ConditionOptions {
    pub window: WindowChoice,
    pub factor_pa_per_v: Option<f64>,
    pub undo_ac_coupling: bool,
    pub band_hz: (f64, f64),
    pub bending_flag: f64,
    /// The reference pressure for calibration (P2 by default).
    pub reference: String,
    /// The channels to average as the rod's gauges; None: every strain channel.
    pub gauges: Option<Vec<String>>,
    /// What the caller wants beyond the converted and filtered traces.
    pub products: Products,
    /// The pressure channels to convert (None: every one). A foam shot's reduction needs
    /// only P1; skipping the others skips their conversion and arrivals.
    pub pressures: Option<Vec<String>>,
}

impl Default for ConditionOptions {
    fn default() -> Self {
        ConditionOptions {
            window: WindowChoice::Auto,
            factor_pa_per_v: None,
            undo_ac_coupling: false,
            band_hz: DEFAULT_BAND_HZ,
            bending_flag: BENDING_FLAG,
            reference: "P2".into(),
            gauges: None,
            products: Products::ALL,
            pressures: None,
        }
    }
}

/// The products of the conditioning a caller can do without (each costs: the ring spectrum
/// three FFTs of up to 16384 samples, the bending two filtered components over the loading
/// window, the applied fit a Nelder-Mead simplex). A product not asked for is not computed:
/// `ring` is None, `applied` None, and the bending ratio 0 and not flagged (not measured).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Products {
    /// The ring period from the gauges' spectrum (also made when the window is `Auto`,
    /// which needs it).
    pub spectrum: bool,
    /// The bending indicator on the ring-filtered bending components (step 5).
    pub bending: bool,
    /// The Friedlander fit of the applied pressure (step 7).
    pub applied_fit: bool,
}

impl Products {
    pub const ALL: Products = Products {
        spectrum: true,
        bending: true,
        applied_fit: true,
    };
    /// The traces only (the window given or from the calibration).
    pub const TRACES: Products = Products {
        spectrum: false,
        bending: false,
        applied_fit: false,
    };
}

/// One converted pressure channel.
#[derive(Debug, Clone)]
pub struct PressureTrace {
    pub name: String,
    pub pa: Vec<f64>,
    /// The first shock (for P2 the incident one).
    pub arrival: Option<Front>,
    /// The reflected shock, looked for on every channel but the face's.
    pub reflected: Option<Front>,
}

/// The Friedlander fit of the applied pressure.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct AppliedFit {
    pub arrival_index: f64,
    pub params: Friedlander,
    pub impulse_pa_s: f64,
    /// ||form - data|| / ||data|| over the fitted positive phase.
    pub residual_rel: f64,
}

/// A conditioned record.
#[derive(Debug, Clone)]
pub struct Conditioned {
    pub fs: f64,
    pub trigger: i64,
    pub n: usize,
    pub pressures: Vec<PressureTrace>,
    pub gauge_names: Vec<String>,
    pub gauge_mean_v: Vec<f64>,
    pub gauge_filtered_v: Vec<f64>,
    pub transmitted_pa: Option<Vec<f64>>,
    pub rod_arrival: Option<Front>,
    pub ring: Option<RingEstimate>,
    pub window_s: f64,
    pub window_source: &'static str,
    pub bending_ratio: f64,
    pub bending_flagged: bool,
    pub applied: Option<AppliedFit>,
    /// Channels found saturated ([`super::clipping`]), with their clipped sides.
    pub clipped: Vec<(String, super::clipping::Clipping)>,
    pub notes: Vec<String>,
}

impl Conditioned {
    /// Time of a (fractional) sample index from the trigger.
    pub fn time(&self, index: f64) -> f64 {
        (index - self.trigger as f64) / self.fs
    }
    pub fn window_samples(&self) -> f64 {
        self.window_s * self.fs
    }
    pub fn pressure(&self, name: &str) -> Option<&PressureTrace> {
        self.pressures.iter().find(|p| p.name == name)
    }
}

/// Condition `record` (see the module doc).
///
/// ```
/// use blastlab::dsp::condition::{condition, ConditionOptions};
/// use blastlab::twin::synthetic::{shot, ShotSpec};
/// // a synthetic direct shot on a rod ringing at 64 us: the window is its ring period
/// let mut spec = ShotSpec::direct("D1", 1.0e6, 3);
/// spec.ring_period_s = 64e-6;
/// let (rec, truth) = shot(&spec);
/// let c = condition(&rec, &ConditionOptions::default())?;
/// assert!((c.window_s / truth.ring_period_s - 1.0).abs() < 0.02);
/// assert_eq!(c.window_source, "ring period from the spectrum");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn condition(record: &Record, opts: &ConditionOptions) -> Result<Conditioned, DspError> {
    let fs = record.sample_rate_hz();
    let trigger = record.trigger_sample();
    let n = record.n_samples();
    let mut notes = Vec::new();
    if let WindowChoice::Seconds(w) = opts.window {
        if !(w > 0.0 && w.is_finite()) {
            return Err(DspError::BadWindow { window_s: w });
        }
    }
    for c in &record.channels {
        if c.kind == ChannelKind::Pressure && c.unit == "V" && c.sensitivity_pa_per_v.is_none() {
            return Err(DspError::NoSensitivity {
                channel: c.name.clone(),
            });
        }
    }
    // 3 (first, as it decides what else is needed): which channels are the gauges
    let gauge_idx = gauge_channels(record, opts)?;
    let gauge_names: Vec<String> = gauge_idx
        .iter()
        .map(|&i| record.channels[i].name.clone())
        .collect();
    let baseline_of = |c: &crate::record::Channel| pretrigger_mean(&c.samples, trigger);
    // 1-2: pressure channels to f64 pascals, baseline removed, in parallel
    let pressure_idx: Vec<usize> = (0..record.channels.len())
        .filter(|&i| record.channels[i].kind == ChannelKind::Pressure && !gauge_idx.contains(&i))
        .filter(|&i| {
            opts.pressures
                .as_ref()
                .is_none_or(|w| w.iter().any(|n| *n == record.channels[i].name))
        })
        .collect();
    // saturated channels: their extremes are not measured (a clipped P1 understates the
    // applied peak, a clipped gauge the transmitted stress)
    // (only the channels this conditioning uses: `info` checks every channel)
    let used: Vec<usize> = gauge_idx.iter().chain(&pressure_idx).copied().collect();
    let clipped: Vec<(String, super::clipping::Clipping)> = used
        .par_iter()
        .map(|&i| &record.channels[i])
        .map(|c| (c.name.clone(), super::clipping::clipping(&c.samples)))
        .filter(|(_, k)| k.any())
        .collect();
    for (name, k) in &clipped {
        notes.push(format!(
            "channel {name} is {}: its extreme is not measured",
            k.describe()
        ));
    }
    let prepared = pressures_pa(record, &pressure_idx, trigger, fs, opts.undo_ac_coupling);
    // the gauges: baselines, then their mean in one pass over the f32 samples (the inverse
    // of AC coupling is linear, so it is applied to the mean)
    let gauge_base: Vec<Option<f64>> = gauge_idx
        .iter()
        .map(|&i| baseline_of(&record.channels[i]))
        .collect();
    if prepared.iter().any(|(_, based)| !based) || gauge_base.iter().any(Option::is_none) {
        notes.push(format!(
            "fewer than {} samples before the trigger: baselines not removed",
            super::baseline::MIN_PRETRIGGER
        ));
    }
    let gsrc: Vec<(&[f32], f64)> = gauge_idx
        .iter()
        .zip(&gauge_base)
        .map(|(&i, b)| (record.channels[i].samples.as_slice(), b.unwrap_or(0.0)))
        .collect();
    let gauge_mean_v = if gsrc.is_empty() {
        notes.push("no strain channels: no transmitted stress".into());
        Vec::new()
    } else {
        let mut m = gauges::mean(&gsrc);
        if opts.undo_ac_coupling {
            undo_ac_coupling(&mut m, fs, AC_COUPLING_TAU_S);
        }
        m
    };
    // The pre-trigger window gives the quiet level and noise, and fronts are searched after
    // it. Exports whose trigger lies outside the record (before its start, or after its end)
    // have none: then the first QUIET_FALLBACK samples stand in for the noise and fronts are
    // searched from the record's start.
    let pre = usize::try_from(trigger).unwrap_or(0).min(n);
    let has_pre = pre >= super::baseline::MIN_PRETRIGGER && pre < n;
    let (quiet, start) = if has_pre {
        (pre, pre)
    } else {
        (QUIET_FALLBACK.min(n), 0)
    };
    if !has_pre {
        notes.push(format!(
            "no pre-trigger window inside the record: noise taken from the first {quiet} samples, fronts searched from the start"
        ));
    }

    // 4: rod front, ring, window
    let noise = |x: &[f64]| pretrigger_noise(x, pre);
    let rod_arrival = if gauge_mean_v.is_empty() {
        None
    } else {
        let (b, s) = noise(&gauge_mean_v);
        first_front(&gauge_mean_v, start, b, s)
    };
    let want_ring = opts.products.spectrum || matches!(opts.window, WindowChoice::Auto);
    let ring = if gauge_mean_v.is_empty() || !want_ring {
        None
    } else {
        // under load: from the front when there is one, else the whole signal
        let a = rod_arrival.map_or(0, |f| f.index.floor().max(0.0) as usize);
        let end = (a + RING_SAMPLES).min(n);
        ring_period_under_load(&gauge_mean_v[a..end], fs, opts.band_hz)
    };
    let (window_s, window_source) = window(opts.window, ring, !gauge_mean_v.is_empty(), &mut notes);
    let wlen = window_s * fs;

    // 5: filtered mean, transmitted stress, bending on filtered components
    let gauge_filtered_v = moving_average(&gauge_mean_v, wlen);
    let transmitted_pa = opts
        .factor_pa_per_v
        .filter(|_| !gauge_filtered_v.is_empty())
        .map(|f| {
            gauge_filtered_v
                .par_iter()
                .map(|v| v * f)
                .collect::<Vec<f64>>()
        });
    let (bending_ratio, bending_flagged) = match rod_arrival {
        Some(f) if gsrc.len() >= 2 && opts.products.bending => bending(
            &gsrc,
            f,
            wlen,
            &gauge_filtered_v,
            fs,
            opts.bending_flag,
            &mut notes,
        ),
        _ => (0.0, false),
    };

    // 6: pressure arrivals, the channels in parallel
    let pressures = arrivals(record, &pressure_idx, prepared, start, pre, fs);

    // 7: Friedlander fit of the applied pressure
    let applied_src = pressures
        .iter()
        .find(|p| p.name == "P1")
        .and_then(|p| p.arrival.map(|a| (p, a)))
        .or_else(|| {
            pressures
                .iter()
                .find(|p| p.name == opts.reference)
                .and_then(|p| p.reflected.map(|a| (p, a)))
        });
    let applied = applied_src
        .filter(|_| opts.products.applied_fit)
        .and_then(|(p, a)| fit_applied(&p.pa, a.index, fs, wlen));

    Ok(Conditioned {
        fs,
        trigger,
        n,
        pressures,
        gauge_names,
        gauge_mean_v,
        gauge_filtered_v,
        transmitted_pa,
        rod_arrival,
        ring,
        window_s,
        window_source,
        bending_ratio,
        bending_flagged,
        applied,
        clipped,
        notes,
    })
}

/// The level and spread of `x` over the `pre` samples before the trigger (0, 0 when there
/// are too few of them).
fn pretrigger_noise(x: &[f64], pre: usize) -> (f64, f64) {
    if pre >= super::baseline::MIN_PRETRIGGER {
        mean_std(&x[..pre])
    } else {
        (0.0, 0.0)
    }
}

/// Steps 1-2: the pressure channels `idx` to f64 pascals, each with its baseline removed
/// (and whether there was one), the AC coupling undone when asked; in parallel.
fn pressures_pa(
    record: &Record,
    idx: &[usize],
    trigger: i64,
    fs: f64,
    undo_ac: bool,
) -> Vec<(Vec<f64>, bool)> {
    idx.par_iter()
        .map(|&i| {
            let c = &record.channels[i];
            let base = pretrigger_mean(&c.samples, trigger);
            let scale = if c.unit == "V" {
                c.sensitivity_pa_per_v.unwrap_or(1.0)
            } else {
                1.0
            };
            let b = base.unwrap_or(0.0);
            let mut x: Vec<f64> = c.samples.iter().map(|&v| (v as f64 - b) * scale).collect();
            if undo_ac {
                undo_ac_coupling(&mut x, fs, AC_COUPLING_TAU_S);
            }
            (x, base.is_some())
        })
        .collect()
}

/// Step 3: the gauges' channels (the options' names, else every strain channel), each at
/// most once and none a pressure transducer.
fn gauge_channels(record: &Record, opts: &ConditionOptions) -> Result<Vec<usize>, DspError> {
    let gauge_idx: Vec<usize> = match &opts.gauges {
        Some(names) => names
            .iter()
            .map(|g| {
                record
                    .channels
                    .iter()
                    .position(|c| &c.name == g)
                    .ok_or_else(|| DspError::MissingChannel {
                        channel: g.clone(),
                        available: record
                            .channels
                            .iter()
                            .map(|c| c.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", "),
                    })
            })
            .collect::<Result<_, _>>()?,
        None => (0..record.channels.len())
            .filter(|&i| record.channels[i].kind == ChannelKind::Strain)
            .collect(),
    };
    for (k, &i) in gauge_idx.iter().enumerate() {
        let c = &record.channels[i];
        if gauge_idx[..k].contains(&i) {
            return Err(DspError::RepeatedGauge {
                channel: c.name.clone(),
            });
        }
        // a pressure channel is never a gauge; an "other" one may be (an export's A1..A4
        // named as gauges before their kinds were set)
        if c.kind == ChannelKind::Pressure {
            return Err(DspError::NotAGauge {
                channel: c.name.clone(),
                gauges: record
                    .channels
                    .iter()
                    .filter(|c| c.kind == ChannelKind::Strain)
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    }
    Ok(gauge_idx)
}

/// Step 4's window: the one given, else the ring period when it stands out in the
/// spectrum, else the seed's measured 64 us (with a note when there are gauges to ring).
fn window(
    choice: WindowChoice,
    ring: Option<RingEstimate>,
    has_gauges: bool,
    notes: &mut Vec<String>,
) -> (f64, &'static str) {
    match choice {
        WindowChoice::Seconds(w) => (w, "given"),
        WindowChoice::Auto => match ring {
            Some(r) if r.prominence >= MIN_PROMINENCE => {
                (r.period_s, "ring period from the spectrum")
            }
            _ => {
                if has_gauges {
                    notes.push(format!(
                        "no ring stands out in the gauge spectrum: window {} us (the seed's measured period)",
                        FALLBACK_WINDOW_S * 1e6
                    ));
                }
                (FALLBACK_WINDOW_S, "fallback 64 us")
            }
        },
    }
}

/// Step 5's bending indicator: the bending components of the gauges (baselines removed)
/// filtered over the loading window after the rod's front `f`, against the filtered mean;
/// flagged (with a note) above `flag`.
fn bending(
    gsrc: &[(&[f32], f64)],
    f: Front,
    wlen: f64,
    gauge_filtered_v: &[f64],
    fs: f64,
    flag: f64,
    notes: &mut Vec<String>,
) -> (f64, bool) {
    let n = gauge_filtered_v.len();
    // only the loading window matters: filter the bending components over it (plus
    // a window either side so the filter is whole inside it)
    let lo = ((f.index + wlen).ceil() as usize).min(n);
    let hi = (lo + (5e-3 * fs) as usize).min(n);
    let reach = wlen.ceil() as usize + 1;
    let (a, b) = (lo.saturating_sub(reach), (hi + reach).min(n));
    let owned: Vec<Vec<f64>> = gsrc
        .iter()
        .map(|(smp, base)| smp[a..b].iter().map(|&v| v as f64 - base).collect())
        .collect();
    let part: Vec<&[f64]> = owned.iter().map(|v| v.as_slice()).collect();
    let (b1, b2) = gauges::bending_components(&part);
    let (f1, f2) = (moving_average(&b1, wlen), moving_average(&b2, wlen));
    let amp: Vec<f64> = f1
        .iter()
        .zip(&f2)
        .map(|(x, y)| (x * x + y * y).sqrt())
        .collect();
    let (lo, hi) = (lo - a, hi - a);
    let gauge_filtered_v = &gauge_filtered_v[a..b];
    let r = gauges::bending_ratio(gauge_filtered_v, &amp, lo, hi);
    if r > flag {
        notes.push(format!(
            "bending {:.1}% of the axial signal exceeds {:.0}%: check the specimen's seating and alignment",
            100.0 * r,
            100.0 * flag
        ));
    }
    (r, r > flag)
}

/// Step 6: each pressure channel's first front after `start` (its noise from the `pre`
/// samples before the trigger), and, upstream of the face, the reflected shock after it.
fn arrivals(
    record: &Record,
    pressure_idx: &[usize],
    prepared: Vec<(Vec<f64>, bool)>,
    start: usize,
    pre: usize,
    fs: f64,
) -> Vec<PressureTrace> {
    let noise = |x: &[f64]| pretrigger_noise(x, pre);
    pressure_idx
        .par_iter()
        .zip(prepared)
        .map(|(&i, (pa, _))| {
            let c = &record.channels[i];
            let (b, s) = noise(&pa);
            let arrival = first_front(&pa, start, b, s);
            // P1 sits at the loaded face: its first front is the face's load, there is no
            // reflected shock to look for on it
            // upstream of it (P2) the reflected shock follows the incident one: looked for on
            // every upstream channel, so any of them can serve as the reference
            let reflected = if c.name != FACE_CHANNEL {
                arrival.and_then(|f| {
                    let lo = f.index.ceil() as usize + 2 * super::arrival::LEVEL_SAMPLES;
                    largest_jump(&pa, lo, lo + (2e-3 * fs) as usize, 1.0)
                })
            } else {
                None
            };
            PressureTrace {
                name: c.name.clone(),
                pa,
                arrival,
                reflected,
            }
        })
        .collect()
}

/// Fit the positive phase of `pa` after the front at `arrival` (fractional index). The
/// phase ends where the ring-filtered trace first falls to zero after its peak (or at the
/// record's end); the first two samples after the front (amplifier rise) are skipped.
pub fn fit_applied(pa: &[f64], arrival: f64, fs: f64, wlen: f64) -> Option<AppliedFit> {
    let a0 = arrival.ceil() as usize + 2;
    if a0 >= pa.len() {
        return None;
    }
    // the positive phase of a shock-tube blast lasts milliseconds: look no further than
    // MAX_PHASE_S for its end
    let span_end = (a0 + (MAX_PHASE_S * fs) as usize).min(pa.len());
    let smooth = moving_average(&pa[a0..span_end], wlen);
    let peak_at = smooth
        .iter()
        .take((2e-3 * fs) as usize)
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map_or(0, |(i, _)| i);
    let end = smooth[peak_at..]
        .iter()
        .position(|v| *v <= 0.0)
        .map_or(smooth.len(), |k| k + peak_at);
    let tau: Vec<f64> = (a0..a0 + end).map(|i| (i as f64 - arrival) / fs).collect();
    let data = &pa[a0..a0 + end];
    let span = end as f64 / fs;
    // the form is zero at Td: Td is the phase's end, within its last 20% (a free Td lets a
    // pulse that is not Friedlander-shaped run off to thousands of seconds)
    let params = friedlander::fit(&tau, data, (0.8 * span, span.max(1e-6)))?;
    Some(AppliedFit {
        arrival_index: arrival,
        params,
        impulse_pa_s: params.impulse_pa_s(),
        residual_rel: params.residual_rel(&tau, data),
    })
}
