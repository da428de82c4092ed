//! Bar descriptions (`data/bars/NAME.toml`): a split-Hopkinson bar's two bars, their
//! material, section, gauge stations and bridges, which `blastlab shpb` needs to turn gauge
//! volts into strains and to carry the waves from the gauges to the specimen's faces. The
//! example bar `AL20` is built in; a lab adds its own as TOML files of the same keys in a
//! folder (`$BLASTLAB_BARS_DIR`, else `./data/bars`), or names a file by its path.
//!
//! Keys: a `[bar]` table for what both bars share and `[incident]`, `[transmitted]` for what
//! differs or overrides it: `youngs_modulus_pa`, `density_kg_m3`, `diameter_m`, `length_m`,
//! `gauge_to_specimen_m`, optional `poisson_ratio`, `gauge_factor`, `bridge` (`quarter`,
//! `half`, `full`) and `excitation_v`, and for the transmitted bar `gauge_to_free_end_m`
//! (when left out: `length_m - gauge_to_specimen_m`, the gauge's distance to the far end),
//! and optional `yield_strength_pa` (a pulse whose stress passes it is warned of).
//!
//! Bridges (linearised, as the usual processors do; the quarter bridge's own non-linearity is
//! `GF eps / 2` relative, below 0.2% for strains under 1e-3):
//! - `quarter`: one active axial gauge, `eps = 4 V / (GF V_ex)`;
//! - `half`: two axial gauges on opposite sides of the bar in opposite arms (bending
//!   cancels), `eps = 2 V / (GF V_ex)`;
//! - `full`: two axial and two transverse (Poisson) gauges, `eps = 2 V / (GF V_ex (1 + nu))`,
//!   which needs `poisson_ratio`.

use crate::physics::bar::Bar;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The built-in example bar.
pub const AL20: &str = include_str!("../../data/bars/AL20.toml");

/// One table of the file: every key optional, so `[bar]` and a side's table can be merged.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Part {
    youngs_modulus_pa: Option<f64>,
    density_kg_m3: Option<f64>,
    diameter_m: Option<f64>,
    length_m: Option<f64>,
    gauge_to_specimen_m: Option<f64>,
    poisson_ratio: Option<f64>,
    gauge_factor: Option<f64>,
    bridge: Option<Bridge>,
    excitation_v: Option<f64>,
    gauge_to_free_end_m: Option<f64>,
    yield_strength_pa: Option<f64>,
}

impl Part {
    fn over(self, base: &Part) -> Part {
        Part {
            youngs_modulus_pa: self.youngs_modulus_pa.or(base.youngs_modulus_pa),
            density_kg_m3: self.density_kg_m3.or(base.density_kg_m3),
            diameter_m: self.diameter_m.or(base.diameter_m),
            length_m: self.length_m.or(base.length_m),
            gauge_to_specimen_m: self.gauge_to_specimen_m.or(base.gauge_to_specimen_m),
            poisson_ratio: self.poisson_ratio.or(base.poisson_ratio),
            gauge_factor: self.gauge_factor.or(base.gauge_factor),
            bridge: self.bridge.or(base.bridge),
            excitation_v: self.excitation_v.or(base.excitation_v),
            gauge_to_free_end_m: self.gauge_to_free_end_m.or(base.gauge_to_free_end_m),
            yield_strength_pa: self.yield_strength_pa.or(base.yield_strength_pa),
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    description: Option<String>,
    #[serde(default)]
    bar: Part,
    #[serde(default)]
    incident: Part,
    #[serde(default)]
    transmitted: Part,
}

/// How a bar's gauges are wired (module notes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bridge {
    Quarter,
    Half,
    Full,
}

/// One bar of the pair, every key resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BarSide {
    pub bar: Bar,
    pub length_m: f64,
    pub gauge_to_specimen_m: f64,
    /// The transmitted bar's gauge to its far (free) end; the incident bar's is not needed.
    pub gauge_to_free_end_m: Option<f64>,
    pub gauge_factor: Option<f64>,
    pub bridge: Option<Bridge>,
    pub excitation_v: Option<f64>,
    /// The bar's yield strength (Pa): a pulse above it is warned of.
    pub yield_strength_pa: Option<f64>,
}

