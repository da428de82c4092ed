//! The study file (`STUDY.toml`): the threats, the foams, the lengths, the substrate and the
//! model, read and checked, every quantity with its unit.
//!
//! ```toml
//! [study]
//! model = "rppl"          # or "fv": the finite volumes on a rigid substrate
//! lengths = ["100mm", "200mm", "400mm"]
//! k_sigma = 1.0           # Eq 6.1
//! cells = 100             # the finite volumes' cells (the seed's, Sec 5.4)
//! seed = 52
//! max_draws = 1024        # the ensemble's largest size
//! max_cell_updates = 2e11 # the finite volumes' work, refused up front past it
//!
//! [threats]
//! charges = ["10kg", "100kg-C4"]   # every charge at every standoff
//! standoffs = "5m..40m:4"          # 4 standoffs, log-spaced, ends included; or a list
//! burst = "surface"                # or "free-air"
//! loads = ["6MPa:3.3kPa.s"]        # blasts given as peak:impulse (triangular, as `design`)
//!
//! [[foams]]
//! material = "cement-384"          # a library name or a material TOML file (its scatter with it)
//!
//! [substrate]                      # the structure's SDOF (Eqs 6.10-6.20), optional
//! k = "2.5e7"
//! m = "100kg/m2"
//! yc = "10mm"
//! ```

use super::StudyError;
use crate::lab::materials::resolve;
use crate::physics::blast::{Burst, Threat};
use crate::physics::design::Structure;
use crate::physics::load::Load;
use crate::physics::material::Material;
use crate::units::{parse_quantity, LENGTH};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    study: StudySection,
    threats: ThreatSection,
    foams: Vec<FoamSection>,
    substrate: Option<BTreeMap<String, toml::Value>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudySection {
    #[serde(default = "default_model")]
    model: String,
    #[serde(default)]
    lengths: Vec<String>,
    #[serde(default = "default_k_sigma")]
    k_sigma: f64,
    #[serde(default = "default_cells")]
    cells: usize,
    #[serde(default = "default_seed")]
    seed: u64,
    #[serde(default = "default_max_draws")]
    max_draws: usize,
    #[serde(default = "default_max_cell_updates")]
    max_cell_updates: f64,
}

fn default_model() -> String {
    "rppl".into()
}
fn default_k_sigma() -> f64 {
    1.0
}
fn default_cells() -> usize {
    crate::compare::SEED_CELLS
}
fn default_seed() -> u64 {
    52
}
fn default_max_draws() -> usize {
    1024
}
fn default_max_cell_updates() -> f64 {
    super::MAX_CELL_UPDATES
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ThreatSection {
    #[serde(default)]
    charges: Vec<String>,
    standoffs: Option<toml::Value>,
    burst: Option<String>,
    #[serde(default)]
    loads: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FoamSection {
    material: String,
}

/// Which model answers the study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The RPPL (Eqs 3.8-3.14): L_cr of the reflected pulse in closed form or by quadrature.
    Rppl,
    /// The finite volumes (Ch. 4) on a rigid substrate: L_cr by bisection on length.
    Fv,
}

/// One threat: its name and the load at the cladding's face.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Case {
    pub name: String,
    pub peak_pa: f64,
    pub impulse_pa_s: f64,
    #[serde(skip)]
    pub load: Load,
}

/// A study, read and checked.
#[derive(Debug, Clone)]
pub struct Study {
    pub file: PathBuf,
    pub model: Model,
    pub lengths_m: Vec<f64>,
    pub k_sigma: f64,
    pub cells: usize,
    pub seed: u64,
    pub max_draws: usize,
    /// The most finite-volume cell updates the study may take (refused up front past it).
    pub max_cell_updates: f64,
    pub threats: Vec<Case>,
    pub foams: Vec<Material>,
    pub substrate: Option<Structure>,
}

/// The most threats and foams a study takes (each foam's ensemble answers every threat).
pub const MAX_THREATS: usize = 200;
pub const MAX_FOAMS: usize = 20;

