//! `blastlab material fit CURVE.csv [--json]` and `blastlab material list`.

use super::{print_json, BadInput, PathArg};
use blastlab::error::Result;
use blastlab::physics::material::fit_envelope;
use serde_json::json;

#[derive(clap::Subcommand)]
pub enum MaterialCommand {
    /// Fit E, A, alpha, eps_p0 of Eq 4.1 to a quasi-static stress-strain curve (columns:
    /// strain, stress in Pa; compression positive), as Table 5.1 was made; or to a record of
    /// kind quasistatic (LOAD and DISP channels with their sensitivities, the specimen's
    /// length and diameter in the metadata).
    #[command(after_help = "Example:\n  blastlab material fit curve.csv --json")]
    Fit {
        curve: PathArg,
        #[arg(long)]
        json: bool,
    },
    /// The materials of the library with their RPPL idealisation.
    List {
        #[arg(long)]
        json: bool,
    },
}

pub fn run(cmd: MaterialCommand) -> Result<()> {
    match cmd {
        MaterialCommand::Fit { curve, json } => {
            let path = curve.display().to_string();
            let (strain, stress) = match quasistatic_curve(&curve)? {
                Some(c) => c,
                None => blastlab::lab::load::two_columns(&path, true)?,
            };
            if let Some(e) = strain.iter().find(|e| !(0.0..1.0).contains(*e)) {
                return Err(BadInput(format!("{path}: strain {e} is outside [0, 1)")).into());
            }
            let f = fit_envelope(&strain, &stress).ok_or_else(|| {
                BadInput(format!("{path}: cannot fit Eq 4.1: need at least 6 points and a concave part beyond the elastic line"))
            })?;
            let env = f.envelope;
            let fitted: Vec<f64> = strain.iter().map(|&e| env.stress(e)).collect();
            if json {
                return print_json(&json!({
                    "e_pa": env.e_pa, "a": env.a, "alpha": env.alpha, "eps_p0": env.eps_p0,
                    "sigma_p0_pa": env.sigma_p0(), "rms_pa": f.rms_pa, "residual_rel": f.residual_rel,
                    "curve": {"strain": strain, "stress_pa": fitted},
                }));
            }
            println!("Eq 4.1 fitted to {} points of {path}:", strain.len());
            println!(
                "  E {:.4e} Pa, A {:.5}, alpha {:.4}, eps_p0 {:.5} (sigma_p0 {:.4} MPa)",
                env.e_pa,
                env.a,
                env.alpha,
                env.eps_p0,
                env.sigma_p0() / 1e6
            );
            println!(
                "  residual {:.3e} Pa rms ({:.2}% of the curve)",
                f.rms_pa,
                100.0 * f.residual_rel
            );
            println!("for pipelines/materials.toml:");
            println!(
                "envelope = {{ e_pa = {:e}, a = {}, alpha = {}, eps_p0 = {} }}",
                env.e_pa, env.a, env.alpha, env.eps_p0
            );
            Ok(())
        }
        MaterialCommand::List { json } => {
            let lib = blastlab::lab::materials::library()?;
            if json {
                return print_json(&serde_json::to_value(lib.values().collect::<Vec<_>>())?);
            }
            for m in lib.values() {
                let t = &m.tension;
                let tension = if !t.strength_pa.is_finite() {
                    "any tension".to_string()
                } else if t.crushed_strain.is_finite() {
                    format!(
                        "tension {:.1} kPa (none crushed past {})",
                        t.strength_pa / 1e3,
                        t.crushed_strain
                    )
                } else {
                    format!("tension {:.1} kPa", t.strength_pa / 1e3)
                };
                println!(
                    "{:<12} rho {:>5} kg/m3  sigma0 {:.3} MPa  eps_D {:.3}  {:<9}  {tension}",
                    m.name,
                    m.rho_kg_m3,
                    m.rppl.sigma0 / 1e6,
                    m.rppl.eps_d,
                    if m.envelope.is_some() {
                        "envelope"
                    } else {
                        "RPPL only"
                    }
                );
            }
            Ok(())
        }
    }
}

/// The (strain, stress) of a record of kind `quasistatic`: `LOAD` (N per volt in the
/// channel's `sensitivity_n_per_v`) over the specimen's area, `DISP` (`sensitivity_m_per_v`)
/// over its length, both from their first sample (the test starts unloaded), up to the
/// largest strain. None when the file is not such a record.
fn quasistatic_curve(path: &std::path::Path) -> Result<Option<(Vec<f64>, Vec<f64>)>> {
    let Ok(loaded) = blastlab::record::read_record(path) else {
        return Ok(None);
    };
    let r = loaded.record;
    if r.shot_kind() != blastlab::record::ShotKind::Quasistatic {
        return Ok(None);
    }
    let name = path.display();
    use blastlab::record::specimen_keys as key;
    let sp = r.meta.specimen();
    let num = |v: Option<f64>, key: &str| {
        v.filter(|v| *v > 0.0).ok_or_else(|| {
            BadInput(format!(
                "{name}: a quasistatic record needs a positive {key}"
            ))
        })
    };
    let length = num(sp.length_mm(), key::LENGTH_MM)? * 1e-3;
    let diameter = num(sp.diameter_mm(), key::DIAMETER_MM)? * 1e-3;
    let area = 0.25 * std::f64::consts::PI * diameter * diameter;
    let channel = |ch: &str, key: &str| -> Result<Vec<f64>> {
        let c = r.channels.iter().find(|c| c.name == ch).ok_or_else(|| {
            BadInput(format!("{name}: a quasistatic record needs a {ch} channel"))
        })?;
        let s = c
            .extra
            .get(key)
            .and_then(|v| v.as_f64())
            .filter(|v| *v > 0.0)
            .ok_or_else(|| BadInput(format!("{name}: channel {ch} needs a positive {key}")))?;
        let zero = c.samples.first().copied().unwrap_or(0.0) as f64;
        Ok(c.samples.iter().map(|&v| (v as f64 - zero) * s).collect())
    };
    let force = channel("LOAD", "sensitivity_n_per_v")?;
    let disp = channel("DISP", "sensitivity_m_per_v")?;
    let mut strain = Vec::new();
    let mut stress = Vec::new();
    let mut last = f64::NEG_INFINITY;
    for (f, d) in force.iter().zip(&disp) {
        let e = d / length;
        // a monotonic loading branch: keep the points that advance the strain
        if e > last && (0.0..1.0).contains(&e) {
            strain.push(e);
            stress.push(f / area);
            last = e;
        }
    }
    Ok(Some((strain, stress)))
}
