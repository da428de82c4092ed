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

use super::arrival::{
    first_front, first_front_in, largest_jump, mean_std, Front, FrontScale, Range,
};
use super::baseline::{undo_ac_coupling, AC_COUPLING_TAU_S};
use super::friedlander::{self, Friedlander};
use super::gauges::{self, GaugeSource, BENDING_FLAG};
use super::health::{
    assess, Action, Assessment, Finding, GaugeView, PressureView, Status, Verdict,
};
use super::moving_average::moving_average;
use super::quiet::{level_in, probe_front, probe_of, quiet_end, Lead, Level, MIN_QUIET};
use super::ring_period::{ring_period_under_load, RingEstimate, DEFAULT_BAND_HZ};
use super::spikes::Screen;
use super::window::Window;
use crate::record::stats::{Survey, Surveyor, BLOCK};
use crate::record::{ChannelKind, Record};
use crate::units::{signal_unit, SignalQuantity};
use rayon::prelude::*;

mod pressures;
mod rod;
pub use pressures::fit_applied;
use pressures::{applied_fit, arrivals, quiet_noise, Prepared};
use rod::{bending, gauge_channels, gauge_mean, gauge_sources, rod_front_and_ring, window};

/// Why a record cannot be conditioned.
#[derive(Debug, thiserror::Error)]
pub enum DspError {
    /// A pressure channel lacks the sensitivity that turns its volts into pascals.
    #[error("channel {channel:?} is a pressure channel without sensitivity_pa_per_v; set it (blastlab import --set channel.{channel}.sensitivity_pa_per_v=...)")]
    NoSensitivity { channel: String },
    /// A pressure channel already in a physical unit (Pa, kPa, bar, psi, ...) also carries a
    /// sensitivity: which of the two holds cannot be told.
    #[error("channel {channel:?} is already in {unit} but also has sensitivity_pa_per_v {sensitivity}: a sensitivity turns volts into pascals; remove it, or set channel.{channel}.unit=V if the samples are volts")]
    SensitivityOnPhysical {
        channel: String,
        unit: String,
        sensitivity: f64,
    },
    /// A pressure channel whose unit is neither volts nor a pressure.
    #[error("channel {channel:?} is a pressure channel in {unit:?}, which is neither volts nor a pressure unit (Pa, kPa, MPa, bar, mbar, psi, atm); set channel.{channel}.unit=...")]
    PressureUnit { channel: String, unit: String },
    /// A rod gauge recorded in a strain unit: the rod's calibration factor is in Pa per volt.
    #[error("gauge {channel:?} is recorded in {unit} (strain), but the rod's calibration factor turns gauge volts into stress (Pa/V); export the gauges in volts, or set channel.{channel}.unit=V if they are volts")]
    GaugeInStrain { channel: String, unit: String },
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
    #[error("filter window {window_s} s: expected a duration above 0 and below 100 ms")]
    BadWindow { window_s: f64 },
    #[error("the window \"calibration\" is the rod calibration's: resolve it with the calibration (Window::or_calibrated) before conditioning")]
    UnresolvedWindow,
    /// The instruments' checks found a fault no action saves ([`super::health`]).
    #[error("{problem} [{verdicts}]")]
    Instruments { problem: String, verdicts: String },
    /// A channel's stated status is not one blastlab knows.
    #[error(
        "channel.{channel}.status = {value:?}: expected one of {}",
        Status::KNOWN
    )]
    BadStatus { channel: String, value: String },
}

// the record's channels and metadata, or instruments refused as faulty
crate::error::always_bad_input!(DspError);

/// The pressure channel at the loaded face (RECORDS.md).
pub const FACE_CHANNEL: &str = "P1";
/// The pressure channel 45 mm upstream of the face (RECORDS.md): it sees the incident shock
/// first.
pub const UPSTREAM_CHANNEL: &str = "P2";

