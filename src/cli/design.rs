//! `blastlab design --foam ... --structure ... --blast P0:I0 ...` and
//! `blastlab design pi --pulse SHAPE --tau LIST`.

use super::{print_json, BadInput};
use blastlab::error::{Failure, Result};
use blastlab::physics::design::{iso_damage, Pulse};
use blastlab::pipeline::design;
use serde_json::json;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    sub: Option<DesignSub>,
    /// The foam: sigma0=S,eps_d=E,rho=R (e.g. sigma0=3.27MPa,eps_d=0.5,rho=60kg/m3).
    #[arg(long)]
    foam: Option<String>,
    /// The structure's SDOF model: k=K,m=M,yc=Y[,sigma_as=S] (k in N/m per m2, m in kg/m2).
    #[arg(long)]
    structure: Option<String>,
    /// k_sigma of Eq 6.1.
    #[arg(long, default_value_t = 1.0, value_parser = super::positive_number)]
    k_sigma: f64,
    /// A threat: peak pressure and impulse, P0:I0 (e.g. 6MPa:3.3kPa.s); repeatable.
    #[arg(long)]
    blast: Vec<String>,
    /// A threat as a charge at a standoff, CHARGE@STANDOFF[:BURST] (e.g. 100kg@20m,
    /// 5kg-C4@3m:free-air): its normally reflected Kingery-Bulmash peak and impulse
    /// (`blastlab threat`); repeatable, after the --blast ones.
    #[arg(long)]
    threat: Vec<String>,
    /// Write the charts (Figs 6.7, 6.8, 6.9) as SVG into this folder (`--svg`, the old name,
    /// is taken too).
    #[arg(long = "out", alias = "svg", value_name = "DIR")]
    svg: Option<std::path::PathBuf>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Subcommand)]
enum DesignSub {
    /// Points of the elastic iso-damage curve (y_max = y_c), normalised as Eqs 6.14-6.15.
    #[command(
        after_help = "Example:\n  blastlab design pi --pulse triangular --tau 0.1,1,10 --json"
    )]
    Pi {
        /// rectangular, triangular, exponential or friedlander.
        #[arg(long)]
        pulse: String,
        /// omega times the pulse duration (times the decay time for the exponential).
        #[arg(long, value_delimiter = ',', required = true)]
        tau: Vec<f64>,
        /// The Friedlander decay coefficient b.
        #[arg(long, default_value_t = 1.0, value_parser = super::non_negative_number)]
        decay: f64,
        #[arg(long)]
        json: bool,
    },
}

/// `k=v,k=v` as (key, text) pairs.
fn pairs(text: &str, flag: &str) -> Result<Vec<(String, String)>> {
    text.split(',')
        .map(|item| {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| BadInput(format!("--{flag} {item:?}: expected key=value")))?;
            Ok((k.trim().to_string(), v.trim().to_string()))
        })
        .collect()
}

pub fn run(a: Args) -> Result<()> {
    if let Some(DesignSub::Pi {
        pulse,
        tau,
        decay,
        json,
    }) = a.sub
    {
        return run_pi(&pulse, &tau, decay, json);
    }
    let foam_text = a
        .foam
        .ok_or_else(|| BadInput("--foam sigma0=...,eps_d=...,rho=... is required".into()))?;
    let st_text = a
        .structure
        .ok_or_else(|| BadInput("--structure k=...,m=...,yc=... is required".into()))?;
    let bad = |m: String| Failure::from(BadInput(m));
    let foam = design::foam_from(&pairs(&foam_text, "foam")?).map_err(|m| bad(format!("--{m}")))?;
    let structure = design::structure_from(&pairs(&st_text, "structure")?)
        .map_err(|m| bad(format!("--{m}")))?;
    if a.blast.is_empty() && a.threat.is_empty() {
        return Err(BadInput(
            "at least one --blast P0:I0 or --threat CHARGE@STANDOFF is required".into(),
        )
        .into());
    }
    let (threats, named) = threats_of(&a.blast, &a.threat)?;
    let d = design::design(foam, structure, a.k_sigma, &threats);
    let (rows, required) = (d.blasts, d.required_length_m);
    let written = match &a.svg {
        Some(dir) => write_charts(dir, &foam, &structure, &threats, &rows, required)?,
        None => Vec::new(),
    };
    if a.json {
        let mut v = json!({ "blasts": rows, "required_length_m": required });
        if !named.is_empty() {
            v["threats"] = json!(named);
        }
        if !written.is_empty() {
            v["svg"] = json!(written);
        }
        return print_json(&v);
    }
    print_design(&named, &rows, required, &written);
    Ok(())
}

