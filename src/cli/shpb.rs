//! `blastlab shpb FILE --bar NAME|PATH [--specimen LENGTH:DIAMETER] [--incident CH]
//! [--transmitted CH] [--mode compression|tension] [--method one-wave|two-wave|three-wave]
//! [--dispersion pochhammer-chree] [--align-bound TIME] [--density RHO] [--json] [--out DIR]`:
//! the flags as a [`blastlab::request::BarJob`], run, printed.

use super::{print_json, PathArg};
use blastlab::error::Result;
use blastlab::request::{BarAsked, BarJob, Spelling};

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

pub fn run(a: Args) -> Result<()> {
    let asked = BarAsked {
        specimen: a.specimen,
        incident: a.incident,
        transmitted: a.transmitted,
        mode: a.mode,
        method: a.method,
        dispersion: a.dispersion,
        align_bound: a.align_bound,
        density: a.density,
        eps_d: a.eps_d,
        ..BarAsked::new(Spelling::Flags, &a.bar)
    };
    let job = BarJob {
        asked,
        out: a.out,
        report: a.report,
    };
    let done = job.run_file(&a.input)?;
    if a.json {
        return print_json(&done.json()?);
    }
    print!("{done}");
    Ok(())
}
