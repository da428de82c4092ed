//! One split-Hopkinson (Kolsky) bar shot reduced: from the gauges' record to the specimen's
//! stress, strain and strain rate, the balance of its faces, and, for a foam, its plateau,
//! densification, absorbed energy and the seed's Eq 4.1 law (seed Sec 2.3; Kolsky 1949;
//! Gray 2000).
//!
//! The steps:
//! 1. the incident and transmitted bars' channels, chosen by name (`--incident`,
//!    `--transmitted`; else one channel whose name says `incident`/`input` and one that says
//!    `transmi`/`output`), several of one bar averaged (gauges at one station), turned into
//!    strain (volts through the bar's bridge, or a strain unit), compression positive: a bar
//!    whose compressive pulse reads negative is negated, and the warnings say so;
//! 2. the quiet levels removed; the incident pulse found ([`pulses`]) with its foot and end;
//!    a pulse still going when its reflection reaches the gauge (the bar too short for it) is
//!    refused with the lengths when less than a quarter of it is clean, else the curve stops
//!    where it overlaps and a warning says so;
//! 3. the transmitted pulse's arrival checked against the gauge distances (it cannot reach
//!    its gauge before the waves can travel `x_i / c_i + x_t / c_t`): channels that do not
//!    time like an incident and a transmitted bar are refused, naming them;
//! 4. each wave carried to its face: the incident forward by `x_i`, the reflected back by
//!    `x_i`, the transmitted back by `x_t`, at the bar speed `sqrt(E / rho)`, or per frequency
//!    by the first Pochhammer-Chree mode (`--dispersion pochhammer-chree`,
//!    [`crate::physics::bar::dispersion`]); the reflected wave then aligned to the incident
//!    one by the cross-correlation of the two pulses ([`pulses::align`]), within a stated bound (the timing that
//!    1% of wave speed and 2 mm of gauge position leave: `2 (0.002 m + 0.01 x_i) / c_i`); the
//!    transmitted wave is not moved (its delay is the specimen's own transit);
//! 5. the Kolsky relations ([`crate::physics::bar::kolsky`]) by the chosen method over the
//!    window from the incident front's arrival at the specimen (time 0) to the end of the
//!    incident pulse plus the specimen's transit; the balance of the faces with its
//!    equilibrium window (`|2 (F1 - F2) / (F1 + F2)| <= 5%`);
//! 6. for a compression test, the foam's figures ([`foam`]).
//!
//! Warnings (with their figures): no equilibrium, a specimen longer than its diameter
//! (inertia: Davies & Hunter's `L/D ~ 0.5` cancels it), a pulse above a bar's
//! `yield_strength_pa`, a wave cut short by an overlap.

pub mod foam;
pub mod outputs;
pub mod pulses;

use crate::lab::bars::{BarPair, BarSide};
use crate::physics::bar::dispersion::{propagate, PhaseVelocity};
use crate::physics::bar::kolsky::{self, FaceWaves, Method, Specimen};
use crate::record::Record;
use crate::units::{signal_unit, SignalQuantity};

/// Compression (the usual) or tension (a split-Hopkinson tension bar: the incident pulse is
/// tensile, and the figures stay compression positive, so a tensile stress is negative).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Compression,
    Tension,
}

impl Mode {
    pub fn parse(s: &str) -> Option<Mode> {
        match s {
            "compression" => Some(Mode::Compression),
            "tension" => Some(Mode::Tension),
            _ => None,
        }
    }
    fn sign(self) -> f64 {
        match self {
            Mode::Compression => 1.0,
            Mode::Tension => -1.0,
        }
    }
}

/// Whether and how far the reflected wave is moved to match the incident one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Align {
    /// Where the bar's gauge distances and wave speed put it.
    None,
    /// Within the timing 1% of wave speed and 2 mm of gauge position leave.
    Auto,
    /// Within this bound (s).
    Within(f64),
}