/// `design pi`: the iso-damage points of a pulse shape (Sec 6.2).
fn run_pi(pulse: &str, tau: &[f64], decay: f64, json: bool) -> Result<()> {
    let shape = match pulse {
        "rectangular" => Pulse::Rectangular,
        "triangular" => Pulse::Triangular,
        "exponential" => Pulse::Exponential,
        "friedlander" => Pulse::Friedlander { b: decay },
        other => {
            return Err(BadInput(format!(
                "--pulse {other}: expected rectangular, triangular, exponential or friedlander"
            ))
            .into())
        }
    };
    if let Some(bad) = tau.iter().find(|t| !(**t > 0.0 && t.is_finite())) {
        return Err(BadInput(format!("--tau {bad}: tau must be positive")).into());
    }
    if let Some(bad) = tau
        .iter()
        .find(|t| **t < blastlab::physics::design::MIN_TAU)
    {
        return Err(BadInput(format!(
            "--tau {bad:e}: below {:e} the p-i point sits on its impulse asymptote (i = 1) and the closed forms lose their digits; use tau >= {:e}",
            blastlab::physics::design::MIN_TAU,
            blastlab::physics::design::MIN_TAU
        ))
        .into());
    }
    if let Some(bad) = tau
        .iter()
        .find(|t| **t > blastlab::physics::design::MAX_TAU)
    {
        return Err(BadInput(format!(
            "--tau {bad:e}: past {:e} the p-i point sits on its pressure asymptote (the scan's work grows with tau); use tau <= {:e}",
            blastlab::physics::design::MAX_TAU,
            blastlab::physics::design::MAX_TAU
        ))
        .into());
    }
    let points: Vec<_> = tau.iter().map(|&t| iso_damage(shape, t)).collect();
    if json {
        return print_json(&json!({ "points": points }));
    }
    println!("{:>12} {:>12} {:>12}", "tau", "p", "i");
    for p in points {
        println!("{:>12.5} {:>12.6} {:>12.6}", p.tau, p.p, p.i);
    }
    Ok(())
}

/// A threat as the design takes it: the reflected peak P0 (Pa) and impulse I0 (Pa s).
type Threat = (f64, f64);

/// The threats of `--blast P0:I0` and `--threat CHARGE@STANDOFF` as (P0, I0), with what each
/// `--threat` was.
fn threats_of(
    blasts: &[String],
    specs: &[String],
) -> Result<(Vec<Threat>, Vec<serde_json::Value>)> {
    let bad = |m: String| Failure::from(BadInput(m));
    let mut threats = blasts
        .iter()
        .map(|b| design::threat(b).map_err(|m| bad(format!("--blast {m}"))))
        .collect::<Result<Vec<_>>>()?;
    let mut named = Vec::new();
    for spec in specs {
        let t = blastlab::physics::blast::Threat::parse_spec(spec)
            .map_err(|e| bad(format!("--threat {e}")))?;
        let (p0, i0) = design::reflected(&t).map_err(|m| bad(format!("--threat {m}")))?;
        threats.push((p0, i0));
        named.push(json!({
            "index": threats.len(),
            "spec": spec,
            "description": t.describe(),
            "p0_pa": p0,
            "i0_pa_s": i0,
        }));
    }
    Ok((threats, named))
}

/// `--svg DIR`: the design charts (Figs 6.7-6.9); the paths written.
fn write_charts(
    dir: &std::path::Path,
    foam: &blastlab::physics::rppl::Rppl,
    structure: &blastlab::physics::design::Structure,
    threats: &[(f64, f64)],
    rows: &[blastlab::physics::design::Assessment],
    required: f64,
) -> Result<Vec<std::path::PathBuf>> {
    let mut written = Vec::new();
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::failed(format!("{}: cannot create: {e}", dir.display())))?;
    for (name, text) in
        blastlab::report::design_charts::design_charts(foam, structure, threats, rows, required)
    {
        let path = dir.join(name);
        blastlab::io::write_atomic(&path, &text)
            .map_err(|e| Failure::failed(format!("{}: cannot write: {e}", path.display())))?;
        written.push(path);
    }
    Ok(written)
}

/// The design as a table a person reads.
fn print_design(
    named: &[serde_json::Value],
    rows: &[blastlab::physics::design::Assessment],
    required: f64,
    written: &[std::path::PathBuf],
) {
    for n in named {
        println!(
            "threat {}: {}, reflected P0 = {:.2} kPa, I0 = {:.1} Pa.s",
            n["index"],
            n["description"].as_str().unwrap_or_default(),
            n["p0_pa"].as_f64().unwrap_or(f64::NAN) / 1e3,
            n["i0_pa_s"].as_f64().unwrap_or(f64::NAN)
        );
    }
    println!(
        "{:>3} {:>8} {:>9} {:>9} {:>8} {:>8} {:>8}  stress  deflection",
        "#", "p_sigma", "i_L (m)", "L_cr (m)", "p", "i", "p_iso"
    );
    for (k, r) in rows.iter().enumerate() {
        println!(
            "{:>3} {:>8.3} {:>9.4} {:>9.4} {:>8.4} {:>8.4} {:>8.4}  {:<6}  {}",
            k + 1,
            r.p_sigma,
            r.i_l_m,
            r.l_cr_m,
            r.p,
            r.i,
            r.p_iso,
            if r.stress_ok { "ok" } else { "FAILS" },
            if r.deflection_ok { "ok" } else { "FAILS" }
        );
    }
    println!("required foam length: {:.4} m", required);
    if rows.iter().all(|r| r.p_sigma <= 1.0) {
        println!(
            "  note: every blast's peak is below the foam's plateau stress (p_sigma <= 1): the foam does not crush (L_cr = 0) and passes the pressure on; a weaker foam would absorb it"
        );
    }
    for p in written {
        println!("wrote {}", p.display());
    }
}
