//! `blastlab info FILE [--json]`

use super::{print_json, PathArg};
use blastlab::dsp::clipping::{clipping_given, Clipping};
use blastlab::error::Result;
use blastlab::record::stats::survey_with_mean;
use blastlab::record::text::Shortest;
use blastlab::record::ChannelStats;
use blastlab::record::{read_record, Loaded};
use serde_json::json;

#[derive(clap::Args)]
pub struct Args {
    /// The record (CSV, HDF5, MCAP or a DAQ program's text export).
    file: PathArg,
    /// Answer in JSON (SI units).
    #[arg(long)]
    json: bool,
}

/// Each channel's statistics and clipping from one pass over its samples, the channels on
/// every core.
fn surveys(r: &blastlab::record::Record) -> Vec<(ChannelStats, Clipping)> {
    use rayon::prelude::*;
    r.channels
        .par_iter()
        .map(|c| {
            let s = survey_with_mean(&c.samples);
            (s.stats, clipping_given(&c.samples, &s))
        })
        .collect()
}

/// The JSON description of a loaded record (keys of the contract, plus `import` for
/// foreign exports).
pub fn describe(loaded: &Loaded) -> serde_json::Value {
    let r = &loaded.record;
    let surveys = surveys(r);
    let channels: Vec<serde_json::Value> = r
        .channels
        .iter()
        .zip(&surveys)
        .map(|(c, (s, clip))| {
            let mut o = json!({"name": c.name, "kind": c.kind.as_str(), "unit": c.unit});
            if let Some(sens) = c.sensitivity_pa_per_v {
                o["sensitivity_pa_per_v"] = json!(sens);
            }
            o["min"] = json!(s.min);
            o["max"] = json!(s.max);
            o["mean"] = json!(s.mean);
            o["clipped"] = if clip.any() { json!(clip) } else { json!(null) };
            o
        })
        .collect();
    let mut v = json!({
        "layout": loaded.layout.as_str(),
        "shot_id": r.shot_id(),
        "kind": r.kind(),
        "sample_rate_hz": r.sample_rate_hz(),
        "n_samples": r.n_samples(),
        "duration_s": r.duration_s(),
        "meta": r.meta.to_json(),
        "channels": channels,
    });
    if let Some(rep) = &loaded.import {
        v["import"] = serde_json::to_value(rep).unwrap_or(serde_json::Value::Null);
    }
    v
}

pub fn run(a: Args) -> Result<()> {
    let loaded = read_record(&a.file)?;
    if a.json {
        return print_json(&describe(&loaded));
    }
    let r = &loaded.record;
    let fs = r.sample_rate_hz();
    println!("{} ({})", a.file.display(), loaded.layout.as_str());
    println!("shot      {}   kind {}", r.shot_id(), r.kind());
    println!(
        "samples   {} at {} kHz = {} ms, trigger at sample {} (t = 0)",
        r.n_samples(),
        Shortest(fs / 1e3),
        Shortest((r.duration_s() * 1e6).round() / 1e3),
        r.trigger_sample()
    );
    if fs > 10e6 {
        // a split-Hopkinson bar's scope: every span of the conditioning is a time
        let level = blastlab::dsp::arrival::FrontScale::at(fs).level;
        println!(
            "rate      {} MHz, past the 10 MHz of a DAQ: the conditioning's spans are times, not samples (a level {} us = {level} samples), so its figures do not hang on the rate; nothing is decimated",
            Shortest(fs / 1e6),
            Shortest((blastlab::dsp::arrival::LEVEL_S * 1e7).round() / 10.0)
        );
    }
    if let Some(rep) = &loaded.import {
        println!(
            "import    delimiter {:?}, decimal mark {:?}, {}, data from line {} ({} rows)",
            rep.delimiter, rep.decimal_mark, rep.encoding, rep.data_start_line, rep.n_rows
        );
        println!("          sample rate from {}", rep.sample_rate_source);
        println!("          trigger from {}", rep.trigger_source);
        if let Some(t) = &rep.time_column {
            println!("          time in {t}");
        }
        for c in &rep.columns {
            // a physical unit says how it reaches SI before any figure
            let si = blastlab::units::signal_unit(&c.unit)
                .filter(|u| {
                    u.to_si != 1.0 && u.quantity != blastlab::units::SignalQuantity::Voltage
                })
                .map(|u| format!(", x{} to {} before any figure", Shortest(u.to_si), u.si))
                .unwrap_or_default();
            println!(
                "          column {} {:?} -> channel {} ({}{si})",
                c.column, c.label, c.name, c.unit
            );
        }
        for n in &rep.notes {
            println!("          note: {n}");
        }
    }
    println!("meta");
    for (k, v) in r.meta.iter() {
        println!("  {k}: {v}");
    }
    println!("channels");
    println!(
        "  {:<8} {:<9} {:<5} {:>14} {:>12} {:>12} {:>12}",
        "name", "kind", "unit", "Pa/V", "min", "max", "mean"
    );
    let surveys = surveys(r);
    for (c, (s, _)) in r.channels.iter().zip(&surveys) {
        let sens = c
            .sensitivity_pa_per_v
            .map(|x| format!("{x:.4e}"))
            .unwrap_or_else(|| "-".into());
        println!(
            "  {:<8} {:<9} {:<5} {:>14} {:>12.5} {:>12.5} {:>12.5}",
            c.name,
            c.kind.as_str(),
            c.unit,
            sens,
            s.min,
            s.max,
            s.mean
        );
    }
    for (c, (_, clip)) in r.channels.iter().zip(&surveys) {
        if clip.any() {
            println!(
                "warning: channel {} {} ({}): saturated, its extreme is not measured",
                c.name,
                clip.describe(),
                c.unit
            );
        }
    }
    Ok(())
}
