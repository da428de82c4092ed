//! A pressure-only shot: a record with pressure transducers and no strain gauges (a tube's
//! commissioning shot, a free-field or reflected-pressure calibration, another lab's tube
//! without a rod). It needs no rod description and no calibration: what the pressures hold
//! is reduced, and the transmitted part is absent and said so.
//!
//! - the applied figures are P1's, exactly as a foam shot's ([`super::applied`]: the peak
//!   under the transducer's 4.8 us average, the impulse and duration of its positive phase,
//!   the bounded Friedlander fit); a positive phase still running at the record's end is
//!   said (`positive_phase_to_end`: the impulse and the duration are lower bounds);
//! - the incident shock's speed is the spacing of P2 and P1 over the time between their
//!   incident arrivals, `U = d / (t_P1 - t_P2)` (seed Sec 5.2: P2 45 mm upstream of P1, the
//!   spacing taken from the record's `p2_to_p1_mm` when it has one, and said);
//! - the incident overpressure is P2's jump at its incident front (the level after less the
//!   level before), and the reflected to incident ratio P1's peak over it; beside both, the
//!   ideal-air values for that incident overpressure at the ambient state (gamma = 1.4, the
//!   normal shock's `U = c0 sqrt(1 + 6 ps / 7 p0)` and the reflection
//!   `pr = 2 ps (7 p0 + 4 ps) / (7 p0 + ps)`, [`crate::physics::blast`]), a check of the
//!   transducers and the spacing, not a model of a tube whose driven gas may differ.

use super::{applied, Applied, ReduceError, Source};
use crate::dsp::condition::{condition, ConditionOptions, FACE_CHANNEL, UPSTREAM_CHANNEL};
use crate::record::{ChannelKind, Record, ShotKind};
use serde::Serialize;
use std::borrow::Cow;

/// P2's distance upstream of P1 in the seed's lab (m), when the record does not say.
pub const SEED_P2_TO_P1_M: f64 = 0.045;

/// The incident shock between P2 and P1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IncidentShock {
    pub p2_arrival_s: f64,
    pub p1_arrival_s: f64,
    pub spacing_m: f64,
    /// Where the spacing came from (the record's `p2_to_p1_mm`, or the seed's lab).
    pub spacing_source: Cow<'static, str>,
    /// `U = d / (t_P1 - t_P2)`; None when P1 does not arrive after P2.
    pub speed_m_s: Option<f64>,
    /// P2's jump at its incident front.
    pub overpressure_pa: f64,
    /// The normal shock's speed of that overpressure in ideal ambient air.
    pub ideal_speed_m_s: f64,
    /// P1's peak over P2's incident overpressure.
    pub reflected_ratio: Option<f64>,
    /// The ideal-air reflection of that overpressure over it.
    pub ideal_reflected_ratio: f64,
}

/// A pressure-only shot reduced (module doc).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PressureShot {
    pub shot_id: String,
    pub source: Option<Source>,
    pub kind: ShotKind,
    /// `pressure_only`: what the reduction was.
    pub reduction: &'static str,
    pub applied: Option<Applied>,
    /// The applied pressure is still positive at the record's end.
    pub positive_phase_to_end: bool,
    pub incident: Option<IncidentShock>,
    /// Why there is no transmitted stress.
    pub transmitted: Cow<'static, str>,
    pub instruments: Vec<crate::dsp::health::Finding>,
    pub warnings: Vec<String>,
}

/// Is `record` a pressure-only shot: a pressure channel and no strain channel?
pub fn is_pressure_only(record: &Record) -> bool {
    let has = |k| record.channels.iter().any(|c| c.kind == k);
    has(ChannelKind::Pressure) && !has(ChannelKind::Strain)
}

