//! One shot reduced (seed Sec 5.3-5.5): condition -> calibrate -> analyse -> compare, into a
//! typed, serialisable [`ShotReduction`]. The lab's daily job after every shot; `blastlab
//! reduce` prints it, `blastlab campaign` runs it over a folder.
//!
//! Definitions (the same everywhere: `docs/REDUCTION.md`):
//! - the *applied* pressure is P1's, from its reflected arrival on: when P1 shows the
//!   incident shock first (a transducer a little upstream of the face), the incident first
//!   rise is excluded (Sec 5.4.3); [`face_arrival`] says how it is told apart;
//! - the applied *peak* is the largest value of P1 under a moving average over
//!   [`TRANSDUCER_SMOOTH_S`] (4.8 us: three samples at 625 kHz, which takes the Kulite's
//!   240 kHz ringing down to 16% while a blast decaying over milliseconds loses < 0.1%);
//!   the raw maximum is reported as `raw_max_pa`;
//! - the applied *impulse* is P1's integral from the reflected arrival over its positive
//!   phase (until it first falls to zero), and `positive_duration_s` that phase's length;
//! - the Friedlander fit is made over that phase with its duration held within the last 20% of the
//!   positive duration (the form is zero at Td, so Td is the phase's end; left free, a
//!   shock-tube pulse that is not Friedlander-shaped drives Td to thousands of seconds),
//!   and reports its residual; a residual over [`FIT_WARNING`] is a warning;
//! - the transmitted figures are those of [`crate::analysis::pulse`] on the filtered,
//!   calibrated gauge mean, and carry the calibration's relative uncertainty;
//! - `impulse_ratio` is the transmitted impulse over the applied one (Sec 5.4.3: the foam
//!   does not change the impulse).

use crate::analysis::pulse::{positive_phase_from, transmitted_pulse, TransmittedPulse};
use crate::calibration::choose::{choose, CalibrationChoice, UsedCalibration};
use crate::compare::{compare, Comparison, Measured};
use crate::dsp::arrival::{largest_jump, Front, FrontScale};
use crate::dsp::condition::{condition, ConditionOptions, Conditioned};
use crate::dsp::friedlander;
use crate::record::{Channel, ChannelKind, Meta, MetaValue, Record, ShotKind};
use std::borrow::Cow;
use std::path::PathBuf;

pub mod direct;
mod peak;
pub mod pressure;
mod results;
mod settings;
pub mod store;
pub mod threat;
pub mod uncertainty;

pub use peak::{peak_past_the_ring, read_peak, RING_RESOLVED_HZ, TRANSDUCER_SMOOTH_S};
pub use results::{
    running_impulse, Applied, FriedlanderFit, ShotReduction, Source, Specimen, Traces, Transmitted,
};
pub use settings::{ReduceError, ReduceSettings};

/// A Friedlander fit whose relative residual exceeds this is a warning.
pub const FIT_WARNING: f64 = 0.15;
/// The reflected shock reaches a transducer near the face within this of the incident one.
pub const REFLECTED_WITHIN_S: f64 = 2.5e-4;
/// A second jump at least this fraction of the first is the reflected shock (the reflected
/// jump of a shock in air is at least the incident one: p5 - p2 >= p2 - p1).
pub const REFLECTED_JUMP: f64 = 0.7;

/// Which moving-average window (one type for every command: [`crate::dsp::window`]).
pub use crate::dsp::window::Window;

/// Where the load reaches the face on P1, after its first front `first`: the reflected
/// shock when P1 shows the incident one first (a second jump within
/// [`REFLECTED_WITHIN_S`] at least [`REFLECTED_JUMP`] times the first), else the first
/// front itself (P1 at the face sees the reflected pressure at once). Returns (the face's
/// front, the incident one when told apart).
pub fn face_arrival(p1: &[f64], first: Front, fs: f64) -> (Front, Option<Front>) {
    let scale = FrontScale::at(fs);
    let lo = first.index.ceil() as usize + 2 * scale.level;
    let hi = first.index as usize + (REFLECTED_WITHIN_S * fs) as usize;
    let jump = first.level_after - first.level_before;
    match largest_jump(p1, lo, hi, 1.0, scale) {
        Some(r) if jump > 0.0 && r.level_after - r.level_before >= REFLECTED_JUMP * jump => {
            (r, Some(first))
        }
        _ => (first, None),
    }
}