/// The window used when the spectrum shows no ring: the seed's measured 64 us.
pub const FALLBACK_WINDOW_S: f64 = 64e-6;
/// A ring must stand this far above the band's median power to set the window.
pub const MIN_PROMINENCE: f64 = 10.0;
/// The longest positive phase looked for (s).
pub const MAX_PHASE_S: f64 = 50e-3;
/// The span of gauge signal analysed for the ring: 26.2 ms (16384 samples at 625 kHz; at
/// other rates the power of two at or above it).
pub const RING_S: f64 = 16384.0 / 625e3;

#[derive(Debug, Clone)]
pub struct ConditionOptions {
    pub window: Window,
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
            window: Window::Auto,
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
    /// The end of the quiet part (samples before it are before every front): fronts and
    /// pulses are searched from here, wherever the trigger is ([`super::quiet`]).
    pub quiet_end: usize,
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
    /// Whether the bending was measured: two or more gauges kept and the rod's front found
    /// (else `bending_ratio` is 0 and says nothing).
    pub bending_measured: bool,
    pub applied: Option<AppliedFit>,
    /// Channels found saturated ([`super::clipping`]), with their clipped sides.
    pub clipped: Vec<(String, super::clipping::Clipping)>,
    /// Every checked channel's verdicts ([`super::health`]).
    pub instruments: Vec<Finding>,
    /// The relative uncertainty the gauges left out add to the transmitted stress.
    pub gauge_uncertainty_rel: f64,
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
/// use blastlab::record::read_record;
/// // a direct shot of the bundled campaign, whose rod rings at 64.2 us
/// // (fixtures/twin/D02.truth.json): the window is its ring period, found in the spectrum
/// let rec = read_record("fixtures/twin/D02.h5".as_ref())?.record;
/// let c = condition(&rec, &ConditionOptions::default())?;
/// assert!((c.window_s / 64.2e-6 - 1.0).abs() < 0.02);
/// assert_eq!(c.window_source, "ring period from the spectrum");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn condition(record: &Record, opts: &ConditionOptions) -> Result<Conditioned, DspError> {
    let fs = record.sample_rate_hz();
    let trigger = record.trigger_sample();
    let n = record.n_samples();
    let mut notes = Vec::new();
    check_asked(record, opts)?;
    // 3 (first, as it decides what else is needed): which channels are the gauges
    let Selected {
        gauge_idx,
        gauge_names,
        pressure_idx,
        checked_idx,
    } = select(record, opts)?;
    let all_p: Vec<usize> = pressure_idx.iter().chain(&checked_idx).copied().collect();
    let status: Vec<Option<Status>> = record
        .channels
        .iter()
        .map(|c| channel_status(record, c))
        .collect::<Result<_, _>>()?;

    let (mut praw, mut graw) = prepare(record, &pressure_idx, &checked_idx, &gauge_idx);
    // a quiet stretch after the trigger is no baseline (a loaded plateau past a burst looks
    // as still as one): the pre-trigger part holds the channel's rest level
    for p in praw.iter_mut().chain(graw.iter_mut()) {
        if p.lead
            .is_some_and(|l| trigger > 0 && l.start as i64 >= trigger)
        {
            p.lead = None;
            p.probe_front = None;
        }
    }
    let clipped = clipped_channels(
        record,
        (&praw[..pressure_idx.len()], &pressure_idx),
        (&graw, &gauge_idx),
    );
    let mut findings = clipping_findings(&clipped, &mut notes);

    let quiet_range = quiet_part(&praw, &graw, n, fs, &mut notes);
    let quiet = quiet_range.end;
    settle_levels(
        record,
        opts,
        quiet_range.clone(),
        (&mut praw, &all_p),
        (&mut graw, &gauge_idx),
    );
    for p in praw.iter().chain(&graw) {
        p.note(&mut findings, fs, trigger);
    }

