//! The design stage (seed Ch. 6): a foam cladding sized for a list of threats, the foam and
//! the structure given as quantities with units (`sigma0 = "3.27MPa"`, `k = "2.5e7"`). The
//! same parsing serves `blastlab design --foam k=v,... --structure k=v,...`.

use crate::physics::blast::BlastError;
use crate::physics::design::{assess, Assessment, Structure};
use crate::physics::rppl::{Rppl, RpplError};
use crate::units::{
    parse_quantity, Dim, UnitError, DENSITY, DIMENSIONLESS, IMPULSE, LENGTH, MASS_PER_AREA,
    PRESSURE,
};
use serde::Deserialize;
use std::collections::BTreeMap;

/// Stiffness per unit area: N/m per m2 = Pa/m.
pub const STIFFNESS: Dim = Dim {
    mass: 1,
    length: -2,
    time: -2,
    temperature: 0,
};

/// The keys of a foam and their dimensions.
pub const FOAM_KEYS: [(&str, Dim); 3] = [
    ("sigma0", PRESSURE),
    ("eps_d", DIMENSIONLESS),
    ("rho", DENSITY),
];

/// The keys of a structure and their dimensions (`sigma_as` optional).
pub const STRUCTURE_KEYS: [(&str, Dim); 4] = [
    ("k", STIFFNESS),
    ("m", MASS_PER_AREA),
    ("yc", LENGTH),
    ("sigma_as", PRESSURE),
];

