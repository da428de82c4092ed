//! What `blastlab shpb --out DIR` writes of a reduced bar shot: its curve and waves as CSV,
//! and its fitted Eq 4.1 law as a material TOML that `--material PATH` takes.

use super::BarShot;

/// The curve, the face waves and the balance, one row per sample (SI, compression
/// positive; an empty balance cell where the forces are too small to judge).
pub fn curve_csv(s: &BarShot) -> String {
    let mut out = String::from(
        "t_s,strain,stress_pa,strain_rate_per_s,true_strain,true_stress_pa,incident,reflected,transmitted,balance\n",
    );
    for j in 0..s.t_s.len() {
        let b = s.balance.ratio[j]
            .map(|r| format!("{r:.6e}"))
            .unwrap_or_default();
        out += &format!(
            "{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{b}\n",
            s.t_s[j],
            s.strain[j],
            s.stress_pa[j],
            s.strain_rate_per_s[j],
            s.true_strain[j],
            s.true_stress_pa[j],
            s.waves.incident[j],
            s.waves.reflected[j],
            s.waves.transmitted[j],
        );
    }
    out
}

/// Why no material file can be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NoMaterial {
    #[error("no foam figures (a tension test, or too short a curve)")]
    NoFigures,
    #[error("Eq 4.1 could not be fitted to the curve (no concave part beyond the elastic line)")]
    NoFit,
    #[error("the specimen's density is not known (give --density, or specimen.density_kg_m3 in the record)")]
    NoDensity,
    #[error("the curve does not reach densification (its energy efficiency still rises at its largest strain, {0:.3}): give the material's densification strain with --eps-d")]
    NoDensification(f64),
}

// a material that cannot be had from this shot is the shot's (or the request's) lack
crate::error::always_bad_input!(NoMaterial);

/// The material TOML of the shot's fitted law: its density, the densification strain (given,
/// else the efficiency method's) as `eps_d`, the envelope, and the mean strain rate it was
/// measured at.
pub fn material_toml(
    s: &BarShot,
    density_kg_m3: Option<f64>,
    eps_d: Option<f64>,
    source: &str,
) -> Result<String, NoMaterial> {
    let f = s.foam.as_ref().ok_or(NoMaterial::NoFigures)?;
    let fit = f.fit.ok_or(NoMaterial::NoFit)?;
    let rho = density_kg_m3.ok_or(NoMaterial::NoDensity)?;
    let (eps_d, how) = match (eps_d, f.densification_strain) {
        (Some(d), _) => (d, "given with --eps-d"),
        (None, Some(d)) => (d, "by the energy-efficiency method"),
        (None, None) => return Err(NoMaterial::NoDensification(s.peak_strain)),
    };
    let e = fit.envelope;
    Ok(format!(
        "# Eq 4.1 fitted by blastlab shpb to shot {} ({source}) on bar {}: specimen {} mm long, {} mm across,\n\
         # {} analysis, residual {:.2}% of the curve; eps_d {how}.\n\
         description = \"{} by split-Hopkinson bar, {:.0} /s\"\n\
         rho_kg_m3 = {rho}\n\
         eps_d = {eps_d:.5}\n\
         strain_rate_per_s = {:.1}\n\
         envelope = {{ e_pa = {:e}, a = {}, alpha = {}, eps_p0 = {} }}\n",
        s.shot_id,
        s.bar,
        s.specimen.length_m * 1e3,
        s.specimen.diameter_m * 1e3,
        s.method.as_str(),
        100.0 * fit.residual_rel,
        s.shot_id.replace('"', "'"),
        f.strain_rate_per_s,
        f.strain_rate_per_s,
        e.e_pa,
        e.a,
        e.alpha,
        e.eps_p0
    ))
}

/// The shot as `blastlab shpb --json` answers it: the [`BarShot`] with `material_toml`, the
/// fitted material's text or `{"none": why}`.
pub fn answer(
    s: &BarShot,
    material: &Result<String, NoMaterial>,
) -> Result<serde_json::Value, serde_json::Error> {
    let mut v = serde_json::to_value(s)?;
    v["material_toml"] = match material {
        Ok(m) => serde_json::Value::String(m.clone()),
        Err(why) => serde_json::json!({ "none": why.to_string() }),
    };
    Ok(v)
}