    // the instruments' health (dsp::health): verdicts, and what is done about them
    let health = instruments_health(&graw, &gauge_idx, &praw, &all_p, &status, fs);
    findings.extend(health.findings.iter().cloned());
    // a record that starts at or after the shock has no quiet part to place its channels
    // by: say so, not that two channels look swapped (issue 49)
    let refusal = match &health.refusal {
        Some(_)
            if (quiet as i64).min(trigger) < MIN_QUIET as i64
                && health
                    .findings
                    .iter()
                    .any(|f| f.verdict == super::health::Verdict::WrongPlace) =>
        {
            Some(format!(
                "the record has {} samples before its trigger and {quiet} quiet ones before its first front: it seems to start at or after the shock (a record needs at least {MIN_QUIET} quiet samples before its trigger), so its channels can be neither placed nor baselined; export it with its pre-trigger part",
                trigger
            ))
        }
        r => r.clone(),
    };
    let findings = verdicts(findings, refusal.as_deref(), &mut notes)?;
    let gsrc = gauge_sources(record, &graw, &gauge_idx, &health.gauge_sign);
    let gauge_names: Vec<String> = gauge_names
        .into_iter()
        .zip(&health.gauge_sign)
        .filter(|(_, w)| **w != 0.0)
        .map(|(n, _)| n)
        .collect();
    let gauge_mean_v = gauge_mean(&gsrc, gauge_idx.len(), opts, fs, &mut notes);

    // 4: rod front, ring, window
    let (rod_arrival, ring) = rod_front_and_ring(&gauge_mean_v, (quiet_range, n), fs, opts);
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
    let bending_measured = rod_arrival.is_some() && gsrc.len() >= 2 && opts.products.bending;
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

    // 6: pressure arrivals (the channels the figures use), the channels in parallel
    praw.truncate(pressure_idx.len());
    let pressures = arrivals(praw, &health.unusable_pressures, fs);

    // 7: Friedlander fit of the applied pressure
    let applied = if opts.products.applied_fit {
        applied_fit(&pressures, &opts.reference, fs, wlen)
    } else {
        None
    };

    Ok(Conditioned {
        fs,
        trigger,
        n,
        quiet_end: quiet,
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
        bending_measured,
        applied,
        clipped,
        instruments: findings,
        gauge_uncertainty_rel: health.uncertainty_rel,
        notes,
    })
}

/// Saturated channels: their extremes are not measured (a clipped P1 understates the applied
/// peak, a clipped gauge the transmitted stress); only the channels this conditioning uses
/// (`info` checks every channel), from their surveys.
fn clipped_channels(
    record: &Record,
    (pressures, pressure_idx): (&[Prepared], &[usize]),
    (gauges, gauge_idx): (&[Prepared], &[usize]),
) -> Vec<(String, super::clipping::Clipping)> {
    pressures
        .par_iter()
        .zip(pressure_idx)
        .chain(gauges.par_iter().zip(gauge_idx))
        .map(|(p, &i)| {
            let c = &record.channels[i];
            (
                c.name.clone(),
                super::clipping::clipping_given(&c.samples, &p.survey),
            )
        })
        .filter(|(_, k)| k.any())
        .collect()
}

/// The quiet part: the samples before the first front of any channel, wherever the trigger
/// is; too few of them is noted. It starts after the head of the record where a channel's
/// head is not quiet (a burst of the trigger's pickup: [`super::quiet::quiet_lead`]), and
/// when no channel shows a front it ends with the channels' quiet leading stretches (not at
/// the record's end: the whole record's mean is not a baseline).
fn quiet_part(
    praw: &[Prepared],
    graw: &[Prepared],
    n: usize,
    fs: f64,
    notes: &mut Vec<String>,
) -> std::ops::Range<usize> {
    let fronts: Vec<f64> = praw
        .iter()
        .chain(graw)
        .filter_map(|p| p.probe_front)
        .collect();
    let leads: Vec<Lead> = praw.iter().chain(graw).filter_map(|p| p.lead).collect();
    let mut quiet = quiet_end(&fronts, n, fs);
    if fronts.is_empty() {
        if let Some(end) = leads.iter().map(|l| l.end).min() {
            quiet = end;
        }
    }
    let start = leads.iter().map(|l| l.start).max().unwrap_or(0);
    let start = if quiet.saturating_sub(start) >= MIN_QUIET {
        start
    } else {
        0
    };
    if start > 0 {
        notes.push(format!(
            "the record's first {:.1} us are not quiet on every channel (a burst at its head): baselines and noise read from {:.1} us to {:.1} us",
            start as f64 / fs * 1e6,
            start as f64 / fs * 1e6,
            quiet as f64 / fs * 1e6
        ));
    }
    if quiet < MIN_QUIET {
        notes.push(format!(
            "fewer than {MIN_QUIET} quiet samples before the first front: baselines not removed, noise taken from the first samples"
        ));
    }
    start..quiet
}