impl Align {
    /// The words of `--align-bound` (and the Python call's string): `none`, `auto`, or a
    /// time of 0 or more with its unit, such as `5us`.
    pub fn parse(text: &str) -> Option<Align> {
        match text.trim() {
            "none" => Some(Align::None),
            "auto" => Some(Align::Auto),
            t => crate::units::parse_quantity(t, crate::units::TIME)
                .ok()
                .filter(|v| v.is_finite() && *v >= 0.0)
                .map(Align::Within),
        }
    }
}

/// The words of `--dispersion`: none (or nothing) and `pochhammer-chree` (the first mode's
/// correction, [`crate::physics::bar::dispersion`]); None for anything else.
pub fn parse_dispersion(text: Option<&str>) -> Option<bool> {
    match text.map(str::trim) {
        None | Some("none") => Some(false),
        Some("pochhammer-chree") => Some(true),
        Some(_) => None,
    }
}

/// The specimen a record's metadata gives (`specimen.length_mm`, `specimen.diameter_mm`),
/// when it gives both: what `shpb` takes when no specimen is given, as a campaign does.
pub fn specimen_of(record: &Record) -> Option<Specimen> {
    let sp = record.meta.specimen();
    match (sp.length_mm(), sp.diameter_mm()) {
        (Some(l), Some(d)) => Some(Specimen {
            length_m: l * 1e-3,
            diameter_m: d * 1e-3,
        }),
        _ => None,
    }
}

/// The specimen's density a record's metadata gives (`specimen.density_kg_m3`), when
/// positive: the material file's density when none is given.
pub fn density_of(record: &Record) -> Option<f64> {
    record
        .meta
        .get(crate::record::specimen_keys::DENSITY_KG_M3)
        .and_then(|v| v.as_f64())
        .filter(|v| v.is_finite() && *v > 0.0)
}

/// What to reduce and how.
#[derive(Debug, Clone)]
pub struct Request {
    pub bar: BarPair,
    pub specimen: Specimen,
    /// The incident bar's channels (averaged); empty: chosen by name.
    pub incident: Vec<String>,
    pub transmitted: Vec<String>,
    pub mode: Mode,
    pub method: Method,
    pub dispersion: bool,
    /// The reflected wave's alignment (module notes).
    pub align: Align,
}

/// Why a bar shot cannot be reduced.
#[derive(Debug, thiserror::Error)]
pub enum ShpbError {
    /// A channel missing, ambiguous, or in a unit that is no strain.
    #[error("{source_name}: {problem}")]
    Channel {
        source_name: String,
        problem: String,
    },
    /// No pulse where one must be.
    #[error("{source_name}: {problem}")]
    NoPulse {
        source_name: String,
        problem: String,
    },
    /// The channels do not time like an incident and a transmitted bar.
    #[error("{source_name}: {problem}")]
    Timing {
        source_name: String,
        problem: String,
    },
    /// A pulse overlaps its reflection at the gauge for most of its length.
    #[error("{source_name}: {problem}")]
    Overlap {
        source_name: String,
        problem: String,
    },
    /// A setting out of its range (the specimen, the bound, a bar's Poisson ratio).
    #[error("{0}")]
    Setting(#[from] crate::physics::Setting),
}

// every failure here is the record, the bar or the request the user gave
crate::error::always_bad_input!(ShpbError);

/// The waves at the specimen's faces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Waves {
    pub incident: Vec<f64>,
    pub reflected: Vec<f64>,
    pub transmitted: Vec<f64>,
}

/// The faces' balance as reported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BalanceReport {
    /// `2 (F1 - F2) / (F1 + F2)` over time (null where the forces are too small to judge).
    pub ratio: Vec<Option<f64>>,
    pub tolerance: f64,
    /// The longest stretch within tolerance (s, on `t_s`).
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
    pub share_within: f64,
}