/// `A..B:N` (N values log-spaced from A to B, ends included) or a list of quantities.
fn standoffs(v: &toml::Value, file: &Path) -> Result<Vec<f64>, StudyError> {
    let bad = |problem: String| StudyError::Input {
        file: file.to_path_buf(),
        place: "threats.standoffs".into(),
        problem,
    };
    let q = |t: &str| parse_quantity(t.trim(), LENGTH).map_err(|e| bad(e.to_string()));
    match v {
        toml::Value::String(s) => {
            let (range, n) = s
                .rsplit_once(':')
                .ok_or_else(|| bad(format!("{s:?}: expected A..B:N, e.g. 5m..40m:4")))?;
            let (a, b) = range
                .split_once("..")
                .ok_or_else(|| bad(format!("{s:?}: expected A..B:N, e.g. 5m..40m:4")))?;
            let n: usize = n
                .trim()
                .parse()
                .ok()
                .filter(|n| (1..=MAX_THREATS).contains(n))
                .ok_or_else(|| bad(format!("{s:?}: N must be 1 to {MAX_THREATS}")))?;
            let (a, b) = (q(a)?, q(b)?);
            if !(a > 0.0 && b >= a) {
                return Err(bad(format!("{s:?}: expected 0 < A <= B")));
            }
            Ok((0..n)
                .map(|k| {
                    if n == 1 {
                        a
                    } else {
                        a * (b / a).powf(k as f64 / (n - 1) as f64)
                    }
                })
                .collect())
        }
        toml::Value::Array(items) => items
            .iter()
            .map(|i| match i {
                toml::Value::String(s) => q(s),
                other => Err(bad(format!("{other}: expected a length with its unit"))),
            })
            .collect(),
        other => Err(bad(format!(
            "{other}: expected \"A..B:N\" or a list of lengths"
        ))),
    }
}

fn threats(t: &ThreatSection, file: &Path) -> Result<Vec<Case>, StudyError> {
    let bad = |place: String, problem: String| StudyError::Input {
        file: file.to_path_buf(),
        place,
        problem,
    };
    let burst = match &t.burst {
        None => Burst::Surface,
        Some(b) => Burst::parse(b).ok_or_else(|| {
            bad(
                "threats.burst".into(),
                format!("{b:?}: expected surface or free-air"),
            )
        })?,
    };
    let mut out = Vec::new();
    let standoffs = match &t.standoffs {
        Some(v) => standoffs(v, file)?,
        None if t.charges.is_empty() => Vec::new(),
        None => {
            return Err(bad(
                "threats.standoffs".into(),
                "the charges need their standoffs".into(),
            ))
        }
    };
    for (k, charge) in t.charges.iter().enumerate() {
        for r in &standoffs {
            // the standoff to 3 significant digits: a threat named as a person writes it
            let r: f64 = format!("{r:.2e}").parse().unwrap_or(*r);
            let spec = format!("{charge}@{r}m");
            let threat = Threat::parse(&spec, burst)
                .map_err(|e| bad(format!("threats.charges[{k}]"), e.to_string()))?;
            let pulse = threat
                .reflected_pulse()
                .map_err(|e| bad(format!("threats.charges[{k}]"), e.to_string()))?;
            out.push(Case {
                name: threat.spec(),
                peak_pa: pulse.peak_pa,
                impulse_pa_s: pulse.impulse_pa_s,
                load: pulse.load(),
            });
        }
    }
    for (k, text) in t.loads.iter().enumerate() {
        let (p0, i0) = crate::pipeline::design::threat(text)
            .map_err(|e| bad(format!("threats.loads[{k}]"), e.to_string()))?;
        out.push(Case {
            name: text.clone(),
            peak_pa: p0,
            impulse_pa_s: i0,
            // triangular, as the design method takes a blast (Sec 6.2: T0 = 2 i0 / P0)
            load: Load::Triangle {
                p0,
                t0: 2.0 * i0 / p0,
            },
        });
    }
    if out.is_empty() {
        return Err(bad(
            "threats".into(),
            "no threat: give charges with standoffs, or loads".into(),
        ));
    }
    if out.len() > MAX_THREATS {
        return Err(bad(
            "threats".into(),
            format!("{} threats; at most {MAX_THREATS}", out.len()),
        ));
    }
    Ok(out)
}

