//! `blastlab import FILE... OUT [--rename A1=SG1,...] [--set key=value ...] [--json]`

use super::{print_json, refuse_overwrite, stamp_provenance, BadInput, PathArg};
use blastlab::error::Result;
use blastlab::record::edit::Edits;
use blastlab::record::{read_record_with, write_record, Layout};
use serde_json::json;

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
    let output = output.clone();
    Layout::for_output(&output)?;
    for input in inputs {
        refuse_overwrite(input, &output)?;
    }
    let edits = Edits::parse(&a.rename, &a.set, a.resample.as_deref())?;
    let hints = &edits.hints;

    let mut parts = Vec::new();
    let mut loaded_all = Vec::new();
    for input in inputs {
        let l = read_record_with(input, hints)?;
        parts.push((input.to_path_buf(), l.record.clone()));
        loaded_all.push(l);
    }
    let (mut record, join_notes) = if parts.len() == 1 {
        (parts.remove(0).1, Vec::new())
    } else {
        blastlab::record::join::join(parts)?
    };
    let loaded = &loaded_all[0];
    let input = &inputs[0];
    edits.apply(&mut record, input)?;
    stamp_provenance(&mut record, input, "import")?;
    write_record(&record, &output)?;
    if a.json {
        let mut v = json!({
            "input": input, "inputs": inputs, "input_layout": loaded.layout.as_str(),
            "output": output, "join_notes": join_notes, "n_channels": record.channels.len(), "n_samples": record.n_samples(),
            "channels": record.channels.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        });
        if let Some(rep) = &loaded.import {
            v["import"] = serde_json::to_value(rep)?;
        }
        return print_json(&v);
    }
    if let Some(rep) = &loaded.import {
        println!(
            "detected: delimiter {:?}, decimal mark {:?}, data from line {}, {} Hz ({}), trigger at sample {} ({})",
            rep.delimiter,
            rep.decimal_mark,
            rep.data_start_line,
            rep.sample_rate_hz,
            rep.sample_rate_source,
            rep.trigger_sample,
            rep.trigger_source
        );
        for n in &rep.notes {
            println!("note: {n}");
        }
    }
    for n in &join_notes {
        println!("note: {n}");
    }
    println!(
        "wrote {} ({} channels: {}; {} samples)",
        output.display(),
        record.channels.len(),
        record
            .channels
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        record.n_samples()
    );
    Ok(())
}