impl BarSide {
    /// Strain per volt of the bridge output, when the description says how the gauges are
    /// wired (module notes); None when it does not (the channel must then be in strain).
    pub fn strain_per_volt(&self) -> Option<f64> {
        let (gf, v, bridge) = (self.gauge_factor?, self.excitation_v?, self.bridge?);
        Some(match bridge {
            Bridge::Quarter => 4.0 / (gf * v),
            Bridge::Half => 2.0 / (gf * v),
            Bridge::Full => 2.0 / (gf * v * (1.0 + self.bar.poisson?)),
        })
    }
}

/// A split-Hopkinson bar as described in its TOML file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BarPair {
    /// The file's name without `.toml`, or `AL20`.
    pub name: String,
    pub description: Option<String>,
    pub incident: BarSide,
    pub transmitted: BarSide,
    /// Where the description was read from.
    pub source: String,
}

/// Why a bar description cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum BarError {
    #[error("{path}: cannot read: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{place}: not a bar description: {source}")]
    Parse {
        place: String,
        #[source]
        source: crate::error::Cause,
    },
    /// A key missing or out of its range: which table, which key, what it must be.
    #[error("{place}: [{side}] {problem}")]
    Invalid {
        place: String,
        side: &'static str,
        problem: String,
    },
    #[error("no bar {name:?}: not built in (known: AL20) and no {path} (write one like data/bars/AL20.toml, or give the file's path)")]
    Unknown { name: String, path: PathBuf },
    #[error("{0}")]
    BadName(String),
    #[error("{path}: the bars folder {problem}")]
    Folder {
        path: PathBuf,
        problem: &'static str,
    },
}

// every bar error is the user's description or its name
crate::error::always_bad_input!(BarError);

fn side(part: Part, base: &Part, place: &str, which: &'static str) -> Result<BarSide, BarError> {
    let p = part.over(base);
    let bad = |problem: String| BarError::Invalid {
        place: place.to_string(),
        side: which,
        problem,
    };
    let need = |v: Option<f64>, key: &str| -> Result<f64, BarError> {
        let v = v.ok_or_else(|| bad(format!("needs {key} (here or in [bar])")))?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!("{key} must be finite and positive (got {v})")))
        }
    };
    let positive = |v: Option<f64>, key: &str| -> Result<Option<f64>, BarError> {
        match v {
            None => Ok(None),
            Some(v) if v.is_finite() && v > 0.0 => Ok(Some(v)),
            Some(v) => Err(bad(format!("{key} must be finite and positive (got {v})"))),
        }
    };
    let bar = Bar {
        e_pa: need(p.youngs_modulus_pa, "youngs_modulus_pa")?,
        rho_kg_m3: need(p.density_kg_m3, "density_kg_m3")?,
        diameter_m: need(p.diameter_m, "diameter_m")?,
        poisson: p.poisson_ratio,
    };
    bar.check().map_err(|e| bad(e.to_string()))?;
    let length_m = need(p.length_m, "length_m")?;
    let gauge = need(p.gauge_to_specimen_m, "gauge_to_specimen_m")?;
    if gauge >= length_m {
        return Err(bad(format!(
            "gauge_to_specimen_m {gauge} m must be less than the bar's length_m {length_m} m"
        )));
    }
    let free_end = match which {
        "transmitted" => {
            let f =
                positive(p.gauge_to_free_end_m, "gauge_to_free_end_m")?.unwrap_or(length_m - gauge);
            if gauge + f > length_m * (1.0 + 1e-9) {
                return Err(bad(format!(
                    "gauge_to_specimen_m {gauge} m and gauge_to_free_end_m {f} m add up to more than the bar's length_m {length_m} m"
                )));
            }
            Some(f)
        }
        _ => None,
    };
    let s = BarSide {
        bar,
        length_m,
        gauge_to_specimen_m: gauge,
        gauge_to_free_end_m: free_end,
        gauge_factor: positive(p.gauge_factor, "gauge_factor")?,
        bridge: p.bridge,
        excitation_v: positive(p.excitation_v, "excitation_v")?,
        yield_strength_pa: positive(p.yield_strength_pa, "yield_strength_pa")?,
    };
    if s.bridge == Some(Bridge::Full) && bar.poisson.is_none() {
        return Err(bad(
            "a full bridge (axial and Poisson gauges) needs poisson_ratio".into(),
        ));
    }
    Ok(s)
}

impl BarPair {
    /// Parse and check a description; `name` is its name, `place` names it in errors.
    pub fn parse(text: &str, name: &str, place: &str) -> Result<BarPair, BarError> {
        let f: File = toml::from_str(text).map_err(|e| BarError::Parse {
            place: place.to_string(),
            source: e.into(),
        })?;
        Ok(BarPair {
            name: name.to_string(),
            description: f.description,
            incident: side(f.incident, &f.bar, place, "incident")?,
            transmitted: side(f.transmitted, &f.bar, place, "transmitted")?,
            source: place.to_string(),
        })
    }
}