/// Read and check the study file `path`.
pub fn read(path: &Path) -> Result<Study, StudyError> {
    let text = crate::io::read_text(path).map_err(|e| StudyError::Read {
        file: path.to_path_buf(),
        source: e,
    })?;
    let f: File = toml::from_str(&text).map_err(|e| StudyError::Input {
        file: path.to_path_buf(),
        place: "the file".into(),
        problem: e.to_string(),
    })?;
    let bad = |place: &str, problem: String| StudyError::Input {
        file: path.to_path_buf(),
        place: place.into(),
        problem,
    };
    let model = match f.study.model.as_str() {
        "rppl" => Model::Rppl,
        "fv" => Model::Fv,
        other => {
            return Err(bad(
                "study.model",
                format!("{other:?}: expected rppl or fv"),
            ))
        }
    };
    let lengths_m = f
        .study
        .lengths
        .iter()
        .enumerate()
        .map(|(k, l)| {
            parse_quantity(l, LENGTH)
                .ok()
                .filter(|v| *v > 0.0 && v.is_finite())
                .ok_or_else(|| {
                    bad(
                        &format!("study.lengths[{k}]"),
                        format!("{l:?}: expected a positive length with its unit, e.g. 200mm"),
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if !(f.study.k_sigma.is_finite() && f.study.k_sigma > 0.0) {
        return Err(bad("study.k_sigma", "expected a positive number".into()));
    }
    if !(crate::compare::AUTO_START..=crate::campaign::groups::LCR_MAX_CELLS)
        .contains(&f.study.cells)
    {
        return Err(bad(
            "study.cells",
            format!(
                "{}: expected {} to {}",
                f.study.cells,
                crate::compare::AUTO_START,
                crate::campaign::groups::LCR_MAX_CELLS
            ),
        ));
    }
    if !(16..=crate::physics::ensemble::Settings::default().max_draws).contains(&f.study.max_draws)
    {
        return Err(bad(
            "study.max_draws",
            format!(
                "{}: expected 16 to {}",
                f.study.max_draws,
                crate::physics::ensemble::Settings::default().max_draws
            ),
        ));
    }
    if !(f.study.max_cell_updates.is_finite() && f.study.max_cell_updates > 0.0) {
        return Err(bad(
            "study.max_cell_updates",
            "expected a positive number".into(),
        ));
    }
    let threats = threats(&f.threats, path)?;
    if f.foams.is_empty() || f.foams.len() > MAX_FOAMS {
        return Err(bad(
            "foams",
            format!("{} foams: expected 1 to {MAX_FOAMS}", f.foams.len()),
        ));
    }
    let base = path.parent().unwrap_or(Path::new("."));
    let foams = f
        .foams
        .iter()
        .enumerate()
        .map(|(k, s)| {
            // a material file is relative to the study file
            // (a file beside the study, not one beside wherever the command runs)
            let name = if s.material.ends_with(".toml") || base.join(&s.material).is_file() {
                base.join(&s.material).to_string_lossy().into_owned()
            } else {
                s.material.clone()
            };
            let m =
                resolve(&name).map_err(|e| bad(&format!("foams[{k}].material"), e.to_string()))?;
            if model == Model::Fv && m.envelope.is_none() {
                return Err(bad(
                    &format!("foams[{k}].material"),
                    format!(
                        "{}: the finite volumes need its load envelope (Eq 4.1)",
                        m.name
                    ),
                ));
            }
            Ok(m)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let substrate = match &f.substrate {
        None => None,
        Some(table) => {
            let values: Vec<(String, String)> = table
                .iter()
                .map(|(k, v)| {
                    let text = match v {
                        toml::Value::String(s) => s.clone(),
                        other => other.to_string(),
                    };
                    (k.clone(), text)
                })
                .collect();
            Some(
                crate::pipeline::design::structure_from(&values)
                    .map_err(|e| bad("substrate", e.to_string()))?,
            )
        }
    };
    Ok(Study {
        file: path.to_path_buf(),
        model,
        lengths_m,
        k_sigma: f.study.k_sigma,
        cells: f.study.cells,
        seed: f.study.seed,
        max_draws: f.study.max_draws,
        max_cell_updates: f.study.max_cell_updates,
        threats,
        foams,
        substrate,
    })
}