/// Reduce a pressure-only shot (module doc). Any kind of shot is taken (an imported export
/// is `other`); a quasi-static record is refused as for every reduction.
pub fn shot(record: &Record) -> Result<PressureShot, ReduceError> {
    let shot_id = record.shot_id();
    let kind = record.shot_kind();
    if kind == ShotKind::Quasistatic {
        return Err(ReduceError::Kind {
            shot: shot_id,
            kind: record.kind(),
        });
    }
    if record.channel(FACE_CHANNEL).is_none() {
        return Err(ReduceError::NoChannel {
            shot: shot_id,
            channel: "P1",
            what: "a pressure-only shot's figures are the applied pressure at P1; rename the face's transducer P1 (blastlab import --rename)",
        });
    }
    let c = condition(record, &ConditionOptions::default()).map_err(|source| {
        ReduceError::Condition {
            shot: shot_id.clone(),
            source,
        }
    })?;
    let mut warnings: Vec<String> = c
        .notes
        .iter()
        .filter(|n| !n.starts_with("no strain channels"))
        .cloned()
        .collect();
    let fig = applied(&c, &mut warnings);
    let positive_phase_to_end = fig.as_ref().is_some_and(|(a, start, p1)| {
        let end = start + (a.positive_duration_s * c.fs).round() as usize;
        end + 1 >= p1.len()
    });
    if fig.is_none() {
        warnings.push("no front on P1: no applied figures".into());
    }
    let applied = fig.map(|f| f.0);
    let incident = applied.as_ref().and_then(|a| incident(record, &c, a));
    Ok(PressureShot {
        shot_id,
        source: None,
        kind,
        reduction: "pressure_only",
        applied,
        positive_phase_to_end,
        incident,
        transmitted: Cow::Borrowed(
            "not measured: the record has no strain gauges (a pressure-only shot)",
        ),
        instruments: c.instruments.clone(),
        warnings,
    })
}

/// The incident shock from P2's front to P1's (module doc).
fn incident(
    record: &Record,
    c: &crate::dsp::condition::Conditioned,
    a: &Applied,
) -> Option<IncidentShock> {
    let p2 = c.pressure(UPSTREAM_CHANNEL)?;
    let f2 = p2.arrival?;
    let (spacing_m, spacing_source) = match record
        .meta
        .get("p2_to_p1_mm")
        .and_then(|v| v.as_f64())
        .filter(|d| d.is_finite() && *d > 0.0)
    {
        Some(mm) => (mm * 1e-3, Cow::Borrowed("the record's p2_to_p1_mm")),
        None => (
            SEED_P2_TO_P1_M,
            Cow::Borrowed("the seed's lab (45 mm; set p2_to_p1_mm for another tube)"),
        ),
    };
    let t2 = c.time(f2.index);
    let t1 = a.incident_arrival_s.unwrap_or(a.arrival_s);
    let overpressure_pa = f2.level_after - f2.level_before;
    let ps = overpressure_pa.max(0.0);
    Some(IncidentShock {
        p2_arrival_s: t2,
        p1_arrival_s: t1,
        spacing_m,
        spacing_source,
        speed_m_s: (t1 > t2).then(|| spacing_m / (t1 - t2)),
        overpressure_pa,
        ideal_speed_m_s: crate::physics::blast::rankine_hugoniot_speed(ps),
        reflected_ratio: (overpressure_pa > 0.0).then(|| a.peak_pa / overpressure_pa),
        ideal_reflected_ratio: if ps > 0.0 {
            crate::physics::blast::ideal_reflected(ps) / ps
        } else {
            2.0
        },
    })
}

/// [`shot`] of the record file `path` (read here unless given), its source set
/// (`reduce::of_file`).
pub fn shot_file(
    path: &std::path::Path,
    read: Option<&Record>,
) -> Result<PressureShot, ReduceError> {
    let (r, file, sha256) = super::of_file(path, read, shot)?;
    Ok(r.with_source(&file, &sha256))
}

