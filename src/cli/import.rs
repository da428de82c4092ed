//! `blastlab import FILE... OUT [--rename A1=SG1,...] [--set key=value ...] [--json]`

use super::{print_json, BadInput, PathArg};
use blastlab::error::Result;

#[derive(clap::Args)]
pub struct Args {
    /// The export to import (or any record), then where to write (the extension names the
    /// layout: .csv, .h5, .mcap). Several inputs are one shot's files (an oscilloscope's
    /// one file a channel): joined into one record, their rate, trigger and length checked.
    #[arg(required = true, num_args = 2..)]
    paths: Vec<PathArg>,
    /// Rename channels: OLD=NEW, comma-separated or repeated. A channel renamed to P1/P2 or
    /// SG1..SG4 takes that kind (pressure, strain) unless --set says otherwise.
    /// OLD may be a channel's label as the export wrote it, commas and all
    /// (`--rename "P1, face=P1"`).
    #[arg(long)]
    rename: Vec<String>,
    /// Set metadata: key=value (repeatable). `channel.NAME.ATTR=value` sets a channel
    /// attribute (kind, unit, sensitivity_pa_per_v, ...); `sample_rate_hz` and
    /// `trigger_sample` override what the export says.
    #[arg(long)]
    set: Vec<String>,
    /// Resample a text export whose time column's steps truly vary (a simulation's adaptive
    /// output) onto a uniform clock at this rate (e.g. 1MHz), by linear interpolation
    /// between its rows; never done unless asked.
    #[arg(long)]
    resample: Option<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let (output, inputs) = a
        .paths
        .split_last()
        .ok_or_else(|| BadInput("import: expected FILE... OUT".into()))?;
    let done =
        blastlab::record::import::import(inputs, output, &a.rename, &a.set, a.resample.as_deref())?;
    if a.json {
        return print_json(&done.json()?);
    }
    print!("{done}");
    Ok(())
}