/// The applied pressure's figures from the conditioned P1 (module doc).
pub fn applied<'c>(
    c: &'c Conditioned,
    warnings: &mut Vec<String>,
) -> Option<(Applied, usize, &'c [f64])> {
    let p1 = c.pressure(crate::dsp::condition::FACE_CHANNEL)?;

    let first = p1.arrival?;
    let (face, incident) = face_arrival(&p1.pa, first, c.fs);
    let dt = 1.0 / c.fs;
    // the face's front lies after the quiet part, wherever the trigger is
    let mut a = (face.index.floor().max(0.0) as usize).max(c.quiet_end.min(c.n));
    // at a low rate the sample before the halfway crossing may still be at (or below) the
    // quiet level: the phase starts at the first sample of the rise
    if p1.pa.get(a).is_some_and(|v| *v <= 0.0) {
        a = (face.index.ceil().max(0.0) as usize).min(p1.pa.len().saturating_sub(1));
    }
    // from the sample at the front's halfway crossing on: the phase's impulse counts the
    // rise from there (the half sample before it is the integration's first-order error)
    let phase = positive_phase_from(&p1.pa, a, dt)?;
    let seg = &p1.pa[a..phase.end];
    let peak = read_peak(seg, face.index - a as f64, c.fs);
    // Friedlander over the phase, Td in [0.8, 1] of its duration, the first two samples
    // after the front (the amplifier's rise) skipped
    let a0 = (face.index.ceil() as usize + 2).min(phase.end);
    let tau: Vec<f64> = (a0..phase.end)
        .map(|i| (i as f64 - face.index) * dt)
        .collect();
    let data = &p1.pa[a0..phase.end];
    let d = phase.duration;
    let fit = friedlander::fit(&tau, data, (0.8 * d, d)).map(|f| FriedlanderFit {
        peak_pa: f.peak_pa,
        duration_s: f.duration_s,
        decay: f.decay,
        impulse_pa_s: f.impulse_pa_s(),
        residual_rel: f.residual_rel(&tau, data),
    });
    match &fit {
        Some(f) if f.residual_rel.is_nan() || f.residual_rel > FIT_WARNING => warnings.push(format!(
            "the applied pressure is not Friedlander-shaped: the fit misses it by {:.0}% (rms over the positive phase); use the measured peak and impulse",
            100.0 * f.residual_rel
        )),
        None => warnings.push("no Friedlander fit of the applied pressure (too few samples)".into()),
        _ => {}
    }
    if phase.end == p1.pa.len() {
        warnings.push("the applied pressure is still positive at the record's end: impulse and duration are lower bounds".into());
    }
    Some((
        Applied {
            channel: p1.name.clone(),
            arrival_s: c.time(face.index),
            incident_arrival_s: incident.map(|f| c.time(f.index)),
            peak_pa: peak,
            raw_max_pa: seg.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            impulse_pa_s: phase.impulse,
            positive_duration_s: phase.duration,
            friedlander: fit,
            peak_uncertainty_pa: None,
            impulse_uncertainty_pa_s: None,
            positive_duration_uncertainty_s: None,
        },
        a,
        p1.pa.as_slice(),
    ))
}

fn transmitted(c: &Conditioned, t: &TransmittedPulse, unc: Option<f64>) -> Transmitted {
    let dt = 1.0 / c.fs;
    let plat = t.plateau.ok();
    Transmitted {
        arrival_s: c.time(t.phase.arrival as f64),
        plateau_pa: plat.map(|p| p.level),
        plateau_start_s: plat.map(|p| c.time(p.start as f64)),
        plateau_duration_s: plat.map(|p| (p.hi - p.start) as f64 * dt),
        no_plateau: t.plateau.err().map(|e| Cow::Borrowed(e.reason())),
        peak_pa: t.phase.peak,
        peak_time_s: c.time(t.phase.peak_index as f64),
        impulse_pa_s: t.phase.impulse,
        enhanced: t.enhanced,
        enhancement_ratio: t.enhancement_ratio,
        regime: t.regime,
        uncertainty_rel: unc,
        plateau_uncertainty_pa: None,
        peak_uncertainty_pa: None,
        impulse_uncertainty_pa_s: None,
        enhancement_ratio_uncertainty: None,
        verdicts: None,
    }
}