/// The folder of bar descriptions: `$BLASTLAB_BARS_DIR`, else `data/bars`.
pub fn bars_dir() -> PathBuf {
    std::env::var_os("BLASTLAB_BARS_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("data/bars"))
}

/// A bar by name (`DIR/NAME.toml`, else the built-in `AL20`) or by the path of its file (a
/// name ending in `.toml`, or an existing file).
pub fn resolve(name_or_path: &str) -> Result<BarPair, BarError> {
    let as_path = Path::new(name_or_path);
    let path = if name_or_path.ends_with(".toml") || as_path.is_file() {
        as_path.to_path_buf()
    } else {
        crate::names::check("the bar's name", name_or_path)
            .map_err(|e| BarError::BadName(e.to_string()))?;
        let folder = bars_dir();
        if std::env::var_os("BLASTLAB_BARS_DIR").is_some() && !folder.is_dir() {
            return Err(BarError::Folder {
                path: folder,
                problem: "($BLASTLAB_BARS_DIR) is not a folder",
            });
        }
        let p = folder.join(format!("{name_or_path}.toml"));
        if !p.exists() {
            if name_or_path == "AL20" {
                return BarPair::parse(AL20, "AL20", "built-in bar AL20 (data/bars/AL20.toml)");
            }
            return Err(BarError::Unknown {
                name: name_or_path.to_string(),
                path: p,
            });
        }
        p
    };
    // the file's kind is asked before it is opened: a FIFO would block the read forever
    if std::fs::metadata(&path).is_ok_and(|m| !m.is_file()) {
        return Err(BarError::Read {
            source: std::io::Error::other(
                "not a regular file (a folder, a FIFO or a device): a bar description is a TOML file",
            ),
            path,
        });
    }
    let text = crate::io::read_text(&path).map_err(|source| BarError::Read {
        path: path.clone(),
        source,
    })?;
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    BarPair::parse(&text, &name, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_bar_and_its_checks() {
        let b = resolve("AL20").unwrap();
        assert_eq!(b.incident.bar, b.transmitted.bar);
        assert!((b.incident.bar.wave_speed() - (71.7e9f64 / 2810.0).sqrt()).abs() < 1e-9);
        assert_eq!(b.transmitted.gauge_to_free_end_m, Some(1.0));
        // a half bridge of GF 2.1 at 10 V: 2 / 21 strain per volt
        assert!((b.incident.strain_per_volt().unwrap() - 2.0 / 21.0).abs() < 1e-15);
        let broken = |from: &str, to: &str| {
            let text = AL20.replace(from, to);
            assert_ne!(text, AL20, "{from}");
            BarPair::parse(&text, "x", "x.toml")
                .unwrap_err()
                .to_string()
        };
        let e = broken("gauge_to_specimen_m = 1.0", "gauge_to_specimen_m = 2.5");
        assert!(e.contains("[incident]") && e.contains("length_m 2"), "{e}");
        let e = broken("diameter_m = 0.020", "");
        assert!(e.contains("needs diameter_m"), "{e}");
        let e = broken("bridge = \"half\"", "bridge = \"fourth\"");
        assert!(e.contains("not a bar description"), "{e}");
        let text = AL20
            .replace("bridge = \"half\"", "bridge = \"full\"")
            .replace("poisson_ratio = 0.33\n", "");
        let e = BarPair::parse(&text, "x", "x.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs poisson_ratio"), "{e}");
        let e = broken("bridge = \"half\"", "bridge = \"full\"\npoisson = 0.3");
        assert!(e.contains("unknown field"), "{e}");
        let e = broken("gauge_to_free_end_m = 1.0", "gauge_to_free_end_m = 1.2");
        assert!(e.contains("add up to more"), "{e}");
        // a side's key overrides the shared one
        let text = AL20.replace("[transmitted]\n", "[transmitted]\ndiameter_m = 0.016\n");
        let p = BarPair::parse(&text, "x", "x.toml").unwrap();
        assert_eq!(p.transmitted.bar.diameter_m, 0.016);
        assert_eq!(p.incident.bar.diameter_m, 0.020);
        assert!(matches!(
            resolve("no-such-bar"),
            Err(BarError::Unknown { .. })
        ));
        assert!(matches!(resolve("../x"), Err(BarError::BadName(_))));
    }
}
