//! `blastlab shpb FILE --bar NAME|PATH [--specimen LENGTH:DIAMETER] [--incident CH]
//! [--transmitted CH] [--mode compression|tension] [--method one-wave|two-wave|three-wave]
//! [--dispersion pochhammer-chree] [--align-bound TIME] [--density RHO] [--json] [--out DIR]`:
//! one call of [`blastlab::shpb::reduce`].

use super::{print_json, BadInput, PathArg};
use blastlab::error::Result;
use blastlab::physics::bar::kolsky::{Method, Specimen};
use blastlab::shpb::{outputs, Align, BarShot, Mode, Request};

#[derive(clap::Args)]
pub struct Args {
    /// The bar shot's record (any layout blastlab reads).
    input: PathArg,
    /// The bar: a name (data/bars/NAME.toml, $BLASTLAB_BARS_DIR; AL20 is built in) or the
    /// path of a bar TOML.
    #[arg(long)]
    bar: String,
    /// The specimen's initial length and diameter, such as `10mm:20mm` (default: the
    /// record's specimen.length_mm and specimen.diameter_mm).
    #[arg(long)]
    specimen: Option<String>,
    /// The incident bar's channel (several, comma-separated, are averaged: gauges at one
    /// station). Default: the one channel named like incident/input.
    #[arg(long, value_delimiter = ',')]
    incident: Vec<String>,
    /// The transmitted bar's channel(s). Default: the one named like transmitted/output.
    #[arg(long, value_delimiter = ',')]
    transmitted: Vec<String>,
    /// compression or tension.
    #[arg(long, default_value = "compression")]
    mode: String,
    /// The specimen's stress from the back face (one-wave: the transmitted wave, the usual
    /// for foams), the front face (two-wave) or their mean (three-wave).
    #[arg(long, default_value = "one-wave")]
    method: String,
    /// Correct each wave for the bar's dispersion: `pochhammer-chree` (the first mode, for
    /// the bars' Poisson ratio and radius).
    #[arg(long)]
    dispersion: Option<String>,
    /// Align the reflected wave to the incident one by cross-correlation, within a bound:
    /// `auto` (what 1% of wave speed and 2 mm of gauge position leave) or a time such as
    /// `5us`. Default: not aligned (the bar's gauge distances and wave speed time the waves;
    /// a specimen's own change of the reflected pulse's shape biases any correlation).
    #[arg(long)]
    align_bound: Option<String>,
    /// The specimen's density, such as `350kg/m3` (default: specimen.density_kg_m3): the
    /// fitted material file needs it.
    #[arg(long)]
    density: Option<String>,
    /// The foam's densification strain for the material file, when the curve does not reach
    /// it (default: where the energy efficiency peaks).
    #[arg(long, value_parser = super::unit_fraction)]
    eps_d: Option<f64>,
    /// Write DIR/bar-shot.json, DIR/curve.csv and, for a foam with its density,
    /// DIR/material.toml (the fitted Eq 4.1 law for --material PATH).
    #[arg(long)]
    out: Option<std::path::PathBuf>,
    /// Write the shot's HTML page: DIR/ID.html (the waves at the faces, the balance, the
    /// curve beside its Eq 4.1 fit, the strain rate; opens offline).
    #[arg(long)]
    report: Option<std::path::PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

fn quantity(text: &str, what: &str, dim: blastlab::units::Dim) -> Result<f64> {
    let v = blastlab::units::parse_quantity(text, dim)
        .map_err(|e| BadInput(format!("{what} {text:?}: {e}")))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(BadInput(format!("{what} {text:?}: must be above zero")).into());
    }
    Ok(v)
}

pub fn run(a: Args) -> Result<()> {
    let path = a.input.display().to_string();
    let loaded = blastlab::record::read_record(&a.input)?;
    let record = loaded.record;
    let specimen = match &a.specimen {
        Some(s) => {
            let (l, d) = s.split_once(':').ok_or_else(|| {
                BadInput(format!("--specimen {s:?}: expected LENGTH:DIAMETER, such as 10mm:20mm"))
            })?;
            Specimen {
                length_m: quantity(l, "--specimen length", blastlab::units::LENGTH)?,
                diameter_m: quantity(d, "--specimen diameter", blastlab::units::LENGTH)?,
            }
        }
        None => blastlab::shpb::specimen_of(&record).ok_or_else(|| {
            BadInput(format!(
                "{path}: the record gives no specimen.length_mm and specimen.diameter_mm: give --specimen LENGTH:DIAMETER"
            ))
        })?,
    };
    let density = match &a.density {
        Some(d) => Some(quantity(d, "--density", blastlab::units::DENSITY)?),
        None => blastlab::shpb::density_of(&record),
    };
    let mode = Mode::parse(&a.mode).ok_or_else(|| {
        BadInput(format!(
            "--mode {:?}: expected compression or tension",
            a.mode
        ))
    })?;
    let method = Method::parse(&a.method).ok_or_else(|| {
        BadInput(format!(
            "--method {:?}: expected one-wave, two-wave or three-wave",
            a.method
        ))
    })?;
    let dispersion =
        blastlab::shpb::parse_dispersion(a.dispersion.as_deref()).ok_or_else(|| {
            BadInput(format!(
                "--dispersion {:?}: expected pochhammer-chree (or none)",
                a.dispersion.as_deref().unwrap_or_default()
            ))
        })?;
    let align = match a.align_bound.as_deref() {
        None => Align::None,
        Some(t) => Align::parse(t).ok_or_else(|| {
            BadInput(format!(
                "--align-bound {t:?}: expected auto, none or a time of 0 or more, such as 5us"
            ))
        })?,
    };
    let request = Request {
        bar: blastlab::bench::bars::resolve(&a.bar)?,
        specimen,
        incident: a.incident.clone(),
        transmitted: a.transmitted.clone(),
        mode,
        method,
        dispersion,
        align,
    };
    let shot = blastlab::shpb::reduce(&record, &path, &request)?;
    let material = outputs::material_toml(&shot, density, a.eps_d, &path);
    if let Some(dir) = &a.out {
        let staged = blastlab::io::Staged::new(dir)?;
        staged.write("bar-shot.json", &serde_json::to_string_pretty(&shot)?)?;
        staged.write("curve.csv", &outputs::curve_csv(&shot))?;
        if let Ok(m) = &material {
            staged.write("material.toml", m)?;
        }
        staged.commit()?;
    }
    if let Some(dir) = &a.report {
        let staged = blastlab::io::Staged::new(dir)?;
        staged.write(
            &blastlab::report::html::shot_file(&shot.shot_id),
            &blastlab::report::bar_page::bar_page(&shot),
        )?;
        staged.commit()?;
    }
    if a.json {
        return print_json(&outputs::answer(&shot, &material)?);
    }
    print_text(&shot, &path, &material, a.out.as_deref());
    Ok(())
}