/// Where the waves were found and how they were carried.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Timing {
    /// The incident pulse's foot at its gauge (s, record time).
    pub incident_foot_s: f64,
    pub incident_duration_s: f64,
    /// The transmitted pulse's foot at its gauge (s, record time).
    pub transmitted_foot_s: f64,
    /// Its delay past the bars' travel times: the specimen's transit (s).
    pub specimen_transit_s: f64,
    /// The reflected wave's shift found by alignment, and the bound it was sought in (s).
    pub alignment_s: f64,
    pub alignment_bound_s: f64,
    /// The window's end (s, on `t_s`), and what ended it.
    pub window_end_s: f64,
    pub window_end: &'static str,
}

/// A bar shot reduced (JSON keys as documented in docs/SHPB.md).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BarShot {
    pub shot_id: String,
    pub bar: String,
    pub specimen: Specimen,
    pub mode: Mode,
    pub method: Method,
    pub dispersion: Option<&'static str>,
    pub incident_channels: Vec<String>,
    pub transmitted_channels: Vec<String>,
    /// Time from the incident front's arrival at the specimen (s).
    pub t_s: Vec<f64>,
    pub strain: Vec<f64>,
    pub stress_pa: Vec<f64>,
    pub strain_rate_per_s: Vec<f64>,
    pub true_strain: Vec<f64>,
    pub true_stress_pa: Vec<f64>,
    pub peak_stress_pa: f64,
    pub peak_strain: f64,
    pub peak_strain_rate_per_s: f64,
    pub waves: Waves,
    pub balance: BalanceReport,
    pub timing: Timing,
    pub foam: Option<foam::FoamFigures>,
    pub warnings: Vec<String>,
}

/// A gauge channel in strain, compression positive.
struct Gauge {
    names: Vec<String>,
    strain: Vec<f64>,
}

fn pick_names(
    record: &Record,
    asked: &[String],
    words: &[&str],
    which: &str,
    src: &str,
) -> Result<Vec<String>, ShpbError> {
    if !asked.is_empty() {
        for n in asked {
            if record.channel(n).is_none() {
                let known: Vec<&str> = record.channels.iter().map(|c| c.name.as_str()).collect();
                return Err(ShpbError::Channel {
                    source_name: src.into(),
                    problem: format!(
                        "no channel {n:?} for the {which} bar (the record has {})",
                        known.join(", ")
                    ),
                });
            }
        }
        return Ok(asked.to_vec());
    }
    let hits: Vec<String> = record
        .channels
        .iter()
        .filter(|c| {
            let l = c.name.to_lowercase();
            words.iter().any(|w| l.contains(w))
        })
        .map(|c| c.name.clone())
        .collect();
    if hits.len() == 1 {
        return Ok(hits);
    }
    let known: Vec<&str> = record.channels.iter().map(|c| c.name.as_str()).collect();
    Err(ShpbError::Channel {
        source_name: src.into(),
        problem: format!(
            "cannot tell the {which} bar's channel among {} ({}): give --{which} CHANNEL (several, comma-separated, are averaged: gauges at one station)",
            known.join(", "),
            if hits.is_empty() {
                format!("none is named like {}", words.join("/"))
            } else {
                format!("{} are named like it", hits.join(", "))
            }
        ),
    })
}

