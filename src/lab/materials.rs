//! The material library (`pipelines/materials.toml`, built into the binary) and materials
//! given as TOML files (one table of the same keys at the top level).

use crate::physics::material::{
    ashby_gibson_eps_d, cement_paste_density, DensificationSource, Envelope, Material, Spread,
    Tension,
};
use crate::physics::rppl::Rppl;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The library as shipped.
pub const LIBRARY: &str = include_str!("../../pipelines/materials.toml");

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Entry {
    #[allow(dead_code)]
    description: Option<String>,
    rho_kg_m3: f64,
    envelope: Option<Envelope>,
    sigma0_pa: Option<f64>,
    eps_d: Option<f64>,
    solid_density_kg_m3: Option<f64>,
    water_cement: Option<f64>,
    cement_specific_gravity: Option<f64>,
    tensile_strength_pa: Option<f64>,
    crushed_strain: Option<f64>,
    bond_pa: Option<f64>,
    /// The strain rate the envelope was measured at (1/s): what `blastlab shpb` writes with
    /// the law it fitted; for the reader, not used by the models.
    #[allow(dead_code)]
    strain_rate_per_s: Option<f64>,
    /// The parameters' relative standard uncertainties ([`Spread`]).
    uncertainty: Option<Spread>,
}

/// Why a material cannot be had.
#[derive(Debug, thiserror::Error)]
pub enum MaterialError {
    #[error("no material {0:?} in the library (known: {1}); or give a TOML file")]
    Unknown(String, String),
    #[error("{0}: cannot read: {1}")]
    Read(String, std::io::Error),
    #[error("{0}: not a material: {1}")]
    Parse(String, String),
    #[error("material {0}: {1}")]
    Incomplete(String, String),
}

// a name not in the library, or a file the user named that cannot be read or is no material
crate::error::always_bad_input!(MaterialError);

fn build(name: &str, e: Entry) -> Result<Material, MaterialError> {
    let bad = |m: &str| MaterialError::Incomplete(name.to_string(), m.to_string());
    if e.rho_kg_m3.is_nan() || e.rho_kg_m3 <= 0.0 {
        return Err(bad("rho_kg_m3 must be positive"));
    }
    let sigma0 = match (e.sigma0_pa, e.envelope) {
        (Some(s), _) => s,
        (None, Some(env)) => env.sigma_p0(),
        (None, None) => return Err(bad("needs sigma0_pa or an envelope")),
    };
    let (eps_d, source) =
        match (
            e.eps_d,
            e.solid_density_kg_m3,
            e.water_cement,
            e.cement_specific_gravity,
        ) {
            (Some(d), ..) => (d, DensificationSource::Given),
            (None, Some(rs), ..) => (
                ashby_gibson_eps_d(e.rho_kg_m3, rs),
                DensificationSource::AshbyGibson {
                    solid_density_kg_m3: rs,
                },
            ),
            (None, None, Some(wc), Some(g)) => {
                let rs = cement_paste_density(wc, g);
                (
                    ashby_gibson_eps_d(e.rho_kg_m3, rs),
                    DensificationSource::AshbyGibson {
                        solid_density_kg_m3: rs,
                    },
                )
            }
            _ => return Err(bad(
                "needs eps_d, solid_density_kg_m3, or water_cement with cement_specific_gravity",
            )),
        };
    let rppl = Rppl {
        rho: e.rho_kg_m3,
        sigma0,
        eps_d,
    };
    rppl.check().map_err(|err| bad(&err.to_string()))?;
    if let Some(env) = e.envelope {
        let ok = env.e_pa > 0.0
            && env.a > 0.0
            && env.alpha > 0.0
            && env.eps_p0 > 0.0
            && env.eps_p0 < 1.0;
        if !ok {
            return Err(bad("envelope needs e_pa, a, alpha > 0 and 0 < eps_p0 < 1"));
        }
    }
    let tension = match (e.tensile_strength_pa, e.crushed_strain, e.bond_pa) {
        (None, None, None) => Tension::UNLIMITED,
        (None, ..) => {
            return Err(bad(
                "crushed_strain and bond_pa need tensile_strength_pa (the foam's own)",
            ))
        }
        (Some(s), c, b) => Tension {
            strength_pa: s,
            crushed_strain: c.unwrap_or(f64::INFINITY),
            bond_pa: b,
        },
    };
    tension.check().map_err(|err| bad(&err.to_string()))?;
    let spread = e.uncertainty.unwrap_or_default();
    spread.check(e.envelope.is_some()).map_err(|m| bad(&m))?;
    if spread.sigma0_pa.is_some() && e.sigma0_pa.is_none() {
        return Err(bad(
            "uncertainty.sigma0_pa needs sigma0_pa; an envelope's sigma_p0 follows its e_pa and eps_p0",
        ));
    }
    Ok(Material {
        spread,
        sigma0_from_envelope: e.sigma0_pa.is_none(),
        name: name.to_string(),
        rho_kg_m3: e.rho_kg_m3,
        envelope: e.envelope,
        rppl,
        eps_d_source: source,
        tension,
    })
}