/// The specimen from the metadata: `specimen.material` (a library name or a TOML file),
/// `specimen.length_mm`, optionally `specimen.diameter_mm`.
pub fn specimen(
    record: &Record,
) -> Result<(Specimen, crate::physics::material::Material), ReduceError> {
    use crate::record::specimen_keys as key;
    let shot = record.shot_id();
    let sp = record.meta.specimen();
    let name = sp.material().ok_or_else(|| ReduceError::Metadata {
        shot: shot.clone(),
        key: key::MATERIAL,
        source: "missing: a foam shot names its foam (a library name such as cement-384, or a TOML file)".into(),
    })?;
    let length_mm = sp.length_mm().ok_or_else(|| ReduceError::Metadata {
        shot: shot.clone(),
        key: key::LENGTH_MM,
        source: "missing or not a number: the specimen's length in millimetres".into(),
    })?;
    if !(length_mm.is_finite() && length_mm > 0.0 && length_mm < 5000.0) {
        return Err(ReduceError::Metadata {
            shot,
            key: key::LENGTH_MM,
            source: format!("{length_mm} mm: expected a length between 0 and 5000 mm").into(),
        });
    }
    let m = crate::lab::materials::resolve(&name).map_err(|source| ReduceError::Material {
        shot: shot.clone(),
        source,
    })?;
    let positive_m = |mm: Option<f64>| mm.filter(|d| d.is_finite() && *d > 0.0).map(|d| d * 1e-3);
    let diameter_m = positive_m(sp.diameter_mm());
    let residual_strain = match sp.residual_strain() {
        None => None,
        Some(Ok(e)) => Some(e),
        Some(Err(e)) => {
            return Err(ReduceError::Metadata {
                shot,
                key: key::RESIDUAL_STRAIN,
                source: e.into(),
            })
        }
    };
    let mark_spacing_m = positive_m(sp.mark_spacing_mm());
    Ok((
        Specimen {
            material: m.name.clone(),
            length_m: length_mm * 1e-3,
            diameter_m,
            density_kg_m3: m.rho_kg_m3,
            residual_strain,
            mark_spacing_m,
        },
        m,
    ))
}

/// The conditioned traces as a record: pressures in Pa, the filtered gauge mean in V, the
/// transmitted stress in Pa when calibrated; the conditioning's figures in `filter.*` keys.
pub fn filtered_record(record: &Record, c: &Conditioned, cal: Option<(f64, &str)>) -> Record {
    let mut meta = Meta::new();
    for (k, v) in record.meta.iter() {
        if !k.starts_with("provenance.") {
            meta.set(k, v.clone());
        }
    }
    meta.set("filter.window_s", c.window_s);
    meta.set("filter.window_source", c.window_source);
    if let Some(r) = c.ring {
        meta.set("filter.ring_period_s", r.period_s);
        meta.set("filter.ring_uncertainty_s", r.uncertainty_s);
    }
    meta.set("filter.bending_ratio", c.bending_ratio);
    meta.set(
        "filter.bending_flagged",
        if c.bending_flagged { "yes" } else { "no" },
    );
    if let Some((f, src)) = cal {
        meta.set("calibration.factor_pa_per_v", f);
        meta.set("calibration.source", src);
    }
    if let Some(a) = c.applied {
        meta.set("filter.applied.arrival_s", c.time(a.arrival_index));
        meta.set("filter.applied.peak_pa", a.params.peak_pa);
        meta.set("filter.applied.duration_s", a.params.duration_s);
        meta.set("filter.applied.decay", a.params.decay);
        meta.set("filter.applied.impulse_pa_s", a.impulse_pa_s);
    }
    if let Some(f) = c.rod_arrival {
        meta.set("filter.rod_arrival_s", c.time(f.index));
    }
    let f32s = |v: &[f64]| v.iter().map(|&x| x as f32).collect::<Vec<f32>>();
    let mut channels = Vec::new();
    for p in &c.pressures {
        let mut ch = Channel::new(p.name.clone(), f32s(&p.pa));
        ch.kind = ChannelKind::Pressure;
        ch.unit = "Pa".into();
        channels.push(ch);
    }
    if !c.gauge_filtered_v.is_empty() {
        let mut ch = Channel::new("SG_mean", f32s(&c.gauge_filtered_v));
        ch.kind = ChannelKind::Strain;
        ch.extra.set(
            "filtered",
            MetaValue::from("moving average over filter.window_s"),
        );
        ch.extra
            .set("gauges", MetaValue::from(c.gauge_names.join(",")));
        channels.push(ch);
    }
    if let Some(s) = &c.transmitted_pa {
        let mut ch = Channel::new("sigma_t", f32s(s));
        ch.kind = ChannelKind::Pressure;
        ch.unit = "Pa".into();
        ch.extra.set(
            "quantity",
            MetaValue::from("transmitted stress at the rod face"),
        );
        channels.push(ch);
    }
    Record { meta, channels }
}