fn gauge(
    record: &Record,
    names: Vec<String>,
    side: &BarSide,
    which: &str,
    src: &str,
) -> Result<Gauge, ShpbError> {
    let n = record.n_samples();
    let mut each: Vec<Vec<f64>> = Vec::with_capacity(names.len());
    for name in &names {
        let Some(c) = record.channel(name) else {
            return Err(ShpbError::Channel {
                source_name: src.into(),
                problem: format!("no channel {name:?}"),
            });
        };
        let unit = signal_unit(c.unit.trim());
        let factor = match unit.map(|u| u.quantity) {
            Some(SignalQuantity::Strain) => unit.map_or(1.0, |u| u.to_si),
            Some(SignalQuantity::Voltage) => {
                let per_volt = side.strain_per_volt().ok_or_else(|| ShpbError::Channel {
                    source_name: src.into(),
                    problem: format!(
                        "channel {name} is in {}: the {which} bar's description needs gauge_factor, bridge and excitation_v to turn volts into strain (or give the channel in strain)",
                        c.unit
                    ),
                })?;
                unit.map_or(1.0, |u| u.to_si) * per_volt
            }
            _ => {
                return Err(ShpbError::Channel {
                    source_name: src.into(),
                    problem: format!(
                        "channel {name} is in {:?}: a bar's gauge channel is in volts (through the bar's bridge) or in strain (strain, ue, um/m)",
                        c.unit
                    ),
                })
            }
        };
        each.push(c.samples.iter().map(|&v| factor * v as f64).collect());
    }
    // gauges averaged at one station must each see the pulse, with one sign and a like size:
    // a dead, inverted or misplaced one would halve (or cancel) the average without a word
    if each.len() > 1 {
        let pulse = |x: &[f64]| pulses::first_pulse(x, 0, x.len()).map(|p| p.sign * p.peak);
        let peaks: Vec<Option<f64>> = each.iter().map(|x| pulse(x)).collect();
        let top = peaks.iter().flatten().fold(0.0f64, |m, p| m.max(p.abs()));
        for (name, p) in names.iter().zip(&peaks) {
            let like = p.is_some_and(|p| p.abs() >= 0.5 * top);
            let same_sign = p
                .zip(peaks[0])
                .is_none_or(|(a, b)| a.signum() == b.signum());
            if !like || !same_sign {
                return Err(ShpbError::Channel {
                    source_name: src.into(),
                    problem: format!(
                        "channel {name} of the {which} bar's gauges {} does not see the pulse the others see ({}; the largest is {:.3e} strain): a dead, inverted or misplaced gauge would spoil their average; leave it out",
                        names.join("+"),
                        p.map_or("no pulse".to_string(), |p| format!("its pulse {p:.3e} strain")),
                        top
                    ),
                });
            }
        }
    }
    let k = names.len() as f64;
    let sum: Vec<f64> = (0..n)
        .map(|j| {
            each.iter()
                .map(|x| x.get(j).copied().unwrap_or(0.0))
                .sum::<f64>()
                / k
        })
        .collect();
    if let Some(j) = sum.iter().position(|v| !v.is_finite()) {
        return Err(ShpbError::Channel {
            source_name: src.into(),
            problem: format!(
                "the {which} bar's channel {} has no number at sample {j}",
                names.join("+")
            ),
        });
    }
    Ok(Gauge { names, strain: sum })
}