fn print_text(
    s: &BarShot,
    path: &str,
    material: &Result<String, outputs::NoMaterial>,
    out: Option<&std::path::Path>,
) {
    let us = |t: f64| t * 1e6;
    println!(
        "{path}: bar shot {} on bar {}, specimen {:.2} mm x {:.2} mm, {} ({}{})",
        s.shot_id,
        s.bar,
        s.specimen.length_m * 1e3,
        s.specimen.diameter_m * 1e3,
        match s.mode {
            Mode::Compression => "compression",
            Mode::Tension => "tension",
        },
        s.method.as_str(),
        s.dispersion
            .map(|d| format!(", {d} dispersion"))
            .unwrap_or_default()
    );
    println!(
        "  incident {} (pulse {:.1} us), transmitted {} (its foot {:.1} us past the bars' travel: the specimen's transit); {}",
        s.incident_channels.join("+"),
        us(s.timing.incident_duration_s),
        s.transmitted_channels.join("+"),
        us(s.timing.specimen_transit_s),
        if s.timing.alignment_bound_s > 0.0 {
            format!(
                "reflected aligned by {:+.2} us within +-{:.2} us",
                us(s.timing.alignment_s),
                us(s.timing.alignment_bound_s)
            )
        } else {
            "waves timed by the bar's gauge distances and wave speed".into()
        }
    );
    println!(
        "  peak stress {:.3} MPa, peak strain {:.4}, peak strain rate {:.0} /s (engineering, compression positive)",
        s.peak_stress_pa / 1e6,
        s.peak_strain,
        s.peak_strain_rate_per_s
    );
    match (s.balance.from_s, s.balance.to_s) {
        (Some(a), Some(b)) => println!(
            "  balance |2 (F1 - F2) / (F1 + F2)| <= {:.0}% from {:.1} us to {:.1} us ({:.0}% of the loaded time)",
            100.0 * s.balance.tolerance,
            us(a),
            us(b),
            100.0 * s.balance.share_within
        ),
        _ => println!("  balance: never within {:.0}%", 100.0 * s.balance.tolerance),
    }
    if let Some(f) = &s.foam {
        let reached = format!("not reached by {:.3}", s.peak_strain);
        let opt = |v: Option<f64>, k: f64, d: usize| {
            v.map(|v| format!("{:.*}", d, v * k))
                .unwrap_or_else(|| reached.clone())
        };
        println!(
            "  foam: plateau {} MPa, densification strain {}, energy absorbed {:.3} MJ/m3, at {:.0} /s",
            opt(f.plateau_stress_pa, 1e-6, 3),
            opt(f.densification_strain, 1.0, 3),
            f.energy_per_volume_j_m3 / 1e6,
            f.strain_rate_per_s
        );
        match &f.fit {
            Some(fit) => println!(
                "  Eq 4.1: E {:.4e} Pa, A {:.5}, alpha {:.4}, eps_p0 {:.5} (sigma_p0 {:.3} MPa), residual {:.2}%",
                fit.envelope.e_pa,
                fit.envelope.a,
                fit.envelope.alpha,
                fit.envelope.eps_p0,
                fit.envelope.sigma_p0() / 1e6,
                100.0 * fit.residual_rel
            ),
            None => println!("  Eq 4.1: not fitted (no concave part beyond the elastic line)"),
        }
    }
    match (material, out) {
        (Ok(_), Some(dir)) => println!(
            "  material: {}/material.toml (use it as --material {}/material.toml)",
            dir.display(),
            dir.display()
        ),
        (Ok(_), None) => println!("  material: written with --out DIR (DIR/material.toml)"),
        (Err(why), _) if s.foam.is_some() => println!("  material: none: {why}"),
        _ => {}
    }
    for w in &s.warnings {
        println!("warning: {w}");
    }
}
