//! `blastlab import FILE OUT [--rename A1=SG1,...] [--set key=value ...] [--json]`

use super::{print_json, refuse_overwrite, stamp_provenance, BadInput, PathArg};
use crate::record::{read_record_with, write_record, ChannelKind, ImportHints, Layout, MetaValue};
use serde_json::json;

#[derive(clap::Args)]
pub struct Args {
    /// The export to import (or any record).
    input: PathArg,
    /// Where to write; the extension names the layout (.csv, .h5, .mcap).
    output: PathArg,
    /// Rename channels: OLD=NEW, comma-separated or repeated. A channel renamed to P1/P2 or
    /// SG1..SG4 takes that kind (pressure, strain) unless --set says otherwise.
    #[arg(long, value_delimiter = ',')]
    rename: Vec<String>,
    /// Set metadata: key=value (repeatable). `channel.NAME.ATTR=value` sets a channel
    /// attribute (kind, unit, sensitivity_pa_per_v, ...); `sample_rate_hz` and
    /// `trigger_sample` override what the export says.
    #[arg(long)]
    set: Vec<String>,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

fn split_pair<'a>(arg: &'a str, flag: &str) -> anyhow::Result<(&'a str, &'a str)> {
    arg.split_once('=')
        .map(|(k, v)| (k.trim(), v.trim()))
        .filter(|(k, _)| !k.is_empty())
        .ok_or_else(|| BadInput(format!("--{flag} {arg:?}: expected KEY=VALUE")).into())
}

pub fn run(a: Args) -> anyhow::Result<()> {
    Layout::for_output(&a.output)?;
    refuse_overwrite(&a.input, &a.output)?;
    let mut sets = Vec::new();
    let mut hints = ImportHints::default();
    for s in &a.set {
        let (k, v) = split_pair(s, "set")?;
        match k {
            "sample_rate_hz" => {
                hints.sample_rate_hz =
                    Some(crate::units::parse_quantity(v, crate::units::FREQUENCY)?)
            }
            "trigger_sample" => {
                hints.trigger_sample = Some(v.parse().map_err(|_| {
                    BadInput(format!(
                        "--set {s:?}: trigger_sample must be an integer sample index"
                    ))
                })?)
            }
            _ => {}
        }
        sets.push((k.to_string(), v.to_string()));
    }
    let mut renames = Vec::new();
    for r in &a.rename {
        let (old, new) = split_pair(r, "rename")?;
        renames.push((old.to_string(), new.to_string()));
    }

    let loaded = read_record_with(&a.input, &hints)?;
    let mut record = loaded.record;
    for (old, new) in &renames {
        if record.channel(new).is_some() && old != new {
            return Err(BadInput(format!(
                "--rename {old}={new}: a channel {new:?} exists already"
            ))
            .into());
        }
        let ch = record.channel_mut(old).ok_or_else(|| {
            BadInput(format!(
                "--rename {old}={new}: {}: no channel {old:?}",
                a.input.display()
            ))
        })?;
        ch.name = new.clone();
        let implied = ChannelKind::from_name(new);
        if implied != ChannelKind::Other {
            ch.kind = implied;
        }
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
            ch.set_attr(attr, value, &a.input, &place)?;
        } else if k == "sample_rate_hz" {
            // already applied as a hint, in SI
        } else {
            record.meta.set(k.clone(), value);
        }
    }
    stamp_provenance(&mut record, &a.input, "import")?;
    write_record(&record, &a.output)?;
    if a.json {
        let mut v = json!({
            "input": a.input, "input_layout": loaded.layout.as_str(),
            "output": a.output, "n_channels": record.channels.len(), "n_samples": record.n_samples(),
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
    println!(
        "wrote {} ({} channels: {}; {} samples)",
        a.output.display(),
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