/// The rod of a shot: the calibration's description, else `rods_dir/ROD.toml`, else the
/// built-in one (R1 when the record names none).
pub fn rod_of(
    record: &Record,
    cal: &UsedCalibration,
    rods_dir: Option<&std::path::Path>,
) -> Result<crate::lab::rods::RodDescription, ReduceError> {
    if let Some(r) = &cal.rod {
        return Ok(r.clone());
    }
    crate::lab::rods::resolve(&record.rod_id(), rods_dir).map_err(|source| ReduceError::Rod {
        shot: record.shot_id(),
        source,
    })
}

/// Condition a record with a calibration and the window the settings ask for.
pub fn condition_with(
    record: &Record,
    cal: &UsedCalibration,
    window: Window,
    reference: &str,
    fit_applied: bool,
) -> Result<Conditioned, ReduceError> {
    let shot = record.shot_id();
    let window = window.or_calibrated(cal.filter_window_s);
    let opts = ConditionOptions {
        window,
        // a calibrated window is the rod's ring period: its ring is looked for around it
        // (which rules out its harmonics; a shot ringing elsewhere is warned about)
        band_hz: cal
            .filter_window_s
            .filter(|w| w.is_finite() && *w > 0.0)
            .map_or(
                crate::dsp::ring_period::DEFAULT_BAND_HZ,
                crate::dsp::ring_period::band_around,
            ),
        factor_pa_per_v: Some(cal.factor_pa_per_v),
        reference: reference.to_string(),
        // the reduction reports the ring and the bending; it makes its own fit
        products: crate::dsp::condition::Products {
            applied_fit: fit_applied,
            ..crate::dsp::condition::Products::ALL
        },
        // a foam shot needs only the applied pressure; a direct shot its reference too
        pressures: (!fit_applied).then(|| vec![crate::dsp::condition::FACE_CHANNEL.to_string()]),
        ..ConditionOptions::default()
    };
    condition(record, &opts).map_err(|source| ReduceError::Condition { shot, source })
}

/// Reduce the shot in the record file `path` ([`shot`]), its source (the file and its
/// SHA-256) set: the digest runs on the other core while the record is read and reduced.
/// `read` is the record when the caller holds it already, read from `path`; else it is read
/// here. An error of the reduction names the file.
pub fn shot_file(
    path: &std::path::Path,
    read: Option<&Record>,
    settings: &ReduceSettings,
) -> Result<ShotReduction, ReduceError> {
    let (r, file, sha) = of_file(path, read, |record| shot(record, settings))?;
    Ok(r.with_source(&file, &sha))
}

/// `reduce` of the record file `path` (read here unless `read` holds it), with the file's
/// name and its SHA-256, taken on the other core while the record is read and reduced; an
/// error of `reduce` names the file.
pub(crate) fn of_file<T>(
    path: &std::path::Path,
    read: Option<&Record>,
    reduce: impl FnOnce(&Record) -> Result<T, ReduceError>,
) -> Result<(T, String, String), ReduceError> {
    let pending = crate::provenance::PendingSha256::start(path);
    let loaded;
    let record = match read {
        Some(r) => r,
        None => {
            loaded = crate::record::read_record(path)?.record;
            &loaded
        }
    };
    let file = path.display().to_string();
    let r = reduce(record).map_err(|e| ReduceError::InFile {
        file: file.clone(),
        source: Box::new(e),
    })?;
    let sha = crate::record::wait_digest(pending, path)?;
    Ok((r, file, sha))
}