/// One line a channel (ok only when nothing else was found on it); each fault but clipping
/// noted; the record refused, with every fault's verdict, when the health check refuses it.
fn verdicts(
    findings: Vec<Finding>,
    refusal: Option<&str>,
    notes: &mut Vec<String>,
) -> Result<Vec<Finding>, DspError> {
    let findings = tidy(findings);
    for f in findings
        .iter()
        .filter(|f| f.is_fault() && f.verdict != Verdict::Clipped)
    {
        notes.push(format!("instrument {}", f.line()));
    }
    if let Some(why) = refusal {
        return Err(DspError::Instruments {
            problem: why.to_string(),
            verdicts: findings
                .iter()
                .filter(|f| f.is_fault())
                .map(|f| f.line())
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    Ok(findings)
}

/// Step 1: the pressure channels in volts (f64), despiked, with their first fronts on a
/// first estimate of their levels; then the channels only checked and the gauges, over the
/// span the checks need (every front lies within MAX_PHASE_S of the pressures' first; the
/// whole record when they show none).
fn prepare(
    record: &Record,
    pressure_idx: &[usize],
    checked_idx: &[usize],
    gauge_idx: &[usize],
) -> (Vec<Prepared>, Vec<Prepared>) {
    let (n, fs) = (record.n_samples(), record.sample_rate_hz());
    let mut praw: Vec<Prepared> = pressure_idx
        .par_iter()
        .map(|&i| {
            let c = &record.channels[i];
            Prepared::new(c.name.clone(), &c.samples, n, fs, false)
        })
        .collect();
    let p_first = praw
        .iter()
        .filter_map(|p| p.probe_front)
        .fold(f64::INFINITY, f64::min);
    // the span the checks need: every front lies within MAX_PHASE_S of the pressures'
    // first (the whole record when they show none)
    let span = if p_first.is_finite() {
        ((p_first + MAX_PHASE_S * fs) as usize).min(n)
    } else {
        n
    };
    // the channels only checked, over that span
    praw.extend(checked_idx.iter().map(|&i| {
        let c = &record.channels[i];
        Prepared::new(c.name.clone(), &c.samples, span, fs, false)
    }));
    let graw: Vec<Prepared> = gauge_idx
        .par_iter()
        .map(|&i| {
            let c = &record.channels[i];
            Prepared::new(c.name.clone(), &c.samples, span, fs, true)
        })
        .collect();
    (praw, graw)
}

/// Step 2: each channel's level over the quiet part (before `quiet`) removed, pressures
/// then to pascals, and its front found on that level.
fn settle_levels(
    record: &Record,
    opts: &ConditionOptions,
    quiet: std::ops::Range<usize>,
    (praw, all_p): (&mut [Prepared], &[usize]),
    (graw, gauge_idx): (&mut [Prepared], &[usize]),
) {
    let (n, fs) = (record.n_samples(), record.sample_rate_hz());
    let scale = FrontScale::at(fs);
    praw.par_iter_mut().zip(all_p).for_each(|(p, &i)| {
        let c = &record.channels[i];
        let sc = pascals_per_unit(c);
        p.settle(quiet.clone(), n, sc, scale, &c.samples);
        if opts.undo_ac_coupling {
            undo_ac_coupling(&mut p.x, fs, AC_COUPLING_TAU_S);
        }
    });
    graw.par_iter_mut()
        .zip(gauge_idx)
        .for_each(|(g, &i)| g.settle(quiet.clone(), n, 1.0, scale, &record.channels[i].samples));
}

/// What was asked is refused before any work when it cannot be done: a window out of range
/// or not yet resolved from a calibration, a pressure channel in volts without its
/// sensitivity.
fn check_asked(record: &Record, opts: &ConditionOptions) -> Result<(), DspError> {
    match opts.window {
        Window::Seconds(w) if !Window::in_range(w) => {
            return Err(DspError::BadWindow { window_s: w })
        }
        Window::Calibration => return Err(DspError::UnresolvedWindow),
        _ => {}
    }
    for c in &record.channels {
        if c.kind != ChannelKind::Pressure {
            continue;
        }
        match (signal_unit(&c.unit), c.sensitivity_pa_per_v) {
            (Some(u), None) if u.quantity == SignalQuantity::Voltage => {
                return Err(DspError::NoSensitivity {
                    channel: c.name.clone(),
                })
            }
            (Some(u), Some(s)) if u.quantity == SignalQuantity::Pressure => {
                return Err(DspError::SensitivityOnPhysical {
                    channel: c.name.clone(),
                    unit: c.unit.clone(),
                    sensitivity: s,
                })
            }
            (Some(u), _)
                if matches!(
                    u.quantity,
                    SignalQuantity::Voltage | SignalQuantity::Pressure
                ) => {}
            _ => {
                return Err(DspError::PressureUnit {
                    channel: c.name.clone(),
                    unit: c.unit.clone(),
                })
            }
        }
    }
    for i in gauge_channels(record, opts)? {
        let c = &record.channels[i];
        if signal_unit(&c.unit).is_some_and(|u| u.quantity == SignalQuantity::Strain) {
            return Err(DspError::GaugeInStrain {
                channel: c.name.clone(),
                unit: c.unit.clone(),
            });
        }
    }
    Ok(())
}

/// Pascals per recorded unit of a pressure channel: its sensitivity times the volts per unit
/// (`V`, or `mV` of a record that kept it) for a transducer recorded in volts, the unit's own
/// factor for one already in a pressure unit (a `kPa` column is 1000 Pa per unit: converted
/// before any figure, the record keeping what was read). [`check_asked`] has refused every
/// other case before this is asked.
fn pascals_per_unit(c: &crate::record::Channel) -> f64 {
    match signal_unit(&c.unit) {
        Some(u) if u.quantity == SignalQuantity::Pressure => u.to_si,
        Some(u) => u.to_si * c.sensitivity_pa_per_v.unwrap_or(1.0),
        None => c.sensitivity_pa_per_v.unwrap_or(1.0),
    }
}

/// The channels the conditioning works on, by index into the record.
struct Selected {
    /// The rod's gauges, and their names.
    gauge_idx: Vec<usize>,
    gauge_names: Vec<String>,
    /// The pressure channels the figures use.
    pressure_idx: Vec<usize>,
    /// P1 and P2 when the figures do not use them: checked only.
    checked_idx: Vec<usize>,
}

/// Which channels are the gauges, which pressures the figures use, and which are only checked.
fn select(record: &Record, opts: &ConditionOptions) -> Result<Selected, DspError> {
    let gauge_idx = gauge_channels(record, opts)?;
    let gauge_names: Vec<String> = gauge_idx
        .iter()
        .map(|&i| record.channels[i].name.clone())
        .collect();
    let pressure_idx: Vec<usize> = (0..record.channels.len())
        .filter(|&i| record.channels[i].kind == ChannelKind::Pressure && !gauge_idx.contains(&i))
        .filter(|&i| {
            opts.pressures
                .as_ref()
                .is_none_or(|w| w.iter().any(|n| *n == record.channels[i].name))
        })
        .collect();
    // the face's and the upstream transducer are checked even when the figures need only
    // one of them: where they sit says whether they are wired right
    let checked_idx: Vec<usize> = [FACE_CHANNEL, UPSTREAM_CHANNEL]
        .iter()
        .filter_map(|name| {
            record
                .channels
                .iter()
                .position(|c| c.name == *name && c.kind == ChannelKind::Pressure)
        })
        .filter(|i| !gauge_idx.contains(i) && !pressure_idx.contains(i))
        .collect();
    Ok(Selected {
        gauge_idx,
        gauge_names,
        pressure_idx,
        checked_idx,
    })
}

/// A finding and a note for each clipped channel: its extreme is not measured.
fn clipping_findings(
    clipped: &[(String, super::clipping::Clipping)],
    notes: &mut Vec<String>,
) -> Vec<Finding> {
    let mut findings = Vec::new();
    for (name, k) in clipped {
        notes.push(format!(
            "channel {name} is {}: its extreme is not measured",
            k.describe()
        ));
        findings.push(Finding {
            channel: name.clone(),
            verdict: Verdict::Clipped,
            action: Action::Noted,
            evidence: format!("{}: its extreme is not measured", k.describe()).into(),
        });
    }
    findings
}

/// The instruments' health ([`assess`]) from the settled gauges (`graw`, channels
/// `gauge_idx`) and pressures (`praw`, channels `all_p`: P1 and P2 are assessed).
fn instruments_health(
    graw: &[Prepared],
    gauge_idx: &[usize],
    praw: &[Prepared],
    all_p: &[usize],
    status: &[Option<Status>],
    fs: f64,
) -> Assessment {
    let gviews: Vec<GaugeView> = graw
        .iter()
        .zip(gauge_idx)
        .map(|(g, &i)| GaugeView {
            name: &g.name,
            x: &g.x,
            noise: g
                .level
                .noise
                .max(g.probe_noise * f64::from(!g.level.measured)),
            front: g.front.map(|f| f.index),
            dead: g.dead,
            status: status[i],
        })
        .collect();
    let pviews: Vec<PressureView> = praw
        .iter()
        .zip(all_p)
        .filter(|(p, _)| p.name == FACE_CHANNEL || p.name == UPSTREAM_CHANNEL)
        .map(|(p, &i)| PressureView {
            name: &p.name,
            x: &p.x,
            noise: p
                .level
                .noise
                .max(p.probe_noise * f64::from(!p.level.measured))
                * p.scale_pa.abs(),
            front: p.front.map(|f| f.index),
            dead: p.dead,
            status: status[i],
        })
        .collect();
    assess(&gviews, &pviews, fs, FACE_CHANNEL, UPSTREAM_CHANNEL)
}

/// The samples of the ring analysis: 26.2 ms (16384 samples at 625 kHz), a power of two.
fn ring_samples(fs: f64) -> usize {
    let k = (RING_S * fs).round();
    if k.is_finite() && k >= 64.0 {
        (k as usize).min(1 << 22).next_power_of_two()
    } else {
        64
    }
}

/// One line a channel in the channels' order: a channel with a finding has no "ok" line.
fn tidy(findings: Vec<Finding>) -> Vec<Finding> {
    let faulty: std::collections::BTreeSet<String> = findings
        .iter()
        .filter(|f| f.is_fault() || f.action != Action::None)
        .map(|f| f.channel.clone())
        .collect();
    // a channel without a front had no quiet part of its own: a step or drift read there
    // was read off its signal, and is not said
    let no_front: std::collections::BTreeSet<String> = findings
        .iter()
        .filter(|f| f.verdict == Verdict::NoFront)
        .map(|f| f.channel.clone())
        .collect();
    let mut out: Vec<Finding> = Vec::new();
    for f in findings {
        if f.verdict == Verdict::Ok && f.action == Action::None && faulty.contains(&f.channel) {
            continue;
        }
        if matches!(f.verdict, Verdict::BaselineStep | Verdict::Drift)
            && no_front.contains(&f.channel)
        {
            continue;
        }
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

/// A channel's status as the lab states it: `channel.NAME.status` in the record's
/// metadata, or the channel's own `status` attribute.
fn channel_status(record: &Record, c: &crate::record::Channel) -> Result<Option<Status>, DspError> {
    let key = format!("channel.{}.status", c.name);
    let v = record
        .meta
        .get(&key)
        .or_else(|| c.extra.get("status"))
        .map(|v| v.to_string());
    match v {
        None => Ok(None),
        Some(t) => Status::parse(&t).map(Some).ok_or(DspError::BadStatus {
            channel: c.name.clone(),
            value: t,
        }),
    }
}