/// What is wrong with a design's foam, structure or threats (all of it bad input: the
/// user's pipeline file or flags). The CLI prefixes the flag, the pipeline the file.
#[derive(Debug, thiserror::Error)]
pub enum DesignInputError {
    #[error("{what}: unknown key {key:?}; expected {expected}")]
    UnknownKey {
        what: String,
        key: String,
        expected: String,
    },
    #[error("{what}.{key}: {source}")]
    Quantity {
        what: String,
        key: String,
        #[source]
        source: UnitError,
    },
    #[error("{what}: {key} is required and must be positive")]
    Required {
        what: &'static str,
        key: &'static str,
    },
    #[error("foam: {0}")]
    Foam(#[source] RpplError),
    #[error("{0}")]
    Threat(#[from] BlastError),
    #[error("{0}")]
    Unit(#[from] UnitError),
    #[error("{text}: expected P0:I0, e.g. 6MPa:3.3kPa.s, or threat:CHARGE@STANDOFF, e.g. threat:100kg@20m")]
    NotAThreat { text: String },
    #[error("{text}: peak and impulse must be positive")]
    NotPositive { text: String },
    #[error("design.k_sigma: expected a positive number")]
    KSigma,
    #[error("design.blasts: give at least one P0:I0")]
    NoBlasts,
    #[error("design.blasts: {0}")]
    Blasts(#[source] Box<DesignInputError>),
}

impl crate::error::Blame for DesignInputError {
    /// Always: every variant is about what the user gave.
    fn is_bad_input(&self) -> bool {
        true
    }
}

/// `[design]` of a pipeline file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignStage {
    pub foam: BTreeMap<String, toml::Value>,
    pub structure: BTreeMap<String, toml::Value>,
    /// k_sigma of Eq 6.1.
    #[serde(default = "one")]
    pub k_sigma: f64,
    /// Threats as `P0:I0`, e.g. `"6MPa:3.3kPa.s"`.
    pub blasts: Vec<String>,
}

fn one() -> f64 {
    1.0
}

/// The quantities of `values` (key, text) against the allowed `keys`: unknown keys refused,
/// each value parsed with its dimension.
pub fn quantities(
    what: &str,
    values: &[(String, String)],
    keys: &[(&str, Dim)],
) -> Result<Vec<(String, f64)>, DesignInputError> {
    values
        .iter()
        .map(|(k, v)| {
            let (_, dim) = keys.iter().find(|(name, _)| name == k).ok_or_else(|| {
                DesignInputError::UnknownKey {
                    what: what.to_string(),
                    key: k.clone(),
                    expected: keys.iter().map(|x| x.0).collect::<Vec<_>>().join(", "),
                }
            })?;
            let x = parse_quantity(v, *dim).map_err(|source| DesignInputError::Quantity {
                what: what.to_string(),
                key: k.clone(),
                source,
            })?;
            Ok((k.clone(), x))
        })
        .collect()
}

fn positive(
    v: &[(String, f64)],
    key: &'static str,
    what: &'static str,
) -> Result<f64, DesignInputError> {
    v.iter()
        .find(|(k, _)| k == key)
        .map(|x| x.1)
        .filter(|x| x.is_finite() && *x > 0.0)
        .ok_or(DesignInputError::Required { what, key })
}

/// The foam of Eq 6.1's design from its quantities.
pub fn foam_from(values: &[(String, String)]) -> Result<Rppl, DesignInputError> {
    let f = quantities("foam", values, &FOAM_KEYS)?;
    let foam = Rppl {
        sigma0: positive(&f, "sigma0", "foam")?,
        eps_d: positive(&f, "eps_d", "foam")?,
        rho: positive(&f, "rho", "foam")?,
    };
    foam.check().map_err(DesignInputError::Foam)?;
    Ok(foam)
}

/// The structure's SDOF model from its quantities.
pub fn structure_from(values: &[(String, String)]) -> Result<Structure, DesignInputError> {
    let s = quantities("structure", values, &STRUCTURE_KEYS)?;
    Ok(Structure {
        k: positive(&s, "k", "structure")?,
        m: positive(&s, "m", "structure")?,
        yc: positive(&s, "yc", "structure")?,
        sigma_as: s.iter().find(|x| x.0 == "sigma_as").map(|x| x.1),
    })
}

/// A threat's blast as the design takes it: the normally reflected peak and impulse.
pub fn reflected(t: &crate::physics::blast::Threat) -> Result<(f64, f64), DesignInputError> {
    let b = t.parameters()?;
    Ok((b.reflected_overpressure_pa, b.reflected_impulse_pa_s))
}

/// A threat `P0:I0`, or `threat:CHARGE@STANDOFF[:BURST]` (its normally reflected peak and
/// impulse, `physics::blast`).
pub fn threat(text: &str) -> Result<(f64, f64), DesignInputError> {
    if let Some(spec) = text.strip_prefix("threat:") {
        let t = crate::physics::blast::Threat::parse_spec(spec)?;
        return reflected(&t);
    }
    let (p, i) = text
        .split_once(':')
        .ok_or_else(|| DesignInputError::NotAThreat {
            text: text.to_string(),
        })?;
    let p0 = parse_quantity(p, PRESSURE)?;
    let i0 = parse_quantity(i, IMPULSE)?;
    if !(p0 > 0.0 && i0 > 0.0 && p0.is_finite() && i0.is_finite()) {
        return Err(DesignInputError::NotPositive {
            text: text.to_string(),
        });
    }
    Ok((p0, i0))
}

/// The design of a cladding for every threat.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Design {
    pub foam: Rppl,
    pub structure: Structure,
    pub k_sigma: f64,
    pub threats: Vec<(f64, f64)>,
    pub blasts: Vec<Assessment>,
    /// The longest L_cr over the threats: the foam length the cladding needs.
    pub required_length_m: f64,
}

/// Assess every threat (Eqs 6.1-6.20).
pub fn design(foam: Rppl, structure: Structure, k_sigma: f64, threats: &[(f64, f64)]) -> Design {
    let blasts: Vec<Assessment> = threats
        .iter()
        .map(|&(p0, i0)| assess(&foam, &structure, k_sigma, p0, i0))
        .collect();
    let required_length_m = blasts.iter().map(|r| r.l_cr_m).fold(0.0, f64::max);
    Design {
        foam,
        structure,
        k_sigma,
        threats: threats.to_vec(),
        blasts,
        required_length_m,
    }
}

fn texts(m: &BTreeMap<String, toml::Value>) -> Vec<(String, String)> {
    m.iter()
        .map(|(k, v)| {
            let text = match v {
                toml::Value::String(s) => s.clone(),
                other => other.to_string(),
            };
            (k.clone(), text)
        })
        .collect()
}

impl DesignStage {
    /// The design this stage asks for, or what is wrong with it.
    pub fn run(&self) -> Result<Design, DesignInputError> {
        let foam = foam_from(&texts(&self.foam))?;
        let structure = structure_from(&texts(&self.structure))?;
        if !(self.k_sigma.is_finite() && self.k_sigma > 0.0) {
            return Err(DesignInputError::KSigma);
        }
        if self.blasts.is_empty() {
            return Err(DesignInputError::NoBlasts);
        }
        let threats = self
            .blasts
            .iter()
            .map(|b| threat(b).map_err(|e| DesignInputError::Blasts(Box::new(e))))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(design(foam, structure, self.k_sigma, &threats))
    }
}