/// Reduce the bar shot in `record` (`src` names it in errors).
pub fn reduce(record: &Record, src: &str, req: &Request) -> Result<BarShot, ShpbError> {
    let sp = req.specimen;
    for (what, v) in [
        ("the specimen's length", sp.length_m),
        ("the specimen's diameter", sp.diameter_m),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(crate::physics::Setting {
                what,
                expected: "finite and positive",
                got: format!("{v}"),
            }
            .into());
        }
    }
    let fs = record.sample_rate_hz();
    if !(fs.is_finite() && fs > 0.0) || record.n_samples() < 64 {
        return Err(ShpbError::Channel {
            source_name: src.into(),
            problem: format!(
                "a bar shot needs a sample rate and at least 64 samples (has {} Hz, {} samples)",
                fs,
                record.n_samples()
            ),
        });
    }
    let dt = 1.0 / fs;
    let n = record.n_samples();
    let (bi, bt) = (&req.bar.incident, &req.bar.transmitted);
    let (ci, ct) = (bi.bar.wave_speed(), bt.bar.wave_speed());
    let (xi, xt) = (bi.gauge_to_specimen_m, bt.gauge_to_specimen_m);
    let mut warnings = Vec::new();

    let names_i = pick_names(
        record,
        &req.incident,
        &["incident", "input"],
        "incident",
        src,
    )?;
    let names_t = pick_names(
        record,
        &req.transmitted,
        &["transmi", "output"],
        "transmitted",
        src,
    )?;
    if let Some(c) = names_i.iter().find(|c| names_t.contains(c)) {
        return Err(ShpbError::Channel {
            source_name: src.into(),
            problem: format!("channel {c} is named for both bars"),
        });
    }
    let mut gi = gauge(record, names_i, bi, "incident", src)?;
    let mut gt = gauge(record, names_t, bt, "transmitted", src)?;

    // the pulses, their quiet levels removed and their polarity made the mode's
    let pi = pulses::first_pulse(&gi.strain, 0, n).ok_or_else(|| ShpbError::NoPulse {
        source_name: src.into(),
        problem: format!(
            "no incident pulse on channel {} (nothing stands out of the noise after a quiet start)",
            gi.names.join("+")
        ),
    })?;
    let pi = normalise(&mut gi, pi, req.mode, "incident", &mut warnings);
    let pt = pulses::first_pulse(&gt.strain, 0, n).ok_or_else(|| ShpbError::NoPulse {
        source_name: src.into(),
        problem: format!(
            "no transmitted pulse on channel {} (nothing stands out of the noise after a quiet start)",
            gt.names.join("+")
        ),
    })?;
    let pt = normalise(&mut gt, pt, req.mode, "transmitted", &mut warnings);

    // the incident pulse's length, before its reflection returns to the gauge
    let want = req.mode.sign();
    let round_trip = 2.0 * xi / ci;
    let reflect_at = pi.foot + (round_trip * fs).floor() as usize;
    let (end_i, overlaps) = pulses::pulse_end(&gi.strain, &pi, reflect_at);
    let duration = (end_i - pi.foot) as f64 * dt;
    let us = |s: f64| format!("{:.1} us", s * 1e6);

    // the transmitted pulse must time like one
    let travel = xi / ci + xt / ct;
    let delay = (pt.foot as f64 - pi.foot as f64) * dt;
    let tol = 0.02 * travel + 3.0 * dt;
    if delay < travel - tol {
        return Err(ShpbError::Timing {
            source_name: src.into(),
            problem: format!(
                "the pulse on {} reaches its gauge {} after the incident pulse reaches {}, sooner than the {} the waves need to travel the bars (gauge_to_specimen_m {xi} m at {ci:.0} m/s, then {xt} m at {ct:.0} m/s): these channels do not time like an incident and a transmitted bar (swapped, or another bar's gauges?); name them with --incident and --transmitted, or check the bar's gauge distances",
                gt.names.join("+"),
                us(delay),
                gi.names.join("+"),
                us(travel)
            ),
        });
    }
    let transit = (delay - travel).max(0.0);
    if transit > duration.max(round_trip) {
        return Err(ShpbError::Timing {
            source_name: src.into(),
            problem: format!(
                "the pulse on {} comes {} after the waves could have crossed the bars, longer than the incident pulse lasts ({}): it is not the transmitted wave of this pulse; name the channels with --incident and --transmitted, or check the bar's gauge distances",
                gt.names.join("+"),
                us(transit),
                us(duration)
            ),
        });
    }

    // the window on the faces' time (0: the incident foot reaches the specimen)
    let pre = (0.05 * duration).max(8.0 * dt);
    let ti0 = pi.foot as f64 * dt;
    let last = (n - 1) as f64 * dt;
    let wanted = duration + transit;
    let mut limits: Vec<(f64, &'static str)> = vec![(
        wanted,
        "the incident pulse's end and the specimen's transit",
    )];
    limits.push((
        round_trip - dt,
        "the incident pulse meets its reflection at the gauge",
    ));
    limits.push((
        last - ti0 - round_trip,
        "the record ends before the reflected wave does",
    ));
    limits.push((
        last - ti0 - travel,
        "the record ends before the transmitted wave does",
    ));
    if let Some(xf) = bt.gauge_to_free_end_m {
        let back = pt.foot as f64 * dt + 2.0 * xf / ct;
        limits.push((
            back - ti0 - travel - dt,
            "the transmitted wave meets its reflection from the bar's free end at the gauge",
        ));
    }
    let (end_s, why) =
        limits
            .iter()
            .copied()
            .fold((f64::INFINITY, ""), |b, l| if l.0 < b.0 { l } else { b });
    // a pulse still going when its reflection returns: its length is unknown past that, and
    // what is clean must at least hold its rise twice over
    if overlaps {
        let top = gi.strain[pi.foot..reflect_at.min(n)]
            .iter()
            .fold(0.0f64, |m, v| m.max(want * v));
        let rise = gi.strain[pi.foot..reflect_at.min(n)]
            .iter()
            .position(|v| want * v >= 0.9 * top)
            .unwrap_or(0) as f64
            * dt;
        let problem = format!(
            "the incident pulse on {} is still going when its reflection returns to the gauge, 2 x / c0 = {} after it (gauge_to_specimen_m {xi} m): the bar is too short for the pulse",
            gi.names.join("+"),
            us(round_trip)
        );
        if round_trip < 2.0 * rise.max(4.0 * dt) {
            return Err(ShpbError::Overlap {
                source_name: src.into(),
                problem: format!(
                    "{problem}; too little of it is clean (its rise alone takes {}) to reduce",
                    us(rise)
                ),
            });
        }
        warnings.push(format!(
            "{problem}; the curve stops at the overlap, {}, and is not reduced past it",
            us(round_trip)
        ));
    }
    if end_s < 0.25 * duration {
        let problem = match why {
            "the incident pulse meets its reflection at the gauge" => format!(
                "the incident pulse on {} lasts {} but its reflection returns to the gauge after 2 x / c0 = {} (gauge_to_specimen_m {xi} m): the bar is too short for the pulse (it needs the gauge {:.3} m from the specimen); not reduced past the overlap, and too little is left before it",
                gi.names.join("+"), us(duration), us(round_trip), 0.5 * ci * duration
            ),
            "the transmitted wave meets its reflection from the bar's free end at the gauge" => format!(
                "the transmitted pulse on {} meets its reflection from the bar's free end after 2 x / c0 = {} (gauge_to_free_end_m {:?} m), within the first quarter of the {} pulse: the transmitted bar is too short for it",
                gt.names.join("+"), us(2.0 * bt.gauge_to_free_end_m.unwrap_or(0.0) / ct), bt.gauge_to_free_end_m.unwrap_or(0.0), us(duration)
            ),
            other => format!("{other}: only {} of the {} pulse is in the record", us(end_s.max(0.0)), us(duration)),
        };
        return Err(ShpbError::Overlap {
            source_name: src.into(),
            problem,
        });
    }
    if end_s < wanted - dt
        && !(overlaps && why == "the incident pulse meets its reflection at the gauge")
    {
        warnings.push(format!(
            "the curve stops at {} of the {} it would cover: {why}{}; it is not reduced past that",
            us(end_s),
            us(wanted),
            if overlaps {
                format!(
                    " (the pulse lasts {} and the gauge is {xi} m from the specimen: 2 x / c0 = {})",
                    us(duration),
                    us(round_trip)
                )
            } else {
                String::new()
            }
        ));
    }
    let m = ((end_s + pre) * fs).floor() as usize + 1;
    let t_s: Vec<f64> = (0..m).map(|j| -pre + j as f64 * dt).collect();

    // each wave carried to its face
    let bound = match req.align {
        Align::Within(b) if !(b.is_finite() && b >= 0.0) => {
            return Err(crate::physics::Setting {
                what: "the alignment's bound",
                expected: "a time of at least 0",
                got: format!("{b} s"),
            }
            .into())
        }
        // a lag longer than the pulses' curve lines nothing up (and would be a search
        // over more shifts than the record has samples)
        Align::Within(b) if b > m as f64 * dt => {
            return Err(crate::physics::Setting {
                what: "the alignment's bound",
                expected: "a time within the pulses' curve",
                got: format!("{b} s, where the curve spans {:.4e} s", m as f64 * dt),
            }
            .into())
        }
        Align::Within(b) => b,
        Align::Auto => 2.0 * (0.002 + 0.01 * xi) / ci,
        Align::None => 0.0,
    };
    let carried = if req.dispersion {
        let pv = |side: &BarSide, which: &str| {
            let nu = side.bar.poisson.ok_or_else(|| crate::physics::Setting {
                what: "the Pochhammer-Chree correction",
                expected: "the bars' poisson_ratio in the bar description",
                got: format!("none for the {which} bar"),
            })?;
            PhaseVelocity::first_mode(nu)
        };
        let (pvi, pvt) = (pv(bi, "incident")?, pv(bt, "transmitted")?);
        let (ai, at) = (0.5 * bi.bar.diameter_m, 0.5 * bt.bar.diameter_m);
        // only the stretch of the channel the window reads, with room for the carriage and
        // the spread of its slowest frequencies (the first mode's phase velocity stays above
        // half the bar speed): a long record is not transformed whole
        let (lo_t, hi_t) = (ti0 + xi / ci - pre - bound, ti0 + xi / ci + end_s + bound);
        let segment = |x: &[f64], d: f64, c: f64, pv: &PhaseVelocity, a: f64| {
            let reach = 2.0 * d.abs() / c + pre;
            let lo = (((lo_t - reach) * fs).floor().max(0.0) as usize).min(x.len());
            let hi = (((hi_t + reach) * fs).ceil().max(0.0) as usize + 2).min(x.len());
            (lo, propagate(&x[lo..hi.max(lo)], dt, d, c, a, pv))
        };
        Some((
            segment(&gi.strain, xi, ci, &pvi, ai),
            segment(&gi.strain, -xi, ci, &pvi, ai),
            segment(&gt.strain, -xt, ct, &pvt, at),
        ))
    } else {
        None
    };
    // face time t on the record's clock: ti0 + xi / ci + t
    let face_at = |which: usize, t: f64| -> f64 {
        let rec = ti0 + xi / ci + t;
        match (&carried, which) {
            (Some(((o, p), _, _)), 0) => pulses::at(p, rec * fs - *o as f64),
            (Some((_, (o, p), _)), 1) => pulses::at(p, rec * fs - *o as f64),
            (Some((_, _, (o, p))), _) => pulses::at(p, rec * fs - *o as f64),
            (None, 0) => pulses::at(&gi.strain, (rec - xi / ci) * fs),
            (None, 1) => pulses::at(&gi.strain, (rec + xi / ci) * fs),
            (None, _) => pulses::at(&gt.strain, (rec + xt / ct) * fs),
        }
    };
    let wave = |which: usize, lag: f64| -> Vec<f64> {
        t_s.iter().map(|&t| face_at(which, t + lag)).collect()
    };
    let incident = wave(0, 0.0);
    let transmitted = wave(2, 0.0);
    let nominal = wave(1, 0.0);
    let energy = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
    let lag = if bound > 0.0 && energy(&nominal) >= 0.0025 * energy(&incident) {
        pulses::align(&incident, |lag| wave(1, lag), dt, bound, incident.len())
    } else {
        0.0
    };
    let reflected = if lag == 0.0 { nominal } else { wave(1, lag) };

    // the curve and the balance
    let faces = FaceWaves {
        incident: &incident,
        reflected: &reflected,
        transmitted: &transmitted,
        dt,
    };
    let c = kolsky::curve(faces, &bi.bar, &bt.bar, sp, req.method);
    let most = c.strain.iter().fold(0.0f64, |m, e| m.max(*e));
    if req.mode == Mode::Compression && most >= 1.0 {
        return Err(ShpbError::Timing {
            source_name: src.into(),
            problem: format!(
                "the specimen's strain passes 1 (it reaches {most:.2}): no specimen is crushed past its own length, so the bar's description ({}), the channels ({} and {}) or the specimen's length ({} mm) do not fit this record",
                req.bar.source,
                gi.names.join("+"),
                gt.names.join("+"),
                sp.length_m * 1e3
            ),
        });
    }
    let b = kolsky::balance(&c.front_force, &c.back_force, kolsky::BALANCE_TOLERANCE);
    if b.window.is_none() || b.share_within < 0.5 {
        let worst = b
            .ratio
            .iter()
            .filter(|r| r.is_finite())
            .fold(0.0f64, |a, r| a.max(r.abs()));
        warnings.push(format!(
            "no equilibrium reached: |2 (F1 - F2) / (F1 + F2)| <= 5% for only {:.0}% of the loaded time (at worst {:.0}%); the specimen's stress is not uniform and the curve is not its material's",
            100.0 * b.share_within,
            100.0 * worst
        ));
    }
    let slender = sp.length_m / sp.diameter_m;
    if slender > 1.0 {
        warnings.push(format!(
            "the specimen is longer than its diameter (L/D = {slender:.2}): its inertia loads the faces unequally (Davies & Hunter: L/D near 0.5 cancels it)"
        ));
    }
    for (side, w, which) in [
        (bi, &incident, "incident"),
        (bt, &transmitted, "transmitted"),
    ] {
        if let Some(y) = side.yield_strength_pa {
            let top = w.iter().fold(0.0f64, |a, v| a.max(v.abs())) * side.bar.e_pa;
            if top > y {
                warnings.push(format!(
                    "the {which} pulse's stress {:.1} MPa is above the bar's yield_strength_pa {:.1} MPa: the bar is no longer elastic and its wave relations fail",
                    top / 1e6,
                    y / 1e6
                ));
            }
        }
    }
    let pick = |x: &[f64]| {
        x.iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |a, v| if want * v > want * a { v } else { a })
    };
    let foam = if req.mode == Mode::Compression {
        foam::figures(&c.strain, &c.stress, &c.strain_rate)
    } else {
        None
    };
    let at_t = |j: usize| t_s.get(j).copied();
    Ok(BarShot {
        shot_id: record.shot_id(),
        bar: req.bar.name.clone(),
        specimen: sp,
        mode: req.mode,
        method: req.method,
        dispersion: req.dispersion.then_some("pochhammer-chree"),
        incident_channels: gi.names.clone(),
        transmitted_channels: gt.names.clone(),
        peak_stress_pa: pick(&c.stress),
        peak_strain: pick(&c.strain),
        peak_strain_rate_per_s: pick(&c.strain_rate),
        balance: BalanceReport {
            ratio: b
                .ratio
                .iter()
                .map(|r| r.is_finite().then_some(*r))
                .collect(),
            tolerance: b.tolerance,
            from_s: b.window.and_then(|w| at_t(w.0)),
            to_s: b.window.and_then(|w| at_t(w.1)),
            share_within: b.share_within,
        },
        timing: Timing {
            incident_foot_s: record.time_of(pi.foot),
            incident_duration_s: duration,
            transmitted_foot_s: record.time_of(pt.foot),
            specimen_transit_s: transit,
            alignment_s: lag,
            alignment_bound_s: bound,
            window_end_s: end_s,
            window_end: why,
        },
        t_s,
        strain: c.strain,
        stress_pa: c.stress,
        strain_rate_per_s: c.strain_rate,
        true_strain: c.true_strain,
        true_stress_pa: c.true_stress,
        waves: Waves {
            incident,
            reflected,
            transmitted,
        },
        foam,
        warnings,
    })
}

/// The quiet level taken off `g` and its sign made the mode's (compression positive: a
/// compressive pulse that reads negative is negated, and said so); the pulse as it now is.
fn normalise(
    g: &mut Gauge,
    p: pulses::Pulse,
    mode: Mode,
    which: &str,
    warnings: &mut Vec<String>,
) -> pulses::Pulse {
    let flip = p.sign != mode.sign();
    let k = if flip { -1.0 } else { 1.0 };
    g.strain.iter_mut().for_each(|v| *v = k * (*v - p.baseline));
    if flip {
        warnings.push(format!(
            "the {which} bar's channel {} reads its first ({}) pulse with the opposite sign: negated, so that compression is positive",
            g.names.join("+"),
            match mode {
                Mode::Compression => "compressive",
                Mode::Tension => "tensile",
            }
        ));
    }
    pulses::Pulse {
        baseline: 0.0,
        sign: mode.sign(),
        ..p
    }
}
