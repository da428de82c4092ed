//! Rod descriptions (`data/rods/ROD.toml`): the instrumented short rod's geometry, material
//! and gauge station, which a reduction needs for the models' distal boundary (the rod's
//! impedance `rho c`) and for the ring period its geometry implies (Sec 5.3.2). The seed's
//! rod `R1` is built in; a lab adds its own rods as TOML files of the same keys in a folder
//! (`--rods-dir`, else `$BLASTLAB_RODS_DIR`, else `./data/rods`), looked up by `rod_id`.

use crate::physics::rod::{Rod, Segment};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The built-in rod R1 (the seed's).
pub const R1: &str = include_str!("../../data/rods/R1.toml");

/// A rod as described in its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodDescription {
    pub rod_id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    pub e_pa: f64,
    pub rho_kg_m3: f64,
    /// Distance of the gauge station from the loaded face (m).
    pub gauge_x_m: f64,
    /// Damping ratio of the fundamental (only the twin uses it).
    #[serde(default = "default_damping")]
    pub damping_ratio: f64,
    /// How far each gauge's sensitivity may have moved since the rod's calibration shots
    /// (relative standard uncertainty; a record's `channel.SGk.sensitivity_u_rel` wins):
    /// a source of the transmitted figures' uncertainty ([`crate::reduce::uncertainty`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gauge_sensitivity_u_rel: Option<f64>,
    /// Sections of constant diameter, loaded face first.
    pub segments: Vec<SegmentSpec>,
    /// Where the description was read from (not in the file).
    #[serde(skip)]
    pub source: String,
}

fn default_damping() -> f64 {
    0.015
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    pub length_m: f64,
    pub diameter_m: f64,
}

/// Why a rod description cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum RodError {
    #[error("{path}: cannot read: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Not TOML of a rod (the cause: the parser's error).
    #[error("{place}: not a rod description: {source}")]
    Parse {
        place: String,
        #[source]
        source: crate::error::Cause,
    },
    /// A rod whose figures are refused (the cause: the rod's own check), or whose id is not
    /// its file's name.
    #[error("{place}: {source}")]
    Invalid {
        place: String,
        #[source]
        source: crate::error::Cause,
    },
    #[error(
        "no rod {rod:?}: not built in (known: R1) and no {path} (write one like data/rods/R1.toml)"
    )]
    Unknown { rod: String, path: PathBuf },
    /// The rod id breaks the rule of names that become paths (the message says how).
    #[error("{0}")]
    BadId(String),
    /// A rods folder given (`--rods-dir`, `$BLASTLAB_RODS_DIR`) that is not a folder: the
    /// built-in R1 is not silently used instead of the lab's own rods.
    #[error("{path}: the rods folder {problem}")]
    Folder {
        path: PathBuf,
        problem: &'static str,
    },
    /// `DIR/ROD.toml` exists but is no regular file (a folder, a FIFO, a device): not read.
    #[error("{path}: is not a regular file (a folder, a FIFO or a device): a rod description is a TOML file")]
    NotAFile { path: PathBuf },
}

impl crate::error::Blame for RodError {
    /// Every rod error is the user's input.
    fn is_bad_input(&self) -> bool {
        true
    }
}

impl RodDescription {
    /// The rod for the physics (the twin's wave model, the impedance for the models).
    pub fn rod(&self) -> Rod {
        Rod {
            segments: self
                .segments
                .iter()
                .map(|s| Segment {
                    length_m: s.length_m,
                    diameter_m: s.diameter_m,
                })
                .collect(),
            e_pa: self.e_pa,
            rho_kg_m3: self.rho_kg_m3,
            damping_ratio: self.damping_ratio,
            gauge_x_m: self.gauge_x_m,
        }
    }

    /// Parse and check a description; `place` names it in errors.
    pub fn parse(text: &str, place: &str) -> Result<RodDescription, RodError> {
        let mut d: RodDescription = toml::from_str(text).map_err(|e| RodError::Parse {
            place: place.to_string(),
            source: e.into(),
        })?;
        d.rod().check().map_err(|e| RodError::Invalid {
            place: place.to_string(),
            source: e.into(),
        })?;
        if let Some(u) = d.gauge_sensitivity_u_rel {
            if !(u.is_finite() && (0.0..=0.5).contains(&u)) {
                return Err(RodError::Invalid {
                    place: format!("{place}: gauge_sensitivity_u_rel"),
                    source: format!("{u}: expected a relative standard uncertainty from 0 to 0.5")
                        .into(),
                });
            }
        }
        d.source = place.to_string();
        Ok(d)
    }
}

