//! The digital twin's scenarios (`blastlab twin SCENARIO.toml OUT_DIR`): records of shots that were never fired, computed
//! from the physics, each with a truth file of what a reduction should recover.
//!
//! A scenario names blasts (a shock-tube setting run through the numerical tube of
//! `blastlab tube`, or an analytic pulse at the loaded face), shots (direct on the rod, or a
//! foam specimen whose transmitted stress the finite-volume solver computes with the rod as
//! its elastic support), quasi-static curves, and optional changes to the instruments of
//! [`Instruments::seed`]. Blasts shared by several shots run once.
//!
//! Choices a careful experimentalist would make where the seed is silent, stated here:
//! - the DAQ triggers when P2 (the first transducer the shock reaches) exceeds
//!   `trigger_level` (default 20 kPa) over ambient; the record keeps `pretrigger` before it;
//! - a specimen's face is loaded by the pressure the rigid end wall of the tube would see
//!   (the uncoupled load of Sec 3.6, what P1 measures in the lab), and the specimen sits where
//!   the direct shots' rod face sits;
//! - the analytic pulse is the reflected overpressure at the face; the incident shock that P2
//!   sees before the reflected one is the shock whose normal reflection gives the pulse's
//!   peak (Rankine-Hugoniot), decaying with the pulse's shape; behind its reflected front P2
//!   reads the face's pressure at the same time (the gas there is at rest);
//! - the transmitted plateau and the pulse's regime (rectangular, rising, enhanced) are those
//!   of [`crate::analysis::pulse`], on the stress the twin puts on the rod's face.
//!
//! Same scenario, same bytes: the noise is seeded per shot and channel, no clock or path
//! enters a file.

pub mod bar_shot;
mod blast;
pub mod chain;
pub mod faults;
pub mod instruments;
mod shot;
pub mod synthetic;
pub mod truth;

use crate::lab::tube::TubeSpec;
use crate::twin::chain::Resonator;
use crate::twin::instruments::Instruments;
use crate::units::{parse_quantity, FREQUENCY, LENGTH, TIME};
use bar_shot::make_bar_shot;
use blast::{run_blast, Blast};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::json;
use shot::{make_quasistatic, make_shot, Made};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a scenario cannot be made. Every variant names the place in the scenario (file,
/// table, key) or the path.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("{place}: {problem}")]
    Input { place: String, problem: String },
    #[error("{place}: cannot read: {source}")]
    Read {
        place: String,
        #[source]
        source: std::io::Error,
    },
    /// The scenario is not TOML of the scenario's shape (the cause: the TOML parser's error).
    #[error("{place}: {source}")]
    Toml {
        place: String,
        #[source]
        source: toml::de::Error,
    },
    #[error("{place}: faults: {source}")]
    Fault {
        place: String,
        #[source]
        source: crate::twin::faults::FaultSpecError,
    },
    /// A specimen's material the finite volumes cannot take.
    #[error("{place}: material {material}: {source}")]
    Foam {
        place: String,
        material: String,
        #[source]
        source: crate::physics::material::FoamError,
    },
    /// The `[instruments]` rod's geometry is not a rod.
    #[error("{place}: [instruments] {source}")]
    Rod {
        place: String,
        #[source]
        source: crate::physics::rod::GeometryError,
    },
    #[error("{place}: the tube cannot be run: {source}")]
    TubeRun {
        place: String,
        #[source]
        source: crate::physics::exact::gas_riemann::GasError,
    },
    /// A blast's `pulse` that is not a load (the cause: the load's own parse error).
    #[error("{place} pulse: {source}")]
    Pulse {
        place: String,
        #[source]
        source: Box<crate::lab::load::LoadSpecError>,
    },
    #[error("{place}: {source}")]
    Unit {
        place: String,
        #[source]
        source: crate::units::UnitError,
    },
    #[error("{place}: {source}")]
    Material {
        place: String,
        #[source]
        source: crate::lab::materials::MaterialError,
    },
    #[error("{place}: {source}")]
    Tube {
        place: String,
        #[source]
        source: crate::lab::tube::TubeSpecError,
    },
    #[error("{place}: the finite-volume run failed: {source}")]
    Fv {
        place: String,
        #[source]
        source: crate::physics::fv::FvError,
    },
    #[error("{place}: {source}")]
    Instruments {
        place: String,
        #[source]
        source: crate::twin::instruments::TwinError,
    },
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    #[error("{path}: cannot write: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: crate::error::Cause,
    },
    #[error("{path}: exists and the twin did not write it ({why}); move it, choose another folder, or give --force to replace it")]
    WouldReplace { path: PathBuf, why: String },
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
}