/// Every material of the shipped library.
pub fn library() -> Result<BTreeMap<String, Material>, MaterialError> {
    let table: BTreeMap<String, Entry> = toml::from_str(LIBRARY)
        .map_err(|e| MaterialError::Parse("pipelines/materials.toml".into(), e.to_string()))?;
    table
        .into_iter()
        .map(|(k, v)| build(&k, v).map(|m| (k, m)))
        .collect()
}

/// The file a material name names, when it names one (a `.toml` path or an existing file)
/// rather than a library entry.
pub fn file_named(name_or_path: &str) -> Option<&Path> {
    let p = Path::new(name_or_path);
    (name_or_path.ends_with(".toml") || p.is_file()).then_some(p)
}

/// [`resolve`] a material for the finite volumes: it must carry a load envelope (Eq 4.1),
/// from which its [`crate::physics::fv::Foam`] is made, breaking in tension as the material
/// says ([`Material::fv_foam`]).
pub fn fv_foam(name_or_path: &str) -> Result<(Material, crate::physics::fv::Foam), MaterialError> {
    let m = resolve(name_or_path)?;
    let foam = m
        .fv_foam()
        .map_err(|e| MaterialError::Incomplete(m.name.clone(), e.to_string()))?;
    Ok((m, foam))
}

/// A material by library name, or from a TOML file.
pub fn resolve(name_or_path: &str) -> Result<Material, MaterialError> {
    if let Some(p) = file_named(name_or_path) {
        let text =
            crate::io::read_text(p).map_err(|e| MaterialError::Read(name_or_path.into(), e))?;
        let e: Entry = toml::from_str(&text)
            .map_err(|e| MaterialError::Parse(name_or_path.into(), e.to_string()))?;
        let name = p
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        return build(&name, e);
    }
    let mut lib = library()?;
    let known = lib.keys().cloned().collect::<Vec<_>>().join(", ");
    lib.remove(name_or_path)
        .ok_or_else(|| MaterialError::Unknown(name_or_path.into(), known))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_library_holds_the_seed_materials() {
        let lib = library().unwrap();
        for name in [
            "al-foam-351",
            "duocel-258",
            "cement-384",
            "cement-480",
            "al-foam-150",
            "al-foam-350",
        ] {
            assert!(lib.contains_key(name), "{name}");
        }
        let c = &lib["cement-384"];
        assert!((c.rppl.sigma0 - 0.384e6).abs() < 1e-6);
        assert!((c.rppl.eps_d - 0.70).abs() < 0.005);
        assert!((lib["cement-480"].rppl.eps_d - 0.63).abs() < 0.005);
        assert!((lib["al-foam-351"].rppl.sigma0 - 2.16e6).abs() < 1e-6);
        assert!((lib["duocel-258"].rppl.sigma0 - 2.8e6).abs() < 1e-6);
        assert_eq!(lib["al-foam-150"].rppl.eps_d, 0.922);
        assert!(lib["al-foam-350"].envelope.is_none());
    }

    #[test]
    fn materials_from_files_and_their_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("my-foam.toml");
        std::fs::write(
            &p,
            "rho_kg_m3 = 300.0\nsigma0_pa = 2e6\nsolid_density_kg_m3 = 2700.0\n",
        )
        .unwrap();
        let m = resolve(p.to_str().unwrap()).unwrap();
        assert_eq!(m.name, "my-foam");
        assert!((m.rppl.eps_d - (1.0 - 1.4 * 300.0 / 2700.0)).abs() < 1e-12);
        std::fs::write(&p, "rho_kg_m3 = 300.0\nsigma0_pa = 2e6\n").unwrap();
        assert!(matches!(
            resolve(p.to_str().unwrap()),
            Err(MaterialError::Incomplete(..))
        ));
        std::fs::write(&p, "rho_kg_m3 = 300.0\nsigmaO = 2e6\n").unwrap();
        assert!(matches!(
            resolve(p.to_str().unwrap()),
            Err(MaterialError::Parse(..))
        ));
        assert!(matches!(
            resolve("unobtainium"),
            Err(MaterialError::Unknown(..))
        ));
    }
}