/// A rod id names a file and a folder: the rule of [`crate::names`].
pub fn is_rod_id(rod: &str) -> bool {
    crate::names::is_ok(rod)
}

fn check_id(rod: &str) -> Result<(), RodError> {
    crate::names::check("the rod id", rod).map_err(|e| RodError::BadId(e.to_string()))
}

/// The folder of rod descriptions: `dir`, else `$BLASTLAB_RODS_DIR`, else `data/rods`.
pub fn rods_dir(dir: Option<&Path>) -> PathBuf {
    match dir {
        Some(d) => d.to_path_buf(),
        None => std::env::var_os("BLASTLAB_RODS_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("data/rods")),
    }
}

/// The description of `rod_id`: `DIR/ROD.toml` when it exists, else the built-in one.
pub fn resolve(rod_id: &str, dir: Option<&Path>) -> Result<RodDescription, RodError> {
    check_id(rod_id)?;
    let folder = rods_dir(dir);
    // a folder the user named must be there; only the default may be absent (R1 built in)
    if dir.is_some() || std::env::var_os("BLASTLAB_RODS_DIR").is_some() {
        match std::fs::metadata(&folder) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return Err(RodError::Folder {
                    path: folder,
                    problem: "is not a folder",
                })
            }
            Err(_) => {
                return Err(RodError::Folder {
                    path: folder,
                    problem: "does not exist",
                })
            }
        }
    }
    let path = folder.join(format!("{rod_id}.toml"));
    // the file's kind is asked before it is opened: a FIFO would block the read forever
    if std::fs::metadata(&path).is_ok_and(|m| !m.is_file()) {
        return Err(RodError::NotAFile { path });
    }
    if path.is_file() {
        let text = std::fs::read_to_string(&path).map_err(|source| RodError::Read {
            path: path.clone(),
            source,
        })?;
        let d = RodDescription::parse(&text, &path.display().to_string())?;
        if d.rod_id != rod_id {
            return Err(RodError::Invalid {
                place: path.display().to_string(),
                source: format!(
                    "rod_id {:?} differs from the file's name {rod_id:?}",
                    d.rod_id
                )
                .into(),
            });
        }
        return Ok(d);
    }
    if rod_id == "R1" {
        return RodDescription::parse(R1, "built-in rod R1 (data/rods/R1.toml)");
    }
    Err(RodError::Unknown {
        rod: rod_id.to_string(),
        path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in R1 is the twin's seed rod, and its fundamental is the 64.2 us of
    /// Sec 5.3.2's 1-D model.
    #[test]
    fn r1_is_the_seed_rod() {
        let d = resolve("R1", None).unwrap();
        assert_eq!(d.rod(), Rod::seed());
        assert!((d.rod().ring_period_s() * 1e6 - 64.2).abs() < 0.1);
        let empty = tempfile::tempdir().unwrap();
        assert!(matches!(
            resolve("R9", Some(empty.path())),
            Err(RodError::Unknown { .. })
        ));
        assert_eq!(
            resolve("R1", Some(empty.path())).unwrap().rod(),
            Rod::seed()
        );
        // a folder named that is not there, or not a folder, is said, not replaced by R1
        assert!(matches!(
            resolve("R1", Some(Path::new("/nonexistent"))),
            Err(RodError::Folder {
                problem: "does not exist",
                ..
            })
        ));
        let file = empty.path().join("f");
        std::fs::write(&file, "").unwrap();
        assert!(matches!(
            resolve("R1", Some(&file)),
            Err(RodError::Folder {
                problem: "is not a folder",
                ..
            })
        ));
        std::fs::create_dir(empty.path().join("R1.toml")).unwrap();
        assert!(matches!(
            resolve("R1", Some(empty.path())),
            Err(RodError::NotAFile { .. })
        ));
        assert!(matches!(resolve("../x", None), Err(RodError::BadId(_))));
        let bad = R1.replace("gauge_x_m = 0.03425", "gauge_x_m = 0.5");
        assert!(matches!(
            RodDescription::parse(&bad, "x"),
            Err(RodError::Invalid { .. })
        ));
    }
}
