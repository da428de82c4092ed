//! `blastlab import FILE... OUT [--rename A1=SG1,...] [--set key=value ...] [--json]`

use super::{print_json, refuse_overwrite, stamp_provenance, BadInput, PathArg};
use blastlab::error::Result;
use blastlab::record::{read_record_with, write_record, ImportHints, Layout, MetaValue};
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

fn split_pair<'a>(arg: &'a str, flag: &str) -> Result<(&'a str, &'a str)> {
    arg.split_once('=')
        .map(|(k, v)| (k.trim(), v.trim()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| BadInput(format!("--{flag} {arg:?}: expected KEY=VALUE")).into())
}

/// `A1=P1,A2=P2` as its pairs; a comma inside an old name (a label such as `P1, face`) stays
/// in it: a piece without `=` belongs to the next.
fn rename_pairs(arg: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut pending = String::new();
    for piece in arg.split(',') {
        if !pending.is_empty() {
            pending.push(',');
        }
        pending.push_str(piece);
        if piece.contains('=') {
            out.push(std::mem::take(&mut pending));
        }
    }
    if !pending.is_empty() {
        out.push(pending);
    }
    out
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
    let mut sets = Vec::new();
    let mut hints = ImportHints::default();
    for s in &a.set {
        let (k, v) = split_pair(s, "set")?;
        match k {
            "sample_rate_hz" => {
                hints.sample_rate_hz = Some(blastlab::units::parse_quantity(
                    v,
                    blastlab::units::FREQUENCY,
                )?)
            }
            "trigger_sample" => {
                hints.trigger_sample = Some(v.parse().map_err(|_| {
                    BadInput(format!(
                        "--set {s:?}: trigger_sample must be an integer sample index"
                    ))
                })?)
            }
            _ => {
                // a column's unit is the reader's to know before it checks the unit
                if let Some(name) = k
                    .strip_prefix("channel.")
                    .and_then(|r| r.strip_suffix(".unit"))
                {
                    hints.units.push((name.to_string(), v.to_string()));
                }
            }
        }
        sets.push((k.to_string(), v.to_string()));
    }
    if let Some(r) = &a.resample {
        hints.resample_hz = Some(blastlab::units::parse_quantity(
            r,
            blastlab::units::FREQUENCY,
        )?);
    }
    let mut renames = Vec::new();
    for r in a.rename.iter().flat_map(|r| rename_pairs(r)) {
        let r = &r;
        let (old, new) = split_pair(r, "rename")?;
        renames.push((old.to_string(), new.to_string()));
    }

    let mut parts = Vec::new();
    let mut loaded_all = Vec::new();
    for input in inputs {
        let l = read_record_with(input, &hints)?;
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
    for (old, new) in &renames {
        record.rename_channel(old, new, input, &format!("--rename {old}={new}"))?;
    }
    for (k, v) in &sets {
        let value = MetaValue::from_text(v);
        if let Some(rest) = k.strip_prefix("channel.") {
            let (name, attr) = rest
                .rsplit_once('.')
                .ok_or_else(|| BadInput(format!("--set {k}: expected channel.NAME.ATTR=value")))?;
            let place = format!("--set {k}");
            let ch = record.channel_mut(name).ok_or_else(|| {
                BadInput(format!("--set {k}: no channel {name:?} (after renames)"))
            })?;
            ch.set_attr(attr, value, input, &place)?;
        } else if k == "sample_rate_hz" {
            // already applied as a hint, in SI
        } else {
            record.meta.set(k.clone(), value);
        }
    }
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