/// Reduce one shot (module doc): a foam shot's applied and transmitted figures and its
/// models, or a direct shot's drift check of the calibration.
///
/// ```
/// use blastlab::calibration::choose::CalibrationChoice;
/// use blastlab::compare::ModelSettings;
/// use blastlab::reduce::{shot, ReduceSettings, Window};
/// use blastlab::record::read_record;
/// // a direct shot of the bundled campaign reduced with its rod's true factor
/// // (fixtures/twin/D02.truth.json): the factor P2 implies drifts from it by less than 2%
/// let rec = read_record("fixtures/twin/D02.h5".as_ref())?.record;
/// let settings = ReduceSettings {
///     calibration: CalibrationChoice::Factor(613059.87),
///     window: Window::Auto,
///     models: ModelSettings::none(),
///     ..ReduceSettings::default()
/// };
/// let r = shot(&rec, &settings)?;
/// let drift = r.direct.unwrap().against_reference.unwrap().drift_rel;
/// assert!(drift.abs() < 0.02, "{drift}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn shot(record: &Record, settings: &ReduceSettings) -> Result<ShotReduction, ReduceError> {
    let resolved = resolve(record, settings)?;
    shot_with(record, &resolved, settings)
}

/// What a reduction takes besides the record's samples and the settings: the calibration
/// and, for a foam shot, its specimen, foam and rod, each found from the record's metadata,
/// the settings and the files they name (the calibration store, a rod description, a
/// material file). Made from the metadata alone, so a stored reduction can be keyed by it
/// without reading the samples ([`store`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    pub calibration: UsedCalibration,
    pub foam: Option<FoamParts>,
    /// A direct shot's rod: the gauges' lag behind the face in the drift check's fit.
    pub direct_rod: Option<crate::lab::rods::RodDescription>,
}

/// A foam shot's specimen, its foam and the rod that supports it.
#[derive(Debug, Clone, PartialEq)]
pub struct FoamParts {
    pub specimen: Specimen,
    pub material: crate::physics::material::Material,
    pub rod: crate::lab::rods::RodDescription,
}

/// Find what a reduction of `record` takes besides its samples ([`Resolved`]); only the
/// record's metadata is read.
pub fn resolve(record: &Record, settings: &ReduceSettings) -> Result<Resolved, ReduceError> {
    let shot = record.shot_id();
    let kind = record.shot_kind();
    if !kind.is_blast() {
        return Err(ReduceError::Kind {
            shot,
            kind: record.kind(),
        });
    }
    let calibration = choose(&settings.calibration, record)
        .map_err(|source| ReduceError::Calibration { shot, source })?;
    let foam = if kind == ShotKind::Foam {
        let (specimen, material) = specimen(record)?;
        let rod = rod_of(record, &calibration, settings.rods_dir.as_deref())?;
        Some(FoamParts {
            specimen,
            material,
            rod,
        })
    } else {
        None
    };
    let direct_rod = if kind == ShotKind::Direct {
        Some(rod_of(record, &calibration, settings.rods_dir.as_deref())?)
    } else {
        None
    };
    Ok(Resolved {
        calibration,
        foam,
        direct_rod,
    })
}

/// The files and folders besides its record that [`resolve`] reads for `record` (a
/// pipeline records their states and reruns when one changes): its rod's description file
/// (absent: the built-in one is used, and a file put there later would be), its rod's
/// folder in the calibration store when its calibration is the store's newest (the store
/// folder and the named file for a named one), and its material's file when its metadata
/// names one.
pub fn reads(record: &Record, settings: &ReduceSettings) -> Vec<PathBuf> {
    let rod = record.rod_id();
    let mut out =
        vec![crate::lab::rods::rods_dir(settings.rods_dir.as_deref()).join(format!("{rod}.toml"))];
    match &settings.calibration {
        CalibrationChoice::Store(dir) => out.push(dir.join(&rod)),
        CalibrationChoice::Named { name, dir } => {
            out.push(dir.clone());
            out.push(PathBuf::from(name));
        }
        CalibrationChoice::Factor(_) | CalibrationChoice::Made { .. } => {}
    }
    if let Some(m) = record.meta.specimen().material() {
        if let Some(p) = crate::lab::materials::file_named(&m) {
            out.push(p.to_path_buf());
        }
    }
    out
}

