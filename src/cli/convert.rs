//! `blastlab convert IN OUT [--json]`

use super::{print_json, refuse_overwrite, stamp_provenance, PathArg};
use blastlab::error::Result;
use blastlab::record::{read_record, write_record, Layout};
use serde_json::json;

#[derive(clap::Args)]
pub struct Args {
    /// The record to read (any layout).
    input: PathArg,
    /// Where to write; the extension names the layout (.csv, .h5, .mcap).
    output: PathArg,
    /// Answer in JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: Args) -> Result<()> {
    let out_layout = Layout::for_output(&a.output)?;
    refuse_overwrite(&a.input, &a.output)?;
    // (`--force`, the global flag, replaces it)
    if a.output.exists() && !blastlab::io::force() {
        return Err(super::BadInput(format!(
            "{}: exists; give --force to replace it",
            a.output.display()
        ))
        .into());
    }
    let loaded = read_record(&a.input)?;
    let mut record = loaded.record;
    stamp_provenance(&mut record, &a.input, "convert")?;
    write_record(&record, &a.output)?;
    if a.json {
        return print_json(&json!({
            "input": a.input, "input_layout": loaded.layout.as_str(),
            "output": a.output, "output_layout": out_layout.as_str(),
            "n_channels": record.channels.len(), "n_samples": record.n_samples(),
        }));
    }
    println!(
        "wrote {} ({}, {} channels x {} samples) from {} ({})",
        a.output.display(),
        out_layout.as_str(),
        record.channels.len(),
        record.n_samples(),
        a.input.display(),
        loaded.layout.as_str()
    );
    Ok(())
}