impl crate::error::Blame for ScenarioError {
    /// Bad input (exit 2) unless the machine failed to write or a run failed.
    fn is_bad_input(&self) -> bool {
        match self {
            ScenarioError::Write { .. } => false,
            // a run refused for its size is the request's; one that failed is not
            ScenarioError::Fv { source, .. } => source.is_bad_input(),
            ScenarioError::Record(r) => r.is_bad_input(),
            ScenarioError::Output(o) => o.is_bad_input(),
            ScenarioError::Foam { source, .. } => source.is_bad_input(),
            ScenarioError::TubeRun { source, .. } => source.is_bad_input(),
            _ => true,
        }
    }
}

pub(crate) fn input(place: &str, problem: impl Into<String>) -> ScenarioError {
    ScenarioError::Input {
        place: place.to_string(),
        problem: problem.into(),
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    #[serde(default)]
    instruments: InstrumentSpec,
    #[serde(default)]
    blasts: BTreeMap<String, BlastSpec>,
    #[serde(default)]
    shot: Vec<ShotSpec>,
    #[serde(default)]
    quasistatic: Vec<QsSpec>,
    #[serde(default)]
    bar_shot: Vec<BarShotSpec>,
}

/// Changes to [`Instruments::seed`].
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstrumentSpec {
    head_length: Option<String>,
    damping_ratio: Option<f64>,
    cutoff: Option<String>,
    resonance: Option<String>,
    adc_range_v: Option<f64>,
    gauge_noise_v: Option<f64>,
    pressure_noise_v: Option<f64>,
    bending_ratio: Option<f64>,
    gauge_gain: Option<f64>,
    sensitivity_pa_per_v: Option<f64>,
    /// The transducers' stated sensitivity uncertainty (relative, standard): written on the
    /// records' P1 and P2, and each shot's sensitivities drawn from it.
    sensitivity_u_rel: Option<f64>,
    /// The gauges' stated sensitivity uncertainty since the rod's calibration: written on
    /// the records' gauges, and each shot's gauge factors drawn from it.
    gauge_u_rel: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BlastSpec {
    tube: Option<TubeSpec>,
    /// A load at the face (`blastlab model --load` syntax, e.g. friedlander:1.2MPa:6ms:1).
    pulse: Option<String>,
    /// Pulse only: the driven gas's pressure and temperature (default 1 bar, 293.15 K) and
    /// when the reflected shock reaches the face.
    ambient: Option<String>,
    temperature: Option<String>,
    arrival: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShotSpec {
    id: String,
    kind: String,
    blast: String,
    #[serde(default = "default_layout")]
    layout: String,
    seed: u64,
    date: Option<String>,
    rod_id: Option<String>,
    material: Option<String>,
    length: Option<String>,
    diameter: Option<String>,
    cells: Option<usize>,
    duration: Option<String>,
    pretrigger: Option<String>,
    trigger_level: Option<String>,
    /// Instrument faults to make ([`faults`]): `["dead:SG3", "swap:P1:P2", ...]`.
    #[serde(default)]
    faults: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct QsSpec {
    id: String,
    material: String,
    length: String,
    diameter: Option<String>,
    seed: u64,
    #[serde(default = "default_qs_layout")]
    layout: String,
    date: Option<String>,
    max_strain: Option<f64>,
    duration: Option<String>,
    rate: Option<String>,
}

/// A split-Hopkinson bar shot ([`bar_shot`]): a striker on the incident bar, the foam
/// between the bars by the finite volumes.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BarShotSpec {
    id: String,
    /// The bar pair: a name of `data/bars` (or `$BLASTLAB_BARS_DIR`) or a path.
    bar: String,
    /// A material of the library with a load envelope (the foam the finite volumes crush).
    material: String,
    length: String,
    diameter: String,
    striker_speed: String,
    /// Default 0.5 m.
    striker_length: Option<String>,
    /// The raised-cosine ends of the incident wave; default 20 us.
    rise: Option<String>,
    /// Gaussian noise on each gauge, in its channel's unit (volts through a bridge, else
    /// strain); default 5e-6.
    noise_v: Option<f64>,
    /// Default 1 MHz.
    rate: Option<String>,
    /// The specimen's cells; default 100.
    cells: Option<usize>,
    seed: u64,
    #[serde(default = "default_layout")]
    layout: String,
    date: Option<String>,
}

fn default_layout() -> String {
    "h5".into()
}
fn default_qs_layout() -> String {
    "csv".into()
}

/// A quantity of the scenario at `place` (its default when absent); a bad one names the file,
/// the table and the key.
fn quantity(
    text: &Option<String>,
    default: f64,
    dim: crate::units::Dim,
    place: &str,
    key: &str,
) -> Result<f64, ScenarioError> {
    match text {
        Some(t) => parse_quantity(t, dim).map_err(|source| ScenarioError::Unit {
            place: format!("{place}: {key}"),
            source,
        }),
        None => Ok(default),
    }
}

fn instruments(spec: &InstrumentSpec, file: &str) -> Result<Instruments, ScenarioError> {
    let place = format!("{file}: [instruments]");
    let mut inst = Instruments::seed();
    if spec.head_length.is_some() {
        let h = quantity(&spec.head_length, 0.0, LENGTH, &place, "head_length")?;
        let total = inst.rod.length_m();
        if !(h > 0.0 && h < total) {
            return Err(input(
                file,
                format!("[instruments] head_length {h} m must lie inside the {total} m rod"),
            ));
        }
        inst.rod.segments[0].length_m = h;
        inst.rod.segments[1].length_m = total - h;
    }
    if let Some(z) = spec.damping_ratio {
        inst.rod.damping_ratio = z;
    }
    inst.cutoff_hz = quantity(&spec.cutoff, inst.cutoff_hz, FREQUENCY, &place, "cutoff")?;
    if let Some(r) = &spec.resonance {
        inst.transducers.resonator = Resonator {
            natural_hz: quantity(&Some(r.clone()), 0.0, FREQUENCY, &place, "resonance")?,
            ..inst.transducers.resonator
        };
    }
    let set = |v: Option<f64>, into: &mut f64| {
        if let Some(v) = v {
            *into = v;
        }
    };
    set(spec.adc_range_v, &mut inst.adc_range_v);
    set(spec.gauge_noise_v, &mut inst.gauges.noise_v);
    set(spec.pressure_noise_v, &mut inst.transducers.noise_v);
    set(spec.bending_ratio, &mut inst.gauges.bending_ratio);
    set(spec.gauge_gain, &mut inst.gauges.amplifier_gain);
    if let Some(s) = spec.sensitivity_pa_per_v {
        inst.transducers.sensitivity_pa_per_v = [s, s];
    }
    for (name, u) in [
        ("sensitivity_u_rel", spec.sensitivity_u_rel),
        ("gauge_u_rel", spec.gauge_u_rel),
    ] {
        if let Some(u) = u {
            if !(u.is_finite() && (0.0..=0.2).contains(&u)) {
                return Err(input(
                    file,
                    format!(
                        "[instruments] {name} must be a relative uncertainty in [0, 0.2], got {u}"
                    ),
                ));
            }
        }
    }
    inst.stated = crate::twin::instruments::Tolerances {
        sensitivity_u_rel: spec.sensitivity_u_rel,
        gauge_u_rel: spec.gauge_u_rel,
    };
    let positive = [
        ("cutoff", inst.cutoff_hz),
        ("resonance", inst.transducers.resonator.natural_hz),
        ("adc_range_v", inst.adc_range_v),
        ("gauge_gain", inst.gauges.amplifier_gain),
        (
            "sensitivity_pa_per_v",
            inst.transducers.sensitivity_pa_per_v[0],
        ),
    ];
    for (name, v) in positive {
        if !(v > 0.0 && v.is_finite()) {
            return Err(input(
                file,
                format!("[instruments] {name} must be positive, got {v}"),
            ));
        }
    }
    for (name, v) in [
        ("gauge_noise_v", inst.gauges.noise_v),
        ("pressure_noise_v", inst.transducers.noise_v),
        ("bending_ratio", inst.gauges.bending_ratio),
    ] {
        if !(0.0..1.0).contains(&v) {
            return Err(input(
                file,
                format!("[instruments] {name} must be in [0, 1), got {v}"),
            ));
        }
    }
    inst.rod.check().map_err(|source| ScenarioError::Rod {
        place: file.to_string(),
        source,
    })?;
    Ok(inst)
}

/// Make every record of the scenario at `scenario` into `out_dir` (module doc); returns the
/// index written beside them (`index.json`). Nothing is written unless every shot was made.
///
/// ```
/// // the bundled campaign, regenerated (the records and truths of fixtures/twin)
/// let out = tempfile::tempdir()?;
/// let index = blastlab::twin::run("fixtures/twin/campaign.toml".as_ref(), out.path())?;
/// assert_eq!(index["records"].as_array().unwrap().len(), 15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run(scenario: &Path, out_dir: &Path) -> Result<serde_json::Value, ScenarioError> {
    run_within(
        scenario,
        out_dir,
        &crate::physics::work::Limits::default(),
        &crate::progress::ProgressRef::default(),
    )
}

/// Refuse, before anything is made, to write over a file in `out_dir` the twin did not write:
/// a file of one of `names` (or `index.json`) is replaced only when the folder's
/// `index.json` is a twin's index that lists it, or with `--force` (issue 31 case 8: the
/// twin wrote over the user's files of the same names without a word).
fn check_replaceable(
    out_dir: &Path,
    names: impl Iterator<Item = String>,
) -> Result<(), ScenarioError> {
    crate::io::check_output_path(out_dir)?;
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(crate::io::OutputError::BadPath {
            path: out_dir.to_path_buf(),
            problem: "is a file; the twin's output folder was expected".into(),
        }
        .into());
    }
    if crate::io::force() {
        return Ok(());
    }
    let index_path = out_dir.join("index.json");
    // the files a previous twin run listed (none when there is no twin index)
    let listed: Option<std::collections::BTreeSet<String>> =
        crate::io::read_regular(&index_path, 1 << 26, false)
            .ok()
            .and_then(|t| serde_json::from_slice::<serde_json::Value>(&t).ok())
            .filter(|v| v.get("scenario").is_some())
            .and_then(|v| {
                let records = v.get("records")?.as_array()?;
                Some(
                    records
                        .iter()
                        .flat_map(|r| [r.get("file"), r.get("truth")])
                        .flatten()
                        .filter_map(|f| f.as_str().map(str::to_string))
                        .collect(),
                )
            });
    let refuse = |path: PathBuf, why: String| ScenarioError::WouldReplace { path, why };
    if std::fs::symlink_metadata(&index_path).is_ok() && listed.is_none() {
        return Err(refuse(
            index_path.clone(),
            "it is not a twin's index of records".into(),
        ));
    }
    for name in names {
        let path = out_dir.join(&name);
        if std::fs::symlink_metadata(&path).is_ok()
            && !listed.as_ref().is_some_and(|l| l.contains(&name))
        {
            return Err(refuse(
                path,
                format!("{} does not list it", index_path.display()),
            ));
        }
    }
    Ok(())
}

/// [`run`] with the blasts' tube runs held to `limits` (refused up front past them);
/// `progress` hears of the blasts, the shots and the writing.
pub fn run_within(
    scenario: &Path,
    out_dir: &Path,
    limits: &crate::physics::work::Limits,
    progress: &crate::progress::ProgressRef,
) -> Result<serde_json::Value, ScenarioError> {
    let file = &scenario.display().to_string();
    let sc = read_scenario(scenario, file)?;
    check_replaceable(
        out_dir,
        sc.shot
            .iter()
            .map(|s| (&s.id, &s.layout))
            .chain(sc.quasistatic.iter().map(|q| (&q.id, &q.layout)))
            .chain(sc.bar_shot.iter().map(|b| (&b.id, &b.layout)))
            .flat_map(|(id, layout)| [format!("{id}.{layout}"), format!("{id}.truth.json")]),
    )?;
    let inst = instruments(&sc.instruments, file)?;
    let scenario_name = scenario
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    // each blast used runs once, long enough for its longest record
    let mut window: BTreeMap<&str, f64> = BTreeMap::new();
    for s in &sc.shot {
        let place = format!("{file}: [[shot]] {}", s.id);
        let d = quantity(&s.duration, 16e-3, TIME, &place, "duration")?;
        let e = window.entry(s.blast.as_str()).or_insert(0.0);
        *e = e.max(d);
    }
    progress.begin("blasts", window.len() as u64);
    let blasts: BTreeMap<&str, Blast> = window
        .par_iter()
        .map(|(name, w)| {
            let b = run_blast(name, &sc.blasts[*name], *w + 1e-3, file, limits).map(|b| (*name, b));
            progress.advance("blasts");
            b
        })
        .collect::<Result<_, ScenarioError>>()?;
    progress.end("blasts");
    // everything is made before anything is written: a bad shot leaves no partial campaign
    progress.begin(
        "shots",
        (sc.shot.len() + sc.quasistatic.len() + sc.bar_shot.len()) as u64,
    );
    let runs = shot::SpecimenRuns::default();
    let made: Vec<Made> = sc
        .shot
        .par_iter()
        .map(|s| {
            let m = make_shot(
                s,
                &blasts[s.blast.as_str()],
                &inst,
                file,
                &scenario_name,
                (limits, &runs),
            );
            progress.advance("shots");
            m
        })
        .chain(sc.quasistatic.par_iter().map(|q| {
            let m = make_quasistatic(q, file, &scenario_name);
            progress.advance("shots");
            m
        }))
        .chain(sc.bar_shot.par_iter().map(|b| {
            let m = make_bar_shot(b, file, &scenario_name, limits);
            progress.advance("shots");
            m
        }))
        .collect::<Result<_, ScenarioError>>()?;
    progress.end("shots");
    std::fs::create_dir_all(out_dir).map_err(|e| ScenarioError::Write {
        path: out_dir.to_path_buf(),
        source: e.into(),
    })?;
    let entries: Vec<serde_json::Value> = made
        .par_iter()
        .map(|m| m.write(out_dir))
        .collect::<Result<_, ScenarioError>>()?;
    let index = json!({
        "scenario": scenario_name,
        "blastlab_version": crate::VERSION,
        "records": entries,
    });
    let index_path = out_dir.join("index.json");
    let text = serde_json::to_string_pretty(&index).map_err(|e| ScenarioError::Write {
        path: index_path.clone(),
        source: e.into(),
    })? + "\n";
    crate::io::write_atomic(&index_path, &text).map_err(|e| ScenarioError::Write {
        path: index_path.clone(),
        source: e.into(),
    })?;
    Ok(index)
}

/// The scenario file, read and parsed, with its tables checked against each other: something
/// to make, each id once, each shot's blast defined.
fn read_scenario(scenario: &Path, file: &str) -> Result<Scenario, ScenarioError> {
    let text = crate::io::read_text(scenario).map_err(|source| ScenarioError::Read {
        place: file.to_string(),
        source,
    })?;
    let sc: Scenario = toml::from_str(&text).map_err(|source| ScenarioError::Toml {
        place: file.to_string(),
        source,
    })?;
    if sc.shot.is_empty() && sc.quasistatic.is_empty() && sc.bar_shot.is_empty() {
        return Err(input(
            file,
            "no [[shot]], [[quasistatic]] or [[bar_shot]] tables: nothing to make",
        ));
    }
    let mut ids = std::collections::BTreeSet::new();
    for id in sc
        .shot
        .iter()
        .map(|s| &s.id)
        .chain(sc.quasistatic.iter().map(|q| &q.id))
        .chain(sc.bar_shot.iter().map(|b| &b.id))
    {
        if !ids.insert(id) {
            return Err(input(file, format!("id {id:?} is used twice")));
        }
    }
    for s in &sc.shot {
        if !sc.blasts.contains_key(&s.blast) {
            return Err(input(
                file,
                format!(
                    "[[shot]] {}: no [blasts.{}] (known: {})",
                    s.id,
                    s.blast,
                    sc.blasts.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            ));
        }
    }
    Ok(sc)
}