/// Reduce one shot with what [`resolve`] found for it.
pub fn shot_with(
    record: &Record,
    resolved: &Resolved,
    settings: &ReduceSettings,
) -> Result<ShotReduction, ReduceError> {
    let shot_id = record.shot_id();
    let kind = record.shot_kind();
    if !kind.is_blast() {
        return Err(ReduceError::Kind {
            shot: shot_id,
            kind: record.kind(),
        });
    }
    let cal = &resolved.calibration;
    // a foam shot's applied pressure is fitted below, bounded by its positive phase; a
    // direct shot's calibration window is the conditioning's fit, as `calibrate` has it
    let c = condition_with(
        record,
        cal,
        settings.window,
        &settings.reference,
        kind == ShotKind::Direct,
    )?;
    let mut warnings: Vec<String> = c.notes.clone();
    warnings.extend(window_warning(&c, cal, settings));
    let gauges: &[f64] = c
        .transmitted_pa
        .as_deref()
        .ok_or_else(|| ReduceError::NoChannel {
            shot: shot_id.clone(),
            channel: "strain",
            what: "the rod's gauges give the transmitted stress",
        })?;
    let mut out = skeleton(record, &c, cal, settings);
    let applied_fig = applied(&c, &mut warnings);
    let rod = resolved
        .foam
        .as_ref()
        .map(|f| &f.rod)
        .or(resolved.direct_rod.as_ref());
    let stated = uncertainty::Instruments::of(
        record,
        &c.gauge_names,
        rod.and_then(|r| r.gauge_sensitivity_u_rel.map(|u| (u, r.source.as_str()))),
        c.quiet_end,
    );
    let budget_in = applied_fig.as_ref().map(|(a, start, p1)| BudgetIn {
        stated: &stated,
        start: *start,
        front: a.arrival_s * c.fs + c.trigger as f64,
        p1,
    });
    let budget = if kind == ShotKind::Direct {
        finish_direct(
            &mut out,
            &c,
            gauges,
            resolved,
            settings,
            applied_fig.clone(),
            &mut warnings,
        );
        budget_in.map(|b| b.budget(&c, cal, &[], settings.uncertainty))
    } else {
        finish_foam(
            &mut out,
            &c,
            gauges,
            resolved,
            settings,
            applied_fig.clone(),
            &mut warnings,
        )?;
        budget_in.map(|b| b.budget(&c, cal, &c.gauge_mean_v, settings.uncertainty))
    };
    if let Some(b) = budget.flatten() {
        out.set_uncertainty(b);
    }
    out.warnings = warnings;
    Ok(out)
}

/// What a shot's uncertainty budget is read from besides the conditioned record.
struct BudgetIn<'a> {
    stated: &'a uncertainty::Instruments,
    start: usize,
    front: f64,
    p1: &'a [f64],
}

impl BudgetIn<'_> {
    fn budget(
        &self,
        c: &Conditioned,
        cal: &UsedCalibration,
        gauges_v: &[f64],
        method: uncertainty::Method,
    ) -> Option<uncertainty::Budget> {
        let setup = uncertainty::Setup {
            fs: c.fs,
            p1: self.p1,
            start: self.start,
            front: self.front,
            gauges_v,
            filtered_pa: if gauges_v.is_empty() {
                &[]
            } else {
                c.transmitted_pa.as_deref().unwrap_or(&[])
            },
            factor: cal.factor_pa_per_v,
            window: c.window_s * c.fs,
            quiet_end: c.quiet_end.min(c.n),
        };
        let ctx = uncertainty::Context {
            instruments: self.stated,
            factor_u_rel: cal.uncertainty_rel,
            factor_source: &cal.source,
            dropped_gauges_rel: c.gauge_uncertainty_rel,
            ring_u_s: c.ring.map(|r| r.uncertainty_s),
        };
        uncertainty::budget(&setup, &ctx, method)
    }
}

impl ShotReduction {
    /// Put each figure's expanded uncertainty beside it and keep the budget.
    fn set_uncertainty(&mut self, b: uncertainty::Budget) {
        use uncertainty::keys as k;
        if let Some(a) = &mut self.applied {
            a.peak_uncertainty_pa = b.expanded(k::APPLIED_PEAK);
            a.impulse_uncertainty_pa_s = b.expanded(k::APPLIED_IMPULSE);
            a.positive_duration_uncertainty_s = b.expanded(k::APPLIED_DURATION);
        }
        if let Some(t) = &mut self.transmitted {
            t.plateau_uncertainty_pa = b.expanded(k::PLATEAU);
            t.peak_uncertainty_pa = b.expanded(k::TRANSMITTED_PEAK);
            t.impulse_uncertainty_pa_s = b.expanded(k::TRANSMITTED_IMPULSE);
            t.enhancement_ratio_uncertainty = b.expanded(k::ENHANCEMENT);
            if let Some(a) = &self.applied {
                t.verdicts = uncertainty::verdicts(t, (a.peak_pa, a.peak_uncertainty_pa));
            }
        }
        self.impulse_ratio_uncertainty = b.expanded(k::IMPULSE_RATIO);
        self.uncertainty = Some(b);
    }
}