/// A shot reduced for what its record holds: a rod's shot (gauges), or a pressure-only one.
#[derive(Debug, Clone)]
pub enum AnyShot {
    /// A shot with the rod's gauges ([`super::shot`]).
    Rod(Box<super::ShotReduction>),
    /// A shot with pressures and no gauges ([`shot`]).
    PressureOnly(Box<PressureShot>),
}

/// Read the record file `path` and reduce it for what it holds: a record with pressures and
/// no gauges for its pressures alone, with no rod and no calibration ([`shot_file`]); any
/// other with `settings` ([`super::shot_file`]). The source (file, SHA-256) is set either way.
pub fn any_shot_file(
    path: &std::path::Path,
    settings: &super::ReduceSettings,
) -> Result<AnyShot, ReduceError> {
    let rec = crate::record::read_record(path)?.record;
    Ok(if is_pressure_only(&rec) {
        AnyShot::PressureOnly(Box::new(shot_file(path, Some(&rec))?))
    } else {
        AnyShot::Rod(Box::new(super::shot_file(path, Some(&rec), settings)?))
    })
}

impl PressureShot {
    /// The reduction with the record it was made from (its file and SHA-256).
    pub fn with_source(mut self, file: &str, sha256: &str) -> PressureShot {
        self.source = Some(Source {
            file: file.to_string(),
            sha256: sha256.to_string(),
            blastlab_version: Cow::Borrowed(crate::VERSION),
        });
        self
    }
}

impl std::fmt::Display for PressureShot {
    /// The reduction as a lab engineer reads it (the text `reduce` prints).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "{} ({}, pressure-only: no gauges)",
            self.shot_id, self.kind
        )?;
        match &self.applied {
            Some(a) => {
                let to_end = if self.positive_phase_to_end {
                    " (still positive at the record's end: lower bounds)"
                } else {
                    ""
                };
                writeln!(
                    f,
                    "  applied      {}: peak {:.4} MPa (raw max {:.4} MPa), impulse {:.4} kPa.s, positive phase {:.3} ms{to_end}, arrival {:.4} ms",
                    a.channel,
                    a.peak_pa / 1e6,
                    a.raw_max_pa / 1e6,
                    a.impulse_pa_s / 1e3,
                    a.positive_duration_s * 1e3,
                    a.arrival_s * 1e3
                )?;
                if let Some(fr) = &a.friedlander {
                    writeln!(
                        f,
                        "  Friedlander  P {:.4} MPa, Td {:.3} ms, b {:.3}, impulse {:.4} kPa.s, residual {:.1}%",
                        fr.peak_pa / 1e6,
                        fr.duration_s * 1e3,
                        fr.decay,
                        fr.impulse_pa_s / 1e3,
                        100.0 * fr.residual_rel
                    )?;
                }
            }
            None => writeln!(f, "  applied      none: no front on P1")?,
        }
        if let Some(i) = &self.incident {
            let speed = i
                .speed_m_s
                .map_or("-".to_string(), |u| format!("{u:.1} m/s"));
            writeln!(
                f,
                "  incident     {speed} from P2 to P1 over {:.1} mm ({}); P2's overpressure {:.4} MPa (ideal air: {:.1} m/s)",
                i.spacing_m * 1e3,
                i.spacing_source,
                i.overpressure_pa / 1e6,
                i.ideal_speed_m_s
            )?;
            if let Some(r) = i.reflected_ratio {
                writeln!(
                    f,
                    "  reflected    P1 peak / P2 incident {r:.2} (ideal air {:.2})",
                    i.ideal_reflected_ratio
                )?;
            }
        }
        writeln!(f, "  transmitted  {}", self.transmitted)?;
        for i in self.instruments.iter().filter(|i| i.is_fault()) {
            writeln!(f, "  instrument   {}", i.line())?;
        }
        for w in &self.warnings {
            writeln!(f, "  warning: {w}")?;
        }
        Ok(())
    }
}