/// A warning when the shot rings at a period 5% or more from the calibration's window (the
/// window taken from the calibration): the rod may not be the one calibrated.
fn window_warning(
    c: &Conditioned,
    cal: &UsedCalibration,
    settings: &ReduceSettings,
) -> Option<String> {
    let w = cal.filter_window_s?;
    if settings.window != Window::Calibration {
        return None;
    }
    let r = c
        .ring
        .filter(|r| r.prominence >= crate::dsp::condition::MIN_PROMINENCE)?;
    ((r.period_s / w - 1.0).abs() > 0.05).then(|| {
        format!(
            "the shot rings at {:.1} us, the calibration's window is {:.1} us: check the rod and its calibration",
            r.period_s * 1e6,
            w * 1e6
        )
    })
}

/// The reduction before its figures: the shot, its calibration and conditioning, and its
/// filtered record when traces are kept.
fn skeleton(
    record: &Record,
    c: &Conditioned,
    cal: &UsedCalibration,
    settings: &ReduceSettings,
) -> ShotReduction {
    let filtered = settings
        .keep_traces
        .then(|| filtered_record(record, c, Some((cal.factor_pa_per_v, cal.source.as_str()))));
    ShotReduction {
        shot_id: record.shot_id(),
        source: None,
        kind: record.shot_kind(),
        rod_id: record.meta.get("rod_id").map(|v| v.to_string()),
        date: record.meta.get("date").map(|v| v.to_string()),
        calibration: cal.clone(),
        ring_period_s: c.ring.map(|r| r.period_s),
        filter_window_s: c.window_s,
        window_source: match (settings.window, cal.filter_window_s) {
            (Window::Calibration, Some(_)) => {
                "the calibration's (the rod's ring period on its direct shots)".to_string()
            }
            _ => c.window_source.to_string(),
        },
        bending_ratio: c.bending_ratio,
        specimen: None,
        applied: None,
        transmitted: None,
        impulse_ratio: None,
        impulse_ratio_uncertainty: None,
        uncertainty: None,
        threat: None,
        models: Comparison::default(),
        direct: None,
        instruments: c.instruments.clone(),
        warnings: Vec::new(),
        traces: None,
        filtered,
        rod: None,
    }
}

/// The sample the figures count time from: the trigger, clamped into the record.
fn trigger_sample(c: &Conditioned) -> usize {
    (c.trigger.max(0) as usize).min(c.n)
}

/// A direct shot: its drift check against the reference, the applied pulse and its traces.
fn finish_direct(
    out: &mut ShotReduction,
    c: &Conditioned,
    gauges: &[f64],
    resolved: &Resolved,
    settings: &ReduceSettings,
    applied_fig: Option<(Applied, usize, &[f64])>,
    warnings: &mut Vec<String>,
) {
    let cal = &resolved.calibration;
    let delay = resolved
        .direct_rod
        .as_ref()
        .map(|r| r.rod().gauge_delay_s());
    out.direct = Some(direct::check(c, cal, &settings.reference, delay, warnings));
    if let Some((a, _, _)) = &applied_fig {
        out.applied = Some(a.clone());
    }
    if settings.keep_traces {
        out.traces = Some(Traces {
            t_s: (0..c.n).map(|i| c.time(i as f64)).collect(),
            dt_s: 1.0 / c.fs,
            trigger: trigger_sample(c),
            applied_arrival: applied_fig.as_ref().map(|f| f.1),
            applied_pa: c.pressure("P1").map(|p| p.pa.clone()).unwrap_or_default(),
            transmitted_pa: gauges.to_vec(),
            raw_gauges_pa: c
                .gauge_mean_v
                .iter()
                .map(|v| v * cal.factor_pa_per_v)
                .collect(),
            applied_impulse_pa_s: Vec::new(),
            transmitted_impulse_pa_s: Vec::new(),
        });
    }
}

/// A foam shot: the applied and transmitted pulses, the models against them, the figures
/// stamped on the filtered record, and the traces.
fn finish_foam(
    out: &mut ShotReduction,
    c: &Conditioned,
    gauges: &[f64],
    resolved: &Resolved,
    settings: &ReduceSettings,
    applied_fig: Option<(Applied, usize, &[f64])>,
    warnings: &mut Vec<String>,
) -> Result<(), ReduceError> {
    let shot_id = out.shot_id.clone();
    let cal = &resolved.calibration;
    let dt = 1.0 / c.fs;
    // the pulses are searched after the quiet part, wherever the DAQ triggered
    let from = c.quiet_end.min(c.n);
    let (app, a_idx, p1_pa) = applied_fig.ok_or_else(|| ReduceError::NoSignal {
        shot: shot_id.clone(),
        what: match c
            .instruments
            .iter()
            .find(|f| f.channel == crate::dsp::condition::FACE_CHANNEL && f.is_fault())
        {
            Some(f) => format!("no usable applied pressure: {}", f.line()),
            None => "P1 shows no applied pressure (no P1 channel, or no front on it)".into(),
        },
    })?;
    let ring = (c.window_s * c.fs).round().max(1.0) as usize;
    let tp = transmitted_pulse(gauges, from, dt, ring, app.peak_pa).ok_or_else(|| {
        ReduceError::NoSignal {
            shot: shot_id.clone(),
            what: "no transmitted stress in the record".into(),
        }
    })?;
    if let Err(e) = tp.plateau {
        warnings.push(format!("no transmitted plateau: {}", e.reason()));
    }
    let (spec, material, rod) = match &resolved.foam {
        Some(f) => (f.specimen.clone(), &f.material, f.rod.clone()),
        None => {
            return Err(ReduceError::Metadata {
                shot: shot_id.clone(),
                key: "kind",
                source: "foam, but its specimen was not resolved (reduce::resolve)".into(),
            })
        }
    };
    let measured = Measured {
        dt,
        trigger: trigger_sample(c),
        applied_pa: p1_pa,
        applied_arrival: a_idx,
        applied_peak_pa: app.peak_pa,
        transmitted_pa: gauges,
        transmitted: &tp,
        window_samples: c.window_s * c.fs,
        ring_samples: ring,
    };
    out.models = compare(
        &measured,
        material,
        spec.length_m,
        &rod.rod(),
        &settings.models,
    )
    .map_err(|source| ReduceError::Compare {
        shot: shot_id.clone(),
        source,
    })?;
    // the gauges left out widen the transmitted figures' uncertainty (dsp::health)
    let unc = match (cal.uncertainty_rel, c.gauge_uncertainty_rel) {
        (u, 0.0) => u,
        (Some(u), g) => Some(u.hypot(g)),
        (None, g) => Some(g),
    };
    let tr = transmitted(c, &tp, unc);
    if let Some(f) = &mut out.filtered {
        stamp_figures(&mut f.meta, &app, &tr);
    }
    out.impulse_ratio = Some(tr.impulse_pa_s / app.impulse_pa_s);
    out.applied = Some(app);
    out.transmitted = Some(tr);
    out.specimen = Some(spec);
    out.rod = Some(rod);
    if settings.keep_traces {
        out.traces = Some(Traces {
            t_s: (0..c.n).map(|i| c.time(i as f64)).collect(),
            dt_s: dt,
            trigger: trigger_sample(c),
            applied_arrival: Some(a_idx),
            applied_pa: p1_pa.to_vec(),
            transmitted_pa: gauges.to_vec(),
            raw_gauges_pa: Vec::new(),
            applied_impulse_pa_s: running_impulse(p1_pa, a_idx, dt),
            transmitted_impulse_pa_s: running_impulse(gauges, from, dt),
        });
    }
    Ok(())
}

/// The shot's figures in the filtered record's metadata (`reduce.applied.*`,
/// `reduce.transmitted.*`).
fn stamp_figures(meta: &mut crate::record::Meta, app: &Applied, tr: &Transmitted) {
    meta.set("reduce.applied.arrival_s", app.arrival_s);
    meta.set("reduce.applied.peak_pa", app.peak_pa);
    meta.set("reduce.applied.impulse_pa_s", app.impulse_pa_s);
    meta.set(
        "reduce.applied.positive_duration_s",
        app.positive_duration_s,
    );
    if let Some(p) = tr.plateau_pa {
        meta.set("reduce.transmitted.plateau_pa", p);
    }
    meta.set("reduce.transmitted.peak_pa", tr.peak_pa);
    meta.set("reduce.transmitted.impulse_pa_s", tr.impulse_pa_s);
    meta.set("reduce.transmitted.regime", tr.regime.as_str());
}
